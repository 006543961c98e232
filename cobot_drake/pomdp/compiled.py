"""Every compiled kernel of the engine, compiled (or loaded from numba's cache) in one call.

``warm_up()`` runs when the package is built (``setup.py``), so an installed package finds the
kernels in its ``__pycache__`` and its first solve or run waits no compilation: numba keys its
cache on the source's content and the machine (``numba.core.caching``), so the cache written at
build time serves the installed files on the same machine. Elsewhere, or with another numba, the
first use compiles them.

    python -m cobot_drake.pomdp.compiled     # compile now, e.g. after installing from a wheel built elsewhere
"""

from __future__ import annotations

import time


def warm_up(report=None) -> float:
    """Compile or load the offline solver's and DESPOT's kernels; returns the seconds it took."""
    import numpy as np
    from . import _offline_kernel
    from .despot import DESPOT, DESPOTConfig
    from .problems import tiger
    start = time.perf_counter()
    _offline_kernel.warm_up()
    model = tiger()
    DESPOT(model, np.random.default_rng(0), DESPOTConfig(scenarios=8, budget_s=None, max_trials=2)).plan(
        model.initial_belief)
    took = time.perf_counter() - start
    if report:
        report(f"compiled kernels ready in {took:.1f} s")
    return took


if __name__ == "__main__":
    warm_up(print)
