"""The steps of each cost's solution, in the order a derivation by hand reaches them, exact.

Every cost is ½ q̈ᵀ Q q̈ + fᵀ q̈ + c in the accelerations: Q = W, f = 0, c = 0 for a weight on
q̈; Q = MᵀW_τM, f = MᵀW_τh, c = ½ hᵀW_τh for a weight on τ = M q̈ + h (the expansion of
½ τᵀW_ττ). Its minimiser subject to J q̈ = b is reached through

    Q⁻¹,   J Q⁻¹ Jᵀ,   (J Q⁻¹ Jᵀ)⁻¹,   r = b + J Q⁻¹ f,   λ = (J Q⁻¹ Jᵀ)⁻¹ r,
    q̈ = Q⁻¹ (Jᵀ λ − f),   τ_i = Σ_j M_ij q̈_j + h_i,

and q̈ splits into the part the task drives and the part the load h drives,
q̈_h = −(Q⁻¹ − Q⁻¹ Jᵀ (J Q⁻¹ Jᵀ)⁻¹ J Q⁻¹) f, which moves no end effector (J q̈_h = 0).
These are the equations a student checks a hand calculation against; the solution itself comes
from `solutions` (one KKT solve), and tests check that the steps compose to it.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.polys.matrices import DomainMatrix

from .. import budget
from ..spec.assignment import Assignment
from . import fields
from .model import State
from .solutions import (TERM_BUDGET, Solution, _domain_matrix, _sympy, task_rhs, tidy,
                        tidy_product, too_large)

__all__ = ["Steps", "steps", "steps_all"]

# Seconds the steps of one cost may take: a safety net under the structural bounds below (the
# homework's take 0.05 s each); past it the cost is shown without its steps.
STEPS_SECONDS = 30.0
# The largest degree of the field of the state's numbers whose steps are worked out exactly:
# the shipped assignments have Q(√2) and Q(√2, √3); seven distinct roots (degree 128) took the
# whole time limit per cost.
MAX_DEGREE = 8


@dataclass(frozen=True)
class Steps:
    Q: sp.Matrix          # the cost's weight on q̈ (W, or MᵀW_τM)
    f: sp.Matrix          # its linear term (0, or MᵀW_τh)
    constant: sp.Expr     # its constant term (0, or ½ hᵀW_τh)
    Q_inv: sp.Matrix
    JQJ: sp.Matrix        # J Q⁻¹ Jᵀ
    JQJ_inv: sp.Matrix
    rhs: sp.Matrix        # b + J Q⁻¹ f
    qdd_load: sp.Matrix   # the part of q̈ the load h drives (0 for a weight on q̈)
    tau_terms: sp.Matrix  # M_ij q̈_j: row i holds the terms of τ_i before h_i


def steps(solution: Solution, state: State, b: sp.Matrix) -> Steps | None:
    """The steps of `solution` at `state`; None where they are not exact (a solution given as
    decimals: its steps would be decimals of other digits than the solution's)."""
    if any(x.has(sp.Float) for x in (*solution.qdd, *solution.tau, *solution.lam,
                                      *solution.W)):
        return None
    if any(too_large(x) for x in (*solution.qdd, *solution.lam)):
        return None  # steps longer than an answer too long to print: none worth reading
    torque = solution.cost.kind == "torque"
    if torque and state.J.rows == state.J.cols >= 3:
        # Not redundant in space (an elbow, a SCARA): q̈ = J⁻¹b whatever the cost, and the way
        # through (MᵀW_τM)⁻¹, 3×3 in the parameters over Q(√2, √3), took over five minutes
        # for the all-symbolic elbow. (A planar arm of two links keeps its steps: they are
        # cheap, and tests/test_steps.py checks them.)
        return None
    # The matrices apart from h: over the field of M, J, W and b alone they are cheap (h brings
    # g, and rational functions of it over a number field cost a gcd per operation). What
    # involves h follows from them and the solution: r = J Q⁻¹ Jᵀ λ, and q̈_h is q̈ less the
    # part the task drives, Q⁻¹ Jᵀ (J Q⁻¹ Jᵀ)⁻¹ b.
    if fields.field_of([*state.M, *state.J, *solution.W, *b]).degree > MAX_DEGREE:
        return None  # a primitive element of many radicals alone takes minutes
    matrices = _domain_matrix(state.M, state.J, solution.W, b)
    if matrices[0].domain == sp.EX:
        return None  # no field found for the state's numbers (nested roots): sums of radicals
        # as generic expressions grow without bound (a two-link arm at π/5: 23 GB)
    M, J, W, b_ = (_Fraction.of(x) for x in matrices)
    Q = M.T * W * M if torque else W
    Q_inv = Q.inv()
    JQ_inv = J * Q_inv
    JQJ = JQ_inv * J.T
    JQJ_inv = JQJ.inv()
    if max(x.size for x in (Q_inv, JQJ_inv)) > TERM_BUDGET:
        return None
    # the part of q̈ the task drives, Q⁻¹ Jᵀ (J Q⁻¹ Jᵀ)⁻¹ b: all of it but for a weight on τ
    qdd_task = (JQ_inv.T * JQJ_inv * b_).sympy() if torque else None
    Q, Q_inv, JQJ, JQJ_inv = (x.sympy() for x in (Q, Q_inv, JQJ, JQJ_inv))
    if torque:
        f = _products((M.T * W).sympy(), state.h)
        constant = tidy(sp.expand((state.h.T * solution.W * state.h)[0, 0] / 2))
        load = (solution.qdd - qdd_task).applyfunc(lambda e: tidy(sp.expand(e)))
    else:
        f, constant = sp.zeros(state.M.rows, 1), sp.Integer(0)
        load = sp.zeros(state.M.rows, 1)
    terms = sp.Matrix(state.M.rows, state.M.cols,
                      lambda i, j: tidy_product(state.M[i, j], solution.qdd[j]))
    return Steps(Q=Q, f=f, constant=constant, Q_inv=Q_inv, JQJ=JQJ, JQJ_inv=JQJ_inv,
                 rhs=_products(JQJ, solution.lam) if torque else _products(sp.eye(b.rows), b),
                 qdd_load=load, tau_terms=terms)


def steps_all(assignment: Assignment, state: State, solutions: dict[str, Solution]
              ) -> dict[str, Steps | None]:
    """The steps of every cost. A cost solved at the parameter values has its steps there."""
    b = task_rhs(state, assignment.pdd)
    out = {}
    for cid, s in solutions.items():
        if s.at_values:  # its steps at the parameter values too
            at = dict(assignment.values)
            fixed = State(*(getattr(state, k).xreplace(at) for k in State.__dataclass_fields__))
            args = (s, fixed, b.xreplace(at))
        else:
            args = (s, state, b)
        # past the time limit, the report shows the solution without its steps
        out[cid] = budget.attempt(STEPS_SECONDS, steps, *args, default=None)
    return out


class _Fraction:
    """A matrix over a field of rational functions of the parameters, kept as P / d with P over
    their polynomial ring: Gauss–Jordan or products over the field pay a polynomial gcd per
    operation, these pay one division per entry at the end (a two-link arm with l1, l2, m1,
    m2: 80 s to a fraction of a second). Over a number field, P is the matrix itself."""

    def __init__(self, P: DomainMatrix, d, K):
        self.P, self.d, self.K = P, d, K

    @classmethod
    def of(cls, A: DomainMatrix) -> "_Fraction":
        K = A.domain
        if not getattr(K, "is_FractionField", False):
            return cls(A, K.one, K)
        den, P = A.clear_denoms(convert=True)
        return cls(P, K.convert_from(den.element, P.domain), K)

    def __mul__(self, other: "_Fraction") -> "_Fraction":
        return _Fraction(self.P * other.P, self.d * other.d, self.K)

    @property
    def T(self) -> "_Fraction":
        return _Fraction(self.P.transpose(), self.d, self.K)

    def inv(self) -> "_Fraction":
        if self.P.domain == self.K:
            return _Fraction(self.P.inv() * self.d, self.K.one, self.K)
        adjugate, det = self.P.inv_den()  # (P/d)⁻¹ = d adj(P) / det(P)
        return _Fraction(adjugate, self.K.convert_from(det, self.P.domain) / self.d, self.K)

    @property
    def size(self) -> int:
        """Polynomial terms of the entries."""
        if self.P.domain == self.K:
            return 0
        return sum(len(x) for x in self.P.to_list_flat())

    def sympy(self) -> sp.Matrix:
        R, K = self.P.domain, self.K
        if R == K:
            return _sympy(self.P * self.d if self.d != K.one else self.P)
        divided: dict = {}  # each distinct entry over d once (a gcd each): Q⁻¹ is symmetric

        def over_d(x):
            if x not in divided:
                divided[x] = K.convert_from(x, R) / self.d
            return divided[x]
        entries = [[over_d(x) for x in row] for row in self.P.to_list()]
        return _sympy(DomainMatrix(entries, self.P.shape, K))


def _products(A: sp.Matrix, x: sp.Matrix) -> sp.Matrix:
    """A x, each entry expanded and tidied."""
    return sp.Matrix([tidy(sp.expand(sum(A[i, j] * x[j] for j in range(A.cols))))
                      for i in range(A.rows)])
