"""How much any robot could win: the best outcome of each task in hindsight over scripted take-overs.

    rows = ceiling(ScenarioConfig(reactions="logged"), seeds=range(2000, 2030))

For every scenario the plant-free runner runs the task sequence once per script: no take-over, or
a take-over at her k-th decision point (k = 1 .. ``max_decision``), the arm planning from the first
decision on, so the take-over is planned from the second on. Her draws come from streams of each
task (:class:`.collab.human.Human`), so each task meets the same human under every script (common
random numbers), and a task is won in hindsight if any script wins it. Each robot's success is
then read beside it as its share of the ceiling's gain over the human alone.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .scenario import ScenarioConfig


class ScriptedTakeover:
    """A robot that plans from its first decision and takes over at decision ``at`` of each task
    (None: never). It reads nothing it observes."""

    kind = "scripted"
    situations = ("TaskHuman",)
    situation_belief = np.ones(1)
    estimate = "TaskHuman"
    learned = ()
    last_chance_s = None

    def __init__(self, at: int | None):
        self.at = at
        self.reset()

    def reset(self) -> None:
        self.decisions, self.planned = 0, ()

    def observe(self, obs, task_time_s: float) -> str:
        self.decisions += 1
        return self.estimate

    def decide(self) -> str:
        if self.at is not None and self.decisions == self.at:
            return "grasp"
        return "graspPlanning" if self.at is not None and self.decisions < self.at else "idle"

    def executed(self, action: str) -> None:
        pass

    def fork(self, memo=None) -> "ScriptedTakeover":
        return ScriptedTakeover(self.at)

    def task_ended(self, robot_placed: bool) -> None:
        pass

    @staticmethod
    def reward(action: str, next_truth: str) -> float:
        return 0.0


def scripted_outcomes(cfg: ScenarioConfig, at: int | None) -> list[bool]:
    """Each task's success under the script ``at`` in scenario ``cfg`` (on the runner)."""
    from .cell import make_cell
    from .collab.episode import ScenarioRunner
    cell = make_cell(dataclasses.replace(cfg, robot="reactive"))  # a robot's senses; its mind replaced
    cell.robot = ScriptedTakeover(at)
    return [t.outcome == "success" for t in ScenarioRunner(cell).run()]


def scenario_ceiling(cfg: ScenarioConfig, max_decision: int = 8) -> dict:
    """For one scenario: per task, the human alone's outcome and the best in hindsight."""
    alone = scripted_outcomes(cfg, None)
    best = list(alone)
    for k in range(1, max_decision + 1):
        best = [b or s for b, s in zip(best, scripted_outcomes(cfg, k))]
    return {"seed": cfg.seed, "alone": alone, "best": best}


def share_of_gain(success: float, alone: float, best: float) -> float | None:
    """(success - alone) / (best - alone): how much of what a robot could add it adds."""
    return None if best <= alone else (success - alone) / (best - alone)
