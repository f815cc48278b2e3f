"""A fresh Python process that must do without scipy once its cache folder is warm."""
import subprocess
import sys
from pathlib import Path


def warm_without_scipy(warm_up: str, probe: str, cache: Path) -> str:
    """The output of a fresh process that runs ``warm_up``, then ``probe`` with any import of
    scipy failing, both with ``cache`` as its cache folder; it must succeed."""
    code = (f"{warm_up}\nimport sys\nsys.modules['scipy'] = None  # any import of scipy fails\n"
            f"{probe}\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={"TRIFLAP_CACHE": str(cache), "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr
    return done.stdout
