"""Swap-in from the command line: hover.yaml with an instance replaced by its exported FMU runs
exactly as the native scenario (``--swap``, checked with ``compare``)."""
from __future__ import annotations

from pathlib import Path

import pytest

from runner.cli import main
from runner.compare_command import compare_runs
from runner.fmu import FmuComponent
from runner.build import build
from runner.scenario import Overrides, load_scenario
from runner.swap import swap_in

HOVER = Path(__file__).resolve().parents[1] / "scenarios" / "hover.yaml"
SHORT = ("--stop", "2.5", "--seed", "7")  # into the climb; a seed that is not the FMU's start
SWAPS = [("actuator", "FlappingActuator"), ("airframe", "Airframe"), ("battery", "Battery"),
         ("attitude", "AttitudeController"), ("gust", "Gust")]


def _run(out: Path, *args: str) -> int:
    return main(["run", str(HOVER), *SHORT, "--out", str(out), *args])


@pytest.fixture(scope="module")
def native(tmp_path_factory) -> tuple[Path, int]:
    """The native hover run's folder and exit code."""
    out = tmp_path_factory.mktemp("native")
    return out, _run(out)


@pytest.mark.parametrize("instance,type_name", SWAPS)
def test_swapped_run_equals_the_native_run(native, exported, tmp_path, instance, type_name):
    folder, code = native
    assert _run(tmp_path, "--swap", f"{instance}={exported[type_name]}") == code
    comparison = compare_runs(folder, tmp_path)
    assert comparison.within(1e-9)
    assert comparison.largest[1] == 0.0  # bit for bit: the same code on the same doubles
    assert comparison.rows[0] == 251 and len(comparison.deviations) == 21


def test_the_fmu_takes_over_every_value_of_the_native_instance(exported):
    scenario = load_scenario(HOVER, Overrides((("robot.mass", "0.04"),), seed=7))
    native = scenario.components["battery"]
    swapped = swap_in(scenario, [f"battery={exported['Battery']}",
                                 f"airframe={exported['Airframe']}"])
    battery, airframe = swapped.components["battery"], swapped.components["airframe"]
    declared = {v.name for v in native.variables if v.causality == "parameter"}
    assert set(battery.params) == declared  # the seed parameter takes the instance's seed
    assert battery.every == native.every == 4
    assert airframe.params["mass"] == 0.04  # the robot's physical value
    assert airframe.feedthrough == build(scenario).component("airframe").feedthrough()
    fmu = build(swapped).component("battery")
    assert isinstance(fmu, FmuComponent) and fmu.parameters["seed"] == 7


@pytest.mark.parametrize("swap,message", [
    ("nobody={Battery}", "unknown instance 'nobody'"),
    ("battery", "expected INSTANCE=PATH.fmu, got 'battery'"),
    ("battery=missing.fmu", "missing.fmu: FMU file not found"),
    ("battery={Imu}", "the FMU's variables are not those of battery (Battery): it has no "
                      "parameter 'capacity'"),
])
def test_bad_swaps_are_one_line_and_exit_2(cli, exported, swap, message):
    code, _, err = cli("check", HOVER, "--swap", swap.format(**exported))
    assert code == 2 and err.count("\n") == 1 and message in err and "Traceback" not in err


def _results(folder: Path, text: str) -> Path:
    folder.mkdir()
    (folder / "results.csv").write_text(text)
    return folder


def test_compare_names_the_signal_beyond_the_tolerance(cli, tmp_path):
    a = _results(tmp_path / "a", "time,x,y\n0,1,2\n1,1.5,nan\n")
    b = _results(tmp_path / "b", "time,x,y\n0,1,2\n1,1.500001,nan\n")
    code, out, _ = cli("compare", a, b)
    assert code == 1 and "largest deviation 1e-06 (x); tolerance 1e-09: BEYOND" in out
    assert cli("compare", a, b, "--tol", "1e-5")[0] == 0
    assert cli("compare", a, a)[1].splitlines()[-1] == \
        "largest deviation 0; tolerance 1e-09: within"


def test_compare_reports_what_only_one_run_has(cli, tmp_path):
    a = _results(tmp_path / "a", "time,x,y\n0,1,2\n1,1,2\n")
    b = _results(tmp_path / "b", "time,x,z\n0,1,nan\n")
    code, out, _ = cli("compare", a, b)
    assert code == 1
    assert "only in A: y" in out and "only in B: z" in out and "rows: 2 in A, 1 in B" in out


def test_compare_refuses_a_folder_without_results(cli, tmp_path):
    code, _, err = cli("compare", tmp_path, tmp_path)
    assert code == 2 and err.count("\n") == 1 and "cannot read the run's results" in err
