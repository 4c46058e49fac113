"""What makes deriving and printing fast leaves every expression and every printed byte as
sympy's own functions make them: the remembered factoring (`symbolic.terms`), the factoring
that knows a polynomial of degree one irreducible (`symbolic.factoring`), the printers shared
by every quantity (`notation`), and the progress lines of the slow stages."""
import sympy as sp
from hypothesis import given, settings, strategies as st
from sympy.core.cache import clear_cache
from sympy.printing.latex import LatexPrinter

from derivations import notation
from derivations.compute import Options, compute
from derivations.spec.assignment import load
from derivations.symbolic import canonical, factoring, terms
from derivations.symbolic.derivation import derivation
from tests.conftest import HOMEWORK, ROOT



def _factored(monkeypatch, run):
    """Every (expression, flags) that `terms.factor_terms` is given while `run()` runs."""
    seen = []
    real = terms.factor_terms

    def recording(expr, **flags):
        seen.append((expr, flags))
        return real(expr, **flags)
    monkeypatch.setattr(terms, "factor_terms", recording)
    run()
    monkeypatch.setattr(terms, "factor_terms", real)
    return seen


def test_the_factoring_of_a_derivation_is_sympys(monkeypatch):
    """Everything factored while the homework is derived and its steps worked out (the
    model's sums, the state's entries, the solutions' and steps' display forms) comes out as
    sympy's factor_terms makes it, memo or not."""
    monkeypatch.setenv("DERIVATIONS_NO_CACHE", "1")  # the model derived, not read

    def run():
        clear_cache()
        derivation(load(HOMEWORK)).steps
    seen = _factored(monkeypatch, run)
    assert len(seen) > 50
    for expr, flags in seen:
        assert sp.srepr(terms.factor_terms(expr, **flags)) == \
            sp.srepr(sp.factor_terms(expr, **flags)), expr


x, y, z = sp.symbols("x y z", positive=True)
ATOMS = [x, y, z, sp.sqrt(2), sp.sqrt(3), sp.cos(x + y), sp.sin(x), 1 / (x + 2 * y), 1 / (x**2 + z)]
term = st.builds(lambda c, fs, ps: c * sp.Mul(*[f**p for f, p in zip(fs, ps)]),
                 st.fractions(min_value=-50, max_value=50, max_denominator=12).map(sp.Rational),
                 st.lists(st.sampled_from(ATOMS), min_size=0, max_size=4),
                 st.lists(st.integers(1, 3), min_size=4, max_size=4))
sums = st.lists(term, min_size=1, max_size=5).map(lambda ts: sp.Add(*ts))
nested = st.builds(lambda a, b, c: a * b + c, sums, sums, sums)


@settings(max_examples=40)
@given(nested, st.booleans(), st.booleans())
def test_factor_terms_is_sympys_on_sums_of_products(expr, clear, radical):
    """Sums of rational multiples of products of symbols, radicals, functions and inverses of
    sums, products of sums among them."""
    got = terms.factor_terms(expr, clear=clear, radical=radical)
    assert sp.srepr(got) == sp.srepr(sp.factor_terms(expr, clear=clear, radical=radical))
    # asked again, from the memo: the same
    assert sp.srepr(terms.factor_terms(expr, clear=clear, radical=radical)) == sp.srepr(got)


def quotients(atoms):
    polynomials = st.lists(st.builds(lambda c, fs: c * sp.Mul(*fs), st.integers(-6, 6).filter(bool),
                                     st.lists(st.sampled_from(atoms), max_size=3)),
                           min_size=1, max_size=4).map(lambda ts: sp.Add(*ts))
    return st.builds(lambda p, q, r: sp.expand(p * q) / r, polynomials, polynomials,
                     polynomials.filter(lambda r: r.free_symbols))


@settings(max_examples=40)
@given(quotients([x, y, z]), quotients([x, y, z]))
def test_a_product_is_tidied_as_its_expansion_factored(a, b):
    """tidy_product(a, b) factors a and b each alone (remembered) instead of the expanded
    product: the same expression as factoring the product multiplied out, whatever the two
    share."""
    from derivations.symbolic.solutions import _shorter, tidy_product
    if a.free_symbols and b.free_symbols:
        assert tidy_product(a, b) == _shorter(sp.factor(sp.expand(a * b)))


@settings(max_examples=20)
@given(quotients([x, y, sp.sqrt(2)]), quotients([y, z, sp.sqrt(2), sp.sqrt(3)]))
def test_a_product_with_radicals_is_tidied_to_its_value(a, b):
    """With radicals, factoring over √2 held as a symbol is not multiplicative (multiplying
    out reduces √2·√2): the form may differ from the expansion's, the value does not."""
    from derivations.symbolic.solutions import tidy_product
    assert sp.simplify(tidy_product(a, b) - a * b) == 0


big = st.integers(-10**40, 10**40).filter(bool)
linear = st.builds(lambda a, b, c, d, k, v, w: (a * v * w + b * v + c * w + d) * k,
                   big, big, big, big, st.integers(-6, 6).filter(bool),
                   st.sampled_from([x, y, sp.Dummy("r")]), st.sampled_from([y, z]))
reducible = st.builds(lambda a, b, c, d: sp.expand((a * x + b) * (c * y + d)), big, big, big, big)


@settings(max_examples=60)
@given(st.one_of(linear, reducible, quotients([x, y, z])),
       st.one_of(linear, quotients([x, y]), st.integers(1, 10**30)),
       st.integers(-3, 3).filter(bool))
def test_factoring_is_sympys(p, q, k):
    """Bilinear polynomials of long coefficients (the solutions of a URDF's arm: factor() has
    them irreducible by Gauss's lemma), their multiples and powers, and any other quotient
    (sympy's own way): what sympy.factor makes of them."""
    e = p**k / q
    assert sp.srepr(factoring.factor(e)) == sp.srepr(sp.factor(e))


def test_a_bilinear_polynomial_of_long_coefficients_is_factored_at_once():
    """sympy's multivariate factoring searches for a prime past the Mignotte bound first:
    seconds for coefficients of a hundred digits; degree one in a variable needs none."""
    import time
    a, b, c, d = (sp.Integer(10**150 + 7 * k + 3) for k in range(4))
    e = (a * x * y + b * x + c * y + d) / (10**90 + 1)
    began = time.process_time()
    got = factoring.factor(e)
    assert time.process_time() - began < 0.5
    assert sp.srepr(got) == sp.srepr(sp.factor(e))


def test_clear_cache_empties_the_memo():
    """A benchmark's repetitions clear sympy's cache: they start without the memo too."""
    terms.factor_terms(x * y + x * z)
    assert len(terms._memo) > 0
    clear_cache()
    assert len(terms._memo) == 0


def test_the_shared_printers_print_as_sympys_own(derived):
    """LaTeX, srepr and str of the homework's model, state and solutions through the printers
    every quantity shares (each sum's terms ordered once for all of them) are sympy's."""
    d = derived(HOMEWORK)
    exprs = [e for m in (d.model.M, d.model.C, d.model.g, d.state.M, d.state.h)
             for e in m]
    exprs += [e for s in d.solutions.values() for m in (s.qdd, s.tau, s.lam) for e in m]
    fresh = LatexPrinter(dict(notation.SETTINGS, symbol_names=notation.symbol_names(d.model.C)))
    for e in exprs:
        assert notation.srepr(e) == sp.srepr(e)
        assert notation.text(e) == str(e)
        assert notation.latex(e) == LatexPrinter(dict(
            notation.SETTINGS, symbol_names=notation.symbol_names(e))).doprint(e)
    assert notation.latex(d.model.C) == fresh.doprint(d.model.C)


def test_a_spatial_model_prints_as_with_sympys_printer():
    """The terms of a multiplied-out spatial model, of rational coefficients of either sign
    (whose sign `printer.minus` and `printer.ordered_factors` read off), print as sympy's
    LatexPrinter and srepr print them."""
    from derivations.symbolic import chain
    model = chain.derive(load(ROOT / "data" / "spatial_four.yaml").robot)
    for m in (model.M, model.C, model.Jdot_qd):
        assert notation.latex(m) == LatexPrinter(dict(
            notation.SETTINGS, symbol_names=notation.symbol_names(m))).doprint(m)
        assert [notation.srepr(e) for e in m] == [sp.srepr(e) for e in m]


RING, *GENERATORS = sp.ring("a b c d e", sp.QQ)
ATOMS_OF_A_CHAIN = [sp.cos(x), sp.sin(x), sp.cos(y), y, sp.Symbol("qd1", real=True)]
polynomial_terms = st.lists(st.tuples(st.lists(st.integers(0, 3), min_size=5, max_size=5),
                                      st.fractions(-20, 20, max_denominator=9)), max_size=12)


def _same(a: sp.Expr, b: sp.Expr) -> bool:
    """Equal, argument for argument, down to the leaves."""
    return type(a) is type(b) and a == b and (a.is_Atom or (
        len(a.args) == len(b.args) and all(_same(u, v) for u, v in zip(a.args, b.args))))


@settings(max_examples=80)
@given(polynomial_terms)
def test_a_polynomial_is_made_as_sympys_add_and_mul_make_it(monomials):
    """Sums of rational multiples of powers of a chain's atoms (cos q_i, sin q_i, a slide's
    q_i, q̇_i), a constant and ±1 coefficients among them: the very expression as_expr makes."""
    p = RING.from_dict({tuple(m): sp.QQ(c.numerator, c.denominator) for m, c in monomials
                        if c} or {(0,) * 5: sp.QQ(0)})
    assert _same(canonical.Terms(ATOMS_OF_A_CHAIN).expr(p), p.as_expr(*ATOMS_OF_A_CHAIN))


def test_the_random_tables_entries_are_as_sympys(monkeypatch):
    """The entries of random tables (prismatic joints, either convention) as as_expr makes
    them."""
    import numpy as np
    from derivations.checks.chain_suite import random_table
    from derivations.symbolic import chain
    made = []
    real = chain._Algebra.expr

    def expr(algebra, p):
        e = real(algebra, p)
        made.append((e, sp.expand(p.as_expr(*algebra._atoms))))
        return e
    monkeypatch.setattr(chain._Algebra, "expr", expr)
    rng = np.random.default_rng(5)
    for convention in ("standard", "modified"):
        chain.derive(random_table(rng, 3, convention))
    assert len(made) > 50
    assert all(_same(e, reference) for e, reference in made)


def test_the_steps_and_the_printing_have_progress_lines():
    """Each stage of `results` that can take seconds says how long it took."""
    lines: list[str] = []
    compute(load(ROOT / "data" / "two_link.yaml"), Options(random_cases=-1, motion=False),
            log=lines.append)
    stages = [line.split()[0] for line in lines if not line.startswith(" ")]
    assert stages == ["derive", "steps", "print"]
    assert any(line.startswith("steps ") and "costs worked through" in line for line in lines)
