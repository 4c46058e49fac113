"""An assignment to its results: derive → simulate → check → judge → serialise, in memory.

What results.json holds is computed here and nowhere else, so the code that a results.json
depends on is this module and what it imports (its digest, `inputs_digest`, lets a later build
reuse the file while nothing it was computed from has changed; the report's code is not part
of it).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import store
from .budget import DEFAULT_SECONDS
from .errors import InputError
from .paths import TEMPLATES
from .results.schema import validate
from .results.serialise import dumps, extend, figure_data, to_json
from .spec.assignment import Assignment
from .spec.chain import Chain
from .symbolic.derivation import Derivation, derivation
from .symbolic.solutions import NEAR_SINGULAR, condition_number
from .version import code_version

DIGEST_KEY = "inputs_sha256"      # in results.json: what it was computed from
SERIES_KEY = "trajectory_sha256"  # in results.json: the trajectory.json written with it


@dataclass(frozen=True)
class Options:
    """What a results.json is computed with, besides the assignment."""
    random_cases: int = 200          # random arms for the checks; -1: no checks
    claims: Path | None = None       # a submission's claims file to judge
    motion: bool = True              # simulate the assignment's trajectory, if it has one
    budget: float = DEFAULT_SECONDS  # seconds of exact derivation (budget.limit) before fallbacks


@dataclass(frozen=True)
class Results:
    """results.json's content, the simulated motion's series (trajectory.json) if any, and the
    derivation they were computed from (in memory only; None for results read from disk)."""
    data: dict[str, Any]
    series: dict[str, Any] | None = None
    derivation: Derivation | None = None

    def files(self) -> dict[str, str]:
        """The text of results.json and trajectory.json, the first naming the second's sha256."""
        out = {}
        data = self.data
        if self.series is not None:
            out["trajectory.json"] = json.dumps(self.series) + "\n"
            data = {**data, SERIES_KEY: hashlib.sha256(out["trajectory.json"].encode()).hexdigest()}
        return {"results.json": dumps(data), **out}


def inputs_digest(assignment: Path, options: Options) -> str:
    """sha256 of everything results.json is computed from: the assignment's and the claims'
    bytes and paths, the options, the code of this module and all it imports, the libraries.
    (Not the git version the report prints: a template edit makes that `-dirty` but changes
    no result.)"""
    parts = {}
    for label, path in (("assignment", assignment), ("claims", options.claims)):
        try:
            data = b"-" if path is None else Path(path).read_bytes()
        except OSError as exc:
            raise InputError(f"cannot read the {label} file: {exc.strerror}", file=str(path),
                             accepted=f"a readable {label} file (YAML)") from None
        parts[label] = hashlib.sha256(data).hexdigest()
    # results.json names the files by their path from the working folder
    parts["paths"] = [os.path.relpath(os.path.abspath(p)) if p else None
                      for p in (assignment, options.claims)]
    parts["options"] = {"random_cases": options.random_cases, "no_motion": not options.motion,
                        "budget": options.budget}
    if options.claims is not None:  # results.json holds the judge's words, data beside the code
        from .claims.wording import FILE as WORDING
        parts["wording"] = {str(path.relative_to(TEMPLATES)): hashlib.sha256(
            path.read_bytes()).hexdigest() for path in sorted(TEMPLATES.glob(f"*/{WORDING}"))}
    return store.digest(parts, code=(__name__,))


def reusable(folder: Path, digest: str) -> Results | None:
    """The results a previous build wrote into `folder`, if they were computed from `digest`
    (and the motion beside them is the one they name)."""
    try:
        data = json.loads((folder / "results.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get(DIGEST_KEY) != digest:
        return None
    series = None
    if "trajectory" in data:
        try:
            text = (folder / "trajectory.json").read_bytes()
            series = json.loads(text)
        except (OSError, ValueError):
            return None
        if hashlib.sha256(text).hexdigest() != data.get(SERIES_KEY):
            return None
    try:  # a file edited since it was written is computed again, not trusted
        validate(data, source=str(folder / "results.json"), series=series)
    except InputError:
        return None
    return Results({k: v for k, v in data.items() if k != SERIES_KEY}, series)


def compute(assignment: Assignment, options: Options, *, digest: str | None = None,
            figures: Callable[[dict, dict | None], None] | None = None,
            log: Callable[[str], None] = print, derived: Derivation | None = None,
            checked: list | None = None) -> Results:
    """Derive, simulate the motion, check, judge the claims: the content of results.json.

    figures(data, series), if given, is called as soon as what the figures show is known
    (results.figure_data and the motion's series), so that they can be drawn while the LaTeX
    of results.json is printed and the checks run. `derived` and `checked`: the derivation and
    the checks' results, where the caller has them already (a variant's, as it was drawn)."""
    start = time.perf_counter()
    d = derived if derived is not None else derivation(assignment, seconds=options.budget,
                                                        log=log)
    log(f"derive  {time.perf_counter() - start:6.2f} s")
    a = d.assignment
    cond = condition_number(d.state, a.values)
    if cond is not None and cond > NEAR_SINGULAR:
        print(f"warning: {a.source}:{a.lines.get('state.q', '?')}: state.q: the pose is close to "
              f"singular: cond(J) = {cond:.3g} > {NEAR_SINGULAR:g}; the solutions stand, but "
              f"small changes of p̈ change q̈ and τ a lot", file=sys.stderr)
    motion, series = None, None
    if a.trajectory is not None and options.motion:
        from .simulation.trajectory import report_data  # numpy and scipy: only for a motion
        start = time.perf_counter()
        motion, series = report_data(a, d.model, log=log)
        log(f"motion  {time.perf_counter() - start:6.2f} s  {len(motion['summary'])} costs "
            f"simulated")
    if figures is not None:
        figures(figure_data(d), series)
    start = time.perf_counter()
    worked = sum(st is not None for st in d.steps.values())
    log(f"steps   {time.perf_counter() - start:6.2f} s  {worked} of {len(d.steps)} costs "
        f"worked through")
    start = time.perf_counter()
    data = to_json(d, code_version=code_version(), condition_number=cond)
    log(f"print   {time.perf_counter() - start:6.2f} s  every quantity's LaTeX, srepr and value")
    checks = checked  # checks already run on this derivation (a variant's, when it was drawn)
    if checks is None and options.random_cases >= 0:
        from .checks import require_passed, run_checks  # scipy: only when checking
        start = time.perf_counter()
        values = {s: a.values.get(s, 1) for s in a.symbols.values()}
        checks = require_passed(run_checks(a.robot, values, a.q, a.qd, a.pdd, d.solutions,
                                           model=d.model, random_cases=options.random_cases,
                                           stored=True, log=log))
        log(f"checks  {time.perf_counter() - start:6.2f} s  {len(checks)} checks passed")
    judged, notation, submission = None, None, None
    if options.claims:
        from .claims import judge_json
        from .spec.claims import read as read_claims
        start = time.perf_counter()
        judged = judge_json(options.claims, d)
        claims_file = read_claims(options.claims)
        notation = [dataclasses.asdict(n) for n in claims_file.notation]
        # who wrote the submission and where it is: the report's title page says so
        submission = {"claims_file": str(options.claims), **claims_file.submission}
        log(f"claims  {time.perf_counter() - start:6.2f} s  {len(judged)} claims judged")
    random_arms, random_links = max(options.random_cases, 0), None
    if isinstance(a.robot, Chain):  # one random table per TABLE_SHARE random arms
        from .checks.chain_suite import TABLE_JOINTS, TABLE_SHARE
        random_arms, random_links = random_arms // TABLE_SHARE, TABLE_JOINTS
    data = extend(data, checks=checks, claims=judged, notation=notation,
                  random_arms=random_arms, trajectory=motion, random_links=random_links)
    data["cost_order"] = [c.id for c in a.costs]  # the costs' letters, solved or not
    if submission is not None:
        data["submission"] = submission
    if digest is not None:
        data[DIGEST_KEY] = digest
    return Results(data, series, d)
