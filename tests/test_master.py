"""The master against exact discrete-time solutions of coupled linear systems."""
from __future__ import annotations

import math

import numpy as np
import pytest

from components.documents.errors import ScenarioError
from runner.build import build
from runner.master import Stepper
from runner.run import simulate
from runner.scenario import load_scenario

A1, B1, A2, B2 = -1.0, 0.8, -3.0, 1.5
STEP, STOP = 0.01, 1.0


def coupled(scenario_file, algorithm: str = "gauss-seidel", every: int = 1):
    return load_scenario(scenario_file(f"""
        name: coupled
        step: {STEP}
        stop: {STOP}
        algorithm: {algorithm}
        components:
          one: {{type: LinearSystem, params: {{a: {A1}, b: {B1}, x0: 1.0}}}}
          two: {{type: LinearSystem, params: {{a: {A2}, b: {B2}, x0: -0.5}}, every: {every}}}
        connections:
          - [one.y, two.u]
          - [two.y, one.u]
        record: {{signals: [one.x, two.x]}}
    """))


def zoh(a: float, b: float, h: float) -> tuple[float, float]:
    """Exact discretisation of x' = a x + b u with u held."""
    decay = math.exp(a * h)
    return decay, (decay - 1.0) / a * b


def reference(algorithm: str, every: int = 1) -> np.ndarray:
    """The exact discrete recursion the master must reproduce."""
    d1, g1 = zoh(A1, B1, STEP)
    d2, g2 = zoh(A2, B2, STEP * every)
    x1, x2, rows = 1.0, -0.5, [(1.0, -0.5)]
    for k in range(int(round(STOP / STEP))):
        old1 = x1
        x1 = d1 * x1 + g1 * x2
        if k % every == 0:
            x2 = d2 * x2 + g2 * (old1 if algorithm == "jacobi" else x1)
        rows.append((x1, x2))
    return np.array(rows)


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_single_rate_matches_exact_recursion(scenario_file, algorithm):
    result = simulate(coupled(scenario_file, algorithm), progress=False)
    assert result.ok
    np.testing.assert_allclose(result.record[:, 1:], reference(algorithm), rtol=0, atol=1e-13)


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_multi_rate_holds_the_slow_input(scenario_file, algorithm):
    result = simulate(coupled(scenario_file, algorithm, every=3), progress=False)
    np.testing.assert_allclose(result.record[:, 1:], reference(algorithm, 3), atol=1e-13)


def test_gauss_seidel_and_jacobi_differ(scenario_file):
    gs = simulate(coupled(scenario_file, "gauss-seidel"), progress=False).record
    jacobi = simulate(coupled(scenario_file, "jacobi"), progress=False).record
    assert np.max(np.abs(gs - jacobi)) > 1e-4


def test_feedthrough_orders_components(scenario_file):
    scenario = load_scenario(scenario_file("""
        name: chain
        step: 0.1
        stop: 1
        components:
          last: {type: LinearSystem, params: {d: 1.0}}
          middle: {type: LinearSystem, params: {d: 1.0}}
          source: {type: LinearSystem, params: {x0: 1.0}}
        connections:
          - [source.y, middle.u]
          - [middle.y, last.u]
    """))
    system = build(scenario)
    order = [system.names[i] for group in system.groups for i in group.members]
    assert order == ["source", "middle", "last"]
    result = simulate(scenario, progress=False)
    names = result.record_names
    row = result.record[-1, 1:]
    # pure feedthrough chain in Gauss-Seidel: no delay from source to last
    assert row[names.index("last.y")] == pytest.approx(
        row[names.index("source.y")] + row[names.index("last.x")]
        + row[names.index("middle.x")])


LOOP = """
    name: loop
    step: 0.05
    stop: 1
    {loops}
    components:
      a: {{type: LinearSystem, params: {{d: 0.5, x0: 1.0}}}}
      b: {{type: LinearSystem, params: {{a: -2.0, d: 0.25}}}}
    connections:
      - [a.y, b.u]
      - [b.y, a.u]
    record: {{signals: ["*.x", "*.y"]}}
"""


def test_algebraic_loop_is_named(scenario_file):
    with pytest.raises(ScenarioError, match=r"algebraic loop .*a\.y -> b\.u -> b\.y -> a\.u"):
        build(load_scenario(scenario_file(LOOP.format(loops=""))))


def test_algebraic_loop_iterates_to_the_fixed_point(scenario_file):
    result = simulate(load_scenario(scenario_file(LOOP.format(loops="loops: iterate"))),
                      progress=False)
    assert result.ok, result.error
    columns = {n: result.record[:, i + 1] for i, n in enumerate(result.record_names)}
    # y_a = x_a + 0.5 y_b and y_b = x_b + 0.25 y_a hold at every communication point
    np.testing.assert_allclose(columns["a.y"], columns["a.x"] + 0.5 * columns["b.y"], atol=1e-9)
    np.testing.assert_allclose(columns["b.y"], columns["b.x"] + 0.25 * columns["a.y"],
                               atol=1e-9)


def test_same_seed_same_result(scenario_file):
    first = simulate(coupled(scenario_file), progress=False).record
    second = simulate(coupled(scenario_file), progress=False).record
    assert np.array_equal(first, second)


def test_an_iterated_loop_does_not_make_the_plan_fuse_anew(scenario_file, monkeypatch):
    fusings = []
    fuse = Stepper._fuse
    monkeypatch.setattr(Stepper, "_fuse", lambda stepper: (fusings.append(1), fuse(stepper)))
    result = simulate(load_scenario(scenario_file(LOOP.format(loops="loops: iterate"))),
                      progress=False)
    assert result.ok and result.record.shape[0] > 10
    assert len(fusings) == 1  # at initialisation: the members' restored states change no law
