"""The running human: one step at a time she picks an action in her state, and her next state
comes from, in this order, (1) her reaction to the robot (:mod:`.reactions`), (2) the physical
grasp outcome for a grasp attempt, (3) her type's transition table (:mod:`.human_types`).
GlobalSuccess and GlobalFail are never sampled: they come from the trays (the task rules), so her
state always agrees with the physical world."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..pomdp.copying import copy_sharing, shallow_copy
from .config import lognormal_draw
from .human_types import ACTION_INDEX, HUMAN_ACTIONS, HUMAN_STATES, OUTCOME_STATES, ROBOT_INTERVENTIONS, STATE_INDEX, \
    Counters, HumanType, default_human_types
from .reactions import Reactions, load_reactions
from .schedule import Schedule, load_schedule


# --- the running human -----------------------------------------------------------------------
@dataclass
class StepOutcome:
    action: str  # the human's action this step
    next_state: str  # before the trays: GlobalSuccess/GlobalFail are set by the task rules
    grasp_succeeded: bool  # a successful lift: the product is being placed in a green container
    warned: bool  # this step is the stop gesture
    approved_robot: bool
    reaction: str | None = None  # "accepted" | "refused": her answer to a take-over during this step


@dataclass
class Human:
    """One simulated person over a scenario: type per task, trust per scenario, counters per task.

    Her random numbers come from separate streams (:meth:`create`): the type of every task and
    her trust from their own, each task's grasp outcomes from a stream of that task, and her
    choices and reactions from the rest. So every condition of an experiment meets the same type
    sequence, trust and (attempt by attempt) grasp outcomes, whatever the robot does; her step
    lengths, choices and reactions come from streams of each task, so a task meets the same draws
    whatever happened in the tasks before it."""

    types: dict[str, HumanType]
    reactions: Reactions
    schedule: Schedule
    rng: np.random.Generator  # her choices, transitions and reactions
    trust: bool = True
    type_name: str = "normal"
    state: str = "TaskHuman"
    counters: Counters = field(default_factory=Counters)
    task: int = 0
    away: bool = False
    rng_type: np.random.Generator | None = None  # the type of each task (None: ``rng``)
    grasp_seed: np.random.SeedSequence | None = None  # each task's grasp outcomes (None: ``rng``)
    rng_grasp: np.random.Generator | None = None
    gave_up: bool = False  # she warned the robot off and leaves the task to it
    warn_from_s: float | None = None  # her stop gesture may start from this time
    lead_in: bool = False  # a row of idling comes before her stop gesture
    duration_seed: np.random.SeedSequence | None = None  # each task's step lengths (None: ``rng``)
    rng_duration: np.random.Generator | None = None
    choice_seed: np.random.SeedSequence | None = None  # each task's choices and reactions (None: one ``rng``)
    chooser: object | None = None  # a person's picks (collab.operator.OperatorChoices) instead of her type's
    steps: int = 0  # her steps resolved in this task
    yielded: bool = False  # she let the robot take over and goes on as her type does, without lifting

    @classmethod
    def create(cls, seed, types=None, reactions=None, schedule=None) -> "Human":
        """A person from ``seed`` (a SeedSequence, or a Generator to draw one from)."""
        if isinstance(seed, np.random.Generator):
            seed = np.random.SeedSequence(int(seed.integers(2 ** 63)))
        choices, kind, trust_seed, grasp, durations = seed.spawn(5)
        reactions = reactions or load_reactions()
        trust = bool(np.random.default_rng(trust_seed).random() < reactions.trust_probability)
        return cls(types or default_human_types(), reactions, schedule or load_schedule(),
                   np.random.default_rng(choices), trust, rng_type=np.random.default_rng(kind), grasp_seed=grasp,
                   duration_seed=durations, choice_seed=choices)

    def start_task(self, task: int, type_name: str | None = None) -> None:
        """New product: the type is drawn from the schedule (first task: its default type), state TaskHuman."""
        self.task = task
        first = self.schedule.default_type
        self.type_name = type_name or (first if task == 1 else
                                       self.schedule.draw_type(task, self.rng_type or self.rng))
        if self.type_name not in self.types:
            raise KeyError(f"human type {self.type_name!r} is not registered; known: {sorted(self.types)}")
        for seed, name in ((self.grasp_seed, "rng_grasp"), (self.duration_seed, "rng_duration"),
                           (self.choice_seed, "rng")):
            if seed is not None:  # a stream of this task's own: what the robot did in earlier tasks moves nothing
                setattr(self, name, np.random.default_rng(np.random.SeedSequence(seed.entropy,
                                                                                 spawn_key=seed.spawn_key + (task,))))
        self.state = "TaskHuman"
        self.counters = Counters()
        self.away = self.gave_up = self.lead_in = False
        self.steps = 0
        self.yielded = False
        self.warn_from_s = None

    def __deepcopy__(self, memo):
        """Copy what changes (state, counters); share the immutable types, reactions and schedule,
        and the random generators, so Drake's per-update copies of abstract state stay cheap. (The
        diagram commits every update in order, so a shared generator draws the same sequence.)"""
        twin = shallow_copy(self)
        twin.counters = shallow_copy(self.counters)
        return twin

    def fork(self, memo=None) -> "Human":
        """A copy with generators of its own (a fresh Context's human); the types, reactions and
        schedule stay shared (immutable)."""
        return copy_sharing(self, (self.types, self.reactions, self.schedule, self.chooser), memo)

    @property
    def type(self) -> HumanType:
        return self.types[self.type_name]

    @property
    def present(self) -> bool:
        return not self.away

    def choose_action(self, now: float | None = None, step: int = 0) -> str:
        """Her next action: an operator's pick if a person plays her (``chooser``), else her type's."""
        if self.chooser is not None:
            picked = self.chooser.take(now, self.task, step)
            if picked is not None:
                return picked
            if self.chooser.fallback == "idle":
                return "idle"
        s = self.state
        if s == "WarningTheRobot":
            return "warnRobot"  # the warning state is followed by the stop gesture (paper §3.3)
        if s in ("Recovery",) or self.away:
            return "walkAway"  # gone for the rest of the task
        if s == "TaskHuman":
            return "idle"  # every task starts with a look at the new product
        if s in ("TaskRobot",) + OUTCOME_STATES or self.gave_up:
            return "idle"  # the robot has the task, or she left it to the robot after warning it off
        p = self.type.action_probabilities(s)
        if self.yielded:  # she lets the robot finish: no lift of hers, no stop gesture
            p = p.copy()
            p[[ACTION_INDEX["graspAttempt"], ACTION_INDEX["warnRobot"]]] = 0.0
            if p.sum() <= 0:
                return "idle"
            p = p / p.sum()
        return HUMAN_ACTIONS[int(self.rng.choice(len(HUMAN_ACTIONS), p=p))]

    def draw_grasp_success(self) -> bool:
        """The physical outcome of a grasp attempt now (fails more often late in the scenario)."""
        p_fail = min(0.95, self.schedule.grasp_failure_probability(self.task) * self.type.grasp_failure_scale)
        return bool((self.rng_grasp or self.rng).random() >= p_fail)

    def step(self, action: str, robot_action: str | None, grasp_success: bool | None = None,
             takeover_s: float = 0.0, takeover_at: float | None = None, grasp_first: bool = False) -> StepOutcome:
        """Resolve one step: ``action`` is hers, ``robot_action`` what the robot did during it,
        ``grasp_success`` the physical outcome of her grasp (drawn here when not given). For a
        take-over, ``takeover_s`` is when it began into the task and ``takeover_at`` on the clock.
        With ``grasp_first`` (the take-over came while her grasp was in flight and the arm has not
        lifted the product) her grasp resolves first: a successful lift lands and she does not
        answer; after a failed one she answers the take-over from FailedToGrasp."""
        s, rng = self.state, self.rng
        self.steps += 1
        warned = action == "warnRobot"
        approved = False
        reaction = None
        grasp_ok = False
        if action == "walkAway":
            self.away = True  # she has left, whatever the robot does meanwhile
        if robot_action == "cancel":
            self.yielded = False  # the robot gave the product back
        give_up = self.reactions.gives_up_after_warning
        if warned and give_up > 0 and (give_up >= 1 or rng.random() < give_up):
            self.gave_up = True
        answers = robot_action in ROBOT_INTERVENTIONS and self.chooser is None and not self.yielded and \
            (self.reactions.answers_while_warning or s not in ("WarningTheRobot", "RobotIsWarned"))
        # (a person playing her answers with her own gestures: a stop gesture cancels the take-over)
        landed = False
        if answers and grasp_first and action == "graspAttempt" and s not in OUTCOME_STATES + ("TaskRobot",):
            landing = self.schedule.landing_while_arm_reaches
            if landing < 1.0:  # the arm reaching for the product decides whether her lift lands
                landed = bool(rng.random() < landing)
            else:
                landed = self.draw_grasp_success() if grasp_success is None else bool(grasp_success)
            grasp_ok = landed
            if landed:
                answers = False  # she does not answer: her lift is done
            else:
                s, action = "FailedToGrasp", None  # she answers after her failed lift, from there
                self.counters.observe(s)
        if s in OUTCOME_STATES or s == "TaskRobot":
            nxt = s
        elif landed:
            nxt = "Evaluating"  # her lift lands (GlobalSuccess once it does)
        elif s == "WarningTheRobot" and action != "warnRobot":
            nxt = s  # she watched the robot before her stop gesture
        elif answers:
            p = self.reactions.approval_probability(s, action, self.counters, self.trust, takeover_s)
            approved = bool(rng.random() < p)
            reaction = "accepted" if approved else "refused"
            nxt = "TaskRobot" if approved else "WarningTheRobot"
            if approved and self.reactions.goes_on_after_accepting:
                self.yielded = True
                nxt = self._draw_next(s, action or "idle")
            if not approved and takeover_at is not None:
                r = self.reactions
                self.warn_from_s = takeover_at + lognormal_draw(r.warning_delay_s, r.warning_delay_sigma, rng)
                self.lead_in = r.lead_in > 0 and bool(rng.random() < r.lead_in)
        elif robot_action == "point" and s == "NoAttention":
            nxt = "Evaluating"  # reminded: back to the product
        elif action == "graspAttempt":
            grasp_ok = self.draw_grasp_success() if grasp_success is None else bool(grasp_success)
            nxt = "Evaluating" if grasp_ok else "FailedToGrasp"  # success: GlobalSuccess once it lands
        else:
            nxt = self._draw_next(s, action)
        if self.away and nxt not in ("TaskRobot",) + OUTCOME_STATES:
            nxt = "Recovery"
        self.state = nxt
        self.counters.observe(nxt)
        return StepOutcome(action or "graspAttempt", nxt, grasp_ok, warned, approved, reaction)

    def _draw_next(self, state: str, action: str) -> str:
        """Her next state from her type's row (outcomes excluded: the trays set them)."""
        p = self.type.next_state_probabilities(state, action, self.steps).copy()
        p[[STATE_INDEX[o] for o in OUTCOME_STATES]] = 0.0
        return HUMAN_STATES[int(self.rng.choice(len(HUMAN_STATES), p=p / p.sum()))] if p.sum() > 0 else state

    def set_outcome(self, success: bool) -> None:
        """The trays decided the task: the human's state follows the physical world."""
        self.state = "GlobalSuccess" if success else "GlobalFail"
