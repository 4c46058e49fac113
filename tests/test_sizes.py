"""Any assignment an instructor writes builds: exact where tractable, numbers where not, bounded.

The number fields (fields), the strategy per cost and the budget (solutions, budget), the
bounds on links and sizes, and a motion that starts from the assignment's own state.
"""
import math
import re
import signal
import sys

import numpy as np
import pytest
import sympy as sp

from derivations import budget
from derivations.errors import InputError
from derivations.notation import latex, srepr
from derivations.spec.assignment import MAX_LINKS, load
from derivations.spec.trajectory import TimeLaw
from derivations.symbolic import fields, solutions
from derivations.symbolic.derivation import Derivation, derivation, model
from derivations.symbolic.model import at_state
from derivations.symbolic.solutions import (AT_VALUES, CLOSED_FORM, DECIMALS, TOO_LARGE,
                                            task_rhs, too_large)
from tests.conftest import ROOT

TEXTBOOK = """\
name: textbook
parameters:
  l1: {unit: m}
  l2: {unit: m}
  l3: {unit: m}
  m1: {unit: kg}
  m2: {unit: kg}
  m3: {unit: kg}
  g: {unit: m/s^2}
robot:
  gravity: [0, -g]
  links:
    - {length: l1, mass: m1}
    - {length: l2, mass: m2}
    - {length: l3, mass: m3}
state:
  q: [pi/4, pi/2, -pi/2]
  qd: [1/2, -1, 1/4]
task:
  pdd: [-1, 0]
costs: [joint, absolute, inertia, torque]
"""


def _kkt(d, s, point):
    """(J q̈ − b, the stationarity residual) of a solution at a numeric point, in floats."""
    st = d.state
    J = np.array(st.J.xreplace(point).evalf(), dtype=float)
    b = np.array(task_rhs(st, d.assignment.pdd).xreplace(point).evalf(), dtype=float)[:, 0]
    M = np.array(st.M.xreplace(point).evalf(), dtype=float)
    h = np.array(st.h.xreplace(point).evalf(), dtype=float)[:, 0]
    x = lambda m: np.array(sp.Matrix(m).xreplace(point).evalf(), dtype=float)[:, 0]  # noqa
    qdd, lam = x(s.qdd), x(s.lam)
    W = np.array(s.W.xreplace(point).evalf(), dtype=float)
    grad = W @ qdd if s.cost.kind == "acceleration" else M.T @ W @ (M @ qdd + h)
    return J @ qdd - b, grad - J.T @ lam, x(s.tau) - (M @ qdd + h)


# --------------------------------------------------------------------------- number fields

def test_nested_radicals_of_a_pose_at_pi_over_5_make_one_field():
    """sin(2π/5) = √(5/8 + √5/8) lies in Q(√2, √5, √(5 − √5)): found, not adjoined again."""
    pose = [sp.cos(sp.pi / 5), sp.sin(sp.pi / 5), sp.sin(2 * sp.pi / 5), sp.cos(13 * sp.pi / 15)]
    K = fields.field_of(pose)
    assert K.degree == 16 and len(K.radicals) == 4
    for e in pose:
        assert abs(K.value(K.element(e)) - sp.N(e, 50)) < 1e-45
    x = K.element(pose[1] + sp.sqrt(3))
    assert K.mul(x, K.inverse(x)) == K.ring.one


def test_rationalised_denominators_are_free_of_radicals():
    l = sp.Symbol("l", positive=True)
    K = fields.field_of([sp.sqrt(2), sp.sqrt(5 - sp.sqrt(5))], [l])
    d = K.element(l * sp.sqrt(2) + sp.sqrt(5 - sp.sqrt(5)) + 1)
    cofactor, rational = K.rationalise(d)
    assert K.mul(d, cofactor) == rational
    assert all(not any(m[:K.generators]) for m in rational.itermonoms())


def test_a_square_root_already_in_the_field_is_recognised():
    K = fields.field_of([sp.sqrt(2), sp.sqrt(3)])
    root = fields.square_root(K, K.element(5 + 2 * sp.sqrt(6)))  # (√2 + √3)²
    assert K.to_sympy(root) == sp.sqrt(2) + sp.sqrt(3)
    assert fields.square_root(K, K.element(sp.Integer(5))) is None


# --------------------------------------------------------------------------- the strategy

def test_the_textbook_arm_with_every_parameter_symbolic_is_exact(write_yaml):
    """l1..l3, m1..m3, g without values, q̇ ≠ 0: the joint, absolute and inertia costs in
    closed form over a common denominator free of radicals; the torque cost, too large to
    state, is reported so and kept out of the solutions."""
    d = derivation(load(write_yaml(TEXTBOOK)))
    assert set(d.solutions) == {"joint", "absolute", "inertia"}
    assert set(d.unsolved) == {"torque"} and d.unsolved["torque"].method == TOO_LARGE
    rng = np.random.default_rng(1)
    for s in d.solutions.values():
        assert s.method == CLOSED_FORM and not s.at_values
        for e in (*s.qdd, *s.tau, *s.lam, s.value):
            assert not e.has(sp.Float)
            assert not solutions._radicals(sp.fraction(e)[1]), (s.cost.id, e)
        for _ in range(3):
            point = {p.symbol: sp.Rational(int(rng.integers(5, 20)), 10)
                     for p in d.assignment.parameters.values()}
            for residual in _kkt(d, s, point):
                assert np.max(np.abs(residual)) < 1e-9, s.cost.id


def test_a_pose_at_pi_over_5_is_solved_exactly(write_yaml):
    """Nested radicals (cos π/5, sin π/5) no longer fall back to sympy's EX domain."""
    d = derivation(load(write_yaml(TEXTBOOK.replace("q: [pi/4, pi/2, -pi/2]",
                                                    "q: [pi/5, 2*pi/3, -pi/4]").replace(
        "costs: [joint, absolute, inertia, torque]", "costs: [joint, absolute]"))))
    for s in d.solutions.values():
        assert s.method == CLOSED_FORM
        point = {p.symbol: sp.Rational(3, 2) for p in d.assignment.parameters.values()}
        for residual in _kkt(d, s, point):
            assert np.max(np.abs(residual)) < 1e-9


def test_many_parameters_with_values_are_solved_at_the_values():
    """A four-link arm with a length and a mass per link: the closed forms are past the size
    bounds (known from the denominator before any numerator is formed); the exact numbers at
    the values stand in, and the report shows them as decimals where they hold long integers."""
    d = derivation(load(ROOT / "data" / "four_link_params.yaml"))
    for s in d.solutions.values():
        assert s.method == AT_VALUES and s.at_values and not s.qdd.free_symbols
        for residual in _kkt(d, s, d.values):
            assert np.max(np.abs(residual)) < 1e-9


def test_the_strategy_falls_back_in_order(write_yaml):
    a = load(write_yaml(TEXTBOOK.replace("l1: {unit: m}", "l1: {value: 1, unit: m}")))
    d = derivation(a)
    cost = next(c for c in a.costs if c.id == "torque")
    b = task_rhs(d.state, a.pdd)
    plan = [m for m, _ in solutions.strategy(cost, d.state, b, a.values)]
    assert plan == [CLOSED_FORM, AT_VALUES]  # l2.. have no values: no decimals to end with
    every = {p.symbol: 1 for p in a.parameters.values()}
    assert [m for m, _ in solutions.strategy(cost, d.state, b, every)] == [AT_VALUES, DECIMALS]


def test_decimals_need_values_for_the_torques_too(write_yaml):
    """A transcendental pose (q = 0.8) with the lengths given and the masses not: the joint
    cost's q̈ needs only the lengths, but τ = M q̈ + h needs the masses, so decimals, which are
    numbers throughout, are not on the plan; the closed form at the lengths' values is."""
    text = (TEXTBOOK.replace("q: [pi/4, pi/2, -pi/2]", "q: [4/5, 1/2, -3/10]")
            .replace("costs: [joint, absolute, inertia, torque]", "costs: [joint]"))
    for k, v in (("l1", "1"), ("l2", "1/2"), ("l3", "1/4")):
        text = text.replace(f"{k}: {{unit: m}}", f"{k}: {{value: {v}, unit: m}}")
    a = load(write_yaml(text))
    d = derivation(a)
    (cost,) = a.costs
    b = task_rhs(d.state, a.pdd)
    assert [m for m, _ in solutions.strategy(cost, d.state, b, a.values)] == [AT_VALUES]
    s = d.solutions["joint"]
    assert s.method == AT_VALUES and not s.qdd.free_symbols
    masses = {a.parameters[k].symbol for k in ("m1", "m2", "m3", "g")}
    assert s.tau.free_symbols <= masses and s.tau.free_symbols
    point = {**a.values, **{m: sp.Rational(3, 2) for m in masses}}
    for residual in _kkt(d, s, point):
        assert np.max(np.abs(residual)) < 1e-9


HANG_PRONE = """\
name: hang_prone
parameters:
  l: {value: 0.5}
  m: {value: 1}
  g: {value: 9.81}
robot:
  gravity: [0, -g]
  links:
    - {length: l*sqrt(2), mass: m}
    - {length: l*sqrt(3), mass: m*sqrt(5)}
    - {length: l*sqrt(7), mass: m*sqrt(11)}
state:
  q: [pi/5, pi/7, 3/4]
  qd: [1/2, -1/3, 1/5]
task:
  pdd: [sqrt(13), sqrt(17)]
costs: [joint, inertia, torque]
"""


def test_a_hang_prone_input_ends_within_its_budget(write_yaml):
    """Six distinct radicals, a nested one, transcendental sines and parameters: whatever the
    strategy tries, the budget ends it, and every cost has an answer at the values (exact if
    the machine was quick enough, in decimals otherwise: both are right)."""
    a = load(write_yaml(HANG_PRONE))
    m = model(a.robot)  # the model and its state: no time limit on them
    state = at_state(m, a.q, a.qd)
    # a hang would never return: no clock is read here
    d = Derivation(a, m, state, solutions.solve_all(a, state, seconds=8))
    assert set(d.solutions) == {"joint", "inertia", "torque"}
    for s in d.solutions.values():
        assert s.method in (AT_VALUES, DECIMALS)
        for residual in _kkt(d, s, d.values):
            assert np.max(np.abs(residual)) < 1e-8


def _never_ending_when(clock, real, stuck):
    """solutions._solve_many, but never ending for the costs `stuck(costs)` picks while a time
    limit is on (an exact attempt; the decimals are solved outside any)."""
    def solve(costs, *args):
        if budget.remaining() != math.inf and stuck(costs):
            clock.spend_forever()
        return real(costs, *args)
    return solve


def test_exact_attempts_out_of_time_fall_back(fake_clock, monkeypatch):
    """Every exact attempt of the homework never ending: each cost ends in decimals at the
    values, saying which attempt ran out of time."""
    d = derivation(load(ROOT / "data" / "homework.yaml"))
    a = d.assignment
    monkeypatch.setattr(solutions, "_solve_many", _never_ending_when(
        fake_clock, solutions._solve_many, lambda costs: True))
    out = solutions.solve_many(a.costs, d.state, task_rhs(d.state, a.pdd), a.values,
                               seconds=0.004)
    for s in out:
        assert s.method == DECIMALS and "took more than" in s.reason, (s.method, s.reason)
        for residual in _kkt(d, s, d.values):
            assert np.max(np.abs(residual)) < 1e-9


# An alarm that lands in a garbage-collector callback (hypothesis installs one) is reported
# there as unraisable; the repeated alarm (budget.REPEAT) then stops the attempt.
@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_without_values_an_attempt_out_of_time_is_too_large(write_yaml, fake_clock,
                                                              monkeypatch):
    """Radicals in the pose, the lengths and p̈, seven symbols without values, a budget of 2 s,
    the torque cost's closed form never ending (on the test's clock, which the real work does
    not advance): the other costs are solved exactly, that one is reported too large, and the
    build goes on."""
    text = TEXTBOOK.replace("q: [pi/4, pi/2, -pi/2]", "q: [pi/4, pi/6, -pi/3]").replace(
        "pdd: [-1, 0]", "pdd: [sqrt(5), sqrt(7)]").replace("{length: l3, mass: m3}",
                                                          "{length: l3*sqrt(11), mass: m3}")
    a = load(write_yaml(text))
    monkeypatch.setattr(solutions, "_solve_many", _never_ending_when(
        fake_clock, solutions._solve_many, lambda costs: costs[0].id == "torque"))
    d = derivation(a, seconds=2)
    assert set(d.solutions) == {"joint", "absolute", "inertia"} and set(d.unsolved) == {"torque"}
    assert all(s.method == CLOSED_FORM for s in d.solutions.values())
    assert all(s.method == TOO_LARGE and s.reason for s in d.unsolved.values())
    # the attempts that ran out were given shares of the 2 s, not more
    shares = [float(x) for s in d.unsolved.values()
              for x in re.findall(r"took more than ([0-9.]+) s", s.reason)]
    assert shares and sum(shares) <= 2


def test_a_budget_interrupts_sympy_wherever_it_is():
    x, y, z = sp.symbols("x y z")
    with pytest.raises(budget.OutOfTime):  # the factorisation runs far past the limit
        with budget.limit(0.5):
            sp.factor(sp.expand((x + y + z + 1) ** 40 * (x - y + 2 * z) ** 30))
    with budget.limit(5):  # nothing left behind: a later limit works as before
        assert budget.remaining() <= 5


def test_an_attempt_ends_in_its_default_and_passes_an_enclosing_limit_on():
    def forever():
        while True:
            pass
    assert budget.attempt(0.2, forever, default="fallback") == "fallback"
    assert budget.attempt(0.2, forever) is budget.OUT
    assert budget.attempt(5, lambda a, b=0: a + b, 1, b=2) == 3
    with pytest.raises(budget.OutOfTime):  # the outer limit's, not the attempt's to swallow
        with budget.limit(0.2):
            budget.attempt(60, forever, default="fallback")


def test_an_alarm_during_a_limits_own_exit_leaves_no_deadline_behind(fake_clock, monkeypatch):
    """The timer repeats once a deadline has passed, so its alarm can arrive while a limit is
    being closed; raised there, it would keep the closed limit's deadline, and the enclosing
    attempt would take it for its caller's and pass it on. Here an alarm arrives at the moment
    the deadline is removed."""
    class Deadlines(list):
        def pop(self, *args):
            budget._alarm(signal.SIGPROF, sys._getframe(1))  # delivered in the limit's exit
            return super().pop(*args)

    monkeypatch.setattr(budget, "_deadlines", Deadlines())

    def late():
        fake_clock.now += 10  # the work ends after its limit ran out
        return "done"
    with budget.limit(1e6):  # (the fake clock runs fast in spend_forever)
        assert budget.attempt(1.0, late) == "done"
        assert len(budget._deadlines) == 1  # the attempt's own deadline is gone
        assert budget.attempt(1.0, fake_clock.spend_forever, default="fallback") == "fallback"
    assert budget._deadlines == []


@pytest.mark.parametrize("read", ["stored", "written"])
def test_a_limit_running_out_in_an_expression_waits_for_the_parser(read, fake_clock,
                                                                     monkeypatch):
    """An exception raised from the timer's handler inside ast.parse comes out of CPython 3.11
    as a SystemError; the readers of a stored expression (codec.loads) and of one an author
    wrote (parse_expression) hold the running-out back until the parser has returned."""
    import ast
    import time
    from derivations.spec.expressions import parse_expression
    from derivations.symbolic import codec
    module, reads = {"stored": (codec, lambda: codec.loads("Symbol('x')")),
                     "written": (sys.modules[parse_expression.__module__],
                                 lambda: parse_expression("x", {"x": sp.Symbol("x")}))}[read]
    parsed, parse = [], ast.parse

    def slow_parse(*args, **kwargs):
        fake_clock.now += 10  # the limit runs out while the parser runs...
        started = time.process_time()
        while time.process_time() - started < 20 * budget.REPEAT:
            pass  # ...and the timer fires, several times
        parsed.append(True)
        return parse(*args, **kwargs)

    monkeypatch.setattr(module.ast, "parse", slow_parse)
    with pytest.raises(budget.OutOfTime):
        with budget.limit(1.0):
            reads()
    assert parsed == [True]
    monkeypatch.undo()
    with budget.limit(5.0):  # and nothing is left held back
        assert reads() == sp.Symbol("x")


def test_a_model_past_the_budget_is_bad_input(write_yaml):
    a = load(write_yaml(TEXTBOOK))
    with pytest.raises(InputError, match="budget"):
        derivation(a, seconds=1e-6)


def test_more_links_than_supported_are_refused(write_yaml):
    links = "".join("    - {length: 1, mass: 1}\n" for _ in range(MAX_LINKS + 1))
    text = TEXTBOOK.split("robot:")[0] + "robot:\n  gravity: [0, -g]\n  links:\n" + links + (
        f"state:\n  q: [{', '.join(['pi/6'] * (MAX_LINKS + 1))}]\ntask:\n  pdd: [1, 0]\n")
    with pytest.raises(InputError, match=f"2 to {MAX_LINKS} links"):
        load(write_yaml(text))


# --------------------------------------------------------------------------- sizes, printing

def test_an_integer_of_more_than_12_digits_is_not_shown_exactly():
    big = sp.Rational(10 ** 13 + 7, 3) * sp.sqrt(2)
    assert too_large(big, latex(big))
    assert not too_large(sp.Rational(10 ** 11 + 7, 3) * sp.sqrt(2),
                         latex(sp.Rational(10 ** 11 + 7, 3) * sp.sqrt(2)))


def test_the_memoised_printers_print_what_sympy_prints():
    from derivations.notation import SETTINGS, _printer, symbol_names
    from derivations.symbolic.model import joint_symbols
    q, qd = joint_symbols(3)
    l = sp.Symbol("l", positive=True)
    exprs = [sp.cos(q[0] + q[1]) * qd[0] ** 2 * l / 3 + 1, sp.Integer(1), sp.Rational(1, 2) * l,
             sp.Matrix([[sp.sqrt(2) * l, 1], [qd[2], 0]])]
    for e in exprs * 2:  # the second time from the memo
        assert latex(e) == _printer()(dict(SETTINGS, symbol_names=symbol_names(e))).doprint(e)
        if not isinstance(e, sp.MatrixBase):
            assert srepr(e) == sp.srepr(e)


# --------------------------------------------------------------------------- the motion

def test_a_time_law_starts_at_the_rate_given():
    for kind, ramp in (("quintic", 0.0), ("cycloidal", 0.0), ("constant_speed", 0.5)):
        law = TimeLaw(kind, 2.0, ramp, rate=0.3)
        s, sd, sdd = (np.asarray(x) for x in law(np.array([0.0, 2.0])))
        assert np.allclose(s, [0, 1]) and np.allclose(sd, [0.3, 0]) and np.allclose(sdd, 0)


def test_a_motion_with_joint_velocities_tracks_its_path_from_the_start():
    """four_link_params: q̇ ≠ 0 and a line along the tip's initial velocity; the tip is on the
    path from t = 0 and no cost 'blows up'."""
    from derivations.simulation.trajectory import report_data
    a = load(ROOT / "data" / "four_link_params.yaml")
    d = derivation(a)
    motion, _ = report_data(a, d.model)
    assert not motion["motion"]["at_rest"] and motion["motion"]["initial_tip_speed"] > 0.1
    for cid, s in motion["summary"].items():
        assert s["completed"] and s["verdict"] != "blow-up", cid
        assert s["max_position_error"] < 1e-6, cid


def test_a_path_that_does_not_continue_the_tip_velocity_is_refused(write_yaml):
    text = (ROOT / "data" / "four_link_params.yaml").read_text().replace(
        "path: {kind: line, length: 0.2}", "path: {kind: line, by: [-0.2, 0]}")
    with pytest.raises(InputError, match=r"J\(q\)q̇ = .*length: l"):
        load(write_yaml(text))


def test_the_starter_file_with_its_trajectory_uncommented_loads(tmp_path):
    from derivations.scaffold import files
    text = next(iter(files("starter", tmp_path).values()))
    text = text.replace("# trajectory:\n#   path:", "trajectory:\n  path:").replace(
        "#   duration: 2", "  duration: 2")
    path = tmp_path / "starter.yaml"
    path.write_text(text)
    a = load(path)
    assert a.trajectory is not None and a.trajectory.law.rate > 0
    assert math.isclose(a.trajectory.reference(0.0)[1][0] / a.trajectory.reference(0.0)[1][1], -2)


def test_the_schema_knows_every_method():
    from derivations.results.schema import METHODS
    assert METHODS == solutions.METHODS
