"""The robots' own models, from YAML: the proactive POMDP and the reactive MDP.

Both share one reward table (``models/robot_rewards.yaml``, R(a, s')) and the observation code of
:mod:`.observation`. The proactive model's observation function is factored and does not depend
on the action: O(g, d, t | s') = P(gesture g | s') · P(detected d | s') · P(tray t | s'). Every
number carries its reason; the models are designed from the task, without any data from the
human simulator (the paper's rule, §4.1).
"""

from __future__ import annotations

import numpy as np

from ..pomdp.model import POMDP, ModelError, reward_on_next_state
from .config import ConfigError, Fields, load_yaml, model_path, probability_row
from .har import GESTURES
from .observation import DETECTION, OBSERVATIONS, TRAYS

PROACTIVE_STATES = ("TaskHuman", "MayNotBeCapable", "MayBeTired", "NoFocus", "NeedsToBeReminded", "NeedsHelp",
                    "NoNeedHelp", "WarningReceived", "GlobalSuccess", "GlobalFail", "TaskRobot")
PROACTIVE_ACTIONS = ("idle", "graspPlanning", "point", "grasp", "cancel")
REACTIVE_STATES = ("TaskHuman", "HumanNeedsHelp", "WarningReceived", "GlobalSuccess", "GlobalFail", "TaskRobot")
REACTIVE_ACTIONS = ("idle", "grasp", "cancel")
STAGE1 = ("MayNotBeCapable", "MayBeTired", "NoFocus")
STAGE2 = ("NeedsToBeReminded", "NeedsHelp", "NoNeedHelp")
TERMINAL = ("GlobalSuccess", "GlobalFail")


def load_rewards(path, states, actions) -> np.ndarray:
    """R[a, s'] for the given state and action names (entries naming others are ignored)."""
    path, data = load_yaml(path)
    f = Fields(path, "", data, ["description", "rewards"])
    table = f.sub("rewards")
    R = np.zeros((len(actions), len(states)))
    for s in table.data:
        row = table.sub(s)
        for a in row.data:
            value = row.number(a)
            if a not in PROACTIVE_ACTIONS:
                raise ConfigError(path, row.name(a), a, f"unknown action; known: {', '.join(PROACTIVE_ACTIONS)}")
            if s not in PROACTIVE_STATES + REACTIVE_STATES:
                raise ConfigError(path, table.name(s), s, "unknown state")
            if s in states and a in actions:
                R[actions.index(a), states.index(s)] = value
    return R


def _transitions(path, f: Fields, states, actions) -> np.ndarray:
    trans = f.sub("transitions", states)
    T = np.zeros((len(actions), len(states), len(states)))
    for i, s in enumerate(states):
        if s in TERMINAL:
            T[:, i, i] = 1.0
            continue
        if not trans.has(s):
            raise ConfigError(path, f"transitions.{s}", None, "missing")
        rows = trans.sub(s, actions + ("*",))
        for k, a in enumerate(actions):
            key = a if rows.has(a) else "*"
            if not rows.has(key):
                raise ConfigError(path, f"transitions.{s}.{a}", None, "missing (and no '*' default row)")
            T[k, i] = probability_row(path, f"transitions.{s}.{key}", rows.raw(key), states)
    return T


def _factor(path, f: Fields, key: str, states, outcomes) -> np.ndarray:
    table = f.sub(key, states)
    out = np.zeros((len(states), len(outcomes)))
    for i, s in enumerate(states):
        if not table.has(s):
            raise ConfigError(path, table.name(s), None, "missing")
        out[i] = probability_row(path, table.name(s), table.raw(s), outcomes)
    return out


def _create(path, **kw) -> POMDP:
    try:
        return POMDP.create(**kw)
    except ModelError as exc:
        raise ConfigError(path, "<model>", None, str(exc)) from None


def load_proactive_model(path=None, rewards_path=None) -> POMDP:
    path, data = load_yaml(path or model_path("proactive_robot.yaml"))
    f = Fields(path, "", data, ["name", "description", "discount", "transitions", "observation"])
    S, A = PROACTIVE_STATES, PROACTIVE_ACTIONS
    T = _transitions(path, f, S, A)
    obs = f.sub("observation", ["gesture", "detected", "tray"])
    g = _factor(path, obs, "gesture", S, GESTURES)
    d = _factor(path, obs, "detected", S, DETECTION)
    t = _factor(path, obs, "tray", S, TRAYS)
    joint = (g[:, :, None, None] * d[:, None, :, None] * t[:, None, None, :]).reshape(len(S), len(OBSERVATIONS))
    O = np.broadcast_to(joint, (len(A), len(S), len(OBSERVATIONS)))
    R = reward_on_next_state(load_rewards(rewards_path or model_path("robot_rewards.yaml"), S, A))
    return _create(path, name=f.string("name", "proactive"), states=S, actions=A, observations=OBSERVATIONS,
                   T=T, O=O, R=R, discount=f.number("discount", low=0.0, high=0.999), terminal_states=TERMINAL)


def load_reactive_model(path=None, rewards_path=None) -> POMDP:
    path, data = load_yaml(path or model_path("reactive_robot.yaml"))
    f = Fields(path, "", data, ["name", "description", "discount", "transitions", "help_timeout_s"])
    S, A = REACTIVE_STATES, REACTIVE_ACTIONS
    T = _transitions(path, f, S, A)
    R = reward_on_next_state(load_rewards(rewards_path or model_path("robot_rewards.yaml"), S, A))
    return _create(path, name=f.string("name", "reactive"), states=S, actions=A, observations=None, T=T, R=R,
                   discount=f.number("discount", low=0.0, high=0.999), terminal_states=TERMINAL)


def reactive_help_timeout(path=None) -> float:
    path, data = load_yaml(path or model_path("reactive_robot.yaml"))
    return Fields(path, "", data).number("help_timeout_s", low=0.0)
