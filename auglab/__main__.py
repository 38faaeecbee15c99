"""``python -m auglab [overrides] [-m overrides]``: the experiment runner (Hydra).

Hydra wants ``-m/--multirun`` before or after the overrides; users write it in
between (``python -m auglab mission=spiral glider=slocum -m rudder=15,25``), so
the flag is moved to the front.  ``glider=/path/to/file.yaml`` (a user's glider
file) becomes ``glider_file=...``.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path


def normalise_argv(argv: list[str]) -> list[str]:
    flags = [a for a in argv if a in ("-m", "--multirun")]
    rest = [a for a in argv if a not in ("-m", "--multirun")]
    out = []
    for a in rest:
        if a.startswith("glider=") and a.endswith((".yaml", ".yml")) and os.sep in a:
            out.append(f"glider_file={Path(a.split('=', 1)[1]).expanduser().resolve()}")
        else:
            out.append(a)
    return (["--multirun"] if flags else []) + out


#: Hydra flags that print or inspect instead of running a job
_NO_JOB_FLAGS = ("--cfg", "-c", "--help", "-h", "--hydra-help", "--info", "-i", "--version",
                 "--shell-completion", "-sc", "--resolve", "-p", "--package")


def early_renderer(argv: list[str]):
    """A single run's picture helper (``auglab.viz.render.RenderProcess``), started before
    Hydra composes anything, so its imports overlap all of the run; None for a sweep, a
    command that runs no job, or ``plot=none viz.rerun=false``.  The job closes it if its
    composed config draws nothing."""
    if any(a in ("-m", "--multirun") or a.split("=")[0] in _NO_JOB_FLAGS for a in argv):
        return None
    no_rrd, no_png = "viz.rerun=false" in argv, "plot=none" in argv
    if no_rrd and no_png:
        return None
    from auglab.viz.render import RenderProcess
    return RenderProcess("plots" if no_rrd else "recording" if no_png else "all")


#: one BLAS/OpenMP thread per process unless the user says otherwise: auglab's matrices are
#: at most 33 x 33, its parallelism is processes (sweep workers, the picture helper), and idle
#: BLAS threads spin on the cores the other processes need
_THREAD_LIMITS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def main() -> None:
    for k in _THREAD_LIMITS:
        os.environ.setdefault(k, "1")
    argv = normalise_argv(sys.argv[1:])
    renderer = early_renderer(argv)

    import hydra

    from auglab.glider import config_dir
    from auglab.runner.app import task_function
    from auglab.runner.resolvers import register_resolvers

    register_resolvers()

    def task(cfg):
        return task_function(cfg, renderer=renderer)
    task.__module__ = task_function.__module__   # Hydra names the job (and its log) after it
    task.__name__ = task_function.__name__

    sys.argv = [sys.argv[0]] + argv
    app = hydra.main(config_path=str(config_dir()), config_name="config", version_base="1.3")(task)
    code: int | str | None = 0
    try:
        app()
    except SystemExit as e:
        code = e.code
    finally:
        if renderer is not None:
            renderer.close()
    fast_exit(code)


def fast_exit(code) -> None:
    """Exit without the interpreter's teardown of numba, LLVM, pandas, scipy and Hydra
    (~0.5 s of freeing objects, longer than a 2000 s spiral takes to simulate).

    Everything this process wrote is closed by now (files renamed into place, recordings
    saved); the exit handlers run, logging and the standard streams are flushed, then the
    process ends with ``code``.
    """
    import atexit
    import logging
    atexit._run_exitfuncs()
    logging.shutdown()
    if isinstance(code, str):                 # sys.exit("message"): printed, status 1
        print(code, file=sys.stderr)
        code = 1
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(int(code or 0))


if __name__ == "__main__":
    main()
