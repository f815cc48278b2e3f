"""Progress on the terminal: a bar (tqdm) for runs that take more than a few seconds of wall
time, and the components' reports of long work (a crawl table built on first use) on stderr."""
from __future__ import annotations

import logging
import sys
import time

from tqdm import tqdm

SHOW_AFTER_S = 2.0
CHECK_EVERY = 500


class Progress:
    """Shows simulated time against the stop time once a run has taken SHOW_AFTER_S."""

    def __init__(self, stop: float, enabled: bool) -> None:
        self.stop = stop
        self.enabled = enabled
        self.started = time.perf_counter()
        self.calls = 0
        self.bar: tqdm | None = None
        self.shown = 0.0

    def update(self, t: float) -> None:
        """Note the simulated time; cheap except every CHECK_EVERY calls."""
        self.calls += 1
        if not self.enabled or self.calls % CHECK_EVERY:
            return
        if self.bar is None:
            if time.perf_counter() - self.started < SHOW_AFTER_S:
                return
            self.bar = tqdm(total=round(self.stop, 6), unit="s", unit_scale=False,
                            desc="simulated", leave=False)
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
