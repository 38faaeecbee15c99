"""Discrete-time PID controllers on pitch and heading, and the open-loop trim controller.

The seed thesis (section "PID Control") uses a PD law on pitch with
K_p = 0.05, K_i = 0, K_d = 0.0005 and on heading with K_p = 0.05, K_i = 0,
K_d = 0.05 (psi_d = 40 deg in its example).

* ``pid_pitch`` outputs a moving-mass *position* command (the seed output the
  acceleration w_p1; here the acceleration profile is the actuator's job):
  ``rp1_cmd = rp1_trim - u``, ``u = K_p e + K_i int(e) + K_d de/dt``,
  ``e = theta_d - theta`` [rad], so the gains are in m/rad, m/(rad s) and
  m s/rad.  Moving the mass aft (rp1 down) pitches the nose up (theta up).
  The seed's numbers do not carry over: as an acceleration law (``output="wp1"``)
  K_p 0.05, K_d 0.0005 limit-cycles on this model within the actuator limits
  of slocum.yaml (pitch swings of 60-110 deg, measured for periods 0.05-1 s),
  and as a position law K_p = 0.05 m/rad is a loop gain of about one
  (d theta_trim / d r_p1 ~ 20 rad/m) on an under-damped pitch mode, which also
  oscillates.  The defaults are therefore a pitch-rate damper with a weak
  proportional term: K_p 0.005 m/rad, K_i 0, K_d 0.05 m s/rad, period 0.5 s
  (on the 5-100 m, 25 deg sawtooth: pitch overshoot 0.014 deg against 4.9 deg
  open loop, 0.5-deg settling 19 s against 24 s).
* ``pid_heading`` outputs the rudder angle ``delta = K_p e + K_i int(e) +
  K_d de/dt`` with ``e = wrap(psi_d - psi)`` [rad], gains in rad/rad
  (the seed's 0.05 rad of rudder per rad of heading error).  A positive rudder
  gives a positive yaw rate in this model (``steady_spiral``).

The derivative acts on the sampled measurement (``-(y_k - y_{k-1}) / dt``,
wrapped for heading), so set-point steps at inflections or waypoint switches
give no derivative kick.  Anti-windup: the integrator is frozen while the
output is saturated in the direction of the error (conditional integration).
Outputs are limited to ``output_limits`` (default: the glider's actuator
range); the limited value is what is commanded, the actuators record it as a
saturation event when it reaches their own limits, and the controller reports
``<name>_saturated`` (0/1) in its outputs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from auglab.controllers.base import Command, Measurement, wrap_angle


@dataclass
class PID:
    """A discrete PID with derivative on measurement and conditional integration.

    ``step(t, ref, y)`` returns the output; ``wrap`` wraps errors/differences
    to (-pi, pi] (angles).
    """
    kp: float
    ki: float = 0.0
    kd: float = 0.0
    lo: float = -math.inf
    hi: float = math.inf
    wrap: bool = False
    integral: float = 0.0
    _t_prev: float | None = field(default=None, repr=False)
    _y_prev: float = field(default=0.0, repr=False)
    saturated: bool = False
    raw: float = 0.0
    error: float = 0.0

    def reset(self, keep_measurement: bool = True) -> None:
        """Clear the integrator (and the previous sample unless ``keep_measurement``)."""
        self.integral = 0.0
        if not keep_measurement:
            self._t_prev = None

    def step(self, t: float, ref: float, y: float) -> float:
        e = ref - y
        if self.wrap:
            e = wrap_angle(e)
        if self._t_prev is not None and t > self._t_prev:
            dt = t - self._t_prev
            dy = y - self._y_prev
            if self.wrap:
                dy = wrap_angle(dy)
            deriv = -dy / dt
            integral = self.integral + e * dt
        else:
            dt, deriv, integral = 0.0, 0.0, self.integral
        raw = self.kp * e + self.ki * integral + self.kd * deriv
        out = min(max(raw, self.lo), self.hi)
        sat = out != raw
        # conditional integration: keep the new integral unless it winds further into the limit
        if not (sat and (raw - out) * e > 0):
            self.integral = integral
        self._t_prev, self._y_prev = t, y
        self.saturated, self.raw, self.error = sat, raw, e
        return out


@dataclass
class OpenLoop:
    """Trim commands only (the seed's default): r_p1 and m_b of the leg's steady glide."""
    period: float = math.inf
    trim: object = None

    def reset(self, glider, trim) -> None:
        self.trim = trim

    def update(self, t: float, m: Measurement) -> Command:
        return Command(rp1=self.trim.rp1, mb=self.trim.mb)


@dataclass
class PidPitch:
    """PID on pitch -> moving-mass position command rp1 [m] (ballast at trim).

    ``output_limits`` [m] bound rp1_cmd (default: the glider's rp1_range).
    """
    kp: float = 0.005
    ki: float = 0.0
    kd: float = 0.05
    period: float = 0.5
    output_limits: tuple | None = None
    output: str = "rp1"
    pid: PID = field(default=None, repr=False)
    trim: object = None

    def reset(self, glider, trim) -> None:
        if self.pid is None:
            self.pid = PID(self.kp, self.ki, self.kd)
        self.pid.reset()
        self.trim = trim
        if self.output == "rp1":
            lo, hi = self.output_limits or glider.actuators.rp1_range
            # rp1 = rp1_trim - u: the bounds on u follow from the bounds on rp1
            self.pid.lo, self.pid.hi = trim.rp1 - hi, trim.rp1 - lo
        else:
            a = glider.actuators.rp_accel_max
            lo, hi = self.output_limits or (-a, a)
            self.pid.lo, self.pid.hi = -hi, -lo

    def update(self, t: float, m: Measurement) -> Command:
        ref = math.radians(self.trim.pitch_deg)
        u = self.pid.step(t, ref, m.pitch)
        if self.output == "rp1":
            cmd = dict(rp1=self.trim.rp1 - u)
        else:
            cmd = dict(wp1=-u)
        return Command(**cmd, mb=self.trim.mb, outputs={
            "pitch_error": self.pid.error, "pitch_integral": self.pid.integral,
            "pitch_u": u, "pitch_saturated": float(self.pid.saturated)})


@dataclass
class PidHeading:
    """PID on heading -> rudder angle [deg].

    The set-point is the mission's guidance heading (``Measurement.heading_ref``)
    when there is one, else ``heading_deg``.  ``output_limit_deg`` bounds the
    rudder (default: the glider's rudder_max_deg).
    """
    kp: float = 0.05
    ki: float = 0.0
    kd: float = 0.05
    period: float = 1.0
    heading_deg: float = 40.0
    output_limit_deg: float | None = None
    uses_heading_ref: bool = True
    pid: PID = field(default=None, repr=False)

    def reset(self, glider, trim) -> None:
        lim = math.radians(self.output_limit_deg if self.output_limit_deg is not None
                           else glider.actuators.rudder_max_deg)
        if self.pid is None:
            self.pid = PID(self.kp, self.ki, self.kd, wrap=True)
        self.pid.lo, self.pid.hi = -lim, lim
        # the heading loop does not care about inflections: keep its integrator

    def update(self, t: float, m: Measurement) -> Command:
        ref = m.heading_ref if m.heading_ref is not None else math.radians(self.heading_deg)
        delta = self.pid.step(t, ref, m.heading)
        return Command(rudder_deg=math.degrees(delta), outputs={
            "heading_ref": ref, "heading_error": self.pid.error,
            "heading_integral": self.pid.integral, "heading_saturated": float(self.pid.saturated)})
