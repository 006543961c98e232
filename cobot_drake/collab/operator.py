"""A person as the human: the operator's picks replace the simulated choices.

    picks = OperatorChoices(fallback="idle")
    human.chooser = picks                # the same Human, the same HumanSimulator: only her choices change
    picks.pick("graspAttempt", t)        # from the Meshcat buttons (systems/operator_panel.py) or a script

At the start of each of her steps the human takes the latest pick made since her last step
(:meth:`OperatorChoices.take`); if nobody picked, she idles (``fallback="idle"``) or follows her
type's policy (``fallback="policy"``). Everything else is as in any run: her state follows her
action by her type's MDP and the grasp physics, HAR observes the mannequin, the robot never sees a
button. Every pick is kept with its time (:attr:`log`), so a session is data. Pure Python.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

from .human_types import HUMAN_ACTIONS

FALLBACKS = ("idle", "policy")
# the buttons of the operator panel: label (its key shown in it), action, keyboard shortcut (a JavaScript key code)
BUTTONS = tuple((f"{name} [{key.removeprefix('Key')}]", action, key) for name, action, key in (
    ("grasp attempt", "graspAttempt", "KeyG"), ("look around", "lookAround", "KeyL"), ("idle", "idle", "KeyI"),
    ("walk away", "walkAway", "KeyW"), ("warn the robot", "warnRobot", "KeyS")))


@dataclass
class OperatorChoices:
    fallback: str = "idle"
    log: list[dict] = field(default_factory=list)  # every pick: time_s, action, then task/step it was used in
    _pending: list[int] = field(default_factory=list)  # indices into log not yet taken
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def __post_init__(self):
        if self.fallback not in FALLBACKS:
            raise ValueError(f"operator fallback must be one of {FALLBACKS}, got {self.fallback!r}")

    def pick(self, action: str, time_s: float) -> None:
        """The person chose ``action`` at simulated time ``time_s``."""
        if action not in HUMAN_ACTIONS:
            raise ValueError(f"unknown action {action!r}; known: {HUMAN_ACTIONS}")
        with self._lock:
            self.log.append({"time_s": time_s, "action": action, "task": None, "step": None})
            self._pending.append(len(self.log) - 1)

    def queued(self) -> str | None:
        """The pick she will perform at her next step (the latest not taken yet), or None."""
        with self._lock:
            return self.log[self._pending[-1]]["action"] if self._pending else None

    def take(self, now: float | None, task: int, step: int) -> str | None:
        """The latest pick made by ``now`` and not taken yet (earlier ones are superseded), or None."""
        with self._lock:
            due = [i for i in self._pending if now is None or self.log[i]["time_s"] <= now + 1e-9]
            if not due:
                return None
            self._pending = [i for i in self._pending if i not in due]
            chosen = self.log[due[-1]]
            chosen.update(task=task, step=step)
            return chosen["action"]

    def __deepcopy__(self, memo):
        return self  # one person, shared by every copy of the human's state
