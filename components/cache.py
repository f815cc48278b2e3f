"""The cache folder (``$TRIFLAP_CACHE``, default ``~/.cache/triflap``) that holds what a process
works out once for the next ones: compiled libraries, crawl tables, plans' solutions, documents
found valid. Files in it are written atomically, so parallel processes may share it."""
from __future__ import annotations

import functools
import importlib.util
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


@functools.cache
def library_version(name: str) -> str:
    """The installed version of the library ``name``, for the keys of cached files.

    Read from the name of the ``<name>-<version>.dist-info`` folder beside the package, as pip
    installs it: a directory listing, where importlib.metadata costs its import (the email
    parser with it, some 40 ms of a short command's start). importlib.metadata answers when
    there is no such folder (another installer's layout)."""
    spec = importlib.util.find_spec(name)
    origin = Path(spec.origin) if spec is not None and spec.origin else None
    if origin is not None:
        prefix = f"{name.replace('-', '_')}-"
        for entry in os.scandir(origin.parent.parent):
            if entry.name.startswith(prefix) and entry.name.endswith(".dist-info"):
                return entry.name[len(prefix):-len(".dist-info")]
    from importlib.metadata import version
    return version(name)
