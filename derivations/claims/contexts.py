"""The contexts of formulas and cost definitions: the shapes and assumptions of their symbols, the
definitions other formulas make, and random draws of them all (givens imposed, the arm's
kinematics and the equations of motion computed rather than drawn)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import sympy as sp

from ..latex import LatexError, MatrixNode, ShapeError, matrix_symbol_name, parse_matrix_formula
from ..spec.claims import Claim, FormulaClaim
from .numeric import random_matrix
from .record import Unparsed

if TYPE_CHECKING:
    from .case import Case

__all__ = ["FormulaContext", "Definition", "Contexts", "read_formula", "is_definition"]

# How the canonical names of the time derivatives are written, when the context does not say.
DISPLAY = {"pdot": "\\dot{p}", "pddot": "\\ddot{p}", "qdot": "\\dot{q}", "qddot": "\\ddot{q}"}


class Definition(NamedTuple):
    """A formula that names an expression: `name` = `node`."""
    claim: FormulaClaim
    name: str
    node: MatrixNode


@dataclass
class FormulaContext:
    key: str
    shapes: dict[str, tuple[int, int]]
    assume: dict[str, set[str]]
    givens: list[tuple[str, str, str]]  # (name, rhs latex, equation as written)
    kinematic: bool = False
    torque_law: tuple[str, str, str] | None = None   # (inertia, coriolis, gravity) names
    definitions: list[Definition] = field(default_factory=list)
    display: dict[str, str] = field(default_factory=dict)  # canonical name -> as written
    # the method's Lagrangian ½ q̈ᵀWq̈ + λᵀ(p̈ − Jq̈), where the context is the weighted
    # method's (METHOD_SHAPES) and the submission defines no Lagrangian of its own
    method_lagrangian: MatrixNode | None = None

    def show(self, names) -> str:
        return ", ".join(sorted(self.display.get(n, n) for n in names))

    def lagrangian(self, claim: Claim) -> Definition | None:
        """The definition with λ in it that stands last before `claim` (or the first after)."""
        candidates = [d for d in self.definitions if "lambda" in d.node.symbols()]
        before = [d for d in candidates if d.claim.index < claim.index]
        return before[-1] if before else (candidates[0] if candidates else None)

    def defined(self, name: str, claim: Claim) -> MatrixNode | None:
        before = [d for d in self.definitions if d.name == name and d.claim.index < claim.index]
        return before[-1].node if before else None


# The Lagrangian of the method the report and the answer key use: its λ is the multiplier the
# key's λ values are (so that a formula in λ is judged in the key's convention).
METHOD_LAGRANGIAN = r"\frac{1}{2} \ddot{q}^{\top} W \ddot{q} + \lambda^{\top} (\ddot{p} - J \ddot{q})"


def _is_weighted_method(shapes: dict) -> bool:
    """Whether a context has the symbols of the method on q̈ with a weight W (and none of the
    torque costs' H, M, G): W n×n, J m×n, q̈ n×1, p̈ and λ m×1."""
    n = shapes.get("qddot", (0, 0))[0]
    m = shapes.get("lambda", (0, 0))[0]
    return (n > 0 and m > 0 and shapes.get("qddot") == (n, 1) and shapes.get("W") == (n, n)
            and shapes.get("J") == (m, n) and shapes.get("pddot") == (m, 1)
            and shapes.get("lambda") == (m, 1) and not {"H", "M", "G", "tau"} & set(shapes))


def is_definition(lhs: MatrixNode, rhs: MatrixNode) -> bool:
    """A bare 1x1 symbol on the left that the right side does not use defines it."""
    return lhs.op == "sym" and lhs.shape == (1, 1) and lhs.name not in rhs.symbols()


def read_formula(text: str, ctx: FormulaContext) -> MatrixNode:
    """One side of a formula; unreadable is Unparsed, ill-shaped stays a ShapeError."""
    try:
        return parse_matrix_formula(text, ctx.shapes)
    except ShapeError:
        raise
    except LatexError as exc:
        raise Unparsed(exc.message) from None


class Contexts:
    """The contexts of one claims file, each built once: claims whose contexts are written alike
    share one, and with it the definitions made in it."""

    def __init__(self, case: Case):
        self.case = case
        self._built: dict[str, FormulaContext] = {}
        self._kinematics: tuple | None = None

    def of(self, claim) -> FormulaContext:
        """The context of a formula or cost definition claim."""
        spec = claim.context
        if spec.key in self._built:
            return self._built[spec.key]
        shapes = {s.name: s.shape for s in spec.symbols}
        assume = {s.name: set(s.assume) for s in spec.symbols}
        givens = []
        for text in spec.given:
            lhs, rhs = (s.strip() for s in text.split("="))
            try:
                name = matrix_symbol_name(lhs)
            except LatexError as exc:
                raise self.case.claims.error(claim, "context.given",
                                             f"cannot read {text!r}: {exc.message}",
                                             "equations symbol = expression") from None
            givens.append((name, rhs, text))
        n, m = self.case.n, self.case.derivation.model.p.rows  # joints, the tool point's rows
        display = dict(DISPLAY)
        display.update({s.name: s.written for s in spec.symbols})
        ctx = FormulaContext(spec.key, shapes, assume, givens, display=display)
        if "p" in shapes and "q" in shapes:
            if self.case.derivation.model.J.rows != m:
                raise Unparsed("the task has rows of the angular velocity besides the tool "
                               "point's: J is not ∂p/∂q")
            ctx.kinematic = True
            for name, shape in (("q", (n, 1)), ("qdot", (n, 1)), ("qddot", (n, 1)),
                                ("p", (m, 1)), ("pdot", (m, 1)), ("pddot", (m, 1)), ("J", (m, n))):
                if shapes.setdefault(name, shape) != shape:
                    raise Unparsed(f"the context's {name} is {shapes[name]}, but the assignment's "
                                   f"arm gives {shape}")
        if _is_weighted_method(shapes):
            ctx.method_lagrangian = parse_matrix_formula(METHOD_LAGRANGIAN, shapes)
        inertia = next((m for m in ("M", "H") if shapes.get(m) == (n, n)), None)
        gravity = next((m for m in ("g", "G") if shapes.get(m) == (n, 1)), None)
        if (shapes.get("tau") == (n, 1) and inertia and gravity and shapes.get("C") == (n, n)
                and shapes.get("qddot") == (n, 1) and shapes.get("qdot") == (n, 1)):
            ctx.torque_law = (inertia, "C", gravity)
        self._built[spec.key] = ctx
        return ctx

    def register(self, claim: FormulaClaim) -> None:
        """Note the formula in its context if it defines a symbol (and reads at all)."""
        try:
            ctx = self.of(claim)
            lhs = parse_matrix_formula(claim.lhs, ctx.shapes)
            rhs = parse_matrix_formula(claim.rhs, ctx.shapes)
        except (LatexError, Unparsed):
            return
        if is_definition(lhs, rhs):
            ctx.definitions.append(Definition(claim, lhs.name, rhs))

    def draw(self, ctx: FormulaContext, rng, claim: Claim) -> dict[str, np.ndarray]:
        """One random instance of the context: data, unknowns, givens and derived quantities."""
        env: dict[str, np.ndarray] = {}
        given = {name for name, _, _ in ctx.givens}
        defined = {d.name for d in ctx.definitions}
        derived = {"tau"} if ctx.torque_law else set()
        if ctx.kinematic:
            derived |= {"p", "J", "pdot", "pddot"}
        for name, shape in ctx.shapes.items():
            if name in given or name in defined or name in derived:
                continue
            env[name] = random_matrix(name, shape, ctx.assume.get(name, set()), rng)
        for name, rhs, text in ctx.givens:
            if rhs == "0":
                if name in ctx.shapes:
                    env[name] = np.zeros(ctx.shapes[name])
                continue
            if name not in ctx.shapes:
                continue
            try:
                node = parse_matrix_formula(rhs, ctx.shapes)
            except LatexError as exc:
                raise self.case.claims.error(claim, "context.given", f"cannot read {text!r}: "
                                             f"{exc.message}") from None
            if node.shape != ctx.shapes[name]:
                raise self.case.claims.error(claim, "context.given", f"{text!r} gives {name} the "
                                             f"shape {node.shape}, but the context says "
                                             f"{ctx.shapes[name]}")
            env[name] = node.evaluate(env)
        if ctx.kinematic:
            self.bind_kinematics(env, rng)
        if ctx.torque_law:
            M, C, g = ctx.torque_law
            env["tau"] = env[M] @ env["qddot"] + env[C] @ env["qdot"] + env[g]
        return env

    def complete(self, env: dict, ctx: FormulaContext, claim: Claim, nodes) -> dict:
        """`env` with the value of every defined name the nodes use (their definitions')."""
        for name in set().union(*(n.symbols() for n in nodes)) - set(env):
            node = ctx.defined(name, claim)
            if node is None:
                raise Unparsed(f"{name} is neither drawn nor defined before this claim")
            env[name] = node.evaluate(self.complete(env, ctx, claim, [node]))
        return env

    def bind_kinematics(self, env: dict, rng) -> None:
        """p, J of the assignment's arm at a random q, ṗ and p̈ along q(t) = q + q̇t + q̈t²/2."""
        case = self.case
        if self._kinematics is None:
            m = case.derivation.model
            t = sp.Symbol("t")
            b = sp.symbols(f"b1:{case.n + 1}")
            c = sp.symbols(f"c1:{case.n + 1}")
            path = {qi: qi + bi * t + ci * t**2 / 2 for qi, bi, ci in zip(m.q, b, c)}
            p_t = m.p.xreplace(path)
            pdot = p_t.diff(t).xreplace({t: 0})
            pddot = p_t.diff(t, 2).xreplace({t: 0})
            args = [*case.params, *m.q, *b, *c]
            self._kinematics = tuple(sp.lambdify(args, e, "numpy") for e in (m.p, m.J, pdot, pddot))
        values = [rng.uniform(0.5, 2.0) for _ in case.params]
        q = rng.uniform(-np.pi, np.pi, case.n)
        env["q"] = q.reshape(-1, 1)
        args = [*values, *q, *env["qdot"].ravel(), *env["qddot"].ravel()]
        p, J, pdot, pddot = (np.array(f(*args), dtype=float) for f in self._kinematics)
        m = case.derivation.model.p.rows
        env.update(p=p.reshape(m, 1), J=J.reshape(m, case.n), pdot=pdot.reshape(m, 1),
                   pddot=pddot.reshape(m, 1))
