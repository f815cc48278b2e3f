"""PMW3901 + VL53L1X-class optical-flow module: velocity over ground and range, looking down."""
from __future__ import annotations

from components.card import robot
from components.base import Input, Output, Parameter
from components.models.frames import matrix_rows
from components.models.noise import NormalStream, range_noise_std, white_sigma
from components.sensors.sampled import SampledSensor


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
    otherwise valid is 0 and flow_velocity and height are zeroed. Left out: texture and light
    dependence, the lever arm of a mount away from the centre of mass, the sensor's own frame clock.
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
        """Port indices for the sampling arithmetic, the noise stream, the limits."""
        self._velocity, self._quaternion, self._rates = (
            self.index(name) for name in ("velocity", "quaternion", "body_rates"))
        self._flow_x = self.index("flow_velocity").start
        self._height, self._valid = self.index("height"), self.index("valid")
        self._range_limits = (self.min_range, self.max_range)
        self._max_rate, self._range_model = self.max_flow_rate, tuple(self.range_noise_model)
        self._normal = NormalStream(self.rng)

    def set_step(self, h: float) -> None:
        """Flow-rate noise of a sample period h."""
        self._flow_sigma = white_sigma(self.noise_density, h)

    def sample(self) -> None:
        """Range, flow, validity; derotated, range-scaled flow velocity."""
        noise_x, noise_y, noise_range = self._normal.take(3)  # every sample
        inputs, outputs = self.inputs.tolist(), self.outputs
        (r00, r01, _), (r10, r11, _), (r20, r21, r22) = matrix_rows(inputs[self._quaternion])
        distance = inputs[2] / r22 if r22 > 0.0 else -1.0
        shortest, longest = self._range_limits
        if not (0.0 < distance and shortest <= distance <= longest):
            self._invalid()
            return
        v_wx, v_wy, v_wz = inputs[self._velocity]
        v_x = v_wx * r00 + v_wy * r10 + v_wz * r20  # (R^T v)_x
        v_y = v_wx * r01 + v_wy * r11 + v_wz * r21  # (R^T v)_y
        w_x, w_y, _ = inputs[self._rates]
        flow_x, flow_y = v_x / distance - w_y, v_y / distance + w_x
        if not (abs(flow_x) <= self._max_rate and abs(flow_y) <= self._max_rate):
            self._invalid()
            return
        flow, height, valid = self._flow_x, self._height, self._valid
        measured = distance + range_noise_std(distance, *self._range_model) * noise_range
        # (flow + noise, derotated by (w_y, -w_x)) x the measured range
        outputs[flow] = (flow_x + self._flow_sigma * noise_x + w_y) * measured
        outputs[flow + 1] = (flow_y + self._flow_sigma * noise_y - w_x) * measured
        outputs[height] = measured
        outputs[valid] = 1.0

    def _invalid(self) -> None:
        """No measurement: flow, height and valid read 0."""
        outputs, flow = self.outputs, self._flow_x
        outputs[flow] = outputs[flow + 1] = outputs[self._height] = outputs[self._valid] = 0.0
