"""Copies for state that the Drake diagram copies around every update, and for a fresh run's fork."""

from __future__ import annotations

import copy


def shallow_copy(obj):
    """``copy.copy`` of a plain object (its attributes in ``__dict__``), without the reduce
    protocol: the copies Drake makes of abstract state run every tick."""
    twin = object.__new__(type(obj))
    twin.__dict__.update(obj.__dict__)
    return twin


def copy_sharing(obj, shared, memo: dict | None = None):
    """A deep copy of ``obj`` in which the objects of ``shared`` (read-only: models, types,
    compiled kernels; None entries are skipped) stay shared, within ``memo``'s deep copy."""
    memo = {} if memo is None else memo
    for item in shared:
        if item is not None:
            memo.setdefault(id(item), item)
    twin = object.__new__(type(obj))
    memo[id(obj)] = twin
    twin.__dict__.update(copy.deepcopy(obj.__dict__, memo))
    return twin
