"""Real-time factor of the closed-loop scenarios (stepping loop; setup reported apart).

track.yaml is the flight yardstick: 1 kHz rigid-body physics inside the airframe, 200 Hz
sensors and estimator, 100 Hz SE(3) control and mixer, 50 Hz battery and disturbances.
crawl_speed.yaml runs the pymunk crawl online (1e-4 s) inside the plant; figure8.yaml runs it
in table mode with the ground controller.

    python benchmarks/scenario_speed.py                  # best of 3 runs per scenario
    python benchmarks/scenario_speed.py hover figure8    # chosen scenarios
    python benchmarks/scenario_speed.py mission --set crawl.mode=online   # with settings
"""
from __future__ import annotations

import argparse
from pathlib import Path

from runner.run import RunResult, simulate
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
RUNS = 3
DEFAULT = ("track", "hover", "vtol", "obstacle", "crawl_speed", "figure8")


def best_run(name: str, overrides: Overrides = Overrides(), runs: int = RUNS) -> RunResult:
    """The run of scenarios/NAME.yaml with the best real-time factor of ``runs``."""
    scenario = load_scenario(SCENARIOS / f"{name}.yaml", overrides)
    results = [simulate(scenario, progress=False) for _ in range(runs)]
    return max(results, key=lambda r: r.realtime_factor)


def main(names: list[str], settings: list[str]) -> None:
    """Print the best real-time factor and the setup time of each scenario."""
    overrides = Overrides(tuple(tuple(s.split("=", 1)) for s in settings))
    print(f"{'scenario':12s} {'simulated s':>11s} {'setup s':>8s} {'realtime x':>11s}")
    for name in names or DEFAULT:
        best = best_run(name, overrides)
        print(f"{name:12s} {best.stop_time:11.2f} {best.setup_time_s:8.3f} "
              f"{best.realtime_factor:11.1f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="scenarios (default: the flight and crawl set)")
    parser.add_argument("--set", action="append", default=[], metavar="INST.VAR=VALUE")
    arguments = parser.parse_args()
    main(arguments.names, arguments.set)
