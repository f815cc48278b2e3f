"""Scenario values that name a robot-card value: ``{card: NAME}`` is the card's exact number."""
from __future__ import annotations

from pathlib import Path

from components.card import robot
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

SCENARIO = """\
name: references
step: 0.1
stop: 1
components:
  a: {type: LinearSystem, params: {x0: {card: DRAG_COEFFICIENT}}, inputs: {u: {card: MASS}}}
  gust: {type: Gust, params: {intensity: {card: INDOOR_GUST_INTENSITY},
                              length_scale: [1.0, {card: ARM_LENGTH}, 2.0]}}
  ground: {type: GroundController}
phases:
  - {name: one, set: {ground.heading_kp: {card: GROUND_DISTANCE_KP}}, duration: 1}
"""


def test_a_card_reference_resolves_to_the_exact_card_number(scenario_file):
    scenario = load_scenario(scenario_file(SCENARIO))
    a, gust = scenario.components["a"], scenario.components["gust"]
    assert a.params["x0"] == robot.DRAG_COEFFICIENT and type(a.params["x0"]) is float
    assert a.inputs["u"] == robot.MASS
    assert gust.params["intensity"] == robot.INDOOR_GUST_INTENSITY
    assert gust.params["length_scale"] == (1.0, robot.ARM_LENGTH, 2.0)
    (_, value, _), = scenario.phases[0].assignments
    assert value == robot.GROUND_DISTANCE_KP


def test_the_command_line_may_name_a_card_value(scenario_file):
    overrides = Overrides(assignments=(("a.x0", "{card: HOVER_FREQUENCY}"),))
    scenario = load_scenario(scenario_file(SCENARIO), overrides)
    assert scenario.components["a"].params["x0"] == robot.HOVER_FREQUENCY


def test_an_unknown_card_name_exits_2_naming_file_line_and_key(scenario_file, cli):
    path = scenario_file(SCENARIO.replace("{card: MASS}", "{card: MASSE}"))
    code, _, err = cli("check", path)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert err.startswith(f"triflap: error: {path}:5: components.a.inputs.u: "
                          "unknown card value 'MASSE' (did you mean MASS"), err


def test_shipped_scenarios_take_the_cards_vertical_gains_and_indoor_gusts():
    for name in ("hover", "dash", "rc_flight"):
        position = load_scenario(SCENARIOS / f"{name}.yaml").components["position"]
        assert position.params["position_kp"][2] == robot.VERTICAL_POSITION_KP
        assert position.params["velocity_kp"][2] == robot.VERTICAL_VELOCITY_KP
        assert position.params["velocity_ki"][2] == robot.VERTICAL_VELOCITY_KI
    for name in ("flight", "track"):
        gust = load_scenario(SCENARIOS / f"{name}.yaml").components["gust"]
        assert gust.params["intensity"] == robot.INDOOR_GUST_INTENSITY
