"""PMW3901 + VL53L1X-class optical-flow module: velocity over ground and range, looking down."""
from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from components.card import robot
from components.base import INPUT, Input, Output, Parameter
from components.codegen import ComponentStep
from components.law import NoiseRows
from components.layout import Layout, pack, port_layout, size, slices, split
from components.models.frames import matrix_rows
from components.models.noise import range_noise_std, white_sigma
from components.sensors.sampled import SampledSensor

CONSTANTS: Layout = (("flow_sigma", 1), ("range_limits", 2), ("max_flow_rate", 1),
                     ("range_noise_model", 4))
NOISE = 3  # per sample: flow x, flow y, range


@functools.lru_cache(maxsize=1)
def optical_flow_step() -> ca.Function:
    """(no state, [p, v, q, w], [n_x, n_y, n_d], constants) -> (no state, [flow velocity,
    height, valid]): the sample of ``OpticalFlow``, zero where it is not valid."""
    state, inputs = ca.SX.sym("state", 0), ca.SX.sym("u", size(INPUTS))
    noise, constants = ca.SX.sym("n", NOISE), ca.SX.sym("c", size(CONSTANTS))
    u, c = split(inputs, INPUTS), split(constants, CONSTANTS)
    (r00, r01, _), (r10, r11, _), (r20, r21, r22) = matrix_rows(ca.vertsplit(u["quaternion"]))
    distance = ca.if_else(r22 > 0.0, u["position"][2] / r22, -1.0)  # d = z / R22
    v_wx, v_wy, v_wz = ca.vertsplit(u["velocity"])
    v_x = v_wx * r00 + v_wy * r10 + v_wz * r20  # (R^T v)_x
    v_y = v_wx * r01 + v_wy * r11 + v_wz * r21  # (R^T v)_y
    w_x, w_y = u["body_rates"][0], u["body_rates"][1]
    flow_x, flow_y = v_x / distance - w_y, v_y / distance + w_x
    shortest, longest, most = c["range_limits"][0], c["range_limits"][1], c["max_flow_rate"]
    valid = ca.logic_and(ca.logic_and(0.0 < distance, shortest <= distance),
                         ca.logic_and(distance <= longest, ca.logic_and(
                             ca.fabs(flow_x) <= most, ca.fabs(flow_y) <= most)))
    measured = distance + range_noise_std(
        distance, *ca.vertsplit(c["range_noise_model"])) * noise[2]
    sigma = c["flow_sigma"]
    # (flow + noise, derotated by (w_y, -w_x)) x the measured range
    sample = ca.vertcat((flow_x + sigma * noise[0] + w_y) * measured,
                        (flow_y + sigma * noise[1] - w_x) * measured, measured, 1.0)
    return ca.Function("optical_flow_step", [state, inputs, noise, constants],
                       [state, ca.if_else(valid, sample, ca.DM.zeros(4))])


class OpticalFlow(SampledSensor):
    """Flow camera and ToF range finder at the centre of mass, looking along -Z_B at z = 0.

    What is modelled, per sample (one per step of this component):
    - range along the optical axis d = z / R22 (R22 = Z_B . Z_W); the ToF reads d plus noise of
      Bitcraze's VL53L1X model (a few mm, growing with distance);
    - angular flow rate of the ground as the sensor sees it (Crazyflie's ``mm_flow.c`` model):
      flow_x = v_Bx / d - w_y, flow_y = v_By / d + w_x, plus white noise of density
      ``noise_density`` (rad/s/sqrt(Hz));
    - onboard derotation with the body rates (the true ones: a gyro's 0.1 dps noise is three
      orders of magnitude under the flow noise) and scaling by the measured range:
      flow_velocity = (flow + (w_y, -w_x)) d_measured, so the velocity noise grows with height.
    ``valid`` is 1 only while d is inside [min_range, max_range], the sensor faces the ground
    (R22 > 0) and the raw flow stays under ``max_flow_rate`` (the PMW3901 loses track beyond);
    otherwise valid is 0 and flow_velocity and height are zeroed. A sample draws three values
    (flow x, flow y, range), valid or not, and runs as one compiled C call
    (``optical_flow_step``). Left out: texture and light dependence, the lever arm of a mount
    away from the centre of mass, the sensor's own frame clock.
    """

    noise_density = Parameter(robot.FLOW_NOISE_DENSITY)
    max_flow_rate = Parameter(robot.FLOW_MAX_RATE)
    min_range = Parameter(robot.FLOW_MIN_RANGE)
    max_range = Parameter(robot.FLOW_MAX_RANGE)
    range_noise_model = Parameter(robot.RANGE_NOISE_MODEL)

    position = Input((0.0, 0.0, 0.0), "m", "true centre of mass in W")
    velocity = Input((0.0, 0.0, 0.0), "m/s", "true velocity in W")
    quaternion = Input((1.0, 0.0, 0.0, 0.0), "1", "true attitude B to W (w, x, y, z)")
    body_rates = Input((0.0, 0.0, 0.0), "rad/s", "true angular velocity in B")
    flow_velocity = Output((0.0, 0.0), "m/s", "velocity over ground along X_B, Y_B (0 if invalid)")
    height = Output(0.0, "m", "ToF range along -Z_B (0 if invalid)")
    valid = Output(0.0, "1", "1 while the module measures")

    def setup(self, t0: float) -> None:
        """The limits and the range-noise model as the law's constants; the noise rows."""
        self._constants = pack(CONSTANTS, {
            "flow_sigma": 0.0, "range_limits": (self.min_range, self.max_range),
            "max_flow_rate": self.max_flow_rate, "range_noise_model": self.range_noise_model})
        self._flow_sigma = slices(CONSTANTS)["flow_sigma"]
        self._noise = NoiseRows(self.rng, NOISE)
        self._step = ComponentStep(optical_flow_step(), np.zeros(0), self._noise.current,
                                   self._constants)

    def set_step(self, h: float) -> None:
        """Flow-rate noise of a sample period h."""
        self._constants[self._flow_sigma] = white_sigma(self.noise_density, h)


INPUTS = port_layout(OpticalFlow, INPUT)  # the flat input array, as declared
