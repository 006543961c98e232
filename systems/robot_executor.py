"""RobotExecutor: turns robot decisions into arm motion (cobot_drake.collab.processes.ExecutorProcess)
and reports what was executed, whether the gripper holds the product and when it was released."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import ArmStatus, Decision, Recognized, TaskInfo
from cobot_drake.collab.processes import ExecutorProcess

from ._ports import abstract_input, abstract_output, abstract_state, process_update, state_vector_output


def desired_state(process: ExecutorProcess, state, t: float) -> np.ndarray:
    """The plant's desired state that executor ``state`` sends the arm at ``t``
    (:meth:`~cobot_drake.collab.processes.ExecutorProcess.commanded`): the arm's 8 joint positions
    (6 arm joints, both fingers), then 8 zero velocities."""
    q, finger = process.commanded(state, t)
    out = np.zeros(16)  # the plant reads it at every step: filled in place, not concatenated
    out[:6] = q
    out[6] = out[7] = finger
    return out


class RobotExecutor(LeafSystem):
    def __init__(self, process: ExecutorProcess, period: float):
        super().__init__()
        self.process = process
        self._still = (None, None)  # the last stored state seen still, and its pose: one tuple, read whole
        decision, recognized = abstract_input(self, "decision", Decision()), abstract_input(self, "recognized", Recognized())
        task_info = abstract_input(self, "task_info", TaskInfo())
        self.slot = k = abstract_state(self, process.new_state())
        process_update(self, period, k, lambda ctx, s: process.update(
            s, task_info.Eval(ctx), decision.Eval(ctx), recognized.Eval(ctx), ctx.get_time()),
            lambda ctx, s: process.quiet(s, task_info.Eval(ctx), decision.Eval(ctx), ctx.get_time()))
        abstract_output(self, "arm_status", ArmStatus(), lambda s: s.status, k)
        abstract_output(self, "executed_actions", (), lambda s: s.executed, k)
        state_vector_output(self, "arm_desired_state", 16, self._desired)

    def joint_positions(self, state, t: float) -> np.ndarray:
        """The arm's 8 joint positions (6 arm joints, both fingers) that ``state`` wants at ``t``."""
        return desired_state(self.process, state, t)[:8]

    def initial_joint_positions(self) -> np.ndarray:
        """Where the executor first wants the arm: the plant's default pose, so the run starts still."""
        return self.joint_positions(self.process.new_state(), 0.0)

    def _desired(self, context, output):
        """The plant reads it at every step. Once a stored state's arm is still
        (:meth:`~cobot_drake.collab.processes.ExecutorProcess.still`), its pose is kept for that
        state: a stored state never changes, so the kept pose is the one computed again would be."""
        s, t = self.slot.get(context), context.get_time()
        still, pose = self._still
        if s is not still:
            value = desired_state(self.process, s, t)
            if not self.process.still(s, t):
                output.SetFromVector(value)
                return
            self._still, pose = (s, value), value
        output.SetFromVector(pose)
