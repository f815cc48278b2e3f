"""Files named in a document (a base file, an FMU, a plan), checked where they are named."""
from __future__ import annotations

from pathlib import Path

from components.documents.errors import Location

SHOWN_CHARACTERS = 80  # of a name quoted in a message; a longer one is cut


def named_file(name: str, relative_to: Path, location: Location, missing: str) -> Path:
    """``relative_to / name`` when it is a file; a ScenarioError at ``location`` when the name
    cannot be a path (a NUL character, a name longer than the file system takes) or no such file
    exists (``missing: path``)."""
    if "\0" in name:
        raise location.error(f"a path cannot hold a NUL character: {_shown(name)}")
    path = relative_to / name
    try:
        found = path.is_file()
    except OSError as error:
        raise location.error(f"cannot use the path {_shown(name)}: {error.strerror}") from None
    if not found:
        raise location.error(f"{missing}: {_shown(str(path))}")
    return path


def _shown(name: str) -> str:
    if len(name) <= SHOWN_CHARACTERS:
        return name
    return f"{name[:SHOWN_CHARACTERS]}... ({len(name)} characters)"
