"""The yo-yo leg loop, once: dive to max_depth, climb to min_depth, a new trim at each turn.

Both the sawtooth and the waypoint mission fly their depth profile with :func:`fly_legs`.  A
leg ends when the depth crosses its limit (a ``LinearEvent``: exact, not sampled) or, on a
dive, at the altimeter's level above the seabed; there the coming leg's trim is commanded
(``trim_for(diving, z_from, z_to)``: the spec's trims in still water, the trim at the coming
leg's mid-depth in stratified water) and the controller is reset.  The loop ends after
``max_legs`` legs, at ``t_stop``, when the water stops the flight (the seabed, a current
grid's edge or time span, the surface: ``flight.stop``) or when the mission is done
(``flight.done``, e.g. the last waypoint reached).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from auglab.events import EventKind
from auglab.events import LinearEvent
from auglab.model import layout as L


def yoyo_events(spec):
    """The depth events of the dive (deeper through max_depth) and the climb (up through min)."""
    return (LinearEvent.depth(spec.max_depth, +1, f"max depth {spec.max_depth:g} m"),
            LinearEvent.depth(spec.min_depth, -1, f"min depth {spec.min_depth:g} m"))


@dataclass
class Legs:
    """How the leg loop ended: ``reason`` in words; ``timed_out`` (``t_stop`` reached with a
    leg unfinished); ``trims`` {leg: the trim it flew}; ``legs`` flown."""
    reason: str
    timed_out: bool = False
    legs: int = 0
    trims: dict = field(default_factory=dict)


def fly_legs(flight, spec, trim_for, *, t_stop: float, max_legs: int | None = None,
             trims: dict | None = None, after_climb=None) -> Legs:
    """Fly yo-yo legs (see the module docstring).

    ``trims``: filled with each leg's trim as the leg starts (a dict an accumulator reads);
    ``after_climb(flight)``: called at each upper inflection, before the next dive (a surfacing:
    the waypoint mission's GPS fix).
    """
    ev_dive, ev_climb = yoyo_events(spec)
    trims = {} if trims is None else trims
    flight.set_aux(leg=1)
    trims[1] = trim_for(True, spec.start_depth, spec.max_depth)
    flight.altimeter_armed = True
    flight.set_trim(trims[1])
    leg = 1
    while True:
        diving = leg % 2 == 1
        ev = flight.fly(t_stop, [ev_dive if diving else ev_climb])
        if flight.stop is not None:
            return Legs(flight.stop_detail, legs=leg, trims=trims)
        if flight.done is not None:
            return Legs(flight.done, legs=leg, trims=trims)
        alt = flight.take_altimeter()
        if ev is None and alt is None:
            return Legs(f"leg {leg} unfinished at t = {flight.t:.0f} s", timed_out=True,
                        legs=leg, trims=trims)
        z = float(flight.x[L.IZ])
        nxt = trim_for(not diving, z, spec.min_depth if diving else spec.max_depth)
        where = alt if alt is not None else (
            f"{'max' if diving else 'min'}_depth {spec.max_depth if diving else spec.min_depth:g} m")
        flight.event(EventKind.INFLECTION, f"leg {leg} ends at depth {z:.4f} m ({where}); new "
                     f"trim glide angle {nxt.glide_angle_deg:g} deg, pitch {nxt.pitch_deg:.3f} deg")
        if after_climb is not None and not diving:
            after_climb(flight)
        if max_legs is not None and leg >= max_legs:
            return Legs(f"{max_legs} legs completed", legs=leg, trims=trims)
        leg += 1
        trims[leg] = nxt
        flight.altimeter_armed = not diving
        flight.set_aux(leg=leg)
        flight.set_trim(nxt)


def leg_trims(glider, spec, surroundings, trims):
    """``trim_for(diving, z_from, z_to)`` for the legs: the spec's trims in still water, else
    the trim at the coming leg's mid-depth (``surroundings.leg_trim``)."""
    if surroundings is None or surroundings.table is None:
        return lambda diving, z_from, z_to: trims[0] if diving else trims[1]
    from auglab.missions.surroundings import leg_trim
    return lambda diving, z_from, z_to: leg_trim(surroundings, glider, spec, diving, z_from, z_to)
