"""Glide equilibria: the closed-form steady glide in the vertical plane and the
numerical steady spiral of the full 3-D model.

References
----------
Seed thesis, sections "Glide Equilibrium" (eqs. 3.11-3.17) and "Motion in Three
Dimensions"; Leonard & Graver (2001), IEEE J. Oceanic Eng. 26(4), 633-645;
Graver (2005), PhD thesis, Princeton, ch. 4-5; Bhatta (2006), PhD thesis,
Princeton (spiral equilibria: Omega parallel to gravity).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from auglab.errors import InadmissibleGlideError
from auglab.model import layout as L


# --------------------------------------------------------------------------- vertical plane
def admissible_glide_angles(glider) -> tuple[tuple[float, float], tuple[float, float]]:
    """The two open intervals of admissible glide angles [deg] (seed eq. 3.12-3.13).

    Returns ((-90, xi_down_max), (xi_up_min, 90)): descending glides are
    steeper than ``xi_down_max`` (< 0) and ascending ones steeper than
    ``xi_up_min`` (> 0).
    """
    h = glider.hydro
    a = h.K_L0 / h.K_L
    root = math.sqrt(a * a + h.K_D0 / h.K_D) if h.K_D > 0 else math.inf
    up = math.degrees(math.atan(2 * h.K_D / h.K_L * (a + root))) if h.K_D > 0 else 90.0
    down = math.degrees(math.atan(2 * h.K_D / h.K_L * (a - root))) if h.K_D > 0 else -90.0
    return (-90.0, down), (up, 90.0)


@dataclass(frozen=True)
class SteadyGlide:
    """A steady wings-level glide in the vertical plane (SI units, angles in degrees)."""
    glide_angle_deg: float
    speed: float
    alpha_deg: float
    pitch_deg: float
    v1: float
    v3: float
    mb: float
    m0: float
    rp1: float
    rp3: float

    def as_dict(self) -> dict:
        return asdict(self)


def steady_glide(glider, glide_angle_deg: float, speed: float, *, check_actuators: bool = True
                 ) -> SteadyGlide:
    """The steady glide at glide angle xi_d and speed V_d (seed eqs. 3.11-3.17).

    Negative glide angles descend.  The moving mass is taken to move along
    body x only (r_p3 fixed at the glider's ``r_p[2]``); ballast and offset
    mass stay at their configured positions (the seed's r_b = 0 case is
    included).

    Raises InadmissibleGlideError when the angle is outside the admissible
    intervals, the speed is not positive, or (``check_actuators``) the trim
    needs a ballast or moving-mass position outside the actuator ranges.
    """
    xi_deg = float(glide_angle_deg)
    V = float(speed)
    if not (math.isfinite(V) and V > 0):
        raise InadmissibleGlideError("speed", speed, "must be a finite speed > 0 m/s")
    (dlo, dhi), (ulo, uhi) = admissible_glide_angles(glider)
    if not (dlo < xi_deg < dhi or ulo < xi_deg < uhi):
        raise InadmissibleGlideError(
            "glide_angle_deg", glide_angle_deg,
            f"admissible glide angles for {glider.name} are ({dlo:g}, {dhi:.4g}) deg "
            f"(descending) and ({ulo:.4g}, {uhi:g}) deg (ascending)")
    h = glider.hydro
    g = glider.g
    xi = math.radians(xi_deg)
    tan_xi = math.tan(xi)
    cot_xi = 1.0 / tan_xi
    disc = 1.0 - 4.0 * h.K_D / h.K_L ** 2 * cot_xi * (h.K_D0 * cot_xi + h.K_L0)
    if h.K_D > 0:
        # seed eq. 3.14
        alpha = 0.5 * h.K_L / h.K_D * tan_xi * (-1.0 + math.sqrt(disc))
    else:
        # K_D = 0: the quadratic degenerates, alpha = -(K_D0 cot xi + K_L0) / K_L
        alpha = -(h.K_D0 * cot_xi + h.K_L0) / h.K_L
    theta = xi + alpha
    V2 = V * V
    drag = (h.K_D0 + h.K_D * alpha ** 2) * V2
    lift = (h.K_L0 + h.K_L * alpha) * V2
    # seed eq. 3.15, with the offset mass m_w included in the mass balance
    mb = (glider.m - glider.m_h - glider.m_bar - glider.m_w) + (
        -math.sin(xi) * drag + math.cos(xi) * lift) / (V2 * g) * V2
    m0 = mb + glider.m_h + glider.m_bar + glider.m_w - glider.m
    v1, v3 = V * math.cos(alpha), V * math.sin(alpha)
    # seed eq. 3.17, generalised to a ballast / offset mass away from the CoB:
    # 0 = (m_f3 - m_f1) v1 v3 + M_DL2 + g sum_i m_i (r_i x R^T k)_2
    rp3 = glider.r_p[2]
    st, ct = math.sin(theta), math.cos(theta)
    M_DL2 = (h.K_M0 + h.K_M * alpha) * V2
    others = -g * (st * (mb * glider.r_b[2] + glider.m_w * glider.r_w[2])
                   + ct * (mb * glider.r_b[0] + glider.m_w * glider.r_w[0]))
    rp1 = -rp3 * math.tan(theta) + (
        (glider.m_f[2] - glider.m_f[0]) * v1 * v3 + M_DL2 + others) / (glider.m_bar * g * ct)
    eq = SteadyGlide(glide_angle_deg=xi_deg, speed=V, alpha_deg=math.degrees(alpha),
                     pitch_deg=math.degrees(theta), v1=v1, v3=v3, mb=mb, m0=m0, rp1=rp1, rp3=rp3)
    if check_actuators:
        a = glider.actuators
        if not a.mb_range[0] <= mb <= a.mb_range[1]:
            raise InadmissibleGlideError(
                "mb", round(mb, 6), f"the trim ballast for glide_angle_deg={xi_deg:g}, "
                f"speed={V:g} lies outside actuators.mb_range {list(a.mb_range)} kg of {glider.name}")
        if not a.rp1_range[0] <= rp1 <= a.rp1_range[1]:
            raise InadmissibleGlideError(
                "rp1", round(rp1, 6), f"the trim moving-mass position for glide_angle_deg={xi_deg:g}, "
                f"speed={V:g} lies outside actuators.rp1_range {list(a.rp1_range)} m of {glider.name}")
    return eq


def glide_state(glider, eq: SteadyGlide, *, position=(0.0, 0.0, 0.0), heading_deg: float = 0.0
                ) -> np.ndarray:
    """The model state of a steady glide (wings level, trim held, at rest internally)."""
    from auglab.simulation import initial_state
    return initial_state(glider, position=position,
                         attitude_deg=(0.0, eq.pitch_deg, heading_deg),
                         velocity=(eq.v1, 0.0, eq.v3),
                         rp=(eq.rp1, glider.r_p[1], eq.rp3), mb=eq.mb)


# --------------------------------------------------------------------------- spiral
@dataclass(frozen=True)
class SteadySpiral:
    """A steady spiral glide: constant body velocity and rates, Omega parallel to gravity.

    Angles in degrees, SI otherwise.  ``radius`` is horizontal speed / |yaw rate|,
    ``yaw_rate_deg_s`` is psi_dot (positive: turning to starboard, clockwise seen
    from above), ``sink_rate`` the vertical speed (positive down).
    """
    roll_deg: float
    pitch_deg: float
    alpha_deg: float
    sideslip_deg: float
    speed: float
    yaw_rate_deg_s: float
    sink_rate: float
    radius: float
    horizontal_speed: float
    glide_angle_deg: float
    v: tuple
    omega: tuple
    rp: tuple
    mb: float
    rudder_deg: float

    def as_dict(self) -> dict:
        return asdict(self)


def _spiral_state(glider, unknowns, rp, mb, delta):
    from auglab.model.frames import (gravity_direction_body, quaternion_from_euler,
                                     rotation_from_quaternion)
    v1, v2, v3, w, phi, theta = unknowns
    x = np.zeros(L.NX)
    x[L.Q] = quaternion_from_euler(phi, theta, 0.0)
    k_body = np.array(gravity_direction_body(rotation_from_quaternion(*x[L.Q])))
    x[L.OMEGA] = w * k_body
    x[L.V] = (v1, v2, v3)
    x[L.RP] = rp
    x[L.RB] = glider.r_b
    x[L.RW] = glider.r_w
    x[L.MB] = mb
    x[L.DELTA] = delta
    return x


def steady_spiral(glider, glide_angle_deg: float, speed: float, rudder_deg: float = 0.0,
                  rp2: float = 0.0, *, steps: int = 8, tol: float = 1e-12) -> SteadySpiral:
    """The steady turning glide with moving mass and ballast held at the straight-glide trim.

    The trim (r_p1, m_b) of ``steady_glide(glider, glide_angle_deg, speed)`` is
    held, the rudder set to ``rudder_deg`` and the moving mass displaced
    laterally by ``rp2`` [m].  The equilibrium of the full model with
    Omega = omega R^T k (constant velocity and rates, rotation about the
    vertical) is solved for (v1, v2, v3, omega, roll, pitch) with Newton's
    method (scipy.optimize.root), continued from the straight glide in
    ``steps`` increments of rudder and rp2.
    """
    from scipy.optimize import root

    from auglab.model.dynamics import rhs
    from auglab.model.params import pack

    eq = steady_glide(glider, glide_angle_deg, speed)
    p = pack(glider)
    rp0 = np.array([eq.rp1, 0.0, eq.rp3])
    work = np.empty((9, 10))
    dx = np.empty(L.NX)
    u = np.zeros(L.NU)

    def residual(z, rp, delta):
        x = _spiral_state(glider, z, rp, eq.mb, delta)
        rhs(0.0, x, u, p, dx, work)
        return np.concatenate([dx[L.V], dx[L.OMEGA]]) * np.array([1, 1, 1, 10, 10, 10])

    z = np.array([eq.v1, 0.0, eq.v3, 0.0, 0.0, math.radians(eq.pitch_deg)])
    delta_t = math.radians(rudder_deg)
    for s in np.linspace(1.0 / steps, 1.0, steps):
        rp = rp0 + np.array([0.0, s * rp2, 0.0])
        sol = root(residual, z, args=(rp, s * delta_t), method="hybr", tol=tol)
        if not sol.success and np.max(np.abs(sol.fun)) > 1e-9:
            raise InadmissibleGlideError(
                "steady_spiral", {"rudder_deg": rudder_deg, "rp2": rp2},
                f"no steady spiral found by continuation from the straight glide ({sol.message})")
        z = sol.x
    v1, v2, v3, w, phi, theta = z
    x = _spiral_state(glider, z, rp0 + np.array([0.0, rp2, 0.0]), eq.mb, delta_t)
    from auglab.simulation import derived_outputs
    der = derived_outputs(x[None, :])
    hspeed = float(math.hypot(der["x_dot"][0], der["y_dot"][0]))
    V = math.sqrt(v1 * v1 + v2 * v2 + v3 * v3)
    radius = hspeed / abs(w) if w != 0 else math.inf
    return SteadySpiral(
        roll_deg=math.degrees(phi), pitch_deg=math.degrees(theta),
        alpha_deg=math.degrees(math.atan2(v3, v1)),
        sideslip_deg=math.degrees(math.asin(v2 / V)), speed=V,
        yaw_rate_deg_s=math.degrees(w), sink_rate=float(der["z_dot"][0]), radius=radius,
        horizontal_speed=hspeed, glide_angle_deg=math.degrees(float(der["glide_angle"][0])),
        v=(v1, v2, v3), omega=tuple(x[L.OMEGA]), rp=tuple(x[L.RP]), mb=eq.mb,
        rudder_deg=float(rudder_deg))


def spiral_state(glider, sp: SteadySpiral, *, position=(0.0, 0.0, 0.0), heading_deg: float = 0.0):
    """The model state of a steady spiral (for starting simulations on it)."""
    x = _spiral_state(glider, (*sp.v, math.radians(sp.yaw_rate_deg_s), math.radians(sp.roll_deg),
                               math.radians(sp.pitch_deg)), sp.rp, sp.mb, math.radians(sp.rudder_deg))
    from auglab.model.frames import quaternion_from_euler
    x[L.Q] = quaternion_from_euler(math.radians(sp.roll_deg), math.radians(sp.pitch_deg),
                                   math.radians(heading_deg))
    x[L.B] = position
    return x
