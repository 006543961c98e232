"""A factored POMDPX file read into the sparse model (:class:`~.sparse.SparsePOMDP`), for models
whose dense tables would not fit (RockSample(7,8): 12,545 states, a dense T of 16 GiB).

The joint transition rows are built factor by factor: starting from every (a, s), each current
state variable's distribution P(s'_j | its parents) multiplies the partial rows by its non-zero
values only, so the work and the memory follow the rows' non-zeros, never S². The rewards are
evaluated on those (a, s, s') entries and summed into R(s, a); O stays dense (A, S, Z).

    model = read_pomdpx_sparse("RockSample_7_8.pomdpx")     # or read_model(path), which picks it
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from .pomdpx import _Reader
from .sparse import SparsePOMDP


def read_pomdpx_sparse(path, terminal_states: Sequence[str] = (), *, normalize: bool = False,
                       name: str | None = None) -> SparsePOMDP:
    """Load a POMDPX file into the sparse model; ``terminal_states`` become absorbing."""
    path = Path(path)
    reader = _Reader(path, normalize)
    return sparse_from(reader, name or path.stem, terminal_states)


def sparse_from(reader: _Reader, name: str, terminal_states: Sequence[str]) -> SparsePOMDP:
    S, A, Z = reader.sizes()
    sizes = [len(v.values) for v in reader.state_curr]
    k = len(sizes)
    rows = np.arange(A * S, dtype=np.int64)  # partial rows: (a·S + s, next index so far, probability)
    nxt = np.zeros(A * S, dtype=np.int64)
    prob = np.ones(A * S)
    for j, factor in enumerate(reader.transition_factors()):
        n_j = sizes[j]
        per_row = np.broadcast_to(factor.reshape(factor.shape[:1 + k] + (n_j,)), [A] + sizes + [n_j])
        table = per_row.reshape(A * S, n_j)[rows]  # the partial rows' distributions over s'_j
        entry, value = np.nonzero(table)
        rows, nxt, prob = rows[entry], nxt[entry] * n_j + value, prob[entry] * table[entry, value]
    a, s = rows // S, rows % S
    reward = np.zeros(len(rows))
    tables = reader.reward_tables()  # parsed once
    if tables:
        prev_coords = np.unravel_index(s, sizes)
        next_coords = np.unravel_index(nxt, sizes)
        for table in tables:
            axes = [a] + list(prev_coords) + list(next_coords)
            index = tuple(c if table.shape[d] > 1 else np.zeros_like(c) for d, c in enumerate(axes))
            reward += table[index]
    expected = np.bincount(rows, weights=prob * reward, minlength=A * S).reshape(A, S)
    O, observations, _ = reader.observation_tables()
    entries = np.column_stack([a, s, nxt, prob])
    return SparsePOMDP.create(name, reader.state_names(), reader.action_var.values, observations, entries, O,
                              expected, discount=reader.discount(), initial_belief=reader.initial_belief(),
                              terminal_states=terminal_states)
