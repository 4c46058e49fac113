"""The arm's geometry and energies in numbers, from its links alone (not from the lambdified
model): joint positions for drawing poses, and a second route to J, J̇q̇, T and V, so that a
simulation's own checks do not reuse the formulas it was integrated with.

With θ_j = q_1 + … + q_j, ω_j = q̇_1 + … + q̇_j, e_j = (cos θ_j, sin θ_j), n_j = (−sin θ_j, cos θ_j):

    o_k = Σ_{j<k} l_j e_j (joints, o_{n+1} the tip)     J[:, r] = ẑ × (p − o_r)
    r_i = o_i + c_i e_i,  v_i = Σ_{j<i} l_j ω_j n_j + c_i ω_i n_i
    T = Σ_i ½ m_i |v_i|² + ½ I_i ω_i²,   V = −Σ_i m_i gravity · r_i

Every function takes states with time first, q and q̇ of shape (N, n).

>>> one = Arm(np.array([1.0]), np.array([2.0]), np.array([0.5]), np.array([0.1]),
...           np.array([0.0, -9.81]))
>>> kinetic(one, np.zeros((1, 1)), np.full((1, 1), 2.0))  # ½ (m c² + I) ω²
array([1.2])
>>> potential(one, np.full((1, 1), np.pi / 2))  # m g c with the link upright
array([9.81])
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..spec.assignment import Robot
from .model import number


@dataclass(frozen=True)
class Arm:
    """One planar chain in SI units: lengths, masses, coms (from joint i along link i) and
    inertias (about the centre of mass) of shape (n,), gravity (2,)."""
    lengths: np.ndarray
    masses: np.ndarray
    coms: np.ndarray
    inertias: np.ndarray
    gravity: np.ndarray

    @property
    def reach(self) -> float:
        return float(self.lengths.sum())


def arm(robot: Robot, values: Mapping) -> Arm:
    """The robot at the parameter values (MissingValues if one has none)."""
    row = lambda attr: np.array([number(getattr(link, attr), values)  # noqa: E731
                                 for link in robot.links])
    return Arm(row("length"), row("mass"), row("com"), row("inertia"),
               np.array([number(c, values) for c in robot.gravity]))


def joint_positions(arm: Arm, q: np.ndarray) -> np.ndarray:
    """Joints 1…n and the tip, shape (N, n+1, 2); joint 1 is at the origin."""
    theta = np.cumsum(q, axis=-1)
    steps = arm.lengths[..., None] * np.stack([np.cos(theta), np.sin(theta)], -1)
    zero = np.zeros(steps.shape[:-2] + (1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


def tip(arm: Arm, q: np.ndarray) -> np.ndarray:
    """The tip, shape (N, 2)."""
    return joint_positions(arm, q)[..., -1, :]


def jacobian(arm: Arm, q: np.ndarray) -> np.ndarray:
    """J, shape (N, 2, n): column r is ẑ × (p − o_r) for joint r at o_r."""
    o = joint_positions(arm, q)
    d = o[..., -1:, :] - o[..., :-1, :]          # (N, n, 2) tip relative to each joint
    return np.stack([-d[..., 1], d[..., 0]], -2)  # ẑ × (dx, dy) = (−dy, dx)


def drift(arm: Arm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """J̇q̇, shape (N, 2): J's column r is ẑ × (p − o_r), so its rate is ẑ × (ṗ − ȯ_r), with each
    joint's velocity ȯ_k = Σ_{r<k} q̇_r ẑ × (o_k − o_r)."""
    o = joint_positions(arm, q)                       # (N, n+1, 2)
    rel = o[:, :, None, :] - o[:, None, :-1, :]        # o_k − o_r, (N, n+1, n, 2)
    k = np.arange(o.shape[1])[:, None]
    mask = (np.arange(q.shape[1])[None, :] < k)[None, :, :, None]
    perp = np.stack([-rel[..., 1], rel[..., 0]], -1)   # ẑ × (o_k − o_r)
    v = (perp * mask * qd[:, None, :, None]).sum(2)    # ȯ_k, (N, n+1, 2)
    dv = v[:, -1:, :] - v[:, :-1, :]                   # ṗ − ȯ_r, (N, n, 2)
    return (np.stack([-dv[..., 1], dv[..., 0]], -1) * qd[..., None]).sum(1)


def _frames(q: np.ndarray):
    theta = np.cumsum(q, axis=-1)
    e = np.stack([np.cos(theta), np.sin(theta)], -1)
    return e, np.stack([-e[..., 1], e[..., 0]], -1)


def kinetic(arm: Arm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """T(q, q̇), shape (N,)."""
    _, nrm = _frames(q)
    omega = np.cumsum(qd, axis=-1)
    step = arm.lengths[..., None] * omega[..., None] * nrm
    v = np.cumsum(step, axis=-2) - step + arm.coms[..., None] * omega[..., None] * nrm
    return 0.5 * ((arm.masses * (v**2).sum(-1)).sum(-1) + (arm.inertias * omega**2).sum(-1))


def potential(arm: Arm, q: np.ndarray) -> np.ndarray:
    """V(q), shape (N,)."""
    e, _ = _frames(q)
    to_joint = np.cumsum(arm.lengths[..., None] * e, axis=-2) - arm.lengths[..., None] * e
    r = to_joint + arm.coms[..., None] * e
    return -(arm.masses * (r * arm.gravity).sum(-1)).sum(-1)

