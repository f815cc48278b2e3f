"""FMU export: every component type as an FMI 2.0 co-simulation FMU that validates, declares
what the component declares, runs in fmpy and saves and restores its state."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from components.base import OUTPUT, PARAMETER
from components.ranges import Choices, Range
from components.registry import component_types
from components.scalars import SEED
from peers import run_peer
from conftest import builtin_types
from runner.export import catalogue, export_all
from runner.fmu import fmu_variables
from runner.fmu_types import fmi_type

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted(builtin_types())


def test_every_shipped_type_is_exported_under_its_name(exported):
    assert sorted(exported) == SHIPPED
    assert all(path.name == f"{name}.fmu" for name, path in exported.items())
    assert len(SHIPPED) == 25  # the figure reported for `triflap export --all`


def test_export_all_builds_every_registered_type(tmp_path, monkeypatch):
    types = {name: component_types()[name] for name in ("Ramp", "YawDisturbance")}
    monkeypatch.setattr("runner.export.component_types", lambda: types)
    assert export_all(tmp_path) == [tmp_path / "Ramp.fmu", tmp_path / "YawDisturbance.fmu"]


@pytest.mark.parametrize("type_name", SHIPPED)
def test_fmpy_finds_no_problem(exported, type_name):
    assert validate_fmu(str(exported[type_name])) == []


def _bounds(valid, kind: type = float) -> tuple:
    """A range's (min, max) as FMI writes them: an FMI 2 Integer holds 32 bits, so an open end
    of an integer's range is the type's own limit."""
    if isinstance(valid, Choices) and not isinstance(valid.values[0], str):
        return min(valid.values), max(valid.values)
    low, high = (valid.minimum, valid.maximum) if isinstance(valid, Range) else (None, None)
    if kind is int:
        integer = fmi_type("Integer", fmi3=False)
        low = integer.low if low is None else low
        high = integer.high if high is None else high
    return low, high


@pytest.mark.parametrize("type_name", SHIPPED)
def test_the_fmu_declares_what_the_component_declares(exported, type_name):
    cls = component_types()[type_name]
    imported = {v.name: v for v in fmu_variables(exported[type_name])}
    assert list(imported) == [v.name for v in cls.variables] + ["seed"]
    feedthrough = cls(type_name).feedthrough()
    for var in cls.variables:
        got = imported[var.name]
        assert (got.causality, got.unit, got.size, got.description, got.tunable) == \
            (var.causality, var.unit if var.kind is float else "", var.size, var.description,
             var.tunable), var.name
        if var.causality != OUTPUT:
            assert got.start == var.start, var.name
        if var.kind in (int, float):
            assert _bounds(got.valid, var.kind) == _bounds(var.valid, var.kind), var.name
    assert {name: set(inputs) for name, inputs in feedthrough.items()} == \
        {v.name: set(imported[v.name].depends_on) for v in cls.variables if v.causality == OUTPUT}


def test_seed_is_an_integer_parameter_starting_at_zero(exported):
    seed = {v.name: v for v in read_model_description(exported["Gust"]).modelVariables}["seed"]
    assert (seed.type, seed.causality, seed.start, seed.min) == ("Integer", PARAMETER, "0", "0")
    assert seed.description == SEED.description


def test_strict_and_integer_bounds_become_inclusive_limits(exported):
    variables = {v.name: v for v in read_model_description(exported["Battery"]).modelVariables}
    assert variables["capacity"].min == "0.0"  # > 0 C, written as the bound it borders on
    crawl = {v.name: v for v in read_model_description(exported["CrawlContact"]).modelVariables}
    assert (crawl["table_points[1]"].type, crawl["table_points[1]"].min) == ("Integer", "2")


def test_simulate_fmu_runs_it_as_the_component_runs(exported):
    """fmpy's own master against the native Battery, 2 s at 3 A."""
    result = simulate_fmu(str(exported["Battery"]), stop_time=2.0, output_interval=0.5,
                          start_values={"current": 3.0}, output=["soc", "voltage"])
    cls = component_types()["Battery"]
    battery = cls("Battery")
    battery.setup(0.0)
    battery.current = 3.0
    battery.initialize()
    for k in range(4):
        battery.do_step(0.5 * k, 0.5)
    assert result["soc"][-1] == pytest.approx(battery.soc, abs=1e-12)
    assert result["voltage"][-1] == pytest.approx(battery.voltage, abs=1e-12)


def _instance(path: Path, name: str) -> tuple[FMU2Slave, dict[str, int]]:
    description = read_model_description(path)
    slave = FMU2Slave(guid=description.guid, unzipDirectory=extract(path),
                      modelIdentifier=description.coSimulation.modelIdentifier,
                      instanceName=name)
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return slave, {v.name: v.valueReference for v in description.modelVariables}


def _advance(slave: FMU2Slave, references: list[int], start: int, steps: int) -> np.ndarray:
    for k in range(start, start + steps):
        slave.doStep(currentCommunicationPoint=0.02 * k, communicationStepSize=0.02)
    return np.array(slave.getReal(references))


def test_state_is_saved_restored_and_serialized_through_fmpy(exported):
    """The yaw disturbance's random walk: a restored state gives the same draws again."""
    slave, refs = _instance(exported["YawDisturbance"], "imbalance")
    torque = [refs["yaw_torque"]]
    _advance(slave, torque, 0, 25)
    saved = slave.getFMUstate()
    serialized = slave.serializeFMUstate(saved)
    ahead = _advance(slave, torque, 25, 25)
    slave.setFMUstate(saved)
    np.testing.assert_array_equal(_advance(slave, torque, 25, 25), ahead)
    slave.setFMUstate(slave.deSerializeFMUstate(serialized))
    np.testing.assert_array_equal(_advance(slave, torque, 25, 25), ahead)
    assert ahead[0] != _advance(slave, torque, 50, 25)[0]  # the walk does move
    slave.freeFMUstate(saved)
    slave.terminate()
    slave.freeInstance()


def _native_roll_torques(new_kp: float | None) -> list[float]:
    """The native controller's roll torque after 5 and 10 steps of a 0.1 rad roll error, its
    roll angle gain set to ``new_kp`` after the fifth (unless None)."""
    native = component_types()["AttitudeController"]("attitude")
    native.setup(0.0)
    native.roll = 0.1
    native.initialize()
    torques = []
    for k in range(10):
        native.do_step(0.02 * k, 0.02)
        if k == 4:
            torques.append(native.torque[0])
            if new_kp is not None:
                native.set_parameter("angle_kp", (new_kp, native.angle_kp[1]))
    return torques + [native.torque[0]]


def test_a_tunable_parameter_reaches_the_component(exported):
    """The roll angle gain changed halfway: the FMU's torques are the native controller's,
    and the change shows."""
    slave, refs = _instance(exported["AttitudeController"], "attitude")
    slave.setReal([refs["roll"]], [0.1])
    torque = [refs["torque[1]"]]
    before = _advance(slave, torque, 0, 5)[0]
    slave.setReal([refs["angle_kp[1]"]], [12.0])
    after = _advance(slave, torque, 5, 5)[0]
    assert [before, after] == _native_roll_torques(12.0)
    assert after != _native_roll_torques(None)[1]
    slave.terminate()
    slave.freeInstance()


def test_export_refuses_an_unknown_type_in_one_line(cli, tmp_path):
    code, _, err = cli("export", "Nope", "-o", tmp_path)
    assert code == 2 and err.count("\n") == 1 and "unknown component type 'Nope'" in err
    code, _, err = cli("export", "-o", tmp_path)
    assert code == 2 and "give one component type, --all or --native" in err
    code, _, err = cli("export", "Ramp", "--native", "-o", tmp_path)
    assert code == 2 and "give one component type, --all or --native" in err


def test_export_command_writes_the_file(cli, tmp_path):
    code, out, _ = cli("export", "Ramp", "-o", tmp_path)
    assert code == 0 and out == f"wrote {tmp_path / 'Ramp.fmu'}\n"
    assert validate_fmu(str(tmp_path / "Ramp.fmu")) == []


def test_export_native_writes_the_native_fmus(cli, tmp_path):
    code, out, _ = cli("export", "--native", "-o", tmp_path)
    names = ("AirframeNative.fmu", "FlappingActuatorNative.fmu")
    assert code == 0 and out == "".join(f"wrote {tmp_path / name}\n" for name in names)
    assert [validate_fmu(str(tmp_path / name)) for name in names] == [[], []]


def test_the_fmus_readme_lists_every_shipped_type():
    table = catalogue(builtin_types())
    assert table in (ROOT / "fmus" / "README.md").read_text(), \
        "regenerate the table of fmus/README.md: triflap export --catalogue"


LIBCOSIM_BATTERY = """
import sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

execution = CosimExecution.from_step_size(step_size=int(0.01e9))
battery = execution.add_local_slave(CosimLocalSlave(fmu_path=sys.argv[1],
                                                    instance_name="battery"))
observer = CosimObserver.create_last_value()
execution.add_observer(observer)
manipulator = CosimManipulator.create_override()
execution.add_manipulator(manipulator)
refs = {v.name.decode(): v.reference for v in execution.slave_variables(battery)}
manipulator.slave_real_values(battery, [refs["current"]], [3.0])
execution.simulate_until(target_time=int(2e9))
print("soc", repr(observer.last_real_values(battery, [refs["soc"]])[0]))
"""


def test_libcosim_runs_an_exported_fmu(exported):
    """An external master (the example of fmus/README.md): 2 s at 3 A, as the native Battery."""
    lines = run_peer(LIBCOSIM_BATTERY, str(exported["Battery"])).splitlines()  # and its log
    soc = float(next(line for line in lines if line.startswith("soc ")).split()[1])
    battery = component_types()["Battery"]("battery")
    battery.setup(0.0)
    battery.current = 3.0
    battery.initialize()
    for k in range(200):
        battery.do_step(0.01 * k, 0.01)
    assert soc == pytest.approx(battery.soc, abs=1e-12)
    assert soc == pytest.approx(0.99561403508772, abs=1e-12)
