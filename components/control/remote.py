"""Remote control: pilot stick commands as an SBUS receiver delivers them, replayed from a table.

A table row is ``t, roll_deg, pitch_deg, throttle_or_climb, mode`` (t in s from the start of
the run; mode 0 attitude, 1 altitude hold, 2 position hold). In mode 0 the fourth column is the
throttle stick in [0, 1]; in modes 1 and 2 it is the climb rate in m/s. Rows come from the
``table`` text (rows separated by newlines or ``;``, fields by commas or spaces, ``#`` starts
a comment, a non-numeric first row is a header) or from the CSV file ``table_file`` (same rows;
used when set). Between rows the sticks are interpolated linearly (``interpolation: linear``)
or held from the previous row (``step``); the mode switch is always held, and so is the fourth
column across a change of mode. Before the first row the first row applies, after the last the
last.

The receiver (SBUS, 11-bit channels) samples the sticks once per frame (every frame_period,
frames at t = k frame_period) and holds them until the next frame. Each channel is quantised to
integer counts in the range (low, centre, high), by default 172, 992, 1811:

    sticks (roll, pitch, climb):  count = centre + s (centre - low) for s < 0, else
                                  centre + s (high - centre), s in [-1, 1], rounded
    throttle:                     count = low + s (high - low), s in [0, 1], rounded
    mode switch:                  low, centre, high for modes 0, 1, 2

and decoded the same way. Full stick is max_angle of roll or pitch, max_thrust of throttle and
max_climb_rate of climb. The receiver does not know what the throttle channel means: it
decodes it both as thrust_command (unipolar) and as climb_rate_setpoint (bipolar, centre = 0);
the consumer picks one by ``mode``.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from components import ranges
from components.card import robot
from components.base import Component, Output, Parameter

COLUMNS = ("t", "roll_deg", "pitch_deg", "throttle_or_climb", "mode")
MODES = (0, 1, 2)  # attitude, altitude hold, position hold
# Frame index tolerance: t / frame_period within this of an integer counts as that frame.
FRAME_TOLERANCE = 1.0e-9
_FIELD = re.compile(r"[,\s]+")


def parse_table(text: str) -> np.ndarray:
    """The rows of a table text as an (n, 5) array; ValueError names the bad row."""
    rows: list[list[float]] = []
    first = True
    for number, line in enumerate(re.split(r"[;\n]", text), start=1):
        fields = [f for f in _FIELD.split(line.split("#", 1)[0].strip()) if f]
        if not fields:
            continue
        try:
            rows.append([float(f) for f in fields])
        except ValueError:
            if not first:
                raise ValueError(f"remote-control table row {number}: not numbers: {line!r}")
        first = False
        if len(fields) != len(COLUMNS):
            raise ValueError(f"remote-control table row {number}: expected {len(COLUMNS)} "
                             f"values ({', '.join(COLUMNS)}), got {len(fields)}")
    return check_table(np.array(rows).reshape(-1, len(COLUMNS)))


def check_table(table: np.ndarray) -> np.ndarray:
    """The table if its times increase and its modes are 0, 1 or 2; ValueError otherwise."""
    if not np.all(np.isfinite(table)):
        raise ValueError("remote-control table: values must be finite")
    if np.any(np.diff(table[:, 0]) <= 0.0):
        raise ValueError("remote-control table: times must increase strictly")
    if not np.all(np.isin(table[:, 4], MODES)):
        raise ValueError(f"remote-control table: mode must be one of {MODES}")
    return table


def encode_bipolar(stick: float, counts: tuple[int, int, int]) -> int:
    """SBUS count of a centred stick in [-1, 1] (clipped)."""
    low, centre, high = counts
    stick = min(max(stick, -1.0), 1.0)
    return round(centre + stick * ((centre - low) if stick < 0.0 else (high - centre)))


def decode_bipolar(count: int, counts: tuple[int, int, int]) -> float:
    """Centred stick in [-1, 1] of an SBUS count."""
    low, centre, high = counts
    return (count - centre) / ((centre - low) if count < centre else (high - centre))


def encode_unipolar(stick: float, counts: tuple[int, int, int]) -> int:
    """SBUS count of a throttle stick in [0, 1] (clipped)."""
    low, _, high = counts
    return round(low + min(max(stick, 0.0), 1.0) * (high - low))


def decode_unipolar(count: int, counts: tuple[int, int, int]) -> float:
    """Throttle stick in [0, 1] of an SBUS count."""
    low, _, high = counts
    return (count - low) / (high - low)


def decode_switch(count: int, counts: tuple[int, int, int]) -> int:
    """Mode of a three-position switch: the nearest of low, centre, high."""
    return int(np.argmin([abs(count - c) for c in counts]))


class RemoteControl(Component):
    """Pilot commands through an SBUS receiver: quantised, frame-held, replayed from a table."""

    table = Parameter("", "", "rows 't, roll_deg, pitch_deg, throttle_or_climb, mode'",
                      valid=ranges.any_text("rows of numbers, checked as they are read"))
    table_file = Parameter("", "", "CSV file of the same rows (used when set)", is_path=True)
    interpolation = Parameter("linear", "", "'linear' or 'step' between rows (mode: step)",
                              valid=ranges.one_of("linear", "step"))
    frame_period = Parameter(robot.SBUS_FRAME_PERIOD)
    channel_range = Parameter(robot.SBUS_RANGE)
    max_angle = Parameter(robot.RC_MAX_ANGLE)
    max_thrust = Parameter(robot.FULL_LIFT, description="thrust command at full throttle")
    max_climb_rate = Parameter(robot.RC_MAX_CLIMB_RATE)

    roll_setpoint = Output(0.0, "rad", "roll setpoint (Z-X-Y)")
    pitch_setpoint = Output(0.0, "rad", "pitch setpoint (Z-X-Y)")
    thrust_command = Output(0.0, "N", "throttle channel as lift (attitude mode)")
    climb_rate_setpoint = Output(0.0, "m/s", "throttle channel as climb rate (altitude modes)")
    mode = Output(0.0, "1", "0 attitude, 1 altitude hold, 2 position hold")

    def setup(self, t0: float) -> None:
        """Read and check the table and the channel range."""
        counts = tuple(self.channel_range)
        if not 0 <= counts[0] < counts[1] < counts[2] < 2 ** robot.SBUS_BITS:
            raise ValueError(f"channel_range must increase within {robot.SBUS_BITS} bits")
        self._counts = counts
        self._rows = self._load()
        self._frame = -1

    def _load(self) -> np.ndarray:
        if self.table_file:
            return parse_table(Path(self.table_file).read_text())
        if self.table.strip():
            return parse_table(self.table)
        return np.zeros((1, len(COLUMNS)))  # sticks centred, throttle off, attitude mode

    def initialize(self) -> None:
        """The frame received at t0."""
        self._receive(0.0)

    def do_step(self, t: float, h: float) -> None:
        """Outputs at t + h: the last frame received by then."""
        self._receive(t + h)

    def _receive(self, t: float) -> None:
        frame = math.floor(t / self.frame_period + FRAME_TOLERANCE)
        if frame != self._frame:
            self._frame = frame
            # the outputs are declared in the order decode returns them
            self.outputs[:] = self.decode(self.channels(frame * self.frame_period))

    def sticks(self, t: float) -> np.ndarray:
        """Table row at t: [roll_deg, pitch_deg, throttle_or_climb, mode].

        Linear interpolation leaves the fourth column held across a mode change, where it
        changes meaning (throttle to climb rate).
        """
        rows, times = self._rows, self._rows[:, 0]
        previous = max(int(np.searchsorted(times, t, side="right")) - 1, 0)
        row = rows[previous, 1:].copy()
        if self.interpolation == "linear":
            following = min(previous + 1, len(rows) - 1)
            columns = (1, 2, 3) if rows[following, 4] == rows[previous, 4] else (1, 2)
            for k in columns:
                row[k - 1] = np.interp(t, times, rows[:, k])
        return row

    def channels(self, t: float) -> tuple[int, int, int, int]:
        """SBUS counts (roll, pitch, throttle, mode) of the sticks sampled at t."""
        roll_deg, pitch_deg, throttle_or_climb, mode = self.sticks(t)
        counts, full = self._counts, self.max_angle
        throttle = (encode_unipolar(throttle_or_climb, counts) if mode == 0 else
                    encode_bipolar(throttle_or_climb / self.max_climb_rate, counts))
        return (encode_bipolar(math.radians(roll_deg) / full, counts),
                encode_bipolar(math.radians(pitch_deg) / full, counts), throttle,
                counts[int(mode)])

    def decode(self, channels: tuple[int, int, int, int]) -> np.ndarray:
        """Outputs (roll, pitch, thrust, climb rate, mode) from the SBUS counts."""
        roll, pitch, throttle, switch = channels
        counts = self._counts
        return np.array([decode_bipolar(roll, counts) * self.max_angle,
                         decode_bipolar(pitch, counts) * self.max_angle,
                         decode_unipolar(throttle, counts) * self.max_thrust,
                         decode_bipolar(throttle, counts) * self.max_climb_rate,
                         float(decode_switch(switch, counts))])
