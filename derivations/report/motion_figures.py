"""Figures of a simulated motion over time: joint velocities per cost, ‖τ‖, tracking error, poses.

Like figures.py (whose style, palette and atomic, reproducible writer they share): functions take
plain numbers and strings, write one file by suffix, and give byte-identical output run to run.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .figures import _CM, _GREY, _INK, _RC, _SERIES_COLOURS, _WIDTH_IN, PALETTE, _math_text, _save

__all__ = ["joint_velocity_figure", "torque_norm_figure", "tracking_error_figure",
           "arm_strip_figure", "MAX_POINTS"]

MAX_POINTS = 4000  # samples drawn per series; denser series are thinned, keeping each stride's peak
_LOG_SPREAD = 10.0  # ‖τ‖ on a log axis when the series' peaks differ by more than this factor


def _series(name: str, t, v, columns: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float).reshape(-1)
    v = np.asarray(v, dtype=float)
    if v.ndim == 1:
        v = v[:, None]
    if v.shape[0] != t.shape[0]:
        raise ValueError(f"{name}: {t.shape[0]} times but {v.shape[0]} values")
    if columns is not None and v.shape[1] != columns:
        raise ValueError(f"{name}: expected {columns} columns, got {v.shape[1]}")
    if t.size < 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0):
        raise ValueError(f"{name}: times must be finite and increasing")
    return t, v


def _thin(t: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """At most about MAX_POINTS samples: per stride, the sample of largest |v| (peaks survive)."""
    N = len(t)
    if N <= MAX_POINTS:
        return t, v
    k = -(-N // (MAX_POINTS // 2))
    keep = {0, N - 1}
    for start in range(0, N, k):
        block = np.abs(v[start:start + k])
        keep.update((start + np.argmax(block, axis=0)).tolist())
        keep.update((start + np.argmin(block, axis=0)).tolist())
    idx = np.array(sorted(keep))
    return t[idx], v[idx]


def _check_costs(series: Mapping) -> None:
    if not series:
        raise ValueError("series: expected at least one cost (name -> (t, values)), got none")
    if len(series) > len(_SERIES_COLOURS):
        raise ValueError(f"series: at most {len(_SERIES_COLOURS)} costs, got {len(series)}")


def _mark_stop(ax, t_stop: float | None, gid: str, text: str = "stopped") -> None:
    if t_stop is None:
        return
    ax.axvline(t_stop, color=PALETTE["vermillion"], linewidth=0.9, linestyle=(0, (3, 2)),
               zorder=4, gid=gid)
    ax.annotate(text, xy=(t_stop, 1), xycoords=("data", "axes fraction"), xytext=(-3, -3),
                textcoords="offset points", ha="right", va="top", fontsize=7,
                color=PALETTE["vermillion"])


def _tidy(ax) -> None:
    ax.grid(True, color="#E4E4E4", linewidth=0.6, zorder=0)
    ax.set_axisbelow(True)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)


def joint_velocity_figure(series: Mapping[str, tuple[Sequence[float], Sequence]], path: Path, *,
                          stops: Mapping[str, float | None] | None = None,
                          title: str | None = None, duration: float | None = None,
                          xlabel: str = "t (s)", stopped: str = "stopped") -> Path:
    """Small multiples: one panel per cost, the joint velocities q̇_i(t) (rad/s) in each.

    series maps a cost to (t (N,), q̇ (N, n)); stops maps a cost to the time its simulation
    stopped (None: it ran to the end), drawn as a dashed line named `stopped`. Each panel has
    its own y scale, so that a bounded motion stays readable beside a whiplash. Returns path.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "qd.svg"
    >>> joint_velocity_figure({"joint": ([0, 1], [[0, 0], [1, -1]])}, out).name
    'qd.svg'
    """
    _check_costs(series)
    data = {str(c): _series(f"series[{c!r}]", *tv) for c, tv in series.items()}
    n = {v.shape[1] for _, v in data.values()}
    if len(n) != 1:
        raise ValueError(f"series: every cost needs the same number of joints, got {sorted(n)}")
    n = n.pop()
    stops = dict(stops or {})
    end = duration if duration is not None else max(float(t[-1]) for t, _ in data.values())
    k = len(data)
    with matplotlib.rc_context(_RC):
        fig = Figure(figsize=(_WIDTH_IN, (2.2 + 2.6 * k) * _CM + (0.3 if title else 0)),
                     layout="constrained")
        axes = fig.subplots(k, 1, sharex=True, squeeze=False)[:, 0]
        for ax, (cost, (t, v)) in zip(axes, data.items()):
            tt, vv = _thin(t, v)
            for i in range(n):
                ax.plot(tt, vv[:, i], color=PALETTE[_SERIES_COLOURS[i % len(_SERIES_COLOURS)]],
                        linewidth=0.9, label=_math_text(f"q̇{i + 1}"), gid=f"{cost}-qd-{i + 1}")
            ax.axhline(0, color=_INK, linewidth=0.6, zorder=2)
            _mark_stop(ax, stops.get(cost), f"{cost}-stop", stopped)
            ax.set_title(_math_text(cost), loc="left", fontsize=9, pad=2)
            ax.set_ylabel("rad/s")
            ax.set_xlim(0, end)
            _tidy(ax)
        axes[-1].set_xlabel(xlabel)
        if title:
            fig.suptitle(_math_text(title), fontsize=10)
        handles = [Line2D([], [], color=PALETTE[_SERIES_COLOURS[i % len(_SERIES_COLOURS)]],
                          linewidth=1.2) for i in range(n)]
        fig.legend(handles, [_math_text(f"q̇{i + 1}") for i in range(n)],
                   loc="outside lower center", ncols=n, frameon=False, handlelength=1.6)
        return _save(fig, path)


def torque_norm_figure(series: Mapping[str, tuple[Sequence[float], Sequence[float]]], path: Path,
                       *, stops: Mapping[str, float | None] | None = None,
                       log: bool | None = None, title: str | None = None,
                       ylabel: str = "‖τ‖ (N·m)", duration: float | None = None,
                       xlabel: str = "t (s)", band: tuple[float, str] | None = None) -> Path:
    """‖τ(t)‖ of every cost on one axis; log: None chooses a log axis when the costs' peaks
    differ by more than a factor 10; band (floor, words): a grey band up to the floor, named by
    the words, a decade high on the log axis. Returns path.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "tau.svg"
    >>> torque_norm_figure({"joint": ([0, 1], [1, 2]), "torque": ([0, 1], [1, 900])}, out).name
    'tau.svg'
    """
    _check_costs(series)
    data = {str(c): _series(f"series[{c!r}]", *tv, columns=1) for c, tv in series.items()}
    peaks = [float(np.nanmax(v)) if np.any(np.isfinite(v)) else 0.0 for _, v in data.values()]
    positive = [p for p in peaks if p > 0]
    if log is None:
        log = bool(positive) and max(positive) / min(positive) > _LOG_SPREAD
    stops = dict(stops or {})
    end = duration if duration is not None else max(float(t[-1]) for t, _ in data.values())
    with matplotlib.rc_context(_RC):
        fig = Figure(figsize=(_WIDTH_IN, 6.5 * _CM + (0.3 if title else 0)), layout="constrained")
        ax = fig.add_subplot()
        for j, (cost, (t, v)) in enumerate(data.items()):
            tt, vv = _thin(t, v)
            ax.plot(tt, vv[:, 0], color=PALETTE[_SERIES_COLOURS[j]], linewidth=1.0,
                    label=_math_text(cost), gid=f"{cost}-tau-norm")
            if stops.get(cost) is not None:
                ax.plot([t[-1]], [v[-1, 0]], marker="x", color=PALETTE[_SERIES_COLOURS[j]],
                        markersize=6, linestyle="none", zorder=5, gid=f"{cost}-stop")
        ax.set_gid("tau-axes-log" if log else "tau-axes-linear")
        if log:
            ax.set_yscale("log")
            low = min(positive) / 100 if positive else 1e-3
            ax.set_ylim(bottom=max(low, min(float(np.nanmin(np.where(v > 0, v, np.inf)))
                                           for _, v in data.values()) / 2))
        else:
            ax.set_ylim(bottom=0)
        if band is not None:
            floor, words = band
            bottom = floor / 10 if log else 0.0
            ax.set_ylim(bottom=bottom, top=max(ax.get_ylim()[1], floor * (10 if log else 2)))
            ax.axhspan(bottom, floor, color="#EDEDED", linewidth=0, zorder=0.5, gid="unresolved")
            ax.annotate(words, xy=(0, floor), xycoords=("axes fraction", "data"), xytext=(4, -3),
                        textcoords="offset points", ha="left", va="top", fontsize=7,
                        color=_GREY)
        ax.set_xlim(0, end)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(_math_text(ylabel))
        if title:
            ax.set_title(_math_text(title))
        _tidy(ax)
        fig.legend(loc="outside lower center", ncols=min(len(data), 4), frameon=False,
                   handlelength=1.6)
        return _save(fig, path)


def tracking_error_figure(series: Mapping[str, tuple[Sequence[float], Sequence[float]]],
                          path: Path, *, stops: Mapping[str, float | None] | None = None,
                          title: str | None = None,
                          ylabel: str = r"$\Vert \mathbf{p} - \mathbf{p}_d \Vert$ (m)",
                          floor: float = 1e-16, duration: float | None = None,
                          xlabel: str = "t (s)",
                          unresolved: str = "below the integration's accuracy") -> Path:
    """The end-effector position error over time, every cost on one log axis; errors under
    `floor` (what the integration resolves) are drawn at the floor, over a grey band named
    `unresolved`. Returns path."""
    clipped = {c: (t, np.maximum(np.asarray(v, dtype=float), floor)) for c, (t, v) in
               series.items()}
    return torque_norm_figure(clipped, path, stops=stops, log=True, title=title, ylabel=ylabel,
                              duration=duration, xlabel=xlabel, band=(floor, unresolved))


def arm_strip_figure(strips: Mapping[str, Sequence], path_xy: Sequence, path: Path, *,
                     title: str | None = None, axes: Sequence[str] = ("x", "y")) -> Path:
    """A few poses of the arm overlaid along the end-effector path, one panel per cost.

    strips maps a cost to poses (K, n+1, 2): joint positions base first, tip last, in time order
    (drawn from light to dark); path_xy (P, 2) is the commanded path; `axes`, the names of
    the plane's two coordinates (a spatial arm's poses projected on it). Returns path.
    """
    if not strips:
        raise ValueError("strips: expected at least one cost (name -> poses), got none")
    names = tuple(axes)
    poses = {}
    for cost, arr in strips.items():
        a = np.asarray(arr, dtype=float)
        if a.ndim != 3 or a.shape[2] != 2 or a.shape[1] < 2 or a.shape[0] < 1:
            raise ValueError(f"strips[{cost!r}]: expected poses (K, n+1, 2), got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"strips[{cost!r}]: positions must be finite")
        poses[str(cost)] = a
    trace = np.asarray(path_xy, dtype=float)
    if trace.ndim != 2 or trace.shape[1] != 2:
        raise ValueError(f"path_xy: expected (P, 2) points, got shape {trace.shape}")
    pts = np.vstack([a.reshape(-1, 2) for a in poses.values()] + [trace])
    lo, hi = pts.min(0), pts.max(0)
    pad = 0.08 * float((hi - lo).max())
    lo, hi = lo - pad, hi + pad
    k = len(poses)
    cols = min(k, 2)
    rows = -(-k // cols)
    # Each panel's plot keeps the path's aspect: its height follows from the width left beside
    # the y axis' labels, and each row adds its title and the space between rows; the last row
    # its x axis' labels. Rows too short would squeeze the plots and clip what they draw.
    box_w = _WIDTH_IN / cols - 0.6
    box_h = box_w * (hi[1] - lo[1]) / (hi[0] - lo[0])
    height = rows * (box_h + 0.4) + 0.45 + (0.3 if title else 0)
    with matplotlib.rc_context(_RC):
        fig = Figure(figsize=(_WIDTH_IN, height), layout="constrained")
        grid = fig.subplots(rows, cols, squeeze=False, sharex=True, sharey=True)
        for idx, ax in enumerate(grid.flat):
            if idx >= k:
                ax.set_visible(False)
                continue
            cost, a = list(poses.items())[idx]
            ax.plot(trace[:, 0], trace[:, 1], color=PALETTE["orange"], linewidth=1.0,
                    linestyle=(0, (4, 2)), zorder=2, gid=f"{cost}-path")
            K = len(a)
            for j, joints in enumerate(a):
                shade = 0.25 + 0.75 * (j + 1) / K
                ax.plot(joints[:, 0], joints[:, 1], color=PALETTE["blue"], alpha=shade,
                        linewidth=1.6, marker="o", markersize=2.5, markerfacecolor="white",
                        markeredgewidth=0.6, zorder=3, gid=f"{cost}-pose-{j + 1}")
            ax.plot([0], [0], marker="s", color=_GREY, markersize=4, zorder=4)
            ax.set_aspect("equal", adjustable="box")
            ax.set_xlim(lo[0], hi[0])
            ax.set_ylim(lo[1], hi[1])
            ax.set_title(_math_text(cost), loc="left", fontsize=9, pad=2)
            _tidy(ax)
        for ax in grid[-1]:
            ax.set_xlabel(f"{names[0]} (m)")
        for ax in grid[:, 0]:
            ax.set_ylabel(f"{names[1]} (m)")
        if title:
            fig.suptitle(_math_text(title), fontsize=10)
        return _save(fig, path)


def motion_figures(motions: Mapping, out_dir: Path, *, poses: Mapping | None = None,
                   path_xy=None, prefix: str = "trajectory", suffix: str = ".svg",
                   duration: float | None = None) -> dict[str, Path]:
    """All figures of a set of motions (objects with t, qd, tau_norm, position_error, stop, as
    trajectory.Motion), named <prefix>-<what><suffix> in out_dir. poses and path_xy (from
    trajectory.arm_poses and the reference path) add the pose strip."""
    out_dir = Path(out_dir)
    stops = {c: (m.stop.time if m.stop is not None else None) for c, m in motions.items()}
    files = {
        "joint_velocities": joint_velocity_figure(
            {c: (m.t, m.qd) for c, m in motions.items()}, out_dir / f"{prefix}-qd{suffix}",
            stops=stops, duration=duration),
        "torque_norm": torque_norm_figure(
            {c: (m.t, m.tau_norm) for c, m in motions.items()},
            out_dir / f"{prefix}-tau{suffix}", stops=stops, duration=duration),
        "tracking_error": tracking_error_figure(
            {c: (m.t, m.position_error) for c, m in motions.items()},
            out_dir / f"{prefix}-error{suffix}", stops=stops, duration=duration),
    }
    if poses is not None and path_xy is not None:
        files["poses"] = arm_strip_figure(poses, path_xy, out_dir / f"{prefix}-poses{suffix}")
    return files
