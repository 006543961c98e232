"""The test suite's CPU time beside a baseline commit's suite, run one after the other.

    git worktree add /tmp/base ffa3fdc
    python benchmarks/bench_suite.py --baseline-src /tmp/base [--rounds 1] [--one-mode]

Each round runs our suite as ``make test`` runs it (one process, bytecode kept) and as ``make
test JOBS=2`` runs it (two xdist workers), then the baseline's as its ``make test`` ran it
(``python -m pytest -q`` in its checkout, one process), then ours again both ways, so a drift of
the machine between the runs shows as the spread of our figures. ``--one-mode`` runs ours in one
process only (ours, baseline, ours). A suite's CPU time is its processes' user time
(``RUSAGE_CHILDREN``: every process it started and waited for). Two workers cost more CPU than
one process for the same tests (each worker imports, collects and loads the kernels, and the two
share the machine) for less wall time, so both are reported. Warm both checkouts' numba caches
first (a ``make test`` here, one run of the baseline's suite there): a first run also compiles
the kernels.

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
    p.add_argument("--rounds", type=int, default=1, help="the runs of a round, this many times (default 1)")
    p.add_argument("--one-mode", action="store_true", help="ours in one process only (as make test runs it)")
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
    one_process = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
    two = ("ours, two workers (JOBS=2)", one_process[:4] + ["-n", "2"] + one_process[4:])
    one, baseline = ("ours, make test (one process)", one_process), ("baseline", one_process)
    order = [one, baseline, one] if args.one_mode else [one, two, baseline, two, one]
    rows = []
    for r in range(args.rounds):
        for who, cmd in order:
            cwd, env = (base, base_env) if who == "baseline" else (REPO, ours_env)
            user, wall, last = suite_cpu(cmd, cwd, env)
            rows.append((who, user))
            print(f"round {r + 1}, {who:29s}: {user / 60:5.2f} CPU min, {wall:6.1f} s wall  ({last})", flush=True)
    runs = {who: [u for w, u in rows if w == who] for who in dict.fromkeys(w for w, _ in order)}
    theirs = statistics.median(runs["baseline"])
    print("\n| suite | CPU min, each run | median | / baseline |\n|---|---|---|---|")
    for who, users in runs.items():
        print(f"| {who if who != 'baseline' else f'baseline ({base.name})'} | {', '.join(f'{u / 60:.2f}' for u in users)} | "
              f"{statistics.median(users) / 60:.2f} | {statistics.median(users) / theirs:.2f} |")
    print()
    for who, users in runs.items():
        if who != "baseline":
            ratio = statistics.median(users) / theirs
            low, high = min(users) / max(runs["baseline"]), max(users) / min(runs["baseline"])
            print(f"{who} / baseline: {ratio:.2f} (from {low:.2f} to {high:.2f} across the runs); "
                  f"target <= 0.33: {'met' if ratio <= 1 / 3 else 'missed'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
