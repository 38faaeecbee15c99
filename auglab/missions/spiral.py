"""Spiral (rudder) and roll-turn missions: a held turn input, steady values measured.

The glider starts in the straight steady dive (the trim of ``steady_glide`` at
-glide_angle_deg); at t = 0 the rudder is commanded to ``rudder_deg`` and the
moving mass laterally to ``rp2`` (through the actuator profiles), ballast and
r_p1 stay at the trim.  After ``duration`` s the steady-state values are
measured on t >= ``steady_after``: mean roll, pitch, sideslip, speed; yaw rate
(slope of the unwrapped heading); turn radius and centre from an algebraic
circle fit (Kasa) of the horizontal track; and compared with
``steady_spiral`` for the same inputs (relative errors in the summary).  The
roll/yaw relation is whatever the dynamics give: nothing about the sign of the
turn is assumed.

In an ocean the trim stays the one at the start (the spiral is compared with
``steady_spiral`` of the configured glider); the altimeter, the seabed or a gridded
current's limits end the run with their reason.
"""
from __future__ import annotations

import math

import numpy as np

from auglab.missions.metrics import circle_fit, slope


def fly(flight, spec, trims):
    dive = trims[0]
    flight.set_aux(leg=1)
    flight.set_trim(dive, rudder_deg=spec.rudder_deg, rp2=spec.rp2)
    events = []
    if spec.max_depth is not None:
        from auglab.simulation import LinearEvent
        events = [LinearEvent.depth(spec.max_depth, +1, f"max depth {spec.max_depth:g} m")]
    ev = flight.fly(spec.duration, events)
    if flight.stop_reason is not None:          # seabed, current grid (box, time span)
        return flight.stop_reason
    alt = flight.take_altimeter()
    if alt is not None:                         # a spiral only dives: the altimeter ends it
        return alt
    if ev is not None:
        return f"max_depth {spec.max_depth:g} m reached"
    return f"duration {spec.duration:g} s reached"


def summary(glider, ts, spec) -> dict:
    """Measured steady spiral values vs ``steady_spiral`` (units in key names)."""
    from auglab.equilibria import steady_spiral
    s = ts[ts["t"] >= spec.steady_after]
    if len(s) < 10:
        # the run ended (max_depth) before the steady part: measure nothing, say so
        s = ts.iloc[:0].reindex(range(3))
    t = s["t"].to_numpy()
    psi = np.unwrap(s["psi"].to_numpy())
    if np.isfinite(t).all():
        yaw_rate = math.degrees(slope(t, psi))
        xc, yc, r, resid = circle_fit(s["x"].to_numpy(), s["y"].to_numpy())
    else:
        yaw_rate = xc = yc = r = resid = math.nan
    hs = np.hypot(s["x_dot"].to_numpy(), s["y_dot"].to_numpy())
    meas = {
        "roll_deg": float(np.degrees(s["phi"]).mean()),
        "pitch_deg": float(np.degrees(s["theta"]).mean()),
        "sideslip_deg": float(np.degrees(s["beta"]).mean()),
        "speed_m_s": float(s["speed"].mean()),
        "yaw_rate_deg_s": yaw_rate,
        "radius_m": r,
        "horizontal_speed_m_s": float(hs.mean()),
        "sink_rate_m_s": float(s["z_dot"].mean()),
    }
    out = {f"measured_{k}": v for k, v in meas.items()}
    out.update({"circle_center_x_m": xc, "circle_center_y_m": yc, "circle_fit_rms_m": resid,
                "turns": abs(float(psi[-1] - psi[0])) / (2 * math.pi),
                "steady_samples": int(np.isfinite(t).sum()),
                "steady_after_s": spec.steady_after, "duration_s": float(ts["t"].iloc[-1]),
                "depth_max_m": float(ts["z"].max()),
                "roll_std_deg": float(np.degrees(s["phi"]).std()),
                "pitch_std_deg": float(np.degrees(s["theta"]).std())})
    sp = steady_spiral(glider, -spec.glide_angle_deg, spec.speed, rudder_deg=spec.rudder_deg,
                       rp2=spec.rp2)
    pred = {"roll_deg": sp.roll_deg, "pitch_deg": sp.pitch_deg, "sideslip_deg": sp.sideslip_deg,
            "speed_m_s": sp.speed, "yaw_rate_deg_s": sp.yaw_rate_deg_s, "radius_m": sp.radius,
            "horizontal_speed_m_s": sp.horizontal_speed, "sink_rate_m_s": sp.sink_rate}
    for k, v in pred.items():
        out[f"predicted_{k}"] = v
    for k, v in pred.items():   # relative errors |measured - predicted| / |predicted| [1]
        short = k.replace("_deg_s", "").replace("_m_s", "").replace("_deg", "").replace("_m", "")
        out[f"relerr_{short}"] = abs(meas[k] - v) / abs(v) if v != 0 else math.nan
    return out
