"""The symbolic model under test as vectorised numpy functions, lambdified once per model.

A `ModelUnderTest` evaluates p, J, J̇q̇, M, C, g of a `Model` for a batch: q and q̇ are (N, n), the
results (N, 2), (N, 2, n), (N, 2), (N, n, n), (N, n, n), (N, n). The parameters are either fixed
(substituted before lambdifying: the assignment's arm) or arguments (one model per link count,
per-link symbols l1…, m1…, c1…, I1…, gravity gx, gy: the random arms). It is the checks' own
reading of the model, apart from the one the simulation integrates (numerics.model).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..spec.assignment import Link, Robot
from ..symbolic.model import Model, derive
from .arms import Arm

FIELDS = ("p", "J", "Jdot_qd", "M", "C", "g")


@dataclass(frozen=True)
class GenericRobot:
    """A robot whose every parameter is a symbol, and the order they are passed in."""
    robot: Robot
    lengths: tuple[sp.Symbol, ...]
    masses: tuple[sp.Symbol, ...]
    coms: tuple[sp.Symbol, ...]
    inertias: tuple[sp.Symbol, ...]
    gravity: tuple[sp.Symbol, sp.Symbol]

    @property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        return self.lengths + self.masses + self.coms + self.inertias + self.gravity


def generic_robot(n: int) -> GenericRobot:
    pos = lambda name: sp.symbols(f"{name}1:{n + 1}", positive=True)  # noqa: E731
    lengths, masses, coms, inertias = pos("l"), pos("m"), pos("c"), pos("I")
    gravity = sp.symbols("g_x g_y", real=True)
    links = tuple(Link(length=lengths[i], mass=masses[i], com=coms[i], inertia=inertias[i])
                  for i in range(n))
    return GenericRobot(Robot(links=links, gravity=gravity), lengths, masses, coms, inertias,
                        gravity)


class ModelUnderTest:
    """Vectorised evaluation of a Model. `parameters` are extra arguments (empty if substituted)."""

    def __init__(self, model: Model, parameters: Sequence[sp.Symbol] = (),
                 values: dict | None = None):
        self.dof = model.dof
        self.parameters = tuple(parameters)
        subs = {k: sp.sympify(v) for k, v in (values or {}).items()}  # symbols to numbers
        args = list(model.q) + list(model.qd) + list(self.parameters)
        allowed = set(args)
        exprs, self._shapes = [], {}
        for name in FIELDS:
            m = getattr(model, name).xreplace(subs) if subs else getattr(model, name)
            extra = m.free_symbols - allowed
            if extra:
                raise ValueError(f"Model.{name} still has symbols without values: "
                                 + ", ".join(sorted(map(str, extra))))
            self._shapes[name] = m.shape
            exprs.append(list(m))
        # one function for everything, with common subexpressions shared between the matrices
        flat = [e for block in exprs for e in block]
        self._f = sp.lambdify(args, flat, modules="numpy", cse=True)
        self._sizes = [len(block) for block in exprs]

    def evaluate(self, q: np.ndarray, qd: np.ndarray,
                 arm: Arm | None = None) -> dict[str, np.ndarray]:
        """All six quantities for the batch (N, n) of states (and of arms, for a generic model)."""
        q = np.atleast_2d(np.asarray(q, float))
        qd = np.broadcast_to(np.asarray(qd, float), q.shape)
        N = q.shape[0]
        args = list(q.T) + list(qd.T)
        if self.parameters:
            if arm is None:
                raise ValueError("a generic model needs the arms' parameters")
            args += list(arm.lengths.T) + list(arm.masses.T) + list(arm.coms.T)
            args += list(arm.inertias.T) + list(arm.gravity.T)
        flat = self._f(*args)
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


def derive_generic(n: int) -> Model:
    return derive(generic_robot(n).robot, closed_forms=False)  # only evaluated numerically


_GENERIC: dict[int, ModelUnderTest] = {}


def generic_model(n: int) -> ModelUnderTest:
    """The lambdified model of an n-link chain with symbolic parameters, derived once per process."""
    if n not in _GENERIC:
        _GENERIC[n] = ModelUnderTest(derive_generic(n), generic_robot(n).parameters)
    return _GENERIC[n]


def preload_generic(counts: Sequence[int]) -> None:
    """Derive and lambdify the generic models for these link counts, once per process.

    Deriving without the display forms takes ~0.1 s for two to six links together; lambdifying
    them with common subexpressions ~0.3 s, about half of the random checks' time. (Deriving the
    largest in a forked process saved nothing once the display forms were skipped.)
    """
    for n in sorted(set(counts)):
        generic_model(n)
