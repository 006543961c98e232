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
