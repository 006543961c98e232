"""The test suite's CPU time beside a baseline commit's suite, run one after the other.

    git worktree add /tmp/base ffa3fdc
    python benchmarks/bench_suite.py --baseline-src /tmp/base [--rounds 1]

Each round runs our suite as ``make test`` runs it (two xdist workers, bytecode kept), then the
baseline's as its ``make test`` ran it (``python -m pytest -q`` in its checkout, one process), then
ours again, so a drift of the machine between the runs shows as the spread of our two figures. A
suite's CPU time is its processes' user time (``RUSAGE_CHILDREN``: every process it started and
waited for). Warm both checkouts' numba caches first (a ``make test`` here, one run of the
baseline's suite there): a first run also compiles the kernels.

An older checkout whose package reads ``cobot_drake/systems`` and ``cobot_drake/models`` (the
layout an install made) gets those two links to its top-level folders, and the benchmark says so.

Target: our suite at most a third of the baseline's CPU time.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def suite_cpu(cmd: list[str], cwd: Path, env: dict) -> tuple[float, float, str]:
    """(user CPU s, wall s, pytest's last line) of one run of ``cmd``. A suite whose tests fail is
    still timed, and its line says so; one that cannot run (pytest's usage error, exit 2 or more)
    stops the benchmark."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    user = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - before
    last = (done.stdout.strip().splitlines() or [""])[-1]
    if done.returncode >= 2:
        sys.exit(f"bench_suite: {' '.join(cmd[:4])} ... in {cwd} could not run (exit {done.returncode}): {last}")
    return user, wall, last


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--baseline-src", type=Path, required=True, help="a checkout of the baseline commit")
    p.add_argument("--rounds", type=int, default=1, help="ours, baseline, ours: this many times (default 1)")
    args = p.parse_args(argv)
    base = args.baseline_src.resolve()
    if not (base / "tests").is_dir():
        p.error(f"--baseline-src {base}: no tests/ folder there")
    if args.rounds < 1:
        p.error(f"--rounds must be >= 1, got {args.rounds}")
    for name in ("systems", "models"):
        link = base / "cobot_drake" / name
        if not link.exists() and (base / name).is_dir():
            link.symlink_to(Path("..") / name)
            print(f"linked {link} -> ../{name} (the layout its package reads)")
    ours_env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "", "DRAKE_ALLOW_NETWORK": "meshcat"}
    base_env = {**os.environ, "PYTHONPATH": str(base), "DRAKE_ALLOW_NETWORK": "meshcat"}
    ours_cmd = [sys.executable, "-m", "pytest", "-q", "-n", "2", "-p", "no:cacheprovider"]
    base_cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
    rows = []
    for r in range(args.rounds):
        for who, cmd, cwd, env in (("ours", ours_cmd, REPO, ours_env), ("baseline", base_cmd, base, base_env),
                                   ("ours", ours_cmd, REPO, ours_env)):
            user, wall, last = suite_cpu(cmd, cwd, env)
            rows.append((who, user, wall, last))
            print(f"round {r + 1}, {who:8s}: {user / 60:5.2f} CPU min, {wall:6.1f} s wall  ({last})", flush=True)
    ours = [u for w, u, _, _ in rows if w == "ours"]
    theirs = [u for w, u, _, _ in rows if w == "baseline"]
    print("\n| suite | CPU min, each run | median |\n|---|---|---|")
    print(f"| ours | {', '.join(f'{u / 60:.2f}' for u in ours)} | {statistics.median(ours) / 60:.2f} |")
    print(f"| baseline ({base.name}) | {', '.join(f'{u / 60:.2f}' for u in theirs)} | "
          f"{statistics.median(theirs) / 60:.2f} |")
    ratio = statistics.median(ours) / statistics.median(theirs)
    spread = (min(ours) / max(theirs), max(ours) / min(theirs))
    print(f"\nours / baseline: {ratio:.2f} (from {spread[0]:.2f} to {spread[1]:.2f} across the runs); "
          f"target <= 0.33: {'met' if ratio <= 1 / 3 else 'missed'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
