"""The paper's evaluation: proactive, reactive and human alone on common random numbers.

    table = run_experiment(ScenarioConfig(tasks=40), scenarios=5, out=Path("out/exp"), jobs=2)

Scenario k uses seed (first seed + k) in every condition. Each (condition, scenario) run is a full Drake diagram
run in a worker process. Its folder is written to a temporary name and renamed when complete, so
a rerun with the same output folder resumes, and Ctrl-C loses only the runs in flight.

The conditions are a registry (:data:`CONDITIONS`), and every number reported comes from the
metric registry (:data:`cobot_drake.collab.metrics.METRICS`), recomputed from each run's task
logs (``tasks.json``): Table 1, the figures, the claims and the ablation CSV read it.

Statistics: each metric's mean over scenarios with a 95 % Student-t interval over scenarios
(``ci95`` holds the half-width). The paper's claims are checked with paired sign-flip
permutation tests on per-scenario values (exact for up to 16 scenarios, else 20 000 random
flips), which need no normality assumption with 5 scenarios.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import shutil
from itertools import product
from pathlib import Path

from ..collab.metrics import METRICS, REFERENCES, TaskLog, scenario_metrics, write_run_record
from ..scenario import ScenarioConfig
from ..stats import mean_ci95
from .conditions import CONDITIONS, conditions_from, DEFAULT_CONDITIONS
from .figures import figures, LEARNING_FIGURE, learning_figure, report_libraries
from .folders import output_folder, OutputError, replacing, write_atomic
from .report import _type_order, breakdown_markdown, check_claims, per_bin_markdown, report_markdown, table_markdown


# --- one run (in a worker) ----------------------------------------------------------------
def run_dir(out: Path, condition: str, k: int) -> Path:
    return out / "runs" / condition / f"scenario_{k:03d}"


ENGINES = ("diagram", "runner")  # the Drake diagram, or the plant-free runner (the same task logs)


def check_engine(engine: str) -> None:
    """A ValueError naming the engines unless ``engine`` is one of :data:`ENGINES`."""
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; known: {', '.join(ENGINES)}")


def run_folder(condition: str, k: int, cfg: ScenarioConfig, out: Path, engine: str = "diagram") -> str:
    """Run scenario ``k`` of ``condition`` (its config ``cfg``) on ``engine`` and write its folder,
    ``run_dir(out, condition, k)``, atomically: the one record of a run for every study."""
    os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")
    final = run_dir(out, condition, k)
    if (final / "summary.json").is_file():
        return str(final)
    tmp = final.with_name(final.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    if engine == "runner":
        from ..cell import scenario_runner
        logs, simulated = scenario_runner(cfg).run(), None
    else:
        from ..station import build_station
        station = build_station(cfg)
        logs = station.run()
        simulated = station.simulated_s
    try:
        from ..provenance import provenance
        write_run_record(tmp, {"condition": condition, "robot": cfg.robot, "scenario": k, "seed": cfg.seed,
                               "engine": engine, "simulated_s": simulated, "provenance": provenance(cfg)},
                         logs, cfg.robot != "none")
    except OSError as exc:  # a full disk: say where, and leave only the .partial folder (never taken as done)
        raise OutputError(exc.errno, f"cannot write the run {condition}/scenario {k} to {tmp}: {exc.strerror}") from None
    shutil.rmtree(final, ignore_errors=True)
    tmp.rename(final)
    return str(final)


# --- the experiment ---------------------------------------------------------------------------
def claim_study(out: Path, name: str, base_cfg: ScenarioConfig, redo_changed: bool, **extra) -> None:
    """Claim the study folder ``out`` for the settings of ``base_cfg`` (and ``extra``) and the
    inputs it is made from, in its record file ``out/name``
    (:func:`cobot_drake.provenance.claim_runs`): runs made with other settings are refused, and so
    are runs made from a changed model file or code, unless ``redo_changed`` (then they are redone,
    said in one line on stderr). A :class:`cobot_drake.provenance.FolderError` names the folder and
    the first difference. Call it holding the folder's lock."""
    import sys
    from ..provenance import claim_runs, provenance, study_settings
    changed = claim_runs(out, name, study_settings(base_cfg, **extra), provenance(base_cfg), redo_changed)
    if changed:
        print(f"{out}: {changed}: its runs are redone", file=sys.stderr)


def run_experiment(base_cfg: ScenarioConfig, scenarios: int, out: Path, jobs: int, progress=True,
                   offline_robot: bool = False, conditions=DEFAULT_CONDITIONS, engine: str = "diagram",
                   cluster: str | None = None, redo_changed: bool = False) -> dict:
    """Run every condition on scenarios 0..n-1 (resuming what ``out`` holds) and write Table 1,
    the figures and the report; returns Table 1 as a dict. ``engine="runner"`` runs the
    plant-free runner instead of the Drake diagram: the same task logs (``tests/test_parity.py``),
    several times faster. ``jobs`` local worker processes, or the Dask ``cluster``
    (:func:`cobot_drake.executor.make_executor`); the files do not depend on either. ``progress``:
    show a progress bar on stderr. Holds ``out``'s lock (:func:`output_folder`) throughout, and
    resumes only runs of these settings and inputs (:func:`claim_study`; ``redo_changed`` redoes
    those of changed inputs)."""
    check_engine(engine)
    conditions = conditions_from(tuple(conditions) + (("proactive_offline",) if offline_robot else ()))
    for c in conditions:  # a condition that cannot be configured fails here, before any run
        CONDITIONS[c].config(base_cfg, 0)
    with output_folder(out):
        claim_study(out, "experiment.json", base_cfg, redo_changed, conditions=list(conditions), engine=engine)
        run_all([(c, k, CONDITIONS[c].config(base_cfg, k), out) for c, k in product(conditions, range(scenarios))],
                jobs, progress, engine,
                cluster, desc="experiment", while_idle=report_libraries)
        return aggregate(out, scenarios, base_cfg, conditions)


def check_worlds(cfgs) -> None:
    """Each distinct cell of ``cfgs`` (seeds aside) can be made: its timing holds and its robot's
    model derives from it (:func:`cobot_drake.cell.check_world`); else that :class:`ConfigError`.
    A study calls it before it claims a folder or starts a run."""
    from ..cell import check_world
    seen = set()
    for cfg in cfgs:
        key = repr(dataclasses.replace(cfg, seed=0))
        if key not in seen:
            seen.add(key)
            check_world(cfg)


def planner_kernels(cfgs) -> tuple[str, ...]:
    """The compiled kernels that the runs of ``cfgs`` plan with: each run's planner, where its robot
    is the one that takes a planner (:data:`cobot_drake.scenario.FIELDS`), each once, in order."""
    from ..pomdp.compiled import for_planners
    from ..scenario import FIELDS
    planning = FIELDS["planner"].robot
    return for_planners(*(cfg.planner.kind for cfg in cfgs if cfg.robot == planning))


def run_all(runs, jobs: int, progress=True, engine="diagram", cluster=None, desc="runs", while_idle=None) -> None:
    """Run each ``(condition, scenario, its config, out)`` of ``runs`` whose folder is not complete yet
    (:func:`run_folder`), once every cell they make is checked (:func:`check_worlds`), their
    planners' kernels loaded where they run (:func:`planner_kernels`, said so if ``progress``);
    every study's runs go this one way. ``while_idle``, if given, is what the study needs next and can
    start early (importing its report's libraries, say): it runs once, on a thread of this process,
    as soon as fewer runs are left than ``jobs`` (a worker then waits with nothing to do), and is
    joined before this returns; what it raises is left to the study's own next call."""
    from ..executor import make_executor
    check_worlds(cfg for _, _, cfg, _ in runs)
    todo = [(c, k, cfg, out) for c, k, cfg, out in runs if not (run_dir(out, c, k) / "summary.json").is_file()]
    for out in {r[3] for r in runs}:
        out.mkdir(parents=True, exist_ok=True)
    if not todo:
        return
    early, left = None, len(todo)

    def when_a_worker_waits():
        nonlocal early
        if while_idle is not None and early is None and 0 < left < jobs:
            early = _start_early(while_idle)
    with make_executor(jobs, cluster, planner_kernels(cfg for _, _, cfg, _ in todo), bool(progress)) as executor:
        when_a_worker_waits()  # fewer runs than workers from the start
        for _ in executor.imap_unordered(run_folder, [(*r, engine) for r in todo], desc=desc, progress=bool(progress),
                                         initial=len(runs) - len(todo), total=len(runs)):
            left -= 1
            when_a_worker_waits()
    if early is not None:
        early.join()


def _start_early(fn):
    """``fn()`` on a daemon thread, its errors swallowed (the caller meets them when it calls it)."""
    import threading

    def call():
        try:
            fn()
        except Exception:  # noqa: BLE001 - reported by the study's own call
            pass
    thread = threading.Thread(target=call, name="while-idle", daemon=True)
    thread.start()
    return thread


def load_runs(out: Path, condition: str, scenarios: int) -> list[tuple[dict, list[TaskLog]]]:
    """(summary, task logs) of each scenario of ``condition``."""
    runs = []
    for k in range(scenarios):
        folder = run_dir(out, condition, k)
        tasks = [TaskLog.from_dict(t) for t in json.loads((folder / "tasks.json").read_text())]
        runs.append((json.loads((folder / "summary.json").read_text()), tasks))
    return runs


def summarize_runs(runs, with_robot: bool) -> dict:
    """Mean and 95 % t half-width over scenarios for each metric (None where it never applies),
    each recomputed from the runs' task logs."""
    per_scenario = [scenario_metrics(tasks, with_robot) for _, tasks in runs]
    row, ci = {}, {}
    for m in METRICS:
        values = [v[m] for v in per_scenario if v[m] is not None]
        if not values:
            row[m] = ci[m] = None
            continue
        mean, half = mean_ci95(values)
        row[m], ci[m] = mean, (None if math.isinf(half) else half)
    row["ci95"] = ci
    return row


def aggregate(out: Path, scenarios: int, base_cfg: ScenarioConfig, conditions=DEFAULT_CONDITIONS) -> dict:
    """Table 1 (json, md), the figures and the report from the runs in ``out``."""
    table = {}
    runs = {c: load_runs(out, c, scenarios) for c in conditions}
    for c in conditions:
        row = summarize_runs(runs[c], CONDITIONS[c].robot(base_cfg) != "none")
        row["scenarios"] = scenarios
        table[c] = row
    table["_meta"] = {"scenarios": scenarios, "tasks": base_cfg.tasks, "har": base_cfg.har,
                      "reactions": base_cfg.reactions, "references": list(REFERENCES),
                      "ci": "Student-t 95 % interval over scenarios (half-width)",
                      "seeds": f"scenario k uses seed {base_cfg.seed} + k in every condition "
                               f"({base_cfg.seed}..{base_cfg.seed + scenarios - 1})"}
    write_atomic(out / "table1.json", json.dumps(table, indent=2) + "\n")
    write_atomic(out / "table1.md", table_markdown(table))
    write_per_task(out / "per_task.csv", runs)
    rows = read_per_task(out / "per_task.csv")
    claims = check_claims(rows, base_cfg.tasks)
    figures(rows, runs, out, base_cfg.tasks)
    learned = learning_figure(runs, out, base_cfg.tasks)
    write_atomic(out / "report.md", report_markdown(table, claims, breakdown_markdown(runs, _type_order(base_cfg))
                                                   + per_bin_markdown(rows, base_cfg.tasks)
                                                   + (f"\n## What the robot learned of her answers\n\n"
                                                      f"![the learned refusal chances]({LEARNING_FIGURE})\n"
                                                      if learned else "")))
    return table


PER_TASK_ID = ("condition", "scenario", "seed", "task", "human_type", "trust", "outcome", "who_succeeded")


def write_per_task(path: Path, runs) -> None:
    """``per_task.csv``: one row per (condition, scenario, task), the columns of ``tasks.csv`` (the
    metric registry's per-task columns and the take-overs) after the run's identity."""
    import csv
    from ..collab.metrics import TASK_ID_COLUMNS, task_columns, task_row
    columns = list(PER_TASK_ID) + [c for c in task_columns() if c not in TASK_ID_COLUMNS]
    with replacing(path) as tmp, tmp.open("w", newline="") as f:
        w = csv.DictWriter(f, columns)
        w.writeheader()
        for cond, scenario_runs in runs.items():
            for summary, tasks in scenario_runs:
                for t in tasks:
                    row = task_row(t)
                    row.update(condition=cond, scenario=summary["scenario"], seed=summary.get("seed", summary["scenario"]),
                               task=t.index, trust=int(t.trust))
                    del row["index"]
                    w.writerow(row)


def read_per_task(path: Path) -> list[dict]:
    """``per_task.csv`` back, numbers as numbers (empty cells as None)."""
    import csv
    text = ("condition", "human_type", "outcome", "who_succeeded")
    rows = []
    for r in csv.DictReader(path.open()):
        rows.append({k: (v if k in text else (None if v == "" else float(v))) for k, v in r.items()})
    return rows
