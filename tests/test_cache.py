"""The cache folder's helpers: the library versions its keys hold are the installed ones."""
from importlib.metadata import PackageNotFoundError, version

import pytest

from components.cache import library_version


@pytest.mark.parametrize("name", ["scipy", "jsonschema", "referencing", "numpy"])
def test_library_version_is_the_installed_distributions(name):
    assert library_version(name) == version(name)


def test_library_version_of_a_module_without_a_dist_info_folder_asks_importlib_metadata():
    with pytest.raises(PackageNotFoundError):  # the test package is no installed distribution
        library_version.__wrapped__("tests")
