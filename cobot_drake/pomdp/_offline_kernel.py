"""The offline solver's belief operations compiled with numba, on sparse beliefs.

A belief is a sparse row: its states in increasing order and their probabilities; a batch of
beliefs is CSR rows (row starts, states, probabilities). Every operation costs the support it
reads, never the model's state count, except the one new alpha vector a backup builds over every
state. Work arrays of S entries (``scratch``: zeros, ``mark``: False) are passed in and handed
back as they came.

The sawtooth upper bound: U(b) = b·V_c + min(0, min_i c_i(b) (v_i − p_i·V_c)), c_i(b) = min over
the support of p_i of b(s)/p_i(s) (:func:`sawtooth_rows`); each point costs only its support and
stops at the first state the belief does not hold (c_i = 0: that point cannot lower the bound).
Alpha vectors are stored as rows, (capacity, S).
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


def transitions_csr(T: np.ndarray):
    """Every action's T_a as CSR rows over (a, s): (row starts (A·S + 1), next states, probabilities)."""
    return csr_rows(T)


def observations_csr(O: np.ndarray):
    """Every (a, s')'s observations with P > 0, as CSR rows: (row starts, observations, probabilities)."""
    return csr_rows(O)


@njit(cache=True)
def step_distribution(b, a, starts, states, probs, S):
    """b·T_a: the next-state distribution (dense), from the support of a dense ``b``."""
    out = np.zeros(S)
    row = a * S
    for s in range(S):
        w = b[s]
        if w > 0.0:
            for j in range(starts[row + s], starts[row + s + 1]):
                out[states[j]] += w * probs[j]
    return out


@njit(cache=True)
def _step(b_states, b_probs, a, starts, states, probs, terminal, skip_terminal, scratch, mark):
    """b·T_a into ``scratch`` (from b's non-terminal states when ``skip_terminal``): the next
    states reached, in increasing order (``mark`` set at them; :func:`_clear` undoes both)."""
    S = scratch.shape[0]
    row = a * S
    size = 0
    for k in range(b_states.shape[0]):
        s = b_states[k]
        size += starts[row + s + 1] - starts[row + s]
    reached = np.empty(size, np.int64)
    m = 0
    for k in range(b_states.shape[0]):
        s, w = b_states[k], b_probs[k]
        if skip_terminal and terminal[s]:
            continue
        for j in range(starts[row + s], starts[row + s + 1]):
            t = states[j]
            if not mark[t]:
                mark[t] = True
                reached[m] = t
                m += 1
            scratch[t] += w * probs[j]
    return np.sort(reached[:m])


@njit(cache=True)
def _clear(reached, scratch, mark):
    for t in reached:
        scratch[t] = 0.0
        mark[t] = False


@njit(cache=True)
def _next_entries(b_states, b_probs, a, starts, states, probs, o_starts, o_obs, o_probs, Z, terminal, skip_terminal,
                  scratch, mark):
    """From b under action a (from b's non-terminal states only when ``skip_terminal``): the next
    states reached (increasing), the observations possible there (increasing), and each one's
    entries as CSR rows over them: (row starts, the next state's place in ``reached``,
    P(s', o | b, a)), the next states increasing within each row."""
    S = scratch.shape[0]
    row = a * S
    reached = _step(b_states, b_probs, a, starts, states, probs, terminal, skip_terminal, scratch, mark)
    count = np.zeros(Z, np.int64)
    for t in reached:
        for j in range(o_starts[row + t], o_starts[row + t + 1]):
            count[o_obs[j]] += 1
    live = np.flatnonzero(count)
    slot = np.full(Z, -1, np.int64)
    o_rows = np.zeros(live.shape[0] + 1, np.int64)
    for q in range(live.shape[0]):
        slot[live[q]] = q
        o_rows[q + 1] = o_rows[q] + count[live[q]]
    fill = o_rows[:-1].copy()
    place = np.empty(o_rows[-1], np.int64)
    weight = np.empty(o_rows[-1])
    for k in range(reached.shape[0]):
        t = reached[k]
        for j in range(o_starts[row + t], o_starts[row + t + 1]):
            q = slot[o_obs[j]]
            place[fill[q]], weight[fill[q]] = k, scratch[t] * o_probs[j]
            fill[q] += 1
    _clear(reached, scratch, mark)
    return reached, live, o_rows, place, weight


@njit(cache=True)
def successor_rows(b_states, b_probs, a, starts, states, probs, o_starts, o_obs, o_probs, Z, scratch, mark):
    """(P(o | b, a) for every o, the observations with P > 1e-12, their next beliefs as CSR rows
    (starts, states, probabilities)), on the next states' observation rows (``o_*``:
    :func:`observations_csr`)."""
    # every state of b steps (terminal ones too), so no terminal mask is read: ``mark`` stands in
    reached, possible, o_rows, place, weight = _next_entries(b_states, b_probs, a, starts, states, probs, o_starts,
                                                             o_obs, o_probs, Z, mark, False, scratch, mark)
    p = np.zeros(Z)
    for q in range(possible.shape[0]):
        for k in range(o_rows[q], o_rows[q + 1]):
            p[possible[q]] += weight[k]
    live = np.flatnonzero(p > 1e-12)
    out_starts = np.zeros(live.shape[0] + 1, np.int64)
    q = 0
    rows = np.empty(live.shape[0], np.int64)  # each live observation's row among the possible ones
    for i in range(live.shape[0]):
        while possible[q] != live[i]:
            q += 1
        rows[i] = q
        out_starts[i + 1] = out_starts[i] + o_rows[q + 1] - o_rows[q]
    out_states = np.empty(out_starts[-1], np.int64)
    out_probs = np.empty(out_starts[-1])
    for i in range(live.shape[0]):
        q, at = rows[i], out_starts[i]
        for k in range(o_rows[q], o_rows[q + 1]):
            out_states[at], out_probs[at] = reached[place[k]], weight[k] / p[live[i]]
            at += 1
    return p, live, out_starts, out_states, out_probs


@njit(cache=True)
def best_rows(starts, states, probs, alphas, n):
    """For each CSR row b: (max over the first ``n`` alpha vectors (rows of ``alphas``) of α·b,
    the first vector giving it)."""
    out = np.empty(starts.shape[0] - 1)
    which = np.zeros(starts.shape[0] - 1, np.int64)
    for r in range(starts.shape[0] - 1):
        best = -np.inf
        for i in range(n):
            v = 0.0
            for k in range(starts[r], starts[r + 1]):
                v += alphas[i, states[k]] * probs[k]
            if v > best:
                best, which[r] = v, i
        out[r] = best
    return out, which


def point_index(starts, states):
    """The points' order by their first (least) state, those first states in that order, and
    each point's last state: :func:`sawtooth_rows` reads only the points whose states lie within
    a belief's first and last state (any other has a state the belief does not hold: c_i = 0)."""
    first = states[starts[:-1]] if len(states) else np.zeros(len(starts) - 1, np.int64)
    last = states[np.maximum(starts[1:] - 1, 0)] if len(states) else first
    order = np.argsort(first, kind="stable").astype(np.int64)
    return first[order], order, last


@njit(cache=True)
def sawtooth_rows(starts, states, probs, corners, pt_starts, pt_states, inverse, drop, keep, first, order, last,
                  scratch):
    """The sawtooth bound at each CSR row; the points as CSR rows (``pt_starts``, ``pt_states``,
    ``inverse`` = 1 / p_i(s)) with their :func:`point_index` (``first``, ``order``, ``last``),
    ``drop[i] = v_i − p_i·V_c``; only the points with ``keep[i]`` count."""
    out = np.empty(starts.shape[0] - 1)
    for r in range(starts.shape[0] - 1):
        base = 0.0
        for k in range(starts[r], starts[r + 1]):
            scratch[states[k]] = probs[k]
            base += probs[k] * corners[states[k]]
        best = np.inf
        if starts[r + 1] > starts[r]:
            lo, hi = states[starts[r]], states[starts[r + 1] - 1]
            for n in range(np.searchsorted(first, lo), np.searchsorted(first, hi, side="right")):
                i = order[n]
                if not keep[i] or last[i] > hi:
                    continue
                c = np.inf
                for j in range(pt_starts[i], pt_starts[i + 1]):
                    v = scratch[pt_states[j]] * inverse[j]
                    if v < c:
                        c = v
                        if c == 0.0:
                            break
                v = c * drop[i]
                if v < best:
                    best = v
        out[r] = min(base, base + best)  # base when no point counts (best = inf)
        for k in range(starts[r], starts[r + 1]):
            scratch[states[k]] = 0.0
    return out


@njit(cache=True)
def _next_weights(b_states, b_probs, a, starts, states, probs, o_starts, o_obs, o_probs, Z, terminal, scratch,
                  mark):
    """From b under action a: the next states reached from b's non-terminal states (increasing),
    the observations possible there (increasing), and W[k, q] = P(s' = reached[k], o = live[q] | b, a)."""
    reached, live, o_rows, place, weight = _next_entries(b_states, b_probs, a, starts, states, probs, o_starts, o_obs,
                                                         o_probs, Z, terminal, True, scratch, mark)
    W = np.zeros((reached.shape[0], live.shape[0]))
    for q in range(live.shape[0]):
        for k in range(o_rows[q], o_rows[q + 1]):
            W[place[k], q] += weight[k]
    return reached, live, W


@njit(cache=True)
def backup_lower(b_states, b_probs, alphas, n, starts, states, probs, o_starts, o_obs, o_probs, Z,
                 expected_reward, discount, terminal, scratch, mark):
    """The point-based backup at the sparse belief b over the first ``n`` alpha vectors: (the best
    new vector, its action, its value at b). Per action, each observation takes the (first)
    vector best at its unnormalized next belief; the action's value at b follows from those
    choices (a terminal state's entry is 0), and only the best action's vector is built over
    every state. The actions that reach the same next states (a model's sensing actions leave
    the state as it is) share one gather of the vectors' entries there and one matrix product."""
    A, S = expected_reward.shape
    reached_of, live_of, weights_of = [], [], []
    group = np.empty(A, np.int64)  # the first action reaching the same next states
    for a in range(A):
        reached, live, W = _next_weights(b_states, b_probs, a, starts, states, probs, o_starts, o_obs, o_probs, Z,
                                         terminal, scratch, mark)
        reached_of.append(reached)
        live_of.append(live)
        weights_of.append(W)
        group[a] = a
        for c in range(a):
            if group[c] == c and reached_of[c].shape[0] == reached.shape[0] and np.all(reached_of[c] == reached):
                group[a] = c
                break
    values = np.empty(A)
    chosen = np.zeros((A, Z), np.int64)
    for g in range(A):
        if group[g] != g:
            continue
        reached = reached_of[g]
        columns = 0
        for a in range(g, A):
            if group[a] == g:
                columns += live_of[a].shape[0]
        Wg = np.zeros((reached.shape[0], columns))
        at = 0
        for a in range(g, A):
            if group[a] == g:
                Wg[:, at:at + live_of[a].shape[0]] = weights_of[a]
                at += live_of[a].shape[0]
        acc = np.zeros((n, columns))  # α_i · P(s', o | b, a) for every (a, o) of the group
        if columns > 0 and reached.shape[0] > 0:
            G = np.empty((n, reached.shape[0]))  # the vectors' entries at the next states
            for i in range(n):
                for k in range(reached.shape[0]):
                    G[i, k] = alphas[i, reached[k]]
            acc = np.dot(G, Wg)
        at = 0
        for a in range(g, A):
            if group[a] != g:
                continue
            future = 0.0
            for q in range(live_of[a].shape[0]):
                best, which = -np.inf, 0
                for i in range(n):
                    if acc[i, at + q] > best:  # the first maximum
                        best, which = acc[i, at + q], i
                chosen[a, live_of[a][q]] = which
                future += best
            at += live_of[a].shape[0]
            value = discount * future
            for k in range(b_states.shape[0]):
                if not terminal[b_states[k]]:
                    value += b_probs[k] * expected_reward[a, b_states[k]]
            values[a] = value
    best_action = 0
    for a in range(1, A):
        if values[a] > values[best_action]:  # the first maximum
            best_action = a
    a = best_action
    vec = np.zeros(S)  # Σ_o O(o | s', a) α_o(s')
    for s in range(S):
        r = a * S + s
        for j in range(o_starts[r], o_starts[r + 1]):
            vec[s] += o_probs[j] * alphas[chosen[a, o_obs[j]], s]
    alpha = np.empty(S)
    row = a * S
    for s in range(S):
        if terminal[s]:
            alpha[s] = 0.0
            continue
        future = 0.0
        for j in range(starts[row + s], starts[row + s + 1]):
            future += probs[j] * vec[states[j]]
        alpha[s] = expected_reward[a, s] + discount * future
    value = 0.0
    for k in range(b_states.shape[0]):
        value += alpha[b_states[k]] * b_probs[k]
    return alpha, best_action, value


def warm_up() -> None:
    """Compile (or load from numba's cache) every kernel for the solver's array types (these and
    :mod:`._bound_kernel`'s), so that no compilation runs inside a solve's time limit."""
    from ._bound_kernel import fast_informed_bound, qmdp
    T = np.array([[[0.5, 0.5], [0.0, 1.0]]])
    O = np.array([[[1.0, 0.0], [0.5, 0.5]]])
    R, terminal = np.array([[1.0, 0.0]]), np.array([False, True])
    b_states, b_probs = np.array([0, 1], np.int64), np.array([0.5, 0.5])
    one = np.array([0, 2], np.int64)
    csr, obs = transitions_csr(T), observations_csr(O)
    alphas, keep = np.zeros((2, 2)), np.ones(1, dtype=np.bool_)
    scratch, mark = np.zeros(2), np.zeros(2, np.bool_)
    successor_rows(b_states, b_probs, 0, *csr, *obs, 2, scratch, mark)
    best_rows(one, b_states, b_probs, alphas, 1)
    backup_lower(b_states, b_probs, alphas, 1, *csr, *obs, 2, R, 0.9, terminal, scratch, mark)
    sawtooth_rows(one, b_states, b_probs, np.ones(2), one, b_states, 1.0 / b_probs, np.zeros(1), keep,
                  *point_index(one, b_states), scratch)
    q = qmdp(*csr, R, 0.9, terminal, 1e-9, 10)
    fast_informed_bound(*csr, *obs, 2, R, 0.9, terminal, q, 1e-9, 10)
