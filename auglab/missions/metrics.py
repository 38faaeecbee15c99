"""Measurements on trajectories: circle fit, step-response figures, track statistics.

All functions take plain arrays (SI, radians) and return floats or arrays.  The classes
(:class:`Moments`, :class:`LineFit`, :class:`CircleFit`, :class:`Unwrap`) compute the same
figures from a series fed block by block (the mission summaries, ``auglab.missions.stream``).
"""
from __future__ import annotations

import math

import numpy as np


class Moments:
    """Count, mean and sum of squared deviations of a series fed block by block.

    Each block's mean and squared deviations are merged with the running ones (Chan, Golub
    & LeVeque 1983, the pairwise form of Welford's update), so the result does not depend on
    how the series is split, to rounding.
    """

    def __init__(self):
        self.n = 0
        self.mean = 0.0
        self.m2 = 0.0

    def add(self, a) -> None:
        a = np.asarray(a, dtype=float)
        m = a.size
        if m == 0:
            return
        mb = float(a.mean())
        m2b = float(np.sum((a - mb) ** 2))
        n = self.n + m
        d = mb - self.mean
        self.mean += d * m / n
        self.m2 += m2b + d * d * self.n * m / n
        self.n = n

    def mean_value(self) -> float:
        """The mean (NaN for no samples)."""
        return self.mean if self.n else math.nan

    def std(self, ddof: int = 1) -> float:
        """The standard deviation with ``ddof`` degrees of freedom removed (pandas' default 1)."""
        return math.sqrt(self.m2 / (self.n - ddof)) if self.n > ddof else math.nan


class LineFit:
    """Least-squares slope dy/dt of samples (t, y) fed block by block (co-moments, merged as
    in :class:`Moments`): slope = sum (t - mean t)(y - mean y) / sum (t - mean t)^2."""

    def __init__(self):
        self.n = 0
        self.mt = self.my = 0.0
        self.ctt = self.cty = 0.0

    def add(self, t, y) -> None:
        t = np.asarray(t, dtype=float)
        y = np.asarray(y, dtype=float)
        m = t.size
        if m == 0:
            return
        mt, my = float(t.mean()), float(y.mean())
        dt_, dy_ = t - mt, y - my
        ctt, cty = float(np.sum(dt_ * dt_)), float(np.sum(dt_ * dy_))
        n = self.n + m
        a, b = mt - self.mt, my - self.my
        w = self.n * m / n
        self.ctt += ctt + a * a * w
        self.cty += cty + a * b * w
        self.mt += a * m / n
        self.my += b * m / n
        self.n = n

    def slope(self) -> float:
        return self.cty / self.ctt if self.n >= 2 and self.ctt > 0 else math.nan


class CircleFit:
    """Algebraic least-squares circle (Kasa 1976) through points (x, y) fed block by block.

    Minimises sum (u^2 + v^2 + D u + E v + F)^2 over the centred points (u, v) = (x - mean x,
    y - mean y); on centred data the normal equations split into
    [[Suu, Suv], [Suv, Svv]] (D, E) = -(sum u (u^2 + v^2), sum v (u^2 + v^2)) and
    F = -(Suu + Svv) / n, so the fit needs only the power sums of the points up to third
    order, accumulated here in coordinates shifted by the first point (conditioning: the
    sums stay of the size of the track, not of its distance from the origin).  Centre
    (xc, yc) = (mean x - D / 2, mean y - E / 2), radius r = sqrt(D^2 / 4 + E^2 / 4 - F) [m].
    Kasa, I. (1976), "A circle fitting procedure and its error analysis", IEEE Trans.
    Instrum. Meas. 25(1).

    The rms radial residual sqrt(mean((|p - c| - r)^2)) needs the distance of every point
    from the centre, known only at the end: with ``keep_points`` the points are kept
    (16 bytes a point) for it, else it is NaN.
    """

    def __init__(self, keep_points: bool = True):
        self.n = 0
        self.origin: tuple[float, float] | None = None
        self.s = np.zeros(9)    # sums of a, b, aa, bb, ab, aaa, abb, aab, bbb
        self.keep = keep_points
        self._pts: list[np.ndarray] = []

    def add(self, x, y) -> None:
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        if x.size == 0:
            return
        if self.origin is None:
            self.origin = (float(x[0]), float(y[0]))
        a, b = x - self.origin[0], y - self.origin[1]
        aa, bb, ab = a * a, b * b, a * b
        self.s += [a.sum(), b.sum(), aa.sum(), bb.sum(), ab.sum(), (aa * a).sum(),
                   (a * bb).sum(), (aa * b).sum(), (bb * b).sum()]
        self.n += x.size
        if self.keep:
            self._pts.append(np.column_stack([x, y]))

    def rows_held(self) -> int:
        return sum(len(p) for p in self._pts)

    def result(self) -> tuple[float, float, float, float]:
        """(xc, yc, radius, rms radial residual) [m]."""
        n = self.n
        if n < 3:
            raise ValueError("a circle fit needs at least three points")
        sa, sb, saa, sbb, sab, saaa, sabb, saab, sbbb = self.s
        ma, mb = sa / n, sb / n
        suu = saa - n * ma * ma
        svv = sbb - n * mb * mb
        suv = sab - n * ma * mb
        # centred third moments from the shifted power sums
        suuu = saaa - 3 * ma * saa + 2 * n * ma ** 3
        svvv = sbbb - 3 * mb * sbb + 2 * n * mb ** 3
        suvv = sabb - 2 * mb * sab - ma * sbb + 2 * n * ma * mb * mb
        suuv = saab - 2 * ma * sab - mb * saa + 2 * n * ma * ma * mb
        (D, E), *_ = np.linalg.lstsq(np.array([[suu, suv], [suv, svv]]),
                                     -np.array([suuu + suvv, suuv + svvv]), rcond=None)
        F = -(suu + svv) / n
        uc, vc = -D / 2, -E / 2
        r = math.sqrt(max(uc * uc + vc * vc - F, 0.0))
        xc, yc = uc + ma + self.origin[0], vc + mb + self.origin[1]
        if self.keep:
            p = np.concatenate(self._pts)
            resid = float(np.sqrt(np.mean((np.hypot(p[:, 0] - xc, p[:, 1] - yc) - r) ** 2)))
        else:
            resid = math.nan
        return float(xc), float(yc), r, resid


class Unwrap:
    """``np.unwrap`` (period 2 pi) of a series fed block by block: the last raw angle and the
    correction accumulated so far are carried, so the blocks join exactly as one call would."""

    def __init__(self):
        self.last: float | None = None
        self.correction = 0.0

    def add(self, p) -> np.ndarray:
        p = np.asarray(p, dtype=float)
        if p.size == 0:
            return p.copy()
        first = self.last is None
        pp = p if first else np.r_[self.last, p]
        dd = np.diff(pp)
        ddmod = np.mod(dd + np.pi, 2 * np.pi) - np.pi
        ddmod[(ddmod == -np.pi) & (dd > 0)] = np.pi
        corr = ddmod - dd
        corr[np.abs(dd) < np.pi] = 0.0
        cum = np.cumsum(np.r_[self.correction, corr])   # continues one cumulative sum
        out = p + (cum if first else cum[1:])
        self.last, self.correction = float(p[-1]), float(cum[-1])
        return out


def circle_fit(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float, float]:
    """Algebraic least-squares circle (Kasa 1976) through the points (x, y): (xc, yc, radius,
    rms radial residual) [m] (see :class:`CircleFit`, which computes it)."""
    fit = CircleFit(keep_points=True)
    fit.add(x, y)
    return fit.result()


def slope(t: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope dy/dt (see :class:`LineFit`)."""
    fit = LineFit()
    fit.add(t, y)
    return fit.slope()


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
