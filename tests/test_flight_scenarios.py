"""Closed-loop flight scenarios: hover, VTOL, dash, RC flight and SE(3) tracking.

Bounds are the physics' and the prototype's, not this model's last figures: hover must be at
least as steady as the prototype (docs/robot.md 7.2), the dash cannot beat the drag calibration,
and a landed robot rests on its feet. Beside them each test pins the figures this model gives
(the README's table), so a change that moves one is seen: the runs are deterministic (same
seed, same result; the compiled C kernels and CasADi's own evaluation agree to the bit), so
the tolerance, rel 1e-6, allows only rounding-level changes, not a changed model.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from components.card import robot
from runner.run import simulate
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
PROTOTYPE_HOVER = {"roll_rmse_deg": 4.78, "pitch_rmse_deg": 7.07,  # docs/robot.md 7.2
                   "roll_max_deg": 16.65, "pitch_max_deg": 20.15}
# relative tolerance of the pinned figures: deterministic runs, rounding only. The IMU's ADC
# quantisation amplifies a last-bit change (a reading moved across a step changes by one LSB): a
# model change that only reorders a sum moves a figure by up to ~1e-5, and is pinned anew
PIN = 1e-6

# The figures of this model (summary.json metrics, `triflap run scenarios/NAME.yaml`), pinned.
HOVER = {  # seed -> metrics of hover.yaml
    0: {"roll_rmse_deg": 0.47655737878925875, "pitch_rmse_deg": 1.1070623044432657,
        "roll_max_deg": 1.10653582078506, "pitch_max_deg": 1.472304249215639,
        "yaw_drift_deg_per_s": 10.562113962487862, "horizontal_drift_m": 13.759113610403995,
        "altitude_rmse_m": 0.012482085951632188},
    1: {"roll_rmse_deg": 1.3687144090208512, "pitch_rmse_deg": 1.994552450073769,
        "roll_max_deg": 2.022775164045457, "pitch_max_deg": 2.487314021956128,
        "yaw_drift_deg_per_s": 11.067285077737788, "horizontal_drift_m": 15.02575167607225,
        "altitude_rmse_m": 0.012625634743166263},
    2: {"roll_rmse_deg": 0.304405935067725, "pitch_rmse_deg": 1.4686811613503037,
        "roll_max_deg": 0.9182081154493644, "pitch_max_deg": 1.7955114402954,
        "yaw_drift_deg_per_s": 10.226372760402064, "horizontal_drift_m": 27.036184455092894,
        "altitude_rmse_m": 0.011402776133128354},
}
VTOL = {"altitude_rmse_m": 0.018134819835848724,
        "estimated_altitude_rmse_m": 0.018230493843010058, "landed": 1.0,
        "touchdown_speed_mps": 0.2778886473721638, "takeoff_time_s": 1.7600000000000002,
        "horizontal_drift_m": 0.3607137937782877}
DASH = {"max_speed_mps": 5.123094082706222, "final_dash_speed_mps": 3.0858743647473035,
        "altitude_change_m": -1.4226076427903898, "pitch_during_dash_deg": 45.51372922835413}
RC_FLIGHT = {"roll_tracking_rmse_deg": 1.4070856188703635,
             "pitch_tracking_rmse_deg": 1.540326588908157,
             "max_altitude_m": 1.1283468316458514, "landed": 1.0}
# track and obstacle name the card's exact drag coefficient, SE(3) integral gain and hover
# frequency (not rounded copies): the figures the model gives with them
TRACK = {"position_rmse_m": 0.043024889008294626, "max_error_m": 0.0789306724662749,
         "yaw_drift_deg_per_s": 10.983496687036613}  # README: 0.043 / 0.079 m
# docs/robot.md's exact law: every extension off and the Mixer on the throttle map
EXACT_LAW = (("se3.drag_feedforward", "0"), ("se3.integral_gain", "[0, 0, 0]"),
             ("se3.attitude_integral_gain", "[0, 0]"), ("se3.observer_bandwidth", "[0, 0, 0]"),
             ("mixer.duty_model", "throttle_map"))
# docs/robot.md section 10.1: track.yaml with one of its three precision changes taken back out
TRACK_WITHOUT = {"mixer.duty_model=throttle_map": 0.0682, "se3.attitude_integral_gain=[0, 0]":
                 0.0588, "se3.observer_bandwidth=[0, 0, 0]": 0.0542}
TRACK_EXACT_LAW = {"position_rmse_m": 0.3978038547253216, "max_error_m": 0.6299143692671254,
                   "yaw_drift_deg_per_s": 10.983259584224301}  # README: 0.40 / 0.63 m
# min_clearance_m is the reference's, sampled at its 100 Hz: the least over every 5 ms step
# of the same flight is 0.25686784059564716
OBSTACLE = {"position_rmse_m": 0.14992738325273805, "max_error_m": 0.28727462318621044,
            "yaw_drift_deg_per_s": 8.168804235311475, "min_clearance_m": 0.2571902176521269,
            "landed": 1.0}
# the logged vtol run's share of samples (of 3795 in flight) with the EKF's error inside its
# 3 sigma, by quantity and axis: all but 11 of the altitude's
INSIDE_THREE_SIGMA = {("position", 1): 1.0, ("position", 2): 1.0,
                      ("position", 3): 0.9971014492753624, ("velocity", 1): 1.0,
                      ("velocity", 2): 1.0, ("velocity", 3): 1.0}


def pinned(metrics: dict, figures: dict) -> dict:
    """The pinned figures' values in a run's metrics (a metric added later is not compared)."""
    return {name: metrics[name] for name in figures}


def run(name: str, **overrides):
    result = simulate(load_scenario(SCENARIOS / f"{name}.yaml", Overrides(**overrides)),
                      progress=False)
    assert result.ok, result.error
    return result


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_hover_stays_bounded_for_several_seeds(seed):
    metrics = run("hover", seed=seed).metrics
    assert pinned(metrics, HOVER[seed]) == pytest.approx(HOVER[seed], rel=PIN)
    assert metrics["roll_rmse_deg"] < PROTOTYPE_HOVER["roll_rmse_deg"]
    assert metrics["pitch_rmse_deg"] < PROTOTYPE_HOVER["pitch_rmse_deg"]
    assert metrics["roll_max_deg"] < 20 and metrics["pitch_max_deg"] < 20
    assert metrics["altitude_rmse_m"] < 0.15
    assert 0 < abs(metrics["yaw_drift_deg_per_s"]) < 60  # passive drift, bounded by yaw drag


def test_hover_names_its_drift_free_by_design_beside_the_prototypes_figures(cli, tmp_path):
    references = {m.name: m.reference for m in load_scenario(SCENARIOS / "hover.yaml").metrics}
    assert "position_rmse_m" not in references  # nothing holds x, y: there is no such error
    assert "free by design" in references["horizontal_drift_m"].note
    assert {name: references[name].prototype for name in PROTOTYPE_HOVER} == PROTOTYPE_HOVER
    assert not any(reference.bounded for reference in references.values())  # read, not checked
    code, out, _ = cli("run", SCENARIOS / "hover.yaml", "--out", tmp_path, "--stop", "2")
    assert code == 1  # cut by the stop time before the hover: its metrics are null
    assert "  horizontal_drift_m = null  note: free by design" in out
    assert "  roll_rmse_deg = null  prototype: 4.78 deg\n" in out


def test_vtol_takes_off_holds_and_lands():
    metrics = run("vtol").metrics
    assert pinned(metrics, VTOL) == pytest.approx(VTOL, rel=PIN)
    assert metrics["landed"] == 1
    assert metrics["altitude_rmse_m"] < 0.2
    assert metrics["touchdown_speed_mps"] < 0.5


def test_vtol_without_an_align_phase_waits_for_the_estimator_then_takes_off(scenario_file):
    # armed from t0: the controllers hold themselves disarmed while the estimator aligns
    scenario = load_scenario(scenario_file(f"""
        name: vtol_armed_at_once
        extends: {SCENARIOS / 'vtol.yaml'}
        phases:
          - {{name: takeoff, set: {{position.position_setpoint: [0.0, 0.0, 1.0]}},
             until: "airframe.position[3] > 0.95", timeout: 8}}
          - {{name: settle, duration: 3}}
          - {{name: hold, duration: 10}}
          - {{name: descend, until: "airframe.on_ground > 0.5", timeout: 10,
             set: {{position.climb_rate_mode: 1, position.climb_rate_setpoint: -0.3}}}}
          - {{name: touchdown, set: {{position.armed: 0, attitude.armed: 0}}, duration: 2}}
        record: {{signals: [estimator.aligned, attitude.thrust, airframe.on_ground], every: 0.005}}
    """))
    result = simulate(scenario, progress=False)
    assert result.ok, result.error
    aligned, thrust, on_ground = result.record[:, 1:].T
    assert np.all(thrust[aligned < 0.5] == 0.0) and np.all(on_ground[aligned < 0.5] == 1.0)
    ready = result.record[np.argmax(aligned), 0]
    assert ready == pytest.approx(float(robot.ALIGNMENT_TIME), abs=0.011)
    # armed during the alignment instead, this flight drifted 1.7 m and held 0.08 m off
    assert result.metrics["horizontal_drift_m"] < 0.5 and result.metrics["landed"] == 1
    assert result.metrics["altitude_rmse_m"] < 0.05


def test_dash_reaches_but_cannot_beat_the_drag_limited_speed():
    metrics = run("dash").metrics
    assert pinned(metrics, DASH) == pytest.approx(DASH, rel=PIN)
    assert 3.5 < metrics["max_speed_mps"] <= 5.5 * 1.05


def test_piloted_pattern_follows_the_sticks_and_lands():
    metrics = run("rc_flight").metrics
    assert pinned(metrics, RC_FLIGHT) == pytest.approx(RC_FLIGHT, rel=PIN)
    assert metrics["roll_tracking_rmse_deg"] < 5 and metrics["pitch_tracking_rmse_deg"] < 5
    assert metrics["landed"] == 1


def test_se3_tracking_under_yaw_drift():
    metrics = run("track").metrics
    assert pinned(metrics, TRACK) == pytest.approx(TRACK, rel=PIN)
    # the 5 cm asked of track's position RMSE
    assert metrics["position_rmse_m"] < 0.05 and metrics["max_error_m"] < 0.1
    assert abs(metrics["yaw_drift_deg_per_s"]) > 1  # the yaw really drifts meanwhile


@pytest.mark.parametrize("assignment", sorted(TRACK_WITHOUT))
def test_each_precision_change_takes_its_share_of_the_track_error(assignment):
    name, value = assignment.split("=")
    without = run("track", assignments=((name, value),)).metrics["position_rmse_m"]
    assert without == pytest.approx(TRACK_WITHOUT[assignment], abs=5e-4)  # section 10.1's table
    assert without > TRACK["position_rmse_m"]  # each change makes the error smaller


def test_exact_se3_law_lags_without_drag_and_integral_terms():
    exact = run("track", assignments=EXACT_LAW).metrics
    assert pinned(exact, TRACK_EXACT_LAW) == pytest.approx(TRACK_EXACT_LAW, rel=PIN)
    assert exact["max_error_m"] < 1.0  # bounded, but the lag c_D v / K_p and the offset stay
    assert exact["position_rmse_m"] > 2 * run("track").metrics["position_rmse_m"]


def test_obstacle_path_clears_the_box():
    metrics = run("obstacle").metrics
    assert pinned(metrics, OBSTACLE) == pytest.approx(OBSTACLE, rel=PIN)
    assert metrics["min_clearance_m"] > 0.0
    assert metrics["position_rmse_m"] < 0.3 and metrics["landed"] == 1


def test_a_child_flying_another_box_measures_its_clearance_to_that_box(scenario_file):
    # obstacle.yaml's path along y = 0, beside a box 0.8 m off it: min_clearance_m, inherited,
    # must be the distance to this box, not to obstacle.yaml's (0.26 m)
    low, high = np.array([1.2, 0.8, 0.0]), np.array([1.8, 1.3, 1.0])
    scenario = load_scenario(scenario_file(f"""
        name: beside_a_box
        extends: {SCENARIOS / 'obstacle.yaml'}
        components:
          reference:
            params:
              plan_text: |
                waypoints: [[0, 0, 0.0346], [0, 0, 0.6], [3.0, 0, 0.6], [3.0, 0, 0.0]]
                obstacles: [{{min: {low.tolist()}, max: {high.tolist()}}}]
                clearance: 0.2
        record: {{signals: [airframe.position, reference.clearance], every: 0.005}}
    """))
    result = simulate(scenario, progress=False)
    assert result.ok, result.error
    position = result.record[:, 1:4]
    clearance = result.record[:, 4]
    gap = np.linalg.norm(np.maximum(np.maximum(low - position, position - high), 0.0), axis=1)
    assert np.all(gap > 0.0)  # outside the box throughout: the gap is the signed distance
    # the reference (every 2 steps) measures the position of its own steps' ends: t0 and every
    # other sample after it
    measured = np.r_[0, np.arange(1, len(gap), 2)]
    assert clearance[measured] == pytest.approx(gap[measured], abs=1e-12)
    assert result.metrics["min_clearance_m"] == pytest.approx(gap[measured].min(), abs=1e-12)
    assert result.metrics["min_clearance_m"] == pytest.approx(gap.min(), abs=2e-3)
    assert 0.75 < result.metrics["min_clearance_m"] < 0.8  # 0.8 m, less the sway toward it


def test_ekf_error_stays_inside_its_own_covariance_on_a_logged_run(scenario_file):
    scenario = load_scenario(scenario_file(f"""
        name: logged
        extends: {SCENARIOS / 'vtol.yaml'}
        record:
          signals: [airframe.position, airframe.velocity, estimator.position, estimator.velocity,
                    estimator.position_std, estimator.velocity_std]
          every: 0.005
    """))
    result = simulate(scenario, progress=False)
    names = result.record_names
    column = {n: result.record[:, i + 1] for i, n in enumerate(names)}
    flying = result.record[:, 0] > 2.0  # after take-off, when the flow sensor is in range
    for quantity in ("position", "velocity"):
        for axis in (1, 2, 3):
            error = column[f"estimator.{quantity}[{axis}]"] - column[f"airframe.{quantity}[{axis}]"]
            sigma = column[f"estimator.{quantity}_std[{axis}]"]
            inside = np.abs(error[flying]) <= 3 * sigma[flying]
            assert inside.mean() > 0.95, (quantity, axis, inside.mean())
            # pinned to the sample (1 / 3795 = 2.6e-4): a deterministic run flips none
            assert inside.mean() == pytest.approx(INSIDE_THREE_SIGMA[quantity, axis], abs=1e-6)
