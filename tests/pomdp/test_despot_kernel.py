"""The compiled DESPOT search gives the Python search's numbers bit for bit: the same tree,
bounds and decisions for the same seed (a search stays the same function of its seed)."""

import numpy as np
import pytest

from cobot_drake.collab.robot_models import load_proactive_model
from cobot_drake.pomdp import DESPOT, DESPOTConfig
from cobot_drake.pomdp import _despot_kernel as k
from cobot_drake.pomdp.problems import rock_sample, tiger


def test_pairwise_sum_is_numpys_sum():
    rng = np.random.default_rng(0)
    for n in list(range(0, 300)) + [511, 1000, 4097]:
        a = rng.normal(size=n) * rng.choice([1.0, 1e6, 1e-6])
        assert k.pairwise_sum(a, 0, n) == (a.sum() if n else 0.0), n
        if n > 3:
            assert k.pairwise_sum(a, 2, n - 3) == a[2:n - 1].sum(), n


def _tree(v):
    """The Python search's tree as plain numbers, children in order."""
    node = (v.depth, v.states.tolist(), v.scenarios.tolist(), float(v.lower), float(v.upper),
            float(v.default_lower), int(v.default_action))
    if v.children is None:
        return node
    return node + ([(q.action, float(q.step_reward), float(q.lower), float(q.upper),
                     [(o, _tree(c)) for o, c in q.children.items()]) for q in v.children],)


def _array_tree(t: k.ArrayTree, n_actions: int, v: int = 0):
    """The compiled search's tree in :func:`_tree`'s form."""
    d, start, count, action, first_q, _ = t.vint[v].tolist()
    lower, upper, default = t.vflt[v].tolist()
    node = (d, t.pool[start:start + count, 0].tolist(), t.pool[start:start + count, 1].tolist(), lower, upper,
            default, action)
    if first_q < 0:
        return node
    children = []
    for q in range(first_q, first_q + n_actions):
        a, c0, n = t.qint[q].tolist()
        step, q_lower, q_upper = t.qflt[q].tolist()
        children.append((a, step, q_lower, q_upper,
                         [(int(t.vint[c, k.V_OBS]), _array_tree(t, n_actions, c)) for c in range(c0, c0 + n)]))
    return node + (children,)


MODELS = {"proactive v2": load_proactive_model, "tiger": tiger, "rocksample(4,4)": lambda: rock_sample(4, 4)}


@pytest.mark.parametrize("name", sorted(MODELS))
@pytest.mark.parametrize("scenarios, regularization", [(200, 0.0), (500, 0.0), (60, 0.05)])
def test_compiled_and_python_searches_build_the_same_tree(name, scenarios, regularization):
    model = MODELS[name]()
    config = DESPOTConfig(scenarios=scenarios, depth=30, budget_s=None, max_trials=25, regularization=regularization)
    for seed in range(4):
        belief = np.random.default_rng(100 + seed).dirichlet(np.full(model.n_states, 0.5))
        results, trees = [], []
        for compiled in (True, False):
            planner = DESPOT(model, np.random.default_rng(seed), config, compiled=compiled)
            assert (planner._tree is not None) == compiled
            roots = []
            original = planner._new_vnode
            planner._new_vnode = lambda *a: roots.append(original(*a)) or roots[-1]  # keep the root
            r = planner.plan(belief)
            results.append((r.action, r.planned_actions, r.stats.trials, r.stats.nodes, r.stats.lower, r.stats.upper))
            trees.append(_array_tree(planner._tree, model.n_actions) if compiled else _tree(roots[0]))
        assert results[0] == results[1]
        assert trees[0] == trees[1]


def test_the_tree_grows_between_trials_and_searches_stay_alike():
    """A tree that outgrows its arrays is copied into larger ones between trials, unchanged; a
    second search on the same planner reuses them."""
    model = rock_sample(4, 4)
    config = DESPOTConfig(scenarios=100, depth=40, budget_s=None, max_trials=60)
    fast, slow = (DESPOT(model, np.random.default_rng(3), config, compiled=c) for c in (True, False))
    fast._tree = k.ArrayTree(1, 1)  # force growth from almost nothing
    for seed in range(3):
        belief = np.random.default_rng(seed).dirichlet(np.ones(model.n_states))
        a, b = fast.plan(belief), slow.plan(belief)
        assert (a.action, a.planned_actions, a.stats.trials, a.stats.nodes, a.stats.lower, a.stats.upper) == \
            (b.action, b.planned_actions, b.stats.trials, b.stats.nodes, b.stats.lower, b.stats.upper)
    assert len(fast._tree.vint) >= a.stats.nodes > 1


class TickingClock:
    """A clock that moves ``tick`` seconds at every reading, whatever the machine is doing."""

    def __init__(self, tick: float):
        self.now, self.tick, self.reads = 0.0, tick, 0

    def __call__(self) -> float:
        self.now += self.tick
        self.reads += 1
        return self.now


@pytest.mark.parametrize("compiled", [True, False])
def test_a_budgeted_search_keeps_its_budget_on_its_clock(compiled):
    """Budget-keeping on an injected clock (wall-time figures are benchmarks/bench_budget.py's):
    the search reads the clock between trials and stops by the deadline, one reading late at most."""
    model = load_proactive_model()
    clock = TickingClock(0.001)
    planner = DESPOT(model, np.random.default_rng(0), DESPOTConfig(scenarios=200, depth=90, budget_s=0.05),
                     compiled=compiled, clock=clock)
    belief = np.full(model.n_states, 1 / model.n_states)
    for _ in range(3):
        result = planner.plan(belief)
        assert result.stats.trials > 1
        assert result.stats.elapsed_s <= 0.05 + 0.001 + 1e-12


def test_no_expansion_starts_that_would_overrun_the_budget():
    """Once one expansion is known to cost 40 ms, none starts with less than that left."""
    model = load_proactive_model()
    clock = TickingClock(0.02)  # every reading 20 ms on: an expansion costs two readings, 40 ms
    planner = DESPOT(model, np.random.default_rng(0), DESPOTConfig(scenarios=200, depth=90, budget_s=0.1),
                     compiled=False, clock=clock)
    result = planner.plan(np.full(model.n_states, 1 / model.n_states))
    # the expansion it could have started at 0.1 s would have ended past the deadline: it stopped
    # instead, and only the two readings that notice the deadline and time the search follow it
    assert result.stats.elapsed_s <= 0.1 + 2 * 0.02 + 1e-12 and result.stats.trials == 1


def test_the_reference_model_searches_alike(proactive_reference):
    config = DESPOTConfig(scenarios=500, depth=90, budget_s=None, max_trials=40)
    for seed in range(3):
        b = np.random.default_rng(seed).dirichlet(np.ones(proactive_reference.n_states))
        a = DESPOT(proactive_reference, np.random.default_rng(seed), config).plan(b)
        n = DESPOT(proactive_reference, np.random.default_rng(seed), config, compiled=False).plan(b)
        assert (a.action, a.planned_actions, a.stats.trials, a.stats.nodes, a.stats.lower, a.stats.upper) == \
            (n.action, n.planned_actions, n.stats.trials, n.stats.nodes, n.stats.lower, n.stats.upper)


def test_on_a_sparse_model_the_search_builds_its_dense_twins_tree():
    """A sparse model's rows draw the states and observations its dense twin's tables draw (the
    running totals at the non-zero entries are the same numbers), so the compiled search builds
    the same tree; RockSample's reward does not depend on s', so R(s, a) per entry is exact."""
    dense, sparse = rock_sample(4, 4), rock_sample(4, 4, sparse=True)
    trees = []
    for model in (dense, sparse):
        planner = DESPOT(model, np.random.default_rng(3), DESPOTConfig(scenarios=50, depth=30, budget_s=None,
                                                                        max_trials=40))
        result = planner.plan(model.initial_belief)
        trees.append((result.action, result.planned_actions, _array_tree(planner._tree, model.n_actions)))
    (a, plan, tree), (b, plan_sparse, tree_sparse) = trees
    assert (a, plan) == (b, plan_sparse)
    flat = lambda t: [x for x in np.asarray(_flatten(t), dtype=float)]  # noqa: E731
    np.testing.assert_allclose(flat(tree_sparse), flat(tree), rtol=0, atol=1e-9)


def _flatten(node):
    out = []
    for x in node:
        if isinstance(x, (list, tuple)):
            out.extend(_flatten(x))
        else:
            out.append(x)
    return out


def test_a_sparse_model_is_searched_only_by_the_compiled_search():
    from cobot_drake.pomdp.despot_bounds import MDPUpperBound
    sparse = rock_sample(4, 4, sparse=True)
    with pytest.raises(ValueError, match="sparse"):
        DESPOT(sparse, np.random.default_rng(0), DESPOTConfig(budget_s=None, max_trials=1), compiled=False)
    np.testing.assert_allclose(MDPUpperBound(sparse).values, MDPUpperBound(rock_sample(4, 4)).values, atol=1e-6)


def test_the_python_searchs_support_draws_are_the_whole_rows_count():
    """Drawing from a row's support gives the index the whole row's count gives, for one action or
    one per row, for short and long supports, a u of exactly 0, a u past the row's last total (rounding), and ties at a total."""
    from cobot_drake.pomdp.despot_bounds import RowDraws, SupportDraws
    rng = np.random.default_rng(4)
    A, S, n = 3, 40, 37
    p = np.zeros((A, S, n))
    for a in range(A):
        for s in range(S):
            k = rng.integers(1, 6) if s % 7 else n  # mostly short supports, some whole rows
            p[a, s, rng.choice(n, size=k, replace=False)] = rng.dirichlet(np.ones(k))
    p[0, 0] = 0.0
    p[0, 0, [3, 4]] = [1e-300, 1.0]  # a positive entry too small to move the running total
    cum = np.cumsum(p, axis=2)
    draws = SupportDraws(p, cum)
    rows = rng.integers(0, S, size=5000)
    u = rng.random(5000)
    u[:10] = 0.0
    u[10:20] = 1.0 + 1e-12  # past every last total
    u[20:40] = cum[1, rows[20:40], rng.integers(0, n, size=20)]  # exactly at a running total
    for a in range(A):
        expected = np.minimum((cum[a, rows] < u[:, None]).sum(axis=1), n - 1)
        assert np.array_equal(draws(a, rows, u), expected), a
        assert np.array_equal(RowDraws(cum)(a, rows, u), expected), a
    actions = rng.integers(0, A, size=len(rows))  # an action of each row (a rollout's policy)
    expected = np.minimum((cum[actions, rows] < u[:, None]).sum(axis=1), n - 1)
    assert np.array_equal(draws(actions, rows, u), expected)
