"""A POMDP whose transitions are sparse rows, for the offline solver on models too large for the
dense tables of :class:`~cobot_drake.pomdp.model.POMDP` (RockSample(7,8): 12,545 states, whose
dense T would take 16 GiB).

Conventions are :mod:`~cobot_drake.pomdp.model`'s: ``O[a, s', o]`` (dense: it is S·Z per action),
``expected_reward[a, s]`` = Σ_s' T(s'|s,a) R(s,a,s'), terminal states absorbing with value 0.
The transitions are CSR rows over (a, s): ``starts[a·S + s] .. starts[a·S + s + 1]`` index
``next_states`` and ``probabilities``. Only :func:`cobot_drake.pomdp.offline.solve` (and its
:class:`~cobot_drake.pomdp.offline.AlphaVectorPolicy`) take one; the online planners take dense models.

    model = SparsePOMDP.create(name, states, actions, observations, rows, O, R, discount=0.95,
                               initial_belief=b0, terminal_states=["exit"])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from ._offline_kernel import row_starts, step_distribution
from .model import (ROW_TOLERANCE, ModelError, ModelSizes, _as_names, _check_discount, _check_distribution,
                    _check_rows, _table, _terminal_mask, max_model_bytes)


@dataclass(frozen=True, eq=False)
class SparsePOMDP(ModelSizes):
    name: str
    states: tuple[str, ...]
    actions: tuple[str, ...]
    observations: tuple[str, ...]
    starts: np.ndarray  # (A·S + 1,) CSR row starts over (a, s)
    next_states: np.ndarray
    probabilities: np.ndarray
    O: np.ndarray  # (A, S, Z)
    expected_reward: np.ndarray  # (A, S)
    discount: float
    initial_belief: np.ndarray
    terminal: np.ndarray  # (S,) bool

    @property
    def transitions(self):
        return self.starts, self.next_states, self.probabilities

    @classmethod
    def create(cls, name: str, states: Sequence[str], actions: Sequence[str], observations: Sequence[str],
               rows: Iterable[tuple[int, int, int, float]], O, R, *, discount: float, initial_belief,
               terminal_states: Sequence[str] = ()) -> "SparsePOMDP":
        """Validate and assemble: ``rows`` are (a, s, s', P) entries (repeats add up), ``O`` is
        (A, S, Z), ``R`` is R(s, a) as (A, S). Terminal states are made absorbing with zero reward
        and observation 0. Errors name the model, the table, the action and the row."""
        states, actions = _as_names(states, "state", name), _as_names(actions, "action", name)
        observations = _as_names(observations, "observation", name)
        S, A, Z = len(states), len(actions), len(observations)
        if A * S * (Z + 2) * 8 > max_model_bytes():
            raise ModelError(f"model '{name}': O and R for {S} states x {A} actions x {Z} observations are over the "
                             f"limit of {max_model_bytes() / 2 ** 20:,.0f} MiB (COBOT_DRAKE_MAX_MODEL_MIB)")
        discount = _check_discount(name, discount)
        terminal = _terminal_mask(name, states, terminal_states)
        entries = np.array([r for r in rows if not terminal[int(r[1])]], dtype=float).reshape(-1, 4)
        a, s, nxt, p = entries[:, 0].astype(np.int64), entries[:, 1].astype(np.int64), entries[:, 2].astype(np.int64), entries[:, 3]
        for what, v, n in (("action", a, A), ("state", s, S), ("next state", nxt, S)):
            bad = (v < 0) | (v >= n)
            if bad.any():
                raise ModelError(f"model '{name}': T has {what} index {int(v[bad][0])} outside 0..{n - 1}")
        if not np.all(np.isfinite(p)) or (p < 0).any():
            raise ModelError(f"model '{name}': T has a negative or non-finite probability")
        t_idx = np.flatnonzero(terminal)  # absorbing
        a = np.concatenate([a, np.repeat(np.arange(A), len(t_idx))])
        s = np.concatenate([s, np.tile(t_idx, A)])
        nxt = np.concatenate([nxt, np.tile(t_idx, A)])
        p = np.concatenate([p, np.ones(A * len(t_idx))])
        row = a * S + s
        order = np.lexsort((nxt, row))
        row, nxt, p = row[order], nxt[order], p[order]
        keep = np.ones(len(row), dtype=bool)  # merge repeated (a, s, s')
        keep[1:] = (row[1:] != row[:-1]) | (nxt[1:] != nxt[:-1])
        group = np.cumsum(keep) - 1
        p = np.bincount(group, weights=p)
        row, nxt = row[keep], nxt[keep]
        sums = np.bincount(row, weights=p, minlength=A * S)
        off = np.flatnonzero(np.abs(sums - 1.0) > ROW_TOLERANCE)
        if len(off):
            k = int(off[0])
            raise ModelError(f"model '{name}': T[{actions[k // S]}, {states[k % S]}] sums to {sums[k]:.6g}, not 1")
        O = _table(name, "O", O, (A, S, Z))
        O[:, terminal] = 0.0
        O[:, terminal, 0] = 1.0
        _check_rows(name, "O", O, actions, states, False, row_kind="next state")
        R = np.array(R, dtype=float)
        if R.shape != (A, S) or not np.all(np.isfinite(R)):
            raise ModelError(f"model '{name}': R must be a finite (A, S) table, got shape {R.shape}")
        R[:, terminal] = 0.0
        b0 = np.array(initial_belief, dtype=float).reshape(-1)
        if b0.shape != (S,):
            raise ModelError(f"model '{name}': initial belief has {b0.size} entries, expected {S}")
        b0 = _check_distribution(name, "initial belief", b0, False)
        return cls(name, states, actions, observations, row_starts(row, A * S), nxt.astype(np.int64), p, O, R,
                   discount, b0, terminal)

    def step(self, belief: np.ndarray, a: int) -> np.ndarray:
        """b·T_a, the next-state distribution."""
        return step_distribution(np.ascontiguousarray(belief, dtype=float), a, *self.transitions, self.n_states)
