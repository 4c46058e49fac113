"""The answer sheet of a class: `python -m derivations answer-sheet <assignment|variant> --out
<file> [--rubric <file>]` writes a fill-in sheet with one labelled blank per item of the answer
key, as Markdown (`<file>.md`) and as YAML (`<file>.yaml`), from
`templates/<edition>/answer_sheet.md.j2` and `answer_sheet.yaml.j2`; `grade` reads a filled one
back, either form, with no transcription.

A blank is a line `<item> = ` (Markdown) or a key `<item>:` (YAML); the student writes the
answer after it as plain syntax (numbers, `sqrt(2)*l*m/12`, a vector `[a, b, c]`, a matrix
`[[a, b], [c, d]]`, units after a number) or LaTeX between `$…$`. A Markdown answer may go on
over the next lines, up to a blank line. The sheet names its assignment and variant in a
first comment (`<!-- answer-sheet: … -->`, the YAML's `answer_sheet:`), which is how `grade`
knows it; like everything a student hands in, it decides nothing (the roster and the key do).
"""
from __future__ import annotations

import re
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..errors import InputError
from ..notation import cost_letters
from ..paths import TEMPLATES
from ..report.markup import text
from ..report.render import render
from ..spec.assignment import load
from ..spec.chain import POSITION_ROWS, Chain
from ..spec.claims import (DEFAULT_TOLERANCE, ID_PATTERN, ClaimsFile, Context, ContextSymbol,
                           DefinitionClaim, FormulaClaim, Statement, ValueClaim,
                           quantity_shape)
from ..spec.document import read_bounded, read_yaml
from ..claims.written import SHOWN_UNITS, QUANTITY_UNITS, split_relation
from ..variants import ID as VARIANT_ID
from .gradebook import points_text
from .key import AnswerKey
from .rubric import Rubric, read_rubric

__all__ = ["write_sheet", "read_sheet", "is_sheet", "MARKER", "sheet_context"]

MARKER = "answer-sheet:"           # in the Markdown sheet's first comment
YAML_KEY = "answer_sheet"          # the YAML sheet's header key
ANSWERS = "answers"
MAX_BYTES = 512 * 1024
_BLANK = re.compile(r"^\s*(?:[-*]\s+)?`?([A-Za-z_][A-Za-z0-9_]*(?:/[A-Za-z0-9_.*-]+)?)`?\s*"
                    r"(?:=|:)\s?(.*)$")


def sheet_context(assignment, key: AnswerKey, variant: str | None, edition: str) -> dict:
    """What the sheet's templates show: the problem's title, the items with their shapes and
    units, by section (the model, then each cost)."""
    n = assignment.robot.dof
    # the task's rows of the tip (planar) or of the tool point (the others: angular rows)
    tip = sum(r < POSITION_ROWS for r in assignment.robot.rows) \
        if isinstance(assignment.robot, Chain) else 2
    costs = {c.id: c for c in assignment.costs}
    letters = cost_letters([c.id for c in assignment.costs])
    sections: list[dict[str, Any]] = []

    def section(cost: str | None) -> dict[str, Any]:
        for s in sections:
            if s["cost"] == cost:
                return s
        c = costs.get(cost)
        s = {"cost": cost, "letter": letters.get(cost), "label": text(c.label) if c else "",
             "rule": c.rule if c else None, "entries": []}
        sections.append(s)
        return s

    for item in key.items:
        rows, cols = (quantity_shape(item.quantity, n, len(assignment.pdd), tip)
                      if item.kind == "value" else (None, None))
        unit = QUANTITY_UNITS.get(item.quantity or "")
        section(item.cost)["entries"].append({
            "name": item.name, "kind": item.kind, "quantity": item.quantity, "rows": rows,
            "cols": cols, "unit": SHOWN_UNITS.get(unit) if unit else None,
            "general": bool(item.quantity and item.quantity.endswith("_general")),
            "points": item.points, "points_text": points_text(item.points),
            "tail": item.name.split("/", 1)[-1]})
    title = assignment.editions.get(edition, {}).get("title") or assignment.title
    return {"title": text(title), "comment_title": " ".join(title.split()),
            "file": re.sub(r"[^A-Za-z0-9._-]", "_", Path(assignment.source).name),
            "variant": variant, "n": n,
            "sections": sections, "parameters": [
                {"name": name, "value": p.value is not None}
                for name, p in assignment.parameters.items()]}


def _variant_of(assignment) -> str | None:
    """A variant's id, from its name (<name>-<seed>-<number>)."""
    m = re.search(r"-(\d{1,9}-\d{1,6})$", assignment.name)
    return m.group(1) if m and VARIANT_ID.match(m.group(1)) else None


def write_sheet(source: Path, out: Path, *, rubric: Path | None = None, edition: str = "en"
                ) -> list[Path]:
    """The answer sheet of an assignment (or of a variant: its file or folder) as Markdown and
    YAML beside each other: `out` with the suffixes .md and .yaml."""
    source = Path(source)
    if source.is_dir():
        found = sorted(source.glob("*.yaml"))
        if len(found) != 1:
            raise InputError("a variant's folder holds its one assignment file",
                             file=str(source), accepted="an assignment file, or a variant's "
                                                        "folder <variants>/<id>/")
        source = found[0]
    assignment = load(source)
    key = (read_rubric(rubric) if rubric is not None else Rubric()).key(
        [c.id for c in assignment.costs])
    ctx = sheet_context(assignment, key, _variant_of(assignment), edition)
    out = Path(out)
    stem = out.with_suffix("") if out.suffix in (".md", ".yaml", ".yml") else out
    written = []
    for suffix, entry in ((".md", "answer_sheet.md.j2"), (".yaml", "answer_sheet.yaml.j2")):
        path = stem.with_name(stem.name + suffix)
        page = render(ctx, name=assignment.name, edition=edition, root=TEMPLATES, entry=entry)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(page, encoding="utf-8")
        written.append(path)
    return written


# ---------------------------------------------------------------- reading one back

def is_sheet(path: Path) -> bool:
    """Whether a file is an answer sheet (its first comment, or the YAML's header key)."""
    try:
        head = read_bounded(Path(path), str(path), MAX_BYTES)[:4096].decode("utf-8", "replace")
    except InputError:
        return False
    if Path(path).suffix.lower() in (".yaml", ".yml"):
        return re.search(rf"^{YAML_KEY}\s*:", head, re.M) is not None
    return f"<!-- {MARKER}" in head


def read_sheet(path: Path, joints: int = 3, rows: int = 2) -> ClaimsFile:
    """A filled answer sheet as a claims file: one claim per item answered, its id the item's
    (qdd/joint is the claim qdd.joint); `joints` and `rows`, the arm's and the task's, for the
    shapes of the method's symbols a formula is read in."""
    path = Path(path)
    source = str(path)
    if path.suffix.lower() in (".yaml", ".yml"):
        data, lines, _ = read_yaml(path, source)
        if not isinstance(data, dict) or set(data) - {YAML_KEY, ANSWERS}:
            raise InputError("an answer sheet has the keys answer_sheet and answers",
                             file=source, accepted="the sheet `answer-sheet` wrote, filled in")
        head = data.get(YAML_KEY) or {}
        answers = data.get(ANSWERS) or {}
        if not isinstance(head, dict) or not isinstance(answers, dict):
            raise InputError("expected answer_sheet: {...} and answers: {item: answer}",
                             file=source, accepted="the sheet `answer-sheet` wrote, filled in")
        found = {str(k): (v, lines.get(f"{ANSWERS}.{k}", 0)) for k, v in answers.items()}
        assignment, variant = head.get("assignment"), head.get("variant")
    else:
        raw = read_bounded(path, source, MAX_BYTES)
        try:
            page = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise InputError(f"not UTF-8 text (byte {exc.start})", file=source) from None
        assignment, variant = _header(page)
        found = _blanks(page)
    claims = []
    for name, (value, line) in found.items():
        claim = _claim(name, value, len(claims), joints, rows)
        if claim is not None:
            claims.append(claim)
    if not claims:
        raise InputError("the answer sheet has no answer filled in", file=source,
                         accepted="answers after the blanks `<item> = `")
    variant = str(variant) if variant not in (None, "", "none") else None
    return ClaimsFile(source, path.parent / str(assignment or ""), MappingProxyType({}),
                      MappingProxyType({}), tuple(claims), MappingProxyType({}),
                      tolerance=DEFAULT_TOLERANCE,
                      variant=variant if variant and VARIANT_ID.match(variant) else None)


def _header(page: str) -> tuple[str | None, str | None]:
    m = re.search(rf"<!--\s*{MARKER}\s*(.*?)-->", page, re.S)
    fields = dict(re.findall(r"(\w+)\s*=\s*([^;\s]+)", m.group(1))) if m else {}
    return fields.get("assignment"), fields.get("variant")


def _blanks(page: str) -> dict[str, tuple[str, int]]:
    """Every filled blank of a Markdown sheet: item -> (the answer, its line)."""
    out: dict[str, tuple[str, int]] = {}
    current, lines_of = None, page.splitlines()
    for k, line in enumerate(lines_of, start=1):
        m = _BLANK.match(line)
        if m and "/" in m.group(1) or (m and m.group(1) in _VALUE_NAMES):
            current = m.group(1)
            out.setdefault(current, (m.group(2).strip(), k))
            if out[current][1] != k:   # the same blank twice: the first is kept
                current = None
            continue
        if not line.strip() or line.lstrip().startswith(("#", "<!--")):
            current = None
        elif current is not None:
            value, at = out[current]
            out[current] = ((value + " " + line.strip()).strip(), at)
    return {k: v for k, v in out.items() if v[0]}


_VALUE_NAMES = {"M_general", "C_general", "g_general", "J_general", "p_general",
                "Jdot_qd_general", "tau_of_qdd", "M", "g", "C", "h", "J", "p", "Jdot_qd"}


def _claim(name: str, value: Any, index: int, joints: int, rows: int):
    """The claim answering item `name` with `value` (None for a blank left empty)."""
    if value is None or (isinstance(value, str) and not value.strip()):
        return None
    cid = name.replace("/", ".").replace("*", "_")
    if not ID_PATTERN.match(cid):
        return None
    head, _, tail = name.partition("/")
    if head == "statement":
        return Statement(index=index, id=tail, section="statement", text=str(value).strip(),
                         verdict="wrong", reason="")
    if head in ("formula", "definition"):
        latex = _latex(value)
        if latex is None:
            return None
        lhs, rhs = split_relation(latex)
        context = method_context(joints, rows)
        if head == "definition":
            return DefinitionClaim(index=index, id=cid, section=tail, cost=tail,
                                   rhs=rhs, lhs=lhs or "", latex=latex, context=context)
        return FormulaClaim(index=index, id=cid, section="method", lhs=lhs or _LHS.get(tail, tail),
                            rhs=rhs, latex=latex, context=context)
    cost = tail or None
    latex = _latex(value)
    if latex is not None:
        return ValueClaim(index=index, id=cid, section=cost or head, quantity=head, cost=cost,
                          latex=latex)
    if isinstance(value, list):
        rows = tuple(tuple(str(x) for x in r) if isinstance(r, list) else (str(r),)
                     for r in value)
    else:
        rows = ((str(value).strip(),),)
    return ValueClaim(index=index, id=cid, section=cost or head, quantity=head, cost=cost,
                      answer=rows)


_LHS = {"qdd": r"\ddot{q}", "lambda": r"\lambda", "tau": r"\tau"}


def _latex(value: Any) -> str | None:
    """An answer written as LaTeX ($…$, or with a command), else None."""
    if not isinstance(value, str):
        return None
    text_ = value.strip()
    if text_.startswith("$") and text_.endswith("$") and len(text_) > 1:
        return text_.strip("$").strip()
    return text_ if "\\" in text_ else None


def method_context(n: int, m: int) -> Context:
    """The symbols a formula of the method is read in, as the problem sheet names them (W, J,
    q̈, p̈, λ, I: extract.method_symbols) for an arm of `n` joints and a task of `m` rows."""
    from ..extract import method_symbols
    symbols = tuple(ContextSymbol(w, name, shape, tuple(a))
                    for w, name, shape, a in method_symbols(n, m))
    return Context(symbols, (), f"method-{n}-{m}")
