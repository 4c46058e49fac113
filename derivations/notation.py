"""One way to print sympy objects as LaTeX, used by results.json and by the templates alike."""
from __future__ import annotations

import math
import re
from functools import lru_cache

_SUBSCRIPTED = re.compile(r"^(q|qd|qdd)(\d+)$")


def symbol_names(expr) -> dict:
    names = {}
    for s in getattr(expr, "free_symbols", ()):
        match = _SUBSCRIPTED.match(s.name)
        if match:
            base, i = match.groups()
            names[s] = {"q": "q_{%s}", "qd": r"\dot{q}_{%s}", "qdd": r"\ddot{q}_{%s}"}[base] % i
    return names


def latex(expr) -> str:
    """LaTeX of a sympy expression or matrix: pmatrix, products without dots, q̇ as \\dot{q},
    a decimal with exactly its certain digits (`derivations.symbolic.decimals`).

    Every subexpression is printed once per process: one printer keeps what it printed (the
    entries of M, C and g share most of their terms, and a matrix's entries are printed again
    alone), except for expressions holding decimals, which compare equal across precisions."""
    import sympy as sp  # here, so that rendering templates from results.json does not load it
    if isinstance(expr, (int, float)):
        expr = sp.sympify(expr)
    if expr.has(sp.Float):
        return _printer()(dict(SETTINGS, symbol_names=symbol_names(expr))).doprint(expr)
    return _shared().doprint(expr)


SETTINGS = dict(mat_str="pmatrix", mat_delim="", mul_symbol=None, fold_short_frac=False)
MEMO_LIMIT = 200_000  # printed subexpressions kept


class _Names(dict):
    """symbol_names for every expression at once: q3 → q_{3}, qd3 → \\dot{q}_{3}."""

    def __contains__(self, s) -> bool:
        return bool(getattr(s, "is_Symbol", False) and _SUBSCRIPTED.match(s.name))

    def __getitem__(self, s) -> str:
        base, i = _SUBSCRIPTED.match(s.name).groups()
        return {"q": "q_{%s}", "qd": r"\dot{q}_{%s}", "qdd": r"\ddot{q}_{%s}"}[base] % i

    def get(self, s, default=None):
        return self[s] if s in self else default


def srepr(expr) -> str:
    """sympy's srepr, every subexpression printed once per process (as `latex` does)."""
    import sympy as sp
    if expr.has(sp.Float):
        return sp.srepr(expr)
    return _shared_repr().doprint(expr)


def text(expr) -> str:
    """str(expr), every subexpression printed once per process (as `latex` does)."""
    return _shared_text().doprint(expr)


@lru_cache(maxsize=1)
def _shared_text():
    from sympy.printing.str import StrPrinter
    return _memoised(StrPrinter({"order": None}))  # what str() prints with


@lru_cache(maxsize=1)
def _shared_repr():
    from .printer import Repr
    return _memoised(Repr())


@lru_cache(maxsize=1)
def _shared():
    return _memoised(_printer()(dict(SETTINGS, symbol_names=_Names())))


_ORDERED: dict = {}  # (sum, order) -> its terms in printing order, for every printer


def _ordered_terms(printer):
    """printer._as_ordered_terms, each sum's terms ordered once for all the printers: sorting
    them (sympy's sort keys) is much of printing a long sum, and LaTeX and srepr print the
    same sums."""
    plain = printer._as_ordered_terms

    def ordered(expr, order=None):
        key = (expr, order or printer.order)
        try:
            return list(_ORDERED[key])
        except KeyError:
            pass
        except TypeError:
            return plain(expr, order=order)
        out = plain(expr, order=order)
        if len(_ORDERED) < MEMO_LIMIT:
            _ORDERED[key] = tuple(out)
        return out
    return ordered


def _memoised(printer):
    """`printer` keeping what it printed of each hashable subexpression (a printer's output
    depends on the expression and its settings alone; calls with keyword arguments, such as a
    power's base printed with its exponent, are not kept)."""
    memo: dict = {}
    plain = printer._print
    printer._as_ordered_terms = _ordered_terms(printer)

    def _print(expr, **kwargs):
        if kwargs:
            return plain(expr, **kwargs)
        key = (type(expr), expr)  # 1 == Integer(1), but srepr prints them apart
        try:
            return memo[key]
        except KeyError:
            pass
        except TypeError:  # unhashable: a mutable matrix
            return plain(expr)
        out = plain(expr)
        if len(memo) < MEMO_LIMIT:
            memo[key] = out
        return out
    printer._print = _print
    return printer


@lru_cache(maxsize=1)
def _printer():
    from .printer import Printer
    return Printer


def number(value: float | None, digits: int = 4) -> str:
    """A float for tables: `digits` significant digits, a true minus sign in math."""
    if value is None:
        return "—"
    if value == 0:
        return "0"
    return f"{value:.{digits}g}".replace("e+0", "e").replace("e-0", "e-")


# A residual's digits at round-off level differ from one machine's arithmetic to another's (one
# more fused multiply-add, another order of a sum: derivations.arithmetic), so a report shows an
# error under its display bound as the bound, `< 10⁻¹²`, and its digits only above it. The bound
# is fixed by the error's tolerance, never by the error: DISPLAY_MARGIN decades under it, far
# above round-off and still saying how well the check passed. results.json keeps the digits.
DISPLAY_MARGIN = 3


def power_of_ten(k: int) -> float:
    """10**k as the float nearest to it (10.0 ** -12 is one bit off on some C libraries)."""
    return float(f"1e{k}")


def display_bound(tolerance: float, margin: int = DISPLAY_MARGIN) -> float:
    """The power of ten `margin` decades under `tolerance` (itself a power of ten).

    >>> display_bound(1e-9), display_bound(1e-6, 0)
    (1e-12, 1e-06)
    """
    return power_of_ten(round(math.log10(tolerance)) - margin)


def power_of_ten_above(x: float) -> float:
    """The least power of ten ≥ x > 0.

    >>> power_of_ten_above(1e-6), power_of_ten_above(2e-7), power_of_ten_above(1.0000001e-6)
    (1e-06, 1e-06, 1e-05)
    """
    k = math.ceil(math.log10(x))
    if power_of_ten(k - 1) >= x:  # log10 rounded up past an exact power
        k -= 1
    elif power_of_ten(k) < x:
        k += 1
    return power_of_ten(k)


def bound(value: float, below: float, digits: int = 2) -> str:
    """An error as a report shows it: `$< 10^{k}$` if it is under `below` (= 10^k), else its
    `digits` significant digits.

    >>> bound(3.1e-16, 1e-12), bound(2.5e-9, 1e-12), bound(0.0, 1e-15)
    ('$< 10^{-12}$', '2.5e-9', '$< 10^{-15}$')
    """
    if value < below:
        return f"$< 10^{{{round(math.log10(below))}}}$"
    return number(value, digits)


DECIMAL_DIGITS = 6  # significant digits of an exact quantity the report shows as a decimal


def decimal_digits(entry: dict) -> int:
    """How many significant digits the report shows of a results.json entry it gives as a
    decimal: DECIMAL_DIGITS, or fewer where fewer are certain (its `digits`)."""
    return min(DECIMAL_DIGITS, entry.get("digits") or DECIMAL_DIGITS)


_SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def unit(text: str | None) -> str | None:
    """A unit as an assignment writes it, as a table prints it: powers raised, products dotted.

    >>> unit("m/s^2"), unit("kg*m^2"), unit("N*m"), unit("s^-1"), unit("kg")
    ('m/s²', 'kg·m²', 'N·m', 's⁻¹', 'kg')
    """
    if not text:
        return text
    raised = re.sub(r"\^\(?(-?\d+)\)?", lambda m: m.group(1).translate(_SUPERSCRIPTS), text)
    return re.sub(r"\s*\*\s*", "·", raised)


LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"


def cost_letters(ids) -> dict[str, str]:
    """Each cost's letter, H_A, H_B, …, in the assignment's order (the handout's, the
    submission's): built-in and custom costs alike.

    >>> cost_letters(["joint", "heavy_base"])
    {'joint': 'A', 'heavy_base': 'B'}
    """
    return {cid: LETTERS[i] if i < len(LETTERS) else str(i + 1) for i, cid in enumerate(ids)}
