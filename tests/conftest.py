import os
import textwrap
from pathlib import Path

import pytest
from hypothesis import settings

# The fuzz tests draw the same examples on every run, so that a CI run fails only for a change
# in the code; HYPOTHESIS_PROFILE=explore draws new random ones on each run, to hunt for failures.
settings.register_profile("default", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

ROOT = Path(__file__).resolve().parent.parent
HOMEWORK = ROOT / "data" / "homework.yaml"


@pytest.fixture
def write_yaml(tmp_path):
    """Write an assignment file from text and return its path."""
    def write(text: str, name: str = "case.yaml") -> Path:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text))
        return path
    return write


@pytest.fixture(scope="session")
def homework_report(tmp_path_factory):
    """The homework built end to end (results with a small random sample, then the report)."""
    import subprocess
    import sys
    out = tmp_path_factory.mktemp("report") / "homework"
    for args in (["results", str(HOMEWORK), "--out", str(out), "--random-cases", "20"],
                 ["report", str(out / "results.json"), "--out", str(out)]):
        done = subprocess.run([sys.executable, "-m", "derivations", *args], cwd=ROOT,
                              capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
    return out
