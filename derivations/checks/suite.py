"""All checks, run for the assignment's arm and for random arms, summarised one dict per check.

Errors. For a computed quantity a against an independent reference b (one case = one arm at one
state), the absolute error is max |a − b| over the entries and the relative error is

    max |a − b| / max(‖b‖∞, floor)

where the floor is the natural size of the quantity for that arm (stated in each dict as
`floor`), so that quantities that vanish at a state (J̇q̇ and C q̇ at rest) are judged against
how large they could be, not divided by zero. With L = Σ l_i, m = Σ m_i, G = max(‖gravity‖, 1),
w² = max(1, ‖q̇‖₁², ‖q̈‖₁) (SI units; ‖q̇‖₁ bounds every link's angular velocity):

    positions, J: L      accelerations: L w²      M: m L²      g: m L G
    C q̇: m L² w²        torques: m L (L w² + G)  Ṁ − 2C: m L² max(1, ‖q̇‖₁)

Tolerances. Comparisons of two closed forms evaluated in double precision (Newton–Euler,
geometry) differ by a few ε times the size of the terms, ~1e-14: tolerance 1e-9. Central
differences with h = ε^(1/3) max(1, |x|) have error ~ε^(2/3) ≈ 4e-11: tolerance 1e-6 (see
finite_differences). The smallest error injected in the tests (one link's inertia doubled in M
of the homework arm) changes M q̈ + C q̇ + g by 1e-3 of its floor, and it is still caught with
six orders of magnitude to spare; the finite-difference tolerances sit four orders above the
method's own error and three below that smallest injected error.
"""
from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sympy as sp
from sympy.polys.matrices.exceptions import DMError

from ..spec.assignment import Cost, Robot
from ..errors import BuildFailed
from ..notation import DISPLAY_MARGIN, display_bound
from .. import arithmetic, store  # noqa: F401 (arithmetic: its kernels, in the store key)
from ..symbolic import solutions as solver  # what the random arms' solutions come from
from ..symbolic.model import Model, State, derive
from . import energy, kinematics, newton_euler
from . import stored as _stored
from .arms import Arm, arm_from_robot, number, random_arms, regular_poses
from .finite_differences import FIRST_STEP, QUADRATIC_STEP, along, gradient, hessian
from .lambdified import ModelUnderTest, generic_model, preload_generic
from .optimality import BUILTIN, CostDefinition, minimise, perturbation_decrease

RANDOM_LINKS = (2, 6)  # link counts of the random arms, inclusive
EXACT = 1e-9       # two closed forms in double precision
DIFFERENCE = 1e-6  # closed form vs central differences
PERTURBATION = 1e-12  # cost drop relative to the cost's size: the difference's round-off is ~ε
MINIMISER = 1e-6   # SLSQP's q̈ vs the KKT q̈, relative to max(‖q̈‖∞, 1 rad/s²)

FIRST_RULE = "ε^(1/3) ≈ 6.1e-6 × max(1, |x_j|) per coordinate"


@dataclass(frozen=True)
class Check:
    method: str
    tolerance: float
    floor: str
    step: float | None = None
    step_rule: str | None = None
    margin: int = DISPLAY_MARGIN  # decades from the tolerance down to its display bound

    @property
    def display_bound(self) -> float:
        """What a report shows an error below as `< bound` (notation.display_bound)."""
        return display_bound(self.tolerance, self.margin)


CHECKS: dict[str, Check] = {
    "tip_position": Check("tip position p(q) vs Σ_j l_j e(θ_j) (independent forward kinematics)",
                          EXACT, "L"),
    "tool_position": Check("tool position p(q) vs the product of the DH table's homogeneous "
                           "transforms (numeric)", EXACT, "L"),
    "jacobian_fd": Check("Jacobian J(q) vs central differences of p(q)", DIFFERENCE, "L",
                         FIRST_STEP, FIRST_RULE),
    "drift_fd": Check("J̇q̇ vs central difference of J(q + t q̇) q̇ at t = 0", DIFFERENCE, "L w²",
                      FIRST_STEP, "t = ε^(1/3) max(1, ‖q‖∞) / max(1, ‖q̇‖∞), so each q_j moves "
                      "by at most ε^(1/3) max(1, ‖q‖∞)"),
    "drift_newton_euler": Check("J q̈ + J̇q̇ vs the tool's acceleration in the Newton–Euler "
                                "forward pass", EXACT, "L w²"),
    "newton_euler_tau": Check("Newton–Euler τ(q, q̇, q̈) vs M q̈ + C q̇ + g", EXACT,
                              "m L (L w² + G)"),
    "newton_euler_M": Check("M vs Newton–Euler τ for unit q̈ (q̇ = 0, gravity off), column by "
                            "column", EXACT, "m L²"),
    "newton_euler_g": Check("G vs Newton–Euler τ(q, 0, 0)", EXACT, "m L G"),
    "newton_euler_Cqd": Check("C q̇ vs Newton–Euler τ(q, q̇, 0) with gravity off", EXACT,
                              "m L² w²"),
    "kinetic_hessian": Check("M vs the kinetic-energy Hessian ∂²T/∂q̇² by central second "
                             "differences", EXACT, "m L²", QUADRATIC_STEP,
                             "1 × max(1, |q̇_j|): T is exactly quadratic in q̇, so the second "
                             "difference has no truncation error and the largest step has the "
                             "least round-off (ε T / h²)"),
    "potential_gradient": Check("G vs the potential gradient ∂V/∂q by central differences",
                                DIFFERENCE, "m L G", FIRST_STEP, FIRST_RULE),
    "euler_lagrange": Check("Euler–Lagrange residual d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q − (M q̈ + C q̇ + g) "
                            "by finite differences", DIFFERENCE, "m L (L w² + G)", FIRST_STEP,
                            "∂/∂q: " + FIRST_RULE + "; ∂T/∂q̇ by a central difference with step "
                            "max(1, ‖q̇‖∞) (exact: T is quadratic in q̇); d/dt along "
                            "q + t q̇ + ½t² q̈ with t = ε^(1/3) / max(1, ‖q̇‖∞, ‖q̈‖∞^½)"),
    "skew_symmetry": Check("Ṁ − 2C skew-symmetric, Ṁ by central difference of M(q + t q̇)",
                           DIFFERENCE, "m L² max(1, ‖q̇‖₁)", FIRST_STEP,
                           "t = ε^(1/3) max(1, ‖q‖∞) / max(1, ‖q̇‖∞)"),
    "constraint": Check("task constraint of the solver's q̈ (symbolic.solutions): tip "
                        "acceleration of the Newton–Euler forward pass at (q, q̇, q̈) vs p̈ (i.e. "
                        "J q̈ = p̈ − J̇q̇ with an independent J, J̇q̇)", EXACT, "L w²"),
    "kkt_residual": Check("KKT residual of the solver's q̈ and λ: ∇cost(q̈) − Jᵀλ, the cost "
                          "written from its definition with Newton–Euler M and h and the "
                          "geometric J", EXACT,
                          "‖H‖ max(1, ‖q̈‖∞) + ‖f‖ (the cost's gradient ∇ = H q̈ + f)"),
    "null_space_perturbation": Check(
        "null-space perturbations of the solver's q̈: cost(q̈ + s N z) ≥ cost(q̈) for 16 random "
        "feasible directions ±z (N z in the null space of J) and s = 1e-6, 1e-5, …, 1e3 × "
        "max(1, ‖q̈‖∞)",
        PERTURBATION, "|cost(q̈)| + ½ ‖H‖ max(1, ‖q̈‖∞)² (error = the largest drop)"),
    # SLSQP stops where its own tolerance says, at an error that its arithmetic's last bits
    # move by orders of magnitude (5e-10 or 1e-8 on two machines): shown against the tolerance
    "scipy_minimize": Check("scipy.optimize.minimize (SLSQP with the equality constraint, ftol "
                            "1e-12, in Hessian-scaled variables) from a random start reaches the "
                            "solver's q̈", MINIMISER, "max(‖q̈‖∞, 1 rad/s²)", margin=0),
    "solution_tau": Check("the solver's τ vs Newton–Euler τ(q, q̇, q̈)", EXACT, "m L (L w² + G)"),
    "solution_value": Check("the solver's cost value vs the cost written from its definition at q̈",
                            EXACT, "|cost(q̈)| + ½ ‖H‖ max(1, ‖q̈‖∞)²"),
}


class CheckFailed(BuildFailed):
    """Some check failed; the message names each check, its worst case and its error."""

    exit_code = 1

    def __init__(self, failed: list[dict]):
        self.failed = failed
        super().__init__("; ".join(describe_failure(r) for r in failed))


def describe_failure(r: dict) -> str:
    return (f"check {r['name']} ({r['scope']}, {r['method']}) failed: relative error "
            f"{r['max_rel_error']:.3g} > tolerance {r['tolerance']:g} (absolute "
            f"{r['max_abs_error']:.3g}) at {r['worst_case']}")


def failures(results: list[dict]) -> list[dict]:
    return [r for r in results if not r["passed"]]


def require_passed(results: list[dict]) -> list[dict]:
    """The results, or CheckFailed if any failed (the build stops with exit code 1)."""
    failed = failures(results)
    if failed:
        raise CheckFailed(failed)
    return results


# --- error measures ---------------------------------------------------------------------------

def _flat_max(x: np.ndarray) -> np.ndarray:
    x = np.abs(x).reshape(x.shape[0], -1)
    return x.max(1) if x.shape[1] else np.zeros(x.shape[0])


def compare(a: np.ndarray, b: np.ndarray, floor: np.ndarray) -> tuple:
    """(absolute, relative) error per case; a shape mismatch (a transposed J) is an infinite error."""
    if a.shape != b.shape:
        inf = np.full(b.shape[0], np.inf)
        return inf, inf, f"shape {a.shape[1:]} where {b.shape[1:]} was expected"
    err = _flat_max(a - b)
    err = np.where(np.isfinite(err), err, np.inf)
    return err, err / np.maximum(_flat_max(b), floor)


def _unusable(cases: int, exc: Exception) -> tuple:
    """A check that could not even be computed (e.g. a wrongly shaped matrix) fails everywhere."""
    inf = np.full(cases, np.inf)
    return inf, inf, f"not computable: {type(exc).__name__}: {exc}"


@dataclass(frozen=True)
class Scales:
    """The floors of the relative errors, per case."""
    L: np.ndarray
    mass: np.ndarray
    G: np.ndarray
    w2: np.ndarray
    speed: np.ndarray

    @staticmethod
    def of(arm: Arm, qd: np.ndarray, qdd: np.ndarray) -> "Scales":
        speed = np.abs(qd).sum(1)
        return Scales(arm.lengths.sum(1), arm.masses.sum(1),
                      np.maximum(np.linalg.norm(arm.gravity, axis=1), 1.0),
                      np.maximum.reduce([np.ones_like(speed), speed**2, np.abs(qdd).sum(1)]), speed)

    @property
    def acceleration(self):
        return self.L * self.w2

    @property
    def inertia(self):
        return self.mass * self.L**2

    @property
    def gravity(self):
        return self.mass * self.L * self.G

    @property
    def torque(self):
        return self.mass * self.L * (self.L * self.w2 + self.G)


class Collector:
    """Per-case errors of each (check, scope), summarised into one dict each."""

    def __init__(self):
        self._parts: dict[tuple[str, str], list] = {}

    def add(self, name: str, scope: str, errors: tuple, label: Callable[[int], str]) -> None:
        """errors: (absolute, relative) per case, optionally a note saying why they are infinite."""
        note = errors[2] if len(errors) > 2 else None
        self._parts.setdefault((name, scope), []).append((errors[0], errors[1], label, note))

    def results(self) -> list[dict]:
        out = []
        for (name, scope), parts in self._parts.items():
            check = CHECKS[name]
            cases = sum(len(a) for a, _, _, _ in parts)
            worst, max_abs, max_rel = "no cases", 0.0, 0.0
            for a, r, label, note in parts:
                if not len(r):
                    continue
                max_abs = max(max_abs, float(a.max()))
                k = int(np.argmax(r))
                if worst == "no cases" or r[k] > max_rel:
                    max_rel, worst = float(r[k]), label(k) + (f" ({note})" if note else "")
            out.append({
                "name": name, "method": check.method, "scope": scope, "cases": cases,
                "step": check.step, "max_abs_error": max_abs, "max_rel_error": max_rel,
                "tolerance": check.tolerance,
                "passed": bool(np.isfinite(max_rel) and max_rel <= check.tolerance),
                "worst_case": worst, "floor": check.floor, "step_rule": check.step_rule,
                "display_bound": check.display_bound,
            })
        return out


# --- the model against independent computations ------------------------------------------------

@dataclass(frozen=True)
class Batch:
    """One link count's cases for the model checks: the numeric model, the arms and the states."""
    nm: ModelUnderTest
    arm: Arm
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    generic: bool  # the model takes the arms' parameters as arguments

    def at(self, q, qd=None) -> dict[str, np.ndarray]:
        return self.nm.evaluate(q, np.zeros_like(q) if qd is None else qd,
                                self.arm if self.generic else None)

    @functools.cached_property
    def ev(self) -> dict[str, np.ndarray]:
        return self.at(self.q, self.qd)

    @functools.cached_property
    def scales(self) -> Scales:
        return Scales.of(self.arm, self.qd, self.qdd)

    @property
    def t_q(self) -> np.ndarray:
        """Time step along q̇ that moves each q_j by at most ε^(1/3) max(1, ‖q‖∞)."""
        return (FIRST_STEP * np.maximum(1.0, np.abs(self.q).max(1))
                / np.maximum(1.0, np.abs(self.qd).max(1)))

    @property
    def tau_model(self) -> np.ndarray:
        ev = self.ev
        return (_mv(ev["M"], self.qdd) + _mv(ev["C"], self.qd) + ev["g"])


def _mv(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    return np.einsum("nij,nj->ni", A, x)


def _tip_position(b: Batch):
    return compare(b.ev["p"], kinematics.tip_position(b.arm, b.q), b.scales.L)


def _jacobian_fd(b: Batch):
    return compare(b.ev["J"], gradient(lambda x: b.at(x)["p"], b.q), b.scales.L)


def _drift_fd(b: Batch):
    J_qd = lambda t: _mv(b.at(b.q + t[:, None] * b.qd)["J"], b.qd)  # noqa: E731
    return compare(b.ev["Jdot_qd"], along(J_qd, b.t_q), b.scales.acceleration)


def _newton_euler_tau(b: Batch):
    return compare(b.tau_model, newton_euler.inverse_dynamics(b.arm, b.q, b.qd, b.qdd),
                   b.scales.torque)


def _newton_euler_M(b: Batch):
    return compare(b.ev["M"], newton_euler.inertia_matrix(b.arm, b.q), b.scales.inertia)


def _newton_euler_g(b: Batch):
    return compare(b.ev["g"], newton_euler.gravity_torques(b.arm, b.q), b.scales.gravity)


def _newton_euler_Cqd(b: Batch):
    return compare(_mv(b.ev["C"], b.qd), newton_euler.velocity_torques(b.arm, b.q, b.qd),
                   b.scales.inertia * b.scales.w2)


def _kinetic_hessian(b: Batch):
    T = lambda v: energy.kinetic(b.arm, b.q, v)  # noqa: E731
    return compare(b.ev["M"], hessian(T, b.qd, QUADRATIC_STEP), b.scales.inertia)


def _potential_gradient(b: Batch):
    V = lambda x: energy.potential(b.arm, x)  # noqa: E731
    return compare(b.ev["g"], gradient(V, b.q), b.scales.gravity)


def _euler_lagrange(b: Batch):
    arm, q, qd, qdd = b.arm, b.q, b.qd, b.qdd
    v_step = np.maximum(1.0, np.abs(qd).max(1))  # exact: T is quadratic in q̇

    def momentum(x, v):  # ∂T/∂q̇ by central differences
        cols = []
        for i in range(q.shape[1]):
            e = np.zeros_like(v)
            e[:, i] = v_step
            cols.append((energy.kinetic(arm, x, v + e) - energy.kinetic(arm, x, v - e))
                        / (2 * v_step))
        return np.stack(cols, -1)
    t = FIRST_STEP / np.maximum(v_step, np.sqrt(np.abs(qdd).max(1)))
    path = lambda s: momentum(q + s[:, None] * qd + 0.5 * (s**2)[:, None] * qdd,  # noqa: E731
                              qd + s[:, None] * qdd)
    dT_dq = gradient(lambda x: energy.kinetic(arm, x, qd), q)
    dV_dq = gradient(lambda x: energy.potential(arm, x), q)
    return compare(b.tau_model, along(path, t) - dT_dq + dV_dq, b.scales.torque)


def _skew_symmetry(b: Batch):
    M_dot = along(lambda t: b.at(b.q + t[:, None] * b.qd)["M"], b.t_q)
    S = M_dot - 2 * b.ev["C"]
    return compare(S + np.swapaxes(S, 1, 2), np.zeros_like(M_dot),
                   b.scales.inertia * np.maximum(1.0, b.scales.speed))


MODEL_CHECKS: dict[str, Callable[[Batch], tuple]] = {
    "tip_position": _tip_position, "jacobian_fd": _jacobian_fd, "drift_fd": _drift_fd,
    "newton_euler_tau": _newton_euler_tau, "newton_euler_M": _newton_euler_M,
    "newton_euler_g": _newton_euler_g, "newton_euler_Cqd": _newton_euler_Cqd,
    "kinetic_hessian": _kinetic_hessian, "potential_gradient": _potential_gradient,
    "euler_lagrange": _euler_lagrange, "skew_symmetry": _skew_symmetry,
}


def model_errors(batch: Batch) -> dict[str, tuple]:
    """Per-case errors of every model check; one that cannot be computed (a matrix of the wrong
    shape) fails with an infinite error instead of stopping the others."""
    out = {}
    for name, check in MODEL_CHECKS.items():
        try:
            out[name] = check(batch)
        except (ValueError, IndexError, np.linalg.LinAlgError) as exc:
            out[name] = _unusable(len(batch.q), exc)
    return out


# --- optimality ------------------------------------------------------------------------------

def optimality_errors(cost: CostDefinition, arm: Arm, q, qd, pdd, qdd, lam,
                      rng: np.random.Generator, minimise_cases: int) -> dict[str, tuple]:
    """Per-case errors of the optimality checks, all against independent M, h, J and J̇q̇."""
    M = newton_euler.inertia_matrix(arm, q)
    h = newton_euler.inverse_dynamics(arm, q, qd, np.zeros_like(q))
    J = kinematics.jacobian(arm, q)
    s = Scales.of(arm, qd, qdd)
    out = {"constraint": compare(newton_euler.tip_acceleration(arm, q, qd, qdd), pdd,
                                 s.acceleration)}
    H, f = cost.quadratic(M, h)
    size = np.maximum(1.0, np.abs(qdd).max(1))
    grad_floor = _flat_max(H) * size + _flat_max(f)
    out["kkt_residual"] = compare(cost.gradient(qdd, M, h), np.einsum("nji,nj->ni", J, lam),
                                  grad_floor)
    cost_floor = np.abs(cost.value(qdd, M, h)) + 0.5 * _flat_max(H) * size**2
    if q.shape[1] > J.shape[1]:  # a square J leaves no feasible direction to perturb along
        drop = perturbation_decrease(cost, qdd, M, h, J, rng)
        out["null_space_perturbation"] = (drop, drop / cost_floor)
    rows = np.arange(min(minimise_cases, len(q)))
    if len(rows):
        b = pdd - newton_euler.tip_acceleration(arm, q, qd, np.zeros_like(q))
        found = np.stack([minimise(cost if cost.weight is None else
                                   CostDefinition(cost.id, cost.rule, cost.weight[k:k + 1]),
                                   M[k], h[k], J[k], b[k],
                                   rng.normal(size=q.shape[1]) * size[k]) for k in rows])
        out["scipy_minimize"] = compare(found, qdd[rows], np.ones(len(rows)))
    return out


SOLUTION_CHECKS = ("constraint", "kkt_residual", "null_space_perturbation", "scipy_minimize",
                   "solution_tau", "solution_value")


def _definition(cost, values: dict, n: int, cases: int) -> CostDefinition:
    weight = None
    if cost.weight is not None:
        W = np.array([[number(cost.weight[i, j], values) for j in range(n)] for i in range(n)])
        weight = np.broadcast_to(W, (cases, n, n))
    return CostDefinition(cost.id, cost.rule, weight)


def _vector(matrix, values: dict) -> np.ndarray:
    return np.array([number(e, values) for e in matrix], dtype=float)


def _fmt(v) -> str:
    return "(" + ", ".join(f"{x:.3g}" for x in np.atleast_1d(v)) + ")"


# --- the suite -------------------------------------------------------------------------------

def run_checks(robot: Robot, values: dict, q, qd, pdd, solutions: dict, *,
               model: Model | None = None, random_cases: int = 200, seed: int = 0,
               sampled_states: int = 16, minimise_cases: int | None = None,
               stored: bool = False, log=None) -> list[dict]:
    """Every check for the assignment and for `random_cases` random arms; one dict per check.

    robot, values: the assignment's arm and the values of its parameters (exact or float);
    q, qd, pdd: its state and task; solutions: cost id -> solutions.Solution (exact, may hold
    parameters); model: the symbolic model to check (default derive(robot)).
    The model checks of scope "assignment" run at the assignment's state and at
    `sampled_states` further seeded states of the same arm (q̇ ≠ 0, so that C and J̇q̇ are
    exercised even when the assignment is at rest). `minimise_cases` bounds how many random
    cases per cost the SLSQP check runs (one scipy call each, ~0.5 ms; None: all).
    The random arms are drawn from the seed alone, independently of the assignment's samples,
    and solved by symbolic.solutions, as the assignment is;
    `stored`: keep their results in the store and read them back (checks.stored), since
    every assignment's build computes the same ones. `log(line)`, if given, gets a line per
    group of checks. A spatial arm (spec.chain) has checks of its own (checks.chain_suite).
    """
    from ..spec.chain import Chain
    if isinstance(robot, Chain):
        from ..symbolic import chain
        from .chain_suite import run_chain_checks
        return run_chain_checks(robot, values, q, qd, pdd, solutions,
                                model=chain.derive(robot) if model is None else model,
                                random_cases=random_cases, sampled_states=sampled_states,
                                seed=seed, stored=stored, log=log)
    own, random_seed = np.random.SeedSequence(seed).spawn(2)
    collector = Collector()
    model = derive(robot) if model is None else model
    began = time.perf_counter()
    _assignment_checks(collector, robot, values, model, model.dof, q, qd, pdd, solutions,
                       np.random.default_rng(own), sampled_states)
    if log is not None:
        log(f"  checks  {time.perf_counter() - began:6.2f} s  the assignment's state and "
            f"{sampled_states} sampled states of its arm")
    if not random_cases:
        return collector.results()
    began = time.perf_counter()

    def compute() -> list[dict]:
        random_collector = Collector()
        _random_checks(random_collector, np.random.default_rng(random_seed), random_cases,
                       minimise_cases)
        return random_collector.results()
    if not stored:
        random = compute()
        if log is not None:
            log(f"  checks  {time.perf_counter() - began:6.2f} s  {random_cases} random arms")
        return collector.results() + random
    random = store.cached(
        _stored.KIND, _stored.material(random_cases=random_cases, seed=seed,
                                       minimise_cases=minimise_cases),
        code=_stored.CODE, compute=compute, dump=_stored.dumps,
        load=functools.partial(_stored.loads, names=set(CHECKS), checks=CHECKS))
    if log is not None:
        log(f"  checks  {time.perf_counter() - began:6.2f} s  {random_cases} random arms")
    return collector.results() + random


def _assignment_checks(collector, robot, values, model, n, q, qd, pdd, solutions, rng,
                       sampled_states):
    nm = ModelUnderTest(model, values=values)
    cases = 1 + sampled_states
    arm = arm_from_robot(robot, values, cases)
    q0 = np.array([number(x, values) for x in q])
    qd0 = np.array([number(x, values) for x in qd])
    pdd0 = np.array([number(x, values) for x in pdd])
    Q = np.vstack([q0, rng.uniform(-np.pi, np.pi, (sampled_states, n))])
    QD = np.vstack([qd0, rng.uniform(-2, 2, (sampled_states, n))])
    QDD = rng.uniform(-3, 3, (cases, n))

    def label(k):
        where = "the assignment's state" if k == 0 else f"the assignment's arm at sampled state {k}"
        return f"{where}: q={_fmt(Q[k])}, q̇={_fmt(QD[k])}, q̈={_fmt(QDD[k])}"
    for name, errors in model_errors(Batch(nm, arm, Q, QD, QDD, generic=False)).items():
        collector.add(name, "assignment", errors, label)

    one = arm.take(slice(0, 1))
    qs, qds, pdds = q0[None], qd0[None], pdd0[None]
    for cid, sol in solutions.items():
        tag = lambda k, cid=cid: f"cost '{cid}' at the assignment's state"  # noqa: E731
        try:
            cost = _definition(sol.cost, values, n, 1)
            qdd = _vector(sol.qdd, values)[None]
            lam = _vector(sol.lam, values)[None]
            measured = optimality_errors(cost, one, qs, qds, pdds, qdd, lam, rng, 1)
            measured |= solution_errors(cost, one, qs, qds, qdd, _vector(sol.tau, values)[None],
                                        np.array([number(sol.value, values)]))
        except (ValueError, IndexError, np.linalg.LinAlgError) as exc:  # e.g. q̈ of the wrong size
            measured = {name: _unusable(1, exc) for name in SOLUTION_CHECKS}
        for name, errors in measured.items():
            collector.add(name, "assignment", errors, tag)


def solution_errors(cost: CostDefinition, arm: Arm, q, qd, qdd, tau, value) -> dict[str, tuple]:
    """The solution's own τ and cost value against Newton–Euler and the cost's definition."""
    M = newton_euler.inertia_matrix(arm, q)
    h = newton_euler.inverse_dynamics(arm, q, qd, np.zeros_like(q))
    H, _ = cost.quadratic(M, h)
    mine = cost.value(qdd, M, h)
    floor = np.abs(mine) + 0.5 * _flat_max(H) * np.maximum(1.0, np.abs(qdd).max(1)) ** 2
    return {"solution_tau": compare(tau, newton_euler.inverse_dynamics(arm, q, qd, qdd),
                                    Scales.of(arm, qd, qdd).torque),
            "solution_value": compare(value, mine, floor)}


RANDOM_COSTS = tuple(Cost(rule, "torque" if rule == "torque" else "acceleration", rule)
                     for rule in BUILTIN)
# what an exact solve can raise when the solver is broken (a singular or mis-shaped system)
SOLVER_ERRORS = (ArithmeticError, LookupError, ValueError, TypeError, DMError, solver.TooLarge)


def solve_random_arm(ev: dict[str, np.ndarray], k: int, q, qd, pdd) -> list[solver.Solution]:
    """The product's exact solver, solutions.solve_many, for random arm k and RANDOM_COSTS.

    Its State holds the symbolic model evaluated at the arm in double precision (`ev`), each
    double converted to the rational it is exactly, so the solve is exact over the rationals
    (a few ms per arm); only rounding the results back to doubles costs precision.
    """
    C, g, qd_k = _exact(ev["C"][k]), _exact(ev["g"][k]), _exact(qd[k])
    state = State(q=_exact(q[k]), qd=qd_k, p=_exact(ev["p"][k]), J=_exact(ev["J"][k]),
                  Jdot_qd=_exact(ev["Jdot_qd"][k]), M=_exact(ev["M"][k]), C=C, g=g,
                  h=C * qd_k + g)
    return solver.solve_many(RANDOM_COSTS, state, solver.task_rhs(state, _exact(pdd[k])))


def _exact(a: np.ndarray) -> sp.Matrix:
    """An array of doubles as a sympy Matrix of the same rationals (a vector as a column)."""
    a = np.asarray(a, float)
    rows = a.reshape(a.shape[0], -1)
    return sp.Matrix(*rows.shape, [sp.Rational(x) for x in rows.ravel().tolist()])


def _floats(x) -> np.ndarray:
    """A solution's exact column (or number) as doubles."""
    return np.array([float(e) for e in (x if isinstance(x, sp.MatrixBase) else [x])])


def _random_checks(collector, rng, random_cases, minimise_cases):
    links = rng.integers(RANDOM_LINKS[0], RANDOM_LINKS[1] + 1, random_cases)
    preload_generic(links.tolist())
    index = np.arange(random_cases)
    per_count = {n: index[links == n] for n in sorted(set(links.tolist()))}
    share = (random_cases if minimise_cases is None  # SLSQP cases per cost and link count
             else -(-minimise_cases // max(1, len(per_count))))
    for n, ids in per_count.items():
        N = len(ids)
        arm = random_arms(rng, n, N)
        q = regular_poses(rng, arm)
        qd = rng.uniform(-2, 2, (N, n))
        qdd = rng.uniform(-3, 3, (N, n))
        pdd = rng.uniform(-3, 3, (N, 2))

        def label(k, ids=ids, arm=arm, q=q, qd=qd, qdd=qdd, n=n):
            return (f"random arm {ids[k]} ({n} links: {arm.describe(k)}) at q={_fmt(q[k])}, "
                    f"q̇={_fmt(qd[k])}, q̈={_fmt(qdd[k])}")
        nm = generic_model(n)
        for name, errors in model_errors(Batch(nm, arm, q, qd, qdd, generic=True)).items():
            collector.add(name, "random", errors, label)

        # the four built-in costs, solved by symbolic.solutions (as the assignment's are) at
        # each arm's state, judged by the optimality checks against Newton–Euler and geometry
        ev = nm.evaluate(q, qd, arm)
        try:
            solved = [solve_random_arm(ev, k, q, qd, pdd) for k in range(N)]
        except SOLVER_ERRORS as exc:  # a broken solver fails its checks, it does not crash
            solved = exc
        for c, rule in enumerate(BUILTIN):
            cost = CostDefinition(rule, rule)

            def tag(k, label=label, rule=rule, pdd=pdd):
                return f"cost '{rule}', p̈={_fmt(pdd[k])}, " + label(k)
            if isinstance(solved, Exception):
                measured = {name: _unusable(N, solved) for name in SOLUTION_CHECKS}
            else:
                x, lam, tau, value = (np.array([_floats(getattr(s[c], part)) for s in solved])
                                      for part in ("qdd", "lam", "tau", "value"))
                measured = optimality_errors(cost, arm, q, qd, pdd, x, lam, rng, share)
                measured |= solution_errors(cost, arm, q, qd, x, tau, value[:, 0])
            for name, errors in measured.items():
                collector.add(name, "random", errors, tag)

