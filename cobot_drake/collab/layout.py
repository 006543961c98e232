"""The cell's geometry in one place: ``models/layout.yaml`` (every value with its reason).

    layout = load_layout()            # the shipped file
    layout.product_spot               # np.array([0.0, 0.0, 0.84])

Read by the station (where the arm is welded), the scene (product and mannequin poses), the arm's
motion (its key poses) and the task rules (the belt speed). Pure Python.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .config import ConfigError, Fields, check_number, load_yaml, model_path

POINTS = ("arm_base", "product_spot", "green_human", "green_robot", "robot_release", "red", "worker_at", "hidden")
SCALARS = ("belt_start_x", "belt_end_x", "arrival_s")
GRAVITY = 9.81  # m/s²


@dataclass(frozen=True, eq=False)
class Layout:
    arm_base: np.ndarray
    product_spot: np.ndarray
    green_human: np.ndarray
    green_robot: np.ndarray
    robot_release: np.ndarray
    red: np.ndarray
    worker_at: np.ndarray
    hidden: np.ndarray
    belt_start_x: float
    belt_end_x: float
    arrival_s: float

    def fall_s(self) -> float:
        """How long a product falls from the belt's end into the red container: sqrt(2 h / g)."""
        return float(np.sqrt(2.0 * (self.product_spot[2] - self.red[2]) / GRAVITY))

    def belt_speed(self, timing) -> float:
        """The belt's speed once t_max has passed, from the task's drop time (a
        :class:`~.timing.Timing`): the product at the workspace reaches the belt's end and falls into
        the red container ``drop_after`` after t_max, so v = (belt_end_x - product_spot_x) /
        (drop_after - fall time). A drop sooner than the fall is refused, naming the timing file."""
        travel_s = timing.drop_after - self.fall_s()
        if not travel_s > 0.0:
            raise ConfigError(timing.source, "task.drop_after", timing.drop_after, f"a product falls "
                              f"{self.fall_s():.2f} s from the belt's end into the red container, so it cannot arrive "
                              "sooner")
        return float((self.belt_end_x - self.product_spot[0]) / travel_s)

    def place(self, where: str) -> np.ndarray:
        """Where a product rests in ``where`` (green_human, green_robot, red); hidden otherwise."""
        return {"green_human": self.green_human, "green_robot": self.green_robot, "red": self.red}.get(where,
                                                                                                      self.hidden)


def _point(path, f: Fields, key: str) -> np.ndarray:
    v = f.raw(key)
    if not (isinstance(v, list) and len(v) == 2 and isinstance(v[1], str) and v[1].strip()):
        raise ConfigError(path, key, v, 'expected [[x, y, z], "reason"]')
    xyz = v[0]
    if not (isinstance(xyz, list) and len(xyz) == 3):
        raise ConfigError(path, key, xyz, "expected three coordinates [x, y, z]")
    return np.array([check_number(path, f"{key}[{i}]", x, reasoned=False) for i, x in enumerate(xyz)])


@functools.lru_cache(maxsize=8)
def _load(path: Path) -> Layout:
    path, data = load_yaml(path)
    f = Fields(path, "", data, ("description",) + POINTS + SCALARS)
    values = {k: _point(path, f, k) for k in POINTS}
    values.update(belt_start_x=f.number("belt_start_x"), belt_end_x=f.number("belt_end_x"),
                  arrival_s=f.number("arrival_s", low=0.0))
    if not values["belt_start_x"] < values["product_spot"][0] < values["belt_end_x"]:
        raise ConfigError(path, "product_spot", list(values["product_spot"]), "must lie on the belt")
    return Layout(**values)


def load_layout(path=None) -> Layout:
    """The layout in ``path`` (default: the shipped ``models/layout.yaml``); files are read once."""
    return _load(Path(path or model_path("layout.yaml")).resolve())
