"""Benchmarks: `python -m derivations bench [--out bench.md] [--quick]` times the pipeline's stages.

Each stage is a function in `BENCHMARKS` returning table rows; later stages add theirs with
`@benchmark(title, description)`. Every figure is the best (minimum) of a few repetitions where
that is cheap, and sympy's cache is cleared before each one, so that a repetition does not reuse
the previous one's expressions.
"""
from __future__ import annotations

import datetime as dt
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import sympy as sp
from sympy.core.cache import clear_cache
from sympy.physics import mechanics as me

from .checks import failures, run_checks
from .files import write_atomic
from .paths import ROOT
from .simulation.trajectory import benchmark_homework
from .spec.assignment import Link, Robot, load
from .symbolic.derivation import derivation
from .symbolic.model import at_state, derive
from .symbolic.solutions import solve_all
from .version import code_version

HOMEWORK = ROOT / "data" / "homework.yaml"


# --- rows, tables, settings ------------------------------------------------------------------

@dataclass(frozen=True)
class Row:
    """One measurement: what was timed, for which size or case, and against which target."""
    what: str
    case: str
    seconds: float
    target: str = ""          # e.g. "< 1 s"; empty: no target
    met: bool | None = None   # None: no target
    note: str = ""


def limit(seconds: float, bound: float) -> dict:
    """The target fields of a Row for an absolute bound in seconds."""
    return {"target": f"< {bound:g} s", "met": seconds < bound}


@dataclass(frozen=True)
class Settings:
    repeats: int = 3            # best of this many, where cheap
    budget: float = 10.0        # seconds a measurement may spend on repetitions after the first
    chains: Sequence[int] = tuple(range(2, 11))      # n for derive()
    lagrange: Sequence[int] = tuple(range(2, 7))     # n for LagrangesMethod (12 s at n = 6)
    exact_links: int = 6        # links of the exact-parameter assignment
    symbolic_links: int = 3     # links of the all-symbolic arm (the textbook's three)
    random_cases: int = 200     # random arms in the verification
    builds: bool = True         # the whole-build benchmarks (report, all assignments, motion)
    python: str = sys.executable


FULL = Settings()
QUICK = Settings(repeats=1, chains=tuple(range(2, 7)), lagrange=(2, 3, 4), exact_links=4)


@dataclass(frozen=True)
class Benchmark:
    title: str
    run: Callable[[Settings], list[Row]]
    description: str = ""


BENCHMARKS: list[Benchmark] = []


def benchmark(title: str, description: str = ""):
    """Register a function (Settings -> list[Row]) as one table of the benchmark."""
    def register(run: Callable[[Settings], list[Row]]):
        BENCHMARKS.append(Benchmark(title, run, description))
        return run
    return register


def best_of(fn: Callable[[], object], settings: Settings, repeats: int | None = None,
            cpu: list | None = None) -> tuple[float, object]:
    """The minimum wall time of `fn()` over up to `repeats` runs (fewer if it is slow), and the
    last run's result. sympy's cache is cleared before each run. `cpu`, if given, gets the
    least CPU time of a run (this process's and its children's): on a shared machine the wall
    time of a run depends on what else runs, its CPU time much less."""
    repeats = settings.repeats if repeats is None else repeats
    times, cpus, result = [], [], None
    while not times or (len(times) < repeats and sum(times) + times[-1] <= settings.budget):
        clear_cache()
        start, spent = time.perf_counter(), _cpu()
        result = fn()
        times.append(time.perf_counter() - start)
        cpus.append(_cpu() - spent)
    if cpu is not None:
        cpu.append(min(cpus))
    return min(times), result


def _ratio(a: float, b: float) -> str:
    return f"{a / b:.3g}" if b > 0 else "—"


def _cpu() -> float:
    """CPU seconds (user and system) of this process and of the children waited for so far."""
    import resource
    own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF,
                                                         resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def format_seconds(s: float) -> str:
    return f"{s:.2f}" if s >= 10 else f"{s:.3g}"


COLUMNS = ("what", "n or case", "seconds", "target", "met", "note")


def table(rows: Sequence[Row]) -> str:
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "|".join(
        ["---", "---", "---:", "---", "---", "---"]) + "|"]
    for r in rows:
        met = "" if r.met is None else ("yes" if r.met else "no")
        cells = (r.what, r.case, format_seconds(r.seconds), r.target, met, r.note)
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines)


# --- the machine -----------------------------------------------------------------------------

def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict[str, str]:
    try:
        cores = len(os.sched_getaffinity(0))  # what nproc prints
    except AttributeError:
        cores = os.cpu_count() or 0
    try:
        load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = "unknown"
    return {
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "nproc": str(cores), "cpu": cpu_model(), "python": platform.python_version(),
        "sympy": sp.__version__, "code": code_version(), "load average (1, 5, 15 min)": load,
    }


# --- sympy.physics.mechanics reference ---------------------------------------------------------

def lagrange_chain(n: int, l, m, g):
    """(Lagrangian, q) of n uniform rods (length l, mass m, inertia m l²/12 about the centre of
    mass; l and m may be sequences, one per rod) joined by revolute joints with relative angles,
    under gravity −g ŷ."""
    lengths = list(l) if isinstance(l, (list, tuple)) else [l] * n
    masses = list(m) if isinstance(m, (list, tuple)) else [m] * n
    q = me.dynamicsymbols(f"q1:{n + 1}")
    N = me.ReferenceFrame("N")
    base = me.Point("O")
    base.set_vel(N, 0)
    frame, joint, bodies = N, base, []
    for i in range(n):
        l, m = lengths[i], masses[i]
        frame = frame.orientnew(f"A{i + 1}", "Axis", (q[i], frame.z))
        com = joint.locatenew(f"G{i + 1}", l / 2 * frame.x)
        com.v2pt_theory(joint, N, frame)
        body = me.RigidBody(f"B{i + 1}", com, frame, m,
                            (me.inertia(frame, 0, 0, m * l**2 / 12), com))
        body.potential_energy = m * g * me.dot(com.pos_from(base), N.y)
        bodies.append(body)
        tip = joint.locatenew(f"P{i + 1}", l * frame.x)
        tip.v2pt_theory(joint, N, frame)
        joint = tip
    return me.Lagrangian(N, *bodies), q


def form_lagrange(n: int, l, m, g) -> Callable[[], object]:
    """A function that forms the chain's equations with LagrangesMethod (the part that is timed)."""
    L, q = lagrange_chain(n, l, m, g)

    def run():
        return me.LagrangesMethod(L, q).form_lagranges_equations()
    return run


# --- 1. the whole homework -------------------------------------------------------------------

def _stages(stdout: str) -> str:
    """The CLI's own per-stage timings ("derive  0.49 s", "checks  1.61 s  ..."), for the note."""
    found = re.findall(r"^(\w+)\s+([\d.]+) s\b", stdout, re.M)
    return ", ".join(f"{name} {seconds} s" for name, seconds in found)


@benchmark("Whole homework", "`python -m derivations results data/homework.yaml --out <tmp>` as "
           "a subprocess: process start, imports, load, derivation, results.json (and whatever "
           "else the command does by default, e.g. the numeric checks).")
def bench_homework(settings: Settings) -> list[Row]:
    command = [settings.python, "-m", "derivations", "results", str(HOMEWORK)]
    help_text = subprocess.run(command[:4] + ["--help"], cwd=ROOT, capture_output=True,
                               text=True).stdout
    # The derivation's target is for the derivation and the four solutions; the defaults add
    # the checks and the 10 s motion, timed beside it without a target.
    variants = [("`derivations results` (subprocess, defaults: checks and motion too)", [], None)]
    if "--random-cases" in help_text:
        variants.append(("`derivations results --random-cases -1 --no-motion` (derivation "
                         "and the four solutions only)", ["--random-cases", "-1", "--no-motion"],
                         2))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for what, extra, target in variants:
            def run(extra=extra):
                return subprocess.run(command + ["--out", tmp] + extra, cwd=ROOT, check=True,
                                      capture_output=True, text=True).stdout
            seconds, stdout = best_of(run, settings)
            rows.append(Row(what, "homework (3 links, l, m, g)", seconds, note=_stages(stdout),
                            **(limit(seconds, target) if target else {})))
    return rows


@benchmark("Report", "`python -m derivations build` (what `make report` runs: results with the "
           "checks, then figures, Markdown, PDF, HTML, LaTeX in one process) for the homework "
           "with its claims on empty caches; the same build again after a template-only edit "
           "(results.json and the figures are reused); a second assignment with the homework's "
           "arm (its model and the random arms' check results come from the caches the homework "
           "build left), each repetition into a new folder; and every assignment in data/, "
           "both editions, two jobs.")
def bench_report(settings: Settings) -> list[Row]:
    if not settings.builds:
        return [Row("report builds", "skipped (builds=False)", 0.0)]
    rows = []
    env = dict(os.environ, SOURCE_DATE_EPOCH="0")
    cold_env = dict(env, DERIVATIONS_NO_CACHE="1")  # the caches neither read nor written

    def build(path: Path, out: Path, *extra: str, environment=env) -> None:
        subprocess.run([settings.python, "-m", "derivations", "build", str(path), "--out",
                        str(out), "--random-cases", str(settings.random_cases), *extra],
                       cwd=ROOT, check=True, capture_output=True, env=environment)

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "homework"
        claims = ("--claims", str(ROOT / "data" / "homework_claims.yaml"))
        start = time.perf_counter()
        build(HOMEWORK, out, *claims, environment=cold_env)
        cold = time.perf_counter() - start
        rows.append(Row("cold report (`build`, en, empty caches)", "homework + claims", cold,
                        **limit(cold, 10)))
        seconds, _ = best_of(lambda: build(HOMEWORK, out, *claims), settings)
        rows.append(Row("re-render after a template edit (`build`, results and figures reused)",
                        "homework + claims", seconds, **limit(seconds, 2)))
        build(HOMEWORK, Path(tmp) / "warm")  # leaves the arm's model and the checks cached
        second = ROOT / "data" / "homework_moving.yaml"
        for what, extra, target in (
                ("second assignment, same arm (`build` with the checks: `make report`)", (), 2),
                ("second assignment, same arm, without the checks (`--random-cases -1`)",
                 ("--random-cases", "-1"), None)):
            folders = iter(range(100))
            seconds, _ = best_of(lambda extra=extra: build(
                second, Path(tmp) / f"second-{next(folders)}", *extra), settings)
            rows.append(Row(what, "homework_moving", seconds,
                            **(limit(seconds, target) if target else {})))
        start = time.perf_counter()
        subprocess.run([settings.python, "-m", "derivations", "all-reports", "--jobs", "2",
                        "--out", str(Path(tmp) / "all")], cwd=ROOT, check=True,
                       capture_output=True, env=env)
        seconds = time.perf_counter() - start
        rows.append(Row("all assignments in data/, both editions, -j2", "data/*.yaml", seconds,
                        **limit(seconds, 30)))
    return rows


@benchmark("Motion", "A 5 s motion of the homework arm at 1 ms output resolution, all four costs "
           "(`trajectory.benchmark_homework`): lambdify once, then solve_ivp per cost.")
def bench_motion(settings: Settings) -> list[Row]:
    if not settings.builds:
        return [Row("motion", "skipped (builds=False)", 0.0)]
    start = time.perf_counter()
    info = benchmark_homework(duration=5.0, dt=1e-3)
    seconds = time.perf_counter() - start
    note = ", ".join(f"{k} {v:.2f} s" for k, v in info.items() if isinstance(v, float))[:200]
    return [Row("5 s motion, 1 ms output, 4 costs", "homework arm, line", seconds,
                note=note, **limit(seconds, 10))]


# --- 2. M, C, g of n uniform links ------------------------------------------------------------

DERIVE_TARGETS = {6: 1.0, 8: 3.0}


def uniform_robot(n: int, l, m, g):
    return Robot(links=tuple(Link(l, m, l / 2, m * l**2 / 12) for _ in range(n)),
                 gravity=(0, -g))


@benchmark("Model derivation: M, C, g of n uniform links",
           "`derive(robot)` for n links of symbolic length l, mass m, inertia m l²/12, gravity "
           "(0, −g), beside sympy.physics.mechanics `LagrangesMethod(L, q)."
           "form_lagranges_equations()` for the same chain (forming the equations only).")
def bench_derive(settings: Settings) -> list[Row]:
    l, m, g = sp.symbols("l m g", positive=True)
    lagrange = {}
    rows = []
    for n in settings.lagrange:
        lagrange[n], _ = best_of(form_lagrange(n, l, m, g), settings)
    for n in settings.chains:
        robot = uniform_robot(n, l, m, g)
        seconds, _ = best_of(lambda: derive(robot), settings)
        target = limit(seconds, DERIVE_TARGETS[n]) if n in DERIVE_TARGETS else {}
        note = ""
        if n in lagrange:
            note = f"{seconds / lagrange[n]:.3g} × LagrangesMethod"
        rows.append(Row("`derive` (M, C, g, J, J̇q̇, p)", str(n), seconds, note=note, **target))
        if n in lagrange:
            rows.append(Row("LagrangesMethod.form_lagranges_equations", str(n), lagrange[n],
                            note=f"ratio derive / LagrangesMethod = {seconds / lagrange[n]:.3g}"))
    return rows


# --- 3. an exact-parameter assignment --------------------------------------------------------

POSE = ("pi/12", "pi/6", "-pi/4", "pi/3", "-5*pi/12", "pi/2")


def exact_assignment_yaml(n: int) -> str:
    q = ", ".join(POSE[i % len(POSE)] for i in range(n))
    links = "".join("    - {length: 1, mass: 1}\n" for _ in range(n))
    return (f"name: bench-exact-{n}\nparameters: {{}}\nrobot:\n  gravity: [0, -981/100]\n"
            f"  links:\n{links}state:\n  q: [{q}]\ntask:\n  pdd: [-1, 1/2]\n"
            "costs: [joint, absolute, inertia, torque]\n")


@benchmark("Exact solutions with numeric parameters",
           "An assignment of equal links (length 1, mass 1, gravity (0, −981/100)) at a pose of "
           "multiples of π/12, p̈ = (−1, 1/2): load and derivation (model, exact state, the four "
           "costs solved exactly), against LagrangesMethod forming the same chain's equations.")
def bench_exact(settings: Settings) -> list[Row]:
    n = settings.exact_links
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"exact{n}.yaml"
        path.write_text(exact_assignment_yaml(n))
        total, d = best_of(lambda: derivation(load(path)), settings)
        a = d.assignment
        # the stages of the same work, for where the time goes
        t_load, _ = best_of(lambda: load(path), settings)
        t_derive, model = best_of(lambda: derive(a.robot), settings)
        t_state, state = best_of(lambda: at_state(model, a.q, a.qd), settings)
        t_solve, _ = best_of(lambda: solve_all(a, state), settings)
    one = sp.Integer(1)
    reference, _ = best_of(form_lagrange(n, one, one, sp.Rational(981, 100)), settings)
    case = f"{n} links, q = ({', '.join(POSE[i % len(POSE)] for i in range(n))})"
    bound = reference / 10
    return [
        Row("load + derivation (4 costs, exact)", case, total,
            target=f"< LagrangesMethod / 10 = {bound:.3g} s", met=total < bound,
            note=f"{total / reference:.3g} × LagrangesMethod"),
        Row("  load", case, t_load),
        Row("  derive", case, t_derive),
        Row("  at_state", case, t_state),
        Row("  solve_all (4 costs)", case, t_solve),
        Row("LagrangesMethod.form_lagranges_equations", f"{n} links, l = m = 1, g = 981/100",
            reference),
    ]


# --- assignments of any size -------------------------------------------------------------------

FOUR_LINK_PARAMS = ROOT / "data" / "four_link_params.yaml"
SIX_LINK = ROOT / "data" / "six_link.yaml"
TEN_POSE = ("pi/6", "-pi/4", "pi/3", "-pi/6", "pi/4", "-pi/3", "pi/6", "pi/4", "-pi/6", "pi/3")


def ten_link_yaml(n: int = 10) -> str:
    """An arm of n links with a length and a mass each (with values), at a pose mixing π/6,
    π/4 and π/3, moving (q̇ ≠ 0)."""
    params = "".join(f"  l{i}: {{value: {0.5 - 0.03 * (i - 1):.2f}}}\n"
                     f"  m{i}: {{value: {3 - 0.25 * (i - 1):g}}}\n" for i in range(1, n + 1))
    links = "".join(f"    - {{length: l{i}, mass: m{i}}}\n" for i in range(1, n + 1))
    q = ", ".join(TEN_POSE[i % len(TEN_POSE)] for i in range(n))
    qd = ", ".join("1/4" if i % 3 == 0 else "0" for i in range(n))
    return (f"name: bench-links-{n}\nparameters:\n{params}  g: {{value: 9.81}}\nrobot:\n"
            f"  gravity: [0, -g]\n  links:\n{links}state:\n  q: [{q}]\n  qd: [{qd}]\n"
            "task:\n  pdd: [1/2, -1/2]\ncosts: [joint, absolute, inertia, torque]\n")


@benchmark("Assignments of any size",
           "Per-link parameters (a length and a mass per link, with values): the four-link "
           "assignment `data/four_link_params.yaml` (q̇ ≠ 0, a line motion) built cold as "
           "`make report` builds it (empty caches); `python -m derivations results` with its "
           "default options (the checks, their random arms read from the store a first run "
           "filled) for the six-link `data/six_link.yaml`, against LagrangesMethod forming the "
           "same chain's equations in its parameters, and its model alone (`derive`) in "
           "one process against the same; `results` for ten such links (solutions at the "
           "parameter values, exact or decimal); and `results` without checks or motion for "
           "the all-symbolic three-link arm (l1..l3, m1..m3, g without values, q̇ ≠ 0), "
           "against its derivation in one process.")
def bench_sizes(settings: Settings) -> list[Row]:
    rows = []
    env = dict(os.environ, SOURCE_DATE_EPOCH="0")
    with tempfile.TemporaryDirectory() as tmp:
        def command(kind: str, path: Path, out: str, environment: dict) -> str:
            return subprocess.run([settings.python, "-m", "derivations", kind, str(path),
                                   "--out", str(Path(tmp) / out)], cwd=ROOT, check=True,
                                  capture_output=True, text=True, env=environment).stdout
        if settings.builds:
            cold = dict(env, DERIVATIONS_CACHE=str(Path(tmp) / "cold-cache"))
            start = time.perf_counter()
            stdout = command("build", FOUR_LINK_PARAMS, "four", cold)
            seconds = time.perf_counter() - start
            rows.append(Row("cold `make report` (`build`, empty caches, checks, motion)",
                            "four_link_params: 4 links, 9 parameters", seconds,
                            note=_stages(stdout), **limit(seconds, 20)))
        warm = dict(env, DERIVATIONS_CACHE=str(Path(tmp) / "cache"))
        command("results", SIX_LINK, "six", warm)  # fills the store: the model, the checks
        folders = iter(range(100))
        cpu: dict[str, list] = {k: [] for k in ("six", "model", "lagrange")}
        t_six, stdout = best_of(lambda: command("results", SIX_LINK, f"six-{next(folders)}",
                                                warm), settings, cpu=cpu["six"])
        a = load(SIX_LINK)
        lengths = [p.symbol for name, p in a.parameters.items() if name.startswith("l")]
        masses = [p.symbol for name, p in a.parameters.items() if name.startswith("m")]
        case = "six_link: 6 links, 13 parameters, π/6, π/4, π/3"
        # the model alone, in this process: what LagrangesMethod does for the same chain
        t_model, _ = best_of(lambda: derive(a.robot), settings, cpu=cpu["model"])
        if len(lengths) in settings.lagrange:
            reference, _ = best_of(form_lagrange(len(lengths), lengths, masses,
                                                 a.parameters["g"].symbol), settings, repeats=1,
                                   cpu=cpu["lagrange"])
            lagrange_cpu = cpu["lagrange"][0]
            ratio = reference / t_six
            rows.append(Row("`results` (defaults: checks, store filled)", case, t_six,
                            target=f"≥ {RESULTS_SPEEDUP} × faster than LagrangesMethod",
                            met=ratio >= RESULTS_SPEEDUP,
                            note=f"{ratio:.3g} × faster ({_ratio(lagrange_cpu, cpu['six'][0])} × "
                                 f"in CPU time, {cpu['six'][0]:.3g} s); " + _stages(stdout)))
            ratio = reference / t_model
            rows.append(Row("`derive` (M, C, g, J, J̇q̇, p), in one process", case, t_model,
                            target=f"≥ {DERIVE_SPEEDUP} × faster than LagrangesMethod",
                            met=ratio >= DERIVE_SPEEDUP,
                            note=f"{ratio:.3g} × faster ({_ratio(lagrange_cpu, cpu['model'][0])} × "
                                 f"in CPU time, {cpu['model'][0]:.3g} s)"))
            rows.append(Row("LagrangesMethod.form_lagranges_equations", "the same chain, "
                            "l1..l6, m1..m6, g", reference, note=f"{lagrange_cpu:.3g} s of CPU"))
        else:  # the settings' LagrangesMethod sizes stop short of the chain: no reference
            rows.append(Row("`results` (defaults: checks, store filled)", case, t_six,
                            note=_stages(stdout)))
            rows.append(Row("`derive` (M, C, g, J, J̇q̇, p), in one process", case, t_model))
        rows += _textbook(settings, Path(tmp), warm)
        path = Path(tmp) / "ten.yaml"
        path.write_text(ten_link_yaml(10))
        start = time.perf_counter()
        stdout = command("results", path, "ten", dict(env, DERIVATIONS_CACHE=str(
            Path(tmp) / "ten-cache")))
        seconds = time.perf_counter() - start
        rows.append(Row("`results` (defaults, empty caches)", "10 links, 21 parameters",
                        seconds, note=_stages(stdout), **limit(seconds, 60)))
    return rows


SPATIAL = {"elbow": 30, "scara": 30, "seven": 60, "seven_pose": 60}  # data/<name>.yaml: `results` in s


@benchmark("Spatial arms",
           "`python -m derivations results data/<name>.yaml` with the default checks (40 random "
           "tables, derived on empty caches: the first run on a machine) for the shipped spatial "
           "arms: the RRR elbow and the RRP SCARA in closed form in their parameters, the "
           "seven-joint URDF arm with numbers.")
def bench_spatial(settings: Settings) -> list[Row]:
    if not settings.builds:
        return [Row("`results` of the spatial arms", "skipped (builds=False)", 0.0)]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, bound in SPATIAL.items():
            env = dict(os.environ, DERIVATIONS_CACHE=str(Path(tmp) / f"{name}-cache"))
            out = Path(tmp) / name
            start, spent = time.perf_counter(), _cpu()
            stdout = subprocess.run([settings.python, "-m", "derivations", "results",
                                     str(ROOT / "data" / f"{name}.yaml"), "--out", str(out)],
                                    cwd=ROOT, check=True, capture_output=True, text=True,
                                    env=env).stdout
            seconds, cpu = time.perf_counter() - start, _cpu() - spent
            methods = sorted({s["method"] for s in json.loads(
                (out / "results.json").read_text())["solutions"].values()})
            a = load(ROOT / "data" / f"{name}.yaml")
            rows.append(Row("`results` (defaults, empty caches)",
                            f"{name}: {a.robot.dof} joints, {a.robot.convention}", seconds,
                            note=f"{cpu:.3g} s of CPU; {', '.join(methods)}; " + _stages(stdout),
                            **limit(seconds, bound)))
    return rows


RESULTS_SPEEDUP = 10  # the six-link `results` process against LagrangesMethod's equations
DERIVE_SPEEDUP = 30   # its model alone (`derive`), in one process, against the same
TEXTBOOK_RATIO = 3    # the all-symbolic arm's `results` process against its derivation


def textbook_yaml(n: int = 3) -> str:
    """The textbook's general answer: n links (three), l1..ln, m1..mn and g all symbolic (no
    values), at a pose of π/4 and π/2, moving (q̇ ≠ 0)."""
    links = range(1, n + 1)
    params = "".join(f"  {p}{i}: {{unit: {u}}}\n" for p, u in (("l", "m"), ("m", "kg"))
                     for i in links)
    chain = "".join(f"    - {{length: l{i}, mass: m{i}}}\n" for i in links)
    q = ", ".join(("pi/4", "pi/2", "-pi/2")[i % 3] for i in range(n))
    qd = ", ".join(("1/2", "-1", "1/4")[i % 3] for i in range(n))
    return (f"name: textbook\nparameters:\n{params}  g: {{unit: m/s^2}}\nrobot:\n"
            f"  gravity: [0, -g]\n  links:\n{chain}state:\n  q: [{q}]\n  qd: [{qd}]\n"
            "task:\n  pdd: [-1, 0]\ncosts: [joint, absolute, inertia, torque]\n")


def _textbook(settings: Settings, tmp: Path, environment: dict) -> list[Row]:
    """`results` (no checks, no motion) for the all-symbolic three-link arm as a subprocess,
    against its derivation (model from the store, state, solutions) in this process."""
    path = tmp / "textbook.yaml"
    path.write_text(textbook_yaml(settings.symbolic_links))
    command = [settings.python, "-m", "derivations", "results", str(path), "--random-cases",
               "-1", "--no-motion"]
    folders = iter(range(100))

    def run():
        return subprocess.run(command + ["--out", str(tmp / f"textbook-{next(folders)}")],
                              cwd=ROOT, check=True, capture_output=True, text=True,
                              env=environment).stdout
    run()  # the model into the store, as the six-link rows have theirs
    cpu: dict[str, list] = {"results": [], "derivation": []}
    t_results, stdout = best_of(run, settings, cpu=cpu["results"])
    old = os.environ.get("DERIVATIONS_CACHE")
    os.environ["DERIVATIONS_CACHE"] = environment["DERIVATIONS_CACHE"]
    try:
        t_derivation, _ = best_of(lambda: derivation(load(path)), settings,
                                  cpu=cpu["derivation"])
    finally:
        if old is None:
            os.environ.pop("DERIVATIONS_CACHE")
        else:
            os.environ["DERIVATIONS_CACHE"] = old
    n = settings.symbolic_links
    case = f"{n} links, l1..l{n}, m1..m{n}, g symbolic, q̇ ≠ 0"
    ratio = t_results / t_derivation
    return [
        Row("`results --random-cases -1 --no-motion` (store filled)", case, t_results,
            target=f"≤ {TEXTBOOK_RATIO} × the derivation", met=ratio <= TEXTBOOK_RATIO,
            note=f"{ratio:.3g} × the derivation ({_ratio(cpu['results'][0], cpu['derivation'][0])}"
                 f" × in CPU time, {cpu['results'][0]:.3g} s); " + _stages(stdout)),
        Row("derivation (model from the store, state, the four costs), in one process", case,
            t_derivation, note=f"{cpu['derivation'][0]:.3g} s of CPU"),
    ]


# --- 4. verification -------------------------------------------------------------------------

def checks_child(path: str, random_cases: int) -> None:
    """Run in a fresh process: load, derive and run every check; print the timings as JSON."""
    t0 = time.perf_counter()
    t1 = time.perf_counter()
    a = load(path)
    d = derivation(a)
    t2 = time.perf_counter()
    results = run_checks(a.robot, a.values, a.q, a.qd, a.pdd, d.solutions, model=d.model,
                         random_cases=random_cases)
    t3 = time.perf_counter()
    print(json.dumps({"imports": t1 - t0, "derivation": t2 - t1, "checks": t3 - t2,
                      "results": len(results), "failed": len(failures(results))}))


def _verdict(report: dict) -> str:
    if report["failed"]:
        return f"{report['failed']} of {report['results']} checks FAILED"
    return f"{report['results']} checks, all passed"


@benchmark("Verification", "`run_checks` for the homework plus random arms: cold in a fresh "
           "process (the random arms' generic models are derived), and warm (models cached).")
def bench_checks(settings: Settings) -> list[Row]:
    cases = settings.random_cases
    code = ("import sys; from derivations.bench import checks_child; "
            "checks_child(sys.argv[1], int(sys.argv[2]))")

    def cold():
        out = subprocess.run([settings.python, "-c", code, str(HOMEWORK), str(cases)], cwd=ROOT,
                             check=True, capture_output=True, text=True)
        return json.loads(out.stdout.strip().splitlines()[-1])
    # the best whole process and the best run_checks inside one, over the same repetitions
    runs = []
    best_of(lambda: runs.append((time.perf_counter(), cold(), time.perf_counter())), settings)
    wall = min(end - start for start, _, end in runs)
    inner = min(runs, key=lambda r: r[1]["checks"])[1]
    a = load(HOMEWORK)
    d = derivation(a)

    def warm():
        return run_checks(a.robot, a.values, a.q, a.qd, a.pdd, d.solutions, model=d.model,
                          random_cases=cases)
    warm()  # derives and caches the generic models in this process
    t_warm, results = best_of(warm, settings)
    warm_report = {"results": len(results), "failed": len(failures(results))}
    case = f"homework + {cases} random arms"
    return [
        Row("fresh process: start, imports, load, derivation, checks", case, wall,
            note=f"imports {inner['imports']:.2f} s, derivation {inner['derivation']:.2f} s",
            **limit(wall, 5)),
        Row("`run_checks`, cold (in that process)", case, inner["checks"],
            note=_verdict(inner), **limit(inner["checks"], 5)),
        Row("`run_checks`, warm (generic models cached)", case, t_warm,
            note=_verdict(warm_report), **limit(t_warm, 5)),
    ]


# --- 5. generated code (derivations.code) -----------------------------------------------------

CODE_SPEEDUP = 5  # the generated M, C, g against lambdify of the unsimplified expressions
PINOCCHIO = (1e-6, 3e-6)  # s per call: Pinocchio's C++ RNEA on a 7-DoF arm, published figures


def chain_yaml(n: int) -> str:
    """An assignment of n uniform links with parameters l, m, g (values 1, 1, 9.81)."""
    links = "".join("    - {length: l, mass: m}\n" for _ in range(n))
    q = ", ".join(POSE[i % len(POSE)] for i in range(n))
    return (f"name: chain{n}\nparameters: {{l: 1, m: 1, g: 9.81}}\nrobot:\n  gravity: [0, -g]\n"
            f"  links:\n{links}state:\n  q: [{q}]\ntask:\n  pdd: [-1, 1/2]\ncosts: [joint]\n")


def per_call(fn: Callable[[], object], settings: Settings) -> float:
    """Seconds per call of fn: the best of `settings.repeats` timings of ~0.2 s each."""
    import timeit
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    return min(timer.repeat(max(settings.repeats, 1), number)) / number


@benchmark("Generated code", "Per call, at one state of the n-link chain of uniform links: the "
           "generated Python M(q), C(q, q̇) and g(q) together (`derivations.code`: named sines "
           "and cosines, common subexpressions, Python floats), against `sympy.lambdify` (numpy) of "
           "the model's expressions without their closed forms or common subexpressions "
           "(`derive(robot, closed_forms=False)`), and of the same with `cse=True`. "
           "Pinocchio-class C++ (RNEA on a 7-DoF arm, about 1-3 µs per call) is the physical "
           "anchor; it is quoted, not measured here.")
def bench_code(settings: Settings) -> list[Row]:
    from types import SimpleNamespace

    import numpy as np

    from .code import check, write
    from .spec.assignment import load
    from .symbolic.model import derive
    n = min(6, max(settings.chains))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"chain{n}.yaml"
        path.write_text(chain_yaml(n))
        a = load(path)
        model = derive(a.robot)
        write(SimpleNamespace(assignment=a, model=model), Path(tmp), code_version="bench")
        module = check.load_module(Path(tmp) / f"chain{n}.py")
    rng = np.random.default_rng(0)
    q, qd = rng.uniform(-np.pi, np.pi, n), rng.normal(size=n)
    values = [1.0, 1.0, 9.81]
    plain = derive(a.robot, closed_forms=False)
    args = [*plain.q, *plain.qd, *(p.symbol for p in a.parameters.values())]
    lambdified = {cse: [sp.lambdify(args, getattr(plain, k), modules="numpy", cse=cse)
                        for k in ("M", "C", "g")] for cse in (False, True)}
    point = [*q, *qd, *values]
    got = [module.M(q), module.C(q, qd), module.g(q)]  # the same numbers, or timing means nothing
    want = [np.asarray(f(*point), dtype=float).reshape(x.shape)
            for f, x in zip(lambdified[False], got)]
    if not all(np.allclose(x, y, rtol=1e-12, atol=1e-12) for x, y in zip(got, want)):
        raise RuntimeError("the generated M, C, g differ from lambdify's: nothing to compare")

    def generated():
        module.M(q), module.C(q, qd), module.g(q)

    def by_lambdify(cse: bool):
        fs = lambdified[cse]
        return lambda: [f(*point) for f in fs]
    t_generated = per_call(generated, settings)
    t_plain = per_call(by_lambdify(False), settings)
    t_cse = per_call(by_lambdify(True), settings)
    case = f"{n} uniform links"
    low, high = PINOCCHIO
    return [
        Row("generated Python M, C, g (one call each)", case, t_generated,
            target=f"< lambdify / {CODE_SPEEDUP} = {t_plain / CODE_SPEEDUP:.3g} s",
            met=t_generated * CODE_SPEEDUP < t_plain,
            note=f"{t_plain / t_generated:.3g}× faster than lambdify; lambdify with cse=True "
                 f"takes {t_cse / t_generated:.3g}× as long; {t_generated / high:.3g}–"
                 f"{t_generated / low:.3g}× the time of Pinocchio-class C++ RNEA (1–3 µs, 7 DoF)"),
        Row("sympy.lambdify (numpy) of M, C, g, unsimplified", case, t_plain),
        Row("the same with cse=True", case, t_cse),
    ]


# --- grading a class ---------------------------------------------------------------------------

GRADE_SUBMISSIONS = 100
GRADE_TARGET = 60.0    # seconds for the class, reports included
CHECK_TARGET = 3.0     # seconds for `check` of one file


@benchmark("Grading a class", f"`python -m derivations grade` of {GRADE_SUBMISSIONS} synthetic "
           "submissions of the homework (`grading.samples`: q̈ and τ of the four costs, M(q) "
           "and g(q), each right or with a planted error, as LaTeX, plain syntax or decimals), "
           "as a subprocess: the homework derived and checked once, every file judged, every "
           "corrected report (PDF, HTML) and the summary written; and `python -m derivations "
           "check` of one of those files in a fresh process, after a first run has left the "
           "arm's model in the store.")
def bench_grading(settings: Settings) -> list[Row]:
    from .grading.samples import write_class
    if not settings.builds:
        return [Row("grading", "skipped (builds=False)", 0.0)]
    count = GRADE_SUBMISSIONS if settings.repeats > 1 else 20
    env = dict(os.environ, SOURCE_DATE_EPOCH="0")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "class"
        write_class(HOMEWORK, folder, count, seed=1)
        start, cpu = time.perf_counter(), _children_cpu()
        done = subprocess.run([settings.python, "-m", "derivations", "grade", str(folder),
                               "--assignment", str(HOMEWORK),
                               "--out", str(Path(tmp) / "graded")], cwd=ROOT,
                              capture_output=True, text=True, env=env)
        seconds, cpu = time.perf_counter() - start, _children_cpu() - cpu
        if done.returncode != 0:
            raise RuntimeError(f"grade failed: {done.stderr[-2000:]}")
        target = limit(seconds, GRADE_TARGET) if count == GRADE_SUBMISSIONS else {}
        # The CPU time says what the class costs whatever else shares the machine.
        rows.append(Row("`grade`: judge every file, its corrected report, the summary",
                        f"{count} submissions of the homework", seconds,
                        note=f"{cpu:.1f} s of CPU (pandoc and typst included); "
                             + _stages(done.stdout.replace("judged ", "#")), **target))
        check = [settings.python, "-m", "derivations", "check", str(folder / "student001.yaml")]
        subprocess.run(check, cwd=ROOT, capture_output=True, env=env)  # the store filled
        seconds, _ = best_of(lambda: subprocess.run(check, cwd=ROOT, capture_output=True,
                                                    env=env), settings)
        rows.append(Row("`check` of one submission (fresh process, model stored)",
                        "student001 (10 values)", seconds, **limit(seconds, CHECK_TARGET)))
    return rows


# --- variants at class scale ------------------------------------------------------------------

VARIANT_COUNT = 40
VARIANTS_TARGET = 300.0   # seconds for the variants with their handouts and keys, 2 cores
CLASS_TARGET = 30.0       # seconds to grade a student per variant from the kept results
FOUR_VARIANTS = ROOT / "tests" / "fixtures" / "four_link_variants.yaml"


@benchmark("Variants at class scale", f"`python -m derivations variants` of {VARIANT_COUNT} "
           "variants of a four-link arm with a parameter per link "
           "(`tests/fixtures/four_link_variants.yaml`: l1, m1, m4 and two joint angles drawn), "
           "each with its handout, its answer key and its kept results, two at a time "
           "(`--jobs 2`), in a store of its own (the arm's model derived once, then shared); "
           "then `python -m derivations grade` of a student per variant (a claims file of each "
           "cost's q̈, λ and τ in numbers, a sign slipped in some) with a roster naming each "
           "one's variant, from the kept results, reports and summary included.")
def bench_variants(settings: Settings) -> list[Row]:
    if not settings.builds:
        return [Row("variants", "skipped (builds=False)", 0.0)]
    count = VARIANT_COUNT if settings.repeats > 1 else 4
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        env = dict(os.environ, SOURCE_DATE_EPOCH="0", DERIVATIONS_CACHE=str(tmp / "store"))
        out = tmp / "variants"
        start, cpu = time.perf_counter(), _children_cpu()
        done = subprocess.run([settings.python, "-m", "derivations", "variants",
                               str(FOUR_VARIANTS), "--count", str(count), "--seed", "1",
                               "--out", str(out), "--jobs", "2"], cwd=ROOT,
                              capture_output=True, text=True, env=env)
        seconds, cpu = time.perf_counter() - start, _children_cpu() - cpu
        if done.returncode != 0:
            raise RuntimeError(f"variants failed: {done.stderr[-2000:]}")
        target = limit(seconds, VARIANTS_TARGET) if count == VARIANT_COUNT else {}
        rows.append(Row("`variants`: each variant's assignment, handout.pdf, key.pdf and "
                        "results, two at a time", f"{count} variants of a four-link arm",
                        seconds, note=f"{cpu:.0f} s of CPU (typst and pandoc included)",
                        **target))
        folder, roster = _variant_class(out, tmp)
        start, cpu = time.perf_counter(), _children_cpu()
        done = subprocess.run([settings.python, "-m", "derivations", "grade", str(folder),
                               "--assignment", str(out / "index.csv"), "--roster",
                               str(roster), "--out", str(tmp / "graded"), "--jobs", "2"],
                              cwd=ROOT, capture_output=True, text=True, env=env)
        seconds, cpu = time.perf_counter() - start, _children_cpu() - cpu
        if done.returncode != 0:
            raise RuntimeError(f"grade failed: {done.stderr[-2000:]}")
        derived = len(re.findall(r"solved\s+[\d.]+ s", done.stdout))
        target = limit(seconds, CLASS_TARGET) if count == VARIANT_COUNT else {}
        rows.append(Row("`grade` of a student per variant from the kept results, reports "
                        "and summary", f"{count} students, {count} variants", seconds,
                        note=f"{cpu:.0f} s of CPU; every variant read from its kept results, "
                             f"{derived} derived again", **target))
    return rows


def _variant_class(variants: Path, tmp: Path) -> tuple[Path, Path]:
    """A student per variant: each cost's q̈, λ and τ from the variant's results.json, in
    numbers to five figures, a sign slipped in every third; and the roster of the class."""
    import csv
    import json
    import yaml
    folder = tmp / "class"
    folder.mkdir()
    lines = ["id,name,variant"]
    with (variants / "index.csv").open(encoding="utf-8") as handle:
        index = list(csv.DictReader(handle))
    for k, row in enumerate(index, start=1):
        data = json.loads((variants / row["results"]).read_text(encoding="utf-8"))
        claims = []
        for cid, s in data["solutions"].items():
            for quantity in ("qdd", "lambda", "tau"):
                numbers = [f"{e['value']:.5g}" for e in s[quantity]]
                if k % 3 == 0 and quantity == "tau":
                    numbers[0] = f"{-s[quantity][0]['value']:.5g}"
                claims.append({"id": f"{cid}.{quantity}", "quantity": quantity, "cost": cid,
                               "answer": numbers})
        student = f"s{k:03d}"
        (folder / f"{student}.yaml").write_text(yaml.safe_dump(
            {"assignment": FOUR_VARIANTS.name, "claims": claims}), encoding="utf-8")
        lines.append(f"{student},Student {k},{row['variant']}")
    roster = tmp / "roster.csv"
    roster.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return folder, roster


def _children_cpu() -> float:
    """CPU seconds (user and system) of the child processes waited for so far."""
    import resource
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


# --- the command -----------------------------------------------------------------------------

def render(machine_info: dict[str, str], sections: Sequence[tuple[Benchmark, list[Row]]],
           settings: Settings) -> str:
    head = ["# Benchmark", "",
            "Wall-clock seconds, best of up to "
            f"{settings.repeats} repetitions (fewer where one takes long); sympy's cache is "
            "cleared before each. The machine may be shared: compare figures from one run.", ""]
    head += [f"- {k}: {v}" for k, v in machine_info.items()]
    parts = ["\n".join(head)]
    for i, (b, rows) in enumerate(sections, 1):
        parts.append(f"## {i}. {b.title}\n\n{b.description}\n\n{table(rows)}".replace(
            "\n\n\n", "\n\n"))
    return "\n\n".join(parts) + "\n"


def run(settings: Settings, out: Path | None, benchmarks: Sequence[Benchmark] | None = None,
        echo: Callable[[str], None] = print) -> str:
    """Run the benchmarks, print each table as it is done and write the Markdown to `out`."""
    info = machine()
    sections = []
    for b in BENCHMARKS if benchmarks is None else benchmarks:
        start = time.perf_counter()
        rows = b.run(settings)
        sections.append((b, rows))
        echo(f"\n## {b.title}  ({time.perf_counter() - start:.1f} s)\n\n{table(rows)}")
    try:  # the machine may be shared: what else ran, at the start and at the end
        info["load average at the end"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        pass
    text = render(info, sections, settings)
    if out is not None:
        write_atomic(Path(out), text)
    return text
