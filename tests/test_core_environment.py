"""The water in the core model: a uniform current shifts the track, m(z) changes the buoyancy."""
import math

import numpy as np

import auglab
from auglab.model import layout as L
from auglab.model.dynamics import rhs
from auglab.model.params import pack


def test_uniform_current_adds_c_t_to_the_track(slocum):
    """Galilean invariance (Graver 2005's uniform current): motion relative to the water is
    unchanged and the inertial track is the still-water track plus c t."""
    eq = auglab.steady_glide(slocum, -25.0, 0.3)
    x0 = auglab.glide_state(slocum, eq)
    x0[L.Q] = auglab.initial_state(slocum, attitude_deg=(2.0, eq.pitch_deg + 4.0, 0.0))[L.Q]
    x0[L.DELTA] = math.radians(15.0)
    c = np.array([0.12, -0.05, 0.01])
    kw = dict(dt_out=5.0, rtol=1e-10, atol=1e-12)
    still = auglab.simulate(slocum, x0, 1500.0, **kw)
    moving = auglab.simulate(slocum, x0, 1500.0, current=("uniform", c), **kw)
    t = still.t.to_numpy()
    shift = moving[["x", "y", "z"]].to_numpy() - still[["x", "y", "z"]].to_numpy()
    assert np.allclose(shift, np.outer(t, c), atol=1e-7)
    rel = ["phi", "theta", "psi", "v1", "v2", "v3", "Omega1", "Omega2", "Omega3"]
    assert np.allclose(moving[rel].to_numpy(), still[rel].to_numpy(), atol=1e-10)


def test_depth_profile_and_grid_currents_are_interpolated(slocum):
    x = auglab.initial_state(slocum, position=(10.0, 20.0, 30.0))
    dx = np.empty(L.NX)
    work = np.empty((9, 10))
    z = np.array([0.0, 50.0, 100.0])
    p = pack(slocum, current=("profile", z, [0.0, 0.2, 0.4], [0.1, 0.1, 0.1], [0.0, 0.0, 0.0]))
    rhs(0.0, x, np.zeros(L.NU), p, dx, work)
    assert np.allclose(dx[L.B], [0.12, 0.1, 0.0], atol=1e-15)  # at rest: b' = v_c(30 m)
    gx, gy, gz, gt = np.array([0.0, 100.0]), np.array([0.0, 40.0]), np.array([0.0, 60.0]), np.array([0.0])
    X, Y, Z = np.meshgrid(gx, gy, gz, indexing="ij")
    U = (0.001 * X + 0.002 * Y + 0.003 * Z)[..., None]  # linear: trilinear interpolation is exact
    p = pack(slocum, current=("grid", gx, gy, gz, gt, U, 2 * U, 0 * U))
    rhs(0.0, x, np.zeros(L.NU), p, dx, work)
    u = 0.001 * 10 + 0.002 * 20 + 0.003 * 30
    assert np.allclose(dx[L.B], [u, 2 * u, 0.0], atol=1e-15)


def test_displaced_mass_table_sets_the_net_buoyancy(slocum):
    """m0 = m_t - m(z): with m(z) from the table the vertical acceleration at rest is m0 g / m3."""
    x = auglab.initial_state(slocum, position=(0.0, 0.0, 75.0))  # neutral with constant m
    z = np.array([0.0, 100.0])
    m = np.array([50.0, 49.9])  # loses 0.1 kg of buoyancy over 100 m
    p = pack(slocum, mass_table=(z, m))
    dx = np.empty(L.NX)
    rhs(0.0, x, np.zeros(L.NU), p, dx, np.empty((9, 10)))
    m0 = slocum.m_t - 49.925
    # at rest, level, masses on the vertical axis: only heave; the ballast and moving mass
    # accelerate with the hull, so the whole system mass plus the added mass resists it
    m3 = slocum.m_h + slocum.m_f[2] + slocum.m_b + slocum.m_bar
    assert math.isclose(dx[L.IV + 2], m0 * slocum.g / m3, rel_tol=1e-12)
