"""A human MDP loaded from POMDPX keeps the behaviour its file defines."""

import warnings
from pathlib import Path

import numpy as np
import pytest

from cobot_drake.cell import HumanModelWarning, make_cell
from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.human_types import (HUMAN_ACTIONS, HUMAN_STATES, WORKING_STATES, default_human_types, despot_style, load_human_type_pomdpx)
from cobot_drake.pomdp import read_pomdpx, value_iteration, write_pomdpx
from cobot_drake.scenario import ScenarioConfig
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[2]
HAND = REPO / "tests" / "data" / "human_despot_style.pomdpx"  # written by hand, DESPOT style


def _greedy(mdp, states=WORKING_STATES):
    policy = value_iteration(mdp).policy
    return {s: mdp.actions[policy[mdp.state_index(s)]] for s in states}


@pytest.mark.parametrize("name", ["normal", "stubborn", "distracted", "tired"])
def test_each_shipped_type_round_trips_in_the_despot_style(tmp_path, name):
    ours = default_human_types()[name]
    path = tmp_path / f"{name}.pomdpx"
    write_pomdpx(despot_style(ours), path)
    written = read_pomdpx(path)
    gs = written.state_index("GlobalSuccess")
    assert np.all(written.T[:, gs, gs] == 1.0) and np.all(written.R[:, gs, gs] > 0)  # absorbing, paying per step
    loaded = load_human_type_pomdpx(path, name)
    assert not loaded.mdp.terminal[gs] and written.implicit_terminal_states() == ("GlobalFail",)
    assert _greedy(loaded.mdp) == _greedy(ours.mdp)
    others = [i for i in range(len(HUMAN_STATES)) if i != gs]  # in GlobalSuccess ours is worth 0, theirs r
    assert np.allclose(value_iteration(loaded.mdp).values[others], value_iteration(ours.mdp).values[others])
    working = [HUMAN_STATES.index(s) for s in WORKING_STATES]
    assert np.array_equal(loaded.policy[working].argmax(1), ours.policy[working].argmax(1))  # walking away as ours


def test_forcing_terminals_on_a_despot_style_file_flips_its_policy():
    as_written = _greedy(read_pomdpx(HAND))
    loaded = load_human_type_pomdpx(HAND, "stubborn")
    assert _greedy(loaded.mdp) == as_written == {s: "graspAttempt" for s in WORKING_STATES}
    forced = load_human_type_pomdpx(HAND, "stubborn", terminal=("GS", "GF"))
    assert _greedy(forced.mdp) == {s: "lookAround" for s in WORKING_STATES}  # finishing is worth nothing now
    with pytest.raises(ConfigError, match="unknown human state"):
        load_human_type_pomdpx(HAND, "stubborn", terminal=("Done",))


def _costly_grasp(tmp_path):
    """HAND with a lift that costs 3 instead of 1: with GlobalSuccess forced terminal (worth nothing)
    she all but never lifts."""
    path = tmp_path / "costly.pomdpx"
    text = HAND.read_text()
    old = "<Instance>graspAttempt *</Instance><ValueTable>-1</ValueTable>"
    assert old in text
    path.write_text(text.replace(old, "<Instance>graspAttempt *</Instance><ValueTable>-3</ValueTable>"))
    return path


def test_the_plausibility_check_warns_on_a_type_that_never_grasps_and_strict_refuses(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the file as written is a working human: no warning
        make_cell(ScenarioConfig(robot="none", tasks=1, human_models=(("stubborn", str(HAND), None),)))
    forced = (("stubborn", str(_costly_grasp(tmp_path)), ("GlobalSuccess", "GlobalFail")),)
    with pytest.warns(HumanModelWarning) as record:
        make_cell(ScenarioConfig(robot="none", tasks=1, human_models=forced))
    text = " ".join(str(w.message) for w in record)
    assert "never chooses graspAttempt" in text and "'stubborn'" in text
    with pytest.raises(ConfigError, match="never chooses graspAttempt"):
        make_cell(ScenarioConfig(robot="none", tasks=1, human_models=forced, strict=True))
    greedy = load_human_type_pomdpx(HAND, "stubborn", policy="greedy", terminal=("GS", "GF"))
    from cobot_drake.cell import check_human_type
    assert "never chooses graspAttempt" in check_human_type(greedy, ScenarioConfig())[0]


def test_the_plausibility_check_refuses_a_type_that_grasps_but_never_finishes():
    """She lifts only when Tired, a state this type never reaches: she chooses graspAttempt,
    yet wins none of the ten tasks alone."""
    import dataclasses
    from cobot_drake.cell import check_human_type
    normal = default_human_types()["normal"]
    policy = normal.policy.copy()
    grasp, idle = HUMAN_ACTIONS.index("graspAttempt"), HUMAN_ACTIONS.index("idle")
    for s in ("Evaluating", "FailedToGrasp", "NoAttention", "RobotIsWarned"):
        i = HUMAN_STATES.index(s)
        policy[i, idle] += policy[i, grasp]
        policy[i, grasp] = 0.0
    stalls = dataclasses.replace(normal, policy=policy)
    problems = check_human_type(stalls, ScenarioConfig())
    assert problems == ["alone it won none of 10 tasks (every one failed at t_max)"]


def test_a_pomdpx_type_picks_its_actions_as_the_type_it_replaces(tmp_path):
    """The file holds the MDP; her decision noise is the registered type's (softmax at 0.4)."""
    from cobot_drake.collab.human_types import default_human_types, despot_style
    from cobot_drake.pomdp import write_pomdpx
    ours = default_human_types()["stubborn"]
    path = tmp_path / "stubborn.pomdpx"
    write_pomdpx(despot_style(ours), path)
    loaded = load_human_type_pomdpx(path, "stubborn", base=ours)
    assert (loaded.policy_kind, loaded.temperature) == ("softmax", 0.4)
    assert np.allclose(loaded.policy, ours.policy, atol=1e-6)
    assert load_human_type_pomdpx(path, "stubborn").policy_kind == "greedy"  # no base: greedy, as before


@pytest.mark.slow
def test_the_cli_takes_terminal_states_and_warns_on_stderr(tmp_path):
    base = ["--robot", "none", "--tasks", "1", "--out", tmp_path, "--overwrite"]  # three runs into one folder
    ok = run_cli(base + ["--human-model", f"normal={HAND}"])
    assert ok.returncode == 0 and "warning" not in ok.stderr, ok.stderr
    costly = _costly_grasp(tmp_path)
    warned = run_cli(base + ["--human-model", f"normal={costly}:terminal=GS,GF"])
    assert warned.returncode == 0 and "warning: human type 'normal'" in warned.stderr and "Traceback" not in warned.stderr
    strict = run_cli(base + ["--human-model", f"normal={costly}:terminal=GS,GF", "--strict"])
    assert strict.returncode == 2 and "never chooses graspAttempt" in strict.stderr


def test_a_scenario_yaml_names_the_terminal_states(tmp_path):
    from cobot_drake.scenario import load_scenario
    (tmp_path / "h.pomdpx").write_bytes(HAND.read_bytes())
    f = tmp_path / "s.yaml"
    f.write_text("robot: none\nhuman_models:\n  tired: {file: h.pomdpx, terminal: [GlobalSuccess]}\n")
    cfg = load_scenario(f)
    assert cfg.human_models == (("tired", str(tmp_path / "h.pomdpx"), ("GlobalSuccess",)),)
