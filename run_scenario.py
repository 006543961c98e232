#!/usr/bin/env python
"""cobot-drake main entry point: the collaboration scenario, human alone vs reactive vs proactive.

Until the Drake diagram lands (issue 4) the scenario runs on the pure-Python event runner
(cobot_drake.collab.episode), which the diagram will wrap. Scenario k uses the same seed in
every condition (common random numbers).

    python run_scenario.py [--scenarios 2] [--tasks 20] [--seed 0] [--har {model,oracle}]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.episode import ScenarioRunner
from cobot_drake.collab.har import ActivityRecognizer
from cobot_drake.collab.human import Human, default_human_types, load_reactions, load_schedule
from cobot_drake.collab.metrics import summarize
from cobot_drake.collab.robot_models import load_proactive_model, load_reactive_model, reactive_help_timeout
from cobot_drake.collab.robots import ProactiveRobot, ReactiveRobot, load_timing
from cobot_drake.pomdp import DESPOT, DESPOTConfig

PAPER = {"reactive": (0.73, 13.8, 2.10, 24.77, None, 0.4469), "proactive": (0.87, 1.6, 4.37, 21.40, 0.7926, 0.7137)}


def _fmt(x, pct=False):
    if x is None:
        return "–"
    return f"{100 * x:.1f} %" if pct else f"{x:.2f}"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenarios", type=int, default=2)
    p.add_argument("--tasks", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--har", choices=["model", "oracle"], default="model")
    args = p.parse_args(argv)
    for name in ("scenarios", "tasks"):
        if getattr(args, name) < 1:
            p.error(f"--{name} must be >= 1, got {getattr(args, name)}")
    try:
        types, reactions, schedule, timing = default_human_types(), load_reactions(), load_schedule(), load_timing()
        proactive_model, reactive_model = load_proactive_model(), load_reactive_model()
        help_timeout = reactive_help_timeout()
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    har = ActivityRecognizer(oracle=args.har == "oracle")
    rows = {}
    start = time.perf_counter()
    total = 3 * args.scenarios
    done = 0
    for condition in ("human_alone", "reactive", "proactive"):
        logs = []
        for k in range(args.scenarios):
            ss = np.random.SeedSequence([args.seed, k]).spawn(3)
            human = Human.create(np.random.default_rng(ss[0]), types, reactions, schedule)
            if condition == "reactive":
                robot = ReactiveRobot(reactive_model, help_timeout)
            elif condition == "proactive":
                planner = DESPOT(proactive_model, np.random.default_rng(ss[2]),
                                 DESPOTConfig(scenarios=200, budget_s=None, max_trials=30))
                robot = ProactiveRobot(proactive_model, planner)
            else:
                robot = None
            logs += ScenarioRunner(human, har, timing, np.random.default_rng(ss[1]), robot).run(args.tasks)
            done += 1
            print(f"\r  {done}/{total} scenario runs, {time.perf_counter() - start:.0f} s", end="",
                  file=sys.stderr, flush=True)
        rows[condition] = summarize(logs, condition != "human_alone")
    print(file=sys.stderr)
    n = args.scenarios
    print(f"{n} scenarios x {args.tasks} tasks, seed {args.seed}, HAR {args.har} (paper: 5 x 40)")
    print(f"{'':26} {'human alone':>12} {'reactive':>16} {'proactive':>16}")
    print(f"{'':26} {'':>12} {'ours (paper)':>16} {'ours (paper)':>16}")
    metrics = [("success rate", "success_rate", 0, False), ("warnings / scenario", "warnings", 1, False),
               ("mean reward / task", "mean_reward", 2, False), ("task duration (s)", "mean_task_duration_s", 3, False),
               ("stage-1 accuracy", "stage1_accuracy", 4, True), ("stage-2 accuracy", "stage2_accuracy", 5, True)]
    for label, key, i, pct in metrics:
        cells = []
        for c in ("human_alone", "reactive", "proactive"):
            v = getattr(rows[c], key)
            if key == "warnings":
                v = v / n
            cell = _fmt(v, pct)
            if c in PAPER:
                cell += f" ({_fmt(PAPER[c][i], pct)})"
            cells.append(cell)
        print(f"{label:26} {cells[0]:>12} {cells[1]:>16} {cells[2]:>16}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
