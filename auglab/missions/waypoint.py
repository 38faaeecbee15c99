"""Waypoint mission: visit (x, y) waypoints in order, yo-yoing in depth.

Guidance runs at every controller sample, before the controller: the heading
set-point is the bearing to the current waypoint, atan2(dy, dx) (x, y
horizontal, psi measured from +x toward +y, wrapped by the heading PID), and
the target switches to the next waypoint when the horizontal distance is below
``arrival_radius``.  Depth follows the sawtooth (inflections at min/max depth,
new trim and controller reset at each).  The mission ends at the last
waypoint or after ``max_duration`` s.

Reported: arrival times and distances (``tables["waypoints"]``), cross-track
error statistics (distance from the straight line between the previous
waypoint, or the start, and the current one), heading error, path length and
distance made good.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from auglab.missions.metrics import cross_track, path_length
from auglab.missions.sawtooth import yoyo_events


class Guidance:
    """Waypoint switching and the heading set-point (state of one run)."""

    def __init__(self, spec):
        self.wps = list(spec.waypoints)
        self.radius = spec.arrival_radius
        self.k = 0
        self.arrivals: list[dict] = []

    def __call__(self, flight, m) -> None:
        while self.k < len(self.wps):
            wx, wy = self.wps[self.k]
            d = math.hypot(wx - m.x, wy - m.y)
            if d >= self.radius:
                break
            self.arrivals.append({"waypoint": self.k, "x_m": wx, "y_m": wy, "t_arrival_s": m.t,
                                  "distance_at_arrival_m": d, "depth_m": m.depth})
            flight.event("waypoint", f"waypoint {self.k} ({wx:g}, {wy:g}) m reached at "
                         f"{d:.2f} m (arrival radius {self.radius:g} m)")
            self.k += 1
            flight.set_aux(target_wp=self.k)
        if self.k >= len(self.wps):
            flight.stop_reason = "last waypoint reached"
            return
        wx, wy = self.wps[self.k]
        flight.heading_ref = math.atan2(wy - m.y, wx - m.x)


def initial_heading_deg(spec) -> float:
    if spec.heading_deg is not None:
        return spec.heading_deg
    (wx, wy), (sx, sy) = spec.waypoints[0], spec.start
    return math.degrees(math.atan2(wy - sy, wx - sx))


def fly(flight, spec, trims):
    dive, climb = trims
    guid = Guidance(spec)
    flight.guidance = guid
    ev_dive, ev_climb = yoyo_events(spec)
    flight.set_aux(leg=1, target_wp=0)
    flight.set_trim(dive)
    leg = 1
    while flight.stop_reason is None:
        diving = leg % 2 == 1
        ev = flight.fly(spec.max_duration, [ev_dive if diving else ev_climb])
        if flight.stop_reason is not None:
            break
        if ev is None:
            return f"max_duration {spec.max_duration:g} s reached with waypoint {guid.k} " \
                   f"of {len(guid.wps)} still to reach", guid
        nxt = climb if diving else dive
        flight.event("inflection", f"leg {leg} ends at depth {flight.x[6]:.4f} m; new trim "
                     f"glide angle {nxt.glide_angle_deg:g} deg")
        leg += 1
        flight.set_aux(leg=leg)
        flight.set_trim(nxt)
    return flight.stop_reason, guid


def tables_and_summary(ts: pd.DataFrame, spec, guid) -> tuple[pd.DataFrame, dict]:
    t = ts["t"].to_numpy()
    x, y = ts["x"].to_numpy(), ts["y"].to_numpy()
    wps = np.array(spec.waypoints, dtype=float)
    pts = np.vstack([np.array(spec.start, dtype=float)[None, :], wps])   # start, wp0, wp1, ...
    # path length along the output samples, and at each arrival
    seg = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    arr = pd.DataFrame(guid.arrivals, columns=["waypoint", "x_m", "y_m", "t_arrival_s",
                                               "distance_at_arrival_m", "depth_m"])
    arr["path_length_m"] = np.interp(arr["t_arrival_s"], t, seg) if len(arr) else []
    arr["leg_time_s"] = np.diff(np.concatenate([[0.0], arr["t_arrival_s"].to_numpy()]))
    # cross-track error against the route segment being flown
    k = ts["target_wp"].to_numpy()
    flying = np.isfinite(k) & (k < len(wps))
    kk = k[flying].astype(int)
    xte = cross_track(x[flying], y[flying], pts[kk, 0], pts[kk, 1], pts[kk + 1, 0],
                      pts[kk + 1, 1]) if flying.any() else np.array([math.nan])
    route = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
    dmg = float(math.hypot(x[-1] - pts[0, 0], y[-1] - pts[0, 1]))
    summ = {
        "waypoints": int(len(wps)), "waypoints_reached": int(len(arr)),
        "all_reached": bool(len(arr) == len(wps)),
        "duration_s": float(t[-1]),
        "path_length_m": float(path_length(x, y)), "route_length_m": route,
        "distance_made_good_m": dmg,
        "route_completed_m": float(np.sum(np.hypot(*np.diff(pts[:len(arr) + 1], axis=0).T)))
        if len(arr) else 0.0,
        "mean_horizontal_speed_m_s": float(np.mean(np.hypot(ts["x_dot"], ts["y_dot"]))),
        "cross_track_mean_abs_m": float(np.mean(np.abs(xte))),
        "cross_track_rms_m": float(np.sqrt(np.mean(xte ** 2))),
        "cross_track_max_abs_m": float(np.max(np.abs(xte))),
        "arrival_distance_max_m": float(arr["distance_at_arrival_m"].max()) if len(arr)
        else math.nan,
        "depth_min_m": float(ts["z"].min()), "depth_max_m": float(ts["z"].max()),
    }
    return arr, summ
