"""Endurance (docs/robot.md sections 6 and 7.8): GroundPath's pacing mode."""
from __future__ import annotations

import numpy as np
import pytest

from components.guidance.ground_path import GroundPath

H = 0.04  # s, the follower's sample in the crawl-endurance scenario
STRAIGHT = "[[0, 0], [10, 0]]"  # a 10 m straight path along +X_W
PACE = 0.05  # m/s


# ----- pacing: the moving carrot of GroundPath ------------------------------------------------
def paced_follower(pace: float) -> GroundPath:
    """A GroundPath on the straight path, set up and initialised with the follower at its start."""
    path = GroundPath("path", {"shape": "polyline", "waypoints": STRAIGHT, "pace": pace})
    path.setup(0.0)
    path.position = (0.0, 0.0, 0.0)
    path.initialize()
    return path


def walk(path: GroundPath, speed: float, steps: int) -> list[np.ndarray]:
    """Move the follower along +X_W at ``speed``, one sample per step: the outputs after each."""
    outputs = []
    for k in range(steps):
        path.position = (speed * k * H, 0.0, 0.0)  # held over the step from k H
        path.do_step(k * H, H)
        outputs.append(path.outputs.copy())
    return outputs


def test_the_paced_target_advances_at_the_pace_from_the_start():
    path = paced_follower(PACE)
    look_ahead = path.look_ahead
    assert path.target == pytest.approx([look_ahead, 0.0]) and path.lag == look_ahead
    walk(path, 0.0, 250)  # the follower stays at the start for 10 s
    assert path.target == pytest.approx([look_ahead + PACE * 250 * H, 0.0], rel=1e-12)
    assert path.lag == pytest.approx(look_ahead + PACE * 250 * H, rel=1e-12)  # behind: 0.6 m


def test_lag_is_the_carrots_arc_position_minus_the_followers():
    path = paced_follower(PACE)
    for k, outputs in enumerate(walk(path, 0.03, 250), start=1):  # slower than the pace
        follower_arc = 0.03 * (k - 1) * H  # the position held over the step
        carrot_arc = path.look_ahead + PACE * k * H
        assert outputs[path.index("lag")] == pytest.approx(carrot_arc - follower_arc, abs=1e-12)
        assert outputs[path.index("progress")] == pytest.approx(follower_arc, abs=1e-12)
    keeping_pace = paced_follower(PACE)
    walk(keeping_pace, PACE, 250)
    assert keeping_pace.lag == pytest.approx(keeping_pace.look_ahead + PACE * H, abs=1e-12)


def test_without_a_pace_the_target_leads_the_follower_by_the_look_ahead():
    path = paced_follower(0.0)
    for k, outputs in enumerate(walk(path, 0.03, 100)):
        follower_arc = 0.03 * k * H
        target = outputs[path.index("target")]
        assert target == pytest.approx([follower_arc + path.look_ahead, 0.0], abs=1e-12)
        assert outputs[path.index("lag")] == pytest.approx(path.look_ahead, abs=1e-12)
        assert outputs[path.index("progress")] == pytest.approx(follower_arc, abs=1e-12)
        assert outputs[path.index("done")] == 0.0


def test_a_negative_pace_is_refused():
    with pytest.raises(ValueError, match="pace"):
        paced_follower(-0.01)
