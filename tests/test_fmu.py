"""FMUs built with pythonfmu, driven through FmuComponent, against the native components."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pythonfmu = pytest.importorskip("pythonfmu")
from pythonfmu.builder import FmuBuilder  # noqa: E402

from runner.fmu import FmuComponent, fmu_variables  # noqa: E402
from runner.run import simulate  # noqa: E402
from runner.scenario import load_scenario  # noqa: E402

MODELS = Path(__file__).parent / "fmu_models"


@pytest.fixture(scope="session")
def fmus(tmp_path_factory) -> dict[str, Path]:
    """The test FMUs, built once per session."""
    out = tmp_path_factory.mktemp("fmus")
    built = {name: Path(FmuBuilder.build_FMU(MODELS / f"{name}.py", dest=out))
             for name in ("linear_system_slave", "vector_gain_slave")}
    from pythonfmu3.builder import FmuBuilder as Fmi3Builder
    built["linear_system_fmi3"] = Path(Fmi3Builder.build_FMU(MODELS / "linear_system_fmi3.py",
                                                             dest=out))
    return built


SWAP = """
    name: swap
    step: 0.01
    stop: 2
    algorithm: {algorithm}
    components:
      one: {{type: LinearSystem, params: {{a: -1.0, b: 0.8, x0: 1.0}}}}
      two: {two}
    connections:
      - [one.y, two.u]
      - [two.y, one.u]
    record: {{signals: [one.x, two.x, two.y]}}
"""
NATIVE = "{type: LinearSystem, params: {a: -3.0, b: 1.5, x0: -0.5}, every: 2}"
SWAPPED = ("{{fmu: {fmu}, params: {{a: -3.0, b: 1.5, x0: -0.5}}, every: 2, "
           "feedthrough: {{y: [], x: []}}}}")


@pytest.mark.parametrize("model", ["linear_system_slave", "linear_system_fmi3"])
@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_fmu_equals_native_component(fmus, scenario_file, algorithm, model):
    native = load_scenario(scenario_file(SWAP.format(algorithm=algorithm, two=NATIVE),
                                         "native.yaml"))
    swapped = load_scenario(scenario_file(SWAP.format(
        algorithm=algorithm, two=SWAPPED.format(fmu=fmus[model])), "fmu.yaml"))
    expected = simulate(native, progress=False)
    got = simulate(swapped, progress=False)
    assert got.ok, got.error
    assert got.record_names == expected.record_names
    np.testing.assert_allclose(got.record, expected.record, rtol=0, atol=1e-12)


def test_fmu_swaps_in_through_extends(fmus, scenario_file, tmp_path):
    fmu = fmus["linear_system_slave"]
    scenario_file(SWAP.format(algorithm="gauss-seidel", two=NATIVE), "base.yaml")
    child = scenario_file(f"""
        name: child
        extends: base.yaml
        components:
          two: {{fmu: {fmu}, feedthrough: {{y: [], x: []}}}}
    """, "child.yaml")
    base = simulate(load_scenario(tmp_path / "base.yaml"), progress=False)
    swapped = simulate(load_scenario(child), progress=False)
    np.testing.assert_allclose(swapped.record, base.record, atol=1e-12)  # params carried over


def test_undeclared_dependencies_mean_every_input(fmus, scenario_file):
    fmu = fmus["linear_system_slave"]
    text = SWAP.format(algorithm="gauss-seidel", two=f"{{fmu: {fmu}}}").replace(
        "LinearSystem, params: {a: -1.0", "LinearSystem, params: {d: 1.0, a: -1.0")
    from components.documents.errors import ScenarioError
    from runner.build import build
    with pytest.raises(ScenarioError, match="algebraic loop"):
        build(load_scenario(scenario_file(text)))


def test_variables_units_and_vectors_come_from_the_model_description(fmus):
    linear = {v.name: v for v in fmu_variables(fmus["linear_system_slave"])}
    assert linear["a"].causality == "parameter" and linear["a"].start == -1.0
    assert linear["a"].tunable and linear["u"].causality == "input"
    vector = {v.name: v for v in fmu_variables(fmus["vector_gain_slave"])}
    assert vector["u"].size == 3 and vector["y"].size == 3
    assert vector["y"].causality == "output"


def test_vector_ports_connect_as_vectors(fmus, scenario_file):
    scenario = load_scenario(scenario_file(f"""
        name: vec
        step: 0.1
        stop: 0.3
        components:
          gain: {{fmu: {fmus['vector_gain_slave']}, params: {{gain: 3.0}}}}
          again: {{fmu: {fmus['vector_gain_slave']}}}
        connections:
          - [gain.y, again.u]
        phases:
          - {{name: go, set: {{gain.u: [1.0, 2.0, 3.0]}}, duration: 0.3}}
        record: {{signals: ["again.y"]}}
    """))
    result = simulate(scenario, progress=False)
    assert result.ok, result.error
    assert result.record_names == ["again.y[1]", "again.y[2]", "again.y[3]"]
    np.testing.assert_allclose(result.record[-1, 1:], [6.0, 12.0, 18.0])


def test_fmu_component_pickles_before_setup(fmus):
    import pickle
    component = FmuComponent("g", {"gain": 5.0}, 0, fmu=fmus["vector_gain_slave"])
    clone = pickle.loads(pickle.dumps(component))
    assert clone.parameters["gain"] == 5.0 and clone.ports == component.ports
