"""The report of a spatial arm: its pose's geometry against the numeric transforms, its figure
of four views, its problem and model in both editions, every published equation checked
against results.json."""
import json
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from derivations.checks import chain_newton_euler as ne
from derivations.report import spatial_figures
from derivations.report.verify import verify_report
from derivations.results.serialise import geometry
from derivations.spec.assignment import load
from derivations.symbolic.chain import derive
from tests.conftest import HANG, ROOT, without_motion

SPATIAL = ROOT / "data" / "spatial_four.yaml"


def _cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "derivations", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=HANG)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """spatial_four's report in both editions, as Markdown, typst's PDF and LaTeX, from one
    build (its layout is tests/test_layout.py's, on the published reports)."""
    out = tmp_path_factory.mktemp("spatial") / "out"
    run = _cli("build", SPATIAL, "--out", out, "--random-cases", "10", "--edition", "en,zh",
               "--formats", "pdf,tex")
    assert run.returncode == 0, run.stderr
    return out


@pytest.mark.parametrize("convention", ["standard", "modified", "urdf"])
def test_the_pose_drawn_is_where_the_numeric_transforms_put_the_arm(tmp_path, convention):
    """The figure's points (from the symbolic frames) against the numeric transforms of
    checks.chain_newton_euler, which share no code with them: each frame's origin is a corner
    of the links' path, the tool point its end, each centre of mass where the frame puts it."""
    a = load(SPATIAL)
    if convention == "standard":
        (tmp_path / "arm.yaml").write_text(SPATIAL.read_text().replace("dh: modified",
                                                                       "dh: standard"))
        a = load(tmp_path / "arm.yaml")
    elif convention == "urdf":  # the fixture's table written as a URDF (tests/test_chain.py)
        from tests.test_chain import RADIANS, _STATE, _urdf
        (tmp_path / "arm.urdf").write_text(_urdf(lambda x: RADIANS[x]))
        (tmp_path / "arm.yaml").write_text("parameters:\n  g: {value: 9.81}\nrobot:\n"
                                           "  urdf: arm.urdf\n  gravity: [0, 0, -g]\n"
                                           "  tool: [1/4, 0, 0]\n" + _STATE)
        a = load(tmp_path / "arm.yaml")
        assert a.robot.convention == "urdf"
    g = geometry(a)
    numeric = ne.NumericChain.of(a.robot, a.values)
    q = np.array([float(x) for x in a.q])
    frames = ne.transforms(numeric, q)
    origins = [T[:3, 3] for T in frames]
    path = np.array(g["path"])
    for o in origins:  # every frame's origin is on the path
        assert np.min(np.linalg.norm(path - o, axis=1)) < 1e-12
    assert np.allclose(path[-1], ne.tool_position(numeric, q), atol=1e-12)
    coms = [frames[i + 1][:3, :3] @ np.array([float(sp.sympify(x).xreplace(a.values))
                                              for x in j.com]) + origins[i + 1]
            for i, j in enumerate(a.robot.joints)]
    assert np.allclose(g["coms"], coms, atol=1e-12)
    # and the path's end is the model's p at the pose
    m = derive(a.robot)
    p = [float(x.xreplace(dict(zip(m.q, a.q))).xreplace(a.values)) for x in m.p]
    assert np.allclose(path[-1], p, atol=1e-12)


def test_a_symbolic_arm_has_no_pose_to_draw():
    a = load(SPATIAL)
    symbolic = type(a.robot)(a.robot.convention, a.robot.joints, a.robot.gravity,
                             (sp.Symbol("t"), 0, 0))
    assert geometry(type(a)(**{**a.__dict__, "robot": symbolic})) is None


def test_the_four_views_project_the_base_frame_as_drawn():
    """front x–z, side y–z, top x–y; the isometric view from (1, −1, 1) keeps lengths along
    the axes alike and shows z upwards."""
    p = (0.25, -0.5, 2.0)
    assert spatial_figures.project(p, "front") == (0.25, 2.0)
    assert spatial_figures.project(p, "side") == (-0.5, 2.0)
    assert spatial_figures.project(p, "top") == (0.25, -0.5)
    axes = [spatial_figures.project(e, "iso") for e in np.eye(3)]
    assert np.allclose([np.hypot(*v) for v in axes], np.sqrt(2 / 3))
    assert axes[2][0] == 0 and axes[2][1] > 0  # z up
    assert np.isclose(spatial_figures.project((1, -1, 1), "iso"), (0, 0)).all()  # the eye


def test_the_figure_of_a_spatial_arm_has_its_four_views(built):
    svg = (built / "figures" / "arm.svg").read_text()
    for view in ("front", "side", "top", "iso"):
        assert f'id="links-{view}"' in svg and f'id="pdd-{view}"' in svg
    for i in range(1, 5):
        assert f'id="joint-{i}-iso"' in svg and f'id="com-{i}-iso"' in svg
    assert 'id="gravity-top"' not in svg  # gravity along z: seen end-on from above
    assert (built / "figures" / "arm.zh.svg").is_file()


def test_the_report_states_the_table_and_the_spatial_model(built):
    results = json.loads((built / "results.json").read_text())
    md = (built / "spatial_four.md").read_text()
    assert "The arm has 4 joints in space (joint 3 prismatic, the others revolute)" in md
    assert "redundant by 1" in md
    assert "modified\nDenavit–Hartenberg convention" in md
    rows = [line for line in md.splitlines() if line.startswith("| 3 | prismatic |")]
    a, alpha, theta = (results["robot"]["joints"][2][k]["latex"] for k in ("a", "alpha", "theta"))
    assert rows == [f"| 3 | prismatic | ${a}$ | ${alpha}$ | $q_{{3}}$ | ${theta}$ |"]
    assert "The $3 \\times 3$ matrix $J W^{-1} J^{\\top}$" in md
    assert "Checks on 2 random tables" in md and "3 to 5 joints" in md
    for planar in ("in the plane", "\\theta_i = q_1 + \\dots + q_i", "l_j (\\cos\\theta_j"):
        assert planar not in md
    zh = (built / "spatial_four.zh.md").read_text()
    assert "机械臂在空间中有 4 个关节（关节 3 为移动关节，其余为转动关节）" in zh
    assert "改进 Denavit–Hartenberg 约定" in zh and "平面" not in zh.split("# 符号说明")[0]


def test_every_equation_of_a_spatial_report_is_the_computation(built):
    """report.verify on both editions: each display equation and table cell against
    results.json, as `make verify` does for the published reports."""
    results = json.loads((built / "results.json").read_text())
    checked = verify_report(built, results)
    assert not checked.problems, checked.problems[:3]
    assert checked.equations > 40 and checked.cells > 20


def test_a_spatial_report_is_rendered_again_from_its_results(built, tmp_path):
    run = _cli("report", built / "results.json", "--out", tmp_path / "again", "--formats", "tex")
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "again" / "spatial_four.md").read_text() == \
        (built / "spatial_four.md").read_text()


def test_the_report_of_a_task_of_some_coordinates_names_them(tmp_path):
    """The elbow with a task of its tool point's x and z (`task.rows`): redundant by one, the
    problem and the model say which coordinates p holds, the figure draws the free y of p̈ as
    0, and every equation of both editions is the computation."""
    text = (ROOT / "data" / "elbow.yaml").read_text()
    assert "  pdd: [1, 0, -1/2]" in text
    path = tmp_path / "elbow.yaml"
    path.write_text(text.replace("  pdd: [1, 0, -1/2]", "  rows: [x, z]\n  pdd: [1, -1/2]"))
    out = tmp_path / "out"
    run = _cli("build", path, "--out", out, "--random-cases", "5", "--edition", "en,zh",
               "--formats", "pdf")
    assert run.returncode == 0, run.stderr
    md = " ".join((out / "elbow.md").read_text().split())
    assert "the $x$ and $z$ coordinates of its tool point (its $y$ is free), so it is " \
           "redundant by 1" in md
    assert "$p_{1}$ its $x$ and $p_{2}$ its $z$" in md
    assert "$x$、$z$ 坐标（$y$ 不受约束）" in (out / "elbow.zh.md").read_text()
    results = json.loads((out / "results.json").read_text())
    assert results["robot"]["task"] == ["x", "z"] and len(results["state"]["pdd"]) == 2
    checked = verify_report(out, results)
    assert not checked.problems, checked.problems[:3]


def test_the_report_of_a_task_with_an_angular_row_says_what_j_holds(tmp_path):
    """spatial_four with the task x, z and ω̇_x: the problem names the three rows and their
    units, the model says that J holds ∂p/∂q and then J_ω's row, and every equation of both
    editions is the computation."""
    text = without_motion(SPATIAL.read_text())
    path = tmp_path / "spatial_four.yaml"
    path.write_text(text.replace("  pdd: [1/2, 0, -1]", "  rows: [x, z, wx]\n  pdd: [1/2, -1, 1]"))
    out = tmp_path / "out"
    run = _cli("build", path, "--out", out, "--random-cases", "5", "--edition", "en,zh",
               "--formats", "pdf")
    assert run.returncode == 0, run.stderr
    md = " ".join((out / "spatial_four.md").read_text().split())
    assert "the $x$ and $z$ coordinates of its tool point (its $y$ is free) and the " \
           "$\\dot{\\omega}_{x}$ component of the angular acceleration of frame 4, 3 rows in " \
           "all, so it is redundant by 1" in md
    assert "(its rows of $\\dot{\\omega}$ in $\\mathrm{rad/s^2}$)" in md
    assert "holds the rows of $\\partial p / \\partial q$, then the rows $x$ of $J_{\\omega}$" in md
    zh = (out / "spatial_four.zh.md").read_text()
    assert "以及坐标系 4 角加速度的 $\\dot{\\omega}_{x}$ 分量，共 3 行" in zh
    results = json.loads((out / "results.json").read_text())
    assert results["robot"]["task"] == ["x", "z", "wx"]
    assert len(results["model"]["general"]["p"]["entries"]) == 2
    assert len(results["model"]["general"]["J"]["entries"]) == 3
    checked = verify_report(out, results)
    assert not checked.problems, checked.problems[:3]


@given(st.integers(-10**6, 10**6), st.integers(1, 10**5))
def test_a_fraction_is_written_as_its_decimal_only_where_that_ends(p, q):
    """The problem's tables write 119/2500 as 0.0476, and 1/3 as a fraction: the decimal, where
    there is one, is the number exactly."""
    from fractions import Fraction
    from derivations.report.context import _terminating
    x = Fraction(p, q)
    shown = _terminating({"srepr": sp.srepr(sp.Rational(p, q))})
    if shown is None:
        assert x.denominator == 1 or all(Fraction(x * 10**k).denominator != 1
                                         for k in range(1, 9))
    else:
        assert Fraction(shown) == x and x.denominator != 1


def test_a_spatial_arm_that_is_not_redundant_is_solved_by_its_jacobian(tmp_path):
    """An RRR elbow, every parameter a symbol: J is square, so each cost's q̈ is J⁻¹b,
    exactly, and the torques and multipliers follow from it (Jᵀλ = ∇H); the torque cost's
    steps through (MᵀW_τM)⁻¹ are left out, not waited for."""
    from derivations.symbolic.derivation import derivation
    from derivations.symbolic.solutions import task_rhs
    (tmp_path / "elbow.yaml").write_text(ELBOW)
    d = derivation(load(tmp_path / "elbow.yaml"))
    state, b = d.state, task_rhs(d.state, d.assignment.pdd)
    assert set(d.solutions) == {"joint", "inertia", "torque"} and not d.unsolved
    zero = lambda m: m.applyfunc(lambda e: sp.cancel(sp.expand(e))) == sp.zeros(*m.shape)  # noqa: E731
    for cid, s in d.solutions.items():
        assert zero(state.J * s.qdd - b), cid
        assert zero(s.tau - (state.M * s.qdd + state.h)), cid
        gradient = state.M.T * s.W * s.tau if s.cost.kind == "torque" else s.W * s.qdd
        assert zero(state.J.T * s.lam - gradient), cid
    assert d.steps["torque"] is None and d.steps["joint"] is not None


ELBOW = """\
name: elbow
parameters:
  l1: {unit: m}
  l2: {unit: m}
  l3: {unit: m}
  m1: {unit: kg}
  m2: {unit: kg}
  m3: {unit: kg}
  g: {unit: m/s^2}
robot:
  dh: standard
  gravity: [0, 0, -g]
  joints:
    - {type: revolute, d: l1, alpha: pi/2, mass: m1, com: [0, -l1/2, 0], inertia: {rod: l1, axis: y}}
    - {type: revolute, a: l2, mass: m2, com: [-l2/2, 0, 0], inertia: {rod: l2}}
    - {type: revolute, a: l3, mass: m3, com: [-l3/2, 0, 0], inertia: {rod: l3}}
state:
  q: [pi/6, pi/4, -pi/2]
  qd: [1/2, -1, 1/4]
task:
  pdd: [1, 0, -1/2]
"""


def test_an_equation_too_long_to_parse_is_measured_by_its_length():
    """LaTeX past layout.PARSED characters (a seven-joint arm's C is 8 MB) is not parsed: its
    left side is read by a scan of braces and environments, which agrees with the parser's
    on every equation the published reports display, and its lines are its length over
    CHARS_PER_LINE."""
    import re
    from derivations.report import layout
    shown = 0
    for md in sorted((ROOT / "report").glob("*/*.md")):
        for tex in re.findall(r"\[\$\$\n(.*?)\n\$\$\]", md.read_text(encoding="utf-8"), re.S):
            assert layout._left_of_last_relation(tex) == layout.left_side(tex), tex[:80]
            shown += 1
    assert shown > 300
    huge = "C = " + " + ".join([r"\sin{\left(q_{1} \right)}"] * 20_000)
    assert len(huge) > layout.PARSED
    assert layout.left_side(huge) == "C" and layout.too_long(huge)
    assert layout.lines(huge) == -(-len(huge) // layout.CHARS_PER_LINE)
