"""Ground truth for scoring the robots, and the paper's metrics. Exact definitions:

**Ground truth (proactive view)**, from the human's true state, counters (steps in Evaluating E,
NoAttention N, FailedToGrasp F, Tired T, all reset at TaskHuman/TaskRobot and each new task), type
and trust. Starts from the authors' rules (reference §3) with their defects fixed:

* TaskHuman / GlobalSuccess / GlobalFail / TaskRobot → the same name.
* Evaluating: tired type → MayBeTired; E ≤ 2 → TaskHuman; N > 0 → NoFocus; F > 0 →
  MayNotBeCapable; distracted type → NoFocus; else TaskHuman.
  *Fix:* the authors' always-true "previous ≠ MNC or previous ≠ NH" guards are dropped, and a
  long stall of the distracted type (E > 2, no look-around yet) counts as NoFocus.
* FailedToGrasp: F = 1 → NeedsHelp if trust and E > 1, else MayNotBeCapable; F ≥ 2 → NeedsHelp if
  trust, else NoNeedHelp.
* NoAttention: tired type → MayBeTired; N = 1 → NoFocus; N ≥ 2 → NeedsToBeReminded.
* Tired: T = 1 → NeedsHelp if trust and (N > 1 or E > 2), else MayBeTired; T ≥ 2 → NeedsHelp if
  trust, else NoNeedHelp.
* Recovery → NeedsHelp; WarningTheRobot → WarningReceived; RobotIsWarned → NoNeedHelp.
  *Fix:* counters are reset at each task start (the authors' first row repeated the last task's
  state), and every state has a rule, so no "previous value" is carried.

**Ground truth (reactive view)**: TaskHuman/Evaluating/NoAttention → TaskHuman; FailedToGrasp and
Tired → HumanNeedsHelp if trust, else TaskHuman; Recovery → HumanNeedsHelp; WarningTheRobot →
WarningReceived; RobotIsWarned → TaskHuman (*fix:* the authors sent WarningReceived under a
TaskHuman name); GlobalSuccess, GlobalFail, TaskRobot → the same.

**Accuracy**, per decision: the robot's estimate after observing step k (belief argmax, or the
reactive robot's observed state) against the ground truth of step k.

* Stage-1 accuracy (proactive): over decisions whose proactive-view truth is in stage 1
  {MayNotBeCapable, MayBeTired, NoFocus}, the share whose estimate equals it.
* Stage-2 accuracy (both robots): over decisions whose proactive-view truth is in stage 2
  {NeedsToBeReminded, NeedsHelp, NoNeedHelp}, the share whose *does she need help* judgement is
  right. Truth: help needed iff the truth is NeedsHelp. Judgement: the proactive robot's argmax is
  NeedsHelp; the reactive robot's observed state is HumanNeedsHelp.

**Per task**: reward = sum of the robot's rewards R(a_k, truth_{k+1}); warnings = human stop
gestures; outcome success/fail; who succeeded (human/robot/none); duration = tray event time −
task start. **Per scenario**: success rate, total warnings, mean reward, mean duration, and
stage-1/2 accuracy pooled over the scenario's decisions (None when no decision qualified).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

from .human import Counters
from .robot_models import STAGE1, STAGE2


def proactive_truth(state: str, c: Counters, type_name: str, trust: bool) -> str:
    if state in ("TaskHuman", "GlobalSuccess", "GlobalFail", "TaskRobot"):
        return state
    if state == "Evaluating":
        if type_name == "tired":
            return "MayBeTired"
        if c.evaluating <= 2:
            return "TaskHuman"
        if c.no_attention > 0:
            return "NoFocus"
        if c.failed > 0:
            return "MayNotBeCapable"
        return "NoFocus" if type_name == "distracted" else "TaskHuman"
    if state == "FailedToGrasp":
        if c.failed <= 1:
            return "NeedsHelp" if trust and c.evaluating > 1 else "MayNotBeCapable"
        return "NeedsHelp" if trust else "NoNeedHelp"
    if state == "NoAttention":
        if type_name == "tired":
            return "MayBeTired"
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


@dataclass(frozen=True)
class Decision:
    """One robot decision (one human step)."""

    time_s: float
    human_state: str
    truth: str  # proactive-view truth of this step
    estimate: str  # belief argmax (proactive) or observed state (reactive)
    robot: str  # "proactive" | "reactive"
    observation: str
    action: str
    reward: float

    @property
    def stage1_correct(self) -> bool | None:
        return self.estimate == self.truth if self.truth in STAGE1 else None

    @property
    def stage2_correct(self) -> bool | None:
        if self.truth not in STAGE2:
            return None
        judged = self.estimate in ("NeedsHelp", "HumanNeedsHelp")
        return judged == (self.truth == "NeedsHelp")


@dataclass
class TaskLog:
    index: int
    human_type: str
    outcome: str = "running"  # "success" | "fail"
    who: str = "none"  # "human" | "robot" | "none"
    duration_s: float = 0.0
    warnings: int = 0
    decisions: list[Decision] = field(default_factory=list)
    state_time_s: dict[str, float] = field(default_factory=dict)  # time the human spent per state

    @property
    def reward(self) -> float:
        return float(sum(d.reward for d in self.decisions))

    def accuracy(self, stage: int) -> float | None:
        return _share([getattr(d, f"stage{stage}_correct") for d in self.decisions])


def _share(flags: Sequence[bool | None]) -> float | None:
    scored = [f for f in flags if f is not None]
    return sum(scored) / len(scored) if scored else None


@dataclass(frozen=True)
class ScenarioSummary:
    tasks: int
    success_rate: float
    warnings: int
    mean_reward: float | None
    mean_task_duration_s: float
    stage1_accuracy: float | None
    stage2_accuracy: float | None


def summarize(tasks: Sequence[TaskLog], with_robot: bool = True) -> ScenarioSummary:
    if not tasks:
        raise ValueError("no tasks to summarise")
    decisions = [d for t in tasks for d in t.decisions]
    return ScenarioSummary(
        tasks=len(tasks),
        success_rate=sum(t.outcome == "success" for t in tasks) / len(tasks),
        warnings=sum(t.warnings for t in tasks),
        mean_reward=sum(t.reward for t in tasks) / len(tasks) if with_robot else None,
        mean_task_duration_s=sum(t.duration_s for t in tasks) / len(tasks),
        # stage 1 is the proactive robot's own anticipation; the reactive robot has none
        stage1_accuracy=_share([d.stage1_correct for d in decisions if d.robot == "proactive"]),
        stage2_accuracy=_share([d.stage2_correct for d in decisions]),
    )
