"""The 1S LiPo cell: charge balance, open-circuit voltage table, internal resistance.

    charge        q' = -I                      (exact over a step: the current is held)
    state         soc = q / Q
    terminal      V = OCV(soc) - R_internal I  (OCV interpolated linearly in the table)

The terminal voltage feeds the current through within the instant (depends_on current). The
charge cannot go below empty: soc stops at 0. ``depleted`` latches to 1 the first time the
loaded terminal voltage falls below the cut-off or the charge runs out, as a low-voltage cut-off
would; it also depends on the current within the instant, since it watches the loaded voltage.
The step is one compiled law (``cell_law``), which the master may fuse with the others.
"""
from __future__ import annotations

import functools
from typing import Any, Mapping, Sequence

import casadi as ca
import numpy as np

from components.base import Component, Input, Output, Parameter, StateOutput
from components.codegen import ComponentStep
from components.law import Law
from components.layout import Layout, pack, size, split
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
        """Check the table, start from the initial charge, bind the compiled law."""
        self.check_parameters(self.parameters_view, self.parameter_places())
        self._state = np.array([self.initial_soc * self.capacity, 0.0])  # charge, tripped
        self._h = np.zeros(1)
        self._constants = pack(cell_constants(len(self.ocv_soc)), {
            "capacity": self.capacity, "resistance": self.internal_resistance,
            "cutoff": self.cutoff_voltage, "soc_table": self.ocv_soc,
            "voltage_table": self.ocv_voltage})
        self._step = ComponentStep(cell_law(len(self.ocv_soc)), self._state, self._h,
                                   self._constants)

    def initialize(self) -> None:
        """Outputs at t0 for the current drawn at t0 (a step of no time)."""
        self._h[0] = 0.0
        self._step(self.inputs, self.outputs)

    def do_step(self, t: float, h: float) -> None:
        """Remove I h of charge (exact for the held current), then the outputs at t + h."""
        self._h[0] = h
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The compiled law over h is the whole step."""
        self._h[0] = h
        return Law(self._step)

    def open_circuit_voltage(self, soc: float) -> float:
        """OCV (V) at a state of charge, linear between the table points."""
        return float(_ocv(soc, self.ocv_soc, self.ocv_voltage))


@functools.lru_cache(maxsize=None)
def cell_law(points: int) -> ca.Function:
    """The cell over h for an OCV table of ``points`` points:
    ((q, tripped), I, h, (Q, R, V_cutoff, soc table, voltage table)) -> (state, (V, soc, depleted)).

    q+ = max(q - I h, 0), soc = q+ / Q, V = OCV(soc) - R I; tripped latches once V < V_cutoff
    or q+ <= 0.
    """
    state, current, h = ca.SX.sym("state", 2), ca.SX.sym("current"), ca.SX.sym("h")
    constants = ca.SX.sym("c", size(cell_constants(points)))
    c = split(constants, cell_constants(points))
    charge = ca.fmax(state[0] - current * h, 0.0)
    soc = charge / c["capacity"]
    voltage = (_ocv(soc, ca.vertsplit(c["soc_table"]), ca.vertsplit(c["voltage_table"]))
               - c["resistance"] * current)
    tripped = ca.if_else(ca.logic_or(state[1] > 0.5, ca.logic_or(voltage < c["cutoff"],
                                                                 charge <= 0.0)), 1.0, 0.0)
    return ca.Function("cell_law", [state, current, h, constants],
                       [ca.vertcat(charge, tripped), ca.vertcat(voltage, soc, tripped)])


def cell_constants(points: int) -> Layout:
    """The cell law's constants: Q (C), R (ohm), V_cutoff (V) and the OCV table's soc and
    voltage points."""
    return (("capacity", 1), ("resistance", 1), ("cutoff", 1), ("soc_table", points),
            ("voltage_table", points))


def _ocv(soc: Any, points: Sequence[Any], values: Sequence[Any]) -> Any:
    """OCV at soc, linear between the table points (rising), the end values beyond them: on
    floats and on CasADi symbols alike (sequences of either)."""
    count = len(points)
    voltage = values[count - 1]
    for k in range(count - 2, -1, -1):
        slope = (values[k + 1] - values[k]) / (points[k + 1] - points[k])
        voltage = ca.if_else(soc < points[k + 1], slope * (soc - points[k]) + values[k],
                             voltage)
    return ca.if_else(soc <= points[0], values[0], voltage)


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
