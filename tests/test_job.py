"""``auglab.runner.job`` around a task that takes no time (a task registered in ``TASKS`` for
the test): the summary row, every status, resume and re-runs, the helpers (issue 20: the
runner's status/resume core, mutation-tested).  The real tasks are run in test_divergence.py,
test_integrity.py and test_derived_figures.py."""
from __future__ import annotations

import json
import math

import numpy as np

import pandas as pd
import pytest
import yaml

from auglab.errors import SimulationError
from auglab.runner import job as J
from auglab.runner import jobdir

CFG = {"task": "fake", "glider": "slocum", "mission": {"kind": "spiral", "duration": 60.0},
       "controller": {"kind": "open_loop", "gains": [1, 2]}, "rudder": 15.0, "resume": False,
       "plot": "none", "viz": {"rerun": False}}


@pytest.fixture
def task(monkeypatch):
    """A task that writes one data file and returns what ``box`` says."""
    box = {"raise": None, "status": "ok", "metrics": {"radius_m": 12.5, "rudder": 99.0},
           "warnings": [], "calls": 0, "sim": 60.0}

    def fake(cfg, glider, ctx):
        box["calls"] += 1
        box["glider"] = glider.name
        ctx.check()
        data = ctx.out / "data.parquet"
        box["found"] = data.read_bytes() if data.exists() else None   # left by the last run?
        data.write_bytes(b"rows" * box["calls"])
        if box["raise"] is not None:
            raise box["raise"]
        return J.TaskResult(metrics=dict(box["metrics"]), files=["data.parquet"],
                            status=box["status"], warnings=list(box["warnings"]),
                            sim_time_s=box["sim"])
    monkeypatch.setitem(J.TASKS, "fake", fake)
    return box


def test_an_ok_job_writes_its_row_and_a_verifiable_directory(tmp_path, task):
    d = tmp_path / "job"
    row = J.run_job(CFG, d, overrides=["rudder=15", "glider=slocum", "hydra.run.dir=x"])
    assert row["status"] == "ok" and row["message"] == "" and json.loads(row["warnings"]) == []
    assert row["job"] == "job" and row["task"] == "fake" and row["glider"] == "slocum"
    assert row["rudder"] == 15.0                               # swept (YAML-typed), not 99
    assert row["metric.rudder"] == 99.0 and row["radius_m"] == 12.5   # a metric named like a key
    # the mission's and controller's keys are columns of a mission's row only (this task
    # reads neither: its row does not pretend it flew them)
    assert not any(k.startswith(("mission.", "controller.")) for k in row) and "resume" not in row
    assert row["sim_time_s"] == 60.0 and 0.0 <= row["wall_time_s"] < 60.0
    assert "hydra.run.dir" not in row and "rerun_reason" not in row and "resumed" not in row
    s = pd.read_parquet(d / "summary.parquet").iloc[0]
    assert s["status"] == "ok" and s["radius_m"] == 12.5
    assert yaml.safe_load((d / "config.yaml").read_text())["mission"] == CFG["mission"]
    assert "auglab_version" in json.loads((d / "provenance.json").read_text())
    doc = jobdir.read_manifest(d)
    assert sorted(doc["files"]) == ["config.yaml", "data.parquet", "provenance.json", "summary.parquet"]
    assert doc["status"] == "ok" and doc["config_hash"] == jobdir.config_hash(CFG)
    assert jobdir.verify(d, jobdir.config_hash(CFG)) and J.job_is_complete(d, CFG)
    assert J.job_is_complete(d) and not J.job_is_complete(d, {**CFG, "rudder": 20.0})


def test_resume_reuses_a_complete_job_and_reruns_anything_else(tmp_path, task):
    d = tmp_path / "job"
    J.run_job(CFG, d)
    row = J.run_job({**CFG, "resume": True}, d)
    assert row["resumed"] is True and task["calls"] == 1 and row["radius_m"] == 12.5
    row = J.run_job(CFG, d)                                    # no resume: computed again
    assert task["calls"] == 2 and not row.get("resumed") and "rerun_reason" not in row
    assert (d / "data.parquet").read_bytes() == b"rowsrows"
    row = J.run_job({**CFG, "resume": True, "rudder": 20.0}, d)
    assert task["calls"] == 3 and row["rerun_reason"] == "the config changed since the job ran"
    (d / "data.parquet").write_bytes(b"x")
    row = J.run_job({**CFG, "resume": True, "rudder": 20.0}, d)
    assert task["calls"] == 4 and "data.parquet has 1 bytes" in row["rerun_reason"]


@pytest.mark.parametrize("exc, status, needle", [
    (SimulationError("simulation diverged (non-finite state) at t = 3 s"), "diverged",
     "simulation diverged (non-finite state) at t = 3 s"),
    (ValueError("bad"), "failed", "ValueError: bad"),
    (ZeroDivisionError("division by zero"), "failed", "ZeroDivisionError: division by zero"),
])
def test_a_job_that_raises_is_recorded_and_runs_again_on_resume(tmp_path, task, exc, status, needle):
    d = tmp_path / "job"
    task["raise"] = exc
    row = J.run_job(CFG, d)
    assert row["status"] == status and row["message"] == needle
    assert ("traceback" in row) == (status == "failed")
    assert jobdir.read_manifest(d)["status"] == status and not J.job_is_complete(d)
    assert sorted(jobdir.read_manifest(d)["files"]) == ["config.yaml", "provenance.json",
                                                        "summary.parquet"]
    task["raise"] = None
    row = J.run_job({**CFG, "resume": True}, d)
    assert row["status"] == "ok" and row["rerun_reason"] == f"the job ended with status {status!r}"


def test_a_stopped_run_and_its_warnings(tmp_path, task):
    task.update(status="stopped: seabed", warnings=["hit the seabed at t = 50 s"])
    row = J.run_job(CFG, tmp_path / "job")
    assert row["status"] == "stopped: seabed" and json.loads(row["warnings"]) == task["warnings"]
    assert not J.job_is_complete(tmp_path / "job")             # only ok is complete


def test_bad_top_level_keys_fail_the_job(tmp_path, task):
    row = J.run_job({**CFG, "resume": "yes"}, tmp_path / "a")
    assert row["status"] == "failed" and "resume = 'yes'" in row["message"]
    row = J.run_job({**CFG, "task": "fak"}, tmp_path / "b")
    assert row["status"] == "failed" and "task = 'fak'" in row["message"] and "fake" in row["message"]
    assert task["calls"] == 0
    J.check_job_config({"resume": True, "task": "mission"})
    J.check_job_config({})


def test_an_interrupted_job_is_recorded_then_raised(tmp_path, task):
    d = tmp_path / "job"
    with pytest.raises(J.Interrupted) as e:
        J.run_job(CFG, d, should_stop=lambda: True)
    assert e.value.row["status"] == "interrupted" and e.value.row["job_dir"] == "job"
    assert e.value.row["message"] == "interrupted (stop requested)"
    assert pd.read_parquet(d / "summary.parquet").iloc[0]["status"] == "interrupted"
    task["raise"] = KeyboardInterrupt()
    with pytest.raises(KeyboardInterrupt) as k:
        J.run_job(CFG, d)
    assert k.value.row["message"] == "interrupted (Ctrl-C)"
    task["raise"] = None
    row = J.run_job({**CFG, "resume": True}, d)            # an interrupted job runs again
    assert row["status"] == "ok" and row["rerun_reason"] == "the job ended with status 'interrupted'"


def test_an_unusable_directory_is_a_failed_row(tmp_path, task):
    f = tmp_path / "file"
    f.write_text("not a directory")
    row = J.run_job(CFG, f / "job", job_name="named")
    assert row["status"] == "failed" and row["job"] == "named"
    assert "cannot use the job directory" in row["message"] and math.isnan(row["wall_time_s"])
    assert task["calls"] == 0


def test_a_result_written_after_the_sweep_began_is_taken(tmp_path, task):
    import time
    d = tmp_path / "job"
    J.run_job(CFG, d)
    t_after = time.time() - 3600                      # the sweep began an hour ago
    row = J.run_job(CFG, d, fresh_after=t_after)
    assert row["resumed"] is True and task["calls"] == 1
    row = J.run_job(CFG, d, fresh_after=time.time() + 3600)   # written before: run again
    assert task["calls"] == 2 and not row.get("resumed")
    assert J._written_after(d, None) is False and J._written_after(tmp_path / "x", 0.0) is False


def test_write_failed_job_and_record_viz_error(tmp_path, task):
    row = J.write_failed_job(tmp_path / "dead", overrides=["rudder=25"], message="worker died")
    assert row["status"] == "failed" and row["rudder"] == 25.0 and row["job"] == "dead"
    assert pd.read_parquet(tmp_path / "dead" / "summary.parquet").iloc[0]["message"] == "worker died"
    d = tmp_path / "job"
    ok = J.run_job(CFG, d)
    row = J.record_viz_error(d, ok, "plot failed")
    assert row["viz_error"] == "plot failed"
    assert pd.read_parquet(d / "summary.parquet").iloc[0]["viz_error"] == "plot failed"
    assert J.job_is_complete(d, CFG)                  # still verifiable: the manifest re-written


def test_flatten_and_parse_overrides():
    assert J.flatten({"a": {"b": 1, "c": {"d": [1, 2]}}, "e": (3,)}) == \
        {"a.b": 1, "a.c.d": "[1, 2]", "e": "[3]"}
    assert J.flatten({"x": 1}, "p.") == {"p.x": 1}
    got = J.parse_overrides(["rudder=15", "glider=slocum", "+extra=[1, 2]", "~gone=1",
                             "hydra.run.dir=/x", "+hydra.job=1", "flag", "note=a: b: c",
                             "m={k: 1}"])
    assert got == {"rudder": 15, "glider": "slocum", "extra": "[1, 2]", "gone": 1,
                   "note": "a: b: c", "m": '{"k": 1}'}
    assert J.parse_overrides(None) == {}


def test_progress_and_durations(capsys):
    ctx = J.JobContext(out=None, name="j", progress_every_s=0.0)
    ctx.progress(0.25, "simulated t = 10 s")
    err = capsys.readouterr().err
    assert err.startswith("[auglab] j: simulated t = 10 s (25 %, ETA ") and err.endswith(")\n")
    ctx.progress(None, "x")
    assert capsys.readouterr().err == "[auglab] j: x\n"
    ctx.progress(1.0, "done")
    assert capsys.readouterr().err == "[auglab] j: done\n"
    quiet = J.JobContext(out=None, name="j", progress_every_s=1e9)
    quiet.progress(0.5, "x")
    assert capsys.readouterr().err == ""
    from auglab.runner.task import format_duration
    assert [format_duration(s) for s in (0.4, 89.0, 90.0, 5399.0, 5400.0, 7200.0, math.inf)] == \
        ["0 s", "89 s", "2 min", "90 min", "1.5 h", "2.0 h", "?"]
    J.JobContext(out=None, name="j").check()
    with pytest.raises(J.Interrupted):
        J.JobContext(out=None, name="j", should_stop=lambda: True).check()


def test_progress_says_the_share_done_and_the_time_left(capsys):
    import time
    ctx = J.JobContext(out=None, name="j", progress_every_s=10.0)
    now = time.perf_counter()
    ctx._t0, ctx._last = now - 40.0, now - 5.0           # started 40 s ago, said something 5 s ago
    ctx.progress(0.5, "x")
    assert capsys.readouterr().err == ""                  # less than 10 s since the last line
    ctx._last = now - 11.0
    ctx.progress(0.5, "half")
    assert capsys.readouterr().err == "[auglab] j: half (50 %, ETA 40 s)\n"
    ctx._last = now - 11.0
    ctx.progress(0.0, "start")                            # nothing done yet: no ETA
    assert capsys.readouterr().err == "[auglab] j: start\n"


def _fake_analysis(tmp_out, metrics):
    def run(*args):
        out = args[-1] if not isinstance(args[-1], dict) else args[1]
        from pathlib import Path
        out = Path(out)
        (out / "tables").mkdir(exist_ok=True)
        (out / "tables" / "modes.parquet").write_bytes(b"t")
        (out / "plots").mkdir(exist_ok=True)
        (out / "plots" / "atlas.png").write_bytes(b"png")      # a picture: not a data file
        (out / ".hidden").write_bytes(b"h")
        return dict(metrics)
    return run


@pytest.mark.parametrize("task_name", ["stability", "calibrate"])
def test_the_analysis_tasks_report_their_new_data_files_and_scalar_metrics(tmp_path, monkeypatch,
                                                                           task_name):
    import auglab.analysis
    import auglab.calibration_task
    metrics = {"least_damped_re": -0.01, "modes": [1, 2], "fit": {"K_D0": 2.0}, "sim_time_s": 3.0}
    seen = {}

    def stability(glider, cfg, out):
        seen["cfg"] = cfg
        return _fake_analysis(out, metrics)(glider, cfg, out)

    def calibrate(cfg, out, glider=None):
        seen["cfg"] = cfg
        return _fake_analysis(out, metrics)(cfg, out)
    monkeypatch.setattr(auglab.analysis, "run_stability_task", stability)
    monkeypatch.setattr(auglab.calibration_task, "run_calibration_task", calibrate)
    d = tmp_path / "job"
    cfg = {**CFG, "task": task_name, "stability": {"nominal": {"speed": 0.3}},
           "calibration": {"method": "steady"}, "data": ["a.dbd", "b.ebd"]}
    row = J.run_job(cfg, d)
    assert row["status"] == "ok", row["message"]
    assert row["modes"] == "[1, 2]" and row["fit"] == '{"K_D0": 2.0}' and row["least_damped_re"] == -0.01
    files = sorted(jobdir.read_manifest(d)["files"])
    assert files == ["config.yaml", "provenance.json", "summary.parquet", "tables/modes.parquet"]
    if task_name == "stability":
        assert seen["cfg"] == {"nominal": {"speed": 0.3}} and row["sim_time_s"] == 3.0
    else:
        assert seen["cfg"] == {"method": "steady", "data": ["a.dbd", "b.ebd"]}
    # no section at all: the task gets an empty one
    J.run_job({k: v for k, v in cfg.items() if k not in ("stability", "calibration", "data")},
              tmp_path / "bare")
    assert seen["cfg"] == {}


def test_a_replay_mission_goes_to_the_replay_task_with_its_mask(tmp_path, monkeypatch):
    import auglab.calibration_task
    seen = {}

    def replay(cfg, out, glider=None):
        seen["cfg"], seen["glider"] = cfg, glider.name
        (out / "flights").mkdir(exist_ok=True)
        (out / "flights" / "dive1.parquet").write_bytes(b"f")
        return {"rms_depth_m": 0.4}
    monkeypatch.setattr(auglab.calibration_task, "run_replay_task", replay)
    cfg = {**CFG, "task": "mission", "mission": {"kind": "replay", "mask": "dives"},
           "data": ["x.nc"], "calibration": {"method": "steady"}}
    row = J.run_job(cfg, tmp_path / "job")
    assert row["status"] == "ok" and row["rms_depth_m"] == 0.4 and seen["glider"] == "slocum"
    assert seen["cfg"] == {"method": "steady", "data": ["x.nc"], "mask": "dives"}
    assert "flights/dive1.parquet" in jobdir.read_manifest(tmp_path / "job")["files"]
    J.run_job({**cfg, "mission": {"kind": "replay"}}, tmp_path / "nomask")
    assert "mask" not in seen["cfg"]


def test_files_lists_data_only():
    from pathlib import Path
    import tempfile
    with tempfile.TemporaryDirectory() as t:
        out = Path(t)
        for name in ("a.parquet", "tables/b.parquet", ".lock", ".x.parquet.tmp-1", "plots/p.png",
                     "trajectory.rrd", "run.log", ".cache/c.parquet"):
            (out / name).parent.mkdir(parents=True, exist_ok=True)
            (out / name).write_bytes(b"1")
        assert J._files(out) == {"a.parquet", "tables/b.parquet"}
    assert J._scalars({"a": 1, "b": [1, 2], "c": {"d": 1}, "e": (1,)}) == \
        {"a": 1, "b": "[1, 2]", "c": '{"d": 1}', "e": "[1]"}


def test_the_row_carries_the_config_as_written(tmp_path, task):
    d = tmp_path / "deep" / "new" / "job"                  # parents are made
    cfg = {k: v for k, v in CFG.items() if k != "resume"}   # no resume key: not resumed
    row = J.run_job(cfg, d)
    assert row["plot"] == "none" and "viz" not in row and "mission" not in row
    assert "controller.kind" not in row                     # a mission's column only
    written = yaml.safe_load((d / "config.yaml").read_text())
    assert list(written) == list(cfg) and written["controller"]["gains"] == [1, 2]
    again = J.run_job(cfg, d)
    assert task["calls"] == 2 and not again.get("resumed")


def test_a_summary_that_cannot_be_written_fails_the_job_and_says_why(tmp_path, task, monkeypatch):
    def full(*a, **k):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(jobdir, "write_manifest", full)
    row = J.run_job(CFG, tmp_path / "a")
    assert row["status"] == "failed" and row["message"] == "[Errno 28] No space left on device"
    task["status"] = "stopped: seabed"
    row = J.run_job(CFG, tmp_path / "b")
    assert row["status"] == "failed"
    task.update(status="ok", raise_=None)
    task["raise"] = SimulationError("diverged at t = 1 s")
    row = J.run_job(CFG, tmp_path / "c")
    assert row["status"] == "diverged"                       # a result already not ok stays
    assert row["message"] == "diverged at t = 1 s; [Errno 28] No space left on device"


def test_a_manifest_with_an_unreadable_time_is_not_fresh(tmp_path, task):
    d = tmp_path / "job"
    J.run_job(CFG, d)
    doc = jobdir.read_manifest(d)
    doc["written_utc"] = "yesterday"
    (d / jobdir.MANIFEST).write_text(json.dumps(doc))
    assert J._written_after(d, 0.0) is False
    del doc["written_utc"]
    (d / jobdir.MANIFEST).write_text(json.dumps(doc))
    assert J._written_after(d, 0.0) is False


def test_write_failed_job_into_new_and_existing_directories(tmp_path):
    J.write_failed_job(tmp_path / "a" / "b", message="lost")
    J.write_failed_job(tmp_path / "a" / "b", message="lost again")
    s = pd.read_parquet(tmp_path / "a" / "b" / "summary.parquet").iloc[0]
    assert s["message"] == "lost again" and s["job"] == "b"
    f = tmp_path / "file"
    f.write_text("x")
    row = J.write_failed_job(f / "job", message="lost")
    assert row["message"].startswith("lost; ") and row["status"] == "failed"


def test_the_mission_task_uses_the_configured_controller(tmp_path):
    """A pitch PID flies the sawtooth with feedback; without a controller section the
    mission flies open loop."""
    from auglab.runner.compose import compose_config
    base = compose_config(["mission=sawtooth", "cycles=2", "plot=none", "viz.rerun=false"])
    pid = compose_config(["mission=sawtooth", "cycles=2", "controller=pid_pitch", "plot=none",
                          "viz.rerun=false"])
    assert pid["controller"]["kind"] == "pid_pitch"
    for cfg, name in ((pid, "pid"), ({k: v for k, v in base.items() if k != "controller"}, "none")):
        row = J.run_job(cfg, tmp_path / name)
        assert row["status"] == "ok", row["message"]
    ts_pid = pd.read_parquet(tmp_path / "pid" / "timeseries.parquet")
    ts_ol = pd.read_parquet(tmp_path / "none" / "timeseries.parquet")
    # the feedback moves the mass differently from the open-loop trims
    n = min(len(ts_pid), len(ts_ol))
    assert np.abs(ts_pid["rp1"].to_numpy()[:n] - ts_ol["rp1"].to_numpy()[:n]).max() > 1e-4


# --------------------------------------------------------------------------- in-process checks
# (the CLI tests of check_config and of the idle-key warnings run in a subprocess, where the
# mutation run's coverage cannot see them: these call the functions themselves)

def test_check_config_builds_what_the_task_reads_and_nothing_else():
    """check_config builds the flown mission and its controller for task=mission, the
    calibration settings for task=calibrate and mission=replay (flight data, no model run),
    and checks the glider's physics only when asked."""
    from auglab.errors import ConfigError
    from auglab.runner.compose import compose_config
    saw = compose_config(["mission=sawtooth"])
    J.check_config(saw)
    bad_mission = {**saw["mission"], "max_dept": 50.0}          # a typo of max_depth
    with pytest.raises(ConfigError, match="mission.max_dept"):
        J.check_config({**saw, "mission": bad_mission})
    with pytest.raises(ConfigError, match="controller.kind"):
        J.check_config({**saw, "controller": {"kind": "pid_nonsense"}})
    bad_calibration = {"fitt": ["K_D"]}                         # a typo of fit
    J.check_config({**saw, "calibration": bad_calibration})     # a flown mission does not read it
    # task=calibrate: the calibration settings, not the mission
    cal = {**saw, "task": "calibrate", "data": ["sample:amadeus"]}
    J.check_config(cal)
    J.check_config({**cal, "mission": bad_mission})
    with pytest.raises(ConfigError, match="calibration.fitt"):
        J.check_config({**cal, "calibration": bad_calibration})
    # mission=replay: flight data replayed, read with the calibration settings
    replay = compose_config(["mission=replay", "data=[sample:amadeus]"])
    J.check_config(replay)
    with pytest.raises(ConfigError, match="calibration.fitt"):
        J.check_config({**replay, "calibration": bad_calibration})
    # a waypoint mission without a controller section flies its heading controller
    wp = compose_config(["mission=waypoint"])
    J.check_config({k: v for k, v in wp.items() if k != "controller"})
    with pytest.raises(ConfigError, match="controller.kind"):
        J.check_config({**wp, "controller": {"kind": "open_loop"}})
    # physics (the sweeper's default leaves it to the jobs): slocum cannot glide steady at
    # 3 deg (test_ensemble.py: such a member fails in its job)
    shallow = {**saw, "mission": {**saw["mission"], "glide_angle_deg": 3.0}}
    J.check_config(shallow)
    with pytest.raises(ConfigError, match="glide_angle_deg"):
        J.check_config(shallow, physics=True)


ROLLTURN = {"task": "mission", "glider": "slocum", "mission": {"kind": "rollturn", "rp2": 0.02},
            "rudder": 15.0, "rp2": 0.02, "speed": 0.3, "dt_out": 1.0}


def test_idle_keys_name_a_swept_key_the_mission_does_not_read():
    """conf/mission/spiral.yaml alone interpolates ${rudder}: a roll-turn swept over rudder
    runs the same job for every value; keys the mission reads, or that are not top-level
    keys of the config, are not named."""
    said = J._idle_keys(ROLLTURN, {"rudder": 15.0})
    assert len(said) == 1 and said[0].startswith(
        "rudder is swept but the rollturn mission does not read it") and "mission/spiral" in said[0]
    assert J._idle_keys(ROLLTURN, {"rp2": 0.02, "speed": 0.3}) == []      # rollturn reads both
    assert J._idle_keys(ROLLTURN, {"dt_out": 1.0}) == []                  # read by no option
    spiral = {**ROLLTURN, "mission": {"kind": "spiral"}}
    assert J._idle_keys(spiral, {"rudder": 15.0}) == []
    # not a top-level key of this config: a dotted override, a key deleted (~rudder=15)
    assert J._idle_keys(ROLLTURN, {"mission.rudder_deg": 15.0}) == []
    assert J._idle_keys({k: v for k, v in ROLLTURN.items() if k != "rudder"}, {"rudder": 15.0}) == []
    # no mission flown: nothing to say
    assert J._idle_keys({**ROLLTURN, "task": "stability"}, {"rudder": 15.0}) == []
    assert J._idle_keys({**ROLLTURN, "mission": None}, {"rudder": 15.0}) == []


def test_a_job_adds_the_idle_key_warning_to_its_task_warnings(tmp_path, task, monkeypatch):
    monkeypatch.setitem(J.TASKS, "mission", J.TASKS["fake"])
    task["warnings"] = ["the spiral ended before its steady part"]
    row = J.run_job(ROLLTURN, tmp_path / "job", overrides=["rudder=15"])
    said = json.loads(row["warnings"])
    assert len(said) == 2 and said[0] == task["warnings"][0]
    assert said[1].startswith("rudder is swept but the rollturn mission does not read it")
    assert json.loads(pd.read_parquet(tmp_path / "job" / "summary.parquet").iloc[0]["warnings"]) == said


def test_a_resumed_job_keeps_the_files_its_task_reuses(tmp_path, task, monkeypatch):
    """RESUMABLE[task](name): the files a resumed run of the task keeps for the task to verify
    (an ensemble's member time series); a run that is not resumed starts from nothing."""
    monkeypatch.setitem(J.RESUMABLE, "fake", lambda name: name == "data.parquet")
    d = tmp_path / "job"
    J.run_job(CFG, d)
    J.run_job({**CFG, "resume": True, "rudder": 20.0}, d)        # config changed: runs again
    assert task["calls"] == 2 and task["found"] == b"rows"        # ... on the kept file
    J.run_job({**CFG, "rudder": 30.0}, d)                          # not resumed: removed first
    assert task["calls"] == 3 and task["found"] is None


def test_the_ensemble_task_hands_the_job_s_run_task_and_checks_to_the_ensemble(tmp_path, task,
                                                                                 monkeypatch):
    import auglab.ensemble.run
    seen = {}

    def ensemble(cfg, glider, ctx, *, run_task, check_config):
        seen.update(run_task=run_task, check_config=check_config, glider=glider.name)
        (ctx.out / "members.parquet").write_bytes(b"m")
        return J.TaskResult(metrics={"members": 3, "members_ok": 3}, files=["members.parquet"],
                            sim_time_s=90.0)
    monkeypatch.setattr(auglab.ensemble.run, "ensemble_task", ensemble)
    row = J.run_job({**CFG, "task": "ensemble"}, tmp_path / "e")
    assert row["status"] == "ok" and row["members"] == 3 and row["sim_time_s"] == 90.0
    assert seen == {"run_task": J.run_task, "check_config": J.check_config, "glider": "slocum"}
    assert "members.parquet" in jobdir.read_manifest(tmp_path / "e")["files"]


def _progress(mission, **last):
    return J.mission_progress(mission)(pd.DataFrame({k: [v] for k, v in last.items()}))


def test_mission_progress_on_every_leg_of_a_yoyo_from_the_surface():
    """Leg 1 dives from start_depth (0) to max_depth (105 m), leg 2 climbs to min_depth (5 m),
    leg 3 dives from min_depth: the share of a leg is the share of its depth band covered."""
    saw = {"kind": "sawtooth", "cycles": 3, "duration": None, "min_depth": 5.0,
           "max_depth": 105.0, "start_depth": 0.0}
    f, label = _progress(saw, t=100.0, leg=1, z=21.0)               # 21 m of 105 m
    assert f == pytest.approx(0.2 / 3) and "leg 1 of 3" in label
    assert _progress(saw, t=200.0, leg=2, z=80.0)[0] == pytest.approx((1 + 0.25) / 3)
    assert _progress(saw, t=300.0, leg=3, z=30.0)[0] == pytest.approx((2 + 0.25) / 3)
    assert _progress(saw, t=1.0, leg=1, z=-0.5)[0] == 0.0           # above the start: clipped
    # a sawtooth run for its duration (cycles null) and a waypoint mission (which yo-yos
    # between the same depths, legs counted) count time and waypoints, not legs
    timed = {**saw, "cycles": None, "duration": 1000.0}
    assert _progress(timed, t=250.0, leg=7, z=50.0)[0] == 0.25
    wp = {"kind": "waypoint", "waypoints": [[300.0, 400.0]], "start": [0.0, 0.0],
          "max_duration": None, "min_depth": 5.0, "max_depth": 105.0}
    assert _progress(wp, t=10.0, leg=3, z=50.0, target_wp=0.0, x=150.0, y=200.0)[0] == 0.5


def test_mission_progress_along_each_waypoint_leg():
    """Three legs of 500 m, 1000 m and 1000 m from the start (0, 0): the share of a leg is the
    share of its length made good, from the previous waypoint (or the start)."""
    wp = {"kind": "waypoint", "start": [0.0, 0.0], "max_duration": 40000.0,
          "waypoints": [[300.0, 400.0], [900.0, 1200.0], [900.0, 200.0]]}
    at = lambda k, x, y: _progress(wp, t=0.0, target_wp=float(k), x=x, y=y)  # noqa: E731
    assert at(0, 150.0, 200.0)[0] == pytest.approx(0.5 / 3)      # half way to the first
    assert at(1, 600.0, 800.0)[0] == pytest.approx(1.5 / 3)      # half way along the second
    assert at(2, 900.0, 700.0)[0] == pytest.approx(2.5 / 3)      # half way along the third
    f, label = at(2, 900.0, 200.0)
    assert f == pytest.approx(1.0) and "2 of 3 waypoints reached" in label
    f, label = at(3, 900.0, 200.0)                               # all reached
    assert f == 1.0 and "3 of 3 waypoints reached" in label
    # a first waypoint at the start (a leg of no length) and a leg under a metre
    at_start = {**wp, "waypoints": [[0.0, 0.0], [300.0, 400.0]]}
    assert _progress(at_start, t=0.0, target_wp=0.0, x=0.0, y=0.0)[0] == 0.0
    short = {**wp, "waypoints": [[0.6, 0.8]]}
    assert _progress(short, t=0.0, target_wp=0.0, x=0.3, y=0.4)[0] == pytest.approx(0.5)


def test_the_mission_task_streams_its_blocks_and_keeps_the_scalar_metrics(tmp_path, monkeypatch,
                                                                          capsys):
    """mission_task around a stand-in for run_mission: every block is checked and streamed
    (also an empty one, and a block with a column of text), into a nested path (an ensemble
    member's), with a progress line per block; the summary's lists and mappings are not
    metrics; NetCDF is written for a job's own timeseries.parquet only."""
    import auglab.missions
    from auglab.missions.result import MissionResult
    block = pd.DataFrame({"t": [0.0, 5.0], "z": [0.0, 1.5], "speed": [0.3, 0.3],
                          "phase": ["dive", "dive"]})

    def run_mission(glider, mission, controller, *, timeseries_sink, **kw):
        timeseries_sink(block)
        timeseries_sink(block.iloc[:0])
        return MissionResult(kind="spiral", spec=None, timeseries=pd.DataFrame(), events=None,
                             summary={"sim_time_s": 5.0, "depth_max_m": 1.5, "dives": [1, 2],
                                      "legs": {"1": 5.0}}, warnings=["w"])
    monkeypatch.setattr(auglab.missions, "run_mission", run_mission)
    cfg = {"mission": {"kind": "spiral", "duration": 10.0}, "outputs": {"netcdf": True}}
    ctx = J.JobContext(out=tmp_path, name="m", progress_every_s=0.0,
                       timeseries="timeseries/member=3/part.parquet", events="events.parquet")
    result = J.mission_task(cfg, None, ctx)
    assert result.metrics == {"sim_time_s": 5.0, "depth_max_m": 1.5} and result.sim_time_s == 5.0
    assert result.files == ["timeseries/member=3/part.parquet", "events.parquet"]
    assert result.warnings == ["w"] and result.status == "ok"
    ts = pd.read_parquet(tmp_path / "timeseries" / "member=3" / "part.parquet")
    assert ts["z"].tolist() == [0.0, 1.5] and ts["phase"].tolist() == ["dive", "dive"]
    assert len(pd.read_parquet(tmp_path / "events.parquet")) == 0
    assert not (tmp_path / "timeseries.nc").exists()
    lines = capsys.readouterr().err.splitlines()              # t = 5 s of 10 s: one line
    assert len(lines) == 1 and lines[0].startswith("[auglab] m: simulated t = 5 s (50 %, ETA ")
    # the bounds check reads the numbers of a block with text in it
    bad = block.assign(z=[0.0, 2e4])
    with pytest.raises(SimulationError, match="depth 2e\\+04 m"):
        J._BoundsCheck()(bad)


def test_a_mission_job_with_netcdf_output_writes_it_into_its_manifest(tmp_path):
    """outputs.netcdf: the job's timeseries.nc is written before the manifest, which lists it
    (auglab.export.write_netcdf; its content is checked in test_netcdf_export.py)."""
    import xarray as xr
    from auglab.runner.compose import compose_config
    over = ["mission=sawtooth", "cycles=1", "mission.max_depth=20", "plot=none", "viz.rerun=false"]
    row = J.run_job(compose_config([*over, "outputs.netcdf=true"]), tmp_path / "nc")
    assert row["status"] == "ok", row["message"]
    assert "netcdf_error" not in row and json.loads(row["warnings"]) == []
    assert "timeseries.nc" in jobdir.read_manifest(tmp_path / "nc")["files"]
    n = len(pd.read_parquet(tmp_path / "nc" / "timeseries.parquet"))
    with xr.open_dataset(tmp_path / "nc" / "timeseries.nc") as ds:
        assert ds.sizes["N_MEASUREMENTS"] == n
    row = J.run_job(compose_config(over), tmp_path / "plain")
    assert row["status"] == "ok" and not (tmp_path / "plain" / "timeseries.nc").exists()
