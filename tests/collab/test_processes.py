"""The processes' quiet tests: a tick on which ``quiet`` holds is one on which ``update`` changes
nothing, checked at every tick of whole runner scenarios (the diagram skips those ticks)."""

import numpy as np
import pytest

from cobot_drake.cell import scenario_runner
from cobot_drake.collab.processes import ExecutorProcess, HumanProcess, PlannerProcess, RecognizerProcess
from cobot_drake.collab.task import Scheduler
from cobot_drake.scenario import ScenarioConfig


def _look(value, depth: int = 0):
    """What ``value`` holds, to compare before and after a tick: fields two objects deep (the
    processes' states and the human, robot and arm inside them), arrays and generators by value,
    anything deeper as itself."""
    if isinstance(value, np.random.Generator):
        return value.bit_generator.state
    if isinstance(value, np.ndarray):
        return value.copy()
    if depth < 2 and hasattr(value, "__dict__") and not isinstance(value, type):
        return {k: _look(v, depth + 1) for k, v in vars(value).items()}
    return value


def _same(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and np.array_equal(a, b)
    return a is b or a == b


# each process: how its quiet test reads its update's arguments, and whether update is a staticmethod
QUIET = {
    Scheduler: (lambda self, s, product, t: self.quiet(s, product, t), False),
    HumanProcess: (lambda self, s, info, arm, t: self.quiet(s, info, t), False),
    RecognizerProcess: (lambda self, s, body, joints, t, gesture=None: self.quiet(s, body, t), False),
    ExecutorProcess: (lambda self, s, info, d, rec, t: self.quiet(s, info, d, t), False),
    PlannerProcess: (lambda s, info, rec, product, arm, t: PlannerProcess.quiet(s, info, rec, t), True),
}


@pytest.mark.parametrize("cfg", [
    ScenarioConfig(robot="proactive", tasks=6, seed=11),
    ScenarioConfig(robot="reactive", tasks=10, seed=12, reactions="logged"),
    ScenarioConfig(robot="proactive", tasks=6, seed=13, reactions="logged", pace=1.4),
    ScenarioConfig(robot="none", tasks=6, seed=14),
], ids=["proactive", "reactive-logged", "proactive-logged-slow", "alone"])
def test_a_quiet_tick_changes_nothing(monkeypatch, cfg):
    checked = {cls.__name__: [0, 0] for cls in QUIET}

    def wrap(cls, quiet, original, static):
        def update(*call):
            s = call[0] if static else call[1]
            q = quiet(*call)
            before = _look(s) if q else None
            original(*call)
            counts = checked[cls.__name__]
            counts[0] += 1
            if q:
                counts[1] += 1
                assert _same(_look(s), before), f"{cls.__name__}: quiet at t = {call[-1]}, yet its update changed it"
        return staticmethod(update) if static else update

    for cls, (quiet, static) in QUIET.items():
        monkeypatch.setattr(cls, "update", wrap(cls, quiet, cls.update, static))
    logs = scenario_runner(cfg).run()
    assert len(logs) == cfg.tasks
    assert checked["HumanProcess"][0] > 0 and checked["ExecutorProcess"][0] > 0
    for name, (calls, quiet) in checked.items():
        assert calls == 0 or 0 < quiet < calls, (name, calls, quiet)  # both kinds of tick were met


def test_the_arm_is_sent_a_new_motion_a_tick_after_it_is_decided():
    """``ExecutorProcess.commanded``: at the tick a decision changes the executor's motion the arm
    is still sent the motion it replaced (the plant steps after the tick's updates); from the next
    tick on, the new one. A grasp after a planned one starts its path elsewhere than the arm is."""
    from cobot_drake.cell import make_cell
    from cobot_drake.collab.arm_motion import ArmPoses
    from cobot_drake.collab.messages import Decision, Recognized, TaskInfo
    cell = make_cell(ScenarioConfig(robot="proactive", tasks=1, seed=0))
    ex, h = ExecutorProcess(cell.timing, ArmPoses.from_layout(cell.layout)), cell.config.period_s
    s, info = ex.new_state(), TaskInfo(index=1, start_s=0.0, running=True)
    ex.update(s, info, Decision(), Recognized(), 0.0)  # the task starts: the arm retreats home
    plan = Decision(task=1, step=1, action="graspPlanning", time_s=2.0)
    ex.update(s, info, plan, Recognized(), 2.0)
    t = 10.0  # long after the plan: the arm waits at its ready pose
    ex.update(s, info, plan, Recognized(), t - h)  # nothing new: nothing held
    assert np.array_equal(ex.commanded(s, t)[0], ex.positions(s, t)[0])
    before = s.thaw()
    ex.update(s, info, Decision(task=1, step=2, action="grasp", time_s=t), Recognized(), t)
    assert s.motion == "grasp" and before.motion == "graspPlanning"
    assert not np.array_equal(ex.positions(s, t)[0], ex.positions(before, t)[0])  # the new path starts elsewhere
    assert np.array_equal(ex.commanded(s, t)[0], ex.positions(before, t)[0])
    ex.update(s, info, Decision(task=1, step=2, action="grasp", time_s=t), Recognized(), t + h)
    assert np.array_equal(ex.commanded(s, t + h)[0], ex.positions(s, t + h)[0])


@pytest.mark.parametrize("planning_s", [0.0, 3.0])
def test_a_still_arm_is_sent_the_same_pose_from_then_on(planning_s):
    """``ExecutorProcess.still``: once it holds, ``commanded`` gives the same arrays at every later
    time, bit for bit; it holds only after the motion it replaced is over, and every motion comes
    to it (the last pose of its path)."""
    from cobot_drake.collab.arm_motion import still_after
    from cobot_drake.collab.timing import Timing
    ex, h = ExecutorProcess(Timing()), 0.05
    times = np.round(np.arange(-1.0, 30.0, h), 10)
    for motion in ("grasp", "graspPlanning", "point", "cancel", "idle"):
        for held_at in (None, 4.0):
            s = ex.new_state()
            s.motion, s.motion_start, s.planning_s, s.start_q = motion, 1.0, planning_s, s.start_q + 0.1
            if held_at is not None:
                s.held, s.held_at = ("grasp", -3.0, 0.0, s.start_q), held_at
            still = [ex.still(s, t) for t in times]
            assert still[-1] and not still[0], (motion, held_at)
            first = still.index(True)
            assert all(still[first:])
            q, finger = ex.commanded(s, times[first])
            for t in times[first:]:
                q_t, finger_t = ex.commanded(s, t)
                assert np.array_equal(q_t, q) and finger_t == finger
            # and no later than the first tick after its path's last point (and the held motion's end)
            end = max(1.0 + still_after(motion, ex.timing, planning_s), -np.inf if held_at is None else held_at)
            assert end < times[first] <= end + h + 1e-9
