"""One build: derive → simulate → check → judge → serialise → figures → render → publish.

Each stage is a function call on objects in memory (`compute` gives the results; the report
stages turn them into files). Everything is written into a staging folder beside the report
folder, results.json and trajectory.json with the report, and the staging folder replaces the
report folder in one step when every output exists: a failed or killed build leaves the
previous report and its results as they were. results.json is read back only by a later build,
which reuses it while nothing it was computed from has changed, so that a template edit
re-renders without re-deriving.
"""
from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path

from .compute import Options, Results, compute, inputs_digest, reusable
from .errors import InputError
from .files import (MARKER, MARKER_TEXT, Owned, check_target, folder_lock, replace_dir,
                    staging_folder, write_atomic)
from .paths import TEMPLATES
from .report import publish
from .results.schema import validate
from .code import generated  # light: the generator's modules load where code is written
from .spec.assignment import Assignment, load
from .symbolic.model import Model

# The report's stages (jinja2, the figures, the code generator) are imported where a report is
# written: `results` alone does without them.
FORMATS = publish.FORMATS

Log = Callable[[str], None]
CODE = "code"  # a format of `build` beside pdf, html and tex: the generated code, <out>/code/
# The folders a build writes whole, and the files in them that are its outputs (files.replace_dir):
# by pattern, or, in code/, the files that say they are generated (an instructor's own script
# beside them stays).
OWNED = {"figures": ("*.svg", "*.pdf", "drawn-from.json"), "code": generated,
         "code/matlab": generated}


def owned(editions: tuple[str, ...], code: bool = False) -> Owned:
    """OWNED for a build of `editions`: it writes their figures whole, and leaves the other
    editions' figures with the other editions' text; the generated code only when it writes
    it (`make report` keeps the code that `make code` or `make publish` wrote)."""
    from .report.figure_set import owned_files
    kept = () if code else ("code", "code/matlab")
    return {**{k: v for k, v in OWNED.items() if k not in kept}, "figures": owned_files(editions)}


@dataclass(frozen=True)
class ReportOptions:
    """How the report is written: editions, PDF engine, formats, templates."""
    editions: tuple[str, ...] = ("en",)
    engine: str = "typst"
    formats: tuple[str, ...] = FORMATS
    templates: Path = TEMPLATES


@dataclass(frozen=True)
class Derived:
    """An assignment and its symbolic model: what the code generator reads (a Derivation has
    both; results reused from disk come with neither, so the model is fetched from the store)."""
    assignment: Assignment
    model: Model


def check_tools(report: ReportOptions) -> None:
    """Stop before anything is derived or written when a tool the report needs is missing."""
    if report.formats and "zh" in report.editions:
        publish.find_cjk_fonts()  # the zh PDF's text and the zh figures' words, in any format
    if "pdf" in report.formats and report.engine == "xelatex":
        publish.find_xelatex()


@contextmanager
def writing(out: Path) -> Iterator[None]:
    """Report a file system that refuses the outputs (read-only, full, no permission) as bad
    input naming the folder (exit 2), not as a traceback; nothing is left half-written."""
    try:
        yield
    except OSError as exc:
        if isinstance(exc, (FileNotFoundError,)) and exc.filename is None:
            raise
        raise InputError(f"cannot write the outputs: {exc.strerror or exc}"
                         + (f" ({exc.filename})" if exc.filename else ""), file=str(out),
                         key="--out", accepted="a folder on a writable file system with room "
                                               "for the report") from None


def write_report(results: Results, folder: Path, figures: Figures, report: ReportOptions, *,
                 with_results: bool, log: Log = print) -> dict[str, dict[str, Path]]:
    """Every edition of the report into `folder`, and results.json with the motion beside it
    if `with_results` (a report of results computed earlier leaves their files as they are)."""
    from .report.edition import write_edition
    outputs = {edition: write_edition(results.data, folder, figures, edition=edition,
                                      engine=report.engine, formats=report.formats,
                                      templates=report.templates, log=log)
               if report.formats else {} for edition in report.editions}
    if report.formats:
        figures.wait()  # also when no format read them
    if with_results:
        for name, text in results.files().items():
            (folder / name).write_text(text, encoding="utf-8")
    return outputs


def build(assignment: Path, out: Path, options: Options = Options(),
          report: ReportOptions = ReportOptions(), *, log: Log = print
          ) -> dict[str, dict[str, Path]]:
    """results (reused when computed from the same inputs), then the report in each edition,
    moved into `out` together. The figures are drawn in worker processes, forked before
    anything else so that they import matplotlib while this process derives; they are drawn
    from the solutions as soon as those exist, while the checks run and the claims are judged."""
    from .code import generate
    from .report import drawing
    from .report.figure_set import Figures, count, figure_jobs
    from .symbolic.derivation import model as stored_model
    check_tools(report)
    out = Path(out)
    check_target(out)
    code = CODE in report.formats  # the generated code, checked: out/code/ (derivations.code)
    report = replace(report, formats=tuple(f for f in report.formats if f != CODE))
    digest = inputs_digest(Path(assignment), options)
    previous = reusable(out, digest)
    a = load(assignment) if previous is None or code else None
    executor = None
    if previous is None and report.formats:
        # Forked before any thread starts (nothing else in a build forks).
        executor = drawing.pool(count(a.trajectory is not None and options.motion,
                                      len(report.editions)))
    try:
        with writing(out), staging_folder(out) as folder:
            figures = Figures(folder / "figures", executor)
            try:
                if previous is not None:
                    log(f"results          {out / 'results.json'}  (inputs unchanged, reused)")
                    results = previous
                    if report.formats:
                        figures.start(figure_jobs(results.data, figures.folder, results.series,
                                                  report.editions), out, pool=drawing.pool)
                else:
                    early = (lambda data, series: figures.start(
                        figure_jobs(data, figures.folder, series, report.editions), out)) \
                        if report.formats else None
                    results = compute(a, options, digest=digest, log=log, figures=early)
                outputs = write_report(results, folder, figures, report,
                                       with_results=previous is None, log=log)
                if code:
                    derived = results.derivation or Derived(a, stored_model(a.robot))
                    path = out / generate(derived, results.data, folder, log=log).name
                    outputs = {edition: {**files, CODE: path} for edition, files in
                               outputs.items()}
                replace_dir(folder, out.resolve(), owned=owned(report.editions, code))
            finally:
                figures.stop()
    finally:
        if executor is not None:
            executor.shutdown(cancel_futures=True)
    log(f"results          {out / 'results.json'}")
    return {edition: {k: out / p.name for k, p in files.items()}
            for edition, files in outputs.items()}


def results_only(assignment: Path, out: Path, options: Options = Options(), *,
                 log: Log = print) -> Path:
    """Derive, simulate, check, judge: out/results.json (and trajectory.json), nothing else."""
    out = Path(out)
    check_target(out)
    results = compute(load(assignment), options,
                      digest=inputs_digest(Path(assignment), options), log=log)
    with writing(out), folder_lock(out):  # not while a report build swaps the folder
        check_target(out)
        for name, text in sorted(results.files().items(), reverse=True):  # motion first
            write_atomic(out / name, text)
        if not (out / MARKER).is_file():
            write_atomic(out / MARKER, MARKER_TEXT)
    log(f"results          {out / 'results.json'}")
    return out / "results.json"


def report_only(results_path: Path, out: Path, report: ReportOptions = ReportOptions(), *,
                log: Log = print) -> dict[str, dict[str, Path]]:
    """Render a results.json written earlier (with the trajectory.json beside it) into `out`."""
    from .report import drawing
    from .report.figure_set import Figures, figure_jobs
    check_tools(report)
    out = Path(out)
    check_target(out)
    results = read_results(Path(results_path))
    with writing(out), staging_folder(out) as folder:
        figures = Figures(folder / "figures")
        try:
            figures.start(figure_jobs(results.data, figures.folder, results.series,
                                      report.editions), out, pool=drawing.pool)
            outputs = write_report(results, folder, figures, report, with_results=False,
                                   log=log)
            replace_dir(folder, out.resolve(), owned=owned(report.editions))
        finally:
            figures.stop()
    return {edition: {k: out / p.name for k, p in files.items()}
            for edition, files in outputs.items()}


MAX_RESULTS_BYTES = 64 * 1024 * 1024  # results.json or trajectory.json; the homework's: 0.3 MB


def _read_json(path: Path, what: str, accepted: str):
    try:
        if not path.is_file():
            raise InputError(f"{what}: not a regular file" if path.exists() else
                             f"{what}: no such file", file=str(path), accepted=accepted)
        if path.stat().st_size > MAX_RESULTS_BYTES:
            raise InputError(f"{what}: larger than {MAX_RESULTS_BYTES} bytes", file=str(path),
                             accepted=accepted)
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError) as exc:
        raise InputError(f"cannot read {what}: {exc}", file=str(path), accepted=accepted) from None


def read_results(path: Path) -> Results:
    """A results.json from disk, and the motion beside it if it has one, validated
    (results.schema) like any input."""
    data = _read_json(path, "the results", "a results.json written by `python -m derivations "
                      "results`")
    series = None
    series_path = path.parent / "trajectory.json"
    if isinstance(data, dict) and data.get("trajectory"):
        series = _read_json(series_path, "the simulated motion",
                            "the trajectory.json that `results` writes beside results.json "
                            "(run `make results` again)")
    validate(data, source=str(path), series=series, series_source=str(series_path))
    return Results({k: v for k, v in data.items() if k != "trajectory_sha256"}, series)
