"""Bad YAML gives an error naming the file, the field and the value."""

import pytest

from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.human_types import load_human_type
from cobot_drake.collab.reactions import load_reactions
from cobot_drake.collab.schedule import load_schedule
from cobot_drake.collab.robot_models import load_proactive_model

from ..conftest import edited_model


def test_missing_field(tmp_path):
    path = edited_model(tmp_path, "human_normal.yaml", 'discount: [0.95, "a task lasts a handful of steps; the human plans over about 20"]\n', "")
    with pytest.raises(ConfigError) as info:
        load_human_type(path)
    assert str(path) in str(info.value) and "field 'discount'" in str(info.value) and "missing" in str(info.value)


def test_row_not_summing_to_one(tmp_path):
    path = edited_model(tmp_path, "human_normal.yaml", 'GlobalSuccess: [0.85, "she expects to lift it"]',
                 'GlobalSuccess: [0.75, "she expects to lift it"]')
    with pytest.raises(ConfigError, match=r"field 'transitions.Evaluating.graspAttempt': probabilities sum to 0.9") as info:
        load_human_type(path)
    assert "0.75" in str(info.value) and str(path) in str(info.value)


def test_unknown_state_name(tmp_path):
    path = edited_model(tmp_path, "proactive_robot.yaml", 'WarningReceived: [0.2, "annoys a busy human"]',
                 'WarningRecieved: [0.2, "annoys a busy human"]')
    with pytest.raises(ConfigError, match=r"field 'transitions.TaskHuman.point.WarningRecieved': unknown name 'WarningRecieved'"):
        load_proactive_model(path)


def test_number_without_reason_and_unknown_key(tmp_path):
    path = edited_model(tmp_path, "human_normal.yaml", 'temperature: [0.4, "mostly the best action, sometimes another: people are not optimal"]',
                 "temperature: 0.4")
    with pytest.raises(ConfigError, match=r"field 'policy.temperature': expected \[number, \"reason\"\] \(value: 0.4\)"):
        load_human_type(path)
    path = edited_model(tmp_path, "human_normal.yaml", "type: normal", "type: normal\nmood: grumpy")
    with pytest.raises(ConfigError, match=r"field 'mood': unknown key"):
        load_human_type(path)


@pytest.mark.parametrize("name, old, new, match", [
    ("schedule.yaml", "{tasks: [12, 16], values: [0.04, 0.12]", "{tasks: [16, 12], values: [0.04, 0.12]",
     r"field 'types.tired\[0\].tasks'.*\[16, 12\]"),
    ("schedule.yaml", "{tasks: [32, 200], values: [0.38, 0.38]", "{tasks: [32, 200], values: [0.90, 0.90]", "exceed 1"),
    ("proactive_robot.yaml", '"*@early": {TaskHuman: [0.6,', '"*@erly": {TaskHuman: [0.6,',
     r"field 'transitions.TaskHuman.\*@erly': unknown key; allowed: idle, idle@early"),
    ("proactive_robot.yaml", '    early: [0.5, "her steps', '    early: [1.5, "her steps',
     r"field 'clock.advance.early': must be <= 1.0 \(value: 1.5\)"),
])
def test_a_bad_schedule_band_or_robot_row_names_its_field(tmp_path, name, old, new, match):
    load = load_schedule if name == "schedule.yaml" else load_proactive_model
    with pytest.raises(ConfigError, match=match):
        load(edited_model(tmp_path, name, old, new))


def test_graspless_success_is_rejected(tmp_path):
    path = edited_model(tmp_path, "human_normal.yaml", 'walkAway: {Recovery: [1.0, "leaving means a break"]}',
                 'walkAway: {GlobalSuccess: [1.0, "leaving means a break"]}')
    with pytest.raises(ConfigError, match="only graspAttempt can lead to GlobalSuccess"):
        load_human_type(path)


def test_unreadable_and_invalid_yaml(tmp_path):
    with pytest.raises(ConfigError, match="cannot read"):
        load_human_type(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("type: [normal\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_human_type(bad)


@pytest.mark.parametrize("old, new, field", [
    ('idle: {median: 6.4, iqr: [4.5, 8.5]', 'idle: {median: 0, iqr: [4.5, 8.5]', "human.idle.median"),
    ('idle: {median: 6.4, iqr: [4.5, 8.5]', 'idle: {median: 6.4, iqr: [8.5, 4.5]', "human.idle.iqr"),
    ('idle: {median: 6.4, iqr: [4.5, 8.5]', 'idle: {median: 6.4, iqr: [0, 8.5]', "human.idle.iqr"),
    ('idle: {median: 6.4, iqr: [4.5, 8.5]', 'idle: {median: .nan, iqr: [4.5, 8.5]', "human.idle.median"),
    ('walkAway: {median: 11.9, iqr: [7.5, 15.9]', 'walkAway: {median: 31.0, iqr: [7.5, 35.0]', "human.walkAway"),
    ('perception_delay: [2.7,', 'perception_delay: [0.0,', "task.perception_delay"),
    ('perception_delay: [2.7,', 'perception_delay: [30.0,', "task.perception_delay"),
    ('first_step_after: [0.9,', 'first_step_after: [31.0,', "task.first_step_after"),
])
def test_timing_distributions_and_delay_are_checked(tmp_path, old, new, field):
    """A step length with a non-positive median or spread, a step longer than the task and a
    perception delay outside (0, t_max) are refused with the file, the field and the value."""
    from cobot_drake.collab.timing import load_timing
    path = edited_model(tmp_path, "timing.yaml", old, new)
    with pytest.raises(ConfigError) as err:
        load_timing(path)
    assert str(path) in str(err.value) and f"field '{field}" in str(err.value)


def test_a_reaction_delay_with_no_spread_is_refused(tmp_path):
    path = edited_model(tmp_path, "reactions_logged.yaml", "iqr: [4.3, 5.5]", "iqr: [5.5, 5.5]")
    with pytest.raises(ConfigError, match=r"field 'warning_delay_s.iqr'.*need 0 < q1 < q3"):
        load_reactions(path)


def test_the_fast_loader_reads_every_shipped_model_as_the_safe_loader_does():
    """load_yaml parses with libyaml where it is built in: the same data as yaml.safe_load, file by file."""
    import yaml
    from cobot_drake.collab.config import load_yaml, model_files
    yaml_files = [p for p in model_files().values() if p.suffix == ".yaml"]
    assert len(yaml_files) >= 10
    for path in yaml_files:
        assert load_yaml(path)[1] == yaml.safe_load(path.read_text()), path.name


def test_a_file_read_again_gives_its_data_afresh_each_a_copy_of_its_own(tmp_path):
    """load_yaml parses a text once a process: the data of a file read again is equal and never the
    same object (a caller may change it), and a file edited on the same path reads as edited."""
    from cobot_drake.collab.config import load_yaml
    path = tmp_path / "m.yaml"
    path.write_text("a: [1, 2]\nb: {c: x}\n")
    first = load_yaml(path)[1]
    first["a"].append(3)
    first["b"]["c"] = "changed"
    assert load_yaml(path)[1] == {"a": [1, 2], "b": {"c": "x"}}
    path.write_text("a: [1]\n")
    assert load_yaml(path)[1] == {"a": [1]}
