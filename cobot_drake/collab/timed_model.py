"""The proactive model whose time-dependent numbers come from the world's timing, and the
answers it learns. Pure Python.

:func:`derive` computes every time-dependent number of the model from :class:`.timing.Timing`
(``models/timing.yaml``), each by a formula that is its reason (:attr:`Derived.reasons`);
:func:`load_timed_proactive_model` builds the POMDP from ``models/proactive_timed.yaml`` (the
numbers that are not about time) and those. :class:`AnswerLearner` keeps a Beta posterior of
P(she answers an action with a stop gesture | the robot's situation estimate, the task phase)
for the take-over and the reminder, starting from the designed rows, and rebuilds the model's rows
from it (:meth:`AnswerLearner.model`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..pomdp.model import POMDP
from .config import ConfigError, Fields, load_yaml, model_path
from .observation import CONTEXT_OBSERVATIONS, TaskClock
from .prior import Prior
from .robot_models import (PROACTIVE_ACTIONS, PROACTIVE_STATES, SITUATION_SEPARATOR, TERMINAL, _create,
                           observation_and_rewards, phase_flow, phased_states, situation, situation_rows,
                           spread_over_phases)
from .timing import Timing

# the step the robot sees her doing, by its HAR label: (her action, her state) of its length in timing.yaml
STEP_OF_GESTURE = {"idle": ("idle", "Evaluating"), "lookAround": ("lookAround", "NoAttention"),
                   "graspAttempt": ("graspAttempt", None), "walkAway": ("walkAway", None),
                   "warnRobot": ("warnRobot", None)}
LEARNED_ACTIONS = ("grasp", "point")  # the actions she answers, with a stop gesture or not


@dataclass(frozen=True)
class Derived:
    """The model's time-dependent numbers (seconds into the task, probabilities per step of hers)."""

    last_chance_s: float  # the last decision at which a planned take-over lifts the product in time
    middle_after_s: float
    late_after_s: float  # for her evaluating step; per gesture in late_by_gesture
    late_by_gesture: tuple[tuple[str, float], ...]
    advance_early: float
    advance_middle: float
    late_hazard: float
    takeover_pace: float
    early_hazard: float = 0.0  # the same chance over the early and the middle phase
    middle_hazard: float = 0.0
    reasons: dict = field(default_factory=dict, compare=False)

    @property
    def clock(self) -> TaskClock:
        late = max(0.0, self.late_after_s)
        return TaskClock(min(self.middle_after_s, late), late,
                         tuple((g, max(0.0, s)) for g, s in self.late_by_gesture))


def _lognormal_survival(u: float, median: float, sigma: float) -> float:
    """P(X > u) for X log-normal with that median and sigma (sigma 0: a fixed length)."""
    if u <= 0:
        return 1.0
    if sigma <= 0:
        return 1.0 if u < median else 0.0
    return 0.5 * math.erfc(math.log(u / median) / (sigma * math.sqrt(2.0)))


def derive(timing: Timing) -> Derived:
    """Every time-dependent number of the proactive model from the world's timing. A timing from
    which they cannot be derived is a :class:`ConfigError` naming its file, the field and the value."""
    source = timing.source
    drop = timing.t_max + timing.drop_after
    if timing.lift_after >= drop:
        raise ConfigError(source, "robot.lift_after", timing.lift_after,
                          f"a take-over could never lift the product before the drop at {drop:g} s")
    last = drop - timing.lift_after
    first = timing.human_duration("idle", False, "TaskHuman")
    look = timing.human_duration("idle", False, "Evaluating")
    sigma = timing.human_sigma("idle", False, "Evaluating") if timing.drawn else 0.0
    middle = timing.first_step_after + first + timing.grasp_success
    if middle >= drop:
        raise ConfigError(source, "task.t_max", timing.t_max,
                          f"a normal task ({middle:g} s: her first look and one lift) cannot end before the drop")
    by_gesture = []
    for gesture, (action, state) in STEP_OF_GESTURE.items():
        by_gesture.append((gesture, last - timing.human_duration(action, False, state)))
    late = last - look
    middle_len = max(late - middle, look)

    def hazard(start: float, end: float) -> float:
        """The mean over decisions at t in [start, end) of P(her step outlasts the time to the last
        chance) = (1/L) ∫ P(X > last - t) dt, by the midpoint rule on 200 slices."""
        if end <= start:
            return 0.0
        n = 200
        return sum(_lognormal_survival(last - (start + (j + 0.5) * (end - start) / n), look, sigma)
                   for j in range(n)) / n

    d = Derived(
        last_chance_s=last, middle_after_s=middle, late_after_s=late, late_by_gesture=tuple(by_gesture),
        advance_early=min(1.0, first / middle), advance_middle=min(1.0, look / middle_len),
        late_hazard=hazard(late, last), takeover_pace=min(1.0, look / timing.release_after),
        early_hazard=hazard(0.0, min(middle, late)), middle_hazard=hazard(middle, late),
        reasons={
            "last_chance_s": f"t_max + drop_after - lift_after = {timing.t_max:g} + {timing.drop_after:g} - "
                             f"{timing.lift_after:g}: a planned lift decided later leaves the product to fall",
            "middle_after_s": f"first_step_after + TaskHuman/idle + grasp_success = {timing.first_step_after:g} + "
                              f"{first:g} + {timing.grasp_success:g}: a normal task is over by then",
            "late_after_s": f"last chance - her step = {last:g} - {look:g} (Evaluating/idle): a decision from then "
                            "on is followed by the next one only after the last chance; per gesture, that step's length",
            "advance_early": f"TaskHuman/idle / the early phase = {first:g} / {middle:g}",
            "advance_middle": f"Evaluating/idle / the middle phase = {look:g} / {middle_len:g}",
            "late_hazard": f"the mean over the late phase's decisions t of P(X > last chance - t), X her evaluating "
                           f"step (median {look:g} s, sigma {sigma:.3f}) = E[min(X, {look:g})] / {look:g}: the chance "
                           "that the robot's next decision comes after the last chance",
            "middle_hazard": "the same mean over the middle phase's decisions: her step may outlast the time left",
            "early_hazard": "the same mean over the early phase's decisions",
            "takeover_pace": f"Evaluating/idle / release_after = {look:g} / {timing.release_after:g}: a planned "
                             "take-over places the product within about one of her steps",
        })
    return d


def load_timed_proactive_model(timing: Timing, path=None, rewards_path=None,
                               hazards: str = "phases") -> tuple[POMDP, TaskClock, Derived]:
    """The proactive POMDP of ``path`` (default ``models/proactive_timed.yaml``) with the numbers of
    :func:`derive`: the phases' paces, the late hazard on every outcome that leaves the product on
    the belt (not under a take-over, which lands when decided in the late phase), and the take-over's
    pace out of TaskRobot. With ``hazards="phases"`` every phase carries its own hazard (the chance
    that the robot's next decision comes after the last chance); with ``"late"`` only the late one.
    Returns (model, clock, derived)."""
    path, data = load_yaml(path or model_path("proactive_timed.yaml"))
    f = Fields(path, "", data, ["name", "description", "discount", "transitions", "observation"])
    d = derive(timing)
    states, sit = phased_states(), PROACTIVE_STATES
    index = {name: i for i, name in enumerate(states)}
    flow = phase_flow({"early": d.advance_early, "middle": d.advance_middle})
    gs, gf, tr = (sit.index(s) for s in ("GlobalSuccess", "GlobalFail", "TaskRobot"))
    on_belt = np.array([s not in TERMINAL + ("TaskRobot",) for s in sit])
    grasp, cancel = PROACTIVE_ACTIONS.index("grasp"), PROACTIVE_ACTIONS.index("cancel")
    T = np.zeros((len(PROACTIVE_ACTIONS), len(states), len(states)))
    for t in TERMINAL:
        T[:, index[t], index[t]] = 1.0
    for s, p, k, where, raw, row in situation_rows(path, f):
        if row[gf] > 0:
            raise ConfigError(path, where, raw, "GlobalFail comes from the timing (the late hazard), not this file")
        if s == "TaskRobot" and k != cancel:  # the take-over's pace
            row[gs] += d.takeover_pace * row[tr]
            row[tr] *= 1.0 - d.takeover_pace
        h = {"early": d.early_hazard, "middle": d.middle_hazard, "late": d.late_hazard}[p]
        if hazards == "late" and p != "late":
            h = 0.0
        if h > 0 and k != grasp:  # the product is lost unless she finishes or the arm has it
            row[gf] = h * row[on_belt].sum()
            row[on_belt] *= 1.0 - h
        spread_over_phases(T, k, index[f"{s}{SITUATION_SEPARATOR}{p}"], row, flow[p])
    O, R = observation_and_rewards(path, f, rewards_path)
    model = _create(path, name=f.string("name", "proactive-timed"), states=states, actions=PROACTIVE_ACTIONS,
                    observations=CONTEXT_OBSERVATIONS, T=T, O=O, R=R,
                    discount=f.number("discount", low=0.0, high=0.999), terminal_states=TERMINAL)
    return model, d.clock, d


# --- the answers she gives -------------------------------------------------------------------
def answer_probability(model: POMDP, action: str, state: str) -> float:
    """P(the next situation is WarningReceived | action, phased state) in ``model``."""
    a, i = model.action_index(action), model.state_index(state)
    warned = [j for j, name in enumerate(model.states) if situation(name) == "WarningReceived"]
    return float(model.T[a, i, warned].sum())


def with_answers(model: POMDP, refusals: dict[tuple[str, str], float]) -> POMDP:
    """``model`` with P(WarningReceived | action, state) set to ``refusals[(action, state)]``; the
    row's other outcomes keep their proportions."""
    T = np.array(model.T)
    warned = np.array([situation(name) == "WarningReceived" for name in model.states])
    for (action, state), p in refusals.items():
        a, i = model.action_index(action), model.state_index(state)
        row = T[a, i]
        w = row[warned].sum()
        if w <= 0.0 or w >= 1.0:
            continue  # the design gives her no choice here
        row[warned] *= p / w
        row[~warned] *= (1.0 - p) / (1.0 - w)
    return model.with_tables(T=T)


class AnswerLearner:
    """A Beta posterior of P(stop gesture | action, situation, phase) for each answered action,
    from the designed rows of ``base`` (the prior, of weight ``prior.weight``) and her answers,
    counted by the robot's belief over situations when it acted (soft counts)."""

    def __init__(self, base: POMDP, prior: Prior = Prior(), count_unseen: bool = False,
                 rng: np.random.Generator | None = None):
        """``count_unseen``: count a take-over the task's end cut short, before she could answer, as
        accepted (the design not chosen); by default it counts for nothing. With ``rng`` every
        :meth:`model` draws each answer row from its Beta posterior (Thompson sampling, a design
        not chosen) instead of taking the posterior mean."""
        self.base, self.prior, self.count_unseen, self.rng = base, prior, count_unseen, rng
        self.keys = [(a, s) for a in LEARNED_ACTIONS for s in base.states if not base.terminal[base.state_index(s)]]
        self.prior_mean = {k: answer_probability(base, *k) for k in self.keys}
        self.refused = dict.fromkeys(self.keys, 0.0)
        self.accepted = dict.fromkeys(self.keys, 0.0)
        self.version = 0  # bumped at every answer
        self._built = (-1, None)

    def answer(self, action: str, belief: np.ndarray, refused: bool) -> None:
        """One answer of hers to ``action``, taken when the robot's belief over the model's states was ``belief``."""
        counts = self.refused if refused else self.accepted
        for state, p in zip(self.base.states, belief):
            if p > 0 and (action, state) in counts:
                counts[(action, state)] += float(p)
        self.version += 1

    def mean(self, key) -> float:
        w, m = self.prior.weight, self.prior_mean[key]
        return (w * m + self.refused[key]) / (w + self.refused[key] + self.accepted[key])

    def draw(self, key) -> float:
        """One draw from the Beta posterior of ``key`` (prior weight w at mean m: Beta(w·m + refused,
        w·(1 − m) + accepted))."""
        w, m = self.prior.weight, self.prior_mean[key]
        a, b = w * m + self.refused[key], w * (1.0 - m) + self.accepted[key]
        return 0.0 if a <= 0 else 1.0 if b <= 0 else float(self.rng.beta(a, b))

    def model(self) -> POMDP:
        """The base model with the posterior means in its answer rows (rebuilt only after new
        answers); with Thompson sampling, a fresh draw of every row at each call (each task)."""
        if self.rng is not None:
            return with_answers(self.base, {k: self.draw(k) for k in self.keys})
        if self._built[0] != self.version:
            self._built = (self.version, self.base if self.version == 0 else
                           with_answers(self.base, {k: self.mean(k) for k in self.keys}))
        return self._built[1]

    def snapshot(self) -> tuple[tuple[str, float, float], ...]:
        """(action:state, posterior mean, answers counted) for every key she has answered."""
        return tuple((f"{a}:{s}", round(self.mean((a, s)), 6), round(self.refused[(a, s)] + self.accepted[(a, s)], 6))
                     for a, s in self.keys if self.refused[(a, s)] + self.accepted[(a, s)] > 0)
