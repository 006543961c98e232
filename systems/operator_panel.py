"""OperatorPanel: the Meshcat control panel a person plays the worker with (cobot_drake.collab.operator).

Five buttons, each with a keyboard shortcut; every click is handed to the human's
``OperatorChoices`` with its simulated time, and she performs the latest pick when her next step
begins. The robot's side never reads this system: it sees the mannequin through HAR, as always."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.operator import BUTTONS, OperatorChoices


class OperatorPanel(LeafSystem):
    def __init__(self, meshcat, picks: OperatorChoices, period: float = 0.05):
        super().__init__()
        self.meshcat, self.picks = meshcat, picks
        self.seen = {}
        for label, _, key in BUTTONS:
            meshcat.AddButton(label, key)
            self.seen[label] = 0
        self.DeclarePeriodicPublishEvent(period, 0.0, self._poll)

    def _poll(self, context):
        for label, action, _ in BUTTONS:
            clicks = self.meshcat.GetButtonClicks(label)
            for _ in range(clicks - self.seen[label]):
                self.picks.pick(action, context.get_time())
            self.seen[label] = clicks
