"""Independent numeric kinematics of a planar chain: joint positions, tip, geometric Jacobian.

Written from the geometry (each joint turns everything beyond it about the joint), not from the
symbolic code, so that the symbolic J can be compared with something that shares no formula.
"""
from __future__ import annotations

import numpy as np

from .arms import Arm


def absolute_angles(q: np.ndarray) -> np.ndarray:
    """θ_j = q_1 + … + q_j, shape (N, n)."""
    return np.cumsum(q, axis=-1)


def joint_positions(arm: Arm, q: np.ndarray) -> np.ndarray:
    """Positions of joints 1…n and the tip, shape (N, n+1, 2); joint 1 is at the origin."""
    theta = absolute_angles(q)
    steps = arm.lengths[..., None] * np.stack([np.cos(theta), np.sin(theta)], -1)
    zero = np.zeros(steps.shape[:-2] + (1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


def tip_position(arm: Arm, q: np.ndarray) -> np.ndarray:
    """p(q), shape (N, 2)."""
    return joint_positions(arm, q)[..., -1, :]


def jacobian(arm: Arm, q: np.ndarray) -> np.ndarray:
    """Geometric Jacobian, shape (N, 2, n): column r is ẑ × (p − o_r) for joint r at o_r."""
    o = joint_positions(arm, q)
    d = o[..., -1:, :] - o[..., :-1, :]          # (N, n, 2) tip relative to each joint
    return np.stack([-d[..., 1], d[..., 0]], -2)  # ẑ × (dx, dy) = (−dy, dx)
