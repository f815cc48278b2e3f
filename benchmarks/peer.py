"""triflap against RotorPy, its nearest Python peer, side by side on one machine: real-time
factor and position RMSE of an SE(3) controller following a minimum-snap path.

triflap flies scenarios/track.yaml (its SE(3) controller after a minimum-snap reference through
six waypoints in 10 s, from 1 s to 11 s, with the estimator, gusts and the yaw imbalance; 12 s
simulated), timed like benchmarks/scenario_speed.py: the stepping loop alone, set-up apart; its
RMSE is the scenario's position_rmse_m (from 1 s, against its reference). RotorPy 3.0.0 flies the
same waypoints, read from track.yaml's plan_text, for the same simulated time, in
benchmarks/peer_rotorpy.py: its Crazyflie, SE3Control and MinSnap at its default 100 Hz, timed
over Environment.run, its RMSE over every step against its own reference. RotorPy's MinSnap
allocates the segments' times by length at one average speed, so its path lasts the same 10 s
but not 2 s a segment (the note line gives its durations). The two alternate ``--runs`` times;
the table gives the median of each, with the ratio triflap / RotorPy, and the machine's load
average before and after, since the machine is shared.

RotorPy is a peer in a venv of its own, never a dependency of triflap; this script installs
nothing. It runs RotorPy in the interpreter given by ``--peer-python`` or
``$TRIFLAP_ROTORPY_PYTHON``, else in this Python; when that interpreter is missing or does not
import rotorpy, it says so in one line and prints triflap's figures alone.

    PYTHONPATH=. python3 benchmarks/peer.py --peer-python /tmp/rotorpy_venv/bin/python
    PYTHONPATH=. python3 benchmarks/peer.py --runs 1 --stop 2     # quick, triflap alone
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the sibling benchmark scripts

from peer_rotorpy import NOT_IMPORTABLE  # noqa: E402
from scenario_speed import SCENARIOS, best_run  # noqa: E402

from components.planning.spec import PlanSpec, parse_plan_text  # noqa: E402
from runner.scenario import Overrides, load_scenario  # noqa: E402
from runner.specs import Scenario  # noqa: E402

SCENARIO = "track"
RUNS = 5
ROTORPY_ENV = "TRIFLAP_ROTORPY_PYTHON"
PEER_SCRIPT = Path(__file__).resolve().parent / "peer_rotorpy.py"
ROWS = (("simulated time (s)", "simulated_s", "{:.2f}"),
        ("real-time factor (x)", "realtime_factor", "{:.2f}"),
        ("position RMSE (m)", "position_rmse_m", "{:.4f}"),
        ("stepping wall time (s)", "wall_time_s", "{:.4g}"))


class PeerMissing(Exception):
    """No interpreter that imports RotorPy."""


def track_plan(track: Scenario) -> PlanSpec:
    """The plan that track.yaml's reference flies, as the scenario writes it."""
    reference = track.components["reference"]
    return parse_plan_text(reference.params["plan_text"],
                           reference.location.child("params").child("plan_text"))


def peer_interpreter(given: str | None) -> Path:
    """The Python to run RotorPy in: ``given``, else $TRIFLAP_ROTORPY_PYTHON, else this one."""
    return Path(given or os.environ.get(ROTORPY_ENV) or sys.executable)


def triflap_figures(stop: float) -> dict:
    """One run of track.yaml to ``stop``: the time reached, its stepping's wall time and
    real-time factor, its position RMSE."""
    result = best_run(SCENARIO, Overrides(stop=stop), runs=1)
    return {"simulated_s": result.stop_time, "wall_time_s": result.stepping_time_s,
            "realtime_factor": result.realtime_factor,
            "position_rmse_m": result.metrics["position_rmse_m"]}


def rotorpy_figures(python: Path, plan: PlanSpec, stop: float) -> dict:
    """One RotorPy flight of the plan to ``stop`` in ``python``; PeerMissing without RotorPy."""
    if not python.exists():
        raise PeerMissing(f"{python} does not exist")
    done = subprocess.run([python, PEER_SCRIPT, json.dumps(plan.waypoints),
                           repr(sum(plan.durations)), "--stop", repr(stop)],
                          capture_output=True, text=True)
    if done.returncode == NOT_IMPORTABLE:
        raise PeerMissing(f"{done.stderr.strip()} (give --peer-python or ${ROTORPY_ENV})")
    if done.returncode:
        sys.exit(f"RotorPy's run failed in {python}:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout.splitlines()[-1])


def alternate(runs: int, stop: float, python: Path, plan: PlanSpec
              ) -> tuple[list[dict], list[dict]]:
    """triflap's and RotorPy's figures, one run of each in turn; RotorPy's empty without it."""
    triflap, rotorpy = [], []
    peer: Path | None = python
    for _ in range(runs):
        triflap.append(triflap_figures(stop))
        if peer is not None:
            try:
                rotorpy.append(rotorpy_figures(peer, plan, stop))
            except PeerMissing as why:
                print(f"RotorPy not found, triflap alone: {why}")
                peer = None
    return triflap, rotorpy


def median(figures: list[dict], key: str) -> float | None:
    """The median of one figure over the runs; None when no run has it."""
    values = [f[key] for f in figures if f.get(key) is not None]
    return statistics.median(values) if values else None


def cell(value: float | None, form: str) -> str:
    """A table cell: the value in its format, '-' when there is none."""
    return "-" if value is None else form.format(value)


def print_table(triflap: list[dict], rotorpy: list[dict]) -> None:
    """The medians side by side with their ratio triflap / RotorPy."""
    print(f"{'median of ' + str(len(triflap)) + ' runs':24s} {'triflap':>10s} {'RotorPy':>10s} "
          f"{'triflap/RotorPy':>16s}")
    for label, key, form in ROWS:
        ours, theirs = median(triflap, key), median(rotorpy, key)
        ratio = ours / theirs if ours is not None and theirs else None
        print(f"{label:24s} {cell(ours, form):>10s} {cell(theirs, form):>10s} "
              f"{cell(ratio, '{:.3g}'):>16s}")
    if rotorpy:
        durations = ", ".join(f"{d:.2f}" for d in rotorpy[0]["segment_durations_s"])
        print(f"RotorPy's MinSnap segments: {durations} s")


def load_average() -> str:
    """The machine's load average over 1, 5 and 15 minutes."""
    return " ".join(f"{load:.2f}" for load in os.getloadavg())


def main(runs: int, stop: float | None, given_python: str | None) -> None:
    """Alternate the two to ``stop`` (default track.yaml's), then print the table and the load
    average."""
    before = load_average()
    track = load_scenario(SCENARIOS / f"{SCENARIO}.yaml")
    triflap, rotorpy = alternate(runs, track.stop if stop is None else stop,
                                 peer_interpreter(given_python), track_plan(track))
    print_table(triflap, rotorpy)
    print(f"load average (1, 5, 15 min): {before} before, {load_average()} after")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=RUNS, help=f"runs of each (default {RUNS})")
    parser.add_argument("--stop", type=float, default=None,
                        help="simulated s (default: track.yaml's stop, 12)")
    parser.add_argument("--peer-python", default=None, metavar="PATH",
                        help=f"a Python that imports rotorpy (default: ${ROTORPY_ENV})")
    arguments = parser.parse_args()
    main(arguments.runs, arguments.stop, arguments.peer_python)
