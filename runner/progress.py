"""Progress on the terminal: a bar (tqdm, with the time left) for work that takes more than a
few seconds of wall time (a run's simulated time, an animation's frames), and the components'
reports of long work (a crawl table built on first use) on stderr. A bar is drawn on stderr
only when stderr is a terminal: never into a log or a pipe."""
from __future__ import annotations

import logging
import sys
import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # tqdm is imported when a bar is drawn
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
            from tqdm import tqdm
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

    A record with ``progress = (done, total)`` in its extra (total None when not known) moves a
    bar on a terminal, with the time left: its ``work`` names the work (else the message), its
    ``unit`` what is counted, its ``delay`` how long the work may run before the bar shows.
    The bar ends when done reaches total or at the next plain line. Progress records are
    dropped when stderr is not a terminal, so a log or a pipe gets the plain lines only.
    """

    def __init__(self) -> None:
        super().__init__(logging.INFO)
        self.bar: tqdm | None = None

    def emit(self, record: logging.LogRecord) -> None:
        """Write the record (stderr looked up now, so a redirected stderr is honoured)."""
        stream = sys.stderr
        progress = getattr(record, "progress", None)
        if progress is not None:
            if stream.isatty():
                self._advance(stream, record, *progress)
            return
        self._end_bar()
        stream.write(f"triflap: {record.getMessage()}\n")
        stream.flush()

    def _advance(self, stream, record: logging.LogRecord, done: int, total: int | None) -> None:
        if self.bar is None:
            from tqdm import tqdm
            work = getattr(record, "work", None) or record.getMessage()
            self.bar = tqdm(total=total, desc=f"triflap: {work}",
                            unit=getattr(record, "unit", "it"),
                            file=stream, leave=False, delay=getattr(record, "delay", 0.0),
                            initial=done)
        self.bar.update(done - self.bar.n)
        if total is not None and done >= total:
            self._end_bar()

    def _end_bar(self) -> None:
        if self.bar is not None:
            bar, self.bar = self.bar, None
            bar.close()


def report_work(logger: str = "components") -> None:
    """Show the INFO records of ``logger`` (the components' long work) with WorkReport, once."""
    target = logging.getLogger(logger)
    target.setLevel(logging.INFO)
    if not any(isinstance(handler, WorkReport) for handler in target.handlers):
        target.addHandler(WorkReport())
