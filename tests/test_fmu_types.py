"""FMI's whole type system through FMU import: Integer, Boolean, Enumeration and String
variables and Reals without a unit, in FMI 2 (pythonfmu) and FMI 3 (pythonfmu3) FMUs wired to
native components, with their values read back exactly."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pythonfmu")
pytest.importorskip("pythonfmu3")
from pythonfmu.builder import FmuBuilder as Fmi2Builder  # noqa: E402
from pythonfmu3.builder import FmuBuilder as Fmi3Builder  # noqa: E402

from components.documents.errors import RunError  # noqa: E402
from fmu_files import with_model_description  # noqa: E402
from runner.fmu import FmuComponent  # noqa: E402
from runner.fmu_types import ScalarGroup, fmi_type  # noqa: E402
from runner.run import simulate  # noqa: E402
from runner.scenario import load_scenario  # noqa: E402
from runner.units import same_unit  # noqa: E402

MODELS = Path(__file__).parent / "fmu_models"


@pytest.fixture(scope="module")
def typed(tmp_path_factory) -> dict[str, Path]:
    """The typed test FMUs, FMI 2 and FMI 3, built once for the module."""
    out = tmp_path_factory.mktemp("typed_fmus")
    return {"fmi2": Path(Fmi2Builder.build_FMU(MODELS / "typed_slave.py", dest=out)),
            "fmi3": Path(Fmi3Builder.build_FMU(MODELS / "typed_fmi3.py", dest=out))}


@pytest.fixture(scope="module")
def fmi2_enumeration(typed, tmp_path_factory) -> Path:
    """The FMI 2 typed FMU with its Integer input ``count`` declared an Enumeration of the items
    1 low and 3 high (pythonfmu cannot declare one; FMI 2 sets both with fmi2SetInteger)."""
    def declare(xml: str) -> str:
        xml = xml.replace("\t<LogCategories>", '\t<TypeDefinitions><SimpleType name="Gear">'
                          '<Enumeration><Item name="low" value="1"/><Item name="high" value="3"/>'
                          "</Enumeration></SimpleType></TypeDefinitions>\n\t<LogCategories>", 1)
        count = xml.index('name="count"')
        integer = xml.index('<Integer start="0"/>', count)
        return (xml[:integer] + '<Enumeration declaredType="Gear" start="1"/>'
                + xml[integer + len('<Integer start="0"/>'):])
    return with_model_description(typed["fmi2"], tmp_path_factory.mktemp("enumeration")
                                  / "gear.fmu", declare)


def _group(type_name: str, fmi3: bool = False, items: frozenset[int] | None = None,
           size: int = 1) -> ScalarGroup:
    return ScalarGroup(fmi_type(type_name, fmi3), list(range(size)), np.arange(size), "c",
                       [f"n[{i}]" for i in range(1, size + 1)], items)


# ----- the rules at the boundary ---------------------------------------------------------------
def test_a_float_into_an_integer_rounds_half_to_even_and_the_store_keeps_what_went_in():
    store = np.array([0.5, 1.5, 2.5, -0.5, -1.5, 2.4999, -2.6])
    given = _group("Integer", size=7).values(store)
    assert given == [0, 2, 2, 0, -2, 2, -3] and all(type(v) is int for v in given)
    assert store.tolist() == [0.0, 2.0, 2.0, 0.0, -2.0, 2.0, -3.0]
    assert not np.signbit(store[3])  # -0.5 rounds to 0, not -0


def test_a_boolean_is_nonzero_and_a_real_goes_as_it_is():
    store = np.array([0.0, -0.0, 0.1, -3.0])
    assert _group("Boolean", size=4).values(store) == [False, False, True, True]
    assert store.tolist() == [0.0, 0.0, 1.0, 1.0]
    reals = np.array([0.1, -2.5])
    assert _group("Float64", fmi3=True, size=2).values(reals) == [0.1, -2.5]


@pytest.mark.parametrize("type_name, fmi3, items, value, expected", [
    ("Integer", False, None, np.nan, "expected a finite value, got nan"),
    ("Integer", False, None, np.inf, "expected a finite value, got inf"),
    ("Boolean", False, None, np.nan, "expected a finite value, got nan"),
    ("Integer", False, None, 2.0 ** 31, "expected a value an FMI Integer holds, in "
                                        "[-2147483648, 2147483647], got 2147483648.0"),
    ("Int64", True, None, 2.0 ** 63, "expected a value an FMI Int64 holds, in "
                                     "[-9223372036854775808, 9223372036854775807], "
                                     "got 9.223372036854776e+18"),
    ("UInt8", True, None, -0.6, "expected a value an FMI UInt8 holds, in [0, 255], got -0.6"),
    ("Enumeration", True, frozenset({1, 2, 5}), 2.6, "expected one of its items 1, 2, 5, got 2.6"),
])
def test_a_value_the_input_cannot_take_fails_naming_instance_and_variable(
        type_name, fmi3, items, value, expected):
    with pytest.raises(RunError) as error:
        _group(type_name, fmi3, items, size=2).values(np.array([1.0, value]))
    assert str(error.value) == f"component 'c' input 'n[2]' ({type_name}) {expected}"


def test_an_undeclared_unit_agrees_with_any_and_a_declared_one_only_with_itself():
    assert same_unit("", "m") and same_unit("K", "") and same_unit("", "")
    assert same_unit("1", "1") and same_unit("m/s", "m/s")
    assert not same_unit("1", "m") and not same_unit("m", "1") and not same_unit("m", "kg")


# ----- typed FMUs in scenarios -----------------------------------------------------------------
def _columns(path: Path) -> dict[str, list[float]]:
    result = simulate(load_scenario(path), progress=False)
    assert result.ok, result.error
    return {name: result.record[:, i].tolist()
            for i, name in enumerate(["time", *result.record_names])}


def _accumulated(values: list[float], step: float) -> list[float]:
    """x of LinearSystem(a=0, b=1, d=1) fed ``values``: its y feeds u through, so it steps after
    the FMU that feeds it and x(t + h) = x(t) + h u(t + h)."""
    return np.concatenate([[0.0], np.cumsum(np.array(values[1:]) * step)]).tolist()


FMI2_SCENARIO = """
    name: typed2
    step: 0.125
    stop: 1
    seed: 42
    components:
      ramp: {{type: Ramp, params: {{initial: -2.0, final: 2.0, duration: 1.0}}}}
      pot: {{type: Heater}}
      typed: {{fmu: {fmu}, params: {{offset: 10, prefix: ab, scale: 2.0, invert: true}},
               inputs: {{label: x}}}}
      sink: {{type: Heater}}
      acc: {{type: LinearSystem, params: {{a: 0.0, d: 1.0}}}}
    connections:
      - [ramp.value, typed.count]
      - [pot.temperature, typed.level]
      - [typed.level_out, sink.power]
      - [typed.count_out, acc.u]
    phases:
      - {{name: a, set: {{typed.enabled: true}}, duration: 0.5}}
      - {{name: b, set: {{typed.enabled: false, typed.label: hello, typed.prefix: ""}},
          duration: 0.5}}
    record: {{signals: ["typed.*", sink.temperature, acc.x]}}
"""


def test_fmi2_integer_boolean_string_and_unitless_ports_connect_record_and_are_set(
        typed, scenario_file):
    got = _columns(scenario_file(FMI2_SCENARIO.format(fmu=typed["fmi2"])))
    # the ramp's -2 .. 2 by 0.5, rounded half to even into the Integer input
    assert got["typed.count"] == [-2, -2, -1, 0, 0, 0, 1, 2, 2]
    assert got["typed.count_out"] == [8, 8, 9, 10, 10, 10, 11, 12, 12]
    assert got["typed.enabled"] == [1] * 5 + [0] * 4
    assert got["typed.enabled_out"] == [0] * 5 + [1] * 4  # enabled != invert
    assert got["typed.label_length"] == [3] * 5 + [5] * 4  # "ab" + "x", then "" + "hello"
    assert got["typed.seed_out"] == [42] * 9  # the scenario's seed
    assert got["typed.level"] == [293.15] * 9  # K into a Real without a unit
    assert got["typed.level_out"] == [2.0 * 293.15] * 9
    temperature = [293.15]
    for _ in range(8):  # no unit into W: the Heater's Euler step
        temperature.append(temperature[-1] + 0.125 * (2.0 * 293.15) / 10.0)
    assert got["sink.temperature"] == temperature
    assert got["acc.x"] == _accumulated(got["typed.count_out"], 0.125)


FMI3_SCENARIO = """
    name: typed3
    step: 0.125
    stop: 1
    seed: 42
    components:
      ramp: {{type: Ramp, params: {{initial: 0.0, final: 4.0, duration: 1.0}}}}
      pot: {{type: Heater}}
      typed: {{fmu: {fmu}, params: {{offset: -3, prefix: ab}}, inputs: {{label: x, mode: 2}}}}
      acc: {{type: LinearSystem, params: {{a: 0.0, d: 1.0}}}}
    connections:
      - [ramp.value, typed.count]
      - [pot.temperature, typed.level]
      - [typed.mode_out, acc.u]
    phases:
      - {{name: a, set: {{typed.enabled: true}}, duration: 0.5}}
      - {{name: b, set: {{typed.enabled: false, typed.label: hello, typed.mode: 5,
                         typed.prefix: ""}}, duration: 0.5}}
    record: {{signals: ["typed.*", acc.x]}}
"""


def test_fmi3_integer_boolean_string_enumeration_and_unitless_ports(typed, scenario_file):
    got = _columns(scenario_file(FMI3_SCENARIO.format(fmu=typed["fmi3"])))
    assert got["typed.count"] == [0, 0, 1, 2, 2, 2, 3, 4, 4]  # 0 .. 4 by 0.5 into an Int32
    assert got["typed.count_out"] == [-3, -3, -2, -1, -1, -1, 0, 1, 1]  # Int64 back
    assert got["typed.enabled"] == got["typed.enabled_out"] == [1] * 5 + [0] * 4
    assert got["typed.label_length"] == [3] * 5 + [5] * 4
    assert got["typed.mode"] == got["typed.mode_out"] == [2] * 5 + [5] * 4
    assert got["typed.seed_out"] == [42] * 9  # into a UInt64 seed
    assert got["typed.height"] == [293.15] * 9  # K in through no unit, out in m
    assert got["acc.x"] == _accumulated(got["typed.mode_out"], 0.125)


def test_an_fmi2_enumeration_input_is_connected_and_set_by_its_items(
        fmi2_enumeration, scenario_file, cli):
    got = _columns(scenario_file(f"""
        name: gear
        step: 0.5
        stop: 2
        components:
          ramp: {{type: Ramp, params: {{initial: 1.0, final: 3.0, duration: 0.5}}}}
          typed: {{fmu: {fmi2_enumeration}, params: {{offset: 10}}}}
          other: {{fmu: {fmi2_enumeration}}}
        connections:
          - [ramp.value, typed.count]
        phases:
          - {{name: high, set: {{other.count: 3}}, duration: 1}}
          - {{name: low, set: {{other.count: 1}}, duration: 1}}
        record: {{signals: [typed.count_out, other.count_out]}}
    """))
    assert got["typed.count_out"] == [11, 13, 13, 13, 13]
    assert got["other.count_out"] == [3, 3, 3, 1, 1]
    code, _, err = cli("check", scenario_file(
        f"name: g\nstep: 1\nstop: 1\ncomponents:\n  g: {{fmu: {fmi2_enumeration}, "
        "inputs: {count: 2}}\n"))
    assert code == 2 and err.endswith(":5: components.g.inputs.count: expected one of 1, 3 (the "
                                      "items of Gear: 1 low, 3 high), got 2\n"), err


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
@pytest.mark.parametrize("params, expected", [("{}", 9), ("{seed: 3}", 3)])
def test_an_integer_seed_parameter_takes_the_scenarios_seed_unless_set(
        typed, scenario_file, version, params, expected):
    got = _columns(scenario_file(f"""
        name: seeded
        step: 0.5
        stop: 0.5
        seed: 9
        components:
          typed: {{fmu: {typed[version]}, params: {params}}}
        record: {{signals: [typed.seed_out]}}
    """))
    assert got["typed.seed_out"] == [expected, expected]


def test_a_seed_the_fmu_cannot_hold_is_refused_where_the_seed_is_given(
        typed, scenario_file, cli):
    path = scenario_file(f"""
        name: seeded
        step: 0.5
        stop: 0.5
        seed: 3000000000
        components:
          typed: {{fmu: {typed['fmi2']}}}
    """)
    refused = ("the FMU parameter typed.seed takes the scenario's seed: expected a value in "
               "[-2.14748e+09, 2.14748e+09] (what an FMI Integer holds), got ")
    for command in ("check", "run"):
        code, _, err = cli(command, path)
        assert code == 2 and err == f"triflap: error: {path}:5: seed: {refused}3000000000\n"
    code, _, err = cli("run", path, "--seed", "2147483648", "--out", path.parent / "out")
    assert code == 2 and err == f"triflap: error: command line: --seed: {refused}2147483648\n"


def test_a_connected_value_that_is_no_enumeration_item_fails_the_run(typed, scenario_file):
    result = simulate(load_scenario(scenario_file(f"""
        name: items
        step: 0.125
        stop: 1
        components:
          ramp: {{type: Ramp, params: {{initial: 1.0, final: 3.0, duration: 1.0}}}}
          typed: {{fmu: {typed['fmi3']}}}
        connections:
          - [ramp.value, typed.mode]
    """)), progress=False)
    assert not result.ok and result.stop_time == 0.75  # 2.5 rounds to 2, 2.75 to 3: no item
    assert result.error == ("component 'typed' input 'mode' (Enumeration) expected one of its "
                            "items 1, 2, 5, got 2.75")


def test_a_nan_into_an_integer_input_is_refused_by_name(typed):
    component = FmuComponent("typed", {}, 0, fmu=typed["fmi2"])
    component.setup(0.0)
    try:
        component.inputs[component.index("count")] = np.nan
        with pytest.raises(RunError, match=r"^component 'typed' input 'count' \(Integer\) "
                                           "expected a finite value, got nan$"):
            component.initialize()
    finally:
        component.terminate()


# ----- bad input: one located line, exit 2 -------------------------------------------------------
BASE = """\
name: bad
step: 0.125
stop: 0.25
components:
  ramp: {type: Ramp}
  sink: {type: LinearSystem}
  typed: {fmu: FMU}
connections:
  - [ramp.value, typed.count]
phases:
  - {name: a, duration: 0.25}
"""
_TYPED = "  typed: {fmu: FMU}"
_WIRE = "  - [ramp.value, typed.count]"
_PHASE = "  - {name: a, duration: 0.25}"
_ITEMS = "(the items of Mode: 1 slow, 2 fast, 5 off)"

# (description, replaced line of BASE, its replacement, line, key, message)
BAD = [
    ("string into a Real input", _TYPED, "  typed: {fmu: FMU, inputs: {level: abc}}", 7,
     "components.typed.inputs.level", "expected a number, got 'abc'"),
    ("string into an integer parameter", _TYPED, "  typed: {fmu: FMU, params: {offset: abc}}",
     7, "components.typed.params.offset", "expected a number, got 'abc'"),
    ("unknown enumeration item", _TYPED, "  typed: {fmu: FMU, inputs: {mode: 3}}", 7,
     "components.typed.inputs.mode", f"expected one of 1, 2, 5 {_ITEMS}, got 3"),
    ("unknown enumeration item in a phase", _PHASE,
     "  - {name: a, set: {typed.mode: 4}, duration: 0.25}", 11, "phases[0].set.typed.mode",
     f"expected one of 1, 2, 5 {_ITEMS}, got 4"),
    ("fraction into an Integer input", _TYPED, "  typed: {fmu: FMU, inputs: {count: 2.5}}", 7,
     "components.typed.inputs.count", "expected an integer, got 2.5"),
    ("beyond an Int32", _TYPED, "  typed: {fmu: FMU, inputs: {count: 3000000000}}",
     7, "components.typed.inputs.count", "expected a value in [-2.14748e+09, 2.14748e+09] "
                                         "(what an FMI Int32 holds), got 3000000000"),
    ("number into a Boolean input", _TYPED, "  typed: {fmu: FMU, inputs: {enabled: 1}}", 7,
     "components.typed.inputs.enabled", "expected true or false"),
    ("number into a String input", _TYPED, "  typed: {fmu: FMU, inputs: {label: 3}}", 7,
     "components.typed.inputs.label", "expected a string"),
    ("a connected String input", _WIRE, "  - [ramp.value, typed.label]", 9, "connections[0][1]",
     "'typed.label' is a String input: a connection carries numbers"),
    ("a declared unit still mismatches", _WIRE, "  - [typed.height, sink.u]", 9, "connections[0]",
     "unit mismatch: 'typed.height' is in m, 'sink.u' in 1"),
    ("an expression reading a String", _PHASE,
     '  - {name: a, until: "typed.label > 0", timeout: 1}', 11, "phases[0].until",
     "'typed.label' is a String input; expressions read numbers"),
    ("recording a String", "phases:", 'record: {signals: ["typed.label"]}\nphases:', 10,
     "record.signals[0]", "'typed.label' matches no input or output"),
]


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_typed_input_gives_one_located_line_and_exit_2(case, typed, scenario_file, cli):
    _, old, new, line, key, message = case
    assert old in BASE
    path = scenario_file(BASE.replace(old, new, 1).replace("FMU", str(typed["fmi3"])))
    code, out, err = cli("check", path)
    assert code == 2, (out, err)
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert err.startswith(f"triflap: error: {path}:{line}: {key}: "), err
    assert message in err, err


def test_the_base_of_the_bad_cases_checks(typed, scenario_file, cli):
    code, _, err = cli("check", scenario_file(BASE.replace("FMU", str(typed["fmi3"]))))
    assert code == 0, err
