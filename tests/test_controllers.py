"""Controllers: discrete PID laws, config building, and the heading loop flown on a glider."""
import math

import numpy as np
import pytest

from auglab.controllers import Command, Composite, make_controller, measure, merge, wrap_angle
from auglab.controllers.pid import PID, PidHeading, PidPitch
from auglab.errors import ConfigError
from auglab.glider import load_glider



def conf(group, name):
    from auglab.runner.compose import compose_config
    return compose_config([f"{group}={name}"])[group]


# --------------------------------------------------------------------------- PID law
def test_pid_terms_from_sampled_measurements():
    pid = PID(kp=2.0, ki=0.5, kd=3.0)
    assert pid.step(0.0, 1.0, 0.0) == pytest.approx(2.0)      # first sample: no D, no I
    # y rises by 0.1 in 0.5 s: D = -kd * 0.2; I = ki * (0.9 * 0.5)
    out = pid.step(0.5, 1.0, 0.1)
    assert out == pytest.approx(2.0 * 0.9 + 0.5 * 0.45 - 3.0 * 0.2)


def test_setpoint_step_gives_no_derivative_kick():
    pid = PID(kp=0.0, kd=10.0)
    pid.step(0.0, 0.0, 0.3)
    assert pid.step(1.0, 5.0, 0.3) == 0.0      # the reference jumped, the measurement did not


def test_anti_windup_releases_at_once_when_the_error_reverses():
    clamped = PID(kp=0.0, ki=1.0, lo=-1, hi=1)
    for k in range(100):                        # 100 s of saturating error: a free integrator
        clamped.step(float(k), 1.0, 0.0)        # would hold 99 and stay saturated ~99 s more
    assert clamped.saturated and clamped.integral == pytest.approx(1.0)
    assert clamped.step(100.0, -1.0, 0.0) < 1.0  # leaves the limit on the first reversed sample


def test_heading_error_is_wrapped():
    pid = PID(kp=1.0, wrap=True)
    assert pid.step(0.0, math.radians(179.0), math.radians(-179.0)) == pytest.approx(
        math.radians(-2.0))
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)


def test_pitch_pid_moves_the_mass_aft_to_pitch_up():
    g = load_glider("slocum")
    from auglab.equilibria import glide_state, steady_glide
    trim = steady_glide(g, 25.0, 0.3)
    c = PidPitch(kp=0.005, kd=0.0)
    c.reset(g, trim)
    x = glide_state(g, steady_glide(g, -25.0, 0.3))   # still nose down: theta < theta_d
    cmd = c.update(0.0, measure(0.0, x))
    assert cmd.rp1 < trim.rp1 and cmd.mb == trim.mb
    assert cmd.outputs["pitch_error"] == pytest.approx(math.radians(2 * trim.pitch_deg))


def test_rudder_pid_output_limited_to_the_actuator():
    g = load_glider("slocum")
    from auglab.equilibria import glide_state, steady_glide
    trim = steady_glide(g, -25.0, 0.3)
    c = PidHeading(kp=5.0, kd=0.0, heading_deg=90.0)
    c.reset(g, trim)
    cmd = c.update(0.0, measure(0.0, glide_state(g, trim)))
    assert cmd.rudder_deg == pytest.approx(g.actuators.rudder_max_deg)
    assert cmd.outputs["heading_saturated"] == 1.0


def test_commands_merge_per_channel_and_reject_target_plus_rate():
    base = Command(rp1=0.01, mb=1.0, rudder_deg=5.0)
    m = merge(base, Command(wp1=0.002))
    assert m.rp1 is None and m.wp1 == 0.002 and m.mb == 1.0 and m.rudder_deg == 5.0
    with pytest.raises(ConfigError, match="command.rp1"):
        Command(rp1=0.0, wp1=0.0)
    with pytest.raises(ConfigError, match="command.mb"):
        Command(mb=math.nan)


def test_composite_samples_each_part_on_its_own_period():
    calls = []

    class Probe:
        def __init__(self, name, period):
            self.name, self.period = name, period

        def reset(self, glider, trim):
            pass

        def update(self, t, m):
            calls.append((self.name, t))
            return Command()

    c = Composite((Probe("fast", 0.5), Probe("slow", 2.0)))
    assert c.period == 0.5
    c.reset(None, None)
    for k in range(9):
        c.update(0.5 * k, None)
    assert [t for n, t in calls if n == "slow"] == [0.0, 2.0, 4.0]
    assert len([t for n, t in calls if n == "fast"]) == 9


# --------------------------------------------------------------------------- configs
@pytest.mark.parametrize("name", ["open_loop", "pid_pitch", "pid_heading", "pid_pitch_heading"])
def test_shipped_controller_configs_build(name):
    cfg = conf("controller", name)
    assert cfg["kind"] == name
    ctl = make_controller(cfg)
    assert ctl.period > 0


def test_seed_heading_gains_in_config():
    # seed thesis, "Heading Control with Rudder": K_p = 0.05, K_i = 0, K_d = 0.05, psi_d = 40 deg
    c = conf("controller", "pid_heading")
    assert (c["kp"], c["ki"], c["kd"], c["heading_deg"]) == (0.05, 0.0, 0.05, 40.0)


@pytest.mark.parametrize("cfg,field", [
    ({"kind": "pid_pid"}, "controller.kind"),
    ({"kind": "pid_pitch", "kp": "fast"}, "controller.kp"),
    ({"kind": "pid_pitch", "period": 0.0}, "controller.period"),
    ({"kind": "pid_pitch", "output": "torque"}, "controller.output"),
    ({"kind": "pid_heading", "gain": 1.0}, "controller.gain"),
    ({"kind": "pid_pitch_heading", "heading": {"kp": None}}, "controller.heading.kp"),
    ({"kind": "pid_pitch", "output_limits": [0.1, -0.1]}, "controller.output_limits"),
])
def test_bad_controller_configs_name_the_field(cfg, field):
    with pytest.raises(ConfigError) as err:
        make_controller(cfg)
    assert err.value.field == field


# --------------------------------------------------------------------------- flown
@pytest.fixture(scope="module")
def heading_run():
    from auglab.missions import run_mission
    return run_mission("slocum", conf("mission", "sawtooth"), conf("controller", "pid_heading"))


def test_heading_pid_reaches_psi_d_and_centres_the_rudder(heading_run):
    # seed thesis: psi from 0 to psi_d = 40 deg with the rudder "initially at a high value ...
    # then stabilises at zero"; issue 3: 40 +- 1 deg, rudder back within 1 deg of zero
    ts = heading_run.timeseries
    psi_d = 40.0
    end = ts[ts.t > ts.t.iloc[-1] - 100]
    assert np.all(np.abs(np.degrees(end.psi) - psi_d) < 1.0), np.degrees(end.psi).describe()
    assert np.all(np.abs(np.degrees(end.delta)) < 1.0)
    assert np.degrees(ts.delta).max() > 1.0              # it did steer
    # the track's bearing over the last leg matches psi_d
    last = ts[ts.leg == ts.leg.max()]
    last = last[last.t > last.t.iloc[0] + 100]
    bearing = math.degrees(math.atan2(last.y.iloc[-1] - last.y.iloc[0],
                                      last.x.iloc[-1] - last.x.iloc[0]))
    assert abs(bearing - psi_d) < 1.0, bearing


def test_heading_run_respects_the_rudder_actuator(heading_run):
    g = load_glider("slocum")
    ts = heading_run.timeseries
    rate = np.abs(np.diff(np.degrees(ts.delta))) / np.diff(ts.t)
    assert rate.max() <= g.actuators.rudder_rate_deg_s + 1e-9
    assert np.degrees(np.abs(ts.delta)).max() <= g.actuators.rudder_max_deg + 1e-9
    # one controller sample per period (1 s) plus one at each reset, not one per solver step
    n = heading_run.summary["controller_samples"]
    assert ts.t.iloc[-1] <= n <= ts.t.iloc[-1] + 1 + heading_run.summary["legs"]
