"""RobotPlanner: the proactive (POMDP belief + DESPOT or offline policy) or reactive (rules +
MDP) robot. Once per recognised human step it folds in the observation and picks an action;
outputs the decision, the belief and the decisions of the current task."""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import ArmStatus, Decision, ProductStatus, Recognized, TaskInfo
from cobot_drake.collab.observation import Observation

from ._ports import CheapCopy, abstract_input, abstract_output, read, state_vector_output


@dataclass
class _State(CheapCopy):
    robot: object
    task: int = 0
    decision: Decision = Decision()
    decisions: tuple[Decision, ...] = ()

    def _copy_mutable(self) -> None:
        self.robot = copy.deepcopy(self.robot)  # copies belief / rule state; shares model and planner


class RobotPlanner(LeafSystem):
    def __init__(self, robot, period: float):
        super().__init__()
        self.states = tuple(robot.situations)  # the belief port is over situations (phases summed out)
        self.n_states = len(self.states)
        abstract_input(self, "recognized", Recognized())
        abstract_input(self, "product_status", ProductStatus())
        abstract_input(self, "task_info", TaskInfo())
        abstract_input(self, "arm_status", ArmStatus())
        self.DeclareAbstractState(AbstractValue.Make(_State(robot)))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._update)
        abstract_output(self, "decision", Decision(), lambda s: s.decision)
        abstract_output(self, "decisions", (), lambda s: s.decisions)
        state_vector_output(self, "belief", self.n_states, self._belief)

    def _update(self, context, state):
        s = copy.deepcopy(context.get_abstract_state(0).get_value())
        info = read(self, context, "task_info")
        if info.running and info.index != s.task:
            s.robot.reset()
            s.task, s.decisions = info.index, ()
        rec = read(self, context, "recognized")
        fresh = (rec.task, rec.step) != (s.decision.task, s.decision.step)
        if info.running and rec.task == info.index and rec.step > 0 and fresh:
            arm = read(self, context, "arm_status")
            if (arm.task, arm.step) == (s.decision.task, s.decision.step):
                s.robot.executed(arm.executed)  # the action actually executed for the last decision
            product = read(self, context, "product_status")
            tray = product.tray if product.task == info.index else "none"
            obs = Observation(rec.gesture, rec.detected, tray, rec.confidence)
            estimate = s.robot.observe(obs, context.get_time() - info.start_s)
            action = s.robot.decide()
            belief = tuple(float(x) for x in s.robot.situation_belief)
            s.decision = Decision(info.index, rec.step, action, estimate, obs.name, belief, s.robot.planned,
                                  context.get_time())
            s.decisions = s.decisions + (s.decision,)
        state.get_mutable_abstract_state(0).set_value(s)

    def _belief(self, context, output):
        output.SetFromVector(np.asarray(context.get_abstract_state(0).get_value().robot.situation_belief))
