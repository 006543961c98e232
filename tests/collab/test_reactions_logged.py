"""The human of the authors' logs (models/reactions_logged.yaml), rule by rule on hand-made
situations, and the --reactions plumbing."""

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.config import Z75
from cobot_drake.collab.human import Human
from cobot_drake.collab.human_types import Counters
from cobot_drake.collab.human_types import default_human_types
from cobot_drake.collab.reactions import load_reactions, reaction_models, reactions_file
from cobot_drake.collab.schedule import load_schedule
from cobot_drake.collab.timing import load_timing
from cobot_drake.collab.processes import HumanProcess, HumanState
from cobot_drake.collab.har import Person
from cobot_drake.scenario import ScenarioConfig, load_scenario
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[2]
LOGGED = load_reactions(reactions_file("logged"))
TYPES, SCHEDULE = default_human_types(), load_schedule()


def _human(seed=0, state="Evaluating"):
    h = Human(TYPES, LOGGED, SCHEDULE, np.random.default_rng(seed))
    h.start_task(5)
    h.state = state
    return h


def test_the_registry_lists_the_files_and_names_the_unknown():
    assert reaction_models() == ("logged", "paper")
    with pytest.raises(ConfigError, match="available: logged, paper"):
        reactions_file("grumpy")


@pytest.mark.parametrize("t, expected", [(12.0, 0.92), (15.0, 0.57), (22.0, 0.35), (27.5, 0.13), (31.0, 0.27)])
def test_a_take_over_is_refused_less_the_later_it_comes(t, expected):
    assert LOGGED.warn_probability("Evaluating", True, t) == pytest.approx(0.9 * expected)
    assert LOGGED.warn_probability("FailedToGrasp", True, t) == pytest.approx(expected)


def test_her_state_scales_the_refusal():
    assert LOGGED.warn_probability("Tired", True, 12.0) == 0.0  # tired: she lets the robot help
    assert LOGGED.warn_probability("NoAttention", True, 12.0) == pytest.approx(0.4 * 0.92)
    assert LOGGED.approval_probability("TaskRobot", "idle", Counters(), True, 12.0) == 1.0


def test_trust_has_no_effect_in_the_logs():
    assert LOGGED.warn_probability("Evaluating", False, 16.0) == LOGGED.warn_probability("Evaluating", True, 16.0)
    assert LOGGED.trust_probability == 1.0


def _refused(seed):
    h = _human(seed)
    return h if h.step("idle", "grasp", takeover_s=12.0, takeover_at=112.0).reaction == "refused" else None


def test_her_gesture_delay_lead_in_and_giving_up_follow_the_logs():
    """Over many refusals: the gesture's delay has the logged median and quartiles (5.0 s [4.3-5.5]),
    a row of idling comes first in about 10 of 47, and she gives up with the reaction model's probability (0.6)."""
    refused = [h for seed in range(3000) if (h := _refused(seed)) is not None]
    delays = np.array([h.warn_from_s - 112.0 for h in refused])
    assert len(refused) > 1000
    sigma = LOGGED.warning_delay_sigma
    assert sigma == pytest.approx(np.log(5.5 / 4.3) / (2 * Z75))  # the log-normal fitted to the logged quartiles
    assert np.percentile(delays, [25, 50, 75]) == pytest.approx(5.0 * np.exp(np.array([-Z75, 0, Z75]) * sigma), abs=0.1)
    assert np.mean([h.lead_in for h in refused]) == pytest.approx(10 / 47, abs=0.03)
    for h in refused[:400]:
        h.state = "WarningTheRobot"
        h.step("warnRobot", None)
    assert np.mean([h.gave_up for h in refused[:400]]) == pytest.approx(LOGGED.gives_up_after_warning, abs=0.05)


def test_refused_then_a_stop_gesture_then_no_further_attempt():
    h = next(h for seed in range(50) if (h := _refused(seed)) is not None)
    # her gesture's delay is drawn around the logged 5.0 s [4.3-5.5]
    assert h.state == "WarningTheRobot" and 112.0 + 3.0 < h.warn_from_s < 112.0 + 8.0
    assert h.choose_action() == "warnRobot"
    h.step("warnRobot", None)
    h.gave_up = True  # (she gives up with the probability of the reaction model)
    assert all(h.choose_action() == "idle" for _ in range(20))  # she waits; the task is the robot's


def test_accepted_she_goes_on_without_lifting_or_warning():
    """As logged: she never enters TaskRobot, and makes no further attempt or stop gesture."""
    h = next(h for seed in range(50) if (h := _human(seed)).step("idle", "grasp", takeover_s=27.0).reaction == "accepted")
    assert h.yielded and h.state in ("Evaluating", "NoAttention", "Tired")
    actions = {h.choose_action() for _ in range(300)}
    assert "graspAttempt" not in actions and "warnRobot" not in actions and "idle" in actions
    assert h.step("idle", "grasp", takeover_s=28.0).reaction is None  # she already left it to the robot


def test_a_tired_worker_who_let_the_robot_take_over_still_walks_away():
    walked = 0
    for seed in range(200):
        h = Human(TYPES, LOGGED, SCHEDULE, np.random.default_rng(seed))
        h.start_task(35, "tired")
        h.state = "Tired"
        if h.step("idle", "grasp", takeover_s=26.0).reaction == "accepted" and h.state == "Tired":
            walked += h.choose_action() == "walkAway"
    assert walked > 20


def test_a_cancel_hands_the_product_back():
    h = next(h for seed in range(50) if (h := _human(seed)).step("idle", "grasp", takeover_s=27.0).reaction == "accepted")
    h.state = "Evaluating"
    h.step("idle", "cancel")
    assert not h.yielded and "graspAttempt" in {h.choose_action() for _ in range(200)}


def test_the_papers_reading_hands_the_task_to_the_robot():
    paper = Human(TYPES, load_reactions(), SCHEDULE, np.random.default_rng(0))
    paper.start_task(5)
    paper.state = "Tired"
    assert paper.step("idle", "grasp").next_state == "TaskRobot" and paper.choose_action() == "idle"


def test_she_answers_a_re_grasp_while_warned():
    h = _human(state="RobotIsWarned")
    assert h.step("idle", "grasp", takeover_s=16.0).reaction in ("accepted", "refused")
    reactions, types, schedule = load_reactions(), default_human_types(), load_schedule()
    answers = Counter()
    for seed in range(200):  # the paper's rules: warned, she does not need help, and says so
        paper = Human(types, reactions, schedule, np.random.default_rng(seed))
        paper.start_task(5)
        paper.state = "RobotIsWarned"
        answers[paper.step("idle", "grasp").reaction] += 1
    assert set(answers) == {"accepted", "refused"}
    trust = reactions.trust_probability
    p_accept = (1 - reactions.warn_when_not_needed) * (trust + reactions.distrust_approval_scale * (1 - trust))
    assert abs(answers["accepted"] / 200 - p_accept) < 0.05


def test_pointing_brings_her_back_from_no_attention():
    h = _human(state="NoAttention")
    assert h.step("lookAround", "point").next_state == "Evaluating"


def test_the_stop_gesture_starts_five_seconds_after_the_take_over():
    """The process makes her watch the arm until warning_delay_s after the take-over began."""
    timing = load_timing()
    proc = HumanProcess(timing, Person())
    s = HumanState(_human(state="Evaluating"))
    s.task = 5
    h = s.human
    h.state, h.warn_from_s = "WarningTheRobot", 20.0
    proc._begin(s, 17.0, 3)
    assert (s.step.action, s.step.duration_s) == ("idle", pytest.approx(3.0))  # watching until 20 s
    h.step("idle", None)
    assert h.state == "WarningTheRobot"
    proc._begin(s, 20.0, 4)
    assert s.step.action == "warnRobot" and 0.3 * timing.warn < s.step.duration_s < 3 * timing.warn  # drawn


@pytest.mark.slow
def test_the_reactions_plumbing(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("robot: reactive\nreactions: logged\n")
    assert load_scenario(f).reactions == "logged"
    f.write_text("robot: reactive\nreactions: grumpy\n")
    with pytest.raises(ConfigError, match="available: logged, paper") as exc:
        load_scenario(f)
    assert exc.value.file == str(f) and exc.value.field == "reactions"
    for argv in (["--robot", "none", "--tasks", "1"], ["experiment", "--scenarios", "1", "--tasks", "1"],
                 ["ablation", "--scenarios", "1"], ["calibrate", "--scenarios", "1"]):
        proc = run_cli([*argv, "--reactions", "grumpy", "--out", tmp_path / "o"])
        assert proc.returncode == 2 and "'grumpy'" in proc.stderr and "available: logged, paper" in proc.stderr, argv
        assert "Traceback" not in proc.stderr
    proc = run_cli(["--robot", "reactive", "--tasks", "2", "--reactions", "logged", "--out", tmp_path / "ok"])
    assert proc.returncode == 0, proc.stderr
    assert ScenarioConfig(reactions="logged").reactions == "logged"
