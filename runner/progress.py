"""Progress on the terminal: a bar (tqdm, with the time left) for work that takes more than a
few seconds of wall time (a run's simulated time, an animation's frames), and the components'
reports of long work (a crawl table built on first use) on stderr. A bar is drawn on stderr
only when stderr is a terminal: never into a log or a pipe."""
from __future__ import annotations

import logging
import sys
import time

from tqdm import tqdm

SHOW_AFTER_S = 2.0
CHECK_EVERY = 500


class Progress:
    """Shows the work done against its total (by default a run's simulated time against the
    stop time) once it has taken SHOW_AFTER_S; ``check_every`` updates are counted between two
    looks at the clock."""

    def __init__(self, stop: float, enabled: bool, unit: str = "s", what: str = "simulated",
                 check_every: int = CHECK_EVERY) -> None:
        self.stop = stop
        self.enabled = enabled and sys.stderr.isatty()
        self.unit, self.what, self.check_every = unit, what, check_every
        self.started = time.perf_counter()
        self.calls = 0
        self.bar: tqdm | None = None
        self.shown = 0.0

    def update(self, t: float) -> None:
        """Note the work done so far (the simulated time); cheap except every check_every
        calls."""
        self.calls += 1
        if not self.enabled or self.calls % self.check_every:
            return
        if self.bar is None:
            if time.perf_counter() - self.started < SHOW_AFTER_S:
                return
            self.bar = tqdm(total=round(self.stop, 6), unit=self.unit, unit_scale=False,
                            desc=self.what, leave=False)
        self.bar.update(round(t - self.shown, 6))
        self.shown = t

    def close(self) -> None:
        """Remove the bar, if shown."""
        if self.bar is not None:
            self.bar.close()


class WorkReport(logging.Handler):
    """The components' long work on stderr, one ``triflap: ...`` line per plain record.

    A record with ``progress`` in its extra rewrites one live line on a terminal (the next
    plain line replaces it) and is dropped when stderr is not a terminal, so a log or a pipe
    gets the start and end lines only.
    """

    def __init__(self) -> None:
        super().__init__(logging.INFO)
        self.live = False  # a progress line is showing

    def emit(self, record: logging.LogRecord) -> None:
        """Write the record (stderr looked up now, so a redirected stderr is honoured)."""
        stream = sys.stderr
        text = f"triflap: {record.getMessage()}"
        if getattr(record, "progress", None) is not None:
            if stream.isatty():
                stream.write(f"\r{text}\x1b[K")
                self.live = True
        else:
            stream.write(("\r\x1b[K" if self.live else "") + text + "\n")
            self.live = False
        stream.flush()


def report_work(logger: str = "components") -> None:
    """Show the INFO records of ``logger`` (the components' long work) with WorkReport, once."""
    target = logging.getLogger(logger)
    target.setLevel(logging.INFO)
    if not any(isinstance(handler, WorkReport) for handler in target.handlers):
        target.addHandler(WorkReport())
