"""Play the worker yourself: an operator human behind the same interface as the simulated types."""

import csv
import json

import pytest

from cobot_drake.cell import make_cell
from cobot_drake.collab.episode import ScenarioRunner
from cobot_drake.collab.operator import BUTTONS, OperatorChoices
from cobot_drake.scenario import ScenarioConfig
from tests.conftest import run_cli


def _msgpack_map(d: dict) -> bytes:
    """A small msgpack map of short strings (what the Meshcat page sends when a button is clicked)."""
    out = bytes([0x80 | len(d)])
    for k, v in d.items():
        for x in (k, v):
            b = x.encode()
            out += bytes([0xa0 | len(b)]) + b
    return out


def test_the_latest_pick_of_a_step_is_performed_and_nothing_picked_means_idle():
    picks = OperatorChoices()
    picks.pick("lookAround", 1.0)
    picks.pick("graspAttempt", 2.0)  # supersedes the look around
    assert picks.take(0.5, 1, 1) is None  # not yet made
    assert picks.take(3.0, 1, 2) == "graspAttempt" and picks.take(9.0, 1, 3) is None
    assert [p["step"] for p in picks.log] == [None, 2]
    with pytest.raises(ValueError):
        OperatorChoices(fallback="nap")


def test_a_scripted_operator_drives_a_logged_run():
    """The same interface the buttons use, fed by a script: the runner logs what she was made to do."""
    cell = make_cell(ScenarioConfig(robot="reactive", tasks=2, seed=3, human="operator"))
    picks = cell.human.chooser
    for t in (5.0, 20.0):  # a grasp attempt each task, picked after her first look
        picks.pick("graspAttempt", t)
    logs = ScenarioRunner(cell).run()
    first = logs[0].human_steps
    assert first[0][1] == "idle"  # nobody picked before her first step: she idles
    assert "graspAttempt" in [a for _, a, _, _ in first]
    used = [p for p in picks.log if p["task"] is not None]
    assert used and all(p["action"] == "graspAttempt" for p in used)
    assert all(a in ("idle", "graspAttempt") for t in logs for _, a, _, _ in t.human_steps)  # nothing else chosen


def test_a_meshcat_button_press_is_performed(tmp_path):
    """A click sent to Meshcat as the page sends it: the mannequin performs that gesture."""
    from pydrake.geometry import Meshcat, MeshcatParams
    from cobot_drake.station import build_station
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    station = build_station(ScenarioConfig(robot="none", tasks=1, seed=2, human="operator"), meshcat=meshcat)
    label = next(label for label, action, _ in BUTTONS if action == "graspAttempt")
    meshcat._InjectWebsocketMessage(message=_msgpack_map({"type": "button", "name": label}))
    log, = station.run()
    assert log.human_steps[0][1] == "graspAttempt"  # her first gesture is the one pressed
    assert station.cell.human.chooser.log[0]["action"] == "graspAttempt"


def test_the_operator_run_writes_its_choices(tmp_path):
    proc = run_cli(["--robot", "none", "--tasks", "1", "--human", "operator", "--meshcat", "--no-wait",
                    "--realtime-rate", "0", "--out", tmp_path])
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["human"] == "operator" and summary["choices"] == 0
    assert list(csv.DictReader((tmp_path / "choices.csv").open())) == []
    assert (tmp_path / "tasks.csv").is_file() and (tmp_path / "steps.csv").is_file()


def test_the_panel_shows_its_keys_and_confirms_the_queued_pick():
    import msgpack
    from pydrake.geometry import Meshcat, MeshcatParams
    from pydrake.systems.analysis import Simulator
    from cobot_drake.station import build_station
    from cobot_drake.systems.operator_panel import pick_path
    assert all(label.endswith(f"[{key.removeprefix('Key')}]") for label, _, key in BUTTONS)
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    station = build_station(ScenarioConfig(robot="none", tasks=1, seed=2, human="operator"), meshcat=meshcat)
    simulator = Simulator(station.diagram)
    simulator.Initialize()
    simulator.AdvanceTo(0.2)

    def shown(action):
        return msgpack.unpackb(meshcat._GetPackedProperty(pick_path(action), "visible"))["value"]
    assert shown(None) and not shown("graspAttempt")  # nothing picked yet
    label = next(label for label, action, _ in BUTTONS if action == "graspAttempt")
    meshcat._InjectWebsocketMessage(message=_msgpack_map({"type": "button", "name": label}))
    simulator.AdvanceTo(0.4)
    assert shown("graspAttempt") and not shown(None)  # confirmed, waiting for her next step
    simulator.AdvanceTo(2.0)  # her first step began at 0.9 s with it
    assert shown(None) and not shown("graspAttempt")


def test_a_camera_button_turns_the_view_to_her_face():
    from pydrake.geometry import Meshcat, MeshcatParams
    from pydrake.systems.analysis import Simulator
    from cobot_drake.station import build_station
    from cobot_drake.systems.camera_buttons import BUTTONS as CAMERA, face_camera
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    station = build_station(ScenarioConfig(robot="none", tasks=1, seed=2), meshcat=meshcat)
    eye, target = face_camera(station.cell.layout.worker_at)
    assert eye[1] > target[1] and abs(target[2] - 1.6) < 1e-9  # across the belt from her, at her eyes' height
    simulator = Simulator(station.diagram)
    simulator.Initialize()
    meshcat._InjectWebsocketMessage(message=_msgpack_map({"type": "button", "name": CAMERA[0][0]}))
    simulator.AdvanceTo(0.3)
    assert meshcat.GetButtonClicks(CAMERA[0][0]) == 1
    import msgpack
    position = msgpack.unpackb(meshcat._GetPackedProperty("/Cameras/default/rotated/<object>", "position"))["value"]
    assert position == pytest.approx([eye[0], eye[2], -eye[1]])  # the viewer's y-up frame
