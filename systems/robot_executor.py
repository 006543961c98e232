"""RobotExecutor: turns robot decisions into arm motion with the models' durations
(cobot_drake.collab.robots.ArmSchedule, cobot_drake.collab.arm_motion) and reports what was
executed, whether the gripper holds the product and when it was released."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab import arm_motion
from cobot_drake.collab.messages import ArmStatus, Decision, Recognized, TaskInfo
from cobot_drake.collab.robots import ArmSchedule, Timing

from ._ports import CheapCopy, abstract_input, abstract_output, read, state_vector_output


@dataclass
class _State(CheapCopy):
    arm: ArmSchedule
    task: int = 0
    status: ArmStatus = ArmStatus()
    motion: str = "idle"
    motion_start: float = 0.0
    planning_s: float = 0.0
    start_q: np.ndarray = field(default_factory=arm_motion.HOME.copy)
    executed: tuple[tuple[int, str], ...] = ()  # (step, executed action) this task

    def _copy_mutable(self) -> None:
        self.arm = copy.copy(self.arm)


class RobotExecutor(LeafSystem):
    def __init__(self, timing: Timing, period: float):
        super().__init__()
        self.timing = timing
        abstract_input(self, "decision", Decision())
        abstract_input(self, "recognized", Recognized())
        abstract_input(self, "task_info", TaskInfo())
        self.DeclareAbstractState(AbstractValue.Make(_State(ArmSchedule(timing))))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._update)
        abstract_output(self, "arm_status", ArmStatus(), lambda s: s.status)
        abstract_output(self, "executed_actions", (), lambda s: s.executed)
        state_vector_output(self, "arm_desired_state", 16, self._desired)

    def _q(self, s: _State, t: float):
        return arm_motion.arm_positions(s.motion, t - s.motion_start, self.timing, s.planning_s, s.start_q)

    def _update(self, context, state):
        t = context.get_time()
        s = copy.deepcopy(context.get_abstract_state(0).get_value())
        info, d = read(self, context, "task_info"), read(self, context, "decision")
        if info.running and info.index != s.task:
            s.arm.reset()
            s.task, s.executed = info.index, ()
            s.start_q, s.motion, s.motion_start = self._q(s, t)[0], "cancel", t  # retreat home
            s.status = ArmStatus(task=info.index)
        if info.running and d.task == info.index and d.step > 0 and d.step != s.status.step:
            rec = read(self, context, "recognized")
            warned = (rec.task, rec.step) == (d.task, d.step) and rec.gesture == "warnRobot"
            was_grasping = s.arm.grasping
            executed = s.arm.start(d.action, t, warned)
            if executed != "idle" and not (executed == "grasp" and was_grasping):
                s.start_q = self._q(s, t)[0]
                s.motion, s.motion_start = executed, t
                if executed == "grasp":
                    s.planning_s = s.arm.grasp_motion_start - s.arm.grasp_start
                elif executed == "point":
                    s.planning_s = s.arm.busy_until - t - self.timing.point
                else:
                    s.planning_s = 0.0
            s.executed = s.executed + ((d.step, executed),)
            s.status = ArmStatus(d.task, d.step, executed, s.arm.grasping, s.arm.holds_product(t), s.status.released_s,
                                 s.arm.busy_until)
        if s.arm.grasping and info.running:
            released = s.status.released_s
            if released is None and t >= s.arm.release_time:
                released = t
            s.status = ArmStatus(s.status.task, s.status.step, s.status.executed, True, s.arm.holds_product(t), released,
                                 s.arm.busy_until)
        state.get_mutable_abstract_state(0).set_value(s)

    def _desired(self, context, output):
        s = context.get_abstract_state(0).get_value()
        q, finger = self._q(s, context.get_time())
        output.SetFromVector(np.concatenate([q, [finger, finger], np.zeros(8)]))
