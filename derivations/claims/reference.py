"""What a derivation answers, computed once for every claims file judged against it (a class's
submissions share one): each quantity's value, its LaTeX and its numeric form, and the values a
common slip gives (a term left out), which the diagnoses name."""
from __future__ import annotations

from dataclasses import replace
from typing import Callable, NamedTuple

import numpy as np
import sympy as sp

from ..notation import latex as to_latex
from ..spec.claims import QUANTITIES, quantity_shape
from ..numerics.kkt import numeric_cost
from ..numerics.kkt import solve as kkt
from ..symbolic.solutions import solve_many
from .numeric import at_points, evaluator
from .wording import Message

__all__ = ["Reference", "Slip"]


class Slip(NamedTuple):
    """A common slip: its answer note, what it is in words, and the value it gives."""
    note: str
    message: Message
    value: sp.Matrix


def _same(a: sp.Matrix, b: sp.Matrix) -> bool:
    """Whether two values are equal, judged in floating point at random points of their
    symbols (a slip that gives the computed value itself is no slip; deciding it exactly for
    the radicals of a four-link arm's state takes seconds)."""
    if a.shape != b.shape:
        return False
    symbols = sorted(a.free_symbols | b.free_symbols, key=str)
    rng = np.random.default_rng(0)
    points = [list(rng.uniform(0.5, 2.0, len(symbols))) for _ in range(3)]
    x, y = at_points(a, symbols, points), at_points(b, symbols, points)
    scale = max(1.0, float(np.abs(y).max(initial=0)))
    return bool(np.all(np.isfinite(x)) and np.all(np.abs(x - y) <= 1e-10 * scale))


class Reference:
    """The computed side of every comparison, for one derivation, built as it is asked for."""

    def __init__(self, derivation, base=None):
        self.derivation = derivation
        # the assignment a variant is drawn from (its derivation, or its Reference), if any
        self.base = base if base is None or isinstance(base, Reference) else Reference(base)
        self.params = sorted(derivation.assignment.symbols.values(), key=str)
        n = derivation.model.dof
        self.qdd = tuple(sp.Symbol(f"qdd{i}", real=True) for i in range(1, n + 1))
        self._values: dict = {}
        self._shown: dict = {}
        self._evaluators: dict = {}
        self._slips: dict = {}
        self.exact: dict = {}   # (quantity, cost, k, srepr of a claimed value) -> equal exactly
        self._numeric = None    # the state's M, h, J, b in the parameters, in numpy
        self._numbers: dict = {}         # (quantity, cost) -> floats at the parameter values
        self._numeric_slips: dict = {}
        self._weights: dict = {}

    def value(self, quantity: str, cost: str | None) -> tuple[sp.Matrix, frozenset]:
        """The computed value of a quantity (of `cost`, for those that need one) and the symbols
        it may depend on; KeyError for a cost the assignment lacks."""
        key = (quantity, cost)
        if key not in self._values:
            d = self.derivation
            allowed = set(self.params)
            if QUANTITIES[quantity]:
                s = d.solutions[cost]
                value = {"qdd": s.qdd, "tau": s.tau, "lambda": s.lam,
                         "cost": sp.Matrix([[s.value]])}[quantity]
            elif quantity == "tau_of_qdd":
                value = d.state.M * sp.Matrix(self.qdd) + d.state.h
                allowed |= set(self.qdd)
            elif quantity.endswith("_general"):
                value = getattr(d.model, quantity[:-len("_general")])
                allowed |= set(d.model.q) | set(d.model.qd)
            else:
                value = getattr(d.state, quantity)
            self._values[key] = (sp.Matrix(value), frozenset(allowed))
        return self._values[key]

    def seed(self, numbers: dict) -> None:
        """Take the quantities' values at the assignment's parameter values (floats, by
        (quantity, cost); the state's by (name, None)) from elsewhere: a kept results.json's."""
        self._numbers.update({k: np.asarray(v, dtype=float).ravel() for k, v in numbers.items()})

    def shape(self, quantity: str, cost: str | None) -> tuple[int, int]:
        """The shape of a quantity, without its value."""
        if (quantity, cost) in self._values:
            return self._values[(quantity, cost)][0].shape
        model = self.derivation.model
        return quantity_shape(quantity, model.dof, model.J.rows, model.p.rows)

    def numbers(self, quantity: str, cost: str | None) -> np.ndarray:
        """A quantity at the assignment's parameter values, in floating point, flat."""
        key = (quantity, cost)
        if key not in self._numbers:
            value, _ = self.value(quantity, cost)
            values = self.derivation.assignment.values
            symbols = sorted(value.free_symbols, key=str)
            if any(p not in values for p in symbols):
                raise KeyError(key)  # a parameter without a value: no numbers
            point = [[float(values[p]) for p in symbols]]
            self._numbers[key] = np.real(at_points(value, symbols, point)[0]).astype(float)
        return self._numbers[key]

    def numeric_slips(self, quantity: str, cost: str | None) -> tuple:
        """The common slips of a quantity (as `slips`) by their values at the assignment's
        parameter values, in floating point: (Slip without its exact value, the numbers);
        what a numeric answer is compared with, without putting the numbers into the closed
        forms."""
        key = (quantity, cost)
        if key not in self._numeric_slips:
            try:
                found = list(self._numeric_slip_values(quantity, cost))
                right = self.numbers(quantity, cost)
            except KeyError:
                found, right = [], None
            scale = max(1.0, float(np.abs(right).max(initial=0))) if right is not None else 1
            self._numeric_slips[key] = tuple(
                (slip, v) for slip, v in found
                if v is not None and np.all(np.isfinite(v)) and v.shape == right.shape
                and not np.all(np.abs(v - right) <= 1e-10 * scale))
        return self._numeric_slips[key]

    def _numeric_slip_values(self, quantity: str, cost: str | None):
        base = self.base
        if base is not None and not quantity.endswith("_general") and quantity != "tau_of_qdd":
            try:
                yield (Slip("base_values", Message("slip.base_values"), None),
                       base.numbers(quantity, cost))
            except KeyError:
                pass
        if quantity not in ("tau", "qdd") or cost not in self.derivation.solutions:
            return
        st = self.derivation.state
        n = lambda name: self.numbers(name, None)  # noqa: E731
        g, h = n("g"), n("h")
        velocity = h - g
        drift = not np.all(n("Jdot_qd") == 0)
        if quantity == "tau":
            tau = self.numbers("tau", cost)
            yield Slip("missing_gravity", Message("slip.missing_gravity"), None), tau - g
            yield Slip("gravity_twice", Message("slip.gravity_twice"), None), tau + g
            if np.any(velocity != 0):
                yield (Slip("missing_velocity", Message("slip.missing_velocity"), None),
                       tau - velocity)
            if drift:
                qdd = self._kkt(cost, drift=False)
                M = n("M").reshape(st.M.shape)
                yield (Slip("missing_drift", Message("slip.missing_drift"), None),
                       None if qdd is None else M @ qdd + h)
        else:
            if drift:
                yield (Slip("missing_drift", Message("slip.missing_drift"), None),
                       self._kkt(cost, drift=False))
            if self.derivation.solutions[cost].cost.kind == "torque" and np.any(g != 0):
                yield (Slip("missing_gravity_in_cost", Message("slip.missing_gravity_in_cost"),
                            None), self._kkt(cost, gravity=False))

    def _kkt(self, cost: str, *, drift: bool = True, gravity: bool = True):
        """A cost's q̈ in floating point at the assignment's values, with the drift or the
        gravity torques left out of its problem."""
        st = self.derivation.state
        n = lambda name: self.numbers(name, None)  # noqa: E731
        M, J = n("M").reshape(st.M.shape), n("J").reshape(st.J.shape)
        h = n("h") if gravity else n("h") - n("g")
        b = np.array([float(x) for x in self.derivation.assignment.pdd]) - (
            n("Jdot_qd") if drift else 0)
        c = self.derivation.solutions[cost].cost
        try:
            qdd, _ = kkt(numeric_cost(c, self.derivation.assignment.values), M, h, J, b)
        except (np.linalg.LinAlgError, ValueError, TypeError):
            return None
        return qdd

    def show(self, latex: dict) -> None:
        """Take the LaTeX the computed values are shown with from elsewhere (a kept
        results.json's), by (quantity, cost)."""
        self._shown.update(latex)

    def shown(self, quantity: str, cost: str | None) -> str:
        """The computed value as the report prints it."""
        key = (quantity, cost)
        if key not in self._shown:
            value, _ = self.value(quantity, cost)
            self._shown[key] = to_latex(value if value.shape != (1, 1) else value[0, 0])
        return self._shown[key]

    def evaluate(self, key, matrix: sp.Matrix, symbols) -> Callable:
        """A numeric form of `matrix` in `symbols`, kept under `key` for the next file."""
        key = (key, tuple(symbols))
        if key not in self._evaluators:
            self._evaluators[key] = evaluator(matrix, symbols)
        return self._evaluators[key]

    def slips(self, quantity: str, cost: str | None) -> tuple[Slip, ...]:
        """The values the common slips give for a quantity, where they differ from it."""
        key = (quantity, cost)
        if key not in self._slips:
            right, _ = self.value(quantity, cost)
            found = [s for s in self._slip_values(quantity, cost)
                     if not _same(s.value, right)]
            self._slips[key] = tuple(found)
        return self._slips[key]

    def _slip_values(self, quantity: str, cost: str | None):
        yield from self._base_values(quantity, cost)
        d = self.derivation
        st = d.state
        velocity = st.C * st.qd
        drift = not st.Jdot_qd.is_zero_matrix
        if quantity == "tau":
            s = d.solutions[cost]
            yield Slip("missing_gravity", Message("slip.missing_gravity"), s.tau - st.g)
            yield Slip("gravity_twice", Message("slip.gravity_twice"), s.tau + st.g)
            if not velocity.is_zero_matrix:
                yield Slip("missing_velocity", Message("slip.missing_velocity"), s.tau - velocity)
            if drift:
                qdd = self._solution(cost, drift=False).qdd
                yield Slip("missing_drift", Message("slip.missing_drift"),
                           st.M * qdd + st.h)
        elif quantity == "qdd":
            if drift:
                yield Slip("missing_drift", Message("slip.missing_drift"),
                           self._solution(cost, drift=False).qdd)
            if d.solutions[cost].cost.kind == "torque" and not st.g.is_zero_matrix:
                yield Slip("missing_gravity_in_cost", Message("slip.missing_gravity_in_cost"),
                           self._solution(cost, gravity=False).qdd)
        elif quantity in ("tau_of_qdd", "h"):
            right, _ = self.value(quantity, cost)
            yield Slip("missing_gravity", Message("slip.missing_gravity"), right - st.g)
            if not velocity.is_zero_matrix:
                yield Slip("missing_velocity", Message("slip.missing_velocity"),
                           right - velocity)

    def _base_values(self, quantity: str, cost: str | None):
        """A variant's quantity computed with the base assignment's numbers instead of its own
        (the values of the assignment the variants are drawn from, at its state)."""
        base = self.base
        if base is None or quantity.endswith("_general") or quantity == "tau_of_qdd":
            return
        if QUANTITIES[quantity] and cost not in base.derivation.solutions:
            return
        other = base.value(quantity, cost)[0].xreplace(base.derivation.assignment.values)
        if other.free_symbols:
            return   # a parameter without a value: no numbers to have used
        yield Slip("base_values", Message("slip.base_values"), other)

    def numeric(self, quantity: str, cost: str, values: dict) -> np.ndarray | None:
        """A cost's q̈, λ or τ in floating point at other parameter `values` (every parameter
        given: a number, or an array of them for as many problems at once), by its KKT system
        (numerics.kkt): how a value computed at other parameter values is found where the
        solution is known only at the assignment's."""
        if quantity not in ("qdd", "tau", "lambda") or cost not in self.derivation.solutions:
            return None
        st = self.derivation.state
        n, m = st.J.cols, st.J.rows  # joints, task rows
        if self._numeric is None:
            b = sp.Matrix(self.derivation.assignment.pdd) - st.Jdot_qd
            self._numeric = sp.lambdify(self.params, [*st.M, *st.h, *st.J, *b], "numpy")
        columns = [np.asarray(values[p], dtype=float) for p in self.params]
        batch = np.broadcast_shapes(*(c.shape for c in columns)) if columns else ()
        with np.errstate(all="ignore"):
            entries = [np.broadcast_to(np.asarray(e, dtype=float), batch)
                       for e in self._numeric(*columns)]
            flat = np.stack(entries, axis=-1) if entries else np.zeros(batch + (0,))
            M = flat[..., :n * n].reshape(batch + (n, n))
            h = flat[..., n * n:n * n + n]
            J = flat[..., n * n + n:n * n + n + m * n].reshape(batch + (m, n))
            b = flat[..., n * n + n + m * n:]
            if cost not in self._weights:  # a weight is numbers, the same at every value
                self._weights[cost] = numeric_cost(self.derivation.solutions[cost].cost,
                                                   self.derivation.assignment.values)
            try:
                qdd, lam = kkt(self._weights[cost], M, h, J, b)
            except np.linalg.LinAlgError:
                return None
        if quantity == "tau":
            return (M @ qdd[..., None])[..., 0] + h
        return qdd if quantity == "qdd" else lam

    def _solution(self, cost: str, *, drift: bool = True, gravity: bool = True):
        """The cost's solution with the drift J̇q̇ or the gravity torques left out."""
        d = self.derivation
        state = d.state
        if not gravity:
            state = replace(state, g=sp.zeros(*state.g.shape), h=state.C * state.qd)
        b = sp.Matrix(d.assignment.pdd) - (state.Jdot_qd if drift else sp.zeros(*state.Jdot_qd.shape))
        (s,) = solve_many([d.solutions[cost].cost], state, b, d.assignment.values)
        return s

