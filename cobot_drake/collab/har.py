"""Body pose and human-activity recognition (HAR).

:func:`pose` gives the 15 joints of a standing worker performing a gesture at a time into it,
with per-person shape, per-repetition variation and sensor noise. The recognizer
(:class:`GestureClassifier`) classifies a short window of joints into one of :data:`GESTURES`
with a confidence: linear discriminant analysis on window features, trained on synthetic windows
drawn from a fixed seed (cached per configuration). Grasping and the stop gesture both extend
the right arm toward the belt, so they are the main confusion, as in the paper (§4.2).

Frame: x toward the belt, y to the worker's left, z up, origin between the feet.
"""

from __future__ import annotations

import functools
import dataclasses
from dataclasses import dataclass

import numpy as np

GESTURES = ("lookAround", "graspAttempt", "warnRobot", "idle", "walkAway")
JOINTS = ("head", "neck", "torso", "l_shoulder", "l_elbow", "l_hand", "r_shoulder", "r_elbow", "r_hand",
          "l_hip", "l_knee", "l_foot", "r_hip", "r_knee", "r_foot")
_J = {j: i for i, j in enumerate(JOINTS)}

# standing pose of a 1.75 m person (metres)
_BASE = np.array([
    [0.00, 0.00, 1.65], [0.00, 0.00, 1.50], [0.00, 0.00, 1.20],
    [0.00, 0.18, 1.45], [0.00, 0.22, 1.18], [0.02, 0.22, 0.92],
    [0.00, -0.18, 1.45], [0.00, -0.22, 1.18], [0.02, -0.22, 0.92],
    [0.00, 0.10, 0.95], [0.00, 0.10, 0.50], [0.00, 0.10, 0.05],
    [0.00, -0.10, 0.95], [0.00, -0.10, 0.50], [0.00, -0.10, 0.05],
])


@dataclass(frozen=True)
class Person:
    """Body shape and pace of one worker."""

    height: float = 1.0  # scale of the 1.75 m base skeleton
    reach: float = 1.0  # arm reach scale
    pace: float = 1.0  # gesture speed

    @classmethod
    def sample(cls, rng: np.random.Generator) -> "Person":
        return cls(float(rng.uniform(0.9, 1.1)), float(rng.uniform(0.85, 1.15)), float(rng.uniform(0.8, 1.2)))


@dataclass(frozen=True)
class Repetition:
    """How one performance of a gesture differs from the last."""

    amplitude: float = 1.0
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    phase: float = 0.0

    @classmethod
    def sample(cls, rng: np.random.Generator) -> "Repetition":
        return cls(float(rng.normal(1.0, 0.12)), tuple(float(x) for x in rng.normal(0.0, 0.04, 3)),
                   float(rng.uniform(0, 2 * np.pi)))


def _arm_to(joints, side, hand, shoulder_scale=1.0):
    """Put the hand of ``side`` at ``hand`` (..., 3), the elbow halfway from the shoulder, a little low."""
    s, e, h = (_J[f"{side}_shoulder"], _J[f"{side}_elbow"], _J[f"{side}_hand"])
    joints[..., h, :] = hand
    joints[..., e, :] = joints[..., s, :] + 0.5 * (hand - joints[..., s, :]) + np.array([0.0, 0.0, -0.05 * shoulder_scale])


def poses(gesture: str, times, person: Person = Person(), rep: Repetition = Repetition()) -> np.ndarray:
    """Joint positions (n, 15, 3) at each of the n ``times`` (seconds into ``gesture``), without
    sensor noise: each time's pose is computed alone, element by element."""
    if gesture not in GESTURES:
        raise ValueError(f"unknown gesture {gesture!r}; known: {GESTURES}")
    return _poses(gesture, np.asarray(times, dtype=float).reshape(-1), person.height, person.reach, person.pace,
                  rep.amplitude, rep.target, rep.phase)


def _across_joints(x):
    """``x`` (a scalar, or an array shaped as the times) broadcast over the 15 joints."""
    return x if np.ndim(x) == 0 else x[..., None]


def _point(x, y, z) -> np.ndarray:
    """Points (..., 3) from coordinates that are scalars or arrays of one shape."""
    out = np.empty(np.shape(x) + (3,))
    out[..., 0], out[..., 1], out[..., 2] = x, y, z
    return out


def _poses(gesture: str, t: np.ndarray, height, reach, pace, amplitude, target, phase) -> np.ndarray:
    """:func:`poses` of many performances at once: joints shaped ``t.shape + (15, 3)``. The
    person's and the repetition's numbers are scalars or arrays broadcast against ``t`` (``target``
    with its 3 coordinates last); each element is computed as :func:`poses` computes it alone."""
    j = np.empty(t.shape + _BASE.shape)
    j[...] = _BASE
    j[..., 2] *= _across_joints(height)
    j[..., 1] *= _across_joints(0.9 + 0.1 * height)
    w = 2 * np.pi * pace
    a = amplitude
    if gesture == "idle":
        j[..., 1] += (0.01 * a * np.sin(0.3 * w * t + phase))[..., None]
    elif gesture == "lookAround":
        yaw = 0.9 * a * np.sin(0.5 * w * t + phase)  # head and shoulders turn side to side
        j[..., _J["head"], 1] += 0.3 * np.sin(yaw)
        j[..., _J["head"], 0] += 0.05 * (np.cos(yaw) - 1.0)
        for name in ("l_shoulder", "r_shoulder"):
            i = _J[name]
            x, y = j[..., i, 0].copy(), j[..., i, 1].copy()
            c, s_ = np.cos(0.25 * yaw), np.sin(0.25 * yaw)
            j[..., i, 0], j[..., i, 1] = c * x - s_ * y, s_ * x + c * y
    elif gesture in ("graspAttempt", "warnRobot"):
        reach_in = np.minimum(1.0, t * pace / 1.2)  # reach out over ~1.2 s, then hold
        if gesture == "graspAttempt":  # toward the product on the belt, bending slightly
            goal = _point(0.50 * reach, -0.18, 1.02 * height) + np.asarray(target)
            j[..., [_J["head"], _J["neck"]], 0] += (0.02 * reach_in)[..., None]
            lift = 0.04 * np.sin(2.0 * w * t) * (t * pace > 1.2)  # tries to lift
            zero = np.zeros_like(lift)
            goal = goal + np.stack([zero, zero, lift], axis=-1)
        else:  # stop gesture: arm up and forward, palm to the robot
            goal = _point(0.48 * reach, -0.20, 1.065 * height) + np.asarray(target)
        start = j[..., _J["r_hand"], :]
        _arm_to(j, "r", start + (reach_in * a)[..., None] * (goal - start))
    elif gesture == "walkAway":
        d = 0.9 * pace * t  # backs away from the belt
        j[..., 0] -= d[..., None]
        swing = 0.12 * np.sin(2.0 * w * t + phase)
        j[..., _J["l_foot"], 0] += swing
        j[..., _J["r_foot"], 0] -= swing
        j[..., _J["l_knee"], 0] += 0.5 * swing
        j[..., _J["r_knee"], 0] -= 0.5 * swing
    return j


def pose(gesture: str, t: float, person: Person = Person(), rep: Repetition = Repetition()) -> np.ndarray:
    """Joint positions (15, 3) at ``t`` seconds into ``gesture``, without sensor noise."""
    return poses(gesture, (t,), person, rep)[0]


@dataclass(frozen=True)
class HARConfig:
    """How the recognizer sees: frame rate, window, sensor noise; and how it was trained."""

    rate_hz: float = 10.0
    window_s: float = 1.0
    sensor_noise_m: float = 0.022  # calibrated on onset windows: 10.1 % overall error (1000/class), grasp↔warn 19 % each way
    train_per_class: int = 400
    train_seed: int = 20180305  # HRI 2018 opened on 5 March 2018
    ridge: float = 1e-3

    @property
    def frames(self) -> int:
        return max(2, int(round(self.rate_hz * self.window_s)))


def _clean_window(gesture: str, person: Person, rep: Repetition, start_s: float, config: HARConfig) -> np.ndarray:
    """Joints (frames, 15, 3) seen from ``start_s`` seconds into the gesture, without sensor noise."""
    return poses(gesture, start_s + np.arange(config.frames) / config.rate_hz, person, rep)


def features(joints: np.ndarray) -> np.ndarray:
    """Window features: mean and spread of each joint relative to the torso, and torso motion.
    ``joints`` is one window (frames, 15, 3) or a stack of them (n, frames, 15, 3): one row each."""
    joints = np.asarray(joints, dtype=float)
    if joints.ndim not in (3, 4) or joints.shape[-2:] != (len(JOINTS), 3):
        raise ValueError(f"expected joints shaped (frames, {len(JOINTS)}, 3) or a stack of them (n, frames, "
                         f"{len(JOINTS)}, 3), got {joints.shape}")
    torso = joints[..., _J["torso"], :]
    rel = joints - torso[..., None, :]
    lead = joints.shape[:-3]
    motion = torso[..., -1, :] - torso[..., 0, :]
    return np.concatenate([rel.mean(axis=-3).reshape(*lead, -1), rel.std(axis=-3).reshape(*lead, -1), motion,
                           torso[..., 2].mean(axis=-1)[..., None]], axis=-1)


def onset_phase(rng: np.random.Generator, config: HARConfig) -> float:
    """Where the first frame falls after a gesture's onset: anywhere within one sensor period."""
    return float(rng.uniform(0.0, 1.0 / config.rate_hz))


def sample_window(gesture: str, rng: np.random.Generator, config: HARConfig) -> np.ndarray:
    """A window as the loop sees it: the first ``window_s`` seconds of a gesture by a random
    person. The robot labels each step from its onset, so training and calibration use the same
    windows (later windows of a grasp and a stop gesture are easier to tell apart)."""
    clean, unit = _sample_parts(gesture, rng, config)
    return clean + config.sensor_noise_m * unit


def _sample_parts(gesture: str, rng: np.random.Generator, config: HARConfig) -> tuple[np.ndarray, np.ndarray]:
    """:func:`sample_window`'s draws: (the clean window, its unit noise); the window is clean + σ·unit
    (``rng.normal(0, σ)`` would draw the same numbers, σ times these)."""
    person, rep, start_s, unit = _draw(rng, config)
    return _clean_window(gesture, person, rep, start_s, config), unit


def _draw(rng: np.random.Generator, config: HARConfig) -> tuple[Person, Repetition, float, np.ndarray]:
    """One window's draws, in their order: (the person, the repetition, the first frame's time
    into the gesture, the unit noise shaped (frames, 15, 3))."""
    person, rep, start_s = Person.sample(rng), Repetition.sample(rng), onset_phase(rng, config)
    return person, rep, start_s, rng.normal(0.0, 1.0, (config.frames, len(JOINTS), 3))


@functools.lru_cache(maxsize=4)
def _windows(config: HARConfig, per_class: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``per_class`` sampled windows of each gesture in turn, from one generator of ``seed``, as
    (gesture indices, clean windows, unit noises), the windows stacked (n, frames, 15, 3) and
    read-only (they are cached). ``config`` has no sensor noise: the draws do not depend on it, so
    every noise level scales the same ones (common random numbers, e.g. for
    :func:`noise_for_error`'s bisection)."""
    rng = np.random.default_rng(seed)
    frames = np.arange(config.frames) / config.rate_hz
    truth, clean, unit = [], [], []

    def column(values):
        return np.array(values)[:, None]
    for k, gesture in enumerate(GESTURES):
        drawn = [_draw(rng, config) for _ in range(per_class)]  # the draws in sample_window's order
        people, reps = [d[0] for d in drawn], [d[1] for d in drawn]
        clean.append(_poses(gesture, column([d[2] for d in drawn]) + frames, column([p.height for p in people]),
                            column([p.reach for p in people]), column([p.pace for p in people]),
                            column([r.amplitude for r in reps]), np.array([r.target for r in reps])[:, None, :],
                            column([r.phase for r in reps])))
        unit += [d[3] for d in drawn]
        truth += [k] * per_class
    stacks = (np.array(truth), np.concatenate(clean), np.stack(unit))
    for a in stacks:
        a.flags.writeable = False
    return stacks


def _noisy_windows(config: HARConfig, per_class: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(gesture indices, windows stacked (n, frames, 15, 3)) of :func:`_windows` at ``config``'s
    sensor noise: the windows ``sample_window`` gives from one generator of ``seed``, drawn
    ``per_class`` per gesture in turn."""
    quiet, sigma = dataclasses.replace(config, sensor_noise_m=0.0), config.sensor_noise_m
    truth, clean, unit = _windows(quiet, per_class, seed)
    return truth, clean + sigma * unit


@dataclass(frozen=True)
class Recognition:
    gesture: str
    confidence: float


class GestureClassifier:
    """LDA over window features. ``oracle=True`` passes true gestures through (HAR out of the loop)."""

    def __init__(self, config: HARConfig = HARConfig(), oracle: bool = False):
        self.config, self.oracle = config, oracle
        if not oracle:
            self.means, self.precision, self.log_prior = _train(config)

    def classify(self, joints: np.ndarray, true_gesture: str | None = None) -> Recognition:
        if self.oracle:
            if true_gesture not in GESTURES:
                raise ValueError("the oracle recognizer needs the true gesture")
            return Recognition(true_gesture, 1.0)
        p = self._posteriors(features(joints)[None, :])[0]
        k = int(np.argmax(p))
        return Recognition(GESTURES[k], float(p[k]))

    def _posteriors(self, X: np.ndarray) -> np.ndarray:
        """P(gesture | features), a row per row of ``X``."""
        d = X[:, None, :] - self.means[None, :, :]
        log_like = -0.5 * np.einsum("nkj,nkj->nk", d @ self.precision, d) + self.log_prior
        p = np.exp(log_like - log_like.max(axis=1, keepdims=True))
        return p / p.sum(axis=1, keepdims=True)

    def confusion(self, per_class: int = 300, seed: int = 1) -> np.ndarray:
        """Row-normalised confusion matrix (true × predicted) on fresh synthetic windows."""
        truth, windows = _noisy_windows(self.config, per_class, seed)
        predicted = truth if self.oracle else np.argmax(self._posteriors(features(windows)), axis=1)
        m = np.zeros((len(GESTURES), len(GESTURES)))
        np.add.at(m, (truth, predicted), 1.0)
        return m / per_class


@functools.lru_cache(maxsize=8)
def _train(config: HARConfig):
    y, windows = _noisy_windows(config, config.train_per_class, config.train_seed)
    X = features(windows)
    means = np.stack([X[y == k].mean(axis=0) for k in range(len(GESTURES))])
    centred = X - means[y]
    cov = centred.T @ centred / (len(X) - len(GESTURES))
    cov += config.ridge * np.trace(cov) / cov.shape[0] * np.eye(cov.shape[0])
    return means, np.linalg.inv(cov), np.log(np.full(len(GESTURES), 1.0 / len(GESTURES)))


def overall_error(confusion: np.ndarray) -> float:
    return float(1.0 - np.mean(np.diag(confusion)))


@functools.lru_cache(maxsize=32)
def noise_for_error(target_error: float, per_class: int = 200, seed: int = 11, iterations: int = 10) -> float:
    """Sensor noise σ (m) at which the recognizer's overall error is ``target_error`` (bisection;
    the error grows with σ). 0 means the oracle; errors below the noiseless floor give σ = 0."""
    if not 0.0 <= target_error < 0.8:
        raise ValueError(f"target HAR error must be in [0, 0.8), got {target_error!r}")
    if target_error == 0.0:
        return 0.0

    def error(sigma):
        return overall_error(GestureClassifier(HARConfig(sensor_noise_m=sigma)).confusion(per_class, seed))

    low, high = 0.0, 0.4
    if error(high) < target_error:
        raise ValueError(f"HAR error {target_error:.0%} is not reachable with sensor noise up to {high} m")
    for _ in range(iterations):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if error(mid) < target_error else (low, mid)
    return 0.5 * (low + high)
