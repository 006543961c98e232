"""Helpers shared by the systems: abstract ports, a process state kept in the Context
(:class:`StateSlot`), and the periodic update that runs a process of
:mod:`cobot_drake.collab.processes` on it. Each system keeps the handles these return (ports, its
slot), so nothing is looked up by name while it runs."""

from __future__ import annotations

import itertools

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import EventStatus

_NOTHING = EventStatus.DidNothing()
_KEYS = itertools.count(1)  # the key of every state stored in this process: each one new


class _Store:
    """The process states that a Context's keys name, held as one of its abstract parameters:
    so :meth:`Context.Clone` copies it with the keys, and no update event copies it (Drake copies
    a system's State around each of its unrestricted updates, not its parameters). The declared
    store is copied into each new Context, holding the declared state alone (key 0);
    a store that has held a run's states is copied when its Context is (a clone), and the copy
    holds forks of them
    (:meth:`~cobot_drake.collab.task.CheapCopy.fork`), so the clone draws from random generators
    of its own, each where the original's was."""

    __slots__ = ("objects", "slot")

    def __init__(self, objects: dict, slot: "StateSlot"):
        self.objects, self.slot = objects, slot

    def __deepcopy__(self, memo):
        if self.objects.keys() <= {0.0}:  # the declared store, or a new Context's: its initialization forks the state
            return _Store(dict(self.objects), self.slot)
        self.slot.diverged()  # the same keys now name other objects in the clone
        return _Store({key: value.fork() for key, value in self.objects.items()}, self.slot)


class StateSlot:
    """One process state of ``system``, in the Context: the State holds a float key, which Drake
    copies in C++ around every update, and the key names the stored object in the Context's
    :class:`_Store` parameter. A stored object is never changed (an update stores a changed
    :meth:`~cobot_drake.collab.task.CheapCopy.thaw` of it under a new key), so the key a Context
    or its clone holds always reads what was stored. The store keeps only what its Context's key
    names and the state an update has just stored, so it stays two objects long however long the
    run. A run starts from a fork of ``value`` (:meth:`~cobot_drake.collab.task.CheapCopy.fork`),
    so every Context starts from the same value and none shares a random generator with another;
    a Context not yet initialized reads ``value`` itself. A clone of a Context holds forks of its
    states under the same keys (:class:`_Store`), so from the first clone on this slot reads every
    state from its Context's store; until then it keeps the last state it read (no key names two
    objects), which spares an ordinary tick the store's lookup."""

    def __init__(self, system, value):
        self.system = system
        self.index = system.DeclareAbstractState(AbstractValue.Make(0.0))
        self.store_index = system.DeclareAbstractParameter(AbstractValue.Make(_Store({0.0: value}, self)))
        # the last key read and what it names, one tuple read whole (as threads may); None once a
        # Context was cloned, as a key may then name different objects in different Contexts
        self._last: tuple | None = (0.0, value)
        system.DeclareInitializationUnrestrictedUpdateEvent(lambda context, state: self.put(context, state,
                                                                                          value.fork()))

    def diverged(self) -> None:
        """A Context was cloned: a key may now name different objects in different Contexts."""
        self._last = None

    @property
    def _cached(self) -> bool:
        """Whether the slot still keeps the last state it read (no Context was cloned)."""
        return self._last is not None

    def get(self, context):
        """The state that ``context`` (this system's own) holds."""
        key = context.get_abstract_state(self.index).get_value()
        last = self._last
        if last is not None and key == last[0]:
            return last[1]
        value = context.get_abstract_parameter(self.store_index).get_value().objects.get(key)
        if value is None:
            raise RuntimeError(f"{self.system.get_name()}: the Context's state names a stored state (key {key:g}) "
                               "its parameters do not hold: its state was set from another Context without that "
                               "Context's parameters (copy both, as SetStateAndParametersFrom does)")
        if self._last is not None:
            self._last = (key, value)
        return value

    def put(self, context, state, value) -> None:
        """In an update of ``context``: store ``value`` as this system's next state in ``state``."""
        store = context.get_abstract_parameter(self.store_index).get_value().objects
        held = context.get_abstract_state(self.index).get_value()
        for key in [k for k in store if k != held]:  # superseded: no Context names them any more
            del store[key]
        key = float(next(_KEYS))
        store[key] = value
        state.get_mutable_abstract_state(self.index).set_value(key)


def abstract_input(system, name: str, example):
    return system.DeclareAbstractInputPort(name, AbstractValue.Make(example))


def abstract_state(system, value) -> StateSlot:
    """Declare ``value`` (a process state) as the system's state; its slot (:class:`StateSlot`)."""
    return StateSlot(system, value)


def abstract_output(system, name: str, example, getter, slot: StateSlot):
    """Output port copying ``getter(state_object)`` from the state in ``slot``."""
    def calc(context, output):
        output.set_value(getter(slot.get(context)))
    return system.DeclareAbstractOutputPort(name, lambda: AbstractValue.Make(example), calc,
                                            prerequisites_of_calc={system.all_state_ticket()})


def state_vector_output(system, name: str, size: int, calc):
    """Vector output computed from state and time only (no direct feedthrough)."""
    return system.DeclareVectorOutputPort(name, size, calc,
                                          prerequisites_of_calc={system.time_ticket(), system.all_state_ticket()})


def process_update(system, period: float, slot: StateSlot, step, quiet=None) -> None:
    """Every ``period`` seconds: let ``step(context, s)`` change ``s``, a thaw of the state in
    ``slot`` (:meth:`cobot_drake.collab.task.CheapCopy.thaw`: the processes change their state in
    place, and a stored state never changes), and store it as the update's result. A tick on which
    ``quiet(context, stored)`` (the process's own test that its update would change nothing) holds
    does no more and says so: a tick on which every unrestricted update did nothing writes no state
    back, so the outputs computed from the stored state are kept (the station's plant steps in a
    discrete update, after these)."""
    def update(context, state):
        stored = slot.get(context)
        if quiet is not None and quiet(context, stored):
            return _NOTHING
        s = stored.thaw()
        step(context, s)
        slot.put(context, state, s)
    system.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, update)
    system.update_period_s = period  # its tick, for whoever reads the diagram
