"""Write the small example data shipped in ``auglab/data`` (synthetic; nothing is downloaded).

* ``current_field.nc`` (NetCDF3 via scipy, CF-1.8, ~6 kB; no vertical velocity, w = 0):
  a current on projection coordinates x (east) 0..4 km, y (north) -2..2 km, depth
  0..200 m, 4 times 6 h apart:
  a 0.15 m/s eastward jet decaying with depth (e-folding 150 m) plus a weak northward
  shear and a semidiurnal-like modulation; and the sea-floor depth, sloping from 160 m
  in the west to 240 m in the east.
* ``ctd_profile.csv`` (~3 kB): a synthetic mid-latitude cast, 0..1000 dbar every 10 dbar,
  in-situ temperature [degC] and practical salinity with a 40 m mixed layer and a
  thermocline (the kind of table a CTD's processed .cnv export gives).

Run ``python -m auglab.data.make_examples`` to regenerate them (deterministic).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def current_field(path: Path = HERE / "current_field.nc") -> Path:
    import pandas as pd
    import xarray as xr

    x = np.arange(0.0, 4001.0, 1000.0)           # east [m]
    y = np.arange(-2000.0, 2001.0, 1000.0)       # north [m]
    depth = np.array([0.0, 50.0, 100.0, 150.0, 200.0])
    time = pd.date_range("2026-01-01T00:00:00", periods=4, freq="6h").values
    T, Z, Y, X = np.meshgrid(np.arange(4) * 6 * 3600.0, depth, y, x, indexing="ij")
    decay = np.exp(-Z / 150.0)
    tide = 1.0 + 0.2 * np.sin(2 * np.pi * T / (12.42 * 3600.0))
    u = (0.15 * decay * tide * (1.0 - 0.3 * (Y / 2000.0) ** 2)).astype(np.float32)
    v = (0.04 * decay * (X / 4000.0)).astype(np.float32)
    bottom = (160.0 + 80.0 * np.meshgrid(y, x, indexing="ij")[1] / 4000.0).astype(np.float32)
    ds = xr.Dataset(
        {"u": (("time", "depth", "y", "x"), u,
               {"standard_name": "eastward_sea_water_velocity", "units": "m s-1"}),
         "v": (("time", "depth", "y", "x"), v,
               {"standard_name": "northward_sea_water_velocity", "units": "m s-1"}),
         "bottom_depth": (("y", "x"), bottom,
                          {"standard_name": "sea_floor_depth_below_sea_surface", "units": "m"})},
        coords={"x": ("x", x, {"standard_name": "projection_x_coordinate", "units": "m", "axis": "X"}),
                "y": ("y", y, {"standard_name": "projection_y_coordinate", "units": "m", "axis": "Y"}),
                "depth": ("depth", depth, {"standard_name": "depth", "units": "m", "positive": "down",
                                           "axis": "Z"}),
                "time": ("time", time, {"standard_name": "time", "axis": "T"})},
        attrs={"Conventions": "CF-1.8", "title": "auglab synthetic current field (example data)",
               "source": "auglab/data/make_examples.py (synthetic, not observed)"})
    ds.time.encoding.update(units="hours since 2026-01-01 00:00:00", calendar="standard")
    ds.to_netcdf(path, engine="scipy")
    return path


def ctd_profile(path: Path = HERE / "ctd_profile.csv") -> Path:
    p = np.arange(0.0, 1001.0, 10.0)
    below = np.clip(p - 40.0, 0.0, None)
    T = 4.0 + 14.0 * np.exp(-below / 180.0)                  # 18 degC mixed layer
    S = 34.40 + 0.55 * np.exp(-below / 250.0) - 0.15 * np.exp(-((p - 700.0) / 150.0) ** 2)
    lines = ["# auglab synthetic CTD cast (example data; make_examples.py). In-situ temperature "
             "ITS-90, practical salinity PSS-78.",
             "pressure_dbar,temperature_degC,salinity_psu"]
    lines += [f"{a:.1f},{b:.4f},{c:.4f}" for a, b, c in zip(p, T, S)]
    path.write_text("\n".join(lines) + "\n")
    return path


if __name__ == "__main__":
    for f in (current_field(), ctd_profile()):
        print(f, f.stat().st_size, "bytes")
