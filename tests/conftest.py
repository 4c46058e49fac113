import textwrap
from pathlib import Path

import pytest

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
