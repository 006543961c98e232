"""POMDPX variables: their values, the numbers of their tables, their joint values."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

from .model import ModelError
from .model_text import MAX_VALUES

JOINT_SEPARATOR = "|"


class POMDPXError(ModelError):
    """The file cannot be parsed; the message names the file, the element and the reason."""


@dataclass(frozen=True)
class Var:
    name: str
    values: tuple[str, ...]
    kind: str  # "prev", "curr", "obs", "action"
    index: int = 0  # position among the state variables
    fully_observed: bool = False

    def value_index(self, token: str, where: str) -> int:
        if token in self.values:
            return self.values.index(token)
        prefix = {"prev": "s", "curr": "s", "obs": "o", "action": "a"}[self.kind]
        digits = token[1:] if token.startswith(prefix) else token
        if digits.isdigit() and int(digits) < len(self.values):
            return int(digits)
        raise POMDPXError(f"{where}: '{token}' is not a value of variable '{self.name}' ({list(self.values)})")


def values_of(elem: ET.Element, kind: str, where: str) -> tuple[str, ...]:
    enum = elem.find("ValueEnum")
    num = elem.find("NumValues")
    if enum is not None and enum.text and enum.text.split():
        return tuple(enum.text.split())
    if num is not None and num.text:
        try:
            n = int(num.text.strip())
        except ValueError:
            raise POMDPXError(f"{where}: <NumValues> is not an integer: {num.text.strip()!r}") from None
        if n <= 0:
            raise POMDPXError(f"{where}: <NumValues> must be positive, got {n}")
        if n > MAX_VALUES:
            raise POMDPXError(f"{where}: <NumValues> {n} is over the {MAX_VALUES:,} values a variable may have")
        prefix = "s" if kind in ("prev", "curr") else kind[0]
        return tuple(f"{prefix}{i}" for i in range(n))
    raise POMDPXError(f"{where}: needs <ValueEnum> or <NumValues>")


def parse_numbers(text: str | None, where: str) -> list[float]:
    try:
        return [float(x) for x in (text or "").split()]
    except ValueError as exc:
        raise POMDPXError(f"{where}: not a number ({exc})") from None


def joint_values(value_lists: list[tuple[str, ...]]) -> list[tuple[str, ...]]:
    combos: list[tuple[str, ...]] = [()]
    for values in value_lists:
        combos = [c + (v,) for c in combos for v in values]
    return combos
