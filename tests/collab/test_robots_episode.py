import numpy as np
import pytest

from cobot_drake.collab.episode import ScenarioRunner
from cobot_drake.collab.har import ActivityRecognizer
from cobot_drake.collab.human import Human
from cobot_drake.collab.metrics import summarize
from cobot_drake.collab.observation import OBSERVATIONS, Observation, decode, encode, reference_code
from cobot_drake.collab.robot_models import load_proactive_model, load_reactive_model, reactive_help_timeout
from cobot_drake.collab.robots import ArmSchedule, ProactiveRobot, ReactiveRobot, Timing, load_timing
from cobot_drake.pomdp import DESPOT, DESPOTConfig, read_pomdpx, solve, value_iteration

from ..conftest import reference_file

DESIGN = {"TaskHuman": "idle", "MayNotBeCapable": "graspPlanning", "MayBeTired": "graspPlanning",
          "NoFocus": "graspPlanning", "NeedsToBeReminded": "point", "NeedsHelp": "grasp", "NoNeedHelp": "idle",
          "WarningReceived": "cancel", "GlobalSuccess": "idle", "GlobalFail": "idle", "TaskRobot": "grasp"}


def test_observation_code_round_trip():
    assert len(OBSERVATIONS) == 30
    for i in range(30):
        o = decode(i)
        assert o.index == i and OBSERVATIONS[i] == o.name
    assert OBSERVATIONS[encode("warnRobot", True, "none")] == "warnRobot|present|none"


def test_our_proactive_model_has_the_design_policy_with_terminal_states():
    m = load_proactive_model()
    assert m.terminal.sum() == 2 and m.n_observations == 30
    sol = value_iteration(m)
    assert {s: m.actions[a] for s, a in zip(m.states, sol.policy)} == DESIGN
    b = solve(m, time_limit=30, target_gap=0.05)
    assert b.gap <= 0.05 * abs(b.lower_bound)


def test_reactive_model_policy():
    m = load_reactive_model()
    pol = {s: m.actions[a] for s, a in zip(m.states, value_iteration(m).policy)}
    assert pol["HumanNeedsHelp"] == "grasp" and pol["WarningReceived"] == "cancel" and pol["TaskHuman"] == "idle"
    assert reactive_help_timeout() == 15.0


def test_shared_rewards():
    p, r = load_proactive_model(), load_reactive_model()
    for m in (p, r):
        gs = m.state_index("GlobalSuccess")
        assert m.R[m.action_index("idle"), 0, gs] == 6.0 and m.R[m.action_index("cancel"), 0, gs] == 3.0
        assert m.R[m.action_index("grasp"), 0, m.state_index("WarningReceived")] == -3.0


@pytest.mark.parametrize("obs, t, expected", [
    (Observation("idle", True, "success"), 3.0, "GlobalSuccess"),
    (Observation("idle", True, "fail"), 3.0, "GlobalFail"),
    (Observation("warnRobot", True), 3.0, "WarningReceived"),
    (Observation("idle", True), 15.0, "HumanNeedsHelp"),  # (i) timeout
    (Observation("walkAway", False), 3.0, "HumanNeedsHelp"),  # (ii) not detected
    (Observation("idle", True), 3.0, "TaskHuman"),
])
def test_reactive_rules(obs, t, expected):
    r = ReactiveRobot(load_reactive_model())
    assert r.observe(obs, t) == expected


def test_reactive_rule_failed_attempt():
    r = ReactiveRobot(load_reactive_model())
    assert r.observe(Observation("graspAttempt", True), 4.0) == "TaskHuman"
    assert r.observe(Observation("idle", True), 9.0) == "HumanNeedsHelp"  # (iii) attempt seen, no success


def test_arm_schedule_durations():
    arm = ArmSchedule(Timing())
    assert arm.start("grasp", 10.0) == "grasp" and arm.release_time == pytest.approx(10.0 + 3.0 + 7.6)
    assert arm.start("idle", 12.0) == "grasp"  # a started grasp continues
    assert arm.start("idle", 13.0, warned=True) == "cancel" and arm.release_time is None
    arm.reset()
    arm.start("graspPlanning", 0.0)
    arm.start("grasp", 5.0)
    assert arm.release_time == pytest.approx(5.0 + 7.6)  # planning skipped when already planned
    assert load_timing().t_max == 30.0


def test_reference_proactive_model_runs_a_scenario():
    m = read_pomdpx(reference_file("proactive_robot_pomdp.pomdpx"), ["GlobalSuccess", "GlobalFail"])
    robot = ProactiveRobot(m, DESPOT(m, np.random.default_rng(0), DESPOTConfig(scenarios=100, budget_s=None,
                                                                             max_trials=10)),
                           observation_code=reference_code)
    ss = np.random.SeedSequence(9).spawn(2)
    runner = ScenarioRunner(Human.create(np.random.default_rng(ss[0])), ActivityRecognizer(), load_timing(),
                            np.random.default_rng(ss[1]), robot)
    logs = runner.run(5)
    assert all(t.outcome in ("success", "fail") for t in logs)
    assert {d.action for t in logs for d in t.decisions} <= set(m.actions)
    assert reference_code(Observation("warnRobot", True)) == 6 and reference_code(Observation("idle", True, "success")) == 10


def _runner(kind, seed, tasks_planner_trials=15):
    ss = np.random.SeedSequence(seed).spawn(3)
    human = Human.create(np.random.default_rng(ss[0]))
    if kind == "none":
        robot = None
    elif kind == "reactive":
        robot = ReactiveRobot(load_reactive_model(), reactive_help_timeout())
    else:
        m = load_proactive_model()
        robot = ProactiveRobot(m, DESPOT(m, np.random.default_rng(ss[2]),
                                         DESPOTConfig(scenarios=100, budget_s=None, max_trials=tasks_planner_trials)))
    return ScenarioRunner(human, ActivityRecognizer(), load_timing(), np.random.default_rng(ss[1]), robot)


@pytest.mark.parametrize("kind", ["none", "reactive", "proactive"])
def test_scenario_runs_and_is_reproducible(kind):
    a = _runner(kind, 3).run(8)
    b = _runner(kind, 3).run(8)
    assert [(t.outcome, t.who, t.duration_s, t.reward, t.warnings) for t in a] == \
           [(t.outcome, t.who, t.duration_s, t.reward, t.warnings) for t in b]
    tm = load_timing()
    for t in a:
        assert t.outcome in ("success", "fail") and 0 < t.duration_s <= tm.t_max + tm.drop_after + 1e-9
        if t.outcome == "fail":
            assert t.duration_s == pytest.approx(tm.t_max + tm.drop_after)
        if kind == "none":
            assert t.who in ("human", "none") and not t.decisions
        else:
            assert t.decisions and all(d.robot == kind for d in t.decisions)
    s = summarize(a, kind != "none")
    assert 0.0 <= s.success_rate <= 1.0


def test_robots_help_over_a_long_scenario():
    """Over 3 × 40 tasks both robots raise the success rate above the human alone (paper Fig. 7b),
    and the reactive robot draws more warnings than the proactive one (Table 1)."""
    rates, warnings = {}, {}
    for kind in ("none", "reactive", "proactive"):
        logs = [t for seed in range(3) for t in _runner(kind, seed, 10).run(40)]
        rates[kind] = summarize(logs, kind != "none").success_rate
        warnings[kind] = sum(t.warnings for t in logs)
    assert rates["reactive"] > rates["none"] and rates["proactive"] > rates["none"]
    assert warnings["reactive"] > warnings["proactive"]
