"""Replay and calibration on the compiled model (issue 15): the real Slocum, synthetic dives
made by the model, and the real sample dives.

Sources of the numbers checked here: gliderflight 1.2.1's documented defaults (S = 0.1 m^2,
AR = 7, sweep 43 deg, a_h = 3.8 /rad, e = 0.8, C_D1,hull = 9.7, C_D0 = 0.15, RHO0 = 1024,
epsilon = 5e-10 /Pa, added masses k1 = 0.2, k2 = 0.92 of the mass; Merckelbach et al. 2019);
the Slocum G2's 54 kg and +/-230 cc pump; the real-data note's regression of the sample
dives' pitch on battery and pump (c = 1.5-1.7e-3 rad/cc) and its fin/heading behaviour.
"""
import math

import numpy as np
import pytest
import yaml

import auglab
from auglab import ConfigError
from auglab.calibration import apply, calibrate, misfit_table, read
from auglab.flightdata.synthetic import synthetic_dives
from auglab.flight_replay import replay

TRUE = {"volume_offset": 80e-6, "K_D0": 9.5, "K_L": 300.0, "rp3": 0.03, "rb1": 0.35, "rp1_offset": 0.012}


@pytest.fixture(scope="module")
def g2():
    return auglab.load_glider("slocum_g2_shallow")


@pytest.fixture(scope="module")
def true_glider(g2):
    vals = dict(TRUE)
    vals["volume_offset"] = g2.m / 1024.0 + TRUE["volume_offset"]   # the parameter's absolute value
    return apply(g2, vals)


# --------------------------------------------------------------------------- the real vehicle
def test_slocum_g2_shallow_numbers_follow_their_sources(g2):
    from auglab.design.geometry import Surface, estimate

    AR, sweep, e, a_h, cd1_hull, cd0, rho, S = 7.0, math.radians(43.0), 0.8, 3.8, 9.7, 0.15, 1024.0, 0.1
    a_w = 2 * math.pi * AR / (2 + math.sqrt(AR ** 2 * (1 + math.tan(sweep) ** 2) + 4))
    q = 0.5 * rho * S
    h = g2.hydro
    assert h.K_L == pytest.approx(q * (a_w + a_h), rel=1e-5)
    assert h.K_D0 == pytest.approx(q * cd0, rel=1e-12)
    assert h.K_D == pytest.approx(q * (a_w ** 2 / (math.pi * e * AR) + cd1_hull), rel=1e-5)
    assert g2.m_t == pytest.approx(54.0) and g2.m == pytest.approx(54.0)
    assert g2.m_f[0] == pytest.approx(0.2 * 54.0) and g2.m_f[2] == pytest.approx(0.92 * 54.0)
    lo, hi = g2.actuators.mb_range
    assert (g2.m_b - lo, hi - g2.m_b) == (pytest.approx(230e-6 * rho, abs=1e-5),) * 2
    assert g2.hull["compressibility_per_dbar"] == pytest.approx(5e-10 * 1e4)     # /Pa -> /dbar
    assert g2.r_b[0] > 0.3                                   # the pump is in the nose
    est = estimate(1.5, 0.22, g2.m_h, wings=Surface(span=0.84, chord=0.12, x=-0.3, root=0.11),
                   fins=[Surface(span=0.15, chord=0.10, x=-0.8, root=0.11, vertical=True)],
                   rho=1024.0, speed=0.3)
    for k in ("K_beta", "K_q1", "K_q3"):
        assert getattr(h, k) == pytest.approx(est.hydro[k], rel=1e-4), k
    sr = g2.sensor_relations
    assert (sr.battpos_offset, sr.battpos_scale, sr.pumped_scale, sr.fin_scale) == (0.0, 1.0, 1.0, 1.0)


def test_slocum_g2_shallow_flies_stably_at_the_sample_dives_speeds(g2):
    """Dives at ~0.24 m/s and climbs at ~0.45 m/s (the sample dives' 10 and 19 cm/s at
    ~25 deg): every mode of the linearised model decays (the seed's lateral set does not
    in the climbs)."""
    from auglab.analysis import linearize, mode_table
    for xi, V in ((-25.0, 0.24), (25.0, 0.45), (25.0, 0.3)):
        eq = auglab.steady_glide(g2, xi, V, check_actuators=False)
        modes = mode_table(linearize(g2, eq), g2)
        assert (modes.pole_re < 0).all(), (xi, V, modes)


def test_sensor_section_errors_are_named(tmp_path):
    from auglab.conf import CONF_DIR
    d = yaml.safe_load((CONF_DIR / "glider" / "slocum_g2_shallow.yaml").read_text())
    for key, val, msg in (("battpos_gain", 1.0, "unknown key"), ("pumped_scale", 0.0, "not be zero"),
                          ("battpos_offset", "front", "must be a number")):
        bad = {**d, "sensors": {**d["sensors"], key: val}}
        with pytest.raises(ConfigError) as e:
            auglab.load_glider(bad)
        assert e.value.field == f"glider.sensors.{key}" and msg in str(e.value)


# --------------------------------------------------------------------------- steady model
def test_steady_flight_inverts_the_closed_form_glide(g2):
    """At the pitch and ballast of a closed-form steady glide (seed eqs. 3.14-3.15), the
    steady-state model (measured pitch as input) returns that glide's speed and sink rate."""
    import pandas as pd

    from auglab.steady_flight import steady_flight
    rows = []
    for xi, V in ((-25.0, 0.3), (-35.0, 0.25), (25.0, 0.3), (40.0, 0.4)):
        eq = auglab.steady_glide(g2, xi, V, check_actuators=False)
        rows.append({"pitch": math.radians(eq.pitch_deg), "pumped": (g2.m_b - eq.mb) / 1024.0,
                     "density": 1024.0, "pressure": 0.0, "temperature": 15.0,
                     "speed": V, "w": -V * math.sin(math.radians(xi))})
    df = pd.DataFrame(rows)
    st = steady_flight(g2, df)
    np.testing.assert_allclose(st["speed"], df["speed"], rtol=1e-6)
    np.testing.assert_allclose(st["w"], df["w"], rtol=1e-6)


# --------------------------------------------------------------------------- synthetic dives
@pytest.fixture(scope="module")
def synthetic(true_glider):
    return synthetic_dives(true_glider, n_yos=2, bottom=25.0)


def test_replay_reproduces_dives_flown_by_the_same_model(true_glider, synthetic):
    """The replay rebuilds the actuators from 2 s samples and starts from the logged state:
    flown by the glider that made the dives, it follows them to a fraction of the noise of
    real data (the forcing between samples is a reconstruction, not the original)."""
    r = replay(true_glider, synthetic)
    assert r["replayed"].all()
    s = misfit_table(r).set_index("yo").loc["all"]
    assert s.w_rms_cm_s < 0.15 and s.pitch_rms_deg < 0.25 and s.depth_rms_m < 0.1


def test_calibration_recovers_known_coefficients_from_noisy_synthetic_dives(g2, true_glider):
    """Synthetic dives by a glider with known coefficients (80 cc light, K_D0 9.5, K_L 300,
    r_p3 3 cm, r_b1 0.35 m, battery offset 12 mm), 0.5 cm/s and 0.5 deg of noise; fitted
    from the uncalibrated file glider: every coefficient within 4 standard errors and 6 %."""
    noisy = synthetic_dives(true_glider, n_yos=2, bottom=25.0, noise_w=0.005, noise_pitch_deg=0.5, seed=3)
    res = calibrate(g2, noisy, fit=list(TRUE))
    assert res.success
    tab = res.table.set_index("parameter")
    for name, val in TRUE.items():
        got, err = tab.loc[name, "value"], tab.loc[name, "std"]
        assert abs(got - val) < 4 * err + 1e-12, (name, got, val, err)
        assert got == pytest.approx(val, rel=0.06), name
    assert res.stats.set_index("yo").loc["all", "w_rms_cm_s"] == pytest.approx(0.5, rel=0.2)


def test_calibration_recovers_the_pitch_inertia_and_damping_from_the_inflections(g2):
    """The pitch inertia (with added inertia) J2 and the pitch damping K_q2 shape only the
    transients at the inflections; synthetic dives by a glider with J2 = 25 kg m^2 and
    K_q2 = -30 kg s/rad (0.5 cm/s, 0.5 deg of noise), fitted from the file's 12 and -60:
    both recovered within 3 standard errors and 5 %."""
    true = apply(g2, {"J2": 25.0, "K_q2": -30.0})
    noisy = synthetic_dives(true, n_yos=2, bottom=25.0, noise_w=0.005, noise_pitch_deg=0.5, seed=3)
    res = calibrate(g2, noisy, fit=["J2", "K_q2"])
    tab = res.table.set_index("parameter")
    for name, val in (("J2", 25.0), ("K_q2", -30.0)):
        got, err = tab.loc[name, "value"], tab.loc[name, "std"]
        assert abs(got - val) < 3 * err and got == pytest.approx(val, rel=0.05), (name, got, err)


def test_steady_calibration_recovers_volume_and_drag_on_steady_legs(g2, true_glider, synthetic):
    """Away from the inflections, in well-mixed water, the 6-DOF dives are steady glides
    where the steady-state model is exact: fitted there it recovers the volume offset and
    the profile drag (given the lift slope, which sets the angle of attack)."""
    mixed = {"z": (0.0, 80.0), "rho": (1024.5, 1024.5), "T": (15.0, 15.0)}
    dives = synthetic_dives(true_glider, n_yos=1, bottom=45.0, water=mixed)
    start = apply(g2, {"K_L": TRUE["K_L"]})
    res = calibrate(start, dives, fit=["volume_offset", "K_D0"], model="steady",
                    mask={"min_depth": 12.0, "max_depth": 35.0})
    tab = res.table.set_index("parameter")
    assert tab.loc["volume_offset", "value"] == pytest.approx(TRUE["volume_offset"], abs=0.5e-6)
    assert tab.loc["K_D0", "value"] == pytest.approx(TRUE["K_D0"], rel=0.01)
    with pytest.raises(ConfigError) as e:
        calibrate(g2, synthetic, fit=["rp3"], model="steady")
    assert e.value.field == "fit" and "steady-state model does not depend" in str(e.value)


def test_calibration_input_errors_are_named(g2, synthetic):
    with pytest.raises(ConfigError) as e:
        calibrate(g2, synthetic, fit=["drag"])
    assert e.value.field == "fit"
    with pytest.raises(ConfigError) as e:
        calibrate(g2, synthetic, mask={"yo": [1]})
    assert e.value.field == "mask.yo"
    with pytest.raises(ConfigError) as e:
        calibrate(g2, synthetic, mask={"yos": [9]})
    assert e.value.field == "mask.yos" and "[1, 2]" in str(e.value)
    with pytest.raises(ConfigError):
        replay(g2, synthetic.drop(columns=["battpos"]))


# --------------------------------------------------------------------------- the real dives
@pytest.fixture(scope="module")
def real_fit(g2, amadeus):
    return calibrate(g2, amadeus, mask={"yos": [1, 2], "after_surface": 120.0, "min_depth": 3.0})


def test_the_mask_leaves_out_the_surface_departure(amadeus):
    """A Slocum leaves the surface with its air bladder deflating: the first seconds after a
    surface stay can be left out of a fit."""
    from auglab.calibration import row_mask
    rows, text = row_mask(amadeus, {"yos": [1], "after_surface": 120.0})
    t = amadeus["t"].to_numpy()
    yo1 = amadeus["yo"].eq(1).to_numpy()
    t_left = t[np.flatnonzero(yo1)[0] - 1]           # the last surface sample before yo 1
    assert not rows[t - t_left < 120.0].any()
    assert rows[yo1 & (t - t_left >= 120.0)].all() and not rows[~yo1].any()
    assert text == "yo 1, 120 s after the surface left out"
    rows, _ = row_mask(amadeus, {"before_surface": 30.0})
    last = np.flatnonzero(amadeus["yo"].eq(6).to_numpy())[-1]
    t_back = t[last + 1]                             # the first surface sample after yo 6
    assert not rows[(t < t_back) & (t_back - t < 30.0)].any() and rows[(t_back - t > 31.0) & (t > t_back - 600)].all()
    with pytest.raises(ConfigError) as e:
        row_mask(amadeus, {"after_surface": -5})
    assert e.value.field == "mask.after_surface"


def test_calibration_on_real_dives_predicts_the_next_one_better(g2, amadeus, real_fit, tmp_path):
    """Fitted on amadeus' first two yo's, the glider predicts the third (replayed from its
    logged first state, forced by its logs) far better than the uncalibrated file."""
    held = amadeus["yo"].eq(3).to_numpy()
    before = misfit_table(replay(g2, amadeus, rows=held)).set_index("yo").loc["all"]
    after = misfit_table(replay(real_fit.glider, amadeus, rows=held)).set_index("yo").loc["all"]
    assert after.w_rms_cm_s < 0.6 * before.w_rms_cm_s
    assert after.pitch_rms_deg < before.pitch_rms_deg
    assert after.w_rms_cm_s < 3.0 and after.pitch_rms_deg < 4.0
    # the file it writes is a glider file that says where it came from
    path = tmp_path / "amadeus.yaml"
    real_fit.write_glider(path)
    g = auglab.load_glider(str(path))
    assert read(g, real_fit.fit) == pytest.approx(read(real_fit.glider, real_fit.fit))
    prov = g.provenance["hydrodynamics.K_D0"]
    assert prov.startswith("calibrated from amadeus-2014-204-05-000.dbd, amadeus-2014-204-05-000.ebd")
    assert "2014-07-24T17:0" in prov and "mask: yo 1,2" in prov
    assert set(real_fit.table.columns) >= {"parameter", "value", "std", "unit"}
    assert (real_fit.table["std"] > 0).all()


def test_the_pitch_inertia_floor_is_the_hulls_added_inertia(g2):
    """J2's lower bound in a fit: strip theory (each section of the hull carries the added mass
    of its 2-D circle, rho pi r^2 per metre; Newman 1977, Marine Hydrodynamics, sec. 4.13)
    over the 1.5 m, 22 cm hull, rho pi r^2 L^3 / 12 = 10.9 kg m^2, times the end correction
    k' of the spheroid of the same fineness a/b = 6.82 (Lamb 1932, sec. 373, table: k' =
    0.764 at a/b = 6.01, 0.805 at 6.97)."""
    from auglab.calibration import ALL_PARAMETERS, hull_added_pitch_inertia
    strip = 1024.0 * math.pi * 0.11 ** 2 * 1.5 ** 3 / 12.0
    k_prime = np.interp(0.75 / 0.11, [6.01, 6.97], [0.764, 0.805])
    assert hull_added_pitch_inertia(g2) == pytest.approx(k_prime * strip, rel=0.01)
    assert ALL_PARAMETERS["J2"].bounds_for(g2)[0] == hull_added_pitch_inertia(g2)
    with pytest.raises(ConfigError) as e:               # a start below the floor is named
        calibrate(apply(g2, {"J2": 2.0}), synthetic_dives(g2, n_yos=1),
                  fit=["J2"])
    assert e.value.field == "fit" and "J2 = 2 outside [8.75" in str(e.value)


def test_calibrated_pitch_inertia_and_damping_are_physical_and_predict_the_turns(g2, amadeus, real_fit):
    """Fitted on amadeus' yo 1-2: J2 lies inside its bounds, within a factor 2 of the
    geometric estimate (the hull mass as a uniform cylinder, m_h (3 r^2 + L^2) / 12, plus the
    added inertia of the floor; +/-30 % for an unknown mass distribution) and K_q2 opposes
    the pitch rate; and fitting them predicts the pitch of the held-out yo 3 around its
    inflections (60 s, deeper than 3 m) better than the same fit without them."""
    from auglab.calibration import DEFAULT_FIT, hull_added_pitch_inertia
    tab = real_fit.table.set_index("parameter")
    floor = hull_added_pitch_inertia(g2)
    geometric = g2.m_h * (3 * g2.radius ** 2 + g2.length ** 2) / 12.0 + floor
    assert 1.2 * floor < tab.loc["J2", "value"] < 2.0 * geometric
    assert tab.loc["J2", "value"] > 0.5 * geometric
    assert tab.loc["K_q2", "value"] < 0.0
    without = calibrate(g2, amadeus, fit=[p for p in DEFAULT_FIT if p not in ("J2", "K_q2")],
                        mask={"yos": [1, 2], "after_surface": 120.0, "min_depth": 3.0})
    held = amadeus["yo"].eq(3).to_numpy()
    t, ph = amadeus["t"].to_numpy(), amadeus["phase"].to_numpy()
    turns = np.flatnonzero(held[1:] & (ph[1:] != ph[:-1]) & (ph[:-1] != "surface"))
    near = held & (amadeus["depth"] > 3).to_numpy() & \
        (np.abs(t[:, None] - t[turns][None, :]) <= 60.0).any(axis=1)
    assert near.sum() > 20

    def misfit(glider):
        r = replay(glider, amadeus, rows=held)
        return float(np.sqrt(np.mean((r["pitch_deg"] - r["pitch_deg_obs"]).to_numpy()[near] ** 2)))
    assert misfit(real_fit.glider) < misfit(without.glider)


def test_calibrated_model_reproduces_the_pitch_facts_of_the_sample(amadeus, real_fit):
    """Real-data facts a 6-DOF model must reproduce: pitch is set mainly by the pump (the
    sample's linear fit pitch = a + b battpos + c pumped has c = 1.5-1.7e-3 rad/cc, R^2 ~ 0.99)
    - the replayed pitch gives the same regression; and the fin turns the glider the way
    the logs say (heading rate correlates positively with the fin)."""
    r = replay(real_fit.glider, amadeus)
    m = r["replayed"].to_numpy() & (amadeus["depth"] > 3).to_numpy()
    A = np.c_[np.ones(m.sum()), amadeus["battpos"][m] / 0.0254, amadeus["pumped"][m] * 1e6]
    c_obs = np.linalg.lstsq(A, amadeus["pitch"][m], rcond=None)[0]
    c_mod = np.linalg.lstsq(A, np.radians(r["pitch_deg"][m]), rcond=None)[0]
    assert 1.5e-3 <= c_obs[2] <= 1.7e-3
    assert c_mod[2] == pytest.approx(c_obs[2], rel=0.1)
    assert c_mod[1] == pytest.approx(c_obs[1], rel=0.25)
    t = amadeus["t"].to_numpy()[m]
    fin = amadeus["fin"].to_numpy()[m]
    rate_obs = np.gradient(np.unwrap(amadeus["heading"].to_numpy()[m]), t)
    rate_mod = np.gradient(np.unwrap(np.radians(r["heading_deg"].to_numpy()[m])), t)
    assert np.corrcoef(fin, rate_obs)[0, 1] > 0.3 and np.corrcoef(fin, rate_mod)[0, 1] > 0.3


# --------------------------------------------------------------------------- the task
def test_calibration_task_writes_the_glider_table_stats_figures_and_recording(amadeus_files, tmp_path):
    import pandas as pd
    from rerun.chunk import RrdReader

    from auglab.calibration_task import run_calibration_task, run_replay_task
    cfg = {"data": [str(p) for p in amadeus_files], "fit": ["volume_offset", "K_D0", "rp1_offset"],
           "steady_fit": ["volume_offset", "K_D0"], "mask": {"yos": [1]}, "validate": {"yos": [2]}}
    out = tmp_path / "cal"
    s = run_calibration_task(cfg, out, glider="slocum_g2_shallow")
    assert not (out / "plots").exists(), "the task writes data only; pictures come from it"
    from auglab.viz.flight_data import render_flights
    render_flights(out)
    for f in ("glider_calibrated.yaml", "glider_steady.yaml", "coefficients.parquet",
              "residual_stats.parquet", "flight.parquet", "plots/calibration.png",
              "plots/prediction.png", "calibration.rrd"):
        assert (out / f).is_file() and (out / f).stat().st_size > 0, f
    coef = pd.read_parquet(out / "coefficients.parquet")
    assert sorted(coef["model"].unique()) == ["6dof", "steady"] and len(coef) == 5
    stats = pd.read_parquet(out / "residual_stats.parquet")
    assert {"2", "all"} <= set(stats.loc[stats.rows == "held_out", "yo"])
    # held_out_at_depth: the predicted yo 2 scored on its rows at >= 3 m (the default mask's
    # min_depth), by hand from the written flight
    fl = pd.read_parquet(out / "flight.parquet")
    deep = fl["held_out_rows"].to_numpy() & (fl["depth_obs"] >= 3.0).to_numpy()
    assert 0 < deep.sum() < fl["held_out_rows"].sum()
    e = (fl["w_6dof"] - fl["w_obs"]).to_numpy()[deep] * 100
    assert s["w_rms_cm_s_6dof_held_out_at_depth"] == pytest.approx(np.sqrt(np.mean(e ** 2)), rel=1e-9)
    ep = (fl["pitch_deg_6dof"] - fl["pitch_deg_obs"]).to_numpy()[deep]
    assert s["pitch_rms_deg_6dof_held_out_at_depth"] == pytest.approx(np.sqrt(np.mean(ep ** 2)), rel=1e-9)
    assert s["w_rms_cm_s_6dof_held_out"] < s["w_rms_cm_s_uncalibrated_held_out"]
    assert math.isfinite(s["w_rms_cm_s_steady_held_out"])
    assert s["mask"] == "yo 1, depth >= 3 m, 120 s after the surface left out, 30 s before the surface left out"
    g = auglab.load_glider(str(out / "glider_calibrated.yaml"))
    assert g.provenance["mass.m"].startswith("calibrated from amadeus-2014-204-05-000.dbd")
    ents = {c.entity_path for c in RrdReader(str(out / "calibration.rrd")).stream()}
    assert {"/flight/prediction/w", "/flight/prediction/pitch_deg", "/flight/calibration/depth"} <= ents
    r = run_replay_task({"data": ["sample:amadeus"], "mask": {"yos": [2], "min_depth": None}},
                        tmp_path / "replay", glider=str(out / "glider_calibrated.yaml"))
    render_flights(tmp_path / "replay", rerun=False)
    assert (tmp_path / "replay" / "replay.parquet").is_file() and (tmp_path / "replay" / "plots" / "replay.png").is_file()
    assert r["w_rms_cm_s"] == pytest.approx(s["w_rms_cm_s_6dof_held_out"], rel=1e-6)
    with pytest.raises(ConfigError) as e:
        run_calibration_task({**cfg, "maks": {}}, tmp_path / "x")
    assert e.value.field == "calibration.maks"
