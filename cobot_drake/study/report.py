"""What a study reports: Table 1, the brief table and its headline, the paper's claims with their tests, the per-type and per-block breakdowns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..collab.metrics import METRICS, REFERENCES
from ..scenario import ScenarioConfig
from ..stats import paired_permutation_p, smallest_p, wilson_interval
from .conditions import CONDITIONS, PAPER_COLUMNS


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
    from ..collab.schedule import load_schedule
    from ..collab.config import model_file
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


# how a sentence names the human of each shipped reaction model (another: "the NAME human")
HUMANS = {"logged": "the logged human", "paper": "the paper's human"}


def human_name(reactions: str) -> str:
    """How a sentence names the human of the reaction model ``reactions``."""
    return HUMANS.get(reactions, f"the {reactions} human")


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
    def robot(row):
        return f"{100 * row['success_rate']:.1f} % with {row['warnings_per_scenario']:.2f} warnings per scenario"
    claim = next((c for c in claims if c["claim"] == "proactive succeeds more than reactive (long run)"), None)
    test = f" (tasks {claim['tasks']}: paired p = {claim['p_value']:.3f}, {claim['verdict']})" if claim else ""
    authors = f"; the authors' proactive robot {robot(table['authors_proactive'])}" if "authors_proactive" in table else ""
    return (f"Under {human_name(table['_meta']['reactions'])}, our proactive robot succeeded in {robot(table['proactive'])}, against the "
            f"reactive robot's {robot(table['reactive'])}{test}{authors}.")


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


def per_scenario(rows, cond, column, first, last):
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
        xa, xb = per_scenario(rows, c.a, col, first, last), per_scenario(rows, c.b, col, first, last)
        diff = [x - y for x, y in zip(xa, xb)]
        p = paired_permutation_p(diff)
        mean = float(np.mean(diff))
        claims.append({"claim": c.text, "metric": c.metric, "tasks": f"{first}–{last}", "mean_difference": mean,
                       "p_value": p, "scenarios": len(diff), "verdict": _verdict(mean, c.expect, p, len(diff))})
    if "proactive" not in runs or "reactive" not in runs:
        return claims
    success = METRICS["success_rate"].task_column
    first = min(10, n_tasks)
    xa = per_scenario(rows, "proactive", success, 1, first)
    xb = per_scenario(rows, "reactive", success, 1, first)
    diff = [x - y for x, y in zip(xa, xb)]
    p = paired_permutation_p(diff)
    claims.append({"claim": "no real difference in the first 10 tasks", "metric": "success_rate", "tasks": f"1–{first}",
                   "mean_difference": float(np.mean(diff)), "p_value": p, "scenarios": len(diff),
                   "verdict": "supported (no significant difference)" if p >= 0.05 else "not supported"})
    if n_tasks > first:
        early = np.array(diff)
        later = np.array([x - y for x, y in zip(per_scenario(rows, "proactive", success, first + 1, n_tasks),
                                                 per_scenario(rows, "reactive", success, first + 1, n_tasks))])
        p = paired_permutation_p(later - early)
        claims.append({"claim": "the proactive advantage grows after the first 10 tasks", "metric": "success_rate",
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


# a claim's mean difference, per task, in its metric's unit (the task columns of per_task.csv)
DIFFERENCE_FORMATS = {"%": lambda d: f"{100 * d:+.1f} points", "s": "{:+.2f} s".format,
                      "count": "{:+.3f} a task".format, "reward": "{:+.2f}".format}


def difference_text(claim: dict) -> str:
    """``claim``'s mean difference with its metric's unit."""
    return DIFFERENCE_FORMATS[METRICS[claim["metric"]].unit](claim["mean_difference"])


def report_markdown(table: dict, claims: list[dict], breakdown: str = "") -> str:
    lines = ["# Reproducing Görür et al. (HRI 2018): Table 1 and Figures 6–7", "", table_markdown(table), "",
             "![Figure 6](fig6.png)", "", "![Figure 7](fig7.png)", "", "## The paper's claims, checked", "",
             "Paired sign-flip permutation tests on per-scenario means (common random numbers: scenario k has "
             "the same seed in every condition). With n scenarios the exact test cannot give p below 2/2^n "
             "(0.062 for the paper's 5): use `--scenarios 30` for significance. The mean difference is per task: "
             "points of success, warnings or seconds.", "",
             "| claim | tasks | mean difference | p | verdict |", "|---|---|---|---|---|"]
    for c in claims:
        lines.append(f"| {c['claim']} | {c['tasks']} | {difference_text(c)} | {c['p_value']:.3f} | {c['verdict']} |")
    if breakdown:
        lines += ["", breakdown.rstrip("\n")]
    return "\n".join(lines) + "\n"
