#!/usr/bin/env python
"""cobot-drake: simulate the inspection cell (Drake diagram) with a simulated worker.

One run:
    python run_scenario.py --robot {proactive,reactive,none} --tasks N --seed S [--scenario FILE.yaml]
        [--out DIR] [--meshcat] [--record FILE.html] [--har {model,oracle}] [--human-model TYPE=FILE.pomdpx]...
    writes DIR/tasks.csv (row by row as tasks end), DIR/steps.csv and DIR/summary.json.

The paper's evaluation:
    python run_scenario.py experiment --scenarios 5 --tasks 40 --out DIR [--jobs N] [--har {model,oracle}]
    writes DIR/table1.json, table1.md, fig6.png, fig7.png and report.md; reruns resume.

Without arguments (the README's main job): a short experiment, 2 scenarios x 20 tasks, into
out/experiment, printing Table 1 beside the paper's.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")  # every model is ours: never download

from cobot_drake.collab.config import ConfigError  # noqa: E402
from cobot_drake.collab.metrics import TaskLog, summarize  # noqa: E402
from cobot_drake.pomdp.model import ModelError  # noqa: E402

TASK_FIELDS = ["index", "human_type", "outcome", "who_succeeded", "duration_s", "reward", "warnings",
               "stage1_accuracy", "stage2_accuracy"]
STEP_FIELDS = ["task", "time_s", "human_state", "robot_view_state", "observation", "belief_argmax", "action", "reward"]


class UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def _parser():
    p = _Parser(prog="run_scenario.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", choices=["proactive", "reactive", "none"])
    p.add_argument("--tasks", type=int)
    p.add_argument("--seed", type=int)
    p.add_argument("--scenario", type=Path, help="scenario YAML (see cobot_drake.scenario)")
    p.add_argument("--out", type=Path, default=Path("out"))
    p.add_argument("--meshcat", action="store_true", help="serve a live Meshcat view on localhost")
    p.add_argument("--record", type=Path, metavar="FILE.html", help="write a self-contained replay")
    p.add_argument("--har", choices=["model", "oracle"])
    p.add_argument("--human-model", action="append", default=[], metavar="TYPE=FILE.pomdpx")
    return p


def _config(args):
    from cobot_drake.scenario import check_value, load_scenario
    from cobot_drake.station import StationConfig
    cfg = load_scenario(args.scenario) if args.scenario else StationConfig()
    for key in ("robot", "tasks", "seed", "har"):
        value = getattr(args, key)
        if value is not None:
            try:
                check_value("command line", key, value)
            except ConfigError as exc:
                raise UsageError(f"run_scenario.py: argument --{key}: {exc.reason} (value: {value!r})") from None
            cfg = dataclasses.replace(cfg, **{key: value})
    models = []
    for spec in args.human_model:
        from cobot_drake.collab.human import HUMAN_TYPES, load_human_type_pomdpx
        name, sep, file = spec.partition("=")
        if not sep or name not in HUMAN_TYPES:
            raise UsageError(f"run_scenario.py: argument --human-model: expected TYPE=FILE with TYPE one of "
                             f"{list(HUMAN_TYPES)}, got {spec!r}")
        models.append((name, load_human_type_pomdpx(file, name)))
    return dataclasses.replace(cfg, human_models=tuple(models))


class Progress:
    def __init__(self, total: int, label: str):
        self.total, self.label, self.start, self.done = total, label, time.perf_counter(), 0

    def __call__(self, *_):
        self.done += 1
        el = time.perf_counter() - self.start
        bar = "#" * int(30 * self.done / self.total)
        line = f"{self.label} [{bar:<30}] {self.done}/{self.total} tasks, {el:.0f} s"
        if sys.stderr.isatty():
            print("\r" + line, end="\n" if self.done == self.total else "", file=sys.stderr, flush=True)
        elif self.done == self.total or self.done % 10 == 0:
            print(line, file=sys.stderr, flush=True)


def _task_row(t: TaskLog) -> dict:
    return {"index": t.index, "human_type": t.human_type, "outcome": t.outcome, "who_succeeded": t.who,
            "duration_s": f"{t.duration_s:.2f}", "reward": f"{t.reward:.2f}", "warnings": t.warnings,
            "stage1_accuracy": _num(t.accuracy(1)), "stage2_accuracy": _num(t.accuracy(2))}


def _num(x):
    return "" if x is None else f"{x:.4f}"


def run_one(cfg, out: Path, meshcat_live=False, record: Path | None = None) -> dict:
    from cobot_drake.station import build_station
    out.mkdir(parents=True, exist_ok=True)
    meshcat = None
    if meshcat_live or record:
        from pydrake.geometry import Meshcat, MeshcatParams
        meshcat = Meshcat(MeshcatParams(host="localhost"))
        meshcat.SetCameraPose(np.array([2.2, -2.4, 2.0]), np.array([0.0, 0.1, 0.8]))
        if meshcat_live:
            print(f"Meshcat: {meshcat.web_url()}", file=sys.stderr)
    progress = Progress(cfg.tasks, f"{cfg.robot:>9}")
    tasks_file = (out / "tasks.csv").open("w", newline="")
    writer = csv.DictWriter(tasks_file, TASK_FIELDS)
    writer.writeheader()

    def on_task(t: TaskLog):
        writer.writerow(_task_row(t))
        tasks_file.flush()
        progress()

    try:
        station = build_station(cfg, meshcat=meshcat, on_task=on_task)
        if meshcat is not None and record:
            meshcat.StartRecording()
        logs = station.run(realtime=meshcat_live and not record)
    finally:
        tasks_file.close()
    if meshcat is not None and record:
        meshcat.StopRecording()
        meshcat.PublishRecording()
        record.parent.mkdir(parents=True, exist_ok=True)
        record.write_text(meshcat.StaticHtml())
    with (out / "steps.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, STEP_FIELDS)
        w.writeheader()
        for t in logs:
            for d in t.decisions:
                w.writerow({"task": t.index, "time_s": f"{d.time_s:.2f}", "human_state": d.human_state,
                            "robot_view_state": d.truth, "observation": d.observation, "belief_argmax": d.estimate,
                            "action": d.action, "reward": f"{d.reward:.2f}"})
    s = summarize(logs, cfg.robot != "none")
    summary = {"robot": cfg.robot, "tasks": len(logs), "seed": cfg.seed, "success_rate": s.success_rate,
               "warnings": s.warnings, "mean_reward": s.mean_reward, "mean_task_duration_s": s.mean_task_duration_s,
               "stage1_accuracy": s.stage1_accuracy, "stage2_accuracy": s.stage2_accuracy}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def _experiment_parser():
    p = _Parser(prog="run_scenario.py experiment", description="Table 1 and Figures 6-7 of the paper")
    p.add_argument("--scenarios", type=int, default=5)
    p.add_argument("--tasks", type=int, default=40)
    p.add_argument("--out", type=Path, default=Path("out/experiment"))
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--har", choices=["model", "oracle"], default="model")
    p.add_argument("--scenario", type=Path, help="scenario YAML with the shared settings")
    p.add_argument("--offline-robot", action="store_true",
                   help="add the proactive robot acting on its offline policy as a fourth condition")
    return p


def _floats(text: str, name: str):
    try:
        return tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise UsageError(f"run_scenario.py ablation: argument --{name}: expected comma-separated numbers, "
                         f"got {text!r}") from None


def ablation(argv) -> int:
    from cobot_drake.experiment import ABLATION_AXES, print_progress, run_ablation
    from cobot_drake.station import StationConfig
    p = _Parser(prog="run_scenario.py ablation", description="one-factor-at-a-time ablations, one tidy CSV")
    p.add_argument("--scenarios", type=int, default=3)
    p.add_argument("--tasks", type=int, default=20)
    p.add_argument("--out", type=Path, default=Path("out/ablation"))
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--har-error", default=",".join(f"{v:g}" for v in ABLATION_AXES["har_error"]))
    p.add_argument("--trust", default=",".join(f"{v:g}" for v in ABLATION_AXES["trust"]))
    p.add_argument("--t-max", default=",".join(f"{v:g}" for v in ABLATION_AXES["t_max_s"]))
    p.add_argument("--despot-trials", default=",".join(f"{v:g}" for v in ABLATION_AXES["despot_trials"]),
                   help="DESPOT trials per decision (the online planning budget), proactive robot only")
    args = p.parse_args(argv)
    for name in ("scenarios", "tasks", "jobs"):
        if getattr(args, name) < 1:
            raise UsageError(f"run_scenario.py ablation: argument --{name}: must be >= 1, got {getattr(args, name)}")
    axes = {"har_error": _floats(args.har_error, "har-error"), "trust": _floats(args.trust, "trust"),
            "t_max_s": _floats(args.t_max, "t-max"), "despot_trials": _floats(args.despot_trials, "despot-trials")}
    for name, values in axes.items():
        low, high = {"har_error": (0.0, 0.5), "trust": (0.0, 1.0), "t_max_s": (5.0, 120.0),
                     "despot_trials": (1.0, 1000.0)}[name]
        bad = [v for v in values if not low <= v <= high or (name == "despot_trials" and v != int(v))]
        if bad:
            raise UsageError(f"run_scenario.py ablation: {name} values must lie in [{low:g}, {high:g}]"
                             f"{' and be whole numbers' if name == 'despot_trials' else ''}, got {bad}")
    axes = {k: v for k, v in axes.items() if v}
    csv_path = run_ablation(StationConfig(tasks=args.tasks), axes, args.scenarios, args.out, args.jobs, print_progress)
    print(f"ablation written to {csv_path} with a plot per axis in {args.out}/")
    return 0


def experiment(argv) -> int:
    from cobot_drake.experiment import print_progress, run_experiment
    from cobot_drake.scenario import load_scenario
    from cobot_drake.station import StationConfig
    args = _experiment_parser().parse_args(argv)
    for name in ("scenarios", "tasks", "jobs"):
        if getattr(args, name) < 1:
            raise UsageError(f"run_scenario.py experiment: argument --{name}: must be >= 1, got {getattr(args, name)}")
    base = load_scenario(args.scenario) if args.scenario else StationConfig()
    base = dataclasses.replace(base, tasks=args.tasks, har=args.har)
    meta = args.out / "experiment.json"
    settings = {"tasks": base.tasks, "har": base.har, "offline_robot": args.offline_robot, "planner": base.planner, "despot_scenarios": base.despot_scenarios,
                "despot_trials": base.despot_trials, "har_noise_m": base.har_noise_m,
                "trust_probability": base.trust_probability, "t_max_s": base.t_max_s}
    if meta.is_file() and json.loads(meta.read_text()) != settings:
        raise UsageError(f"run_scenario.py experiment: {args.out} holds runs with other settings "
                         f"({meta}); choose another --out")
    args.out.mkdir(parents=True, exist_ok=True)
    meta.write_text(json.dumps(settings, indent=2) + "\n")
    start = time.perf_counter()
    run_experiment(base, args.scenarios, args.out, args.jobs, print_progress, offline_robot=args.offline_robot)
    print((args.out / "table1.md").read_text())
    conditions = 4 if args.offline_robot else 3
    print(f"{args.scenarios} scenarios x {conditions} conditions in {time.perf_counter() - start:.0f} s; "
          f"report, figures and tables in {args.out}/")
    return 0


def main(argv=None) -> int:
    try:
        argv = sys.argv[1:] if argv is None else list(argv)
        if not argv:  # the main job: a short experiment
            return experiment(["--scenarios", "2", "--tasks", "20", "--out", "out/experiment"])
        if argv[0] == "experiment":
            return experiment(argv[1:])
        if argv[0] == "ablation":
            return ablation(argv[1:])
        args = _parser().parse_args(argv)
        cfg = _config(args)
        if args.robot is None and not args.scenario:
            raise UsageError("run_scenario.py: give --robot (or --scenario), or use 'experiment'")
        else:
            summary = run_one(cfg, args.out, args.meshcat, args.record)
            print(json.dumps(summary))
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except (ConfigError, ModelError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\ninterrupted: finished tasks and runs are kept; rerun to resume", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
