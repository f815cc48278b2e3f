"""Listing the types and checking a scenario import none of the libraries that only a run, a
plot, a sweep or an FMU needs (their import is most of a command's start-up); a command imports
the modules of the component types it names alone, and the other commands' modules only when it
is one of them."""
import json
import subprocess
import sys
from pathlib import Path

from components.registry import COMPONENT_ROOMS

ROOT = Path(__file__).resolve().parent.parent
RUN_ONLY = {"scipy", "matplotlib", "dask", "distributed", "fmpy", "pythonfmu"}


def _modules_after(argv: list[str]) -> set[str]:
    """The modules a fresh interpreter holds after ``triflap ARGV``."""
    probe = ("import json, sys, runner.cli\n"
             f"runner.cli.main({argv!r})\n"
             "print(json.dumps(sorted(sys.modules)))")
    done = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                          text=True, check=True)
    return set(json.loads(done.stdout.splitlines()[-1]))


def _imported_after(argv: list[str]) -> set[str]:
    """The top-level packages a fresh interpreter holds after ``triflap ARGV``."""
    return {name.split(".")[0] for name in _modules_after(argv)}


def _rooms(modules: set[str]) -> set[str]:
    """The modules of the component rooms among ``modules``."""
    return {name for name in modules
            if any(name == room or name.startswith(room + ".") for room in COMPONENT_ROOMS)}


def test_list_imports_no_component_nor_numpy_nor_a_document_library():
    modules = _modules_after(["list"])
    assert not {name.split(".")[0] for name in modules} & (
        RUN_ONLY | {"numpy", "casadi", "pymunk", "yaml", "jsonschema", "tqdm"})
    assert not _rooms(modules) and "runner.plan_command" not in modules


def test_describe_imports_the_module_of_its_type_alone():
    assert _rooms(_modules_after(["describe", "Battery"])) == {"components.plant",
                                                               "components.plant.battery"}


def test_check_imports_no_run_library():
    imported = _imported_after(["check", "scenarios/track.yaml"])  # ordered without a cycle
    assert not imported & RUN_ONLY and "pymunk" not in imported  # no scipy, no crawl in it


def test_a_check_without_fmus_reads_no_fmu_nor_the_installed_distributions():
    modules = _modules_after(["check", "scenarios/track.yaml"])  # its types are built-ins
    assert not {"runner.fmu", "importlib.metadata"} & modules


def test_a_second_check_of_the_same_files_imports_no_jsonschema():
    _imported_after(["check", "scenarios/track.yaml"])  # its documents are found valid once
    assert "jsonschema" not in _imported_after(["check", "scenarios/track.yaml"])
