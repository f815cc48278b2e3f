"""Declared ranges: what a parameter or input accepts, refused where the value was written.

Each value outside its declaration is bad input (exit 2, one line naming the file, line, key and
the range), wherever it is set: a component's params or inputs, ``robot:``, a phase's ``set``,
``--set``, or a component built in Python. Every built-in parameter declares its range, its
choices or ``any`` on purpose. A failing run names where a non-finite value began.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from components.base import Component, Input, Output, Parameter
from components.plant.battery import Battery
from components.ranges import Choices, Range, Text, above, at_least, between, one_of
from conftest import builtin_types
from fmu_files import with_model_description

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


# ----- the declarations ---------------------------------------------------------------------
def test_a_range_says_what_it_expects_and_why():
    with pytest.raises(ValueError, match=r"^expected a value > 0 kg \(a mass\), got 0$"):
        above(0.0, "a mass").check(0.0, "kg")
    with pytest.raises(ValueError, match=r"^expected a value in \[0, 1\], got 1.5$"):
        between(0.0, 1.0).check(1.5, "1")
    with pytest.raises(ValueError, match=r"^expected a value >= 2, got 1 at \[1\]$"):
        at_least(2).check((1, 3))
    with pytest.raises(ValueError, match=r"^expected one of online, table, got 'fast'$"):
        one_of("online", "table").check("fast")
    assert [str(r) for r in (above(0.0), at_least(0.0), between(0.0, 1.0), Range())] == \
        ["> 0", ">= 0", "[0, 1]", "any"]
    assert (above(0.0).minimum, above(0.0).maximum) == (0.0, None)  # FMI's min, max


def test_a_declaration_that_refuses_its_own_start_fails_at_once():
    with pytest.raises(ValueError, match="expected a value > 0"):
        Parameter(0.0, "s", "a step", valid=above(0.0))


def test_a_component_built_in_python_refuses_a_value_outside_its_range():
    with pytest.raises(ValueError, match=r"parameter 'initial_soc' of cell \(Battery\): "
                                         r"expected a value in \[0, 1\]"):
        Battery("cell", {"initial_soc": 1.5})
    assert Battery("cell", {"initial_soc": 0.5}).initial_soc == 0.5


def test_every_builtin_parameter_declares_its_range_choices_or_any():
    undeclared = [f"{name}.{var.name}" for name, cls in builtin_types().items()
                  for var in cls.variables if var.causality == "parameter"
                  and var.valid is None and var.kind is not bool and not var.is_path]
    assert not undeclared, f"declare valid= (components/ranges.py) for {undeclared}"
    for cls in builtin_types().values():
        for var in cls.variables:
            kinds = (Choices, Text) if var.kind is str else (Range, Choices)
            if var.valid is not None:
                assert isinstance(var.valid, kinds), (cls.type_name, var.name)
                var.valid.check(var.start, var.unit)  # every default is valid


def test_the_parameter_ranges_page_is_current(cli):
    code, out, _ = cli("ranges", *builtin_types())
    assert code == 0 and out == (ROOT / "docs" / "parameter_ranges.md").read_text(), \
        "regenerate: triflap ranges > docs/parameter_ranges.md"


def test_describe_shows_ranges_and_choices(cli):
    _, out, _ = cli("describe", "Battery")
    assert out.splitlines()[0].split()[:6] == ["name", "causality", "unit", "start", "valid",
                                               "description"]
    rows = {line.split()[0]: line.split() for line in out.splitlines()[1:]}
    assert rows["initial_soc"][:6] == ["initial_soc", "parameter", "1", "1", "[0,", "1]"]
    assert rows["capacity"][:5] == ["capacity", "parameter+", "C", "1368", ">"]
    _, out, _ = cli("describe", "CrawlContact")
    assert "online|table" in next(line for line in out.splitlines() if line.startswith("mode "))


# ----- refused where it was written ---------------------------------------------------------
PLANT = f"""\
name: ranges
extends: {SCENARIOS / 'base.yaml'}
stop: 0.1
components:
  battery: {{params: {{initial_soc: 1.0}}}}
  actuator: {{inputs: {{throttle: [0.5, 0.5, 0.5]}}}}
phases:
  - {{name: hold, set: {{"actuator.throttle[1]": 0.5}}, duration: 0.1}}
"""


@pytest.mark.parametrize("change, line, key, message", [
    (("initial_soc: 1.0", "initial_soc: 1.5"), 5, "components.battery.params.initial_soc",
     "expected a value in [0, 1] (a state of charge: empty to full), got 1.5"),
    (("throttle: [0.5, 0.5, 0.5]", "throttle: [0.5, 1.2, 0.5]"), 6,
     "components.actuator.inputs.throttle", "expected a value in [0, 1] (a PWM duty), got 1.2 "
     "at [2]"),
    (('throttle[1]": 0.5', 'throttle[1]": -0.5'), 8,
     "phases[0].set.actuator.throttle[1]", "expected a value in [0, 1] (a PWM duty), got -0.5"),
    (("stop: 0.1", "stop: 0.1\nrobot: {mass: 0}"), 4, "robot.mass",
     "expected a value > 0 kg (a body has mass), got 0"),
])
def test_a_value_outside_its_range_is_refused_at_its_place(scenario_file, cli, change, line, key,
                                                            message):
    path = scenario_file(PLANT.replace(*change))
    code, out, err = cli("check", path)
    assert code == 2 and not out
    assert err == f"triflap: error: {path}:{line}: {key}: {message}\n"


def test_a_tunable_parameter_set_by_a_phase_keeps_its_range(scenario_file, cli):
    text = (f"name: ground_phase\nextends: {SCENARIOS / 'figure8.yaml'}\nstop: 1\nphases:\n"
            "  - {name: slow, set: {ground.distance_kp: -1}, duration: 1}\n")
    code, _, err = cli("check", scenario_file(text))
    assert code == 2 and ":5: phases[0].set.ground.distance_kp: expected a value >= 0" in err


def test_a_choice_outside_the_choices_is_refused(scenario_file, cli):
    text = (f"name: path\nextends: {SCENARIOS / 'figure8.yaml'}\ncomponents:\n"
            "  follower: {params: {shape: circle}}\n")
    code, _, err = cli("check", scenario_file(text))
    assert code == 2 and err.endswith(
        ":4: components.follower.params.shape: expected one of figure8, polyline, got 'circle'\n")


def test_an_inertia_that_is_no_bodys_is_refused_at_robot(cli):
    code, _, err = cli("check", SCENARIOS / "track.yaml",
                       "--set", "robot.inertia=[1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 3e-4]")
    assert code == 2 and err == ("triflap: error: command line: --set robot.inertia: expected "
                                 "principal moments no one of which exceeds the sum of the other "
                                 "two, got [0.0001, 0.0001, 0.0003] kg.m2\n")


# ----- the impossible physics of the issue, each refused before anything steps ------------------
@pytest.mark.parametrize("scenario, setting, message", [
    ("track", "mocap.latency=-0.01", "mocap.latency: expected a value >= 0 s (a delay; 0: none), "
     "got -0.01"),
    ("track", "gust.min_advection_speed=0", "gust.min_advection_speed: expected a value > 0 m/s"),
    ("track", "robot.mass=0", "robot.mass: expected a value > 0 kg (a body has mass), got 0"),
    ("track", "robot.mass=-0.0374", "robot.mass: expected a value > 0 kg"),
    ("track", "robot.arm_length=0", "robot.arm_length: expected a value > 0 m"),
    ("track", "battery.initial_soc=1.5", "battery.initial_soc: expected a value in [0, 1]"),
    ("ground", "crawl.mode=bogus", "crawl.mode: expected one of online, table, got 'bogus'"),
])
def test_impossible_physics_is_bad_input_before_the_run(cli, tmp_path, scenario, setting,
                                                        message):
    code, out, err = cli("run", SCENARIOS / f"{scenario}.yaml", "--set", setting,
                         "--out", tmp_path)
    assert code == 2 and not out and err.count("\n") == 1
    assert err.startswith(f"triflap: error: command line: --set {message}")


# ----- the FMU's min and max ----------------------------------------------------------------
@pytest.fixture(scope="module")
def bounded_fmu(tmp_path_factory) -> Path:
    """The test linear-system FMU with min 0, max 10 written on its parameter b."""
    from pythonfmu.builder import FmuBuilder
    out = tmp_path_factory.mktemp("bounded")
    built = Path(FmuBuilder.build_FMU(ROOT / "tests" / "fmu_models" / "linear_system_slave.py",
                                      dest=out))
    return with_model_description(built, out / "bounded.fmu", _bound_b)


def _bound_b(xml: str) -> str:
    start = xml.index('name="b"')
    real = xml.index("<Real", start)
    return xml[:real] + '<Real min="0" max="10"' + xml[real + len("<Real"):]


def test_an_fmus_min_and_max_are_its_range(bounded_fmu, scenario_file, cli):
    _, out, _ = cli("describe", bounded_fmu)
    assert next(line for line in out.splitlines() if line.startswith("b ")).split()[4:6] == \
        ["[0,", "10]"]
    text = f"name: f\nstep: 0.1\nstop: 0.1\ncomponents:\n  m: {{fmu: {bounded_fmu}, " \
           "params: {b: 20}}\n"
    code, _, err = cli("check", scenario_file(text))
    assert code == 2 and ":5: components.m.params.b: expected a value in [0, 10] (the FMU's min " \
                         "and max), got 20" in err


# ----- blame: where a non-finite value began --------------------------------------------------
class Quantiser(Component):
    """Test block that rounds its input to an integer, as a sensor's ADC does (raises on inf)."""

    u = Input(0.0, "K", "value to quantise")
    counts = Output(0.0, "1", "the rounded value")

    def do_step(self, t: float, h: float) -> None:
        """int() of the input: OverflowError or ValueError on a non-finite one."""
        self.counts = float(int(self.u))


def test_a_failing_run_names_where_the_non_finite_value_began(scenario_file, cli, tmp_path):
    text = """\
        name: blow_up
        step: 0.1
        stop: 1
        components:
          pot: {type: Heater, params: {capacity: 1.0e-300}, inputs: {power: 1.0e10}}
          adc: {type: Quantiser}
        connections:
          - [pot.temperature, adc.u]
        """
    code, _, _ = cli("run", scenario_file(text), "--out", tmp_path)
    error = json.loads((tmp_path / "summary.json").read_text())["error"]
    assert code == 1
    assert error.startswith("component 'pot' variable 'temperature' is inf at t = 0.1 s; "
                            "then component 'adc': OverflowError")
