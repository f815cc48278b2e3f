"""Fused macro steps step the sensors as their own do_step does, to the bit."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from runner.progress import Progress
from runner.build import build
from runner.run import _Run
from runner.scenario import Overrides, load_scenario

TRACK = Path(__file__).resolve().parents[1] / "scenarios" / "track.yaml"


def _track(fuse: bool) -> _Run:
    """track.yaml run for 3 s, fused or one by one."""
    scenario = load_scenario(TRACK, Overrides(stop=3.0, fuse=fuse))
    run = _Run(scenario, build(scenario), None)
    assert run.to_the_end(Progress(scenario.stop, enabled=False)) == (None, None)
    return run


def test_fused_track_is_the_one_by_one_track_and_fuses_its_sensors():
    fused, alone = _track(True), _track(False)
    assert np.array_equal(fused.recorded(), alone.recorded(), equal_nan=True)
    # every port of every component at the end, the sensors' among them
    assert np.abs(fused.system.store - alone.system.store).max() <= 1e-9
    members = {member.component.name for segment in fused.simulation.stepper.segments
               for member, _ in segment.members}
    assert {"imu", "mocap"} <= members
    assert not alone.simulation.stepper.segments
