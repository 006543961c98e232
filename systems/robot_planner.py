"""RobotPlanner: the proactive (POMDP belief + a planner) or reactive (rules + MDP) robot
(cobot_drake.collab.processes.PlannerProcess). Once per recognised human step it folds in the
observation and picks an action; outputs the decision, the belief and the decisions of the task."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import ArmStatus, Decision, ProductStatus, Recognized, TaskInfo
from cobot_drake.collab.processes import PlannerProcess, PlannerState

from ._ports import abstract_input, abstract_output, abstract_state, process_update, state_vector_output


class RobotPlanner(LeafSystem):
    def __init__(self, robot, period: float):
        super().__init__()
        self.states = tuple(robot.situations)  # the belief port is over situations (phases summed out)
        self.robot_kind = robot.kind
        self.n_states = len(self.states)
        recognized = abstract_input(self, "recognized", Recognized())
        product_status = abstract_input(self, "product_status", ProductStatus())
        task_info = abstract_input(self, "task_info", TaskInfo())
        arm_status = abstract_input(self, "arm_status", ArmStatus())
        self.slot = k = abstract_state(self, PlannerState(robot))
        process_update(self, period, k, lambda ctx, s: PlannerProcess.update(
            s, task_info.Eval(ctx), recognized.Eval(ctx), product_status.Eval(ctx), arm_status.Eval(ctx),
            ctx.get_time()), lambda ctx, s: PlannerProcess.quiet(s, task_info.Eval(ctx), recognized.Eval(ctx),
                                                                 ctx.get_time()))
        abstract_output(self, "decision", Decision(), lambda s: s.decision, k)
        abstract_output(self, "decisions", (), lambda s: s.decisions, k)
        state_vector_output(self, "belief", self.n_states, self._belief)

    def _belief(self, context, output):
        output.SetFromVector(np.asarray(self.slot.get(context).robot.situation_belief))
