"""RobotPlanner: the proactive (POMDP belief + a planner) or reactive (rules + MDP) robot
(cobot_drake.collab.processes.PlannerProcess). Once per recognised human step it folds in the
observation and picks an action; outputs the decision, the belief and the decisions of the task."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import ArmStatus, Decision, ProductStatus, Recognized, TaskInfo
from cobot_drake.collab.processes import PlannerProcess, PlannerState

from ._ports import abstract_input, abstract_output, process_update, read, state_vector_output


class RobotPlanner(LeafSystem):
    def __init__(self, robot, period: float):
        super().__init__()
        self.states = tuple(robot.situations)  # the belief port is over situations (phases summed out)
        self.n_states = len(self.states)
        abstract_input(self, "recognized", Recognized())
        abstract_input(self, "product_status", ProductStatus())
        abstract_input(self, "task_info", TaskInfo())
        abstract_input(self, "arm_status", ArmStatus())
        self.DeclareAbstractState(AbstractValue.Make(PlannerState(robot)))
        process_update(self, period, lambda ctx, s: PlannerProcess.update(
            s, *(read(self, ctx, n) for n in ("task_info", "recognized", "product_status", "arm_status")),
            ctx.get_time()))
        abstract_output(self, "decision", Decision(), lambda s: s.decision)
        abstract_output(self, "decisions", (), lambda s: s.decisions)
        state_vector_output(self, "belief", self.n_states, self._belief)

    def _belief(self, context, output):
        output.SetFromVector(np.asarray(context.get_abstract_state(0).get_value().robot.situation_belief))
