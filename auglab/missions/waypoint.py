"""Waypoint mission: visit (x, y) waypoints in order, yo-yoing in depth.

``python -m auglab mission=waypoint`` (``auglab/conf/mission/waypoint.yaml``, which brings
the pitch + heading PID as its controller).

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
from dataclasses import dataclass

import numpy as np
import pandas as pd

from auglab.errors import ConfigError
from auglab.events import EventKind, Stop
from auglab.missions.metrics import cross_track
from auglab.missions.specs import Yoyo, check_flag, num, points
from auglab.missions.yoyo import fly_legs, leg_trims
from auglab.model import layout as L

KIND = "waypoint"


@dataclass(kw_only=True)
class Spec(Yoyo):
    """Visit ``waypoints`` [(x, y) m] in order, yo-yoing between min_depth and max_depth.

    A waypoint is reached when the horizontal distance to it is below
    ``arrival_radius`` [m] (checked at every controller sample); the mission ends
    at the last one or after ``max_duration`` [s].  ``start`` is the initial
    (x, y) [m]; ``heading_deg: null`` starts heading to the first waypoint.
    ``current_correction``: at each surfacing estimate the depth-averaged current from
    the GPS fix against the dead reckoning and steer the heading that cancels it
    (``auglab.controllers.guidance``); false: steer the bearing.
    """
    KIND = KIND
    waypoints: list
    arrival_radius: float
    max_duration: float
    current_correction: bool

    def __post_init__(self):
        w = "mission"
        self._check_common(w)
        self._check_band(w)
        self.waypoints = points(f"{w}.waypoints", self.waypoints)
        if not self.waypoints:
            raise ConfigError(f"{w}.waypoints", self.waypoints,
                              "must list at least one (x, y) waypoint [m]")
        self.arrival_radius = num(f"{w}.arrival_radius", self.arrival_radius, lo=0,
                                  lo_open=True)
        self.max_duration = num(f"{w}.max_duration", self.max_duration, lo=0, lo_open=True)
        self.current_correction = check_flag(f"{w}.current_correction", self.current_correction)

    def check(self, glider):
        self._check_band("mission", glider)
        return self.trims(glider)


Waypoint = Spec


def initial_heading_deg(spec) -> float:
    if spec.heading_deg is not None:
        return spec.heading_deg
    (wx, wy), (sx, sy) = spec.waypoints[0], spec.start
    return math.degrees(math.atan2(wy - sy, wx - sx))


class Route:
    """The route's bookkeeping in Python: arrivals (the mission events of the compiled
    guidance, ``auglab.controllers.guidance``) and, when the glider navigates by dead
    reckoning, the GPS fixes at the surfacings and the depth-averaged current estimate."""

    def __init__(self, spec, gd: np.ndarray, navigates: bool):
        self.spec = spec
        self.gd = gd
        self.wps = list(spec.waypoints)
        self.arrivals: list[dict] = []
        self.surfacings: list[dict] = [] if navigates else None
        self.navigates = navigates

    @property
    def k(self) -> int:
        from auglab.controllers import guidance as G
        return int(self.gd[G.G_K])

    def arrived(self, flight) -> None:
        """The guidance reached waypoint k at this sample: record it, aim at the next."""
        from auglab.controllers import guidance as G
        gd, k = self.gd, self.k
        wx, wy = self.wps[k]
        x = flight.x
        row = {"waypoint": k, "x_m": wx, "y_m": wy, "t_arrival_s": flight.t,
               "distance_at_arrival_m": float(gd[G.G_DIST]), "depth_m": float(x[L.IZ])}
        if self.navigates:        # arrival judged on the glider's estimate; truth reported
            row["nav_distance_at_arrival_m"] = row["distance_at_arrival_m"]
            row["distance_at_arrival_m"] = math.hypot(wx - x[4], wy - x[5])
        self.arrivals.append(row)
        flight.event(EventKind.WAYPOINT, f"waypoint {k} ({wx:g}, {wy:g}) m reached at "
                     f"{row['distance_at_arrival_m']:.2f} m (arrival radius "
                     f"{self.spec.arrival_radius:g} m)")
        gd[G.G_K] = k + 1
        flight.set_aux(target_wp=k + 1)
        if k + 1 >= len(self.wps):
            flight.done = "last waypoint reached"

    def surface(self, flight) -> None:
        """A GPS fix at the surfacing: the offset from the plan, the depth-averaged current
        (the fix minus the dead-reckoned position, over the time under water)."""
        from auglab.controllers import guidance as G
        from auglab.environment import depth_averaged_current
        gd = self.gd
        t, x = flight.t, flight.x
        G.navigate(gd, t, np.ascontiguousarray(x))
        fix = np.array(x[L.IB:L.IB + 2], dtype=float)
        planned = np.array(G.position(gd, x))
        dr = np.array([gd[G.G_FIXX] + gd[G.G_DISPX], gd[G.G_FIXY] + gd[G.G_DISPY]])
        T = t - gd[G.G_FIXT]
        if T <= 0:
            return
        dac = depth_averaged_current(gd[[G.G_FIXX, G.G_FIXY]], fix, dr, T)
        off = fix - planned
        self.surfacings.append({
            "t_s": t, "time_under_water_s": T, "planned_x_m": planned[0],
            "planned_y_m": planned[1], "fix_x_m": fix[0], "fix_y_m": fix[1],
            "offset_x_m": off[0], "offset_y_m": off[1], "offset_m": float(np.hypot(*off)),
            "dac_x_m_s": dac[0], "dac_y_m_s": dac[1], "target_wp": self.k})
        flight.event(EventKind.SURFACING,
                     f"GPS fix ({fix[0]:.1f}, {fix[1]:.1f}) m, {np.hypot(*off):.1f} m from the "
                     f"planned ({planned[0]:.1f}, {planned[1]:.1f}) m after {T:.0f} s under "
                     f"water; depth-averaged current ({dac[0]:.4f}, {dac[1]:.4f}) m/s")
        if gd[G.G_CORRECT] != 0.0:
            gd[G.G_DACX], gd[G.G_DACY] = dac
        gd[G.G_FIXX], gd[G.G_FIXY], gd[G.G_FIXT] = fix[0], fix[1], t
        gd[G.G_DISPX] = gd[G.G_DISPY] = 0.0

    def surfacings_table(self) -> pd.DataFrame:
        return pd.DataFrame(self.surfacings, columns=[
            "t_s", "time_under_water_s", "planned_x_m", "planned_y_m", "fix_x_m", "fix_y_m",
            "offset_x_m", "offset_y_m", "offset_m", "dac_x_m_s", "dac_y_m_s", "target_wp"])

    def navigation_summary(self) -> dict:
        tab = self.surfacings_table()
        if not len(tab):
            return {"surfacings": 0}
        return {"surfacings": int(len(tab)),
                "surfacing_offset_mean_m": float(tab["offset_m"].mean()),
                "surfacing_offset_max_m": float(tab["offset_m"].max()),
                "surfacing_offset_last_m": float(tab["offset_m"].iloc[-1]),
                "dac_estimate_x_m_s": float(tab["dac_x_m_s"].iloc[-1]),
                "dac_estimate_y_m_s": float(tab["dac_y_m_s"].iloc[-1]),
                "current_correction": bool(self.spec.current_correction)}


def run(glider, spec, ctl, sink, surroundings=None):
    """Fly the route: the MissionResult with the waypoints (and surfacings) tables."""
    from auglab.controllers import guidance as G
    from auglab.missions.result import result, start
    if not getattr(ctl, "uses_heading_ref", False):
        raise ConfigError("controller.kind", type(ctl).__name__,
                          "a waypoint mission needs a heading controller that follows the "
                          "guidance heading (pid_heading or pid_pitch_heading)")
    trims = spec.check(glider)
    trim_for = leg_trims(glider, spec, surroundings, trims)
    first = trim_for(True, spec.start_depth, spec.max_depth)
    trim_for(False, spec.max_depth, spec.min_depth)
    flight = start(glider, spec, ctl, sink, first, initial_heading_deg(spec), surroundings)
    navigates = bool(spec.current_correction or (surroundings is not None
                                                 and surroundings.has_current))
    u_h = spec.speed * math.cos(math.radians(spec.glide_angle_deg))
    gd = G.new_state(spec.waypoints, spec.arrival_radius, navigate=navigates,
                     correct=spec.current_correction, horizontal_speed=u_h, t0=flight.t,
                     x0=flight.x)
    flight.set_guidance(gd)
    route = Route(spec, gd, navigates)
    flight.on_arrival = route.arrived
    stats = flight.add_accumulator(WaypointStats(spec, route.arrivals))
    flight.set_aux(target_wp=0)
    end = fly_legs(flight, spec, trim_for, t_stop=spec.max_duration,
                   after_climb=route.surface if navigates else None)
    stop = None
    reason = end.reason
    if end.timed_out:
        reason = (f"max_duration {spec.max_duration:g} s reached with waypoint {route.k} of "
                  f"{len(route.wps)} still to reach")
        stop = Stop.TIME_LIMIT
    flight.finish(reason)
    arr, summ = tables_and_summary(flight.stats, stats, spec, route)
    tables = {"waypoints": arr}
    if navigates:
        tables["surfacings"] = route.surfacings_table()
    warnings = [] if summ["all_reached"] or stop is not None else ["not every waypoint was reached"]
    return result(spec, flight, reason, summ, tables, surroundings, stop=stop, warnings=warnings)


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


def tables_and_summary(run, stats: WaypointStats, spec, guid: Route) -> tuple[pd.DataFrame, dict]:
    """The waypoints table and the summary (``run``: the flight's ``RunStats``)."""
    wps, pts = stats.wps, stats.pts
    cols = ["waypoint", "x_m", "y_m", "t_arrival_s", "distance_at_arrival_m", "depth_m"]
    if guid.navigates:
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
    if guid.navigates:
        summ.update(guid.navigation_summary())
    return arr, summ
