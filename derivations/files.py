"""Writing outputs without ever leaving a half-written file or folder behind."""
from __future__ import annotations

import fcntl
import os
import shutil
import tempfile
import time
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

    Files in `target` that the build does not produce (other editions, say) are kept. Two
    builds that finish at once take turns (a lock file .<target>.lock beside `target`), so the
    folder never mixes their files.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    with open(target.parent / f".{target.name}.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes, or the process dies
        for item in sorted(Path(staging).rglob("*")):
            if item.is_dir():
                continue
            dest = target / item.relative_to(staging)
            dest.parent.mkdir(parents=True, exist_ok=True)
            os.replace(item, dest)
    shutil.rmtree(staging, ignore_errors=True)


STALE_SECONDS = 3600  # a build takes seconds; a staging folder this old is a killed build's


def remove_stale(parent: Path, prefix: str, older_than: float = STALE_SECONDS) -> None:
    """Delete the folders `parent`/<prefix>* that were last touched more than `older_than`
    seconds ago: what a build killed before it could clean up leaves behind."""
    for folder in Path(parent).glob(f"{prefix}*"):
        try:
            if folder.is_dir() and time.time() - folder.stat().st_mtime > older_than:
                shutil.rmtree(folder, ignore_errors=True)
        except OSError:
            pass  # another build removed it first
