"""The FMI scalar variables of a component type, in value-reference order.

An exported FMU (``runner/export.py`` writes its modelDescription, ``fmus/component_slave.py``
runs it) declares one scalar per element of each declared variable, in declaration order, with
FMI structured naming for vectors (``x[1]``..``x[n]``), and value references 0, 1, 2, ... in that
order. A component takes its random seed at construction, not as a variable; its FMU adds the
Integer parameter ``seed`` for it (the scenario's seed) unless the type declares a variable of
that name itself.
"""
from __future__ import annotations

from dataclasses import dataclass

from components.base import PARAMETER, Component, Value, Variable, variable_names
from components.ranges import at_least

SEED = Variable(PARAMETER, 0, "", "the instance's random seed (the scenario's seed)",
                valid=at_least(0, "a numpy seed is a non-negative integer"), name="seed")

FMI_TYPES = {float: "Real", int: "Integer", bool: "Boolean", str: "String"}


@dataclass(frozen=True)
class Scalar:
    """One FMI scalar variable: its name and the declared variable (and element) it is."""

    name: str
    variable: Variable
    element: int | None  # 0-based index into a vector, None for a scalar variable

    @property
    def start(self) -> Value:
        """The declared start value of this element."""
        start = self.variable.start
        return start if self.element is None else start[self.element]

    @property
    def fmi_type(self) -> str:
        """Real, Integer, Boolean or String."""
        return FMI_TYPES[self.variable.kind]


def fmi_variables(component: type[Component]) -> tuple[Variable, ...]:
    """The variables a component type's FMU declares: its own, then ``seed`` unless it has one."""
    own = component.variables
    return own if any(v.name == SEED.name for v in own) else (*own, SEED)


def adds_seed(component: type[Component]) -> bool:
    """True when the FMU's ``seed`` parameter is its own (the component's seed at construction)."""
    return fmi_variables(component)[-1] is SEED


def fmi_scalars(component: type[Component]) -> tuple[Scalar, ...]:
    """Every scalar of a component type's FMU; the position of each is its value reference."""
    return tuple(Scalar(name, var, index if var.size else None)
                 for var in fmi_variables(component)
                 for index, name in enumerate(variable_names(var)))
