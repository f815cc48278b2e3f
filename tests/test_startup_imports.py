"""Listing the types and checking a scenario import none of the libraries that only a run, a
plot, a sweep or an FMU needs (their import is most of a command's start-up)."""
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RUN_ONLY = {"scipy", "matplotlib", "dask", "distributed", "fmpy", "pythonfmu"}


def _imported_after(argv: list[str]) -> set[str]:
    """The top-level packages a fresh interpreter holds after ``triflap ARGV``."""
    probe = ("import json, sys, runner.cli\n"
             f"runner.cli.main({argv!r})\n"
             "print(json.dumps(sorted({name.split('.')[0] for name in sys.modules})))")
    done = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                          text=True, check=True)
    return set(json.loads(done.stdout.splitlines()[-1]))


def test_list_imports_no_run_library_nor_jsonschema():
    unwanted = RUN_ONLY | {"jsonschema"}  # no document is read
    assert not _imported_after(["list"]) & unwanted


def test_check_imports_no_run_library_but_the_ordering_of_the_system():
    imported = _imported_after(["check", "scenarios/track.yaml"])
    assert "scipy" in imported  # check orders the system: scipy's strongly connected components
    assert not imported & (RUN_ONLY - {"scipy"})
