"""Formulas of the method (equations between matrices) judged with random matrices of the shapes
and properties their context gives, in the submission's own definitions.

1. A formula that holds for every draw, the unknowns q̈ and λ included, is correct: an identity.
2. Otherwise, in a context with a Lagrangian (a formula defining a 1x1 symbol with λ in it), it
   is checked at that Lagrangian's stationary point, found numerically for each draw: this is how
   stationarity conditions, the multiplier and the solution are judged.
3. Otherwise it is wrong, diagnosed by the first repair that makes it hold (``diagnosis``); a
   formula whose shapes do not fit is wrong too, and a transpose that makes it fit and hold is
   named.
A formula that defines a 1x1 symbol is correct when it is a strictly convex quadratic in q̈ (an
objective) or such an objective plus λᵀ(p̈ − Jq̈) (a Lagrangian).
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..latex import LatexError, MatrixNode, ShapeError, matrix_symbol_spans, parse_matrix_formula
from ..spec.claims import FormulaClaim
from .case import Case
from .contexts import FormulaContext, is_definition, read_formula
from .diagnosis import diagnose_formula
from .numeric import DRAWS, close, constant, holds, quadratic, rng_for
from .record import Finding
from .wording import Items, Message

__all__ = ["judge_formula"]


def judge_formula(claim: FormulaClaim, case: Case) -> Finding:
    ctx = case.contexts.of(claim)
    rng = rng_for(claim.id)
    try:
        lhs = read_formula(claim.lhs, ctx)
        rhs = read_formula(claim.rhs, ctx)
    except ShapeError as exc:
        return _ill_shaped(claim, case, ctx, exc, rng)
    lhs, rhs = _zero_as(lhs, rhs), _zero_as(rhs, lhs)
    if lhs.shape != rhs.shape:
        a, b = (f"{x.shape[0]}x{x.shape[1]}" for x in (lhs, rhs))
        return Finding("wrong", None, Message("formula.sides_have_shapes", left=a, right=b),
                       Message("formula.cannot_be_equal"))
    if is_definition(lhs, rhs):
        return _defining(claim, case, ctx, lhs, rhs, rng)
    names = ctx.show(lhs.symbols() | rhs.symbols())
    how, at, envs = _verify(claim, case, ctx, lhs, rhs, rng)
    notes = _notes(ctx)
    if how == "identity":
        return Finding("correct", None, None,
                       Message("formula.identity", draws=DRAWS, names=names, notes=notes))
    if how == "optimum":
        return Finding("correct", None, None,
                       Message("formula.at_optimum", at=at, draws=DRAWS, names=names,
                               notes=notes))
    diagnosis, repaired = diagnose_formula(claim.lhs, claim.rhs, lhs, rhs, envs)
    where = at if at is not None else Message("formula.for_random", names=names)
    return Finding("wrong", repaired, diagnosis,
                   Message("formula.does_not_hold", where=where, diagnosis=diagnosis,
                           notes=notes))


def _zero_as(node: MatrixNode, other: MatrixNode) -> MatrixNode:
    """A bare 0 side of an equation, as a zero matrix of the other side's shape."""
    if node.op == "num" and node.value == 0 and other.shape != (1, 1):
        return MatrixNode("num", (), other.shape, sp.Integer(0), text="0", span=node.span)
    return node


def _verify(claim: FormulaClaim, case: Case, ctx: FormulaContext, lhs: MatrixNode,
            rhs: MatrixNode, rng):
    """("identity" | "optimum" | None, where the optimum was found (a message, or none), the
    draws last tried)."""
    contexts = case.contexts
    envs = [contexts.complete(contexts.draw(ctx, rng, claim), ctx, claim, [lhs, rhs])
            for _ in range(DRAWS)]
    if holds(lhs, rhs, envs):
        return "identity", None, envs
    lagrangian = ctx.lagrangian(claim) if "lambda" in ctx.shapes else None
    if lagrangian is not None:
        node, name = lagrangian.node, lagrangian.name
        at = Message("formula.at_stationary_point", lagrangian=lagrangian.claim.lhs,
                     id=lagrangian.claim.id)
    elif ctx.method_lagrangian is not None:  # the submission defines none: the method's
        node, name = ctx.method_lagrangian, None
        at = Message("formula.at_method_stationary_point")
    else:
        return None, None, envs
    optimum = [_stationary(env, node, ctx) for env in envs]
    if any(e is None for e in optimum):
        return None, None, envs
    envs = [contexts.complete({k: v for k, v in e.items() if k != name}, ctx, claim,
                              [lhs, rhs])
            for e in optimum]
    return ("optimum" if holds(lhs, rhs, envs) else None), at, envs


def _ill_shaped(claim: FormulaClaim, case: Case, ctx: FormulaContext, error: ShapeError, rng
                ) -> Finding:
    """A formula whose shapes do not fit: look for the transpose that repairs it."""
    for side in ("lhs", "rhs"):
        text = getattr(claim, side)
        for name, a, b in matrix_symbol_spans(text):
            shape = ctx.shapes.get(name)
            if shape is None or shape[0] == shape[1]:
                continue
            texts = {"lhs": claim.lhs, "rhs": claim.rhs}
            texts[side] = text[:b] + "^{\\top}" + text[b:]
            try:
                lhs = parse_matrix_formula(texts["lhs"], ctx.shapes)
                rhs = parse_matrix_formula(texts["rhs"], ctx.shapes)
            except LatexError:
                continue
            lhs, rhs = _zero_as(lhs, rhs), _zero_as(rhs, lhs)
            if lhs.shape != rhs.shape:
                continue
            how, at, _ = _verify(claim, case, ctx, lhs, rhs, rng)
            if how is not None:
                written, fixed = text[a:b], f"{text[a:b]}^{{\\top}}"
                return Finding("wrong", f"{texts['lhs']} = {texts['rhs']}",
                               Message("repair.missing_transpose", written=written, right=fixed),
                               Message("formula.transpose_repairs", error=error.message,
                                       repaired=fixed,
                                       holds=at if at is not None
                                       else Message("formula.identically")))
    return Finding("wrong", None, Message("formula.shapes_do_not_fit", error=error.message),
                   Message("formula.cannot_evaluate"))


def _notes(ctx: FormulaContext) -> Message | str:
    """What the draws did not draw at random, to close a reason (nothing if all was drawn)."""
    notes: list[Message] = []
    if ctx.kinematic:
        notes.append(Message("formula.kinematic"))
    if ctx.torque_law:
        notes.append(Message("formula.torque_law"))
    if ctx.givens:
        equations = tuple(Message("formula.equation", equation=text) for _, _, text in ctx.givens)
        notes.append(Message("formula.given", equations=Items(equations, "items")))
    return Message("formula.notes", notes=Items(tuple(notes))) if notes else ""


def _stationary(env: dict, node: MatrixNode, ctx: FormulaContext) -> dict | None:
    """`env` with q̈ and λ at the stationary point of the Lagrangian `node`, or None."""
    n, m = ctx.shapes.get("qddot", (0, 1))[0], ctx.shapes["lambda"][0]
    if not n:
        return None

    def value(z: np.ndarray) -> float:
        e = dict(env, qddot=z[:n].reshape(-1, 1), **{"lambda": z[n:].reshape(-1, 1)})
        return float(node.evaluate(e)[0, 0])

    f0, grad, hess = quadratic(value, n + m)
    probe = rng_for("probe").standard_normal(n + m)
    if not np.isclose(value(probe), f0 + grad @ probe + probe @ hess @ probe / 2,
                      rtol=1e-7, atol=1e-9):
        return None  # not quadratic in (q̈, λ): no stationary point by one linear solve
    try:
        z = np.linalg.solve(hess, -grad)
    except np.linalg.LinAlgError:
        return None
    return dict(env, qddot=z[:n].reshape(-1, 1), **{"lambda": z[n:].reshape(-1, 1)})


def _defining(claim: FormulaClaim, case: Case, ctx: FormulaContext, lhs: MatrixNode,
              rhs: MatrixNode, rng) -> Finding:
    """A formula that names an expression: the objective G(q̈) or a Lagrangian."""
    if "qddot" not in ctx.shapes:
        return Finding("correct", None, None, Message("formula.defines", name=lhs.text))
    n = ctx.shapes["qddot"][0]
    ratios = []
    for _ in range(DRAWS):
        env = case.contexts.draw(ctx, rng, claim)
        if "lambda" in rhs.symbols():
            m = ctx.shapes["lambda"][0]
            lam0 = np.zeros((m, 1))

            def in_lambda(z, env=env):
                return float(rhs.evaluate(dict(env, **{"lambda": z.reshape(-1, 1)}))[0, 0])
            _, grad, hess = quadratic(in_lambda, m)
            if np.abs(hess).max() > 1e-8 * max(1.0, np.abs(grad).max()):
                return Finding("wrong", None, Message("formula.not_linear_in_lambda"),
                               Message("formula.lagrangian_adds"))
            if {"J", "pddot"} <= set(ctx.shapes):
                c = env["pddot"] - env["J"] @ env["qddot"]
                if not (close(grad.reshape(-1, 1), c) or close(grad.reshape(-1, 1), -c)):
                    return Finding("wrong", None, Message("formula.not_the_multiplier_term"),
                                   Message("formula.the_constraint"))
            objective = lambda z, env=env: float(rhs.evaluate(  # noqa: E731
                dict(env, qddot=z.reshape(-1, 1), **{"lambda": lam0}))[0, 0])
        else:
            objective = lambda z, env=env: float(rhs.evaluate(  # noqa: E731
                dict(env, qddot=z.reshape(-1, 1)))[0, 0])
        _, _, hess = quadratic(objective, n)
        probe = rng.standard_normal(n)
        f0, g0, _ = quadratic(objective, n)
        if not np.isclose(objective(probe), f0 + g0 @ probe + probe @ hess @ probe / 2,
                          rtol=1e-7, atol=1e-9):
            return Finding("wrong", None, Message("formula.not_quadratic"),
                           Message("formula.needs_quadratic"))
        if np.linalg.eigvalsh((hess + hess.T) / 2).min() <= 1e-9:
            return Finding("wrong", None, Message("formula.not_strictly_convex"),
                           Message("formula.hessian_not_positive"))
        if "W" in env and env["W"].shape == hess.shape:
            ratios.append(constant(list((hess / env["W"]).ravel())))
    factor = constant([x for x in ratios if x is not None]) if ratios and None not in ratios \
        else None
    what = (Message("formula.a_lagrangian") if "lambda" in rhs.symbols() else
            Message("formula.an_objective"))
    hessian: Message | str = ""
    if factor is not None and abs(factor - 2) < 1e-9:
        hessian = Message("formula.hessian_2w")
    elif factor is not None and abs(factor - 1) < 1e-9:
        hessian = Message("formula.hessian_w")
    return Finding("correct", None, None, Message("formula.defines_as", name=lhs.text, what=what,
                                                  hessian=hessian, draws=DRAWS))
