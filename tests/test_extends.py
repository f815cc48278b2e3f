"""extends: overrides, replacement, removal and rewiring of a base file."""
from __future__ import annotations

import pytest

from runner.scenario import load_scenario

BASE = """
    name: base
    step: 0.1
    stop: 1
    components:
      a: {type: LinearSystem, params: {a: -2.0, x0: 1.0}}
      b: {type: LinearSystem, params: {b: 3.0}}
      c: {type: LinearSystem}
    connections:
      - [a.y, b.u]
      - [b.y, c.u]
    metrics:
      final_b: {final: b.y}
"""


@pytest.fixture
def base(scenario_file):
    return scenario_file(BASE, "base.yaml")


def test_child_overrides_settings_and_params(base, scenario_file):
    scenario = load_scenario(scenario_file("""
        name: child
        extends: base.yaml
        stop: 2
        components:
          a: {params: {x0: 5.0}, every: 2}
        metrics:
          final_a: {final: a.y}
    """))
    assert (scenario.name, scenario.stop, scenario.step) == ("child", 2.0, 0.1)
    a = scenario.components["a"]
    assert a.params == {"a": -2.0, "x0": 5.0} and a.every == 2
    assert [m.name for m in scenario.metrics] == ["final_b", "final_a"]


def test_child_replaces_removes_and_rewires(base, scenario_file):
    scenario = load_scenario(scenario_file("""
        name: child
        extends: base.yaml
        components:
          b: {type: Heater}
          c: null
          d: {type: LinearSystem}
        connections:
          - [a.x, d.u]
        disconnect: [b.u]
        metrics:
          final_b: {final: b.temperature}
    """))
    assert scenario.components["b"].type_name == "Heater"
    assert scenario.components["b"].params == {}  # LinearSystem's b is not a Heater parameter
    assert "c" not in scenario.components
    assert [(str(c.source), str(c.target)) for c in scenario.connections] == [("a.x", "d.u")]


def test_child_connection_replaces_the_base_wire(base, scenario_file):
    scenario = load_scenario(scenario_file("""
        name: child
        extends: base.yaml
        connections:
          - [a.x, c.u]
    """))
    wires = {str(c.target): str(c.source) for c in scenario.connections}
    assert wires == {"b.u": "a.y", "c.u": "a.x"}


def test_error_in_base_points_at_the_base_file(scenario_file, tmp_path):
    scenario_file(BASE.replace("type: LinearSystem}", "type: Linear}"), "base.yaml")
    child = scenario_file("name: child\nextends: base.yaml\n")
    from components.documents.errors import ScenarioError
    with pytest.raises(ScenarioError, match=r"base\.yaml:\d+: components\.c\.type"):
        load_scenario(child)


def test_scenario_pickles(base):
    import pickle
    scenario = load_scenario(base)
    assert pickle.loads(pickle.dumps(scenario)) == scenario
