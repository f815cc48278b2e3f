"""Vibration-driven crawling on the elastic passive legs (docs/robot.md sections 5 and 8).

The wing vibration of the left and right modules shakes the body on its legs; the legs, inclined
backward by beta and stiffer along than across, turn the shaking into a stick-slip gait forward.
``crawl_model`` resolves it in two side-view pymunk models, one per front leg (each with half of
the body, half of the rear leg and half of the back module's force). This component steps them
and hands the airframe, the only owner of the body's pose, the traction targets:

    v = (v_L + v_R) / 2,   r = (v_R - v_L) / b_eff        planar motion of the two sides
    v' = (v_target - v) / tau,  r' likewise               short first-order lag tau
    traction_velocity = (-v, 0),  traction_yaw_rate = r   forward crawling is along -X_B

(``traction_velocity[1]`` in FMI's 1-based naming, index 0 here, is the X_B part.) The left
front leg is under the left module (-L cos a, -L sin a), the right under the right module
(+Y_B), so a faster right side turns the robot counter-clockwise (r > 0 about Z_W). v_L, v_R
are each side's forward speed averaged over the last beat period of its fastest module.

Vibration routing, one physical path in every mode: the modules' vibration (radial at f, lift
swing at 2f) always goes from the actuator to the airframe, scaled there by this component's
``vibration_share``. On the ground the legs carry the shaking into the feet, where the side
models resolve it; their traction is the rigid body's response to it, so the airframe takes
none of the vibration itself (share 0; taking it as well, its own feet would turn the same
shaking into a second, cruder stick-slip crawl: 0.016 cm/s backward at drives below the
gait's onset). In the air nothing resolves it but the body, which takes all of it (share 1).
Between, the share follows the airframe's contact through the same first-order lag as the
planar motion (one beat at the drive limit, ``speed_lag``): at lift-off the vibration reaches
the body over a beat, as the side models' beat means fade, and at touch-down it hands back to
the feet the same way, so the forcing never jumps.

Forcing of the side models, rebuilt at the pymunk step from the inputs held over the
communication step: theta(t') = crank_angle + 2 pi f (t' - t); radial A1 sin(theta + phase1)
projected on the side plane, lift + A2 sin(2 theta + phase2) vertical.

Ground-mode drive limit: docs/robot.md's "half the hover throttle" is read as half the hover
flapping frequency, GROUND_MAX_FREQUENCY = 8.64 Hz (throttle 0.353); the literal throttle 0.277
flaps at 4.5 Hz, where the side model does not move at all (robot card, crawl section).

Modes: "online" steps pymunk (1e-4 s) inside do_step; "table" interpolates the side speed
over (f_side, f_back) precomputed by the same side model at steady state (``crawl_table``;
built once and cached on disk), far faster for long runs (``benchmarks/crawl_speed.py``
measures both). While ``on_ground`` is
0 the outputs are zero and the side models start again from rest at the next touchdown.
get_state/set_state are the base class's deep copy, pymunk space included: a restored run
continues bitwise as the original.
"""
from __future__ import annotations

import copy
import math
from typing import Mapping

import numpy as np

from components import ranges
from components.card import robot
from components.base import Component, Input, Parameter, StateOutput
from components.documents.errors import Location
from components.models.crawl_model import CrawlSpace, Leg, ModuleMount, Numerics, SideLayout
from components.models.crawl_table import AmplitudeLaws, CrawlTable, TableSpec
from components.models.inertia import check_inertia

MODES = ("online", "table")
SIDE_MODULES = ((1, 0), (2, 0))  # actuator columns of the left and right side: own, back
DRIVE_INPUTS = ("frequency", "crank_angle", "lift", "vibration_amplitude",
                "fluctuation_amplitude")  # crawl_model.DRIVE_ROWS
_ZEROS = (0.0, 0.0, 0.0)


class CrawlContact(Component):
    """Crawl on the wing vibration: side-view pymunk leg models -> traction targets."""

    mode = Parameter("online", "", 'side model: "online" (pymunk in do_step) or "table"',
                     valid=ranges.one_of(*MODES))
    gravity = Parameter(robot.STANDARD_GRAVITY, physical=True,
                        valid=ranges.above(0.0, "the legs carry the weight; their damping "
                                                "divides by g"))
    mass = Parameter(robot.MASS, physical=True)
    inertia = Parameter(robot.INERTIA, description="inertia tensor about the centre of mass in B "
                        "(row-major); the side model turns about Y_B with I_yy", physical=True)
    arm_length = Parameter(robot.ARM_LENGTH, physical=True)
    arm_angle = Parameter(robot.ARM_ANGLE, physical=True)
    module_height = Parameter(robot.MODULE_HEIGHT, physical=True)
    leg_height = Parameter(robot.LEG_HEIGHT, physical=True)
    rear_leg_raise = Parameter(robot.REAR_LEG_RAISE, physical=True)
    leg_inclination = Parameter(robot.CRAWL_LEG_INCLINATION, physical=True)
    hip_height = Parameter(robot.CRAWL_HIP_HEIGHT, physical=True)
    force_height = Parameter(robot.CRAWL_FORCE_HEIGHT, physical=True)
    front_axial_stiffness = Parameter(robot.FRONT_LEG_AXIAL_STIFFNESS, physical=True)
    front_bending_stiffness = Parameter(robot.FRONT_LEG_BENDING_STIFFNESS, physical=True)
    rear_axial_stiffness = Parameter(robot.REAR_LEG_AXIAL_STIFFNESS, physical=True)
    rear_bending_stiffness = Parameter(robot.REAR_LEG_BENDING_STIFFNESS, physical=True)
    support_damping_ratio = Parameter(robot.LEG_SUPPORT_DAMPING_RATIO, physical=True)
    rod_damping_ratio = Parameter(robot.LEG_ROD_DAMPING_RATIO, physical=True)
    front_foot_mass = Parameter(robot.FRONT_FOOT_MASS, physical=True)
    rear_foot_mass = Parameter(robot.REAR_FOOT_MASS, physical=True)
    foot_radius = Parameter(robot.CRAWL_FOOT_RADIUS, physical=True)
    friction_coefficient = Parameter(robot.FRICTION_COEFFICIENT, physical=True)
    inertial_vibration_phase = Parameter(robot.INERTIAL_VIBRATION_PHASE, physical=True)
    aero_vibration_phase = Parameter(robot.AERO_VIBRATION_PHASE, physical=True)
    lift_per_hz = Parameter(robot.LIFT_PER_HZ, description="table mode: k_F (as the actuator)",
                            physical=True)
    inertial_vibration = Parameter(robot.INERTIAL_VIBRATION_PER_HZ2,
                                   description="table mode: A1 / f^2 (as the actuator)",
                                   physical=True)
    aero_vibration = Parameter(robot.AERO_VIBRATION_PER_HZ2,
                               description="table mode: A2 / f^2 (as the actuator)", physical=True)
    pymunk_step = Parameter(robot.CRAWL_STEP)
    solver_iterations = Parameter(robot.CRAWL_SOLVER_ITERATIONS)
    collision_slop = Parameter(robot.CRAWL_COLLISION_SLOP)
    sample_interval = Parameter(robot.CRAWL_SAMPLE_INTERVAL)
    max_average_window = Parameter(robot.CRAWL_MAX_AVERAGE_WINDOW)
    speed_lag = Parameter(robot.CRAWL_SPEED_LAG)
    yaw_track = Parameter(robot.CRAWL_YAW_TRACK)
    table_max_frequency = Parameter(robot.GROUND_MAX_FREQUENCY, description="table grid reaches "
                                    "this on both axes (inputs clipped)")
    table_points = Parameter(robot.CRAWL_TABLE_POINTS)
    table_settle_time = Parameter(robot.CRAWL_TABLE_SETTLE)
    table_average_time = Parameter(robot.CRAWL_TABLE_AVERAGE)

    frequency = Input(_ZEROS, "Hz", "flapping frequency of the back, left, right module")
    crank_angle = Input(_ZEROS, "rad", "crank angle of each module at the step start")
    lift = Input(_ZEROS, "N", "cycle-mean lift of each module")
    vibration_amplitude = Input(_ZEROS, "N", "A1: radial vibration amplitude")
    fluctuation_amplitude = Input(_ZEROS, "N", "A2: lift fluctuation amplitude")
    on_ground = Input(0.0, "1", "1 while the airframe has a foot on the ground")

    traction_velocity = StateOutput((0.0, 0.0), "m/s", "target body velocity along X_B, Y_B")
    traction_yaw_rate = StateOutput(0.0, "rad/s", "target yaw rate about Z_W")
    side_speed = StateOutput((0.0, 0.0), "m/s", "beat-mean forward speed of the left, right side")
    forward_speed = StateOutput(0.0, "m/s", "lagged planar forward speed v (along -X_B)")
    yaw_rate = StateOutput(0.0, "rad/s", "lagged planar yaw rate r (counter-clockwise +)")
    foot_load = StateOutput(_ZEROS, "N", "beat-mean normal load: left front, right front, rear")
    contact = StateOutput(0.0, "1", "1 while a foot of the side models is on their ground")
    vibration_share = StateOutput(1.0, "1", "share of the modules' vibration the airframe's rigid "
                                  "body takes: 0 on the ground, 1 in the air, lagged")

    # ----- life cycle --------------------------------------------------------------------------
    @classmethod
    def check_parameters(cls, parameters: Mapping[str, object],
                         where: Mapping[str, Location]) -> None:
        """Refuse an inertia tensor that is not a body's (components.models.inertia) and feet
        that weigh as much as the side they carry."""
        check_inertia(parameters, where)
        if not side_body_mass(parameters) > 0.0:
            raise where["front_foot_mass"].error(
                "expected feet lighter than their side: a front foot and half the rear foot "
                f"must weigh less than half the mass ({parameters['mass'] / 2.0:g} kg)")

    def setup(self, t0: float) -> None:
        """Check the inertia; build the side layout, the engine of the chosen mode and the index
        arrays."""
        self.check_parameters(self.parameters_view, self.parameter_places())
        self.layout = side_layout(self.parameters_view)
        # drive rows (crawl_model.DRIVE_ROWS) of the side's modules, as indices into inputs
        inputs = np.arange(len(self.inputs))
        rows = [inputs[self.index(name)] for name in DRIVE_INPUTS]
        drive_index = np.array([[row[list(columns)] for row in rows]
                                for columns in SIDE_MODULES])  # (side, row, module)
        self.engine = OnlineEngine(self.layout, self._numerics(), self.max_average_window,
                                   drive_index) if self.mode == "online" else \
            TableEngine(self._table_spec(), self.name, drive_index[:, 0, :])
        self._grounded = False
        self._ground_index = self.index("on_ground")
        self._share_index = self.index("vibration_share")
        self._follow = {}  # lag factor per step size
        self._speed, self._yaw = 0.0, 0.0

    def initialize(self) -> None:
        """Outputs at rest: no traction, no loads until the airframe reports ground; the
        vibration share is the airframe's contact at t0 (0 on the ground, 1 in the air)."""
        self._share = 0.0 if self.inputs[self._ground_index] >= 0.5 else 1.0
        self._rest()

    def do_step(self, t: float, h: float) -> None:
        """Advance the side models over h and update the lagged planar motion and share."""
        airborne = self.inputs.item(self._ground_index) < 0.5
        self._share += self._lag(h) * (float(airborne) - self._share)
        if airborne:
            if self._grounded:
                self.engine.reset()
            self._grounded = False
            self._rest()
            return
        self._grounded = True
        sides, touching = self.engine.step(self.inputs, h)
        self._publish(sides, touching, h)

    def _lag(self, h: float) -> float:
        """The first-order lag's factor 1 - exp(-h / speed_lag) over a step h (cached)."""
        follow = self._follow.get(h)
        if follow is None:
            follow = self._follow[h] = (1.0 - math.exp(-h / self.speed_lag)
                                        if self.speed_lag > 0.0 else 1.0)
        return follow

    # ----- outputs -----------------------------------------------------------------------------
    def _publish(self, sides: list[list[float]], touching: float, h: float) -> None:
        """Planar motion with its lag (exact for inputs held over h), then every output (in their
        declared order)."""
        (left, front_left, rear_left), (right, front_right, rear_right) = sides
        follow = self._lag(h)
        self._speed += follow * (0.5 * (left + right) - self._speed)
        self._yaw += follow * ((right - left) / self.yaw_track - self._yaw)
        self.outputs[:] = (-self._speed, 0.0, self._yaw, left, right, self._speed, self._yaw,
                           front_left, front_right, rear_left + rear_right, touching, self._share)

    def _rest(self) -> None:
        """Zero outputs and lag states: nothing crawls off the ground."""
        self.outputs[:] = 0.0
        self.outputs[self._share_index] = self._share
        self._speed, self._yaw = 0.0, 0.0

    # ----- configuration -----------------------------------------------------------------------
    def _numerics(self) -> Numerics:
        return Numerics(self.pymunk_step, self.solver_iterations, self.collision_slop,
                        self.sample_interval)

    def _table_spec(self) -> TableSpec:
        laws = AmplitudeLaws(self.lift_per_hz, self.inertial_vibration, self.aero_vibration)
        return TableSpec(self.layout, laws, self.table_max_frequency, tuple(self.table_points),
                         self.table_settle_time, self.table_average_time, self._numerics())


class OnlineEngine:
    """Both side models in one pymunk space, stepped inside do_step on the drive rows at
    ``drive_index`` (side, row, module) of the component's inputs."""

    def __init__(self, layout: SideLayout, numerics: Numerics, max_window: float,
                 drive_index: np.ndarray) -> None:
        self.max_window, self.drive_index = max_window, drive_index
        self._rest = CrawlSpace([layout, layout], numerics,
                                history_time=max_window + numerics.sample_interval, spacing=0.0)
        self.reset()

    def reset(self) -> None:
        """Back to the settled rest state."""
        self.space = copy.deepcopy(self._rest)

    def step(self, inputs: np.ndarray, h: float) -> tuple[list[list[float]], float]:
        """Per side (speed, front load, rear load) over its last beat, and the contact flag."""
        drives = inputs[self.drive_index]
        self.space.advance(drives, h)
        windows = [self._beat_window(max(side)) for side in drives[:, 0, :].tolist()]
        history = self.space.history
        return history.means(windows).tolist(), float(history.take_touching().max())

    def _beat_window(self, fastest: float) -> float:
        """One beat period of the fastest module, at most ``max_window``."""
        return 1.0 / fastest if fastest > 1.0 / self.max_window else self.max_window


class TableEngine:
    """The side speed and loads interpolated in the precomputed steady-state table, at the
    frequencies at ``frequency_index`` (side: own module, back module) of the inputs."""

    def __init__(self, spec: TableSpec, owner: str, frequency_index: np.ndarray) -> None:
        self.table = CrawlTable(spec, owner)
        self.frequency_index = [tuple(side) for side in frequency_index.tolist()]
        self._frequencies, self._values = None, None

    def reset(self) -> None:
        """Nothing to reset: the table has no state."""

    def step(self, inputs: np.ndarray, h: float) -> tuple[list[list[float]], float]:
        """Per side (speed, front load, rear load) at its frequencies; always in contact.

        The interpolation is skipped while the frequencies stay exactly the same.
        """
        frequencies = [(inputs.item(side), inputs.item(back))
                       for side, back in self.frequency_index]
        if frequencies != self._frequencies:
            self._frequencies = frequencies
            self._values = [self.table(f_side, f_back) for f_side, f_back in frequencies]
        return self._values, 1.0


def side_layout(p: Mapping[str, object]) -> SideLayout:
    """The side model of CrawlContact parameters ``p`` (both sides share it).

    Static loads (moment balance about the centre of mass, feet at s = L cos a and -L): the
    rear leg carries W L cos a / (L cos a + L) = W / 3, each front leg (W - N_rear) / 2 = W / 3.
    A side has one front leg and half the rear leg; damping c = 2 zeta sqrt(k N / g).
    """
    g, weight = p["gravity"], p["mass"] * p["gravity"]
    s_front, s_rear = p["arm_length"] * math.cos(p["arm_angle"]), -p["arm_length"]
    z_front = p["module_height"] - p["leg_height"]
    rear_load = weight * s_front / (s_front - s_rear) / 2.0  # this side's half
    front_load = (weight - 2.0 * rear_load) / 2.0
    hip = p["hip_height"]
    front = _leg(p, (s_front + (hip - z_front) * math.tan(p["leg_inclination"]), hip),
                 (s_front, z_front), "front", front_load / g, share=1.0)
    rear = _leg(p, (s_rear, hip), (s_rear, z_front + p["rear_leg_raise"]), "rear",
                rear_load / g, share=0.5)
    modules = (ModuleMount((s_front, p["force_height"]), math.cos(p["arm_angle"]), 1.0),
               ModuleMount((s_rear, p["force_height"]), -0.5, 0.5))
    return SideLayout(side_body_mass(p), p["inertia"][4] / 2.0, front, rear, modules, g,
                      p["inertial_vibration_phase"], p["aero_vibration_phase"])


def side_body_mass(p: Mapping[str, object]) -> float:
    """The body's part of one side's mass: half the robot less the side's feet (its front foot
    and half the shared rear foot, as _leg shares them)."""
    return p["mass"] / 2.0 - p["front_foot_mass"] - 0.5 * p["rear_foot_mass"]


def _leg(p: Mapping[str, object], hip: tuple[float, float], foot: tuple[float, float],
         which: str, carried: float, share: float) -> Leg:
    """One leg's share of a side: stiffness, damping and foot mass times ``share``."""
    axial = share * p[f"{which}_axial_stiffness"]
    bending = share * p[f"{which}_bending_stiffness"]
    return Leg(hip, foot, axial, bending,
               2.0 * p["support_damping_ratio"] * math.sqrt(axial * carried),
               2.0 * p["rod_damping_ratio"] * math.sqrt(bending * carried),
               share * p[f"{which}_foot_mass"], p["foot_radius"], p["friction_coefficient"])
