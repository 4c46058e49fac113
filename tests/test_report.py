"""The homework end to end: the tables in the PDF carry the computed values; failures lose nothing."""
import contextlib
import json
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from pypdf import PdfReader

from derivations import cli
from derivations.compute import Options, compute
from derivations.pipeline import ReportOptions, build, report_only
from derivations.errors import InputError
from derivations.notation import number
from derivations.spec.assignment import load
from tests.conftest import HANG, LATEX, MOVING, ROOT, TWO_LINK, requires


def pdf_text(path: Path) -> str:
    text = "\n".join(page.extract_text() for page in PdfReader(path).pages)
    return text.replace("\u2212", "-")


def test_every_output_exists(homework_report):
    for name in ("homework.md", "homework.pdf", "homework.html", "homework.tex", "results.json"):
        assert (homework_report / name).stat().st_size > 1000, name


def test_pdf_tables_show_the_computed_values(homework_report):
    results = json.loads((homework_report / "results.json").read_text())
    text = pdf_text(homework_report / "homework.pdf")
    assert "Joint accelerations" in text and "Joint torques" in text
    for cid, s in results["solutions"].items():
        for key in ("qdd", "tau"):
            for entry in s[key]:
                assert number(entry["value"]) in text, (cid, key, entry["value"])


def test_markdown_numbers_come_from_the_results(homework_report):
    """Change a value in results.json and the rendered table changes with it."""
    results = json.loads((homework_report / "results.json").read_text())
    results["solutions"]["joint"]["tau"][0]["value"] = 123.456
    from derivations.report import context
    from derivations.report.render import render
    ctx = context.report_context(results, provenance={k: "x" for k in (
        "assignment", "assignment_sha256", "code_version", "build_date", "sympy", "pandoc",
        "typst")}, figures={k: f"{k}.svg" for k in ("arm", "qdd", "tau", "motion_qd", "motion_tau",
                                                  "motion_error", "motion_poses")})
    assert "123.5" in render(ctx, name="homework")


def test_figures_are_vector_files(homework_report):
    for name in ("arm", "qdd", "tau"):
        svg = homework_report / "figures" / f"{name}.svg"
        assert svg.stat().st_size > 5000
        assert ET.parse(svg).getroot().tag.endswith("svg")
        assert (homework_report / "figures" / f"{name}.pdf").read_bytes().startswith(b"%PDF")


def test_equations_carry_ids(homework_report):
    md = (homework_report / "homework.md").read_text()
    assert md.count("$$]{#eq:") == md.count("[$$") > 20
    for cid in ("joint", "absolute", "inertia", "torque"):
        assert f"{{#eq:solutions.{cid}.qdd}}" in md


@requires(*LATEX)
def test_tex_compiles_with_xelatex(homework_report, tmp_path):
    shutil.copytree(homework_report / "figures", tmp_path / "figures")
    shutil.copy(homework_report / "homework.tex", tmp_path)
    done = subprocess.run(["xelatex", "-interaction=nonstopmode", "-halt-on-error", "homework.tex"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=HANG)
    assert done.returncode == 0, done.stdout[-3000:]
    assert (tmp_path / "homework.pdf").stat().st_size > 10000


def _copy_templates(tmp_path: Path) -> Path:
    root = tmp_path / "templates"
    shutil.copytree(ROOT / "templates", root)
    return root


def test_template_error_names_file_and_line(homework_report, tmp_path):
    root = _copy_templates(tmp_path)
    (root / "en" / "summary.md.j2").write_text("# Summary\n\nline two\n<< no_such_name >>\n")
    with pytest.raises(InputError) as info:
        report_only(homework_report / "results.json", tmp_path / "out",
                    ReportOptions(templates=root), log=lambda *_: None)
    message = str(info.value)
    assert "en/summary.md.j2:4" in message and "no_such_name" in message
    assert "accepted: the context's names" in message


def test_failed_build_keeps_the_previous_report(homework_report, tmp_path):
    out = tmp_path / "homework"
    shutil.copytree(homework_report, out)
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    root = _copy_templates(tmp_path)
    (root / "en" / "costs.md.j2").write_text("<% for %>\n")
    with pytest.raises(InputError, match="costs.md.j2:1"):
        report_only(out / "results.json", out, ReportOptions(templates=root),
                    log=lambda *_: None)
    after = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert after == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no staging left


def test_motion_section_shows_each_cost_verdict(homework_report):
    results = json.loads((homework_report / "results.json").read_text())
    summary = results["trajectory"]["summary"]
    md = (homework_report / "homework.md").read_text()
    section = md[md.index("# Along a whole motion"):]
    letters = {c: chr(ord("A") + i) for i, c in enumerate(results["cost_order"])}
    for cid, s in summary.items():
        row = next(line for line in section.splitlines()
                   if line.startswith(f"| $H_{{{letters[cid]}}}$ |"))
        assert f"| {s['verdict']}" in row, row
        assert number(s["max_joint_speed"], 3) in row
    for name in ("motion-qd", "motion-tau", "motion-error", "motion-poses"):
        assert (homework_report / "figures" / f"{name}.svg").stat().st_size > 5000


def test_a_path_out_of_reach_is_refused_with_its_line(write_yaml, tmp_path, capsys):
    text = (ROOT / "data" / "homework.yaml").read_text().replace("radius: 0.3", "radius: 3")
    path = write_yaml(text)
    assert cli.main(["results", str(path), "--out", str(tmp_path / "out"),
                     "--random-cases", "-1"]) == 2
    err = capsys.readouterr().err
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "radius: 3" in t)
    assert f"{path}:{line}: trajectory.path" in err or f"{path}:" in err
    assert "workspace" in err or "reach" in err
    assert not (tmp_path / "out" / "results.json").exists()


def _build(assignment: Path, out: Path) -> None:
    """The results with the assignment's own checks only, and the PDF."""
    with contextlib.chdir(ROOT):
        build(assignment, out, Options(random_cases=0), ReportOptions(formats=("pdf",)),
              log=lambda line: None)


def test_two_link_report_says_the_costs_agree(builds):
    out = builds(TWO_LINK, formats=("pdf",))
    md = (out / "two_link.md").read_text()
    assert "not redundant" in md and "every cost gives the same" in md


def test_symbolic_parameters_give_expressions_and_placeholder_figures(write_yaml, tmp_path):
    text = (ROOT / "data" / "homework.yaml").read_text()
    text = text.replace("m: {value: 1.0, unit: kg, description: link mass}", "m: {unit: kg}")
    text = text[:text.index("# A whole motion")]  # a motion needs numbers
    out = tmp_path / "symbolic"
    _build(write_yaml(text), out)
    md = (out / "homework.md").read_text()
    assert "| $m$ | symbolic |" in md  # the parameter table says m has no value
    assert "\\frac{\\sqrt{2} l m \\left(27 g - 1\\right)}{12}" in md  # τ keeps m
    assert 'id="placeholder"' in (out / "figures" / "tau.svg").read_text()  # τ needs m
    assert 'id="placeholder"' not in (out / "figures" / "qdd.svg").read_text()  # q̈ does not


def test_a_report_with_no_cost_solved_says_so_and_names_what_lacks_a_value(write_yaml, tmp_path,
                                                                          monkeypatch):
    """Every closed form past the size bounds (made tiny here) and the mass without a value to
    fall back on: each cost's section names m as what to give a value to, and the summary has
    no tables or bar charts of nothing."""
    from derivations.symbolic import solutions
    monkeypatch.setattr(solutions, "DENOMINATOR_TERMS", 0)
    monkeypatch.setattr(solutions, "TERM_BUDGET", 0)
    text = (ROOT / "data" / "homework.yaml").read_text()
    text = text.replace("m: {value: 1.0, unit: kg, description: link mass}", "m: {unit: kg}")
    text = text[:text.index("# A whole motion")]  # a motion needs numbers
    out = tmp_path / "unsolved"
    _build(write_yaml(text), out)
    md = (out / "homework.md").read_text()
    summary = md[md.index("# The costs compared"):]
    assert "No cost could be solved" in summary and "tbl:qdd" not in summary
    assert "fig:qdd" not in md and not (out / "figures" / "qdd.svg").exists()
    sections = md.split("## Cost $H_")[1:]
    assert sections
    for section in sections:
        said = " ".join(section[:section.index("to see it as numbers")].split())
        assert "and $m$ has no value to compute it at; give it a value" in said, said


def test_a_near_singular_pose_is_warned_about(write_yaml, capsys):
    text = TWO_LINK.read_text().replace("q: [pi/6, pi/3]", "q: [pi/6, 1/2000]")
    compute(load(write_yaml(text)), Options(random_cases=0), log=lambda line: None)
    assert "close to singular: cond(J) = " in capsys.readouterr().err


def test_figures_are_reused_only_while_their_inputs_are_unchanged(builds, tmp_path):
    out = tmp_path / "homework_moving"  # three figures to redraw; the homework has seven
    shutil.copytree(builds(MOVING, random_cases=10), out)
    lines: list[str] = []
    text_only = ReportOptions(formats=("tex",))  # the figures are drawn for any format
    report_only(out / "results.json", out, text_only, log=lines.append)
    assert any("reused" in line for line in lines if line.startswith("figures"))
    results = json.loads((out / "results.json").read_text())
    results["solutions"]["joint"]["tau"][0]["value"] += 1.0  # the bars must be redrawn
    (out / "results.json").write_text(json.dumps(results))
    before = (out / "figures" / "tau.svg").read_bytes()
    lines.clear()
    report_only(out / "results.json", out, text_only, log=lines.append)
    assert not any("reused" in line for line in lines)
    assert (out / "figures" / "tau.svg").read_bytes() != before


def test_units_are_typeset(homework_report):
    """The assignment writes m/s^2; the parameter table prints m/s²."""
    md = (homework_report / "homework.md").read_text()
    assert "| 9.81 | m/s² |" in md and "m/s^2" not in md


def test_unit_notation():
    import doctest
    from derivations import notation
    assert notation.unit("kg*m^2/s^-2") == "kg·m²/s⁻²"
    outcome = doctest.testmod(notation)
    assert outcome.attempted > 0 and outcome.failed == 0
