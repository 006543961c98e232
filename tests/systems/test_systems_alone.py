"""Each system on its own: FixValue on its inputs, then Eval its outputs or AdvanceTo."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder, EventStatus, LeafSystem

from cobot_drake.collab.har import GESTURES, JOINTS, GestureClassifier, Person, pose
from cobot_drake.collab.human import Human
from cobot_drake.collab.messages import (ArmStatus, BodyView, Decision, HumanStep, ProductStatus, Recognized,
                                         TaskInfo)
from cobot_drake.collab.robot_models import load_proactive_model, load_reactive_model
from cobot_drake.collab.robots import ProactiveRobot, ReactiveRobot
from cobot_drake.collab.timing import Timing
from cobot_drake.collab.processes import ExecutorProcess, HumanProcess, RecognizerProcess
from cobot_drake.collab.task import TaskRules
from cobot_drake.pomdp import DESPOT, DESPOTConfig
from cobot_drake.systems.activity_recognizer import ActivityRecognizer
from cobot_drake.systems.constant_source import ConstantAbstractSource
from cobot_drake.systems.human_simulator import HumanSimulator
from cobot_drake.systems.robot_executor import RobotExecutor
from cobot_drake.systems.robot_planner import RobotPlanner
from cobot_drake.systems.task_scheduler import TaskScheduler

P = 0.05


def _advance(system, t, **inputs):
    sim = Simulator(system)
    ctx = sim.get_mutable_context()
    for name, value in inputs.items():
        port = system.GetInputPort(name)
        port.FixValue(ctx, value)
    sim.AdvanceTo(t)
    return sim, ctx


def test_task_scheduler_starts_ends_and_monitors():
    sched = TaskScheduler(TaskRules(1, Timing()), period=P)
    sim, ctx = _advance(sched, 0.2, product_status=ProductStatus())
    info = sched.GetOutputPort("task_info").Eval(ctx)
    assert (info.index, info.running, info.outcome) == (1, True, None)
    sched.GetInputPort("product_status").FixValue(ctx, ProductStatus(1, "green_robot", "success", 0.25))
    sim.AdvanceTo(0.4)
    info = sched.GetOutputPort("task_info").Eval(ctx)
    assert (info.running, info.outcome, info.who, info.done) == (False, "success", "robot", True)
    assert sched.monitor(ctx).severity() == EventStatus.Severity.kDidNothing  # still settling
    sim.AdvanceTo(1.5)  # past the 1 s settle time after the last task
    status = sched.monitor(ctx)
    assert status.severity() == EventStatus.Severity.kReachedTermination and "tasks ended" in status.message()


def test_the_belt_carries_the_product_into_the_red_container_at_the_drop_time():
    """The belt's speed is derived from the drop time and the layout: the drawn product is at the
    belt's end one fall before the drop, and in the red container at it."""
    import pytest
    from cobot_drake.collab.layout import load_layout
    from cobot_drake.collab.timing import load_timing
    from cobot_drake.collab.config import ConfigError
    from dataclasses import replace
    lay, timing = load_layout(), load_timing()
    drop = timing.drop_after
    v = lay.belt_speed(timing)
    assert lay.product_spot[0] + v * (drop - lay.fall_s()) == pytest.approx(lay.belt_end_x)
    assert 0.5 * 9.81 * lay.fall_s() ** 2 == pytest.approx(lay.product_spot[2] - lay.red[2])
    with pytest.raises(ConfigError, match="drop_after") as err:
        lay.belt_speed(replace(timing, drop_after=0.2))
    assert "timing.yaml" in str(err.value)


def test_human_simulator_steps_and_poses(tmp_path):
    human = Human.create(np.random.default_rng(0))
    hs = HumanSimulator(HumanProcess(Timing(), Person()), human, P)
    sim, ctx = _advance(hs, 0.1, task_info=TaskInfo(1, 0.0, True), arm_status=ArmStatus())
    step = hs.GetOutputPort("ground_truth").Eval(ctx)
    assert (step.task, step.step, step.action, step.state) == (1, 1, "idle", "TaskHuman")
    body = hs.GetOutputPort("body").Eval(ctx)  # what a camera sees: no state, type or truth
    assert body == BodyView(1, 1, step.start_s, True, None)
    joints = hs.GetOutputPort("joints").Eval(ctx)
    assert joints.shape == (3 * len(JOINTS),)
    assert np.allclose(joints.reshape(-1, 3), pose("idle", ctx.get_time() - step.start_s, Person(), step.repetition))
    sim.AdvanceTo(3.2)  # the first look lasts 3 s, then the next step begins
    step = hs.GetOutputPort("ground_truth").Eval(ctx)
    resolved = hs.GetOutputPort("resolved_steps").Eval(ctx)
    assert step.step == 2 and len(resolved) == 1 and resolved[0].next_truth is not None


def test_human_simulator_follows_the_outcome():
    hs = HumanSimulator(HumanProcess(Timing(), Person()), Human.create(np.random.default_rng(0)), P)
    sim, ctx = _advance(hs, 0.1, task_info=TaskInfo(1, 0.0, True), arm_status=ArmStatus())
    hs.GetInputPort("task_info").FixValue(ctx, TaskInfo(1, 0.0, False, "fail", "none"))
    sim.AdvanceTo(0.3)
    assert hs.GetOutputPort("finished_task").Eval(ctx) == 1
    assert hs.GetOutputPort("resolved_steps").Eval(ctx)[-1].next_truth == "GlobalFail"


@pytest.mark.parametrize("gesture", GESTURES)
def test_activity_recognizer_labels_a_window(gesture):
    rec = ActivityRecognizer(RecognizerProcess(GestureClassifier(oracle=True)), np.random.default_rng(0))
    step = HumanStep(task=1, step=1, action=gesture, start_s=0.0, duration_s=5.0, present=gesture != "walkAway")
    sim, ctx = _advance(rec, 0.5, body=BodyView(1, 1, 0.0, gesture != "walkAway"), ground_truth=step,
                        joints=pose(gesture, 0.5).ravel())
    assert rec.GetOutputPort("recognized").Eval(ctx).step == 0  # not a full window yet
    sim.AdvanceTo(1.05)
    out = rec.GetOutputPort("recognized").Eval(ctx)
    assert (out.task, out.step, out.gesture, out.detected) == (1, 1, gesture, gesture != "walkAway")


def test_robot_planner_decides_once_per_observed_step():
    planner = RobotPlanner(ReactiveRobot(load_reactive_model()), P)
    sim, ctx = _advance(planner, 0.1, task_info=TaskInfo(1, 0.0, True), product_status=ProductStatus(1, "belt"),
                        arm_status=ArmStatus(), recognized=Recognized(1, 1, "walkAway", 1.0, False, 0.05))
    d = planner.GetOutputPort("decision").Eval(ctx)
    assert (d.step, d.estimate, d.action) == (1, "HumanNeedsHelp", "grasp")  # rule (ii): not detected
    sim.AdvanceTo(0.5)
    assert len(planner.GetOutputPort("decisions").Eval(ctx)) == 1  # the same observation is not re-used
    belief = planner.GetOutputPort("belief").Eval(ctx)
    assert belief.sum() == 1.0 and planner.states[int(np.argmax(belief))] == "HumanNeedsHelp"


def test_proactive_planner_reads_the_task_clock_and_reports_situations():
    m = load_proactive_model()
    robot = ProactiveRobot(m, DESPOT(m, np.random.default_rng(0), DESPOTConfig(scenarios=100, budget_s=None,
                                                                             max_trials=20)))
    planner = RobotPlanner(robot, P)
    # the task began 20 s ago: the late phase, where the product can fall
    sim, ctx = _advance(planner, 0.1, task_info=TaskInfo(1, -20.0, True), product_status=ProductStatus(1, "belt"),
                        arm_status=ArmStatus(), recognized=Recognized(1, 1, "idle", 1.0, True, 0.05))
    d = planner.GetOutputPort("decision").Eval(ctx)
    belief = planner.GetOutputPort("belief").Eval(ctx)
    assert planner.states == robot.situations and len(belief) == 11 and len(d.belief) == 11
    assert belief.sum() == pytest.approx(1.0) and planner.states[int(np.argmax(belief))] == d.estimate
    earlier = [i for i, s in enumerate(m.states) if s.endswith("@early") or s.endswith("@middle")]
    robot_now = planner.slot.get(ctx).robot
    assert robot_now.belief[earlier].sum() == 0.0  # the clock said late, and the phase is observed exactly


def test_robot_executor_grasps_releases_and_cancels_on_a_warning():
    ex = RobotExecutor(ExecutorProcess(Timing()), P)
    sim, ctx = _advance(ex, 0.1, task_info=TaskInfo(1, 0.0, True), recognized=Recognized(),
                        decision=Decision(1, 1, "grasp", time_s=0.05))
    st = ex.GetOutputPort("arm_status").Eval(ctx)
    assert (st.executed, st.grasping, st.holds) == ("grasp", True, False)
    assert not st.done(0.1) and st.done(0.1 + 3.0 + 11.8)  # planning + the whole motion
    sim.AdvanceTo(0.1 + 3.0 + 4.1)  # planning 3 s, then the product is lifted 4 s into the motion
    assert ex.GetOutputPort("arm_status").Eval(ctx).holds
    q = ex.GetOutputPort("arm_desired_state").Eval(ctx)
    assert q.shape == (16,) and np.all(np.isfinite(q))
    sim.AdvanceTo(0.1 + 3.0 + 7.7)
    assert ex.GetOutputPort("arm_status").Eval(ctx).released_s is not None
    ex2 = RobotExecutor(ExecutorProcess(Timing()), P)
    sim, ctx = _advance(ex2, 0.1, task_info=TaskInfo(1, 0.0, True), recognized=Recognized(),
                        decision=Decision(1, 1, "grasp"))
    ex2.GetInputPort("decision").FixValue(ctx, Decision(1, 2, "grasp"))
    ex2.GetInputPort("recognized").FixValue(ctx, Recognized(1, 2, "warnRobot"))
    sim.AdvanceTo(0.3)
    st = ex2.GetOutputPort("arm_status").Eval(ctx)
    assert (st.executed, st.grasping) == ("cancel", False)


def test_the_arm_desired_state_is_the_executors_pose_at_every_step():
    """The plant reads the executor's desired state at every step; once the arm is still it is the
    pose kept for that stored state, and equal, bit for bit, to the pose computed afresh."""
    from cobot_drake.systems.robot_executor import desired_state
    ex = RobotExecutor(ExecutorProcess(Timing()), P)
    sim, ctx = _advance(ex, 0.1, task_info=TaskInfo(1, 0.0, True), recognized=Recognized(),
                        decision=Decision(1, 1, "graspPlanning", time_s=0.05))
    port, kept = ex.GetOutputPort("arm_desired_state"), 0
    for k in range(3, 500):
        if k == 150:  # then a grasp, after the planned pose was reached
            ex.GetInputPort("decision").FixValue(ctx, Decision(1, 2, "grasp", time_s=k * P))
        sim.AdvanceTo(k * P)
        stored = ex.slot.get(ctx)
        assert np.array_equal(port.Eval(ctx), desired_state(ex.process, stored, ctx.get_time())), k
        kept += ex._still[0] is stored
    assert 100 < kept < 497  # kept while still, computed while moving


def test_the_model_recognizer_reads_no_ground_truth():
    """Only an oracle recognizer has a ground-truth input; the model one sees the body and the joints."""
    model = ActivityRecognizer(RecognizerProcess(GestureClassifier()), np.random.default_rng(0))
    ports = {model.get_input_port(i).get_name() for i in range(model.num_input_ports())}
    assert ports == {"joints", "body"}
    gesture = "graspAttempt"
    sim, ctx = _advance(model, 1.05, body=BodyView(1, 1, 0.0, True), joints=pose(gesture, 0.5).ravel())
    out = model.GetOutputPort("recognized").Eval(ctx)
    assert (out.task, out.step) == (1, 1) and out.gesture in GESTURES


def test_a_stored_state_never_changes_and_a_cloned_context_runs_on_its_own():
    """Each update stores a changed thaw of the stored state (CheapCopy) under a new key, so a
    state read from a Context is never changed by the ticks that follow; a clone of the Context
    holds forks of its states and runs on its own."""
    sched = TaskScheduler(TaskRules(2, Timing()), period=P)
    sim, ctx = _advance(sched, 0.2, product_status=ProductStatus())
    slot = sched.slot
    before = slot.get(ctx)
    seen = (before.info, before.ended_at)
    twin = ctx.Clone()
    assert slot.get(twin) is not before and slot.get(ctx) is before  # read at once: the clone's own fork
    sched.GetInputPort("product_status").FixValue(ctx, ProductStatus(1, "green_robot", "success", 0.25))
    sim.AdvanceTo(0.4)
    after = slot.get(ctx)
    assert after is not before and after.info.outcome == "success"
    assert (before.info, before.ended_at) == seen and before.info.outcome is None  # the read one, unchanged
    kept = slot.get(twin)  # the clone kept what it had: a fork of it
    assert kept is not before and (kept.info, kept.ended_at) == seen
    other = Simulator(sched, twin)
    other.AdvanceTo(0.4)  # its own input (no product placed) and its own ticks
    assert slot.get(twin).info.outcome is None
    assert slot.get(ctx) is after


def test_a_state_copied_without_the_contexts_parameters_is_an_error_naming_the_system():
    """A Context's state names stored states that its parameters hold; a state set from another
    Context without them cannot be read, and says so."""
    sched = TaskScheduler(TaskRules(2, Timing()), period=P)
    sched.set_name("task_scheduler")
    sim, ctx = _advance(sched, 0.2, product_status=ProductStatus())
    stranger = sched.CreateDefaultContext()
    stranger.SetAbstractState(sched.slot.index, ctx.get_abstract_state(sched.slot.index).get_value())  # its state only
    sched.slot.get(sched.CreateDefaultContext())  # another key read last
    with pytest.raises(RuntimeError, match="task_scheduler: .* its parameters do not hold"):
        sched.slot.get(stranger)
    stranger.SetStateAndParametersFrom(ctx)  # a fork of each stored state, under the same keys
    assert sched.slot.get(stranger).info == sched.slot.get(ctx).info


def test_a_constant_source_is_computed_once_however_often_its_reader_ticks():
    class Counted(ConstantAbstractSource):  # counts each computation of its port (each reads the value)
        computed = 0

        @property
        def value(self):
            type(self).computed += 1
            return self._value

        @value.setter
        def value(self, v):
            self._value = v

    class Reader(LeafSystem):
        def __init__(self):
            super().__init__()
            self.seen = []
            self.port = self.DeclareAbstractInputPort("value", AbstractValue.Make(object()))
            self.DeclarePeriodicPublishEvent(P, 0.0, lambda ctx: self.seen.append(self.port.Eval(ctx)))

    value = Recognized(task=3, step=2, gesture="idle")
    builder = DiagramBuilder()
    source, reader = builder.AddSystem(Counted(value)), builder.AddSystem(Reader())
    builder.Connect(source.get_output_port(), reader.get_input_port())
    Simulator(builder.Build()).AdvanceTo(1.0)
    assert len(reader.seen) == 21 and all(v == value for v in reader.seen)
    assert Counted.computed == 1  # Drake's ConstantValueSource copies its value again at each tick
