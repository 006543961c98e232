import numpy as np
import pytest

from cobot_drake.pomdp import DESPOT, DESPOTConfig, POMCP, POMCPConfig, ParticleBelief, evaluate, solve
from cobot_drake.pomdp.despot_bounds import MDPUpperBound, RolloutLowerBound
from cobot_drake.stats import mean_ci95
from cobot_drake.pomdp.problems import rock_sample, tiger


@pytest.fixture(scope="module")
def tiger_bounds():
    return solve(tiger(), time_limit=30, target_gap=1e-3)


def _within_bounds_neighbourhood(ev, sol):
    # E[return] <= V*(b0) <= U, and a good planner reaches L: mean ± CI must overlap [L, U]
    return ev.mean_return + ev.ci95 >= sol.lower_bound and ev.mean_return - ev.ci95 <= sol.upper_bound


def test_despot_on_tiger_reaches_the_offline_bounds(tiger_bounds):
    t = tiger()
    planner = DESPOT(t, np.random.default_rng(1), DESPOTConfig(scenarios=200, budget_s=None, max_trials=20))
    ev = evaluate(t, planner, 200, 10, np.random.default_rng(2), tail_value=tiger_bounds.lower)
    assert _within_bounds_neighbourhood(ev, tiger_bounds), (ev.mean_return, ev.ci95)
    assert ev.ci95 < 3.5


@pytest.mark.slow  # 450 plans of 5,000 simulations (10 s compiled): make test runs it, make test-fast leaves it out
def test_pomcp_on_tiger_reaches_the_offline_bounds(tiger_bounds):
    t = tiger()
    planner = POMCP(t, np.random.default_rng(1), POMCPConfig(budget_s=None, max_simulations=5000))
    ev = evaluate(t, planner, 150, 3, np.random.default_rng(2), tail_value=tiger_bounds.lower)
    assert _within_bounds_neighbourhood(ev, tiger_bounds), (ev.mean_return, ev.ci95)


@pytest.mark.slow
def test_pomcp_random_rollouts_are_worse_on_tiger(tiger_bounds):
    """The known pitfall, kept visible: textbook random rollouts misjudge Tiger."""
    t = tiger()
    common = dict(budget_s=None, max_simulations=500, depth=30)
    good = evaluate(t, POMCP(t, np.random.default_rng(1), POMCPConfig(**common)), 80, 2,
                    np.random.default_rng(2), tail_value=tiger_bounds.lower)
    rand = evaluate(t, POMCP(t, np.random.default_rng(1), POMCPConfig(leaf="random", **common)), 80, 2,
                    np.random.default_rng(2), tail_value=tiger_bounds.lower)
    assert rand.mean_return < good.mean_return


@pytest.mark.parametrize("make", [
    lambda m, seed: DESPOT(m, np.random.default_rng(seed), DESPOTConfig(budget_s=None, max_trials=30)),
    lambda m, seed: POMCP(m, np.random.default_rng(seed), POMCPConfig(budget_s=None, max_simulations=300)),
])
def test_same_seed_same_results(make):
    m = rock_sample()
    runs = []
    for _ in range(2):
        ev = evaluate(m, make(m, 7), 2, 4, np.random.default_rng(11))
        runs.append(ev.returns)
    assert np.array_equal(runs[0], runs[1])
    p1, p2 = make(m, 5).plan(m.initial_belief), make(m, 5).plan(m.initial_belief)
    assert (p1.action, p1.planned_actions, p1.stats.trials, p1.stats.nodes) == \
           (p2.action, p2.planned_actions, p2.stats.trials, p2.stats.nodes)


def test_despot_result_and_stats():
    t = tiger()
    r = DESPOT(t, np.random.default_rng(0), DESPOTConfig(budget_s=None, max_trials=40)).plan(t.initial_belief)
    assert t.actions[r.action] == "listen" and r.planned_actions[0] == r.action
    assert r.stats.trials == 40 and r.stats.nodes > 1 and r.stats.lower <= r.stats.upper
    # certain of the tiger's side: open the other door
    r = DESPOT(t, np.random.default_rng(0), DESPOTConfig(budget_s=None, max_trials=40)).plan(np.array([1.0, 0.0]))
    assert t.actions[r.action] == "open-right"


def test_despot_plans_on_a_wall_clock_budget():
    """A budget alone (no trial cap) gives a search of some trials; that it keeps the budget is
    tested on an injected clock (tests/pomdp/test_despot_kernel.py), its wall time is bench_budget.py's."""
    m = rock_sample()
    planner = DESPOT(m, np.random.default_rng(0), DESPOTConfig(budget_s=0.02))
    r = planner.plan(m.initial_belief)
    assert r.stats.trials >= 1 and 0 <= r.action < m.n_actions and r.stats.lower <= r.stats.upper


def test_despot_with_particle_belief_and_rollout_bound():
    m = rock_sample()
    rng = np.random.default_rng(3)
    planner = DESPOT(m, rng, DESPOTConfig(scenarios=100, budget_s=None, max_trials=20))
    planner.lower_bound = RolloutLowerBound(m, np.zeros(m.n_states, dtype=int) + m.action_index("east"), planner)
    planner.upper_bound = MDPUpperBound(m)
    pb = ParticleBelief(m, 500, np.random.default_rng(4))
    r = planner.plan(pb)
    assert 0 <= r.action < m.n_actions and r.stats.lower <= r.stats.upper


def test_despot_beats_the_blind_policy_on_rocksample():
    m = rock_sample()
    ev = evaluate(m, DESPOT(m, np.random.default_rng(0), DESPOTConfig(scenarios=100, budget_s=None, max_trials=15)),
                  10, 20, np.random.default_rng(1))
    assert ev.mean_return - ev.ci95 > 10.0 * 0.95 ** 3  # exiting at once is worth 8.6


def test_mean_ci95():
    mean, ci = mean_ci95([1.0, 2.0, 3.0])
    assert mean == 2.0 and ci == pytest.approx(4.303 * 1.0 / np.sqrt(3), rel=1e-4)  # t(0.975, 2) = 4.3027


def test_bad_configuration():
    t = tiger()
    with pytest.raises(ValueError, match="budget"):
        DESPOT(t, np.random.default_rng(0), DESPOTConfig(budget_s=None, max_trials=None))
    with pytest.raises(ValueError, match="leaf"):
        POMCP(t, np.random.default_rng(0), POMCPConfig(leaf="nonsense"))
