"""OperatorPanel: the Meshcat control panel a person plays the worker with (cobot_drake.collab.operator).

Five buttons, each with a keyboard shortcut; every click is handed to the human's
``OperatorChoices`` with its simulated time, and she performs the latest pick when her next step
begins. The robot's side never reads this system: it sees the mannequin through HAR, as always."""

from __future__ import annotations

import tempfile
from pathlib import Path

from pydrake.geometry import Mesh
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.operator import BUTTONS, OperatorChoices
from cobot_drake.view import FACING_YAW, TEXT_H, along, quad_gltf, text_png

PICK_X, PICK_Z = -2.0, -0.36  # on the board, under her gesture and situation (cobot_drake.view.Board)


def pick_path(action: str | None) -> str:
    return f"/cobot/board/your_pick/{action or 'none'}"


class OperatorPanel(LeafSystem):
    """The buttons (their keys in their labels), and a line on the board confirming the pick she
    will perform at her next step."""

    def __init__(self, meshcat, picks: OperatorChoices, period: float = 0.05):
        super().__init__()
        self.meshcat, self.picks = meshcat, picks
        self.seen = {}
        for label, _, key in BUTTONS:
            meshcat.AddButton(label, key)
            self.seen[label] = 0
        self.shown: str | None = "?"
        with tempfile.TemporaryDirectory() as folder:
            for label, action, _ in BUTTONS + (("nothing: she idles", None, ""),):
                text = f"next step: {label}"  # what she performs when her next step begins
                width = TEXT_H * (0.42 * len(text) + 0.25)
                file = Path(folder) / f"{action or 'none'}.gltf"
                file.write_text(quad_gltf(text_png(text, width, TEXT_H, (0.6, 1.0, 0.6)), width, TEXT_H))
                meshcat.SetObject(pick_path(action), Mesh(str(file)))
                meshcat.SetTransform(pick_path(action), RigidTransform(RotationMatrix.MakeZRotation(FACING_YAW),
                                                                       along(PICK_X, PICK_Z)))
                meshcat.SetProperty(pick_path(action), "visible", action is None)
        self.DeclarePeriodicPublishEvent(period, 0.0, self._poll)

    def _poll(self, context):
        for label, action, _ in BUTTONS:
            clicks = self.meshcat.GetButtonClicks(label)
            for _ in range(clicks - self.seen[label]):
                self.picks.pick(action, context.get_time())
            self.seen[label] = clicks
        queued = self.picks.queued()
        if queued != self.shown:
            for _, action, _ in BUTTONS + (("", None, ""),):
                self.meshcat.SetProperty(pick_path(action), "visible", action == queued)
            self.shown = queued
