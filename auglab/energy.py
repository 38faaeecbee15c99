"""Energy and endurance: buoyancy pump, moving mass, rudder, hotel load, battery.

Models (per glider: ``energy`` section of the glider YAML, defaults in
``conf/energy/default.yaml``):

* Buoyancy pump.  Raising the buoyancy by dV (ballast mass mb falls by dmb,
  dV = -dmb / rho(z)) pushes oil out against the sea pressure p(z):
  E = (p + p_offset) dV / eta_pump.  Letting buoyancy in (mb rising) is done by
  a valve and costs nothing here.  p is the sea (gauge) pressure from gsw at the
  pumping depth, so the pump energy of a dive grows linearly with the pumping
  pressure: the deep-pumping cost of deep gliders.
* Moving mass (pitch/roll).  Mechanical power F.rp_dot, with the drive's force
  F = m_bar (w_p - g_b) (w_p the commanded acceleration, g_b the gravity in body
  axes: (-g sin theta, g sin phi cos theta)); only positive work is drawn,
  divided by eta_mm, plus ``moving_mass_energy_per_m`` per metre of travel.
* Rudder: ``rudder_energy_per_rad`` per radian of fin travel.
* Hotel: constant power over the run.
* Battery: capacity [Wh] less a reserve fraction -> endurance at the run's mean
  power and range at its speed made good.

``energy_summary`` works from a mission's time series (columns t, z, mb and,
when present, x, y, theta, phi, rp1, rp2, wp1, wp2, delta), sampled finely
enough that the ballast and moving mass change linearly between rows (the
mission's dt_out; the actuators are rate-limited).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from auglab.errors import ConfigError


@dataclass(frozen=True)
class EnergyParams:
    """A glider's energy figures (SI; capacity in Wh)."""
    pump_efficiency: float
    pump_pressure_offset_pa: float
    hotel_power_w: float
    battery_capacity_wh: float
    moving_mass_efficiency: float
    moving_mass_energy_per_m: float
    rudder_energy_per_rad: float


def energy_params_from_dict(d: Mapping, where: str = "energy") -> EnergyParams:
    """Validate an ``energy`` section."""
    limits = {"pump_efficiency": (0.0, 1.0, True), "pump_pressure_offset_pa": (-1e6, 1e6, False),
              "hotel_power_w": (0.0, 1e3, False), "battery_capacity_wh": (0.0, 1e6, True),
              "moving_mass_efficiency": (0.0, 1.0, True), "moving_mass_energy_per_m": (0.0, 1e5, False),
              "rudder_energy_per_rad": (0.0, 1e4, False)}
    vals = {}
    for k, (lo, hi, lo_open) in limits.items():
        v = d.get(k)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (lo <= v <= hi) \
                or (lo_open and v == lo):
            br = "(" if lo_open else "["
            raise ConfigError(f"{where}.{k}", v, f"must be a number in {br}{lo:g}, {hi:g}]")
        vals[k] = float(v)
    return EnergyParams(**vals)


def glider_energy(glider, energy_cfg: Mapping | None = None) -> EnergyParams:
    """The glider's EnergyParams (its YAML's ``energy`` section, else ``energy_cfg.gliders``)."""
    from auglab.environment.ocean import glider_section
    return energy_params_from_dict(glider_section(glider, "energy", energy_cfg),
                                   f"glider[{glider.name}].energy")


def pump_energy(delta_volume_m3: float, depth_m: float, efficiency: float, *, latitude: float = 45.0,
                pressure_offset_pa: float = 0.0) -> float:
    """p dV / eta [J] to add ``delta_volume_m3`` of buoyancy at ``depth_m`` (sea pressure from gsw)."""
    from auglab.environment.ocean import pressure_dbar
    p = float(pressure_dbar(depth_m, latitude)) * 1e4 + pressure_offset_pa
    return max(p, 0.0) * delta_volume_m3 / efficiency


def _col(ts, name):
    return ts[name].to_numpy(dtype=float) if name in ts.columns else None


def count_dives(z: np.ndarray, min_prominence: float) -> int:
    """Deep turning points of the depth record that stand ``min_prominence`` [m] below their
    shallower neighbouring turning points (a hysteresis count: a dive is a descent of at least
    ``min_prominence`` followed by an ascent of at least as much, or the end of the record).

    Plain numpy on the turning points only (scipy.signal would cost 0.6 s of import per run).
    """
    z = np.asarray(z, dtype=float)
    if z.size < 3:
        return 0
    zp = np.r_[z, z.min()]  # a run ending at its deepest point counts its dive
    d = np.diff(zp)
    keep = np.flatnonzero(d != 0)
    if keep.size == 0:
        return 0
    s = np.sign(d[keep])
    turns = np.r_[zp[keep[0]], zp[keep[1:][s[1:] != s[:-1]]], zp[-1]]
    dives = 0
    shallow = deep = turns[0]
    descending = False
    for zi in turns[1:]:
        if not descending:
            shallow = min(shallow, zi)
            if zi - shallow >= min_prominence:
                descending, deep = True, zi
        else:
            deep = max(deep, zi)
            if deep - zi >= min_prominence:
                dives += 1
                descending, shallow = False, zi
    return dives


def energy_summary(timeseries, events=None, glider=None, env=None, energy_cfg: Mapping | None = None,
                   params: EnergyParams | None = None) -> dict:
    """Energy use and projected endurance of a run (keys carry their units).

    Parameters
    ----------
    timeseries : DataFrame of the run (``simulate`` / mission columns, see the module doc)
    events : the mission's events table (accepted for the mission API; dives are counted from
        the depth record, which also covers runs without inflection events)
    glider : Glider (m_bar, g, name for the energy figures)
    env : Environment or name (density and latitude for the pump); None: still water
    energy_cfg : the ``energy`` config (``conf/energy/default.yaml``); None loads the default
    params : EnergyParams overriding the glider's
    """
    from auglab.environment import load_environment
    from auglab.environment.ocean import default_energy_config, glider_hull, pressure_dbar, water_column

    from auglab.environment.config import plain
    cfg = dict(plain(energy_cfg)) if energy_cfg is not None else default_energy_config()
    ep = params if params is not None else glider_energy(glider, cfg)
    env = load_environment(env)
    t = _col(timeseries, "t")
    z = _col(timeseries, "z")
    if t is None or z is None or t.size < 2:
        raise ConfigError("timeseries", list(getattr(timeseries, "columns", [])),
                          "needs columns t and z with at least two rows")
    zm = 0.5 * (z[1:] + z[:-1])
    duration = float(t[-1] - t[0])
    # --- buoyancy pump: p dV / eta at the pumping depth
    mb = _col(timeseries, "mb")
    e_pump, v_pumped, zv = 0.0, 0.0, 0.0
    if mb is not None:
        dmb = np.diff(mb)
        out = dmb < 0
        if out.any():
            try:
                rho_ref = glider_hull(glider, cfg).rho_ref
            except ConfigError:
                rho_ref = 1025.0
            wc = water_column(env, float(max(z.max(), 1.0)), rho_default=rho_ref)
            rho = np.interp(zm[out], wc.z, wc.rho)
            dV = -dmb[out] / rho
            p = np.clip(pressure_dbar(np.clip(zm[out], 0.0, None), env.latitude) * 1e4
                        + ep.pump_pressure_offset_pa, 0.0, None)
            e_pump = float(np.sum(p * dV) / ep.pump_efficiency)
            v_pumped = float(dV.sum())
            zv = float(np.sum(zm[out] * dV) / v_pumped)
    # --- moving mass: positive mechanical work / eta + losses per metre of travel
    e_mm = 0.0
    g = glider.g if glider is not None else 9.81
    m_bar = glider.m_bar if glider is not None else 0.0
    th, ph = _col(timeseries, "theta"), _col(timeseries, "phi")
    for k, (rp, wp) in enumerate((("rp1", "wp1"), ("rp2", "wp2"))):
        r = _col(timeseries, rp)
        if r is None:
            continue
        dr = np.diff(r)
        w = _col(timeseries, wp)
        w = np.zeros_like(r) if w is None else w
        if k == 0:
            gb = -g * np.sin(th) if th is not None else np.zeros_like(r)
        else:
            gb = g * np.sin(ph) * np.cos(th) if ph is not None and th is not None else np.zeros_like(r)
        F = m_bar * (w - gb)
        Fm = 0.5 * (F[1:] + F[:-1])
        e_mm += float(np.sum(np.clip(Fm * dr, 0.0, None)) / ep.moving_mass_efficiency
                      + ep.moving_mass_energy_per_m * np.sum(np.abs(dr)))
    # --- rudder
    dl = _col(timeseries, "delta")
    e_rud = float(ep.rudder_energy_per_rad * np.sum(np.abs(np.diff(dl)))) if dl is not None else 0.0
    # --- hotel
    e_hotel = ep.hotel_power_w * duration
    total = e_pump + e_mm + e_rud + e_hotel
    # --- dives, distance made good, projections
    n_dives = count_dives(z, float(cfg.get("dive_min_prominence_m", 5.0)))
    x, y = _col(timeseries, "x"), _col(timeseries, "y")
    dmg = float(math.hypot(x[-1] - x[0], y[-1] - y[0])) if x is not None and y is not None else math.nan
    usable = ep.battery_capacity_wh * 3600.0 * (1.0 - float(cfg.get("battery_reserve_fraction", 0.0)))
    mean_power = total / duration if duration > 0 else math.nan
    endurance_s = usable / mean_power if mean_power > 0 else math.inf
    speed_mg = dmg / duration if duration > 0 else math.nan
    return {
        "energy_total_J": total, "energy_pump_J": e_pump, "energy_moving_mass_J": e_mm,
        "energy_rudder_J": e_rud, "energy_hotel_J": e_hotel,
        "pumped_volume_m3": v_pumped, "pump_depth_mean_m": zv if v_pumped > 0 else math.nan,
        "dives": n_dives, "energy_per_dive_J": total / n_dives if n_dives else math.nan,
        "pump_energy_per_dive_J": e_pump / n_dives if n_dives else math.nan,
        "distance_made_good_m": dmg,
        "energy_per_km_J": total / (dmg / 1e3) if dmg and dmg > 0 else math.nan,
        "mean_power_W": mean_power, "battery_usable_J": usable,
        "endurance_days": endurance_s / 86400.0,
        "range_km": endurance_s * speed_mg / 1e3 if math.isfinite(speed_mg) else math.nan,
        "dives_per_battery": usable / (total / n_dives) if n_dives and total > 0 else math.nan,
    }
