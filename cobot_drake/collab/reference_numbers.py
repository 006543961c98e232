"""The paper's and the authors' logs' numbers our tables and the calibration stand beside ours:
data in ``reference_numbers.yaml`` beside this module, each entry ``[value, "where it is from"]``.
Pure Python."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from .config import ConfigError, load_yaml

PATH = Path(__file__).with_name("reference_numbers.yaml")


def _values(path, where: str, node):
    """The values of a tree whose leaves are ``[value, "where it is from"]`` entries."""
    if isinstance(node, list):
        if len(node) != 2 or not isinstance(node[1], str) or not node[1].strip():
            raise ConfigError(path, where, node, 'expected [value, "where it is from"]')
        return node[0]
    if isinstance(node, dict):
        return {k: _values(path, f"{where}.{k}" if where else str(k), v) for k, v in node.items()}
    raise ConfigError(path, where, node, 'expected [value, "where it is from"], or a mapping of them')


@lru_cache(maxsize=4)
def reference_numbers(path: Path | None = None) -> dict:
    """The numbers of ``path`` (default: the shipped file), their sources stripped; a bad entry is
    a :class:`ConfigError` naming the file, the entry and the value."""
    path, data = load_yaml(path or PATH)
    return _values(path, "", {k: v for k, v in data.items() if k != "description"})


def shares(rows) -> tuple[tuple[int, int], ...]:
    """``[[k, n], ...]`` as a tuple of (k, n)."""
    return tuple((int(k), int(n)) for k, n in rows)
