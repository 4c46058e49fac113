"""Spatial arms from a Denavit–Hartenberg table: the symbolic model (symbolic.chain, by the
links' Jacobians and energies) against the numeric Newton–Euler written on its own
(checks.chain_newton_euler, homogeneous transforms), on random arms of revolute and prismatic
joints in both conventions; and a planar arm written as a table against the planar model."""
import random

import numpy as np
import pytest
import sympy as sp

from derivations.checks import chain_newton_euler as ne
from derivations.spec.assignment import Link, Robot
from derivations.spec.chain import Chain, Joint, rod
from derivations.symbolic import chain, model as planar

ANGLES = [0, sp.pi / 2, -sp.pi / 2, sp.pi / 3, sp.pi / 7]


def _random_chain(rng: random.Random, n: int, convention: str) -> Chain:
    """n joints of random types, lengths and offsets, masses and full (positive definite)
    inertia matrices, every number exact."""
    def r():
        return sp.Rational(rng.randint(-8, 8), 8)
    joints = []
    for _ in range(n):
        A = sp.Matrix(3, 3, lambda i, j: r())
        joints.append(Joint(type=rng.choice(["revolute", "prismatic"]), a=r(),
                            alpha=rng.choice(ANGLES), d=r(), theta=rng.choice(ANGLES),
                            mass=sp.Rational(rng.randint(1, 8), 4), com=(r(), r(), r()),
                            inertia=A * A.T / 4 + sp.eye(3) / 10))
    return Chain(convention, tuple(joints), gravity=(r(), r(), -sp.Rational(981, 100)),
                 tool=(r(), r(), r()))


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(6))
def test_the_model_of_a_table_is_the_newton_euler_dynamics(seed, convention):
    """M, C q̇, g, p and p̈ = J q̈ + J̇ q̇ at three random states of a random arm of 2 to 4
    joints: the exact model evaluated against the numeric recursion, to round-off."""
    rng = random.Random(seed)
    arm = _random_chain(rng, 2 + seed % 3, convention)
    m = chain.derive(arm)
    numeric = ne.NumericChain.of(arm)
    n = arm.dof
    for _ in range(3):
        q, qd, qdd = (np.array([rng.uniform(-2, 2) for _ in range(n)]) for _ in range(3))
        at = dict(zip(m.q, q)) | dict(zip(m.qd, qd))

        def ev(M):
            return np.array(M.xreplace(at).evalf(), dtype=float)
        M = ev(m.M)
        assert np.allclose(M, ne.inertia_matrix(numeric, q), atol=1e-12)
        assert np.allclose(M, M.T, atol=1e-12)
        assert np.allclose(ev(m.C) @ qd, ne.velocity_torques(numeric, q, qd), atol=1e-12)
        assert np.allclose(ev(m.g).ravel(), ne.gravity_torques(numeric, q), atol=1e-12)
        tau = M @ qdd + ev(m.C) @ qd + ev(m.g).ravel()
        assert np.allclose(tau, ne.inverse_dynamics(numeric, q, qd, qdd), atol=1e-12)
        assert np.allclose(ev(m.p).ravel(), ne.tool_position(numeric, q), atol=1e-12)
        assert np.allclose(ev(m.J) @ qdd + ev(m.Jdot_qd).ravel(),
                           ne.tool_acceleration(numeric, q, qd, qdd), atol=1e-12)


def test_both_sides_see_a_prismatic_joint_and_a_revolute_one():
    """The random arms above mix the two types in both conventions."""
    seen = set()
    for seed in range(6):
        for convention in ("standard", "modified"):
            arm = _random_chain(random.Random(seed), 2 + seed % 3, convention)
            seen |= {(convention, j.type) for j in arm.joints}
    assert len(seen) == 4


def _planar_table(convention: str, l, m, g) -> Chain:
    """Two uniform rods in the plane z = 0 as a table: link i along x_i, its centre halfway."""
    inertia = [rod(m[i], l[i]) for i in range(2)]
    if convention == "standard":  # frame i at the far end of link i
        joints = [Joint("revolute", l[i], 0, 0, 0, m[i], (-l[i] / 2, 0, 0), inertia[i])
                  for i in range(2)]
        tool = (0, 0, 0)
    else:  # frame i on joint i: a_{i-1} on row i, the tool at the end of link 2
        joints = [Joint("revolute", 0 if i == 0 else l[0], 0, 0, 0, m[i], (l[i] / 2, 0, 0),
                        inertia[i]) for i in range(2)]
        tool = (l[1], 0, 0)
    return Chain(convention, tuple(joints), gravity=(0, -g, 0), tool=tool)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_a_planar_arm_as_a_table_has_the_planar_model(convention):
    """Exactly, in symbols: the same p, J, J̇q̇, M, C, g as the planar derivation."""
    l = sp.symbols("l1 l2", positive=True)
    m = sp.symbols("m1 m2", positive=True)
    g = sp.Symbol("g", positive=True)
    spatial = chain.derive(_planar_table(convention, l, m, g))
    flat = planar.derive(Robot(links=tuple(Link(l[i], m[i], l[i] / 2, m[i] * l[i]**2 / 12)
                                           for i in range(2)), gravity=(0, -g)))
    for name in ("M", "C", "g"):
        difference = getattr(spatial, name) - getattr(flat, name)
        assert difference.applyfunc(sp.trigsimp) == sp.zeros(*difference.shape), name
    for name in ("p", "J", "Jdot_qd"):
        difference = getattr(spatial, name)[:2, :] - getattr(flat, name)
        assert difference.applyfunc(sp.trigsimp) == sp.zeros(*difference.shape), name
        assert getattr(spatial, name)[2, :] == sp.zeros(1, getattr(spatial, name).cols)
