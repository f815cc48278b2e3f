"""Metric checks: a run's metric values read against the references its scenario gives them.

A metric entry may add, in the metric's report unit, a bound (``at_least``, ``at_most``: either
or both), the prototype's figure (``prototype``) and a ``note`` for the reader. Only the bound
is checked: a value is ``within`` or ``outside`` it, and a bounded metric without a value (its
window never reached, or no sample left) is ``not measured``, which fails the check as well. A
metric with only a prototype figure or a note has ``no bound``: they are printed beside its
value and kept in the summary, nothing more. ``triflap run`` exits 1 when a check fails.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping

from components.documents.errors import Location
from runner.specs import MetricReference, MetricSpec

WITHIN, OUTSIDE, NOT_MEASURED, NO_BOUND = "within", "outside", "not measured", "no bound"
_NUMBERS = ("at_least", "at_most", "prototype")


def metric_reference(entry: Mapping[str, Any], at: Callable[[str], Location]
                     ) -> MetricReference:
    """The reference of a metric entry (schema-checked); a ScenarioError at the key for a
    value that is not finite or a bound that no value could keep."""
    numbers = {key: entry.get(key) for key in _NUMBERS}
    for key, value in numbers.items():
        if value is not None and not math.isfinite(value):
            raise at(key).error(f"expected a finite number in the metric's report unit, "
                                f"got {value}")
    low, high = numbers["at_least"], numbers["at_most"]
    if low is not None and high is not None and low > high:
        raise at("at_most").error(f"at_most {high:g} is below at_least {low:g}: no value "
                                  "could keep the bound")
    return MetricReference(**{k: None if v is None else float(v) for k, v in numbers.items()},
                           note=entry.get("note", ""))


@dataclass(frozen=True)
class MetricCheck:
    """One metric's value beside its reference, and how it stands against its bound."""

    name: str
    value: float | None
    unit: str
    reference: MetricReference

    @property
    def status(self) -> str:
        """within, outside, not measured (bounded, but no value) or no bound."""
        low, high = self.reference.at_least, self.reference.at_most
        if not self.reference.bounded:
            return NO_BOUND
        if self.value is None:
            return NOT_MEASURED
        kept = (low is None or self.value >= low) and (high is None or self.value <= high)
        return WITHIN if kept else OUTSIDE

    @property
    def failed(self) -> bool:
        """True when the value broke its bound or was never measured."""
        return self.status in (OUTSIDE, NOT_MEASURED)

    def annotation(self) -> str:
        """What the run prints after the value: the bound (flagged in capitals when the check
        failed), the prototype's figure and the note, each only when given."""
        parts = []
        if self.reference.bounded:
            flag = {WITHIN: "within bound", OUTSIDE: "OUTSIDE bound",
                    NOT_MEASURED: "NOT MEASURED, bound"}[self.status]
            parts.append(f"{flag}: {bound_text(self.reference, self.unit)}")
        if self.reference.prototype is not None:
            parts.append(f"prototype: {_quantity(self.reference.prototype, self.unit)}")
        if self.reference.note:
            parts.append(f"note: {self.reference.note}")
        return "; ".join(parts)

    def summary(self) -> dict[str, Any]:
        """The check as summary.json keeps it (every key present, null when not given)."""
        reference = self.reference
        return {"value": self.value, "unit": self.unit, "at_least": reference.at_least,
                "at_most": reference.at_most, "prototype": reference.prototype,
                "note": reference.note, "status": self.status}


def check_metrics(metrics: tuple[MetricSpec, ...], values: Mapping[str, float | None]
                  ) -> tuple[MetricCheck, ...]:
    """The checks of every metric that has a reference, in the scenario's order."""
    return tuple(MetricCheck(m.name, values.get(m.name), m.unit, m.reference)
                 for m in metrics if m.reference.given)


def bound_text(reference: MetricReference, unit: str) -> str:
    """A bound in words: 'at most 0.05', 'at least 1 deg', 'between 0.9 and 1.1'."""
    low, high = reference.at_least, reference.at_most
    if low is not None and high is not None:
        return f"between {low:g} and {_quantity(high, unit)}"
    if high is None:
        return f"at least {_quantity(low, unit)}"
    return f"at most {_quantity(high, unit)}"


def _quantity(value: float, unit: str) -> str:
    return f"{value:g} {unit}" if unit else f"{value:g}"
