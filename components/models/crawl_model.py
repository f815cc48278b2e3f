"""Side-view pymunk model of the vibration-driven crawl (docs/robot.md sections 5 and 8).

One *side model* is half of the robot seen from the side: the plane through one front leg
along the crawl direction, with that leg and its share of the rear leg. Coordinates in the
plane: s forward (forward crawling is along -X_B, so s = -x_B), z up; pymunk's x is s, its y
is z. The body is free in s, z and pitch (mass and pitch inertia: its share of the robot);
each foot is a small mass with infinite moment and a small circle on a thick static ground,
hung from the body by three damped springs: one along the leg's chord (k_axial) and an
opposed pair across it (k_bend / 2 each), so the leg is stiffer along than across
(stiffness anisotropy) and its inclination sets the crawl direction.

Forcing of side i by the modules j it carries (side module, and half of the back module),
in the body frame, at crank angle theta_j (docs/robot.md section 5, "What shakes the body")::

    F_s = sum_j e_j A1_j sin(theta_j + phase1)                      radial, in-plane part
    F_z = sum_j w_j (lift_j + A2_j sin(2 theta_j + phase2))         lift and its swing
    tau = sum_j (s_j F_z,j - z_j F_s,j)                             about the centre of mass

e_j is the forward component of the module's outward arm direction times the side's share,
w_j the side's share, (s_j, z_j) the force application point. The wrench (F, tau) is applied
as one force on its line of action (one pymunk call per side and step).

Several independent side models share one space and one ground, SIDE_SPACING apart along s
(their feet are in one collision group besides), so they step together in one call. The hot
loop calls the two Chipmunk functions pymunk wraps, cpBodyApplyForceAtLocalPoint and
cpSpaceStep, on pymunk's own handles: Space.step's Python bookkeeping (locking, add/remove
queues, post-step callbacks, none of which this model uses) cost a third of the step. The
forces and points go to Chipmunk as cpVect arrays over the numpy results (``ffi.from_buffer``),
not as a Python tuple per side and substep.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import pymunk
from pymunk._chipmunk import ffi
from pymunk._chipmunk import lib as chipmunk

from components.card import robot

TWO_PI = 2.0 * math.pi
DRIVE_ROWS = ("frequency", "crank_angle", "lift", "vibration_amplitude", "fluctuation_amplitude")
SIDE_SPACING = 2.0  # m, default distance between side models along s (no broad-phase pairs)
GROUND_THICKNESS = 1.0  # m, thick: a foot starting below the surface is pushed out, not lost
# The ground runs this far past the side models both ways: farther than the robot crawls on a
# full cell (5.4 cm/s for the hours a 380 mAh cell could last: ~200 m an hour), so no foot ever
# walks off its end. (At 10 km double precision still resolves positions to ~1e-12 m.)
GROUND_HALF_LENGTH = 1.0e4  # m
SETTLE_DAMPING = math.exp(-25.0)  # 1, velocity kept per second while settling: rate 25 1/s
TOUCH_TOLERANCE = 5.0e-5  # m, a foot this close to the ground counts as touching


@dataclass(frozen=True)
class Numerics:
    """How the side models are integrated and sampled (defaults: the robot card)."""

    step: float = robot.CRAWL_STEP  # s, pymunk step (at most)
    iterations: int = robot.CRAWL_SOLVER_ITERATIONS  # pymunk solver iterations
    collision_slop: float = robot.CRAWL_COLLISION_SLOP  # m
    sample_interval: float = robot.CRAWL_SAMPLE_INTERVAL  # s, beat-mean samples


@dataclass(frozen=True)
class Leg:
    """One leg of a side model: its rest geometry in the body frame, springs and foot."""

    hip: tuple[float, float]  # m, where the leg's chord leaves the body (s, z)
    foot: tuple[float, float]  # m, the foot's ground contact point with the springs at rest
    axial_stiffness: float  # N/m, along the chord
    bending_stiffness: float  # N/m, across the chord (the opposed pair together)
    axial_damping: float  # N.s/m
    bending_damping: float  # N.s/m
    foot_mass: float  # kg
    foot_radius: float  # m
    friction: float  # 1, Coulomb coefficient of the foot (the ground's is 1)

    @property
    def centre(self) -> tuple[float, float]:
        """Rest position of the foot circle's centre in the body frame."""
        return (self.foot[0], self.foot[1] + self.foot_radius)

    @property
    def axis(self) -> tuple[float, float]:
        """Unit vector along the chord, hip to foot centre."""
        ds, dz = self.centre[0] - self.hip[0], self.centre[1] - self.hip[1]
        length = math.hypot(ds, dz)
        return (ds / length, dz / length)


@dataclass(frozen=True)
class ModuleMount:
    """How one side carries one module's force."""

    point: tuple[float, float]  # m, force application point in the body frame (s, z)
    forward: float  # 1, forward component of the outward arm direction times the share
    share: float  # 1, share of the module's vertical force


@dataclass(frozen=True)
class SideLayout:
    """Everything that defines one side model."""

    mass: float  # kg, the body's share without the feet
    pitch_inertia: float  # kg.m2, the body's share about its centre of mass
    front: Leg
    rear: Leg
    modules: tuple[ModuleMount, ...]  # the side module, then the back module
    gravity: float  # m/s2
    inertial_phase: float  # rad, phase1 of A1 sin(theta + phase1)
    aero_phase: float  # rad, phase2 of A2 sin(2 theta + phase2)


class Mounts:
    """The module mounts and phases of several side models, stacked (side, module, 1)."""

    def __init__(self, layouts: Sequence[SideLayout]) -> None:
        def stack(value) -> np.ndarray:
            return np.array([[[value(m, layout)] for m in layout.modules] for layout in layouts])
        self.forward = stack(lambda m, _: m.forward)
        self.share = stack(lambda m, _: m.share)
        self.s = stack(lambda m, _: m.point[0])
        self.z = stack(lambda m, _: m.point[1])
        self.inertial_phase = stack(lambda _, layout: layout.inertial_phase)
        self.aero_phase = stack(lambda _, layout: layout.aero_phase)


def side_wrench(mounts: Mounts, drives: np.ndarray,
                offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body-frame force (F_s, F_z) and torque of every side at ``offsets`` (s) after the
    drives' instant, each of shape (side, offset).

    ``drives`` is (side, DRIVE_ROWS, module); the crank turns on at its held frequency:
    theta(t') = crank_angle + 2 pi f (t' - t).
    """
    frequency, crank, lift, first, second = (drives[:, k, :, None] for k in range(5))
    theta = crank + TWO_PI * frequency * offsets
    f_s = mounts.forward * first * np.sin(theta + mounts.inertial_phase)
    f_z = mounts.share * (lift + second * np.sin(2.0 * theta + mounts.aero_phase))
    torque = mounts.s * f_z - mounts.z * f_s
    return f_s.sum(axis=1), f_z.sum(axis=1), torque.sum(axis=1)


def line_of_action(f_s: np.ndarray, f_z: np.ndarray,
                   torque: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A point r on the wrench's line of action, r x F = tau (r = tau / |F|^2 (F_z, -F_s)).

    Where the force vanishes (modules off) the torque does too; r is then the origin.
    """
    square = f_s * f_s + f_z * f_z
    scale = np.divide(torque, square, out=np.zeros_like(torque), where=square > 1e-24)
    return scale * f_z, -scale * f_s


class _Foot:
    """A foot body with its circle and the three leg springs, plus its load estimate."""

    def __init__(self, space: pymunk.Space, body: pymunk.Body, leg: Leg, gravity: float,
                 group: int) -> None:
        self.leg, self.gravity = leg, gravity
        self.body = pymunk.Body(leg.foot_mass, math.inf)
        self.body.position = body.local_to_world(leg.centre)
        circle = pymunk.Circle(self.body, leg.foot_radius)
        circle.friction, circle.elasticity = leg.friction, 0.0
        circle.filter = pymunk.ShapeFilter(group=group)
        (a_s, a_z), lever = leg.axis, abs(leg.hip[1] - leg.centre[1])
        n_s, n_z = a_z, -a_s  # across the chord
        centre = leg.centre
        # (anchor on the body, rest length, stiffness, damping): along, then the opposed pair,
        # which is linear across and adds nothing along to first order
        self.springs = [(leg.hip, _distance(leg.hip, centre), leg.axial_stiffness,
                         leg.axial_damping)] + [
            ((centre[0] + sign * lever * n_s, centre[1] + sign * lever * n_z), lever,
             leg.bending_stiffness / 2.0, leg.bending_damping / 2.0) for sign in (1.0, -1.0)]
        space.add(self.body, circle, *(pymunk.DampedSpring(body, self.body, anchor, (0, 0), *rest)
                                       for anchor, *rest in self.springs))

    def sample(self, position: pymunk.Vec2d, angle: float) -> tuple[float, bool]:
        """Ground normal force (N) holding the foot against its springs' elastic forces, and
        True while the foot rests on the ground (within TOUCH_TOLERANCE).

        Quasi-static: the foot's inertia and the dampers average out over a beat period.
        """
        c, s = math.cos(angle), math.sin(angle)
        foot_x, foot_y = self.body.position
        pull = 0.0  # vertical spring force on the foot
        for (a_s, a_z), rest, stiffness, _ in self.springs:
            dx = foot_x - (position.x + c * a_s - s * a_z)
            dy = foot_y - (position.y + s * a_s + c * a_z)
            length = math.hypot(dx, dy)
            pull -= stiffness * (length - rest) * dy / length
        touching = foot_y - self.leg.foot_radius < TOUCH_TOLERANCE
        return self.leg.foot_mass * self.gravity - pull, touching


def _distance(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


class SideModel:
    """One side model's bodies in a shared space: body, front foot, rear foot."""

    def __init__(self, space: pymunk.Space, layout: SideLayout, origin: float, group: int) -> None:
        self.layout = layout
        self.body = pymunk.Body(layout.mass, layout.pitch_inertia)
        front, rear = layout.front.foot, layout.rear.foot
        self.body.angle = math.atan2(rear[1] - front[1], front[0] - rear[0])  # both feet down
        self.body.position = (origin, 0.0)
        self.body.position = (origin, -self.body.local_to_world(front).y)
        space.add(self.body)
        self.feet = (_Foot(space, self.body, layout.front, layout.gravity, group),
                     _Foot(space, self.body, layout.rear, layout.gravity, group))

    def sample(self) -> tuple[float, float, float, float]:
        """Forward position (m), front and rear foot loads (N), 1.0 if a foot touches."""
        position, angle = self.body.position, self.body.angle
        (front, front_touching), (rear, rear_touching) = (foot.sample(position, angle)
                                                          for foot in self.feet)
        return position.x, front, rear, float(front_touching or rear_touching)


class CrawlSpace:
    """Independent side models on one ground, stepped together at a fixed pymunk step.

    After construction the models settle unforced on their legs (``settle_time``) and the
    clock restarts at 0; ``history`` then records (time, position, integrated loads) of every
    side every ``sample_interval`` for beat-period means.
    """

    def __init__(self, layouts: Sequence[SideLayout], numerics: Numerics = Numerics(),
                 history_time: float = 1.0, settle_time: float = 1.0,
                 spacing: float = SIDE_SPACING) -> None:
        if not (numerics.step > 0.0 and numerics.sample_interval > 0.0
                and numerics.iterations >= 1):
            raise ValueError("CrawlSpace: step, sample interval and iterations must be positive")
        self.step_size, self.sample_interval = numerics.step, numerics.sample_interval
        self.space = pymunk.Space()
        self.space.gravity = (0.0, -layouts[0].gravity)
        self.space.iterations = numerics.iterations
        self.space.collision_slop = numerics.collision_slop
        reach = spacing * len(layouts) + GROUND_HALF_LENGTH
        ground = pymunk.Poly.create_box_bb(self.space.static_body,
                                           pymunk.BB(-reach, -GROUND_THICKNESS, reach, 0.0))
        ground.friction = 1.0
        self.space.add(ground)
        self.sides = [SideModel(self.space, layout, spacing * i, group=1)
                      for i, layout in enumerate(layouts)]
        self.mounts = Mounts(layouts)
        self.history = BeatHistory(len(self.sides),
                                   int(history_time / numerics.sample_interval) + 4)
        self._settle(settle_time)

    def _settle(self, duration: float) -> None:
        self.space.damping = SETTLE_DAMPING
        for _ in range(int(round(duration / self.step_size))):
            self.space.step(self.step_size)
        self.space.damping = 1.0
        for body in self.space.bodies:
            body.velocity, body.angular_velocity = (0.0, 0.0), 0.0
        self.time = 0.0
        self._since_sample = 0.0
        self.history.restart(0.0, [side.sample() for side in self.sides])

    def advance(self, drives: np.ndarray, duration: float) -> None:
        """Step every side ``duration`` with its drive held: ``drives`` is (side, DRIVE_ROWS,
        module) at the start."""
        substeps = max(1, math.ceil(duration / self.step_size - 1e-9))
        dt = duration / substeps
        schedule = self._schedule(drives, (np.arange(substeps) + 0.5) * dt)  # substep midpoints
        every = max(1, round(self.sample_interval / dt))
        step, handle, t0 = chipmunk.cpSpaceStep, self.space._space, self.time
        apply = chipmunk.cpBodyApplyForceAtLocalPoint
        for first in range(0, substeps, every):  # a sample every `every` substeps, and at the end
            end = min(first + every, substeps)
            for k in range(first, end):
                for body, forces, points in schedule:
                    apply(body, forces[k], points[k])
                step(handle, dt)
            self._record(t0 + end * dt)
        self.time = t0 + duration

    def _schedule(self, drives: np.ndarray, offsets: np.ndarray) -> list[tuple]:
        """Per side: its chipmunk body, and the body-frame force and its point of application
        at every offset as cpVect arrays over the numpy results (no tuple per substep)."""
        f_s, f_z, torque = side_wrench(self.mounts, np.asarray(drives, dtype=float), offsets)
        forces = np.stack([f_s, f_z], axis=-1)  # (side, offset, (s, z))
        points = np.stack(line_of_action(f_s, f_z, torque), axis=-1)
        return [(side.body._body, _vectors(force), _vectors(point))
                for side, force, point in zip(self.sides, forces, points)]

    def _record(self, t: float) -> None:
        self.history.push(t, [side.sample() for side in self.sides])


def _vectors(rows: np.ndarray) -> object:
    """A C-contiguous (n, 2) float64 array as chipmunk's cpVect[n] (two doubles), no copy."""
    return ffi.from_buffer("cpVect[]", rows)


class BeatHistory:
    """Ring buffer of per-side cumulative quantities for means over the last beat period.

    Columns per side: forward position (the integral of the speed), the integrals of the
    front and rear foot loads (trapezoidal between samples), and the touching flag. The mean
    of a rate over the window W before the last sample is (Q(t) - Q(t - W)) / W, Q linearly
    interpolated between samples; W is cut to the recorded span.
    """

    def __init__(self, sides: int, capacity: int) -> None:
        self.times = np.zeros(capacity)
        self.values = np.zeros((capacity, sides, 3))
        self.capacity, self.count, self.last = capacity, 0, -1
        self._loads = np.zeros((sides, 2))
        self.touching = np.zeros(sides)

    def restart(self, t: float, samples: list[tuple]) -> None:
        """Forget everything and record the first sample at t."""
        self.count, self.last = 0, -1
        rows = np.array(samples)
        self._loads[:] = rows[:, 1:3]
        self._store(t, rows[:, 0], 0.0)
        self.touching[:] = rows[:, 3]

    def push(self, t: float, samples: list[tuple]) -> None:
        """Record one sample per side at t."""
        rows = np.array(samples)
        loads = rows[:, 1:3]
        dt = t - self.times[self.last]
        integrals = self.values[self.last, :, 1:] + 0.5 * dt * (self._loads + loads)
        self._loads[:] = loads
        self._store(t, rows[:, 0], integrals)
        np.maximum(self.touching, rows[:, 3], out=self.touching)

    def _store(self, t: float, positions: np.ndarray, integrals: np.ndarray | float) -> None:
        self.last = (self.last + 1) % self.capacity
        self.times[self.last] = t
        row = self.values[self.last]
        row[:, 0], row[:, 1:] = positions, integrals
        self.count = min(self.count + 1, self.capacity)

    def means(self, windows: Sequence[float] | np.ndarray) -> np.ndarray:
        """Per side: mean speed (m/s), front and rear load (N) over its window (s)."""
        order = (self.last - np.arange(self.count)[::-1]) % self.capacity
        times, values = self.times[order], self.values[order]
        now = times[-1]
        span = now - times[0]
        result = np.zeros((values.shape[1], 3))
        if span <= 0.0:
            result[:, 1:] = self._loads
            return result
        for i, window in enumerate(np.minimum(windows, span)):
            start = now - window
            before = np.array([np.interp(start, times, values[:, i, k]) for k in range(3)])
            result[i] = (values[-1, i] - before) / window
        return result

    def take_touching(self) -> np.ndarray:
        """Per side: 1 if a foot touched at any sample since the last call; then clear."""
        touched, self.touching = self.touching.copy(), np.zeros_like(self.touching)
        return touched

