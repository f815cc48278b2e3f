"""The native FMUs (AirframeNative, FlappingActuatorNative): valid, free of Python, and the
twins of the Python components."""
from __future__ import annotations

import json
import math
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from components.base import INPUT, OUTPUT, variable_names
from components.codegen import find_compiler
from components.plant.actuator import FlappingActuator
from components.plant.airframe import Airframe
from runner.fmu import fmu_variables
from runner.native_description import bounds
from runner.native_fmu import export_native
from tests.peers import run_peer

pytestmark = pytest.mark.skipif(find_compiler() is None, reason="no C compiler")

STEP = 0.005  # s, the communication step
WEIGHT = Airframe.mass.start * Airframe.gravity.start  # N
INPUT_NAMES = [n for v in Airframe.variables if v.causality == INPUT for n in variable_names(v)]
OUTPUT_NAMES = [n for v in Airframe.variables if v.causality == OUTPUT for n in variable_names(v)]


@pytest.fixture(scope="session")
def native_fmus(tmp_path_factory):
    """The native FMUs by model identifier, built once for the session."""
    return {path.stem: path for path in export_native(tmp_path_factory.mktemp("native"))}


@pytest.fixture()
def fmu_path(native_fmus):
    """AirframeNative.fmu."""
    return native_fmus["AirframeNative"]


@pytest.fixture()
def slave(native_fmus, tmp_path):
    """A factory of initialised fmpy instances of AirframeNative, or of the FMU ``identifier``
    (parameters as keyword arguments)."""
    made, unzipped = [], {}

    def make(identifier="AirframeNative", **parameters):
        path = native_fmus[identifier]
        description = read_model_description(path)
        references = {v.name: v.valueReference for v in description.modelVariables}
        if identifier not in unzipped:  # once: a library in use is never overwritten
            unzipped[identifier] = extract(path, tmp_path / identifier)
        fmu = FMU2Slave(guid=description.guid, unzipDirectory=unzipped[identifier],
                        modelIdentifier=identifier, instanceName="native")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        for name, value in parameters.items():
            setter = fmu.setBoolean if isinstance(value, bool) else fmu.setReal
            setter([references[name]], [value])
        fmu.exitInitializationMode()
        made.append(fmu)
        return fmu, references

    yield make
    for fmu in made:
        fmu.terminate()
        fmu.freeInstance()


def drive(t: float, inputs: np.ndarray) -> None:
    """Inputs at t: lifts that take off (0.2-0.5 s), climb, hover, then land (after 1.6 s),
    with vibration, wind, traction and a yaw torque."""
    share = np.interp(t, [0.0, 0.2, 0.5, 1.0, 1.0001, 1.6, 1.6001], [0, 0, 1.15, 1.15, 1.0,
                                                                        1.0, 0.93])
    inputs[:] = 0.0
    inputs[0:3] = np.array([1.0, 1.01, 0.995]) * share * WEIGHT / 3
    inputs[3:6] = 0.01 * math.sin(40 * t)
    inputs[6:9] = 0.005 * math.cos(20 * t)
    inputs[9] = 1e-5
    inputs[10:13] = (0.1, -0.05, 0.0)
    inputs[13:15] = (0.02, 0.0)
    inputs[15] = 0.1
    inputs[16] = 1.0


def test_they_are_named_apart_from_the_pythonfmu_exports(native_fmus):
    assert sorted(native_fmus) == ["AirframeNative", "FlappingActuatorNative"]


@pytest.mark.parametrize("identifier", ["AirframeNative", "FlappingActuatorNative"])
def test_fmpy_finds_no_problem(native_fmus, identifier):
    assert validate_fmu(str(native_fmus[identifier])) == []


@pytest.mark.parametrize("identifier", ["AirframeNative", "FlappingActuatorNative"])
def test_the_library_needs_no_python(native_fmus, identifier, tmp_path):
    library = tmp_path / f"{identifier}.so"
    with zipfile.ZipFile(native_fmus[identifier]) as archive:
        library.write_bytes(archive.read(f"binaries/linux64/{identifier}.so"))
    linked = subprocess.run(["ldd", str(library)], capture_output=True, text=True).stdout
    assert "libpython" not in linked and "casadi" not in linked
    exported = subprocess.run(["nm", "-D", "--defined-only", str(library)], capture_output=True,
                              text=True).stdout.split()
    assert all(name.startswith("fmi2") for name in exported[2::3])


@pytest.mark.parametrize("component", [Airframe, FlappingActuator])
def test_it_declares_the_components_variables(native_fmus, component):
    native = {v.name: v for v in fmu_variables(native_fmus[f"{component.type_name}Native"])}
    assert list(native) == [v.name for v in component.variables]
    for var in component.variables:
        got = native[var.name]
        assert (got.causality, got.unit, got.description) == (var.causality, var.unit,
                                                              var.description)
        if var.causality == OUTPUT:
            assert got.depends_on == var.depends_on  # the hand-over's inputs, or none
        else:
            assert got.start == var.start
        assert bounds(got) == bounds(var)  # FMI's min and max: the valid range


def test_it_follows_the_python_airframe_through_take_off_and_landing(slave):
    fmu, references = slave()
    inputs, outputs = ([references[n] for n in names] for names in (INPUT_NAMES, OUTPUT_NAMES))
    airframe = Airframe("airframe")
    airframe.setup(0.0)
    airframe.initialize()
    worst = np.abs(np.array(fmu.getReal(outputs)) - airframe.outputs).max()
    touching = []
    for k in range(600):
        drive(k * STEP, airframe.inputs)
        fmu.setReal(inputs, list(airframe.inputs))
        fmu.doStep(k * STEP, STEP)
        airframe.do_step(k * STEP, STEP)
        worst = max(worst, np.abs(np.array(fmu.getReal(outputs)) - airframe.outputs).max())
        touching.append(airframe.on_ground)
    assert np.count_nonzero(np.diff(touching)) >= 2  # took off and landed
    assert worst <= 1e-6


@pytest.mark.parametrize("parameters", [
    {"start_on_ground": False, "initial_position[3]": 0.5, "initial_yaw": 0.7},
    {"start_on_ground": False, "initial_position[3]": 0.5, "initial_roll": 1.2,
     "initial_pitch": -0.3},
    {"held": True, "mass": 0.05, "arm_length": 0.06}])
def test_parameters_act_as_on_the_component(slave, parameters):
    fmu, references = slave(**parameters)
    values = {"initial_position": (0.0, 0.0, 0.5)} if "initial_position[3]" in parameters else {}
    airframe = Airframe("airframe", {**{k: v for k, v in parameters.items() if "[" not in k},
                                     **values})
    airframe.setup(0.0)
    airframe.initialize()
    outputs = [references[n] for n in OUTPUT_NAMES]
    for k in range(40):
        fmu.doStep(k * STEP, STEP)
        airframe.do_step(k * STEP, STEP)
    assert np.abs(np.array(fmu.getReal(outputs)) - airframe.outputs).max() <= 1e-9


def test_it_takes_a_hand_over_as_the_python_airframe(slave):
    """While handover is 1 the state and outputs are the handed-over ones (a tipped body
    turning), and the body falls on from there when it drops to 0."""
    fmu, references = slave()
    inputs = [references[n] for n in INPUT_NAMES]
    outputs = [references[n] for n in OUTPUT_NAMES]
    airframe = Airframe("airframe")
    airframe.setup(0.0)
    airframe.initialize()
    worst, grounded = 0.0, []
    for k in range(60):
        angle = 0.02 * k
        airframe.lift = (0.1, 0.11, 0.12)
        airframe.handover = 1.0 if k < 40 else 0.0
        airframe.handover_position = (0.01 * angle, 0.0, 0.05)
        airframe.handover_velocity = (0.002, 0.0, -0.01)
        airframe.handover_quaternion = (math.cos(angle), math.sin(angle), 0.0, 0.0)
        airframe.handover_body_rates = (4.0, 0.0, 0.0)
        airframe.handover_acceleration = (0.1, 0.2, -1.0)
        fmu.setReal(inputs, list(airframe.inputs))
        fmu.doStep(k * STEP, STEP)
        airframe.do_step(k * STEP, STEP)
        worst = max(worst, np.abs(np.array(fmu.getReal(outputs)) - airframe.outputs).max())
        grounded.append(airframe.on_ground)
    assert grounded[:40] == [1.0] * 40 and worst <= 1e-9


def test_state_round_trips(slave):
    fmu, references = slave()
    outputs = [references[n] for n in OUTPUT_NAMES]
    lifts = [references[f"lift[{i}]"] for i in (1, 2, 3)]
    fmu.setReal(lifts, [0.13, 0.13, 0.13])
    for k in range(20):
        fmu.doStep(k * STEP, STEP)
    saved = fmu.getFMUstate()
    serialised = fmu.serializeFMUstate(saved)
    for k in range(20, 40):
        fmu.doStep(k * STEP, STEP)
    after = fmu.getReal(outputs)
    for state in (saved, fmu.deSerializeFMUstate(serialised)):
        fmu.setFMUstate(state)
        for k in range(20, 40):
            fmu.doStep(k * STEP, STEP)
        assert fmu.getReal(outputs) == after
        fmu.freeFMUstate(state)


def test_parameters_outside_their_range_and_outputs_are_refused(slave):
    with pytest.raises(FMICallException, match="fmi2SetReal"):
        slave(mass=0.0)  # a body has mass
    fmu, references = slave()
    with pytest.raises(FMICallException, match="fmi2SetReal"):
        fmu.setReal([references["mass"]], [0.05])  # a parameter, after initialisation
    with pytest.raises(FMICallException, match="fmi2SetReal"):
        fmu.setReal([references["position[1]"]], [0.0])  # an output
    fmu.setReal([references["vibration_share"]], [1.5])  # an input is the model's to take


def test_fmpy_simulates_a_take_off(fmu_path):
    lift = 0.04 * WEIGHT  # over a third of the weight on each module
    result = simulate_fmu(str(fmu_path), stop_time=1.0, output_interval=STEP,
                          start_values={f"lift[{i}]": WEIGHT / 3 + lift for i in (1, 2, 3)},
                          output=["position[3]", "on_ground"])
    assert result["on_ground"][0] == 1.0 and result["on_ground"][-1] == 0.0
    assert result["position[3]"][-1] > 0.1


LIBCOSIM_RUN = """
import json, sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

path, step, lifts, outputs, steps = sys.argv[1], float(sys.argv[2]), *map(json.loads, sys.argv[3:])
log_output_level(CosimLogLevel.WARNING)
execution = CosimExecution.from_step_size(step_size=round(step * 1e9))
slave = execution.add_local_slave(CosimLocalSlave(fmu_path=path, instance_name="airframe"))
observer, override = CosimObserver.create_last_value(), CosimManipulator.create_override()
execution.add_observer(observer)
execution.add_manipulator(override)
rows = []
for lift, count in zip(lifts, steps):
    override.slave_real_values(slave, outputs["lift"], lift)
    assert execution.step(count)
    rows.append(observer.last_real_values(slave, outputs["y"]))
print(json.dumps(rows))
"""


def test_libcosim_runs_it(fmu_path):
    references = {v.name: v.valueReference for v in read_model_description(fmu_path)
                  .modelVariables}
    phases = [([WEIGHT / 3 * 1.1] * 3, 120), ([WEIGHT / 3 * 0.9] * 3, 240)]
    lifts, steps = zip(*phases)
    plan = {"lift": [references[f"lift[{i}]"] for i in (1, 2, 3)],
            "y": [references[n] for n in OUTPUT_NAMES]}
    printed = run_peer(LIBCOSIM_RUN, str(fmu_path), str(STEP), json.dumps(lifts),
                       json.dumps(plan), json.dumps(steps))
    rows = json.loads(printed.strip().splitlines()[-1])
    airframe = Airframe("airframe")
    airframe.setup(0.0)
    airframe.initialize()
    k = 0
    for (lift, count), row in zip(phases, rows):
        airframe.lift[:] = lift
        for _ in range(count):
            airframe.do_step(k * STEP, STEP)
            k += 1
        assert np.abs(np.array(row) - airframe.outputs).max() <= 1e-6
    assert rows[0][OUTPUT_NAMES.index("on_ground")] == 0.0  # in the air after 0.6 s
    assert rows[1][OUTPUT_NAMES.index("on_ground")] == 1.0  # landed again


def test_the_actuator_follows_the_python_one_through_spin_up_stall_and_coasting(slave):
    fmu, references = slave("FlappingActuatorNative", **{"initial_frequency[2]": 5.0,
                                                          "initial_crank_angle[3]": -1.0})
    names = [[n for v in FlappingActuator.variables if v.causality == causality
              for n in variable_names(v)] for causality in (INPUT, OUTPUT)]
    inputs, outputs = ([references[n] for n in group] for group in names)
    modules = FlappingActuator("actuator", {"initial_frequency": (0.0, 5.0, 0.0),
                                            "initial_crank_angle": (0.0, 0.0, -1.0)})
    modules.setup(0.0)
    modules.initialize()
    worst = np.abs(np.array(fmu.getReal(outputs)) - modules.outputs).max()
    for k in range(400):
        t = k * STEP
        throttle = np.clip([2 * t, 0.8 - 0.5 * t, 0.6 * math.sin(3 * t) + 0.3], 0.0, 1.0)
        modules.inputs[:] = [*throttle, 4.1 - 0.2 * t, 0.0, 0.05 if 0.5 < t < 1.0 else 0.0,
                             -1e-4]  # a crank held by a large load, then let go
        fmu.setReal(inputs, list(modules.inputs))
        fmu.doStep(t, STEP)
        modules.do_step(t, STEP)
        worst = max(worst, np.abs(np.array(fmu.getReal(outputs)) - modules.outputs).max())
    assert worst <= 1e-6
