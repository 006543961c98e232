"""Closed-loop simulation of a planner against its own model: mean discounted return with a CI."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .belief import ImpossibleObservation, Recovery, update
from .draws import categorical, cumulative, from_cumulative
from .model import POMDP
from .planning import Planner
from ..stats import mean_ci95

@dataclass(frozen=True)
class Evaluation:
    returns: np.ndarray
    decision_times_s: np.ndarray
    mean_return: float
    ci95: float

    @property
    def episodes(self) -> int:
        return len(self.returns)

    @property
    def ms_per_decision_median(self) -> float:
        return float(np.median(self.decision_times_s) * 1e3)

    @property
    def ms_per_decision_p95(self) -> float:
        return float(np.percentile(self.decision_times_s, 95) * 1e3)

    def as_dict(self) -> dict:
        return {"mean_return": self.mean_return, "ci95": self.ci95, "episodes": self.episodes,
                "ms_per_decision_median": self.ms_per_decision_median,
                "ms_per_decision_p95": self.ms_per_decision_p95}


def evaluate(model: POMDP, planner: Planner, episodes: int, steps: int, rng: np.random.Generator,
             progress: Callable[[int, int], None] | None = None,
             recovery: Recovery | str = Recovery.RAISE,
             tail_value: Callable[[np.ndarray], float] | None = None,
             stop: Callable[[], bool] | None = None) -> Evaluation:
    """Run ``episodes`` episodes of at most ``steps`` decisions (a sparse model's world steps on its
    rows, each step earning E[R | s, a]); the world's draws use ``rng``
    (keep it apart from the planner's so planners are compared on the same worlds).

    ``tail_value(b)``, if given, is added as γ^H · tail_value(b_H) to episodes still running after
    H = ``steps`` decisions. With an offline lower bound as the tail, E[return] ≤ V*(b0), so a
    short horizon can be compared with infinite-horizon bounds. ``stop()``, if given, is asked
    after each episode: True ends the evaluation there, with the episodes done (at least one)."""
    if episodes < 1 or steps < 1:
        raise ValueError(f"episodes and steps must be >= 1, got {episodes} and {steps}")
    returns, times = [], []
    dense = isinstance(model, POMDP)
    if dense:  # the world's draws search these (choice's tables, computed once)
        next_cdf, observation_cdf = cumulative(model.T), cumulative(model.O)
    for ep in range(episodes):
        s = categorical(rng, model.initial_belief)
        b = model.initial_belief.copy()
        total, g = 0.0, 1.0
        for _ in range(steps):
            if model.terminal[s]:
                break
            t0 = time.perf_counter()
            a = planner.plan(b).action
            times.append(time.perf_counter() - t0)
            if dense:
                nxt = from_cumulative(rng, next_cdf[a, s])
                o = from_cumulative(rng, observation_cdf[a, nxt])
                reward = float(model.R[a, s, nxt])
            else:  # a SparsePOMDP
                nxt, o, reward = model.sample(s, a, rng)
            total += g * reward
            g *= model.discount
            b = update(model, b, a, o, recovery)
            s = nxt
        if tail_value is not None and not model.terminal[s]:
            total += g * float(tail_value(b))
        returns.append(total)
        if progress:
            progress(ep + 1, episodes)
        if stop is not None and stop():
            break
    mean, ci = mean_ci95(returns)
    return Evaluation(np.array(returns), np.array(times), mean, ci)


def simulate_alpha_policy(model: POMDP, alphas: np.ndarray, actions: np.ndarray, episodes: int, steps: int,
                          rng: np.random.Generator) -> Evaluation:
    """:func:`evaluate` of the greedy alpha-vector policy (:class:`.policy.PolicyFile`) on a dense
    model, every episode stepped at once (``pomdp simulate``, as ``pomdpsim`` runs a policy file).
    Each episode takes its own block of 1 + 2·``steps`` numbers of ``rng`` (its start, then the
    next state and the observation of each step, used or not), so where no episode ends early the
    returns are :func:`evaluate`'s with the same policy and seed. Decision times are each step's
    time shared over the episodes it stepped."""
    if episodes < 1 or steps < 1:
        raise ValueError(f"episodes and steps must be >= 1, got {episodes} and {steps}")
    u = rng.random((episodes, 1 + 2 * steps))
    next_cdf, observation_cdf = cumulative(model.T), cumulative(model.O)
    start = cumulative(model.initial_belief)
    s = (start[None, :] <= u[:, :1]).sum(axis=1)
    beliefs = np.tile(np.asarray(model.initial_belief, dtype=float), (episodes, 1))
    totals, g, times = np.zeros(episodes), 1.0, []
    terminal = np.asarray(model.terminal, dtype=bool)
    alphas_t = np.ascontiguousarray(np.asarray(alphas, dtype=float).T)
    for k in range(steps):
        live = np.flatnonzero(~terminal[s])
        if not len(live):
            break
        t0 = time.perf_counter()
        a = np.asarray(actions)[np.argmax(beliefs[live] @ alphas_t, axis=1)]
        times.extend([(time.perf_counter() - t0) / len(live)] * len(live))
        here = s[live]
        nxt = (next_cdf[a, here] <= u[live, 1 + 2 * k, None]).sum(axis=1)
        o = (observation_cdf[a, nxt] <= u[live, 2 + 2 * k, None]).sum(axis=1)
        totals[live] += g * model.R[a, here, nxt]
        g *= model.discount
        for action in np.unique(a):
            rows = live[a == action]
            unnormalized = model.O[action][:, o[a == action]].T * (beliefs[rows] @ model.T[action])
            total = unnormalized.sum(axis=1)
            if not (total > 0.0).all():
                raise ImpossibleObservation(model, int(action), int(o[a == action][np.argmin(total > 0.0)]))
            beliefs[rows] = unnormalized / total[:, None]
        s[live] = nxt
    mean, ci = mean_ci95(totals)
    return Evaluation(totals, np.array(times), mean, ci)
