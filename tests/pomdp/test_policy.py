"""Policy files in SARSOP's .policy XML: ours read back, pomdpsol's read by us, ours read by
pomdpsim (when the anchors are built), and a wrong file refused naming it."""

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from cobot_drake.pomdp import solve, write_cassandra
from cobot_drake.pomdp.policy import PolicyError, PolicyFile, read_policy, write_policy
from cobot_drake.pomdp.problems import tiger
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[2]
POMDPSIM = REPO / ".anchors" / "pomdpsim"  # benchmarks/anchors.py builds it from ../shared/anchors

# what pomdpsol 2.0 wrote for Tiger (its format, to the letter)
SARSOP_TIGER = """<?xml version="1.0" encoding="ISO-8859-1"?>
<Policy version="0.1" type="value" model="tiger.pomdp" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="policyx.xsd">
<AlphaVector vectorLength="2" numObsValue="1" numVectors="5">
<Vector action="1" obsValue="0">-81.5975 28.4025 </Vector>
<Vector action="0" obsValue="0">3.01448 24.6954 </Vector>
<Vector action="0" obsValue="0">24.6954 3.01452 </Vector>
<Vector action="2" obsValue="0">28.4025 -81.5975 </Vector>
<Vector action="0" obsValue="0">19.3711 19.3711 </Vector>
</AlphaVector> </Policy>
"""


@pytest.fixture(scope="module")
def tiger_solution():
    return solve(tiger(), time_limit=5.0)


def test_our_policy_reads_back_exactly(tmp_path, tiger_solution):
    write_policy(tiger_solution.alphas, tiger_solution.alpha_actions, tmp_path / "t.policy", "tiger.pomdp")
    alphas, actions = read_policy(tmp_path / "t.policy", 2, 3)
    assert np.array_equal(alphas, tiger_solution.alphas) and np.array_equal(actions, tiger_solution.alpha_actions)
    policy = PolicyFile(tiger(), alphas, actions)
    assert policy.value(tiger().initial_belief) == pytest.approx(tiger_solution.lower_bound, abs=1e-9)


def test_pomdpsols_policy_acts_as_it_should(tmp_path):
    (tmp_path / "s.policy").write_text(SARSOP_TIGER)
    policy = PolicyFile.read(tmp_path / "s.policy", tiger())
    assert policy.plan(np.array([0.5, 0.5])).action == 0  # listen when unsure
    assert policy.plan(np.array([0.99, 0.01])).action == 2  # the tiger is left: open right
    assert policy.value([0.5, 0.5]) == pytest.approx(19.3711)


@pytest.mark.parametrize("text, reason", [
    (SARSOP_TIGER.replace('vectorLength="2"', 'vectorLength="3"').replace("19.3711 19.3711", "1 2 3"), "3 values"),
    (SARSOP_TIGER.replace('action="2"', 'action="7"'), "action 7"),
    ("<Policy/>", "no <Policy><AlphaVector>"),
    ("not xml", "not a policy file"),
])
def test_a_wrong_policy_file_is_refused_naming_it(tmp_path, text, reason):
    (tmp_path / "bad.policy").write_text(text)
    with pytest.raises(PolicyError) as exc:
        PolicyFile.read(tmp_path / "bad.policy", tiger())
    assert "bad.policy" in str(exc.value) and reason in str(exc.value), str(exc.value)


@pytest.mark.skipif(not POMDPSIM.is_file(), reason="pomdpsim is not built (python benchmarks/bench_offline.py builds it)")
def test_pomdpsim_reads_our_policy_and_gets_our_value(tmp_path, tiger_solution):
    write_cassandra(tiger(), tmp_path / "tiger.pomdp")
    write_policy(tiger_solution.alphas, tiger_solution.alpha_actions, tmp_path / "t.policy", "tiger.pomdp")
    sim = subprocess.run([str(POMDPSIM), "--simLen", "100", "--simNum", "2000", "--srand", "1", "--policy-file",
                          str(tmp_path / "t.policy"), str(tmp_path / "tiger.pomdp")], capture_output=True, text=True,
                         timeout=300, cwd=tmp_path)
    assert sim.returncode == 0, sim.stdout + sim.stderr
    theirs, low, high = map(float, re.search(r"2000\s+([-\d.]+)\s+\(([-\d.]+),\s*([-\d.]+)\)", sim.stdout).groups())
    ours = run_cli(["pomdp", "simulate", tmp_path / "tiger.pomdp", "--policy-file", tmp_path / "t.policy", "--simNum",
                    "2000", "--json"])
    import json
    mine = json.loads(ours.stdout.strip().splitlines()[-1])
    # the two means differ by less than their two 95 % half-widths combined (both are simulations,
    # each from a fixed seed: pomdpsim's default seed is the time, which made this test fail now and then)
    assert abs(mine["mean_return"] - theirs) <= mine["ci95"] + (high - low) / 2


def test_a_policy_simulated_all_episodes_at_once_is_evaluate_number_for_number(tiger_solution):
    """``pomdp simulate`` steps every episode at once; on a model where no episode ends early it
    draws each episode's numbers in the order ``evaluate`` does, so the returns are the same."""
    from cobot_drake.pomdp.evaluate import evaluate, simulate_alpha_policy
    model = tiger()
    policy = PolicyFile(model, tiger_solution.alphas, tiger_solution.alpha_actions)
    one_by_one = evaluate(model, policy, 300, 40, np.random.default_rng(4))
    at_once = simulate_alpha_policy(model, policy.alphas, policy.actions, 300, 40, np.random.default_rng(4))
    assert np.array_equal(one_by_one.returns, at_once.returns) and len(at_once.decision_times_s) == 300 * 40


def test_a_policy_simulated_at_once_agrees_with_evaluate_where_episodes_end_early():
    """RockSample ends when the rover exits: the episodes draw apart after an early end, and the
    two estimates of the same policy agree within their intervals."""
    from cobot_drake.pomdp.evaluate import evaluate, simulate_alpha_policy
    from cobot_drake.pomdp.problems import rock_sample
    model = rock_sample()
    ticks = iter(range(1, 10 ** 9))  # the solver's clock (1 ms a reading): the gap, not the machine, ends it
    sol = solve(model, time_limit=30.0, target_gap=0.5, clock=lambda: 0.001 * next(ticks))
    policy = PolicyFile(model, sol.alphas, sol.alpha_actions)
    one_by_one = evaluate(model, policy, 200, 60, np.random.default_rng(5))
    at_once = simulate_alpha_policy(model, policy.alphas, policy.actions, 200, 60, np.random.default_rng(5))
    assert model.terminal.any() and abs(one_by_one.mean_return - at_once.mean_return) <= one_by_one.ci95 + at_once.ci95
    assert at_once.mean_return <= sol.upper_bound + at_once.ci95
