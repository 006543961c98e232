"""The task rules, in plain Python, one tick at a time: each task rule exists once, here, and the
cell's processes (:mod:`.processes`) and the plant-free runner (:mod:`.episode`) call it.

* :class:`Scheduler`: a task starts 1 s after the last one ended, and ends at the first tray
  event; the belt restarts at t_max; the scenario ends once every task has ended.
* :class:`Product`: the product's place (belt, gripper, a container) and its tray event: her
  successful grasp puts it in her green container unless the arm holds it; the robot's release
  puts it in the robot's green container; a cancelled take-over puts it back on the belt; on the
  belt at t_max + drop time it falls into the red container.
* :func:`task_log`: a finished task's log from its steps and decisions."""

from __future__ import annotations

import copy
from dataclasses import dataclass

from ..pomdp.copying import shallow_copy
from .messages import ArmStatus, BodyView, ProductStatus, TaskInfo
from .metrics import DecisionRecord, TaskLog
from .timing import Timing


WHO = {"green_human": "human", "green_robot": "robot"}  # which green container, who succeeded


class CheapCopy:
    """Mixin for process states. A state stored in a Context is never changed: an update changes
    a :meth:`thaw` of it and stores that. So a copy of it (``copy.deepcopy``, as a port's value is
    copied) shares the stored object, and a Context's history shares what its states leave alone
    (the systems store them by key; a Context's clone holds forks of them:
    :class:`cobot_drake.systems._ports.StateSlot`). Messages are frozen, so a thaw only
    duplicates what :meth:`_copy_mutable` says. A run starts from a :meth:`fork` of the state a
    system declares, which shares nothing a run changes (random generators, what a robot learns),
    so one diagram simulated twice from fresh Contexts gives the same results."""

    def __deepcopy__(self, memo):
        return self  # never changed once stored (the class docstring)

    def thaw(self):
        """A copy to change, sharing what the change leaves alone."""
        twin = shallow_copy(self)
        twin._copy_mutable()
        return twin

    def _copy_mutable(self) -> None:
        pass

    def fork(self):
        """An independent copy to start a run from (default: every field deep-copied; a field
        whose copy would be cheap says how to fork it in :meth:`_fork`)."""
        twin = shallow_copy(self)
        twin._fork({})
        return twin

    def _fork(self, memo) -> None:
        self.__dict__.update(copy.deepcopy(dict(self.__dict__), memo))


@dataclass(frozen=True)
class TaskRules:
    """The numbers of the task: how many tasks, the timing (t_max, drop time), the pause between
    tasks and the belt's speed once t_max has passed (the cell derives it from the layout and the
    drop time: :meth:`.layout.Layout.belt_speed`)."""

    n_tasks: int
    timing: Timing
    gap_s: float = 1.0
    belt_speed: float | None = None  # m/s; only the drawn product moves with it

    def drop_time(self, start_s: float) -> float:
        """When an unattended product reaches the red container."""
        return start_s + self.timing.t_max + self.timing.drop_after


# --- task scheduler ---------------------------------------------------------------------------
@dataclass
class SchedulerState(CheapCopy):
    info: TaskInfo = TaskInfo()
    ended_at: float | None = None


class Scheduler:
    def __init__(self, rules: TaskRules):
        self.rules = rules

    def update(self, s: SchedulerState, product: ProductStatus, t: float) -> None:
        info = s.info
        if info.index == 0:
            s.info = TaskInfo(index=1, start_s=t, running=True)
        elif self._tray_event(info, product):
            s.info = TaskInfo(info.index, info.start_s, False, "success" if product.tray == "success" else "fail",
                              WHO.get(product.where, "none"), done=info.index >= self.rules.n_tasks)
            s.ended_at = t
        elif self._next_due(s, t):
            s.info = TaskInfo(index=info.index + 1, start_s=t, running=True)
            s.ended_at = None


    def quiet(self, s: SchedulerState, product: ProductStatus, t: float) -> bool:
        """True only if :meth:`update` would change nothing (none of its conditions holds)."""
        return not (s.info.index == 0 or self._tray_event(s.info, product) or self._next_due(s, t))

    @staticmethod
    def _tray_event(info: TaskInfo, product: ProductStatus) -> bool:
        """The running task's product has reached a container."""
        return info.running and product.task == info.index and product.tray != "none"

    def _next_due(self, s: SchedulerState, t: float) -> bool:
        """The pause after an ended task (not the last) is over."""
        info = s.info
        return not info.running and not info.done and s.ended_at is not None and t >= s.ended_at + self.rules.gap_s

    def finished(self, s: SchedulerState, t: float) -> bool:
        """Every task has ended, and the last one has settled (the human and the logger see its
        end a tick or two later)."""
        return s.info.done and t >= s.ended_at + self.rules.gap_s


# --- the product ------------------------------------------------------------------------------
class Product:
    def __init__(self, rules: TaskRules):
        self.rules = rules

    def update(self, p: ProductStatus, info: TaskInfo, body: BodyView, arm: ArmStatus, t: float) -> ProductStatus:
        """The product's status after this tick."""
        if info.running and p.task != info.index:
            return ProductStatus(info.index, "belt")
        if not (info.running and p.tray == "none"):
            return p
        if body.task == info.index and body.placed_s is not None and p.where == "belt":
            return ProductStatus(p.task, "green_human", "success", t)
        if arm.task == info.index and arm.released_s is not None and p.where == "gripper":
            return ProductStatus(p.task, "green_robot", "success", t)
        if arm.task == info.index and arm.holds and p.where == "belt":
            return ProductStatus(p.task, "gripper")
        if p.where == "gripper" and not (arm.task == info.index and arm.holds):
            return ProductStatus(p.task, "belt")  # the take-over was cancelled: back on the belt
        if t >= self.rules.drop_time(info.start_s) - 1e-9 and p.where == "belt":
            return ProductStatus(p.task, "red", "fail", t)
        return p


# --- the log of a finished task ---------------------------------------------------------------
def task_log(finished: int, info: TaskInfo, product: ProductStatus, steps, decisions, executed, t: float,
             robot_kind: str | None, reward_fn) -> TaskLog:
    """The log of task ``finished`` from its resolved human steps, the robot's decisions and the
    actions the arm executed for them: outcome and who from the scheduler, duration to the tray
    event, time per human state (clipped at the event), stop gestures, and each decision with the
    robot's reward R(a, truth after the step)."""
    steps = [s for s in steps if s.task == finished]
    if not steps:
        raise RuntimeError(f"task {finished} ended with no human step")
    decisions = {d.step: d for d in decisions if d.task == finished}
    executed = dict(executed) if decisions else {}
    end = product.event_s if product.task == finished and product.event_s is not None else t
    log = TaskLog(index=finished, human_type=steps[0].type_name,
                  outcome=info.outcome if info.index == finished else product.tray.replace("none", "fail"),
                  who=info.who if info.index == finished else "none", duration_s=end - info.start_s,
                  trust=steps[0].trust)
    for s in steps:
        log.state_time_s[s.state] = log.state_time_s.get(s.state, 0.0) + \
            max(0.0, min(s.start_s + s.duration_s, end) - s.start_s)
        log.warnings += s.action == "warnRobot"
        d = decisions.get(s.step)
        if d is None or robot_kind is None:
            continue
        action = executed.get(s.step, d.action)
        nxt = s.next_truth if robot_kind == "proactive" else s.next_reactive_truth
        own = s.truth if robot_kind == "proactive" else s.reactive_truth
        log.decisions.append(DecisionRecord(d.time_s - info.start_s, s.state, s.truth, d.estimate, robot_kind,
                                            d.observation, action, reward_fn(action, nxt), s.action, own))
    log.takeovers = _takeovers(steps, decisions, executed, info.start_s)
    if decisions:
        log.learned = [list(x) for x in decisions[max(decisions)].learned]
    log.human_steps = [(s.state, s.action, s.start_s - info.start_s, min(s.start_s + s.duration_s, end) - s.start_s)
                       for s in steps]
    return log


def _takeovers(steps, decisions, executed, start_s: float) -> list[tuple[float, bool, str]]:
    """Each take-over of the task (a grasp begun, not one continued) as (its decision's time into
    the task, whether she refused it: the first answer she gave from its step on, her state then)."""
    out, previous = [], None
    answers = [(s.step, s.reaction) for s in steps if s.reaction is not None]
    for s in steps:
        d = decisions.get(s.step)
        if d is None:
            continue
        action = executed.get(s.step, d.action)
        if action == "grasp" and previous != "grasp":
            answer = next((r for n, r in answers if n >= s.step), None)
            out.append((d.time_s - start_s, answer == "refused", s.state))
        previous = action
    return out


def logged_through(logs: list[TaskLog], finished: int) -> bool:
    """Whether task ``finished`` (0: none yet) is already in ``logs``."""
    return finished == 0 or bool(logs and logs[-1].index >= finished)
