"""A POMDP whose transitions and observations are sparse rows, for models too large for the
dense tables of :class:`~cobot_drake.pomdp.model.POMDP` (RockSample(7,8): 12,545 states, whose
dense T would take 16 GiB; RockSample(11,11): 247,809 states and 366 joint observations).

Conventions are :mod:`~cobot_drake.pomdp.model`'s: ``O(o | a, s')``,
``expected_reward[a, s]`` = Σ_s' T(s'|s,a) R(s,a,s'), terminal states absorbing with value 0.
The transitions are CSR rows over (a, s): ``starts[a·S + s] .. starts[a·S + s + 1]`` index
``next_states`` and ``probabilities``; the observations are CSR rows over (a, s') in the same way
(``observation_rows``), so no dense A·S·Z table is held. The offline solver
(:func:`cobot_drake.pomdp.offline.solve`, :class:`~cobot_drake.pomdp.offline.AlphaVectorPolicy`),
the compiled DESPOT search, the belief filter (:func:`cobot_drake.pomdp.belief.update`) and the
closed-loop evaluation take one; POMCP and the Python DESPOT search take dense models. A step of
the world or of DESPOT's scenarios earns E[R | s, a] (the same expected return; exact where the
reward does not depend on s').

    model = SparsePOMDP.create(name, states, actions, observations, rows, O, R, discount=0.95,
                               initial_belief=b0, terminal_states=["exit"])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from .draws import categorical
from ._bound_kernel import qmdp
from ._offline_kernel import row_starts, step_distribution
from .model import (ROW_TOLERANCE, ModelError, ModelSizes, _as_names, _check_discount, _check_distribution, _table,
                    _terminal_mask, max_model_bytes)


@dataclass(frozen=True, eq=False)
class SparsePOMDP(ModelSizes):
    name: str
    states: tuple[str, ...]
    actions: tuple[str, ...]
    observations: tuple[str, ...]
    starts: np.ndarray  # (A·S + 1,) CSR row starts over (a, s)
    next_states: np.ndarray
    probabilities: np.ndarray
    o_starts: np.ndarray  # (A·S + 1,) CSR row starts over (a, s')
    o_observations: np.ndarray
    o_probabilities: np.ndarray
    expected_reward: np.ndarray  # (A, S)
    discount: float
    initial_belief: np.ndarray
    terminal: np.ndarray  # (S,) bool

    def __repr__(self) -> str:  # numpy arrays make the dataclass repr unreadable
        return (f"SparsePOMDP({self.name!r}, {self.n_states} states, {self.n_actions} actions, "
                f"{self.n_observations} observations, {len(self.next_states)} transition and "
                f"{len(self.o_observations)} observation entries, discount={self.discount})")

    @property
    def transitions(self):
        return self.starts, self.next_states, self.probabilities

    @property
    def observation_rows(self):
        """(row starts over (a, s'), observations, probabilities): the observations with P > 0."""
        return self.o_starts, self.o_observations, self.o_probabilities

    @property
    def O(self) -> np.ndarray:
        """The dense (A, S, Z) table, built on request (for small models; the solver reads the rows)."""
        S, A, Z = self.n_states, self.n_actions, self.n_observations
        if A * S * Z * 8 > max_model_bytes():
            raise ModelError(f"model '{self.name}': a dense O of {S} states x {A} actions x {Z} observations is over "
                             f"the limit of {max_model_bytes() / 2 ** 20:,.0f} MiB (COBOT_DRAKE_MAX_MODEL_MIB)")
        O = np.zeros(A * S * Z)
        rows = np.repeat(np.arange(A * S), np.diff(self.o_starts))
        O[rows * Z + self.o_observations] = self.o_probabilities
        return O.reshape(A, S, Z)

    @classmethod
    def create(cls, name: str, states: Sequence[str], actions: Sequence[str], observations: Sequence[str],
               rows: Iterable[tuple[int, int, int, float]], O, R, *, discount: float, initial_belief,
               terminal_states: Sequence[str] = ()) -> "SparsePOMDP":
        """Validate and assemble: ``rows`` are (a, s, s', P) entries (repeats add up), ``O`` is
        the dense (A, S, Z) table or its (a, s', o, P) entries (repeats add up), ``R`` is R(s, a)
        as (A, S). Terminal states are made absorbing with zero reward and observation 0. Errors
        name the model, the table, the action and the row."""
        states, actions = _as_names(states, "state", name), _as_names(actions, "action", name)
        observations = _as_names(observations, "observation", name)
        S, A, Z = len(states), len(actions), len(observations)
        dense_O = isinstance(O, np.ndarray) and O.ndim == 3
        if A * S * ((Z if dense_O else 0) + 2) * 8 > max_model_bytes():
            raise ModelError(f"model '{name}': {'O and ' if dense_O else ''}R for {S} states x {A} actions x {Z} "
                             f"observations are over the limit of {max_model_bytes() / 2 ** 20:,.0f} MiB "
                             f"(COBOT_DRAKE_MAX_MODEL_MIB)")
        discount = _check_discount(name, discount)
        terminal = _terminal_mask(name, states, terminal_states)
        entries = np.asarray(rows, dtype=float) if isinstance(rows, np.ndarray) else np.array(list(rows), dtype=float)
        row, nxt, p = _csr_entries(name, "T", entries, (A, S, S), ("action", "state", "next state"), terminal, True)
        _check_row_sums(row, p, A * S, lambda k, total: f"model '{name}': T[{actions[k // S]}, {states[k % S]}] "
                                                        f"sums to {total:.6g}, not 1")
        if dense_O:  # the table's positive entries, checked as every entry is
            O = _table(name, "O", O, (A, S, Z))
            a, t, z = np.nonzero(O > 0)
            O = np.column_stack([a, t, z, O[a, t, z]])
        o_row, o_obs, o_p = _csr_entries(name, "O", np.asarray(O, dtype=float), (A, S, Z),
                                         ("action", "next state", "observation"), terminal, False)
        _check_row_sums(o_row, o_p, A * S, lambda k, total: f"model '{name}': table O, action '{actions[k // S]}', "
                                                            f"next state '{states[k % S]}': row sums to {total:.9g}, not 1")
        R = np.array(R, dtype=float)
        if R.shape != (A, S) or not np.all(np.isfinite(R)):
            raise ModelError(f"model '{name}': R must be a finite (A, S) table, got shape {R.shape}")
        R[:, terminal] = 0.0
        b0 = np.array(initial_belief, dtype=float).reshape(-1)
        if b0.shape != (S,):
            raise ModelError(f"model '{name}': initial belief has {b0.size} entries, expected {S}")
        b0 = _check_distribution(name, "initial belief", b0, False)
        return cls(name, states, actions, observations, row_starts(row, A * S), nxt.astype(np.int64), p,
                   row_starts(o_row, A * S), o_obs.astype(np.int64), o_p, R, discount, b0, terminal)

    def blind_policy_values(self) -> np.ndarray:
        """:func:`~cobot_drake.pomdp.mdp.blind_policy_values` on the sparse rows, by sparse LU: (A, S)."""
        from scipy.sparse import csr_array, identity
        from scipy.sparse.linalg import spsolve
        S, live = self.n_states, ~self.terminal
        starts, states, probs = self.transitions
        values = np.zeros((self.n_actions, S))
        for a in range(self.n_actions):
            rows = starts[a * S:(a + 1) * S + 1]
            T = csr_array((probs[rows[0]:rows[-1]], states[rows[0]:rows[-1]], rows - rows[0]), shape=(S, S))
            system = (identity(int(live.sum()), format="csc") - self.discount * T[live][:, live]).tocsc()
            v = spsolve(system, self.expected_reward[a, live])
            if not np.all(np.isfinite(v)):
                raise ValueError(f"model '{self.name}': action '{self.actions[a]}' repeated forever has unbounded value")
            values[a, live] = v
        return values

    def mdp_values(self, tolerance: float = 1e-9) -> np.ndarray:
        """V_MDP(s) = max_a Q_MDP(a, s), by value iteration on the sparse rows to ``tolerance``: (S,)."""
        q = qmdp(*self.transitions, np.array(self.expected_reward), self.discount, np.array(self.terminal),
                 tolerance, 100_000)
        return q.max(axis=0)

    def step(self, belief: np.ndarray, a: int) -> np.ndarray:
        """b·T_a, the next-state distribution."""
        return step_distribution(np.ascontiguousarray(belief, dtype=float), a, *self.transitions, self.n_states)

    def observation_likelihood(self, a: int, o: int) -> np.ndarray:
        """O(o | a, s') for every s' (S,)."""
        S = self.n_states
        lo, hi = self.o_starts[a * S], self.o_starts[(a + 1) * S]
        entries = lo + np.flatnonzero(self.o_observations[lo:hi] == o)
        out = np.zeros(S)
        out[np.searchsorted(self.o_starts, entries, side="right") - 1 - a * S] = self.o_probabilities[entries]
        return out

    def sample(self, s: int, a: int, rng: np.random.Generator) -> tuple[int, int, float]:
        """One step of the world from state ``s``: (s', o, R(s, a)) drawn from the rows."""
        r = a * self.n_states + s
        lo, hi = self.starts[r], self.starts[r + 1]
        nxt = int(self.next_states[lo + categorical(rng, self.probabilities[lo:hi])])
        r = a * self.n_states + nxt
        lo, hi = self.o_starts[r], self.o_starts[r + 1]
        o = int(self.o_observations[lo + categorical(rng, self.o_probabilities[lo:hi])])
        return nxt, o, float(self.expected_reward[a, s])


def _check_row_sums(row: np.ndarray, p: np.ndarray, n_rows: int, message) -> None:
    """A ModelError unless every CSR row of entries (``row``, ``p``) sums to 1; ``message(k, total)``
    names the first bad row and its sum."""
    sums = np.bincount(row, weights=p, minlength=n_rows)
    off = np.flatnonzero(np.abs(sums - 1.0) > ROW_TOLERANCE)
    if len(off):
        k = int(off[0])
        raise ModelError(message(k, sums[k]))


def _csr_entries(name: str, table: str, entries: np.ndarray, shape: tuple[int, int, int], axes: tuple[str, str, str],
                 terminal: np.ndarray, to_itself: bool):
    """(row = first·n1 + second, column, P) of (first, second, column, P) entries, sorted by row
    and column with repeats added up and zeros left out. The rows of terminal states are replaced
    by one entry of P = 1: the state itself (``to_itself``) or column 0. An index out of range or
    a bad P is a ModelError naming the table."""
    entries = entries.reshape(-1, 4)
    n0, n1, n2 = shape
    first, second, col = (entries[:, i].astype(np.int64) for i in range(3))
    p = entries[:, 3]
    for what, v, n in zip(axes, (first, second, col), shape):
        bad = (v < 0) | (v >= n)
        if bad.any():
            raise ModelError(f"model '{name}': {table} has {what} index {int(v[bad][0])} outside 0..{n - 1}")
    if not np.all(np.isfinite(p)) or (p < 0).any():
        raise ModelError(f"model '{name}': {table} has a negative or non-finite probability")
    live = ~terminal[second]
    t_idx = np.flatnonzero(terminal)
    first = np.concatenate([first[live], np.repeat(np.arange(n0), len(t_idx))])
    second = np.concatenate([second[live], np.tile(t_idx, n0)])
    col = np.concatenate([col[live], np.tile(t_idx, n0) if to_itself else np.zeros(n0 * len(t_idx), np.int64)])
    p = np.concatenate([p[live], np.ones(n0 * len(t_idx))])
    row = first * n1 + second
    order = np.lexsort((col, row))
    row, col, p = row[order], col[order], p[order]
    keep = np.ones(len(row), dtype=bool)  # merge repeats
    keep[1:] = (row[1:] != row[:-1]) | (col[1:] != col[:-1])
    p = np.bincount(np.cumsum(keep) - 1, weights=p) if len(p) else p
    row, col = row[keep], col[keep]
    positive = p > 0
    return row[positive], col[positive], p[positive]
