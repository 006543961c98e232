"""The two robots at run time (belief, decision) and the rules that execute their actions.

:class:`ProactiveRobot` filters its POMDP belief with each observation and asks its planner
(DESPOT by default) for an action. :class:`ReactiveRobot` maps each observation to its MDP state
by the paper's fixed rules and acts by its value-iteration policy. :class:`ArmSchedule` holds
the action durations and the rules of execution, shared by the pure runner and the Drake systems.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..pomdp.belief import Recovery, update
from ..pomdp.mdp import value_iteration
from ..pomdp.model import POMDP
from ..pomdp.planning import Planner
from .config import ConfigError, Fields, load_yaml, model_path
from .observation import CONTEXT_OBSERVATIONS, Observation, TaskClock, context_code
from .robot_models import situation


class ProactiveRobot:
    kind = "proactive"

    def __init__(self, model: POMDP, planner: Planner, recovery: Recovery | str = Recovery.LIKELIHOOD,
                 observation_code: Callable[[Observation], int] | None = None, clock: TaskClock | None = None):
        """By default an observation is coded with the robot's own context (its last attempt
        failed, the task phase of ``clock``) into :data:`.observation.CONTEXT_OBSERVATIONS`;
        ``observation_code`` replaces that, e.g. :func:`.observation.reference_code` runs the
        authors' 12-symbol model."""
        self.model, self.planner, self.recovery = model, planner, Recovery(recovery)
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
        twin = object.__new__(ProactiveRobot)
        twin.__dict__.update(self.__dict__)
        twin.belief = self.belief.copy()
        return twin

    def reset(self) -> None:
        self.belief = self.model.initial_belief.copy()
        self.last_action = self.model.action_index("idle")
        self.planned: tuple[str, ...] = ()
        self.previous_gesture: str | None = None  # None: no observation yet in this task

    def code(self, obs: Observation, task_time_s: float) -> int:
        if self.observation_code is not None:
            return self.observation_code(obs)
        just_failed = self.previous_gesture == "graspAttempt" and obs.tray == "none"
        return context_code(obs, just_failed, self.clock.phase(task_time_s))

    def observe(self, obs: Observation, task_time_s: float) -> str:
        """Fold in one observation; returns the belief's most likely state. The task's first
        observation shows the human in the initial state, so it is not preceded by a transition."""
        first = self.previous_gesture is None
        self.belief = update(self.model, self.belief, self.last_action, self.code(obs, task_time_s), self.recovery,
                             transition=not first)
        self.previous_gesture = obs.gesture
        return self.estimate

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
        return self.model.actions[result.action]

    def executed(self, action: str) -> None:
        self.last_action = self.model.action_index(action)

    def reward(self, action: str, next_truth: str) -> float:
        """R(a, s') for the true next situation (rewards do not depend on the phase)."""
        if next_truth not in self.situations:
            raise ValueError(f"unknown situation {next_truth!r}; known: {self.situations}")
        state = int(np.argmax(self._to_situation[:, self.situations.index(next_truth)]))
        return float(self.model.R[self.model.action_index(action), 0, state])


class ReactiveRobot:
    """Observed state by the paper's rules (§3.2), in this order: a tray event gives
    GlobalSuccess/GlobalFail; a stop gesture gives WarningReceived; an ongoing take-over gives
    TaskRobot; then HumanNeedsHelp when (i) ``help_timeout_s`` passed without success (once per
    episode of help: not again right after HumanNeedsHelp), (ii) the human is not detected, or
    (iii) a grasp attempt was seen earlier in the task and no success followed; else TaskHuman."""

    kind = "reactive"

    def __init__(self, model: POMDP, help_timeout_s: float = 15.0):
        self.model, self.help_timeout_s = model, help_timeout_s
        self.policy = value_iteration(model).policy
        self.situations = tuple(model.states)
        self.reset()

    def __deepcopy__(self, memo):
        twin = object.__new__(ReactiveRobot)
        twin.__dict__.update(self.__dict__)
        return twin

    def reset(self) -> None:
        self.state = "TaskHuman"
        self.attempt_seen = False
        self.taking_over = False
        self.planned: tuple[str, ...] = ()

    def observe(self, obs: Observation, task_time_s: float) -> str:
        prev = self.state
        if obs.tray == "success":
            state = "GlobalSuccess"
        elif obs.tray == "fail":
            state = "GlobalFail"
        elif obs.gesture == "warnRobot":
            state = "WarningReceived"
        elif self.taking_over:
            state = "TaskRobot"
        elif prev != "HumanNeedsHelp" and task_time_s >= self.help_timeout_s:
            state = "HumanNeedsHelp"
        elif not obs.detected:
            state = "HumanNeedsHelp"
        elif obs.gesture == "graspAttempt":
            state, self.attempt_seen = "TaskHuman", True
        elif self.attempt_seen and prev != "HumanNeedsHelp":
            state = "HumanNeedsHelp"
        else:
            state = "TaskHuman"
        self.state = state
        return state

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


@dataclass(frozen=True)
class Timing:
    grasp_success: float = 4.5
    grasp_failed: float = 5.3
    warn: float = 3.0
    look_around: float = 1.0
    idle: float = 3.0
    walk_away: float = 6.9
    planning: float = 3.0
    grasp_motion: float = 11.8
    release_after: float = 7.6
    lift_after: float = 4.0
    point: float = 3.0
    cancel: float = 2.0
    t_max: float = 30.0
    drop_after: float = 2.4
    har_window: float = 1.0

    def human_duration(self, action: str, grasp_success: bool = False) -> float:
        if action == "graspAttempt":
            return self.grasp_success if grasp_success else self.grasp_failed
        return {"warnRobot": self.warn, "lookAround": self.look_around, "idle": self.idle,
                "walkAway": self.walk_away}[action]


def load_timing(path=None) -> Timing:
    path, data = load_yaml(path or model_path("timing.yaml"))
    f = Fields(path, "", data, ["description", "human", "robot", "task"])
    h = f.sub("human", ["grasp_success", "grasp_failed", "warnRobot", "lookAround", "idle", "walkAway"])
    r = f.sub("robot", ["planning", "grasp_motion", "release_after", "lift_after", "point", "cancel"])
    k = f.sub("task", ["t_max", "drop_after", "har_window"])
    t = Timing(h.number("grasp_success", low=0.1), h.number("grasp_failed", low=0.1), h.number("warnRobot", low=0.1),
               h.number("lookAround", low=0.1), h.number("idle", low=0.1), h.number("walkAway", low=0.1),
               r.number("planning", low=0), r.number("grasp_motion", low=0.1), r.number("release_after", low=0.1),
               r.number("lift_after", low=0), r.number("point", low=0), r.number("cancel", low=0),
               k.number("t_max", low=1.0), k.number("drop_after", low=0), k.number("har_window", low=0.05))
    if not t.lift_after <= t.release_after <= t.grasp_motion:
        raise ConfigError(path, "robot.release_after", t.release_after,
                          "need lift_after <= release_after <= grasp_motion")
    return t


@dataclass
class ArmSchedule:
    """Execution rules for the robot's arm. Planning is skipped when already planned; a grasp
    keeps going once started (later decisions other than cancel continue it); a recognised stop
    gesture during a grasp forces a cancel (paper §3.2 assumption v); cancel resets the plan."""

    timing: Timing
    planned: bool = False
    grasp_start: float | None = None  # when the grasp's planning/motion began
    grasp_motion_start: float | None = None
    busy_until: float = 0.0

    def reset(self) -> None:
        self.planned, self.grasp_start, self.grasp_motion_start, self.busy_until = False, None, None, 0.0

    @property
    def grasping(self) -> bool:
        return self.grasp_start is not None

    def start(self, action: str, now: float, warned: bool = False) -> str:
        """Apply a decision at ``now``; returns the action actually executed."""
        tm = self.timing
        if self.grasping and (warned or action == "cancel"):
            self.grasp_start = self.grasp_motion_start = None
            self.planned = False
            self.busy_until = now + tm.cancel
            return "cancel"
        if self.grasping:
            return "grasp"
        if action == "grasp":
            self.grasp_start = now
            self.grasp_motion_start = now + (0.0 if self.planned else tm.planning)
            self.planned = True
            self.busy_until = self.grasp_motion_start + tm.grasp_motion
        elif action == "graspPlanning":
            if not self.planned:
                self.busy_until = now + tm.planning
            self.planned = True
        elif action == "point":
            self.busy_until = now + tm.point + (0.0 if self.planned else tm.planning)
            self.planned = True
        elif action == "cancel":
            self.planned = False
            self.busy_until = now + tm.cancel
        return action

    @property
    def release_time(self) -> float | None:
        return None if self.grasp_motion_start is None else self.grasp_motion_start + self.timing.release_after

    def holds_product(self, now: float) -> bool:
        return self.grasp_motion_start is not None and now >= self.grasp_motion_start + self.timing.lift_after
