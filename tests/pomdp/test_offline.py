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
    s = solve(m, time_limit=60, max_trials=50)  # a cap of trials: the same bounds on any machine
    assert s.lower_bound <= s.upper_bound <= value_iteration(m).values @ m.initial_belief + 1e-9
    assert s.lower_bound > 10.0  # better than exiting at once (10·γ^3 ≈ 8.6)


@pytest.mark.slow
def test_tag_loads_and_solves_within_a_time_limit(tmp_path):
    """The time limit is kept on the solver's clock (here one that ticks 10 ms a reading); its wall
    time is the benchmarks'."""
    p = tmp_path / "tag.pomdpx"
    p.write_text(tag_pomdpx())
    m = read_pomdpx(p, tag_terminal_states())
    ticks = iter(range(1, 10 ** 9))
    s = solve(m, time_limit=8, clock=lambda: 0.01 * next(ticks))
    assert s.elapsed_s <= 8 + 0.05 and s.trials >= 1
    assert -20.0 <= s.lower_bound <= s.upper_bound <= 10.0


def _dense_sawtooth(beliefs, corners, points, values):
    """The sawtooth bound (Hauskrecht 2000) by its dense formula, as a reference:
    U(b) = b·V_c + min(0, min_i c_i(b) (v_i − p_i·V_c)), c_i(b) = min over the support of p_i of b(s)/p_i(s)."""
    base = beliefs @ corners
    if len(points) == 0:
        return base
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = np.where(points > 0, 1.0 / np.where(points > 0, points, 1.0), np.inf)
        # 0 * inf = nan off the support of p_i where b is 0; fmin skips NaN, so those never count
        c = np.fmin.reduce(beliefs[:, None, :] * inverse[None, :, :], axis=2)
    drop = values - points @ corners
    return np.minimum(base, base + (c * drop[None, :]).min(axis=1))


def test_compiled_sawtooth_is_the_dense_one():
    """The support-wise compiled sawtooth on sparse rows gives the dense formula's bound, points
    set aside skipped, and points outside a belief's first and last state never read."""
    from cobot_drake.pomdp import _offline_kernel as kernel
    rng = np.random.default_rng(0)
    S = 40

    def sparse_rows(n, concentration, share):
        rows = rng.dirichlet(np.full(S, concentration), size=n) * (rng.random((n, S)) < share)
        rows[np.arange(n), rng.integers(0, S, n)] += 1e-3  # none empty; supports start and end anywhere
        window = rng.random(n) < 0.5  # half of them within a block of states, as a known position makes them
        lo = rng.integers(0, S - 10, n)
        outside = (np.arange(S)[None, :] < lo[:, None]) | (np.arange(S)[None, :] >= lo[:, None] + 10)
        rows[window[:, None] & outside] = 0.0
        rows[window, lo[window]] += 1e-3
        return rows / rows.sum(axis=1, keepdims=True)

    for _ in range(20):
        points = sparse_rows(25, 0.3, 0.4)
        corners = rng.normal(size=S) + 5.0
        values = points @ corners - rng.random(25)
        beliefs = sparse_rows(30, 0.2, 0.5)
        keep = rng.random(25) < 0.7
        starts, states, probs = kernel.csr_rows(points)
        support = (starts, states, 1.0 / probs)  # the points' rows with 1 / p_i(s)
        got = kernel.sawtooth_rows(*kernel.csr_rows(beliefs), corners, *support, values - points @ corners, keep,
                                   *kernel.point_index(*support[:2]), np.zeros(S))
        want = _dense_sawtooth(beliefs, corners, points[keep], values[keep])
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
        assert np.all(got <= beliefs @ corners + 1e-12)
        assert np.any(got < beliefs @ corners - 1e-9)  # the points do lower the bound


def test_hallway_is_a_navigation_pomdp_the_solver_bounds():
    from cobot_drake.pomdp.problems import hallway
    m = hallway()
    assert (m.n_states, m.n_actions) == (60, 5) and m.n_observations == 22
    assert np.allclose(m.T.sum(axis=2), 1.0) and np.allclose(m.O.sum(axis=2), 1.0)
    s = solve(m, time_limit=60, max_trials=20)
    assert 0.0 < s.lower_bound <= s.upper_bound <= value_iteration(m).values @ m.initial_belief + 1e-9
    with pytest.raises(ValueError, match="not a free cell"):
        hallway(goal=(0, 0))


def test_factored_rocksample_is_the_flat_one(tmp_path):
    """rock_sample_pomdpx's factored file read back has the flat model's MDP value and blind
    bound (its exit is one state per rock configuration, all worth 0)."""
    from cobot_drake.pomdp.mdp import blind_policy_values
    from cobot_drake.pomdp.problems import rock_sample_pomdpx
    for n, k in [(4, 4), (5, 3)]:
        flat = rock_sample(n, k)
        path = tmp_path / f"rs{n}{k}.pomdpx"
        path.write_text(rock_sample_pomdpx(n, k))
        factored = read_pomdpx(path)
        assert factored.n_states == n * n * 2 ** k + 2 ** k
        for f in (lambda m: value_iteration(m).values, lambda m: blind_policy_values(m).max(axis=0)):
            assert f(flat) @ flat.initial_belief == pytest.approx(f(factored) @ factored.initial_belief, abs=1e-9)


def test_a_sparse_model_solves_as_its_dense_twin():
    """rock_sample(sparse=True) is the dense model with sparse rows: the same initial bounds and,
    for a trial cap, the same solve (the sparse FIB and blind values differ in rounding only)."""
    from cobot_drake.pomdp.mdp import blind_policy_values, value_iteration
    from cobot_drake.pomdp.offline import _Bounds
    dense, sparse = rock_sample(), rock_sample(sparse=True)
    np.testing.assert_allclose(sparse.blind_policy_values(), blind_policy_values(dense), atol=1e-9)
    np.testing.assert_allclose(sparse.mdp_values(), value_iteration(dense).values, atol=1e-6)
    np.testing.assert_allclose(_Bounds(sparse).corners, _Bounds(dense).corners, atol=1e-6)
    a, b = (solve(m, time_limit=60, max_trials=40) for m in (dense, sparse))
    assert a.lower_bound == pytest.approx(b.lower_bound, abs=1e-6)
    assert a.upper_bound == pytest.approx(b.upper_bound, abs=1e-6)
    policy = AlphaVectorPolicy(b)
    assert policy.plan(sparse.initial_belief).action == AlphaVectorPolicy(a).plan(dense.initial_belief).action


def test_sparse_model_errors_name_the_table():
    from cobot_drake.pomdp.model import ModelError
    from cobot_drake.pomdp.sparse import SparsePOMDP
    O, R = np.ones((1, 2, 1)), np.zeros((1, 2))
    good = dict(discount=0.9, initial_belief=[1.0, 0.0])
    m = SparsePOMDP.create("m", ["a", "b"], ["go"], ["o"], [(0, 0, 1, 1.0), (0, 1, 1, 1.0)], O, R, **good)
    assert m.step(np.array([1.0, 0.0]), 0).tolist() == [0.0, 1.0]
    with pytest.raises(ModelError, match=r"T\[go, a\] sums to 0.5"):
        SparsePOMDP.create("m", ["a", "b"], ["go"], ["o"], [(0, 0, 1, 0.5), (0, 1, 1, 1.0)], O, R, **good)
    with pytest.raises(ModelError, match="next state index 7"):
        SparsePOMDP.create("m", ["a", "b"], ["go"], ["o"], [(0, 0, 7, 1.0), (0, 1, 1, 1.0)], O, R, **good)
    with pytest.raises(ModelError, match="initial belief"):
        SparsePOMDP.create("m", ["a", "b"], ["go"], ["o"], [(0, 0, 1, 1.0), (0, 1, 1, 1.0)], O, R, discount=0.9,
                           initial_belief=[0.5, 0.2])


def test_qmdp_is_the_fast_informed_bound_with_the_next_state_observed():
    """The value-iteration kernel gives, number for number, what the FIB kernel gives with an
    identity observation row per (a, s'), which it replaced at 1/A of the work."""
    from cobot_drake.pomdp import _bound_kernel as kernel
    from cobot_drake.pomdp.offline import _rows
    for model in (tiger(), rock_sample(), rock_sample(sparse=True)):
        transitions, _ = _rows(model)
        R, terminal = np.array(model.expected_reward), np.array(model.terminal)
        A, S = R.shape
        identity = (np.arange(A * S + 1, dtype=np.int64), np.tile(np.arange(S, dtype=np.int64), A), np.ones(A * S))
        fib = kernel.fast_informed_bound(*transitions, *identity, S, R, model.discount, terminal, np.zeros((A, S)),
                                         1e-9, 100_000)
        assert np.array_equal(kernel.qmdp(*transitions, R, model.discount, terminal, 1e-9, 100_000), fib)


def test_a_prune_keeps_the_bound_at_every_belief_backed_up_and_drops_the_vectors_best_at_none():
    """The lower bound's prune keeps, at every belief backed up so far and at the root, the value
    it had; the vectors it drops are those best at none of them."""
    from cobot_drake.pomdp.offline import _Bounds
    from cobot_drake.pomdp.offline_rows import row, sparse_belief
    m = rock_sample(sparse=True)
    rng = np.random.default_rng(3)
    bounds = _Bounds(m)
    bounds.root = sparse_belief(np.asarray(m.initial_belief))
    visited, b = [], bounds.root
    for _ in range(60):  # random walks from the root; each belief reached is backed up
        bounds.backup_lower(b)
        visited.append(b)
        p, live, rows = bounds.successors(b, int(rng.integers(m.n_actions)))
        b = bounds.root if not len(live) or rng.random() < 0.15 else row(rows, int(rng.choice(len(live),
                                                                                             p=p[live] / p[live].sum())))
    before = [bounds.lower(v) for v in visited + [bounds.root]]
    n_before = len(bounds.alphas)
    best_somewhere = {int(np.argmax(bounds.alphas[:, v[0]] @ v[1])) for v in visited + [bounds.root]}
    bounds.prune_lower()
    assert [bounds.lower(v) for v in visited + [bounds.root]] == before
    assert len(bounds.alphas) == len(best_somewhere) < n_before


def test_a_solve_keeps_its_time_limit_inside_a_trial(monkeypatch):
    """The clock is read inside a trial: a limit reached while backing up ends the solve there
    (each backup keeps the bounds valid). Each backup takes 1 s of an injected clock."""
    from cobot_drake.pomdp import offline
    now = [0.0]
    backup = offline._Bounds.backup_lower

    def slow_backup(self, b):
        now[0] += 1.0
        return backup(self, b)

    monkeypatch.setattr(offline._Bounds, "backup_lower", slow_backup)
    sol = solve(rock_sample(), time_limit=20.0, clock=lambda: now[0])
    assert sol.elapsed_s <= 21.0 and sol.lower_bound <= sol.upper_bound  # on the injected clock; 34 when only trials read it


def test_the_compiled_backup_is_the_point_based_backup_by_its_formula():
    """The backup on a sparse belief, the actions that reach the same next states sharing one
    matrix product, is the textbook one: per action and observation the first vector best at
    b·T_a·diag(O_a,o), α_a = R_a + γ T_a Σ_o O_a,o α_a,o (0 at a terminal state), and the first
    action best at b."""
    from cobot_drake.pomdp import _offline_kernel as kernel
    from cobot_drake.pomdp.model import POMDP
    from cobot_drake.pomdp.offline import _rows
    from cobot_drake.pomdp.offline_rows import sparse_belief
    from cobot_drake.pomdp.random_models import sparse_rows
    rng = np.random.default_rng(5)
    S, A, Z, n = 12, 5, 3, 6
    for trial in range(30):
        T = sparse_rows(rng, (A, S, S), 0.6)
        T[1] = T[2] = T[3] = np.eye(S)  # three sensing actions: the state stays, one gather for the three
        m = POMDP.create(name="r", states=[f"s{i}" for i in range(S)], actions=[f"a{i}" for i in range(A)],
                         observations=[f"o{i}" for i in range(Z)], T=T, O=sparse_rows(rng, (A, S, Z), 0.5),
                         R=rng.normal(size=(A, S, S)), discount=0.9, initial_belief=sparse_rows(rng, (S,), 0.4),
                         terminal_states=["s0"] if trial % 2 else [])
        alphas = rng.normal(size=(n, S))
        b = m.initial_belief
        values, vectors = [], []
        for a in range(A):
            reach = (b * ~m.terminal) @ m.T[a]
            chosen = [int(np.argmax(alphas @ (reach * m.O[a, :, o]))) for o in range(Z)]
            vec = sum(m.O[a, :, o] * alphas[chosen[o]] for o in range(Z))
            alpha = np.where(m.terminal, 0.0, m.expected_reward[a] + m.discount * m.T[a] @ vec)
            values.append(alpha @ b)
            vectors.append(alpha)
        want = int(np.argmax(values))
        scratch, mark = np.zeros(S), np.zeros(S, dtype=bool)
        alpha, action, value = kernel.backup_lower(*sparse_belief(b), alphas, n, *_rows(m)[0], *_rows(m)[1], Z,
                                                   np.array(m.expected_reward), m.discount, np.array(m.terminal),
                                                   scratch, mark)
        assert action == want
        np.testing.assert_allclose(alpha, vectors[want], rtol=0, atol=1e-12)
        assert value == pytest.approx(values[want], abs=1e-12)
        assert not scratch.any() and not mark.any()  # the work arrays handed back as they came
