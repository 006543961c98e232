"""Helpers shared by the systems: abstract ports, and the periodic update that runs a process of
:mod:`cobot_drake.collab.processes` on the system's abstract state. Each system keeps the handles
these return (ports, the state's index), so nothing is looked up by name while it runs."""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import EventStatus

_NOTHING = EventStatus.DidNothing()


def abstract_input(system, name: str, example):
    return system.DeclareAbstractInputPort(name, AbstractValue.Make(example))


def abstract_state(system, value) -> int:
    """Declare ``value`` (a process state) as abstract state; its index. The state a run starts
    from is set at initialization to a fork of ``value`` (:meth:`.task.CheapCopy.fork`), so every
    Context starts from the same value and none shares a random generator with another."""
    index = system.DeclareAbstractState(AbstractValue.Make(value))

    def start(context, state):
        state.get_mutable_abstract_state(index).set_value(value.fork())
    system.DeclareInitializationUnrestrictedUpdateEvent(start)
    return index


def abstract_output(system, name: str, example, getter, index: int):
    """Output port copying ``getter(state_object)`` from abstract state ``index``."""
    def calc(context, output):
        output.set_value(getter(context.get_abstract_state(index).get_value()))
    return system.DeclareAbstractOutputPort(name, lambda: AbstractValue.Make(example), calc,
                                            prerequisites_of_calc={system.all_state_ticket()})


def state_vector_output(system, name: str, size: int, calc):
    """Vector output computed from state and time only (no direct feedthrough)."""
    return system.DeclareVectorOutputPort(name, size, calc,
                                          prerequisites_of_calc={system.time_ticket(), system.all_state_ticket()})


def process_update(system, period: float, index: int, step, quiet=None) -> None:
    """Every ``period`` seconds: let ``step(context, s)`` change ``s``, a thaw of abstract state
    ``index`` (:meth:`cobot_drake.collab.task.CheapCopy.thaw`: the processes change their state in
    place, and a stored state never changes), and store it as the update's result. A tick on which
    ``quiet(context, stored)`` (the process's own test that its update would change nothing) holds
    does no more and says so: a tick on which every unrestricted update did nothing writes no state
    back, so Drake's copies and the outputs computed from the stored state are kept (the station's
    plant steps in a discrete update, after these)."""
    def update(context, state):
        stored = context.get_abstract_state(index).get_value()
        if quiet is not None and quiet(context, stored):
            return _NOTHING
        s = stored.thaw()
        step(context, s)
        state.get_mutable_abstract_state(index).set_value(s)
    system.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, update)
    system.update_period_s = period  # its tick, for whoever reads the diagram
