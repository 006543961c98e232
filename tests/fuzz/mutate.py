"""Mutations of valid inputs for the fuzz tests: XML trees and YAML data, drawn by Hypothesis."""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ET

from hypothesis import strategies as st

# what a number or a text may be replaced by: text, NaN, negatives, huge values, empty
BAD_TEXT = ["x", "nan", "NaN", "-1", "-0.5", "1e308", "1e400", "inf", "", " ", "0", "2", "1 1", "0.5 0.5 0.5",
            "-", "*", "uniform", "identity", "null", "s0", "\u00e9", "1,5", "0x10", "9" * 40]
BAD_VALUES = ["text", float("nan"), float("inf"), -1, -1e9, 1e300, 0, 2, "", None, True, [], {}, [1, 2],
              {"a": 1}, [0.5, 0.5], "1e400", 10 ** 30, -0.0]


def _elements(root: ET.Element) -> list[tuple[ET.Element, ET.Element]]:
    """(parent, child) for every element below the root."""
    return [(p, c) for p in root.iter() for c in list(p)]


@st.composite
def mutated_xml(draw, text: str) -> str:
    """``text`` (a valid XML document) with 1-3 mutations: an element dropped, duplicated or
    renamed; a text replaced by garbage; numbers scaled so rows no longer sum to 1; a number
    dropped or added (wrong arity); an attribute changed; or the document cut short."""
    if draw(st.integers(0, 9)) == 0:  # raw damage: cut the document anywhere
        return text[:draw(st.integers(0, len(text)))]
    root = ET.fromstring(text)
    for _ in range(draw(st.integers(1, 3))):
        pairs = _elements(root)
        if not pairs:
            break
        parent, child = pairs[draw(st.integers(0, len(pairs) - 1))]
        kind = draw(st.sampled_from(["drop", "duplicate", "rename", "text", "scale", "arity", "attribute"]))
        if kind == "drop":
            parent.remove(child)
        elif kind == "duplicate":
            parent.insert(list(parent).index(child), copy.deepcopy(child))
        elif kind == "rename":
            child.tag = draw(st.sampled_from(["Foo", child.tag + "x", child.tag.lower(), "Entry", "Var", "Parent"]))
        elif kind == "text":
            child.text = draw(st.sampled_from(BAD_TEXT))
        elif kind in ("scale", "arity"):
            words = (child.text or "").split()
            if kind == "scale":
                factor = draw(st.sampled_from([2.0, 0.5, -1.0, 0.0, 1e300]))
                words = [_scaled(w, factor) for w in words]
            elif words and draw(st.booleans()):
                del words[draw(st.integers(0, len(words) - 1))]
            else:
                words.append(draw(st.sampled_from(["0", "1", "0.5", "x"])))
            child.text = " ".join(words)
        elif child.attrib:
            key = draw(st.sampled_from(sorted(child.attrib)))
            if draw(st.booleans()):
                del child.attrib[key]
            else:
                child.attrib[key] = draw(st.sampled_from(BAD_TEXT))
    return ET.tostring(root, encoding="unicode")


def _scaled(word: str, factor: float) -> str:
    try:
        return repr(float(word) * factor)
    except ValueError:
        return word


def _paths(data, prefix=()):
    """Every path (a tuple of keys and indices) to a node of nested dicts and lists."""
    out = [prefix] if prefix else []
    if isinstance(data, dict):
        for k, v in data.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            out += _paths(v, prefix + (i,))
    return out


@st.composite
def mutated_data(draw, data):
    """A deep copy of YAML ``data`` with 1-3 mutations: a key dropped, duplicated under another
    name or renamed; a value replaced by text, NaN, a negative, a huge number, a wrong type; a
    list element dropped or duplicated (wrong arity)."""
    data = copy.deepcopy(data)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(data)
        if not paths:
            break
        path = paths[draw(st.integers(0, len(paths) - 1))]
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        key = path[-1]
        kind = draw(st.sampled_from(["drop", "duplicate", "rename", "value", "value", "value"]))
        if kind == "drop":
            del parent[key]
        elif kind == "duplicate":
            if isinstance(parent, list):
                parent.insert(key, copy.deepcopy(parent[key]))
            else:
                parent[f"{key}_copy"] = copy.deepcopy(parent[key])
        elif kind == "rename" and isinstance(parent, dict):
            parent[draw(st.sampled_from([f"{key}x", str(key).upper(), "unknown"]))] = parent.pop(key)
        else:
            parent[key] = copy.deepcopy(draw(st.sampled_from(BAD_VALUES)))  # never the shared object
    return data
