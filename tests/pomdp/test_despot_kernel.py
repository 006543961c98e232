"""The compiled DESPOT expansion gives the numpy expansion's numbers bit for bit: the same tree,
bounds and decisions for the same seed (a search stays the same function of its seed)."""

import numpy as np
import pytest

from cobot_drake.collab.robot_models import load_proactive_model
from cobot_drake.pomdp import DESPOT, DESPOTConfig
from cobot_drake.pomdp._despot_kernel import pairwise_sum
from cobot_drake.pomdp.problems import rock_sample, tiger


def test_pairwise_sum_is_numpys_sum():
    rng = np.random.default_rng(0)
    for n in list(range(0, 300)) + [511, 1000, 4097]:
        a = rng.normal(size=n) * rng.choice([1.0, 1e6, 1e-6])
        assert pairwise_sum(a, 0, n) == (a.sum() if n else 0.0), n
        if n > 3:
            assert pairwise_sum(a, 2, n - 3) == a[2:n - 1].sum(), n


def _tree(v):
    """The whole search tree as plain numbers, children in order."""
    if v.children is None:
        return (v.depth, v.states.tolist(), v.scenarios.tolist(), v.lower, v.upper, v.default_lower, v.default_action)
    return (v.depth, v.states.tolist(), v.scenarios.tolist(), v.lower, v.upper, v.default_lower, v.default_action,
            [(q.action, q.step_reward, q.lower, q.upper, [(o, _tree(c)) for o, c in q.children.items()])
             for q in v.children])


MODELS = {"proactive v2": load_proactive_model, "tiger": tiger, "rocksample(4,4)": lambda: rock_sample(4, 4)}


@pytest.mark.parametrize("name", sorted(MODELS))
@pytest.mark.parametrize("scenarios, regularization", [(200, 0.0), (500, 0.0), (60, 0.05)])
def test_compiled_and_numpy_expansions_build_the_same_tree(name, scenarios, regularization, proactive_reference=None):
    model = MODELS[name]()
    config = DESPOTConfig(scenarios=scenarios, depth=30, budget_s=None, max_trials=25, regularization=regularization)
    for seed in range(4):
        belief = np.random.default_rng(100 + seed).dirichlet(np.full(model.n_states, 0.5))
        results, trees = [], []
        for compiled in (True, False):
            planner = DESPOT(model, np.random.default_rng(seed), config, compiled_expansion=compiled)
            assert (planner._kernel is not None) == compiled
            roots = []
            original = planner._new_vnode
            planner._new_vnode = lambda *a: roots.append(original(*a)) or roots[-1]  # keep the root
            r = planner.plan(belief)
            results.append((r.action, r.planned_actions, r.stats.trials, r.stats.nodes, r.stats.lower, r.stats.upper))
            trees.append(_tree(roots[0]))
        assert results[0] == results[1]
        assert trees[0] == trees[1]


def test_the_reference_model_searches_alike(proactive_reference):
    config = DESPOTConfig(scenarios=500, depth=90, budget_s=None, max_trials=40)
    for seed in range(3):
        b = np.random.default_rng(seed).dirichlet(np.ones(proactive_reference.n_states))
        a = DESPOT(proactive_reference, np.random.default_rng(seed), config).plan(b)
        n = DESPOT(proactive_reference, np.random.default_rng(seed), config, compiled_expansion=False).plan(b)
        assert (a.action, a.planned_actions, a.stats.nodes, a.stats.lower, a.stats.upper) == \
            (n.action, n.planned_actions, n.stats.nodes, n.stats.lower, n.stats.upper)
