"""The component contract: declarations, flat arrays, parameters, state, registry."""
from __future__ import annotations

import pickle
import importlib.metadata
from importlib.metadata import EntryPoint

import numpy as np
import pytest

from components import registry
from components.base import Component, Input, Output, Parameter, variable_names
from components.card.quantity import Count, Quantities, Quantity
from blocks import LinearSystem


class Vectors(Component):
    """Test block with vector ports."""

    gains = Parameter((1.0, 2.0, 3.0), "1", "per-element gain")
    label = Parameter("x", "", "a string parameter")
    steps = Parameter(2, "", "an integer parameter", tunable=True)
    u = Input((0.0, 0.0, 0.0), "m", "vector input")
    y = Output((0.0, 0.0, 0.0), "m", "scaled input", depends_on=("u",))
    total = Output(0.0, "m", "sum of y")

    def do_step(self, t: float, h: float) -> None:
        """y = gains * u."""
        self.y = np.multiply(self.gains, self.u)
        self.total = float(np.sum(self.y))


def test_layout_flattens_vectors_in_declaration_order():
    block = Vectors("v")
    assert block.index("u") == slice(0, 3)
    assert block.index("y") == slice(0, 3) and block.index("total") == 3
    assert block.outputs.shape == (4,) and block.inputs.shape == (3,)
    assert variable_names(Vectors.variables[3]) == ["u[1]", "u[2]", "u[3]"]


def test_descriptors_read_and_write_the_arrays_in_place():
    block = Vectors("v")
    outputs = block.outputs
    block.u = (1.0, 1.0, 2.0)
    block.do_step(0.0, 0.1)
    assert block.outputs is outputs
    assert outputs.tolist() == [1.0, 2.0, 6.0, 9.0]


def test_parameters_are_checked_against_their_declaration():
    assert Vectors("v", {"gains": [2, 2, 2], "steps": 3}).gains == (2.0, 2.0, 2.0)
    for bad in ({"gains": [1, 2]}, {"label": 3}, {"steps": 1.5}, {"gains": [1, 2, "a"]}):
        with pytest.raises(ValueError):
            Vectors("v", bad)
    block = Vectors("v")
    block.set_parameter("steps", 5)
    assert block.steps == 5
    with pytest.raises(ValueError, match="not tunable"):
        block.set_parameter("gains", [1, 1, 1])


def test_a_card_value_brings_its_unit_and_description_and_is_stored_plain():
    mass = Quantity(0.0374, "kg", "m, total mass", "docs/robot.md section 1")
    gain = Quantity(2.0, "1/s", "loop P", "design")
    declared = {
        "mass": Parameter(mass),
        "carried": Parameter(mass, description="mass it carries"),
        "gains": Parameter((gain,) * 2, description="P of two loops", tunable=True),
        "points": Parameter(Quantities((1.0, 2.0), "m", "two points", "design")),
        "count": Parameter(Count(6, "1", "iterations", "design")),
    }
    assert [(v.unit, v.description) for v in declared.values()] == [
        ("kg", "m, total mass"), ("kg", "mass it carries"), ("1/s", "P of two loops"),
        ("m", "two points"), ("1", "iterations")]
    assert [type(v.start) for v in declared.values()] == [float, float, tuple, tuple, int]
    assert all(type(x) is float for x in declared["gains"].start + declared["points"].start)
    assert declared["gains"].tunable and declared["mass"].start == 0.0374
    assert pickle.loads(pickle.dumps(declared["mass"])) == declared["mass"]
    with pytest.raises(ValueError, match="contradicts"):
        Parameter(mass, "g")
    with pytest.raises(ValueError, match="different units"):
        Parameter((mass, gain))


def test_state_round_trip_keeps_the_master_views():
    system = LinearSystem("s", {"x0": 1.0})
    system.setup(0.0)
    system.initialize()
    outputs = system.outputs
    saved = system.get_state()
    system.u = 3.0
    system.do_step(0.0, 0.5)
    changed = outputs.copy()
    system.set_state(saved)
    assert system.outputs is outputs and outputs[0] == 1.0 and changed[0] != 1.0
    system.do_step(0.0, 0.5)
    assert outputs[0] == pytest.approx(np.exp(-0.5))  # u restored to 0 as well


def test_seeded_generators_differ_by_instance_and_repeat_by_seed():
    draws = {name: Vectors(name, seed=3).rng.random() for name in ("a", "b")}
    assert draws["a"] != draws["b"]
    assert Vectors("a", seed=3).rng.random() == draws["a"]
    assert Vectors("a", seed=4).rng.random() != draws["a"]


def test_components_pickle():
    block = Vectors("v", {"gains": [3, 3, 3]})
    block.u = (1.0, 2.0, 3.0)
    clone = pickle.loads(pickle.dumps(block))
    clone.do_step(0.0, 0.1)
    assert clone.outputs.tolist() == [3.0, 6.0, 9.0, 18.0]


def test_feedthrough_can_depend_on_parameters():
    assert LinearSystem("s").feedthrough()["y"] == ()
    assert LinearSystem("s", {"d": 2.0}).feedthrough()["y"] == ("u",)


def test_registry_includes_entry_point_types(monkeypatch):
    point = EntryPoint(name="ExternalVectors", value=f"{__name__}:Vectors",
                       group=registry.ENTRY_POINT_GROUP)
    monkeypatch.setattr(importlib.metadata, "entry_points", lambda group: [point])
    registry.refresh()
    types = registry.component_types()
    assert types["ExternalVectors"] is Vectors and "LinearSystem" in types
    monkeypatch.undo()
    registry.refresh()
    assert "ExternalVectors" not in registry.component_types()


def test_registry_refuses_entry_points_that_are_not_components(monkeypatch):
    point = EntryPoint(name="Bad", value="math:sqrt", group=registry.ENTRY_POINT_GROUP)
    monkeypatch.setattr(importlib.metadata, "entry_points", lambda group: [point])
    registry.refresh()
    with pytest.raises(TypeError, match="not a Component"):
        registry.component_types()
    monkeypatch.undo()
    registry.refresh()


def test_outputs_valid_after_initialize():
    system = LinearSystem("s", {"x0": 2.0, "c": 3.0})
    system.setup(0.0)
    system.initialize()
    assert system.y == 6.0 and system.x == 2.0
