"""Wall time of the paper's evaluation: N scenarios x 40 tasks x 3 conditions in parallel
workers, on the Drake diagram (the plant in the loop), on the plant-free runner (the same task
logs: tests/test_parity.py) and, as today's baseline in the same run, on the diagram at the
former 10 ms plant step; each Table 1 must be the first one's.

Targets: 5 x 40 x 3 in <= 60 s wall and 30 x 40 x 3 in <= 5 min on 2 cores; the diagram's
evaluation at most 2x its plant-alone bound: the wall time the station's plant alone takes for
every diagram run's simulated seconds (read from the runs' summaries), stepping through that
run's own arm motion (``bench_diagram.arm_commands``), shared over the jobs, measured in the same
run (``bench_diagram.plant_alone``).

    python benchmarks/bench_experiment.py [--scenarios 5] [--tasks 40] [--jobs 2] [--no-baseline]
        [--out out/bench_experiment]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import time
from pathlib import Path

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")

from bench_diagram import arm_commands, plant_alone  # noqa: E402
from cobot_drake.study import run_experiment  # noqa: E402
from cobot_drake.study.conditions import CONDITIONS  # noqa: E402
from cobot_drake.scenario import ScenarioConfig  # noqa: E402


def plant_bound(cfg: ScenarioConfig, out: Path, jobs: int) -> tuple[float, float]:
    """(simulated s of every diagram run in ``out``, the plant alone's wall s for them over ``jobs``):
    for each run, its plant alone stepping through the run's own arm motion (recorded on the
    runner from the run's config: study ``cfg``, its condition and scenario)."""
    summaries = [json.loads(f.read_text()) for f in sorted(out.glob("**/summary.json"))]
    total, alone = 0.0, 0.0
    for s in summaries:
        run_cfg = CONDITIONS[s["condition"]].config(cfg, s["scenario"])
        if (run_cfg.seed, run_cfg.robot) != (s["seed"], s["robot"]):
            raise RuntimeError(f"run {s['condition']}/{s['scenario']} is not the config rebuilt for it")
        total += s["simulated_s"]
        alone += plant_alone(run_cfg, s["simulated_s"], arm_commands(run_cfg))
    return total, alone / min(jobs, len(summaries))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("out/bench_experiment"))
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--scenarios", type=int, default=5)
    p.add_argument("--tasks", type=int, default=40)
    p.add_argument("--no-baseline", action="store_true", help="skip the 10 ms-plant diagram run")
    args = p.parse_args(argv)
    target = 60.0 if args.scenarios <= 5 else 300.0
    runs = [("diagram", "diagram", ScenarioConfig(tasks=args.tasks)),
            ("runner", "runner", ScenarioConfig(tasks=args.tasks))]
    if not args.no_baseline:
        runs.append(("diagram, 10 ms plant step (baseline)", "diagram", ScenarioConfig(tasks=args.tasks, time_step_s=0.01)))
    print(f"{args.scenarios} scenarios x {args.tasks} tasks x 3 conditions, {args.jobs} jobs\n")
    print("| engine | wall s | runs per minute | Table 1 as the first row's | target |")
    print("|---|---|---|---|---|")
    first, bound = None, None
    for k, (label, engine, cfg) in enumerate(runs):
        out = args.out / f"run{k}"
        shutil.rmtree(out, ignore_errors=True)  # time it from scratch
        t0 = time.perf_counter()
        run_experiment(cfg, args.scenarios, out, args.jobs, progress=False, engine=engine)
        wall = time.perf_counter() - t0
        table = json.loads((out / "table1.json").read_text())
        first = table if first is None else first
        verdict = ("met" if wall <= target else "MISSED") + f" (<= {target:.0f} s)"
        print(f"| {label} | {wall:.0f} | {3 * args.scenarios / (wall / 60):.1f} | {table == first} | {verdict} |",
              flush=True)
        if k == 0:
            bound = (wall, *plant_bound(cfg, out, args.jobs))
    wall, simulated, alone = bound
    print(f"\nthe diagram's evaluation: {simulated:.0f} simulated s; the plant alone for them {alone:.1f} s wall over "
          f"{args.jobs} jobs; the evaluation {wall:.0f} s = {wall / alone:.1f}x that bound; target <= 2x: "
          f"{'met' if wall <= 2 * alone else 'MISSED'}")
    print(f"outputs in {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
