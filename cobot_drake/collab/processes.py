"""The cell's processes, in plain Python, one tick at a time.

Each process is the logic of one system of the Drake diagram (``systems/``): a small state
object and an ``update(state, inputs..., t)`` that changes that state in place, a ``quiet`` test
of whether a tick's update would change nothing (the same conditions, read from the functions
below), plus functions for what its output ports show. The LeafSystems only translate ports to these calls, and the
plant-free runner (:mod:`.episode`) ticks the same processes in the diagram's order.

* :class:`HumanProcess`: one human step after another (action, grasp outcome, duration), each
  resolved by :meth:`.human.Human.step` against what the arm executed during it, and the
  ground truth of every step.
* :class:`RecognizerProcess`, :class:`PlannerProcess`, :class:`ExecutorProcess`: HAR, the robot's
  decision once per recognised step, and the arm's execution rules (:class:`.arm_schedule.ArmSchedule`)."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, replace

import numpy as np

from ..pomdp.copying import shallow_copy
from . import arm_motion
from .arm_schedule import ArmSchedule
from .ground_truth import proactive_truth, reactive_truth
from .har import JOINTS, GestureClassifier, Person, Repetition, pose
from .human import Human
from .messages import ArmStatus, BodyView, Decision, HumanStep, ProductStatus, Recognized, TaskInfo
from .observation import Observation
from .robots import Robot
from .task import CheapCopy
from .timing import Timing


# --- when a tick has work: each condition once, read by a process's update and by its quiet test
def _new_task(s, info: TaskInfo) -> bool:
    """A task has started that ``s`` (a process's state with its ``task``) has not."""
    return info.running and info.index != s.task


def _step_over(s: HumanState, info: TaskInfo, t: float) -> bool:
    """Her current step of the running task has lasted its length."""
    return info.running and s.task == info.index and t >= s.step.start_s + s.step.duration_s - 1e-9


def _outcome_unseen(s: HumanState, info: TaskInfo) -> bool:
    return s.task == info.index and info.outcome is not None and s.finished != info.index


def _end_unseen(s: PlannerState, info: TaskInfo) -> bool:
    return info.outcome is not None and s.task == info.index and s.ended != info.index


def _fresh_recognition(s: PlannerState, info: TaskInfo, rec: Recognized) -> bool:
    return info.running and rec.task == info.index and rec.step > 0 \
        and (rec.task, rec.step) != (s.decision.task, s.decision.step)


def _last_chance_reached(s: PlannerState, info: TaskInfo, t: float) -> bool:
    """The robot's last chance into the task has come since its last decision of the task."""
    last_chance = s.robot.last_chance_s
    return info.running and last_chance is not None and s.decision.task == info.index \
        and t - info.start_s >= last_chance - 1e-9 and s.decision.time_s - info.start_s < last_chance - 1e-9


def _new_decision(s: ExecutorState, info: TaskInfo, d: Decision) -> bool:
    return info.running and d.task == info.index and d.step > 0 and (d.step, d.serial) != (s.status.step,
                                                                                           s.status.serial)


def _grasp_going_on(s: ExecutorState, info: TaskInfo) -> bool:
    return s.arm.grasping and info.running


def _grasp_status(s: ExecutorState, t: float) -> tuple[bool, float | None]:
    """(whether the gripper holds the product, when it released it) during a grasp, at ``t``."""
    released = s.status.released_s
    if released is None and t >= s.arm.release_time:
        released = t
    return s.arm.holds_product(t), released


# --- the human --------------------------------------------------------------------------------
@dataclass
class HumanState(CheapCopy):
    human: Human
    step: HumanStep = HumanStep()
    grasp_ok: bool | None = None
    task: int = 0
    finished: int = 0  # last task whose outcome she has seen
    resolved: tuple[HumanStep, ...] = ()
    answered: float | None = None  # the start of the last take-over she answered
    held: tuple | None = None  # (placed, executed, reaction): a resolved step she prolongs until her stop gesture

    def _copy_mutable(self) -> None:
        self.human = self.human.__deepcopy__(None)  # shares types and generators; copies state, counters

    def _fork(self, memo) -> None:
        self.human = self.human.fork(memo)


class HumanProcess:
    """The simulated worker on the clock: a step begins when the last one ends; it is resolved
    against what the arm executed for it; the tray event ends the task (and her last step).

    The order of events at a step's end is a rule of the task: a take-over decided while her grasp
    is in flight lets the grasp land unless the arm has lifted the product first, and she answers it
    from her next state. When she refuses a take-over, her stop gesture starts once her reaction
    delay has passed: the step she was in lasts until then (she watches the arm), unless a row of
    idling comes first (her reaction model's lead-in)."""

    def __init__(self, timing: Timing, person: Person):
        self.timing, self.person = timing, person

    def _truths(self, h: Human) -> tuple[str, str]:
        return proactive_truth(h.state, h.counters, h.type.truth, h.trust), reactive_truth(h.state, h.trust)

    def _begin(self, s: HumanState, t: float, number: int) -> None:
        h = s.human
        truth, reactive = self._truths(h)
        action = h.choose_action(t, number)
        s.grasp_ok = h.draw_grasp_success() if action == "graspAttempt" else None
        duration = self.timing.draw_human_duration(action, bool(s.grasp_ok), h.state, h.rng_duration or h.rng)
        if action == "warnRobot" and h.warn_from_s is not None and t < h.warn_from_s - 1e-9:
            action, duration = "idle", h.warn_from_s - t  # she watches the arm before her stop gesture
        s.step = HumanStep(task=h.task, step=number, action=action, start_s=t, duration_s=duration, state=h.state,
                           truth=truth, reactive_truth=reactive, type_name=h.type_name,
                           trust=h.trust, present=h.present and action != "walkAway",
                           repetition=Repetition.sample(h.rng))

    def _close(self, s: HumanState, placed_s=None, robot_action=None, reaction=None) -> None:
        if placed_s is not None:  # her product is in the green container: the task succeeded
            nxt = reactive_nxt = "GlobalSuccess"
        else:
            nxt, reactive_nxt = self._truths(s.human)
        s.step = replace(s.step, placed_s=placed_s, next_truth=nxt, next_reactive_truth=reactive_nxt,
                         robot_action=robot_action, reaction=reaction)
        s.resolved = s.resolved + (s.step,)

    @staticmethod
    def quiet(s: HumanState, info: TaskInfo, t: float) -> bool:
        """True only if :meth:`update` would change nothing: no new task, no outcome to take in, and
        her step not yet over (the arm's status is read only when it is)."""
        return not (_new_task(s, info) or _outcome_unseen(s, info) or (
            _step_over(s, info, t) and (s.step.step == 0 or s.held is not None or s.step.next_truth is None)))

    def update(self, s: HumanState, info: TaskInfo, arm: ArmStatus, t: float) -> None:
        if _new_task(s, info):
            s.human.start_task(info.index)
            s.task, s.resolved, s.answered, s.held = info.index, (), None, None
            if self.timing.first_step_after > 0:  # she reaches the new product: no step of hers yet
                s.step = HumanStep(task=info.index, step=0, start_s=t, duration_s=self.timing.first_step_after,
                                   type_name=s.human.type_name, trust=s.human.trust)
            else:
                self._begin(s, t, 1)
        elif s.step.step == 0 and _step_over(s, info, t):
            self._begin(s, t, 1)
        elif _outcome_unseen(s, info):
            s.human.set_outcome(info.outcome == "success")
            if s.step.next_truth is None and s.step.step > 0:
                self._close(s, *(s.held or ()))
            s.held = None
            s.finished = info.index
        elif s.held is not None and _step_over(s, info, t):
            self._close(s, *s.held)  # her stop gesture begins now
            s.held = None
            self._begin(s, t, s.step.step + 1)
        elif s.step.next_truth is None and _step_over(s, info, t):
            executed = arm.executed if (arm.task, arm.step) == (s.task, s.step.step) else None
            going_on = arm.task == s.task and arm.grasping
            takeover = going_on and arm.action_start_s != s.answered
            if takeover:  # the arm is taking the product and she has not answered that yet
                executed = "grasp"
            # she answers each take-over once (in the logs, in her next step or not at all): a grasp
            # decided again while it goes on is no new one
            to_her = None if going_on and not takeover and executed == "grasp" else executed
            h = s.human
            out = h.step(s.step.action, to_her, s.grasp_ok, arm.action_start_s - info.start_s,
                         arm.action_start_s if takeover else None, grasp_first=takeover and not arm.holds)
            if out.reaction is not None:
                s.answered = arm.action_start_s
            # her successful lift places the product, unless the arm has lifted it
            placed = t if s.step.action == "graspAttempt" and out.grasp_succeeded and not arm.holds else None
            if out.reaction == "refused" and h.lead_in:  # a row of idling first, then the stop gesture
                h.warn_from_s = t + self.timing.draw_human_duration("idle", False, "Evaluating", h.rng_duration or h.rng)
            elif out.reaction == "refused" and h.warn_from_s is not None and t < h.warn_from_s - 1e-9:
                s.step = replace(s.step, duration_s=h.warn_from_s - s.step.start_s)
                s.held = (placed, executed, out.reaction)
                return
            self._close(s, placed, executed, out.reaction)
            if placed is None:
                self._begin(s, t, s.step.step + 1)

    def joints(self, s: HumanState, t: float) -> np.ndarray:
        """The body's 15 joints (worker frame), flattened: what the camera sees."""
        step = s.step
        return pose(step.action, max(0.0, t - step.start_s), self.person, step.repetition).ravel()

    @staticmethod
    def body(s: HumanState) -> BodyView:
        st = s.step
        return BodyView(st.task, st.step, st.start_s, st.present, st.placed_s)


# --- human-activity recognition ---------------------------------------------------------------
@dataclass
class RecognizerState(CheapCopy):
    rng: np.random.Generator
    key: tuple[int, int] = (0, 0)
    frames: tuple = ()
    recognized: Recognized = Recognized()
    pending: Recognized | None = None  # labelled, not yet delivered (the perception delay)


class RecognizerProcess:
    """Samples the joints with sensor noise at the recognizer's rate and labels each human step
    once a window is in. It reads only the camera's view (the joints, whether she is there and
    when a step began); an oracle recognizer is given the performed gesture instead. A label
    reaches the robot ``delay_s`` after her step began (the world's perception delay), or when
    her next step begins if that comes first."""

    def __init__(self, recognizer: GestureClassifier, delay_s: float = 0.0):
        self.recognizer, self.delay_s = recognizer, delay_s

    @property
    def period_s(self) -> float:
        return 1.0 / self.recognizer.config.rate_hz

    def quiet(self, s: RecognizerState, body: BodyView, t: float) -> bool:
        """True only if :meth:`update` would change nothing: the same step of hers, and neither a
        label due for delivery nor a window to sample."""
        key = (body.task, body.step)
        if key != s.key:
            return False
        return not self._label_due(body, t) if s.pending is not None else not self._window_open(s, body, key)

    def _label_due(self, body: BodyView, t: float) -> bool:
        """The perception delay after her step began has passed."""
        return t >= body.start_s + self.delay_s - 1e-9

    @staticmethod
    def _window_open(s: RecognizerState, body: BodyView, key) -> bool:
        """Her step is one the recognizer has not labelled yet."""
        return body.step > 0 and (s.recognized.task, s.recognized.step) != key

    def update(self, s: RecognizerState, body: BodyView, joints, t: float, gesture: str | None = None) -> None:
        """``joints()`` gives the current flattened joints; ``gesture`` the true gesture (oracle only)."""
        key = (body.task, body.step)
        if key != s.key:
            if s.pending is not None:  # her step ended before the delay: the robot sees it now
                s.recognized, s.pending = replace(s.pending, time_s=t), None
            s.key, s.frames = key, ()
        cfg = self.recognizer.config
        due = self._label_due(body, t)
        if s.pending is not None:
            if due:
                s.recognized, s.pending = replace(s.pending, time_s=t), None
        elif self._window_open(s, body, key):
            frame = np.asarray(joints()).reshape(len(JOINTS), 3)
            s.frames = s.frames + (frame + s.rng.normal(0.0, cfg.sensor_noise_m, frame.shape),)
            if len(s.frames) >= cfg.frames:
                rec = self.recognizer.classify(np.stack(s.frames), gesture)
                label = Recognized(body.task, body.step, rec.gesture, rec.confidence, body.present, t)
                if due:
                    s.recognized = label
                else:
                    s.pending, s.frames = label, ()


# --- the robot's decisions --------------------------------------------------------------------
@dataclass
class PlannerState(CheapCopy):
    robot: Robot
    task: int = 0
    decision: Decision = Decision()
    decisions: tuple[Decision, ...] = ()
    ended: int = 0  # the last task whose end the robot has seen

    def _copy_mutable(self) -> None:  # copies belief / rule state; shares model and planner
        own = getattr(type(self.robot), "__deepcopy__", None)  # called directly: this runs every tick
        self.robot = own(self.robot, None) if own is not None else copy.deepcopy(self.robot)

    def _fork(self, memo) -> None:
        self.robot = self.robot.fork(memo)


class PlannerProcess:
    """Once per recognised human step: fold in the observation (gesture, detected, tray) and decide.
    A robot with a ``last_chance_s`` (the last moment into the task at which its take-over can still
    land) also decides then if her step is still going on: on what it last saw, at the new time."""

    @staticmethod
    def quiet(s: PlannerState, info: TaskInfo, rec: Recognized, t: float) -> bool:
        """True only if :meth:`update` would change nothing: no new task, no end to take in, no fresh
        recognition and no last chance reached (the trays and the arm are read only to decide)."""
        return not (_new_task(s, info) or _end_unseen(s, info) or _fresh_recognition(s, info, rec)
                    or _last_chance_reached(s, info, t))

    @staticmethod
    def update(s: PlannerState, info: TaskInfo, rec: Recognized, product: ProductStatus, arm: ArmStatus,
               t: float) -> None:
        if _new_task(s, info):
            s.robot.reset()
            s.task, s.decisions = info.index, ()
        if _end_unseen(s, info):
            s.ended = info.index
            s.robot.task_ended(info.who == "robot")  # the trays: who placed the product, if anyone
            return
        if _fresh_recognition(s, info, rec):
            obs = Observation(rec.gesture, rec.detected, product.tray if product.task == info.index else "none",
                              rec.confidence)
            PlannerProcess._decide(s, info, rec.step, obs, arm, t)
        elif _last_chance_reached(s, info, t):
            PlannerProcess._decide(s, info, s.decision.step, None, arm, t)

    @staticmethod
    def _decide(s: PlannerState, info: TaskInfo, step: int, obs: Observation | None, arm: ArmStatus, t: float):
        """Decide for ``step`` on ``obs`` (None: the last observation again, at time ``t``)."""
        if (arm.task, arm.step, arm.serial) == (s.decision.task, s.decision.step, s.decision.serial):
            s.robot.executed(arm.executed)  # the action actually executed for the last decision
        estimate = s.robot.observe(obs, t - info.start_s) if obs is not None else s.robot.observe_again(t - info.start_s)
        action = s.robot.decide()
        belief = tuple(float(x) for x in s.robot.situation_belief)
        name = obs.name if obs is not None else s.decision.observation
        s.decision = Decision(info.index, step, action, estimate, name, belief, s.robot.planned, t,
                              s.robot.learned, len(s.decisions) + 1)
        s.decisions = s.decisions + (s.decision,)


# --- the arm's execution ----------------------------------------------------------------------
@dataclass
class ExecutorState(CheapCopy):
    arm: ArmSchedule
    task: int = 0
    status: ArmStatus = ArmStatus()
    motion: str = "idle"
    motion_start: float = 0.0
    planning_s: float = 0.0
    start_q: np.ndarray = field(default_factory=arm_motion.HOME.copy)
    executed: tuple[tuple[int, str], ...] = ()  # (step, executed action) this task
    held: tuple | None = None  # the motion before the last change: (motion, motion_start, planning_s, start_q)
    held_at: float = -1.0  # the tick of that change, at which the arm is still sent the held motion

    def _copy_mutable(self) -> None:
        self.arm = shallow_copy(self.arm)


def _motion(s: ExecutorState) -> tuple:
    """The executor's current motion: (motion, motion_start, planning_s, start_q)."""
    return s.motion, s.motion_start, s.planning_s, s.start_q


class ExecutorProcess:
    """Executes each decision once (:class:`.arm_schedule.ArmSchedule`: a stop gesture recognised during
    a grasp cancels it) and reports whether the gripper holds the product and when it released it."""

    def __init__(self, timing: Timing, poses: arm_motion.ArmPoses | None = None):
        self.timing, self.poses = timing, poses or arm_motion.default_poses()

    def new_state(self) -> ExecutorState:
        return ExecutorState(ArmSchedule(self.timing))

    def positions(self, s: ExecutorState, t: float):
        """(6 arm joint angles, finger opening) at ``t``."""
        return self._along(_motion(s), t)

    def commanded(self, s: ExecutorState, t: float):
        """(6 arm joint angles, finger opening) the arm is sent at ``t``: at the tick of a change the
        motion it replaced, so the arm takes up a new motion one tick after it is decided (the plant
        steps after the tick's updates, from what the executor had before them)."""
        return self._along(s.held if self._holding(s, t) else _motion(s), t)

    def still(self, s: ExecutorState, t: float) -> bool:
        """True only if :meth:`commanded` gives ``s`` the same pose at ``t`` and at every later
        time: the motion it replaced is over, and its own has reached its last pose."""
        if self._holding(s, t):
            return False
        kind, start, planning_s, _ = _motion(s)
        return t - start > arm_motion.still_after(kind, self.timing, planning_s)

    @staticmethod
    def _holding(s: ExecutorState, t: float) -> bool:
        """At ``t`` the arm is still sent the motion that the tick's change replaced."""
        return s.held is not None and t <= s.held_at + 1e-9

    def _along(self, motion: tuple, t: float):
        kind, start, planning_s, start_q = motion
        return arm_motion.arm_positions(kind, t - start, self.timing, planning_s, start_q, self.poses)

    @staticmethod
    def quiet(s: ExecutorState, info: TaskInfo, d: Decision, t: float) -> bool:
        """True only if :meth:`update` would change nothing: no new task, no new decision, and a
        grasp's status (holding, released) as it was (the recognizer is read only for a decision)."""
        if _new_task(s, info) or _new_decision(s, info, d):
            return False
        if _grasp_going_on(s, info):
            st = s.status
            return st.grasping and (st.holds, st.released_s) == _grasp_status(s, t)
        return True

    def update(self, s: ExecutorState, info: TaskInfo, d: Decision, rec: Recognized, t: float) -> None:
        before = _motion(s)
        self._update(s, info, d, rec, t)
        after = _motion(s)
        if after[:3] != before[:3] or after[3] is not before[3]:  # the start pose, an array, by identity
            s.held, s.held_at = before, t

    def _update(self, s: ExecutorState, info: TaskInfo, d: Decision, rec: Recognized, t: float) -> None:
        if _new_task(s, info):
            s.arm.reset()
            s.task, s.executed = info.index, ()
            s.start_q, s.motion, s.motion_start = self.positions(s, t)[0], "cancel", t  # retreat home
            s.status = ArmStatus(task=info.index)
        if _new_decision(s, info, d):
            warned = (rec.task, rec.step) == (d.task, d.step) and rec.gesture == "warnRobot"
            was_grasping, was_planned = s.arm.grasping, s.arm.planned
            executed = s.arm.start(d.action, t, warned)
            # a grasp goes on, and a plan already made is kept: the arm has no new motion for either
            if executed != "idle" and not (executed == "grasp" and was_grasping) \
                    and not (executed == "graspPlanning" and was_planned):
                s.start_q = self.positions(s, t)[0]
                s.motion, s.motion_start = executed, t
                if executed == "grasp":
                    s.planning_s = s.arm.grasp_motion_start - s.arm.grasp_start
                elif executed == "point":
                    s.planning_s = s.arm.busy_until - t - self.timing.point
                else:
                    s.planning_s = 0.0
            s.executed = s.executed + ((d.step, executed),)
            start = s.arm.grasp_start if executed == "grasp" else t
            s.status = ArmStatus(d.task, d.step, executed, s.arm.grasping, s.arm.holds_product(t), s.status.released_s,
                                 s.arm.busy_until, start, d.serial)
        if _grasp_going_on(s, info):
            holds, released = _grasp_status(s, t)
            s.status = replace(s.status, grasping=True, holds=holds, released_s=released)
