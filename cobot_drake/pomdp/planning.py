"""What every planner returns, and the belief inputs planners accept."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .belief import ImpossibleObservation, Recovery
from .model import POMDP


@dataclass(frozen=True)
class SearchStats:
    trials: int  # search trials (DESPOT), simulations (POMCP) or 0 (offline policy)
    nodes: int  # belief nodes in the search tree, or alpha vectors for an offline policy
    lower: float | None  # bound (or, for POMCP, value estimate) at the root
    upper: float | None
    elapsed_s: float


@dataclass(frozen=True)
class PlanResult:
    action: int
    planned_actions: tuple[int, ...]  # best branch, starting with ``action``
    stats: SearchStats


class Planner(Protocol):
    model: POMDP

    def plan(self, belief) -> PlanResult: ...


class ParticleBelief:
    """Weighted particles of states, filtered by sampling T and weighting by O.

    Resamples when the effective sample size drops below half. If every particle becomes
    impossible, ``recovery`` decides: raise, or redraw particles from the observation likelihood.
    """

    def __init__(self, model: POMDP, n_particles: int, rng: np.random.Generator,
                 belief=None, recovery: Recovery | str = Recovery.RAISE):
        self.model, self.n, self.rng, self.recovery = model, int(n_particles), rng, Recovery(recovery)
        b = model.initial_belief if belief is None else as_distribution(model, belief)
        self.states = rng.choice(model.n_states, size=self.n, p=b)
        self.weights = np.full(self.n, 1.0 / self.n)

    def probabilities(self) -> np.ndarray:
        return np.bincount(self.states, weights=self.weights, minlength=self.model.n_states)

    def sample(self, rng: np.random.Generator, size: int) -> np.ndarray:
        return self.states[rng.choice(self.n, size=size, p=self.weights)]

    def update(self, action: int, observation: int, transition: bool = True) -> None:
        """Move each particle by T( · | s, a) (``transition=False``: they are already of the state
        observed) and weigh it by O(o | s', a)."""
        m = self.model
        if transition:
            cum = np.cumsum(m.T[action][self.states], axis=1)
            nxt = np.minimum((cum < self.rng.random(self.n)[:, None]).sum(axis=1), m.n_states - 1)
        else:
            nxt = self.states
        w = self.weights * m.O[action][nxt, observation]
        if w.sum() <= 0.0:
            likelihood = m.O[action][:, observation]
            if self.recovery is Recovery.RAISE or likelihood.sum() <= 0.0:
                raise ImpossibleObservation(m, action, observation)
            self.states = self.rng.choice(m.n_states, size=self.n, p=likelihood / likelihood.sum())
            self.weights = np.full(self.n, 1.0 / self.n)
            return
        w = w / w.sum()
        self.states = nxt
        if 1.0 / np.sum(w * w) < self.n / 2:
            self.states = self.states[self.rng.choice(self.n, size=self.n, p=w)]
            w = np.full(self.n, 1.0 / self.n)
        self.weights = w



@dataclass
class ParticleUpdater:
    """The particle filter as a :class:`.belief.BeliefUpdater`: ``n`` particles drawn from the
    belief, filtered by :class:`ParticleBelief`, their weighted histogram the new belief."""

    n: int
    rng: np.random.Generator
    recovery: Recovery = Recovery.RAISE

    def __post_init__(self):
        if isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 1:
            raise ValueError(f"a particle filter needs at least one particle, got {self.n!r}")

    def update(self, model: POMDP, belief: np.ndarray, action: int, observation: int,
               transition: bool = True) -> np.ndarray:
        particles = ParticleBelief(model, self.n, self.rng, belief, self.recovery)
        particles.update(action, observation, transition)
        return particles.probabilities()


def as_distribution(model: POMDP, belief) -> np.ndarray:
    """A probability vector over ``model``'s states from a vector or a :class:`ParticleBelief`."""
    if isinstance(belief, ParticleBelief):
        return belief.probabilities()
    b = np.asarray(belief, dtype=float)
    if b.shape != (model.n_states,) or np.any(b < 0) or abs(b.sum() - 1.0) > 1e-6:
        raise ValueError(f"model '{model.name}': a belief must be {model.n_states} probabilities summing to 1")
    return b


def sample_states(model: POMDP, belief, rng: np.random.Generator, size: int) -> np.ndarray:
    if isinstance(belief, ParticleBelief):
        return belief.sample(rng, size)
    return rng.choice(model.n_states, size=size, p=as_distribution(model, belief))
