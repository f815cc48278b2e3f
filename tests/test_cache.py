"""The cache folder's helpers: the library versions its keys hold are the installed ones, and a
remembered result is computed once and read back to the bit."""
from importlib.metadata import PackageNotFoundError, version

import numpy as np
import pytest

from components.cache import library_version, remembered


@pytest.mark.parametrize("name", ["scipy", "jsonschema", "referencing", "numpy"])
def test_library_version_is_the_installed_distributions(name):
    assert library_version(name) == version(name)


def test_library_version_of_a_module_without_a_dist_info_folder_asks_importlib_metadata():
    with pytest.raises(PackageNotFoundError):  # the test package is no installed distribution
        library_version.__wrapped__("tests")


def test_remembered_computes_once_and_reads_the_result_back_to_the_bit(tmp_path, monkeypatch):
    monkeypatch.setenv("TRIFLAP_CACHE", str(tmp_path))
    calls = []

    def compute(a):
        calls.append(a.copy())
        return np.sqrt(a)

    a = np.array([2.0, 3.0])
    first = remembered("test-sqrt", "numpy", compute, a)
    again = remembered("test-sqrt", "numpy", compute, a)
    assert len(calls) == 1 and np.array_equal(first, again) and np.array_equal(first, np.sqrt(a))
    remembered("test-sqrt", "numpy", compute, a.astype(np.float32))  # another type, another key
    remembered("test-sqrt", "numpy", compute, a[::-1].copy())  # other bytes, another key
    assert len(calls) == 3 and len(list(tmp_path.glob("test-sqrt-*.npy"))) == 3


def test_remembered_computes_again_a_result_it_cannot_read(tmp_path, monkeypatch):
    monkeypatch.setenv("TRIFLAP_CACHE", str(tmp_path))
    remembered("test-neg", "numpy", np.negative, np.ones(2))
    (kept,) = tmp_path.glob("test-neg-*.npy")
    kept.write_bytes(b"not an array")
    assert np.array_equal(remembered("test-neg", "numpy", np.negative, np.ones(2)), -np.ones(2))
