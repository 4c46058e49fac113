"""The figure of a spatial arm at its pose: three views and an isometric projection.

The views are orthographic, as in an engineering drawing: the front (x–z), the side (y–z),
the top (x–y), and an isometric view from (1, −1, 1) for the shape in space. Every panel has
the same scale. Projections are sums and products of doubles in Python, in a fixed order (no
BLAS, whose kernels differ between CPUs), so that the drawn coordinates are alike everywhere.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib
from matplotlib.figure import Figure
from matplotlib.legend_handler import HandlerPatch
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrow, FancyArrowPatch
from matplotlib.ticker import MultipleLocator

from .figures import (PALETTE, _INK, _RC, _WIDTH_IN, _arrow_handle, _com_marker, _math_text,
                      _nice_step, _number, _save)

Point = tuple[float, float, float]
# The isometric view's screen axes: right (1, 1, 0)/√2 and up (−1, 1, 2)/√6, seen from (1, −1, 1).
_R2, _R6 = math.sqrt(2.0), math.sqrt(6.0)
VIEWS = {  # name -> (horizontal axis, vertical axis) of the base frame, or "iso"
    "front": (0, 2), "side": (1, 2), "top": (0, 1), "iso": None}
AXIS_NAMES = "xyz"
_LABEL_KEYS = ("joint", "com", "end_effector", "pdd", "views")


def project(p: Sequence[float], view: str) -> tuple[float, float]:
    """A point of the base frame on a view's paper."""
    axes = VIEWS[view]
    if axes is None:
        x, y, z = (float(v) for v in p)
        return ((x + y) / _R2, (2.0 * z + y - x) / _R6)
    return (float(p[axes[0]]), float(p[axes[1]]))


def _distance(a: Sequence[float], b: Sequence[float]) -> float:
    return math.sqrt(sum((float(x) - float(y)) ** 2 for x, y in zip(a, b)))


def spatial_arm_figure(path_points, joints, coms, pdd, path: Path, *,
                       gravity: Sequence[float] = (0.0, 0.0, -1.0),
                       labels: Mapping[str, object] | None = None) -> Path:
    """Draw a spatial arm at its pose in four panels.

    path_points: (k, 3) the base, the corners of the links and the tool point, in metres;
    joints: (n, 3) each joint's place; coms: (n, 3) centres of mass; pdd: (3,) the desired
    acceleration of the tool point in m/s², drawn from it with a fixed length (a quarter of the
    arm's length) and its value in the legend. gravity is a direction only. labels may set the
    legend's words "joint", "com", "end_effector", the symbol "pdd" and the panels' names
    "views" (a mapping front/side/top/iso -> title). Returns path.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "arm.svg"
    >>> spatial_arm_figure([[0, 0, 0], [0, 0, 1], [1, 0, 1]], [[0, 0, 0], [0, 0, 1]],
    ...                    [[0, 0, 0.5], [0.5, 0, 1]], [0, 1, 0], out).name
    'arm.svg'
    """
    path_points = [tuple(float(v) for v in p) for p in path_points]
    joints = [tuple(float(v) for v in p) for p in joints]
    coms = [tuple(float(v) for v in p) for p in coms]
    pdd = tuple(float(v) for v in pdd)
    gravity = tuple(float(v) for v in gravity)
    for name, points in (("path_points", path_points), ("joints", joints), ("coms", coms)):
        if not points or any(len(p) != 3 or not all(map(math.isfinite, p)) for p in points):
            raise ValueError(f"{name}: expected finite 3-vectors (x, y, z) in metres")
    if len(path_points) < 2:
        raise ValueError("path_points: expected the base and at least the tool point")
    if len(pdd) != 3 or not all(map(math.isfinite, pdd)):
        raise ValueError(f"pdd: expected 3 finite components (x, y, z) in m/s^2, got {pdd!r}")
    if len(gravity) != 3 or not any(gravity):
        raise ValueError(f"gravity: expected a non-zero 3-vector direction, got {gravity!r}")
    labels = dict(labels or {})
    unknown = sorted(set(labels) - set(_LABEL_KEYS))
    if unknown:
        raise ValueError(f"labels: unknown key(s) {unknown}; accepted: {', '.join(_LABEL_KEYS)}")
    titles = {"front": "front (x–z)", "side": "side (y–z)", "top": "top (x–y)",
              "iso": "isometric"} | dict(labels.get("views", {}))
    pdd_symbol = _math_text(str(labels.get("pdd", r"$\ddot{\mathbf{p}}$")))

    length = sum(_distance(a, b) for a, b in zip(path_points, path_points[1:]))
    if length <= 0:
        raise ValueError("path_points: the arm has no length")
    tip = path_points[-1]
    norm = math.sqrt(sum(v * v for v in pdd))
    head = tuple(t + length / 4 * v / norm for t, v in zip(tip, pdd)) if norm > 0 else tip
    g_norm = math.sqrt(sum(v * v for v in gravity))
    g_unit = tuple(v / g_norm for v in gravity)

    # one scale for every panel: the largest extent of any view, and a margin
    drawn = [*path_points, *joints, *coms, head]
    spans = []
    for view in VIEWS:
        xs, ys = zip(*(project(p, view) for p in drawn))
        spans.append(max(max(xs) - min(xs), max(ys) - min(ys)))
    half = 0.5 * max(spans) + 0.12 * length

    with matplotlib.rc_context(_RC):
        fig = Figure()
        panel = 0.5 * _WIDTH_IN  # each panel a square of half the figure's width
        key_h, title_h, below = 0.42, 0.22, 0.34  # inches: the key, a title, ticks and label
        size = panel - 0.5
        height = 2 * (size + title_h + below) + key_h
        fig.set_size_inches(_WIDTH_IN, height)
        corners = {"front": (0, 1), "side": (1, 1), "top": (0, 0), "iso": (1, 0)}
        for view, (col, row) in corners.items():
            left = col * panel + 0.45
            bottom = key_h + row * (size + title_h + below) + below
            ax = fig.add_axes((left / _WIDTH_IN, bottom / height, size / _WIDTH_IN,
                               size / height))
            _panel(ax, view, path_points, joints, coms, tip, head, g_unit, half, drawn)
            ax.set_title(titles[view], gid=f"title-{view}", pad=3)

        joint_key = Line2D([], [], marker="o", markersize=6, markerfacecolor="white",
                           markeredgecolor=_INK, markeredgewidth=1.1, linestyle="none")
        com_key = (Line2D([], [], **_COM_DISC), Line2D([], [], **_COM_QUARTERS))
        ee_key = Line2D([], [], **_TIP)
        value = ", ".join(_number(v) for v in pdd)
        handles = [joint_key, com_key, ee_key,
                   FancyArrow(0, 0, 1, 0, color=PALETTE["vermillion"]) if norm > 0 else
                   Line2D([], [], linestyle="none")]
        names = [str(labels.get("joint", "joint")), str(labels.get("com", "centre of mass")),
                 str(labels.get("end_effector", "end effector")),
                 f"{pdd_symbol} = ({value}) m/s²"]
        fig.legend(handles, names, loc="lower center", bbox_to_anchor=(0.5, 0.02 / height),
                   ncols=2, frameon=False,
                   handler_map={FancyArrow: HandlerPatch(patch_func=_arrow_handle)},
                   handlelength=2.2, columnspacing=1.6)
        return _save(fig, path)


_COM_DISC = dict(marker="o", markersize=5.5, markerfacecolor="white", markeredgecolor=_INK,
                 markeredgewidth=0.8, linestyle="none")
_COM_QUARTERS = dict(marker=_com_marker(), markersize=5.5, markerfacecolor=_INK,
                     markeredgewidth=0, linestyle="none")
_TIP = dict(marker="o", markersize=7.5, markerfacecolor=PALETTE["orange"], markeredgecolor=_INK,
            markeredgewidth=1.1, linestyle="none")


def _panel(ax, view: str, path_points, joints, coms, tip, head, g_unit, half: float,
           drawn) -> None:
    """One view: the links, the joints, the centres of mass, the tool point and p̈, the
    gravity's direction in a corner, the base frame's axes (the isometric view)."""
    xs, ys = zip(*(project(p, view) for p in drawn))
    cx, cy = 0.5 * (max(xs) + min(xs)), 0.5 * (max(ys) + min(ys))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    axes = VIEWS[view]
    if axes is None:
        ax.set_xticks([])
        ax.set_yticks([])
    else:  # the same ticks in every view: the scale reads off any of them
        step = _nice_step(2.0 * half)
        ax.xaxis.set_major_locator(MultipleLocator(step))
        ax.yaxis.set_major_locator(MultipleLocator(step))
        ax.tick_params(labelsize=7, length=2.5, pad=1.5)
        ax.grid(True, color="#E4E4E4", linewidth=0.5, zorder=0)
        ax.set_axisbelow(True)
        ax.set_xlabel(f"{AXIS_NAMES[axes[0]]} (m)", labelpad=1)
        ax.set_ylabel(f"{AXIS_NAMES[axes[1]]} (m)", labelpad=1)
    line = [project(p, view) for p in path_points]
    ax.add_line(Line2D([p[0] for p in line], [p[1] for p in line], color=PALETTE["blue"],
                       linewidth=3.2, solid_capstyle="round", solid_joinstyle="round",
                       zorder=3, gid=f"links-{view}"))
    base = line[0]
    ax.add_line(Line2D([base[0]], [base[1]], marker="s", markersize=7, markerfacecolor="#DDDDDD",
                       markeredgecolor=_INK, markeredgewidth=1.0, linestyle="none", zorder=4,
                       gid=f"base-{view}"))
    for i, p in enumerate(joints):
        x, y = project(p, view)
        ax.add_line(Line2D([x], [y], marker="o", markersize=6, markerfacecolor="white",
                           markeredgecolor=_INK, markeredgewidth=1.1, linestyle="none",
                           zorder=5, gid=f"joint-{i + 1}-{view}"))
    for i, p in enumerate(coms):
        x, y = project(p, view)
        ax.add_line(Line2D([x], [y], zorder=5.2, gid=f"com-{i + 1}-{view}", **_COM_DISC))
        ax.add_line(Line2D([x], [y], zorder=5.3, **_COM_QUARTERS))
    t, h = project(tip, view), project(head, view)
    if _distance(t, h) > 1e-3 * half:  # p̈ along the line of sight draws no arrow
        ax.add_patch(FancyArrowPatch(t, h, arrowstyle="-|>", mutation_scale=11, linewidth=1.6,
                                     color=PALETTE["vermillion"], shrinkA=3.5, shrinkB=0,
                                     zorder=5.5, gid=f"pdd-{view}"))
    ax.add_line(Line2D([t[0]], [t[1]], zorder=6, gid=f"end-effector-{view}", **_TIP))
    # gravity, drawn where its direction shows (not along the line of sight)
    g = project(g_unit, view)
    g_len = math.hypot(*g)
    corner = (cx + 0.78 * half, cy + 0.72 * half)
    if g_len > 1e-6:
        ends = [(corner[0] - 0.12 * half * g[0] / g_len, corner[1] - 0.12 * half * g[1] / g_len),
                (corner[0] + 0.12 * half * g[0] / g_len, corner[1] + 0.12 * half * g[1] / g_len)]
        ax.add_patch(FancyArrowPatch(*ends, arrowstyle="-|>", mutation_scale=8, linewidth=1.0,
                                     color=_INK, shrinkA=0, shrinkB=0, zorder=6,
                                     gid=f"gravity-{view}"))
        ax.text(corner[0] - 0.14 * half, corner[1], r"$\mathbf{g}$", ha="center", va="center",
                fontsize=9)
    if axes is None:  # the base frame's axes at the lower left
        origin = (cx - 0.8 * half, cy - 0.8 * half)
        for k, name in enumerate(AXIS_NAMES):
            unit = [0.0, 0.0, 0.0]
            unit[k] = 0.16 * half
            dx, dy = project(unit, view)
            ax.add_patch(FancyArrowPatch(origin, (origin[0] + dx, origin[1] + dy),
                                         arrowstyle="-|>", mutation_scale=6, linewidth=0.8,
                                         color=_INK, shrinkA=0, shrinkB=0, zorder=6))
            ax.text(origin[0] + 1.35 * dx, origin[1] + 1.35 * dy, f"${name}$", ha="center",
                    va="center", fontsize=8)
