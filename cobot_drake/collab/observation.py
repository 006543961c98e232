"""What both robots observe each human step, and its documented factored code.

An observation is (gesture, detected, tray): the HAR label of the human's current gesture, whether
the human is detected at the workplace, and the tray sensors (none / success = a green container
is occupied / fail = the red container is occupied). The code is
``index = (gesture * 2 + detected) * 3 + tray`` over GESTURES × (absent, present) × TRAYS, 30
symbols; names read ``gesture|present|tray``. A walking-away human is not detected.

The proactive robot adds two facts of its own to each observation (:class:`TaskClock`,
:func:`context_code`): whether her last grasp attempt just failed (the previous step was read as
an attempt and no container is occupied) and the phase of the task clock (early / middle / late).
Both are plain sensing, the tray sensor over time and the clock, but they tell a failed lift from
a first one and a stall from a start. That alphabet has 30 × 2 × 3 = 180 symbols, named
``gesture|present|tray|attempt|phase``.
"""

from __future__ import annotations

from dataclasses import dataclass

from .har import GESTURES

DETECTION = ("absent", "present")
TRAYS = ("none", "success", "fail")
OBSERVATIONS = tuple(f"{g}|{d}|{t}" for g in GESTURES for d in DETECTION for t in TRAYS)
ATTEMPTS = ("noFailure", "justFailed")
PHASES = ("early", "middle", "late")
CONTEXT_OBSERVATIONS = tuple(f"{o}|{a}|{c}" for o in OBSERVATIONS for a in ATTEMPTS for c in PHASES)


@dataclass(frozen=True)
class Observation:
    gesture: str
    detected: bool
    tray: str = "none"
    confidence: float = 1.0

    @property
    def index(self) -> int:
        return encode(self.gesture, self.detected, self.tray)

    @property
    def name(self) -> str:
        return OBSERVATIONS[self.index]


def encode(gesture: str, detected: bool, tray: str) -> int:
    if gesture not in GESTURES or tray not in TRAYS:
        raise ValueError(f"bad observation ({gesture!r}, {detected!r}, {tray!r})")
    return (GESTURES.index(gesture) * 2 + int(bool(detected))) * 3 + TRAYS.index(tray)


def decode(index: int) -> Observation:
    g, rest = divmod(int(index), 6)
    d, t = divmod(rest, 3)
    return Observation(GESTURES[g], bool(d), TRAYS[t])


# --- the authors' observable code (reference §1.1) ------------------------------------------
# Seven booleans with weights: ov 1 (the object is visible: she is there and not looking around),
# oir 2 (she is detected), a0 4 (grasp attempt), ipd 8 (a green container occupied), a4 16 (stop
# gesture), a2 32 (idle: there and not walking away, warning or grasping; looking around counts),
# upd 64 (the red container occupied).
CODE_OBSERVATION = {  # observable code → the authors' 12 POMDP observations
    **dict.fromkeys((0, 1), 0), 2: 1, 3: 2, 6: 3, 7: 4, **dict.fromkeys((8, 9, 10, 11, 14, 15), 5),
    **dict.fromkeys((16, 17, 18, 19, 27), 6), **dict.fromkeys((32, 33), 7), 34: 8, 35: 9,
    **dict.fromkeys((40, 42, 43), 10),
    **dict.fromkeys((64, 65, 66, 67, 70, 71, 80, 81, 82, 83, 84, 85, 86, 87, 96, 98, 99, 103), 11)}
LISTED_CODES = frozenset(CODE_OBSERVATION) | {46, 47, 102}  # combinations the authors' OBS names
REFERENCE_OBSERVATIONS = 12


def observable_code(obs: Observation, previous: int = 0) -> int:
    """The authors' observable code of one of our observations. A combination they do not list
    becomes 64 with the red container occupied, 8 with a green one, else the ``previous`` code."""
    there = bool(obs.detected)
    ov = there and obs.gesture not in ("lookAround", "walkAway")
    a2 = obs.gesture in ("idle", "lookAround")
    code = (ov * 1 + there * 2 + (obs.gesture == "graspAttempt") * 4 + (obs.tray == "success") * 8
            + (obs.gesture == "warnRobot") * 16 + a2 * 32 + (obs.tray == "fail") * 64)
    if code in LISTED_CODES:
        return code
    return 64 if obs.tray == "fail" else 8 if obs.tray == "success" else previous


def reference_code(obs: Observation) -> int:
    """The authors' 12-symbol observation (REFERENCE §1.1) for one of ours, so their POMDPX runs
    on our observations: the observable code mapped by their table (:data:`CODE_OBSERVATION`). A
    combination they leave unlisted reads as not detected (code 0)."""
    return CODE_OBSERVATION.get(observable_code(obs), 0)


@dataclass(frozen=True)
class TaskClock:
    """Phase of the task clock: early before ``middle_after_s``, late from ``late_after_s``, or
    from the late start that ``late_by_gesture`` gives for the step the robot sees her doing."""

    middle_after_s: float = 8.0
    late_after_s: float = 18.0
    late_by_gesture: tuple[tuple[str, float], ...] = ()

    def __post_init__(self):
        if not 0.0 <= self.middle_after_s <= self.late_after_s:
            raise ValueError(f"need 0 <= middle_after_s <= late_after_s, got {self.middle_after_s}, "
                             f"{self.late_after_s}")

    def phase(self, task_time_s: float, gesture: str | None = None) -> str:
        late = dict(self.late_by_gesture).get(gesture, self.late_after_s) if self.late_by_gesture else self.late_after_s
        if task_time_s >= late:
            return "late"
        return "middle" if task_time_s >= self.middle_after_s else "early"


def context_code(obs: Observation, just_failed: bool, phase: str) -> int:
    """Index in :data:`CONTEXT_OBSERVATIONS`."""
    if phase not in PHASES:
        raise ValueError(f"bad phase {phase!r}; known: {PHASES}")
    return (obs.index * 2 + int(bool(just_failed))) * 3 + PHASES.index(phase)
