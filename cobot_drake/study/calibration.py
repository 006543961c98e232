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
  no range);
* AUTHORS-LOGS §6 (the human of the reactive runs, step by step): a median or quartile of n logged
  values within two of its standard errors, 2 · c · σ / √n with σ = IQR / 1.349 (the normal
  approximation; c = 1.2533 for a median, 1.3626 for a quartile); a share within its Wilson interval.

This calibrates only the human side (types, schedule, timing, reactions): the robots are never
fitted to it.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from ..collab.human_types import WALKS_AWAY_FROM
from ..collab.reference_numbers import reference_numbers, shares
from ..scenario import ScenarioConfig
from ..stats import wilson_interval
from .folders import output_folder, write_atomic
from .runs import load_runs, run_all

BINS = ((1, 10), (11, 20), (21, 30), (31, 40))
# the authors' types, read as ours (their default mood ran their stubborn file and behaves like our normal
# worker; their thinker stalls and retries, read as our stubborn; AUTHORS-LOGS §3)
TYPE_OF_AUTHORS = {"normal": "default", "stubborn": "thinker", "tired": "tired", "distracted": "distracted"}

# the logs' numbers (collab/reference_numbers.yaml, each with where it is from)
_ALONE, _ANSWERS, _RUNS = (reference_numbers()[k] for k in ("human_alone", "answers", "reactive_runs"))


def _span(key: str) -> tuple[int, ...]:
    return tuple(int(x) for x in key.split("-"))  # "10-15" → (10, 15)


# AUTHORS-LOGS §3: the human alone (2 runs × 40 tasks; n = 20 per bin)
ALONE_SUCCESS_BY_BIN = shares(_ALONE["success_by_block"])
ALONE_SUCCESS_BY_TYPE = {ty: tuple(kn) for ty, kn in _ALONE["success_by_type"].items()}
SUCCESS_PER_ATTEMPT_BY_BIN = shares(_ALONE["success_per_attempt_by_block"])
SECONDS_IN_STATE_BY_BIN = {state: tuple(v) for state, v in _ALONE["seconds_in_state_by_block"].items()}
ATTEMPTS_PER_TASK = _ALONE["attempts_per_task"]
# median [IQR] from one human step to the next (all conditions); None: no range given
STEP_DURATIONS = {tuple(k.split("/")): tuple(v) for k, v in _ALONE["step_durations"].items()}
# AUTHORS-LOGS §4: take-overs refused (stop gesture / grasps), by when the take-over began and by her state
REFUSED_BY_TIME = {robot: {_span(k): tuple(v) for k, v in bins.items()}
                   for robot, bins in _ANSWERS["refused_by_time"].items()}
REFUSED_BY_STATE = {robot: {tuple(k.split("/")): tuple(v) for k, v in states.items()}
                    for robot, states in _ANSWERS["refused_by_state"].items()}


# AUTHORS-LOGS §6, from the 5 reactive runs (200 tasks, 50 per block of ten)
FIRST_ATTEMPT_MEDIAN_BY_BIN = tuple(_RUNS["first_attempt_median_by_block"])
FIRST_ATTEMPT_IQR = tuple(_RUNS["first_attempt_iqr"])  # tasks 1-10, the only block whose spread is logged
ATTEMPT_BEFORE_15S_BY_BIN = shares(_RUNS["attempt_before_15s_by_block"])
# her attempts that succeeded, the reactive runs and the human-alone runs pooled (one human for every condition)
ATTEMPT_SUCCESS_POOLED_BY_BIN = tuple((k + k2, n + n2) for (k, n), (k2, n2) in
                                      zip(shares(_RUNS["attempt_success_by_block"]), SUCCESS_PER_ATTEMPT_BY_BIN))
IN_FLIGHT_TAKEOVER_HER_SUCCESS = tuple(_RUNS["in_flight_takeover_her_success"])
STEP_GAP_BY_BIN = tuple(tuple(v) for v in _RUNS["step_gap_by_block"])  # median, q1, q3
STEP_GAPS_PER_BIN = _RUNS["step_gaps_per_block"]
WALKED_AWAY_TASKS = tuple(_RUNS["walked_away_tasks"])
WALKED_AWAY_NOT_TIRED = tuple(_RUNS["walked_away_not_tired"])  # walks away begun in a state other than Tired or Recovery
WALKED_AWAY_BEFORE_15S = tuple(_RUNS["walked_away_before_15s"])
TRIED_AGAIN_AFTER_REFUSAL = tuple(_RUNS["tried_again_after_refusal"])
GESTURE_DELAY_RANGE = tuple(_RUNS["gesture_delay_range"])  # the stop gesture's start after the take-over, first row
GESTURE_DELAY_TAIL = _RUNS["gesture_delay_tail"]  # the longest
LEAD_IN_BEFORE_GESTURE = tuple(_RUNS["lead_in_before_gesture"])  # refusals whose first row was idle or lookAround
MOOD_MIX = {_span(block): {ty: tuple(kn) for ty, kn in mix.items()} for block, mix in _RUNS["mood_mix"].items()}
# the calibration's pass counts before the world's second pass (event order, perception delay, drawn steps),
# and of the §6 rows before her timing and walks were recalibrated (both under reactions logged, 30 scenarios)
BASELINE = {"commit": "ffa3fdc", "reactions": "logged", "passed": 46, "total": 54,
            "world_commit": "3cfe136", "world_passed": 30, "world_total": 37}


def _row(name, ours, authors, low, high, tolerance, n_ours=None):
    ok = ours is not None and low - 1e-12 <= ours <= high + 1e-12
    return {"name": name, "ours": ours, "authors": authors, "tolerance": tolerance, "low": low, "high": high,
            "pass": bool(ok), "n_ours": n_ours}


def _share_row(name, ours_k, ours_n, k, n):
    low, high = wilson_interval(k, n)
    return _row(name, ours_k / ours_n if ours_n else None, k / n, low, high,
                f"95 % Wilson interval of {k}/{n}", ours_n)


# the calibration's runs: the human alone and with each robot, each a folder of its own
CALIBRATION_RUNS = {"human_alone": "none", "reactive": "reactive", "proactive": "proactive"}


def _runs(base: ScenarioConfig, scenarios: int, out: Path, jobs: int, cluster=None, progress=True) -> dict:
    """The task logs of scenarios 0..n-1 for each run kind, on the runner: every run a folder of
    ``out`` made the way every study makes them (:func:`.runs.run_all`), so a rerun resumes."""
    cfgs = {(name, k): dataclasses.replace(base, robot=robot, seed=base.seed + k, tasks=40)
            for name, robot in CALIBRATION_RUNS.items() for k in range(scenarios)}
    run_all([(name, k, cfg, out) for (name, k), cfg in cfgs.items()], jobs, progress, "runner", cluster,
            desc="calibration")
    return {name: [t for _, tasks in load_runs(out, name, scenarios) for t in tasks] for name in CALIBRATION_RUNS}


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


def _quantile_tolerance(iqr: float, n: int, median: bool) -> float:
    """Two standard errors of a sample median or quartile of n values (normal approximation)."""
    return 2.0 * (1.2533 if median else 1.3626) * (iqr / 1.349) / np.sqrt(n)


def _attempt_outcomes(t) -> list[bool]:
    """Her grasp attempts in task ``t`` that resolved: True where the lift landed, False where it failed
    (an attempt cut short by the task's end or taken over by the arm's lift is left out)."""
    steps, out = t.human_steps, []
    for i, (_, action, _, _) in enumerate(steps):
        if action != "graspAttempt":
            continue
        if i + 1 < len(steps):
            if steps[i + 1][0] == "FailedToGrasp":
                out.append(False)
        elif t.who == "human":
            out.append(True)
    return out


def _first_attempt_s(t) -> float | None:
    return next((start for _, action, start, _ in t.human_steps if action == "graspAttempt"), None)


def _refusals(t):
    """For each refused take-over: (its decision time, the first row after it, the first stop gesture's start)."""
    out = []
    for time, refused, _ in t.takeovers:
        if not refused:
            continue
        after = [(a, start) for _, a, start, _ in t.human_steps if start > time + 1e-9]
        gesture = next((start for a, start in after if a == "warnRobot"), None)
        out.append((time, after[0][0] if after else None, gesture))
    return out


def world_rows(reactive, alone) -> list[dict]:
    """AUTHORS-LOGS §6: the human of the reactive runs, step by step (``reactive``: those task logs;
    ``alone``: the human-alone logs, pooled with them for her attempts' success)."""
    rows = []
    q_iqr = FIRST_ATTEMPT_IQR[1] - FIRST_ATTEMPT_IQR[0]
    for (a, b), theirs, (k, n) in zip(BINS, FIRST_ATTEMPT_MEDIAN_BY_BIN, ATTEMPT_BEFORE_15S_BY_BIN):
        firsts = [f for t in reactive if a <= t.index <= b and (f := _first_attempt_s(t)) is not None]
        tol = _quantile_tolerance(q_iqr, k, median=True)
        rows.append(_row(f"world: her first grasp attempt, median s, tasks {a}-{b}",
                         float(np.median(firsts)) if firsts else None, theirs, theirs - tol, theirs + tol,
                         f"±2 s.e. of a median of {k} (IQR {q_iqr:.1f} s)", len(firsts)))
    for (a, b), (k, n) in zip(BINS, ATTEMPT_BEFORE_15S_BY_BIN):
        sel = [t for t in reactive if a <= t.index <= b]
        early = sum((f := _first_attempt_s(t)) is not None and f < 15.0 for t in sel)
        rows.append(_share_row(f"world: tasks with an attempt before 15 s, tasks {a}-{b}", early, len(sel), k, n))
    for (a, b), (k, n) in zip(BINS, ATTEMPT_SUCCESS_POOLED_BY_BIN):
        outcomes = [o for t in list(reactive) + list(alone) if a <= t.index <= b for o in _attempt_outcomes(t)]
        rows.append(_share_row(f"world: her attempts that succeeded (reactive and alone pooled), tasks {a}-{b}",
                               sum(outcomes), len(outcomes), k, n))
    in_flight = []
    for t in reactive:
        if t.takeovers:
            time = t.takeovers[0][0]
            if any(a == "graspAttempt" and start <= time < start + dur for _, a, start, dur in t.human_steps):
                in_flight.append(t.who == "human")
    rows.append(_share_row("world: first take-overs during her grasp that end in her success", sum(in_flight),
                           len(in_flight), *IN_FLIGHT_TAKEOVER_HER_SUCCESS))
    for (a, b), (median, q1, q3) in zip(BINS, STEP_GAP_BY_BIN):
        gaps = [t.human_steps[i + 1][2] - t.human_steps[i][2] for t in reactive if a <= t.index <= b
                for i in range(len(t.human_steps) - 1)]
        n = STEP_GAPS_PER_BIN
        ours = np.percentile(gaps, [25, 50, 75]) if gaps else (None, None, None)
        tol = _quantile_tolerance(q3 - q1, n, median=True)
        rows.append(_row(f"world: gap to her next step, median s, tasks {a}-{b}",
                         None if ours[1] is None else float(ours[1]), median, median - tol, median + tol,
                         f"±2 s.e. of a median of about {n} steps", len(gaps)))
        tol = _quantile_tolerance(q3 - q1, n, median=False)
        for name, value, theirs in (("first", ours[0], q1), ("third", ours[2], q3)):
            rows.append(_row(f"world: gap to her next step, {name} quartile s, tasks {a}-{b}",
                             None if value is None else float(value), theirs, theirs - tol, theirs + tol,
                             f"±2 s.e. of a quartile of about {n} steps", len(gaps)))
    # the first walk-away row of each task (she stays away once gone): her state and when it began
    walks = [w for t in reactive if (w := next(((s, start) for s, a, start, _ in t.human_steps if a == "walkAway"),
                                                None)) is not None]
    rows.append(_share_row("world: tasks in which she walks away", len(walks), len(reactive), *WALKED_AWAY_TASKS))
    rows.append(_share_row("world: walks away begun neither Tired nor in Recovery",
                           sum(s not in WALKS_AWAY_FROM for s, _ in walks), len(walks), *WALKED_AWAY_NOT_TIRED))
    rows.append(_share_row("world: walks away begun before 15 s", sum(start < 15.0 for _, start in walks), len(walks),
                           *WALKED_AWAY_BEFORE_15S))
    refused_tasks = [(t, r) for t in reactive if (r := _refusals(t))]
    again = [any(a == "graspAttempt" and start > (r[0][2] if r[0][2] is not None else r[0][0])
                 for _, a, start, _ in t.human_steps) for t, r in refused_tasks]
    rows.append(_share_row("world: she tries again after a refusal", sum(again), len(again),
                           *TRIED_AGAIN_AFTER_REFUSAL))
    refusals = [x for _, r in refused_tasks for x in r[:1]]
    direct = [g - time for time, first, g in refusals if first == "warnRobot" and g is not None]
    low, high = GESTURE_DELAY_RANGE
    rows.append(_row("world: stop gesture after the take-over, median s, when it is her first row",
                     float(np.median(direct)) if direct else None, (low + high) / 2, low, high,
                     f"within the logged {low}-{high} s", len(direct)))
    rows.append(_row("world: stop gesture after the take-over, 90th percentile s, when it is her first row",
                     float(np.percentile(direct, 90)) if direct else None, GESTURE_DELAY_TAIL, low, GESTURE_DELAY_TAIL,
                     f"at most the logged tail, {GESTURE_DELAY_TAIL} s", len(direct)))
    answered = [first for _, first, _ in refusals if first is not None]
    rows.append(_share_row("world: refusals whose first row after the grasp is idle or lookAround",
                           sum(f in ("idle", "lookAround") for f in answered), len(answered), *LEAD_IN_BEFORE_GESTURE))
    for (a, b), mix in MOOD_MIX.items():
        sel = [t for t in reactive if a <= t.index <= b]
        for ty, (k, n) in mix.items():
            rows.append(_share_row(f"world: her type {ty} (theirs: {TYPE_OF_AUTHORS[ty]}), tasks {a}-{b}",
                                   sum(t.human_type == ty for t in sel), len(sel), k, n))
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
              cluster: str | None = None, redo_changed: bool = False) -> dict:
    """Every calibration row for the human of ``base`` (its reactions, types, timing); writes
    ``calibration.json`` and ``calibration.md`` to ``out``. ``jobs`` local processes or the Dask
    ``cluster`` (:func:`cobot_drake.executor.make_executor`). The runs stay in ``out/runs``, so a
    rerun resumes; the folder is claimed for these settings and inputs
    (:func:`cobot_drake.provenance.claim_runs`: a change is refused unless ``redo_changed``)."""
    from ..provenance import claim_runs, provenance, study_settings
    record = provenance(base)
    settings = study_settings(base, ignored=("tasks",))  # every calibration run has 40 tasks
    with output_folder(out):
        claim_runs(out, "calibration_runs.json", settings, record, redo_changed)
        report = _calibrate(base, scenarios, out, jobs, progress, cluster)
        report["provenance"] = record
        write_atomic(out / "calibration.json", json.dumps(report, indent=2) + "\n")
        write_atomic(out / "calibration.md", calibration_markdown(report))
    return report


def _calibrate(base: ScenarioConfig, scenarios: int, out: Path, jobs: int, progress, cluster) -> dict:
    logs = _runs(base, scenarios, out, jobs, cluster, progress)
    alone = logs["human_alone"]
    rows = human_rows(alone)
    for robot in ("reactive", "proactive"):
        rows += refusal_rows(logs[robot], robot)
    rows += step_rows([t for tasks in logs.values() for t in tasks])
    rows += world_rows(logs["reactive"], alone)
    world = [r for r in rows if r["name"].startswith("world:")]
    report = {"reactions": base.reactions, "scenarios": scenarios, "rows": rows,
              "passed": sum(r["pass"] for r in rows), "total": len(rows),
              "world_passed": sum(r["pass"] for r in world), "world_total": len(world),
              "older_passed": sum(r["pass"] for r in rows if r not in world), "older_total": len(rows) - len(world),
              "baseline": BASELINE}
    return report


# why a row may not pass with the human side alone (shown under the table for each failing row)
EXPLANATIONS = (
    ("proactive: take-overs refused, begun at >= 30 s", "Our timed robot begins no take-over after its last chance "
     "(t_max + drop - lift, less the four ticks a decision needs: one begun later lifts the product only after it "
     "has fallen), so there is none to count; the logs' proactive robot began 3 of its 56 after 30 s."),
    ("proactive: take-overs refused", "These depend on when, and in which of her states, the robot takes over: a "
     "property of the robot. Our proactive robot takes over mostly when she has walked away or is tired (whom the "
     "logged human never refused); the logs' proactive robot took over while she was evaluating in 32 of 56 grasps "
     "(AUTHORS-LOGS §4). Matching these rows would mean fitting the robot to the logs, which the rule forbids."),
    ("reactive: take-overs refused, begun at", "Late take-overs: most of our reactive robot's take-overs after 20 s "
     "are re-grasps after she warned it off (its timeout rule fires again once the warning has been read). By then "
     "her steps last 6-9 s, as logged, so the product falls or the robot finishes before her next step, and she "
     "never answers. In the logs the late grasps were first take-overs of slower tasks."),
    ("world: gap to her next step", "Her step lengths are drawn from the per-state lengths logged over all the "
     "conditions, whose own rows pass (`step duration: …`). The reactive runs' gaps in tasks 1-10 are tighter "
     "(4.3-6.4 s, an IQR of 2.1 s against 3.4-3.5 s later) than those pooled lengths give once her evaluating looks "
     "(6.4 s [4.5-8.5]) and failed lifts (7.6 s) are in the mix: the logs' reactive runs had 2 failed lifts in 49 there, "
     "their alone runs 10 in 27. Tried, over 90 scenarios: lifts in tasks 1-10 failing 4 % of the time (third quartile "
     "7.0 s, and the alone and pooled success rows out), the spreads of tasks 1-10 halved (7.4 s), her steps slowing "
     "over the shift (6.9 s, with three other rows out). In tasks 1-10, 34 % of our gaps exceed 6.75 s; her evaluating "
     "looks at their logged length put 41 % of theirs above it (45 % of that log-normal), and with no failed lift "
     "at all 27 % would still exceed it. One human serves every condition (AUTHORS-LOGS §6), so the difference is "
     "reported, not fitted away with a rule of one condition."),
    ("world: her first grasp attempt", "Her first attempt comes at her first look (about 5 s in) or one look later "
     "(about 11 s), so the median of a block sits on whichever side holds half of them; it moves with the normal "
     "worker's P(idle | Evaluating). At 0.31 (idle: 0.2) tasks 11-20 give 6.5-6.6 s against at least 6.66; at 0.37 "
     "(idle: 0.3) they give 6.8 s, but then 74 % of tasks 1-10 have an attempt before 15 s, against at least 76 %. "
     "Both rows are the same number of the same worker, so the value kept is the one the time in Evaluating and "
     "the early attempts support."),
    ("world: tasks with an attempt before 15 s", "In tasks 1-10 the normal worker idles first about a third of the "
     "time (P(idle | Evaluating) = 0.31); fewer idle looks would miss the logged 12.8 s a task in Evaluating, and "
     "more would bring the first attempts of tasks 1-10 later still (see the first-attempt rows)."),
    ("world: walks away", "Nine logged walks in 200 tasks, 1 before 15 s. She walks away from Tired only, becomes Tired "
     "no earlier than from her third step (human_tired.yaml: onset), and after letting the robot take over she goes on "
     "as her type does (reactions_logged.yaml: goes_on_after_accepting), so a walk is not cut short by an accepted "
     "take-over. Over 90 scenarios this gives 4.5 % of tasks and 10 % of them before 15 s; 30 scenarios hold about "
     "40 tired tasks with a walk, so a block of seeds can fall outside the range."),
    ("step duration: Tired / walkAway", "Her walk's length is drawn around the logged 11.9 s, but a step counts only when "
     "another step of hers follows before the task's end. Her walks begin late, as logged (most after 15 s), so the long "
     "ones are cut by the task's end and the median of those that count falls below the logged range."),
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
             f"× 40 tasks)", "", f"{report['passed']} of {report['total']} rows pass: {report['older_passed']} of "
             f"{report['older_total']} rows from AUTHORS-LOGS §3–§5 (at {report['baseline']['commit']}, under "
             f"reactions {report['baseline']['reactions']}: {report['baseline']['passed']} of "
             f"{report['baseline']['total']}), and {report['world_passed']} of {report['world_total']} rows "
             f"from §6 (`world:`, the human of the reactive runs step by step; at {report['baseline']['world_commit']}: "
             f"{report['baseline']['world_passed']} of {report['baseline']['world_total']}). Authors: their logged runs; "
             "ours: the plant-free runner, the diagram's world.", ""]
    if "provenance" in report:
        p = report["provenance"]
        lines += [f"Made by cobot-drake {p['version']} at commit {p['commit'] or 'unknown'} from "
                  f"{len(p['inputs'])} model files (their hashes: `calibration.json`, provenance).", ""]
    lines += ["| row | ours | authors | accepted range | tolerance | n (ours) | pass |", "|---|---|---|---|---|---|---|"]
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
