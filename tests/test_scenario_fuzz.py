"""Random scenario documents never crash the loader: they validate, or exit 2 with a message."""
from __future__ import annotations

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from components.documents.errors import ScenarioError
from runner.build import build
from runner.scenario import load_scenario

NAMES = st.sampled_from(["a", "b", "pot", "zz", "1x", "a.b"])
VARIABLES = st.sampled_from(["y", "u", "x", "a", "power", "temperature", "nope"])
SIGNALS = st.one_of(st.builds(lambda i, v: f"{i}.{v}", NAMES, VARIABLES),
                    st.builds(lambda i, v, k: f"{i}.{v}[{k}]", NAMES, VARIABLES,
                              st.integers(0, 4)),
                    st.text(max_size=8))
SCALARS = st.one_of(st.none(), st.booleans(), st.integers(-3, 3),
                    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=6))
ANY = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=5), inner, max_size=3)),
    max_leaves=8)
EXPRESSIONS = st.one_of(st.builds(lambda s, o, n: f"{s} {o} {n}", SIGNALS,
                                  st.sampled_from([">", "<", "==", "and", "**", "+"]),
                                  st.integers(-2, 2)), st.text(max_size=12), SCALARS)
COMPONENT = st.one_of(st.none(), st.fixed_dictionaries(
    {}, optional={"type": st.sampled_from(["LinearSystem", "Heater", "Nothing", 3]),
                  "params": st.dictionaries(VARIABLES, SCALARS, max_size=2),
                  "every": st.one_of(st.integers(-1, 3), SCALARS),
                  "inputs": st.dictionaries(VARIABLES, SCALARS, max_size=2),
                  "feedthrough": st.dictionaries(VARIABLES, st.lists(VARIABLES, max_size=2),
                                                 max_size=1)}))
PHASE = st.fixed_dictionaries(
    {"name": st.one_of(NAMES, SCALARS)},
    optional={"duration": st.one_of(st.floats(-1, 2), SCALARS), "until": EXPRESSIONS,
              "timeout": st.floats(-1, 2), "set": st.dictionaries(SIGNALS, SCALARS, max_size=2)})
METRIC = st.dictionaries(st.sampled_from(["rmse", "max", "final", "time_until", "unit", "phase",
                                          "bogus"]),
                         st.one_of(EXPRESSIONS, st.sampled_from(["deg", "cm", "min"])),
                         max_size=3)
DOCUMENT = st.fixed_dictionaries(
    {"name": st.one_of(st.just("fuzz"), SCALARS)},
    optional={"step": st.one_of(st.floats(-1, 1), SCALARS), "stop": st.floats(-1, 2),
              "algorithm": st.sampled_from(["jacobi", "gauss-seidel", "other"]),
              "loops": st.sampled_from(["error", "iterate", 1]),
              "components": st.dictionaries(NAMES, COMPONENT, max_size=3),
              "connections": st.lists(st.one_of(st.lists(SIGNALS, min_size=2, max_size=2),
                                                 ANY), max_size=3),
              "disconnect": st.lists(SIGNALS, max_size=1),
              "phases": st.lists(PHASE, max_size=2),
              "record": st.fixed_dictionaries({}, optional={"signals": st.lists(SIGNALS,
                                                                                 max_size=2),
                                                            "every": st.floats(-1, 1)}),
              "metrics": st.dictionaries(NAMES, METRIC, max_size=2),
              "extends": st.sampled_from(["base.yaml", "missing.yaml", "fuzz.yaml"]),
              "junk": ANY})


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(DOCUMENT)
def test_random_documents_validate_or_fail_cleanly(tmp_path, document):
    (tmp_path / "base.yaml").write_text("name: base\nstep: 0.1\nstop: 0.2\ncomponents:\n"
                                        "  a: {type: LinearSystem}\n  b: {type: Heater}\n")
    path = tmp_path / "fuzz.yaml"
    path.write_text(yaml.safe_dump(document, allow_unicode=True))
    _load_and_build(path)


@settings(max_examples=200, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(max_size=80))
def test_random_text_validates_or_fails_cleanly(tmp_path, text):
    path = tmp_path / "text.yaml"
    path.write_text(text, encoding="utf-8")
    _load_and_build(path)


def _load_and_build(path) -> None:
    try:
        build(load_scenario(path))
    except ScenarioError as error:
        assert str(error).startswith(str(path)) or "base.yaml" in str(error)
