"""The rendering context: what the templates may show, built from results.json alone.

Templates receive LaTeX strings and formatted numbers, never a computation of their own; the
context is plain data so that a template edit re-renders without re-deriving anything.
"""
from __future__ import annotations

import math
import re
from typing import Any

from .formulas import FORMULAS
from .glossary import glossary
from ..code.names import appendix  # the generated code's appendix
from ..notation import bound, cost_letters, decimal_digits, number, unit
from .layout import table_fits, too_long
from .markup import code as code_span
from .markup import plain, text
from .review import review

# What each rule minimises, as the report writes it (x = q̈ or τ).
DEFINITIONS = {
    "joint": r"\tfrac{1}{2}\,\ddot{q}^{\top} \ddot{q}",
    "absolute": r"\tfrac{1}{2}\,\ddot{\theta}^{\top} \ddot{\theta}"
                r" = \tfrac{1}{2}\,\ddot{q}^{\top} A^{\top} A\, \ddot{q}",
    "inertia": r"\tfrac{1}{2}\,\ddot{q}^{\top} M(q)\, \ddot{q}",
    "torque": r"\tfrac{1}{2}\,\tau^{\top} \tau",
    "weight": r"\tfrac{1}{2}\,\ddot{q}^{\top} W \ddot{q}",
    "torque_weight": r"\tfrac{1}{2}\,\tau^{\top} W_{\tau}\, \tau",
}
ACCELERATION_UNIT = r"\mathrm{rad/s^2}"
TORQUE_UNIT = r"\mathrm{N\,m}"
TASK_UNIT = r"\mathrm{m/s^{2}}"  # of p̈ and b: its numbers in an exact form are in m/s²
# The units of each rule's cost value and multiplier, with lengths in m, masses in kg and
# weights given as plain numbers. λ is the gradient of the cost's minimum with respect to the
# task b (m/s²), so its unit is the cost's over m/s². The radian stays where a quantity is made
# of angles alone and, as usual, drops out beside masses (M q̈ in N m).
ANGLES = (r"\mathrm{rad^2/s^4}", r"\mathrm{rad^2/(m\,s^2)}")
TORQUES = (r"\mathrm{N^2\,m^2}", r"\mathrm{N^2\,m\,s^2}")
COST_UNITS = {"joint": ANGLES, "absolute": ANGLES, "weight": ANGLES,
              "inertia": (r"\mathrm{kg\,m^2/s^4}", r"\mathrm{N}"),
              "torque": TORQUES, "torque_weight": TORQUES}


def column(entries: list[dict]) -> str:
    """A column vector of exact entries; decimals where an entry is past the size budget."""
    return r"\begin{pmatrix} " + r" \\ ".join(_shown(e) for e in entries) + r" \end{pmatrix}"


def numeric_column(entries: list[dict], digits: int = 4) -> str | None:
    if any(e["value"] is None for e in entries):
        return None
    return r"\begin{pmatrix} " + r" \\ ".join(number(e["value"], digits) for e in entries) + \
        r" \end{pmatrix}"


def _shown(e: dict) -> str:
    if e.get("exact_displayed", True) or e["value"] is None:
        return e["latex"]
    return number(e["value"], decimal_digits(e))


def _decimals(entries: list[dict]) -> dict[str, int] | None:
    """The significant digits of the entries shown as decimals: `shown` in the report (the
    fewest of them) and `certain` in results.json (the fewest, none for exact forms); `all`,
    whether every entry is a decimal."""
    shown = [e for e in entries if not e.get("exact_displayed", True) and e["value"] is not None]
    if not shown:
        return None
    certain = [e["digits"] for e in shown if e.get("digits")]
    return {"shown": min(decimal_digits(e) for e in shown),
            "certain": min(certain) if certain else None,
            "all": len(shown) == len(entries)}  # or only the entries too long to print


def grid(m: dict) -> str:
    """A matrix of exact entries; decimals where an entry is past the size budget."""
    return r"\begin{pmatrix}" + r" \\ ".join(" & ".join(_shown(e) for e in row)
                                               for row in m["entries"]) + r"\end{pmatrix}"


def _zero(e: dict) -> bool:
    return e["srepr"] == "Integer(0)"


def _factor(e: dict, first: bool) -> str:
    """An entry as a factor of a product: in parentheses where it is a sum, or a negative
    number after the first factor."""
    tex = _shown(e)
    if e["srepr"].startswith("Add(") or (not first and tex.lstrip().startswith("-")):
        return r"\left(" + tex + r"\right)"
    return tex


def _sum(terms: list[str]) -> str:
    """LaTeX of a sum of terms, each LaTeX, a leading minus taken as the sign."""
    if not terms:
        return "0"
    out = terms[0]
    for t in terms[1:]:
        t = t.strip()
        out += " - " + t[1:].lstrip() if t.startswith("-") else " + " + t
    return out


def _tau_rows(s: dict, steps: dict, at: dict) -> list[dict[str, str]] | None:
    """Each torque worked out: τ_i = Σ_j M_ij q̈_j + h_i, the products as they stand, the same
    term by term, and the sum (what the verifier checks every side of); none where an entry
    is shown as a decimal."""
    M, qdd = at["M"]["entries"], s["qdd"]
    h = [row[0] for row in at["h"]["entries"]]
    shown = [*(e for row in M for e in row), *qdd, *h, *s["tau"],
             *(e for row in steps["tau_terms"] for e in row)]
    if not all(e.get("exact_displayed", True) for e in shown):
        return None  # rounded factors would not multiply to the rounded torques
    rows = []
    for i, row in enumerate(M):
        used = [j for j, e in enumerate(row) if not _zero(e) and not _zero(qdd[j])]
        tail = [] if _zero(h[i]) else [_shown(h[i])]
        products = [_factor(row[j], True) + r" \cdot " + _factor(qdd[j], False) for j in used]
        terms = [_shown(steps["tau_terms"][i][j]) for j in used]
        rows.append({"i": i + 1, "products": _sum(products + tail), "terms": _sum(terms + tail),
                     "result": _shown(s["tau"][i])})
    return rows


def _steps(s: dict, at: dict) -> dict[str, Any] | None:
    """The steps of a cost's solution (results' `steps`) as the templates show them."""
    st = s.get("steps")
    if not st:
        return None
    return {"Q": grid(st["Q"]), "Q_inv": grid(st["Q_inv"]), "JQJ": grid(st["JQJ"]),
            "JQJ_inv": grid(st["JQJ_inv"]), "f": column(st["f"]), "rhs": column(st["rhs"]),
            "constant": _shown(st["constant"]), "qdd_load": column(st["qdd_load"]),
            "tau_rows": _tau_rows(s, st, at),
            "load_is_zero": all(_zero(e) for e in st["qdd_load"]),
            "norm_qdd_load": number(st["norms"]["qdd_load"]["value"]),
            "norm_qdd_task": number(st["norms"]["qdd_task"]["value"])}


def _label(cid: str, label: str, data: dict, edition: str) -> str:
    """A cost's label in the edition's words (`editions.<edition>.costs.<id>.label`), else the
    file's."""
    own = data.get("editions", {}).get(edition, {}).get("costs", {}).get(cid, {})
    return text(own.get("label") or label)


def _cost(cid: str, s: dict, letter: str, at: dict, label: str) -> dict[str, Any]:
    n = len(s["qdd"])
    value_unit, lam_unit = COST_UNITS[s["rule"]]
    return {
        "id": cid, "rule": s["rule"], "kind": s["kind"], "label": label,
        "letter": letter,
        "definition": DEFINITIONS[s["rule"]],
        "at_values": s.get("at_parameter_values", False),
        "method": s.get("method", "closed form"),
        "W": s["W"]["latex"], "W_is_identity": _is_identity(s["W"]),
        "qdd": column(s["qdd"]), "qdd_numeric": numeric_column(s["qdd"]),
        "tau": column(s["tau"]), "tau_numeric": numeric_column(s["tau"]),
        "lam": column(s["lambda"]), "lam_numeric": numeric_column(s["lambda"]),
        "value": _shown(s["cost"]), "value_numeric": number(s["cost"]["value"]),
        # entries past the size budget are decimals where they have a value
        "decimals_only": _decimals(s["qdd"] + s["tau"] + s["lambda"] + [s["cost"]]) is not None,
        "decimals": _decimals(s["qdd"] + s["tau"] + s["lambda"] + [s["cost"]]),
        "long": any(e.get("long", False) and _shown(e) == e["latex"]
                    for e in s["qdd"] + s["tau"] + s["lambda"] + [s["cost"]]),
        "qdd_entries": [_cell(e) for e in s["qdd"]],
        "tau_entries": [_cell(e) for e in s["tau"]],
        "norm_qdd": number(s["norms"]["qdd"]), "norm_tau": number(s["norms"]["tau"]),
        "norm_qdd_value": s["norms"]["qdd"], "norm_tau_value": s["norms"]["tau"],
        "n": n,
        "steps": _steps(s, at),
        "value_unit": value_unit, "lam_unit": lam_unit,
    }


def _summary_table(costs: list[dict], key: str) -> str:
    """How the summary shows `key` (q̈ or τ) per cost: `both` (an exact row and a row of
    numbers), `numbers` (the exact entries too wide for the table), `exact` (no values to show
    numbers of) or `none` (no values, and the exact entries too wide). An entry too long to
    print stands as a short note in its cell (layout.too_long). Alike in both editions: the
    rows are labelled by the letter and a few words."""
    values = all(e["float"] is not None for c in costs for e in c[f"{key}_entries"])
    rows = [[f"$H_{{{c['letter']}}}$ (accelerations)"]
            + ["(too long)" if e["too_long"] else f"${e['latex']}$" for e in c[f"{key}_entries"]]
            + [f"${c[f'norm_{key}']}$"] for c in costs]
    fits = table_fits(rows)
    if values:
        return "both" if fits else "numbers"
    return "exact" if fits else "none"


def _cell(e: dict) -> dict[str, Any]:
    return {"latex": _shown(e), "value": number(e["value"]), "float": e["value"],
            "too_long": too_long(_shown(e))}


def _is_identity(W: dict) -> bool:
    rows = W["entries"]
    return all(e["srepr"] == ("Integer(1)" if i == j else "Integer(0)")
               for i, row in enumerate(rows) for j, e in enumerate(row))


def _check(c: dict) -> dict[str, Any]:
    """A check's row: its largest relative error as a bound where it is under the check's
    display bound (notation.bound; results.json keeps the digits, absolute ones too)."""
    return {**c, "rel": bound(c["max_rel_error"], c["display_bound"]),
            "tol": f"{c['tolerance']:.0e}", "h": "—" if c["step"] is None else f"{c['step']:.1e}",
            "verdict": "pass" if c["passed"] else "FAIL"}


def report_context(results: dict[str, Any], *, provenance: dict[str, str], figures: dict[str, str],
          edition: str = "en") -> dict[str, Any]:
    """The context for one report. `figures` maps a figure's name to its relative path."""
    sols = results["solutions"]
    general, at = results["model"]["general"], results["model"]["at_state"]
    letters = cost_letters(results.get("cost_order") or [*sols, *results.get("unsolved", {})])
    costs = [_cost(cid, s, letters[cid], at, _label(cid, s["label"], results, edition))
             for cid, s in sols.items()]
    n = results["robot"]["dof"]
    smallest = {key: min((c for c in costs if c[f"norm_{key}_value"] is not None),
                         key=lambda c: c[f"norm_{key}_value"], default=None)
                for key in ("qdd", "tau")}
    checks = [_check(c) for c in results.get("checks", [])]
    words = glossary(edition)
    # Not redundant (as many joints as task coordinates): J is square and every cost must give
    # q̈ = J⁻¹(p̈ − J̇q̇). Whether they do is read off the exact results, not assumed.
    first = next(iter(sols.values()), None)
    agree = all([e["srepr"] for e in s["qdd"]] == [e["srepr"] for e in first["qdd"]]
                for s in sols.values())
    unsolved = [{"id": cid, "rule": u["rule"], "kind": u["kind"],
                 "label": _label(cid, u["label"], results, edition),
                 "letter": letters[cid],
                 "definition": DEFINITIONS[u["rule"]], "reason": text(u["reason"])}
                for i, (cid, u) in enumerate(results.get("unsolved", {}).items())]
    return {
        **_problem(results, edition),
        "joints": list(range(1, n + 1)),
        "redundant": n > len(results["state"]["pdd"]), "costs_agree": agree,
        "symbolic_parameters": [k for k, v in results["parameters"].items() if v is None],
        "at_rest": all(e["srepr"] == "Integer(0)" for e in results["state"]["qd"]),
        "general": {k: v["latex"] for k, v in general.items()},
        "general_entries": {k: _entries(v) for k, v in general.items()},
        # a formula too long for one line (results.json `long`): the layout is the templates'
        "general_long": {k: any(e.get("long", False) for row in v["entries"] for e in row)
                         for k, v in general.items()},
        "absolute_map": _absolute_map(n),
        "at": {k: v["latex"] for k, v in at.items()},
        "at_numeric": {k: _numeric_matrix(v) for k, v in at.items()},
        "costs": costs, "cost": {c["id"]: c for c in costs}, "unsolved": unsolved,
        "smallest": smallest,
        "acceleration_unit": ACCELERATION_UNIT, "torque_unit": TORQUE_UNIT,
        "summary_table": (table := {key: _summary_table(costs, key) for key in ("qdd", "tau")}),
        "summary_exact": {key: table[key] in ("both", "exact") for key in table},
        "formulas": {f.id.split(".", 1)[1]: f.latex for f in FORMULAS},
        "checks": checks,
        "checks_assignment": [c for c in checks if c["scope"] == "assignment"],
        "checks_random": [c for c in checks if c["scope"] == "random"],
        "checks_passed": all(c["passed"] for c in checks),
        "random_cases": results.get("check_sample", {}).get("random_arms", 0),
        "random_links": results.get("check_sample", {}).get("random_links", [2, 6]),
        "parameters_set_to_1": results.get("check_sample", {}).get("parameters_set_to_1", []),
        "motion": _motion(results.get("trajectory"), costs),
        **review(results, edition, letters, {c["id"]: c for c in costs}, words),
        "glossary": {section: {k: text(v) for k, v in terms.items()}
                     for section, terms in words.items()},
        "task_unit": TASK_UNIT,
        "comparison": _comparison(results.get("comparison"), costs),
        "figures": figures,
        "provenance": _provenance(provenance, results),
        "code": appendix(results["name"], [(c["id"], c["letter"]) for c in costs],
                         [k for k, v in results["parameters"].items() if v is None]),
    }


def _provenance(provenance: dict[str, str], data: dict[str, Any]) -> dict[str, Any]:
    """What the report was made from and by, for its provenance appendix: the files (as code,
    with their sha256), the versions, and the date (also as `year`, `month`, `day`)."""
    date = re.fullmatch(r"(\d{4})-(\d{2})-(\d{2})", provenance.get("build_date", ""))
    year, month, day = (int(x) for x in date.groups()) if date else (None, None, None)
    claims = (data.get("submission") or {}).get("claims_file")
    return {**provenance, "assignment": text(provenance.get("assignment", "")),
            "assignment_code": code_span(provenance.get("assignment", "")),
            "claims_code": code_span(claims) if claims else "",
            "year": year, "month": month, "day": day}


def _problem(data: dict[str, Any], edition: str) -> dict[str, Any]:
    """What the problem states, as the templates show it: words, parameters, arm, state, task
    (of results.json or of results.serialise.statement, which have these keys alike)."""
    own = data.get("editions", {}).get(edition, {})
    return {
        "name": data["name"], "title": text(own.get("title", data["title"])),
        "course": text(own.get("course", data.get("course", ""))),
        "title_text": plain(own.get("title", data["title"])),
        "description": text(own.get("description", data.get("description", ""))),
        "edition": edition, "n": data["robot"]["dof"],
        "parameters": [{"name": k, **v, "value": number(data["parameters"][k])
                        if data["parameters"][k] is not None else None,
                        "exact": v["exact"]["latex"] if v["exact"] else None,
                        "unit": text(unit(v["unit"])),
                        "description": text(own.get("parameters", {}).get(k, {}).get(
                            "description", v["description"]))}
                       for k, v in data["parameter_info"].items()],
        "links": data["robot"].get("links", []),
        **_arm(data["robot"]),
        "gravity": column(data["robot"]["gravity"]),
        "q": column(data["state"]["q"]), "qd": column(data["state"]["qd"]),
        "pdd": column(data["state"]["pdd"]), "task_rows": len(data["state"]["pdd"]),
    }


def _arm(robot: dict[str, Any]) -> dict[str, Any]:
    """A spatial arm (results' robot.dh and robot.joints) as the templates show it: `spatial`,
    its convention, and one row per joint, each number LaTeX (the joint
    variable q_i added to θ_i or d_i by the joint's type)."""
    if "joints" not in robot:
        return {"spatial": False, "convention": None, "chain": [], "prismatic": [],
                "task_axes": ["x", "y"], "task_free": [], "task_angular": []}
    rows = []
    for i, j in enumerate(robot["joints"], start=1):
        variable = "theta" if j["type"] == "revolute" else "d"
        moving = {k: j[k]["latex"] if k != variable else
                  (f"q_{{{i}}}" if _zero(j[k]) else f"{j[k]['latex']} + q_{{{i}}}")
                  for k in ("a", "alpha", "d", "theta")}
        rows.append({"i": i, "type": j["type"], "revolute": j["type"] == "revolute", **moving,
                     "mass": j["mass"]["latex"], "com_row": _row(j["com"]),
                     "inertia_diagonal": _row([j["inertia"]["entries"][k][k] for k in range(3)]),
                     "inertia_products": _row([j["inertia"]["entries"][r][c]
                                               for r, c in ((0, 1), (0, 2), (1, 2))]),
                     "products_zero": all(_zero(j["inertia"]["entries"][r][c])
                                          for r, c in ((0, 1), (0, 2), (1, 2))),
                     "origins": [{"xyz": _row(o[:3]), "rpy": _row(o[3:])}
                                 for o in j.get("origins", [])],
                     "axis_row": _row(j["axis"]) if "axis" in j else None})
    return {"spatial": True, "convention": robot["dh"], "chain": rows,
            "tool_row": _row(robot["tool"]),
            "prismatic": [r["i"] for r in rows if not r["revolute"]],
            # the tool point's coordinates the task prescribes, those it leaves free, and the
            # axes of the last frame's angular acceleration it prescribes (wx: x)
            "task_axes": [a for a in robot["task"] if a in ("x", "y", "z")],
            "task_free": [a for a in ("x", "y", "z") if a not in robot["task"]],
            "task_angular": [a[1:] for a in robot["task"] if a.startswith("w")]}


def _row(entries: list[dict]) -> str:
    """A short vector written in a line: (a, b, c), a fraction whose decimal ends as that
    decimal (119/2500 as 0.0476, exactly: a URDF's numbers read as they were written)."""
    return r"\left(" + ", ".join(_terminating(e) or _shown(e) for e in entries) + r"\right)"


_RATIONAL = re.compile(r"Rational\((-?\d+), (\d+)\)")


def _terminating(e: dict) -> str | None:
    """The exact decimal of a rational entry whose denominator is 2^a 5^b (at most 8 digits
    after the point), else None."""
    match = _RATIONAL.fullmatch(e["srepr"])
    if not match:
        return None
    p, q = int(match[1]), int(match[2])
    for places in range(1, 9):
        if p * 10**places % q == 0:
            digits = str(abs(p) * 10**places // q).rjust(places + 1, "0")
            return ("-" if p < 0 else "") + digits[:-places] + "." + digits[-places:]
    return None


def handout_context(problem: dict[str, Any], *, provenance: dict[str, str],
                    figures: dict[str, str], edition: str = "en") -> dict[str, Any]:
    """The context of a problem sheet (handout.md.j2) from the problem alone
    (results.serialise.statement): no model, solution, check or claim is in it. Each cost has
    what the report's costs have of the statement: its letter, label, definition and weight."""
    letters = cost_letters(problem["costs"])
    costs = [{"id": cid, "rule": c["rule"], "kind": c["kind"],
              "label": _label(cid, c["label"], problem, edition),
              "letter": letters[cid], "definition": DEFINITIONS[c["rule"]],
              "W": c["W"]["latex"] if c["W"] is not None else None}
             for cid, c in problem["costs"].items()]
    return {**_problem(problem, edition), "costs": costs, "variant": None, "figures": figures,
            "provenance": _provenance(provenance, problem)}


def _comparison(data: dict | None, costs: list[dict]) -> dict[str, Any] | None:
    """Why the costs differ: the cost on τ with the largest ‖q̈‖ against the cost on q̈ with
    the largest, and the parts of the first one's q̈ (the task's and the load's)."""
    if not data:
        return None
    torque = max((c for c in costs if c["kind"] == "torque" and c["norm_qdd_value"] is not None),
                 key=lambda c: c["norm_qdd_value"], default=None)
    accel = max((c for c in costs if c["kind"] == "acceleration"
                 and c["norm_qdd_value"] is not None),
                key=lambda c: c["norm_qdd_value"], default=None)
    if torque is None or accel is None or torque["steps"] is None:
        return None
    return {"ratio": number(data["qdd_ratio"]["value"]), "torque": torque,
            "acceleration": accel}


def _power(x: float | None) -> str:
    """LaTeX of a tolerance: 10^{-9} where it is a power of ten, else its number."""
    if not x:
        return "0" if x == 0 else ""
    exponent = round(math.log10(x))
    return f"10^{{{exponent}}}" if math.isclose(x, 10.0 ** exponent, rel_tol=1e-12) \
        else number(x, 3)


def _motion(data: dict | None, costs: list[dict]) -> dict[str, Any] | None:
    """The simulated motion, per cost, with its numbers formatted for tables and prose."""
    if not data:
        return None
    letters = {c["id"]: c["letter"] for c in costs}
    rows = []
    for cid, s in data["summary"].items():
        rows.append({"id": cid, "letter": letters.get(cid, cid), "verdict": s["verdict"],
                     "completed": s["completed"],
                     "stopped": s["stopped"]["message"] if s["stopped"] else "",
                     "stop_time": number(s["stopped"]["time"], 3) if s["stopped"] else "",
                     "peak_speed": number(s["max_joint_speed"], 3),
                     "peak_speed_time": number(s["max_joint_speed_time"], 3),
                     "needed": number(s["task_joint_speed"], 3),
                     "ratio": number(s["speed_ratio"], 3),
                     "peak_torque": number(s["max_torque"], 3),
                     "peak_torque_time": number(s["max_torque_time"], 3),
                     "final_speed": bound(s["final_joint_speed"],
                                          s["display_bounds"]["final_joint_speed"]),
                     "tracking": bound(s["max_position_error"],
                                       s["display_bounds"]["max_position_error"]),
                     "acceleration_error": _motion_check(s["checks"]["acceleration_match"]),
                     "energy_error": _motion_check(s["checks"]["energy_balance"]),
                     "checks_passed": all(k["passed"] for k in s["checks"].values())})
    grows = [r for r in rows if r["verdict"] != "bounded"]
    start = data["motion"]
    integrator = start.get("integrator", {})
    return {**start, "duration_text": number(start["duration"], 3),
            "turns_text": number(start["turns"], 3) if start.get("turns") is not None else "",
            "ramp_text": number(start["ramp"], 3) if start.get("ramp") else "",
            "growth_text": number(start.get("growth_factor", 3.0), 3),
            "speed_bound_text": number(start.get("speed_bound", 100.0), 3),
            "rtol": _power(integrator.get("rtol")), "atol": _power(integrator.get("atol")),
            "at_rest": start.get("at_rest", True),
            "initial_tip_speed": number(start.get("initial_tip_speed"), 3),
            "initial_joint_speed": number(start.get("initial_joint_speed"), 3),
            "rows": rows, "bounded": [r for r in rows if r["verdict"] == "bounded"],
            "grows": grows, "worst": max(rows, key=lambda r: float(r["ratio"])) if rows else None,
            "rule": data["verdict_rule"],
            "checks_passed": all(r["checks_passed"] for r in rows)}


def _motion_check(c: dict) -> str:
    return bound(c["relative_error"], c["display_bound"])


def _entries(m: dict) -> list[dict[str, Any]]:
    """Entries (i, j from 1) of a matrix; a symmetric matrix lists its upper triangle only."""
    rows = m["entries"]
    symmetric = len(rows) == len(rows[0]) and all(
        rows[i][j]["srepr"] == rows[j][i]["srepr"] for i in range(len(rows)) for j in range(i))
    out = []
    for i, row in enumerate(rows):
        for j, e in enumerate(row):
            if symmetric and j < i:
                continue
            index = f"{i + 1}" if len(row) == 1 else f"{i + 1}{j + 1}"
            out.append({"i": i + 1, "j": j + 1, "index": index, "latex": e["latex"],
                        "zero": e["srepr"] == "Integer(0)", "long": e.get("long", False)})
    return out


def _absolute_map(n: int) -> str:
    rows = [" & ".join("1" if j <= i else "0" for j in range(n)) for i in range(n)]
    return r"\begin{pmatrix} " + r" \\ ".join(rows) + r" \end{pmatrix}"


def _numeric_matrix(m: dict) -> str | None:
    rows = m["entries"]
    if any(e["value"] is None for row in rows for e in row):
        return None
    return r"\begin{pmatrix} " + r" \\ ".join(" & ".join(number(e["value"]) for e in row)
                                              for row in rows) + r" \end{pmatrix}"
