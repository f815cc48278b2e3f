"""FMI's variable types as numbers in the float store: which fmpy call sets and gets each, what
values it holds, and how a float crosses into an Integer, Enumeration or Boolean input.

Every input and output of an FMU but a String one is a number in the master's float store, so
it connects, records and is set like a Real: FMI 2's Real, Integer, Enumeration and Boolean,
FMI 3's Float64, Float32, Int8..Int64, UInt8..UInt64, Enumeration and Boolean. At the FMU's
boundary, in each step:

- into a Real or float input a float goes as it is;
- into an Integer (any integer type) or Enumeration input it is rounded to the nearest
  integer, ties to even (IEEE 754's default rounding, as numpy's ``rint`` and Python's
  ``round``): 0.5 -> 0, 1.5 -> 2, 2.5 -> 2, -0.5 -> 0, -1.5 -> -2, so a count that drifts to a
  half is not pushed up half of the time more than down;
- into a Boolean input: nonzero is true, zero false;
- refused, with a RunError naming the instance and the variable: a non-finite value into any
  of those three, a value the integer type cannot hold (an Int32 past 2**31 - 1, a negative
  UInt8), a value that is none of an Enumeration's items.

The store then holds what the FMU was given (the rounded integer, 0 or 1), so a recorded input
reads what the FMU saw. Outputs come back as floats, a Boolean as 0 or 1.

A scenario sets an Integer or Enumeration input with a whole number (``inputs:``, a phase's
``set:``) and a Boolean one with true or false, as it sets a parameter of that type; the
declared range of an integer type (its own ``min``/``max`` within what the type holds) and the
items of an Enumeration are checked where the value is written. A String input is text, held
apart from the store (``Component.string_inputs``): it is set from the scenario, never
connected. A String output is not read: nothing in a scenario takes text.

The values of one type (and one Enumeration's items) move with one fmpy call per step, grouped
once at setup (``ScalarGroup``).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from components.base import Variable, variable_names
from components.documents.errors import RunError
from components.ranges import Choices, Range


@dataclass(frozen=True)
class FmiType:
    """One FMI variable type: the Python kind of its values, the name of fmpy's get and set
    calls for it (``set`` + call), the integers it holds."""

    name: str
    kind: type
    call: str
    low: int | None = None
    high: int | None = None


def _integer(name: str, bits: int, signed: bool, call: str = "") -> FmiType:
    low, high = (-2 ** (bits - 1), 2 ** (bits - 1) - 1) if signed else (0, 2 ** bits - 1)
    return FmiType(name, int, call or name, low, high)


_FMI2 = {t.name: t for t in (
    FmiType("Real", float, "Real"), _integer("Integer", 32, True),
    _integer("Enumeration", 32, True, "Integer"), FmiType("Boolean", bool, "Boolean"),
    FmiType("String", str, "String"))}
_FMI3 = {t.name: t for t in (
    FmiType("Float64", float, "Float64"), FmiType("Float32", float, "Float32"),
    *(_integer(f"{sign}Int{bits}", bits, sign == "") for sign in ("", "U")
      for bits in (8, 16, 32, 64)),
    _integer("Enumeration", 64, True, "Int64"), FmiType("Boolean", bool, "Boolean"),
    FmiType("String", str, "String"))}


def fmi_type(type_name: str, fmi3: bool) -> FmiType | None:
    """The FMI type called ``type_name`` in FMI 3 (else FMI 2); None for one not supported
    (FMI 3's Binary and Clock)."""
    return (_FMI3 if fmi3 else _FMI2).get(type_name)


def integer_valid(kind: FmiType, declared: Range | None) -> Range:
    """The range of an integer variable: its declared min and max within what its type holds."""
    low, high = kind.low, kind.high  # ints, compared exactly with an int a scenario gives
    if declared is None:
        return Range(low, high, reason=f"what an FMI {kind.name} holds")
    return Range(max(declared.low, low), min(declared.high, high), reason=declared.reason)


def enumeration_valid(declared_type: Any) -> Choices:
    """The item values of an Enumeration variable's declared type, with their names."""
    items = [(int(item.value), item.name) for item in declared_type.items]
    named = ", ".join(f"{value} {name}" for value, name in items)
    return Choices(tuple(value for value, _ in items),
                   reason=f"the items of {declared_type.name}: {named}")


@dataclass(frozen=True)
class ScalarGroup:
    """The scalars of one FMI type (one Enumeration's, for an Enumeration) that one fmpy call
    moves: their value references, where they sit in the component's float array, and for
    errors the component's name and theirs."""

    kind: FmiType
    references: list[int]
    positions: np.ndarray
    owner: str
    names: list[str]
    items: frozenset[int] | None = None

    def values(self, array: np.ndarray) -> list:
        """The group's values in ``array`` as its type takes them (the module docstring's
        rules), written back into ``array`` as given; RunError for a value refused."""
        values = array[self.positions]
        if self.kind.kind is float:
            return values.tolist()
        self._refuse(~np.isfinite(values), values, "a finite value")
        if self.kind.kind is bool:
            given = values != 0.0
            array[self.positions] = given
            return given.tolist()
        rounded = np.rint(values) + 0.0  # + 0.0: a -0.5 rounds to 0, not to -0
        beyond = float(self.kind.high + 1)  # a power of 2: exact, where high may not be
        self._refuse((rounded < self.kind.low) | (rounded >= beyond), values,
                     f"a value an FMI {self.kind.name} holds, in [{self.kind.low}, "
                     f"{self.kind.high}]")
        array[self.positions] = rounded
        integers = [int(value) for value in rounded.tolist()]
        if self.items is not None and not self.items.issuperset(integers):
            self._refuse(np.array([v not in self.items for v in integers]), values,
                         "one of its items " + ", ".join(map(str, sorted(self.items))))
        return integers

    def _refuse(self, bad: np.ndarray, values: np.ndarray, expected: str) -> None:
        if bad.any():
            at = int(np.flatnonzero(bad)[0])
            raise RunError(f"component '{self.owner}' input '{self.names[at]}' "
                           f"({self.kind.name}) expected {expected}, got {float(values[at])!r}")


Port = tuple[Variable, list[int], FmiType, frozenset[int] | None]  # references, type, items


def scalar_groups(ports: list[Port], at: Callable[[str], int | slice], owner: str
                  ) -> list[ScalarGroup]:
    """The ports (variable, value references, type, enumeration items) of component ``owner``
    grouped by type, each scalar placed by ``at`` (its variable's index in the array)."""
    found: dict[tuple[FmiType, frozenset[int] | None], list[tuple[list, list, list]]] = {}
    for variable, references, kind, items in ports:
        index = at(variable.name)
        positions = list(range(index.start, index.stop)) if isinstance(index, slice) else [index]
        found.setdefault((kind, items), []).append(
            (list(references), positions, variable_names(variable)))
    return [ScalarGroup(kind, [r for refs, _, _ in members for r in refs],
                        np.array([p for _, places, _ in members for p in places], np.intp),
                        owner, [n for _, _, names in members for n in names], items)
            for (kind, items), members in found.items()]
