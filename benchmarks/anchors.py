"""The C++ anchors (SARSOP, DESPOT) that benchmarks measure against: built from ../shared/anchors
with its build.sh into the gitignored .anchors/ on first use."""

from __future__ import annotations

import subprocess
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
