"""A whole scenario in plain Python: the diagram's processes ticked in the diagram's order, without
the plant.

The Drake station (:func:`cobot_drake.station.build_station`) runs each process of
:mod:`.processes` inside a LeafSystem; this runner calls the very same processes on the very same
objects (:func:`cobot_drake.cell.make_cell`) and mimics how Drake's Simulator orders them:

* every process ticks at the scheduler's period, HAR at its own rate (times k·period, as Drake
  computes them, so coinciding ticks coincide exactly);
* at a tick, every update reads what the others showed *before* the tick (Drake computes all
  unrestricted updates due at a time from the same context), then all are applied;
* the logger's periodic publish and the monitor at a tick see the state after the previous tick
  (Drake publishes at the end of the step that reaches that time, before that time's updates).

The plant carries the arm, whose motion no rule reads (the executor's schedule decides holding
and release), so leaving it out changes nothing: on the same config the runner gives the
diagram's task logs (``tests/test_parity.py``). Use it for tests and benchmarks that need many
scenarios fast:

    logs = ScenarioRunner(make_cell(ScenarioConfig(robot="reactive", tasks=10, seed=3))).run()
"""

from __future__ import annotations

from .arm_motion import ArmPoses
from .messages import ProductStatus, Recognized
from .metrics import TaskLog
from .processes import (ExecutorProcess, HumanProcess, HumanState, PlannerProcess, PlannerState, RecognizerProcess,
                        RecognizerState)
from .task import Product, Scheduler, SchedulerState, logged_through, task_log


class ScenarioRunner:
    def __init__(self, cell):
        """``cell``: the scenario's objects (:func:`cobot_drake.cell.make_cell` makes them from a config)."""
        self.cell = cell

    def run(self, on_task=None) -> list[TaskLog]:
        """Every task of the scenario; ``on_task(log)`` is called as each one ends."""
        cell, cfg = self.cell, self.cell.config
        robot = cell.robot
        scheduler, product = Scheduler(cell.rules), Product(cell.rules)
        human = HumanProcess(cell.timing, cell.person)
        executor = ExecutorProcess(cell.timing, ArmPoses.from_layout(cell.layout))
        sched_s, human_s, exec_s = SchedulerState(), HumanState(cell.human), executor.new_state()
        prod = ProductStatus()
        # what the robot sees: the recognizer, or nothing for the null robot (it never decides)
        har = RecognizerProcess(cell.recognizer, cell.timing.perception_delay) if cell.recognizer else None
        har_s = RecognizerState(cell.rng_har) if har else None
        plan_s = PlannerState(robot)
        no_recognition = Recognized()
        period, har_period = cfg.period_s, (har.period_s if har else None)
        horizon = cfg.tasks * (cell.timing.t_max + 10.0) + 10.0
        logs: list[TaskLog] = []
        k = m = 0
        while True:
            t_logic = k * period
            t_har = m * har_period if har else float("inf")
            t = min(t_logic, t_har)
            if t > horizon:
                raise RuntimeError(f"runner reached {horizon:.0f} s with {len(logs)} of {cfg.tasks} tasks logged")
            logic, sensing = t_logic == t, t_har == t
            # what every process shows now (before this tick's updates)
            info, step, arm = sched_s.info, human_s.step, exec_s.status
            decision = plan_s.decision
            recognized = har_s.recognized if har else no_recognition
            if logic and not logged_through(logs, human_s.finished):  # the logger's publish
                log = task_log(human_s.finished, info, prod, human_s.resolved, plan_s.decisions, exec_s.executed, t,
                               robot.kind, robot.reward)
                logs.append(log)
                if on_task:
                    on_task(log)
            if scheduler.finished(sched_s, t):  # the monitor
                break
            body = HumanProcess.body(human_s)
            if sensing:
                # the joints now, from her state before this tick (her update comes after HAR's)
                har.update(har_s, body, lambda: human.joints(human_s, t), t,
                           step.action if har.recognizer.oracle else None)
            if logic:
                scheduler.update(sched_s, prod, t)
                human.update(human_s, info, arm, t)
                PlannerProcess.update(plan_s, info, recognized, prod, arm, t)
                executor.update(exec_s, info, decision, recognized, t)
                prod = product.update(prod, info, body, arm, t)
            k += logic
            m += sensing
        if len(logs) != cfg.tasks:
            raise RuntimeError(f"the scenario ended with {len(logs)} of {cfg.tasks} tasks logged")
        return logs
