"""The live Meshcat view a person can watch: wait for a viewer before the clock starts, then keep
serving the replay until Ctrl-C. Pure Python (the Meshcat object is passed in).

    reason = wait_for_viewer(meshcat.GetNumActiveConnections, wait_s=None, stdin=sys.stdin)

The run waits until a browser has connected (Meshcat counts its connections), Enter is pressed,
or ``wait_s`` seconds have passed, and says what it is waiting for.
"""

from __future__ import annotations

import select
import sys
import time
from typing import Callable, TextIO

CONNECTED, ENTER, TIMEOUT = "a browser connected", "Enter was pressed", "the wait ran out"


def _enter_pressed(stdin) -> bool:
    """A line is waiting on ``stdin`` (a closed or exhausted stdin never counts)."""
    if stdin is None:
        return False
    try:
        ready, _, _ = select.select([stdin], [], [], 0)
    except (ValueError, OSError, TypeError):  # no file descriptor (e.g. a closed stream)
        return False
    return bool(ready) and stdin.readline() != ""


def wait_for_viewer(connections: Callable[[], int], wait_s: float | None = None, stdin: TextIO | None = None,
                    out: TextIO = sys.stderr, clock=time.monotonic, sleep=time.sleep, poll_s: float = 0.1) -> str:
    """Block until ``connections()`` is positive, a line arrives on ``stdin`` or ``wait_s`` passes
    (None: no time limit); returns which of :data:`CONNECTED`, :data:`ENTER`, :data:`TIMEOUT`."""
    limit = "" if wait_s is None else f", or for {wait_s:g} s"
    print(f"waiting for a browser to connect (or press Enter{limit}) before the clock starts", file=out, flush=True)
    start = clock()
    while True:
        if connections() > 0:
            reason = CONNECTED
            break
        if _enter_pressed(stdin):
            reason = ENTER
            break
        if wait_s is not None and clock() - start >= wait_s:
            reason = TIMEOUT
            break
        sleep(poll_s)
    print(f"{reason}: starting", file=out, flush=True)
    return reason


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def _let_ctrl_c_through() -> None:
    """SIGINT and SIGTERM unblocked, and raising KeyboardInterrupt (main thread only)."""
    import signal
    import threading
    if threading.current_thread() is not threading.main_thread():
        return
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _interrupt)


def serve_until_interrupted(out: TextIO = sys.stderr, sleep=time.sleep, until: Callable[[], bool] = lambda: False):
    """Keep the process (and so the Meshcat server) alive until Ctrl-C (or SIGTERM), saying so.
    Ctrl-C works even if the process was started with SIGINT ignored or blocked (as a child of a
    thread that blocks it): the page tells the person to press it."""
    _let_ctrl_c_through()
    try:
        print("the replay is on the page (Meshcat's animation controls); serving until Ctrl-C", file=out, flush=True)
        while not until():
            sleep(0.5)
    except KeyboardInterrupt:
        print("\nstopped", file=out)
