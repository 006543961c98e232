"""One categorical draw, as ``numpy.random.Generator.choice`` makes it, without its checks.

``Generator.choice(n, p=p)`` checks ``p`` (non-negative, summing to one) at every call, which costs
a simulation step several times the step itself. A model's rows are checked once, when the model
is built, so the simulation loops draw here: the same index from the same one number of the
stream (``choice`` takes ``cumsum(p)`` normalised by its last entry and searches it for one
``random()``), so a seed gives the same episodes either way (``tests/pomdp/test_draws.py``).
"""

from __future__ import annotations

import numpy as np


def cumulative(p: np.ndarray) -> np.ndarray:
    """The table ``choice`` searches, for every row of ``p`` at once (along its last axis): a loop
    that draws from the same rows many times computes it once."""
    cdf = np.cumsum(p, axis=-1)
    cdf /= cdf[..., -1:]
    return cdf


def categorical(rng: np.random.Generator, p: np.ndarray) -> int:
    """The index ``rng.choice(len(p), p=p)`` draws, for a checked distribution ``p``."""
    return from_cumulative(rng, cumulative(p))


def from_cumulative(rng: np.random.Generator, cdf: np.ndarray) -> int:
    """:func:`categorical` from a row of :func:`cumulative`."""
    return int(cdf.searchsorted(rng.random(), side="right"))
