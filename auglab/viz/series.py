"""Which time-series columns are shown, under which name, in which display unit.

Shared by the rerun recordings and the matplotlib figures so that both show
the same quantities with the same labels. The data are SI with angles in
radians (``auglab.simulate``); the display converts angles to degrees.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DEG = 180.0 / math.pi


@dataclass(frozen=True)
class Series:
    """One displayed quantity.

    key    : short name (entity path leaf in rerun, panel id in the figures)
    column : column of the time-series table (SI, radians)
    label  : human label (may contain mathtext, e.g. ``$\\theta$``)
    unit   : display unit
    scale  : display value = scale * column value (``DEG`` for angles)
    wrap   : True for angles defined modulo 360 deg (heading)
    """
    key: str
    column: str
    label: str
    unit: str
    scale: float = 1.0
    wrap: bool = False

    def values(self, df) -> np.ndarray:
        """The display values of this series from table ``df`` (float64 array)."""
        v = np.asarray(df[self.column], dtype=float) * self.scale
        return v

    @property
    def title(self) -> str:
        return f"{self.label} [{self.unit}]"


# The time series every recording carries (issue 5): depth, pitch, roll,
# heading, speed, alpha, beta, r_p1, r_p2, m_b, rudder.
RECORDED = (
    Series("depth", "z", "depth z", "m"),
    Series("pitch", "theta", "pitch θ", "deg", DEG),
    Series("roll", "phi", "roll φ", "deg", DEG),
    Series("heading", "psi", "heading ψ", "deg", DEG, wrap=True),
    Series("speed", "speed", "speed V", "m/s"),
    Series("alpha", "alpha", "angle of attack α", "deg", DEG),
    Series("beta", "beta", "sideslip β", "deg", DEG),
    Series("glide_angle", "glide_angle", "glide angle ξ", "deg", DEG),
    Series("rp1", "rp1", "moving mass r_p1", "m"),
    Series("rp2", "rp2", "moving mass r_p2", "m"),
    Series("mb", "mb", "ballast m_b", "kg"),
    Series("rudder", "delta", "rudder δ", "deg", DEG),
    Series("wp1", "wp1", "moving-mass accel. w_p1", "m/s²"),
    Series("wp2", "wp2", "moving-mass accel. w_p2", "m/s²"),
    Series("mb_dot", "mb_dot", "pump rate ṁ_b", "kg/s"),
    Series("rudder_rate", "delta_dot", "rudder rate δ̇", "deg/s", DEG),
)

# SI units of the table columns for which angles are converted (radians).
_ANGLE_UNITS = {"rad": ("deg", DEG), "rad/s": ("deg/s", DEG), "rad/s^2": ("deg/s²", DEG)}
_ANGLE_WORDS = ("theta", "phi", "psi", "heading", "pitch", "roll", "yaw", "delta", "rudder",
                "alpha", "beta", "glide_angle", "angle")
_KNOWN_UNITS = {s.column: s for s in RECORDED}


def command_series(df) -> list[Series]:
    """Series for the controller command/output columns of ``df`` (names ``cmd_*``).

    The unit comes from ``df.attrs["units"]`` when the mission stored it;
    otherwise from the commanded quantity (``cmd_theta`` -> as ``theta``),
    otherwise a name containing an angle word is taken as radians. Columns
    that are not numeric are skipped.
    """
    units = dict(df.attrs.get("units", {}) or {})
    out = []
    for col in df.columns:
        if not str(col).startswith("cmd_"):
            continue
        if not np.issubdtype(np.asarray(df[col]).dtype, np.number):
            continue
        base = col[4:]
        unit = units.get(col)
        if unit is None and base in _KNOWN_UNITS:
            known = _KNOWN_UNITS[base]
            out.append(Series(col, col, f"command {base}", known.unit, known.scale, known.wrap))
            continue
        if unit is None:
            if base.endswith("_deg"):
                unit = "deg"
            elif any(w in base for w in _ANGLE_WORDS):
                unit = "rad"
            else:
                unit = "1"
        disp, scale = _ANGLE_UNITS.get(unit, (unit, 1.0))
        out.append(Series(col, col, f"command {base}", disp, scale,
                          wrap=any(w in base for w in ("psi", "heading", "yaw"))))
    return out


def run_series(df) -> list[Series]:
    """All series of ``RECORDED`` present in ``df`` plus its command columns."""
    have = set(df.columns)
    return [s for s in RECORDED if s.column in have] + command_series(df)


def break_wraps(y: np.ndarray, period: float = 360.0) -> np.ndarray:
    """Copy of a wrapped angle with NaN inserted where it jumps by more than half a period.

    Returns an array of the same length (the sample after a jump becomes NaN), so
    that line plots do not draw vertical strokes at the +-180 deg seam.
    """
    y = np.array(y, dtype=float)
    if len(y) > 1:
        jump = np.abs(np.diff(y)) > period / 2
        y[1:][jump] = np.nan
    return y


def time_axis(t: np.ndarray) -> tuple[np.ndarray, str]:
    """Time in a readable unit for plots: (values, unit) in s (< 2 h), h (< 5 days) or days."""
    t = np.asarray(t, dtype=float)
    span = float(t[-1] - t[0]) if len(t) else 0.0
    for unit, div, limit in (("s", 1.0, 2 * 3600.0), ("h", 3600.0, 5 * 86400.0)):
        if span <= limit:
            return t / div, unit
    return t / 86400.0, "days"
