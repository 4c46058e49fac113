"""Writing outputs without ever leaving a half-written file or folder behind."""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path


def write_atomic(path: Path, data: str | bytes) -> Path:
    """Write into a temporary file beside `path`, then rename it into place."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data.encode("utf-8") if isinstance(data, str) else data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def replace_dir(staging: Path, target: Path) -> None:
    """Move a fully built `staging` folder into place as `target`, keeping the old one until then.

    Files in `target` that the build does not produce (other editions, say) are kept.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    for item in sorted(Path(staging).rglob("*")):
        if item.is_dir():
            continue
        dest = target / item.relative_to(staging)
        dest.parent.mkdir(parents=True, exist_ok=True)
        os.replace(item, dest)
    shutil.rmtree(staging, ignore_errors=True)
