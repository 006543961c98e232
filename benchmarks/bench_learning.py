"""Learning her answers keeps each decision within its planning budget.

    python benchmarks/bench_learning.py [--budget-ms 100] [--tasks 40] [--reactions paper]

Runs one scenario of the timed proactive robot on the plant-free runner with a wall-clock DESPOT
budget, learning on and off, and prints per decision the planner's time against the budget, and
per task the time the robot spends between tasks rebuilding its model and planner from what it
learned (outside any decision).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from cobot_drake.collab import robots  # noqa: E402
from cobot_drake.cell import scenario_runner  # noqa: E402
from cobot_drake.scenario import PlannerConfig, ScenarioConfig  # noqa: E402


def timed(learning: str, args) -> tuple[np.ndarray, np.ndarray]:
    decide, reset = robots.ProactiveRobot.decide, robots.ProactiveRobot.reset
    decisions, resets = [], []

    def timed_decide(self):
        t0 = time.perf_counter()
        out = decide(self)
        decisions.append(time.perf_counter() - t0)
        return out

    def timed_reset(self):
        t0 = time.perf_counter()
        reset(self)
        resets.append(time.perf_counter() - t0)

    robots.ProactiveRobot.decide, robots.ProactiveRobot.reset = timed_decide, timed_reset
    try:
        planner = PlannerConfig("despot", (("scenarios", 200), ("budget_ms", args.budget_ms)))
        scenario_runner(ScenarioConfig(tasks=args.tasks, seed=args.seed, reactions=args.reactions,
                                                  planner=planner, learning=learning)).run()
    finally:
        robots.ProactiveRobot.decide, robots.ProactiveRobot.reset = decide, reset
    return np.array(decisions), np.array(resets[1:])  # the first reset is the robot's construction


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--budget-ms", type=float, default=100.0)
    p.add_argument("--tasks", type=int, default=40)
    p.add_argument("--seed", type=int, default=2000)
    p.add_argument("--reactions", default="paper")
    args = p.parse_args()
    budget = args.budget_ms / 1e3
    print(f"DESPOT budget {args.budget_ms:g} ms a decision, {args.tasks} tasks, seed {args.seed}, "
          f"reactions {args.reactions}")
    print("| learning | decisions | decision median / max (ms) | over budget | rebuild between tasks median / max (ms) |")
    print("|---|---|---|---|---|")
    for learning in ("off", "on"):
        d, r = timed(learning, args)
        print(f"| {learning} | {len(d)} | {1e3 * np.median(d):.1f} / {1e3 * d.max():.1f} | "
              f"{int((d > budget * 1.05).sum())} | {1e3 * np.median(r):.2f} / {1e3 * r.max():.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
