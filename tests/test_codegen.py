"""CasADi -> C -> shared library: same numbers as CasADi, on-disk cache, fallback, pickling."""
from __future__ import annotations

import pickle

import casadi as ca
import numpy as np
import pytest

from components import cache as cache_folder, codegen
from components.models import rigid_body as model
from components.plant.airframe import Airframe
from components.codegen import CompiledFunction


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A private, empty library cache."""
    monkeypatch.setenv(cache_folder.CACHE_ENV, str(tmp_path))
    return tmp_path


@pytest.fixture
def no_compiler(monkeypatch):
    monkeypatch.setenv(codegen.COMPILER_ENV, "no-such-compiler-here")


def toy() -> ca.Function:
    """A small function with a matrix input, to check the column-major buffers."""
    a, b = ca.SX.sym("a", 2, 3), ca.SX.sym("b", 3)
    return ca.Function("toy", [a, b], [ca.sin(a @ b), ca.sumsqr(a) * b.T], ["a", "b"], ["y", "z"])


def random_point(seed: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A state near the ground with feet touching, and random inputs, for the airframe model."""
    rng = np.random.default_rng(seed)
    airframe = Airframe("a")
    p = model.pack(model.PARAMETERS, airframe.model_parameters())
    x = model.resting_state(p, (0.1, -0.2), 0.4)
    x[2] += rng.uniform(-5e-4, 5e-4)
    x[3:6] += rng.normal(0.0, 0.05, 3)
    x[10:13] += rng.normal(0.0, 0.5, 3)
    u = rng.uniform(-0.05, 0.2, model.size(model.INPUTS))
    return x, u, p


def casadi_values(function: ca.Function, *args) -> list[np.ndarray]:
    return [np.asarray(v, dtype=float).ravel(order="F") for v in function.call(list(args))]


def test_toy_compiled_equals_casadi(cache):
    function = toy()
    a, b = np.arange(6.0).reshape(2, 3) / 7, np.array([0.3, -1.2, 2.0])
    compiled = CompiledFunction(function)
    assert compiled.compiled
    for got, want in zip(compiled(a, b), casadi_values(function, a, b)):
        assert got == pytest.approx(want, abs=1e-12)


@pytest.mark.parametrize("use_compiler", [True, False])
def test_airframe_step_equals_the_casadi_function(use_compiler):
    step = model.rk4_step(5)
    compiled = CompiledFunction(step, use_compiler=use_compiler)
    assert compiled.compiled == use_compiler
    for seed in range(3):
        x, u, p = random_point(seed)
        for got, want in zip(compiled(x, u, p, 0.005), casadi_values(step, x, u, p, 0.005)):
            assert np.abs(got - want).max() <= 1e-12 * max(1.0, np.abs(want).max())


def test_library_is_cached_by_the_function(cache, monkeypatch):
    CompiledFunction(toy())
    files = sorted(path.name for path in cache.iterdir())
    assert [name.rsplit("-", 1)[1].partition(".")[1:] for name in files] == [
        ("", ""), (".", "so")]  # the sources' folder and the library: no temporary left over
    assert [path.name for path in (cache / files[0]).iterdir()] == ["toy.c"]

    def refuse(*args):
        raise AssertionError("generated or compiled again although the library is cached")
    monkeypatch.setattr(codegen, "_compile", refuse)
    monkeypatch.setattr(codegen, "generate_source", refuse)
    assert CompiledFunction(toy()).compiled
    assert sorted(path.name for path in cache.iterdir()) == files


def test_changed_source_gets_a_new_library(cache):
    x = ca.SX.sym("x")
    first = CompiledFunction(ca.Function("toy", [x], [2 * x])).library
    second = CompiledFunction(ca.Function("toy", [x], [3 * x])).library
    assert first != second and first.exists() and second.exists()


def test_falls_back_to_casadi_without_a_compiler(cache, no_compiler):
    function = toy()
    fallback = CompiledFunction(function)
    assert not fallback.compiled and fallback.library is None
    a, b = np.ones((2, 3)), np.array([1.0, 2.0, 3.0])
    for got, want in zip(fallback(a, b), casadi_values(function, a, b)):
        assert got == pytest.approx(want, abs=1e-15)
    assert not any(cache.iterdir())


@pytest.mark.parametrize("use_compiler", [True, False])
def test_pickle_round_trip_keeps_buffers_and_results(cache, use_compiler):
    compiled = CompiledFunction(toy(), use_compiler=use_compiler)
    a, b = np.full((2, 3), 0.5), np.array([0.1, 0.2, 0.3])
    want = compiled(a, b)
    copy = pickle.loads(pickle.dumps(compiled))
    assert copy.compiled == use_compiler
    assert np.array_equal(copy.inputs[1], b)
    copy.call()
    assert all(np.array_equal(g, w) for g, w in zip(copy.outputs, want))


def test_bound_buffers_are_used_in_place(cache):
    x = ca.SX.sym("x", 2)
    compiled = CompiledFunction(ca.Function("twice", [x], [2 * x]))
    mine_in, mine_out = np.array([1.0, 2.0]), np.zeros(2)
    compiled.bind([mine_in], [mine_out])
    mine_in[:] = (4.0, -1.0)
    compiled.call()
    assert mine_out.tolist() == [8.0, -2.0]
    with pytest.raises(ValueError, match="contiguous float64"):
        compiled.bind([np.zeros(3)])


def test_sparse_outputs_are_refused(cache):
    x = ca.SX.sym("x", 3)
    with pytest.raises(ValueError, match="sparse"):
        CompiledFunction(ca.Function("sparse", [x], [ca.jacobian(x[0] ** 2, x)]))


def test_airframe_without_a_compiler_matches_the_compiled_one(no_compiler):
    def trajectory() -> tuple[np.ndarray, bool]:
        airframe = Airframe("a", {"start_on_ground": False, "initial_position": (0, 0, 0.03)})
        airframe.setup(0.0)
        airframe.initialize()
        airframe.lift[:] = (0.13, 0.11, 0.12)
        for k in range(40):
            airframe.do_step(k * 0.005, 0.005)
        return airframe.outputs.copy(), airframe.compiled

    fallback, fallback_compiled = trajectory()
    with pytest.MonkeyPatch.context() as patch:
        patch.delenv(codegen.COMPILER_ENV)
        compiled, compiled_compiled = trajectory()
    assert (fallback_compiled, compiled_compiled) == (False, True)
    assert np.abs(fallback - compiled).max() < 1e-12
