"""Point-based offline solver in the style of HSVI2 (Smith & Simmons 2005).

* Lower bound: a set of alpha vectors, seeded with the blind policies. Vectors are only ever
  *added* by point-based backups at visited beliefs and removed when pointwise dominated, so the
  bound never oscillates (the failure of textbook PBVI that replaces its set each sweep).
* Upper bound: corner values from the fast informed bound (FIB), tightened by a set of belief
  points combined with the sawtooth interpolation.
* Exploration: heuristic-search trials from the initial belief, choosing the action with the
  best upper bound and the observation with the largest weighted excess gap.

Every belief operation (next beliefs, both bounds, the backups) runs compiled on the beliefs'
supports and sparse transition and observation rows (:mod:`._offline_kernel`). The alpha vectors
make a policy (:class:`AlphaVectorPolicy`) usable as a planner.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .mdp import blind_policy_values
from .model import POMDP
from .planning import PlanResult, SearchStats, as_distribution
from .sparse import SparsePOMDP
from . import _offline_kernel as _kernel


def _rows(model):
    """A model's transition and observation rows, sparse (CSR over (a, s)), as the kernels read them."""
    if isinstance(model, SparsePOMDP):
        return model.transitions, model.observation_rows
    return _kernel.transitions_csr(model.T), _kernel.observations_csr(model.O)


def fast_informed_bound(model, tolerance: float = 1e-9, max_iterations: int = 20_000) -> np.ndarray:
    """FIB Q-values Q[a, s] (Hauskrecht 2000): an upper bound at least as tight as QMDP, iterated
    from QMDP on the model's sparse rows (compiled: :func:`._offline_kernel.fast_informed_bound`)."""
    (transitions, observations), args = _rows(model), (np.array(model.expected_reward), model.discount,
                                                         np.array(model.terminal))
    q = _kernel.qmdp(*transitions, *args, tolerance, 100_000)
    return _kernel.fast_informed_bound(*transitions, *observations, model.n_observations, *args, q, tolerance,
                                       max_iterations)


@dataclass
class OfflineSolution:
    """Bounds and the alpha-vector policy reached by :func:`solve`."""

    model: POMDP  # or a SparsePOMDP
    alphas: np.ndarray  # (n, S)
    alpha_actions: np.ndarray  # (n,)
    corner_values: np.ndarray  # (S,)
    point_rows: tuple  # the upper-bound belief points as CSR rows: (starts, states, probabilities)
    point_values: np.ndarray  # (m,)
    lower_bound: float
    upper_bound: float
    trials: int
    elapsed_s: float
    history: list[tuple[float, int, float, float]] = field(default_factory=list)  # (t, trials, lb, ub)

    @property
    def gap(self) -> float:
        return self.upper_bound - self.lower_bound

    @property
    def points(self) -> np.ndarray:
        """The upper-bound belief points, dense (m, S)."""
        return _dense_rows(self.point_rows, self.model.n_states)

    def lower(self, belief: np.ndarray) -> float:
        return float(np.max(self.alphas @ belief))

    @functools.cached_property
    def _sawtooth_data(self):
        """The points' supports with 1/p, their drops below the corners, and an all-true mask."""
        starts, states, probs = self.point_rows
        drop = _drops(self.point_rows, self.point_values, self.corner_values)
        return (starts, states, 1.0 / probs), drop, np.ones(len(drop), dtype=bool)

    def upper(self, belief: np.ndarray) -> float:
        support, drop, keep = self._sawtooth_data
        return float(_kernel.sawtooth(np.array(belief, dtype=float)[None, :], self.corner_values, *support, drop,
                                      keep)[0])


def _drops(rows, values, corners) -> np.ndarray:
    """v_i − p_i·V_c for every point p_i (CSR ``rows``) of value v_i: how far each lies below the corners."""
    starts, states, probs = rows
    return values - np.add.reduceat(probs * corners[states], starts[:-1]) if len(values) else np.zeros(0)


def _dense_rows(rows, n_columns: int) -> np.ndarray:
    starts, cols, vals = rows
    out = np.zeros((len(starts) - 1, n_columns))
    out[np.repeat(np.arange(len(starts) - 1), np.diff(starts)), cols] = vals
    return out


class _Columns:
    """Vectors kept as the columns of a preallocated (S, capacity) array that doubles when full,
    so that one state's entries of every vector are adjacent (the compiled kernels read them so)."""

    def __init__(self, rows: np.ndarray):
        rows = np.asarray(rows, dtype=float)
        self.store = np.empty((rows.shape[1], max(16, 2 * len(rows))))
        self.store[:, :len(rows)] = rows.T
        self.n = len(rows)

    @property
    def rows(self) -> np.ndarray:
        """The vectors as rows (a copy)."""
        return np.ascontiguousarray(self.store[:, :self.n].T)

    def append(self, vector) -> None:
        if self.n == self.store.shape[1]:
            self.store = np.concatenate([self.store, np.empty_like(self.store)], axis=1)
        self.store[:, self.n] = vector
        self.n += 1

    def keep(self, mask) -> None:
        kept = self.store[:, :self.n][:, mask]
        self.n = kept.shape[1]
        self.store[:, :self.n] = kept


class _Bounds:
    """The solver's two bounds: alpha vectors below, corner values and sawtooth points above.
    Every belief operation runs compiled on the beliefs' supports (:mod:`._offline_kernel`); the
    points are kept as sparse rows only, so a model of many states holds no dense point table."""

    def __init__(self, model):
        self.m = model
        self.csr, self.obs_csr = _rows(model)  # sparse T_a rows (b·T_a, T_a·v) and O(· | a, s') rows
        blind = blind_policy_values(model)
        self.corners = fast_informed_bound(model).max(axis=0)
        self._alphas = _Columns(blind)
        self._pruned = 0  # the vectors before this index survived the last prune
        self.alpha_actions = np.arange(model.n_actions)
        # writeable copies of the tables the kernels read: numba compiles once per array type, and
        # a dense model's tables are read-only (another type, compiled inside the time limit)
        self.reward, self.terminal = (np.array(x) for x in (model.expected_reward, model.terminal))
        self._set_points(np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros(0))

    @property
    def alphas(self) -> np.ndarray:
        return self._alphas.rows

    def _set_points(self, starts, states, probs, values):
        """The points as CSR rows with their values; their sawtooth data (1/p, drops below the
        corners) and the mask of points that count."""
        self.point_starts, self.point_states, self.point_probs, self.point_values = starts, states, probs, values
        self.support = (starts, states, 1.0 / probs)
        self._update_drops()
        self.keep = np.ones(len(values), dtype=bool)

    def _update_drops(self):
        """Every point's drop below the corners (after the corners change)."""
        self.drop = _drops(self.point_rows, self.point_values, self.corners)

    @property
    def point_rows(self):
        return self.point_starts, self.point_states, self.point_probs

    def _point(self, i) -> np.ndarray:
        b = np.zeros(self.m.n_states)
        lo, hi = self.point_starts[i], self.point_starts[i + 1]
        b[self.point_states[lo:hi]] = self.point_probs[lo:hi]
        return b

    def _add_point(self, b, value):
        live = np.flatnonzero(b > 0)
        self.point_starts = np.append(self.point_starts, self.point_starts[-1] + len(live))
        self.point_states = np.concatenate([self.point_states, live])
        self.point_probs = np.concatenate([self.point_probs, b[live]])
        self.point_values = np.append(self.point_values, value)
        self.support = (self.point_starts, self.point_states, np.concatenate([self.support[2], 1.0 / b[live]]))
        self.drop = np.append(self.drop, value - b[live] @ self.corners[live])
        self.keep = np.append(self.keep, True)

    def lower(self, b):
        return float(self.lower_many(b[None, :])[0])

    def lower_many(self, B):
        return _kernel.lower_many(np.ascontiguousarray(B), self._alphas.store, self._alphas.n)

    def upper_many(self, B):
        return _kernel.sawtooth(np.ascontiguousarray(B), self.corners, *self.support, self.drop, self.keep)

    def successors(self, b, a):
        """P(o|b,a), the observations with P > 0 and their next beliefs (rows)."""
        return _kernel.successors(b, a, *self.csr, *self.obs_csr, self.m.n_observations)

    def q_upper(self, b):
        """Q_U(b, a) for every action, with each action's (P(o), live o, next beliefs, their U)."""
        succ = [self.successors(b, a) for a in range(self.m.n_actions)]
        stacked = np.vstack([nb for _, _, nb in succ])
        u_all = self.upper_many(stacked) if len(stacked) else np.zeros(0)
        q = np.empty(self.m.n_actions)
        cache, at = [], 0
        for a, (p, live, nb) in enumerate(succ):
            u = u_all[at:at + len(live)]
            at += len(live)
            q[a] = b @ self.m.expected_reward[a] + self.m.discount * float(p[live] @ u)
            cache.append((p, live, nb, u))
        return q, cache

    def backup_lower(self, b):
        m = self.m
        alpha, action, value = _kernel.backup_lower(b, self._alphas.store, self._alphas.n, *self.csr, *self.obs_csr,
                                                    m.n_observations, self.reward, m.discount, self.terminal)
        if value > self.lower(b) + 1e-12:
            self._alphas.append(alpha)
            self.alpha_actions = np.append(self.alpha_actions, action)

    def backup_upper(self, b, q_upper):
        value = float(q_upper.max())
        support = np.flatnonzero(b > 1e-12)
        if len(support) == 1:  # a corner
            s = support[0]
            if value < self.corners[s]:
                self.corners[s] = value
                self._update_drops()  # every point's drop changes
            return
        if value < float(self.upper_many(b[None, :])[0]) - 1e-12:
            self._add_point(b, value)

    def prune(self):
        # lower: drop pointwise-dominated vectors (never one that is best somewhere)
        keep = _kernel.undominated(self._alphas.store, self._alphas.n, 1e-12, self._pruned)
        self.alpha_actions = self.alpha_actions[keep]
        self._alphas.keep(keep)
        self._pruned = self._alphas.n  # the survivors: none below another
        # upper: drop points that the others already bound at least as tightly
        n = len(self.point_values)
        if n > 1:
            keep = self.keep  # the compiled sawtooth skips the points set aside
            for i in range(n):
                keep[i] = False
                keep[i] = self.point_values[i] < self.upper_many(self._point(i)[None, :])[0] - 1e-12
            keep = keep.copy()
            counts = np.diff(self.point_starts)[keep]
            entries = np.repeat(keep, np.diff(self.point_starts))
            self._set_points(np.concatenate([[0], np.cumsum(counts)]).astype(np.int64), self.point_states[entries],
                             self.point_probs[entries], self.point_values[keep])


def solve(model: POMDP, time_limit: float = 60.0, target_gap: float = 1e-3, relative_gap: bool = True,
          max_trials: int | None = None, max_depth: int = 500, trial_gap=(0.9, 0.5),
          progress: Callable[[float, int, float, float], None] | None = None,
          initial_belief: np.ndarray | None = None, clock=time.perf_counter) -> OfflineSolution:
    """Run HSVI-style trials until the gap at the initial belief is below ``target_gap``
    (relative to max(1, |lower|) when ``relative_gap``), the time limit or the trial cap.

    ``trial_gap``: the fraction(s) of the root gap at which a trial stops, used in turn (see below).
    ``progress(t, trials, lower, upper)`` is called about once a second. ``model`` is a
    :class:`POMDP` or a :class:`~cobot_drake.pomdp.sparse.SparsePOMDP`. ``clock``: the clock the
    time limit is kept on (seconds; a test gives its own).
    """
    _kernel.warm_up()  # compiling is not solving: before the clock starts
    start = clock()
    b0 = np.array(model.initial_belief if initial_belief is None else as_distribution(model, initial_belief))
    bounds = _Bounds(model)
    history = []
    trials = 0
    last_report = start

    def bounds_at_root():
        lb = bounds.lower(b0)
        ub = float(bounds.upper_many(b0[None, :])[0])
        return lb, max(ub, lb)

    def target(lb):
        return target_gap * max(1.0, abs(lb)) if relative_gap else target_gap

    def explore(eps):
        """One trial: descend, then back the beliefs up from the deepest; the time limit stops
        either part (every backup keeps both bounds valid, so a cut trial only helps less)."""
        b, ub_b = b0, float(bounds.upper_many(b0[None, :])[0])
        stack = []
        for d in range(max_depth):
            if ub_b - bounds.lower(b) <= eps * model.discount ** (-d) or clock() - start >= time_limit:
                break
            q, cache = bounds.q_upper(b)
            p, live, nb, u = cache[int(np.argmax(q))]
            if len(live) == 0:
                break
            excess = u - bounds.lower_many(nb) - eps * model.discount ** (-(d + 1))
            k = int(np.argmax(p[live] * excess))
            stack.append(b)
            b, ub_b = nb[k], float(u[k])
        stack.append(b)
        for i, b in enumerate(reversed(stack)):
            if i and clock() - start >= time_limit:
                break
            bounds.backup_lower(b)
            q, _ = bounds.q_upper(b)
            bounds.backup_upper(b, q)

    lb, ub = bounds_at_root()
    history.append((0.0, 0, lb, ub))
    while True:
        now = clock()
        if ub - lb <= target(lb) or now - start >= time_limit:
            break
        if max_trials is not None and trials >= max_trials:
            break
        # Each trial stops where the gap is below a fraction of the root gap (times γ^-depth), taken in
        # turn from ``trial_gap``: a shallow trial (0.9), which tightens the upper bound, then a deeper
        # one (0.5), which carries rewards far off into the lower bound. At 60 s against SARSOP
        # (benchmarks/bench_offline.py; Tag then still on QMDP corners) 0.5 alone left Tag's gap at
        # 1.56x SARSOP's and the Hallway-class lower bound 6.6 % short; (0.9, 0.5) gave 1.49x and
        # 0.6 %. (0.9, 0.9, 0.5) lost on Tag's lower bound (4.2 % short).
        fractions = trial_gap if isinstance(trial_gap, tuple) else (trial_gap,)
        eps = max(target(lb), fractions[trials % len(fractions)] * (ub - lb))
        explore(eps)
        trials += 1
        if trials % 25 == 0 and clock() - start < time_limit:
            bounds.prune()
        lb, ub = bounds_at_root()
        if progress and clock() - last_report >= 1.0:
            last_report = clock()
            progress(last_report - start, trials, lb, ub)
        history.append((clock() - start, trials, lb, ub))
    if clock() - start < time_limit:  # past it, the dominated vectors stay: harmless, and pruning can take seconds
        bounds.prune()
    lb, ub = bounds_at_root()
    return OfflineSolution(model=model, alphas=bounds.alphas, alpha_actions=bounds.alpha_actions,
                           corner_values=bounds.corners, point_rows=bounds.point_rows, point_values=bounds.point_values,
                           lower_bound=lb, upper_bound=ub, trials=trials,
                           elapsed_s=clock() - start, history=history)


class AlphaVectorPolicy:
    """Planner that acts greedily on an offline solution's alpha vectors (its lower bound):
    ``AlphaVectorPolicy(solve(model, time_limit=30)).plan(belief)``, or by name,
    ``make_planner("offline", model, rng, solve_time_s=30)``."""

    def __init__(self, solution: OfflineSolution, plan_depth: int = 10):
        self.solution = solution
        self.model = solution.model
        self.plan_depth = plan_depth
        self._csr, self._obs_csr = _rows(self.model)

    def plan(self, belief) -> PlanResult:
        t0 = time.perf_counter()
        b = np.array(as_distribution(self.model, belief))  # writeable, the kernels' compiled type
        sol = self.solution
        values = sol.alphas @ b
        action = int(sol.alpha_actions[int(np.argmax(values))])
        planned = [action]
        nb = b
        for _ in range(self.plan_depth - 1):  # follow the most likely observation
            p, live, beliefs = _kernel.successors(nb, planned[-1], *self._csr, *self._obs_csr,
                                                  self.model.n_observations)
            if not len(live):
                break
            k = int(np.argmax(p[live]))
            if np.all(self.model.terminal[beliefs[k] > 0]):
                break
            nb = beliefs[k]
            planned.append(int(sol.alpha_actions[int(np.argmax(sol.alphas @ nb))]))
        stats = SearchStats(trials=0, nodes=len(sol.alphas), lower=float(values.max()),
                            upper=sol.upper(b), elapsed_s=time.perf_counter() - t0)
        return PlanResult(action=action, planned_actions=tuple(planned), stats=stats)
