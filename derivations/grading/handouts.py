"""`python -m derivations variants <assignment> --count N --seed S --out <dir> [--jobs J]`:
per-student variants (`derivations.variants`) with their handouts and answer keys, built side
by side and each written as soon as it is done.

For each variant, `<dir>/<id>/`: its assignment `<name>-<id>.yaml`, its handout `handout.pdf`
(the problem alone, `templates/<edition>/handout.md.j2`), its answer key `key.pdf` (the
report: every solution and check), and what grading reads instead of deriving again: its
`results.json` and `figures/`. `<dir>/base/` holds the assignment the variants are drawn from,
with its results (for the diagnosis "computed with the base assignment's values"), and
`<dir>/index.csv` a row per variant with what it drew, rewritten as each one is done.

The variants share one symbolic derivation: the arm's model, M(q), C(q, q̇), g(q) and J(q) in
closed form in q and the parameters, is derived once (the store keeps it) and each variant
evaluates it at its own state and values, solves its costs exactly there and runs its own
checks; the checks on random arms, which do not depend on the variant, are shared too. A
variant folder already written from the same inputs (its `results.json` names their digest)
is kept as it is, so a run that was stopped goes on where it stopped.
"""
from __future__ import annotations

import json
import multiprocessing
import shutil
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import sympy as sp

from .. import store
from ..compute import Options, Results, compute
from ..errors import InputError
from ..files import MARKER, MARKER_TEXT, check_target, replace_dir, staging_folder, write_atomic
from ..report import publish
from ..report.context import handout_context, report_context
from ..report.edition import provenance
from ..report.figure_set import Figures, edition_paths, figure_jobs
from ..report.markup import code as code_span
from ..report.render import render
from ..results.serialise import statement
from ..spec.assignment import Assignment, load
from ..spreadsheet import csv_text
from ..variants import MAX_COUNT, MAX_SEED, Variant, find, variant_id, with_source

__all__ = ["write_variants", "index_csv", "INDEX", "BASE", "RESULTS", "MAX_COUNT"]

INDEX = "index.csv"
BASE = "base"               # the folder of the assignment the variants are drawn from
RESULTS = "results.json"
DIGEST = "variant_sha256"   # in a variant's results.json: what it was built from

Log = Callable[[str], None]


def write_variants(assignment_path: Path, out: Path, *, count: int, seed: int,
                   edition: str = "en", random_cases: int = 200, motion: bool = True,
                   jobs: int = 2, log: Log = print) -> list[Variant]:
    """Draw `count` variants and write each one's assignment, handout, answer key and results
    into `out` as it is done, `jobs` at a time; then the index."""
    if not 1 <= count <= MAX_COUNT:
        raise InputError(f"--count {count}: {'at least one' if count < 1 else 'too many'} "
                         "variants", key="--count",
                         accepted=f"a whole number from 1 to {MAX_COUNT}")
    if not 0 <= seed <= MAX_SEED:
        raise InputError(f"--seed {seed}: {'negative' if seed < 0 else 'more than nine digits'}",
                         key="--seed", accepted=f"a whole number from 0 to {MAX_SEED} (a "
                         "variant's id is <seed>-<number>, the seed of at most nine digits)")
    out = Path(out)
    check_target(out)
    base = load(assignment_path)
    if base.variants is None:
        raise base.fail("variants", "the assignment has no variants block",
                        "variants: {parameters: ..., q: ..., qd: ...} (see README.md)")
    start = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    (out / MARKER).write_text(MARKER_TEXT, encoding="utf-8")
    options = {"edition": edition, "random_cases": random_cases, "motion": motion}
    _base(Path(assignment_path), base, out, random_cases, log)
    done: dict[int, Variant] = {}
    todo = []
    for number in range(1, count + 1):
        kept = _kept(out, base, seed, number, options)
        if kept is not None:
            done[number] = kept
            log(f"kept             {kept.id}: built before from the same inputs")
        else:
            todo.append(number)
    work = (Path(assignment_path), seed, out, options)
    if jobs <= 1 or len(todo) <= 1:
        for number in todo:
            done[number] = _finish(_build(work, number), out, done, base, log)
    else:
        context = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=jobs, mp_context=context) as pool:
            futures = [pool.submit(_build, work, number) for number in todo]
            for future in as_completed(futures):
                built = future.result()
                done[built[0].number] = _finish(built, out, done, base, log)
    kept = [done[k] for k in sorted(done)]
    write_atomic(out / INDEX, index_csv(kept, base))
    log(f"wrote            {out / INDEX} and {len(kept)} variants in "
        f"{time.perf_counter() - start:.1f} s")
    return kept


def _finish(built, out: Path, done: dict, base: Assignment, log: Log) -> Variant:
    variant, seconds = built
    done[variant.number] = variant
    write_atomic(out / INDEX, index_csv([done[k] for k in sorted(done)], base))
    log(f"variant {seconds:6.2f} s  {variant.id}: "
        + ", ".join(f"{k} = {sp.sstr(v)}" for k, v in variant.values.items()))
    return variant


def index_csv(variants: list[Variant], base: Assignment) -> str:
    """A row per variant: its id, seed and number, its files, and each value drawn."""
    varied = base.variants.varied
    rows = [["variant", "seed", "number", "assignment", "handout", "key", "results", *varied]]
    for v in variants:
        rows.append([v.id, v.seed, v.number, f"{v.id}/{base.name}-{v.id}.yaml",
                     f"{v.id}/handout.pdf", f"{v.id}/key.pdf", f"{v.id}/{RESULTS}",
                     *(sp.sstr(v.values[k]) for k in varied)])
    return csv_text(rows)


def _digest(text: str, options: dict) -> str:
    """What a variant folder is built from: its assignment's text, the options, this code."""
    return store.digest({"assignment": text, "options": options},
                        code=("derivations.grading.handouts",))


def _kept(out: Path, base: Assignment, seed: int, number: int, options: dict
          ) -> Variant | None:
    """The variant of a folder an earlier run wrote from the same inputs, if it is whole."""
    vid = variant_id(seed, number)
    folder = out / vid
    path = folder / f"{base.name}-{vid}.yaml"
    try:
        text = path.read_text(encoding="utf-8")
        data = json.loads((folder / RESULTS).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get(DIGEST) != _digest(text, options) or not all(
            (folder / f).is_file() for f in ("handout.pdf", "key.pdf")):
        return None
    drawn = data.get("variant", {}).get("values", {})
    try:
        values = {k: sp.sympify(v, rational=True) for k, v in drawn.items()
                  if isinstance(v, str) and len(v) < 200}
    except (sp.SympifyError, TypeError, ValueError):
        return None
    if list(values) != base.variants.varied:
        return None
    return Variant(vid, seed, number, values, text)


def _base(source: Path, base: Assignment, out: Path, random_cases: int, log: Log) -> None:
    """<out>/base/: the assignment the variants are drawn from, and its results (kept when
    they were computed from the same inputs)."""
    text = source.read_text(encoding="utf-8")
    digest = _digest(text, {"random_cases": random_cases})
    try:
        kept = json.loads((out / BASE / RESULTS).read_text(encoding="utf-8"))
        if kept.get(DIGEST) == digest and (out / BASE / source.name).read_text(
                encoding="utf-8") == text:
            return
    except (OSError, ValueError, AttributeError):
        pass
    t = time.perf_counter()
    with staging_folder(out / BASE) as staging:
        (staging / source.name).write_text(text, encoding="utf-8")
        results = compute(load(staging / source.name), Options(random_cases=random_cases,
                                                               motion=False),
                          log=lambda line: None)
        data = {**with_source(results.data, out / BASE / source.name), DIGEST: digest}
        (staging / RESULTS).write_text(Results(data).files()[RESULTS], encoding="utf-8")
        replace_dir(staging, (out / BASE).resolve())
    log(f"base    {time.perf_counter() - t:6.2f} s  {source.name}")


def _build(work: tuple, number: int) -> tuple[Variant, float]:
    """Variant `number` built into a staging folder beside its own and moved into place."""
    source, seed, out, options = work
    start = time.perf_counter()
    base = load(source)
    vid = variant_id(seed, number)
    target = out / vid
    with staging_folder(target) as staging:
        variant = find(source, base, seed, number, staging,
                       random_cases=options["random_cases"])
        final = target / f"{base.name}-{vid}.yaml"
        _documents(variant, staging, final, options)
        replace_dir(staging, target.resolve())
    return Variant(variant.id, variant.seed, variant.number, variant.values, variant.text), \
        time.perf_counter() - start


def _documents(variant: Variant, folder: Path, final: Path, options: dict) -> None:
    """handout.pdf, key.pdf, results.json and figures/ of a variant, from its derivation and
    checks as it was drawn (the variant's assignment is named by `final`, where it will be
    once the folder is in place)."""
    edition = options["edition"]
    results = compute(variant.assignment, Options(random_cases=options["random_cases"],
                                                  motion=options["motion"]),
                      log=lambda line: None, derived=variant.derivation,
                      checked=variant.checks)
    data = with_source(results.data, final)
    data[DIGEST] = _digest(variant.text, options)
    data["variant"] = {"id": variant.id, "values": {k: sp.sstr(v)
                                                     for k, v in variant.values.items()}}
    build = folder / ".build"
    figures = Figures(build / "figures")
    figures.start(figure_jobs(data, figures.folder, results.series, (edition,)))
    figures.wait()
    prov = provenance(data)
    # The handout from the problem alone (as `handout` makes it), the key from the results.
    problem = with_source(statement(variant.assignment), final)
    shown = edition_paths(figures.paths, edition)
    sheet = handout_context(problem, provenance=prov, figures=shown, edition=edition)
    sheet["variant"] = {"id": variant.id, "file": code_span(final.name),
                        "values": [{"name": k, "value": sp.latex(v)}
                                   for k, v in variant.values.items()]}
    key = report_context(data, provenance=prov, figures=shown, edition=edition)
    for stem, entry, ctx in (("handout", "handout.md.j2", sheet), ("key", "report.md.j2", key)):
        md = build / f"{stem}.md"
        md.write_text(render(ctx, name=data["name"], edition=edition, entry=entry),
                      encoding="utf-8")
        meta = {"title": ctx["title_text"], "source_sha256": publish.sha256_file(md),
                "assignment": f"{prov['assignment']} (sha256 "
                              f"{prov['assignment_sha256'][:12]})",
                "code_version": prov["code_version"], "build_date": prov["build_date"]}
        published = publish.publish(md, build, stem, edition=edition, metadata=meta,
                                    formats=("pdf",))
        shutil.move(str(published["pdf"]), folder / f"{stem}.pdf")
    shutil.copytree(build / "figures", folder / "figures")  # kept for grading
    shutil.rmtree(build)
    for name, text in Results(data, results.series).files().items():
        (folder / name).write_text(text, encoding="utf-8")
