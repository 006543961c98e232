import copy

import numpy as np
import pytest

from cobot_drake.cell import make_cell, scenario_runner
from cobot_drake.collab.episode import ScenarioRunner
from cobot_drake.collab.metrics import scenario_metrics
from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.observation import (CONTEXT_OBSERVATIONS, OBSERVATIONS, PHASES, Observation, TaskClock,
                                            context_code, decode, encode, reference_code)
from cobot_drake.collab.robot_models import (PROACTIVE_STATES, load_proactive_clock, load_proactive_model,
                                             load_reactive_model, reactive_help_timeout, situation)
from cobot_drake.collab.arm_schedule import ArmSchedule
from cobot_drake.collab.robots import ProactiveRobot, ReactiveRobot
from cobot_drake.collab.timing import Timing, load_timing
from cobot_drake.pomdp import DESPOT, DESPOTConfig, read_pomdpx, solve, value_iteration
from cobot_drake.pomdp.problems import tiger

from cobot_drake.scenario import PlannerConfig, ScenarioConfig

from ..conftest import edited_model, reference_file

# the fully observed design, per phase: the deadline turns waiting into a take-over
DESIGN = {"TaskHuman": "idle", "NoFocus": "point", "NeedsToBeReminded": "point", "NeedsHelp": "grasp",
          "NoNeedHelp": "idle", "WarningReceived": "cancel", "TaskRobot": "grasp"}
PASSIVE = ("idle", "graspPlanning")  # they leave the human as she is, so they tie


def test_observation_code_round_trip():
    assert len(OBSERVATIONS) == 30
    for i in range(30):
        o = decode(i)
        assert o.index == i and OBSERVATIONS[i] == o.name
    assert OBSERVATIONS[encode("warnRobot", True, "none")] == "warnRobot|present|none"


def test_our_proactive_model_has_the_design_policy_with_terminal_states():
    m = load_proactive_model()
    assert m.terminal.sum() == 2 and m.n_observations == 180 and m.n_states == 9 * 3 + 2
    assert m.states[0] == "TaskHuman@early" and m.initial_belief[0] == 1.0
    policy = dict(zip(m.states, (m.actions[a] for a in value_iteration(m).policy)))
    for s, action in DESIGN.items():
        for phase in PHASES:
            assert policy[f"{s}@{phase}"] == action, (s, phase)
    for s in ("MayNotBeCapable", "MayBeTired"):  # stage 1: wait (or plan) while there is time
        assert policy[f"{s}@early"] in PASSIVE and policy[f"{s}@middle"] in PASSIVE
    assert policy["MayBeTired@late"] == "grasp"  # late, a tired human is helped
    b = solve(m, time_limit=30, target_gap=0.05)
    assert b.gap <= 0.05 * abs(b.lower_bound)


def test_the_product_falls_only_in_the_late_phase_and_the_phase_is_observed():
    m = load_proactive_model()
    gf = m.state_index("GlobalFail")
    late_obs = np.array([name.endswith("|late") for name in m.observations])
    for i, s in enumerate(m.states):
        if s.endswith("@early") or s.endswith("@middle"):
            assert np.all(m.T[:, i, gf] == 0.0), s
            assert np.all(m.O[:, i, late_obs] == 0.0), s
        if s.endswith("@late"):
            assert np.allclose(m.O[:, i, ~late_obs], 0.0), s
            assert all(m.T[:, i, m.state_index(t)].sum() == 0 for t in m.states if t.endswith("@early"))
    assert m.T[m.action_index("idle"), m.state_index("NeedsHelp@late"), gf] == pytest.approx(0.35)
    # a phase ends with its advance probability, e.g. NeedsHelp stays NeedsHelp 0.6, early → middle 0.5
    assert m.T[m.action_index("idle"), m.state_index("NeedsHelp@early"), m.state_index("NeedsHelp@middle")] == \
        pytest.approx(0.6 / 0.65 * 0.5)
    assert [situation(s) for s in ("NeedsHelp@late", "GlobalFail")] == ["NeedsHelp", "GlobalFail"]


def test_proactive_clock_follows_t_max(tmp_path):
    assert load_proactive_clock(30.0) == TaskClock(8.0, 18.0)
    assert load_proactive_clock(45.0).phase(20.0) == "middle" and TaskClock().phase(7.9) == "early"
    assert load_proactive_clock(15.0) == TaskClock(3.0, 3.0) and load_proactive_clock(10.0).phase(0.0) == "late"
    with pytest.raises(ConfigError, match=r"'clock.late_before_t_max_s': expected \[number, \"reason\"\] \(value: 12.0\)"):
        load_proactive_clock(30.0, edited_model(tmp_path, "proactive_robot.yaml", "late_before_t_max_s: [12.0, ", "late_before_t_max_s: 12.0 #"))


def test_proactive_robot_codes_its_context_and_reports_situations():
    m = load_proactive_model()
    robot = ProactiveRobot(m, DESPOT(m, np.random.default_rng(0), DESPOTConfig(scenarios=50, budget_s=None,
                                                                             max_trials=5)))
    assert robot.observe(Observation("idle", True), 1.0) == "TaskHuman"
    assert robot.belief[m.state_index("TaskHuman@early")] == 1.0  # the first observation is of the initial state
    assert set(robot.situations) == set(PROACTIVE_STATES) and robot.situation_belief.sum() == pytest.approx(1.0)
    robot.observe(Observation("graspAttempt", True), 4.0)
    code = robot.code(Observation("idle", True), 9.3)
    assert m.observations[code] == "idle|present|none|justFailed|middle"
    assert m.observations[robot.code(Observation("idle", True, "success"), 19.0)] == "idle|present|success|noFailure|late"
    assert robot.observe(Observation("idle", True), 9.3) == "MayNotBeCapable"  # a lift that failed
    assert robot.reward("point", "TaskHuman") == -1.0 and robot.reward("idle", "GlobalSuccess") == 6.0
    with pytest.raises(ValueError, match="unknown situation"):
        robot.reward("idle", "TaskHuman@early")
    with pytest.raises(ValueError, match="context observations; pass observation_code"):
        ProactiveRobot(tiger(), None)
    assert context_code(Observation("idle", True), True, "late") == CONTEXT_OBSERVATIONS.index(
        "idle|present|none|justFailed|late")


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
        wr = m.state_index("WarningReceived@middle" if m is p else "WarningReceived")
        assert m.R[m.action_index("grasp"), 0, wr] == -3.0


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
    cell = make_cell(ScenarioConfig(robot="proactive", tasks=5, seed=9))
    cell.robot = ProactiveRobot(m, DESPOT(m, np.random.default_rng(0), DESPOTConfig(scenarios=100, budget_s=None,
                                                                                  max_trials=10)),
                                observation_code=reference_code)
    logs = ScenarioRunner(cell).run()
    assert all(t.outcome in ("success", "fail") for t in logs)
    assert {d.action for t in logs for d in t.decisions} <= set(m.actions)
    assert reference_code(Observation("warnRobot", True)) == 6 and reference_code(Observation("idle", True, "success")) == 10


def _runner(kind, seed, tasks, trials=15):
    planner = PlannerConfig("despot", (("scenarios", 100), ("trials", trials)))
    return scenario_runner(ScenarioConfig(robot=kind, tasks=tasks, seed=seed, planner=planner))


@pytest.mark.parametrize("kind", ["none", "reactive", "proactive"])
def test_scenario_runs_and_is_reproducible(kind):
    a = _runner(kind, 3, 8).run()
    b = _runner(kind, 3, 8).run()
    assert [t.to_dict() for t in a] == [t.to_dict() for t in b]
    tm = load_timing()
    for t in a:
        # a product the arm lifted before the drop is released at most release_after - lift_after later
        latest = tm.t_max + tm.drop_after + (tm.release_after - tm.lift_after if t.who == "robot" else 0.0)
        assert t.outcome in ("success", "fail") and 0 < t.duration_s <= latest + 0.05 + 1e-9
        if t.outcome == "fail":
            assert abs(t.duration_s - (tm.t_max + tm.drop_after)) <= 0.05 + 1e-9  # within one tick
        if kind == "none":
            assert t.who in ("human", "none") and not t.decisions
        else:
            assert t.decisions and all(d.robot == kind for d in t.decisions)
    s = scenario_metrics(a, kind != "none")
    assert 0.0 <= s["success_rate"] <= 1.0


@pytest.mark.slow
def test_robots_help_over_a_long_scenario():
    """Over 3 × 40 tasks both robots raise the success rate above the human alone (paper Fig. 7b),
    and the reactive robot draws more warnings than the proactive one (Table 1)."""
    rates, warnings = {}, {}
    for kind in ("none", "reactive", "proactive"):
        logs = [t for seed in range(3) for t in _runner(kind, seed, 40, 10).run()]
        rates[kind] = scenario_metrics(logs, kind != "none")["success_rate"]
        warnings[kind] = sum(t.warnings for t in logs)
    assert rates["reactive"] > rates["none"] and rates["proactive"] > rates["none"]
    assert warnings["reactive"] > warnings["proactive"]


@pytest.mark.parametrize("kind", ["proactive", "reactive"])
def test_both_robots_are_robots(kind):
    """The cell's seam: each robot the cell makes has every member of the Robot protocol."""
    from cobot_drake.collab.robots import Robot
    robot = make_cell(ScenarioConfig(robot=kind, tasks=1, seed=0)).robot
    assert isinstance(robot, Robot) and robot.kind == kind
    robot.reset()
    assert robot.observe_again(1.0) in robot.situations


def test_the_human_alone_runs_the_null_robot_which_never_decides():
    """The third robot of the seam: the cell gives the human-alone condition the null robot and no
    recognizer, so nothing observes her, nothing is decided, and the arm stays home."""
    from cobot_drake.collab.robots import NullRobot, Robot
    cell = make_cell(ScenarioConfig(robot="none", tasks=3, seed=4))
    assert isinstance(cell.robot, NullRobot) and isinstance(cell.robot, Robot) and cell.recognizer is None
    assert cell.robot.fork() is cell.robot and cell.robot.situation_belief.shape == (0,)
    with pytest.raises(RuntimeError, match="no recognizer"):
        cell.robot.observe(None, 1.0)
    logs = ScenarioRunner(cell).run()
    assert len(logs) == 3 and all(not t.decisions and not t.takeovers for t in logs)


@pytest.mark.parametrize("kind", ["proactive", "reactive"])
def test_a_robots_fork_shares_nothing_a_run_changes(kind):
    """A fresh Context's robot is a fork: running it leaves the robot it came from as it was (its
    belief, its planner's random generator, what it learned), and a second fork runs the same."""
    cell = make_cell(ScenarioConfig(robot=kind, tasks=4, seed=6))
    robot = cell.robot
    before = copy.deepcopy(getattr(robot, "learner", None).refused) if kind == "proactive" else None
    runs = []
    for _ in range(2):
        twin = copy.copy(cell)
        twin.robot = robot.fork()
        twin.human = cell.human.fork()
        twin.rng_har = copy.deepcopy(cell.rng_har)
        runs.append(ScenarioRunner(twin).run())
    assert runs[0] == runs[1]
    if kind == "proactive":
        assert robot.learner.refused == before and robot.learner.version == 0
        assert runs[0] == ScenarioRunner(cell).run()  # the original, run last, gives the same too


def test_the_proactive_robot_takes_its_belief_updater_from_the_scenario():
    """The updater is injected: a scenario's ``belief: particles`` gives the robot the particle
    filter (drawing from its own stream), whose run ends every task like the exact filter's, and
    any BeliefUpdater can be given to the robot directly."""
    from cobot_drake.pomdp import ExactUpdater, ParticleUpdater
    exact = make_cell(ScenarioConfig(robot="proactive", tasks=3, seed=8))
    particles = make_cell(ScenarioConfig(robot="proactive", tasks=3, seed=8, belief="particles", particles=500))
    assert isinstance(exact.robot.updater, ExactUpdater) and isinstance(particles.robot.updater, ParticleUpdater)
    assert particles.robot.updater.n == 500
    logs = ScenarioRunner(particles).run()
    assert len(logs) == 3 and all(t.decisions for t in logs)

    class Counting(ExactUpdater):
        calls = 0

        def update(self, *args, **kw):
            Counting.calls += 1
            return super().update(*args, **kw)
    m = exact.robot.model
    robot = ProactiveRobot(m, DESPOT(m, np.random.default_rng(0), DESPOTConfig(scenarios=20, budget_s=None,
                                                                               max_trials=3)), updater=Counting())
    robot.observe(Observation("idle", True, "none"), 2.0)
    robot.observe(Observation("graspAttempt", True, "none"), 6.0)
    assert Counting.calls == 2
