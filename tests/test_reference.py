"""The Reference component: replays the planned trajectory, holds at both ends, pickles."""
from __future__ import annotations

import json
import pickle

import numpy as np
import pytest
from fmpy.util import read_csv

from components.guidance.reference import DERIVATIVES, FAR_CLEARANCE, Reference
from components.documents.errors import ScenarioError

PLAN = {"waypoints": [[0, 0, 0.5], [1, 0.5, 1.0], [2, 0, 1.2]], "durations": [1.0, 0.8]}
STEP = 0.01


def reference(**params) -> Reference:
    block = Reference("ref", {"plan_text": json.dumps(PLAN), **params})
    block.setup(0.0)
    block.initialize()
    return block


def outputs(block: Reference) -> np.ndarray:
    return np.array([getattr(block, name) for name in DERIVATIVES])


def test_outputs_are_the_trajectory_sampled_at_the_end_of_each_step():
    block = reference(start_time=0.25)
    trajectory = block.trajectory
    assert trajectory.durations.tolist() == PLAN["durations"]
    for k in range(250):
        t = k * STEP
        block.do_step(t, STEP)
        elapsed = t + STEP - 0.25
        expected = np.array([trajectory.derivative(elapsed, r) for r in range(4)])
        assert np.allclose(outputs(block), expected, atol=1e-12)
        assert block.done == (1.0 if elapsed >= trajectory.duration else 0.0)


def test_holds_the_first_point_before_the_start_and_the_last_after_the_end():
    block = reference(start_time=1.0)
    assert np.allclose(block.position_reference, PLAN["waypoints"][0])
    assert np.allclose(outputs(block)[1:], 0.0) and block.done == 0.0
    block.do_step(10.0, STEP)
    assert np.allclose(block.position_reference, PLAN["waypoints"][-1])
    assert np.allclose(outputs(block)[1:], 0.0) and block.done == 1.0


def test_plan_file_is_read_and_time_optimised_without_durations(tmp_path):
    path = tmp_path / "plan.yaml"
    path.write_text("waypoints: [[0, 0, 1], [1, 0, 1]]\n")
    block = Reference("ref", {"plan": str(path)})
    block.setup(0.0)
    assert block.trajectory.segment_count == 1 and block.trajectory.duration > 1.0
    # pinned: the planner's time-optimised hop, s (rel 1e-3: an L-BFGS-B search's stop)
    assert block.trajectory.duration == pytest.approx(1.841446843501364, rel=1e-3)


def test_bad_plans_are_refused_with_their_key():
    with pytest.raises(ScenarioError, match=r"^ref: plan: expected the plan either as a file"):
        Reference("ref").setup(0.0)
    with pytest.raises(ScenarioError, match="either as a file .* not both"):
        Reference("ref", {"plan": "p.yaml", "plan_text": "{}"}).setup(0.0)
    bad = Reference("ref", {"plan_text": "waypoints: [[0, 0, 1]]"})
    with pytest.raises(ScenarioError, match="ref: plan_text.waypoints: expected at least 2"):
        bad.setup(0.0)


def test_reference_pickles_mid_run():
    block = reference()
    block.do_step(0.0, 0.5)
    clone = pickle.loads(pickle.dumps(block))
    block.do_step(0.5, STEP)
    clone.do_step(0.5, STEP)
    assert np.array_equal(clone.outputs, block.outputs)


def test_reference_runs_in_a_scenario_with_the_plan_beside_it(scenario_file, cli, tmp_path):
    scenario_file("waypoints: [[0, 0, 0.5], [0.5, 0, 0.5]]\ndurations: [1.0]\n", "hop.yaml")
    path = scenario_file("""
        name: replay
        step: 0.01
        stop: 1.5
        components:
          ref: {type: Reference, params: {plan: hop.yaml}}
        record: {signals: ["ref.position_reference[1]", "ref.done"], every: 0.5}
    """)
    code, _, err = cli("run", path, "--out", tmp_path / "out")
    assert code == 0, err
    table = read_csv(tmp_path / "out" / "results.csv")
    assert table["ref.position_reference[1]"] == pytest.approx([0.0, 0.25, 0.5, 0.5], abs=1e-9)
    assert table["ref.done"].tolist() == [0.0, 0.0, 1.0, 1.0]


def test_clearance_is_the_signed_distance_from_the_position_to_the_nearest_obstacle():
    block = reference(plan_text=json.dumps({**PLAN, "obstacles": [
        {"min": [0.8, 1.0, 0.0], "max": [1.2, 1.4, 2.0]},
        {"min": [1.6, -1.0, 0.0], "max": [2.4, -0.6, 0.5]}]}))
    assert block.feedthrough()["clearance"] == ("position",)
    assert all(block.feedthrough()[name] == ("go",) for name in (*DERIVATIVES, "done"))
    for position, expected in (((1.0, 0.5, 1.0), 0.5),  # 0.5 short of the first box's y face
                               ((2.0, -0.3, 0.9), 0.5),  # (0, 0.3, 0.4) off the second's edge
                               ((2.0, -0.8, 0.3), -0.2)):  # inside the second, 0.2 deep
        block.position = position
        block.do_step(0.0, STEP)
        assert block.clearance == pytest.approx(expected, abs=1e-12)


def test_clearance_is_far_for_a_plan_without_obstacles():
    block = reference()
    block.do_step(0.0, STEP)
    assert block.clearance == FAR_CLEARANCE
