import pytest

from cobot_drake.collab.ground_truth import TruthProfile, proactive_truth, reactive_truth
from cobot_drake.collab.human_types import Counters
from cobot_drake.collab.human_types import load_human_types
from cobot_drake.collab.metrics import METRICS, DecisionRecord, TaskLog, scenario_metrics, task_columns, task_row

C = Counters
PROFILES = {name: t.truth for name, t in load_human_types().items()}  # each type's ground_truth section


@pytest.mark.parametrize("state, counters, type_name, trust, expected", [
    ("TaskHuman", C(), "normal", True, "TaskHuman"),
    ("GlobalSuccess", C(), "normal", True, "GlobalSuccess"),
    ("GlobalFail", C(), "tired", False, "GlobalFail"),
    ("TaskRobot", C(), "normal", True, "TaskRobot"),
    ("Evaluating", C(evaluating=1), "tired", True, "MayBeTired"),
    ("Evaluating", C(evaluating=2), "normal", True, "TaskHuman"),
    ("Evaluating", C(evaluating=3, no_attention=1), "normal", True, "NoFocus"),
    ("Evaluating", C(evaluating=3, failed=1), "stubborn", True, "MayNotBeCapable"),
    ("Evaluating", C(evaluating=3), "distracted", True, "NoFocus"),
    ("Evaluating", C(evaluating=3), "normal", True, "TaskHuman"),
    ("FailedToGrasp", C(failed=1, evaluating=2), "normal", True, "NeedsHelp"),
    ("FailedToGrasp", C(failed=1, evaluating=1), "normal", True, "MayNotBeCapable"),
    ("FailedToGrasp", C(failed=1, evaluating=2), "normal", False, "MayNotBeCapable"),
    ("FailedToGrasp", C(failed=2), "stubborn", True, "NeedsHelp"),
    ("FailedToGrasp", C(failed=2), "stubborn", False, "NoNeedHelp"),
    ("NoAttention", C(no_attention=1), "tired", True, "MayBeTired"),
    ("NoAttention", C(no_attention=1), "distracted", True, "NoFocus"),
    ("NoAttention", C(no_attention=2), "distracted", True, "NeedsToBeReminded"),
    ("Tired", C(tired=1, evaluating=3), "tired", True, "NeedsHelp"),
    ("Tired", C(tired=1, no_attention=2), "normal", True, "NeedsHelp"),
    ("Tired", C(tired=1, evaluating=1), "tired", True, "MayBeTired"),
    ("Tired", C(tired=1, evaluating=3), "tired", False, "MayBeTired"),
    ("Tired", C(tired=2), "tired", True, "NeedsHelp"),
    ("Tired", C(tired=2), "tired", False, "NoNeedHelp"),
    ("Recovery", C(), "tired", False, "NeedsHelp"),
    ("WarningTheRobot", C(), "normal", True, "WarningReceived"),
    ("RobotIsWarned", C(), "normal", True, "NoNeedHelp"),
])
def test_proactive_ground_truth_row_by_row(state, counters, type_name, trust, expected):
    assert proactive_truth(state, counters, PROFILES[type_name], trust) == expected


def test_the_type_specifics_of_the_ground_truth_are_data():
    assert PROFILES["normal"] == PROFILES["stubborn"] == TruthProfile()
    assert PROFILES["tired"] == TruthProfile(evaluating="MayBeTired", no_attention="MayBeTired")
    assert PROFILES["distracted"] == TruthProfile(long_evaluation="NoFocus")
    with pytest.raises(ValueError, match="unknown situation"):
        TruthProfile(evaluating="Sleepy")


@pytest.mark.parametrize("state, trust, expected", [
    ("TaskHuman", True, "TaskHuman"), ("Evaluating", True, "TaskHuman"), ("NoAttention", False, "TaskHuman"),
    ("FailedToGrasp", True, "HumanNeedsHelp"), ("FailedToGrasp", False, "TaskHuman"),
    ("Tired", True, "HumanNeedsHelp"), ("Tired", False, "TaskHuman"), ("Recovery", False, "HumanNeedsHelp"),
    ("WarningTheRobot", True, "WarningReceived"), ("RobotIsWarned", True, "TaskHuman"),
    ("GlobalSuccess", True, "GlobalSuccess"), ("GlobalFail", True, "GlobalFail"), ("TaskRobot", True, "TaskRobot"),
])
def test_reactive_ground_truth_row_by_row(state, trust, expected):
    assert reactive_truth(state, trust) == expected


def test_counters_reset_at_task_human_and_task_robot():
    c = Counters()
    for s in ("Evaluating", "Evaluating", "NoAttention", "FailedToGrasp", "Tired"):
        c.observe(s)
    assert (c.evaluating, c.no_attention, c.failed, c.tired) == (2, 1, 1, 1)
    c.observe("TaskRobot")
    assert (c.evaluating, c.no_attention, c.failed, c.tired) == (0, 0, 0, 0)


def _d(truth, estimate, reward=0.0, robot="proactive"):
    return DecisionRecord(0.0, "x", truth, estimate, robot, "o", "idle", reward)


def test_metric_formulas_on_a_hand_made_log():
    t1 = TaskLog(1, "normal", "success", "human", 10.0, 0,
                 [_d("TaskHuman", "TaskHuman"), _d("MayBeTired", "MayBeTired"), _d("NoFocus", "MayBeTired", 6.0)])
    t2 = TaskLog(2, "tired", "fail", "none", 32.4, 2,
                 [_d("NeedsHelp", "NeedsHelp"), _d("NoNeedHelp", "NeedsHelp", -3.0), _d("NeedsToBeReminded", "NoFocus"),
                  _d("GlobalFail", "GlobalFail", -3.0)])
    assert t1.reward == 6.0 and t2.reward == -6.0
    assert t1.accuracy(1) == 0.5 and t1.accuracy(2) is None
    assert t2.accuracy(2) == pytest.approx(2 / 3)  # NH judged NH ✓, NNH judged NH ✗, NTR judged no-help ✓
    s = scenario_metrics([t1, t2])
    assert (s["success_rate"], s["warnings_per_scenario"], s["mean_reward"]) == (0.5, 2, 0.0)
    assert s["mean_task_duration_s"] == pytest.approx(21.2)
    assert s["stage1_group_accuracy"] == 0.5 and s["stage2_help_judgement"] == pytest.approx(2 / 3)
    assert set(s) == set(METRICS)
    row = task_row(t2)
    assert list(row) == task_columns() and row["reward"] == "-6.00" and row["stage1_group_accuracy"] == ""
    assert row["stage2_help_judgement"] == "0.6667" and row["warnings"] == "2" and row["success"] == "0"
    assert (row["takeovers"], row["first_takeover_s"], row["takeover_refused"]) == (0, "", "")


def test_the_papers_rows_on_a_hand_made_log():
    """estimation_accuracy: per task, estimate == truth in the robot's own terms over all states,
    mean over tasks; help_accepted: take-overs not answered by a stop gesture."""
    def d(estimate, own):
        return DecisionRecord(0.0, "x", "unused", estimate, "proactive", "o", "idle", 0.0, "idle", own)
    t1 = TaskLog(1, "normal", "success", "human", 9.0, decisions=[d("TaskHuman", "TaskHuman"), d("NoFocus", "MayBeTired")],
                 takeovers=[(12.0, True, "Evaluating"), (20.0, False, "Evaluating")])
    t2 = TaskLog(2, "tired", "success", "robot", 20.0, decisions=[d("NeedsHelp", "NeedsHelp")] * 3,
                 takeovers=[(16.0, False, "Tired")])
    t3 = TaskLog(3, "normal", "success", "human", 7.0)  # no decision: not in the mean
    s = scenario_metrics([t1, t2, t3])
    assert s["estimation_accuracy"] == pytest.approx((0.5 + 1.0) / 2)
    assert s["help_accepted"] == pytest.approx(2 / 3)
    assert scenario_metrics([t3])["help_accepted"] is None
    row = task_row(t1)
    assert (row["takeovers"], row["first_takeover_s"], row["takeover_refused"]) == (2, "12.00", 1)
    assert row["estimation_accuracy"] == "0.5000"
    assert METRICS["help_accepted"].references["paper"] == {"proactive": 0.7137, "reactive": 0.4469}


def test_a_task_log_survives_its_json_form():
    import json
    t = TaskLog(3, "tired", "success", "robot", 20.5, 1, [_d("NeedsHelp", "NeedsHelp", 6.0)], {"Evaluating": 4.5})
    assert TaskLog.from_dict(json.loads(json.dumps(t.to_dict()))) == t


def test_reactive_robot_gets_a_stage2_figure():
    t = TaskLog(1, "tired", "success", "robot", 20.0, 0,
                [_d("NeedsHelp", "HumanNeedsHelp", robot="reactive"), _d("NoNeedHelp", "HumanNeedsHelp", robot="reactive"),
                 _d("MayBeTired", "TaskHuman", robot="reactive")])
    s = scenario_metrics([t])
    assert s["stage2_help_judgement"] == 0.5 and s["stage1_group_accuracy"] is None


def test_human_alone_has_no_reward():
    s = scenario_metrics([TaskLog(1, "normal", "success", "human", 9.0)], with_robot=False)
    assert s["mean_reward"] is None and s["stage1_group_accuracy"] is None and s["estimation_accuracy"] is None
