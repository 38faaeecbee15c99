"""Adaptive Dormand-Prince 5(4) integration of the glider model, compiled.

One call integrates ``auglab.model.dynamics.rhs`` with a constant input ``u``
(zero-order hold) from ``t0`` towards ``t1``, and

* samples the solution on the global output grid ``t_k = k * dt_out`` with the
  solver's quartic dense output (Shampine 1986; the same coefficients as
  scipy's RK45), so decimation never changes the trajectory;
* locates linear state events ``c . x = level`` crossed in a given direction
  (e.g. a depth limit) on the dense output, and stops there;
* stops early when the output buffer would overflow, the state becomes
  non-finite, or the step size underflows.

Step-size control follows Hairer, Norsett & Wanner (1993), II.4, as in scipy; the RMS
error norm runs over the state components the glider uses (``layout.P_NX_ACTIVE``).
No Python object is touched and nothing is allocated per step.
"""
import math

import numpy as np

from auglab.model import layout as L
from auglab.model._jit import njit
from auglab.model.dynamics import rhs

STATUS_DONE = 0
STATUS_EVENT = 1
STATUS_BUFFER_FULL = 2
STATUS_DIVERGED = -1
STATUS_STEP_TOO_SMALL = -2
STATUS_MAX_STEPS = -3

C2, C3, C4, C5 = 1 / 5, 3 / 10, 4 / 5, 8 / 9
A21 = 1 / 5
A31, A32 = 3 / 40, 9 / 40
A41, A42, A43 = 44 / 45, -56 / 15, 32 / 9
A51, A52, A53, A54 = 19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729
A61, A62, A63, A64, A65 = 9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656
B1, B3, B4, B5, B6 = 35 / 384, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84
E1, E3, E4, E5, E6, E7 = -71 / 57600, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40
# dense output: y(t + s h) = y + h sum_i K_i (P_i1 s + P_i2 s^2 + P_i3 s^3 + P_i4 s^4)
P = np.array([
    [1, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
    [0, 0, 0, 0],
    [0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
    [0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
    [0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
    [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
    [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423]])

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0


@njit
def _dense(x_old, K, h, s, out):
    s2 = s * s
    s3 = s2 * s
    s4 = s3 * s
    n = x_old.size
    for j in range(n):
        acc = 0.0
        for i in range(7):
            if i == 1:
                continue
            acc += K[i, j] * (P[i, 0] * s + P[i, 1] * s2 + P[i, 2] * s3 + P[i, 3] * s4)
        out[j] = x_old[j] + h * acc


@njit
def _event_value(ev_coef, ev_level, k, x):
    s = -ev_level[k]
    for j in range(x.size):
        c = ev_coef[k, j]
        if c != 0.0:
            s += c * x[j]
    return s


@njit
def _norm_count(x, p):
    """Components counted by the RMS error norm: those the glider uses (``P_NX_ACTIVE``).

    States a glider does not use stay exactly zero (e.g. the angle of a rotating roll mass
    on a glider with a translating one); counting them would dilute the norm."""
    nn = int(p[L.P_NX_ACTIVE])
    return nn if 0 < nn <= x.size else x.size


@njit
def _initial_step(x, f, u, p, rtol, atol, work, tmp, f1):
    n = x.size
    nn = _norm_count(x, p)
    d0 = 0.0
    d1 = 0.0
    for j in range(n):
        sc = atol + rtol * abs(x[j])
        d0 += (x[j] / sc) ** 2
        d1 += (f[j] / sc) ** 2
    d0 = math.sqrt(d0 / nn)
    d1 = math.sqrt(d1 / nn)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    if not (h0 > 0.0 and math.isfinite(h0)):
        # an overflowing state or derivative (d1 = inf): a small first step, which the step
        # loop rejects down to its floor and reports as diverged
        return 1e-6
    for j in range(n):
        tmp[j] = x[j] + h0 * f[j]
    rhs(0.0, tmp, u, p, f1, work)
    d2 = 0.0
    for j in range(n):
        sc = atol + rtol * abs(x[j])
        d2 += ((f1[j] - f[j]) / sc) ** 2
    d2 = math.sqrt(d2 / nn) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.2
    h = min(100 * h0, h1)
    return h if (h > 0.0 and math.isfinite(h)) else 1e-6


@njit
def dopri_step(x, t, hs, u, p, K, x_new, tmp, work, rtol, atol, nn):
    """One Dormand-Prince 5(4) step of size hs from (t, x) with input u held.

    ``K[0]`` holds f(t, x) on entry (first same as last); K[1..6] and ``x_new`` are filled.
    Returns (error norm, all finite): the RMS over ``nn`` components of the embedded error
    scaled by atol + rtol max(|x|, |x_new|) (Hairer, Norsett & Wanner 1993, II.4).
    """
    n = x.size
    for j in range(n):
        tmp[j] = x[j] + hs * A21 * K[0, j]
    rhs(t + C2 * hs, tmp, u, p, K[1], work)
    for j in range(n):
        tmp[j] = x[j] + hs * (A31 * K[0, j] + A32 * K[1, j])
    rhs(t + C3 * hs, tmp, u, p, K[2], work)
    for j in range(n):
        tmp[j] = x[j] + hs * (A41 * K[0, j] + A42 * K[1, j] + A43 * K[2, j])
    rhs(t + C4 * hs, tmp, u, p, K[3], work)
    for j in range(n):
        tmp[j] = x[j] + hs * (A51 * K[0, j] + A52 * K[1, j] + A53 * K[2, j] + A54 * K[3, j])
    rhs(t + C5 * hs, tmp, u, p, K[4], work)
    for j in range(n):
        tmp[j] = x[j] + hs * (A61 * K[0, j] + A62 * K[1, j] + A63 * K[2, j]
                             + A64 * K[3, j] + A65 * K[4, j])
    rhs(t + hs, tmp, u, p, K[5], work)
    for j in range(n):
        x_new[j] = x[j] + hs * (B1 * K[0, j] + B3 * K[2, j] + B4 * K[3, j]
                               + B5 * K[4, j] + B6 * K[5, j])
    rhs(t + hs, x_new, u, p, K[6], work)
    err = 0.0
    finite = True
    for j in range(n):
        if not math.isfinite(x_new[j]):
            finite = False
        e = hs * (E1 * K[0, j] + E3 * K[2, j] + E4 * K[3, j] + E5 * K[4, j]
                 + E6 * K[5, j] + E7 * K[6, j])
        sc = atol + rtol * max(abs(x[j]), abs(x_new[j]))
        err += (e / sc) ** 2
    return math.sqrt(err / nn), finite


@njit
def trial_step(h, hmax, t, t_lim, dt_out, cap, n_out):
    """The step to try from t towards t_lim: h, at most hmax, shortened to end on t_lim
    (``to_end``) and to the rows the output buffer (``cap`` rows, ``n_out`` written) can take.
    Returns (hs, to_end, status): STATUS_DONE to try it, STATUS_BUFFER_FULL when the buffer
    must be emptied first, STATUS_STEP_TOO_SMALL when hs is round-off of t."""
    hs = min(h, hmax)
    to_end = hs >= t_lim - t
    if to_end:
        hs = t_lim - t
    if dt_out > 0.0 and cap - n_out < int(hs / dt_out) + 2:
        if n_out == 0:
            hs = dt_out * (cap - 2)
            to_end = False
        else:
            return hs, to_end, STATUS_BUFFER_FULL
    if hs < 1e-12 * max(1.0, abs(t)) and not to_end:
        return hs, to_end, STATUS_STEP_TOO_SMALL
    return hs, to_end, STATUS_DONE


@njit
def step_rejected(err, finite):
    """Is a step with error norm ``err`` (``finite``: its stages were finite) rejected?"""
    return not finite or not math.isfinite(err) or err > 1.0


@njit
def retry_step(hs, err, finite):
    """The step to retry after rejecting one of size hs (Hairer, Norsett & Wanner 1993, II.4):
    a tenth after a non-finite step (0.0 when hs is already below 1e-9 s: the state has
    diverged), else the error-controlled shrink, by at most MIN_FACTOR."""
    if not finite or not math.isfinite(err):
        return hs * 0.1 if hs > 1e-9 else 0.0
    return hs * max(MIN_FACTOR, SAFETY * err ** -0.2)


@njit
def next_step(h, hs, err, to_end):
    """The step after an accepted one of size hs with error norm err, grown by at most
    MAX_FACTOR; after a step shortened to end on the limit (``to_end``) the larger of that
    and the step h it was shortened from."""
    fac = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err ** -0.2)
    h_next = hs * fac
    return max(h, h_next) if to_end else h_next


@njit
def crossing(ev_coef, ev_level, ev_dir, ev_old, x, x_new, K, hs, tmp):
    """The first linear event crossed on the step from x (values ``ev_old``) to x_new:
    (index, s) with s in (0, 1] the step fraction of the crossing, located by bisection on
    the dense output; (-1, 1.0) when none."""
    hit = -1
    s_hit = 1.0
    for k in range(ev_level.size):
        g0 = ev_old[k]
        g1 = _event_value(ev_coef, ev_level, k, x_new)
        crosses = (g0 < 0.0 <= g1) if ev_dir[k] > 0 else (
            (g0 > 0.0 >= g1) if ev_dir[k] < 0 else (g0 * g1 < 0.0 or (g1 == 0.0 and g0 != 0.0)))
        if crosses:
            lo, hi = 0.0, 1.0
            glo = g0
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                _dense(x, K, hs, mid, tmp)
                gm = _event_value(ev_coef, ev_level, k, tmp)
                if (gm > 0.0) == (glo > 0.0) and gm != 0.0:
                    lo, glo = mid, gm
                else:
                    hi = mid
                if hi - lo < 1e-15:
                    break
            if hi < s_hit:
                s_hit = hi
                hit = k
    return hit, s_hit


@njit
def integrate(x, t0, t1, u, p, rtol, atol, h, hmax, dt_out, out, n_out, next_k,
              ev_coef, ev_level, ev_dir, max_steps):
    """Integrate ``x`` (modified in place) from t0 towards t1 with constant input u.

    Parameters
    ----------
    x : (n,) state at t0, overwritten with the state at the returned time
    u, p : input and parameter vectors of the model
    rtol, atol : tolerances;  h : first step (<= 0: automatic);  hmax : step cap
    dt_out : output interval; samples are taken at t = k dt_out for k >= next_k
    out : (capacity, 1 + n) buffer, rows (t, x);  n_out : rows already used
    ev_coef, ev_level, ev_dir : linear events c_k . x - level_k crossing with
        sign ev_dir_k (+1 rising, -1 falling, 0 either); ev_coef has shape (m, n)
    max_steps : step budget of this call

    Returns
    -------
    status, t, n_out, next_k, h_next, event_index, n_steps, n_rejected
    """
    n = x.size
    nn = _norm_count(x, p)
    n_ev = ev_level.size
    work = np.empty((9, 10))
    K = np.empty((7, n))
    x_new = np.empty(n)
    tmp = np.empty(n)
    ev_old = np.empty(max(n_ev, 1))
    cap = out.shape[0]
    t = t0
    rhs(t, x, u, p, K[0], work)
    if h <= 0.0:
        h = _initial_step(x, K[0], u, p, rtol, atol, work, tmp, K[1])
    for k in range(n_ev):
        ev_old[k] = _event_value(ev_coef, ev_level, k, x)
    steps = 0
    n_rejected = 0
    while t < t1:
        if steps >= max_steps:
            return STATUS_MAX_STEPS, t, n_out, next_k, h, -1, steps, n_rejected
        hs, to_end, status = trial_step(h, hmax, t, t1, dt_out, cap, n_out)
        if status != STATUS_DONE:
            return status, t, n_out, next_k, h, -1, steps, n_rejected
        # --- one Dormand-Prince step ---------------------------------------
        err, finite = dopri_step(x, t, hs, u, p, K, x_new, tmp, work, rtol, atol, nn)
        if step_rejected(err, finite):
            h_retry = retry_step(hs, err, finite)
            if h_retry == 0.0:
                return STATUS_DIVERGED, t, n_out, next_k, hs, -1, steps, n_rejected
            h = h_retry
            n_rejected += 1
            continue
        steps += 1
        t_new = t1 if to_end else t + hs
        # --- events on the dense output ---------------------------------------
        hit, s_hit = crossing(ev_coef, ev_level, ev_dir, ev_old, x, x_new, K, hs, tmp)
        t_end = t_new if hit < 0 else t + s_hit * hs
        # --- output samples in (t, t_end] ----------------------------------------
        if dt_out > 0.0:
            while next_k * dt_out <= t_end:
                tk = next_k * dt_out
                if tk >= t:
                    s = (tk - t) / hs
                    out[n_out, 0] = tk
                    _dense(x, K, hs, s, tmp)
                    for j in range(n):
                        out[n_out, 1 + j] = tmp[j]
                    n_out += 1
                next_k += 1
        if hit >= 0:
            _dense(x, K, hs, s_hit, tmp)
            for j in range(n):
                x[j] = tmp[j]
            return STATUS_EVENT, t_end, n_out, next_k, h, hit, steps, n_rejected
        for j in range(n):
            x[j] = x_new[j]
            K[0, j] = K[6, j]
        for k in range(n_ev):
            ev_old[k] = _event_value(ev_coef, ev_level, k, x)
        t = t_new
        h = next_step(h, hs, err, to_end)
    return STATUS_DONE, t, n_out, next_k, h, -1, steps, n_rejected
