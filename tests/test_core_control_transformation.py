"""The control transformation against an independent total-momentum formulation.

The reference model is written here from scratch (issue #2, test 8): the total
impulse of glider + fluid + point masses,
    P  = M v + sum_i m_i (v + Omega x r_i + r_i')
    Pi = J Omega + sum_i r_i x m_i (v + Omega x r_i + r_i'),
obeys the Kirchhoff equations  P' = P x Omega + F,  Pi' = Pi x Omega + P x v + T
(forces: net weight at the CoB, each mass's weight at r_i, hydrodynamics).  With
the point-mass motion prescribed (r_i'' = w_i), (v', Omega') follow from the full
generalised mass matrix.  No internal force appears, so nothing of the block
system F u = w - Z is reused.
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import auglab
from auglab.model import layout as L
from auglab.simulation import Plant, initial_state, input_vector


def hat(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def hydro_reference(g, v, om, delta):
    """Lift/drag/side force in the flow frame rotated to the body; body-frame moments (seed 2.14-2.23)."""
    h, r = g.hydro, g.rudder
    V = np.linalg.norm(v)
    alpha = math.atan2(v[2], v[0])
    beta = math.asin(v[1] / V)
    D = (h.K_D0 + h.K_D * alpha ** 2 + r.K_D_delta * delta ** 2) * V ** 2
    SF = (h.K_beta * beta + r.K_SF_delta * delta) * V ** 2
    Lf = (h.K_L0 + h.K_L * alpha) * V ** 2
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    R_BC = np.array([[ca * cb, -ca * sb, -sa], [sb, cb, 0], [sa * cb, -sa * sb, ca]])
    F = R_BC @ np.array([-D, SF, -Lf])
    T = np.array([(h.K_MR * beta + h.K_q1 * om[0]) * V ** 2,
                  (h.K_M0 + h.K_M * alpha + h.K_q2 * om[1]) * V ** 2,
                  (h.K_MY * beta + h.K_q3 * om[2] + r.K_MY_delta * delta) * V ** 2])
    return F, T


def reference_rhs(g, w_of_t, mb, delta):
    M = np.diag(g.M)
    J = np.diag(g.J)
    m_fixed = [(mb, np.array(g.r_b)), (g.m_w, np.array(g.r_w))]

    def f(t, s):
        Rm = s[0:9].reshape(3, 3)
        v, om = s[12:15], s[15:18]
        rp, rpd = s[18:21], s[21:24]
        wp = w_of_t(t)
        k = Rm.T @ np.array([0.0, 0.0, 1.0])
        masses = [(g.m_bar, rp, rpd, wp)] + [(m, r, np.zeros(3), np.zeros(3)) for m, r in m_fixed]
        mt = g.m_h + sum(m for m, *_ in masses)
        P = M @ v
        Pi = J @ om
        MM = np.zeros((6, 6))
        MM[:3, :3] = M
        MM[3:, 3:] = J
        Mdot_q = np.zeros(6)
        drive = np.zeros(6)
        T = np.zeros(3)
        for m, r, rd, w in masses:
            vel = v + np.cross(om, r) + rd
            P = P + m * vel
            Pi = Pi + m * np.cross(r, vel)
            MM[:3, :3] += m * np.eye(3)
            MM[:3, 3:] += -m * hat(r)
            MM[3:, :3] += m * hat(r)
            MM[3:, 3:] += -m * hat(r) @ hat(r)
            Mdot = np.zeros((6, 6))
            Mdot[:3, 3:] = -m * hat(rd)
            Mdot[3:, :3] = m * hat(rd)
            Mdot[3:, 3:] = -m * (hat(rd) @ hat(r) + hat(r) @ hat(rd))
            Mdot_q += Mdot @ np.r_[v, om]
            drive += np.r_[m * w, m * np.cross(r, w)]
            T += m * g.g * np.cross(r, k)
        Fh, Th = hydro_reference(g, v, om, delta)
        F = (mt - g.m) * g.g * k + Fh
        T = T + Th
        Pdot = np.cross(P, om) + F
        Pidot = np.cross(Pi, om) + np.cross(P, v) + T
        acc = np.linalg.solve(MM, np.r_[Pdot, Pidot] - Mdot_q - drive)
        return np.r_[(Rm @ hat(om)).ravel(), Rm @ v, acc, rpd, wp]

    return f


@pytest.mark.parametrize("with_offset_mass", [False, True])
def test_control_transformation_matches_total_momentum_model(slocum, with_offset_mass):
    g = slocum
    if with_offset_mass:  # a 0.5 kg offset mass aft and below: the full 3-mass block system
        g = slocum.replace(m_w=0.5, m_h=slocum.m_h - 0.5, r_w=(-0.2, 0.0, 0.03), r_b=(0.1, 0.0, 0.0))
    eq = auglab.steady_glide(slocum, -25.0, 0.3)
    delta = math.radians(10.0)
    x0 = initial_state(g, attitude_deg=(3.0, eq.pitch_deg, 10.0), velocity=(eq.v1, 0.01, eq.v3),
                       omega=(0.01, -0.02, 0.015), rp=(eq.rp1, 0.0, eq.rp3), mb=eq.mb,
                       delta_deg=10.0)
    a = 0.003
    switches = [0.0, 4.0, 12.0, 16.0, 30.0, 36.0, 48.0, 54.0]
    accels = [(a, 0, 0), (-a, 0, 0), (a, 0, 0), (0, 0, 0), (0, a, 0), (0, -a, 0), (0, a, 0), (0, 0, 0)]

    def w_of_t(t):
        i = max(k for k, ts in enumerate(switches) if ts <= t)
        return np.array(accels[i], dtype=float)

    plant = Plant(g, x0, dt_out=1.0, rtol=1e-11, atol=1e-13)
    t_end = 120.0
    bounds = switches[1:] + [t_end]
    for te, w in zip(bounds, accels):
        plant.advance(te, input_vector({"wp1": w[0], "wp2": w[1], "wp3": w[2]}))
    ours = plant.output()

    Rm0 = np.array(auglab.model.frames.rotation_from_quaternion(*x0[L.Q]))
    s0 = np.r_[Rm0.ravel(), x0[L.B], x0[L.V], x0[L.OMEGA], x0[L.RP], x0[L.RP_DOT]]
    f = reference_rhs(g, w_of_t, eq.mb, delta)
    ref = np.empty((0, s0.size))
    s = s0
    for ts, te in zip(switches, bounds):  # integrate piece by piece across the switches
        sol = solve_ivp(f, (ts, te), s, method="DOP853", rtol=1e-12, atol=1e-14,
                        t_eval=np.arange(math.ceil(ts), math.floor(te) + 1e-9, 1.0))
        ref = np.vstack([ref, sol.y.T[:-1] if te != t_end else sol.y.T])
        s = sol.y[:, -1]
    assert len(ref) == len(ours)
    moved = np.ptp(ours[:, 1 + L.IRP]) + np.ptp(ours[:, 1 + L.IRP + 1])
    assert moved > 0.03
    v_err = np.max(np.abs(ours[:, 1 + L.IV:1 + L.IV + 3] - ref[:, 12:15]))
    w_err = np.max(np.abs(ours[:, 1 + L.IOM:1 + L.IOM + 3] - ref[:, 15:18]))
    b_err = np.max(np.abs(ours[:, 1 + L.IB:1 + L.IB + 3] - ref[:, 9:12]))
    R_err = max(np.max(np.abs(np.array(auglab.model.frames.rotation_from_quaternion(*row[1:5]))
                              - r[0:9].reshape(3, 3))) for row, r in zip(ours, ref))
    assert v_err < 1e-8 and w_err < 1e-8, (v_err, w_err)
    assert b_err < 1e-6 and R_err < 1e-8, (b_err, R_err)
