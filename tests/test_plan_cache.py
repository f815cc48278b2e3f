"""A flyable plan's solution is kept on disk and read back exactly; any change to the plan, the
robot or the planning code is solved again."""
import dataclasses

import numpy as np
import pytest

from components.cache import CACHE_ENV
from components.documents.errors import Location
from components.planning import solutions, spec as plan_spec
from components.planning.spec import flyable, parse_plan

WHERE = Location("test", 1, "plan")
PLAN = parse_plan({"waypoints": [[0, 0, 1], [1, 0.5, 1.2], [1.5, 1.5, 1]], "durations": [2, 2]})


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    return tmp_path


def _same(a, b):
    return (np.array_equal(a[0].coefficients, b[0].coefficients)
            and np.array_equal(a[0].durations, b[0].durations) and a[1] == b[1])


def test_a_kept_solution_reads_back_exactly_without_solving(cache, monkeypatch):
    solved = flyable(PLAN, WHERE)
    assert [p.name.startswith("plan-") for p in cache.iterdir()] == [True]  # no temporary left
    monkeypatch.setattr(plan_spec, "solve", lambda spec: pytest.fail("solved again"))
    assert _same(flyable(PLAN, WHERE), solved)


def test_another_plan_robot_or_code_is_solved_again(cache, monkeypatch):
    flyable(PLAN, WHERE)
    moved = dataclasses.replace(PLAN, durations=(2.0, 2.0 + 1e-9))
    assert solutions.cached(moved) is None
    with monkeypatch.context() as patched:
        patched.setattr(solutions, "Vehicle", lambda: "a heavier robot")
        assert solutions.cached(PLAN) is None
    with monkeypatch.context() as patched:
        patched.setattr(solutions, "_code_and_libraries", lambda: "edited planning code")
        assert solutions.cached(PLAN) is None
    assert solutions.cached(PLAN) is not None


def test_an_unreadable_solution_is_solved_again(cache):
    solved = flyable(PLAN, WHERE)
    next(cache.iterdir()).write_text("{not json")
    assert solutions.cached(PLAN) is None and _same(flyable(PLAN, WHERE), solved)
