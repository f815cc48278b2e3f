"""RotorPy's side of benchmarks/peer.py: its SE(3) controller following its minimum-snap path
through the given waypoints, timed, with its figures printed as one JSON line.

RotorPy (3.0.0) is a peer, never a dependency of triflap: this script runs in an interpreter
that has it (a venv of its own) and imports nothing of triflap. The flight is RotorPy's own
example set-up: the Crazyflie parameters, ``SE3Control``, ``MinSnap``, an ``Environment`` with
its defaults (100 Hz, no wind, its default IMU and motion capture, the null estimator, the
controller fed the true state), started hovering at the first waypoint and never ended early
(``terminate=False``). ``MinSnap`` allocates the segments' times from their lengths at one
average speed; the speed chosen makes the whole path last the sum of the durations given.

    python peer_rotorpy.py '[[0, 0, 1], [1, 0.5, 1.3], ...]' 10 --stop 12

The JSON line: ``wall_time_s`` of ``Environment.run`` (RotorPy's stepping loop, with its one
evaluation before the loop and its merging of the histories into arrays: under 1 % of it),
``simulated_s`` (the time its loop reached), ``realtime_factor``, ``position_rmse_m`` against
its own reference over every step and ``segment_durations_s``. When RotorPy is not importable
it says so on stderr and exits with NOT_IMPORTABLE.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

NOT_IMPORTABLE = 3  # the exit code that tells benchmarks/peer.py that RotorPy is missing
HOVER_ROTOR_SPEED = 1788.53  # rad/s, RotorPy's Crazyflie hover speed (Multirotor's default)
SEED = 0  # RotorPy draws its motor and sensor noise from numpy's global generator


def start_hovering_at(position: np.ndarray) -> dict:
    """RotorPy's vehicle state at rest at ``position``, level, rotors at hover speed."""
    return {"x": position, "v": np.zeros(3), "q": np.array([0.0, 0.0, 0.0, 1.0]),
            "w": np.zeros(3), "wind": np.zeros(3), "rotor_speeds": np.full(4, HOVER_ROTOR_SPEED)}


def environment(waypoints: np.ndarray, path_duration: float):
    """RotorPy's Environment flying the Crazyflie through the waypoints in ``path_duration``."""
    from rotorpy.controllers.quadrotor_control import SE3Control
    from rotorpy.environments import Environment
    from rotorpy.trajectories.minsnap import MinSnap
    from rotorpy.vehicles.crazyflie_params import quad_params
    from rotorpy.vehicles.multirotor import Multirotor

    path_length = np.linalg.norm(np.diff(waypoints, axis=0), axis=1).sum()
    path = MinSnap(waypoints, v_avg=path_length / path_duration, verbose=False)
    vehicle = Multirotor(quad_params, initial_state=start_hovering_at(waypoints[0]))
    return Environment(vehicle, SE3Control(quad_params), path)


def flight_figures(waypoints: np.ndarray, path_duration: float, stop: float) -> dict:
    """Fly RotorPy for ``stop`` simulated seconds; its timing and tracking figures."""
    np.random.seed(SEED)
    flight = environment(waypoints, path_duration)
    started = time.perf_counter()
    result = flight.run(t_final=stop, terminate=False)
    wall = time.perf_counter() - started
    error = result["state"]["x"] - result["flat"]["x"]
    simulated = float(result["time"][-1])
    return {"wall_time_s": wall, "simulated_s": simulated, "realtime_factor": simulated / wall,
            "position_rmse_m": float(np.sqrt(np.mean(np.sum(error ** 2, axis=1)))),
            "segment_durations_s": flight.trajectory.delta_t.tolist()}


def main() -> int:
    """Print the figures as one JSON line; NOT_IMPORTABLE when RotorPy is missing."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("waypoints", type=json.loads, help="JSON list of [x, y, z], m")
    parser.add_argument("path_duration", type=float, help="s, the whole path")
    parser.add_argument("--stop", type=float, required=True, help="simulated s")
    arguments = parser.parse_args()
    try:
        import rotorpy  # noqa: F401
    except ImportError as error:
        print(f"rotorpy is not importable in {sys.executable}: {error}", file=sys.stderr)
        return NOT_IMPORTABLE
    figures = flight_figures(np.array(arguments.waypoints, float), arguments.path_duration,
                             arguments.stop)
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
