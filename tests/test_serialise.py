"""Every number results.json gives of an exact quantity is right in every digit it shows, and so
is every decimal the report shows of one; what is too long to print is not displayed."""
from decimal import ROUND_HALF_EVEN, Context, Decimal

import mpmath
import pytest
import sympy as sp

from derivations.notation import decimal_digits, number
from derivations.report import context
from derivations.results.serialise import entry, to_json
from derivations.spec.assignment import load
from derivations.symbolic.derivation import derivation
from tests.conftest import ROOT
from tests.test_solutions import NEAR_SINGULAR, reference, rounded

SHIPPED = sorted(p for p in (ROOT / "data").glob("*.yaml") if not p.stem.endswith("_claims"))
SIX_LINK = ROOT / "tests" / "fixtures" / "six_link.yaml"


def _exact(e: dict, values: dict):
    """An entry's quantity at the parameter values, to 60 digits."""
    return sp.N(sp.sympify(e["srepr"]).xreplace(values), 60)


def _entries(node, path=()):
    """Every exact quantity of results.json (a dict with srepr and value), with its path."""
    if isinstance(node, dict):
        if "srepr" in node and "value" in node:
            yield path, node
        else:
            for k, v in node.items():
                yield from _entries(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _entries(v, path + (i,))


def _correctly_rounded(shown: str, exact, digits: int) -> bool:
    want = Context(prec=digits, rounding=ROUND_HALF_EVEN).plus(Decimal(str(exact)))
    return Decimal(shown) == want


@pytest.fixture(scope="module", params=[p.stem for p in SHIPPED] + ["six_link"])
def built(request):
    path = SIX_LINK if request.param == "six_link" else ROOT / "data" / f"{request.param}.yaml"
    d = derivation(load(path))
    return d, to_json(d)


def test_every_value_is_the_double_nearest_to_its_exact_quantity(built):
    d, results = built
    values = d.values
    count = 0
    for path, e in _entries(results):
        if e["value"] is None:
            continue
        assert e["digits"] is None and "Float" not in e["srepr"], path  # exact forms only
        assert e["value"] == float(_exact(e, values)), path
        count += 1
    assert count > 50


def test_norms_geometry_and_condition_number_are_the_doubles_nearest_to_them(built):
    d, results = built
    values = d.values
    for cid, s in d.solutions.items():
        for key, v in (("qdd", s.qdd), ("tau", s.tau)):
            exact = sp.sqrt(sum(e ** 2 for e in v)).xreplace(values)
            assert results["solutions"][cid]["norms"][key] == float(sp.N(exact, 60)), (cid, key)
    with mpmath.workdps(60):
        J = mpmath.matrix([[mpmath.mpf(sp.N(x.xreplace(values), 70)) for x in d.state.J.row(i)]
                           for i in range(d.state.J.rows)])
        sigma = mpmath.svd_r(J, compute_uv=False)
        assert results["model"]["condition_number"] == float(max(sigma) / min(sigma))
        if "path" in results["geometry"]:
            return  # a spatial arm's: tests/test_spatial_report.py, against the transforms
        theta, x, y = 0, 0, 0
        for link, q, joint, com in zip(d.assignment.robot.links, d.assignment.q,
                                       results["geometry"]["joints"][1:], results["geometry"]["coms"]):
            theta += mpmath.mpf(sp.N(q, 70))
            length, offset = (mpmath.mpf(sp.N(v.xreplace(values), 70)) for v in (link.length, link.com))
            assert com == [float(x + offset * mpmath.cos(theta)), float(y + offset * mpmath.sin(theta))]
            x, y = x + length * mpmath.cos(theta), y + length * mpmath.sin(theta)
            assert joint == [float(x), float(y)]


def test_every_decimal_the_report_shows_of_a_solution_is_right(built):
    """The report gives each exact entry as a number of 4 significant digits in its tables and,
    where the exact form is too long to print, of `decimal_digits` digits in its equations."""
    d, results = built
    values = d.values
    ctx = context.report_context(results, provenance={}, figures={})
    shown = 0
    for c, (cid, s) in zip(ctx["costs"], results["solutions"].items()):
        for key in ("qdd", "tau", "lambda"):
            column = c[{"lambda": "lam"}.get(key, key) + "_numeric"]
            assert column == context.numeric_column(s[key])
            for e in s[key] + [s["cost"]]:
                exact = _exact(e, values)
                assert _correctly_rounded(number(e["value"]), exact, 4), (cid, key)
                if not e["exact_displayed"]:
                    assert context._shown(e) == number(e["value"], decimal_digits(e))
                    assert _correctly_rounded(context._shown(e), exact, decimal_digits(e))
                    shown += 1
    assert shown or d.assignment.name in ("homework", "homework_moving")


def test_solutions_at_the_parameter_values_show_only_certain_digits(tmp_path):
    """Decimals in results.json (latex and srepr) and in the report, against an independent
    solution at twice their digits."""
    from derivations.symbolic.solutions import DIGITS
    path = tmp_path / "near.yaml"
    path.write_text(NEAR_SINGULAR)
    d = derivation(load(path))
    results = to_json(d)
    ctx = context.report_context(results, provenance={}, figures={})
    for c, (cid, s) in zip(ctx["costs"], results["solutions"].items()):
        assert c["at_values"] and c["decimals"] == {"shown": 6, "certain": DIGITS, "all": True}
        ref = reference(d, cid, 2 * DIGITS)
        for key, want in (("qdd", ref["qdd"]), ("tau", ref["tau"]), ("lambda", ref["lam"]),
                          ("cost", ref["value"])):
            for e, exact in zip(s[key] if key != "cost" else [s[key]], want):
                assert e["digits"] == DIGITS and not e["exact_displayed"]
                assert Decimal(e["latex"]) == rounded(exact, DIGITS), (cid, key)
                text = e["srepr"].split("'")[1]
                assert text == e["latex"] and e["srepr"].startswith("Float('")
                assert e["value"] == float(exact)
                assert _correctly_rounded(context._shown(e), exact, 6)


def test_a_short_expression_with_long_numbers_is_not_displayed():
    """Few operations can hold long rationals: the printed length guards the display too."""
    x = sp.Symbol("x")
    long = sp.Rational(10 ** 450 + 7, 3 ** 900) * x + 1
    assert sp.count_ops(long) < 10
    assert not entry(long, {x: 1})["exact_displayed"]
    assert entry(sp.Rational(1, 3) * x + 1, {x: 1})["exact_displayed"]
