"""A document found valid is not checked again; an invalid one always is, for its message, and
any change to the data or the schema is checked anew."""
import pytest

from components.cache import CACHE_ENV
from components.documents import validation, verdicts
from components.documents.errors import ScenarioError
from components.documents.yamlfile import LocatedDocument

SCHEMA = {"type": "object", "properties": {"every": {"type": "integer"}}}


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    return tmp_path


def _check(data) -> None:
    validation.first_violation(validation.Validator(SCHEMA), LocatedDocument("f.yaml", data, {}))


def test_a_valid_document_is_not_checked_again(cache, monkeypatch):
    _check({"every": 2})
    assert [path.name.startswith("valid-") for path in cache.iterdir()] == [True]
    monkeypatch.setattr(validation.Validator, "iter_errors",
                        lambda self, data: pytest.fail("checked again"))
    _check({"every": 2})


def test_an_invalid_document_is_checked_every_time(cache):
    for _ in range(2):
        with pytest.raises(ScenarioError, match="every"):
            _check({"every": 2.0})
    assert not any(cache.iterdir())


def test_other_data_or_another_schema_is_checked_anew(cache):
    _check({"every": 2})
    assert not verdicts.known_valid(SCHEMA, {"every": 2.0})
    assert not verdicts.known_valid({**SCHEMA, "required": ["name"]}, {"every": 2})
    assert verdicts.known_valid(SCHEMA, {"every": 2})
