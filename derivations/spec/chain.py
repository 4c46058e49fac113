"""A spatial serial arm as a Denavit–Hartenberg table: the description the symbolic model
(`symbolic.chain`) and the numeric Newton–Euler check (`checks.chain_newton_euler`) read.

Each joint is a row (a, α, d, θ) with a joint type: a revolute joint adds its variable q_i to
θ, a prismatic one to d (the row's own θ or d is then a fixed offset). Link i is rigidly
attached to frame i; its centre of mass and its inertia about the centre of mass are given in
the axes of frame i.

Standard DH (Spong, Siciliano): ⁱ⁻¹Tᵢ = Rot_z(θ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i);
joint i moves about or along z_{i−1}, and frame i sits at the far end of link i.
Modified DH (Craig): ⁱ⁻¹Tᵢ = Rot_x(α_{i−1}) Trans_x(a_{i−1}) Rot_z(θ_i) Trans_z(d_i), with
a_{i−1} and α_{i−1} written on joint i's row, as Craig's tables do; joint i moves about or
along z_i, and frame i sits on joint i's axis. In both, the end effector is the point `tool`
of frame n (its origin by default).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..errors import InputError

CONVENTIONS = ("standard", "modified")
JOINT_TYPES = ("revolute", "prismatic")


@dataclass(frozen=True)
class Joint:
    type: str            # "revolute" | "prismatic"
    a: sp.Expr
    alpha: sp.Expr
    d: sp.Expr           # an offset for a prismatic joint, added to its variable
    theta: sp.Expr       # an offset for a revolute joint, added to its variable
    mass: sp.Expr
    com: tuple[sp.Expr, sp.Expr, sp.Expr]    # in the axes of frame i
    inertia: sp.Matrix   # 3x3 about the centre of mass, in the axes of frame i
    # a URDF joint (convention "urdf"; a, alpha, d, theta are then 0): frame i is its parent's
    # frame moved by each origin in turn, Trans(x, y, z) Rot_z(yaw) Rot_y(pitch) Rot_x(roll)
    # (the fixed joints before it, then its own), then turned about or slid along the unit
    # `axis` (in frame i) by q_i
    origins: tuple[tuple[sp.Expr, ...], ...] = ()   # each x, y, z, roll, pitch, yaw
    axis: tuple[sp.Expr, sp.Expr, sp.Expr] = (sp.Integer(0), sp.Integer(0), sp.Integer(1))

    @property
    def revolute(self) -> bool:
        return self.type == "revolute"


@dataclass(frozen=True)
class Chain:
    convention: str                            # "standard" | "modified" | "urdf"
    joints: tuple[Joint, ...]
    gravity: tuple[sp.Expr, sp.Expr, sp.Expr]  # the gravitational acceleration, base frame
    tool: tuple[sp.Expr, sp.Expr, sp.Expr] = (sp.Integer(0),) * 3  # in frame n
    rows: tuple[int, ...] = (0, 1, 2)  # what the task prescribes: indices of TASK_ROWS

    @property
    def dof(self) -> int:
        return len(self.joints)


# The rows a task may prescribe (`task.rows`): the tool point's coordinates, then the
# components of the last frame's angular velocity ω = J_ω q̇ (the task's ω̇, in the base frame).
TASK_ROWS = ("x", "y", "z", "wx", "wy", "wz")
POSITION_ROWS = 3  # TASK_ROWS[:3] are the tool point's
TASK_KEYS = {"pdd", "rows"}  # a spatial arm's `task:`


def free_symbols(chain: Chain) -> set:
    """The parameters an arm's numbers hold (its table, masses, inertias, gravity, tool)."""
    entries = [*chain.gravity, *chain.tool]
    for j in chain.joints:
        entries += [j.a, j.alpha, j.d, j.theta, j.mass, *j.com, *j.inertia, *j.axis,
                    *(x for o in j.origins for x in o)]
    return set().union(*(sp.sympify(e).free_symbols for e in entries))


def rod(mass: sp.Expr, length: sp.Expr, axis: int = 0) -> sp.Matrix:
    """The inertia about its centre of a thin uniform rod along `axis` (0, 1, 2 = x, y, z)."""
    moment = mass * length**2 / 12
    return sp.diag(*[0 if k == axis else moment for k in range(3)])


def box(mass: sp.Expr, x: sp.Expr, y: sp.Expr, z: sp.Expr) -> sp.Matrix:
    """The inertia about its centre of a uniform box of sides x, y, z along the frame's axes."""
    return sp.diag(mass * (y**2 + z**2) / 12, mass * (x**2 + z**2) / 12,
                   mass * (x**2 + y**2) / 12)


# --- reading an assignment's `robot: {dh: ..., joints: [...]}` -----------------------------

ROBOT_KEYS = {"dh", "joints", "gravity", "tool"}
JOINT_KEYS = {"type", "a", "alpha", "d", "theta", "mass", "com", "inertia", "name"}
MAX_JOINTS = 7
INERTIA_ACCEPTED = ("a 3x3 symmetric matrix about the centre of mass in the link's frame, "
                    "{rod: LENGTH, axis: x | y | z} (a thin rod through the centre of mass) or "
                    "{box: [X, Y, Z]} (a uniform box of those sides)")


def read(r, data: dict, positive) -> Chain:
    """The chain of `robot` (r: the assignment's reader, for typed values and errors that name
    the file, key and line; positive(expr): whether an expression is > 0 at the values)."""
    if isinstance(data, dict) and "urdf" in data:
        return _from_urdf(r, data)
    spec = r.mapping(data, "robot", ROBOT_KEYS, {"dh", "joints", "gravity"})
    convention = spec["dh"]
    if convention not in CONVENTIONS:
        raise r.fail("robot.dh", f"unknown convention {convention!r}",
                     accepted="standard (Spong, Siciliano: joint i about z_{i-1}) or modified "
                              "(Craig: joint i about z_i, a and alpha of the link before it)")
    rows = spec["joints"]
    if not isinstance(rows, list) or not 1 <= len(rows) <= MAX_JOINTS:
        raise r.fail("robot.joints", f"expected a list of 1 to {MAX_JOINTS} joints",
                     accepted="a list of {type: revolute | prismatic, a, alpha, d, theta, mass, "
                              "com, inertia} mappings, base to tip")
    joints = tuple(_joint(r, row, f"robot.joints[{i}]", positive) for i, row in enumerate(rows))
    gravity = r.vector(spec["gravity"], "robot.gravity", 3, "components (x, y, z)")
    tool = (r.vector(spec["tool"], "robot.tool", 3, "coordinates in the last frame")
            if "tool" in spec else (sp.Integer(0),) * 3)
    return Chain(convention, joints, gravity, tool)


def _joint(r, data, key: str, positive) -> Joint:
    spec = r.mapping(data, key, JOINT_KEYS, {"type", "mass"})
    kind = spec["type"]
    if kind not in JOINT_TYPES:
        raise r.fail(f"{key}.type", f"unknown joint type {kind!r}",
                     accepted="revolute (its variable adds to theta) or prismatic (to d)")
    value = {k: r.expr(spec[k], f"{key}.{k}") if k in spec else sp.Integer(0)
             for k in ("a", "alpha", "d", "theta")}
    mass = r.expr(spec["mass"], f"{key}.mass")
    if not positive(mass):
        raise r.fail(f"{key}.mass", f"mass must be positive, got {mass}",
                     accepted="a positive number or an expression of positive parameters")
    com = (r.vector(spec["com"], f"{key}.com", 3, "coordinates in the link's frame")
           if "com" in spec else (sp.Integer(0),) * 3)
    inertia = _inertia(r, spec.get("inertia"), f"{key}.inertia", mass, positive)
    return Joint(kind, value["a"], value["alpha"], value["d"], value["theta"], mass, com, inertia)


def _inertia(r, data, key: str, mass, positive) -> sp.Matrix:
    if data is None:
        return sp.zeros(3, 3)  # a point mass at the centre of mass
    if isinstance(data, dict) and "rod" in data:
        spec = r.mapping(data, key, {"rod", "axis"}, {"rod"})
        axis = spec.get("axis", "x")
        if axis not in ("x", "y", "z"):
            raise r.fail(f"{key}.axis", f"unknown axis {axis!r}", accepted="x, y or z")
        length = r.expr(spec["rod"], f"{key}.rod")
        if not positive(length):
            raise r.fail(f"{key}.rod", f"a rod's length must be positive, got {length}",
                         accepted="a positive number or an expression of positive parameters")
        return rod(mass, length, "xyz".index(axis))
    if isinstance(data, dict) and "box" in data:
        spec = r.mapping(data, key, {"box"}, {"box"})
        sides = r.vector(spec["box"], f"{key}.box", 3, "sides (x, y, z)")
        for i, side in enumerate(sides):
            if not positive(side):
                raise r.fail(f"{key}.box[{i}]", f"a side must be positive, got {side}",
                             accepted="a positive number or an expression of positive "
                                      "parameters")
        return box(mass, *sides)
    if not isinstance(data, list):
        raise r.fail(key, "expected an inertia", accepted=INERTIA_ACCEPTED)
    if len(data) != 3 or not all(isinstance(row, list) and len(row) == 3 for row in data):
        raise r.fail(key, "expected 3 rows of 3 entries", accepted=INERTIA_ACCEPTED)
    I = sp.Matrix([[r.expr(v, f"{key}[{i}][{j}]") for j, v in enumerate(row)]
                   for i, row in enumerate(data)])
    if not (I - I.T).is_zero_matrix:
        raise r.fail(key, "the inertia matrix is not symmetric", accepted=INERTIA_ACCEPTED)
    return I


URDF_KEYS = {"urdf", "gravity", "tool"}
EARTH = (sp.Integer(0), sp.Integer(0), -sp.Rational(981, 100))


def _from_urdf(r, data: dict) -> Chain:
    """robot: {urdf: FILE, gravity, tool}: FILE beside the assignment (a relative path that
    stays in its folder), gravity −9.81 ẑ and the last link's origin by default."""
    from pathlib import Path, PurePosixPath

    from . import urdf
    spec = r.mapping(data, "robot", URDF_KEYS, {"urdf"})
    name = r.text(spec["urdf"], "robot.urdf")
    relative = PurePosixPath(name)
    if relative.is_absolute() or ".." in relative.parts or not relative.parts:
        raise r.fail("robot.urdf", f"{name!r} is not a file beside the assignment",
                     accepted="a path relative to the assignment's folder, inside it")
    gravity = (r.vector(spec["gravity"], "robot.gravity", 3, "components (x, y, z)")
               if "gravity" in spec else EARTH)
    tool = (r.vector(spec["tool"], "robot.tool", 3, "coordinates in the last link's frame")
            if "tool" in spec else (sp.Integer(0),) * 3)
    try:
        return urdf.read(Path(r.source).parent / relative, gravity=gravity, tool=tool,
                         max_joints=MAX_JOINTS)
    except InputError as exc:
        raise r.fail("robot.urdf", f"{exc.file}: {exc.message}", exc.accepted) from None
