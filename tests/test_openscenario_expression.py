"""The OpenSCENARIO expression language and parameter resolution
(aes.openscenario.expression / parameters)."""

from __future__ import annotations

import math

import pytest
from lxml import etree

from aes.openscenario import ExpressionError, OpenScenarioError, evaluate, evaluate_expression
from aes.openscenario.parameters import declare


def ev(text: str, **params: object) -> object:
    return evaluate_expression(text, params)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1 + 2 * 3", 7),  # * before +
        ("(1 + 2) * 3", 9),
        ("10 - 4 - 3", 3),  # left associative
        ("2 * 3 ** 2", 18),  # ** before *
        ("2 ** 3 ** 2", 64.0),  # ** left associative: (2**3)**2
        ("-2 ** 2", 4.0),  # unary minus binds tighter than **
        ("- 3 * -2", 6),
        ("7 % 3", 1.0),
        ("-7 % 3", -1.0),  # remainder takes the dividend's sign
        ("7 / 2", 3.5),  # real division
        ("1.5e1 / 3", 5.0),
        (".5 + 1.", 1.5),
    ],
)
def test_arithmetic_precedence_and_associativity(text: str, expected: float) -> None:
    assert ev(text) == pytest.approx(expected, abs=0, rel=1e-15)


def test_boolean_operators_bind_below_arithmetic() -> None:
    assert ev("true and not false") is True
    assert ev("false or true and false") is False  # and before or
    assert ev("not true or true") is True  # not binds tightest
    assert ev("true or false and false") is True


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("round(2.5)", 3),
        ("round(-2.5)", -3),  # half away from zero, not Python's banker's rounding
        ("round(2.4)", 2),
        ("floor(-1.5)", -2),
        ("ceil(-1.5)", -1),
        ("sqrt(16)", 4.0),
        ("pow(2, 10)", 1024.0),
        ("max(3, -1) + min(3, -1)", 2),
        ("abs(-4.5)", 4.5),
        ("sign(-0.1) + sign(0) + sign(5)", 0),
        ("sin(pi / 2)", 1.0),
        ("cos(0) + tan(0)", 1.0),
        ("asin(1) - pi / 2", 0.0),
        ("acos(1)", 0.0),
        ("atan(1) * 4", math.pi),
    ],
)
def test_functions(text: str, expected: float) -> None:
    assert ev(text) == pytest.approx(expected, abs=1e-15)


def test_rounding_functions_return_integers() -> None:
    assert isinstance(ev("round(2.6)"), int)
    assert isinstance(ev("floor(2.6)"), int)


def test_parameter_references_in_expressions_and_values() -> None:
    p = {"Ego_speed_kph": 36.0, "w": 1.815, "IL": 75.0, "name": "NCAP_Adult"}
    assert evaluate("${$Ego_speed_kph/3.6}", p) == pytest.approx(10.0)
    assert evaluate("${$w*(($IL-50)/100)}", p) == pytest.approx(0.45375)
    assert evaluate("$name", p) == "NCAP_Adult"
    assert evaluate("plain text", p) == "plain text"
    assert evaluate(" ${ -$w } ", p) == pytest.approx(-1.815)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("1 +", "expected a value"),
        ("(1 + 2", "expected ')'"),
        ("1 + 2)", "unexpected ')'"),
        ("2 $x", "unexpected '$x'"),
        ("1 # 2", "unexpected character '#'"),
        ("foo(1)", "unknown name 'foo'"),
        ("x + 1", "unknown name 'x'"),
        ("$missing * 2", "$missing is not declared"),
        ("1 / 0", "division by zero"),
        ("sqrt(-1)", "sqrt of a negative"),
        ("max(1)", "max() takes 2 argument(s), got 1"),
        ("true + 1", "needs a number"),
        ("1 and true", "needs a boolean"),
        ("10 ** 400", "not finite"),
        ("1e308 * 10", "the result is not finite"),
        ("(-8) ** 0.5", "has no real value"),
        ("", "empty expression"),
    ],
)
def test_malformed_or_invalid_expressions_name_the_problem(text: str, needle: str) -> None:
    with pytest.raises(ExpressionError) as info:
        ev(text)
    assert needle in str(info.value)
    assert f"${{{text}}}" in str(info.value)  # the message quotes the expression


def test_unclosed_expression_value() -> None:
    with pytest.raises(ExpressionError, match="missing the closing"):
        evaluate("${1 + 2", {})


def _decls(xml: str) -> etree._Element:
    return etree.fromstring(f"<ParameterDeclarations>{xml}</ParameterDeclarations>")


def test_declarations_resolve_in_order_with_overrides_first() -> None:
    block = _decls(
        '<ParameterDeclaration name="v_kph" parameterType="double" value="30"/>'
        '<ParameterDeclaration name="_v" parameterType="double" value="${$v_kph/3.6}"/>'
        '<ParameterDeclaration name="n" parameterType="int" value="${round($_v)}"/>'
        '<ParameterDeclaration name="flag" parameterType="boolean" value="false"/>'
    )
    scope = declare(block, {"v_kph": "72", "flag": "true"}, path="x.xosc")
    assert scope.values == {"v_kph": 72.0, "_v": pytest.approx(20.0), "n": 20, "flag": True}
    default = declare(block, {}, path="x.xosc")
    assert default.values["_v"] == pytest.approx(30 / 3.6)


def test_a_reference_to_a_later_parameter_is_unresolved() -> None:
    block = _decls(
        '<ParameterDeclaration name="a" parameterType="double" value="${$b + 1}"/>'
        '<ParameterDeclaration name="b" parameterType="double" value="1"/>'
    )
    with pytest.raises(OpenScenarioError, match=r"x.xosc:1: <ParameterDeclaration>: value='\$\{\$b \+ 1\}'.*\$b is not declared"):
        declare(block, {}, path="x.xosc")


def test_type_conversion_errors_name_the_parameter() -> None:
    block = _decls('<ParameterDeclaration name="n" parameterType="int" value="1"/>')
    with pytest.raises(OpenScenarioError, match="parameter 'n': '2.5' is not a valid int"):
        declare(block, {"n": "2.5"}, path="x.xosc")


def test_an_override_of_an_undeclared_parameter_is_refused() -> None:
    block = _decls('<ParameterDeclaration name="n" parameterType="int" value="1"/>')
    with pytest.raises(OpenScenarioError, match="no parameter 'speed' is declared"):
        declare(block, {"speed": "3"}, path="x.xosc")


_CONSTRAINED = _decls(
    '<ParameterDeclaration name="ttc" parameterType="double" value="6">'
    '<ConstraintGroup><ValueConstraint rule="greaterThan" value="2.5"/>'
    '<ValueConstraint rule="lessOrEqual" value="10"/></ConstraintGroup>'
    "</ParameterDeclaration>"
    '<ParameterDeclaration name="light" parameterType="string" value="Sunny">'
    '<ConstraintGroup><ValueConstraint rule="equalTo" value="Sunny"/></ConstraintGroup>'
    '<ConstraintGroup><ValueConstraint rule="equalTo" value="Night"/></ConstraintGroup>'
    "</ParameterDeclaration>"
)


@pytest.mark.parametrize("ttc", ["2.6", "10", "6"])
def test_values_within_constraints_are_accepted(ttc: str) -> None:
    assert declare(_CONSTRAINED, {"ttc": ttc, "light": "Night"}, path="x.xosc").values["ttc"] == float(ttc)


@pytest.mark.parametrize(
    ("given", "needle"),
    [
        ({"ttc": "2.5"}, "parameter 'ttc' = 2.5 violates its constraints (greaterThan 2.5 and lessOrEqual 10)"),
        ({"ttc": "10.01"}, "parameter 'ttc' = 10.01 violates"),
        ({"light": "Dusk"}, "parameter 'light' = Dusk violates its constraints (equalTo Sunny or equalTo Night)"),
    ],
)
def test_constraint_violations_name_the_parameter_and_the_rule(given: dict[str, str], needle: str) -> None:
    with pytest.raises(OpenScenarioError) as info:
        declare(_CONSTRAINED, given, path="x.xosc")
    assert needle in str(info.value)
    assert info.value.line == 1
