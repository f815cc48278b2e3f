"""Valid values of a parameter or an input: a range of numbers or a set of choices, and why.

As FMI declares ``min`` and ``max`` on a number and the items of an enumeration, a declaration
says which values make physical sense (docs/design.md, Components)::

    mass = Parameter(0.0374, "kg", "total mass", valid=above(0.0, "a body has mass"))
    mode = Parameter("online", "", "side model", valid=one_of("online", "table"))

FMI's bounds are inclusive; a value that must differ from its limit (a mass, a time step) has a
strict bound (``above``, ``below``), which an FMU exporter writes as the inclusive ``min`` or
``max`` it borders on. The range of a vector holds for each element. ``any_real`` and
``any_text`` say on purpose that every finite number (an angle, a position) or every text (YAML
parsed by the component) is welcome, so a declaration without ``valid`` is an oversight.
"""
from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any


class Valid(ABC):
    """What a declaration accepts; ``check`` raises ValueError, saying what was expected."""

    reason: str

    @abstractmethod
    def accepts(self, value: Any) -> bool:
        """True when ``value`` (one element of a vector) is valid."""

    @abstractmethod
    def expected(self, unit: str = "") -> str:
        """What a valid value is, as the end of 'expected ...'."""

    def check(self, value: Any, unit: str = "") -> None:
        """ValueError unless ``value`` (a scalar, or every element of a tuple) is valid."""
        elements = value if isinstance(value, tuple) else (value,)
        for index, element in enumerate(elements):
            if not self.accepts(element):
                where = f" at [{index + 1}]" if isinstance(value, tuple) else ""
                because = f" ({self.reason})" if self.reason else ""
                raise ValueError(f"expected {self.expected(unit)}{because}, "
                                 f"got {_shown(element)}{where}")


@dataclass(frozen=True)
class Range(Valid):
    """Numbers from ``low`` to ``high``, each bound inclusive unless strict (infinite: none)."""

    low: float = -math.inf
    high: float = math.inf
    low_strict: bool = False
    high_strict: bool = False
    reason: str = ""

    def accepts(self, value: Any) -> bool:
        """True within the bounds."""
        above_low = value > self.low if self.low_strict else value >= self.low
        below_high = value < self.high if self.high_strict else value <= self.high
        return bool(above_low and below_high)

    def expected(self, unit: str = "") -> str:
        """'a value > 0 kg', 'a value in [0, 1]', 'any number'."""
        if self.bounded:
            unit = f" {unit}" if unit and unit != "1" else ""
            return f"a value {'in ' if self._two_sided else ''}{self}{unit}"
        return "any number"

    @property
    def bounded(self) -> bool:
        """True when a bound is finite."""
        return math.isfinite(self.low) or math.isfinite(self.high)

    @property
    def minimum(self) -> float | None:
        """FMI's ``min``: the lower bound (None when there is none)."""
        return self.low if math.isfinite(self.low) else None

    @property
    def maximum(self) -> float | None:
        """FMI's ``max``: the upper bound (None when there is none)."""
        return self.high if math.isfinite(self.high) else None

    @property
    def _two_sided(self) -> bool:
        return math.isfinite(self.low) and math.isfinite(self.high)

    def __str__(self) -> str:
        if self._two_sided:
            return (f"{'(' if self.low_strict else '['}{self.low:g}, {self.high:g}"
                    f"{')' if self.high_strict else ']'}")
        if math.isfinite(self.low):
            return f"{'>' if self.low_strict else '>='} {self.low:g}"
        if math.isfinite(self.high):
            return f"{'<' if self.high_strict else '<='} {self.high:g}"
        return "any"


@dataclass(frozen=True)
class Choices(Valid):
    """One of a few values: the items of an enumeration (strings, or numbers naming modes)."""

    values: tuple
    reason: str = ""

    def accepts(self, value: Any) -> bool:
        """True for one of the values."""
        return value in self.values

    def expected(self, unit: str = "") -> str:
        """'one of online, table'."""
        return "one of " + ", ".join(_shown(v, quoted=False) for v in self.values)

    def __str__(self) -> str:
        return "|".join(_shown(v, quoted=False) for v in self.values)


@dataclass(frozen=True)
class Text(Valid):
    """Any text: a string the component parses and checks itself (YAML, a table)."""

    reason: str = ""

    def accepts(self, value: Any) -> bool:
        """Every text is accepted here."""
        return True

    def expected(self, unit: str = "") -> str:
        """'any text'."""
        return "any text"

    def __str__(self) -> str:
        return "text"


def above(low: float, reason: str = "") -> Range:
    """Numbers greater than ``low``."""
    return Range(low, low_strict=True, reason=reason)


def at_least(low: float, reason: str = "") -> Range:
    """Numbers from ``low`` up."""
    return Range(low, reason=reason)


def below(high: float, reason: str = "") -> Range:
    """Numbers less than ``high``."""
    return Range(high=high, high_strict=True, reason=reason)


def between(low: float, high: float, reason: str = "", *, low_strict: bool = False,
            high_strict: bool = False) -> Range:
    """Numbers from ``low`` to ``high``, both inclusive unless said strict."""
    return Range(low, high, low_strict, high_strict, reason)


def any_real(reason: str = "") -> Range:
    """Every finite number, on purpose (an angle, a position, a signed offset)."""
    return Range(reason=reason)


def one_of(*values: Any, reason: str = "") -> Choices:
    """One of ``values``."""
    return Choices(tuple(values), reason)


def any_text(reason: str = "") -> Text:
    """Any text, on purpose: the component parses it and says what is wrong."""
    return Text(reason)


# ----- ranges many declarations share, each with its physical reason ------------------------
STEP = above(0.0, "a step advances time")
TIME_CONSTANT = at_least(0.0, "a time constant or delay; 0: none")
DURATION = at_least(0.0, "a span of time")
SPREAD = at_least(0.0, "a spread (standard deviation, noise density, random walk); 0: none")
GAIN = at_least(0.0, "a negative gain pushes away from the setpoint")
FLIGHT_GAIN = any_real("a flight loop's gain: a wrong sign destabilises the loop, which "
                       "'triflap verify' reports")
LIMIT = at_least(0.0, "a limit of a magnitude")
FRACTION = between(0.0, 1.0, "a fraction of the whole")
ANGLE = any_real("an angle or a phase: any value is one")
COORDINATE = any_real("a coordinate or a signed offset")


def _shown(value: Any, quoted: bool = True) -> str:
    if isinstance(value, str):
        return repr(value) if quoted else value
    return f"{value:g}" if isinstance(value, float) else str(value)
