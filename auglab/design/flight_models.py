"""Published flight models and performance figures converted to this model's coefficients.

This model (Graver 2005; seed eqs. 2.14-2.16): lift L = (K_L0 + K_L alpha) V^2,
drag D = (K_D0 + K_D alpha^2) V^2, alpha in radians.

Seaglider (Eriksen et al. 2001, IEEE J. Oceanic Eng. 26(4) 424-436; the
University of Washington basestation, iop-apl-uw/basestation3 ``HydroModel.py``):
L = a alpha q l^2, D = (b q^s + c alpha^2) q l^2, alpha in degrees,
q = rho U^2 / 2, l the hull length.  Term by term, with alpha_deg = (180/pi) alpha:

    K_L  = a (180/pi) (rho/2) l^2
    K_D  = c (180/pi)^2 (rho/2) l^2
    K_D0 = b q*^s (rho/2) l^2,   q* = rho U*^2 / 2

The profile drag b q^s varies as U^(2s) (s = -1/4: U^-1/2), which a constant
K_D0 cannot represent: K_D0 is matched at one speed U* and is exact there;
at speed U the true profile drag is K_D0 (U/U*)^(2s) (``profile_drag_ratio``).

Spray (Sherman et al. 2001, IEEE J. Oceanic Eng. 26(4) 437-446; Scripps
Instrument Development Group pages): no lift or drag coefficients are
published.  ``coefficients_from_performance`` derives them from the geometry
(wing lift slope and induced drag, hull and wing friction at the Reynolds
number of the published speed) and uses the published speeds to set the
nominal glide and the net buoyancy it needs.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from auglab.errors import ConfigError

DEG = 180.0 / math.pi


@dataclass(frozen=True)
class SeagliderFlightModel:
    """The Seaglider hydrodynamic model's parameters (basestation ``hd_a``... names).

    ``a`` [1/deg], ``b`` [q^(-s)], ``c`` [1/deg^2], ``s`` (drag speed exponent),
    ``length`` l [m], ``rho`` [kg/m^3].
    """
    a: float
    b: float
    c: float
    s: float
    length: float = 1.8
    rho: float = 1027.5

    def forces(self, alpha: float, speed: float) -> tuple[float, float]:
        """(lift, drag) [N] of the published model at attack angle ``alpha`` [rad]."""
        q = 0.5 * self.rho * speed * speed
        ad = alpha * DEG
        l2 = self.length ** 2
        return self.a * ad * q * l2, (self.b * q ** self.s + self.c * ad * ad) * q * l2


def seaglider_to_graver(fm: SeagliderFlightModel, match_speed: float) -> dict:
    """K_L, K_D, K_D0 (K_L0 = 0) equivalent to the Seaglider model, K_D0 matched at
    ``match_speed`` [m/s] (see the module docstring for the formulas)."""
    if not (isinstance(match_speed, (int, float)) and match_speed > 0):
        raise ConfigError("match_speed", match_speed, "must be a speed > 0 m/s")
    half_rho_l2 = 0.5 * fm.rho * fm.length ** 2
    q_star = 0.5 * fm.rho * match_speed ** 2
    return {"K_L0": 0.0, "K_L": fm.a * DEG * half_rho_l2, "K_D": fm.c * DEG ** 2 * half_rho_l2,
            "K_D0": fm.b * q_star ** fm.s * half_rho_l2}


def profile_drag_ratio(fm: SeagliderFlightModel, speed: float, match_speed: float) -> float:
    """True / constant-K_D0 profile drag at ``speed``: (speed / match_speed)^(2 s)."""
    return (speed / match_speed) ** (2.0 * fm.s)


def seaglider_steady_flight(fm: SeagliderFlightModel, glide_angle_deg: float,
                            net_buoyancy_N: float) -> tuple[float, float]:
    """Speed [m/s] and attack angle [rad] of the published model's steady glide.

    Solves L = B cos(xi), D = B sin(xi) with the model's L, D (eqs. 2-3 of Eriksen
    et al. 2001) by fixed-point iteration on q as the basestation does.
    """
    xi = math.radians(abs(glide_angle_deg))
    B = abs(net_buoyancy_N)
    l2 = fm.length ** 2
    q = (B / (l2 * fm.b)) ** (1.0 / (1.0 + fm.s))
    for _ in range(200):
        # tan(xi) = (b q^s + c ad^2) / (a ad): c ad^2 - a tan(xi) ad + b q^s = 0, small root
        disc = (fm.a * math.tan(xi)) ** 2 - 4.0 * fm.c * fm.b * q ** fm.s
        if disc < 0:
            raise ConfigError("glide_angle_deg", glide_angle_deg,
                              "too shallow for the Seaglider model (no steady flight)")
        ad = (fm.a * math.tan(xi) - math.sqrt(disc)) / (2.0 * fm.c)
        q_new = B * math.cos(xi) / (fm.a * ad * l2)
        if abs(q_new - q) < 1e-13 * q:
            q = q_new
            break
        q = q_new
    return math.sqrt(2.0 * q / fm.rho), ad / DEG


# --------------------------------------------------------------------------- Spray
@dataclass(frozen=True)
class PerformanceDerivation:
    """Coefficients derived from geometry and published performance figures."""
    K_L0: float
    K_L: float
    K_D0: float
    K_D: float
    glide_angle_deg: float
    speed: float
    alpha_deg: float
    net_buoyancy_kg: float
    max_lift_to_drag: float
    min_glide_angle_deg: float

    def as_dict(self) -> dict:
        return asdict(self)


def coefficients_from_performance(horizontal_speed: float, vertical_speed: float, *, length: float,
                                  diameter: float, wings, fins=(), glide_range_deg=None,
                                  rho: float = 1027.0, oswald: float = 0.8,
                                  extra_drag_area: float = 0.0, g: float = 9.81
                                  ) -> PerformanceDerivation:
    """Lift and drag coefficients of a glider known by its geometry and typical speeds.

    1. The published speeds fix the nominal glide: xi = atan(w/u), V = sqrt(u^2 + w^2).
    2. K_L, K_D from the wings (Helmbold lift slope, lifting-line induced drag with
       span efficiency ``oswald``), K_D0 from hull and wing friction with form factors
       at the Reynolds number of V (``auglab.design.geometry``).
    3. The steady glide at (xi, V) then gives the attack angle and the net buoyancy
       m0 = sqrt(L^2 + D^2) / g the design must carry (sizing its ballast range).
    4. ``glide_range_deg`` (lo, hi), when given, must lie inside the admissible glide
       angles (xi > atan(1 / (L/D)_max)) and contain the nominal xi; otherwise the
       derivation is inconsistent with the published figures and ConfigError is raised.
    """
    from auglab.design import geometry as G

    u, w = float(horizontal_speed), float(vertical_speed)
    if not (u > 0 and w > 0):
        raise ConfigError("horizontal_speed/vertical_speed", (u, w), "must both be > 0 m/s")
    xi = math.atan2(w, u)
    V = math.hypot(u, w)
    K_L = G.surface_lift_coefficient(wings, rho)
    K_D = G.induced_drag_coefficient(wings, rho, oswald)
    K_D0 = G.parasitic_drag_coefficient(length, diameter, [wings, *fins], speed=V, rho=rho,
                                        extra_area=extra_drag_area)
    # seed eq. 3.14 with K_L0 = 0
    cot = 1.0 / math.tan(xi)
    alpha = 0.5 * K_L / K_D * math.tan(xi) * (-1.0 + math.sqrt(1.0 - 4.0 * K_D / K_L ** 2
                                                              * cot * K_D0 * cot))
    V2 = V * V
    lift = K_L * alpha * V2
    drag = (K_D0 + K_D * alpha * alpha) * V2
    ld_max = K_L / (2.0 * math.sqrt(K_D0 * K_D))
    xi_min = math.degrees(math.atan(1.0 / ld_max))
    xi_deg = math.degrees(xi)
    if glide_range_deg is not None:
        lo, hi = glide_range_deg
        if not lo <= xi_deg <= hi:
            raise ConfigError("glide_range_deg", list(glide_range_deg),
                              f"must contain the nominal glide angle {xi_deg:.3g} deg implied by the speeds")
        if not lo > xi_min:
            raise ConfigError("glide_range_deg", list(glide_range_deg),
                              f"its shallow end must exceed the derived minimum glide angle {xi_min:.3g} deg")
    return PerformanceDerivation(K_L0=0.0, K_L=K_L, K_D0=K_D0, K_D=K_D, glide_angle_deg=xi_deg,
                                 speed=V, alpha_deg=math.degrees(alpha),
                                 net_buoyancy_kg=math.hypot(lift, drag) / g,
                                 max_lift_to_drag=ld_max, min_glide_angle_deg=xi_min)
