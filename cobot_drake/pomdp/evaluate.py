"""Closed-loop simulation of a planner against its own model: mean discounted return with a CI."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .belief import Recovery, update
from .model import POMDP
from .planning import Planner

# two-sided 95 % Student-t quantiles for 1..30 degrees of freedom; beyond that the normal 1.96
_T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
        2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
        2.045, 2.042]


def t_quantile_95(dof: int) -> float:
    if dof < 1:
        return math.inf
    return _T95[dof - 1] if dof <= len(_T95) else 1.96


def mean_ci95(values) -> tuple[float, float]:
    """Mean and half-width of the 95 % Student-t confidence interval."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("no values to summarise")
    if x.size == 1:
        return float(x[0]), math.inf
    return float(x.mean()), t_quantile_95(x.size - 1) * float(x.std(ddof=1)) / math.sqrt(x.size)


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
    """Run ``episodes`` episodes of at most ``steps`` decisions; the world's draws use ``rng``
    (keep it apart from the planner's so planners are compared on the same worlds).

    ``tail_value(b)``, if given, is added as γ^H · tail_value(b_H) to episodes still running after
    H = ``steps`` decisions. With an offline lower bound as the tail, E[return] ≤ V*(b0), so a
    short horizon can be compared with infinite-horizon bounds."""
    if episodes < 1 or steps < 1:
        raise ValueError(f"episodes and steps must be >= 1, got {episodes} and {steps}")
    returns, times = [], []
    for ep in range(episodes):
        s = int(rng.choice(model.n_states, p=model.initial_belief))
        b = model.initial_belief.copy()
        total, g = 0.0, 1.0
        for _ in range(steps):
            if model.terminal[s]:
                break
            t0 = time.perf_counter()
            a = planner.plan(b).action
            times.append(time.perf_counter() - t0)
            nxt = int(rng.choice(model.n_states, p=model.T[a, s]))
            o = int(rng.choice(model.n_observations, p=model.O[a, nxt]))
            total += g * float(model.R[a, s, nxt])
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
