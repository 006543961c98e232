"""What fewer warnings would cost: our proactive robot with a warning priced above the task's.

    python benchmarks/bench_warning_price.py --reactions paper [--prices 3,4,5,6,9] [--scenarios 30]

A diagnostic, not a design: the robot keeps the task's rewards (``models/robot_rewards.yaml``,
a warning -3). Here only the robot's price of a warning (its WarningReceived rows) is raised, in a
models folder of its own, and the proactive robot runs at each price on the same seeds as the
reactive robot with the task's rewards, on the plant-free runner. Each row shows the one-step
break-even of a last-chance take-over, P(she accepts) > -R(warning) / (R(success) - R(warning) -
R(fall)): waiting loses the product, a refused take-over loses it and draws the warning. The table
says whether any price gives both more success than the reactive robot and at most a third of its
warnings. Each study goes to OUT/price_C (or OUT/reactive) and resumes what is there.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import sys
from collections import defaultdict
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from cobot_drake.scenario import ScenarioConfig  # noqa: E402
from cobot_drake.stats import paired_permutation_p  # noqa: E402
from cobot_drake.study import run_experiment  # noqa: E402

REWARDS = REPO / "models" / "robot_rewards.yaml"


def priced_models(price: float, folder: Path) -> Path:
    """A models folder whose reward table is the task's with every warning row at ``-price``."""
    table = yaml.safe_load(REWARDS.read_text())
    for action, (_, why) in table["rewards"]["WarningReceived"].items():
        table["rewards"]["WarningReceived"][action] = [-float(price), f"priced for this diagnostic; the task's: {why}"]
    folder.mkdir(parents=True, exist_ok=True)
    (folder / REWARDS.name).write_text(yaml.safe_dump(table, sort_keys=False))
    return folder


def task_price() -> float:
    """The task's price of a warning drawn by a take-over."""
    return -yaml.safe_load(REWARDS.read_text())["rewards"]["WarningReceived"]["grasp"][0]


def break_even(price: float) -> float:
    """P(accept) above which a take-over at the last chance beats waiting, one step ahead."""
    r = yaml.safe_load(REWARDS.read_text())["rewards"]
    success, fall = r["GlobalSuccess"]["grasp"][0], r["GlobalFail"]["grasp"][0]
    return price / (success + price - fall)


def success_by_scenario(study: Path, condition: str) -> dict[int, float]:
    tasks = defaultdict(list)
    with open(study / "per_task.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["condition"] == condition:
                tasks[int(row["scenario"])].append(int(row["success"]))
    return {k: sum(v) / len(v) for k, v in tasks.items()}


def prices_arg(text: str) -> list[float]:
    try:
        prices = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers separated by commas (value: {text!r})") from None
    if not prices or any(not 0 < p < 1e3 for p in prices):
        raise argparse.ArgumentTypeError(f"each price must be in (0, 1000) (value: {text!r})")
    return prices


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--reactions", required=True, help="the simulated human's reactions: logged or paper")
    p.add_argument("--prices", type=prices_arg, default=prices_arg("3,4,5,6,9"),
                   help="the robot's prices of a warning, comma-separated (3 is the task's)")
    p.add_argument("--scenarios", type=int, default=30)
    p.add_argument("--tasks", type=int, default=40)
    p.add_argument("--first-seed", type=int, default=2000)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", type=Path, default=None, help="default: out/warning_price_REACTIONS")
    args = p.parse_args()
    out = args.out or REPO / "out" / f"warning_price_{args.reactions}"
    base = ScenarioConfig(tasks=args.tasks, seed=args.first_seed, reactions=args.reactions)
    try:
        reactive = run_experiment(base, args.scenarios, out / "reactive", args.jobs, conditions=("reactive",),
                                  engine="runner")["reactive"]
        rows = []
        for price in args.prices:
            models = priced_models(price, out / f"price_{price:g}" / "models")
            study = out / f"price_{price:g}"
            row = run_experiment(dataclasses.replace(base, models_dir=str(models)), args.scenarios, study,
                                 args.jobs, conditions=("proactive",), engine="runner")["proactive"]
            rows.append((price, row, study))
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    cap = reactive["warnings_per_scenario"] / 3
    theirs = success_by_scenario(out / "reactive", "reactive")
    print(f"\n{args.scenarios} scenarios x {args.tasks} tasks from seed {args.first_seed}, "
          f"reactions {args.reactions}, runner engine")
    print(f"reactive robot (the task's rewards): {100 * reactive['success_rate']:.1f} %, "
          f"{reactive['warnings_per_scenario']:.2f} warnings; the goal: more success, at most {cap:.2f} warnings\n")
    print("| warning price | break-even P(accept) | success | warnings | minus reactive (p) | both goals |")
    print("|---|---|---|---|---|---|")
    for price, row, study in rows:
        ours = success_by_scenario(study, "proactive")
        diffs = [ours[k] - theirs[k] for k in sorted(ours)]
        gain = 100 * sum(diffs) / len(diffs)
        both = row["success_rate"] > reactive["success_rate"] and row["warnings_per_scenario"] <= cap
        print(f"| {price:g}{' (the task)' if price == task_price() else ''} | {break_even(price):.2f} | "
              f"{100 * row['success_rate']:.1f} % | {row['warnings_per_scenario']:.2f} | "
              f"{gain:+.1f} ({paired_permutation_p(diffs):.3g}) | {'yes' if both else 'no'} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
