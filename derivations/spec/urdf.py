"""A serial arm from a URDF file, read by a bounded reader of its own: a spec.chain.Chain.

The file is XML of at most MAX_BYTES bytes and MAX_ELEMENTS elements, without a DOCTYPE (so no
entity is defined or expanded). Its joints must form one serial chain from the root link (the
link no joint has as its child): revolute, continuous (a revolute joint without limits) and
prismatic joints are the arm's variables, in the chain's order; a fixed joint welds its child
link to its parent (the child's mass, centre of mass and inertia join the parent's, by the
parallel-axis theorem). The links fixed to the root before the first moving joint carry no
dynamics. Every number is read exactly (0.1 is 1/10), as the assignment's numbers are, but
for an angle of an <origin rpy> that is the double nearest to a multiple of π/12 (the
1.5707963267948966 that a URDF writes for π/2), which is that multiple.
Each link's <inertial> has its <origin xyz rpy> (the centre of mass and the axes of its
inertia tensor in the link's frame), <mass value> and <inertia ixx ixy ixz iyy iyz izz>.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import sympy as sp

from ..errors import InputError
from .chain import Chain, Joint

MAX_BYTES = 2_000_000
MAX_ELEMENTS = 20_000
MOVING = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic"}
KINDS = (*MOVING, "fixed")


def read(path: Path, *, gravity, tool, key: str = "robot.urdf", max_joints: int = 7) -> Chain:
    """The chain of the URDF file `path`; InputError (file, key, what is accepted) for a file
    that is not one."""
    def fail(message: str, accepted: str = "a URDF file of one serial chain of revolute, "
             "continuous, prismatic and fixed joints") -> InputError:
        return InputError(message, file=str(path), key=key, accepted=accepted)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise fail(f"cannot read the URDF file: {exc.strerror}") from None
    if len(data) > MAX_BYTES:
        raise fail(f"larger than {MAX_BYTES} bytes")
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        raise fail("a URDF file with a DOCTYPE or entities is not read",
                   accepted="plain XML (run xacro first)")
    try:
        root = ET.fromstring(data)
    except ET.ParseError as exc:
        raise fail(f"not XML: {exc}") from None
    if sum(1 for _ in root.iter()) > MAX_ELEMENTS:
        raise fail(f"more than {MAX_ELEMENTS} XML elements")
    if root.tag != "robot":
        raise fail(f"the top element is <{root.tag}>, not <robot>")
    links = {}
    for link in root.findall("link"):
        name = link.get("name")
        if not name or name in links:
            raise fail(f"a <link> without a name, or named twice: {name!r}")
        links[name] = _inertial(link, fail)
    joints, child_of = {}, {}
    for joint in root.findall("joint"):
        name, kind = joint.get("name", "?"), joint.get("type")
        if kind not in KINDS:
            raise fail(f"joint {name!r} is of type {kind!r}",
                       accepted="revolute, continuous, prismatic or fixed joints")
        parent, child = (_attribute(joint, tag, "link", fail) for tag in ("parent", "child"))
        if parent not in links or child not in links:
            raise fail(f"joint {name!r} joins a link the file does not define")
        if parent in joints:
            raise fail(f"link {parent!r} is the parent of two joints: a tree, not a serial chain")
        if child in child_of:
            raise fail(f"link {child!r} is the child of two joints")
        joints[parent] = joint
        child_of[child] = parent
    roots = [name for name in links if name not in child_of]
    if len(roots) != 1:
        raise fail(f"{len(roots)} links are no joint's child: one chain has one root")
    out: list[Joint] = []
    before: list[tuple] = []          # the fixed joints' origins since the last moving joint
    welded = sp.eye(4)                # the current link's frame in that moving body's frame
    link = roots[0]
    seen = {link}
    while link in joints:
        joint = joints[link]
        child = joint.find("child").get("link")
        if child in seen:
            raise fail(f"the joints loop back to link {child!r}")
        seen.add(child)
        origin = _origin(joint, fail)
        kind = joint.get("type")
        if kind == "fixed":
            welded = welded * _placement(origin)
            before.append((*origin[0], *origin[1]))
            if out:  # welded to a moving body: its inertia joins it
                out[-1] = _weld(out[-1], links[child], welded)
        else:
            if len(out) == max_joints:
                raise fail(f"more than {max_joints} moving joints",
                           accepted=f"1 to {max_joints} revolute, continuous or prismatic "
                                    "joints")
            mass, com, inertia = links[child]
            out.append(Joint(MOVING[kind], 0, 0, 0, 0, mass, com, inertia,
                             origins=(*before, (*origin[0], *origin[1])),
                             axis=_axis(joint, fail)))
            before, welded = [], sp.eye(4)
        link = child
    if not out:
        raise fail("no revolute, continuous or prismatic joint")
    if any(not j.mass.is_positive for j in out):
        raise fail("a moving link without mass", accepted="an <inertial> with a positive "
                   "<mass value> on every link a moving joint carries")
    tool_point = welded[:3, :3] * sp.Matrix(tool) + welded[:3, 3]  # in the last moving frame
    return Chain("urdf", tuple(out), tuple(gravity), tuple(tool_point))


def _attribute(element, tag, name, fail) -> str:
    found = element.find(tag)
    if found is None or not found.get(name):
        raise fail(f"<{element.tag} name={element.get('name')!r}> has no <{tag} {name}=...>")
    return found.get(name)


def _numbers(text: str | None, count: int, what: str, fail) -> list[sp.Rational]:
    parts = (text or "").split()
    if len(parts) != count:
        raise fail(f"{what}: expected {count} numbers, got {text!r}")
    try:
        return [sp.Rational(p) for p in parts]
    except (TypeError, ValueError):
        raise fail(f"{what}: not numbers: {text!r}") from None


def _origin(element, fail) -> tuple[list, list]:
    origin = element.find("origin")
    if origin is None:
        return [sp.Integer(0)] * 3, [sp.Integer(0)] * 3
    where = f"<origin> of {element.get('name')!r}"
    return (_numbers(origin.get("xyz", "0 0 0"), 3, where + " xyz", fail),
            [_angle(a) for a in _numbers(origin.get("rpy", "0 0 0"), 3, where + " rpy", fail)])


# A URDF's numbers are doubles: an angle written as the double nearest to kπ/12 (as
# 1.5707963267948966 or 1.5707963267949 are to π/2) is that multiple of π, exactly; any other
# angle (1.5708) is the rational number it is written as.
_MULTIPLES = {float(k * sp.pi / 12): k * sp.pi / 12 for k in range(-24, 25)}


def _angle(a: sp.Rational) -> sp.Expr:
    return _MULTIPLES.get(float(a), a)


def _axis(joint, fail) -> tuple:
    found = joint.find("axis")
    u = sp.Matrix(_numbers(found.get("xyz") if found is not None else "1 0 0", 3,
                           f"<axis> of joint {joint.get('name')!r}", fail))
    norm = sp.sqrt(sum(x**2 for x in u))
    if norm == 0:
        raise fail(f"joint {joint.get('name')!r} has a zero axis")
    return tuple(sp.nsimplify(x / norm) if norm != 1 else x for x in u)


def _inertial(link, fail):
    inertial = link.find("inertial")
    if inertial is None:
        return sp.Integer(0), (sp.Integer(0),) * 3, sp.zeros(3, 3)
    name = link.get("name")
    mass = inertial.find("mass")
    m = _numbers(mass.get("value") if mass is not None else None, 1, f"mass of {name!r}",
                 fail)[0]
    tensor = inertial.find("inertia")
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    values = [_numbers(tensor.get(k) if tensor is not None else None, 1,
                       f"inertia {k} of {name!r}", fail)[0] for k in keys]
    xx, xy, xz, yy, yz, zz = values
    I = sp.Matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    xyz, rpy = _origin(inertial, fail)
    R = _rotation(rpy)
    return m, tuple(xyz), R * I * R.T


def _rotation(rpy) -> sp.Matrix:
    roll, pitch, yaw = rpy
    return sp.rot_axis3(-yaw) * sp.rot_axis2(-pitch) * sp.rot_axis1(-roll)  # Rz Ry Rx


def _placement(origin) -> sp.Matrix:
    xyz, rpy = origin
    T = sp.eye(4)
    T[:3, :3] = _rotation(rpy)
    T[:3, 3] = sp.Matrix(xyz)
    return T


def _weld(joint: Joint, link, placement: sp.Matrix) -> Joint:
    """`joint`'s body with `link` (mass, com, inertia in its own frame) welded to it at
    `placement` (the link's frame in the body's): one mass, its centre, and the inertia about
    it (parallel axes)."""
    m2, com2, I2 = link
    if m2 == 0:
        return joint
    R, p = placement[:3, :3], placement[:3, 3]
    c1, c2 = sp.Matrix(joint.com), R * sp.Matrix(com2) + p
    m1, m = joint.mass, joint.mass + m2
    c = (m1 * c1 + m2 * c2) / m

    def shifted(I, mass, r):  # about c instead of the body's own centre
        d = r - c
        return I + mass * ((d.T * d)[0, 0] * sp.eye(3) - d * d.T)
    inertia = shifted(joint.inertia, m1, c1) + shifted(R * I2 * R.T, m2, c2)
    return Joint(joint.type, joint.a, joint.alpha, joint.d, joint.theta, m,
                 tuple(sp.simplify(x) for x in c), inertia.applyfunc(sp.simplify),
                 origins=joint.origins, axis=joint.axis)
