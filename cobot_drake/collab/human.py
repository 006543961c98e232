"""The simulated human: MDP types from YAML, reactions to the robot, grasp physics, type schedule.

A human *type* is an MDP over :data:`HUMAN_STATES` and :data:`HUMAN_ACTIONS` whose policy comes
from value iteration (greedy or softmax). The types are a registry kept as data: every type named
in ``schedule.yaml`` is the file ``human_<type>.yaml`` beside it (its MDP, its ground-truth
readings and its display colour). Adding a type is adding that file and its schedule entry
(:func:`load_human_types`); a type name that is not registered is an error, never "normal". The
:class:`Human` runs one step at a time: it picks an action in its state, and its next state comes
from, in this order, (1) the robot's reaction rules (:class:`Reactions`, paper §4.1), (2) the
physical grasp outcome for a grasp attempt, (3) the type's transition table. GlobalSuccess and
GlobalFail are never sampled: they come from the trays (the task rules), so the human's state
always agrees with the physical world.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..pomdp.mdp import value_iteration
from ..pomdp.model import POMDP, ModelError
from ..pomdp.pomdpx import read_pomdpx
from .config import ConfigError, Fields, check_number, duration, load_yaml, lognormal_draw, model_files, \
    model_path, probability_row
from .ground_truth import TruthProfile

HUMAN_STATES = ("TaskHuman", "Evaluating", "FailedToGrasp", "NoAttention", "Tired", "Recovery",
                "WarningTheRobot", "RobotIsWarned", "GlobalSuccess", "GlobalFail", "TaskRobot")
HUMAN_ACTIONS = ("graspAttempt", "lookAround", "idle", "walkAway", "warnRobot")
OUTCOME_STATES = ("GlobalSuccess", "GlobalFail")  # set by the trays, never sampled
WORKING_STATES = ("Evaluating", "FailedToGrasp", "NoAttention", "Tired")  # where she works on the product herself
# she chooses to walk away only from these states: in the authors' logs she walked away only when Tired (8)
# or in Recovery (1), never while evaluating, after a failed lift or looking around (AUTHORS-LOGS §6)
WALKS_AWAY_FROM = ("Tired", "Recovery")
ROBOT_INTERVENTIONS = ("grasp",)

_S = {s: i for i, s in enumerate(HUMAN_STATES)}
_A = {a: i for i, a in enumerate(HUMAN_ACTIONS)}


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
        return self.policy[_S[state]]

    def next_state_probabilities(self, state: str, action: str, step: int | None = None) -> np.ndarray:
        """Her next state's probabilities; with ``step`` (her step of the task, from 1), states whose
        onset comes later are not reached and their share stays where she is."""
        p = self.mdp.T[_A[action], _S[state]]
        late = [_S[s] for s, k in self.onset if step is not None and step < k and p[_S[s]] > 0 and s != state]
        if not late:
            return p
        p = p.copy()
        p[_S[state]] += p[late].sum()
        p[late] = 0.0
        return p


def _policy_from(mdp: POMDP, kind: str, temperature: float) -> np.ndarray:
    """Her policy from the MDP's values, walking away only where :data:`WALKS_AWAY_FROM` allows
    (elsewhere the action is priced out before the values are computed, so no value counts on it)."""
    R = np.array(mdp.R)
    for i, state in enumerate(mdp.states):
        if state not in WALKS_AWAY_FROM + OUTCOME_STATES and not mdp.terminal[i]:
            R[_A["walkAway"], i, :] -= 1e3
    mdp = mdp.with_tables(R=R)
    sol = value_iteration(mdp)
    if kind == "greedy":
        p = np.zeros((mdp.n_states, mdp.n_actions))
        p[np.arange(mdp.n_states), sol.policy] = 1.0
        return p
    return sol.softmax_policy(temperature)


def load_human_type(path) -> HumanType:
    """A human type from its YAML file (see ``models/human_normal.yaml`` for the format)."""
    path, data = load_yaml(path)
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

    onset = ()
    if f.has("onset"):
        on = f.sub("onset", HUMAN_STATES)
        onset = tuple((s, int(on.number(s, low=1, high=100))) for s in HUMAN_STATES if on.has(s))
        for s, k in onset:
            if float(k) != on.number(s):
                raise ConfigError(path, f"onset.{s}", on.number(s), "a step of the task is a whole number, from 1")
    trans = f.sub("transitions", HUMAN_STATES)
    S, A = len(HUMAN_STATES), len(HUMAN_ACTIONS)
    T = np.zeros((A, S, S))
    for s in HUMAN_STATES:
        if s in OUTCOME_STATES:
            T[:, _S[s], _S[s]] = 1.0
            continue
        if not trans.has(s):
            raise ConfigError(path, f"transitions.{s}", None, "missing (every non-terminal state needs a row)")
        rows = trans.sub(s, HUMAN_ACTIONS + ("*",))
        for a in HUMAN_ACTIONS:
            key = a if rows.has(a) else "*"
            if not rows.has(key):
                raise ConfigError(path, f"transitions.{s}.{a}", None, "missing (and no '*' default row)")
            probs = probability_row(path, f"transitions.{s}.{key}", rows.raw(key), HUMAN_STATES)
            if a != "graspAttempt" and (probs[_S["GlobalSuccess"]] > 0 or probs[_S["GlobalFail"]] > 0):
                raise ConfigError(path, f"transitions.{s}.{key}", rows.raw(key),
                                  "only graspAttempt can lead to GlobalSuccess, and GlobalFail comes from t_max")
            if probs[_S["GlobalFail"]] > 0:
                raise ConfigError(path, f"transitions.{s}.{key}.GlobalFail", rows.raw(key),
                                  "GlobalFail comes from the t_max drop, not from the human")
            T[_A[a], _S[s]] = probs
    # a state's reward is paid on reaching it from another state, not for staying (else an
    # absorbing state such as Recovery would be worth r/(1-γ) and dominate every policy)
    R = r_act[:, None, None] + (r_next[None, None, :] * (1.0 - np.eye(S))[None, :, :])
    try:
        mdp = POMDP.create(name=f"human-{name}", states=HUMAN_STATES, actions=HUMAN_ACTIONS, observations=None,
                           T=T, R=R, discount=discount, terminal_states=OUTCOME_STATES)
    except ModelError as exc:
        raise ConfigError(path, "transitions", None, str(exc)) from None
    return HumanType(name, mdp, _policy_from(mdp, kind, temperature), scale, str(path), truth, colour, kind,
                     temperature, onset)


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


def model_file(name: str, models_dir=None) -> Path:
    """``name`` in ``models_dir`` where it is there, else the shipped model file of that name
    (``models_dir`` overlays the shipped models: :func:`~.config.model_files`)."""
    if models_dir is not None and (Path(models_dir) / name).is_file():
        return Path(models_dir) / name
    return model_path(name)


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


# --- reaction models ------------------------------------------------------------------------
# A reaction model is a file models/reactions_<name>.yaml; its `kind` names the rules it fills in.
@dataclass(frozen=True)
class Reactions:
    """How the human answers a robot that intervenes (grasps) or points: this project's reading
    of the paper's §4.1 (``kind: paper``).

    Approve means she lets the robot take over (her state becomes TaskRobot); otherwise she warns
    (WarningTheRobot, then the stop gesture). Trust scales every approval probability.
    """

    warn_when_not_needed: float = 0.9  # still grasping / evaluating / briefly distracted
    approve_when_tired: float = 0.95  # the intervention is right when she is tired
    distraction_steps_for_full_approval: float = 4.0  # approval ∝ time distracted
    approve_after_failure: float = 0.8  # failed to lift and not trying again now
    trust_probability: float = 2.0 / 3.0  # P(trust = yes) per scenario
    distrust_approval_scale: float = 0.5  # approvals are this much less likely without trust
    gives_up_after_warning: float = 0.0  # P(after her stop gesture she makes no further attempt)
    warning_delay_s: float = 0.0  # her stop gesture starts at least this long after the take-over began (median)
    answers_while_warning: bool = False  # she answers a take-over while warning or warned too
    name: str = "paper"
    warning_delay_sigma: float = 0.0  # log-normal spread of that delay (0: fixed)
    lead_in: float = 0.0  # P(a row of idling comes before her stop gesture)
    goes_on_after_accepting: bool = False  # accepting hands her the task's end as TaskRobot (False) or she goes on

    def approval_probability(self, state: str, action: str, counters: "Counters", trust: bool,
                             takeover_s: float = 0.0) -> float:
        if action == "graspAttempt":  # still trying: never wants the robot in the way
            p = 0.0
        elif state in ("Tired", "Recovery") or action == "walkAway":  # tired, or leaving it to the robot
            p = self.approve_when_tired
        elif state == "NoAttention":
            p = min(1.0, counters.no_attention / self.distraction_steps_for_full_approval)
        elif state == "FailedToGrasp":
            p = self.approve_after_failure
        elif state == "TaskRobot":
            p = 1.0
        else:  # TaskHuman, Evaluating, WarningTheRobot, RobotIsWarned: she does not need help
            p = 1.0 - self.warn_when_not_needed
        return p if trust else p * self.distrust_approval_scale


@dataclass(frozen=True)
class LoggedReactions:
    """The human of the authors' logged runs (``kind: logged``, AUTHORS-LOGS §4): she answers a
    take-over she can see with a stop gesture with a probability that falls with the time into
    the task (``warn_by_time``: from each bin's start, in seconds) and is scaled by her state at
    the take-over (``state_factor``); otherwise she stops working and lets the robot finish (with
    ``goes_on_after_accepting`` her steps go on as her type's, without a lift or a stop gesture). After
    her stop gesture she makes no further attempt in that task, and the gesture starts at least
    ``warning_delay_s`` after the take-over began (a log-normal draw around it with spread
    ``warning_delay_sigma``); with probability ``lead_in`` a row of idling comes first."""

    warn_by_time: tuple[tuple[float, float], ...]
    state_factor: tuple[tuple[str, float], ...]
    trust_probability: float
    distrust_factor: float = 1.0  # P(warn) is multiplied by this without trust
    gives_up_after_warning: float = 1.0  # P(she makes no further attempt after her stop gesture)
    warning_delay_s: float = 5.0
    answers_while_warning: bool = True
    name: str = "logged"
    warning_delay_sigma: float = 0.0
    lead_in: float = 0.0
    goes_on_after_accepting: bool = False  # after accepting she goes on as her type does, never lifting

    def warn_probability(self, state: str, trust: bool, takeover_s: float) -> float:
        p = 0.0
        for start, value in self.warn_by_time:
            if takeover_s >= start:
                p = value
        p *= dict(self.state_factor).get(state, 1.0)
        return min(1.0, p if trust else p * self.distrust_factor)

    def approval_probability(self, state: str, action: str, counters: "Counters", trust: bool,
                             takeover_s: float = 0.0) -> float:
        if state == "TaskRobot":
            return 1.0
        return 1.0 - self.warn_probability(state, trust, takeover_s)


def reaction_models(models_dir=None) -> tuple[str, ...]:
    """The names of the reaction models: each file ``reactions_<name>.yaml`` of the models (shipped or overlaid)."""
    return tuple(sorted(Path(n).stem[len("reactions_"):] for n in model_files(models_dir)
                        if n.startswith("reactions_") and n.endswith(".yaml")))


def reactions_file(name: str, models_dir=None) -> Path:
    """The file of reaction model ``name``; an unknown name is a :class:`ConfigError` listing the known ones."""
    path = model_file(f"reactions_{name}.yaml", models_dir)
    if not path.is_file():
        raise ConfigError(path.parent, "reactions", name, f"no such reaction model; available: "
                          f"{', '.join(reaction_models(models_dir))} (files reactions_NAME.yaml)")
    return path


def load_reactions(path=None):
    """A reaction model from its YAML file (default: ``reactions_paper.yaml``); ``kind`` picks the rules."""
    path, data = load_yaml(path or model_path("reactions_paper.yaml"))
    name = Path(path).stem.removeprefix("reactions_")
    kind = Fields(path, "", data).string("kind", "paper", choices=("paper", "logged"))
    if kind == "logged":
        return _load_logged(path, data, name)
    f = Fields(path, "", data, ["kind", "description", "warn_when_not_needed", "approve_when_tired",
                                "distraction_steps_for_full_approval", "approve_after_failure",
                                "trust_probability", "distrust_approval_scale"])
    return Reactions(
        warn_when_not_needed=f.number("warn_when_not_needed", low=0, high=1),
        approve_when_tired=f.number("approve_when_tired", low=0, high=1),
        distraction_steps_for_full_approval=f.number("distraction_steps_for_full_approval", low=1e-6),
        approve_after_failure=f.number("approve_after_failure", low=0, high=1),
        trust_probability=f.number("trust_probability", low=0, high=1),
        distrust_approval_scale=f.number("distrust_approval_scale", low=0, high=1),
        name=name,
    )


def _load_logged(path, data, name) -> LoggedReactions:
    f = Fields(path, "", data, ["kind", "description", "warn_by_time", "state_factor", "trust_probability",
                                "distrust_factor", "gives_up_after_warning", "answers_while_warning",
                                "warning_delay_s", "warning_lead_in", "goes_on_after_accepting"])
    bins = f.sub("warn_by_time")
    times = []
    for key in bins.data:
        try:
            start = float(str(key).rstrip("s"))
        except ValueError:
            raise ConfigError(path, bins.name(str(key)), key, "a bin is named by its start in seconds, e.g. 15s") from None
        times.append((start, bins.number(key, low=0.0, high=1.0)))
    times.sort()
    if not times or times[0][0] != 0.0:
        raise ConfigError(path, "warn_by_time", list(bins.data), "the first bin must start at 0s")
    factors = f.sub("state_factor", HUMAN_STATES)
    delay, sigma = duration(path, "warning_delay_s", f.raw("warning_delay_s"))
    if delay > 30.0:
        raise ConfigError(path, "warning_delay_s", delay, "must be <= 30")
    return LoggedReactions(tuple(times), tuple((s, factors.number(s, low=0.0, high=10.0)) for s in factors.data),
                           f.number("trust_probability", low=0, high=1), f.number("distrust_factor", low=0, high=10),
                           f.number("gives_up_after_warning", low=0.0, high=1.0), delay,
                           _reasoned_flag(path, f, "answers_while_warning"), name, sigma,
                           f.number("warning_lead_in", low=0.0, high=1.0) if f.has("warning_lead_in") else 0.0,
                           _reasoned_flag(path, f, "goes_on_after_accepting") if f.has("goes_on_after_accepting")
                           else False)


def _reasoned_flag(path, f: Fields, key: str) -> bool:
    """``key: {value: true|false, why: "reason"}``."""
    g = f.sub(key, ["value", "why"])
    flag = g.raw("value")
    if not isinstance(flag, bool):
        raise ConfigError(path, f"{key}.value", flag, "expected true or false")
    g.string("why")
    return flag


# --- grasp physics and the type schedule ----------------------------------------------------
@dataclass(frozen=True)
class Bands:
    """Piecewise-linear values over task indices: each band (first, last, start, end)."""

    bands: tuple[tuple[int, int, float, float], ...]

    def at(self, task: int) -> float:
        for first, last, start, end in self.bands:
            if first <= task <= last:
                return start if last == first else start + (end - start) * (task - first) / (last - first)
        return 0.0


@dataclass(frozen=True)
class Schedule:
    """P(type | task index) and P(grasp fails | task index); task indices start at 1. The first
    task and whatever probability the bands leave go to ``default_type``."""

    type_bands: dict[str, Bands]  # for every type but the default one
    grasp_failure: Bands
    default_type: str = "normal"
    source: str = "schedule"
    landing_while_arm_reaches: float = 1.0  # P(her lift lands | the arm reaches for the product during it)

    @property
    def type_names(self) -> tuple[str, ...]:
        """Every scheduled type: the default one first, then the banded ones in file order."""
        return (self.default_type,) + tuple(self.type_bands)

    def type_probabilities(self, task: int) -> dict[str, float]:
        d = self.default_type
        p = {t: self.type_bands[t].at(task) for t in self.type_bands}
        p[d] = 1.0 - sum(p.values())
        if p[d] < -1e-9:
            raise ValueError(f"schedule: type probabilities for task {task} exceed 1: {p}")
        p[d] = max(p[d], 0.0)
        return {t: p[t] for t in self.type_names}

    def draw_type(self, task: int, rng: np.random.Generator) -> str:
        p = self.type_probabilities(task)
        return str(rng.choice(self.type_names, p=np.array(list(p.values())) / sum(p.values())))

    def grasp_failure_probability(self, task: int) -> float:
        return self.grasp_failure.at(task)


def _bands(file, f: Fields, key: str, low=0.0, high=1.0) -> Bands:
    raw = f.raw(key)
    if not isinstance(raw, list) or not raw:
        raise ConfigError(file, f.name(key), raw, "expected a list of bands")
    out = []
    for i, band in enumerate(raw):
        b = Fields(file, f"{f.name(key)}[{i}]", band, ["tasks", "values", "why"])
        tasks = b.raw("tasks")
        if not (isinstance(tasks, list) and len(tasks) == 2 and all(isinstance(t, int) for t in tasks)
                and 1 <= tasks[0] <= tasks[1]):
            raise ConfigError(file, b.name("tasks"), tasks, "expected [first, last] task indices, 1 <= first <= last")
        values = b.raw("values")
        if not (isinstance(values, list) and len(values) == 2):
            raise ConfigError(file, b.name("values"), values, "expected [value at first, value at last]")
        start = check_number(file, b.name("values[0]"), values[0], low, high, reasoned=False)
        end = check_number(file, b.name("values[1]"), values[1], low, high, reasoned=False)
        b.string("why")
        out.append((tasks[0], tasks[1], start, end))
    return Bands(tuple(out))


def load_schedule(path=None) -> Schedule:
    path, data = load_yaml(path or model_path("schedule.yaml"))
    f = Fields(path, "", data, ["description", "default_type", "types", "grasp_failure", "landing_while_arm_reaches"])
    default = f.string("default_type", "normal")
    types = f.sub("types")
    for name in types.data:
        if not isinstance(name, str) or not name.isidentifier() or name == default:
            raise ConfigError(path, f"types.{name}", name, "a type name is a single word, other than default_type")
    type_bands = {t: _bands(path, types, t) for t in types.data}
    landing = f.number("landing_while_arm_reaches", low=0.0, high=1.0) if f.has("landing_while_arm_reaches") else 1.0
    sched = Schedule(type_bands, _bands(path, f, "grasp_failure"), default, str(path), landing)
    for k in range(1, 201):
        try:
            sched.type_probabilities(k)
        except ValueError as exc:
            raise ConfigError(path, "types", k, str(exc)) from None
    return sched


# --- the running human -----------------------------------------------------------------------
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


@dataclass
class StepOutcome:
    action: str  # the human's action this step
    next_state: str  # before the trays: GlobalSuccess/GlobalFail are set by the task rules
    grasp_succeeded: bool  # a successful lift: the product is being placed in a green container
    warned: bool  # this step is the stop gesture
    approved_robot: bool
    reaction: str | None = None  # "accepted" | "refused": her answer to a take-over during this step


@dataclass
class Human:
    """One simulated person over a scenario: type per task, trust per scenario, counters per task.

    Her random numbers come from separate streams (:meth:`create`): the type of every task and
    her trust from their own, each task's grasp outcomes from a stream of that task, and her
    choices and reactions from the rest. So every condition of an experiment meets the same type
    sequence, trust and (attempt by attempt) grasp outcomes, whatever the robot does; her step
    lengths, choices and reactions come from streams of each task, so a task meets the same draws
    whatever happened in the tasks before it."""

    types: dict[str, HumanType]
    reactions: Reactions
    schedule: Schedule
    rng: np.random.Generator  # her choices, transitions and reactions
    trust: bool = True
    type_name: str = "normal"
    state: str = "TaskHuman"
    counters: Counters = field(default_factory=Counters)
    task: int = 0
    away: bool = False
    rng_type: np.random.Generator | None = None  # the type of each task (None: ``rng``)
    grasp_seed: np.random.SeedSequence | None = None  # each task's grasp outcomes (None: ``rng``)
    rng_grasp: np.random.Generator | None = None
    gave_up: bool = False  # she warned the robot off and leaves the task to it
    warn_from_s: float | None = None  # her stop gesture may start from this time
    lead_in: bool = False  # a row of idling comes before her stop gesture
    duration_seed: np.random.SeedSequence | None = None  # each task's step lengths (None: ``rng``)
    rng_duration: np.random.Generator | None = None
    choice_seed: np.random.SeedSequence | None = None  # each task's choices and reactions (None: one ``rng``)
    chooser: object | None = None  # a person's picks (collab.operator.OperatorChoices) instead of her type's
    steps: int = 0  # her steps resolved in this task
    yielded: bool = False  # she let the robot take over and goes on as her type does, without lifting

    @classmethod
    def create(cls, seed, types=None, reactions=None, schedule=None) -> "Human":
        """A person from ``seed`` (a SeedSequence, or a Generator to draw one from)."""
        if isinstance(seed, np.random.Generator):
            seed = np.random.SeedSequence(int(seed.integers(2 ** 63)))
        choices, kind, trust_seed, grasp, durations = seed.spawn(5)
        reactions = reactions or load_reactions()
        trust = bool(np.random.default_rng(trust_seed).random() < reactions.trust_probability)
        return cls(types or default_human_types(), reactions, schedule or load_schedule(),
                   np.random.default_rng(choices), trust, rng_type=np.random.default_rng(kind), grasp_seed=grasp,
                   duration_seed=durations, choice_seed=choices)

    def start_task(self, task: int, type_name: str | None = None) -> None:
        """New product: the type is drawn from the schedule (first task: its default type), state TaskHuman."""
        self.task = task
        first = self.schedule.default_type
        self.type_name = type_name or (first if task == 1 else
                                       self.schedule.draw_type(task, self.rng_type or self.rng))
        if self.type_name not in self.types:
            raise KeyError(f"human type {self.type_name!r} is not registered; known: {sorted(self.types)}")
        for seed, name in ((self.grasp_seed, "rng_grasp"), (self.duration_seed, "rng_duration"),
                           (self.choice_seed, "rng")):
            if seed is not None:  # a stream of this task's own: what the robot did in earlier tasks moves nothing
                setattr(self, name, np.random.default_rng(np.random.SeedSequence(seed.entropy,
                                                                                 spawn_key=seed.spawn_key + (task,))))
        self.state = "TaskHuman"
        self.counters = Counters()
        self.away = self.gave_up = self.lead_in = False
        self.steps = 0
        self.yielded = False
        self.warn_from_s = None

    def __deepcopy__(self, memo):
        """Copy what changes (state, counters); share the immutable types, reactions and schedule,
        and the random generators, so Drake's per-update copies of abstract state stay cheap. (The
        diagram commits every update in order, so a shared generator draws the same sequence.)"""
        import copy
        twin = copy.copy(self)
        twin.counters = copy.copy(self.counters)
        return twin

    @property
    def type(self) -> HumanType:
        return self.types[self.type_name]

    @property
    def present(self) -> bool:
        return not self.away

    def choose_action(self, now: float | None = None, step: int = 0) -> str:
        """Her next action: an operator's pick if a person plays her (``chooser``), else her type's."""
        if self.chooser is not None:
            picked = self.chooser.take(now, self.task, step)
            if picked is not None:
                return picked
            if self.chooser.fallback == "idle":
                return "idle"
        s = self.state
        if s == "WarningTheRobot":
            return "warnRobot"  # the warning state is followed by the stop gesture (paper §3.3)
        if s in ("Recovery",) or self.away:
            return "walkAway"  # gone for the rest of the task
        if s == "TaskHuman":
            return "idle"  # every task starts with a look at the new product
        if s in ("TaskRobot",) + OUTCOME_STATES or self.gave_up:
            return "idle"  # the robot has the task, or she left it to the robot after warning it off
        p = self.type.action_probabilities(s)
        if self.yielded:  # she lets the robot finish: no lift of hers, no stop gesture
            p = p.copy()
            p[[_A["graspAttempt"], _A["warnRobot"]]] = 0.0
            if p.sum() <= 0:
                return "idle"
            p = p / p.sum()
        return HUMAN_ACTIONS[int(self.rng.choice(len(HUMAN_ACTIONS), p=p))]

    def draw_grasp_success(self) -> bool:
        """The physical outcome of a grasp attempt now (fails more often late in the scenario)."""
        p_fail = min(0.95, self.schedule.grasp_failure_probability(self.task) * self.type.grasp_failure_scale)
        return bool((self.rng_grasp or self.rng).random() >= p_fail)

    def step(self, action: str, robot_action: str | None, grasp_success: bool | None = None,
             takeover_s: float = 0.0, takeover_at: float | None = None, grasp_first: bool = False) -> StepOutcome:
        """Resolve one step: ``action`` is hers, ``robot_action`` what the robot did during it,
        ``grasp_success`` the physical outcome of her grasp (drawn here when not given). For a
        take-over, ``takeover_s`` is when it began into the task and ``takeover_at`` on the clock.
        With ``grasp_first`` (the take-over came while her grasp was in flight and the arm has not
        lifted the product) her grasp resolves first: a successful lift lands and she does not
        answer; after a failed one she answers the take-over from FailedToGrasp."""
        s, rng = self.state, self.rng
        self.steps += 1
        warned = action == "warnRobot"
        approved = False
        reaction = None
        grasp_ok = False
        if action == "walkAway":
            self.away = True  # she has left, whatever the robot does meanwhile
        if robot_action == "cancel":
            self.yielded = False  # the robot gave the product back
        give_up = self.reactions.gives_up_after_warning
        if warned and give_up > 0 and (give_up >= 1 or rng.random() < give_up):
            self.gave_up = True
        answers = robot_action in ROBOT_INTERVENTIONS and self.chooser is None and not self.yielded and \
            (self.reactions.answers_while_warning or s not in ("WarningTheRobot", "RobotIsWarned"))
        # (a person playing her answers with her own gestures: a stop gesture cancels the take-over)
        landed = False
        if answers and grasp_first and action == "graspAttempt" and s not in OUTCOME_STATES + ("TaskRobot",):
            landing = self.schedule.landing_while_arm_reaches
            if landing < 1.0:  # the arm reaching for the product decides whether her lift lands
                landed = bool(rng.random() < landing)
            else:
                landed = self.draw_grasp_success() if grasp_success is None else bool(grasp_success)
            grasp_ok = landed
            if landed:
                answers = False  # she does not answer: her lift is done
            else:
                s, action = "FailedToGrasp", None  # she answers after her failed lift, from there
                self.counters.observe(s)
        if s in OUTCOME_STATES or s == "TaskRobot":
            nxt = s
        elif landed:
            nxt = "Evaluating"  # her lift lands (GlobalSuccess once it does)
        elif s == "WarningTheRobot" and action != "warnRobot":
            nxt = s  # she watched the robot before her stop gesture
        elif answers:
            p = self.reactions.approval_probability(s, action, self.counters, self.trust, takeover_s)
            approved = bool(rng.random() < p)
            reaction = "accepted" if approved else "refused"
            nxt = "TaskRobot" if approved else "WarningTheRobot"
            if approved and self.reactions.goes_on_after_accepting:
                self.yielded = True
                nxt = self._draw_next(s, action or "idle")
            if not approved and takeover_at is not None:
                r = self.reactions
                self.warn_from_s = takeover_at + lognormal_draw(r.warning_delay_s, r.warning_delay_sigma, rng)
                self.lead_in = r.lead_in > 0 and bool(rng.random() < r.lead_in)
        elif robot_action == "point" and s == "NoAttention":
            nxt = "Evaluating"  # reminded: back to the product
        elif action == "graspAttempt":
            grasp_ok = self.draw_grasp_success() if grasp_success is None else bool(grasp_success)
            nxt = "Evaluating" if grasp_ok else "FailedToGrasp"  # success: GlobalSuccess once it lands
        else:
            nxt = self._draw_next(s, action)
        if self.away and nxt not in ("TaskRobot",) + OUTCOME_STATES:
            nxt = "Recovery"
        self.state = nxt
        self.counters.observe(nxt)
        return StepOutcome(action or "graspAttempt", nxt, grasp_ok, warned, approved, reaction)

    def _draw_next(self, state: str, action: str) -> str:
        """Her next state from her type's row (outcomes excluded: the trays set them)."""
        p = self.type.next_state_probabilities(state, action, self.steps).copy()
        p[[_S[o] for o in OUTCOME_STATES]] = 0.0
        return HUMAN_STATES[int(self.rng.choice(len(HUMAN_STATES), p=p / p.sum()))] if p.sum() > 0 else state

    def set_outcome(self, success: bool) -> None:
        """The trays decided the task: the human's state follows the physical world."""
        self.state = "GlobalSuccess" if success else "GlobalFail"
