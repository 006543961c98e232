"""The planners, chosen by name: one registry for the cell, ``python -m cobot_drake.pomdp`` and
the benchmarks.

    planner = make_planner("despot", model, rng, scenarios=200, trials=30)
    planner = make_planner("pomcp", model, rng, trials=1000)
    planner = make_planner("offline", model, rng, solve_time_s=30, target_gap=0.02)

Every planner's settings are declared once (:class:`Setting`: type, default, bounds, meaning);
:meth:`PlannerKind.settings_from` checks a mapping of them and fills in the defaults, raising
:class:`SettingError` (naming the setting and the value) for anything else. A time budget
(``budget_ms``) makes a search depend on the machine; a ``trials`` cap alone keeps it a pure
function of its seed. Adding a planner is one :class:`PlannerKind` entry in :data:`PLANNERS`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable, Mapping

if TYPE_CHECKING:  # the registry itself is light: each planner's module is loaded when one is made
    import numpy as np

    from .model import POMDP
    from .planning import Planner


class SettingError(ValueError):
    """A planner setting is unknown or out of range; names the setting and the value."""

    def __init__(self, field: str, value, reason: str):
        self.field, self.value, self.reason = field, value, reason
        super().__init__(f"planner setting '{field}': {reason} (value: {value!r})")


@dataclass(frozen=True)
class Setting:
    name: str
    kind: type  # int or float
    default: float | int | None
    low: float
    high: float
    help: str

    def check(self, value):
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or \
                (self.kind is int and value != int(value)):
            raise SettingError(self.name, value, f"expected {'a whole number' if self.kind is int else 'a finite number'}")
        if not self.low <= value <= self.high:
            raise SettingError(self.name, value, f"expected a value in [{self.low:g}, {self.high:g}]")
        return self.kind(value)


@dataclass(frozen=True)
class PlannerKind:
    name: str
    description: str
    settings: tuple[Setting, ...]
    build: Callable[[POMDP, np.random.Generator, dict, Callable[[], float]], Planner]  # (model, rng, settings, clock)

    def settings_from(self, values: Mapping) -> dict:
        """``values`` checked, with every other setting at its default."""
        known = {s.name: s for s in self.settings}
        for key in values:
            if key not in known:
                raise SettingError(key, values[key], f"unknown setting for {self.name}; known: {', '.join(known)}")
        return {name: s.check(values.get(name, s.default)) for name, s in known.items()}


def _budget_s(settings: dict) -> float | None:
    """The time per decision: ``budget_ms`` if given, else none under a trial cap, else 1 s."""
    if settings["budget_ms"] is not None:
        return settings["budget_ms"] / 1e3
    return None if settings["trials"] is not None else 1.0


_BUDGET = Setting("budget_ms", float, None, 0.1, 3.6e6, "wall-clock time per decision (default 1000 without trials)")
_DEPTH = Setting("depth", int, 90, 1, 10_000, "search depth (the authors' DESPOT default)")

def _despot(m, rng, s, clock):
    from .despot import DESPOT, DESPOTConfig
    return DESPOT(m, rng, DESPOTConfig(scenarios=s["scenarios"], depth=s["depth"], xi=s["xi"],
                                       regularization=s["regularization"], budget_s=_budget_s(s),
                                       max_trials=s["trials"]), clock=clock)


def _pomcp(m, rng, s, clock):
    from .pomcp import POMCP, POMCPConfig
    return POMCP(m, rng, POMCPConfig(depth=s["depth"], budget_s=_budget_s(s), max_simulations=s["trials"]),
                 clock=clock)


def _offline(m, rng, s, clock):
    from .offline import AlphaVectorPolicy, solve
    return AlphaVectorPolicy(solve(m, time_limit=s["solve_time_s"], target_gap=s["target_gap"], clock=clock))


PLANNERS: dict[str, PlannerKind] = {p.name: p for p in (
    PlannerKind("despot", "anytime DESPOT (Somani et al. 2013), a fresh search from each belief", (
        Setting("scenarios", int, 500, 1, 100_000, "K, sampled scenarios (the authors' default 500)"),
        _DEPTH,
        Setting("trials", int, None, 1, 10_000_000, "trial cap per decision"),
        _BUDGET,
        Setting("regularization", float, 0.0, 0.0, 1e3, "λ, the penalty per policy-tree node"),
        Setting("xi", float, 0.95, 0.0, 1.0, "ξ, the target gap ratio"),
    ), _despot),
    PlannerKind("pomcp", "POMCP (Silver & Veness 2010), UCT over histories with a blind-policy leaf value", (
        _DEPTH,
        Setting("trials", int, None, 1, 10_000_000, "simulation cap per decision"),
        _BUDGET,
    ), _pomcp),
    PlannerKind("offline", "the alpha-vector policy of the HSVI-style offline solver, solved once", (
        Setting("solve_time_s", float, 60.0, 0.01, 86_400.0, "offline solve time"),
        Setting("target_gap", float, 1e-3, 1e-9, 10.0, "stop once (upper - lower) / max(1, |lower|) is below this"),
    ), _offline),
)}


def planner_kind(name: str) -> PlannerKind:
    if not isinstance(name, str) or name not in PLANNERS:
        raise SettingError("kind", name, f"unknown planner; known: {', '.join(PLANNERS)}")
    return PLANNERS[name]


@dataclass
class PlannerFactory:
    """Makes planners of one kind and settings, all drawing from ``rng``: a robot's first planner
    and those for the models its learner rebuilds. Copying it copies the generator, so a copied
    robot (with its planner, copied in the same ``deepcopy``) keeps one stream of its own."""

    kind: str
    rng: np.random.Generator
    settings: dict = field(default_factory=dict)

    def __call__(self, model: POMDP) -> Planner:
        return make_planner(self.kind, model, self.rng, **self.settings)


def make_planner(kind: str, model: POMDP, rng: np.random.Generator, clock=time.perf_counter, **settings) -> Planner:
    """A planner of ``kind`` for ``model``; ``settings`` as declared in :data:`PLANNERS`; ``clock``
    (seconds) keeps its budget (a test gives its own)."""
    spec = planner_kind(kind)
    return spec.build(model, rng, spec.settings_from(settings), clock)
