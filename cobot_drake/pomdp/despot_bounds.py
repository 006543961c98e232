"""The DESPOT search's bounds (:class:`LowerBound`, :class:`UpperBound` and the defaults: the best
blind policy and the MDP value; upstream's rollout bound) and the Python search's draws from a
row's cumulative probabilities (:class:`RowDraws`, :class:`SupportDraws`), which the compiled
search (:mod:`._despot_kernel`) takes number for number."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from .mdp import blind_policy_values, value_iteration
from .model import POMDP
from .sparse import SparsePOMDP

class LowerBound(Protocol):
    def __call__(self, states: np.ndarray, scenarios: np.ndarray, depth: int) -> tuple[float, int]:
        """(Σ over particles of a lower bound on their value from ``depth``, the action that attains it)."""


class UpperBound(Protocol):
    def __call__(self, states: np.ndarray) -> float:
        """Σ over particles of an upper bound on their value."""


class BlindPolicyLowerBound:
    """Value of the best single action repeated forever, exact per state: max_a Σ_i V_a(s_i)."""

    def __init__(self, model: POMDP):
        self.values = blind_policy_values(model)

    def __call__(self, states, scenarios, depth):
        totals = self.values[:, states].sum(axis=1)
        a = int(np.argmax(totals))
        return float(totals[a]), a


class RolloutLowerBound:
    """Upstream DESPOT's default-policy bound: run a state-feedback policy on each scenario's
    own random stream up to the search depth and sum the discounted rewards."""

    def __init__(self, model: POMDP, policy: np.ndarray, planner):
        """``planner``: the :class:`.despot.DESPOT` search it bounds, whose scenario streams,
        depth and draws it reads."""
        self.model, self.policy, self.planner = model, np.asarray(policy, dtype=int), planner

    def __call__(self, states, scenarios, depth):
        p = self.planner
        total, s = 0.0, states.copy()
        draw_next = p._draws()[0]
        for d in range(depth, p.depth):
            a = self.policy[s]
            nxt = draw_next(a, s, p._streams[scenarios, d, 0])
            total += self.model.discount ** (d - depth) * float(self.model.R[a, s, nxt].sum())
            s = nxt
            if self.model.terminal[s].all():
                break
        return total, int(np.bincount(self.policy[states]).argmax())


class MDPUpperBound:
    """Σ_i V_MDP(s_i): the value with the state revealed."""

    def __init__(self, model: POMDP):
        self.values = model.mdp_values() if isinstance(model, SparsePOMDP) else value_iteration(model).values

    def __call__(self, states):
        return float(self.values[states].sum())


class RowDraws:
    """The Python search's draws from the rows of a dense cumulative table: for each u, the index
    ``min((cum[a, s] < u).sum(), n - 1)`` (``a`` one action or one per row), which the compiled
    search takes too."""

    def __init__(self, cumulative: np.ndarray):
        self.cumulative, self.n = cumulative, cumulative.shape[2]

    def __call__(self, a, rows: np.ndarray, u: np.ndarray) -> np.ndarray:
        return np.minimum((self.cumulative[a, rows] < u[:, None]).sum(axis=1), self.n - 1)


class SupportDraws:
    """:class:`RowDraws`'s index read from each row's support (its entries of positive
    probability) instead of the whole row. In a non-decreasing row the entries below u are those before the first entry
    that reaches u, and that entry is where the running total rises past u, so a support entry
    (or the row's end): the same index, number for number, at the cost of the longest support
    instead of the row's length. Used where that support is short (RockSample's moves: 2 of 257)."""

    def __init__(self, probabilities: np.ndarray, cumulative: np.ndarray):
        A, S, n = probabilities.shape
        support = probabilities > 0.0
        m = max(1, int(support.sum(axis=2).max()))
        order = np.argsort(~support, axis=2, kind="stable")[:, :, :m]  # each row's support first, in order
        self.positions = np.where(np.take_along_axis(support, order, axis=2), order, n)
        self.totals = np.where(self.positions < n, np.take_along_axis(cumulative, np.minimum(order, n - 1), axis=2),
                               np.inf)  # past the support: a total every u reaches, at the row's end
        self.n, self.short = n, m <= n // 4

    def __call__(self, a, rows: np.ndarray, u: np.ndarray) -> np.ndarray:
        k = (self.totals[a, rows] >= u[:, None]).argmax(axis=1)
        count = self.positions[a, rows, k]
        count[u <= 0.0] = 0  # nothing lies below 0 (random() can return 0.0)
        return np.minimum(count, self.n - 1)
