"""From an assignment to its derivation: model, exact state, solutions."""
from __future__ import annotations

from . import cache
from .assignment import Assignment
from .model import at_state
from .results import Derivation
from .solutions import solve_all


def derivation(assignment: Assignment) -> Derivation:
    model = cache.model(assignment.robot)  # derive(robot), once per arm and code version
    state = at_state(model, assignment.q, assignment.qd)
    return Derivation(assignment=assignment, model=model, state=state,
                      solutions=solve_all(assignment, state))
