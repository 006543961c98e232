"""What fewer warnings would cost: our proactive robot with a warning priced above the task's.

    python benchmarks/bench_warning_price.py --reactions paper [--prices 3,4,5,6,9] [--scenarios 30]

A diagnostic, not a design: the robot keeps the task's rewards (``models/robot_rewards.yaml``,
a warning -3). Here only the robot's price of a warning (its WarningReceived rows) is raised, in a
models folder of its own, and the proactive robot runs at each price on the same seeds as the
reactive robot with the task's rewards, on the plant-free runner. Each row shows the one-step
break-even of a last-chance take-over, P(she accepts) > -R(warning) / (R(success) - R(warning) -
R(fall)): waiting loses the product, a refused take-over loses it and draws the warning. The table
says whether any price gives both more success than the reactive robot and at most a third of its
warnings; OUT/frontier.png draws it (success against warnings, the goal's corner shaded) and
OUT/frontier.json holds its rows. Each study goes to OUT/price_C (or OUT/reactive) and resumes
what is there, claimed as the command line's studies are: runs from other settings are refused,
and runs from a changed model file or code too, unless --redo-changed redoes them.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from cobot_drake.cli_args import check_counts  # noqa: E402
from cobot_drake.collab.metrics import METRICS  # noqa: E402
from cobot_drake.pomdp.usage import UsageError  # noqa: E402
from cobot_drake.scenario import ScenarioConfig  # noqa: E402
from cobot_drake.stats import paired_permutation_p  # noqa: E402
from cobot_drake.study import read_per_task, run_experiment, write_atomic  # noqa: E402
from cobot_drake.study.figures import pyplot  # noqa: E402
from cobot_drake.study.folders import save_figure  # noqa: E402
from cobot_drake.study.report import human_name, per_scenario  # noqa: E402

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


def success_by_scenario(study: Path, condition: str, tasks: int) -> list[float]:
    """Per scenario, in order, the share of ``condition``'s tasks that succeeded in ``study``."""
    return per_scenario(read_per_task(study / "per_task.csv"), condition, METRICS["success_rate"].task_column, 1, tasks)


def run_study(cfg: ScenarioConfig, condition: str, folder: Path, args) -> dict:
    """One condition's row of Table 1 on the runner (its folder resumed only for runs of these
    settings and inputs; ``--redo-changed`` redoes those of changed inputs)."""
    return run_experiment(cfg, args.scenarios, folder, args.jobs, conditions=(condition,), engine="runner",
                          redo_changed=args.redo_changed)[condition]


def prices_arg(text: str) -> list[float]:
    try:
        prices = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers separated by commas (value: {text!r})") from None
    if not prices or any(not 0 < p < 1e3 for p in prices):
        raise argparse.ArgumentTypeError(f"each price must be in (0, 1000) (value: {text!r})")
    return sorted(set(prices))  # each once, in order along the figure's line


def draw(rows: list[dict], reactive: dict, task: float, title: str, path: Path) -> None:
    """Success against warnings per scenario at each price, beside the reactive robot, with the
    corner that meets both goals (more success, at most a third of its warnings) shaded."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    cap, floor = reactive["warnings"] / 3, 100 * reactive["success"]
    top = max([100 * r["success"] for r in rows] + [floor]) + 4
    ax.fill_between([0, cap], floor, top, color="tab:green", alpha=0.15, lw=0,
                    label="both goals: more success than reactive, at most a third of its warnings")
    ax.plot([r["warnings"] for r in rows], [100 * r["success"] for r in rows], "o-", color="tab:blue",
            label=f"our proactive robot, by its price of a warning (the task's: {task:g})")
    for r in rows:
        ax.annotate(f"{r['price']:g}", (r["warnings"], 100 * r["success"]), textcoords="offset points",
                    xytext=(5, 4), fontsize=8, color="tab:blue")
    ax.plot([reactive["warnings"]], [floor], "s", color="tab:orange", label="reactive robot (the task's rewards)")
    ax.set_xlim(0, max([r["warnings"] for r in rows] + [reactive["warnings"]]) * 1.08)
    ax.set_ylim(min([100 * r["success"] for r in rows] + [floor]) - 4, top)
    ax.set_xlabel("warnings per scenario")
    ax.set_ylabel("success, % of tasks")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    save_figure(fig, path, dpi=120)
    plt.close(fig)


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
    p.add_argument("--redo-changed", action="store_true",
                   help="redo the runs in OUT made before a model file or the code changed (else refused)")
    args = p.parse_args()
    try:
        check_counts(args, p.prog)
    except UsageError as e:
        print(e, file=sys.stderr)
        return 2
    out = args.out or REPO / "out" / f"warning_price_{args.reactions}"
    base = ScenarioConfig(tasks=args.tasks, seed=args.first_seed, reactions=args.reactions)
    try:
        reactive = run_study(base, "reactive", out / "reactive", args)
        rows = []
        for price in args.prices:
            study = out / f"price_{price:g}"
            models = priced_models(price, study / "models")
            rows.append((price, run_study(dataclasses.replace(base, models_dir=str(models)), "proactive", study, args),
                         study))
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\ninterrupted: the finished runs are kept in {out}; the same command resumes them", file=sys.stderr)
        return 130
    cap, task = reactive["warnings_per_scenario"] / 3, task_price()
    theirs = success_by_scenario(out / "reactive", "reactive", args.tasks)
    print(f"\n{args.scenarios} scenarios x {args.tasks} tasks from seed {args.first_seed}, "
          f"reactions {args.reactions}, runner engine")
    print(f"reactive robot (the task's rewards): {100 * reactive['success_rate']:.1f} %, "
          f"{reactive['warnings_per_scenario']:.2f} warnings; the goal: more success, at most {cap:.2f} warnings\n")
    print("| warning price | break-even P(accept) | success | warnings | minus reactive (p) | both goals |")
    print("|---|---|---|---|---|---|")
    table = []
    for price, row, study in rows:
        diffs = [x - y for x, y in zip(success_by_scenario(study, "proactive", args.tasks), theirs)]
        gain, p_value = 100 * sum(diffs) / len(diffs), paired_permutation_p(diffs)
        both = row["success_rate"] > reactive["success_rate"] and row["warnings_per_scenario"] <= cap
        table.append({"price": price, "break_even": break_even(price), "success": row["success_rate"],
                      "warnings": row["warnings_per_scenario"], "minus_reactive_points": gain, "p": p_value,
                      "both_goals": both})
        print(f"| {price:g}{' (the task)' if price == task else ''} | {table[-1]['break_even']:.2f} | "
              f"{100 * row['success_rate']:.1f} % | {row['warnings_per_scenario']:.2f} | "
              f"{gain:+.1f} ({p_value:.3g}) | {'yes' if both else 'no'} |")
    summary = {"reactions": args.reactions, "scenarios": args.scenarios, "tasks": args.tasks,
               "first_seed": args.first_seed, "task_price": task,
               "reactive": {"success": reactive["success_rate"], "warnings": reactive["warnings_per_scenario"]},
               "prices": table}
    write_atomic(out / "frontier.json", json.dumps(summary, indent=2) + "\n")
    draw(table, summary["reactive"], task, f"{human_name(args.reactions)}: {args.scenarios} scenarios x {args.tasks} "
         f"tasks from seed {args.first_seed}", out / "frontier.png")
    print(f"\n{out / 'frontier.png'}, {out / 'frontier.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
