"""HumanSimulator: the simulated worker (cobot_drake.collab.processes.HumanProcess) on the simulator clock.

Outputs what a camera sees (``body``: a step began, she is there, she placed the product; and the
``joints``, 45 numbers, the skeleton in the worker's frame) apart from the ground truth
(``ground_truth``: the current step with her state, type and the robot-view truths;
``resolved_steps`` and ``finished_task``), which only the logger and the display read."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.har import JOINTS
from cobot_drake.collab.human import Human
from cobot_drake.collab.messages import ArmStatus, BodyView, HumanStep, TaskInfo
from cobot_drake.collab.processes import HumanProcess, HumanState

from ._ports import abstract_input, abstract_output, abstract_state, process_update, state_vector_output


class HumanSimulator(LeafSystem):
    def __init__(self, process: HumanProcess, human: Human, period: float):
        super().__init__()
        self.process = process
        task_info, arm_status = abstract_input(self, "task_info", TaskInfo()), abstract_input(self, "arm_status", ArmStatus())
        self.slot = k = abstract_state(self, HumanState(human))
        process_update(self, period, k, lambda ctx, s: process.update(s, task_info.Eval(ctx), arm_status.Eval(ctx),
                                                                      ctx.get_time()),
                       lambda ctx, s: process.quiet(s, task_info.Eval(ctx), ctx.get_time()))
        abstract_output(self, "body", BodyView(), process.body, k)
        abstract_output(self, "ground_truth", HumanStep(), lambda s: s.step, k)
        abstract_output(self, "resolved_steps", (), lambda s: s.resolved, k)
        abstract_output(self, "finished_task", 0, lambda s: s.finished, k)
        state_vector_output(self, "joints", 3 * len(JOINTS), self._joints)

    def _joints(self, context, output):
        output.SetFromVector(self.process.joints(self.slot.get(context),
                                                 context.get_time()))
