"""Joint-space motion of the 6-DOF arm (models/arm.sdf) for each robot action.

Closed-form inverse kinematics for the arm's geometry (pan, then a planar lift-elbow-wrist chain
with the gripper pointing down) gives key poses at the places of the cell layout
(:mod:`.layout`); each action is a piecewise-linear path through them, timed by
:class:`~cobot_drake.collab.timing.Timing`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .layout import Layout, load_layout
from .timing import Timing

SHOULDER_HEIGHT = 0.2
UPPER, FORE, TOOL = 0.4, 0.35, 0.21  # link lengths; tool = wrist pitch joint to the fingertips
N_ARM = 6
FINGER_OPEN, FINGER_CLOSED = 0.0, 0.03
HOME = np.array([-math.pi / 2, -0.3, 1.4, 1.6, 0.0, 0.0])  # folded up, facing the belt


def inverse_kinematics(target, base=None) -> np.ndarray:
    """Joint angles (6) putting the fingertips at ``target`` (world) with the gripper down, for an
    arm welded at ``base`` (default: the shipped layout's ``arm_base``)."""
    base = load_layout().arm_base if base is None else np.asarray(base)
    w = np.asarray(target, dtype=float) + np.array([0.0, 0.0, TOOL]) - base
    yaw = math.atan2(w[1], w[0])
    r, h = math.hypot(w[0], w[1]), w[2] - SHOULDER_HEIGHT
    d = (r * r + h * h - UPPER ** 2 - FORE ** 2) / (2 * UPPER * FORE)
    if abs(d) > 1.0:
        raise ValueError(f"target {target} is out of the arm's reach")
    elbow = math.acos(d)
    lift = math.atan2(r, h) - math.atan2(FORE * math.sin(elbow), UPPER + FORE * math.cos(elbow))
    pitch = math.pi - lift - elbow
    return np.array([yaw, lift, elbow, pitch, 0.0, 0.0])


@dataclass(frozen=True, eq=False)
class ArmPoses:
    """The key joint configurations of the arm's actions, from the cell layout."""

    ready: np.ndarray
    above_product: np.ndarray
    at_product: np.ndarray
    pointing: np.ndarray
    above_green: np.ndarray
    at_green: np.ndarray

    @classmethod
    def from_layout(cls, layout: Layout) -> "ArmPoses":
        ik = functools.partial(inverse_kinematics, base=layout.arm_base)
        p, g = layout.product_spot, layout.robot_release
        return cls(ik(p + [0.0, 0.15, 0.25]), ik(p + [0.0, 0.0, 0.15]), ik(p + [0.0, 0.0, 0.01]),
                   ik(p + [0.0, 0.12, 0.3]), ik(g + [0.0, 0.0, 0.2]), ik(g))


@functools.lru_cache(maxsize=1)
def default_poses() -> ArmPoses:
    return ArmPoses.from_layout(load_layout())


def _path(points, t):
    """Piecewise-linear interpolation through [(time, q, finger)]."""
    if t <= points[0][0]:
        return points[0][1], points[0][2]
    for (t0, q0, f0), (t1, q1, f1) in zip(points, points[1:]):
        if t <= t1:
            a = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
            return q0 + a * (q1 - q0), f0 + a * (f1 - f0)
    return points[-1][1], points[-1][2]


def grasp_path(tm: Timing, planning_s: float, k: ArmPoses):
    p, lift, rel, end = planning_s, tm.lift_after, tm.release_after, tm.grasp_motion
    return [(0.0, HOME, FINGER_OPEN), (p, k.ready, FINGER_OPEN), (p + 0.6 * lift, k.above_product, FINGER_OPEN),
            (p + 0.9 * lift, k.at_product, FINGER_OPEN), (p + lift, k.at_product, FINGER_CLOSED),
            (p + lift + 0.4 * (rel - lift), k.above_product, FINGER_CLOSED),
            (p + rel - 0.5, k.above_green, FINGER_CLOSED), (p + rel, k.at_green, FINGER_OPEN),
            (p + end, HOME, FINGER_OPEN)]


def _action_path(action: str, tm: Timing, planning_s: float, q0: np.ndarray, k: ArmPoses):
    """The path [(time, q, finger)] of ``action`` from ``q0``; None for an action that holds the arm at ``q0``."""
    if action == "grasp":
        return grasp_path(tm, planning_s, k)
    if action == "graspPlanning":
        return [(0.0, q0, FINGER_OPEN), (max(tm.planning, 1e-3), k.ready, FINGER_OPEN)]
    if action == "point":
        p = planning_s
        return [(0.0, q0, FINGER_OPEN), (p + 0.4 * tm.point, k.pointing, FINGER_CLOSED),
                (p + 0.7 * tm.point, k.pointing, FINGER_CLOSED), (p + tm.point, k.ready, FINGER_OPEN)]
    if action == "cancel":
        return [(0.0, q0, FINGER_OPEN), (max(tm.cancel, 1e-3), HOME, FINGER_OPEN)]
    return None


def arm_positions(action: str, since_s: float, tm: Timing, planning_s: float = 0.0,
                  start_q: np.ndarray | None = None, poses: ArmPoses | None = None) -> tuple[np.ndarray, float]:
    """(6 arm joint angles, finger opening) ``since_s`` seconds into ``action``."""
    q0 = HOME if start_q is None else start_q
    points = _action_path(action, tm, planning_s, q0, poses or default_poses())
    return (q0, FINGER_OPEN) if points is None else _path(points, since_s)


def still_after(action: str, tm: Timing, planning_s: float = 0.0) -> float:
    """The time into ``action`` after which :func:`arm_positions` returns its last pose, the very
    same arrays at every later time: its path's last point (0 for an action that holds the arm)."""
    points = _action_path(action, tm, planning_s, HOME, default_poses())
    return 0.0 if points is None else points[-1][0]
