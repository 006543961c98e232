"""What a local pool's worker holds before its first run, loaded once in the fork server its
workers are forked from (:class:`cobot_drake.executor.LocalPool`): the two engines, the studies'
run functions, the compiled kernels the pool's runs plan with (named by the server's start, in
:data:`cobot_drake.executor.POOL_KERNELS`) and the default recognizer, trained. Every worker
then starts with them, instead of importing, loading and training them itself.

Importing this module does the loading. What fails here (a kernel that does not compile, say)
is left to the worker's own first use, which meets the same error in its run and reports it."""

from __future__ import annotations

import os

from .process_exit import skip_final_collection

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")


def load(kernels: tuple[str, ...]) -> None:
    """Import the engines and the studies, load ``kernels`` and train the default recognizer."""
    from . import cell, station  # noqa: F401 - the runner and the diagram
    from .collab.har import GestureClassifier
    from .pomdp.compiled import warm_up
    from .study import ablation, calibration, runs  # noqa: F401 - what a pool's runs call
    warm_up(kernels=kernels)
    GestureClassifier()  # its training is cached (per configuration) for every run that uses the default


def _named_kernels() -> tuple[str, ...]:
    from .executor import POOL_KERNELS
    return tuple(k for k in os.environ.pop(POOL_KERNELS, "").split(",") if k)


skip_final_collection()  # the server's own exit, when the process that started it ends
try:
    load(_named_kernels())
except Exception:  # noqa: BLE001 - the worker's own first use meets it, in a run that reports it
    pass
