"""Card values: numbers that carry their unit, description and source.

A card entry is written once, with everything a reader or a declaration needs::

    MASS = Quantity(0.0374, "kg", "total mass", "docs/robot.md section 1",
                    above(0.0, "a body has mass"))

It is a float (``Count``: an int; ``Quantities``: a tuple) wherever it is used, so a
derivation reads as its equation and arithmetic on card values gives plain numbers.
``components.base.Parameter`` takes the start value, unit, description and valid range from it
(``mass = Parameter(robot.MASS)``; ``components.ranges``) and stores the bare number
(``plain``), so declarations pickle and compare as plain data.
"""
from __future__ import annotations

from typing import Any, Iterable

from components.ranges import Valid


class CardValue:
    """What a card value carries besides its number: SI unit, description, source and the
    values it may physically take (``valid``, for each element of a vector; None: not said)."""

    unit: str
    description: str
    source: str
    valid: Valid | None

    def __new__(cls, value: Any, unit: str, description: str, source: str,
                valid: Valid | None = None) -> Any:
        made = super().__new__(cls, cls._number(value))
        made.unit, made.description, made.source, made.valid = unit, description, source, valid
        if valid is not None:
            valid.check(plain(made), unit)
        return made

    @staticmethod
    def _number(value: Any) -> Any:
        """The number the value's built-in type is made from."""
        return value

    def __reduce__(self) -> tuple:
        return type(self), (plain(self), self.unit, self.description, self.source, self.valid)


class Quantity(CardValue, float):
    """A real card value: a float with ``unit``, ``description``, ``source`` and ``valid``."""


class Count(CardValue, int):
    """An integer card value (a number of things, iterations, bits): an int with its labels."""


class Quantities(CardValue, tuple):
    """A vector card value: a tuple of plain numbers sharing one unit, description, source and
    valid range."""

    @staticmethod
    def _number(value: Iterable[float]) -> tuple:
        """The elements as plain numbers."""
        return tuple(plain(v) for v in value)


def plain(value: Any) -> Any:
    """The bare number (or tuple of numbers) of a value; anything else unchanged."""
    if isinstance(value, bool):
        return value
    if isinstance(value, float):
        return float(value)
    if isinstance(value, int):
        return int(value)
    if isinstance(value, tuple):
        return tuple(plain(v) for v in value)
    return value


def unit_of(value: Any) -> str | None:
    """The unit a value carries: a card value's own, or the one unit of a tuple of card values.

    None when it carries none (a plain number, or a tuple with a plain element); ValueError
    when the card values of a tuple disagree.
    """
    if isinstance(value, CardValue):
        return value.unit
    if not isinstance(value, tuple) or not value:
        return None
    if not all(isinstance(v, CardValue) for v in value):
        return None
    units = {v.unit for v in value}
    if len(units) > 1:
        raise ValueError(f"card values of different units in one vector: {sorted(units)}")
    return units.pop()


def valid_of(value: Any) -> Valid | None:
    """The valid values a value carries: a card value's own, or the one range every card value
    of a tuple shares (None when it carries none)."""
    if isinstance(value, CardValue):
        return value.valid
    if not isinstance(value, tuple) or not value:
        return None
    ranges = {v.valid if isinstance(v, CardValue) else None for v in value}
    return ranges.pop() if len(ranges) == 1 else None


def card_names(namespace: dict[str, Any]) -> list[str]:
    """The public upper-case names of a card module (its ``__all__``)."""
    return [name for name in namespace if name.isupper() and not name.startswith("_")]
