"""Command line: `python -m derivations results <file.yaml> --out <dir>` and friends."""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from .errors import BuildFailed, InputError


def _results(args) -> int:
    from .assignment import load
    from .derive import derivation
    from .files import write_atomic
    from .results import dumps, to_json
    from .version import code_version

    start = time.perf_counter()
    d = derivation(load(args.assignment))
    print(f"derive  {time.perf_counter() - start:6.2f} s", flush=True)
    from .solutions import NEAR_SINGULAR, condition_number
    cond = condition_number(d.state, d.assignment.values)
    if cond is not None and cond > NEAR_SINGULAR:
        a = d.assignment
        print(f"warning: {a.source}:{a.lines.get('state.q', '?')}: state.q: the pose is close to "
              f"singular: cond(J) = {cond:.3g} > {NEAR_SINGULAR:g}; the solutions stand, but "
              f"small changes of p̈ change q̈ and τ a lot", file=sys.stderr)
    checks = None
    if args.random_cases >= 0:
        from .checks import require_passed, run_checks
        start = time.perf_counter()
        a = d.assignment
        values = {s: a.values.get(s, 1) for s in a.symbols.values()}
        checks = require_passed(run_checks(a.robot, values, a.q, a.qd, a.pdd, d.solutions,
                                           model=d.model, random_cases=args.random_cases))
        print(f"checks  {time.perf_counter() - start:6.2f} s  {len(checks)} checks passed",
              flush=True)
    claims = None
    if args.claims:
        from .claims import judge_json
        start = time.perf_counter()
        claims = judge_json(args.claims, d)
        print(f"claims  {time.perf_counter() - start:6.2f} s  {len(claims)} claims judged",
              flush=True)
    motion, series = None, None
    if d.assignment.trajectory is not None and not args.no_motion:
        from .trajectory import report_data
        start = time.perf_counter()
        motion, series = report_data(d.assignment, d.model)
        print(f"motion  {time.perf_counter() - start:6.2f} s  {len(motion['summary'])} costs "
              f"simulated", flush=True)
    out = Path(args.out)
    if series is not None:
        write_atomic(out / "trajectory.json", json.dumps(series) + "\n")
    write_atomic(out / "results.json",
                 dumps(to_json(d, code_version=code_version(), checks=checks, claims=claims,
                               random_arms=max(args.random_cases, 0), trajectory=motion)))
    print(f"results          {out / 'results.json'}")
    return 0


def _report(args) -> int:
    from .publish import PublishError
    from .report import build
    editions = args.edition.split(",")
    for edition in editions:
        if edition not in ("en", "zh"):
            raise InputError(f"unknown edition {edition!r}", key="--edition", accepted="en, zh, or en,zh")
    for edition in editions:
        try:
            outputs = build(Path(args.results), Path(args.out), edition=edition,
                            engine=args.engine, formats=tuple(args.formats.split(",")))
        except PublishError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        for path in outputs.values():
            print(f"wrote            {path}")
    return 0


def _check(args) -> int:
    from .claims import command
    return command(args)


def _name(args) -> int:
    from .assignment import load
    print(load(args.assignment).name)
    return 0


# --- `new`: scaffold an assignment (derivations.scaffold) ------------------------------------
def _new(args) -> int:
    from .scaffold import ROOT, new
    for path in new(args.name, Path(args.root) if args.root else ROOT):
        print(f"wrote            {path}")
    return 0
# --- end of `new` -----------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="derivations", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("results", help="derive everything and write results.json")
    p.add_argument("assignment", help="the assignment file (YAML)")
    p.add_argument("--out", required=True, help="folder for results.json")
    p.add_argument("--random-cases", type=int, default=200, metavar="N",
                   help="random arms for the numeric checks (default 200; -1 skips the checks)")
    p.add_argument("--claims", help="a claims file to judge against the computation")
    p.add_argument("--no-motion", action="store_true",
                   help="skip the simulation of the assignment's trajectory")
    p.set_defaults(run=_results)
    p = sub.add_parser("report", help="render results.json to Markdown, PDF, HTML and LaTeX")
    p.add_argument("results", help="a results.json written by the results command")
    p.add_argument("--out", required=True, help="the report folder")
    p.add_argument("--edition", default="en", help="en, zh, or several: en,zh")
    p.add_argument("--engine", default="typst", choices=("typst", "xelatex"))
    p.add_argument("--formats", default="pdf,html,tex", help="comma-separated: pdf,html,tex")
    p.set_defaults(run=_report)
    p = sub.add_parser("check", help="judge a submission's claims against the computation")
    p.add_argument("claims", help="the claims file (YAML)")
    p.add_argument("--json", action="store_true", help="print the verdicts as JSON on stdout")
    p.set_defaults(run=_check)
    p = sub.add_parser("name", help="print the assignment's name (its output folder)")
    p.add_argument("assignment")
    p.set_defaults(run=_name)
    # --- `new` ---
    p = sub.add_parser("new", help="scaffold data/<name>.yaml and templates/<name>/")
    p.add_argument("name", help="the new assignment's name: letters, digits, '_' and '-'")
    p.add_argument("--root", help="the project folder to write into (default: this project)")
    p.set_defaults(run=_new)
    # --- end of `new` ---
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return exc.exit_code
    except BuildFailed as exc:
        print(f"error: {exc}; nothing was written", file=sys.stderr)
        return exc.exit_code


if __name__ == "__main__":
    sys.exit(main())
