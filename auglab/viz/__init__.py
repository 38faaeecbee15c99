"""Visualisation of runs and sweeps: rerun recordings (``.rrd``) and matplotlib PNGs.

Public functions (imported lazily; rerun and matplotlib load only when used):

* ``write_recording(path, timeseries, events=None, meta=None)`` -> ``trajectory.rrd``
* ``write_sweep_recording(sweep_dir)`` -> ``sweep.rrd`` (one entity subtree per job)
* ``write_run_plots(out_dir, timeseries, events=None, which="all", meta=None)`` -> PNG paths
* ``write_sweep_plots(sweep_dir)`` -> PNG paths
* ``plot_names()`` -> the names accepted by ``which`` (the seed's ``-p`` options and more)
* ``glider_mesh(length, radius)`` -> the body-frame drawing
"""
_API = {
    "write_recording": "auglab.viz.rerun_log",
    "log_run": "auglab.viz.rerun_log",
    "write_sweep_recording": "auglab.viz.sweep",
    "write_sweep_plots": "auglab.viz.sweep",
    "load_sweep": "auglab.viz.sweep",
    "write_run_plots": "auglab.viz.plots",
    "plot_names": "auglab.viz.plots",
    "glider_mesh": "auglab.viz.mesh",
}

__all__ = sorted(_API)


def __getattr__(name):
    mod = _API.get(name)
    if mod is None:
        raise AttributeError(f"module 'auglab.viz' has no attribute {name!r}")
    import importlib
    return getattr(importlib.import_module(mod), name)
