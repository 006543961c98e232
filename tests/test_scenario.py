"""The scenario schema: one typed config, validated on construction, read from YAML and flags."""

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest

from cobot_drake.collab.config import ConfigError
from cobot_drake.pomdp.planners import PLANNERS, make_planner
from cobot_drake.scenario import FIELDS, PlannerConfig, ScenarioConfig, load_scenario
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[1]


def test_defaults_and_the_nested_planner():
    cfg = ScenarioConfig()
    assert (cfg.robot, cfg.tasks, cfg.seed, cfg.har) == ("proactive", 40, 0, "model")
    assert cfg.planner.as_dict() == {"kind": "despot", "scenarios": 200, "depth": 90, "trials": 30,
                                     "budget_ms": None, "regularization": 0.0, "xi": 0.95}
    assert PlannerConfig.parse("pomcp").as_dict() == {"kind": "pomcp", "depth": 90, "trials": 300, "budget_ms": None}
    assert PlannerConfig.parse("despot:trials=50,scenarios=100").get("trials") == 50


@pytest.mark.parametrize("change, field, reason", [
    ({"robot": "android"}, "robot", "expected one of"),
    ({"tasks": 0}, "tasks", "positive integer"),
    ({"seed": -1}, "seed", "non-negative"),
    ({"t_max_s": 0.5}, "t_max_s", "expected a number in"),
    ({"planner": {"kind": "despot", "trails": 5}}, "planner.trails", "unknown setting"),
    ({"planner": {"kind": "sarsop"}}, "planner.kind", "unknown planner"),
    ({"planner": "despot:trials=0"}, "planner.trials", "expected a value in"),
    ({"models_dir": 3}, "models_dir", "expected a folder"),
    ({"robot_model": ""}, "robot_model", "expected a file name"),
])
def test_every_field_is_checked_on_construction(change, field, reason):
    with pytest.raises(ConfigError, match=reason) as exc:
        dataclasses.replace(ScenarioConfig(), **change)
    assert exc.value.field == field


@pytest.mark.parametrize("change, field, reason", [
    ({"human_models": {"grumpy": "x.pomdpx"}}, "human_models.grumpy", "not a registered human type"),
    ({"human_models": {"tired": "/no/such.pomdpx"}}, "human_models.tired", "no such file"),
    ({"models_dir": "/no/such/folder"}, "models_dir", "existing folder"),
    ({"robot_model": "/no/such.pomdpx"}, "robot_model", "no such file"),
    ({"reactions": "grumpy"}, "reactions", "no such reaction model"),
])
def test_the_files_a_config_names_are_checked_when_the_cell_is_made(change, field, reason, monkeypatch):
    """Constructing a config reads no file; making its cell checks every file it names first."""
    import builtins
    import io
    import os
    from cobot_drake.cell import make_cell
    from cobot_drake.scenario import check_files
    touched = []
    for module, name in ((builtins, "open"), (io, "open"), (os, "stat"), (os, "scandir"), (os, "listdir")):
        real = getattr(module, name)
        monkeypatch.setattr(module, name, lambda *a, _real=real, _name=name, **k: touched.append(_name) or _real(*a, **k))
    cfg = dataclasses.replace(ScenarioConfig(robot="none", tasks=1), **change)
    monkeypatch.undo()
    assert touched == []
    check_files(ScenarioConfig(robot="none", tasks=1, models_dir=str(REPO / "models")))  # a good one passes
    for check in (check_files, make_cell):
        with pytest.raises(ConfigError, match=reason) as exc:
            check(cfg)
        assert exc.value.field == field


def test_each_field_declares_its_check_flag_help_and_scope_on_the_dataclass():
    """FIELDS is gathered from the dataclass, and a study's shared fields are those of scope shared:
    a field appended anywhere lands in the right lists with no list to edit."""
    from cobot_drake.cli_args import EXPERIMENT_FIELDS, RUN_FIELDS
    from cobot_drake.scenario import SCOPES, field_names
    assert list(FIELDS) == [f.name for f in dataclasses.fields(ScenarioConfig)]
    assert all(f.scope in SCOPES and f.help for f in FIELDS.values())
    assert RUN_FIELDS == field_names() and set(RUN_FIELDS) == {n for n, f in FIELDS.items() if f.cli}
    assert EXPERIMENT_FIELDS == tuple(n for n in RUN_FIELDS if FIELDS[n].scope == "shared")
    assert {"robot", "tasks", "seed", "human", "operator_fallback"}.isdisjoint(EXPERIMENT_FIELDS)
    assert FIELDS["learning"].robot == "proactive" and FIELDS["reactive_rules"].robot == "reactive"
    with pytest.raises(ValueError, match="unknown scope"):
        field_names("per-run")


def test_yaml_names_the_file_the_key_and_the_value(tmp_path):
    good = tmp_path / "s.yaml"
    good.write_text("robot: reactive\ntasks: 3\nplanner: {kind: pomcp, trials: 40}\n")
    cfg = load_scenario(good)
    assert (cfg.robot, cfg.tasks, cfg.planner.kind, cfg.planner.get("trials")) == ("reactive", 3, "pomcp", 40)
    bad = tmp_path / "bad.yaml"
    bad.write_text("planner: {kind: despot, scenarios: -4}\n")
    with pytest.raises(ConfigError) as exc:
        load_scenario(bad)
    assert exc.value.file == str(bad) and exc.value.field == "planner.scenarios" and exc.value.value == -4
    bad.write_text("period_s: 0.1\n")  # set from code only
    with pytest.raises(ConfigError, match="unknown key"):
        load_scenario(bad)


def test_every_planner_of_the_registry_builds_from_its_settings():
    from cobot_drake.pomdp.problems import tiger
    import numpy as np
    t = tiger()
    for kind in PLANNERS:
        settings = dict(PlannerConfig(kind).settings)
        if kind == "offline":
            settings["solve_time_s"] = 0.5
        planner = make_planner(kind, t, np.random.default_rng(0), **settings)
        assert 0 <= planner.plan(t.initial_belief).action < t.n_actions


def test_checking_a_scenario_imports_no_pydrake(tmp_path):
    code = ("import sys; from cobot_drake.scenario import load_scenario, ScenarioConfig; ScenarioConfig(); "
            "from cobot_drake.cell import make_cell; from cobot_drake.collab.episode import ScenarioRunner; "
            "assert not [m for m in sys.modules if m.startswith('pydrake')], 'pydrake imported'")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_the_schema_is_light():
    """Checking a scenario config loads neither pydrake, numba nor SciPy (the planners load when one is made)."""
    code = ("import sys; from cobot_drake.scenario import ScenarioConfig, load_scenario; "
            "ScenarioConfig(planner=ScenarioConfig().planner.with_settings(trials=5)); "
            "heavy = sorted({m.split('.')[0] for m in sys.modules} & {'pydrake', 'numba', 'scipy', 'matplotlib'}); "
            "assert not heavy, heavy")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_the_flags_come_from_the_schema():
    proc = run_cli(["--help"])
    for spec in FIELDS.values():
        if spec.cli:
            assert spec.cli in proc.stdout, spec.cli


def test_each_robot_has_its_builder_and_its_own_settings():
    """The robots of the schema are the cell's registry; a single run refuses a setting that only
    another robot reads (exit 2, naming the flag), and a study's shared settings are not refused."""
    from cobot_drake.cell import ROBOT_BUILDERS
    from cobot_drake.scenario import ROBOT_SETTINGS, ROBOTS, ProactiveSettings, settings_of_other_robots
    assert tuple(ROBOT_BUILDERS) == ROBOTS == tuple(ROBOT_SETTINGS)
    for robot, kind in ROBOT_SETTINGS.items():  # a typed variant per robot: exactly the fields marked as its own
        assert set(kind.__dataclass_fields__) == {n for n, f in FIELDS.items() if f.robot == robot} <= set(FIELDS)
    settings = ScenarioConfig(learning="off", particles=50).robot_settings
    assert isinstance(settings, ProactiveSettings) and (settings.learning, settings.particles) == ("off", 50)
    assert settings_of_other_robots(ScenarioConfig(robot="reactive")) == ()
    assert settings_of_other_robots(ScenarioConfig(robot="reactive", learning="off", hazards="late")) == \
        ("learning", "hazards")
    assert settings_of_other_robots(ScenarioConfig(robot="proactive", reactive_rules="ours")) == ("reactive_rules",)
    proc = run_cli(["--robot", "reactive", "--learning", "off", "--tasks", "1"])
    assert proc.returncode == 2 and "--learning configures the proactive robot" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_the_timing_a_scenario_changes_is_checked_again(tmp_path):
    """The scenario's t_max and pace change the timing the cell runs on, so its checks run again on
    it, and the error names the file with the change; the timed robot's derivation is checked too."""
    import shutil
    from cobot_drake.cell import check_world, world_timing
    with pytest.raises(ConfigError, match=r"timing.yaml with t_max_s = 2: field 'task.perception_delay'"):
        world_timing(ScenarioConfig(t_max_s=2.0))
    with pytest.raises(ConfigError, match=r"timing.yaml with pace = 4: field 'human\.[a-zA-Z_]+': a step of hers"):
        world_timing(ScenarioConfig(pace=4.0))
    assert world_timing(ScenarioConfig(t_max_s=12.0, pace=0.7)).t_max == 12.0
    models = tmp_path / "models"
    shutil.copytree(REPO / "models", models)
    timing = models / "timing.yaml"
    text = timing.read_text()
    for key, value in (("lift_after", 33.0), ("release_after", 33.5), ("grasp_motion", 34.0)):
        text = text.replace(f"  {key}: [", f"  {key}: [{value}, \"edited\"]  # ", 1)
    timing.write_text(text)
    cfg = ScenarioConfig(models_dir=str(models))
    assert world_timing(cfg).lift_after == 33.0 and check_world(dataclasses.replace(cfg, robot="reactive"))
    with pytest.raises(ConfigError, match=r"field 'robot.lift_after': a take-over could never lift"):
        check_world(cfg)


def test_a_models_folder_prices_what_the_proactive_robot_plans_with(tmp_path, monkeypatch):
    """The warning-price diagnostic (benchmarks/bench_warning_price.py) rests on this: a reward
    table in the scenario's models folder is the one the timed robot's model is built from."""
    import numpy as np
    from cobot_drake.cell import RobotStreams, make_robot, world_timing
    monkeypatch.syspath_prepend(str(REPO / "benchmarks"))
    from bench_warning_price import break_even, priced_models, task_price

    def robot(cfg):
        streams = RobotStreams(*(np.random.default_rng(k) for k in range(3)))
        return make_robot(cfg, world_timing(cfg), streams)

    priced = ScenarioConfig(tasks=1, models_dir=str(priced_models(6.0, tmp_path / "models")))
    assert robot(ScenarioConfig(tasks=1)).reward("grasp", "WarningReceived") == -task_price() == -3.0
    assert robot(priced).reward("grasp", "WarningReceived") == -6.0
    assert robot(priced).reward("grasp", "GlobalSuccess") == 6.0  # the rest of the table is the task's
    assert (break_even(3.0), break_even(6.0)) == (0.25, 0.4)  # 3 / (6 + 3 + 3), 6 / (6 + 6 + 3)
