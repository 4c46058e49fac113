"""Writing outputs without ever leaving a half-written file or folder behind."""
from __future__ import annotations

import ctypes
import errno
import fcntl
import os
import shutil
import stat
import tempfile
import time
from contextlib import contextmanager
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

    Files in `target` that the build does not produce (other editions, say) are kept: they are
    linked into `staging` first, and then the two folders are swapped in one atomic step
    (Linux's renameat2 RENAME_EXCHANGE), so that a reader, or a build killed at any moment, sees
    either the old folder or the new one, never a mix. Where the swap is not available the files
    are moved one by one. Two builds that finish at once take turns (a lock file
    .<target>.lock beside `target`).
    """
    target, staging = Path(target), Path(staging)
    with folder_lock(target):
        if not target.exists():
            os.chmod(staging, 0o777 & ~_umask())  # mkdtemp made it private
            os.rename(staging, target)
            return
        for item in sorted(target.rglob("*")):
            kept = staging / item.relative_to(target)
            if not item.is_file() or kept.exists() or _temporary(item):
                continue
            kept.parent.mkdir(parents=True, exist_ok=True)
            try:
                os.link(item, kept)
            except FileNotFoundError:
                continue  # gone meanwhile (not under the lock: another program's file)
            except OSError:
                shutil.copy2(item, kept)
        os.chmod(staging, stat.S_IMODE(target.stat().st_mode))
        if exchange(staging, target):
            shutil.rmtree(staging, ignore_errors=True)  # the old folder, now at staging's path
            return
        for item in sorted(staging.rglob("*")):
            if item.is_dir():
                continue
            dest = target / item.relative_to(staging)
            dest.parent.mkdir(parents=True, exist_ok=True)
            os.replace(item, dest)
    shutil.rmtree(staging, ignore_errors=True)


@contextmanager
def folder_lock(target: Path):
    """Hold the lock of the folder `target` (a file .<name>.lock beside it): the writers of a
    report folder take turns. Released when the block ends, or the process dies."""
    target = Path(target).resolve()
    target.parent.mkdir(parents=True, exist_ok=True)
    with open(target.parent / f".{target.name}.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def _temporary(path: Path) -> bool:
    """A file write_atomic has not finished (.<name>.<random>.tmp): never carried over."""
    return path.name.startswith(".") and path.name.endswith(".tmp")


def exchange(a: Path, b: Path) -> bool:
    """Swap two paths in one atomic step; False where the system cannot (not Linux, an old
    kernel, a file system without RENAME_EXCHANGE)."""
    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(str(a)), at_fdcwd, os.fsencode(str(b)),
                 rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP, errno.EXDEV):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _umask() -> int:
    """The process's umask, read without setting it (os.umask would, for every thread)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    return 0o022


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
