"""The first use's wait on compilation, with and without the compile at install time, in one run.

    python benchmarks/bench_first_use.py [--baseline-src DIR]

Each command runs twice in fresh processes on one numba cache folder (``NUMBA_CACHE_DIR``): the
first run is a user's first use, the second one finds every kernel cached, so their difference is
the first use's wait on compilation. Two cache folders:

- empty: what a user gets without the install step's compile (a wheel built on another machine,
  or a cleared cache); the first use compiles (the policy file goes to the scratch folder);
- installed: ``python -m cobot_drake.pomdp.compiled`` ran first, as ``make`` and ``setup.py`` run it
  at install time (its own time is printed as the install's cost).

The commands: ``pomdp solve`` of Tiger for 1 s, and an ``experiment`` of 2 scenarios × 5 tasks on
the runner with the proactive and the reactive robot. With ``--baseline-src DIR`` (a checkout of an
earlier commit, e.g. ``git worktree add /tmp/base ffa3fdc``) the empty-cache runs are repeated on
its sources, as the baseline of the same run.

Targets: the first use waits <= 10 s on compilation, and at most a fifth of the baseline's wait.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def commands(src: Path, tmp: Path) -> dict[str, list[str]]:
    """The two first uses, as a user types them, run from ``src``."""
    tiger = tmp / "tiger.pomdpx"
    if not tiger.exists():
        sys.path.insert(0, str(REPO))
        from cobot_drake.pomdp import write_pomdpx
        from cobot_drake.pomdp.problems import tiger as make_tiger
        write_pomdpx(make_tiger(), tiger)
    return {
        "pomdp solve, Tiger, 1 s": [sys.executable, "-m", "cobot_drake.pomdp", "solve", str(tiger), "--time-limit", "1"],
        "experiment, 2 × 5 tasks, runner": [sys.executable, str(src / "run_scenario.py"), "experiment",
                                            "--scenarios", "2", "--tasks", "5", "--engine", "runner",
                                            "--conditions", "proactive,reactive", "--out", str(tmp / "exp")],
    }


def timed(cmd: list[str], src: Path, cache: Path) -> float:
    """Wall seconds of one run in a fresh process on ``cache``, writing into a fresh folder (a
    study resumes from its folder, which would skip its work); a failed run stops the benchmark."""
    if "--out" in cmd:
        fresh = tempfile.mkdtemp(dir=cache.parent)
        cmd = [*cmd[:cmd.index("--out") + 1], fresh, *cmd[cmd.index("--out") + 2:]]
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(src))
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=cache.parent, env=env, capture_output=True, text=True)
    took = time.perf_counter() - t0
    if done.returncode != 0:
        raise SystemExit(f"failed ({done.returncode}): {' '.join(cmd)}\n{done.stderr[-800:]}")
    return took


def first_and_again(cmd, src, cache) -> tuple[float, float]:
    first = timed(cmd, src, cache)
    return first, timed(cmd, src, cache)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--baseline-src", type=Path, help="a checkout of the baseline commit, run on an empty cache")
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        installed = tmp / "cache_installed"
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "cobot_drake.pomdp.compiled"], cwd=REPO, check=True, capture_output=True,
                       env=dict(os.environ, NUMBA_CACHE_DIR=str(installed), PYTHONPATH=str(REPO)))
        print(f"the install step's compile (python -m cobot_drake.pomdp.compiled): {time.perf_counter() - t0:.1f} s\n")
        print("| first use | cache | first run s | again s | wait on compilation s | targets |")
        print("|---|---|---|---|---|---|")
        for name, cmd in commands(REPO, tmp).items():
            waits = {}
            runs = [("empty", REPO, tmp / f"cache_empty_{len(name)}"), ("installed", REPO, installed)]
            if args.baseline_src:
                runs.insert(0, ("baseline, empty", args.baseline_src.resolve(), tmp / f"cache_base_{len(name)}"))
            for label, src, cache in runs:
                base_cmd = commands(src, tmp)[name] if src != REPO else cmd
                first, again = first_and_again(base_cmd, src, cache)
                waits[label] = max(0.0, first - again)
                verdict = ""
                if label == "installed":
                    ref = waits.get("baseline, empty", waits["empty"])
                    ok = waits[label] <= 10.0 and waits[label] <= ref / 5
                    verdict = (f"{'met' if ok else 'missed'} (<= 10 s; {waits[label] / max(ref, 1e-9):.2f} of the "
                               f"{'baseline' if 'baseline, empty' in waits else 'empty cache'}'s wait, <= 0.20)")
                print(f"| {name} | {label} | {first:.1f} | {again:.1f} | {waits[label]:.1f} | {verdict} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
