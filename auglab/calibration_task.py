"""The calibration task and the replay mission as plain functions (no Hydra below them).

``run_calibration_task(cfg, out_dir, glider=None)`` (``python -m auglab task=calibrate``)
reads the flight files, calibrates the glider with the 6-DOF replay (and the steady-state
model, gliderflight's method, on the same mask), replays the held-out yo's with the fitted
gliders, and writes into ``out_dir``:

* ``glider_calibrated.yaml`` (6-DOF) and ``glider_steady.yaml`` - glider files whose
  provenance says "calibrated from <files>, <time range>, mask: <mask>"
* ``coefficients.parquet`` - one row per model and coefficient: start, value, std
* ``residual_stats.parquet`` - RMS / bias of w [cm/s] and pitch [deg] per yo, for the
  uncalibrated, 6-DOF and steady models on the fitted rows, the held-out rows, and the
  held-out rows within the mask's depth limits (``held_out_at_depth``: scored like the fitted
  ones; the held-out replay itself runs through every held-out row)
* ``flight.parquet`` - the time series: observations, uncalibrated / 6-DOF / steady models
* ``flights/calibration.parquet``, ``flights/prediction.parquet``,
  ``flights/uncalibrated.parquet`` (and ``flights/steady.parquet``) - the modelled flights
  the pictures are drawn from (``auglab.viz.flight_data.render_flights``: observed vs modelled depth,
  w, pitch as PNGs and a rerun recording), with their titles in ``flights/titles.json``

and returns a flat summary dict.  ``run_replay_task(cfg, out_dir, glider)`` (``mission=replay``)
replays the record with a glider, without fitting: ``replay.parquet``,
``residual_stats.parquet``, ``flights/replay.parquet``.

``cfg`` is the ``calibration`` config mapping (``conf/calibration/default.yaml``); missing
keys take that file's values; ``glider`` is a Glider, a shipped name, a path or a mapping
(default: ``cfg["glider"]``, else ``slocum_g2_shallow``).
"""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pandas as pd

from auglab.errors import ConfigError
from auglab.validation import known_keys


def default_config() -> dict:
    """``conf/calibration/default.yaml`` as a dict."""
    import yaml

    from auglab.conf import CONF_DIR
    return yaml.safe_load((CONF_DIR / "calibration" / "default.yaml").read_text())


def merge_config(cfg) -> dict:
    """The defaults updated with ``cfg`` (nested one level; unknown keys are named errors)."""
    from auglab.environment.config import plain
    base = default_config()
    cfg = dict(plain(cfg) or {})
    extra = {k: cfg.pop(k) for k in ("glider",) if k in cfg}
    known_keys(cfg, base, "calibration")
    out = copy.deepcopy(base)
    for k, v in cfg.items():
        if isinstance(base[k], dict):
            if v is None:
                continue
            if not isinstance(v, dict):
                raise ConfigError(f"calibration.{k}", v, "must be a mapping")
            known_keys(v, base[k], f"calibration.{k}")
            out[k].update(v)
        else:
            out[k] = v
    out.update(extra)
    return out


def data_paths(spec) -> list[Path]:
    """Flight files from the config's ``data``: paths, or ``sample:<glider>`` for the sample."""
    from auglab.flightdata import sample_dives
    if isinstance(spec, (str, Path)):
        spec = [spec]
    if not spec:
        raise ConfigError("calibration.data", spec, "name the flight files (data=[a.dbd,a.ebd]) "
                          "or a sample (data=[sample:amadeus])")
    out: list[Path] = []
    for s in spec:
        s = str(s)
        if s.startswith("sample:"):
            out += sample_dives(s[len("sample:"):])
        else:
            p = Path(s).expanduser()
            if not p.is_file():
                raise ConfigError("calibration.data", s, "file not found")
            out.append(p)
    return out


def _read(c: dict):
    from auglab.flightdata import read_flight_data
    r = c["read"]
    return read_flight_data(data_paths(c["data"]), cache_dir=r["cache_dir"], engine=r["engine"],
                            surface_depth=float(r["surface_depth"]),
                            surface_duration=float(r["surface_duration"]),
                            min_excursion=float(r["min_excursion"]))


def _glider(glider, c):
    from auglab.glider import load_glider
    g = glider if glider is not None else c.get("glider") or "slocum_g2_shallow"
    return load_glider(g)


def _mask(c: dict):
    m = {k: v for k, v in (c["mask"] or {}).items() if v is not None}
    return m or None


def validation_rows(data, c: dict, fit_rows: np.ndarray) -> np.ndarray:
    """The held-out rows: ``validate.yos`` or every underwater row of the yo's the mask does not
    use, without the mask's ``after_surface`` / ``before_surface`` rows."""
    from auglab.calibration import row_mask
    yos = (c.get("validate") or {}).get("yos")
    near = {k: v for k, v in (c.get("mask") or {}).items()
            if k in ("after_surface", "before_surface") and v is not None}
    under = row_mask(data, near or None)[0]
    if yos is not None:
        return data["yo"].isin([int(y) for y in yos]).to_numpy() & under
    used = set(np.unique(data["yo"].to_numpy()[fit_rows]).tolist())
    return ~data["yo"].isin(sorted(used)).to_numpy() & under


def _stats(flight, rows, model: str, subset: str):
    from auglab.calibration import misfit_table
    if rows.sum() == 0 or not np.isfinite(flight["w"].to_numpy()[rows]).any():
        return pd.DataFrame()
    t = misfit_table(flight, rows)
    t.insert(0, "rows", subset)
    t.insert(0, "model", model)
    return t


def _rms(stats: pd.DataFrame, model: str, subset: str, col: str) -> float:
    s = stats[(stats.model == model) & (stats.rows == subset) & (stats.yo == "all")]
    return float(s[col].iloc[0]) if len(s) else math.nan


def files_text(data) -> str:
    return ", ".join(data.attrs.get("files", []))


def write_flights(out: Path, flights: dict, titles: dict) -> list[str]:
    """Write the modelled flights (``flights/<name>.parquet``, the tables of ``auglab.replay``)
    and their figure titles (``flights/titles.json``): the data the pictures are drawn from
    (``auglab.viz.flight_data.render_flights``).  Returns the files written (relative to ``out``)."""
    import json

    from auglab.outputs import atomic_path, write_table
    written = []
    for name, fl in flights.items():
        write_table(out / "flights" / f"{name}.parquet", fl.drop(columns=["time"], errors="ignore"))
        written.append(f"flights/{name}.parquet")
    with atomic_path(out / "flights" / "titles.json") as tmp:
        tmp.write_text(json.dumps(titles, indent=1))
    written.append("flights/titles.json")
    return written


def run_calibration_task(cfg, out_dir, glider=None) -> dict:
    """Calibrate a glider on flight files and predict its held-out dives (module docstring)."""
    from auglab.calibration import Weights, calibrate, model_flight, row_mask
    from auglab.flight_replay import replay

    c = merge_config(cfg)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    data = _read(c)
    g0 = _glider(glider, c)
    mask = _mask(c)
    fit_rows, mask_text = row_mask(data, mask)
    val_rows = validation_rows(data, c, fit_rows)
    # the held-out rows scored like the fitted ones: within the mask's depth limits (the
    # prediction itself runs through every held-out row)
    depth_limits = {k: v for k, v in (c.get("mask") or {}).items()
                    if k in ("min_depth", "max_depth") and v is not None}
    val_deep = val_rows & row_mask(data, depth_limits)[0] if depth_limits else val_rows.copy()
    weights = Weights(w=float(c["weights"]["w_cm_s"]) / 100.0,
                      pitch=math.radians(float(c["weights"]["pitch_deg"])))
    sv = c["solver"]
    kw = dict(max_nfev=int(sv["max_nfev"]), xtol=float(sv["xtol"]), ftol=float(sv["ftol"]),
              rtol=float(sv["rtol"]), atol=float(sv["atol"]))
    res = calibrate(g0, data, fit=list(c["fit"]), mask=mask, weights=weights, **kw)
    res.write_glider(out / "glider_calibrated.yaml")
    tables = [res.table.assign(model="6dof")]
    steady = None
    if c["steady_fit"]:
        steady = calibrate(g0, data, fit=list(c["steady_fit"]), mask=mask, model="steady",
                           weights=weights, **kw)
        steady.write_glider(out / "glider_steady.yaml")
        tables.append(steady.table.assign(model="steady"))
    coef = pd.concat(tables, ignore_index=True)
    coef.to_parquet(out / "coefficients.parquet", index=False)

    both = fit_rows | val_rows
    uncal = replay(g0, data, rows=both, rtol=kw["rtol"], atol=kw["atol"])
    # the held-out dives are replayed continuously from their own logged first state
    pred = replay(res.glider, data, rows=val_rows, rtol=kw["rtol"], atol=kw["atol"])   # its delays
    st = model_flight(steady.glider, data, both, "steady") if steady is not None else None
    parts = [_stats(uncal, fit_rows, "uncalibrated", "fitted"), _stats(res.residuals, fit_rows, "6dof", "fitted")]
    for subset, rows in (("held_out", val_rows), ("held_out_at_depth", val_deep)):
        parts += [_stats(uncal, rows, "uncalibrated", subset), _stats(pred, rows, "6dof", subset)]
    if st is not None:
        parts += [_stats(st, fit_rows, "steady", "fitted"), _stats(st, val_rows, "steady", "held_out"),
                  _stats(st, val_deep, "steady", "held_out_at_depth")]
    stats = pd.concat([p for p in parts if len(p)], ignore_index=True)
    stats.to_parquet(out / "residual_stats.parquet", index=False)

    series = pd.DataFrame({
        "t": data["t"], "time": data["time"], "yo": data["yo"], "phase": data["phase"],
        "fitted_rows": fit_rows, "held_out_rows": val_rows,
        "depth_obs": data["depth"], "w_obs": data["w"], "pitch_deg_obs": np.degrees(data["pitch"]),
        "depth_6dof": np.where(fit_rows, res.residuals["depth"], pred["depth"]),
        "w_6dof": np.where(fit_rows, res.residuals["w"], pred["w"]),
        "pitch_deg_6dof": np.where(fit_rows, res.residuals["pitch_deg"], pred["pitch_deg"]),
        "depth_uncalibrated": uncal["depth"], "w_uncalibrated": uncal["w"],
        "pitch_deg_uncalibrated": uncal["pitch_deg"],
        "w_steady": st["w"] if st is not None else np.nan,
    })
    series.to_parquet(out / "flight.parquet", index=False)
    write_flights(out, {"calibration": res.residuals, "prediction": pred, "uncalibrated": uncal,
                        **({"steady": st} if st is not None else {})},
                  {"calibration": f"calibration ({mask_text}) - {files_text(data)}",
                   "prediction": f"prediction of the held-out yo's with the fitted glider - "
                                 f"{files_text(data)}",
                   "uncalibrated": f"uncalibrated {g0.name} - {files_text(data)}"})
    summary = {
        "glider": g0.name, "files": ", ".join(data.attrs.get("files", [])), "mask": mask_text,
        "time_range": res.time_range, "fitted_rows": int(fit_rows.sum()), "held_out_rows": int(val_rows.sum()),
        "nfev": res.nfev, "converged": res.success,
    }
    for model in ("uncalibrated", "6dof", "steady"):
        for subset in ("fitted", "held_out", "held_out_at_depth"):
            summary[f"w_rms_cm_s_{model}_{subset}"] = _rms(stats, model, subset, "w_rms_cm_s")
            if model != "steady":
                summary[f"pitch_rms_deg_{model}_{subset}"] = _rms(stats, model, subset, "pitch_rms_deg")
    for _, row in res.table.iterrows():
        summary[f"fit_{row.parameter}"] = float(row.value)
        summary[f"fit_{row.parameter}_std"] = float(row["std"])
    return summary


def run_replay_task(cfg, out_dir, glider=None) -> dict:
    """Replay flight files with a glider (``mission=replay``): no fit (module docstring)."""
    from auglab.flight_replay import replay

    c = merge_config(cfg)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    data = _read(c)
    g = _glider(glider, c)
    from auglab.calibration import row_mask
    rows, mask_text = row_mask(data, _mask(c))
    sv = c["solver"]
    fl = replay(g, data, rows=rows, rtol=float(sv["rtol"]), atol=float(sv["atol"]))
    fl.to_parquet(out / "replay.parquet")
    stats = _stats(fl, fl["replayed"].to_numpy(), g.name, "replayed")
    stats.to_parquet(out / "residual_stats.parquet", index=False)
    write_flights(out, {"replay": fl}, {"replay": f"{g.name} replaying {files_text(data)} ({mask_text})"})
    allrow = stats[stats.yo == "all"].iloc[0]
    return {"glider": g.name, "files": ", ".join(data.attrs.get("files", [])), "rows": mask_text,
            "replayed_rows": int(fl["replayed"].sum()),
            "w_rms_cm_s": float(allrow.w_rms_cm_s), "pitch_rms_deg": float(allrow.pitch_rms_deg),
            "depth_rms_m": float(allrow.depth_rms_m)}
