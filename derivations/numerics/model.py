"""The symbolic model in numbers: p, J, J̇q̇, M, C, g of a `Model` lambdified once, at fixed
parameter values, for one state at a time (the integrator) or for a batch of states.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import sympy as sp

from ..symbolic.model import Model

FIELDS = ("p", "J", "Jdot_qd", "M", "C", "g")


class MissingValues(ValueError):
    """A parameter the model needs has no value; `names` are the parameters, sorted."""

    def __init__(self, names):
        self.names = sorted(map(str, names))
        super().__init__("a value is needed for every parameter; missing: " + ", ".join(self.names))


def number(expr, values: Mapping) -> float:
    """A float from an exact expression whose parameters all have values.

    >>> number(sp.Symbol("l") / 2, {sp.Symbol("l"): 3})
    1.5
    """
    e = sp.sympify(expr).subs(values)
    if e.free_symbols:
        raise MissingValues(e.free_symbols)
    return float(e)


class NumericModel:
    """`model` at the parameter `values`, compiled twice from the same expressions: with the math
    module for one state (`at`: a call of a few microseconds, for solve_ivp's right-hand side)
    and with numpy for a batch (`evaluate`: the recorded samples)."""

    def __init__(self, model: Model, values: Mapping):
        self.dof = n = model.dof
        values = dict(values)
        state = list(model.q) + list(model.qd)
        scalar = [e.subs(values) for m in (model.p, model.J, model.Jdot_qd, model.M, model.h)
                  for e in m]
        extra = set().union(*(e.free_symbols for e in scalar)) - set(state)
        if extra:
            raise MissingValues(extra)
        self._scalar = sp.lambdify(state, scalar, modules="math", cse=True)
        k, m = model.p.rows, model.J.rows  # the tip's (tool point's) rows, the task's
        self._rows = (k, m)
        self._cuts = np.cumsum([0, k, m * n, m, n * n, n])
        blocks = [getattr(model, name).subs(values) for name in FIELDS]
        self._shapes = {name: m.shape for name, m in zip(FIELDS, blocks)}
        self._sizes = [len(m) for m in blocks]
        # one function for all six, with common subexpressions shared between the matrices
        self._batch = sp.lambdify(state, [e for m in blocks for e in m], modules="numpy", cse=True)

    def at(self, q: np.ndarray, qd: np.ndarray):
        """(p, J, J̇q̇, M, h = C q̇ + g) at one state, as float arrays."""
        v = np.array(self._scalar(*q, *qd), dtype=float)
        c, n = self._cuts, self.dof
        return (v[c[0]:c[1]], v[c[1]:c[2]].reshape(self._rows[1], n), v[c[2]:c[3]],
                v[c[3]:c[4]].reshape(n, n), v[c[4]:c[5]])

    def evaluate(self, q: np.ndarray, qd: np.ndarray) -> dict[str, np.ndarray]:
        """p (N, k), J (N, m, n), J̇q̇ (N, m), M (N, n, n), C (N, n, n), g (N, n) for the batch
        q, q̇ of shape (N, n) (k, m: 2 in the plane; a spatial arm's task rows)."""
        q = np.atleast_2d(np.asarray(q, float))
        qd = np.broadcast_to(np.asarray(qd, float), q.shape)
        N = q.shape[0]
        flat = self._batch(*q.T, *qd.T)
        out, start = {}, 0
        for name, size in zip(FIELDS, self._sizes):
            # constant entries come back as scalars: broadcast them to the batch
            entries = [np.broadcast_to(np.asarray(e, float), (N,))
                       for e in flat[start:start + size]]
            start += size
            out[name] = np.stack(entries, -1).reshape((N,) + self._shapes[name])
        for column in ("p", "Jdot_qd", "g"):  # n x 1 matrices become vectors
            out[column] = out[column][..., 0]
        return out
