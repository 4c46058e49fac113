"""Spatial arms from a Denavit–Hartenberg table: the symbolic model (symbolic.chain, by the
links' Jacobians and energies) against the numeric Newton–Euler written on its own
(checks.chain_newton_euler, homogeneous transforms), on random arms of revolute and prismatic
joints in both conventions; and a planar arm written as a table against the planar model."""
import dataclasses
import json
import random
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from derivations.checks import chain_newton_euler as ne
from derivations.checks.chain_suite import run_chain_checks
from derivations.results.schema import validate
from derivations.errors import InputError
from derivations.spec.assignment import Link, Robot, load
from derivations.spec.chain import Chain, Joint, rod
from derivations.symbolic import chain, model as planar
from derivations.symbolic.derivation import derivation
from derivations.symbolic.solutions import condition_number
from tests.conftest import HANG, ROOT, without_motion

ANGLES = [0, sp.pi / 2, -sp.pi / 2, sp.pi / 3, sp.pi / 7]
RIGHT_ANGLES = [0, sp.pi / 2, -sp.pi / 2, sp.pi]  # the textbooks' tables


def _random_chain(rng: random.Random, n: int, convention: str, angles=ANGLES,
                  full: bool = True) -> Chain:
    """n joints of random types, lengths and offsets, masses and full (positive definite)
    inertia matrices, or principal ones (`full=False`: a 6R arm of full inertias has a C of
    10⁵ operations), every number exact."""
    def r():
        return sp.Rational(rng.randint(-8, 8), 8)
    joints = []
    for _ in range(n):
        A = sp.Matrix(3, 3, lambda i, j: r())
        inertia = A * A.T / 4 + sp.eye(3) / 10
        joints.append(Joint(type=rng.choice(["revolute", "prismatic"]), a=r(),
                            alpha=rng.choice(angles), d=r(), theta=rng.choice(angles),
                            mass=sp.Rational(rng.randint(1, 8), 4), com=(r(), r(), r()),
                            inertia=inertia if full else sp.diag(*inertia.diagonal())))
    return Chain(convention, tuple(joints), gravity=(r(), r(), -sp.Rational(981, 100)),
                 tool=(r(), r(), r()))


def _agrees_with_newton_euler(arm: Chain, rng: random.Random, states: int) -> None:
    """M, C q̇, g, p and p̈ = J q̈ + J̇ q̇ of the exact model, evaluated at random states,
    against the numeric recursion, to round-off."""
    m = chain.derive(arm)
    numeric = ne.NumericChain.of(arm)
    n = arm.dof
    f = sp.lambdify([m.q, m.qd], [m.M, m.C, m.g, m.p, m.J, m.Jdot_qd], "numpy")
    for _ in range(states):
        q, qd, qdd = (np.array([rng.uniform(-2, 2) for _ in range(n)]) for _ in range(3))
        M, C, g, p, J, Jdot_qd = (np.array(x, dtype=float) for x in f(q, qd))
        assert np.allclose(M, ne.inertia_matrix(numeric, q), atol=1e-12)
        assert np.allclose(M, M.T, atol=1e-12)
        assert np.allclose(C @ qd, ne.velocity_torques(numeric, q, qd), atol=1e-12)
        assert np.allclose(g.ravel(), ne.gravity_torques(numeric, q), atol=1e-12)
        tau = M @ qdd + C @ qd + g.ravel()
        assert np.allclose(tau, ne.inverse_dynamics(numeric, q, qd, qdd), atol=1e-12)
        assert np.allclose(p.ravel(), ne.tool_position(numeric, q), atol=1e-12)
        assert np.allclose(J @ qdd + Jdot_qd.ravel(), ne.tool_acceleration(numeric, q, qd, qdd),
                           atol=1e-12)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(6))
def test_the_model_of_a_table_is_the_newton_euler_dynamics(seed, convention):
    """Random arms of 2 to 4 joints whose angles need √3 and cos π/7, at three states each."""
    rng = random.Random(seed)
    _agrees_with_newton_euler(_random_chain(rng, 2 + seed % 3, convention), rng, 3)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("n", range(2, 8))
def test_the_model_of_a_table_of_up_to_seven_joints_is_the_newton_euler_dynamics(n, convention):
    """Random arms of n joints at right angles (as the textbooks' tables are), each type of
    joint anywhere, at two states each: two of up to five joints, one of six or seven with
    principal inertias."""
    rng = random.Random(f"{convention}{n}")
    for _ in range(2 if n <= 5 else 1):
        _agrees_with_newton_euler(_random_chain(rng, n, convention, RIGHT_ANGLES, full=n <= 5),
                                  rng, 2)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(4))
def test_a_task_of_the_last_frames_angular_velocity_is_newton_eulers(seed, convention):
    """Random arms of 3 to 6 joints whose task is a random set of rows of the tool point and
    of the last frame's angular velocity: J q̈ + J̇q̇ of the exact model is the recursion's
    tool acceleration and angular acceleration of the last link in those rows, J its joints'
    axes (z_j × (p − P_j) and z_j), at three states."""
    rng = random.Random(f"rows {seed} {convention}")
    n = 3 + seed
    arm = _random_chain(rng, n, convention, RIGHT_ANGLES, full=n <= 5)
    rows = tuple(sorted(rng.sample(range(6), rng.randint(1, min(n, 6)))))
    if min(rows) >= 3:
        rows = (0, *rows[1:])
    arm = dataclasses.replace(arm, rows=rows)
    _agrees_with_newton_euler(arm, rng, 3)
    m = chain.derive(arm)
    assert m.J.rows == len(rows) and m.p.rows == sum(r < 3 for r in rows)
    numeric = ne.NumericChain.of(arm)
    f = sp.lambdify([m.q], m.J, "numpy")
    for _ in range(3):
        q = np.array([rng.uniform(-2, 2) for _ in range(n)])
        assert np.allclose(np.array(f(q), dtype=float), ne.geometric_jacobian(numeric, q),
                           atol=1e-12)


RANDOM_ARMS = 200


def test_the_model_is_the_newton_euler_dynamics_on_two_hundred_random_arms():
    """200 random tables: 2 to 7 joints (each count 33 or 34 times), each joint revolute or
    prismatic at random, the standard and the modified convention in turn, angles at right
    angles, full inertias up to five joints and principal ones past. Each at two random
    states: M, C q̇, g, τ, p and J q̈ + J̇q̇ of the exact model (evaluated term by term, as
    checks.chain_suite does) against the numeric recursion."""
    from derivations.checks.chain_suite import Polynomials
    rng = random.Random("two hundred arms")
    seen = set()
    for k in range(RANDOM_ARMS):
        n, convention = 2 + k % 6, ("standard", "modified")[k // 6 % 2]
        arm = _random_chain(rng, n, convention, RIGHT_ANGLES, full=n <= 5)
        seen |= {(n, convention, j.type) for j in arm.joints}
        m, numeric = chain.derive(arm), ne.NumericChain.of(arm)
        Q, QD, QDD = (np.array([[rng.uniform(-2, 2) for _ in range(n)] for _ in range(2)])
                      for _ in range(3))
        E = Polynomials(m, {}, numeric.revolute)(Q, QD)
        for s, (q, qd, qdd) in enumerate(zip(Q, QD, QDD)):
            M, C, g = E["M"][s], E["C"][s], E["g"][s].ravel()
            where = f"arm {k} ({n} joints, {convention}), state {s}"
            assert np.allclose(M, ne.inertia_matrix(numeric, q), atol=1e-12), where
            assert np.allclose(C @ qd, ne.velocity_torques(numeric, q, qd), atol=1e-12), where
            assert np.allclose(g, ne.gravity_torques(numeric, q), atol=1e-12), where
            assert np.allclose(M @ qdd + C @ qd + g, ne.inverse_dynamics(numeric, q, qd, qdd),
                               atol=1e-12), where
            assert np.allclose(E["p"][s].ravel(), ne.tool_position(numeric, q), atol=1e-12), where
            assert np.allclose(E["J"][s] @ qdd + E["Jdot_qd"][s].ravel(),
                               ne.tool_acceleration(numeric, q, qd, qdd), atol=1e-12), where
    # every count of joints in both conventions, with both types of joint among them
    assert {(n, c) for n, c, _ in seen} == {(n, c) for n in range(2, 8)
                                           for c in ("standard", "modified")}
    assert {t for _, _, t in seen} == {"revolute", "prismatic"}


AXES = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (0, -1, 0), (sp.Rational(3, 5), sp.Rational(4, 5), 0),
        (0, sp.Rational(-12, 13), sp.Rational(5, 13))]


def _random_urdf_chain(rng: random.Random, n: int) -> Chain:
    """A URDF-style chain: each joint's origin (x, y, z, roll, pitch, yaw) and unit axis at
    random, the links' inertial parameters as _random_chain's (principal ones past 4)."""
    table = _random_chain(rng, n, "urdf", RIGHT_ANGLES, full=n <= 4)
    joints = tuple(dataclasses.replace(
        j, a=0, alpha=0, d=0, theta=0,
        origins=tuple((*(sp.Rational(rng.randint(-8, 8), 8) for _ in range(3)),
                       *(rng.choice([*RIGHT_ANGLES, sp.pi / 3]) for _ in range(3)))
                      for _ in range(rng.randint(1, 2))),
        axis=rng.choice(AXES)) for j in table.joints)
    return dataclasses.replace(table, joints=joints)


@pytest.mark.parametrize("n", range(2, 6))
def test_the_model_of_a_urdf_chain_is_the_newton_euler_dynamics(n):
    """Joints placed by origins with roll, pitch and yaw, turning about or sliding along axes
    that are not the frame's z (Rodrigues in the model, the matrix exponential's closed form
    in the recursion)."""
    rng = random.Random(f"urdf{n}")
    for _ in range(2):
        _agrees_with_newton_euler(_random_urdf_chain(rng, n), rng, 2)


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


HOMEWORK_AS_A_TABLE = """\
name: homework_table
parameters:
  l: {value: 1.0, unit: m}
  m: {value: 1.0, unit: kg}
  g: {value: 9.81, unit: m/s^2}
robot:
  dh: standard
  gravity: [0, -g, 0]
  joints:
    - {type: revolute, a: l, mass: m, com: [-l/2, 0, 0], inertia: {rod: l}}
    - {type: revolute, a: l, mass: m, com: [-l/2, 0, 0], inertia: {rod: l}}
    - {type: revolute, a: l, mass: m, com: [-l/2, 0, 0], inertia: {rod: l}}
state:
  q: [-pi/4, pi/2, -pi/2]
  qd: [1/2, -1, 1/4]
task:
  rows: [x, y]
  pdd: [-1, 0]
costs: [joint, inertia, torque]
"""


def test_the_homework_as_a_table_of_a_planar_task_has_the_homeworks_answers(tmp_path):
    """The homework's three rods in the plane z = 0 as a standard DH table whose task is the
    tool point's x and y (`task.rows`), moving: exactly the planar derivation's q̈, τ and λ
    for every cost."""
    path = tmp_path / "homework_table.yaml"
    path.write_text(HOMEWORK_AS_A_TABLE)
    table = derivation(load(path))
    flat_text = ((ROOT / "data" / "homework.yaml").read_text()
                 .replace("qd: [0, 0, 0]", "qd: [1/2, -1, 1/4]")
                 .replace("costs: [joint, absolute, inertia, torque]",
                          "costs: [joint, inertia, torque]"))
    flat_text = flat_text[:flat_text.index("# A whole motion")] if "# A whole motion" in \
        flat_text else flat_text
    (tmp_path / "homework.yaml").write_text(flat_text)
    flat = derivation(load(tmp_path / "homework.yaml"))
    assert table.model.J.shape == (2, 3)
    for cid in ("joint", "inertia", "torque"):
        for name in ("qdd", "tau", "lam"):
            difference = getattr(table.solutions[cid], name) - getattr(flat.solutions[cid], name)
            assert difference.applyfunc(sp.simplify) == \
                sp.zeros(*difference.shape), (cid, name)


# --- an assignment's DH table -----------------------------------------------------------------

SPATIAL = ROOT / "data" / "spatial_four.yaml"


def test_an_assignment_reads_a_dh_table_and_its_shorthands():
    a = load(SPATIAL)
    arm = a.robot
    assert arm.convention == "modified" and arm.dof == 4
    assert [j.type for j in arm.joints] == ["revolute", "revolute", "prismatic", "revolute"]
    third = arm.joints[2]
    assert (third.a, third.alpha, third.theta) == (sp.Rational(1, 2), -sp.pi / 2, sp.pi / 2)
    assert arm.joints[0].inertia == sp.diag(2 * sp.Rational(1, 4) / 12, 2 * sp.Rational(1, 4) / 12,
                                            0)  # a rod along z: m l²/12 about x and y
    assert third.inertia == sp.diag(sp.Rational(1, 12) * (sp.Rational(1, 100) + sp.Rational(1, 16)),
                                    sp.Rational(1, 12) * (sp.Rational(1, 100) + sp.Rational(1, 16)),
                                    sp.Rational(1, 12) * (sp.Rational(2, 100)))
    assert arm.tool == (sp.Rational(1, 4), 0, 0)
    assert a.pdd == (sp.Rational(1, 2), 0, -1) and len(a.costs) == 3  # joint, inertia, torque
    g = a.parameters["g"].symbol
    assert arm.gravity == (0, 0, -g)


def _cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "derivations", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=HANG)


def test_results_of_a_dh_table_are_derived_solved_and_checked(tmp_path):
    """`results` writes the arm's results.json: its table, the 3-D task's solutions, and the
    checks against Newton–Euler, finite differences and the costs' definitions, all passed."""
    run = _cli("results", SPATIAL, "--out", tmp_path / "out", "--random-cases", "15")
    assert run.returncode == 0, run.stderr
    assert "M, C, g, J of 4 joints" in run.stdout and "3 random tables" in run.stdout
    data = json.loads((tmp_path / "out" / "results.json").read_text())
    validate(data, source="results.json")
    assert data["robot"]["dh"] == "modified"
    assert [j["type"] for j in data["robot"]["joints"]] == ["revolute", "revolute", "prismatic",
                                                             "revolute"]
    assert len(data["state"]["pdd"]) == 3 and len(data["solutions"]["joint"]["lambda"]) == 3
    names = {c["name"] for c in data["checks"]}
    assert {"tool_position", "newton_euler_M", "newton_euler_Cqd", "drift_fd", "skew_symmetry",
            "kkt_residual", "null_space_perturbation", "scipy_minimize",
            "solution_tau"} <= names
    assert all(c["passed"] for c in data["checks"])
    random = {c["name"]: c["cases"] for c in data["checks"] if c["scope"] == "random"}
    assert random["newton_euler_M"] == 3 and random["kkt_residual"] == 9  # 3 costs each
    assert data["check_sample"]["random_arms"] == 3
    d = derivation(load(SPATIAL))
    a = d.assignment
    shown = [e["value"] for e in data["solutions"]["torque"]["tau"]]
    assert shown == [float(sp.N(e.xreplace(a.values), 30)) for e in d.solutions["torque"].tau]


def test_a_wrong_model_of_a_table_fails_its_checks():
    """One inertia entry of M off by 1 % at every state, and C q̇ off: the checks say which."""
    a = load(SPATIAL)
    d = derivation(a)
    M = d.model.M.copy()
    M[1, 1] = M[1, 1] * sp.Rational(101, 100)
    C = d.model.C.copy()
    C[0, 1] += sp.cos(d.model.q[0]) * d.model.qd[1] / 100
    wrong = dataclasses.replace(d.model, M=M, C=C)
    values = {s: a.values.get(s, 1) for s in a.symbols.values()}
    results = run_chain_checks(a.robot, values, a.q, a.qd, a.pdd, d.solutions, model=wrong,
                               random_cases=0)
    failed = {r["name"] for r in results if not r["passed"]}
    assert {"newton_euler_M", "newton_euler_tau", "newton_euler_Cqd"} <= failed
    assert "tool_position" not in failed and "newton_euler_g" not in failed


def test_a_wrong_derivation_fails_the_random_tables(monkeypatch):
    """The random tables are derived by symbolic.chain as the assignment is: a derivation
    that loses the links' rotational inertia fails them."""
    from derivations.checks import chain_suite
    a = load(SPATIAL)
    d = derivation(a)
    real = chain.derive

    def point_masses(table):
        return real(dataclasses.replace(table, joints=tuple(
            dataclasses.replace(j, inertia=sp.zeros(3, 3)) for j in table.joints)))
    monkeypatch.setattr(chain_suite.symbolic_chain, "derive", point_masses)
    values = {s: a.values.get(s, 1) for s in a.symbols.values()}
    results = run_chain_checks(a.robot, values, a.q, a.qd, a.pdd, d.solutions, model=d.model,
                               random_cases=10)
    failed = {(r["name"], r["scope"]) for r in results if not r["passed"]}
    assert ("newton_euler_M", "random") in failed
    assert not any(scope == "assignment" for _, scope in failed)


def test_a_results_file_says_how_many_rows_its_task_has(tmp_path):
    """A planar arm's results.json whose p̈ has three entries is refused as input."""
    run = _cli("results", ROOT / "data" / "two_link.yaml", "--out", tmp_path / "out",
               "--random-cases", "-1", "--no-motion")
    assert run.returncode == 0, run.stderr
    data = json.loads((tmp_path / "out" / "results.json").read_text())
    data["state"]["pdd"].append(data["state"]["pdd"][0])
    with pytest.raises(InputError) as caught:
        validate(data, source="results.json")
    assert caught.value.key == "state.pdd" and "task of 2 rows" in caught.value.message


@pytest.mark.parametrize("edit, key, words", [
    (("dh: modified", "dh: craig"), "robot.dh", "unknown convention 'craig'"),
    (("type: prismatic", "type: spherical"), "robot.joints[2].type", "unknown joint type"),
    (("mass: 3/2", "mass: -3/2"), "robot.joints[1].mass", "mass must be positive"),
    (("[0, 1/50, 1/200]", "[0, 1/50, 1/100]"), "robot.joints[3].inertia", "not symmetric"),
    (("axis: z}", "axis: w}"), "robot.joints[0].inertia.axis", "unknown axis"),
    (("box: [1/10, 1/10, 1/4]", "box: [1/10, 0, 1/4]"), "robot.joints[2].inertia.box[1]",
     "a side must be positive"),
    (("pdd: [1/2, 0, -1]", "pdd: [1/2, 0]"), "task.pdd", "expected 3 components"),
    (("  pdd: [1/2, 0, -1]", "  pdd: [1/2, 0, -1]\ncosts: [joint, absolute]"), "costs[1]",
     "absolute angles in the plane"),
    (("  gravity: [0, 0, -g]", "  gravity: [0, -g]"), "robot.gravity", "expected 3 components"),
    (("  pdd: [1/2, 0, -1]", "  rows: [x, z]\n  pdd: [1/2, 0, -1]"), "task.pdd",
     "expected 2 components (x, z), one per task.rows"),
    (("  pdd: [1/2, 0, -1]", "  rows: [z, x]\n  pdd: [1/2, 0]"), "task.rows", "out of order"),
    (("  pdd: [1/2, 0, -1]", "  rows: [x, vx]\n  pdd: [1/2, 0]"), "task.rows",
     "expected rows of the task"),
    (("  pdd: [1/2, 0, -1]", "  rows: [y, y]\n  pdd: [1/2, 0]"), "task.rows",
     "expected rows of the task"),
    (("  pdd: [1/2, 0, -1]", "  rows: [wx, z]\n  pdd: [1/2, 0]"), "task.rows", "out of order"),
    (("  pdd: [1/2, 0, -1]", "  rows: [wx, wy]\n  pdd: [1/2, 0]"), "task.rows",
     "angular acceleration alone is not read yet"),
])
def test_a_dh_table_with_a_mistake_is_named(tmp_path, edit, key, words):
    path = tmp_path / "arm.yaml"
    text = SPATIAL.read_text()
    assert edit[0] in text
    path.write_text(text.replace(edit[0], edit[1], 1))
    with pytest.raises(InputError) as caught:
        load(path)
    assert caught.value.key == key and words in caught.value.message, caught.value
    assert caught.value.accepted


@pytest.mark.parametrize("rows", [("x", "z"), ("y",), ("x", "y")])
def test_a_task_of_some_of_the_tool_points_coordinates_is_those_rows(tmp_path, rows):
    """`task.rows` keeps the rows of p, J and J̇q̇ it names, the rest of the model as it is;
    the checks against Newton–Euler, which read the same rows, pass, and every cost's q̈
    gives the tool point the p̈ of those rows."""
    full = derivation(load(SPATIAL))
    text = without_motion(SPATIAL.read_text()).replace(
        "  pdd: [1/2, 0, -1]", f"  rows: [{', '.join(rows)}]\n  pdd: [{', '.join(['1/2'] * len(rows))}]")
    path = tmp_path / "rows.yaml"
    path.write_text(text)
    a = load(path)
    d = derivation(a)
    keep = ["xyz".index(r) for r in rows]
    assert d.model.p == full.model.p.extract(keep, [0])
    assert d.model.J == full.model.J.extract(keep, list(range(4)))
    assert d.model.Jdot_qd == full.model.Jdot_qd.extract(keep, [0])
    assert d.model.M == full.model.M and d.model.C == full.model.C
    values = {s: a.values.get(s, 1) for s in a.symbols.values()}
    checks = run_chain_checks(a.robot, values, a.q, a.qd, a.pdd, d.solutions, model=d.model,
                              random_cases=0)
    assert checks and all(c["passed"] for c in checks), [c["name"] for c in checks
                                                          if not c["passed"]]
    numeric = ne.NumericChain.of(a.robot, a.values)
    q, qd = (np.array([float(x) for x in v]) for v in (a.q, a.qd))
    for s in d.solutions.values():
        qdd = np.array([float(e.xreplace(a.values)) for e in s.qdd])
        assert np.allclose(ne.tool_acceleration(numeric, q, qd, qdd), 0.5, atol=1e-12)


def test_a_task_with_a_row_of_the_angular_velocity_is_checked_and_met(tmp_path):
    """spatial_four with the task x, z and ω̇_x: its checks pass, every cost's q̈ gives the
    recursion's tool point and last link those accelerations, and a J_ω row of the wrong
    sign fails the finite differences of the numeric transforms' rotation."""
    text = without_motion(SPATIAL.read_text()).replace("  pdd: [1/2, 0, -1]", "  rows: [x, z, wx]\n"
                                       "  pdd: [1/2, -1, 1]")
    path = tmp_path / "angular.yaml"
    path.write_text(text)
    a = load(path)
    d = derivation(a)
    assert d.model.J.shape == (3, 4) and d.model.p.shape == (2, 1)
    values = {s: a.values.get(s, 1) for s in a.symbols.values()}
    checks = run_chain_checks(a.robot, values, a.q, a.qd, a.pdd, d.solutions, model=d.model,
                              random_cases=0)
    assert all(c["passed"] for c in checks), [c["name"] for c in checks if not c["passed"]]
    numeric = ne.NumericChain.of(a.robot, a.values)
    q, qd = (np.array([float(x) for x in v]) for v in (a.q, a.qd))
    for s in d.solutions.values():
        qdd = np.array([float(e.xreplace(a.values)) for e in s.qdd])
        assert np.allclose(ne.tool_acceleration(numeric, q, qd, qdd), [0.5, -1, 1], atol=1e-12)
    J = d.model.J.copy()
    J[2, :] = -J[2, :]
    wrong = dataclasses.replace(d.model, J=J)
    failed = {c["name"] for c in run_chain_checks(a.robot, values, a.q, a.qd, a.pdd,
                                                   d.solutions, model=wrong, random_cases=0)
              if not c["passed"]}
    assert "jacobian_fd" in failed and "tool_position" not in failed


def test_a_spatial_arm_is_solved_exactly_and_its_torques_are_newton_eulers():
    """Each cost's q̈ meets J q̈ = p̈ − J̇q̇ exactly (a 3-D task), and its τ is what the
    numeric Newton–Euler needs for that q̈ at the state."""
    a = load(SPATIAL)
    d = derivation(a)
    assert set(d.solutions) == {"joint", "inertia", "torque"}
    st = d.state
    b = sp.Matrix(a.pdd) - st.Jdot_qd
    numeric = ne.NumericChain.of(a.robot, a.values)
    q, qd = (np.array([float(x) for x in v]) for v in (a.q, a.qd))
    for cid, s in d.solutions.items():
        assert (st.J * s.qdd - b).applyfunc(sp.expand) == sp.zeros(3, 1), cid
        assert (st.M * s.qdd + st.h - s.tau).applyfunc(sp.expand) == sp.zeros(4, 1), cid
        qdd = np.array([float(x.xreplace(a.values)) for x in s.qdd])
        tau = np.array([float(x.xreplace(a.values)) for x in s.tau])
        assert np.allclose(tau, ne.inverse_dynamics(numeric, q, qd, qdd), atol=1e-12), cid
        assert np.allclose(ne.tool_acceleration(numeric, q, qd, qdd),
                           [float(x.xreplace(a.values)) for x in a.pdd], atol=1e-12), cid
    # the costs choose differently: the arm is redundant by one
    assert d.solutions["joint"].qdd != d.solutions["inertia"].qdd
    J = np.array(st.J.xreplace(a.values).evalf(), dtype=float)
    assert condition_number(st, a.values) == pytest.approx(np.linalg.cond(J), rel=1e-12)


# --- a URDF file ------------------------------------------------------------------------------

TABLE_ROWS = [  # modified DH: type, a_{i-1}, alpha_{i-1}, d_i, theta_i, mass, com, inertia diagonal
    ("revolute", "0", "0", "0.5", "0", "2", "0 0 -0.25", ("0.04", "0.04", "0.01")),
    ("revolute", "0", "pi/2", "0", "0", "1.5", "0.25 0 0", ("0.01", "0.03", "0.03")),
    ("prismatic", "0.5", "-pi/2", "0", "pi/2", "1", "0 0 -0.125", ("0.02", "0.02", "0.005")),
    ("revolute", "0", "pi/2", "0", "0", "0.5", "0.125 0 0", ("0.01", "0.02", "0.02")),
]
RADIANS = {"0": "0", "pi/2": "1.5707963267948966", "-pi/2": "-1.5707963267948966"}


def _table_yaml() -> str:
    joints = "".join(
        f"    - {{type: {t}, a: {a}, alpha: {al}, d: {d}, theta: {th}, mass: {m}, "
        f"com: [{', '.join(c.split())}], inertia: [[{i[0]}, 0, 0], [0, {i[1]}, 0], "
        f"[0, 0, {i[2]}]]}}\n" for t, a, al, d, th, m, c, i in TABLE_ROWS)
    return ("parameters:\n  g: {value: 9.81}\nrobot:\n  dh: modified\n  gravity: [0, 0, -g]\n"
            f"  tool: [1/4, 0, 0]\n  joints:\n{joints}" + _STATE)


_STATE = ("state:\n  q: [pi/6, pi/4, 1/3, -pi/3]\n  qd: [1/2, -1, 1/4, 1]\n"
          "task:\n  pdd: [1/2, 0, -1]\n")


def _urdf(angle) -> str:
    """The table as URDF: each row's a and α a fixed joint to a massless link, then the
    moving joint at (0, 0, d) turned by θ about z, about or along z."""
    parts = ['<robot name="table">', '<link name="base"/>']
    parent = "base"
    for k, (t, a, al, d, th, m, c, i) in enumerate(TABLE_ROWS, 1):
        parts += [f'<link name="pre{k}"/>',
                  f'<joint name="fixed{k}" type="fixed"><parent link="{parent}"/>'
                  f'<child link="pre{k}"/><origin xyz="{a} 0 0" rpy="{angle(al)} 0 0"/></joint>',
                  f'<link name="link{k}"><inertial><origin xyz="{c}" rpy="0 0 0"/>'
                  f'<mass value="{m}"/><inertia ixx="{i[0]}" ixy="0" ixz="0" iyy="{i[1]}" '
                  f'iyz="0" izz="{i[2]}"/></inertial></link>',
                  f'<joint name="j{k}" type="{"continuous" if t == "revolute" else t}">'
                  f'<parent link="pre{k}"/><child link="link{k}"/>'
                  f'<origin xyz="0 0 {d}" rpy="0 0 {angle(th)}"/><axis xyz="0 0 1"/></joint>']
        parent = f"link{k}"
    return "\n".join(parts + ["</robot>"])


def test_a_urdf_and_its_dh_table_give_the_same_model_and_solutions(tmp_path):
    """M, C, g, p and J of the URDF's chain at random states, and q̈ and τ of every cost at
    the assignment's state, exactly, as the table's: the URDF writes π/2 as the double
    nearest to it, which is read as π/2."""
    (tmp_path / "table.yaml").write_text(_table_yaml())
    (tmp_path / "arm.urdf").write_text(_urdf(lambda x: RADIANS[x]))
    (tmp_path / "urdf.yaml").write_text("parameters:\n  g: {value: 9.81}\nrobot:\n"
                                        "  urdf: arm.urdf\n  gravity: [0, 0, -g]\n"
                                        "  tool: [1/4, 0, 0]\n" + _STATE)
    table, urdf = (derivation(load(tmp_path / f"{name}.yaml"))
                   for name in ("table", "urdf"))
    assert urdf.assignment.robot.convention == "urdf" and urdf.model.dof == 4
    rng = random.Random(0)
    values = table.assignment.values
    for _ in range(3):
        at = {x: rng.uniform(-2, 2) for x in (*table.model.q, *table.model.qd)}
        for name in ("M", "g", "C", "p", "J"):
            a, b = (np.array(getattr(d.model, name).xreplace(values).xreplace(at).evalf(),
                             dtype=float) for d in (table, urdf))
            assert np.allclose(a, b, atol=1e-12), name
    assert set(table.solutions) == set(urdf.solutions) == {"joint", "inertia", "torque"}
    for cid in table.solutions:
        for part in ("qdd", "tau"):
            a, b = (getattr(d.solutions[cid], part) for d in (table, urdf))
            assert (a - b).applyfunc(sp.expand) == sp.zeros(4, 1), (cid, part)


def test_a_number_of_a_urdf_is_a_number(tmp_path):
    """URDF holds numbers: an expression such as pi/2 (xacro's, before xacro ran) is refused,
    saying where."""
    (tmp_path / "arm.urdf").write_text(_urdf(lambda x: x))
    (tmp_path / "urdf.yaml").write_text("parameters:\n  g: {value: 9.81}\nrobot:\n"
                                        "  urdf: arm.urdf\n  gravity: [0, 0, -g]\n" + _STATE)
    with pytest.raises(InputError) as caught:
        load(tmp_path / "urdf.yaml")
    assert caught.value.key == "robot.urdf" and "<origin> of 'fixed2' rpy: not numbers: 'pi/2 0 0'" in caught.value.message


@pytest.mark.parametrize("text, words", [
    ('<!DOCTYPE r [<!ENTITY a "aaaa">]><robot name="r"/>', "DOCTYPE"),
    ("<robot name='r'><link name='a'/>", "not XML"),
    ("<arm/>", "not <robot>"),
    ("<robot><link name='a'/><link name='b'/><link name='c'/>"
     "<joint name='j' type='revolute'><parent link='a'/><child link='b'/></joint>"
     "<joint name='k' type='revolute'><parent link='a'/><child link='c'/></joint></robot>",
     "a tree, not a serial chain"),
    ("<robot><link name='a'/><link name='b'/>"
     "<joint name='j' type='floating'><parent link='a'/><child link='b'/></joint></robot>",
     "of type 'floating'"),
    ("<robot><link name='a'/><link name='b'/>"
     "<joint name='j' type='revolute'><parent link='a'/><child link='b'/></joint></robot>",
     "a moving link without mass"),
])
def test_a_urdf_that_is_not_one_serial_chain_is_named(tmp_path, text, words):
    (tmp_path / "arm.urdf").write_text(text)
    (tmp_path / "urdf.yaml").write_text("parameters: {}\nrobot:\n  urdf: arm.urdf\n" + _STATE)
    with pytest.raises(InputError) as caught:
        load(tmp_path / "urdf.yaml")
    assert caught.value.key == "robot.urdf" and words in caught.value.message, caught.value
    assert caught.value.accepted


def test_a_urdf_outside_the_assignments_folder_is_not_read(tmp_path):
    (tmp_path / "urdf.yaml").write_text("parameters: {}\nrobot:\n  urdf: ../arm.urdf\n"
                                        + _STATE)
    with pytest.raises(InputError) as caught:
        load(tmp_path / "urdf.yaml")
    assert caught.value.key == "robot.urdf" and "not a file beside" in caught.value.message


def test_a_urdf_of_rounded_angles_is_solved_in_decimals(tmp_path, monkeypatch):
    """1.5708 is not π/2: its cosine and sine are numbers of their own, and each cost is
    given in certain decimals, close to the table's exact solution (the angles differ by
    4e-6). The inertia cost's exact task system is past SYSTEM_TERMS as soon as it is formed:
    its determinant (half a minute) is never taken."""
    (tmp_path / "table.yaml").write_text(_table_yaml())
    (tmp_path / "arm.urdf").write_text(_urdf(lambda x: {"0": "0", "pi/2": "1.5708",
                                                        "-pi/2": "-1.5708"}[x]))
    (tmp_path / "urdf.yaml").write_text("parameters:\n  g: {value: 9.81}\nrobot:\n"
                                        "  urdf: arm.urdf\n  gravity: [0, 0, -g]\n"
                                        "  tool: [1/4, 0, 0]\n" + _STATE)
    table, urdf = (derivation(load(tmp_path / f"{name}.yaml"))
                   for name in ("table", "urdf"))
    for cid, s in urdf.solutions.items():
        assert s.method == "decimals", (cid, s.method)
        exact = [float(x.xreplace(table.assignment.values)) for x in table.solutions[cid].qdd]
        assert np.allclose([float(x) for x in s.qdd], exact, atol=1e-3), cid
    from derivations.symbolic import solutions

    def formed(*args):
        raise AssertionError("the determinant of a task system past SYSTEM_TERMS was formed")
    monkeypatch.setattr(solutions, "_det", formed)
    inertia = next(c for c in urdf.assignment.costs if c.id == "inertia")
    b = solutions.task_rhs(urdf.state, urdf.assignment.pdd)
    assert solutions._solve_many([inertia], urdf.state, b) == [None]
