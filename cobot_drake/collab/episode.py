"""A whole scenario in plain Python: human, HAR, robot and task rules on one event timeline.

Each loop is one human step: she picks an action; after the HAR window the robot observes
(gesture, detected, trays), updates and decides; the arm rules execute the decision; the step
ends at the first of her action's end, the robot's release into a green container, or the
product's drop into the red container at t_max + drop time. The Drake diagram runs the same core
objects on the simulator clock; this runner is its reference and the fast path for tests.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .har import ActivityRecognizer, Person, Repetition, onset_phase, window
from .human import Human
from .metrics import Decision, TaskLog, proactive_truth, reactive_truth
from .observation import Observation
from .robots import ArmSchedule, Timing


@dataclass
class TaskWorld:
    """Physical state of one task: where the product is, and when."""

    placed_by: str | None = None  # "human" | "robot" once in a green container
    failed: bool = False
    event_time: float | None = None

    @property
    def tray(self) -> str:
        return "success" if self.placed_by else ("fail" if self.failed else "none")


@dataclass
class ScenarioRunner:
    human: Human
    recognizer: ActivityRecognizer
    timing: Timing
    rng: np.random.Generator  # HAR sensor noise and gesture variation
    robot: object | None = None  # ProactiveRobot | ReactiveRobot | None (human alone)
    person: Person = field(default_factory=Person)

    def run(self, n_tasks: int, first_task: int = 1, on_task=None) -> list[TaskLog]:
        logs = []
        for k in range(first_task, first_task + n_tasks):
            logs.append(self.run_task(k))
            if on_task:
                on_task(logs[-1])
        return logs

    def observe(self, action: str, world: TaskWorld) -> Observation:
        rep = Repetition.sample(self.rng)
        cfg = self.recognizer.config
        joints = window(action, self.person, rep, onset_phase(self.rng, cfg), cfg, self.rng)
        rec = self.recognizer.classify(joints, action)
        detected = self.human.present and action != "walkAway"
        return Observation(rec.gesture, detected, world.tray, rec.confidence)

    def run_task(self, k: int) -> TaskLog:
        h, tm, robot = self.human, self.timing, self.robot
        h.start_task(k)
        log = TaskLog(index=k, human_type=h.type_name)
        arm = ArmSchedule(tm)
        world = TaskWorld()
        if robot is not None:
            robot.reset()
        t = 0.0
        drop_time = tm.t_max + tm.drop_after
        while world.event_time is None:
            state, counters = h.state, h.counters
            truth = proactive_truth(state, counters, h.type_name, h.trust)
            action = h.choose_action()
            grasp_ok = h.draw_grasp_success() if action == "graspAttempt" else None
            duration = tm.human_duration(action, bool(grasp_ok))
            end = t + duration
            t_obs = min(t + tm.har_window, end)
            executed, estimate, obs = None, None, None
            if robot is not None:
                obs = self.observe(action, world)
                estimate = robot.observe(obs, t_obs)
                decision = robot.decide()
                executed = arm.start(decision, t_obs, warned=obs.gesture == "warnRobot")
                robot.executed(executed)
            # what ends first: robot release, the t_max drop, or her action
            release = arm.release_time
            stop, outcome = end, None
            if release is not None and release <= end:
                stop, outcome = release, ("success", "robot")
            if drop_time <= stop and not arm.holds_product(drop_time):
                stop, outcome = drop_time, ("fail", "none")
            if outcome is None and action == "graspAttempt" and grasp_ok and not arm.grasping:
                outcome = ("success", "human")
            log.state_time_s[state] = log.state_time_s.get(state, 0.0) + (stop - t)
            if action == "warnRobot":
                log.warnings += 1
            h.step(action, executed, grasp_ok)
            if outcome is not None:
                world.placed_by = outcome[1] if outcome[0] == "success" else None
                world.failed = outcome[0] == "fail"
                world.event_time = stop
                h.set_outcome(outcome[0] == "success")
            if robot is not None:
                nxt = (proactive_truth(h.state, h.counters, h.type_name, h.trust) if robot.kind == "proactive"
                       else reactive_truth(h.state, h.trust))
                log.decisions.append(Decision(t_obs, state, truth, estimate, robot.kind, obs.name, executed,
                                              robot.reward(executed, nxt)))
            t = stop
        log.outcome = "success" if world.placed_by else "fail"
        log.who = world.placed_by or "none"
        log.duration_s = world.event_time
        return log
