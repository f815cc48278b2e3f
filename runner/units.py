"""Units: conversion of SI values into the units used in summaries and plots, and when two units
agree (``same_unit``)."""
from __future__ import annotations

import math

STANDARD_GRAVITY = 9.80665  # m/s^2, defines the gram-force

# report unit -> (SI unit it converts from, factor: report value = factor * SI value)
REPORT_UNITS: dict[str, tuple[str, float]] = {
    "deg": ("rad", 180.0 / math.pi),
    "deg/s": ("rad/s", 180.0 / math.pi),
    "cm": ("m", 100.0),
    "mm": ("m", 1000.0),
    "cm/s": ("m/s", 100.0),
    "gf": ("N", 1000.0 / STANDARD_GRAVITY),
    "mN": ("N", 1000.0),
    "g": ("kg", 1000.0),
    "min": ("s", 1.0 / 60.0),
    "mA": ("A", 1000.0),
    "mAh": ("C", 1.0 / 3.6),
    "%": ("1", 100.0),
}


def conversion(report_unit: str) -> tuple[str, float]:
    """The SI unit a report unit converts from and the factor; KeyError lists the known ones."""
    if report_unit not in REPORT_UNITS:
        raise KeyError(f"unknown report unit '{report_unit}' "
                       f"(known: {', '.join(REPORT_UNITS)})")
    return REPORT_UNITS[report_unit]


def same_unit(a: str, b: str) -> bool:
    """True when two units agree, as a connection and a metric's report unit need them to.

    '' is a unit that was not declared (an FMU's variable without ``unit``, which FMI leaves
    open): it agrees with every unit, either way round, for nothing says it is wrong. '1' is a
    declared unit, dimensionless, and agrees only with '1': a ratio or a count connected to a
    length is the mistake the check is for. Every native component declares its units, so an
    undeclared one comes only from an imported FMU.
    """
    return not a or not b or a == b
