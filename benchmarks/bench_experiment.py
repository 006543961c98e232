"""Wall time of the paper's full evaluation: 5 scenarios x 40 tasks x 3 conditions, every run a
full Drake diagram with the plant in the loop, in parallel workers.

Target (issue 5): <= 5 minutes wall on this 2-core machine.

    python benchmarks/bench_experiment.py [--out out/bench_experiment] [--jobs 2] [--scenarios 5] [--tasks 40]
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import time
from pathlib import Path

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")

from cobot_drake.experiment import run_experiment  # noqa: E402
from cobot_drake.scenario import ScenarioConfig  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("out/bench_experiment"))
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--scenarios", type=int, default=5)
    p.add_argument("--tasks", type=int, default=40)
    args = p.parse_args(argv)
    shutil.rmtree(args.out, ignore_errors=True)  # time it from scratch
    t0 = time.perf_counter()
    run_experiment(ScenarioConfig(tasks=args.tasks), args.scenarios, args.out, args.jobs)
    wall = time.perf_counter() - t0
    runs = 3 * args.scenarios
    print(f"{args.scenarios} scenarios x {args.tasks} tasks x 3 conditions = {runs} diagram runs, {args.jobs} jobs: "
          f"{wall:.0f} s wall, {runs / (wall / 60):.1f} scenario runs per minute "
          f"(target <= 300 s: {'met' if wall <= 300 else 'MISSED'}); outputs in {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
