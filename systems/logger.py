"""ScenarioLogger: turns what the systems report into per-task logs (cobot_drake.collab.task.task_log).

Like a log sink it keeps its records on the Python object, outside the context: build a fresh
diagram for each run (rebuilding is also what makes runs reproducible)."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import ProductStatus, TaskInfo
from cobot_drake.collab.metrics import TaskLog
from cobot_drake.collab.task import logged_through, task_log

from ._ports import abstract_input, read


class ScenarioLogger(LeafSystem):
    def __init__(self, period: float, robot_kind: str | None, reward_fn=None, on_task=None):
        super().__init__()
        self.robot_kind, self.reward_fn, self.on_task = robot_kind, reward_fn, on_task
        self.tasks: list[TaskLog] = []
        abstract_input(self, "task_info", TaskInfo())
        abstract_input(self, "product_status", ProductStatus())
        abstract_input(self, "resolved_steps", ())
        abstract_input(self, "finished_task", 0)
        abstract_input(self, "decisions", ())
        abstract_input(self, "executed_actions", ())
        self.DeclarePeriodicPublishEvent(period, 0.0, self._publish)

    def _publish(self, context):
        finished = read(self, context, "finished_task")
        if logged_through(self.tasks, finished):
            return
        log = task_log(finished, *(read(self, context, n) for n in ("task_info", "product_status", "resolved_steps",
                                                                      "decisions", "executed_actions")),
                       context.get_time(), self.robot_kind, self.reward_fn)
        self.tasks.append(log)
        if self.on_task:
            self.on_task(log)
