"""Physics checks of the 6-DOF model: invariants, symmetry, equilibria, frames.

Every expected value here comes from physics (conservation laws, symmetry) or
from the equilibrium solvers, which are independent of the time integration.
"""
import math

import numpy as np
import pytest

import auglab
from auglab.model import layout as L
from auglab.model.dynamics import kinetic_energy, potential_energy, total_momenta
from auglab.model.frames import euler_matrix_J1, rotation_from_quaternion
from auglab.model.params import pack
from auglab.simulation import Plant, initial_state, input_vector

TIGHT = dict(rtol=1e-12, atol=1e-14)


def _tumbling_state(glider):
    return initial_state(glider, attitude_deg=(20.0, -30.0, 40.0), velocity=(0.3, 0.05, 0.1),
                         omega=(0.05, 0.1, -0.03), rp=(0.02, 0.01, 0.05))


def test_energy_conserved_without_hydrodynamics(slocum):
    """Hydrodynamics off, internal masses held: T + U is constant (drift <= 1e-9 over 1000 s)."""
    x0 = _tumbling_state(slocum)
    p = pack(slocum, hydrodynamics=False)
    plant = Plant(slocum, x0, dt_out=10.0, hydrodynamics=False, **TIGHT)
    plant.advance(1000.0, input_vector())
    rows = plant.output()
    E = np.array([kinetic_energy(r[1:], p) + potential_energy(r[1:], p) for r in rows])
    # scale: initial kinetic energy plus the depth of the moving mass's potential well
    scale = kinetic_energy(x0, p) + slocum.m_bar * slocum.g * np.linalg.norm(x0[L.RP])
    drift = np.max(np.abs(E - E[0])) / scale
    assert rows[-1, 0] == 1000.0
    assert drift <= 1e-9, f"relative energy drift {drift:.3e}"
    # the motion is not trivial: kinetic energy is exchanged with potential
    T = np.array([kinetic_energy(r[1:], p) for r in rows])
    assert (T.max() - T.min()) / scale > 1e-2


def test_momenta_conserved_with_moving_mass_driven(slocum):
    """Gravity and hydrodynamics off, moving mass driven along x and y: the inertial linear and
    angular impulse of glider + fluid + internal masses are conserved."""
    x0 = _tumbling_state(slocum)
    p = pack(slocum, hydrodynamics=False, gravity=False)
    plant = Plant(slocum, x0, dt_out=1.0, hydrodynamics=False, gravity=False, **TIGHT)
    P0, H0 = map(np.array, total_momenta(x0, p))
    a = 0.004
    # rest -> rest profiles in x and y (piecewise-constant accelerations)
    schedule = [(0, (a, -a, 0)), (5, (-a, a, 0)), (15, (a, -a, 0)), (20, (0, 0, 0)),
                (40, (0, a, 0)), (50, (0, -a, 0)), (60, (0, 0, 0))]
    for i, (_, w) in enumerate(schedule):
        te = schedule[i + 1][0] if i + 1 < len(schedule) else 200.0
        plant.advance(te, input_vector({"wp1": w[0], "wp2": w[1], "wp3": w[2]}))
    rows = plant.output()
    moved = np.ptp(rows[:, 1 + L.IRP]) + np.ptp(rows[:, 1 + L.IRP + 1])
    assert moved > 0.05
    errP = max(np.linalg.norm(np.array(total_momenta(r[1:], p)[0]) - P0) for r in rows)
    errH = max(np.linalg.norm(np.array(total_momenta(r[1:], p)[1]) - H0) for r in rows)
    assert errP / np.linalg.norm(P0) <= 1e-9, errP
    assert errH / np.linalg.norm(H0) <= 1e-9, errH


def test_symmetric_start_stays_planar(slocum):
    """A glider started symmetric, with symmetric commands, never leaves the vertical plane."""
    eq = auglab.steady_glide(slocum, -25.0, 0.3)
    x0 = auglab.glide_state(slocum, eq)
    x0[L.Q] = initial_state(slocum, attitude_deg=(0.0, eq.pitch_deg + 8.0, 0.0))[L.Q]
    plant = Plant(slocum, x0, dt_out=5.0, rtol=1e-9, atol=1e-12)
    up = auglab.steady_glide(slocum, 25.0, 0.3)
    # dive, then pump and shift the mass to climb: moving mass and ballast exercised
    plant.advance(600.0, input_vector())
    plant.advance(605.0, input_vector({"wp1": -0.002, "mb_dot": (up.mb - eq.mb) / 20}))
    plant.advance(610.0, input_vector({"wp1": 0.002, "mb_dot": (up.mb - eq.mb) / 20}))
    plant.advance(620.0, input_vector({"mb_dot": (up.mb - eq.mb) / 20}))
    plant.advance(2000.0, input_vector())
    df = auglab.simulation.state_table(plant.output())
    assert df.t.iloc[-1] == 2000.0
    assert df.z_dot.iloc[-1] < 0 < df.z_dot.iloc[10]  # it dived and then climbed
    for col in ("y", "phi", "psi", "v2", "Omega1", "Omega3", "rp2"):
        assert np.max(np.abs(df[col])) <= 1e-12, col


def test_steady_glide_is_an_equilibrium_and_attracts(slocum):
    eq = auglab.steady_glide(slocum, -25.0, 0.3)
    x0 = auglab.glide_state(slocum, eq)
    df = auglab.simulate(slocum, x0, 1000.0, dt_out=10.0, rtol=1e-10, atol=1e-12)
    xe = df.attrs["x_end"]
    keep = np.r_[L.IQ:L.IQ + 4, L.IOM:L.IV + 3, L.IRP:L.IRPD + 3, L.MB]
    assert np.max(np.abs(xe[keep] - x0[keep])) <= 1e-8
    # the track is the straight glide at the glide angle
    assert math.isclose(math.degrees(df.glide_angle.iloc[-1]), -25.0, abs_tol=1e-6)
    # 5 deg off in pitch: it returns
    x1 = x0.copy()
    x1[L.Q] = initial_state(slocum, attitude_deg=(0.0, eq.pitch_deg + 5.0, 0.0))[L.Q]
    df = auglab.simulate(slocum, x1, 1500.0, dt_out=5.0, rtol=1e-9, atol=1e-12)
    th = np.degrees(df.theta.to_numpy())
    assert np.max(np.abs(th[:20] - eq.pitch_deg)) > 2.0
    assert abs(th[-1] - eq.pitch_deg) < 1e-3
    assert abs(df.speed.iloc[-1] - 0.3) < 1e-5


@pytest.mark.parametrize("rudder_deg,rp2", [(15.0, 0.0), (25.0, 0.0), (0.0, 0.02)])
def test_simulation_converges_to_steady_spiral(slocum, rudder_deg, rp2):
    """With r_p, m_b and delta held, the glide from the straight trim converges to steady_spiral."""
    sp = auglab.steady_spiral(slocum, -25.0, 0.3, rudder_deg=rudder_deg, rp2=rp2)
    eq = auglab.steady_glide(slocum, -25.0, 0.3)
    x0 = auglab.glide_state(slocum, eq)
    x0[L.DELTA] = math.radians(rudder_deg)
    x0[L.IRP + 1] = rp2
    df = auglab.simulate(slocum, x0, 3000.0, dt_out=1.0, rtol=1e-9, atol=1e-12)
    end = df.iloc[-1]
    # yaw rate from the Euler kinematics J2: psi' = (sin phi Omega2 + cos phi Omega3) / cos theta
    psi_dot = (math.sin(end.phi) * end.Omega2 + math.cos(end.phi) * end.Omega3) / math.cos(end.theta)
    radius = math.hypot(end.x_dot, end.y_dot) / abs(psi_dot)
    assert abs(radius / sp.radius - 1) < 0.005, (radius, sp.radius)
    for col, ref in (("phi", sp.roll_deg), ("theta", sp.pitch_deg), ("alpha", sp.alpha_deg),
                     ("beta", sp.sideslip_deg)):
        assert abs(math.degrees(end[col]) - ref) < 0.05, (col, math.degrees(end[col]), ref)
    assert abs(end.speed - sp.speed) < 1e-4
    assert math.copysign(1, psi_dot) == math.copysign(1, sp.yaw_rate_deg_s)
    # the equilibrium rotates about the vertical: Omega is parallel to R^T k
    R = np.array(rotation_from_quaternion(*df.attrs["x_end"][L.Q]))
    om = df.attrs["x_end"][L.OMEGA]
    assert np.linalg.norm(np.cross(om, R.T @ [0, 0, 1])) < 1e-6 * np.linalg.norm(om) + 1e-12


def test_spiral_direction_and_mirror(slocum):
    """Rudder to starboard turns to starboard; reversing the lateral mass mirrors the turn."""
    right = auglab.steady_spiral(slocum, -25.0, 0.3, rudder_deg=20.0)
    assert right.yaw_rate_deg_s > 0
    a = auglab.steady_spiral(slocum, -25.0, 0.3, rp2=0.02)
    b = auglab.steady_spiral(slocum, -25.0, 0.3, rp2=-0.02)
    assert math.isclose(a.roll_deg, -b.roll_deg, rel_tol=1e-9)
    assert math.isclose(a.yaw_rate_deg_s, -b.yaw_rate_deg_s, rel_tol=1e-9)
    assert math.isclose(a.radius, b.radius, rel_tol=1e-9)
    assert a.roll_deg > 0  # the mass to starboard rolls the glider to starboard


def test_frames_orthonormal_and_match_seed_J1(slocum):
    x0 = _tumbling_state(slocum)
    df = auglab.simulate(slocum, x0, 500.0, dt_out=2.0, rtol=1e-6, atol=1e-8)
    worst = 0.0
    for q0, q1, q2, q3, phi, th, psi in df[["q0", "q1", "q2", "q3", "phi", "theta", "psi"]].to_numpy():
        R = np.array(rotation_from_quaternion(q0, q1, q2, q3))
        worst = max(worst, np.max(np.abs(R.T @ R - np.eye(3))))
        # the Euler angles reported are those of the seed's J1 (with the standard (3,2) entry)
        assert np.allclose(euler_matrix_J1(phi, th, psi), R, atol=1e-12)
    assert worst <= 1e-12
    assert abs(np.linalg.norm(df[["q0", "q1", "q2", "q3"]].to_numpy(), axis=1) - 1).max() < 1e-5  # |q| held near one to the tolerance


def test_euler_rates_follow_J2(slocum):
    """d(phi, theta, psi)/dt = J2(eta2) Omega (seed eq. 2.4), checked by finite differences."""
    x0 = _tumbling_state(slocum)
    df = auglab.simulate(slocum, x0, 20.0, dt_out=0.01, rtol=1e-12, atol=1e-14)
    i = 1000
    r = df.iloc[i]
    d = (df.iloc[i + 1][["phi", "theta", "psi"]].to_numpy(float)
         - df.iloc[i - 1][["phi", "theta", "psi"]].to_numpy(float)) / 0.02
    sf, cf, tt, ct = math.sin(r.phi), math.cos(r.phi), math.tan(r.theta), math.cos(r.theta)
    J2 = np.array([[1, sf * tt, cf * tt], [0, cf, -sf], [0, sf / ct, cf / ct]])
    assert np.allclose(d, J2 @ r[["Omega1", "Omega2", "Omega3"]].to_numpy(float), atol=1e-6)


def test_start_from_rest_sinks_without_nan(slocum):
    x0 = initial_state(slocum, mb=1.3)  # 0.3 kg heavy, level, at rest
    df = auglab.simulate(slocum, x0, 600.0, dt_out=1.0, rtol=1e-6, atol=1e-9)
    assert np.isfinite(df.drop(columns=[]).to_numpy(float)).all()
    assert df.z.iloc[-1] > 10.0 and df.z_dot.iloc[-1] > 0
    # neutrally buoyant at rest with the masses centred: nothing moves
    x0 = initial_state(slocum)
    df = auglab.simulate(slocum, x0, 100.0, dt_out=10.0)
    assert np.max(np.abs(df[["x", "z", "v1", "v3", "theta"]].to_numpy())) < 1e-12
