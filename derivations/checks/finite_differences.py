"""Central finite differences of batched functions, with the step sizes the checks use.

A central difference has truncation error ~ h² f‴/6 and round-off ~ ε |f| / h; their sum is
smallest at h ~ ε^(1/3) ≈ 6.1e-6 (times the magnitude of the variable, so that q + h is a
different number to the same relative precision at every q). Its error is then ~ ε^(2/3) ≈ 4e-11
relative to |f|, which is why the first-derivative checks can use a tolerance of 1e-6: four
orders of margin above the method's error and four below the smallest injected model error.

A second difference of a function that is exactly quadratic (the kinetic energy in q̇) has no
truncation error at all, so only round-off ~ ε |T| / h² counts and a large step, h ~ 1, is best.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

EPS = np.finfo(float).eps
FIRST_STEP = EPS ** (1 / 3)  # ≈ 6.06e-6, relative to max(1, |x|)
QUADRATIC_STEP = 1.0         # for functions that are exactly quadratic: relative to max(1, |x|)


def steps(x: np.ndarray, relative: float = FIRST_STEP) -> np.ndarray:
    """h_j = relative · max(1, |x_j|), rounded so that x + h − x is exactly h."""
    h = relative * np.maximum(1.0, np.abs(x))
    return (x + h) - x


def gradient(f: Callable[[np.ndarray], np.ndarray], x: np.ndarray,
             relative: float = FIRST_STEP) -> np.ndarray:
    """∂f/∂x by central differences: f maps (N, n) to (N, ...); the result is (N, ..., n)."""
    h = steps(x, relative)
    columns = []
    for j in range(x.shape[-1]):
        e = np.zeros_like(x)
        e[:, j] = h[:, j]
        d = (f(x + e) - f(x - e)) / (2 * _expand(h[:, j], f(x).ndim))
        columns.append(d)
    return np.stack(columns, -1)


def along(f: Callable[[float], np.ndarray], h: np.ndarray | float) -> np.ndarray:
    """d/dt f(t) at t = 0 by a central difference with step h (per case, shape (N,))."""
    fp, fm = f(h), f(-h)
    return (fp - fm) / (2 * _expand(np.asarray(h, float), np.ndim(fp)))


def hessian(f: Callable[[np.ndarray], np.ndarray], x: np.ndarray,
            relative: float = EPS ** 0.25) -> np.ndarray:
    """∂²f/∂x² of a scalar f: (N, n) -> (N,), by central second differences, shape (N, n, n)."""
    h = steps(x, relative)
    n = x.shape[-1]
    H = np.empty(x.shape + (n,))
    unit = [np.zeros_like(x) for _ in range(n)]
    for j in range(n):
        unit[j][:, j] = h[:, j]
    for i in range(n):
        for j in range(i, n):
            ei, ej = unit[i], unit[j]
            d = (f(x + ei + ej) - f(x + ei - ej) - f(x - ei + ej) + f(x - ei - ej))
            H[:, i, j] = H[:, j, i] = d / (4 * h[:, i] * h[:, j])
    return H


def _expand(h: np.ndarray, ndim: int) -> np.ndarray:
    """h of shape (N,) broadcast against an (N, ...) array."""
    h = np.asarray(h, float)
    return h.reshape(h.shape + (1,) * (ndim - h.ndim)) if h.ndim else h
