"""The assignment file: YAML in, a validated, immutable description of the problem out.

Every value keeps the line it came from, so that an error names the file, the key and the line.
"""
from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import sympy as sp

from ..editions import EDITIONS
from ..errors import InputError
from . import chain
from .chain import Chain
from .document import read_yaml
from .expressions import check_number, parse_expression
from .trajectory import (Trajectory, TrajectoryError, lengths_at, read_trajectory,
                         start_point, start_velocity)
from .variants import Variants, read_variants

BUILTIN_COSTS = ("joint", "absolute", "inertia", "torque")
MAX_LINKS = 10  # supported: 2 to 10 links (ten take about 10 s to derive on two cores)
TOP_KEYS = {"name", "title", "course", "description", "editions", "parameters", "robot",
            "state", "task", "costs", "trajectory", "variants"}
# What an edition may give in its own language: the words of the assignment, of its parameters
# (`parameters.<name>.description`) and of its costs (`costs.<id>.label`).
EDITION_KEYS = {"title", "course", "description", "parameters", "costs"}
NAME_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*\Z")  # \Z: no newline after it
SYMBOL_PATTERN = re.compile(r"^[A-Za-z][A-Za-z0-9_]*\Z")
RESERVED = {"pi", "q", "qd", "qdd", "t", "E", "I"}
# Names a parameter may not take: they print like the report's own symbols (q₁, q̇₁, λ₁, τ₁, θ₁).
REPORT_SYMBOL = re.compile(r"^(q|qd|qdd|lambda|tau|theta)_?\d*$")
# Names an assignment may not take: templates/<name>/ overrides would be an edition's folder.
RESERVED_NAMES = frozenset(EDITIONS) | {"base"}


@dataclass(frozen=True)
class Parameter:
    symbol: sp.Symbol
    value: sp.Expr | None  # exact; None keeps the symbol symbolic everywhere
    unit: str = ""
    description: str = ""


@dataclass(frozen=True)
class Link:
    """A rigid link: joint-to-joint length, mass, centre of mass along the link, inertia about it."""
    length: sp.Expr
    mass: sp.Expr
    com: sp.Expr
    inertia: sp.Expr


@dataclass(frozen=True)
class Robot:
    links: tuple[Link, ...]
    gravity: tuple[sp.Expr, sp.Expr]

    @property
    def dof(self) -> int:
        return len(self.links)


@dataclass(frozen=True)
class Cost:
    """A cost on q̈: ½ q̈ᵀ W q̈ (kind 'acceleration') or ½ τᵀ W τ (kind 'torque').

    `weight` is None for the costs whose weight depends on the model: joint (W = I),
    absolute (W = AᵀA) and inertia (W = M(q)); torque without a weight has W = I.
    """
    id: str
    kind: str  # "acceleration" | "torque"
    rule: str  # "joint" | "absolute" | "inertia" | "torque" | "weight" | "torque_weight"
    weight: sp.Matrix | None = None
    label: str = ""


@dataclass(frozen=True)
class Assignment:
    name: str
    title: str
    description: str
    parameters: dict[str, Parameter]
    robot: Robot | Chain  # a planar chain of links, or a DH table
    q: tuple[sp.Expr, ...]
    qd: tuple[sp.Expr, ...]
    pdd: tuple[sp.Expr, sp.Expr]
    costs: tuple[Cost, ...]
    source: str  # the path as given
    sha256: str
    lines: dict[str, int]  # key path -> line in the source
    # edition -> its title, course, description, and parameters.<name>.description and
    # costs.<id>.label in its language
    editions: dict[str, dict[str, Any]] = field(default_factory=dict)
    course: str = ""  # the course the assignment is set in, for the report's title page
    trajectory: Trajectory | None = None  # a motion to simulate
    variants: Variants | None = None  # what per-student variants may change (spec.variants)

    @property
    def symbols(self) -> dict[str, sp.Symbol]:
        return {name: p.symbol for name, p in self.parameters.items()}

    @property
    def values(self) -> dict[sp.Symbol, sp.Expr]:
        """Exact values of the parameters that have one (for numeric tables)."""
        return {p.symbol: p.value for p in self.parameters.values() if p.value is not None}

    def fail(self, key: str, message: str, accepted: str | None = None) -> InputError:
        return InputError(message, file=self.source, key=key, line=self.lines.get(key),
                          accepted=accepted)


# --- validation -------------------------------------------------------------------------------

class _Reader:
    """Typed access to the plain data, raising InputError with file, key and line."""

    def __init__(self, source: str, lines: dict[str, int]):
        self.source = source
        self.lines = lines
        self.symbols: dict[str, sp.Symbol] = {}
        self.values: dict[sp.Symbol, sp.Expr] = {}

    def fail(self, key: str, message: str, accepted: str | None = None) -> InputError:
        line, up = self.lines.get(key), key
        while line is None and up:  # a key the file does not spell out: the nearest one it does
            parent = re.sub(r"(\.[^.\[]*|\[\d+\])$", "", up)
            if parent == up:
                break
            up, line = parent, self.lines.get(parent)
        return InputError(message, file=self.source, key=key or None, line=line, accepted=accepted)

    def mapping(self, value: Any, key: str, allowed: set[str], required: set[str] = frozenset()
                ) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(key, f"expected a mapping, got {_kind(value)}",
                            accepted="keys " + ", ".join(sorted(allowed)))
        for k in value:
            if k not in allowed:
                raise self.fail(_join(key, k), f"unknown key {k!r}",
                                accepted="keys " + ", ".join(sorted(allowed)))
        for k in sorted(required):
            if k not in value:
                raise self.fail(key, f"missing key {k!r}",
                                accepted="keys " + ", ".join(sorted(allowed)))
        return value

    def text(self, value: Any, key: str) -> str:
        if not isinstance(value, str):
            raise self.fail(key, f"expected text, got {_kind(value)}")
        return value

    def expr(self, value: Any, key: str) -> sp.Expr:
        try:
            expr = parse_expression(value, self.symbols)
            if self.values and expr.free_symbols:  # (l+1)**64 is fine until l is 1e30
                for sub in sp.postorder_traversal(expr.subs(self.values)):
                    if sub.is_number:
                        check_number(sub, "at the parameters' values, a part of it")
            return expr
        except InputError as exc:
            raise self.fail(key, exc.message, exc.accepted) from None

    def vector(self, value: Any, key: str, length: int, what: str) -> tuple[sp.Expr, ...]:
        if not isinstance(value, list):
            raise self.fail(key, f"expected a list of {length} {what}, got {_kind(value)}")
        if len(value) != length:
            raise self.fail(key, f"expected {length} {what}, got {len(value)}",
                            accepted=f"a list of {length} expressions")
        return tuple(self.expr(v, f"{key}[{i}]") for i, v in enumerate(value))

    def matrix(self, value: Any, key: str, n: int) -> sp.Matrix:
        shape = f"a list of {n} rows of {n} numbers each (one per joint), e.g. [[1, 0], [0, 1]] for 2"
        if not isinstance(value, list) or len(value) != n or not all(
                isinstance(row, list) and len(row) == n for row in value):
            raise self.fail(key, f"expected a matrix of {n} rows and {n} columns", accepted=shape)
        return sp.Matrix([[self.expr(v, f"{key}[{i}][{j}]") for j, v in enumerate(row)]
                          for i, row in enumerate(value)])


def _visible(text: str) -> bool:
    """Whether `text` has a character to show (not white space, not a control character)."""
    return any(not ch.isspace() and unicodedata.category(ch) != "Cc" for ch in text)


def _join(key: str, child: str) -> str:
    return f"{key}.{child}" if key else child


def _kind(value: Any) -> str:
    return {dict: "a mapping", list: "a list", str: "text", type(None): "nothing",
            bool: "a boolean", int: "a number"}.get(type(value), type(value).__name__)


def _at_values(expr: sp.Expr, values: dict) -> sp.Expr:
    return sp.simplify(expr.subs(values)) if expr.free_symbols else expr


def _is_positive(expr: sp.Expr, values: dict) -> bool | None:
    at = _at_values(expr, values)
    if at.free_symbols:
        return at.is_positive
    return bool(at > 0)


def load(path: str | Path) -> Assignment:
    """Read and validate an assignment file: a planar arm (`robot.links`) or a spatial one (a
    DH table, `robot.dh`, or a URDF file, `robot.urdf`)."""
    source = str(path)
    data, lines, digest = read_yaml(Path(path), source)
    r = _Reader(source, lines)
    top = r.mapping(data, "", TOP_KEYS, {"parameters", "robot", "state", "task"})

    name = top.get("name", Path(path).stem)
    if not isinstance(name, str) or not NAME_PATTERN.match(name) or len(name) > 100 \
            or name in RESERVED_NAMES:
        raise r.fail("name", f"invalid name {name!r}"
                     + (" (a folder of templates/ of that name holds an edition or the base "
                        "templates)" if name in RESERVED_NAMES else ""),
                     accepted="letters, digits, '_', '-' and '.', starting with a letter or digit, "
                              "at most 100 characters, not " + ", ".join(sorted(RESERVED_NAMES)))
    # A title with nothing to show (blank, or control characters alone) is no title: the
    # name stands for it, as where the file gives none (a document's title cannot be empty).
    title = r.text(top.get("title", name), "title")
    title = title if _visible(title) else name
    description = r.text(top.get("description", ""), "description")
    course = r.text(top.get("course", ""), "course")

    parameters = _parameters(r, top["parameters"])
    values = {p.symbol: p.value for p in parameters.values() if p.value is not None}
    r.values = values

    if isinstance(top["robot"], dict) and {"dh", "joints", "urdf"} & set(top["robot"]):
        return _spatial(r, top, name, title, course, description, parameters, values, digest,
                        source, lines)
    robot_data = r.mapping(top["robot"], "robot", {"gravity", "links"}, {"gravity", "links"})
    links_data = robot_data["links"]
    if not isinstance(links_data, list) or len(links_data) < 2:
        raise r.fail("robot.links", "expected a list of at least 2 links",
                     accepted="a list of {length: ..., mass: ...} mappings, base to tip")
    if len(links_data) > MAX_LINKS:
        raise r.fail("robot.links", f"{len(links_data)} links are more than the "
                     f"{MAX_LINKS} supported (the closed forms of M, C and g grow with the "
                     f"square of the links and their derivation with the cube)",
                     accepted=f"2 to {MAX_LINKS} links")
    links = tuple(_link(r, item, f"robot.links[{i}]", values) for i, item in enumerate(links_data))
    n = len(links)
    gravity = r.vector(robot_data["gravity"], "robot.gravity", 2, "components")

    q, qd, pdd = _state_and_task(r, top, n, "joint angles (one per link)", 2, "(x, y)")

    costs = _costs(r, top.get("costs", list(BUILTIN_COSTS)), n, values)
    editions = _editions(r, top.get("editions", {}), parameters, costs)
    trajectory = None
    if top.get("trajectory") is not None:
        lengths = lengths_at([link.length for link in links], values)
        try:
            trajectory = read_trajectory(
                top["trajectory"], start=None if lengths is None else start_point(lengths, q),
                lengths=lengths, costs=[c.id for c in costs], symbols=r.symbols, values=values,
                velocity=None if lengths is None else start_velocity(lengths, q, qd))
        except TrajectoryError as exc:
            raise exc.as_input_error(source, lines) from None
    variants = read_variants(top.get("variants"), r, n, parameters)
    return Assignment(name=name, title=title, course=course, description=description,
                      parameters=parameters,
                      robot=Robot(links=links, gravity=gravity), q=q, qd=qd, pdd=pdd, costs=costs,
                      source=source, sha256=digest, lines=lines, editions=editions,
                      trajectory=trajectory, variants=variants)


def _state_and_task(r: _Reader, top: dict, n: int, variables: str, rows: int, axes: str,
                    task_keys: set | None = None):
    """q, q̇ (numbers, n each; q̇ = 0 when absent) and the task's p̈ (`rows` components);
    `task_keys`, a spatial arm's (chain.TASK_KEYS), where not the planar task's."""
    state = r.mapping(top["state"], "state", {"q", "qd"}, {"q"})
    q = r.vector(state["q"], "state.q", n, variables)
    qd = r.vector(state["qd"], "state.qd", n, "joint velocities") if "qd" in state else (
        (sp.Integer(0),) * n)
    for key, vec in (("state.q", q), ("state.qd", qd)):
        for i, v in enumerate(vec):
            if v.free_symbols:
                raise r.fail(f"{key}[{i}]", "the state must be numbers, not parameters",
                             accepted="exact numbers such as -pi/4, 0.5 or 1/2")
    task = (r.mapping(top["task"], "task", {"pdd"}, {"pdd"}) if task_keys is None
            else r.mapping(top["task"], "task", task_keys, {"pdd"}))
    return q, qd, r.vector(task["pdd"], "task.pdd", rows, f"components {axes}")


def _task_rows(r: _Reader, top: dict) -> tuple[int, ...]:
    """What a spatial arm's task prescribes (`task.rows`): the tool point's coordinates x, y, z
    (all three by default) and the components wx, wy, wz of its frame's angular acceleration,
    as indices of chain.TASK_ROWS."""
    task = top.get("task")
    if not isinstance(task, dict) or "rows" not in task:
        return (0, 1, 2)
    names = task["rows"]
    accepted = ("a list of distinct rows, in order, from " + ", ".join(chain.TASK_ROWS)
                + ": the tool point's coordinates, then the angular acceleration's components "
                  "of its frame, at least one coordinate ([x, z], [x, y, z, wx, wy, wz])")
    if not isinstance(names, list) or not names or len(set(map(str, names))) != len(names) \
            or any(name not in chain.TASK_ROWS for name in names):
        raise r.fail("task.rows", f"expected rows of the task, got {names!r}",
                     accepted=accepted)
    indices = tuple(chain.TASK_ROWS.index(name) for name in names)
    if list(indices) != sorted(indices):
        raise r.fail("task.rows", f"the rows {names!r} are out of order", accepted=accepted)
    if min(indices) >= chain.POSITION_ROWS:
        raise r.fail("task.rows", "a task of the frame's angular acceleration alone is not "
                     "read yet", accepted=accepted)
    return indices


def _spatial(r: _Reader, top: dict, name, title, course, description, parameters, values,
             digest, source, lines) -> Assignment:
    """An assignment whose robot is a DH table (spec.chain): the state, a 3-D task for the
    tool point, the costs."""
    robot = chain.read(r, top["robot"], lambda e: bool(_is_positive(e, values)))
    n = robot.dof
    rows = _task_rows(r, top)
    robot = replace(robot, rows=rows)
    axes = "(" + ", ".join(chain.TASK_ROWS[k] for k in rows) + ")"
    q, qd, pdd = _state_and_task(r, top, n, "joint variables (one per joint)", len(rows),
                                 axes + (", one per task.rows" if rows != (0, 1, 2) else ""),
                                 task_keys=chain.TASK_KEYS)
    if n < len(rows):
        raise r.fail("robot.joints", f"{n} joints cannot give the tool point every "
                     f"acceleration of its coordinates {axes}",
                     accepted=f"{len(rows)} to {chain.MAX_JOINTS} joints (more than {len(rows)} "
                     "make the arm redundant, and the costs choose among the motions)")
    variants = read_variants(top.get("variants"), r, n, parameters)
    costs = _costs(r, top.get("costs", ["joint", "inertia", "torque"]), n, values)
    trajectory = None
    if top.get("trajectory") is not None:
        trajectory = _spatial_trajectory(r, top, robot, q, qd, costs, values, source, lines)
    for i, cost in enumerate(costs):
        if cost.rule == "absolute":
            raise r.fail(f"costs[{i}]", "the absolute cost weighs the links' absolute angles "
                         "in the plane, which a spatial arm does not have",
                         accepted="joint, inertia, torque or a custom weight")
    editions = _editions(r, top.get("editions", {}), parameters, costs)
    return Assignment(name=name, title=title, course=course, description=description,
                      parameters=parameters, robot=robot, q=q, qd=qd, pdd=pdd, costs=costs,
                      source=source, sha256=digest, lines=lines, editions=editions,
                      trajectory=trajectory, variants=variants)


def _spatial_trajectory(r: _Reader, top: dict, robot: Chain, q, qd, costs, values, source,
                        lines) -> Trajectory:
    """A spatial arm's `trajectory:`: a path of its tool point in the coordinates the task
    prescribes, from where the numeric transforms put it at the pose (while a parameter of the
    arm has no value, the start waits, as a planar arm's does)."""
    if any(k >= chain.POSITION_ROWS for k in robot.rows) or len(robot.rows) < 2:
        raise r.fail("trajectory", "a motion is simulated for a task of two or three of the "
                     "tool point's coordinates, not yet for rows of the angular acceleration "
                     "or a single coordinate", accepted="task.rows of two or three of x, y, z, "
                     "or no trajectory")
    from ..numerics import spatial  # the frames, in numbers
    start = velocity = None
    if chain.free_symbols(robot) <= set(values):
        at = np.array([[float(x) for x in q]])
        arm = spatial.arm(robot, values, at[0])
        start = spatial.tip(arm, at)[0]
        velocity = spatial.jacobian(arm, at)[0] @ [float(x) for x in qd]
    try:
        return read_trajectory(top["trajectory"], start=start, costs=[c.id for c in costs],
                               symbols=r.symbols, values=values, velocity=velocity,
                               axes=[chain.TASK_ROWS[k] for k in robot.rows])
    except TrajectoryError as exc:
        raise exc.as_input_error(source, lines) from None


def _parameters(r: _Reader, data: Any) -> dict[str, Parameter]:
    if not isinstance(data, dict):
        raise r.fail("parameters", f"expected a mapping of names, got {_kind(data)}",
                     accepted="e.g. {l: {value: 1.0, unit: m}}")
    parameters: dict[str, Parameter] = {}
    for name, spec in data.items():
        key = f"parameters.{name}"
        if not SYMBOL_PATTERN.match(name) or name in RESERVED or name in _FUNCTION_NAMES \
                or REPORT_SYMBOL.match(name):
            raise r.fail(key, f"{name!r} cannot be a parameter name"
                         + (" (it would print like the report's own symbol)"
                            if REPORT_SYMBOL.match(name) else ""),
                         accepted="a letter then letters, digits or '_', not a function name, "
                                  "not q1, qd1, qdd1, lambda1, tau1 or theta1 (the joints' "
                                  "symbols), nor one of " + ", ".join(sorted(RESERVED)))
        if not isinstance(spec, dict):
            spec = {"value": spec}
        spec = r.mapping(spec, key, {"value", "unit", "description"})
        value = None
        if spec.get("value") is not None:
            value = r.expr(spec["value"], f"{key}.value")
            if value.free_symbols:
                raise r.fail(f"{key}.value", "a value must be a number",
                             accepted="a number such as 9.81, 981/100 or pi/6")
        unit = r.text(spec.get("unit", ""), f"{key}.unit")
        description = r.text(spec.get("description", ""), f"{key}.description")
        nonnegative = value is None or bool(value > 0)
        symbol = sp.Symbol(name, positive=True) if nonnegative else sp.Symbol(name, real=True)
        parameters[name] = Parameter(symbol, value, unit, description)
        r.symbols[name] = symbol
    return parameters


_FUNCTION_NAMES = {"sin", "cos", "tan", "sqrt", "asin", "acos", "atan", "exp", "log"}


def _link(r: _Reader, data: Any, key: str, values: dict) -> Link:
    spec = r.mapping(data, key, {"length", "mass", "com", "inertia", "name"}, {"length", "mass"})
    length = r.expr(spec["length"], f"{key}.length")
    mass = r.expr(spec["mass"], f"{key}.mass")
    for field, value in (("length", length), ("mass", mass)):
        positive = _is_positive(value, values)
        if not positive:
            raise r.fail(f"{key}.{field}", f"{field} must be positive, got {value}"
                         + (" (its sign cannot be decided)" if positive is None else ""),
                         accepted="a positive number or an expression of positive parameters")
    com = r.expr(spec["com"], f"{key}.com") if "com" in spec else length / 2
    inertia = r.expr(spec["inertia"], f"{key}.inertia") if "inertia" in spec else (
        mass * length**2 / 12)
    nonneg = _at_values(inertia, values)
    if (nonneg.is_negative if nonneg.free_symbols else bool(nonneg < 0)):
        raise r.fail(f"{key}.inertia", f"inertia must not be negative, got {inertia}",
                     accepted="the link's moment of inertia about its centre of mass, >= 0")
    return Link(length=length, mass=mass, com=com, inertia=inertia)


def _editions(r: _Reader, data: Any, parameters: dict, costs: tuple) -> dict[str, dict[str, Any]]:
    """`editions.<edition>`: the assignment's words in that edition's language."""
    out = {}
    for edition, spec in r.mapping(data, "editions", set(EDITIONS)).items():
        key = f"editions.{edition}"
        spec = r.mapping(spec, key, EDITION_KEYS)
        own: dict[str, Any] = {k: r.text(v, f"{key}.{k}") for k, v in spec.items()
                               if k in ("title", "course", "description")}
        if "title" in own and not _visible(own["title"]):
            del own["title"]  # a blank title is no title: the assignment's stands
        if "parameters" in spec:
            own["parameters"] = {
                name: {"description": r.text(r.mapping(words, f"{key}.parameters.{name}",
                                                       {"description"}).get("description", ""),
                                             f"{key}.parameters.{name}.description")}
                for name, words in r.mapping(spec["parameters"], f"{key}.parameters",
                                             set(parameters)).items()}
        if "costs" in spec:
            own["costs"] = {
                cid: {"label": r.text(r.mapping(words, f"{key}.costs.{cid}",
                                                {"label"}).get("label", ""),
                                      f"{key}.costs.{cid}.label")}
                for cid, words in r.mapping(spec["costs"], f"{key}.costs",
                                            {c.id for c in costs}).items()}
        out[edition] = own
    return out


def _costs(r: _Reader, data: Any, n: int, values: dict) -> tuple[Cost, ...]:
    accepted = ("a list of " + ", ".join(BUILTIN_COSTS)
                + ", {id: name, weight: [[...]]} or {id: name, torque_weight: [[...]]}")
    if not isinstance(data, list) or not data:
        raise r.fail("costs", "expected a non-empty list of costs", accepted=accepted)
    costs: list[Cost] = []
    for i, item in enumerate(data):
        key = f"costs[{i}]"
        if isinstance(item, str):
            item = {"id": item}
        spec = r.mapping(item, key, {"id", "weight", "torque_weight", "label"}, {"id"})
        cid = spec["id"]
        if not isinstance(cid, str) or not NAME_PATTERN.match(cid):
            raise r.fail(f"{key}.id", f"invalid cost id {cid!r}", accepted=accepted)
        label = r.text(spec.get("label", ""), f"{key}.label")
        if "weight" in spec and "torque_weight" in spec:
            raise r.fail(key, "a cost has either weight or torque_weight, not both",
                         accepted=accepted)
        if "weight" in spec or "torque_weight" in spec:
            field = "weight" if "weight" in spec else "torque_weight"
            if cid in BUILTIN_COSTS:
                raise r.fail(f"{key}.id", f"{cid!r} is a built-in cost; give a custom weight "
                             "another id", accepted=accepted)
            W = r.matrix(spec[field], f"{key}.{field}", n)
            _check_positive_definite(r, W, f"{key}.{field}", values)
            kind = "acceleration" if field == "weight" else "torque"
            costs.append(Cost(cid, kind, field, W, label))
        elif cid in BUILTIN_COSTS:
            costs.append(Cost(cid, "torque" if cid == "torque" else "acceleration", cid, None, label))
        else:
            raise r.fail(f"{key}.id", f"unknown cost {cid!r}", accepted=accepted)
    ids = [c.id for c in costs]
    for i, cid in enumerate(ids):
        if cid in ids[:i]:
            raise r.fail(f"costs[{i}].id", f"duplicate cost id {cid!r}")
    return tuple(costs)


def _check_positive_definite(r: _Reader, W: sp.Matrix, key: str, values: dict) -> None:
    at = W.subs(values)
    if at.free_symbols:
        # decide what can be decided: symmetry exactly; definiteness where sympy can tell
        definite = at.is_positive_definite
    else:
        definite = None
    if not (W - W.T).is_zero_matrix:
        raise r.fail(key, "the weight matrix is not symmetric",
                     accepted="a symmetric positive definite matrix")
    if definite is None and not at.free_symbols:
        minors = [at[:k, :k].det() for k in range(1, at.rows + 1)]
        definite = all(bool(sp.nsimplify(mnr) > 0) for mnr in minors)
    if not definite:
        raise r.fail(key, "the weight matrix is not positive definite"
                     + (" (cannot be decided for symbolic entries)" if definite is None else ""),
                     accepted="a symmetric positive definite matrix")
