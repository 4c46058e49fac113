"""The steps of each cost's solution (symbolic.steps): exact, composing to the solution, and
bounded (none where no field holds the state's numbers, or past the time limit)."""
import pytest
import sympy as sp

from derivations.symbolic import steps as steps_module
from derivations.symbolic.solutions import task_rhs
from tests.conftest import HOMEWORK, ROOT, TWO_LINK


@pytest.mark.parametrize("cost", ["joint", "absolute", "inertia", "torque"])
@pytest.mark.parametrize("path", [HOMEWORK, TWO_LINK], ids=["homework", "two_link"])
def test_the_steps_compose_to_the_solution(derived, cost, path):
    """Numbers (the homework at its values) and closed forms in l1, l2, m1, m2 (two_link)."""
    d = derived(path)
    s, st, state = d.solutions[cost], d.steps[cost], d.state
    assert st is not None
    zero = lambda m: m.applyfunc(lambda e: sp.simplify(e)) == sp.zeros(*m.shape)  # noqa: E731
    n = state.M.rows
    assert zero(st.Q_inv * st.Q - sp.eye(n))
    assert zero(st.JQJ - state.J * st.Q_inv * state.J.T)
    assert zero(st.JQJ_inv * st.JQJ - sp.eye(state.J.rows))
    assert zero(st.rhs - (task_rhs(state, d.assignment.pdd) + state.J * st.Q_inv * st.f))
    assert zero(s.lam - st.JQJ_inv * st.rhs)
    assert zero(s.qdd - st.Q_inv * (state.J.T * s.lam - st.f))
    rows = sp.Matrix([sum(st.tau_terms.row(i)) for i in range(n)])
    assert zero(s.tau - (rows + state.h))
    assert zero(state.J * st.qdd_load)  # the load's part moves no end effector
    if cost == "torque":
        assert zero(st.Q - state.M.T * s.W * state.M)
        # the load moves the joints of a redundant arm; a square J leaves q̈ no choice
        assert zero(st.qdd_load) == (state.J.rows == n)
    else:
        assert zero(st.qdd_load) and st.f == sp.zeros(n, 1)


def test_no_steps_where_no_field_holds_the_state(derived, write_yaml):
    """At π/5 the state's numbers are nested roots that no field built here holds: as generic
    expressions the steps grew past 23 GB; now the costs are shown without them."""
    text = (ROOT / "data" / "two_link.yaml").read_text().replace(
        "q: [pi/6, pi/3]", "q: [pi/5, 2*pi/3]")
    d = derived(write_yaml(text))
    assert d.solutions and all(st is None for st in d.steps.values())


def test_the_steps_have_a_time_limit(derived, monkeypatch, fake_clock):
    """Steps that would not end are left out at STEPS_SECONDS, the other costs' kept (on the
    test's clock, which the real steps do not advance: only the stand-in runs out of time)."""
    d = derived(HOMEWORK)
    computed = steps_module.steps

    def slow(solution, state, b):
        if solution.cost.id == "inertia":
            fake_clock.spend_forever()
        return computed(solution, state, b)

    monkeypatch.setattr(steps_module, "STEPS_SECONDS", 0.5)
    monkeypatch.setattr(steps_module, "steps", slow)
    out = steps_module.steps_all(d.assignment, d.state, d.solutions)
    assert out["inertia"] is None
    assert all(out[c] is not None for c in ("joint", "absolute", "torque"))


def test_no_steps_over_a_field_of_many_roots(derived, write_yaml, monkeypatch):
    """Seven distinct roots in lengths, masses, gravity, q̇ and p̈ (a field of degree 128): the
    costs are solved, their steps left out (they took the whole time limit per cost)."""
    d = derived(write_yaml("""
        name: radicals
        title: Radicals in lengths, gravity and the task
        parameters:
          g: {value: sqrt(97), unit: m/s^2, description: gravity}
        robot:
          gravity: [0, -g]
          links:
            - {length: sqrt(2), mass: sqrt(3)}
            - {length: sqrt(5), mass: sqrt(7)}
            - {length: sqrt(11), mass: sqrt(13)}
        state:
          q: [pi/4, pi/3, -pi/6]
          qd: [0, 1/2, 0]
        task:
          pdd: [sqrt(2), -sqrt(3)]
        costs: [joint, absolute, inertia, torque]
        """))
    def field(*matrices):
        raise AssertionError("the field of seven roots is built")
    monkeypatch.setattr(steps_module, "_domain_matrix", field)
    out = steps_module.steps_all(d.assignment, d.state, d.solutions)
    assert len(d.solutions) == 4 and all(st is None for st in out.values())
    b = task_rhs(d.state, d.assignment.pdd)
    assert steps_module.fields.field_of([*d.state.M, *d.state.J, *b]).degree > \
        steps_module.MAX_DEGREE
