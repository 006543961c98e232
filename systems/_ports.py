"""Helpers shared by the systems: abstract ports, and the periodic update that runs a process of
:mod:`cobot_drake.collab.task` on the system's abstract state."""

from __future__ import annotations

from pydrake.common.value import AbstractValue


def abstract_input(system, name: str, example):
    return system.DeclareAbstractInputPort(name, AbstractValue.Make(example))


def abstract_output(system, name: str, example, getter):
    """Output port copying ``getter(state_object)`` from abstract state 0."""
    def calc(context, output):
        output.set_value(getter(context.get_abstract_state(0).get_value()))
    return system.DeclareAbstractOutputPort(name, lambda: AbstractValue.Make(example), calc,
                                            prerequisites_of_calc={system.all_state_ticket()})


def state_vector_output(system, name: str, size: int, calc):
    """Vector output computed from state and time only (no direct feedthrough)."""
    return system.DeclareVectorOutputPort(name, size, calc,
                                          prerequisites_of_calc={system.time_ticket(), system.all_state_ticket()})


def process_update(system, period: float, step) -> None:
    """Every ``period`` seconds: let ``step(context, s)`` change ``s``, the copy of abstract state 0
    that Drake hands an unrestricted update to write (a deep copy of the context's, so the context
    is unchanged until Drake stores it; the processes change their state in place)."""
    def update(context, state):
        step(context, state.get_mutable_abstract_state(0).get_mutable_value())
    system.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, update)


def read(system, context, name: str):
    return system.GetInputPort(name).Eval(context)
