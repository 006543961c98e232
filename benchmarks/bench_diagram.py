"""Real-time factor and peak memory of a full scenario on the Drake diagram (plant in the loop).

Target (issue 4): a 40-task proactive scenario at default settings runs >= 30x faster than real
time on this machine, under 2 GiB.

    python benchmarks/bench_diagram.py [--tasks 40] [--robot proactive] [--seed 0]
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")

from cobot_drake.scenario import ScenarioConfig  # noqa: E402
from cobot_drake.station import build_station  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tasks", type=int, default=40)
    p.add_argument("--robot", default="proactive", choices=["proactive", "reactive", "none"])
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    station = build_station(ScenarioConfig(robot=args.robot, tasks=args.tasks, seed=args.seed))
    build = time.perf_counter() - t0
    t0 = time.perf_counter()
    logs = station.run()
    wall = time.perf_counter() - t0
    sim_time = station.simulated_s
    assert len(logs) == args.tasks
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"robot {args.robot}, {args.tasks} tasks, seed {args.seed}: build {build:.1f} s, "
          f"simulated {sim_time:.0f} s in {wall:.1f} s wall = {sim_time / wall:.1f}x real time; "
          f"peak memory {peak:.0f} MiB")
    print(f"target >= 30x real time: {'met' if sim_time / wall >= 30 else 'MISSED'}; "
          f"< 2 GiB: {'met' if peak < 2048 else 'MISSED'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
