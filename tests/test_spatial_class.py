"""A class on a spatial arm: a submission's claims judged (values, a formula of the 3-row task,
a statement), its corrected report verified, per-student variants drawn and solved, an answer
sheet of the task's shapes, a class graded, and a write-up read into claims."""
import csv
import json
import subprocess
import sys

import pytest
import sympy as sp
import yaml

from derivations.claims import judge_json
from derivations.report.verify import verify_report
from derivations.spec.assignment import load
from derivations.symbolic.derivation import derivation
from tests.conftest import HANG, ROOT

SPATIAL = ROOT / "data" / "spatial_four.yaml"


def _cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "derivations", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=HANG)


@pytest.fixture(scope="module")
def solved():
    return derivation(load(SPATIAL))


def _numbers(m: sp.Matrix, values: dict, digits: int = 4) -> list[float]:
    return [float(f"{float(e.xreplace(values)):.{digits}g}") for e in m]


def _claims(solved, tmp_path) -> tuple:
    """A submission on spatial_four: q̈ and τ of the joint cost to 4 figures (right), τ of the
    torque cost with its last entry off (wrong), g(q) with one entry twice what it is (wrong),
    ṗ = J q̇ in 3-row symbols (right) and ṗ = 2 J q̇ (wrong)."""
    values = solved.assignment.values
    joint, torque = solved.solutions["joint"], solved.solutions["torque"]
    slipped = _numbers(torque.tau, values)
    slipped[-1] = round(slipped[-1] * 1.1, 4)
    g = sp.Matrix(solved.model.g)
    g[3] = 2 * g[3]
    context = {"symbols": {"p": {"shape": [3, 1]}, "q": {"shape": [4, 1]},
                           "J": {"shape": [3, 4]}}}
    claims = [
        {"id": "A.qdd", "quantity": "qdd", "cost": "joint", "answer": _numbers(joint.qdd, values)},
        {"id": "A.tau", "quantity": "tau", "cost": "joint", "answer": _numbers(joint.tau, values)},
        {"id": "C.tau", "quantity": "tau", "cost": "torque", "answer": slipped},
        {"id": "model.g", "quantity": "g_general", "latex": sp.latex(g)},
        {"id": "pdot", "kind": "formula", "lhs": r"\dot{p}", "rhs": r"J \dot{q}",
         "context": context},
        {"id": "pdot.twice", "kind": "formula", "lhs": r"\dot{p}", "rhs": r"2 J \dot{q}",
         "context": context},
        {"id": "C.smallest", "kind": "statement", "verdict": "correct",
         "text": "The torque cost gives the smallest torques.", "reason": "It minimises them."},
    ]
    path = tmp_path / "alice.yaml"
    path.write_text(yaml.safe_dump({"assignment": str(SPATIAL), "claims": claims},
                                   allow_unicode=True))
    return path, {"A.qdd": "correct", "A.tau": "correct", "C.tau": "wrong", "model.g": "wrong",
                  "pdot": "correct", "pdot.twice": "wrong", "C.smallest": "correct"}


def test_the_claims_on_a_spatial_arm_are_judged(solved, tmp_path):
    path, expected = _claims(solved, tmp_path)
    verdicts = {v["id"]: v for v in judge_json(path, solved)}
    assert {k: v["verdict"] for k, v in verdicts.items()} == expected
    assert "entry 4" in json.dumps(verdicts["model.g"]["diagnosis"])


def test_the_corrected_report_of_a_spatial_arm_is_the_computation(solved, tmp_path):
    path, expected = _claims(solved, tmp_path)
    out = tmp_path / "corrected"
    run = _cli("build", SPATIAL, "--claims", path, "--out", out, "--random-cases", "5",
               "--edition", "en,zh", "--formats", "pdf")
    assert run.returncode == 0, run.stderr
    md = (out / "spatial_four.md").read_text()
    wrong = [k for k, v in expected.items() if v == "wrong"]
    assert f"{len(expected) - len(wrong)} are correct and\n{len(wrong)} wrong" in md
    for cid in wrong:
        assert f"{{#correction-{cid} .unnumbered}}" in md
    checked = verify_report(out, json.loads((out / "results.json").read_text()))
    assert not checked.problems, checked.problems[:3]


VARIANTS = """
variants:
  parameters:
    g: {choices: [9.8, 9.81]}
  q:
    - {range: [pi/6, pi/3], step: pi/12}
    - {choices: [pi/4, pi/5]}
    - {choices: [1/3, 2/5]}
    - null
  qd: [null, {choices: [-1, 1/2]}, null, null]
"""


def test_variants_of_a_spatial_arm_are_drawn_solved_and_keyed(tmp_path):
    source = tmp_path / "spatial_four.yaml"
    source.write_text(SPATIAL.read_text() + VARIANTS)
    out = tmp_path / "variants"
    run = _cli("variants", source, "--count", "2", "--seed", "5", "--out", out,
               "--random-cases", "5")
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader((out / "index.csv").open()))
    assert [r["variant"] for r in rows] == ["5-01", "5-02"]
    for row in rows:
        a = load(out / row["assignment"])
        assert a.robot.dof == 4 and len(a.pdd) == 3
        drawn = {"q_1": a.q[0], "q_2": a.q[1], "q_3": a.q[2], "qd_2": a.qd[1],
                 "g": a.values[a.parameters["g"].symbol]}
        assert drawn["q_1"] in {sp.pi / 6, sp.pi / 4, sp.pi / 3}
        assert drawn["q_2"] in {sp.pi / 4, sp.pi / 5} and drawn["qd_2"] in {-1, sp.Rational(1, 2)}
        assert {k: sp.sympify(row[k].lstrip("'")) for k in drawn} == drawn
        results = json.loads((out / row["results"]).read_text())
        assert [e["srepr"] for e in results["state"]["q"]] == [sp.srepr(x) for x in a.q]
        assert (out / row["key"]).stat().st_size > 0 and (out / row["handout"]).stat().st_size > 0


def test_a_class_on_a_spatial_arm_is_graded_from_sheets_and_claims(solved, tmp_path):
    """The answer sheet gives λ the task's three rows; a filled sheet and a claims file are
    graded item by item."""
    sheet = tmp_path / "sheet"
    run = _cli("answer-sheet", SPATIAL, "--out", sheet)
    assert run.returncode == 0, run.stderr
    text = (tmp_path / "sheet.yaml").read_text()
    assert "lambda of cost A (joint), 3 entries" in text
    values = solved.assignment.values
    joint = solved.solutions["joint"]
    tau = _numbers(joint.tau, values)
    tau[1] = round(tau[1] + 1, 4)
    for item, answer in (("qdd/joint", _numbers(joint.qdd, values)),
                         ("lambda/joint", _numbers(joint.lam, values)), ("tau/joint", tau)):
        text = text.replace(f"  {item}:", f"  {item}: {answer}", 1)
    klass = tmp_path / "class"
    klass.mkdir()
    (klass / "bob.yaml").write_text(text)
    claims, _ = _claims(solved, tmp_path)
    (klass / "alice.yaml").write_text(claims.read_text())
    run = _cli("grade", klass, "--assignment", SPATIAL, "--out", tmp_path / "graded",
               "--random-cases", "5")
    assert run.returncode == 0, run.stderr
    grades = {r["id"]: r for r in csv.DictReader((tmp_path / "graded" / "grades.csv").open())}
    bob, alice = grades["bob"], grades["alice"]
    assert (bob["qdd/joint"], bob["lambda/joint"], bob["tau/joint"]) == \
        ("correct", "correct", "wrong")
    assert (alice["qdd/joint"], alice["tau/joint"], alice["tau/torque"], alice["g_general"]) == \
        ("correct", "correct", "wrong", "wrong")


def test_a_write_up_on_a_spatial_arm_is_read_into_claims(solved, tmp_path):
    values = solved.assignment.values
    qdd = ", ".join(f"{x}" for x in _numbers(solved.solutions["joint"].qdd, values))
    write_up = tmp_path / "carol.md"
    write_up.write_text("# Method\n\n"
                        "$$\\ddot q = W^{-1} J^T \\lambda$$\n\n"
                        "# Cost A\n\n"
                        f"With $W = I$: $\\ddot q = ({qdd})^T$.\n")
    out = tmp_path / "carol.yaml"
    run = _cli("claims", "extract", write_up, "--assignment", SPATIAL, "--out", out)
    assert run.returncode == 0, run.stderr
    claims = yaml.safe_load(out.read_text())["claims"]
    value = next(c for c in claims if c.get("quantity") == "qdd")
    assert value["cost"] == "joint"
    formula = next(c for c in claims if c.get("kind") == "formula")
    shapes = {k: v["shape"] for k, v in formula["context"]["symbols"].items()}
    assert shapes["J"] == [3, 4] and shapes["\\lambda"] == [3, 1] and shapes["\\ddot{p}"] == [3, 1]
