"""Self-righting contact: the wings striking the ground in a roll plane (docs/robot.md 4, 9).

While the robot stands, flies or crawls this component does nothing (``handover`` 0). When the
airframe reports the body on the ground and tilted beyond ``handin_tilt``, it hands the body in
to the roll-plane model of the edge nearest down (``righting_geometry.hand_in``; refused while
the tipping axis is tilted beyond ``max_axis_tilt``: a body on a corner). The plane model
(``righting_model``) then carries the body: its contacts, the two striking wings on their
cranks and the modules' forces. Its contact points are the airframe's (feet and module tips)
and the top outer corners of the module drives, which the airframe has not: lying on its side
the body would otherwise roll over its module tips, 3.4 mm above the centre of mass, onto its
back. The airframe stays the one owner of the body's state by a
state hand-over: while ``handover`` is 1 this component publishes the 3D state of the plane
body (the levelled hand-in attitude turned about the horizontal tipping axis, the yaw of the
heading unchanged; position and velocity in the plane; body rates about the axis; the
acceleration over the step), and the airframe takes it as its own (Airframe's ``handover``
inputs). The striking wings load their cranks through ``load_torque`` (wired to
FlappingActuator.load_torque), so a wing pressed into the ground slows and stalls.

Hand-in drops what the plane cannot carry: the velocity along the axis and the rates about the
other two axes (their kinetic energy, zero for a body lying on an edge) and the levelling
rotation; a body sunk into the airframe's soft ground is lifted onto the plane's rigid one
(at most the airframe's 1 mm contact sink: m g x 1 mm = 0.4 mJ). Hand-back, after which the
airframe integrates again from the last state handed over:

- upright: the plane angle within ``upright_tolerance`` of upright with a foot on the ground;
- over the far foot: past the far tipping point the body falls onto the far module, a corner
  in 3D, which the airframe resolves (a flip onto another edge hands in again);
- airborne: every contact and wing tip more than 1 cm clear of the ground (a flight, not the
  bounce of a strike).

Outputs depend on the state only (the airframe's hand-over inputs feed its outputs through, so
the master steps this component before the airframe in each step). get_state/set_state are
the base class's deep copy, the pymunk space included; a copied space orders its contacts
anew, so get_state also moves the running model onto a copy of the snapshot: the run and a
run restored from it step equal spaces and agree to the bit. That is a side effect (a run that
takes a snapshot differs in its last bits from one that does not), kept for want of a better
one: Chipmunk warm-starts each contact from the impulses it cached in the last step, in the
order of its arbiter hash set, and pymunk neither exposes those cached arbiters nor restores
them in a given order. A snapshot rebuilt from a description of the bodies (positions,
velocities, springs) in a canonical order would drop that cache, so the restored run would
differ from the uninterrupted one unless the live space were rebuilt as well, at every
snapshot: the same side effect. CrawlContact (components/plant/crawl.py) takes the plain deep
copy and leaves its live space alone.
"""
from __future__ import annotations

import copy
import math
from typing import Any, Mapping

import numpy as np

from components import ranges
from components.base import Component, Input, Parameter, StateOutput
from components.card import robot
from components.documents.errors import Location
from components.models.allocation import module_positions
from components.models.contact_points import foot_positions, module_directions, tip_positions
from components.models.frames import matrix_rows
from components.models.inertia import check_inertia
from components.models.righting_geometry import (EDGE_MODULES, PlaneFrame, edge_normals,
                                                 hand_in, plane_point)
from components.models.righting_model import (PlaneBody, PlaneNumerics, PlaneState, RollPlane,
                                              Wing)

DRIVE_INPUTS = ("crank_angle", "frequency", "lift", "lift_fluctuation", "radial_vibration")
_ZEROS = (0.0, 0.0, 0.0)
AIRBORNE_CLEARANCE = 0.01  # m: every contact and wing tip this far clear is a flight, not a bounce


class RightingContact(Component):
    """Roll-plane pymunk model of the tipped-over body and its striking wings."""

    mass = Parameter(robot.MASS, physical=True)
    gravity = Parameter(robot.STANDARD_GRAVITY, physical=True)
    inertia = Parameter(robot.INERTIA, physical=True)
    arm_length = Parameter(robot.ARM_LENGTH, physical=True)
    arm_angle = Parameter(robot.ARM_ANGLE, physical=True)
    module_height = Parameter(robot.MODULE_HEIGHT, physical=True)
    leg_height = Parameter(robot.LEG_HEIGHT, physical=True)
    rear_leg_raise = Parameter(robot.REAR_LEG_RAISE, physical=True)
    module_tip_offset = Parameter(robot.MODULE_TIP_OFFSET, physical=True)
    friction_coefficient = Parameter(robot.FRICTION_COEFFICIENT, physical=True)
    wing_length = Parameter(robot.WING_LENGTH, physical=True,
                            valid=ranges.above(0.0, "a wing reaches out from its hinge"))
    stroke_amplitude = Parameter(robot.STROKE_AMPLITUDE, physical=True,
                                 valid=ranges.between(0.0, math.pi, "a stroke's full swing"))
    wing_stroke_height = Parameter(robot.WING_STROKE_HEIGHT, physical=True)
    module_top_height = Parameter(robot.MODULE_TOP_HEIGHT, physical=True)
    wing_tip_stiffness = Parameter(robot.WING_TIP_STIFFNESS, physical=True)
    wing_tip_damping = Parameter(robot.WING_TIP_DAMPING, physical=True)
    wing_tip_mass = Parameter(robot.WING_TIP_MASS, physical=True)
    wing_tip_radius = Parameter(robot.WING_TIP_RADIUS)
    contact_radius = Parameter(robot.RIGHTING_CONTACT_RADIUS)
    pymunk_step = Parameter(robot.RIGHTING_STEP)
    solver_iterations = Parameter(robot.RIGHTING_SOLVER_ITERATIONS)
    collision_slop = Parameter(robot.RIGHTING_COLLISION_SLOP)
    handin_tilt = Parameter(robot.HANDIN_TILT)
    max_axis_tilt = Parameter(robot.HANDIN_MAX_AXIS_TILT)
    upright_tolerance = Parameter(robot.UPRIGHT_TOLERANCE)

    position = Input(_ZEROS, "m", "the airframe's centre of mass in W")
    velocity = Input(_ZEROS, "m/s", "the airframe's velocity in W")
    quaternion = Input((1.0, 0.0, 0.0, 0.0), "1", "the airframe's attitude B to W")
    body_rates = Input(_ZEROS, "rad/s", "the airframe's angular velocity in B")
    on_ground = Input(0.0, "1", "1 while the airframe touches the ground")
    crank_angle = Input(_ZEROS, "rad", "crank angle of each module at the step start")
    frequency = Input(_ZEROS, "Hz", "flapping frequency of each module")
    lift = Input(_ZEROS, "N", "cycle-mean lift of each module (0 when stalled)")
    lift_fluctuation = Input(_ZEROS, "N", "lift swing of each module")
    radial_vibration = Input(_ZEROS, "N", "wing inertial reaction of each module along its arm")

    handover = StateOutput(0.0, "1", "1 while the plane model carries the body")
    handover_position = StateOutput(_ZEROS, "m", "centre of mass in W (during a hand-over)")
    handover_velocity = StateOutput(_ZEROS, "m/s", "velocity in W (during a hand-over)")
    handover_quaternion = StateOutput((1.0, 0.0, 0.0, 0.0), "1",
                                      "attitude B to W (during a hand-over)")
    handover_body_rates = StateOutput(_ZEROS, "rad/s", "angular velocity in B (hand-over)")
    handover_acceleration = StateOutput(_ZEROS, "m/s2", "mean acceleration over the step in W")
    load_torque = StateOutput(_ZEROS, "N.m", "striking wing's load on each crank (step mean)")
    wing_force = StateOutput(_ZEROS, "N", "striking wing's push on the ground per module")
    edge = StateOutput(0.0, "1", "edge in the plane: 0 none, 1 back-left, 2 back-right, "
                       "3 left-right")
    plane_angle = StateOutput(0.0, "rad", "beta: 0 upright on the edge's plane, -pi/2 lying")
    plane_energy = StateOutput(0.0, "J", "the plane model's kinetic, potential and wing energy")
    handins = StateOutput(0.0, "1", "hand-ins since the start")

    @classmethod
    def check_parameters(cls, parameters: Mapping[str, Any],
                         where: Mapping[str, Location]) -> None:
        """Refuse an inertia tensor that is not a body's and wing tips that outweigh it."""
        check_inertia(parameters, where)
        if not parameters["mass"] > 2.0 * parameters["wing_tip_mass"]:
            raise where["wing_tip_mass"].error("expected two wing tips lighter than the body "
                                               f"({parameters['mass']:g} kg)")

    def setup(self, t0: float) -> None:
        """Check the parameters; nothing is handed in yet."""
        self.check_parameters(self.parameters_view, self.parameter_places())
        self.plane: RollPlane | None = None
        self.frame: PlaneFrame | None = None
        self.offset = np.zeros(3)  # the position's part along the axis, fixed in the plane
        self.count = 0
        self._index = {name: self.index(name) for name in DRIVE_INPUTS}
        self._drives = np.zeros((len(DRIVE_INPUTS), 3))

    def initialize(self) -> None:
        """Nothing handed in at t0: every output at rest."""
        self._release()

    def do_step(self, t: float, h: float) -> None:
        """Hand in when tipped over; step the plane model; hand back when it is done."""
        if self.plane is None and not self._hand_in():
            self._release()
            return
        for row, name in enumerate(DRIVE_INPUTS):
            self._drives[row] = self.inputs[self._index[name]]
        self._drives[0] %= 2.0 * math.pi
        before = self.plane.state()
        loads = self.plane.advance(self._drives, h)
        self._publish(before, loads, h)
        if self._finished():
            self.plane = None

    def get_state(self) -> dict[str, Any]:
        """A deep copy of everything, the plane model continuing on a copy of it (docstring)."""
        state = super().get_state()
        self.plane = copy.deepcopy(state["plane"])
        return state

    # ----- hand-over -----------------------------------------------------------------------
    def _hand_in(self) -> bool:
        """Start the plane model from the airframe's state when tipped over on an edge."""
        quaternion = tuple(float(q) for q in self.quaternion)
        up = np.array(matrix_rows(quaternion))[2, 2]  # Z_B . Z_W
        if self.on_ground < 0.5 or up > math.cos(self.handin_tilt):
            return False
        frame = hand_in(quaternion, self.arm_angle, self.max_axis_tilt)
        if frame is None:
            return False
        self.frame, self.count = frame, self.count + 1
        self.plane = RollPlane(plane_body(self.parameters_view, frame.edge), PlaneNumerics(
            self.pymunk_step, self.solver_iterations, self.collision_slop))
        position, velocity = np.asarray(self.position), np.asarray(self.velocity)
        self.offset = position - frame.to_world(*frame.to_plane(position))
        rates = np.array(matrix_rows(quaternion)) @ np.asarray(self.body_rates)
        self.plane.place(PlaneState(*frame.to_plane(position), frame.angle,
                                    *frame.to_plane(velocity), float(rates @ frame.axis)),
                         np.asarray(self.crank_angle) % (2.0 * math.pi))
        return True

    def _finished(self) -> bool:
        """True when the body is upright with a foot down, past the far tipping point, or
        airborne (module docstring)."""
        angle = self.plane.state().angle
        touching = self.plane.touching()
        feet = touching[:3]
        if abs(angle) <= self.upright_tolerance and any(feet):
            return True
        if angle > far_tipping_angle(self.parameters_view):
            return True
        return self.plane.clearance() > AIRBORNE_CLEARANCE

    def _publish(self, before: PlaneState, loads: np.ndarray, h: float) -> None:
        state, frame = self.plane.state(), self.frame
        quaternion = frame.attitude(state.angle)
        rotation = np.array(matrix_rows(quaternion))
        self.handover = 1.0
        self.handover_position = self.offset + frame.to_world(state.x, state.z)
        self.handover_velocity = frame.to_world(state.vx, state.vz)
        self.handover_quaternion = quaternion
        self.handover_body_rates = rotation.T @ (state.rate * frame.axis)
        self.handover_acceleration = frame.to_world((state.vx - before.vx) / h,
                                                    (state.vz - before.vz) / h)
        torque, force = np.zeros(3), np.zeros(3)
        for wing, load, push in zip(self.plane.layout.wings, loads[0], loads[1]):
            torque[wing.module], force[wing.module] = load, push
        self.load_torque, self.wing_force = torque, force
        self.edge = float(frame.edge + 1)
        self.plane_angle = state.angle
        self.plane_energy = self.plane.energy()
        self.handins = float(self.count)

    def _release(self) -> None:
        """Outputs with nothing handed in: no hand-over, no load."""
        self.outputs[:] = 0.0
        self.handover_quaternion = (1.0, 0.0, 0.0, 0.0)
        self.handins = float(self.count)


def plane_body(p: Mapping[str, Any], edge: int) -> PlaneBody:
    """The roll-plane model of one edge (0 back-left, 1 back-right, 2 left-right) of the
    RightingContact parameters ``p``."""
    normal = edge_normals(p["arm_angle"])[edge]
    axis = np.cross(normal, (0.0, 0.0, 1.0))
    inertia = np.asarray(p["inertia"]).reshape(3, 3)
    points = (foot_positions(p["arm_length"], p["arm_angle"], p["module_height"],
                             p["leg_height"], p["rear_leg_raise"])
              + tip_positions(p["arm_length"], p["arm_angle"], p["module_height"],
                              p["module_tip_offset"])
              + tip_positions(p["arm_length"], p["arm_angle"], p["module_top_height"],
                              p["module_tip_offset"]))
    contacts = tuple(plane_point(points[i:i + 3], normal) for i in range(0, len(points), 3))
    directions = module_directions(p["arm_angle"])
    modules = tuple((*plane_point(centre, normal), math.cos(d - math.atan2(normal[1], normal[0])))
                    for centre, d in zip(module_positions(p["arm_length"], p["arm_angle"],
                                                          p["module_height"]), directions))
    wings = tuple(striking_wing(p, module, directions[module], normal)
                  for module in EDGE_MODULES[edge])
    return PlaneBody(p["mass"] - len(wings) * p["wing_tip_mass"], float(axis @ inertia @ axis),
                     contacts, p["contact_radius"], modules, wings, p["gravity"],
                     p["friction_coefficient"])


def striking_wing(p: Mapping[str, Any], module: int, direction: float,
                  normal: np.ndarray) -> Wing:
    """The wing of a module on the edge that sweeps toward n: of the pair at
    d +- (pi/2 - theta), the one whose mid-stroke direction is nearer n."""
    offset = math.remainder(direction - math.atan2(normal[1], normal[0]), 2.0 * math.pi)
    side = 1.0 if math.sin(offset) < 0.0 else -1.0
    hinge = (p["arm_length"] * math.cos(offset), p["wing_stroke_height"])
    return Wing(module, hinge, p["wing_length"], p["stroke_amplitude"] / 2.0, offset, side,
                p["wing_tip_stiffness"], p["wing_tip_damping"], p["wing_tip_mass"],
                p["wing_tip_radius"])


def far_tipping_angle(p: Mapping[str, Any]) -> float:
    """The plane angle at which the centre of mass stands over the far foot (u = -L)."""
    return math.atan2(p["arm_length"], p["leg_height"] - p["module_height"])
