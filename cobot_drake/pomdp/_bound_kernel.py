"""The initial upper bounds of a sparse model compiled with numba: Q_MDP and the fast informed
bound (FIB), iterated on the CSR transition and observation rows (as :mod:`._offline_kernel`
reads them). The offline solver starts from them, and a sparse model's MDP values are Q_MDP's."""

from __future__ import annotations

import numpy as np
from numba import njit


def qmdp(starts, states, probs, expected_reward, discount, terminal, tolerance, max_iterations):
    """Q_MDP[a, s] on the CSR transitions, by value iteration from 0: :func:`fast_informed_bound`
    with the next state observed (no observation rows)."""
    none = np.zeros(0, np.int64)
    return fast_informed_bound(starts, states, probs, none, none, np.zeros(0), 0, expected_reward, discount,
                               terminal, np.zeros(expected_reward.shape), tolerance, max_iterations)


@njit(cache=True)
def fast_informed_bound(starts, states, probs, o_starts, o_obs, o_probs, Z, expected_reward, discount, terminal,
                        q, tolerance, max_iterations):
    """FIB Q[a, s] = R(s, a) + γ Σ_o max_a' Σ_s' T(s'|s, a) O(o|s', a) Q[a', s'] (Hauskrecht 2000), iterated
    from ``q`` (Q_MDP, an upper bound: each iterate stays one) on the sparse rows. With no
    observation rows (``o_starts`` empty) the next state is observed: Q_MDP by value iteration,
    Σ_s' T(s'|s, a) max_a' Q[a', s'], the max taken once per state and sweep (the same numbers as
    an identity observation row per (a, s'), whose max over a' of T·Q is T·max Q exactly: rounding
    is monotone; at 1/A of its work)."""
    A, S = expected_reward.shape
    observed = o_starts.shape[0] == 0
    acc = np.zeros((Z, A))
    touched = np.zeros(Z, np.bool_)
    seen = np.empty(Z, np.int64)  # the observations touched in this row, in order
    new = np.empty((A, S))
    v = np.empty(S if observed else 0)
    for _ in range(max_iterations):
        if observed:
            for t in range(S):
                best = q[0, t]
                for b in range(1, A):
                    if q[b, t] > best:
                        best = q[b, t]
                v[t] = best
        change = 0.0
        for a in range(A):
            row = a * S
            for s in range(S):
                if terminal[s]:
                    new[a, s] = 0.0
                    continue
                if observed:
                    f = 0.0
                    for j in range(starts[row + s], starts[row + s + 1]):
                        f += probs[j] * v[states[j]]
                    new[a, s] = expected_reward[a, s] + discount * f
                    change = max(change, abs(new[a, s] - q[a, s]))
                    continue
                n_seen = 0
                for j in range(starts[row + s], starts[row + s + 1]):
                    t, p = states[j], probs[j]
                    r = row + t
                    for k in range(o_starts[r], o_starts[r + 1]):
                        z = o_obs[k]
                        if not touched[z]:
                            touched[z] = True
                            seen[n_seen] = z
                            n_seen += 1
                        w = p * o_probs[k]
                        for b in range(A):
                            acc[z, b] += w * q[b, t]
                f = 0.0
                for m in range(n_seen):
                    z = seen[m]
                    best = acc[z, 0]
                    for b in range(1, A):
                        if acc[z, b] > best:
                            best = acc[z, b]
                    f += best
                    touched[z] = False
                    acc[z, :] = 0.0
                new[a, s] = expected_reward[a, s] + discount * f
                change = max(change, abs(new[a, s] - q[a, s]))
        q[:, :] = new
        if change < tolerance:
            break
    return q
