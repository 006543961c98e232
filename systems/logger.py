"""ScenarioLogger: turns what the systems report into per-task logs (cobot_drake.collab.task.task_log).

Its records are its abstract state, held in the Context like every system's: one diagram simulated
twice from fresh Contexts logs the same tasks twice (:meth:`ScenarioLogger.tasks`)."""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import ProductStatus, TaskInfo
from cobot_drake.collab.metrics import TaskLog
from cobot_drake.collab.task import CheapCopy, logged_through, task_log

from ._ports import abstract_input, abstract_state, process_update


@dataclass
class LoggerState(CheapCopy):
    tasks: tuple[TaskLog, ...] = ()  # a finished task's log is never changed: copies share them


class ScenarioLogger(LeafSystem):
    def __init__(self, period: float, robot_kind: str, reward_fn=None, on_task=None):
        """``on_task(log)`` is called as each task's log is made."""
        super().__init__()
        self.robot_kind, self.reward_fn, self.on_task = robot_kind, reward_fn, on_task
        self._task_info = abstract_input(self, "task_info", TaskInfo())
        self._product = abstract_input(self, "product_status", ProductStatus())
        self._steps = abstract_input(self, "resolved_steps", ())
        self._finished = abstract_input(self, "finished_task", 0)
        self._decisions = abstract_input(self, "decisions", ())
        self._executed = abstract_input(self, "executed_actions", ())
        # an update at a tick reads what a publish at that tick would: the context before its updates
        self.slot = abstract_state(self, LoggerState())
        process_update(self, period, self.slot, self._log,
                       lambda ctx, s: logged_through(s.tasks, self._finished.Eval(ctx)))

    def tasks(self, context) -> tuple[TaskLog, ...]:
        """The tasks logged so far in the diagram's root ``context``."""
        return self.slot.get(self.GetMyContextFromRoot(context)).tasks

    def _log(self, context, s: LoggerState):
        finished = self._finished.Eval(context)
        if logged_through(s.tasks, finished):
            return
        log = task_log(finished, self._task_info.Eval(context), self._product.Eval(context), self._steps.Eval(context),
                       self._decisions.Eval(context), self._executed.Eval(context), context.get_time(),
                       self.robot_kind, self.reward_fn)
        s.tasks = s.tasks + (log,)
        if self.on_task:
            self.on_task(log)
