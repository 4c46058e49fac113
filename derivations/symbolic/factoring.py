"""sympy's `factor` of a rational function, without its multivariate factoring where Gauss's
lemma already says a polynomial is irreducible.

sympy factors a polynomial in several variables by Wang's algorithm, which first finds a prime
past the polynomial's Mignotte bound: for the solutions of a URDF's arm, whose coefficients have
hundreds of digits, that prime search alone takes seconds per entry (a bilinear a√2g + b√2 +
cg + d: 6 s). But a primitive polynomial A x + B of degree one in some variable x, with
gcd(A, B) = 1, is irreducible: a factor free of x divides A and B. Where every polynomial of
the expression is such (after its integer content), its factors are known and the result is
sympy's own (tests compare the two); anything else goes to `sympy.factor`.

>>> from sympy.abc import x, y
>>> factor((2*x*y + 4*x + 6*y)/(3*y + 1))
2*(x*y + 2*x + 3*y)/(3*y + 1)
"""
from __future__ import annotations

import sympy as sp
from sympy.core.mul import _keep_coeff


def factor(e: sp.Expr) -> sp.Expr:
    """sympy.factor(e)."""
    e = sp.sympify(e)
    coeff, parts = sp.S.One, []
    for arg in sp.Mul.make_args(sp.together(e)):
        base, k = arg.as_base_exp()
        if arg.is_Number or (base.is_Number and k.is_Number):
            coeff *= arg
            continue
        prime = _irreducible(base) if k.is_Integer else None
        if prime is None:
            return sp.factor(e)
        content, p = prime
        coeff *= content**k
        parts.append(p**k)
    return _keep_coeff(coeff, sp.Mul(*parts))


def _irreducible(base: sp.Expr):
    """(c, p) with base = c·p, c a rational number and p an irreducible polynomial over the
    integers of positive leading coefficient (as sympy's factor_list gives them), if p is of
    degree one in a generator and primitive in it; else None."""
    if not base.is_Add:
        return None
    try:
        P = sp.Poly(base)
    except sp.PolynomialError:
        return None
    if P.domain not in (sp.ZZ, sp.QQ) or not P.gens or not all(g.is_Symbol for g in P.gens):
        return None
    denominator, P = P.clear_denoms(convert=True)
    content, P = P.primitive()
    if P.LC() < 0:
        content, P = -content, -P
    for x in P.gens:
        if P.degree(x) != 1:
            continue
        A, B = (sp.Poly(c, *P.gens) for c in _coefficients(P, x))
        if B.is_zero:
            if A.is_ground:  # P = x
                return sp.Rational(content) / denominator, P.as_expr()
            continue
        if sp.gcd(A, B).is_ground:
            return sp.Rational(content) / denominator, P.as_expr()
    return None


def _coefficients(P: sp.Poly, x: sp.Symbol):
    """A and B with P = A x + B."""
    i = P.gens.index(x)
    A, B = {}, {}
    for monom, c in P.terms():
        rest = monom[:i] + (0,) + monom[i + 1:]
        (A if monom[i] else B)[rest] = c
    return (sp.Poly.from_dict(A or {(0,) * len(P.gens): 0}, *P.gens).as_expr(),
            sp.Poly.from_dict(B or {(0,) * len(P.gens): 0}, *P.gens).as_expr())
