import numpy as np
import pytest

from cobot_drake.pomdp import POMDPXError, read_pomdpx, write_cassandra, write_pomdpx
from cobot_drake.pomdp.problems import rock_sample, tag_pomdpx, tag_terminal_states, tiger

from ..conftest import reference_file

ARRAYS = ("T", "O", "R", "initial_belief", "terminal")


def _same(a, b):
    return (a.states, a.actions, a.observations, a.discount) == (b.states, b.actions, b.observations, b.discount) \
        and all(np.array_equal(getattr(a, k), getattr(b, k)) for k in ARRAYS)


def test_reads_reference_proactive_model(proactive_reference):
    m = proactive_reference
    assert (m.n_states, m.n_actions, m.n_observations) == (11, 5, 12)
    assert m.discount == 0.98 and m.initial_belief[m.state_index("TaskHuman")] == 1.0
    assert m.actions == ("idle", "grasp", "cancel", "point", "graspPlanning")
    th, nh, gs = (m.state_index(s) for s in ("TaskHuman", "NeedsHelp", "GlobalSuccess"))
    assert m.T[m.action_index("grasp"), nh, gs] == pytest.approx(0.82)
    assert m.T[m.action_index("idle"), th, th] == pytest.approx(0.30)
    # R(a, s'): entering GlobalSuccess by cancel earns 3, by idle 6; terminal states earn nothing after
    assert m.R[m.action_index("cancel"), th, gs] == 3.0 and m.R[m.action_index("idle"), th, gs] == 6.0
    assert np.all(m.R[:, gs, :] == 0.0) and m.terminal.sum() == 2
    assert m.O[0, m.state_index("WarningReceived"), 6] == pytest.approx(0.89)


def test_reads_reference_reactive_mdp(reactive_reference):
    m = reactive_reference
    assert m.fully_observable and m.n_states == 6 and m.n_actions == 3
    assert m.observations == m.states
    hnh, gs = m.state_index("HumanNeedsHelp"), m.state_index("GlobalSuccess")
    assert m.T[m.action_index("grasp"), hnh, gs] == pytest.approx(0.75)
    assert m.R[m.action_index("grasp"), hnh, m.state_index("TaskHuman")] == -3.0


@pytest.mark.parametrize("make", [tiger, rock_sample])
def test_round_trip_is_exact(tmp_path, make):
    m = make()
    write_pomdpx(m, tmp_path / "m.pomdpx")
    back = read_pomdpx(tmp_path / "m.pomdpx", [s for s, t in zip(m.states, m.terminal) if t], name=m.name)
    assert _same(m, back)


def test_round_trip_reference(tmp_path, proactive_reference, reactive_reference):
    for m, term in ((proactive_reference, ["GlobalSuccess", "GlobalFail"]), (reactive_reference, [])):
        write_pomdpx(m, tmp_path / "m.pomdpx")
        assert _same(m, read_pomdpx(tmp_path / "m.pomdpx", term, name=m.name))


def test_factored_tag_flattens_to_870_states(tmp_path):
    path = tmp_path / "tag.pomdpx"
    path.write_text(tag_pomdpx())
    m = read_pomdpx(path, tag_terminal_states())
    assert m.n_states == 870 and m.n_actions == 5 and m.n_observations == 2 * 29
    # tagging on the opponent's cell: +10 and the opponent becomes tagged
    s = m.state_index("c3_1|c3_1")
    tag = m.action_index("tag")
    assert m.R[tag, s, m.state_index("c3_1|tagged")] == 10.0
    assert m.T[tag, s, m.state_index("c3_1|tagged")] == 1.0
    # the robot variable is fully observed: the observation names it, and 'seen' when co-located
    assert m.O[0, s, m.observation_index("yes|c3_1")] == 1.0
    assert m.O[0, m.state_index("c3_1|c4_1"), m.observation_index("no|c3_1")] == 1.0
    assert m.initial_belief.sum() == pytest.approx(1.0) and m.terminal.sum() == 29


DOC = """<pomdpx><Discount>0.9</Discount>
<Variable>
 <StateVar vnamePrev="s0" vnameCurr="s1"><NumValues>3</NumValues></StateVar>
 <ObsVar vname="o"><NumValues>2</NumValues></ObsVar>
 <ActionVar vname="a"><ValueEnum>stay jump</ValueEnum></ActionVar>
 <RewardVar vname="r"/>
</Variable>
<InitialStateBelief><CondProb><Var>s0</Var><Parent>null</Parent>
 <Parameter type="TBL"><Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
</InitialStateBelief>
<StateTransitionFunction><CondProb><Var>s1</Var><Parent>a s0</Parent><Parameter type="TBL">
 <Entry><Instance>stay - -</Instance><ProbTable>identity</ProbTable></Entry>
 <Entry><Instance>jump * -</Instance><ProbTable>0.2 0.3 0.5</ProbTable></Entry>
 <Entry><Instance>jump s2 -</Instance><ProbTable>0 0 1</ProbTable></Entry>
</Parameter></CondProb></StateTransitionFunction>
<ObsFunction><CondProb><Var>o</Var><Parent>s1</Parent><Parameter type="TBL">
 <Entry><Instance>* -</Instance><ProbTable>uniform</ProbTable></Entry>
 <Entry><Instance>s0 o1</Instance><ProbTable>1</ProbTable></Entry>
 <Entry><Instance>s0 o0</Instance><ProbTable>0</ProbTable></Entry>
</Parameter></CondProb></ObsFunction>
<RewardFunction><Func><Var>r</Var><Parent>a s1</Parent><Parameter type="TBL">
 <Entry><Instance>* s2</Instance><ValueTable>5</ValueTable></Entry>
</Parameter></Func>
<Func><Var>r</Var><Parent>a</Parent><Parameter type="TBL">
 <Entry><Instance>jump</Instance><ValueTable>-1</ValueTable></Entry>
</Parameter></Func></RewardFunction></pomdpx>"""


def test_wildcards_shorthands_numvalues_and_summed_rewards(tmp_path):
    p = tmp_path / "m.pomdpx"
    p.write_text(DOC)
    m = read_pomdpx(p)
    assert m.states == ("s0", "s1", "s2") and m.observations == ("o0", "o1")
    assert np.allclose(m.initial_belief, 1 / 3)
    assert np.array_equal(m.T[0], np.eye(3))
    assert np.allclose(m.T[1], [[0.2, 0.3, 0.5], [0.2, 0.3, 0.5], [0, 0, 1]])  # later entry overrides
    assert np.allclose(m.O[0], [[0, 1], [0.5, 0.5], [0.5, 0.5]]) and np.array_equal(m.O[0], m.O[1])
    assert m.R[0, 0, 2] == 5.0 and m.R[1, 0, 2] == 4.0 and m.R[1, 0, 0] == -1.0  # Funcs add up


@pytest.mark.parametrize("change, message", [
    (("<ProbTable>0.2 0.3 0.5</ProbTable>", "<ProbTable>0.2 0.3</ProbTable>"),
     r"<StateTransitionFunction>/<CondProb> 1/<Entry> 2/<ProbTable>: has 2 numbers, expected 3"),
    (("<Instance>jump s2 -</Instance>", "<Instance>jump s7 -</Instance>"), r"'s7' is not a value of variable 's0'"),
    (("<ProbTable>0 0 1</ProbTable>", "<ProbTable>0 0 0.5</ProbTable>"),
     r"probabilities for \(a=jump, s0=s2\) sum to 0.5, not 1"),
    (("<Parent>a s1</Parent>", "<Parent>a q1</Parent>"), r"<RewardFunction>/<Func> 1: unknown variable 'q1'"),
    (("<Discount>0.9</Discount>", "<Discount>x</Discount>"), r"<Discount>: not a number"),
    (("</pomdpx>", ""), r"not well-formed XML"),
    (("<Instance>stay - -</Instance>", "<Instance>stay -</Instance>"), r"<Instance> has 2 values, expected 3"),
    (("<Var>s0</Var><Parent>null</Parent>", "<Var>s1</Var><Parent>null</Parent>"),
     r"<InitialStateBelief>/<CondProb> 1: initial belief must name previous-step variables, not \['s1'\]"),
])
def test_parse_errors_name_element_and_reason(tmp_path, change, message):
    p = tmp_path / "bad.pomdpx"
    p.write_text(DOC.replace(*change))
    with pytest.raises(POMDPXError, match=message) as info:
        read_pomdpx(p)
    assert str(p) in str(info.value)


def test_normalize_option_fixes_legacy_rows(tmp_path):
    p = tmp_path / "legacy.pomdpx"
    p.write_text(DOC.replace("<ProbTable>0 0 1</ProbTable>", "<ProbTable>0 0 0.5</ProbTable>"))
    assert read_pomdpx(p, normalize=True).T[1, 2, 2] == 1.0


def test_cassandra_writer(tmp_path):
    write_cassandra(tiger(), tmp_path / "t.pomdp")
    text = (tmp_path / "t.pomdp").read_text()
    assert "discount: 0.95" in text and "states: tiger-left tiger-right" in text
    assert "T: listen\n1 0\n0 1" in text and "R: open-left : tiger-left : tiger-left : * -100" in text
    assert "start: 0.5 0.5" in text


def test_reference_file_fixture_exists():
    assert reference_file("proactive_robot_pomdp.pomdpx").stat().st_size > 1000
