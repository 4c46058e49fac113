"""From an assignment to its derivation: the model, its exact state, the solutions."""
from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp

from .. import budget, store
from ..spec.assignment import Assignment, Robot
from ..spec.chain import Chain
from . import chain, codec
from . import model as _model
from .model import Model, State, at_state
from .solutions import Solution, solve_all
from .steps import Steps, steps_all


@dataclass(frozen=True)
class Derivation:
    """Everything derived for one assignment: the input, the model, the state, the solutions."""
    assignment: Assignment
    model: Model
    state: State
    solutions: dict[str, Solution]  # the costs solved, in the assignment's order
    unsolved: dict[str, Solution] = field(default_factory=dict)  # too large, no values

    @cached_property
    def steps(self) -> dict[str, Steps | None]:
        """Each cost's steps (symbolic.steps), computed when first asked for: the judge and
        the benchmarks of the solutions do without them."""
        return steps_all(self.assignment, self.state, self.solutions)

    @property
    def values(self) -> dict[sp.Symbol, sp.Expr]:
        return self.assignment.values


def model(robot: Robot | Chain) -> Model:
    """derive(robot), or the model stored for the same exact inputs and deriving code, if it
    is the arm's (codec.check_model: a damaged or forged entry is derived again). A DH table
    is derived each time (symbolic.chain)."""
    if isinstance(robot, Chain):
        return chain.derive(robot)
    return store.cached("models", codec.robot_material(robot),
                        code=("derivations.symbolic.model", "derivations.symbolic.codec"),
                        compute=lambda: _model.derive(robot), dump=codec.dump_model,
                        load=lambda text: codec.check_model(codec.load_model(text), robot))


def derivation(assignment: Assignment, *, seconds: float | None = None,
               log: Callable[[str], None] | None = None) -> Derivation:
    """The derivation of `assignment`, its exact work bounded by `seconds` (budget.limit): the
    model and its state must be derived within it (else InputError: there is nothing to fall
    back to), the solutions share what is left (each falls back as solutions.strategy says)."""
    began, spent = time.perf_counter(), budget.clock()
    a = assignment
    try:
        with budget.limit(seconds):
            model_ = model(a.robot)
            if log is not None:
                parts = "joints" if isinstance(a.robot, Chain) else "links"
                log(f"  model   {time.perf_counter() - began:6.2f} s  M, C, g, J of "
                    f"{a.robot.dof} {parts}")
            state = at_state(model_, a.q, a.qd)
    except budget.OutOfTime:
        raise a.fail("robot.links", f"deriving the model of {a.robot.dof} links with "
                     f"{len(a.parameters)} parameters took longer than the budget of "
                     f"{seconds:g} s", accepted="a larger --budget (SECONDS), fewer links, or "
                     "parameters written as numbers") from None
    left = None if seconds is None else seconds - (budget.clock() - spent)
    solutions = solve_all(a, state, seconds=left, log=log)
    return Derivation(assignment=a, model=model_, state=state,
                      solutions={k: s for k, s in solutions.items() if s.solved},
                      unsolved={k: s for k, s in solutions.items() if not s.solved})
