"""The safe expression language: what it accepts, what it evaluates, what it refuses."""
from __future__ import annotations

import numpy as np
import pytest

from runner.expressions import ExpressionError, parse

VALUES = {"a.x": 2.0, "b.v[2]": -3.0, "time": 1.5}


def evaluate(text: str, values=VALUES):
    return parse(text).compile(lambda name: (lambda: values[name]))()


@pytest.mark.parametrize("text, expected", [
    ("a.x > 1", True), ("a.x > 1 and b.v[2] > 0", False), ("a.x > 1 or b.v[2] > 0", True),
    ("not a.x > 1", False), ("abs(b.v[2]) == 3", True), ("1 < a.x < 3", True),
    ("1 < a.x < 1.5", False), ("(a.x + 1) * 2 / 3", 2.0), ("-a.x - b.v[2]", 1.0),
    ("max(a.x, time) - min(a.x, time)", 0.5), ("sqrt(a.x * 8)", 4.0), ("time >= 1.5", True),
    ("2", 2.0), ("norm(a.x, 1.5 * time - 0.25)", 2.0 * 2 ** 0.5),
    ("norm(a.x, 2 * a.x - 4, b.v[2] + 3)", 2.0),
    ("atan2(b.v[2], 3)", -0.25 * 3.141592653589793),  # y = -3, x = 3
    ("atan2(sin(7), cos(7))", 7 - 2 * 3.141592653589793),  # an angle wrapped to (-pi, pi]
])
def test_scalar_evaluation(text, expected):
    assert evaluate(text) == pytest.approx(expected)


def test_signals_are_listed_once():
    assert parse("a.x > 1 and a.x < b.v[2] or time > 2").signals == ("a.x", "b.v[2]", "time")


def test_columns_evaluate_elementwise():
    columns = {"a.x": np.array([0.0, 1.0, 2.0]), "b.v[2]": np.array([1.0, 1.0, -1.0])}
    result = evaluate("a.x > 0.5 and b.v[2] > 0", columns)
    assert result.tolist() == [False, True, False]


@pytest.mark.parametrize("text", [
    "a.x ** 2", "__import__('os')", "a.x.real.imag", "open('f')", "[1, 2]", "a.x if 1 else 2",
    "lambda: 1", "a.x[1][2]", "abs(a.x, 2)", "'text'", "a.x @ a.x", "a.x // 2", "f(a.x)",
    "a.x in (1, 2)", "a.x[b.y]", "True and a.x", "norm(a.x)", "norm(a.x, 1, 2, 3)",
])
def test_outside_the_language_is_refused(text):
    with pytest.raises(ExpressionError):
        parse(text)


@pytest.mark.parametrize("text", ["a.x >", "", "a.x > > 1", None, ["a.x"]])
def test_malformed_is_refused(text):
    with pytest.raises(ExpressionError):
        parse(text)
