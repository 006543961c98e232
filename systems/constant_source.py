"""ConstantAbstractSource: a value that never changes, as a system's one output port."""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem


class ConstantAbstractSource(LeafSystem):
    """``value`` on one output port that depends on nothing, so each Context computes it once.
    (Drake's ``ConstantValueSource`` port depends on every source, time among them, so it copies
    its value again at every tick whose reader evaluates it.)"""

    def __init__(self, value):
        super().__init__()
        self.value = value
        self.DeclareAbstractOutputPort("value", lambda: AbstractValue.Make(value),
                                       lambda context, output: output.set_value(self.value),
                                       prerequisites_of_calc={self.nothing_ticket()})
