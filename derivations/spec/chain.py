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

    @property
    def revolute(self) -> bool:
        return self.type == "revolute"


@dataclass(frozen=True)
class Chain:
    convention: str                            # "standard" | "modified"
    joints: tuple[Joint, ...]
    gravity: tuple[sp.Expr, sp.Expr, sp.Expr]  # the gravitational acceleration, base frame
    tool: tuple[sp.Expr, sp.Expr, sp.Expr] = (sp.Integer(0),) * 3  # in frame n

    @property
    def dof(self) -> int:
        return len(self.joints)


def rod(mass: sp.Expr, length: sp.Expr, axis: int = 0) -> sp.Matrix:
    """The inertia about its centre of a thin uniform rod along `axis` (0, 1, 2 = x, y, z)."""
    moment = mass * length**2 / 12
    return sp.diag(*[0 if k == axis else moment for k in range(3)])


def box(mass: sp.Expr, x: sp.Expr, y: sp.Expr, z: sp.Expr) -> sp.Matrix:
    """The inertia about its centre of a uniform box of sides x, y, z along the frame's axes."""
    return sp.diag(mass * (y**2 + z**2) / 12, mass * (x**2 + z**2) / 12,
                   mass * (x**2 + y**2) / 12)
