"""Recursive Newton–Euler inverse dynamics of a spatial serial arm (spec.chain), numerically.

Written from each link's equations of motion with homogeneous transforms in floating point,
sharing nothing with the symbolic model (`symbolic.chain` differentiates Jacobians and
energies). Every vector is in the base frame.

Forward pass, base to tip, the base accelerating at −gravity so that gravity needs no term of
its own. Link i turns about, or slides along, joint i's axis z_i through the point P_i (o_{i−1}
in the standard convention, o_i in the modified one):
    revolute:  ω_i = ω_{i−1} + q̇_i z_i,  ω̇_i = ω̇_{i−1} + q̈_i z_i + ω_{i−1} × q̇_i z_i,
               a(P_i) as a point of link i−1, then a(o_i) = a(P_i) + ω̇_i × (o_i − P_i)
               + ω_i × (ω_i × (o_i − P_i))
    prismatic: ω_i = ω_{i−1},  ω̇_i = ω̇_{i−1},
               a(o_i) = a(o_i as a point of link i−1) + 2 ω_{i−1} × q̇_i z_i + q̈_i z_i
and the centre of mass c_i = o_i + R_i r_i accelerates at a(o_i) + ω̇_i × (c_i − o_i)
+ ω_i × (ω_i × (c_i − o_i)).
Backward pass, tip to base: f_i, n_i are the force and the moment about P_i that link i−1
exerts on link i (f_{n+1} = n_{n+1} = 0, no load at the tool):
    f_i = f_{i+1} + m_i a(c_i)
    n_i = n_{i+1} + I_i ω̇_i + ω_i × I_i ω_i + (c_i − P_i) × m_i a(c_i) + (P_{i+1} − P_i) × f_{i+1}
(Euler about c_i rewritten about P_i; I_i = R_i Iᶜ_i R_iᵀ.) The joint force or torque is
τ_i = n_i · z_i (revolute) or f_i · z_i (prismatic).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..spec.chain import Chain


@dataclass(frozen=True)
class NumericChain:
    """A chain's table and inertial parameters as floats."""
    standard: bool
    revolute: np.ndarray   # (n,) bool
    a: np.ndarray          # (n,)
    alpha: np.ndarray
    d: np.ndarray
    theta: np.ndarray
    mass: np.ndarray       # (n,)
    com: np.ndarray        # (n, 3) in frame i
    inertia: np.ndarray    # (n, 3, 3) about the centre of mass, frame i
    gravity: np.ndarray    # (3,)
    tool: np.ndarray       # (3,) in frame n
    rows: tuple = (0, 1, 2)  # what the task prescribes: x, y, z of the tool point, 3 4 5 ω's

    origins: list | None = None        # per joint, its (k, 6) x, y, z, roll, pitch, yaw: URDF
    axis: np.ndarray | None = None     # (n, 3) unit axes in the joints' frames

    @classmethod
    def of(cls, chain: Chain, values: dict | None = None) -> "NumericChain":
        at = (lambda e: float(sp.sympify(e).xreplace(values))) if values else \
            (lambda e: float(sp.sympify(e)))  # noqa: E731
        js = chain.joints
        urdf = chain.convention == "urdf"
        return cls(standard=chain.convention == "standard",
                   origins=[np.array([[at(x) for x in o] for o in j.origins]).reshape(-1, 6)
                            for j in js] if urdf else None,
                   axis=np.array([[at(x) for x in j.axis] for j in js]) if urdf else None,
                   revolute=np.array([j.revolute for j in js]),
                   a=np.array([at(j.a) for j in js]), alpha=np.array([at(j.alpha) for j in js]),
                   d=np.array([at(j.d) for j in js]), theta=np.array([at(j.theta) for j in js]),
                   mass=np.array([at(j.mass) for j in js]),
                   com=np.array([[at(c) for c in j.com] for j in js]),
                   inertia=np.array([[[at(j.inertia[r, k]) for k in range(3)] for r in range(3)]
                                     for j in js]),
                   gravity=np.array([at(x) for x in chain.gravity]),
                   tool=np.array([at(x) for x in chain.tool]), rows=tuple(chain.rows))

    @property
    def dof(self) -> int:
        return len(self.a)


def _rot(axis: int, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    T = np.eye(4)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    T[i, i], T[i, j], T[j, i], T[j, j] = c, -s, s, c
    return T


def _move(axis: int, length: float) -> np.ndarray:
    T = np.eye(4)
    T[axis, 3] = length
    return T


def transforms(chain: NumericChain, q: np.ndarray) -> list[np.ndarray]:
    """⁰Tᵢ, i = 0 … n."""
    T = [np.eye(4)]
    for i in range(chain.dof):
        if chain.origins is not None:  # URDF: the joint's origins, then its motion
            u = chain.axis[i]
            place = np.eye(4)
            for x, y, z, roll, pitch, yaw in chain.origins[i]:
                place = place @ _move(0, x) @ _move(1, y) @ _move(2, z) @ _rot(2, yaw) \
                    @ _rot(1, pitch) @ _rot(0, roll)
            motion = np.eye(4)
            if chain.revolute[i]:  # Rodrigues
                K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
                motion[:3, :3] = np.eye(3) + np.sin(q[i]) * K + (1 - np.cos(q[i])) * K @ K
            else:
                motion[:3, 3] = q[i] * u
            T.append(T[-1] @ place @ motion)
            continue
        theta = chain.theta[i] + (q[i] if chain.revolute[i] else 0.0)
        d = chain.d[i] + (0.0 if chain.revolute[i] else q[i])
        if chain.standard:
            step = _rot(2, theta) @ _move(2, d) @ _move(0, chain.a[i]) @ _rot(0, chain.alpha[i])
        else:
            step = _rot(0, chain.alpha[i]) @ _move(0, chain.a[i]) @ _rot(2, theta) @ _move(2, d)
        T.append(T[-1] @ step)
    return T


def _axes(chain: NumericChain, T: list[np.ndarray]) -> tuple[list, list]:
    """Joint i's axis z_i and point P_i, base frame."""
    if chain.axis is not None:  # URDF: the axis in frame i, through frame i's origin
        return ([T[i + 1][:3, :3] @ chain.axis[i] for i in range(chain.dof)],
                [T[i + 1][:3, 3] for i in range(chain.dof)])
    k = 0 if chain.standard else 1
    return [T[i + k][:3, 2] for i in range(chain.dof)], [T[i + k][:3, 3] for i in range(chain.dof)]


def _as_point_of(omega, alpha, a_origin, origin, x):
    """The acceleration of the point x of a body whose origin accelerates at a_origin."""
    r = x - origin
    return a_origin + np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))


def forward_pass(chain: NumericChain, q, qd, qdd, base_acceleration):
    T = transforms(chain, q)
    z, P = _axes(chain, T)
    omega, alpha = np.zeros(3), np.zeros(3)
    origin, a_origin = np.zeros(3), np.asarray(base_acceleration, float)
    links = []
    for i in range(chain.dof):
        o_i = T[i + 1][:3, 3]
        if chain.revolute[i]:
            a_P = _as_point_of(omega, alpha, a_origin, origin, P[i])
            alpha = alpha + qdd[i] * z[i] + np.cross(omega, qd[i] * z[i])
            omega = omega + qd[i] * z[i]
            a_o = _as_point_of(omega, alpha, a_P, P[i], o_i)
        else:
            a_o = (_as_point_of(omega, alpha, a_origin, origin, o_i)
                   + 2 * np.cross(omega, qd[i] * z[i]) + qdd[i] * z[i])
        R = T[i + 1][:3, :3]
        c = o_i + R @ chain.com[i]
        links.append({"omega": omega, "alpha": alpha, "c": c, "R": R,
                      "a_c": _as_point_of(omega, alpha, a_o, o_i, c)})
        origin, a_origin = o_i, a_o
    tool = T[-1][:3, :3] @ chain.tool + T[-1][:3, 3]
    a_tool = _as_point_of(omega, alpha, a_origin, origin, tool)
    return links, z, P, a_tool


def inverse_dynamics(chain: NumericChain, q, qd, qdd, gravity: bool = True) -> np.ndarray:
    """Joint torques and forces τ(q, q̇, q̈), shape (n,)."""
    q, qd, qdd = (np.asarray(x, float) for x in (q, qd, qdd))
    base = -chain.gravity if gravity else np.zeros(3)
    links, z, P, _ = forward_pass(chain, q, qd, qdd, base)
    n = chain.dof
    f_next, n_next, P_next = np.zeros(3), np.zeros(3), np.zeros(3)
    tau = np.empty(n)
    for i in reversed(range(n)):
        L = links[i]
        I = L["R"] @ chain.inertia[i] @ L["R"].T
        force = chain.mass[i] * L["a_c"]
        f = f_next + force
        moment = (n_next + I @ L["alpha"] + np.cross(L["omega"], I @ L["omega"])
                  + np.cross(L["c"] - P[i], force) + np.cross(P_next - P[i], f_next))
        tau[i] = moment @ z[i] if chain.revolute[i] else f @ z[i]
        f_next, n_next, P_next = f, moment, P[i]
    return tau


def inertia_matrix(chain: NumericChain, q) -> np.ndarray:
    """M(q), column k the torques of q̈ = e_k at rest without gravity."""
    n, zero = chain.dof, np.zeros(chain.dof)
    return np.stack([inverse_dynamics(chain, q, zero, np.eye(n)[k], gravity=False)
                     for k in range(n)], -1)


def gravity_torques(chain: NumericChain, q) -> np.ndarray:
    zero = np.zeros(chain.dof)
    return inverse_dynamics(chain, q, zero, zero)


def velocity_torques(chain: NumericChain, q, qd) -> np.ndarray:
    """C(q, q̇) q̇."""
    return inverse_dynamics(chain, q, qd, np.zeros(chain.dof), gravity=False)


def tool_position(chain: NumericChain, q) -> np.ndarray:
    """The tool point's coordinates the task prescribes (chain.rows)."""
    T = transforms(chain, np.asarray(q, float))[-1]
    return (T[:3, :3] @ chain.tool + T[:3, 3])[[r for r in chain.rows if r < 3]]


def tool_rotation(chain: NumericChain, q) -> np.ndarray:
    """⁰Rₙ, the last frame's rotation."""
    return transforms(chain, np.asarray(q, float))[-1][:3, :3]


def tool_acceleration(chain: NumericChain, q, qd, qdd) -> np.ndarray:
    """p̈ = J q̈ + J̇ q̇ from the forward pass (fixed base): the tool point's acceleration and
    the last link's angular acceleration, in the rows the task prescribes."""
    links, _, _, a_tool = forward_pass(chain, *(np.asarray(x, float) for x in (q, qd, qdd)),
                                       np.zeros(3))
    return np.concatenate([a_tool, links[-1]["alpha"]])[list(chain.rows)]


def geometric_jacobian(chain: NumericChain, q) -> np.ndarray:
    """J from the joints' axes (its rows the task prescribes, by n): of the tool point, z_j ×
    (p − P_j) for a revolute joint, z_j for a prismatic one; of the last frame's angular
    velocity, z_j for a revolute joint, 0 for a prismatic one."""
    T = transforms(chain, np.asarray(q, float))
    z, P = _axes(chain, T)
    p = T[-1][:3, :3] @ chain.tool + T[-1][:3, 3]
    return np.stack([np.concatenate([np.cross(z[j], p - P[j]), z[j]]) if chain.revolute[j]
                     else np.concatenate([z[j], np.zeros(3)])
                     for j in range(chain.dof)], -1)[list(chain.rows)]


def size(chain: NumericChain, q) -> float:
    """The arm's reach for the checks' floors: Σ |a_i| + |d_i| (and a prismatic joint's
    extension at q) + |tool|."""
    extension = np.abs(np.where(chain.revolute, 0.0, np.asarray(q, float))).sum()
    return float(np.abs(chain.a).sum() + np.abs(chain.d).sum() + extension
                 + np.linalg.norm(chain.tool))
