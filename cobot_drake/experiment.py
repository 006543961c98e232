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
from contextlib import contextmanager
from dataclasses import dataclass
from itertools import product
from pathlib import Path
from typing import Callable

import numpy as np

from .collab.metrics import METRICS, REFERENCES, TaskLog, scenario_metrics, write_summary
from .stats import mean_ci95, paired_permutation_p, smallest_p, wilson_interval
from .scenario import FIELDS, ScenarioConfig


@dataclass(frozen=True)
class Condition:
    """One column of Table 1: a name, a label, how it changes the shared scenario config, and
    which of the authors' robots it reproduces (``paper``: the condition key of each metric's
    ``references``)."""

    name: str
    label: str
    configure: Callable[[ScenarioConfig], ScenarioConfig]
    paper: str | None = None

    def config(self, base: ScenarioConfig, k: int) -> ScenarioConfig:
        """Scenario ``k`` of this condition: seed ``base.seed + k`` (the study's first seed plus k)."""
        return dataclasses.replace(self.configure(base), seed=base.seed + k)

    def robot(self, base: ScenarioConfig) -> str:
        return self.configure(base).robot


# the authors' proactive robot (GPL data beside the checkout, never copied into the project)
AUTHORS_PROACTIVE_MODEL = Path(__file__).resolve().parents[1].parent / "shared" / "reference" / "hri2018" / \
    "proactive_robot_pomdp.pomdpx"


def _robot(kind):
    """Our robot of ``kind`` (a ``robot_model`` in the shared config is for the authors' condition)."""
    return lambda cfg: dataclasses.replace(cfg, robot=kind, robot_model=None)


def _authors_proactive(cfg: ScenarioConfig) -> ScenarioConfig:
    model = cfg.robot_model or str(AUTHORS_PROACTIVE_MODEL)
    if not Path(model).is_file():
        raise ValueError(f"the authors_proactive condition needs the authors' model: {model} is missing; "
                         f"give one with --robot-model FILE.pomdpx")
    return dataclasses.replace(cfg, robot="proactive", robot_model=model)


CONDITIONS: dict[str, Condition] = {c.name: c for c in (
    Condition("proactive", "proactive", _robot("proactive"), paper="proactive"),
    Condition("reactive", "reactive", _robot("reactive"), paper="reactive"),
    Condition("human_alone", "human alone", _robot("none")),
    # the proactive POMDP acting on its offline alpha-vector policy
    Condition("proactive_offline", "proactive, offline policy",
              lambda cfg: dataclasses.replace(_robot("proactive")(cfg), planner=dataclasses.replace(
                  cfg.planner, kind="offline", settings=()))),
    # the authors' own proactive POMDP (or any --robot-model) in the same world, with our planner
    Condition("authors_proactive", "authors' proactive", _authors_proactive, paper="proactive"),
    # the designs not chosen, beside the chosen one (our timed model, learning her answers)
    Condition("proactive_no_learning", "proactive, no learning",
              lambda cfg: dataclasses.replace(_robot("proactive")(cfg), learning="off")),
    Condition("proactive_unseen_accepted", "proactive, unseen answers accepted",
              lambda cfg: dataclasses.replace(_robot("proactive")(cfg), learning="unseen-accepted")),
    Condition("proactive_late_hazard", "proactive, late hazard only",
              lambda cfg: dataclasses.replace(_robot("proactive")(cfg), hazards="late")),
    Condition("proactive_no_last_chance", "proactive, no last-chance decision",
              lambda cfg: dataclasses.replace(_robot("proactive")(cfg), last_chance="off")),
    Condition("proactive_v2", "proactive v2 (typed clock)",
              lambda cfg: dataclasses.replace(_robot("proactive")(cfg), proactive_model="v2", learning="off")),
)}
DEFAULT_CONDITIONS = ("proactive", "reactive", "human_alone")
PAPER_COLUMNS = ("reactive", "proactive")  # the paper's Table 1 columns, in its order
COLOURS = {"proactive": "tab:blue", "reactive": "tab:orange", "human_alone": "tab:gray",
           "proactive_offline": "tab:green", "authors_proactive": "tab:purple", "proactive_no_learning": "tab:cyan", "proactive_unseen_accepted": "tab:red",
           "proactive_late_hazard": "tab:olive", "proactive_no_last_chance": "tab:pink", "proactive_v2": "tab:brown"}
FIGURE_CONDITIONS = ("proactive", "reactive", "human_alone", "authors_proactive")


def conditions_from(names) -> tuple[str, ...]:
    """Condition names checked against :data:`CONDITIONS` (ValueError names the unknown one)."""
    for n in names:
        if n not in CONDITIONS:
            raise ValueError(f"unknown condition {n!r}; known: {', '.join(CONDITIONS)}")
    return tuple(names)


# --- one run (in a worker) ----------------------------------------------------------------
def run_dir(out: Path, condition: str, k: int) -> Path:
    return out / "runs" / condition / f"scenario_{k:03d}"


ENGINES = ("diagram", "runner")  # the Drake diagram, or the plant-free runner (the same task logs)


def run_one(condition: str, k: int, base_cfg: ScenarioConfig, out: Path, engine: str = "diagram") -> str:
    """Run condition ``condition`` on scenario ``k`` on ``engine``; write its folder atomically."""
    os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")
    final = run_dir(out, condition, k)
    if (final / "summary.json").is_file():
        return str(final)
    tmp = final.with_name(final.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    cfg = CONDITIONS[condition].config(base_cfg, k)
    if engine == "runner":
        from .collab.episode import ScenarioRunner
        logs, simulated = ScenarioRunner.from_config(cfg).run(), None
    else:
        from .station import build_station
        station = build_station(cfg)
        logs = station.run()
        simulated = station.simulated_s
    try:
        (tmp / "tasks.json").write_text(json.dumps([t.to_dict() for t in logs]))
        from .provenance import provenance
        write_summary(tmp / "summary.json", {"condition": condition, "robot": cfg.robot, "scenario": k, "seed": cfg.seed,
                                             "engine": engine, "simulated_s": simulated, "provenance": provenance(cfg)},
                      logs, cfg.robot != "none")
    except OSError as exc:  # a full disk: say where, and leave only the .partial folder (never taken as done)
        raise OutputError(exc.errno, f"cannot write the run {condition}/scenario {k} to {tmp}: {exc.strerror}") from None
    shutil.rmtree(final, ignore_errors=True)
    tmp.rename(final)
    return str(final)


# --- the experiment ---------------------------------------------------------------------------
def run_experiment(base_cfg: ScenarioConfig, scenarios: int, out: Path, jobs: int, progress=True,
                   offline_robot: bool = False, conditions=DEFAULT_CONDITIONS, engine: str = "diagram",
                   cluster: str | None = None) -> dict:
    """Run every condition on scenarios 0..n-1 (resuming what ``out`` holds) and write Table 1,
    the figures and the report; returns Table 1 as a dict. ``engine="runner"`` runs the
    plant-free runner instead of the Drake diagram: the same task logs (``tests/test_parity.py``),
    several times faster. ``jobs`` local worker processes, or the Dask ``cluster``
    (:func:`cobot_drake.executor.make_executor`); the files do not depend on either. ``progress``:
    show a progress bar on stderr. Holds ``out``'s lock (:func:`output_folder`) throughout."""
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; known: {', '.join(ENGINES)}")
    conditions = conditions_from(tuple(conditions) + (("proactive_offline",) if offline_robot else ()))
    for c in conditions:  # a condition that cannot be configured fails here, before any run
        CONDITIONS[c].config(base_cfg, 0)
    with output_folder(out):
        run_all([(c, k, base_cfg, out) for c, k in product(conditions, range(scenarios))], jobs, progress, engine,
                cluster, desc="experiment")
        return aggregate(out, scenarios, base_cfg, conditions)


class OutputError(OSError):
    """``--out`` cannot be used: not writable, full, or held by another experiment."""


_HELD: dict[Path, object] = {}  # the output folders this process holds the lock of, and their lock files


@contextmanager
def output_folder(out: Path):
    """Make ``out`` (and check that it takes a file), then hold its lock, ``out/.lock``, while the
    block runs: a second experiment on the same folder is refused (:class:`OutputError`) instead
    of interleaving its files. The lock is the kernel's (``flock``), so a killed experiment leaves
    none behind and a rerun resumes. Re-entrant within one process."""
    import errno
    import fcntl
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(exc.errno, f"cannot create the output folder {out}: {exc.strerror}") from None
    key = out.resolve()
    if key in _HELD:
        yield out
        return
    try:
        lock = open(out / ".lock", "a+")
    except OSError as exc:
        raise OutputError(exc.errno, f"cannot write to the output folder {out}: {exc.strerror}") from None
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        lock.seek(0)
        holder = lock.read().strip() or "another process"
        lock.close()
        raise OutputError(errno.EBUSY, f"another experiment ({holder}) is writing to {out}; wait for it to end "
                                       f"or choose another --out") from None
    try:
        lock.truncate(0)
        lock.write(f"pid {os.getpid()}\n")
        lock.flush()
        probe = out / f".probe-{os.getpid()}"
        probe.write_bytes(b"\0" * 4096)  # a full disk or a read-only folder fails here, before any run
        probe.unlink()
    except OSError as exc:
        lock.close()
        raise OutputError(exc.errno, f"cannot write to the output folder {out}: {exc.strerror}") from None
    _HELD[key] = lock
    try:
        yield out
    finally:
        del _HELD[key]
        lock.close()


@contextmanager
def replacing(path: Path):
    """Yield a temporary name beside ``path``; once the block has written it, rename it to
    ``path``. A kill leaves the old file or the new one, never half of one."""
    tmp = path.with_name(path.name + ".tmp")
    yield tmp
    tmp.replace(path)


def write_atomic(path: Path, text: str) -> None:
    with replacing(path) as tmp:
        tmp.write_text(text)


def save_figure(fig, path: Path, dpi: int) -> None:
    with replacing(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip("."))


def run_all(runs, jobs: int, progress=True, engine="diagram", cluster=None, desc="runs") -> None:
    """Run each ``(condition, scenario, config, out)`` of ``runs`` whose folder is not complete yet."""
    from .executor import make_executor
    todo = [(c, k, cfg, out) for c, k, cfg, out in runs if not (run_dir(out, c, k) / "summary.json").is_file()]
    for out in {r[3] for r in runs}:
        out.mkdir(parents=True, exist_ok=True)
    if not todo:
        return
    with make_executor(jobs, cluster) as executor:
        for _ in executor.imap_unordered(run_one, [(*r, engine) for r in todo], desc=desc, progress=bool(progress),
                                         initial=len(runs) - len(todo), total=len(runs)):
            pass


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
    from .collab.metrics import TASK_ID_COLUMNS, task_columns, task_row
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


def _task_column(rows, cond, column):
    """{scenario: {task: value}} of one per-task column of one condition."""
    out: dict = {}
    for r in rows:
        if r["condition"] == cond:
            out.setdefault(int(r["scenario"]), {})[int(r["task"])] = r[column]
    return out


def per_bin_markdown(rows, n_tasks: int) -> str:
    """Success per block of ten tasks, per condition (pooled over scenarios)."""
    bins = [(a, min(a + 9, n_tasks)) for a in range(1, n_tasks + 1, 10)]
    conds = list(dict.fromkeys(r["condition"] for r in rows))
    lines = ["", "Success rate per block of tasks (pooled over scenarios).", "",
             "| condition | " + " | ".join(f"tasks {a}–{b}" for a, b in bins) + " |", "|---|" + "---|" * len(bins)]
    for c in conds:
        cells = []
        for a, b in bins:
            sel = [r["success"] for r in rows if r["condition"] == c and a <= r["task"] <= b]
            cells.append(f"{100 * np.mean(sel):.1f} %" if sel else "–")
        lines.append(f"| {CONDITIONS[c].label} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _type_order(cfg: ScenarioConfig) -> tuple[str, ...]:
    from .collab.human import load_schedule, model_file
    return load_schedule(model_file("schedule.yaml", cfg.models_dir)).type_names


# --- presentation -----------------------------------------------------------------------------
def _cell(v, ci=None, pct=False):
    """A mean and its 95 % t half-width; a share whose interval would pass 0 or 100 % shows the
    interval clipped to them, in brackets, instead."""
    if v is None:
        return "–"
    if pct:
        if ci is not None and (v - ci < 0.0 or v + ci > 1.0):
            return f"{100 * v:.1f} % [{100 * max(0.0, v - ci):.1f}–{100 * min(1.0, v + ci):.1f}]"
        return f"{100 * v:.1f} %" + (f" ± {100 * ci:.1f}" if ci is not None else "")
    return f"{v:.2f}" + (f" ± {ci:.2f}" if ci is not None else "")


BRIEF_METRICS = ("success_rate", "warnings_per_scenario", "mean_reward", "mean_task_duration_s")


def brief_table(table: dict, width: int = 100) -> str:
    """Table 1 without its reference columns, as aligned text of at most ``width`` columns: the
    metrics of :data:`BRIEF_METRICS`, a column per condition run (mean ± 95 % t half-width); more
    conditions than fit go on into a further table below."""
    def render(conds):
        rows = [["", *(CONDITIONS[c].label for c in conds)]]
        for key in BRIEF_METRICS:
            m = METRICS[key]
            rows.append([m.label, *(_cell(table[c][key], table[c]["ci95"][key], m.percent) for c in conds)])
        widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
        return ["  ".join(cell.rjust(w) if i else cell.ljust(w) for i, (cell, w) in enumerate(zip(r, widths))).rstrip()
                for r in rows]

    blocks, chunk = [], []
    for c in [c for c in table if c != "_meta"]:
        if chunk and max(map(len, render(chunk + [c]))) > width:
            blocks.append(render(chunk))
            chunk = []
        chunk.append(c)
    blocks.append(render(chunk))
    return "\n\n".join("\n".join(b) for b in blocks)


def headline(table: dict, claims: list[dict]) -> str:
    """One sentence on what the run shows: the proactive robot's success and warnings beside the
    reactive robot's (with the paired test over scenarios), and the authors' robot's if it ran."""
    if "proactive" not in table or "reactive" not in table:
        return ""
    p, r = table["proactive"], table["reactive"]
    claim = next((c for c in claims if c["claim"] == "proactive succeeds more than reactive (long run)"), None)
    test = f" (tasks {claim['tasks']}: paired p = {claim['p_value']:.3f}, {claim['verdict']})" if claim else ""
    authors = (f"; the authors' proactive robot {100 * table['authors_proactive']['success_rate']:.1f} %"
               if "authors_proactive" in table else "")
    return (f"Under the {table['_meta']['reactions']} human, our proactive robot succeeded in "
            f"{100 * p['success_rate']:.1f} % of tasks against the reactive robot's {100 * r['success_rate']:.1f} %"
            f"{test}{authors}, with {p['warnings_per_scenario']:.1f} warnings per scenario against "
            f"{r['warnings_per_scenario']:.1f}.")


def table_markdown(table: dict) -> str:
    """Table 1: a row per metric of the registry; a column per condition, with the reference
    columns (the paper, the authors' logs, their first attempts) of the robot it reproduces before it."""
    meta = table["_meta"]
    conds = [c for c in PAPER_COLUMNS if c in table] + [c for c in table if c not in PAPER_COLUMNS and c != "_meta"]
    header, cols = ["metric"], []
    for c in conds:
        ref = CONDITIONS[c].paper or c
        shown_before = any((CONDITIONS[o].paper or o) == ref for o in conds[:conds.index(c)])
        for column in REFERENCES:
            if not shown_before and any(m.references.get(column, {}).get(ref) is not None for m in METRICS.values()):
                header.append(f"{CONDITIONS[ref].label} ({column})")
                cols.append((ref, column))
        header.append(f"{CONDITIONS[c].label} (ours)")
        cols.append((c, None))
    lines = [f"Table 1, the paper's and the authors' logs' numbers beside ours ({meta['scenarios']} scenarios × "
             f"{meta['tasks']} tasks, HAR {meta['har']}, reactions {meta.get('reactions', 'paper')}; ours: mean ± the "
             f"half-width of the 95 % Student-t interval over scenarios; for a share whose interval would pass 0 or "
             f"100 %, that interval clipped to them, in brackets).", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for key, m in METRICS.items():
        cells = [_cell(m.references.get(column, {}).get(c), pct=m.percent) if column else
                 _cell(table[c][key], table[c]["ci95"][key], m.percent) for c, column in cols]
        lines.append(f"| {m.label} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _verdict(mean: float, expect: int, p: float, n: int) -> str:
    if smallest_p(n) >= 0.05:  # no outcome of the test could reach significance
        seen = "same direction" if mean != 0 and (mean > 0) == (expect > 0) else "not in its direction"
        return f"cannot be tested with {n} scenarios (p ≥ {smallest_p(n):.3f}; run 6 or more): {seen}"
    if (mean > 0) != (expect > 0) or mean == 0:
        return "not supported"
    if p < 0.05:
        return "supported"
    return "same direction, not significant"


@dataclass(frozen=True)
class Claim:
    """A claim of the paper about one metric: ``a`` against ``b`` over the late tasks (the second
    half) or all of them, expected larger (+1) or smaller (-1)."""

    text: str
    metric: str
    a: str
    b: str
    expect: int
    tasks: str = "all"  # all | late


CLAIMS = (
    Claim("proactive succeeds more than reactive (long run)", "success_rate", "proactive", "reactive", +1, "late"),
    Claim("reactive succeeds more than human alone (long run)", "success_rate", "reactive", "human_alone", +1, "late"),
    Claim("proactive succeeds more than human alone (long run)", "success_rate", "proactive", "human_alone", +1,
          "late"),
    Claim("proactive draws fewer warnings than reactive", "warnings_per_scenario", "proactive", "reactive", -1),
    Claim("proactive tasks are shorter than reactive ones", "mean_task_duration_s", "proactive", "reactive", -1),
    Claim("the authors' proactive robot succeeds more than reactive (long run)", "success_rate", "authors_proactive",
          "reactive", +1, "late"),
    Claim("the authors' proactive robot draws fewer warnings than reactive", "warnings_per_scenario",
          "authors_proactive", "reactive", -1),
    Claim("the authors' proactive robot's tasks are shorter than reactive ones", "mean_task_duration_s",
          "authors_proactive", "reactive", -1),
)


def _per_scenario(rows, cond, column, first, last):
    """Per scenario (in order), a per-task column of ``per_task.csv`` averaged over tasks first..last."""
    out = []
    for _, tasks in sorted(_task_column(rows, cond, column).items()):
        sel = [v for k, v in tasks.items() if first <= k <= last and v is not None]
        out.append(float(np.mean(sel)) if sel else None)
    return out


def check_claims(rows, n_tasks: int) -> list[dict]:
    """Each claim of :data:`CLAIMS` whose conditions were run, then parity in the first 10 tasks
    and a growing proactive advantage, as paired permutation tests over scenarios, on the rows of
    ``per_task.csv``."""
    claims = []
    runs = {r["condition"] for r in rows}
    for c in CLAIMS:
        if c.a not in runs or c.b not in runs:
            continue
        first, last = (n_tasks // 2 + 1, n_tasks) if c.tasks == "late" else (1, n_tasks)
        col = METRICS[c.metric].task_column
        xa, xb = _per_scenario(rows, c.a, col, first, last), _per_scenario(rows, c.b, col, first, last)
        diff = [x - y for x, y in zip(xa, xb)]
        p = paired_permutation_p(diff)
        mean = float(np.mean(diff))
        claims.append({"claim": c.text, "tasks": f"{first}–{last}", "mean_difference": mean, "p_value": p,
                       "scenarios": len(diff), "verdict": _verdict(mean, c.expect, p, len(diff))})
    if "proactive" not in runs or "reactive" not in runs:
        return claims
    success = METRICS["success_rate"].task_column
    first = min(10, n_tasks)
    xa = _per_scenario(rows, "proactive", success, 1, first)
    xb = _per_scenario(rows, "reactive", success, 1, first)
    diff = [x - y for x, y in zip(xa, xb)]
    p = paired_permutation_p(diff)
    claims.append({"claim": "no real difference in the first 10 tasks", "tasks": f"1–{first}",
                   "mean_difference": float(np.mean(diff)), "p_value": p, "scenarios": len(diff),
                   "verdict": "supported (no significant difference)" if p >= 0.05 else "not supported"})
    if n_tasks > first:
        early = np.array(diff)
        later = np.array([x - y for x, y in zip(_per_scenario(rows, "proactive", success, first + 1, n_tasks),
                                                 _per_scenario(rows, "reactive", success, first + 1, n_tasks))])
        p = paired_permutation_p(later - early)
        claims.append({"claim": "the proactive advantage grows after the first 10 tasks",
                       "tasks": f"{first + 1}–{n_tasks} vs 1–{first}", "mean_difference": float(np.mean(later - early)),
                       "p_value": p, "scenarios": len(early),
                       "verdict": _verdict(float(np.mean(later - early)), +1, p, len(early))})
    return claims


def breakdown_markdown(runs, types=()) -> str:
    """Where the conditions differ: success per human type (``types`` first, in their order, then
    any other type the runs met), and what the proactive belief made of each true situation
    (pooled over scenarios)."""
    from collections import Counter
    seen = [t.human_type for r in runs.values() for _, ts in r for t in ts]
    types = tuple(types) + tuple(dict.fromkeys(t for t in seen if t not in types))
    lines = ["## Where the conditions differ", "", "Success rate per human type (pooled tasks; in brackets their number "
             "and the 95 % Wilson interval of the rate; tasks of one scenario are not independent, so read it as a "
             "lower bound on the uncertainty).", "",
             "| condition | " + " | ".join(types) + " |", "|---|" + "---|" * len(types)]
    for cond, scenario_runs in runs.items():
        tasks = [t for _, ts in scenario_runs for t in ts]
        cells = []
        for ty in types:
            sel = [t.outcome == "success" for t in tasks if t.human_type == ty]
            if sel:
                low, high = wilson_interval(sum(sel), len(sel))
                cells.append(f"{100 * np.mean(sel):.1f} % ({len(sel)}; {100 * low:.0f}–{100 * high:.0f})")
            else:
                cells.append("–")
        lines.append(f"| {CONDITIONS[cond].label} | " + " | ".join(cells) + " |")
    if "proactive" in runs:
        decisions = [d for _, ts in runs["proactive"] for t in ts for d in t.decisions]
        lines += ["", "What the proactive belief (argmax after each observation) made of each true situation.", "",
                  "| true situation | decisions | estimated right | most common estimates |", "|---|---|---|---|"]
        for truth in sorted({d.truth for d in decisions}):
            est = Counter(d.estimate for d in decisions if d.truth == truth)
            n = sum(est.values())
            top = ", ".join(f"{e} {100 * c / n:.0f} %" for e, c in est.most_common(3))
            lines.append(f"| {truth} | {n} | {100 * est[truth] / n:.1f} % | {top} |")
    return "\n".join(lines) + "\n"


def report_markdown(table: dict, claims: list[dict], breakdown: str = "") -> str:
    lines = ["# Reproducing Görür et al. (HRI 2018): Table 1 and Figures 6–7", "", table_markdown(table), "",
             "![Figure 6](fig6.png)", "", "![Figure 7](fig7.png)", "", "## The paper's claims, checked", "",
             "Paired sign-flip permutation tests on per-scenario means (common random numbers: scenario k has "
             "the same seed in every condition). With n scenarios the exact test cannot give p below 2/2^n "
             "(0.062 for the paper's 5): use `--scenarios 30` for significance.", "",
             "| claim | tasks | mean difference | p | verdict |", "|---|---|---|---|---|"]
    for c in claims:
        lines.append(f"| {c['claim']} | {c['tasks']} | {c['mean_difference']:+.3f} | {c['p_value']:.3f} | "
                     f"{c['verdict']} |")
    if breakdown:
        lines += ["", breakdown.rstrip("\n")]
    return "\n".join(lines) + "\n"


def _moving(x, w=5):
    x = np.asarray(x, dtype=float)
    return np.array([np.nanmean(x[max(0, i - w + 1):i + 1]) for i in range(len(x))])


# Figure 7's first four panels: (metric, how it is drawn over the task index, title, robots only)
FIG7_PANELS = (("mean_reward", "cumulative", "(a) cumulative reward", True),
               ("success_rate", "moving", "(b) success rate (moving avg, 5)", False),
               ("warnings_per_scenario", "cumulative", "(c) cumulative warnings", True),
               ("mean_task_duration_s", "moving", "(d) task duration, s (moving avg, 5)", False))


def figures(rows, runs, out: Path, n_tasks: int) -> None:
    """Figure 6 (time per human state over the task index, from the task logs) and Figure 7 (its
    panels from the metric registry, :data:`FIG7_PANELS`, plus the proactive robot's estimation
    accuracy, from the rows of ``per_task.csv``)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    idx = np.arange(1, n_tasks + 1)
    shown = [c for c in FIGURE_CONDITIONS if c in runs]

    def per_task(cond, column):
        by_scenario = _task_column(rows, cond, column)
        m = np.full((len(by_scenario), n_tasks), np.nan)
        for i, (_, tasks) in enumerate(sorted(by_scenario.items())):
            for k, v in tasks.items():
                m[i, k - 1] = np.nan if v is None else v
        return m

    # Figure 6: average time in each human state per task index, with quadratic trend fits
    states = ["Evaluating", "NoAttention", "FailedToGrasp", "Tired", "Recovery", "WarningTheRobot"]
    unexpected = ["NoAttention", "FailedToGrasp", "Tired", "Recovery"]
    fig, ax = plt.subplots(figsize=(9, 5))
    all_runs = [r for c in DEFAULT_CONDITIONS if c in runs for r in runs[c]]
    for s in states + ["sum of unexpected behaviours"]:
        m = np.full((len(all_runs), n_tasks), np.nan)
        for i, (_, tasks) in enumerate(all_runs):
            for t in tasks:
                st = t.state_time_s
                m[i, t.index - 1] = sum(st.get(u, 0.0) for u in unexpected) if s.startswith("sum") else st.get(s, 0.0)
        y = np.nanmean(m, axis=0)
        line = ax.plot(idx, y, "o", ms=3, alpha=0.6, label=None if n_tasks >= 3 else s)[0]
        if n_tasks >= 3:
            coef = np.polyfit(idx, y, 2)
            ax.plot(idx, np.maximum(np.polyval(coef, idx), 0.0), "-", color=line.get_color(), label=s,
                    lw=2.5 if s.startswith("sum") else 1.5)
    ax.set_xlabel("task index")
    ax.set_ylabel("average time in state (s)")
    ax.set_title("Figure 6: time the humans spend in each state (all conditions; dots: means, lines: quadratic fits)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, out / "fig6.png", dpi=110)
    plt.close(fig)

    # Figure 7
    fig, axes = plt.subplots(1, len(FIG7_PANELS) + 1, figsize=(20, 4))
    with_robot = {c for c in shown if runs[c] and runs[c][0][0].get("robot") != "none"}
    for ax, (key, how, title, robots_only) in zip(axes, FIG7_PANELS):
        for cond in shown:
            if robots_only and cond not in with_robot:
                continue
            values = per_task(cond, METRICS[key].task_column)
            y = np.nanmean(np.nancumsum(values, axis=1), axis=0) if how == "cumulative" else \
                _moving(np.nanmean(values, axis=0))
            ax.plot(idx, y, color=COLOURS.get(cond), label=CONDITIONS[cond].label)
        ax.set_title(title, fontsize=10)

    for cond in shown:
        if cond in with_robot:
            a = np.nanmean(per_task(cond, METRICS["estimation_accuracy"].task_column), axis=0)
            axes[-1].plot(idx, _moving(a), color=COLOURS.get(cond), label=CONDITIONS[cond].label)
    axes[-1].set_title("(e) estimation accuracy (moving avg, 5)", fontsize=10)
    for ax in axes:
        ax.set_xlabel("task index")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out / "fig7.png", dpi=100)
    plt.close(fig)


LEARNING_FIGURE = "fig_learning.png"


def learning_figure(runs, out: Path, n_tasks: int, shown: int = 4) -> bool:
    """The robot learning her answers: for the ``shown`` take-over situations most answered, the
    posterior P(she refuses a take-over) at the end of each task, mean over scenarios, per learning
    condition. Written as :data:`LEARNING_FIGURE`; False (and nothing written) without a learning run."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    learning = [c for c in runs if any(t.learned for _, tasks in runs[c] for t in tasks)]
    if not learning:
        (out / LEARNING_FIGURE).unlink(missing_ok=True)  # a figure of earlier runs would be stale
        return False
    fig, axes = plt.subplots(1, len(learning), figsize=(6 * len(learning), 4), squeeze=False)
    for ax, cond in zip(axes[0], learning):
        answered: dict[str, float] = {}
        for _, tasks in runs[cond]:
            for key, _, n in tasks[-1].learned:
                if key.startswith("grasp:"):
                    answered[key] = answered.get(key, 0.0) + n
        for key in sorted(answered, key=answered.get, reverse=True)[:shown]:
            m = np.full((len(runs[cond]), n_tasks), np.nan)
            for i, (_, tasks) in enumerate(runs[cond]):
                last = np.nan
                for t in tasks:
                    last = next((mean for k, mean, _ in t.learned if k == key), last)
                    m[i, t.index - 1] = last
            seen = np.isfinite(m).sum(axis=0)  # scenarios whose robot had learned it by that task
            mean = np.where(seen > 0, np.nansum(m, axis=0) / np.maximum(seen, 1), np.nan)
            ax.plot(np.arange(1, n_tasks + 1), mean, label=key.removeprefix("grasp:"))
        ax.set_title(f"{CONDITIONS[cond].label}: P(she refuses a take-over), learned", fontsize=10)
        ax.set_xlabel("task index")
        ax.set_ylim(0, 1)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, title="the robot's estimate of her situation", title_fontsize=8)
    fig.tight_layout()
    save_figure(fig, out / LEARNING_FIGURE, dpi=100)
    plt.close(fig)
    return True


# --- beyond the paper: one-factor-at-a-time ablations --------------------------------------
@dataclass(frozen=True)
class Axis:
    """One ablation axis: its default values, the conditions it touches, how a value changes the
    scenario config, and the values it accepts (from the scenario schema where it is one field)."""

    name: str
    values: tuple[float, ...]
    conditions: tuple[str, ...]
    apply: Callable[[ScenarioConfig, float], ScenarioConfig]
    low: float
    high: float
    whole: bool = False  # only whole numbers
    flag: str = ""  # its command-line flag (default --name-with-dashes)

    @property
    def cli(self) -> str:
        return self.flag or "--" + self.name.replace("_", "-")

    def check(self, values) -> None:
        bad = [v for v in values if not self.low <= v <= self.high or (self.whole and v != int(v))]
        if bad:
            raise ValueError(f"{self.cli} values must lie in [{self.low:g}, {self.high:g}]"
                             f"{' and be whole numbers' if self.whole else ''}, got {bad}")


def _har_error(cfg, value):
    from .collab.har import noise_for_error
    if value == 0.0:
        return dataclasses.replace(cfg, har="oracle")
    return dataclasses.replace(cfg, har="model", har_noise_m=noise_for_error(value))


def _trials_setting():
    from .pomdp.planners import PLANNERS
    return next(s for s in PLANNERS["despot"].settings if s.name == "trials")


ROBOTS_ONLY = ("proactive", "reactive")  # HAR and trust do not touch the human alone
ABLATION_AXES: dict[str, Axis] = {a.name: a for a in (
    Axis("har_error", (0.0, 0.1, 0.2, 0.3), ROBOTS_ONLY, _har_error, 0.0, 0.5),
    Axis("trust", (0.0, 0.5, 1.0), ROBOTS_ONLY, lambda c, v: dataclasses.replace(c, trust_probability=v),
         FIELDS["trust_probability"].low, FIELDS["trust_probability"].high, flag="--trust-probability"),
    Axis("t_max_s", (20.0, 30.0, 40.0), DEFAULT_CONDITIONS, lambda c, v: dataclasses.replace(c, t_max_s=v),
         FIELDS["t_max_s"].low, FIELDS["t_max_s"].high),
    # the online planning budget: the proactive robot only
    Axis("despot_trials", (5.0, 30.0, 100.0), ("proactive",),
         lambda c, v: dataclasses.replace(c, planner=c.planner.with_settings(trials=int(v))),
         _trials_setting().low, _trials_setting().high, whole=True),
)}


def run_ablation(base_cfg, axes: dict, scenarios: int, out: Path, jobs: int, progress=True,
                 cluster: str | None = None) -> Path:
    """Vary one setting at a time (the others at their defaults) for the conditions each axis
    touches (:data:`ABLATION_AXES`). Every point's runs go to one executor at once (``jobs``
    local processes or the Dask ``cluster``), each point in its folder ``out/AXIS=VALUE``.
    Writes one tidy CSV, ``ablation.csv``, and a plot per axis."""
    import csv
    points = [(axis, v, out / f"{axis}={v:g}", ABLATION_AXES[axis].apply(base_cfg, v))
              for axis, values in axes.items() for v in values]
    with output_folder(out):
        run_all([(c, k, cfg, folder) for axis, _, folder, cfg in points for c in ABLATION_AXES[axis].conditions
                 for k in range(scenarios)], jobs, progress, cluster=cluster, desc="ablation")
        rows = []
        for axis, value, folder, cfg in points:
            for c in ABLATION_AXES[axis].conditions:
                with_robot = CONDITIONS[c].robot(cfg) != "none"
                for summary, tasks in load_runs(folder, c, scenarios):
                    rows.append({"axis": axis, "value": value, "condition": c, "scenario": summary["scenario"],
                                 **scenario_metrics(tasks, with_robot)})
        with replacing(out / "ablation.csv") as tmp, tmp.open("w", newline="") as f:
            w = csv.DictWriter(f, ["axis", "value", "condition", "scenario", *METRICS])
            w.writeheader()
            w.writerows(rows)
        _ablation_plots(rows, axes, out)
    return out / "ablation.csv"


def _ablation_plots(rows, axes, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown = [k for k, m in METRICS.items() if m.plot]
    colours = {c: COLOURS[c] for c in DEFAULT_CONDITIONS}
    for axis, values in axes.items():
        fig, panels = plt.subplots(1, len(shown), figsize=(16, 3.6))
        for ax, m in zip(panels, shown):
            for c in colours:
                xs, ys, es = [], [], []
                for v in values:
                    vals = [r[m] for r in rows if r["axis"] == axis and r["value"] == v and r["condition"] == c
                            and r[m] is not None]
                    if vals:
                        mean, half = mean_ci95(vals)
                        xs.append(v)
                        ys.append(mean)
                        es.append(0.0 if math.isinf(half) else half)
                if xs:
                    ax.errorbar(xs, ys, yerr=es, marker="o", capsize=3, color=colours[c], label=CONDITIONS[c].label)
            ax.set_title(METRICS[m].label, fontsize=10)
            ax.set_xlabel(axis)
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
        fig.suptitle(f"ablation over {axis} (mean ± 95 % t-interval over scenarios)", fontsize=11)
        fig.tight_layout()
        save_figure(fig, out / f"ablation_{axis}.png", dpi=100)
        plt.close(fig)
