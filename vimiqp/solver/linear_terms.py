"""The linear terms of a Pyomo expression, as ``pyomo.repn.generate_standard_repn`` finds
them, in about half its time for the expression types the contact model writes.

The compiled HiGHS session (``vimiqp.solver.compiled``) reads each constraint's linear
representation once; on the corridor's plan that took 12 of the 17 s of its compile
(profiled, docs/performance.md "Faster contact calls"). The contact model's
bodies are sums, linear expressions, monomials, negations, products and quotients by
constants, and named expressions: ``linear_terms`` walks those by the arithmetic of
pyomo's collectors (``_collect_sum``, ``_collect_linear``, ``_collect_term``, ...),
operation for operation, so that the terms come in the same order with bit-identical
coefficients and constant; their order is the order the compiled session numbers its
columns in, and HiGHS's runs depend on both. An expression with any other node (a
power, a function, a product of two variables) returns None, and the caller uses
``generate_standard_repn``. ``tests/core/test_linear_terms.py`` holds the two equal
on every row of several models, with variables fixed and not.
"""

from __future__ import annotations

from typing import Any

from pyomo.common.numeric_types import native_numeric_types
from pyomo.core.base.expression import ExpressionData, ScalarExpression
from pyomo.core.base.var import ScalarVar, VarData
from pyomo.core.expr import numeric_expr as ne
from pyomo.core.expr.numvalue import value


class _Nonlinear(Exception):
    """A node this walker does not follow: the caller falls back to pyomo's repn."""


# (constant, {id(var): coefficient}, {id(var): var}); the dicts in first-seen order
Terms = tuple[float, dict[int, float], dict[int, Any]]


def linear_terms(expr: Any) -> tuple[list[Any], list[float], float] | None:
    """(variables, coefficients, constant) of ``expr`` with fixed variables at their
    values and zero coefficients dropped, exactly as ``generate_standard_repn(expr,
    quadratic=False)`` gives them; None for an expression it does not cover."""
    cls = expr.__class__
    try:
        if cls in native_numeric_types or not expr.is_potentially_variable():
            return [], [], value(expr)
        if cls is VarData or cls is ScalarVar:
            return ([], [], value(expr)) if expr.fixed else ([expr], [1], 0)
        if cls is ne.LinearExpression:
            constant, coefs, owners = _top_linear(expr)
        elif cls is ne.SumExpression:
            constant, coefs, owners = _sum(expr, 1)
        else:
            constant, coefs, owners = _collect(expr, 1)
    except _Nonlinear:
        return None
    kept = [k for k, c in coefs.items() if c]
    return [owners[k] for k in kept], [coefs[k] for k in kept], constant


def _top_linear(expr: Any) -> Terms:
    """generate_standard_repn's own loop for a LinearExpression at the top."""
    constant: Any = 0
    coefs: dict[int, Any] = {}
    owners: dict[int, Any] = {}
    for arg in expr.args:
        if arg.__class__ is ne.MonomialTermExpression:
            c, v = arg.args
            if c.__class__ not in native_numeric_types:
                c = value(c)
            if v.fixed:
                constant += c * v.value
                continue
            _add_term(coefs, owners, v, c)
        elif arg.__class__ in native_numeric_types:
            constant += arg
        elif arg.is_variable_type():
            if arg.fixed:
                constant += arg.value
                continue
            _add_term(coefs, owners, arg, 1)
        else:
            constant += value(arg)
    return constant, coefs, owners


def _add_term(coefs: dict[int, Any], owners: dict[int, Any], var: Any, coef: Any) -> None:
    """coef more of ``var``: a variable seen first comes last (pyomo's order)."""
    key = id(var)
    if key in coefs:
        coefs[key] += coef
    else:
        coefs[key] = coef
        owners[key] = var


def _collect(expr: Any, multiplier: Any) -> Terms:
    """pyomo's ``_collect_standard_repn`` for the covered node types."""
    cls = expr.__class__
    if cls is ne.SumExpression:
        return _sum(expr, multiplier)
    if cls is ne.LinearExpression:
        return _linear(expr, multiplier)
    if cls is ne.MonomialTermExpression or cls is ne.ProductExpression:
        return _product(expr, multiplier)
    if cls is ne.NegationExpression:
        return _collect(expr.args[0], -1 * multiplier)
    if cls is ne.DivisionExpression:
        return _division(expr, multiplier)
    if cls is VarData or cls is ScalarVar:
        if expr.fixed:
            return 0 + multiplier * value(expr), {}, {}
        return 0, {id(expr): multiplier}, {id(expr): expr}
    if cls is ExpressionData or cls is ScalarExpression:
        inner = expr.args[0]
        if inner.__class__ in native_numeric_types:
            return multiplier * inner, {}, {}
        if not inner.is_potentially_variable():
            return multiplier * value(inner), {}, {}
        return _collect(expr.expr, multiplier)
    if cls in native_numeric_types or not expr.is_potentially_variable():
        return multiplier * value(expr), {}, {}
    raise _Nonlinear


def _sum(expr: Any, multiplier: Any) -> Terms:
    """pyomo's ``_collect_sum``: zero coefficients are dropped at the end of the sum."""
    constant: Any = 0
    coefs: dict[int, Any] = {}
    owners: dict[int, Any] = {}
    for arg in expr.args:
        cls = arg.__class__
        if cls is ne.MonomialTermExpression:
            lhs, v = arg.args
            if lhs.__class__ not in native_numeric_types:
                lhs = value(lhs)
            if not lhs:
                continue
            if v.fixed:
                constant += multiplier * lhs * value(v)
                continue
            _add_term(coefs, owners, v, multiplier * lhs)
        elif cls in native_numeric_types:
            constant += multiplier * arg
        elif arg.is_variable_type():
            if arg.fixed:
                constant += multiplier * arg.value
                continue
            _add_term(coefs, owners, arg, multiplier)
        elif not arg.is_potentially_variable():
            constant += multiplier * value(arg)
        else:
            inner, inner_coefs, inner_owners = _collect(arg, multiplier)
            constant += inner
            for key, c in inner_coefs.items():
                coefs[key] = coefs.get(key, 0) + c
            owners.update(inner_owners)
    for key in [k for k, c in coefs.items() if not c]:
        coefs.pop(key)
    return constant, coefs, owners


def _linear(expr: Any, multiplier: Any) -> Terms:
    """pyomo's ``_collect_linear`` (a LinearExpression inside another expression)."""
    constant: Any = multiplier * value(expr.constant)
    coefs: dict[int, Any] = {}
    owners: dict[int, Any] = {}
    for c, v in zip(expr.linear_coefs, expr.linear_vars, strict=True):
        if v.fixed:
            constant += multiplier * value(c) * value(v)
            continue
        _add_term(coefs, owners, v, multiplier * value(c))
    kept = {k: c for k, c in coefs.items() if not (c.__class__ in native_numeric_types
                                                      and not c)}
    return constant, kept, owners


def _product(expr: Any, multiplier: Any) -> Terms:
    """pyomo's ``_collect_term`` and ``_collect_prod`` with one constant factor."""
    left, right = expr.args
    if left.__class__ in native_numeric_types:
        return (0, {}, {}) if left == 0 else _collect(right, multiplier * left)
    if expr.__class__ is ne.ProductExpression and right.__class__ in native_numeric_types:
        return (0, {}, {}) if right == 0 else _collect(left, multiplier * right)
    if not left.is_potentially_variable():
        factor = value(left)
        return (0, {}, {}) if factor == 0 else _collect(right, multiplier * factor)
    if expr.__class__ is ne.ProductExpression and not right.is_potentially_variable():
        factor = value(right)
        return (0, {}, {}) if factor == 0 else _collect(left, multiplier * factor)
    raise _Nonlinear


def _division(expr: Any, multiplier: Any) -> Terms:
    """pyomo's ``_collect_division`` by a constant denominator."""
    numerator, denominator = expr.args
    if denominator.__class__ not in native_numeric_types and \
            denominator.is_potentially_variable():
        raise _Nonlinear
    denom = 1.0 * value(denominator)
    if denom == 0:
        raise ZeroDivisionError
    if numerator.__class__ in native_numeric_types or \
            not numerator.is_potentially_variable():
        return multiplier * value(numerator) / denom, {}, {}
    return _collect(numerator, multiplier / denom)
