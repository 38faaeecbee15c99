"""Linearisation of the glider model about its steady glides and spirals.

The Jacobian is taken of the *same* compiled right-hand side that the
simulator integrates (``auglab.model.dynamics.rhs``): central differences
with Richardson extrapolation (error O(h^4), steps scaled per state), no
second model.  It is expressed in reduced coordinates in which the
equilibrium is a fixed point:

* the quaternion is replaced by the ZYX Euler angles roll ``phi`` and pitch
  ``theta`` (their rates follow from Omega by the attitude kinematics that
  the quaternion rate of ``rhs`` encodes);
* the cyclic coordinates are dropped: position x, y, z and heading psi (the
  model does not depend on them; on a spiral the heading turns at a constant
  rate and z falls at a constant rate, so they are not fixed points).  ``z``
  and ``psi`` can be kept (``keep=``) as deviations from the nominal
  trajectory z0 + z_dot t, psi0 + psi_dot t, e.g. for depth or heading
  observability;
* the internal masses that do not move at the trim are dropped: the ballast
  and offset-mass positions r_b, r_w and their rates, r_p3 and its rate.

Actuators (``actuators=``):

* ``"held"`` (default): the actuator settings are held at the trim, the
  reduced state is the rigid-body state (phi, theta, Omega, v) and the
  inputs are step changes of the held settings (rp1, rp2, mb, delta): a
  setting changed and then held is a parameter change, so B = df/d(setting)
  with the mass at rest relative to the hull.  The poles are the glider's
  open-loop stability.
* ``"dynamic"``: the actuator states (rp1, rp2, rp1_dot, rp2_dot, mb, delta)
  are kept, driven by (wp1, wp2, mb_dot, delta_dot); each actuator adds
  integrator poles at zero.

The vertical-plane subsystem of Leonard & Graver (2001), IEEE J. Oceanic
Eng. 26(4), 633-645, section IV (states theta, Omega2, v1, v3, r_p1,
r_p1_dot, m_b; inputs moving-mass acceleration w_p1 and ballast rate
mb_dot) is ``planar_subsystem``.  Every returned ``control.StateSpace``
carries ``dropped_states`` (the full-model states not in it, with the reason
in ``dropped_reason``), ``equilibrium``, ``x_trim`` (full state) and
``z_trim`` (reduced trim values, in state order).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from auglab.errors import ConfigError
from auglab.model import layout as L

ATTITUDE = ("phi", "theta", "psi")
RATES = ("Omega1", "Omega2", "Omega3")
VELOCITIES = ("v1", "v2", "v3")
ACTUATOR_STATES = ("rp1", "rp2", "rp1_dot", "rp2_dot", "mb", "delta")
DYNAMIC_INPUTS = ("wp1", "wp2", "mb_dot", "delta_dot")
HELD_INPUTS = ("rp1", "rp2", "mb", "delta")
SENSORS = ("depth", "pitch", "roll", "heading", "speed")
PLANAR_STATES = ("theta", "Omega2", "v1", "v3", "rp1", "rp1_dot", "mb")
PLANAR_INPUTS = ("wp1", "mb_dot")

# index in the full state of the reduced coordinates that are copied verbatim
_FULL_INDEX = {"Omega1": 7, "Omega2": 8, "Omega3": 9, "v1": 10, "v2": 11, "v3": 12,
               "rp1": 13, "rp2": 14, "rp1_dot": 16, "rp2_dot": 17, "mb": L.MB, "delta": L.DELTA,
               "z": L.IB + 2}
_INPUT_INDEX = {"wp1": 0, "wp2": 1, "mb_dot": L.MB_DOT, "delta_dot": L.DELTA_DOT}
_UNITS = {"phi": "rad", "theta": "rad", "psi": "rad", "z": "m", "Omega1": "rad/s",
          "Omega2": "rad/s", "Omega3": "rad/s", "v1": "m/s", "v2": "m/s", "v3": "m/s",
          "rp1": "m", "rp2": "m", "rp1_dot": "m/s", "rp2_dot": "m/s", "mb": "kg", "delta": "rad",
          "wp1": "m/s^2", "wp2": "m/s^2", "mb_dot": "kg/s", "delta_dot": "rad/s",
          "depth": "m", "pitch": "rad", "roll": "rad", "heading": "rad", "speed": "m/s"}


def units(name: str) -> str:
    """SI unit of a reduced state, input or sensor name."""
    return _UNITS[name]


# --------------------------------------------------------------------------- the reduced model
@dataclass
class ReducedModel:
    """The glider model in reduced coordinates about one equilibrium.

    ``rate(z, u)`` is dz/dt computed with ``auglab.model.dynamics.rhs`` at the
    full state ``full_state(z, u)``; ``z`` and ``u`` are absolute values (the
    trim is ``z_trim``, ``u_trim``), in the order of ``states`` / ``inputs``.
    """
    glider: object
    equilibrium: object
    kind: str                 # "glide" or "spiral"
    states: tuple
    inputs: tuple
    x_trim: np.ndarray        # full trim state
    z_trim: np.ndarray
    u_trim: np.ndarray
    p: np.ndarray

    def __post_init__(self):
        self._work = np.empty((9, 10))
        self._dx = np.empty(L.NX)
        self._u = np.zeros(L.NU)
        phi, theta, psi = _euler(self.x_trim)
        self._att0 = {"phi": phi, "theta": theta, "psi": psi}

    def full_state(self, z, u=None):
        """Full model state and input (x, u_full) of reduced state z and input u."""
        from auglab.model.frames import quaternion_from_euler
        x = self.x_trim.copy()
        uf = self._u.copy()
        att = dict(self._att0)
        for name, val in zip(self.states, z):
            if name in att:
                att[name] = val
            else:
                x[_FULL_INDEX[name]] = val
        if u is not None:
            for name, val in zip(self.inputs, u):
                if name in _INPUT_INDEX:
                    uf[_INPUT_INDEX[name]] = val
                else:                                  # a held setting
                    x[_FULL_INDEX[name]] = val
        x[L.Q] = quaternion_from_euler(att["phi"], att["theta"], att["psi"])
        return x, uf

    def rate(self, z, u=None) -> np.ndarray:
        """dz/dt of the reduced state (same compiled rhs as the simulator)."""
        from auglab.model.dynamics import rhs
        x, uf = self.full_state(z, u)
        rhs(0.0, x, uf, self.p, self._dx, self._work)
        dx = self._dx
        att = dict(self._att0)
        for name, val in zip(self.states, z):
            if name in att:
                att[name] = val
        phi, theta = att["phi"], att["theta"]
        w1, w2, w3 = x[L.OMEGA]
        # ZYX attitude kinematics (Fossen 2011, eq. 2.29), the Euler-angle form of q' = q (x) Omega / 2
        sf, cf, ct = math.sin(phi), math.cos(phi), math.cos(theta)
        out = np.empty(len(self.states))
        for k, name in enumerate(self.states):
            if name == "phi":
                out[k] = w1 + (w2 * sf + w3 * cf) * math.tan(theta)
            elif name == "theta":
                out[k] = w2 * cf - w3 * sf
            elif name == "psi":
                out[k] = (w2 * sf + w3 * cf) / ct
            else:
                out[k] = dx[_FULL_INDEX[name]]
        return out

    def output(self, z, sensors) -> np.ndarray:
        """Sensor readings of reduced state z: depth z, pitch, roll, heading, speed |v|."""
        x, _ = self.full_state(z)
        phi, theta, psi = _euler(x)
        vals = {"depth": x[L.IB + 2], "pitch": theta, "roll": phi, "heading": psi,
                "speed": float(np.linalg.norm(x[L.V]))}
        return np.array([vals[s] for s in sensors])

    def step_sizes(self, names) -> np.ndarray:
        """Finite-difference steps: 1e-3 of a typical size of each coordinate."""
        g = self.glider
        V = float(np.linalg.norm(self.x_trim[L.V]))
        a = g.actuators
        typical = {"phi": 1.0, "theta": 1.0, "psi": 1.0, "z": 1.0,
                   "Omega1": V / g.length, "Omega2": V / g.length, "Omega3": V / g.length,
                   "v1": V, "v2": V, "v3": V,
                   "rp1": 0.5 * (a.rp1_range[1] - a.rp1_range[0]),
                   # no lateral travel (a rotating roll mass): any step, the input does nothing
                   "rp2": 0.5 * (a.rp2_range[1] - a.rp2_range[0]) or 0.01,
                   "rp1_dot": a.rp_speed_max, "rp2_dot": a.rp_speed_max,
                   "mb": 0.5 * (a.mb_range[1] - a.mb_range[0]), "delta": 0.1,
                   "wp1": a.rp_accel_max, "wp2": a.rp_accel_max, "mb_dot": a.pump_rate,
                   "delta_dot": math.radians(a.rudder_rate_deg_s)}
        return np.array([1e-3 * typical[n] for n in names])


def _euler(x):
    from auglab.model.frames import euler_from_rotation, rotation_from_quaternion
    return euler_from_rotation(rotation_from_quaternion(*x[L.Q]))


def jacobian(f, x0, h) -> np.ndarray:
    """Jacobian of f at x0 by central differences with one Richardson step.

    D(h) = (f(x+h) - f(x-h)) / 2h has error c h^2 + O(h^4), so
    (4 D(h/2) - D(h)) / 3 has error O(h^4) (Press et al., Numerical Recipes,
    section 5.7).  ``h`` is the per-coordinate step.
    """
    x0 = np.asarray(x0, dtype=float)
    f0 = np.asarray(f(x0))
    J = np.empty((f0.size, x0.size))
    for j in range(x0.size):
        def d(hj):
            e = np.zeros_like(x0)
            e[j] = hj
            return (np.asarray(f(x0 + e)) - np.asarray(f(x0 - e))) / (2 * hj)
        J[:, j] = (4 * d(h[j] / 2) - d(h[j])) / 3
    return J


# --------------------------------------------------------------------------- building
def _kind_and_state(glider, equilibrium, heading_deg):
    from auglab.equilibria import SteadyGlide, SteadySpiral, glide_state, spiral_state
    if isinstance(equilibrium, SteadyGlide):
        return "glide", glide_state(glider, equilibrium, heading_deg=heading_deg)
    if isinstance(equilibrium, SteadySpiral):
        return "spiral", spiral_state(glider, equilibrium, heading_deg=heading_deg)
    raise ConfigError("equilibrium", type(equilibrium).__name__,
                      "must be a SteadyGlide (steady_glide) or SteadySpiral (steady_spiral)")


def reduced_model(glider, equilibrium, states, inputs, *, heading_deg: float = 0.0) -> ReducedModel:
    """The ReducedModel with the given reduced state and input names (checked)."""
    from auglab.model.params import pack
    kind, x0 = _kind_and_state(glider, equilibrium, heading_deg)
    allowed_states = ("phi", "theta", "psi", "z") + RATES + VELOCITIES + ACTUATOR_STATES
    for s in states:
        if s not in allowed_states:
            raise ConfigError("states", s, f"allowed reduced states: {list(allowed_states)}")
    for s in inputs:
        if s in DYNAMIC_INPUTS:
            continue
        if s not in HELD_INPUTS or s in states:
            raise ConfigError("inputs", s, f"allowed inputs: {list(DYNAMIC_INPUTS)}, or held settings "
                              f"{list(HELD_INPUTS)} that are not states")
    m = ReducedModel(glider, equilibrium, kind, tuple(states), tuple(inputs), x0,
                     np.zeros(len(states)), np.zeros(len(inputs)), pack(glider))
    phi, theta, psi = _euler(x0)
    att = {"phi": phi, "theta": theta, "psi": psi}
    m.z_trim = np.array([att[s] if s in att else x0[_FULL_INDEX[s]] for s in states])
    m.u_trim = np.array([0.0 if s in _INPUT_INDEX else x0[_FULL_INDEX[s]] for s in inputs])
    return m


def _dropped(states, inputs, kind):
    reasons = {}
    for s in ("x", "y"):
        reasons[s] = "cyclic (the model does not depend on horizontal position)"
    if "z" not in states:
        reasons["z"] = "cyclic (no dependence on depth; falls at the constant sink rate)"
    if "psi" not in states:
        reasons["psi"] = ("cyclic heading" + (" (turns at the constant yaw rate of the spiral)"
                                              if kind == "spiral" else ""))
    reasons["q"] = "quaternion replaced by the Euler angles (phi, theta[, psi])"
    for s in ("phi", "Omega1", "Omega3", "v2"):
        if s not in states:
            reasons[s] = "held at the symmetric trim (out-of-plane; invariant subspace)"
    reasons["rp3, rp3_dot"] = "fixed vertical moving-mass offset"
    reasons["rb, rb_dot, rw, rw_dot"] = "ballast and offset-mass positions fixed"
    for s in ACTUATOR_STATES:
        if s not in states:
            reasons[s] = "actuator held" + (" (its setting is an input)" if s in inputs else " at the trim")
    return reasons


def _statespace(model: ReducedModel, outputs, name, dropped):
    import control
    n = len(model.states)
    hz = model.step_sizes(model.states)
    A = jacobian(lambda z: model.rate(z, model.u_trim), model.z_trim, hz)
    if model.inputs:
        hu = np.array([model.step_sizes([s])[0] for s in model.inputs])
        B = jacobian(lambda u: model.rate(model.z_trim, u), model.u_trim, hu)
    else:
        B = np.zeros((n, 0))
    if outputs is None:
        C, out_names = np.eye(n), list(model.states)
    else:
        out_names = list(outputs)
        for s in out_names:
            if s not in SENSORS:
                raise ConfigError("outputs", s, f"allowed sensors: {list(SENSORS)}")
        C = jacobian(lambda z: model.output(z, out_names), model.z_trim, hz)
        C[np.abs(C) < 1e-12] = 0.0
    D = np.zeros((C.shape[0], B.shape[1]))
    # check that the trim is a fixed point of the reduced coordinates
    # (kept cyclic coordinates z, psi move at constant rates: deviations from that are the states)
    res = model.rate(model.z_trim, model.u_trim)
    res[[k for k, s in enumerate(model.states) if s in ("z", "psi")]] = 0.0
    typical_rate = np.abs(A) @ (hz * 1e3)
    if np.any(np.abs(res) > 1e-6 * np.maximum(typical_rate, 1e-3)):
        k = int(np.argmax(np.abs(res)))
        raise ConfigError("equilibrium", f"d{model.states[k]}/dt = {res[k]:.3g}",
                          "is not an equilibrium of the model (solve it with steady_glide/steady_spiral)")
    sys = control.ss(A, B, C, D, states=list(model.states), inputs=list(model.inputs),
                     outputs=out_names, name=name)
    sys.dropped_states = tuple(dropped)
    sys.dropped_reason = dict(dropped)
    sys.equilibrium = model.equilibrium
    sys.x_trim = model.x_trim.copy()
    sys.z_trim = model.z_trim.copy()
    sys.u_trim = model.u_trim.copy()
    sys.kind = model.kind
    sys.units = {s: _UNITS[s] for s in list(model.states) + list(model.inputs) + out_names}
    return sys


def _name(glider, equilibrium, kind, extra=""):
    e = equilibrium
    if kind == "glide":
        core = f"{glider.name} glide {e.glide_angle_deg:g} deg {e.speed:g} m/s"
    else:
        core = (f"{glider.name} spiral {e.glide_angle_deg:.3g} deg {e.speed:.3g} m/s "
                f"rudder {e.rudder_deg:g} deg")
    return (core + extra).replace(".", "p")   # python-control forbids '.' in system names


def linearize(glider, equilibrium, *, actuators: str = "held", keep=(), outputs=None,
              heading_deg: float = 0.0):
    """Linearise the glider about a steady glide or steady spiral.

    Parameters
    ----------
    glider : Glider
    equilibrium : SteadyGlide (``steady_glide``) or SteadySpiral (``steady_spiral``)
    actuators : "held" (actuator settings held at the trim; inputs are step
        changes of the settings rp1, rp2 [m], mb [kg], delta [rad]) or
        "dynamic" (actuator states kept, inputs wp1, wp2 [m/s^2], mb_dot [kg/s],
        delta_dot [rad/s])
    keep : cyclic coordinates to keep as deviations from the nominal
        trajectory: any of "z" [m], "psi" [rad]
    outputs : None (outputs = states) or sensor names from
        ("depth", "pitch", "roll", "heading", "speed"); "depth" needs "z" kept
        and "heading" needs "psi" (they are added to ``keep`` automatically)
    heading_deg : heading of the trim (the poles do not depend on it)

    Returns
    -------
    control.StateSpace, states (phi, theta, [psi], [z], Omega1..3, v1..3
    [, rp1, rp2, rp1_dot, rp2_dot, mb, delta]), with attributes
    ``dropped_states`` / ``dropped_reason`` (what was removed and why),
    ``equilibrium``, ``x_trim``, ``z_trim``, ``u_trim``, ``kind``, ``units``.
    """
    keep = list(keep)
    for k in keep:
        if k not in ("z", "psi"):
            raise ConfigError("keep", k, "allowed cyclic coordinates to keep: ['z', 'psi']")
    if outputs is not None:
        outputs = list(outputs)
        if "depth" in outputs and "z" not in keep:
            keep.append("z")
        if "heading" in outputs and "psi" not in keep:
            keep.append("psi")
    if actuators == "held":
        act_states, inputs = (), HELD_INPUTS
    elif actuators == "dynamic":
        act_states, inputs = ACTUATOR_STATES, DYNAMIC_INPUTS
    else:
        raise ConfigError("actuators", actuators, "must be 'held' or 'dynamic'")
    states = ["phi", "theta"] + [s for s in ("psi", "z") if s in keep] + list(RATES) + list(VELOCITIES)
    states += list(act_states)
    model = reduced_model(glider, equilibrium, states, inputs, heading_deg=heading_deg)
    dropped = _dropped(states, inputs, model.kind)
    return _statespace(model, outputs, _name(glider, equilibrium, model.kind), dropped)


def planar_subsystem(glider, glide, *, depth: bool = False, outputs=None):
    """The vertical-plane glide subsystem of Leonard & Graver (2001), section IV.

    States (theta [rad], Omega2 [rad/s], v1, v3 [m/s], rp1 [m], rp1_dot [m/s],
    mb [kg]) plus depth deviation z [m] when ``depth`` (or a "depth" output);
    inputs moving-mass acceleration wp1 [m/s^2] and ballast rate mb_dot
    [kg/s].  The out-of-plane states are held at the wings-level trim: the
    vertical plane is an invariant subspace of the model at a symmetric trim,
    so this is the exact restriction of the full Jacobian.  ``outputs``: None
    (outputs = states) or sensors from ("depth", "pitch", "speed").
    """
    from auglab.equilibria import SteadyGlide
    if not isinstance(glide, SteadyGlide):
        raise ConfigError("equilibrium", type(glide).__name__,
                          "the planar subsystem needs a steady glide (SteadyGlide from steady_glide)")
    if outputs is not None:
        for s in outputs:
            if s not in ("depth", "pitch", "speed"):
                raise ConfigError("outputs", s, "planar sensors: ['depth', 'pitch', 'speed']")
        depth = depth or "depth" in outputs
    states = list(PLANAR_STATES)
    if depth:
        states.insert(1, "z")
    model = reduced_model(glider, glide, states, PLANAR_INPUTS)
    dropped = _dropped(states, PLANAR_INPUTS, "glide")
    return _statespace(model, outputs, _name(glider, glide, "glide", " (planar)"), dropped)


# --------------------------------------------------------------------------- reduced <-> full
def reduced_state(sys, x) -> np.ndarray:
    """Absolute reduced coordinates (in ``sys.state_labels`` order) of a full state x.

    Cyclic coordinates kept in ``sys`` (z, psi) are returned as their
    absolute values; subtract the nominal trajectory for deviations.
    """
    phi, theta, psi = _euler(np.asarray(x))
    att = {"phi": phi, "theta": theta, "psi": psi}
    return np.array([att[s] if s in att else x[_FULL_INDEX[s]] for s in sys.state_labels])


def perturbed_state(sys, dz) -> np.ndarray:
    """The full model state at the trim of ``sys`` displaced by dz in its reduced coordinates."""
    from auglab.model.frames import quaternion_from_euler
    x = np.array(sys.x_trim, dtype=float)
    phi, theta, psi = _euler(x)
    att = {"phi": phi, "theta": theta, "psi": psi}
    for name, z0, d in zip(sys.state_labels, sys.z_trim, dz):
        if name in att:
            att[name] = z0 + d
        else:
            x[_FULL_INDEX[name]] = z0 + d
    x[L.Q] = quaternion_from_euler(att["phi"], att["theta"], att["psi"])
    return x
