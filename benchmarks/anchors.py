"""The C++ anchors (SARSOP, DESPOT) that benchmarks measure against: built from ../shared/anchors
with its build.sh into the gitignored .anchors/ on first use."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SOURCES = REPO.parent / "shared" / "anchors"
BUILD = REPO / ".anchors"


def anchor(name: str) -> Path | None:
    """The path of the anchor binary ``name`` (``pomdpsol``, ``pomdpsim``, ``despot_pomdpx``), built
    if need be; None, with the reason printed, when the sources are absent or the build fails."""
    binary = BUILD / name
    if binary.is_file():
        return binary
    if not (SOURCES / "build.sh").is_file():
        print(f"{name}: skipped ({SOURCES} is absent)")
        return None
    built = subprocess.run(["bash", str(SOURCES / "build.sh"), str(BUILD)], capture_output=True, text=True)
    if built.returncode != 0 or not binary.is_file():
        print(f"{name}: not built ({built.stderr.strip()[-300:]})")
        return None
    return binary


def peak_run(cmd: list[str], timeout: float, env=None) -> tuple[subprocess.CompletedProcess, float]:
    """Run ``cmd`` as the only child of a fresh Python process: (its result, its peak RSS in MiB)."""
    wrapper = ("import json, resource, subprocess, sys; p = subprocess.run(sys.argv[1:], capture_output=True, "
               "text=True); print(json.dumps({'rc': p.returncode, 'out': p.stdout, 'err': p.stderr, 'peak': "
               "resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024}))")
    done = subprocess.run([sys.executable, "-c", wrapper, *cmd], capture_output=True, text=True, timeout=timeout,
                          env=env)
    r = json.loads(done.stdout)
    return subprocess.CompletedProcess(cmd, r["rc"], r["out"], r["err"]), r["peak"]
