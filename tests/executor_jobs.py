"""The jobs the executor tests hand to worker processes: a module that imports nothing heavy, so a
spawned worker that unpickles one starts in a fraction of a second."""

import os
from pathlib import Path


def square(x):
    return x * x


def blas_threads(_):
    return os.environ.get("OPENBLAS_NUM_THREADS")


def die_once(x, marker_dir):
    """Kill this worker process the first time it sees ``x == 1`` (as the OOM killer would)."""
    marker = Path(marker_dir) / f"died-{x}"
    if x == 1 and not marker.exists():
        marker.write_text("")
        os._exit(9)
    return x + 100


def fail(x):
    raise ValueError(f"bad item {x}")


def pid(_):
    return os.getpid()


def loaded(_):
    """(this worker's parent, whether the engine and the DESPOT kernels are loaded and the default
    recognizer trained before this job imports anything, this worker's ``COBOT_TEST_MARK``)."""
    import sys
    engine = "cobot_drake.station" in sys.modules and "cobot_drake.cell" in sys.modules
    kernels = recognizer = False
    if "cobot_drake.pomdp._despot_kernel" in sys.modules:
        kernel = sys.modules["cobot_drake.pomdp._despot_kernel"]
        kernels = any(getattr(getattr(kernel, n), "signatures", None) for n in dir(kernel))
    if "cobot_drake.collab.har" in sys.modules:
        recognizer = sys.modules["cobot_drake.collab.har"]._train.cache_info().currsize > 0
    return os.getppid(), engine, kernels, recognizer, os.environ.get("COBOT_TEST_MARK")
