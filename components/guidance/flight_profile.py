"""The flight profile of a mission: take-off climb, the planned path, landing descent
(docs/robot.md 7.5: crawl, take off, fly, land, "with no change of structure or posture").

Between the planned reference (``Reference``) and the trajectory controller (``Se3Controller``),
it shapes what the controller follows in each mode of the mode supervisor (``mode`` input: 0
idle, 1 crawl, 2 takeoff, 3 fly, 4 land, 5 righting):

    on the ground (idle, crawl, righting)   p_T = the measured position, at rest
    takeoff and fly, climbing               p_T(t) = p_0 + s (p_plan(0) - p_0),  s = (t - t_0) / T
                                            T = (z_plan(0) - z_0) / climb_rate, from the spot p_0
                                            where the take-off began; p_T' = (p_plan(0) - p_0) / T
    fly, once up                            p_T = the planned path, started (``go`` = 1) when the
                                            climb reaches the plan's first point
    land                                    (x, y) the plan's last point, z_T falls at
                                            descent_rate to the landing floor

The mode is read as the supervisor holds it (its state at the end of its last step; no
direct feedthrough is declared on it, which would tie the supervisor, this profile and the
flight stack into one loop): a switch reaches the reference one communication step later.

The climb ends exactly on the plan's first point, so the hand-over to the path has no step in
position; the path starts at rest, so none in velocity either. Landing starts above the
plan's end (the path ends at rest there) and descends below the ground plane, so the law
presses the feet down until the supervisor sees the touch-down and cuts the drive. Velocity
steps at the ramps' ends (a climb or descent rate, at most 0.5 m/s) are left to the
controller, as a pilot's climb-rate command is.
"""
from __future__ import annotations

from components.base import Component, Input, Output, Parameter, StateOutput
from components.card import robot

IDLE, CRAWL, TAKEOFF, FLY, LAND, RIGHTING = range(6)  # the mode supervisor's numbering
_ZERO3 = (0.0, 0.0, 0.0)
_ZERO6, _ZERO9 = (0.0,) * 6, (0.0,) * 9


class FlightProfile(Component):
    """A mission's flight profile: take-off climb, the planned path, the landing descent."""

    climb_rate = Parameter(robot.TAKEOFF_CLIMB_RATE)
    descent_rate = Parameter(robot.LANDING_DESCENT_RATE)
    landing_floor = Parameter(robot.LANDING_FLOOR)

    mode = Input(0.0, "1", "the mode supervisor's mode (0 idle .. 5 righting)")
    position = Input(_ZERO3, "m", "measured position in W")
    planned_position = Input(_ZERO3, "m", "the planned path's p_T (its first point until go)")
    planned_velocity = Input(_ZERO3, "m/s", "the planned path's p_T'")
    planned_acceleration = Input(_ZERO3, "m/s2", "the planned path's p_T''")
    planned_jerk = Input(_ZERO3, "m/s3", "the planned path's p_T'''")

    position_reference = Output(_ZERO3, "m", "p_T for the trajectory controller",
                                depends_on=("position", "planned_position"))
    velocity_reference = Output(_ZERO3, "m/s", "p_T'",
                                depends_on=("planned_position", "planned_velocity"))
    acceleration_reference = Output(_ZERO3, "m/s2", "p_T''",
                                    depends_on=("planned_acceleration",))
    jerk_reference = Output(_ZERO3, "m/s3", "p_T'''", depends_on=("planned_jerk",))
    go = StateOutput(0.0, "1", "1 once the climb has reached the planned path: starts it")
    stage = StateOutput(0.0, "1", "0 on the ground, 1 climbing, 2 on the path, 3 descending")

    def setup(self, t0: float) -> None:
        """Index spans and the profile's state."""
        self._planned = self._span("planned_position", "planned_jerk")
        self._mode, self._position = self.index("mode"), self.index("position")
        self._t = t0
        self._climb: tuple[tuple[float, ...], tuple[float, ...], float, float] | None = None
        self._descent_z: float | None = None
        self._on_path = False

    def initialize(self) -> None:
        """The reference at t0 (on the ground: where the robot is)."""
        self._publish(0.0)

    def do_step(self, t: float, h: float) -> None:
        """The reference at t + h for the mode held over the step."""
        self._t = t + h
        self._publish(h)

    def _span(self, first: str, last: str) -> slice:
        """The inputs from ``first`` to ``last``, declared one after the other."""
        return slice(self.index(first).start, self.index(last).stop)

    def _publish(self, h: float) -> None:
        """Every output, in their declared order: p_T, p_T', p_T'', p_T''', go, stage."""
        mode = round(self.inputs.item(self._mode))
        if mode in (TAKEOFF, FLY):
            reference, stage = self._flying()
        elif mode == LAND:
            reference, stage = self._landing(h), 3.0
        else:
            reference, stage = self._resting(), 0.0
        self.outputs[:] = (*reference, float(self._on_path), stage)

    def _resting(self) -> list[float]:
        """At the measured position, at rest; the next take-off starts from here."""
        self._climb, self._descent_z, self._on_path = None, None, False
        return [*self.inputs[self._position].tolist(), *_ZERO9]

    def _flying(self) -> tuple[list[float], float]:
        """The climb from the take-off spot to the path's first point, then the path."""
        planned = self.inputs[self._planned].tolist()
        if self._on_path:
            return planned, 2.0
        if self._climb is None:
            start, target = tuple(self.inputs[self._position].tolist()), tuple(planned[:3])
            duration = max(target[2] - start[2], 0.0) / self.climb_rate
            self._climb = (start, target, self._t, duration)
        start, target, t0, duration = self._climb
        fraction = 1.0 if duration == 0.0 else min((self._t - t0) / duration, 1.0)
        if fraction >= 1.0:
            self._on_path = True
            return [*target, *_ZERO9], 1.0
        climb = [end - begin for begin, end in zip(start, target)]
        return [*(begin + fraction * rise for begin, rise in zip(start, climb)),
                *(rise / duration for rise in climb), *_ZERO6], 1.0

    def _landing(self, h: float) -> list[float]:
        """Above the path's end, descending at descent_rate to the landing floor."""
        end = self.inputs[self._planned].tolist()[:3]
        if self._descent_z is None:
            self._descent_z = end[2]
        self._descent_z = max(self._descent_z - self.descent_rate * h, self.landing_floor)
        falling = -self.descent_rate if self._descent_z > self.landing_floor else 0.0
        return [end[0], end[1], self._descent_z, 0.0, 0.0, falling, *_ZERO6]
