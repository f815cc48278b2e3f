"""Fresh Python processes: a result worked out in one must be read back in the next without
scipy, from the cache folder alone."""
import subprocess
import sys
from pathlib import Path

NO_SCIPY = "import sys\nsys.modules['scipy'] = None  # any import of scipy fails\n"


def warm_without_scipy(setup: str, probe: str, cache: Path) -> str:
    """What ``probe`` prints (after ``setup``) in a fresh process where any import of scipy
    fails, once a first process has run the same and warmed ``cache``, its cache folder; both
    must succeed and print the same."""
    first, second = (_run(code + f"{setup}\n{probe}\n", cache) for code in ("", NO_SCIPY))
    assert second == first
    return second


def _run(code: str, cache: Path) -> str:
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={"TRIFLAP_CACHE": str(cache), "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr
    return done.stdout
