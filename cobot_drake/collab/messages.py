"""Small immutable messages that the Drake systems pass between them (one per port)."""

from __future__ import annotations

from dataclasses import dataclass

from .har import Repetition


@dataclass(frozen=True)
class TaskInfo:
    index: int = 0  # 1-based task number; 0 before the first task
    start_s: float = 0.0
    running: bool = False
    outcome: str | None = None  # "success" | "fail" once decided
    who: str | None = None  # "human" | "robot" | "none"
    done: bool = False  # every task of the scenario has ended


@dataclass(frozen=True)
class HumanStep:
    """The human's current step: chosen at ``start_s`` in ``state``, lasting ``duration_s``.
    Ground truth (her state, type, trust, the robot-view truths): only the logger and the display
    read it; the robot's side sees :class:`BodyView` and the joints."""

    task: int = 0
    step: int = 0
    action: str = "idle"
    start_s: float = 0.0
    duration_s: float = 0.0
    state: str = "TaskHuman"
    truth: str = "TaskHuman"  # proactive-view ground truth of ``state``
    reactive_truth: str = "TaskHuman"
    type_name: str = ""
    trust: bool = True
    present: bool = True
    repetition: Repetition = Repetition()
    placed_s: float | None = None  # she put the product in her green container at this time
    next_truth: str | None = None  # truth after the step resolved (for the robot's reward)
    next_reactive_truth: str | None = None
    robot_action: str | None = None  # what she saw the robot do during the step (resolved steps)
    reaction: str | None = None  # "accepted" | "refused": her answer to a take-over in this step


@dataclass(frozen=True)
class BodyView:
    """What a camera sees of the worker's current step, beside the joints: that a new movement
    began (task, step, start), whether she is at the workplace, and when she put the product into
    her green container."""

    task: int = 0
    step: int = 0
    start_s: float = 0.0
    present: bool = True
    placed_s: float | None = None


@dataclass(frozen=True)
class Recognized:
    task: int = 0
    step: int = 0
    gesture: str = "idle"
    confidence: float = 1.0
    detected: bool = True
    time_s: float = 0.0


@dataclass(frozen=True)
class Decision:
    task: int = 0
    step: int = 0
    action: str = "idle"
    estimate: str = "TaskHuman"
    observation: str = ""
    belief: tuple[float, ...] = ()
    planned: tuple[str, ...] = ()
    time_s: float = 0.0
    learned: tuple = ()  # the robot's posterior of her answers when it decided (ProactiveRobot.learned)
    serial: int = 0  # the decision's number in its task (a step can have a second, at the robot's last chance)


@dataclass(frozen=True)
class ArmStatus:
    task: int = 0
    step: int = 0
    executed: str = "idle"
    grasping: bool = False
    holds: bool = False
    released_s: float | None = None  # the product went into the robot's green container
    busy_until_s: float = 0.0  # when the executed action is (or was) done
    action_start_s: float = 0.0  # when the executed action (for a grasp: the take-over) began
    serial: int = 0  # the decision executed (Decision.serial)

    def done(self, now: float) -> bool:
        return now >= self.busy_until_s


@dataclass(frozen=True)
class ProductStatus:
    task: int = 0
    where: str = "none"  # none | belt | human_hand | gripper | green_human | green_robot | red
    tray: str = "none"  # none | success | fail
    event_s: float | None = None
