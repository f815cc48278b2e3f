"""The airframe: 6-DOF rigid body of the robot with drag and ground contact (docs/robot.md 2-3, 5).

The equations live once, symbolically, in ``components.models.rigid_body``; this component
integrates them with fixed-step RK4 at ``internal_step`` (1 kHz) through the model's compiled C
(``components.codegen``): one library call per communication step runs all the substeps and
evaluates the outputs at the end state. The input and output ports are declared in the order of
``rigid_body.INPUTS`` and ``rigid_body.OUTPUTS``, so the library reads and writes the component's
own flat arrays.

No output feeds an input through within the instant but the hand-over: the outputs at t + h
(acceleration, specific force and contact forces included) use the inputs held over the step,
so the IMU -> controller -> lift chain forms no algebraic loop.

Hand-over (docs/robot.md section 9.4). While ``handover`` is 1 a righting contact carries the
tipped-over body in its roll-plane model, and the airframe takes the state it hands over as its
own at the end of each step: position, velocity, attitude and body rates (its friction
bristles relaxed), with the outputs at that state; the acceleration is the one handed over, the
specific force follows from it, ``on_ground`` is 1, the feet's normal forces are not resolved
(0) and ``contact_force`` is the net force less gravity and the mean lifts. When ``handover``
drops to 0 the airframe integrates on from the last state handed over. So the body's state has
one owner, and every output follows it through the righting. The outputs feed through from the
hand-over inputs only: the master steps the righting contact first.
"""
from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from components import ranges
from components.card import robot
from components.documents.errors import Location
from components.models import rigid_body as model
from components.models.allocation import module_points
from components.models.contact_points import foot_positions, tip_positions
from components.models.frames import euler_zxy, matrix_rows
from components.models.inertia import check_inertia
from components.base import Component, Input, Output, Parameter
from components.codegen import ComponentStep
from components.law import Law, below


HANDOVER = ("handover", "handover_position", "handover_velocity", "handover_quaternion",
            "handover_body_rates", "handover_acceleration")  # the inputs the outputs follow


def _state_output(start: float | tuple, unit: str, description: str) -> Any:
    """An output of the state at the end of the step, which a hand-over sets within the step."""
    return Output(start, unit, description, depends_on=HANDOVER)


class Airframe(Component):
    """Rigid body of the robot: module lifts, drag, gravity and feet/tip contact, RK4 at 1 kHz."""

    # ----- parameters (defaults: the robot card) ---------------------------------------------
    mass = Parameter(robot.MASS, physical=True)
    gravity = Parameter(robot.STANDARD_GRAVITY, physical=True)
    inertia = Parameter(robot.INERTIA, physical=True)
    arm_length = Parameter(robot.ARM_LENGTH, physical=True)
    arm_angle = Parameter(robot.ARM_ANGLE, physical=True)
    module_height = Parameter(robot.MODULE_HEIGHT, physical=True)
    drag_coefficient = Parameter(robot.DRAG_COEFFICIENT, physical=True)
    yaw_damping = Parameter(robot.YAW_DAMPING, physical=True)
    leg_height = Parameter(robot.LEG_HEIGHT, physical=True)
    rear_leg_raise = Parameter(robot.REAR_LEG_RAISE, physical=True)
    module_tip_offset = Parameter(robot.MODULE_TIP_OFFSET, physical=True)
    com_offset = Parameter(robot.COM_OFFSET, physical=True)
    contact_stiffness = Parameter(robot.CONTACT_STIFFNESS)
    contact_damping = Parameter(robot.CONTACT_DAMPING)
    friction_coefficient = Parameter(robot.FRICTION_COEFFICIENT, physical=True)
    bristle_stiffness = Parameter(robot.BRISTLE_STIFFNESS)
    bristle_damping = Parameter(robot.BRISTLE_DAMPING)
    bristle_max_rate = Parameter(robot.BRISTLE_MAX_RATE)
    start_on_ground = Parameter(True, "", "start at rest on the feet below initial_position")
    initial_position = Parameter((0.0, 0.0, 0.0), "m",
                                 "start position in W (only x, y when start_on_ground)",
                                 valid=ranges.COORDINATE)
    initial_yaw = Parameter(0.0, "rad", "start heading", valid=ranges.ANGLE)
    initial_roll = Parameter(0.0, "rad", "start roll (Z-X-Y; not with start_on_ground)",
                             valid=ranges.ANGLE)
    initial_pitch = Parameter(0.0, "rad", "start pitch (Z-X-Y; not with start_on_ground)",
                              valid=ranges.ANGLE)
    held = Parameter(False, "", "clamped in a bench fixture: the body does not move")
    expected_step = Parameter(1.0 / robot.SENSOR_RATE, "s",
                              "communication step expected: its compiled step is built in setup "
                              "(another step size builds its own on first use)",
                              valid=ranges.STEP)
    internal_step = Parameter(robot.AIRFRAME_STEP)

    # ----- inputs (order of rigid_body.INPUTS) ------------------------------------------------
    lift = Input((0.0, 0.0, 0.0), "N", "cycle-mean lift of the back, left, right modules",
                 valid=ranges.at_least(0.0, "flapping wings lift up, along Z_B"))
    lift_fluctuation = Input((0.0, 0.0, 0.0), "N", "lift swing of each module along Z_B (2f)")
    radial_vibration = Input((0.0, 0.0, 0.0), "N",
                             "wing inertial reaction of each module along its arm (f)")
    yaw_torque = Input(0.0, "N.m", "M_Z disturbance from assembly imbalance")
    wind = Input((0.0, 0.0, 0.0), "m/s", "wind velocity in W")
    traction_velocity = Input((0.0, 0.0), "m/s",
                              "target velocity of the body over the ground along X_B, Y_B")
    traction_yaw_rate = Input(0.0, "rad/s", "target yaw rate of the body over the ground")
    vibration_share = Input(1.0, "1", "share of the modules' vibration the rigid body takes (1 "
                            "in the air; the crawl contact, which resolves it at the feet, "
                            "lowers it on the ground)", valid=ranges.FRACTION)
    handover = Input(0.0, "1", "1 while a righting contact carries the body: the state is the "
                     "handover_* inputs'", valid=ranges.between(0.0, 1.0, "a flag"))
    handover_position = Input((0.0, 0.0, 0.0), "m", "handed-over centre of mass in W")
    handover_velocity = Input((0.0, 0.0, 0.0), "m/s", "handed-over velocity in W")
    handover_quaternion = Input((1.0, 0.0, 0.0, 0.0), "1", "handed-over attitude B to W")
    handover_body_rates = Input((0.0, 0.0, 0.0), "rad/s", "handed-over angular velocity in B")
    handover_acceleration = Input((0.0, 0.0, 0.0), "m/s2", "handed-over acceleration in W")

    # ----- outputs (order of rigid_body.OUTPUTS) ----------------------------------------------
    position = _state_output((0.0, 0.0, 0.0), "m", "centre of mass in W")
    velocity = _state_output((0.0, 0.0, 0.0), "m/s", "velocity in W")
    quaternion = _state_output((1.0, 0.0, 0.0, 0.0), "1", "attitude B to W (w, x, y, z)")
    roll = _state_output(0.0, "rad", "Z-X-Y Euler roll, about X_B")
    pitch = _state_output(0.0, "rad", "Z-X-Y Euler pitch, about Y_B")
    yaw = _state_output(0.0, "rad", "Z-X-Y Euler yaw, about Z_W")
    body_rates = _state_output((0.0, 0.0, 0.0), "rad/s", "angular velocity in B")
    acceleration = _state_output((0.0, 0.0, 0.0), "m/s2", "acceleration in W")
    specific_force = _state_output((0.0, 0.0, 0.0), "m/s2", "non-gravitational acceleration in B")
    on_ground = _state_output(0.0, "1", "1 while a foot or module tip is below the ground plane")
    foot_normal_force = _state_output((0.0, 0.0, 0.0), "N",
                                    "normal force on the left front, right front, rear foot")
    contact_force = _state_output((0.0, 0.0, 0.0), "N", "total ground force in W")

    # ----- life cycle --------------------------------------------------------------------------
    @classmethod
    def check_parameters(cls, parameters: Mapping[str, Any],
                         where: Mapping[str, Location]) -> None:
        """Refuse an inertia tensor that is not a body's (components.models.inertia) and a start
        tilt with a start on the feet."""
        check_inertia(parameters, where)
        for name in ("initial_roll", "initial_pitch"):
            if parameters["start_on_ground"] and parameters[name] != 0.0:
                raise where[name].error("expected 0 with start_on_ground true (the body rests "
                                        "level on its feet); set start_on_ground false to "
                                        "start tilted")

    def setup(self, t0: float) -> None:
        """Check the inertia, pack the model parameters, place the body and allocate the step
        buffers."""
        self.check_parameters(self.parameters_view, self.parameter_places())
        self._params = model.pack(model.PARAMETERS, self.model_parameters())
        self._state = self._initial_state()
        self._h = np.zeros(1)
        self._steps: dict[int, ComponentStep] = {}
        self._step: ComponentStep | None = None
        self._step_h = -1.0
        self._held = self.held
        self._model_size = model.size(model.INPUTS)
        self._handover_index = self.index("handover")
        self._inputs_seen: np.ndarray | None = None
        self._select_step(self.expected_step)

    def initialize(self) -> None:
        """Outputs at t0 from the initial state and the current inputs."""
        y = model.output_map()(self._state, self._model_inputs(), self._params)
        self.outputs[:] = np.asarray(y).ravel()

    def do_step(self, t: float, h: float) -> None:
        """RK4 substeps of ``internal_step`` over h with the inputs held, in one C call."""
        if self._held:
            return
        if self.inputs[self._handover_index] >= 0.5:
            self._take_handover()
            return
        if h != self._step_h:
            self._select_step(h)
        self._step(self._model_inputs(), self.outputs)

    def step_law(self, h: float) -> Law | None:
        """The compiled RK4 step over h, while no hand-over is asked (do_step takes it at 0.5);
        none for a body held in its fixture (it does not step)."""
        if self._held:
            return None
        if h != self._step_h:
            self._select_step(h)
        return Law(self._step, (below(self._handover_index, 0.5),),
                   inputs=self._model_inputs())

    def _model_inputs(self) -> np.ndarray:
        """The rigid-body model's inputs: the first part of the input array (a view, kept while
        the array stays the same)."""
        if self._inputs_seen is not self.inputs:
            self._inputs_seen, self._model_view = self.inputs, self.inputs[:self._model_size]
        return self._model_view

    def _take_handover(self) -> None:
        """The state handed over, and the outputs there (module docstring)."""
        handed = {name: getattr(self, name) for name in HANDOVER[1:]}
        self._state[:model.RIGID_STATES] = np.concatenate(handed_state(handed))
        self._state[model.RIGID_STATES:] = 0.0
        for name, value in handover_outputs(handed, self.mass, self.gravity, self.lift).items():
            setattr(self, name, value)

    # ----- state -------------------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        """Copies of the state vector, inputs and outputs."""
        return {"state": self._state.copy(), "inputs": self.inputs.copy(),
                "outputs": self.outputs.copy()}

    def set_state(self, state: Mapping[str, Any]) -> None:
        """Restore a snapshot of get_state in place."""
        self._state[:] = state["state"]
        self.inputs[:] = state["inputs"]
        self.outputs[:] = state["outputs"]

    # ----- helpers -----------------------------------------------------------------------------
    @property
    def compiled(self) -> bool:
        """True when the current step runs through the compiled library (not the fallback)."""
        return self._step is not None and self._step.compiled

    def foot_points(self) -> tuple[float, ...]:
        """The feet in B, left front, right front, rear ((x, y, z) each), from the legs."""
        return _feet(self.parameters_view)

    def tip_points(self) -> tuple[float, ...]:
        """The module tips in B, back, left, right ((x, y, z) each)."""
        return _tips(self.parameters_view)

    def model_parameters(self) -> dict[str, Any]:
        """The rigid-body model's parameters (``rigid_body.PARAMETERS``) from this component's."""
        return model_parameters(self.parameters_view)

    def _initial_state(self) -> np.ndarray:
        return np.array(model.start()(self._params, self.initial_position, self.initial_roll,
                                      self.initial_pitch, self.initial_yaw,
                                      float(self.start_on_ground))).ravel()

    def _select_step(self, h: float) -> None:
        """The compiled step for h (h / internal_step substeps, at least one)."""
        substeps = max(1, round(h / self.internal_step))
        if substeps not in self._steps:
            self._steps[substeps] = ComponentStep(model.rk4_step(substeps), self._state,
                                                  self._params, self._h)
        self._step, self._step_h, self._h[0] = self._steps[substeps], h, h


def model_parameters(values: Mapping[str, Any]) -> dict[str, Any]:
    """The rigid-body model's parameters (``rigid_body.PARAMETERS``) from an Airframe's parameter
    values: floats, or CasADi symbols for a law compiled with the parameters as its arguments."""
    return {"mass": values["mass"], "gravity": values["gravity"], "inertia": values["inertia"],
            "module_points": _from_com(module_points(values["arm_length"], values["arm_angle"],
                                                     values["module_height"]), values),
            "drag_coefficient": values["drag_coefficient"],
            "yaw_damping": values["yaw_damping"],
            "contact_points": _from_com(_feet(values) + _tips(values), values),
            "contact_stiffness": values["contact_stiffness"],
            "contact_damping": values["contact_damping"],
            "friction_coefficient": values["friction_coefficient"],
            "bristle_stiffness": values["bristle_stiffness"],
            "bristle_damping": values["bristle_damping"],
            "bristle_max_rate": values["bristle_max_rate"]}


def _from_com(points: tuple[Any, ...], values: Mapping[str, Any]) -> tuple[Any, ...]:
    """Points of the drawing's body frame, (x, y, z) each, seen from the centre of mass moved by
    ``com_offset`` (a hand-built robot's; the inertia about it is the budget's, the shift's
    m d^2 being 0.2 % of it at the card's tolerance)."""
    offset = values["com_offset"]
    return tuple(value - offset[k % 3] for k, value in enumerate(points))


def _feet(values: Mapping[str, Any]) -> tuple[Any, ...]:
    return foot_positions(values["arm_length"], values["arm_angle"], values["module_height"],
                          values["leg_height"], values["rear_leg_raise"])


def _tips(values: Mapping[str, Any]) -> tuple[Any, ...]:
    return tip_positions(values["arm_length"], values["arm_angle"], values["module_height"],
                         values["module_tip_offset"])


def handed_state(handed: Mapping[str, Any]) -> tuple[Any, ...]:
    """The rigid-body state's parts (position, velocity, quaternion, body rates) handed over."""
    return tuple(handed[f"handover_{name}"]
                 for name in ("position", "velocity", "quaternion", "body_rates"))


def handover_outputs(handed: Mapping[str, Any], mass: Any, gravity: Any,
                     lift: Sequence[Any]) -> dict[str, Any]:
    """The outputs at a handed-over state (module docstring), by name, from the ``handover_*``
    values: numbers, or CasADi symbols for the native FMU's law."""
    quaternion = tuple(handed["handover_quaternion"])
    rows = matrix_rows(quaternion)
    acceleration = tuple(handed["handover_acceleration"])
    free = (acceleration[0], acceleration[1], acceleration[2] + gravity)
    total_lift = lift[0] + lift[1] + lift[2]
    return {"position": handed["handover_position"], "velocity": handed["handover_velocity"],
            "quaternion": quaternion, **dict(zip(("roll", "pitch", "yaw"), euler_zxy(rows))),
            "body_rates": handed["handover_body_rates"], "acceleration": acceleration,
            "specific_force": tuple(sum(rows[i][j] * free[i] for i in range(3))
                                    for j in range(3)),
            "on_ground": 1.0, "foot_normal_force": (0.0, 0.0, 0.0),
            "contact_force": tuple(mass * free[i] - rows[i][2] * total_lift for i in range(3))}

