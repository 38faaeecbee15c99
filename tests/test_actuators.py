"""Actuator profiles: time-optimal moving-mass motion, pumps, rudder slew, saturation events."""
import math

import numpy as np
import pytest

from auglab.actuators import (Actuators, accel_command, bang_coast_bang, rate_command,
                              to_target)
from auglab.controllers.base import Command
from auglab.glider import load_glider
from auglab.model import layout as L


def _run(p, v, plan):
    """Exact double-integrator propagation, sampled finely (for limit checks)."""
    ps, vs = [p], [v]
    for dt, a in plan:
        for s in np.linspace(0, dt, 50)[1:]:
            ps.append(p + v * s + 0.5 * a * s * s)
            vs.append(v + a * s)
        p, v = p + v * dt + 0.5 * a * dt * dt, v + a * dt
    return p, v, np.array(ps), np.array(vs)


@pytest.mark.parametrize("d", [0.001, 0.002, 0.0399, 0.1])
def test_rest_to_rest_time_is_the_textbook_optimum(d):
    # rest-to-rest minimum time with |a| <= A, |v| <= V (e.g. Lynch & Park, Modern Robotics,
    # sec. 9.2.2 trapezoidal profiles): T = d/V + V/A when d >= V^2/A, else 2 sqrt(d/A).
    A, V = 0.02, 0.01
    plan = bang_coast_bang(0.0, 0.0, d, A, V)
    T = sum(dt for dt, _ in plan)
    expect = d / V + V / A if d >= V * V / A else 2 * math.sqrt(d / A)
    assert T == pytest.approx(expect, rel=1e-12)
    p, v, ps, vs = _run(0.0, 0.0, plan)
    assert p == pytest.approx(d, abs=1e-12) and v == pytest.approx(0.0, abs=1e-12)
    assert np.max(np.abs(vs)) <= V + 1e-12
    assert all(abs(a) <= A for _, a in plan)


@pytest.mark.parametrize("p0,v0,target", [(0.0, 0.008, 0.001), (0.0, -0.01, 0.05),
                                          (0.02, 0.01, -0.02), (0.0, 0.005, 0.0)])
def test_profile_from_moving_state_reaches_target_at_rest(p0, v0, target):
    A, V = 0.02, 0.01
    plan = bang_coast_bang(p0, v0, target, A, V)
    p, v, ps, vs = _run(p0, v0, plan)
    assert p == pytest.approx(target, abs=1e-12) and abs(v) < 1e-12
    assert np.max(np.abs(vs)) <= V + 1e-12


def test_acceleration_command_limits_speed_and_brakes_before_the_end_stop():
    A, V, lo, hi = 0.02, 0.01, -0.1, 0.1
    plan, hit = accel_command(0.0, 0.0, 0.05, A, V, lo, hi, 2.0)
    assert "accel" in hit and "speed" in hit
    p, v, _, vs = _run(0.0, 0.0, plan)
    assert max(abs(vs)) <= V + 1e-12 and v == pytest.approx(V)
    # 3 mm from the end stop at 1 cm/s (braking takes 2.5 mm): a braking profile to the stop
    plan, hit = accel_command(0.097, 0.01, 0.02, A, V, lo, hi, 5.0)
    assert "range" in hit
    p, v, ps, _ = _run(0.097, 0.01, plan)
    assert np.max(ps) <= hi + 1e-12 and abs(v) < 1e-12


def test_first_order_actuators():
    plan = to_target(1.0, 1.05, 0.01)
    assert plan == [(pytest.approx(5.0), 0.01)]
    plan, hit = rate_command(1.45, 0.02, 0.01, 0.5, 1.5, 10.0)
    assert hit == ["rate", "range"] and plan == [(pytest.approx(5.0), 0.01)]


def test_out_of_range_commands_are_clipped_and_recorded_once():
    g = load_glider("slocum")
    act = Actuators(g)
    act.command(0.0, Command(rp1=0.5, rudder_deg=45.0))
    act.command(1.0, Command(rp1=0.5, rudder_deg=45.0))   # still saturated: no new event
    assert act.mode["rp1"] == ("target", g.actuators.rp1_range[1])
    assert act.mode["rudder"] == ("target", math.radians(g.actuators.rudder_max_deg))
    kinds = [e[2].split(":")[0] for e in act.events]
    assert sorted(kinds) == ["rp1", "rudder_deg"] and all(e[1] == "saturation" for e in act.events)
    act.command(2.0, Command(rp1=0.0))
    act.command(3.0, Command(rp1=0.5))                     # a new episode: a new event
    assert [e[0] for e in act.events if e[2].startswith("rp1")] == [0.0, 3.0]


def test_plan_merges_channels_into_piecewise_constant_inputs():
    g = load_glider("slocum")
    act = Actuators(g)
    x = np.zeros(L.NX)
    x[L.MB] = 1.0
    act.command(0.0, Command(rp1=0.02, mb=1.05, rudder_deg=10.0))
    segs = act.plan(0.0, x, 100.0)
    ends = [t for t, _ in segs]
    assert ends == sorted(ends) and ends[-1] == 100.0
    # rudder 10 deg at 10 deg/s: 1 s; ballast 0.05 kg at 0.01 kg/s: 5 s; mass 0.02 m: 2.5 s
    assert any(abs(t - 1.0) < 1e-12 for t in ends) and any(abs(t - 5.0) < 1e-12 for t in ends)
    assert any(abs(t - 2.5) < 1e-12 for t in ends)
    # integrate the inputs: each channel ends on its target
    t0, rp, rpd, mb, de = 0.0, 0.0, 0.0, 1.0, 0.0
    for t1, u in segs:
        dt = t1 - t0
        rp, rpd = rp + rpd * dt + 0.5 * u[L.WP][0] * dt * dt, rpd + u[L.WP][0] * dt
        mb += u[L.MB_DOT] * dt
        de += u[L.DELTA_DOT] * dt
        t0 = t1
    assert rp == pytest.approx(0.02, abs=1e-12) and abs(rpd) < 1e-12
    assert mb == pytest.approx(1.05) and math.degrees(de) == pytest.approx(10.0)


def test_rate_commands_flown_stay_inside_the_actuator_limits():
    """A controller asking for too much: clipped, stopped at the ranges, and every limit recorded."""
    from auglab.missions import run_mission

    class Greedy:
        period = 1.0

        def reset(self, glider, trim):
            pass

        def update(self, t, m):
            return Command(wp1=0.1, mb_dot=0.05)   # 5x rp_accel_max, 5x pump_rate

    g = load_glider("slocum")
    a = g.actuators
    r = run_mission(g, {"kind": "sawtooth", "cycles": None, "duration": 200.0}, Greedy())
    ts = r.timeseries
    assert ts.rp1.max() <= a.rp1_range[1] + 1e-9 and ts.rp1.max() > a.rp1_range[1] - 1e-6
    assert ts.rp1_dot.abs().max() <= a.rp_speed_max + 1e-9
    assert ts.mb.max() <= a.mb_range[1] + 1e-9 and ts.mb.max() > a.mb_range[1] - 1e-9
    assert ts.wp1.abs().max() <= a.rp_accel_max and ts.mb_dot.abs().max() <= a.pump_rate
    sat = r.events[r.events.kind == "saturation"].detail
    for what in ("beyond rp_accel_max", "at rp_speed_max", "end of rp1 range",
                 "beyond pump_rate", "end of mb_range"):
        assert sat.str.contains(what).any(), what
    assert (ts.cmd_wp1 == 0.1).all() and ts.cmd_rp1.isna().all()
    assert r.events.kind.iloc[-1] == "end" and "duration" in r.events.detail.iloc[-1]
