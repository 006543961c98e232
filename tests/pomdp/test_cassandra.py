"""Cassandra's .pomdp format: what we write reads back, the classic files' forms read as they mean,
and a broken file is one line naming the file and the line."""

from pathlib import Path

import numpy as np
import pytest

from cobot_drake.pomdp import CassandraError, read_cassandra, read_model, write_cassandra, write_pomdpx
from cobot_drake.pomdp.problems import hallway, rock_sample, tiger
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[2]

TIGER_95 = """# the classic tiger.95.POMDP
discount: 0.95
values: reward
states: tiger-left tiger-right
actions: listen open-left open-right
observations: tiger-left tiger-right

T:listen
identity
T:open-left
uniform
T:open-right
uniform

O:listen
0.85 0.15
0.15 0.85
O:open-left
uniform
O:open-right
uniform

R:listen : * : * : * -1
R:open-left : tiger-left : * : * -100
R:open-left : tiger-right : * : * 10
R:open-right : tiger-left : * : * 10
R:open-right : tiger-right : * : * -100
"""


@pytest.mark.parametrize("make", [tiger, hallway, lambda: rock_sample(4, 2)], ids=["tiger", "hallway", "rocksample"])
def test_what_we_write_reads_back_identically(tmp_path, make):
    model = make()
    write_cassandra(model, tmp_path / "m.pomdp")
    back = read_cassandra(tmp_path / "m.pomdp")
    assert back.states == model.states and back.actions == model.actions and back.observations == model.observations
    for table in ("T", "O", "R", "initial_belief"):
        assert np.allclose(getattr(back, table), getattr(model, table)), table
    assert back.discount == model.discount


def test_the_classic_tiger_file(tmp_path):
    path = tmp_path / "tiger.95.POMDP"
    path.write_text(TIGER_95)
    m = read_model(path)  # not .pomdp by its suffix: told apart from XML by its first character
    ours = tiger()
    assert np.allclose(m.T, ours.T) and np.allclose(m.O, ours.O) and np.allclose(m.R, ours.R)
    assert np.allclose(m.initial_belief, [0.5, 0.5])  # no start: uniform


def test_counts_indices_start_forms_costs_and_rewards_by_observation(tmp_path):
    path = tmp_path / "forms.pomdp"
    path.write_text("""discount: 0.9
values: cost
states: 3
actions: 2
observations: 2
start include: s1 2
T: * : 0 : 1 1.0
T: * : 1
0 0 1
T: 0 : 2
uniform
T: 1 : 2 : 2 1.0
O: * : 0
1 0
O: * : 1 : 0 0.25
O: * : 1 : 1 0.75
O: * : 2
uniform
R: * : * : * : * 1
R: 0 : 0 : 1 : 0 4
R: 1 : 0 : 1 : 0 4
R: 1 : 0 : 1 : * 2
""")
    m = read_cassandra(path)
    assert m.states == ("s0", "s1", "s2") and m.actions == ("a0", "a1") and m.observations == ("o0", "o1")
    assert np.allclose(m.initial_belief, [0, 0.5, 0.5])
    assert np.allclose(m.T[0, 2], [1 / 3] * 3) and np.allclose(m.T[1, 2], [0, 0, 1]) and m.T[0, 1, 2] == 1
    assert np.allclose(m.O[0, 1], [0.25, 0.75])
    assert m.R[0, 2, 2] == -1.0  # cost 1 is reward -1
    assert m.R[0, 0, 1] == pytest.approx(-(0.25 * 4 + 0.75 * 1))  # one observation's cost, weighed by its chance
    assert m.R[1, 0, 1] == -2.0  # a later entry for every observation overwrites the single one
    other = tmp_path / "excl.pomdp"
    other.write_text(path.read_text().replace("start include: s1 2", "start exclude: 0"))
    assert np.allclose(read_cassandra(other).initial_belief, [0, 0.5, 0.5])
    named = tmp_path / "named.pomdp"
    named.write_text(path.read_text().replace("start include: s1 2", "start: s2"))
    assert np.allclose(read_cassandra(named).initial_belief, [0, 0, 1])


@pytest.mark.parametrize("change, message", [
    (("T:listen\nidentity", "T:listen\n1 0 0 1 7"), "line 8: T: listen: expected 4 numbers, found 5"),
    (("R:listen : * : * : * -1", "R:listen : tiger-middle : * : * -1"), "line 23: 'tiger-middle' is not one of the states"),
    (("O:listen\n0.85 0.15", "O:listen\n0.85 loud"), "line 16: O: listen: 'loud' is not a number"),
    (("discount: 0.95\n", ""), "no 'discount:' entry"),
    (("values: reward", "values: money"), "line 3: values: expected 'reward' or 'cost', found 'money'"),
])
def test_a_broken_file_is_one_line_naming_the_file_and_the_line(tmp_path, change, message):
    path = tmp_path / "tiger.pomdp"
    path.write_text(TIGER_95.replace(*change))
    with pytest.raises(CassandraError) as exc:
        read_cassandra(path)
    assert str(path) in str(exc.value) and message in str(exc.value), str(exc.value)


def test_rows_that_do_not_sum_to_one_are_refused_or_normalised(tmp_path):
    path = tmp_path / "t.pomdp"
    path.write_text(TIGER_95.replace("0.85 0.15\n0.15 0.85", "0.85 0.10\n0.15 0.85"))
    with pytest.raises(CassandraError.__mro__[1]):  # a ModelError naming the table
        read_cassandra(path)
    assert read_cassandra(path, normalize=True).O[0, 0].sum() == pytest.approx(1.0)


def test_the_pomdp_command_solves_a_pomdp_file_it_wrote(tmp_path):
    write_cassandra(tiger(), tmp_path / "tiger.pomdp")
    write_pomdpx(tiger(), tmp_path / "tiger.pomdpx")
    values = []
    for name in ("tiger.pomdp", "tiger.pomdpx"):
        proc = run_cli(["pomdp", "solve", tmp_path / name, "--time-limit", "5", "--json", "-o",
                        tmp_path / f"{name}.policy"])
        assert proc.returncode == 0, proc.stderr
        values.append(proc.stdout.strip().splitlines()[-1])
    import json
    a, b = (json.loads(v) for v in values)
    assert a["lower_bound"] == pytest.approx(b["lower_bound"], abs=1e-6)
