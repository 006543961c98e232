import numpy as np
import pytest

from cobot_drake.pomdp import read_pomdpx, solve, value_iteration
from cobot_drake.pomdp.offline import AlphaVectorPolicy, fast_informed_bound
from cobot_drake.pomdp.problems import rock_sample, tag_pomdpx, tag_terminal_states, tiger

TIGER_VALUE = 19.37  # Tiger, γ = 0.95, listening accuracy 0.85 (Kaelbling et al. 1998, infinite horizon)


@pytest.fixture(scope="module")
def tiger_solution():
    return solve(tiger(), time_limit=30, target_gap=1e-3)


def test_tiger_bounds_bracket_the_value_and_close_to_1_percent(tiger_solution):
    s = tiger_solution
    assert s.lower_bound <= TIGER_VALUE + 0.01 and s.upper_bound >= TIGER_VALUE - 0.01
    assert s.gap <= 0.01 * abs(s.lower_bound)
    # bounds only improve over the run
    lbs = [h[2] for h in s.history]
    ubs = [h[3] for h in s.history]
    assert all(b >= a - 1e-9 for a, b in zip(lbs, lbs[1:])) and all(b <= a + 1e-9 for a, b in zip(ubs, ubs[1:]))


def test_tiger_alpha_policy_listens_then_opens(tiger_solution):
    t = tiger()
    policy = AlphaVectorPolicy(tiger_solution)
    assert t.actions[policy.plan(t.initial_belief).action] == "listen"
    assert t.actions[policy.plan(np.array([0.97, 0.03])).action] == "open-right"  # tiger is left
    r = policy.plan(t.initial_belief)
    assert r.stats.lower <= r.stats.upper and r.planned_actions[0] == r.action


def test_fib_is_between_qmdp_and_solution():
    t = tiger()
    fib = fast_informed_bound(t).max(axis=0)
    qmdp = value_iteration(t).values
    assert np.all(fib <= qmdp + 1e-9) and np.all(fib >= TIGER_VALUE - 1e-6)


def test_reference_proactive_bounds_within_5_percent(proactive_reference):
    s = solve(proactive_reference, time_limit=60, target_gap=0.05)
    assert s.lower_bound <= s.upper_bound
    assert s.gap <= 0.05 * abs(s.lower_bound), (s.lower_bound, s.upper_bound, s.elapsed_s)
    # the POMDP value cannot exceed the fully observed one
    assert s.upper_bound <= value_iteration(proactive_reference).values[0] + 1e-9


def test_rocksample_bounds_are_consistent():
    m = rock_sample()
    s = solve(m, time_limit=5)
    assert s.lower_bound <= s.upper_bound <= value_iteration(m).values @ m.initial_belief + 1e-9
    assert s.lower_bound > 10.0  # better than exiting at once (10·γ^3 ≈ 8.6)


def test_tag_loads_and_solves_within_a_time_limit(tmp_path):
    p = tmp_path / "tag.pomdpx"
    p.write_text(tag_pomdpx())
    m = read_pomdpx(p, tag_terminal_states())
    s = solve(m, time_limit=8)
    assert s.elapsed_s < 30 and s.trials >= 1
    assert -20.0 <= s.lower_bound <= s.upper_bound <= 10.0
