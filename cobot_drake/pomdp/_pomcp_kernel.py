"""POMCP's simulations compiled with numba: the tree, the draws and the numbers of the Python
search in :mod:`.pomcp` (``compiled=False``), on flat arrays.

The tree: per node its visits ``n``, per (node, action) the visits ``n_a`` and the mean value
``q``; a child is found by the key (node·A + a)·Z + o, and each node's children are also chained
in the order they were made (``first``, ``after``, with their action ``of_action``), which
the most-visited continuation reads as the Python search reads its dict. Uniform draws come
from the search's generator a block of 4096 at a time, as in the Python search, so both consume
the same stream.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _take(draws, at, n, rng):
    """Where the next ``n`` uniform draws start in ``draws``, the block refilled from ``rng``
    when fewer than ``n`` remain (``at[0]``: the next unused)."""
    k = at[0]
    if k + n > draws.shape[0]:
        draws[:] = rng.random(draws.shape[0])
        k = 0
    at[0] = k + n
    return k


@njit(cache=True)
def _step(s, a, cum_T, cum_O, R, draws, at, rng):
    k = _take(draws, at, 2, rng)
    S, Z = cum_T.shape[2], cum_O.shape[2]
    nxt = min(np.searchsorted(cum_T[a, s], draws[k]), S - 1)
    obs = min(np.searchsorted(cum_O[a, nxt], draws[k + 1]), Z - 1)
    return nxt, obs, R[a, s, nxt]


@njit(cache=True)
def simulate(starts, n, n_a, q, first, last, after, of_action, children, size, cum_T, cum_O, R, terminal,
             leaf_value, blind, discount, c, max_depth, draws, at, rng):
    """One simulation from the root (node 0) for each start state in ``starts``; ``size[0]``: the
    nodes in use (the arrays hold at least one more per simulation)."""
    A, Z = n_a.shape[1], cum_O.shape[2]
    path_node = np.empty(max_depth + 1, np.int64)
    path_action = np.empty(max_depth + 1, np.int64)
    path_reward = np.empty(max_depth + 1)
    for start in starts:
        s, node, depth, length, value = start, 0, 0, 0, 0.0
        while True:
            if depth >= max_depth or terminal[s]:
                value = 0.0
                break
            if n[node] == 0:
                n[node] = 1
                if blind:
                    value = leaf_value[s]
                else:  # a random rollout
                    value, g = 0.0, 1.0
                    for _ in range(depth, max_depth):
                        if terminal[s]:
                            break
                        k = _take(draws, at, 1, rng)
                        s, _, r = _step(s, min(int(draws[k] * A), A - 1), cum_T, cum_O, R, draws, at, rng)
                        value += g * r
                        g *= discount
                break
            log_n = math.log(n[node])
            best, best_a = -np.inf, 0
            for a in range(A):
                if n_a[node, a] == 0:
                    best_a = a
                    break
                score = q[node, a] + c * math.sqrt(log_n / n_a[node, a])
                if score > best:
                    best, best_a = score, a
            a = best_a
            nxt, obs, r = _step(s, a, cum_T, cum_O, R, draws, at, rng)
            key = (node * A + a) * Z + obs
            if key in children:
                child = children[key]
            else:
                child = size[0]
                size[0] += 1
                children[key] = child
                of_action[child] = a
                if first[node] < 0:
                    first[node] = child
                else:
                    after[last[node]] = child
                last[node] = child
            path_node[length], path_action[length], path_reward[length] = node, a, r
            length += 1
            node, s, depth = child, nxt, depth + 1
        for i in range(length - 1, -1, -1):
            value = path_reward[i] + discount * value
            nd, a = path_node[i], path_action[i]
            n[nd] += 1
            n_a[nd, a] += 1
            q[nd, a] += (value - q[nd, a]) / n_a[nd, a]
