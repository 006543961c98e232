"""Does a larger DESPOT budget help the proactive robot? Trials per decision × regularisation λ.

Runs the proactive robot through whole scenarios on the plant-free runner (the Drake diagram's
processes on the same objects, without the plant: the same task logs) for every (trials, λ) pair, on common random numbers:
scenario k uses seed first_seed + k in every pair. Prints success, reward and warnings per
scenario (mean ± 95 % t-interval). λ > 0 penalises large policy trees, which is how DESPOT guards
against over-fitting its K sampled scenarios; if a bigger budget hurts at λ = 0 but not at λ > 0,
over-fitting is the cause, and if it hurts at both, the model's own beliefs are.

    python benchmarks/bench_budget.py [--scenarios 10] [--tasks 40] [--trials 5,30,100]
        [--regularization 0,0.1] [--first-seed 1000] [--jobs 2]

The defaults took 19 min on 2 cores (the 100-trial runs dominate).
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context


from cobot_drake.cell import scenario_runner
from cobot_drake.collab.metrics import scenario_metrics
from cobot_drake.stats import mean_ci95
from cobot_drake.scenario import PlannerConfig, ScenarioConfig


def run_scenario(seed: int, tasks: int, trials: int, regularization: float, scenarios_k: int) -> tuple:
    """One scenario on the plant-free runner (the diagram's world: tests/test_parity.py)."""
    planner = PlannerConfig("despot", (("scenarios", scenarios_k), ("trials", trials),
                                       ("regularization", regularization)))
    logs = scenario_runner(ScenarioConfig(robot="proactive", tasks=tasks, seed=seed, planner=planner)).run()
    s = scenario_metrics(logs)
    return s["success_rate"], s["mean_reward"], s["warnings_per_scenario"]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenarios", type=int, default=10)
    p.add_argument("--tasks", type=int, default=40)
    p.add_argument("--trials", default="5,30,100")
    p.add_argument("--regularization", default="0,0.1")
    p.add_argument("--despot-scenarios", type=int, default=200, help="K, as in the station")
    p.add_argument("--first-seed", type=int, default=1000, help="held out from the experiment's seeds 0..n-1")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = p.parse_args(argv)
    trials = [int(x) for x in args.trials.split(",")]
    lambdas = [float(x) for x in args.regularization.split(",")]
    pairs = [(t, lam) for lam in lambdas for t in trials]
    seeds = [args.first_seed + k for k in range(args.scenarios)]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.jobs, mp_context=get_context("spawn")) as pool:
        futures = {(t, lam, s): pool.submit(run_scenario, s, args.tasks, t, lam, args.despot_scenarios)
                   for t, lam in pairs for s in seeds}
        results = {key: f.result() for key, f in futures.items()}
    print(f"proactive robot, {args.scenarios} scenarios (seeds {seeds[0]}..{seeds[-1]}) x {args.tasks} tasks, "
          f"K = {args.despot_scenarios}, pure runner, {time.perf_counter() - start:.0f} s wall, {args.jobs} jobs")
    print("| trials | λ | success rate | reward per task | warnings per scenario |")
    print("|---|---|---|---|---|")
    for t, lam in pairs:
        cols = list(zip(*(results[(t, lam, s)] for s in seeds)))
        cells = [f"{m:.3f} ± {h:.3f}" for m, h in (mean_ci95(c) for c in cols)]
        print(f"| {t} | {lam:g} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
