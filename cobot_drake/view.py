"""What the Meshcat board beside the cell shows, and the labels it shows it with (no pydrake).

The board stands behind the cell, facing the default camera: one bar per robot situation (its
height the belief) with the situation's name under it, a red sphere over the true situation, a
cube in the colour of the human's true type with the type's name, a status line (task k / N,
the simulated time, the robot's last action) and a legend saying what each marker means.

Text is geometry: each label is a small glTF quad carrying a PNG of its text (drawn by
matplotlib, unlit so it reads the same under any light), so it appears in the live view and in a
recording's self-contained HTML alike. Numbers are made of digit quads (ten per slot, one visible),
so any task count or time needs no new texture.

    board = Board(situations=("TaskHuman", ...), actions=("idle", ...), types={"normal": (r, g, b)}, tasks=40)
    files = board.write_labels(folder)          # {meshcat path: .gltf file}, to SetObject
    board.bar(i, h), board.digits("task", 12)   # poses and visibilities to send
"""

from __future__ import annotations

import base64
import io
import json
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

# the board's frame: origin at its lower left, ``RIGHT`` along it, z up, facing the default camera
# (station.CAMERA_EYE looking at CAMERA_TARGET), behind the belt on the robot's side
CAMERA_EYE = np.array([2.2, -2.4, 2.0])
CAMERA_TARGET = np.array([0.0, 0.1, 0.8])
_forward = (CAMERA_TARGET - CAMERA_EYE)[:2] / np.linalg.norm((CAMERA_TARGET - CAMERA_EYE)[:2])
RIGHT = np.array([_forward[1], -_forward[0], 0.0])  # the camera's right, in the floor plane
FACING_YAW = float(np.arctan2(RIGHT[1], RIGHT[0]))  # a quad drawn in x-z, turned by this, faces the camera
# left of the cell as the camera sees it (3.3 m left of its target, 0.3 m behind), clear of the mannequin
ORIGIN = np.array([CAMERA_TARGET[0], CAMERA_TARGET[1], 0.0]) - 3.3 * RIGHT + 0.3 * np.append(_forward, 0.0) + \
    np.array([0.0, 0.0, 1.0])
SPACING = 0.22  # between bars
BAR_WIDTH = 0.15
BAR_DEPTH = 0.02  # flat bars just behind the labels' plane, so none hides a name
BAR_HEIGHT = 0.9  # a belief of 1
LABEL_DEPTH = 0.7  # the situation names hang below the bars' base
DIGIT_W = 0.07
TEXT_H = 0.14  # height of a line of text on the board
PX_PER_M = 600  # texture resolution


BEHIND = 0.03 * np.append(_forward, 0.0)  # a little farther from the camera than the labels


def along(x: float, z: float) -> np.ndarray:
    """The world point ``x`` metres along the board and ``z`` above its origin."""
    return ORIGIN + x * RIGHT + np.array([0.0, 0.0, z])


def text_png(text: str, width_m: float, height_m: float, colour=(1.0, 1.0, 1.0), background=(0.12, 0.12, 0.14),
             rotate: bool = False, swatch=None) -> bytes:
    """A PNG of ``text`` filling a ``width_m`` x ``height_m`` label (``rotate``: reading upward),
    optionally led by a colour ``swatch``."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle
    w, h = max(int(width_m * PX_PER_M), 8), max(int(height_m * PX_PER_M), 8)
    fig = Figure(figsize=(w / 100, h / 100), dpi=100)
    fig.patch.set_facecolor(background)
    long_px, short_px = (h, w) if rotate else (w, h)
    room = long_px - (short_px * 1.1 if swatch is not None else 0)
    size_px = min(short_px * 0.62, 0.92 * room / max(0.62 * len(text), 1))  # fit both ways (~0.62 em a glyph)
    x0 = 0.5
    if swatch is not None:
        fig.patches.append(Rectangle((0.01, 0.15), 0.8 * h / w, 0.7, transform=fig.transFigure, facecolor=swatch,
                                     edgecolor="white"))
        x0 = 0.02 + 0.9 * h / w
    fig.text(0.5 if rotate else (x0 if swatch is not None else 0.5), 0.5, text, color=colour,
             fontsize=size_px * 72 / 100, rotation=90 if rotate else 0, family="DejaVu Sans",
             ha="center" if rotate or swatch is None else "left", va="center")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", facecolor=fig.get_facecolor())
    return buf.getvalue()


def quad_gltf(png: bytes, width_m: float, height_m: float) -> str:
    """A self-contained glTF 2.0 document: one unlit, double-sided ``width_m`` x ``height_m``
    quad textured with ``png``. Its lower left corner is at the origin; it stands upright in
    Drake's x-z plane once Meshcat turns glTF's y-up into z-up, its text read from -y."""
    # glTF axes: y up, z toward the viewer; Drake maps (x, y, z)_gltf to (x, -z, y)
    pos = [0, 0, 0, width_m, 0, 0, width_m, height_m, 0, 0, height_m, 0]
    uv = [0, 1, 1, 1, 1, 0, 0, 0]
    idx = [0, 1, 2, 0, 2, 3]
    data = struct.pack("<12f", *pos) + struct.pack("<8f", *uv) + struct.pack("<6H", *idx)
    data += b"\0" * (-len(data) % 4)
    doc = {
        "asset": {"version": "2.0", "generator": "cobot_drake.view"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0,
                                                "roughnessFactor": 1.0},
                       "doubleSided": True, "extensions": {"KHR_materials_unlit": {}}}],
        "extensionsUsed": ["KHR_materials_unlit"],
        "samplers": [{"magFilter": 9729, "minFilter": 9729}],
        "textures": [{"source": 0, "sampler": 0}],
        "images": [{"uri": "data:image/png;base64," + base64.b64encode(png).decode()}],
        "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64,"
                     + base64.b64encode(data).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                        {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0],
                       "max": [width_m, height_m, 0]},
                      {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                      {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
    }
    return json.dumps(doc)


@dataclass(frozen=True)
class Label:
    """A text quad on the board: its Meshcat path, text, size, place (metres along and up) and look."""

    path: str
    text: str
    width: float
    height: float
    x: float
    z: float
    rotate: bool = False
    swatch: tuple | None = None
    colour: tuple = (1.0, 1.0, 1.0)
    visible: bool = True


LEGEND = (
    ("bars", (0.15, 0.45, 0.85), "blue bars: the robot's belief over the situations (height = probability)"),
    ("truth", (0.9, 0.1, 0.1), "red sphere: the true situation (ground truth; the robot never sees it)"),
    ("type", (0.8, 0.8, 0.8), "cube: the human's true type, in its colour (its name under it)"),
    ("status", (1.0, 0.85, 0.3), "top line: the task, the simulated time and, in yellow, the robot's last action"),
)
TIME_DIGITS = 5  # up to 99,999 simulated seconds

# Keyframes a second in a recording (--record, and the replay a live run leaves on its page). Every
# keyframe holds the pose of every moving frame (arm, products, mannequin bones: about 7 KB), so
# Meshcat's default of 64 made 350 KB per simulated second and a 40-task replay of 300 MB; at 8 the
# browser's linear interpolation still draws the arm's 1-2 s motions smoothly, and a replay takes
# about 46 KB per simulated second. The live view keeps the visualizer's 64 Hz.
RECORDING_FPS = 8.0


@dataclass
class Board:
    """The board's contents for a robot's ``situations`` and ``actions``, the human ``types``
    (name: colour) and ``tasks`` in the scenario. Pure geometry and text: the MeshcatDisplay
    system sends it."""

    situations: tuple[str, ...]
    actions: tuple[str, ...]
    types: dict[str, tuple[float, float, float]]
    tasks: int
    worker_actions: tuple[str, ...] = ()  # her gestures, named on the board as she makes them
    worker_states: tuple[str, ...] = ()  # her situations (ground truth), named under them
    labels: list[Label] = field(default_factory=list)

    def __post_init__(self):
        self.situations, self.actions = tuple(self.situations), tuple(self.actions)
        for i, s in enumerate(self.situations):  # names under the bars, reading upward
            self.labels.append(Label(f"/cobot/board/names/{i}", s, SPACING * 0.92, LABEL_DEPTH,
                                     self.bar_x(i) - SPACING * 0.46, -LABEL_DEPTH - 0.02, rotate=True))
        # the status line over the bars: task k / N   t = 123 s   robot: action
        top, x = BAR_HEIGHT + 0.22, 0.0
        x = self._text("/cobot/board/status/task", "task", x, top)
        self.task_x, self.task_digits = x, len(str(self.tasks))
        x = self._text("/cobot/board/status/of", f"/ {self.tasks}", x + self.task_digits * DIGIT_W + 0.03, top)
        x = self._text("/cobot/board/status/t", "t =", x + 0.12, top)
        self.time_x = x
        x = self._text("/cobot/board/status/s", "s", x + TIME_DIGITS * DIGIT_W + 0.03, top)
        self.action_x = self._text("/cobot/board/status/robot", "robot:", x + 0.12, top)
        for a in self.actions:
            self._text(f"/cobot/board/action/{a}", a, self.action_x, top, colour=(1.0, 0.85, 0.3), visible=False)
        for kind, x0, slots in (("task", self.task_x, self.task_digits), ("time", self.time_x, TIME_DIGITS)):
            for slot in range(slots):
                for d in range(10):
                    self.labels.append(Label(self.digit_path(kind, slot, d), str(d), DIGIT_W, TEXT_H,
                                             x0 + slot * DIGIT_W, top, visible=False))
        # the type cube left of the bars, its name under it
        self.type_x = -0.6
        for name, rgb in self.types.items():
            self._text(f"/cobot/board/type_name/{name}", f"human: {name}", self.type_x - 0.5, 0.12, swatch=rgb,
                       visible=False)
        # what she is doing and her situation, under her type (ending left of the bars)
        for a in self.worker_actions:
            self._text(self.worker_path("action", a), f"she: {a}", self.type_x - 1.4, -0.04, visible=False)
        for s in self.worker_states:
            self._text(self.worker_path("state", s), f"her state: {s}", self.type_x - 1.4, -0.20, visible=False)
        for k, (key, rgb, text) in enumerate(LEGEND):  # the legend over the status line
            self._text(f"/cobot/board/legend/{key}", text, 0.0, top + 0.24 + 0.13 * (len(LEGEND) - 1 - k), swatch=rgb,
                       height=0.11, colour=(0.95, 0.95, 0.95))

    def _text(self, path, text, x, z, height=TEXT_H, swatch=None, colour=(1.0, 1.0, 1.0), visible=True) -> float:
        """Add a one-line label of ``text`` at (``x``, ``z``); returns where the next may start."""
        width = height * (0.42 * len(text) + 0.25 + (1.1 if swatch is not None else 0.0))
        self.labels.append(Label(path, text, width, height, x, z, swatch=swatch, colour=colour, visible=visible))
        return x + width + 0.02

    @staticmethod
    def worker_path(kind: str, name: str) -> str:
        return f"/cobot/board/worker_{kind}/{name}"

    @staticmethod
    def bar_x(i: int) -> float:
        return 0.05 + i * SPACING

    @staticmethod
    def digit_path(kind: str, slot: int, digit: int) -> str:
        return f"/cobot/board/{kind}_digits/{slot}/{digit}"

    def digits(self, kind: str, value: int) -> dict[str, bool]:
        """Visibility of every digit quad of ``kind`` ("task" or "time") to show ``value``
        right-aligned (leading slots blank)."""
        slots = self.task_digits if kind == "task" else TIME_DIGITS
        text = str(max(int(value), 0))[-slots:].rjust(slots)
        return {self.digit_path(kind, s, d): text[s] == str(d) for s in range(slots) for d in range(10)}

    def bar(self, i: int, height: float) -> tuple[np.ndarray, float]:
        """Centre and z-scale of bar ``i`` for a belief of ``height`` (a sliver when 0)."""
        h = max(float(height), 1e-3) * BAR_HEIGHT
        return along(self.bar_x(i), h / 2) + BEHIND, h

    def marker(self, i: int) -> np.ndarray:
        return along(self.bar_x(i), BAR_HEIGHT + 0.08)

    def type_cube(self) -> np.ndarray:
        return along(self.type_x, 0.45)

    def write_labels(self, folder: Path) -> dict[str, Path]:
        """Write one .gltf file per label into ``folder``; returns {meshcat path: file}."""
        folder.mkdir(parents=True, exist_ok=True)
        files, cache = {}, {}
        for k, lab in enumerate(self.labels):
            key = (lab.text, lab.width, lab.height, lab.rotate, lab.swatch, lab.colour)
            if key not in cache:
                path = folder / f"label_{len(cache)}.gltf"
                path.write_text(quad_gltf(text_png(lab.text, lab.width, lab.height, lab.colour, rotate=lab.rotate,
                                                   swatch=lab.swatch), lab.width, lab.height))
                cache[key] = path
            files[lab.path] = cache[key]
        return files
