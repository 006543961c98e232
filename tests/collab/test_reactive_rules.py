"""The reactive robot's rules as its authors built them (REFERENCE §2), one by one, on hand-made
observation sequences; and the earlier variant, kept as reactive_rules: ours."""

import pytest

from cobot_drake.collab.observation import Observation, observable_code
from cobot_drake.collab.robot_models import load_reactive_model
from cobot_drake.collab.robots import ReactiveRobot

IDLE, LOOK = Observation("idle", True), Observation("lookAround", True)
GRASP, WARN, AWAY = Observation("graspAttempt", True), Observation("warnRobot", True), Observation("walkAway", False)


def _run(sequence, rules="authors", start=None):
    r = ReactiveRobot(load_reactive_model(), 15.0, rules)
    if start:
        r.state = start
    return [r.observe(obs, t) for obs, t in sequence]


def test_the_authors_codes_of_our_observations():
    assert [observable_code(o) for o in (IDLE, LOOK, GRASP, WARN, AWAY)] == [35, 34, 7, 19, 0]
    assert observable_code(Observation("idle", False)) == 32  # idle, not detected
    assert observable_code(Observation("warnRobot", True, "success")) == 27
    assert observable_code(Observation("graspAttempt", False), previous=19) == 19  # unlisted: the previous code
    assert observable_code(Observation("graspAttempt", False, "fail"), previous=19) == 64


def test_rule_1_the_timeout_comes_before_the_gestures():
    assert _run([(WARN, 16.0)]) == ["HumanNeedsHelp"]  # 15 s passed: the stop gesture is not even read
    assert _run([(WARN, 16.0)], "ours") == ["WarningReceived"]
    assert _run([(IDLE, 14.9)]) == ["TaskHuman"]


def test_rule_1_not_right_after_help_and_not_with_a_container_occupied():
    assert _run([(IDLE, 15.0), (IDLE, 20.0), (LOOK, 25.0)]) == ["HumanNeedsHelp"] * 3  # codes 34/35 keep it
    assert _run([(Observation("idle", True, "success"), 20.0)]) == ["GlobalSuccess"]


def test_rule_2_one_failed_attempt_gives_one_take_over():
    seq = [(GRASP, 4.0), (IDLE, 9.0), (WARN, 11.0), (IDLE, 12.0), (IDLE, 13.0)]
    assert _run(seq) == ["TaskHuman", "HumanNeedsHelp", "WarningReceived", "WarningReceived", "WarningReceived"]
    # the earlier variant kept the attempt and took over again every other step
    assert _run(seq, "ours") == ["TaskHuman", "HumanNeedsHelp", "WarningReceived", "HumanNeedsHelp", "TaskHuman"]


def test_rule_3_not_detected_after_task_human_is_help_after_task_robot_stays():
    assert _run([(AWAY, 3.0)]) == ["HumanNeedsHelp"]
    assert _run([(AWAY, 3.0)], start="TaskRobot") == ["TaskRobot"]


def test_rule_3_an_idle_human_who_is_not_detected_needs_help():
    assert _run([(Observation("idle", False), 3.0)], start="WarningReceived") == ["HumanNeedsHelp"]


def test_rule_3_the_codes_without_news_keep_the_previous_state():
    for obs in (IDLE, LOOK, Observation("walkAway", True)):  # 35, 34, 2
        assert _run([(obs, 3.0)], start="WarningReceived") == ["WarningReceived"]


def test_rule_3_trays_and_the_stop_gesture():
    assert _run([(Observation("graspAttempt", True, "success"), 3.0)]) == ["GlobalSuccess"]  # 15
    assert _run([(Observation("lookAround", False, "success"), 3.0)]) == ["GlobalSuccess"]  # 40
    assert _run([(Observation("idle", True, "fail"), 33.0)]) == ["GlobalFail"]  # 99
    assert _run([(Observation("warnRobot", True, "success"), 3.0)]) == ["WarningReceived"]  # 27: the gesture wins
    assert _run([(Observation("warnRobot", True, "success"), 3.0)], "ours") == ["GlobalSuccess"]


def test_fix_an_empty_state_keeps_the_previous_one():
    """REFERENCE §9.4: the authors' code 0 after WarningReceived (and any unlisted code) gave an
    empty state, which their DESPOT read as state 0 (TaskHuman); here the state is kept."""
    assert _run([(AWAY, 3.0)], start="WarningReceived") == ["WarningReceived"]
    assert _run([(Observation("graspAttempt", False), 3.0)], start="GlobalSuccess") == ["GlobalSuccess"]


def test_unknown_rules_are_refused():
    with pytest.raises(ValueError, match="reactive rules"):
        ReactiveRobot(load_reactive_model(), 15.0, "mine")
