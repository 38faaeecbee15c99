"""Replay: fly the 6-DOF model with a real glider's logged actuators through its logged water.

``replay(glider, data)`` integrates the compiled Graver (2005) model (``auglab.simulation.Plant``)
forced by the logged battery position, pumped volume and fin of a flight record
(``auglab.read_flight_data``), through the density profile its CTD measured, from the
logged state at the first replayed sample, and returns the modelled flight on the data's
time base beside the observations.

Forcing (the glider's ``sensors`` section maps sensors to model states,
``auglab.glider.SensorRelations``):

* moving mass r_p1 = battpos_offset + battpos_scale x battpos.  The model is driven by the
  mass's acceleration w_p1, so r_p1(t) is made the C1 curve through the samples whose
  slopes are the monotone (PCHIP) derivatives there: each sample interval is split in two
  halves of constant acceleration chosen to reach the next sample's position and slope
  exactly (no drift, no overshoot beyond the PCHIP slopes);
* pumped volume: the buoyancy engine moves sea water at r_b (a Slocum's nose), carried as
  the ballast mass m_b(t) = glider.m_b - rho_ref x pumped_scale x pumped, driven at the
  constant rate between samples (m_b piecewise linear, exact at the samples);
* fin: the rudder angle delta = fin_scale x fin, at the constant rate between samples.

Actuator delays (the glider file's ``sensors.battpos_delay_s`` and ``pumped_delay_s``, or an
explicit ``ActuatorDelays``; fitted by ``auglab.calibrate`` as ``battpos_delay`` and
``pumped_delay``): the moving mass and the pumped volume act on the vehicle as the logged
values did ``delay`` seconds earlier, x_model(t) = x_logged(t - delay) (linear interpolation;
the first sample held before the record).  On the sample Slocums the logged m_battpos and
m_ballast_pumped lead the vehicle's response by 1-5 s, less than one 4.5 s engineering cycle:
the effective delay lumps the cycle's time stamping of the sensors and the drives' own
response.  Zero (the default) replays the logs as they are.

Water: the displaced mass m(z) = rho(z) V_hull(z) of each leg (dive or climb) is built from
that leg's own CTD samples (median density and temperature in ``dz`` bins of depth,
``auglab.environment`` with the glider's hull compressibility and thermal expansion); the
table is swapped at the leg boundaries.  No current is modelled: the model's w is the
vertical velocity through the water, the observed w includes the water's own vertical
motion (the residual's floor).

Initial state at the first replayed sample: the logged depth and attitude (roll, pitch,
heading), body rates from the logged angles' rates, and the steady-flight velocity at the
logged pitch (angle of attack of ``auglab.steady_flight``) scaled to the logged vertical
velocity (where the glide is too flat to tell, at an inflection, the nearest earlier such
estimate: the glider keeps its speed through the turn); moving mass, ballast and rudder at
their logged positions.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from auglab.errors import ConfigError, SimulationError
from auglab.glider import MAX_SENSOR_DELAY_S
from auglab.model import layout as L
from auglab.steady_flight import angle_of_attack, ballast_mass
from auglab.validation import number

#: quantities with a modelled and an observed column (``<q>`` and ``<q>_obs``)
COMPARED = ("depth", "pitch_deg", "roll_deg", "heading_deg", "w")
#: modelled-only columns
MODELLED = ("speed", "alpha_deg")
REPLAY_UNITS = {"t": "s", "depth": "m", "pitch_deg": "deg", "roll_deg": "deg", "heading_deg": "deg",
                "w": "m/s", "speed": "m/s", "alpha_deg": "deg", "rp1": "m", "mb": "kg",
                "delta_deg": "deg"}


# --------------------------------------------------------------------------- forcing
@dataclass(frozen=True)
class ActuatorDelays:
    """Effective delays [s] between the logged actuator sensors and their action on the
    vehicle: the model's moving mass at t is at the logged battery position of t - ``battpos``,
    its pumped volume the logged one of t - ``pumped`` (see the module docstring)."""
    battpos: float = 0.0
    pumped: float = 0.0

    def __post_init__(self):
        for name in ("battpos", "pumped"):
            number(getattr(self, name), f"delays.{name}", lo=-MAX_SENSOR_DELAY_S,
                   hi=MAX_SENSOR_DELAY_S, unit="s")

    @classmethod
    def of(cls, glider) -> "ActuatorDelays":
        """The delays of a glider file (``sensors.battpos_delay_s``, ``pumped_delay_s``)."""
        sr = glider.sensor_relations
        return cls(battpos=sr.battpos_delay_s, pumped=sr.pumped_delay_s)


def delayed(t: np.ndarray, x: np.ndarray, delay: float) -> np.ndarray:
    """x(t - delay) by linear interpolation of the samples (t, x); the end samples are held."""
    if delay == 0.0:
        return np.asarray(x, dtype=float)
    return np.interp(t - delay, t, x)


@dataclass(frozen=True)
class Forcing:
    """The logged actuators as model states at the samples (SI)."""
    t: np.ndarray        # [s]
    rp1: np.ndarray      # [m]
    rp1_dot: np.ndarray  # [m/s] PCHIP slopes
    mb: np.ndarray       # [kg]
    delta: np.ndarray    # [rad]


def actuator_forcing(glider, data, delays: ActuatorDelays | None = None) -> Forcing:
    """The model's actuator states at the data's samples (``Forcing``), the battery and the
    pump ``delays`` [s] after their logged values."""
    from scipy.interpolate import PchipInterpolator

    delays = delays if delays is not None else ActuatorDelays.of(glider)
    sr = glider.sensor_relations
    t = data["t"].to_numpy(dtype=float)
    battpos = data["battpos"].to_numpy(dtype=float)
    pumped = data["pumped"].to_numpy(dtype=float)
    if np.all(np.isfinite(battpos)) and np.all(np.isfinite(pumped)):
        battpos, pumped = delayed(t, battpos, delays.battpos), delayed(t, pumped, delays.pumped)
    rp1 = sr.battpos_offset + sr.battpos_scale * battpos
    mb = ballast_mass(glider, pumped)
    delta = sr.fin_scale * data["fin"].to_numpy(dtype=float)
    for name, arr in (("battpos", rp1), ("pumped", mb), ("fin", delta)):
        if not np.all(np.isfinite(arr)):
            i = int(np.flatnonzero(~np.isfinite(arr))[0])
            raise ConfigError(f"data.{name}", f"row {i}", "the logged actuators must be finite")
    if np.min(mb) <= 1e-6:
        raise ConfigError(f"glider[{glider.name}].mass.m_b", glider.m_b,
                          f"too small for the logged pumped volume (m_b would reach {np.min(mb):.4g} kg); "
                          "it must exceed rho_ref x the largest pumped volume")
    slope = PchipInterpolator(t, rp1).derivative()(t) if t.size > 2 else np.gradient(rp1, t)
    return Forcing(t=t, rp1=rp1, rp1_dot=np.asarray(slope, dtype=float), mb=mb, delta=delta)


def half_interval_accelerations(x0, v0, x1, v1, h):
    """Two constant accelerations (first half, second half of an interval of length h) that
    take a point from (x0, v0) to (x1, v1) exactly."""
    S = 2.0 * (v1 - v0) / h                       # a1 + a2
    T = 8.0 * (x1 - x0 - v0 * h) / (h * h)        # 3 a1 + a2
    a1 = 0.5 * (T - S)
    return a1, S - a1


# --------------------------------------------------------------------------- water
def leg_mass_table(glider, data, rows, *, dz: float = 0.5):
    """The displaced-mass table (z [m], m [kg]) of the CTD samples ``rows`` of ``data``
    (median in-situ density and temperature in ``dz`` depth bins), with the glider's hull."""
    from auglab.environment import displaced_mass_table
    from auglab.environment.config import Environment, StratificationConfig

    sub = data.iloc[rows]
    z = sub["depth"].to_numpy()
    ok = np.isfinite(z) & np.isfinite(sub["density"].to_numpy()) & np.isfinite(sub["temperature"].to_numpy())
    if ok.sum() < 2:
        raise ConfigError("data.density", int(ok.sum()), "a leg needs at least two CTD samples")
    z = z[ok]
    rho = sub["density"].to_numpy()[ok]
    T = sub["temperature"].to_numpy()[ok]
    k = np.floor(np.maximum(z, 0.0) / dz).astype(int)
    ks = np.unique(k)
    zc = (ks + 0.5) * dz
    rho_b = np.array([np.median(rho[k == j]) for j in ks])
    T_b = np.array([np.median(T[k == j]) for j in ks])
    if zc.size == 1:
        zc, rho_b, T_b = np.r_[zc, zc + dz], np.r_[rho_b, rho_b], np.r_[T_b, T_b]
    lat = float(np.nanmedian(data["lat"])) if "lat" in data else 45.0
    env = Environment(name="logged", stratification=StratificationConfig(
        kind="table", rho=tuple(rho_b), z=tuple(zc), T=tuple(T_b), dz=dz, z_max=float(zc[-1] + 10 * dz)),
        latitude=lat, hull_effects=True)
    return displaced_mass_table(env, glider)


def _legs(data, idx: np.ndarray) -> list[np.ndarray]:
    """Split consecutive row indices into legs (changes of yo or phase)."""
    key = data["yo"].to_numpy()[idx].astype(np.int64) * 4 + pd.Categorical(
        data["phase"].to_numpy()[idx], categories=["surface", "dive", "climb"]).codes
    cuts = np.flatnonzero(np.diff(key) != 0) + 1
    return np.split(idx, cuts)


# --------------------------------------------------------------------------- initial state
def _speed_estimate(glider, data, i0: int, window: float = 60.0) -> float:
    """Speed through the water [m/s] at row i0 from the logged w and pitch, V = -w / sin(theta
    - alpha) with the steady angle of attack; where the glide is too flat to tell (|sin| < 0.2,
    e.g. at an inflection) the nearest earlier estimate within ``window`` seconds (the glider
    keeps its momentum through the turn), else the nearest later one, else 0.1 m/s."""

    t = data["t"].to_numpy()
    sel = np.flatnonzero(np.abs(t - t[i0]) <= window)
    theta = data["pitch"].to_numpy()[sel]
    alpha = angle_of_attack(glider, theta)
    s = np.sin(theta - np.where(np.isfinite(alpha), alpha, 0.0))
    V = -data["w"].to_numpy()[sel] / np.where(np.abs(s) >= 0.2, s, np.nan)
    ok = np.isfinite(V) & (V > 0.02) & (V < 1.5) & np.isfinite(alpha)
    if ok[sel == i0].any():
        return float(V[sel == i0][0])
    before = ok & (sel < i0)
    if before.any():
        return float(V[np.flatnonzero(before)[-1]])
    after = ok & (sel > i0)
    return float(V[np.flatnonzero(after)[0]]) if after.any() else 0.1


def initial_state_from_data(glider, data, i0: int, forcing: Forcing) -> np.ndarray:
    """The model state at row ``i0`` of the data (see the module docstring)."""
    from auglab.state import initial_state

    row = data.iloc[i0]
    theta, phi, psi = float(row["pitch"]), float(row["roll"]), float(row["heading"])
    alpha = float(angle_of_attack(glider, np.array([theta]))[0])
    if not math.isfinite(alpha):
        alpha = 0.0
    V = _speed_estimate(glider, data, i0)
    # body rates from the logged Euler angles' rates (ZYX): Omega = W(phi, theta) (phi', theta', psi')
    t = data["t"].to_numpy()
    j0, j1 = max(i0 - 1, 0), min(i0 + 1, len(data) - 1)
    dt = t[j1] - t[j0]
    ang = data[["roll", "pitch", "heading"]].to_numpy()
    d = np.array([ang[j1, 0] - ang[j0, 0], ang[j1, 1] - ang[j0, 1],
                  (ang[j1, 2] - ang[j0, 2] + math.pi) % (2 * math.pi) - math.pi]) / dt if dt > 0 else np.zeros(3)
    pd_, td, sd = d
    omega = (pd_ - sd * math.sin(theta),
             td * math.cos(phi) + sd * math.cos(theta) * math.sin(phi),
             -td * math.sin(phi) + sd * math.cos(theta) * math.cos(phi))
    return initial_state(glider, position=(0.0, 0.0, float(row["depth"])),
                         attitude_deg=(math.degrees(phi), math.degrees(theta), math.degrees(psi)),
                         velocity=(V * math.cos(alpha), 0.0, V * math.sin(alpha)), omega=omega,
                         rp=(forcing.rp1[i0], glider.r_p[1], glider.r_p[2]),
                         rp_dot=(forcing.rp1_dot[i0], 0.0, 0.0), mb=forcing.mb[i0],
                         delta_deg=math.degrees(forcing.delta[i0]))


# --------------------------------------------------------------------------- flying
def fly_block(glider, data, idx: np.ndarray, forcing: Forcing, *, rtol: float = 1e-7,
              atol: float = 1e-9, dz: float = 0.5) -> np.ndarray:
    """States (len(idx), NX) of the model flown over the consecutive rows ``idx``."""
    from auglab.model.params import pack
    from auglab.simulation import Plant

    legs = _legs(data, idx)
    tables = [leg_mass_table(glider, data, leg, dz=dz) for leg in legs]
    t = forcing.t[idx] - forcing.t[idx[0]]
    x0 = initial_state_from_data(glider, data, int(idx[0]), forcing)
    plant = Plant(glider, x0, dt_out=1e12, rtol=rtol, atol=atol, mass_table=tables[0], buffer_rows=8)
    ps = [plant.p] + [pack(glider, mass_table=tb) for tb in tables[1:]]
    leg_of = np.concatenate([np.full(leg.size, k) for k, leg in enumerate(legs)])
    X = np.empty((idx.size, L.NX))
    X[0] = plant.x
    u = np.zeros(L.NU)
    rp1, rp1d = forcing.rp1[idx], forcing.rp1_dot[idx]
    mb, delta = forcing.mb[idx], forcing.delta[idx]
    n = idx.size
    try:
        for k in range(n - 1):
            if leg_of[k + 1] != leg_of[k]:
                plant.p = ps[leg_of[k + 1]]
            h = t[k + 1] - t[k]
            x = plant.x
            a1, a2 = half_interval_accelerations(x[L.IRP], x[L.IRPD], rp1[k + 1], rp1d[k + 1], h)
            u[L.MB_DOT] = (mb[k + 1] - x[L.MB]) / h
            u[L.DELTA_DOT] = (delta[k + 1] - x[L.DELTA]) / h
            u[0] = a1
            plant.advance(t[k] + 0.5 * h, u)
            u[0] = a2
            plant.advance(t[k + 1], u)
            X[k + 1] = plant.x
    except SimulationError as exc:
        X[k + 1:] = np.nan
        raise SimulationError(f"replay of rows {idx[0]}..{idx[-1]} failed at t = {t[k]:.1f} s: {exc}") from exc
    return X


def replay_blocks(data, rows=None) -> list[np.ndarray]:
    """The runs of consecutive row indices to replay: ``rows`` (a boolean mask or indices;
    default all rows) without the surface rows, split where they are not consecutive."""
    n = len(data)
    if rows is None:
        sel = np.ones(n, dtype=bool)
    else:
        arr = np.asarray(rows)
        if arr.dtype == bool:
            if arr.shape != (n,):
                raise ConfigError("rows", arr.shape, f"a boolean mask must have one entry per row ({n})")
            sel = arr.copy()
        else:
            sel = np.zeros(n, dtype=bool)
            sel[arr.astype(int)] = True
    sel &= data["phase"].to_numpy() != "surface"
    idx = np.flatnonzero(sel)
    if idx.size == 0:
        return []
    cuts = np.flatnonzero(np.diff(idx) != 1) + 1
    return [b for b in np.split(idx, cuts) if b.size >= 3]


def replay(glider, data, *, rows=None, rtol: float = 1e-7, atol: float = 1e-9,
           dz: float = 0.5, delays: ActuatorDelays | None = None) -> pd.DataFrame:
    """Fly the model forced by the logged actuators and return it beside the observations.

    Parameters
    ----------
    glider : Glider (``auglab.load_glider``; e.g. ``slocum_g2_shallow`` or a calibrated file)
    data : flight record (``auglab.read_flight_data``)
    rows : boolean mask or row indices to replay (default: all); surface rows are never
        flown, and each run of consecutive rows is replayed from its own logged first state
    rtol, atol : integrator tolerances
    dz : depth bins of the logged density profile [m]
    delays : ``ActuatorDelays`` [s] of the moving mass and the pump after their logged
        values (default: the glider's ``sensors.battpos_delay_s`` / ``pumped_delay_s``, zero
        unless given; ``auglab.calibrate`` fits them as ``battpos_delay``, ``pumped_delay``
        and writes them there)

    Returns
    -------
    pandas.DataFrame on the data's index with ``t``, ``time``, ``yo``, ``phase``, the
    modelled ``depth`` [m], ``pitch_deg``, ``roll_deg``, ``heading_deg`` [deg], ``w``
    [m/s, down], ``speed`` [m/s through the water], ``alpha_deg`` [deg] and the observed
    ``<q>_obs`` of the first five; the model's forcing ``rp1`` [m], ``mb`` [kg],
    ``delta_deg``; ``replayed`` (bool).  Rows not replayed hold NaN model values.
    ``df.attrs["units"]`` lists the units.
    """
    from auglab.flightdata.columns import check_flight_table

    check_flight_table(data)
    forcing = actuator_forcing(glider, data, delays)
    n = len(data)
    X = np.full((n, L.NX), np.nan)
    for idx in replay_blocks(data, rows):
        X[idx] = fly_block(glider, data, idx, forcing, rtol=rtol, atol=atol, dz=dz)
    return replay_table(data, X, forcing)


def replay_table(data, X: np.ndarray, forcing: Forcing) -> pd.DataFrame:
    """The replay DataFrame from model states X (n, NX) on the data's rows (NaN: not flown)."""
    from auglab.state import derived_outputs

    done = np.all(np.isfinite(X), axis=1)
    der = {k: np.full(len(data), np.nan) for k in ("phi", "theta", "psi", "alpha", "speed", "z_dot")}
    if done.any():
        d = derived_outputs(X[done])
        for k in der:
            der[k][done] = d[k]
    deg = np.degrees
    out = pd.DataFrame({
        "t": data["t"].to_numpy(), "time": data["time"] if "time" in data else np.nan,
        "yo": data["yo"].to_numpy(), "phase": data["phase"].to_numpy(), "replayed": done,
        "depth": X[:, L.IB + 2], "depth_obs": data["depth"].to_numpy(),
        "pitch_deg": deg(der["theta"]), "pitch_deg_obs": deg(data["pitch"].to_numpy()),
        "roll_deg": deg(der["phi"]), "roll_deg_obs": deg(data["roll"].to_numpy()),
        "heading_deg": np.mod(deg(der["psi"]), 360.0), "heading_deg_obs": np.mod(deg(data["heading"].to_numpy()), 360.0),
        "w": der["z_dot"], "w_obs": data["w"].to_numpy(),
        "speed": der["speed"], "alpha_deg": deg(der["alpha"]),
        "rp1": forcing.rp1, "mb": forcing.mb, "delta_deg": deg(forcing.delta),
    }, index=data.index)
    out.attrs["units"] = dict(REPLAY_UNITS, **{f"{q}_obs": REPLAY_UNITS[q] for q in COMPARED})
    out.attrs.update({k: v for k, v in data.attrs.items() if k in ("files", "glider", "t0")})
    return out
