"""The robot card: labelled values, and the docs/robot.md facts its derivations reproduce."""
from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

from components.card import mass_budget, robot
from components.card.quantity import CardValue, Count, Quantities, Quantity, plain
from components.models.allocation import module_positions

WEIGHT = robot.MASS * robot.STANDARD_GRAVITY
GF = robot.GRAM_FORCE
_, CENTRE, _ = mass_budget.mass_properties(robot.MASS_BUDGET)


def map_frequency(throttle: float) -> float:
    """The throttle map f(thr) (Hz), zero below its root (docs/robot.md section 1)."""
    return max(float(np.polyval(robot.THROTTLE_MAP, throttle)), 0.0)


# ----- the quantity type --------------------------------------------------------------------
def test_a_quantity_computes_as_a_plain_number_and_keeps_its_labels_when_copied():
    length = Quantity(0.5, "m", "a length", "here")
    assert length * 2.0 == 1.0 and type(length * 2.0) is float and type(-length) is float
    assert f"{length}" == "0.5" and length == 0.5 and hash(length) == hash(0.5)
    for clone in (pickle.loads(pickle.dumps(length)), copy.deepcopy(length)):
        assert clone == 0.5 and (clone.unit, clone.description, clone.source) == (
            "m", "a length", "here")
    vector = Quantities((length, 2), "m", "two lengths", "here")
    assert vector == (0.5, 2) and [type(v) for v in vector] == [float, int]
    assert pickle.loads(pickle.dumps(vector)).unit == "m"
    count = Count(3, "1", "modules", "here")
    assert (0.0,) * count == (0.0, 0.0, 0.0) and type(plain(count)) is int
    assert plain((length, count)) == (0.5, 3) and type(plain((length, count))[0]) is float


def test_every_card_value_carries_a_unit_a_description_and_a_source():
    values = robot.values()
    assert len(values) > 180 and {"MASS", "INERTIA", "SE3_INTEGRAL_GAIN"} <= set(values)
    for name, value in values.items():
        assert isinstance(value, CardValue), name
        assert value.unit and value.description and value.source, name
        assert ".md" not in value.source or "docs/robot.md" in value.source, name  # cites ours


def test_each_card_module_holds_its_own_values_and_the_entry_point_holds_them_all():
    from components.card import (airframe, battery, build, control_design, crawl,
                                 disturbances, mission, motor, righting, sensors, supervisor,
                                 vehicle)
    modules = (vehicle, mass_budget, airframe, motor, battery, sensors, disturbances, crawl,
               control_design, supervisor, mission, build, righting)
    for module in modules:
        for name in module.__all__:
            assert getattr(robot, name) is getattr(module, name), name
    assert set(robot.values()) <= {name for module in modules for name in module.__all__}


# ----- docs/robot.md facts the card reproduces ----------------------------------------------
# (what, the card's figure, docs/robot.md's, tolerance: half a unit of the last digit given,
# the section that gives it)
FACTS = [
    ("module max lift, gf", robot.MAX_LIFT / GF, 18.1, 1e-9, 1),
    ("module max lift, N", robot.MAX_LIFT, 0.1775, 5e-5, 10),
    ("three modules' lift, gf (3 x 18.1 against the measured 54.2)", robot.FULL_LIFT / GF,
     54.2, 0.15, 1),
    ("lift/weight", robot.FULL_LIFT / WEIGHT, 1.45, 0.005, 1),
    ("k_F, N/Hz", robot.LIFT_PER_HZ, 7.07e-3, 5e-6, 10),
    ("throttle of the map's zero", robot.THROTTLE_MAP_ZERO, 0.203, 5e-4, 1),
    ("map at full throttle, Hz", map_frequency(1.0),
     24.5, 0.05, 1),
    ("hover lift per module, gf", robot.HOVER_LIFT / GF, 12.47, 0.005, 10),
    ("hover frequency, Hz", robot.HOVER_FREQUENCY, 17.29, 0.005, 10),
    ("hover throttle", robot.HOVER_THROTTLE, 0.553, 5e-4, 10),
    ("largest tilt holding altitude at full lift, deg",
     math.degrees(math.acos(WEIGHT / robot.FULL_LIFT)), 46.5, 0.05, 3),
    ("arm length, mm", robot.ARM_LENGTH * 1e3, 80.8, 0.05, 10),
    ("mass budget, g", robot.BUDGET_MASS * 1e3, 37.4, 1e-9, 10),
    ("Ixx, kg m^2", robot.INERTIA[0], 8.27e-5, 5e-8, 10),
    ("Iyy, kg m^2", robot.INERTIA[4], 8.34e-5, 5e-8, 10),
    ("Izz, kg m^2", robot.INERTIA[8], 1.61e-4, 5e-7, 10),
    ("centre of mass below the module plane, mm", -robot.CENTRE_OF_MASS_HEIGHT * 1e3, 3.4,
     0.05, 10),
    ("pitch radius of gyration, cm", math.sqrt(robot.INERTIA[4] / robot.MASS) * 1e2, 4.7, 0.05,
     8.1),
    ("drag coefficient, N.s/m", robot.DRAG_COEFFICIENT, 0.0702, 5e-5, 3),
    ("drag time constant m / c_D, s", robot.MASS / robot.DRAG_COEFFICIENT, 0.53, 0.005, 3),
    ("yaw damping c_D L^2, N.m.s/rad", robot.YAW_DAMPING, 4.6e-4, 5e-6, 10),
    ("yaw imbalance torque, N.m", robot.YAW_TORQUE, 8.6e-5, 5e-7, 10),
    ("yaw drift M_Z / c_yaw, deg/s", math.degrees(robot.YAW_TORQUE / robot.YAW_DAMPING), 11.0,
     0.5, 10),
    ("lift swing per f^2, N/Hz^2", robot.AERO_VIBRATION_PER_HZ2, 4.09e-4, 5e-7, 10),
    ("wing inertial reaction per f^2, N/Hz^2", robot.INERTIAL_VIBRATION_PER_HZ2, 1.10e-3, 5e-6,
     10),
    ("reference voltage, V", robot.REFERENCE_VOLTAGE, 3.50, 5e-3, 10),
    ("winding resistance, Ohm", robot.MOTOR_WINDING_RESISTANCE, 0.445, 5e-4, 10),
    ("avionics current, mA", robot.AVIONICS_CURRENT * 1e3, 120.0, 0.5, 10),
    ("ground drive limit, Hz", robot.GROUND_MAX_FREQUENCY, 8.64, 0.005, 10),
    ("ground drive limit's throttle", robot.GROUND_MAX_THROTTLE, 0.353, 5e-4, 10),
    ("the literal half hover throttle flaps at, Hz",
     map_frequency(robot.HOVER_THROTTLE / 2.0), 4.5, 0.05,
     10),
    ("front leg inclination beta, deg", math.degrees(robot.CRAWL_LEG_INCLINATION), 16.17, 5e-3,
     10),
    ("rear-leg raise dH, mm", robot.REAR_LEG_RAISE * 1e3, 3.0, 0.05, 10),
    ("effective track b_eff, m", robot.CRAWL_YAW_TRACK, 0.28, 0.005, 10),
    ("crawl speed lag, s", robot.CRAWL_SPEED_LAG, 0.116, 5e-4, 10),
    ("figure-8 length, m", 2.0 * robot.FIGURE_EIGHT_SIZE[0], 3.0, 1e-12, 10),
    ("figure-8 width, m", 2.0 * robot.FIGURE_EIGHT_SIZE[1], 1.0, 1e-12, 10),
]


@pytest.mark.parametrize("what, value, fact, tolerance, section", FACTS,
                         ids=[fact[0] for fact in FACTS])
def test_the_card_reproduces_docs_robot_md(what, value, fact, tolerance, section):
    assert value == pytest.approx(fact, abs=tolerance), f"docs/robot.md section {section}"


def test_mass_budget_items_are_those_of_docs_robot_md_section_10():
    grams = [sum(m * len(d) for _, m, d, *_ in items) * 1e3 for items in (
        robot.MASS_BUDGET[:robot.MODULE_ITEMS], robot.MASS_BUDGET[3:4], robot.MASS_BUDGET[4:5],
        robot.MASS_BUDGET[5:6], robot.MASS_BUDGET[6:7], robot.MASS_BUDGET[7:])]
    assert grams == pytest.approx([3 * 7.2, 9.5, 2.6, 1.8, 0.4, 1.5], abs=1e-9)


def test_mass_budget_gives_the_righting_inertia_mostly_from_the_modules():
    _, _, modules = mass_budget.mass_properties(robot.MASS_BUDGET[:robot.MODULE_ITEMS],
                                                about=CENTRE)
    assert robot.INERTIA[0] == pytest.approx(8e-5, rel=0.1)  # docs/robot.md section 9.2
    assert modules[0] / robot.INERTIA[0] == pytest.approx(0.88, abs=0.03)
    # the card's figures from the mass budget, pinned: Ixx, Iyy (kg m2) and the modules' share
    assert (robot.INERTIA[0], robot.INERTIA[4]) == pytest.approx(
        (8.266247627005348e-05, 8.337518460338688e-05), rel=1e-6)
    assert modules[0] / robot.INERTIA[0] == pytest.approx(0.8959790229254245, rel=1e-6)
    assert CENTRE[:2] == pytest.approx((0.0, 0.0), abs=1e-15)
    assert robot.CENTRE_OF_MASS_HEIGHT == CENTRE[2] == -robot.MODULE_HEIGHT


def test_arm_length_lets_adjacent_wing_discs_just_clear():
    back, left, _ = module_positions(robot.ARM_LENGTH, robot.ARM_ANGLE)
    assert np.linalg.norm(back - left) == pytest.approx(robot.WING_SPAN)


def test_feet_and_tips_sit_at_the_module_positions():
    modules = module_positions(robot.ARM_LENGTH, robot.ARM_ANGLE, robot.MODULE_HEIGHT)
    tips = np.reshape(robot.TIP_POINTS, (3, 3))
    reach = (robot.ARM_LENGTH + robot.MODULE_TIP_OFFSET) / robot.ARM_LENGTH
    assert tips[:, :2] == pytest.approx(modules[:, :2] * reach, abs=1e-15)
    feet = np.reshape(robot.FOOT_POINTS, (3, 3))  # left front, right front, rear
    assert feet[:, :2] == pytest.approx(modules[[1, 2, 0], :2], abs=1e-15)
    assert feet[:, 2] == pytest.approx(robot.MODULE_HEIGHT - robot.LEG_HEIGHT
                                       + np.array([0.0, 0.0, robot.REAR_LEG_RAISE]))


def test_se3_integral_gain_is_a_quarter_of_kp_times_wn():
    frequencies = (robot.SE3_HORIZONTAL_FREQUENCY,) * 2 + (robot.SE3_VERTICAL_FREQUENCY,)
    assert robot.SE3_INTEGRAL_GAIN == pytest.approx(
        [k * w / 4.0 for k, w in zip(robot.SE3_POSITION_GAIN, frequencies)])
    assert robot.SE3_POSITION_GAIN == pytest.approx([robot.MASS * w ** 2 for w in frequencies])
