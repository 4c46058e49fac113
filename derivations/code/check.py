"""Checking generated code: at the assignment's state against results.json, and at random states
against the numeric checks' independent model (Newton–Euler, geometric kinematics, a KKT solve of
the costs written from their definitions).

The same measurements serve the Python module (evaluated here, in process) and the MATLAB files
(evaluated by GNU Octave, `evaluate_octave`): each gives a dict of arrays with the batch first,
keyed M, C, g, J, Jdot_qd, p, Cqd (C q̇) and <cost>.qdd, <cost>.tau, <cost>.lambda. The
tolerances are in names.py (TOLERANCE, CONDITIONING), which the report's appendix quotes.
"""
from __future__ import annotations

import importlib.util
import re
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np
import sympy as sp

from .. import processes
from ..spec.assignment import Assignment
from ..spec.chain import Chain
from ..symbolic.model import Model
from .matlab import literal
from .names import CONDITIONING, RANDOM_STATES, TOLERANCE

FLOOR = 1e-12      # SI units: below this a quantity counts as zero (C q̇ at rest)
SEED = 20261216
MODEL_KEYS = ("M", "C", "g", "J", "Jdot_qd", "p")
MAX_JACOBIAN_CONDITION = 100  # κ(J) of a spatial arm's random poses
OCTAVE = ("octave-cli", "octave")  # Debian's package `octave` installs both
OCTAVE_PACKAGE = "octave"


@dataclass(frozen=True)
class States:
    """A batch of states and parameter values: q, qd (N, n), pdd (N, rows of the task),
    params[k] by name."""
    q: np.ndarray
    qd: np.ndarray
    pdd: np.ndarray
    params: tuple[dict[str, float], ...]

    @property
    def cases(self) -> int:
        return self.q.shape[0]


def _float(e, values) -> float:
    return float(sp.sympify(e).xreplace(values))


def assignment_state(a: Assignment) -> States | None:
    """The assignment's own state and parameter values; None if a parameter has no value."""
    if any(p.value is None for p in a.parameters.values()):
        return None
    values = a.values
    return States(np.array([[_float(x, values) for x in a.q]]),
                  np.array([[_float(x, values) for x in a.qd]]),
                  np.array([[_float(x, values) for x in a.pdd]]),
                  ({name: _float(p.value, {}) for name, p in a.parameters.items()},))


def random_states(a: Assignment, cases: int = RANDOM_STATES, seed: int = SEED) -> States:
    """Random parameter values (each value times a factor in [1/2, 2], a parameter without a value
    drawn from [1/2, 2]), regular poses of the arm they make, random q̇ and p̈ (as many rows as
    the task has: 2 for a planar arm, 3 for a spatial one)."""
    rng = np.random.default_rng(seed)
    params = []
    for _ in range(cases):
        params.append({name: (_float(p.value, {}) if p.value is not None else 1.0)
                       * float(rng.uniform(0.5, 2.0)) for name, p in a.parameters.items()})
    if isinstance(a.robot, Chain):
        q = _regular_chain_poses(rng, a, _chains(a, params), params)
    else:
        from ..checks.arms import regular_poses
        q = regular_poses(rng, _arms(a, params))
    n = a.robot.dof
    return States(q, rng.normal(size=(cases, n)), rng.normal(size=(cases, len(a.pdd))),
                  tuple(params))


def _values(a: Assignment, params: dict[str, float]) -> dict:
    return {p.symbol: params[name] for name, p in a.parameters.items()}


def _arms(a: Assignment, params):
    """The arms of the parameter values `params` (one dict per case), evaluated together."""
    from ..checks.arms import Arm
    symbols = [p.symbol for p in a.parameters.values()]
    links = a.robot.links
    exprs = [[getattr(link, f) for link in links] for f in ("length", "mass", "com", "inertia")]
    f = sp.lambdify(symbols, [*exprs, list(a.robot.gravity)], modules="numpy")
    columns = [np.array([p[name] for p in params], dtype=float) for name in a.parameters]
    N = len(params)
    rows = [np.stack([np.broadcast_to(np.asarray(x, dtype=float), (N,)) for x in group], 1)
            for group in f(*columns)]
    return Arm(*rows)


def _chains(a: Assignment, params) -> list:
    """The spatial arm's table at each case's parameter values, in floating point."""
    from ..checks.chain_newton_euler import NumericChain
    return [NumericChain.of(a.robot, {p.symbol: sp.Float(values[name], 17)
                                      for name, p in a.parameters.items()})
            for values in params]


def _regular_chain_poses(rng: np.random.Generator, a: Assignment, chains, params
                         ) -> np.ndarray:
    """Joint variables (N, n) where the tool point's Jacobian is well conditioned,
    κ(J) ≤ MAX_JACOBIAN_CONDITION (the Newton–Euler side's geometric J): a revolute joint's
    angle in (−π, π), a prismatic joint's extension within ±1/2 of the assignment's. Poses
    past the bound are redrawn: there the KKT system is ill-conditioned and the comparison
    would measure the conditioning, not the code."""
    from ..checks.chain_newton_euler import geometric_jacobian
    revolute = chains[0].revolute
    N, n = len(chains), len(revolute)
    own = np.array([[_float(x, _values(a, p)) for x in a.q] for p in params])

    def draw(rows: int, at: np.ndarray) -> np.ndarray:
        return np.where(revolute, rng.uniform(-np.pi, np.pi, (rows, n)),
                        at + rng.uniform(-0.5, 0.5, (rows, n)))
    q = draw(N, own)
    for _ in range(100):
        bad = np.array([np.linalg.cond(geometric_jacobian(c, x)) > MAX_JACOBIAN_CONDITION
                        for c, x in zip(chains, q)])
        if not bad.any():
            return q
        q[bad] = draw(int(bad.sum()), own[bad])
    raise RuntimeError("could not draw regular poses of the arm")  # pragma: no cover


# --- what the code computes -------------------------------------------------------------------

def load_module(path: Path) -> ModuleType:
    """Import the generated module from its file, under a private name (not kept in
    sys.modules, so that two assignments' modules never meet)."""
    name = f"_generated_{abs(hash(str(path)))}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # while it executes: dataclasses and typing look it up
    try:
        spec.loader.exec_module(module)
    finally:
        del sys.modules[name]
    return module


class Evaluated(dict):
    """Arrays by quantity, and `errors`: the quantities whose code raised, with the error."""

    def __init__(self, values: dict, errors: dict[str, str]):
        super().__init__(values)
        self.errors = errors


def evaluate_python(module: ModuleType, states: States, cost_ids) -> Evaluated:
    """Every model function and solver of the generated module at every state."""
    m = module
    calls = {"M": lambda q, qd, pdd, P: m.M(q, P), "C": lambda q, qd, pdd, P: m.C(q, qd, P),
             "g": lambda q, qd, pdd, P: m.g(q, P), "J": lambda q, qd, pdd, P: m.J(q, P),
             "Jdot_qd": lambda q, qd, pdd, P: m.Jdot_qd(q, qd, P),
             "p": lambda q, qd, pdd, P: m.p(q, P),
             "Cqd": lambda q, qd, pdd, P: m.C(q, qd, P) @ qd}
    for cid in cost_ids:
        calls[cid] = lambda q, qd, pdd, P, cid=cid: m.SOLVERS[cid](q, qd, pdd, P)
    out: dict[str, list] = {}
    errors: dict[str, str] = {}
    for key, call in calls.items():
        try:
            values = [call(states.q[k], states.qd[k], states.pdd[k], states.params[k])
                      for k in range(states.cases)]
        except Exception as exc:  # noqa: BLE001 - reported as this quantity's problem
            for name in ([f"{key}.{x}" for x in ("qdd", "tau", "lambda")] if key in cost_ids
                         else [key]):
                errors[name] = f"{type(exc).__name__}: {exc}"
            continue
        if key in cost_ids:
            for i, x in enumerate(("qdd", "tau", "lambda")):
                out[f"{key}.{x}"] = np.stack([np.asarray(v[i], dtype=float) for v in values])
        else:
            out[key] = np.stack([np.asarray(v, dtype=float) for v in values])
    return Evaluated(out, errors)


# --- what it must compute ---------------------------------------------------------------------

def expected(results: dict) -> dict[str, np.ndarray]:
    """The results.json values at the assignment's state (one case), exact values as floats."""
    at = results["model"]["at_state"]
    out = {}
    for key in MODEL_KEYS:
        entries = at[key]["entries"]
        value = np.array([[e["value"] for e in row] for row in entries], dtype=float)
        out[key] = (value[:, 0] if key in ("g", "Jdot_qd", "p") else value)[None]
    qd = np.array([e["value"] for e in results["state"]["qd"]], dtype=float)
    out["Cqd"] = out["C"] @ qd
    for cid, s in results["solutions"].items():
        for key in ("qdd", "tau", "lambda"):
            out[f"{cid}.{key}"] = np.array([[e["value"] for e in s[key]]], dtype=float)
    return out


def reference(a: Assignment, states: States, model: Model | None = None
              ) -> dict[str, np.ndarray]:
    """Independent numbers at `states`: Newton–Euler M, g, C q̇ and τ, geometric p, J and J̇q̇
    (the acceleration of the tip, or of a spatial arm's tool point, at q̈ = 0), and each cost's
    q̈ and λ from its definition (numeric KKT).
    C itself, which Newton–Euler does not give, comes from the model's own entries (without
    common subexpressions) when `model` is given: lambdified, or a spatial arm's read term by
    term (checks.chain_suite.Polynomials; a seven-joint arm's C is past what Python's compiler
    can nest)."""
    from ..checks.optimality import CostDefinition
    out, inverse_dynamics = _independent(a, states)
    h = out["Cqd"] + out["g"]
    b = states.pdd - out["Jdot_qd"]
    for c in a.costs:
        qdd, lam = _solve_kkt(CostDefinition(c.id, c.rule, _weights(a, c, states)), out["M"],
                              h, out["J"], b)
        out |= {f"{c.id}.qdd": qdd, f"{c.id}.lambda": lam,
                f"{c.id}.tau": inverse_dynamics(qdd)}
    if model is not None:
        out["C"] = (_polynomial_C if isinstance(a.robot, Chain) else _lambdified_C)(
            a, model, states)
    return out


def _independent(a: Assignment, states: States):
    """M, g, C q̇, J, J̇q̇ and p at `states` from the checks' own model, and τ(q̈) at them:
    the planar Newton–Euler and kinematics of a chain of links (batched), or the spatial
    Newton–Euler of a table's transforms (checks.chain_newton_euler, one case at a time)."""
    q, qd = states.q, states.qd
    zero = np.zeros_like(q)
    if isinstance(a.robot, Chain):
        from ..checks import chain_newton_euler as ne
        chains = _chains(a, states.params)

        def each(function, *arrays):
            return np.stack([function(c, *(x[k] for x in arrays)) for k, c in enumerate(chains)])
        return ({"M": each(ne.inertia_matrix, q), "g": each(ne.gravity_torques, q),
                 "Cqd": each(ne.velocity_torques, q, qd), "J": each(ne.geometric_jacobian, q),
                 "Jdot_qd": each(ne.tool_acceleration, q, qd, zero),
                 "p": each(ne.tool_position, q)},
                lambda qdd: each(ne.inverse_dynamics, q, qd, qdd))
    from ..checks import kinematics, newton_euler
    arm = _arms(a, states.params)
    return ({"M": newton_euler.inertia_matrix(arm, q), "g": newton_euler.gravity_torques(arm, q),
             "Cqd": newton_euler.velocity_torques(arm, q, qd), "J": kinematics.jacobian(arm, q),
             "Jdot_qd": newton_euler.tip_acceleration(arm, q, qd, zero),
             "p": kinematics.tip_position(arm, q)},
            lambda qdd: newton_euler.inverse_dynamics(arm, q, qd, qdd))


def _solve_kkt(cost, M: np.ndarray, h: np.ndarray, J: np.ndarray, b: np.ndarray):
    """q̈ and λ of the cost written from its definition (H, f read off its gradient), from
    [[H, −Jᵀ], [J, 0]] [q̈; λ] = [−f; b], batched."""
    H, f = cost.quadratic(M, h)
    N, m, n = J.shape
    K = np.zeros((N, n + m, n + m))
    K[:, :n, :n], K[:, :n, n:], K[:, n:, :n] = H, -np.swapaxes(J, 1, 2), J
    z = np.linalg.solve(K, np.concatenate([-f, b], 1)[..., None])[..., 0]
    return z[:, :n], z[:, n:]


def _lambdified_C(a: Assignment, model: Model, states: States) -> np.ndarray:
    symbols = [p.symbol for p in a.parameters.values()]
    f = sp.lambdify([*model.q, *model.qd, *symbols], model.C, modules="numpy")
    return np.stack([np.array(f(*states.q[k], *states.qd[k],
                                *(states.params[k][name] for name in a.parameters)),
                              dtype=float) for k in range(states.cases)])


def _polynomial_C(a: Assignment, model: Model, states: States) -> np.ndarray:
    """A spatial arm's C at `states`, its entries' terms at the parameter values each case
    gives those it reads (exactly: the binary fractions of the floats), one reading per set of
    values."""
    from ..checks.chain_suite import Polynomials
    free = model.C.free_symbols
    reads = [name for name, p in a.parameters.items() if p.symbol in free]
    cases: dict[tuple, list[int]] = {}
    for k, params in enumerate(states.params):
        cases.setdefault(tuple(params[name] for name in reads), []).append(k)
    revolute = [j.revolute for j in a.robot.joints]
    out = np.empty((states.cases, *model.C.shape))
    for values, ks in cases.items():
        exact = {a.parameters[name].symbol: sp.Rational(v) for name, v in zip(reads, values)}
        C = Polynomials(model, exact, revolute, names=("C",))
        out[ks] = C(states.q[ks], states.qd[ks], ["C"])["C"]
    return out


def tolerances(want: dict[str, np.ndarray], a: Assignment, states: States
               ) -> dict[str, np.ndarray]:
    """Per quantity of `want` and per case, the tolerance: TOLERANCE, and for each cost's q̈, τ
    and λ at least CONDITIONING ε κ(K), K the cost's KKT matrix at `want`'s M, h and J."""
    from ..checks.optimality import CostDefinition
    N = states.cases
    out = {key: np.full(N, TOLERANCE) for key in want}
    M, J = want["M"], want["J"]
    h = want["Cqd"] + want["g"]
    n, m = M.shape[-1], J.shape[1]
    for c in a.costs:
        H, _ = CostDefinition(c.id, c.rule, _weights(a, c, states)).quadratic(M, h)
        K = np.zeros((N, n + m, n + m))
        K[:, :n, :n], K[:, :n, n:], K[:, n:, :n] = H, -np.swapaxes(J, 1, 2), J
        bound = CONDITIONING * np.finfo(float).eps * np.linalg.cond(K)
        for key in ("qdd", "tau", "lambda"):
            out[f"{c.id}.{key}"] = np.maximum(TOLERANCE, bound)
    return out


def _weights(a: Assignment, c, states: States) -> np.ndarray | None:
    if c.weight is None:
        return None
    return np.stack([np.array(c.weight.xreplace(_values(a, p)).evalf(), dtype=float)
                     for p in states.params])


def compare(got: dict[str, np.ndarray], want: dict[str, np.ndarray],
            allowed: dict[str, np.ndarray] | None = None) -> list[str]:
    """One line per quantity of `want` that `got` misses or gets wrong (relative error past its
    tolerance, `allowed` per case or TOLERANCE), with its worst case."""
    problems = []
    errors = getattr(got, "errors", {})
    for key, b in want.items():
        a = got.get(key)
        if key in errors:
            problems.append(f"{key}: raised {errors[key]}")
            continue
        if a is None:
            problems.append(f"{key}: not computed")
            continue
        if a.shape != b.shape:
            problems.append(f"{key}: shape {a.shape[1:]} where {b.shape[1:]} was expected")
            continue
        tolerance = allowed[key] if allowed and key in allowed else np.full(len(b), TOLERANCE)
        excess = relative_errors(a, b) / tolerance
        k = int(np.argmax(excess))
        if not excess[k] <= 1:
            problems.append(f"{key}: relative error {excess[k] * tolerance[k]:.3g} > "
                            f"{tolerance[k]:.3g} at case {k}: "
                            f"{np.array2string(a[k], precision=6)} where "
                            f"{np.array2string(b[k], precision=6)} was expected")
    return problems


def relative_errors(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """max |a − b| / max(‖b‖∞, FLOOR) per case (inf where a is not finite)."""
    N = b.shape[0]
    diff = np.abs(a - b).reshape(N, -1).max(1)
    scale = np.maximum(np.abs(b).reshape(N, -1).max(1), FLOOR)
    return np.where(np.isfinite(diff), diff / scale, np.inf)


def scaled_max(a: np.ndarray, b: np.ndarray) -> float:
    return float(relative_errors(a, b).max())


# --- the tables ---------------------------------------------------------------------------------

_TABLES = (("qdd", "Joint accelerations"), ("tau", "Joint torques"), ("lambda", "Lagrange"))


def parse_tables(text: str, rows: dict[str, str]) -> dict[str, np.ndarray]:
    """The numbers of the tables a tables script prints: <cost>.qdd, .tau (each entry, then the
    norm: <cost>.qdd_norm) and .lambda, one case. `rows` maps a cost id to its row label."""
    out: dict[str, np.ndarray] = {}
    sections = re.split(r"\n(?=\S[^\n]* per cost)", text)
    for key, title in _TABLES:
        section = next((s for s in sections if s.startswith(title)), None)
        if section is None:
            continue
        lines = section.splitlines()
        for cid, label in rows.items():
            line = next((x for x in lines if x.startswith(label + " ")), None)
            if line is None:
                continue
            numbers = np.array([float(x) for x in line[len(label):].split()])
            if key == "lambda":
                out[f"{cid}.lambda"] = numbers[None]
            else:
                out[f"{cid}.{key}"] = numbers[None, :-1]
                out[f"{cid}.{key}_norm"] = numbers[None, -1:]
    return out


def expected_tables(results: dict) -> dict[str, np.ndarray]:
    want = {k: v for k, v in expected(results).items() if "." in k}
    for cid, s in results["solutions"].items():
        want[f"{cid}.qdd_norm"] = np.array([[s["norms"]["qdd"]]])
        want[f"{cid}.tau_norm"] = np.array([[s["norms"]["tau"]]])
    return want


# --- GNU Octave ---------------------------------------------------------------------------------

def octave() -> str | None:
    """The Octave executable, or None when the Debian package `octave` is not installed."""
    return next((path for name in OCTAVE if (path := shutil.which(name))), None)


def run_octave(folder: Path, script: str, *, cpu_seconds: float = 300) -> str:
    """Run `script` (statements) with `folder` on Octave's path, within `cpu_seconds` of CPU
    time (processes.run); its standard output. RuntimeError with Octave's message if it fails
    or runs out of time."""
    exe = octave()
    if exe is None:
        raise FileNotFoundError(f"GNU Octave is not installed (Debian package {OCTAVE_PACKAGE})")
    with tempfile.TemporaryDirectory(prefix="octave-") as tmp:
        driver = Path(tmp) / "driver.m"
        # the folder as a literal: a quote in its path must not end the string
        driver.write_text(f"addpath({literal(str(Path(folder).resolve()))});\n{script}\n",
                          encoding="utf-8")
        try:
            done = processes.run([exe, "--quiet", "--no-history", "--norc",
                                  "--no-window-system", str(driver)], text=True,
                                  cpu_seconds=cpu_seconds, cwd=tmp)
        except processes.OutOfTime as exc:
            raise RuntimeError(f"octave did not finish: {exc}") from None
    if done.returncode != 0:
        raise RuntimeError(f"octave failed (exit {done.returncode}): {done.stderr.strip()}")
    return done.stdout


def _matlab_vector(x: np.ndarray) -> str:
    return "[" + "; ".join(repr(float(v)) for v in x) + "]"


def evaluate_octave(folder: Path, stem: str, solvers: dict[str, str], states: States
                    ) -> dict[str, np.ndarray]:
    """Every MATLAB function in `folder` at every state, evaluated by Octave; `solvers` maps a
    cost id to its function's name. Numbers travel as %.17g text, exactly."""
    lines = []
    calls = [("M", f"{stem}_M(q, P)"), ("C", f"{stem}_C(q, qd, P)"), ("g", f"{stem}_g(q, P)"),
             ("J", f"{stem}_J(q, P)"), ("Jdot_qd", f"{stem}_Jdot_qd(q, qd, P)"),
             ("p", f"{stem}_p(q, P)")]
    for k in range(states.cases):
        fields = ", ".join(f"'{name}', {value!r}" for name, value in states.params[k].items())
        lines += [f"q = {_matlab_vector(states.q[k])};", f"qd = {_matlab_vector(states.qd[k])};",
                  f"pdd = {_matlab_vector(states.pdd[k])};", f"P = struct({fields});"]
        for key, call in calls:
            lines.append(f"show('{key}', {call});")
        for cid, function in solvers.items():
            lines += [f"[a, b, c] = {function}(q, qd, pdd, P);",
                      f"show('{cid}.qdd', a); show('{cid}.tau', b); show('{cid}.lambda', c);"]
    script = ("1;\nfunction show(key, x)\n  x = x.';\n"  # rows of the matrix, one after another
              "  fprintf('%s %d %d', key, size(x, 2), size(x, 1)); fprintf(' %.17g', x(:));\n"
              "  fprintf('\\n');\nend\n" + "\n".join(lines))
    out: dict[str, list] = {}
    for line in run_octave(folder, script).splitlines():
        key, rows, cols, *numbers = line.split()
        value = np.array([float(x) for x in numbers]).reshape(int(rows), int(cols))
        out.setdefault(key, []).append(value[:, 0] if key in ("g", "Jdot_qd", "p")
                                       or "." in key else value)
    got = {key: np.stack(v) for key, v in out.items()}
    got["Cqd"] = np.einsum("kij,kj->ki", got["C"], states.qd)
    return got


# --- the build's check ------------------------------------------------------------------------

def check_python(path: Path, a: Assignment, model: Model, results: dict | None = None,
                 cases: int = RANDOM_STATES) -> list[str]:
    """Problems of the generated module at `path`: at the assignment's state against
    results.json (when given, and every parameter has a value), and at `cases` random states
    against the independent model."""
    ids = [c.id for c in a.costs]
    runs = []
    state = assignment_state(a)
    if state is not None and results is not None:
        runs.append(("at the assignment's state, ", state, expected(results)))
    states = random_states(a, cases)
    runs.append(("at random state ", states, reference(a, states, model)))
    try:
        module = load_module(path)
        problems = []
        for where, at, want in runs:
            problems += [where + p for p in compare(evaluate_python(module, at, ids), want,
                                                     tolerances(want, a, at))]
    except Exception as exc:  # noqa: BLE001 - generated code that does not even run
        return [f"{Path(path).name} does not run: {type(exc).__name__}: {exc}"]
    return problems
