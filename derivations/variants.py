"""Per-student variants of an assignment: what each one draws, and whether it is fit to hand out.

Variant k of seed S (its id `S-KK`, from k = 1) draws each value its assignment's `variants:`
block lets vary (spec.variants) from a generator seeded by (S, k) alone, so a variant is the
same whoever draws it and however many are drawn. A draw is kept only when its assignment loads,
its pose is regular and not close to singular (cond(J) at most NEAR_SINGULAR), it is solved, and
the checks at its state pass; otherwise the next draw of the same generator is tried (as STACK
requires of deployed variants). Two variants may coincide when the ranges allow few values.

`grading.handouts` writes them with their handouts and answer keys (`python -m derivations
variants`); a claims file names its variant (`variant: <id>`) and `check` and `grade` judge it
against that variant.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import sympy as sp
import yaml

from .errors import BuildFailed, InputError
from .spec.assignment import Assignment, load
from .spec.document import read_yaml

__all__ = ["Variant", "draw", "variant_id", "parse_id", "variant_assignment", "find",
           "accepted", "with_source", "MAX_ATTEMPTS", "MAX_SEED", "MAX_COUNT"]

MAX_ATTEMPTS = 50     # draws tried for one variant before giving up
ID = re.compile(r"^(\d{1,9})-(\d{1,6})\Z")
MAX_SEED = 999_999_999  # nine digits: every id a seed gives is one that check and grade read
MAX_COUNT = 1000        # variants of one run (each is derived, checked and typeset)
TITLES = {"en": "{title} (variant {id})", "zh": "{title}（变体 {id}）"}


@dataclass(frozen=True)
class Variant:
    """A variant kept: its id, the values drawn (by what they change), its assignment file's
    text, and the assignment itself."""
    id: str
    seed: int
    number: int
    values: dict[str, sp.Expr]
    text: str
    assignment: Assignment | None = None
    derivation: object = None       # its derivation and checks, as `accepted` found them
    checks: list | None = None


def variant_id(seed: int, number: int) -> str:
    """The id of variant `number` of `seed`.

    >>> variant_id(42, 3)
    '42-03'
    """
    return f"{seed}-{number:02d}"


def parse_id(text: str, *, source: str | None = None, key: str = "variant") -> tuple[int, int]:
    """(seed, number) of a variant id such as 42-03."""
    match = ID.match(str(text))
    if not match or int(match.group(2)) < 1:
        raise InputError(f"invalid variant {text!r}", file=source, key=key,
                         accepted="the variant's id as index.csv gives it: <seed>-<number>, "
                                  "e.g. 42-03")
    return int(match.group(1)), int(match.group(2))


def draw(assignment: Assignment, rng: np.random.Generator) -> dict[str, sp.Expr]:
    """One draw of everything the assignment's variants may change."""
    v = assignment.variants
    out = {name: c.values[int(rng.integers(len(c.values)))] for name, c in v.parameters}
    for vector, entries in (("q", v.q), ("qd", v.qd)):
        for i, c in enumerate(entries):
            if c is not None:
                out[f"{vector}_{i + 1}"] = c.values[int(rng.integers(len(c.values)))]
    return out


def variant_text(source: Path, assignment: Assignment, vid: str, values: dict[str, sp.Expr]
                 ) -> str:
    """The variant's assignment file: the original's data with the drawn values, its own name
    and title, without the variants block (comments are not kept)."""
    data, _, _ = read_yaml(source, str(source))
    data = dict(data)
    data.pop("variants", None)
    data["name"] = f"{assignment.name}-{vid}"
    data["title"] = TITLES["en"].format(title=assignment.title, id=vid)
    for edition, own in dict(data.get("editions") or {}).items():
        if isinstance(own, dict) and "title" in own and edition in TITLES:
            data["editions"][edition] = {**own, "title": TITLES[edition].format(
                title=own["title"], id=vid)}
    parameters = dict(data["parameters"])
    state = dict(data["state"])
    n = len(assignment.q)
    state.setdefault("qd", [0] * n)
    state["q"], state["qd"] = list(state["q"]), list(state["qd"])
    for what, value in values.items():
        text = sp.sstr(value)
        if what.startswith(("q_", "qd_")):
            vector, index = what.rsplit("_", 1)
            state[vector][int(index) - 1] = text
        else:
            spec = parameters[what]
            parameters[what] = {**spec, "value": text} if isinstance(spec, dict) else text
    data["parameters"], data["state"] = parameters, state
    drawn = ", ".join(f"{k} = {sp.sstr(v)}" for k, v in values.items())
    header = (f"# Variant {vid} of {assignment.source}, drawn by `python -m derivations "
              f"variants`:\n# {drawn}.\n")
    return header + yaml.safe_dump(data, allow_unicode=True, sort_keys=False, width=100)


def accepted(assignment: Assignment, *, random_cases: int = 0, with_checks: bool = False):
    """The variant's derivation if it is fit to hand out (regular, well conditioned, solved,
    its checks at the state passing, and on `random_cases` random arms); else None. With
    `with_checks`, (derivation, the checks' results)."""
    from .checks import require_passed, run_checks
    from .symbolic.derivation import derivation
    from .symbolic.solutions import NEAR_SINGULAR, TooLarge, condition_number
    try:
        d = derivation(assignment)
    except (InputError, TooLarge):
        return None
    cond = condition_number(d.state, assignment.values)
    if cond is not None and cond > NEAR_SINGULAR:
        return None
    values = {s: assignment.values.get(s, 1) for s in assignment.symbols.values()}
    try:
        checks = require_passed(run_checks(assignment.robot, values, assignment.q,
                                           assignment.qd, assignment.pdd, d.solutions,
                                           model=d.model, random_cases=random_cases,
                                           stored=random_cases > 0))
    except BuildFailed:
        return None
    return (d, checks) if with_checks else d


def find(source: Path, assignment: Assignment, seed: int, number: int, folder: Path, *,
         random_cases: int = 0) -> Variant:
    """Variant `number` of `seed`: the first draw of its generator that is accepted (its checks
    on `random_cases` random arms too); its file is written into `folder` as
    <name>-<id>.yaml."""
    if assignment.variants is None:
        raise assignment.fail("variants", "the assignment has no variants block",
                              "variants: {parameters: ..., q: ..., qd: ...}")
    vid = variant_id(seed, number)
    rng = np.random.default_rng([seed, number])
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{assignment.name}-{vid}.yaml"
    for _ in range(MAX_ATTEMPTS):
        values = draw(assignment, rng)
        text = variant_text(Path(source), assignment, vid, values)
        path.write_text(text, encoding="utf-8")
        try:
            candidate = load(path)
        except InputError:
            continue
        found = accepted(candidate, random_cases=random_cases, with_checks=True)
        if found is not None:
            return Variant(vid, seed, number, values, text, candidate, *found)
    path.unlink(missing_ok=True)
    raise assignment.fail("variants", f"no fit variant in {MAX_ATTEMPTS} draws for {vid}: every "
                          "one was singular, close to singular or failed its checks",
                          "ranges that keep the arm away from singular poses")


def variant_assignment(base: Path, vid: str, folder: Path, *, source: str | None = None
                       ) -> Assignment:
    """The assignment of variant `vid` of `base` (drawn again, written into `folder`)."""
    seed, number = parse_id(vid, source=source)
    return find(base, load(base), seed, number, folder).assignment


def with_source(data: dict, path: Path) -> dict:
    """Results whose assignment is named by `path` (where its file ends up), not where it was
    read from (a staging folder)."""
    shown = os.path.relpath(os.path.abspath(path))
    return {**data, "source": {**data["source"], "path": shown}}
