"""The local process pool against a Dask LocalCluster: start-up, a small experiment, memory.

    python benchmarks/bench_executors.py [--jobs 2] [--scenarios 4] [--tasks 10]

Why the pool is the default for --jobs: it starts faster, holds less memory a worker and opens no
ports; both write byte-identical files (checked here too).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")

from cobot_drake.executor import make_executor  # noqa: E402
from cobot_drake.study import run_experiment  # noqa: E402
from cobot_drake.scenario import ScenarioConfig  # noqa: E402


def _noop():
    return os.getpid()


def _memory_mib(pids) -> tuple[float, float]:
    """(resident, proportional) MiB of processes ``pids`` together: the resident set counts the
    pages a forked worker shares with its fork server in full, the proportional set its share."""
    rss = pss = 0
    for pid in pids:
        try:
            with open(f"/proc/{pid}/smaps_rollup") as f:
                for line in f:
                    name, _, value = line.partition(":")
                    if name == "Rss":
                        rss += int(value.split()[0])
                    elif name == "Pss":
                        pss += int(value.split()[0])
        except OSError:
            pass
    return rss / 1024, pss / 1024


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--scenarios", type=int, default=4)
    p.add_argument("--tasks", type=int, default=10)
    args = p.parse_args(argv)
    print(f"| executor | start-up and {4 * args.jobs} empty calls, s | workers' resident MiB | workers' proportional "
          f"MiB | experiment {args.scenarios} x {args.tasks} x 3 (runner) s |")
    print("|---|---|---|---|---|")
    files = {}
    for label, cluster in (("local process pool (--jobs)", None), ("Dask LocalCluster (--cluster local:N)",
                                                                   f"local:{args.jobs}")):
        t0 = time.perf_counter()
        with make_executor(args.jobs, cluster) as ex:
            pids = {pid for _, pid in ex.imap_unordered(_noop, [()] * (4 * args.jobs), progress=False)}
            start = time.perf_counter() - t0
            rss, pss = _memory_mib(pids)
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            run_experiment(ScenarioConfig(tasks=args.tasks), args.scenarios, Path(tmp), args.jobs, progress=False,
                           engine="runner", cluster=cluster)
            run = time.perf_counter() - t0
            files[label] = {str(q.relative_to(tmp)): q.read_bytes() for q in sorted(Path(tmp).rglob("*"))
                            if q.is_file() and q.name != ".lock"}
        print(f"| {label} | {start:.1f} | {rss:.0f} ({len(pids)} processes) | {pss:.0f} | {run:.1f} |")
    a, b = files.values()
    print(f"files identical: {a == b} ({len(a)} files)")
    return 0 if a == b else 1


if __name__ == "__main__":
    sys.exit(main())
