"""Mode supervisor: which stack drives the modules, and when the robot changes mode.

The robot flies, crawls and rights itself with the same three modules (docs/robot.md sections
4-5); the supervisor decides which controller's frequency commands reach the FrequencyDrive.
Modes, as numbers (``mode`` output, ``request`` input):

    0 idle       every module off
    1 crawl      the ground controller's commands (left and right modules)
    2 takeoff    the flight stack's commands, until lift-off
    3 fly        the flight stack's commands
    4 land       the flight stack's commands, until touch-down
    5 righting   the righting controller's commands (docs/robot.md sections 4 and 9), armed
                 by ``righting_armed``, until it reports the robot upright (``righting_done``)

Switch on command: a change of ``request`` (rounded to a whole number) asks for that mode, and
it is taken if allowed: idle -> crawl, takeoff; crawl -> idle, takeoff; takeoff -> fly, land;
fly -> land; land -> crawl, idle; righting -> idle, crawl; and from any mode to idle (an
emergency stop, also in the air) or righting. A request for the current mode is nothing. A
refused request is counted once: it is not retried while the request stays; asking again takes
another change. The supervisor starts in ``initial_mode`` as if that had been requested, so a
first request that differs from it is a switch command (a run that starts in flight sets
``request`` to 3 as well).

Switch on state, after the command of the step:
- tip-over: |roll| or |pitch| beyond ``tipover_angle`` while on the ground for
  ``tipover_confirm_time``, in any mode but idle and righting -> righting;
- lift-off: takeoff -> fly once off the ground for ``liftoff_confirm_time``;
- touch-down: land -> ``land_into`` (1 crawl, 0 idle) once on the ground for
  ``touchdown_confirm_time``; to idle instead when the charge rule refuses crawl;
- righted: righting -> ``righted_into`` (1 crawl, 0 idle) once ``righting_done``; to idle
  instead when the charge rule refuses crawl.
Contact and tilt are timed whatever the mode, so a mode entered on the ground after a long rest
is confirmed at once.

Protective cut: in crawl, takeoff, fly and land, a sample on the ground with the body's tilt
from upright, acos(cos roll cos pitch), beyond ``drive_cut_angle`` (the static tipping angle:
the centre of mass past the feet's edge, 47.8 deg) routes no command, at once (no slew: a cut),
while it lasts. Past that tilt the body falls onto its side whatever the drive does, and a
module still driven there (the upper one, whose lift points along the ground) only rolls it on,
onto its back, during the tip-over's confirmation. The mode is left alone: the confirmation
decides the switch to righting.

Refusals (``refusal_reason``: why the standing request was refused, 0 once a request is
taken or asks for the current mode), checked in the order 4, 3, 2, 1:

    1 battery       the charge left cannot carry the mode's minimum time (below)
    2 tipped over   crawl, takeoff and fly wait until the robot is upright: request righting
    3 not allowed   no such switch from the current mode
    4 no such mode  the request is not one of 0..5

Charge rule, for crawl, takeoff and fly (docs/robot.md section 6): refused when the charge left
above the reserve cannot carry the minimum time of the mode at its mean current,

    (soc - reserve_soc) capacity < current minimum_time

with the flight current and minimum_flight_time for takeoff and fly, the crawl current and
minimum_crawl_time for crawl. reserve_soc is the charge at which hover can no longer be held;
crawl could run the cell further down, so the rule is conservative there. It applies to
switches on command and to touch-down into crawl; lift-off is not checked (the charge was
checked at takeoff, and in the air only landing helps).

``events`` counts the mode changes and the refusals; ``last_cause`` tells what made the last
one: a refusal's reason (1-4), 2 also for a tip-over switch and 1 for a touch-down or a
righting into idle for want of charge, 5 a request taken, 6 lift-off, 7 touch-down, 8 righted
(0 before any event).

Outputs: ``frequency_command`` follows the routed command by at most ``slew_rate`` h per step,
every step, so a switch never steps a module's command (at t0 it starts at the routed command:
there is no earlier command to slew from). It depends within the instant on the two frequency
inputs only, its mode being state, so no algebraic loop forms through the flight stack, whose
arming is a state output. Every other output describes the state at the end of the step.
"""
from __future__ import annotations

import math
from enum import IntEnum

from components import ranges
from components.base import Component, Input, Output, Parameter, StateOutput, model_of
from components.card import robot


class Mode(IntEnum):
    """The supervisor's modes, numbered as on its ports."""

    IDLE = 0
    CRAWL = 1
    TAKEOFF = 2
    FLY = 3
    LAND = 4
    RIGHTING = 5


class Cause(IntEnum):
    """What made an event: a refusal's reason (1-4) or a switch's cause."""

    NONE = 0
    BATTERY = 1
    TIPPED_OVER = 2
    NOT_ALLOWED = 3
    NO_SUCH_MODE = 4
    REQUEST = 5
    LIFT_OFF = 6
    TOUCH_DOWN = 7
    RIGHTED = 8


FLIGHT_MODES = frozenset({Mode.TAKEOFF, Mode.FLY, Mode.LAND})
DRIVEN_MODES = frozenset({Mode.CRAWL, Mode.TAKEOFF, Mode.FLY})  # charge rule and upright rule
SAFE_MODES = frozenset({Mode.IDLE, Mode.RIGHTING})  # reachable from any mode
ALLOWED = {Mode.IDLE: {Mode.CRAWL, Mode.TAKEOFF}, Mode.CRAWL: {Mode.IDLE, Mode.TAKEOFF},
           Mode.TAKEOFF: {Mode.FLY, Mode.LAND}, Mode.FLY: {Mode.LAND},
           Mode.LAND: {Mode.CRAWL, Mode.IDLE}, Mode.RIGHTING: {Mode.IDLE, Mode.CRAWL}}
MODE_NUMBERS = frozenset(int(mode) for mode in Mode)
LANDING_MODES = frozenset({Mode.IDLE, Mode.CRAWL})  # what land_into may name
_OFF = (0.0,) * robot.MODULE_COUNT
STACK_PORTS = {Mode.CRAWL: "ground_frequency", Mode.RIGHTING: "righting_frequency",
               **{mode: "flight_frequency" for mode in FLIGHT_MODES}}  # who drives each mode


def requested_mode(request: float) -> Mode | None:
    """The mode a request value names (rounded), None when it names none."""
    if not math.isfinite(request) or round(request) not in MODE_NUMBERS:
        return None
    return Mode(round(request))


def allowed(current: Mode, target: Mode) -> bool:
    """True when the switch current -> target is allowed."""
    return target in SAFE_MODES or target in ALLOWED[current]


def held(duration: float, condition: bool, h: float) -> float:
    """How long a condition has held after a step of h: extended while it holds, else 0."""
    return duration + h if condition else 0.0


def confirmed(duration: float, needed: float) -> bool:
    """True when a condition has held at least ``needed`` (to the rounding of summed steps)."""
    return duration >= needed or math.isclose(duration, needed)


class ModeSupervisor(Component):
    """Switches the robot's mode on command and on state; routes one stack's module commands.

    The flight or the ground stack's frequency commands reach the drive, slew-limited; a
    switch the charge cannot carry is refused (the module docstring has the rules)."""

    slew_rate = Parameter(robot.SUPERVISOR_SLEW_RATE)
    liftoff_confirm_time = Parameter(robot.LIFTOFF_CONFIRM_TIME)
    touchdown_confirm_time = Parameter(robot.TOUCHDOWN_CONFIRM_TIME)
    tipover_angle = Parameter(robot.TIPOVER_ANGLE)
    tipover_confirm_time = Parameter(robot.TIPOVER_CONFIRM_TIME)
    drive_cut_angle = Parameter(robot.STATIC_TIPPING_ANGLE)
    land_into = Parameter(int(Mode.CRAWL), "1", "mode after touch-down: 1 crawl, 0 idle",
                          valid=ranges.one_of(*sorted(LANDING_MODES)))
    righted_into = Parameter(int(Mode.IDLE), "1", "mode once righted: 1 crawl, 0 idle",
                             valid=ranges.one_of(*sorted(LANDING_MODES)))
    model_capacity = Parameter(robot.BATTERY_CAPACITY,
                               description=model_of("capacity", "the cell's charge"))
    flight_current = Parameter(robot.FLIGHT_CURRENT)
    crawl_current = Parameter(robot.CRAWL_CURRENT)
    reserve_soc = Parameter(robot.RESERVE_SOC)
    minimum_flight_time = Parameter(robot.MINIMUM_FLIGHT_TIME)
    minimum_crawl_time = Parameter(robot.MINIMUM_CRAWL_TIME)
    initial_mode = Parameter(int(Mode.IDLE), "1", "mode at t0 (0..5)",
                             valid=ranges.one_of(*sorted(MODE_NUMBERS)))

    request = Input(0.0, "1", "mode asked for (0..5); a change is a switch command",
                    valid=ranges.one_of(*sorted(MODE_NUMBERS)))
    on_ground = Input(0.0, "1", "1 while a foot or tip is below the ground plane")
    roll = Input(0.0, "rad", "measured roll (Z-X-Y)")
    pitch = Input(0.0, "rad", "measured pitch (Z-X-Y)")
    soc = Input(1.0, "1", "battery state of charge",
                valid=ranges.between(0.0, 1.0, "a state of charge: empty to full"))
    flight_frequency = Input(_OFF, "Hz", "the flight stack's module commands (the Mixer's)")
    ground_frequency = Input(_OFF, "Hz", "the ground controller's module commands")
    righting_frequency = Input(_OFF, "Hz", "the righting controller's module commands")
    righting_done = Input(0.0, "1", "1 once the righting controller has the robot upright")

    frequency_command = Output(_OFF, "Hz", "routed module commands, slew-limited",
                               depends_on=("flight_frequency", "ground_frequency",
                                           "righting_frequency"))
    mode = StateOutput(0.0, "1", "current mode (0..5)")
    events = StateOutput(0.0, "1", "mode changes plus refusals since the start")
    refusals = StateOutput(0.0, "1", "refused switch commands since the start")
    refusal_reason = StateOutput(0.0, "1", "why the standing request was refused (0 none, 1-4)")
    last_cause = StateOutput(0.0, "1", "what made the last event (0 none, 1-8)")
    flight_armed = StateOutput(0.0, "1", "1 in takeoff, fly and land")
    ground_armed = StateOutput(0.0, "1", "1 in crawl")
    righting_armed = StateOutput(0.0, "1", "1 in righting")
    drive_cut = StateOutput(0.0, "1", "1 while the protective cut holds the drive off")

    def setup(self, t0: float) -> None:
        """Start in the initial mode with no event."""
        self.current = Mode(self.initial_mode)
        self.standing_request: Mode | None = self.current
        self.event_count = self.refusal_count = 0
        self.reason, self.cause = Cause.NONE, Cause.NONE
        self.airborne_time = self.grounded_time = self.tipped_time = 0.0
        self.cut = False
        self.command = _OFF
        self._request_value = None  # the request last read: unchanged, it asks for nothing new
        self._read = tuple(self.index(name) for name in ("request", "on_ground", "roll", "pitch"))
        self._stacks = {mode: self.index(port) for mode, port in STACK_PORTS.items()}
        flight_charge = self.flight_current * self.minimum_flight_time
        self.charge_needed = {Mode.CRAWL: self.crawl_current * self.minimum_crawl_time,
                              Mode.TAKEOFF: flight_charge, Mode.FLY: flight_charge}

    def initialize(self) -> None:
        """Outputs at t0: the initial mode, its routed command unslewed."""
        self.command = self._routed()
        self._publish()

    def do_step(self, t: float, h: float) -> None:
        """Time the contact and tilt, take the request, switch on state, then the outputs."""
        request, on_ground, roll, pitch = map(self.inputs.item, self._read)
        grounded = on_ground >= 0.5
        self._time_conditions(grounded, roll, pitch, h)
        if request != self._request_value:
            self._request_value = request
            self._take_request(requested_mode(request))
        self._switch_on_state()
        falling = grounded and _tilt(roll, pitch) > self.drive_cut_angle  # the protective cut
        self.cut = self.current not in SAFE_MODES and falling
        if self.cut:
            self.command = _OFF
        else:
            step = self.slew_rate * h
            self.command = tuple(now + min(max(routed - now, -step), step)
                                 for now, routed in zip(self.command, self._routed()))
        self._publish()

    # ----- mode logic ----------------------------------------------------------------------
    def _time_conditions(self, grounded: bool, roll: float, pitch: float, h: float) -> None:
        tilted = max(abs(roll), abs(pitch)) > self.tipover_angle
        self.airborne_time = held(self.airborne_time, not grounded, h)
        self.grounded_time = held(self.grounded_time, grounded, h)
        self.tipped_time = held(self.tipped_time, grounded and tilted, h)

    def _take_request(self, requested: Mode | None) -> None:
        if requested == self.standing_request:
            return
        self.standing_request = requested
        reason = self._refusal(requested)
        if reason is not Cause.NONE:
            self.refusal_count += 1
            self._event(reason)
            self.reason = reason
            return
        self.reason = Cause.NONE
        if requested is not self.current:
            self._switch(requested, Cause.REQUEST)

    def _refusal(self, requested: Mode | None) -> Cause:
        """Why a request is refused (Cause.NONE: it is not)."""
        if requested is None:
            return Cause.NO_SUCH_MODE
        if requested is self.current:
            return Cause.NONE
        if not allowed(self.current, requested):
            return Cause.NOT_ALLOWED
        if requested in DRIVEN_MODES and self._tipped_over():
            return Cause.TIPPED_OVER
        if not self._affordable(requested):
            return Cause.BATTERY
        return Cause.NONE

    def _switch_on_state(self) -> None:
        if self.current not in SAFE_MODES and self._tipped_over():
            self._switch(Mode.RIGHTING, Cause.TIPPED_OVER)
        elif self.current is Mode.TAKEOFF and confirmed(self.airborne_time,
                                                          self.liftoff_confirm_time):
            self._switch(Mode.FLY, Cause.LIFT_OFF)
        elif self.current is Mode.LAND and confirmed(self.grounded_time,
                                                       self.touchdown_confirm_time):
            self._settle_into(Mode(self.land_into), Cause.TOUCH_DOWN)
        elif self.current is Mode.RIGHTING and self.righting_done >= 0.5:
            self._settle_into(Mode(self.righted_into), Cause.RIGHTED)

    def _settle_into(self, mode: Mode, cause: Cause) -> None:
        """Switch to idle or crawl on the ground; idle when the charge cannot carry crawl."""
        if self._affordable(mode):
            self._switch(mode, cause)
        else:
            self._switch(Mode.IDLE, Cause.BATTERY)

    def _tipped_over(self) -> bool:
        return confirmed(self.tipped_time, self.tipover_confirm_time)

    def _affordable(self, mode: Mode) -> bool:
        """The charge rule: (soc - reserve_soc) capacity >= current x minimum time (always
        True for a mode that drives no module)."""
        if mode not in self.charge_needed:
            return True
        return (self.soc - self.reserve_soc) * self.model_capacity >= self.charge_needed[mode]

    def _switch(self, mode: Mode, cause: Cause) -> None:
        self.current = mode
        self._event(cause)

    def _event(self, cause: Cause) -> None:
        self.event_count += 1
        self.cause = cause

    # ----- outputs -------------------------------------------------------------------------
    def _routed(self) -> tuple[float, ...]:
        """The commands of the stack that drives the current mode (off in idle)."""
        stack = self._stacks.get(self.current)
        return _OFF if stack is None else tuple(self.inputs[stack].tolist())

    def _publish(self) -> None:
        """Every output, in their declared order."""
        current = self.current
        self.outputs[:] = (*self.command, float(current), float(self.event_count),
                           float(self.refusal_count), float(self.reason), float(self.cause),
                           float(current in FLIGHT_MODES), float(current is Mode.CRAWL),
                           float(current is Mode.RIGHTING), float(self.cut))


def _tilt(roll: float, pitch: float) -> float:
    """The body's tilt from upright, acos(cos roll cos pitch)."""
    return math.acos(max(-1.0, min(1.0, math.cos(roll) * math.cos(pitch))))
