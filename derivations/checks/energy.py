"""Kinetic and potential energy of a planar chain, numerically, from centre-of-mass motion.

    r_i = Σ_{j<i} l_j e_j + c_i e_i,     v_i = Σ_{j<i} l_j ω_j n_j + c_i ω_i n_i
    T = Σ_i ½ m_i |v_i|² + ½ I_i ω_i²,   V = −Σ_i m_i gravity · r_i

with e_j = (cos θ_j, sin θ_j), n_j = (−sin θ_j, cos θ_j), θ_j = q_1 + … + q_j and
ω_j = q̇_1 + … + q̇_j.

>>> import numpy as np
>>> from derivations.checks.arms import Arm
>>> one = Arm(np.array([[1.0]]), np.array([[2.0]]), np.array([[0.5]]), np.array([[0.1]]),
...           np.array([[0.0, -9.81]]))
>>> kinetic(one, np.zeros((1, 1)), np.full((1, 1), 2.0))  # ½ (m c² + I) ω²
array([1.2])
>>> potential(one, np.full((1, 1), np.pi / 2))  # m g c with the link upright
array([9.81])
"""
from __future__ import annotations

import numpy as np

from .arms import Arm


def _frames(q: np.ndarray):
    theta = np.cumsum(q, axis=-1)
    e = np.stack([np.cos(theta), np.sin(theta)], -1)
    return e, np.stack([-e[..., 1], e[..., 0]], -1)


def com_positions(arm: Arm, q: np.ndarray) -> np.ndarray:
    """r_i, shape (N, n, 2)."""
    e, _ = _frames(q)
    to_joint = np.cumsum(arm.lengths[..., None] * e, axis=-2) - arm.lengths[..., None] * e
    return to_joint + arm.coms[..., None] * e


def com_velocities(arm: Arm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """v_i, shape (N, n, 2)."""
    _, nrm = _frames(q)
    omega = np.cumsum(qd, axis=-1)[..., None]
    step = arm.lengths[..., None] * omega * nrm
    return np.cumsum(step, axis=-2) - step + arm.coms[..., None] * omega * nrm


def kinetic(arm: Arm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """T(q, q̇), shape (N,)."""
    v = com_velocities(arm, q, qd)
    omega = np.cumsum(qd, axis=-1)
    return 0.5 * ((arm.masses * (v**2).sum(-1)).sum(-1) + (arm.inertias * omega**2).sum(-1))


def potential(arm: Arm, q: np.ndarray) -> np.ndarray:
    """V(q), shape (N,)."""
    r = com_positions(arm, q)
    return -(arm.masses * (r * arm.gravity[:, None, :]).sum(-1)).sum(-1)
