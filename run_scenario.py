#!/usr/bin/env python
"""cobot-drake: simulate the inspection cell (Drake diagram) with a simulated worker.

One run:
    python run_scenario.py --robot {proactive,reactive,none} --tasks N --seed S [--scenario FILE.yaml]
        [--out DIR] [--meshcat] [--record FILE.html] [--har {model,oracle}] [--human-model TYPE=FILE.pomdpx]...
    writes DIR/tasks.csv (row by row as tasks end), DIR/steps.csv and DIR/summary.json.

Without --robot (the README's main job): human alone, reactive and proactive on the same seeds
(--scenarios, default 2, x --tasks, default 20), and the table beside the paper's Table 1.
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

PAPER = {"reactive": (0.73, 13.8, 2.10, 24.77, None, 0.4469), "proactive": (0.87, 1.6, 4.37, 21.40, 0.7926, 0.7137)}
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
    p.add_argument("--scenarios", type=int, default=2, help="comparison mode only")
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


def _fmt(x, pct=False):
    if x is None:
        return "–"
    return f"{100 * x:.1f} %" if pct else f"{x:.2f}"


def compare(cfg, scenarios: int, out: Path) -> None:
    """Human alone, reactive and proactive on the same seeds; prints the table beside the paper's."""
    summaries = {}
    for condition, robot in (("human_alone", "none"), ("reactive", "reactive"), ("proactive", "proactive")):
        summaries[condition] = [run_one(dataclasses.replace(cfg, robot=robot, seed=cfg.seed + k),
                                        out / condition / f"scenario_{k}") for k in range(scenarios)]
    print(f"{scenarios} scenarios x {cfg.tasks} tasks, seeds {cfg.seed}..{cfg.seed + scenarios - 1}, HAR {cfg.har}, "
          f"full Drake diagram (paper: 5 x 40); outputs in {out}/")
    print(f"{'':24} {'human alone':>12} {'reactive':>17} {'proactive':>17}")
    print(f"{'':24} {'':>12} {'ours (paper)':>17} {'ours (paper)':>17}")
    metrics = [("success rate", "success_rate", 0, False), ("warnings / scenario", "warnings", 1, False),
               ("mean reward / task", "mean_reward", 2, False), ("task duration (s)", "mean_task_duration_s", 3, False),
               ("stage-1 accuracy", "stage1_accuracy", 4, True), ("stage-2 accuracy", "stage2_accuracy", 5, True)]
    for label, key, i, pct in metrics:
        cells = []
        for c in ("human_alone", "reactive", "proactive"):
            values = [s[key] for s in summaries[c] if s[key] is not None]  # mean over scenarios
            cell = _fmt(sum(values) / len(values) if values else None, pct)
            if c in PAPER:
                cell += f" ({_fmt(PAPER[c][i], pct)})"
            cells.append(cell)
        print(f"{label:24} {cells[0]:>12} {cells[1]:>17} {cells[2]:>17}")


def main(argv=None) -> int:
    try:
        args = _parser().parse_args(argv)
        if args.scenarios < 1:
            raise UsageError(f"run_scenario.py: argument --scenarios: must be >= 1, got {args.scenarios}")
        cfg = _config(args)
        if args.robot is None and not args.scenario:
            if args.tasks is None:
                cfg = dataclasses.replace(cfg, tasks=20)
            compare(cfg, args.scenarios, args.out)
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
        print("\ninterrupted: finished tasks are in tasks.csv", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
