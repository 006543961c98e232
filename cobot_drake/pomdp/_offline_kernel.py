"""The offline solver's sawtooth upper bound compiled with numba, on the belief points' supports.

U(b) = b·V_c + min(0, min_i c_i(b) (v_i − p_i·V_c)), c_i(b) = min over the support of p_i of
b(s)/p_i(s): the bound of the dense :func:`cobot_drake.pomdp.offline._sawtooth` (up to the
rounding of b·V_c), but each point costs only its support, and stops at the first state the
belief does not hold (c_i = 0: that point cannot lower the bound).
"""

from __future__ import annotations

import numpy as np
from numba import njit


def row_starts(rows: np.ndarray, n_rows: int) -> np.ndarray:
    """CSR row starts (n_rows + 1) for entries whose row indices ``rows`` are sorted."""
    starts = np.zeros(n_rows + 1, np.int64)
    np.add.at(starts, rows + 1, 1)
    return np.cumsum(starts)


def csr_rows(table: np.ndarray):
    """The positive entries of ``table`` as CSR rows over all its leading axes (row r = the flat
    index of the leading indices): (row starts, columns, values)."""
    flat = table.reshape(-1, table.shape[-1])
    rows, cols = np.nonzero(flat > 0)
    return row_starts(rows, len(flat)), cols.astype(np.int64), flat[rows, cols]


def supports(points: np.ndarray):
    """The points' supports as CSR rows: (row starts, states, 1 / p_i(s))."""
    starts, states, probs = csr_rows(points)
    return starts, states, 1.0 / probs


@njit(cache=True)
def sawtooth(beliefs, corners, starts, states, inverse, drop, keep):
    """The sawtooth bound at each row of ``beliefs``; ``drop[i] = v_i − p_i·V_c``; only the
    points with ``keep[i]`` count."""
    n, S = beliefs.shape
    out = np.empty(n)
    for k in range(n):
        b = beliefs[k]
        base = 0.0
        for s in range(S):
            base += b[s] * corners[s]
        best = np.inf
        for i in range(drop.shape[0]):
            if not keep[i]:
                continue
            c = np.inf
            for j in range(starts[i], starts[i + 1]):
                r = b[states[j]] * inverse[j]
                if r < c:
                    c = r
                    if c == 0.0:
                        break
            v = c * drop[i]
            if v < best:
                best = v
        out[k] = min(base, base + best)  # base when no point counts (best = inf)
    return out


# -- belief steps and lower-bound backups on the beliefs' supports ---------------------------------
def transitions_csr(T: np.ndarray):
    """Every action's T_a as CSR rows over (a, s): (row starts (A·S + 1), next states, probabilities)."""
    return csr_rows(T)


@njit(cache=True)
def step_distribution(b, a, starts, states, probs, S):
    """b·T_a: the next-state distribution (dense), from the support of ``b``."""
    out = np.zeros(S)
    row = a * S
    for s in range(S):
        w = b[s]
        if w > 0.0:
            for j in range(starts[row + s], starts[row + s + 1]):
                out[states[j]] += w * probs[j]
    return out


@njit(cache=True)
def successors(b, a, starts, states, probs, o_starts, o_obs, o_probs, Z):
    """(P(o | b, a) for every o, the observations with P > 1e-12, their next beliefs as rows), on
    the next states' observation rows (``o_*``: :func:`observations_csr`)."""
    S = b.shape[0]
    nxt = step_distribution(b, a, starts, states, probs, S)
    row = a * S
    p = np.zeros(Z)
    for s in range(S):
        w = nxt[s]
        if w > 0.0:
            for k in range(o_starts[row + s], o_starts[row + s + 1]):
                p[o_obs[k]] += w * o_probs[k]
    live = np.flatnonzero(p > 1e-12)
    slot = np.full(Z, -1, np.int64)
    for k in range(live.shape[0]):
        slot[live[k]] = k
    beliefs = np.zeros((live.shape[0], S))
    for s in range(S):
        w = nxt[s]
        if w > 0.0:
            for k in range(o_starts[row + s], o_starts[row + s + 1]):
                i = slot[o_obs[k]]
                if i >= 0:
                    beliefs[i, s] = w * o_probs[k] / p[o_obs[k]]
    return p, live, beliefs


@njit(cache=True)
def lower_many(beliefs, alphas, n):
    """max over the first ``n`` alpha vectors of α·b, for each row b, on b's support.
    ``alphas`` is stored by state, (S, capacity): a state's entries of every vector are adjacent."""
    out = np.empty(beliefs.shape[0])
    S = beliefs.shape[1]
    values = np.empty(n)
    for r in range(beliefs.shape[0]):
        b = beliefs[r]
        values[:] = 0.0
        for s in range(S):
            w = b[s]
            if w > 0.0:
                for i in range(n):
                    values[i] += alphas[s, i] * w
        best = -np.inf
        for i in range(n):
            if values[i] > best:
                best = values[i]
        out[r] = best
    return out


@njit(cache=True)
def undominated(alphas, n, tolerance, first_new=0):
    """Which of the first ``n`` vectors to keep: in order, each kept vector removes every other kept
    one that is below it (+ ``tolerance``) everywhere. Compared state by state, stopping at the
    first state where the other is higher. The vectors before ``first_new`` are the survivors of
    an earlier call, none below another, so only pairs with a newer vector are compared: the
    same result at a fraction of the n² comparisons."""
    S = alphas.shape[0]
    keep = np.ones(n, np.bool_)
    for i in range(n):
        if not keep[i]:
            continue
        for j in range(n):
            if j == i or not keep[j] or (i < first_new and j < first_new):
                continue
            below = True
            for s in range(S):
                if alphas[s, j] > alphas[s, i] + tolerance:
                    below = False
                    break
            if below:
                keep[j] = False
    return keep


def observations_csr(O: np.ndarray):
    """Every (a, s')'s observations with P > 0, as CSR rows: (row starts, observations, probabilities)."""
    return csr_rows(O)


@njit(cache=True)
def backup_lower(b, alphas, n, starts, states, probs, o_starts, o_obs, o_probs, Z, expected_reward, discount,
                 terminal):
    """The point-based backup at ``b`` over the first ``n`` alpha vectors: (the best new vector,
    its action, its value at b). Per action, each observation takes the vector best at its
    (unnormalized) next belief, found on the next beliefs' support and the observations each
    next state can give (``o_*``: :func:`observations_csr`)."""
    A, S = expected_reward.shape
    best_value, best_action = -np.inf, 0
    best_alpha = np.zeros(S)
    reach = np.empty(S, np.int64)
    chosen = np.zeros(Z, np.int64)
    for a in range(A):
        nxt = step_distribution(b, a, starts, states, probs, S)
        m = 0
        for s in range(S):
            if nxt[s] > 0.0:
                reach[m] = s
                m += 1
        seen = np.zeros(Z, np.bool_)  # the observations possible from b under a
        for k in range(m):
            r = a * S + reach[k]
            for j in range(o_starts[r], o_starts[r + 1]):
                seen[o_obs[j]] = True
        acc = np.zeros((Z, n))  # α_i · P(s', o | b, a), by observation
        for k in range(m):
            s = reach[k]
            r = a * S + s
            for j in range(o_starts[r], o_starts[r + 1]):
                w = nxt[s] * o_probs[j]
                row = acc[o_obs[j]]
                for i in range(n):
                    row[i] += alphas[s, i] * w
        chosen[:] = 0
        for z in range(Z):
            if seen[z]:
                best = -np.inf
                for i in range(n):
                    if acc[z, i] > best:  # the first maximum
                        best, chosen[z] = acc[z, i], i
        vec = np.zeros(S)  # Σ_o O(o | s', a) α_o(s')
        for s in range(S):
            r = a * S + s
            for j in range(o_starts[r], o_starts[r + 1]):
                vec[s] += o_probs[j] * alphas[s, chosen[o_obs[j]]]
        alpha = np.empty(S)
        value = 0.0
        row = a * S
        for s in range(S):
            if terminal[s]:
                alpha[s] = 0.0
                continue
            future = 0.0
            for j in range(starts[row + s], starts[row + s + 1]):
                future += probs[j] * vec[states[j]]
            alpha[s] = expected_reward[a, s] + discount * future
            value += alpha[s] * b[s]
        if value > best_value:
            best_value, best_action = value, a
            best_alpha[:] = alpha
    return best_alpha, best_action, best_value


# -- initial bounds of a sparse model ----------------------------------------------------------------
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


def warm_up() -> None:
    """Compile (or load from numba's cache) every kernel for the solver's array types, so that no
    compilation runs inside a solve's time limit."""
    T = np.array([[[0.5, 0.5], [0.0, 1.0]]])
    O = np.array([[[1.0, 0.0], [0.5, 0.5]]])
    R, terminal, b = np.array([[1.0, 0.0]]), np.array([False, True]), np.array([0.5, 0.5])
    csr, obs = transitions_csr(T), observations_csr(O)
    alphas, keep = np.zeros((2, 2)), np.ones(1, dtype=np.bool_)
    undominated(alphas, 2, 1e-12, 0)
    successors(b, 0, *csr, *obs, 2)
    lower_many(b[None, :], alphas, 1)
    backup_lower(b, alphas, 1, *csr, *obs, 2, R, 0.9, terminal)
    sawtooth(b[None, :], np.ones(2), *supports(b[None, :]), np.zeros(1), keep)
    q = qmdp(*csr, R, 0.9, terminal, 1e-9, 10)
    fast_informed_bound(*csr, *obs, 2, R, 0.9, terminal, q, 1e-9, 10)
