"""The robots' own models, from YAML: the proactive POMDP and the reactive MDP.

Both share one reward table (``models/robot_rewards.yaml``, R(a, s')) and the observation code of
:mod:`.observation`. The proactive model's observation function is factored and does not depend
on the action: O(g, d, t, f, c | s') = P(gesture g | s') · P(detected d | s') · P(tray t | s') ·
P(attempt f | s') · [c = phase of s'], where f says whether her last attempt just failed and c is
the task phase of the robot's clock (:class:`.observation.TaskClock`).

The proactive model's states pair the human's situation (:data:`PROACTIVE_STATES`) with the task
phase, ``NeedsHelp@late``, as the product can only fall once the clock has run out: a row's
GlobalFail mass applies in the late phase and is spread over its other outcomes before. The phase
advances by a per-step probability and is observed exactly, so the belief over it stays sharp.
:func:`situation` maps a state name back to its situation. Every
number carries its reason; the models are designed from the task, without any data from the
human simulator (the paper's rule, §4.1).
"""

from __future__ import annotations

import numpy as np

from ..pomdp.model import POMDP, ModelError, reward_on_next_state
from .config import ConfigError, Fields, load_yaml, model_path, probability_row
from .har import GESTURES
from .observation import ATTEMPTS, CONTEXT_OBSERVATIONS, DETECTION, PHASES, TRAYS, TaskClock

PROACTIVE_STATES = ("TaskHuman", "MayNotBeCapable", "MayBeTired", "NoFocus", "NeedsToBeReminded", "NeedsHelp",
                    "NoNeedHelp", "WarningReceived", "GlobalSuccess", "GlobalFail", "TaskRobot")
PROACTIVE_ACTIONS = ("idle", "graspPlanning", "point", "grasp", "cancel")
REACTIVE_STATES = ("TaskHuman", "HumanNeedsHelp", "WarningReceived", "GlobalSuccess", "GlobalFail", "TaskRobot")
REACTIVE_ACTIONS = ("idle", "grasp", "cancel")
SITUATION_SEPARATOR = "@"
CLOCK_FIELDS = ("middle_after_s", "late_before_t_max_s", "advance")  # the 'clock' section of the proactive YAML
STAGE1 = ("MayNotBeCapable", "MayBeTired", "NoFocus")
STAGE2 = ("NeedsToBeReminded", "NeedsHelp", "NoNeedHelp")
TERMINAL = ("GlobalSuccess", "GlobalFail")


REWARD_LIMIT = 1e6  # the task's rewards are a few units; beyond a million a value is a typo, and would
# overflow the value iterations and bounds computed from it


def load_rewards(path, states, actions) -> np.ndarray:
    """R[a, s'] for the given state and action names (entries naming others are ignored)."""
    path, data = load_yaml(path)
    f = Fields(path, "", data, ["description", "rewards"])
    table = f.sub("rewards")
    R = np.zeros((len(actions), len(states)))
    for s in table.data:
        row = table.sub(s)
        for a in row.data:
            value = row.number(a, low=-REWARD_LIMIT, high=REWARD_LIMIT)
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


def situation(state: str) -> str:
    """The human situation of a proactive model state: ``NeedsHelp@late`` → ``NeedsHelp``."""
    return state.split(SITUATION_SEPARATOR, 1)[0]


def phased_states() -> tuple[str, ...]:
    return tuple(f"{s}{SITUATION_SEPARATOR}{p}" for s in PROACTIVE_STATES if s not in TERMINAL for p in PHASES) \
        + TERMINAL


def situation_rows(path, f: Fields):
    """Each (situation, phase, action) row of the file's 'transitions' over :data:`PROACTIVE_STATES`,
    as (situation, phase, action index, where, raw row, row); a row may be given per phase
    (``idle@early``, ``*@late``). Lookup: ``a@phase``, ``a``, ``*@phase``, ``*``."""
    situations, actions = PROACTIVE_STATES, PROACTIVE_ACTIONS
    keys = [k for a in actions + ("*",) for k in (a,) + tuple(f"{a}{SITUATION_SEPARATOR}{p}" for p in PHASES)]
    trans = f.sub("transitions", situations)
    for s in situations:
        if s in TERMINAL:
            continue
        if not trans.has(s):
            raise ConfigError(path, f"transitions.{s}", None, "missing")
        rows = trans.sub(s, keys)
        for p in PHASES:
            for k, a in enumerate(actions):
                key = next((c for c in (f"{a}{SITUATION_SEPARATOR}{p}", a, f"*{SITUATION_SEPARATOR}{p}", "*")
                            if rows.has(c)), None)
                if key is None:
                    raise ConfigError(path, f"transitions.{s}.{a}", None, "missing (and no '*' default row)")
                where = f"transitions.{s}.{key}"
                yield s, p, k, where, rows.raw(key), np.array(probability_row(path, where, rows.raw(key), situations))


def phase_flow(advance: dict[str, float]) -> dict[str, dict[str, float]]:
    """P(next phase | phase) for one of her steps, from P(the early / middle phase ends during one)."""
    return {"early": {"early": 1 - advance["early"], "middle": advance["early"]},
            "middle": {"middle": 1 - advance["middle"], "late": advance["middle"]}, "late": {"late": 1.0}}


def spread_over_phases(T: np.ndarray, k: int, i: int, row: np.ndarray, flow: dict[str, float]) -> None:
    """Add the situation row ``row`` (over :data:`PROACTIVE_STATES`) to T[k, i] over
    :func:`phased_states`: each non-terminal next situation split by ``flow`` over the next phases."""
    index = {name: j for j, name in enumerate(phased_states())}
    for j, nxt in enumerate(PROACTIVE_STATES):
        if row[j] == 0.0:
            continue
        if nxt in TERMINAL:
            T[k, i, index[nxt]] += row[j]
        else:
            for q, pq in flow.items():
                T[k, i, index[f"{nxt}{SITUATION_SEPARATOR}{q}"]] += row[j] * pq


def _phased_transitions(path, f: Fields, advance: dict[str, float]) -> np.ndarray:
    """T over :func:`phased_states` from per-situation rows (:func:`situation_rows`); a row's
    GlobalFail mass applies in the late phase and is spread over its other outcomes before."""
    states = phased_states()
    next_phase = phase_flow(advance)
    index = {name: i for i, name in enumerate(states)}
    gf = PROACTIVE_STATES.index("GlobalFail")
    T = np.zeros((len(PROACTIVE_ACTIONS), len(states), len(states)))
    for t in TERMINAL:
        T[:, index[t], index[t]] = 1.0
    for s, p, k, where, raw, row in situation_rows(path, f):
        i = index[f"{s}{SITUATION_SEPARATOR}{p}"]
        if p != "late":  # the product falls only when the clock has run out
            if row[gf] >= 1.0:
                raise ConfigError(path, where, raw, f"only GlobalFail, impossible in the {p} phase")
            row[gf] = 0.0
            row /= row.sum()
        spread_over_phases(T, k, i, row, next_phase[p])
    return T


def load_proactive_model(path=None, rewards_path=None) -> POMDP:
    path, data = load_yaml(path or model_path("proactive_robot.yaml"))
    f = Fields(path, "", data, ["name", "description", "discount", "clock", "transitions", "observation"])
    clock = f.sub("clock", CLOCK_FIELDS)
    adv = clock.sub("advance", ["early", "middle"])
    advance = {p: adv.number(p, low=0.0, high=1.0) for p in ("early", "middle")}
    S, A = phased_states(), PROACTIVE_ACTIONS
    T = _phased_transitions(path, f, advance)
    O, R = observation_and_rewards(path, f, rewards_path)
    return _create(path, name=f.string("name", "proactive"), states=S, actions=A, observations=CONTEXT_OBSERVATIONS,
                   T=T, O=O, R=R, discount=f.number("discount", low=0.0, high=0.999), terminal_states=TERMINAL)


def observation_and_rewards(path, f: Fields, rewards_path=None) -> tuple[np.ndarray, np.ndarray]:
    """O[a, s', o] from the file's factored 'observation' section (the phase observed exactly) and
    R[a, s, s'] from the shared reward table, over :func:`phased_states`."""
    S, A, sit = phased_states(), PROACTIVE_ACTIONS, PROACTIVE_STATES
    obs = f.sub("observation", ["gesture", "detected", "tray", "attempt"])
    factors = [_factor(path, obs, "gesture", sit, GESTURES), _factor(path, obs, "detected", sit, DETECTION),
               _factor(path, obs, "tray", sit, TRAYS), _factor(path, obs, "attempt", sit, ATTEMPTS)]
    joint = factors[0]
    for factor in factors[1:]:  # outer product per situation, in the order of CONTEXT_OBSERVATIONS
        joint = (joint[:, :, None] * factor[:, None, :]).reshape(len(sit), -1)
    O = np.zeros((len(S), len(CONTEXT_OBSERVATIONS)))
    for i, name in enumerate(S):
        base = joint[sit.index(situation(name))]
        if SITUATION_SEPARATOR in name:  # the phase is the clock's: observed exactly
            phase = np.eye(len(PHASES))[PHASES.index(name.split(SITUATION_SEPARATOR)[1])]
        elif name == "GlobalFail":  # the product falls after t_max: late
            phase = np.eye(len(PHASES))[PHASES.index("late")]
        else:  # a success can come at any time
            phase = np.full(len(PHASES), 1.0 / len(PHASES))
        O[i] = (base[:, None] * phase[None, :]).ravel()
    O = np.broadcast_to(O, (len(A), len(S), len(CONTEXT_OBSERVATIONS)))
    R_sit = load_rewards(rewards_path or model_path("robot_rewards.yaml"), sit, A)
    R = reward_on_next_state(R_sit[:, [sit.index(situation(name)) for name in S]])
    return O, R


def load_proactive_clock(t_max_s: float, path=None) -> TaskClock:
    """The task phases of the proactive model for a task limit of ``t_max_s`` seconds. The late
    phase starts ``late_before_t_max_s`` before t_max; with a short limit it starts at once and
    leaves no middle phase."""
    path, data = load_yaml(path or model_path("proactive_robot.yaml"))
    c = Fields(path, "", data).sub("clock", CLOCK_FIELDS)
    middle = c.number("middle_after_s", low=0.0)
    late = max(0.0, t_max_s - c.number("late_before_t_max_s", low=0.0))
    return TaskClock(min(middle, late), late)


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


def load_pomdpx_robot(path):
    """A proactive robot's POMDP from a POMDPX file, with the observation coding it needs: the
    authors' 12 symbols (:func:`.observation.reference_code`) or our 180 context symbols (None).
    Terminal states are what the file makes terminal (absorbing with zero reward under every
    action). Returns ``(model, observation_code)``; a model the cell cannot serve is a
    :class:`ConfigError` naming the file and the reason."""
    from ..pomdp.pomdpx import read_pomdpx
    from .observation import REFERENCE_OBSERVATIONS, reference_code
    model = read_pomdpx(path)
    terminal = model.implicit_terminal_states()
    if terminal:
        model = model.with_terminal_states(terminal)
    if tuple(model.observations) == CONTEXT_OBSERVATIONS:
        code = None
    elif model.n_observations == REFERENCE_OBSERVATIONS:
        code = reference_code
    else:
        raise ConfigError(path, "observations", model.n_observations,
                          f"the cell codes observations as the authors' {REFERENCE_OBSERVATIONS} symbols or our "
                          f"{len(CONTEXT_OBSERVATIONS)} context symbols (named as in cobot_drake.collab.observation)")
    unknown = [a for a in model.actions if a not in PROACTIVE_ACTIONS]
    if unknown:
        raise ConfigError(path, "actions", unknown, f"the arm executes only {', '.join(PROACTIVE_ACTIONS)}")
    return model, code
