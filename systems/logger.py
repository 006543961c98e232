"""ScenarioLogger: turns what the systems report into per-task logs (cobot_drake.collab.metrics).

Like a log sink it keeps its records on the Python object, outside the context: build a fresh
diagram for each run (rebuilding is also what makes runs reproducible)."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import ProductStatus, TaskInfo
from cobot_drake.collab.metrics import Decision, TaskLog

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
        if finished == 0 or (self.tasks and self.tasks[-1].index >= finished):
            return
        info, product = read(self, context, "task_info"), read(self, context, "product_status")
        steps = [s for s in read(self, context, "resolved_steps") if s.task == finished]
        decisions = {d.step: d for d in read(self, context, "decisions") if d.task == finished}
        executed = dict(read(self, context, "executed_actions")) if decisions else {}
        end = product.event_s if product.task == finished and product.event_s is not None else context.get_time()
        log = TaskLog(index=finished, human_type=steps[0].type_name if steps else "normal",
                      outcome=info.outcome if info.index == finished else product.tray.replace("none", "fail"),
                      who=info.who if info.index == finished else "none", duration_s=end - info.start_s)
        for s in steps:
            log.state_time_s[s.state] = log.state_time_s.get(s.state, 0.0) + \
                max(0.0, min(s.start_s + s.duration_s, end) - s.start_s)
            log.warnings += s.action == "warnRobot"
            d = decisions.get(s.step)
            if d is None or self.robot_kind is None:
                continue
            action = executed.get(s.step, d.action)
            nxt = s.next_truth if self.robot_kind == "proactive" else s.next_reactive_truth
            log.decisions.append(Decision(d.time_s - info.start_s, s.state, s.truth, d.estimate, self.robot_kind,
                                          d.observation, action, self.reward_fn(action, nxt)))
        self.tasks.append(log)
        if self.on_task:
            self.on_task(log)
