"""DESPOT: anytime online planning over K determinized scenarios (Ye, Somani, Hsu & Lee, JAIR 2017).

Each search samples K scenarios (a start state drawn from the current belief plus a stream of
uniform numbers per depth) and builds a sparse belief tree in which every node holds the
scenarios consistent with its action-observation history. Trials descend along the action with
the best upper bound and the observation with the largest weighted excess uncertainty
WEU(b) = (U(b) − L(b)) − ξ · |Φ_b|/K · (U(b0) − L(b0)), then back the bounds up. All bounds are
in root units (weighted by |Φ_b|/K and discounted by γ^depth), as in the upstream C++ code.

Bounds are pluggable (:mod:`.despot_bounds`: :class:`LowerBound`, :class:`UpperBound`); the defaults are the best
blind (fixed-action) policy for the lower bound and the MDP value for the upper bound.
λ > 0 adds the paper's regularisation: each policy-tree node costs λ.

With the default bounds the search runs compiled (:mod:`._despot_kernel`) on a tree of flat
arrays; the node objects below are the plain Python search, which other bounds use and which
``compiled=False`` selects. Both build the same tree, number for number.
"""

from __future__ import annotations

import gc
import time
from dataclasses import dataclass

import numpy as np

from .copying import copy_sharing
from .despot_bounds import BlindPolicyLowerBound, LowerBound, MDPUpperBound, RowDraws, SupportDraws, UpperBound
from .model import POMDP
from .planning import PlanResult, SearchStats, sample_states
from .sparse import SparsePOMDP


# Nodes hold no parent pointers: backups follow the path a trial recorded, so a search tree has
# no reference cycles and is freed at once by reference counting (the cyclic collector is kept
# off during a search; its pauses made single decisions overrun their budget).
class _VNode:
    __slots__ = ("depth", "states", "scenarios", "lower", "upper", "default_lower", "default_action", "children")

    def __init__(self, depth, states, scenarios):
        self.depth, self.states, self.scenarios = depth, states, scenarios
        self.children = None  # list of _QNode once expanded


class _QNode:
    __slots__ = ("action", "step_reward", "children", "lower", "upper")

    def __init__(self, action):
        self.action = action
        self.children: dict[int, _VNode] = {}


@dataclass(frozen=True)
class DESPOTConfig:
    scenarios: int = 500  # K
    depth: int = 90  # D
    xi: float = 0.95  # target gap ratio ξ
    regularization: float = 0.0  # λ
    budget_s: float | None = 1.0  # wall-clock per decision; None = trial cap only
    max_trials: int | None = None


class DESPOT:
    """Anytime DESPOT planner. ``plan(belief)`` starts a fresh search from the belief given
    (a probability vector or a :class:`ParticleBelief`), so particles never run dry.

    With ``budget_s=None`` and a ``max_trials`` cap the search is a pure function of the seed;
    a wall-clock budget makes the number of trials (and so the result) depend on the machine.
    With the default bounds the search runs compiled (numba, :mod:`._despot_kernel`) with the same
    numbers as the Python search (``compiled=False``, which any other bounds use). Usually built by name: ``make_planner("despot", model, rng, scenarios=200, trials=30)``.
    """

    def __deepcopy__(self, memo):
        """Its own random generator and tree; the model, its sampling rows and the compiled kernels are shared."""
        return copy_sharing(self, (self.model, self._kernel, self._rows, self._terminal), memo)

    def __init__(self, model: POMDP, rng: np.random.Generator, config: DESPOTConfig = DESPOTConfig(),
                 lower_bound: LowerBound | None = None, upper_bound: UpperBound | None = None,
                 compiled: bool = True, clock=time.perf_counter):
        """``clock``: the wall clock the budget is kept on (seconds; a test gives its own)."""
        if config.budget_s is None and config.max_trials is None:
            raise ValueError("DESPOT needs a time budget, a trial cap, or both")
        if config.scenarios < 1 or config.depth < 1:
            raise ValueError(f"DESPOT needs scenarios >= 1 and depth >= 1, got {config.scenarios}, {config.depth}")
        self.model, self.rng, self.config, self.clock = model, rng, config, clock
        self.K, self.depth = config.scenarios, config.depth
        self.lower_bound = lower_bound or BlindPolicyLowerBound(model)
        self.upper_bound = upper_bound or MDPUpperBound(model)
        self._rows = self._sampling_rows(model)
        self._terminal = np.array(model.terminal, dtype=bool)  # writeable: one compiled type for every model
        self._discounts = model.discount ** np.arange(config.depth + 2)
        self._streams = np.zeros((0, 0, 2))
        self._expand_cost = 0.0
        self._tree = self._kernel = None  # the compiled search (default bounds only: same numbers, faster)
        if isinstance(model, SparsePOMDP) and not (compiled and self._default_bounds()):
            raise ValueError(f"model '{model.name}' is sparse: DESPOT searches it compiled, with the default bounds")
        if compiled and self._default_bounds():
            from . import _despot_kernel as kernel
            self._kernel = kernel
            # the most one trial can add: an expansion per level, each with A action nodes and up
            # to A·K children (and their particles)
            self._room = (config.depth * model.n_actions * config.scenarios, config.depth * model.n_actions)
            self._tree = kernel.ArrayTree(self._room[0] + config.scenarios + 1, self._room[1])  # + the root
            # compile (or load from numba's cache) now, for these arrays' types: never inside a
            # budgeted decision
            self._run_trials(np.zeros((1, config.depth + 1, 2)), 0, 0)

    @staticmethod
    def _sampling_rows(model) -> tuple:
        """The rows the compiled search draws from (:func:`._despot_kernel.run_trials`), all
        C-ordered and writeable whatever the model's tables are, so the kernels compile once for
        every model. A dense model's are its tables' cumulative sums; a sparse model's are its CSR
        rows with their running totals, and each entry's reward is R(s, a) (a sparse model keeps
        E[R | s, a]: the same expected return, exact where the reward does not depend on s')."""
        A, S, Z = model.n_actions, model.n_states, model.n_observations
        none = np.zeros(0, np.int64)
        if isinstance(model, SparsePOMDP):
            from ._despot_kernel import row_running_totals
            starts, states, probs = model.transitions
            o_starts, o_obs, o_probs = model.observation_rows
            reward = np.repeat(np.ascontiguousarray(model.expected_reward, dtype=float).reshape(-1), np.diff(starts))
            return (starts, states, row_running_totals(starts, probs), reward, o_starts, o_obs,
                    row_running_totals(o_starts, o_probs), A, S, Z)
        cum_T = np.ascontiguousarray(np.cumsum(model.T, axis=2))
        cum_O = np.ascontiguousarray(np.cumsum(model.O, axis=2))
        return (none, none, cum_T.reshape(-1), np.array(model.R, dtype=float, order="C").reshape(-1), none, none,
                cum_O.reshape(-1), A, S, Z)

    @property
    def _cum_T(self) -> np.ndarray:
        """A dense model's cumulative transition table (A, S, S), as the Python search reads it."""
        return self._rows[2].reshape(self.model.n_actions, self.model.n_states, self.model.n_states)

    @property
    def _cum_O(self) -> np.ndarray:
        """A dense model's cumulative observation table (A, S, Z)."""
        return self._rows[6].reshape(self.model.n_actions, self.model.n_states, self.model.n_observations)

    # -- tree mechanics ----------------------------------------------------------------
    def _new_vnode(self, depth, states, scenarios):
        v = _VNode(depth, states, scenarios)
        scale = self._discounts[depth] / self.K
        if self.model.terminal[states].all():
            self._leaf_bounds(v, None, 0, None)
        else:
            lb, a = self.lower_bound(states, scenarios, depth)
            self._leaf_bounds(v, lb * scale, a, self.upper_bound(states) * scale)
        self._nodes += 1
        return v

    def _leaf_bounds(self, v, lower, action, upper) -> None:
        """A new node's bounds from its default policy's value and its upper bound, in root units
        (both None: every particle is terminal, worth exactly 0)."""
        if lower is None:
            v.default_lower, v.default_action, v.upper = 0.0, 0, 0.0
        else:
            v.default_lower, v.default_action, v.upper = lower, action, upper
        v.default_lower -= self.config.regularization  # a leaf still costs one policy node
        v.upper = max(v.upper, v.default_lower)
        v.lower = v.default_lower

    @staticmethod
    def _q_bounds(q) -> None:
        """An action node's bounds: its step reward plus its children's, added one after another
        in observation order (not ``sum()``, which compensates Python floats: the compiled search
        adds plainly)."""
        lower = upper = 0.0
        for c in q.children.values():
            lower += c.lower
            upper += c.upper
        q.lower = q.step_reward + lower
        q.upper = q.step_reward + upper

    def _default_bounds(self) -> bool:
        """Whether the bounds are the defaults, the only ones the compiled search computes (a
        caller may swap them after construction)."""
        return type(self.lower_bound) is BlindPolicyLowerBound and type(self.upper_bound) is MDPUpperBound

    def _expand_numpy(self, v):
        m = self.model
        u_t = self._streams[v.scenarios, v.depth, 0]
        u_o = self._streams[v.scenarios, v.depth, 1]
        scale = self._discounts[v.depth] / self.K
        v.children = []
        draw_next, draw_obs = self._draws()
        for a in range(m.n_actions):
            q = _QNode(a)
            nxt = draw_next(a, v.states, u_t)
            obs = draw_obs(a, nxt, u_o)
            q.step_reward = float(m.R[a, v.states, nxt].sum()) * scale - self.config.regularization
            order = np.argsort(obs, kind="stable")
            sorted_obs = obs[order]
            cuts = np.flatnonzero(np.diff(sorted_obs)) + 1
            for idx in np.split(order, cuts):
                o = int(obs[idx[0]])
                q.children[o] = self._new_vnode(v.depth + 1, nxt[idx], v.scenarios[idx])
            self._q_bounds(q)
            v.children.append(q)

    def _draws(self):
        """The Python search's draws of the next state and of the observation, made once: from the
        rows' supports where those are short (:class:`SupportDraws`), else from the whole rows."""
        if getattr(self, "_row_draws", None) is None:
            m = self.model
            self._row_draws = tuple(d if d.short else RowDraws(cum) for d, cum in (
                (SupportDraws(np.asarray(m.T), self._cum_T), self._cum_T),
                (SupportDraws(np.asarray(m.O), self._cum_O), self._cum_O)))
        return self._row_draws

    @staticmethod
    def _backup(path):
        """Update bounds bottom-up along ``path`` = [(vnode, qnode taken from it), ..., (leaf, None)]."""
        for v, q in reversed(path):
            if q is not None:
                DESPOT._q_bounds(q)
            if v.children:
                lower = max(v.default_lower, max(qn.lower for qn in v.children))
                upper = max(qn.upper for qn in v.children)
                v.lower = max(v.lower, lower)
                v.upper = max(min(v.upper, upper), v.lower)

    def _weu(self, v, root_gap):
        return (v.upper - v.lower) - self.config.xi * (len(v.states) / self.K) * root_gap

    def _note_expansion_cost(self, seconds: float) -> None:
        """The running estimate of one expansion's wall time, weighted toward the slow ones: no
        expansion starts that would end past the deadline at this cost."""
        self._expand_cost = max(0.9 * self._expand_cost, seconds)

    def _trial(self, root, deadline):
        v = root
        root_gap = root.upper - root.lower
        path = []
        while v.depth < self.depth and self._weu(v, root_gap) > 0:
            if v.children is None:
                t0 = self.clock()
                if deadline is not None and t0 + self._expand_cost > deadline:
                    break  # an expansion started now would overrun the budget
                self._expand_numpy(v)
                self._note_expansion_cost(self.clock() - t0)
            q = max(v.children, key=lambda qn: qn.upper)
            path.append((v, q))
            v = max(q.children.values(), key=lambda c: self._weu(c, root_gap))
            if deadline is not None and self.clock() > deadline:
                break
        path.append((v, None))
        self._backup(path)

    # -- the compiled search ----------------------------------------------------------------
    def _run_trials(self, streams, max_trials, max_expansions):
        """One call of the compiled trials on the kept tree (:func:`._despot_kernel.run_trials`)."""
        t, cfg = self._tree, self.config
        return self._kernel.run_trials(t.vint, t.vflt, t.qint, t.qflt, t.pool, t.counters, streams, self._rows,
                                       self._terminal, self.lower_bound.values,
                                       self.upper_bound.values, self._discounts, self.K, self.depth, cfg.xi,
                                       cfg.regularization, max_trials, max_expansions, *self._room)

    def _search_compiled(self, root, deadline) -> int:
        """The trials of :meth:`plan` on the array tree, from ``root``'s particles and bounds;
        returns the trials done. With a trial cap and no budget, one call. With a budget, calls of
        a few trials each, checking the clock between them; each call may make only as many
        expansions as fit in the time left at the running cost of one (the Python search's rule)."""
        k, t, cfg = self._kernel, self._tree, self.config
        t.counters[:] = 0
        t.ensure(self.K + 1, 0)  # the root
        t.counters[:] = (1, 0, self.K)
        t.pool[:self.K, 0], t.pool[:self.K, 1] = root.states, root.scenarios
        t.vint[0] = (0, 0, self.K, root.default_action, -1, -1)
        t.vflt[0, k.V_LOWER], t.vflt[0, k.V_UPPER], t.vflt[0, k.V_DEFAULT] = root.lower, root.upper, root.default_lower
        cap = cfg.max_trials if cfg.max_trials is not None else np.iinfo(np.int64).max
        trials, trial_cost = 0, 0.0
        while trials < cap:
            t.ensure(*self._room)
            if deadline is None:
                batch, allowed = cap - trials, np.iinfo(np.int64).max
            else:
                left = deadline - self.clock()
                if left <= 0:
                    break
                # the first call makes one expansion, to measure its cost
                allowed = int(left / self._expand_cost) if self._expand_cost > 0 else 1
                if allowed < 1:
                    break  # an expansion started now would overrun the budget
                batch = min(cap - trials, max(1, int(0.25 * left / trial_cost)) if trial_cost > 0 else 1)
            t0 = self.clock()
            done, expansions = self._run_trials(self._streams, batch, allowed)
            elapsed = self.clock() - t0
            trials += done
            if done:
                trial_cost = elapsed / done
            if expansions:
                self._note_expansion_cost(elapsed / expansions)
            if done < batch and t.has_room(*self._room) and (deadline is None or expansions < allowed):
                break  # the root's gap has closed
        return trials

    def _best_branch_compiled(self):
        """:meth:`_best_branch` on the array tree."""
        k, t, A = self._kernel, self._tree, self.model.n_actions
        vint, vflt, qint, qflt = t.vint, t.vflt, t.qint, t.qflt
        if vint[0, k.V_FIRST_Q] < 0:
            return int(vint[0, k.V_ACTION]), (int(vint[0, k.V_ACTION]),)
        planned, v = [], 0
        while vint[v, k.V_FIRST_Q] >= 0:
            q0 = int(vint[v, k.V_FIRST_Q])
            q = q0 + int(np.argmax(qflt[q0:q0 + A, k.Q_LOWER]))  # the first maximum, as max()
            if qflt[q, k.Q_LOWER] < vflt[v, k.V_DEFAULT]:  # the default policy is better than anything searched
                planned.append(int(vint[v, k.V_ACTION]))
                break
            planned.append(int(qint[q, k.Q_ACTION]))
            c0 = int(qint[q, k.Q_FIRST_CHILD])
            v = c0 + int(np.argmax(vint[c0:c0 + qint[q, k.Q_CHILDREN], k.V_COUNT]))
        return planned[0], tuple(planned)

    # -- public --------------------------------------------------------------------------
    def plan(self, belief) -> PlanResult:
        start = self.clock()
        cfg = self.config
        # reserve a little of the budget for what follows the search: choosing the branch and
        # freeing the tree (measured ~1.5 ms at K = 500 on this machine)
        deadline = None if cfg.budget_s is None else start + cfg.budget_s - min(0.002, 0.05 * cfg.budget_s)
        self._nodes = 0
        collecting = gc.isenabled()
        gc.disable()
        try:
            states = sample_states(self.model, belief, self.rng, self.K)
            self._streams = self.rng.random((self.K, self.depth + 1, 2))
            root = self._new_vnode(0, states, np.arange(self.K))
            if self._tree is not None and self._default_bounds():
                trials = self._search_compiled(root, deadline)
                action, planned = self._best_branch_compiled()
                k = self._kernel
                self._nodes = int(self._tree.counters[k.N_V])
                lower, upper = float(self._tree.vflt[0, k.V_LOWER]), float(self._tree.vflt[0, k.V_UPPER])
            else:
                trials = 0
                while root.upper - root.lower > 1e-9:
                    if cfg.max_trials is not None and trials >= cfg.max_trials:
                        break
                    if deadline is not None and self.clock() >= deadline:
                        break
                    self._trial(root, deadline)
                    trials += 1
                action, planned = self._best_branch(root)
                lower, upper = root.lower, root.upper
        finally:
            if collecting:
                gc.enable()
        stats = SearchStats(trials=trials, nodes=self._nodes, lower=lower, upper=upper,
                            elapsed_s=self.clock() - start)
        return PlanResult(action=action, planned_actions=planned, stats=stats)
    @staticmethod
    def _best_branch(root):
        """Action with the best lower bound at each node, following the most populated observation."""
        if not root.children:
            return root.default_action, (root.default_action,)
        planned, v = [], root
        while v.children:
            q = max(v.children, key=lambda qn: qn.lower)
            if q.lower < v.default_lower:  # the default policy is better than anything searched
                planned.append(v.default_action)
                break
            planned.append(q.action)
            v = max(q.children.values(), key=lambda c: len(c.states))
        return planned[0], tuple(planned)
