"""Measurements on trajectories: circle fit, step-response figures, track statistics.

All functions take plain arrays (SI, radians) and return floats or arrays.
"""
from __future__ import annotations

import math

import numpy as np


def circle_fit(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float, float]:
    """Algebraic least-squares circle (Kasa 1976) through the points (x, y).

    Minimises sum (x^2 + y^2 + D x + E y + F)^2 on centred data.  Returns
    (xc, yc, radius, rms radial residual) [m].  Kasa, I. (1976), "A circle
    fitting procedure and its error analysis", IEEE Trans. Instrum. Meas. 25(1).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(x) < 3:
        raise ValueError("a circle fit needs at least three points")
    mx, my = x.mean(), y.mean()
    u, v = x - mx, y - my
    A = np.column_stack([u, v, np.ones_like(u)])
    rhs = -(u * u + v * v)
    (D, E, F), *_ = np.linalg.lstsq(A, rhs, rcond=None)
    uc, vc = -D / 2, -E / 2
    r = math.sqrt(max(uc * uc + vc * vc - F, 0.0))
    resid = np.hypot(u - uc, v - vc) - r
    return float(uc + mx), float(vc + my), r, float(np.sqrt(np.mean(resid ** 2)))


def slope(t: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope dy/dt."""
    t = np.asarray(t, dtype=float)
    return float(np.polyfit(t - t.mean(), np.asarray(y, dtype=float), 1)[0])


def step_figures(t: np.ndarray, y: np.ndarray, ref: float, tol: float) -> tuple[float, float]:
    """(overshoot, settling time) of the response y(t) toward ``ref`` from y(t[0]).

    Overshoot: the largest excursion beyond ``ref`` on the far side from the
    start (>= 0, units of y).  Settling time: from t[0] to the last sample
    outside ref +- tol (0 if always inside; inf if the last sample is outside).
    """
    t = np.asarray(t)
    y = np.asarray(y)
    if len(t) == 0:
        return math.nan, math.nan
    s = math.copysign(1.0, ref - y[0]) if y[0] != ref else 1.0
    overshoot = max(float(np.max(s * (y - ref))), 0.0)
    out = np.flatnonzero(np.abs(y - ref) > tol)
    if len(out) == 0:
        settle = 0.0
    elif out[-1] == len(t) - 1:
        settle = math.inf
    else:
        settle = float(t[out[-1] + 1] - t[0])
    return overshoot, settle


def path_length(x: np.ndarray, y: np.ndarray) -> float:
    """Length of the horizontal polyline [m]."""
    return float(np.sum(np.hypot(np.diff(x), np.diff(y))))


def cross_track(px, py, ax, ay, bx, by) -> np.ndarray:
    """Signed distance of points P from the line A->B (positive to the right, +y of +x) [m].

    A, B may be arrays (one segment per point).
    """
    dx, dy = np.asarray(bx) - ax, np.asarray(by) - ay
    n = np.hypot(dx, dy)
    n = np.where(n > 0, n, 1.0)
    return ((np.asarray(px) - ax) * dy - (np.asarray(py) - ay) * dx) / n * -1.0


def wrap(a):
    """Angles wrapped to (-pi, pi] [rad] (arrays)."""
    return np.pi - np.mod(np.pi - np.asarray(a), 2 * np.pi)
