"""The world's timing (``models/timing.yaml``): her step lengths (medians, and log-normal spreads
where drawn), the arm's planning, lift and release times, and the task's t_max and drop."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .config import ConfigError, Fields, duration, load_yaml, lognormal_draw, model_path


@dataclass(frozen=True)
class Timing:
    """The world's timing (``models/timing.yaml``). Her step lengths are medians; where ``drawn``,
    each step's length is a log-normal draw around its median with the spread in ``sigmas``."""

    grasp_success: float = 4.5
    grasp_failed: float = 5.3
    warn: float = 3.0
    look_around: float = 1.0
    idle: float = 3.0
    walk_away: float = 6.9
    planning: float = 3.0
    grasp_motion: float = 11.8
    release_after: float = 7.6
    lift_after: float = 4.0
    point: float = 3.0
    cancel: float = 2.0
    t_max: float = 30.0
    drop_after: float = 2.4
    har_window: float = 1.0
    by_state: tuple[tuple[tuple[str, str], float], ...] = ()  # ((state, action), s): where the state matters
    perception_delay: float = 0.0  # the robot acts on a step this long after it began (at least har_window)
    first_step_after: float = 0.0  # her first step of a task begins this long after the task
    sigmas: tuple[tuple[tuple[str, str], float], ...] = ()  # ((state or "*", action), log-normal sigma)
    drawn: bool = False  # draw each step's length (True) or use the medians (False)
    source: str = "timing"  # the file it was read from, for errors

    def scaled(self, pace: float) -> "Timing":
        """Her step lengths (the medians) times ``pace``; the robot's and the task's times unchanged."""
        if pace == 1.0:
            return self
        human = {attr: getattr(self, attr) * pace for attr in HUMAN_TIMING_KEYS.values()}
        return replace(self, **human, by_state=tuple((k, v * pace) for k, v in self.by_state))

    def _key(self, action: str, grasp_success: bool, state: str | None) -> tuple[str, str]:
        if action == "graspAttempt":
            return ("*", "grasp_success" if grasp_success else "grasp_failed")
        if state is not None and any(key == (state, action) for key, _ in self.by_state):
            return (state, action)
        return ("*", action)

    def human_duration(self, action: str, grasp_success: bool = False, state: str | None = None) -> float:
        """The median length of her ``action`` (from this step to her next), in ``state`` if given."""
        key = self._key(action, grasp_success, state)
        if key[0] != "*":
            return dict(self.by_state)[key]
        return {"grasp_success": self.grasp_success, "grasp_failed": self.grasp_failed, "warnRobot": self.warn,
                "lookAround": self.look_around, "idle": self.idle, "walkAway": self.walk_away}[key[1]]

    def human_sigma(self, action: str, grasp_success: bool = False, state: str | None = None) -> float:
        """The log-normal spread of that length (0: fixed)."""
        return dict(self.sigmas).get(self._key(action, grasp_success, state), 0.0)

    def draw_human_duration(self, action: str, grasp_success: bool, state: str | None,
                            rng: np.random.Generator) -> float:
        """One step's length: the median, or with ``drawn`` a log-normal draw (one normal from ``rng``)."""
        median = self.human_duration(action, grasp_success, state)
        if not self.drawn:
            return median
        return lognormal_draw(median, self.human_sigma(action, grasp_success, state), rng)


HUMAN_TIMING_KEYS = {"grasp_success": "grasp_success", "grasp_failed": "grasp_failed", "warnRobot": "warn",
                     "lookAround": "look_around", "idle": "idle", "walkAway": "walk_away"}


def load_timing(path=None) -> Timing:
    """The timing file; a step length is ``[median, "why"]`` (fixed) or ``{median, iqr, why}`` (drawn)."""
    path, data = load_yaml(path or model_path("timing.yaml"))
    f = Fields(path, "", data, ["description", "human", "human_by_state", "robot", "task"])
    h = f.sub("human", list(HUMAN_TIMING_KEYS))
    r = f.sub("robot", ["planning", "grasp_motion", "release_after", "lift_after", "point", "cancel"])
    k = f.sub("task", ["t_max", "drop_after", "har_window", "perception_delay", "first_step_after"])
    medians, sigmas = {}, []
    for key, attr in HUMAN_TIMING_KEYS.items():
        medians[attr], sigma = duration(path, h.name(key), h.raw(key), low=0.1)
        sigmas.append((("*", key), sigma))
    t_max = k.number("t_max", low=1.0)
    t = Timing(**medians, planning=r.number("planning", low=0), grasp_motion=r.number("grasp_motion", low=0.1),
               release_after=r.number("release_after", low=0.1), lift_after=r.number("lift_after", low=0),
               point=r.number("point", low=0), cancel=r.number("cancel", low=0), t_max=t_max,
               drop_after=k.number("drop_after", low=0), har_window=k.number("har_window", low=0.05),
               perception_delay=k.number("perception_delay", 0.0) if k.has("perception_delay") else 0.0,
               first_step_after=k.number("first_step_after", 0.0, low=0.0))
    if k.has("perception_delay") and t.perception_delay <= 0.0:
        raise ConfigError(path, "task.perception_delay", t.perception_delay,
                          f"the delay must lie in (0, t_max = {t_max:g} s)")
    if f.has("human_by_state"):
        from .human_types import HUMAN_ACTIONS, HUMAN_STATES
        table = f.sub("human_by_state", HUMAN_STATES)
        pairs = []
        for state in table.data:
            row = table.sub(state, [a for a in HUMAN_ACTIONS if a != "graspAttempt"])
            for a in row.data:
                median, sigma = duration(path, row.name(a), row.raw(a), low=0.1)
                pairs.append(((state, a), median))
                sigmas.append(((state, a), sigma))
        t = replace(t, by_state=tuple(pairs))
    t = replace(t, sigmas=tuple(sigmas), drawn=any(sigma > 0 for _, sigma in sigmas), source=str(path))
    check_timing(t)
    return t


def check_timing(t: Timing) -> Timing:
    """``t`` if its numbers fit together (each step of hers, the first step and the perception
    delay inside the task; lift <= release <= the grasp's motion); else :class:`ConfigError`
    naming ``t.source``, the field and the value. Checked where the file is read and again once a
    scenario changes its t_max or pace (:func:`cobot_drake.cell.world_timing`)."""
    t_max = t.t_max
    if t.perception_delay >= t_max:  # 0: no delay beyond the recognizer's window
        raise ConfigError(t.source, "task.perception_delay", t.perception_delay,
                          f"the delay must lie in (0, t_max = {t_max:g} s)")
    if t.first_step_after > t_max:
        raise ConfigError(t.source, "task.first_step_after", t.first_step_after,
                          f"her first step must begin within the task (t_max = {t_max:g} s)")
    for name, value in [("human." + key, getattr(t, attr)) for key, attr in HUMAN_TIMING_KEYS.items()] + \
            [(f"human_by_state.{s}.{a}", v) for (s, a), v in t.by_state]:
        if value >= t_max:
            raise ConfigError(t.source, name, value, f"a step of hers must be shorter than the task (t_max = {t_max:g} s)")
    if not t.lift_after <= t.release_after <= t.grasp_motion:
        raise ConfigError(t.source, "robot.release_after", t.release_after,
                          "need lift_after <= release_after <= grasp_motion")
    return t
