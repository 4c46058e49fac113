"""Recursive Newton–Euler inverse dynamics of a planar chain of rigid links, numerically.

Written from the equations of motion of each link, not from the symbolic model:

forward pass (base to tip), with the base accelerating at −gravity so that gravity needs no
separate term:
    ω_i = ω_{i−1} + q̇_i,   α_i = α_{i−1} + q̈_i,   e_i = (cos θ_i, sin θ_i),  n_i = ẑ × e_i
    a_{c,i}   = a_{o,i} + α_i c_i n_i − ω_i² c_i e_i      (centre of mass)
    a_{o,i+1} = a_{o,i} + α_i l_i n_i − ω_i² l_i e_i      (next joint)
backward pass (tip to base), f_i the force and τ_i the moment link i−1 exerts on link i:
    f_i = f_{i+1} + m_i a_{c,i}
    τ_i = τ_{i+1} + I_i α_i + (c_i e_i) × f_i + ((l_i − c_i) e_i) × f_{i+1}
(Newton for the link, and Euler about its centre of mass: f_i acts at −c_i e_i from it, −f_{i+1}
at (l_i − c_i) e_i). τ_i is the joint torque.

>>> import numpy as np
>>> from derivations.checks.arms import Arm
>>> one = Arm(np.array([[1.0]]), np.array([[2.0]]), np.array([[0.5]]), np.array([[0.1]]),
...           np.array([[0.0, -9.81]]))
>>> q, qd, qdd = np.zeros((1, 1)), np.zeros((1, 1)), np.ones((1, 1))
>>> inverse_dynamics(one, q, qd, qdd)  # (m c² + I) q̈ + m g c
array([[10.41]])
"""
from __future__ import annotations

import numpy as np

from .arms import Arm


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z-component of a × b for (..., 2) vectors."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def forward_pass(arm: Arm, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                 base_acceleration: np.ndarray) -> dict[str, np.ndarray]:
    """Link rates, centre-of-mass and joint accelerations; every array has the batch first."""
    N, n = q.shape
    theta = omega = alpha = np.zeros(N)
    a_joint = np.broadcast_to(base_acceleration, (N, 2)).astype(float)
    out = {name: [] for name in ("omega", "alpha", "e", "a_com")}
    for i in range(n):
        theta = theta + q[:, i]
        omega = omega + qd[:, i]
        alpha = alpha + qdd[:, i]
        e = np.stack([np.cos(theta), np.sin(theta)], -1)
        nrm = np.stack([-e[:, 1], e[:, 0]], -1)

        def moved(r):  # acceleration of the point r along link i from joint i
            return a_joint + (alpha * r)[:, None] * nrm - (omega**2 * r)[:, None] * e
        out["a_com"].append(moved(arm.coms[:, i]))
        a_joint = moved(arm.lengths[:, i])
        out["omega"].append(omega)
        out["alpha"].append(alpha)
        out["e"].append(e)
    result = {k: np.stack(v, 1) for k, v in out.items()}
    result["a_tip"] = a_joint
    return result


def inverse_dynamics(arm: Arm, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                     gravity: bool = True) -> np.ndarray:
    """Joint torques τ(q, q̇, q̈), shape (N, n)."""
    q, qd, qdd = (np.atleast_2d(np.asarray(x, float)) for x in (q, qd, qdd))
    base = -arm.gravity if gravity else np.zeros_like(arm.gravity)
    fw = forward_pass(arm, q, qd, qdd, base)
    N, n = q.shape
    f_next = np.zeros((N, 2))
    tau_next = np.zeros(N)
    tau = np.empty((N, n))
    for i in reversed(range(n)):
        e = fw["e"][:, i]
        c, l = arm.coms[:, i], arm.lengths[:, i]
        f = f_next + arm.masses[:, i, None] * fw["a_com"][:, i]
        tau[:, i] = (tau_next + arm.inertias[:, i] * fw["alpha"][:, i]
                     + _cross(c[:, None] * e, f) + _cross((l - c)[:, None] * e, f_next))
        f_next, tau_next = f, tau[:, i]
    return tau


def inertia_matrix(arm: Arm, q: np.ndarray) -> np.ndarray:
    """M(q) column by column: column k is τ for q̈ = e_k with q̇ = 0 and gravity off, (N, n, n)."""
    q = np.atleast_2d(q)
    zero = np.zeros_like(q)
    columns = []
    for k in range(q.shape[1]):
        unit = zero.copy()
        unit[:, k] = 1.0
        columns.append(inverse_dynamics(arm, q, zero, unit, gravity=False))
    return np.stack(columns, -1)


def gravity_torques(arm: Arm, q: np.ndarray) -> np.ndarray:
    """g(q) = τ(q, 0, 0), (N, n)."""
    zero = np.zeros_like(np.atleast_2d(q))
    return inverse_dynamics(arm, q, zero, zero)


def velocity_torques(arm: Arm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """C(q, q̇) q̇ = τ(q, q̇, 0) with gravity off, (N, n)."""
    return inverse_dynamics(arm, q, qd, np.zeros_like(np.atleast_2d(q)), gravity=False)


def tip_acceleration(arm: Arm, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """p̈ = J q̈ + J̇ q̇ of the tip from the forward pass (fixed base), (N, 2)."""
    q = np.atleast_2d(q)
    return forward_pass(arm, q, qd, qdd, np.zeros((q.shape[0], 2)))["a_tip"]
