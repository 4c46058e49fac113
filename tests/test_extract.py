"""claims extract: the display equations of a submission matched to the computed quantities; on
the homework's submission, q̈ and τ of all four costs and M, g, as the hand transcription has
them judged."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest
import yaml

from derivations import cli
from derivations.claims import judge
from derivations.errors import InputError
from derivations.extract import extract, find_equations, relations, repair

ROOT = Path(__file__).resolve().parents[1]
HOMEWORK = ROOT / "data" / "homework.yaml"
SEED = Path("/work/shared/seed/000_16a43682546cca11.txt")
TRANSCRIBED = {c["id"]: c for c in yaml.safe_load(
    (ROOT / "data" / "homework_claims.yaml").read_text(encoding="utf-8"))["claims"]}
# The hand transcription's ids of the values the extractor must find.
WANTED = {("qdd", "joint"): "A.qdd", ("tau", "joint"): "A.tau",
          ("qdd", "absolute"): "B.qdd", ("tau", "absolute"): "B.tau",
          ("qdd", "inertia"): "C.qdd", ("tau", "inertia"): "C.tau",
          ("qdd", "torque"): "D.qdd", ("tau", "torque"): "D.tau",
          ("M_general", None): "model.M", ("g_general", None): "model.g"}


@pytest.fixture(scope="module")
def seed_draft(tmp_path_factory):
    if not SEED.is_file():
        pytest.skip(f"the homework's submission {SEED} is not on this machine")
    out = tmp_path_factory.mktemp("extract") / "draft.yaml"
    text = extract(SEED, HOMEWORK, out)
    return out, text, yaml.safe_load(text)


def test_the_homeworks_qdd_and_tau_of_every_cost_and_M_and_g_are_found(seed_draft):
    _, _, data = seed_draft
    found = {(c["quantity"], c.get("cost")): c for c in data["claims"] if "quantity" in c}
    assert set(WANTED) <= set(found)
    assert data["symbols"] == {"L": "l"}  # the submission writes L for l
    assert set(found[("M_general", None)]["where"]) == {"sigma_1", "sigma_2"}


def test_values_that_are_wrong_are_matched_by_position_and_marked(seed_draft):
    _, _, data = seed_draft
    notes = {(c["quantity"], c.get("cost")): c["note"] for c in data["claims"] if "quantity" in c}
    for key in (("tau", "absolute"), ("tau", "inertia")):
        assert "matched by position" in notes[key] and "not by value" in notes[key]
    for key in set(WANTED) - {("tau", "absolute"), ("tau", "inertia")}:
        assert "matched by value" in notes[key], key
    assert "without its denominator" in notes[("tau", "absolute")]


def test_the_draft_is_a_claims_file_judged_as_the_hand_transcription(seed_draft):
    path, _, data = seed_draft
    ours = {(v.quantity, v.cost): v for v in judge(path).verdicts}
    theirs_path = path.with_name("transcribed.yaml")
    theirs_path.write_text(yaml.safe_dump({
        "assignment": str(HOMEWORK), "symbols": {"L": "l", "ddq_1": "qdd_1"},
        "claims": [TRANSCRIBED[cid] for cid in WANTED.values()]}, allow_unicode=True))
    theirs = {(v.quantity, v.cost): v for v in judge(theirs_path).verdicts}
    for key in WANTED:
        assert ours[key].verdict == theirs[key].verdict, key
        assert ours[key].diagnosis == theirs[key].diagnosis, key
    assert {k for k, v in ours.items() if v.verdict == "wrong"} == {("tau", "absolute"),
                                                                     ("tau", "inertia")}


def test_unmatched_equations_are_listed_not_guessed(seed_draft):
    _, text, data = seed_draft
    listed = text.split("matched to no computed quantity")[1]
    assert r"\dot{p} = J\dot{q}" in listed and "W = A^T A" in listed
    values = [c for c in data["claims"] if c.get("kind") != "formula"]
    assert len(values) == 11  # the ten wanted and τ(q̈); no formula made a value


def test_the_method_formulas_are_found_and_judged_as_formulas(seed_draft):
    """The torque cost's formulas, read in the problem sheet's symbols with the submission's
    own Lagrangian and its W = HᵀH: the multiplier's missing inverse is found."""
    path, _, data = seed_draft
    formulas = {c["id"]: c for c in data["claims"] if c.get("kind") == "formula"}
    assert len(formulas) >= 5
    verdicts = {v.id: v for v in judge(path).verdicts if v.kind == "formula"}
    wrong = [v for v in verdicts.values() if v.verdict == "wrong"]
    assert len(wrong) == 1 and wrong[0].notes == ("missing_inverse",)
    assert formulas[wrong[0].id]["lhs"] == r"\lambda"


WRITEUP = ROOT / "tests" / "fixtures" / "writeup_four_link.md"
FOUR = ROOT / "data" / "four_link.yaml"
# The 17 values the write-up states, and the 2 it gets wrong (a sign; λ_D is right in its own
# convention, without the ½).
WRITEUP_VALUES = {("p", None), ("J", None), ("M", None), ("g", None), ("cost", "joint"),
                  *((q, c) for c in ("joint", "absolute", "inertia", "torque")
                    for q in ("qdd", "lambda", "tau"))}


def test_the_methods_formulas_without_a_lagrangian_are_judged_at_the_methods(tmp_path):
    """A write-up that states q̈ = W⁻¹Jᵀλ and λ = (JW⁻¹Jᵀ)⁻¹p̈ without writing a Lagrangian:
    both hold at the stationary point of the method's ½q̈ᵀWq̈ + λᵀ(p̈ − Jq̈), whose λ is the
    answer key's; the other sign and a missing inverse do not."""
    from derivations.claims import judge_json
    from derivations.spec.assignment import load
    from derivations.symbolic.derivation import derivation
    write_up = tmp_path / "steps.md"
    write_up.write_text("# Method\n\n"
                        "$$\\ddot q = W^{-1} J^T \\lambda$$\n\n"
                        "$$\\lambda = (J W^{-1} J^T)^{-1} \\ddot p$$\n\n"
                        "$$\\ddot q = -W^{-1} J^T \\lambda$$\n\n"
                        "$$\\ddot q = W J^T \\lambda$$\n")
    out = tmp_path / "steps.yaml"
    data = yaml.safe_load(extract(write_up, FOUR, out))
    formulas = [c for c in data["claims"] if c.get("kind") == "formula"]
    assert [(c["lhs"], c["rhs"]) for c in formulas] == [
        ("\\ddot q", "W^{-1} J^T \\lambda"), ("\\lambda", "(J W^{-1} J^T)^{-1} \\ddot p"),
        ("\\ddot q", "-W^{-1} J^T \\lambda"), ("\\ddot q", "W J^T \\lambda")]
    verdicts = [v["verdict"] for v in judge_json(out, derivation(load(FOUR)))
                if v["id"].startswith("method.")]
    assert verdicts == ["correct", "correct", "wrong", "wrong"]


def test_a_students_markdown_write_up(tmp_path):
    """Subscripted names (\\tau_A, \\lambda_D), inline tuples, two equations on a line, values
    to five figures, units: at least 15 of its 17 values found, and the method's formulas."""
    out = tmp_path / "draft.yaml"
    data = yaml.safe_load(extract(WRITEUP, FOUR, out))
    values = {(c["quantity"], c.get("cost")): c for c in data["claims"] if "quantity" in c}
    assert len(set(values) & WRITEUP_VALUES) >= 15, sorted(WRITEUP_VALUES - set(values))
    assert len(set(values) & WRITEUP_VALUES) == 17
    assert "matched by name" in values[("tau", "inertia")]["note"]   # its sign slip
    verdicts = {(v.quantity, v.cost): v for v in judge(out).verdicts if v.kind == "value"}
    assert [k for k, v in verdicts.items() if v.verdict != "correct"] == [("tau", "inertia")]
    assert verdicts[("tau", "inertia")].notes == ("sign",)
    formulas = [v for v in judge(out).verdicts if v.kind == "formula"]
    assert len(formulas) == 4 and all(v.verdict == "correct" for v in formulas)


def test_a_markdown_submission_with_headings_and_an_aligned_block(tmp_path, homework_tau):
    sub = tmp_path / "answer.md"
    sub.write_text(textwrap.dedent(rf"""
        # Cost A

        Inline $x = 1$ is not a display.

        $$\begin{{aligned}} \ddot{{q}} &= \begin{{pmatrix}} 1 \\ 2 \\ 3 \end{{pmatrix}} \\
        \tau &= {homework_tau} \end{{aligned}}$$

        # Cost D

        \[ \lambda = \begin{{pmatrix}} 1 \\ 2 \end{{pmatrix}} \]
        """))
    data = yaml.safe_load(extract(sub, HOMEWORK))
    got = {(c["quantity"], c.get("cost")): c["note"] for c in data["claims"]}
    assert "matched by value" in got[("tau", "joint")]
    assert "matched by position" in got[("qdd", "joint")]
    assert "matched by position" in got[("lambda", "torque")]
    assert data["claims"][0]["section"] == "Cost A"


@pytest.fixture
def homework_tau():
    from derivations.notation import latex
    from derivations.spec.assignment import load
    from derivations.symbolic.derivation import derivation
    return latex(derivation(load(HOMEWORK)).solutions["joint"].tau)


def test_repairs_of_the_homeworks_export():
    text, notes = repair("\\left(egin{array}{c} L\\,m \\ \\hline 12 \\ \\hline g \\ \\hline 6 "
                         "\\end{array}\night)")
    assert text == r"\left(\begin{array}{c}\frac{L\,m}{12} \\ \frac{g}{6}\end{array}\right)"
    assert notes == ["fractions broken into \\hline-ruled rows read as \\frac"]
    assert repair(r"rac{a}{b} + rac{c} \end{pmatrix}")[0] == r"\frac{a}{b} + {c} \end{pmatrix}"


def test_relations_split_at_row_breaks_outside_environments():
    assert relations(r"a = \begin{pmatrix} 1 \\ 2 \end{pmatrix} \\ b &= 3") == [
        r"a = \begin{pmatrix} 1 \\ 2 \end{pmatrix}", "b = 3"]


def test_equations_alone_on_their_lines_and_their_sections():
    eqs = find_equations("1.\n\n$$a = 1$$\n\n text $b = 2$ text\n\n $c = 3$\n\n2. next\n$$d$$\n")
    assert [(e.line, e.section, e.text) for e in eqs] == [  # inline: when it states a = …
        (3, "1.", "a = 1"), (5, "1.", "b = 2"), (7, "1.", "c = 3"), (10, "2. next", "d")]


def test_extract_on_the_command_line(tmp_path, capsys):
    sub = tmp_path / "answer.txt"
    sub.write_text("$$\\ddot{q} = \\begin{pmatrix} 1 \\\\ 2 \\\\ 3 \\end{pmatrix}$$\n")
    assert cli.main(["claims", "extract", str(sub), "--assignment", str(HOMEWORK)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# Draft claims extracted from answer.txt")
    assert "matched to no computed quantity" in out  # no section names a cost: not guessed
    bad = tmp_path / "answer.docx"
    bad.write_text("x")
    with pytest.raises(InputError, match="Markdown, LaTeX or plain text"):
        extract(bad, HOMEWORK)
