"""A variant's problem from what `variants` kept in its folder (results.json, figures/), so that
grading a class of variants derives nothing again.

The judge's computed side is read back from results.json's exact forms (their srepr, through
the store's whitelisted reader `symbolic.codec.loads`, never eval): the state's M, C, g, J,
J̇q̇, h and each cost's q̈, τ, λ and value; the model in general form comes from the store
(one arm, one model, for every variant). What is read is trusted only once it is checked: the
file must be of this very assignment (its sha256), and each cost's q̈ must be the one its KKT
system gives in floating point at the variant's values (numerics.kkt). Anything else is None:
the caller derives the variant as it would without a kept folder.
"""
from __future__ import annotations

import hashlib
import json
from functools import cache
from pathlib import Path

import numpy as np
import sympy as sp

from ..compute import Results
from ..errors import InputError
from ..claims.numeric import at_points
from ..numerics.kkt import numeric_cost
from ..numerics.kkt import solve as kkt
from ..results.schema import validate
from ..spec.assignment import Assignment
from ..symbolic import codec
from ..symbolic.derivation import Derivation, model
from ..symbolic.model import State
from ..symbolic.solutions import Solution
from ..store import StoreError

__all__ = ["kept_results", "kept_figures", "shown_latex", "kept_numbers"]

STATE = ("q", "qd", "p", "J", "Jdot_qd", "M", "C", "g", "h")


def kept_results(folder: Path, assignment: Assignment) -> Results | None:
    """The results kept in `folder` for `assignment`, with a derivation read from them; None
    where there are none, they are of another file, or their numbers do not check."""
    try:
        data = json.loads((Path(folder) / "results.json").read_text(encoding="utf-8"))
        validate(data, source=str(folder))
    except (OSError, ValueError, InputError):
        return None
    raw = Path(assignment.source).read_bytes()
    if data.get("source", {}).get("sha256") != hashlib.sha256(raw).hexdigest():
        return None
    try:
        numbers = kept_numbers(data)
        if not _checks(numbers, assignment, data):
            return None
        d = _derivation(data, assignment, numbers)
    except (StoreError, KeyError, TypeError, ValueError, AttributeError):
        return None
    return None if d is None else Results(data, None, d)


class KeptError(InputError):
    """An exact form of a kept results.json that is not what its numbers say."""


def _matrix(entry: dict) -> sp.Matrix:
    rows, cols = entry["shape"]
    cells = [codec.loads(e["srepr"]) for row in entry["entries"] for e in row]
    if len(cells) != rows * cols:
        raise ValueError("the entries do not fill the shape")
    return sp.Matrix(rows, cols, cells)


def _column(entries: list) -> sp.Matrix:
    return sp.Matrix([codec.loads(e["srepr"]) for e in entries])


class _Lazy:
    """Exact forms read from a kept results.json when first asked for (a four-link arm's take
    a second to read, and a numeric answer needs only the numbers), each checked then against
    the numbers the kept file was trusted by."""

    def __init__(self, source: str, read: dict, numbers: dict, values: dict):
        self._source, self._read, self._numbers, self._values = source, read, numbers, values
        self._done: dict = {}

    def get(self, name: str):
        if name not in self._done:
            value = self._read[name]()
            want = self._numbers.get(name)
            if want is not None:
                m = sp.Matrix(value) if isinstance(value, sp.MatrixBase) else sp.Matrix([value])
                symbols = sorted(self._values, key=str)
                got = np.real(at_points(m, symbols, [[float(self._values[p])
                                                      for p in symbols]])[0])
                if not np.allclose(got, want, rtol=1e-9, atol=1e-9 * max(
                        1.0, float(np.abs(want).max(initial=0)))):
                    raise KeptError(f"the kept {name} does not have the values beside it",
                                    file=self._source, accepted="results.json as `variants` "
                                    "wrote it (remove the variant's folder to build it again)")
            self._done[name] = value
        return self._done[name]


class _KeptState(State):
    def __init__(self, q, qd, lazy: _Lazy):
        object.__setattr__(self, "_lazy", lazy)
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "qd", qd)


for _name in STATE[2:]:
    setattr(_KeptState, _name, property(lambda self, n=_name: self._lazy.get(("state", n))))


class _KeptSolution(Solution):
    def __init__(self, cost, lazy: _Lazy, cid: str, n: int, **fields):
        object.__setattr__(self, "_lazy", lazy)
        object.__setattr__(self, "_cid", cid)
        for k, v in dict(cost=cost, W=sp.zeros(n), H=sp.zeros(n), f=sp.zeros(n, 1),
                         **fields).items():
            object.__setattr__(self, k, v)


for _name in ("qdd", "tau", "lam", "value"):
    setattr(_KeptSolution, _name,
            property(lambda self, n=_name: self._lazy.get((self._cid, n))))


def _derivation(data: dict, a: Assignment, numbers: dict) -> Derivation | None:
    at = data["model"]["at_state"]
    costs = {c.id: c for c in a.costs}
    if any(cid not in costs for cid in data["solutions"]) or list(data["solutions"]) != [
            c.id for c in a.costs if c.id in data["solutions"]]:
        return None
    read: dict = {("state", k): (lambda k=k: _matrix(at[k])) for k in STATE[2:]}
    checked: dict = {("state", k): numbers.get((k, None)) for k in STATE[2:]}
    for cid, s in data["solutions"].items():
        for name, key in (("qdd", "qdd"), ("tau", "tau"), ("lam", "lambda")):
            read[(cid, name)] = lambda s=s, key=key: _column(s[key])
            checked[(cid, name)] = numbers.get((key, cid))
        read[(cid, "value")] = lambda s=s: codec.loads(s["cost"]["srepr"])
        checked[(cid, "value")] = numbers.get(("cost", cid))
    lazy = _Lazy(str(a.source), read, {k: np.asarray(v, dtype=float)
                                       for k, v in checked.items() if v is not None},
                 a.values)
    state = _KeptState(sp.Matrix(a.q), sp.Matrix(a.qd), lazy)
    n = a.robot.dof
    solutions = {cid: _KeptSolution(costs[cid], lazy, cid, n,
                                    at_values=s["at_parameter_values"], method=s["method"],
                                    reason=s["reason"])
                 for cid, s in data["solutions"].items()}
    return Derivation(a, _model(a.robot), state, solutions)


@cache
def _model(robot):
    return model(robot)


def _checks(numbers: dict, a: Assignment, data: dict) -> bool:
    """Each cost's q̈ of the kept numbers is what its KKT system gives with the kept state's
    numbers at the variant's values, and τ is M q̈ + h: the kept file says what the
    variant's problem says (each exact form is checked against these numbers when read)."""
    values = a.values
    if set(values) != set(a.symbols.values()):
        return False      # a parameter without a value: nothing to check in numbers
    n = a.robot.dof
    try:
        M = np.array(numbers[("M", None)], dtype=float).reshape(n, n)
        h = np.array(numbers[("h", None)], dtype=float)
        J = np.array(numbers[("J", None)], dtype=float).reshape(len(a.pdd), n)
        b = np.array([float(x) for x in a.pdd]) - np.array(numbers[("Jdot_qd", None)],
                                                           dtype=float)
        costs = {c.id: c for c in a.costs}
        with np.errstate(all="ignore"):
            for cid in data["solutions"]:
                qdd, _ = kkt(numeric_cost(costs[cid], values), M, h, J, b)
                mine = np.array(numbers[("qdd", cid)], dtype=float)
                tau = np.array(numbers[("tau", cid)], dtype=float)
                scale = max(1.0, float(np.abs(qdd).max()))
                if not (np.allclose(mine, qdd, rtol=1e-7, atol=1e-7 * scale)
                        and np.allclose(tau, M @ mine + h, rtol=1e-7,
                                        atol=1e-7 * max(1.0, float(np.abs(tau).max())))):
                    return False
    except (KeyError, TypeError, ValueError, np.linalg.LinAlgError):
        return False
    return True


def kept_figures(folder: Path, edition: str) -> tuple[Path, dict[str, str]] | None:
    """The figures kept in `folder/figures` for `edition`, and their paths as a report links
    them; None where they were drawn for another edition, or are missing."""
    from ..report.figure_set import edition_paths, record
    figures = Path(folder) / "figures"
    try:
        saved = json.loads((figures / record(edition)).read_text(encoding="utf-8"))
        paths = edition_paths(saved["figures"], edition)
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None
    if not paths or not all((Path(folder) / p).is_file() and Path(p).parent.name == "figures"
                            and ".." not in Path(p).parts for p in paths.values()):
        return None
    return figures, paths


def shown_latex(data: dict) -> dict[tuple[str, str | None], str]:
    """The computed values as the key shows them (results.json's LaTeX), by (quantity, cost):
    the judge shows these beside a wrong answer instead of printing them again."""
    def column(entries: list) -> str:
        if len(entries) == 1:
            return entries[0]["latex"]
        return (r"\begin{pmatrix} " + r" \\ ".join(e["latex"] for e in entries)
                + r" \end{pmatrix}")
    out = {}
    for cid, s in data["solutions"].items():
        for quantity, key in (("qdd", "qdd"), ("tau", "tau"), ("lambda", "lambda")):
            out[(quantity, cid)] = column(s[key])
        out[("cost", cid)] = s["cost"]["latex"]
    for name, m in data["model"]["at_state"].items():
        out[(name, None)] = m["latex"]
    for name, m in data["model"]["general"].items():
        out[(f"{name}_general", None)] = m["latex"]
    return out


def kept_numbers(data: dict) -> dict:
    """The quantities at the parameter values, as results.json gives them (each entry's
    `value`), by (quantity, cost); the state's by (name, None). Entries without a value are
    left out."""
    out = {}

    def flat(entries):
        values = [e.get("value") for row in entries for e in (row if isinstance(row, list)
                                                              else [row])]
        return values if all(isinstance(v, (int, float)) for v in values) else None
    for cid, s in data["solutions"].items():
        for quantity in ("qdd", "tau", "lambda"):
            v = flat(s[quantity])
            if v is not None:
                out[(quantity, cid)] = v
        v = flat([s["cost"]])
        if v is not None:
            out[("cost", cid)] = v
    for name, m in data["model"]["at_state"].items():
        v = flat(m["entries"])
        if v is not None:
            out[(name, None)] = v
    return out
