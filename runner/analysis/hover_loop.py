"""Verification of a flight controller: the sampled closed loop, linearised at hover.

(Issue "CasADi: ... controller verification".) One flight controller, the remote-control cascade
(PositionController -> AttitudeController) or the SE(3) law, flies the airframe at hover far
above the ground (the modules share the weight, no contact point touches)::

    airframe    x' = A x + B_l l           rigid_body.linearize at hover (the CasADi model)
    modules     tau f' = f_cmd - f ,  l = k_F f          spin-up lag (robot card)
    hold        x_p(k+1) = Phi x_p(k) + Gamma f_cmd(k)   exact zero-order hold over h (expm)
    controller  z(k+1) = A_z z + B_z y ,  v = C_z z + D_z y     v = [u1, u2, u3], y = outputs
    mixer       f_cmd = M v                the Mixer's allocation inverse, in frequency

A_z..D_z and M are central differences of the real components' step maps (no second copy of the
control laws): the components get the scenario's parameters and read the airframe's outputs
under the names of their inputs (sensors and estimator are left out: the controllers see the
true state); z is their memory, found without knowing their internals (``ComponentMemory``:
the floats a step changes and a later step reads; here the PID integrals, derivative filters
and previous samples). A sample's command is held over the next period (no computation
delay; the box adds one sample). The throttle map and its inverse cancel (the actuator is
calibrated to the map), so the loop closes in frequency; the module lag is the card's spin-up
time constant at hover. The controllers are linearised at the trim that holds the perturbed
plant at hover (their integrals, or the SE(3) law's steady position offset, carry a mass or
k_F error). Inputs from outside the controllers (a pilot's sticks, a climb-rate mode) keep
their start values; position setpoints and references sit at the hover point.

Modes. A state that never moves (an integral with k_i = 0, the quaternion's scalar part) is a
held constant, dropped. Yaw is not controlled and the horizontal position is free when a
scenario opens its loop: modes at z = 1 (|z - 1| < MARGINAL) whose participation lies on yaw
or horizontal position (>= UNCONTROLLED_SHARE) are reported, not counted in the spectral radius.

Margins, one axis at a time with the other loops closed: altitude, roll, pitch broken at the
plant input (u1, u2, u3 between controller and mixer); x, y at the horizontal measurements
(position and velocity of the axis, cut together): both laws read them through one error, so
the cut is the position law's output, the horizontal plant's input, and the loop is the trace
of the 2 x 2 loop matrix (rank one). L(z) = -(return / injection); the gain margin at the
phase crossovers, the phase margin at the gain crossovers.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Mapping, NamedTuple

import casadi as ca
import numpy as np

from components.layout import pack, size
from components.models import rigid_body as model
from components.models.allocation import lift_torque_matrix
from components.card import robot
from components.plant.airframe import Airframe
from components.base import INPUT, OUTPUT, Component, layout
from components.control.mixer import Mixer
from components.registry import component_type
from runner.master import MasterOptions, Simulation, System
from runner.analysis.linear import (ComponentMemory, PointResult, SampledLoop, Verification,
                                     central_differences, margins, modes, moving_states,
                                     zero_order_hold)

HOVER_HEIGHT = 10.0  # m, hover altitude of the linearisation: every contact point far above z = 0
# The parameter box (the issue): mass +-10 %, inertia +-30 %, k_F +-10 %, one extra sample.
MASS_SPREAD, INERTIA_SPREAD, LIFT_SPREAD, EXTRA_DELAY = 0.10, 0.30, 0.10, 1
DIFFERENCE_STEP = 1.0e-6  # central-difference step in SI units (the maps are linear near hover)
MARGINAL = 1.0e-6  # |z - 1| of a pure integrator (a time constant above 10^4 s)
UNCONTROLLED_SHARE = 0.9  # participation on yaw / horizontal position making a mode uncontrolled
# rigid-body states by name; at hover q = (1, roll/2, pitch/2, yaw/2) to first order
STATE_NAMES = ("position x", "position y", "position z", "velocity x", "velocity y",
               "velocity z", "quaternion w", "roll (q_x)", "pitch (q_y)", "yaw (q_z)",
               "roll rate p", "pitch rate q", "yaw rate r")
UNCONTROLLED_STATES = ("yaw (q_z)", "yaw rate r", "position x", "position y")
TRIM_ITERATIONS, TRIM_TOLERANCE = 8, 1.0e-10  # Gauss-Newton on the hover trim
EXCITATION, EXCITATION_SPREAD, EXCITATION_SAMPLES = 1.0e-3, 5, 3  # finds the memory (SI units)
HOVER_REFERENCES = {"position_setpoint": "position", "position_reference": "position"}
MODULES = ("back", "left", "right")


_ENDS = tuple(itertools.accumulate(n for _, n in model.OUTPUTS))
OUTPUT_SLICES = {name: slice(end - n, end) for (name, n), end in zip(model.OUTPUTS, _ENDS)}
OUTPUT_SIZE = size(model.OUTPUTS)


@dataclass(frozen=True)
class Wire:
    """A connection between two controllers: source.output -> target.input (elements 0-based)."""

    source: str
    output: str
    target: str
    input: str
    source_element: int | None = None
    target_element: int | None = None


@dataclass(frozen=True)
class ControlSetup:
    """One flight controller as wired, with the plant it flies; controllers in step order, the
    last one feeding the mixer (thrust, torque)."""

    name: str
    controllers: tuple[tuple[str, str, Mapping[str, Any]], ...]  # instance, type, parameters
    wires: tuple[Wire, ...] = ()
    airframe: Mapping[str, Any] = field(default_factory=dict)
    mixer: Mapping[str, Any] = field(default_factory=dict)
    lift_per_hz: float = robot.LIFT_PER_HZ  # N/Hz, the modules' k_F
    spin_up_time: float = robot.SPIN_UP_TIME_CONSTANT  # s, module lag at hover
    period: float = 1.0 / robot.CONTROL_RATE  # s


CASCADE_WIRES = tuple(Wire("position", name, "attitude", name)
                      for name in ("roll_setpoint", "pitch_setpoint", "thrust_command"))


def default_setups() -> list[ControlSetup]:
    """The cascade and the SE(3) law with the robot card's gains."""
    return [ControlSetup("cascade", (("position", "PositionController", {}),
                                     ("attitude", "AttitudeController", {})), CASCADE_WIRES),
            ControlSetup("se3", (("se3", "Se3Controller", {}),))]


@dataclass(frozen=True)
class BoxPoint:
    """A point of the parameter box: plant scales against the controller's model, delay."""

    mass: float = 1.0
    inertia: float = 1.0
    lift_per_hz: float = 1.0
    delay: int = 0  # extra samples between the mixer and the modules

    def describe(self) -> str:
        """E.g. 'mass +10 %, inertia -30 %, k_F -10 %, delay +1'; 'nominal' at the centre."""
        parts = [f"{name} {100.0 * (scale - 1.0):+.0f} %" for name, scale in
                 (("mass", self.mass), ("inertia", self.inertia), ("k_F", self.lift_per_hz))
                 if scale != 1.0] + ([f"delay +{self.delay}"] if self.delay else [])
        return ", ".join(parts) or "nominal"


def box_points() -> list[BoxPoint]:
    """The nominal point, then the 16 vertices of the box."""
    spreads = (MASS_SPREAD, INERTIA_SPREAD, LIFT_SPREAD)
    vertices = [BoxPoint(*(1.0 + s * d for s, d in zip(spreads, signs)), delay)
                for delay in (0, EXTRA_DELAY) for signs in itertools.product((-1, 1), repeat=3)]
    return [BoxPoint()] + vertices


# ----- plant ---------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _output_jacobian() -> ca.Function:
    """dy/dx of the airframe's outputs (rigid_body.output_map)."""
    x, u, p = (ca.SX.sym(n, size(lay)) for n, lay in
               (("x", model.STATE), ("u", model.INPUTS), ("p", model.PARAMETERS)))
    outputs = model.output_map()(x, u, p)
    return ca.Function("dy_dx", [x, u, p], [ca.densify(ca.jacobian(outputs, x))])


def hover_lifts(module_points: np.ndarray, weight: float) -> np.ndarray:
    """Module lifts (N) with total lift = weight and no roll or pitch torque (the allocation's
    r x F at the airframe's module points)."""
    return np.linalg.solve(lift_torque_matrix(np.reshape(module_points, (3, 3))),
                           [weight, 0.0, 0.0])


@dataclass(frozen=True)
class HoverPlant:
    """Airframe and module lags at hover, held over the period: x_p+ = Phi x_p + Gamma f_cmd."""

    phi: np.ndarray
    gamma: np.ndarray
    output: np.ndarray  # dy/dx_p of every airframe output
    output0: np.ndarray  # the outputs at hover
    frequencies: np.ndarray  # Hz, module frequencies that hold the hover
    labels: tuple[str, ...]


def hover_plant(setup: ControlSetup, point: BoxPoint) -> HoverPlant:
    """The plant of ``setup`` scaled by ``point``, linearised at hover and discretised."""
    frame = Airframe("airframe", dict(setup.airframe))
    prm = frame.model_parameters()
    prm["mass"] = frame.mass * point.mass
    prm["inertia"] = tuple(point.inertia * v for v in frame.inertia)
    p = pack(model.PARAMETERS, prm)
    lift_per_hz, tau = setup.lift_per_hz * point.lift_per_hz, setup.spin_up_time
    lifts = hover_lifts(prm["module_points"], prm["mass"] * frame.gravity)
    x0 = model.rigid_state([0.0, 0.0, HOVER_HEIGHT], np.zeros(3), [1.0, 0.0, 0.0, 0.0],
                           np.zeros(3))
    u0 = np.zeros(size(model.INPUTS))
    u0[:3] = lifts
    a_full, b_full = model.linearize(x0, u0, p)
    rigid = slice(0, model.RIGID_STATES)  # in the air the friction bristles act on nothing
    a_body, b_body = a_full[rigid, rigid], b_full[rigid]
    n, lag = a_body.shape[0], np.eye(3) / tau  # tau f' = f_cmd - f, lift = k_F f
    a = np.block([[a_body, b_body[:, :3] * lift_per_hz], [np.zeros((3, n)), -lag]])
    phi, gamma = zero_order_hold(a, np.vstack([np.zeros((n, 3)), lag]), setup.period)
    labels = list(STATE_NAMES) + [f"frequency {m}" for m in MODULES]
    for k in range(point.delay):  # a shift register of held commands ahead of the modules
        states = phi.shape[0]
        phi = np.block([[phi, gamma], [np.zeros((3, states + 3))]])
        gamma = np.vstack([np.zeros((states, 3)), np.eye(3)])
        labels += [f"delayed command {k + 1} {m}" for m in MODULES]
    jacobian = np.array(_output_jacobian()(x0, u0, p))[:, rigid]
    output = np.hstack([jacobian, np.zeros((OUTPUT_SIZE, phi.shape[0] - n))])
    output0 = np.asarray(model.output_map()(x0, u0, p)).ravel()
    return HoverPlant(phi, gamma, output, output0, lifts / lift_per_hz, tuple(labels))


# ----- controller and mixer as sampled maps ----------------------------------------------------
class TrimError(ValueError):
    """The controllers cannot hold the plant at hover (an unwired lift, a saturated command)."""


class MixerMap:
    """The Mixer component as the map v = [u1, u2, u3] -> module frequency commands."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.mixer = Mixer("mixer", dict(params))
        self.mixer.setup(0.0)
        self._out = self.mixer.index("frequency_command")
        self._thrust, self._torque = self.mixer.index("thrust"), self.mixer.index("torque")

    def __call__(self, command: np.ndarray) -> np.ndarray:
        """Frequency commands (Hz) for [u1, u2, u3]."""
        self.mixer.inputs[self._thrust] = command[0]  # the voltage stays at the reference
        self.mixer.inputs[self._torque] = command[1:]
        self.mixer.do_step(0.0, 0.0)
        return self.mixer.outputs[self._out].copy()

    def matrix(self, command: np.ndarray) -> np.ndarray:
        """M = df_cmd/dv at ``command``."""
        return central_differences(self, command, list(range(command.size)), DIFFERENCE_STEP)


class MeasuredOutputs(Component, register=False):
    """The airframe's outputs as a source that the analysis writes: y held over each sample.

    It declares the Airframe's own output variables, so the controllers read it under the
    names they read the airframe by; its flat output array is y (``OUTPUT_SLICES``)."""

    def __init__(self, name: str) -> None:
        self.variables = tuple(v for v in Airframe.variables if v.causality == OUTPUT)
        self._layout = layout(self.variables)
        super().__init__(name)


MEASURED = "measured"


def _ref(instance: str, variable: str, element: int | None) -> str:
    return f"{instance}.{variable}" + ("" if element is None else f"[{element + 1}]")


class DigitalController:
    """The controllers of a setup stepped together: (z, y) -> (z next, v) for one sample.

    Built through the one System builder: the controllers and a ``MeasuredOutputs`` source
    wired to every controller input named like an airframe output (references sit at the
    hover point), stepped by the master at the control period. z is their memory
    (``ComponentMemory``, through get_state / set_state: the PID integrals, filters, previous
    samples), y the airframe's outputs, v = [u1, u2, u3] the last controller's thrust and
    torque.
    """

    def __init__(self, setup: ControlSetup, hover_output: np.ndarray) -> None:
        self.parts = [component_type(kind)(name, dict(params))
                      for name, kind, params in setup.controllers]
        self.source = MeasuredOutputs(MEASURED)
        connections, starts = self._wiring(setup.wires, hover_output)
        self.simulation = Simulation(System([self.source, *self.parts], connections),
                                     MasterOptions(setup.period))
        self.source.outputs[:] = hover_output  # the first sample records the hover
        self.simulation.setup(0.0, starts)
        self.simulation.initialize()
        self.measured = sorted({i for source, _ in connections if source.startswith(MEASURED)
                                for i in np.arange(OUTPUT_SIZE)[
                                    OUTPUT_SLICES[source.split(".")[1]]].ravel()})
        self._command = (self.parts[-1].index("thrust"), self.parts[-1].index("torque"))
        self.memory = ComponentMemory.discover(self.parts, lambda: self._excite(hover_output))
        az, _, cz, _ = self.linearise(self.memory.get(), hover_output)
        read = np.flatnonzero(np.any(np.vstack([az, cz]) != 0.0, axis=0))
        self.memory = self.memory.subset(read)  # scratch buffers a step overwrites unread: out
        self.state0 = self.memory.get()

    def _wiring(self, wires: tuple[Wire, ...], hover: np.ndarray
                ) -> tuple[list[tuple[str, str]], dict[str, np.ndarray]]:
        """Connections (the setup's wires, then the measured inputs) and the references' start
        values at the hover point."""
        connections = [(_ref(w.source, w.output, w.source_element),
                        _ref(w.target, w.input, w.target_element)) for w in wires]
        wired = {(w.target, w.input) for w in wires}
        starts = {}
        for part in self.parts:
            for var in part.declared(INPUT):
                if (part.name, var.name) in wired:
                    continue
                if var.name in OUTPUT_SLICES:
                    connections.append((f"{MEASURED}.{var.name}", f"{part.name}.{var.name}"))
                elif var.name in HOVER_REFERENCES:
                    starts[f"{part.name}.{var.name}"] = hover[
                        OUTPUT_SLICES[HOVER_REFERENCES[var.name]]]
        return connections, starts

    def _excite(self, hover: np.ndarray) -> None:
        """A few samples with every measurement moved a little, differently each time."""
        pattern = (np.arange(OUTPUT_SIZE) % EXCITATION_SPREAD + 1.0) * EXCITATION
        for k in range(EXCITATION_SAMPLES):
            self._sample(hover + pattern * (-1.0) ** (np.arange(OUTPUT_SIZE) + k))

    def _sample(self, y: np.ndarray) -> np.ndarray:
        self.source.outputs[:] = y
        self.simulation.step(0, 0.0)
        (thrust, torque), outputs = self._command, self.parts[-1].outputs
        return np.concatenate([[outputs[thrust]], outputs[torque]])

    def step(self, z: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One sample from memory z and airframe outputs y: the next z and v = [u1, u2, u3]."""
        self.memory.set(z)
        command = self._sample(y)
        return self.memory.get(), command

    def linearise(self, z: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, ...]:
        """(A_z, B_z, C_z, D_z) at (z, y); B_z, D_z have a column per airframe output."""
        nz = z.size
        def stacked(w: np.ndarray) -> np.ndarray:
            return np.concatenate(self.step(w[:nz], w[nz:]))
        jac = central_differences(stacked, np.concatenate([z, y]),
                                  list(range(nz)) + [nz + i for i in self.measured],
                                  DIFFERENCE_STEP)
        return jac[:nz, :nz], jac[:nz, nz:], jac[nz:, :nz], jac[nz:, nz:]

    def trim(self, plant: HoverPlant, mixer: MixerMap) -> tuple[np.ndarray, np.ndarray]:
        """(z, y) at which z is steady and the commands hold ``plant`` at hover.

        Unknowns: z and the position the controllers settle at (Gauss-Newton, least norm).
        """
        z, y, at = self.state0.copy(), plant.output0.copy(), OUTPUT_SLICES["position"]
        for _ in range(TRIM_ITERATIONS):
            z_next, v = self.step(z, y)
            residual = np.concatenate([z_next - z, mixer(v) - plant.frequencies])
            if np.max(np.abs(residual)) < TRIM_TOLERANCE:
                break
            az, bz, cz, dz = self.linearise(z, y)
            m = mixer.matrix(v)
            jac = np.block([[az - np.eye(z.size), bz[:, at]], [m @ cz, m @ dz[:, at]]])
            change = np.linalg.lstsq(jac, -residual, rcond=None)[0]
            z, y[at] = z + change[:z.size], y[at] + change[z.size:]
        else:
            raise TrimError(f"the controllers find no steady command that holds the hover "
                            f"(residual {np.max(np.abs(residual)):.3g})")
        return z, y


# ----- the closed loop at one point, and over the box ------------------------------------------
_POSITION, _VELOCITY = OUTPUT_SLICES["position"].start, OUTPUT_SLICES["velocity"].start
AXES: dict[str, tuple[str, list[int]]] = {
    "altitude": ("command", [0]), "roll": ("command", [1]), "pitch": ("command", [2]),
    "x": ("measurement", [_POSITION, _VELOCITY]),
    "y": ("measurement", [_POSITION + 1, _VELOCITY + 1])}


class LinearController(NamedTuple):
    """The controller and mixer linearised at one trim: z+ = A_z z + B_z y, f_cmd = M v."""

    az: np.ndarray
    bz: np.ndarray
    cz: np.ndarray
    dz: np.ndarray
    mixer: np.ndarray


def _analyse(point: BoxPoint, plant: HoverPlant, control: LinearController,
             labels: list[str], period: float) -> PointResult:
    """Modes of the closed loop and the margins of every axis at one point."""
    loop = SampledLoop(plant.phi, plant.gamma @ control.mixer, plant.output, control.az,
                       control.bz, control.cz, control.dz)
    a = loop.matrix()
    keep = moving_states(a)
    found = modes(a[np.ix_(keep, keep)], [labels[i] for i in keep], UNCONTROLLED_STATES,
                  MARGINAL, UNCONTROLLED_SHARE)
    axes = {}
    for axis, (kind, channels) in AXES.items():
        a, b, c = (loop.cut_command if kind == "command" else loop.cut_measurement)(channels)
        keep = moving_states(a, b)
        axes[axis] = margins(a[np.ix_(keep, keep)], b[keep], c[:, keep], period)
    return PointResult(point, period, tuple(found), axes)


def verify(setup: ControlSetup, points: list[BoxPoint] | None = None) -> Verification:
    """The closed loop of ``setup`` at each point (default: nominal, then the box vertices)."""
    mixer = MixerMap(setup.mixer)
    controller = DigitalController(setup, hover_plant(setup, BoxPoint()).output0)
    trims: dict[tuple[float, float], LinearController] = {}
    results = []
    for point in points or box_points():
        plant = hover_plant(setup, point)
        key = (point.mass, point.lift_per_hz)  # the trim depends on the weight and k_F only
        if key not in trims:
            z, y = controller.trim(plant, mixer)
            trims[key] = LinearController(*controller.linearise(z, y),
                                          mixer.matrix(controller.step(z, y)[1]))
        labels = list(plant.labels) + controller.memory.labels
        results.append(_analyse(point, plant, trims[key], labels, setup.period))
    return Verification(setup.name, tuple(results))
