"""Current correction as glider pilots do it: the depth-averaged current from the surfacing error.

Seaglider and Slocum estimate the depth-averaged current (DAC) after each dive
from the difference between the GPS surfacing position and the dead-reckoned one
(start fix + the through-water displacement integrated from the flight model and
compass), divided by the time spent under water (Eriksen et al. 2001; Rudnick et
al. 2004), and steer the next dive with a heading that cancels the cross-track
component of that current (the "crab" angle).

In the model the dead-reckoned displacement is the integral of R v (the velocity
relative to the water, the table's x_dot, y_dot), so the estimate is exact for a
uniform steady current and the depth/time average of v_c along the path otherwise.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def dead_reckoned_displacement(t, x_dot, y_dot) -> np.ndarray:
    """Through-water horizontal displacement [m] (trapezoidal integral of x_dot, y_dot)."""
    t = np.asarray(t, dtype=float)
    return np.array([np.trapezoid(np.asarray(x_dot, float), t), np.trapezoid(np.asarray(y_dot, float), t)])


def depth_averaged_current(start_xy, surfacing_xy, dead_reckoned_xy, duration_s: float) -> np.ndarray:
    """DAC estimate [m/s]: (surfacing fix - dead-reckoned surfacing) / time under water.

    ``dead_reckoned_xy`` is the dead-reckoned surfacing *position* (start + through-water
    displacement)."""
    if not duration_s > 0:
        raise ValueError(f"duration_s = {duration_s!r}: must be > 0 s")
    del start_xy  # the start cancels; kept in the signature for the pilot's bookkeeping
    return (np.asarray(surfacing_xy, float) - np.asarray(dead_reckoned_xy, float)) / duration_s


def dac_from_dive(timeseries) -> np.ndarray:
    """DAC [m/s] of one dive from its time series (columns t, x, y, x_dot, y_dot): the first row
    is the diving fix, the last the surfacing fix, the dead reckoning integrates x_dot, y_dot."""
    t = timeseries["t"].to_numpy(float)
    start = timeseries[["x", "y"]].iloc[0].to_numpy(float)
    fix = timeseries[["x", "y"]].iloc[-1].to_numpy(float)
    dr = start + dead_reckoned_displacement(t, timeseries["x_dot"], timeseries["y_dot"])
    return depth_averaged_current(start, fix, dr, float(t[-1] - t[0]))


@dataclass(frozen=True)
class HeadingCorrection:
    """Corrected heading to a target in a current (psi from +x toward +y)."""
    heading_rad: float        # heading to steer
    bearing_rad: float        # bearing to the target
    crab_rad: float           # heading - bearing (wrapped)
    ground_speed: float       # speed made good along the bearing [m/s]
    feasible: bool            # False: the cross current exceeds the horizontal speed, or no progress


def corrected_heading(position_xy, target_xy, current_xy, horizontal_speed: float) -> HeadingCorrection:
    """The heading whose ground velocity u_h (cos psi, sin psi) + c points at the target.

    With bearing beta, unit vectors b (along) and n (left-normal, +90 deg), the cross
    component must vanish: u_h sin(psi - beta) + c.n = 0, so psi = beta - asin(c.n / u_h);
    the ground speed is u_h cos(psi - beta) + c.b.  When |c.n| >= u_h the glider cannot hold
    the line: it heads straight into the cross current (crab = -+90 deg), feasible False.
    """
    if not horizontal_speed > 0:
        raise ValueError(f"horizontal_speed = {horizontal_speed!r}: must be > 0 m/s")
    d = np.asarray(target_xy, float) - np.asarray(position_xy, float)
    beta = math.atan2(d[1], d[0])
    b = np.array([math.cos(beta), math.sin(beta)])
    n = np.array([-b[1], b[0]])
    c = np.asarray(current_xy, float)
    cn, cb = float(c @ n), float(c @ b)
    r = cn / horizontal_speed
    feasible = abs(r) < 1.0
    crab = -math.asin(max(-1.0, min(1.0, r)))
    gs = horizontal_speed * math.cos(crab) + cb
    psi = math.atan2(math.sin(beta + crab), math.cos(beta + crab))
    return HeadingCorrection(psi, beta, crab, gs, bool(feasible and gs > 0))
