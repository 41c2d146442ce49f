"""The OpenSCENARIO XML 1.x expression language: ``${...}`` values.

An attribute value of an OpenSCENARIO file is either a literal, a parameter
reference ``$name`` (the whole value), or an expression ``${...}``. This module
evaluates the expressions, as ASAM OpenSCENARIO XML 1.2/1.3 defines them
(User Guide, "Parameters and expressions"):

========  ==========================================  =============
level     operators                                   associativity
========  ==========================================  =============
1 (high)  ``( )``, function calls                      --
2         unary ``-``, ``not``                         right
3         ``**`` (power)                               left
4         ``*``, ``/``, ``%``                          left
5         ``+``, ``-`` (binary)                        left
6         ``and``                                      left
7 (low)   ``or``                                       left
========  ==========================================  =============

Operands are numbers (``12``, ``1.5``, ``2e-3``), ``true``/``false``,
parameter references ``$name`` and the constant ``pi``. Functions:
``round`` (half away from zero), ``floor``, ``ceil``, ``sqrt``, ``pow``,
``sin``, ``cos``, ``tan``, ``asin``, ``acos``, ``atan``, ``sign``, ``abs``,
``max``, ``min`` (two arguments each for ``pow``, ``max``, ``min``).

Arithmetic is in double precision; ``/`` is real division and ``%`` the
remainder with the sign of the dividend (C ``fmod``). ``round``, ``floor``
and ``ceil`` return integers. Booleans are not numbers: ``true + 1`` is
refused, as are division by zero, ``sqrt`` of a negative number and any
result that is not finite. Every refusal is an :class:`ExpressionError`
naming the expression and what is wrong in it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Union

__all__ = ["ExpressionError", "Value", "evaluate", "evaluate_expression"]

#: A parameter or expression value.
Value = Union[float, int, bool, str]


class ExpressionError(ValueError):
    """A malformed or unevaluable expression (the message names it)."""


_TOKEN = re.compile(
    r"""\s*(?:
        (?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
      | (?P<ref>\$[A-Za-z_][A-Za-z0-9_]*)
      | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
      | (?P<op>\*\*|[-+*/%(),])
    )""",
    re.VERBOSE,
)


@dataclass(frozen=True)
class _Tok:
    kind: str  # "num", "ref", "name", "op", "end"
    text: str
    pos: int


def _tokenize(text: str) -> list[_Tok]:
    tokens: list[_Tok] = []
    pos = 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            bad = text[pos:].lstrip()[:1]
            raise ExpressionError(f"unexpected character {bad!r} at position {pos + 1}")
        kind = m.lastgroup or "op"
        tokens.append(_Tok(kind, m.group(kind), m.start(kind)))
        pos = m.end()
    tokens.append(_Tok("end", "", len(text)))
    return tokens


def _number(v: Value, what: str) -> float | int:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ExpressionError(f"{what} needs a number, got {v!r}")
    return v


def _boolean(v: Value, what: str) -> bool:
    if not isinstance(v, bool):
        raise ExpressionError(f"{what} needs a boolean, got {v!r}")
    return v


def _round_half_away(x: float) -> int:
    return int(math.floor(abs(x) + 0.5)) * (1 if x >= 0 else -1)


def _sqrt(x: float) -> float:
    if x < 0:
        raise ExpressionError(f"sqrt of a negative number ({x!r})")
    return math.sqrt(x)


def _asin(x: float) -> float:
    if not -1.0 <= x <= 1.0:
        raise ExpressionError(f"asin outside [-1, 1] ({x!r})")
    return math.asin(x)


def _acos(x: float) -> float:
    if not -1.0 <= x <= 1.0:
        raise ExpressionError(f"acos outside [-1, 1] ({x!r})")
    return math.acos(x)


def _sign(x: float) -> int:
    return (x > 0) - (x < 0)


_FUNCTIONS: dict[str, tuple[int, Callable[..., float | int]]] = {
    "round": (1, _round_half_away),
    "floor": (1, lambda x: int(math.floor(x))),
    "ceil": (1, lambda x: int(math.ceil(x))),
    "sqrt": (1, _sqrt),
    "pow": (2, lambda x, y: math.pow(x, y)),
    "sin": (1, math.sin),
    "cos": (1, math.cos),
    "tan": (1, math.tan),
    "asin": (1, _asin),
    "acos": (1, _acos),
    "atan": (1, math.atan),
    "sign": (1, _sign),
    "abs": (1, abs),
    "max": (2, max),
    "min": (2, min),
}
_CONSTANTS: dict[str, Value] = {"pi": math.pi, "true": True, "false": False}
_KEYWORDS = {"not", "and", "or"}


class _Parser:
    """Recursive descent over the token list, one method per precedence level."""

    def __init__(self, text: str, lookup: Callable[[str], Value]) -> None:
        self.text = text
        self.tokens = _tokenize(text)
        self.i = 0
        self.lookup = lookup

    def peek(self) -> _Tok:
        return self.tokens[self.i]

    def take(self) -> _Tok:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def expect(self, text: str) -> None:
        tok = self.take()
        if tok.text != text or tok.kind == "num":
            found = "the end" if tok.kind == "end" else repr(tok.text)
            raise ExpressionError(f"expected {text!r} at position {tok.pos + 1}, found {found}")

    def is_op(self, *texts: str) -> bool:
        tok = self.peek()
        return tok.kind in ("op", "name") and tok.text in texts

    def parse(self) -> Value:
        if self.peek().kind == "end":
            raise ExpressionError("empty expression")
        v = self.or_expr()
        tok = self.peek()
        if tok.kind != "end":
            raise ExpressionError(f"unexpected {tok.text!r} at position {tok.pos + 1}")
        return v

    def or_expr(self) -> Value:
        v = self.and_expr()
        while self.is_op("or"):
            self.take()
            rhs = self.and_expr()
            v = _boolean(v, "'or'") | _boolean(rhs, "'or'")
        return v

    def and_expr(self) -> Value:
        v = self.additive()
        while self.is_op("and"):
            self.take()
            rhs = self.additive()
            v = _boolean(v, "'and'") & _boolean(rhs, "'and'")
        return v

    def additive(self) -> Value:
        v = self.multiplicative()
        while self.is_op("+", "-"):
            op = self.take().text
            rhs = _number(self.multiplicative(), f"'{op}'")
            lhs = _number(v, f"'{op}'")
            v = lhs + rhs if op == "+" else lhs - rhs
        return v

    def multiplicative(self) -> Value:
        v = self.power()
        while self.is_op("*", "/", "%"):
            op = self.take().text
            rhs = _number(self.power(), f"'{op}'")
            lhs = _number(v, f"'{op}'")
            if op == "*":
                v = lhs * rhs
            elif rhs == 0:
                raise ExpressionError(f"division by zero ('{op}')")
            elif op == "/":
                v = lhs / rhs
            else:
                v = math.fmod(lhs, rhs)
        return v

    def power(self) -> Value:
        v = self.unary()
        while self.is_op("**"):
            self.take()
            rhs = _number(self.unary(), "'**'")
            lhs = _number(v, "'**'")
            try:
                v = math.pow(lhs, rhs)
            except ValueError:
                raise ExpressionError(f"{lhs!r} ** {rhs!r} has no real value") from None
            except OverflowError:
                raise ExpressionError(f"{lhs!r} ** {rhs!r} is not finite") from None
        return v

    def unary(self) -> Value:
        if self.is_op("-"):
            self.take()
            return -_number(self.unary(), "unary '-'")
        if self.is_op("not"):
            self.take()
            return not _boolean(self.unary(), "'not'")
        return self.primary()

    def primary(self) -> Value:
        tok = self.take()
        if tok.kind == "num":
            text = tok.text
            return float(text) if any(c in text for c in ".eE") else int(text)
        if tok.kind == "ref":
            return self.lookup(tok.text[1:])
        if tok.kind == "op" and tok.text == "(":
            v = self.or_expr()
            self.expect(")")
            return v
        if tok.kind == "name" and tok.text in _FUNCTIONS:
            arity, fn = _FUNCTIONS[tok.text]
            self.expect("(")
            args = [self.or_expr()]
            while self.is_op(","):
                self.take()
                args.append(self.or_expr())
            self.expect(")")
            if len(args) != arity:
                raise ExpressionError(f"{tok.text}() takes {arity} argument(s), got {len(args)}")
            nums = [_number(a, f"{tok.text}()") for a in args]
            return fn(*nums)
        if tok.kind == "name" and tok.text in _CONSTANTS:
            return _CONSTANTS[tok.text]
        if tok.kind == "name" and tok.text not in _KEYWORDS:
            raise ExpressionError(
                f"unknown name {tok.text!r} at position {tok.pos + 1} (parameters are written $name)"
            )
        found = "the end" if tok.kind == "end" else repr(tok.text)
        raise ExpressionError(f"expected a value at position {tok.pos + 1}, found {found}")


def evaluate_expression(text: str, lookup: Callable[[str], Value] | Mapping[str, Value]) -> Value:
    """Evaluates the body of ``${...}`` (without the braces).

    ``lookup`` resolves a parameter name (without ``$``) to its value; a
    mapping is looked up, a missing name raising :class:`ExpressionError`.
    """
    if isinstance(lookup, Mapping):
        table = lookup

        def lookup_fn(name: str) -> Value:
            if name not in table:
                raise ExpressionError(f"parameter ${name} is not declared")
            return table[name]

    else:
        lookup_fn = lookup
    try:
        value = _Parser(text, lookup_fn).parse()
    except ExpressionError as err:
        raise ExpressionError(f"expression ${{{text}}}: {err}") from None
    if isinstance(value, float) and not math.isfinite(value):
        raise ExpressionError(f"expression ${{{text}}}: the result is not finite ({value!r})")
    return value


def evaluate(text: str, lookup: Callable[[str], Value] | Mapping[str, Value]) -> Value:
    """The value of an attribute: ``${expr}`` evaluated, ``$name`` looked up,
    anything else returned as the literal string."""
    stripped = text.strip()
    if stripped.startswith("${"):
        if not stripped.endswith("}"):
            raise ExpressionError(f"expression {text!r}: missing the closing '}}'")
        return evaluate_expression(stripped[2:-1], lookup)
    if stripped.startswith("$"):
        name = stripped[1:]
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            raise ExpressionError(f"parameter reference {text!r} is not a name")
        return evaluate_expression(stripped, lookup)
    return text
