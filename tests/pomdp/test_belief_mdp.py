import numpy as np
import pytest

from cobot_drake.pomdp import POMDP, ImpossibleObservation, ParticleBelief, Recovery, update, value_iteration
from cobot_drake.pomdp.belief import observation_probabilities
from cobot_drake.pomdp.mdp import blind_policy_values
from cobot_drake.pomdp.problems import tiger


def test_tiger_belief_by_hand():
    t = tiger()
    listen, left = t.action_index("listen"), t.observation_index("hear-left")
    b1 = update(t, t.initial_belief, listen, left)
    assert b1 == pytest.approx([0.85, 0.15])
    b2 = update(t, b1, listen, left)  # 0.85² / (0.85² + 0.15²)
    assert b2[0] == pytest.approx(0.7225 / 0.745)
    b3 = update(t, b2, listen, t.observation_index("hear-right"))  # one contrary reading undoes one
    assert b3 == pytest.approx(b1)
    assert observation_probabilities(t, b1, listen) == pytest.approx([0.85 * 0.85 + 0.15 * 0.15, 0.255])
    opened = update(t, b2, t.action_index("open-left"), left)  # opening resets the tiger
    assert opened == pytest.approx([0.5, 0.5])
    # without the transition the reset does not happen: only the observation weighs the belief
    assert update(t, b2, t.action_index("open-left"), left, transition=False) == pytest.approx(b2)
    assert update(t, b1, listen, left, transition=False) == pytest.approx(b2)


def _two_state():
    # observation 'o1' is impossible in state 'a'
    return POMDP.create(name="two", states=["a", "b"], actions=["stay"], observations=["o0", "o1"],
                        T=[np.eye(2)], O=[[[1.0, 0.0], [0.5, 0.5]]], R=[[0.0, 0.0]], discount=0.9,
                        initial_belief=[1.0, 0.0])


def test_impossible_observation_raises_or_recovers_never_nan():
    m = _two_state()
    with pytest.raises(ImpossibleObservation, match="'o1' has zero probability"):
        update(m, m.initial_belief, 0, 1)
    b = update(m, m.initial_belief, 0, 1, recovery=Recovery.LIKELIHOOD)
    assert b == pytest.approx([0.0, 1.0]) and not np.isnan(b).any()


def test_particle_belief_tracks_and_recovers():
    t = tiger()
    pb = ParticleBelief(t, 4000, np.random.default_rng(0))
    for _ in range(2):
        pb.update(t.action_index("listen"), t.observation_index("hear-left"))
    assert pb.probabilities()[0] == pytest.approx(0.7225 / 0.745, abs=0.03)
    m = _two_state()
    with pytest.raises(ImpossibleObservation):
        ParticleBelief(m, 100, np.random.default_rng(0)).update(0, 1)
    pb = ParticleBelief(m, 100, np.random.default_rng(0), recovery="likelihood")
    pb.update(0, 1)
    assert pb.probabilities() == pytest.approx([0.0, 1.0])


def test_value_iteration_closed_form():
    # two states, one action: a -> b surely (reward 1), b -> b (reward 2): V(b) = 2/(1-γ), V(a) = 1 + γ V(b)
    g = 0.9
    m = POMDP.create(name="chain", states=["a", "b"], actions=["go"], observations=None,
                     T=[[[0.0, 1.0], [0.0, 1.0]]], R=[[1.0, 2.0]], discount=g)
    sol = value_iteration(m, tolerance=1e-12)
    assert sol.values == pytest.approx([1 + g * 2 / (1 - g), 2 / (1 - g)], rel=1e-9)
    # a choice: 'safe' 1 per step forever (worth 1/(1-γ) = 10) vs 'risky' 12 once, then terminal
    m = POMDP.create(name="choice", states=["s", "end"], actions=["safe", "risky"], observations=None,
                     T=[[[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [0.0, 1.0]]], R=[[1.0, 0.0], [12.0, 0.0]],
                     discount=g, terminal_states=["end"])
    sol = value_iteration(m, tolerance=1e-12)
    assert sol.values[0] == pytest.approx(12.0) and m.actions[sol.policy[0]] == "risky"
    assert sol.q[0] == pytest.approx([1 + g * 12.0, 12.0])
    assert blind_policy_values(m)[:, 0] == pytest.approx([10.0, 12.0])


def test_stochastic_policies():
    sol = value_iteration(tiger())
    for p in (sol.softmax_policy(1.0), sol.epsilon_greedy_policy(0.2)):
        assert p.shape == sol.q.shape and np.allclose(p.sum(axis=1), 1.0)
    eps = sol.epsilon_greedy_policy(0.3)
    assert eps[0, sol.policy[0]] == pytest.approx(0.7 + 0.1)
    cold = sol.softmax_policy(1e-6)
    assert np.allclose(cold[np.arange(2), sol.policy], 1.0)
    with pytest.raises(ValueError):
        sol.softmax_policy(0.0)


DESIGN = {"TaskHuman": "idle", "MayNotBeCapable": "graspPlanning", "MayBeTired": "graspPlanning",
          "NoFocus": "graspPlanning", "NeedsToBeReminded": "point", "NeedsHelp": "grasp"}


def test_reference_design_policy(proactive_reference):
    """The authors' design policy, recovered by fully observed value iteration.

    As the authors ran it (no terminal states; REFERENCE §1) every state gets its designed action,
    WarningReceived→cancel included. With GlobalSuccess/GlobalFail terminal the six decision states
    keep their design, but WarningReceived prefers graspPlanning: cancel reaches GlobalSuccess for
    +3 once, while graspPlanning waits in WarningReceived at no cost. Measured, not assumed: both
    halves are asserted so a change to the loader or to terminal handling shows up here.
    """
    from cobot_drake.pomdp import read_pomdpx
    from ..conftest import reference_file

    as_run = read_pomdpx(reference_file("proactive_robot_pomdp.pomdpx"))
    sol = value_iteration(as_run)
    got = {s: as_run.actions[a] for s, a in zip(as_run.states, sol.policy)}
    assert got == {**DESIGN, "NoNeedHelp": "idle", "WarningReceived": "cancel", "GlobalSuccess": "idle",
                   "GlobalFail": "graspPlanning", "TaskRobot": "grasp"}

    m = proactive_reference
    sol = value_iteration(m)
    got = {s: m.actions[a] for s, a in zip(m.states, sol.policy)}
    assert {s: got[s] for s in DESIGN} == DESIGN
    wr = m.state_index("WarningReceived")
    q = dict(zip(m.actions, sol.q[wr]))
    assert q["graspPlanning"] > q["cancel"] > q["idle"]


@pytest.mark.parametrize("transition", [True, False])
def test_both_belief_updaters_fill_the_seam_and_the_particles_approach_the_exact_filter(transition):
    """The exact filter and the particle filter are BeliefUpdaters; with many particles the
    particle filter's belief is the exact one within sampling error, after a move and without."""
    from cobot_drake.pomdp import BeliefUpdater, ExactUpdater, ParticleUpdater
    from cobot_drake.pomdp.random_models import random_pomdp
    m = random_pomdp(np.random.default_rng(3), S=6, A=2, Z=3, zero=0.3)
    exact, particles = ExactUpdater(), ParticleUpdater(40_000, np.random.default_rng(1))
    assert isinstance(exact, BeliefUpdater) and isinstance(particles, BeliefUpdater)
    b = m.initial_belief
    for step in range(4):
        o = int(np.argmax(observation_probabilities(m, b, step % 2)))
        want = exact.update(m, b, step % 2, o, transition)
        got = particles.update(m, b, step % 2, o, transition)
        assert got.sum() == pytest.approx(1.0) and np.abs(got - want).max() < 0.02, (step, got, want)
        b = want


def test_the_particle_filter_recovers_like_the_exact_one_and_needs_a_particle():
    from cobot_drake.pomdp import ParticleUpdater
    m = _two_state()
    with pytest.raises(ImpossibleObservation):
        ParticleUpdater(50, np.random.default_rng(0)).update(m, np.array([1.0, 0.0]), 0, 1)
    recovered = ParticleUpdater(50, np.random.default_rng(0), Recovery.LIKELIHOOD).update(m, np.array([1.0, 0.0]), 0, 1)
    assert recovered == pytest.approx([0.0, 1.0])
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match="at least one particle"):
            ParticleUpdater(bad, np.random.default_rng(0))


def test_the_filter_on_a_sparse_models_rows_is_the_filter_on_its_dense_tables():
    from cobot_drake.pomdp.belief import update
    from cobot_drake.pomdp.problems import rock_sample
    dense, sparse = rock_sample(4, 4), rock_sample(4, 4, sparse=True)
    rng = np.random.default_rng(0)
    b_dense = b_sparse = dense.initial_belief
    for _ in range(6):
        a = int(rng.integers(dense.n_actions))
        p = (b_dense @ dense.T[a]) @ dense.O[a]
        o = int(rng.choice(dense.n_observations, p=p / p.sum()))
        b_dense, b_sparse = update(dense, b_dense, a, o), update(sparse, b_sparse, a, o)
        np.testing.assert_allclose(b_sparse, b_dense, atol=1e-12)
    s, a = int(np.flatnonzero(dense.initial_belief)[0]), 4  # a world step draws from the rows
    nxt, o, r = sparse.sample(s, a, np.random.default_rng(1))
    assert dense.T[a, s, nxt] > 0 and dense.O[a, nxt, o] > 0 and r == pytest.approx(dense.expected_reward[a, s])
