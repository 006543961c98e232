"""The rules that execute the robots' actions on the arm: the action durations of the world's
timing, shared by the pure runner and the Drake systems."""

from __future__ import annotations

from dataclasses import dataclass

from .timing import Timing


@dataclass
class ArmSchedule:
    """Execution rules for the robot's arm. Planning is skipped when already planned; a grasp
    keeps going once started (later decisions other than cancel continue it); a recognised stop
    gesture during a grasp forces a cancel (paper §3.2 assumption v); cancel resets the plan."""

    timing: Timing
    planned: bool = False
    grasp_start: float | None = None  # when the grasp's planning/motion began
    grasp_motion_start: float | None = None
    busy_until: float = 0.0

    def reset(self) -> None:
        self.planned, self.grasp_start, self.grasp_motion_start, self.busy_until = False, None, None, 0.0

    @property
    def grasping(self) -> bool:
        return self.grasp_start is not None

    def start(self, action: str, now: float, warned: bool = False) -> str:
        """Apply a decision at ``now``; returns the action actually executed."""
        tm = self.timing
        if self.grasping and (warned or action == "cancel"):
            self.grasp_start = self.grasp_motion_start = None
            self.planned = False
            self.busy_until = now + tm.cancel
            return "cancel"
        if self.grasping:
            return "grasp"
        if action == "grasp":
            self.grasp_start = now
            self.grasp_motion_start = now + (0.0 if self.planned else tm.planning)
            self.planned = True
            self.busy_until = self.grasp_motion_start + tm.grasp_motion
        elif action == "graspPlanning":
            if not self.planned:
                self.busy_until = now + tm.planning
            self.planned = True
        elif action == "point":
            self.busy_until = now + tm.point + (0.0 if self.planned else tm.planning)
            self.planned = True
        elif action == "cancel":
            self.planned = False
            self.busy_until = now + tm.cancel
        return action

    @property
    def release_time(self) -> float | None:
        return None if self.grasp_motion_start is None else self.grasp_motion_start + self.timing.release_after

    def holds_product(self, now: float) -> bool:
        return self.grasp_motion_start is not None and now >= self.grasp_motion_start + self.timing.lift_after
