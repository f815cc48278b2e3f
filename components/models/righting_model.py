"""Roll-plane pymunk model of a robot lying on an edge, righted by its wings (docs/robot.md 9).

The plane (``righting_geometry``) carries the whole body: mass m and the inertia about the
tipping axis, I_e = e^T I e. Coordinates in the body: u along the edge's outward normal n,
w along Z_B; pymunk's body frame is (u, w). Its contact points (the three feet, the
module tips and the module drives' top corners, projected) are small circles on a thick static
ground.

The wings. With a horizontal stroke plane and the mid-stroke wing tangential to the arm, the
two wings of a pair swing mirror-symmetric about the arm, at d +- (pi/2 - theta) from +X_B,
theta = theta_a sin(phi) at crank angle phi. Of each module on the edge one wing sweeps toward
the ground: in the plane its tip moves along u only (the two modules' sideways parts cancel),
at the stroke plane's height, to

    r(phi) = u_hinge + l cos(delta + s (pi/2 - theta))        reach of the striking wing tip
    r'(phi) = s l sin(delta + s (pi/2 - theta)) theta_a cos(phi)  (dr/dphi)

with delta = d - direction(n) and s the side of the pair that faces n (for the 120 deg layout,
r = u_hinge + l cos(theta - 30 deg), docs/robot.md 9.1). The wing is compliant along its
stroke: its tip is a small mass (the spar's equivalent tip mass) held on a groove along u at
the stroke height and pulled toward r(phi) by a damped spring (the spar's bending stiffness),

    F = k (r(phi) - b - u_tip) + c (r' phi' - u_tip')          spring force along u
    tau_load = max(0, F r'(phi))                                load on the crank

The load goes back to the module's crank (FlappingActuator.load_torque), which slows and stalls
when it exceeds the drive torque: a blocked wing stops where it is and holds the body. The
actuator takes a load as resisting the motion only; the part of F that would drive the crank
(the body resting on a retracting wing) is not passed back (the crank-rocker, geared 1:25.4,
is taken as not back-drivable). b is a wing's bend: a wing that enters the plane model already
below the ground (the 3D airframe has no wings) starts bent to rest unloaded on the ground,
and straightens as its crank draws it back.

Module forces, held over a communication step (the actuator's outputs): the lift
lift_k + lift_fluctuation_k along w at the module's (u_k, w_k), and the radial vibration's
in-plane part radial_k cos(d_k - direction(n)) along u. A stalled module has f = 0 and so no
lift (FlappingActuator: lift = k_F f).

Numerics (docs/robot.md 9.3): pymunk at a fixed step (1e-4 s), collision slop 1e-5 m, a thick
static ground. The crank angle inside a communication step is phi(t') = phi + 2 pi f (t' - t)
with the inputs held. The space deep-copies (get_state/set_state of the component).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import pymunk
from pymunk._chipmunk import lib as chipmunk

TWO_PI = 2.0 * math.pi
GROUND_THICKNESS = 1.0  # m: a shape that starts below the surface is pushed out, not lost
GROUND_HALF_LENGTH = 100.0  # m: the plane body rolls a few cm
TOUCH_TOLERANCE = 1.0e-4  # m: a shape this close to the ground touches it
ROBOT_GROUP = 1  # the robot's shapes never collide with one another


@dataclass(frozen=True)
class PlaneNumerics:
    """How the plane model is integrated (defaults: the robot card)."""

    step: float  # s, pymunk step (at most)
    iterations: int
    collision_slop: float  # m


@dataclass(frozen=True)
class Wing:
    """The striking wing of one module on the edge."""

    module: int  # actuator column
    hinge: tuple[float, float]  # m, (u, w) of the flapping hinge (module centre, stroke height)
    length: float  # m, l
    amplitude: float  # rad, theta_a
    offset: float  # rad, delta = d - direction(n)
    side: float  # 1 or -1, s
    stiffness: float  # N/m, k along the stroke
    damping: float  # N.s/m, c
    tip_mass: float  # kg
    tip_radius: float  # m

    def reach(self, crank: float) -> float:
        """u of the unloaded tip at crank angle ``crank``: r(phi)."""
        theta = self.amplitude * math.sin(crank)
        return self.hinge[0] + self.length * math.cos(self.offset
                                                      + self.side * (0.5 * math.pi - theta))

    def lever(self, crank: float) -> float:
        """dr/dphi at crank angle ``crank`` (m/rad)."""
        theta = self.amplitude * math.sin(crank)
        return (self.side * self.length * math.sin(self.offset + self.side * (0.5 * math.pi - theta))
                * self.amplitude * math.cos(crank))


@dataclass(frozen=True)
class PlaneBody:
    """Everything that defines the plane model of one edge."""

    mass: float  # kg, without the wing tips
    inertia: float  # kg.m2, about the tipping axis through the centre of mass
    contacts: tuple[tuple[float, float], ...]  # m, (u, w): feet, module tips, module tops
    contact_radius: float  # m
    modules: tuple[tuple[float, float, float], ...]  # per actuator column: u, w, cos(d - n)
    wings: tuple[Wing, ...]
    gravity: float  # m/s2
    friction: float  # 1, mu of every shape (the ground's is 1)


@dataclass(frozen=True)
class PlaneState:
    """The plane body's pose and velocity in the plane's world: (x, z, beta) and rates."""

    x: float
    z: float
    angle: float
    vx: float
    vz: float
    rate: float


class _WingTip:
    """A wing tip body on its groove and spring."""

    def __init__(self, space: pymunk.Space, body: pymunk.Body, wing: Wing, friction: float) -> None:
        self.wing, self.bend = wing, 0.0
        self.rest = 2.0 * wing.length  # the spring's rest length: longer than any deflection
        self.tip = pymunk.Body(wing.tip_mass, math.inf)
        shape = pymunk.Circle(self.tip, wing.tip_radius)
        shape.friction, shape.elasticity = friction, 0.0
        shape.filter = pymunk.ShapeFilter(group=ROBOT_GROUP)
        u, w = wing.hinge
        span = wing.length + self.rest
        groove = pymunk.GrooveJoint(body, self.tip, (u - span, w), (u + span, w), (0.0, 0.0))
        self.spring = pymunk.DampedSpring(body, self.tip, (u - self.rest, w), (0.0, 0.0),
                                          self.rest, wing.stiffness, wing.damping)
        space.add(self.tip, shape, groove, self.spring)

    def place(self, body: pymunk.Body, crank: float) -> None:
        """Put the tip at its reach; a reach below the ground starts bent onto it, unloaded."""
        u, w = self.wing.reach(crank), self.wing.hinge[1]
        self.tip.velocity = body.velocity_at_local_point((u, w))
        self.tip.position = body.local_to_world((u, w))
        sunk = self.wing.tip_radius - self.tip.position.y
        if sunk > 0.0:
            direction = body.rotation_vector  # the u axis in the world
            self.bend = sunk / max(-direction.y, 1e-6) if direction.y < 0.0 else 0.0
            self.tip.position = body.local_to_world((u - self.bend, w))
        self.aim(u, 0.0)

    def aim(self, reach: float, retracted: float) -> None:
        """Move the spring's anchor to the reach less the bend, which straightens by the
        distance the crank has drawn the wing back (``retracted`` > 0)."""
        self.bend = max(0.0, self.bend - max(0.0, retracted))
        self.spring.anchor_a = (reach - self.bend - self.rest, self.wing.hinge[1])

    def force(self, body: pymunk.Body) -> float:
        """The spring's push along u on the tip (N, > 0 when the ground holds the wing back)."""
        tip_u = body.world_to_local(self.tip.position).x
        return self.wing.stiffness * (self.spring.anchor_a.x + self.rest - tip_u)


class RollPlane:
    """The plane body, its contacts and its striking wings on one ground."""

    def __init__(self, layout: PlaneBody, numerics: PlaneNumerics) -> None:
        self.layout, self.step_size = layout, numerics.step
        self.space = pymunk.Space()
        self.space.gravity = (0.0, -layout.gravity)
        self.space.iterations = numerics.iterations
        self.space.collision_slop = numerics.collision_slop
        ground = pymunk.Poly.create_box_bb(self.space.static_body, pymunk.BB(
            -GROUND_HALF_LENGTH, -GROUND_THICKNESS, GROUND_HALF_LENGTH, 0.0))
        ground.friction = 1.0
        self.body = pymunk.Body(layout.mass, layout.inertia)
        self.shapes = [pymunk.Circle(self.body, layout.contact_radius, point)
                       for point in layout.contacts]
        for shape in self.shapes:
            shape.friction, shape.elasticity = layout.friction, 0.0
            shape.filter = pymunk.ShapeFilter(group=ROBOT_GROUP)
        self.space.add(ground, self.body, *self.shapes)
        self.wings = [_WingTip(self.space, self.body, wing, layout.friction)
                      for wing in layout.wings]
        self._cranks = np.zeros(len(layout.wings))

    # ----- state -----------------------------------------------------------------------------
    def place(self, state: PlaneState, cranks: Sequence[float]) -> None:
        """Set the body's pose and velocity, lifted onto the ground if a contact is below it,
        and the wing tips at their reach (bent onto the ground where it is below)."""
        self.body.angle = state.angle
        self.body.position = (state.x, state.z)
        self.body.position = (state.x, state.z + max(0.0, self.sunk()))
        self.body.velocity, self.body.angular_velocity = (state.vx, state.vz), state.rate
        for wing, k in zip(self.wings, range(len(self.wings))):
            self._cranks[k] = cranks[wing.wing.module]
            wing.place(self.body, self._cranks[k])
        self.space.reindex_shapes_for_body(self.body)

    def sunk(self) -> float:
        """How deep the lowest contact lies below the ground (m; negative: above it)."""
        return max(self.layout.contact_radius - self.body.local_to_world(point).y
                   for point in self.layout.contacts)

    def state(self) -> PlaneState:
        """The body's pose and velocity now."""
        (x, z), (vx, vz) = self.body.position, self.body.velocity
        return PlaneState(x, z, self.body.angle, vx, vz, self.body.angular_velocity)

    def energy(self) -> float:
        """Kinetic plus gravitational energy of the body and the wing tips, plus the wing
        springs' elastic energy (J)."""
        total = self.body.kinetic_energy + self.layout.mass * self.layout.gravity * self.body.position.y
        for wing in self.wings:
            stretch = wing.force(self.body) / wing.wing.stiffness
            total += (wing.tip.kinetic_energy + wing.wing.tip_mass * self.layout.gravity
                      * wing.tip.position.y + 0.5 * wing.wing.stiffness * stretch * stretch)
        return total

    def touching(self) -> list[bool]:
        """Per contact point (feet, module tips, module tops): True while it rests on the
        ground."""
        radius = self.layout.contact_radius
        return [self.body.local_to_world(p).y - radius < TOUCH_TOLERANCE
                for p in self.layout.contacts]

    def clearance(self) -> float:
        """How far the lowest contact or wing tip is above the ground (m)."""
        tips = [wing.tip.position.y - wing.wing.tip_radius for wing in self.wings]
        return min([-self.sunk(), *tips])

    # ----- stepping --------------------------------------------------------------------------
    def advance(self, drives: np.ndarray, duration: float) -> np.ndarray:
        """Step ``duration`` with the module drives held; ``drives`` rows: crank angle,
        frequency, lift, lift fluctuation, radial vibration (columns: modules). Returns each
        wing's mean load torque on its crank (N.m) and mean spring force (N) over the step."""
        substeps = max(1, math.ceil(duration / self.step_size - 1e-9))
        dt = duration / substeps
        crank, frequency = drives[0], drives[1]
        force_u, force_w, torque = self._module_wrench(drives)
        loads = np.zeros((2, len(self.wings)))
        body, step, handle = self.body, chipmunk.cpSpaceStep, self.space._space
        for k in range(substeps):
            offset = (k + 1) * dt
            for i, wing in enumerate(self.wings):
                angle = crank[wing.wing.module] + TWO_PI * frequency[wing.wing.module] * offset
                reach = wing.wing.reach(angle)
                wing.aim(reach, wing.wing.reach(self._cranks[i]) - reach)
                self._cranks[i] = angle
            body.apply_force_at_local_point((force_u, force_w), (0.0, 0.0))
            body.torque += torque
            step(handle, dt)  # Space.step's bookkeeping (locks, callbacks) is not used here
            for i, wing in enumerate(self.wings):
                push = wing.force(body)
                loads[0, i] += max(0.0, push * wing.wing.lever(self._cranks[i]))
                loads[1, i] += push
        return loads / substeps

    def _module_wrench(self, drives: np.ndarray) -> tuple[float, float, float]:
        """The modules' force along u and w and its torque about the centre of mass (body
        frame), held over the step."""
        lift = drives[2] + drives[3]
        force_u = force_w = torque = 0.0
        for (u, w, radial_share), thrust, radial in zip(self.layout.modules, lift, drives[4]):
            along = radial * radial_share
            force_u += along
            force_w += thrust
            torque += u * thrust - w * along
        return force_u, force_w, torque
