"""Errors of bad input and of failed runs, each naming where the problem is."""
from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Iterable


class ScenarioError(Exception):
    """Bad input: the message names the file, the line, the key path and what was expected.

    The CLI prints it as one line and exits with code 2.
    """


# line breaks (as str.splitlines sees them) and NUL, written as escapes in a message, so that a
# value quoted from the input keeps the message on one line
_ONE_LINE = str.maketrans({c: repr(c)[1:-1] for c in
                           "\n\r\v\f\x00\x1c\x1d\x1e\x85\u2028\u2029"})


class RunError(Exception):
    """A run that failed while stepping; the message names the component and variable."""


@dataclass(frozen=True)
class Location:
    """Where a value was written: file, line (1-based, 0 when unknown) and key path."""

    file: str
    line: int
    key: str

    def error(self, message: str) -> ScenarioError:
        """A ScenarioError at this place, its message on one line."""
        where = f"{self.file}:{self.line}" if self.line else self.file
        text = f"{where}: {self.key}: {message}" if self.key else f"{where}: {message}"
        return ScenarioError(text.translate(_ONE_LINE))

    def child(self, key: str | int, line: int | None = None) -> "Location":
        """The location of a key below this one (same line unless given)."""
        path = f"{self.key}[{key}]" if isinstance(key, int) else (
            f"{self.key}.{key}" if self.key else str(key))
        return Location(self.file, self.line if line is None else line, path)


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """`` (did you mean a, b?)`` with the closest known names, or nothing."""
    close = difflib.get_close_matches(name, list(known), n=3)
    return f" (did you mean {', '.join(close)}?)" if close else ""
