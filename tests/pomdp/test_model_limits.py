"""The largest model the engine accepts, refused with a clear message before anything is allocated."""

import resource

import numpy as np
import pytest

from cobot_drake.pomdp import read_pomdpx
from cobot_drake.pomdp.model import DEFAULT_MAX_MODEL_MIB, ModelError, POMDP, model_bytes
from cobot_drake.pomdp.pomdpx import POMDPXError
from cobot_drake.pomdp.problems import tag_pomdpx

BIG = """<pomdpx><Discount>0.9</Discount><Variable>
 <StateVar vnamePrev="s0" vnameCurr="s1"><NumValues>{n}</NumValues></StateVar>
 <ActionVar vname="a"><NumValues>5</NumValues></ActionVar><RewardVar vname="r"/></Variable>
<InitialStateBelief><CondProb><Var>s0</Var><Parent>null</Parent><Parameter type="TBL"><Entry><Instance>-</Instance>
 <ProbTable>uniform</ProbTable></Entry></Parameter></CondProb></InitialStateBelief>
<StateTransitionFunction><CondProb><Var>s1</Var><Parent>a s0</Parent><Parameter type="TBL"><Entry>
 <Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry></Parameter></CondProb></StateTransitionFunction>
</pomdpx>"""


def test_a_model_over_the_limit_is_refused_before_its_tables_exist(tmp_path):
    path = tmp_path / "big.pomdpx"
    path.write_text(BIG.format(n=20_000))  # T and R: 2 x 5 x 20,000^2 floats, 30 GiB
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    with pytest.raises(ModelError, match=r"20000 states x 5 actions x 1 observations need 30,519 MiB of dense "
                                         r"tables, over the limit of 512 MiB \(COBOT_DRAKE_MAX_MODEL_MIB\)"):
        read_pomdpx(path)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 200_000  # KiB: nothing of that size


def test_the_limit_is_an_environment_setting(tmp_path, monkeypatch):
    path = tmp_path / "tag.pomdpx"
    path.write_text(tag_pomdpx())
    assert read_pomdpx(path).n_states == 870  # 60 MiB: accepted by default
    monkeypatch.setenv("COBOT_DRAKE_MAX_MODEL_MIB", "10")
    with pytest.raises(ModelError, match="870 states x 5 actions x 58 observations need 60 MiB"):
        read_pomdpx(path)
    with pytest.raises(ModelError, match="over the limit of 0 MiB"):
        monkeypatch.setenv("COBOT_DRAKE_MAX_MODEL_MIB", "0")
        POMDP.create(name="tiny", states=["a"], actions=["x"], observations=["o"], T=[[[1.0]]], O=[[[1.0]]],
                     discount=0.9)
    monkeypatch.setenv("COBOT_DRAKE_MAX_MODEL_MIB", "lots")
    with pytest.raises(ModelError, match="COBOT_DRAKE_MAX_MODEL_MIB must be a number of MiB, got 'lots'"):
        read_pomdpx(path)


def test_a_variable_with_too_many_values_is_refused(tmp_path):
    path = tmp_path / "huge.pomdpx"
    path.write_text(BIG.format(n=10 ** 9))
    with pytest.raises(POMDPXError, match="<NumValues> 1000000000 is over the 1,000,000 values a variable may have"):
        read_pomdpx(path)


def test_the_largest_accepted_sizes():
    limit = DEFAULT_MAX_MODEL_MIB * 2 ** 20
    # the README's examples: 2,500 states x 5 actions x 60 observations fit; 2,700 do not
    assert model_bytes(2500, 5, 60) <= limit < model_bytes(2700, 5, 60)
    assert model_bytes(1000, 20, 1000) <= limit
    assert np.isfinite(model_bytes(10 ** 6, 10, 10))  # Python integers: no overflow
