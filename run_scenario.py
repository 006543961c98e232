#!/usr/bin/env python
"""cobot-drake main entry point.

The collaboration scenario (human simulator, HAR, robot planners, Drake diagram) arrives with
the next issues; until then this runs the planning engine's demo: offline bounds and DESPOT /
POMCP on Tiger and RockSample(4,4), each decision with a 50 ms budget.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from cobot_drake.pomdp import DESPOT, DESPOTConfig, POMCP, POMCPConfig, evaluate, solve
from cobot_drake.pomdp.problems import rock_sample, tiger


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    if args.episodes < 1:
        p.error(f"--episodes must be >= 1, got {args.episodes}")
    print(f"{'problem':18} {'planner':10} {'mean discounted return':>26} {'ms/decision':>12}")
    for model, steps in ((tiger(), 10), (rock_sample(), 30)):
        sol = solve(model, time_limit=10)
        print(f"{model.name:18} {'bounds':10} {f'[{sol.lower_bound:.2f}, {sol.upper_bound:.2f}]':>26}")
        for name, planner in (
            ("DESPOT", DESPOT(model, np.random.default_rng(args.seed), DESPOTConfig(budget_s=0.05))),
            ("POMCP", POMCP(model, np.random.default_rng(args.seed), POMCPConfig(budget_s=0.05))),
        ):
            ev = evaluate(model, planner, args.episodes, steps, np.random.default_rng(args.seed + 1),
                          tail_value=sol.lower)
            print(f"{model.name:18} {name:10} {f'{ev.mean_return:.2f} ± {ev.ci95:.2f}':>26} "
                  f"{ev.ms_per_decision_median:12.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
