"""export-ssp: the scenario's system as an SSP 1.0 archive, run by libcosim and fmpy's
simulate_ssp against the native master under Jacobi."""
from __future__ import annotations

import textwrap
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest

pytest.importorskip("pythonfmu")
from pythonfmu.builder import FmuBuilder  # noqa: E402

from runner.scenario import load_scenario  # noqa: E402
from runner.ssp import NAMESPACES, SSD_NAME  # noqa: E402
from ssp_masters import deviations, fmpy_run, libcosim_run, native_run  # noqa: E402

MODELS = Path(__file__).parent / "fmu_models"

# Two linear systems in a loop, a vector gain fed by start
# values of its inputs into another: parameters, input start values, scalar and vector wires.
SYSTEM = """
    name: fmu_system
    step: 0.01
    stop: 1
    algorithm: jacobi
    components:
      one: {{fmu: {linear}, params: {{a: -1.0, b: 0.8, x0: 1.0}}, feedthrough: {{y: [], x: []}}}}
      two: {{fmu: {linear}, params: {{a: -3.0, b: 1.5, x0: -0.5}}}}
      gain: {{fmu: {vector}, params: {{gain: 3.0}}, inputs: {{u: [1.0, 2.0, 3.0]}}}}
      again: {{fmu: {vector}}}
    connections:
      - [one.y, two.u]
      - [two.y, one.u]
      - [gain.y, again.u]
"""
SIGNALS = ["one.y", "one.x", "two.y", "two.x", "gain.y[1]", "gain.y[3]", "again.y[1]",
           "again.y[2]", "again.y[3]"]


@pytest.fixture(scope="session")
def test_fmus(tmp_path_factory) -> dict[str, Path]:
    """The FMI 2.0 test FMUs, built once per session."""
    out = tmp_path_factory.mktemp("ssp_fmus")
    return {name: Path(FmuBuilder.build_FMU(MODELS / f"{model}.py", dest=out))
            for name, model in (("linear", "linear_system_slave"),
                                ("vector", "vector_gain_slave"))}


@pytest.fixture
def fmu_system(test_fmus, scenario_file, cli, tmp_path):
    """Export SYSTEM: (scenario, archive, CLI stderr)."""
    def export():
        path = scenario_file(SYSTEM.format(**test_fmus))
        archive = tmp_path / "system.ssp"
        code, out, err = cli("export-ssp", path, "-o", archive)
        assert code == 0, err
        return load_scenario(path), archive, err
    return export


def _ssd(archive: Path) -> ET.Element:
    with zipfile.ZipFile(archive) as files:
        return ET.fromstring(files.read(SSD_NAME))


def test_archive_holds_the_system_and_validates(fmu_system):
    from fmpy.ssp.ssd import read_ssd
    _, archive, _ = fmu_system()
    with zipfile.ZipFile(archive) as files:
        assert sorted(files.namelist()) == [SSD_NAME, "resources/LinearSystemSlave.fmu",
                                            "resources/VectorGainSlave.fmu"]
    system = read_ssd(str(archive)).system  # validates against the SSP 1.0 schema
    assert [c.name for c in system.elements] == ["one", "two", "gain", "again"]
    wires = {(c.startElement, c.startConnector, c.endElement, c.endConnector)
             for c in system.connections}
    assert ("gain", "y[2]", "again", "u[2]") in wires and ("two", "y", "one", "u") in wires
    assert len(wires) == 5


def test_bindings_carry_parameters_and_input_start_values(fmu_system):
    _, archive, _ = fmu_system()
    root = _ssd(archive)
    gain = root.find(".//ssd:Component[@name='gain']", NAMESPACES)
    values = {p.get("name"): p[0].get("value")
              for p in gain.iterfind(".//ssv:Parameter", NAMESPACES)}
    assert values == {"gain": "3.0", "u[1]": "1.0", "u[2]": "2.0", "u[3]": "3.0"}
    connectors = [c.get("name") for c in gain.iterfind(".//ssd:Connector", NAMESPACES)]
    assert connectors == ["y[1]", "y[2]", "y[3]"]  # an unconnected input keeps its binding
    experiment = root.find("ssd:DefaultExperiment", NAMESPACES)
    assert (experiment.get("startTime"), experiment.get("stopTime")) == ("0.0", "1.0")
    step = experiment.find(".//osp:FixedStepAlgorithm", NAMESPACES)
    assert step.get("baseStepSize") == "0.01"


def _report(master: str, found: dict[str, float]) -> None:
    worst = max(found, key=found.get)
    print(f"\n{master} vs native Jacobi: max abs deviation {found[worst]:.3g} ({worst}); "
          + ", ".join(f"{name} {value:.3g}" for name, value in found.items()))


def test_libcosim_runs_the_archive_as_the_native_master(fmu_system):
    """Exact: libcosim hands the outputs at t0 on before the first step, as Jacobi does (with
    an output that feeds through at t0 it reads the FMU during initialisation, before a
    pythonfmu slave has computed it)."""
    scenario, archive, _ = fmu_system()
    found = deviations(libcosim_run(archive, SIGNALS), native_run(scenario, SIGNALS), SIGNALS)
    _report("libcosim", found)
    assert max(found.values()) < 1e-12


def test_fmpy_runs_the_archive_as_the_native_master(fmu_system):
    """simulate_ssp starts the connected inputs at 0 over the first step: the loop's signals
    differ by what that first step did (decaying), and by nothing else."""
    scenario, archive, _ = fmu_system()
    got = fmpy_run(archive, SIGNALS)
    found = deviations(got, native_run(scenario, SIGNALS), SIGNALS)
    _report("fmpy", found)
    assert found["again.y[2]"] == 0.0 and 1e-3 < found["two.y"] < 0.02
    same_start = deviations(got, native_run(scenario, SIGNALS, fmpy_start=True), SIGNALS)
    _report("fmpy, first step unfed in both,", same_start)
    assert max(same_start.values()) < 1e-12


WARNED = """
    name: warned
    step: 0.01
    stop: 0.1
    components:
      one: {{fmu: {linear}, every: 2, feedthrough: {{y: [], x: []}}}}
      two: {{fmu: {linear}}}
    connections:
      - [one.y, two.u]
    phases:
      - {{name: settle, duration: 0.05}}
      - {{name: hold, set: {{one.u: 1.0}}, duration: 0.05}}
    record: {{signals: [two.x], every: 0.02}}
    metrics:
      final_x: {{final: two.x}}
"""


def test_what_ssp_cannot_say_is_one_warning_line_per_kind(test_fmus, scenario_file, cli,
                                                          tmp_path):
    code, _, err = cli("export-ssp", scenario_file(WARNED.format(**test_fmus)), "-o",
                       tmp_path / "warned.ssp")
    assert code == 0, err
    lines = err.splitlines()
    kinds = [line.split(".yaml: ", 1)[1].split(" ")[0] for line in lines]
    assert kinds == ["phases", "metrics", "record:", "every", "algorithm", "feedthrough"], err
    assert all(line.startswith("triflap: warning: ") for line in lines)
    assert "settle, hold" in lines[0] and "one: 2" in lines[3]
    hint = _ssd(tmp_path / "warned.ssp").find(".//osp:StepSizeHint", NAMESPACES)
    assert hint.get("value") == "0.02"


@pytest.mark.parametrize("case", ["missing scenario", "not .ssp", "unwritable", "a folder"])
def test_bad_input_is_one_line_and_exit_2(test_fmus, scenario_file, cli, tmp_path, case):
    scenario = scenario_file(SYSTEM.format(**test_fmus))
    blocked = tmp_path / "file"
    blocked.write_text("")
    given = {"missing scenario": (tmp_path / "nothing.yaml", tmp_path / "x.ssp"),
             "not .ssp": (scenario, tmp_path / "x.zip"),
             "unwritable": (scenario, blocked / "x.ssp"),
             "a folder": (scenario, tmp_path / "folder.ssp")}[case]
    (tmp_path / "folder.ssp").mkdir()
    code, out, err = cli("export-ssp", *given[:1], "-o", given[1])
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert err.startswith("triflap: error: ") and "Traceback" not in err


PLANT = """
    name: plant
    extends: {base}
    stop: 0.2
    seed: 7
    algorithm: jacobi
    components:
      battery: {{every: 1}}
      actuator: {{inputs: {{throttle: [0.95, 0.9, 0.85]}}}}
      airframe: {{params: {{held: false}}}}
"""
BASE = Path(__file__).parents[1] / "scenarios" / "base.yaml"


def test_native_types_bind_their_values_with_ssv_types_and_the_seed(scenario_file):
    from fmpy.ssp.ssd import validate_tree
    from lxml import etree
    from runner.ssp import system_description
    scenario = load_scenario(scenario_file(PLANT.format(base=BASE)))
    names = list(scenario.components)
    root = system_description(scenario, {n: f"resources/{n}.fmu" for n in names}, names)
    validate_tree(etree.fromstring(ET.tostring(root)), "SystemStructureDescription.xsd")
    bound = {(c.get("name"), p.get("name")): (p[0].tag.split("}")[1], p[0].get("value"))
             for c in root.iterfind(".//ssd:Component", NAMESPACES)
             for p in c.iterfind(".//ssv:Parameter", NAMESPACES)}
    assert bound[("airframe", "held")] == ("Boolean", "false")
    assert bound[("battery", "seed")] == ("Integer", "7")
    assert bound[("actuator", "throttle[3]")] == ("Real", "0.85")
    assert ("actuator", "throttle[1]") not in {
        (c.get("name"), k.get("name")) for c in root.iterfind(".//ssd:Component", NAMESPACES)
        for k in c.iterfind(".//ssd:Connector", NAMESPACES)}  # unconnected: no connector


PLANT_SIGNALS = ["battery.voltage", "battery.soc", "actuator.frequency[1]",
                 "actuator.lift[2]", "actuator.total_current", "airframe.position[3]",
                 "airframe.velocity[3]", "airframe.pitch"]


@pytest.fixture(scope="session")
def plant(tmp_path_factory):
    """The plant (battery, actuator, airframe on constant throttles) exported once, with its
    native types as FMUs: (scenario, archive)."""
    from runner.cli import main
    folder = tmp_path_factory.mktemp("plant")
    path = folder / "plant.yaml"
    path.write_text(textwrap.dedent(PLANT.format(base=BASE)))
    assert main(["export-ssp", str(path), "-o", str(folder / "plant.ssp")]) == 0
    return load_scenario(path), folder / "plant.ssp"


@pytest.mark.parametrize("master", ["libcosim", "fmpy"])
def test_the_plant_runs_in_both_masters_as_natively(plant, master):
    """The native types exported: the same run in libcosim; in fmpy, once the native run also
    starts the connected inputs at 0 (the deviation without that is reported)."""
    scenario, archive = plant
    got = {"libcosim": libcosim_run, "fmpy": fmpy_run}[master](archive, PLANT_SIGNALS)
    found = deviations(got, native_run(scenario, PLANT_SIGNALS), PLANT_SIGNALS)
    _report(f"{master}, plant", found)
    if master == "fmpy":
        found = deviations(got, native_run(scenario, PLANT_SIGNALS, fmpy_start=True),
                           PLANT_SIGNALS)
        _report("fmpy, plant, first step unfed in both,", found)
    assert max(found.values()) < 1e-12
