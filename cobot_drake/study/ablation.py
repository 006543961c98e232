"""One-factor-at-a-time ablations: each axis varies one setting for the conditions it touches."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..collab.metrics import METRICS, scenario_metrics
from ..scenario import FIELDS, ScenarioConfig
from ..stats import mean_ci95
from .conditions import CONDITIONS, DEFAULT_CONDITIONS
from .figures import pyplot, report_libraries
from .folders import output_folder, replacing, save_figure
from .runs import check_engine, claim_study, load_runs, run_all


# --- beyond the paper: one-factor-at-a-time ablations --------------------------------------
@dataclass(frozen=True)
class Axis:
    """One ablation axis: its default values, the robots whose conditions it touches, how a value
    changes the scenario config, and the values it accepts (from the scenario schema where it is
    one field)."""

    name: str
    values: tuple[float, ...]
    robots: tuple[str, ...]  # it touches a condition whose robot is one of these ("none": the human alone)
    apply: Callable[[ScenarioConfig, float], ScenarioConfig]
    low: float
    high: float
    whole: bool = False  # only whole numbers
    flag: str = ""  # its command-line flag (default --name-with-dashes)

    def conditions(self, conditions, cfg: ScenarioConfig) -> tuple[str, ...]:
        """Those of ``conditions`` this axis touches."""
        return tuple(c for c in conditions if CONDITIONS[c].robot(cfg) in self.robots)

    @property
    def cli(self) -> str:
        return self.flag or "--" + self.name.replace("_", "-")

    def check(self, values) -> None:
        bad = [v for v in values if not self.low <= v <= self.high or (self.whole and v != int(v))]
        if bad:
            raise ValueError(f"{self.cli} values must lie in [{self.low:g}, {self.high:g}]"
                             f"{' and be whole numbers' if self.whole else ''}, got {bad}")


def _har_error(cfg, value):
    from ..collab.har import noise_for_error
    if value == 0.0:
        return dataclasses.replace(cfg, har="oracle")
    return dataclasses.replace(cfg, har="model", har_noise_m=noise_for_error(value))


def _trials_setting():
    from ..pomdp.planners import PLANNERS
    return next(s for s in PLANNERS["despot"].settings if s.name == "trials")


ROBOTS_ONLY = ("proactive", "reactive")  # HAR and trust do not touch the human alone
EVERYONE = ("proactive", "reactive", "none")


ABLATION_AXES: dict[str, Axis] = {a.name: a for a in (
    Axis("har_error", (0.0, 0.1, 0.2, 0.3), ROBOTS_ONLY, _har_error, 0.0, 0.5),
    Axis("trust", (0.0, 0.5, 1.0), ROBOTS_ONLY, lambda c, v: dataclasses.replace(c, trust_probability=v),
         FIELDS["trust_probability"].low, FIELDS["trust_probability"].high, flag="--trust-probability"),
    Axis("t_max_s", (20.0, 30.0, 40.0), EVERYONE, lambda c, v: dataclasses.replace(c, t_max_s=v),
         FIELDS["t_max_s"].low, FIELDS["t_max_s"].high),
    # the online planning budget: the proactive robot only
    Axis("despot_trials", (5.0, 30.0, 100.0), ("proactive",),
         lambda c, v: dataclasses.replace(c, planner=c.planner.with_settings(trials=int(v))),
         _trials_setting().low, _trials_setting().high, whole=True),
)}


def run_ablation(base_cfg, axes: dict, scenarios: int, out: Path, jobs: int, progress=True,
                 cluster: str | None = None, conditions=DEFAULT_CONDITIONS, engine: str = "diagram",
                 redo_changed: bool = False) -> Path:
    """Vary one setting at a time (the others at their defaults) for those of ``conditions`` each
    axis touches (:data:`ABLATION_AXES`). Every point's runs go to one executor at once (``jobs``
    local processes or the Dask ``cluster``), each point in its folder ``out/AXIS=VALUE``, on
    ``engine`` (:data:`.runs.ENGINES`: the same task logs). Writes one tidy CSV, ``ablation.csv``,
    and a plot per axis. Resumes only runs of these settings and inputs (:func:`.runs.claim_study`)."""
    check_engine(engine)
    import csv
    points = [(axis, v, out / f"{axis}={v:g}", ABLATION_AXES[axis].apply(base_cfg, v))
              for axis, values in axes.items() for v in values]
    touched = {axis: ABLATION_AXES[axis].conditions(conditions, base_cfg) for axis in axes}
    with output_folder(out):
        claim_study(out, "ablation.json", base_cfg, redo_changed, conditions=list(conditions), engine=engine)
        run_all([(c, k, CONDITIONS[c].config(cfg, k), folder) for axis, _, folder, cfg in points
                 for c in touched[axis] for k in range(scenarios)], jobs, progress, engine, cluster=cluster,
                desc="ablation", while_idle=report_libraries)
        rows = []
        for axis, value, folder, cfg in points:
            for c in touched[axis]:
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


def _ablation_plots(rows, axes, out: Path) -> dict[str, list[str]]:
    """A plot per axis, a line per condition of its rows; returns the conditions each drew."""
    plt = pyplot()
    shown = [k for k, m in METRICS.items() if m.plot]
    drawn = {}
    for axis, values in axes.items():
        colours = {c: CONDITIONS[c].colour for c in dict.fromkeys(r["condition"] for r in rows if r["axis"] == axis)}
        drawn[axis] = list(colours)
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
    return drawn
