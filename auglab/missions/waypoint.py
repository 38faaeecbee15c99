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

Navigation in a current (``run_mission(..., environment=)`` with a current, or
``current_correction: true``): under water the glider knows only its dead-reckoned
position (the last GPS fix + the integral of its velocity through the water, R v, sampled
at the controller ticks, trapezoidal; :class:`Navigator`), and gets a GPS fix at each
surfacing (upper inflection; an events row of kind ``surfacing``, a row of
``tables["surfacings"]``).  The fix minus the dead-reckoned position, divided by the time
under water, is the depth-averaged current (``navigation.depth_averaged_current``,
Eriksen et al. 2001; Rudnick et al. 2004).  With ``current_correction`` the glider adds
the latest estimate to its dead reckoning and steers ``navigation.corrected_heading``
(the crab angle that cancels the cross current) at the horizontal speed through water
speed cos(glide_angle); without it, it steers the bearing from its dead-reckoned position
and surfaces displaced by the current x the time under water.  In still water without
correction the true position is used, as in the seed.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from auglab.missions.metrics import cross_track
from auglab.missions.sawtooth import yoyo_events


class Navigator:
    """Dead reckoning, GPS fixes at surfacing, the depth-averaged current (one run's state)."""

    def __init__(self, spec, t0: float, x0: np.ndarray):
        self.correct = bool(spec.current_correction)
        self.u_h = spec.speed * math.cos(math.radians(spec.glide_angle_deg))
        self.fix_xy = np.array(x0[4:6], dtype=float)
        self.fix_t = float(t0)
        self.disp = np.zeros(2)                 # through-water displacement since the fix
        self.t_last = float(t0)
        self.v_last = self._rv(x0)
        self.dac = np.zeros(2)                  # the current estimate in use [m/s]
        self.rows: list[dict] = []

    @staticmethod
    def _rv(x) -> np.ndarray:
        """Horizontal velocity through the water R v [m/s] of state x."""
        from auglab.simulation import derived_outputs
        d = derived_outputs(np.asarray(x, dtype=float)[None, :])
        return np.array([d["x_dot"][0], d["y_dot"][0]])

    def update(self, t: float, x) -> None:
        """Integrate the dead reckoning to time t (trapezoid between ticks)."""
        if t <= self.t_last:
            return
        v = self._rv(x)
        self.disp += 0.5 * (v + self.v_last) * (t - self.t_last)
        self.t_last, self.v_last = float(t), v

    def dead_reckoned(self) -> np.ndarray:
        """The through-water dead-reckoned position [m] (no current)."""
        return self.fix_xy + self.disp

    def position(self) -> np.ndarray:
        """The glider's own estimate of its position [m] (with the current estimate if correcting)."""
        return self.dead_reckoned() + self.dac * (self.t_last - self.fix_t)

    def heading(self, target) -> float:
        pos = self.position()
        if self.correct:
            from auglab.environment import corrected_heading
            return corrected_heading(pos, target, self.dac, self.u_h).heading_rad
        return math.atan2(target[1] - pos[1], target[0] - pos[0])

    def surface(self, flight, target) -> None:
        """A GPS fix at the surfacing: record the offset from the plan, estimate the DAC."""
        from auglab.environment import depth_averaged_current
        t, x = flight.t, flight.x
        self.update(t, x)
        fix = np.array(x[4:6], dtype=float)
        planned = self.position()
        dr = self.dead_reckoned()
        T = t - self.fix_t
        if T <= 0:
            return
        dac = depth_averaged_current(self.fix_xy, fix, dr, T)
        off = fix - planned
        self.rows.append({"t_s": t, "time_under_water_s": T, "planned_x_m": planned[0],
                          "planned_y_m": planned[1], "fix_x_m": fix[0], "fix_y_m": fix[1],
                          "offset_x_m": off[0], "offset_y_m": off[1],
                          "offset_m": float(np.hypot(*off)), "dac_x_m_s": dac[0],
                          "dac_y_m_s": dac[1], "target_wp": target})
        flight.event("surfacing", f"GPS fix ({fix[0]:.1f}, {fix[1]:.1f}) m, {np.hypot(*off):.1f} m "
                     f"from the planned ({planned[0]:.1f}, {planned[1]:.1f}) m after {T:.0f} s under "
                     f"water; depth-averaged current ({dac[0]:.4f}, {dac[1]:.4f}) m/s")
        if self.correct:
            self.dac = dac
        self.fix_xy, self.fix_t, self.disp = fix, float(t), np.zeros(2)

    def table(self) -> pd.DataFrame:
        return pd.DataFrame(self.rows, columns=["t_s", "time_under_water_s", "planned_x_m",
                                                "planned_y_m", "fix_x_m", "fix_y_m", "offset_x_m",
                                                "offset_y_m", "offset_m", "dac_x_m_s", "dac_y_m_s",
                                                "target_wp"])

    def summary(self) -> dict:
        tab = self.table()
        if not len(tab):
            return {"surfacings": 0}
        return {"surfacings": int(len(tab)),
                "surfacing_offset_mean_m": float(tab["offset_m"].mean()),
                "surfacing_offset_max_m": float(tab["offset_m"].max()),
                "surfacing_offset_last_m": float(tab["offset_m"].iloc[-1]),
                "dac_estimate_x_m_s": float(tab["dac_x_m_s"].iloc[-1]),
                "dac_estimate_y_m_s": float(tab["dac_y_m_s"].iloc[-1]),
                "current_correction": self.correct}


class Guidance:
    """Waypoint switching and the heading set-point (state of one run)."""

    def __init__(self, spec, nav: Navigator | None = None):
        self.wps = list(spec.waypoints)
        self.radius = spec.arrival_radius
        self.k = 0
        self.arrivals: list[dict] = []
        self.nav = nav

    def __call__(self, flight, m) -> None:
        nav = self.nav
        if nav is not None:
            nav.update(m.t, m.state)
            px, py = nav.position()
        else:
            px, py = m.x, m.y
        while self.k < len(self.wps):
            wx, wy = self.wps[self.k]
            d = math.hypot(wx - px, wy - py)
            if d >= self.radius:
                break
            row = {"waypoint": self.k, "x_m": wx, "y_m": wy, "t_arrival_s": m.t,
                   "distance_at_arrival_m": d, "depth_m": m.depth}
            if nav is not None:     # arrival judged on the glider's estimate; truth reported
                row["nav_distance_at_arrival_m"] = d
                row["distance_at_arrival_m"] = math.hypot(wx - m.x, wy - m.y)
            self.arrivals.append(row)
            flight.event("waypoint", f"waypoint {self.k} ({wx:g}, {wy:g}) m reached at "
                         f"{row['distance_at_arrival_m']:.2f} m (arrival radius {self.radius:g} m)")
            self.k += 1
            flight.set_aux(target_wp=self.k)
        if self.k >= len(self.wps):
            flight.stop_reason = "last waypoint reached"
            return
        wx, wy = self.wps[self.k]
        if nav is not None:
            flight.heading_ref = nav.heading((wx, wy))
        else:
            flight.heading_ref = math.atan2(wy - m.y, wx - m.x)


def initial_heading_deg(spec) -> float:
    if spec.heading_deg is not None:
        return spec.heading_deg
    (wx, wy), (sx, sy) = spec.waypoints[0], spec.start
    return math.degrees(math.atan2(wy - sy, wx - sx))


def guidance(flight, spec, ocean=None) -> Guidance:
    """The run's Guidance (with a Navigator when it navigates by dead reckoning)."""
    nav = None
    if spec.current_correction or (ocean is not None and ocean.has_current):
        nav = Navigator(spec, flight.t, flight.x)
    return Guidance(spec, nav)


def fly(flight, spec, trim_for, ocean=None, guid: Guidance | None = None):
    """Fly the route; returns (end reason, Guidance).  ``trim_for`` as in ``sawtooth.fly``;
    ``guid``: the run's :func:`guidance` (made here by default)."""
    guid = guidance(flight, spec, ocean) if guid is None else guid
    nav = guid.nav
    flight.guidance = guid
    ev_dive, ev_climb = yoyo_events(spec)
    flight.set_aux(leg=1, target_wp=0)
    flight.altimeter_armed = True
    flight.set_trim(trim_for(True, spec.start_depth, spec.max_depth))
    leg = 1
    while flight.stop_reason is None:
        diving = leg % 2 == 1
        ev = flight.fly(spec.max_duration, [ev_dive if diving else ev_climb])
        if flight.stop_reason is not None:
            break
        alt = flight.take_altimeter()
        if ev is None and alt is None:
            return f"max_duration {spec.max_duration:g} s reached with waypoint {guid.k} " \
                   f"of {len(guid.wps)} still to reach", guid
        z = float(flight.x[6])
        nxt = trim_for(not diving, z, spec.min_depth if diving else spec.max_depth)
        flight.event("inflection", f"leg {leg} ends at depth {z:.4f} m; new trim "
                     f"glide angle {nxt.glide_angle_deg:g} deg")
        if nav is not None and not diving:
            nav.surface(flight, guid.k)
        leg += 1
        flight.altimeter_armed = not diving
        flight.set_aux(leg=leg)
        flight.set_trim(nxt)
    return flight.stop_reason, guid


class WaypointStats:
    """Cross-track error and the path length at each arrival, streamed.

    * cross-track error [m]: at every sample flying toward a waypoint (``target_wp`` finite
      and < the number of waypoints), the signed distance from the route segment
      (previous waypoint, or the start) -> target (``metrics.cross_track``): mean |.|, rms,
      max |.| (NaN when no sample was);
    * ``path_length_m`` of an arrival: the horizontal path length along the output samples
      (cumulative sum of hypot(dx, dy)) linearly interpolated at the arrival time, as
      np.interp over the whole series: held at 0 before the first sample and at the total
      after the last.

    ``arrivals``: the Guidance's list (rows added as waypoints are reached; an arrival is
    recorded before the samples after it are produced).  Memory: the last sample and one
    value per arrival.
    """

    def __init__(self, spec, arrivals: list):
        self.wps = np.array(spec.waypoints, dtype=float)
        self.pts = np.vstack([np.array(spec.start, dtype=float)[None, :], self.wps])
        self.arrivals = arrivals
        self.path_at: list[float] = []       # path length at arrivals[:len(path_at)]
        self.n = 0
        self.last = (math.nan, math.nan, math.nan, 0.0)   # t, x, y, cumulative path
        self.xte_n = 0
        self.xte_abs = self.xte_sq = 0.0
        self.xte_max = -math.inf

    def add(self, block) -> None:
        t = block["t"].to_numpy(dtype=float)
        if t.size == 0:
            return
        x, y = block["x"].to_numpy(dtype=float), block["y"].to_numpy(dtype=float)
        if self.n == 0:
            seg = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
            tl, sl = t, seg
        else:
            t_, x_, y_, s_ = self.last
            xc, yc = np.r_[x_, x], np.r_[y_, y]
            sl = np.cumsum(np.r_[s_, np.hypot(np.diff(xc), np.diff(yc))])  # one running sum
            tl = np.r_[t_, t]
        while len(self.path_at) < len(self.arrivals):
            ta = self.arrivals[len(self.path_at)]["t_arrival_s"]
            if ta > tl[-1]:
                break
            self.path_at.append(float(np.interp(ta, tl, sl)))
        k = block["target_wp"].to_numpy(dtype=float)
        flying = np.isfinite(k) & (k < len(self.wps))
        if flying.any():
            kk = k[flying].astype(int)
            p = self.pts
            xte = cross_track(x[flying], y[flying], p[kk, 0], p[kk, 1], p[kk + 1, 0], p[kk + 1, 1])
            self.xte_n += xte.size
            self.xte_abs += float(np.sum(np.abs(xte)))
            self.xte_sq += float(np.sum(xte ** 2))
            self.xte_max = max(self.xte_max, float(np.max(np.abs(xte))))
        self.n += t.size
        self.last = (float(t[-1]), float(x[-1]), float(y[-1]), float(sl[-1]))

    def rows_held(self) -> int:
        return 0

    def path_lengths(self) -> list[float]:
        """The path length at every arrival (those after the last sample: the total)."""
        return self.path_at + [self.last[3]] * (len(self.arrivals) - len(self.path_at))


def tables_and_summary(run, stats: WaypointStats, spec, guid) -> tuple[pd.DataFrame, dict]:
    """The waypoints table and the summary (``run``: the flight's ``RunStats``)."""
    wps, pts = stats.wps, stats.pts
    cols = ["waypoint", "x_m", "y_m", "t_arrival_s", "distance_at_arrival_m", "depth_m"]
    if guid.nav is not None:
        cols.append("nav_distance_at_arrival_m")
    arr = pd.DataFrame(guid.arrivals, columns=cols)
    arr["path_length_m"] = stats.path_lengths() if len(arr) else []
    arr["leg_time_s"] = np.diff(np.concatenate([[0.0], arr["t_arrival_s"].to_numpy()]))
    n = stats.xte_n
    route = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
    dmg = float(math.hypot(run.x_last - pts[0, 0], run.y_last - pts[0, 1]))
    summ = {
        "waypoints": int(len(wps)), "waypoints_reached": int(len(arr)),
        "all_reached": bool(len(arr) == len(wps)),
        "duration_s": run.t_last,
        "path_length_m": run.path_length, "route_length_m": route,
        "distance_made_good_m": dmg,
        "route_completed_m": float(np.sum(np.hypot(*np.diff(pts[:len(arr) + 1], axis=0).T)))
        if len(arr) else 0.0,
        "mean_horizontal_speed_m_s": run.mean_horizontal_speed,
        "cross_track_mean_abs_m": stats.xte_abs / n if n else math.nan,
        "cross_track_rms_m": math.sqrt(stats.xte_sq / n) if n else math.nan,
        "cross_track_max_abs_m": stats.xte_max if n else math.nan,
        "arrival_distance_max_m": float(arr["distance_at_arrival_m"].max()) if len(arr)
        else math.nan,
        "depth_min_m": run.depth_min, "depth_max_m": run.depth_max,
    }
    if guid.nav is not None:
        summ.update(guid.nav.summary())
    return arr, summ
