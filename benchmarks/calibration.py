"""Predicting real dives (issue 15).  Run by hand:  python benchmarks/calibration.py [--glider sebastian]

Calibrates ``slocum_g2_shallow`` on the sample glider's first three yo's, with the 6-DOF
replay (least squares on w and pitch) and with the steady-state model given the measured
pitch (gliderflight's method) on the same rows, then predicts the remaining yo's:

* 6-DOF: one continuous replay of the held-out yo's from the logged state at their start,
  forced by the logged battery, pump and fin only (pitch is *predicted*);
* steady: the measured pitch as input (pitch is *given*), w predicted.

The fit uses the rows deeper than ``--min-depth`` (3 m: shallower, the 1.5 m hull pitched
25 deg is within a hull length and a wave height of the surface, where surface and wave forces
act that the model does not carry); the held-out yo's are replayed continuously through their
turns and scored on all their rows and on the rows deeper than ``--min-depth``.

``--no-delays`` leaves out the replay's actuator delays (fitted by default), ``--no-inertia``
the pitch inertia J2 and damping K_q2 (fitted by default), ``--extended`` adds K_M.  Prints the
RMS misfit of w [cm/s] and pitch [deg] on the held-out yo's, overall, within 60 s of the
inflections and on the legs between them, and the checks of the real-data note (pitch per
pumped volume, inflection timing).  Nothing is asserted here.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def windows(data, half: float = 60.0):
    """Rows within ``half`` seconds of a dive/climb change (the inflections)."""
    t = data["t"].to_numpy()
    ph = data["phase"].to_numpy()
    change = np.flatnonzero((ph[1:] != ph[:-1]) & (ph[1:] != "surface") & (ph[:-1] != "surface"))
    near = np.zeros(len(data), dtype=bool)
    for i in change:
        near |= np.abs(t - t[i]) <= half
    return near


def rms(x):
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x ** 2))) if x.size else float("nan")


def pitch_per_pump(data, pitch_rad, rows):
    A = np.c_[np.ones(rows.sum()), data["battpos"][rows] / 0.0254, data["pumped"][rows] * 1e6]
    return np.linalg.lstsq(A, np.asarray(pitch_rad)[rows], rcond=None)[0]


def zero_crossing_delays(data, pitch_deg, rows):
    """Seconds from the start of each pump run at an inflection to the pitch's zero crossing."""
    t = data["t"].to_numpy()
    vb = data["pumped"].to_numpy() * 1e6
    out = []
    moving = np.abs(np.gradient(vb, t)) > 5.0        # cc/s: the pump is running
    starts = np.flatnonzero(moving[1:] & ~moving[:-1]) + 1
    for i in starts:
        if not rows[i]:
            continue
        sgn = np.sign(vb[min(i + 15, len(vb) - 1)] - vb[i])
        j = i
        while j < len(t) - 1 and t[j] - t[i] < 60 and np.sign(pitch_deg[j]) != sgn:
            j += 1
        if np.sign(pitch_deg[j]) == sgn and rows[j]:
            out.append(t[j] - t[i])
    return np.array(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--glider", default="amadeus", choices=["amadeus", "sebastian"])
    ap.add_argument("--fit-yos", type=int, default=3, help="calibrate on yo 1..N (default 3)")
    ap.add_argument("--extended", action="store_true", help="also fit K_M (the pitch moment's slope)")
    ap.add_argument("--no-delays", action="store_true",
                    help="do not fit the replay's actuator delays (battpos_delay, pumped_delay [s]; "
                         "fitted by default)")
    ap.add_argument("--no-inertia", action="store_true",
                    help="do not fit J2 and K_q2 (pitch inertia with added inertia, pitch damping; fitted by default)")
    ap.add_argument("--min-depth", type=float, default=3.0,
                    help="fit only the rows deeper than this [m] (default 3; 0: every depth)")
    ap.add_argument("--after-surface", type=float, default=120.0,
                    help="seconds after a surface stay left out (air bladder), default 120")
    ap.add_argument("--before-surface", type=float, default=30.0,
                    help="seconds before a surface stay left out (surfacing manoeuvre), default 30")
    args = ap.parse_args(argv)

    import auglab
    from auglab.calibration import DEFAULT_FIT, STEADY_DEFAULT_FIT, calibrate, model_flight
    from auglab.flightdata import read_flight_data, sample_dives

    data = read_flight_data(sample_dives(args.glider))
    g0 = auglab.load_glider("slocum_g2_shallow")
    yos = sorted(set(data["yo"]) - {0})
    fit_yos = yos[:args.fit_yos]
    from auglab.calibration import row_mask
    near_surface = {"after_surface": args.after_surface, "before_surface": args.before_surface}
    held = data["yo"].isin(yos[args.fit_yos:]).to_numpy() & row_mask(data, near_surface)[0]
    fit = [p for p in DEFAULT_FIT if not (args.no_delays and p.endswith("_delay"))
           and not (args.no_inertia and p in ("J2", "K_q2"))] + (["K_M"] if args.extended else [])
    t0 = time.perf_counter()
    mask = {"yos": fit_yos, **near_surface, **({"min_depth": args.min_depth} if args.min_depth > 0 else {})}
    six = calibrate(g0, data, fit=fit, mask=mask)
    t6 = time.perf_counter() - t0
    t0 = time.perf_counter()
    st = calibrate(g0, data, fit=list(STEADY_DEFAULT_FIT), mask=mask, model="steady")
    ts = time.perf_counter() - t0
    pred = auglab.replay(six.glider, data, rows=held)      # the fitted glider carries its delays
    unc = auglab.replay(g0, data, rows=held)
    stp = model_flight(st.glider, data, held, "steady")
    near = windows(data)
    deep = (data["depth"] >= args.min_depth).to_numpy()

    print(f"# {args.glider}: calibrated on yo {fit_yos[0]}-{fit_yos[-1]} ({six.mask}; {int(six.residuals['used'].sum())} rows), "
          f"predicting yo {yos[args.fit_yos]}-{yos[-1]} ({int(held.sum())} rows)")
    print(f"# 6-DOF fit: {len(fit)} coefficients, {six.nfev} evaluations, {t6:.1f} s; "
          f"steady fit: {ts:.1f} s")
    print("\n| coefficient | start | 6-DOF fit | +/- | steady fit | +/- |")
    print("|---|---|---|---|---|---|")
    stab = st.table.set_index("parameter")
    for _, r in six.table.iterrows():
        s = stab.loc[r.parameter] if r.parameter in stab.index else None
        f = 1e6 if r.parameter == "volume_offset" else 1.0
        unit = "cc" if r.parameter == "volume_offset" else r.unit
        sv = f"{s.value * f:.4g} | {s['std'] * f:.2g}" if s is not None else "- | -"
        print(f"| {r.parameter} [{unit}] | {r.start * f:.4g} | {r.value * f:.4g} | {r['std'] * f:.2g} | {sv} |")
    for title, scored in (("held-out misfit, every row", held),
                          (f"held-out misfit, rows deeper than {args.min_depth:g} m", held & deep)):
        print(f"\n| {title} | w RMS [cm/s] all | inflections | legs | pitch RMS [deg] all | inflections | legs |")
        print("|---|---|---|---|---|---|---|")
        for name, fl, has_pitch in (("uncalibrated 6-DOF replay", unc, True), ("6-DOF replay (fitted)", pred, True),
                                    ("steady-state, measured pitch (fitted)", stp, False)):
            ew = (fl["w"] - fl["w_obs"]).to_numpy() * 100
            ep = (fl["pitch_deg"] - fl["pitch_deg_obs"]).to_numpy()
            cells = [rms(ew[scored]), rms(ew[scored & near]), rms(ew[scored & ~near])]
            pc = [rms(ep[scored]), rms(ep[scored & near]), rms(ep[scored & ~near])] if has_pitch else [None] * 3
            fmt = " | ".join(f"{c:.2f}" if c is not None else "(given)" for c in cells + pc)
            print(f"| {name} | {fmt} |")
    e6 = (pred["pitch_deg"] - pred["pitch_deg_obs"]).to_numpy()
    t, ph, z = data["t"].to_numpy(), data["phase"].to_numpy(), data["depth"].to_numpy()
    turns = [i for i in np.flatnonzero((ph[1:] != ph[:-1]) & (ph[1:] != "surface") & (ph[:-1] != "surface"))
             if held[i]]
    print("\n| held-out inflection | depth [m] | 6-DOF pitch RMS [deg] within 60 s | within 10 s |")
    print("|---|---|---|---|")
    for i in turns:
        w60, w10 = held & (np.abs(t - t[i]) <= 60), held & (np.abs(t - t[i]) <= 10)
        print(f"| {ph[i]} -> {ph[i + 1]} at t = {t[i]:.0f} s | {z[i]:.1f} | {rms(e6[w60]):.2f} | {rms(e6[w10]):.2f} |")
    deep = held & (data["depth"] > 3).to_numpy()
    c_obs = pitch_per_pump(data, data["pitch"].to_numpy(), deep)
    c_mod = pitch_per_pump(data, np.radians(pred["pitch_deg"].to_numpy()), deep)
    print(f"\npitch = a + b battpos + c pumped on the held-out yo's: observed b = {c_obs[1]:.3f} rad/in, "
          f"c = {c_obs[2]:.3e} rad/cc; 6-DOF b = {c_mod[1]:.3f} rad/in, c = {c_mod[2]:.3e} rad/cc")
    d_obs = zero_crossing_delays(data, np.degrees(data["pitch"].to_numpy()), held)
    d_mod = zero_crossing_delays(data, pred["pitch_deg"].to_numpy(), held)
    if d_obs.size and d_mod.size:
        print(f"pitch zero crossing after the pump starts: observed {np.round(d_obs, 1).tolist()} s, "
              f"6-DOF {np.round(d_mod, 1).tolist()} s")


if __name__ == "__main__":
    main()
