"""The paper's metrics: per-decision and per-task records, and the registry of scenario metrics.

**Accuracy**, per decision: the robot's estimate after observing step k (belief argmax, or the
reactive robot's observed state) against the ground truth of step k (:mod:`.ground_truth`).

* Stage-1 accuracy (proactive): over decisions whose proactive-view truth is in stage 1
  {MayNotBeCapable, MayBeTired, NoFocus}, the share whose estimate equals it.
* Stage-2 accuracy (both robots): over decisions whose proactive-view truth is in stage 2
  {NeedsToBeReminded, NeedsHelp, NoNeedHelp}, the share whose *does she need help* judgement is
  right. Truth: help needed iff the truth is NeedsHelp. Judgement: the proactive robot's argmax is
  NeedsHelp; the reactive robot's observed state is HumanNeedsHelp.

**Per task**: reward = sum of the robot's rewards R(a_k, truth_{k+1}); warnings = human stop
gestures; outcome success/fail; who succeeded (human/robot/none); duration = tray event time −
task start.

**The paper's rows** (AUTHORS-LOGS §2): its "stage-1 estimation accuracy" is the overall
per-task estimation accuracy over all states (:func:`estimation_accuracy`: per task the share of
decisions whose estimate equals the ground truth, mean over tasks, then over scenarios); its
"stage-2" row is the share of take-overs not refused (:func:`help_accepted`). The two
state-group accuracies above are ours, named so they are not mistaken for those rows.

**Per scenario**: every entry of :data:`METRICS` (its definition says how it is computed).
Table 1, the per-task CSV columns, the ablation CSV and plots, Figure 7 and the claims all read
that registry, so a metric is added with one :class:`Metric` entry.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Mapping, Sequence

from .robot_models import STAGE1, STAGE2
from .reference_numbers import reference_numbers


@dataclass(frozen=True)
class DecisionRecord:
    """One robot decision (one human step)."""

    time_s: float
    human_state: str
    truth: str  # proactive-view truth of this step
    estimate: str  # belief argmax (proactive) or observed state (reactive)
    robot: str  # "proactive" | "reactive"
    observation: str
    action: str
    reward: float
    human_action: str = ""  # what she was doing in this step (the gesture HAR had to recognise)
    robot_truth: str = ""  # the ground truth in the robot's own terms (the reactive view for the reactive robot)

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
    decisions: list[DecisionRecord] = field(default_factory=list)
    state_time_s: dict[str, float] = field(default_factory=dict)  # time the human spent per state
    trust: bool = True
    takeovers: list[tuple[float, bool, str]] = field(default_factory=list)  # (start into the task, refused, her state)
    human_steps: list[tuple[str, str, float, float]] = field(default_factory=list)  # (state, action, start, duration)
    learned: list = field(default_factory=list)  # [action:state, P(refused), answers counted] at the task's last decision

    @property
    def reward(self) -> float:
        return float(sum(d.reward for d in self.decisions))

    def accuracy(self, stage: int) -> float | None:
        return _share([getattr(d, f"stage{stage}_correct") for d in self.decisions])

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping) -> "TaskLog":
        d = dict(data)
        d["decisions"] = [DecisionRecord(**x) for x in d.get("decisions", ())]
        d["takeovers"] = [tuple(x) for x in d.get("takeovers", ())]
        d["human_steps"] = [tuple(x) for x in d.get("human_steps", ())]
        return cls(**d)


def _share(flags: Sequence[bool | None]) -> float | None:
    scored = [f for f in flags if f is not None]
    return sum(scored) / len(scored) if scored else None


REFERENCES = ("paper", "authors' logs", "authors' logs, first attempts")  # the reference columns of Table 1


@dataclass(frozen=True)
class Metric:
    """One scenario metric: Table 1 row, CSV column and plot, computed from a scenario's task logs.

    ``scenario(tasks)`` gives the scenario's value (None where it does not apply); ``per_task``
    gives the metric's value for one task (Figure 7 and the claims average it over tasks), and
    ``task_column`` / ``task_format`` put that in ``tasks.csv``. ``robot_only`` metrics are None
    for the human alone. ``references`` holds, for each reference column of :data:`REFERENCES`,
    the value by condition (the paper's Table 1; the authors' published logs, AUTHORS-LOGS §2;
    the logs keeping each task's first completed attempt)."""

    key: str
    label: str
    unit: str  # "%" (a share, shown as a percentage), "s", "count" or "reward"
    definition: str
    scenario: Callable[[Sequence[TaskLog]], float | None]
    per_task: Callable[[TaskLog], float | None] | None = None
    task_column: str | None = None
    task_format: str = "{:.2f}"
    robot_only: bool = False
    references: Mapping[str, Mapping[str, float | None]] = field(default_factory=dict)
    plot: bool = False  # one of the panels of the ablation plots

    @property
    def percent(self) -> bool:
        return self.unit == "%"


def _pooled(stage: int, robots=("proactive", "reactive")):
    def compute(tasks):
        return _share([getattr(d, f"stage{stage}_correct") for t in tasks for d in t.decisions if d.robot in robots])
    return compute


def _mean_over_tasks(fn):
    def compute(tasks):
        values = [v for v in map(fn, tasks) if v is not None]
        return sum(values) / len(values) if values else None
    return compute


def estimation_accuracy(t: TaskLog) -> float | None:
    """The paper's "stage-1" row: the share of the task's decisions whose estimate equals the
    ground truth in the robot's own terms, over all states."""
    return _share([d.estimate == d.robot_truth for d in t.decisions])


def help_accepted(tasks: Sequence[TaskLog]) -> float | None:
    """The paper's "stage-2" row: the share of the robot's take-overs not answered by a stop gesture."""
    flags = [not refused for t in tasks for _, refused, *_ in t.takeovers]
    return sum(flags) / len(flags) if flags else None


def _ref(key: str) -> dict:
    """Metric ``key``'s reference values by column of :data:`REFERENCES` and condition
    (``reference_numbers.yaml``: table1)."""
    given = reference_numbers()["table1"].get(key, {})
    unknown = set(given) - set(REFERENCES)
    if unknown:
        raise ValueError(f"reference_numbers.yaml: table1.{key}: unknown column(s) {sorted(unknown)}; "
                         f"columns: {', '.join(REFERENCES)}")
    return {column: dict(given[column]) for column in REFERENCES if column in given}


METRICS: dict[str, Metric] = {m.key: m for m in (
    Metric("success_rate", "Success rate", "%", "share of the scenario's tasks whose product reached a green "
           "container", lambda ts: sum(t.outcome == "success" for t in ts) / len(ts),
           per_task=lambda t: float(t.outcome == "success"), task_column="success", task_format="{:.0f}",
           references=_ref("success_rate"), plot=True),
    Metric("warnings_per_scenario", "Warnings per scenario", "count", "the human's stop gestures over the scenario "
           "(the logs' published column marks robot steps in WarningReceived; their stop gestures number 1.6 and "
           "10.2)", lambda ts: sum(t.warnings for t in ts), per_task=lambda t: t.warnings, task_column="warnings",
           task_format="{:d}", references=_ref("warnings_per_scenario"),
           plot=True),
    Metric("mean_reward", "Reward per task", "reward", "mean over tasks of the sum of the robot's rewards "
           "R(a_k, truth_k+1)", lambda ts: sum(t.reward for t in ts) / len(ts), per_task=lambda t: t.reward,
           task_column="reward", robot_only=True,
           references=_ref("mean_reward"), plot=True),
    Metric("mean_task_duration_s", "Task duration (s)", "s", "mean time from task start to the tray event",
           lambda ts: sum(t.duration_s for t in ts) / len(ts), per_task=lambda t: t.duration_s,
           task_column="duration_s",
           references=_ref("mean_task_duration_s")),
    Metric("estimation_accuracy", "Estimation accuracy (the paper's stage-1 row)", "%",
           "per task, the share of the robot's decisions whose estimate (belief argmax, or the reactive robot's "
           "observed state) equals the ground truth in the robot's own terms, over all states; mean over the "
           "tasks with a decision", _mean_over_tasks(estimation_accuracy), per_task=estimation_accuracy,
           task_column="estimation_accuracy", task_format="{:.4f}", robot_only=True, references=_ref("estimation_accuracy")),
    Metric("help_accepted", "Take-overs accepted (the paper's stage-2 row)", "%",
           "the share of the robot's take-overs (grasps begun) not answered by a stop gesture",
           help_accepted, per_task=lambda t: help_accepted([t]), robot_only=True,
           references=_ref("help_accepted")),
    Metric("stage1_group_accuracy", "Stage-1 situations estimated exactly (ours)", "%",
           "over the proactive robot's decisions whose truth is a stage-1 situation {MayNotBeCapable, MayBeTired, "
           "NoFocus}, the share estimated exactly (pooled over the scenario); not the paper's stage-1 row",
           _pooled(1, ("proactive",)), per_task=lambda t: t.accuracy(1), task_column="stage1_group_accuracy",
           task_format="{:.4f}", references=_ref("stage1_group_accuracy")),
    Metric("stage2_help_judgement", "Stage-2 help judged right (ours)", "%",
           "over decisions whose truth is a stage-2 situation {NeedsToBeReminded, NeedsHelp, NoNeedHelp}, the share "
           "whose does-she-need-help judgement is right (pooled over the scenario); not the paper's stage-2 row",
           _pooled(2), per_task=lambda t: t.accuracy(2), task_column="stage2_help_judgement", task_format="{:.4f}",
           plot=True),
)}
TASK_ID_COLUMNS = ("index", "human_type", "outcome", "who_succeeded")
TAKEOVER_COLUMNS = ("takeovers", "first_takeover_s", "takeover_refused")


def scenario_metrics(tasks: Sequence[TaskLog], with_robot: bool = True) -> dict[str, float | None]:
    """Every registered metric of one scenario, by key."""
    if not tasks:
        raise ValueError("no tasks to summarise")
    return {k: (None if m.robot_only and not with_robot else m.scenario(tasks)) for k, m in METRICS.items()}



def task_columns() -> list[str]:
    """The columns of ``tasks.csv``: the task's identity, each metric's per-task column, its take-overs."""
    return list(TASK_ID_COLUMNS) + [m.task_column for m in METRICS.values() if m.task_column] + list(TAKEOVER_COLUMNS)


def task_row(t: TaskLog) -> dict:
    """One task as text for the CSV files. ``first_takeover_s``: when its first take-over was
    decided; ``takeover_refused``: whether a stop gesture answered that one (both empty without)."""
    row = {"index": t.index, "human_type": t.human_type, "outcome": t.outcome, "who_succeeded": t.who}
    for m in METRICS.values():
        if m.task_column:
            value = m.per_task(t)
            row[m.task_column] = "" if value is None else m.task_format.format(value)
    first = t.takeovers[0] if t.takeovers else None
    row.update(takeovers=len(t.takeovers), first_takeover_s="" if first is None else f"{first[0]:.2f}",
               takeover_refused="" if first is None else int(first[1]))
    return row


def write_summary(path: Path, header: Mapping, tasks: Sequence[TaskLog], with_robot: bool) -> dict:
    """The one writer of ``summary.json``: ``header`` (who ran what), the task count and every metric."""
    summary = {**header, "tasks": len(tasks), **scenario_metrics(tasks, with_robot)}
    Path(path).write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def write_run_record(folder: Path, header: Mapping, tasks: Sequence[TaskLog], with_robot: bool) -> dict:
    """The one record of a run, for a single run and every study's runs alike: ``tasks.json`` (every
    task log) and ``summary.json`` (:func:`write_summary`); returns the summary."""
    folder = Path(folder)
    (folder / "tasks.json").write_text(json.dumps([t.to_dict() for t in tasks]))
    return write_summary(folder / "summary.json", header, tasks, with_robot)
