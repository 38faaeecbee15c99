"""The closed loop, compiled: plant, actuators, a sampled controller and guidance, stepped together.

``fly`` integrates the glider model (``auglab.model.dynamics.rhs``, Dormand-Prince 5(4) steps
of ``auglab.solver.dopri5``) with the inputs the actuators give (``auglab.actuators``:
piecewise-constant rates with known switch times, which the steps never cross), samples the
controller every period (zero-order hold; ``auglab.controllers.laws``) and the waypoint
guidance before it (``auglab.controllers.guidance``), writes the output rows on the global grid
t_k = k dt_out from the dense output (state, inputs, commands, controller outputs, mission
columns), and stops at linear state events.  Python is entered only at mission events - an
event crossed (an inflection depth, the seabed, ...), a waypoint reached, a full output
buffer, ``t_stop`` - or at every sample of a controller written in Python (``PYTHON``) or of
raw inputs (``simulate(inputs=callable)``).

Sampling without cutting the steps: a controller sample at t_s inside a step is taken on the
dense output (the solver's interpolant, of the step's accuracy).  When the sample changes
nothing the actuators will do (the same targets, or a target within ``POS_TOL`` of a channel
at rest), the step goes on: a steady glide keeps its ~5 s steps under a 0.5 s controller.
When it changes the inputs, the step is cut at t_s, the state taken from the interpolant and
the integration restarted with the new inputs; the next steps then end on the sample times
until the inputs stop changing.  Output rows at a sample time carry the values after it (the
commands are right-continuous in time).

There is one implementation of this stepping: missions (``auglab.missions.flight.Flight``),
``auglab.simulate`` and the regulation experiments of ``auglab.analysis`` all use it.
"""
import math

import numpy as np

from auglab import actuators as A
from auglab.controllers import laws
from auglab.controllers import guidance as G
from auglab.model import layout as L
from auglab.model._jit import njit
from auglab.model.dynamics import rhs
from auglab.solver.dopri5 import (STATUS_BUFFER_FULL, STATUS_DIVERGED, STATUS_DONE, STATUS_EVENT,
                                  STATUS_MAX_STEPS, STATUS_STEP_TOO_SMALL, _dense, _event_value,
                                  _initial_step, _norm_count, crossing, dopri_step, next_step,
                                  retry_step, step_rejected, trial_step)

#: the loop stopped at a sample Python must take (a PYTHON controller, raw inputs)
STATUS_SAMPLE = 3
#: the loop stopped at the sample where the guidance reached its waypoint
STATUS_ARRIVAL = 4

# the extra columns of an output row after t and the state: inputs, commands, controller
# outputs, mission columns (leg, target_wp, ref_theta, ref_psi)
NAUX = 4
AUX_LEG, AUX_TARGET, AUX_REF_THETA, AUX_REF_PSI = 0, 1, 2, 3
X_CMD = 0
X_CTL = A.NCMD
X_AUX = A.NCMD + laws.MAX_OUTPUTS
NEXTRA = X_AUX + NAUX
NCOL = 1 + L.NX + L.NU + NEXTRA

# the baseline command (the leg's trim and the mission's own settings): mode, value per channel
# counters
K_SAMPLES, K_CUTS, K_STEPS, K_REJECTED = 0, 1, 2, 3
# controller-side saturation events of the log: channel -1 (pitch), -2 (heading)
CTL_SAT = 6
# log row kind of a controller output at its limit
LOG_CTL_PITCH, LOG_CTL_HEADING = -1.0, -2.0


@njit
def _write_row(out, n, t, xs, u, extra):
    out[n, 0] = t
    for j in range(L.NX):
        out[n, 1 + j] = xs[j]
    for j in range(L.NU):
        out[n, 1 + L.NX + j] = u[j]
    for j in range(NEXTRA):
        out[n, 1 + L.NX + L.NU + j] = extra[j]


@njit
def take_command(act, base, cmd_mode, cmd_val, t, log, n_log, changed):
    """Merge the controller's command into the baseline (a channel the controller sets wins) and
    hand every commanded channel to the actuators; ``changed[c]`` = 1 where channel c's mode or
    value changed.  Returns the new log count."""
    for c in range(A.NCH):
        b = c * A.STRIDE
        mode = cmd_mode[c] if cmd_mode[c] != 0 else int(base[2 * c])
        if mode == 0:
            changed[c] = 0
            continue
        value = cmd_val[c] if cmd_mode[c] != 0 else base[2 * c + 1]
        old_mode, old_value = act[b + A.A_MODE], act[b + A.A_VALUE]
        n_log = A.command(act, c, mode, value, t, log, n_log)
        changed[c] = 1 if (act[b + A.A_MODE] != old_mode or act[b + A.A_VALUE] != old_value
                           or mode == A.MODE_RATE) else 0
    return n_log


@njit
def replan(act, changed, xs, t, horizon, u, log, n_log):
    """Plan the changed channels from state xs at t; returns (inputs changed, log count)."""
    any_change = False
    for c in range(A.NCH):
        if changed[c] == 0:
            continue
        was_at_rest = A.at_rest(act, c)
        n_log = A.plan_channel(act, c, xs, t, horizon, log, n_log)
        if not (was_at_rest and A.at_rest(act, c)):
            any_change = True
    if any_change:
        A.inputs(act, t, u)
    return any_change, n_log


@njit
def sample(t, xs, u, act, ctl, gd, base, extra, log, n_log, cnt, changed, cmd_mode, cmd_val,
           outs):
    """One controller sample at t on state xs: guidance, the law, the actuators.

    Returns (status, inputs changed, log count): status STATUS_ARRIVAL (the guidance reached its
    waypoint: nothing else is done), STATUS_SAMPLE (a Python controller: Python samples it), or
    STATUS_DONE."""
    heading_ref = math.nan
    if gd[G.G_ON] != 0.0:
        if G.guide(gd, t, xs):
            return STATUS_ARRIVAL, False, n_log
        heading_ref = gd[G.G_HREF]
    kind = int(ctl[laws.C_KIND])
    if kind == laws.PYTHON or kind == laws.RAW:
        return STATUS_SAMPLE, False, n_log
    cnt[K_SAMPLES] += 1
    nout = laws.update(ctl, t, xs, heading_ref, cmd_mode, cmd_val, outs)
    for j in range(laws.MAX_OUTPUTS):
        extra[X_CTL + j] = outs[j] if j < nout else math.nan
    edges = laws.saturation_edges(ctl)
    if edges & 1:
        n_log = A._log(log, n_log, t, LOG_CTL_PITCH, CTL_SAT, 0.0, 0.0, 0.0)
    if edges & 2:
        n_log = A._log(log, n_log, t, LOG_CTL_HEADING, CTL_SAT, 0.0, 0.0, 0.0)
    n_log = take_command(act, base, cmd_mode, cmd_val, t, log, n_log, changed)
    if heading_ref == heading_ref:
        extra[X_AUX + AUX_REF_PSI] = heading_ref
    elif kind == laws.PID_HEADING or kind == laws.PID_PITCH_HEADING:
        extra[X_AUX + AUX_REF_PSI] = ctl[laws.HEADING + laws.D_REF]
    A.command_values(act, extra[X_CMD:X_CMD + A.NCMD])
    horizon = ctl[laws.C_NEXT] + ctl[laws.C_PERIOD] - t
    moved, n_log = replan(act, changed, xs, t, horizon, u, log, n_log)
    return STATUS_DONE, moved, n_log


@njit
def fly(x, t, t_stop, u, p, rtol, atol, h, hmax, dt_out, out, n_out, next_k,
        ev_coef, ev_level, ev_dir, act, ctl, gd, base, extra, log, n_log, cnt, effort,
        max_steps):
    """Fly the closed loop from (t, x) towards ``t_stop`` (see the module docstring).

    Parameters
    ----------
    x : (NX,) state, overwritten with the state at the returned time;  u : (NU,) the inputs
        in force (updated)
    p : model parameters;  rtol, atol, h (<= 0: automatic), hmax : solver settings
    dt_out, out, n_out, next_k : the output grid and buffer (rows of NCOL columns)
    ev_coef, ev_level, ev_dir : linear state events (as ``dopri5.integrate``)
    act, ctl, gd : actuator, controller and guidance states; ``ctl[C_NEXT]`` is the next
        sample time (<= t: a sample now)
    base : (2 NCH,) the baseline command (mode, value) per channel
    extra : (NEXTRA,) the current commands, controller outputs and mission columns
    log, n_log : the saturation log;  cnt : (4,) counters (samples, cuts, steps, rejected)
    effort : (NU,) the integrals of |u_j| dt so far (exact: the inputs are piecewise constant)

    Returns
    -------
    status, t, n_out, next_k, h, event index, n_log
    """
    n = x.size
    nn = _norm_count(x, p)
    n_ev = ev_level.size
    work = np.empty((9, 10))
    K = np.empty((7, n))
    x_new = np.empty(n)
    tmp = np.empty(n)
    xs = np.empty(n)
    ev_old = np.empty(max(n_ev, 1))
    changed = np.zeros(A.NCH, dtype=np.int64)
    cmd_mode = np.zeros(A.NCH, dtype=np.int64)
    cmd_val = np.zeros(A.NCH)
    outs = np.zeros(laws.MAX_OUTPUTS)
    cap = out.shape[0]
    period = ctl[laws.C_PERIOD]
    python = int(ctl[laws.C_KIND]) == laws.PYTHON or int(ctl[laws.C_KIND]) == laws.RAW
    raw = int(ctl[laws.C_KIND]) == laws.RAW
    # a sample due now (a reset, a resumed sample)
    if ctl[laws.C_NEXT] <= t + 1e-9:
        status, moved, n_log = sample(t, x, u, act, ctl, gd, base, extra, log, n_log, cnt,
                                      changed, cmd_mode, cmd_val, outs)
        if status != STATUS_DONE:
            return status, t, n_out, next_k, h, -1, n_log
        ctl[laws.C_NEXT] += period
        if moved:
            cnt[K_CUTS] += 1
    if not raw:                 # (raw inputs are Python's to set)
        A.inputs(act, t, u)
    capped = python
    rhs(t, x, u, p, K[0], work)
    if h <= 0.0:
        h = _initial_step(x, K[0], u, p, rtol, atol, work, tmp, K[1])
    for k in range(n_ev):
        ev_old[k] = _event_value(ev_coef, ev_level, k, x)
    steps = 0
    while t < t_stop:
        if steps >= max_steps:
            return STATUS_MAX_STEPS, t, n_out, next_k, h, -1, n_log
        t_lim = min(t_stop, A.next_switch(act, t))
        if capped:
            t_lim = min(t_lim, ctl[laws.C_NEXT])
        hs, to_end, status = trial_step(h, hmax, t, t_lim, dt_out, cap, n_out)
        if status != STATUS_DONE:
            return status, t, n_out, next_k, h, -1, n_log
        err, finite = dopri_step(x, t, hs, u, p, K, x_new, tmp, work, rtol, atol, nn)
        if step_rejected(err, finite):
            h_retry = retry_step(hs, err, finite)
            if h_retry == 0.0:
                return STATUS_DIVERGED, t, n_out, next_k, hs, -1, n_log
            h = h_retry
            cnt[K_REJECTED] += 1
            continue
        steps += 1
        cnt[K_STEPS] += 1
        t_new = t_lim if to_end else t + hs
        hit, s_hit = crossing(ev_coef, ev_level, ev_dir, ev_old, x, x_new, K, hs, tmp)
        t_end = t_new if hit < 0 else t + s_hit * hs
        # --- output rows and controller samples in (t, t_end], in time order ----------
        cut = False
        status = STATUS_DONE
        while True:
            t_out = next_k * dt_out if dt_out > 0.0 else math.inf
            t_smp = ctl[laws.C_NEXT]
            if t_smp >= t_stop:                   # a sample at t_stop is the next call's
                t_smp = math.inf
            if t_smp <= t_out:
                if t_smp > t_end:
                    break
                if t_smp <= t:                    # (a sample at the step's start is taken)
                    t_smp = t
                if t_smp == t_new and hit < 0:    # the step ends on the sample: its end state
                    for j in range(n):
                        xs[j] = x_new[j]
                else:
                    _dense(x, K, hs, (t_smp - t) / hs, xs)
                status, moved, n_log = sample(t_smp, xs, u, act, ctl, gd, base, extra, log,
                                              n_log, cnt, changed, cmd_mode, cmd_val, outs)
                if status != STATUS_DONE:         # Python's turn at t_smp
                    cut = True
                    t_cut = t_smp
                    break
                ctl[laws.C_NEXT] += period
                if moved:                         # the inputs change at t_smp: cut the step
                    cut = True
                    t_cut = t_smp
                    cnt[K_CUTS] += 1
                    break
            else:
                if t_out > t_end:
                    break
                if t_out >= t:
                    _dense(x, K, hs, (t_out - t) / hs, tmp)
                    _write_row(out, n_out, t_out, tmp, u, extra)
                    n_out += 1
                next_k += 1
        capped = python or cut
        t_done = t_cut if cut else t_end
        for j in range(L.NU):
            effort[j] += abs(u[j]) * (t_done - t)
        if cut:
            for j in range(n):
                x[j] = xs[j]
            t = t_cut
            if status != STATUS_DONE:
                return status, t, n_out, next_k, h, -1, n_log
            rhs(t, x, u, p, K[0], work)
            for k in range(n_ev):
                ev_old[k] = _event_value(ev_coef, ev_level, k, x)
            continue
        if hit >= 0:
            _dense(x, K, hs, s_hit, tmp)
            for j in range(n):
                x[j] = tmp[j]
            return STATUS_EVENT, t_end, n_out, next_k, h, hit, n_log
        for j in range(n):
            x[j] = x_new[j]
            K[0, j] = K[6, j]
        for k in range(n_ev):
            ev_old[k] = _event_value(ev_coef, ev_level, k, x)
        t = t_new
        # an actuator piece ended: the inputs change here
        switched = False
        for c in range(A.NCH):
            b = c * A.STRIDE
            kk = int(act[b + A.A_PIECE])
            if kk < act[b + A.A_NPIECE] and act[b + A.A_END + kk] <= t + 1e-12 * max(1.0, abs(t)):
                switched = True
        if switched:
            A.inputs(act, t, u)
            rhs(t, x, u, p, K[0], work)
        h = next_step(h, hs, err, to_end)
    return STATUS_DONE, t, n_out, next_k, h, -1, n_log


@njit
def python_command(t, xs, u, act, ctl, base, extra, log, n_log, cnt, changed, cmd_mode,
                   cmd_val, horizon):
    """A Python controller's command at sample t (``cmd_mode``/``cmd_val`` per channel) handed
    to the actuators as ``sample`` does for the compiled laws; returns the log count."""
    cnt[K_SAMPLES] += 1
    n_log = take_command(act, base, cmd_mode, cmd_val, t, log, n_log, changed)
    A.command_values(act, extra[X_CMD:X_CMD + A.NCMD])
    moved, n_log = replan(act, changed, xs, t, horizon, u, log, n_log)
    if moved:
        cnt[K_CUTS] += 1
    return n_log


__all__ = ["fly", "python_command", "NCOL", "NEXTRA", "STATUS_SAMPLE", "STATUS_ARRIVAL",
           "STATUS_DONE", "STATUS_EVENT", "STATUS_BUFFER_FULL", "STATUS_DIVERGED",
           "STATUS_STEP_TOO_SMALL", "STATUS_MAX_STEPS"]
