"""The board beside the cell (cobot_drake.view): its layout, its digits and its labels."""

import base64
import json

import numpy as np

from cobot_drake.view import CAMERA_EYE, CAMERA_TARGET, RIGHT, TIME_DIGITS, Board, along, quad_gltf, text_png

SITUATIONS = ("TaskHuman", "MayNotBeCapable", "NeedsHelp", "GlobalSuccess")
ACTIONS = ("idle", "graspPlanning", "grasp")
TYPES = {"normal": (0.9, 0.9, 0.9), "tired": (0.4, 0.2, 0.8)}


def board():
    return Board(SITUATIONS, ACTIONS, TYPES, tasks=40)


def test_every_situation_action_type_and_marker_is_labelled():
    texts = {lab.text for lab in board().labels}
    assert set(SITUATIONS) <= texts and set(ACTIONS) <= texts
    assert {"human: normal", "human: tired", "task", "/ 40", "t =", "robot:"} <= texts
    legend = [lab.text for lab in board().labels if lab.path.startswith("/cobot/board/legend/")]
    assert any("blue bars" in t for t in legend) and any("red sphere" in t for t in legend)
    assert any("cube" in t for t in legend) and any("robot's last action" in t for t in legend)
    paths = [lab.path for lab in board().labels]
    assert len(paths) == len(set(paths))


def test_the_board_faces_the_camera_and_no_label_overlaps_another_line():
    view = (CAMERA_TARGET - CAMERA_EYE)[:2]
    assert abs(np.dot(RIGHT[:2], view)) < 1e-9  # the board runs across the view
    b = board()
    shown = [lab for lab in b.labels if lab.visible]  # what is on the board at once (one of each toggled set)
    for i, p in enumerate(shown):
        for q in shown[i + 1:]:
            apart = p.x + p.width <= q.x + 1e-9 or q.x + q.width <= p.x + 1e-9 or \
                p.z + p.height <= q.z + 1e-9 or q.z + q.height <= p.z + 1e-9
            assert apart, (p.text, q.text)
    assert np.allclose(along(1.0, 0.0) - along(0.0, 0.0), RIGHT)


def test_digits_show_a_number_right_aligned_with_one_quad_per_slot():
    b = board()
    shown = [p for p, on in b.digits("task", 7).items() if on]
    assert shown == [b.digit_path("task", 1, 7)]  # "40" has 2 slots: " 7"
    shown = [p for p, on in b.digits("time", 1234).items() if on]
    assert len(shown) == 4 and b.digit_path("time", TIME_DIGITS - 1, 4) in shown
    assert len(b.digits("time", 0)) == 10 * TIME_DIGITS


def test_a_label_is_a_self_contained_textured_gltf_quad(tmp_path):
    png = text_png("NeedsHelp", 0.2, 0.6, rotate=True)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    doc = json.loads(quad_gltf(png, 0.2, 0.6))
    assert doc["materials"][0]["extensions"] == {"KHR_materials_unlit": {}}
    assert base64.b64decode(doc["images"][0]["uri"].split(",", 1)[1]) == png
    files = board().write_labels(tmp_path)
    assert all(f.is_file() for f in files.values())
    assert len(set(files.values())) < len(files)  # the 10 digits of every slot share their 10 files
