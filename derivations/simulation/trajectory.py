"""Beyond one instant: each cost's q̈ integrated along a whole end-effector motion.

The assignment's trajectory (spec.trajectory) gives the commanded p̈(t); at every instant q̈
minimises the cost subject to J q̈ = p̈ − J̇ q̇ (numerics.kkt, the cost forms of solutions.py, with
the lambdified model of numerics.model), and scipy's solve_ivp integrates (q, q̇). The numbers say
whether a cost keeps the joint velocities bounded over a long motion, or shows the "whiplash" of
Hollerbach & Suh (1987).

    Plant.of(model, robot, values) ─► simulate (one cost) ─► Motion ─► summary.summary (JSON)
    report_data(assignment, model): every cost of the assignment's trajectory, for results.json
"""
from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..numerics import geometry, kkt, spatial
from ..numerics.kkt import NumericCost, numeric_cost
from ..numerics.model import MissingValues, NumericModel, number
from ..paths import DATA
from ..spec.assignment import Assignment, Robot, load
from ..spec.chain import TASK_ROWS, Chain
from ..spec.trajectory import Line, Trajectory, read_trajectory, start_point
from ..symbolic.model import Model, derive
from .summary import GROWTH_FACTOR, VERDICT_RULE, summary

__all__ = ["Plant", "Stop", "Motion", "simulate", "simulate_all", "arm_poses", "sigma_min",
           "run", "benchmark_homework", "report_data"]


@dataclass(frozen=True)
class Plant:
    """What is simulated, in numbers: the lambdified model and the arm's geometry (a planar
    arm's, numerics.geometry; a spatial one's, numerics.spatial)."""
    model: NumericModel
    arm: geometry.Arm | spatial.ChainArm

    @classmethod
    def of(cls, model: Model, robot: Robot | Chain, values: Mapping, q0=None) -> Plant:
        """MissingValues if a parameter of the arm has no value; q0, a spatial arm's pose,
        where its reach is measured (a prismatic joint's extension in it)."""
        if isinstance(robot, Chain):
            return cls(NumericModel(model, values), spatial.arm(robot, values, q0))
        return cls(NumericModel(model, values), geometry.arm(robot, values))

    @property
    def kinematics(self):
        """The functions of the arm's geometry: numerics.geometry or numerics.spatial."""
        return spatial if isinstance(self.arm, spatial.ChainArm) else geometry

    @property
    def dof(self) -> int:
        return self.model.dof

    @property
    def reach(self) -> float:
        return self.arm.reach


def sigma_min(J: np.ndarray) -> np.ndarray:
    """Smallest singular value of an m×n J (or a batch): for m = 2, √ of the smaller eigenvalue
    of JJᵀ in closed form; else LAPACK's."""
    if J.shape[-2] != 2:
        return np.linalg.svd(J, compute_uv=False)[..., -1]
    JJ = J @ np.swapaxes(J, -1, -2)
    a, b, c = JJ[..., 0, 0], JJ[..., 0, 1], JJ[..., 1, 1]
    lam = (a + c) / 2 - np.sqrt(((a - c) / 2) ** 2 + b**2)
    return np.sqrt(np.maximum(lam, 0.0))


# --- simulation ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Stop:
    """Why a cost's simulation ended before T."""
    kind: str       # "singular" | "speed" | "solver"
    time: float
    q: tuple[float, ...]
    message: str


@dataclass(frozen=True)
class Motion:
    """One cost's motion, sampled at the output times (and at the stop, if it stopped early).

    Arrays have time first: t (N,), q, qd, qdd, tau (N, n), p, p_ref (N, 2), the rest (N,).
    """
    cost: str
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    tau_norm: np.ndarray
    p: np.ndarray               # tip, from the geometry
    p_ref: np.ndarray           # the path's point at t
    position_error: np.ndarray  # ‖p − p_d‖ (m)
    velocity_error: np.ndarray  # ‖J q̇ − ṗ_d‖ (m/s)
    acceleration_error: np.ndarray  # ‖J q̈ + J̇q̇ − p̈_cmd‖ (m/s²), J from the geometry
    task_speed: np.ndarray      # ‖J⁺ ṗ_d‖, the least joint speed the task needs (rad/s)
    sigma_min: np.ndarray       # σ_min(J) (m)
    work: np.ndarray            # ∫ τᵀq̇ dt, integrated with the state (J)
    energy_change: np.ndarray   # T + V − (T + V)(0) (J)
    stop: Stop | None
    solver: dict
    seconds: float              # wall time of the integration and the sampling

    @property
    def qd_norm(self) -> np.ndarray:
        return np.linalg.norm(self.qd, axis=1)


def simulate(plant: Plant, trajectory: Trajectory, cost: NumericCost,
             q0: Sequence[float], qd0: Sequence[float] | None = None) -> Motion:
    """Integrate (q, q̇, W) from (q0, qd0) over [0, T], q̈ = argmin cost s.t. J q̈ + J̇q̇ = p̈_cmd.

    The extra state W = ∫ τᵀq̇ dt is the work of the joint torques, for the energy balance.
    """
    started = time.perf_counter()
    n = plant.dof
    q0 = np.asarray(q0, dtype=float)
    qd0 = np.zeros(n) if qd0 is None else np.asarray(qd0, dtype=float)
    fb = trajectory.feedback
    rules = trajectory.stop
    threshold = rules.sigma_min * plant.reach
    failure: dict = {}
    last: dict = {}

    def evaluate(y):
        key = y[:2 * n].tobytes()
        if last.get("key") != key:
            last["key"], last["value"] = key, plant.model.at(y[:n], y[n:2 * n])
        return last["value"]

    def commanded(t, p, J, qd):
        p_d, v_d, a_d = trajectory.reference(t)
        if fb is not None:
            a_d = a_d + fb.kd * (v_d - J @ qd) + fb.kp * (p_d - p)
        return a_d

    def rhs(t, y):
        qd = y[n:2 * n]
        p, J, Jdqd, M, h = evaluate(y)
        try:
            qdd, _ = kkt.solve(cost, M, h, J, commanded(t, p, J, qd) - Jdqd)
        except np.linalg.LinAlgError:
            qdd = np.full(n, np.nan)
        if not np.all(np.isfinite(qdd)):
            failure.setdefault("at", (t, tuple(y[:n])))
            return np.full(2 * n + 1, np.nan)
        tau = M @ qdd + h
        return np.concatenate([qd, qdd, [tau @ qd]])

    def singular(t, y):
        return float(sigma_min(evaluate(y)[1])) - threshold
    singular.terminal, singular.direction = True, -1

    def too_fast(t, y):
        return rules.max_joint_speed - float(np.linalg.norm(y[n:2 * n]))
    too_fast.terminal, too_fast.direction = True, -1

    times = trajectory.times()
    y0 = np.concatenate([q0, qd0, [0.0]])
    stop = None
    s0 = float(sigma_min(plant.model.at(q0, qd0)[1]))
    if s0 < threshold:
        stop = Stop("singular", 0.0, tuple(q0), _singular_message(0.0, q0, s0, threshold,
                                                                  plant.reach, rules))
        ts, ys = times[:1], y0[:, None]
        info = {"status": 1, "message": "the start pose is singular", "nfev": 0}
    else:
        it = trajectory.integrator
        sol = solve_ivp(rhs, (0.0, trajectory.duration), y0, method=it.method, t_eval=times,
                        rtol=it.rtol, atol=it.atol, events=(singular, too_fast))
        ts, ys = sol.t, sol.y
        info = {"status": int(sol.status), "message": str(sol.message), "nfev": int(sol.nfev)}
        if sol.status == 1:  # an event: keep the state where it happened as the last sample
            k = 0 if len(sol.t_events[0]) else 1
            te, ye = float(sol.t_events[k][0]), sol.y_events[k][0]
            if len(ts) == 0 or te > ts[-1]:
                ts, ys = np.append(ts, te), np.column_stack([ys, ye])
            qe = ye[:n]
            if k == 0:
                msg = _singular_message(te, qe, threshold, threshold, plant.reach, rules)
                stop = Stop("singular", te, tuple(map(float, qe)), msg)
            else:
                msg = (f"stopped at t = {te:.4g} s, q = {_vec(qe)} rad: the joint speed ‖q̇‖ "
                       f"reached {rules.max_joint_speed:g} rad/s (stop.max_joint_speed), "
                       f"a blow-up")
                stop = Stop("speed", te, tuple(map(float, qe)), msg)
        elif sol.status == -1:
            tf = float(ts[-1]) if len(ts) else 0.0
            tq = failure.get("at", (tf, tuple(ys[:n, -1]) if len(ts) else tuple(q0)))
            why = ("q̈ could not be solved (the KKT system is singular or not finite)"
                   if failure else f"the integrator failed: {sol.message}")
            msg = f"stopped at t = {tq[0]:.4g} s, q = {_vec(tq[1])} rad: {why}"
            stop = Stop("solver", float(tq[0]), tuple(map(float, tq[1])), msg)
    info.update(method=trajectory.integrator.method, rtol=trajectory.integrator.rtol,
                atol=trajectory.integrator.atol)
    return _sample(plant, trajectory, cost, ts, ys, stop, info, started)


def _singular_message(t, q, s, threshold, reach, rules) -> str:
    return (f"stopped at t = {t:.4g} s, q = {_vec(q)} rad: the pose is nearly singular, "
            f"σ_min(J) fell to {s:.3g} m, the bound stop.sigma_min = {rules.sigma_min:g} × the "
            f"reach {reach:.4g} m (the links are close to aligned or folded)")


def _vec(v) -> str:
    return "(" + ", ".join(f"{float(x):.4g}" for x in v) + ")"


def _sample(plant: Plant, trajectory: Trajectory, cost: NumericCost, t, y, stop, info,
            started) -> Motion:
    """Everything the report shows, at the recorded states, in one batch."""
    n = plant.dof
    q, qd, work = y[:n].T, y[n:2 * n].T, y[2 * n]
    N = len(t)
    ev = plant.model.evaluate(q, qd)
    M, J, Jdqd = ev["M"], ev["J"], ev["Jdot_qd"]
    h = np.einsum("nij,nj->ni", ev["C"], qd) + ev["g"]
    p_d, v_d, a_d = trajectory.reference(t)
    k = np.shape(p_d)[-1]  # the path's coordinates: the task's
    p_d, v_d, a_d = (np.broadcast_to(x, (N, k)) for x in (p_d, v_d, a_d))
    if trajectory.feedback is not None:
        fb = trajectory.feedback
        a_cmd = a_d + fb.kd * (v_d - np.einsum("nij,nj->ni", J, qd)) + fb.kp * (p_d - ev["p"])
    else:
        a_cmd = a_d
    qdd, _ = kkt.solve(cost, M, h, J, a_cmd - Jdqd)
    tau = np.einsum("nij,nj->ni", M, qdd) + h

    arm, K = plant.arm, plant.kinematics
    Jg = K.jacobian(arm, q)
    tip = K.tip(arm, q)
    tip_acc = np.einsum("nij,nj->ni", Jg, qdd) + K.drift(arm, q, qd)
    energy = K.kinetic(arm, q, qd) + K.potential(arm, q)
    task_speed = np.linalg.norm(np.einsum("nij,nj->ni", np.linalg.pinv(Jg), v_d), axis=1)
    info = dict(info, samples=int(N))
    return Motion(
        cost=cost.id, t=np.asarray(t, float), q=q, qd=qd, qdd=qdd, tau=tau,
        tau_norm=np.linalg.norm(tau, axis=1), p=tip, p_ref=np.array(p_d),
        position_error=np.linalg.norm(tip - p_d, axis=1),
        velocity_error=np.linalg.norm(np.einsum("nij,nj->ni", Jg, qd) - v_d, axis=1),
        acceleration_error=np.linalg.norm(tip_acc - a_cmd, axis=1),
        task_speed=task_speed, sigma_min=sigma_min(Jg), work=np.asarray(work, float),
        energy_change=energy - energy[0], stop=stop, solver=info,
        seconds=time.perf_counter() - started)


def simulate_all(assignment: Assignment, trajectory: Trajectory, plant: Plant, *,
                 log=None) -> dict[str, Motion]:
    """Every cost the trajectory names, from the assignment's state (`log(line)`: a line
    per cost)."""
    values = assignment.values
    q0 = [number(x, values) for x in assignment.q]
    qd0 = [number(x, values) for x in assignment.qd]
    costs = {c.id: c for c in assignment.costs}
    out = {}
    for cid in trajectory.costs:
        out[cid] = m = simulate(plant, trajectory, numeric_cost(costs[cid], values), q0, qd0)
        if log is not None:
            log(f"  motion  {m.seconds:6.2f} s  cost {cid}: {len(m.t)} samples"
                + ("" if m.stop is None else f", stopped at {m.stop.time:.3g} s"))
    return out


def arm_poses(plant: Plant, motion: Motion, count: int = 6) -> np.ndarray:
    """Joint positions (count, n+1, 2) at `count` times spread evenly over the motion (a
    spatial arm's corners, (count, P, 3))."""
    idx = np.unique(np.linspace(0, len(motion.t) - 1, count).round().astype(int))
    return plant.kinematics.joint_positions(plant.arm, motion.q[idx])


def run(assignment: Assignment, *, model: Model | None = None
        ) -> tuple[dict[str, Motion], dict[str, dict]]:
    """The assignment's trajectory, end to end: simulate every cost and sum each up."""
    plant = Plant.of(model or derive(assignment.robot), assignment.robot, assignment.values,
                     [number(x, assignment.values) for x in assignment.q])
    motions = simulate_all(assignment, assignment.trajectory, plant)
    return motions, {cid: summary(m, assignment.trajectory) for cid, m in motions.items()}


def benchmark_homework(duration: float = 5.0, dt: float = 1e-3, *, assignment: Assignment | None
                       = None) -> dict:
    """Time the homework arm: a 1 m line along −x over `duration` at `dt` output, every cost.

    Returns seconds for the setup (derive + lambdify) and for each cost's simulation, and the
    total of the simulations (the figure the target "< 10 s" is about).
    """
    if assignment is None:
        assignment = load(DATA / "homework.yaml")
    t0 = time.perf_counter()
    plant = Plant.of(derive(assignment.robot), assignment.robot, assignment.values)
    setup = time.perf_counter() - t0
    trajectory = read_trajectory(
        {"path": {"kind": "line", "by": [-1, 0]}, "duration": duration, "dt": dt},
        start=start_point(plant.arm.lengths, assignment.q), lengths=plant.arm.lengths,
        costs=[c.id for c in assignment.costs])
    t1 = time.perf_counter()
    motions = simulate_all(assignment, trajectory, plant)
    total = time.perf_counter() - t1
    return {"setup_seconds": setup, "simulation_seconds": total,
            "per_cost_seconds": {c: m.seconds for c, m in motions.items()},
            "evaluations": {c: m.solver["nfev"] for c, m in motions.items()},
            "samples": {c: len(m.t) for c, m in motions.items()}}


# --- for the report ---------------------------------------------------------------------------

def report_data(assignment: Assignment, model: Model, samples: int = 400, *,
                log=None) -> tuple[dict, dict]:
    """Simulate the assignment's trajectory: (summary for results.json, thinned series for the
    figures). Raises InputError, naming the file and the line, if the arm lacks a value."""
    trajectory = assignment.trajectory
    try:
        plant = Plant.of(model, assignment.robot, assignment.values,
                         [number(x, assignment.values) for x in assignment.q])
    except MissingValues as exc:
        raise assignment.fail("trajectory", "the simulation needs a value for every parameter; "
                              "missing: " + ", ".join(exc.names),
                              accepted="parameters with a value (parameters.<name>.value), or "
                                       "no trajectory") from None
    motions = simulate_all(assignment, trajectory, plant, log=log)
    path = trajectory.path
    described = {"kind": type(path).__name__.lower(), "law": trajectory.law.kind,
                 "description": path.describe(),
                 "duration": trajectory.duration, "dt": trajectory.dt,
                 "integrator": {"method": trajectory.integrator.method,
                                "rtol": trajectory.integrator.rtol,
                                "atol": trajectory.integrator.atol},
                 "feedback": trajectory.feedback is not None,
                 # what the report says of the time law and of the verdicts, in its words
                 "ramp": trajectory.law.ramp if trajectory.law.kind == "constant_speed" else None,
                 "growth_factor": GROWTH_FACTOR,
                 "speed_bound": trajectory.stop.max_joint_speed,
                 "sigma_min": trajectory.stop.sigma_min,
                 # the state the motion starts from: the assignment's, q̇ included
                 "at_rest": all(x == 0 for x in assignment.qd),
                 "initial_tip_speed": float(np.linalg.norm(trajectory.reference(0.0)[1])),
                 "initial_joint_speed": float(np.linalg.norm(
                     [number(x, assignment.values) for x in assignment.qd]))}
    if isinstance(path, Line):
        described |= {"start": list(path.start), "end": list(path.end),
                      "length": float(np.linalg.norm(np.subtract(path.end, path.start)))}
    else:
        described |= {"centre": list(path.centre), "radius": path.radius, "turns": path.turns}
    # wall-clock seconds would make results.json differ from build to build
    summaries = {cid: {k: v for k, v in summary(m, trajectory).items() if k != "seconds"}
                 for cid, m in motions.items()}
    plane = _plane(assignment.robot)
    series = {}
    for cid, m in motions.items():
        idx = np.unique(np.linspace(0, len(m.t) - 1, min(samples, len(m.t))).round().astype(int))
        floor = summaries[cid]["display_bounds"]["max_position_error"]
        series[cid] = {"t": m.t[idx].tolist(), "qd": figure_data(m.qd[idx]),
                       "tau_norm": figure_data(m.tau_norm[idx]),
                       "position_error": figure_data(np.maximum(m.position_error[idx], floor)),
                       "position_error_floor": floor,
                       "stop": None if m.stop is None else m.stop.time,
                       "poses": figure_data(arm_poses(plant, m)[..., plane["poses"]])}
    reference = np.array([trajectory.reference(t)[0] for t in np.linspace(0, trajectory.duration, 200)])
    return ({"motion": described, "summary": summaries, "verdict_rule": VERDICT_RULE},
            {"series": series, "path": figure_data(reference[:, plane["path"]]),
             "duration": trajectory.duration, "axes": plane["axes"]})


def _plane(robot) -> dict:
    """The plane the poses are drawn in: the plane's own, or a spatial arm's first two task
    coordinates (x–y for [x, y, z], x–z for [x, z]), as indices of the poses' 3-D points and
    of the path's coordinates, with their names."""
    if not isinstance(robot, Chain):
        return {"poses": [0, 1], "path": [0, 1], "axes": ["x", "y"]}
    first = list(robot.rows[:2])
    return {"poses": first, "path": [0, 1], "axes": [TASK_ROWS[k] for k in first]}


FIGURE_DIGITS = 4  # significant digits of the figures' data, of each series' largest entry


def figure_data(values) -> list:
    """`values` rounded to FIGURE_DIGITS significant digits of their largest magnitude, as a
    list. A figure shows nothing finer (a step of 0.04 px on a 400 px axis), and the round-off
    by which one machine's arithmetic differs from another's (1e-11 of a motion, what the
    integration makes of a last bit) stays under the step, so the figures' bytes do not depend
    on the machine. The tip's error, itself round-off below the integration's floor, is drawn
    clamped at the floor (its display bound).

    >>> figure_data([1.23456789, -0.000123456, 0.0123456])
    [1.235, 0.0, 0.012]
    """
    v = np.asarray(values, dtype=float)
    finite = np.abs(v[np.isfinite(v)])
    top = float(finite.max()) if finite.size else 0.0
    if top == 0.0:
        return v.tolist()
    # the grid changes at a power of ten: just under it, so that a largest entry at a round
    # number (a path of length 1, errors clamped at 1e-6) is not on the edge. + 0.0: no -0.0
    # where a small negative entry rounds to zero
    exponent = math.floor(math.log10(top * (1 + 1e-7)))
    return (np.round(v, FIGURE_DIGITS - 1 - exponent) + 0.0).tolist()
