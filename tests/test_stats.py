"""cobot_drake.stats against numbers worked by hand or enumerated."""

import itertools
import math
import subprocess
import sys

import numpy as np
import pytest

import cobot_drake.stats
from cobot_drake.stats import EXACT_UP_TO, mean_ci95, paired_permutation_p, smallest_p, wilson_interval


def test_t_interval_uses_the_exact_quantile_beyond_30_scenarios():
    # the old hand-written table fell back to 1.96 beyond 30 degrees of freedom; t(0.975, 39) = 2.0227
    x = np.arange(40.0)
    mean, half = mean_ci95(x)
    assert mean == 19.5 and half == pytest.approx(2.0227 * x.std(ddof=1) / math.sqrt(40), rel=1e-4)
    assert mean_ci95([3.0]) == (3.0, math.inf)
    with pytest.raises(ValueError):
        mean_ci95([])


def test_exact_sign_flip_p_equals_enumeration():
    d = np.array([0.1, -0.3, 0.2, 0.05, -0.1, 0.3, 0.2])
    flips = np.array(list(itertools.product((-1.0, 1.0), repeat=d.size)))
    by_hand = np.mean(np.abs((flips * d).mean(axis=1)) >= abs(d.mean()) - 1e-12)
    assert paired_permutation_p(d) == pytest.approx(by_hand)
    assert paired_permutation_p([1.0, None, 2.0]) == pytest.approx(0.5)  # None left out: 2 of 4 patterns
    assert paired_permutation_p([0.4]) == 1.0  # one scenario: both flips are as extreme
    assert smallest_p(5) == 0.0625 and smallest_p(30) == pytest.approx(2 / 20001)


def test_the_exact_p_is_scipy_stats_own_number_without_importing_it(monkeypatch):
    """Up to EXACT_UP_TO differences the p-value is computed as scipy.stats.permutation_test computes
    it, to the bit, on rates (ties, zeros, equal magnitudes) and on floats, without the call that
    imports scipy.stats."""
    from scipy import stats
    rng = np.random.default_rng(5)
    cases = [[0.025, -0.025], [0.1, 0.1, -0.1], [0.0, 0.05, 0.0, -0.05, 0.1]]
    for n in (2, 3, 4, 5, 7, 8, 9, 12):
        cases.append(list(rng.integers(-8, 9, n) / 40))  # success-rate differences over 40 tasks
        cases.append(list(rng.normal(0.05, 0.1, n)))
        cases.append(list(rng.choice([-0.1, 0.1, 0.2], n)))
    cases.append(list(rng.integers(-8, 9, EXACT_UP_TO) / 40))  # the largest exact test (SciPy takes 0.25 s on it)
    expected = [float(stats.permutation_test((np.asarray(d),), np.mean, permutation_type="samples", vectorized=True,
                                             axis=-1, n_resamples=np.inf, alternative="two-sided").pvalue)
                for d in cases]

    def no_scipy_stats():
        raise AssertionError("scipy.stats imported")
    monkeypatch.setattr(cobot_drake.stats, "_scipy_stats", no_scipy_stats)
    assert [paired_permutation_p(d) for d in cases] == expected


def test_monte_carlo_p_is_reproducible_and_floored():
    d = list(np.full(30, 0.5) + np.random.default_rng(0).normal(0, 0.1, 30))
    assert paired_permutation_p(d) == paired_permutation_p(d) == pytest.approx(smallest_p(30))


def test_wilson_interval():
    low, high = wilson_interval(17, 20)  # centre (p + z²/2n)/(1 + z²/n), worked by hand
    assert low == pytest.approx(0.6396, abs=1e-4) and high == pytest.approx(0.9476, abs=1e-4)
    assert wilson_interval(0, 10)[0] == 0.0 and wilson_interval(10, 10)[1] == 1.0
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_the_intervals_are_scipy_stats_own_numbers():
    """The t quantile and the Wilson formula come from scipy.special without importing
    scipy.stats: the same numbers as scipy.stats, bit for bit."""
    from scipy import stats
    for n in (*range(1, 21), 37, 64, 155):
        for k in range(n + 1):
            ci = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
            assert wilson_interval(k, n) == (float(ci.low), float(ci.high)), (k, n)
    x = np.random.default_rng(3).random(45)
    for m in range(2, 45):
        q = float(stats.t.ppf(0.975, m - 1))
        assert mean_ci95(x[:m]) == (float(x[:m].mean()), q * float(x[:m].std(ddof=1)) / math.sqrt(m))


def test_a_share_interval_stays_inside_0_and_100_percent():
    from cobot_drake.study.report import _cell
    assert _cell(0.8, 2.541, pct=True) == "80.0 % [0.0–100.0]"
    assert _cell(0.95, 0.08, pct=True) == "95.0 % [87.0–100.0]"
    assert _cell(0.7, 0.05, pct=True) == "70.0 % ± 5.0" and _cell(2.5, 9.0) == "2.50 ± 9.00"


def test_a_claim_too_few_scenarios_cannot_test_says_so():
    from cobot_drake.study.report import _verdict
    text = _verdict(0.2, +1, 0.5, 2)
    assert text.startswith("cannot be tested with 2 scenarios") and "supported" not in text
    assert "not in its direction" in _verdict(-0.2, +1, 0.5, 5)  # 5 scenarios: p >= 0.062
    assert _verdict(0.2, +1, 0.01, 30) == "supported" and _verdict(-0.2, +1, 0.01, 30) == "not supported"
    assert _verdict(0.2, +1, 0.2, 30) == "same direction, not significant"


def test_the_preload_imports_what_the_first_calls_would():
    """In a fresh process, :func:`cobot_drake.stats.preload` leaves nothing of SciPy for
    ``mean_ci95`` and ``wilson_interval`` to import."""
    code = ("import sys; from cobot_drake import stats; stats.preload(); before = set(sys.modules); "
            "stats.mean_ci95([1.0, 2.0, 4.0]); stats.wilson_interval(3, 7); "
            "print(sorted(m for m in set(sys.modules) - before if m.startswith('scipy')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
