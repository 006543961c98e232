"""Ground truth for scoring the robots: what the human's true state means in each robot's terms.

**Proactive view**, from the human's true state, counters (steps in Evaluating E, NoAttention N,
FailedToGrasp F, Tired T, all reset at TaskHuman/TaskRobot and each new task), trust and the
type's :class:`TruthProfile` (the type-specific readings, written in each type's YAML file under
``ground_truth``). Starts from the authors' rules (reference §3) with their defects fixed:

* TaskHuman / GlobalSuccess / GlobalFail / TaskRobot → the same name.
* Evaluating: the profile's ``evaluating`` reading if it has one (the tired type: MayBeTired);
  E ≤ 2 → TaskHuman; N > 0 → NoFocus; F > 0 → MayNotBeCapable; else the profile's
  ``long_evaluation`` reading (TaskHuman; the distracted type: NoFocus).
  *Fix:* the authors' always-true "previous ≠ MNC or previous ≠ NH" guards are dropped, and a
  long stall of the distracted type (E > 2, no look-around yet) counts as NoFocus.
* FailedToGrasp: F = 1 → NeedsHelp if trust and E > 1, else MayNotBeCapable; F ≥ 2 → NeedsHelp if
  trust, else NoNeedHelp.
* NoAttention: the profile's ``no_attention`` reading if it has one (the tired type: MayBeTired);
  N = 1 → NoFocus; N ≥ 2 → NeedsToBeReminded.
* Tired: T = 1 → NeedsHelp if trust and (N > 1 or E > 2), else MayBeTired; T ≥ 2 → NeedsHelp if
  trust, else NoNeedHelp.
* Recovery → NeedsHelp; WarningTheRobot → WarningReceived; RobotIsWarned → NoNeedHelp.
  *Fix:* counters are reset at each task start (the authors' first row repeated the last task's
  state), and every state has a rule, so no "previous value" is carried.

**Reactive view**: TaskHuman/Evaluating/NoAttention → TaskHuman; FailedToGrasp and Tired →
HumanNeedsHelp if trust, else TaskHuman; Recovery → HumanNeedsHelp; WarningTheRobot →
WarningReceived; RobotIsWarned → TaskHuman (*fix:* the authors sent WarningReceived under a
TaskHuman name); GlobalSuccess, GlobalFail, TaskRobot → the same.

Pure Python: call ``proactive_truth(human.state, human.counters, human.type.truth, human.trust)``.
"""

from __future__ import annotations

from dataclasses import dataclass

from .robot_models import PROACTIVE_STATES as PROACTIVE_SITUATIONS


@dataclass(frozen=True)
class TruthProfile:
    """How one human type's steps read in the proactive robot's terms, where the type matters.

    ``evaluating`` / ``no_attention``: the situation every Evaluating / NoAttention step of this
    type means (None: the counter rules decide). ``long_evaluation``: what a stall in Evaluating
    (E > 2, no look-around and no failed lift yet) means."""

    evaluating: str | None = None
    no_attention: str | None = None
    long_evaluation: str = "TaskHuman"

    def __post_init__(self):
        for name in ("evaluating", "no_attention", "long_evaluation"):
            value = getattr(self, name)
            if value is not None and value not in PROACTIVE_SITUATIONS:
                raise ValueError(f"ground_truth.{name}: unknown situation {value!r}; known: {PROACTIVE_SITUATIONS}")


def proactive_truth(state: str, c, profile: TruthProfile, trust: bool) -> str:
    """The proactive-view situation of the human's true ``state`` with counters ``c``."""
    if state in ("TaskHuman", "GlobalSuccess", "GlobalFail", "TaskRobot"):
        return state
    if state == "Evaluating":
        if profile.evaluating is not None:
            return profile.evaluating
        if c.evaluating <= 2:
            return "TaskHuman"
        if c.no_attention > 0:
            return "NoFocus"
        if c.failed > 0:
            return "MayNotBeCapable"
        return profile.long_evaluation
    if state == "FailedToGrasp":
        if c.failed <= 1:
            return "NeedsHelp" if trust and c.evaluating > 1 else "MayNotBeCapable"
        return "NeedsHelp" if trust else "NoNeedHelp"
    if state == "NoAttention":
        if profile.no_attention is not None:
            return profile.no_attention
        return "NoFocus" if c.no_attention <= 1 else "NeedsToBeReminded"
    if state == "Tired":
        if c.tired <= 1:
            return "NeedsHelp" if trust and (c.no_attention > 1 or c.evaluating > 2) else "MayBeTired"
        return "NeedsHelp" if trust else "NoNeedHelp"
    if state == "Recovery":
        return "NeedsHelp"
    if state == "WarningTheRobot":
        return "WarningReceived"
    if state == "RobotIsWarned":
        return "NoNeedHelp"
    raise ValueError(f"unknown human state {state!r}")


def reactive_truth(state: str, trust: bool) -> str:
    """The reactive-view state of the human's true ``state``."""
    if state in ("TaskHuman", "Evaluating", "NoAttention", "RobotIsWarned"):
        return "TaskHuman"
    if state in ("FailedToGrasp", "Tired"):
        return "HumanNeedsHelp" if trust else "TaskHuman"
    if state == "Recovery":
        return "HumanNeedsHelp"
    if state == "WarningTheRobot":
        return "WarningReceived"
    if state in ("GlobalSuccess", "GlobalFail", "TaskRobot"):
        return state
    raise ValueError(f"unknown human state {state!r}")
