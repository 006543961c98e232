"""A process's exit without the interpreter's last walk over everything still alive."""

from __future__ import annotations

import atexit
import gc


def skip_final_collection() -> None:
    """At this process's exit, freeze the objects still alive (``gc.freeze``), so that the
    interpreter's final garbage collections pass over them. A process that has run a station
    holds about 150,000 tracked objects (180,000 with matplotlib), and the collections of its
    exit, one pass after another as the modules are torn down, took about 0.4 s. Exit handlers,
    module teardown and the flushing of files still run; only reference cycles left among the
    frozen objects are not collected, which an exiting process need not do. Called by the
    command's entry points, at each pool worker's start, by the pools' fork server
    (:mod:`cobot_drake.pool_worker`) and by the test processes, never by a
    library call: it changes nothing before the exit, but a program that embeds the package owns
    its own exit."""
    atexit.register(gc.freeze)
