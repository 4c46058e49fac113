"""The claims file (data/<name>_claims.yaml; its header comment is the schema), read and validated
once into an immutable description of what a submission states.

Every error is one InputError naming the file, the key path (``claims[3].context.symbols.W.shape``),
its line and what would be accepted; ``ClaimsFile.error`` makes the same for what only the
derivation can tell (an unknown cost, a symbol the assignment lacks).

>>> from derivations.paths import DATA
>>> claims = read(DATA / "homework_claims.yaml")
>>> formula = claims.claims[1]
>>> formula.id, formula.kind, formula.context.symbols[0].shape
('analysis.pdot', 'formula', (2, 1))
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, ClassVar, Mapping

import yaml

from ..errors import InputError
from ..latex import LatexError, matrix_symbol_name
from .document import read_document

__all__ = ["read", "ClaimsFile", "Claim", "ValueClaim", "DefinitionClaim", "FormulaClaim",
           "Statement", "Context", "ContextSymbol", "Where", "Slip", "NotationSlip", "Tolerance",
           "KINDS", "QUANTITIES", "quantity_shape", "ASSUMPTIONS", "SLIP_KINDS", "SLIP_STEPS",
           "DEFAULT_TOLERANCE"]

TOP_KEYS = {"assignment", "submission", "symbols", "sections", "claims", "notation", "variant",
            "rtol", "sigfigs"}
KINDS = ("value", "definition", "formula", "statement")
ID_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}\Z")  # \Z: no newline after it
COMMON_KEYS = {"id", "section", "kind", "export", "line", "note", "remark", "slip"}
KIND_KEYS = {  # kind -> (allowed keys, required keys), besides COMMON_KEYS
    "value": ({"quantity", "cost", "latex", "answer", "free", "where", "rtol", "sigfigs"},
              {"quantity"}),
    "definition": ({"cost", "lhs", "rhs", "latex", "context"}, {"cost", "rhs", "context"}),
    "formula": ({"latex", "lhs", "rhs", "context"}, {"lhs", "rhs", "context"}),
    "statement": ({"text", "original", "latex", "verdict", "reason", "reason_zh", "corrected",
                   "corrected_zh"}, {"text", "verdict", "reason"}),
}
TEXT_KEYS = ("section", "latex", "lhs", "rhs", "text", "reason", "reason_zh", "export",
             "corrected", "corrected_zh", "quantity", "cost")
# A wrong claim may say what kind of slip it is and at which step of the derivation it enters
# (optional; the report's corrections show it): `slip: {kind: ..., step: ..., row: 3}`.
SLIP_KINDS = ("arithmetic", "lost_denominator", "missing_inverse", "wrong_variable",
              "wrong_quantity", "wording", "interpretation")
SLIP_STEPS = ("kinematics", "definition", "weight", "expansion", "stationarity", "lambda",
              "qdd", "tau")
SLIP_KEYS = {"kind", "step", "row"}
# `notation:` lists the submission's notational slips: what it writes, what it means, what the
# report writes instead, and the claims where it stands.
NOTATION_KEYS = {"written", "meant", "meant_zh", "here", "claims", "convention"}
# `submission:` names the transcribed file and, optionally, its author (shown on the report).
SUBMISSION_KEYS = {"file", "sha256", "language", "student"}
CONTEXT_KEYS = {"symbols", "given"}
CONTEXT_SYMBOL_KEYS = {"shape", "assume", "is"}
ASSUMPTIONS = {"symmetric", "positive_definite", "full_row_rank"}
# The quantities a value claim may state, and whether each needs a cost (in this order in messages).
QUANTITIES: Mapping[str, bool] = MappingProxyType({
    "qdd": True, "tau": True, "lambda": True, "cost": True,
    "M_general": False, "g_general": False, "C_general": False, "J_general": False,
    "p_general": False, "Jdot_qd_general": False, "tau_of_qdd": False,
    "M": False, "g": False, "C": False, "h": False, "J": False, "p": False, "Jdot_qd": False,
})



def quantity_shape(quantity: str, joints: int, rows: int, tip: int) -> tuple[int, int]:
    """The shape of a quantity (of QUANTITIES) of an arm of `joints` joints and a task of
    `rows` rows, `tip` of them the tip's or tool point's (the others a spatial arm's angular
    rows).

    >>> quantity_shape("J_general", 3, 2, 2), quantity_shape("lambda", 4, 3, 2)
    ((2, 3), (3, 1))
    """
    n, m = joints, rows
    return {"qdd": (n, 1), "tau": (n, 1), "lambda": (m, 1), "cost": (1, 1), "M": (n, n),
            "C": (n, n), "g": (n, 1), "h": (n, 1), "J": (m, n), "p": (tip, 1),
            "Jdot_qd": (m, 1), "tau_of_qdd": (n, 1)}[quantity.removesuffix("_general")]


_NO_WHERE: Mapping[str, "Where"] = MappingProxyType({})
MAX_ANSWER_ENTRIES = 400       # entries of an `answer:` matrix
MAX_SIGFIGS = 15               # what a double holds
MAX_CLAIMS = 500               # claims in a file (the homework's transcription has 50)


@dataclass(frozen=True)
class Tolerance:
    """How close a numeric answer must come: `sigfigs` significant figures (at most half a unit
    in the last of them off), or a relative error of at most `rtol`."""
    sigfigs: int | None = None
    rtol: float | None = None

    def bound(self, value: float) -> float:
        """The largest error allowed in an entry whose computed value is `value` (not 0)."""
        size = abs(value)
        if self.rtol is not None:
            return self.rtol * size
        return 0.5 * 10.0 ** (math.floor(math.log10(size)) - self.sigfigs + 1)

    @property
    def key(self) -> str:
        return "rtol" if self.rtol is not None else "sigfigs"


DEFAULT_TOLERANCE = Tolerance(sigfigs=3)  # of a numeric answer, unless the file or claim says


# ---------------------------------------------------------------- the description

@dataclass(frozen=True)
class ContextSymbol:
    """One symbol of a formula's context, as ``symbols:`` declares it."""
    written: str                   # as the file writes it: '\ddot{q}'
    name: str                      # canonical, as the matrix parser names it: 'qddot'
    shape: tuple[int, int]
    assume: tuple[str, ...] = ()   # of ASSUMPTIONS
    meaning: str = ""              # the file's `is:`, for a reader


@dataclass(frozen=True)
class Context:
    """What each symbol of a formula or cost definition is, and the equations imposed on it."""
    symbols: tuple[ContextSymbol, ...]
    given: tuple[str, ...]         # equations such as '\dot{q} = 0', as written
    key: str                       # contexts written alike (key order aside) share this key


@dataclass(frozen=True)
class Where:
    """A name a value uses (``\\sigma_1``), with its own LaTeX."""
    latex: str
    export: str = ""


@dataclass(frozen=True, kw_only=True)
class Claim:
    """What every claim has; `index` is its place in the file's list (for error locations)."""
    kind: ClassVar[str]
    index: int
    id: str
    section: str                   # the submission's heading
    export: str = ""               # the passage as the submission's export has it
    lines: tuple[int, int] | None = None  # where it stands in the submission: first, last line
    note: str = ""
    remark: str = ""
    slip: "Slip | None" = None     # what kind of slip a wrong claim is, where it enters

    @property
    def claimed(self) -> str:
        """The claim as the submission wrote it (its LaTeX, or a statement's text)."""
        raise NotImplementedError


@dataclass(frozen=True, kw_only=True)
class ValueClaim(Claim):
    """A value (q̈, τ, λ of a cost; M(q), g(q), …) in the submission's LaTeX (`latex`), or in
    plain linear syntax, entry by entry (`answer`: rows of the texts as written, decimals
    included)."""
    kind: ClassVar[str] = "value"
    quantity: str                  # of QUANTITIES
    latex: str = ""
    answer: tuple[tuple[str, ...], ...] | None = None
    cost: str | None = None        # for the quantities that need one
    free: tuple[str, ...] = ()     # names left symbolic: the joint accelerations of tau_of_qdd
    where: Mapping[str, Where] = field(default_factory=lambda: _NO_WHERE)
    tolerance: Tolerance | None = None  # of a numeric answer; None: the file's, or the default

    @property
    def claimed(self) -> str:
        if self.answer is None:
            return self.latex
        rows = ["[" + ", ".join(row) + "]" for row in self.answer]
        return rows[0] if len(rows) == 1 else "[" + ", ".join(rows) + "]"


@dataclass(frozen=True, kw_only=True)
class DefinitionClaim(Claim):
    """A cost as the submission defines it: `rhs` in the symbols of `context`."""
    kind: ClassVar[str] = "definition"
    cost: str
    rhs: str
    context: Context
    lhs: str = ""
    latex: str = ""

    @property
    def claimed(self) -> str:
        return self.latex


@dataclass(frozen=True, kw_only=True)
class FormulaClaim(Claim):
    """An equation of the method, lhs = rhs, in the symbols of `context`."""
    kind: ClassVar[str] = "formula"
    lhs: str
    rhs: str
    context: Context
    latex: str = ""                # as written, when it differs from lhs = rhs

    @property
    def claimed(self) -> str:
        return self.latex or f"{self.lhs} = {self.rhs}"


@dataclass(frozen=True, kw_only=True)
class Statement(Claim):
    """Prose, judged by the author of the claims file: the verdict and its reason."""
    kind: ClassVar[str] = "statement"
    text: str                      # in English
    verdict: str                   # correct | wrong
    reason: str
    reason_zh: str = ""
    original: str = ""             # in the submission's own words
    latex: str = ""                # its formula, where it has one
    corrected: str = ""            # a wrong statement as it should read (text, $…$ math)
    corrected_zh: str = ""

    @property
    def claimed(self) -> str:
        return self.text


@dataclass(frozen=True)
class Slip:
    """What kind of slip a wrong claim is (of SLIP_KINDS) and the step of the derivation it
    enters at (of SLIP_STEPS; `row`, from 1, for a vector's entry)."""
    kind: str
    step: str
    row: int | None = None


@dataclass(frozen=True)
class NotationSlip:
    """A symbol the submission writes for something else: `written` and `here` are LaTeX,
    `meant` (and `meant_zh`) text; `claims` the ids of the claims where it stands."""
    written: str
    meant: str
    here: str
    meant_zh: str = ""
    claims: tuple[str, ...] = ()
    convention: bool = False       # another convention, not a slip (shown, not counted)


@dataclass(frozen=True)
class ClaimsFile:
    """A claims file, validated: the assignment it answers and every claim."""
    source: str                    # the path as given
    assignment_path: Path          # relative to the working folder
    symbols: Mapping[str, str]     # a name in the submission -> a symbol of the assignment
    sections: Mapping[str, str]    # a heading of the submission -> its English title
    claims: tuple[Claim, ...]
    lines: Mapping[str, int] = field(repr=False)  # key path -> line
    notation: tuple[NotationSlip, ...] = ()
    tolerance: Tolerance = DEFAULT_TOLERANCE  # of numeric answers without one of their own
    variant: str | None = None     # the variant of the assignment the submission answers
    submission: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))  # file, …, student

    def error(self, claim: Claim | None, key: str, message: str, accepted: str | None = None
              ) -> InputError:
        """An InputError at `key` of `claim` (or, without one, at the top-level `key`)."""
        return _error(self.source, self.lines, None if claim is None else claim.index,
                      None if claim is None else claim.id, key, message, accepted)


# ---------------------------------------------------------------- reading

def read(path: str | Path) -> ClaimsFile:
    """Read and validate a claims file; raises InputError (file, key, line) for a bad one."""
    source = str(path)
    # syntax errors, the line of every key, and the scalars as written (answers' decimals)
    written, lines, _, text = read_document(Path(path), source)
    # The data itself through PyYAML's own loader, which resolves merge keys (<<: *anchor).
    try:
        data = yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:  # e.g. a merge key (<<) whose value is not a mapping
        mark = exc.problem_mark or exc.context_mark
        raise InputError(f"YAML error: {exc.problem}", file=source,
                         line=mark.line + 1 if mark else None,
                         accepted="merge keys (<<) whose value is a mapping or a list of "
                                  "mappings") from None
    except yaml.YAMLError as exc:
        raise InputError("YAML error: " + " ".join(str(exc).split()), file=source) from None
    except ValueError as exc:  # a value PyYAML cannot make, such as the date 2001-02-30
        raise InputError(f"YAML error: {' '.join(str(exc).split())[:200]}", file=source,
                         accepted="plain values (text, numbers, lists, mappings)") from None
    if not isinstance(data, dict):
        raise InputError("expected a mapping with keys " + ", ".join(sorted(TOP_KEYS)), file=source)
    raw_claims = data.get("claims") if isinstance(data.get("claims"), list) else []

    def fail(index: int | None, key: str, message: str, accepted: str | None = None
             ) -> InputError:
        raw = raw_claims[index] if index is not None else None
        cid = raw.get("id") if isinstance(raw, dict) else None
        return _error(source, lines, index, cid, key, message, accepted)

    for key in data:
        if key not in TOP_KEYS:
            raise fail(None, str(key), f"unknown key {key!r}",
                       "keys " + ", ".join(sorted(TOP_KEYS)))
    for key in ("assignment", "claims"):
        if key not in data:
            raise fail(None, key, f"missing key {key!r}", "keys " + ", ".join(sorted(TOP_KEYS)))
    if not isinstance(data["assignment"], str):
        raise fail(None, "assignment", "expected the assignment's path, relative to this file")
    symbols = data.get("symbols") or {}
    if not isinstance(symbols, dict) or not all(isinstance(v, str) for v in symbols.values()):
        raise fail(None, "symbols", "expected a mapping: name in the submission -> symbol",
                   "e.g. {L: l, q_1: q_1, ddq_1: qdd_1}")
    sections = data.get("sections") or {}
    if not isinstance(sections, dict) or not all(isinstance(v, str) for v in sections.values()):
        raise fail(None, "sections", "expected a mapping: a heading of the submission -> "
                   "its English title", 'e.g. {"4. 力矩最小代价": "4. Minimum-torque cost"}')
    if not isinstance(data["claims"], list) or not data["claims"]:
        raise fail(None, "claims", "expected a non-empty list of claims")
    if len(data["claims"]) > MAX_CLAIMS:  # one file must not hold up a class's grading
        raise fail(None, "claims", f"{len(data['claims'])} claims",
                   f"at most {MAX_CLAIMS} claims in a file")
    variant = data.get("variant")
    if variant is not None and not (isinstance(variant, (str, int)) and not isinstance(
            variant, bool) and ID_PATTERN.match(str(variant))):
        raise fail(None, "variant", f"invalid variant {variant!r}",
                   "the variant's id as its handout and index.csv give it, e.g. 42-03")
    tolerance = _tolerance(fail, None, data) or DEFAULT_TOLERANCE
    written_claims = written.get("claims") if isinstance(written, dict) else None
    seen: dict[str, int] = {}
    claims = tuple(_claim(fail, i, raw, seen, _written(written_claims, i))
                   for i, raw in enumerate(data["claims"]))
    notation = _notation(fail, data.get("notation"), seen)
    submission = data.get("submission") or {}
    if not (isinstance(submission, dict) and set(submission) <= SUBMISSION_KEYS
            and all(isinstance(v, str) for v in submission.values())):
        raise fail(None, "submission", "expected a mapping of texts",
                   "keys " + ", ".join(sorted(SUBMISSION_KEYS)))
    return ClaimsFile(source, Path(path).parent / data["assignment"],
                      MappingProxyType({str(k): v for k, v in symbols.items()}),
                      MappingProxyType({str(k): v for k, v in sections.items()}),
                      claims, MappingProxyType(dict(lines)), notation=notation,
                      tolerance=tolerance, variant=None if variant is None else str(variant),
                      submission=MappingProxyType({k: _text(v) for k, v in submission.items()}))


def _written(claims: Any, i: int) -> dict:
    """Claim i as the YAML writes it (numbers as their text), where the file spells it out."""
    if isinstance(claims, list) and i < len(claims) and isinstance(claims[i], dict):
        return claims[i]
    return {}


def _tolerance(fail, i: int | None, data: dict) -> Tolerance | None:
    """The `rtol` or `sigfigs` of the file (i None) or of claim i, if it gives one."""
    if "rtol" in data and "sigfigs" in data:
        raise fail(i, "rtol", "give either rtol or sigfigs, not both",
                   "rtol: a relative error such as 0.001, or sigfigs: a number of significant "
                   "figures such as 3")
    if "sigfigs" in data:
        n = data["sigfigs"]
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_SIGFIGS:
            raise fail(i, "sigfigs", f"invalid sigfigs {n!r}",
                       f"a whole number of significant figures from 1 to {MAX_SIGFIGS}")
        return Tolerance(sigfigs=n)
    if "rtol" in data:
        r = data["rtol"]
        if isinstance(r, str):
            try:
                r = float(r)
            except ValueError:
                pass
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not 0 < r < 1:
            raise fail(i, "rtol", f"invalid rtol {data['rtol']!r}",
                       "a relative error between 0 and 1, such as 0.001")
        return Tolerance(rtol=float(r))
    return None


def _answer(fail, i: int, value: Any, written: Any) -> tuple[tuple[str, ...], ...]:
    """An `answer:` as rows of entry texts: one expression, a list (a column) or a list of
    rows; numbers keep the text they are written with (their significant figures)."""
    accepted = ("an expression such as \"sqrt(2)*l*m*(27*g-1)/12\", a list of them (a column "
                "vector) or a list of rows (a matrix); numbers such as -0.2357")

    def entry(v: Any, w: Any, key: str) -> str:
        if isinstance(v, bool) or not isinstance(v, (str, int, float)):
            raise fail(i, key, f"expected an expression or a number, got {v!r}", accepted)
        text = w if isinstance(w, str) and not isinstance(v, str) else v
        text = str(text).strip()
        if not text:
            raise fail(i, key, "empty entry", accepted)
        return text

    def parallel(values: list, texts: Any) -> list:
        """The texts as written beside the values (the values where they do not line up)."""
        return texts if isinstance(texts, list) and len(texts) == len(values) else values

    if not isinstance(value, list):
        return ((entry(value, written, "answer"),),)
    if not value:
        raise fail(i, "answer", "an empty list", accepted)
    written = parallel(value, written)
    if all(isinstance(row, list) for row in value):
        width = len(value[0])
        if not width or any(len(row) != width for row in value):
            raise fail(i, "answer", "rows of different lengths", accepted)
        if len(value) * width > MAX_ANSWER_ENTRIES:
            raise fail(i, "answer", f"more than {MAX_ANSWER_ENTRIES} entries", accepted)
        return tuple(tuple(entry(v, w, f"answer[{r}][{c}]")
                           for c, (v, w) in enumerate(zip(row, parallel(row, texts))))
                     for r, (row, texts) in enumerate(zip(value, written)))
    if any(isinstance(row, list) for row in value):
        raise fail(i, "answer", "a list mixing entries and rows", accepted)
    if len(value) > MAX_ANSWER_ENTRIES:
        raise fail(i, "answer", f"more than {MAX_ANSWER_ENTRIES} entries", accepted)
    return tuple((entry(v, w, f"answer[{r}]"),) for r, (v, w) in enumerate(zip(value, written)))


def _notation(fail, raw: Any, ids: dict[str, int]) -> tuple[NotationSlip, ...]:
    if raw is None:
        return ()
    if not isinstance(raw, list):
        raise fail(None, "notation", "expected a list of {written, meant, here, ...}")
    out = []
    for i, entry in enumerate(raw):
        key = f"notation[{i}]"
        if not isinstance(entry, dict):
            raise fail(None, key, "expected {written: <LaTeX>, meant: <text>, here: <LaTeX>}")
        for k in entry:
            if k not in NOTATION_KEYS:
                raise fail(None, f"{key}.{k}", f"unknown key {k!r}",
                           "keys " + ", ".join(sorted(NOTATION_KEYS)))
        for k in ("written", "meant", "here"):
            if not isinstance(entry.get(k), str) or not entry[k].strip():
                raise fail(None, f"{key}.{k}" if k in entry else key, f"missing key {k!r}"
                           if k not in entry else f"expected text for {k!r}",
                           "written (LaTeX as the submission writes it), meant (text), here "
                           "(LaTeX as the report writes it)")
        if "meant_zh" in entry and not isinstance(entry["meant_zh"], str):
            raise fail(None, f"{key}.meant_zh", "expected text")
        claims = entry.get("claims", [])
        if not isinstance(claims, list) or not all(isinstance(c, str) for c in claims):
            raise fail(None, f"{key}.claims", "expected a list of claim ids")
        unknown = [c for c in claims if c not in ids]
        if unknown:
            raise fail(None, f"{key}.claims", f"unknown claim id {unknown[0]!r}",
                       "ids of the claims of this file")
        convention = entry.get("convention", False)
        if not isinstance(convention, bool):
            raise fail(None, f"{key}.convention", "expected true or false",
                       "true where the submission follows another convention than the "
                       "report's (shown beside the report's, not counted as a slip)")
        out.append(NotationSlip(entry["written"], entry["meant"], entry["here"],
                                entry.get("meant_zh", ""), tuple(claims), convention))
    return tuple(out)


def _slip(fail, i: int, raw: Any) -> Slip | None:
    if raw is None:
        return None
    accepted = ("{kind: <" + "|".join(SLIP_KINDS) + ">, step: <" + "|".join(SLIP_STEPS)
                + ">, row: <a vector's entry, from 1>}")
    if not isinstance(raw, dict) or not set(raw) <= SLIP_KEYS:
        raise fail(i, "slip", "expected a mapping with kind, step and optionally row", accepted)
    if raw.get("kind") not in SLIP_KINDS:
        raise fail(i, "slip.kind", f"unknown kind of slip {raw.get('kind')!r}",
                   ", ".join(SLIP_KINDS))
    if raw.get("step") not in SLIP_STEPS:
        raise fail(i, "slip.step", f"unknown step {raw.get('step')!r}", ", ".join(SLIP_STEPS))
    row = raw.get("row")
    if row is not None and (not isinstance(row, int) or isinstance(row, bool) or row < 1):
        raise fail(i, "slip.row", f"invalid row {row!r}", "an entry of a vector, from 1")
    return Slip(raw["kind"], raw["step"], row)


def _error(source: str, lines: Mapping[str, int], index: int | None, cid: Any, key: str,
           message: str, accepted: str | None) -> InputError:
    path = f"claims[{index}].{key}" if index is not None else key
    path = path.rstrip(".")
    line, up = lines.get(path), path
    while line is None and ("." in up or "[" in up):  # the nearest key the file spells out
        up = up.rsplit(".", 1)[0] if "." in up else up.rsplit("[", 1)[0]
        line = lines.get(up)
    if index is not None and cid:
        message = f"claim {cid!r}: {message}"
    return InputError(message, file=source, key=path, line=line, accepted=accepted)


def _claim(fail, i: int, claim: Any, seen: dict[str, int], written: dict) -> Claim:
    if not isinstance(claim, dict):
        raise fail(i, "", "a claim must be a mapping with id, kind (or quantity), ...")
    cid = claim.get("id")
    if not isinstance(cid, str) or not ID_PATTERN.match(cid):
        raise fail(i, "id", f"missing or invalid id {cid!r}",
                   "a unique id of letters, digits, '_', '-' and '.', starting with a letter or "
                   "digit, at most 100 characters (it names the claim's column in a grade sheet)")
    if cid in seen:
        raise fail(i, "id", f"duplicate id {cid!r} (first at claims[{seen[cid]}])")
    seen[cid] = i
    # A claim that names a quantity is a value: `kind` may be left out.
    kind = claim.get("kind", "value" if "quantity" in claim else None)
    if kind is None:
        raise fail(i, "", "missing key 'kind'",
                   ", ".join(KINDS) + " (a claim with a quantity is a value without one)")
    if not isinstance(kind, str) or kind not in KINDS:
        raise fail(i, "kind", f"unknown kind {kind!r}", ", ".join(KINDS))
    allowed, required = KIND_KEYS[kind]
    allowed = allowed | COMMON_KEYS
    for key in claim:
        if key not in allowed:
            raise fail(i, key, f"unknown key {key!r} for a {kind} claim",
                       "keys " + ", ".join(sorted(allowed)))
    for key in sorted(required):
        if key not in claim:
            raise fail(i, "", f"missing key {key!r} for a {kind} claim",
                       "keys " + ", ".join(sorted(allowed)))
    for key in TEXT_KEYS:
        if key in claim and not isinstance(claim[key], str):
            raise fail(i, key, f"expected text, got {type(claim[key]).__name__}")
    common = dict(index=i, id=cid, section=claim.get("section", ""),
                  export=claim.get("export", ""), lines=_lines(fail, i, claim.get("line")),
                  note=_text(claim.get("note")), remark=_text(claim.get("remark")),
                  slip=_slip(fail, i, claim.get("slip")))
    if kind == "value":
        quantity = claim["quantity"]
        if not isinstance(quantity, str) or quantity not in QUANTITIES:
            raise fail(i, "quantity", f"unknown quantity {quantity!r}", ", ".join(QUANTITIES))
        needs_cost = QUANTITIES[quantity]
        if needs_cost and "cost" not in claim:
            raise fail(i, "", f"quantity {quantity!r} needs a cost")
        if not needs_cost and "cost" in claim:
            raise fail(i, "cost", f"quantity {quantity!r} takes no cost")
        where = claim.get("where", {})
        if not isinstance(where, dict) or not all(
                isinstance(w, dict) and isinstance(w.get("latex"), str)
                and set(w) <= {"latex", "export"} for w in where.values()):
            raise fail(i, "where", "expected a mapping name -> {latex: ..., export: ...}")
        free = claim.get("free", [])
        if not isinstance(free, list) or not all(isinstance(f, str) for f in free):
            raise fail(i, "free", "expected a list of names", "e.g. [ddq_1, ddq_2, ddq_3]")
        if ("latex" in claim) == ("answer" in claim):
            raise fail(i, "", "a value claim gives its value once: latex (the submission's "
                       "LaTeX) or answer (plain syntax, or numbers)" +
                       (", not both" if "latex" in claim else ""), "keys latex or answer")
        answer = (_answer(fail, i, claim["answer"], written.get("answer"))
                  if "answer" in claim else None)
        return ValueClaim(**common, quantity=quantity, latex=claim.get("latex", ""),
                          answer=answer, tolerance=_tolerance(fail, i, claim),
                          cost=claim.get("cost"), free=tuple(free),
                          where=MappingProxyType({
                              str(name): Where(w["latex"], _text(w.get("export")))
                              for name, w in where.items()}))
    if kind == "statement":
        if claim["verdict"] not in ("correct", "wrong"):
            raise fail(i, "verdict", f"unknown verdict {claim['verdict']!r}", "correct, wrong")
        return Statement(**common, text=claim["text"], verdict=claim["verdict"],
                         reason=claim["reason"], reason_zh=claim.get("reason_zh", ""),
                         original=_text(claim.get("original")), latex=claim.get("latex", ""),
                         corrected=claim.get("corrected", ""),
                         corrected_zh=claim.get("corrected_zh", ""))
    context = _context(fail, i, claim["context"])
    if kind == "definition":
        return DefinitionClaim(**common, cost=claim["cost"], rhs=claim["rhs"], context=context,
                               lhs=claim.get("lhs", ""), latex=claim.get("latex", ""))
    return FormulaClaim(**common, lhs=claim["lhs"], rhs=claim["rhs"], context=context,
                        latex=claim.get("latex", ""))


def _lines(fail, i: int, raw: Any) -> tuple[int, int] | None:
    """`line: 17` or `line: [21, 24]`: the lines of the submission the claim stands on."""
    if raw is None:
        return None
    pair = [raw, raw] if isinstance(raw, int) else raw
    if not (isinstance(pair, list) and len(pair) == 2 and all(
            isinstance(n, int) and not isinstance(n, bool) and n >= 1 for n in pair)
            and pair[0] <= pair[1]):
        raise fail(i, "line", f"expected a line number or [first, last], got {raw!r}",
                   "a line of the submission's file, from 1 (line: 17), or the first and the "
                   "last of a passage (line: [21, 24])")
    return (pair[0], pair[1])


def _context(fail, i: int, context: Any) -> Context:
    if not isinstance(context, dict) or "symbols" not in context:
        raise fail(i, "context", "expected a mapping with symbols (and given)")
    for key in context:
        if key not in CONTEXT_KEYS:
            raise fail(i, f"context.{key}", f"unknown key {key!r}",
                       "keys " + ", ".join(sorted(CONTEXT_KEYS)))
    symbols = context["symbols"]
    if not isinstance(symbols, dict) or not symbols:
        raise fail(i, "context.symbols", "expected a mapping of symbols")
    declared = []
    for name, entry in symbols.items():
        key = f"context.symbols.{name}"
        if not isinstance(entry, dict):
            raise fail(i, key, "expected {shape: [rows, cols], assume: [...], is: ...}")
        for k in entry:
            if k not in CONTEXT_SYMBOL_KEYS:
                raise fail(i, f"{key}.{k}", f"unknown key {k!r}",
                           "keys " + ", ".join(sorted(CONTEXT_SYMBOL_KEYS)))
        shape = entry.get("shape")
        if not (isinstance(shape, list) and len(shape) == 2 and all(
                isinstance(s, int) and not isinstance(s, bool) and 1 <= s <= 50 for s in shape)):
            raise fail(i, f"{key}.shape", f"invalid shape {shape!r}", "[rows, cols], e.g. [3, 1]")
        assume = entry.get("assume", [])
        if not isinstance(assume, list) or not set(assume) <= ASSUMPTIONS:
            raise fail(i, f"{key}.assume", f"unknown assumptions {assume!r}",
                       ", ".join(sorted(ASSUMPTIONS)))
        try:
            canonical = matrix_symbol_name(str(name))
        except LatexError as exc:
            raise fail(i, key, f"cannot read the symbol {name!r}: {exc.message}") from None
        declared.append(ContextSymbol(str(name), canonical, (shape[0], shape[1]), tuple(assume),
                                      _text(entry.get("is"))))
    given = context.get("given", [])
    if not isinstance(given, list) or not all(isinstance(g, str) and g.count("=") == 1
                                              for g in given):
        raise fail(i, "context.given", f"invalid given {given!r}",
                   "a list of equations such as '\\dot{q} = 0' or 'W = H^{\\top} H'")
    key = json.dumps(context, sort_keys=True, ensure_ascii=False, default=str)
    return Context(tuple(declared), tuple(given), key)


def _text(value: Any) -> str:
    return "" if value is None else str(value)
