"""Module drives: lift and torque (Mixer) or frequencies (FrequencyDrive) to module throttles.

f = A^-1 [u1, u2, u3] with A the allocation matrix of docs/robot.md section 2 (derived from the
module positions in components/allocation.py), saturated into the frequency range keeping roll and
pitch before total lift, then the throttle from the inverse of the throttle map, scaled by
V_ref / V with the measured supply voltage V (battery compensation, as flight controllers do:
the drive's steady state goes with the duty times the voltage, d V, and the map was measured
at V_ref, so the scaled duty asks the module for the same frequency on a full or a sagging
cell). Both outputs follow the inputs within the instant.

The scaling is exact only where the map was measured: the drive's supply droop, R_s d^2, does
not scale with the voltage, so on a full 4.2 V cell it asks for 19.0 Hz where it meant the
17.3 Hz of hover, 9.6 % more lift than commanded (docs/robot.md section 10.1). With
``duty_model: motor_fit`` the Mixer takes its duty from the card's motor fit inverted at the
measured voltage instead, as FrequencyDrive does (``motor_fit_duty``); the default,
``throttle_map``, keeps docs/robot.md section 4's inverse of the throttle map. The whole map
runs as one compiled C call (``components.codegen``) on the component's arrays: inputs
[u1, u2, u3] and the measured voltage V, outputs the frequency commands then the throttles, as
declared.

FrequencyDrive is the last stage alone, for the modes that command the module frequencies
directly (docs/robot.md section 4, ground mode: f_left = o_d + o_psi; bench sweeps): each command
clipped to [0, max_frequency], then the duty that gives that steady frequency at the measured
voltage on the card's motor fit (``motor_fit_duty``; at V_ref it is the throttle map within the
fit's 0.075 Hz rms). It runs open loop, with no frequency feedback, so it cannot lean on a
loop the way the Mixer does: the Mixer's V_ref / V scaling, the flight-controller convention,
leaves 9.5 Hz for 8.64 Hz on a 4 V cell (the drive's supply droop, R_s d^2, does not scale
with the voltage), the inverted fit 8.64 Hz. A command of 0 Hz gives throttle 0 (the module
off).
"""
from __future__ import annotations

import functools
from typing import Any, Callable, Mapping

import casadi as ca
import numpy as np

from components import ranges
from components.models.allocation import allocation_matrix, saturated, throttle_of
from components.base import Component, Input, Output, Parameter, model_of
from components.codegen import ComponentStep, law_feedthrough
from components.law import Law
from components.layout import Layout, pack, size, split
from components.documents.errors import Location
from components.card.robot import (ARM_ANGLE, ARM_LENGTH, LIFT_PER_HZ, MAX_FREQUENCY, MIN_FREQUENCY,
                              MODULE_COUNT, MOTOR_FIT, REFERENCE_VOLTAGE, THROTTLE_MAP)

MIN_SUPPLY_VOLTAGE = 0.1  # V, floor of the measured voltage in the compensation (no division by 0)
DUTY_MODELS = ("throttle_map", "motor_fit")  # the Mixer's duty_model, by its flag in the map
MIXER_CONSTANTS: Layout = (("inverse", 9), ("min_frequency", 1), ("max_frequency", 1),
                           ("throttle_map", 3), ("reference_voltage", 1), ("duty_model", 1),
                           ("motor_fit", 4))  # A^-1 column-major; the model's index in DUTY_MODELS


@functools.lru_cache(maxsize=1)
def mixer_map() -> ca.Function:
    """(no state, [u1, u2, u3, V], constants) -> (no state, [f, throttle]); the constants: A^-1
    column-major, the frequency range, the throttle map, V_ref, the duty model (0 the scaled
    throttle map, 1 the motor fit) and the motor fit (b, c0, c1, s)."""
    state, inputs = ca.SX.sym("state", 0), ca.SX.sym("u", 4)
    constants = ca.SX.sym("c", size(MIXER_CONSTANTS))
    c = split(constants, MIXER_CONSTANTS)
    wrench, voltage = inputs[:3], inputs[3]
    inverse, low, high = ca.reshape(c["inverse"], 3, 3), c["min_frequency"], c["max_frequency"]
    reference_voltage, fit = c["reference_voltage"], c["motor_fit"]
    frequency = saturated(inverse @ wrench, low, high)  # f = A^-1 u, saturated
    supply = ca.fmax(voltage, MIN_SUPPLY_VOLTAGE)
    compensation = reference_voltage / supply  # d V = d_ref V_ref
    scaled = ca.fmin(ca.fmax(throttle_of(frequency, c["throttle_map"]) * compensation, 0), 1)
    fitted = motor_fit_duty(frequency, supply / reference_voltage, fit)
    throttle = ca.if_else(c["duty_model"] > 0.5, fitted, scaled)
    return ca.Function("mixer_map", [state, inputs, constants],
                       [state, ca.vertcat(frequency, throttle)])


def motor_fit_duty(frequency: ca.SX, voltage_ratio: ca.SX, fit: ca.SX) -> ca.SX:
    """Duty d giving the steady frequency f at v = V / V_ref on the card's motor fit, in [0, 1].

    f = (d v - c0 (1 + s d^2)) / (b + c1 (1 + s d^2)) solved for d: with g = c0 + c1 f,
    g s d^2 - v d + (b f + g) = 0, its smaller root (the rising branch); full duty where f is
    beyond the branch's peak at this voltage, 0 for f <= 0 (the module off). ``fit``: b, c0,
    c1, s.
    """
    b, c0, c1, s = fit[0], fit[1], fit[2], fit[3]
    g = c0 + c1 * frequency
    discriminant = voltage_ratio ** 2 - 4.0 * g * s * (b * frequency + g)
    duty = (voltage_ratio - ca.sqrt(ca.fmax(discriminant, 0.0))) / (2.0 * g * s)
    duty = ca.if_else(discriminant > 0.0, duty, 1.0)
    return ca.fmin(ca.fmax(ca.if_else(frequency > 0.0, duty, 0.0), 0.0), 1.0)


@functools.lru_cache(maxsize=1)
def drive_map() -> ca.Function:
    """(no state, [f_cmd, V], constants) -> (no state, [f, throttle]); the constants: the
    highest frequency, V_ref, the motor fit (b, c0, c1, s)."""
    state, inputs, c = ca.SX.sym("state", 0), ca.SX.sym("u", MODULE_COUNT + 1), ca.SX.sym("c", 6)
    commands, voltage = inputs[:MODULE_COUNT], inputs[MODULE_COUNT]
    frequency = ca.fmin(ca.fmax(commands, 0), c[0])
    ratio = ca.fmax(voltage, MIN_SUPPLY_VOLTAGE) / c[1]  # v = V / V_ref
    return ca.Function("drive_map", [state, inputs, c],
                       [state, ca.vertcat(frequency, motor_fit_duty(frequency, ratio, c[2:]))])

class _DriveMap(Component, register=False):
    """A drive whose outputs are one compiled map of its inputs (``self._map``), no state;
    their direct feedthrough is that map's Jacobian sparsity."""

    _map: ComponentStep
    law: Callable[[], ca.Function]  # the subclass's map, as a staticmethod building it once

    def feedthrough(self) -> dict[str, tuple[str, ...]]:
        """Each output's inputs, from the map's sparsity."""
        return law_feedthrough(self.law(), type(self))

    def initialize(self) -> None:
        """Commands for the inputs at t0."""
        self._map(self.inputs, self.outputs)

    def do_step(self, t: float, h: float) -> None:
        """Commands for the inputs at t + h (direct feedthrough)."""
        self._map(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The compiled map is the whole step."""
        return Law(self._map)


class Mixer(_DriveMap):
    """Allocation of [u1, u2, u3] to the back, left and right modules, with saturation."""

    law = staticmethod(mixer_map)

    model_lift_per_hz = Parameter(LIFT_PER_HZ, description=model_of("lift_per_hz", "k_F"))
    model_arm_length = Parameter(ARM_LENGTH, description=model_of("arm_length"))
    model_arm_angle = Parameter(ARM_ANGLE, description=model_of("arm_angle"))
    throttle_map = Parameter(THROTTLE_MAP)
    min_frequency = Parameter(MIN_FREQUENCY)
    max_frequency = Parameter(MAX_FREQUENCY, description="highest frequency command")
    reference_voltage = Parameter(REFERENCE_VOLTAGE)
    duty_model = Parameter("throttle_map", "", "duty of a frequency: 'throttle_map' (the map "
                           "scaled by V_ref / V, docs/robot.md section 4) or 'motor_fit' (the "
                           "card's motor fit inverted at the measured voltage)",
                           valid=ranges.one_of(*DUTY_MODELS))
    motor_fit = Parameter(MOTOR_FIT, description="the motor fit of duty_model 'motor_fit'")

    thrust = Input(0.0, "N", "u1: total lift along Z_B")
    torque = Input((0.0, 0.0), "N.m", "u2 about X_B, u3 about Y_B")
    voltage = Input(REFERENCE_VOLTAGE, "V", "measured supply voltage (unwired: the reference)",
                    valid=ranges.at_least(0.0, "a supply voltage"))

    frequency_command = Output((0.0,) * MODULE_COUNT, "Hz", "module frequencies after saturation")
    throttle = Output((0.0,) * MODULE_COUNT, "1", "module throttles from the inverse map")

    @classmethod
    def check_parameters(cls, parameters: Mapping[str, Any],
                         where: Mapping[str, Location]) -> None:
        """Refuse a frequency band that is empty."""
        if not parameters["min_frequency"] < parameters["max_frequency"]:
            raise where["max_frequency"].error(
                f"expected a frequency above min_frequency ({parameters['min_frequency']:g} Hz)")

    def setup(self, t0: float) -> None:
        """Check the band, invert the allocation matrix once."""
        self.check_parameters(self.parameters_view, self.parameter_places())
        matrix = allocation_matrix(self.model_lift_per_hz, self.model_arm_length,
                                   self.model_arm_angle)
        self.inverse = np.linalg.inv(matrix)
        constants = pack(MIXER_CONSTANTS, {
            "inverse": self.inverse.ravel(order="F"), "min_frequency": self.min_frequency,
            "max_frequency": self.max_frequency, "throttle_map": self.throttle_map,
            "reference_voltage": self.reference_voltage,
            "duty_model": DUTY_MODELS.index(self.duty_model), "motor_fit": self.motor_fit})
        self._map = ComponentStep(self.law(), np.zeros(0), constants)


class FrequencyDrive(_DriveMap):
    """Module frequency commands to throttles: the card's motor fit inverted at the voltage."""

    law = staticmethod(drive_map)

    max_frequency = Parameter(MAX_FREQUENCY, description="highest frequency command")
    reference_voltage = Parameter(REFERENCE_VOLTAGE, description="V_ref of the motor fit")
    motor_fit = Parameter(MOTOR_FIT)

    frequency_command = Input((0.0,) * MODULE_COUNT, "Hz",
                              "commanded frequency of the back, left, right module")
    voltage = Input(REFERENCE_VOLTAGE, "V", "measured supply voltage (unwired: the reference)",
                    valid=ranges.at_least(0.0, "a supply voltage"))

    frequency = Output((0.0,) * MODULE_COUNT, "Hz", "commands clipped to [0, max_frequency]")
    throttle = Output((0.0,) * MODULE_COUNT, "1", "module throttles (0 for a 0 Hz command)")

    def setup(self, t0: float) -> None:
        """Bind the compiled map to the arrays."""
        constants = np.array([self.max_frequency, self.reference_voltage, *self.motor_fit])
        self._map = ComponentStep(self.law(), np.zeros(0), constants)
