"""How she answers the robot: a reaction model per kind (``reactions_<name>.yaml``): the paper's
rules (:class:`Reactions`, paper §4.1) or the human of the authors' logs (:class:`LoggedReactions`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

from .config import ConfigError, Fields, duration, load_yaml, model_file, model_files, model_path
from .human_types import HUMAN_STATES

if TYPE_CHECKING:
    from .human_types import Counters


class ReactionModel(Protocol):
    """What the running human asks of a reaction model (a file ``models/reactions_<name>.yaml``,
    whose ``kind`` names the rules it fills in: :data:`REACTION_KINDS`)."""

    name: str
    trust_probability: float  # P(trust = yes) per scenario
    gives_up_after_warning: float  # P(after her stop gesture she makes no further attempt)
    answers_while_warning: bool  # she answers a take-over while warning or warned too
    warning_delay_s: float  # her stop gesture starts at least this long after the take-over began (median)
    warning_delay_sigma: float  # log-normal spread of that delay (0: fixed)
    lead_in: float  # P(a row of idling comes before her stop gesture)
    goes_on_after_accepting: bool  # after accepting she goes on as her type does (else TaskRobot)

    def approval_probability(self, state: str, action: str, counters: "Counters", trust: bool,
                             takeover_s: float = 0.0) -> float:
        """P(she lets the robot take over) in ``state`` doing ``action``, ``takeover_s`` into the task."""


@dataclass(frozen=True)
class Reactions:
    """How the human answers a robot that intervenes (grasps) or points: this project's reading
    of the paper's §4.1 (``kind: paper``).

    Approve means she lets the robot take over (her state becomes TaskRobot); otherwise she warns
    (WarningTheRobot, then the stop gesture). Trust scales every approval probability.
    """

    warn_when_not_needed: float = 0.9  # still grasping / evaluating / briefly distracted
    approve_when_tired: float = 0.95  # the intervention is right when she is tired
    distraction_steps_for_full_approval: float = 4.0  # approval ∝ time distracted
    approve_after_failure: float = 0.8  # failed to lift and not trying again now
    trust_probability: float = 2.0 / 3.0  # P(trust = yes) per scenario
    distrust_approval_scale: float = 0.5  # approvals are this much less likely without trust
    gives_up_after_warning: float = 0.0  # P(after her stop gesture she makes no further attempt)
    warning_delay_s: float = 0.0  # her stop gesture starts at least this long after the take-over began (median)
    answers_while_warning: bool = True  # she answers a take-over while warning or warned too
    name: str = "paper"
    warning_delay_sigma: float = 0.0  # log-normal spread of that delay (0: fixed)
    lead_in: float = 0.0  # P(a row of idling comes before her stop gesture)
    goes_on_after_accepting: bool = False  # accepting hands her the task's end as TaskRobot (False) or she goes on

    def approval_probability(self, state: str, action: str, counters: "Counters", trust: bool,
                             takeover_s: float = 0.0) -> float:
        if action == "graspAttempt":  # still trying: never wants the robot in the way
            p = 0.0
        elif state in ("Tired", "Recovery") or action == "walkAway":  # tired, or leaving it to the robot
            p = self.approve_when_tired
        elif state == "NoAttention":
            p = min(1.0, counters.no_attention / self.distraction_steps_for_full_approval)
        elif state == "FailedToGrasp":
            p = self.approve_after_failure
        elif state == "TaskRobot":
            p = 1.0
        else:  # TaskHuman, Evaluating, WarningTheRobot, RobotIsWarned: she does not need help
            p = 1.0 - self.warn_when_not_needed
        return p if trust else p * self.distrust_approval_scale


@dataclass(frozen=True)
class LoggedReactions:
    """The human of the authors' logged runs (``kind: logged``, AUTHORS-LOGS §4): she answers a
    take-over she can see with a stop gesture with a probability that falls with the time into
    the task (``warn_by_time``: from each bin's start, in seconds) and is scaled by her state at
    the take-over (``state_factor``); otherwise she stops working and lets the robot finish (with
    ``goes_on_after_accepting`` her steps go on as her type's, without a lift or a stop gesture). After
    her stop gesture she makes no further attempt in that task, and the gesture starts at least
    ``warning_delay_s`` after the take-over began (a log-normal draw around it with spread
    ``warning_delay_sigma``); with probability ``lead_in`` a row of idling comes first."""

    warn_by_time: tuple[tuple[float, float], ...]
    state_factor: tuple[tuple[str, float], ...]
    trust_probability: float
    distrust_factor: float = 1.0  # P(warn) is multiplied by this without trust
    gives_up_after_warning: float = 1.0  # P(she makes no further attempt after her stop gesture)
    warning_delay_s: float = 5.0
    answers_while_warning: bool = True
    name: str = "logged"
    warning_delay_sigma: float = 0.0
    lead_in: float = 0.0
    goes_on_after_accepting: bool = False  # after accepting she goes on as her type does, never lifting

    def warn_probability(self, state: str, trust: bool, takeover_s: float) -> float:
        p = 0.0
        for start, value in self.warn_by_time:
            if takeover_s >= start:
                p = value
        p *= dict(self.state_factor).get(state, 1.0)
        return min(1.0, p if trust else p * self.distrust_factor)

    def approval_probability(self, state: str, action: str, counters: "Counters", trust: bool,
                             takeover_s: float = 0.0) -> float:
        if state == "TaskRobot":
            return 1.0
        return 1.0 - self.warn_probability(state, trust, takeover_s)


def reaction_models(models_dir=None) -> tuple[str, ...]:
    """The names of the reaction models: each file ``reactions_<name>.yaml`` of the models (shipped or overlaid)."""
    return tuple(sorted(Path(n).stem[len("reactions_"):] for n in model_files(models_dir)
                        if n.startswith("reactions_") and n.endswith(".yaml")))


def reactions_file(name: str, models_dir=None) -> Path:
    """The file of reaction model ``name``; an unknown name is a :class:`ConfigError` listing the known ones."""
    path = model_file(f"reactions_{name}.yaml", models_dir)
    if not path.is_file():
        raise ConfigError(path.parent, "reactions", name, f"no such reaction model; available: "
                          f"{', '.join(reaction_models(models_dir))} (files reactions_NAME.yaml)")
    return path


def load_reactions(path=None) -> ReactionModel:
    """A reaction model from its YAML file (default: ``reactions_paper.yaml``); ``kind`` picks the
    rules (:data:`REACTION_KINDS`)."""
    path, data = load_yaml(path or model_path("reactions_paper.yaml"))
    name = Path(path).stem.removeprefix("reactions_")
    kind = Fields(path, "", data).string("kind", "paper", choices=tuple(REACTION_KINDS))
    return REACTION_KINDS[kind](path, data, name)


def _load_paper(path, data, name) -> Reactions:
    f = Fields(path, "", data, ["kind", "description", "warn_when_not_needed", "approve_when_tired",
                                "distraction_steps_for_full_approval", "approve_after_failure",
                                "trust_probability", "distrust_approval_scale", "answers_while_warning"])
    return Reactions(
        warn_when_not_needed=f.number("warn_when_not_needed", low=0, high=1),
        approve_when_tired=f.number("approve_when_tired", low=0, high=1),
        distraction_steps_for_full_approval=f.number("distraction_steps_for_full_approval", low=1e-6),
        approve_after_failure=f.number("approve_after_failure", low=0, high=1),
        trust_probability=f.number("trust_probability", low=0, high=1),
        distrust_approval_scale=f.number("distrust_approval_scale", low=0, high=1),
        answers_while_warning=_reasoned_flag(path, f, "answers_while_warning", Reactions.answers_while_warning),
        name=name,
    )


def _load_logged(path, data, name) -> LoggedReactions:
    f = Fields(path, "", data, ["kind", "description", "warn_by_time", "state_factor", "trust_probability",
                                "distrust_factor", "gives_up_after_warning", "answers_while_warning",
                                "warning_delay_s", "warning_lead_in", "goes_on_after_accepting"])
    bins = f.sub("warn_by_time")
    times = []
    for key in bins.data:
        try:
            start = float(str(key).rstrip("s"))
        except ValueError:
            raise ConfigError(path, bins.name(str(key)), key, "a bin is named by its start in seconds, e.g. 15s") from None
        times.append((start, bins.number(key, low=0.0, high=1.0)))
    times.sort()
    if not times or times[0][0] != 0.0:
        raise ConfigError(path, "warn_by_time", list(bins.data), "the first bin must start at 0s")
    factors = f.sub("state_factor", HUMAN_STATES)
    delay, sigma = duration(path, "warning_delay_s", f.raw("warning_delay_s"))
    if delay > 30.0:
        raise ConfigError(path, "warning_delay_s", delay, "must be <= 30")
    return LoggedReactions(tuple(times), tuple((s, factors.number(s, low=0.0, high=10.0)) for s in factors.data),
                           f.number("trust_probability", low=0, high=1), f.number("distrust_factor", low=0, high=10),
                           f.number("gives_up_after_warning", low=0.0, high=1.0), delay,
                           _reasoned_flag(path, f, "answers_while_warning"), name, sigma,
                           f.number("warning_lead_in", low=0.0, high=1.0) if f.has("warning_lead_in") else 0.0,
                           _reasoned_flag(path, f, "goes_on_after_accepting", False))


def _reasoned_flag(path, f: Fields, key: str, default: bool | None = None) -> bool:
    """``key: {value: true|false, why: "reason"}``; ``default`` where the file leaves it out (None: required)."""
    if default is not None and not f.has(key):
        return default
    g = f.sub(key, ["value", "why"])
    flag = g.raw("value")
    if not isinstance(flag, bool):
        raise ConfigError(path, f"{key}.value", flag, "expected true or false")
    g.string("why")
    return flag


# the reaction models by kind: adding one is a rules class and its loader here
REACTION_KINDS = {"paper": _load_paper, "logged": _load_logged}
