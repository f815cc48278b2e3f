"""The project's speed and precision in one table.

- Flight: track.yaml's real-time factor over its stepping loop, fused (the default) and one by
  one (``--no-fuse``), and its cost per communication step of 5 ms; beside RotorPy 3.0.0 when
  a peer interpreter is given (``--peer-python`` or ``$TRIFLAP_ROTORPY_PYTHON``, peer.py's
  alternating runs: medians), with the ratio. Track's position RMSE with the SE(3) extensions
  on (the scenario) and with docs/robot.md's exact law (``EXACT_LAW``), and the verified
  margins of its SE(3) loops (``triflap verify scenarios/track.yaml``): nominal and the worst
  over the parameter box, per axis.
- Whole runs as a user sees them, each a fresh process (median of RUNS): ``triflap list``,
  ``triflap check scenarios/track.yaml``, a warm ``triflap run scenarios/track.yaml`` (the
  compiled laws and the plan cached), and each endurance run.
- The other scenarios' real-time factors (scenario_speed.py's, best of RUNS), the master's own
  cost per trivial component, and sweep throughput on 1 and 2 local Dask workers (points per
  minute of wall time of SWEEP_POINTS first flights, the cluster's start included; parallel
  efficiency: the 2-worker throughput over twice the 1-worker one).

    python benchmarks/run.py                    # every row (several minutes)
    python benchmarks/run.py --runs 1           # one run each
    python benchmarks/run.py --peer-python /tmp/rotorpy_venv/bin/python
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the sibling benchmark scripts

from master_overhead import STEPS, chain, per_step_us  # noqa: E402
from peer import alternate, median, peer_interpreter, track_plan  # noqa: E402
from scenario_speed import SCENARIOS, best_run  # noqa: E402

from runner.scenario import Overrides, load_scenario  # noqa: E402
from runner.sweep.study import run_sweep  # noqa: E402

REALTIME = ("hover", "mission", "endurance_hover", "endurance_crawl")
ENDURANCE = ("endurance_hover", "endurance_crawl")
EXACT_LAW = (("se3.drag_feedforward", "0"), ("se3.integral_gain", "[0, 0, 0]"),  # every
             ("se3.attitude_integral_gain", "[0, 0]"),  # extension off, the Mixer on the
             ("se3.observer_bandwidth", "[0, 0, 0]"), ("mixer.duty_model", "throttle_map"))  # map
MASTER_COMPONENTS = 10
SWEEP_POINTS = 8
WIDTH = 52


def row(label: str, value: str) -> None:
    """One line of the table."""
    print(f"{label:{WIDTH}s} {value:>12s}")


def process_seconds(arguments: list[str], runs: int) -> float:
    """Median wall time of ``python -m runner.cli ARGUMENTS`` as a fresh process."""
    times = []
    for _ in range(runs):
        started = time.perf_counter()
        subprocess.run([sys.executable, "-m", "runner.cli", *arguments], check=True,
                       capture_output=True)
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def flight_rows(runs: int, peer: str | None) -> None:
    """track.yaml fused and one by one, beside RotorPy, and its RMSE with either law."""
    fused, alone = (best_run("track", Overrides(fuse=fuse), runs) for fuse in (None, False))
    track = load_scenario(SCENARIOS / "track.yaml")
    for name, result in (("fused", fused), ("one by one", alone)):
        row(f"track: real-time factor, {name}", f"{result.realtime_factor:.1f}x")
        row(f"track: us per 5 ms step, {name}",
            f"{track.step / result.realtime_factor * 1e6:.1f}")
    ours, theirs = alternate(runs, track.stop, peer_interpreter(peer), track_plan(track))
    rotorpy = median(theirs, "realtime_factor")
    row("RotorPy (SE3Control + MinSnap): real-time factor",
        "-" if rotorpy is None else f"{rotorpy:.2f}x")
    row("track / RotorPy, side by side (medians)",
        "-" if rotorpy is None else f"{median(ours, 'realtime_factor') / rotorpy:.1f}")
    exact = best_run("track", Overrides(EXACT_LAW), 1)
    row("track: position RMSE, with the extensions (m)",
        f"{fused.metrics['position_rmse_m']:.4f}")
    row("track: position RMSE, docs/robot.md's exact law (m)",
        f"{exact.metrics['position_rmse_m']:.4f}")
    margin_rows()


def margin_rows() -> None:
    """Gain and phase margins of track's SE(3) loops, nominal / worst over the box."""
    verified = json.loads(subprocess.run(
        [sys.executable, "-m", "runner.cli", "verify", str(SCENARIOS / "track.yaml"), "--json"],
        check=True, capture_output=True, text=True).stdout)["controllers"]["se3"]
    nominal, worst = verified["nominal"]["margins"], verified["box"]["worst_margins"]
    for axis in ("altitude", "roll", "x"):
        gain, phase = (f"{nominal[axis][key]:.1f} / {worst[axis][key]['value']:.1f}"
                       for key in ("gain_margin_db", "phase_margin_deg"))
        row(f"track verify, {axis}: GM dB, nominal / worst", gain)
        row(f"track verify, {axis}: PM deg, nominal / worst", phase)
    row("track verify: stable over the box", "yes" if verified["stable"] else "NO")


def whole_run_rows(runs: int) -> None:
    """Fresh processes: list, check, a warm track run, the endurance runs."""
    with tempfile.TemporaryDirectory() as folder:
        track = ["run", str(SCENARIOS / "track.yaml"), "--out", folder]
        process_seconds(track, 1)  # warms the caches
        row("triflap list: wall s", f"{process_seconds(['list'], runs):.2f}")
        row("triflap check scenarios/track.yaml: wall s",
            f"{process_seconds(['check', str(SCENARIOS / 'track.yaml')], runs):.2f}")
        row("triflap run scenarios/track.yaml (warm): wall s",
            f"{process_seconds(track, runs):.2f}")
        for name in ENDURANCE:
            run = ["run", str(SCENARIOS / f"{name}.yaml"), "--out", folder]
            row(f"triflap run scenarios/{name}.yaml: wall s", f"{process_seconds(run, 1):.1f}")


def sweep_throughput(workers: int, folder: Path) -> float:
    """Points per minute of a SWEEP_POINTS-point sweep of first flights on ``workers`` local
    processes."""
    sweep = folder / f"throughput{workers}.yaml"
    sweep.write_text(f"scenario: {SCENARIOS / 'first_flight.yaml'}\n"
                     f"seeds: {list(range(SWEEP_POINTS))}\nmetrics: [hover_altitude_rmse_m]\n")
    out = folder / f"out{workers}"
    out.mkdir()  # as the command's output folder is made before the sweep writes into it
    report = run_sweep(sweep, out, workers=workers, progress=False)
    assert report.statuses.get("ok") == SWEEP_POINTS, report.statuses
    return SWEEP_POINTS / report.wall_time_s * 60.0


def other_rows(runs: int) -> None:
    """The other scenarios' real-time factors, the master's cost, the sweeps."""
    for name in REALTIME:
        result = best_run(name, runs=runs)
        row(f"{name}: real-time factor (stepping)", f"{result.realtime_factor:.1f}x")
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        us = per_step_us(chain(MASTER_COMPONENTS, "{type: Trivial}", folder, STEPS), STEPS)
        row("master: us per step per trivial component", f"{us / MASTER_COMPONENTS:.2f}")
        one, two = sweep_throughput(1, folder), sweep_throughput(2, folder)
    row("sweep: points/min on 1 worker", f"{one:.1f}")
    row("sweep: points/min on 2 workers", f"{two:.1f}")
    row("sweep: parallel efficiency on 2 workers", f"{two / (2.0 * one):.0%}")


def main(runs: int, peer: str | None) -> None:
    """Print the table."""
    row("measure", "value")
    flight_rows(runs, peer)
    whole_run_rows(runs)
    other_rows(runs)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="runs per figure (default 3)")
    parser.add_argument("--peer-python", default=None, metavar="PATH",
                        help="a Python that imports rotorpy (default: $TRIFLAP_ROTORPY_PYTHON)")
    arguments = parser.parse_args()
    main(arguments.runs, arguments.peer_python)
