"""The project's speed in one table: the real-time factors of the hover, track, mission and
endurance runs, the master's own cost per step, and sweep throughput on 1 and 2 workers.

The real-time factors are scenario_speed.py's (best of RUNS runs, the stepping loop alone), the
master's cost is master_overhead.py's chain of trivial components, and the sweep throughput
runs SWEEP_POINTS first flights (seeds of first_flight.yaml: take off, hover, fly 1 m, land;
about 20 s simulated, every phase ending) through
``triflap sweep``'s own machinery on a LocalCluster of 1 and then 2 worker processes:
points per minute of wall time, the cluster's start included, and the parallel efficiency,
the 2-worker throughput over twice the 1-worker one.

    python benchmarks/run.py              # every row (several minutes)
    python benchmarks/run.py --runs 1     # one run per scenario
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the sibling benchmark scripts

from master_overhead import STEPS, chain, per_step_us  # noqa: E402
from scenario_speed import SCENARIOS, best_run  # noqa: E402

from runner.sweep.study import run_sweep  # noqa: E402

REALTIME = ("hover", "track", "mission", "endurance_hover", "endurance_crawl")
MASTER_COMPONENTS = 10
SWEEP_POINTS = 8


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


def main(runs: int) -> None:
    """Print the table."""
    print(f"{'measure':44s} {'value':>10s}")
    for name in REALTIME:
        result = best_run(name, runs=runs)
        print(f"{name + ': real-time factor (stepping)':44s} {result.realtime_factor:9.1f}x")
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        us = per_step_us(chain(MASTER_COMPONENTS, "{type: Trivial}", folder, STEPS), STEPS)
        print(f"{'master: us per step per trivial component':44s} "
              f"{us / MASTER_COMPONENTS:10.2f}")
        one, two = sweep_throughput(1, folder), sweep_throughput(2, folder)
    print(f"{'sweep: points/min on 1 worker':44s} {one:10.1f}")
    print(f"{'sweep: points/min on 2 workers':44s} {two:10.1f}")
    print(f"{'sweep: parallel efficiency on 2 workers':44s} {two / (2.0 * one):9.0%} ")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="runs per scenario (best kept)")
    main(parser.parse_args().runs)
