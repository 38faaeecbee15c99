"""Sawtooth (yo-yo) mission: dive to max_depth, climb to min_depth, at a steady glide.

The glider starts in the steady dive (``glide_state`` of the dive trim) at
``start_depth``.  Each leg ends when the depth crosses its limit (a
``LinearEvent``: exact, not sampled); there the new trim (m_b_d, r_p1_d of
``steady_glide`` at -/+ glide_angle_deg) is commanded and the controller is
reset.  The run ends after ``cycles`` legs or after ``duration`` s.

In an ocean (``run_mission(..., environment=)``) the trims track the buoyancy: at each
inflection the coming leg's trim is ``steady_glide`` of the glider with its displaced mass
at the leg's mid-depth (``auglab.missions.ocean.leg_trim``); an altimeter event turns a
dive like max_depth; the seabed, a gridded current's box or time span end the mission.

Leg figures (``tables["legs"]``): the pitch response to the inflection that
started the leg (overshoot and 0.5 deg settling time against the trim pitch),
the glide angle and pitch over the settled part, the glide angle over the middle
half of the leg (``glide_angle_mid_deg``), and the depth at which the
glider actually turned round after the leg's inflection (the extremum of z).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from auglab.missions.metrics import step_figures
from auglab.simulation import LinearEvent

#: pitch settling band [deg] (issue 3: theta settles within 0.5 deg of theta_d)
SETTLE_BAND_DEG = 0.5


def yoyo_events(spec):
    """The depth events of the dive (deeper through max_depth) and the climb (up through min)."""
    return (LinearEvent.depth(spec.max_depth, +1, f"max depth {spec.max_depth:g} m"),
            LinearEvent.depth(spec.min_depth, -1, f"min depth {spec.min_depth:g} m"))


def time_limit(spec, legs: int) -> float:
    """A generous bound on the time ``legs`` legs take (4x the steady-glide time, + 1000 s)."""
    vz = spec.speed * math.sin(math.radians(spec.glide_angle_deg))
    band = spec.max_depth - min(spec.min_depth, spec.start_depth)
    return 4.0 * legs * band / vz + 1000.0


def fly(flight, spec, trim_for):
    """Fly the sawtooth; returns (end reason, {leg: trim}).

    ``trim_for(diving, z_from, z_to)`` gives the trim of a coming leg (the spec's trims in
    still water; in a stratified ocean the trim at the leg's mid-depth, ``ocean.leg_trim``).
    An ``altimeter:`` event ends a dive leg like max_depth; ``seabed:``/``current grid:``
    events end the mission with their name as the reason.
    """
    ev_dive, ev_climb = yoyo_events(spec)
    t_stop = spec.duration if spec.duration is not None else time_limit(spec, spec.cycles)
    flight.set_aux(leg=1)
    trim = trim_for(True, spec.start_depth, spec.max_depth)
    trims = {1: trim}
    flight.altimeter_armed = True
    flight.set_trim(trim)
    leg = 1
    while True:
        diving = leg % 2 == 1
        ev = flight.fly(t_stop, [ev_dive if diving else ev_climb])
        if flight.stop_reason is not None:
            return flight.stop_reason, trims
        alt = flight.take_altimeter()
        if ev is None and alt is None:
            if spec.duration is not None and flight.t >= spec.duration - 1e-9:
                return f"duration {spec.duration:g} s reached", trims
            return (f"time limit {t_stop:.0f} s reached before leg {leg} reached "
                    f"{'max' if diving else 'min'}_depth"), trims
        z = float(flight.x[6])
        nxt = trim_for(not diving, z, spec.min_depth if diving else spec.max_depth)
        where = alt if alt is not None else (
            f"{'max' if diving else 'min'}_depth {spec.max_depth if diving else spec.min_depth:g} m")
        flight.event("inflection", f"leg {leg} ends at depth {z:.4f} m "
                     f"({where}); new trim glide angle "
                     f"{nxt.glide_angle_deg:g} deg, pitch {nxt.pitch_deg:.3f} deg")
        if spec.cycles is not None and leg >= spec.cycles:
            return f"{spec.cycles} legs completed", trims
        leg += 1
        trims[leg] = nxt
        flight.altimeter_armed = not diving
        flight.set_aux(leg=leg)
        flight.set_trim(nxt)


def first_trims(leg_trims: dict, spec_trims):
    """(dive, climb) trims of the first dive and climb legs flown (the spec's when not flown)."""
    dive = leg_trims.get(1, spec_trims[0])
    climb = leg_trims.get(2, spec_trims[1])
    return dive, climb


def leg_table(ts: pd.DataFrame, events: pd.DataFrame, spec, trims: dict) -> pd.DataFrame:
    """One row per leg: times, trim and measured pitch/glide angle, pitch response, turn depth.

    ``trims`` maps each leg to the trim it flew (``fly``'s second result)."""
    infl = events.loc[events["kind"] == "inflection", "t"].to_numpy()
    t_end_run = float(ts["t"].iloc[-1]) if len(ts) else 0.0
    rows = []
    legs = sorted(int(v) for v in ts["leg"].unique() if v > 0)
    t_arr = ts["t"].to_numpy()
    th = np.degrees(ts["theta"].to_numpy())
    ga = np.degrees(ts["glide_angle"].to_numpy())
    z = ts["z"].to_numpy()
    for leg in legs:
        trim = trims[leg]
        t0 = 0.0 if leg == 1 else float(infl[leg - 2])
        t1 = float(infl[leg - 1]) if leg - 1 < len(infl) else t_end_run
        sel = (t_arr >= t0) & (t_arr <= t1)
        over, settle = step_figures(t_arr[sel], th[sel], trim.pitch_deg, SETTLE_BAND_DEG)
        settled = sel & (t_arr >= t0 + (settle if math.isfinite(settle) else math.inf))
        # depth where the glider turned round after this leg's inflection
        if leg - 1 < len(infl) and leg < max(legs):
            t2 = float(infl[leg]) if leg < len(infl) else t_end_run
            after = (t_arr >= t1) & (t_arr <= t2)
            turn = float(z[after].max() if leg % 2 == 1 else z[after].min())
        else:
            turn = math.nan
        limit = spec.max_depth if leg % 2 == 1 else spec.min_depth
        rows.append({
            "leg": leg, "direction": "dive" if leg % 2 == 1 else "climb",
            "t_start_s": t0, "t_end_s": t1,
            "trim_pitch_deg": trim.pitch_deg, "trim_glide_angle_deg": trim.glide_angle_deg,
            "pitch_overshoot_deg": over, "pitch_settling_time_s": settle,
            "pitch_settled_mean_deg": float(th[settled].mean()) if settled.any() else math.nan,
            "pitch_settled_max_error_deg": float(np.abs(th[settled] - trim.pitch_deg).max())
            if settled.any() else math.nan,
            "glide_angle_deg": float(ga[settled].mean()) if settled.any() else math.nan,
            "glide_angle_mid_deg": _middle_mean(ga[sel]),
            "depth_limit_m": limit, "turn_depth_m": turn,
            "turn_depth_error_m": abs(turn - limit) if math.isfinite(turn) else math.nan,
        })
    return pd.DataFrame(rows)


def _middle_mean(a: np.ndarray) -> float:
    """Mean over the middle half of a leg's samples (away from both inflection transients;
    in stratified water the pitch keeps drifting, so it may never settle in the 0.5 deg band)."""
    n = len(a)
    return float(a[n // 4: max(3 * n // 4, n // 4 + 1)].mean()) if n else math.nan


def summary(ts, events, spec, trims, legs: pd.DataFrame) -> dict:
    """The sawtooth's one-row summary (units in the key names)."""
    t = ts["t"].to_numpy()
    hs = np.hypot(ts["x_dot"].to_numpy(), ts["y_dot"].to_numpy())
    dive_legs = legs[legs["direction"] == "dive"]
    climb_legs = legs[legs["direction"] == "climb"]
    first = legs.iloc[1:] if len(legs) > 1 else legs   # leg 1 starts trimmed: no step
    return {
        "legs": int(len(legs)),
        "inflections": int((events["kind"] == "inflection").sum()),
        "duration_s": float(t[-1] - t[0]) if len(t) else 0.0,
        "depth_min_m": float(ts["z"].min()), "depth_max_m": float(ts["z"].max()),
        "mean_horizontal_speed_m_s": float(np.mean(hs)),
        "horizontal_distance_m": float(np.hypot(ts["x"].iloc[-1] - ts["x"].iloc[0],
                                                ts["y"].iloc[-1] - ts["y"].iloc[0])),
        "glide_angle_dive_deg": float(dive_legs["glide_angle_deg"].mean()),
        "glide_angle_climb_deg": float(climb_legs["glide_angle_deg"].mean())
        if len(climb_legs) else math.nan,
        "pitch_overshoot_max_deg": float(first["pitch_overshoot_deg"].max()),
        "pitch_settling_time_max_s": float(first["pitch_settling_time_s"].max()),
        "pitch_settling_time_mean_s": float(first["pitch_settling_time_s"].mean()),
        "turn_depth_error_max_m": float(legs["turn_depth_error_m"].max()),
        "turn_depth_deepest_m": float(legs["turn_depth_m"].max()),
        "turn_depth_shallowest_m": float(legs["turn_depth_m"].min()),
        "trim_pitch_dive_deg": trims[0].pitch_deg, "trim_pitch_climb_deg": trims[1].pitch_deg,
        "trim_rp1_dive_m": trims[0].rp1, "trim_mb_dive_kg": trims[0].mb,
    }
