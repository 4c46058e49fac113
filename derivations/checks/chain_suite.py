"""The checks of a spatial arm given as a DH table, one dict per check as checks.suite's.

At the assignment's state and at sampled states of its arm, the exact model (symbolic.chain,
evaluated at the parameters' values) against what shares no code with it: the numeric
transforms and Newton–Euler of checks.chain_newton_euler, and central differences of the model
itself (J of p, J̇q̇ along q̇, Ṁ − 2C). Each cost's solution against its definition at the
assignment's state: the task constraint through the forward pass, the KKT residual with
Newton–Euler's M and h and the joints' geometric J, null-space perturbations and SLSQP. The
errors and floors are checks.suite's, with L the arm's reach (Σ |a_i| + |d_i| + |tool|, a
prismatic joint's extension included).

Random tables: one in five of the random arms the options ask for (40 of the default 200),
each a table of 3 to 5 joints of random types at right angles (the textbooks' tables), in
either convention, with exact random lengths, masses and full inertias, derived by
symbolic.chain on its own (there is no generic model to share) and checked at one random
state against Newton–Euler; its costs joint, inertia and torque are solved by the product's
solver (symbolic.solutions, exactly over the rationals of the model's doubles) and judged as
the assignment's are. They depend on the seed alone and are kept in the store (kind
"chain_checks").
"""
from __future__ import annotations

import functools
import time
from fractions import Fraction

import numpy as np
import sympy as sp

from .. import store
from ..spec.assignment import Cost
from ..spec.chain import Chain, Joint
from ..symbolic import chain as symbolic_chain
from ..symbolic.model import Model
from . import chain_newton_euler as ne
from .finite_differences import FIRST_STEP, along, gradient
from .optimality import CostDefinition, minimise, perturbation_decrease
from . import stored as _stored
from .suite import (CHECKS, SOLUTION_CHECKS, SOLVER_ERRORS, Collector, Scales, _definition,
                    _exact, _fmt, _flat_max, _mv, _unusable, _vector, compare)
from .arms import number
from ..symbolic import solutions as solver
from ..symbolic.model import State

TABLE_SHARE = 5  # one random table per this many random arms of the options
KIND = "chain_checks"
CODE = ("derivations.checks.chain_suite",)
TABLE_COSTS = tuple(Cost(rule, "torque" if rule == "torque" else "acceleration", rule)
                    for rule in ("joint", "inertia", "torque"))


def run_chain_checks(chain: Chain, values: dict, q, qd, pdd, solutions: dict, *,
                     model: Model, random_cases: int = 200, sampled_states: int = 16,
                     seed: int = 0, stored: bool = False, log=None) -> list[dict]:
    """The assignment's checks, then those of random_cases // TABLE_SHARE random tables
    (read from the store with `stored`, where a first run left them)."""
    own, random_seed = np.random.SeedSequence(seed).spawn(2)
    out = _assignment_checks(chain, values, q, qd, pdd, solutions, model, sampled_states,
                             np.random.default_rng(own), log)
    tables = random_cases // TABLE_SHARE
    if not tables:
        return out
    began = time.perf_counter()

    def compute() -> list[dict]:
        collector = Collector()
        _random_table_checks(collector, np.random.default_rng(random_seed), tables)
        return collector.results()
    random = compute() if not stored else store.cached(
        KIND, {"tables": tables, "seed": seed}, code=CODE, compute=compute,
        dump=_stored.dumps, load=functools.partial(_stored.loads, names=set(CHECKS),
                                                   checks=CHECKS))
    if log is not None:
        log(f"  checks  {time.perf_counter() - began:6.2f} s  {tables} random tables")
    return out + random


def _assignment_checks(chain, values, q, qd, pdd, solutions, model, sampled_states, rng, log):
    began = time.perf_counter()
    numeric = ne.NumericChain.of(chain, {s: sp.sympify(v) for s, v in values.items()})
    n = chain.dof
    at = {s: sp.sympify(v) for s, v in values.items()}
    evaluate = Polynomials(model, at, numeric.revolute)

    def ev(Q, QD, *names):  # the model at each row of Q, QD (its quantities `names`)
        return evaluate(Q, QD, names)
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
        "jacobian_fd": lambda: compare(E["J"], _jacobian_fd(numeric, lambda x: ev(x, QD, "p")["p"],
                                                            Q), s.L),
        "drift_fd": lambda: compare(E["Jdot_qd"], along(
            lambda t: _mv(ev(Q + t[:, None] * QD, QD, "J")["J"], QD), t_q), s.acceleration),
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


def _jacobian_fd(numeric: ne.NumericChain, p, Q) -> np.ndarray:
    """The task's J at each row of Q by central differences: of the model's p for the tool
    point's rows; for those of the angular velocity, of the numeric transforms' last rotation
    R, whose ∂R/∂q_k Rᵀ is the skew matrix of J_ω's column k."""
    rows = numeric.rows
    out = np.empty((len(Q), len(rows), Q.shape[1]))
    position = [k for k, r in enumerate(rows) if r < 3]
    if position:
        out[:, position] = gradient(p, Q)
    angular = [k for k, r in enumerate(rows) if r >= 3]
    if angular:
        def rotation(x):
            return np.stack([ne.tool_rotation(numeric, xi) for xi in x])
        W = np.einsum("nijk,nlj->nilk", gradient(rotation, Q), rotation(Q))  # ∂R/∂q_k Rᵀ
        omega = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], 1)
        out[:, angular] = omega[:, [rows[k] - 3 for k in angular]]
    return out


class Polynomials:
    """A chain's model evaluated in floating point at many states, as the polynomials in
    cos q_i, sin q_i (a prismatic joint's q_i) and q̇_i that its entries are: each entry's
    terms as an array of exponents and one of coefficients. lambdify compiles the entries to
    Python instead, and a seven-joint arm's C is past what Python's compiler can nest.

    The entries are read term by term (symbolic.chain gives them multiplied out: sums of a
    rational times powers of those and of the parameters), the parameters' values and like
    terms collected exactly; an entry of any other form goes through sympy's Poly. Either
    way, each coefficient is the double nearest to its exact value, the terms in Poly's
    order."""

    NAMES = ("M", "C", "g", "p", "J", "Jdot_qd")

    def __init__(self, model: Model, values: dict, revolute, names=NAMES):
        q, qd = model.q, model.qd
        self.revolute = np.asarray(revolute, bool)
        self.symbols = [sp.Dummy(f"v{k}") for k in range(3 * len(q))]
        c, s_, v = (self.symbols[k::3] for k in range(3))
        to = {}
        for i, r in enumerate(self.revolute):
            to |= {sp.cos(q[i]): c[i], sp.sin(q[i]): s_[i]} if r else {q[i]: c[i]}
            to[qd[i]] = v[i]
        self._index = {x: self.symbols.index(d) for x, d in to.items()}
        self._values, self._numbers = values, {}
        self.shapes, self.entries = {}, {}
        for name in names:  # those read (C alone, for the generated code's check)
            m = getattr(model, name)
            self.shapes[name] = m.shape
            self.entries[name] = [self._read(e) or self._terms(e.xreplace(values).xreplace(to))
                                  for e in m]

    def _read(self, e: sp.Expr):
        """e's terms read off its sum of products, None where it is not such a sum."""
        collected: dict = {}
        width = len(self.symbols)
        for term in sp.Add.make_args(e):
            coeff, factors = term.as_coeff_mul()
            if not coeff.is_Rational:
                return None
            c = Fraction(coeff.p, coeff.q)
            monom = [0] * width
            for f in factors:
                base, exp = f.as_base_exp()
                k = self._index.get(base)
                if k is not None and exp.is_Integer and exp.p > 0:
                    monom[k] += int(exp)
                    continue
                number = self._number(f)
                if number is None:
                    return None
                c *= number
            key = tuple(monom)
            collected[key] = collected.get(key, 0) + c
        terms = sorted(((m, c) for m, c in collected.items() if c), reverse=True)
        return (np.array([m for m, _ in terms], dtype=float).reshape(-1, width),
                np.array([float(c) for _, c in terms], dtype=float))

    def _number(self, f: sp.Expr):
        """A factor free of the joints at the parameters' values, if rational."""
        if f not in self._numbers:
            x = f.xreplace(self._values)
            self._numbers[f] = Fraction(x.p, x.q) if x.is_Rational else None
        return self._numbers[f]

    def _terms(self, e: sp.Expr):
        poly = sp.Poly(sp.expand(e), *self.symbols)
        monoms, coeffs = zip(*poly.terms()) if not poly.is_zero else ((), ())
        return (np.array(monoms, dtype=float).reshape(-1, len(self.symbols)),
                np.array([float(c) for c in coeffs], dtype=float))

    def __call__(self, Q, QD, names=None) -> dict[str, np.ndarray]:
        """The quantities `names` (all by default) at each row of Q, QD."""
        Q, QD = np.atleast_2d(Q), np.atleast_2d(QD)
        X = np.empty((len(Q), len(self.symbols)))
        X[:, 0::3] = np.where(self.revolute, np.cos(Q), Q)
        X[:, 1::3] = np.where(self.revolute, np.sin(Q), 0.0)
        X[:, 2::3] = QD
        out = {}
        for name in names or self.entries:
            values = np.stack([(X[:, None, :] ** monoms[None]).prod(-1) @ coeffs
                               if len(coeffs) else np.zeros(len(X))
                               for monoms, coeffs in self.entries[name]], -1)
            rows, cols = self.shapes[name]
            out[name] = (values.reshape(len(X), rows) if cols == 1 else
                         values.reshape(len(X), rows, cols))
        return out


def _scales(numeric: ne.NumericChain, Q, QD, QDD) -> Scales:
    speed = np.abs(QD).sum(1)
    return Scales(np.array([max(ne.size(numeric, q), 1e-3) for q in Q]),
                  np.full(len(Q), numeric.mass.sum()),
                  np.full(len(Q), max(np.linalg.norm(numeric.gravity), 1.0)),
                  np.maximum.reduce([np.ones_like(speed), speed**2, np.abs(QDD).sum(1)]), speed)


def _skew(ev, Q, QD, E, t_q, s: Scales):
    M_dot = along(lambda t: ev(Q + t[:, None] * QD, QD, "M")["M"], t_q)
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


def random_table(rng: np.random.Generator, n: int, convention: str) -> Chain:
    """n joints of random types at right angles, exact random lengths (multiples of 1/8 up to
    1), masses and full positive definite inertias, gravity −9.81 ẑ and a tool point."""
    def r():
        return sp.Rational(int(rng.integers(-8, 9)), 8)
    angles = (0, sp.pi / 2, -sp.pi / 2, sp.pi)
    joints = []
    for _ in range(n):
        A = sp.Matrix(3, 3, lambda i, j: r())
        joints.append(Joint(type=("revolute", "prismatic")[int(rng.integers(2))], a=r(),
                            alpha=angles[int(rng.integers(4))], d=r(),
                            theta=angles[int(rng.integers(4))],
                            mass=sp.Rational(int(rng.integers(1, 9)), 4),
                            com=(r(), r(), r()), inertia=A * A.T / 4 + sp.eye(3) / 10))
    return Chain(convention, tuple(joints), (0, 0, -sp.Rational(981, 100)), (r(), r(), r()))


MAX_CONDITION = 100.0  # cond(J) of a random table's pose: far from singular
# joints of the random tables, inclusive: a 6R table of full inertias has a C of 10⁵ operations
# and takes seconds to derive and evaluate (tests/test_chain.py checks tables of 6 and 7)
TABLE_JOINTS = (3, 5)


def _regular_table(rng: np.random.Generator, convention: str):
    """A random table and a pose where its tool point's J has full rank 3, well conditioned
    (tables at right angles are often singular: parallel axes, aligned slides)."""
    while True:
        table = random_table(rng, int(rng.integers(TABLE_JOINTS[0], TABLE_JOINTS[1] + 1)),
                             convention)
        numeric = ne.NumericChain.of(table)
        for _ in range(4):
            q = rng.uniform(-2, 2, table.dof)
            if np.linalg.cond(ne.geometric_jacobian(numeric, q)) < MAX_CONDITION:
                return table, q, numeric


def _random_table_checks(collector: Collector, rng: np.random.Generator, count: int) -> None:
    for k in range(count):
        convention = ("standard", "modified")[k % 2]
        table, q, numeric = _regular_table(rng, convention)
        n = table.dof
        kinds = "".join("RP"[not j.revolute] for j in table.joints)
        model = symbolic_chain.derive(table)
        qd, qdd = (rng.uniform(-2, 2, n) for _ in range(2))
        pdd = rng.uniform(-3, 3, 3)
        E = Polynomials(model, {}, numeric.revolute)(q, qd)
        M, C, g, p, J, Jdot_qd = (E[k][0] for k in Polynomials.NAMES)
        s = _scales(numeric, q[None], qd[None], qdd[None])

        def label(_, k=k, n=n, kinds=kinds, convention=convention, q=q, qd=qd, qdd=qdd):
            return (f"random table {k} ({n} joints {kinds}, {convention} DH) at q={_fmt(q)}, "
                    f"q̇={_fmt(qd)}, q̈={_fmt(qdd)}")
        one = lambda a, b, floor: compare(a[None], b[None], floor)  # noqa: E731
        for name, errors in {
            "tool_position": one(p, ne.tool_position(numeric, q), s.L),
            "newton_euler_M": one(M, ne.inertia_matrix(numeric, q), s.inertia),
            "newton_euler_g": one(g, ne.gravity_torques(numeric, q), s.gravity),
            "newton_euler_Cqd": one(C @ qd, ne.velocity_torques(numeric, q, qd),
                                    s.inertia * s.w2),
            "newton_euler_tau": one(M @ qdd + C @ qd + g,
                                    ne.inverse_dynamics(numeric, q, qd, qdd), s.torque),
            "drift_newton_euler": one(J @ qdd + Jdot_qd,
                                      ne.tool_acceleration(numeric, q, qd, qdd), s.acceleration),
        }.items():
            collector.add(name, "random", errors, label)
        state = State(q=_exact(q), qd=_exact(qd), p=_exact(p), J=_exact(J),
                      Jdot_qd=_exact(Jdot_qd), M=_exact(M), C=_exact(C), g=_exact(g),
                      h=_exact(C) * _exact(qd) + _exact(g))
        try:
            solved = solver.solve_many(TABLE_COSTS, state,
                                       solver.task_rhs(state, _exact(pdd)))
        except SOLVER_ERRORS as exc:  # a broken solver fails its checks, it does not crash
            solved = exc
        for c, cost in enumerate(TABLE_COSTS):
            def tag(_, label=label, rule=cost.rule, pdd=pdd):
                return f"cost '{rule}', p̈={_fmt(pdd)}, " + label(0)
            if isinstance(solved, Exception) or solved[c] is None:
                problem = solved if isinstance(solved, Exception) else ValueError("no solution")
                measured = {name: _unusable(1, problem) for name in SOLUTION_CHECKS}
            else:
                sol = solved[c]
                try:
                    measured = _solution_errors(CostDefinition(cost.rule, cost.rule), numeric,
                                                q, qd, pdd, sol, {}, rng)
                except (ValueError, IndexError, np.linalg.LinAlgError) as exc:
                    measured = {name: _unusable(1, exc) for name in SOLUTION_CHECKS}
            for name, errors in measured.items():
                collector.add(name, "random", errors, tag)
