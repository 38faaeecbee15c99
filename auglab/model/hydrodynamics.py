"""Hydrodynamic forces and moments (the seed's "Hydrodynamic Forces",
"Moments" and "Using a Rudder"; Graver 2005, ch. 2; Leonard & Graver 2001).

Lift, drag and side force act in the flow (current) frame and are rotated
into the body frame by R_BC(alpha, beta).  The moments M_DL1..3 are body-frame
components, as in the seed.

Every force is (coefficient x angle) x V^2 with bounded angles, so all of them
go to zero continuously (with a zero gradient) as the speed goes to zero: a
glider can start from rest.
"""
import math

from auglab.model import layout as L
from auglab.model._jit import njit


@njit
def flow_angles(v):
    """Angle of attack alpha = atan2(v3, v1), sideslip beta = asin(v2/V), speed V.

    beta is computed as atan2(v2, sqrt(v1^2 + v3^2)), equal to asin(v2/V) and
    defined (zero) at rest, as is alpha.
    """
    v1, v2, v3 = v
    h = math.sqrt(v1 * v1 + v3 * v3)
    return math.atan2(v3, v1), math.atan2(v2, h), math.sqrt(h * h + v2 * v2)


@njit
def drag(p, alpha, delta, V2):
    """D = (K_D0 + K_D alpha^2 + K_Ddelta delta^2) V^2   (seed eqs. 2.14, 4.1)."""
    return (p[L.P_KD0] + p[L.P_KD] * alpha * alpha + p[L.P_KDDELTA] * delta * delta) * V2


@njit
def side_force(p, beta, delta, V2):
    """SF = (K_beta beta + K_SFdelta delta) V^2   (seed eqs. 2.15, 4.2)."""
    return (p[L.P_KBETA] * beta + p[L.P_KSFDELTA] * delta) * V2


@njit
def lift(p, alpha, V2):
    """L = (K_L0 + K_L alpha) V^2   (seed eq. 2.16)."""
    return (p[L.P_KL0] + p[L.P_KL] * alpha) * V2


@njit
def rotate_flow_to_body(v, f_flow):
    """R_BC(alpha, beta) @ f_flow, with R_BC built from the velocity itself.

    R_BC = [[ca cb, -ca sb, -sa], [sb, cb, 0], [sa cb, -sa sb, ca]]; its first
    column is v/V.  At rest R_BC is the identity.
    """
    v1, v2, v3 = v
    h = math.sqrt(v1 * v1 + v3 * v3)
    V = math.sqrt(h * h + v2 * v2)
    if h > 0.0:
        ca, sa = v1 / h, v3 / h
    else:
        ca, sa = 1.0, 0.0
    if V > 0.0:
        cb, sb = h / V, v2 / V
    else:
        cb, sb = 1.0, 0.0
    fx, fy, fz = f_flow
    return (ca * cb * fx - ca * sb * fy - sa * fz,
            sb * fx + cb * fy,
            sa * cb * fx - sa * sb * fy + ca * fz)


@njit
def hydrodynamic_force(p, v, delta):
    """F_ext in the body frame: R_BC (-D, SF, -L)   (seed eq. 2.23)."""
    alpha, beta, V = flow_angles(v)
    V2 = V * V
    f_flow = (-drag(p, alpha, delta, V2), side_force(p, beta, delta, V2), -lift(p, alpha, V2))
    return rotate_flow_to_body(v, f_flow)


@njit
def hydrodynamic_moment(p, v, om, delta):
    """T_ext = (M_DL1, M_DL2, M_DL3) in the body frame   (seed eqs. 2.20-2.22, 4.3).

    M_DL1 = (K_MR beta + K_q1 Omega1) V^2
    M_DL2 = (K_M0 + K_M alpha + K_q2 Omega2) V^2
    M_DL3 = (K_MY beta + K_q3 Omega3 + K_MYdelta delta) V^2
    """
    alpha, beta, V = flow_angles(v)
    V2 = V * V
    return ((p[L.P_KMR] * beta + p[L.P_KQ1] * om[0]) * V2,
            (p[L.P_KM0] + p[L.P_KM] * alpha + p[L.P_KQ2] * om[1]) * V2,
            (p[L.P_KMY] * beta + p[L.P_KQ3] * om[2] + p[L.P_KMYDELTA] * delta) * V2)
