"""The checks of a spatial arm given as a DH table, one dict per check as checks.suite's.

At the assignment's state and at sampled states of its arm, the exact model (symbolic.chain,
evaluated at the parameters' values) against what shares no code with it: the numeric
transforms and Newton–Euler of checks.chain_newton_euler, and central differences of the model
itself (J of p, J̇q̇ along q̇, Ṁ − 2C). Each cost's solution against its definition at the
assignment's state: the task constraint through the forward pass, the KKT residual with
Newton–Euler's M and h and the joints' geometric J, null-space perturbations and SLSQP. The
errors and floors are checks.suite's, with L the arm's reach (Σ |a_i| + |d_i| + |tool|, a
prismatic joint's extension included).

Random tables (tests/test_chain.py checks the model on them) are not part of a build's checks
yet: each would be derived on its own, with no generic model to share.
"""
from __future__ import annotations

import time

import numpy as np
import sympy as sp

from ..spec.chain import Chain
from ..symbolic.model import Model
from . import chain_newton_euler as ne
from .finite_differences import FIRST_STEP, along, gradient
from .optimality import CostDefinition, minimise, perturbation_decrease
from .suite import (SOLUTION_CHECKS, Collector, Scales, _definition, _fmt, _flat_max, _mv,
                    _unusable, _vector, compare)
from .arms import number


def run_chain_checks(chain: Chain, values: dict, q, qd, pdd, solutions: dict, *,
                     model: Model, sampled_states: int = 16, seed: int = 0,
                     log=None) -> list[dict]:
    began = time.perf_counter()
    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(2)[0])
    numeric = ne.NumericChain.of(chain, {s: sp.sympify(v) for s, v in values.items()})
    n = chain.dof
    at = {s: sp.sympify(v) for s, v in values.items()}
    quantities = [getattr(model, k).xreplace(at) for k in ("M", "C", "g", "p", "J", "Jdot_qd")]
    f = sp.lambdify([model.q, model.qd], quantities, "numpy")

    def ev(Q, QD):  # the model at each row of Q, QD
        rows = [[np.array(x, dtype=float) for x in f(qq, vv)] for qq, vv in zip(Q, QD)]
        names = ("M", "C", "g", "p", "J", "Jdot_qd")
        return {k: np.stack([r[i].reshape(r[i].shape[0], -1).squeeze(-1) if k in
                             ("g", "p", "Jdot_qd") else r[i] for r in rows])
                for i, k in enumerate(names)}
    q0, qd0, pdd0 = (np.array([number(x, values) for x in v]) for v in (q, qd, pdd))
    Q = np.vstack([q0, rng.uniform(-np.pi, np.pi, (sampled_states, n))])
    for j in range(n):  # a prismatic joint's samples stay near its own extension
        if not numeric.revolute[j]:
            Q[1:, j] = q0[j] + rng.uniform(-0.5, 0.5, sampled_states)
    QD = np.vstack([qd0, rng.uniform(-2, 2, (sampled_states, n))])
    QDD = rng.uniform(-3, 3, (1 + sampled_states, n))
    E = ev(Q, QD)
    s = _scales(numeric, Q, QD, QDD)

    def label(k):
        where = "the assignment's state" if k == 0 else f"the assignment's arm at sampled state {k}"
        return f"{where}: q={_fmt(Q[k])}, q̇={_fmt(QD[k])}, q̈={_fmt(QDD[k])}"

    def each(function, *arrays):
        return np.stack([function(numeric, *(a[k] for a in arrays)) for k in range(len(Q))])
    t_q = (FIRST_STEP * np.maximum(1.0, np.abs(Q).max(1)) / np.maximum(1.0, np.abs(QD).max(1)))
    collector = Collector()
    model_checks = {
        "tool_position": lambda: compare(E["p"], each(ne.tool_position, Q), s.L),
        "jacobian_fd": lambda: compare(E["J"], gradient(lambda x: ev(x, QD)["p"], Q), s.L),
        "drift_fd": lambda: compare(E["Jdot_qd"], along(
            lambda t: _mv(ev(Q + t[:, None] * QD, QD)["J"], QD), t_q), s.acceleration),
        "newton_euler_tau": lambda: compare(
            _mv(E["M"], QDD) + _mv(E["C"], QD) + E["g"], each(ne.inverse_dynamics, Q, QD, QDD),
            s.torque),
        "newton_euler_M": lambda: compare(E["M"], each(ne.inertia_matrix, Q), s.inertia),
        "newton_euler_g": lambda: compare(E["g"], each(ne.gravity_torques, Q), s.gravity),
        "newton_euler_Cqd": lambda: compare(_mv(E["C"], QD), each(ne.velocity_torques, Q, QD),
                                            s.inertia * s.w2),
        "skew_symmetry": lambda: _skew(ev, Q, QD, E, t_q, s),
    }
    for name, check in model_checks.items():
        try:
            errors = check()
        except (ValueError, IndexError, np.linalg.LinAlgError) as exc:
            errors = _unusable(len(Q), exc)
        collector.add(name, "assignment", errors, label)
    for cid, sol in solutions.items():
        def tag(k, cid=cid):
            return f"cost '{cid}' at the assignment's state"
        try:
            measured = _solution_errors(_definition(sol.cost, values, n, 1), numeric, q0, qd0,
                                        pdd0, sol, values, rng)
        except (ValueError, IndexError, np.linalg.LinAlgError) as exc:
            measured = {name: _unusable(1, exc) for name in SOLUTION_CHECKS}
        for name, errors in measured.items():
            collector.add(name, "assignment", errors, tag)
    if log is not None:
        log(f"  checks  {time.perf_counter() - began:6.2f} s  the assignment's state and "
            f"{sampled_states} sampled states of its arm")
    return collector.results()


def _scales(numeric: ne.NumericChain, Q, QD, QDD) -> Scales:
    speed = np.abs(QD).sum(1)
    return Scales(np.array([max(ne.size(numeric, q), 1e-3) for q in Q]),
                  np.full(len(Q), numeric.mass.sum()),
                  np.full(len(Q), max(np.linalg.norm(numeric.gravity), 1.0)),
                  np.maximum.reduce([np.ones_like(speed), speed**2, np.abs(QDD).sum(1)]), speed)


def _skew(ev, Q, QD, E, t_q, s: Scales):
    M_dot = along(lambda t: ev(Q + t[:, None] * QD, QD)["M"], t_q)
    S = M_dot - 2 * E["C"]
    return compare(S + np.swapaxes(S, 1, 2), np.zeros_like(M_dot),
                   s.inertia * np.maximum(1.0, s.speed))


def _solution_errors(cost: CostDefinition, numeric: ne.NumericChain, q, qd, pdd, sol, values,
                     rng) -> dict[str, tuple]:
    """The solution at the assignment's state against its definition, with M, h and J that
    share nothing with the symbolic model."""
    qdd, lam, tau = (_vector(x, values)[None] for x in (sol.qdd, sol.lam, sol.tau))
    value = np.array([number(sol.value, values)])
    M = ne.inertia_matrix(numeric, q)[None]
    h = ne.inverse_dynamics(numeric, q, qd, np.zeros_like(q))[None]
    J = ne.geometric_jacobian(numeric, q)[None]
    s = _scales(numeric, q[None], qd[None], qdd)
    out = {"constraint": compare(ne.tool_acceleration(numeric, q, qd, qdd[0])[None], pdd[None],
                                 s.acceleration)}
    H, f = cost.quadratic(M, h)
    size = np.maximum(1.0, np.abs(qdd).max(1))
    out["kkt_residual"] = compare(cost.gradient(qdd, M, h), np.einsum("nji,nj->ni", J, lam),
                                  _flat_max(H) * size + _flat_max(f))
    cost_floor = np.abs(cost.value(qdd, M, h)) + 0.5 * _flat_max(H) * size**2
    if numeric.dof > J.shape[1]:
        drop = perturbation_decrease(cost, qdd, M, h, J, rng)
        out["null_space_perturbation"] = (drop, drop / cost_floor)
    b = pdd - ne.tool_acceleration(numeric, q, qd, np.zeros_like(q))
    found = minimise(cost, M[0], h[0], J[0], b, rng.normal(size=numeric.dof) * size[0])
    out["scipy_minimize"] = compare(found[None], qdd, np.ones(1))
    out["solution_tau"] = compare(tau, ne.inverse_dynamics(numeric, q, qd, qdd[0])[None],
                                  s.torque)
    out["solution_value"] = compare(value, cost.value(qdd, M, h), cost_floor)
    return out
