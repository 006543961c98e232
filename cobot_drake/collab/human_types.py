"""Human types: each an MDP over :data:`HUMAN_STATES` and :data:`HUMAN_ACTIONS` whose policy comes
from value iteration (greedy or softmax), read from ``human_<type>.yaml`` or a POMDPX file.

The types are a registry kept as data: every type named in ``schedule.yaml`` is the file
``human_<type>.yaml`` beside it (its MDP, its ground-truth readings and its display colour). Adding
a type is adding that file and its schedule entry (:func:`load_human_types`); a type name that is
not registered is an error, never "normal"."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..pomdp.mdp import value_iteration
from ..pomdp.model import POMDP, ModelError
from ..pomdp.pomdpx import read_pomdpx
from .config import ConfigError, Fields, load_yaml, model_file, probability_row
from .ground_truth import TruthProfile
from .schedule import Schedule, load_schedule


HUMAN_STATES = ("TaskHuman", "Evaluating", "FailedToGrasp", "NoAttention", "Tired", "Recovery",
                "WarningTheRobot", "RobotIsWarned", "GlobalSuccess", "GlobalFail", "TaskRobot")


HUMAN_ACTIONS = ("graspAttempt", "lookAround", "idle", "walkAway", "warnRobot")


OUTCOME_STATES = ("GlobalSuccess", "GlobalFail")  # set by the trays, never sampled


WORKING_STATES = ("Evaluating", "FailedToGrasp", "NoAttention", "Tired")  # where she works on the product herself


# she chooses to walk away only from these states: in the authors' logs she walked away only when Tired (8)
# or in Recovery (1), never while evaluating, after a failed lift or looking around (AUTHORS-LOGS §6)
WALKS_AWAY_FROM = ("Tired", "Recovery")


ROBOT_INTERVENTIONS = ("grasp",)


STATE_INDEX = {s: i for i, s in enumerate(HUMAN_STATES)}


ACTION_INDEX = {a: i for i, a in enumerate(HUMAN_ACTIONS)}


@dataclass(frozen=True)
class HumanType:
    """One type's MDP and its action policy π(a|s)."""

    name: str
    mdp: POMDP
    policy: np.ndarray  # (S, A) action probabilities
    grasp_failure_scale: float = 1.0
    source: str = ""
    truth: TruthProfile = TruthProfile()  # how its steps read as the proactive robot's situations
    colour: tuple[float, float, float] = (0.6, 0.6, 0.6)  # of its marker in the Meshcat view
    policy_kind: str = "greedy"  # how the policy was made from the MDP's values: greedy | softmax
    temperature: float = 1.0  # of a softmax policy
    onset: tuple[tuple[str, int], ...] = ()  # (state, k): her transitions reach the state only from her k-th step of a task

    def action_probabilities(self, state: str) -> np.ndarray:
        return self.policy[STATE_INDEX[state]]

    def next_state_probabilities(self, state: str, action: str, step: int | None = None) -> np.ndarray:
        """Her next state's probabilities; with ``step`` (her step of the task, from 1), states whose
        onset comes later are not reached and their share stays where she is."""
        p = self.mdp.T[ACTION_INDEX[action], STATE_INDEX[state]]
        late = [STATE_INDEX[s] for s, k in self.onset
                if step is not None and step < k and s != state and p[STATE_INDEX[s]] > 0]
        if not late:
            return p
        p = p.copy()
        p[STATE_INDEX[state]] += p[late].sum()
        p[late] = 0.0
        return p


def _policy_from(mdp: POMDP, kind: str, temperature: float) -> np.ndarray:
    """Her policy from the MDP's values, walking away only where :data:`WALKS_AWAY_FROM` allows
    (elsewhere the action is priced out before the values are computed, so no value counts on it)."""
    R = np.array(mdp.R)
    for i, state in enumerate(mdp.states):
        if state not in WALKS_AWAY_FROM + OUTCOME_STATES and not mdp.terminal[i]:
            R[ACTION_INDEX["walkAway"], i, :] -= 1e3
    mdp = mdp.with_tables(R=R)
    sol = value_iteration(mdp)
    if kind == "greedy":
        p = np.zeros((mdp.n_states, mdp.n_actions))
        p[np.arange(mdp.n_states), sol.policy] = 1.0
    else:
        p = sol.softmax_policy(temperature)
    p.setflags(write=False)  # shared by every cell that loads the same file (as the MDP's tables are)
    return p


def load_human_type(path) -> HumanType:
    """A human type from its YAML file (see ``models/human_normal.yaml`` for the format). A file
    read before with the same text gives the same (immutable) type without solving its MDP again:
    every run of a study loads the same four files."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError:  # load_yaml names the file and why it cannot be read
        return _load_human_type.__wrapped__(path, None)
    return _load_human_type(path, text)


@functools.lru_cache(maxsize=64)  # keyed by the path and the whole text: an edited file is read afresh
def _load_human_type(path: Path, text: str | None) -> HumanType:
    path, data = load_yaml(path, text=text)
    f = Fields(path, "", data, ["type", "description", "discount", "policy", "grasp_failure_scale",
                                "rewards", "action_costs", "transitions", "ground_truth", "colour", "onset"])
    name = f.string("type")
    if not name.isidentifier():
        raise ConfigError(path, "type", name, "a type name is a single word (letters, digits, _)")
    truth = _truth_profile(path, f)
    colour = _colour(path, f)
    discount = f.number("discount", low=0.0, high=0.999)
    pol = f.sub("policy", ["kind", "temperature"])
    kind = pol.string("kind", choices=("greedy", "softmax"))
    temperature = pol.number("temperature", low=1e-6) if kind == "softmax" else 1.0
    scale = f.number("grasp_failure_scale", low=0.0, high=3.0) if f.has("grasp_failure_scale") else 1.0

    rewards = f.sub("rewards", HUMAN_STATES)
    r_next = np.array([rewards.number(s) if rewards.has(s) else 0.0 for s in HUMAN_STATES])
    costs = f.sub("action_costs", HUMAN_ACTIONS) if f.has("action_costs") else None
    r_act = np.array([costs.number(a) if costs is not None and costs.has(a) else 0.0 for a in HUMAN_ACTIONS])

    onset = []
    on = f.sub("onset", HUMAN_STATES) if f.has("onset") else None
    for s in HUMAN_STATES:
        if on is not None and on.has(s):
            k = on.number(s, low=1, high=100)
            if k != int(k):
                raise ConfigError(path, f"onset.{s}", k, "a step of the task is a whole number, from 1")
            onset.append((s, int(k)))
    trans = f.sub("transitions", HUMAN_STATES)
    S, A = len(HUMAN_STATES), len(HUMAN_ACTIONS)
    T = np.zeros((A, S, S))
    for s in HUMAN_STATES:
        if s in OUTCOME_STATES:
            T[:, STATE_INDEX[s], STATE_INDEX[s]] = 1.0
            continue
        if not trans.has(s):
            raise ConfigError(path, f"transitions.{s}", None, "missing (every non-terminal state needs a row)")
        rows = trans.sub(s, HUMAN_ACTIONS + ("*",))
        for a in HUMAN_ACTIONS:
            key = a if rows.has(a) else "*"
            if not rows.has(key):
                raise ConfigError(path, f"transitions.{s}.{a}", None, "missing (and no '*' default row)")
            probs = probability_row(path, f"transitions.{s}.{key}", rows.raw(key), HUMAN_STATES)
            if a != "graspAttempt" and (probs[STATE_INDEX["GlobalSuccess"]] > 0 or probs[STATE_INDEX["GlobalFail"]] > 0):
                raise ConfigError(path, f"transitions.{s}.{key}", rows.raw(key),
                                  "only graspAttempt can lead to GlobalSuccess, and GlobalFail comes from t_max")
            if probs[STATE_INDEX["GlobalFail"]] > 0:
                raise ConfigError(path, f"transitions.{s}.{key}.GlobalFail", rows.raw(key),
                                  "GlobalFail comes from the t_max drop, not from the human")
            T[ACTION_INDEX[a], STATE_INDEX[s]] = probs
    # a state's reward is paid on reaching it from another state, not for staying (else an
    # absorbing state such as Recovery would be worth r/(1-γ) and dominate every policy)
    R = r_act[:, None, None] + (r_next[None, None, :] * (1.0 - np.eye(S))[None, :, :])
    try:
        mdp = POMDP.create(name=f"human-{name}", states=HUMAN_STATES, actions=HUMAN_ACTIONS, observations=None,
                           T=T, R=R, discount=discount, terminal_states=OUTCOME_STATES)
    except ModelError as exc:
        raise ConfigError(path, "transitions", None, str(exc)) from None
    return HumanType(name, mdp, _policy_from(mdp, kind, temperature), scale, str(path), truth, colour, kind,
                     temperature, tuple(onset))


def _truth_profile(path, f: Fields) -> TruthProfile:
    if not f.has("ground_truth"):
        return TruthProfile()
    g = f.sub("ground_truth", ["evaluating", "no_attention", "long_evaluation", "why"])
    g.string("why")
    values = {}
    for key in ("evaluating", "no_attention", "long_evaluation"):
        if g.has(key):
            values[key] = g.string(key)
    try:
        return TruthProfile(**values)
    except ValueError as exc:
        key = str(exc).split(":")[0].split(".")[-1]
        raise ConfigError(path, f"ground_truth.{key}", values.get(key), str(exc).split(": ", 1)[1]) from None


def _colour(path, f: Fields) -> tuple[float, float, float]:
    if not f.has("colour"):
        return HumanType.colour
    v = f.raw("colour")
    if not (isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                        and 0 <= x <= 1 for x in v)):
        raise ConfigError(path, "colour", v, "expected [red, green, blue], each in [0, 1]")
    return tuple(float(x) for x in v)


STATE_ABBREVIATIONS = {"GS": "GlobalSuccess", "GF": "GlobalFail", "TR": "TaskRobot", "TH": "TaskHuman"}


def load_human_type_pomdpx(path, type_name: str, policy: str | None = None, temperature: float | None = None,
                           grasp_failure_scale: float = 1.0, base: HumanType | None = None,
                           terminal=None) -> HumanType:
    """A human type from a POMDPX MDP that uses :data:`HUMAN_STATES` and :data:`HUMAN_ACTIONS`,
    solved as its file defines it: a state is terminal only where the file makes it absorbing with
    zero reward under every action (:meth:`POMDP.implicit_terminal_states`), or where ``terminal`` (names,
    or GS/GF/TR/TH) says so. A DESPOT-style file, whose GlobalSuccess is absorbing and pays a
    reward on every step there, thus keeps the value of finishing. (The simulator still takes
    success and failure from the trays, whatever the MDP would sample.) ``base``, the registered
    type it replaces, lends its ground-truth readings, its colour and, unless ``policy`` and
    ``temperature`` are given, how she picks among the MDP's actions (a POMDPX file holds an MDP,
    not a person's decision noise: the shipped types are softmax at 0.4, and a greedy stubborn
    type idles for ever). Without a base the policy is greedy."""
    path = Path(path)
    mdp = read_pomdpx(path)
    missing = [s for s in HUMAN_STATES if s not in mdp.states] + [a for a in HUMAN_ACTIONS if a not in mdp.actions]
    if missing:
        raise ConfigError(path, "ValueEnum", missing, "the human model must name these states and actions")
    if terminal is None:
        terminal = mdp.implicit_terminal_states()
    terminal = tuple(STATE_ABBREVIATIONS.get(t, t) for t in terminal)
    unknown = [t for t in terminal if t not in HUMAN_STATES]
    if unknown:
        raise ConfigError(path, "terminal", unknown, f"unknown human state; known: {', '.join(HUMAN_STATES)}")
    order_s = [mdp.states.index(s) for s in HUMAN_STATES]
    order_a = [mdp.actions.index(a) for a in HUMAN_ACTIONS]
    T = mdp.T[np.ix_(order_a, order_s, order_s)]
    R = mdp.R[np.ix_(order_a, order_s, order_s)]
    mdp = POMDP.create(name=f"human-{type_name}", states=HUMAN_STATES, actions=HUMAN_ACTIONS, observations=None,
                       T=T, R=R, discount=mdp.discount, terminal_states=terminal)
    extra = {} if base is None else {"truth": base.truth, "colour": base.colour}
    policy = policy or (base.policy_kind if base is not None else "greedy")
    temperature = temperature if temperature is not None else (base.temperature if base is not None else 1.0)
    return HumanType(type_name, mdp, _policy_from(mdp, policy, temperature), grasp_failure_scale, str(path), **extra,
                     policy_kind=policy, temperature=temperature)


def despot_style(t: HumanType) -> POMDP:
    """``t``'s MDP as a DESPOT user writes one: no terminal state; GlobalSuccess absorbing and
    paying c = r(1 − γ) on every step there (r: what reaching it pays beside the action's cost).
    Being there is then worth c / (1 − γ) = r, as our terminal GlobalSuccess is worth r on entry
    and nothing after, so the policy is the same. Write it with :func:`cobot_drake.pomdp.write_pomdpx`."""
    m, gs = t.mdp, HUMAN_STATES.index("GlobalSuccess")
    R = np.array(m.R)
    idx = np.arange(m.n_states)
    stay = R[:, idx, idx]  # staying pays the action's cost only
    live = [i for i in range(m.n_states) if i != gs and not m.terminal[i]]
    r = R[:, live, gs] - stay[:, live]
    if not np.allclose(r, r.flat[0]):
        raise ValueError(f"{t.name}: reaching GlobalSuccess does not pay one reward beside the action costs")
    c = float(r.flat[0]) * (1.0 - m.discount)
    R[:, live, gs] = stay[:, live] + c
    R[:, gs, :] = 0.0
    R[:, gs, gs] = c
    return POMDP.create(name=m.name, states=m.states, actions=m.actions, observations=None, T=m.T, R=R,
                        discount=m.discount)


def load_human_types(models_dir=None, schedule: "Schedule | None" = None) -> dict[str, HumanType]:
    """The registered human types, in the schedule's order: for each type the schedule names,
    ``human_<type>.yaml`` from ``models_dir`` (default: the shipped models). A scheduled type
    without its file, a file whose ``type`` is not its name, and a type file the schedule never
    names are errors."""
    schedule = schedule or load_schedule(model_file("schedule.yaml", models_dir))
    types = {}
    for name in schedule.type_names:
        path = model_file(f"human_{name}.yaml", models_dir)
        if not path.is_file():
            raise ConfigError(schedule.source, f"types.{name}", name, f"no model file {path}")
        t = load_human_type(path)
        if t.name != name:
            raise ConfigError(path, "type", t.name, f"the file human_{name}.yaml must define type '{name}'")
        types[name] = t
    # a type file of the user's folder that the schedule does not name is a mistake; a shipped one is just unused
    for path in sorted(Path(models_dir).glob("human_*.yaml")) if models_dir is not None else ():
        name = path.stem[len("human_"):]
        if name not in types:
            raise ConfigError(schedule.source, "types", name, f"{path.name} defines a human type that the schedule "
                              f"never names; add it under 'types' (or 'default_type')")
    return types


def default_human_types() -> dict[str, HumanType]:
    return load_human_types()


@dataclass
class Counters:
    """Steps spent in each state of the current episode of trouble (reference §3); all reset
    when the human is back at TaskHuman or TaskRobot and at every new task."""

    evaluating: int = 0
    no_attention: int = 0
    failed: int = 0
    tired: int = 0

    def observe(self, state: str) -> None:
        if state in ("TaskHuman", "TaskRobot"):
            self.evaluating = self.no_attention = self.failed = self.tired = 0
        elif state == "Evaluating":
            self.evaluating += 1
        elif state == "NoAttention":
            self.no_attention += 1
        elif state == "FailedToGrasp":
            self.failed += 1
        elif state == "Tired":
            self.tired += 1
