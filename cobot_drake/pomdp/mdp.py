"""Value iteration for the fully observed model, and stochastic policies derived from it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import POMDP


class NotConverged(RuntimeError):
    """Value iteration hit its iteration cap before the tolerance."""


@dataclass(frozen=True)
class MDPSolution:
    values: np.ndarray  # V[s]
    q: np.ndarray  # Q[s, a]
    policy: np.ndarray  # greedy action per state
    iterations: int
    residual: float

    def softmax_policy(self, temperature: float) -> np.ndarray:
        """π(a|s) ∝ exp(Q(s,a)/temperature); temperature > 0."""
        if temperature <= 0:
            raise ValueError(f"softmax temperature must be > 0, got {temperature!r}")
        z = (self.q - self.q.max(axis=1, keepdims=True)) / temperature
        p = np.exp(z)
        return p / p.sum(axis=1, keepdims=True)

    def epsilon_greedy_policy(self, epsilon: float) -> np.ndarray:
        """Greedy action with probability 1-ε, otherwise uniform over all actions."""
        if not 0.0 <= epsilon <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {epsilon!r}")
        n_actions = self.q.shape[1]
        p = np.full(self.q.shape, epsilon / n_actions)
        p[np.arange(len(self.policy)), self.policy] += 1.0 - epsilon
        return p


def q_backup(model: POMDP, values: np.ndarray) -> np.ndarray:
    """Q[s, a] = Σ_s' T(s'|s,a) (R(s,a,s') + γ V(s'))."""
    q = model.expected_reward + model.discount * (model.T @ values)  # (A, S)
    q[:, model.terminal] = 0.0
    return q.T


def value_iteration(model: POMDP, tolerance: float = 1e-8, max_iterations: int = 100_000,
                    raise_on_cap: bool = True) -> MDPSolution:
    """Solve the fully observed MDP of ``model`` to a Bellman residual below ``tolerance``.

    Ties in the greedy policy go to the lowest action index (first in the model's list).
    """
    if model.discount >= 1.0 and not model.terminal.any():
        raise ValueError(f"model '{model.name}': undiscounted value iteration needs terminal states")
    values = np.zeros(model.n_states)
    residual = np.inf
    for iteration in range(1, max_iterations + 1):
        q = q_backup(model, values)
        new = q.max(axis=1)
        residual = float(np.max(np.abs(new - values)))
        values = new
        if residual < tolerance:
            break
    else:
        if raise_on_cap:
            raise NotConverged(
                f"model '{model.name}': value iteration residual {residual:.3g} after {max_iterations} iterations"
            )
    q = q_backup(model, values)
    return MDPSolution(values=values, q=q, policy=_greedy(q), iterations=iteration, residual=residual)


def _greedy(q: np.ndarray, atol: float = 1e-9) -> np.ndarray:
    best = q.max(axis=1, keepdims=True)
    return np.argmax(q >= best - atol, axis=1)


def blind_policy_values(model: POMDP) -> np.ndarray:
    """V_a[a, s]: value of repeating action ``a`` forever from ``s`` (each row is a lower bound).

    Solved exactly: (I - γ T_a) V_a = ER_a, with terminal states pinned to 0 (a sparse model by
    sparse LU on its rows: :meth:`.sparse.SparsePOMDP.blind_policy_values`).
    """
    if not isinstance(model, POMDP):  # a SparsePOMDP
        return model.blind_policy_values()
    S = model.n_states
    live = ~model.terminal
    values = np.zeros((model.n_actions, S))
    for a in range(model.n_actions):
        T_live = model.T[a][np.ix_(live, live)]
        system = np.eye(int(live.sum())) - model.discount * T_live
        try:
            values[a, live] = np.linalg.solve(system, model.expected_reward[a, live])
        except np.linalg.LinAlgError:
            raise ValueError(
                f"model '{model.name}': action '{model.actions[a]}' repeated forever has unbounded value "
                "(undiscounted model whose live states never reach a terminal state)"
            ) from None
    return values
