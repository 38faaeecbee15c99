"""The controller interface: what a controller sees, what it commands, and when it runs.

A controller is a plain object with three members::

    period: float                           # sampling period [s]; math.inf = open loop
    reset(glider, trim) -> None             # at mission start and at every inflection
    update(t, measurement) -> Command       # at t = t_reset + k * period (zero-order hold)

* ``reset(glider, trim)`` receives the Glider and the new trim, a
  ``auglab.equilibria.SteadyGlide`` (``trim.pitch_deg``, ``trim.rp1``,
  ``trim.mb``, ``trim.glide_angle_deg``, ...).  Controllers keep their own state
  (integrators, previous samples) and clear what they must here.  Right after
  ``reset`` the mission calls ``update`` once at the same time, so a command is
  issued at once; later samples follow every ``period`` seconds.  An open-loop
  controller (``period = math.inf``) is updated only after a reset.
* ``update(t, m)`` receives a :class:`Measurement` (what a glider measures:
  depth, pitch, roll, heading, speed through water and position, plus the full
  model state for model-based controllers such as LQR, and the guidance
  heading set-point when a mission provides one) and returns a :class:`Command`.
  The derivative terms of PID controllers must use the sampled measurements
  (differences over ``period``), never solver stages.

Commands
--------
Each actuator channel takes either a target or a rate, never both at once:

===========  ==========  ====================================================
channel      target      rate
===========  ==========  ====================================================
moving mass  ``rp1`` m   ``wp1`` m/s^2 (acceleration along body x)
(lateral)    ``rp2`` m   ``wp2`` m/s^2
ballast      ``mb`` kg   ``mb_dot`` kg/s
rudder       ``rudder_deg`` deg   --
roll mass    ``roll_angle_deg`` deg  -- (a rotating eccentric roll mass)
===========  ==========  ====================================================

Targets go through the actuator profiles of ``auglab.actuators`` (time-optimal
bang-coast-bang moving-mass motion within ``rp_accel_max``/``rp_speed_max``,
ballast pumped at ``pump_rate``, rudder slewed at ``rudder_rate_deg_s``, a rotating
roll mass turned within ``roll.gamma_rate_deg_s``/``gamma_accel_deg_s2``); rates
are limited by the same actuator limits and ranges.  Anything outside a limit
is clipped *and* recorded as a ``saturation`` event.  A field left ``None``
keeps the channel's previous command.  ``outputs`` carries controller
internals (errors, integrator states, raw PID outputs) that are logged in the
time series as ``ctl_<name>`` columns; the names of the first sample fix the
columns, so a controller should report the same names at every sample.  An
output named ``<name>_saturated`` (0/1) is recorded as a saturation event when
it turns on.

The mission issues a baseline command (the trim ``rp1``/``mb`` of the leg and
the mission's own ``rudder_deg``/``rp2``); the controller's command overrides
the channels it sets (:func:`merge`), so a heading controller alone leaves the
trim in place.  Controllers are composed with :class:`Composite`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Protocol, runtime_checkable

import numpy as np

from auglab.errors import ConfigError
from auglab.model import layout as L

#: (target field, rate field) of each actuator channel (rate None: target only)
CHANNELS = (("rp1", "wp1"), ("rp2", "wp2"), ("mb", "mb_dot"), ("rudder_deg", None),
            ("roll_angle_deg", None))


@dataclass(frozen=True)
class Measurement:
    """What the glider's control loop sees at one sample (SI, radians).

    ``depth`` is z (positive down) [m]; ``pitch``/``roll``/``heading`` the ZYX
    Euler angles theta/phi/psi [rad] (heading wrapped to (-pi, pi]);
    ``speed`` the speed through water [m/s]; ``x``/``y`` the horizontal position
    [m]; ``heading_ref`` the guidance heading set-point [rad] or None;
    ``state`` a copy of the full model state (``auglab.model.layout``).
    """
    t: float
    depth: float
    pitch: float
    roll: float
    heading: float
    speed: float
    x: float
    y: float
    state: np.ndarray
    heading_ref: float | None = None


@dataclass(frozen=True)
class Command:
    """Actuator commands of one sample; ``None`` keeps the previous command.

    Targets: ``rp1``, ``rp2`` [m], ``mb`` [kg], ``rudder_deg`` [deg], ``roll_angle_deg``
    [deg] (the rotation gamma of a rotating roll mass).
    Rates: ``wp1``, ``wp2`` [m/s^2], ``mb_dot`` [kg/s].
    ``outputs``: controller internals to log (name -> float).
    """
    rp1: float | None = None
    rp2: float | None = None
    mb: float | None = None
    rudder_deg: float | None = None
    wp1: float | None = None
    wp2: float | None = None
    mb_dot: float | None = None
    roll_angle_deg: float | None = None
    outputs: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self):
        for name in _FIELDS:
            v = getattr(self, name)
            if v is not None and not math.isfinite(v):
                raise ConfigError(f"command.{name}", v, "must be a finite number")
        for target, rate in CHANNELS:
            if rate and getattr(self, target) is not None and getattr(self, rate) is not None:
                raise ConfigError(f"command.{target}", getattr(self, target),
                                  f"a channel takes a target or a rate ({rate}), not both")


_FIELDS = ("rp1", "rp2", "mb", "rudder_deg", "wp1", "wp2", "mb_dot", "roll_angle_deg")


def merge(base: Command, over: Command) -> Command:
    """``base`` with every channel that ``over`` sets replaced (target or rate)."""
    v = {name: getattr(base, name) for name in _FIELDS}
    for target, rate in CHANNELS:
        t_over = getattr(over, target)
        r_over = getattr(over, rate) if rate else None
        if t_over is not None or r_over is not None:
            v[target] = t_over
            if rate:
                v[rate] = r_over
    outputs = {**base.outputs, **over.outputs} if over.outputs else base.outputs
    return Command(**v, outputs=outputs)


@runtime_checkable
class Controller(Protocol):
    """The interface every controller implements (see the module docstring)."""
    period: float

    def reset(self, glider, trim) -> None: ...

    def update(self, t: float, measurement: Measurement) -> Command: ...


def wrap_angle(a: float) -> float:
    """An angle wrapped to (-pi, pi] [rad]."""
    return math.pi - (math.pi - a) % (2.0 * math.pi)


def measure(t: float, x: np.ndarray, heading_ref: float | None = None) -> Measurement:
    """The Measurement of state ``x`` at time ``t`` (noise-free sensors).

    Euler angles (ZYX) from the model's own frame functions (``auglab.model.frames``).
    """
    from auglab.model.frames import euler_from_rotation, rotation_from_quaternion
    q0, q1, q2, q3 = (float(c) for c in x[L.Q])
    phi, theta, psi = euler_from_rotation(rotation_from_quaternion(q0, q1, q2, q3))
    v1, v2, v3 = x[L.V]
    speed = math.sqrt(v1 * v1 + v2 * v2 + v3 * v3)
    return Measurement(t=float(t), depth=float(x[L.IZ]), pitch=theta, roll=phi, heading=psi,
                       speed=speed, x=float(x[L.IB]), y=float(x[L.IB + 1]),
                       state=np.array(x, dtype=float), heading_ref=heading_ref)


@dataclass
class Composite:
    """Several controllers run as one; later ones override earlier ones per channel.

    The period is the shortest of the parts; each part is still sampled on its
    own period grid (a part is updated when its own period has elapsed).
    """
    parts: tuple
    period: float = math.inf
    _last: list = field(default_factory=list, repr=False)
    _cmd: list = field(default_factory=list, repr=False)

    def __post_init__(self):
        self.period = min((p.period for p in self.parts), default=math.inf)

    @property
    def uses_heading_ref(self) -> bool:
        return any(getattr(p, "uses_heading_ref", False) for p in self.parts)

    def reset(self, glider, trim) -> None:
        for p in self.parts:
            p.reset(glider, trim)
        self._last = [None] * len(self.parts)
        self._cmd = [Command()] * len(self.parts)

    def update(self, t: float, measurement: Measurement) -> Command:
        out = Command()
        for i, p in enumerate(self.parts):
            last = self._last[i]
            if last is None or t - last >= p.period - 1e-9:
                self._cmd[i] = p.update(t, measurement)
                self._last[i] = t
            out = merge(out, self._cmd[i])
        return out
