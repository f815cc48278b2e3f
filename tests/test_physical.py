"""The robot's physical parameters: one knob (``robot:``) read by every model of the robot, and
the controllers' own models of them kept apart."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from components.base import PARAMETER
from components.card import robot
from components.plant.airframe import Airframe
from components.registry import component_types
from components.documents.errors import ScenarioError
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
HEAVIER = 0.04488  # kg: 1.2 times the card's 37.4 g


def _physical_parameters() -> dict[str, list[tuple[str, object]]]:
    found: dict[str, list[tuple[str, object]]] = {}
    for type_name, cls in component_types().items():
        for var in cls.variables:
            if var.causality == PARAMETER and var.physical:
                found.setdefault(var.name, []).append((type_name, var.start))
    return found


def _robot(*assignments: str):
    return load_scenario(SCENARIOS / "mission.yaml", Overrides(assignments=tuple(
        tuple(a.split("=", 1)) for a in assignments)))


def test_robot_mass_reaches_every_model_of_the_robot_and_no_controller():
    scenario = _robot(f"robot.mass={HEAVIER}")
    components = scenario.components
    assert components["airframe"].params["mass"] == HEAVIER
    assert components["crawl"].params["mass"] == HEAVIER
    assert "model_mass" not in components["se3"].params
    assert "mass" not in components["se3"].params


def test_a_robot_block_in_a_file_is_inherited_and_a_child_overrides_it(scenario_file):
    scenario_file("name: base\nstep: 0.01\nstop: 1\nrobot: {mass: 0.05, gravity: 9.7}\n"
                  "components:\n  airframe: {type: Airframe}\n  crawl: {type: CrawlContact}\n",
                  "base.yaml")
    child = scenario_file("name: child\nextends: base.yaml\nrobot: {mass: 0.06}\n")
    components = load_scenario(child).components
    assert [components[n].params["mass"] for n in ("airframe", "crawl")] == [0.06, 0.06]
    assert [components[n].params["gravity"] for n in ("airframe", "crawl")] == [9.7, 9.7]


def test_setting_a_physical_parameter_on_one_instance_names_the_robot_knob():
    with pytest.raises(ScenarioError) as error:
        _robot(f"airframe.mass={HEAVIER}")
    message = str(error.value)
    assert "--set airframe.mass" in message and "robot.mass" in message
    assert "airframe, crawl model it" in message


def test_a_physical_parameter_under_an_instance_in_a_file_is_refused_at_its_line(scenario_file):
    path = scenario_file("name: s\nstep: 0.01\nstop: 1\ncomponents:\n"
                         "  crawl: {type: CrawlContact, params: {leg_inclination: 0.3}}\n")
    with pytest.raises(ScenarioError) as error:
        load_scenario(path)
    assert ":5:" in str(error.value) and "robot.leg_inclination" in str(error.value)


@pytest.mark.parametrize("key, expected", [
    ("mas", "no component of this scenario models the robot's 'mas' (did you mean mass"),
    ("start_on_ground", "not a physical parameter of the robot but a setting of airframe: "
                        "set it as airframe.start_on_ground"),
])
def test_a_robot_key_no_model_takes_is_refused_with_a_hint(key, expected):
    with pytest.raises(ScenarioError, match="robot." + key) as error:
        _robot(f"robot.{key}=1")
    assert expected in str(error.value)


def test_an_instance_may_not_be_called_robot(scenario_file):
    path = scenario_file("name: s\nstep: 0.01\nstop: 1\ncomponents:\n  robot: {type: Airframe}\n")
    with pytest.raises(ScenarioError, match="names the robot's physical parameters"):
        load_scenario(path)


def test_the_command_line_knob_exits_2_with_one_line(cli, tmp_path):
    code, _, err = cli("run", str(SCENARIOS / "mission.yaml"), "--stop", "0.05",
                       "--set", "airframe.mass=0.05", "--out", tmp_path)
    assert code == 2 and err.count("\n") == 1 and "robot.mass" in err


def test_models_of_the_robot_start_from_the_same_physical_values():
    for name, declared in _physical_parameters().items():
        starts = {start for _, start in declared}
        assert len(starts) == 1, f"{name} differs between {[t for t, _ in declared]}"


def test_controllers_keep_their_own_models_named_after_the_physical_parameter():
    physical = _physical_parameters()
    models = [(type_name, var.name) for type_name, cls in component_types().items()
              for var in cls.variables if var.name.startswith("model_")]
    assert {name for _, name in models} >= {"model_mass", "model_inertia", "model_gravity",
                                            "model_lift_per_hz", "model_capacity"}
    for type_name, name in models:
        assert name.removeprefix("model_") in physical, (type_name, name)
    for type_name, cls in component_types().items():
        if cls.__module__.startswith("components.control"):
            assert not any(v.physical for v in cls.variables), type_name


def test_a_longer_leg_moves_the_airframes_feet_and_the_crawl_legs_together():
    longer = 0.045
    scenario = _robot(f"robot.leg_height={longer}")
    assert scenario.components["crawl"].params["leg_height"] == longer
    airframe = Airframe("airframe", scenario.components["airframe"].params)
    feet = np.reshape(airframe.foot_points(), (3, 3))
    height = robot.MODULE_HEIGHT - longer
    np.testing.assert_allclose(feet[:, 2], [height, height, height + robot.REAR_LEG_RAISE])


def test_the_airframes_contact_points_are_the_cards():
    airframe = Airframe("airframe")
    np.testing.assert_allclose(airframe.foot_points(), robot.FOOT_POINTS, rtol=0, atol=0)
    np.testing.assert_allclose(airframe.tip_points(), robot.TIP_POINTS, rtol=0, atol=0)
