"""TaskScheduler: task index, start time and t_max by the simulator clock; ends each task on the
tray sensors and the scenario after N tasks (its monitor returns ReachedTermination)."""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import EventStatus, LeafSystem

from cobot_drake.collab.messages import ProductStatus, TaskInfo

from ._ports import CheapCopy, abstract_input, abstract_output, read, state_vector_output


@dataclass
class _State(CheapCopy):
    info: TaskInfo
    ended_at: float | None = None


class TaskScheduler(LeafSystem):
    def __init__(self, n_tasks: int, t_max: float, period: float, gap_s: float = 1.0, belt_speed: float = 0.5):
        super().__init__()
        self.n_tasks, self.t_max, self.gap_s, self.belt_speed = n_tasks, t_max, gap_s, belt_speed
        abstract_input(self, "product_status", ProductStatus())
        self.DeclareAbstractState(AbstractValue.Make(_State(TaskInfo())))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._update)
        abstract_output(self, "task_info", TaskInfo(), lambda s: s.info)
        state_vector_output(self, "belt_speed", 1, self._belt)

    def _update(self, context, state):
        t = context.get_time()
        s = copy.copy(context.get_abstract_state(0).get_value())
        info = s.info
        product = read(self, context, "product_status")
        if info.index == 0:
            s.info = TaskInfo(index=1, start_s=t, running=True)
        elif info.running and product.task == info.index and product.tray != "none":
            who = {"green_human": "human", "green_robot": "robot"}.get(product.where, "none")
            s.info = TaskInfo(info.index, info.start_s, False, "success" if product.tray == "success" else "fail", who,
                              done=info.index >= self.n_tasks)
            s.ended_at = t
        elif not info.running and not info.done and s.ended_at is not None and t >= s.ended_at + self.gap_s:
            s.info = TaskInfo(index=info.index + 1, start_s=t, running=True)
            s.ended_at = None
        state.get_mutable_abstract_state(0).set_value(s)

    def _belt(self, context, output):
        info = context.get_abstract_state(0).get_value().info
        late = info.running and context.get_time() >= info.start_s + self.t_max
        output.SetFromVector(np.array([self.belt_speed if late else 0.0]))

    def monitor(self, context):
        """For Simulator.set_monitor: end the run cleanly once every task has ended."""
        own = self.GetMyContextFromRoot(context)
        s = own.get_abstract_state(0).get_value()
        # let the last task settle (the human and the logger see its end a tick or two later)
        if s.info.done and own.get_time() >= s.ended_at + self.gap_s:
            return EventStatus.ReachedTermination(self, f"all {self.n_tasks} tasks ended")
        return EventStatus.DidNothing()
