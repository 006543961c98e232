"""``cobot-drake run``: one scenario on the Drake diagram, its task and step logs, optionally live
in Meshcat or recorded."""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
from pathlib import Path
from cobot_drake.collab.metrics import TaskLog, task_columns, task_row, write_run_record

from cobot_drake.pomdp.compiled import prepare
from cobot_drake.pomdp.usage import Parser, UsageError, check_writable

from .cli_args import OVERVIEW, PROG, RUN_FIELDS, add_arguments


STEP_FIELDS = ["task", "time_s", "human_state", "robot_view_state", "observation", "belief_argmax", "action", "reward"]


def run_parser():
    p = Parser(prog=f"{PROG} run", description=OVERVIEW, formatter_class=argparse.RawDescriptionHelpFormatter,
                usage=f"{PROG} [run] [options] | {PROG} {{experiment,calibrate,ablation,pomdp}} ... (see below)")
    add_arguments(p, RUN_FIELDS)
    p.add_argument("--scenario", type=Path, metavar="FILE.yaml",
                   help="scenario YAML (see cobot_drake.scenario; flags override it)")
    p.add_argument("--out", type=Path, default=Path("out/run"),
                   help="the run's folder (default out/run); one that holds an earlier run is refused unless "
                        "--overwrite")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the earlier run in --out (a single run cannot resume: it starts over)")
    p.add_argument("--meshcat", action="store_true", help="serve a live Meshcat view on localhost: the clock starts "
                   "once a browser connects (or Enter, or --wait-s); the replay stays on the page until Ctrl-C")
    p.add_argument("--no-wait", action="store_true", help="with --meshcat: start at once and exit at the end (scripts)")
    p.add_argument("--wait-s", type=float, help="with --meshcat: wait at most this long for a browser")
    p.add_argument("--realtime-rate", type=float, metavar="R",
                   help="simulated seconds per wall second (default 1 with --meshcat, else as fast as possible; 0: "
                        "as fast as possible)")
    p.add_argument("--record", type=Path, metavar="FILE.html", help="write a self-contained replay")
    p.add_argument("--meshcat-host", default="localhost", metavar="HOST",
                   help="the interface Meshcat listens on (default localhost; another one, such as 0.0.0.0, lets "
                        "other machines watch and press the operator panel's buttons, and prints a warning)")
    return p


LOCAL_HOSTS = ("localhost", "127.0.0.1", "::1")


def meshcat_host_warning(host: str) -> str | None:
    """The warning for a Meshcat served beyond this machine (None for localhost)."""
    if host in LOCAL_HOSTS:
        return None
    return (f"Meshcat listens on {host}, not only on localhost: anyone who can reach this machine's port can watch "
            f"the cell and, with --human operator, press the worker's buttons (no password, no encryption)")


RUN_FILES = ("tasks.csv", "tasks.csv.partial", "steps.csv", "tasks.json", "summary.json", "choices.csv")  # what a single run writes


def run_single(cfg, out: Path, meshcat_live=False, record: Path | None = None, realtime_rate: float | None = None,
            wait: bool = True, wait_s: float | None = None, meshcat_host: str = "localhost",
            overwrite: bool = False) -> dict:
    """One run. With ``meshcat_live`` the clock starts once a viewer is there (unless not ``wait``),
    runs at ``realtime_rate`` (default 1; with only ``record``, as fast as possible), and the
    replay is published to the live page, served until Ctrl-C. An ``out`` that holds an earlier
    run's files is refused unless ``overwrite``: a single run does not resume, so it never
    replaces what it was not asked to."""
    from cobot_drake.live import serve_until_interrupted, wait_for_viewer
    from cobot_drake.station import build_station
    earlier = [name for name in RUN_FILES if (out / name).exists()]
    if earlier and not overwrite:
        raise UsageError(f"{PROG}: {out} holds an earlier run ({', '.join(earlier)}); choose another --out, "
                         f"or pass --overwrite to replace it")
    made = [f for f in (out, *out.parents) if not f.exists()]  # the folders this run makes, deepest first
    if out.exists() and not out.is_dir():
        raise UsageError(f"{PROG}: --out {out} is a file; --out names a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        check_writable(out / "summary.json")
    except OSError as exc:
        raise UsageError(f"{PROG}: --out {out} cannot be written: {exc.strerror or exc}") from None
    try:
        if record is not None:  # every output path is checked before simulating
            try:
                check_writable(record, make_folder=True)
            except OSError as exc:
                where = f" ({exc.filename})" if getattr(exc, "filename", None) not in (None, str(record)) else ""
                raise UsageError(f"{PROG}: --record {record} cannot be written: {exc.strerror or exc}{where}") from None
        meshcat = None
        if cfg.human == "operator" and not meshcat_live:
            raise UsageError(f"{PROG}: --human operator needs --meshcat (the person plays at its control panel)")
        if realtime_rate is None:
            realtime_rate = 1.0 if meshcat_live else 0.0
        if meshcat_live or record:
            from pydrake.geometry import Meshcat, MeshcatParams
            warning = meshcat_host_warning(meshcat_host)
            if warning:
                print(f"warning: {warning}", file=sys.stderr, flush=True)
            try:
                meshcat = Meshcat(MeshcatParams(host=meshcat_host))
            except RuntimeError as exc:  # e.g. DRAKE_ALLOW_NETWORK leaves Meshcat out
                allowed = os.environ.get("DRAKE_ALLOW_NETWORK")
                hint = (f"; DRAKE_ALLOW_NETWORK={allowed} leaves it out (add 'meshcat', or unset it)"
                        if allowed is not None and "meshcat" not in allowed.split(":") else "")
                raise UsageError(f"{PROG}: {'--meshcat' if meshcat_live else '--record'} needs Meshcat, which "
                                 f"cannot start: {str(exc).splitlines()[0]}{hint}") from None
            from cobot_drake.view import CAMERA_EYE, CAMERA_TARGET, RECORDING_FPS
            meshcat.SetCameraPose(CAMERA_EYE, CAMERA_TARGET)  # the board beside the cell faces this camera
            if meshcat_live:
                print(f"Meshcat: {meshcat.web_url()}  (real-time rate {realtime_rate:g}"
                      f"{', as fast as possible' if realtime_rate == 0 else ''})", file=sys.stderr, flush=True)
        from cobot_drake.executor import progress_bar

        def on_task(t: TaskLog):
            writer.writerow(task_row(t))
            tasks_file.flush()
            progress.update(1)

        from cobot_drake.study.runs import planner_kernels
        prepare(planner_kernels([cfg]))  # its planner's kernels, before the clock (and any viewer's wait) starts
        station = build_station(cfg, meshcat=meshcat, on_task=on_task)  # a bad model file fails here, writing nothing
    except BaseException:  # nothing written: the folders this run made go too
        for folder in made:
            if folder.is_dir() and not any(folder.iterdir()):
                folder.rmdir()
        raise
    # the tasks as they finish go to tasks.csv.partial, which replaces tasks.csv once the run has
    # ended: a run that fails or is interrupted leaves an earlier tasks.csv as it was
    partial = out / "tasks.csv.partial"
    tasks_file = partial.open("w", newline="")
    writer = csv.DictWriter(tasks_file, task_columns())
    writer.writeheader()
    progress = progress_bar(cfg.tasks, desc=cfg.robot, unit="task")
    try:
        if meshcat is not None:
            if meshcat_live and wait:
                wait_for_viewer(meshcat.GetNumActiveConnections, wait_s=wait_s, stdin=sys.stdin)
            meshcat.StartRecording(frames_per_second=RECORDING_FPS)
        logs = station.run(realtime_rate=realtime_rate)
    finally:
        tasks_file.close()
        progress.close()
    if meshcat is not None:
        meshcat.StopRecording()
        meshcat.PublishRecording()
        if record:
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
    header = {"robot": cfg.robot, "seed": cfg.seed, "human": cfg.human}
    if station.cell.human.chooser is not None:
        write_choices(out / "choices.csv", station.cell.human.chooser)
        header["choices"] = len(station.cell.human.chooser.log)
    summary = write_run_record(out, header, logs, cfg.robot != "none")  # tasks.json and summary.json, as a study's runs
    partial.replace(out / "tasks.csv")
    print(json.dumps(summary), flush=True)
    if meshcat_live and wait:
        serve_until_interrupted()
    return summary


def write_choices(path: Path, picks) -> None:
    """An operator session's picks: when each was made, and the task and step it was performed in
    (empty: superseded by a later pick, or made after her last step)."""
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, ["time_s", "action", "task", "step"])
        w.writeheader()
        for p in picks.log:
            w.writerow({**p, "time_s": f"{p['time_s']:.2f}", "task": p["task"] or "", "step": p["step"] or ""})
