"""Index layout of the state, input and parameter vectors of the glider model.

The compiled right-hand side works on flat float64 arrays; this module is the
single place that says which slot holds what.  Everything is SI, angles in
radians.

State ``x`` (``NX`` = 35), following the control-transformed state of
Graver (2005), section 2.x / the seed's "Control Transformation":

=========  ======  ==========================================================
slice      name    meaning
=========  ======  ==========================================================
0:4        q       attitude quaternion (scalar first), body -> inertial, R(q)
4:7        b       position of the centre of buoyancy, inertial frame [m]
7:10       Omega   angular velocity, body frame [rad/s]
10:13      v       velocity of the centre of buoyancy, body frame [m/s]
13:16      rp      moving-mass position, body frame [m]
16:19      rp_dot  moving-mass velocity relative to the hull [m/s]
19:22      rb      ballast position [m]
22:25      rb_dot  ballast velocity relative to the hull [m/s]
25:28      rw      static offset mass position [m]
28:31      rw_dot  static offset mass velocity relative to the hull [m/s]
31         mb      ballast mass [kg]
32         delta   rudder angle [rad]
33         gamma   rotation angle of an eccentric roll mass about body x [rad]
34         gamma_dot  its rate relative to the hull [rad/s]
=========  ======  ==========================================================

Slots 33-34 were appended (issue 19) so that the earlier indices are unchanged.
With a translating moving mass (the default) gamma stays zero.  With a rotating
eccentric roll mass (``actuators.roll.kind: rotating``) the moving mass sits at
r_p = (rp1, -R_r sin gamma, R_r cos gamma): the model computes r_p2, r_p3 and
their rates from gamma, and integrates the rp2/rp3 slots alongside only so that
they report the mass's position.

Input ``u`` (``NU`` = 12): ``wp`` (0:3), ``wb`` (3:6), ``ww`` (6:9) are the
accelerations of the internal masses relative to the hull [m/s^2]
(the seed's ``w = (r_p'', r_b'', r_w'')``), ``mb_dot`` (9) the ballast pumping
rate [kg/s], ``delta_dot`` (10) the rudder rate [rad/s] and ``gamma_ddot`` (11,
appended) the angular acceleration of a rotating roll mass [rad/s^2] (with a
rotating roll mass ``wp2``, ``wp3`` are not used).

States that a glider does not use (gamma, gamma_dot without a rotating roll mass)
stay exactly zero; the solver's error norm counts only the ``p[P_NX_ACTIVE]``
components a glider uses, so adding slots changes no existing trajectory.
"""

# --- state -----------------------------------------------------------------
Q = slice(0, 4)
B = slice(4, 7)
OMEGA = slice(7, 10)
V = slice(10, 13)
RP = slice(13, 16)
RP_DOT = slice(16, 19)
RB = slice(19, 22)
RB_DOT = slice(22, 25)
RW = slice(25, 28)
RW_DOT = slice(28, 31)
MB = 31
DELTA = 32
GAMMA = 33
GAMMA_DOT = 34
NX = 35
NX_TRANSLATING = 33  # components used by a glider with a translating moving mass

# integer offsets (numba-friendly)
IQ, IB, IOM, IV = 0, 4, 7, 10
IRP, IRPD, IRB, IRBD, IRW, IRWD = 13, 16, 19, 22, 25, 28
IZ = IB + 2  # depth z [m] (down), the third position component

STATE_NAMES = (
    "q0", "q1", "q2", "q3",
    "x", "y", "z",
    "Omega1", "Omega2", "Omega3",
    "v1", "v2", "v3",
    "rp1", "rp2", "rp3",
    "rp1_dot", "rp2_dot", "rp3_dot",
    "rb1", "rb2", "rb3",
    "rb1_dot", "rb2_dot", "rb3_dot",
    "rw1", "rw2", "rw3",
    "rw1_dot", "rw2_dot", "rw3_dot",
    "mb", "delta",
    "gamma", "gamma_dot",
)

# --- inputs ----------------------------------------------------------------
WP = slice(0, 3)
WB = slice(3, 6)
WW = slice(6, 9)
MB_DOT = 9
DELTA_DOT = 10
GAMMA_DDOT = 11
NU = 12
INPUT_NAMES = ("wp1", "wp2", "wp3", "wb1", "wb2", "wb3",
               "ww1", "ww2", "ww3", "mb_dot", "delta_dot", "gamma_ddot")

# --- parameters --------------------------------------------------------------
# Flat parameter vector built once per run by ``auglab.model.params.pack``.
P_G = 0          # gravitational acceleration [m/s^2]
P_M = 1          # displaced fluid mass m [kg]
P_MH = 2         # hull mass m_h [kg]
P_MBAR = 3       # moving mass m_bar [kg]
P_MW = 4         # static offset mass m_w [kg]
P_MDIAG = 5      # 5:8 diagonal of M = m_h I + M_f [kg]
P_JDIAG = 8      # 8:11 diagonal of J = J_h + J_f [kg m^2]
P_KL0 = 11
P_KL = 12
P_KBETA = 13
P_KD0 = 14
P_KD = 15
P_KM0 = 16
P_KM = 17
P_KMY = 18
P_KMR = 19
P_KQ1 = 20
P_KQ2 = 21
P_KQ3 = 22
P_KDDELTA = 23
P_KSFDELTA = 24
P_KMYDELTA = 25
P_HYDRO = 26     # 1.0: hydrodynamic forces and moments on, 0.0: off
P_MB_MIN_ACTIVE = 27  # ballast masses below this are left out of the block system [kg]
# --- environment (auglab.model.water reads these; tables follow the base block) ---
P_MTAB_N = 28    # points of the displaced-mass table m(z) (0: constant m = p[P_M])
P_MTAB_OFF = 29  # offset of the table: n depths [m] then n displaced masses [kg]
P_CUR_KIND = 30  # 0 none, 1 uniform, 2 depth profile, 3 gridded field u, v, w (x, y, z, t)
P_CUR_U = 31     # 31:34 uniform current (inertial frame) [m/s]
P_CTAB_N = 34    # profile: number of depths; grid: unused
P_CTAB_OFF = 35  # profile: n depths then n u, n v, n w;
#                  grid: nx, ny, nz, nt, then the axes, then u, v, w as C-ordered (nx, ny, nz, nt) arrays
P_MINV = 36      # 36:39 diagonal of M^-1 [1/kg]      (computed once per run by pack)
P_JINV = 39      # 39:42 diagonal of J^-1 [1/(kg m^2)]
# --- appended for issue 19: general added mass and a rotating eccentric roll mass -----------
P_GENERAL = 42   # 0.0: diagonal M, J, no coupling, translating mass (the seed's formulation,
#                  evaluated by the original code path); 1.0: the general formulation
P_M13 = 43       # (1,3) entry of M = m_h I + M_f (x-z plane symmetry) [kg]
P_J13 = 44       # (1,3) entry of J = J_h + J_f [kg m^2]
P_C = 45         # 45:49 coupling entries C12, C21, C23, C32 of P = M v + C Omega [kg m]
P_ROLL_KIND = 49  # 0.0: translating moving mass, 1.0: rotating eccentric roll mass
P_ECC = 50       # eccentricity R_r of the rotating mass [m]
P_IBLOCK = 51    # 51:54 principal inertia of the rotating block about its centre (at gamma = 0)
P_NX_ACTIVE = 54  # number of state components the glider uses (the solver's error norm)
NP = 55
