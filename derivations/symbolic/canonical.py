"""A polynomial's sympy expression, made in the canonical form sympy's Add and Mul give it,
without their general flattening.

`PolyElement.as_expr` builds each term as Mul(c, x**a, y**b, …) and the sum as Add(*terms):
each Mul sorts its factors by Basic.compare, and the Add collects like terms and sorts them.
For distinct monomials in distinct atoms (cos q_i, sin q_i, q̇_i, symbols: no numbers, which
multiply out) there is nothing to collect, and a factor's place among the factors is the same
in every term: `Terms` sorts the factors it has met once, and builds the Muls and the Add
from their sorted arguments. A seven-joint arm's 50,000 terms: two thirds of its model's
time. Tests compare the result with as_expr's, srepr and all.

>>> import sympy as sp
>>> x, y = sp.symbols("x y")
>>> R, X, Y = sp.ring("X Y", sp.QQ)
>>> Terms([sp.cos(x), y]).expr(3 * X**2 * Y - Y / 2 + 1) == (3 * X**2 * Y - Y / 2 + 1).as_expr(
...     sp.cos(x), y)
True
"""
from __future__ import annotations

from functools import cmp_to_key

import sympy as sp
from sympy.core.basic import Basic

_key = cmp_to_key(Basic.compare)  # how Mul.flatten and Add.flatten order their arguments


class Terms:
    """The sympy expressions of a ring's elements, whose generators stand for `atoms`."""

    def __init__(self, atoms):
        self.atoms = list(atoms)
        self._powers: dict = {}   # (generator, exponent) -> atom**exponent
        self._rank: dict = {}     # a power -> its place among the powers met
        self._sorted: list = []

    def _power(self, k: int, e: int):
        key = (k, e)
        power = self._powers.get(key)
        if power is None:
            power = self._powers[key] = self.atoms[k] ** e
            self._sorted.append(power)
            self._sorted.sort(key=_key)
            self._rank = {p: i for i, p in enumerate(self._sorted)}
        return power

    def term(self, monom, coeff: sp.Rational):
        powers = [self._power(k, e) for k, e in enumerate(monom) if e]
        if not powers:
            return coeff
        powers.sort(key=self._rank.__getitem__)
        if coeff is sp.S.One:
            return powers[0] if len(powers) == 1 else sp.Mul._from_args(powers, True)
        return sp.Mul._from_args([coeff, *powers], True)

    def expr(self, p) -> sp.Expr:
        """p as sympy's Add(*[Mul(c, *powers)]) makes it."""
        to_sympy = p.ring.domain.to_sympy
        terms = [self.term(m, to_sympy(c)) for m, c in p.iterterms()]
        if not terms:
            return sp.S.Zero
        if len(terms) == 1:
            return terms[0]
        numbers = [t for t in terms if t.is_Number]
        rest = sorted((t for t in terms if not t.is_Number), key=_key)
        return sp.Add._from_args([*numbers, *rest], True)
