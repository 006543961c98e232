"""CameraButtons: two Meshcat buttons that turn the live view's camera to the worker's face, or
back to the whole cell with the board. A view add-on: nothing reads it."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from cobot_drake.view import CAMERA_EYE, CAMERA_TARGET

FACE_HEIGHT_M = 1.6  # her eyes, just under the head joint at 1.65 m (the skeleton of cobot_drake.collab.har)
# across the belt, past the arm's shoulder, a little above her eyes: her face and hands, the product between
FACE_EYE_OFFSET = np.array([0.6, 1.7, 1.75])

BUTTONS = (("camera: her face [F]", "KeyF"), ("camera: the cell [C]", "KeyC"))


def face_camera(worker_at) -> tuple[np.ndarray, np.ndarray]:
    """Eye and target of a camera looking at the face of a worker standing at ``worker_at``, facing +y."""
    at = np.asarray(worker_at, dtype=float)
    return at + FACE_EYE_OFFSET, at + np.array([0.0, 0.0, FACE_HEIGHT_M])


class CameraButtons(LeafSystem):
    def __init__(self, meshcat, worker_at, period: float = 0.1):
        super().__init__()
        self.meshcat = meshcat
        self.poses = {BUTTONS[0][0]: face_camera(worker_at), BUTTONS[1][0]: (CAMERA_EYE, CAMERA_TARGET)}
        self.seen = {}
        for label, key in BUTTONS:
            meshcat.AddButton(label, key)
            self.seen[label] = 0
        self.DeclarePeriodicPublishEvent(period, 0.0, self._poll)

    def _poll(self, context):
        for label, _ in BUTTONS:
            clicks = self.meshcat.GetButtonClicks(label)
            if clicks > self.seen[label]:
                self.meshcat.SetCameraPose(*self.poses[label])
            self.seen[label] = clicks
