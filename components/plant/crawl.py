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

The share, the lag and the outputs are one compiled law (``crawl_law``) in either mode: in table
mode it reads the table too, and is the whole step, which the master fuses with the laws around
it; online, do_step steps pymunk and hands the law the sides' beat means.
"""
from __future__ import annotations

import copy
import functools
import math
from typing import Mapping

import casadi as ca
import numpy as np

from components import ranges
from components.card import robot
from components.base import Component, Input, Parameter, StateOutput
from components.codegen import ComponentStep
from components.documents.errors import Location
from components.law import Law
from components.layout import Layout, pack, port_layout, size, slices, split
from components.models.crawl_model import CrawlSpace, Leg, ModuleMount, Numerics, SideLayout
from components.models.crawl_table import AmplitudeLaws, TableSpec, interpolated, load_table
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
        """Check the inertia; build the side layout, the pymunk engine (online) or the table, and
        the compiled law with its constants."""
        self.check_parameters(self.parameters_view, self.parameter_places())
        self.layout = side_layout(self.parameters_view)
        # drive rows (crawl_model.DRIVE_ROWS) of the side's modules, as indices into inputs
        inputs = np.arange(len(self.inputs))
        rows = [inputs[self.index(name)] for name in DRIVE_INPUTS]
        drive_index = np.array([[row[list(columns)] for row in rows]
                                for columns in SIDE_MODULES])  # (side, row, module)
        online = self.mode == "online"
        self.engine = OnlineEngine(self.layout, self._numerics(), self.max_average_window,
                                   drive_index) if online else None
        table, points, spacing = (np.zeros(0), None, (0.0, 0.0)) if online else self._table()
        layout = crawl_constants(table.size)
        self._constants = pack(layout, {
            "follow": 0.0, "initializing": 0.0, "yaw_track": self.yaw_track, "spacing": spacing,
            "max_frequency": self.table_max_frequency, "table": table})
        self._slots = slices(layout)
        self._state = np.zeros(3)  # share, v, r
        self._sides = np.zeros(7)  # online: (v, front, rear) of the left, the right side; contact
        self._step = ComponentStep(crawl_law(points), self._state, self._sides, self._constants)
        self._grounded = False
        self._ground_index = self.index("on_ground")
        self._follow = {}  # lag factor per step size

    def initialize(self) -> None:
        """Outputs at rest: no traction, no loads until the airframe reports ground; the
        vibration share is the airframe's contact at t0 (0 on the ground, 1 in the air)."""
        self._state[0] = 0.0 if self.inputs[self._ground_index] >= 0.5 else 1.0
        self._constants[self._slots["initializing"]] = 1.0
        self._law(0.0)
        self._constants[self._slots["initializing"]] = 0.0

    def do_step(self, t: float, h: float) -> None:
        """Advance the side models over h (online) and the law: the lagged planar motion and
        share."""
        if self.engine is not None:
            self._advance_online(h)
        self._law(h)

    def step_law(self, h: float) -> Law | None:
        """In table mode the law over h is the whole step (online, pymunk steps in do_step)."""
        if self.engine is not None:
            return None
        self._hold_lag(h)
        return Law(self._step)

    def _advance_online(self, h: float) -> None:
        """Step the side models on the ground (from rest again after a flight) and hand their
        beat means to the law."""
        if self.inputs.item(self._ground_index) < 0.5:
            if self._grounded:
                self.engine.reset()
            self._grounded = False
            return
        self._grounded = True
        sides, touching = self.engine.step(self.inputs, h)
        self._sides[:] = (*sides[0], *sides[1], touching)

    def _law(self, h: float) -> None:
        self._hold_lag(h)
        self._step(self.inputs, self.outputs)

    def _hold_lag(self, h: float) -> None:
        """The law's lag factor for steps of h."""
        self._constants[self._slots["follow"]] = self._lag(h)

    def _lag(self, h: float) -> float:
        """The first-order lag's factor 1 - exp(-h / speed_lag) over a step h (cached)."""
        follow = self._follow.get(h)
        if follow is None:
            follow = self._follow[h] = (1.0 - math.exp(-h / self.speed_lag)
                                        if self.speed_lag > 0.0 else 1.0)
        return follow

    # ----- configuration -----------------------------------------------------------------------
    def _table(self) -> tuple[np.ndarray, tuple[int, int], list[float]]:
        """The table (flat), its grid points per axis and their spacing (f_side, f_back)."""
        spec = self._table_spec()
        values = load_table(spec, self.name)
        return values.ravel(), values.shape[:2], [float(axis[1] - axis[0]) for axis in spec.grid()]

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


def crawl_constants(table: int) -> Layout:
    """The crawl law's constants: the lag's factor over the step, 1 while initialising, the yaw
    track, the table's grid spacing (f_side, f_back) and reach, and the table (flat; none
    online)."""
    return (("follow", 1), ("initializing", 1), ("yaw_track", 1), ("spacing", 2),
            ("max_frequency", 1), ("table", table))


@functools.lru_cache(maxsize=None)
def crawl_law(points: tuple[int, int] | None) -> ca.Function:
    """(state (share, v, r), inputs, sides, constants) -> (state, outputs) over a step, as the
    module docstring writes them: the share follows the airframe's contact through the lag; in
    the air (and at t0) the outputs and the lag states rest at zero; on the ground the planar
    motion of the two sides, lagged. The sides are the table's at the modules' frequencies
    (``points``: its grid, ``crawl_table.interpolated``; always in contact), or given (None:
    online, ``sides`` as do_step writes them)."""
    state, inputs = ca.MX.sym("state", 3), ca.MX.sym("inputs", size(_INPUTS))
    sides = ca.MX.sym("sides", 7)
    table = 0 if points is None else points[0] * points[1] * 3
    constants = ca.MX.sym("constants", size(crawl_constants(table)))
    c, u = split(constants, crawl_constants(table)), split(inputs, _INPUTS)
    share, speed, yaw = ca.vertsplit(state)
    follow = c["follow"]
    airborne = u["on_ground"] < 0.5
    share = share + follow * (ca.if_else(airborne, 1.0, 0.0) - share)
    if points is None:
        left, front_left, rear_left, right, front_right, rear_right, touching = \
            ca.vertsplit(sides)
    else:
        frequency = u["frequency"]
        (left, front_left, rear_left), (right, front_right, rear_right) = (
            interpolated(c["table"], points, ca.vertsplit(c["spacing"]), c["max_frequency"],
                         frequency[own], frequency[back]) for own, back in SIDE_MODULES)
        touching = ca.MX(1.0)
    speed = speed + follow * (0.5 * (left + right) - speed)
    yaw = yaw + follow * ((right - left) / c["yaw_track"] - yaw)
    crawling = ca.vertcat(-speed, 0.0, yaw, left, right, speed, yaw, front_left, front_right,
                          rear_left + rear_right, touching, share)
    resting = ca.logic_or(airborne, c["initializing"] > 0.5)
    outputs = ca.if_else(resting, ca.vertcat(ca.DM.zeros(11), share), crawling)
    next_state = ca.if_else(resting, ca.vertcat(share, 0.0, 0.0), ca.vertcat(share, speed, yaw))
    return ca.Function("crawl_law", [state, inputs, sides, constants], [next_state, outputs])


_INPUTS: Layout = port_layout(CrawlContact, "input")
