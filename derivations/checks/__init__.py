"""Numeric verification of every derived quantity: finite differences, Newton–Euler, energy, optimality.

`run_checks` compares the symbolic model and solutions, evaluated at numbers, with independent
numeric computations, for the assignment's arm and for random arms; `require_passed` turns any
failure into a `CheckFailed` for the build to stop on.
"""
from .suite import CheckFailed, failures, require_passed, run_checks

__all__ = ["CheckFailed", "failures", "require_passed", "run_checks"]
