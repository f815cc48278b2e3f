"""The 1S LiPo cell: charge balance, open-circuit voltage table, internal resistance.

    charge        q' = -I                      (exact over a step: the current is held)
    state         soc = q / Q
    terminal      V = OCV(soc) - R_internal I  (OCV interpolated linearly in the table)

The terminal voltage feeds the current through within the instant (depends_on current). The
charge cannot go below empty: soc stops at 0. ``depleted`` latches to 1 the first time the
loaded terminal voltage falls below the cut-off or the charge runs out, as a low-voltage cut-off
would; it also depends on the current within the instant, since it watches the loaded voltage.
"""
from __future__ import annotations

from bisect import bisect_right
from typing import Any, Mapping, Sequence

import numpy as np

from components.base import Component, Input, Output, Parameter, StateOutput
from components.documents.errors import Location
from components.card.robot import (BATTERY_CAPACITY, BATTERY_CUTOFF_VOLTAGE, BATTERY_INITIAL_SOC,
                              BATTERY_INTERNAL_RESISTANCE, BATTERY_OCV_SOC, BATTERY_OCV_VOLTAGE)


class Battery(Component):
    """380 mAh 1S LiPo: state of charge from the exact charge balance, loaded terminal voltage."""

    capacity = Parameter(BATTERY_CAPACITY, physical=True)
    ocv_soc = Parameter(BATTERY_OCV_SOC, physical=True)
    ocv_voltage = Parameter(BATTERY_OCV_VOLTAGE, physical=True)
    internal_resistance = Parameter(BATTERY_INTERNAL_RESISTANCE, physical=True)
    initial_soc = Parameter(BATTERY_INITIAL_SOC)
    cutoff_voltage = Parameter(BATTERY_CUTOFF_VOLTAGE, physical=True)

    current = Input(0.0, "A", "current drawn from the cell (positive discharging)")

    voltage = Output(BATTERY_OCV_VOLTAGE[-1], "V", "terminal voltage", depends_on=("current",))
    soc = StateOutput(BATTERY_INITIAL_SOC, "1", "state of charge")
    depleted = Output(0.0, "1", "1 once the cell has reached its cut-off, else 0",
                      depends_on=("current",))

    @classmethod
    def check_parameters(cls, parameters: Mapping[str, Any],
                         where: Mapping[str, Location]) -> None:
        """Refuse an OCV table that is not one (table_problem)."""
        problem = table_problem(parameters["ocv_soc"], parameters["ocv_voltage"])
        if problem is not None:
            name, message = problem
            raise where[name].error(message)

    def setup(self, t0: float) -> None:
        """Check the table, start from the initial charge, cache the hot path's values."""
        self.check_parameters(self.parameters_view, self.parameter_places())
        self.charge = self.initial_soc * self.capacity
        self.tripped = False
        self._capacity, self._resistance = self.capacity, self.internal_resistance
        self._cutoff = self.cutoff_voltage
        self._table = (tuple(map(float, self.ocv_soc)), tuple(map(float, self.ocv_voltage)))
        self._current = self.index("current")
        self._voltage, self._soc, self._depleted = (self.index(name)
                                                    for name in ("voltage", "soc", "depleted"))

    def initialize(self) -> None:
        """Outputs at t0 for the current drawn at t0."""
        self._publish(self.inputs.item(self._current))

    def do_step(self, t: float, h: float) -> None:
        """Remove I h of charge (exact for the held current), then the outputs at t + h."""
        current = self.inputs.item(self._current)
        self.charge = max(self.charge - current * h, 0.0)
        self._publish(current)

    def open_circuit_voltage(self, soc: float) -> float:
        """OCV (V) at a state of charge, linear between the table points."""
        return interpolate(soc, *self._table)

    def _publish(self, current: float) -> None:
        soc = self.charge / self._capacity
        voltage = self.open_circuit_voltage(soc) - self._resistance * current  # V = OCV - R I
        self.tripped = self.tripped or voltage < self._cutoff or self.charge <= 0.0
        out = self.outputs
        out[self._soc], out[self._voltage], out[self._depleted] = soc, voltage, float(self.tripped)


def interpolate(x: float, points: Sequence[float], values: Sequence[float]) -> float:
    """np.interp at one point, on Python floats: linear between the points (rising), the end
    values beyond them."""
    if x <= points[0]:
        return values[0]
    if x >= points[-1]:
        return values[-1]
    k = bisect_right(points, x) - 1
    slope = (values[k + 1] - values[k]) / (points[k + 1] - points[k])
    return slope * (x - points[k]) + values[k]


def table_problem(soc: Sequence[float], volts: Sequence[float]) -> tuple[str, str] | None:
    """What is wrong with an OCV table, as (parameter, message); None for a table that spans
    soc 0..1 with soc rising and a voltage per point that does not fall."""
    points, values = np.asarray(soc, dtype=float), np.asarray(volts, dtype=float)
    if len(points) < 2 or points[0] != 0.0 or points[-1] != 1.0 or np.any(np.diff(points) <= 0.0):
        return "ocv_soc", "expected states of charge rising strictly from 0 to 1"
    if len(values) != len(points):
        return "ocv_voltage", f"expected one voltage per ocv_soc point ({len(points)})"
    if np.any(np.diff(values) < 0.0):
        return "ocv_voltage", "expected voltages that do not fall as the charge rises"
    return None
