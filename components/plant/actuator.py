"""The three flapping-wing modules: PWM-driven coreless DC motors turning double crank-rockers.

One module, crank speed w, crank angle phi, duty d = throttle, supply voltage V (the robot
card's motor section derives every constant and documents the fit to the throttle map):

    winding current  i = max(0, (d V - G k_e w) / (R + R_s d^2))     averaged PWM drive
    crank            J w' = G k_t i - c_a w - (tau_c + |tau_load|)    while turning, k_t = k_e
    cell current     I = d i                                          power balance of the switch
    lift             L = c_L k_F f                                     cycle mean, along Z_B

Each module has its own lift factor c_L and motor-constant factor (k_e = k_t times it), both 1
on the ideal robot: a hand-built robot's modules differ (components.card.build).

The drive conducts one way only (a low-side switch with a freewheel diode), so the current is
never negative: when the back-EMF exceeds d V the motor coasts. Dry friction tau_c and the
external load torque hold a stopped crank until the drive torque exceeds them: a module stalls
under a large load and makes no lift then. R_s d^2: the supply path ahead of the drive's bulk
capacitor carries the mean cell current d i, so the drive sees V - R_s d i.

With the inputs held over a step the motion is piecewise linear and first order in w: it is
solved exactly, the two events (the current cutting off, the crank stopping) located
analytically. The result does not depend on the step, so no internal sub-step is needed and a
long step costs what a short one does. The solution is written once in CasADi (``Drive.advance``)
and the three modules step in one compiled C call (``components.codegen``) on the component's
own input and output arrays.

Outputs describe the end of the step and depend on the state only: the currents use the throttle
and voltage held over the step. (A real winding current follows the duty within L/R, tens of us;
reporting it one communication step late keeps the actuator and the battery, whose voltage
feeds through from the current, free of an algebraic loop.)
"""
from __future__ import annotations

import functools
import math
from dataclasses import astuple, dataclass, replace
from typing import Any, Mapping

import casadi as ca
import numpy as np

from components import ranges
from components.base import INPUT, Component, Input, Parameter, StateOutput
from components.card.robot import (AERO_VIBRATION_PER_HZ2, AERO_VIBRATION_PHASE, AVIONICS_CURRENT,
                              CRANK_FRICTION_TORQUE, DRIVE_SUPPLY_RESISTANCE, GEAR_RATIO,
                              INERTIAL_VIBRATION_PER_HZ2, INERTIAL_VIBRATION_PHASE, LIFT_PER_HZ,
                              MODULE_COUNT, MODULE_LIFT_FACTOR, MOTOR_BACK_EMF_CONSTANT,
                              MOTOR_CONSTANT_FACTOR, MOTOR_WINDING_RESISTANCE,
                              REFERENCE_VOLTAGE, REFLECTED_WING_INERTIA, ROTOR_INERTIA,
                              WING_AERO_DAMPING)
from components.codegen import ComponentStep
from components.law import Law
from components.layout import Layout, pack, port_layout, size, split

TWO_PI = 2.0 * math.pi
_ZEROS = (0.0,) * MODULE_COUNT
STATE: Layout = (("speed", MODULE_COUNT), ("angle", MODULE_COUNT))  # crank speeds and angles
CONSTANTS: Layout = (("drive", 6), ("lift_per_hz", 1), ("lift_factor", MODULE_COUNT),
                     ("motor_constant_factor", MODULE_COUNT), ("avionics_current", 1),
                     ("inertial_vibration", 1), ("inertial_vibration_phase", 1),
                     ("aero_vibration", 1), ("aero_vibration_phase", 1))


@dataclass(frozen=True)
class Drive:
    """One module's drive with every constant referred to the crank."""

    torque_per_amp: float  # N.m/A, G k_t; equals the back-EMF per crank speed G k_e in V.s/rad
    winding_resistance: float  # Ohm, R
    supply_resistance: float  # Ohm, R_s
    friction_torque: float  # N.m, tau_c
    aero_damping: float  # N.m.s/rad, c_a
    inertia: float  # kg.m2, J

    def current(self, speed: Any, duty: Any, voltage: Any) -> Any:
        """Winding current (A) of the averaged one-way PWM drive (floats or CasADi symbols)."""
        resistance = self.winding_resistance + self.supply_resistance * duty * duty
        return ca.fmax(0.0, (duty * voltage - self.torque_per_amp * speed) / resistance)

    def advance(self, speed: ca.SX, duty: ca.SX, voltage: ca.SX, load: ca.SX, dt: ca.SX
                ) -> tuple[ca.SX, ca.SX]:
        """Crank speed (rad/s) after dt with the inputs held, and the angle (rad) turned.

        At most two segments: the first driving, or coasting down to the speed where the current
        sets in; the second driving from there. A driving segment whose steady speed is negative
        ends where the crank stops: dry friction holds it then.
        """
        resisting = self.friction_torque + ca.fabs(load)
        free_speed = duty * voltage / self.torque_per_amp  # the current cuts off above it
        driving_rate, driving_target = self._driving(duty, voltage, resisting)
        coasting_rate, coasting_target = self._coasting(resisting)
        driving = speed < free_speed
        onset = ca.fmax(free_speed, 0.0)  # where a coasting segment ends
        first = _segment(speed, ca.if_else(driving, driving_rate, coasting_rate),
                         ca.if_else(driving, driving_target, coasting_target),
                         ca.if_else(driving, 0.0, onset),
                         ca.logic_or(ca.logic_not(driving), driving_target < 0.0), dt)
        stopped = ca.logic_and(first["reached"], ca.if_else(driving, 1, onset == 0.0))
        driven = ca.logic_and(first["reached"], ca.logic_not(stopped))  # the current sets in
        second = _segment(onset, driving_rate, driving_target, 0.0, driving_target < 0.0,
                          first["rest"])
        end = ca.if_else(driven, ca.if_else(second["reached"], 0.0, ca.fmax(second["speed"], 0.0)),
                         ca.fmax(first["speed"], 0.0))
        return (ca.if_else(stopped, 0.0, end),
                ca.if_else(driven, first["angle"] + second["angle"], first["angle"]))

    def _driving(self, duty: Any, voltage: Any, resisting: Any) -> tuple[Any, Any]:
        """Rate (1/s) and steady speed (rad/s) of J w' = G k_t i - c_a w - resisting."""
        resistance = self.winding_resistance + self.supply_resistance * duty * duty
        damping = self.torque_per_amp ** 2 / resistance + self.aero_damping
        drive_torque = self.torque_per_amp * duty * voltage / resistance
        return damping / self.inertia, (drive_torque - resisting) / damping

    def _coasting(self, resisting: Any) -> tuple[Any, Any]:
        """Rate and (negative) asymptote of J w' = -c_a w - resisting with no current."""
        return self.aero_damping / self.inertia, -resisting / self.aero_damping


def _segment(speed: ca.SX, rate: ca.SX, target: ca.SX, boundary: ca.SX, bounded: ca.SX,
             dt: ca.SX) -> dict[str, ca.SX]:
    """w' = -rate (w - target) from ``speed`` for dt, or until w reaches ``boundary`` (> target)
    when ``bounded``: the speed and angle at its end, the time left, 1 if the boundary ended it."""
    reach = ca.log((speed - target) / (boundary - target)) / rate  # time to the boundary
    step = ca.if_else(bounded, ca.fmin(dt, reach), dt)
    decay = ca.exp(-rate * step)
    return {"speed": target + (speed - target) * decay,
            "angle": target * step + (speed - target) * (1.0 - decay) / rate,
            "rest": dt - step, "reached": ca.logic_and(bounded, dt - step > 0.0)}


def _wrapped(angle: ca.SX) -> ca.SX:
    """angle modulo 2 pi in [0, 2 pi) (as Python's % on floats)."""
    remainder = ca.fmod(angle, TWO_PI)
    return ca.if_else(remainder < 0.0, remainder + TWO_PI, remainder)


def _outputs(drive: Drive, state: dict, duty: ca.SX, voltage: ca.SX, c: dict) -> ca.SX:
    """The outputs of the crank states for the duties and voltage held, in declared order."""
    speed, angle = state["speed"], state["angle"]
    frequency = speed / TWO_PI
    first = c["inertial_vibration"] * (frequency * frequency)  # amplitudes ~ f^2
    second = c["aero_vibration"] * (frequency * frequency)
    cell = duty * drive.current(speed, duty, voltage)
    return ca.vertcat(frequency, c["lift_per_hz"] * c["lift_factor"] * frequency, cell,
                      ca.sum1(cell) + c["avionics_current"], angle,
                      first * ca.sin(angle + c["inertial_vibration_phase"]),
                      second * ca.sin(2.0 * angle + c["aero_vibration_phase"]), first, second)


@functools.lru_cache(maxsize=1)
def actuator_step() -> ca.Function:
    """(crank states, inputs, h, constants) -> (crank states, outputs) of the three modules."""
    args = [ca.SX.sym("state", size(STATE)), ca.SX.sym("u", size(INPUTS)), ca.SX.sym("h"),
            ca.SX.sym("c", size(CONSTANTS))]
    state, inputs, h, constants = args
    s, u, c = split(state, STATE), split(inputs, INPUTS), split(constants, CONSTANTS)
    drive = module_drives(c)
    duty, voltage = ca.fmin(ca.fmax(u["throttle"], 0.0), 1.0), u["voltage"]
    speeds, angles = [], []
    for k in range(MODULE_COUNT):
        module = replace(drive, torque_per_amp=drive.torque_per_amp[k])
        speed, turned = module.advance(s["speed"][k], duty[k], voltage, u["load_torque"][k], h)
        speeds.append(speed)
        angles.append(_wrapped(s["angle"][k] + turned))
    after = {"speed": ca.vertcat(*speeds), "angle": ca.vertcat(*angles)}
    return ca.Function("actuator_step", args, [ca.vertcat(after["speed"], after["angle"]),
                                               _outputs(drive, after, duty, voltage, c)])


@functools.lru_cache(maxsize=1)
def actuator_outputs() -> ca.Function:
    """(crank states, constants) -> outputs with the drives off (at initialisation)."""
    state, constants = ca.SX.sym("state", size(STATE)), ca.SX.sym("c", size(CONSTANTS))
    c = split(constants, CONSTANTS)
    return ca.Function("actuator_outputs", [state, constants], [_outputs(
        module_drives(c), split(state, STATE), ca.DM.zeros(MODULE_COUNT), REFERENCE_VOLTAGE, c)])


def module_drives(c: dict) -> Drive:
    """The three modules' drives in one: the torque per amp a vector, each module's own (the
    card's times its motor-constant factor); the other constants shared."""
    drive = Drive(*ca.vertsplit(c["drive"]))
    return replace(drive, torque_per_amp=drive.torque_per_amp * c["motor_constant_factor"])


class FlappingActuator(Component):
    """Back (f1), left (f2) and right (f3) flapping-wing modules: DC motor, gears, wings."""

    gear_ratio = Parameter(GEAR_RATIO, physical=True)
    back_emf_constant = Parameter(MOTOR_BACK_EMF_CONSTANT, physical=True)
    winding_resistance = Parameter(MOTOR_WINDING_RESISTANCE, physical=True)
    supply_resistance = Parameter(DRIVE_SUPPLY_RESISTANCE, physical=True)
    friction_torque = Parameter(CRANK_FRICTION_TORQUE, physical=True)
    aero_damping = Parameter(WING_AERO_DAMPING, physical=True)
    rotor_inertia = Parameter(ROTOR_INERTIA, physical=True)
    wing_inertia = Parameter(REFLECTED_WING_INERTIA, physical=True)
    lift_per_hz = Parameter(LIFT_PER_HZ, physical=True)
    module_lift_factor = Parameter(MODULE_LIFT_FACTOR, physical=True)
    motor_constant_factor = Parameter(MOTOR_CONSTANT_FACTOR, physical=True)
    avionics_current = Parameter(AVIONICS_CURRENT, physical=True)
    inertial_vibration = Parameter(INERTIAL_VIBRATION_PER_HZ2, physical=True)
    inertial_vibration_phase = Parameter(INERTIAL_VIBRATION_PHASE, physical=True)
    aero_vibration = Parameter(AERO_VIBRATION_PER_HZ2, physical=True)
    aero_vibration_phase = Parameter(AERO_VIBRATION_PHASE, physical=True)
    initial_frequency = Parameter(_ZEROS, "Hz", "flapping frequencies at t0",
                                  valid=ranges.at_least(0.0, "the drive turns one way"))
    initial_crank_angle = Parameter(_ZEROS, "rad", "crank angles at t0", valid=ranges.ANGLE)

    throttle = Input(_ZEROS, "1", "PWM duty of each module (a connected one is clipped to "
                     "[0, 1])", valid=ranges.between(0.0, 1.0, "a PWM duty"))
    voltage = Input(REFERENCE_VOLTAGE, "V", "supply (cell terminal) voltage",
                    valid=ranges.at_least(0.0, "a supply voltage"))
    load_torque = Input(_ZEROS, "N.m", "external load on each crank (e.g. a wing on the ground); "
                                       "its magnitude opposes the motion")

    frequency = StateOutput(_ZEROS, "Hz", "flapping frequency: crank speed / 2 pi")
    lift = StateOutput(_ZEROS, "N", "cycle-mean lift k_F f along Z_B")
    current = StateOutput(_ZEROS, "A", "cell-side current of each module")
    total_current = StateOutput(AVIONICS_CURRENT, "A", "modules plus avionics")
    crank_angle = StateOutput(_ZEROS, "rad", "crank angle in [0, 2 pi)")
    radial_vibration = StateOutput(_ZEROS, "N",
                                   "wing inertial reaction at f, radial along the arm (outward +)")
    lift_fluctuation = StateOutput(_ZEROS, "N", "aerodynamic lift swing at 2f along Z_B")
    vibration_amplitude = StateOutput(_ZEROS, "N", "radial (first-harmonic) vibration amplitude")
    fluctuation_amplitude = StateOutput(_ZEROS, "N", "lift fluctuation (second-harmonic) amplitude")

    def setup(self, t0: float) -> None:
        """Build the drive, start from the initial frequencies and crank angles."""
        self.drive = make_drive(self.parameters)
        self._state = pack(STATE, initial_state(self.parameters_view))
        self._h = np.zeros(1)
        self._constants = pack(CONSTANTS, constant_values(self.parameters_view, self.drive))
        self._step = ComponentStep(actuator_step(), self._state, self._h, self._constants)

    def initialize(self) -> None:
        """Outputs at t0 from the state (currents with the drives off)."""
        self.outputs[:] = np.asarray(actuator_outputs()(self._state, self._constants)).ravel()

    def do_step(self, t: float, h: float) -> None:
        """Advance every crank exactly over the step with the inputs held."""
        self._h[0] = h
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The compiled step over h is the whole step."""
        self._h[0] = h
        return Law(self._step)


def make_drive(parameters: Mapping[str, Any]) -> Drive:
    """The crank-referred drive of FlappingActuator parameters (each in its declared range);
    ValueError when rotor and wings have no inertia between them."""
    drive = crank_drive(parameters)
    if drive.inertia <= 0.0:
        raise ValueError("FlappingActuator: the crank inertia must be positive")
    return drive


def crank_drive(parameters: Mapping[str, Any]) -> Drive:
    """The crank-referred drive of FlappingActuator parameter values: floats, or CasADi symbols
    for a law compiled with the parameters as its arguments (unchecked)."""
    gear = parameters["gear_ratio"]
    inertia = gear ** 2 * parameters["rotor_inertia"] + parameters["wing_inertia"]
    return Drive(gear * parameters["back_emf_constant"], parameters["winding_resistance"],
                 parameters["supply_resistance"], parameters["friction_torque"],
                 parameters["aero_damping"], inertia)


def constant_values(parameters: Mapping[str, Any], drive: Drive) -> dict[str, Any]:
    """The values of ``CONSTANTS`` from FlappingActuator parameter values and their drive."""
    return {"drive": astuple(drive), "lift_per_hz": parameters["lift_per_hz"],
            "lift_factor": parameters["module_lift_factor"],
            "motor_constant_factor": parameters["motor_constant_factor"],
            "avionics_current": parameters["avionics_current"],
            "inertial_vibration": parameters["inertial_vibration"],
            "inertial_vibration_phase": parameters["inertial_vibration_phase"],
            "aero_vibration": parameters["aero_vibration"],
            "aero_vibration_phase": parameters["aero_vibration_phase"]}


def initial_state(parameters: Mapping[str, Any]) -> dict[str, Any]:
    """The crank speeds and angles (``STATE``) at t0 from the initial frequencies and angles."""
    return {"speed": [TWO_PI * f for f in parameters["initial_frequency"]],
            "angle": [_wrapped(a) for a in parameters["initial_crank_angle"]]}


INPUTS = port_layout(FlappingActuator, INPUT)  # the flat input array, as declared
