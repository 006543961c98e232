"""``cobot-drake experiment``, ``ablation`` and ``calibrate``, and the main job (no command)."""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from pathlib import Path

from cobot_drake.pomdp.usage import Parser, UsageError

from .cli_args import (ABLATION_FIELDS, EXPERIMENT_FIELDS, PROG, add_arguments, add_executor_arguments,
                       add_redo_argument, add_seed_argument, add_size_arguments, check_counts, folder_refusals,
                       parse_floats, scenario_config)


def _add_engine_argument(p) -> None:
    from cobot_drake.study import ENGINES
    p.add_argument("--engine", choices=ENGINES, default="diagram",
                   help="the Drake diagram (default) or the plant-free runner: the same task logs, faster")


def _experiment_parser():
    from cobot_drake.study import CONDITIONS, DEFAULT_CONDITIONS
    p = Parser(prog=f"{PROG} experiment", description="Table 1 and Figures 6-7 of the paper")
    add_size_arguments(p, scenarios=5, tasks=40, out="out/experiment")
    add_seed_argument(p)
    add_executor_arguments(p)
    p.add_argument("--scenario", type=Path, metavar="FILE.yaml", help="scenario YAML with the shared settings "
                   "(flags override it)")
    add_redo_argument(p)
    p.add_argument("--conditions", default=",".join(DEFAULT_CONDITIONS),
                   help=f"comma-separated conditions, of: {', '.join(CONDITIONS)} (default: "
                        f"{','.join(DEFAULT_CONDITIONS)})")
    p.add_argument("--offline-robot", action="store_true",
                   help="add the proactive robot acting on its offline policy (the proactive_offline condition)")
    _add_engine_argument(p)
    add_arguments(p, EXPERIMENT_FIELDS)
    return p


def _ablation_parser():
    from cobot_drake.study import ABLATION_AXES
    p = Parser(prog=f"{PROG} ablation", description="one-factor-at-a-time ablations, one tidy CSV")
    add_size_arguments(p, scenarios=3, tasks=20, out="out/ablation")
    add_seed_argument(p)
    add_executor_arguments(p)
    add_redo_argument(p)
    p.add_argument("--scenario", type=Path, metavar="FILE.yaml", help="scenario YAML with the shared settings "
                   "(flags override it)")
    _add_engine_argument(p)
    add_arguments(p, ABLATION_FIELDS)
    from cobot_drake.study import DEFAULT_CONDITIONS
    p.add_argument("--conditions", default=",".join(DEFAULT_CONDITIONS), metavar="C,C,...",
                   help=f"the conditions; each axis varies those whose robot it touches (default: "
                        f"{','.join(DEFAULT_CONDITIONS)})")
    for axis in ABLATION_AXES.values():
        default = ",".join(f"{v:g}" for v in axis.values)
        robots = ", ".join("the human alone" if r == "none" else r for r in axis.robots)
        p.add_argument(axis.cli, dest=axis.name, default=default, metavar="V,V,...",
                       help=f"values of {axis.name}, comma-separated, '' for none (for: {robots}; "
                            f"default: {default})")
    return p


def ablation(argv) -> int:
    from cobot_drake.study import ABLATION_AXES, CONDITIONS, check_worlds, conditions_from, run_ablation
    prog = f"{PROG} ablation"
    args = _ablation_parser().parse_args(argv)
    check_counts(args, prog)
    base = dataclasses.replace(scenario_config(args, prog, ABLATION_FIELDS), tasks=args.tasks, seed=args.first_seed)
    try:
        conditions = conditions_from([c.strip() for c in args.conditions.split(",") if c.strip()])
        for c in conditions:
            CONDITIONS[c].config(base, 0)
    except ValueError as exc:
        raise UsageError(f"{prog}: argument --conditions: {exc}") from None
    axes = {}
    for name, axis in ABLATION_AXES.items():
        values = parse_floats(getattr(args, name), name)
        try:
            axis.check(values)
        except ValueError as exc:
            raise UsageError(f"{prog}: {exc}") from None
        if values:
            axes[name] = values
    check_worlds(CONDITIONS[c].config(ABLATION_AXES[name].apply(base, v), 0)
                 for name, values in axes.items() for v in values for c in conditions)
    with folder_refusals(prog):
        csv_path = run_ablation(base, axes, args.scenarios, args.out, args.jobs, cluster=args.cluster,
                                conditions=conditions, engine=args.engine, redo_changed=args.redo_changed)
    print(f"ablation written to {csv_path} with a plot per axis in {args.out}/")
    return 0


# the main job: the authors' experiment in small, on seeds of its own (the studies use 2000 on)
MAIN_JOB = {"scenarios": 8, "tasks": 40, "first_seed": 1000, "reactions": "logged", "out": "out/main",
            "conditions": ("proactive", "reactive", "human_alone", "authors_proactive")}


def main_job() -> int:
    """The authors' experiment in small under the logged human, printed as a brief table with a
    sentence on what it shows; the full Table 1 and the report go to ``out/main``."""
    from cobot_drake.study import AUTHORS_PROACTIVE_MODEL
    job = MAIN_JOB
    conditions = [c for c in job["conditions"] if c != "authors_proactive" or AUTHORS_PROACTIVE_MODEL.is_file()]
    if len(conditions) < len(job["conditions"]):
        print(f"note: the authors' proactive model is not here, so its column is left out:\n  {AUTHORS_PROACTIVE_MODEL}",
              file=sys.stderr)
    argv = ["--scenarios", str(job["scenarios"]), "--tasks", str(job["tasks"]), "--first-seed", str(job["first_seed"]),
            "--reactions", job["reactions"], "--engine", "runner", "--conditions", ",".join(conditions),
            "--out", job["out"], "--redo-changed"]
    return experiment(argv, brief=True)


def experiment(argv, brief: bool = False) -> int:
    from cobot_drake.study import CONDITIONS, check_worlds, conditions_from, run_experiment
    prog = f"{PROG} experiment"
    args = _experiment_parser().parse_args(argv)
    check_counts(args, prog)
    base = dataclasses.replace(scenario_config(args, prog, EXPERIMENT_FIELDS), tasks=args.tasks, seed=args.first_seed)
    try:
        conditions = conditions_from([c.strip() for c in args.conditions.split(",") if c.strip()]
                                     + (["proactive_offline"] if args.offline_robot else []))
        for c in conditions:
            CONDITIONS[c].config(base, 0)
    except ValueError as exc:
        raise UsageError(f"{prog}: argument --conditions: {exc}") from None
    check_worlds(CONDITIONS[c].config(base, 0) for c in conditions)
    start = time.perf_counter()
    with folder_refusals(prog):
        run_experiment(base, args.scenarios, args.out, args.jobs, conditions=conditions, engine=args.engine,
                       cluster=args.cluster, redo_changed=args.redo_changed)
    elapsed = time.perf_counter() - start
    if brief:
        import textwrap
        from cobot_drake.study import brief_table, check_claims, headline, read_per_task
        table = json.loads((args.out / "table1.json").read_text())
        claims = check_claims(read_per_task(args.out / "per_task.csv"), base.tasks)
        print(f"{args.scenarios} scenarios x {base.tasks} tasks, seeds {base.seed}-{base.seed + args.scenarios - 1}, "
              f"{elapsed:.0f} s (mean ± 95 % interval over scenarios):\n")
        print(brief_table(table))
        print()
        print(textwrap.fill(headline(table, claims), 100))
        print(textwrap.fill(f"Table 1 beside the paper's and the logs' columns, the report and the figures: "
                            f"{args.out}/. The full study: {PROG} experiment --scenarios 30 --tasks 40 "
                            f"--engine runner --reactions logged --first-seed 2000 --conditions "
                            f"{','.join(conditions)} --out out/study_logged", 100, break_on_hyphens=False,
                            break_long_words=False))
        return 0
    print((args.out / "table1.md").read_text())
    print(f"{args.scenarios} scenarios x {len(conditions)} conditions in {elapsed:.0f} s; "
          f"report, figures and tables in {args.out}/")
    return 0


def _calibrate_parser():
    p = Parser(prog=f"{PROG} calibrate", description="the simulated human against the authors' logs: "
                "calibration.md/.json")
    add_size_arguments(p, scenarios=30, tasks=None, out="out/calibration",
                        what="a rerun resumes its runs, 40 tasks a scenario")
    add_seed_argument(p)
    add_executor_arguments(p)
    p.add_argument("--scenario", type=Path, metavar="FILE.yaml", help="scenario YAML with the shared settings "
                   "(flags override it)")
    add_redo_argument(p)
    add_arguments(p, EXPERIMENT_FIELDS)
    return p


def calibrate(argv) -> int:
    from cobot_drake.study.calibration import calibrate as run_calibration
    prog = f"{PROG} calibrate"
    args = _calibrate_parser().parse_args(argv)
    check_counts(args, prog)
    base = dataclasses.replace(scenario_config(args, prog, EXPERIMENT_FIELDS), seed=args.first_seed)
    from cobot_drake.study import check_worlds
    from cobot_drake.study.calibration import CALIBRATION_RUNS
    check_worlds(dataclasses.replace(base, robot=robot) for robot in CALIBRATION_RUNS.values())
    start = time.perf_counter()
    with folder_refusals(prog):
        report = run_calibration(base, args.scenarios, args.out, args.jobs, cluster=args.cluster,
                                 redo_changed=args.redo_changed)
    print((args.out / "calibration.md").read_text())
    print(f"{report['passed']} of {report['total']} rows pass ({time.perf_counter() - start:.0f} s); "
          f"{args.out}/calibration.md, calibration.json")
    return 0
