"""The authors' robots in our world: the reactive rules as the default, and their proactive POMDP
as the robot of the diagram and as a Table 1 condition. Tests that read the authors'
model skip when ../shared is absent."""

import json

import pytest

from cobot_drake.cell import make_cell
from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.observation import reference_code
from cobot_drake.pomdp import write_pomdpx
from cobot_drake.pomdp.problems import tiger
from cobot_drake.scenario import ScenarioConfig

from .conftest import reference_file, run_cli


def test_the_default_reactive_robot_follows_the_authors_rules():
    assert ScenarioConfig().reactive_rules == "authors"
    assert make_cell(ScenarioConfig(robot="reactive", tasks=1)).robot.rules == "authors"
    assert make_cell(ScenarioConfig(robot="reactive", tasks=1, reactive_rules="ours")).robot.rules == "ours"


def test_the_authors_proactive_model_is_the_robot_of_the_diagram(tmp_path):
    model = reference_file("proactive_robot_pomdp.pomdpx")
    cell = make_cell(ScenarioConfig(robot="proactive", tasks=1, robot_model=str(model)))
    assert cell.robot.observation_code is reference_code and cell.robot.model.n_states == 11
    assert not cell.robot.model.terminal.any()  # as the file defines it: nothing is terminal for DESPOT
    proc = run_cli(["--robot", "proactive", "--robot-model", model, "--tasks", "2", "--seed", "1", "--out", tmp_path])
    assert proc.returncode == 0, proc.stderr
    steps = (tmp_path / "steps.csv").read_text().splitlines()
    assert len(steps) > 2 and {line.split(",")[6] for line in steps[1:]} <= {"idle", "grasp", "cancel", "point",
                                                                            "graspPlanning"}


def test_a_model_the_adapter_cannot_serve_is_refused_naming_file_and_count(tmp_path):
    path = tmp_path / "tiger.pomdpx"
    write_pomdpx(tiger(), path)
    with pytest.raises(ConfigError) as exc:
        make_cell(ScenarioConfig(robot="proactive", tasks=1, robot_model=str(path)))
    assert exc.value.file == str(path) and exc.value.field == "observations" and exc.value.value == 2
    proc = run_cli(["--robot", "proactive", "--robot-model", path, "--tasks", "1", "--out", tmp_path / "o"])
    assert proc.returncode == 2 and "tiger.pomdpx" in proc.stderr and "(value: 2)" in proc.stderr


def test_the_experiment_takes_the_authors_proactive_condition(tmp_path):
    reference_file("proactive_robot_pomdp.pomdpx")
    from cobot_drake.study import run_experiment
    table = run_experiment(ScenarioConfig(tasks=2), 1, tmp_path, jobs=1, conditions=("reactive", "authors_proactive"))
    assert 0.0 <= table["authors_proactive"]["success_rate"] <= 1.0
    md = (tmp_path / "table1.md").read_text()
    header = md.splitlines()[2]
    assert header.startswith("| metric | reactive (paper) | reactive (authors' logs) |")
    assert header.endswith("| reactive (ours) | proactive (paper) | proactive (authors' logs) | proactive (authors' logs, "
                           "first attempts) | authors' proactive (ours) |")
    report = (tmp_path / "report.md").read_text()
    assert "the authors' proactive robot draws fewer warnings than reactive" in report
    summary = json.loads((tmp_path / "runs" / "authors_proactive" / "scenario_000" / "summary.json").read_text())
    assert summary["robot"] == "proactive"


def test_the_authors_condition_without_its_model_is_a_usage_error(tmp_path):
    proc = run_cli(["experiment", "--scenarios", "1", "--tasks", "1", "--conditions", "authors_proactive",
                    "--robot-model", tmp_path / "none.pomdpx", "--out", tmp_path])
    assert proc.returncode == 2 and "robot-model" in proc.stderr and "Traceback" not in proc.stderr
