"""The paper's evaluation: proactive, reactive and human alone on common random numbers.

Scenario k uses seed k in every condition. Each (condition, scenario) run is a full Drake diagram
run in a worker process. Its folder is written to a temporary name and renamed when complete, so
a rerun with the same output folder resumes, and Ctrl-C loses only the runs in flight.

Statistics: each metric's mean over scenarios with a 95 % Student-t interval over scenarios
(``ci95`` holds the half-width). The paper's claims are checked with paired sign-flip
permutation tests on per-scenario values (exact for up to 16 scenarios, else 20 000 random
flips), which need no normality assumption with 5 scenarios.
"""

from __future__ import annotations

import dataclasses
import json
import math
import multiprocessing
import os
import shutil
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from itertools import product
from pathlib import Path

import numpy as np

from .pomdp.evaluate import mean_ci95

CONDITIONS = (("proactive", "proactive"), ("reactive", "reactive"), ("human_alone", "none"))
OFFLINE = ("proactive_offline", "proactive")  # the proactive POMDP acting on its offline alpha-vector policy
METRICS = ("success_rate", "warnings_per_scenario", "mean_reward", "mean_task_duration_s", "stage1_accuracy",
           "stage2_accuracy")
PAPER = {  # Görür et al. 2018, Table 1 (5 scenarios x 40 tasks)
    "proactive": {"success_rate": 0.87, "warnings_per_scenario": 1.6, "mean_reward": 4.37,
                  "mean_task_duration_s": 21.40, "stage1_accuracy": 0.7926, "stage2_accuracy": 0.7137},
    "reactive": {"success_rate": 0.73, "warnings_per_scenario": 13.8, "mean_reward": 2.10,
                 "mean_task_duration_s": 24.77, "stage1_accuracy": None, "stage2_accuracy": 0.4469},
}
LABELS = {"success_rate": "Success rate", "warnings_per_scenario": "Warnings per scenario",
          "mean_reward": "Reward per task", "mean_task_duration_s": "Task duration (s)",
          "stage1_accuracy": "Stage-1 accuracy", "stage2_accuracy": "Stage-2 accuracy"}


# --- one run (in a worker) ----------------------------------------------------------------
def run_one(condition: str, robot: str, k: int, base_cfg, out: Path) -> str:
    """Run condition ``condition`` on scenario ``k``; write its folder atomically."""
    os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")
    from .station import build_station
    final = out / "runs" / condition / f"scenario_{k:03d}"
    if (final / "summary.json").is_file():
        return str(final)
    tmp = final.with_name(final.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    cfg = dataclasses.replace(base_cfg, robot=robot, seed=k)
    if condition == OFFLINE[0]:
        cfg = dataclasses.replace(cfg, planner="offline")
    station = build_station(cfg)
    logs = station.run()
    (tmp / "tasks.json").write_text(json.dumps([_task_dict(t) for t in logs]))
    from .collab.metrics import summarize
    s = summarize(logs, robot != "none")
    summary = {"condition": condition, "robot": robot, "scenario": k, "tasks": len(logs), "success_rate": s.success_rate,
               "warnings_per_scenario": s.warnings,
               "mean_reward": s.mean_reward, "mean_task_duration_s": s.mean_task_duration_s,
               "stage1_accuracy": s.stage1_accuracy, "stage2_accuracy": s.stage2_accuracy,
               "simulated_s": station.simulated_s}
    (tmp / "summary.json").write_text(json.dumps(summary, indent=2))
    shutil.rmtree(final, ignore_errors=True)
    tmp.rename(final)
    return str(final)


def _task_dict(t) -> dict:
    return {"index": t.index, "human_type": t.human_type, "outcome": t.outcome, "who": t.who,
            "duration_s": t.duration_s, "reward": t.reward, "warnings": t.warnings,
            "state_time_s": t.state_time_s,
            "decisions": [{"truth": d.truth, "estimate": d.estimate, "stage1": d.stage1_correct,
                           "stage2": d.stage2_correct, "correct": d.estimate == d.truth} for d in t.decisions]}


# --- the experiment ---------------------------------------------------------------------------
def run_experiment(base_cfg, scenarios: int, out: Path, jobs: int, progress=None, offline_robot: bool = False) -> dict:
    conditions = CONDITIONS + ((OFFLINE,) if offline_robot else ())
    _run_all(conditions, base_cfg, scenarios, out, jobs, progress)
    return aggregate(out, scenarios, base_cfg, conditions)


def _run_all(conditions, base_cfg, scenarios: int, out: Path, jobs: int, progress=None) -> None:
    out.mkdir(parents=True, exist_ok=True)
    todo = [(c, r, k) for (c, r), k in product(conditions, range(scenarios))
            if not (out / "runs" / c / f"scenario_{k:03d}" / "summary.json").is_file()]
    total, done = scenarios * len(conditions), scenarios * len(conditions) - len(todo)
    start = time.perf_counter()
    if progress:
        progress(done, total, 0.0)
    if todo:
        # spawn, not fork: the parent may already run pydrake's threads, and forking them can deadlock
        pool = ProcessPoolExecutor(max_workers=max(1, jobs), mp_context=multiprocessing.get_context("spawn"))
        try:
            pending = {pool.submit(run_one, c, r, k, base_cfg, out) for c, r, k in todo}
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    f.result()  # re-raise a worker's error here
                    done += 1
                    if progress:
                        progress(done, total, time.perf_counter() - start)
        except BaseException:
            pool.shutdown(wait=False, cancel_futures=True)
            raise
        pool.shutdown()


def load_runs(out: Path, condition: str, scenarios: int):
    runs = []
    for k in range(scenarios):
        folder = out / "runs" / condition / f"scenario_{k:03d}"
        runs.append((json.loads((folder / "summary.json").read_text()), json.loads((folder / "tasks.json").read_text())))
    return runs


def summarize_runs(runs) -> dict:
    """Mean and 95 % t half-width over scenarios for each metric (None where it never applies)."""
    row, ci = {}, {}
    for m in METRICS:
        values = [s[m] for s, _ in runs if s[m] is not None]
        if not values:
            row[m] = ci[m] = None
            continue
        mean, half = mean_ci95(values)
        row[m], ci[m] = mean, (None if math.isinf(half) else half)
    row["ci95"] = ci
    return row


def aggregate(out: Path, scenarios: int, base_cfg, conditions=CONDITIONS) -> dict:
    table = {}
    runs = {c: load_runs(out, c, scenarios) for c, _ in conditions}
    for c, _ in conditions:
        row = summarize_runs(runs[c])
        row["scenarios"] = scenarios
        table[c] = row
    table["_meta"] = {"scenarios": scenarios, "tasks": base_cfg.tasks, "har": base_cfg.har,
                      "ci": "Student-t 95 % interval over scenarios (half-width)",
                      "seeds": f"scenario k uses seed k in every condition (0..{scenarios - 1})"}
    (out / "table1.json").write_text(json.dumps(table, indent=2) + "\n")
    (out / "table1.md").write_text(table_markdown(table))
    claims = check_claims(runs, base_cfg.tasks)
    figures(runs, out, base_cfg.tasks)
    (out / "report.md").write_text(report_markdown(table, claims, breakdown_markdown(runs)))
    return table


# --- presentation -----------------------------------------------------------------------------
def _cell(v, ci=None, pct=False):
    if v is None:
        return "–"
    if pct:
        return f"{100 * v:.1f} %" + (f" ± {100 * ci:.1f}" if ci is not None else "")
    return f"{v:.2f}" + (f" ± {ci:.2f}" if ci is not None else "")


def table_markdown(table: dict) -> str:
    meta = table["_meta"]
    lines = [f"Table 1, the paper's numbers beside ours ({meta['scenarios']} scenarios × {meta['tasks']} tasks, "
             f"HAR {meta['har']}; ours: mean ± 95 % t-interval over scenarios).", "",
             "| metric | reactive (paper) | reactive (ours) | proactive (paper) | proactive (ours) | human alone (ours) |"
             + (" proactive, offline policy (ours) |" if OFFLINE[0] in table else ""),
             "|---|---|---|---|---|---|" + ("---|" if OFFLINE[0] in table else "")]
    for m in METRICS:
        pct = m in ("success_rate", "stage1_accuracy", "stage2_accuracy")
        cells = [_cell(PAPER["reactive"][m], pct=pct), _cell(table["reactive"][m], table["reactive"]["ci95"][m], pct),
                 _cell(PAPER["proactive"][m], pct=pct), _cell(table["proactive"][m], table["proactive"]["ci95"][m], pct),
                 _cell(table["human_alone"][m], table["human_alone"]["ci95"][m], pct)]
        if OFFLINE[0] in table:
            cells.append(_cell(table[OFFLINE[0]][m], table[OFFLINE[0]]["ci95"][m], pct))
        lines.append(f"| {LABELS[m]} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def permutation_test(differences, rng_seed: int = 0) -> float:
    """Two-sided paired sign-flip permutation p-value for mean(differences) = 0."""
    d = np.asarray([x for x in differences if x is not None], dtype=float)
    if len(d) == 0 or np.allclose(d, 0):
        return 1.0
    observed = abs(d.mean())
    n = len(d)
    if n <= 16:
        signs = np.array(list(product((-1.0, 1.0), repeat=n)))
    else:
        signs = np.random.default_rng(rng_seed).choice((-1.0, 1.0), size=(20000, n))
    flipped = np.abs((signs * d).mean(axis=1))
    return float(np.mean(flipped >= observed - 1e-12))


def smallest_p(n: int) -> float:
    """The smallest two-sided p the exact sign-flip test can give with n scenarios (2 / 2^n)."""
    return 2.0 / 2 ** n if n <= 16 else 1.0 / 20000


def _verdict(mean: float, expect: int, p: float, n: int) -> str:
    if (mean > 0) != (expect > 0) or mean == 0:
        return "not supported"
    if p < 0.05:
        return "supported"
    if p <= smallest_p(n) + 1e-12:
        return f"supported as strongly as {n} scenarios allow (p ≥ {smallest_p(n):.3f}; run more scenarios)"
    return "same direction, not significant"


def _per_scenario(runs, key, first, last):
    """Per scenario, a per-task quantity averaged over tasks first..last."""
    out = []
    for _, tasks in runs:
        sel = [t for t in tasks if first <= t["index"] <= last]
        out.append(float(np.mean([key(t) for t in sel])) if sel else None)
    return out


def check_claims(runs, n_tasks: int) -> list[dict]:
    success = lambda t: t["outcome"] == "success"  # noqa: E731
    late = (n_tasks // 2 + 1, n_tasks)
    claims = []

    def compare(name, a, b, key, first, last, expect):
        xa, xb = _per_scenario(runs[a], key, first, last), _per_scenario(runs[b], key, first, last)
        diff = [x - y for x, y in zip(xa, xb)]
        p = permutation_test(diff)
        mean = float(np.mean(diff))
        claims.append({"claim": name, "tasks": f"{first}–{last}", "mean_difference": mean, "p_value": p,
                       "scenarios": len(diff), "verdict": _verdict(mean, expect, p, len(diff))})

    compare("proactive succeeds more than reactive (long run)", "proactive", "reactive", success, *late, +1)
    compare("reactive succeeds more than human alone (long run)", "reactive", "human_alone", success, *late, +1)
    compare("proactive succeeds more than human alone (long run)", "proactive", "human_alone", success, *late, +1)
    compare("proactive draws fewer warnings than reactive", "proactive", "reactive", lambda t: t["warnings"],
            1, n_tasks, -1)
    compare("proactive tasks are shorter than reactive ones", "proactive", "reactive", lambda t: t["duration_s"],
            1, n_tasks, -1)
    first = min(10, n_tasks)
    xa = _per_scenario(runs["proactive"], success, 1, first)
    xb = _per_scenario(runs["reactive"], success, 1, first)
    diff = [x - y for x, y in zip(xa, xb)]
    p = permutation_test(diff)
    claims.append({"claim": "no real difference in the first 10 tasks", "tasks": f"1–{first}",
                   "mean_difference": float(np.mean(diff)), "p_value": p, "scenarios": len(diff),
                   "verdict": "supported (no significant difference)" if p >= 0.05 else "not supported"})
    if n_tasks > first:
        early = np.array(diff)
        later = np.array([x - y for x, y in zip(_per_scenario(runs["proactive"], success, first + 1, n_tasks),
                                                 _per_scenario(runs["reactive"], success, first + 1, n_tasks))])
        p = permutation_test(later - early)
        claims.append({"claim": "the proactive advantage grows after the first 10 tasks",
                       "tasks": f"{first + 1}–{n_tasks} vs 1–{first}", "mean_difference": float(np.mean(later - early)),
                       "p_value": p, "scenarios": len(early),
                       "verdict": _verdict(float(np.mean(later - early)), +1, p, len(early))})
    return claims


def breakdown_markdown(runs) -> str:
    """Where the conditions differ: success per human type, and what the proactive belief made of
    each true situation (pooled over scenarios)."""
    from collections import Counter
    types = ("normal", "stubborn", "distracted", "tired")
    lines = ["## Where the conditions differ", "", "Success rate per human type (pooled tasks; n in brackets).", "",
             "| condition | " + " | ".join(types) + " |", "|---|" + "---|" * len(types)]
    for cond, scenario_runs in runs.items():
        tasks = [t for _, ts in scenario_runs for t in ts]
        cells = []
        for ty in types:
            sel = [t["outcome"] == "success" for t in tasks if t["human_type"] == ty]
            cells.append(f"{100 * np.mean(sel):.1f} % ({len(sel)})" if sel else "–")
        lines.append(f"| {cond.replace('_', ' ')} | " + " | ".join(cells) + " |")
    if "proactive" in runs:
        decisions = [d for _, ts in runs["proactive"] for t in ts for d in t["decisions"]]
        lines += ["", "What the proactive belief (argmax after each observation) made of each true situation.", "",
                  "| true situation | decisions | estimated right | most common estimates |", "|---|---|---|---|"]
        for truth in sorted({d["truth"] for d in decisions}):
            est = Counter(d["estimate"] for d in decisions if d["truth"] == truth)
            n = sum(est.values())
            top = ", ".join(f"{e} {100 * c / n:.0f} %" for e, c in est.most_common(3))
            lines.append(f"| {truth} | {n} | {100 * est[truth] / n:.1f} % | {top} |")
    return "\n".join(lines) + "\n"


def report_markdown(table: dict, claims: list[dict], breakdown: str = "") -> str:
    lines = ["# Reproducing Görür et al. (HRI 2018): Table 1 and Figures 6–7", "", table_markdown(table), "",
             "![Figure 6](fig6.png)", "", "![Figure 7](fig7.png)", "", "## The paper's claims, checked", "",
             "Paired sign-flip permutation tests on per-scenario means (common random numbers: scenario k has "
             "seed k in every condition). With n scenarios the exact test cannot give p below 2/2^n "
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


def figures(runs, out: Path, n_tasks: int) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    idx = np.arange(1, n_tasks + 1)
    colours = {"proactive": "tab:blue", "reactive": "tab:orange", "human_alone": "tab:gray"}

    def per_task(cond, fn):
        m = np.full((len(runs[cond]), n_tasks), np.nan)
        for i, (_, tasks) in enumerate(runs[cond]):
            for t in tasks:
                m[i, t["index"] - 1] = fn(t)
        return m

    # Figure 6: average time in each human state per task index, with quadratic trend fits
    states = ["Evaluating", "NoAttention", "FailedToGrasp", "Tired", "Recovery", "WarningTheRobot"]
    unexpected = ["NoAttention", "FailedToGrasp", "Tired", "Recovery"]
    fig, ax = plt.subplots(figsize=(9, 5))
    all_runs = [r for c, _ in CONDITIONS for r in runs[c]]
    for s in states + ["sum of unexpected behaviours"]:
        m = np.full((len(all_runs), n_tasks), np.nan)
        for i, (_, tasks) in enumerate(all_runs):
            for t in tasks:
                st = t["state_time_s"]
                m[i, t["index"] - 1] = sum(st.get(u, 0.0) for u in unexpected) if s.startswith("sum") else st.get(s, 0.0)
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
    fig.savefig(out / "fig6.png", dpi=110)
    plt.close(fig)

    # Figure 7
    fig, axes = plt.subplots(1, 5, figsize=(20, 4))
    for cond in ("proactive", "reactive"):
        r = np.nanmean(np.nancumsum(per_task(cond, lambda t: t["reward"]), axis=1), axis=0)
        axes[0].plot(idx, r, color=colours[cond], label=cond)
        w = np.nanmean(np.nancumsum(per_task(cond, lambda t: t["warnings"]), axis=1), axis=0)
        axes[2].plot(idx, w, color=colours[cond], label=cond)
    for cond in ("proactive", "reactive", "human_alone"):
        s = np.nanmean(per_task(cond, lambda t: float(t["outcome"] == "success")), axis=0)
        axes[1].plot(idx, _moving(s), color=colours[cond], label=cond.replace("_", " "))
        d = np.nanmean(per_task(cond, lambda t: t["duration_s"]), axis=0)
        axes[3].plot(idx, _moving(d), color=colours[cond], label=cond.replace("_", " "))

    def acc(t):
        flags = [d["correct"] for d in t["decisions"]]
        return float(np.mean(flags)) if flags else np.nan
    a = np.nanmean(per_task("proactive", acc), axis=0)
    axes[4].plot(idx, _moving(a), color=colours["proactive"], label="proactive")
    titles = ["(a) cumulative reward", "(b) success rate (moving avg, 5)", "(c) cumulative warnings",
              "(d) task duration, s (moving avg, 5)", "(e) proactive belief accuracy (moving avg, 5)"]
    for ax, title in zip(axes, titles):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("task index")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "fig7.png", dpi=100)
    plt.close(fig)


def print_progress(done: int, total: int, elapsed: float) -> None:
    bar = "#" * int(30 * done / max(total, 1))
    line = f"experiment [{bar:<30}] {done}/{total} runs, {elapsed:.0f} s"
    if sys.stderr.isatty():
        print("\r" + line, end="\n" if done == total else "", file=sys.stderr, flush=True)
    else:
        print(line, file=sys.stderr, flush=True)


# --- beyond the paper: one-factor-at-a-time ablations --------------------------------------
ABLATION_AXES = {"har_error": (0.0, 0.1, 0.2, 0.3), "trust": (0.0, 0.5, 1.0), "t_max_s": (20.0, 30.0, 40.0),
                 "despot_trials": (5.0, 30.0, 100.0)}
# who is run on each axis: HAR and trust do not touch the human alone, the planning budget only the proactive robot
ABLATION_CONDITIONS = {"har_error": CONDITIONS[:2], "trust": CONDITIONS[:2], "t_max_s": CONDITIONS,
                       "despot_trials": CONDITIONS[:1]}


def _ablation_cfg(base_cfg, axis: str, value: float):
    from .collab.har import noise_for_error
    if axis == "har_error":
        if value == 0.0:
            return dataclasses.replace(base_cfg, har="oracle")
        return dataclasses.replace(base_cfg, har="model", har_noise_m=noise_for_error(value))
    if axis == "trust":
        return dataclasses.replace(base_cfg, trust_probability=value)
    if axis == "t_max_s":
        return dataclasses.replace(base_cfg, t_max_s=value)
    if axis == "despot_trials":
        return dataclasses.replace(base_cfg, despot_trials=int(value))
    raise ValueError(f"unknown ablation axis {axis!r}; known: {list(ABLATION_AXES)}")


def run_ablation(base_cfg, axes: dict, scenarios: int, out: Path, jobs: int, progress=None) -> Path:
    """Vary one setting at a time (the others at their defaults) for the conditions each axis
    touches (:data:`ABLATION_CONDITIONS`). Writes one tidy CSV, ``ablation.csv``, and a plot per axis."""
    import csv
    rows = []
    points = [(axis, v) for axis, values in axes.items() for v in values]
    for i, (axis, value) in enumerate(points):
        conditions = ABLATION_CONDITIONS[axis]
        folder = out / f"{axis}={value:g}"
        cfg = _ablation_cfg(base_cfg, axis, value)
        if progress:
            print(f"ablation point {i + 1}/{len(points)}: {axis} = {value:g}", file=sys.stderr, flush=True)
        _run_all(conditions, cfg, scenarios, folder, jobs, progress)
        for c, _ in conditions:
            for summary, _ in load_runs(folder, c, scenarios):
                rows.append({"axis": axis, "value": value, "condition": c, "scenario": summary["scenario"],
                             **{m: summary[m] for m in METRICS}})
    with (out / "ablation.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, ["axis", "value", "condition", "scenario", *METRICS])
        w.writeheader()
        w.writerows(rows)
    _ablation_plots(rows, axes, out)
    return out / "ablation.csv"


def _ablation_plots(rows, axes, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown = ("success_rate", "warnings_per_scenario", "mean_reward", "stage2_accuracy")
    colours = {"proactive": "tab:blue", "reactive": "tab:orange", "human_alone": "tab:gray"}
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
                    ax.errorbar(xs, ys, yerr=es, marker="o", capsize=3, color=colours[c], label=c.replace("_", " "))
            ax.set_title(LABELS[m], fontsize=10)
            ax.set_xlabel(axis)
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
        fig.suptitle(f"ablation over {axis} (mean ± 95 % t-interval over scenarios)", fontsize=11)
        fig.tight_layout()
        fig.savefig(out / f"ablation_{axis}.png", dpi=100)
        plt.close(fig)
