"""Read and write Cassandra's ``.pomdp`` format (pomdp-solve, SARSOP's pomdpsol and the classic
benchmark models).

The preamble (``discount``, ``values: reward|cost``, ``states``/``actions``/``observations`` as a
count or a list of names, ``start`` as a distribution, ``uniform``, one state, or ``start
include:``/``start exclude:`` lists) and every entry form: ``T: a : s : s' p``, ``T: a : s`` and a
row, ``T: a`` and a matrix (or ``identity``/``uniform``), the same for ``O`` over next states and
observations, and ``R: a : s : s' : o r`` with its row and matrix forms. An element is a name,
an index or ``*``. Later entries overwrite earlier ones, as in pomdp-solve. A reward that depends
on the observation is folded into R(a, s, s') by the observation's probability.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Sequence

import numpy as np

from .model import POMDP, ModelError, check_model_size
from .model_text import MAX_VALUES, check_writable_names, fmt_number, table_rows

_KEYWORDS = {"discount", "values", "states", "actions", "observations", "start", "T", "O", "R"}
_TOKEN = re.compile(r":|[^\s:]+")


class CassandraError(ModelError):
    """The file cannot be parsed; the message names the file, the line and the reason."""


def write_cassandra(model: POMDP, path) -> None:
    """Write ``model`` in Cassandra's ``.pomdp`` format; :func:`read_cassandra` reads it back."""
    check_writable_names(model, "Cassandra", ":#", reserved=("*",))
    for kind, names in (("state", model.states), ("action", model.actions), ("observation", model.observations)):
        if len(names) == 1 and names[0].isdigit():  # 'states: 3' is a count of three
            raise ModelError(f"model '{model.name}': a lone {kind} name {names[0]!r} reads as a count in Cassandra format")
    lines = [
        f"# {model.name}, written by cobot_drake",
        f"discount: {fmt_number(model.discount)}",
        "values: reward",
        "states: " + " ".join(model.states),
        "actions: " + " ".join(model.actions),
        "observations: " + " ".join(model.observations),
        "start: " + " ".join(fmt_number(x) for x in model.initial_belief),
        "",
    ]
    for i, a in enumerate(model.actions):
        lines += [f"T: {a}", table_rows(model.T[i]), ""]
    for i, a in enumerate(model.actions):
        lines += [f"O: {a}", table_rows(model.O[i]), ""]
    for i, a in enumerate(model.actions):
        for s, sn in enumerate(model.states):
            for t, tn in enumerate(model.states):
                r = model.R[i, s, t]
                if r != 0.0 and not math.isnan(r):
                    lines.append(f"R: {a} : {sn} : {tn} : * {fmt_number(r)}")
    Path(path).write_text("\n".join(lines) + "\n")


class _Tokens:
    def __init__(self, path: Path, text: str):
        self.path = path
        self.items: list[tuple[str, int]] = []
        for number, line in enumerate(text.splitlines(), start=1):
            for tok in _TOKEN.findall(line.split("#", 1)[0]):
                self.items.append((tok, number))
        self.i = 0
        self.entry = 0  # where the entry being read begins

    def error(self, reason: str, at: int | None = None) -> CassandraError:
        """The error at token ``at`` (default: the current one)."""
        at = self.i if at is None else at
        line = self.items[min(at, len(self.items) - 1)][1] if self.items else 1
        return CassandraError(f"{self.path}: line {line}: {reason}")

    def peek(self, ahead: int = 0) -> str | None:
        j = self.i + ahead
        return self.items[j][0] if j < len(self.items) else None

    def take(self) -> str:
        if self.i >= len(self.items):
            raise self.error("the file ends in the middle of an entry")
        tok = self.items[self.i][0]
        self.i += 1
        return tok

    def expect(self, tok: str) -> None:
        got = self.take()
        if got != tok:
            self.i -= 1
            raise self.error(f"expected '{tok}', found '{got}'")

    def at_keyword(self) -> bool:
        tok = self.peek()
        return tok is None or (tok in _KEYWORDS and self.peek(1) in (":", "include", "exclude"))

    def until_keyword(self) -> list[str]:
        out = []
        while not self.at_keyword():
            out.append(self.take())
        return out

    def numbers(self, count: int | None, what: str) -> np.ndarray:
        first = self.i
        words = self.until_keyword()
        try:
            values = np.array([float(w) for w in words])
        except ValueError:
            bad = next(k for k, w in enumerate(words) if not _is_number(w))
            raise self.error(f"{what}: '{words[bad]}' is not a number", at=first + bad) from None
        if count is not None and values.size != count:
            raise self.error(f"{what}: expected {count} numbers, found {values.size}", at=self.entry)
        return values


def _is_number(word: str) -> bool:
    try:
        float(word)
        return True
    except ValueError:
        return False


def _names(tokens: _Tokens, kind: str) -> tuple[str, ...]:
    words = tokens.until_keyword()
    if len(words) == 1 and words[0].isdigit():
        n = int(words[0])
        if not 1 <= n <= MAX_VALUES:
            raise tokens.error(f"{kind}: a count must lie in 1..{MAX_VALUES:,}, found {n}", at=tokens.i - 1)
        return tuple(f"{kind[0]}{i}" for i in range(n))
    if not words:
        raise tokens.error(f"{kind}: no names or count given")
    return tuple(words)


def _element(tokens: _Tokens, names: Sequence[str], kind: str) -> list[int]:
    tok = tokens.take()
    if tok == "*":
        return list(range(len(names)))
    if tok in names:
        return [names.index(tok)]
    if tok.isdigit() and int(tok) < len(names):
        return [int(tok)]
    raise tokens.error(at=tokens.i - 1, reason=f"'{tok}' is not one of the {kind} ({len(names)}: {', '.join(names[:8])}"
                       f"{', ...' if len(names) > 8 else ''})")


def read_cassandra(path, terminal_states: Sequence[str] = (), *, normalize: bool = False,
                   name: str | None = None) -> POMDP:
    """Load a Cassandra ``.pomdp`` file; ``terminal_states`` become absorbing zero-reward states."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise CassandraError(f"{path}: cannot read: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise CassandraError(f"{path}: not a text file") from None
    tokens = _Tokens(path, text)
    pre: dict = {"values": "reward"}
    states = actions = observations = None
    T = O = None
    start = None
    rewards: list[tuple[list[int], list[int], list[int], list[int] | None, np.ndarray | float]] = []
    while tokens.peek() is not None:
        tokens.entry = tokens.i
        key = tokens.take()
        if key not in _KEYWORDS:
            tokens.i -= 1
            raise tokens.error(f"expected an entry (discount, values, states, actions, observations, start, T, O, "
                               f"R), found '{key}'")
        if key == "start" and tokens.peek() in ("include", "exclude"):
            mode = tokens.take()
            tokens.expect(":")
            if states is None:
                raise tokens.error("'start' comes before 'states'")
            chosen = set()
            for word in tokens.until_keyword():
                if word in states:
                    chosen.add(states.index(word))
                elif word.isdigit() and int(word) < len(states):
                    chosen.add(int(word))
                else:
                    raise tokens.error(f"start {mode}: '{word}' is not a state")
            keep = chosen if mode == "include" else set(range(len(states))) - chosen
            if not keep:
                raise tokens.error(f"start {mode}: no state left to start in")
            start = np.array([1.0 if s in keep else 0.0 for s in range(len(states))])
            start /= start.sum()
            continue
        tokens.expect(":")
        if key == "discount":
            (pre["discount"],) = tokens.numbers(1, "discount")
        elif key == "values":
            kind = tokens.take()
            if kind not in ("reward", "cost"):
                raise tokens.error(f"values: expected 'reward' or 'cost', found '{kind}'", at=tokens.i - 1)
            pre["values"] = kind
        elif key in ("states", "actions", "observations"):
            names = _names(tokens, key)
            if key == "states":
                states = names
            elif key == "actions":
                actions = names
            else:
                observations = names
        elif key == "start":
            if states is None:
                raise tokens.error("'start' comes before 'states'")
            words = tokens.until_keyword()
            if words == ["uniform"]:
                start = np.full(len(states), 1.0 / len(states))
            elif len(words) == 1 and len(states) > 1:  # one state, by name or index
                tokens.i -= 1
                (s,) = _element(tokens, states, "states")
                start = np.zeros(len(states))
                start[s] = 1.0
            else:
                tokens.i -= len(words)
                start = tokens.numbers(len(states), "start")
        else:
            if states is None or actions is None or (key != "T" and observations is None):
                raise tokens.error(f"'{key}:' comes before the states, actions and observations it uses")
            if T is None:
                S, A = len(states), len(actions)
                check_model_size(path.stem, S, A, len(observations) if observations is not None else 1)
                T = np.zeros((A, S, S))
                O = np.zeros((A, S, len(observations))) if observations is not None else None
            a = _element(tokens, actions, "actions")
            if key == "R":
                rewards.append(_reward_entry(tokens, a, states, observations))
            else:
                table, cols = (T, states) if key == "T" else (O, observations)
                _table_entry(tokens, key, table, a, states, cols)
    for field, value in (("discount", pre.get("discount")), ("states", states), ("actions", actions),
                         ("observations", observations)):
        if value is None:
            raise CassandraError(f"{path}: no '{field}:' entry")
    if T is None:
        raise CassandraError(f"{path}: no 'T:' entries")
    if start is None:  # Cassandra's default: every state alike
        start = np.full(len(states), 1.0 / len(states))
    R = _expected_rewards(rewards, T, O, len(observations)) * (-1.0 if pre["values"] == "cost" else 1.0)
    return POMDP.create(name=name or path.stem, states=states, actions=actions, observations=observations, T=T, O=O,
                        R=R, discount=float(pre["discount"]), initial_belief=start, terminal_states=terminal_states,
                        normalize=normalize)


def _expected_rewards(entries, T, O, n_obs: int) -> np.ndarray:
    """R(a, s, s') = Σ_o O(o | a, s') r(a, s, s', o) from the ``R:`` entries in file order (a later
    entry overwrites an earlier one). Entries for every observation fill R directly; an entry for
    one observation is kept aside and weighed by that observation's chance at the end."""
    R = np.zeros_like(T)
    single: dict[tuple[int, int, int], dict[int, float]] = {}  # (a, s, s') → {o: r} set one observation at a time
    for a, s, t, o, value in entries:
        if o is None:  # a row over observations (one s') or a matrix over (s', o)
            for ai in a:
                for si in s:
                    if np.ndim(value) == 2:
                        R[ai, si, :] = (O[ai] * value).sum(axis=1)
                    else:
                        R[ai, si, t] = O[ai, t] @ value
        elif len(o) == n_obs:
            R[np.ix_(a, s, t)] = value
        else:
            for key in ((ai, si, ti) for ai in a for si in s for ti in t):
                single.setdefault(key, {}).update({oi: float(value) for oi in o})
            continue
        if single:  # a later entry for every observation overwrites the single ones it covers
            covered = set(a), set(s), set(t)
            for key in [k for k in single if k[0] in covered[0] and k[1] in covered[1] and k[2] in covered[2]]:
                del single[key]
    for (ai, si, ti), by_obs in single.items():
        base = R[ai, si, ti]  # the reward of the observations it does not name
        R[ai, si, ti] = sum(O[ai, ti, oi] * by_obs.get(oi, base) for oi in range(n_obs))
    return R


def _table_entry(tokens: _Tokens, key: str, table: np.ndarray, a: list[int], states, cols) -> None:
    """``T:``/``O:`` after its action: ``: s : col p``, ``: s`` and a row, or a matrix."""
    what = f"{key}: {tokens.items[tokens.i - 1][0]}"
    if tokens.peek() == ":":
        tokens.take()
        s = _element(tokens, states, "states")
        if tokens.peek() == ":":
            tokens.take()
            c = _element(tokens, cols, "observations" if key == "O" else "states")
            (p,) = tokens.numbers(1, what)
            for ai in a:
                for si in s:
                    table[ai, si, c] = p
            return
        words = tokens.until_keyword()
        if words == ["uniform"]:
            row = np.full(len(cols), 1.0 / len(cols))
        else:
            tokens.i -= len(words)
            row = tokens.numbers(len(cols), what)
        for ai in a:
            table[ai, s] = row
        return
    words = tokens.until_keyword()
    if words == ["identity"]:
        if key != "T":
            raise tokens.error(f"{what}: 'identity' is for T only")
        matrix = np.eye(len(states))
    elif words == ["uniform"]:
        matrix = np.full((len(states), len(cols)), 1.0 / len(cols))
    else:
        tokens.i -= len(words)
        matrix = tokens.numbers(len(states) * len(cols), what).reshape(len(states), len(cols))
    for ai in a:
        table[ai] = matrix


def _reward_entry(tokens: _Tokens, a, states, observations):
    """``R:`` after its action: ``: s : s' : o r``, ``: s : s'`` and a row, ``: s`` and a matrix."""
    what = "R"
    tokens.expect(":")
    s = _element(tokens, states, "states")
    if tokens.peek() != ":":
        return a, s, list(range(len(states))), None, tokens.numbers(len(states) * len(observations), what).reshape(
            len(states), len(observations))
    tokens.take()
    t = _element(tokens, states, "states")
    if tokens.peek() != ":":
        return a, s, t, None, tokens.numbers(len(observations), what)
    tokens.take()
    o = _element(tokens, observations, "observations")
    (r,) = tokens.numbers(1, what)
    return a, s, t, o, r
