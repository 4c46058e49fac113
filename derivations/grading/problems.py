"""The class's assignment, as `grade --assignment` names it, and the variants of it that its
students were given, each solved and checked once for all the submissions that answer it.

`--assignment` is an assignment file, or the index.csv that `variants` wrote: then each
student's variant (the roster's, else the one their file names) is one of its rows, read from
the variant's folder (its results.json where it was kept: nothing is derived again). An
assignment file with a `variants:` block draws the variant a student names (as `variants`
drew it). The class's assignment is the instructor's: the one a submission names is never read.
"""
from __future__ import annotations

import csv
import hashlib
import io
import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..claims import Reference
from ..compute import Options, Results, compute
from ..errors import BuildFailed, InputError
from ..report.figure_set import Figures, edition_paths, figure_jobs
from ..results.schema import validate
from ..spec.assignment import Assignment, load
from ..spec.document import read_bounded
from ..variants import parse_id, variant_assignment, with_source
from .kept import kept_figures, kept_numbers, kept_results, shown_latex

BASE = "base"  # in a variants folder: the assignment they are drawn from (grading.handouts)

__all__ = ["Problem", "Problems", "VARIANTS"]

VARIANTS = "variants"  # in the output folder: the variants drawn for the submissions
INDEX_COLUMNS = ("variant", "assignment")

Log = Callable[[str], None]


@dataclass
class Problem:
    """An assignment (or a variant of one) as a class's submissions are judged against it:
    derived, checked and solved once, its figures drawn once."""
    assignment: Assignment
    results: Results
    reference: Reference
    figures: Path            # the drawn figures, copied into every student's folder
    figure_paths: dict[str, str]
    variant: str | None = None


@dataclass(frozen=True)
class Shown:
    """What a corrected report shows of its problem: the results' data, the drawn figures."""
    data: dict
    figures: Path
    figure_paths: dict[str, str]


class Problems:
    """The class's assignment and its variants, solved as they are first asked for."""

    def __init__(self, path: Path, staging: Path, out: Path, *, random_cases: int = 200,
                 edition: str = "en", log: Log = print):
        self.path = Path(path)
        self.staging, self.out = staging, out
        self.random_cases, self.edition, self.log = random_cases, edition, log
        self.index: dict[str, Path] | None = None
        self.base_folder: Path | None = None   # the base assignment's kept folder, if any
        if self.path.suffix.lower() == ".csv":
            self.index = _read_index(self.path)
            bases = sorted((self.path.parent / BASE).glob("*.yaml"))
            if len(bases) == 1:
                self.base_folder = bases[0].parent
                self.base = load(bases[0])
            else:
                self.base = load(next(iter(self.index.values())))
        else:
            self.base = load(self.path)
        self._solved: dict[str | None, Problem | InputError] = {}
        self._base_derivation = None

    @property
    def costs(self) -> list[str]:
        return [c.id for c in self.base.costs]

    @property
    def names(self) -> tuple[str, ...]:
        """The file names that name the class's assignment (in a submission's `assignment:`)."""
        if self.index is None:
            return (self.path.name,)
        bases = [Path(self.base.source).name]
        return tuple(bases + sorted(p.name for p in self.index.values()))

    def base_derivation(self):
        """The derivation of the assignment the variants are drawn from (its kept results,
        else derived once), for the diagnosis "computed with the base assignment's values"."""
        if self._base_derivation is None:
            kept = kept_results(self.base_folder, self.base) if self.base_folder else None
            derivation = (kept.derivation if kept is not None else
                          compute(self.base, Options(random_cases=-1, motion=False),
                                  log=lambda line: None).derivation)
            self._base_derivation = Reference(derivation)
            if kept is not None:
                self._base_derivation.seed(kept_numbers(kept.data))
        return self._base_derivation

    @property
    def title(self) -> str:
        return self.base.title

    def get(self, variant: str | None, *, source: str | None = None) -> Problem:
        """The problem of `variant` (None: the class's assignment itself); InputError when the
        class has no such variant."""
        if variant not in self._solved:
            try:
                self._solved[variant] = self._solve(variant, source)
            except InputError as exc:
                self._solved[variant] = exc
            except BuildFailed as exc:  # its checks fail: no submission is graded against it
                self._solved[variant] = InputError(
                    f"the problem{f' of variant {variant}' if variant else ''} cannot be used: "
                    f"{exc}", file=str(self.path))
        found = self._solved[variant]
        if isinstance(found, InputError):
            raise found
        return found

    def solved(self) -> list[Problem]:
        return [p for p in self._solved.values() if isinstance(p, Problem)]

    def shown(self, variant: str | None) -> Shown:
        """What a report shows of a problem: its results' data and figures (read from a kept
        folder without deriving anything, where the variant has one)."""
        found = self._solved.get(variant)
        if isinstance(found, Problem):
            return Shown(found.results.data, found.figures, found.figure_paths)
        if self.index is not None and variant in self.index:
            path = self.index[variant]
            try:
                data = json.loads((path.parent / "results.json").read_text(encoding="utf-8"))
                validate(data, source=str(path.parent))
            except (OSError, ValueError, InputError):
                data = None
            drawn = kept_figures(path.parent, self.edition)
            if isinstance(data, dict) and drawn is not None and data.get("source", {}).get(
                    "sha256") == hashlib.sha256(path.read_bytes()).hexdigest():
                return Shown(data, *drawn)
        problem = self.get(variant)
        return Shown(problem.results.data, problem.figures, problem.figure_paths)

    def _assignment(self, variant: str | None, source: str | None
                    ) -> tuple[Assignment, Path | None]:
        if self.index is not None:
            if variant is None:
                raise InputError("the class has variants, and this submission's student has "
                                 "none", file=source, key="variant",
                                 accepted="a variant of " + str(self.path) + " in the roster's "
                                          "variant column (or the file's variant:)")
            if variant not in self.index:
                raise InputError(f"variant {variant!r} is not in {self.path}", file=source,
                                 key="variant", accepted="one of " + ", ".join(self.index))
            return load(self.index[variant]), None
        if variant is None:
            return self.base, None
        if self.base.variants is None:
            raise InputError(f"variant {variant!r}, but the class's assignment {self.path} "
                             "has no variants", file=source, key="variant",
                             accepted="no variant, or --assignment <variants>/index.csv")
        parse_id(variant, source=source)
        drawn = variant_assignment(self.path, variant, self.staging / VARIANTS, source=source)
        return drawn, self.out / VARIANTS / Path(drawn.source).name

    def _solve(self, variant: str | None, source: str | None) -> Problem:
        t = time.perf_counter()
        assignment, final = self._assignment(variant, source)
        folder = Path(assignment.source).parent
        results = kept_results(folder, assignment) if self.index is not None else None
        how = "kept"
        if results is None:
            results, how = compute(assignment, Options(random_cases=self.random_cases,
                                                       motion=False),
                                   log=lambda line: None), "solved"
        if final is not None:
            results = Results(with_source(results.data, final), results.series,
                              results.derivation)
        base = self.base_derivation() if variant is not None else None
        reference = Reference(results.derivation, base=base)
        if how == "kept":
            reference.show(shown_latex(results.data))
            reference.seed(kept_numbers(results.data))
        drawn = kept_figures(folder, self.edition) if how == "kept" else None
        if drawn is None:
            drawn = self._draw(assignment, results)
        self.log(f"{how:7} {time.perf_counter() - t:6.2f} s  {assignment.source}")
        return Problem(assignment, results, reference, drawn[0], drawn[1], variant)

    def _draw(self, assignment: Assignment, results: Results) -> tuple[Path, dict]:
        folder = self.staging / ".figures" / f"{assignment.name}-{assignment.sha256[:12]}"
        figures = Figures(folder)
        figures.start(figure_jobs(results.data, folder, editions=(self.edition,)))
        figures.wait()
        return folder, edition_paths(figures.paths, self.edition)


def _read_index(path: Path) -> dict[str, Path]:
    """The variants an index.csv lists: id -> its assignment file."""
    source = str(path)
    try:
        text = read_bounded(path, source, 4 * 1024 * 1024).decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start})", file=source) from None
    rows = list(csv.DictReader(io.StringIO(text)))
    if not rows or any(c not in rows[0] for c in INDEX_COLUMNS):
        raise InputError("not a variants index", file=source,
                         accepted="the index.csv that `python -m derivations variants` wrote "
                                  "(columns " + ", ".join(INDEX_COLUMNS) + ")")
    out = {}
    for k, row in enumerate(rows, start=2):
        vid, relative = row["variant"], row["assignment"]
        parse_id(vid, source=source, key=f"line {k}")
        file = (path.parent / relative).resolve()
        if path.parent.resolve() not in file.parents or not file.is_file():
            raise InputError(f"variant {vid}: no assignment file {relative!r} in the index's "
                             "folder", file=source, line=k, key="assignment",
                             accepted="a path inside the variants' folder")
        out[vid] = file
    return out
