"""The proactive model derived from the world's timing, and the answers it learns
(cobot_drake.collab.timed_model)."""

import dataclasses

import numpy as np
import pytest

from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.messages import ArmStatus, Decision, ProductStatus, Recognized, TaskInfo
from cobot_drake.collab.observation import Observation
from cobot_drake.collab.robots import ProactiveRobot
from cobot_drake.collab.timing import load_timing
from cobot_drake.collab.processes import PlannerProcess, PlannerState
from cobot_drake.collab.prior import Prior
from cobot_drake.collab.timed_model import AnswerLearner, answer_probability, derive, load_timed_proactive_model
from cobot_drake.pomdp.planners import make_planner
from cobot_drake.scenario import ScenarioConfig

from ..conftest import edited_model

TIMING = load_timing()


def test_every_time_dependent_number_is_its_formula():
    d = derive(TIMING)
    drop = TIMING.t_max + TIMING.drop_after
    look = TIMING.human_duration("idle", False, "Evaluating")
    assert d.last_chance_s == pytest.approx(drop - TIMING.lift_after) == pytest.approx(28.4)
    assert d.middle_after_s == pytest.approx(TIMING.first_step_after + TIMING.human_duration("idle", False, "TaskHuman")
                                             + TIMING.grasp_success)
    assert d.late_after_s == pytest.approx(d.last_chance_s - look)
    assert dict(d.late_by_gesture)["walkAway"] == pytest.approx(d.last_chance_s - TIMING.walk_away)
    assert d.takeover_pace == pytest.approx(look / TIMING.release_after)
    # E[min(X, m)] / m for X log-normal of median m: between P(X > m) = 1/2 and 1
    assert 0.5 < d.late_hazard < 1.0 and d.early_hazard < d.middle_hazard < d.late_hazard
    fixed = derive(dataclasses.replace(TIMING, drawn=False))
    assert fixed.late_hazard == pytest.approx(1.0) and fixed.middle_hazard == 0.0  # a fixed step never outlasts
    assert set(d.reasons) >= {"last_chance_s", "middle_after_s", "late_after_s", "late_hazard", "takeover_pace"}


def test_changing_timing_yaml_changes_the_model(tmp_path):
    base, clock, _ = load_timed_proactive_model(TIMING)
    path = edited_model(tmp_path, "timing.yaml", "idle: {median: 6.4, iqr: [4.5, 8.5]",
                        "idle: {median: 8.0, iqr: [5.6, 10.6]")
    slower = load_timing(path)
    model, slow_clock, d = load_timed_proactive_model(slower)
    assert slow_clock.late_after_s == pytest.approx(28.4 - 8.0) and slow_clock.late_after_s < clock.late_after_s
    assert not np.allclose(model.T, base.T)
    late = model.state_index("TaskHuman@late")
    fell = model.T[model.action_index("idle"), late, model.state_index("GlobalFail")]
    assert fell > 0 and model.T[model.action_index("grasp"), late, model.state_index("GlobalFail")] == 0.0


def test_a_timing_that_cannot_be_derived_is_refused():
    """A drop before the arm can lift, or a task too short for her first look and one lift."""
    with pytest.raises(ConfigError, match=r"timing.yaml: field 'robot.lift_after'.*never lift.*value: 4.0"):
        derive(dataclasses.replace(TIMING, t_max=3.0, drop_after=0.5))
    with pytest.raises(ConfigError, match=r"field 'task.t_max'.*cannot end before the drop"):
        derive(dataclasses.replace(TIMING, t_max=5.0, drop_after=0.5))


def test_a_prior_of_no_weight_is_refused():
    with pytest.raises(ConfigError, match=r"field 'prior_weight'"):
        ScenarioConfig(prior_weight=0.0)
    with pytest.raises(ConfigError, match=r"prior_weight.*> 0"):
        Prior(0.0)


def test_the_learner_starts_from_the_design_and_follows_her_answers():
    model, _, _ = load_timed_proactive_model(TIMING)
    learner = AnswerLearner(model, Prior(2.0))
    key = ("grasp", "TaskHuman@late")
    designed = answer_probability(model, *key)
    assert learner.mean(key) == pytest.approx(designed) and learner.model() is model
    belief = np.eye(model.n_states)[model.state_index("TaskHuman@late")]
    for _ in range(6):
        learner.answer("grasp", belief, refused=False)
    assert learner.mean(key) == pytest.approx(2 * designed / 8)  # (w m + 0) / (w + 6)
    rebuilt = learner.model()
    assert answer_probability(rebuilt, *key) == pytest.approx(learner.mean(key))
    assert np.allclose(rebuilt.T.sum(axis=2), 1.0)
    assert learner.snapshot()[0][0] == "grasp:TaskHuman@late" and learner.snapshot()[0][2] == pytest.approx(6.0)


def _robot(learning=True):
    model, clock, d = load_timed_proactive_model(TIMING)
    rng = np.random.default_rng(0)
    planner_for = lambda m: make_planner("despot", m, rng, scenarios=50, trials=5)  # noqa: E731
    return ProactiveRobot(model, planner_for(model), clock=clock, learner=AnswerLearner(model) if learning else None,
                          planner_for=planner_for, plan_while_waiting=True, phase_from_clock=True,
                          last_chance_s=d.last_chance_s - 0.2)


def test_a_refused_take_over_is_learned_and_the_next_task_plans_on_it():
    robot = _robot()
    robot.observe(Observation("idle", True, "none"), 24.0)
    robot.decide()
    robot.executed("grasp")  # a take-over began
    before = robot.model
    robot.observe(Observation("warnRobot", True, "none"), 29.0)  # her stop gesture
    assert robot.learner.version == 1 and robot.learned
    robot.reset()  # the next task
    assert robot.model is not before and robot.planner.model is robot.model


@pytest.mark.parametrize("placed, count_unseen, answers", [(True, False, 1.0), (False, False, 0.0),
                                                           (False, True, 1.0)])
def test_an_unwarned_take_over_counts_as_accepted_only_where_she_let_it_run(placed, count_unseen, answers):
    """It placed the product: accepted. The task's end cut it short: never answered, not counted
    (unless the learner counts unseen answers as accepted, the design not chosen)."""
    robot = _robot()
    robot.learner.count_unseen = count_unseen
    robot.observe(Observation("idle", True, "none"), 24.0)
    robot.decide()
    robot.executed("grasp")
    robot.task_ended(robot_placed=placed)
    robot.reset()
    counted = [x for x in robot.learned if x[0].startswith("grasp:")]
    # one answer, spread over her believed situations (the snapshot rounds, and leaves out terminal states)
    assert sum(n for _, _, n in counted) == pytest.approx(answers, abs=0.01)
    assert not any(robot.learner.refused.values())


def test_the_arm_plans_while_the_model_would_idle():
    robot = _robot(learning=False)
    robot.observe(Observation("idle", True, "none"), 4.0)
    assert robot.decide() in ("graspPlanning", "point", "grasp", "cancel")


def test_a_long_step_that_skips_a_phase_leaves_the_belief_on_her():
    """Her first look ends in the early phase and her next step is seen only once the late phase
    has begun: the belief follows the clock's phase instead of collapsing onto the terminal states."""
    robot = _robot(learning=False)
    robot.observe(Observation("idle", True, "none"), 4.0)
    robot.observe(Observation("graspAttempt", True, "none"), 24.6)
    assert robot.estimate not in ("GlobalSuccess", "GlobalFail")
    assert robot.belief[[robot.model.state_index(s) for s in robot.model.states if s.endswith("@late")]].sum() > 0.99


def test_the_robot_decides_again_at_its_last_chance():
    robot = _robot(learning=False)
    s = PlannerState(robot)
    info = TaskInfo(index=1, start_s=0.0, running=True)
    rec = Recognized(task=1, step=2, gesture="idle", time_s=20.0)
    PlannerProcess.update(s, info, rec, ProductStatus(1, "belt"), ArmStatus(task=1), 20.0)
    assert [d.serial for d in s.decisions] == [1]
    arm = ArmStatus(task=1, step=2, executed="graspPlanning", serial=1)
    for t in np.arange(20.05, 28.3, 0.05):
        PlannerProcess.update(s, info, rec, ProductStatus(1, "belt"), arm, float(t))
    assert [d.serial for d in s.decisions] == [1, 2] and s.decisions[-1].step == 2
    assert s.decisions[-1].time_s == pytest.approx(robot.last_chance_s, abs=0.05)
    assert isinstance(s.decisions[-1], Decision)


class _AlwaysTakesOver:
    """A planner whose every decision is a take-over."""

    def __init__(self, model):
        self.model = model

    def plan(self, belief):
        from cobot_drake.pomdp.planning import PlanResult
        grasp = self.model.action_index("grasp")
        return PlanResult(grasp, (grasp,), None)


@pytest.mark.parametrize("late_takeovers", ["off", "on"])
def test_no_take_over_begins_after_the_last_chance(late_takeovers):
    """A take-over begun after the last decision at which it lands is not started (the robot
    waits, its arm planning); one under way goes on; with --late-takeovers on (the design not
    chosen) it is started all the same. The deadline is the cell's: last chance less four ticks."""
    from cobot_drake.cell import make_cell
    cfg = ScenarioConfig(robot="proactive", late_takeovers=late_takeovers, learning="off")
    robot = make_cell(cfg).robot
    deadline = derive(TIMING).last_chance_s - 4 * cfg.period_s
    assert robot.last_chance_s == pytest.approx(deadline)
    assert robot.takeover_deadline_s == (pytest.approx(deadline) if late_takeovers == "off" else None)
    robot.planner = _AlwaysTakesOver(robot.model)
    robot.observe(Observation("idle", True, "none"), 4.0)
    robot.observe(Observation("idle", True, "none"), deadline)
    assert robot.decide() == "grasp"  # at the deadline it still lands
    robot.executed("graspPlanning")
    robot.observe(Observation("lookAround", True, "none"), deadline + 0.05)
    assert robot.decide() == ("graspPlanning" if late_takeovers == "off" else "grasp")
    robot.executed("grasp")  # one begun in time goes on
    robot.observe_again(deadline + 1.0)
    assert robot.decide() == "grasp"
    robot.reset()  # a new task: the clock starts again
    robot.observe(Observation("idle", True, "none"), 4.0)
    assert robot.decide() == "grasp"


def test_pace_scales_her_steps_and_the_robot_derived_from_them():
    slow = TIMING.scaled(1.4)
    assert slow.idle == pytest.approx(1.4 * TIMING.idle) and slow.t_max == TIMING.t_max
    assert slow.release_after == TIMING.release_after and slow.perception_delay == TIMING.perception_delay
    assert derive(slow).late_after_s == pytest.approx(28.4 - 1.4 * 6.4)


def test_thompson_sampling_draws_each_tasks_answer_rows_from_the_posterior():
    """With a generator the learner draws every answer row from its Beta posterior at each model()
    (each task); the draws centre on the posterior mean and narrow as her answers come in."""
    model, _, _ = load_timed_proactive_model(load_timing())
    learner = AnswerLearner(model, Prior(2.0), rng=np.random.default_rng(4))
    key = ("grasp", next(s for s in model.states if s.startswith("TaskHuman") and s.endswith("late")))
    first, second = learner.model(), learner.model()
    assert answer_probability(first, *key) != answer_probability(second, *key)  # a fresh draw each task
    belief = np.zeros(model.n_states)
    belief[model.state_index(key[1])] = 1.0
    for k in range(200):
        learner.answer("grasp", belief, refused=k % 4 == 0)  # she refuses one in four
    draws = [learner.draw(key) for _ in range(400)]
    assert abs(np.mean(draws) - learner.mean(key)) < 0.01 and np.std(draws) < 0.04
    assert abs(learner.mean(key) - 0.25) < 0.01
