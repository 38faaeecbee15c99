"""The control laws, compiled: they run inside the closed loop (``auglab.closed_loop.fly``).

One definition of each discrete-time law (there is no Python twin): the PID on pitch
(moving-mass position or acceleration), the PID on heading (rudder), both together (each on
its own sampling grid), the LQR on the planar glide state (Leonard & Graver 2001, sec. V) and
the open loop (the leg's trim only).  The semantics are documented in
``auglab.controllers.pid`` and ``auglab.controllers.lqr``, whose classes turn a config into
the parameter array of this module and read its outputs.

A controller's parameters and state live in one float array (layout below, built by
:func:`new_state`); :func:`update` runs one sample: it reads the measurement from the model
state (noise-free sensors: the ZYX Euler angles of the attitude quaternion, the planar states
for the LQR), writes the command per actuator channel (mode: 0 none, 1 target, 2 rate;
values SI and radians, ``auglab.actuators`` channels) and the controller outputs that the
time series logs (``OUTPUTS`` of the kind).
"""
from __future__ import annotations

import math

import numpy as np

from auglab.actuators import CH_MB, CH_RP1, CH_RUDDER, MODE_RATE, MODE_TARGET, NCH
from auglab.model import layout as L
from auglab.model._jit import njit
from auglab.model.frames import euler_from_rotation, rotation_from_quaternion

# kinds (PYTHON: a controller object written in Python, sampled from Python through the
# actuators; RAW: raw plant inputs set from Python at every sample, no actuators)
OPEN_LOOP, PID_PITCH, PID_HEADING, PID_PITCH_HEADING, LQR, PYTHON, RAW = 0, 1, 2, 3, 4, 5, 6
#: the controller outputs logged as ctl_<name> columns, per kind (PYTHON: the object's own)
OUTPUTS = {
    OPEN_LOOP: (),
    PID_PITCH: ("pitch_error", "pitch_integral", "pitch_u", "pitch_saturated"),
    PID_HEADING: ("heading_ref", "heading_error", "heading_integral", "heading_saturated"),
    PID_PITCH_HEADING: ("pitch_error", "pitch_integral", "pitch_u", "pitch_saturated",
                        "heading_ref", "heading_error", "heading_integral", "heading_saturated"),
    LQR: ("lqr_wp1", "lqr_mb_dot", "lqr_pitch_error", "lqr_cost"),
}
MAX_OUTPUTS = 8

# --- layout -------------------------------------------------------------------------------
C_KIND, C_PERIOD, C_NEXT = 0, 1, 2        # kind, sampling period [s], next sample time [s]
# one PID block (pitch at PITCH, heading at HEADING)
D_KP, D_KI, D_KD, D_LO, D_HI, D_PERIOD, D_LAST, D_INT, D_TPREV, D_YPREV, D_HASPREV, D_SAT, \
    D_RAW, D_ERR, D_U, D_REF, D_SATPREV = range(17)
PID_SIZE = 17
PITCH = 3
HEADING = PITCH + PID_SIZE
# pitch extras: output mode (0 position rp1, 1 acceleration wp1), trim rp1 [m], trim mb [kg]
P_OUTPUT, P_TRIM_RP1, P_TRIM_MB = HEADING + PID_SIZE, HEADING + PID_SIZE + 1, HEADING + PID_SIZE + 2
# heading extras: set-point without guidance [rad]
H_DEFAULT = P_TRIM_MB + 1
# LQR: gains K (2 x 7, row-major), trim z (7), diagonal of Q (7)
LQR_K = H_DEFAULT + 1
LQR_Z = LQR_K + 14
LQR_Q = LQR_Z + 7
NSTATE = LQR_Q + 7
#: full-state index of the planar LQR states (theta is computed from the quaternion: -1)
PLANAR_INDEX = np.array([-1, L.IOM + 1, L.IV, L.IV + 2, L.IRP, L.IRPD, L.MB], dtype=np.int64)


def new_state(kind: int, period: float) -> np.ndarray:
    """A zeroed controller state of ``kind`` sampled every ``period`` [s] (inf: open loop)."""
    c = np.zeros(NSTATE)
    c[C_KIND] = kind
    c[C_PERIOD] = period
    c[C_NEXT] = math.inf
    for b in (PITCH, HEADING):
        c[b + D_LO], c[b + D_HI] = -math.inf, math.inf
        c[b + D_LAST] = math.nan
        c[b + D_PERIOD] = period
    return c


def set_pid(c: np.ndarray, block: int, kp: float, ki: float, kd: float, period: float) -> None:
    """The gains and the own sampling period of a PID block (PITCH or HEADING)."""
    c[block + D_KP], c[block + D_KI], c[block + D_KD] = kp, ki, kd
    c[block + D_PERIOD] = period


# --- the laws -----------------------------------------------------------------------------
@njit
def wrap(a):
    """An angle wrapped to (-pi, pi] [rad]."""
    return math.pi - (math.pi - a) % (2.0 * math.pi)


@njit
def euler(x):
    """(roll, pitch, heading) [rad] of state x: the ZYX Euler angles of its quaternion."""
    R = rotation_from_quaternion(x[L.IQ], x[L.IQ + 1], x[L.IQ + 2], x[L.IQ + 3])
    return euler_from_rotation(R)


@njit
def pid_step(c, b, t, ref, y, wrapped):
    """One sample of the PID in block b: derivative on the measurement (no kick at set-point
    steps), conditional integration (the integral is frozen while the output is saturated in
    the direction of the error), output limited to [lo, hi].  Returns the output."""
    e = ref - y
    if wrapped:
        e = wrap(e)
    if c[b + D_HASPREV] != 0.0 and t > c[b + D_TPREV]:
        dt = t - c[b + D_TPREV]
        dy = y - c[b + D_YPREV]
        if wrapped:
            dy = wrap(dy)
        deriv = -dy / dt
        integral = c[b + D_INT] + e * dt
    else:
        deriv = 0.0
        integral = c[b + D_INT]
    raw = c[b + D_KP] * e + c[b + D_KI] * integral + c[b + D_KD] * deriv
    out = min(max(raw, c[b + D_LO]), c[b + D_HI])
    sat = out != raw
    if not (sat and (raw - out) * e > 0):
        c[b + D_INT] = integral
    c[b + D_TPREV] = t
    c[b + D_YPREV] = y
    c[b + D_HASPREV] = 1.0
    c[b + D_SAT] = 1.0 if sat else 0.0
    c[b + D_RAW] = raw
    c[b + D_ERR] = e
    c[b + D_U] = out
    return out


@njit
def _due(c, b, t):
    """Is part b due at t (never sampled, or its own period elapsed)?"""
    last = c[b + D_LAST]
    return last != last or t - last >= c[b + D_PERIOD] - 1e-9


@njit
def _pitch(c, t, pitch, cmd_mode, cmd_val, outs, j):
    if _due(c, PITCH, t):
        pid_step(c, PITCH, t, c[PITCH + D_REF], pitch, False)
        c[PITCH + D_LAST] = t
    u = c[PITCH + D_U]
    if c[P_OUTPUT] == 0.0:
        cmd_mode[CH_RP1], cmd_val[CH_RP1] = MODE_TARGET, c[P_TRIM_RP1] - u
    else:
        cmd_mode[CH_RP1], cmd_val[CH_RP1] = MODE_RATE, -u
    cmd_mode[CH_MB], cmd_val[CH_MB] = MODE_TARGET, c[P_TRIM_MB]
    outs[j], outs[j + 1], outs[j + 2], outs[j + 3] = (c[PITCH + D_ERR], c[PITCH + D_INT], u,
                                                      c[PITCH + D_SAT])
    return j + 4


@njit
def _heading(c, t, heading, heading_ref, cmd_mode, cmd_val, outs, j):
    ref = heading_ref if heading_ref == heading_ref else c[H_DEFAULT]
    if _due(c, HEADING, t):
        c[HEADING + D_REF] = ref
        pid_step(c, HEADING, t, ref, heading, True)
        c[HEADING + D_LAST] = t
    cmd_mode[CH_RUDDER], cmd_val[CH_RUDDER] = MODE_TARGET, c[HEADING + D_U]
    outs[j], outs[j + 1], outs[j + 2], outs[j + 3] = (c[HEADING + D_REF], c[HEADING + D_ERR],
                                                      c[HEADING + D_INT], c[HEADING + D_SAT])
    return j + 4


@njit
def _lqr(c, x, theta, cmd_mode, cmd_val, outs):
    dz = np.empty(7)
    for i in range(7):
        zi = theta if i == 0 else x[PLANAR_INDEX[i]]
        dz[i] = zi - c[LQR_Z + i]
    u0 = 0.0
    u1 = 0.0
    cost = 0.0
    for i in range(7):
        u0 -= c[LQR_K + i] * dz[i]
        u1 -= c[LQR_K + 7 + i] * dz[i]
        cost += c[LQR_Q + i] * dz[i] * dz[i]
    cmd_mode[CH_RP1], cmd_val[CH_RP1] = MODE_RATE, u0
    cmd_mode[CH_MB], cmd_val[CH_MB] = MODE_RATE, u1
    outs[0], outs[1], outs[2], outs[3] = u0, u1, -dz[0], cost


@njit
def update(c, t, x, heading_ref, cmd_mode, cmd_val, outs):
    """One sample of the controller in state array ``c`` at time t, state x.

    ``heading_ref``: the guidance set-point [rad] (NaN: none).  Fills ``cmd_mode``/``cmd_val``
    (per channel; mode 0: the channel is not commanded) and ``outs`` (``OUTPUTS`` of the kind);
    returns the number of outputs.
    """
    for ch in range(NCH):
        cmd_mode[ch] = 0
    kind = int(c[C_KIND])
    phi, theta, psi = euler(x)
    if kind == PID_PITCH:
        return _pitch(c, t, theta, cmd_mode, cmd_val, outs, 0)
    if kind == PID_HEADING:
        return _heading(c, t, psi, heading_ref, cmd_mode, cmd_val, outs, 0)
    if kind == PID_PITCH_HEADING:
        j = _pitch(c, t, theta, cmd_mode, cmd_val, outs, 0)
        return _heading(c, t, psi, heading_ref, cmd_mode, cmd_val, outs, j)
    if kind == LQR:
        _lqr(c, x, theta, cmd_mode, cmd_val, outs)
        return 4
    return 0


@njit
def saturation_edges(c):
    """Bits of the PID blocks whose output turned saturated at the last sample (1: pitch,
    2: heading); the previous state is updated."""
    bits = 0
    for i, b in enumerate((PITCH, HEADING)):
        on = c[b + D_SAT] != 0.0
        if on and c[b + D_SATPREV] == 0.0:
            bits |= 1 << i
        c[b + D_SATPREV] = 1.0 if on else 0.0
    return bits
