"""What a class hands in: which entries of a submissions folder are graded, as which student,
and how each one is read as claims.

A class's folder is what students sent. Every entry whose name ends in a submission's suffix
(case aside) is looked at without following anything: a claims file (`<student>.yaml`,
`.yml`), a filled answer sheet (Markdown or YAML, `sheet.py`), or a write-up (`.md`,
`.markdown`, `.txt`, `.tex`), whose values and method formulas are found as `claims extract`
finds them for a draft. Each entry is one of three things.

* A submission: a regular file with one name (not a link of either kind: a symbolic link or a
  second name of a file elsewhere could be the instructor's answer key, or a device), not
  hidden. Its student is the file's stem (`ann.yaml`, `ann.md` are ann), or the roster's
  student whose id or email that stem is (`roster.py`).
* A submission that cannot be graded under its name, which is that student's error row (listed
  in grades.csv and the summary): a name that is not UTF-8 or holds a control character, the
  name of one of the outputs (`grades.csv.yaml` would be a folder grades.csv beside the grade
  sheet), a student two files share (`a.yaml` and `a.yml`, `a.yaml` and `a.md`, or two files
  the roster gives one student; `a.yaml.yaml` is the student a.yaml), or the name of something
  in the output folder that this tool did not write (`notes.txt.yaml` and the instructor's
  notes.txt there). Nothing is written for it, and nothing is lost.
* Anything else, skipped and listed in the summary with the reason: a link, a FIFO, a device,
  a socket, a folder, a hidden file.

Choosing the submissions opens no file. Reading one (`read_claims`, `read_write_up`) is the
readers' (bounded, regular files only). A write-up's values are matched by value, or by the
name they are assigned to (`\\tau_A`); one matched only by where it stands (its section) is a
guess, and puts the submission up for review.
"""
from __future__ import annotations

import json
import os
import stat
import unicodedata
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from ..errors import InputError
from ..extract import MAX_BYTES, Matcher, read_equations
from ..files import MARKER
from ..spec.claims import (DEFAULT_TOLERANCE, ClaimsFile, Context, ContextSymbol, FormulaClaim,
                           ValueClaim, Where, read)
from ..spec.document import read_bounded
from .answers import Notice
from .sheet import is_sheet, read_sheet

__all__ = ["Submission", "Skipped", "intake", "output_error", "printable", "kind_of",
           "read_claims", "read_write_up", "SUFFIXES", "CLAIMS_SUFFIXES", "WRITE_UPS", "WHY"]

CLAIMS_SUFFIXES = (".yaml", ".yml")
WRITE_UPS = (".md", ".markdown", ".txt", ".tex")
SUFFIXES = CLAIMS_SUFFIXES + WRITE_UPS
RENAME = ": rename the file (<student>.yaml, .md, .txt or .tex, the student a name of its own)"
# Why an entry is skipped, per edition (the summary lists it with these words).
WHY = {
    "en": {"symlink": "a symbolic link (only regular files are graded)",
           "hard_link": "a regular file with another name elsewhere too (a hard link; only "
                        "files with one name are graded: copy it to grade it)",
           "folder": "a folder", "fifo": "a FIFO (named pipe)", "device": "a device",
           "socket": "a socket", "hidden": "a hidden file (its name starts with a dot)",
           "other": "not a regular file", "gone": "gone while the folder was read"},
    "zh": {"symlink": "符号链接（只批改普通文件）",
           "hard_link": "在别处另有文件名的普通文件（硬链接；只批改只有一个文件名的文件，"
                        "复制后即可批改）",
           "folder": "文件夹", "fifo": "命名管道（FIFO）", "device": "设备文件", "socket": "套接字",
           "hidden": "隐藏文件（文件名以点开头）", "other": "不是普通文件",
           "gone": "读取文件夹时已不存在"},
}


@dataclass(frozen=True)
class Submission:
    """A file to grade as `student`, or, with `error`, that student's error row."""
    path: Path
    student: str          # printable: the stem, or its escaped form for a name that is not
    error: str | None = None

    @property
    def source(self) -> str:
        """The file's path as messages and reports give it (printable)."""
        return str(self.path.parent / printable(self.path.name))


@dataclass(frozen=True)
class Skipped:
    """An entry of the folder that is no submission, and why (a key of WHY)."""
    name: str             # printable
    why: str


def printable(name: str) -> str:
    """A file name as text: the bytes of a name that is not UTF-8 as \\xNN, control characters
    as their escapes (\\n, \\x1b), the rest as it is."""
    text = os.fsencode(name).decode("utf-8", "backslashreplace")
    return "".join(repr(ch)[1:-1] if unicodedata.category(ch) == "Cc" else ch for ch in text)


def _utf8(name: str) -> bool:
    try:
        name.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def _kind(mode: int) -> str | None:
    """Why an entry of this lstat mode is not a submission; None for a regular file."""
    for test, why in ((stat.S_ISREG, None), (stat.S_ISLNK, "symlink"), (stat.S_ISDIR, "folder"),
                      (stat.S_ISFIFO, "fifo"), (stat.S_ISCHR, "device"), (stat.S_ISBLK, "device"),
                      (stat.S_ISSOCK, "socket")):
        if test(mode):
            return why
    return "other"


def _suffix(name: str) -> str | None:
    """The submission suffix `name` ends in (case aside), or None."""
    lower = name.lower()
    return next((s for s in SUFFIXES if lower.endswith(s)), None)


def intake(folder: Path, out: Path | None, reserved: set[str]
           ) -> tuple[list[Submission], list[Skipped]]:
    """The submissions of `folder` (by name) and the entries skipped; `out` is the output
    folder (a student may not take the name of something there that this tool did not write),
    `reserved` the names of its outputs (grades.csv, summary.pdf, figures, ...)."""
    found: list[tuple[Path, str]] = []
    skipped: list[Skipped] = []
    with os.scandir(folder) as listing:
        names = sorted(e.name for e in listing)
    for name in names:
        suffix = _suffix(name)
        if suffix is None:
            continue
        path = Path(folder) / name
        try:
            info = path.lstat()
        except OSError:
            skipped.append(Skipped(printable(name), "gone"))
            continue
        why = _kind(info.st_mode)
        if why is None and info.st_nlink > 1:
            why = "hard_link"
        if why is None and name.startswith("."):
            why = "hidden"
        if why is not None:
            skipped.append(Skipped(printable(name), why))
            continue
        found.append((path, name[: -len(suffix)]))
    stems = [stem.casefold() for _, stem in found]
    out_entries = entries(out)
    submissions = []
    for path, stem in found:
        student = printable(stem)
        error = None
        if not _utf8(stem):
            error = "the file name is not UTF-8 text"
        elif student != stem:
            error = "the file name holds a control character"
        elif stems.count(stem.casefold()) > 1:
            others = [p.name for p, s in found if s.casefold() == stem.casefold() and p != path]
            error = (f"the student {stem!r} of this file is the student of {', '.join(others)} "
                     "too")
        else:
            error = output_error(stem, out, out_entries, reserved)
        submissions.append(Submission(path, student, error + RENAME if error else None))
    return submissions, skipped


def output_error(student: str, out: Path | None, out_entries: set[str], reserved: set[str]
                 ) -> str | None:
    """Why no corrected report can go to <out>/<student>: the name of one of the outputs of
    grading (compared casefolded), or of something in the output folder (`out_entries`, its
    names) that this tool did not write; None if it can."""
    if student.casefold() in {n.casefold() for n in reserved}:
        return (f"the student would be {student!r}, the name of one of the outputs of "
                f"grading ({', '.join(sorted(reserved))})")
    if out is not None and student in out_entries and \
            not _earlier_report(Path(out) / student, student):
        return (f"the output folder holds {Path(out) / student}, which this tool did not "
                "write, so no corrected report can go there")
    return None


def entries(out: Path | None) -> set[str]:
    """The names in the output folder (none if there is none yet)."""
    return _entries(out) if out is not None else set()


def _entries(out: Path) -> set[str]:
    try:
        with os.scandir(out) as found:
            return {e.name for e in found}
    except OSError:
        return set()


def _earlier_report(path: Path, stem: str) -> bool:
    """Whether out/<stem> is a corrected report an earlier run wrote: a folder (not a link)
    with the tool's marker, or with nothing but what an earlier version wrote into one."""
    try:
        if not stat.S_ISDIR(path.lstat().st_mode):
            return False
        names = {p.name for p in path.iterdir()}
    except OSError:
        return False
    if MARKER in names:
        return True
    own = {f"{stem}.md", f"{stem}.pdf", f"{stem}.html", "figures"}
    return bool(names) and names <= own and f"{stem}.md" in names


# ---------------------------------------------------------------- reading a submission

def kind_of(path: Path) -> str:
    """"sheet", "claims" or "write_up"."""
    if is_sheet(path):
        return "sheet"
    return "claims" if Path(path).suffix.lower() in CLAIMS_SUFFIXES else "write_up"


def read_claims(path: Path, joints: int, rows: int) -> ClaimsFile:
    """A claims file or a filled answer sheet (of an arm of `joints` joints and a task of
    `rows` rows)."""
    return read_sheet(path, joints, rows) if is_sheet(path) else read(path)


def read_write_up(path: Path, derivation, source: str | None = None
                  ) -> tuple[ClaimsFile, tuple[Notice, ...]]:
    """A write-up's values and formulas as claims, and what reading it found: read as
    `claims extract` reads a submission (a regular file of at most extract.MAX_BYTES, its
    equations bounded in number, size and time: extract.read_equations). `source` is the
    file's name in messages (printable)."""
    source = source or str(path)
    raw = read_bounded(Path(path), source, MAX_BYTES,
                       what="a write-up: a Markdown, LaTeX or plain-text file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start})", file=source) from None
    matches, formulas, unmatched, aliases = read_equations(text, Matcher(derivation), source)
    claims, seen = [], {}
    for m in matches:
        base = f"{m.cost}.{m.quantity}" if m.cost else f"model.{m.quantity}"
        seen[base] = seen.get(base, 0) + 1
        cid = base if seen[base] == 1 else f"{base}.{seen[base]}"
        claims.append(ValueClaim(
            index=len(claims), id=cid, section=m.equation.section, quantity=m.quantity,
            cost=m.cost, latex=m.latex, free=tuple(m.free),
            where=MappingProxyType({n: Where(t) for n, t in m.where.items()}),
            note=f"line {m.equation.line}, matched by {m.how}"))
    for k, f in enumerate(formulas, start=1):
        spec = f.context()
        context = Context(tuple(ContextSymbol(w, n, sh, tuple(a)) for w, n, sh, a in f.symbols),
                          tuple(f.given), json.dumps(spec, sort_keys=True))
        claims.append(FormulaClaim(index=len(claims), id=f"method.formula{k}",
                                   section=f.equation.section, lhs=f.lhs, rhs=f.rhs,
                                   context=context, note=f"line {f.equation.line}"))
    if not claims:
        raise InputError("no value or formula of the assignment found in the write-up",
                         file=source, accepted="display equations such as $$\\tau_A = "
                                               "(1.2, 3.4, 5.6)$$, or an answer sheet")
    symbols = MappingProxyType(dict(sorted(aliases.items())))
    file = ClaimsFile(source, Path(derivation.assignment.source), symbols,
                      MappingProxyType({}), tuple(claims), MappingProxyType({}),
                      tolerance=DEFAULT_TOLERANCE)
    guessed = [c.id for c, m in zip(claims, matches) if m.how == "position"]
    notices = [Notice("write_up", (("found", str(len(matches) + len(formulas))),
                                   ("unmatched", str(len(unmatched)) if unmatched else "")))]
    if guessed:
        notices.append(Notice("guessed", (("ids", ", ".join(guessed)),)))
    return file, tuple(notices)
