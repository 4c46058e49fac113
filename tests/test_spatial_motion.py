"""The motion of a spatial arm: a path of its tool point in the task's coordinates, simulated
with the model and checked against the numeric transforms and recursion (numerics.spatial);
what a trajectory of a spatial arm may and may not be; its report."""
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from derivations.checks import chain_newton_euler as ne
from derivations.errors import InputError
from derivations.report.verify import verify_report
from derivations.simulation.trajectory import run
from derivations.spec.assignment import load
from derivations.symbolic.derivation import derivation
from tests.conftest import HANG, ROOT, without_motion

SCARA = ROOT / "data" / "scara.yaml"
SPATIAL = ROOT / "data" / "spatial_four.yaml"
LINE = "trajectory:\n  path: {kind: line, length: 0.15}\n  duration: 2\n  dt: 0.01\n"


def _with(tmp_path, source, text: str, name="moving.yaml"):
    path = tmp_path / name
    path.write_text(without_motion(source.read_text()).replace("\neditions:",
                                                                "\n" + text + "editions:", 1))
    return path


def test_the_tool_point_follows_a_line_in_space(tmp_path):
    """spatial_four (redundant by one, moving) along 0.15 m of a line that continues its tool
    point's velocity, every cost: the tool point of the numeric transforms stays on the path,
    its acceleration is the commanded one, and the torques' work is the change of the
    recursion's energy."""
    a = load(_with(tmp_path, SPATIAL, LINE))
    start = np.array(a.trajectory.path.start)
    numeric = ne.NumericChain.of(a.robot, a.values)
    q0, qd0 = ([float(x) for x in v] for v in (a.q, a.qd))
    assert np.allclose(start, ne.tool_position(numeric, q0))
    velocity = ne.geometric_jacobian(numeric, q0) @ qd0
    assert np.allclose(np.subtract(a.trajectory.path.end, start),
                       0.15 * velocity / np.linalg.norm(velocity))
    motions, summaries = run(a, model=derivation(a).model)
    assert set(motions) == {"joint", "inertia", "torque"}
    for cid, m in motions.items():
        assert m.stop is None, (cid, m.stop)
        assert m.p.shape == (len(m.t), 3) and m.p_ref.shape == (len(m.t), 3)
        tips = np.stack([ne.tool_position(numeric, q) for q in m.q])
        assert np.max(np.abs(tips - m.p_ref)) < 1e-6
        assert np.max(m.acceleration_error) < 1e-8
        assert np.max(np.abs(m.work - m.energy_change)) < 1e-6 * max(1.0, np.max(np.abs(m.work)))
        assert summaries[cid]["verdict"] in ("bounded", "whiplash")


def test_a_task_in_a_plane_of_space_moves_on_a_circle(tmp_path):
    """The elbow at rest with the task x, z (task.rows) on a circle in that plane: the tool
    point's x and z run round it, its y is free."""
    source = (ROOT / "data" / "elbow.yaml").read_text().replace(
        "  pdd: [1, 0, -1/2]", "  rows: [x, z]\n  pdd: [1, -1/2]")
    source = re.sub(r"\n  qd: \[[^]]*\]", "\n  qd: [0, 0, 0]", source)  # at rest: any start
    path = tmp_path / "elbow.yaml"
    path.write_text(source.replace("\neditions:", "\ntrajectory:\n  path: {kind: circle, "
                                   "radius: 0.05, turns: 1}\n  duration: 3\n  dt: 0.01\n"
                                   "editions:", 1))
    a = load(path)
    motions, _ = run(a, model=derivation(a).model)
    numeric = ne.NumericChain.of(a.robot, a.values)
    for m in motions.values():
        assert m.stop is None
        centre = np.array(a.trajectory.path.centre)
        radius = np.linalg.norm(np.stack([ne.tool_position(numeric, q) for q in m.q]) - centre,
                                axis=1)
        assert np.allclose(radius, 0.05, atol=1e-6)


@pytest.mark.parametrize("text, key, words", [
    ("trajectory:\n  path: {kind: circle, radius: 0.1, turns: 1}\n  duration: 1\n",
     "trajectory.path.kind", "a circle is read for a task of two coordinates"),
    ("trajectory:\n  path: {kind: line, by: [0.1, 0]}\n  duration: 1\n",
     "trajectory.path.by", "expected 3 numbers (x, y, z)"),
])
def test_a_path_that_does_not_fit_the_task_is_named(tmp_path, text, key, words):
    with pytest.raises(InputError) as caught:
        load(_with(tmp_path, SPATIAL, text))
    assert caught.value.key == key and words in caught.value.message, caught.value
    assert caught.value.accepted


def test_a_motion_of_a_task_with_an_angular_row_is_refused(tmp_path):
    text = without_motion(SPATIAL.read_text()).replace(
        "  pdd: [1/2, 0, -1]", "  rows: [x, z, wx]\n  pdd: [1/2, -1, 1]")
    path = tmp_path / "angular.yaml"
    path.write_text(text.replace("\neditions:", "\n" + LINE + "editions:", 1))
    with pytest.raises(InputError) as caught:
        load(path)
    assert caught.value.key == "trajectory" and "angular acceleration" in caught.value.message
    assert caught.value.line == path.read_text().splitlines().index("trajectory:") + 1


def test_the_report_of_a_spatial_motion_is_the_computation(tmp_path):
    """The SCARA along a line of its tool point in both editions: the path's three coordinates
    in the text, the poses seen from above, every equation and table of the computation."""
    path = _with(tmp_path, SCARA, "trajectory:\n  path: {kind: line, length: 0.2}\n"
                 "  duration: 2\n  dt: 0.01\n", name="scara.yaml")
    out = tmp_path / "out"
    run_ = subprocess.run([sys.executable, "-m", "derivations", "build", str(path), "--out",
                           str(out), "--random-cases", "5", "--edition", "en,zh", "--formats",
                           "pdf"], capture_output=True, text=True, cwd=ROOT, timeout=HANG)
    assert run_.returncode == 0, run_.stderr
    md = " ".join((out / "scara.md").read_text().split())
    results = json.loads((out / "results.json").read_text())
    motion = results["trajectory"]["motion"]
    assert len(motion["start"]) == 3 and len(motion["end"]) == 3
    assert "effector follows a straight line from (" in md
    assert "projected on the $x$–$y$ plane" in md
    assert "投影到 $x$–$y$ 平面" in (out / "scara.zh.md").read_text()
    assert 'id="' in (out / "figures" / "motion-poses.svg").read_text()
    checked = verify_report(out, results)
    assert not checked.problems, checked.problems[:3]


@pytest.mark.parametrize("kind", ["standard", "modified", "urdf"])
def test_the_simulations_geometry_is_the_recursions(kind):
    """numerics.spatial (the frames alone) against checks.chain_newton_euler (the recursion),
    two codes that share nothing, on random arms of 3 to 5 joints with random task rows: the
    tool point, J, J̇q̇ (the recursion's acceleration at q̈ = 0), the kinetic energy ½ q̇ᵀMq̇ and
    the gravity torques as ∂V/∂q."""
    import dataclasses
    import random

    from derivations.numerics import spatial
    from tests.test_chain import RIGHT_ANGLES, _random_chain, _random_urdf_chain
    rng = random.Random(f"geometry {kind}")
    for n in (3, 4, 5):
        arm = (_random_urdf_chain(rng, n) if kind == "urdf"
               else _random_chain(rng, n, kind, RIGHT_ANGLES))
        rows = tuple(sorted(rng.sample(range(6), rng.randint(2, min(n, 6)))))
        arm = dataclasses.replace(arm, rows=rows if min(rows) < 3 else (0, *rows[1:]))
        numeric = ne.NumericChain.of(arm)
        q, qd = (np.array([[rng.uniform(-2, 2) for _ in range(n)] for _ in range(3)])
                 for _ in range(2))
        geometry = spatial.arm(arm, {}, q[0])
        for k in range(3):
            x, v = q[k], qd[k]
            assert np.allclose(spatial.tip(geometry, q)[k], ne.tool_position(numeric, x))
            assert np.allclose(spatial.jacobian(geometry, q)[k], ne.geometric_jacobian(numeric, x))
            assert np.allclose(spatial.drift(geometry, q, qd)[k],
                               ne.tool_acceleration(numeric, x, v, np.zeros(n)))
            assert np.isclose(spatial.kinetic(geometry, q, qd)[k],
                              0.5 * v @ ne.inertia_matrix(numeric, x) @ v)
            h = 1e-6
            dV = [(spatial.potential(geometry, (x + h * e)[None])[0]
                   - spatial.potential(geometry, (x - h * e)[None])[0]) / (2 * h)
                  for e in np.eye(n)]
            assert np.allclose(dV, ne.gravity_torques(numeric, x), atol=1e-6)
