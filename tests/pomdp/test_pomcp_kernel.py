"""The compiled POMCP simulations against the Python search (``compiled=False``)."""

import numpy as np
import pytest

from cobot_drake.pomdp.pomcp import _CLOCK_EVERY, POMCP, POMCPConfig
from cobot_drake.pomdp.problems import rock_sample, tiger


def _plans(model, compiled, leaf, plans=3, **config):
    """Consecutive plans of one planner: the tree's outcome and the generator's state after."""
    rng = np.random.default_rng(1)
    planner = POMCP(model, rng, POMCPConfig(budget_s=None, leaf=leaf, compiled=compiled, **config))
    out = [(r.action, r.planned_actions, r.stats.trials, r.stats.nodes, r.stats.lower)
           for r in (planner.plan(model.initial_belief) for _ in range(plans))]
    return out, rng.random()


@pytest.mark.parametrize("leaf", ["blind", "random"])
@pytest.mark.parametrize("model", [tiger(), rock_sample()], ids=["tiger", "rocksample(4,4)"])
def test_compiled_and_python_searches_give_the_same_plans(model, leaf):
    """The same actions, planned sequences, node counts and root values, plan after plan, and the
    generator left in the same state (the same draws consumed), with a cap that ends a batch of
    start states part-way (100 of 64 + 64) and one that ends on a batch's last (128)."""
    for cap in (100, 128):
        python = _plans(model, False, leaf, max_simulations=cap, depth=30)
        assert _plans(model, True, leaf, max_simulations=cap, depth=30) == python


def test_under_a_wall_clock_budget_the_compiled_search_reads_the_clock_every_few_simulations():
    """Each reading of this clock advances it 1 s; a 2.5 s budget (deadline 1 + 2.5) allows two
    readings before it, each followed by a run of simulations."""
    ticks = iter(range(1, 10 ** 6))
    planner = POMCP(tiger(), np.random.default_rng(0), POMCPConfig(budget_s=2.5), clock=lambda: float(next(ticks)))
    assert planner.plan(tiger().initial_belief).stats.trials == 2 * _CLOCK_EVERY
