"""The paper's and the authors' logs' numbers: one data file, every entry with where it is from."""

import pytest
import yaml

from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.metrics import METRICS, REFERENCES
from cobot_drake.collab.reference_numbers import PATH, reference_numbers


def _leaves(node, where=""):
    if isinstance(node, list):
        yield where, node
    else:
        for k, v in node.items():
            yield from _leaves(v, f"{where}.{k}" if where else str(k))


def test_every_reference_number_says_where_it_is_from_and_the_tables_read_them():
    raw = yaml.safe_load(PATH.read_text())
    raw.pop("description")
    leaves = list(_leaves(raw))
    assert len(leaves) > 40 and all(len(v) == 2 and isinstance(v[1], str) and v[1].strip() for _, v in leaves)
    numbers = reference_numbers()
    assert METRICS["success_rate"].references["paper"] == {"proactive": 0.87, "reactive": 0.73}
    for key, columns in numbers["table1"].items():
        assert key in METRICS and set(columns) <= set(REFERENCES)
        assert METRICS[key].references == {c: dict(v) for c, v in columns.items()}


@pytest.mark.parametrize("entry", ["0.87", "[0.87]", "[0.87, '']", "[0.87, 'Table 1', 'extra']"])
def test_an_entry_without_its_source_names_the_file_and_the_entry(tmp_path, entry):
    bad = tmp_path / "reference_numbers.yaml"
    bad.write_text(f"description: x\ntable1:\n  success_rate:\n    paper: {{proactive: {entry}}}\n")
    with pytest.raises(ConfigError) as exc:
        reference_numbers(bad)
    assert exc.value.file == str(bad) and exc.value.field == "table1.success_rate.paper.proactive"
