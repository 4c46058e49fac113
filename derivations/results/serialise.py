"""Machine-readable results: every exact quantity with its LaTeX, srepr and value at the parameters."""
from __future__ import annotations

import json
import os
from typing import Any

import sympy as sp

from ..notation import latex, srepr
from ..symbolic import decimals
from ..spec.chain import TASK_ROWS, Chain
from ..symbolic.derivation import Derivation
from ..symbolic.solutions import PRINTED_BUDGET, Solution, task_rhs, too_large
from ..symbolic.steps import Steps
from ..symbolic.solutions import condition_number as _condition_number


def value(expr: sp.Expr, values: dict) -> float | None:
    """The double nearest to `expr` at the parameter values, None if a parameter has no value.

    Evaluated to 30 digits and then rounded, so that the double is the exact value's nearest
    (17 digits, the most a double prints, would leave its last digit to a second rounding)."""
    at = sp.sympify(expr).xreplace(values) if values else sp.sympify(expr)
    if at.free_symbols:
        return None
    try:
        return _DOUBLES[at]
    except KeyError:
        pass
    number = sp.N(at, 30)
    double = float(number) if isinstance(number, (sp.Float, sp.Rational)) else \
        float(complex(number).real)
    if len(_DOUBLES) < 100_000:
        _DOUBLES[at] = double
    return double


_DOUBLES: dict = {}  # an exact number -> value(): M's entries recur in the steps, C's in h


def entry(expr: sp.Expr, values: dict, exact: bool = True) -> dict[str, Any]:
    """An exact quantity: LaTeX, srepr, the value at the parameters, and whether the report
    shows the exact form. A decimal (a solution computed at the parameter values) has `digits`,
    its certain significant digits, all that `latex` and `srepr` print of it."""
    tex = latex(expr)
    decimal = isinstance(expr, sp.Float)
    displayed = exact and not expr.has(sp.Float) and not too_large(expr, tex)
    return {"latex": tex, "srepr": decimals.srepr(expr) if decimal else srepr(expr),
            "value": value(expr, values), "digits": decimals.digits(expr) if decimal else None,
            "exact_displayed": displayed,
            # too long for a line, and the report has to show it exactly (it has no value to
            # show instead): the templates break it across lines or move it to an appendix
            "long": len(tex) > LONG_LATEX}


LONG_LATEX = PRINTED_BUDGET  # characters of LaTeX past which a formula is `long`


def vector(m: sp.Matrix, values: dict) -> list[dict[str, Any]]:
    return [entry(e, values) for e in m]


def matrix(m: sp.Matrix, values: dict) -> dict[str, Any]:
    return {"latex": latex(m), "shape": list(m.shape),
            "entries": [[entry(m[i, j], values) for j in range(m.cols)] for i in range(m.rows)]}


def geometry(a) -> dict[str, Any] | None:
    """Joint and centre-of-mass positions of the assignment `a` at its pose and parameter
    values (for the arm figure), each coordinate the double nearest to its exact value."""
    values = a.values
    if isinstance(a.robot, Chain):
        return _spatial_geometry(a)
    theta, x, y = sp.Integer(0), sp.Integer(0), sp.Integer(0)
    joints, coms = [[0.0, 0.0]], []
    for link, q in zip(a.robot.links, a.q):
        theta += q
        c, s = sp.cos(theta), sp.sin(theta)
        com = [value(x + link.com * c, values), value(y + link.com * s, values)]
        x, y = x + link.length * c, y + link.length * s
        joint = [value(x, values), value(y, values)]
        if None in com + joint:
            return None
        coms.append(com)
        joints.append(joint)
    return {"joints": joints, "coms": coms}


def _spatial_geometry(a) -> dict[str, Any] | None:
    """A spatial arm's `path` (base, the corners of its links, the tool point), `joints` and
    `coms` at the pose, in the base frame (symbolic.chain.points); None without values."""
    from ..symbolic.chain import points
    from ..symbolic.model import joint_symbols
    pose = dict(zip(joint_symbols(a.robot.dof)[0], a.q))
    out = {}
    for key, where in points(a.robot).items():
        out[key] = [[value(x.xreplace(pose), a.values) for x in point] for point in where]
        if any(None in point for point in out[key]):
            return None
    return out


def parameter_values(a) -> dict[str, float | None]:
    """Each parameter's value as a float, None where it has none (stays symbolic)."""
    return {name: value(p.value, {}) if p.value is not None else None
            for name, p in a.parameters.items()}


def figure_data(d: Derivation) -> dict[str, Any]:
    """The part of to_json(d) the figures show, values only (no LaTeX, which is most of
    to_json's time): a build starts drawing from it before the rest is formatted."""
    a, values = d.assignment, d.values

    def numbers(m: sp.Matrix) -> list[dict[str, float | None]]:
        return [{"value": value(e, values)} for e in m]
    return {
        "parameters": parameter_values(a),
        "robot": {"dof": a.robot.dof, "gravity": numbers(sp.Matrix(a.robot.gravity)),
                  **({"task": [TASK_ROWS[k] for k in a.robot.rows]}
                     if isinstance(a.robot, Chain) else {})},
        "geometry": geometry(d.assignment),
        "state": {"pdd": numbers(sp.Matrix(a.pdd))},
        # rule and label: how the zh figures name a cost (report.figure_set.cost_names)
        "solutions": {cid: {"qdd": numbers(s.qdd), "tau": numbers(s.tau), "rule": s.cost.rule,
                            "label": s.cost.label} for cid, s in d.solutions.items()},
    }


def norms(s: Solution, values: dict) -> dict[str, float | None]:
    """‖q̈‖ and ‖τ‖ at the parameter values, each the double nearest to its exact value."""
    two = lambda v: value(sp.sqrt(sum(e.xreplace(values) ** 2 for e in v)), {})  # noqa: E731
    return {"qdd": two(s.qdd), "tau": two(s.tau)}


def steps(st: Steps | None, qdd: sp.Matrix, values: dict) -> dict[str, Any] | None:
    """A cost's steps (symbolic.steps), each an exact quantity; the norms of the two parts of
    its q̈ (the load's, and the task's: the rest) at the parameter values."""
    if st is None:
        return None
    two = lambda v: value(sp.sqrt(sum(e.xreplace(values) ** 2 for e in v)), {})  # noqa: E731
    return {"Q": matrix(st.Q, values), "f": vector(st.f, values),
            "constant": entry(st.constant, values), "Q_inv": matrix(st.Q_inv, values),
            "JQJ": matrix(st.JQJ, values), "JQJ_inv": matrix(st.JQJ_inv, values),
            "rhs": vector(st.rhs, values), "qdd_load": vector(st.qdd_load, values),
            "tau_terms": [[entry(e, values) for e in st.tau_terms.row(i)]
                          for i in range(st.tau_terms.rows)],
            "norms": {"qdd_load": {"value": two(st.qdd_load)},
                      "qdd_task": {"value": two(qdd - st.qdd_load)}}}


def comparison(solutions: dict[str, dict[str, Any]]) -> dict[str, Any] | None:
    """How the costs compare at the parameter values: the largest ‖q̈‖ of a weight on τ
    over the largest of a weight on q̈ (None without both kinds, or without values)."""
    largest = {kind: max((s["norms"]["qdd"] for s in solutions.values()
                          if s["kind"] == kind and s["norms"]["qdd"] is not None), default=None)
               for kind in ("acceleration", "torque")}
    if None in largest.values() or not largest["acceleration"]:
        return None
    return {"qdd_ratio": {"value": largest["torque"] / largest["acceleration"]}}


def to_json(d: Derivation, *, code_version: str = "", condition_number: float | None = None,
            checks: list | None = None, claims: list | None = None, random_arms: int = 0,
            trajectory: dict | None = None) -> dict[str, Any]:
    """results.json's content; `condition_number` is cond(J) at the state (computed from the
    derivation when not given)."""
    a, values = d.assignment, d.values
    if condition_number is None:
        condition_number = _condition_number(d.state, values)
    no_values: dict = {}
    general = {k: matrix(getattr(d.model, k), no_values)
               for k in ("p", "J", "Jdot_qd", "M", "C", "g")}
    at_state = {k: matrix(getattr(d.state, k), values)
                for k in ("p", "J", "Jdot_qd", "M", "C", "g", "h")}
    at_state["b"] = matrix(task_rhs(d.state, a.pdd), values)  # p̈ − J̇q̇, what J q̈ must give
    solutions = {}
    for cid, s in d.solutions.items():
        solutions[cid] = {
            "kind": s.cost.kind, "rule": s.cost.rule, "label": s.cost.label,
            "at_parameter_values": s.at_values, "method": s.method, "reason": s.reason,
            "W": matrix(s.W, values),
            "qdd": vector(s.qdd, values), "tau": vector(s.tau, values),
            "lambda": vector(s.lam, values), "cost": entry(s.value, values),
            "norms": norms(s, values),
            "steps": steps(d.steps[cid], s.qdd, values),
        }
    unsolved = {cid: {"kind": s.cost.kind, "rule": s.cost.rule, "label": s.cost.label,
                      "method": s.method, "reason": s.reason}
                for cid, s in d.unsolved.items()}
    problem = statement(a)
    out = {
        **{k: problem[k] for k in ("name", "title", "course", "editions", "source")},
        "code_version": code_version,
        **{k: problem[k] for k in ("description", "parameters", "parameter_info", "robot",
                                   "geometry", "state")},
        "model": {"general": general, "at_state": at_state,
                  "condition_number": condition_number},
        "solutions": solutions,
        **({"unsolved": unsolved} if unsolved else {}),
        "comparison": comparison(solutions),
    }
    return extend(out, checks=checks, claims=claims, random_arms=random_arms,
                  trajectory=trajectory)


def statement(a) -> dict[str, Any]:
    """The problem as the assignment `a` states it, in results.json's form: its words, the
    parameters, the arm, the state and the task, and each cost's rule and given weight (no
    derivation: a handout shows this alone; `geometry` is the pose's positions, for its figure)."""
    values = a.values
    return {
        "name": a.name,
        "title": a.title,
        "course": a.course,
        "editions": a.editions,
        "source": {"path": _portable(a.source), "sha256": a.sha256},
        "description": a.description,
        "parameters": parameter_values(a),
        "parameter_info": {name: {"latex": latex(p.symbol), "exact": entry(p.value, {})
                                  if p.value is not None else None,
                                  "unit": p.unit, "description": p.description}
                           for name, p in a.parameters.items()},
        "robot": robot(a.robot, values),
        "geometry": geometry(a),
        "state": {"q": vector(sp.Matrix(a.q), {}), "qd": vector(sp.Matrix(a.qd), {}),
                  "pdd": vector(sp.Matrix(a.pdd), values)},
        "costs": {c.id: {"kind": c.kind, "rule": c.rule, "label": c.label,
                         "W": matrix(c.weight, values) if c.weight is not None else None}
                  for c in a.costs},
    }


def robot(arm, values: dict) -> dict[str, Any]:
    """The arm as the assignment gives it: its links (planar), or its DH table."""
    out = {"dof": arm.dof, "gravity": vector(sp.Matrix(arm.gravity), values)}
    if isinstance(arm, Chain):
        urdf = arm.convention == "urdf"  # placed by origins and axes, not by a DH row
        return out | {"dh": arm.convention, "tool": vector(sp.Matrix(arm.tool), values),
                      "task": [TASK_ROWS[k] for k in arm.rows],
                      "joints": [{"type": j.type,
                                  **{k: entry(sp.sympify(getattr(j, k)), values)
                                     for k in ("a", "alpha", "d", "theta", "mass")},
                                  "com": vector(sp.Matrix(j.com), values),
                                  "inertia": matrix(j.inertia, values),
                                  **({"origins": [vector(sp.Matrix(o), values)
                                                  for o in j.origins],
                                      "axis": vector(sp.Matrix(j.axis), values)}
                                     if urdf else {})} for j in arm.joints]}
    return out | {"links": [{k: entry(getattr(link, k), values)
                             for k in ("length", "mass", "com", "inertia")}
                            for link in arm.links]}


def extend(out: dict[str, Any], *, checks: list | None = None, claims: list | None = None,
           random_arms: int = 0, trajectory: dict | None = None,
           notation: list | None = None, random_links: tuple[int, int] | None = None
           ) -> dict[str, Any]:
    """`out` with the checks, the judged claims (and the submission's notational slips) and
    the motion summary, those given; `random_links`: the fewest and most links (or joints) of
    the random arms checked (default checks.suite.RANDOM_LINKS, the planar arms')."""
    if checks is not None:
        from ..checks.suite import RANDOM_LINKS
        out["checks"] = checks
        out["check_sample"] = {"random_arms": random_arms,
                               "random_links": list(random_links or RANDOM_LINKS),
                               "parameters_set_to_1": [p for p, v in out["parameters"].items()
                                                       if v is None]}
    if claims is not None:
        out["claims"] = claims
    if notation is not None:
        out["notation"] = notation
    if trajectory is not None:
        out["trajectory"] = trajectory
    return out


def _portable(path: str) -> str:
    """The path relative to the working folder, or its name: outputs hold no absolute paths."""
    p = os.path.abspath(path)
    here = os.getcwd()
    return os.path.relpath(p, here) if p.startswith(here + os.sep) else os.path.basename(p)


def dumps(data: dict[str, Any]) -> str:
    return json.dumps(data, indent=1, ensure_ascii=False, sort_keys=False) + "\n"
