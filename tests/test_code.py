"""The generated code (derivations.code): the Python module and the MATLAB files agree with
results.json at the assignment's state and with the checks' independent model at random states;
they are reproducible, readable, refuse bad parameters; and a broken generator is caught.

The MATLAB files run under GNU Octave (Debian package `octave`); without it those tests skip.
"""
import dataclasses
import doctest
import hashlib
import json
import os
import re
import subprocess
import sys
import textwrap
from collections import Counter
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp

from derivations import batch
from derivations.code import CodeCheckFailed, check, common, files, generate, matlab, python, write
from derivations.code.names import NameClash, appendix, identifier, names
from derivations.errors import InputError
from derivations.results.serialise import to_json
from derivations.spec.assignment import load
from derivations.symbolic.derivation import derivation
from derivations.symbolic.derivation import model as stored_model
from derivations.version import code_version
from tests.conftest import HANG, requires

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"
FIXTURES = ROOT / "tests" / "fixtures"
needs_octave = requires(check.OCTAVE_PACKAGE)

# Not tuned for: four links with a parameter per link, q̇ ≠ 0, a centre of mass and an inertia
# of their own, a custom weight on q̈ whose id is no identifier and a custom weight on τ.
UNTUNED = """\
name: four-params
title: Four links with per-link parameters
parameters:
  l1: {value: 0.7, unit: m}
  l2: {value: 0.5, unit: m}
  l3: {value: 0.4, unit: m}
  l4: {value: 0.25, unit: m}
  m1: {value: 4, unit: kg}
  m2: {value: 2.5, unit: kg}
  m3: {value: 1.2, unit: kg}
  m4: {value: 0.6, unit: kg}
  c4: {value: 0.15, unit: m, description: centre of mass of the last link}
  g: {value: 9.81, unit: m/s^2}
robot:
  gravity: [0, -g]
  links:
    - {length: l1, mass: m1}
    - {length: l2, mass: m2}
    - {length: l3, mass: m3}
    - {length: l4, mass: m4, com: c4, inertia: m4*l4**2/10}
state:
  q: [pi/6, -pi/3, pi/4, -pi/6]
  qd: [1/2, -1/4, 1, -1]
task:
  pdd: [1, -1/2]
costs:
  - joint
  - torque
  - {id: wrist-heavy, weight: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 2, 0], [0, 0, 0, 5]]}
  - {id: elbow_torque, torque_weight: [[1, 0, 0, 0], [0, 3, 0, 0], [0, 0, 3, 0], [0, 0, 0, 1]]}
"""
DATA_CASES = ("homework", "homework_moving", "two_link")
# Spatial arms (tests/fixtures): four joints as a modified DH table with a prismatic joint, every
# number given (solved exactly, with results.json); an RRR elbow as a standard table whose
# parameters all lack values (from the model alone, checked at random values).
SPATIAL_CASES = {"spatial_four": True, "spatial_elbow": False}
SPATIAL_FILES = {"spatial_four": ROOT / "data" / "spatial_four.yaml",
                 "spatial_elbow": ROOT / "tests" / "fixtures" / "spatial_elbow.yaml"}


@dataclasses.dataclass
class Case:
    assignment: object
    model: object
    results: dict | None  # results.json's content (None: not derived, too slow exactly)
    folder: Path
    module: object

    @property
    def names(self):
        return names(self.assignment.name, self.cost_ids)

    @property
    def cost_ids(self):
        return [c.id for c in self.assignment.costs]

    @property
    def solvers(self):
        return {cid: m for cid, (_, m) in self.names.solvers.items()}


def make_case(path: Path, folder: Path, *, solve: bool) -> Case:
    a = load(path)
    if solve:
        d = derivation(a)
        results = json.loads(json.dumps(to_json(d)))
        model = d.model
    else:  # the generator needs the model alone; the exact solutions would take minutes
        results, model = None, stored_model(a.robot)
    write(SimpleNamespace(assignment=a, model=model), folder, code_version="test")
    module = check.load_module(folder / names(a.name, [c.id for c in a.costs]).python_file)
    return Case(a, model, results, folder, module)


def make_large_case(path: Path, folder: Path, *, solve: bool) -> Case:
    """make_case with the routes of a large model (CHRISTOFFEL_TERMS, PUT_BACK_TEMPORARIES)
    taken at any size: C from the Christoffel symbols, cse's temporaries put back in one pass."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(common, "CHRISTOFFEL_TERMS", 0)
        patch.setattr(common, "PUT_BACK_TEMPORARIES", 0)
        return make_case(path, folder, solve=solve)


LARGE_ROUTES = ("spatial_four, as a large model", "homework, as a large model")


@pytest.fixture(scope="module", params=DATA_CASES + ("four_link", "untuned", *SPATIAL_CASES,
                                                     *LARGE_ROUTES))
def case(request, tmp_path_factory):
    """An assignment and its generated code; exactly solved (with results.json) for DATA_CASES
    and spatial_four, the others from the model alone (their exact solutions take seconds to
    minutes, or have no values to take); and two through the routes of a large model."""
    if request.param in LARGE_ROUTES:
        stem = request.param.split(",")[0]
        path = SPATIAL_FILES[stem] if stem in SPATIAL_FILES else DATA / f"{stem}.yaml"
        return make_large_case(path, tmp_path_factory.mktemp("large"), solve=True)
    if request.param == "untuned":
        path = tmp_path_factory.mktemp("untuned") / "four-params.yaml"
        path.write_text(UNTUNED)
    elif request.param in SPATIAL_CASES:
        path = SPATIAL_FILES[request.param]
    else:
        path = DATA / f"{request.param}.yaml"
    return make_case(path, tmp_path_factory.mktemp("code"), solve=request.param in DATA_CASES
                     or SPATIAL_CASES.get(request.param, False))


@pytest.fixture(scope="module", params=list(SPATIAL_CASES))
def spatial(request, tmp_path_factory):
    """A spatial arm and its generated code, as `case` makes them."""
    return make_case(SPATIAL_FILES[request.param], tmp_path_factory.mktemp("spatial"),
                     solve=SPATIAL_CASES[request.param])


@pytest.fixture(scope="module")
def homework(tmp_path_factory):
    return make_case(DATA / "homework.yaml", tmp_path_factory.mktemp("homework"), solve=True)


@pytest.fixture(scope="module")
def random_states(case):
    states = check.random_states(case.assignment)
    return states, check.reference(case.assignment, states, case.model)


def agree(got, want, a, states):
    return check.compare(got, want, check.tolerances(want, a, states))


# --- the Python module --------------------------------------------------------------------------

def test_python_equals_the_results_at_the_assignment_state(case):
    if case.results is None:
        pytest.skip("not solved exactly here: checked against Newton–Euler alone")
    state = check.assignment_state(case.assignment)
    want = check.expected(case.results)
    got = check.evaluate_python(case.module, state, case.cost_ids)
    assert set(want) >= {"M", "C", "g", "J", "Jdot_qd", "p"} | {f"{c}.qdd" for c in case.cost_ids}
    assert agree(got, want, case.assignment, state) == []


def test_python_equals_the_independent_model_at_the_assignment_state(case):
    state = check.assignment_state(case.assignment)
    if state is None:
        pytest.skip("a parameter has no value: checked at random values alone")
    want = check.reference(case.assignment, state, case.model)
    got = check.evaluate_python(case.module, state, case.cost_ids)
    assert agree(got, want, case.assignment, state) == []


def test_python_equals_the_independent_model_at_random_states(case, random_states):
    states, want = random_states
    assert states.cases == check.RANDOM_STATES
    got = check.evaluate_python(case.module, states, case.cost_ids)
    assert agree(got, want, case.assignment, states) == []
    # the parameters vary, so params reaches every function
    assert len({p["m1" if "m1" in p else next(iter(p))] for p in states.params}) > 1


def test_the_tolerance_widens_only_with_the_kkt_condition_number():
    """κ(K) of the joint cost for M = diag(1, s), J = (1 0): the tolerance is TOLERANCE while
    CONDITIONING ε κ(K) is smaller, and CONDITIONING ε κ(K) past that."""
    a = load(DATA / "two_link.yaml")
    states = check.States(np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2)), ({}, {}))
    J = np.array([[[1.0, 0.0], [0.0, 1.0]], [[1.0, 0.0], [0.0, 1e-9]]])
    want = {"M": np.stack([np.eye(2)] * 2), "J": J, "Cqd": np.zeros((2, 2)),
            "g": np.zeros((2, 2)), "joint.qdd": np.zeros((2, 2))}
    allowed = check.tolerances(want, a, states)
    assert allowed["M"].tolist() == [check.TOLERANCE] * 2
    assert allowed["joint.qdd"][0] == check.TOLERANCE
    K = np.block([[np.eye(2), -J[1].T], [J[1], np.zeros((2, 2))]])
    assert allowed["joint.qdd"][1] == pytest.approx(
        check.CONDITIONING * np.finfo(float).eps * np.linalg.cond(K))
    assert allowed["joint.qdd"][1] > 1e3 * check.TOLERANCE


def test_tables_print_the_results(homework):
    text = homework.module.tables()
    rows = {cid: label for cid, label in homework.module.COSTS.items()}
    got = check.parse_tables(text, rows)
    want = check.expected_tables(homework.results)
    assert set(got) == set(want)
    assert check.compare(got, want) == []


def test_main_takes_parameters_and_refuses_bad_arguments(homework, capsys):
    assert homework.module.main(["m=2"]) == 0
    shown = check.parse_tables(capsys.readouterr().out, homework.module.COSTS)
    state = homework.module.STATE
    _, tau, _ = homework.module.solve_torque(**state, params={"m": 2})
    np.testing.assert_allclose(shown["torque.tau"][0], tau, rtol=1e-14)
    assert homework.module.main(["m=heavy"]) == 2
    assert "usage: python homework.py" in capsys.readouterr().err
    assert homework.module.main(["mass=2"]) == 2
    assert "unknown parameter(s) mass" in capsys.readouterr().err


def test_the_module_docstring_example_runs(homework):
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner()
    (test,) = [t for t in finder.find(homework.module) if t.name == homework.module.__name__]
    assert test.examples
    runner.run(test)
    assert runner.failures == 0


def test_module_constants(homework):
    m = homework.module
    assert m.PARAMS == {"l": 1.0, "m": 1.0, "g": 9.81}
    np.testing.assert_allclose(m.STATE["q"], [-np.pi / 4, np.pi / 2, -np.pi / 2], rtol=0)
    assert list(m.COSTS) == ["joint", "absolute", "inertia", "torque"]
    assert m.COSTS["joint"] == "A (joint)"
    assert m.SOLVERS["torque"] is m.solve_torque


def test_arguments_of_the_wrong_size_are_refused(homework):
    with pytest.raises(ValueError, match="q must have 3 entries"):
        homework.module.M([0.1, 0.2])
    with pytest.raises(ValueError, match="pdd must have 2 entries"):
        homework.module.solve_joint([0, 1, 1], [0, 0, 0], [1, 2, 3])


# --- MATLAB under Octave ------------------------------------------------------------------------

@needs_octave
def test_octave_equals_the_independent_model_at_random_states(case, random_states):
    states, want = random_states
    got = check.evaluate_octave(case.folder / "matlab", case.names.stem, case.solvers, states)
    assert agree(got, want, case.assignment, states) == []


@needs_octave
def test_octave_equals_the_results_at_the_assignment_state(case):
    state = check.assignment_state(case.assignment)
    if state is None:
        pytest.skip("a parameter has no value: checked at random values alone")
    want = check.expected(case.results) if case.results else check.reference(
        case.assignment, state, case.model)
    got = check.evaluate_octave(case.folder / "matlab", case.names.stem, case.solvers, state)
    assert agree(got, want, case.assignment, state) == []


@needs_octave
@pytest.mark.parametrize("path", [DATA / "homework.yaml", DATA / "homework_moving.yaml",
                                  SPATIAL_FILES["spatial_four"]], ids=lambda p: p.stem)
def test_octave_tables_script_prints_the_results(path, tmp_path):
    c = make_case(path, tmp_path, solve=True)
    folder = tmp_path / "matlab"
    done = subprocess.run([check.octave(), "--quiet", "--no-history", "--norc",
                           f"{c.names.stem}_tables.m"], cwd=folder, capture_output=True,
                          text=True, timeout=HANG)
    assert done.returncode == 0, done.stderr
    got = check.parse_tables(done.stdout, c.module.COSTS)
    want = check.expected_tables(c.results)
    assert set(got) == set(want)
    assert check.compare(got, want) == []


# --- parameters without values, and bad parameters ----------------------------------------------

SYMBOLIC = """\
name: open
parameters:
  l: {value: 1, unit: m}
  m: {unit: kg, description: link mass (left open)}
  g: 9.81
  w: {value: 4, description: the base joint's weight}
robot:
  gravity: [0, -g]
  links: [{length: l, mass: m}, {length: l, mass: m}, {length: l, mass: m}]
state:
  q: [pi/3, pi/4, -pi/2]
task:
  pdd: [0, 1]
costs: [joint, torque, {id: heavy, weight: [[w, 0, 0], [0, 1, 0], [0, 0, 1]]}]
"""


@pytest.fixture(scope="module")
def open_case(tmp_path_factory):
    path = tmp_path_factory.mktemp("open") / "open.yaml"
    path.write_text(SYMBOLIC)
    return make_case(path, tmp_path_factory.mktemp("open-code"), solve=False)


def test_a_parameter_without_value_must_be_given(open_case):
    m = open_case.module
    assert m.PARAMS["m"] is None
    with pytest.raises(ValueError, match="parameter 'm' has no value in the assignment"):
        m.M([0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="parameter 'm' has no value"):
        m.tables()
    assert "m has no value in the assignment: params must give it" in " ".join(
        m.M.__doc__.split())
    np.testing.assert_allclose(m.M([0.1, 0.2, 0.3], {"m": 2}), 2 * m.M([0.1, 0.2, 0.3], {"m": 1}))
    m.J([0.1, 0.2, 0.3])  # reads l alone, which has a value
    states = check.random_states(open_case.assignment, 10)
    want = check.reference(open_case.assignment, states, open_case.model)
    got = check.evaluate_python(m, states, open_case.cost_ids)
    assert agree(got, want, open_case.assignment, states) == []
    assert "w, = _parameters(params, \"w\")" in (open_case.folder / "open.py").read_text()
    # the weight's parameter reaches the solver: w = 1 is the joint cost
    q, qd, pdd = [0.1, 0.2, 0.3], [0, 0, 0], [0, 1]
    joint = m.solve_joint(q, qd, pdd, {"m": 1})
    for a, b in zip(m.solve_heavy(q, qd, pdd, {"m": 1, "w": 1}), joint):
        np.testing.assert_allclose(a, b, rtol=1e-12)
    assert not np.allclose(m.solve_heavy(q, qd, pdd, {"m": 1})[0], joint[0])


def test_an_unknown_parameter_is_refused(homework):
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) mass; accepted: l, m, g"):
        homework.module.g([0, 0, 0], {"mass": 2})


@needs_octave
def test_octave_names_a_missing_or_unknown_parameter(open_case):
    folder = open_case.folder / "matlab"
    with pytest.raises(RuntimeError, match="parameter 'm' has no value in the assignment"):
        check.run_octave(folder, "open_M([0.1; 0.2; 0.3]);")
    with pytest.raises(RuntimeError, match="unknown parameter 'mass'; accepted: l, m, g, w"):
        check.run_octave(folder, "open_M([0.1; 0.2; 0.3], struct('mass', 2));")
    out = check.run_octave(folder, "M = open_M([0.1; 0.2; 0.3], struct('m', 2)); "
                                   "fprintf('%.17g', M(3, 3));")
    np.testing.assert_allclose(float(out), open_case.module.M([0.1, 0.2, 0.3], {"m": 2})[2, 2],
                               rtol=1e-14)


# --- names --------------------------------------------------------------------------------------

def test_identifiers():
    assert identifier("homework") == "homework"
    assert identifier("bench-exact-6") == "bench_exact_6"
    assert identifier("2link") == "arm_2link"
    n = names("lab.3", ["joint", "heavy-base"])
    assert (n.stem, n.python_file) == ("lab_3", "lab_3.py")
    assert n.solvers["heavy-base"] == ("solve_heavy_base", "lab_3_heavy_base")
    assert n.matlab["Jdot_qd"] == "lab_3_Jdot_qd"


@pytest.mark.parametrize("ids, key", [(["joint", "a-b", "a_b"], "costs[2].id"),
                                      (["joint", "M"], "costs[1].id"),
                                      (["tables"], "costs[0].id"),
                                      (["x" * 60], "costs[0].id")])
def test_clashing_names_are_refused(ids, key):
    with pytest.raises(NameClash) as caught:
        names("homework", ids)
    assert caught.value.key == key
    assert appendix("homework", [(cid, "1") for cid in ids], []) is None


def test_a_clash_is_an_input_error_naming_the_file_and_key(tmp_path):
    text = (DATA / "homework_moving.yaml").read_text().replace("heavy_base", "M")
    path = tmp_path / "clash.yaml"
    path.write_text(text)
    a = load(path)
    with pytest.raises(InputError) as caught:
        files(SimpleNamespace(assignment=a, model=stored_model(a.robot)), code_version="x")
    assert caught.value.key == "costs[4].id"
    assert caught.value.line is not None
    assert "homework_moving_M" in str(caught.value) and str(path) in str(caught.value)


def test_a_parameter_named_like_the_code_s_own_names_is_renamed(tmp_path):
    text = SYMBOLIC.replace("  l: {value: 1, unit: m}", "  c1: {value: 1, unit: m}\n  "
                            "h: {value: 2}").replace("length: l,", "length: c1*h,")
    path = tmp_path / "names.yaml"
    path.write_text(text)
    a = load(path)
    plan = common.plan(a, stored_model(a.robot), code_version="x", source="names.yaml")
    local = {p.name: p.local for p in plan.parameters}
    assert local == {"c1": "c1_", "h": "h_", "m": "m", "g": "g", "w": "w"}
    g = next(r for r in plan.routines if r.name == "g")
    assert [p.local for p in g.parameters] == ["c1_", "h_", "m", "g_"]  # g is the result
    text = python.module(plan)
    compile(text, "names.py", "exec")
    assert 'c1_, h_, m = _parameters(params, "c1", "h", "m")' in text


# --- what the files look like -------------------------------------------------------------------

def test_files_and_headers(homework):
    written = sorted(p.relative_to(homework.folder).as_posix()
                     for p in homework.folder.rglob("*") if p.is_file())
    stems = ["M", "C", "g", "J", "Jdot_qd", "p", "joint", "absolute", "inertia", "torque",
             "params", "tables"]
    assert written == sorted(["homework.py"] + [f"matlab/homework_{s}.m" for s in stems])
    for path in homework.folder.rglob("*.*"):
        text = path.read_text(encoding="utf-8")
        assert "derivations test" in text and homework.assignment.sha256 in " ".join(
            text.replace("%", " ").split()), path
        assert str(homework.folder) not in text and "/tmp" not in text and "/work" not in text
    for path in (homework.folder / "matlab").glob("*.m"):
        text = path.read_text(encoding="ascii")  # MATLAB guesses the encoding: ASCII only
        first, second = text.splitlines()[:2]
        if path.stem.endswith("_tables"):  # a script
            assert first.startswith(f"%{path.stem.upper()}  ")
        else:  # one function per file, named for it, with its help text
            assert first.startswith("function ") and f" {path.stem}(" in first, path
            assert second.startswith(f"%{path.stem.upper()}  "), path


def test_readable_one_statement_per_line_named_intermediates(homework):
    text = (homework.folder / "homework.py").read_text()
    body = text.split("def M(", 1)[1].split("\ndef ", 1)[0].split('"""', 2)[2]  # the code
    assert "    c23 = cos(q2 + q3)\n" in body
    assert "    x0 = l**2*m\n" in body
    assert "    M11 = x0*(3*c2 + c23 + c3 + 4)\n" in body
    assert "        [M12, M22, M23],\n" in body  # the lower triangle names the upper entries
    assert ";" not in body
    m_file = (homework.folder / "matlab" / "homework_M.m").read_text()
    assert "c23 = cos(q2 + q3);\n" in m_file and "M11 = x0*(3*c2 + c23 + c3 + 4);\n" in m_file
    assert ".*" not in m_file and ".^" not in m_file
    solver = (homework.folder / "matlab" / "homework_torque.m").read_text()
    assert "z = K \\ [-f; b];" in solver and "inv(" not in solver
    assert "np.linalg.solve(K" in text and "inv(" not in text
    for line in text.splitlines():
        assert len(line) <= python.WIDTH, line


def test_long_sums_are_wrapped():
    import sympy as sp
    xs = sp.symbols("a0:40")
    lines = common.wrapped("y", sp.Add(*xs), python.Printer().doprint, indent="    ", width=60,
                           open_="(", close=")")
    assert len(lines) > 3 and all(len(x) <= 60 for x in lines)
    assert sp.sympify(" ".join(x.strip() for x in lines).split("=", 1)[1]) == sp.Add(*xs)
    lines = common.wrapped("y", sp.Add(*xs), matlab.Printer().doprint, indent="", width=60,
                           continuation=" ...", end=";")
    assert all(x.endswith(" ...") for x in lines[:-1]) and lines[-1].endswith(";")


def test_generation_is_byte_reproducible_across_processes(homework, tmp_path):
    """Another process, another hash seed, the model derived afresh rather than read from the
    store: the same bytes."""
    script = textwrap.dedent(f"""
        from types import SimpleNamespace
        from derivations.spec.assignment import load
        from derivations.symbolic.model import derive
        from derivations.code import write
        a = load({str(DATA / 'homework.yaml')!r})
        write(SimpleNamespace(assignment=a, model=derive(a.robot)), {str(tmp_path)!r},
              code_version="test", source="data/homework.yaml")
    """)
    subprocess.run([sys.executable, "-c", script], check=True, cwd=ROOT,
                   env=dict(os.environ, PYTHONHASHSEED="12345"))
    digest = lambda folder: {p.relative_to(folder).as_posix(): hashlib.sha256(  # noqa: E731
        p.read_bytes()).hexdigest() for p in sorted(folder.rglob("*")) if p.is_file()}
    assert digest(tmp_path) == digest(homework.folder)


# --- a broken generator is caught ---------------------------------------------------------------

def _drop_first_temporary(cse):
    def broken(exprs):
        temporaries, reduced = cse(exprs)
        return temporaries[1:], reduced  # x0 is used but never assigned
    return broken


def _transpose_J(routine):
    def broken(name, matrix, *args):
        return routine(name, matrix.T if name == "J" else matrix, *args)
    return broken


def _symmetric_C(routine):
    def broken(name, matrix, *args):
        return routine(name, (matrix + matrix.T) / 2 if name == "C" else matrix, *args)
    return broken


def _first_entry_only(cse):  # a CSE substitution applied to the first expression alone
    def broken(exprs):
        temporaries, reduced = cse(exprs)
        if not temporaries:
            return temporaries, reduced
        s, e = temporaries[-1]
        return temporaries, [reduced[0]] + [r.xreplace({s: e + 1}) for r in reduced[1:]]
    return broken


MUTATIONS = {
    "a CSE temporary dropped": ("_cse", _drop_first_temporary),
    "a CSE substitution changed after the first entry": ("_cse", _first_entry_only),
    "J transposed": ("routine", _transpose_J),
    "C symmetrised (C q̇ changes, M stays)": ("routine", _symmetric_C),
}


@pytest.mark.parametrize("mutation", sorted(MUTATIONS))
def test_checks_catch_a_broken_generator(mutation, homework, monkeypatch, tmp_path):
    attr, breaker = MUTATIONS[mutation]
    monkeypatch.setattr(common, attr, breaker(getattr(common, attr)))
    write(homework, tmp_path, code_version="test")
    problems = check.check_python(tmp_path / "homework.py", homework.assignment, homework.model,
                                  homework.results, cases=10)
    assert problems, mutation


def test_a_large_model_s_C_is_its_christoffel_sum(tmp_path):
    """Past CHRISTOFFEL_TERMS, C reads the steps ∂M_kj/∂q_i (dM<kj>_<i>), and equals the
    model's own C entry by entry (the check reads the model's C term by term)."""
    c = make_large_case(SPATIAL_FILES["spatial_four"], tmp_path, solve=False)
    text = (tmp_path / c.names.python_file).read_text()
    body = text[text.index("def C("):text.index("def g(")]
    assert re.search(r"^    dM\d\d_\d = ", body, re.M)
    assert re.search(r"^    C11 = .*dM11_\d\*qd\d/2", body, re.M)
    states = check.random_states(c.assignment, 20)
    want = check.reference(c.assignment, states, c.model)
    got = check.evaluate_python(c.module, states, c.cost_ids)
    assert check.compare(got, {k: want[k] for k in ("C", "Cqd")}) == []


def _one_sign(dM, i, j, k):
    return (dM(k, j, i) - dM(k, i, j) - dM(i, j, k)) / 2


def _right_Cqd(dM, i, j, k):  # Γ_ijk plus a part antisymmetric in i, j: C q̇ stays right
    return _CHRISTOFFEL(dM, i, j, k) + (dM(k, j, i) - dM(k, i, j)) / 2


_CHRISTOFFEL = common.christoffel_symbol


@pytest.mark.parametrize("symbol", [_one_sign, _right_Cqd], ids=lambda f: f.__name__)
def test_checks_catch_a_wrong_christoffel_symbol(symbol, monkeypatch, tmp_path):
    monkeypatch.setattr(common, "christoffel_symbol", symbol)
    c = make_large_case(SPATIAL_FILES["spatial_four"], tmp_path, solve=False)
    problems = check.check_python(tmp_path / c.names.python_file, c.assignment, c.model,
                                  cases=10)
    assert any(p.startswith("at random state C: ") for p in problems), problems


def test_put_back_once_keeps_the_expressions():
    """The one-pass put-back: what the temporaries stand for, substituted back, is what went
    in; a temporary used once, or saving no more than two operations, is gone."""
    x, y, z = sp.symbols("x y z")
    exprs = [sp.cos(x + y)**2 + sp.sin(x + y)*z, (x*y + z)**3 + sp.sin(x + y)*(x*y + z),
             3*(x*y + z) + sp.cos(x + y)*y, (x*y + z)**2 * sp.cos(x + y)]
    temporaries, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), order="canonical")
    kept, back = common._put_back_once(temporaries, reduced, set().union(
        *(e.free_symbols for e in exprs)))
    assert 0 < len(kept) < len(temporaries)
    value = {}
    for s, e in kept:
        value[s] = e.xreplace(value)
    assert [sp.expand(e.xreplace(value) - f) for e, f in zip(back, exprs)] == [0] * len(exprs)
    uses = Counter()
    for e in (*(e for _, e in kept), *back):
        uses.update(common._occurrences(e, {s for s, _ in kept}))
    assert all(uses[s] >= 2 for s, _ in kept)


@pytest.mark.parametrize("old, new", [
    ("K = np.block([[H, -Jq.T]", "K = np.block([[H, Jq.T]"),       # λ of the wrong sign
    ("return qdd, Mq @ qdd + h, lam", "return qdd, Mq @ qdd, lam"),  # τ without C q̇ + g
    ("W = A.T @ A", "W = A @ A.T"),                                 # the absolute cost's W
])
def test_checks_catch_a_broken_solver(old, new, homework, tmp_path):
    text = (homework.folder / "homework.py").read_text()
    assert old in text
    (tmp_path / "homework.py").write_text(text.replace(old, new))
    problems = check.check_python(tmp_path / "homework.py", homework.assignment, homework.model,
                                  homework.results, cases=10)
    assert problems


@needs_octave
@pytest.mark.parametrize("file, old, new", [
    ("homework_J.m", "J = [J11, J12, J13\n     J21, J22, J23];",
     "J = [J11, J12, J13\n     J21, J22, -J23];"),
    ("homework_torque.m", "H = M'*W*M;", "H = W;"),
    ("homework_C.m", "x2 = x1*(qd1 + qd2 + qd3);", "x2 = x1*(qd1 + qd2);"),
])
def test_octave_checks_catch_broken_matlab(file, old, new, homework, tmp_path):
    import shutil
    folder = tmp_path / "matlab"
    shutil.copytree(homework.folder / "matlab", folder)
    text = (folder / file).read_text()
    assert old in text
    (folder / file).write_text(text.replace(old, new))
    states = check.random_states(homework.assignment, 5)
    want = check.reference(homework.assignment, states, homework.model)
    got = check.evaluate_octave(folder, "homework", homework.solvers, states)
    assert agree(got, want, homework.assignment, states) != []


# --- the build step, verify, the report's appendix ----------------------------------------------

def test_generate_writes_the_checked_folder_or_fails_the_build(homework, tmp_path, monkeypatch):
    logged = []
    folder = generate(homework, homework.results, tmp_path, log=logged.append)
    assert folder == tmp_path / "code"
    assert (folder / "homework.py").read_bytes() == files(
        homework, code_version=code_version(),
        source=homework.results["source"]["path"])["homework.py"].encode()
    assert re.match(r"code +[\d.]+ s  13 files, checked at the assignment's state and at 100 "
                    r"random states", logged[0])
    monkeypatch.setattr(common, "routine", _transpose_J(common.routine))
    with pytest.raises(CodeCheckFailed, match="the generated code fails its checks: .*J: shape "
                       r"\(3, 2\) where \(2, 3\) was expected"):
        generate(homework, homework.results, tmp_path / "again", log=logged.append)


def test_a_failed_code_check_keeps_the_previous_report(tmp_path, monkeypatch):
    from derivations.compute import Options
    from derivations.pipeline import ReportOptions, build
    out = tmp_path / "two_link"
    build(DATA / "two_link.yaml", out, Options(random_cases=-1, motion=False),
          ReportOptions(formats=("code",)), log=lambda *_: None)
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    monkeypatch.setattr(common, "routine", _transpose_J(common.routine))
    with pytest.raises(CodeCheckFailed):
        build(DATA / "two_link.yaml", out, Options(random_cases=-1, motion=False),
              ReportOptions(formats=("code",)), log=lambda *_: None)
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".two_link.build-")]


def test_verify_compares_the_committed_code(tmp_path):
    fresh, committed = tmp_path / "fresh", tmp_path / "committed"
    for folder in (fresh, committed):
        (folder / "code" / "matlab").mkdir(parents=True)
        (folder / "code" / "homework.py").write_text("x = 1\n")
        (folder / "code" / "matlab" / "homework_M.m").write_text("M = 1;\n")
    assert batch.compare(committed, fresh, "homework") == []
    (committed / "code" / "matlab" / "homework_M.m").write_text("M = 2;\n")
    (fresh / "code" / "matlab" / "homework_g.m").write_text("g = 1;\n")
    problems = batch.compare(committed, fresh, "homework")
    assert any("homework_g.m: not published" in p for p in problems)
    assert any("homework_M.m: differs from a fresh build" in p and "+M = 1;" in p
               for p in problems)


def test_the_report_appendix_lists_and_links_the_functions(homework):
    from derivations.report import context, render
    provenance = {"assignment": "data/homework.yaml", "assignment_sha256": "0" * 64,
                  "code_version": "x", "build_date": "1970-01-01", "sympy": "", "pandoc": "",
                  "typst": ""}
    figures = {"arm": "a.svg", "qdd": "b.svg", "tau": "c.svg"}
    code = context.report_context(homework.results, provenance=provenance,
                                  figures=figures)["code"]
    assert code["python_path"] == "code/homework.py"
    assert [f["matlab"] for f in code["functions"]] == [
        f"homework_{k}" for k in ("M", "C", "g", "J", "Jdot_qd", "p")]
    assert [s["python"] for s in code["solvers"]] == [
        "solve_joint", "solve_absolute", "solve_inertia", "solve_torque"]
    for edition in ("en", "zh"):
        ctx = context.report_context(homework.results, provenance=provenance,
                                     figures=figures, edition=edition)
        text = render.render(ctx, name="homework", edition=edition)
        appendix_text = text.split("{#tbl:code}")[0]
        for f in code["functions"] + code["solvers"]:
            assert f"[`{f['matlab']}`]({f['file']})" in appendix_text
            assert (homework.folder / f["file"].removeprefix("code/")).is_file()
        assert "](code/homework.py)" in appendix_text
        assert f"$10^{{{code['tolerance_exponent']}}}$" in text


def test_build_with_the_code_format_alone_writes_results_and_code(tmp_path):
    from derivations.pipeline import build
    out = tmp_path / "two_link"
    logged = []
    from derivations.compute import Options
    from derivations.files import MARKER
    from derivations.pipeline import ReportOptions
    built = build(DATA / "two_link.yaml", out, Options(random_cases=-1, motion=False),
                  ReportOptions(formats=("code",)), log=logged.append)
    assert built == {"en": {"code": out / "code"}}
    assert sorted(p.name for p in out.iterdir()) == sorted([MARKER, "code", "results.json"])
    assert any(line.startswith("code ") for line in logged)
    module = check.load_module(out / "code" / "two_link.py")
    results = json.loads((out / "results.json").read_text())
    state = check.assignment_state(load(DATA / "two_link.yaml"))
    assert check.compare(check.evaluate_python(module, state, list(results["solutions"])),
                         check.expected(results)) == []


# --- spatial arms (a DH table or a URDF file) ---------------------------------------------------

def test_random_states_of_a_spatial_arm(spatial):
    """A 3-row p̈, revolute angles in (−π, π), a prismatic joint near the assignment's
    extension, and Jacobians (the Newton–Euler side's) no worse conditioned than the bound."""
    from derivations.checks import chain_newton_euler as ne
    a = spatial.assignment
    states = check.random_states(a)
    n = a.robot.dof
    assert states.q.shape == (check.RANDOM_STATES, n) and states.pdd.shape[1] == 3
    revolute = np.array([j.revolute for j in a.robot.joints])
    assert np.all(np.abs(states.q[:, revolute]) < np.pi)
    own = check.assignment_state(a)
    for j in np.flatnonzero(~revolute):
        assert np.all(np.abs(states.q[:, j] - own.q[0, j]) <= 0.5)
    for values, q in zip(states.params, states.q):
        chain = ne.NumericChain.of(a.robot, {p.symbol: values[name]
                                             for name, p in a.parameters.items()})
        assert np.linalg.cond(ne.geometric_jacobian(chain, q)) <= check.MAX_JACOBIAN_CONDITION
    assert len({tuple(p.values()) for p in states.params}) == check.RANDOM_STATES


def _flat(text: str) -> str:
    """Comments and docstrings as one line of words."""
    return " ".join(text.replace("#", " ").replace("%", " ").split())


def test_the_spatial_files_describe_the_arm(spatial):
    """The module and the MATLAB files say what the arm is (its table, gravity, tool point)
    and what a prismatic joint changes in the units; nothing of a planar arm's."""
    a = spatial.assignment
    stem = spatial.names.stem
    text = (spatial.folder / f"{stem}.py").read_text()
    head = _flat(text.split('"""', 1)[0])
    prismatic = a.name == "spatial_four"
    if prismatic:
        assert "A spatial serial arm of 4 joints (revolute, revolute, prismatic, revolute)" in head
        assert "modified Denavit-Hartenberg table (Craig" in head
        assert "Joint 3 (prismatic): a = 1/2, alpha = -pi/2, d = q3, theta = pi/2;" in head
        assert "(kg m^2; kg m in the row or column of q3, kg in both)" in _flat(text)
        assert "q, the joint variables (rad; m for q3; 4 entries)" in _flat(text)
        assert "Joint torques tau per cost (N m; N for q3)" in text
    else:
        assert "standard Denavit-Hartenberg table (Spong, Siciliano" in head
        assert "Joint 1 (revolute): a = 0, alpha = pi/2, d = l1, theta = q1; link 1: mass m1" \
            in head
        assert "q, the joint angles (rad, 3 entries)" in text
    assert "gravity (0, 0, -g) in the base frame" in head
    assert "tool point acceleration pdd (m/s², 3)" in _flat(text)
    assert "The Jacobian J(q) of the tool point position: 3×" in text
    for line in text.splitlines():
        assert len(line) <= python.WIDTH, line
    for path in [spatial.folder / f"{stem}.py", *(spatial.folder / "matlab").glob("*.m")]:
        body = path.read_text(encoding="utf-8")
        assert "planar" not in body.lower() and " tip" not in body, path
    params = (spatial.folder / "matlab" / f"{stem}_params.m").read_text(encoding="ascii")
    assert "%   A spatial serial arm of" in params and "A spatial serial arm" in _flat(params)
    for name in a.parameters:
        assert f"values.{name} = " in params
    solver = (spatial.folder / "matlab" / f"{stem}_joint.m").read_text(encoding="ascii")
    assert "K = [H, -J'; J, zeros(3)];" in solver and "pdd (m/s^2, 3 entries)" in _flat(solver)


def test_a_spatial_solver_takes_a_3_row_task(spatial):
    m = spatial.module
    a = spatial.assignment
    n = a.robot.dof
    values = {name: 1.0 for name, p in a.parameters.items() if p.value is None}
    q, qd = np.linspace(0.2, 0.8, n), np.linspace(-0.5, 0.5, n)
    qdd, tau, lam = m.solve_joint(q, qd, [0.1, 0.2, 0.3], values)
    assert qdd.shape == tau.shape == (n,) and lam.shape == (3,)
    np.testing.assert_allclose(m.J(q, values) @ qdd + m.Jdot_qd(q, qd, values), [0.1, 0.2, 0.3],
                               atol=1e-12)
    with pytest.raises(ValueError, match="pdd must have 3 entries"):
        m.solve_joint(q, qd, [0.1, 0.2], values)


def test_the_spatial_module_docstring_example_runs(spatial):
    if spatial.module.PARAMS and None in spatial.module.PARAMS.values():
        assert ">>>" not in spatial.module.__doc__  # every call must give a parameter
        return
    runner = doctest.DocTestRunner()
    (test,) = [t for t in doctest.DocTestFinder().find(spatial.module)
               if t.name == spatial.module.__name__]
    assert test.examples
    runner.run(test)
    assert runner.failures == 0


def _negate_M23(routine):
    def broken(name, matrix, *args):
        if name == "M":
            matrix = matrix.copy()
            matrix[1, 2], matrix[2, 1] = -matrix[1, 2], -matrix[2, 1]
        return routine(name, matrix, *args)
    return broken


def _swap_rows(which):
    def breaker(routine):
        def broken(name, matrix, *args):
            if name == which:
                matrix = matrix.copy()
                matrix.row_swap(0, 1)
            return routine(name, matrix, *args)
        return broken
    return breaker


def _negate(which):
    def breaker(routine):
        def broken(name, matrix, *args):
            return routine(name, -matrix if name == which else matrix, *args)
        return broken
    return breaker


SPATIAL_MUTATIONS = {
    "M23 and M32 of the wrong sign (M stays symmetric)": _negate_M23,
    "g of the wrong sign": _negate("g"),
    "J's x and y rows swapped": _swap_rows("J"),
    "J̇q̇'s x and y swapped": _swap_rows("Jdot_qd"),
    "p of the wrong sign": _negate("p"),
    "C symmetrised": _symmetric_C,
}


@pytest.mark.parametrize("mutation", sorted(SPATIAL_MUTATIONS))
def test_checks_catch_a_broken_spatial_generator(mutation, spatial, monkeypatch, tmp_path):
    monkeypatch.setattr(common, "routine", SPATIAL_MUTATIONS[mutation](common.routine))
    write(spatial, tmp_path, code_version="test")
    problems = check.check_python(tmp_path / spatial.names.python_file, spatial.assignment,
                                  spatial.model, spatial.results, cases=10)
    assert problems, mutation


@pytest.mark.parametrize("old, new", [
    ("K = np.block([[H, -Jq.T]", "K = np.block([[H, Jq.T]"),       # λ of the wrong sign
    ("_vector(pdd, 3, \"pdd\")", "[*_vector(pdd, 3, \"pdd\")[:2], 0.0]"),  # p̈ without z
])
def test_checks_catch_a_broken_spatial_solver(old, new, spatial, tmp_path):
    file = spatial.names.python_file
    text = (spatial.folder / file).read_text()
    assert old in text
    (tmp_path / file).write_text(text.replace(old, new))
    problems = check.check_python(tmp_path / file, spatial.assignment, spatial.model,
                                  spatial.results, cases=10)
    assert problems


@needs_octave
@pytest.mark.parametrize("function, old, new", [
    ("M", ", M22, M23", ", M22, -M23"),
    ("joint", "lambda = z(", "lambda = -z("),
    ("Jdot_qd", "Jdot_qd = [Jdot_qd1; Jdot_qd2; Jdot_qd3];",
     "Jdot_qd = [Jdot_qd1; Jdot_qd2; 0];"),
])
def test_octave_checks_catch_broken_spatial_matlab(function, old, new, spatial, tmp_path):
    import shutil
    folder = tmp_path / "matlab"
    shutil.copytree(spatial.folder / "matlab", folder)
    path = folder / f"{spatial.names.stem}_{function}.m"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    states = check.random_states(spatial.assignment, 5)
    want = check.reference(spatial.assignment, states, spatial.model)
    got = check.evaluate_octave(folder, spatial.names.stem, spatial.solvers, states)
    assert agree(got, want, spatial.assignment, states) != []


def test_build_with_the_code_format_takes_a_spatial_arm(tmp_path):
    """`build --formats code` reads a DH table and writes its results and its checked code."""
    from derivations.compute import Options
    from derivations.pipeline import ReportOptions, build
    out = tmp_path / "four"
    logged = []
    built = build(SPATIAL_FILES["spatial_four"], out, Options(random_cases=-1, motion=False),
                  ReportOptions(formats=("code",)), log=logged.append)
    assert built == {"en": {"code": out / "code"}}
    assert any(re.match(r"code +[\d.]+ s  12 files, checked at the assignment's state and at "
                        r"100 random states", line) for line in logged)
    module = check.load_module(out / "code" / "spatial_four.py")
    results = json.loads((out / "results.json").read_text())
    state = check.assignment_state(load(SPATIAL_FILES["spatial_four"]))
    assert check.compare(check.evaluate_python(module, state, list(results["solutions"])),
                         check.expected(results)) == []
