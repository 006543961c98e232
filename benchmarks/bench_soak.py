"""Soak: 1,000 tasks in one Drake diagram, resident memory and wall time per 100 tasks.

Targets: after the first 100 tasks, resident memory grows by less than 10 % and the
time per task stays flat: the least-squares trend of the CPU time per simulated task second over
blocks 2..N changes it by less than 10 % from the first of them to the last (per simulated second,
so that a block of shorter tasks is not mistaken for a faster engine; CPU time, so that another
process on the cores does not look like a slower engine). Wall time, the planner's decisions and
the machine's speed are shown beside it. A (virtual) machine's speed drifts by tens of per cent over
minutes here (measured: a profile of 200 simulated seconds at task 20 and at task 380 made the same
2.9 million calls in the same Python time, while such chunks took 5.5 to 8.8 CPU seconds), so a
fixed small workload is timed every 10 tasks and each block's CPU time is also given at block 1's
machine speed; the target is judged on that.

The shipped schedule ends its bands at task 200 (a shift is 40 tasks); past it every human would
be the default type with no failed grasps, a different world. So the soak runs on a copy of the
models whose last band of each type (and of the grasp failures) is stretched to the last task:
tasks 201..N see the late-shift world of tasks 32..200.

    python benchmarks/bench_soak.py [--tasks 1000] [--robot proactive] [--seed 0] [--block 100]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")

from cobot_drake.collab.config import shipped_models_dir  # noqa: E402
from cobot_drake.scenario import ScenarioConfig  # noqa: E402
from cobot_drake.station import build_station  # noqa: E402


def rss_mib() -> float:
    """This process's resident set size now (not its peak), from /proc."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2 ** 20


def machine_speed_s() -> float:
    """CPU seconds of a fixed small workload (Python and numpy, about 20 ms): sampled through the
    run, it shows how fast this (virtual) machine is running at that moment, so that the host's
    drift is not taken for the engine's."""
    t0 = time.process_time()
    x = 0
    for i in range(60_000):
        x += i * i % 7
    a = np.arange(40_000, dtype=float)
    for _ in range(20):
        a = np.sqrt(a * a + 1.0)
    return time.process_time() - t0


def stretched_models(tasks: int, into: Path) -> Path:
    """A copy of the shipped models whose bands ending at the schedule's last task reach ``tasks``."""
    dst = into / "models"
    shutil.copytree(shipped_models_dir(), dst)
    text = (dst / "schedule.yaml").read_text()
    last = max(int(m) for m in re.findall(r"tasks: \[\d+, (\d+)\]", text))
    (dst / "schedule.yaml").write_text(text.replace(f", {last}]", f", {max(tasks, last)}]"))
    return dst


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tasks", type=int, default=1000)
    p.add_argument("--robot", default="proactive", choices=["proactive", "reactive", "none"])
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--block", type=int, default=100)
    args = p.parse_args(argv)
    if args.tasks < 2 * args.block:
        p.error("--tasks must be at least two blocks")
    with tempfile.TemporaryDirectory() as tmp:
        cfg = ScenarioConfig(robot=args.robot, tasks=args.tasks, seed=args.seed,
                             models_dir=str(stretched_models(args.tasks, Path(tmp))))
        marks = []  # (tasks done, wall s, simulated task seconds so far, RSS MiB, CPU s, decisions so far,
        #           mean machine-speed sample of the block)
        simulated, decisions, speed = [0.0], [0], []
        start, cpu0 = time.perf_counter(), time.process_time()

        def on_task(t):
            simulated[0] += t.duration_s
            decisions[0] += len(t.decisions)
            if t.index % 10 == 0:  # its own CPU time is taken out of the block's below
                speed.append(machine_speed_s())
            if t.index % args.block == 0:
                marks.append((t.index, time.perf_counter() - start, simulated[0], rss_mib(),
                              time.process_time() - cpu0 - sum(speed), decisions[0],
                              float(np.mean(speed[-(args.block // 10):]))))
                print(f"  {t.index:5d} tasks  {marks[-1][1]:7.1f} s wall  RSS {marks[-1][3]:6.0f} MiB",
                      file=sys.stderr, flush=True)

        station = build_station(cfg, on_task=on_task)
        print(f"built in {time.perf_counter() - start:.1f} s, RSS {rss_mib():.0f} MiB", file=sys.stderr)
        logs = station.run()
    assert len(logs) == args.tasks
    print(f"soak: robot {args.robot}, {args.tasks} tasks, seed {args.seed}, one diagram")
    print("| tasks | wall s | CPU s | wall s per task | CPU ms per task second | decisions | machine speed "
          "| the same at block 1's speed | RSS MiB |")
    print("|---|---|---|---|---|---|---|---|---|")
    prev = (0, 0.0, 0.0, 0.0, 0.0, 0, 0.0)
    rows = []
    for n, wall, sim, rss, cpu, dec, sp in marks:
        dt, ds, dc, dd = wall - prev[1], sim - prev[2], cpu - prev[4], dec - prev[5]
        factor = sp / marks[0][6]  # > 1: the machine ran slower than in block 1
        rows.append((dt / (n - prev[0]), 1e3 * dc / ds, rss, 1e3 * dc / ds / factor))
        print(f"| {prev[0] + 1}–{n} | {dt:.1f} | {dc:.1f} | {dt / (n - prev[0]):.3f} | {1e3 * dc / ds:.1f} | {dd} | "
              f"{1 / factor:.2f} | {1e3 * dc / ds / factor:.1f} | {rss:.0f} |")
        prev = (n, wall, sim, rss, cpu, dec, sp)
    growth = marks[-1][3] / marks[0][3] - 1
    raw = np.array([r[1] for r in rows[1:]])
    later = np.array([r[3] for r in rows[1:]])
    slope, intercept = np.polyfit(np.arange(len(later)), later, 1)
    trend = slope * (len(later) - 1) / intercept  # fitted change from block 2 to the last, relative
    print(f"memory growth after the first {args.block} tasks: {100 * growth:+.1f} % (target < 10 %: "
          f"{'met' if growth < 0.10 else 'MISSED'})")
    raw_slope, raw_intercept = np.polyfit(np.arange(len(raw)), raw, 1)
    print(f"CPU time per simulated task second at block 1's machine speed, blocks 2..{len(rows)}: trend "
          f"{100 * trend:+.1f} % from the first to the last (target within 10 %: "
          f"{'met' if abs(trend) < 0.10 else 'MISSED'}); spread {later.min():.1f}-{later.max():.1f} ms "
          f"(as measured: trend {100 * raw_slope * (len(raw) - 1) / raw_intercept:+.1f} %, "
          f"{raw.min():.1f}-{raw.max():.1f} ms)")
    print(f"total {marks[-1][1]:.0f} s wall for {marks[-1][2]:.0f} simulated s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
