"""Ocean currents for ``pack(current=...)``: none, uniform, depth profile, or a CF NetCDF grid.

Modelling assumption (after Graver 2005's uniform current, extended): the state's
v is relative to the water; forces depend on it only, and b' = R v + v_c(b, t).
For a current that varies in space/time the fluid-acceleration (Froude-Krylov and
added-mass) forces of order (m + m_f)|Dv_c/Dt| are neglected (ocean currents vary
over km and hours; these forces are < 1e-4 of the weight).  Between grid nodes the
core interpolates multilinearly in (x, y, z, t); outside the grid it would clamp,
so ``boundary_events`` stop a run that leaves the grid's horizontal box or its
deepest level (shallower than the first level the top value is used, as the
surface layer).

NetCDF (CF conventions) reading, ``read_current_grid``:
* velocity variables by ``standard_name`` eastward_/northward_/upward_sea_water_velocity
  (or ``current.variables: {east:, north:, up:}``); units m s-1 or cm s-1; missing
  ``up`` is zero.
* axes by the coordinate's ``axis`` attribute or standard_name: X = longitude /
  projection_x_coordinate (east), Y = latitude / projection_y_coordinate (north),
  Z = depth (positive down; ``positive: up`` is flipped), T = time.
* model frame: x north, y east, z down.  Projection coordinates [m or km] are used as
  they are (their origin is the model's); longitude/latitude become local metres about
  ``current.origin`` = (lat0, lon0) (default: the environment's latitude/longitude) by
  the equirectangular map x = R (lat - lat0), y = R cos(lat0) (lon - lon0), R = 6371 km.
* time: seconds since ``current.start_time`` (ISO; default the grid's first time).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from auglab.environment.config import Environment, data_path
from auglab.errors import ConfigError

EARTH_RADIUS = 6.371e6  # [m] mean radius (IUGG)
_STD = {"east": "eastward_sea_water_velocity", "north": "northward_sea_water_velocity",
        "up": "upward_sea_water_velocity"}


@dataclass(frozen=True)
class CurrentGrid:
    """A gridded current in the model frame: axes x (north), y (east), z (down) [m], t [s];
    U, V, W [m/s] of shape (nx, ny, nz, nt) (north, east, down components)."""
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    t: np.ndarray
    U: np.ndarray
    V: np.ndarray
    W: np.ndarray

    def spec(self) -> tuple:
        return ("grid", self.x, self.y, self.z, self.t, self.U, self.V, self.W)


def _role(coord) -> str | None:
    a = coord.attrs
    axis = str(a.get("axis", "")).upper()
    sn = str(a.get("standard_name", "")).lower()
    units = str(a.get("units", "")).lower()
    if axis in ("X", "Y", "Z", "T"):
        return axis
    if sn in ("longitude", "projection_x_coordinate", "grid_longitude") or units.startswith("degrees_e"):
        return "X"
    if sn in ("latitude", "projection_y_coordinate", "grid_latitude") or units.startswith("degrees_n"):
        return "Y"
    if sn in ("depth", "altitude", "height") or "positive" in a:
        return "Z"
    if sn == "time" or np.issubdtype(coord.dtype, np.datetime64):
        return "T"
    return None


def _metres(values: np.ndarray, units: str, name: str) -> np.ndarray:
    u = units.strip().lower()
    if u in ("m", "meter", "meters", "metre", "metres", ""):
        return values
    if u in ("km", "kilometer", "kilometers", "kilometre", "kilometres"):
        return 1e3 * values
    raise ConfigError(f"{name}.units", units, "distance units must be m or km")


def _speed(values: np.ndarray, units: str, name: str) -> np.ndarray:
    u = units.strip().lower().replace("**", "").replace("^", "")
    if u in ("m s-1", "m/s", "meter second-1", "m.s-1", "ms-1"):
        return values
    if u in ("cm s-1", "cm/s", "cm.s-1"):
        return 0.01 * values
    raise ConfigError(f"{name}.units", units, "velocity units must be m s-1 or cm s-1")


def read_current_grid(env: Environment) -> CurrentGrid:
    """Read ``env.current`` (kind grid) from its NetCDF file (xarray; CF conventions)."""
    import xarray as xr

    c = env.current
    path = data_path(c.file)
    where = "environment.current"
    with xr.open_dataset(path, engine=c.engine) as ds:
        names = {}
        for comp, std in _STD.items():
            if comp in c.variables:
                if c.variables[comp] not in ds.data_vars:
                    raise ConfigError(f"{where}.variables.{comp}", c.variables[comp],
                                      f"not in {path.name}; variables: {list(ds.data_vars)}")
                names[comp] = c.variables[comp]
                continue
            hits = [v for v in ds.data_vars if ds[v].attrs.get("standard_name") == std]
            if hits:
                names[comp] = hits[0]
        for comp in ("east", "north"):
            if comp not in names:
                raise ConfigError(f"{where}.variables.{comp}", None,
                                  f"no variable with standard_name {_STD[comp]} in {path.name}; "
                                  "name it in current.variables")
        ref = ds[names["east"]]
        roles = {}
        for dim in ref.dims:
            coord = ds[dim] if dim in ds.coords or dim in ds.variables else None
            role = _role(coord) if coord is not None else None
            if role is None:
                raise ConfigError(f"{where}.file[{path.name}].{dim}", dim,
                                  "cannot tell which axis this dimension is (set axis = X/Y/Z/T)")
            roles[role] = dim
        for r in ("X", "Y"):
            if r not in roles:
                raise ConfigError(f"{where}.file[{path.name}]", list(ref.dims),
                                  "the velocity needs horizontal X and Y dimensions")
        # sort every axis increasing (after converting depth to positive down)
        axes = {}
        lat0, lon0 = (c.origin if c.origin is not None else (env.latitude, env.longitude))
        for r in ("X", "Y", "Z", "T"):
            if r not in roles:
                continue
            coord = ds[roles[r]]
            vals = coord.values
            if r == "T":
                if np.issubdtype(vals.dtype, np.datetime64):
                    t0 = np.datetime64(c.start_time) if c.start_time else vals.min()
                    vals = (vals - t0) / np.timedelta64(1, "s")
                vals = np.asarray(vals, dtype=float)
            elif r == "Z":
                vals = _metres(np.asarray(vals, dtype=float), str(coord.attrs.get("units", "m")), roles[r])
                if str(coord.attrs.get("positive", "down")).lower() == "up":
                    vals = -vals
            else:
                sn = str(coord.attrs.get("standard_name", "")).lower()
                units = str(coord.attrs.get("units", "")).lower()
                vals = np.asarray(vals, dtype=float)
                if sn in ("longitude", "latitude") or units.startswith("degree"):
                    if r == "X":
                        vals = EARTH_RADIUS * math.cos(math.radians(lat0)) * np.radians(vals - lon0)
                    else:
                        vals = EARTH_RADIUS * np.radians(vals - lat0)
                else:
                    vals = _metres(vals, units, roles[r])
            axes[r] = vals
        comps = {}
        for comp, name in names.items():
            da = ds[name]
            if set(da.dims) != set(ref.dims):
                raise ConfigError(f"{where}.variables.{comp}", name, f"must have the dims {ref.dims}")
            order = [roles[r] for r in ("Y", "X", "Z", "T") if r in roles]  # north, east, down, t
            arr = np.asarray(da.transpose(*order).values, dtype=float)
            arr = _speed(arr, str(da.attrs.get("units", "m s-1")), name)
            if not np.all(np.isfinite(arr)):
                bad = int((~np.isfinite(arr)).sum())
                raise ConfigError(f"{where}.file[{path.name}].{name}", f"{bad} NaN",
                                  "velocities must be finite everywhere (fill land/missing values)")
            comps[comp] = arr
    # model axes: x = north (Y role), y = east (X role)
    ax = [axes["Y"], axes["X"], axes.get("Z", np.array([0.0])), axes.get("T", np.array([0.0]))]
    shape_in = [len(a) for a in ax]
    out = {}
    for comp, arr in comps.items():
        out[comp] = arr.reshape(shape_in)
    # sort axes increasing
    for k in range(4):
        idx = np.argsort(ax[k])
        ax[k] = ax[k][idx]
        for comp in out:
            out[comp] = np.take(out[comp], idx, axis=k)
        if np.any(np.diff(ax[k]) <= 0):
            raise ConfigError(f"{where}.file[{path.name}]", "axis " + "xyzt"[k],
                              "axis values must be distinct")
    zero = np.zeros(shape_in)
    return CurrentGrid(x=ax[0], y=ax[1], z=ax[2], t=ax[3], U=out["north"], V=out["east"],
                       W=-out["up"] if "up" in out else zero)


def read_current_profile_csv(path) -> tuple[np.ndarray, ...]:
    """A depth profile CSV with columns ``z, vx, vy[, vz]`` (model frame, m and m/s)."""
    import pandas as pd

    df = pd.read_csv(data_path(path), comment="#").sort_values("z")
    for col in ("z", "vx", "vy"):
        if col not in df.columns:
            raise ConfigError(f"environment.current.file[{path}]", list(df.columns),
                              "needs columns z, vx, vy (and optionally vz)")
    vz = df["vz"].to_numpy(float) if "vz" in df.columns else np.zeros(len(df))
    return df["z"].to_numpy(float), df["vx"].to_numpy(float), df["vy"].to_numpy(float), vz


def current_spec(env: Environment, grid: CurrentGrid | None = None):
    """The ``current=`` argument of ``pack``/``Plant``/``simulate`` (None for still water)."""
    c = env.current
    if c.kind == "none":
        return None
    if c.kind == "uniform":
        return ("uniform", np.asarray(c.velocity, dtype=float))
    if c.kind == "profile":
        if c.file:
            return ("profile", *read_current_profile_csv(c.file))
        return ("profile", np.asarray(c.z), np.asarray(c.vx), np.asarray(c.vy), np.asarray(c.vz))
    return (grid if grid is not None else read_current_grid(env)).spec()


def current_at(spec, b, t: float = 0.0) -> np.ndarray:
    """v_c(b, t) [m/s] of a ``current_spec``, interpolated as the compiled core does
    (linear / multilinear, clamped at the table's ends)."""
    if spec is None:
        return np.zeros(3)
    b = np.asarray(b, dtype=float)
    if spec[0] == "uniform":
        return np.asarray(spec[1], dtype=float).copy()
    if spec[0] == "profile":
        z = spec[1]
        return np.array([np.interp(b[2], z, spec[k]) for k in (2, 3, 4)])
    from scipy.interpolate import RegularGridInterpolator
    axes = list(spec[1:5])
    q = [b[0], b[1], b[2], t]
    keep = [k for k in range(4) if axes[k].size > 1]
    pt = [min(max(q[k], axes[k][0]), axes[k][-1]) for k in keep]
    out = []
    for vals in spec[5:8]:
        sub = vals[tuple(slice(None) if k in keep else 0 for k in range(4))]
        if not keep:
            out.append(float(sub))
            continue
        out.append(float(RegularGridInterpolator([axes[k] for k in keep], sub)(pt)[0]))
    return np.array(out)
