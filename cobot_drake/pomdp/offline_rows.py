"""The offline solver's rows: sparse beliefs (a belief's states with P > 0 and their
probabilities), CSR rows of them, and the growing stores of the solver's alpha vectors
(:class:`Rows`, dense) and belief points (:class:`SparseRows`, CSR)."""

from __future__ import annotations

import numpy as np


def dense_rows(rows, n_columns: int) -> np.ndarray:
    starts, cols, vals = rows
    out = np.zeros((len(starts) - 1, n_columns))
    out[np.repeat(np.arange(len(starts) - 1), np.diff(starts)), cols] = vals
    return out


def sparse_belief(b: np.ndarray):
    """A dense belief as the solver keeps it: (its states with P > 0, in order; their probabilities)."""
    states = np.flatnonzero(b > 0)
    return states.astype(np.int64), np.array(b[states], dtype=float)


def one_row(b):
    """A sparse belief as one CSR row."""
    return np.array([0, len(b[0])], np.int64), b[0], b[1]


def row(rows, k):
    """Row ``k`` of CSR ``rows`` as a sparse belief."""
    starts, states, probs = rows
    return states[starts[k]:starts[k + 1]], probs[starts[k]:starts[k + 1]]


class Rows:
    """Vectors kept as the rows of a preallocated (capacity, S) array that doubles when full."""

    def __init__(self, rows: np.ndarray):
        rows = np.asarray(rows, dtype=float)
        self.store = np.empty((max(16, 2 * len(rows)), rows.shape[1]))
        self.store[:len(rows)] = rows
        self.n = len(rows)

    @property
    def rows(self) -> np.ndarray:
        return self.store[:self.n]

    def append(self, vector) -> None:
        if self.n == len(self.store):  # grown in place where the allocator can (no copy of every vector)
            self.store.resize((2 * len(self.store), self.store.shape[1]), refcheck=False)
        self.store[self.n] = vector
        self.n += 1

    def trim(self) -> None:
        """Give back the capacity past the rows kept."""
        self.store.resize((max(self.n, 1), self.store.shape[1]), refcheck=False)

    def keep(self, mask) -> None:
        """Keep the rows of ``mask``, in order: each moves up over the dropped ones, in place."""
        for to, i in enumerate(np.flatnonzero(mask)):
            if to != i:
                self.store[to] = self.store[i]
        self.n = int(np.count_nonzero(mask))


class SparseRows:
    """Sparse rows appended one at a time (CSR, each array grown by doubling)."""

    def __init__(self):
        self.starts, self.states, self.probs = np.zeros(16, np.int64), np.empty(1024, np.int64), np.empty(1024)
        self.n = 0

    def append(self, b) -> None:
        states, probs = b
        end = self.starts[self.n] + len(states)
        if self.n + 2 > len(self.starts):
            self.starts = np.resize(self.starts, 2 * len(self.starts))
        if end > len(self.states):
            size = max(end, 2 * len(self.states))
            self.states, self.probs = np.resize(self.states, size), np.resize(self.probs, size)
        self.states[self.starts[self.n]:end], self.probs[self.starts[self.n]:end] = states, probs
        self.n += 1
        self.starts[self.n] = end

    @property
    def rows(self):
        end = self.starts[self.n]
        return self.starts[:self.n + 1], self.states[:end], self.probs[:end]
