"""Which code produced an output: `git describe` where the source is a checkout, else the package."""
from __future__ import annotations

import subprocess
from functools import cache
from pathlib import Path

from . import __version__


@cache
def code_version() -> str:
    root = Path(__file__).resolve().parent.parent
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=root,
                             capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return __version__
    described = out.stdout.strip()
    return f"{__version__}+{described}" if out.returncode == 0 and described else __version__
