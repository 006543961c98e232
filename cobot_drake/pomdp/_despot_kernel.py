"""DESPOT's search compiled with numba: the trials' descent, the node expansions and the backups
run on a tree held in flat arrays (:class:`ArrayTree`), for the default bounds.

The numbers are those of the plain Python search (``DESPOT(..., compiled=False)``) bit for bit
(``tests/pomdp/test_despot_kernel.py`` compares whole trees): sampling counts the cumulative
entries below the scenario's uniform number, as ``(cum < u).sum()`` does (on a sparse model's
rows, over their entries); children keep the
particles' order (a stable counting sort); every sum is added up in numpy's order, its pairwise
summation (:func:`pairwise_sum`) where numpy sums a contiguous run, a running total where it
reduces a Fortran-ordered array, and the children's bounds one after another in observation order;
every max and min keeps the first of equal values, as Python's do. So a search stays the same
function of its seed.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _count_below(row, u):
    """How many entries of the nondecreasing ``row`` are below ``u`` (``(row < u).sum()``)."""
    lo, hi = 0, row.shape[0]
    while lo < hi:  # the first index whose entry is >= u
        mid = (lo + hi) // 2
        if row[mid] < u:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True)
def _draw(starts, cols, cum, r, width, u):
    """Row ``r``'s draw for the uniform number ``u``: (its column, its entry's index). Dense rows
    (``starts`` empty) are ``width`` entries each, column = position, drawn as ``(row < u).sum()``
    (the last column for a ``u`` past the row's total); sparse rows (CSR, ``cum`` the running
    total within each row) are drawn the same way over their entries."""
    if starts.shape[0] == 0:
        lo = r * width
        j = min(_count_below(cum[lo:lo + width], u), width - 1)
        return j, lo + j
    lo, hi = starts[r], starts[r + 1]
    j = min(_count_below(cum[lo:hi], u), hi - lo - 1)
    return cols[lo + j], lo + j


@njit(cache=True)
def row_running_totals(starts, probabilities):
    """Each CSR row's running total of its probabilities, summed in order within the row (as
    ``np.cumsum`` of the row)."""
    out = np.empty(probabilities.shape[0])
    for r in range(starts.shape[0] - 1):
        total = 0.0
        for j in range(starts[r], starts[r + 1]):
            total += probabilities[j]
            out[j] = total
    return out


@njit(cache=True)
def _block_sum(a, lo, n):
    """numpy's pairwise summation of at most 128 terms: below 8 a running sum from 0, else eight
    interleaved partial sums combined as a tree, then the remainder."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    top = n - (n % 8)
    while i < top:
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for k in range(i, n):
        res += a[lo + k]
    return res


@njit(cache=True)
def pairwise_sum(a, lo, n):
    """numpy's summation of ``a[lo:lo + n]`` (its ``pairwise_sum``): blocks of at most 128 terms
    (:func:`_block_sum`), longer runs split in halves at a multiple of 8 and added left + right.
    The halves are walked with an explicit stack (numba's cache does not keep recursive functions)."""
    if n <= 128:
        return _block_sum(a, lo, n)
    los = np.empty(64, np.int64)
    ns = np.empty(64, np.int64)
    stage = np.zeros(64, np.int64)
    vals = np.empty(64)
    los[0], ns[0], sp, vp = lo, n, 1, 0
    while sp > 0:
        i = sp - 1
        if ns[i] <= 128:
            vals[vp] = _block_sum(a, los[i], ns[i])
            vp += 1
            sp -= 1
            continue
        half = ns[i] // 2
        half -= half % 8
        if stage[i] == 0:  # the left half first
            stage[i] = 1
            los[sp], ns[sp], stage[sp] = los[i], half, 0
            sp += 1
        elif stage[i] == 1:  # then the right half
            stage[i] = 2
            los[sp], ns[sp], stage[sp] = los[i] + half, ns[i] - half, 0
            sp += 1
        else:  # both done: left + right
            vals[vp - 2] = vals[vp - 2] + vals[vp - 1]
            vp -= 1
            sp -= 1
    return vals[0]



# the tree's columns: per belief node (V), per action node (Q), per particle (P)
V_DEPTH, V_START, V_COUNT, V_ACTION, V_FIRST_Q, V_OBS = range(6)  # int columns; V_FIRST_Q < 0: not expanded
V_LOWER, V_UPPER, V_DEFAULT = range(3)  # float columns (root units)
Q_ACTION, Q_FIRST_CHILD, Q_CHILDREN = range(3)  # children are contiguous, in ascending observation
Q_STEP, Q_LOWER, Q_UPPER = range(3)
N_V, N_Q, N_P = range(3)  # counters: nodes, action nodes, particles in use


class ArrayTree:
    """A DESPOT tree in flat arrays that grow between trials: the belief nodes' and action
    nodes' int and float columns, the particle pool (state, scenario) and the use counters.
    Kept by the planner and reused from search to search."""

    def __init__(self, nodes: int, action_nodes: int):
        self.counters = np.zeros(3, np.int64)
        self.vint = np.empty((0, 6), np.int64)
        self.vflt = np.empty((0, 3))
        self.qint = np.empty((0, 3), np.int64)
        self.qflt = np.empty((0, 3))
        self.pool = np.empty((0, 2), np.int64)
        self.ensure(nodes, action_nodes)

    def ensure(self, nodes: int, action_nodes: int) -> None:
        """Room for ``nodes`` more belief nodes and particles and ``action_nodes`` more action
        nodes, growing each full array to at least twice its size and keeping the tree."""
        used_v, used_q, used_p = (int(x) for x in self.counters)

        def grow(arrays, used, free):
            if len(arrays[0]) - used >= free:
                return arrays
            size = max(2 * len(arrays[0]), used + free)
            out = []
            for a in arrays:  # only the rows in use are copied: the rest stay untouched (no page is written)
                b = np.empty((size, a.shape[1]), a.dtype)
                b[:used] = a[:used]
                out.append(b)
            return out

        self.vint, self.vflt = grow([self.vint, self.vflt], used_v, nodes)
        self.qint, self.qflt = grow([self.qint, self.qflt], used_q, action_nodes)
        (self.pool,) = grow([self.pool], used_p, nodes)

    def has_room(self, nodes: int, action_nodes: int) -> bool:
        c = self.counters
        return bool(len(self.vint) - c[N_V] >= nodes and len(self.pool) - c[N_P] >= nodes
                    and len(self.qint) - c[N_Q] >= action_nodes)


@njit(cache=True)
def _leaf(vint, vflt, v, depth, start, count, z, terminal_all, lower, action, upper, lam):
    """A new belief node's columns (``z``: the observation that leads to it); its bounds as in
    ``DESPOT._leaf_bounds`` (terminal: worth 0)."""
    vint[v, V_DEPTH], vint[v, V_START], vint[v, V_COUNT], vint[v, V_FIRST_Q], vint[v, V_OBS] = \
        depth, start, count, -1, z
    if terminal_all:
        lower, action, upper = 0.0, 0, 0.0
    lower -= lam  # a leaf still costs one policy node
    if lower > upper:
        upper = lower
    vint[v, V_ACTION] = action
    vflt[v, V_DEFAULT], vflt[v, V_LOWER], vflt[v, V_UPPER] = lower, lower, upper


@njit(cache=True)
def _q_bounds(vflt, qint, qflt, q):
    """An action node's bounds: its step reward plus its children's, added in order."""
    lo, up = 0.0, 0.0
    first = qint[q, Q_FIRST_CHILD]
    for c in range(first, first + qint[q, Q_CHILDREN]):
        lo += vflt[c, V_LOWER]
        up += vflt[c, V_UPPER]
    qflt[q, Q_LOWER] = qflt[q, Q_STEP] + lo
    qflt[q, Q_UPPER] = qflt[q, Q_STEP] + up


@njit(cache=True)
def _expand(v, vint, vflt, qint, qflt, pool, counters, streams, model, terminal, blind, mdp_values,
            discounts, K, lam, nxt, obs, buf, order, counts):
    """Expand belief node ``v``: for every action, each particle's step on its scenario's stream,
    the children grouped by observation (stable), their default bounds, the action's bounds.
    ``model``: the sampling rows (:func:`run_trials`)."""
    t_starts, t_states, t_cum, t_reward, o_starts, o_obs, o_cum, A, S, Z = model
    B = blind.shape[0]
    depth, p0, n = vint[v, V_DEPTH], vint[v, V_START], vint[v, V_COUNT]
    scale = discounts[depth] / K
    child_scale = discounts[depth + 1] / K
    vint[v, V_FIRST_Q] = counters[N_Q]
    for a in range(A):
        for i in range(n):
            s, sc = pool[p0 + i, 0], pool[p0 + i, 1]
            t, entry = _draw(t_starts, t_states, t_cum, a * S + s, S, streams[sc, depth, 0])
            nxt[i] = t
            obs[i] = _draw(o_starts, o_obs, o_cum, a * S + t, Z, streams[sc, depth, 1])[0]
            buf[i] = t_reward[entry]
        q = counters[N_Q]
        counters[N_Q] += 1
        qint[q, Q_ACTION], qint[q, Q_FIRST_CHILD], qint[q, Q_CHILDREN] = a, counters[N_V], 0
        qflt[q, Q_STEP] = pairwise_sum(buf, 0, n) * scale - lam
        counts[:] = 0  # stable counting sort of the particles by observation
        for i in range(n):
            counts[obs[i] + 1] += 1
        for z in range(Z):
            counts[z + 1] += counts[z]
        base = counters[N_P]
        counters[N_P] += n
        for i in range(n):
            k = counts[obs[i]]
            counts[obs[i]] += 1
            order[k] = i
            pool[base + k, 0], pool[base + k, 1] = nxt[i], pool[p0 + i, 1]
        lo = 0
        while lo < n:  # the groups, in ascending observation
            z = obs[order[lo]]
            hi = lo + 1
            while hi < n and obs[order[hi]] == z:
                hi += 1
            m = hi - lo
            all_terminal = True
            for k in range(m):
                if not terminal[pool[base + lo + k, 0]]:
                    all_terminal = False
                    break
            best, best_b, upper = 0.0, 0, 0.0
            if not all_terminal:
                best_b = -1
                for b in range(B):
                    # a running sum, as numpy's values[:, states].sum(axis=1) does: the fancy index
                    # makes a Fortran-ordered array, which numpy reduces column by column
                    total = blind[b, pool[base + lo, 0]]
                    for k in range(1, m):
                        total += blind[b, pool[base + lo + k, 0]]
                    if best_b < 0 or total > best:  # the first maximum, as np.argmax
                        best, best_b = total, b
                for k in range(m):
                    buf[k] = mdp_values[pool[base + lo + k, 0]]
                upper = pairwise_sum(buf, 0, m) * child_scale
                best = best * child_scale
            c = counters[N_V]
            counters[N_V] += 1
            _leaf(vint, vflt, c, depth + 1, base + lo, m, z, all_terminal, best, best_b, upper, lam)
            qint[q, Q_CHILDREN] += 1
            lo = hi
        _q_bounds(vflt, qint, qflt, q)


@njit(cache=True)
def _weu(vint, vflt, v, K, xi, root_gap):
    """Weighted excess uncertainty of belief node ``v``."""
    return (vflt[v, V_UPPER] - vflt[v, V_LOWER]) - xi * (vint[v, V_COUNT] / K) * root_gap


@njit(cache=True)
def run_trials(vint, vflt, qint, qflt, pool, counters, streams, model, terminal, blind, mdp_values,
               discounts, K, max_depth, xi, lam, max_trials, max_expansions, room_v, room_q):
    """``model`` is the tuple (t_starts, t_states, t_cum, t_reward, o_starts, o_obs, o_cum, A, S, Z):
    the transition rows over (a, s) with their running totals and each entry's reward, and the
    observation rows over (a, s'), dense (``*_starts`` empty: rows of S, and of Z, entries, the
    tables' cumulative sums flattened) or sparse (CSR, :func:`row_running_totals`). Run trials from the root (node 0) until the root's gap closes (≤ 1e-9), ``max_trials`` are
    done, the trials have made ``max_expansions`` expansions (a trial that reaches the limit stops
    descending there, as one at the time budget does), or a trial might not fit in the arrays'
    free rows (``room_v`` belief nodes and particles, ``room_q`` action nodes). Returns (trials
    done, expansions made)."""
    A, Z, n_max = model[7], model[9], streams.shape[0]
    nxt = np.empty(n_max, np.int64)
    obs = np.empty(n_max, np.int64)
    order = np.empty(n_max, np.int64)
    buf = np.empty(n_max)
    counts = np.zeros(Z + 1, np.int64)
    path_v = np.empty(max_depth + 2, np.int64)
    path_q = np.empty(max_depth + 2, np.int64)
    trials, expansions = 0, 0
    while trials < max_trials and expansions < max_expansions and vflt[0, V_UPPER] - vflt[0, V_LOWER] > 1e-9:
        if (vint.shape[0] - counters[N_V] < room_v or pool.shape[0] - counters[N_P] < room_v
                or qint.shape[0] - counters[N_Q] < room_q):
            break
        v = 0
        root_gap = vflt[0, V_UPPER] - vflt[0, V_LOWER]
        n_path = 0
        while vint[v, V_DEPTH] < max_depth and _weu(vint, vflt, v, K, xi, root_gap) > 0:
            if vint[v, V_FIRST_Q] < 0:
                if expansions >= max_expansions:
                    break
                _expand(v, vint, vflt, qint, qflt, pool, counters, streams, model, terminal, blind,
                        mdp_values, discounts, K, lam, nxt, obs, buf, order, counts)
                expansions += 1
            q0 = vint[v, V_FIRST_Q]
            q = q0
            for j in range(q0 + 1, q0 + A):  # the best upper bound, the first of equals
                if qflt[j, Q_UPPER] > qflt[q, Q_UPPER]:
                    q = j
            path_v[n_path], path_q[n_path] = v, q
            n_path += 1
            c0 = qint[q, Q_FIRST_CHILD]
            best_c, best_w = c0, _weu(vint, vflt, c0, K, xi, root_gap)
            for c in range(c0 + 1, c0 + qint[q, Q_CHILDREN]):
                w = _weu(vint, vflt, c, K, xi, root_gap)
                if w > best_w:
                    best_c, best_w = c, w
            v = best_c
        path_v[n_path], path_q[n_path] = v, -1
        n_path += 1
        for i in range(n_path - 1, -1, -1):  # back the bounds up, as DESPOT._backup
            v, q = path_v[i], path_q[i]
            if q >= 0:
                _q_bounds(vflt, qint, qflt, q)
            q0 = vint[v, V_FIRST_Q]
            if q0 >= 0:
                best_lo, best_up = qflt[q0, Q_LOWER], qflt[q0, Q_UPPER]
                for j in range(q0 + 1, q0 + A):
                    if qflt[j, Q_LOWER] > best_lo:
                        best_lo = qflt[j, Q_LOWER]
                    if qflt[j, Q_UPPER] > best_up:
                        best_up = qflt[j, Q_UPPER]
                lower = vflt[v, V_DEFAULT]
                if best_lo > lower:
                    lower = best_lo
                if lower > vflt[v, V_LOWER]:
                    vflt[v, V_LOWER] = lower
                upper = vflt[v, V_UPPER]
                if best_up < upper:
                    upper = best_up
                if vflt[v, V_LOWER] > upper:
                    upper = vflt[v, V_LOWER]
                vflt[v, V_UPPER] = upper
        trials += 1
    return trials, expansions
