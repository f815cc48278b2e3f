"""Ground mode: the path geometry, the path follower, the steering law and the frequency drive."""
from __future__ import annotations

import math

import numpy as np
import pytest

from components.card import robot
from components.plant.actuator import FlappingActuator
from allocation_numbers import throttle_from_frequency
from components.control.ground import GroundController
from components.guidance.ground_path import GroundPath
from components.control.mixer import FrequencyDrive
from components.models.polyline import Polyline, figure_eight

LIMIT = robot.GROUND_MAX_FREQUENCY
H = 0.01
EIGHT_SIZE = (1.5, 0.5)  # m, the default figure-8: half-length, half-width
EIGHT = Polyline(figure_eight(*EIGHT_SIZE, (0.0, 0.0), 400), closed=True)
# Pinned figures of the geometry, the steering law and the drive on the actuator, beside the
# bounds: deterministic, so rel 1e-6 allows rounding-level changes only.
PIN = 1e-6
DRIVE_LIMIT_FREQUENCY = 8.644014732965  # Hz: the ground drive limit (half the hover frequency)


def ready(component, **inputs):
    """A set-up component with the given inputs (by attribute), initialised."""
    component.setup(0.0)
    for name, value in inputs.items():
        setattr(component, name, value)
    component.initialize()
    return component


def gerono_length(half_length: float, half_width: float) -> float:
    """Arc length of x = a sin t, y = w sin 2t by the trapezoid rule on a fine grid."""
    t = np.linspace(0.0, 2.0 * math.pi, 200001)
    speed = np.hypot(half_length * np.cos(t), 2.0 * half_width * np.cos(2.0 * t))
    return float(np.sum((speed[1:] + speed[:-1]) / 2.0 * np.diff(t)))


# ----- polyline -----------------------------------------------------------------------------
def test_open_path_clamps_at_its_ends_and_a_loop_wraps():
    line = Polyline([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]], closed=False)
    assert line.length == pytest.approx(3.0)
    assert line.point_at(-1.0) == pytest.approx([0.0, 0.0])
    assert line.point_at(10.0) == pytest.approx([2.0, 1.0])
    assert line.point_at(2.5) == pytest.approx([2.0, 0.5])
    square = Polyline([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], closed=True)
    assert square.length == pytest.approx(4.0)  # closed back to the first vertex
    assert square.point_at(3.5) == pytest.approx([0.0, 0.5])
    assert square.point_at(4.0 + 1.25) == pytest.approx(square.point_at(1.25))
    assert square.point_at(-0.25) == pytest.approx([0.0, 0.25])


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_projection_beside_a_straight_segment(side):
    line = Polyline([[1.0, 1.0], [4.0, 5.0]], closed=False)  # length 5 along (0.6, 0.8)
    left = np.array([-0.8, 0.6])  # the direction of travel turned counter-clockwise
    point = np.array([1.0, 1.0]) + 2.0 * np.array([0.6, 0.8]) + side * 0.3 * left
    s, offset = line.project(point, near=2.0, reach=10.0)
    assert s == pytest.approx(2.0, abs=1e-12)
    assert offset == pytest.approx(side * 0.3, abs=1e-12)


def test_projection_on_a_loop_is_unwrapped_next_to_the_guess():
    square = Polyline([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], closed=True)
    s, offset = square.project([0.3, -0.1], near=2 * 4.0 + 0.25, reach=0.5)
    assert s == pytest.approx(2 * 4.0 + 0.3)
    assert offset == pytest.approx(-0.1)  # outside a counter-clockwise loop: right of travel
    assert square.project([0.3, 0.0], near=-4.0, reach=0.5)[0] == pytest.approx(-4.0 + 0.3)


@pytest.mark.parametrize("near", [0.0, 0.5])  # in units of the length: the two branches
def test_projection_at_the_figure_eight_crossing_keeps_the_branch_of_the_guess(near):
    vertex = EIGHT.length / 400  # the vertices are ~equally spaced near the centre
    s, offset = EIGHT.project([0.0, 0.0], near=near * EIGHT.length + 0.01, reach=0.1)
    assert s == pytest.approx(near * EIGHT.length, abs=vertex)
    assert offset == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("reach", [0.3, 0.1])
def test_projection_is_the_nearest_foot_within_reach_of_the_guess(reach):
    """Against the rule worked out on every segment of three laps at once, in numpy: each
    segment's point nearest the position (the clamped foot of the perpendicular), the nearest
    of those whose unwrapped arc length lies within reach of the guess."""
    rng = np.random.default_rng(3)
    vertices = figure_eight(*EIGHT_SIZE, (0.0, 0.0), 400)
    starts, edges = vertices, np.roll(vertices, -1, axis=0) - vertices
    lengths = np.hypot(*edges.T)
    for _ in range(40):
        near = rng.uniform(-EIGHT.length, 2.0 * EIGHT.length)
        point = np.array(EIGHT.point_at(near + rng.uniform(-reach, reach))) + rng.normal(0, 0.05, 2)
        along = np.clip(((point - starts) * edges).sum(axis=1) / lengths ** 2, 0.0, 1.0)
        feet = starts + edges * along[:, None]
        arc = np.concatenate([[0.0], np.cumsum(lengths)[:-1]]) + along * lengths
        lap = EIGHT.length * np.floor(near / EIGHT.length)
        arc = np.concatenate([arc + lap + k * EIGHT.length for k in (-1, 0, 1)])
        distance = np.tile(np.hypot(*(feet - point).T), 3)
        within = np.abs(arc - near) <= reach
        s, offset = EIGHT.project(point, near, reach)
        assert abs(offset) == pytest.approx(distance[within].min(), abs=1e-12)
        assert s == pytest.approx(arc[within][np.argmin(distance[within])], abs=1e-12)


def test_figure_eight_tightest_turn_and_length():
    points = figure_eight(*EIGHT_SIZE, (0.0, 0.0), 400)
    a, b, c = points, np.roll(points, -1, axis=0), np.roll(points, -2, axis=0)
    # circumradius of three consecutive vertices: |ab| |bc| |ca| / (2 |ab x bc|)
    ab, bc, ca = b - a, c - b, a - c
    cross = np.abs(ab[:, 0] * bc[:, 1] - ab[:, 1] * bc[:, 0])
    radius = np.linalg.norm(ab, axis=1) * np.linalg.norm(bc, axis=1) * np.linalg.norm(
        ca, axis=1) / (2.0 * np.maximum(cross, 1e-300))
    assert radius.min() == pytest.approx(0.375, abs=0.005)
    assert radius.min() == pytest.approx(0.3755239435876119, rel=PIN)  # the polyline's, m
    # the chords of 400 vertices fall short of the arc by ~ L (pi kappa / n)^2 / 24: < 1 mm
    assert EIGHT.length == pytest.approx(gerono_length(*EIGHT_SIZE), abs=1e-3)
    assert EIGHT.length == pytest.approx(7.74, abs=0.01)
    assert EIGHT.length == pytest.approx(7.741166441415744, rel=PIN)  # the polyline's, m


@pytest.mark.parametrize("vertices", [[[1.0, 2.0]], [[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]],
                                      [1.0, 2.0, 3.0]])
def test_degenerate_paths_are_refused(vertices):
    for closed in (False, True):
        with pytest.raises(ValueError, match="vertices"):
            Polyline(vertices, closed)


# ----- ground path --------------------------------------------------------------------------
def follower(**params) -> GroundPath:
    """A GroundPath set up at t0 = 0."""
    component = GroundPath("path", params)
    component.setup(0.0)
    return component


def walk(path: GroundPath, points) -> None:
    """Step the follower through the points, one per control sample."""
    for k, point in enumerate(points):
        path.position = [*point, 0.0]
        path.do_step(k * H, H)


def test_follower_at_the_crossing_takes_the_branch_that_starts_there():
    path = ready(follower(), position=[0.0, 0.0, 0.0])
    direction = np.array([1.5, 1.0]) / math.hypot(1.5, 1.0)  # (a, 2 w) at t = 0
    # the crossing is an inflection point: the 0.1 m chord points along the tangent
    assert path.target == pytest.approx(path.look_ahead * direction, abs=2e-3)
    assert path.progress == pytest.approx(0.0, abs=1e-9) and path.laps == 0.0
    walk(path, [EIGHT.point_at(s) for s in np.arange(0.0, 0.6, 0.01)])
    assert path.progress == pytest.approx(0.59, abs=1e-6)


def test_two_laps_of_the_figure_eight_are_counted():
    path = ready(follower(), position=[0.0, 0.0, 0.0])
    length = EIGHT.length
    laps = {}
    arc = np.arange(0.01, 2.0 * length + 0.05, 0.01)  # 1 cm per sample, past the crossings
    for s in arc:
        walk(path, [EIGHT.point_at(s)])
        laps[round(s, 2)] = path.laps
        assert abs(path.crosstrack_error) < 1e-9
    assert path.progress == pytest.approx(arc[-1], abs=1e-6)
    assert path.laps == 2.0
    assert laps[round(length - 0.05, 2)] == 0.0 and laps[round(length + 0.05, 2)] == 1.0


def test_open_path_is_done_once_the_look_ahead_reaches_its_end():
    path = ready(follower(shape="polyline", waypoints="[[0, 0], [1, 0]]"),
                 position=[0.0, 0.0, 0.0])
    look_ahead = path.look_ahead
    done = {}
    for x in np.arange(0.0, 1.0, 0.01):
        walk(path, [(x, 0.0)])
        done[round(x, 2)] = (path.done, path.target.copy())
        assert path.laps == 0.0
    for x, (finished, target) in done.items():
        if x + look_ahead < 1.0 - 1e-9:
            assert finished == 0.0 and target == pytest.approx([x + look_ahead, 0.0]), x
        elif x + look_ahead > 1.0 + 1e-9:
            assert finished == 1.0 and target == pytest.approx([1.0, 0.0]), x


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_crosstrack_error_is_positive_left_of_travel(side):
    straight = ready(follower(shape="polyline", waypoints="[[0, 0], [1, 0]]"),
                     position=[0.4, side * 0.05, 0.0])
    assert straight.crosstrack_error == pytest.approx(side * 0.05)
    left = np.array([-1.0, 1.5]) / math.hypot(1.5, 1.0)  # (a, 2 w) turned counter-clockwise
    eight = ready(follower(), position=[*(side * 0.02 * left), 0.0])
    assert eight.crosstrack_error == pytest.approx(side * 0.02, abs=1e-4)


@pytest.mark.parametrize("params, name", [
    ({"shape": "polyline", "waypoints": "[[0, 0], [1"}, "waypoints"),
    ({"shape": "polyline", "waypoints": "north then east"}, "waypoints"),
    ({"shape": "circle"}, "shape"),
])
def test_bad_path_parameters_name_the_parameter(params, name):
    with pytest.raises(ValueError, match=f"'{name}'"):
        follower(**params)


# ----- ground controller --------------------------------------------------------------------
def steer(target, yaw: float = math.pi, position=(0.0, 0.0, 0.0), **params) -> GroundController:
    """A GroundController after one sample toward the target."""
    controller = ready(GroundController("ground", params), target=target, position=position,
                       yaw=yaw)
    controller.do_step(0.0, H)
    return controller


@pytest.mark.parametrize("yaw", [math.pi, 0.0, math.pi / 2, -math.pi / 2, 2.5])
def test_target_straight_ahead_drives_both_sides_at_the_limit(yaw):
    ahead = -np.array([math.cos(yaw), math.sin(yaw)])  # the robot crawls along -X_B
    controller = steer(2.0 * ahead + [0.3, -0.2], yaw, position=(0.3, -0.2, 0.0))
    back, left, right = controller.frequency_command
    assert back == 0.0
    assert left == pytest.approx(LIMIT) and right == pytest.approx(LIMIT)
    assert controller.heading_error == pytest.approx(0.0, abs=1e-9)


def test_target_on_the_left_turns_counter_clockwise_and_on_the_right_clockwise():
    _, left, right = steer((1.0, 0.5)).frequency_command  # +Y_W is left when facing +X_W
    assert right > left
    # the law's figures, Hz: the outer side at the limit, the inner slowed by the heading
    assert (left, right) == pytest.approx((5.3310213995779945, DRIVE_LIMIT_FREQUENCY), rel=PIN)
    _, left, right = steer((1.0, -0.5)).frequency_command
    assert left > right
    assert (left, right) == pytest.approx((DRIVE_LIMIT_FREQUENCY, 5.331021399578), rel=PIN)


def test_saturated_drive_keeps_the_steering_differential():
    controller = steer((1.0, 0.02), heading_ki=0.0)  # d = 1 m: o_d far beyond the limit
    _, left, right = controller.frequency_command
    error = controller.heading_error
    assert error == pytest.approx(math.atan2(0.02, 1.0), rel=1e-9)
    assert right - left == pytest.approx(2.0 * robot.GROUND_HEADING_KP * error, rel=1e-9)
    assert right == pytest.approx(LIMIT)


def test_commands_stay_within_the_drive_range():
    angles = np.linspace(-math.pi, math.pi, 37)
    for distance in (1e-4, 0.02, 0.3, 5.0):
        for angle in angles:
            controller = steer((distance * math.cos(angle), distance * math.sin(angle)))
            for k in range(1, 50):  # let the heading integral build up
                controller.do_step(k * H, H)
            f = controller.frequency_command
            assert np.all((f >= 0.0) & (f <= LIMIT + 1e-12)), (distance, angle, f)


def test_disarmed_controller_commands_nothing():
    controller = steer((1.0, 0.5))
    controller.armed = 0.0
    controller.do_step(H, H)
    assert controller.frequency_command.tolist() == [0.0, 0.0, 0.0]


def test_a_target_within_the_arrival_radius_is_reached_and_the_drive_goes_off():
    radius = robot.GROUND_ARRIVAL_RADIUS
    controller = steer((0.3 * radius, 0.8 * radius), yaw=0.0)  # close, and behind the robot
    assert controller.arrived == 1.0
    assert controller.frequency_command.tolist() == [0.0, 0.0, 0.0]
    assert controller.pids["heading"].integral.tolist() == [0.0]  # nothing winds up there
    controller.target = (3.0 * radius, 0.0)  # a new target farther out: it drives again
    controller.do_step(H, H)
    assert controller.arrived == 0.0 and max(controller.frequency_command) > 0.0


def test_target_behind_is_half_a_turn_away_and_distance_is_euclidean():
    controller = steer((-1.0, 0.0))
    assert abs(controller.heading_error) == pytest.approx(math.pi, abs=1e-9)
    controller = steer((2.0, -3.0), position=(-1.0, 1.0, 0.7))  # z is unused
    assert controller.distance == pytest.approx(5.0)


# ----- frequency drive ----------------------------------------------------------------------
def drive(commands, voltage: float = robot.REFERENCE_VOLTAGE) -> FrequencyDrive:
    """A FrequencyDrive with the commands and the supply voltage, initialised."""
    return ready(FrequencyDrive("drive"), frequency_command=commands, voltage=voltage)


def test_drive_at_the_reference_voltage_is_the_throttle_map_within_the_fit():
    a2, a1, _ = robot.THROTTLE_MAP
    worst = 0.0
    for f in np.linspace(6.0, 22.0, 33):
        throttle = drive((f,) * 3).throttle
        mapped = throttle_from_frequency(np.array([f]), robot.THROTTLE_MAP)[0]
        slope = 2.0 * a2 * mapped + a1  # Hz per unit throttle on the map
        assert np.all(np.abs(throttle - mapped) * slope < 0.3), f
        worst = max(worst, np.max(np.abs(throttle - mapped) * slope))
    assert worst == pytest.approx(0.08084236632186306, rel=PIN)  # the drive's figure, Hz


def test_drive_turns_a_zero_command_off_and_clips_the_commands():
    component = drive((0.0, -3.0, 99.0))
    assert component.frequency == pytest.approx([0.0, 0.0, robot.MAX_FREQUENCY])
    assert component.throttle[:2].tolist() == [0.0, 0.0]
    assert component.throttle[2] == pytest.approx(drive((robot.MAX_FREQUENCY,) * 3).throttle[0])


def settled_frequency(throttle: float, voltage: float) -> float:
    """The back module's frequency after 2 s at a held throttle and supply voltage."""
    module = FlappingActuator("modules")
    module.setup(0.0)
    module.voltage, module.throttle = voltage, (throttle,) * 3
    module.initialize()
    for k in range(400):
        module.do_step(k * 0.005, 0.005)
    return float(module.frequency[0])


@pytest.mark.parametrize("voltage", [3.6, 4.0, 4.2])
def test_drive_throttle_holds_the_frequency_on_the_real_actuator(voltage):
    throttle = drive((LIMIT,) * 3, voltage).throttle[0]
    settled = settled_frequency(throttle, voltage)
    assert settled == pytest.approx(LIMIT, abs=0.15)
    # the model's figure: the drive's inverse is exact, the module settles on LIMIT
    assert settled == pytest.approx(DRIVE_LIMIT_FREQUENCY, rel=PIN)


def test_voltage_scaled_map_misses_the_ground_frequency():
    # why FrequencyDrive exists: the Mixer's V_ref / V scaling, open loop on a 4 V cell
    mapped = throttle_from_frequency(np.array([LIMIT]), robot.THROTTLE_MAP)[0]
    scaled = mapped * robot.REFERENCE_VOLTAGE / 4.0
    settled = settled_frequency(scaled, 4.0)
    assert abs(settled - LIMIT) > 0.5
    assert settled == pytest.approx(9.469640954568906, rel=PIN)  # the model's figure, Hz
