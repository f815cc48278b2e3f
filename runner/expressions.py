"""The safe expression language of phase conditions and metrics.

Grammar: signal names (``inst.var``, ``inst.var[2]`` for a vector element, ``time``,
``phase_time``: the time since the running phase began), numbers, ``+ - * /``, unary ``-``,
comparisons (chains allowed), ``and``, ``or``, ``not``, parentheses and the functions ``abs``,
``min``, ``max``, ``sqrt``, ``sin``, ``cos``, ``atan2(y, x)`` (radians) and ``norm`` (the
Euclidean norm of two or three arguments, for distances). The text is parsed with the standard
library's ``ast`` into a syntax tree, every node is checked against this grammar, and the tree
is turned into a chain of numpy calls; nothing is ever passed to ``eval``. The same compiled
expression evaluates a scalar condition each step and a whole recorded column at once.

Bounds: an expression is at most ``MAX_EXPRESSION_CHARACTERS`` (1000) characters long and
nests at most ``MAX_EXPRESSION_DEPTH`` (64) operations deep (``a + b + c`` is two deep,
``-(-x)`` two), and its numbers are finite; the shipped scenarios' longest is 180 characters.
"""
from __future__ import annotations

import ast
import sys
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

Evaluator = Callable[[], object]
Resolver = Callable[[str], Evaluator]

TIME = "time"
PHASE_TIME = "phase_time"  # time since the running phase began
CLOCKS = (TIME, PHASE_TIME)

_BINARY = {ast.Add: np.add, ast.Sub: np.subtract, ast.Mult: np.multiply, ast.Div: np.divide}
_COMPARE = {ast.Lt: np.less, ast.LtE: np.less_equal, ast.Gt: np.greater,
            ast.GtE: np.greater_equal, ast.Eq: np.equal, ast.NotEq: np.not_equal}
_BOOLEAN = {ast.And: np.logical_and, ast.Or: np.logical_or}
_FUNCTIONS = {"abs": (np.abs, (1,)), "sqrt": (np.sqrt, (1,)), "min": (np.minimum, (2,)),
              "max": (np.maximum, (2,)), "sin": (np.sin, (1,)), "cos": (np.cos, (1,)),
              "atan2": (np.arctan2, (2,)),
              "norm": (lambda *parts: np.sqrt(sum(np.square(p) for p in parts)), (2, 3))}
GRAMMAR = ("signals, numbers, + - * /, comparisons, and, or, not, abs(), min(), max(), sqrt(), "
           "sin(), cos(), atan2(), norm()")


MAX_EXPRESSION_CHARACTERS = 1000
MAX_EXPRESSION_DEPTH = 64


class ExpressionError(ValueError):
    """The text is not in the expression language; the message says where and why."""


@dataclass(frozen=True)
class Expression:
    """A parsed expression: its text, its syntax tree and the signals it reads."""

    text: str
    tree: ast.expr = field(compare=False, repr=False)
    signals: tuple[str, ...] = ()

    def compile(self, resolve: Resolver) -> Evaluator:
        """An evaluator reading each signal through ``resolve(name)``."""
        return _compile(self.tree, resolve)


def parse(text: object) -> Expression:
    """Parse and check an expression; ExpressionError names the offending part."""
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise ExpressionError(f"expected an expression ({GRAMMAR}), got {text!r}")
    source = str(text)
    if len(source) > MAX_EXPRESSION_CHARACTERS:
        raise ExpressionError(f"an expression of {len(source)} characters: expected at most "
                              f"{MAX_EXPRESSION_CHARACTERS}")
    try:
        tree = ast.parse(source.strip(), mode="eval").body
    except SyntaxError as error:
        raise ExpressionError(f"'{source}' is not a valid expression "
                              f"(column {error.offset}): expected {GRAMMAR}") from None
    signals: list[str] = []
    _check(tree, source, signals, 1)
    return Expression(source, tree, tuple(dict.fromkeys(signals)))


def signal_name(node: ast.expr) -> str | None:
    """``inst.var`` / ``inst.var[2]`` / ``time`` for a name node, None for anything else."""
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
        return f"{node.value.id}.{node.attr}"
    if (isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Constant)
            and type(node.slice.value) is int):
        base = signal_name(node.value)
        return f"{base}[{node.slice.value}]" if base and "[" not in base else None
    return None


def _check(node: ast.expr, source: str, signals: list[str], depth: int) -> None:
    name = signal_name(node)
    if name is not None:
        signals.append(name)
        return
    children: list[ast.expr]
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        if not abs(node.value) <= sys.float_info.max:  # an integer beyond floats, inf, nan
            raise ExpressionError(f"'{source}': expected finite numbers, got "
                                  f"{_short(node.value)}")
        return
    if depth > MAX_EXPRESSION_DEPTH:
        raise ExpressionError(f"'{source}' nests more than {MAX_EXPRESSION_DEPTH} operations "
                              "deep")
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        children = [node.left, node.right]
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd, ast.Not)):
        children = [node.operand]
    elif isinstance(node, ast.BoolOp):
        children = node.values
    elif isinstance(node, ast.Compare) and all(type(op) in _COMPARE for op in node.ops):
        children = [node.left, *node.comparators]
    elif _is_function_call(node):
        children = node.args
    else:
        part = ast.get_source_segment(source.strip(), node) or source
        raise ExpressionError(f"'{part}' is outside the expression language in '{source}': "
                              f"expected {GRAMMAR}")
    for child in children:
        _check(child, source, signals, depth + 1)


def _short(number: int | float) -> str:
    text = str(number)
    return text if len(text) <= 20 else f"a number of {len(text)} digits"


def _is_function_call(node: ast.expr) -> bool:
    return (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in _FUNCTIONS and not node.keywords
            and len(node.args) in _FUNCTIONS[node.func.id][1])


def _compile(node: ast.expr, resolve: Resolver) -> Evaluator:
    name = signal_name(node)
    if name is not None:
        return resolve(name)
    if isinstance(node, ast.Constant):
        value = float(node.value)
        return lambda: value
    if isinstance(node, ast.BinOp):
        return _apply(_BINARY[type(node.op)], [node.left, node.right], resolve)
    if isinstance(node, ast.UnaryOp):
        unary = {ast.USub: np.negative, ast.UAdd: np.positive, ast.Not: np.logical_not}
        return _apply(unary[type(node.op)], [node.operand], resolve)
    if isinstance(node, ast.BoolOp):
        return _chain(_BOOLEAN[type(node.op)], [_compile(v, resolve) for v in node.values])
    if isinstance(node, ast.Compare):
        return _compare(node, resolve)
    function, _ = _FUNCTIONS[node.func.id]
    return _apply(function, node.args, resolve)


def _apply(function: Callable, args: list[ast.expr], resolve: Resolver) -> Evaluator:
    compiled = [_compile(a, resolve) for a in args]
    if len(compiled) == 1:
        (only,) = compiled
        return lambda: function(only())
    if len(compiled) == 2:
        left, right = compiled
        return lambda: function(left(), right())
    return lambda: function(*(part() for part in compiled))


def _chain(function: Callable, parts: list[Evaluator]) -> Evaluator:
    def evaluate() -> object:
        result = parts[0]()
        for part in parts[1:]:
            result = function(result, part())
        return result
    return evaluate


def _compare(node: ast.Compare, resolve: Resolver) -> Evaluator:
    operands = [_compile(n, resolve) for n in (node.left, *node.comparators)]
    tests = [_COMPARE[type(op)] for op in node.ops]
    pairs = [(test, operands[i], operands[i + 1]) for i, test in enumerate(tests)]
    if len(pairs) == 1:
        ((test, left, right),) = pairs
        return lambda: test(left(), right())
    return _chain(np.logical_and, [lambda t=t, a=a, b=b: t(a(), b()) for t, a, b in pairs])
