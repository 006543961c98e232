"""The order of events at the end of her step, the perception delay and her drawn step lengths
(cobot_drake.collab.task): rules of the world, the same for every robot."""

import dataclasses

import numpy as np
import pytest

from cobot_drake.collab.har import GestureClassifier, Person
from cobot_drake.collab.human import Human
from cobot_drake.collab.human_types import default_human_types
from cobot_drake.collab.reactions import load_reactions, reactions_file
from cobot_drake.collab.schedule import load_schedule
from cobot_drake.collab.messages import ArmStatus, BodyView, HumanStep, TaskInfo
from cobot_drake.collab.timing import load_timing
from cobot_drake.collab.processes import HumanProcess, HumanState, RecognizerProcess, RecognizerState

TYPES = default_human_types()
INFO = TaskInfo(index=5, start_s=100.0, running=True)


def _grasping(landing: float, seed: int = 0):
    """Her process and state 4.8 s into task 5's second step, a lift that succeeds by itself."""
    schedule = dataclasses.replace(load_schedule(), landing_while_arm_reaches=landing)
    h = Human(TYPES, load_reactions(reactions_file("logged")), schedule, np.random.default_rng(seed))
    proc = HumanProcess(dataclasses.replace(load_timing(), drawn=False), Person())
    s = HumanState(h)
    proc.update(s, INFO, ArmStatus(), 100.0)  # the task begins
    h.state = "Evaluating"
    s.step = HumanStep(task=5, step=2, action="graspAttempt", start_s=104.1, duration_s=4.8, state="Evaluating")
    s.grasp_ok = True
    return proc, s


def _takeover(holds: bool) -> ArmStatus:
    """A take-over decided 2.7 s into her lift (the perception delay): planning, not yet lifting."""
    return ArmStatus(task=5, step=2, executed="grasp", grasping=True, holds=holds, action_start_s=106.8)


def test_an_in_flight_grasp_lands_after_a_take_over():
    proc, s = _grasping(landing=1.0)
    proc.update(s, INFO, _takeover(holds=False), 108.9)
    last = s.resolved[-1]
    assert last.action == "graspAttempt" and last.placed_s == 108.9 and last.robot_action == "grasp"
    assert last.reaction is None and last.next_truth == "GlobalSuccess"  # she did not have to answer


def test_an_in_flight_grasp_spoiled_by_the_arm_is_answered_from_failed_to_grasp():
    proc, s = _grasping(landing=0.0)
    proc.update(s, INFO, _takeover(holds=False), 108.9)
    reaction = s.held[2] if s.held is not None else s.resolved[-1].reaction
    h = s.human  # refused: her stop gesture; accepted: she goes on from her failed lift, without lifting again
    assert reaction in ("accepted", "refused") and (h.state == "WarningTheRobot" if reaction == "refused" else h.yielded)
    assert not any(step.placed_s for step in s.resolved)


def test_a_lift_cannot_land_once_the_arm_holds_the_product():
    proc, s = _grasping(landing=1.0)
    proc.update(s, INFO, _takeover(holds=True), 108.9)
    assert not any(step.placed_s for step in s.resolved)
    assert s.human.state in ("TaskRobot", "WarningTheRobot")


def test_a_refusal_prolongs_her_step_until_her_stop_gesture():
    """She refuses at her step's end (108.9 s); her gesture starts at the drawn delay after the
    take-over (106.8 s), so the step she was in lasts until then, and then the gesture begins."""
    for seed in range(200):
        proc, s = _grasping(landing=0.0, seed=seed)
        proc.update(s, INFO, _takeover(holds=False), 108.9)
        h = s.human
        if s.held is not None and not h.lead_in:
            break
    else:
        pytest.fail("no refusal without a lead-in in 200 seeds")
    assert s.held[2] == "refused" and s.step.start_s + s.step.duration_s == pytest.approx(h.warn_from_s)
    assert h.warn_from_s > 108.9
    t = 108.9
    while s.held is not None:
        t = round(t + 0.05, 2)
        proc.update(s, INFO, _takeover(holds=False), t)
    assert t == pytest.approx(h.warn_from_s, abs=0.05)
    assert s.resolved[-1].reaction == "refused" and s.step.action == "warnRobot" and s.step.start_s == t


def test_her_step_lengths_are_drawn_per_task_from_their_own_stream():
    timing = load_timing()
    assert timing.drawn and timing.human_sigma("idle", False, "Evaluating") == pytest.approx(
        np.log(8.5 / 4.5) / 1.349, rel=1e-3)
    draws = [timing.draw_human_duration("idle", False, "Evaluating", np.random.default_rng(k)) for k in range(4000)]
    assert np.percentile(draws, [25, 50, 75]) == pytest.approx([6.4 * np.exp(-0.6745 * 0.4714), 6.4,
                                                                 6.4 * np.exp(0.6745 * 0.4714)], rel=0.04)
    fixed = dataclasses.replace(timing, drawn=False)
    assert fixed.draw_human_duration("idle", False, "Evaluating", np.random.default_rng(0)) == 6.4
    a = Human.create(np.random.SeedSequence(7), TYPES)
    b = Human.create(np.random.SeedSequence(7), TYPES)
    a.start_task(3)
    b.start_task(3)
    b.rng.random(5)  # her choices draw more in one condition than in another
    assert a.rng_duration.random() == b.rng_duration.random()  # the lengths do not move


def test_the_robot_sees_her_step_after_the_perception_delay():
    rec = RecognizerProcess(GestureClassifier(oracle=True), delay_s=2.7)
    s = RecognizerState(np.random.default_rng(0))
    body = BodyView(task=1, step=1, start_s=10.0)
    seen = None
    for k in range(0, 60):
        t = 10.0 + 0.1 * k
        rec.update(s, body, lambda: np.zeros(45), t, "graspAttempt")
        if s.recognized.step == 1 and seen is None:
            seen = t
    assert seen == pytest.approx(12.7) and s.recognized.gesture == "graspAttempt"
    # a step shorter than the delay: its label reaches the robot when her next step begins
    s = RecognizerState(np.random.default_rng(0))
    for k in range(0, 16):
        rec.update(s, body, lambda: np.zeros(45), 10.0 + 0.1 * k, "idle")
    assert s.recognized.step == 0 and s.pending is not None
    rec.update(s, BodyView(task=1, step=2, start_s=11.6), lambda: np.zeros(45), 11.6, "warnRobot")
    assert (s.recognized.step, s.recognized.gesture, s.recognized.time_s) == (1, "idle", 11.6)


def test_fixed_step_lengths_stay_available():
    from cobot_drake.cell import scenario_runner
    from cobot_drake.scenario import ScenarioConfig
    timing = load_timing()
    medians = {timing.human_duration(a, ok, st) for a in ("idle", "lookAround", "walkAway", "warnRobot")
               for ok in (False,) for st in ("TaskHuman", "Evaluating", "FailedToGrasp", "NoAttention")}
    medians |= {timing.grasp_success, timing.grasp_failed}
    logs = scenario_runner(ScenarioConfig(robot="none", tasks=6, seed=1, step_lengths="fixed")).run()
    ended = [d for t in logs for _, _, _, d in t.human_steps[:-1]]  # the last step ends with the task
    assert ended and all(any(abs(d - m) < 1e-9 for m in medians) for d in ended)


def _refused_by_the_paper_human():
    """The paper's human, task 5: she refused a take-over decided 2.7 s into her second step
    (106.8 s) and her stop gesture is her third step. Returns (process, state, end of that step)."""
    timing = dataclasses.replace(load_timing(), drawn=False)
    for seed in range(100):
        h = Human(TYPES, load_reactions(), load_schedule(), np.random.default_rng(seed))
        proc, s = HumanProcess(timing, Person()), HumanState(h)
        proc.update(s, INFO, ArmStatus(), 100.0)  # the task begins
        h.state = "Evaluating"
        s.step = HumanStep(task=5, step=2, action="idle", start_s=104.1, duration_s=4.8, state="Evaluating")
        proc.update(s, INFO, _takeover(holds=False), 108.9)
        if s.resolved[-1].reaction == "refused":
            assert (s.step.step, s.step.action, h.state) == (3, "warnRobot", "WarningTheRobot")
            return proc, s, round(s.step.start_s + s.step.duration_s, 2)
    pytest.fail("no refusal in 100 seeds")


def test_she_answers_a_take_over_once_though_the_robot_decides_it_again():
    proc, s, end = _refused_by_the_paper_human()
    again = ArmStatus(task=5, step=3, executed="grasp", grasping=True, holds=False, action_start_s=106.8)
    proc.update(s, INFO, again, end)  # the same take-over goes on: her gesture missed, the robot decides grasp again
    assert s.resolved[-1].robot_action == "grasp" and s.resolved[-1].reaction is None
    assert s.human.state == "RobotIsWarned"


def test_the_paper_human_answers_a_re_grasp_while_warning():
    proc, s, end = _refused_by_the_paper_human()
    regrasp = ArmStatus(task=5, step=3, executed="grasp", grasping=True, holds=False, action_start_s=end - 1.0)
    proc.update(s, INFO, regrasp, end)  # a new take-over, begun during her stop gesture
    assert s.resolved[-1].reaction in ("accepted", "refused")
