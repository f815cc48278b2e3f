"""On-board state estimation: attitude (Mahony complementary filter) and position (Kalman filter).

Attitude: Mahony, Hamel, Pflimlin, "Nonlinear complementary filters on the special orthogonal
group", IEEE TAC 2008, explicit complementary filter with bias:
    e = v x v_hat (+ w_m vex(P_a(R_hat^T R_mocap))),  v = f / |f|,
    v_hat = R_hat^T s / |s|,  s = a_hat + g Z_W  (linear-acceleration compensated)
    R_hat' = R_hat [gyro - b_hat + k_P e]x,  b_hat' = -k_I e
The accelerometer term levels roll and pitch. v is the specific force low-passed over
``accel_filter_time`` (the wings' 2f lift swing would otherwise bias the gated reference), and
it is compared with the specific force expected from the estimated acceleration a_hat (the
Kalman velocity's change per step, low-passed the same way, while flow or motion capture
measures the velocity), not with gravity alone: in a dash
at thrust ~ weight |f| stays near g while its direction follows the thrust, which the plain
filter would take for a level attitude. Yaw comes from gyro integration only, unless a
motion-capture attitude is valid. At power-up the robot rests for ``alignment_time``: the gyro
bias is the mean rate and the tilt is that of the mean specific force (coarse alignment); a
sample off g beyond ``accel_gate`` (a fall, a landing's bounce) restarts it, so ``aligned``
comes ``alignment_time`` after the robot last moved.
``aligned`` is 0 until then, 1 from the first step that runs the filters: wired to the flight
controllers' ``estimate_ready`` it holds them disarmed while the robot must rest.

Position: a linear Kalman filter on x = (p, v, b_a) (world position and velocity, accelerometer
bias in B), the attitude taken from the filter above:
    a_W = R_hat (f - b_a) - g Z_W;  p+ = p + v h + a_W h^2/2;  v+ = v + a_W h;  b_a+ = b_a
corrected by sequential scalar updates: barometer altitude (p_z), optical-flow velocity
(R_hat^T v, x and y, while valid), ToF height (range R22 = p_z over flat ground, while the flow is
valid) and motion-capture position (p - v latency, while valid). The tuning comes from the
sensor figures of the robot card ("sensors" section), where each value is derived.

Both filters, the measurement rows and the outputs are written once in CasADi
(``estimator_step``) and run as one compiled C call per step (``components.codegen``) on the
filter state ``FILTER``, the component's own input and output arrays and the constants
``CONSTANTS``. The coarse alignment and the
snap to the first motion-capture pose stay in Python and write the filter state.
"""
from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np

from components import ranges
from components.card import robot
from components.base import INPUT, Component, Input, Output, Parameter, StateOutput, model_of
from components.codegen import ComponentStep
from components.law import Guard, Law
from components.layout import Layout, pack, port_layout, size, slices, split
from components.models.frames import (euler_zxy, from_euler_zxy, matrix_rows, rotation,
                                      tilt_from_gravity, turned, vee, yaw_of)
from components.models.noise import range_noise_std, white_sigma

POS, VEL, BIAS = slice(0, 3), slice(3, 6), slice(6, 9)  # Kalman state blocks
FILTER: Layout = (("q", 4), ("gyro_bias", 3), ("accel_reference", 3),
                  ("acceleration", 3), ("velocity_before", 3), ("x", 9),
                  ("P", 81))  # P column-major
CONSTANTS: Layout = (("h", 1), ("gravity", 1), ("attitude_gain", 1), ("bias_gain", 1),
                     ("mocap_weight", 1), ("accel_gate", 1), ("latency", 1),
                     ("velocity_walk", 1), ("bias_walk", 1), ("baro_variance", 1),
                     ("use_barometer", 1), ("flow_sigma", 1), ("range_noise_model", 4),
                     ("mocap_variance", 1), ("attitude_update", 1), ("accel_smoothing", 1))
Q, GYRO_BIAS, ACCEL_REFERENCE, ACCELERATION, VELOCITY_BEFORE, KALMAN_X, KALMAN_P = \
    slices(FILTER).values()
CONSTANT_AT = {name: part.start for name, part in slices(CONSTANTS).items()}


# ----- attitude: Mahony explicit complementary filter ------------------------------------------
def _smoothed(previous: ca.SX, sample: ca.SX, c: dict) -> ca.SX:
    """First-order low-pass: y+ = y + alpha (x - y), alpha = h / (tau + h)."""
    return previous + c["accel_smoothing"] * (sample - previous)


def _attitude(f: dict, u: dict, c: dict) -> tuple[ca.SX, ...]:
    """(q, b_hat, rates, v, a_hat) after h; q and b_hat unchanged while attitude_update is 0."""
    R, rates = rotation(f["q"]), u["gyro"] - f["gyro_bias"]
    accel = _smoothed(f["accel_reference"], u["accel"], c)
    velocity = f["x"][VEL]
    # a_hat only while a velocity is measured (flow or mocap): unaided, the Kalman velocity
    # integrates the attitude error itself and would cancel the correction
    aided = ca.logic_or(u["flow_valid"] > 0.5, u["mocap_valid"] > 0.5)
    change = ca.if_else(ca.logic_and(aided, c["h"] > 0),
                        (velocity - f["velocity_before"]) / ca.fmax(c["h"], 1e-9), 0)
    acceleration = _smoothed(f["acceleration"], change, c)
    expected = acceleration + ca.vertcat(0, 0, c["gravity"])  # s = a_hat + g Z_W
    norm, expected_norm = ca.norm_2(accel), ca.norm_2(expected)
    referenced = ca.fabs(norm - expected_norm) <= c["accel_gate"] * c["gravity"]
    v_hat = R.T @ expected / expected_norm
    error = ca.if_else(referenced, ca.cross(accel / norm, v_hat), 0)  # e = v x v_hat
    # motion capture, against the estimate of latency ago, R exp(-[w] latency): to first order
    # the error from it is the error from R plus w latency
    relative = R.T @ rotation(u["mocap_quaternion"])
    mocap = 0.5 * vee(relative - relative.T) + c["latency"] * rates  # vex(P_a(R^T R_mocap))
    error += ca.if_else(u["mocap_valid"] > 0.5, c["mocap_weight"] * mocap, 0)
    h, updating = c["h"], c["attitude_update"] > 0.5
    bias = f["gyro_bias"] - c["bias_gain"] * h * error  # b' = -k_I e
    q_next = ca.vertcat(*turned(ca.vertsplit(f["q"]), ca.vertsplit(
        h * (rates + c["attitude_gain"] * error))))  # R' = R [w + k_P e]x
    return (ca.if_else(updating, q_next, f["q"]),
            ca.if_else(updating, bias, f["gyro_bias"]), rates, accel, acceleration)


# ----- position: Kalman filter ---------------------------------------------------------------
def _predict(x: ca.SX, P: ca.SX, R: ca.SX, accel: ca.SX, c: dict) -> tuple[ca.SX, ca.SX]:
    """a_W = R (f - b_a) - g Z_W; p+ = p + v h + a_W h^2/2, v+ = v + a_W h; P+ = F P F^T + Q."""
    h = c["h"]
    a_world = R @ (accel - x[BIAS]) - ca.vertcat(0, 0, c["gravity"])
    x = ca.vertcat(x[POS] + h * x[VEL] + 0.5 * h * h * a_world, x[VEL] + h * a_world, x[BIAS])
    F = ca.SX.eye(9)
    F[POS, VEL] = h * ca.SX.eye(3)
    F[POS, BIAS] = -0.5 * h * h * R
    F[VEL, BIAS] = -h * R
    q, Q = c["velocity_walk"] ** 2, ca.SX.zeros(9, 9)
    for axis in range(3):  # white acceleration per axis: q [h^3/3, h^2/2; h^2/2, h]; bias walk
        Q[axis, axis], Q[3 + axis, 3 + axis] = q * h ** 3 / 3, q * h
        Q[axis, 3 + axis] = Q[3 + axis, axis] = q * h ** 2 / 2
        Q[6 + axis, 6 + axis] = c["bias_walk"] ** 2 * h
    return x, F @ P @ F.T + Q


def _measurements(u: dict, c: dict, R: ca.SX) -> list[tuple[ca.SX, ca.SX, ca.SX, ca.SX]]:
    """(H, z, variance, 1 to fuse) of each scalar row, in order: barometer altitude p_z,
    optical-flow velocity (R^T v)_x and (R^T v)_y and ToF height (range R22 over flat ground)
    while the flow is valid, motion-capture position p - v latency per axis while tracking."""
    def row(position=(0, 0, 0), velocity=(0, 0, 0)) -> ca.SX:
        return ca.vertcat(*position, *velocity, 0, 0, 0)
    unit = [tuple(float(i == j) for j in range(3)) for i in range(3)]
    flow = ca.if_else(u["flow_valid"] > 0.5, 1, 0)
    tracking = ca.if_else(u["mocap_valid"] > 0.5, 1, 0)
    distance, r22 = u["flow_height"], R[2, 2]
    flow_variance = (c["flow_sigma"] * distance) ** 2
    height_std = range_noise_std(distance, *ca.vertsplit(c["range_noise_model"])) * r22
    rows = [(row(unit[2]), u["baro_altitude"], c["baro_variance"], c["use_barometer"]),
            (row(velocity=ca.vertsplit(R[:, 0])), u["flow_velocity"][0], flow_variance, flow),
            (row(velocity=ca.vertsplit(R[:, 1])), u["flow_velocity"][1], flow_variance, flow),
            (row(unit[2]), distance * r22, height_std ** 2, flow)]
    return rows + [(row(unit[i], tuple(-c["latency"] * e for e in unit[i])),
                    u["mocap_position"][i], c["mocap_variance"], tracking) for i in range(3)]


def _update(x: ca.SX, P: ca.SX, H: ca.SX, z: ca.SX, variance: ca.SX, active: ca.SX
            ) -> tuple[ca.SX, ca.SX]:
    """Scalar update z = H x + noise, applied only when active is 1."""
    PH = P @ H
    gain = active * PH / (ca.dot(H, PH) + variance + (1 - active))
    return x + gain * (z - ca.dot(H, x)), P - gain @ PH.T


def _outputs(q: ca.SX, x: ca.SX, P: ca.SX, rates: ca.SX, aligned: ca.SX) -> ca.SX:
    """The outputs, in their declared order."""
    std = ca.sqrt(ca.diag(P))
    euler = euler_zxy(matrix_rows(ca.vertsplit(q)))
    return ca.vertcat(x[POS], x[VEL], q, *euler, rates, std[POS], std[VEL], aligned)


@functools.lru_cache(maxsize=1)
def estimator_step() -> ca.Function:
    """One step: attitude, then Kalman prediction and the sequential gated scalar updates.

    (filter state, inputs, constants) -> (filter state, outputs), laid out as ``FILTER``, the
    declared inputs (``INPUTS``), ``CONSTANTS`` and the declared outputs.
    """
    state, inputs, constants = (ca.SX.sym(name, size(layout)) for name, layout in
                                (("state", FILTER), ("u", INPUTS), ("c", CONSTANTS)))
    f, u, c = split(state, FILTER), split(inputs, INPUTS), split(constants, CONSTANTS)
    q, bias, rates, accel_reference, acceleration = _attitude(f, u, c)
    velocity_before = f["x"][VEL]
    R = rotation(q)
    x, P = _predict(f["x"], ca.reshape(f["P"], 9, 9), R, u["accel"], c)
    for H, z, variance, active in _measurements(u, c, R):
        x, P = _update(x, P, H, z, variance, active)
    P = 0.5 * (P + P.T)
    return ca.Function("estimator_step", [state, inputs, constants],
                       [ca.vertcat(q, bias, accel_reference, acceleration, velocity_before, x,
                                   ca.vec(P)),
                        _outputs(q, x, P, rates, c["attitude_update"])])


@functools.lru_cache(maxsize=1)
def estimator_outputs() -> ca.Function:
    """The outputs of a filter state, body rates and the aligned flag (at initialisation)."""
    state, rates, aligned = (ca.SX.sym("state", size(FILTER)), ca.SX.sym("rates", 3),
                             ca.SX.sym("aligned"))
    f = split(state, FILTER)
    return ca.Function("estimator_outputs", [state, rates, aligned],
                       [_outputs(f["q"], f["x"], ca.reshape(f["P"], 9, 9), rates, aligned)])


# The filter's measurement noises: a zero one would divide by a zero innovation variance.
FUSED_NOISE = ranges.above(0.0, "a fused measurement's noise: the update divides by its variance")


class Estimator(Component):
    """Attitude, position and velocity of the robot from its sensors (see the module docstring).

    Rates: one IMU sample per step (wire the IMU at the estimator's rate). The barometer is
    fused every step (its held 8 Hz conversions weighed as such in ``baro_noise``); the optical
    flow and the ToF height while ``flow_valid``; motion capture while ``mocap_valid`` (which
    stays 0 when no motion capture is wired: on-board sensors only). On the first valid
    motion-capture sample the pose snaps to it. A motion capture slower than the estimator has
    each held sample fused more than once: inflate ``mocap_position_noise`` by the square root
    of the rate ratio. A scenario that starts in flight sets ``alignment_time`` to 0 (the
    alignment needs the robot at rest). No output feeds an input through.
    """

    model_gravity = Parameter(robot.STANDARD_GRAVITY, description=model_of("gravity"))
    alignment_time = Parameter(robot.ALIGNMENT_TIME)
    initial_position = Parameter((0.0, 0.0, 0.0), "m", "start position in W",
                                 valid=ranges.COORDINATE)
    initial_yaw = Parameter(0.0, "rad", "start heading (no magnetometer on board)",
                            valid=ranges.ANGLE)
    attitude_gain = Parameter(robot.ATTITUDE_GAIN)
    gyro_bias_gain = Parameter(robot.GYRO_BIAS_GAIN)
    mocap_attitude_weight = Parameter(robot.MOCAP_ATTITUDE_WEIGHT)
    accel_gate = Parameter(robot.ACCEL_GATE)
    accel_filter_time = Parameter(robot.ACCEL_REFERENCE_FILTER_TIME)
    velocity_walk = Parameter(robot.VELOCITY_PROCESS_DENSITY)
    accel_bias_walk = Parameter(robot.ACCEL_BIAS_PROCESS_WALK)
    accel_bias_std = Parameter(robot.ACCEL_TURN_ON_BIAS, description="initial bias uncertainty")
    initial_position_std = Parameter(robot.INITIAL_POSITION_STD)
    initial_velocity_std = Parameter(robot.INITIAL_VELOCITY_STD)
    use_barometer = Parameter(True, "", "fuse baro_altitude (false when none is wired)")
    baro_noise = Parameter(robot.BARO_ALTITUDE_NOISE)
    flow_noise_density = Parameter(robot.FLOW_NOISE_DENSITY, valid=FUSED_NOISE)
    range_noise_model = Parameter(robot.RANGE_NOISE_MODEL)
    mocap_position_noise = Parameter(robot.MOCAP_POSITION_NOISE, valid=FUSED_NOISE)
    mocap_latency = Parameter(robot.MOCAP_LATENCY, description="motion-capture delay compensated")

    gyro = Input((0.0, 0.0, 0.0), "rad/s", "measured angular velocity in B")
    accel = Input((0.0, 0.0, 0.0), "m/s2", "measured specific force in B")
    baro_altitude = Input(0.0, "m", "barometer altitude")
    flow_velocity = Input((0.0, 0.0), "m/s", "optical-flow velocity along X_B, Y_B")
    flow_height = Input(0.0, "m", "ToF range along -Z_B")
    flow_valid = Input(0.0, "1", "1 while the flow module measures")
    mocap_position = Input((0.0, 0.0, 0.0), "m", "motion-capture position in W")
    mocap_quaternion = Input((1.0, 0.0, 0.0, 0.0), "1", "motion-capture attitude B to W")
    mocap_valid = Input(0.0, "1", "1 while motion capture tracks (0: not wired)")

    position = Output((0.0, 0.0, 0.0), "m", "estimated centre of mass in W")
    velocity = Output((0.0, 0.0, 0.0), "m/s", "estimated velocity in W")
    quaternion = Output((1.0, 0.0, 0.0, 0.0), "1", "estimated attitude B to W (w, x, y, z)")
    roll = Output(0.0, "rad", "Z-X-Y Euler roll")
    pitch = Output(0.0, "rad", "Z-X-Y Euler pitch")
    yaw = Output(0.0, "rad", "Z-X-Y Euler yaw")
    body_rates = Output((0.0, 0.0, 0.0), "rad/s", "bias-corrected gyro")
    position_std = Output((0.0, 0.0, 0.0), "m", "sqrt of the position covariance diagonal")
    velocity_std = Output((0.0, 0.0, 0.0), "m/s", "sqrt of the velocity covariance diagonal")
    aligned = StateOutput(0.0, "1", "0 while the coarse alignment runs (the robot must rest), "
                          "then 1")

    def setup(self, t0: float) -> None:
        """Filter state at its start, the compiled step, the alignment accumulators."""
        std = np.repeat([self.initial_position_std, self.initial_velocity_std,
                         self.accel_bias_std], 3)
        self._filter = np.zeros(size(FILTER))
        self._filter[KALMAN_X][POS] = self.initial_position
        self._filter[ACCEL_REFERENCE] = (0.0, 0.0, self.model_gravity)  # level until measured
        self._covariance[:] = np.diag(np.square(std))
        self._reset(np.array(from_euler_zxy(0.0, 0.0, self.initial_yaw)))
        self._constants = pack(CONSTANTS, {
            "h": 0.0, "gravity": self.model_gravity, "attitude_gain": self.attitude_gain,
            "bias_gain": self.gyro_bias_gain, "mocap_weight": self.mocap_attitude_weight,
            "accel_gate": self.accel_gate, "latency": self.mocap_latency,
            "velocity_walk": self.velocity_walk, "bias_walk": self.accel_bias_walk,
            "baro_variance": self.baro_noise ** 2, "use_barometer": float(self.use_barometer),
            "flow_sigma": 0.0, "range_noise_model": self.range_noise_model,
            "mocap_variance": self.mocap_position_noise ** 2, "attitude_update": 0.0,
            "accel_smoothing": 0.0})
        self._step = ComponentStep(estimator_step(), self._filter, self._constants)
        self._gyro, self._accel = self.index("gyro"), self.index("accel")
        self._mocap_p, self._mocap_q, self._mocap_valid = (
            self.index(name) for name in ("mocap_position", "mocap_quaternion", "mocap_valid"))
        self._h_at, self._flow_sigma_at, self._update_at = (
            CONSTANT_AT[name] for name in ("h", "flow_sigma", "attitude_update"))
        self._alignment_time, self._gravity, self._gate = (self.alignment_time, self.model_gravity,
                                                           self.accel_gate)
        self._sums = np.zeros(6)  # gyro and specific force summed over the alignment
        self._samples = 0
        self._elapsed = 0.0
        self._mocap_locked = False
        self._h = 0.0

    def initialize(self) -> None:
        """Attitude from motion capture or the resting specific force; outputs at t0."""
        if not self._lock_on_mocap():
            self._level(self.inputs[self._accel])
        rates = self.inputs[self._gyro] - self._filter[GYRO_BIAS]
        aligned = 1.0 if self._alignment_time <= 0.0 else 0.0  # no alignment: ready at t0
        self.outputs[:] = np.asarray(estimator_outputs()(self._filter, rates, aligned)).ravel()

    def do_step(self, t: float, h: float) -> None:
        """Attitude over h, Kalman prediction over h, then the measurement updates."""
        self._set_step(h)
        self._elapsed += h
        if not self._mocap_locked and self._lock_on_mocap():
            self.law_changed()  # the law's guard on the first valid sample is gone
        aligning = self._elapsed <= self._alignment_time
        if aligning:
            self._align(self.inputs[self._gyro], self.inputs[self._accel])
        elif self._constants[self._update_at] == 0.0:
            self.law_changed()  # the alignment is over: the law is the whole step now
        self._constants[self._update_at] = 0.0 if aligning else 1.0
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law | None:
        """The compiled step over h once a step has run past the alignment (which sums in
        Python, and never comes back), while no first motion-capture sample is to be locked on
        (a guard on mocap_valid, until then)."""
        if self._constants[self._update_at] == 0.0:
            return None
        self._set_step(h)
        return Law(self._step, () if self._mocap_locked else (Guard(self._mocap_valid,
                                                                    high=0.5),))

    def _set_step(self, h: float) -> None:
        """The constants of a step h (kept while h stays)."""
        if h != self._h:
            self._h = self._constants[self._h_at] = h
            self._constants[self._flow_sigma_at] = white_sigma(self.flow_noise_density, h)
            self._constants[CONSTANT_AT["accel_smoothing"]] = h / (self.accel_filter_time + h)

    # views made on access, so that deep copies (get_state) keep them on their buffers
    _covariance = property(lambda self: self._filter[KALMAN_P].reshape(9, 9),
                           doc="P (symmetric, so its column-major storage reads as is)")

    # ----- attitude -----------------------------------------------------------------------
    def _reset(self, q: np.ndarray) -> None:
        """Set the attitude (the bias is kept)."""
        self._filter[Q] = q / math.sqrt(q @ q)

    def _lock_on_mocap(self) -> bool:
        """On the first valid motion-capture sample take its pose; True once locked."""
        if self._mocap_locked or not self.inputs[self._mocap_valid] > 0.5:
            return self._mocap_locked
        self._mocap_locked = True
        self._reset(self.inputs[self._mocap_q])
        self._filter[KALMAN_X][POS] = self.inputs[self._mocap_p]
        P = self._covariance
        P[POS, :] = P[:, POS] = 0.0
        P[POS, POS] = self._constants[CONSTANT_AT["mocap_variance"]] * np.eye(3)
        return True

    def _level(self, accel: np.ndarray) -> None:
        """Roll and pitch from a resting specific force (kept when it is no gravity reference)."""
        if abs(math.sqrt(accel @ accel) - self._gravity) <= self._gate * self._gravity:
            self._reset(tilt_from_gravity(accel, yaw_of(self._filter[Q].tolist())))
            self._filter[ACCEL_REFERENCE] = accel

    def _align(self, gyro: np.ndarray, accel: np.ndarray) -> None:
        """Coarse alignment at rest: bias = mean gyro, tilt from the mean specific force. A
        sample whose specific force is off g beyond the gate is no rest (the robot falls, lands
        or rocks): the alignment starts anew after it, so that it never averages a motion."""
        if abs(math.sqrt(accel @ accel) - self._gravity) > self._gate * self._gravity:
            self._sums[:], self._samples, self._elapsed = 0.0, 0, 0.0
            return
        self._sums[:3] += gyro
        self._sums[3:] += accel
        self._samples += 1
        self._filter[GYRO_BIAS] = self._sums[:3] / self._samples
        if not self._mocap_locked:
            self._level(self._sums[3:] / self._samples)


INPUTS = port_layout(Estimator, INPUT)  # the flat input array, as declared
