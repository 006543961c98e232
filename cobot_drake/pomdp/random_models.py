"""Random valid POMDPs and random belief walks over them, for the fuzz tests and the fuzz benchmark."""

from __future__ import annotations

import numpy as np

from .belief import ImpossibleObservation, Recovery, update
from .model import POMDP


def sparse_rows(rng, shape, zero_share):
    """Random probability rows over the last axis, some entries exactly 0 (never a whole row)."""
    x = rng.dirichlet(np.ones(shape[-1]), size=shape[:-1])
    mask = rng.random(shape) < zero_share
    mask[..., 0] &= ~np.all(mask, axis=-1)  # keep one entry of every row
    x = np.where(mask, 0.0, x)
    return x / x.sum(axis=-1, keepdims=True)


def random_pomdp(rng, S: int, A: int, Z: int, zero: float, reward_scale: float = 1.0, discount: float = 0.95,
                 terminal=()) -> POMDP:
    """A valid random POMDP with S states, A actions and Z observations, a share ``zero`` of
    its probabilities exactly 0 (so some observations are impossible), rewards N(0, scale)."""
    return POMDP.create(name="random", states=[f"s{i}" for i in range(S)], actions=[f"a{i}" for i in range(A)],
                        observations=[f"o{i}" for i in range(Z)], T=sparse_rows(rng, (A, S, S), zero),
                        O=sparse_rows(rng, (A, S, Z), zero), R=rng.normal(0, reward_scale, (A, S)), discount=discount,
                        initial_belief=sparse_rows(rng, (S,), zero), terminal_states=terminal)


def random_walk(model: POMDP, rng, steps: int, recovery=Recovery.RAISE) -> tuple[int, int]:
    """``steps`` updates with random actions and observations (not sampled from the model, so
    impossible ones come up); returns (updates, impossible observations). A belief that stops
    being a distribution raises ArithmeticError."""
    b, impossible = model.initial_belief.copy(), 0
    for _ in range(steps):
        a, o = int(rng.integers(model.n_actions)), int(rng.integers(model.n_observations))
        try:
            b2 = update(model, b, a, o, recovery)
        except ImpossibleObservation:
            impossible += 1
            continue
        if np.any(np.isnan(b2)) or np.any(b2 < 0) or abs(b2.sum() - 1.0) >= 1e-9:
            raise ArithmeticError(f"the belief after action {a}, observation {o} is not a distribution: {b2}")
        b = b2
    return steps, impossible
