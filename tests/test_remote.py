"""The SBUS remote control: quantisation, frame hold, table interpolation, limits, a scenario."""
from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy.util import read_csv

from components.card import robot
from components.control.remote import (RemoteControl, decode_bipolar, decode_switch,
                                       decode_unipolar, encode_bipolar, encode_unipolar,
                                       parse_table)

COUNTS = robot.SBUS_RANGE  # 172, 992, 1811
FRAME = robot.SBUS_FRAME_PERIOD
RAMP = """
    t, roll_deg, pitch_deg, throttle_or_climb, mode   # header
    0.0, 0.0, 0.0, 0.0, 0
    1.0, 20.0, -10.0, 1.0, 0
"""


def remote(table: str = RAMP, **params) -> RemoteControl:
    rc = RemoteControl(params={"table": table, **params})
    rc.setup(0.0)
    rc.initialize()
    return rc


def outputs_at(rc: RemoteControl, t: float, h: float = 0.01) -> dict[str, float]:
    """Step from 0 to t (multiple of h) and return the outputs by name."""
    for k in range(round(t / h)):
        rc.do_step(k * h, h)
    return {v.name: float(rc.outputs[rc.index(v.name)]) for v in rc.declared("output")}


# ----- channel coding ----------------------------------------------------------------------------
def test_channel_ends_and_centre_are_exact():
    assert [encode_bipolar(s, COUNTS) for s in (-1.0, 0.0, 1.0)] == [172, 992, 1811]
    assert [decode_bipolar(c, COUNTS) for c in (172, 992, 1811)] == [-1.0, 0.0, 1.0]
    assert [encode_unipolar(s, COUNTS) for s in (0.0, 1.0)] == [172, 1811]
    assert [decode_switch(c, COUNTS) for c in (172, 992, 1811, 1000, 1500)] == [0, 1, 2, 1, 2]


def test_quantisation_is_integer_counts_within_half_a_count():
    for stick in np.linspace(-1.0, 1.0, 997):
        count = encode_bipolar(float(stick), COUNTS)
        assert isinstance(count, int) and 172 <= count <= 1811 < 2 ** robot.SBUS_BITS
        assert abs(decode_bipolar(count, COUNTS) - stick) <= 0.5 / 819 + 1e-12
    for stick in np.linspace(0.0, 1.0, 501):
        count = encode_unipolar(float(stick), COUNTS)
        assert abs(decode_unipolar(count, COUNTS) - stick) <= 0.5 / (1811 - 172) + 1e-12


def test_sticks_beyond_full_deflection_are_clipped():
    assert encode_bipolar(3.0, COUNTS) == 1811 and encode_bipolar(-3.0, COUNTS) == 172
    assert encode_unipolar(1.7, COUNTS) == 1811 and encode_unipolar(-0.2, COUNTS) == 172


# ----- table -------------------------------------------------------------------------------------
def test_table_text_with_header_comments_and_semicolons():
    table = parse_table("t roll pitch thr mode\n# comment\n0 1 2 0.5 0; 2.5, 3, 4, 0.2, 1\n")
    np.testing.assert_allclose(table, [[0, 1, 2, 0.5, 0], [2.5, 3, 4, 0.2, 1]])


@pytest.mark.parametrize("text, message", [
    ("0, 1, 2, 3", "expected 5 values"),
    ("0, 0, 0, 0, 0\n0, 0, 0, 0, 0", "increase"),
    ("0, 0, 0, 0, 3", "mode"),
    ("0, 0, 0, 0, 0\nx, 0, 0, 0, 0", "row 2"),
])
def test_bad_tables_are_rejected_with_a_reason(text, message):
    with pytest.raises(ValueError, match=message):
        parse_table(text)


def test_no_table_means_centred_sticks_and_no_throttle():
    values = outputs_at(remote(""), 0.5)
    assert values == {"roll_setpoint": 0.0, "pitch_setpoint": 0.0, "thrust_command": 0.0,
                      "climb_rate_setpoint": -robot.RC_MAX_CLIMB_RATE, "mode": 0.0}


def test_table_file_is_read(tmp_path):
    path = tmp_path / "sticks.csv"
    path.write_text("t,roll_deg,pitch_deg,throttle_or_climb,mode\n0,10,0,0.5,0\n")
    rc = RemoteControl(params={"table_file": str(path)})
    rc.setup(0.0)
    rc.initialize()
    roll = rc.outputs[rc.index("roll_setpoint")]
    assert roll == pytest.approx(math.radians(10.0), abs=robot.RC_MAX_ANGLE / 819)


# ----- receiver behaviour ------------------------------------------------------------------------
def expected_roll(t: float, interpolation: str) -> float:
    """Roll setpoint of the ramp as received: sampled at the frame, quantised, decoded."""
    frame_time = math.floor(t / FRAME + 1e-9) * FRAME
    roll_deg = 20.0 * min(frame_time, 1.0) if interpolation == "linear" else 0.0
    count = encode_bipolar(math.radians(roll_deg) / robot.RC_MAX_ANGLE, COUNTS)
    return decode_bipolar(count, COUNTS) * robot.RC_MAX_ANGLE


@pytest.mark.parametrize("interpolation", ["linear", "step"])
def test_sticks_are_sampled_per_frame_quantised_and_held(interpolation):
    rc = remote(interpolation=interpolation)
    h = 0.005
    for k in range(200):
        rc.do_step(k * h, h)
        roll = rc.outputs[rc.index("roll_setpoint")]
        assert roll == pytest.approx(expected_roll((k + 1) * h, interpolation), abs=1e-15)


def test_frames_hold_between_updates():
    rc = remote()
    values, h = [], 0.001
    for k in range(100):
        rc.do_step(k * h, h)
        values.append(float(rc.outputs[rc.index("roll_setpoint")]))
    changes = [k + 1 for k in range(99) if values[k + 1] != values[k]]
    assert changes and all(abs((c + 1) * h / FRAME - round((c + 1) * h / FRAME)) < 1e-9
                           for c in changes)  # only at multiples of the frame period


def test_quantised_values_are_what_the_receiver_can_represent():
    values = outputs_at(remote(), 0.5)
    count = (values["roll_setpoint"] / robot.RC_MAX_ANGLE) * (1811 - 992) + 992
    assert count == pytest.approx(round(count), abs=1e-9)
    assert values["roll_setpoint"] != pytest.approx(math.radians(20.0 * 0.49), abs=1e-12)


def test_modes_switch_at_their_row_and_throttle_means_climb_in_altitude_modes():
    table = "0, 0, 0, 0.6, 0\n1, 0, 0, 0.6, 0\n1.5, 0, 0, 0.5, 1\n3, 0, 0, -0.5, 2"
    rc = remote(table)
    samples = {}
    for k in range(400):
        rc.do_step(k * 0.01, 0.01)
        samples[round((k + 1) * 0.01, 2)] = {v.name: float(rc.outputs[rc.index(v.name)])
                                            for v in rc.declared("output")}
    assert samples[1.4]["mode"] == 0.0 and samples[1.4]["thrust_command"] == pytest.approx(
        0.6 * robot.FULL_LIFT, abs=robot.FULL_LIFT / 1639)  # held, not mixed with the climb rate
    assert samples[1.6]["mode"] == 1.0
    assert samples[1.6]["climb_rate_setpoint"] == pytest.approx(0.5, abs=1 / 819)
    assert samples[4.0]["mode"] == 2.0
    assert samples[4.0]["climb_rate_setpoint"] == pytest.approx(-0.5, abs=1 / 819)


def test_outputs_are_finite_and_saturated():
    values = outputs_at(remote("0, 90, -90, 2.0, 0\n1, 0, 0, 9.0, 1"), 2.0)
    assert abs(values["roll_setpoint"]) <= robot.RC_MAX_ANGLE
    assert values["climb_rate_setpoint"] == pytest.approx(robot.RC_MAX_CLIMB_RATE)
    early = outputs_at(remote("0, 90, -90, 2.0, 0"), 0.1)
    assert early["roll_setpoint"] == pytest.approx(robot.RC_MAX_ANGLE)
    assert early["pitch_setpoint"] == pytest.approx(-robot.RC_MAX_ANGLE)
    assert early["thrust_command"] == pytest.approx(robot.FULL_LIFT)
    assert all(math.isfinite(v) for v in values.values())


def test_remote_control_runs_in_a_scenario(scenario_file, cli, tmp_path):
    path = scenario_file("""
        name: sticks
        step: 0.005
        components:
          rc:
            type: RemoteControl
            params:
              table: |
                0, 0, 0, 0.55, 0
                1, 15, 0, 0.55, 0
        phases:
          - {name: fly, duration: 1.2}
        record: {signals: ["rc.*"], every: 0.005}
    """)
    code, _, err = cli("run", path, "--out", tmp_path / "out")
    assert code == 0, err
    table = read_csv(tmp_path / "out" / "results.csv")
    roll = table["rc.roll_setpoint"]
    assert roll[-1] == pytest.approx(math.radians(15.0), abs=robot.RC_MAX_ANGLE / 819)
    assert len(np.unique(roll)) < len(roll) / 2  # held over frames
