"""Verify a published report against its results.json: every equation, table cell and number.

The Markdown (and the .tex beside it) is read back through pandoc's AST and the hand-written
LaTeX parser (derivations.latex), never through the printer that wrote it, and compared with the
quantity its id names.  `python -m derivations verify report/homework` prints one line per
problem and exits 1 if there is any.

Rules (what the report promises and this module checks):

* Every display equation sits in a span ``[$$ ... $$]{#eq:<id>}`` and the id names a computed
  quantity (see ``ids``).  It is read as the template wrote it, its lines joined again
  (``layout.plain`` undoes what ``layout.display`` did); a matrix too wide for a line may be
  listed entry by entry, ``M_{11} &= ...``, and is then read as such a list.  A quantity
  equation is compared on the right of its last top-level ``=``: exactly (the difference is 0
  after radsimp/expand, or simplify when numbers agree) and numerically (at the parameter
  values against the stored value, and at random values of every symbol).  Inline math may
  carry an id the same way, ``[$ ... $]{#eq:robot.gravity}``, and is then checked like a
  display equation.  An ``aligned`` list shows entries ``X_{ij} &= ...``; an entry it leaves
  out must be zero, or below the diagonal of a symmetric matrix whose mirror entry is shown.
* A general formula of the method (``method.*``) must be printed exactly as
  ``derivations.formulas`` has it, its residual check must pass, and every equation in it whose
  sides the matrix parser can read must hold for random matrices.
* The tables ``tbl:qdd`` and ``tbl:tau`` have, per cost, an exact row (first cell
  ``<letter> (<cost id>)``, then the entries) and a numeric row (empty first cell, then
  ``notation.number`` of each entry, then of the norm); or, where the exact entries are too
  wide for the table, the numeric row alone, its first cell naming the cost.  Cells are compared as text (numbers)
  and as parsed expressions (exact entries).
* Inline math with a decimal number (``1.528``, ``-0.2357``, ``1.5e-7``) shows a computed value.
  In a cost's scope (after a ``solutions.<cost>.*`` equation, up to the next display equation
  of another id family or the next top-level heading), ``\\ddot{q} = ...``, ``\\tau = ...``,
  ``\\lambda = ...``, ``\\lVert \\ddot{q} \\rVert = ...``, ``\\lVert \\tau \\rVert = ...`` and
  ``H_{<letter>} = ...`` must list exactly that cost's formatted values in order; any other
  decimal must be the formatted value (4 or 6 digits) of some value of that cost, or outside a
  cost's scope of some value anywhere in the results.  Integers are not checked.
* The checks' tables (``tbl:checks``, ``tbl:checks_random``) have a row per check of
  results.json in its order, showing its cases, tolerance and largest relative error, the error
  as its display bound (``$< 10^{-12}$``, ``notation.bound``) where it is under it; the
  motion's table (``tbl:motion``) ends each cost's row with its final joint speed and its largest
  tracking error, shown alike. The digits of an error under its bound are round-off, which
  differs between machines; the bound, fixed by the tolerance, does not.
* The PDF's /Keywords (and the HTML and .tex keywords) name ``source-sha256:<sha256 of the
  Markdown>``.
* The .tex carries the same display equations (with their ids as ``\\label{eq:...}``), each
  checked like the Markdown's, and the same inline math in the same order.
"""
from __future__ import annotations

import hashlib
import json
import random
import re
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import sympy as sp

from ..errors import InputError
from .context import DEFINITIONS
from ..notation import cost_letters
from .formulas import BY_ID as FORMULAS_BY_ID
from .layout import plain, stretched, too_long
from ..latex import LatexError, parse_latex, parse_matrix_formula
from ..notation import bound, decimal_digits, number, symbol_names

NUMERIC_TABLES = {"tbl:qdd": "qdd", "tbl:tau": "tau"}
RANDOM_POINTS = 3
REL_TOL = 1e-9


@dataclass(frozen=True)
class Problem:
    """One way the published report differs from the computation."""
    file: str
    where: str     # "eq:<id>", "line 12", "tbl:qdd row A (joint), column 2"
    message: str   # what was expected and what was found

    def __str__(self) -> str:
        return f"{self.file}: {self.where}: {self.message}"


@dataclass
class Report:
    """What one verification looked at, for the summary line."""
    problems: list[Problem] = field(default_factory=list)
    equations: int = 0
    cells: int = 0
    inline: int = 0


# --------------------------------------------------------------------------- expected quantities

@dataclass(frozen=True)
class Quantity:
    kind: str          # "matrix", "entries" (an aligned list), "state", "formula", "definition"
    data: Any
    symbol: str = ""   # the entry letter of an aligned list (J, M, C, g)


def ids(results: dict) -> dict[str, Quantity]:
    """Every equation id a report may show, with what it must equal."""
    general, at = results["model"]["general"], results["model"]["at_state"]
    out: dict[str, Quantity] = {
        "state": Quantity("state", {"q": results["state"]["q"], r"\dot{q}": results["state"]["qd"],
                                    r"\ddot{p}": results["state"]["pdd"]}),
    }
    out["robot.gravity"] = Quantity("matrix", [[e] for e in results["robot"]["gravity"]])
    for i, link in enumerate(results["robot"].get("links", []), 1):
        for k, e in link.items():
            out[f"robot.links.{i}.{k}"] = Quantity("matrix", [[e]])
    for k in ("p", "Jdot_qd"):
        out[f"model.general.{k}"] = Quantity("matrix", general[k]["entries"])
    for k in ("J", "M", "C", "g"):  # the gravity torques are G(q): g is the acceleration
        out[f"model.general.{k}"] = Quantity("entries", general[k]["entries"],
                                             symbol="G" if k == "g" else k)
    for k in ("p", "J", "Jdot_qd", "M", "C", "g", "h", "b"):
        if k in at:
            out[f"model.at_state.{k}"] = Quantity("matrix", at[k]["entries"])
    for fid, f in FORMULAS_BY_ID.items():
        out[fid] = Quantity("formula", f)
    for c in results.get("claims") or []:
        # the submission's own text, and the computation's answer, as the claims were judged
        out[f"claims.{c['id']}.claimed"] = Quantity("text", c.get("claimed_latex") or c["claimed"])
        if c.get("computed"):
            out[f"claims.{c['id']}.computed"] = Quantity("text", c["computed"])
    for index, (cid, s) in enumerate(results["solutions"].items()):
        base = f"solutions.{cid}"
        out[f"{base}.definition"] = Quantity("definition", (cid, index, s, at["M"]))
        out[f"{base}.W"] = Quantity("matrix", s["W"]["entries"])
        for key in ("qdd", "lambda", "tau"):
            out[f"{base}.{key}"] = Quantity("matrix", [[e] for e in s[key]])
        st = s.get("steps")
        if st:  # the steps of the solution (symbolic.steps)
            for key in ("Q", "Q_inv", "JQJ", "JQJ_inv"):
                out[f"{base}.{key}"] = Quantity("matrix", st[key]["entries"])
            for key in ("f", "rhs", "qdd_load"):
                out[f"{base}.{key}"] = Quantity("matrix", [[e] for e in st[key]])
            out[f"{base}.constant"] = Quantity("matrix", [[st["constant"]]])
            out[f"{base}.tau_rows"] = Quantity("rows", s["tau"], symbol=r"\tau")
    return out


def _letters(results: dict) -> dict[str, str]:
    """Each cost's letter, as the report gives it (report.context.cost_letters)."""
    return cost_letters(results.get("cost_order") or
                        [*results["solutions"], *results.get("unsolved", {})])


# --------------------------------------------------------------------------- symbols and numbers

_ACCENTED = re.compile(r"^\\(ddot|dot)\{([A-Za-z])\}(?:_\{?([A-Za-z0-9]+)\}?)?$")


def _parser_name(tex: str) -> str:
    """The key parse_latex looks a symbol up by, from how the notation prints it."""
    m = _ACCENTED.match(tex.strip())
    if m:
        accent, base, sub = m.groups()
        return f"{base}{accent}" + (f"_{sub}" if sub else "")
    return re.sub(r"[\\{}\s]", "", tex)


class Symbols:
    """The parser's symbol table and the parameter values, built from the computed expressions.

    Names follow the notation: q1 is written q_{1}, qd1 \\dot{q}_{1}, a parameter as its
    parameter_info latex; the parser's keys for those are q_1, qdot_1 and the latex without
    braces and backslashes.
    """

    def __init__(self, results: dict):
        self._cache: dict[str, sp.Expr] = {}
        params = {name: info for name, info in results["parameter_info"].items()}
        found: set[sp.Symbol] = set()
        for src in _sreprs(results):
            found |= self.expr({"srepr": src}).free_symbols
        self.by_key: dict[str, sp.Symbol] = {}
        self.values: dict[sp.Symbol, sp.Expr] = {}
        for s in sorted(found, key=str):
            info = params.get(s.name)
            tex = info["latex"] if info else symbol_names(s).get(s, sp.latex(s))
            self.by_key[_parser_name(tex)] = s
            if info and info["exact"] is not None:
                self.values[s] = self.expr(info["exact"])

    def expr(self, entry: dict) -> sp.Expr:
        src = entry["srepr"]
        if src not in self._cache:
            self._cache[src] = sp.sympify(src)  # our own results.json: srepr round-trips
        return self._cache[src]

    def parse(self, tex: str):
        return parse_latex(_decimals_as_powers(tex), self.by_key)


def _sreprs(node) -> Iterable[str]:
    if isinstance(node, dict):
        if isinstance(node.get("srepr"), str):
            yield node["srepr"]
        for v in node.values():
            yield from _sreprs(v)
    elif isinstance(node, list):
        for x in node:
            yield from _sreprs(x)


_E_NUMBER = re.compile(r"(\d)e(-?\d+)")


def _decimals_as_powers(tex: str) -> str:
    """1.5e-7 (notation.number) as 1.5 \\cdot 10^{-7}, which the parser reads."""
    return _E_NUMBER.sub(r"\1 \\cdot 10^{\2}", tex)


def _float(x) -> float | None:
    try:
        z = complex(sp.N(x, 17))
    except (TypeError, ValueError):
        return None
    return z.real if abs(z.imag) <= 1e-12 * max(1.0, abs(z.real)) else None


def _close(a: float | None, b: float | None, rel: float = REL_TOL) -> bool:
    if a is None or b is None:
        return False
    return abs(a - b) <= rel * max(1.0, abs(a), abs(b))


def _shown(tex_or_expr) -> str:
    text = tex_or_expr if isinstance(tex_or_expr, str) else sp.latex(tex_or_expr)
    text = re.sub(r"\s+", " ", text).strip()
    return text if len(text) <= 80 else text[:77] + "..."


class Compare:
    """Exact and numeric comparison of a parsed entry with a computed one."""

    def __init__(self, symbols: Symbols, seed: int = 20240601):
        self.symbols = symbols
        self.rng = random.Random(seed)
        self._points: dict[frozenset, list[dict]] = {}

    def points(self, syms: Iterable[sp.Symbol]) -> list[dict]:
        key = frozenset(syms)
        if key not in self._points:
            self._points[key] = [{s: sp.Float(self.rng.uniform(0.5, 2.0) if s.is_positive
                                              else self.rng.uniform(-2.0, 2.0), 30)
                                  for s in sorted(key, key=str)} for _ in range(RANDOM_POINTS)]
        return self._points[key]

    def entry(self, found, entry: dict) -> str | None:
        """None if `found` (a parsed sympy value) is the entry, else what differs."""
        expected = self.symbols.expr(entry)
        want_value = entry.get("value")
        if not entry.get("exact_displayed", True) and want_value is not None:
            # shown as a decimal (number(value, digits)): compare it with the value at its precision
            digits = decimal_digits(entry)
            got = _float(found.xreplace(self.symbols.values))
            if got is None or number(got, digits) != number(want_value, digits):
                return (f"expected {number(want_value, digits)}, found "
                        f"{_shown(found) if got is None else number(got, digits)}")
            return None
        if found.free_symbols - expected.free_symbols - set(self.symbols.values):
            extra = sorted(map(str, found.free_symbols - expected.free_symbols))
            return f"expected {_shown(entry['latex'])}, found {_shown(found)} (symbols {extra})"
        syms = found.free_symbols | expected.free_symbols
        # numbers first: they are fast and name the size of the difference
        for point in self.points(syms):
            a, b = _float(found.xreplace(point)), _float(expected.xreplace(point))
            if not _close(a, b):
                return (f"expected {_shown(entry['latex'])}, found {_shown(found)} "
                        f"(at a random point {_g(a)} instead of {_g(b)})")
        if want_value is not None and self.symbols.values:
            at = _float(found.xreplace(self.symbols.values))
            if not _close(at, want_value):
                return (f"expected {_shown(entry['latex'])} = {number(want_value)}, found "
                        f"{_shown(found)} = {at if at is None else number(at)}")
        if not _exactly_equal(found, expected):
            return (f"expected {_shown(entry['latex'])}, found {_shown(found)} "
                    "(equal only numerically)")
        return None


def _g(x: float | None) -> str:
    return "not a real number" if x is None else f"{x:.6g}"


def _exactly_equal(a, b) -> bool:
    d = a - b
    if d == 0:
        return True
    d = sp.expand(sp.radsimp(d))
    if d == 0:
        return True
    return sp.simplify(sp.expand_trig(d)) == 0


# --------------------------------------------------------------------------- TeX splitting

_TOKEN = re.compile(r"\\begin\{[^}]*\}|\\end\{[^}]*\}|\\left\b|\\right\b|\\\\|\\[{}]"
                    r"|\\[A-Za-z]+|[{}]|.", re.S)


def split_top(text: str, separator: str) -> list[str]:
    """`text` split at `separator` (a regex) where it is outside every group and environment."""
    sep = re.compile(separator)
    parts, depth, start, i = [], 0, 0, 0
    while i < len(text):
        if depth == 0:
            m = sep.match(text, i)
            if m and m.end() > i:
                parts.append(text[start:i])
                start = i = m.end()
                continue
        tok = _TOKEN.match(text, i).group(0)
        if tok.startswith("\\begin") or tok in ("\\left", "{"):
            depth += 1
        elif tok.startswith("\\end") or tok in ("\\right", "}"):
            depth -= 1
        i += len(tok)
    parts.append(text[start:])
    return [p.strip() for p in parts]


def _squash(tex: str) -> str:
    return re.sub(r"\s+", " ", tex).strip()


# --------------------------------------------------------------------------- equations

class Checker:
    """Checks one report's equations, tables and inline numbers against the results."""

    def __init__(self, results: dict):
        self.results = results
        self.symbols = Symbols(results)
        self.compare = Compare(self.symbols)
        self.quantities = ids(results)
        self._formula_checked: dict[str, list[str]] = {}
        self._equations: dict[tuple[str, str], list[str]] = {}
        self._tables: dict[str, str] | None = None

    def table_shown(self, key: str) -> bool:
        """Whether the report must have the summary table of `key`: not where no parameter
        has a value to give numbers and the exact entries are too wide for a table (the
        layout's decision, report.context)."""
        if self._tables is None:
            from .context import report_context
            ctx = report_context(self.results, provenance={}, figures={})
            self._tables = ctx["summary_table"]
        return self._tables[key] != "none"

    # -- display equations ---------------------------------------------------------------
    def equation(self, eid: str, tex: str) -> list[str]:
        """What is wrong with the display equation `tex` that carries the id `eid`. Each
        (id, text) is judged once: the editions of a report show the same equations."""
        if (eid, tex) not in self._equations:
            self._equations[eid, tex] = self._equation(eid, tex)
        return list(self._equations[eid, tex])

    def _equation(self, eid: str, tex: str) -> list[str]:
        q = self.quantities.get(eid)
        if q is None:
            known = sorted(self.quantities)
            return [f"no computed quantity has the id {eid!r}; known ids: {', '.join(known)}"]
        tex = plain(tex)  # as the template wrote it, before the layout broke its lines
        try:
            if q.kind == "matrix" and tex.startswith(r"\begin{aligned}"):
                return self.entries(tex, q.data, _listed_symbol(tex))  # too wide for a line
            if q.kind == "matrix":
                return self.matrix(split_top(tex, "=")[-1], q.data)
            if q.kind == "entries":
                return self.entries(tex, q.data, q.symbol)
            if q.kind == "rows":
                return self.rows(tex, q.data, q.symbol)
            if q.kind == "state":
                return self.state(tex, q.data)
            if q.kind == "formula":
                return self.formula(eid, tex, q.data)
            if q.kind == "definition":
                return self.definition(tex, *q.data)
            if q.kind == "text":
                same = "".join(stretched(tex).split()) == \
                    "".join(plain(stretched(q.data)).split())
                return [] if same else [f"expected the judged claim {_shown(q.data)}, found "
                                        f"{_shown(tex)}"]
        except LatexError as exc:
            return [f"cannot read the equation: {exc.message if hasattr(exc, 'message') else exc}"]
        raise AssertionError(q.kind)

    def matrix(self, tex: str, rows: list[list[dict]], label: str = "entry") -> list[str]:
        found = self.symbols.parse(tex)
        shape = (len(rows), len(rows[0]))
        if not isinstance(found, sp.MatrixBase):
            found = sp.Matrix([[found]])
        if found.shape != shape:
            return [f"expected a {shape[0]}x{shape[1]} matrix, found {found.shape[0]}x"
                    f"{found.shape[1]} in {_shown(tex)}"]
        for i, row in enumerate(rows):
            for j, e in enumerate(row):
                why = self.compare.entry(found[i, j], e)
                if why:
                    index = f"({i + 1})" if shape[1] == 1 else f"({i + 1}, {j + 1})"
                    return [f"{label} {index}: {why}"]
        return []

    def entries(self, tex: str, rows: list[list[dict]], symbol: str) -> list[str]:
        body = re.fullmatch(r"\\begin\{aligned\}(.*)\\end\{aligned\}", tex, re.S)
        if not body:
            return [r"expected \begin{aligned} X_{ij} &= ... \end{aligned}, found " + _shown(tex)]
        vector = len(rows[0]) == 1
        shown: dict[tuple[int, int], str] = {}
        problems = []
        for line in split_top(body.group(1), r"\\\\"):
            if not line:
                continue
            m = re.fullmatch(rf"{re.escape(symbol)}_\{{(\d+)\}}\s*&=\s*(.*)", line, re.S)
            if not m:
                problems.append(f"expected a line {symbol}_{{ij}} &= ..., found {_shown(line)}")
                continue
            index = m.group(1)
            if vector and len(index) == 1:
                ij = (int(index) - 1, 0)
            elif not vector and len(index) == 2:
                ij = (int(index[0]) - 1, int(index[1]) - 1)
            else:
                problems.append(f"{symbol}_{{{index}}}: not an index of a {len(rows)}x"
                                f"{len(rows[0])} matrix")
                continue
            if not (ij[0] < len(rows) and ij[1] < len(rows[0])):
                problems.append(f"{symbol}_{{{index}}}: outside the {len(rows)}x{len(rows[0])}"
                                " matrix")
                continue
            if ij in shown:
                problems.append(f"{symbol}_{{{index}}} shown twice")
            shown[ij] = m.group(2)
            why = self.compare.entry(self.symbols.parse(m.group(2)), rows[ij[0]][ij[1]])
            if why:
                problems.append(f"{symbol}_{{{index}}}: {why}")
        for i, row in enumerate(rows):
            for j, e in enumerate(row):
                if (i, j) in shown or e["srepr"] == "Integer(0)":
                    continue
                if i > j and (j, i) in shown and rows[j][i]["srepr"] == e["srepr"]:
                    continue  # a symmetric matrix shows its upper triangle
                index = f"{i + 1}" if vector else f"{i + 1}{j + 1}"
                problems.append(f"{symbol}_{{{index}}} is missing: expected "
                                f"{symbol}_{{{index}}} &= {_shown(e['latex'])}")
        return problems

    def rows(self, tex: str, column: list[dict], symbol: str) -> list[str]:
        """An aligned list of a vector's entries worked out row by row: ``X_{i} &= a`` and
        continuation lines ``&= b``, every row shown once and every side equal to the entry."""
        body = re.fullmatch(r"\\begin\{aligned\}(.*)\\end\{aligned\}", tex, re.S)
        if not body:
            return [r"expected \begin{aligned} X_{i} &= ... \\ &= ... \end{aligned}, found "
                    + _shown(tex)]
        problems, shown, i = [], set(), None
        for line in split_top(body.group(1), r"\\\\"):
            if not line:
                continue
            m = re.fullmatch(rf"(?:{re.escape(symbol)}_\{{(\d+)\}})?\s*&=\s*(.*)", line, re.S)
            if m and m.group(1):
                i = int(m.group(1))
                if not 1 <= i <= len(column):
                    problems.append(f"{symbol}_{{{i}}}: not an entry of a vector of "
                                    f"{len(column)}")
                    i = None
                    continue
                if i in shown:
                    problems.append(f"{symbol}_{{{i}}} shown twice")
                shown.add(i)
            if not m or i is None:
                problems.append(f"expected a line {symbol}_{{i}} &= ... or &= ..., found "
                                f"{_shown(line)}")
                continue
            for side in split_top(m.group(2), "="):
                why = self.compare.entry(self.symbols.parse(side), column[i - 1])
                if why:
                    problems.append(f"{symbol}_{{{i}}}: {_shown(side)}: {why}")
        problems += [f"{symbol}_{{{i}}} is missing" for i in range(1, len(column) + 1)
                     if i not in shown]
        return problems

    def state(self, tex: str, vectors: dict[str, list[dict]]) -> list[str]:
        problems, seen = [], set()
        for part in split_top(tex, r",\s*\\qquad"):
            sides = split_top(part, "=")
            lhs = _squash(sides[0])
            if len(sides) != 2 or lhs not in vectors:
                problems.append(f"expected parts {', '.join(vectors)} = (...), found "
                                f"{_shown(part)}")
                continue
            seen.add(lhs)
            problems += [f"{lhs}: {p}" for p in self.matrix(sides[1], [[e] for e in vectors[lhs]])]
        problems += [f"{k} = ... is missing" for k in vectors if k not in seen]
        return problems

    def formula(self, eid: str, tex: str, f) -> list[str]:
        got, want = _squash(tex), _squash(plain(f.latex))
        if got != want:
            at = _first_difference(got, want)
            return [f"expected the formula {_shown(want)}, found {_shown(got)} (first difference "
                    f"at character {at}: expected {want[at:at + 12]!r}, found {got[at:at + 12]!r})"]
        if eid not in self._formula_checked:
            import numpy as np
            problems = [] if f.holds(np.random.default_rng(1)) else [
                f"derivations.formulas: the residual check of {eid} fails"]
            problems += _matrix_identities(eid, tex, np.random.default_rng(2))
            self._formula_checked[eid] = problems
        return self._formula_checked[eid]

    def definition(self, tex: str, cid: str, index: int, s: dict, M: dict) -> list[str]:
        letter = _letters(self.results)[cid]
        sides = split_top(tex, "=")
        problems = []
        if _squash(sides[0]) != f"H_{{{letter}}}":
            problems.append(f"expected H_{{{letter}}} = ..., found {_shown(sides[0])} = ...")
        if _squash(" = ".join(sides[1:])) != _squash(DEFINITIONS[s["rule"]]):
            problems.append(f"expected the cost {_shown(DEFINITIONS[s['rule']])}, found "
                            f"{_shown(' = '.join(sides[1:]))}")
        value = s["cost"]["value"]
        env = _cost_env(s, M)
        if env is None or value is None:
            return problems
        shapes = {k: v.shape for k, v in env.items()}
        for side in sides[1:]:
            try:
                node = parse_matrix_formula(_tex_names(side), shapes)
            except LatexError as exc:
                problems.append(f"cannot read {_shown(side)}: {exc}")
                continue
            got = float(node.evaluate(env).ravel()[0]) if node.shape == (1, 1) else None
            if not _close(got, value, 1e-9):
                problems.append(f"{_shown(side)} at the solution is {got}, but the cost is "
                                f"{number(value)}")
        return problems


def _listed_symbol(tex: str) -> str:
    """The name of the entries of a matrix listed entry by entry (layout.display): M in
    M_{11} &= ..., (W_{\\tau}) in (W_{\\tau})_{11} &= ..."""
    first = re.match(r"\\begin\{aligned\}\s*(.*?)_\{\d+\}\s*&=", tex, re.S)
    return first.group(1).strip() if first else ""


def _first_difference(a: str, b: str) -> int:
    return next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))


_GREEK_SUB = re.compile(r"([A-Za-z])_\{\\([A-Za-z]+)\}")


def _tex_names(tex: str) -> str:
    """W_{\\tau} as \\mathrm{W_tau}: the matrix parser takes letters and digits as subscripts."""
    return _GREEK_SUB.sub(r"\\mathrm{\1_\2}", tex)


def _cost_env(s: dict, M: dict) -> dict | None:
    import numpy as np
    values = [e["value"] for e in s["qdd"] + s["tau"]]
    values += [e["value"] for row in s["W"]["entries"] + M["entries"] for e in row]
    if any(v is None for v in values):
        return None
    qdd = np.array([[e["value"]] for e in s["qdd"]])
    n = len(qdd)
    A = np.tril(np.ones((n, n)))
    W = np.array([[e["value"] for e in row] for row in s["W"]["entries"]])
    return {"qddot": qdd, "tau": np.array([[e["value"]] for e in s["tau"]]),
            "M": np.array([[e["value"] for e in row] for row in M["entries"]]),
            "W": W, "W_tau": W, "A": A, "thetaddot": A @ qdd}


def _matrix_identities(eid: str, tex: str, rng) -> list[str]:
    """Every equation of the formula whose sides parse must hold for random matrices."""
    import numpy as np
    from .formulas import random_problem
    for _ in range(3):
        d = random_problem(rng, 3, 2)
        torque = "torque" in eid
        qdd, lam = (d["qdd_t"], d["lam_t"]) if torque else (d["qdd"], d["lam"])
        Jdot, qdot, C = rng.normal(size=(2, 3)), rng.normal(size=3), rng.normal(size=(3, 3))
        env = {"W": d["W"], "J": d["J"], "M": d["M"], "h": d["h"], "b": d["b"], "qddot": qdd,
               "lambda": lam, "pddot": d["b"] + Jdot @ qdot, "Jdot": Jdot, "qdot": qdot,
               "Q": d["Q"], "f": d["f"], "W_tau": d["Wt"], "tau": d["M"] @ qdd + d["h"],
               "C": C, "G": d["h"] - C @ qdot}
        env = {k: np.asarray(v, dtype=float).reshape(v.shape if v.ndim == 2 else (-1, 1))
               for k, v in env.items()}
        shapes = {k: v.shape for k, v in env.items()}
        for part in split_top(tex, r",?\s*\\q?quad"):
            sides = []
            for side in split_top(part, "="):
                try:
                    sides.append((side, parse_matrix_formula(_tex_names(side), shapes)))
                except LatexError:
                    continue  # a definition (\mathcal{L}) or a derivative: not a matrix value
            values = [(s, n.evaluate(env)) for s, n in sides]
            for (s0, v0), (s1, v1) in zip(values, values[1:]):
                if v0.shape == (1, 1) and v0[0, 0] == 0 and s0.strip() == "0":
                    v0 = np.zeros_like(v1)
                if v1.shape == (1, 1) and v1[0, 0] == 0 and s1.strip() == "0":
                    v1 = np.zeros_like(v0)
                if v0.shape != v1.shape:
                    return [f"{_shown(s0)} = {_shown(s1)}: the sides have the shapes {v0.shape} "
                            f"and {v1.shape}"]
                if not np.allclose(v0, v1, rtol=1e-8, atol=1e-8):
                    return [f"{_shown(s0)} = {_shown(s1)} does not hold for random matrices "
                            f"(max difference {np.max(np.abs(v0 - v1)):.3g})"]
    return []


# --------------------------------------------------------------------------- Markdown via pandoc

def markdown_ast(md_path: Path) -> dict:
    from .publish import run_pandoc
    return json.loads(run_pandoc(["-f", "markdown", "-t", "json", md_path.name],
                                 cwd=md_path.parent))


@dataclass
class MathItem:
    kind: str              # "display" or "inline"
    tex: str
    eq_id: str | None      # the id of the enclosing eq: span
    table: str | None      # the id of the enclosing table
    scope: str | None      # the cost whose equations came last (see the module docstring)
    line: int = 0


def collect(ast: dict) -> tuple[list[MathItem], list[tuple[str, list]]]:
    """All math in document order, and the tables (id, rows of cell blocks)."""
    items: list[MathItem] = []
    tables: list[tuple[str, list]] = []
    state = {"scope": None}

    def walk(node, eq_id=None, table=None):
        if isinstance(node, list):
            for x in node:
                walk(x, eq_id, table)
            return
        if not isinstance(node, dict):
            return
        t, c = node.get("t"), node.get("c")
        if t == "Image":
            return  # its alt text repeats the figure's caption
        if t == "Header" and c[0] == 1:
            state["scope"] = None
        if t == "Span":
            sid = c[0][0]
            walk(c[1], sid if sid.startswith("eq:") else eq_id, table)
            return
        if t == "Table":
            tid = c[0][0]
            tables.append((tid, _table_rows(c)))
            walk(c[1:], eq_id, tid or "(table)")
            return
        if t == "Math":
            display = c[0]["t"] == "DisplayMath"
            if display:
                m = re.match(r"eq:solutions\.([^.]+)\.", eq_id or "")
                state["scope"] = m.group(1) if m else None
            items.append(MathItem("display" if display else "inline", c[1], eq_id, table,
                                  state["scope"]))
            return
        for v in node.values():
            if isinstance(v, (list, dict)):
                walk(v, eq_id, table)

    walk(ast["blocks"])
    return items, tables


def _table_rows(c: list) -> list[list[list]]:
    """Rows (head and body) of a pandoc Table as lists of cell block lists."""
    head, bodies = c[3], c[4]
    rows = [[cell[4] for cell in row[1]] for row in head[1]]
    for body in bodies:
        rows += [[cell[4] for cell in row[1]] for row in body[3]]
    return rows


def _stringify(blocks) -> str:
    out = []

    def walk(node):
        if isinstance(node, list):
            for x in node:
                walk(x)
        elif isinstance(node, dict):
            t = node.get("t")
            if t == "Str":
                out.append(node["c"])
            elif t == "Space":
                out.append(" ")
            elif t == "Math":
                out.append(f"${node['c'][1]}$")
            else:
                walk(node.get("c"))
    walk(blocks)
    return "".join(out).strip()


def _locate(text: str, items: list[MathItem]) -> None:
    """The source line of each math item (the search moves forward through the file)."""
    pos = 0
    for it in items:
        at = text.find(it.tex, pos)
        if at < 0:
            at = text.find(it.tex)
        if at >= 0:
            it.line = text.count("\n", 0, at) + 1
            pos = at + len(it.tex)


# --------------------------------------------------------------------------- the checks

def check_markdown(md_path: Path, checker: Checker, report: Report) -> list[MathItem]:
    name = md_path.name
    problems = report.problems
    items, tables = collect(markdown_ast(md_path))
    _locate(md_path.read_text(encoding="utf-8"), items)
    seen: dict[str, int] = {}
    for it in items:
        if it.kind != "display" and not it.eq_id:
            continue
        report.equations += 1
        if not it.eq_id:
            problems.append(Problem(name, f"line {it.line}", "display equation without an id "
                                    f"(write [$$ ... $$]{{#eq:<id>}}): {_shown(it.tex)}"))
            continue
        eid = it.eq_id[3:]
        if eid in seen:
            problems.append(Problem(name, f"eq:{eid}", f"the id is used twice (lines {seen[eid]} "
                                    f"and {it.line})"))
        seen[eid] = it.line
        for why in checker.equation(eid, it.tex):
            problems.append(Problem(name, f"eq:{eid} (line {it.line})", why))
    for tid, key in NUMERIC_TABLES.items():
        found = [rows for t, rows in tables if t == tid]
        if not found:
            if not checker.table_shown(key):
                continue  # no values, and the exact entries too wide for a table
            problems.append(Problem(name, tid, f"the table of {key} per cost is missing"))
            continue
        check_table(name, tid, key, found[0], checker, report)
    check_residuals(name, tables, checker.results, report)
    for it in items:
        if it.kind == "inline" and not it.eq_id and it.table not in NUMERIC_TABLES:
            for why in check_inline(it, checker.results, report):
                problems.append(Problem(name, f"line {it.line}", why))
    return items


CHECK_TABLES = {"tbl:checks": "assignment", "tbl:checks_random": "random"}


def check_residuals(name: str, tables: list[tuple[str, list]], results: dict,
                    report: Report) -> None:
    """The checks' tables and the motion's: a row per check (per cost), in the order of
    results.json, whose cases, largest relative error and tolerance (the third, second and last
    but one cells from the right: the verdict is last) are the results' as the report prints
    them: the error as its display bound where it is under it (notation.bound), exactly; the
    motion's final speed and tracking error (its last two cells) likewise."""
    by_id = {t: rows for t, rows in tables}

    def compare(where: str, got: str, want: str) -> None:
        report.cells += 1
        if _squash(got) != _squash(want):
            report.problems.append(Problem(name, where, f"expected {want!r}, found {got!r}"))

    def body(tid: str, count: int) -> list[list[str]] | None:
        if tid not in by_id:
            report.problems.append(Problem(name, tid, "the table is missing"))
            return None
        rows = [[_stringify(c) for c in row] for row in by_id[tid][1:]]
        if len(rows) != count:
            report.problems.append(Problem(name, tid, f"expected {count} rows, found {len(rows)}"))
            return None
        return rows

    for tid, scope in CHECK_TABLES.items():
        checks = [c for c in results.get("checks", []) if c["scope"] == scope]
        rows = body(tid, len(checks)) if checks else None
        for k, (cells, c) in enumerate(zip(rows or [], checks)):
            where = f"{tid} row {k + 1} ({c['name']})"
            if len(cells) < 5:
                report.problems.append(Problem(name, where, f"expected 6 cells, found {cells}"))
                continue
            compare(f"{where}, cases", cells[1], str(c["cases"]))
            compare(f"{where}, largest relative error", cells[-3],
                    bound(c["max_rel_error"], c["display_bound"]))
            compare(f"{where}, tolerance", cells[-2], f"{c['tolerance']:.0e}")
    summary = (results.get("trajectory") or {}).get("summary")
    rows = body("tbl:motion", len(summary)) if summary else None
    for cells, (cid, s) in zip(rows or [], (summary or {}).items()):
        for cell, key in zip(cells[-2:], ("final_joint_speed", "max_position_error")):
            compare(f"tbl:motion row {cid}, {key}", cell,
                    bound(s[key], s["display_bounds"][key]))


def check_table(name: str, tid: str, key: str, rows: list, checker: Checker,
                report: Report) -> None:
    sols = checker.results["solutions"]
    n = checker.results["robot"]["dof"]
    problems = report.problems
    body = rows[1:]  # the header row
    letters = _letters(checker.results)
    seen = []
    k = 0
    while k < len(body):
        cells = [_stringify(c) for c in body[k]]
        cid = _row_cost(cells[0] if cells else "", letters)
        if cid is None:
            problems.append(Problem(name, f"{tid} row {k + 2}", "expected an exact row whose first "
                                    "cell names a cost by '(<cost id>)' or starts with its letter "
                                    f"(A or $H_{{A}}$), costs {', '.join(sols)}, found "
                                    f"{cells[:1]}"))
            k += 1
            continue
        seen.append(cid)
        s = sols[cid]
        where = f"{tid} row {cells[0]}"
        if len(cells) != n + 2:
            problems.append(Problem(name, where, f"expected {n + 2} cells, found {len(cells)}"))
            k += 2
            continue
        paired = k + 1 < len(body) and not _stringify(body[k + 1][0] if body[k + 1] else [])
        if not paired:  # a table too wide for the exact forms shows the numbers alone
            _check_numbers(name, where, key, s, cells, report)
            k += 1
            continue
        for j, e in enumerate(s[key]):
            report.cells += 1
            tex = _math_cell(cells[j + 1])
            if tex is None and too_long(e["latex"]):
                continue  # too long for the table: the cell says so, and shows no formula
            try:
                why = (checker.compare.entry(checker.symbols.parse(plain(tex)), e)
                       if tex is not None else
                       f"expected ${_shown(e['latex'])}$, found {cells[j + 1]!r}")
            except LatexError as exc:
                why = f"cannot read {cells[j + 1]!r}: {exc}"
            if why:
                problems.append(Problem(name, f"{where}, {key}_{j + 1} (exact)", why))
        nums = [_stringify(c) for c in body[k + 1]]
        if len(nums) != n + 2:
            problems.append(Problem(name, where, "expected a numeric row (empty first cell, "
                                    f"{n + 1} numbers) after it, found {nums}"))
        else:
            _check_numbers(name, where, key, s, nums, report)
        k += 2
    for cid in sols:
        if cid not in seen:
            problems.append(Problem(name, tid, f"the rows of cost {cid!r} are missing"))


def _check_numbers(name: str, where: str, key: str, s: dict, cells: list[str],
                   report: Report) -> None:
    """A numeric row: notation.number of each entry, then of the norm."""
    n = len(s[key])
    expected = [number(e["value"]) for e in s[key]] + [number(s["norms"][key])]
    for j, (want, got) in enumerate(zip(expected, cells[1:])):
        report.cells += 1
        col = f"{key}_{j + 1}" if j < n else f"norm of {key}"
        if _math_cell(got) != want:
            report.problems.append(Problem(name, f"{where}, {col} (numeric)",
                                           f"expected ${want}$, found {got!r}"))


def _row_cost(cell: str, letters: dict[str, str]) -> str | None:
    """The cost an exact row is about: '(joint)' or '（joint）' in its first cell, else its letter
    at the start ('A ...', '$H_{A}$...')."""
    m = re.search(r"[(（]([^()（）]+)[)）]", cell)
    if m and m.group(1).strip() in letters:
        return m.group(1).strip()
    for cid, letter in letters.items():
        if re.match(rf"(?:{re.escape(letter)}\b|\$H_\{{{re.escape(letter)}\}}\$)", cell):
            return cid
    return None


def _math_cell(text: str) -> str | None:
    m = re.fullmatch(r"\$(.*)\$", text.strip(), re.S)
    return _squash(m.group(1)) if m else None


_DECIMAL = re.compile(r"(?<![\w.])-?(?:\d+\.\d+(?:e-?\d+)?|\d+e-?\d+)(?![\w.])")
_NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?(?![\w.])")
_UNIT = re.compile(r"\\\s*\\mathrm\{[^{}]*\}\s*$")
_LHS = {r"\ddot{q}": "qdd", r"\tau": "tau", r"\lambda": "lambda",
        r"\lVert \ddot{q} \rVert": "norm_qdd", r"\lVert \tau \rVert": "norm_tau"}


def _cost_values(s: dict) -> dict[str, list[float | None]]:
    steps = (s.get("steps") or {}).get("norms", {})
    return {"qdd": [e["value"] for e in s["qdd"]], "tau": [e["value"] for e in s["tau"]],
            "lambda": [e["value"] for e in s["lambda"]], "norm_qdd": [s["norms"]["qdd"]],
            "norm_tau": [s["norms"]["tau"]], "cost": [s["cost"]["value"]],
            "steps": [n["value"] for n in steps.values()]}


def _all_values(node) -> Iterable[float]:
    if isinstance(node, dict):
        for k, v in node.items():
            if k == "value" and isinstance(v, (int, float)) and not isinstance(v, bool):
                yield float(v)
            elif isinstance(v, (int, float)) and not isinstance(v, bool) and k in ("qdd", "tau"):
                yield float(v)  # norms
            else:
                yield from _all_values(v)
    elif isinstance(node, list):
        for x in node:
            yield from _all_values(x)


def _formatted(values: Iterable[float | None]) -> set[str]:
    return {number(v, d) for v in values if v is not None for d in (4, 6)}


def check_inline(it: MathItem, results: dict, report: Report) -> list[str]:
    """The inline-math rule of the module docstring."""
    tex = _squash(it.tex)
    if not _DECIMAL.search(tex):
        return []
    report.inline += 1
    sols = results["solutions"]
    scoped = sols.get(it.scope) if it.scope else None
    sides = split_top(tex, "=")
    if scoped is not None and len(sides) == 2:
        lhs = _squash(sides[0])
        letter = _letters(results)[it.scope]
        key = _LHS.get(lhs) or ("cost" if lhs == f"H_{{{letter}}}" else None)
        if key:
            want = [number(v) for v in _cost_values(scoped)[key]]
            got = _NUMBER.findall(_UNIT.sub("", sides[1]))
            if got != want:
                first = next((i for i, (a, b) in enumerate(zip(got, want)) if a != b),
                             min(len(got), len(want)))
                return [f"${lhs} = ...$ of cost {it.scope!r}: expected {want}, found {got} "
                        f"(first difference at entry {first + 1})"]
            return []
    pool = _formatted(v for vals in _cost_values(scoped).values() for v in vals) if scoped \
        else _formatted(_all_values(results))
    bad = [x for x in _DECIMAL.findall(tex) if x not in pool]
    if bad:
        where = f"the values of cost {it.scope!r}" if scoped else "any value in the results"
        return [f"${_shown(tex)}$: {', '.join(bad)} is not {where} (at 4 or 6 digits)"]
    return []


def check_sources(md_path: Path, stem: str, report: Report) -> None:
    """Each built output names the sha256 of this Markdown."""
    sha = hashlib.sha256(md_path.read_bytes()).hexdigest()
    folder = md_path.parent
    pdf = folder / f"{stem}.pdf"
    if not pdf.is_file():
        report.problems.append(Problem(pdf.name, "metadata", "the PDF is missing"))
    else:
        from pypdf import PdfReader
        keywords = str((PdfReader(pdf).metadata or {}).get("/Keywords", ""))
        found = re.search(r"source-sha256:([0-9a-f]{64})", keywords)
        if not found or found.group(1) != sha:
            report.problems.append(Problem(
                pdf.name, "/Keywords", f"expected source-sha256:{sha} (the sha256 of "
                f"{md_path.name}), found {found.group(0) if found else repr(keywords)}: the PDF "
                "was built from another Markdown"))
    for ext in ("html", "tex"):
        path = folder / f"{stem}.{ext}"
        if path.is_file():
            found = re.search(r"source-sha256:([0-9a-f]{64})", path.read_text(encoding="utf-8"))
            if not found or found.group(1) != sha:
                report.problems.append(Problem(
                    path.name, "keywords", f"expected source-sha256:{sha} (the sha256 of "
                    f"{md_path.name}), found {found.group(0) if found else 'none'}"))


_TEX_EQUATION = re.compile(
    r"(?:\\label\{(?P<before>[^}]*)\}\{)?\\begin\{equation\}\s*(?:\\label\{(?P<inside>[^}]*)\})?"
    r"(?P<body>.*?)\\end\{equation\}", re.S)
_TEX_INLINE = re.compile(r"\\\((.*?)\\\)", re.S)
_LVERT = [(re.compile(r"\\left\s*\\lVert"), r"\\lVert"),
          (re.compile(r"\\right\s*\\rVert"), r"\\rVert")]  # as publish.lua writes them


def check_tex(tex_path: Path, md_items: list[MathItem], checker: Checker, report: Report) -> None:
    """The .tex shows the Markdown's display equations with their ids, and its inline math."""
    name = tex_path.name
    text = tex_path.read_text(encoding="utf-8")
    body = text[text.find(r"\begin{document}"):]
    # a longtable repeats its header for continuation pages: keep the first one only
    body = re.sub(r"\\endfirsthead.*?\\endhead", lambda m: "\n" * m.group(0).count("\n"), body,
                  flags=re.S)
    body = _without_contents_lines(body)
    seen = []
    for m in _TEX_EQUATION.finditer(body):
        line = text.count("\n", 0, text.find(r"\begin{document}") + m.start()) + 1
        label = m.group("inside") or m.group("before")
        if not label or not label.startswith("eq:"):
            report.problems.append(Problem(name, f"line {line}",
                                           "equation without a \\label{eq:...}"))
            continue
        eid = label[3:]
        seen.append(eid)
        shown = _ROW_ROOM.sub(r"\\\\", m.group("body").strip())  # publish.lua: room between rows
        boxed = _TEX_BOX.fullmatch(shown)  # publish.lua: set smaller where it is too wide
        shown = boxed.group(1).strip() if boxed else shown
        if shown.startswith("%split\n"):  # publish.lua: a split set as an aligned
            shown = re.sub(r"\\end\{aligned\}$", r"\\end{split}", re.sub(
                r"^\\begin\{aligned\}", r"\\begin{split}", shown[len("%split\n"):]))
        for why in checker.equation(eid, shown):
            report.problems.append(Problem(name, f"eq:{eid} (line {line})", why))
    want = [it.eq_id[3:] for it in md_items if it.kind == "display" and it.eq_id]
    if seen != want:
        first = _first_difference_list(seen, want)
        report.problems.append(Problem(name, "equations", f"expected the Markdown's equation ids "
                                       f"in order, first difference at #{first + 1}: expected "
                                       f"{want[first:first + 1]}, found {seen[first:first + 1]}"))
    # a letter with a combining accent in words (q̇) is math in the .tex (publish.lua): such a
    # symbol alone is left out of both sides
    md_inline = [_normal_math(it.tex) for it in md_items if it.kind == "inline"
                 and not _ACCENTED_LETTER.fullmatch(_normal_math(it.tex))]
    tex_inline = [_normal_math(x) for x in _TEX_INLINE.findall(body)
                  if not _ACCENTED_LETTER.fullmatch(_normal_math(x))]
    if tex_inline != md_inline:
        first = _first_difference_list(tex_inline, md_inline)
        report.problems.append(Problem(name, "inline math", f"expected the Markdown's inline math "
                                       f"in order, first difference at #{first + 1}: expected "
                                       f"{md_inline[first:first + 1]}, found "
                                       f"{tex_inline[first:first + 1]}"))


_ROW_ROOM = re.compile(r"\\\\\[\d+pt\]")
_TEX_BOX = re.compile(r"\\adjustbox\{[^{}]*(?:\{[^{}]*\}[^{}]*)*\}\{\$\\displaystyle (.*)\$\}", re.S)
_ACCENTED_LETTER = re.compile(r"\\d?dot\{[A-Za-z]\}")
_CONTENTS_LINE = re.compile(r"\\addcontentsline\{[^{}]*\}\{[^{}]*\}\{")


def _without_contents_lines(body: str) -> str:
    """The .tex without `\\addcontentsline{toc}{…}{<heading>}`: an unnumbered heading's entry
    of the table of contents, which repeats the heading (its line breaks kept)."""
    out, at = [], 0
    for m in _CONTENTS_LINE.finditer(body):
        if m.start() < at:
            continue
        depth, end = 1, m.end()
        while end < len(body) and depth:
            depth += {"{": 1, "}": -1}.get(body[end], 0) if body[end - 1] != "\\" else 0
            end += 1
        out += [body[at:m.start()], "\n" * body.count("\n", m.start(), end)]
        at = end
    return "".join(out + [body[at:]])


def _normal_math(tex: str) -> str:
    for pattern, repl in _LVERT:
        tex = pattern.sub(repl, tex)
    return _squash(tex)


def _first_difference_list(a: list, b: list) -> int:
    return next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))


# --------------------------------------------------------------------------- entry points

def verify(report_dir: Path, results: dict) -> list[Problem]:
    """Every problem of the report folder (one Markdown per edition) against `results`."""
    return verify_report(report_dir, results).problems


def verify_report(report_dir: Path, results: dict) -> Report:
    report_dir = Path(report_dir)
    report = Report()
    name = results["name"]
    sources = [p for p in [report_dir / f"{name}.md", *sorted(report_dir.glob(f"{name}.*.md"))]
               if p.is_file()]
    if not sources:
        report.problems.append(Problem(str(report_dir), f"{name}.md", "no report Markdown in the "
                                       f"folder (expected {name}.md or {name}.<edition>.md)"))
        return report
    checker = Checker(results)
    for md in sources:
        stem = md.name[:-3]
        items = check_markdown(md, checker, report)
        if (report_dir / f"{stem}.tex").is_file():
            check_tex(report_dir / f"{stem}.tex", items, checker, report)
        check_sources(md, stem, report)
    return report


def verify_folders(folders: list[Path], *, results: Path | None = None) -> int:
    """`derivations verify <report_dir>...`: one line per problem, a summary per folder on
    stderr; 0 when every folder checks, 1 otherwise, 2 for an unreadable results.json."""
    if results is not None and len(folders) != 1:
        raise InputError("--results goes with one report folder", key="--results",
                         accepted="one REPORT_DIR with --results, or folders without it")
    failed = False
    for folder in folders:
        path = results or folder / "results.json"
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise InputError(f"cannot read the results ({exc})", file=str(path),
                             accepted="a results.json written by `python -m derivations "
                                      "results`") from None
        start = time.perf_counter()
        report = verify_report(folder, data)
        for p in report.problems:
            print(p)
        verdict = f"{len(report.problems)} problem(s)" if report.problems else "ok"
        print(f"verify  {time.perf_counter() - start:6.2f} s  {folder}: {report.equations} "
              f"equations, {report.cells} table cells, {report.inline} inline numbers: "
              f"{verdict}", file=sys.stderr)
        failed |= bool(report.problems)
    return 1 if failed else 0
