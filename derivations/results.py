"""Machine-readable results: every exact quantity with its LaTeX, srepr and value at the parameters."""
from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import sympy as sp

from .assignment import Assignment
from .model import Model, State
from .notation import latex
from .solutions import Solution, too_large


@dataclass(frozen=True)
class Derivation:
    """Everything derived for one assignment: the input, the model, the state, the solutions."""
    assignment: Assignment
    model: Model
    state: State
    solutions: dict[str, Solution]

    @property
    def values(self) -> dict[sp.Symbol, sp.Expr]:
        return self.assignment.values


def value(expr: sp.Expr, values: dict) -> float | None:
    """The float of `expr` at the parameter values, None if a parameter has no value."""
    at = sp.sympify(expr).xreplace(values) if values else sp.sympify(expr)
    if at.free_symbols:
        return None
    number = complex(sp.N(at, 17))
    return float(number.real)


def entry(expr: sp.Expr, values: dict) -> dict[str, Any]:
    return {"latex": latex(expr), "srepr": sp.srepr(expr), "value": value(expr, values),
            "exact_displayed": not too_large(expr)}


def vector(m: sp.Matrix, values: dict) -> list[dict[str, Any]]:
    return [entry(e, values) for e in m]


def matrix(m: sp.Matrix, values: dict) -> dict[str, Any]:
    return {"latex": latex(m), "shape": list(m.shape),
            "entries": [[entry(m[i, j], values) for j in range(m.cols)] for i in range(m.rows)]}


def to_json(d: Derivation, *, code_version: str = "", checks: list | None = None) -> dict[str, Any]:
    a, values = d.assignment, d.values
    no_values: dict = {}
    general = {k: matrix(getattr(d.model, k), no_values)
               for k in ("p", "J", "Jdot_qd", "M", "C", "g")}
    at_state = {k: matrix(getattr(d.state, k), values)
                for k in ("p", "J", "Jdot_qd", "M", "C", "g", "h")}
    solutions = {}
    for cid, s in d.solutions.items():
        solutions[cid] = {
            "kind": s.cost.kind, "rule": s.cost.rule, "label": s.cost.label,
            "W": matrix(s.W, values),
            "qdd": vector(s.qdd, values), "tau": vector(s.tau, values),
            "lambda": vector(s.lam, values), "cost": entry(s.value, values),
        }
    out = {
        "name": a.name,
        "title": a.title,
        "source": {"path": a.source, "sha256": a.sha256},
        "code_version": code_version,
        "parameters": {name: value(p.value, {}) if p.value is not None else None
                       for name, p in a.parameters.items()},
        "units": {name: p.unit for name, p in a.parameters.items()},
        "state": {"q": vector(sp.Matrix(a.q), {}), "qd": vector(sp.Matrix(a.qd), {}),
                  "pdd": vector(sp.Matrix(a.pdd), values)},
        "model": {"general": general, "at_state": at_state},
        "solutions": solutions,
    }
    if checks is not None:
        out["checks"] = checks
    return out


def dumps(data: dict[str, Any]) -> str:
    return json.dumps(data, indent=1, ensure_ascii=False, sort_keys=False) + "\n"
