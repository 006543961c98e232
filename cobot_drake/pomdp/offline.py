"""Point-based offline solver in the style of HSVI2 (Smith & Simmons 2005).

* Lower bound: a set of alpha vectors, seeded with the blind policies. Vectors are *added* by
  point-based backups at visited beliefs, and one is removed only when it is the best at none
  of the beliefs backed up so far (nor at the root), as SARSOP prunes: the bound never falls at
  a belief once backed up (textbook PBVI, which replaces its set each sweep, oscillates).
* Upper bound: corner values from the fast informed bound (FIB), tightened by a set of belief
  points combined with the sawtooth interpolation.
* Exploration: heuristic-search trials from the initial belief, choosing the action with the
  best upper bound and the observation with the largest weighted excess gap.

Beliefs are kept sparse (their states and probabilities), and every belief operation (next
beliefs, both bounds, the backups) runs compiled on their supports and the model's sparse
transition and observation rows (:mod:`._offline_kernel`): a step costs the states a belief
holds, not the model's. The alpha vectors make a policy (:class:`AlphaVectorPolicy`) usable as
a planner.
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
from . import _bound_kernel as _bounds, _offline_kernel as _kernel
from .offline_rows import Rows, SparseRows, dense_rows, one_row, row, sparse_belief


def _rows(model):
    """A model's transition and observation rows, sparse (CSR over (a, s)), as the kernels read them."""
    if isinstance(model, SparsePOMDP):
        return model.transitions, model.observation_rows
    return _kernel.transitions_csr(model.T), _kernel.observations_csr(model.O)


def fast_informed_bound(model, tolerance: float = 1e-9, max_iterations: int = 20_000) -> np.ndarray:
    """FIB Q-values Q[a, s] (Hauskrecht 2000): an upper bound at least as tight as QMDP, iterated
    from QMDP on the model's sparse rows (compiled: :func:`._bound_kernel.fast_informed_bound`)."""
    (transitions, observations), args = _rows(model), (np.array(model.expected_reward), model.discount,
                                                         np.array(model.terminal))
    q = _bounds.qmdp(*transitions, *args, tolerance, 100_000)
    return _bounds.fast_informed_bound(*transitions, *observations, model.n_observations, *args, q, tolerance,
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
        return dense_rows(self.point_rows, self.model.n_states)

    def lower(self, belief: np.ndarray) -> float:
        return float(np.max(self.alphas @ belief))

    @functools.cached_property
    def _sawtooth_data(self):
        """The points' supports with 1/p, their drops below the corners, and an all-true mask."""
        starts, states, probs = self.point_rows
        drop = _drops(self.point_rows, self.point_values, self.corner_values)
        return (starts, states, 1.0 / probs), drop, np.ones(len(drop), dtype=bool), _kernel.point_index(starts, states)

    def upper(self, belief: np.ndarray) -> float:
        support, drop, keep, index = self._sawtooth_data
        return float(_kernel.sawtooth_rows(*_kernel.csr_rows(np.asarray(belief, dtype=float)[None, :]),
                                           self.corner_values, *support, drop, keep, *index,
                                           np.zeros(self.model.n_states))[0])


def _drops(rows, values, corners) -> np.ndarray:
    """v_i − p_i·V_c for every point p_i (CSR ``rows``) of value v_i: how far each lies below the corners."""
    starts, states, probs = rows
    return values - np.add.reduceat(probs * corners[states], starts[:-1]) if len(values) else np.zeros(0)


class _Bounds:
    """The solver's two bounds: alpha vectors below, corner values and sawtooth points above.
    Beliefs are sparse, ``(states, probabilities)``, and every belief operation runs compiled on
    their supports (:mod:`._offline_kernel`); the points are kept as sparse rows only, so a model
    of many states holds no dense point table."""

    def __init__(self, model):
        self.m = model
        self.csr, self.obs_csr = _rows(model)  # sparse T_a rows (b·T_a, T_a·v) and O(· | a, s') rows
        blind = blind_policy_values(model)
        self.corners = fast_informed_bound(model).max(axis=0)
        self._alphas = Rows(blind)
        self.alpha_actions = np.arange(model.n_actions)
        # the beliefs backed up so far, and at each the vector best there: a prune keeps those
        self._backed_up = SparseRows()
        self._best_at, self._best_value = np.zeros(0, np.int64), np.zeros(0)
        # writeable copies of the tables the kernels read: numba compiles once per array type, and
        # a dense model's tables are read-only (another type, compiled inside the time limit)
        self.reward, self.terminal = (np.array(x) for x in (model.expected_reward, model.terminal))
        self.scratch, self.mark = np.zeros(model.n_states), np.zeros(model.n_states, dtype=bool)  # the kernels' work arrays
        self._set_points(np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros(0))

    @property
    def alphas(self) -> np.ndarray:
        return self._alphas.rows

    def _set_points(self, starts, states, probs, values):
        """The points as CSR rows with their values; their sawtooth data (1/p, drops below the
        corners) and the mask of points that count."""
        self.point_starts, self.point_states, self.point_probs, self.point_values = starts, states, probs, values
        self.support = (starts, states, 1.0 / probs)
        self.index = _kernel.point_index(starts, states)
        self._update_drops()
        self.keep = np.ones(len(values), dtype=bool)

    def _update_drops(self):
        """Every point's drop below the corners (after the corners change)."""
        self.drop = _drops(self.point_rows, self.point_values, self.corners)

    @property
    def point_rows(self):
        return self.point_starts, self.point_states, self.point_probs

    def _add_point(self, b, value):
        states, probs = b
        self.point_starts = np.append(self.point_starts, self.point_starts[-1] + len(states))
        self.point_states = np.concatenate([self.point_states, states])
        self.point_probs = np.concatenate([self.point_probs, probs])
        self.point_values = np.append(self.point_values, value)
        self.support = (self.point_starts, self.point_states, np.concatenate([self.support[2], 1.0 / probs]))
        self.index = _kernel.point_index(self.point_starts, self.point_states)
        self.drop = np.append(self.drop, value - probs @ self.corners[states])
        self.keep = np.append(self.keep, True)

    def lower(self, b):
        return float(self.lower_rows(one_row(b))[0])

    def lower_rows(self, rows):
        return _kernel.best_rows(*rows, self._alphas.store, self._alphas.n)[0]

    def upper(self, b):
        return float(self.upper_rows(one_row(b))[0])

    def upper_rows(self, rows):
        return _kernel.sawtooth_rows(*rows, self.corners, *self.support, self.drop, self.keep, *self.index,
                                     self.scratch)

    def successors(self, b, a):
        """P(o|b,a), the observations with P > 0 and their next beliefs (CSR rows)."""
        p, live, *rows = _kernel.successor_rows(*b, a, *self.csr, *self.obs_csr, self.m.n_observations,
                                                self.scratch, self.mark)
        return p, live, tuple(rows)

    def q_upper(self, b):
        """Q_U(b, a) for every action, with each action's (P(o), live o, next beliefs, their U)."""
        q = np.empty(self.m.n_actions)
        cache = []
        states, probs = b
        for a in range(self.m.n_actions):
            p, live, rows = self.successors(b, a)
            u = self.upper_rows(rows) if len(live) else np.zeros(0)
            q[a] = probs @ self.m.expected_reward[a][states] + self.m.discount * float(p[live] @ u)
            cache.append((p, live, rows, u))
        return q, cache

    def backup_lower(self, b):
        m = self.m
        alpha, action, value = _kernel.backup_lower(*b, self._alphas.store, self._alphas.n, *self.csr, *self.obs_csr,
                                                    m.n_observations, self.reward, m.discount, self.terminal,
                                                    self.scratch, self.mark)
        (here,), (best,) = _kernel.best_rows(*one_row(b), self._alphas.store, self._alphas.n)
        if value > here + 1e-12:
            self._alphas.append(alpha)
            self.alpha_actions = np.append(self.alpha_actions, action)
            best, here = self._alphas.n - 1, value
            if self._backed_up.n:  # the beliefs backed up before, where the new vector is better
                there, _ = _kernel.best_rows(*self._backed_up.rows, alpha[None, :], 1)
                better = there > self._best_value
                self._best_at[better], self._best_value[better] = best, there[better]
        self._backed_up.append(b)
        self._best_at, self._best_value = np.append(self._best_at, best), np.append(self._best_value, here)

    def backup_upper(self, b, q_upper):
        value = float(q_upper.max())
        states, probs = b
        held = probs > 1e-12
        if held.sum() == 1:  # a corner
            s = states[held][0]
            if value < self.corners[s]:
                self.corners[s] = value
                self._update_drops()  # every point's drop changes
            return
        if value < self.upper(b) - 1e-12:
            self._add_point(b, value)

    def trim(self):
        self._alphas.trim()

    def prune_lower(self):
        """Keep the vectors best at some belief backed up so far, and the first best at the root:
        the bound at each of those beliefs stays what it was."""
        keep = np.zeros(self._alphas.n, dtype=bool)
        keep[self._best_at] = True
        keep[int(np.argmax(self._alphas.rows[:, self.root[0]] @ self.root[1]))] = True
        self._best_at = (np.cumsum(keep) - 1)[self._best_at]
        self.alpha_actions = self.alpha_actions[keep]
        self._alphas.keep(keep)

    def prune_upper(self):
        """Drop the points that the others already bound at least as tightly."""
        n = len(self.point_values)
        if n > 1:
            keep = self.keep  # the compiled sawtooth skips the points set aside
            for i in range(n):
                keep[i] = False
                keep[i] = self.point_values[i] < self.upper(row(self.point_rows, i)) - 1e-12
            keep = keep.copy()
            counts = np.diff(self.point_starts)[keep]
            entries = np.repeat(keep, np.diff(self.point_starts))
            self._set_points(np.concatenate([[0], np.cumsum(counts)]).astype(np.int64), self.point_states[entries],
                             self.point_probs[entries], self.point_values[keep])


def solve(model: POMDP, time_limit: float = 60.0, target_gap: float = 1e-3, relative_gap: bool = True,
          max_trials: int | None = None, max_depth: int = 500, trial_gap=(0.9, 0.5),
          progress: Callable[[float, int, float, float], None] | None = None,
          initial_belief: np.ndarray | None = None, clock=time.perf_counter,
          stop: Callable[[], bool] | None = None) -> OfflineSolution:
    """Run HSVI-style trials until the gap at the initial belief is below ``target_gap``
    (relative to max(1, |lower|) when ``relative_gap``), the time limit or the trial cap.

    ``trial_gap``: the fraction(s) of the root gap at which a trial stops, used in turn (see below).
    ``progress(t, trials, lower, upper)`` is called about once a second. ``model`` is a
    :class:`POMDP` or a :class:`~cobot_drake.pomdp.sparse.SparsePOMDP`. ``clock``: the clock the
    time limit is kept on (seconds; a test gives its own). ``stop()``, if given, ends the solve as
    the time limit does, at once and with valid bounds (the command's Ctrl-C).
    """
    _kernel.warm_up()  # compiling is not solving: before the clock starts
    start = clock()
    b0 = sparse_belief(np.array(model.initial_belief if initial_belief is None
                                else as_distribution(model, initial_belief)))
    bounds = _Bounds(model)
    bounds.root = b0
    history = []
    trials = 0
    last_report = start

    def over(now: float | None = None) -> bool:
        """The time limit is reached (at ``now``, else read off the clock), or ``stop()`` says so."""
        return (clock() if now is None else now) - start >= time_limit or (stop is not None and stop())

    def bounds_at_root():
        lb = bounds.lower(b0)
        ub = bounds.upper(b0)
        return lb, max(ub, lb)

    def target(lb):
        return target_gap * max(1.0, abs(lb)) if relative_gap else target_gap

    def explore(eps):
        """One trial: descend, then back the beliefs up from the deepest; the time limit stops
        either part (every backup keeps both bounds valid, so a cut trial only helps less)."""
        b, ub_b = b0, bounds.upper(b0)
        stack = []
        for d in range(max_depth):
            if ub_b - bounds.lower(b) <= eps * model.discount ** (-d) or over():
                break
            q, cache = bounds.q_upper(b)
            p, live, nb, u = cache[int(np.argmax(q))]
            if len(live) == 0:
                break
            excess = u - bounds.lower_rows(nb) - eps * model.discount ** (-(d + 1))
            k = int(np.argmax(p[live] * excess))
            stack.append(b)
            b, ub_b = row(nb, k), float(u[k])
        stack.append(b)
        for i, b in enumerate(reversed(stack)):
            if i and over():
                break
            bounds.backup_lower(b)
            q, _ = bounds.q_upper(b)
            bounds.backup_upper(b, q)

    lb, ub = bounds_at_root()
    history.append((0.0, 0, lb, ub))
    while True:
        now = clock()
        if ub - lb <= target(lb) or over(now):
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
        now = clock()
        if not over(now):
            bounds.prune_lower()  # costs the vectors' count
            if trials % 25 == 0:
                bounds.prune_upper()  # costs a bound per point
        lb, ub = bounds_at_root()
        if progress and now - last_report >= 1.0:
            last_report = now
            progress(now - start, trials, lb, ub)
        history.append((now - start, trials, lb, ub))
    bounds.prune_lower()
    if not over():  # past it, the points bounded by others stay: harmless, and pruning can take seconds
        bounds.prune_upper()
    bounds.trim()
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
        self._work = np.zeros(self.model.n_states), np.zeros(self.model.n_states, dtype=bool)  # the kernel's work arrays

    def plan(self, belief) -> PlanResult:
        t0 = time.perf_counter()
        b = np.array(as_distribution(self.model, belief))
        sol = self.solution
        values = sol.alphas @ b
        action = int(sol.alpha_actions[int(np.argmax(values))])
        planned = [action]
        nb = sparse_belief(b)
        for _ in range(self.plan_depth - 1):  # follow the most likely observation
            p, live, *rows = _kernel.successor_rows(*nb, planned[-1], *self._csr, *self._obs_csr,
                                                    self.model.n_observations, *self._work)
            if not len(live):
                break
            nb = row(rows, int(np.argmax(p[live])))
            if np.all(self.model.terminal[nb[0]]):
                break
            planned.append(int(sol.alpha_actions[int(np.argmax(sol.alphas[:, nb[0]] @ nb[1]))]))
        stats = SearchStats(trials=0, nodes=len(sol.alphas), lower=float(values.max()),
                            upper=sol.upper(b), elapsed_s=time.perf_counter() - t0)
        return PlanResult(action=action, planned_actions=tuple(planned), stats=stats)
