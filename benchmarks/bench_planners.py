"""DESPOT speed and quality on Tiger, RockSample(4,4) and the authors' proactive model.

Prints, per problem: the offline bounds (HSVI-style solver), then DESPOT (K = 500) at budgets of
10/50/200 ms per decision: mean discounted return ± 95 % CI, and the median, p95 and maximum
time per decision. Targets: at 50 ms DESPOT's mean on the proactive model (terminal
GlobalSuccess, GlobalFail; 30 steps) within 5 % of the offline lower bound, and no 50 ms
decision over 60 ms.

    python benchmarks/bench_planners.py [--episodes N] [--budgets 10,50,200] [--problems tiger,rocksample,proactive]
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np

from cobot_drake.pomdp import evaluate, read_pomdpx, solve
from cobot_drake.pomdp.planners import make_planner
from cobot_drake.pomdp.problems import rock_sample, tiger

REFERENCE = Path(__file__).resolve().parents[1].parent / "shared" / "reference" / "hri2018"


def problems(names):
    if "tiger" in names:
        yield "Tiger", tiger()
    if "rocksample" in names:
        yield "RockSample(4,4)", rock_sample(4, 4)
    if "proactive" in names:
        path = REFERENCE / "proactive_robot_pomdp.pomdpx"
        if path.is_file():
            yield "proactive (reference)", read_pomdpx(path, ["GlobalSuccess", "GlobalFail"])
        else:
            print(f"# skipped the proactive reference model: {path} not found", flush=True)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--episodes", type=int, default=200)
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--budgets", default="10,50,200", help="ms per decision, comma-separated")
    p.add_argument("--problems", default="tiger,rocksample,proactive")
    p.add_argument("--solve-time", type=float, default=60.0)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    budgets = [float(b) for b in args.budgets.split(",")]
    print(f"# {platform.processor() or platform.machine()}, python {platform.python_version()}, "
          f"{args.episodes} episodes x {args.steps} steps, K=500, seed {args.seed}", flush=True)
    print(f"{'problem':24} {'planner':14} {'mean return':>20} {'ms median':>10} {'ms p95':>8} {'ms max':>8} {'n>60ms':>7}",
          flush=True)
    for label, model in problems(args.problems.split(",")):
        t0 = time.perf_counter()
        sol = solve(model, time_limit=args.solve_time)
        print(f"{label:24} {'offline bounds':14} {f'[{sol.lower_bound:.3f}, {sol.upper_bound:.3f}]':>20} "
              f"{'':>10} {'':>8} {'':>8}   ({time.perf_counter() - t0:.1f} s solve)", flush=True)
        for budget in budgets:
            seeds = np.random.SeedSequence([args.seed, int(budget)]).spawn(2)
            planner = make_planner("despot", model, np.random.default_rng(seeds[0]), budget_ms=budget)
            ev = evaluate(model, planner, args.episodes, args.steps, np.random.default_rng(seeds[1]))
            times = ev.decision_times_s * 1e3
            mean = f"{ev.mean_return:.3f} ± {ev.ci95:.3f}"
            print(f"{label:24} {f'DESPOT {budget:g} ms':14} {mean:>20} {np.median(times):10.2f} "
                  f"{np.percentile(times, 95):8.2f} {times.max():8.2f} {int((times > 60).sum()):7d}", flush=True)
            if budget == 50 and label.startswith("proactive"):
                rel = (ev.mean_return - sol.lower_bound) / abs(sol.lower_bound)
                print(f"#   target: mean within 5 % of the lower bound -> {rel:+.1%} "
                      f"(95 % CI ±{ev.ci95 / abs(sol.lower_bound):.1%}); max decision {times.max():.1f} ms "
                      f"over {len(times)} decisions ({'meets' if times.max() <= 60 else 'MISSES'} the 60 ms cap)",
                      flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
