"""Calibration of the simulated human against the authors' logged runs (AUTHORS-LOGS §3–§4).

    report = calibrate(ScenarioConfig(reactions="logged"), scenarios=30, out=Path("out/cal"), jobs=2)

Runs the human alone, and with the reactive and the proactive robot, on the plant-free runner
(the diagram's world: ``tests/test_parity.py``) for scenarios 0..n-1, and compares each figure
the logs give with ours. Each row is (name, ours, authors, tolerance, pass), written to
``calibration.json`` and ``calibration.md``. Tolerances, and why:

* a share from the logs (k of n): ours must lie in the 95 % Wilson interval of k/n, the range
  the authors' own value could have come from with that few tasks;
* a mean time per task in a state over 20 logged tasks: ±max(1.5 s, 30 %), because the logs give
  no spread and a mean of 20 tasks whose times vary by about their own size is that uncertain;
* a mean count of attempts per task (80 logged tasks): ±0.25;
* a median step duration: ours within the logged inter-quartile range (±25 % where the logs give
  no range).

This calibrates only the human side (types, schedule, timing, reactions): the robots are never
fitted to it.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from .scenario import ScenarioConfig
from .stats import wilson_interval

BINS = ((1, 10), (11, 20), (21, 30), (31, 40))
# the authors' types, read as ours (their default mood ran their stubborn file and behaves like our normal
# worker; their thinker stalls and retries, read as our stubborn; AUTHORS-LOGS §3)
TYPE_OF_AUTHORS = {"normal": "default", "stubborn": "thinker", "tired": "tired", "distracted": "distracted"}

# AUTHORS-LOGS §3: the human alone (2 runs × 40 tasks; n = 20 per bin)
ALONE_SUCCESS_BY_BIN = ((17, 20), (14, 20), (10, 20), (5, 20))
ALONE_SUCCESS_BY_TYPE = {"normal": (29, 35), "stubborn": (7, 20), "tired": (8, 18), "distracted": (2, 7)}
SUCCESS_PER_ATTEMPT_BY_BIN = ((17, 27), (14, 28), (10, 26), (5, 17))
SECONDS_IN_STATE_BY_BIN = {"Evaluating": (12.8, 11.9, 15.5, 13.0), "FailedToGrasp": (1.0, 2.9, 3.0, 2.6),
                           "NoAttention": (0.0, 0.0, 0.7, 0.9), "Tired": (0.0, 0.0, 0.0, 4.7)}
ATTEMPTS_PER_TASK = 1.23
# median [IQR] from one human step to the next (all conditions); None: no range given
STEP_DURATIONS = {("TaskHuman", "idle"): (4.1, 3.1, 5.6), ("Evaluating", "idle"): (6.4, 4.5, 8.5),
                  ("*", "failed attempt"): (7.6, 6.4, 8.4), ("FailedToGrasp", "idle"): (7.1, 5.6, 10.1),
                  ("Evaluating", "lookAround"): (7.1, None, None), ("NoAttention", "lookAround"): (6.8, 4.7, 9.1),
                  ("WarningTheRobot", "warnRobot"): (9.2, 6.9, 10.8), ("Tired", "walkAway"): (11.9, 7.5, 15.9)}
# AUTHORS-LOGS §4: take-overs refused (stop gesture / grasps), by when the take-over began and by her state
REFUSED_BY_TIME = {"reactive": {(10, 15): (11, 12), (15, 20): (20, 35), (20, 25): (18, 51), (25, 30): (4, 30),
                                (30, 99): (3, 11)},
                   "proactive": {(10, 15): (1, 2), (15, 20): (2, 11), (20, 25): (2, 23), (25, 30): (1, 17),
                                 (30, 99): (0, 3)}}
REFUSED_BY_STATE = {"reactive": {("FailedToGrasp",): (24, 40), ("Evaluating",): (21, 59), ("Tired",): (0, 10),
                                 ("NoAttention", "RobotIsWarned", "Recovery"): (2, 13)},
                    "proactive": {("Evaluating",): (6, 32), ("FailedToGrasp",): (0, 14),
                                  ("Tired", "NoAttention", "Recovery"): (0, 10)}}


def _row(name, ours, authors, low, high, tolerance, n_ours=None):
    ok = ours is not None and low - 1e-12 <= ours <= high + 1e-12
    return {"name": name, "ours": ours, "authors": authors, "tolerance": tolerance, "low": low, "high": high,
            "pass": bool(ok), "n_ours": n_ours}


def _share_row(name, ours_k, ours_n, k, n):
    low, high = wilson_interval(k, n)
    return _row(name, ours_k / ours_n if ours_n else None, k / n, low, high,
                f"95 % Wilson interval of {k}/{n}", ours_n)


def _run(cfg, robot):
    from .collab.episode import ScenarioRunner
    return ScenarioRunner.from_config(dataclasses.replace(cfg, robot=robot)).run()


def _runs(base: ScenarioConfig, robot: str, scenarios: int, jobs: int, cluster=None, progress=True):
    """The task logs of scenarios 0..n-1 with ``robot``, in scenario order, whatever the executor."""
    from .executor import make_executor
    todo = [(dataclasses.replace(base, seed=k, tasks=40), robot) for k in range(scenarios)]
    if jobs <= 1 and cluster is None:
        return [_run(*a) for a in todo]
    with make_executor(jobs, cluster) as executor:
        done = {item[0].seed: logs for item, logs in executor.imap_unordered(
            _run, todo, desc=f"calibration ({robot})", progress=progress)}
    return [done[k] for k in range(scenarios)]


def human_rows(tasks) -> list[dict]:
    """The human-alone rows from human-alone task logs."""
    rows = []
    for (a, b), (k, n) in zip(BINS, ALONE_SUCCESS_BY_BIN):
        sel = [t for t in tasks if a <= t.index <= b]
        rows.append(_share_row(f"alone: success, tasks {a}-{b}", sum(t.outcome == "success" for t in sel), len(sel), k, n))
    for ty, (k, n) in ALONE_SUCCESS_BY_TYPE.items():
        sel = [t for t in tasks if t.human_type == ty]
        rows.append(_share_row(f"alone: success, type {ty} (theirs: {TYPE_OF_AUTHORS[ty]})",
                               sum(t.outcome == "success" for t in sel), len(sel), k, n))
    for (a, b), (k, n) in zip(BINS, SUCCESS_PER_ATTEMPT_BY_BIN):
        sel = [t for t in tasks if a <= t.index <= b]
        attempts = sum(a_ == "graspAttempt" for t in sel for _, a_, _, _ in t.human_steps)
        won = sum(t.who == "human" for t in sel)
        rows.append(_share_row(f"alone: success per own grasp attempt, tasks {a}-{b}", won, attempts, k, n))
    for state, values in SECONDS_IN_STATE_BY_BIN.items():
        for (a, b), theirs in zip(BINS, values):
            sel = [t.state_time_s.get(state, 0.0) for t in tasks if a <= t.index <= b]
            tol = max(1.5, 0.3 * theirs)
            rows.append(_row(f"alone: seconds per task in {state}, tasks {a}-{b}", float(np.mean(sel)), theirs,
                             theirs - tol, theirs + tol, "±max(1.5 s, 30 %)", len(sel)))
    attempts = [sum(a_ == "graspAttempt" for _, a_, _, _ in t.human_steps) for t in tasks]
    rows.append(_row("alone: grasp attempts per task", float(np.mean(attempts)), ATTEMPTS_PER_TASK,
                     ATTEMPTS_PER_TASK - 0.25, ATTEMPTS_PER_TASK + 0.25, "±0.25", len(attempts)))
    return rows


def step_rows(tasks) -> list[dict]:
    """Median step durations by (state, action), from one step to the next (steps the task's end cut short are left out)."""
    rows = []
    for (state, action), (median, q1, q3) in STEP_DURATIONS.items():
        durations = []
        for t in tasks:
            steps = t.human_steps
            for i, (s, a, start, dur) in enumerate(steps[:-1]):  # the last step ends with the task
                failed = a == "graspAttempt" and steps[i + 1][0] == "FailedToGrasp" if i + 1 < len(steps) else False
                if (action == "failed attempt" and failed) or (a == action and s == state):
                    durations.append(steps[i + 1][2] - start)
        ours = float(np.median(durations)) if durations else None
        low, high, tol = (q1, q3, "logged inter-quartile range") if q1 is not None else \
            (0.75 * median, 1.25 * median, "±25 % (no range logged)")
        name = f"step duration: {action}" if state == "*" else f"step duration: {state} / {action}"
        rows.append(_row(name, ours, median, low, high, tol, len(durations)))
    return rows


def refusal_rows(tasks, robot: str) -> list[dict]:
    rows = []
    takeovers = [(time, refused, state) for t in tasks for time, refused, state in t.takeovers]
    for (a, b), (k, n) in REFUSED_BY_TIME[robot].items():
        sel = [r for time, r, _ in takeovers if a <= time < b]
        label = f"{a}-{b} s" if b < 99 else f">= {a} s"
        rows.append(_share_row(f"{robot}: take-overs refused, begun at {label}", sum(sel), len(sel), k, n))
    for states, (k, n) in REFUSED_BY_STATE[robot].items():
        sel = [r for _, r, state in takeovers if state in states]
        rows.append(_share_row(f"{robot}: take-overs refused, her state {'/'.join(states)}", sum(sel), len(sel), k, n))
    return rows


def calibrate(base: ScenarioConfig, scenarios: int, out: Path, jobs: int = 1, progress=True,
              cluster: str | None = None) -> dict:
    """Every calibration row for the human of ``base`` (its reactions, types, timing); writes
    ``calibration.json`` and ``calibration.md`` to ``out``. ``jobs`` local processes or the Dask
    ``cluster`` (:func:`cobot_drake.executor.make_executor`)."""
    out.mkdir(parents=True, exist_ok=True)
    alone = [t for run in _runs(base, "none", scenarios, jobs, cluster, progress) for t in run]
    rows = human_rows(alone)
    everyone = list(alone)
    for robot in ("reactive", "proactive"):
        tasks = [t for run in _runs(base, robot, scenarios, jobs, cluster, progress) for t in run]
        everyone += tasks
        rows += refusal_rows(tasks, robot)
    rows += step_rows(everyone)
    report = {"reactions": base.reactions, "scenarios": scenarios, "rows": rows,
              "passed": sum(r["pass"] for r in rows), "total": len(rows)}
    (out / "calibration.json").write_text(json.dumps(report, indent=2) + "\n")
    (out / "calibration.md").write_text(calibration_markdown(report))
    return report


# why a row may not pass with the human side alone (shown under the table for each failing row)
EXPLANATIONS = (
    ("proactive: take-overs refused", "These depend on when, and in which of her states, the robot takes over: a "
     "property of the robot. Our proactive robot takes over mostly when she has walked away or is tired (whom the "
     "logged human never refused); the logs' proactive robot took over while she was evaluating in 32 of 56 grasps "
     "(AUTHORS-LOGS §4). Matching these rows would mean fitting the robot to the logs, which the rule forbids."),
    ("reactive: take-overs refused, begun at", "Late take-overs: most of our reactive robot's take-overs after 20 s "
     "are re-grasps after she warned it off (its timeout rule fires again once the warning has been read). By then "
     "her steps last 6-9 s, as logged, so the product falls or the robot finishes before her next step, and she "
     "never answers. In the logs the late grasps were first take-overs of slower tasks."),
    ("alone: seconds per task in", "The time a type spends in a state late in the shift follows from its MDP and "
     "the type mix (schedule.yaml); the logs give the mean over 20 tasks of unknown types, so a miss here is within "
     "what the type mix of 20 tasks can shift."),
)


def _fmt(v, share: bool):
    if v is None:
        return "–"
    return f"{100 * v:.1f} %" if share else f"{v:.2f}"


def calibration_markdown(report: dict) -> str:
    lines = [f"# Calibration of the simulated human (reactions: {report['reactions']}, {report['scenarios']} scenarios "
             f"× 40 tasks)", "", f"{report['passed']} of {report['total']} rows pass. Authors: AUTHORS-LOGS §3–§4 "
             "(their logged runs); ours: the plant-free runner, the diagram's world.", "",
             "| row | ours | authors | accepted range | tolerance | n (ours) | pass |", "|---|---|---|---|---|---|---|"]
    for r in report["rows"]:
        share = "%" in r["tolerance"] and "Wilson" in r["tolerance"]
        lines.append(f"| {r['name']} | {_fmt(r['ours'], share)} | {_fmt(r['authors'], share)} | "
                     f"{_fmt(r['low'], share)} – {_fmt(r['high'], share)} | {r['tolerance']} | "
                     f"{r['n_ours'] if r['n_ours'] is not None else ''} | {'yes' if r['pass'] else '**no**'} |")
    failing = [r["name"] for r in report["rows"] if not r["pass"]]
    notes = [(prefix, text) for prefix, text in EXPLANATIONS if any(n.startswith(prefix) for n in failing)]
    if notes:
        lines += ["", "## Rows that do not pass, and why", ""]
        lines += [f"- **{prefix} …**: {text}" for prefix, text in notes]
    return "\n".join(lines) + "\n"
