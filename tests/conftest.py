"""What the tests share: a store of their own, the Debian packages some of them need, the
seed submission, and each report built once per run.

Nothing here writes the repository's `.cache/`: DERIVATIONS_CACHE points at a folder of this
test run before any test starts, and the commands the tests start inherit it.
"""
import derivations  # noqa: F401  first: before numpy, so that the tests run the kernels the
                    # builds run (derivations.arithmetic)
import contextlib
import fcntl
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
import textwrap
from functools import cache
from pathlib import Path

import pytest
from hypothesis import settings

ROOT = Path(__file__).resolve().parent.parent
HOMEWORK = ROOT / "data" / "homework.yaml"
MOVING = ROOT / "data" / "homework_moving.yaml"
TWO_LINK = ROOT / "data" / "two_link.yaml"
CLAIMS = ROOT / "data" / "homework_claims.yaml"
REPOSITORY_CACHE = ROOT / ".cache"

# The fuzz tests draw the same examples on every run, so that a CI run fails only for a change
# in the code; HYPOTHESIS_PROFILE=explore draws new random ones on each run, to hunt for failures.
# No deadline: an example's time is a wall-clock assertion, and the machines are shared.
settings.register_profile("default", derandomize=True, deadline=None)
settings.register_profile("explore", derandomize=False, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


# --- the store --------------------------------------------------------------------------------

def _snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """Every file under `folder` with its size and modification time."""
    if not folder.is_dir():
        return {}
    return {str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in folder.rglob("*") if p.is_file()}


def _store() -> Path:
    """This test process's store, made once: pytest imports this file, and the test modules
    import it again as tests.conftest (each pytest -n worker is a process with its own)."""
    pid, _, made = os.environ.get("DERIVATIONS_TESTS_STORE", "").partition(":")
    if pid == str(os.getpid()) and Path(made).is_dir():
        return Path(made)
    store = Path(tempfile.mkdtemp(prefix="derivations-tests-store-"))
    os.environ["DERIVATIONS_TESTS_STORE"] = f"{os.getpid()}:{store}"
    return store


REPOSITORY_CACHE_AT_START = _snapshot(REPOSITORY_CACHE)
STORE = _store()
os.environ["DERIVATIONS_CACHE"] = str(STORE)  # before any test, for the commands they run too


def pytest_unconfigure(config):
    shutil.rmtree(STORE, ignore_errors=True)


# --- Debian packages --------------------------------------------------------------------------
# The Makefile's TEST_PACKAGES installs these (`make test` as root, `.ci/run`); here each is
# found the way the code finds what it provides. A package added there gets its probe here.

def _tex_file(name: str) -> bool:
    kpsewhich = shutil.which("kpsewhich")
    return kpsewhich is not None and subprocess.run(
        [kpsewhich, name], capture_output=True, text=True).stdout.strip() != ""


def _cjk_fonts() -> bool:
    from derivations.report import publish
    try:
        publish.find_cjk_fonts()
    except publish.ToolMissing:
        return False
    return True


def _octave() -> bool:
    from derivations.code import check
    return check.octave() is not None


CHROMIUM = os.environ.get("REPORT_CHROMIUM", "/usr/bin/chromium")
PROBES = {
    "chromium": lambda: Path(CHROMIUM).is_file(),
    "fonts-noto-cjk": _cjk_fonts,
    "poppler-utils": lambda: all(shutil.which(t) for t in ("pdftotext", "pdftoppm")),
    "texlive-xetex": lambda: shutil.which("xelatex") is not None,
    "texlive-latex-recommended": lambda: _tex_file("unicode-math.sty"),
    "texlive-fonts-recommended": lambda: _tex_file("pzdr.tfm"),  # ZapfDingbats
    "lmodern": lambda: _tex_file("lmodern.sty"),
    "octave": _octave,
}
# What compiling the LaTeX output with xelatex needs.
LATEX = ("texlive-xetex", "texlive-latex-recommended", "texlive-fonts-recommended", "lmodern")


@cache
def installed(package: str) -> bool:
    return PROBES[package]()


def missing(*packages: str) -> list[str]:
    return [p for p in packages if not installed(p)]


def _reason(absent: list[str]) -> str:
    return f"needs Debian's {' '.join(absent)}: apt-get install {' '.join(absent)}"


def requires(*packages: str) -> pytest.MarkDecorator:
    """Skip a test (or a module, as `pytestmark`) unless the Debian packages are installed,
    naming the ones to install."""
    absent = missing(*packages)
    return pytest.mark.skipif(bool(absent), reason=_reason(absent))


def skip_unless(*packages: str) -> None:
    """The same inside a test or a fixture, for what comes after the call."""
    if absent := missing(*packages):
        pytest.skip(_reason(absent))


# --- the seed submission ----------------------------------------------------------------------

SUBMISSIONS = Path(os.environ.get("SUBMISSIONS_DIR") or ROOT.parent / "shared" / "seed")


def submission_text(file: str, sha256: str) -> str:
    """The text of a submission that a claims file transcribes, from SUBMISSIONS_DIR (default
    ../shared/seed beside the project); the test skips, saying how to provide it, without it."""
    path = SUBMISSIONS / file
    if not path.is_file():
        pytest.skip(f"the student's submission {file}, which the claims file transcribes, is "
                    f"not in {SUBMISSIONS}: it comes with the project's shared folder, "
                    f"../shared/seed/ beside the repository (where CI has it); copy it there, "
                    f"or set SUBMISSIONS_DIR to the folder that holds it")
    data = path.read_bytes()
    assert hashlib.sha256(data).hexdigest() == sha256, f"{path} is not the transcribed text"
    return data.decode("utf-8")


def pytest_report_header(config):
    absent = missing(*PROBES)
    lines = [f"store: {STORE} (not {REPOSITORY_CACHE})"]
    lines.append(f"Debian packages missing, their tests skip: {' '.join(absent)}" if absent
                 else "Debian packages: all that the tests use are installed")
    if not SUBMISSIONS.is_dir():
        lines.append(f"seed submissions: {SUBMISSIONS} is missing, the tests of its text skip "
                     f"(it comes with the project's shared folder, ../shared/seed/; or set "
                     f"SUBMISSIONS_DIR)")
    return lines


# --- time limits ------------------------------------------------------------------------------

# How long a test waits for a command it started before calling it hung: a guard against a
# hang, never a speed budget (on a slow or busy machine a build may take minutes, and still pass).
HANG = 3600


class FakeClock:
    """The clock of derivations.budget in a test: it stands still unless advanced, so that real
    work never runs out of time however slow or busy the machine is, and only a never-ending
    stand-in (`spend_forever`) reaches a limit."""

    def __init__(self):
        self.now = 0.0

    def __call__(self) -> float:
        return self.now

    def spend_forever(self, *args, **kwargs):
        """Work that never ends, spending a millisecond of the clock per step, until a time
        limit stops it (a limit that never comes fails the test after a minute of CPU time,
        instead of hanging the run)."""
        import time
        started = time.process_time()
        while True:
            for _ in range(100_000):
                self.now += 1e-3
            assert time.process_time() - started < 60, "no time limit stopped the work"


@pytest.fixture
def fake_clock(monkeypatch) -> FakeClock:
    from derivations import budget
    clock = FakeClock()
    monkeypatch.setattr(budget, "clock", clock)
    return clock


# --- files and builds -------------------------------------------------------------------------

@pytest.fixture
def write_yaml(tmp_path):
    """Write an assignment file from text and return its path."""
    def write(text: str, name: str = "case.yaml") -> Path:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text))
        return path
    return write


@pytest.fixture(scope="session")
def derived():
    """derived(path): the derivation of an assignment file, once per test run (a derivation
    is immutable: share it)."""
    from derivations.spec.assignment import load
    from derivations.symbolic.derivation import derivation
    done = {}

    def derive(path: Path):
        if path not in done:
            done[path] = derivation(load(path))
        return done[path]
    return derive


class Builds:
    """`pipeline.build`, once per test run for each assignment and set of options:
    builds(assignment, **options) is the report folder. Shared: copy it to edit it. The test
    processes of one run (pytest -n) share the folders: the first to ask builds, under a lock,
    and the others wait for it and read. A file of this project is given by its path from the
    project folder, as `make report` does, so that the outputs are the ones the command line
    writes."""

    def __init__(self, root: Path):
        self.root = root
        self.folders: dict[tuple, Path] = {}

    def __call__(self, assignment: Path, *, random_cases: int = 0, claims: Path | None = None,
                 motion: bool = True, editions: tuple[str, ...] = ("en",),
                 formats: tuple[str, ...] | None = None) -> Path:
        from derivations.compute import Options
        from derivations.pipeline import ReportOptions, build
        from derivations.report.publish import FORMATS
        key = (assignment, random_cases, claims, motion, editions, formats or FORMATS)
        if key not in self.folders:
            name = json.dumps([str(k) for k in key])
            place = self.root / hashlib.sha256(name.encode()).hexdigest()[:12]
            place.mkdir(parents=True, exist_ok=True)
            folder, built = place / assignment.stem, place / "built"
            with open(place / "lock", "w") as lock:
                fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
                if not built.is_file():
                    log: list[str] = []  # the build's progress lines, kept in `built`
                    with contextlib.chdir(ROOT):
                        build(_from_root(assignment), folder,
                              Options(random_cases=random_cases, claims=_from_root(claims),
                                      motion=motion),
                              ReportOptions(editions=editions, formats=formats or FORMATS),
                              log=log.append)
                    built.write_text("\n".join([name, *log]) + "\n")
            self.folders[key] = folder
        return self.folders[key]

    @staticmethod
    def log(folder: Path) -> str:
        """The progress lines of the build that wrote `folder`."""
        return (folder.parent / "built").read_text().split("\n", 1)[1]


def _from_root(path: Path | None) -> Path | None:
    if path is None or not Path(path).resolve().is_relative_to(ROOT):
        return path
    return Path(os.path.relpath(Path(path).resolve(), ROOT))


@pytest.fixture(scope="session")
def builds(tmp_path_factory):
    # the workers' base folders (pytest -n) are in the run's: share that one's
    shared = os.environ.get("PYTEST_XDIST_WORKER") is not None
    return Builds(tmp_path_factory.getbasetemp().parent / "builds" if shared
                  else tmp_path_factory.mktemp("builds"))


@pytest.fixture(scope="session")
def homework_report(builds):
    """The homework built end to end, every format, in English, with a small random sample:
    `make report` but for the sample's size and the claims."""
    return builds(HOMEWORK, random_cases=20)


@pytest.fixture(scope="session")
def homework_full(builds):
    """The homework as `make report` builds it, its claims judged, in every edition (a small
    random sample of arms for the checks)."""
    from derivations.editions import EDITIONS
    return builds(HOMEWORK, random_cases=20, claims=CLAIMS, editions=EDITIONS)


def without_motion(text: str) -> str:
    """An assignment's text without its trajectory (from its "# A whole motion" comment to the
    editions), for a test that changes its task to one a motion is not simulated for."""
    if "# A whole motion" not in text:
        return text
    return text[:text.index("# A whole motion")] + text[text.index("editions:"):]
