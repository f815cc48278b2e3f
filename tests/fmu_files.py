"""Test FMUs whose modelDescription is edited after the build, to declare what a builder cannot
(a min and max, an FMI 2 Enumeration): the binaries and resources stay as built."""
from __future__ import annotations

import zipfile
from pathlib import Path
from typing import Callable


def with_model_description(built: Path, target: Path, edit: Callable[[str], str]) -> Path:
    """A copy of the FMU ``built`` at ``target`` with its modelDescription.xml passed through
    ``edit``."""
    with zipfile.ZipFile(built) as source, zipfile.ZipFile(target, "w") as copy:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "modelDescription.xml":
                data = edit(data.decode()).encode()
            copy.writestr(item, data)
    return target
