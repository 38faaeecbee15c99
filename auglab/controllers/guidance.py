"""Waypoint guidance and dead-reckoning navigation, compiled (run at every controller sample).

At each sample of a waypoint mission the glider updates its dead reckoning (when it navigates
by it: the last GPS fix plus the trapezoidal integral of its velocity through the water R v,
sampled at the controller ticks), checks whether it is within ``arrival_radius`` of the
current waypoint (judged on its own position estimate) and steers the bearing to it, or, with
``current_correction``, the heading whose ground velocity points at it given the latest
depth-averaged current estimate (``auglab.environment.navigation.corrected_heading``: Eriksen
et al. 2001; Rudnick et al. 2004).  Arrivals and surfacings (GPS fixes, the current estimate)
are mission events handled in Python (``auglab.missions.waypoint``).

State layout (one float array, :func:`new_state`): see the ``G_*`` constants; the waypoints
(x, y) [m] follow at ``G_WP``.
"""
from __future__ import annotations

import math

import numpy as np

from auglab.model._jit import njit
from auglab.model.frames import matvec, rotation_from_quaternion
from auglab.model import layout as L

G_ON, G_K, G_N, G_RADIUS, G_NAV, G_CORRECT, G_UH = range(7)
G_FIXX, G_FIXY, G_FIXT, G_DISPX, G_DISPY, G_TLAST, G_VLX, G_VLY, G_DACX, G_DACY = range(7, 17)
G_HREF, G_DIST = 17, 18
G_WP = 19


def new_state(waypoints=(), arrival_radius: float = 0.0, *, navigate: bool = False,
              correct: bool = False, horizontal_speed: float = 0.0, t0: float = 0.0,
              x0=None) -> np.ndarray:
    """The guidance state: ``waypoints`` [(x, y) m]; ``navigate``: by dead reckoning from the
    position of state ``x0`` at ``t0`` (else the true position); ``correct``: steer the
    current-corrected heading at ``horizontal_speed`` [m/s]."""
    wps = np.asarray(waypoints, dtype=float).reshape(-1, 2)
    g = np.zeros(G_WP + 2 * len(wps))
    g[G_ON] = 1.0 if len(wps) else 0.0
    g[G_N] = len(wps)
    g[G_RADIUS] = arrival_radius
    g[G_NAV] = 1.0 if navigate else 0.0
    g[G_CORRECT] = 1.0 if correct else 0.0
    g[G_UH] = horizontal_speed
    g[G_HREF] = math.nan
    g[G_WP:] = wps.ravel()
    if x0 is not None:
        g[G_FIXX], g[G_FIXY] = x0[L.IB], x0[L.IB + 1]
        g[G_FIXT] = t0
        g[G_TLAST] = t0
        g[G_VLX], g[G_VLY] = horizontal_velocity(np.asarray(x0, dtype=float))
    return g


@njit
def horizontal_velocity(x):
    """The horizontal velocity through the water (R v)_x, (R v)_y [m/s] of state x."""
    R = rotation_from_quaternion(x[L.IQ], x[L.IQ + 1], x[L.IQ + 2], x[L.IQ + 3])
    v = matvec(R, (x[L.IV], x[L.IV + 1], x[L.IV + 2]))
    return v[0], v[1]


@njit
def navigate(g, t, x):
    """Advance the dead reckoning to time t (trapezoid between ticks)."""
    if t <= g[G_TLAST]:
        return
    vx, vy = horizontal_velocity(x)
    dt = t - g[G_TLAST]
    g[G_DISPX] += 0.5 * (vx + g[G_VLX]) * dt
    g[G_DISPY] += 0.5 * (vy + g[G_VLY]) * dt
    g[G_TLAST] = t
    g[G_VLX], g[G_VLY] = vx, vy


@njit
def position(g, x):
    """The glider's estimate of its horizontal position [m]: the truth when it does not
    navigate by dead reckoning; else the fix + the through-water displacement (+ the current
    estimate x the time since the fix when it corrects)."""
    if g[G_NAV] == 0.0:
        return x[L.IB], x[L.IB + 1]
    dt = g[G_TLAST] - g[G_FIXT]
    return (g[G_FIXX] + g[G_DISPX] + g[G_DACX] * dt, g[G_FIXY] + g[G_DISPY] + g[G_DACY] * dt)


@njit
def corrected_heading(px, py, tx, ty, cx, cy, u_h):
    """The heading whose ground velocity u_h (cos psi, sin psi) + c points at the target:
    psi = beta - asin(c.n / u_h), beta the bearing, n its left normal (held at -+90 deg when
    the cross current exceeds u_h).  The formula of
    ``auglab.environment.navigation.corrected_heading``."""
    beta = math.atan2(ty - py, tx - px)
    bx, by = math.cos(beta), math.sin(beta)
    cn = -by * cx + bx * cy
    r = cn / u_h
    crab = -math.asin(max(-1.0, min(1.0, r)))
    return math.atan2(math.sin(beta + crab), math.cos(beta + crab))


@njit
def guide(g, t, x):
    """One guidance sample at time t, state x: returns True when the current waypoint is
    reached (the mission records it and moves on), else sets the heading set-point
    ``g[G_HREF]`` [rad] and returns False."""
    if g[G_NAV] != 0.0:
        navigate(g, t, x)
    k = int(g[G_K])
    if k >= int(g[G_N]):
        return False
    px, py = position(g, x)
    tx, ty = g[G_WP + 2 * k], g[G_WP + 2 * k + 1]
    d = math.hypot(tx - px, ty - py)
    g[G_DIST] = d
    if d < g[G_RADIUS]:
        return True
    if g[G_CORRECT] != 0.0:
        g[G_HREF] = corrected_heading(px, py, tx, ty, g[G_DACX], g[G_DACY], g[G_UH])
    else:
        g[G_HREF] = math.atan2(ty - py, tx - px)
    return False
