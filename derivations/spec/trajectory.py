"""The assignment's `trajectory:` section, read and validated when the assignment is loaded.

The section becomes an immutable `Trajectory`: a path (line or circle) from the tip's position at
the assignment's pose, a time law s(t), the output step, the costs to simulate, and optional
feedback, stop rules and integrator settings. The start point comes from plain forward kinematics
at the parameter values; while a link length has no value it is unknown, and what depends on it
(where a `by:` line ends, a circle's centre, the workspace) waits until it is given.

    read_trajectory ─► Trajectory(route, start) ─► .path (Line | Circle) ─► .reference(t)
"""
from __future__ import annotations

import functools
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import sympy as sp

from ..errors import InputError
from .expressions import ACCEPTED as EXPRESSIONS
from .expressions import parse_expression

__all__ = [
    "TRAJECTORY_KEYS", "TrajectoryError", "TimeLaw", "Line", "Circle", "LineSpec", "CircleSpec",
    "Feedback", "StopRules", "Integrator", "Trajectory", "read_trajectory", "check_workspace",
    "lengths_at", "start_point", "start_velocity", "initial_rate",
]

TRAJECTORY_KEYS = {"path", "law", "duration", "dt", "costs", "feedback", "stop", "integrator"}
PATH_KINDS = ("line", "circle")
LAW_KINDS = ("quintic", "cycloidal", "constant_speed")
METHODS = ("DOP853", "RK45", "Radau", "LSODA", "BDF")


class TrajectoryError(ValueError):
    """Bad trajectory input: `key` is the dotted field below `trajectory`, `accepted` what would do.

    The loader maps it to InputError with `as_input_error(file, lines)`.
    """

    def __init__(self, key: str, message: str, accepted: str | None = None):
        self.key, self.message, self.accepted = key, message, accepted
        text = f"trajectory.{key}: {message}" if key else f"trajectory: {message}"
        super().__init__(text + (f" (accepted: {accepted})" if accepted else ""))

    def as_input_error(self, file: str | None = None,
                       lines: Mapping[str, int] | None = None) -> InputError:
        key = f"trajectory.{self.key}" if self.key else "trajectory"
        line, up = None, key
        while lines is not None and up:  # the nearest key the file spells out
            line = lines.get(up)
            parent = re.sub(r"(\.[^.\[]*|\[\d+\])$", "", up)
            if line is not None or parent == up:
                break
            up = parent
        return InputError(self.message, file=file, key=key, line=line, accepted=self.accepted)


# --- time laws --------------------------------------------------------------------------------

@dataclass(frozen=True)
class TimeLaw:
    """s(t) from 0 to 1 over [0, T], with ṡ = s̈ = 0 at both ends.

    quintic         s = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/T
    cycloidal       s = τ − sin(2πτ)/(2π)
    constant_speed  ṡ rises along a smootherstep over `ramp` seconds, stays at 1/(T − ramp),
                    and falls the same way (so s̈ is continuous and ṡ is constant in between)

    >>> law = TimeLaw("quintic", 2.0)
    >>> [float(x) for x in law(1.0)]  # half-way: s = ½, the peak speed 15/(8T), no acceleration
    [0.5, 0.9375, 0.0]
    """
    kind: str
    duration: float
    ramp: float = 0.0
    rate: float = 0.0  # ṡ(0): the path's start at the speed the tip already has

    def __call__(self, t):
        """(s, ṡ, s̈) at t (a float or an array); t is clipped to [0, T].

        With an initial `rate` σ the law gains σT·b(t/T), b(u) = u(1 − u)³(1 + 3u): b has
        b(0) = b(1) = 0, b′(0) = 1 and b′(1) = b″(0) = b″(1) = 0, so ṡ(0) = σ and every
        other end condition of the law is kept."""
        s, sd, sdd = self._at_rest(t)
        if not self.rate:
            return s, sd, sdd
        T = self.duration
        u = np.clip(np.asarray(t, dtype=float), 0.0, T) / T
        b = u - 6 * u**3 + 8 * u**4 - 3 * u**5
        db = 1 - 18 * u**2 + 32 * u**3 - 15 * u**4
        ddb = -36 * u + 96 * u**2 - 60 * u**3
        return s + self.rate * T * b, sd + self.rate * db, sdd + self.rate * ddb / T

    def _at_rest(self, t):
        T = self.duration
        t = np.clip(np.asarray(t, dtype=float), 0.0, T)
        if self.kind == "quintic":
            u = t / T
            return (u**3 * (10 - 15 * u + 6 * u**2),
                    30 * u**2 * (1 - u) ** 2 / T,
                    60 * u * (1 - u) * (1 - 2 * u) / T**2)
        if self.kind == "cycloidal":
            u = t / T
            w = 2 * np.pi * u
            return (u - np.sin(w) / (2 * np.pi), (1 - np.cos(w)) / T, 2 * np.pi * np.sin(w) / T**2)
        if self.kind == "constant_speed":
            R = self.ramp
            v = 1.0 / (T - R)
            # rising ramp on [0, R]: ṡ = v·σ(x), x = t/R, σ = 6x⁵ − 15x⁴ + 10x³
            x = np.clip(t / R, 0, 1)
            up_s = v * R * x**4 * (x**2 - 3 * x + 2.5)
            up_v = v * x**3 * (6 * x**2 - 15 * x + 10)
            up_a = v / R * 30 * x**2 * (1 - x) ** 2
            # the falling ramp mirrors the rising one: s(t) = 1 − s_up(T − t)
            y = np.clip((T - t) / R, 0, 1)
            dn_s = 1 - v * R * y**4 * (y**2 - 3 * y + 2.5)
            dn_v = v * y**3 * (6 * y**2 - 15 * y + 10)
            dn_a = -v / R * 30 * y**2 * (1 - y) ** 2
            mid = (t > R) & (t < T - R)
            first = t <= R
            s = np.where(first, up_s, np.where(mid, v * (t - R / 2), dn_s))
            sd = np.where(first, up_v, np.where(mid, v, dn_v))
            sdd = np.where(first, up_a, np.where(mid, 0.0, dn_a))
            return s, sd, sdd
        raise ValueError(f"unknown time law {self.kind!r}")


# --- paths ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Line:
    """p(s) = start + s (end − start), in the task's coordinates (two in the plane; those of a
    spatial arm's task)."""
    start: tuple[float, ...]
    end: tuple[float, ...]

    def __call__(self, s):
        """(p, dp/ds, d²p/ds²), each (..., k) for k coordinates."""
        s = np.asarray(s, dtype=float)[..., None]
        a, d = np.asarray(self.start), np.subtract(self.end, self.start)
        k = (len(self.start),)
        return a + s * d, np.broadcast_to(d, s.shape[:-1] + k), np.zeros(s.shape[:-1] + k)

    def describe(self) -> str:
        def point(p):
            return "(" + ", ".join(f"{x:.4g}" for x in p) + ")"
        return f"a straight line from {point(self.start)} m to {point(self.end)} m"


@dataclass(frozen=True)
class Circle:
    """p(s) = centre + r (cos φ, sin φ), φ = start_angle + 2π·turns·s (turns > 0: anticlockwise)."""
    centre: tuple[float, float]
    radius: float
    start_angle: float
    turns: float

    def __call__(self, s):
        s = np.asarray(s, dtype=float)
        w = 2 * np.pi * self.turns
        phi = self.start_angle + w * s
        e = np.stack([np.cos(phi), np.sin(phi)], -1)
        n = np.stack([-np.sin(phi), np.cos(phi)], -1)
        return np.asarray(self.centre) + self.radius * e, self.radius * w * n, -self.radius * w**2 * e

    def describe(self) -> str:
        return (f"a circle of radius {self.radius:.4g} m about ({self.centre[0]:.4g}, "
                f"{self.centre[1]:.4g}) m, {self.turns:g} turn(s)")


@dataclass(frozen=True)
class LineSpec:
    """A line as the file gives it: to a point (`to`), by a displacement (`by`), or of a
    `length` along the tip's initial velocity; exactly one."""
    to: tuple[float, ...] | None = None
    by: tuple[float, ...] | None = None
    length: float | None = None

    def along(self, velocity: tuple[float, ...] | None) -> LineSpec:
        """The line with `length` made a displacement along `velocity` (the tip's at t = 0)."""
        if self.length is None:
            return self
        speed = math.hypot(*velocity) if velocity is not None else 0.0
        if speed == 0:
            raise TrajectoryError("path.length", "a line of a length runs along the tip's "
                                  "initial velocity, and the tip starts at rest",
                                  "to: [x, y] or by: [dx, dy] for an arm at rest")
        return LineSpec(by=tuple(self.length * v / speed for v in velocity))

    def at(self, start: tuple[float, ...]) -> Line:
        if self.length is not None:
            raise ValueError("a line of a length is placed by `along` first")
        end = self.to if self.to is not None else tuple(a + b for a, b in zip(start, self.by))
        if math.dist(end, start) == 0:
            raise TrajectoryError("path", "the line has zero length",
                                  "a target other than the start point ("
                                  + ", ".join(f"{x:.6g}" for x in start) + ")")
        return Line(tuple(start), tuple(end))


@dataclass(frozen=True)
class CircleSpec:
    """A circle as the file gives it: about a `centre` (the start point fixes the radius), or of a
    `radius` with the start point seen at `start_angle` from the centre."""
    turns: float
    centre: tuple[float, float] | None = None
    radius: float | None = None
    start_angle: float = 0.0

    def at(self, start: tuple[float, float]) -> Circle:
        if self.centre is None:
            a, r = self.start_angle, self.radius
            return Circle((start[0] - r * math.cos(a), start[1] - r * math.sin(a)), r, a,
                          self.turns)
        cx, cy = self.centre
        radius = math.hypot(start[0] - cx, start[1] - cy)
        if radius == 0:
            raise TrajectoryError("path.centre", "the centre is the start point",
                                  "a centre away from the start point")
        return Circle(self.centre, radius, math.atan2(start[1] - cy, start[0] - cx), self.turns)


# --- the trajectory ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Feedback:
    """p̈_cmd = p̈_d + Kd (ṗ_d − ṗ) + Kp (p_d − p); off unless the input asks for it."""
    kp: float
    kd: float


@dataclass(frozen=True)
class StopRules:
    """When a cost's simulation stops early.

    sigma_min: σ_min(J) below this fraction of the reach Σl (the pose is nearly singular);
    max_joint_speed: ‖q̇‖ above this (rad/s): a blow-up, far beyond what any task here needs.
    """
    sigma_min: float = 1e-3
    max_joint_speed: float = 100.0


@dataclass(frozen=True)
class Integrator:
    """solve_ivp settings. DOP853 (explicit Runge–Kutta 8(5,3)) because the bounded motions are
    smooth and not stiff, and an 8th-order method reaches rtol 1e-9 in few, long steps; a blow-up
    shows as a shrinking step, which the speed bound in StopRules cuts short."""
    method: str = "DOP853"
    rtol: float = 1e-9
    atol: float = 1e-9


@dataclass(frozen=True)
class Trajectory:
    """The validated section. `route` is the path as given; `start` the tip at the assignment's
    pose (m), None while a link length has no value; `path` the two together."""
    route: LineSpec | CircleSpec
    start: tuple[float, float] | None
    law: TimeLaw
    dt: float
    costs: tuple[str, ...]
    feedback: Feedback | None = None
    stop: StopRules = field(default_factory=StopRules)
    integrator: Integrator = field(default_factory=Integrator)

    @functools.cached_property
    def path(self) -> Line | Circle:
        if self.start is None:
            raise ValueError("the path starts at the tip, and the tip's position needs a value "
                             "for every link length")
        return self.route.at(self.start)

    def starting_at(self, start: Sequence[float]) -> Trajectory:
        """The same trajectory from `start` (raises TrajectoryError if the path then fails)."""
        moved = replace(self, start=tuple(float(x) for x in start))
        moved.path  # noqa: B018  (what depends on the start is checked here)
        return moved

    @property
    def duration(self) -> float:
        return self.law.duration

    def times(self) -> np.ndarray:
        """Output times 0, dt, 2dt, … and T itself (the last interval may be shorter)."""
        T, dt = self.duration, self.dt
        steps = int(math.floor(T / dt * (1 + 1e-12)))
        t = np.arange(steps + 1) * dt
        if T - t[-1] > 1e-9 * T:
            t = np.append(t, T)
        t[-1] = min(t[-1], T)
        return t

    def reference(self, t):
        """(p_d, ṗ_d, p̈_d) at t: p = path(s), ṗ = p′ṡ, p̈ = p″ṡ² + p′s̈."""
        s, sd, sdd = self.law(t)
        p, dp, ddp = self.path(s)
        sd, sdd = np.asarray(sd)[..., None], np.asarray(sdd)[..., None]
        return p, dp * sd, ddp * sd**2 + dp * sdd

    def describe(self) -> str:
        law = self.law.kind.replace("_", " ") + (f" (ramps of {self.law.ramp:g} s)"
                                                 if self.law.kind == "constant_speed" else "")
        return f"{self.path.describe()} in {self.duration:g} s, {law} time law"


# --- the start point ----------------------------------------------------------------------------

def lengths_at(lengths: Sequence[sp.Expr], values: Mapping) -> list[float] | None:
    """The link lengths in metres, or None if one of them needs a parameter without a value."""
    at = [sp.sympify(x).subs(values) for x in lengths]
    return None if any(x.free_symbols for x in at) else [float(x) for x in at]


def start_point(lengths: Sequence[float], q: Sequence[sp.Expr]) -> tuple[float, float]:
    """The tip at the pose q: p = Σ_j l_j (cos θ_j, sin θ_j), θ_j = q_1 + … + q_j, in floats.

    >>> start_point([1.0, 1.0], [0, sp.pi / 2])
    (1.0, 1.0)
    """
    theta = x = y = 0.0
    for length, angle in zip(lengths, q):
        theta += float(angle)
        x += length * math.cos(theta)
        y += length * math.sin(theta)
    return x, y


def start_velocity(lengths: Sequence[float], q: Sequence[sp.Expr],
                   qd: Sequence[sp.Expr]) -> tuple[float, float]:
    """The tip's velocity J(q)q̇ (m/s): Σ_j l_j ω_j (−sin θ_j, cos θ_j), ω_j = q̇_1 + … + q̇_j.

    >>> start_velocity([1.0, 1.0], [0, sp.pi / 2], [1, 0])
    (-1.0, 1.0)
    """
    theta = omega = x = y = 0.0
    for length, angle, rate in zip(lengths, q, qd):
        theta += float(angle)
        omega += float(rate)
        x -= length * omega * math.sin(theta)
        y += length * omega * math.cos(theta)
    return x, y


ALIGNED = 1e-9  # |sin| of the angle between the tip's initial velocity and the path's start


def initial_rate(path: Line | Circle, velocity: tuple[float, float]) -> float:
    """ṡ(0) with which the path continues the tip's initial velocity (0 at rest); a
    TrajectoryError saying how to make them agree when the velocity is not along the path."""
    speed = math.hypot(*velocity)
    _, tangent, _ = path(0.0)
    t = [float(x) for x in tangent]
    norm = math.hypot(*t)
    if speed <= 1e-12 * max(norm, 1.0):
        return 0.0
    dot = sum(v * x for v, x in zip(velocity, t))
    # the sine of the angle between them: the part of the velocity across the tangent
    cross = math.hypot(*(v - dot / norm**2 * x for v, x in zip(velocity, t))) / speed
    if abs(cross) > ALIGNED or dot <= 0:
        shown = ", ".join(f"{v:.6g}" for v in velocity)
        along = ", ".join(f"{x / norm:.6g}" for x in t)
        raise TrajectoryError(
            "path", f"the tip starts moving with J(q)q̇ = ({shown}) m/s (state.qd), but the "
            f"path starts along ({along}): the motion would begin with a jump in the tip's "
            "velocity",
            "a line {kind: line, length: l} along the initial velocity, a line `by:` or a "
            "circle that starts in its direction, or state.qd with qd = 0 (at rest) or with "
            "the tip moving along the path")
    return speed / norm


# --- reading the section ------------------------------------------------------------------------

def read_trajectory(data: Mapping, *, start: Sequence[float] | None, costs: Sequence[str],
                    lengths: Sequence[float] | None = None,
                    symbols: Mapping[str, sp.Symbol] | None = None,
                    values: Mapping | None = None,
                    velocity: Sequence[float] | None = None,
                    axes: Sequence[str] = ("x", "y")) -> Trajectory:
    """Validate the `trajectory:` mapping. start: the tip position at the assignment's pose (m),
    None if unknown; costs: the assignment's cost ids (the default, and what `costs` may name);
    lengths: the link lengths (m), to refuse a path the arm cannot reach; symbols, values: the
    assignment's parameters, so that numbers may be expressions such as "l/2" or "pi/3";
    velocity: the tip's velocity J(q)q̇ at the start (m/s), which the path must continue:
    refused unless it runs along the path's start, whose time law then starts at that speed;
    axes: the coordinates of the path's points (the plane's, or those a spatial arm's task
    prescribes).

    >>> tr = read_trajectory({"path": {"kind": "line", "by": [-1, 0]}, "duration": 5,
    ...                       "dt": "0.01"}, start=(2.0, 0.5), costs=["joint"])
    >>> tr.path.end, tr.law.kind, len(tr.times())
    ((1.0, 0.5), 'quintic', 501)
    """
    r = _Fields(symbols or {}, values or {}, axes)
    top = r.mapping(data, "", TRAJECTORY_KEYS, {"path", "duration"})
    T = r.positive(top["duration"], "duration", "s")
    dt = r.positive(top.get("dt", min(0.01, T / 100)), "dt", "s")
    if dt > T:
        raise TrajectoryError("dt", f"the output step {dt:g} s is longer than the duration {T:g} s",
                              accepted="0 < dt <= duration")
    if T / dt > 1e7:
        raise TrajectoryError("dt", f"{T / dt:.3g} output steps are too many",
                              accepted="at most 10 million steps (duration/dt)")
    route = _route(r, top["path"])
    if isinstance(route, LineSpec):
        route = route.along(None if velocity is None else tuple(map(float, velocity)))
    law = _law(r, top.get("law", "quintic"), T)
    if start is not None:
        start = tuple(float(x) for x in start)
        path = route.at(start)  # what the start decides: a zero-length line, a centre at it
        if velocity is not None:
            law = replace(law, rate=initial_rate(path, tuple(map(float, velocity))))
    costs = _cost_ids(top.get("costs"), tuple(costs))
    feedback = None
    if top.get("feedback") is not None:
        fb = r.mapping(top["feedback"], "feedback", {"kp", "kd"}, {"kp", "kd"})
        feedback = Feedback(r.nonnegative(fb["kp"], "feedback.kp", "1/s²"),
                            r.nonnegative(fb["kd"], "feedback.kd", "1/s"))
    stop = StopRules()
    if top.get("stop") is not None:
        st = r.mapping(top["stop"], "stop", {"sigma_min", "max_joint_speed"})
        stop = StopRules(
            r.positive(st.get("sigma_min", stop.sigma_min), "stop.sigma_min", "of the reach"),
            r.positive(st.get("max_joint_speed", stop.max_joint_speed), "stop.max_joint_speed",
                       "rad/s"))
        if stop.sigma_min >= 1:
            raise TrajectoryError("stop.sigma_min", f"{stop.sigma_min:g} is not below 1",
                                  accepted="a fraction of the reach, 0 < sigma_min < 1, e.g. 1e-3")
    integrator = Integrator()
    if top.get("integrator") is not None:
        it = r.mapping(top["integrator"], "integrator", {"method", "rtol", "atol"})
        method = it.get("method", integrator.method)
        if method not in METHODS:
            raise TrajectoryError("integrator.method", f"unknown method {method!r}",
                                  accepted=", ".join(METHODS))
        integrator = Integrator(method, r.positive(it.get("rtol", integrator.rtol),
                                                   "integrator.rtol", ""),
                                r.positive(it.get("atol", integrator.atol), "integrator.atol", ""))
    trajectory = Trajectory(route, start, law, dt, costs, feedback, stop, integrator)
    if start is not None and lengths is not None:
        check_workspace(trajectory, lengths)
    return trajectory


class _Fields:
    """Typed reads of the trajectory mapping, raising TrajectoryError with the field's name."""

    def __init__(self, symbols, values, axes=("x", "y")):
        self.symbols, self.values = dict(symbols), dict(values)
        self.axes = tuple(axes)  # the coordinates a point has: the task's

    def mapping(self, value, key: str, allowed: set[str], required: set[str] = frozenset()):
        accepted = "keys " + ", ".join(sorted(allowed))
        if not isinstance(value, Mapping):
            raise TrajectoryError(key, f"expected a mapping, got {_kind(value)}", accepted)
        for k in value:
            if k not in allowed:
                raise TrajectoryError(_join(key, str(k)), f"unknown key {k!r}", accepted)
        for k in sorted(required):
            if k not in value:
                raise TrajectoryError(key, f"missing key {k!r}", accepted)
        return value

    def number(self, value, key: str) -> float:
        if isinstance(value, bool) or value is None:
            raise TrajectoryError(key, f"expected a number, got {_kind(value)}",
                                  "a number or an expression: " + EXPRESSIONS)
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            x = float(value)
        else:
            try:
                e = parse_expression(value, self.symbols).subs(self.values)
            except InputError as exc:
                raise TrajectoryError(key, exc.message, exc.accepted) from None
            if e.free_symbols:
                raise TrajectoryError(key, "needs a value for " + ", ".join(
                    sorted(map(str, e.free_symbols))), "parameters that have values")
            x = float(e)
        if not math.isfinite(x):
            raise TrajectoryError(key, f"expected a finite number, got {x}")
        return x

    def positive(self, value, key: str, unit: str) -> float:
        x = self.number(value, key)
        if x <= 0:
            raise TrajectoryError(key, f"must be positive, got {x:g}",
                                  f"a positive number{' in ' + unit if unit else ''}")
        return x

    def nonnegative(self, value, key: str, unit: str) -> float:
        x = self.number(value, key)
        if x < 0:
            raise TrajectoryError(key, f"must not be negative, got {x:g}",
                                  f"a number >= 0 in {unit}")
        return x

    def point(self, value, key: str) -> tuple[float, ...]:
        k, names = len(self.axes), ", ".join(self.axes)
        if not isinstance(value, (list, tuple)) or len(value) != k:
            raise TrajectoryError(key, f"expected {k} numbers ({names}), got {_kind(value)}",
                                  f"a list [{names}] in metres, the task's coordinates")
        return tuple(self.number(x, f"{key}[{i}]") for i, x in enumerate(value))


def _route(r: _Fields, data) -> LineSpec | CircleSpec:
    if not isinstance(data, Mapping) or "kind" not in data:
        raise TrajectoryError("path", "expected a mapping with a 'kind'",
                              "{kind: line, to: [x, y]} or {kind: line, by: [dx, dy]} or "
                              "{kind: circle, centre: [x, y], turns: k} or "
                              "{kind: circle, radius: r, start_angle: a, turns: k}")
    kind = data["kind"]
    if kind == "line":
        spec = r.mapping(data, "path", {"kind", "to", "by", "length"})
        if sum(k in spec for k in ("to", "by", "length")) != 1:
            raise TrajectoryError("path", "a line needs exactly one of 'to', 'by' and 'length'",
                                  "to: [x, y] (the target point), by: [dx, dy] (a displacement) "
                                  "or length: l (m, along the tip's initial velocity)")
        if "to" in spec:
            return LineSpec(to=r.point(spec["to"], "path.to"))
        if "length" in spec:
            return LineSpec(length=r.positive(spec["length"], "path.length", "m"))
        return LineSpec(by=r.point(spec["by"], "path.by"))
    if kind == "circle":
        if len(r.axes) != 2:
            raise TrajectoryError("path.kind", "a circle is read for a task of two coordinates, "
                                  f"and this task has {len(r.axes)} ({', '.join(r.axes)})",
                                  "a line (kind: line), or task.rows of two coordinates")
        spec = r.mapping(data, "path", {"kind", "centre", "radius", "start_angle", "turns"},
                         {"turns"})
        if ("centre" in spec) == ("radius" in spec):
            raise TrajectoryError("path", "a circle needs exactly one of 'centre' and 'radius'",
                                  "centre: [x, y], or radius: r with start_angle: a (the angle "
                                  "of the start point seen from the centre, default 0)")
        if "centre" in spec:
            if "start_angle" in spec:
                raise TrajectoryError("path.start_angle", "start_angle goes with radius; with a "
                                      "centre the start point fixes it", "centre or radius")
            about = {"centre": r.point(spec["centre"], "path.centre")}
        else:
            about = {"radius": r.positive(spec["radius"], "path.radius", "m"),
                     "start_angle": r.number(spec.get("start_angle", 0), "path.start_angle")}
        turns = r.number(spec["turns"], "path.turns")
        if turns == 0:
            raise TrajectoryError("path.turns", "must not be zero",
                                  "a number of turns, > 0 anticlockwise, < 0 clockwise")
        return CircleSpec(turns, **about)
    raise TrajectoryError("path.kind", f"unknown path {kind!r}", " or ".join(PATH_KINDS))


def _law(r: _Fields, data, T: float) -> TimeLaw:
    accepted = "quintic, cycloidal or {kind: constant_speed, ramp: seconds}"
    if isinstance(data, str):
        data = {"kind": data}
    spec = r.mapping(data, "law", {"kind", "ramp"}, {"kind"})
    kind = spec["kind"]
    if kind not in LAW_KINDS:
        raise TrajectoryError("law.kind", f"unknown time law {kind!r}", accepted)
    if kind != "constant_speed":
        if "ramp" in spec:
            raise TrajectoryError("law.ramp", f"the {kind} law has no ramp", accepted)
        return TimeLaw(kind, T)
    ramp = r.positive(spec.get("ramp", T / 10), "law.ramp", "s")
    if ramp > T / 2:
        raise TrajectoryError("law.ramp", f"a ramp of {ramp:g} s does not fit twice in {T:g} s",
                              "0 < ramp <= duration/2")
    return TimeLaw(kind, T, ramp)


def _cost_ids(data, available: tuple[str, ...]) -> tuple[str, ...]:
    if data is None:
        return available
    accepted = "a list of the assignment's cost ids: " + ", ".join(available)
    if not isinstance(data, (list, tuple)) or not data:
        raise TrajectoryError("costs", "expected a non-empty list of cost ids", accepted)
    for i, c in enumerate(data):
        if c not in available:
            raise TrajectoryError(f"costs[{i}]", f"unknown cost {c!r}", accepted)
        if c in data[:i]:
            raise TrajectoryError(f"costs[{i}]", f"{c!r} is listed twice", accepted)
    return tuple(data)


def _join(key: str, child: str) -> str:
    return f"{key}.{child}" if key else child


def _kind(value) -> str:
    return {dict: "a mapping", list: "a list", tuple: "a list", str: "text",
            type(None): "nothing", bool: "a boolean"}.get(type(value), type(value).__name__)


def check_workspace(trajectory: Trajectory, lengths: Sequence[float]) -> None:
    """Refuse a path that leaves the annulus r_in < |p| < reach the arm's tip can reach.

    reach = Σ l (all links aligned); r_in = max(0, 2 max l − Σ l) (the longest link folded back
    against all others). On either boundary the arm is singular, so both are refused too.
    """
    lengths = [float(x) for x in lengths]
    reach, inner = sum(lengths), max(0.0, 2 * max(lengths) - sum(lengths))
    t = np.linspace(0, trajectory.duration, 20001)
    p, _, _ = trajectory.reference(t)
    d = np.hypot(p[:, 0], p[:, 1])
    k_out, k_in = int(np.argmax(d)), int(np.argmin(d))
    if d[k_out] >= reach * (1 - 1e-12):
        raise TrajectoryError(
            "path", f"the path leaves the workspace: at t = {t[k_out]:.4g} s it reaches "
            f"({p[k_out, 0]:.4g}, {p[k_out, 1]:.4g}) m, {d[k_out]:.4g} m from the base, "
            f"but the arm reaches {reach:.4g} m (the sum of the link lengths)",
            f"a path with every point closer than {reach:.4g} m to the base")
    if inner > 0 and d[k_in] <= inner * (1 + 1e-12):
        raise TrajectoryError(
            "path", f"the path leaves the workspace: at t = {t[k_in]:.4g} s it reaches "
            f"({p[k_in, 0]:.4g}, {p[k_in, 1]:.4g}) m, {d[k_in]:.4g} m from the base, inside "
            f"the {inner:.4g} m the folded arm cannot reach",
            f"a path with every point between {inner:.4g} m and {reach:.4g} m from the base")
