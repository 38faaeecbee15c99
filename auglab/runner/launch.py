"""Parallel sweeps: each job composed and run in a worker process (auglab's Hydra launcher).

Hydra's basic sweeper composes every job's config in the launching process to validate
it, and the joblib launcher pickles Hydra's whole state with every job; with short
jobs (a 2000 s spiral simulates in milliseconds) that serial work, not the jobs,
sets the pace of a sweep.  Here (``hydra_plugins/auglab_launcher`` registers the plugins,
``conf/hydra/launcher/local.yaml`` selects them):

* validation: one job per distinct *structure* - its config-group choices, Hydra settings
  and ``+``/``~`` overrides (:func:`representative_jobs`).  A value override of a plain
  YAML key (``rudder=15``) cannot change whether a config composes, so the jobs that
  differ only in such values are not composed twice;
* worker processes (loky's) receive Hydra's state once (the pool initializer); a job is its override list;
  the worker composes it (``load_sweep_config``, as the joblib launcher does) and runs it;
* returns are light: the job's summary row and status, not its configs;
* a worker process that dies (killed by the OS, out of memory) loses only its own job:
  the jobs it took down with it are run again, the job that kills a worker when run
  alone is recorded as failed in its directory (:func:`pool_map`).

One worker (``n_jobs: 1``) or one job runs in the launching process, as Hydra's basic
launcher does.
"""
from __future__ import annotations

import logging
import os
from typing import Any, Callable, Sequence

log = logging.getLogger(__name__)

#: what a job lost with its worker process reports
WORKER_DIED = "the worker process running this job died (killed by the OS? out of memory?)"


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


def n_workers(n_jobs: int | None, n_tasks: int) -> int:
    """Worker processes for ``n_tasks`` jobs: ``n_jobs`` (-1 or None: one per usable core)."""
    if n_jobs is None or n_jobs < 0:
        try:
            n = len(os.sched_getaffinity(0))
        except AttributeError:  # not on Linux
            n = os.cpu_count() or 1
    elif n_jobs == 0:
        raise ValueError("hydra.launcher.n_jobs = 0: allowed: a positive count, or -1 for one "
                         "worker per core")
    else:
        n = int(n_jobs)
    return max(1, min(n, n_tasks))


# ---------------------------------------------------------------------------- the pool
def pool_map(fn: Callable[[Any], Any], items: Sequence[Any], workers: int, *,
             initializer: Callable | None = None, initargs: tuple = (),
             on_lost: Callable[[Any], Any] | None = None) -> list[Any]:
    """``[fn(item) for item in items]`` on ``workers`` fresh processes, in item order.

    The processes are loky's (joblib's executor: spawned interpreters, callables and
    arguments pickled with cloudpickle, so Hydra's registered resolvers travel).

    ``fn`` must not raise (a job reports its own failure).  A worker process that dies
    breaks the pool: the unfinished items are submitted again to a fresh pool; those
    that break it again are run each alone in its own process, and an item that kills
    even that one is given ``on_lost(item)`` as its result (default: a RuntimeError
    instance naming it).
    """
    from concurrent.futures import as_completed
    from concurrent.futures.process import BrokenProcessPool   # loky's subclasses it

    from joblib.externals.loky import ProcessPoolExecutor

    results: dict[int, Any] = {}

    def run(indices: list[int], n: int) -> list[int]:
        broken = []
        with ProcessPoolExecutor(max_workers=n, initializer=initializer, initargs=initargs) as ex:
            futures = {ex.submit(fn, items[i]): i for i in indices}
            for f in as_completed(futures):
                i = futures[f]
                try:
                    results[i] = f.result()
                except BrokenProcessPool:
                    broken.append(i)
        return sorted(broken)

    todo = run(list(range(len(items))), workers)
    if todo:
        log.warning("a worker process died; running its %d unfinished job(s) again", len(todo))
        todo = run(todo, min(workers, len(todo)))
    for i in todo:                      # alone: only the job that kills its process is lost
        if run([i], 1):
            log.error("job %d killed its worker process when run alone", i)
            results[i] = on_lost(items[i]) if on_lost is not None else RuntimeError(
                f"{WORKER_DIED}: {items[i]!r}")
    return [results[i] for i in range(len(items))]


# ---------------------------------------------------------------------------- Hydra jobs
class _Worker:
    """Hydra's state in a worker process, set once by the pool initializer."""
    hydra_context = None
    config = None
    task_function = None


def init_worker(hydra_context, config, task_function, singleton_state) -> None:
    """Pool initializer: Hydra's globals and singletons, the sweep's context and config."""
    from hydra.core.singleton import Singleton
    from hydra.core.utils import setup_globals
    setup_globals()
    Singleton.set_state(singleton_state)
    _Worker.hydra_context, _Worker.config, _Worker.task_function = (hydra_context, config,
                                                                     task_function)


def execute_job(job: tuple[int, Sequence[str]], hydra_context=None, config=None,
                task_function=None):
    """Compose job ``(idx, overrides)`` from the sweep config and run it (Hydra's run_job).

    Returns a light ``JobReturn`` (no configs).  In a worker the context comes from
    :func:`init_worker`; in the launching process it is passed.
    """
    from hydra.core.hydra_config import HydraConfig
    from hydra.core.utils import JobReturn, JobStatus, run_job
    from omegaconf import open_dict

    ctx = hydra_context or _Worker.hydra_context
    cfg = config or _Worker.config
    task = task_function or _Worker.task_function
    idx, overrides = job
    try:
        sweep_config = ctx.config_loader.load_sweep_config(cfg, list(overrides))
        with open_dict(sweep_config):
            sweep_config.hydra.job.id = f"{sweep_config.hydra.job.name}_{idx}"
            sweep_config.hydra.job.num = idx
        HydraConfig.instance().set_config(sweep_config)
        ret = run_job(hydra_context=ctx, config=sweep_config, task_function=task,
                      job_dir_key="hydra.sweep.dir", job_subdir_key="hydra.sweep.subdir")
    except Exception as e:  # noqa: BLE001 - composition failed: this job's result
        return JobReturn(overrides=list(overrides), status=JobStatus.FAILED, _return_value=e)
    return JobReturn(overrides=ret.overrides, working_dir=ret.working_dir,
                     task_name=ret.task_name, status=ret.status, _return_value=ret._return_value)


def lost_job(hydra_context, config, job: tuple[int, Sequence[str]]):
    """The result of a job whose process died: a failed summary row written in its directory."""
    from pathlib import Path

    from hydra.core.hydra_config import HydraConfig
    from hydra.core.utils import JobReturn, JobStatus

    from auglab.runner.job import write_failed_job
    idx, overrides = job
    row = None
    try:
        sc = hydra_context.config_loader.load_sweep_config(config, list(overrides))
        HydraConfig.instance().set_config(sc)
        out = Path(str(sc.hydra.sweep.dir)) / str(sc.hydra.sweep.subdir)
        row = write_failed_job(out, overrides=overrides, job_name=str(sc.hydra.job.override_dirname),
                               message=WORKER_DIED)
    except Exception as e:  # noqa: BLE001
        log.error("could not record the lost job %s: %s", overrides, e)
    return JobReturn(overrides=list(overrides), status=JobStatus.COMPLETED,
                     _return_value=row or {"status": "failed", "message": WORKER_DIED})


def launch(hydra_context, config, task_function, job_overrides: Sequence[Sequence[str]],
           initial_job_idx: int, n_jobs: int | None) -> list:
    """Run the jobs of one batch; the ``Launcher.launch`` of ``AuglabLauncher``."""
    from functools import partial
    from pathlib import Path

    from hydra.core.singleton import Singleton
    from hydra.core.utils import configure_log, filter_overrides, setup_globals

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
    if workers == 1:
        return [execute_job(j, hydra_context, config, task_function) for j in jobs]
    return pool_map(execute_job, jobs, workers, initializer=init_worker,
                    initargs=(hydra_context, config, task_function, Singleton.get_state()),
                    on_lost=partial(lost_job, hydra_context, config))
