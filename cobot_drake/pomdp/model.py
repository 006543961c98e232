"""Discrete POMDP (and MDP, its fully observable case) as validated numpy tables.

Conventions, used by every solver in this package:

* ``T[a, s, s']`` -- transition probability,
* ``O[a, s', o]`` -- probability of observing ``o`` after taking ``a`` and landing in ``s'``,
* ``R[a, s, s']`` -- reward; ``R(s, a)`` and ``R(a, s')`` models are broadcast into it,
* ``initial_belief[s]`` and ``discount``.

Terminal states are absorbing with zero reward; solvers treat their value as exactly 0.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

log = logging.getLogger(__name__)

ROW_TOLERANCE = 1e-6

# The largest model the engine accepts: its dense tables T, O, R and R's expectation (float64) may
# take this many bytes together. Building them takes about twice that at the peak (the tables and
# one working copy), so the default of 512 MiB keeps a run under its 2 GiB. Set
# COBOT_DRAKE_MAX_MODEL_MIB to change it (a larger machine, or a deliberately small limit).
DEFAULT_MAX_MODEL_MIB = 512


def max_model_bytes() -> int:
    import os
    raw = os.environ.get("COBOT_DRAKE_MAX_MODEL_MIB")
    try:
        mib = float(raw) if raw else DEFAULT_MAX_MODEL_MIB
    except ValueError:
        raise ModelError(f"COBOT_DRAKE_MAX_MODEL_MIB must be a number of MiB, got {raw!r}") from None
    return int(mib * 2 ** 20)


def model_bytes(states: int, actions: int, observations: int) -> int:
    """Bytes of a model's dense float64 tables: T and R (A·S·S each), O (A·S·Z), E[R] (A·S)."""
    return 8 * actions * states * (2 * states + observations + 1)


def check_model_size(name: str, states: int, actions: int, observations: int) -> None:
    """Refuse, before anything is allocated, a model whose dense tables exceed :func:`max_model_bytes`."""
    need, limit = model_bytes(states, actions, observations), max_model_bytes()
    if need > limit:
        raise ModelError(f"model '{name}': {states} states x {actions} actions x {observations} observations need "
                         f"{need / 2 ** 20:,.0f} MiB of dense tables, over the limit of {limit / 2 ** 20:,.0f} MiB "
                         f"(COBOT_DRAKE_MAX_MODEL_MIB); this engine stores T, O and R densely")


class ModelError(ValueError):
    """A model table is malformed; the message names model, table, action and row."""


def _as_names(names: Sequence[str], kind: str, model: str) -> tuple[str, ...]:
    names = tuple(str(n) for n in names)
    if not names:
        raise ModelError(f"model '{model}': no {kind} given")
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise ModelError(f"model '{model}': duplicate {kind} names {dup}")
    return names


class ModelSizes:
    """``n_states``, ``n_actions`` and ``n_observations`` of a model with ``states``, ``actions``
    and ``observations`` name tuples (dense and sparse models alike)."""

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_actions(self) -> int:
        return len(self.actions)

    @property
    def n_observations(self) -> int:
        return len(self.observations)


@dataclass(frozen=True, eq=False)
class POMDP(ModelSizes):
    """A finite POMDP with named states, actions and observations.

    Build it with :meth:`create`, which validates every table; the dataclass fields are
    read-only numpy arrays afterwards.
    """

    name: str
    states: tuple[str, ...]
    actions: tuple[str, ...]
    observations: tuple[str, ...]
    T: np.ndarray
    O: np.ndarray
    R: np.ndarray
    discount: float
    initial_belief: np.ndarray
    terminal: np.ndarray  # bool mask over states
    fully_observable: bool = False
    expected_reward: np.ndarray = field(init=False, repr=False)  # ER[a, s]

    @classmethod
    def create(
        cls,
        *,
        name: str,
        states: Sequence[str],
        actions: Sequence[str],
        observations: Sequence[str] | None,
        T,
        O=None,
        R=None,
        discount: float,
        initial_belief=None,
        terminal_states: Sequence[str] = (),
        normalize: bool = False,
        fully_observable: bool = False,
    ) -> "POMDP":
        """Validate and assemble a model.

        ``R`` may be shaped (A, S, S) for R(s, a, s'), (A, S) for R(s, a), or given via
        :func:`reward_on_next_state` for R(a, s'). ``O=None`` with ``observations=None``
        makes a fully observable MDP whose observation is the next state.
        ``normalize=True`` rescales rows that do not sum to one (each fix logged); without it
        such a row is an error. Terminal states are made absorbing with zero reward.
        """
        states = _as_names(states, "state", name)
        actions = _as_names(actions, "action", name)
        S, A = len(states), len(actions)
        check_model_size(name, S, A, S if observations is None else len(observations))
        if observations is None:
            if O is not None:
                raise ModelError(f"model '{name}': an observation table needs observation names")
            observations = states
            O = np.broadcast_to(np.eye(S), (A, S, S)).copy()
            fully_observable = True
        observations = _as_names(observations, "observation", name)
        Z = len(observations)
        _check_discount(name, discount)

        T = _table(name, "T", T, (A, S, S))
        O = _table(name, "O", O, (A, S, Z))
        if R is None:
            R = np.zeros((A, S, S))
        R = np.asarray(R, dtype=float)
        if R.shape == (A, S):
            R = np.repeat(R[:, :, None], S, axis=2)
        if R.shape != (A, S, S):
            raise ModelError(
                f"model '{name}': table R has shape {R.shape}, expected {(A, S, S)} or {(A, S)}"
            )
        if not np.all(np.isfinite(R)):
            raise ModelError(f"model '{name}': table R has non-finite entries")
        if initial_belief is None:
            initial_belief = np.zeros(S)
            initial_belief[0] = 1.0
        b0 = np.asarray(initial_belief, dtype=float).reshape(-1)
        if b0.shape != (S,):
            raise ModelError(f"model '{name}': initial belief has {b0.size} entries, expected {S}")

        _check_rows(name, "T", T, actions, states, normalize)
        _check_rows(name, "O", O, actions, states, normalize, row_kind="next state")
        b0 = _check_distribution(name, "initial belief", b0, normalize)

        terminal = _terminal_mask(name, states, terminal_states)
        if terminal.any():
            T = T.copy()
            R = R.copy()
            for s in np.flatnonzero(terminal):
                T[:, s, :] = 0.0
                T[:, s, s] = 1.0
                R[:, s, :] = 0.0

        model = cls(
            name=name,
            states=states,
            actions=actions,
            observations=observations,
            T=T,
            O=O,
            R=R,
            discount=float(discount),
            initial_belief=b0,
            terminal=terminal,
            fully_observable=bool(fully_observable),
        )
        object.__setattr__(model, "expected_reward", np.einsum("ast,ast->as", T, R))
        for arr in (model.T, model.O, model.R, model.initial_belief, model.terminal, model.expected_reward):
            arr.setflags(write=False)
        return model

    # --- names -------------------------------------------------------------------------
    def state_index(self, name: str) -> int:
        return _index(self.states, name, "state", self.name)

    def action_index(self, name: str) -> int:
        return _index(self.actions, name, "action", self.name)

    def observation_index(self, name: str) -> int:
        return _index(self.observations, name, "observation", self.name)

    @property
    def reward_range(self) -> tuple[float, float]:
        live = ~self.terminal
        r = self.R[:, live, :]
        return float(r.min()), float(r.max())

    def implicit_terminal_states(self) -> tuple[str, ...]:
        """The states this model's own numbers make terminal: absorbing, with zero reward, under
        every action (how DESPOT recognises a terminal state)."""
        idx = np.arange(self.n_states)
        absorbing = np.all(self.T[:, idx, idx] == 1.0, axis=0)
        rewardless = np.all(self.R[:, idx, idx] == 0.0, axis=0)
        return tuple(self.states[i] for i in np.flatnonzero(absorbing & rewardless))

    def with_terminal_states(self, names: Sequence[str]) -> "POMDP":
        """A copy of this model in which ``names`` are absorbing, zero-reward states."""
        return self.with_tables(terminal_states=tuple(names))

    def with_tables(self, T=None, R=None, terminal_states: Sequence[str] | None = None) -> "POMDP":
        """A copy of this model, validated as any, with ``T``, ``R`` or the terminal states replaced
        (each kept where not given)."""
        return POMDP.create(
            name=self.name,
            states=self.states,
            actions=self.actions,
            observations=self.observations,
            T=self.T if T is None else T,
            O=self.O,
            R=self.R if R is None else R,
            discount=self.discount,
            initial_belief=self.initial_belief,
            terminal_states=tuple(s for s, t in zip(self.states, self.terminal) if t)
            if terminal_states is None else terminal_states,
            fully_observable=self.fully_observable,
        )

    def __repr__(self) -> str:  # numpy arrays make the dataclass repr unreadable
        return (
            f"POMDP({self.name!r}, {self.n_states} states, {self.n_actions} actions, "
            f"{self.n_observations} observations, discount={self.discount})"
        )


def reward_on_next_state(R_as_next) -> np.ndarray:
    """Broadcast an R(a, s') table of shape (A, S) to the (A, S, S) layout."""
    r = np.asarray(R_as_next, dtype=float)
    return np.repeat(r[:, None, :], r.shape[1], axis=1)


def _index(names: tuple[str, ...], name: str, kind: str, model: str) -> int:
    try:
        return names.index(name)
    except ValueError:
        raise ModelError(f"model '{model}': unknown {kind} '{name}'; known: {list(names)}") from None


def _check_discount(model: str, discount) -> float:
    if not (0.0 < float(discount) <= 1.0):
        raise ModelError(f"model '{model}': discount must be in (0, 1], got {discount!r}")
    return float(discount)


def _terminal_mask(model: str, states: tuple[str, ...], terminal_states) -> np.ndarray:
    """The terminal states named in ``terminal_states`` as a mask over ``states``."""
    unknown = [t for t in terminal_states if t not in states]
    if unknown:
        shown = ", ".join(states[:8]) + (f", ... ({len(states)} in all)" if len(states) > 8 else "")
        raise ModelError(f"model '{model}': unknown terminal state(s) {unknown}; states are {shown}")
    terminal = np.zeros(len(states), dtype=bool)
    for t in terminal_states:
        terminal[states.index(t)] = True
    return terminal


def _table(model: str, table: str, value, shape) -> np.ndarray:
    if value is None:
        raise ModelError(f"model '{model}': table {table} is missing")
    arr = np.array(value, dtype=float)
    if arr.shape != shape:
        raise ModelError(f"model '{model}': table {table} has shape {arr.shape}, expected {shape}")
    if not np.all(np.isfinite(arr)):
        raise ModelError(f"model '{model}': table {table} has non-finite entries")
    neg = np.argwhere(arr < 0)
    if neg.size:
        a, s, k = neg[0]
        raise ModelError(
            f"model '{model}': table {table}, action index {a}, row {s}: negative entry {arr[a, s, k]!r} at column {k}"
        )
    return arr


def _check_rows(model, table, arr, actions, states, normalize, row_kind="state"):
    sums = arr.sum(axis=2)
    bad = np.argwhere(np.abs(sums - 1.0) > ROW_TOLERANCE)
    for a, s in bad:
        msg = (
            f"model '{model}': table {table}, action '{actions[a]}', {row_kind} '{states[s]}': "
            f"row sums to {sums[a, s]:.9g}, not 1"
        )
        if not normalize or sums[a, s] <= 0:
            raise ModelError(msg + ("" if not normalize else " (cannot normalize an all-zero row)"))
        log.warning("%s; normalized (normalize=True)", msg)
        arr[a, s] /= sums[a, s]


def _check_distribution(model, what, vec, normalize):
    if np.any(vec < 0):
        raise ModelError(f"model '{model}': {what} has negative entries")
    total = vec.sum()
    if abs(total - 1.0) > ROW_TOLERANCE:
        msg = f"model '{model}': {what} sums to {total:.9g}, not 1"
        if not normalize or total <= 0:
            raise ModelError(msg)
        log.warning("%s; normalized (normalize=True)", msg)
        vec = vec / total
    return vec
