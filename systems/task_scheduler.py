"""TaskScheduler: the task rules' scheduler (cobot_drake.collab.task.Scheduler) on the simulator
clock: task index, start time and outcome; its monitor ends the scenario."""

from __future__ import annotations

from pydrake.systems.framework import EventStatus, LeafSystem

from cobot_drake.collab.messages import ProductStatus, TaskInfo
from cobot_drake.collab.task import Scheduler, SchedulerState, TaskRules

from ._ports import abstract_input, abstract_output, abstract_state, process_update


class TaskScheduler(LeafSystem):
    def __init__(self, rules: TaskRules, period: float):
        super().__init__()
        self.rules, self.process = rules, Scheduler(rules)
        product_status = abstract_input(self, "product_status", ProductStatus())
        self.slot = k = abstract_state(self, SchedulerState())
        process_update(self, period, k, lambda ctx, s: self.process.update(s, product_status.Eval(ctx), ctx.get_time()),
                       lambda ctx, s: self.process.quiet(s, product_status.Eval(ctx), ctx.get_time()))
        abstract_output(self, "task_info", TaskInfo(), lambda s: s.info, k)

    def monitor(self, context):
        """For Simulator.set_monitor: end the run cleanly once every task has ended."""
        own = self.GetMyContextFromRoot(context)
        if self.process.finished(self.slot.get(own), own.get_time()):
            return EventStatus.ReachedTermination(self, f"all {self.rules.n_tasks} tasks ended")
        return EventStatus.DidNothing()
