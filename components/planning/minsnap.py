"""Minimum-snap trajectories through waypoints (Mellinger and Kumar, ICRA 2011), with CasADi.

Each axis is a chain of 7th-order polynomials (``trajectory``), one per pair of consecutive
waypoints. With the segment durations T fixed, the coefficients c solve the QP

    minimise   sum_i T_i^-7 c_i^T Q c_i                   (integral of |snap|^2)
    subject to p(t_k) = w_k at every waypoint
               p^(r) continuous for r = 1..4 at every interior waypoint (position to snap)
               p^(r) = given at both ends for r = 1..3 (default at rest: v = a = j = 0)

The optimum is then C^6 at the joins, not only C^4: with only the position pinned there, the
optimality conditions make the 5th and 6th derivatives continuous too (integration by parts of
the snap cost; tests check it). All three axes form one QP, solved by CasADi's ``qrqp`` (its
own active-set solver: exact on this equality-constrained problem, and silent, whereas qpOASES
prints its licence banner on stdout, which would corrupt ``triflap plan --json``).

Time allocation (``optimise_durations``) minimises J(T) = snap cost + k_T sum T over the
durations: L-BFGS-B (scipy) on log T with the QP inside, its gradient exact from the QP's
multipliers (envelope theorem: dJ/dT = dL/dT at the optimum, L the Lagrangian, differentiated
by CasADi). The start is the guess at the nominal speed, scaled by the closed-form optimum of a
uniform stretch (J(a T) = a^-7 S + a k_T sum T is least at a = (7 S / (k_T sum T))^(1/8)).
Obstacle avoidance is in ``obstacles``.
"""
from __future__ import annotations

import functools
import logging
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from components.card import robot
from components.planning.trajectory import (AXES, COEFFICIENTS, REST_TO_REST, SNAP, Trajectory,
                                            basis, snap_gram)

log = logging.getLogger(__name__)
SHOW_AFTER_S = 2.0  # a time allocation that takes longer shows its iterations on a terminal
QP_SOLVER = "qrqp"
QP_OPTIONS = {"print_iter": False, "print_header": False, "print_info": False,
              "print_time": False, "error_on_fail": False}
END_ORDERS = (1, 2, 3)  # velocity, acceleration, jerk given at both ends
JOIN_ORDERS = (1, 2, 3, 4)  # continuous at the interior waypoints, position through snap
# Shortest segment: one sample of the 100 Hz control loop.
MIN_DURATION = 1.0 / robot.CONTROL_RATE  # s
# Initial guess of the durations: the position-hold speed of the card (indoor flight).
NOMINAL_SPEED = robot.MAX_HORIZONTAL_SPEED  # m/s
# Longest segment the search tries, in totals of the (stretched) guess: bounds the first line
# search steps of L-BFGS-B, which could otherwise overflow exp(log T); never active at a sane
# optimum, where a segment is a fraction of the total.
SEARCH_RANGE = 10.0  # 1

# Default time weight k_T. One rest-to-rest segment of length d has the snap cost c d^2 / T^7
# (c = 100800 for REST_TO_REST) and J = c d^2 / T^7 + k_T T is least at T^8 = 7 c d^2 / k_T; its
# peak acceleration is C_a d / T^2 (C_a = 7.51). k_T is chosen so that a 1 m hop peaks at the
# controllers' vertical acceleration limit, half the climb authority (2.2 m/s2, robot card):
# T = 1.84 s, k_T = 7 c a^4 / (C_a^4 d^2) = 5.3e3 m2/s8. Longer hops come out faster, the peak
# acceleration growing as sqrt(d) (T ~ d^(1/4)): 4.9 m/s2 (27 deg of tilt) for 5 m. The
# feasibility check says when a plan is too fast; re-timing slows it down.
REFERENCE_HOP = 1.0  # m, d
REFERENCE_ACCELERATION = robot.MAX_VERTICAL_ACCELERATION  # m/s2


@dataclass(frozen=True)
class EndState:
    """Velocity, acceleration and jerk at one end of the path (W, SI); default at rest."""

    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    acceleration: tuple[float, float, float] = (0.0, 0.0, 0.0)
    jerk: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def as_array(self) -> np.ndarray:
        """Rows velocity, acceleration, jerk; columns x, y, z."""
        return np.array([self.velocity, self.acceleration, self.jerk], dtype=float)


REST = EndState()


class PlanningError(Exception):
    """A plan that cannot be made: the QP failed or an obstacle could not be cleared."""


MAX_SAMPLES = 200_000  # of a trajectory, by one check: 200 Hz over 16 min, 100 m at 0.5 mm


def bounded_samples(count: int, what: str) -> int:
    """``count`` samples of a trajectory, or a PlanningError beyond ``MAX_SAMPLES``."""
    if count > MAX_SAMPLES:
        raise PlanningError(f"{what} would take {count} samples, more than the "
                            f"{MAX_SAMPLES} a plan may: a shorter or slower path")
    return count


def _rest_to_rest_figures() -> tuple[float, float]:
    """Snap cost c and peak acceleration C_a of the unit rest-to-rest hop (1 m in 1 s)."""
    hop = Trajectory(np.array([[REST_TO_REST, [0.0] * COEFFICIENTS, [0.0] * COEFFICIENTS]]),
                     [1.0])
    peak = np.max(np.abs(hop.acceleration(np.linspace(0.0, 1.0, 2001))[:, 0]))
    return hop.snap_cost, float(peak)


def _default_time_weight() -> float:
    cost, peak = _rest_to_rest_figures()
    return 7.0 * cost * REFERENCE_ACCELERATION ** 4 / (peak ** 4 * REFERENCE_HOP ** 2)


DEFAULT_TIME_WEIGHT = _default_time_weight()  # m2/s8, k_T


# ----- the QP for fixed durations ---------------------------------------------------------------
class _Problem:
    """The QP of one segment count in CasADi: matrices of T, the solver, dL/dT."""

    def __init__(self, segments: int) -> None:
        durations = ca.SX.sym("T", segments)
        points = ca.SX.sym("w", segments + 1, AXES)
        start = ca.SX.sym("start", len(END_ORDERS), AXES)
        end = ca.SX.sym("end", len(END_ORDERS), AXES)
        hessian, rows, rhs = _matrices(durations, points, start, end)
        self.matrices = ca.Function("minsnap_qp", [durations, points, start, end],
                                    [hessian, rows, rhs])
        x, mu = ca.SX.sym("x", hessian.size1()), ca.SX.sym("mu", rows.size1())
        lagrangian = 0.5 * ca.bilin(hessian, x, x) + ca.dot(mu, ca.mtimes(rows, x) - rhs)
        self.gradient = ca.Function("minsnap_dldt", [durations, points, start, end, x, mu],
                                    [ca.gradient(lagrangian, durations)])
        self.solver = ca.conic("minsnap", QP_SOLVER, {"h": hessian.sparsity(),
                                                      "a": rows.sparsity()}, QP_OPTIONS)

    def solve(self, durations: np.ndarray, points: np.ndarray, start: np.ndarray,
              end: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Coefficients x and the multipliers of J's Lagrangian at fixed durations."""
        hessian, rows, rhs = self.matrices(durations, points, start, end)
        scale = float(np.min(durations)) ** (2 * SNAP - 1)  # conditioning; same minimiser
        solution = self.solver(h=hessian * scale, a=rows, lba=rhs, uba=rhs)
        if not self.solver.stats()["success"]:
            raise PlanningError(f"minimum-snap QP failed: {self.solver.stats()['return_status']}")
        return np.array(solution["x"]).ravel(), np.array(solution["lam_a"]).ravel() / scale


@functools.lru_cache(maxsize=32)
def _problem(segments: int) -> _Problem:
    return _Problem(segments)


def _index(segment: int, axis: int) -> slice:
    """Columns of one segment's coefficients on one axis (x reshapes to (segments, 3, 8))."""
    start = (segment * AXES + axis) * COEFFICIENTS
    return slice(start, start + COEFFICIENTS)


def _matrices(durations: ca.SX, points: ca.SX, start: ca.SX, end: ca.SX
              ) -> tuple[ca.SX, ca.SX, ca.SX]:
    """H (with 1/2 x^T H x = snap cost), and the constraints A x = b, of the durations T."""
    segments = durations.numel()
    size = segments * AXES * COEFFICIENTS
    hessian = ca.SX(size, size)
    gram = ca.DM(snap_gram())
    for i in range(segments):
        for axis in range(AXES):
            cols = _index(i, axis)
            hessian[cols, cols] = 2.0 * gram / durations[i] ** (2 * SNAP - 1)
    rows: list[ca.SX] = []
    rhs: list[ca.SX] = []

    def constrain(terms: list[tuple], value: ca.SX) -> None:
        row = ca.SX(1, size)
        for segment, axis, s, order, weight in terms:  # weight x d^r p / ds^r at s
            row[0, _index(segment, axis)] += weight * ca.DM(basis(s, order)).T
        rows.append(row)
        rhs.append(value)

    last = segments - 1
    for axis in range(AXES):
        constrain([(0, axis, 0.0, 0, 1.0)], points[0, axis])
        constrain([(last, axis, 1.0, 0, 1.0)], points[segments, axis])
        for k, order in enumerate(END_ORDERS):  # d^r p / ds^r = T^r d^r p / dt^r
            constrain([(0, axis, 0.0, order, 1.0)], durations[0] ** order * start[k, axis])
            constrain([(last, axis, 1.0, order, 1.0)], durations[last] ** order * end[k, axis])
        for i in range(1, segments):
            constrain([(i - 1, axis, 1.0, 0, 1.0)], points[i, axis])
            constrain([(i, axis, 0.0, 0, 1.0)], points[i, axis])
            shorter = ca.fmin(durations[i - 1], durations[i])
            for order in JOIN_ORDERS:  # min(T)^r times the continuity of d^r p / dt^r
                before = (shorter / durations[i - 1]) ** order
                after = (shorter / durations[i]) ** order
                constrain([(i - 1, axis, 1.0, order, before), (i, axis, 0.0, order, -after)], 0.0)
    return hessian, ca.vertcat(*rows), ca.vertcat(*rhs)


def minimum_snap(waypoints: np.ndarray, durations: np.ndarray, start: EndState = REST,
                 end: EndState = REST) -> Trajectory:
    """The minimum-snap trajectory through ``waypoints`` (n + 1, 3) with n fixed durations."""
    points, times = _checked(waypoints, durations)
    x, _ = _problem(times.size).solve(times, points, start.as_array(), end.as_array())
    return _trajectory(x, times)


def _trajectory(x: np.ndarray, durations: np.ndarray) -> Trajectory:
    """The Trajectory of the QP's solution vector."""
    return Trajectory(x.reshape(durations.size, AXES, COEFFICIENTS), durations)


def _checked(waypoints: np.ndarray, durations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    points = np.asarray(waypoints, dtype=float)
    times = np.asarray(durations, dtype=float)
    if points.ndim != 2 or points.shape[1] != AXES or points.shape[0] < 2:
        raise ValueError(f"expected at least 2 waypoints of {AXES} coordinates")
    if times.shape != (points.shape[0] - 1,) or not np.all(times > 0.0):
        raise ValueError(f"expected {points.shape[0] - 1} durations > 0")
    return points, times


# ----- time allocation ---------------------------------------------------------------------------
def time_cost(trajectory: Trajectory, time_weight: float) -> float:
    """J = snap cost + k_T x total duration, the cost the time allocation minimises."""
    return trajectory.snap_cost + time_weight * trajectory.duration


def nominal_durations(waypoints: np.ndarray, speed: float = NOMINAL_SPEED) -> np.ndarray:
    """Durations at a constant speed along the straight legs (at least MIN_DURATION)."""
    legs = np.linalg.norm(np.diff(np.asarray(waypoints, dtype=float), axis=0), axis=1)
    return np.maximum(legs / speed, MIN_DURATION)


def optimise_durations(waypoints: np.ndarray, time_weight: float = DEFAULT_TIME_WEIGHT,
                       start: EndState = REST, end: EndState = REST,
                       initial: np.ndarray | None = None) -> Trajectory:
    """The minimum-snap trajectory whose durations minimise snap cost + k_T sum T."""
    if not time_weight > 0.0:
        raise ValueError(f"time weight must be > 0, got {time_weight}")
    guess = nominal_durations(waypoints) if initial is None else np.asarray(initial, float)
    points, guess = _checked(waypoints, guess)
    problem = _problem(guess.size)
    ends = (start.as_array(), end.as_array())

    def objective(log_durations: np.ndarray) -> tuple[float, np.ndarray]:
        times = np.exp(log_durations)
        x, mu = problem.solve(times, points, *ends)
        gradient = np.array(problem.gradient(times, points, *ends, x, mu)).ravel()
        cost = _trajectory(x, times).snap_cost + time_weight * times.sum()
        return cost / unit, (gradient + time_weight) * times / unit  # d/d(log T) = T d/dT

    guess = _uniform_optimum(points, guess, time_weight, ends)
    unit = time_weight * guess.sum()  # cost scale: keeps the first line search steps sensible
    bounds = [(math.log(MIN_DURATION), math.log(SEARCH_RANGE * guess.sum()))] * guess.size
    from scipy.optimize import minimize  # scipy's 0.6 s of import only when durations are optimised
    report = _iteration_report(guess.size)
    result = minimize(objective, np.log(guess), jac=True, method="L-BFGS-B", bounds=bounds,
                      callback=report)
    report(None, last=True)
    return minimum_snap(points, np.exp(result.x), start, end)


def _iteration_report(segments: int):
    """A minimize callback that logs each iteration as progress (the count is not known
    ahead: the records' total is None), and the end as done."""
    iterations = 0

    def report(_: np.ndarray | None, last: bool = False) -> None:
        nonlocal iterations
        iterations += not last
        log.info("allocating the time of %d segments: iteration %d", segments, iterations,
                 extra={"progress": (iterations, iterations if last else None),
                        "work": f"allocating the time of {segments} segments",
                        "unit": "iteration", "delay": SHOW_AFTER_S})
    return report


def _uniform_optimum(points: np.ndarray, guess: np.ndarray, time_weight: float,
                     ends: tuple) -> np.ndarray:
    """The guess stretched by a = (7 S / (k_T sum T))^(1/8), the best uniform stretch at rest."""
    x, _ = _problem(guess.size).solve(guess, points, *ends)
    snap = _trajectory(x, guess).snap_cost
    stretch = (7.0 * snap / (time_weight * guess.sum())) ** (1.0 / 8.0) if snap > 0.0 else 1.0
    return np.maximum(guess * stretch, MIN_DURATION)
