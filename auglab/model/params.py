"""Pack a Glider into the flat parameter vector of the compiled model (once per run)."""
import numpy as np

from auglab.model import layout as L


def pack(glider, *, hydrodynamics: bool = True, gravity: bool = True) -> np.ndarray:
    """Parameter vector ``p`` for ``auglab.model.dynamics.rhs``.

    ``hydrodynamics=False`` switches lift, drag, side force and the viscous
    moments off; ``gravity=False`` sets g = 0 (both for invariant checks).
    """
    p = np.zeros(L.NP)
    p[L.P_G] = glider.g if gravity else 0.0
    p[L.P_M] = glider.m
    p[L.P_MH] = glider.m_h
    p[L.P_MBAR] = glider.m_bar
    p[L.P_MW] = glider.m_w
    p[L.P_MDIAG:L.P_MDIAG + 3] = glider.M
    p[L.P_JDIAG:L.P_JDIAG + 3] = glider.J
    h, r = glider.hydro, glider.rudder
    p[L.P_KL0], p[L.P_KL], p[L.P_KBETA] = h.K_L0, h.K_L, h.K_beta
    p[L.P_KD0], p[L.P_KD] = h.K_D0, h.K_D
    p[L.P_KM0], p[L.P_KM], p[L.P_KMY], p[L.P_KMR] = h.K_M0, h.K_M, h.K_MY, h.K_MR
    p[L.P_KQ1], p[L.P_KQ2], p[L.P_KQ3] = h.K_q1, h.K_q2, h.K_q3
    p[L.P_KDDELTA], p[L.P_KSFDELTA], p[L.P_KMYDELTA] = r.K_D_delta, r.K_SF_delta, r.K_MY_delta
    p[L.P_HYDRO] = 1.0 if hydrodynamics else 0.0
    p[L.P_MB_MIN_ACTIVE] = 1e-9
    return p
