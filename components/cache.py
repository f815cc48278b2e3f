"""The cache folder (``$TRIFLAP_CACHE``, default ``~/.cache/triflap``) that holds what a process
works out once for the next ones: compiled libraries, crawl tables, plans' solutions, documents
found valid, library results (``remembered``). Files in it are written atomically, so parallel
processes may share it."""
from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import tempfile
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

CACHE_ENV = "TRIFLAP_CACHE"
DEFAULT_CACHE = Path("~/.cache/triflap")


def cache_dir() -> Path:
    """The cache folder."""
    return Path(os.environ.get(CACHE_ENV) or DEFAULT_CACHE).expanduser()


def cache_key(parts: Sequence[str]) -> str:
    """A cached file's key: a hash of everything that shapes what it holds."""
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()[:24]


def cache_path(prefix: str, parts: Sequence[str], suffix: str = "") -> Path:
    """The cache folder's ``<prefix>-<key of parts><suffix>``."""
    return cache_dir() / f"{prefix}-{cache_key(parts)}{suffix}"


def write_atomically(path: Path, write: Callable[[Path], object]) -> None:
    """Create ``path`` (and its folder) through a temporary file in its folder and a rename:
    readers see the whole file or none."""
    path.parent.mkdir(parents=True, exist_ok=True)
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


def remembered(name: str, library: str, compute: Callable[..., np.ndarray],
               *arguments: np.ndarray) -> np.ndarray:
    """``compute(*arguments)``, a result of ``library`` kept in the cache folder.

    Some results a warm process needs (a few small matrices, a graph's components) come from a
    library whose import costs more than the rest of the process' set-up: scipy's. Each is kept
    as ``<name>-<key>.npy``, the key hashing the name, the library's version and the
    arguments' shapes, types and exact bytes, so a process that finds it reads it back to the
    bit and ``compute`` (which imports the library) does not run. One that cannot be read is
    computed again."""
    key = hashlib.sha256(f"{name} {library} {library_version(library)}".encode())
    for argument in arguments:
        key.update(f"{argument.shape} {argument.dtype}".encode() + argument.tobytes())
    path = cache_dir() / f"{name}-{key.hexdigest()[:24]}.npy"
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError):
        pass
    result = np.asarray(compute(*arguments))
    write_atomically(path, lambda temporary: save_array(temporary, result))
    return result


def save_array(path: Path, array: np.ndarray) -> None:
    """``array`` in .npy form at exactly ``path`` (np.save given a name would add ``.npy``)."""
    with open(path, "wb") as file:
        np.save(file, array, allow_pickle=False)
