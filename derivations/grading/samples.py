"""A synthetic class, for the benchmark and the tests: claims files of an assignment's q̈ and τ
per cost and its M(q) and g(q), each value right or with one planted error, written as LaTeX,
in plain syntax or as decimals, all drawn from a seed.

>>> from derivations.paths import DATA
>>> import tempfile, pathlib
>>> paths = write_class(DATA / "homework.yaml", pathlib.Path(tempfile.mkdtemp()), 2, seed=1)
>>> [p.name for p in paths]
['student001.yaml', 'student002.yaml']
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import sympy as sp
import yaml

from ..notation import latex
from ..spec.assignment import load
from ..symbolic.derivation import derivation

__all__ = ["write_class", "ERRORS", "FORMS"]

FORMS = ("latex", "plain", "decimals")
# Planted errors; the ones that need values of the parameters only in the decimal form.
ERRORS = ("sign", "factor", "swap", "gravity", "rounded", "other_g")


def write_class(assignment: Path, folder: Path, count: int, *, seed: int = 0,
                wrong: float = 0.3) -> list[Path]:
    """`count` claims files (student001.yaml, ...) answering `assignment` in `folder`; each
    value is wrong with probability `wrong`. The files name the assignment by a relative path."""
    d = derivation(load(assignment))
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    values = d.assignment.values
    g = d.assignment.symbols.get("g")
    quantities = [(f"{cost}.{q}", q, cost, getattr(s, q)) for cost, s in d.solutions.items()
                  for q in ("qdd", "tau")]
    quantities += [("model.M", "M_general", None, d.model.M),
                   ("model.g", "g_general", None, d.model.g)]
    relative = os.path.relpath(Path(assignment).resolve(), folder.resolve())
    paths = []
    for k in range(1, count + 1):
        claims = []
        for cid, quantity, cost, value in quantities:
            general = quantity.endswith("_general")
            form = FORMS[rng.integers(2 if general else 3)]
            error = ERRORS[rng.integers(len(ERRORS))] if rng.random() < wrong else None
            if error in ("rounded", "other_g"):
                form = "decimals" if not general else form
            bent = _planted(value, error, d, cost, rng, general)
            if error == "other_g" and g is not None and form == "decimals":
                bent = bent.xreplace({g: 10})
            claim = {"id": cid, "quantity": quantity}
            if cost:
                claim["cost"] = cost
            if form == "latex":
                claim["latex"] = latex(bent if bent.shape != (1, 1) else bent[0])
            elif form == "plain":
                claim["answer"] = _rows(bent, str)
            else:
                digits = 2 if error == "rounded" else 5
                claim["answer"] = _rows(bent.xreplace(values),
                                        lambda e: float(f"{float(e):.{digits}g}"))
            claims.append(claim)
        path = folder / f"student{k:03d}.yaml"
        path.write_text(yaml.safe_dump({"assignment": relative, "claims": claims},
                                       allow_unicode=True, sort_keys=False, width=1000),
                        encoding="utf-8")
        paths.append(path)
    return paths


def _planted(value: sp.Matrix, error: str | None, d, cost: str | None, rng,
             general: bool) -> sp.Matrix:
    bent = sp.Matrix(value)
    i = int(rng.integers(len(bent)))
    if error == "sign":
        bent[i] = -bent[i]
    elif error == "factor":
        bent[i] = bent[i] * (sp.Rational(1, 2) if rng.random() < 0.5 else 2)
    elif error == "swap" and len(bent) > 1:
        j = (i + 1) % len(bent)
        bent[i], bent[j] = bent[j], bent[i]
    elif error == "gravity" and cost is not None and bent.shape == d.state.g.shape \
            and value == d.solutions[cost].tau:
        bent = bent - d.state.g
    return bent


def _rows(m: sp.Matrix, entry) -> list:
    if m.cols == 1:
        return [entry(e) for e in m]
    return [[entry(m[r, c]) for c in range(m.cols)] for r in range(m.rows)]


# ---------------------------------------------------------------- a mixed class

# The key of the mixed class: points per item, half the points for a sign slip.
MIXED_RUBRIC = """\
items:
  M_general: 2
  g_general: 1
  qdd/*: 1
  lambda/*: 1
  tau/*: 2
partial: {sign: 0.5}
"""
MIXED_FORMS = ("claims", "sheet_md", "sheet_yaml", "write_up")
# The slips a student makes in an answer, and what the key makes of them.
MIXED_SLIPS = ("sign", "factor", "swap", "rounded", "unit", "shape", "missing")
UNITS = {"qdd": "rad/s^2", "tau": "N m"}
WRONG_UNITS = {"qdd": "N m", "tau": "rad/s^2"}


def write_mixed_class(assignment: Path, folder: Path, count: int, *, seed: int = 0,
                      wrong: float = 0.3) -> tuple[Path, dict[str, dict]]:
    """`count` submissions of `assignment` (s01.yaml, s02.md, ...) in `folder`, each a claims
    file, a filled answer sheet (Markdown or YAML) or a write-up, with the slips students make
    (MIXED_SLIPS) and the usual ones of form (labels of their own, a file's own tolerance or
    assignment, answers given twice, statements with their own verdicts); the rubric of the
    class (MIXED_RUBRIC, written as <folder>/../rubric.yaml); and what each student's row must
    say: {student: {"items": {item: verdict}, "points": points}}."""
    from ..notation import cost_letters
    from .rubric import read_rubric
    from .sheet import write_sheet
    a = load(assignment)
    d = derivation(a)
    folder.mkdir(parents=True, exist_ok=True)
    rubric = folder.parent / "rubric.yaml"
    rubric.write_text(MIXED_RUBRIC, encoding="utf-8")
    key = read_rubric(rubric).key([c.id for c in a.costs])
    rng = np.random.default_rng(seed)
    values = a.values
    letters = cost_letters([c.id for c in a.costs])
    expected: dict[str, dict] = {}
    for k in range(1, count + 1):
        student = f"s{k:02d}"
        form = MIXED_FORMS[(k - 1) % len(MIXED_FORMS)]
        answers, verdicts, points = {}, {}, 0.0
        for item in key.items:
            value = _value(d, item.quantity, item.cost)
            general = item.quantity.endswith("_general")
            slip = None
            if rng.random() < wrong:
                choices = [s for s in MIXED_SLIPS if not general or s in
                           ("sign", "factor", "missing")]
                if item.quantity == "lambda":
                    choices = [s for s in choices if s not in ("factor", "unit")]
                if item.quantity not in UNITS:
                    choices = [s for s in choices if s != "unit"]
                slip = choices[int(rng.integers(len(choices)))]
            if slip == "missing":
                verdicts[item.name] = "missing"
                continue
            written, slip = _written(value, slip, general, values, rng)
            answers[item.name] = (written, slip, item)
            verdicts[item.name] = "correct" if slip is None else "wrong"
            points += item.points if slip is None else (
                item.points * item.partial.get("sign", 0) if slip == "sign" else 0.0)
        path = _submission(form, student, folder, answers, a, assignment, rubric, letters, rng,
                           write_sheet)
        expected[student] = {"items": verdicts, "points": points, "form": form,
                             "file": path.name}
    return rubric, expected


def _value(d, quantity: str, cost: str | None) -> sp.Matrix:
    if cost is not None:
        s = d.solutions[cost]
        return sp.Matrix({"qdd": s.qdd, "tau": s.tau, "lambda": s.lam}[quantity])
    return sp.Matrix(getattr(d.model, quantity[:-len("_general")]))


def _written(value: sp.Matrix, slip: str | None, general: bool, values: dict, rng):
    """The answer as written: exact forms for a general quantity, else numbers to five
    figures; with the slip planted (None where the slip would change nothing)."""
    m = sp.Matrix(value)
    numbers = None if general else [float(e.xreplace(values)) for e in m]
    n = len(m)
    nonzero = [i for i in range(n) if (numbers[i] if numbers else m[i]) != 0]
    i = int(nonzero[int(rng.integers(len(nonzero)))]) if nonzero else 0
    unit = None
    if slip == "sign":
        if general:
            m[i] = -m[i]
        else:
            numbers[i] = -numbers[i]
    elif slip == "factor":
        if general:
            m[i] = 2 * m[i]
        else:
            numbers[i] = 2 * numbers[i]
    elif slip == "swap":
        j = next((j for j in range(n) if abs(numbers[j] - numbers[i]) >
                  1e-2 * max(abs(numbers[i]), 1e-9)), None)
        if j is None:
            slip = "sign"
            numbers[i] = -numbers[i]
        else:
            numbers[i], numbers[j] = numbers[j], numbers[i]
    elif slip == "shape":
        numbers = numbers[:-1]
    elif slip == "unit":
        unit = "wrong"
    digits = 2 if slip == "rounded" else 5
    if slip == "rounded":
        two = [float(f"{x:.2g}") for x in numbers]
        if all(abs(x - y) <= 0.5 * 10 ** (np.floor(np.log10(abs(y))) - 2) if y else x == 0
               for x, y in zip(two, numbers)):
            slip, digits = None, 5     # rounding to two figures leaves it within the key's
    texts = None if general else [f"{x:.{digits}g}" for x in numbers]
    return {"exact": m, "numbers": texts, "unit": unit}, slip


def _latex_of(written: dict, quantity: str, unit_of: dict) -> str:
    if written["numbers"] is None:
        m = written["exact"]
        return latex(m if m.shape != (1, 1) else m[0])
    cells = written["numbers"]
    body = r"\begin{pmatrix} " + r" \\ ".join(cells) + r" \end{pmatrix}"
    unit = _unit(written, quantity, unit_of)
    return body + (rf" \,\mathrm{{{unit.replace(' ', chr(92) + ',')}}}" if unit else "")


def _unit(written: dict, quantity: str, unit_of: dict) -> str | None:
    if written["unit"] == "wrong":
        return WRONG_UNITS[quantity]
    return unit_of.get(quantity)


def _plain(written: dict, quantity: str, unit_of: dict):
    if written["numbers"] is None:
        m = written["exact"]
        return _rows(m, str)
    unit = _unit(written, quantity, unit_of)
    return [f"{x} {unit}" if unit else x for x in written["numbers"]]


def _submission(form: str, student: str, folder: Path, answers: dict, a, assignment: Path,
                rubric: Path, letters: dict, rng, write_sheet) -> Path:
    quantity = lambda item: item.quantity.removesuffix("_general")  # noqa: E731
    with_units = rng.random() < 0.5
    unit_of = UNITS if with_units else {}
    if form == "claims":
        style = int(rng.integers(3))
        claims = []
        for name, (written, slip, item) in answers.items():
            label = (f"{letters.get(item.cost, 'model')}.{item.quantity}" if style == 0 else
                     name.replace("/", ".") if style == 1 else f"q{len(claims) + 1}")
            claim = {"id": label, "quantity": item.quantity}
            if item.cost:
                claim["cost"] = item.cost
            if written["numbers"] is not None and rng.random() < 0.5:
                claim["answer"] = _plain(written, item.quantity, unit_of)
            else:
                claim["latex"] = _latex_of(written, item.quantity, unit_of)
            claims.append(claim)
        top: dict = {"assignment": os.path.relpath(Path(assignment).resolve(), folder.resolve())}
        if rng.random() < 0.3:
            top["rtol"] = 0.5        # a tolerance of its own: not used, noticed
        if rng.random() < 0.3:
            claims.append({"id": "meaning", "kind": "statement", "text": "All correct.",
                           "verdict": "correct", "reason": "I checked."})
        if claims and rng.random() < 0.2:   # an answer given twice: the first is graded
            twice = dict(claims[0], id=claims[0]["id"] + "-again")
            twice.pop("latex", None)
            twice["answer"] = "0"
            claims.append(twice)
        if not claims:
            claims = [{"id": "nothing", "quantity": "p"}]
        path = folder / f"{student}.yaml"
        path.write_text(yaml.safe_dump({**top, "claims": claims}, allow_unicode=True,
                                       sort_keys=False, width=1000), encoding="utf-8")
        return path
    if form in ("sheet_md", "sheet_yaml"):
        md, yml = write_sheet(assignment, folder / student, rubric=rubric)
        if form == "sheet_md":
            yml.unlink()
            page = md.read_text(encoding="utf-8")
            for name, (written, slip, item) in answers.items():
                if written["numbers"] is None:
                    text = "$" + _latex_of(written, item.quantity, unit_of) + "$"
                else:
                    unit = _unit(written, item.quantity, unit_of)
                    text = "[" + ", ".join(written["numbers"]) + "]" + (f" {unit}" if unit
                                                                        else "")
                page = page.replace(f"  {name} = \n", f"  {name} = {text}\n")
            md.write_text(page, encoding="utf-8")
            return md
        md.unlink()
        data = yaml.safe_load(yml.read_text(encoding="utf-8"))
        for name, (written, slip, item) in answers.items():
            data["answers"][name] = (_latex_of(written, item.quantity, unit_of)
                                     if written["numbers"] is None or written["unit"]
                                     else [float(x) for x in written["numbers"]])
        yml.write_text(yaml.safe_dump(data, allow_unicode=True, sort_keys=False, width=1000),
                       encoding="utf-8")
        return yml
    lines = ["# Homework", "", "Here are my answers.", ""]
    symbol = {"qdd": r"\ddot q", "tau": r"\tau", "lambda": r"\lambda"}
    model = [(n, w) for n, (w, _, item) in answers.items() if item.cost is None]
    if model:
        lines += ["## The model", ""]
        for name, written in model:
            lhs = {"M_general": "M(q)", "g_general": "G(q)"}[name]
            lines += [f"$$ {lhs} = {_latex_of(written, name, unit_of)} $$", ""]
    for c in a.costs:
        mine = [(item, w) for n, (w, _, item) in answers.items() if item.cost == c.id]
        if not mine:
            continue
        lines += [f"## Cost {letters[c.id]} ({c.id})", ""]
        for item, written in mine:
            lhs = f"{symbol[item.quantity]}_{letters[c.id]}"
            if written["numbers"] is not None and item.quantity == "lambda":
                lines += [f"The multiplier is ${lhs} = ({', '.join(written['numbers'])})$.", ""]
            else:
                lines += [f"$$ {lhs} = {_latex_of(written, item.quantity, unit_of)} $$", ""]
    path = folder / f"{student}.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
