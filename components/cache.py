"""The cache folder (``$TRIFLAP_CACHE``, default ``~/.cache/triflap``) that holds what a process
works out once for the next ones: compiled libraries, crawl tables, plans' solutions, documents
found valid. Files in it are written atomically, so parallel processes may share it."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable

CACHE_ENV = "TRIFLAP_CACHE"
DEFAULT_CACHE = Path("~/.cache/triflap")


def cache_dir() -> Path:
    """The cache folder."""
    return Path(os.environ.get(CACHE_ENV) or DEFAULT_CACHE).expanduser()


def write_atomically(path: Path, write: Callable[[Path], object]) -> None:
    """Create ``path`` through a temporary file in its directory and a rename."""
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    try:
        write(Path(temporary))
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.unlink(temporary)
