"""The flying functions behind ``run_mission``: set up, fly, measure (one per kind)."""
from __future__ import annotations

from auglab.errors import ConfigError
from auglab.missions import sawtooth, spiral, waypoint
from auglab.missions.engine import Flight


def _heading_figures(ts) -> dict:
    """Heading error statistics when a heading set-point was in force (ref_psi finite)."""
    import numpy as np
    from auglab.missions.metrics import wrap
    if "ref_psi" not in ts or not np.isfinite(ts["ref_psi"]).any():
        return {}
    err = np.degrees(wrap(ts["ref_psi"].to_numpy() - ts["psi"].to_numpy()))
    err = err[np.isfinite(err)]
    return {"heading_error_rms_deg": float(np.sqrt(np.mean(err ** 2))),
            "heading_error_final_deg": float(err[-1]),
            "heading_error_max_abs_deg": float(np.max(np.abs(err)))}


def _result(kind, spec, flight, reason, summary, tables=None):
    from auglab.missions import MissionResult
    ts = flight.timeseries()
    summary = {"mission": kind, "end_reason": reason, **_heading_figures(ts), **summary,
               "controller_samples": flight.n_samples, "input_segments": flight.n_segments,
               "solver_steps": flight.plant.n_steps,
               "saturations": int(sum(1 for e in flight.events if e[1] == "saturation"))}
    return MissionResult(kind=kind, spec=spec, timeseries=ts,
                         events=flight.events_table(), summary=summary, tables=tables or {})


def _start(glider, spec, ctl, sink, trim, heading_deg, position):
    from auglab.equilibria import glide_state
    x0 = glide_state(glider, trim, position=position, heading_deg=heading_deg)
    return Flight(glider, x0, ctl, dt_out=spec.dt_out, rtol=spec.rtol, atol=spec.atol, sink=sink)


def run_sawtooth(glider, spec, ctl, sink):
    trims = spec.check(glider)
    flight = _start(glider, spec, ctl, sink, trims[0], spec.heading_deg or 0.0,
                    (0.0, 0.0, spec.start_depth))
    reason = sawtooth.fly(flight, spec, trims)
    flight.finish(reason)
    ts, ev = flight.timeseries(), flight.events_table()
    legs = sawtooth.leg_table(ts, ev, spec, trims)
    return _result("sawtooth", spec, flight, reason, sawtooth.summary(ts, ev, spec, trims, legs),
                   {"legs": legs})


def run_spiral(glider, spec, ctl, sink):
    from auglab.missions.specs import kind_of
    trims = spec.check(glider)
    flight = _start(glider, spec, ctl, sink, trims[0], spec.heading_deg or 0.0,
                    (0.0, 0.0, spec.start_depth))
    reason = spiral.fly(flight, spec, trims)
    flight.finish(reason)
    ts = flight.timeseries()
    return _result(kind_of(spec), spec, flight, reason, spiral.summary(glider, ts, spec))


def run_waypoint(glider, spec, ctl, sink):
    if not getattr(ctl, "uses_heading_ref", False):
        raise ConfigError("controller.kind", type(ctl).__name__,
                          "a waypoint mission needs a heading controller that follows the "
                          "guidance heading (pid_heading or pid_pitch_heading)")
    trims = spec.check(glider)
    flight = _start(glider, spec, ctl, sink, trims[0], waypoint.initial_heading_deg(spec),
                    (spec.start[0], spec.start[1], spec.start_depth))
    reason, guid = waypoint.fly(flight, spec, trims)
    flight.finish(reason)
    ts = flight.timeseries()
    arr, summ = waypoint.tables_and_summary(ts, spec, guid)
    return _result("waypoint", spec, flight, reason, summ, {"waypoints": arr})
