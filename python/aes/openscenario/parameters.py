"""Parameter declarations of OpenSCENARIO XML: types, values, constraints.

A ``ParameterDeclarations`` block is read in document order: each
declaration's value may be a literal, ``$name`` or ``${expression}`` over the
parameters declared before it. Values given by the caller (a test point, a
``--param NAME=VALUE``, a catalog reference's ``ParameterAssignments``)
replace the declared value of that parameter before the later declarations
are evaluated, so derived parameters (``_Ego_speed = ${$Ego_speed_kph/3.6}``)
follow them. Every value is converted to the declared ``parameterType`` and
checked against its ``ConstraintGroups`` (the value must satisfy every
``ValueConstraint`` of at least one group).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from aes.openscenario.expression import ExpressionError, Value, evaluate

__all__ = ["OpenScenarioError", "Scope", "convert", "declare"]


class OpenScenarioError(ValueError):
    """A refused OpenSCENARIO / OpenDRIVE input. The message names the file,
    the line and the element or parameter; ``element``, ``line`` and ``path``
    carry them."""

    def __init__(self, message: str, *, path: str | None = None, line: int | None = None, element: str | None = None) -> None:
        where = ""
        if path is not None:
            where = f"{path}:{line}: " if line is not None else f"{path}: "
        super().__init__(where + message)
        self.path = path
        self.line = line
        self.element = element


def _tag(el: Any) -> str:
    tag = el.tag
    return tag if isinstance(tag, str) else "?"


def error_at(el: Any, message: str, path: str | None) -> OpenScenarioError:
    """An error naming element ``el`` (its tag) and its source line."""
    return OpenScenarioError(f"<{_tag(el)}>: {message}", path=path, line=getattr(el, "sourceline", None), element=_tag(el))


_TRUE = {"true", "1"}
_FALSE = {"false", "0"}


def convert(value: Value, parameter_type: str, what: str) -> Value:
    """``value`` as ``parameter_type`` (double, int, unsignedInt,
    unsignedShort, boolean, string, dateTime); ValueError naming ``what``."""
    t = parameter_type
    try:
        if t == "double":
            if isinstance(value, bool):
                raise ValueError
            x = float(value)
            if not math.isfinite(x):
                raise ValueError
            return x
        if t in ("int", "integer", "unsignedInt", "unsignedShort"):
            if isinstance(value, bool):
                raise ValueError
            if isinstance(value, str):
                x = float(value.strip())
            else:
                x = float(value)
            if not x.is_integer():
                raise ValueError
            i = int(x)
            if t == "unsignedInt" and not 0 <= i <= 2**32 - 1:
                raise ValueError
            if t == "unsignedShort" and not 0 <= i <= 2**16 - 1:
                raise ValueError
            return i
        if t == "boolean":
            if isinstance(value, bool):
                return value
            s = str(value).strip().lower()
            if s in _TRUE:
                return True
            if s in _FALSE:
                return False
            raise ValueError
        if t in ("string", "dateTime"):
            return value if isinstance(value, str) else _format(value)
    except (ValueError, TypeError, OverflowError):
        raise ValueError(f"{what}: {value!r} is not a valid {t}") from None
    raise ValueError(f"{what}: unsupported parameterType {t!r}")


def _format(value: Value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def _compare(rule: str, value: Value, bound: Value) -> bool:
    if rule == "equalTo":
        return value == bound
    if rule == "notEqualTo":
        return value != bound
    if isinstance(value, (str, bool)) or isinstance(bound, (str, bool)):
        raise ValueError(f"rule {rule!r} needs numbers")
    if rule == "greaterThan":
        return value > bound
    if rule == "lessThan":
        return value < bound
    if rule == "greaterOrEqual":
        return value >= bound
    if rule == "lessOrEqual":
        return value <= bound
    raise ValueError(f"unknown rule {rule!r}")


@dataclass
class Scope:
    """Parameter values visible at one place (a file, or a catalog entry)."""

    values: dict[str, Value]
    path: str | None = None
    parent: Scope | None = None

    def lookup(self, name: str) -> Value:
        scope: Scope | None = self
        while scope is not None:
            if name in scope.values:
                return scope.values[name]
            scope = scope.parent
        raise ExpressionError(f"parameter ${name} is not declared")

    def resolve(self, el: Any, attribute: str, *, required: bool = True) -> Value | None:
        """Attribute ``attribute`` of ``el`` with references and expressions
        evaluated; an error names the element, the attribute and the line."""
        raw = el.get(attribute)
        if raw is None:
            if required:
                raise error_at(el, f"missing attribute {attribute!r}", self.path)
            return None
        try:
            return evaluate(raw, self.lookup)
        except ExpressionError as err:
            raise error_at(el, f"{attribute}={raw!r}: {err}", self.path) from None

    def number(self, el: Any, attribute: str, default: float | None = None) -> float:
        v = self.resolve(el, attribute, required=default is None)
        if v is None:
            assert default is not None
            return default
        try:
            return float(convert(v, "double", attribute))
        except ValueError as err:
            raise error_at(el, str(err), self.path) from None

    def text(self, el: Any, attribute: str, default: str | None = None) -> str:
        v = self.resolve(el, attribute, required=default is None)
        if v is None:
            assert default is not None
            return default
        return str(convert(v, "string", attribute))

    def boolean(self, el: Any, attribute: str, default: bool | None = None) -> bool:
        v = self.resolve(el, attribute, required=default is None)
        if v is None:
            assert default is not None
            return default
        try:
            return bool(convert(v, "boolean", attribute))
        except ValueError as err:
            raise error_at(el, str(err), self.path) from None


def declare(
    block: Any,
    overrides: Mapping[str, Value],
    *,
    path: str | None,
    parent_lookup: Scope | None = None,
    overrides_scope: Scope | None = None,
    strict_overrides: bool = True,
) -> Scope:
    """Reads a ``ParameterDeclarations`` element (or None) into a new scope.

    ``overrides`` replace declared values (given as strings or values; a
    string that is ``$name``/``${...}`` is evaluated in ``overrides_scope``).
    With ``strict_overrides`` an override of an undeclared parameter is an
    error naming it.
    """
    scope = Scope(values={}, path=path, parent=parent_lookup)
    declared: list[str] = []
    decls = [] if block is None else [d for d in block if _tag(d) == "ParameterDeclaration"]
    for d in decls:
        name = d.get("name")
        ptype = d.get("parameterType")
        if not name or not ptype:
            raise error_at(d, "needs 'name' and 'parameterType'", path)
        if name in scope.values:
            raise error_at(d, f"parameter {name!r} declared twice", path)
        if name in overrides:
            raw = overrides[name]
            if isinstance(raw, str) and raw.strip().startswith("$") and overrides_scope is not None:
                try:
                    raw = evaluate(raw, overrides_scope.lookup)
                except ExpressionError as err:
                    raise error_at(d, f"value given for parameter {name!r}: {err}", path) from None
            value: Value = raw
        else:
            v = scope.resolve(d, "value")
            assert v is not None
            value = v
        try:
            value = convert(value, ptype, f"parameter {name!r}")
        except ValueError as err:
            raise error_at(d, str(err), path) from None
        _check_constraints(d, name, ptype, value, path)
        scope.values[name] = value
        declared.append(name)
    if strict_overrides:
        unknown = sorted(set(overrides) - set(declared))
        if unknown:
            where = block if block is not None else None
            msg = f"no parameter {unknown[0]!r} is declared (declared: {', '.join(declared) or 'none'})"
            if where is not None:
                raise error_at(where, msg, path)
            raise OpenScenarioError(msg, path=path)
    return scope


def _check_constraints(d: Any, name: str, ptype: str, value: Value, path: str | None) -> None:
    groups = [g for g in d if _tag(g) == "ConstraintGroup"]
    if not groups:
        return
    described: list[str] = []
    for g in groups:
        ok = True
        parts: list[str] = []
        for c in g:
            if _tag(c) != "ValueConstraint":
                continue
            rule = c.get("rule", "")
            raw = c.get("value", "")
            try:
                bound = convert(raw, ptype, f"constraint of {name!r}")
                hit = _compare(rule, value, bound)
            except ValueError as err:
                raise error_at(c, f"constraint of parameter {name!r}: {err}", path) from None
            parts.append(f"{rule} {raw}")
            ok = ok and hit
        described.append(" and ".join(parts))
        if ok:
            return
    raise error_at(
        d,
        f"parameter {name!r} = {_format(value)} violates its constraints ({' or '.join(described)})",
        path,
    )
