"""Helpers shared by the systems: abstract ports and state holding plain Python objects."""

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


def read(system, context, name: str):
    return system.GetInputPort(name).Eval(context)


class CheapCopy:
    """Mixin for abstract-state objects: Drake copies abstract state around every unrestricted
    update; messages are frozen, so a copy only needs to duplicate what :meth:`_copy_mutable` says."""

    def __deepcopy__(self, memo):
        twin = object.__new__(type(self))
        twin.__dict__.update(self.__dict__)
        twin._copy_mutable()
        return twin

    def _copy_mutable(self) -> None:
        pass
