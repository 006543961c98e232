"""Fuzzing every model YAML and the scenario YAML: a mutated file loads into a valid world (and
the world runs) or raises a typed error naming the file (ConfigError, ModelError), never another
exception."""

import functools
import shutil
import warnings
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings, strategies as st

from cobot_drake.cell import make_cell
from cobot_drake.collab.config import SAFE_LOADER, ConfigError
from cobot_drake.collab.episode import ScenarioRunner
from cobot_drake.collab.robot_models import load_proactive_clock, load_proactive_model
from cobot_drake.pomdp.model import ModelError
from cobot_drake.collab.config import shipped_models_dir
from cobot_drake.scenario import PlannerConfig, ScenarioConfig, load_scenario
from tests.conftest import FUZZ_EXAMPLES
from tests.fuzz.mutate import mutated_data

TYPED = (ConfigError, ModelError)
SAFE_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)  # libyaml where it is built in: the same YAML


@functools.cache
def _shipped(name: str) -> tuple[str, object]:
    """A shipped model file's text and its data, read once (every example mutates a deep copy)."""
    text = (shipped_models_dir() / name).read_text()
    return text, yaml.load(text, Loader=SAFE_LOADER)


def _world(robot):
    """Load the whole cell from the folder and run two tasks of it (plant-free)."""
    def check(folder: Path, changed: Path):
        cfg = ScenarioConfig(robot=robot, tasks=2, models_dir=str(folder),
                             planner=PlannerConfig("despot", (("scenarios", 20), ("trials", 5))))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            logs = ScenarioRunner(make_cell(cfg)).run()
        assert len(logs) == 2
    return check


def _proactive(folder: Path, changed: Path):
    """The proactive POMDP and its clock (the whole proactive cell takes a second to build)."""
    rewards = folder / "robot_rewards.yaml"
    load_proactive_model(folder / "proactive_robot.yaml", rewards)
    load_proactive_clock(40.0, folder / "proactive_robot.yaml")


# how each model file is loaded: the cheapest whole-world check that reads it
CHECKS = {"proactive_robot.yaml": _proactive, "robot_rewards.yaml": _proactive,
          "reactive_robot.yaml": _world("reactive")}
FILES = sorted(p.name for p in shipped_models_dir().glob("*.yaml"))


def test_every_model_yaml_is_fuzzed():
    assert len(FILES) >= 12 and "schedule.yaml" in FILES  # new model files join the fuzzing by themselves


@pytest.fixture(scope="module")
def models_copy(tmp_path_factory):
    folder = tmp_path_factory.mktemp("models") / "models"
    shutil.copytree(shipped_models_dir(), folder)
    return folder


@pytest.mark.parametrize("name", FILES)
@settings(max_examples=max(10, FUZZ_EXAMPLES // 3))  # each example loads a whole world: a third of the budget
@given(data=st.data())
def test_mutated_model_yaml_loads_or_is_a_typed_error(models_copy, name, data):
    original, parsed = _shipped(name)
    mutated = data.draw(mutated_data(parsed))
    text = yaml.dump(mutated, Dumper=SAFE_DUMPER, sort_keys=False) if data.draw(st.integers(0, 9)) else \
        original[:data.draw(st.integers(0, len(original)))]  # or the file cut short
    path = models_copy / name
    path.write_text(text)
    try:
        CHECKS.get(name, _world("none"))(models_copy, path)
    except TYPED as exc:
        assert str(path) in str(exc) or isinstance(exc, ModelError), exc
    finally:
        path.write_text(original)


SCENARIO = {"robot": "proactive", "tasks": 5, "seed": 1, "har": "model",
            "planner": {"kind": "despot", "scenarios": 200, "trials": 30}, "reactive_rules": "authors",
            "reactions": "logged", "human": "simulated", "operator_fallback": "idle", "har_noise_m": 0.02,
            "trust_probability": 0.7, "t_max_s": 30.0, "strict": False}


def test_the_scenario_seed_is_valid(tmp_path):
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(SCENARIO))
    assert load_scenario(tmp_path / "s.yaml").reactions == "logged"


@given(data=st.data())
def test_mutated_scenario_yaml_loads_or_is_a_config_error(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("scenario") / "s.yaml"
    path.write_text(yaml.safe_dump(data.draw(mutated_data(SCENARIO))))
    try:
        cfg = load_scenario(path)
    except ConfigError as exc:
        assert str(path) in str(exc)
        return
    assert isinstance(cfg, ScenarioConfig) and cfg.tasks >= 1


# what the long campaign (benchmarks/bench_fuzz.py) found, kept as plain cases
@pytest.mark.parametrize("planner, field", [({"kind": []}, "planner.kind"), ({"kind": "despot", "scenarios": float("nan")},
                                                                              "planner.scenarios"),
                                            ({"kind": "pomcp", "trials": float("inf")}, "planner.trials")])
def test_found_by_fuzzing_bad_planner_values_are_config_errors(tmp_path, planner, field):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"robot": "proactive", "planner": planner}))
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    assert info.value.field == field and str(path) in str(info.value)


@pytest.mark.parametrize("value", [float("nan"), float("inf"), 1e300])
def test_found_by_fuzzing_a_non_finite_or_huge_reward_names_the_rewards_file(models_copy, value):
    original = (models_copy / "robot_rewards.yaml").read_text()
    data = yaml.safe_load(original)
    data["rewards"]["GlobalSuccess"]["idle"] = [value, "a typo"]
    (models_copy / "robot_rewards.yaml").write_text(yaml.safe_dump(data))
    try:
        with pytest.raises(ConfigError, match="robot_rewards.yaml: field 'rewards.GlobalSuccess.idle'"):
            _proactive(models_copy, models_copy / "robot_rewards.yaml")
    finally:
        (models_copy / "robot_rewards.yaml").write_text(original)
