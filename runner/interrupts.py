"""Ctrl-C (SIGINT) and SIGTERM as an exception a run can end on in order.

Inside ``signals_as_interrupts()`` either signal raises ``Interrupted`` in the main thread,
wherever it is (in setup, say), except in two kinds of block. In the stepping loop
(``polled()``) a first signal waits for the loop's check after the step under way, where the
time reached, the rows and the metrics' samples agree; a second one, for a step that does not
end, raises at once. The run catches it, keeps what it recorded and
writes its summary; the command exits with the shell's code for the signal, 128 + its number
(130 for SIGINT, 143 for SIGTERM). A signal after the run has ended (a second one) but
before its files are in place ends the command at once, the rows so far left in
results.partial.csv. Inside ``deferred()`` (a block
of rows being written, the final files put in place) a signal waits until the block is done,
so no file is cut in the middle of a write. ``Interrupted`` derives from BaseException, as
KeyboardInterrupt does, so a component's ``except Exception`` does not swallow it.
"""
from __future__ import annotations

import contextlib
import signal
from types import FrameType
from typing import Iterator

CAUGHT = (signal.SIGINT, signal.SIGTERM)


class Interrupted(BaseException):
    """A run stopped by a signal; ``name`` is the signal's ('SIGINT', 'SIGTERM')."""

    def __init__(self, signal_number: int) -> None:
        self.name = signal.Signals(signal_number).name
        self.exit_code = 128 + signal_number
        super().__init__(f"interrupted by {self.name}")


class _State:
    """Whether signals wait (the depth of nested deferred blocks, a polled loop) and the one
    that waits."""

    depth = 0
    polling = False
    pending: int | None = None


def exit_code(signal_name: str) -> int:
    """The shell's exit code for a process ended by the signal: 128 + its number."""
    return 128 + signal.Signals[signal_name].value


@contextlib.contextmanager
def signals_as_interrupts() -> Iterator[None]:
    """SIGINT and SIGTERM raise Interrupted inside the block; the old handlers come back after.
    A signal the process was started ignoring (a job started in the background) stays ignored."""
    previous = {number: signal.signal(number, _raise) for number in CAUGHT
                if signal.getsignal(number) is not signal.SIG_IGN}
    try:
        yield
    finally:
        _State.pending = None  # a signal never outlives the block that caught it
        for number, handler in previous.items():
            signal.signal(number, handler)


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """A signal that arrives inside the block is raised when the block has finished."""
    _State.depth += 1
    try:
        yield
    finally:
        _State.depth -= 1
    if _State.depth == 0 and not _State.polling:
        raise_pending()


@contextlib.contextmanager
def polled() -> Iterator[None]:
    """A first signal that arrives inside the block waits for ``raise_pending()`` (or the end
    of the block); a second one raises at once, unless a write is under way."""
    _State.polling = True
    try:
        yield
    finally:
        _State.polling = False
    raise_pending()


def raise_pending() -> None:
    """Raise Interrupted for a signal that has been waiting, if one has."""
    if _State.pending is not None:
        number, _State.pending = _State.pending, None
        raise Interrupted(number)


def _raise(number: int, frame: FrameType | None) -> None:
    if _State.depth or (_State.polling and _State.pending is None):
        _State.pending = number
        return
    _State.pending = None  # said at once: nothing waits any more
    raise Interrupted(number)
