import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cobot_drake.collab.metrics import METRICS, DecisionRecord, Metric, TaskLog
from cobot_drake.study import aggregate, run_experiment
from cobot_drake.stats import paired_permutation_p as permutation_test, smallest_p
from cobot_drake.scenario import ScenarioConfig
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[2]
os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")


def test_permutation_test_by_hand():
    # 4 positive differences: only the all-plus and all-minus of 16 sign patterns are as extreme
    assert permutation_test([1.0, 2.0, 3.0, 4.0]) == pytest.approx(2 / 16)
    assert permutation_test([1.0, -1.0, 1.0, -1.0]) == 1.0
    assert permutation_test([0.0, 0.0]) == 1.0
    assert permutation_test([1.0, 2.0, 3.0, 4.0, 5.0]) == pytest.approx(smallest_p(5)) == pytest.approx(0.0625)
    many = permutation_test(list(np.full(20, 0.5) + np.random.default_rng(0).normal(0, 0.1, 20)))
    assert many < 0.001


def test_breakdown_by_human_type_and_true_situation():
    from cobot_drake.study.report import breakdown_markdown

    def task(ty, ok, decisions=()):
        return TaskLog(1, ty, "success" if ok else "fail", decisions=[DecisionRecord(0.0, "x", t, e, "proactive", "o", "idle",
                                                                               0.0) for t, e in decisions])
    runs = {"proactive": [({}, [task("normal", True, [("TaskHuman", "TaskHuman"), ("NeedsHelp", "MayNotBeCapable")]),
                                task("stubborn", False, [("NeedsHelp", "NeedsHelp"), ("NeedsHelp", "MayNotBeCapable")])])],
            "reactive": [({}, [task("stubborn", True), task("stubborn", False)])]}
    md = breakdown_markdown(runs, ("normal", "stubborn", "distracted", "tired"))
    assert "| proactive | 100.0 % (1; 21–100) | 0.0 % (1; 0–79) | – | – |" in md  # Wilson intervals of 1/1, 0/1
    assert "| reactive | – | 50.0 % (2; 9–91) | – | – |" in md
    assert "| NeedsHelp | 3 | 33.3 % | MayNotBeCapable 67 %, NeedsHelp 33 % |" in md


@pytest.fixture(scope="module")
def small_experiment(tmp_path_factory):
    out = tmp_path_factory.mktemp("exp")
    table = run_experiment(ScenarioConfig(tasks=3), 2, out, jobs=1)
    return out, table


def test_outputs_and_table(small_experiment):
    out, table = small_experiment
    for name in ("table1.json", "table1.md", "fig6.png", "fig7.png", "report.md"):
        assert (out / name).is_file(), name
    t = json.loads((out / "table1.json").read_text())
    assert set(t) >= {"proactive", "reactive", "human_alone"}
    for c in ("proactive", "reactive", "human_alone"):
        assert set(METRICS) <= set(t[c]) and set(t[c]["ci95"]) == set(METRICS)
    assert t["human_alone"]["mean_reward"] is None and t["human_alone"]["stage2_help_judgement"] is None
    assert t["reactive"]["stage1_group_accuracy"] is None  # stage 1 is the proactive robot's own
    for c in ("proactive", "reactive"):
        assert t[c]["estimation_accuracy"] is not None and t["human_alone"]["estimation_accuracy"] is None
    assert 0.0 <= t["proactive"]["success_rate"] <= 1.0
    md = (out / "table1.md").read_text()
    assert "87.0 %" in md and "13.80" in md and "71.4 %" in md  # the paper's numbers beside ours
    header = md.splitlines()[2]
    assert header.startswith("| metric | reactive (paper) | reactive (authors' logs) | reactive (authors' logs, first "
                             "attempts) | reactive (ours) | proactive (paper) |")
    assert "| Estimation accuracy (the paper's stage-1 row) | " in md and "| Take-overs accepted" in md
    assert "84.3 %" in md and "57.5 %" in md  # first attempts, proactive; the human alone in the logs
    import csv
    rows = list(csv.DictReader((out / "per_task.csv").open()))
    assert len(rows) == 3 * 2 * 3
    assert list(rows[0])[:14] == ["condition", "scenario", "seed", "task", "human_type", "trust", "outcome",
                                  "who_succeeded", "success", "warnings", "reward", "duration_s",
                                  "estimation_accuracy", "stage1_group_accuracy"][:14]
    assert {"takeovers", "first_takeover_s", "takeover_refused"} <= set(rows[0])
    report = (out / "report.md").read_text()
    assert "fig7.png" in report and "permutation" in report and "## Where the conditions differ" in report
    assert (out / "fig7.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    section = report.split("## The paper's claims, checked")[1].split("\n## ")[0]
    claims = {cells[0]: cells[2] for line in section.splitlines() if line.startswith("| ")
              for cells in [line.strip("| ").split(" | ")]}
    assert claims["proactive succeeds more than reactive (long run)"].endswith(" points")  # each in its unit
    assert claims["proactive draws fewer warnings than reactive"].endswith(" a task")
    assert claims["proactive tasks are shorter than reactive ones"].endswith(" s")
    assert claims["no real difference in the first 10 tasks"].endswith(" points")


def test_rerun_resumes_without_recomputing(small_experiment):
    out, _ = small_experiment
    summary = out / "runs" / "proactive" / "scenario_000" / "summary.json"
    before = summary.stat().st_mtime_ns
    run_experiment(ScenarioConfig(tasks=3), 2, out, jobs=1)
    assert summary.stat().st_mtime_ns == before
    assert not list(out.glob("runs/*/*.partial"))


def test_experiment_cli_and_settings_guard(tmp_path):
    args = ["experiment", "--scenarios", "1", "--tasks", "2", "--out", tmp_path / "e", "--jobs", "1"]
    proc = run_cli(args)
    assert proc.returncode == 0, proc.stderr
    assert "| Success rate |" in proc.stdout
    other = run_cli([*args[:3], "--tasks", "3", *args[5:]])
    assert other.returncode == 2 and "other settings" in other.stderr and "tasks 2 there, 3 here" in other.stderr
    bad = subprocess.run([sys.executable, str(REPO / "run_scenario.py"), "experiment", "--scenarios", "0"],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    # a task shorter than the robot's perception delay: refused before the folder is claimed or a run starts
    short = run_cli([*args[:5], "--out", tmp_path / "short", "--t-max-s", "2", "--conditions", "reactive,human_alone"])
    assert short.returncode == 2 and short.stderr.count("\n") == 1, short.stderr
    assert "timing.yaml with t_max_s = 2: field 'task.perception_delay'" in short.stderr and "(value: 2.7)" in short.stderr
    assert not (tmp_path / "short").exists()


def test_noise_calibration_hits_the_target_error():
    from cobot_drake.collab.har import GestureClassifier, HARConfig, noise_for_error, overall_error
    sigma = noise_for_error(0.2)
    measured = overall_error(GestureClassifier(HARConfig(sensor_noise_m=sigma)).confusion(300, seed=21))
    assert abs(measured - 0.2) < 0.03 and noise_for_error(0.0) == 0.0
    assert noise_for_error(0.1) < sigma < noise_for_error(0.3)
    with pytest.raises(ValueError):
        noise_for_error(0.95)


def test_ablation_writes_a_tidy_csv_and_a_plot_per_axis(tmp_path):
    import csv
    from cobot_drake.study import run_ablation
    axes = {"har_error": (0.0, 0.2), "trust": (1.0,), "t_max_s": (20.0,), "despot_trials": (5.0,)}
    path = run_ablation(ScenarioConfig(tasks=2), axes, 1, tmp_path, jobs=1, engine="runner")
    rows = list(csv.DictReader(path.open()))
    assert {r["axis"] for r in rows} == set(axes)
    assert {r["condition"] for r in rows if r["axis"] == "t_max_s"} == {"proactive", "reactive", "human_alone"}
    assert {r["condition"] for r in rows if r["axis"] == "trust"} == {"proactive", "reactive"}
    assert {r["condition"] for r in rows if r["axis"] == "despot_trials"} == {"proactive"}
    assert len(rows) == 2 * 2 + 2 + 3 + 1
    for axis in axes:
        assert (tmp_path / f"ablation_{axis}.png").read_bytes()[:4] == b"\x89PNG"
    proc = run_cli(["ablation", "--trust-probability", "2"])
    assert proc.returncode == 2 and "--trust-probability values must lie in [0, 1]" in proc.stderr
    proc = run_cli(["ablation", "--despot-trials", "2.5"])
    assert proc.returncode == 2 and "--despot-trials values must lie in [1, 1e+07]" in proc.stderr


def test_offline_robot_row(tmp_path):
    """The offline condition's row; it takes the study's offline settings (here a solve to a gap of
    0.2, of at most 2 s, not 30 s)."""
    from cobot_drake.study.conditions import CONDITIONS
    base = ScenarioConfig(tasks=2, planner="offline:solve_time_s=2,target_gap=0.2")
    assert CONDITIONS["proactive_offline"].config(base, 0).planner.get("solve_time_s") == 2.0
    assert CONDITIONS["proactive_offline"].config(ScenarioConfig(), 0).planner.get("solve_time_s") == 30.0
    table = run_experiment(base, 1, tmp_path, jobs=1, offline_robot=True, conditions=("reactive",))
    assert "proactive_offline" in table
    assert "offline policy" in (tmp_path / "table1.md").read_text()


def test_a_metric_added_to_the_registry_appears_in_table_1(small_experiment, tmp_path, monkeypatch):
    import shutil
    out = tmp_path / "copy"
    shutil.copytree(small_experiment[0], out)
    extra = Metric("robot_share", "Tasks the robot won", "%", "share of tasks the robot put in a green container",
                   lambda ts: sum(t.who == "robot" for t in ts) / len(ts), per_task=lambda t: float(t.who == "robot"),
                   references={"paper": {"proactive": 0.21}})
    monkeypatch.setitem(METRICS, "robot_share", extra)
    table = aggregate(out, 2, ScenarioConfig(tasks=3))
    assert 0.0 <= table["proactive"]["robot_share"] <= 1.0 and table["human_alone"]["robot_share"] == 0.0
    md = (out / "table1.md").read_text()
    assert "| Tasks the robot won | " in md and "21.0 %" in md


def test_a_fifth_human_type_is_one_file_and_a_schedule_entry(tmp_path):
    """A new type on a copy of the models: its YAML file and its schedule entry, nothing else."""
    import shutil
    from cobot_drake.collab.config import model_path
    models = tmp_path / "models"
    shutil.copytree(model_path("schedule.yaml").parent, models, ignore=shutil.ignore_patterns("__pycache__", "*.py"))
    text = (models / "human_normal.yaml").read_text().replace("type: normal", "type: careful", 1)
    (models / "human_careful.yaml").write_text(text.replace("colour: [0.6, 0.6, 0.6]", "colour: [0.1, 0.8, 0.8]"))
    sched = (models / "schedule.yaml").read_text().replace("types:\n", "types:\n  careful:\n    - {tasks: [2, 10], "
                                                         "values: [0.5, 0.5], why: \"half of the tasks\"}\n", 1)
    (models / "schedule.yaml").write_text(sched)
    out = tmp_path / "exp"
    run_experiment(ScenarioConfig(tasks=6, models_dir=str(models)), 1, out, jobs=1, conditions=("human_alone",))
    report = (out / "report.md").read_text()
    header = next(line for line in report.splitlines() if line.startswith("| condition |"))
    assert header == "| condition | normal | careful | stubborn | distracted | tired |"
    tasks = json.loads((out / "runs" / "human_alone" / "scenario_000" / "tasks.json").read_text())
    assert "careful" in {t["human_type"] for t in tasks}


def test_every_condition_meets_the_same_human_types(small_experiment):
    """Common random numbers: the type sequence (and trust) of scenario k is the same in every condition."""
    import csv
    out, _ = small_experiment
    rows = list(csv.DictReader((out / "per_task.csv").open()))
    by = {}
    for r in rows:
        by.setdefault((r["scenario"], r["task"]), set()).add((r["human_type"], r["trust"]))
    assert all(len(v) == 1 for v in by.values())


def test_the_type_sequence_does_not_depend_on_the_robot():
    from cobot_drake.cell import scenario_runner
    types = {robot: [t.human_type for t in scenario_runner(ScenarioConfig(robot=robot, tasks=30,
                                                                                      seed=7)).run()]
             for robot in ("none", "reactive")}
    assert types["none"] == types["reactive"] and len(set(types["none"])) > 1


def test_the_runner_engine_gives_the_diagrams_results(small_experiment, tmp_path):
    """The shared small experiment ran on the diagram; the runner gives its task logs and Table 1."""
    diagram, _ = small_experiment
    run_experiment(ScenarioConfig(tasks=3), 2, tmp_path / "r", jobs=1, engine="runner")
    for c in ("proactive", "reactive", "human_alone"):
        for k in range(2):
            a = json.loads((diagram / "runs" / c / f"scenario_{k:03d}" / "tasks.json").read_text())
            b = json.loads((tmp_path / "r" / "runs" / c / f"scenario_{k:03d}" / "tasks.json").read_text())
            assert a == b, (c, k)
    assert (diagram / "table1.md").read_text() == (tmp_path / "r" / "table1.md").read_text()


def test_a_changed_model_file_is_never_reused_silently(tmp_path):
    """A reward changed in a copy of models/: the rerun on the same --out is refused with one line
    naming the file, and redone with --redo-changed; each run folder records what produced it."""
    import shutil
    repo = Path(__file__).resolve().parents[2]
    models = tmp_path / "models"
    shutil.copytree(repo / "models", models)
    out = tmp_path / "exp"
    args = ["experiment", "--scenarios", "1", "--tasks", "2", "--engine", "runner", "--jobs", "1", "--conditions",
            "reactive", "--models-dir", models, "--out", out]
    first = run_cli(args)
    assert first.returncode == 0, first.stderr
    summary = json.loads((out / "runs" / "reactive" / "scenario_000" / "summary.json").read_text())
    assert summary["provenance"]["inputs"]["models/robot_rewards.yaml"]
    rewards = models / "robot_rewards.yaml"
    rewards.write_text(rewards.read_text().replace('idle: [6.0, "the product was inspected', 'idle: [60.0, "the product was inspected', 1))
    refused = run_cli(args)
    assert refused.returncode == 2 and "robot_rewards.yaml changed" in refused.stderr and "Traceback" not in refused.stderr
    redone = run_cli(args + ["--redo-changed"])
    assert redone.returncode == 0, redone.stderr
    again = json.loads((out / "runs" / "reactive" / "scenario_000" / "summary.json").read_text())
    assert again["provenance"] != summary["provenance"] and again["mean_reward"] != summary["mean_reward"]


@pytest.mark.slow
def test_an_ablation_folder_records_its_inputs_and_refuses_a_changed_one(tmp_path):
    import shutil
    repo = Path(__file__).resolve().parents[2]
    models = tmp_path / "models"
    shutil.copytree(repo / "models", models)
    out = tmp_path / "abl"
    args = ["ablation", "--scenarios", "1", "--tasks", "1", "--jobs", "1", "--har-error", "0.1", "--trust-probability",
            "", "--t-max-s", "", "--despot-trials", "", "--models-dir", models, "--engine", "runner", "--out", out]
    first = run_cli(args)
    assert first.returncode == 0, first.stderr
    record = json.loads((out / "ablation.json").read_text())
    assert record["provenance"]["inputs"]["models/robot_rewards.yaml"] and record["tasks"] == 1
    assert record["engine"] == "runner"
    runs = json.loads((out / "har_error=0.1" / "runs" / "reactive" / "scenario_000" / "summary.json").read_text())
    assert runs["engine"] == "runner"
    rewards = models / "robot_rewards.yaml"
    rewards.write_text(rewards.read_text().replace('idle: [6.0, "the product was inspected', 'idle: [60.0, "the product was inspected', 1))
    refused = run_cli(args)
    assert refused.returncode == 2 and "robot_rewards.yaml changed" in refused.stderr and "Traceback" not in refused.stderr
    redone = run_cli(args + ["--redo-changed"])
    assert redone.returncode == 0 and "its runs are redone" in redone.stderr, redone.stderr
    other = run_cli([*args[:4], "2", *args[5:]])  # --tasks 2
    assert other.returncode == 2 and "other settings" in other.stderr and "tasks 1 there, 2 here" in other.stderr


def test_a_condition_added_in_one_place_appears_in_every_table_and_figure(tmp_path, monkeypatch):
    """One entry of the registry: Table 1, the report, Figures 6-7 and the ablation plots show it."""
    import dataclasses
    from cobot_drake.study import CONDITIONS, Condition, run_ablation
    from cobot_drake.study import ablation as ablation_module, figures as figures_module, runs as runs_module
    label = "reactive, a condition added in one place"
    added = Condition("reactive_added", label, lambda cfg: dataclasses.replace(cfg, robot="reactive", robot_model=None),
                      colour="tab:red")
    monkeypatch.setitem(CONDITIONS, added.name, added)
    drawn = {}

    def recording(function, key):
        def wrapped(*args, **kwargs):
            drawn[key] = function(*args, **kwargs)
            return drawn[key]
        return wrapped
    monkeypatch.setattr(runs_module, "figures", recording(figures_module.figures, "figures"))
    monkeypatch.setattr(ablation_module, "_ablation_plots", recording(ablation_module._ablation_plots, "ablation"))
    base = ScenarioConfig(tasks=2, step_lengths="fixed")
    run_experiment(base, scenarios=1, out=tmp_path / "exp", jobs=1, progress=False, engine="runner",
                   conditions=("reactive", "reactive_added"))
    assert label in (tmp_path / "exp" / "table1.md").read_text()
    assert label in (tmp_path / "exp" / "report.md").read_text()
    assert "reactive_added" in drawn["figures"]["fig6"] and "reactive_added" in drawn["figures"]["fig7"]
    run_ablation(base, {"t_max_s": [30.0]}, 1, tmp_path / "abl", 1, progress=False,
                 conditions=("reactive", "reactive_added"))
    assert drawn["ablation"]["t_max_s"] == ["reactive", "reactive_added"]
    assert "reactive_added" in (tmp_path / "abl" / "ablation.csv").read_text()


def test_conditions_are_each_run_once_and_at_least_one_is_named():
    from cobot_drake.study import conditions_from
    assert conditions_from(["reactive", "proactive", "reactive"]) == ("reactive", "proactive")
    with pytest.raises(ValueError, match="no condition named"):
        conditions_from([])
    with pytest.raises(ValueError, match="unknown condition 'robots'"):
        conditions_from(["robots"])


def test_the_python_api_resumes_only_runs_of_its_own_settings(tmp_path):
    """run_experiment claims its folder as the command does: a rerun with other settings is
    refused, naming the setting, rather than reusing the runs under the new settings' name."""
    from cobot_drake.provenance import FolderError
    out = tmp_path / "exp"
    kw = dict(jobs=1, progress=False, engine="runner", conditions=("reactive",))
    run_experiment(ScenarioConfig(tasks=2, reactions="paper"), 1, out, **kw)
    assert json.loads((out / "experiment.json").read_text())["reactions"] == "paper"
    assert run_experiment(ScenarioConfig(tasks=2, reactions="paper"), 2, out, **kw)["_meta"]["scenarios"] == 2
    with pytest.raises(FolderError, match="other settings.*reactions 'paper' there, 'logged' here"):
        run_experiment(ScenarioConfig(tasks=2, reactions="logged"), 2, out, **kw)
