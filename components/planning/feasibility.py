"""Can the robot fly a trajectory? Differential flatness to module frequencies, and re-timing.

From the flat output p(t) and its derivatives (docs/robot.md sections 3 and 4, no yaw: psi = 0,
psi' = 0, so X_C = X_W and r = 0)::

    F = m (p'' + g Z_W) ,  u1 = |F| ,  Z_B = F / u1 ,  tilt = acos(Z_B . Z_W)      (thrust)
    Y_B = (Z_B x X_C) / |Z_B x X_C| ,  X_B = Y_B x Z_B                             (attitude)
    h_w = m / u1 (j - (Z_B . j) Z_B) ,  p = -h_w . Y_B ,  q = h_w . X_B            (rates)
    u1' = m Z_B . j ,  u1'' = m (h_w . j + Z_B . s)
    h_a = (m s - u1'' Z_B - 2 u1' h_w - u1 w x h_w) / u1                           (snap)
    w' = [-h_a . Y_B, h_a . X_B, 0] ,  [u2, u3, M_Z] = I w' + w x (I w)            (torques)
    f = A^-1 [u1, u2, u3]                                          (allocation inverse)

where w = p X_B + q Y_B in W (w x Z_B = h_w) and h_a = w' x Z_B, the derivative of u1 Z_B =
m (p'' + g Z_W) taken twice. p and q are exactly the rates of that attitude; r = 0 is
docs/robot.md's r = psi' (Z_W . Z_B) with no yaw rate, which the attitude built on a fixed X_C
only approximates off a vertical plane (the heading is not controlled anyway: it drifts with
the yaw torque). A is the allocation matrix of docs/robot.md section 2 (``components.models.allocation``), I the
inertia of the card's mass budget. A module frequency outside [0, 25.1 Hz] or a tilt beyond the
limit (default 46.5 deg, the most that still holds altitude at full lift: cos(tilt) = m g / (3 max
lift)) is a violation, one per interval, reported at its worst sample. u1 is floored at the
card's SE(3) thrust floor, as in the controller, so a path through free fall keeps finite rates.
The rates' line is the controller's own too (``components.models.flatness``).

``retime`` stretches every duration by the least factor (found by bisection) that makes the
path feasible: the path stays the same, velocities scale by 1/k, accelerations by 1/k^2, ...
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from components.card import robot
from components.models.allocation import allocation_matrix
from components.models.flatness import rates_from_jerk
from components.planning.minsnap import PlanningError, bounded_samples
from components.planning.trajectory import SNAP, Trajectory

Z_W = np.array([0.0, 0.0, 1.0])
X_C = np.array([1.0, 0.0, 0.0])  # no yaw: psi = 0
# The most tilt that holds altitude at full lift: 3 x max lift x cos(tilt) = m g (46.5 deg).
MAX_TILT_AT_FULL_LIFT = math.acos(robot.MASS * robot.STANDARD_GRAVITY / robot.FULL_LIFT)  # rad
CHECK_RATE = robot.SENSOR_RATE  # Hz, samples per second of the check (finer than the 100 Hz loop)
RETIME_TOLERANCE = 0.01  # 1, relative width of the bisection bracket at the end
MAX_STRETCH = 1024.0  # 1, largest time stretch tried before declaring the path infeasible
MODULE_NAMES = ("back", "left", "right")  # f1, f2, f3 (docs/robot.md section 1)


@dataclass(frozen=True)
class Vehicle:
    """What the check needs of the robot (SI), from the robot card by default."""

    mass: float = robot.MASS
    gravity: float = robot.STANDARD_GRAVITY
    inertia: tuple = robot.INERTIA  # kg.m2, 3 x 3 row-major
    lift_per_hz: float = robot.LIFT_PER_HZ
    arm_length: float = robot.ARM_LENGTH
    arm_angle: float = robot.ARM_ANGLE
    thrust_floor: float = robot.SE3_THRUST_FLOOR
    min_frequency: float = robot.MIN_FREQUENCY
    max_frequency: float = robot.MAX_FREQUENCY
    max_tilt: float = MAX_TILT_AT_FULL_LIFT


@dataclass(frozen=True)
class Violation:
    """One interval where a limit is exceeded, reported at its worst sample."""

    time: float  # s, of the worst sample
    quantity: str  # "frequency" or "tilt"
    module: int | None  # 1, 2, 3 (f1 back, f2 left, f3 right) for a frequency
    value: float  # Hz or rad at the worst sample
    limit: float  # Hz or rad
    start: float  # s, first violating sample
    end: float  # s, last violating sample

    def describe(self) -> str:
        """One line for reports (tilt in degrees)."""
        if self.quantity == "tilt":
            what = f"tilt {math.degrees(self.value):.1f} deg > {math.degrees(self.limit):.1f} deg"
        else:
            sign = ">" if self.value > self.limit else "<"
            what = (f"module f{self.module} ({MODULE_NAMES[self.module - 1]}) frequency "
                    f"{self.value:.2f} Hz {sign} {self.limit:g} Hz")
        return f"t = {self.time:.3f} s: {what} (from {self.start:.3f} to {self.end:.3f} s)"


@dataclass(frozen=True, eq=False)
class FlatProfile:
    """The inputs a trajectory asks for, sampled: one row per time."""

    times: np.ndarray  # s
    thrust: np.ndarray  # N, u1
    tilt: np.ndarray  # rad
    body_rates: np.ndarray  # rad/s, [p, q, r] in B
    angular_acceleration: np.ndarray  # rad/s2, in B
    torque: np.ndarray  # N.m, [u2, u3]
    frequencies: np.ndarray  # Hz, [f1, f2, f3]


@dataclass(frozen=True, eq=False)
class Feasibility:
    """The sampled profile of a trajectory and every limit it exceeds."""

    profile: FlatProfile
    violations: tuple[Violation, ...] = field(default_factory=tuple)

    @property
    def feasible(self) -> bool:
        """True when no limit is exceeded."""
        return not self.violations


def check_times(trajectory: Trajectory, rate: float = CHECK_RATE) -> np.ndarray:
    """Sample times at ``rate`` plus every segment join and the end."""
    steps = bounded_samples(max(1, math.ceil(trajectory.duration * rate)),
                            f"checking {trajectory.duration:g} s at {rate:g} Hz")
    grid = np.linspace(0.0, trajectory.duration, steps + 1)
    return np.unique(np.concatenate((grid, trajectory.breaks)))


def _unit(vectors: np.ndarray, floor: float) -> np.ndarray:
    norms = np.linalg.norm(vectors, axis=1, keepdims=True)
    return vectors / np.maximum(norms, floor)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product as a column."""
    return np.sum(a * b, axis=1, keepdims=True)


def flat_profile(trajectory: Trajectory, times: np.ndarray, vehicle: Vehicle = Vehicle()
                 ) -> FlatProfile:
    """Thrust, tilt, rates, torques and module frequencies along the trajectory (no yaw)."""
    m = vehicle.mass
    acc, jerk, snap = (trajectory.derivative(times, r) for r in (2, 3, SNAP))
    force = m * (acc + vehicle.gravity * Z_W)  # F = m (p'' + g Z_W)
    thrust = np.maximum(np.linalg.norm(force, axis=1, keepdims=True), vehicle.thrust_floor)
    z_b = force / thrust
    y_b = _unit(np.cross(z_b, X_C), np.finfo(float).tiny)  # Y_B = Z_B x X_C / |..|
    x_b = np.cross(y_b, z_b)  # X_B = Y_B x Z_B
    h_w, p, q = rates_from_jerk(x_b.T, y_b.T, z_b.T, jerk.T, thrust[:, 0], m)  # (rates)
    h_w, p, q = np.stack(h_w, axis=1), p[:, None], q[:, None]  # one row per sample
    omega = p * x_b + q * y_b  # w in W (r = psi' Z_W . Z_B = 0)
    thrust_rate = m * _dot(z_b, jerk)  # u1' = m Z_B . j
    thrust_acc = m * (_dot(h_w, jerk) + _dot(z_b, snap))  # u1'' = m (h_w . j + Z_B . s)
    h_a = (m * snap - thrust_acc * z_b - 2.0 * thrust_rate * h_w
           - thrust * np.cross(omega, h_w)) / thrust
    rates = np.hstack((p, q, np.zeros_like(p)))
    angular_acc = np.hstack((-_dot(h_a, y_b), _dot(h_a, x_b), np.zeros_like(p)))
    inertia = np.reshape(vehicle.inertia, (3, 3))
    moment = angular_acc @ inertia.T + np.cross(rates, rates @ inertia.T)  # I w' + w x I w
    demand = np.hstack((thrust, moment[:, :2]))  # [u1, u2, u3]; M_Z cannot be actuated
    allocation = allocation_matrix(vehicle.lift_per_hz, vehicle.arm_length, vehicle.arm_angle)
    frequencies = np.linalg.solve(allocation, demand.T).T  # f = A^-1 u
    tilt = np.arccos(np.clip(z_b[:, 2], -1.0, 1.0))
    return FlatProfile(np.asarray(times, float), thrust[:, 0], tilt, rates, angular_acc,
                       moment[:, :2], frequencies)


def check(trajectory: Trajectory, vehicle: Vehicle = Vehicle(), rate: float = CHECK_RATE
          ) -> Feasibility:
    """The profile of the trajectory and every violated limit, in time order."""
    profile = flat_profile(trajectory, check_times(trajectory, rate), vehicle)
    found = []
    for k in range(profile.frequencies.shape[1]):
        f = profile.frequencies[:, k]
        found += _intervals(profile.times, f, f > vehicle.max_frequency, np.argmax,
                            "frequency", k + 1, vehicle.max_frequency)
        found += _intervals(profile.times, f, f < vehicle.min_frequency, np.argmin,
                            "frequency", k + 1, vehicle.min_frequency)
    found += _intervals(profile.times, profile.tilt, profile.tilt > vehicle.max_tilt, np.argmax,
                        "tilt", None, vehicle.max_tilt)
    return Feasibility(profile, tuple(sorted(found, key=lambda v: (v.time, v.quantity,
                                                                   v.module or 0))))


def _intervals(times: np.ndarray, values: np.ndarray, bad: np.ndarray, worst, quantity: str,
               module: int | None, limit: float) -> list[Violation]:
    """One Violation per run of consecutive bad samples, at its worst value."""
    edges = np.diff(np.concatenate(([0], bad.astype(int), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    found = []
    for first, stop in zip(starts, ends):
        peak = first + int(worst(values[first:stop]))
        found.append(Violation(float(times[peak]), quantity, module, float(values[peak]),
                               float(limit), float(times[first]), float(times[stop - 1])))
    return found


def retime(trajectory: Trajectory, vehicle: Vehicle = Vehicle(), rate: float = CHECK_RATE
           ) -> tuple[Trajectory, float]:
    """The trajectory stretched by the least factor k >= 1 (within 1 %) that is feasible."""
    if check(trajectory, vehicle, rate).feasible:
        return trajectory, 1.0
    low, high = 1.0, 2.0
    while not check(trajectory.scaled(high), vehicle, rate).feasible:
        low, high = high, 2.0 * high
        if high > MAX_STRETCH:
            raise PlanningError(f"no stretch up to {MAX_STRETCH:g}x makes the trajectory feasible "
                             "(can the robot hover within its limits?)")
    while high - low > RETIME_TOLERANCE * low:
        middle = 0.5 * (low + high)
        if check(trajectory.scaled(middle), vehicle, rate).feasible:
            high = middle
        else:
            low = middle
    return trajectory.scaled(high), high
