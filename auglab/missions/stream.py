"""Streaming mission summaries: accumulators fed block by block from ``Flight._on_block``.

A mission's time series reaches the summaries in blocks (the rows the plant buffered, as
DataFrames with the ``Flight`` columns).  Every summary figure is computed by an
accumulator that sees each block once, in time order, and keeps only what the figure needs:
running sums, extremes, the last row of the previous block (so that differences and
path increments across a block boundary are exact) and, where a figure needs a bounded
stretch of samples (a sawtooth leg), that stretch.  Nothing grows with the length of the
mission except the per-leg / per-waypoint tables, which are outputs.  The same accumulators
serve the in-process API (``run_mission`` without a sink, which also returns the whole
series) and the runner (a sink streaming to Parquet): there is one implementation.

An accumulator has ``add(block)`` and ``rows_held()`` (the samples it keeps in memory, for
the memory tests); its figures are read at the end of the run.

* :class:`RunStats` (every mission): sample count, first and last row, depth range, mean
  horizontal speed through the water, horizontal path length, heading-error statistics.
* ``auglab.missions.sawtooth.LegStats``, ``spiral.SpiralStats``, ``waypoint.WaypointStats``:
  the mission's own table and summary.
* ``auglab.energy.EnergyAccumulator``: the energy figures (``energy_summary``).
"""
from __future__ import annotations

import math

import numpy as np

from auglab.missions.metrics import wrap


class RunStats:
    """Figures of the whole run, streamed (units: SI, the ``timeseries`` columns).

    * ``n`` - output samples; ``t_first``/``t_last`` [s]; ``x_first``, ``y_first``,
      ``x_last``, ``y_last`` [m] (the horizontal position at the first and last sample);
    * ``z_min``/``z_max`` [m] - depth range (NaN samples skipped, as pandas' min/max);
    * ``mean_horizontal_speed`` [m/s] - mean of hypot(x_dot, y_dot) over the samples (the
      horizontal speed through the water, R v);
    * ``path_length`` [m] - sum of hypot(dx, dy) between consecutive samples;
    * ``heading_figures()`` - heading error ref_psi - psi (wrapped, deg) over the samples
      where a heading set-point was in force (ref_psi finite): rms, final, max |.|.
    """

    def __init__(self):
        self.n = 0
        self.t_first = self.x_first = self.y_first = math.nan
        self.t_last = self.x_last = self.y_last = math.nan
        self.z_min, self.z_max = math.inf, -math.inf
        self._hs_sum = 0.0
        self.path_length = 0.0
        self._head_ref = False          # a finite ref_psi seen
        self._head_n = 0
        self._head_sq = 0.0
        self._head_last = math.nan
        self._head_max = -math.inf

    def add(self, block) -> None:
        t = block["t"].to_numpy(dtype=float)
        if t.size == 0:
            return
        x = block["x"].to_numpy(dtype=float)
        y = block["y"].to_numpy(dtype=float)
        z = block["z"].to_numpy(dtype=float)
        if self.n == 0:
            self.t_first, self.x_first, self.y_first = float(t[0]), float(x[0]), float(y[0])
            xc, yc = x, y
        else:
            xc, yc = np.r_[self.x_last, x], np.r_[self.y_last, y]
        self.path_length += float(np.sum(np.hypot(np.diff(xc), np.diff(yc))))
        zf = z[np.isfinite(z)]
        if zf.size:
            self.z_min = min(self.z_min, float(zf.min()))
            self.z_max = max(self.z_max, float(zf.max()))
        self._hs_sum += float(np.sum(np.hypot(block["x_dot"].to_numpy(dtype=float),
                                              block["y_dot"].to_numpy(dtype=float))))
        if "ref_psi" in block:
            ref = block["ref_psi"].to_numpy(dtype=float)
            if np.isfinite(ref).any():
                self._head_ref = True
                err = np.degrees(wrap(ref - block["psi"].to_numpy(dtype=float)))
                err = err[np.isfinite(err)]
                if err.size:
                    self._head_n += err.size
                    self._head_sq += float(np.sum(err ** 2))
                    self._head_last = float(err[-1])
                    self._head_max = max(self._head_max, float(np.max(np.abs(err))))
        self.n += t.size
        self.t_last, self.x_last, self.y_last = float(t[-1]), float(x[-1]), float(y[-1])

    def rows_held(self) -> int:
        return 0

    @property
    def depth_min(self) -> float:
        return self.z_min if math.isfinite(self.z_min) else math.nan

    @property
    def depth_max(self) -> float:
        return self.z_max if math.isfinite(self.z_max) else math.nan

    @property
    def mean_horizontal_speed(self) -> float:
        return self._hs_sum / self.n if self.n else math.nan

    def heading_figures(self) -> dict:
        """Heading error statistics [deg] when a heading set-point was in force, else {}."""
        if not self._head_ref:
            return {}
        n = self._head_n
        return {"heading_error_rms_deg": math.sqrt(self._head_sq / n) if n else math.nan,
                "heading_error_final_deg": self._head_last,
                "heading_error_max_abs_deg": self._head_max if n else math.nan}
