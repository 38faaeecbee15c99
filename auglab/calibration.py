"""Calibrating a glider on its own dives: least squares on the compiled 6-DOF model.

``calibrate(glider, data, fit=[...], mask=...)`` adjusts the named coefficients of a glider
(``FIT_PARAMETERS``) so that the replay of its logged actuators (``auglab.replay``) matches
the observed vertical velocity *and* pitch on the rows ``mask``:

    minimise  sum_i [(w_i - w_obs,i) / sigma_w]^2 + [(theta_i - theta_obs,i) / sigma_theta]^2

with ``scipy.optimize.least_squares`` (trust-region reflective, bounds from physics: the pitch
inertia J2 at least the hull's added inertia, ``hull_added_pitch_inertia``), the
Jacobian by forward differences of whole replays.  The coefficients' standard errors come
from the Jacobian at the optimum, cov = s^2 (J^T J)^-1 with s^2 = 2 cost / (m - n): they
assume independent residuals, and the residuals of flight data are correlated over tens
of seconds (water motion, turbulence), so they are lower bounds of the true uncertainty.

Besides the glider's coefficients, the 6-DOF fit can name the replay's actuator delays
(``DELAY_PARAMETERS``: ``battpos_delay``, ``pumped_delay`` [s], ``auglab.flight_replay.
ActuatorDelays``): the moving mass and the pump act as their logged values did that long
before.  They belong to the glider file's ``sensors:`` section (``battpos_delay_s``,
``pumped_delay_s``: how its logged sensors relate to the model), so the fitted glider carries
them, with a provenance line, and ``auglab.replay(result.glider, data)`` flies with them.

``model="steady"`` fits the steady-state model with the *measured* pitch as input instead
(``auglab.steady_flight``: gliderflight's method, Merckelbach et al. 2019) on the vertical
velocity alone, on the same data and mask, so the two can be compared.

The result carries the fitted glider (``.glider``; ``.write_glider(path)`` writes it as a
glider YAML whose provenance names the files, the time range and the mask), the
coefficient table (``.table``) and the residuals (``.residuals``).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pandas as pd

from auglab.errors import ConfigError


# --------------------------------------------------------------------------- parameters
@dataclass(frozen=True)
class FitParameter:
    """A coefficient calibration can adjust: how to read and set it on a Glider."""
    name: str
    unit: str
    path: str                       # where it lives in the glider file
    scale: float                    # typical size of a change (the optimiser's unit)
    bounds: tuple[float, float]     # physical bounds of the value
    get: Callable
    set: Callable
    steady: bool = True             # does the steady-state model depend on it?
    display: tuple[str, float] = ("", 1.0)   # (unit, factor) for reports
    offset: bool = False            # reported (and bounded) as a change from the start value
    floor: Callable | None = None   # a physical lower bound that depends on the glider (or None)

    def bounds_for(self, glider) -> tuple[float, float]:
        """The physical bounds of the value on ``glider`` (``bounds``, raised to ``floor``)."""
        lo, hi = self.bounds
        return (max(lo, float(self.floor(glider))), hi) if self.floor is not None else (lo, hi)


def _hydro(key):
    return (lambda g: getattr(g.hydro, key),
            lambda g, v: g.replace(hydro=dataclasses.replace(g.hydro, **{key: v})))


def _vec(attr, i):
    def set_(g, v):
        vec = list(getattr(g, attr))
        vec[i] = v
        return g.replace(**{attr: tuple(vec)})
    return (lambda g: getattr(g, attr)[i]), set_


def _hull(key):
    from auglab.environment.water_column import glider_section

    def get(g):
        return float(glider_section(g, "hull")[key])

    def set_(g, v):
        h = dict(glider_section(g, "hull"))
        h[key] = float(v)
        return g.replace(hull=h)
    return get, set_


def _battpos_offset():
    """r_p1 at the sensor's zero: moves the moving mass's rest position and its travel with it."""
    def get(g):
        return g.sensor_relations.battpos_offset

    def set_(g, v):
        d = float(v) - g.sensor_relations.battpos_offset
        s = dict(g.sensors)
        s["battpos_offset"] = float(v)
        a = g.actuators
        act = dataclasses.replace(a, rp1_range=(a.rp1_range[0] + d, a.rp1_range[1] + d))
        return g.replace(sensors=s, actuators=act, r_p=(g.r_p[0] + d, g.r_p[1], g.r_p[2]))
    return get, set_


def hull_added_pitch_inertia(glider) -> float:
    """The added pitch inertia of the glider's hull [kg m^2]: by strip theory each section of
    the cylinder (radius r) carries the added mass of its 2-D circle, rho pi r^2 per metre
    (Newman 1977, Marine Hydrodynamics, sec. 4.13, 7.7), J_f2 = rho pi r^2 L^3 / 12 over the
    hull's length L, times Lamb's end correction k' of the prolate spheroid of the same
    fineness (Lamb 1932, sec. 373; ``auglab.design.geometry.lamb_k_factors``).  J2 = J_h2 + J_f2
    with the hull's own J_h2 > 0 is at least this: the floor of the fitted J2."""
    from auglab.design.geometry import lamb_k_factors
    r, L = glider.radius, glider.length
    k = lamb_k_factors(0.5 * L, r)
    return float(k.k_prime * _rho_ref(glider) * math.pi * r * r * L ** 3 / 12.0)


def _rho_ref(g):
    from auglab.environment.water_column import glider_hull
    return glider_hull(g).rho_ref


def _volume():
    # the displaced volume at rho_ref, 0 dbar, T_ref and 0 pumped: V = m / rho_ref
    return (lambda g: g.m / _rho_ref(g)), (lambda g, v: g.replace(m=v * _rho_ref(g)))


FIT_PARAMETERS: dict[str, FitParameter] = {p.name: p for p in (
    FitParameter("volume_offset", "m^3", "mass.m", 1e-4, (-2e-3, 2e-3), *_volume(),
                 display=("cc", 1e6), offset=True),
    FitParameter("K_D0", "kg/m", "hydrodynamics.K_D0", 1.0, (1e-3, 100.0), *_hydro("K_D0")),
    FitParameter("K_D", "kg/m/rad^2", "hydrodynamics.K_D", 50.0, (0.0, 5000.0), *_hydro("K_D")),
    FitParameter("K_L", "kg/m/rad", "hydrodynamics.K_L", 30.0, (1.0, 3000.0), *_hydro("K_L")),
    FitParameter("K_M", "kg/rad", "hydrodynamics.K_M", 20.0, (-1000.0, 1000.0), *_hydro("K_M"),
                 steady=False),
    FitParameter("K_q2", "kg s/rad", "hydrodynamics.K_q2", 20.0, (-1000.0, 0.0), *_hydro("K_q2"),
                 steady=False),
    FitParameter("rp3", "m", "positions.r_p[2]", 0.005, (0.0, 0.3), *_vec("r_p", 2), steady=False),
    FitParameter("rb1", "m", "positions.r_b[0]", 0.05, (-1.0, 1.0), *_vec("r_b", 0), steady=False),
    FitParameter("rp2", "m", "positions.r_p[1]", 0.001, (-0.05, 0.05), *_vec("r_p", 1), steady=False),
    FitParameter("rp1_offset", "m", "sensors.battpos_offset", 0.002, (-0.2, 0.2),
                 *_battpos_offset(), steady=False),
    FitParameter("J2", "kg m^2", "mass.J[1]", 2.0, (0.1, 200.0), *_vec("J", 1), steady=False,
                 floor=hull_added_pitch_inertia),
    FitParameter("compressibility", "1/dbar", "hull.compressibility_per_dbar", 1e-6, (0.0, 1e-4),
                 *_hull("compressibility_per_dbar")),
    FitParameter("thermal_expansion", "1/degC", "hull.thermal_expansion_per_degC", 1e-5,
                 (-1e-3, 1e-3), *_hull("thermal_expansion_per_degC")),
)}

def _sensor(key):
    return ((lambda g: getattr(g.sensor_relations, key)),
            (lambda g, v: g.replace(sensors={**dict(g.sensors), key: float(v)})))


#: the replay's actuator delays [s]: the glider file's ``sensors.battpos_delay_s`` and
#: ``pumped_delay_s`` (auglab.glider.SensorRelations; the replay's ActuatorDelays.of(glider))
DELAY_PARAMETERS: dict[str, FitParameter] = {p.name: p for p in (
    FitParameter("battpos_delay", "s", "sensors.battpos_delay_s", 1.0, (-10.0, 10.0),
                 *_sensor("battpos_delay_s"), steady=False),
    FitParameter("pumped_delay", "s", "sensors.pumped_delay_s", 1.0, (-10.0, 10.0),
                 *_sensor("pumped_delay_s"), steady=False),
)}
ALL_PARAMETERS = {**FIT_PARAMETERS, **DELAY_PARAMETERS}

#: the 6-DOF fit's default coefficients: buoyancy, drag, lift, the pitch stiffness (rp3, rb1,
#: the battery's zero), the pitch inertia and damping (J2, K_q2: they shape the transients at
#: the inflections) and the actuator delays
DEFAULT_FIT = ("volume_offset", "K_D0", "K_D", "K_L", "rp3", "rb1", "compressibility", "rp1_offset",
               "J2", "K_q2", "battpos_delay", "pumped_delay")
STEADY_DEFAULT_FIT = ("volume_offset", "K_D0", "K_D", "compressibility")
MODELS = ("6dof", "steady")


def check_fit(fit, model: str) -> list[str]:
    """Validated list of parameter names for ``model``."""
    if model not in MODELS:
        raise ConfigError("model", model, f"must be one of {list(MODELS)}")
    if isinstance(fit, str) or not hasattr(fit, "__iter__"):
        raise ConfigError("fit", fit, f"must be a list of names from {sorted(ALL_PARAMETERS)}")
    fit = list(fit)
    if not fit:
        raise ConfigError("fit", fit, "name at least one coefficient")
    for name in fit:
        if name not in ALL_PARAMETERS:
            raise ConfigError("fit", name, f"unknown coefficient; known: {sorted(ALL_PARAMETERS)}")
        if model == "steady" and not ALL_PARAMETERS[name].steady:
            ok = sorted(k for k, p in FIT_PARAMETERS.items() if p.steady)
            raise ConfigError("fit", name, f"the steady-state model does not depend on it; "
                              f"it can fit {ok}")
    if len(set(fit)) != len(fit):
        raise ConfigError("fit", fit, "each coefficient at most once")
    return fit


def apply(glider, values: dict):
    """The glider with the coefficients ``{name: value}`` set (validated)."""
    for name, v in values.items():
        glider = ALL_PARAMETERS[name].set(glider, float(v))
    return glider


def read(glider, names) -> dict:
    """``{name: value}`` of the coefficients of a glider."""
    return {n: float(ALL_PARAMETERS[n].get(glider)) for n in names}


# --------------------------------------------------------------------------- masks
def row_mask(data, mask=None) -> tuple[np.ndarray, str]:
    """Boolean rows and a description from ``mask``: None (every non-surface row), a boolean
    array, or a mapping with any of ``yos`` (list of yo numbers), ``phases`` (dive/climb),
    ``min_depth`` / ``max_depth`` [m], ``t_min`` / ``t_max`` [s since the record's start],
    ``after_surface`` / ``before_surface`` [s]: leave out the rows this soon after / before a
    surface stay (a Slocum deflates its air bladder as it leaves the surface and starts its
    surfacing manoeuvre - battery forward, bladder inflating - as it arrives: buoyancy and
    trim the model does not carry)."""
    n = len(data)
    base = data["phase"].to_numpy() != "surface"
    if mask is None:
        return base, "every underwater row"
    if isinstance(mask, dict):
        known = {"yos", "phases", "min_depth", "max_depth", "t_min", "t_max", "after_surface",
                 "before_surface"}
        for k in mask:
            if k not in known:
                raise ConfigError(f"mask.{k}", mask[k], f"unknown key; known: {sorted(known)}")
        sel = base.copy()
        parts = []
        if mask.get("yos") is not None:
            yos = [int(y) for y in mask["yos"]]
            have = set(np.unique(data["yo"]).tolist()) - {0}
            bad = [y for y in yos if y not in have]
            if bad:
                raise ConfigError("mask.yos", bad, f"the record's yo's are {sorted(have)}")
            sel &= data["yo"].isin(yos).to_numpy()
            parts.append("yo " + ",".join(str(y) for y in yos))
        if mask.get("phases") is not None:
            ph = list(mask["phases"])
            if any(p not in ("dive", "climb") for p in ph):
                raise ConfigError("mask.phases", ph, "must be a list of dive, climb")
            sel &= data["phase"].isin(ph).to_numpy()
            parts.append("/".join(ph))
        for key, col, op in (("min_depth", "depth", np.greater_equal), ("max_depth", "depth", np.less_equal),
                             ("t_min", "t", np.greater_equal), ("t_max", "t", np.less_equal)):
            if mask.get(key) is not None:
                v = mask[key]
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    raise ConfigError(f"mask.{key}", v, "must be a number")
                sel &= op(data[col].to_numpy(), float(v))
                parts.append({"min_depth": f"depth >= {v:g} m", "max_depth": f"depth <= {v:g} m",
                              "t_min": f"t >= {v:g} s", "t_max": f"t <= {v:g} s"}[key])
        t = data["t"].to_numpy()
        surf = data["phase"].to_numpy() == "surface"
        for key, word in (("after_surface", "after"), ("before_surface", "before")):
            v = mask.get(key)
            if v is None:
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v >= 0:
                raise ConfigError(f"mask.{key}", v, "must be a number of seconds >= 0")
            if word == "after":       # time since the latest surface row so far
                gap = t - np.maximum.accumulate(np.where(surf, t, -np.inf))
            else:                     # time until the next surface row
                gap = np.minimum.accumulate(np.where(surf, t, np.inf)[::-1])[::-1] - t
            sel &= ~(gap < float(v))
            parts.append(f"{v:g} s {word} the surface left out")
        return sel, ", ".join(parts) or "every underwater row"
    arr = np.asarray(mask)
    if arr.dtype != bool or arr.shape != (n,):
        raise ConfigError("mask", f"{arr.dtype} {arr.shape}",
                          f"must be None, a mapping or a boolean array with one entry per row ({n})")
    return arr & base, f"{int((arr & base).sum())} selected rows"


def time_range(data, rows: np.ndarray) -> str:
    """ISO time range of the selected rows (UTC)."""
    t = data["time"][rows]
    fmt = "%Y-%m-%dT%H:%M:%SZ"
    return f"{t.iloc[0].strftime(fmt)} - {t.iloc[-1].strftime(fmt)}"


# --------------------------------------------------------------------------- misfit
@dataclass(frozen=True)
class Weights:
    """Residual scales: vertical velocity [m/s] and pitch [rad] (1 cm/s ~ 1 deg by default)."""
    w: float = 0.01
    pitch: float = math.radians(1.0)


def model_flight(glider, data, rows: np.ndarray, model: str, *, rtol: float = 1e-7,
                 atol: float = 1e-9, delays=None) -> pd.DataFrame:
    """The flight the calibration compares: the 6-DOF replay of the runs of ``rows`` (with the
    actuator ``delays``), or the steady-state model on them, as a replay-style table (``w``,
    ``pitch_deg`` and ``_obs``)."""
    from auglab.flight_replay import replay
    if model == "6dof":
        return replay(glider, data, rows=rows, rtol=rtol, atol=atol, delays=delays)
    from auglab.steady_flight import steady_flight
    st = steady_flight(glider, data)
    df = pd.DataFrame({
        "t": data["t"].to_numpy(), "time": data["time"], "yo": data["yo"].to_numpy(),
        "phase": data["phase"].to_numpy(), "replayed": rows.copy(),
        "depth": np.nan, "depth_obs": data["depth"].to_numpy(),
        "pitch_deg": np.nan, "pitch_deg_obs": np.degrees(data["pitch"].to_numpy()),   # pitch is its input
        "w": np.where(rows, st["w"].to_numpy(), np.nan), "w_obs": data["w"].to_numpy(),
        "speed": np.where(rows, st["speed"].to_numpy(), np.nan),
        "alpha_deg": np.where(rows, np.degrees(st["alpha"].to_numpy()), np.nan),
    }, index=data.index)
    return df


def residual_vector(flight: pd.DataFrame, rows: np.ndarray, model: str, weights: Weights) -> np.ndarray:
    """Scaled residuals (model - observed) on ``rows``: w / weights.w, then pitch / weights.pitch
    (6-DOF only).  A row the model could not fly counts as a large residual."""
    rw = (flight["w"].to_numpy() - flight["w_obs"].to_numpy())[rows] / weights.w
    parts = [rw]
    if model == "6dof":
        rp = np.radians(flight["pitch_deg"].to_numpy() - flight["pitch_deg_obs"].to_numpy())[rows] / weights.pitch
        parts.append(rp)
    r = np.concatenate(parts)
    return np.where(np.isfinite(r), r, 1e3)


def misfit_table(flight: pd.DataFrame, rows: np.ndarray | None = None, by: str = "yo") -> pd.DataFrame:
    """RMS and mean of the residuals per ``by`` group (and ``all``): w [cm/s], pitch [deg],
    depth [m], on ``rows`` (default: every modelled row)."""
    if rows is None:
        rows = np.isfinite(flight["w"].to_numpy())
    f = flight[rows]
    out = []
    groups = [(str(k), g) for k, g in f.groupby(by)] + [("all", f)]
    for key, g in groups:
        ew = (g["w"] - g["w_obs"]) * 100.0
        ep = g["pitch_deg"] - g["pitch_deg_obs"]
        ed = g["depth"] - g["depth_obs"]
        out.append({by: key, "n": len(g),
                    "w_rms_cm_s": float(np.sqrt(np.nanmean(ew ** 2))), "w_bias_cm_s": float(np.nanmean(ew)),
                    "pitch_rms_deg": float(np.sqrt(np.nanmean(ep ** 2))) if ep.notna().any() else np.nan,
                    "pitch_bias_deg": float(np.nanmean(ep)) if ep.notna().any() else np.nan,
                    "depth_rms_m": float(np.sqrt(np.nanmean(ed ** 2))) if ed.notna().any() else np.nan})
    return pd.DataFrame(out)


# --------------------------------------------------------------------------- result
@dataclass
class CalibrationResult:
    """What ``calibrate`` returns.

    ``glider``: the fitted Glider; ``start``: the glider it started from; ``table``: one row
    per coefficient (parameter, unit, start, value, std, rel_std, path, display_unit,
    value_display, std_display); ``residuals``: the model flight on the data's rows with
    ``w_res`` [m/s], ``pitch_res_deg`` and ``used`` (the mask); ``stats``: misfit per yo on
    the mask; ``correlation``: of the fitted coefficients; ``delays``: the replay's actuator
    delays of the fitted glider (``ActuatorDelays.of(glider)``); plus the
    least-squares report.
    """
    glider: object
    start: object
    table: pd.DataFrame
    residuals: pd.DataFrame
    stats: pd.DataFrame
    correlation: pd.DataFrame
    model: str
    fit: list
    mask: str
    time_range: str
    files: list
    cost: float
    nfev: int
    success: bool
    message: str
    provenance: dict = field(default_factory=dict)
    delays: object = None

    def glider_dict(self) -> dict:
        """The fitted glider in the YAML layout, its provenance saying how it was calibrated."""
        d = self.glider.to_dict()
        d["name"] = self.glider.name
        d["description"] = self.glider.description
        prov = dict(d.get("provenance") or {})
        prov.update(self.provenance)
        d["provenance"] = prov
        return d

    def write_glider(self, path) -> None:
        """Write the fitted glider as a YAML file ``auglab.load_glider`` reads."""
        import yaml
        from pathlib import Path

        text = "# " + self.describe().replace("\n", "\n# ") + "\n" + yaml.safe_dump(
            _plain(self.glider_dict()), sort_keys=False)
        Path(path).write_text(text)

    def describe(self) -> str:
        return (f"calibrated ({self.model}) from {', '.join(self.files)}, {self.time_range}, "
                f"mask: {self.mask}; fitted {', '.join(self.fit)}")


def _plain(obj):
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, float) and math.isinf(obj):
        return obj
    return obj


# --------------------------------------------------------------------------- calibrate
def calibrate(glider, data, fit=None, mask=None, *, model: str = "6dof", weights: Weights | None = None,
              max_nfev: int = 400, xtol: float = 1e-6, ftol: float = 1e-6, rtol: float = 1e-7,
              atol: float = 1e-9, name: str | None = None, delays=None) -> CalibrationResult:
    """Fit glider coefficients to a flight record by least squares on the compiled model.

    Parameters
    ----------
    glider : the starting Glider (``auglab.load_glider``)
    data : flight record (``auglab.read_flight_data``)
    fit : coefficient names (``FIT_PARAMETERS``); default ``DEFAULT_FIT`` (6-DOF) or
        ``STEADY_DEFAULT_FIT`` (steady)
    mask : the rows to fit: None (all underwater rows), a boolean array, or a mapping
        ``{yos: [...], phases: [...], min_depth, max_depth, t_min, t_max, after_surface,
        before_surface}`` (``row_mask``).  The task's default leaves out the rows within 3 m of
        the surface (``min_depth: 3.0``): there a Slocum's nose meets the surface at the top
        turns, forces the model does not carry, and a fit that includes them can slide to a
        quasi-static pitch
    model : ``"6dof"`` (replay; residuals of w and pitch) or ``"steady"`` (measured pitch as
        input, gliderflight's method; residuals of w)
    weights : residual scales (``Weights``: 1 cm/s and 1 deg by default)
    max_nfev, xtol, ftol : ``scipy.optimize.least_squares`` controls
    rtol, atol : integrator tolerances of the replays
    name : name of the fitted glider (default ``<glider>_calibrated``)
    delays : the replay's starting actuator delays (``auglab.flight_replay.ActuatorDelays``),
        in place of the glider's ``sensors.battpos_delay_s`` / ``pumped_delay_s``;
        ``battpos_delay`` / ``pumped_delay`` in ``fit`` adjust them

    Returns
    -------
    CalibrationResult
    """
    from scipy.optimize import least_squares

    from auglab.flight_replay import ActuatorDelays
    from auglab.flightdata.columns import check_flight_table

    check_flight_table(data)
    if delays is not None:          # the starting delays, in place of the glider file's
        if not isinstance(delays, ActuatorDelays):
            raise ConfigError("delays", delays, "must be an auglab.flight_replay.ActuatorDelays")
        glider = apply(glider, {"battpos_delay": delays.battpos, "pumped_delay": delays.pumped})
    fit = check_fit(list(fit) if fit is not None else
                    list(DEFAULT_FIT if model == "6dof" else STEADY_DEFAULT_FIT), model)
    weights = weights or Weights()
    rows, mask_text = row_mask(data, mask)
    if rows.sum() < max(10, 2 * len(fit)):
        raise ConfigError("mask", mask, f"selects {int(rows.sum())} rows; need at least "
                          f"{max(10, 2 * len(fit))} underwater rows")
    params = [ALL_PARAMETERS[n] for n in fit]
    start = read(glider, fit)
    x0 = np.zeros(len(fit))
    scales = np.array([p.scale for p in params])
    bounds = [p.bounds_for(glider) for p in params]
    lo = np.array([(b[0] - (0.0 if p.offset else start[p.name])) / p.scale for p, b in zip(params, bounds)])
    hi = np.array([(b[1] - (0.0 if p.offset else start[p.name])) / p.scale for p, b in zip(params, bounds)])
    if np.any(lo > 0) or np.any(hi < 0):
        bad = [f"{p.name} = {start[p.name]:.6g} outside [{bd[0]:.6g}, {bd[1]:.6g}] {p.unit}"
               for p, bd, a, b in zip(params, bounds, lo, hi) if a > 0 or b < 0]
        raise ConfigError("fit", "; ".join(bad), "the starting glider's values must lie within the "
                          "physical bounds (J2's floor: the hull's added pitch inertia, "
                          "hull_added_pitch_inertia)")

    def values(x):
        return {p.name: start[p.name] + xi * p.scale for p, xi in zip(params, x)}

    def fun(x):
        try:
            g = apply(glider, values(x))
        except ConfigError:
            return np.full(rows.sum() * (2 if model == "6dof" else 1), 1e3)
        try:
            fl = model_flight(g, data, rows, model, rtol=rtol, atol=atol)
        except Exception:       # a coefficient set the model cannot fly: a large misfit
            return np.full(rows.sum() * (2 if model == "6dof" else 1), 1e3)
        return residual_vector(fl, rows, model, weights)

    sol = least_squares(fun, x0, bounds=(lo, hi), x_scale=1.0, diff_step=1e-3, method="trf",
                        max_nfev=max_nfev, xtol=xtol, ftol=ftol)
    best = values(sol.x)
    fitted = apply(glider, best)
    m, n = sol.fun.size, len(fit)
    s2 = 2.0 * sol.cost / max(m - n, 1)
    J = sol.jac
    try:
        cov_x = np.linalg.inv(J.T @ J) * s2
    except np.linalg.LinAlgError:
        cov_x = np.linalg.pinv(J.T @ J) * s2
    std = np.sqrt(np.clip(np.diag(cov_x), 0.0, None)) * scales
    d = np.sqrt(np.clip(np.diag(cov_x), 1e-300, None))
    corr = cov_x / np.outer(d, d)
    files = list(data.attrs.get("files", []))
    trange = time_range(data, rows)
    label = "6-DOF replay, least squares on w and pitch" if model == "6dof" else \
        "steady-state model at the measured pitch (gliderflight's method), least squares on w"
    prov: dict = {}
    for i, p in enumerate(params):
        v, e = best[p.name], std[i]
        if p.offset:
            v = v - start[p.name]
        du, f = p.display
        shown = f"{v * f:.6g} +/- {e * f:.2g} {du}" if du else f"{v:.6g} +/- {e:.2g} {p.unit}"
        key = p.path.split("[")[0]
        text = (f"calibrated from {', '.join(files) or 'flight data'}, {trange}, mask: {mask_text}; "
                f"{label} ({p.name} = {shown})")
        prov[key] = prov[key] + f"; ({p.name} = {shown})" if key in prov else text
    if "rp1_offset" in fit:       # the moving mass's rest position and travel move with the sensor zero
        d = best["rp1_offset"] - start["rp1_offset"]
        for key in ("positions.r_p", "actuators.rp1_range"):
            note = f"derived: shifted by the calibrated battpos offset change ({d * 1000:+.3g} mm)"
            prov[key] = prov[key] + f"; r_p1 {note}" if key in prov else note
    fitted = dataclasses.replace(fitted, name=name or f"{glider.name}_calibrated",
                                 description=f"{glider.name} calibrated ({model}) from "
                                             f"{', '.join(files) or 'flight data'}, {trange}",
                                 provenance={**dict(glider.provenance), **prov})
    rows_t = []
    for i, p in enumerate(params):
        ref = start[p.name] if p.offset else 0.0    # an offset from the start
        du, f = p.display
        rows_t.append({"parameter": p.name, "unit": p.unit, "start": start[p.name] - ref,
                       "value": best[p.name] - ref, "std": std[i],
                       "rel_std": std[i] / abs(best[p.name]) if best[p.name] != 0 else np.inf,
                       "path": p.path, "display_unit": du or p.unit,
                       "value_display": (best[p.name] - ref) * f, "std_display": std[i] * f})
    table = pd.DataFrame(rows_t)
    flight = model_flight(fitted, data, rows, model, rtol=rtol, atol=atol)
    res = flight.copy()
    res["w_res"] = res["w"] - res["w_obs"]
    res["pitch_res_deg"] = res["pitch_deg"] - res["pitch_deg_obs"]
    res["used"] = rows
    return CalibrationResult(
        glider=fitted, start=glider, table=table, residuals=res,
        stats=misfit_table(flight, rows), correlation=pd.DataFrame(corr, index=fit, columns=fit),
        model=model, fit=fit, mask=mask_text, time_range=trange, files=files,
        cost=float(sol.cost), nfev=int(sol.nfev), success=bool(sol.success), message=str(sol.message),
        provenance=prov, delays=ActuatorDelays.of(fitted))
