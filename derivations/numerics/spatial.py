"""A spatial arm's geometry and energies in numbers, for its simulated motion: the functions of
numerics.geometry for a DH table or a URDF chain, from the joints' frames alone (not from the
lambdified model, nor from the checks' recursion), so that a simulation's own checks do not
reuse the formulas it was integrated with.

With ⁰Tᵢ the frames, z_j and P_j joint j's axis and a point on it, ε_j = 1 for a revolute joint:

    J_v[:, j] = z_j × (p − P_j) (revolute) or z_j (prismatic),   J_ω[:, j] = ε_j z_j
    J̇q̇ = Σ_j q̇_j d/dt J[:, j],  ż_j = ω_(j) × z_j,  Ṗ_j the velocity of P_j, where ω_(j) and Ṗ_j
          come from the joints before j (a joint's own motion moves neither its axis nor P_j)
    T = Σ_i ½ (m_i |v_ci|² + ω_iᵀ ⁰R_i I_i ⁰R_iᵀ ω_i),   V = −Σ_i m_i gᵀ c_i

Every function takes states with time first, q and q̇ of shape (N, n).
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..spec.chain import Chain, free_symbols
from .model import MissingValues, number


@dataclass(frozen=True)
class ChainArm:
    """A spatial arm in SI units at its parameter values: its table (or URDF placements), the
    links' masses, centres and inertias in their frames, gravity, the tool point, the task's
    rows; `corners` gives the corners of the links at q (symbolic.chain.points, for drawing
    poses), `reach` the arm's size at the pose."""
    convention: str
    revolute: np.ndarray   # (n,) bool
    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    theta: np.ndarray
    mass: np.ndarray       # (n,)
    com: np.ndarray        # (n, 3)
    inertia: np.ndarray    # (n, 3, 3)
    gravity: np.ndarray    # (3,)
    tool: np.ndarray       # (3,)
    rows: tuple[int, ...]
    origins: tuple         # per joint, (k, 6) x, y, z, roll, pitch, yaw (URDF)
    axis: np.ndarray       # (n, 3), the axes in the joints' frames (URDF)
    corners: Callable[[np.ndarray], np.ndarray]
    reach: float

    @property
    def dof(self) -> int:
        return len(self.a)


def arm(robot: Chain, values: Mapping, q0) -> ChainArm:
    """The arm at the parameter values (MissingValues if one has none); its reach at q0:
    Σ |a_i| + |d_i| + |tool| and a prismatic joint's extension there."""
    from ..symbolic.chain import points
    from ..symbolic.model import joint_symbols
    missing = free_symbols(robot) - set(values)
    if missing:
        raise MissingValues(missing)

    def at(e) -> float:
        return number(e, values)
    js = robot.joints
    q = joint_symbols(robot.dof)[0]
    path = [[sp.sympify(x).xreplace(dict(values)) for x in point] for point in points(robot)["path"]]
    f = sp.lambdify([q], path, "numpy")

    def corners(qs: np.ndarray) -> np.ndarray:
        return np.stack([np.array(f(row), dtype=float) for row in np.atleast_2d(qs)])
    revolute = np.array([j.revolute for j in js])
    a, d = np.array([at(j.a) for j in js]), np.array([at(j.d) for j in js])
    tool = np.array([at(x) for x in robot.tool])
    extension = np.abs(np.where(revolute, 0.0, np.asarray(q0, float))).sum()
    return ChainArm(
        convention=robot.convention, revolute=revolute, a=a,
        alpha=np.array([at(j.alpha) for j in js]), d=d, theta=np.array([at(j.theta) for j in js]),
        mass=np.array([at(j.mass) for j in js]),
        com=np.array([[at(x) for x in j.com] for j in js]),
        inertia=np.array([[[at(j.inertia[r, c]) for c in range(3)] for r in range(3)]
                          for j in js]),
        gravity=np.array([at(x) for x in robot.gravity]), tool=tool, rows=tuple(robot.rows),
        origins=tuple(np.array([[at(x) for x in o] for o in j.origins]).reshape(-1, 6)
                      for j in js),
        axis=np.array([[at(x) for x in j.axis] for j in js]), corners=corners,
        reach=float(np.abs(a).sum() + np.abs(d).sum() + extension + np.linalg.norm(tool)))


def _rotation(axis: int, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    T = np.eye(4)
    T[i, i], T[i, j], T[j, i], T[j, j] = c, -s, s, c
    return T


def _translation(vector) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = vector
    return T


def _frames(arm: ChainArm, q: np.ndarray) -> list[np.ndarray]:
    """⁰Tᵢ, i = 0 … n, at one state."""
    T = [np.eye(4)]
    for i in range(arm.dof):
        if arm.convention == "urdf":
            step = np.eye(4)
            for x, y, z, roll, pitch, yaw in arm.origins[i]:
                step = (step @ _translation((x, y, z)) @ _rotation(2, yaw) @ _rotation(1, pitch)
                        @ _rotation(0, roll))
            u = arm.axis[i]
            motion = np.eye(4)
            if arm.revolute[i]:  # about the unit axis u by q_i: Rodrigues' formula
                K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
                motion[:3, :3] = np.eye(3) + np.sin(q[i]) * K + (1 - np.cos(q[i])) * K @ K
            else:
                motion[:3, 3] = q[i] * u
            T.append(T[-1] @ step @ motion)
            continue
        theta = arm.theta[i] + (q[i] if arm.revolute[i] else 0.0)
        d = arm.d[i] + (0.0 if arm.revolute[i] else q[i])
        if arm.convention == "standard":
            step = (_rotation(2, theta) @ _translation((0, 0, d)) @ _translation((arm.a[i], 0, 0))
                    @ _rotation(0, arm.alpha[i]))
        else:
            step = (_rotation(0, arm.alpha[i]) @ _translation((arm.a[i], 0, 0))
                    @ _rotation(2, theta) @ _translation((0, 0, d)))
        T.append(T[-1] @ step)
    return T


def _axes(arm: ChainArm, T: list[np.ndarray]) -> tuple[list, list]:
    """Joint j's axis z_j and a point P_j on it, in the base frame: z of frame j − 1 through its
    origin (standard), of frame j (modified), or u_j turned into the base frame at frame j's
    origin (URDF)."""
    if arm.convention == "urdf":
        return ([T[j + 1][:3, :3] @ arm.axis[j] for j in range(arm.dof)],
                [T[j + 1][:3, 3] for j in range(arm.dof)])
    k = 0 if arm.convention == "standard" else 1
    return ([T[j + k][:3, 2] for j in range(arm.dof)], [T[j + k][:3, 3] for j in range(arm.dof)])


def _state(arm: ChainArm, q, qd):
    """At one state: the frames, the axes and their points, the tool point, and the velocity of
    each axis' point and the angular velocity of the frame each axis is fixed in."""
    T = _frames(arm, q)
    z, P = _axes(arm, T)
    p = T[-1][:3, :3] @ arm.tool + T[-1][:3, 3]
    n = arm.dof

    def velocity(x, before):  # of a point x carried by the joints before `before`
        return sum((np.cross(z[i], x - P[i]) if arm.revolute[i] else z[i]) * qd[i]
                   for i in range(before)) if before else np.zeros(3)

    omega = [sum((z[i] * qd[i] for i in range(j) if arm.revolute[i]), np.zeros(3))
             for j in range(n)]
    return T, z, P, p, omega, [velocity(P[j], j) for j in range(n)], velocity(p, n)


def _each(f, *arrays) -> np.ndarray:
    return np.stack([f(*(a[k] for a in arrays)) for k in range(len(arrays[0]))])


def joint_positions(arm: ChainArm, q: np.ndarray) -> np.ndarray:
    """The base, the corners of the links and the tool point, shape (N, P, 3)."""
    return arm.corners(q)


def tip(arm: ChainArm, q: np.ndarray) -> np.ndarray:
    """The tool point's coordinates the task prescribes, shape (N, k)."""
    def one(x):
        T = _frames(arm, x)
        return (T[-1][:3, :3] @ arm.tool + T[-1][:3, 3])[[r for r in arm.rows if r < 3]]
    return _each(one, q)


def jacobian(arm: ChainArm, q: np.ndarray) -> np.ndarray:
    """The task's J from the joints' axes, shape (N, m, n)."""
    def one(x):
        _, z, P, p, _, _, _ = _state(arm, x, np.zeros(arm.dof))
        columns = [np.concatenate([np.cross(z[j], p - P[j]), z[j]]) if arm.revolute[j]
                   else np.concatenate([z[j], np.zeros(3)]) for j in range(arm.dof)]
        return np.stack(columns, -1)[list(arm.rows)]
    return _each(one, q)


def drift(arm: ChainArm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """J̇q̇, shape (N, m): each column's rate from its axis' turning and its point's motion."""
    def one(x, v):
        _, z, P, p, omega, P_rate, p_rate = _state(arm, x, v)
        out = np.zeros(6)
        for j in range(arm.dof):
            z_rate = np.cross(omega[j], z[j])
            if arm.revolute[j]:
                out[:3] += v[j] * (np.cross(z_rate, p - P[j]) + np.cross(z[j], p_rate - P_rate[j]))
                out[3:] += v[j] * z_rate
            else:
                out[:3] += v[j] * z_rate
        return out[list(arm.rows)]
    return _each(one, q, qd)


def _links(arm: ChainArm, x, v):
    """Each link's centre of mass c_i, its velocity, its angular velocity and its rotation."""
    T, z, P, _, _, _, _ = _state(arm, x, v)
    out = []
    for i in range(arm.dof):
        R = T[i + 1][:3, :3]
        c = T[i + 1][:3, 3] + R @ arm.com[i]
        v_c = sum(((np.cross(z[j], c - P[j]) if arm.revolute[j] else z[j]) * v[j]
                   for j in range(i + 1)), np.zeros(3))
        w = sum((z[j] * v[j] for j in range(i + 1) if arm.revolute[j]), np.zeros(3))
        out.append((c, v_c, w, R))
    return out


def kinetic(arm: ChainArm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """T(q, q̇), shape (N,)."""
    def one(x, v):
        return sum(0.5 * (m * v_c @ v_c + w @ R @ I @ R.T @ w)
                   for m, I, (_, v_c, w, R) in zip(arm.mass, arm.inertia, _links(arm, x, v)))
    return _each(one, q, qd)


def potential(arm: ChainArm, q: np.ndarray) -> np.ndarray:
    """V(q) = −Σ m_i gᵀ c_i, shape (N,)."""
    def one(x):
        return -sum(m * (arm.gravity @ c)
                    for m, (c, _, _, _) in zip(arm.mass, _links(arm, x, np.zeros(arm.dof))))
    return _each(one, q)
