"""POMCP (Silver & Veness 2010): UCT over action-observation histories with sampled states.

The leaf value matters: random rollouts badly misjudge Tiger (opening a door looks no worse than
listening) and grasp/cancel actions. The default leaf value is therefore the best blind policy's
exact value at the sampled state; ``leaf="random"`` gives the textbook random rollout.

The simulations run compiled (:mod:`._pomcp_kernel`) with the Python search's tree, draws and
numbers (``compiled=False`` runs that one); under a wall-clock budget the compiled search checks
the clock every few simulations instead of before each.
"""

from __future__ import annotations

import math
from bisect import bisect_left
import time
from dataclasses import dataclass

import numpy as np

from .mdp import blind_policy_values
from .model import POMDP
from .planning import PlanResult, SearchStats, sample_states


@dataclass(frozen=True)
class POMCPConfig:
    depth: int = 90
    exploration: float | None = None  # UCB constant c; None = the model's reward range (Silver & Veness)
    leaf: str = "blind"  # "blind" (exact blind-policy value) or "random" (random rollout)
    budget_s: float | None = 1.0
    max_simulations: int | None = None
    batch: int = 64  # start states drawn per batch (one numpy call)
    compiled: bool = True  # the compiled simulations (the same search); False: the Python ones


_CLOCK_EVERY = 8  # compiled simulations between two readings of the clock, under a wall-clock budget


class _Tree:
    """The compiled search's tree as flat arrays (see :mod:`._pomcp_kernel`), grown by doubling."""

    def __init__(self, n_actions: int, capacity: int):
        from numba import types
        from numba.typed import Dict
        self.size = np.ones(1, np.int64)  # the root
        self.children = Dict.empty(types.int64, types.int64)
        self._allocate(n_actions, max(capacity, 16))

    def _allocate(self, n_actions, capacity, old=None):
        """Arrays for ``capacity`` nodes, holding ``old``'s entries (a dict by name) where given."""
        arrays = dict(n=np.zeros(capacity, np.int64), n_a=np.zeros((capacity, n_actions), np.int64),
                      q=np.zeros((capacity, n_actions)), first=np.full(capacity, -1, np.int64),
                      last=np.full(capacity, -1, np.int64), after=np.full(capacity, -1, np.int64),
                      of_action=np.zeros(capacity, np.int64))
        for name, array in arrays.items():
            if old is not None:
                array[:len(old[name])] = old[name]
            setattr(self, name, array)
        self._names = tuple(arrays)

    def reserve(self, more: int) -> None:
        """Room for ``more`` nodes beyond those in use."""
        need = int(self.size[0]) + more
        if need > len(self.n):
            self._allocate(self.n_a.shape[1], max(need, 2 * len(self.n)), {k: getattr(self, k) for k in self._names})

    @property
    def arrays(self):
        return self.n, self.n_a, self.q, self.first, self.last, self.after, self.of_action, self.children, self.size

    def kids(self, node: int):
        """The node's children in the order they were made."""
        child = self.first[node]
        while child >= 0:
            yield int(child)
            child = self.after[child]


class _Node:
    __slots__ = ("n", "n_a", "q", "children")

    def __init__(self, n_actions):
        self.n = 0
        self.n_a = [0] * n_actions
        self.q = [0.0] * n_actions
        self.children: dict[tuple[int, int], _Node] = {}


class POMCP:
    """POMCP planner. ``plan(belief)`` runs a fresh search from the belief given (a probability
    vector or a :class:`~.planning.ParticleBelief`) and returns a :class:`~.planning.PlanResult`.

    With ``budget_s=None`` and a ``max_simulations`` cap the search is a pure function of the
    seed. Usually built by name: ``make_planner("pomcp", model, rng, trials=300)``."""

    def __init__(self, model: POMDP, rng: np.random.Generator, config: POMCPConfig = POMCPConfig(),
                 clock=time.perf_counter):
        """``clock``: the wall clock the budget is kept on (seconds; a test gives its own)."""
        self.clock = clock
        if config.budget_s is None and config.max_simulations is None:
            raise ValueError("POMCP needs a time budget, a simulation cap, or both")
        if config.leaf not in ("blind", "random"):
            raise ValueError(f"POMCP leaf must be 'blind' or 'random', got {config.leaf!r}")
        self.model, self.rng, self.config = model, rng, config
        self._A, self._S, self._Z, self._discount = model.n_actions, model.n_states, model.n_observations, model.discount
        cum_T, cum_O = np.cumsum(model.T, axis=2), np.cumsum(model.O, axis=2)
        leaf_value = blind_policy_values(model).max(axis=0)
        if config.compiled:  # the compiled search's tables, and its draws (the same stream: see _take)
            self._tables = (np.ascontiguousarray(cum_T), np.ascontiguousarray(cum_O), np.ascontiguousarray(model.R, float),
                            np.array(model.terminal, dtype=bool), np.ascontiguousarray(leaf_value))
            self._draws, self._at = np.zeros(4096), np.array([4096], np.int64)
        else:  # the Python search's, as lists
            self._uniforms, self._next = [], 0  # uniform draws, taken from the generator a block at a time
            self._cum_T, self._cum_O, self._R = cum_T.tolist(), cum_O.tolist(), model.R.tolist()
            self._terminal, self._leaf_value = model.terminal.tolist(), leaf_value.tolist()
        # c = R_hi - R_lo; a value-range constant (about 220 on Tiger) over-explores so much that
        # the search keeps listening (measured: -8.1 against +10.4 mean return on Tiger).
        low, high = model.reward_range
        self.c = max(high - low, 1e-6) if config.exploration is None else float(config.exploration)

    def _take(self, n: int) -> int:
        """Where the next ``n`` uniform draws start in ``_uniforms``: the generator's stream, drawn
        4096 at a time (one numpy call)."""
        k = self._next
        if k + n > len(self._uniforms):
            self._uniforms, k = self.rng.random(4096).tolist(), 0
        self._next = k + n
        return k

    def _step(self, s, a):
        k = self._take(2)
        u = self._uniforms  # after taking, which may have drawn a new block
        nxt = min(bisect_left(self._cum_T[a][s], u[k]), self._S - 1)
        obs = min(bisect_left(self._cum_O[a][nxt], u[k + 1]), self._Z - 1)
        return nxt, obs, self._R[a][s][nxt]

    def _rollout(self, s, depth):
        if self.config.leaf == "blind":
            return self._leaf_value[s]
        total, g, A = 0.0, 1.0, self._A
        for _ in range(depth, self.config.depth):
            if self._terminal[s]:
                break
            k = self._take(1)  # before reading _uniforms: taking may draw a new block
            s, _, r = self._step(s, min(int(self._uniforms[k] * A), A - 1))
            total += g * r
            g *= self._discount
        return total

    def _simulate(self, s, node, depth):
        if depth >= self.config.depth or self._terminal[s]:
            return 0.0
        A = self._A
        if node.n == 0:
            node.n = 1
            return self._rollout(s, depth)
        log_n = math.log(node.n)
        best, best_a = -math.inf, 0
        for a in range(A):
            if node.n_a[a] == 0:
                best_a = a
                break
            score = node.q[a] + self.c * math.sqrt(log_n / node.n_a[a])
            if score > best:
                best, best_a = score, a
        a = best_a
        nxt, obs, r = self._step(s, a)
        child = node.children.get((a, obs))
        if child is None:
            child = node.children[(a, obs)] = _Node(A)
            self._nodes += 1
        value = r + self._discount * self._simulate(nxt, child, depth + 1)
        node.n += 1
        node.n_a[a] += 1
        node.q[a] += (value - node.q[a]) / node.n_a[a]
        return value

    def plan(self, belief) -> PlanResult:
        return self._plan_compiled(belief) if self.config.compiled else self._plan_python(belief)

    def _plan_compiled(self, belief) -> PlanResult:
        from ._pomcp_kernel import simulate
        start = self.clock()
        cfg = self.config
        deadline = None if cfg.budget_s is None else start + cfg.budget_s
        tree = _Tree(self._A, (cfg.max_simulations or 1024) + 1)
        sims, done = 0, False
        while not done:
            batch = sample_states(self.model, belief, self.rng, cfg.batch).astype(np.int64)
            i = 0
            while i < len(batch):
                if (cfg.max_simulations is not None and sims >= cfg.max_simulations) or \
                        (deadline is not None and self.clock() >= deadline):
                    done = True
                    break
                m = len(batch) - i
                if cfg.max_simulations is not None:
                    m = min(m, cfg.max_simulations - sims)
                if deadline is not None:
                    m = min(m, _CLOCK_EVERY)
                tree.reserve(m)
                simulate(batch[i:i + m], *tree.arrays, *self._tables, cfg.leaf == "blind", self._discount, self.c,
                         cfg.depth, self._draws, self._at, self.rng)
                sims, i = sims + m, i + m
        return _plan_result(self._A, 0, lambda nd, a: tree.q[nd, a], lambda nd, a: tree.n_a[nd, a],
                            lambda nd, a: [(c, tree.n[c]) for c in tree.kids(nd) if tree.of_action[c] == a],
                            sims, int(tree.size[0]), self.clock() - start)

    def _plan_python(self, belief) -> PlanResult:
        start = self.clock()
        cfg = self.config
        deadline = None if cfg.budget_s is None else start + cfg.budget_s
        root = _Node(self.model.n_actions)
        self._nodes = 1
        sims = 0
        while True:
            batch = sample_states(self.model, belief, self.rng, cfg.batch).tolist()
            for s in batch:
                if cfg.max_simulations is not None and sims >= cfg.max_simulations:
                    break
                if deadline is not None and self.clock() >= deadline:
                    break
                self._simulate(s, root, 0)
                sims += 1
            else:
                continue
            break
        return _plan_result(self._A, root, lambda nd, a: nd.q[a], lambda nd, a: nd.n_a[a],
                            lambda nd, a: [(c, c.n) for k, c in nd.children.items() if k[0] == a],
                            sims, self._nodes, self.clock() - start)


def _plan_result(n_actions, root, q, n_a, kids, sims, nodes, elapsed_s) -> PlanResult:
    """The search's result from its tree, however it is held: the action of the best mean value at
    the ``root``, then the most visited continuation. ``q(node, a)`` and ``n_a(node, a)``: the mean
    value and the visits of a; ``kids(node, a)``: the children under a in the order they were made,
    each with its visits."""
    tried = [a for a in range(n_actions) if n_a(root, a) > 0]
    action = max(tried, key=lambda a: q(root, a)) if tried else 0
    planned, node, a = [action], root, action
    while True:  # most visited continuation
        seen = [(c, n) for c, n in kids(node, a) if n > 1]
        if not seen:
            break
        node = max(seen, key=lambda cn: cn[1])[0]
        visited = [b for b in range(n_actions) if n_a(node, b) > 0]
        if not visited:
            break
        a = max(visited, key=lambda b: n_a(node, b))
        planned.append(a)
    value = float(q(root, action)) if tried else None
    stats = SearchStats(trials=sims, nodes=nodes, lower=value, upper=value, elapsed_s=elapsed_s)
    return PlanResult(action=action, planned_actions=tuple(planned), stats=stats)
