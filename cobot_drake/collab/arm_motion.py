"""Joint-space motion of the 6-DOF arm (models/arm.sdf) for each robot action.

Closed-form inverse kinematics for the arm's geometry (pan, then a planar lift-elbow-wrist chain
with the gripper pointing down) gives key poses; each action is a piecewise-linear path through
them, timed by :class:`~cobot_drake.collab.robots.Timing`.
"""

from __future__ import annotations

import math

import numpy as np

from .robots import Timing

BASE = np.array([0.0, 0.55, 0.8])  # where the arm is welded (top of the pedestal)
SHOULDER_HEIGHT = 0.2
UPPER, FORE, TOOL = 0.4, 0.35, 0.21  # link lengths; tool = wrist pitch joint to the fingertips
PRODUCT_AT = np.array([0.0, 0.0, 0.84])  # the product waiting in the shared workspace
ROBOT_GREEN = np.array([0.55, 0.5, 0.72])
N_ARM = 6
FINGER_OPEN, FINGER_CLOSED = 0.0, 0.03


def inverse_kinematics(target) -> np.ndarray:
    """Joint angles (6) putting the fingertips at ``target`` (world) with the gripper down."""
    w = np.asarray(target, dtype=float) + np.array([0.0, 0.0, TOOL]) - BASE
    yaw = math.atan2(w[1], w[0])
    r, h = math.hypot(w[0], w[1]), w[2] - SHOULDER_HEIGHT
    d = (r * r + h * h - UPPER ** 2 - FORE ** 2) / (2 * UPPER * FORE)
    if abs(d) > 1.0:
        raise ValueError(f"target {target} is out of the arm's reach")
    elbow = math.acos(d)
    lift = math.atan2(r, h) - math.atan2(FORE * math.sin(elbow), UPPER + FORE * math.cos(elbow))
    pitch = math.pi - lift - elbow
    return np.array([yaw, lift, elbow, pitch, 0.0, 0.0])


HOME = np.array([-math.pi / 2, -0.3, 1.4, 1.6, 0.0, 0.0])  # folded up, facing the belt
READY = inverse_kinematics(PRODUCT_AT + [0.0, 0.15, 0.25])
ABOVE_PRODUCT = inverse_kinematics(PRODUCT_AT + [0.0, 0.0, 0.15])
AT_PRODUCT = inverse_kinematics(PRODUCT_AT + [0.0, 0.0, 0.01])
POINTING = inverse_kinematics(PRODUCT_AT + [0.0, 0.12, 0.3])
ABOVE_GREEN = inverse_kinematics(ROBOT_GREEN + [0.0, 0.0, 0.2])
AT_GREEN = inverse_kinematics(ROBOT_GREEN)


def _path(points, t):
    """Piecewise-linear interpolation through [(time, q, finger)]."""
    if t <= points[0][0]:
        return points[0][1], points[0][2]
    for (t0, q0, f0), (t1, q1, f1) in zip(points, points[1:]):
        if t <= t1:
            a = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
            return q0 + a * (q1 - q0), f0 + a * (f1 - f0)
    return points[-1][1], points[-1][2]


def grasp_path(tm: Timing, planning_s: float):
    p, lift, rel, end = planning_s, tm.lift_after, tm.release_after, tm.grasp_motion
    return [(0.0, HOME, FINGER_OPEN), (p, READY, FINGER_OPEN), (p + 0.6 * lift, ABOVE_PRODUCT, FINGER_OPEN),
            (p + 0.9 * lift, AT_PRODUCT, FINGER_OPEN), (p + lift, AT_PRODUCT, FINGER_CLOSED),
            (p + lift + 0.4 * (rel - lift), ABOVE_PRODUCT, FINGER_CLOSED),
            (p + rel - 0.5, ABOVE_GREEN, FINGER_CLOSED), (p + rel, AT_GREEN, FINGER_OPEN),
            (p + end, HOME, FINGER_OPEN)]


def arm_positions(action: str, since_s: float, tm: Timing, planning_s: float = 0.0,
                  start_q: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """(6 arm joint angles, finger opening) ``since_s`` seconds into ``action``."""
    q0 = HOME if start_q is None else start_q
    if action == "grasp":
        return _path(grasp_path(tm, planning_s), since_s)
    if action == "graspPlanning":
        return _path([(0.0, q0, FINGER_OPEN), (max(tm.planning, 1e-3), READY, FINGER_OPEN)], since_s)
    if action == "point":
        p = planning_s
        return _path([(0.0, q0, FINGER_OPEN), (p + 0.4 * tm.point, POINTING, FINGER_CLOSED),
                      (p + 0.7 * tm.point, POINTING, FINGER_CLOSED), (p + tm.point, READY, FINGER_OPEN)], since_s)
    if action == "cancel":
        return _path([(0.0, q0, FINGER_OPEN), (max(tm.cancel, 1e-3), HOME, FINGER_OPEN)], since_s)
    return q0, FINGER_OPEN
