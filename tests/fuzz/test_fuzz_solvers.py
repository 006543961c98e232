"""Fuzzing the exact belief update and the planners on random small POMDPs: the belief never
holds NaN and always sums to 1 (or the observation is refused as impossible); every planner
returns a valid action within its budget, without an exception."""


import numpy as np
import pytest
from hypothesis import given, strategies as st

from cobot_drake.pomdp.belief import Recovery
from cobot_drake.pomdp.planners import make_planner
from cobot_drake.pomdp.random_models import random_pomdp, random_walk, sparse_rows


@st.composite
def random_pomdps(draw, max_states=6, max_actions=3, max_observations=4):
    """A valid random POMDP: sizes, sparsity, rewards, discount and terminal states all drawn."""
    S, A, Z = draw(st.integers(1, max_states)), draw(st.integers(1, max_actions)), draw(st.integers(1, max_observations))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    terminal = [f"s{i}" for i in range(S) if S > 1 and i > 0 and draw(st.booleans()) and draw(st.booleans())]
    return random_pomdp(rng, S, A, Z, draw(st.sampled_from([0.0, 0.3, 0.7])), draw(st.sampled_from([1.0, 100.0])),
                        draw(st.sampled_from([0.5, 0.9, 0.95, 0.99])), terminal)


@given(model=random_pomdps(), seed=st.integers(0, 2 ** 32 - 1), likelihood=st.booleans())
def test_belief_update_never_nan_always_sums_to_one(model, seed, likelihood):
    random_walk(model, np.random.default_rng(seed), 1000, Recovery.LIKELIHOOD if likelihood else Recovery.RAISE)


BUDGET_S = 0.05
TICK_S = 1e-3  # the injected clock advances this much at every reading
# readings that are not the search's: the test's own two, the planner's start, and the one that notices the deadline
SLACK_S = 4 * TICK_S
# DESPOT sizes its calls by the measured cost of an expansion, which a ticking clock makes look free (a
# call of any size costs two readings): the trial cap bounds its work, the budget is still kept on the clock
PLANNERS = {"despot": {"scenarios": 30, "budget_ms": 1e3 * BUDGET_S, "trials": 200}, "despot_trials": {"scenarios": 30, "trials": 20},
            "pomcp": {"budget_ms": 1e3 * BUDGET_S}, "offline": {"solve_time_s": BUDGET_S}}


@pytest.fixture(scope="module")
def compiled_kernels():
    """The offline solver's kernels compiled (numba) once, as a solve does before its clock starts:
    the budget below is the solve's, not the one-time compilation's."""
    from cobot_drake.pomdp import _offline_kernel
    _offline_kernel.warm_up()


@given(model=random_pomdps(max_states=5), kind=st.sampled_from(sorted(PLANNERS)), seed=st.integers(0, 2 ** 32 - 1))
def test_planners_return_a_valid_action_within_budget(compiled_kernels, model, kind, seed):
    """On an injected clock that advances at every reading, so the budget is checked, not the machine's speed."""
    rng = np.random.default_rng(seed)
    readings = [0]

    def clock():
        readings[0] += 1
        return readings[0] * TICK_S
    t0 = clock()
    planner = make_planner(kind.split("_")[0], model, rng, clock=clock, **PLANNERS[kind])
    if kind == "offline":  # its solve ran on the test clock
        assert clock() - t0 <= BUDGET_S + SLACK_S
    b = sparse_rows(rng, (model.n_states,), 0.3)
    for _ in range(3):
        t0 = clock()
        result = planner.plan(b)
        elapsed = clock() - t0
        assert 0 <= result.action < model.n_actions and isinstance(result.action, (int, np.integer))
        if "budget_ms" in PLANNERS[kind]:
            assert elapsed <= BUDGET_S + SLACK_S, elapsed
        b = sparse_rows(rng, (model.n_states,), 0.0)
