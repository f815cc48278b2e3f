"""``triflap sweep``: the same rows on a running Dask cluster and on local processes, failing
and hanging points recorded, reruns skipping what is done, bad sweep files in one line."""
from __future__ import annotations

import csv
import json
import logging
import pickle
import textwrap
from pathlib import Path

import pytest
from distributed import LocalCluster

from runner.cli import main
from runner.run import simulate
from runner.scenario import load_scenario
from runner.sweep.points import sweep_points
from runner.sweep.shipping import packed, unpacked
from runner.sweep.sweepfile import load_sweep

PLANT = Path(__file__).parent / "scenarios" / "sweep_plant.yaml"
VARYING = ("wall_time_s", "worker")  # what differs from one run of a point to the next


@pytest.fixture(scope="session")
def cluster() -> LocalCluster:
    """One running Dask cluster for the session: two worker processes with nannies (a hung
    point's worker is restarted)."""
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=logging.ERROR) as running:
        yield running


def _sweep_file(folder: Path, body: str) -> Path:
    path = folder / "sweep.yaml"
    path.write_text(f"scenario: {PLANT}\n" + textwrap.dedent(body))
    return path


def _rows(folder: Path) -> list[dict[str, str]]:
    with open(folder / "points.csv", newline="") as stream:
        return sorted(csv.DictReader(stream), key=lambda row: int(row["point"]))


def _same(row: dict[str, str]) -> dict[str, str]:
    return {key: value for key, value in row.items() if key not in VARYING}


GRID = """\
grid:
  robot.lift_per_hz: [0.007, 0.008]
seeds: [1, 2]
metrics: [peak_lift_gf, final_wind]
"""


def test_cluster_and_local_processes_give_the_same_rows(tmp_path, cluster, capsys):
    sweep = _sweep_file(tmp_path, GRID)
    assert main(["sweep", str(sweep), "--scheduler", cluster.scheduler_address,
                 "--out", str(tmp_path / "cluster")]) == 0
    assert main(["sweep", str(sweep), "--workers", "1", "--out", str(tmp_path / "local")]) == 0
    on_cluster, local = _rows(tmp_path / "cluster"), _rows(tmp_path / "local")
    assert [_same(row) for row in on_cluster] == [_same(row) for row in local]
    assert [row["seed"] for row in local] == ["1", "2", "1", "2"]
    assert {row["status"] for row in local} == {"ok"}
    lift = {row["robot.lift_per_hz"]: float(row["peak_lift_gf"]) for row in local}
    assert lift["0.008"] / lift["0.007"] == pytest.approx(8 / 7, rel=1e-9)  # k_F f
    winds = {row["seed"]: row["final_wind"] for row in local}
    assert winds["1"] != winds["2"]  # the seed draws the gusts
    summary = json.loads((tmp_path / "local" / "summary.json").read_text())
    assert summary["statuses"]["ok"] == 4
    assert summary["metrics"]["peak_lift_gf"]["max"] == pytest.approx(max(lift.values()))


def test_a_failing_and_a_refused_point_are_recorded(tmp_path, cluster, capsys):
    sweep = _sweep_file(tmp_path, """\
        grid:
          robot.rotor_inertia: [1.0e-9, 0.0]
          robot.wing_inertia: [0.0, -1.0]
        metrics: [peak_lift_gf]
        """)
    assert main(["sweep", str(sweep), "--scheduler", cluster.scheduler_address,
                 "--out", str(tmp_path)]) == 1
    rows = {(r["robot.rotor_inertia"], r["robot.wing_inertia"]): r for r in _rows(tmp_path)}
    assert rows[("1e-09", "0.0")]["status"] == "ok"
    assert rows[("0.0", "0.0")]["status"] == "failed"
    assert "crank inertia must be positive" in rows[("0.0", "0.0")]["error"]
    assert rows[("0.0", "-1.0")]["status"] == "invalid"
    assert "wing_inertia" in rows[("0.0", "-1.0")]["error"]


def test_a_hanging_point_times_out_and_its_worker_is_restarted(tmp_path, cluster, capsys):
    sweep = _sweep_file(tmp_path, """\
        stop: 5000
        timeout: 2
        seeds: [0]
        metrics: [peak_lift_gf]
        """)
    assert main(["sweep", str(sweep), "--scheduler", cluster.scheduler_address,
                 "--out", str(tmp_path)]) == 1
    (row,) = _rows(tmp_path)
    assert row["status"] == "timeout" and row["wall_time_s"] == "2.0"
    assert row["worker"].startswith("tcp://")
    assert "no result within the timeout of 2 s" in row["error"]


def test_a_rerun_skips_the_done_points_and_runs_the_timed_out_again(tmp_path, cluster, capsys):
    sweep = _sweep_file(tmp_path, GRID)
    assert main(["sweep", str(sweep), "--scheduler", cluster.scheduler_address,
                 "--out", str(tmp_path)]) == 0
    rows = _rows(tmp_path)
    with open(tmp_path / "points.csv", "w", newline="") as stream:  # as if point 3 timed out
        writer = csv.DictWriter(stream, list(rows[0]))
        writer.writeheader()
        writer.writerows(rows[:3] + [{**rows[3], "status": "timeout"}])
    capsys.readouterr()
    assert main(["sweep", str(sweep), "--scheduler", cluster.scheduler_address,
                 "--out", str(tmp_path)]) == 0
    assert "4 points, 3 done before, 1 run now (1 ok)" in capsys.readouterr().out
    assert [_same(row) for row in _rows(tmp_path)] == [_same(row) for row in rows]


def test_samples_are_seeded_and_bounded(tmp_path):
    sweep = load_sweep(_sweep_file(tmp_path, """\
        samples:
          count: 200
          seed: 3
          parameters:
            robot.lift_per_hz: {normal: [0.007, 0.001], bounds: [0.0065, 0.0075]}
            actuator.initial_frequency: {uniform: [0.0, 2.0], size: 3}
            robot.aero_vibration: {log_uniform: [1.0e-4, 1.0e-3]}
        metrics: [peak_lift_gf]
        """))
    points = sweep_points(sweep, 0)
    assert points == sweep_points(sweep, 0)
    lifts = [dict(p.values)["robot.lift_per_hz"] for p in points]
    assert 0.0065 <= min(lifts) and max(lifts) <= 0.0075 and len(set(lifts)) == 200
    frequencies = [dict(p.values)["actuator.initial_frequency"] for p in points]
    assert all(len(f) == 3 and 0.0 <= min(f) and max(f) <= 2.0 for f in frequencies)
    assert list(points[0].columns())[1:4] == [f"actuator.initial_frequency[{k}]"
                                              for k in (1, 2, 3)]


def test_scenarios_and_results_pickle_and_files_travel(tmp_path):
    plan = tmp_path / "plan.yaml"
    plan.write_text("waypoints: [[0, 0, 1], [0.5, 0, 1]]\ndurations: [2]\n")
    scenario = load_scenario(Path("scenarios/track.yaml"),
                             _overrides(("reference.plan", str(plan)), stop=0.1))
    shipment = pickle.loads(pickle.dumps(packed(scenario)))
    plan.unlink()  # the worker's machine does not have it
    moved = unpacked(shipment)
    assert Path(moved.components["reference"].params["plan"]).read_text().startswith("waypoints")
    result = pickle.loads(pickle.dumps(simulate(moved, progress=False)))
    assert result.ok and result.stop_time == pytest.approx(0.1)


def _overrides(*assignments: tuple[str, str], stop: float):
    from runner.scenario import Overrides
    return Overrides(tuple(assignments), stop)


@pytest.mark.parametrize("body, expected", [
    ("grid: {robot.mass: [0.04]}\n", "sweep.yaml:1: missing required key: metrics"),
    ("grid: {robot.mass: []}\nmetrics: [peak_lift_gf]\n",
     "sweep.yaml:2: grid.robot.mass: expected at least 1 items"),
    ("grid: {mass: [0.04]}\nmetrics: [peak_lift_gf]\n", "'mass' is not a valid key here"),
    ("grid: {robot.mass: [0.04]}\nmetrics: [top_speed]\n",
     "sweep.yaml:3: metrics[0]: the scenario sweep_plant.yaml has no metric 'top_speed'"),
    ("grid: {robot.mass: [0.04]}\nsamples: {count: 2, parameters: {robot.mass: "
     "{uniform: [1, 2]}}}\nmetrics: [peak_lift_gf]\n", "give either 'grid' or 'samples'"),
    ("samples: {count: 2, parameters: {robot.mass: {uniform: [2, 1]}}}\n"
     "metrics: [peak_lift_gf]\n", "samples.parameters.robot.mass.uniform: expected [low, high]"),
    ("grid: {airframe.nothing: [1]}\nmetrics: [peak_lift_gf]\n",
     "--set airframe.nothing: airframe (Airframe) has no variable 'nothing'"),
    ("metrics: [peak_lift_gf]\n", "nothing to sweep"),
])
def test_bad_sweep_files_are_one_line_and_exit_2(tmp_path, capsys, body, expected):
    sweep = _sweep_file(tmp_path, body)
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and expected in error and "Traceback" not in error
