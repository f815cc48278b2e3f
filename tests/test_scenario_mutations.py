"""The shipped scenarios, mutated, never crash ``check`` or hang it, and odd ``--set`` values
never crash ``run``.

Each example takes a shipped scenario (scenarios/*.yaml, in a copy of the folder so that its
``extends`` finds the copied bases) and mutates it one to three times: a key or element
deleted, a value of the wrong type, a key that is not a string, deep nesting, an edge number
(huge integers, nan, inf, -0, 1e308, 1e-320), a broken reference (unknown instance, variable,
signal or base file), an out-of-range value, a document that contains itself, any of these
inside an inline plan; sometimes the text is cut short as well. ``check`` must accept it (exit 0) or refuse it with exit 2 and
exactly one line on stderr starting ``triflap: error:``, within ``CHECK_TIME_BOUND_S`` per
document; any exception is a failure. A few short runs (``run --stop 0.3``) of flight scenarios
with odd ``--set`` values must end with exit 0 or 1 and the run's verdict line, or with exit 2
and one clean line, never a traceback.

Seeded (derandomized) and small by default; a long run takes the number of documents from
``--fuzz-examples N`` or ``TRIFLAP_FUZZ_EXAMPLES=N`` and reports the figures (accepted, clean
errors) at the end of the session:

    python3 -m pytest -q tests/test_scenario_mutations.py --fuzz-examples 10000
"""
from __future__ import annotations

import contextlib
import copy
import io
import math
import shutil
import signal
import time
from pathlib import Path
from typing import Any, Callable, Iterator

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from components.documents import yamlfile
from runner.cli import main

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
SHIPPED = {path.name: yamlfile.load(path).data for path in sorted(SCENARIOS.glob("*.yaml"))}
CHECK_EXAMPLES, RUN_EXAMPLES = 120, 6  # the default, fast in CI
CHECK_TIME_BOUND_S = 5.0
RUN_TIME_BOUND_S = 60.0  # a run's setup may compile the model's kernels on a fresh machine
CLEAN_ERROR = "triflap: error: "

HUGE = {"HUGE_INTEGER_400": "9" * 400, "HUGE_INTEGER_5000": "9" * 5000}  # beyond yaml.dump
EDGE_NUMBERS = [*HUGE, math.nan, math.inf, -math.inf, -0.0, 0, -1, 2.0, 1e308, -1e308, 1e-320,
                5e-324, 2 ** 63, 1e20]
WRONG_TYPES = [None, True, "text", 3, 0.5, [], {}, [1, 2, 3], {"a": 1}, [[1]],
               {"card": "MASS"}, {"card": "NOPE"}, "inst.var", "1e999"]
TEXTS = ["", " ", "\n", "a\nb", "a\0b", "\u2028", "é", "{", "*a", "nope.position",
         "airframe.nope", "airframe.position[9]", "norm(", "a" * 3000, "-" * 200 + "1"]
NON_STRING_KEYS = [1, 1.5, True, None, -0.0]
NEW_KEYS = ["bogus", "", "1x", "a.b", "name", "robot", "type", "fmu", "every"]
EXTENDS = ["missing.yaml", "SELF", "", ".", "a" * 5000, "a\0b.yaml", "base.yaml", "robot.yaml"]
ROBOT_KEYS = ["mass", "leg_height", "gravity", "inertia", "nope"]
DEPTHS = [5, 31, 32, 33, 200]


def _nested(depth: int) -> Any:
    value: Any = 1
    for level in range(depth):
        value = [value] if level % 2 else {"a": value}
    return value


VALUES = st.one_of(st.sampled_from(EDGE_NUMBERS + WRONG_TYPES + TEXTS).map(copy.deepcopy),
                   st.sampled_from(DEPTHS).map(_nested))  # fresh: a mutation may change them


# ----- mutations of a document (data as the YAML reader gives it) ---------------------------
def _nodes(document: Any) -> list[tuple[Any, Any]]:
    """(container, key) of every value in the document, each container visited once."""
    found, seen, stack = [], set(), [document]
    while stack:
        node = stack.pop()
        if id(node) in seen or not isinstance(node, (dict, list)):
            continue
        seen.add(id(node))
        for key in (list(node) if isinstance(node, dict) else range(len(node))):
            found.append((node, key))
            stack.append(node[key])
    return found


def _delete(container: Any, key: Any, draw: Callable) -> None:
    del container[key]


def _replace(container: Any, key: Any, draw: Callable) -> None:
    container[key] = draw(VALUES)


def _rename(container: Any, key: Any, draw: Callable) -> None:
    if isinstance(container, dict):
        container[draw(st.sampled_from(NON_STRING_KEYS + NEW_KEYS))] = container.pop(key)


def _insert(container: Any, key: Any, draw: Callable) -> None:
    target = container[key]
    if isinstance(target, dict):
        target[draw(st.sampled_from(NON_STRING_KEYS + NEW_KEYS))] = draw(VALUES)
    elif isinstance(target, list):
        target.append(target if draw(st.booleans()) else draw(VALUES))  # itself, or a value


def _out_of_range(container: Any, key: Any, draw: Callable) -> None:
    value = container[key]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        factor = draw(st.sampled_from([-1, 0, 1e300, 1e-300, -1e9]))
        container[key] = value * factor if factor else 0


def _break_reference(container: Any, key: Any, draw: Callable) -> None:
    value = container[key]
    if isinstance(value, str) and "." in value:
        instance, _, rest = value.partition(".")
        container[key] = draw(st.sampled_from([f"nope.{rest}", f"{instance}.nope",
                                               f"{instance}.{rest}[7]", instance]))


MUTATIONS = [_delete, _replace, _rename, _insert, _out_of_range, _break_reference]


def _mutate(document: dict, draw: Callable, name: str) -> None:
    """One mutation at a drawn place, or one of the document-wide ones."""
    kind = draw(st.sampled_from(["place"] * 6 + ["extends", "robot", "plan"]))
    if kind == "extends":
        base = draw(st.sampled_from(EXTENDS))
        document["extends"] = f"fuzz_{name}" if base == "SELF" else base
    elif kind == "robot":
        robot = document.setdefault("robot", {})
        if isinstance(robot, dict):
            robot[draw(st.sampled_from(ROBOT_KEYS))] = draw(VALUES)
    elif kind == "plan":
        _mutate_plan(document, draw)
    else:
        _mutate_place(document, draw)


def _mutate_place(document: Any, draw: Callable) -> None:
    if _nodes(document):
        container, key = draw(st.sampled_from(_nodes(document)))
        draw(st.sampled_from(MUTATIONS))(container, key, draw)


def _mutate_plan(document: dict, draw: Callable) -> None:
    """One mutation inside an inline plan (a Reference's plan_text), when there is one."""
    plans = [(c, k) for c, k in _nodes(document) if k == "plan_text" and isinstance(c[k], str)]
    if plans:
        container, key = draw(st.sampled_from(plans))
        try:
            plan = yaml.safe_load(container[key])
        except (yaml.YAMLError, ValueError):  # an earlier mutation broke it already
            return
        _mutate_place(plan, draw)
        container[key] = _text(plan, draw)


def _text(document: dict, draw: Callable) -> str:
    """The document as YAML, its huge integers written out, sometimes cut short."""
    text = yaml.safe_dump(document, allow_unicode=True, sort_keys=False)
    for marker, digits in HUGE.items():
        text = text.replace(marker, digits)
    if draw(st.integers(0, 9)) == 0:
        text = text[:draw(st.integers(0, len(text)))]
    return text


# ----- running the command line within a time bound -------------------------------------------
class Hang(Exception):
    """A document that held the command past the time bound."""


@contextlib.contextmanager
def _time_bound(seconds: float) -> Iterator[None]:
    def interrupt(signum: int, frame: Any) -> None:
        raise Hang(f"still running after {seconds} s")
    previous = signal.signal(signal.SIGALRM, interrupt)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _cli(bound_s: float, *args: str) -> tuple[int, str, str]:
    """Run the command line in-process within ``bound_s``: exit code, stdout, stderr."""
    out, err = io.StringIO(), io.StringIO()
    started = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), _time_bound(bound_s):
        code = main(list(args))
    assert time.perf_counter() - started < bound_s
    return code, out.getvalue(), err.getvalue()


def _outcome(code: int, err: str) -> str:
    """accepted, or a clean error; an assertion error for anything else."""
    if code == 0:
        return "accepted"
    lines = err.strip().splitlines()
    assert code == 2, (code, err)
    assert len(lines) == 1 and lines[0].startswith(CLEAN_ERROR), err
    return "clean error"


@pytest.fixture(scope="module")
def shipped_copy(tmp_path_factory) -> Path:
    """A copy of the scenarios folder, where the mutated documents are written."""
    folder = tmp_path_factory.mktemp("scenarios")
    for name in SHIPPED:
        shutil.copy(SCENARIOS / name, folder / name)
    return folder


def test_mutated_shipped_scenarios_check_cleanly(shipped_copy, fuzz_examples, fuzz_figures):
    @settings(max_examples=fuzz_examples or CHECK_EXAMPLES, deadline=None, derandomize=True,
              database=None, suppress_health_check=[HealthCheck.too_slow])
    @given(st.data())
    def check(data) -> None:
        name = data.draw(st.sampled_from(sorted(SHIPPED)))
        document = copy.deepcopy(SHIPPED[name])
        for _ in range(data.draw(st.integers(1, 3))):
            _mutate(document, data.draw, name)
        path = shipped_copy / f"fuzz_{name}"
        path.write_text(_text(document, data.draw), encoding="utf-8")
        code, _, err = _cli(CHECK_TIME_BOUND_S, "check", str(path))
        fuzz_figures[f"check: {_outcome(code, err)}"] += 1
    check()


RUN_SCENARIOS = ["hover.yaml", "vtol.yaml", "track.yaml"]
SET_TARGETS = ["position.position_setpoint", "position.position_kp", "position.armed",
               "gust.intensity", "gust.enabled", "robot.mass", "robot.gravity",
               "airframe.mass", "reference.plan", "se3.armed", "nobody.x", "position.nope"]
SET_VALUES = ["0.5", "1", "[0, 0, 0.8]", "nan", ".nan", ".inf", "-1", "0", "1e308", "1e-320", "[1, 2]", "[0, 0, .nan]",
              "{a: 1}", "null", "true", "text", "9" * 400, "[" * 40 + "]" * 40,
              "{card: MASS}", "{card: NOPE}", "missing.yaml", "''"]


def test_runs_with_odd_set_values_end_cleanly(tmp_path, fuzz_examples, fuzz_figures):
    @settings(max_examples=min(fuzz_examples or RUN_EXAMPLES, 50), deadline=None,
              derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow])
    @given(st.sampled_from(RUN_SCENARIOS), st.sampled_from(SET_TARGETS),
           st.sampled_from(SET_VALUES))
    def run(name: str, target: str, value: str) -> None:
        code, out, err = _cli(RUN_TIME_BOUND_S, "run", str(SCENARIOS / name), "--stop", "0.3",
                            "--out", str(tmp_path / "out"), "--set", f"{target}={value}")
        assert code in (0, 1, 2), (code, err)
        if code == 2:
            _outcome(code, err)
        else:  # the run's verdict is its first line, a failure named in it
            assert out.startswith(f"{name.removesuffix('.yaml')}: ") and "Traceback" not in err
        fuzz_figures[f"run: exit {code}"] += 1
    run()
