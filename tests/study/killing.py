"""Killing a study mid-way, as a crash would: the helpers of the resume tests."""

import os
import signal
import subprocess
import time
from pathlib import Path


def kill_after_the_first_run(command: list[str], out: Path, env=None) -> int:
    """Start ``command`` in its own process group, SIGKILL the group once a run folder of ``out``
    is complete, and return how many were. It waits on the study, not on a clock: the study ends
    by itself, which fails the test if no run was complete by then."""
    proc = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)  # its own process group: the kill reaches the workers too
    try:
        while not list(out.glob("runs/*/scenario_*/summary.json")):
            assert proc.poll() is None, "the study ended before it could be killed"
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    return len(list(out.glob("runs/*/scenario_*/summary.json")))


def files(root: Path) -> dict[str, bytes]:
    """Every file under ``root`` but the lock, by relative path."""
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and p.name != ".lock"}
