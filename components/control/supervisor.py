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

import functools
from enum import IntEnum
from typing import Any

import casadi as ca

from components import ranges
from components.base import Component, Input, Output, Parameter, StateOutput, model_of
from components.card import robot
from components.codegen import ComponentStep
from components.law import Law
from components.layout import Layout, pack, port_layout, size, slices, split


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


STATE: Layout = (("mode", 1), ("standing", 1), ("read", 1), ("request", 1), ("events", 1),
                 ("refusals", 1), ("reason", 1), ("cause", 1), ("airborne_time", 1),
                 ("grounded_time", 1), ("tipped_time", 1), ("cut", 1),
                 ("command", robot.MODULE_COUNT))  # the law's state: standing -1 names no mode
CONSTANTS: Layout = (("h", 1), ("initializing", 1), ("slew_rate", 1),
                     ("liftoff_confirm_time", 1), ("touchdown_confirm_time", 1),
                     ("tipover_angle", 1), ("tipover_confirm_time", 1), ("drive_cut_angle", 1),
                     ("land_into", 1), ("righted_into", 1), ("model_capacity", 1),
                     ("flight_current", 1), ("crawl_current", 1), ("reserve_soc", 1),
                     ("minimum_flight_time", 1), ("minimum_crawl_time", 1))
NO_MODE = -1.0  # the standing request when the request names no mode


def allowed(current: Mode, target: Mode) -> bool:
    """True when the switch current -> target is allowed."""
    return target in SAFE_MODES or target in ALLOWED[current]


class ModeSupervisor(Component):
    """Switches the robot's mode on command and on state; routes one stack's module commands.

    The flight or the ground stack's frequency commands reach the drive, slew-limited; a
    switch the charge cannot carry is refused (the module docstring has the rules). Each step is
    one compiled law (``supervisor_law``), which the master fuses with the laws around it."""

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
        """Start in the initial mode, as if it had been requested, with no event; bind the law."""
        self._state = pack(STATE, {name: 0.0 for name, _ in STATE} | {
            "mode": self.initial_mode, "standing": self.initial_mode,
            "command": _OFF})
        stepping = {"h": 0.0, "initializing": 0.0}  # set for each step; the rest: parameters
        self._constants = pack(CONSTANTS, stepping | {
            name: self.parameters_view[name] for name, _ in CONSTANTS if name not in stepping})
        self._slots = slices(CONSTANTS)
        self._step = ComponentStep(supervisor_law(), self._state, self._constants)

    def initialize(self) -> None:
        """Outputs at t0: the initial mode, its routed command unslewed (the law's
        initializing branch: nothing is read as a request or a switch)."""
        self._constants[self._slots["initializing"]] = 1.0
        self._step(self.inputs, self.outputs)
        self._constants[self._slots["initializing"]] = 0.0

    def do_step(self, t: float, h: float) -> None:
        """Time the contact and tilt, take the request, switch on state, then the outputs."""
        self._constants[self._slots["h"]] = h
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The supervisor's law over h is the whole step."""
        self._constants[self._slots["h"]] = h
        return Law(self._step)


@functools.lru_cache(maxsize=1)
def supervisor_law() -> ca.Function:
    """(state, inputs, constants) -> (state, outputs) over a step h, the rules of the module
    docstring in their order: the contact and tilt timed, a changed request taken or refused,
    the switches on state, the protective cut, then the slew-limited routed command. With
    ``initializing`` 1 the state is kept and the routed command taken as it is (at t0)."""
    state, inputs = ca.SX.sym("state", size(STATE)), ca.SX.sym("inputs", size(_INPUTS))
    constants = ca.SX.sym("constants", size(CONSTANTS))
    x, u, c = split(state, STATE), split(inputs, _INPUTS), split(constants, CONSTANTS)
    h = c["h"]
    grounded = u["on_ground"] >= 0.5
    tilted = ca.fmax(ca.fabs(u["roll"]), ca.fabs(u["pitch"])) > c["tipover_angle"]
    timers = {"airborne_time": _held(x["airborne_time"], ca.logic_not(grounded), h),
              "grounded_time": _held(x["grounded_time"], grounded, h),
              "tipped_time": _held(x["tipped_time"], ca.logic_and(grounded, tilted), h)}
    tipped_over = _confirmed(timers["tipped_time"], c["tipover_confirm_time"])
    rules = _Rules(c, u["soc"], tipped_over)
    book = {name: x[name] for name in ("mode", "standing", "events", "refusals", "reason",
                                       "cause")}
    changed = ca.logic_or(x["read"] < 0.5, u["request"] != x["request"])
    book = _merge(changed, rules.take(book, _requested(u["request"])), book)
    book = rules.switch_on_state(book, timers, u["righting_done"])
    mode = book["mode"]
    falling = ca.logic_and(grounded, _tilt(u["roll"], u["pitch"]) > c["drive_cut_angle"])
    cut = ca.logic_and(ca.logic_not(_within(mode, SAFE_MODES)), falling)
    routed = _routed(mode, u)
    step = c["slew_rate"] * h
    slewed = x["command"] + ca.fmin(ca.fmax(routed - x["command"], -step), step)
    command = ca.if_else(cut, ca.DM.zeros(robot.MODULE_COUNT), slewed)
    stepped = {**book, **timers, "read": 1.0, "request": u["request"], "cut": cut,
               "command": command}
    initializing = c["initializing"] > 0.5
    kept = ca.vertcat(state[:-robot.MODULE_COUNT], _routed(x["mode"], u))
    next_state = ca.if_else(initializing, kept, ca.vertcat(*(stepped[name] for name, _ in STATE)))
    out = split(next_state, STATE)
    outputs = ca.vertcat(out["command"], out["mode"], out["events"], out["refusals"],
                         out["reason"], out["cause"], _within(out["mode"], FLIGHT_MODES),
                         out["mode"] == float(Mode.CRAWL), out["mode"] == float(Mode.RIGHTING),
                         out["cut"])
    return ca.Function("supervisor_law", [state, inputs, constants], [next_state, outputs])


class _Rules:
    """The switching rules on symbols: a request taken or refused, the switches on state."""

    def __init__(self, c: dict, soc: ca.SX, tipped_over: ca.SX) -> None:
        self.c, self.soc, self.tipped_over = c, soc, tipped_over

    def take(self, book: dict, requested: ca.SX) -> dict:
        """A changed request: nothing when it is the standing one, else it stands, and it is
        refused (counted, with its reason) or taken (a switch unless it is the current mode)."""
        reason = self.refusal(book["mode"], requested)
        refused = reason > 0.5
        switched = ca.logic_and(ca.logic_not(refused), requested != book["mode"])
        taken = {**book, "standing": requested,
                 "refusals": book["refusals"] + ca.if_else(refused, 1.0, 0.0),
                 "reason": reason}
        taken = _merge(refused, _event(taken, reason), taken)
        taken = _merge(switched, _switch(taken, requested, Cause.REQUEST), taken)
        return _merge(requested == book["standing"], book, taken)

    def refusal(self, current: ca.SX, requested: ca.SX) -> ca.SX:
        """Why a request is refused (0: it is not), checked in the docstring's order: the
        first rule that holds gives the reason."""
        rules = ((requested == NO_MODE, Cause.NO_SUCH_MODE),
                 (requested == current, Cause.NONE),
                 (ca.logic_not(_allowed(current, requested)), Cause.NOT_ALLOWED),
                 (ca.logic_and(_within(requested, DRIVEN_MODES), self.tipped_over),
                  Cause.TIPPED_OVER),
                 (ca.logic_not(self.affordable(requested)), Cause.BATTERY))
        reason = ca.SX(float(Cause.NONE))
        for holds, cause in reversed(rules):
            reason = ca.if_else(holds, float(cause), reason)
        return reason

    def affordable(self, mode: ca.SX) -> ca.SX:
        """The charge rule: (soc - reserve_soc) capacity >= current x minimum time (true for a
        mode that drives no module)."""
        c = self.c
        flight, crawl = (c["flight_current"] * c["minimum_flight_time"],
                         c["crawl_current"] * c["minimum_crawl_time"])
        needed = ca.if_else(mode == Mode.CRAWL, crawl, flight)
        enough = (self.soc - c["reserve_soc"]) * c["model_capacity"] >= needed
        return ca.logic_or(ca.logic_not(_within(mode, DRIVEN_MODES)), enough)

    def switch_on_state(self, book: dict, timers: dict, righting_done: ca.SX) -> dict:
        """Tip-over, lift-off, touch-down, righted: the first that holds switches."""
        c, mode = self.c, book["mode"]
        rules = (
            (ca.logic_and(ca.logic_not(_within(mode, SAFE_MODES)), self.tipped_over),
             _switch(book, float(Mode.RIGHTING), Cause.TIPPED_OVER)),
            (ca.logic_and(mode == Mode.TAKEOFF, _confirmed(timers["airborne_time"],
                                                           c["liftoff_confirm_time"])),
             _switch(book, float(Mode.FLY), Cause.LIFT_OFF)),
            (ca.logic_and(mode == Mode.LAND, _confirmed(timers["grounded_time"],
                                                        c["touchdown_confirm_time"])),
             self.settle_into(book, c["land_into"], Cause.TOUCH_DOWN)),
            (ca.logic_and(mode == Mode.RIGHTING, righting_done >= 0.5),
             self.settle_into(book, c["righted_into"], Cause.RIGHTED)))
        for holds, switched in reversed(rules):
            book = _merge(holds, switched, book)
        return book

    def settle_into(self, book: dict, mode: ca.SX, cause: Cause) -> dict:
        """Switch to idle or crawl on the ground; idle when the charge cannot carry crawl."""
        return _merge(self.affordable(mode), _switch(book, mode, cause),
                      _switch(book, float(Mode.IDLE), Cause.BATTERY))


_INPUTS: Layout = port_layout(ModeSupervisor, "input")


def _requested(request: ca.SX) -> ca.SX:
    """The mode a request names, rounded half to even as Python's round; NO_MODE when it names
    none (not finite, or no mode's number)."""
    whole = ca.floor(request)
    part = request - whole
    even = ca.fmod(whole, 2.0) == 0.0
    rounded = ca.if_else(part > 0.5, whole + 1.0,
                         ca.if_else(part < 0.5, whole, ca.if_else(even, whole, whole + 1.0)))
    named = ca.logic_and(request - request == 0.0, _within(rounded, MODE_NUMBERS))
    return ca.if_else(named, rounded, NO_MODE)


def _allowed(current: ca.SX, target: ca.SX) -> ca.SX:
    """``allowed`` on symbols: one of the allowed (current, target) pairs."""
    pairs = [ca.logic_and(current == int(a), target == int(b)) for a in Mode for b in Mode
             if a != b and allowed(a, b)]
    return functools.reduce(ca.logic_or, pairs)


def _within(mode: ca.SX, modes: frozenset) -> ca.SX:
    """1 when the mode is one of ``modes``."""
    return functools.reduce(ca.logic_or, [mode == int(m) for m in sorted(modes)])


def _held(duration: ca.SX, condition: ca.SX, h: ca.SX) -> ca.SX:
    """How long a condition has held after a step of h: extended while it holds, else 0."""
    return ca.if_else(condition, duration + h, 0.0)


def _confirmed(duration: ca.SX, needed: ca.SX) -> ca.SX:
    """A condition held at least ``needed``, to the rounding of summed steps (math.isclose's
    relative 1e-9)."""
    return ca.logic_or(duration >= needed, ca.fabs(duration - needed)
                       <= 1e-9 * ca.fmax(ca.fabs(duration), ca.fabs(needed)))


def _switch(book: dict, mode: Any, cause: Cause) -> dict:
    return _event({**book, "mode": mode}, float(cause))


def _event(book: dict, cause: Any) -> dict:
    return {**book, "events": book["events"] + 1.0, "cause": cause}


def _merge(condition: ca.SX, chosen: dict, other: dict) -> dict:
    """Each entry of ``chosen`` where the condition holds, of ``other`` elsewhere."""
    return {name: ca.if_else(condition, chosen[name], other[name]) for name in other}


def _routed(mode: ca.SX, u: dict) -> ca.SX:
    """The commands of the stack that drives the mode (off in idle)."""
    routed = ca.DM.zeros(robot.MODULE_COUNT)
    for stack_mode, port in STACK_PORTS.items():
        routed = ca.if_else(mode == int(stack_mode), u[port], routed)
    return routed


def _tilt(roll: ca.SX, pitch: ca.SX) -> ca.SX:
    """The body's tilt from upright, acos(cos roll cos pitch)."""
    return ca.acos(ca.fmax(-1.0, ca.fmin(1.0, ca.cos(roll) * ca.cos(pitch))))
