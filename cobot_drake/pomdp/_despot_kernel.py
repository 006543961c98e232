"""DESPOT's node expansion compiled with numba: every action's step for every scenario, the
children grouped by observation, and the default bounds of every child, in one call.

The numbers are those of the plain numpy expansion bit for bit (``tests/pomdp/test_despot_kernel.py``
compares the two): sampling counts the cumulative entries below the scenario's uniform number, as
``(cum < u).sum()`` does, children keep the particles' order (a stable counting sort), and every
sum is added up in numpy's order: its pairwise summation (:func:`pairwise_sum`) where numpy sums
a contiguous run, a running total where it reduces a Fortran-ordered array, so a search stays the
same function of its seed.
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


@njit(cache=True)
def expand(states, u_t, u_o, cum_T, cum_O, R, terminal, blind, mdp_values):
    """One expansion of a node holding particles ``states`` (their uniforms ``u_t``, ``u_o``).

    Returns, per action a: the sum of the step rewards; the next states and the particle order
    that groups them by observation (stable); and per child (action, observation), in ascending
    observation within each action: its action, observation, start and end in that order, whether
    all its particles are terminal, the best blind action's total and that action, and the
    MDP-value total."""
    A, S = cum_T.shape[0], cum_T.shape[1]
    Z = cum_O.shape[2]
    n = states.shape[0]
    nxt = np.empty((A, n), np.int64)
    order = np.empty((A, n), np.int64)
    step = np.empty(A)
    buf = np.empty(n)
    counts = np.zeros(Z + 1, np.int64)
    obs = np.empty(n, np.int64)
    g_action = np.empty(A * n, np.int64)
    g_obs = np.empty(A * n, np.int64)
    g_start = np.empty(A * n, np.int64)
    g_end = np.empty(A * n, np.int64)
    g_terminal = np.empty(A * n, np.bool_)
    g_lower = np.empty(A * n)
    g_lower_action = np.empty(A * n, np.int64)
    g_upper = np.empty(A * n)
    B = blind.shape[0]
    G = 0
    for a in range(A):
        for i in range(n):
            s = states[i]
            t = min(_count_below(cum_T[a, s], u_t[i]), S - 1)
            nxt[a, i] = t
            obs[i] = min(_count_below(cum_O[a, t], u_o[i]), Z - 1)
            buf[i] = R[a, s, t]
        step[a] = pairwise_sum(buf, 0, n)
        # stable counting sort of the particles by observation
        counts[:] = 0
        for i in range(n):
            counts[obs[i] + 1] += 1
        for z in range(Z):
            counts[z + 1] += counts[z]
        first = counts.copy()
        for i in range(n):
            z = obs[i]
            order[a, counts[z]] = i
            counts[z] += 1
        for z in range(Z):
            lo, hi = first[z], first[z + 1]
            if hi == lo:
                continue
            g_action[G], g_obs[G], g_start[G], g_end[G] = a, z, lo, hi
            m = hi - lo
            all_terminal = True
            for k in range(m):
                if not terminal[nxt[a, order[a, lo + k]]]:
                    all_terminal = False
                    break
            g_terminal[G] = all_terminal
            best, best_b = 0.0, -1
            for b in range(B):
                # a running sum, as numpy's values[:, states].sum(axis=1) does: the fancy index
                # makes a Fortran-ordered array, which numpy reduces column by column
                total = blind[b, nxt[a, order[a, lo]]]
                for k in range(1, m):
                    total += blind[b, nxt[a, order[a, lo + k]]]
                if best_b < 0 or total > best:  # the first maximum, as np.argmax
                    best, best_b = total, b
            g_lower[G], g_lower_action[G] = best, best_b
            for k in range(m):
                buf[k] = mdp_values[nxt[a, order[a, lo + k]]]
            g_upper[G] = pairwise_sum(buf, 0, m)
            G += 1
    return (step, nxt, order, g_action[:G], g_obs[:G], g_start[:G], g_end[:G], g_terminal[:G], g_lower[:G],
            g_lower_action[:G], g_upper[:G])
