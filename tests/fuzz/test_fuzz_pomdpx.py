"""Fuzzing the POMDPX reader and the POMDPX/Cassandra writers: whatever the file, the result is a
valid model or a typed error (ModelError, of which POMDPXError and the XML parse error are kinds)."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, strategies as st

from cobot_drake.pomdp import read_pomdpx
from cobot_drake.pomdp.model import POMDP, ModelError
from cobot_drake.pomdp.cassandra import read_cassandra, write_cassandra
from cobot_drake.pomdp import write_pomdpx
from cobot_drake.pomdp.problems import tiger
from tests.conftest import HRI2018
from tests.fuzz.mutate import BAD_TEXT, mutated_xml
from tests.pomdp.test_pomdpx import DOC

DATA = Path(__file__).resolve().parents[1] / "data"


def _seeds() -> dict[str, str]:
    """Valid POMDPX documents to mutate: flat and factored, written by us, by hand, by the authors."""
    import tempfile
    docs = {"factored_shorthands": DOC, "human_despot_style": (DATA / "human_despot_style.pomdpx").read_text()}
    with tempfile.TemporaryDirectory() as tmp:
        write_pomdpx(tiger(), Path(tmp) / "tiger.pomdpx")
        docs["tiger_written"] = (Path(tmp) / "tiger.pomdpx").read_text()
    for name in ("proactive_robot_pomdp.pomdpx", "reactive_robot_pomdp.pomdpx"):
        if (HRI2018 / name).is_file():  # the authors' files, read in place (never copied)
            docs[name] = (HRI2018 / name).read_text()
    return docs


SEEDS = _seeds()


def check_valid(m: POMDP) -> None:
    """What every model the reader returns must satisfy."""
    assert np.all(np.isfinite(m.T)) and np.all(np.isfinite(m.O)) and np.all(np.isfinite(m.R))
    assert np.all(m.T >= 0) and np.allclose(m.T.sum(axis=2), 1.0, atol=1e-6)
    assert np.all(m.O >= 0) and np.allclose(m.O.sum(axis=2), 1.0, atol=1e-6)
    assert np.all(m.initial_belief >= 0) and abs(m.initial_belief.sum() - 1.0) < 1e-6
    assert 0.0 < m.discount <= 1.0


@pytest.mark.parametrize("seed", sorted(SEEDS))
@given(data=st.data())
def test_mutated_pomdpx_is_a_model_or_a_typed_error(tmp_path_factory, seed, data):
    text = data.draw(mutated_xml(SEEDS[seed]))
    path = tmp_path_factory.mktemp("fuzz") / "m.pomdpx"
    path.write_text(text)
    try:
        m = read_pomdpx(path)
    except ModelError as exc:
        assert str(exc)  # a message, naming the file (POMDPXError) or the model
        return
    check_valid(m)
    # what was read can be written both ways, or is refused with a ModelError
    try:
        write_cassandra(m, path.with_suffix(".pomdp"))
    except ModelError:
        pass
    write_pomdpx(m, path.with_name("again.pomdpx"))
    again = read_pomdpx(path.with_name("again.pomdpx"))
    assert np.array_equal(again.T, m.T) and np.array_equal(again.O, m.O) and np.array_equal(again.R, m.R)


names = st.text(min_size=1, max_size=6)


@given(states=st.lists(names, min_size=1, max_size=4, unique=True),
       actions=st.lists(names, min_size=1, max_size=3, unique=True),
       observations=st.lists(names, min_size=1, max_size=3, unique=True),
       seed=st.integers(0, 2 ** 32 - 1))
def test_writers_on_any_names_round_trip_or_refuse(tmp_path_factory, states, actions, observations, seed):
    """Any names (spaces, XML specials, ':' and '#', unicode): POMDPX round-trips them exactly or
    refuses with a ModelError; Cassandra writes a file whose header lists them, or refuses."""
    rng = np.random.default_rng(seed)
    S, A, Z = len(states), len(actions), len(observations)
    m = POMDP.create(name="fuzz", states=states, actions=actions, observations=observations,
                     T=rng.dirichlet(np.ones(S), size=(A, S)), O=rng.dirichlet(np.ones(Z), size=(A, S)),
                     R=rng.normal(size=(A, S)), discount=0.95, initial_belief=rng.dirichlet(np.ones(S)))
    folder = tmp_path_factory.mktemp("names")
    try:
        write_pomdpx(m, folder / "m.pomdpx")
    except ModelError:
        pass
    else:
        back = read_pomdpx(folder / "m.pomdpx")
        assert back.states == m.states and back.actions == m.actions and back.observations == m.observations
        assert np.array_equal(back.T, m.T) and np.array_equal(back.O, m.O) and np.array_equal(back.R, m.R)
    try:
        write_cassandra(m, folder / "m.pomdp")
    except ModelError:
        return
    lines = (folder / "m.pomdp").read_text().splitlines()
    header = {line.split(":", 1)[0]: line.split(":", 1)[1].split() for line in lines[1:7]}
    assert header["states"] == list(states) and header["actions"] == list(actions)
    assert header["observations"] == list(observations)
    back = read_cassandra(folder / "m.pomdp")  # and reads back as it was
    assert back.states == m.states and back.actions == m.actions and back.observations == m.observations
    assert np.array_equal(back.T, m.T) and np.array_equal(back.O, m.O) and np.array_equal(back.R, m.R)
    assert np.array_equal(back.initial_belief, m.initial_belief)


@pytest.mark.parametrize("seed", sorted(SEEDS))
@given(data=st.data())
def test_mutated_cassandra_is_a_model_or_a_typed_error(tmp_path_factory, seed, data):
    """A .pomdp file with tokens dropped, duplicated or replaced by garbage: a valid model or a
    ModelError with a message, never another exception."""
    folder = tmp_path_factory.mktemp("cass")
    source = folder / "seed.pomdpx"
    source.write_text(SEEDS[seed])
    try:
        write_cassandra(read_pomdpx(source), folder / "m.pomdp")
    except ModelError:
        return
    tokens = (folder / "m.pomdp").read_text().split(" ")
    for _ in range(data.draw(st.integers(1, 3))):
        k = data.draw(st.integers(0, len(tokens) - 1))
        kind = data.draw(st.sampled_from(["drop", "duplicate", "replace"]))
        if kind == "drop":
            del tokens[k]
        elif kind == "duplicate":
            tokens.insert(k, tokens[k])
        else:
            tokens[k] = data.draw(st.sampled_from(BAD_TEXT + [":", "T:", "R:", "start", "\n"]))
    (folder / "m.pomdp").write_text(" ".join(tokens))
    try:
        m = read_cassandra(folder / "m.pomdp")
    except ModelError as exc:
        assert str(exc)
        return
    check_valid(m)
