"""What a results.json read from disk must be before a report is made of it (JSON Schema).

`report` renders a results.json that another process wrote, or that someone edited: it is input,
validated like any input, with bounds on every size, so that a damaged or hostile file ends in one
message (exit 2), never in a traceback, a hang, or a file written outside the report folder. The
schema holds what the report stage reads; anything else the file holds is ignored.
"""
from __future__ import annotations

from typing import Any

from jsonschema import Draft202012Validator

from ..errors import InputError

# How a solution was computed: symbolic.solutions.METHODS (not imported: no sympy here).
METHODS = ("closed form", "exact at the parameter values", "decimals", "too large")
MAX_DOF = 12          # joints (the assignment allows fewer)
MAX_TEXT = 200_000    # characters of one text field
MAX_FORMULA = 16_000_000  # of an exact quantity's LaTeX or srepr (a seven-joint arm's C: 8 M)
MAX_ITEMS = 10_000    # items of a list (checks, claims, samples)
NAME = r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$(?!\n)"  # no newline after it

TEXT = {"type": "string", "maxLength": MAX_TEXT}
FORMULA = {"type": "string", "maxLength": MAX_FORMULA}
NUMBER = {"type": "number"}
MAYBE_NUMBER = {"type": ["number", "null"]}
ENTRY = {"type": "object", "required": ["latex", "srepr", "value"],
         "properties": {"latex": FORMULA, "srepr": FORMULA, "value": MAYBE_NUMBER,
                        "exact_displayed": {"type": "boolean"}}}
VECTOR = {"type": "array", "items": ENTRY, "minItems": 1, "maxItems": MAX_DOF}
TWO = {"type": "array", "items": ENTRY, "minItems": 2, "maxItems": 2}
TASK = {"type": "array", "items": ENTRY, "minItems": 1, "maxItems": 6}  # the plane, or space
THREE = {"type": "array", "items": ENTRY, "minItems": 3, "maxItems": 3}
MATRIX = {"type": "object", "required": ["latex", "shape", "entries"],
          "properties": {"latex": FORMULA,
                         "shape": {"type": "array", "minItems": 2, "maxItems": 2,
                                   "items": {"type": "integer", "minimum": 1,
                                             "maximum": MAX_DOF}},
                         "entries": {"type": "array", "minItems": 1, "maxItems": MAX_DOF,
                                     "items": {"type": "array", "minItems": 1,
                                               "maxItems": MAX_DOF, "items": ENTRY}}}}
POINTS = {"type": "array", "maxItems": MAX_DOF + 1,
          "items": {"type": "array", "minItems": 2, "maxItems": 2, "items": NUMBER}}
POINTS_3D = {"type": "array", "maxItems": 2 * MAX_DOF + 2,  # a spatial arm's (serialise)
             "items": {"type": "array", "minItems": 3, "maxItems": 3, "items": NUMBER}}
MODEL_KEYS = ["p", "J", "Jdot_qd", "M", "C", "g"]
NORM = {"type": "object", "required": ["value"], "properties": {"value": MAYBE_NUMBER}}
STEPS = {"type": "object",
         "required": ["Q", "f", "constant", "Q_inv", "JQJ", "JQJ_inv", "rhs", "qdd_load",
                      "tau_terms", "norms"],
         "properties": {"Q": MATRIX, "f": VECTOR, "constant": ENTRY, "Q_inv": MATRIX,
                        "JQJ": MATRIX, "JQJ_inv": MATRIX, "rhs": TASK, "qdd_load": VECTOR,
                        "tau_terms": {"type": "array", "minItems": 1, "maxItems": MAX_DOF,
                                      "items": VECTOR},
                        "norms": {"type": "object", "required": ["qdd_load", "qdd_task"],
                                  "properties": {"qdd_load": NORM, "qdd_task": NORM}}}}
SOLUTION = {"type": "object",
            "required": ["kind", "rule", "label", "W", "qdd", "tau", "lambda", "cost", "norms"],
            "properties": {"kind": {"enum": ["acceleration", "torque"]},
                           "rule": {"enum": ["joint", "absolute", "inertia", "torque", "weight",
                                             "torque_weight"]},
                           "label": TEXT, "at_parameter_values": {"type": "boolean"},
                           "method": {"enum": list(METHODS)}, "reason": TEXT,
                           "W": MATRIX, "qdd": VECTOR, "tau": VECTOR, "lambda": TASK,
                           "cost": ENTRY, "steps": {"oneOf": [{"type": "null"}, STEPS]},
                           "norms": {"type": "object", "required": ["qdd", "tau"],
                                     "properties": {"qdd": MAYBE_NUMBER, "tau": MAYBE_NUMBER}}}}
CHECK = {"type": "object",
         "required": ["name", "method", "scope", "cases", "step", "max_abs_error",
                      "max_rel_error", "tolerance", "passed", "worst_case", "floor",
                      "display_bound"],
         "properties": {"name": TEXT, "method": TEXT, "scope": {"enum": ["assignment", "random"]},
                        "cases": {"type": "integer", "minimum": 0}, "step": MAYBE_NUMBER,
                        "max_abs_error": NUMBER, "max_rel_error": NUMBER, "tolerance": NUMBER,
                        "passed": {"type": "boolean"}, "worst_case": TEXT, "floor": TEXT,
                        "display_bound": NUMBER}}
CLAIM = {"type": "object", "required": ["id", "section", "kind", "verdict"],
         "properties": {"id": TEXT, "section": TEXT, "kind": TEXT,
                        "verdict": {"enum": ["correct", "wrong", "unparsed"]},
                        "cost": {"type": ["string", "null"], "maxLength": 100}},
         "additionalProperties": {"type": ["string", "number", "boolean", "null", "array",
                                           "object"]}}
MOTION_SUMMARY = {"type": "object",
                  "required": ["verdict", "completed", "stopped", "max_joint_speed",
                               "max_joint_speed_time", "task_joint_speed", "speed_ratio",
                               "max_torque", "max_torque_time", "final_joint_speed",
                               "max_position_error", "checks"],
                  "properties": {"verdict": TEXT, "completed": {"type": "boolean"},
                                 "stopped": {"type": ["object", "null"]},
                                 "checks": {"type": "object", "maxProperties": 20,
                                            "additionalProperties": {
                                                "type": "object",
                                                "required": ["passed"],
                                                "properties": {"passed": {"type": "boolean"}}}},
                                 **{k: NUMBER for k in (
                                     "max_joint_speed", "max_joint_speed_time",
                                     "task_joint_speed", "speed_ratio", "max_torque",
                                     "max_torque_time", "final_joint_speed",
                                     "max_position_error")}}}

SCHEMA: dict[str, Any] = {
    "type": "object",
    "required": ["name", "title", "source", "parameters", "parameter_info", "robot", "state",
                 "model", "solutions"],
    "properties": {
        "name": {"type": "string", "pattern": NAME},
        "title": TEXT, "description": TEXT, "code_version": TEXT,
        "course": TEXT,
        "editions": {"type": "object", "maxProperties": 10,
                     "additionalProperties": {"type": "object", "properties": {
                         "parameters": {"type": "object", "maxProperties": 100,
                                        "additionalProperties": {
                                            "type": "object",
                                            "additionalProperties": TEXT}},
                         "costs": {"type": "object", "maxProperties": 50,
                                   "additionalProperties": {"type": "object",
                                                            "additionalProperties": TEXT}}},
                                              "additionalProperties": TEXT}},
        "source": {"type": "object", "required": ["path", "sha256"],
                   "properties": {"path": TEXT, "sha256": TEXT}},
        "parameters": {"type": "object", "maxProperties": 100,
                       "additionalProperties": MAYBE_NUMBER},
        "parameter_info": {"type": "object", "maxProperties": 100,
                           "additionalProperties": {
                               "type": "object",
                               "required": ["latex", "exact", "unit", "description"],
                               "properties": {"latex": TEXT, "unit": TEXT, "description": TEXT,
                                              "exact": {"oneOf": [ENTRY, {"type": "null"}]}}}},
        "robot": {"oneOf": [
            {"type": "object", "required": ["dof", "gravity", "links"],
             "properties": {"dof": {"type": "integer", "minimum": 2, "maximum": MAX_DOF},
                            "gravity": TWO,
                            "links": {"type": "array", "minItems": 2, "maxItems": MAX_DOF,
                                      "items": {"type": "object",
                                                "required": ["length", "mass", "com",
                                                             "inertia"],
                                                "additionalProperties": ENTRY}}}},
            {"type": "object", "required": ["dof", "gravity", "dh", "tool", "task", "joints"],
             "properties": {"dof": {"type": "integer", "minimum": 1, "maximum": MAX_DOF},
                            "gravity": THREE,
                            "dh": {"enum": ["standard", "modified", "urdf"]},
                            "tool": THREE,
                            "task": {"type": "array",
                                     "items": {"enum": ["x", "y", "z", "wx", "wy", "wz"]},
                                     "minItems": 1, "maxItems": 6, "uniqueItems": True},
                            "joints": {"type": "array", "minItems": 1, "maxItems": MAX_DOF,
                                       "items": {"type": "object",
                                                 "required": ["type", "a", "alpha", "d",
                                                              "theta", "mass", "com",
                                                              "inertia"],
                                                 "properties": {
                                                     "type": {"enum": ["revolute",
                                                                       "prismatic"]},
                                                     **{k: ENTRY for k in (
                                                         "a", "alpha", "d", "theta",
                                                         "mass")},
                                                     "com": THREE, "inertia": MATRIX,
                                                     "origins": {
                                                         "type": "array", "maxItems": 100,
                                                         "items": {
                                                             "type": "array", "items": ENTRY,
                                                             "minItems": 6, "maxItems": 6}},
                                                     "axis": THREE}}}}}]},
        "geometry": {"oneOf": [{"type": "null"},
                               {"type": "object", "required": ["joints", "coms"],
                                "additionalProperties": False,
                                "properties": {"joints": POINTS, "coms": POINTS}},
                               {"type": "object", "required": ["path", "joints", "coms"],
                                "additionalProperties": False,
                                "properties": {"path": POINTS_3D, "joints": POINTS_3D,
                                               "coms": POINTS_3D}}]},
        "state": {"type": "object", "required": ["q", "qd", "pdd"],
                  "properties": {"q": VECTOR, "qd": VECTOR, "pdd": TASK}},
        "model": {"type": "object", "required": ["general", "at_state"],
                  "properties": {
                      "general": {"type": "object", "required": MODEL_KEYS,
                                  "additionalProperties": MATRIX},
                      "at_state": {"type": "object", "required": MODEL_KEYS + ["h"],
                                   "additionalProperties": MATRIX},
                      "condition_number": MAYBE_NUMBER}},
        "solutions": {"type": "object", "minProperties": 0, "maxProperties": 50,
                      "propertyNames": {"pattern": NAME}, "additionalProperties": SOLUTION},
        "unsolved": {"type": "object", "maxProperties": 50, "propertyNames": {"pattern": NAME},
                     "additionalProperties": {
                         "type": "object", "required": ["kind", "rule", "label", "reason"],
                         "properties": {"kind": {"enum": ["acceleration", "torque"]},
                                        "rule": SOLUTION["properties"]["rule"], "label": TEXT,
                                        "method": {"const": "too large"}, "reason": TEXT}}},
        "comparison": {"oneOf": [{"type": "null"},
                                 {"type": "object", "required": ["qdd_ratio"],
                                  "properties": {"qdd_ratio": NORM}}]},
        "checks": {"type": "array", "maxItems": MAX_ITEMS, "items": CHECK},
        "check_sample": {"type": "object",
                         "properties": {"random_arms": {"type": "integer", "minimum": 0},
                                        "random_links": {"type": "array", "maxItems": 2,
                                                         "items": {"type": "integer"}},
                                        "parameters_set_to_1": {"type": "array",
                                                                "maxItems": 100,
                                                                "items": TEXT}}},
        "claims": {"type": "array", "maxItems": MAX_ITEMS, "items": CLAIM},
        "notation": {"type": "array", "maxItems": MAX_ITEMS,
                     "items": {"type": "object", "required": ["written", "meant", "here"],
                               "properties": {"written": TEXT, "meant": TEXT, "here": TEXT,
                                              "meant_zh": TEXT,
                                              "claims": {"type": "array",
                                                         "maxItems": MAX_ITEMS,
                                                         "items": TEXT}}}},
        "trajectory": {"type": "object", "required": ["motion", "summary", "verdict_rule"],
                       "properties": {"motion": {"type": "object",
                                                 "required": ["duration", "description",
                                                              "law"],
                                                 "properties": {"duration": NUMBER,
                                                                "description": TEXT,
                                                                "law": TEXT}},
                                      "summary": {"type": "object", "maxProperties": 50,
                                                  "additionalProperties": MOTION_SUMMARY},
                                      "verdict_rule": TEXT}},
    },
}

SERIES_SCHEMA: dict[str, Any] = {
    "type": "object", "required": ["series", "path", "duration"],
    "properties": {
        "duration": NUMBER,
        # the plane the poses are drawn in: x, y, or a spatial arm's two task coordinates
        "axes": {"type": "array", "minItems": 2, "maxItems": 2,
                 "items": {"enum": ["x", "y", "z"]}},
        "path": {"type": "array", "maxItems": MAX_ITEMS,
                 "items": {"type": "array", "minItems": 2, "maxItems": 2, "items": NUMBER}},
        "series": {"type": "object", "maxProperties": 50, "additionalProperties": {
            "type": "object", "required": ["t", "qd", "tau_norm", "position_error", "stop",
                                           "poses"],
            "properties": {"t": {"type": "array", "maxItems": MAX_ITEMS, "items": NUMBER},
                           "tau_norm": {"type": "array", "maxItems": MAX_ITEMS, "items": NUMBER},
                           "position_error": {"type": "array", "maxItems": MAX_ITEMS,
                                              "items": NUMBER},
                           "stop": MAYBE_NUMBER,
                           "qd": {"type": "array", "maxItems": MAX_ITEMS,
                                  "items": {"type": "array", "maxItems": MAX_DOF,
                                            "items": NUMBER}},
                           "poses": {"type": "array", "maxItems": MAX_ITEMS}}}},
    },
}

_RESULTS = Draft202012Validator(SCHEMA)
_SERIES = Draft202012Validator(SERIES_SCHEMA)


def validate(data: Any, *, source: str, series: Any = None, series_source: str = "") -> None:
    """Raise InputError (naming the file and the first offending key) unless `data` is a
    results.json the report can be made of, and `series` (if given) its trajectory.json."""
    for validator, value, where in ((_RESULTS, data, source), (_SERIES, series, series_source)):
        if value is None and validator is _SERIES:
            continue
        error = next(iter(sorted(validator.iter_errors(value), key=lambda e: list(e.path))),
                     None)
        if error is not None:
            key = ".".join(str(p) for p in error.absolute_path) or None
            raise InputError(f"not a results file this version can report: {error.message[:300]}",
                             file=where, key=key,
                             accepted="the results.json (and trajectory.json) that "
                                      "`python -m derivations results` writes")
    _consistent(data, source)
    _math(data, source)


# The fields that hold LaTeX the templates typeset as it is (the rest of the text goes through
# report.markup's text() and math() on its way into a report): each is checked like the math of
# any input, so that an edited results.json cannot put a command (\input, ^^5cinput) into the
# LaTeX output.
MATH_KEYS = ("latex", "computed")


def _math(data: Any, source: str, path: tuple = ()) -> None:
    from ..latex.subset import safe_math
    if isinstance(data, dict):
        for key, value in data.items():
            if key in MATH_KEYS and isinstance(value, str) and not safe_math(value):
                raise InputError("not a results file this version can report: LaTeX outside "
                                 "the accepted subset", file=source,
                                 key=".".join(map(str, (*path, key))),
                                 accepted="the results.json that `python -m derivations "
                                          "results` writes (its math uses the commands of "
                                          "latex.subset.MATH_COMMANDS only)")
            _math(value, source, (*path, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            _math(value, source, (*path, i))


def _consistent(data: dict, source: str) -> None:
    """What a schema cannot say: every vector as long as the arm has joints."""
    n = data["robot"]["dof"]
    arm = "links" if "links" in data["robot"] else "joints"
    lengths = {f"robot.{arm}": len(data["robot"][arm]),
               "state.q": len(data["state"]["q"]), "state.qd": len(data["state"]["qd"])}
    for cid, s in data["solutions"].items():
        lengths |= {f"solutions.{cid}.qdd": len(s["qdd"]), f"solutions.{cid}.tau": len(s["tau"])}
    # the tool point's coordinates the task names, or the tip's in the plane
    task = len(data["robot"]["task"]) if arm == "joints" else 2
    tasks = {"state.pdd": len(data["state"]["pdd"])}
    tasks |= {f"solutions.{cid}.lambda": len(s["lambda"]) for cid, s in data["solutions"].items()}
    for key, length in tasks.items():
        if length != task:
            raise InputError(f"has {length} entries for a task of {task} rows", file=source,
                             key=key, accepted="the results.json that `python -m derivations "
                                               "results` writes")
    for key, length in lengths.items():
        if length != n:
            raise InputError(f"has {length} entries for an arm of {n} joints (robot.dof)",
                             file=source, key=key,
                             accepted="the results.json that `python -m derivations results` "
                                      "writes")
