"""Closed-loop simulation of a planner against its own model: mean discounted return with a CI."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .belief import Recovery, update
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
             tail_value: Callable[[np.ndarray], float] | None = None) -> Evaluation:
    """Run ``episodes`` episodes of at most ``steps`` decisions (a sparse model's world steps on its
    rows, each step earning E[R | s, a]); the world's draws use ``rng``
    (keep it apart from the planner's so planners are compared on the same worlds).

    ``tail_value(b)``, if given, is added as γ^H · tail_value(b_H) to episodes still running after
    H = ``steps`` decisions. With an offline lower bound as the tail, E[return] ≤ V*(b0), so a
    short horizon can be compared with infinite-horizon bounds."""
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
    mean, ci = mean_ci95(returns)
    return Evaluation(np.array(returns), np.array(times), mean, ci)
