"""External FMI masters for the tests, kept out of the project's environment.

libcosim (the ``libcosimpy`` package) is a peer: it runs our FMUs and SSP files as another tool
would, so it is never a dependency of triflap. ``peer_python()`` gives a Python that has it: the
interpreter named by ``$TRIFLAP_PEER_PYTHON``, or a venv of its own under the cache folder
(``$TRIFLAP_CACHE``, default ``~/.cache/triflap``), made on first use from the package registry.
That venv sees the test environment's packages through a ``.pth`` file, because the FMUs that
pythonfmu builds run Python code that imports triflap's components in whatever process loads
them. Without the registry the tests that need the peer are skipped, with the reason.
"""
from __future__ import annotations

import os
import subprocess
import sys
import venv
from pathlib import Path

import pytest

from components.cache import CACHE_ENV

PEER_ENV = "TRIFLAP_PEER_PYTHON"
LIBCOSIMPY = "libcosimpy==0.0.6"


def peer_python() -> Path:
    """A Python interpreter that imports libcosimpy and this test environment's packages."""
    given = os.environ.get(PEER_ENV)
    if given:
        return Path(given)
    folder = Path(os.environ.get(CACHE_ENV, Path.home() / ".cache" / "triflap")) / "peers"
    python = folder / "bin" / "python"
    if not python.exists():
        venv.create(folder, with_pip=True)
    if subprocess.run([python, "-c", "import libcosimpy"], capture_output=True).returncode:
        installed = subprocess.run([python, "-m", "pip", "install", "-q", LIBCOSIMPY],
                                   capture_output=True, text=True)
        if installed.returncode:
            pytest.skip(f"libcosimpy could not be installed: {installed.stderr.strip()[-300:]}")
    _see_this_environment(python)
    return python


def _see_this_environment(python: Path) -> None:
    site = subprocess.run([python, "-c", "import site; print(site.getsitepackages()[0])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    here = [p for p in sys.path if p and Path(p).is_dir()]
    (Path(site) / "triflap_tests.pth").write_text("\n".join(here) + "\n")


def run_peer(script: str, *args: str, timeout: float = 300) -> str:
    """Run a Python script text in the peer interpreter; its stdout, or the test fails with
    its stderr."""
    done = subprocess.run([peer_python(), "-c", script, *args], capture_output=True, text=True,
                          timeout=timeout)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout
