"""Every compiled kernel of the engine, compiled (or loaded from numba's cache) in one call.

``warm_up()`` runs when the package is built (``setup.py``), so an installed package finds the
kernels in its ``__pycache__`` and its first solve or run waits no compilation: numba keys its
cache on the source's content and the machine (``numba.core.caching``), so the cache written at
build time serves the installed files on the same machine. Elsewhere, or with another numba, the
first use compiles them.

    python -m cobot_drake.pomdp.compiled     # compile now, e.g. after installing from a wheel built elsewhere
"""

from __future__ import annotations

import sys
import time


def _offline() -> None:
    from . import _offline_kernel
    _offline_kernel.warm_up()


def _despot() -> None:
    import numpy as np
    from .despot import DESPOT, DESPOTConfig
    from .problems import tiger
    model = tiger()
    DESPOT(model, np.random.default_rng(0), DESPOTConfig(scenarios=8, budget_s=None, max_trials=2)).plan(
        model.initial_belief)


def _pomcp() -> None:
    import numpy as np
    from .pomcp import POMCP, POMCPConfig
    from .problems import tiger
    model = tiger()
    for leaf in ("blind", "random"):
        POMCP(model, np.random.default_rng(0), POMCPConfig(budget_s=None, max_simulations=4, leaf=leaf)).plan(
            model.initial_belief)


KERNELS = {"the offline solver": _offline, "DESPOT": _despot, "POMCP": _pomcp}  # what compiles them, by what uses them
OF_PLANNER = {"despot": "DESPOT", "pomcp": "POMCP", "offline": "the offline solver"}  # a planner's kernels, by its kind


def for_planners(*kinds: str) -> tuple[str, ...]:
    """The kernels that planners of these kinds (:mod:`.planners`) run, each once, in order."""
    return tuple(dict.fromkeys(OF_PLANNER[k] for k in kinds if k in OF_PLANNER))


def warm_up(report=None, kernels=tuple(KERNELS), clock=time.perf_counter) -> float:
    """Compile or load the kernels named (default: all of :data:`KERNELS`); returns the seconds it
    took on ``clock``."""
    start = clock()
    for name in kernels:
        KERNELS[name]()
    took = clock() - start
    if report:
        report(f"compiled kernels ready in {took:.1f} s")
    return took


def prepare(kernels: tuple[str, ...], err=None, clock=time.perf_counter, where: str = "", load=None) -> None:
    """Compile (or load from numba's cache) the ``kernels`` (names of :data:`KERNELS`) before a
    command's work and clock start, saying so on ``err``, with the seconds it took on ``clock``: an
    install's first use compiles them, later uses load them. ``load()``, if given, does it elsewhere
    (``where`` says where, e.g. a pool's fork server). No kernels: nothing to say."""
    if not kernels:
        return
    err = err or sys.stderr
    print(f"preparing the compiled kernels of {' and '.join(kernels)}{where} (compiled on first use, then cached) ...",
          end="", file=err, flush=True)
    start = clock()
    if load is None:
        warm_up(kernels=kernels)
    else:
        load()
    print(f" {clock() - start:.1f} s", file=err, flush=True)


if __name__ == "__main__":
    warm_up(print)
