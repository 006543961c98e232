"""A study's figures: Figures 6 and 7 over the tasks, and what the robot learned of her answers."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..collab.metrics import METRICS
from ..stats import preload
from .conditions import CONDITIONS
from .folders import save_figure
from .report import _task_column


def pyplot():
    """``matplotlib.pyplot`` on its file backend (Agg), imported on first use (half a second): every
    figure of a study is drawn with it."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def report_libraries() -> None:
    """Import what a study's report imports on first use: pyplot (:func:`pyplot`) and the
    statistics' quantiles (:func:`cobot_drake.stats.preload`); :func:`.runs.run_all` calls it
    while a core would otherwise wait for a study's last runs."""
    pyplot()
    preload()


def _moving(x, w=5):
    x = np.asarray(x, dtype=float)
    return np.array([np.nanmean(x[max(0, i - w + 1):i + 1]) for i in range(len(x))])


# Figure 7's first four panels: (metric, how it is drawn over the task index, title, robots only)
FIG7_PANELS = (("mean_reward", "cumulative", "(a) cumulative reward", True),
               ("success_rate", "moving", "(b) success rate (moving avg, 5)", False),
               ("warnings_per_scenario", "cumulative", "(c) cumulative warnings", True),
               ("mean_task_duration_s", "moving", "(d) task duration, s (moving avg, 5)", False))


def figures(rows, runs, out: Path, n_tasks: int) -> dict[str, list[str]]:
    """Figure 6 (time per human state over the task index, from the task logs of every condition)
    and Figure 7 (its panels from the metric registry, :data:`FIG7_PANELS`, plus the robots'
    estimation accuracy, from the rows of ``per_task.csv``) for the conditions of ``runs`` that
    are drawn (:attr:`.conditions.Condition.in_figures`). Returns the conditions each drew."""
    plt = pyplot()
    idx = np.arange(1, n_tasks + 1)
    shown = [c for c in runs if CONDITIONS[c].in_figures]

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
    all_runs = [r for c in runs for r in runs[c]]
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
            ax.plot(idx, y, color=CONDITIONS[cond].colour, label=CONDITIONS[cond].label)
        ax.set_title(title, fontsize=10)

    for cond in shown:
        if cond in with_robot:
            a = np.nanmean(per_task(cond, METRICS["estimation_accuracy"].task_column), axis=0)
            axes[-1].plot(idx, _moving(a), color=CONDITIONS[cond].colour, label=CONDITIONS[cond].label)
    axes[-1].set_title("(e) estimation accuracy (moving avg, 5)", fontsize=10)
    for ax in axes:
        ax.set_xlabel("task index")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out / "fig7.png", dpi=100)
    plt.close(fig)
    return {"fig6": list(runs), "fig7": shown}


LEARNING_FIGURE = "fig_learning.png"


def learning_figure(runs, out: Path, n_tasks: int, shown: int = 4) -> bool:
    """The robot learning her answers: for the ``shown`` take-over situations most answered, the
    posterior P(she refuses a take-over) at the end of each task, mean over scenarios, per learning
    condition. Written as :data:`LEARNING_FIGURE`; False (and nothing written) without a learning run."""
    plt = pyplot()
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
