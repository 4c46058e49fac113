"""Grading a class: `python -m derivations grade <folder> --assignment <file> --out <dir>
[--rubric <file>] [--roster roster.csv] [--overrides <file>] [--export canvas,moodle,...]`.

The instructor's answer key decides: the class's assignment (`--assignment`, or the rubric's
`assignment:`: an assignment file, or a variants' index.csv), the graded items with their
points, tolerance and partial credit (`--rubric`, else the default key: key.py), and the
verdicts of statements (the rubric's accepted answers, or a person's, overrides.yaml). Every
submission of the folder (`<student>.yaml`) is read, matched to the key's items by what its
claims state and judged against its assignment or variant, each derived and checked once; then

* `<dir>/grades.csv` (gradebook.py): a row per student, the key's items as columns, the key's
  maximum for everyone, `percent` and `needs_review`;
* `<dir>/<id>/<id>.pdf` and `.html` (and the `.md` they are made from): the student's
  corrected report: the grade, the points of each item, what was not graded as the file asked
  (another assignment, its own tolerance, its own verdicts), the corrections, the answers;
* `<dir>/summary.md`, `.pdf`, `.html`: the cohort: the score distribution, per item how many got
  it right and the most common diagnoses, with figures; what to review, what was not graded;
* `<dir>/canvas.csv`, `moodle.csv`, `prairielearn.csv` as `--export` asks.

Only regular files with one name are graded (`intake.py`: claims files, answer sheets and
write-ups), each as the roster's student it names or as the student of its stem; the other
entries are skipped and listed. A file that cannot be graded (it cannot be read, its variant
cannot, its name is taken, its judging fails or takes too long, its corrected report cannot be
made) is that student's error row, listed with its error, and does not stop the others; the
command then exits 2, after writing everything else. Everything is built in a staging folder
and moved into place at once, like a report; an `overrides.yaml` left in `<dir>` is kept
there, and applied by every later grading into `<dir>`.
"""
from __future__ import annotations

import dataclasses
import multiprocessing
import shutil
import sys
from concurrent.futures import ProcessPoolExecutor
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .. import budget
from ..errors import InputError
from ..files import MARKER, MARKER_TEXT, check_target, replace_dir, staging_folder
from ..paths import TEMPLATES
from ..report import publish
from ..report.context import report_context
from ..report.edition import provenance
from ..report.figure_set import cjk_fonts
from ..report.figures import fallback_fonts
from ..report.markup import code as code_span
from ..report.markup import plain, text
from ..report.render import render
from .answers import MISSING, REVIEW, Notice, mark
from .cohort import Graded, score, statistics_of
from .documents import Document, publish_all
from .figures import claims_figure, scores_figure
from .gradebook import EXPORTS, export, grades_csv, points_text, review
from .intake import (WHY, Skipped, Submission, entries, intake, kind_of, output_error,
                     printable, read_claims, read_write_up)
from .key import AnswerKey
from .overrides import FILE as OVERRIDES
from .overrides import read_overrides
from .problems import VARIANTS, Problem, Problems, Shown
from .roster import Student, assign, read_roster
from .rubric import Rubric, read_rubric

__all__ = ["grade", "submissions", "Problem", "GRADES", "SUMMARY", "VARIANTS", "RESERVED"]

GRADES = "grades.csv"
SUMMARY = "summary"
GRADED_TEMPLATE = "graded.md.j2"
SUMMARY_TEMPLATE = "grade_summary.md.j2"
FORMATS = ("pdf", "html")
# What the output folder holds besides the students' folders: no student takes these names.
RESERVED = {GRADES, *(f"{SUMMARY}.{f}" for f in ("md", *FORMATS)), "figures", VARIANTS,
            ".figures", MARKER, OVERRIDES, *(f"{kind}.csv" for kind in EXPORTS)}
# Seconds the judging of one file may take (the homework's 50 claims take about 5): a safety
# net under the bounds of the file (its size, its number of claims) and of each claim.
STUDENT_SECONDS = 600
WORDS = {  # the summary figures' words, per edition
    "en": {"points": "points", "submissions": "submissions", "correct": "correct",
           "wrong": "wrong", "unparsed": "not read", "missing": "missing"},
    "zh": {"points": "得分", "submissions": "份数", "correct": "正确", "wrong": "错误",
           "unparsed": "未能读取", "missing": "缺失"},
}
ASSIGNMENT_ACCEPTED = ("--assignment <the class's assignment file, or the index.csv of its "
                       "variants>, or a rubric with assignment:")

Log = Callable[[str], None]


def submissions(folder: Path, out: Path | None = None) -> tuple[list[Submission], list[Skipped]]:
    """The submissions of a folder (claims files and answer sheets *.yaml, *.yml; answer
    sheets and write-ups *.md, *.markdown, *.txt, *.tex), by name, each as its student or that
    student's error row, and the entries skipped (links, FIFOs, folders, hidden files: intake);
    `out` is the output folder, whose entries a student's name may not take."""
    folder = Path(folder)
    accepted = ("a folder of submissions (regular files): claims files or answer sheets "
                "<student>.yaml, answer sheets or write-ups <student>.md, .txt or .tex")
    if not folder.is_dir():
        raise InputError("not a folder", file=str(folder), accepted=accepted)
    found, skipped = intake(folder, Path(out) if out is not None else None, RESERVED)
    if not found:
        raise InputError("no submissions (no claims files *.yaml, no answer sheets or "
                         "write-ups *.md, *.txt, *.tex)" + "".join(
                             f"; skipped {s.name}: {WHY['en'][s.why]}" for s in skipped),
                         file=str(folder), accepted=accepted)
    return found, skipped


def grade(folder: Path, out: Path, *, assignment: Path | None = None,
          rubric: Path | None = None, roster: Path | None = None,
          overrides: Path | None = None, exports: tuple[str, ...] = (), edition: str = "en",
          random_cases: int = 200, jobs: int = 2, formats: tuple[str, ...] = FORMATS,
          log: Log = print) -> int:
    """Grade every submission of `folder` into `out`; 0, or 2 when some file could not be
    graded or was skipped (everything else is written)."""
    start = time.perf_counter()
    out = Path(out)
    check_target(out)
    if any(f not in FORMATS for f in formats):
        raise InputError(f"unknown format {next(f for f in formats if f not in FORMATS)!r}",
                         key="--formats", accepted="pdf, html (or none: the Markdown only)")
    if "pdf" in formats and edition == "zh":
        publish.find_cjk_fonts()
    for kind in exports:
        if kind not in EXPORTS:
            raise InputError(f"unknown export {kind!r}", key="--export",
                             accepted=", ".join(EXPORTS))
    scheme = read_rubric(rubric) if rubric is not None else Rubric()
    class_path = Path(assignment) if assignment is not None else scheme.assignment
    if class_path is None:
        raise InputError("no assignment for the class: the answer key is the instructor's, "
                         "never a submission's", key="--assignment",
                         accepted=ASSIGNMENT_ACCEPTED)
    students = read_roster(roster) if roster is not None else None
    found, skipped = submissions(folder, out)
    with staging_folder(out) as staging:
        problems = Problems(class_path, staging, out, random_cases=random_cases,
                            edition=edition, log=log)
        key = scheme.key(problems.costs)
        by_hand, _ = _overrides(overrides, out, key)
        pairs = [(student, sub, students is not None and student is None)
                 for student, sub in _class(found, students, out)]
        graded = _grade_all(pairs, problems, key, by_hand, jobs, log)
        unknown = sorted(set(by_hand) - {g.id for g in graded})
        if unknown:
            raise InputError(f"overrides for {unknown[0]!r}, who is not in the class",
                             file=str(overrides or out / OVERRIDES), key="student",
                             accepted="the roster's ids (or the submissions' file stems): "
                                      + ", ".join(g.id for g in graded))
        t = time.perf_counter()
        failed = _reports(graded, problems, staging, key, edition, jobs, formats)
        graded = _without_reports(graded, failed, staging)
        log(f"reports {time.perf_counter() - t:6.2f} s  {sum(g.graded for g in graded)} "
            "corrected reports")
        (staging / GRADES).write_text(grades_csv(graded, key), encoding="utf-8")
        for kind in exports:
            (staging / f"{kind}.csv").write_text(
                export(kind, graded, key, problems.title, edition), encoding="utf-8")
        first = next((g.variant for g in graded if g.graded), None)
        _summary(graded, key, problems.shown(first) if any(g.graded for g in graded)
                 else None, problems, staging, edition, skipped, formats)
        shutil.rmtree(staging / ".figures", ignore_errors=True)  # copied into each report
        replace_dir(staging, out.resolve())
    bad = [g for g in graded if g.error is not None]
    for g in bad:
        print(f"error: {g.error}", file=sys.stderr)
    for s in skipped:
        print(f"skipped: {printable(str(Path(folder)))}/{s.name}: {WHY['en'][s.why]}",
              file=sys.stderr)
    log(f"graded  {time.perf_counter() - start:6.2f} s  {sum(g.graded for g in graded)} of "
        f"{len(graded)} students: {out / GRADES}, {out / SUMMARY}.pdf"
        + (f"; {len(skipped)} files skipped" if skipped else ""))
    return 2 if bad or skipped else 0


def _overrides(path: Path | None, out: Path, key: AnswerKey):
    """The overrides of --overrides, else of the overrides.yaml a person left in <out>."""
    if path is None and (out / OVERRIDES).is_file():
        path = out / OVERRIDES
    return read_overrides(path, key) if path is not None else ({}, {})


def _class(found: list[Submission], students: list[Student] | None, out: Path
           ) -> list[tuple[Student | None, Submission | None]]:
    """(student, submission) pairs: each roster student with their file (or none), then the
    files that are no one's; without a roster, every file on its own. Two files of one roster
    student (ann.yaml and ann@uni.edu.md) are both that student's error rows, as two files of
    one stem are (intake); so is a file of a student whose id the output folder cannot take."""
    if students is None:
        return [(None, sub) for sub in found]
    by_path = {sub.path: sub for sub in found}
    mine, strays = assign([sub.path for sub in found], students)
    names = entries(out)
    pairs: list[tuple[Student | None, Submission | None]] = []
    for s in students:
        files = [by_path[p] for p in mine[s.id]]
        if not files:
            pairs.append((s, None))
            continue
        error = output_error(s.id, out, names, RESERVED)
        for sub in files:
            if sub.error is None and len(files) > 1:
                others = ", ".join(f.path.name for f in files if f is not sub)
                sub = dataclasses.replace(sub, error=f"this file and {others} are the "
                                          f"files of one student, the roster's {s.id!r}: "
                                          "keep one of them")
            elif sub.error is None and error is not None:
                sub = dataclasses.replace(sub, error=f"{error}: change the roster's id")
            pairs.append((s, sub))
    return pairs + [(None, by_path[p]) for p in strays]


_WORK: tuple = ()   # what forked graders share: (pairs, problems, key, overrides, log)


def _grade_all(pairs: list, problems: Problems, key: AnswerKey, by_hand: dict, jobs: int,
               log: Log) -> list[Graded]:
    """Every student's row, in the pairs' order. A class of variants is graded `jobs`
    processes at a time, each taking whole variants (each one's problem is read once)."""
    global _WORK
    variants = {student.variant if student else None for student, _, _ in pairs}
    if problems.index is None or jobs <= 1 or len(variants) <= 1:
        return [_grade_one(sub, student, problems, key, by_hand, log, stray=stray)
                for student, sub, stray in pairs]
    groups: dict = {}
    for k, (student, _, _) in enumerate(pairs):
        groups.setdefault(student.variant if student else None, []).append(k)
    chunks = [[] for _ in range(jobs)]
    for n, members in enumerate(sorted(groups.values(), key=len, reverse=True)):
        min(chunks, key=len).extend(members)
    _WORK = (pairs, problems, key, by_hand, log)
    try:
        context = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=jobs, mp_context=context) as pool:
            done = {}
            for part in pool.map(_grade_chunk, [c for c in chunks if c]):
                done.update(part)
    finally:
        _WORK = ()
    return [done[k] for k in range(len(pairs))]


def _grade_chunk(indices: list[int]) -> dict[int, Graded]:
    pairs, problems, key, by_hand, log = _WORK
    return {k: _grade_one(pairs[k][1], pairs[k][0], problems, key, by_hand, log,
                          stray=pairs[k][2]) for k in indices}


def _grade_one(sub: Submission | None, student: Student | None, problems: Problems,
               key: AnswerKey, by_hand: dict, log: Log, *, stray: bool = False) -> Graded:
    """One student's row: graded, or why not. Whatever goes wrong with one file (a bad name,
    a bad file, its judging past STUDENT_SECONDS, a failure of this tool on it) is that
    student's error row, and the others are graded."""
    sid = student.id if student is not None else sub.student
    shown = student.shown if student is not None else sub.student
    row = dict(student.row) if student is not None else {}
    variant = student.variant if student is not None else None
    if sub is None:
        return Graded(shown, sid, "", key.maximum, variant, roster=row)
    error = sub.error
    if error is None:
        try:
            read = ()
            if kind_of(sub.path) == "write_up":   # read in the symbols of the student's problem
                problem = problems.get(variant, source=sub.source)
                with budget.limit(STUDENT_SECONDS):
                    claims, read = read_write_up(sub.path, problem.results.derivation,
                                                 sub.source)
                    marked = mark(claims, key, problem.results.derivation, problem.reference,
                                  assignment_names=(), variant=variant)
            else:
                claims = read_claims(sub.path, problems.base.robot.dof, len(problems.base.pdd))
                variant = variant if student is not None else claims.variant
                problem = problems.get(variant, source=sub.source)
                with budget.limit(STUDENT_SECONDS):
                    marked = mark(claims, key, problem.results.derivation, problem.reference,
                                  assignment_names=problems.names, variant=variant)
            marked = dataclasses.replace(marked, notices=read + marked.notices)
        except InputError as exc:
            error = str(exc)
        except budget.OutOfTime:
            error = (f"{sub.source}: not judged within {STUDENT_SECONDS} s (accepted: a file "
                     "whose claims are judged within that time)")
        except Exception as exc:  # noqa: BLE001 (a failure of this tool on this one file)
            error = f"{sub.source}: this tool failed on the file: {type(exc).__name__}: {exc}"
    else:
        error = f"{sub.source}: {error}"
    if error is not None:
        error = printable(" ".join(error.split()))[:2000]
        log(f"error            {sid}: {error}")
        return Graded(shown, sid, sub.source, key.maximum, variant, error=error, roster=row)
    g = score(shown, sid, sub.source, marked, key, variant=variant,
              overrides=by_hand.get(sid), roster=row)
    if stray:
        g = dataclasses.replace(g, notices=g.notices + (Notice("not_on_roster"),))
    log(f"judged  {marked.seconds:6.2f} s  {sid}: {points_text(g.points)} of "
        f"{points_text(key.maximum)}" + (f"  (to review: {review(g)})" if g.needs_review
                                         else ""))
    return g


def _without_reports(graded: list[Graded], failed: dict[str, str], staging: Path
                     ) -> list[Graded]:
    """A submission whose corrected report could not be made is that student's error row (its
    words stay out of the summary, which would fail on them too); its folder goes."""
    out = []
    for g in graded:
        if g.graded and g.id in failed:
            shutil.rmtree(staging / g.id, ignore_errors=True)
            g = Graded(g.student, g.id, g.source, g.maximum, g.variant,
                       error=printable(" ".join(f"{g.source}: its corrected report could not "
                                                f"be made: {failed[g.id]}".split()))[:2000],
                       roster=g.roster)
        out.append(g)
    return out


# ---------------------------------------------------------------- the corrected reports

def _reports(graded: list[Graded], problems: Problems, staging: Path, key: AnswerKey,
             edition: str, jobs: int, formats: tuple[str, ...] = FORMATS) -> dict[str, str]:
    """Each graded submission's corrected report; the errors of those that could not be made."""
    failed: dict[str, str] = {}
    documents = []
    for g in graded:
        if not g.graded:
            continue
        shown = problems.shown(g.variant)
        try:
            documents.append(student_markdown(shown, g, [v.to_json() for v in g.verdicts],
                                              staging / g.id, key, edition))
        except InputError as exc:  # a template that does not render
            failed[g.id] = str(exc)
    if formats:
        failed.update(publish_all(documents, edition=edition, jobs=jobs, formats=formats))
    return failed


def student_markdown(problem: Shown, g: Graded, verdicts: list[dict], folder: Path,
                     key: AnswerKey, edition: str) -> Document:
    """<folder>/<id>.md (and its figures): the corrected report of one submission, to be
    published as <id>.pdf and .html."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / MARKER).write_text(MARKER_TEXT, encoding="utf-8")  # ours: the next run replaces it
    shutil.copytree(problem.figures, folder / "figures", dirs_exist_ok=True)
    data = {**problem.data, "claims": verdicts}
    prov = provenance(data)
    ctx = report_context(data, provenance=prov, figures=problem.figure_paths, edition=edition)
    ctx["grade"] = grade_context(g, key, ctx["title"], ctx["title_text"])
    for c in ctx["wrong_claims"]:  # no worked steps here to link a slip's step to
        if c.get("enters"):
            c["enters"] = {**c["enters"], "target": None}
    markdown = render(ctx, name=data["name"], edition=edition, entry=GRADED_TEMPLATE)
    md = folder / f"{g.id}.md"
    md.write_text(markdown, encoding="utf-8")
    return Document(md, g.id, _metadata(ctx["grade"]["title_text"], md, prov))


def grade_context(g: Graded, key: AnswerKey, title: str, title_text: str = "") -> dict[str, Any]:
    """What the corrected report says of the grade: the points of every item of the key, and
    what grading did not do as the submission asked; `title` is the report's title as
    Markdown, `title_text` as plain text (for the documents' metadata)."""
    rows = []
    for item in key.items:
        earned, possible = g.scores[item.name]
        v = g.answers.get(item.name)
        override = g.overridden.get(item.name)
        rows.append({"id": item.name, "claim": code_span(v.id) if v is not None else "",
                     "verdict": g.verdict(item.name), "points": points_text(earned),
                     "possible": points_text(possible),
                     "comment": text(override.comment) if override is not None else None,
                     "overridden": override is not None})
    notices = [{"kind": n.kind, **{k: code_span(v) if v else "" for k, v in n.args}}
               for n in g.notices]
    return {"title": f"{title} — {text(g.student)}",
            "title_text": f"{title_text} — {plain(g.student)}",
            "student": text(g.student), "id": code_span(g.id),
            "file": code_span(Path(g.source).name),
            "variant": text(g.variant) if g.variant else None,
            "points": points_text(g.points), "maximum": points_text(g.maximum),
            "percent": f"{g.percent:.0f}" if g.percent is not None else "",
            "rubric": code_span(Path(key.source).name) if key.source else None,
            "rows": rows, "notices": notices, "review": g.needs_review,
            "missing": [r["id"] for r in rows if r["verdict"] == MISSING],
            "by_hand": [r["id"] for r in rows if r["verdict"] == REVIEW and not r["overridden"]]}


def _metadata(title: str, md: Path, prov: dict[str, str]) -> dict[str, str]:
    return {"title": title, "source_sha256": publish.sha256_file(md),
            "assignment": f"{prov['assignment']} (sha256 {prov['assignment_sha256'][:12]})",
            "code_version": prov["code_version"], "build_date": prov["build_date"]}


# ---------------------------------------------------------------- the cohort's summary

def _summary(graded: list[Graded], key: AnswerKey, problem: Shown | None,
             problems: Problems, staging: Path, edition: str, skipped: list[Skipped],
             formats: tuple[str, ...] = FORMATS) -> None:
    """summary.md, .pdf, .html with its figures."""
    stats = statistics_of(graded, key, edition)
    words = WORDS[edition]
    figures = staging / "figures"
    bins = _bins(stats["distribution"])
    ids = key.names
    # the zh words in the Noto CJK font, as in the reports' figures (not boxes)
    with fallback_fonts(cjk_fonts() if edition != "en" else [], figure="the summary's figures"):
        scores_figure(bins, [b["count"] for b in stats["distribution"]], figures / "scores.svg",
                      xlabel=words["points"], ylabel=words["submissions"])
        if ids:
            claims_figure(ids, {verdict: [c[verdict] for c in stats["claims"]]
                                for verdict in ("correct", "wrong", "unparsed", "missing")},
                          figures / "claims.svg", xlabel=words["submissions"], labels=words)
    data = problem.data if problem is not None else None
    ctx = summary_context(stats, graded, problems, key, edition, skipped,
                          {"scores": "figures/scores.svg",
                           "claims": "figures/claims.svg" if ids else None})
    markdown = render(ctx, name=data["name"] if data else "grades", edition=edition,
                      root=TEMPLATES, entry=SUMMARY_TEMPLATE)
    md = staging / f"{SUMMARY}.md"
    md.write_text(markdown, encoding="utf-8")
    prov = provenance(data) if data else None
    meta = (_metadata(ctx["title_text"], md, prov) if prov else
            {"title": ctx["title_text"] or "grades", "source_sha256": publish.sha256_file(md),
             "assignment": "none", "code_version": "none", "build_date": "none"})
    if formats:
        publish.publish(md, staging, SUMMARY, edition=edition, metadata=meta, formats=formats)


def _bin(b: dict, last: bool) -> str:
    """A bin as an interval of points: [0, 2), [2, 4), …, the last one closed, [8, 10], so that
    no score reads as in two bins; a bin of one score as that score."""
    if b["low"] == b["high"]:
        return points_text(b["low"])
    return f"[{points_text(b['low'])}, {points_text(b['high'])}{']' if last else ')'}"


def _bins(distribution: list[dict]) -> list[str]:
    return [_bin(b, k == len(distribution) - 1) for k, b in enumerate(distribution)]


def summary_context(stats: dict, graded: list[Graded], problems: Problems, key: AnswerKey,
                    edition: str, skipped: list[Skipped], figures: dict) -> dict[str, Any]:
    """What the summary's template may show: numbers formatted, words escaped. Its title and
    assignment are the class's (the instructor's file), never a submission's."""
    def number(x):
        return "—" if x is None else points_text(round(x, 2))

    base = problems.base
    own = base.editions.get(edition, {}).get("title") or base.title
    title = text(own)
    review_rows = [{"student": text(g.student), "id": code_span(v.id),
                    "diagnosis": text(v.said(edition)[0])}
                   for g in graded if g.graded for v in g.verdicts if v.verdict == "unparsed"]
    flagged = [{"student": text(g.student), "kinds": code_span(review(g))}
               for g in graded if g.graded and g.needs_review]
    return {
        "title": title, "title_text": plain(own), "edition": edition,
        "students": stats["students"],
        "maximum": number(stats["maximum"]), "mean": number(stats["mean"]),
        "median": number(stats["median"]), "lowest": number(stats["lowest"]),
        "highest": number(stats["highest"]),
        "distribution": [{"label": label, "count": b["count"]} for label, b in
                         zip(_bins(stats["distribution"]), stats["distribution"])],
        "claims": [{**c, "share": f"{100 * c['share']:.0f}",
                    "points": number(c["points"]), "possible": number(c["possible"]),
                    "diagnoses": [{"text": text(d["text"]), "count": d["count"]}
                                  for d in c["diagnoses"]]} for c in stats["claims"]],
        "not_graded": [{"student": text(g.student), "error": code_span(g.error or "")}
                       for g in graded if g.error is not None],
        "no_submission": [text(g.student) for g in graded if not g.source],
        "skipped": [{"file": code_span(s.name), "why": text(WHY[edition][s.why])}
                    for s in skipped],
        "review": review_rows, "flagged": flagged,
        "rubric": code_span(Path(key.source).name) if key.source else None,
        "assignment": code_span(str(problems.path)),
        "figures": figures,
    }
