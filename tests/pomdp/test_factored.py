"""A factored POMDPX file in the sparse model: the same model as the dense reader gives, chosen
by itself when the dense tables would not fit, and solved by the pomdp command."""


import numpy as np
import pytest

from cobot_drake.pomdp import read_model, read_pomdpx
from cobot_drake.pomdp.factored import read_pomdpx_sparse
from cobot_drake.pomdp.problems import rock_sample_pomdpx
from cobot_drake.pomdp.sparse import SparsePOMDP
from tests.conftest import run_cli


@pytest.fixture(scope="module")
def rocksample(tmp_path_factory):
    path = tmp_path_factory.mktemp("rs") / "rs44.pomdpx"
    path.write_text(rock_sample_pomdpx(4, 4))
    return path


def test_the_sparse_reader_gives_the_dense_readers_model(rocksample):
    dense, sparse = read_pomdpx(rocksample), read_pomdpx_sparse(rocksample)
    assert sparse.states == dense.states and sparse.observations == dense.observations
    T = np.zeros_like(dense.T)
    starts, nxt, p = sparse.transitions
    for row in range(dense.n_actions * dense.n_states):
        a, s = divmod(row, dense.n_states)
        T[a, s, nxt[starts[row]:starts[row + 1]]] = p[starts[row]:starts[row + 1]]
    assert np.allclose(T, dense.T) and np.allclose(sparse.O, dense.O)
    assert np.allclose(sparse.expected_reward, dense.expected_reward)
    assert np.allclose(sparse.initial_belief, dense.initial_belief) and sparse.discount == dense.discount


def test_a_model_whose_dense_tables_do_not_fit_is_read_sparse(rocksample, monkeypatch):
    assert not isinstance(read_model(rocksample), SparsePOMDP)
    monkeypatch.setenv("COBOT_DRAKE_MAX_MODEL_MIB", "1")  # RockSample(4,4) densely: 14 MB
    assert isinstance(read_model(rocksample), SparsePOMDP)


def test_the_pomdp_command_solves_it_and_says_what_needs_dense_tables(rocksample, tmp_path, monkeypatch):
    monkeypatch.setenv("COBOT_DRAKE_MAX_MODEL_MIB", "1")
    solve = run_cli(["pomdp", "solve", rocksample, "--timeout", "3", "--target-gap", "0.2", "-o",
                     tmp_path / "rs.policy"])
    assert solve.returncode == 0, solve.stderr
    assert "policy written" in solve.stdout and (tmp_path / "rs.policy").read_text().count("<Vector") >= 1
    simulate = run_cli(["pomdp", "simulate", rocksample, "--policy-file", tmp_path / "rs.policy"])
    assert simulate.returncode == 2 and "needs dense tables" in simulate.stderr


def test_the_pomdp_command_evaluates_despot_on_the_sparse_model(rocksample, monkeypatch):
    monkeypatch.setenv("COBOT_DRAKE_MAX_MODEL_MIB", "1")
    run = run_cli(["pomdp", "evaluate", rocksample, "--planner", "despot", "--episodes", "2", "--steps", "5",
                   "--trials", "5", "--json"])
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("SparsePOMDP('rs44', 272 states") and len(run.stdout.splitlines()[0]) < 200, run.stdout
    import json
    assert json.loads(run.stdout.strip().splitlines()[-1])["episodes"] == 2
    pomcp = run_cli(["pomdp", "evaluate", rocksample, "--planner", "pomcp", "--episodes", "1"])
    assert pomcp.returncode == 2 and "needs dense tables with --planner pomcp" in pomcp.stderr, pomcp.stderr


def test_the_observation_rows_are_built_factor_by_factor_without_a_dense_table(rocksample, monkeypatch):
    """The sparse reader never builds the dense (A, S, Z) observation table: its rows equal the
    dense reader's O, read under a limit that the dense O alone would exceed."""
    dense = read_pomdpx(rocksample)
    A, S, Z = dense.O.shape
    monkeypatch.setenv("COBOT_DRAKE_MAX_MODEL_MIB", str(A * S * Z * 8 / 2 ** 20 / 2))
    sparse = read_pomdpx_sparse(rocksample)
    starts, obs, probs = sparse.observation_rows
    assert len(obs) < A * S * Z / 4  # few observations per (a, s')
    O = np.zeros((A * S, Z))
    for row in range(A * S):
        O[row, obs[starts[row]:starts[row + 1]]] = probs[starts[row]:starts[row + 1]]
    assert np.array_equal(O.reshape(A, S, Z), dense.O)
    with pytest.raises(Exception, match="a dense O"):
        sparse.O
