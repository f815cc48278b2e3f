"""A run's output folder and the files in it.

The folder is created and checked writable before anything runs (``prepare_folder``), so a bad
``--out`` costs nothing. ``results.csv`` (a ``time`` column, then one column per recorded
signal, readable by ``fmpy.util.read_csv``) is streamed while the run goes: ``RowStream``
appends the recorded rows in blocks, at least once a second of wall time, to
``results.partial.csv``, and renames it ``results.csv`` when the run has ended (finished,
failed or interrupted). ``summary.json`` is written last, through a temporary file in the
folder renamed into place, so a file named ``results.csv`` or ``summary.json`` is whole; a
``results.partial.csv`` holds the rows of a run that was killed, or whose outputs could not be
written, up to its last block. Nothing is written outside the folder.
"""
from __future__ import annotations

import contextlib
import os
import tempfile
import time
from pathlib import Path
from typing import TYPE_CHECKING, Iterator, TextIO

from components.documents.errors import Location
from runner.interrupts import deferred

if TYPE_CHECKING:
    import numpy as np

RESULTS, PARTIAL_RESULTS, SUMMARY = "results.csv", "results.partial.csv", "summary.json"
FLUSH_INTERVAL_S = 1.0  # wall time from one block of rows to the next, checked at each row
SHOWN_PATH = 120  # characters of a path a message shows
ROWS_KEPT = "; the rows written so far stay in it"


class OutputError(Exception):
    """An output file could not be written during or after a run (a full disk, a folder gone):
    a run failure, reported in one line; the rows so far stay in ``results.partial.csv``."""


def prepare_folder(path: Path, given_at: Location) -> Path:
    """Create the output folder and check that a file can be written in it; a folder that
    cannot be is bad input at ``given_at`` (``--out``, or the scenario name it came from)."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe, probe_path = tempfile.mkstemp(prefix=".write-check-", dir=path)
        os.close(probe)
        os.unlink(probe_path)
    except FileExistsError:
        raise given_at.error(f"cannot use {_shown(path)} as the output folder: it exists and "
                             "is not a folder") from None
    except (OSError, ValueError) as error:
        raise given_at.error(f"cannot write in the output folder {_shown(path)}: "
                             f"{_reason(error)}") from None
    return path


class RowStream:
    """results.csv written while the run goes (see the module docstring)."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.partial = folder / PARTIAL_RESULTS
        self.file: TextIO | None = None
        self.next_flush = 0.0

    def open(self, names: list[str]) -> None:
        """Start the file with its header; the folder's previous results.csv and summary.json
        go, so the folder never holds two runs' files."""
        for stale in (self.folder / RESULTS, self.folder / SUMMARY):
            with _writing(stale):
                stale.unlink(missing_ok=True)
        with _writing(self.partial):
            self.file = open(self.partial, "w", encoding="utf-8")
        self._write(",".join(["time", *names]) + "\n")

    def due(self) -> bool:
        """True when the last block was written FLUSH_INTERVAL_S ago or more."""
        return time.monotonic() >= self.next_flush

    def append(self, rows: np.ndarray) -> None:
        """Write a block of rows (time first, every value to 17 digits) and hand it to the
        system; an empty block writes nothing."""
        if rows.size:
            line = ",".join(["%.17g"] * rows.shape[1]) + "\n"
            self._write("".join([line % tuple(row) for row in rows.tolist()]))

    def finish(self) -> Path:
        """Close the file and give it its final name, results.csv."""
        self.close()
        final = self.folder / RESULTS
        with _writing(final):
            os.replace(self.partial, final)
        return final

    def close(self) -> None:
        """Close the file (after a failure it stays as results.partial.csv)."""
        if self.file is not None:
            file, self.file = self.file, None
            with _writing(self.partial, ROWS_KEPT):
                file.close()

    def _write(self, text: str) -> None:
        """One write and a flush, whole even when a signal arrives (runner.interrupts)."""
        assert self.file is not None, "open() first"
        with deferred(), _writing(self.partial, ROWS_KEPT):
            self.file.write(text)
            self.file.flush()
        self.next_flush = time.monotonic() + FLUSH_INTERVAL_S


def write_atomically(path: Path, content: str | bytes) -> None:
    """Write a whole file or nothing (text as UTF-8, or bytes): a temporary file beside it,
    renamed into place."""
    partial = path.with_name(f".{path.name}.partial")
    data = content.encode("utf-8") if isinstance(content, str) else content
    try:
        with deferred(), _writing(path):
            partial.write_bytes(data)
            os.replace(partial, path)
    finally:
        with contextlib.suppress(OSError):
            partial.unlink(missing_ok=True)


@contextlib.contextmanager
def _writing(path: Path, note: str = "") -> Iterator[None]:
    """An OSError inside is an OutputError naming ``path`` and the system's reason."""
    try:
        yield
    except OSError as error:
        raise OutputError(f"cannot write {_shown(path)}: {_reason(error)}{note}") from None


def _reason(error: Exception) -> str:
    """The system's words for an OSError ('No space left on device'), else the message."""
    return getattr(error, "strerror", None) or str(error)


def _shown(path: Path) -> str:
    """A path for a message: long ones shortened in the middle."""
    text = str(path)
    if len(text) <= SHOWN_PATH:
        return text
    return f"{text[:SHOWN_PATH // 2]}...{text[-SHOWN_PATH // 2:]} ({len(text)} characters)"
