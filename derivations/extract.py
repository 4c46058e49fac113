"""A draft claims file from a submission: `python -m derivations claims extract <submission>
--assignment <a> [--out <file>]`.

The display equations of a Markdown, LaTeX or plain-text submission (`$$…$$`, `\\[…\\]`,
equation/align environments, a `$…$` that stands alone on its lines or states a relation,
`$a = …$`) are found with the
section each stands in, their lost escapes repaired (`latex.normalize_export`, and what the
homework's export needs besides: a stray `&` in a one-column array, fractions an export broke
into `\\hline`-ruled rows, a `\\frac` whose denominator was lost), split into single relations
(`a = b \\\\ c = d`), and each value is matched to a computed quantity:

* by its value: it equals the quantity (numerically, at random points; λ also in the
  convention without the ½); or, where the value is wrong,
* by its shape and where it stands: the symbol it is assigned to (q̈, τ, λ, M or H, g or G, J,
  C) and the cost of its section (a heading that names the cost's id, its letter, H_A or
  "cost A", or is numbered like the assignment's costs), marked as such in its note.

Names `σ_1 = …` defined beside a value become its `where:`; a capital letter standing for a
parameter (L for l) goes into `symbols:`. Equations matched to nothing are listed at the end,
never guessed. The draft is for a person to review before grading with it.
"""
from __future__ import annotations

import bisect
import hashlib
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import sympy as sp
import yaml

from .claims.case import Case
from .claims.diagnosis import Comparison
from .claims.numeric import DRAWS, at_points, close, real, rng_for
from .claims.values import SCALE_CONVENTIONS
from .claims.written import cost_names, latex_answer, named
from . import budget
from .errors import InputError
from .files import write_atomic
from .latex import (LatexError, matrix_symbol_name, normalize_export, parse_latex,
                    parse_matrix_formula)
from .lines import one_line
from .spec.assignment import load
from .spec.claims import DEFAULT_TOLERANCE, ClaimsFile
from .spec.document import read_bounded
from .symbolic.derivation import derivation

__all__ = ["extract", "find_equations", "repair", "relations", "Equation", "Match"]

MAX_BYTES = 1024 * 1024  # a submission
MAX_EQUATIONS = 2000     # display equations of a submission (the homework's has 60)
MAX_EQUATION = 10_000    # characters of one (the LaTeX reader's bound)
EXTRACT_SECONDS = 300    # matching a submission's equations (the homework's take about 2)
SUFFIXES = (".md", ".tex", ".txt", ".markdown")
LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
# The quantity a symbol on the left names, by its shape: (general form, at the state).
NAMED = {"qddot": ("qdd", "qdd"), "tau": ("tau", "tau"), "lambda": ("lambda", "lambda"),
         "M": ("M_general", "M"), "H": ("M_general", "M"), "g": ("g_general", "g"),
         "G": ("g_general", "g"), "J": ("J_general", "J"), "C": ("C_general", "C"),
         "p": ("p_general", "p")}
COST_QUANTITIES = ("qdd", "tau", "lambda")
GENERAL = ("M_general", "g_general", "C_general", "J_general", "p_general", "Jdot_qd_general")
AT_STATE = ("M", "g", "C", "h", "J", "p", "Jdot_qd")


@dataclass
class Equation:
    """A display equation of the submission: where it stands and its text as written."""
    line: int
    section: str
    text: str


@dataclass
class Match:
    """A value of an equation matched to a quantity."""
    equation: Equation
    latex: str
    quantity: str
    cost: str | None
    how: str                       # "value" or "position"
    where: dict[str, str] = field(default_factory=dict)
    free: list[str] = field(default_factory=list)
    repairs: list[str] = field(default_factory=list)


# ---------------------------------------------------------------- finding the equations

# A heading, matched on a line stripped of its white space (a leading \s* would backtrack
# quadratically on a line of spaces).
_HEADING = re.compile(r"(?:#+\s*(?P<md>.+)|\\(?:sub)*section\*?\{(?P<tex>[^}]*)\}|"
                      r"(?P<num>\$?\s*(?:\\mathbf\{)?\d+\.(?:\}|\s|$|[^\d]).*))$")
_OPENER = re.compile(r"\$\$|\\\[|\\begin\{(?P<env>equation\*?|align\*?|gather\*?|multline\*?)\}")
_INLINE = re.compile(r"(?<![\\$])\$(?!\$)(?P<body>[^$]+?)(?<!\\)\$(?!\$)", re.S)


def find_equations(text: str) -> list[Equation]:
    """The display equations of a submission, in order, with the line and section of each.
    In time linear in the text's length (each scan moves forward only)."""
    displays = _displays(text)
    found = [(start, body) for start, _, body in displays]
    lines = _Lines(text)
    spans = iter(displays)
    span = next(spans, None)
    for m in _INLINE.finditer(text):
        while span is not None and span[1] <= m.start():
            span = next(spans, None)
        if span is not None and span[0] <= m.start() < span[1]:
            continue  # inside a display
        # a $…$ alone on its lines, or one in a sentence that states something: a = …
        body = m.group("body")
        if lines.alone(m.start(), m.end()) or "=" in body or "\\approx" in body:
            found.append((m.start(), m.group("body")))
    found.sort()
    headings = iter(_headings(text))
    heading, section = next(headings, None), ""
    out = []
    for start, body in found:
        line = lines.number(start)
        while heading is not None and heading[0] <= line:
            section, heading = heading[1], next(headings, None)
        out.append(Equation(line, section, body.strip()))
    return out


def _displays(text: str) -> list[tuple[int, int, str]]:
    """(start, end, body) of each `$$…$$`, `\\[…\\]` and equation environment, leftmost first,
    each closed by the first closer after its opener (a body of one character at least). A kind
    of closer that is not found once is not looked for again, so that no part of the text is
    scanned twice for it."""
    out, at, missing = [], 0, set()
    while (m := _OPENER.search(text, at)) is not None:
        closer = {"$$": "$$", "\\[": "\\]"}.get(m.group(), f"\\end{{{m.group('env')}}}")
        end = -1 if closer in missing else text.find(closer, m.end() + 1)
        if end < 0:
            missing.add(closer)
            at = m.start() + 1
            continue
        out.append((m.start(), end + len(closer), text[m.end():end]))
        at = end + len(closer)
    return out


class _Lines:
    """Where the lines of a text start, and whether a span stands alone on its lines."""

    def __init__(self, text: str):
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]
        # the first and the last character of each line that is not white space
        self.first, self.last = [], []
        for start, line in zip(self.starts, text.split("\n")):
            stripped = line.lstrip()
            self.first.append(start + len(line) - len(stripped))
            self.last.append(start + len(line.rstrip()) - 1)

    def number(self, at: int) -> int:
        return bisect.bisect_right(self.starts, at)

    def alone(self, start: int, end: int) -> bool:
        """Whether text[start:end] has nothing but white space before it on its first line
        and after it on its last."""
        return self.first[self.number(start) - 1] >= start and \
            self.last[self.number(end - 1) - 1] < end


def _headings(text: str) -> list[tuple[int, str]]:
    out = []
    for i, line in enumerate(text.splitlines(), start=1):
        m = _HEADING.match(line.strip())
        if m and (m.group("md") or m.group("tex") or m.group("num")):
            heading = (m.group("md") or m.group("tex") or m.group("num")).strip()
            out.append((i, normalize_export(heading)))
    return out


# ---------------------------------------------------------------- repairing and splitting

def repair(text: str) -> tuple[str, list[str]]:
    r"""An equation with the escapes of its export repaired, and what else was repaired.

    >>> repair(r"\left(egin{array}{c} a \ & b \end{array}" "\n" r"ight)")
    ('\\left(\\begin{array}{c} a \\\\ b \\end{array}\\right)', ['a stray & after a row break of a one-column array removed'])
    """
    notes: list[str] = []
    text = normalize_export(text)
    fixed = re.sub(r"(\\begin\{array\}\{c\}.*?\\end\{array\})",
                   lambda m: re.sub(r"\\\\\s*&", r"\\\\", m.group(1)), text, flags=re.S)
    if fixed != text:
        notes.append("a stray & after a row break of a one-column array removed")
    text = fixed
    fixed = _ruled_fractions(text)
    if fixed != text:
        notes.append("fractions broken into \\hline-ruled rows read as \\frac")
    text = fixed
    fixed = _lost_denominators(text)
    if fixed != text:
        notes.append("a \\frac without its denominator read as its numerator")
    return " ".join(fixed.split()), notes


def _ruled_fractions(text: str) -> str:
    """In an array, a row followed by a row `\\hline <number>` is that fraction."""
    def rows(m: re.Match) -> str:
        body = m.group(2)
        if "\\hline" not in body:
            return m.group(0)
        out: list[str] = []
        for row in re.split(r"\\\\", body):
            ruled = re.match(r"\s*\\hline\s*(\d+)\s*$", row)
            if ruled and out:
                out[-1] = f"\\frac{{{out[-1].strip()}}}{{{ruled.group(1)}}}"
            elif row.strip() and row.strip() != "\\hline":
                out.append(row.replace("\\hline", ""))
        return m.group(1) + r" \\ ".join(out) + m.group(3)
    return re.sub(r"(\\begin\{array\}\{[^}]*\})(.*?)(\\end\{array\})", rows, text, flags=re.S)


def _lost_denominators(text: str) -> str:
    """`\\frac{a}` with no second group becomes `{a}`."""
    closing = _closing_braces(text)
    out, i = [], 0
    while True:
        j = text.find("\\frac", i)
        if j < 0:
            out.append(text[i:])
            return "".join(out)
        k = j + len("\\frac")
        first = _group_end(text, k, closing)
        if first is None:
            out.append(text[i:k])
            i = k
            continue
        rest = text[first:].lstrip()
        if rest.startswith("{"):
            out.append(text[i:first])
        else:
            out.append(text[i:j] + text[k:first])
        i = first


def _closing_braces(text: str) -> dict[int, int]:
    """For each { of `text` that is closed (not escaped as \\{), the index after its }: one
    pass, so that finding the groups of many fractions is linear."""
    stack: list[int] = []
    closing: dict[int, int] = {}
    for i, ch in enumerate(text):
        if ch in "{}" and text[i - 1:i] != "\\":
            if ch == "{":
                stack.append(i)
            elif stack:
                closing[stack.pop()] = i + 1
    return closing


def _group_end(text: str, k: int, closing: dict[int, int] | None = None) -> int | None:
    """The end of the {…} group starting at text[k] (after spaces), or None."""
    while k < len(text) and text[k] == " ":
        k += 1
    if k >= len(text) or text[k] != "{":
        return None
    return (closing if closing is not None else _closing_braces(text)).get(k)


def relations(text: str) -> list[str]:
    """The single relations of a display: split at its row breaks outside environments, and
    at the rows of an aligned block; alignment marks dropped."""
    body = text.strip()
    aligned = re.fullmatch(r"\\begin\{(aligned|align\*?|gathered)\}(.*)\\end\{\1\}", body,
                           re.S)
    if aligned:
        body = aligned.group(2)
    parts, depth, start, i = [], 0, 0, 0
    while i < len(body):
        if body.startswith("\\begin{", i):
            depth += 1
        elif body.startswith("\\end{", i):
            depth -= 1
        elif body.startswith("\\\\", i) and depth == 0:
            parts.append(body[start:i])
            start = i + 2
            i += 2
            continue
        i += 1
    parts.append(body[start:])
    out = []
    for part in parts:
        out += _equations_in(part.replace("&=", "=").strip())
    return [p for p in out if p]


_BETWEEN = re.compile(r"\\q?quad|\\text\s*\{\s*(?:and|,)\s*\}|\\;|;|,")


def _equations_in(text: str) -> list[str]:
    """Two or more equations written on one line (a = 1, \\quad b = 2; \\tau_A = (…) and
    \\lambda_A = (…)): split where a separator stands outside every group, the pieces without a
    sign of their own joined back to the equation before them."""
    pieces, depth, start, i = [], 0, 0, 0
    while i < len(text):
        ch = text[i]
        if ch in "{([" or text.startswith("\\begin", i) or text.startswith("\\left", i):
            depth += 1
        elif ch in "})]" or text.startswith("\\end", i) or text.startswith("\\right", i):
            depth -= 1
        if depth == 0:
            m = _BETWEEN.match(text, i)
            if m:
                pieces.append(text[start:i])
                start = i = m.end()
                continue
        i += 1
    pieces.append(text[start:])
    out: list[str] = []
    for piece in pieces:
        piece = piece.strip().strip(",;").strip()
        if not piece:
            continue
        if out and "=" not in piece and "\\approx" not in piece:
            out[-1] = f"{out[-1]}, {piece}"
        else:
            out.append(piece)
    return out


def sides(relation: str) -> list[str]:
    """The sides of a relation, split at its = signs outside groups and environments."""
    out, depth, start = [], 0, 0
    for i, ch in enumerate(relation):
        if ch in "{(" or relation.startswith("\\begin", i):
            depth += 1
        elif ch in "})" or relation.startswith("\\end", i):
            depth -= 1
        elif ch == "=" and depth == 0:
            out.append(relation[start:i].strip())
            start = i + 1
    out.append(relation[start:].strip())
    return out


# ---------------------------------------------------------------- matching

def extract(submission: Path, assignment_path: Path, out: Path | None = None) -> str:
    """The draft claims file (YAML, comments included) for `submission` answering
    `assignment_path`; written to `out` when given."""
    submission = Path(submission)
    if submission.suffix.lower() not in SUFFIXES:
        raise InputError(f"a {submission.suffix or 'file without suffix'} submission",
                         file=str(submission),
                         accepted="Markdown, LaTeX or plain text: " + ", ".join(SUFFIXES))
    raw = read_bounded(submission, str(submission), MAX_BYTES,  # a regular file, bounded
                       what="a submission: a Markdown, LaTeX or plain-text file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start})", file=str(submission)) from None
    d = derivation(load(assignment_path))
    matches, formulas, unmatched, aliases = read_equations(text, Matcher(d), str(submission))
    folder = Path(out).parent if out is not None else Path.cwd()
    draft = render_draft(submission, raw, assignment_path, folder, matches, unmatched,
                         aliases, d, formulas)
    if out is not None:
        write_atomic(Path(out), draft)  # whole, or not at all
    return draft


def read_equations(text: str, matcher: "Matcher", source: str):
    """The submission's equations matched: (values matched, formulas of the method, relations
    matched to neither, aliases used). At most MAX_EQUATIONS equations, each of at most
    MAX_EQUATION characters (a longer one is listed as not matched, unread), all matched within
    EXTRACT_SECONDS (a safety net: the scans are linear). `claims extract` and the intake of a
    class's write-ups read a submission through this one function."""
    equations = find_equations(text)
    if len(equations) > MAX_EQUATIONS:
        raise InputError(f"{len(equations)} display equations", file=source,
                         accepted=f"a submission of at most {MAX_EQUATIONS} display equations")
    try:
        with budget.limit(EXTRACT_SECONDS):
            matches, unmatched = matcher.match_all(equations)
            formulas, unmatched = matcher.formulas(unmatched)
    except budget.OutOfTime:
        raise InputError(f"its equations were not matched within {EXTRACT_SECONDS} s",
                         file=source, accepted="a submission whose equations are read within "
                         "that time (fewer or shorter ones)") from None
    return matches, formulas, unmatched, matcher.aliases_used


class Matcher:
    """The quantities of a derivation, and the equations of a submission matched to them."""

    def __init__(self, d):
        self.d = d
        empty = ClaimsFile("extract", Path(d.assignment.source), {}, {}, (), {})
        self.case = Case(empty, d)
        self.names = dict(self.case.names)
        self.aliases = {}
        for name, symbol in d.assignment.symbols.items():
            upper = name.upper()
            if len(name) == 1 and upper != name and upper not in self.names:
                self.aliases[upper] = name
                self.names[upper] = symbol
        self.aliases_used: dict[str, str] = {}
        self.parameters = frozenset(d.assignment.symbols)
        self.costs = list(d.solutions)
        self.candidates = [(q, c) for c in self.costs for q in (*COST_QUANTITIES, "cost")] + \
            [("tau_of_qdd", None)] + [(q, None) for q in GENERAL + AT_STATE]

    def match_all(self, equations: list[Equation]) -> tuple[list[Match], list[tuple]]:
        """The values matched, and the relations that are no value (the formulas among them
        are found by `formulas`)."""
        defined = self._definitions(equations)
        matches, unmatched = [], []
        for eq in equations:
            if len(eq.text) > MAX_EQUATION:
                unmatched.append((eq, f"(an equation of {len(eq.text)} characters, not read)"))
                continue
            fixed, notes = repair(eq.text)
            for relation in relations(fixed):
                parts = sides(relation)
                if len(parts) >= 2 and _symbol(parts[0]) in defined:
                    continue  # a name such as σ_1, the `where:` of the values that use it
                found = None if len(parts) < 2 else self.match(eq, parts[0], parts[-1], defined, notes)
                if found is None:
                    unmatched.append((eq, relation))
                else:
                    matches.append(found)
        return matches, unmatched

    def formulas(self, unmatched: list[tuple]) -> tuple[list["FormulaMatch"], list[tuple]]:
        """Of the relations matched to no value, the formulas of the method (q̈ = …, λ = …, a
        Lagrangian or objective, a stationarity condition), read in the symbols the problem
        sheet uses (W, J, q̈, p̈, λ; M or H, g or G for a torque cost), and the rest."""
        found, rest = [], []
        for eq, relation in unmatched:
            parts = sides(relation)
            formula = self._formula(eq, parts[0], parts[-1]) if len(parts) >= 2 else None
            if formula is None:
                rest.append((eq, relation))
            else:
                found.append(formula)
        # Formulas of one kind share one context (all its symbols, and every objective or
        # Lagrangian they define), so that a solution is judged at the stationary point of
        # the Lagrangian another formula gives.
        shared: dict[str, dict] = {}
        for f in found:
            shared.setdefault(f.kind, {}).update({w: (w, n, sh, a) for w, n, sh, a in f.symbols})
        # the weight a torque cost's formulas use, where the submission says what it is
        givens = [" ".join(relation.split()) for eq, relation in rest
                  if re.match(r"\s*W\s*=", relation) and self._torque(eq.section)
                  and self._reads(relation, "torque")]
        for f in found:
            f.symbols = tuple(shared[f.kind].values())
            f.given = tuple(givens[:1]) if f.kind == "torque" else ()
        return found, rest

    def _torque(self, section: str) -> bool:
        cost = self._cost_of(section)
        return cost is not None and self.d.solutions[cost].cost.kind == "torque"

    def _reads(self, relation: str, kind: str) -> bool:
        shapes = {n: sh for _, n, sh, _ in method_symbols(self.d.model.dof, self.d.model.p.rows, kind)}
        try:
            return all(parse_matrix_formula(side, shapes).shape == (self.d.model.dof,) * 2
                       for side in sides(relation)[:2])
        except LatexError:
            return False

    def _formula(self, eq: Equation, lhs: str, rhs: str) -> "FormulaMatch | None":
        cost = self._cost_of(eq.section)
        torque = cost is not None and self.d.solutions[cost].cost.kind == "torque"
        applied = re.fullmatch(r"\s*(?:[A-Za-z]|\\mathcal\{[A-Z]\})\s*\([^()]*\)\s*", lhs)
        lhs = re.sub(r"\s*\([^()]*\)\s*$", "", lhs.strip()) if applied else lhs.strip()
        for kind in (("torque", "weighted") if torque else ("weighted",)):
            symbols = method_symbols(self.d.model.dof, self.d.model.p.rows, kind)
            shapes = {name: shape for _, name, shape, _ in symbols}
            if applied and shapes.get(lhs) not in (None, (1, 1)) and "\\lambda" in rhs:
                lhs = "L"    # G(q, λ) = …: a Lagrangian named like the gravity torques G
            try:
                name = matrix_symbol_name(lhs)
            except LatexError:
                name = None
            if name is not None and name not in shapes and re.fullmatch(r"[A-Z]|mathcal\{[A-Z]\}",
                                                                        name):
                shapes[name] = (1, 1)      # an objective or a Lagrangian the formula defines
            elif name is not None and shapes.get(name) not in (None, (1, 1)) and \
                    name not in ("qddot", "lambda", "tau"):
                continue                   # W = I, M = …: a weight or a value, not the method
            try:
                left = parse_matrix_formula(lhs, shapes)
                right = parse_matrix_formula(rhs, shapes)
            except LatexError:
                continue
            used = left.symbols() | right.symbols()
            if not used & {"lambda", "qddot", "J", "W"}:
                continue
            defines = left.op == "sym" and left.shape == (1, 1) and "qddot" in used
            solves = name in ("qddot", "lambda")
            stationary = right.op == "num" and "lambda" in used
            if not (defines or solves or stationary):
                continue
            own = list(symbols)
            if name is not None and name in shapes and all(n != name for _, n, _, _ in own):
                own.append((lhs, name, shapes[name], ()))
            return FormulaMatch(eq, lhs, rhs, tuple(own), cost, kind)
        return None

    def _definitions(self, equations: list[Equation]) -> dict[str, str]:
        """Names such as σ_1 that a relation defines (a symbol the model does not name)."""
        out = {}
        for eq in equations:
            if len(eq.text) > MAX_EQUATION:
                continue
            fixed, _ = repair(eq.text)
            for relation in relations(fixed):
                parts = sides(relation)
                name = _symbol(parts[0]) if len(parts) == 2 else None
                if name and re.fullmatch(r"(sigma|alpha|beta|gamma|delta|kappa|mu|nu|xi|"
                                         r"rho|phi|psi|omega)(_\d+)?", name):
                    out[name] = parts[1]
        return out

    def _value(self, latex: str, defined: dict[str, str]):
        """The value of `latex` (its `where:` names, free joint accelerations), or None; its
        units, tuples and transposes read as the judge reads them (claims.written)."""
        latex = latex_answer(latex, self.parameters).latex
        where: dict[str, str] = {}
        for _ in range(len(defined) + 1):
            local = {**self.names, **{n: sp.Dummy(n) for n in where}}
            try:
                value = parse_latex(latex, local)
            except LatexError as exc:
                missing = re.search(r"unknown symbol '([^']+)'", exc.message)
                if missing and missing.group(1) in defined and missing.group(1) not in where:
                    where[missing.group(1)] = defined[missing.group(1)]
                    continue
                return None
            try:
                subs = {local[n]: parse_latex(t, self.names) for n, t in where.items()}
            except LatexError:
                return None
            value = value.xreplace(subs) if subs else value
            matrix = sp.Matrix(value) if isinstance(value, sp.MatrixBase) else \
                sp.Matrix([[value]])
            return matrix, where, latex
        return None

    def match(self, eq: Equation, lhs: str, latex: str, defined: dict, notes: list[str]
              ) -> Match | None:
        parsed = self._value(latex, defined)
        if parsed is None:
            return None
        value, where, read = parsed
        for alias, name in self.aliases.items():
            if re.search(rf"(?<![\\A-Za-z]){alias}(?![A-Za-z])", latex + " ".join(where.values())):
                self.aliases_used[alias] = name
        free = sorted(n for n, s in self.names.items() if s in value.free_symbols
                      and s in self.case.qdd and n in re.findall(r"[A-Za-z_0-9]+", latex))
        named, named_cost = self._named(lhs, value)
        cost = named_cost or self._cost_of(eq.section)
        equal = [c for c in self.candidates if self._equal(value, *c)]
        if equal:
            best = next((c for c in equal if c == (named, cost)), None) or \
                next((c for c in equal if c[0] == named), None) or equal[0]
            return Match(eq, latex, best[0], best[1], "value", where, free, notes)
        if named is None:
            return None
        if named in COST_QUANTITIES and cost is None:
            return None
        q_cost = cost if named in COST_QUANTITIES else None
        computed, _ = self.case.reference.value(named, q_cost)
        if len(computed) != len(value) or (1 not in computed.shape
                                           and computed.shape != value.shape):
            if not (1 in computed.shape and 1 in value.shape):
                return None
        return Match(eq, latex, named, q_cost, "name" if named_cost else "position", where,
                     free, notes)

    def _named(self, lhs: str, value: sp.Matrix) -> tuple[str | None, str | None]:
        """The quantity the left side names (q̈, τ, λ, M, …, general if the value has q in it),
        and the cost its subscript names (\\tau_A, \\lambda_{D}), if it names one."""
        found = named(lhs, self.costs)
        if found is None:
            name = _symbol(lhs)
            if name not in NAMED:
                return None, None
            quantity, cost = name, None
        else:
            quantity, cost = found.quantity, found.cost
            if found.entry is not None:
                return None, None   # one entry, not the quantity
            quantity = {"qdd": "qddot"}.get(quantity, quantity)
        if quantity not in NAMED:
            return None, None
        general, at_state = NAMED[quantity]
        if general in COST_QUANTITIES:
            return general, cost
        return (general if value.free_symbols & set(self.d.model.q) else at_state), None

    def _cost_of(self, section: str) -> str | None:
        """The cost a section is about: its id named in it (joint, torque, ...), its letter
        (H_A, cost B), or its number (as the assignment orders the costs)."""
        for cost in self.costs:
            if re.search(rf"(?<![A-Za-z]){re.escape(cost)}(?![A-Za-z])", section, re.I):
                return cost
        letter = re.search(r"(?:H_\{?|\bcost\s+)([A-Za-z])(?![A-Za-z])", section, re.I)
        letters = cost_names(self.costs)
        if letter and letter.group(1).upper() in letters:
            return letters[letter.group(1).upper()]
        number = re.match(r"\$?\s*(?:\\mathbf\{)?(\d+)\.", section)
        if number and 1 <= int(number.group(1)) <= len(self.costs):
            return self.costs[int(number.group(1)) - 1]
        return None

    def _equal(self, value: sp.Matrix, quantity: str, cost: str | None) -> bool:
        """Whether `value` is the computed quantity: at random points where it is written in
        the symbols, at the parameter values to 3 significant figures where it is written in
        numbers (or decimals); λ also in the convention without the ½."""
        computed, allowed = self.case.reference.value(quantity, cost)
        if len(computed) != len(value) or not value.free_symbols <= allowed:
            return False
        if computed.shape != value.shape:
            if not (1 in computed.shape and 1 in value.shape):
                return False
            value = value.reshape(*computed.shape)
        params = set(self.case.params)
        values = self.d.assignment.values
        if value.free_symbols & params or not (computed.free_symbols & params
                                               or _has_decimals(value)):
            return self._equal_symbolic(value, computed, allowed, quantity, cost)
        fixed = {p: v for p, v in values.items() if p not in value.free_symbols}
        target = computed.xreplace(fixed)
        free = sorted((target.free_symbols | value.free_symbols) & allowed, key=str)
        rng = rng_for(f"{quantity}.{cost}")
        points = [self.case.point(free, rng) for _ in range(DRAWS)] if free else [[]]
        try:
            got = real(at_points(value, free, points))
            want = np.array([real(self.case.reference.evaluate(
                ("extract-n", quantity, cost), target, free)(p)).ravel() for p in points])
        except (TypeError, ValueError, ZeroDivisionError):
            return False
        if not (np.all(np.isfinite(got)) and np.all(np.isfinite(want))):
            return False
        for k in (1, SCALE_CONVENTIONS.get(quantity)):
            if k is not None and Comparison(value, target, got, k * want,
                                            tolerance=DEFAULT_TOLERANCE).agree(
                    got, k * want).all():
                return True
        return False

    def _equal_symbolic(self, value, computed, allowed, quantity, cost) -> bool:
        symbols = sorted(allowed, key=str)
        rng = rng_for(f"{quantity}.{cost}")
        points = [self.case.point(symbols, rng) for _ in range(DRAWS)]
        from .claims.numeric import evaluator
        f_value = evaluator(value, symbols)
        f_computed = self.case.reference.evaluate(("extract", quantity, cost), computed,
                                                  symbols)
        try:
            got = [real(f_value(p)) for p in points]
            want = [real(f_computed(p)) for p in points]
        except (TypeError, ValueError, ZeroDivisionError):
            return False
        if not all(np.all(np.isfinite(g)) for g in got):
            return False
        return any(k is not None and all(close(g, k * w) for g, w in zip(got, want))
                   for k in (1, SCALE_CONVENTIONS.get(quantity)))


@dataclass
class FormulaMatch:
    """A formula of the method found in the submission, with the symbols it is read in."""
    equation: Equation
    lhs: str
    rhs: str
    symbols: tuple           # (as written, canonical name, shape, assumptions)
    cost: str | None = None
    kind: str = "weighted"   # the method's symbols it is read in (method_symbols)

    given: tuple = ()

    def context(self) -> dict:
        out = {"symbols": {w: ({"shape": list(sh), "assume": list(a)} if a else
                               {"shape": list(sh)}) for w, _, sh, a in self.symbols}}
        if self.given:
            out["given"] = list(self.given)
        return out


def method_symbols(n: int, m: int, kind: str = "weighted") -> list[tuple]:
    """The symbols of the method as the problem sheet writes them: (as written, canonical
    name, shape, assumptions), for an arm of n joints and a task of m rows and a cost on q̈
    (`weighted`) or on τ (`torque`)."""
    out = [("W", "W", (n, n), ("symmetric", "positive_definite")),
           ("J", "J", (m, n), ("full_row_rank",)),
           ("\\ddot{q}", "qddot", (n, 1), ()), ("\\ddot{p}", "pddot", (m, 1), ()),
           ("\\lambda", "lambda", (m, 1), ()), ("I", "I", (n, n), ())]
    if kind == "torque":
        out += [("H", "H", (n, n), ("symmetric", "positive_definite")),
                ("M", "M", (n, n), ("symmetric", "positive_definite")),
                ("G", "G", (n, 1), ()), ("g", "g", (n, 1), ()), ("h", "h", (n, 1), ())]
    return out


def _has_decimals(value: sp.Matrix) -> bool:
    return any(e.atoms(sp.Rational) and any(r.q != 1 and (r.q % 2 == 0 or r.q % 5 == 0)
                                             for r in e.atoms(sp.Rational)) for e in value)


def _symbol(lhs: str) -> str | None:
    """The canonical name of a left side that is one symbol (or a symbol applied to its
    arguments, H(q)); None otherwise."""
    from .latex import matrix_symbol_name
    head = re.sub(r"\s*\(.*\)\s*$", "", lhs.strip())
    try:
        return matrix_symbol_name(head)
    except LatexError:
        return None


# ---------------------------------------------------------------- the draft

def render_draft(submission: Path, raw: bytes, assignment: Path, folder: Path,
                 matches: list[Match], unmatched: list[tuple], aliases: dict[str, str], d,
                 formulas: list[FormulaMatch] = ()) -> str:
    """The draft claims file: the matched values as claims, the rest listed as comments."""
    ids: dict[str, int] = {}
    claims = []
    for m in matches:
        base = f"{m.cost}.{m.quantity}" if m.cost else f"model.{m.quantity}"
        ids[base] = ids.get(base, 0) + 1
        cid = base if ids[base] == 1 else f"{base}.{ids[base]}"
        what = f"the computed {m.quantity}" + (f" of the cost {m.cost}" if m.cost else "")
        how = (f"matched by value: equals {what}" if m.how == "value" else
               f"matched by name (the symbol it is assigned to names the cost), not by "
               f"value: it differs from {what}" if m.how == "name" else
               f"matched by position (the symbol it is assigned to and its section), not by "
               f"value: it differs from {what}")
        note = f"line {m.equation.line}: {how}" + "".join(f"; {r}" for r in m.repairs)
        claim = {"id": cid, "quantity": m.quantity}
        if m.cost:
            claim["cost"] = m.cost
        if m.equation.section:
            claim["section"] = m.equation.section
        if m.free:
            claim["free"] = m.free
        claim["latex"] = m.latex
        if m.where:
            claim["where"] = {name: {"latex": text} for name, text in m.where.items()}
        claim["note"] = note
        claims.append(claim)
    for k, f in enumerate(formulas, start=1):
        claim = {"id": f"method.formula{k}", "kind": "formula"}
        if f.equation.section:
            claim["section"] = f.equation.section
        claim.update(lhs=f.lhs, rhs=f.rhs, context=f.context(),
                     note=f"line {f.equation.line}: a formula of the method, read in the "
                          "problem sheet's symbols")
        claims.append(claim)
    relative = os.path.relpath(Path(assignment).resolve(), Path(folder).resolve())
    data = {"assignment": relative,
            "submission": {"file": _name(submission), "sha256": hashlib.sha256(raw).hexdigest()}}
    if aliases:
        data["symbols"] = dict(sorted(aliases.items()))
    data["claims"] = claims
    found = sorted({(m.quantity, m.cost) for m in matches}, key=str)
    head = [comment(f"Draft claims extracted from {_name(submission)} by `python -m derivations "
                    "claims extract`: review every claim"),
            comment(f"(its note says how it was matched) before judging with it. "
                    f"{len(matches)} values matched ({sum(m.how == 'value' for m in matches)} "
                    f"by value), {len(formulas)} formulas of the method, "
                    f"{len(unmatched)} relations not matched (listed at the end)."),
            comment("Quantities found: " + ", ".join(f"{q}" + (f" ({c})" if c else "")
                                                      for q, c in found))]
    body = yaml.safe_dump(data, allow_unicode=True, sort_keys=False, width=100)
    tail = ["", comment("Display equations matched to no computed quantity (line: relation):")]
    tail += [comment(f"  {eq.line}: {one_line(relation)[:200]}") for eq, relation in unmatched]
    return "\n".join(head) + "\n" + body + "\n".join(tail) + "\n"


# What a YAML stream may hold (YAML 1.1's printable characters), besides its line breaks.
_YAML_UNPRINTABLE = re.compile("[^\x09\x20-\x7e\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _name(path: Path) -> str:
    """A file's name as text (the bytes of a name that is not UTF-8 as \\xNN)."""
    return os.fsencode(path.name).decode("utf-8", "backslashreplace")


def comment(text: str) -> str:
    """Any text (a file name, a relation of the submission) as one YAML comment line: on one
    line (lines.one_line: a line break in a file name cannot start a key of the draft), with
    only the characters YAML accepts."""
    return "# " + _YAML_UNPRINTABLE.sub("", one_line(text))
