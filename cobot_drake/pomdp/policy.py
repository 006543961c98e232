"""Alpha-vector policies in SARSOP's ``.policy`` XML, the file ``pomdpsol`` writes and ``pomdpsim``
reads: one ``<Vector action="a" obsValue="0">`` per alpha vector, over the model's states.

    write_policy(solution, "tiger.policy", model_file="tiger.pomdp")
    planner = PolicyFile.read("tiger.policy", model)    # acts greedily on the vectors
"""

from __future__ import annotations

import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .model import ModelError
from .planning import PlanResult, SearchStats


class PolicyError(ModelError):
    """A policy file cannot be read for this model; the message names the file."""


def write_policy(alphas: np.ndarray, actions: np.ndarray, path, model_file: str = "") -> None:
    """Write alpha vectors (n, S) and their actions (n,) as SARSOP's policy XML."""
    alphas = np.asarray(alphas, dtype=float)
    lines = ['<?xml version="1.0" encoding="ISO-8859-1"?>',
             f'<Policy version="0.1" type="value" model="{_attr(model_file)}">',
             f'<AlphaVector vectorLength="{alphas.shape[1]}" numObsValue="1" numVectors="{alphas.shape[0]}">']
    for alpha, action in zip(alphas, actions):
        lines.append(f'<Vector action="{int(action)}" obsValue="0">' + " ".join(repr(float(x)) for x in alpha)
                     + " </Vector>")
    lines.append("</AlphaVector> </Policy>")
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(path)


def _attr(text: str) -> str:
    return text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")


def read_policy(path, n_states: int, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
    """The alpha vectors and actions of a policy file, checked against the model's sizes."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except OSError as exc:
        raise PolicyError(f"{path}: cannot read: {exc.strerror}") from None
    except ET.ParseError as exc:
        raise PolicyError(f"{path}: not a policy file ({exc})") from None
    block = root.find("AlphaVector")
    if root.tag != "Policy" or block is None:
        raise PolicyError(f"{path}: not a policy file (no <Policy><AlphaVector>)")
    if block.get("numObsValue", "1") != "1":
        raise PolicyError(f"{path}: a factored policy (numObsValue {block.get('numObsValue')}) is not supported")
    alphas, actions = [], []
    for k, vec in enumerate(block.findall("Vector")):
        try:
            action = int(vec.get("action", ""))
            values = [float(x) for x in (vec.text or "").split()]
        except ValueError:
            raise PolicyError(f"{path}: vector {k}: its action or values are not numbers") from None
        if len(values) != n_states:
            raise PolicyError(f"{path}: vector {k} has {len(values)} values; the model has {n_states} states")
        if not 0 <= action < n_actions:
            raise PolicyError(f"{path}: vector {k}: action {action} is not one of the model's {n_actions}")
        alphas.append(values)
        actions.append(action)
    if not alphas:
        raise PolicyError(f"{path}: no <Vector> in the policy")
    a = np.array(alphas)
    if not np.all(np.isfinite(a)):
        raise PolicyError(f"{path}: a vector holds a value that is not finite")
    return a, np.array(actions, dtype=np.int64)


class PolicyFile:
    """A planner acting greedily on a policy file's alpha vectors: the action of the vector best
    at the belief, as ``pomdpsim`` does."""

    def __init__(self, model, alphas: np.ndarray, actions: np.ndarray):
        self.model, self.alphas, self.actions = model, alphas, actions

    @classmethod
    def read(cls, path, model) -> "PolicyFile":
        return cls(model, *read_policy(path, model.n_states, model.n_actions))

    def value(self, belief) -> float:
        return float(np.max(self.alphas @ np.asarray(belief, dtype=float)))

    def plan(self, belief) -> PlanResult:
        t0 = time.perf_counter()
        values = self.alphas @ np.asarray(belief, dtype=float)
        best = int(np.argmax(values))
        stats = SearchStats(trials=0, nodes=len(self.alphas), lower=float(values[best]), upper=None,
                            elapsed_s=time.perf_counter() - t0)
        return PlanResult(action=int(self.actions[best]), planned_actions=(int(self.actions[best]),), stats=stats)
