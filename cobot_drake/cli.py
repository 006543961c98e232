#!/usr/bin/env python
"""cobot-drake: the inspection cell of Görür et al. (HRI 2018) on Drake, with a simulated worker.

    cobot-drake                   the main job: the authors' experiment in small (the logged human;
                                  proactive, reactive, human alone and the authors' proactive robot)
    cobot-drake run --robot R     one run: DIR/tasks.csv, steps.csv, summary.json ("run" may be left out)
    cobot-drake experiment        Table 1 and Figures 6-7: table1.md/.json, fig6.png, fig7.png, report.md;
                                  reruns resume
    cobot-drake calibrate         the simulated human against the authors' logs: calibration.md/.json
    cobot-drake ablation          one setting at a time: ablation.csv and a plot per axis
    cobot-drake pomdp             solve, simulate and evaluate POMDP files (.pomdpx, .pomdp)

The same command is `python -m cobot_drake` and, in a checkout, `python run_scenario.py`.
`cobot-drake COMMAND --help` lists a command's flags with their defaults.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import json
import os
import shutil
import sys
import time
import warnings
from pathlib import Path


os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")  # every model is ours: never download

from cobot_drake.collab.config import ConfigError  # noqa: E402
from cobot_drake.executor import ExecutorError  # noqa: E402
from cobot_drake.collab.metrics import TaskLog, task_columns, task_row, write_summary  # noqa: E402
from cobot_drake.pomdp.model import ModelError  # noqa: E402
from cobot_drake import __version__, scenario as schema  # noqa: E402

# the command's name in its messages: the checkout's script, or the installed command
PROG = "run_scenario.py" if Path(sys.argv[0]).name == "run_scenario.py" else "cobot-drake"
COMMANDS = ("run", "experiment", "calibrate", "ablation", "pomdp")

STEP_FIELDS = ["task", "time_s", "human_state", "robot_view_state", "observation", "belief_argmax", "action", "reward"]
RUN_FIELDS = ("robot", "tasks", "seed", "har", "planner", "robot_model", "reactive_rules", "reactions", "har_noise_m",
              "trust_probability", "t_max_s", "step_lengths", "proactive_model", "learning", "prior_weight", "hazards",
              "last_chance", "pace", "models_dir", "human_models", "strict", "human", "operator_fallback")
# all but robot, tasks and seed, which the experiment sets, and the operator's fields
EXPERIMENT_FIELDS = tuple(f for f in RUN_FIELDS if f not in ("robot", "tasks", "seed", "human", "operator_fallback"))

ABLATION_FIELDS = ("reactions", "models_dir")  # the shared settings an ablation takes from the command line


class UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def _parser():
    p = _Parser(prog=f"{PROG} run", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                usage=f"{PROG} [run] [options] | {PROG} {{experiment,calibrate,ablation,pomdp}} ... (see below)")
    schema.add_arguments(p, RUN_FIELDS)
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


def _config(args, prog: str, names, base=None):
    """The scenario YAML (if any) over ``base``, then the command-line flags; a bad flag is a usage error."""
    cfg = schema.load_scenario(args.scenario, base or schema.ScenarioConfig()) if args.scenario else \
        (base or schema.ScenarioConfig())
    try:
        return schema.apply_arguments(cfg, args, names)
    except ConfigError as exc:
        raise UsageError(f"{prog}: argument {exc.field}: {exc.reason} (value: {exc.value!r})") from None


RUN_FILES = ("tasks.csv", "tasks.csv.partial", "steps.csv", "summary.json", "choices.csv")  # what a single run writes


def run_one(cfg, out: Path, meshcat_live=False, record: Path | None = None, realtime_rate: float | None = None,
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
    try:
        out.mkdir(parents=True, exist_ok=True)
        _check_writable(out / "summary.json")
    except OSError as exc:
        raise UsageError(f"{PROG}: --out {out} cannot be written: {exc.strerror or exc}") from None
    if record is not None:  # every output path is checked before simulating
        _check_writable(record)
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
        meshcat = Meshcat(MeshcatParams(host=meshcat_host))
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

    station = build_station(cfg, meshcat=meshcat, on_task=on_task)  # a bad model file fails here, writing nothing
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
    summary = write_summary(out / "summary.json", header, logs, cfg.robot != "none")
    partial.replace(out / "tasks.csv")
    print(json.dumps(summary), flush=True)
    if meshcat_live and wait:
        serve_until_interrupted()
    return summary


def _check_writable(path: Path) -> None:
    """That ``path`` can be written (its folder made if need be), or the OSError naming it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    existed = path.exists()
    with path.open("a"):
        pass
    if not existed:
        path.unlink()


def write_choices(path: Path, picks) -> None:
    """An operator session's picks: when each was made, and the task and step it was performed in
    (empty: superseded by a later pick, or made after her last step)."""
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, ["time_s", "action", "task", "step"])
        w.writeheader()
        for p in picks.log:
            w.writerow({**p, "time_s": f"{p['time_s']:.2f}", "task": p["task"] or "", "step": p["step"] or ""})


def _experiment_parser():
    from cobot_drake.study import CONDITIONS, DEFAULT_CONDITIONS
    p = _Parser(prog=f"{PROG} experiment", description="Table 1 and Figures 6-7 of the paper")
    _add_size_arguments(p, scenarios=5, tasks=40, out="out/experiment")
    _add_seed_argument(p)
    _add_executor_arguments(p)
    p.add_argument("--scenario", type=Path, metavar="FILE.yaml", help="scenario YAML with the shared settings "
                   "(flags override it)")
    _add_redo_argument(p)
    p.add_argument("--conditions", default=",".join(DEFAULT_CONDITIONS),
                   help=f"comma-separated conditions, of: {', '.join(CONDITIONS)} (default: "
                        f"{','.join(DEFAULT_CONDITIONS)})")
    p.add_argument("--offline-robot", action="store_true",
                   help="add the proactive robot acting on its offline policy (the proactive_offline condition)")
    p.add_argument("--engine", choices=["diagram", "runner"], default="diagram",
                   help="the Drake diagram (default) or the plant-free runner: the same task logs, faster")
    schema.add_arguments(p, EXPERIMENT_FIELDS)
    return p


def _add_size_arguments(p, scenarios: int, tasks: int | None, out: str,
                        what: str = "a rerun with the same settings resumes it") -> None:
    p.add_argument("--scenarios", type=int, default=scenarios, metavar="N",
                   help=f"scenarios per condition, each on its own seed (default: {scenarios})")
    if tasks is not None:
        p.add_argument("--tasks", type=int, default=tasks, metavar="N", help=f"tasks per scenario (default: {tasks})")
    p.add_argument("--out", type=Path, default=Path(out), metavar="DIR",
                   help=f"the output folder; {what} (default: {out})")


def _add_seed_argument(p) -> None:
    p.add_argument("--first-seed", type=int, default=0, metavar="N",
                   help="scenario k runs on seed N + k (default 0), so a study can use seeds nobody tuned on")


def _add_executor_arguments(p) -> None:
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="local worker processes (default: one a core)")
    p.add_argument("--cluster", metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS (tcp://host:8786), "
                   "or on a Dask LocalCluster with 'local' or 'local:N'; the files are the same as with --jobs")


def _floats(text: str, name: str):
    try:
        return tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise UsageError(f"{PROG} ablation: argument --{name}: expected comma-separated numbers, "
                         f"got {text!r}") from None


def _check_counts(args, prog: str) -> None:
    for name in ("scenarios", "tasks", "jobs"):
        if getattr(args, name) < 1:
            raise UsageError(f"{prog}: argument --{name}: must be >= 1, got {getattr(args, name)}")


def _ablation_parser():
    from cobot_drake.study import ABLATION_AXES
    p = _Parser(prog=f"{PROG} ablation", description="one-factor-at-a-time ablations, one tidy CSV")
    _add_size_arguments(p, scenarios=3, tasks=20, out="out/ablation")
    _add_seed_argument(p)
    _add_executor_arguments(p)
    _add_redo_argument(p)
    p.add_argument("--scenario", type=Path, metavar="FILE.yaml", help="scenario YAML with the shared settings "
                   "(flags override it)")
    schema.add_arguments(p, ABLATION_FIELDS)
    for axis in ABLATION_AXES.values():
        default = ",".join(f"{v:g}" for v in axis.values)
        p.add_argument(axis.cli, dest=axis.name, default=default, metavar="V,V,...",
                       help=f"values of {axis.name}, comma-separated, '' for none (conditions: "
                            f"{', '.join(axis.conditions)}; default: {default})")
    return p


def ablation(argv) -> int:
    from cobot_drake.study import ABLATION_AXES, run_ablation
    prog = f"{PROG} ablation"
    args = _ablation_parser().parse_args(argv)
    _check_counts(args, prog)
    base = dataclasses.replace(_config(args, prog, ABLATION_FIELDS), tasks=args.tasks, seed=args.first_seed)
    axes = {}
    for name, axis in ABLATION_AXES.items():
        values = _floats(getattr(args, name), name)
        try:
            axis.check(values)
        except ValueError as exc:
            raise UsageError(f"{prog}: {exc}") from None
        if values:
            axes[name] = values
    from cobot_drake.study import output_folder
    from cobot_drake.provenance import provenance
    settings = {**{k: v for k, v in base.as_dict().items() if k not in ("robot", "seed")}, "first_seed": base.seed}
    with output_folder(args.out):  # the lock first: the settings file is part of what it guards
        _claim(prog, args, "ablation.json", settings, provenance(base))
        csv_path = run_ablation(base, axes, args.scenarios, args.out, args.jobs, cluster=args.cluster)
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
    from cobot_drake.study import CONDITIONS, conditions_from, output_folder, run_experiment
    prog = f"{PROG} experiment"
    args = _experiment_parser().parse_args(argv)
    _check_counts(args, prog)
    base = dataclasses.replace(_config(args, prog, EXPERIMENT_FIELDS), tasks=args.tasks, seed=args.first_seed)
    try:
        conditions = conditions_from([c.strip() for c in args.conditions.split(",") if c.strip()]
                                     + (["proactive_offline"] if args.offline_robot else []))
        for c in conditions:
            CONDITIONS[c].config(base, 0)
    except ValueError as exc:
        raise UsageError(f"{prog}: argument --conditions: {exc}") from None
    from cobot_drake.provenance import provenance
    settings = {k: v for k, v in base.as_dict().items() if k not in ("robot", "seed")}
    settings["first_seed"] = base.seed
    settings["conditions"] = list(conditions)
    settings["engine"] = args.engine
    start = time.perf_counter()
    record = provenance(base)
    with output_folder(args.out):  # the lock first: the settings file is part of what it guards
        _claim(prog, args, "experiment.json", settings, record)
        run_experiment(base, args.scenarios, args.out, args.jobs, conditions=conditions, engine=args.engine,
                       cluster=args.cluster)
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


def _claim(prog: str, args, name: str, settings: dict, record: dict) -> None:
    """Claim ``args.out`` for these settings in its record file ``name``
    (:func:`cobot_drake.provenance.claim_folder`), redoing its runs when an input changed and
    ``--redo-changed`` asks for it; refusals are usage errors."""
    from cobot_drake.provenance import FolderError, claim_runs
    try:
        changed = claim_runs(args.out, name, settings, record, args.redo_changed)
    except FolderError as exc:
        raise UsageError(f"{prog}: {exc}") from None
    if changed:
        print(f"{changed}: its runs are redone", file=sys.stderr)


def _add_redo_argument(p) -> None:
    p.add_argument("--redo-changed", action="store_true",
                   help="redo the runs in --out if a model file or the code changed since they were made "
                        "(without it, such an --out is refused)")


def _show_warning(message, category, *args, **kwargs):
    print(f"warning: {message}", file=sys.stderr)


def _calibrate_parser():
    p = _Parser(prog=f"{PROG} calibrate", description="the simulated human against the authors' logs: "
                "calibration.md/.json")
    _add_size_arguments(p, scenarios=30, tasks=None, out="out/calibration",
                        what="a rerun resumes its runs, 40 tasks a scenario")
    _add_seed_argument(p)
    _add_executor_arguments(p)
    p.add_argument("--scenario", type=Path, metavar="FILE.yaml", help="scenario YAML with the shared settings "
                   "(flags override it)")
    _add_redo_argument(p)
    schema.add_arguments(p, EXPERIMENT_FIELDS)
    return p


def calibrate(argv) -> int:
    from cobot_drake.study.calibration import calibrate as run_calibration
    prog = f"{PROG} calibrate"
    args = _calibrate_parser().parse_args(argv)
    for name in ("scenarios", "jobs"):
        if getattr(args, name) < 1:
            raise UsageError(f"{prog}: argument --{name}: must be >= 1, got {getattr(args, name)}")
    base = dataclasses.replace(_config(args, prog, EXPERIMENT_FIELDS), seed=args.first_seed)
    from cobot_drake.provenance import FolderError
    start = time.perf_counter()
    try:
        report = run_calibration(base, args.scenarios, args.out, args.jobs, cluster=args.cluster,
                                 redo_changed=args.redo_changed)
    except FolderError as exc:
        raise UsageError(f"{prog}: {exc}") from None
    print((args.out / "calibration.md").read_text())
    print(f"{report['passed']} of {report['total']} rows pass ({time.perf_counter() - start:.0f} s); "
          f"{args.out}/calibration.md, calibration.json")
    return 0


def _stacks_on_request() -> None:
    """``kill -USR1 PID`` prints every thread's stack to stderr: where a run that does not answer is."""
    import faulthandler
    import signal
    if hasattr(signal, "SIGUSR1"):
        try:
            faulthandler.register(signal.SIGUSR1, all_threads=True)
        except (ValueError, RuntimeError, io.UnsupportedOperation, AttributeError):  # no usable stderr
            pass


def main(argv=None) -> int:
    warnings.showwarning = _show_warning  # one line on stderr, without the source line
    _stacks_on_request()
    single, args = False, None
    try:
        argv = sys.argv[1:] if argv is None else list(argv)
        if not argv:  # the main job: the authors' experiment in small
            return main_job()
        if argv[0] in ("--version", "-V"):
            print(f"cobot-drake {__version__}")
            return 0
        if argv[0] == "experiment":
            return experiment(argv[1:])
        if argv[0] == "ablation":
            return ablation(argv[1:])
        if argv[0] == "calibrate":
            return calibrate(argv[1:])
        if argv[0] == "pomdp":
            from cobot_drake.pomdp.cli import main as pomdp_main
            return pomdp_main(argv[1:], prog=f"{PROG} pomdp")
        if argv[0] == "run":
            argv = argv[1:]
        elif argv[0] and not argv[0].startswith("-"):
            raise UsageError(f"{PROG}: unknown command {argv[0]!r}; commands: {', '.join(COMMANDS)} "
                             f"(or flags of 'run')")
        args, single = _parser().parse_args(argv), True
        if args.robot is None and not args.scenario:
            raise UsageError(f"{PROG}: give --robot (or --scenario), or use 'experiment'")
        cfg = _config(args, f"{PROG}", RUN_FIELDS)
        for name in ("wait_s", "realtime_rate"):
            value = getattr(args, name)
            if value is not None and not value >= 0:
                raise UsageError(f"{PROG}: argument --{name.replace('_', '-')}: must be >= 0, got {value}")
        if args.meshcat_host != "localhost" and not (args.meshcat or args.record):
            raise UsageError(f"{PROG}: --meshcat-host needs --meshcat or --record")
        run_one(cfg, args.out, args.meshcat, args.record, args.realtime_rate, not args.no_wait, args.wait_s,
                args.meshcat_host, args.overwrite)
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except (ConfigError, ModelError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except ExecutorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an unwritable, full or busy --out, a lost cluster: one line, no traceback
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        if single:
            print(f"\ninterrupted: the tasks it finished are in {args.out / 'tasks.csv.partial'}; a single run "
                  "cannot resume: rerun with --overwrite to start it over, or with another --out", file=sys.stderr)
        else:
            print("\ninterrupted: finished runs are kept; rerun the same command to resume", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
