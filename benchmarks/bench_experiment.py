"""Wall time of the paper's evaluation: N scenarios x 40 tasks x 3 conditions in parallel
workers, on the Drake diagram (the plant in the loop), on the plant-free runner (the same task
logs: tests/test_parity.py) and, as today's baseline in the same run, on the diagram at the
former 10 ms plant step; each Table 1 must be the first one's.

Targets: 5 x 40 x 3 in <= 60 s wall and 30 x 40 x 3 in <= 5 min on 2 cores; the diagram's
evaluation at most 2x its plant-alone bound: the wall time the station's plant alone takes for
every diagram run's simulated seconds, stepping through that run's own arm motion
(``bench_diagram.arm_commands``, recorded from the runs' configs), run as the evaluation runs its
runs: the same runs over the same number of worker processes at once, each run's plant timed in
its worker (``bench_diagram.plant_alone``), the bound the busiest worker's sum. Beside it, the
same plant times shared evenly over the jobs, and (once, after the rounds) each plant alone in
this one process, shared evenly: a split no set of whole runs can make, on cores that do not
share the machine. The machine's speed drifts within a minute, so ``--rounds`` runs the evaluation and its
bound one after the other that many times, and the verdict is the median round's.

    python benchmarks/bench_experiment.py [--scenarios 5] [--tasks 40] [--jobs 2] [--rounds 3]
        [--no-baseline] [--out out/bench_experiment]
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import shutil
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")

from bench_diagram import arm_commands, plant_alone  # noqa: E402
from cobot_drake.executor import make_executor  # noqa: E402
from cobot_drake.study import run_experiment  # noqa: E402
from cobot_drake.study.conditions import CONDITIONS  # noqa: E402
from cobot_drake.scenario import ScenarioConfig  # noqa: E402


def bound_runs(cfg: ScenarioConfig, out: Path) -> list[tuple[ScenarioConfig, float, tuple]]:
    """(config, simulated s, recorded arm commands) of each diagram run in ``out``: the run's config
    rebuilt from study ``cfg``, its condition and scenario (checked against its summary), and the
    desired states its plant read (recorded on the runner)."""
    runs, order = [], list(CONDITIONS)  # in the order the study submits them: by condition, then scenario
    summaries = [json.loads(f.read_text()) for f in out.glob("**/summary.json")]
    for s in sorted(summaries, key=lambda s: (order.index(s["condition"]), s["scenario"])):
        run_cfg = CONDITIONS[s["condition"]].config(cfg, s["scenario"])
        if (run_cfg.seed, run_cfg.robot) != (s["seed"], s["robot"]):
            raise RuntimeError(f"run {s['condition']}/{s['scenario']} is not the config rebuilt for it")
        runs.append((run_cfg, s["simulated_s"], arm_commands(run_cfg)))
    return runs


def timed_plant(cfg: ScenarioConfig, simulated_s: float, commands) -> tuple[int, float]:
    """(this worker's process id, the wall s of the run's plant alone replaying ``commands``)."""
    return os.getpid(), plant_alone(cfg, simulated_s, commands)


def plant_bound(runs, jobs: int) -> tuple[float, float]:
    """(the busiest worker's plant s, every run's plant s shared evenly over the jobs): each run's
    plant alone, the runs over ``jobs`` worker processes at once, as the evaluation runs them."""
    per_worker = collections.defaultdict(float)
    with make_executor(jobs) as executor:
        for _, (worker, wall) in executor.imap_unordered(timed_plant, runs, progress=False):
            per_worker[worker] += wall
    return max(per_worker.values()), sum(per_worker.values()) / min(jobs, len(runs))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("out/bench_experiment"))
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--scenarios", type=int, default=5)
    p.add_argument("--tasks", type=int, default=40)
    p.add_argument("--no-baseline", action="store_true", help="skip the 10 ms-plant diagram run")
    p.add_argument("--rounds", type=int, default=3, metavar="N",
                   help="rounds of the diagram's evaluation and its plant-alone bound, one after the other (default 3)")
    args = p.parse_args(argv)
    if args.rounds < 1:
        p.error(f"--rounds must be at least 1, got {args.rounds}")
    target = 60.0 if args.scenarios <= 5 else 300.0
    runs = [("diagram", "diagram", ScenarioConfig(tasks=args.tasks)),
            ("runner", "runner", ScenarioConfig(tasks=args.tasks))]
    if not args.no_baseline:
        runs.append(("diagram, 10 ms plant step (baseline)", "diagram", ScenarioConfig(tasks=args.tasks, time_step_s=0.01)))
    print(f"{args.scenarios} scenarios x {args.tasks} tasks x 3 conditions, {args.jobs} jobs\n")
    print("| engine | wall s | runs per minute | Table 1 as the first row's | target |")
    print("|---|---|---|---|---|")
    first = None

    def evaluate(engine, cfg, out):
        """(wall s, Table 1 is the first evaluation's) of one study from scratch in ``out``."""
        nonlocal first
        shutil.rmtree(out, ignore_errors=True)  # time it from scratch
        t0 = time.perf_counter()
        run_experiment(cfg, args.scenarios, out, args.jobs, progress=False, engine=engine)
        wall = time.perf_counter() - t0
        table = json.loads((out / "table1.json").read_text())
        first = table if first is None else first
        return wall, table == first

    rounds = []  # (evaluation s, busiest worker's plant s, evenly shared plant s, Table 1 as the first)
    replays = []  # (config, simulated s, arm commands) of each diagram run, after the first evaluation

    def diagram_round(cfg, out):
        wall, same = evaluate("diagram", cfg, out)
        if not rounds:
            replays.extend(bound_runs(cfg, out))
        rounds.append((wall, *plant_bound(replays, args.jobs), same))  # right after it: the machine drifts
        return wall, same

    for k, (label, engine, cfg) in enumerate(runs):
        out = args.out / f"run{k}"
        wall, same = diagram_round(cfg, out) if k == 0 else evaluate(engine, cfg, out)
        verdict = ("met" if wall <= target else "MISSED") + f" (<= {target:.0f} s)"
        print(f"| {label} | {wall:.0f} | {3 * args.scenarios / (wall / 60):.1f} | {same} | {verdict} |", flush=True)
    for _ in range(args.rounds - 1):
        diagram_round(runs[0][2], args.out / "run0")

    one_process = sum(plant_alone(c, sim, cmd) for c, sim, cmd in replays) / min(args.jobs, len(replays))
    simulated = sum(sim for _, sim, _ in replays)
    print(f"\nthe diagram's evaluation ({simulated:.0f} simulated s) beside its plant alone, {len(rounds)} rounds "
          f"one after the other, each plant alone replaying its run's arm motion, the runs over {args.jobs} worker "
          f"processes at once as the evaluation runs them:\n")
    print("| round | evaluation s | plant alone: busiest worker s | plant alone: evenly shared s "
          "| evaluation / busiest worker | Table 1 as the first |")
    print("|---|---|---|---|---|---|")
    ratios = [wall / busiest for wall, busiest, _, _ in rounds]
    for r, (wall, busiest, even, same) in enumerate(rounds):
        print(f"| {r + 1} | {wall:.1f} | {busiest:.1f} | {even:.1f} | {wall / busiest:.2f}x | {same} |")
    ratio = statistics.median(ratios)
    print(f"\nthe evaluation / its plant-alone bound, the median of {len(ratios)} rounds: {ratio:.2f}x "
          f"({min(ratios):.2f}-{max(ratios):.2f}); target <= 2x: {'met' if ratio <= 2 else 'MISSED'}.\n"
          f"Each plant alone in this one process, shared evenly over {args.jobs} jobs (no split of whole runs "
          f"makes it, and no other process shares the machine): {one_process:.1f} s, the median evaluation "
          f"{statistics.median(w for w, *_ in rounds) / one_process:.2f}x that")
    print(f"outputs in {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
