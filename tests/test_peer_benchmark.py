"""benchmarks/peer.py runs to its table: triflap alone when RotorPy cannot be found, and side by
side with RotorPy when $TRIFLAP_ROTORPY_PYTHON names an interpreter that imports it."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ROTORPY_ENV = "TRIFLAP_ROTORPY_PYTHON"
ROW_LABELS = ("simulated time (s)", "real-time factor (x)", "position RMSE (m)",
              "stepping wall time (s)")
SHORT_STOP = "1.5"  # s: past the reference's start at 1 s, so the RMSE has samples


def run_benchmark(*options: str) -> list[str]:
    """The lines peer.py prints with one short run of each side; the test fails on exit != 0."""
    done = subprocess.run([sys.executable, ROOT / "benchmarks" / "peer.py", "--runs", "1",
                           "--stop", SHORT_STOP, *options], cwd=ROOT, capture_output=True,
                          text=True, env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout.splitlines()


def table_cells(lines: list[str]) -> dict[str, list[str]]:
    """Each table row's cells after its label: triflap, RotorPy, their ratio."""
    return {label: line[len(label):].split() for line in lines for label in ROW_LABELS
            if line.startswith(label)}


def test_without_peer_says_so_in_one_line_and_prints_triflap_alone(tmp_path):
    lines = run_benchmark("--peer-python", str(tmp_path / "missing" / "python"))
    assert [line for line in lines if "RotorPy not found" in line] == [lines[0]]
    assert lines[1].startswith("median of 1 runs")
    cells = table_cells(lines)
    assert list(cells) == list(ROW_LABELS)
    for triflap, rotorpy, ratio in cells.values():
        assert float(triflap) > 0 and rotorpy == ratio == "-"
    assert cells["simulated time (s)"][0] == "1.50"
    assert lines[-1].startswith("load average (1, 5, 15 min): ")


def test_with_rotorpy_prints_both_and_their_ratio():
    python = os.environ.get(ROTORPY_ENV)
    if not python or not Path(python).exists() or subprocess.run(
            [python, "-c", "import rotorpy"], capture_output=True).returncode:
        pytest.skip(f"${ROTORPY_ENV} names no interpreter that imports rotorpy")
    cells = table_cells(run_benchmark())
    assert list(cells) == list(ROW_LABELS)
    for triflap, rotorpy, ratio in cells.values():
        assert float(ratio) == pytest.approx(float(triflap) / float(rotorpy), rel=0.05)
