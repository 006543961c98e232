"""HumanSimulator: the simulated worker (cobot_drake.collab.human) on the simulator clock.

Outputs the current step (action, true state, ground truth: for scoring only), the body joints
(45 numbers, the skeleton in the worker's frame) and the resolved steps of the current task."""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.har import JOINTS, Person, Repetition, pose
from cobot_drake.collab.human import Human
from cobot_drake.collab.messages import ArmStatus, HumanStep, TaskInfo
from cobot_drake.collab.metrics import proactive_truth, reactive_truth
from cobot_drake.collab.robots import Timing

from ._ports import CheapCopy, abstract_input, abstract_output, read, state_vector_output


@dataclass
class _State(CheapCopy):
    human: Human
    step: HumanStep
    grasp_ok: bool | None = None
    task: int = 0
    finished: int = 0  # last task whose outcome she has seen
    resolved: tuple[HumanStep, ...] = ()

    def _copy_mutable(self) -> None:
        self.human = copy.deepcopy(self.human)  # shares types; copies state, counters, rng


class HumanSimulator(LeafSystem):
    def __init__(self, human: Human, timing: Timing, person: Person, period: float):
        super().__init__()
        self.timing, self.person = timing, person
        abstract_input(self, "task_info", TaskInfo())
        abstract_input(self, "arm_status", ArmStatus())
        self.DeclareAbstractState(AbstractValue.Make(_State(human, HumanStep())))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._update)
        abstract_output(self, "human_step", HumanStep(), lambda s: s.step)
        abstract_output(self, "resolved_steps", (), lambda s: s.resolved)
        abstract_output(self, "finished_task", 0, lambda s: s.finished)
        state_vector_output(self, "joints", 3 * len(JOINTS), self._joints)

    def _begin(self, s: _State, t: float, number: int) -> None:
        h = s.human
        truth = proactive_truth(h.state, h.counters, h.type_name, h.trust)
        action = h.choose_action()
        s.grasp_ok = h.draw_grasp_success() if action == "graspAttempt" else None
        s.step = HumanStep(task=h.task, step=number, action=action, start_s=t,
                           duration_s=self.timing.human_duration(action, bool(s.grasp_ok)), state=h.state,
                           truth=truth, reactive_truth=reactive_truth(h.state, h.trust), type_name=h.type_name,
                           trust=h.trust, present=h.present and action != "walkAway",
                           repetition=Repetition.sample(h.rng))

    def _close(self, s: _State, placed_s=None) -> None:
        h = s.human
        if placed_s is not None:  # her product is in the green container: the task succeeded
            nxt = reactive_nxt = "GlobalSuccess"
        else:
            nxt = proactive_truth(h.state, h.counters, h.type_name, h.trust)
            reactive_nxt = reactive_truth(h.state, h.trust)
        s.step = replace(s.step, placed_s=placed_s, next_truth=nxt, next_reactive_truth=reactive_nxt)
        s.resolved = s.resolved + (s.step,)

    def _update(self, context, state):
        t = context.get_time()
        s = copy.deepcopy(context.get_abstract_state(0).get_value())
        info, arm = read(self, context, "task_info"), read(self, context, "arm_status")
        if info.running and info.index != s.task:
            s.human.start_task(info.index)
            s.task, s.resolved = info.index, ()
            self._begin(s, t, 1)
        elif s.task == info.index and info.outcome is not None and s.finished != info.index:
            s.human.set_outcome(info.outcome == "success")
            if s.step.next_truth is None:
                self._close(s)
            s.finished = info.index
        elif info.running and s.task == info.index and s.step.next_truth is None \
                and t >= s.step.start_s + s.step.duration_s - 1e-9:
            executed = arm.executed if (arm.task, arm.step) == (s.task, s.step.step) else None
            s.human.step(s.step.action, executed, s.grasp_ok)
            placed = t if s.step.action == "graspAttempt" and s.grasp_ok and not arm.grasping else None
            self._close(s, placed)
            if placed is None:
                self._begin(s, t, s.step.step + 1)
        state.get_mutable_abstract_state(0).set_value(s)

    def _joints(self, context, output):
        s = context.get_abstract_state(0).get_value()
        step = s.step
        since = max(0.0, context.get_time() - step.start_s)
        output.SetFromVector(pose(step.action, since, self.person, step.repetition).ravel())
