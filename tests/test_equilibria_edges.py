"""Edges of ``auglab.equilibria`` the mutation run found unguarded (issue 20): the limit
checks at the limit, the admissible intervals without induced drag, a glider with lift and
moment at zero attack (K_L0, K_M0 != 0: no shipped glider has them), the inverse problem
``straight_glide_for``, the straight spiral, the trim records.  Every glide is checked as an
equilibrium of the right-hand side, not against the code's own numbers."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import yaml

import auglab
from auglab.conf import CONF_DIR
from auglab.equilibria import (actuator_violations, admissible_glide_angles, glide_state,
                               steady_glide, steady_spiral, straight_glide_for)
from auglab.model import layout as L
from auglab.model.dynamics import rhs
from auglab.model.params import pack


def _glider(**hydro):
    d = yaml.safe_load((CONF_DIR / "glider" / "slocum.yaml").read_text())
    d["name"] = "edges"
    d["hydrodynamics"].update(hydro)
    return auglab.load_glider(d)


def _is_equilibrium(g, eq):
    x = glide_state(g, eq)
    dx = np.empty(L.NX)
    rhs(0.0, x, np.zeros(L.NU), pack(g), dx, np.empty((9, 10)))
    assert np.abs(dx[L.V]).max() < 1e-9 and np.abs(dx[L.OMEGA]).max() < 1e-9
    assert math.degrees(-math.atan2(dx[L.IB + 2], dx[L.IB])) == pytest.approx(eq.glide_angle_deg, abs=1e-7)
    assert math.hypot(*x[L.V]) == pytest.approx(eq.speed, rel=1e-12)


@pytest.mark.parametrize("xi", [-25.0, -40.0, 30.0])
def test_lift_and_moment_at_zero_attack_are_in_the_trim(xi):
    g = _glider(K_L0=4.0, K_M0=1.5)
    eq = steady_glide(g, xi, 0.3)
    _is_equilibrium(g, eq)
    plain = steady_glide(_glider(), xi, 0.3)
    assert eq.alpha_deg != pytest.approx(plain.alpha_deg, abs=1e-3)   # K_L0 shifts the attack


def test_admissible_intervals_follow_eq_3_13_and_without_induced_drag_everything_flies():
    """tan(xi_min) = 2 K_D / K_L (a +/- sqrt(a^2 + K_D0 / K_D)), a = K_L0 / K_L (seed eqs.
    3.12-3.13); with K_D = 0 every glide but the horizontal one is admissible."""
    g = _glider(K_L0=2.0)
    h = g.hydro
    a = h.K_L0 / h.K_L
    (dlo, dhi), (ulo, uhi) = admissible_glide_angles(g)
    root = math.sqrt(a * a + h.K_D0 / h.K_D)
    assert (dlo, uhi) == (-90.0, 90.0)
    assert dhi == pytest.approx(math.degrees(math.atan(2 * h.K_D / h.K_L * (a - root))), rel=1e-12)
    assert ulo == pytest.approx(math.degrees(math.atan(2 * h.K_D / h.K_L * (a + root))), rel=1e-12)
    free = _glider(K_D=0.0)            # was ((-90, -90), (90, 90)): no glide at all
    assert admissible_glide_angles(free) == ((-90.0, 0.0), (0.0, 90.0))
    for xi in (-10.0, -25.0, 15.0):
        _is_equilibrium(free, steady_glide(free, xi, 0.3))
    tiny = _glider(K_D=0.5)                                  # a little induced drag: wide open
    (_, d_t), (u_t, _) = admissible_glide_angles(tiny)
    assert -10.0 < d_t < 0.0 < u_t < 10.0


def test_a_glide_at_exactly_its_admissible_limit_is_refused():
    g = auglab.load_glider("slocum")
    (_, dhi), (ulo, _) = admissible_glide_angles(g)
    for xi in (dhi, ulo):
        with pytest.raises(auglab.ConfigError, match="glide"):
            steady_glide(g, xi, 0.3)
    for xi in (dhi - 1e-6, ulo + 1e-6):
        steady_glide(g, xi, 0.3)


def test_limits_are_inclusive_to_round_off():
    g = auglab.load_glider("slocum")
    lo, hi = g.actuators.mb_range
    assert not actuator_violations(g, mb=lo) and not actuator_violations(g, mb=hi)
    assert not actuator_violations(g, mb=lo - 1e-12) and not actuator_violations(g, mb=hi + 1e-12)
    (v,) = actuator_violations(g, mb=hi + 1e-6)
    assert "mb" in str(v)
    (v,) = actuator_violations(g, mb=lo - 1e-6)
    r_lo, r_hi = g.actuators.rp1_range
    assert not actuator_violations(g, rp1=r_lo) and len(actuator_violations(g, rp1=r_hi + 1e-6)) == 1


def test_trim_records_are_frozen_and_within_limits_by_default():
    g = auglab.load_glider("slocum")
    eq = steady_glide(g, -25.0, 0.3)
    assert eq.within_limits is True and eq.violated == ()
    assert eq.as_dict() == {f.name: getattr(eq, f.name) for f in dataclasses.fields(eq)}
    with pytest.raises(dataclasses.FrozenInstanceError):
        eq.mb = 0.0
    sp = steady_spiral(g, -25.0, 0.3, rudder_deg=15.0)
    assert sp.within_limits is True
    assert sp.as_dict()["radius"] == sp.radius
    with pytest.raises(dataclasses.FrozenInstanceError):
        sp.radius = 0.0


def test_a_spiral_without_a_turn_is_the_straight_glide():
    g = auglab.load_glider("slocum")
    sp = steady_spiral(g, -25.0, 0.3)
    assert sp.radius == math.inf and sp.yaw_rate_deg_s == pytest.approx(0.0, abs=1e-9)
    eq = steady_glide(g, -25.0, 0.3)
    assert sp.pitch_deg == pytest.approx(eq.pitch_deg, abs=1e-7)


@pytest.mark.parametrize("name, xi, V", [("slocum", -25.0, 0.3), ("slocum", 25.0, 0.3),
                                         ("slocum", -40.0, 0.25), ("seaglider", -20.0, 0.25),
                                         ("spray", 21.8, 0.2693)])
def test_straight_glide_for_inverts_steady_glide(name, xi, V):
    """Holding the trim's ballast and moving-mass position, the glider flies that glide (the
    stable one): the inverse problem gives back angle and speed, an equilibrium of rhs."""
    g = auglab.load_glider(name)
    eq = steady_glide(g, xi, V)
    back = straight_glide_for(g, eq.mb, eq.rp1)
    assert back.glide_angle_deg == pytest.approx(xi, abs=1e-6)
    assert back.speed == pytest.approx(V, rel=1e-6)
    assert back.m0 == pytest.approx(eq.m0, rel=1e-9)
    _is_equilibrium(g, back)


def test_straight_glide_for_refuses_neutral_buoyancy_and_unreachable_trims():
    g = auglab.load_glider("slocum")
    neutral = g.m - (g.m_h + g.m_bar + g.m_w)
    with pytest.raises(auglab.ConfigError):
        straight_glide_for(g, neutral, g.r_p[0])
    eq = steady_glide(g, -25.0, 0.3)
    with pytest.raises(auglab.ConfigError, match="rp1") as e:
        straight_glide_for(g, eq.mb, -0.5)                   # 50 cm aft: nose up, yet heavy
    import re
    lo, hi = (float(v) for v in re.search(r"rp1 from ([-+.0-9e]+) to ([-+.0-9e]+) m", str(e.value)).groups())
    assert lo < eq.rp1 < hi                                  # the range it names holds the -25 deg trim
    steep = straight_glide_for(g, eq.mb, 0.5)                # 50 cm forward: a near-vertical dive
    assert steep.glide_angle_deg < -80.0
    _is_equilibrium(g, steep)


# --------------------------------------------------------------------------- mutation survivors
def test_glides_without_induced_drag_or_with_little_of_it_are_equilibria():
    """The K_D = 0 branch of eq. 3.14 (alpha = -(K_D0 cot xi + K_L0) / K_L) with lift at zero
    attack, and a small K_D (the quadratic's branch), each an equilibrium of the rhs."""
    for g in (_glider(K_D=0.0, K_L0=4.0), _glider(K_D=0.5), _glider(K_D=0.5, K_L0=4.0)):
        for xi in (-25.0, 30.0):
            _is_equilibrium(g, steady_glide(g, xi, 0.3))


@pytest.mark.parametrize("xi", [-90.0, 90.0])
def test_a_vertical_glide_is_refused(xi):
    g = auglab.load_glider("slocum")
    with pytest.raises(auglab.ConfigError, match="glide_angle_deg"):
        steady_glide(g, xi, 0.3)


def test_result_records_default_to_within_limits_and_violations_are_frozen():
    from auglab.equilibria import LimitViolation, SteadyGlide, SteadySpiral
    eq = SteadyGlide(glide_angle_deg=-25.0, speed=0.3, alpha_deg=-2.0, pitch_deg=-27.0, v1=0.3,
                     v3=-0.01, mb=1.0, m0=0.1, rp1=0.01, rp3=0.005)
    assert eq.within_limits is True and eq.violated == ()
    sp = SteadySpiral(roll_deg=0, pitch_deg=0, alpha_deg=0, sideslip_deg=0, speed=0.3,
                      yaw_rate_deg_s=0, sink_rate=0, radius=math.inf, horizontal_speed=0.3,
                      glide_angle_deg=-25, v=(0.3, 0, 0), omega=(0, 0, 0), rp=(0, 0, 0), mb=1.0,
                      rudder_deg=0.0)
    assert sp.within_limits is True and sp.violated == () and sp.roll_angle_deg == 0.0
    (v,) = actuator_violations(auglab.load_glider("slocum"), mb=99.0)
    assert isinstance(v, LimitViolation)
    with pytest.raises(dataclasses.FrozenInstanceError):
        v.value = 0.0


@pytest.mark.parametrize("bad", [True, math.nan, math.inf, "5"])
def test_held_inputs_must_be_finite_numbers(bad):
    g = auglab.load_glider("slocum")
    eq = steady_glide(g, -25.0, 0.3)
    with pytest.raises(auglab.ConfigError) as e:
        glide_state(g, eq, rudder_deg=bad)
    assert e.value.field == "rudder_deg"
    with pytest.raises(auglab.ConfigError) as e:
        steady_spiral(g, -25.0, 0.3, rp2=bad)
    assert e.value.field == "rp2"


@pytest.mark.parametrize("bad", [math.nan, math.inf, "heavy"])
def test_steady_motion_names_a_net_buoyancy_that_is_not_a_number(bad):
    from auglab.equilibria import steady_motion
    g = auglab.load_glider("slocum")
    with pytest.raises(auglab.ConfigError) as e:
        steady_motion(g, m0=bad)
    assert e.value.field == "m0"


@pytest.mark.parametrize("kw", [{"rp2": 1.0}, {"rp2": 0.3, "steps": 1}])
def test_a_spiral_the_continuation_cannot_reach_is_refused_not_returned(kw):
    """Whatever the solver does, steady_spiral returns an equilibrium of the rhs or raises
    InadmissibleGlideError naming the inputs (rp2 = 1 m lateral offset; one continuation step
    to a 30 cm offset)."""
    from auglab.equilibria import spiral_state
    g = auglab.load_glider("slocum")
    try:
        sp = steady_spiral(g, -25.0, 0.3, beyond_limits=True, **kw)
    except auglab.ConfigError as e:
        assert e.value["rp2"] == kw["rp2"] and "no steady spiral" in str(e)
        return
    dx = np.empty(L.NX)
    rhs(0.0, spiral_state(g, sp), np.zeros(L.NU), pack(g), dx, np.empty((9, 10)))
    assert np.abs(dx[L.V]).max() < 1e-9 and np.abs(dx[L.OMEGA]).max() < 1e-9


def test_a_solve_hybr_cannot_refine_further_is_judged_by_its_residual(monkeypatch):
    """A tolerance below round-off (tol = 1e-15): scipy's hybr stops with "no further
    improvement in the approximate solution is possible" and reports no success, at a
    residual of round-off.  The continuation judges a step by its residual (refused only
    above 1e-9), so the spiral is returned, and it is an equilibrium of the rhs."""
    import scipy.optimize
    from auglab.equilibria import spiral_state
    root, reported = scipy.optimize.root, []

    def spy(*args, **kw):
        sol = root(*args, **kw)
        reported.append(sol.success)
        return sol
    monkeypatch.setattr(scipy.optimize, "root", spy)
    g = auglab.load_glider("slocum")
    sp = steady_spiral(g, -25.0, 0.3, rudder_deg=15.0, tol=1e-15)
    assert reported and not all(reported)            # the case: hybr said it did not succeed
    dx = np.empty(L.NX)
    rhs(0.0, spiral_state(g, sp), np.zeros(L.NU), pack(g), dx, np.empty((9, 10)))
    assert np.abs(dx[L.V]).max() < 1e-9 and np.abs(dx[L.OMEGA]).max() < 1e-9
    assert sp.radius == pytest.approx(steady_spiral(g, -25.0, 0.3, rudder_deg=15.0).radius,
                                      rel=1e-9)


def test_spiral_state_is_steady_at_the_given_position_and_heading():
    from auglab.equilibria import spiral_state
    from auglab.model.frames import euler_from_rotation, rotation_from_quaternion
    g = auglab.load_glider("slocum")
    sp = steady_spiral(g, -25.0, 0.3, rudder_deg=15.0)
    x = spiral_state(g, sp, position=(1.0, 2.0, 30.0), heading_deg=60.0)
    assert list(x[L.B]) == [1.0, 2.0, 30.0]
    phi, theta, psi = euler_from_rotation(rotation_from_quaternion(*x[L.Q]))
    assert (math.degrees(phi), math.degrees(theta), math.degrees(psi)) == pytest.approx(
        (sp.roll_deg, sp.pitch_deg, 60.0), abs=1e-9)
    dx = np.empty(L.NX)
    rhs(0.0, x, np.zeros(L.NU), pack(g), dx, np.empty((9, 10)))
    assert np.abs(dx[L.V]).max() < 1e-9 and np.abs(dx[L.OMEGA]).max() < 1e-9
    assert dx[L.IB + 2] == pytest.approx(sp.sink_rate, rel=1e-9)


def test_straight_glide_for_finds_a_root_that_lies_exactly_on_its_grid():
    """rp1 chosen as the trim at one of the grid's angles (f = 0 exactly there, no sign
    change on either side): that glide is found."""
    g = auglab.load_glider("slocum")
    (dlo, dhi), _ = admissible_glide_angles(g)
    eps = 1e-6 * (dhi - dlo)
    xis = np.linspace(dlo + eps, dhi - eps, 721)
    k = int(np.argmin(np.abs(xis + 25.0)))
    mb = steady_glide(g, xis[k], 0.3).mb
    m0 = mb + g.m_h + g.m_bar + g.m_w - g.m
    speed = math.sqrt(m0 / steady_glide(g, xis[k], 1.0).m0)
    rp1 = steady_glide(g, xis[k], speed).rp1
    back = straight_glide_for(g, mb, rp1)
    assert back.glide_angle_deg == pytest.approx(xis[k], abs=1e-9)
    assert back.speed == pytest.approx(0.3, rel=1e-9)


def test_the_unreachable_trim_message_names_the_reachable_range():
    """The range the refusal names is the reachable one: its finite end (the other runs off
    towards the vertical glide, where rp1 grows like tan(theta)) is a trim the glider flies."""
    import re
    g = auglab.load_glider("slocum")
    for xi, ask in ((-25.0, -0.5), (25.0, 0.5)):       # heavy asked aft, light asked forward
        eq = steady_glide(g, xi, 0.3)
        with pytest.raises(auglab.ConfigError) as e:
            straight_glide_for(g, eq.mb, ask)
        lo, hi = (float(v) for v in re.search(r"rp1 from ([-+.0-9e]+) to ([-+.0-9e]+) m",
                                              str(e.value)).groups())
        assert lo < eq.rp1 < hi and not lo <= ask <= hi
        end = lo + 2e-3 if abs(lo) < abs(hi) else hi - 2e-3
        assert abs(end) < 1.0
        assert straight_glide_for(g, eq.mb, end).rp1 == pytest.approx(end, abs=1e-7)


@pytest.mark.parametrize("name,xi,V", [("slocum", -25.0, 0.3), ("slocum", 30.0, 0.3),
                                       ("seaglider", -20.0, 0.25)])
def test_planar_stability_is_the_planar_block_of_the_linearisation(name, xi, V):
    """The largest real part of the (theta, Omega2, v1, v3) poles with actuators held equals
    that of the same block of ``auglab.analysis.linearization.linearize`` (its own
    Jacobian): the vertical plane is invariant at a wings-level trim."""
    from auglab.analysis.linearization import linearize
    from auglab.equilibria import _planar_max_real
    g = auglab.load_glider(name)
    eq = steady_glide(g, xi, V)
    sys = linearize(g, eq)
    idx = [list(sys.state_labels).index(s) for s in ("theta", "Omega2", "v1", "v3")]
    A = np.asarray(sys.A)[np.ix_(idx, idx)]
    ref = float(np.max(np.linalg.eigvals(A).real))
    assert _planar_max_real(g, eq) == pytest.approx(ref, rel=1e-4, abs=1e-7)
