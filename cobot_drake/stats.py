"""The statistics every report uses, from SciPy or computed as SciPy computes them: one place, no
hand-written tables.

    mean, half = mean_ci95([0.7, 0.8, 0.9])        # Student-t 95 % interval over scenarios
    p = paired_permutation_p([0.1, 0.2, -0.05])    # two-sided sign-flip test of mean = 0
    low, high = wilson_interval(17, 27)            # 95 % Wilson score interval of a rate
"""

from __future__ import annotations

import math

import numpy as np


def _scipy_stats():
    """``scipy.stats``, imported on first use: it takes over a second and ~50 MiB, which a
    process that only simulates, or reports one scenario, should not pay. The quantiles come
    from ``scipy.special``, which ``scipy.stats`` itself calls (a fifth of the import)."""
    from scipy import stats
    return stats


def preload() -> None:
    """Import what :func:`mean_ci95` and :func:`wilson_interval` import on their first call
    (``scipy.special``, about a third of a second in a fresh process), for a caller with a core
    to spare before it reports."""
    import scipy.special  # noqa: F401


EXACT_UP_TO = 16  # scenarios: up to 2^16 sign patterns are enumerated; beyond, Monte Carlo
MONTE_CARLO_FLIPS = 20000


def mean_ci95(values) -> tuple[float, float]:
    """Mean and half-width of the 95 % Student-t confidence interval (``inf`` from one value)."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("no values to summarise")
    if x.size == 1:
        return float(x[0]), math.inf
    from scipy.special import stdtrit  # the Student-t quantile that scipy.stats.t.ppf returns
    q = float(stdtrit(x.size - 1, 0.975))
    return float(x.mean()), q * float(x.std(ddof=1)) / math.sqrt(x.size)


def paired_permutation_p(differences, seed: int = 0) -> float:
    """Two-sided p-value of the paired sign-flip permutation test of mean(differences) = 0
    (``scipy.stats.permutation_test`` on one sample). Exact for up to :data:`EXACT_UP_TO`
    differences, else :data:`MONTE_CARLO_FLIPS` random sign flips drawn from ``seed``. ``None``
    entries are left out; all-zero differences give 1, and so does one difference (its two sign
    flips are equally extreme)."""
    d = np.asarray([x for x in differences if x is not None], dtype=float)
    if d.size < 2 or np.allclose(d, 0):
        return 1.0
    if d.size <= EXACT_UP_TO:
        return _exact_sign_flip_p(d)
    result = _scipy_stats().permutation_test((d,), np.mean, permutation_type="samples", vectorized=True, axis=-1,
                                             n_resamples=MONTE_CARLO_FLIPS, alternative="two-sided",
                                             rng=np.random.default_rng(seed))
    return float(result.pvalue)


def _exact_sign_flip_p(d: np.ndarray) -> float:
    """``scipy.stats.permutation_test``'s exact two-sided p for the mean of ``d`` under every one of
    its 2^n sign patterns, computed as it computes it (twice the smaller tail, each counted with its
    tolerance of 100 machine epsilons of the observed mean for values equal in exact arithmetic),
    without importing ``scipy.stats`` (:func:`_scipy_stats`)."""
    n = d.size
    signs = 1.0 - 2.0 * ((np.arange(2 ** n)[:, None] >> np.arange(n)) & 1)  # row k: the bits of k as signs
    null = np.mean(signs * d, axis=-1)
    observed = np.mean(d, axis=-1)
    gamma = abs(np.finfo(float).eps * 100 * observed)
    less = np.count_nonzero(null <= observed + gamma) / null.size
    greater = np.count_nonzero(null >= observed - gamma) / null.size
    return float(np.clip(min(less, greater) * 2, 0.0, 1.0))


def smallest_p(n: int) -> float:
    """The smallest two-sided p the test can give with n differences: 2 / 2^n exact, else the
    Monte Carlo floor 2 / (flips + 1) (SciPy doubles the smaller one-sided (count + 1) / (flips + 1))."""
    return 2.0 / 2 ** n if n <= EXACT_UP_TO else 2.0 / (MONTE_CARLO_FLIPS + 1)


def wilson_interval(k: int, n: int) -> tuple[float, float]:
    """The 95 % Wilson score interval of ``k`` successes in ``n`` (``(0, 1)`` when n is 0): the
    formula of ``scipy.stats.binomtest(k, n).proportion_ci(method="wilson")`` (Newcombe 1998),
    with its normal quantile from ``scipy.special``."""
    if n == 0:
        return 0.0, 1.0
    from scipy.special import ndtri
    k, n = int(k), int(n)
    p, z = k / n, ndtri(0.5 + 0.5 * 0.95)
    denom = 2 * (n + z ** 2)
    center, delta = (2 * n * p + z ** 2) / denom, z / denom * math.sqrt(4 * n * p * (1 - p) + z ** 2)
    return (0.0 if k == 0 else float(center - delta)), (1.0 if k == n else float(center + delta))
