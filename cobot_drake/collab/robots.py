"""The robots at run time: their seam (:class:`Robot`); :class:`ProactiveRobot` filters its POMDP
belief and asks its planner (DESPOT by default) for an action; :class:`ReactiveRobot` maps each
observation to its MDP state by the paper's fixed rules and acts by its MDP policy; :class:`NullRobot`
is the human alone's. The rules that execute their actions are :mod:`.arm_schedule`'s."""

from __future__ import annotations

import copy
from typing import Callable, Protocol, runtime_checkable

import numpy as np

from ..pomdp.belief import BeliefUpdater, ExactUpdater, Recovery, predict
from ..pomdp.copying import copy_sharing, shallow_copy
from ..pomdp.mdp import value_iteration
from ..pomdp.model import POMDP
from ..pomdp.planning import Planner
from .observation import CONTEXT_OBSERVATIONS, Observation, TaskClock, context_code, observable_code
from .robot_models import SITUATION_SEPARATOR, situation


@runtime_checkable
class Robot(Protocol):
    """What the cell asks of a robot (:class:`.processes.PlannerProcess`, the task log, the view):
    it observes her recognised steps, decides, hears what the arm executed and what the task's end
    was, and reports its estimate of her situation."""

    kind: str  # "proactive" | "reactive": which ground truth its decisions are scored against
    last_chance_s: float | None  # it also decides this far into a task, her step still going on (None: never)
    situations: tuple[str, ...]  # what its estimate ranges over
    planned: tuple[str, ...]  # the actions its last decision planned

    def reset(self) -> None:
        """A new task."""

    def observe(self, obs: Observation, task_time_s: float) -> str:
        """Fold in one recognised step; returns its estimate of her situation."""

    def observe_again(self, task_time_s: float) -> str:
        """Its estimate at a decision with no new step of hers (the last chance)."""

    def decide(self) -> str:
        """The action for its present estimate."""

    def executed(self, action: str) -> None:
        """What the arm executes of its decision."""

    def task_ended(self, robot_placed: bool) -> None:
        """The task's end: whether its own take-over placed the product."""

    def reward(self, action: str, next_truth: str) -> float:
        """Its model's reward for ``action`` when her situation turned out ``next_truth``."""

    def fork(self, memo: dict | None = None) -> "Robot":
        """A copy that shares nothing a run changes (its random generator, what it learns): a fresh
        Context's robot (:class:`.task.CheapCopy`)."""

    @property
    def situation_belief(self) -> np.ndarray:
        """Its belief over :attr:`situations`."""

    @property
    def learned(self):
        """What it learned of her answers: (key, P(refused), answers counted) rows."""


class ProactiveRobot:
    kind = "proactive"

    def __init__(self, model: POMDP, planner: Planner, recovery: Recovery | str = Recovery.LIKELIHOOD,
                 observation_code: Callable[[Observation], int] | None = None, clock: TaskClock | None = None,
                 learner=None, planner_for: Callable[[POMDP], Planner] | None = None, plan_while_waiting: bool = False,
                 phase_from_clock: bool = False, last_chance_s: float | None = None,
                 takeover_deadline_s: float | None = None, updater: BeliefUpdater | None = None):
        """By default an observation is coded with the robot's own context (its last attempt
        failed, the task phase of ``clock``) into :data:`.observation.CONTEXT_OBSERVATIONS`;
        ``observation_code`` replaces that, e.g. :func:`.observation.reference_code` runs the
        authors' 12-symbol model. With a ``learner`` (:class:`.timed_model.AnswerLearner`) the robot
        counts her answers to its take-overs and reminders, and at each new task acts on the model
        the learner rebuilds from them, with a planner from ``planner_for``. With ``plan_while_waiting``
        the arm keeps a grasp planned where the model would idle: its model gives idle and planning
        one row (planning leaves her as she was), so planning is never worse, and it makes the planned
        take-over that model assumes the real one. With ``phase_from_clock`` the belief takes the task
        phase from the clock at each observation (a long step of hers can skip a phase the model's
        flow would pass through). With ``last_chance_s`` it also decides then, if her step is still
        going on (:class:`.processes.PlannerProcess`). A take-over begun later than
        ``takeover_deadline_s`` into a task cannot lift the product before it falls, so there the
        robot starts none (it waits instead; one under way goes on). ``updater`` folds each
        observation into the belief (default: the exact filter with ``recovery``)."""
        self.plan_while_waiting, self.phase_from_clock = plan_while_waiting, phase_from_clock
        self.last_chance_s, self.takeover_deadline_s = last_chance_s, takeover_deadline_s
        self._last_obs: Observation | None = None
        self.model, self.planner, self.recovery = model, planner, Recovery(recovery)
        self.updater = updater if updater is not None else ExactUpdater(self.recovery)
        self.learner, self.planner_for = learner, planner_for
        self._asked = None  # (action, belief when decided) of an action she has yet to answer
        self._decided = None
        self.observation_code = observation_code
        self.clock = clock or TaskClock()
        if observation_code is None and tuple(model.observations) != CONTEXT_OBSERVATIONS:
            raise ValueError(f"model '{model.name}' has {model.n_observations} observations, not the "
                             f"{len(CONTEXT_OBSERVATIONS)} context observations; pass observation_code")
        names = [situation(s) for s in model.states]
        self.situations = tuple(dict.fromkeys(names))  # the human situations, phases summed out
        self._to_situation = np.eye(len(self.situations))[[self.situations.index(n) for n in names]]
        self.reset()

    def __deepcopy__(self, memo):
        """Copy the belief and last action; share the model and the planner (Drake copies
        abstract state on every update)."""
        twin = shallow_copy(self)
        twin.belief = self.belief.copy()
        return twin

    def fork(self, memo: dict | None = None) -> "ProactiveRobot":
        """A copy sharing only the models' read-only tables: its own belief, planner (with its random
        generator), planner factory and learner."""
        return copy_sharing(self, (self.model, getattr(self.learner, "base", None)), memo)

    def task_ended(self, robot_placed: bool) -> None:
        """The trays showed the task's end; ``robot_placed``: in the robot's green container. A
        take-over she never warned off is counted as accepted only if it placed the product (she
        let it run); one the task's end cut short was never answered, and counts for nothing
        (with ``learner.count_unseen`` it counts as accepted)."""
        if self.learner is not None and self._asked is not None and self._asked[0] == "grasp":
            if robot_placed or self.learner.count_unseen:
                self.learner.answer(*self._asked, refused=False)
        self._asked = None

    def reset(self) -> None:
        if self.learner is not None:
            self._asked = None
            model = self.learner.model()
            if model is not self.model:
                self.model, self.planner = model, self.planner_for(model)
        self.belief = self.model.initial_belief.copy()
        self.last_action = self.model.action_index("idle")
        self.planned: tuple[str, ...] = ()
        self.previous_gesture: str | None = None  # None: no observation yet in this task
        self._last_obs = None
        self._time_s = 0.0  # into the task, at its last observation

    def code(self, obs: Observation, task_time_s: float) -> int:
        if self.observation_code is not None:
            return self.observation_code(obs)
        just_failed = self.previous_gesture == "graspAttempt" and obs.tray == "none"
        return context_code(obs, just_failed, self.clock.phase(task_time_s, obs.gesture))

    def observe(self, obs: Observation, task_time_s: float) -> str:
        """Fold in one observation; returns the belief's most likely state. The task's first
        observation shows the human in the initial state, so it is not preceded by a transition."""
        first = self.previous_gesture is None
        if self._asked is not None:  # her answer: a stop gesture, or for a reminder anything else
            if obs.gesture == "warnRobot":
                self.learner.answer(*self._asked, refused=True)
                self._asked = None
            elif self._asked[0] == "point":
                self.learner.answer(*self._asked, refused=False)
                self._asked = None
        if self.phase_from_clock and not first:
            prior = self._at_phase(predict(self.model, self.belief, self.last_action),
                                   self.clock.phase(task_time_s, obs.gesture))
            self.belief = self.updater.update(self.model, prior, self.last_action, self.code(obs, task_time_s),
                                              transition=False)
        else:
            self.belief = self.updater.update(self.model, self.belief, self.last_action, self.code(obs, task_time_s),
                                              transition=not first)
        self.previous_gesture = obs.gesture
        self._last_obs, self._time_s = obs, task_time_s
        return self.estimate

    def observe_again(self, task_time_s: float) -> str:
        """Time has passed within her step: nothing new is seen, so her situation stays as believed
        and only the task phase moves to the clock's (a model without phases is left as it is)."""
        self.belief = self._at_phase(self.belief, self.clock.phase(task_time_s, self.previous_gesture))
        self._time_s = task_time_s
        return self.estimate

    def _at_phase(self, belief: np.ndarray, phase: str) -> np.ndarray:
        """``belief`` with every situation's mass in ``phase``, the phase its clock shows (the
        model's own phase flow is its forecast; a long step of hers can skip a phase)."""
        index = {name: i for i, name in enumerate(self.model.states)}
        moved = np.zeros_like(belief)
        for i, name in enumerate(self.model.states):
            sit, sep, _ = name.partition(SITUATION_SEPARATOR)
            moved[index.get(f"{sit}{SITUATION_SEPARATOR}{phase}", i) if sep else i] += belief[i]
        return moved

    @property
    def situation_belief(self) -> np.ndarray:
        """P(situation), over :attr:`situations`."""
        return self.belief @ self._to_situation

    @property
    def estimate(self) -> str:
        """The most likely situation."""
        return self.situations[int(np.argmax(self.situation_belief))]

    def decide(self) -> str:
        result = self.planner.plan(self.belief)
        self.planned = tuple(self.model.actions[a] for a in result.planned_actions)
        self._decided = self.belief.copy()
        action = self.model.actions[result.action]
        if action == "grasp" and self._too_late_to_take_over():
            action = "idle"
        return "graspPlanning" if self.plan_while_waiting and action == "idle" else action

    def _too_late_to_take_over(self) -> bool:
        """A new take-over now would lift the product only after it has fallen."""
        return (self.takeover_deadline_s is not None and self._time_s > self.takeover_deadline_s + 1e-9
                and self.model.actions[self.last_action] != "grasp")

    def executed(self, action: str) -> None:
        if self.learner is not None and self._decided is not None:
            previous = self.model.actions[self.last_action]
            if action == "point" or (action == "grasp" and previous != "grasp"):  # a new question to her
                self._asked = (action, self._decided)
            elif action == "cancel":
                self._asked = None  # the robot withdrew: no answer to count
        self.last_action = self.model.action_index(action)

    @property
    def learned(self) -> tuple:
        """The learner's posterior (:meth:`.timed_model.AnswerLearner.snapshot`), () without one."""
        return self.learner.snapshot() if self.learner is not None else ()

    def reward(self, action: str, next_truth: str) -> float:
        """R(a, s') for the true next situation (rewards do not depend on the phase)."""
        if next_truth not in self.situations:
            raise ValueError(f"unknown situation {next_truth!r}; known: {self.situations}")
        state = int(np.argmax(self._to_situation[:, self.situations.index(next_truth)]))
        return float(self.model.R[self.model.action_index(action), 0, state])


REACTIVE_RULES = ("authors", "ours")


class ReactiveRobot:
    """The reactive robot: its MDP state is observed by fixed rules, and it acts by the MDP's
    value-iteration policy.

    ``rules="authors"`` (the default, the paper's baseline as its authors built it, REFERENCE §2),
    on the authors' observable code of each observation (:func:`.observation.observable_code`),
    in this order:

    1. not HumanNeedsHelp before, ``help_timeout_s`` passed since the task began, no container
       occupied → HumanNeedsHelp (timeout);
    2. not HumanNeedsHelp before, a grasp attempt seen on an earlier step, no container occupied
       → HumanNeedsHelp, and the attempt is forgotten (one failed attempt, one take-over);
    3. the code: 0 (not detected) → HumanNeedsHelp after TaskHuman, TaskRobot after TaskRobot;
       2, 3, 34, 35 (present, no gesture) keep the previous state; 6, 7 (an attempt) →
       TaskHuman, remembering the attempt; 8–15, 40–47 → GlobalSuccess; 32, 33 (idle, not
       detected) → HumanNeedsHelp; 16–19, 27 → WarningReceived; 64–71, 80–87, 96–103 →
       GlobalFail.

    *Fix* (REFERENCE §9.4): where the authors' code gives an empty state (code 0 after any other
    state, an unlisted code), their DESPOT read the empty string as state 0; here the previous
    state is kept, as for the other codes that carry no news.

    ``rules="ours"``, this project's earlier reading of the paper (§3.2): a tray event gives
    GlobalSuccess/GlobalFail; a stop gesture WarningReceived; an ongoing take-over TaskRobot; then
    HumanNeedsHelp when (i) ``help_timeout_s`` passed (not again right after HumanNeedsHelp), (ii)
    she is not detected, or (iii) an attempt was seen earlier in the task and no success followed;
    else TaskHuman."""

    kind = "reactive"
    last_chance_s = None  # it decides once per step of hers only
    learned = ()  # and learns nothing of her answers

    def task_ended(self, robot_placed: bool) -> None:
        pass

    def __init__(self, model: POMDP, help_timeout_s: float = 15.0, rules: str = "authors"):
        if rules not in REACTIVE_RULES:
            raise ValueError(f"reactive rules must be one of {REACTIVE_RULES}, got {rules!r}")
        self.model, self.help_timeout_s, self.rules = model, help_timeout_s, rules
        self.policy = value_iteration(model).policy
        self.situations = tuple(model.states)
        self.reset()

    def __deepcopy__(self, memo):
        return shallow_copy(self)

    def fork(self, memo: dict | None = None) -> "ReactiveRobot":
        """Its rule state is immutable values and its model and policy are read-only: a copy is a fork."""
        return copy.deepcopy(self, memo)

    def reset(self) -> None:
        self.state = "TaskHuman"
        self.attempt_seen = False
        self.taking_over = False
        self.code = 0  # the last observable code
        self.planned: tuple[str, ...] = ()

    def observe_again(self, task_time_s: float) -> str:
        """Nothing new to read between her steps: it decides once per step (:attr:`last_chance_s` is None)."""
        return self.state

    def observe(self, obs: Observation, task_time_s: float) -> str:
        self.state = (self._authors if self.rules == "authors" else self._ours)(obs, task_time_s)
        return self.state

    def _authors(self, obs: Observation, task_time_s: float) -> str:
        prev, code = self.state, observable_code(obs, self.code)
        self.code = code
        trays = obs.tray != "none"
        if prev != "HumanNeedsHelp" and task_time_s >= self.help_timeout_s and not trays:
            return "HumanNeedsHelp"
        if prev != "HumanNeedsHelp" and self.attempt_seen and not trays:
            self.attempt_seen = False
            return "HumanNeedsHelp"
        if code == 0:
            return {"TaskHuman": "HumanNeedsHelp", "TaskRobot": "TaskRobot"}.get(prev, prev)
        if code in (6, 7):
            self.attempt_seen = True
            return "TaskHuman"
        if 8 <= code <= 15 or 40 <= code <= 47:
            return "GlobalSuccess"
        if code in (32, 33):
            return "HumanNeedsHelp"
        if 16 <= code <= 19 or code == 27:
            return "WarningReceived"
        if 64 <= code <= 71 or 80 <= code <= 87 or 96 <= code <= 103:
            return "GlobalFail"
        return prev  # 2, 3, 34, 35: nothing new; any other code: the fix above

    def _ours(self, obs: Observation, task_time_s: float) -> str:
        prev = self.state
        if obs.tray == "success":
            return "GlobalSuccess"
        if obs.tray == "fail":
            return "GlobalFail"
        if obs.gesture == "warnRobot":
            return "WarningReceived"
        if self.taking_over:
            return "TaskRobot"
        if prev != "HumanNeedsHelp" and task_time_s >= self.help_timeout_s:
            return "HumanNeedsHelp"
        if not obs.detected:
            return "HumanNeedsHelp"
        if obs.gesture == "graspAttempt":
            self.attempt_seen = True
            return "TaskHuman"
        if self.attempt_seen and prev != "HumanNeedsHelp":
            return "HumanNeedsHelp"
        return "TaskHuman"

    @property
    def situation_belief(self) -> np.ndarray:
        """The observed state, one-hot over :attr:`situations`."""
        return np.eye(len(self.situations))[self.situations.index(self.state)]

    @property
    def estimate(self) -> str:
        return self.state

    def decide(self) -> str:
        action = self.model.actions[int(self.policy[self.model.state_index(self.state)])]
        self.planned = (action,)
        return action

    def executed(self, action: str) -> None:
        self.taking_over = action == "grasp"

    def reward(self, action: str, next_truth: str) -> float:
        return float(self.model.R[self.model.action_index(action), 0, self.model.state_index(next_truth)])


class NullRobot:
    """No robot: it has the robots' ports and sees nothing (no recognizer feeds it), so it never
    decides, and the arm stays home. The human-alone condition runs it."""

    kind = "none"
    last_chance_s = None
    situations: tuple[str, ...] = ()
    planned: tuple[str, ...] = ()
    learned = ()
    situation_belief = np.zeros(0)

    def reset(self) -> None:
        """Nothing to forget."""

    def executed(self, action: str) -> None:
        """No arm moves for it."""

    def task_ended(self, robot_placed: bool) -> None:
        """Nothing to learn."""

    def observe(self, obs: Observation, task_time_s: float) -> str:
        raise RuntimeError("the null robot is fed no observation: the cell gives it no recognizer")

    def observe_again(self, task_time_s: float) -> str:
        raise RuntimeError("the null robot never decides, so it has no last chance")

    def decide(self) -> str:
        return "idle"

    def reward(self, action: str, next_truth: str) -> float:
        return 0.0

    def fork(self, memo: dict | None = None) -> "NullRobot":
        return self
