"""Parallel sweeps: each job composed and run in a worker process (auglab's Hydra launcher).

``hydra_plugins/auglab_plugins`` registers the sweeper and the launcher (Hydra's extension
points); ``conf/hydra/launcher/local.yaml`` selects them.  The work is here:

* validation (:func:`representative_jobs`, :func:`check_values`): before anything runs, one
  job per distinct *structure* (its config-group choices, Hydra settings and ``+``/``~``
  overrides) is composed and checked by auglab's own validation
  (``auglab.runner.job.check_config``: the glider, the mission and its trims, the
  controller, the water), and then every distinct value of every other override in that
  composed config - a typo in one value of a 1000-job sweep fails before the first job;
* worker processes (the ``loky`` package: spawned interpreters, cloudpickle) receive Hydra's
  state once (the pool initializer); a job is its override list, composed in its worker;
* a worker process that dies loses only its own job (:func:`pool_map`: the jobs running
  with it run again each alone, the others go on in a fresh pool);
* interrupts: SIGINT (Ctrl-C) or SIGTERM of the launching process stop the sweep promptly -
  no new job starts, the running jobs are asked to stop (a stop file the jobs poll between
  output blocks) and record themselves ``interrupted``, the sweep record (``sweep.json``) says
  so and the summary callback exits with 130 / 143 (:func:`launch`);
* orphans: a worker whose launching process is gone (even killed with SIGKILL) stops its job
  and exits (the kernel's parent-death signal on Linux, a watchdog thread elsewhere).

One worker (``n_jobs: 1``) or one job runs in the launching process, as Hydra's basic
launcher does.  Hydra internals touched (no public interface exists for them): the sweeper
subclasses ``hydra._internal.core_plugins.basic_sweeper.BasicSweeper`` (to change its
validation only); the workers call ``hydra.core.utils.setup_globals`` and
``Singleton.set_state`` as Hydra's own joblib launcher does.
"""
from __future__ import annotations

import datetime as _dt
import logging
import os
import shutil
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from auglab.runner.workers import (WORKER_DIED, Interrupts, JobState, exit_if_orphaned,
                                    exit_with_parent, install_job_signals, n_workers, pool_map)

log = logging.getLogger(__name__)



def _key(override: str) -> str:
    """The config key or group of an override string: ``+glider@x=a`` -> ``glider``."""
    k = override.split("=", 1)[0].lstrip("+~")
    return k.split("@", 1)[0]


def representative_jobs(batch: Sequence[Sequence[str]], is_group: Callable[[str], bool]
                        ) -> list[Sequence[str]]:
    """One job per distinct structure of ``batch`` (lists of ``key=value`` override strings).

    The structure of a job: its overrides of config groups (``is_group(key)``), of Hydra's
    own settings (``hydra.*``, typed: a value can fail to merge) and its ``+``/``~``
    overrides.  Jobs with the same structure differ only in values of plain keys, which
    compose alike; the first job of each structure is returned, in batch order.
    """
    groups: dict[str, bool] = {}
    seen: set[tuple[str, ...]] = set()
    out = []
    for job in batch:
        sig = []
        for o in job:
            k = _key(o)
            if k not in groups:
                groups[k] = k.startswith("hydra") or bool(is_group(k))
            if groups[k] or o.startswith(("+", "~")):
                sig.append(o)
        s = tuple(sig)
        if s not in seen:
            seen.add(s)
            out.append(job)
    return out


def value_overrides(batch: Sequence[Sequence[str]], representative: Sequence[str],
                    is_group: Callable[[str], bool]) -> list[str]:
    """The distinct plain-key overrides of the jobs sharing ``representative``'s structure
    that ``representative`` itself does not have (each is checked once, in its config)."""
    rep = list(representative)
    struct = [o for o in rep if is_group(_key(o)) or _key(o).startswith("hydra")
              or o.startswith(("+", "~"))]
    out: list[str] = []
    for job in batch:
        js = [o for o in job if is_group(_key(o)) or _key(o).startswith("hydra")
              or o.startswith(("+", "~"))]
        if js != struct:
            continue
        for o in job:
            if o not in rep and o not in js and o not in out:
                out.append(o)
    return out


def job_config(config_loader, sweep_config, overrides: Sequence[str]) -> dict:
    """The resolved job config (no ``hydra`` node) of one job of the sweep, as a plain dict."""
    from omegaconf import OmegaConf, open_dict
    cfg = config_loader.load_sweep_config(sweep_config, list(overrides))
    with open_dict(cfg):
        del cfg["hydra"]
    return OmegaConf.to_container(cfg, resolve=True)


def validate_batch(config_loader, sweep_config, batch: Sequence[Sequence[str]]) -> None:
    """Check a batch before any job runs: one composition per structure and one per distinct
    value of the other overrides, each checked by ``auglab.runner.job.check_config``.

    Raises Hydra's ConfigCompositionException (printed as a message, no traceback) naming
    the job's overrides and the field."""
    from hydra.errors import ConfigCompositionException

    from auglab.errors import AuglabError
    from auglab.runner.job import check_config

    launcher = str(sweep_config.hydra.launcher.get("_target_", ""))
    if launcher.endswith(".SlurmLauncher") and shutil.which("srun") is None:
        raise ConfigCompositionException(
            "hydra/launcher=slurm submits to SLURM, whose srun command is not on this "
            "machine's PATH: run the sweep on the cluster, or try the same chunked code path "
            "here with hydra/launcher=slurm_local")

    def is_group(k: str) -> bool:
        return bool(config_loader.get_group_options(k))

    for rep in representative_jobs(batch, is_group):
        variants = [list(rep)]
        for o in value_overrides(batch, rep, is_group):
            k = _key(o)
            variants.append([x for x in rep if _key(x) != k] + [o])
        for overrides in variants:
            cfg = job_config(config_loader, sweep_config, overrides)
            try:
                check_config(cfg)
            except AuglabError as e:
                raise ConfigCompositionException(
                    f"the sweep's job {' '.join(overrides)} would fail: {e}") from None


# ---------------------------------------------------------------------------- Hydra jobs
class _Worker:
    """Hydra's state in a worker process, set once by the pool initializer."""
    hydra_context = None
    config = None
    task_function = None


def init_worker(hydra_context, config, task_function, singleton_state, parent_pid: int,
                stop_file: str, started: float) -> None:
    """Pool initializer: Hydra's globals and singletons, the sweep's context and config; the
    stop file of the launcher; signals; exit with the parent."""
    from hydra.core.singleton import Singleton
    from hydra.core.utils import setup_globals

    from auglab.runner.app import STOP_FILE_ENV, SWEEP_STARTED_ENV
    install_job_signals()
    JobState.parent_pid = parent_pid
    exit_with_parent(parent_pid)
    os.environ[STOP_FILE_ENV] = stop_file
    os.environ[SWEEP_STARTED_ENV] = repr(started)
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # processes, not threads, share the cores
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    setup_globals()
    Singleton.set_state(singleton_state)
    _Worker.hydra_context, _Worker.config, _Worker.task_function = (hydra_context, config,
                                                                     task_function)


def execute_job(job: tuple[int, Sequence[str]], hydra_context=None, config=None,
                task_function=None):
    """Compose job ``(idx, overrides)`` from the sweep config and run it (Hydra's run_job).

    Returns a light ``JobReturn`` (no configs) whose value is the job's summary row.  In a
    worker the context comes from :func:`init_worker`; in the launching process it is passed.
    """
    from hydra.core.hydra_config import HydraConfig
    from hydra.core.utils import JobReturn, JobStatus, run_job
    from omegaconf import open_dict

    from auglab.errors import Interrupted

    ctx = hydra_context or _Worker.hydra_context
    cfg = config or _Worker.config
    task = task_function or _Worker.task_function
    idx, overrides = job
    JobState.running = True
    try:
        sweep_config = ctx.config_loader.load_sweep_config(cfg, list(overrides))
        with open_dict(sweep_config):
            sweep_config.hydra.job.id = f"{sweep_config.hydra.job.name}_{idx}"
            sweep_config.hydra.job.num = idx
        HydraConfig.instance().set_config(sweep_config)
        ret = run_job(hydra_context=ctx, config=sweep_config, task_function=task,
                      job_dir_key="hydra.sweep.dir", job_subdir_key="hydra.sweep.subdir")
        value = ret._return_value
        if ret.status == JobStatus.FAILED:
            if isinstance(value, Interrupted):
                value = {"status": "interrupted", "message": f"interrupted ({value})"}
            else:
                value = {"status": "failed", "message": describe_error(value)}
    except Interrupted as e:
        value = getattr(e, "row", None) or {"status": "interrupted", "message": f"interrupted ({e})"}
    except Exception as e:  # noqa: BLE001 - composition failed: this job's result
        value = {"status": "failed", "message": describe_error(e)}
    finally:
        JobState.running = JobState.interrupting = False
        exit_if_orphaned()
    return JobReturn(overrides=list(overrides), status=JobStatus.COMPLETED, _return_value=value)


def describe_error(e: BaseException) -> str:
    """What went wrong, naming the file of an OSError anywhere in the exception's chain (Hydra
    wraps a job log it cannot open in a ValueError)."""
    cause: BaseException | None = e
    while cause is not None:
        if isinstance(cause, OSError) and (cause.strerror or cause.filename):
            where = f" {cause.filename}" if cause.filename else ""
            return f"{type(e).__name__}: cannot write{where}: [Errno {cause.errno}] {cause.strerror}"
        cause = cause.__cause__ or cause.__context__
    return f"{type(e).__name__}: {e}"


def job_dir(hydra_context, config, job: tuple[int, Sequence[str]]) -> Path:
    """The directory of job ``(num, overrides)`` of a sweep, composed here as its worker would
    (its Hydra config set for this process, so the directory resolvers see it)."""
    from hydra.core.hydra_config import HydraConfig
    idx, overrides = job
    sc = hydra_context.config_loader.load_sweep_config(config, list(overrides))
    with _open(sc):
        sc.hydra.job.num = idx
    HydraConfig.instance().set_config(sc)
    return Path(str(sc.hydra.sweep.dir)) / str(sc.hydra.sweep.subdir)


def lost_job(hydra_context, config, job: tuple[int, Sequence[str]], message: str = WORKER_DIED):
    """The result of a job whose process died: a failed summary row (``message``) written in
    its directory."""
    from hydra.core.utils import JobReturn, JobStatus

    from auglab.runner.job import write_failed_job
    _idx, overrides = job
    row = None
    try:
        out = job_dir(hydra_context, config, job)
        row = write_failed_job(out, overrides=overrides, job_name=out.name, message=message)
        row["job_dir"] = out.name
    except Exception as e:  # noqa: BLE001
        log.error("could not record the lost job %s: %s", overrides, e)
    return JobReturn(overrides=list(overrides), status=JobStatus.COMPLETED,
                     _return_value=row or {"status": "failed", "message": message})


def _open(cfg):
    from omegaconf import open_dict
    return open_dict(cfg)


def _progress(n_total: int):
    """A callback printing 'k of N jobs done, ETA' at most every few seconds."""
    t0 = time.perf_counter()
    state = {"done": 0, "last": 0.0}

    def done(i, ret) -> None:
        state["done"] += 1
        now = time.perf_counter()
        k = state["done"]
        if k == n_total or now - state["last"] >= 5.0:
            state["last"] = now
            eta = (now - t0) / k * (n_total - k)
            from auglab.runner.task import format_duration
            print(f"[auglab] {k} of {n_total} jobs ended"
                  + (f", ETA {format_duration(eta)}" if k < n_total else ""), file=sys.stderr, flush=True)
    return done


class SweepRecord:
    """The sweep record (``sweep.json``) of a batch being launched: the jobs of earlier
    batches kept, this batch's jobs listed, each job's outcome noted as it ends."""

    def __init__(self, sweep_dir: Path, jobs: Sequence[tuple[int, list[str]]],
                 initial_job_idx: int):
        from auglab.runner.sweep import read_sweep_record
        self.sweep_dir = sweep_dir
        previous = read_sweep_record(sweep_dir) or {}
        listed = [j for j in previous.get("jobs", []) if j.get("num", -1) < initial_job_idx]
        self.record = {"started_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(),
                       "interrupted": None,
                       "jobs": listed + [{"num": idx, "overrides": o} for idx, o in jobs]}
        self._by_num = {j["num"]: j for j in self.record["jobs"]}

    def note(self, num: int, ret) -> None:
        """Job ``num`` ended with the JobReturn ``ret``: its status, message, directory."""
        row = getattr(ret, "_return_value", None)
        if isinstance(row, dict):
            self._by_num[num].update({k: row[k] for k in ("status", "message", "job_dir")
                                      if k in row})

    def write(self, interrupted: str | None = None) -> None:
        """Write the record (``interrupted``: the signal that stopped the batch, if one did)."""
        from auglab.runner.sweep import write_sweep_record
        self.record["interrupted"] = interrupted
        _write(write_sweep_record, self.sweep_dir, self.record)


def launch(hydra_context, config, task_function, job_overrides: Sequence[Sequence[str]],
           initial_job_idx: int, n_jobs: int | None) -> list:
    """Run the jobs of one batch; the ``Launcher.launch`` of ``AuglabLauncher``."""
    from hydra.core.utils import JobReturn, JobStatus, configure_log, filter_overrides, setup_globals

    setup_globals()
    configure_log(config.hydra.hydra_logging, config.hydra.verbose)
    sweep_dir = Path(str(config.hydra.sweep.dir))
    sweep_dir.mkdir(parents=True, exist_ok=True)
    jobs = [(initial_job_idx + i, list(o)) for i, o in enumerate(job_overrides)]
    workers = n_workers(n_jobs, len(jobs))
    log.info(f"auglab launcher: {len(jobs)} jobs on {workers} worker process(es), "
             f"sweep output dir: {sweep_dir}")
    for idx, o in jobs:
        log.info(f"\t#{idx} : {' '.join(filter_overrides(o))}")
    record = SweepRecord(sweep_dir, jobs, initial_job_idx)
    record.write()
    stop_file = sweep_dir / f".stop-{os.getpid()}"
    progress = _progress(len(jobs))

    def on_done(i, ret):
        record.note(jobs[i][0], ret)
        progress(i, ret)

    started = time.time()
    with Interrupts(stop_file) as intr:
        rets = run_jobs(hydra_context, config, task_function, jobs, workers, stop_file=stop_file,
                        started=started, on_done=on_done, stopping=lambda: intr.signal is not None)
        record.write(interrupted=intr.signal)
    out = []
    for (_idx, o), r in zip(jobs, rets):
        if r is None:
            r = JobReturn(overrides=o, status=JobStatus.COMPLETED,
                          _return_value={"status": "interrupted", "message": "not started"})
        out.append(r)
    return out


def run_jobs(hydra_context, config, task_function, jobs: Sequence[tuple[int, list[str]]],
             workers: int, *, stop_file: Path, started: float,
             on_done: Callable[[int, Any], None] | None = None,
             stopping: Callable[[], bool] = lambda: False) -> list:
    """Run ``jobs`` (``(num, overrides)``) on ``workers`` processes (1: in this process) and
    return their ``JobReturn`` values in order (None: not started, the run was stopped).

    The job code of the local launcher (:func:`execute_job` in :func:`pool_map`'s workers,
    :func:`lost_job` for a job that kills its process), shared by the chunks of the cluster
    launcher (``auglab.runner.cluster``).  ``stop_file``: the file whose existence asks the
    running jobs to stop; ``started``: when the sweep started (epoch seconds)."""
    from functools import partial

    from hydra.core.singleton import Singleton

    from auglab.runner.app import STOP_FILE_ENV, SWEEP_STARTED_ENV
    os.environ[STOP_FILE_ENV] = str(stop_file)       # jobs run in this process see them too
    os.environ[SWEEP_STARTED_ENV] = repr(started)
    try:
        if workers == 1:
            rets = []
            for k, j in enumerate(jobs):
                if stopping():
                    break
                rets.append(execute_job(j, hydra_context, config, task_function))
                if on_done is not None:
                    on_done(k, rets[-1])
            return rets + [None] * (len(jobs) - len(rets))
        return pool_map(execute_job, jobs, workers, initializer=init_worker,
                        initargs=(hydra_context, config, task_function, Singleton.get_state(),
                                  os.getpid(), str(stop_file), started),
                        on_lost=partial(lost_job, hydra_context, config), on_done=on_done,
                        stopping=stopping)
    finally:
        os.environ.pop(STOP_FILE_ENV, None)
        os.environ.pop(SWEEP_STARTED_ENV, None)


def _write(fn, *args) -> None:
    try:
        fn(*args)
    except OSError as e:        # a full disk: the jobs still run and report themselves
        log.error("could not write the sweep record: %s", e)
