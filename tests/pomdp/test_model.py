import logging

import numpy as np
import pytest

from cobot_drake.pomdp.model import POMDP, ModelError, reward_on_next_state
from cobot_drake.pomdp.problems import tiger


def _args(**over):
    base = dict(name="m", states=["a", "b"], actions=["x"], observations=["o"],
                T=[[[0.5, 0.5], [0.0, 1.0]]], O=[[[1.0], [1.0]]], R=[[1.0, 2.0]], discount=0.9)
    base.update(over)
    return base


def test_valid_model_and_reward_forms():
    m = POMDP.create(**_args())
    assert m.R.shape == (1, 2, 2) and m.R[0, 0, 1] == 1.0  # R(s, a) broadcast over s'
    m2 = POMDP.create(**_args(R=reward_on_next_state([[1.0, 2.0]])))
    assert m2.R[0, 0, 1] == 2.0 and m2.R[0, 1, 0] == 1.0  # R(a, s') broadcast over s
    assert np.allclose(m.expected_reward, [[1.0, 2.0]])
    with pytest.raises(ValueError):
        m.T[0, 0, 0] = 1.0  # tables are read-only


def test_row_not_summing_to_one_names_model_table_action_row():
    with pytest.raises(ModelError, match=r"model 'm': table T, action 'x', state 'b': row sums to 0.9"):
        POMDP.create(**_args(T=[[[0.5, 0.5], [0.0, 0.9]]]))
    with pytest.raises(ModelError, match=r"table O, action 'x', next state 'a'"):
        POMDP.create(**_args(O=[[[0.5], [1.0]]]))


def test_negative_entry_and_bad_shape():
    with pytest.raises(ModelError, match="negative entry"):
        POMDP.create(**_args(T=[[[1.5, -0.5], [0.0, 1.0]]]))
    with pytest.raises(ModelError, match=r"table T has shape \(1, 1, 2\), expected \(1, 2, 2\)"):
        POMDP.create(**_args(T=[[[0.5, 0.5]]]))
    with pytest.raises(ModelError, match="duplicate state names"):
        POMDP.create(**_args(states=["a", "a"]))
    with pytest.raises(ModelError, match="unknown terminal"):
        POMDP.create(**_args(terminal_states=["zzz"]))


def test_normalize_is_explicit_and_logged(caplog):
    with caplog.at_level(logging.WARNING):
        m = POMDP.create(**_args(T=[[[0.5, 0.5], [0.0, 0.9]]], normalize=True))
    assert np.allclose(m.T[0, 1], [0.0, 1.0])
    assert "normalized" in caplog.text and "state 'b'" in caplog.text


def test_terminal_states_are_absorbing_with_zero_reward():
    m = POMDP.create(**_args(actions=["x", "y"], T=[[[0.5, 0.5], [0.3, 0.7]]] * 2, R=[[1.0, 2.0]] * 2,
                             O=[[[1.0], [1.0]]] * 2, terminal_states=["b"]))
    assert np.array_equal(m.T[:, 1], [[0.0, 1.0], [0.0, 1.0]])
    assert np.all(m.R[:, 1, :] == 0.0)
    assert m.terminal.tolist() == [False, True]


def test_mdp_without_observations_observes_the_state():
    m = POMDP.create(name="mdp", states=["a", "b"], actions=["x"], observations=None,
                     T=[[[0.5, 0.5], [0.0, 1.0]]], discount=0.9)
    assert m.fully_observable and m.observations == ("a", "b") and np.array_equal(m.O[0], np.eye(2))


def test_tiger_sizes():
    t = tiger()
    assert (t.n_states, t.n_actions, t.n_observations) == (2, 3, 2)
