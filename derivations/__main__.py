"""Command line: `python -m derivations results <file.yaml> --out <dir>` and friends."""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .errors import InputError


def _results(args) -> int:
    from .assignment import load
    from .derive import derivation
    from .files import write_atomic
    from .results import dumps, to_json
    from .version import code_version

    start = time.perf_counter()
    d = derivation(load(args.assignment))
    out = Path(args.out)
    write_atomic(out / "results.json", dumps(to_json(d, code_version=code_version())))
    print(f"derive   {time.perf_counter() - start:5.2f} s  {out / 'results.json'}")
    return 0


def _check(args) -> int:
    from .claims import command
    return command(args)


def _name(args) -> int:
    from .assignment import load
    print(load(args.assignment).name)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="derivations", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("results", help="derive everything and write results.json")
    p.add_argument("assignment", help="the assignment file (YAML)")
    p.add_argument("--out", required=True, help="folder for results.json")
    p.set_defaults(run=_results)
    p = sub.add_parser("check", help="judge a submission's claims against the computation")
    p.add_argument("claims", help="the claims file (YAML)")
    p.add_argument("--json", action="store_true", help="print the verdicts as JSON on stdout")
    p.set_defaults(run=_check)
    p = sub.add_parser("name", help="print the assignment's name (its output folder)")
    p.add_argument("assignment")
    p.set_defaults(run=_name)
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return exc.exit_code


if __name__ == "__main__":
    sys.exit(main())
