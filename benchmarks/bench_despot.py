"""DESPOT throughput: trials per second, the compiled search against the Python one (today's
baseline, measured in the same run), and beside C++ DESPOT (``despot_pomdpx``) on the reference
model when ../shared/anchors is there.

    python benchmarks/bench_despot.py [--decisions 40] [--trials 30] [--scenarios 200 500] [--depth 90]

Each planner decides from the same beliefs with the same seed and a trial cap, so both of ours
must return the same actions and bounds (checked); trials per second = trials / wall time.
Against C++, both run as C++ does here: 20 searches of 0.5 s each at equal K and depth, trials
per second = trials / search time (C++'s from its own log, which reports CPU seconds).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from cobot_drake.collab.robot_models import load_proactive_model
from cobot_drake.pomdp import DESPOT, DESPOTConfig, read_pomdpx

from anchors import anchor  # benchmarks/anchors.py

REPO = Path(__file__).resolve().parents[1]
REFERENCE = REPO.parent / "shared" / "reference" / "hri2018" / "proactive_robot_pomdp.pomdpx"


def run(model, K, depth, trials, beliefs, compiled):
    planner = DESPOT(model, np.random.default_rng(0), DESPOTConfig(scenarios=K, depth=depth, budget_s=None,
                                                                   max_trials=trials), compiled=compiled)
    planner.plan(beliefs[0])  # compile / warm up
    t0 = time.perf_counter()
    results = [planner.plan(b) for b in beliefs]
    wall = time.perf_counter() - t0
    done = sum(r.stats.trials for r in results)
    return done / wall, 1e3 * wall / len(beliefs), [(r.action, r.stats.lower, r.stats.upper) for r in results]


def budgeted_trials_per_second(model, K, depth, budget_s=0.5, searches=20):
    """Our compiled search as the C++ one runs below: ``searches`` searches of ``budget_s`` each,
    from the model's initial belief."""
    planner = DESPOT(model, np.random.default_rng(0), DESPOTConfig(scenarios=K, depth=depth, budget_s=budget_s))
    results = [planner.plan(model.initial_belief) for _ in range(searches)]
    return sum(r.stats.trials for r in results) / sum(r.stats.elapsed_s for r in results)


def cpp_trials_per_second(binary: Path, model: Path, K: int, depth: int, budget_s: float = 0.5):
    """Trials per second of despot_pomdpx on ``model``: its verbose log reports each search's trials."""
    proc = subprocess.run([str(binary), "-m", str(model), "-n", str(K), "-d", str(depth), "-t", str(budget_s),
                           "--runs", "1", "-s", "20", "-v", "3"], capture_output=True, text=True, timeout=600,
                          env={"LD_LIBRARY_PATH": str(binary.parent)})
    text = proc.stdout + proc.stderr
    trials = [int(x) for x in re.findall(r"Trials: no\. / max length = (\d+)", text)]
    times = [float(x) for x in re.findall(r"Time \(CPU s\): path / expansion / backup / total = "
                                          r"\S+ / \S+ / \S+ / ([0-9.eE+-]+)", text)]
    if not trials or not times:
        return None, text[-800:]
    return sum(trials) / sum(times), f"{len(trials)} searches"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--decisions", type=int, default=40)
    p.add_argument("--trials", type=int, default=30)
    p.add_argument("--scenarios", type=int, nargs="+", default=[200, 500])
    p.add_argument("--depth", type=int, default=90)
    args = p.parse_args(argv)
    models = {"model v2 (29 states, 180 observations)": load_proactive_model()}
    if REFERENCE.is_file():
        models["reference (11 states, 12 observations)"] = read_pomdpx(REFERENCE, ["GlobalSuccess", "GlobalFail"])
    print("| model | K | Python search (today) trials/s | compiled trials/s | speed-up | ms/decision | same results |")
    print("|---|---|---|---|---|---|---|")
    for name, model in models.items():
        beliefs = [np.random.default_rng(i).dirichlet(np.full(model.n_states, 0.3)) for i in range(args.decisions)]
        for K in args.scenarios:
            base, _, a = run(model, K, args.depth, args.trials, beliefs, compiled=False)
            fast, ms, b = run(model, K, args.depth, args.trials, beliefs, compiled=True)
            print(f"| {name} | {K} | {base:.0f} | {fast:.0f} | {fast / base:.1f}x | {ms:.1f} | {a == b} |", flush=True)
    binary = anchor("despot_pomdpx") if REFERENCE.is_file() else None
    if binary is not None:
        reference = models["reference (11 states, 12 observations)"]
        print("\n| reference model, 20 searches of 0.5 s | K | ours (compiled) trials/s | C++ despot_pomdpx trials/s "
              "| C++ / ours |")
        print("|---|---|---|---|---|")
        for K in args.scenarios:
            ours = budgeted_trials_per_second(reference, K, args.depth)
            rate, info = cpp_trials_per_second(binary, REFERENCE, K, args.depth)
            if rate is None:
                print(f"| C++ gave no trial counts in its log: {info} | {K} | {ours:.0f} | – | – |")
            else:
                print(f"| depth {args.depth} | {K} | {ours:.0f} | {rate:.0f} ({info}) | {rate / ours:.2f} |", flush=True)
    else:
        print("C++ DESPOT: skipped (no despot_pomdpx, or the reference model is absent)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
