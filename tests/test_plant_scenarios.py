"""The plant scenarios reproduce docs/robot.md's bench facts and sit, lift off and fly open-loop."""
from __future__ import annotations

from pathlib import Path

import pytest

from components.card import robot
from runner.run import simulate
from runner.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
PIN = 1e-6  # relative tolerance of the pinned figures: deterministic runs, rounding only
# thrust_bench.yaml's metrics (the README's table), pinned beside the tolerance to docs/robot.md
BENCH = {"max_frequency_hz": 24.98824691876337, "max_lift_gf": 18.01941311671781,
         "max_lift_gf_left": 18.01941311671781, "max_lift_gf_right": 18.01941311671781,
         "lift_to_weight": 1.445407469255439, "hover_frequency_hz": 17.289822014514968,
         "hover_throttle": 0.5528, "map_frequency_at_full_throttle_hz": 24.752438999397782}


@pytest.fixture(scope="module")
def bench() -> dict[str, float]:
    result = simulate(load_scenario(SCENARIOS / "thrust_bench.yaml"), progress=False)
    assert result.ok, result.error
    return result.metrics


def test_bench_reproduces_the_module_maximum(bench):
    for name in ("max_frequency_hz", "max_lift_gf", "max_lift_gf_left", "max_lift_gf_right",
                 "lift_to_weight"):  # the model's own figures
        assert bench[name] == pytest.approx(BENCH[name], rel=PIN), name
    assert bench["max_frequency_hz"] == pytest.approx(robot.MAX_FREQUENCY, abs=0.3)
    for side in ("", "_left", "_right"):
        assert bench[f"max_lift_gf{side}"] == pytest.approx(18.1, abs=0.3)
    assert bench["lift_to_weight"] == pytest.approx(1.45, abs=0.03)


def test_bench_reproduces_the_hover_trim(bench):
    for name in ("hover_frequency_hz", "hover_throttle", "map_frequency_at_full_throttle_hz"):
        assert bench[name] == pytest.approx(BENCH[name], rel=PIN), name  # the model's own
    assert bench["hover_frequency_hz"] == pytest.approx(17.3, abs=0.15)
    assert bench["hover_throttle"] == pytest.approx(0.55, abs=0.02)
    # the quadratic map's f(1) = 24.5 Hz on the reference supply
    assert bench["map_frequency_at_full_throttle_hz"] == pytest.approx(24.5, abs=0.3)


def test_robot_rests_on_the_ground(scenario_file):
    scenario = load_scenario(scenario_file(f"""
        name: rest
        extends: {SCENARIOS / 'base.yaml'}
        stop: 10
        metrics:
          drift: {{max_abs: "airframe.position[1]"}}
          sink: {{max_abs: "airframe.velocity[3]"}}
          grounded: {{min: airframe.on_ground}}
    """))
    metrics = simulate(scenario, progress=False).metrics
    assert metrics["drift"] < 1e-4 and metrics["sink"] < 1e-4 and metrics["grounded"] == 1
    # the model's figures: still to rounding (2e-16 m, 1e-16 m/s), far inside the 0.1 mm
    assert metrics["drift"] == pytest.approx(0.0, abs=1e-12)
    assert metrics["sink"] == pytest.approx(0.0, abs=1e-12)


def test_open_loop_lift_off_when_lift_exceeds_weight(scenario_file):
    scenario = load_scenario(scenario_file(f"""
        name: liftoff
        extends: {SCENARIOS / 'base.yaml'}
        stop: 12
        components:
          ramp: {{type: Ramp, params: {{initial: 0.40, final: 0.52, start: 0.5, duration: 10}}}}
        connections:
          - [ramp.value, "actuator.throttle[1]"]
          - [ramp.value, "actuator.throttle[2]"]
          - [ramp.value, "actuator.throttle[3]"]
        metrics:
          rest_height: {{min: "airframe.position[3]"}}
          lift_off_throttle: {{min: ramp.value, when: "airframe.position[3] > 0.05"}}
          weight_throttle:
            min: ramp.value
            when: "actuator.lift[1] + actuator.lift[2] + actuator.lift[3] >= airframe.mass * airframe.gravity"
          climbed: {{max: "airframe.position[3]"}}
    """))
    metrics = simulate(scenario, progress=False).metrics
    assert metrics["rest_height"] < 0.04  # the centre of mass sits 35 mm up on its legs
    assert metrics["climbed"] > 0.2
    assert metrics["weight_throttle"] <= metrics["lift_off_throttle"]
    assert metrics["lift_off_throttle"] == pytest.approx(metrics["weight_throttle"], abs=0.01)
    # the model's figures, pinned (the throttles are ramp samples, 6e-5 apart)
    assert metrics["rest_height"] == pytest.approx(0.034570422569596894, rel=PIN)
    assert metrics["climbed"] == pytest.approx(0.6220642053118612, rel=PIN)
    assert metrics["weight_throttle"] == pytest.approx(0.45844, rel=PIN)
    assert metrics["lift_off_throttle"] == pytest.approx(0.46516, rel=PIN)
