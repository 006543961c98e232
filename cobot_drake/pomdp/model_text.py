"""What the model file formats (POMDPX, Cassandra ``.pomdp``) share: number and table text, the
names a format can carry, and the most values one variable may have."""

from __future__ import annotations

import numpy as np

from .model import POMDP, ModelError

MAX_VALUES = 1_000_000  # values of one variable (its names are made before any table)


def fmt_number(x: float) -> str:
    if float(x).is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def table_rows(matrix: np.ndarray) -> str:
    return "\n".join(" ".join(fmt_number(x) for x in row) for row in matrix)


def check_writable_names(model: POMDP, fmt: str, forbidden: str, reserved=()) -> None:
    """Refuse names the format cannot carry: empty, with whitespace (names are space-separated
    lists) or unprintable characters (XML 1.0 has no control characters), with one of
    ``forbidden``, or one of the format's ``reserved`` words."""
    for kind, names in (("state", model.states), ("action", model.actions), ("observation", model.observations)):
        bad = [n for n in names if not n or n in reserved or
               any(c.isspace() or not c.isprintable() or c in forbidden for c in n)]
        if bad:
            raise ModelError(f"model '{model.name}': {kind} names {bad} cannot be written in {fmt} format")
