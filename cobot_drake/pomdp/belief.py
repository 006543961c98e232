"""Belief updates over a discrete POMDP: the exact Bayes filter b'(s') ∝ O(o|s',a) Σ_s T(s'|s,a) b(s)
(:func:`update`), and the :class:`BeliefUpdater` seam a robot is given one through: the exact
filter (:class:`ExactUpdater`) or a particle filter (:class:`.planning.ParticleUpdater`)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Protocol, runtime_checkable

import numpy as np

from .model import POMDP


class ImpossibleObservation(ValueError):
    """The observation has zero probability under the current belief and action."""

    def __init__(self, model: POMDP, action: int, observation: int):
        super().__init__(
            f"model '{model.name}': observation '{model.observations[observation]}' has zero probability "
            f"after action '{model.actions[action]}' from the current belief"
        )
        self.action = action
        self.observation = observation


class Recovery(str, Enum):
    """What to do when an observation is impossible under the belief.

    * ``RAISE`` -- raise :class:`ImpossibleObservation` (the default: a model mismatch is a bug
      until shown otherwise).
    * ``LIKELIHOOD`` -- restart from the observation's likelihood, b'(s') ∝ O(o|s',a): the belief
      a filter would hold after a uniform prior. Raises if even that is all zero.
    """

    RAISE = "raise"
    LIKELIHOOD = "likelihood"


def predict(model: POMDP, belief: np.ndarray, action: int) -> np.ndarray:
    """Predicted next-state distribution Σ_s T(s'|s,a) b(s)."""
    return belief @ model.T[action]


def observation_probabilities(model: POMDP, belief: np.ndarray, action: int) -> np.ndarray:
    """P(o | b, a) for every observation."""
    return predict(model, belief, action) @ model.O[action]


def update(model: POMDP, belief: np.ndarray, action: int, observation: int,
           recovery: Recovery | str = Recovery.RAISE, transition: bool = True) -> np.ndarray:
    """One filter step (on a dense model's tables or a sparse model's rows); never returns NaN. ``transition=False`` only weighs ``belief`` by the
    observation (the first observation of an episode is of the initial state itself)."""
    if not isinstance(model, POMDP):  # a SparsePOMDP: its rows, not dense tables
        prior = model.step(belief, action) if transition else belief
        likelihood = model.observation_likelihood(action, observation)
    else:
        prior = predict(model, belief, action) if transition else belief
        likelihood = model.O[action][:, observation]
    unnormalized = likelihood * prior
    total = unnormalized.sum()
    if total > 0.0:
        return unnormalized / total
    if Recovery(recovery) is Recovery.LIKELIHOOD:
        if likelihood.sum() > 0.0:
            return likelihood / likelihood.sum()
    raise ImpossibleObservation(model, action, observation)


@runtime_checkable
class BeliefUpdater(Protocol):
    """How a robot folds one observation into its belief over the model's states (pomdp_py's belief
    update, POMDPs.jl's ``Updater``). The belief is a distribution over ``model.states`` either way."""

    def update(self, model: POMDP, belief: np.ndarray, action: int, observation: int,
               transition: bool = True) -> np.ndarray:
        """The belief after ``action`` and ``observation`` (``transition=False``: ``belief`` is
        already of the state observed, so only the observation is weighed in)."""


@dataclass(frozen=True)
class ExactUpdater:
    """The exact Bayes filter (:func:`update`)."""

    recovery: Recovery = Recovery.RAISE

    def update(self, model: POMDP, belief: np.ndarray, action: int, observation: int,
               transition: bool = True) -> np.ndarray:
        return update(model, belief, action, observation, self.recovery, transition)

