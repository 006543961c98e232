"""A factored POMDPX file read into the sparse model (:class:`~.sparse.SparsePOMDP`), for models
whose dense tables would not fit (RockSample(7,8): 12,545 states, a dense T of 16 GiB;
RockSample(11,11): 247,809 states and 366 joint observations).

The joint transition rows are built factor by factor: starting from every (a, s), each current
state variable's distribution P(s'_j | its parents) extends the partial rows by its non-zero
values at their parents only, so the work and the memory follow the rows' non-zeros, never S²
(nor S·n_j). The rewards are evaluated on those (a, s, s') entries and summed into R(s, a). The
observation rows over (a, s') are built the same way from the observation's factors.

    model = read_pomdpx_sparse("RockSample_7_8.pomdpx")     # or read_model(path), which picks it
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from ._offline_kernel import row_starts
from .pomdpx_vars import JOINT_SEPARATOR, joint_values
from .pomdpx import _Reader
from .sparse import SparsePOMDP


def read_pomdpx_sparse(path, terminal_states: Sequence[str] = (), *, normalize: bool = False,
                       name: str | None = None) -> SparsePOMDP:
    """Load a POMDPX file into the sparse model; ``terminal_states`` become absorbing."""
    path = Path(path)
    reader = _Reader(path, normalize)
    return sparse_from(reader, name or path.stem, terminal_states)


def _coordinate(s: np.ndarray, j: int, sizes: list[int]) -> np.ndarray:
    """State variable ``j``'s value in each joint state ``s`` (C order: the first variable varies slowest)."""
    return (s // int(np.prod(sizes[j + 1:], dtype=np.int64))) % sizes[j]


def _values(factor: np.ndarray, k: int) -> int:
    """How many values a factor gives: the product of its axes after [action] + the k parent axes."""
    return int(np.prod(factor.shape[1 + k:]))


def _nonzeros_at(factor: np.ndarray, a: np.ndarray, s: np.ndarray, sizes: list[int]):
    """The non-zero entries of ``factor`` (shape [A or 1] + one axis per state variable, each its
    size or 1, + axes over its n values: one of n and any of size 1) at the parents of each partial
    row (action ``a``, joint state ``s``): (the row each entry extends, its value, its P), grouped by
    row in order and by value within a row."""
    k = len(sizes)
    compact = factor.reshape(factor.shape[:1 + k] + (_values(factor, k),))
    config, stride = np.zeros(len(a), np.int64), 1
    for axis in reversed(range(1 + k)):
        if compact.shape[axis] > 1:
            config += (a if axis == 0 else _coordinate(s, axis - 1, sizes)) * stride
        stride *= compact.shape[axis]
    flat = compact.reshape(-1, compact.shape[-1])
    cfg, values = np.nonzero(flat)
    probs = flat[cfg, values]
    starts = row_starts(cfg, len(flat))
    counts = np.diff(starts)[config]
    which = np.repeat(np.arange(len(a)), counts)
    entry = np.repeat(starts[config], counts) + np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    return which, values[entry], probs[entry]


def _product_rows(factors, A: int, sizes: list[int], S: int):
    """The product of ``factors`` as sparse rows over (a, s): (row a·S + s, the joint index of
    the factors' values, P), the first factor's value the most significant."""
    rows = np.arange(A * S, dtype=np.int64)
    joint = np.zeros(A * S, dtype=np.int64)
    prob = np.ones(A * S)
    for factor in factors:
        which, value, p = _nonzeros_at(factor, rows // S, rows % S, sizes)
        rows, joint, prob = rows[which], joint[which] * _values(factor, len(sizes)) + value, prob[which] * p
    return rows, joint, prob


def sparse_from(reader: _Reader, name: str, terminal_states: Sequence[str]) -> SparsePOMDP:
    S, A, Z = reader.sizes()
    sizes = [len(v.values) for v in reader.state_curr]
    rows, nxt, prob = _product_rows(reader.transition_factors(), A, sizes, S)
    a, s = rows // S, rows % S
    reward = np.zeros(len(rows))
    k = len(sizes)
    for table in reader.reward_tables():  # over [action] + previous + current variables, size 1 where it does not depend
        index = [a if table.shape[0] > 1 else 0]
        for d in range(2 * k):
            index.append(_coordinate(s if d < k else nxt, d % k, sizes) if table.shape[1 + d] > 1 else 0)
        reward += table[tuple(index)]
    expected = np.bincount(rows, weights=prob * reward, minlength=A * S).reshape(A, S)
    parts, names, _ = reader.observation_parts()
    o_rows, obs, o_prob = _product_rows(parts, A, sizes, S)
    observations = [JOINT_SEPARATOR.join(c) for c in joint_values(names)] if parts else ["none"]
    return SparsePOMDP.create(name, reader.state_names(), reader.action_var.values, observations,
                              np.column_stack([a, s, nxt, prob]), np.column_stack([o_rows // S, o_rows % S, obs, o_prob]),
                              expected, discount=reader.discount(), initial_belief=reader.initial_belief(),
                              terminal_states=terminal_states)
