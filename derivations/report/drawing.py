"""Drawing a report's figures, here or in worker processes.

A figure is a Job: which drawing function, its arguments (plain data: lists, dicts, numbers) and
the file it writes, so that it can be sent to another process. matplotlib draws one figure at a
time per process, and the figures are independent, so a report's figures are drawn by a pool of
forked processes beside the text's conversion. A pool started at the beginning of a build
imports matplotlib in its processes while the build derives, so the building process never
imports it at all.
"""
from __future__ import annotations

import ctypes
import os
import signal
import time
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

# kind -> (module in this package, function); each function takes (*args, path, **kwargs)
KINDS = {
    "arm": ("figures", "arm_figure"),
    "spatial_arm": ("spatial_figures", "spatial_arm_figure"),
    "bars": ("figures", "bars_figure"),
    "placeholder": ("figures", "placeholder_figure"),
    "joint_velocity": ("motion_figures", "joint_velocity_figure"),
    "torque_norm": ("motion_figures", "torque_norm_figure"),
    "tracking_error": ("motion_figures", "tracking_error_figure"),
    "arm_strip": ("motion_figures", "arm_strip_figure"),
}


@dataclass(frozen=True)
class Job:
    kind: str
    args: tuple
    path: Path
    kwargs: dict[str, Any] = field(default_factory=dict)


def draw(job: Job) -> Path:
    """Write one figure. A job's `fonts` (font files) are fallbacks for the characters the
    figures' own font lacks, and a character no font has stops it (figures.fallback_fonts)."""
    from importlib import import_module
    from . import figures  # matplotlib: only in the processes that draw
    module, name = KINDS[job.kind]
    function = getattr(import_module(f"{__package__}.{module}"), name)
    kwargs = {k: v for k, v in job.kwargs.items() if k != FONTS}
    with figures.fallback_fonts(job.kwargs.get(FONTS, ()), figure=job.path.name):
        return function(*job.args, job.path, **kwargs)


FONTS = "fonts"  # a Job's keyword for its fallback font files, not passed to the function


def warm_up() -> None:
    """A worker's initializer: import the drawing modules and draw one small figure, which
    loads the fonts and builds matplotlib's mathtext parser, while the build derives. Only a
    head start: if it fails, the worker carries on, and the figure that fails says why."""
    import tempfile
    _die_with_parent()
    try:
        with tempfile.TemporaryDirectory(prefix="figures-warm-up-") as tmp:
            draw(Job("bars", (["q̈1"], {"warm-up": [1.0]}), Path(tmp) / "warm-up.svg",
                     {"ylabel": "q̈ (rad/s²)"}))
    except Exception:  # noqa: BLE001 - see the docstring
        pass


def _die_with_parent() -> None:
    """Ask Linux to end this worker when the process that forked it dies (even by SIGKILL),
    so that no figure worker outlives its build."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):
        pass  # not Linux: the worker ends when the pool is shut down


PR_SET_PDEATHSIG = 1


def pool(figures: int = 2) -> ProcessPoolExecutor | None:
    """Processes that draw figures, forked now, so call it before starting any thread; None
    where there is one core or no fork. One process for a few figures (the building process
    keeps the other core for the text's conversion), two for more (`figures` expected)."""
    if (os.cpu_count() or 1) < 2:
        return None
    workers = 1 if figures <= SMALL else 2
    import multiprocessing
    try:
        executor = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"),
                                       initializer=warm_up)
        executor.submit(os.getpid)  # forks every worker now, before any thread exists
    except (OSError, ValueError):
        return None
    return executor


SMALL = 3  # figures one worker draws in about the time pandoc takes to convert the text


class Drawing:
    """Figures being drawn: in `executor`'s processes from now on, or here when wait() is
    called if there is no executor."""

    def __init__(self, jobs: dict[str, Job], executor: ProcessPoolExecutor | None = None):
        self.jobs, self.executor = jobs, executor
        self.started, self.seconds = time.perf_counter(), 0.0
        self.futures: list[Future] = ([executor.submit(draw, job) for job in jobs.values()]
                                      if executor is not None else [])

    def wait(self) -> None:
        """Return when every figure is written; re-raise the first failure."""
        if self.executor is None:
            for job in self.jobs.values():
                draw(job)
        else:
            try:
                for future in self.futures:
                    future.result()
            except BaseException:
                self.stop()
                raise
        self.seconds = time.perf_counter() - self.started

    def stop(self) -> None:
        """Cancel the figures not started, and wait for those being drawn (they write files)."""
        for future in self.futures:
            future.cancel()
        for future in self.futures:
            if not future.cancelled():
                try:
                    future.exception()
                except BaseException:  # noqa: BLE001 - only waiting for it to end
                    pass
