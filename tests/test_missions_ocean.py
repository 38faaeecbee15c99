"""Missions flown in an ocean: currents, stratification, seabed, energy (run_mission(environment=)).

Reference values come from physics computed here, independently of the mission code:
the displacement of a uniform current c over the time T under water is c T (Graver 2005,
the uniform current; Eriksen et al. 2001 estimate the depth-averaged current from it);
the neutral depth of a glider of total mass m_t is where m(z) = m_t (the environment's own
displaced-mass table); the buoyancy pumped per dive is (mb_dive - mb_climb) / rho of the
two trims of ``steady_glide``.
"""
import math

import numpy as np
import pandas as pd
import pytest

from auglab.errors import ConfigError
from auglab.glider import load_glider
from auglab.missions import run_mission


def _at(ts, t, col):
    """The series ``col`` at time t: linear between samples, extrapolated past the last one
    (a run ending at an event stops between two output samples)."""
    tt, v = ts["t"].to_numpy(), ts[col].to_numpy()
    if t <= tt[-1]:
        return float(np.interp(t, tt, v))
    return float(v[-1] + (v[-1] - v[-2]) / (tt[-1] - tt[-2]) * (t - tt[-1]))


def conf(group, name):
    from auglab.runner.compose import compose_config
    return compose_config([f"{group}={name}"])[group]


@pytest.fixture(scope="module")
def glider():
    return load_glider("slocum")


ENERGY_KEYS = ("energy_total_J", "energy_pump_J", "energy_moving_mass_J", "energy_hotel_J",
               "pumped_volume_m3", "endurance_days", "range_km", "dives")


# --------------------------------------------------------------------------- configs, still water
def test_still_water_configs_give_the_seed_run(glider):
    """environment=None, the name and the composed still.yaml dict fly the seed's run, bit for bit;
    the composed energy dict gives the same energy as the default (None)."""
    m = {"kind": "sawtooth", "cycles": 2, "max_depth": 20.0}
    a = run_mission(glider, m)
    b = run_mission(glider, m, environment=conf("environment", "still"),
                    energy=conf("energy", "default"))
    c = run_mission(glider, m, environment="still")
    for r in (b, c):
        pd.testing.assert_frame_equal(r.timeseries, a.timeseries, check_exact=True)
        assert r.summary == a.summary
    for k in ENERGY_KEYS:
        assert k in a.summary
    assert a.summary["energy_total_J"] > a.summary["energy_hotel_J"] > 0


@pytest.mark.parametrize("name", ["still", "stratified", "uniform_current", "profile_current",
                                  "ctd_profile", "gridded_current"])
def test_composed_environment_dicts_load(name, glider):
    """The plain dict Hydra composes for conf/environment/<name>.yaml is accepted, its data:
    paths resolve, and the mission ocean builds from it."""
    from auglab.environment import load_environment
    from auglab.missions import spec_from_mapping
    from auglab.missions.surroundings import mission_surroundings as mission_ocean
    d = conf("environment", name)
    assert isinstance(d, dict)
    env = load_environment(d)
    assert env == load_environment(name)
    oc = mission_ocean(d, glider, spec_from_mapping({"kind": "sawtooth"}, glider),
                       conf("energy", "default"), period=1.0)
    if name == "gridded_current":
        assert oc.current[0] == "grid" and oc.bathymetry is not None
        assert oc.t_end == pytest.approx(18 * 3600.0)
    if name == "still":
        assert oc.still and oc.plant == {}


def test_energy_summary_in_missions_with_and_without_a_sink(glider):
    """Streaming the series to a sink keeps the columns energy_summary needs (same figures);
    the buoyancy pumped is (mb_dive - mb_climb) / rho per bottom inflection, at max_depth."""
    from auglab.equilibria import steady_glide
    m = {"kind": "sawtooth", "cycles": 4, "max_depth": 60.0}
    blocks = []
    a = run_mission(glider, m)
    b = run_mission(glider, m, timeseries_sink=blocks.append)
    for k in ENERGY_KEYS:
        assert b.summary[k] == pytest.approx(a.summary[k], rel=1e-12), k
    for c in ("wp1", "wp2", "rp1", "rp2", "mb", "theta", "phi", "delta"):
        assert c in b.timeseries.columns
    dive, climb = steady_glide(glider, -25.0, 0.3), steady_glide(glider, 25.0, 0.3)
    n_bottom = 2                     # legs 1 and 3 end at max_depth; the pump runs there
    rho = 1025.0                     # slocum hull.rho_ref (conf/energy/default.yaml), still water
    assert a.summary["pumped_volume_m3"] == pytest.approx(n_bottom * (dive.mb - climb.mb) / rho,
                                                          rel=1e-3)
    assert a.summary["pump_depth_mean_m"] == pytest.approx(60.0, abs=3.0)
    assert a.summary["dives"] == 2


# --------------------------------------------------------------------------- stratified trim
def test_stratified_sawtooth_trim_tracks_buoyancy(glider, monkeypatch):
    """In the stratified ocean m(z) grows by more than the trim's net buoyancy m0 over 100 m.
    With the trim at each leg's mid-depth the glide angle of every leg stays within 1 deg of
    the target; trimmed at the surface the glider becomes neutral near the depth where
    m(z) = m_t (computed from the environment's table) and never reaches max_depth."""
    from auglab.environment import glider_in_water, neutral_depth, plant_kwargs
    from auglab.equilibria import steady_glide
    import auglab.missions.surroundings as ocean_mod
    m = {"kind": "sawtooth", "cycles": 2, "min_depth": 5.0, "max_depth": 100.0,
         "duration": 2500.0}
    ctl = {"kind": "pid_pitch"}
    r = run_mission(glider, m, ctl, environment="stratified")
    assert r.summary["end_reason"] == "2 legs completed"
    legs = r.tables["legs"]
    err_mid = np.abs(np.abs(legs["glide_angle_mid_deg"]) - 25.0)
    assert (err_mid < 1.0).all(), legs
    # the trims differ from the still-water ones: they follow m(z_mid)
    assert legs["trim_glide_angle_deg"].tolist() == [-25.0, 25.0]

    orig = ocean_mod.leg_trim
    monkeypatch.setattr(ocean_mod, "leg_trim",
                        lambda oc, g, spec, diving, z0, z1: orig(oc, g, spec, diving, 0.0, 0.0))
    s = run_mission(glider, m, ctl, environment="stratified")
    assert s.summary["end_reason"] == "duration 2500 s reached"
    err_surf = abs(abs(s.tables["legs"]["glide_angle_mid_deg"].iloc[0]) - 25.0)
    assert err_surf > 5 * err_mid.max()
    table = plant_kwargs("stratified", glider)["mass_table"]
    trim0 = steady_glide(glider_in_water(glider, table, 0.0), -25.0, 0.3)
    m_t = glider.m_h + trim0.mb + glider.m_bar + glider.m_w
    z_n = neutral_depth(table, m_t)
    assert 40.0 < z_n < 100.0
    assert s.timeseries["z"].max() < 100.0
    assert s.timeseries["z"].max() == pytest.approx(z_n, abs=10.0)


# --------------------------------------------------------------------------- current correction
def _route(correct):
    return {"kind": "waypoint", "waypoints": [[400.0, 0.0]], "min_depth": 5.0, "max_depth": 30.0,
            "arrival_radius": 25.0, "max_duration": 6000.0, "current_correction": correct}


def test_waypoint_in_cross_current_with_and_without_correction(glider):
    """Issue test 4.  0.2 m/s east across a northward route: without correction every surfacing
    fix lies c x (time under water) east of the dead-reckoned plan; with correction the glider
    estimates the current at the first surfacing (exactly c: uniform current), surfaces where
    it planned afterwards and reaches the waypoint."""
    from auglab.environment import load_environment
    env = conf("environment", "uniform_current")
    c = np.array(load_environment(env).current.velocity[:2])
    plain = run_mission(glider, _route(False), environment=env)
    corr = run_mission(glider, _route(True), environment=env)

    sp = plain.tables["surfacings"]
    assert len(sp) >= 3
    expected = np.outer(sp["time_under_water_s"], c)            # physics: c T
    np.testing.assert_allclose(sp[["offset_x_m", "offset_y_m"]].to_numpy(), expected,
                               atol=2e-3 * np.abs(expected).max())
    np.testing.assert_allclose(sp[["dac_x_m_s", "dac_y_m_s"]].to_numpy(),
                               np.tile(c, (len(sp), 1)), atol=1e-4)
    assert (plain.events.kind == "surfacing").sum() == len(sp)
    # a fix is taken where the glider comes up: at the upper inflections (min_depth 5 m)
    z_fix = np.interp(sp["t_s"], plain.timeseries.t, plain.timeseries.z)
    np.testing.assert_allclose(z_fix, 5.0, atol=0.05)
    assert plain.summary["surfacing_offset_mean_m"] == pytest.approx(
        float(np.mean(np.hypot(*expected.T))), rel=2e-3)
    # without correction the glider believes it arrived while the current carried it away
    a = plain.tables["waypoints"].iloc[0]
    assert a.nav_distance_at_arrival_m < 25.0 < a.distance_at_arrival_m

    sc = corr.tables["surfacings"]
    T0 = sc["time_under_water_s"].iloc[0]
    assert sc["offset_m"].iloc[0] == pytest.approx(float(np.hypot(*c)) * T0, rel=2e-3)
    assert (sc["offset_m"].iloc[1:] < 1e-3 * float(np.hypot(*c)) * T0).all()
    assert corr.summary["dac_estimate_y_m_s"] == pytest.approx(c[1], abs=1e-4)
    assert corr.summary["end_reason"] == "last waypoint reached"
    w = corr.tables["waypoints"].iloc[0]
    assert w.distance_at_arrival_m < 25.0 + 0.5
    ts = corr.timeseries                               # the true track passes there
    x = np.interp(w.t_arrival_s, ts.t, ts.x)
    y = np.interp(w.t_arrival_s, ts.t, ts.y)
    assert math.hypot(x - 400.0, y) < 25.0 + 0.5


def test_current_correction_must_be_boolean(glider):
    with pytest.raises(ConfigError, match="mission.current_correction"):
        run_mission(glider, {**_route(True), "current_correction": "yes"})


# --------------------------------------------------------------------------- boundaries
def test_hitting_a_flat_seabed_ends_the_mission_results_kept(glider):
    env = {"name": "shelf", "seabed": {"kind": "flat", "depth": 40.0}}
    r = run_mission(glider, {"kind": "sawtooth", "cycles": 2, "max_depth": 80.0}, environment=env)
    reason = r.summary["end_reason"]
    assert reason.startswith("seabed:")
    ev = r.events
    assert ev.kind.iloc[-1] == "end" and ev.detail.iloc[-1] == reason
    assert (ev.kind == "ocean").sum() == 1
    ts = r.timeseries
    vz = 0.3 * math.sin(math.radians(25.0))
    assert ts.z.iloc[-1] == pytest.approx(40.0, abs=vz * 1.0 + 1e-6)   # dt_out 1 s before the hit
    assert ev.t.iloc[-1] == pytest.approx(40.0 / vz, rel=0.05)
    assert r.summary["energy_total_J"] > 0 and len(r.tables["legs"]) == 1


def test_leg_trims_without_surroundings_are_the_specs_trims(glider):
    """Still water (no surroundings, or surroundings without a displaced-mass table): every
    dive flies the spec's dive trim and every climb its climb trim, whatever the depths."""
    from auglab.missions import spec_from_mapping
    from auglab.missions.surroundings import mission_surroundings
    from auglab.missions.yoyo import leg_trims
    spec = spec_from_mapping({"kind": "sawtooth", "min_depth": 5.0, "max_depth": 100.0}, glider)
    trims = spec.check(glider)
    still = mission_surroundings(None, glider, spec, None)
    assert still is None or still.table is None
    for water in (None, still):
        trim_for = leg_trims(glider, spec, water, trims)
        assert trim_for(True, 0.0, 100.0) is trims[0] and trim_for(True, 5.0, 100.0) is trims[0]
        assert trim_for(False, 100.0, 5.0) is trims[1]


def test_the_altimeter_turns_every_dive_and_never_a_climb(glider):
    """A 60 m flat seabed with a 10 m altimeter under a 100 m sawtooth of four legs: both
    dives (legs 1 and 3) turn 10 m above the bottom, at 50 m (to within the 1 s of travel the
    event's sampling allows), and the climbs run up to min_depth; no leg comes near the seabed
    (the glide's overshoot past the turn is a fraction of the 10 m)."""
    env = {"name": "shelf", "seabed": {"kind": "flat", "depth": 60.0, "altimeter_altitude": 10.0}}
    r = run_mission(glider, {"kind": "sawtooth", "cycles": 4, "min_depth": 5.0, "max_depth": 100.0},
                    environment=env)
    assert r.summary["end_reason"] == "4 legs completed"
    ev, ts = r.events, r.timeseries
    t_alt = ev.loc[ev.kind == "altimeter", "t"].to_numpy()
    assert len(t_alt) == 2
    vz = 0.3 * math.sin(math.radians(25.0))
    for t in t_alt:
        assert _at(ts, t, "z") == pytest.approx(50.0, abs=vz + 1e-3)
    legs = r.tables["legs"]
    assert len(legs) == 4 and ts.z.max() < 55.0     # the turn's overshoot: well clear of the bottom
    infl = ev.loc[ev.kind == "inflection", "detail"].tolist()
    assert ["altimeter" in d for d in infl] == [True, False, True, False], infl


def test_leaving_the_current_grid_ends_the_mission_results_kept(glider):
    """Gridded current, start 200 m inside the west edge (y = 0), heading west against the
    eastward jet (< 0.16 m/s, slower than the glider's 0.27 m/s): the run ends at y = 0."""
    env = conf("environment", "gridded_current")
    r = run_mission(glider, {"kind": "sawtooth", "cycles": 4, "max_depth": 100.0,
                             "start": [0.0, 200.0], "heading_deg": -90.0}, environment=env)
    assert r.summary["end_reason"] == "current grid: left the grid (y < 0 m)"
    ts = r.timeseries
    # (the last row is the state at the exit event, placed 1e-6 m outside the box)
    assert -1e-5 <= ts.y.iloc[-1] < 0.5 and (ts.y >= -1e-5).all()
    assert r.events.kind.iloc[-1] == "end" and "energy_total_J" in r.summary


def test_start_on_the_grid_edge_leaving_at_once_and_start_outside_refused(glider):
    """The default start (0, 0) is on the shipped grid's west edge: heading west the run ends
    at once with the reason; a start outside the grid fails before flying."""
    r = run_mission(glider, {"kind": "sawtooth", "heading_deg": -90.0},
                    environment="gridded_current")
    assert r.summary["end_reason"] == "current grid: left the grid (y < 0 m)"
    assert r.events.t.iloc[-1] < 5.0
    with pytest.raises(ConfigError, match="mission.start"):
        run_mission(glider, {"kind": "sawtooth", "start": [0.0, -10.0]},
                    environment="gridded_current")


def test_gridded_bathymetry_altimeter_turns_the_dive(glider):
    """With the controller sampled every period the altimeter turns the dive 20 m above the
    local (bilinear) bottom, re-read every tick, to within the slope x the search radius."""
    from auglab.environment import load_environment, read_bathymetry
    env = load_environment("gridded_current")
    bathy = read_bathymetry(env)
    r = run_mission(glider, {"kind": "sawtooth", "cycles": 1, "max_depth": 300.0,
                             "start": [0.0, 1500.0]}, {"kind": "pid_pitch"}, environment=env)
    assert r.summary["end_reason"] == "1 legs completed"
    t_alt = r.events.loc[r.events.kind == "altimeter", "t"].iloc[0]
    ts = r.timeseries
    x, y, z = (_at(ts, t_alt, c) for c in ("x", "y", "z"))
    assert z == pytest.approx(bathy(x, y) - 20.0, abs=0.02)


def test_no_run_past_the_current_time_span(glider, tmp_path):
    """A gridded current defined for 1500 s only: the mission stops there, results kept."""
    import xarray as xr
    x = np.array([-5e3, 5e3])
    zz = np.array([0.0, 500.0])
    tt = np.array([0.0, 1500.0])
    shape = (tt.size, zz.size, x.size, x.size)
    ds = xr.Dataset(
        {"u": (("time", "depth", "y", "x"), np.zeros(shape), {"standard_name": "eastward_sea_water_velocity", "units": "m s-1"}),
         "v": (("time", "depth", "y", "x"), np.zeros(shape), {"standard_name": "northward_sea_water_velocity", "units": "m s-1"})},
        coords={"time": ("time", tt, {"axis": "T", "units": "s"}),
                "depth": ("depth", zz, {"axis": "Z", "units": "m", "positive": "down"}),
                "y": ("y", x, {"axis": "Y", "units": "m"}), "x": ("x", x, {"axis": "X", "units": "m"})})
    f = tmp_path / "short.nc"
    ds.to_netcdf(f, engine="scipy")
    env = {"name": "short", "current": {"kind": "grid", "file": str(f)}}
    r = run_mission(glider, {"kind": "sawtooth", "cycles": 10, "max_depth": 60.0}, environment=env)
    assert r.summary["end_reason"] == "current grid: end of the current's time span (t = 1500 s)"
    assert r.timeseries.t.iloc[-1] == pytest.approx(1500.0)
    assert r.summary["legs"] >= 2


def test_open_loop_altimeter_is_conservative_and_close(glider):
    """Open loop (no controller ticks): the bottom is re-read every dt_out; the dive turns
    at most slope x search radius above the altimeter level of the local bottom, never below."""
    from auglab.environment import load_environment, read_bathymetry
    from auglab.missions import spec_from_mapping
    from auglab.missions.surroundings import mission_surroundings as mission_ocean
    env = load_environment("gridded_current")
    bathy = read_bathymetry(env)
    spec = spec_from_mapping({"kind": "sawtooth", "cycles": 1, "max_depth": 300.0,
                              "start": [0.0, 1500.0]}, glider)
    oc = mission_ocean(env, glider, spec, None)
    slope = max(np.abs(np.diff(bathy.depth, axis=0) / np.diff(bathy.x)[:, None]).max(),
                np.abs(np.diff(bathy.depth, axis=1) / np.diff(bathy.y)[None, :]).max())
    r = run_mission(glider, spec, environment=env)
    t_alt = r.events.loc[r.events.kind == "altimeter", "t"].iloc[0]
    ts = r.timeseries
    x, y, z = (_at(ts, t_alt, c) for c in ("x", "y", "z"))
    level = bathy(x, y) - 20.0
    assert level - slope * oc.bathy_radius * 1.01 - 1e-3 <= z <= level + 1e-3


def test_runner_style_call_with_composed_configs():
    """As the Runner calls it: the glider, mission, controller, environment and energy dicts
    of one composed config, the series streamed to a sink."""
    from auglab.runner.compose import compose_config
    cfg = compose_config(["mission=sawtooth", "environment=stratified", "cycles=2",
                          "controller=pid_pitch"])
    glider = load_glider(dict(cfg["glider"]))
    blocks = []
    r = run_mission(glider, cfg["mission"], cfg["controller"], dt_out=cfg.get("dt_out"),
                    timeseries_sink=blocks.append, environment=cfg.get("environment"),
                    energy=cfg.get("energy"))
    assert r.summary["end_reason"] == "2 legs completed"
    full = pd.concat(blocks, ignore_index=True)
    # the blocks carry the whole run; the result keeps no rows (streamed summaries)
    assert len(r.timeseries) == 0 and "cmd_mb" in full.columns
    assert r.summary["duration_s"] == full.t.iloc[-1] - full.t.iloc[0]
    for k in ENERGY_KEYS:
        assert np.isfinite(r.summary[k]), k
    # the trims follow the stratification: not the still-water ballast
    from auglab.equilibria import steady_glide
    assert abs(r.summary["trim_mb_dive_kg"] - steady_glide(glider, -25.0, 0.3).mb) > 1e-3


def test_glider_without_hull_or_energy_sections(glider):
    """Still water needs no hull figures and the summary says why energy is missing; a
    stratified ocean needs the hull: ConfigError before flying."""
    import yaml

    from auglab.conf import CONF_DIR
    with open(CONF_DIR / "glider" / "slocum.yaml") as fh:
        d = yaml.safe_load(fh)
    d.pop("hull", None)
    d.pop("energy", None)
    d["name"] = "bare"
    bare = load_glider(d)
    m = {"kind": "sawtooth", "cycles": 1, "max_depth": 20.0}
    r = run_mission(bare, m, environment="still", energy=conf("energy", "default"))
    assert "energy.bare" in r.summary["energy_unavailable"] or \
        "bare].energy" in r.summary["energy_unavailable"]
    assert "energy_total_J" not in r.summary
    with pytest.raises(ConfigError, match="hull"):
        run_mission(bare, m, environment="stratified")
