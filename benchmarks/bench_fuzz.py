"""A long fuzzing campaign: the fuzz tests with many more examples, and 10^5-step belief walks.

    python benchmarks/bench_fuzz.py [--examples 1000] [--steps 100000] [--models 20] [--seed 0]

1. `tests/fuzz` under Hypothesis with ``--examples`` examples per property (``make test`` runs
   60; here fresh random inputs, FUZZ_RANDOM=1), printing how many inputs each property saw.
2. The exact belief update on ``--models`` random valid POMDPs (up to 8 states, 4 actions, 5
   observations, with exact zeros), ``--steps`` random action/observation steps each: never NaN,
   always summing to 1, or ImpossibleObservation.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--examples", type=int, default=1000)
    p.add_argument("--steps", type=int, default=100_000)
    p.add_argument("--models", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)

    t0 = time.perf_counter()
    env = {**os.environ, "FUZZ_EXAMPLES": str(args.examples), "FUZZ_RANDOM": "1", "DRAKE_ALLOW_NETWORK": "meshcat"}
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/fuzz",
                           "--hypothesis-show-statistics"], cwd=REPO, env=env, capture_output=True, text=True)
    counts, name = {}, None
    for line in proc.stdout.splitlines():
        if line.startswith("tests/fuzz/") and line.endswith(":"):
            name = line[len("tests/fuzz/"):-1]
        m = re.search(r"- (\d+) passing, (\d+) failing", line)
        if m and name:
            counts[name] = (int(m.group(1)), int(m.group(2)))
    print(f"fuzz tests, {args.examples} examples a property (fresh random inputs): "
          f"{'passed' if proc.returncode == 0 else 'FAILED'} in {time.perf_counter() - t0:.0f} s")
    for name, (ok, bad) in counts.items():
        print(f"  {ok:6d} passing {bad:3d} failing  {name}")
    print(f"  {sum(c[0] for c in counts.values())} inputs in all")
    if proc.returncode != 0:
        print(proc.stdout[-3000:])

    from cobot_drake.pomdp.random_models import random_pomdp, random_walk
    rng = np.random.default_rng(args.seed)
    t0, total, impossible = time.perf_counter(), 0, 0
    for k in range(args.models):
        model = random_pomdp(rng, int(rng.integers(1, 9)), int(rng.integers(1, 5)), int(rng.integers(1, 6)),
                             zero=(0.0, 0.3, 0.7)[k % 3])
        n, bad = random_walk(model, rng, args.steps)
        total, impossible = total + n, impossible + bad
    print(f"belief walks: {args.models} random POMDPs x {args.steps} steps = {total} updates in "
          f"{time.perf_counter() - t0:.0f} s: never NaN, always summing to 1; {impossible} impossible observations "
          f"refused ({100 * impossible / total:.1f} %)")
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
