"""Shared helpers: scenario files in a temporary folder, in-process CLI calls, and the size of
the fuzz tests (``--fuzz-examples N`` or ``TRIFLAP_FUZZ_EXAMPLES=N``), whose figures are
reported at the end of the session."""
from __future__ import annotations

import collections
import os
import textwrap
from pathlib import Path

import pytest

import blocks  # noqa: F401  (registers the test-only LinearSystem)
from components.base import Component, Input, Output, Parameter
from components.registry import component_types
from runner.cli import main
from runner.export import export_type


class Heater(Component):
    """Test block with SI units: a lumped thermal mass driven by a power input."""

    capacity = Parameter(10.0, "J/K", "heat capacity")
    power = Input(0.0, "W", "heating power")
    temperature = Output(293.15, "K", "temperature")

    def do_step(self, t: float, h: float) -> None:
        """Euler step of C T' = P."""
        self.temperature = self.temperature + h * self.power / self.capacity


FUZZ_FIGURES = pytest.StashKey[collections.Counter]()


def pytest_addoption(parser: pytest.Parser) -> None:
    """``--fuzz-examples N``: the documents each fuzz test tries (its own default without it)."""
    parser.addoption("--fuzz-examples", type=int, default=None, metavar="N",
                     help="documents per fuzz test (default: $TRIFLAP_FUZZ_EXAMPLES, or the "
                          "test's own small number)")


def pytest_configure(config: pytest.Config) -> None:
    """A tally of the fuzz tests' outcomes for the session."""
    config.stash[FUZZ_FIGURES] = collections.Counter()


def pytest_terminal_summary(terminalreporter, exitstatus: int, config: pytest.Config) -> None:
    """The fuzz tests' figures, when any ran."""
    figures = config.stash[FUZZ_FIGURES]
    if figures:
        terminalreporter.write_line("fuzz figures: " + ", ".join(
            f"{outcome}: {count}" for outcome, count in sorted(figures.items())))


@pytest.fixture
def fuzz_examples(request: pytest.FixtureRequest) -> int | None:
    """The number of documents asked for (--fuzz-examples, else TRIFLAP_FUZZ_EXAMPLES), or None."""
    given = request.config.getoption("--fuzz-examples")
    if given is None and os.environ.get("TRIFLAP_FUZZ_EXAMPLES"):
        given = int(os.environ["TRIFLAP_FUZZ_EXAMPLES"])
    return given


@pytest.fixture
def fuzz_figures(request: pytest.FixtureRequest) -> collections.Counter:
    """The session's tally of fuzz outcomes, by outcome."""
    return request.config.stash[FUZZ_FIGURES]


@pytest.fixture
def scenario_file(tmp_path: Path):
    """Write a scenario (dedented YAML) into tmp_path and return its path."""
    def write(text: str, name: str = "scenario.yaml") -> Path:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text))
        return path
    return write


@pytest.fixture
def cli(capsys):
    """Run the triflap CLI in-process: returns (exit code, stdout, stderr)."""
    def run(*args: str) -> tuple[int, str, str]:
        try:
            code = main([str(a) for a in args])
        except SystemExit as exit_:  # argparse rejects bad arguments this way
            code = exit_.code
        captured = capsys.readouterr()
        return code, captured.out, captured.err
    return run


def builtin_types() -> dict[str, type[Component]]:
    """The component types this package defines (the test blocks left out)."""
    return {name: cls for name, cls in component_types().items()
            if cls.__module__.startswith("components.")}


@pytest.fixture(scope="session")
def exported(tmp_path_factory) -> dict[str, Path]:
    """The FMU of every built-in component type, by type name, built once per session."""
    out = tmp_path_factory.mktemp("exported")
    return {name: export_type(name, out) for name in builtin_types()}


class Picky(Component):
    """Test block that refuses a negative gain when instantiated."""

    gain = Parameter(1.0, "1", "must be >= 0")
    y = Output(0.0, "1", "output")

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        if self.gain < 0:
            raise ValueError(f"gain must be >= 0, got {self.gain}")
