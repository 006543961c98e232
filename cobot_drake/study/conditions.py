"""The conditions of a study: Table 1's columns, each a name, a label, a colour and how it
changes the shared scenario config. Adding a condition is one entry of :data:`CONDITIONS`: the
tables, the report, the figures and the ablations read it."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..scenario import ScenarioConfig


@dataclass(frozen=True)
class Condition:
    """One column of Table 1: a name, a label, how it changes the shared scenario config, and
    which of the authors' robots it reproduces (``paper``: the condition key of each metric's
    ``references``)."""

    name: str
    label: str
    configure: Callable[[ScenarioConfig], ScenarioConfig]
    paper: str | None = None
    colour: str = "tab:gray"  # of its lines in every figure
    in_figures: bool = True  # drawn in Figure 7 (a design not chosen is in the tables only)

    def config(self, base: ScenarioConfig, k: int) -> ScenarioConfig:
        """Scenario ``k`` of this condition: seed ``base.seed + k`` (the study's first seed plus k)."""
        return dataclasses.replace(self.configure(base), seed=base.seed + k)

    def robot(self, base: ScenarioConfig) -> str:
        return self.configure(base).robot


# the authors' proactive robot (GPL data beside the checkout, never copied into the project)
AUTHORS_PROACTIVE_MODEL = Path(__file__).resolve().parents[2].parent / "shared" / "reference" / "hri2018" / \
    "proactive_robot_pomdp.pomdpx"


def _robot(kind):
    """Our robot of ``kind`` (a ``robot_model`` in the shared config is for the authors' condition)."""
    return lambda cfg: dataclasses.replace(cfg, robot=kind, robot_model=None)


def _proactive(**changes):
    """Our proactive robot with ``changes`` to its design (a design not chosen)."""
    return lambda cfg: dataclasses.replace(_robot("proactive")(cfg), **changes)


def _authors_proactive(cfg: ScenarioConfig) -> ScenarioConfig:
    model = cfg.robot_model or str(AUTHORS_PROACTIVE_MODEL)
    if not Path(model).is_file():
        raise ValueError(f"the authors_proactive condition needs the authors' model: {model} is missing; "
                         f"give one with --robot-model FILE.pomdpx")
    return dataclasses.replace(cfg, robot="proactive", robot_model=model)


CONDITIONS: dict[str, Condition] = {c.name: c for c in (
    Condition("proactive", "proactive", _robot("proactive"), paper="proactive", colour="tab:blue"),
    Condition("reactive", "reactive", _robot("reactive"), paper="reactive", colour="tab:orange"),
    Condition("human_alone", "human alone", _robot("none"), colour="tab:gray"),
    # the proactive POMDP acting on its offline alpha-vector policy (the study's offline settings, if
    # its planner is the offline one; else the cell's defaults)
    Condition("proactive_offline", "proactive, offline policy",
              lambda cfg: dataclasses.replace(_robot("proactive")(cfg), planner=dataclasses.replace(
                  cfg.planner, kind="offline", settings=cfg.planner.settings if cfg.planner.kind == "offline" else ())),
              colour="tab:green", in_figures=False),
    # the authors' own proactive POMDP (or any --robot-model) in the same world, with our planner
    Condition("authors_proactive", "authors' proactive", _authors_proactive, paper="proactive",
              colour="tab:purple"),
    # the designs not chosen, beside the chosen one (our timed model, learning her answers)
    Condition("proactive_no_learning", "proactive, no learning", _proactive(learning="off"),
              colour="tab:cyan", in_figures=False),
    Condition("proactive_unseen_accepted", "proactive, unseen answers accepted", _proactive(learning="unseen-accepted"),
              colour="tab:red", in_figures=False),
    Condition("proactive_thompson", "proactive, Thompson sampling of her answers", _proactive(learning="thompson"),
              colour="tab:gray", in_figures=False),
    Condition("proactive_late_hazard", "proactive, late hazard only", _proactive(hazards="late"),
              colour="tab:olive", in_figures=False),
    Condition("proactive_no_last_chance", "proactive, no last-chance decision", _proactive(last_chance="off"),
              colour="tab:pink", in_figures=False),
    Condition("proactive_late_takeovers", "proactive, take-overs after the last chance",
              _proactive(late_takeovers="on"), colour="tab:green", in_figures=False),
    Condition("proactive_v2", "proactive v2 (typed clock)", _proactive(proactive_model="v2", learning="off"),
              colour="tab:brown", in_figures=False),
)}


DEFAULT_CONDITIONS = ("proactive", "reactive", "human_alone")
PAPER_COLUMNS = ("reactive", "proactive")  # the paper's Table 1 columns, in its order


def conditions_from(names) -> tuple[str, ...]:
    """Condition names checked against :data:`CONDITIONS`, each once in the order first named (a
    condition named twice runs once); ValueError names an unknown one, or says none was named."""
    for n in names:
        if n not in CONDITIONS:
            raise ValueError(f"unknown condition {n!r}; known: {', '.join(CONDITIONS)}")
    if not names:
        raise ValueError(f"no condition named; known: {', '.join(CONDITIONS)}")
    return tuple(dict.fromkeys(names))
