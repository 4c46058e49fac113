"""The LaTeX and srepr printers of `notation`: sympy's, with the sign of a product read off
its rational coefficient.

sympy's LatexPrinter asks each term of a sum `could_extract_minus_sign()`, and both printers
order a product's factors by `as_ordered_factors()`; each asks the coefficient
`is_extended_negative`, and for a number just made (the coefficients of a multiplied-out model
are all distinct) sympy's assumptions deduce every fact about it first: 0.2 ms a term, three or
four times a term. A seven-joint arm's C has 47,000 terms: most of printing it.
`LatexPrinter._print_Add` and `_print_Mul` and `ReprPrinter._print_Mul` below are sympy's
(1.14, `sympy.printing.latex` and `.repr`, BSD licence), with that question answered by
`minus` and `ordered_factors` instead, the same answers (tests compare the printed LaTeX and
srepr with sympy's printers').
"""
from __future__ import annotations

from sympy import Mul, Number, Pow, S
from sympy.printing.latex import LatexPrinter, _between_two_numbers_p
from sympy.printing.repr import ReprPrinter
from sympy.simplify import fraction
from sympy.utilities.iterables import sift

from .symbolic import decimals


def minus(expr) -> bool:
    """expr.could_extract_minus_sign(): for a product c·x·… with c rational (and no zoo to
    make it its own negation), c < 0.

    >>> from sympy.abc import x
    >>> minus(-3 * x / 2), minus(3 * x), minus(x - 1)
    (True, False, False)
    """
    if expr.is_Mul:
        c = expr.args[0]
        if c.is_Rational and expr.args[1] is not S.ComplexInfinity:
            return c.p < 0
    return expr.could_extract_minus_sign()


def ordered_factors(expr) -> list:
    """expr.as_ordered_factors(): for a commutative product of a rational coefficient, its
    factors with −1 split off a negative coefficient, sorted by sort_key.

    >>> from sympy.abc import x, y
    >>> ordered_factors(-3 * y * x / 2)
    [-1, 3/2, x, y]
    """
    if expr.is_Mul and expr.is_commutative and expr.args[0].is_Rational:
        c = list(expr.args)
        if c[0].p < 0 and c[0] is not S.NegativeOne:
            c[:1] = [S.NegativeOne, -c[0]]
        c.sort(key=lambda e: e.sort_key())
        return c
    return expr.as_ordered_factors()


class Repr(ReprPrinter):
    def _print_Mul(self, expr, order=None):
        if self.order not in ('old', 'none'):
            args = ordered_factors(expr)
        else:
            # use make_args in case expr was something like -x -> x
            args = Mul.make_args(expr)

        args = map(self._print, args)
        clsname = type(expr).__name__
        return clsname + "(%s)" % ", ".join(args)


class Printer(LatexPrinter):
    def _print_Float(self, expr):
        return decimals.latex(expr)

    def _print_Add(self, expr, order=None):
        terms = self._as_ordered_terms(expr, order=order)

        tex = ""
        for i, term in enumerate(terms):
            if i == 0:
                pass
            elif minus(term):
                tex += " - "
                term = -term
            else:
                tex += " + "
            term_tex = self._print(term)
            if self._needs_add_brackets(term):
                term_tex = r"\left(%s\right)" % term_tex
            tex += term_tex

        return tex

    def _print_Mul(self, expr):
        separator: str = self._settings['mul_symbol_latex']
        numbersep: str = self._settings['mul_symbol_latex_numbers']

        def convert(expr) -> str:
            if not expr.is_Mul:
                return str(self._print(expr))
            else:
                if self.order not in ('old', 'none'):
                    args = ordered_factors(expr)
                else:
                    args = list(expr.args)

                # If there are quantities or prefixes, append them at the back.
                units, nonunits = sift(args, lambda x: (
                    hasattr(x, "_scale_factor") or hasattr(x, "is_physical_constant")) or (
                    isinstance(x, Pow) and hasattr(x.base, "is_physical_constant")), binary=True)
                prefixes, units = sift(units, lambda x: hasattr(x, "_scale_factor"), binary=True)
                return convert_args(nonunits + prefixes + units)

        def convert_args(args) -> str:
            _tex = last_term_tex = ""

            for i, term in enumerate(args):
                term_tex = self._print(term)
                if not (hasattr(term, "_scale_factor") or hasattr(term, "is_physical_constant")):
                    if self._needs_mul_brackets(term, first=(i == 0),
                                                last=(i == len(args) - 1)):
                        term_tex = r"\left(%s\right)" % term_tex

                    if  _between_two_numbers_p[0].search(last_term_tex) and \
                        _between_two_numbers_p[1].match(term_tex):
                        # between two numbers
                        _tex += numbersep
                    elif _tex:
                        _tex += separator
                elif _tex:
                    _tex += separator

                _tex += term_tex
                last_term_tex = term_tex
            return _tex

        # Check for unevaluated Mul. In this case we need to make sure the
        # identities are visible, multiple Rational factors are not combined
        # etc so we display in a straight-forward form that fully preserves all
        # args and their order.
        # XXX: _print_Pow calls this routine with instances of Pow...
        if isinstance(expr, Mul):
            args = expr.args
            if args[0] is S.One or any(isinstance(arg, Number) for arg in args[1:]):
                return convert_args(args)

        include_parens = False
        if minus(expr):
            expr = -expr
            tex = "- "
            if expr.is_Add:
                tex += "("
                include_parens = True
        else:
            tex = ""

        numer, denom = fraction(expr, exact=True)

        if denom is S.One and Pow(1, -1, evaluate=False) not in expr.args:
            # use the original expression here, since fraction() may have
            # altered it when producing numer and denom
            tex += convert(expr)

        else:
            snumer = convert(numer)
            sdenom = convert(denom)
            ldenom = len(sdenom.split())
            ratio = self._settings['long_frac_ratio']
            if self._settings['fold_short_frac'] and ldenom <= 2 and \
                    "^" not in sdenom:
                # handle short fractions
                if self._needs_mul_brackets(numer, last=False):
                    tex += r"\left(%s\right) / %s" % (snumer, sdenom)
                else:
                    tex += r"%s / %s" % (snumer, sdenom)
            elif ratio is not None and \
                    len(snumer.split()) > ratio*ldenom:
                # handle long fractions
                if self._needs_mul_brackets(numer, last=True):
                    tex += r"\frac{1}{%s}%s\left(%s\right)" \
                        % (sdenom, separator, snumer)
                elif numer.is_Mul:
                    # split a long numerator
                    a = S.One
                    b = S.One
                    for x in numer.args:
                        if self._needs_mul_brackets(x, last=False) or \
                                len(convert(a*x).split()) > ratio*ldenom or \
                                (b.is_commutative is x.is_commutative is False):
                            b *= x
                        else:
                            a *= x
                    if self._needs_mul_brackets(b, last=True):
                        tex += r"\frac{%s}{%s}%s\left(%s\right)" \
                            % (convert(a), sdenom, separator, convert(b))
                    else:
                        tex += r"\frac{%s}{%s}%s%s" \
                            % (convert(a), sdenom, separator, convert(b))
                else:
                    tex += r"\frac{1}{%s}%s%s" % (sdenom, separator, snumer)
            else:
                tex += r"\frac{%s}{%s}" % (snumer, sdenom)

        if include_parens:
            tex += ")"
        return tex
