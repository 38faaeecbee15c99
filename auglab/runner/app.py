"""The Hydra application: compose the config, run one job per (multi)run, summarise sweeps."""
from __future__ import annotations

import sys
from pathlib import Path

from hydra.experimental.callback import Callback


def _to_dict(cfg):
    from omegaconf import OmegaConf
    d = OmegaConf.to_container(cfg, resolve=True)
    d.pop("hydra", None)
    return d


def task_function(cfg, renderer=None) -> dict:
    """One job: resolve the config, run it into Hydra's output directory.

    ``renderer``: an ``auglab.viz.render.RenderProcess`` started early (``python -m auglab``
    starts one with the process for a single run); used if the job draws pictures, else
    closed.
    """
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    from auglab.runner.job import run_job

    from auglab.runner.resolvers import register_resolvers
    register_resolvers()
    hc = HydraConfig.get()
    out = Path(hc.runtime.output_dir)
    overrides = list(hc.overrides.task)
    name = hc.job.override_dirname or out.name
    d = _to_dict(cfg)
    if hc.mode == RunMode.RUN:
        # a single run: its pictures are drawn in a helper process that imports the plotting
        # stack while the run is simulated (a sweep's jobs draw in-process: every core is busy)
        from auglab.runner.job import job_is_complete, viz_request
        from auglab.viz.render import RenderProcess, helper_role, wants_pictures
        req = viz_request(d, out)
        if not wants_pictures(req) or (d.get("resume") and job_is_complete(out)):
            if renderer is not None:
                renderer.close()
            renderer = None
        elif renderer is None:
            renderer = RenderProcess(helper_role(req))
    elif renderer is not None:
        renderer.close()
        renderer = None
    try:
        row = run_job(d, out, overrides=overrides, job_name=name, renderer=renderer)
    finally:
        if renderer is not None:
            renderer.close()
    status = row.get("status")
    tag = "resumed" if row.get("resumed") else status
    msg = f"[auglab] {name or 'run'}: {tag}"
    if status != "ok":
        msg += f" - {row.get('message')}"
    msg += f"  -> {out}"
    print(msg, file=sys.stderr, flush=True)
    if hc.mode == RunMode.RUN:
        _print_summary(row)
        if status != "ok":
            sys.exit(1)
    return row


def _print_summary(row: dict) -> None:
    skip = ("traceback",)
    keys = [k for k in row if k not in skip and not k.startswith(("mission.", "controller."))]
    width = max(len(k) for k in keys)
    for k in keys:
        v = row[k]
        if isinstance(v, float):
            v = f"{v:.6g}"
        print(f"{k:<{width}}  {v}")


def _sweep_pictures(config) -> tuple[bool, bool]:
    """(sweep.rrd wanted, sweep PNGs wanted) from the sweep's config."""
    from auglab.viz.render import wants_png
    return bool(config.get("viz", {}).get("rerun", True)), wants_png(config.get("plot", "all"))


class SweepSummary(Callback):
    """At the end of a multirun: the sweep summary, its report, the sweep recording, the exit code.

    The comparison PNGs are drawn by a helper process (``auglab.viz.render``) started with the
    sweep, while this process writes ``sweep.rrd``.
    """

    def __init__(self) -> None:
        self.helper = None

    def __getstate__(self) -> dict:
        # Hydra's context (with its callbacks) is pickled for the worker processes: the
        # helper process stays with the launching process
        return {**self.__dict__, "helper": None}

    def on_multirun_start(self, config, **kwargs) -> None:
        if _sweep_pictures(config)[1]:
            from auglab.viz.render import RenderProcess
            self.helper = RenderProcess("plots")

    def on_multirun_end(self, config, **kwargs) -> None:
        try:
            self._end(config)
        finally:
            if self.helper is not None:
                self.helper.close()
                self.helper = None

    def _end(self, config) -> None:
        from auglab.runner.sweep import collect_sweep
        sweep_dir = Path(config.hydra.sweep.dir)
        df = collect_sweep(sweep_dir)
        if not len(df):
            return
        try:
            from auglab.report import write_report
            write_report(sweep_dir, df, echo=True)
        except Exception as e:  # noqa: BLE001
            print(f"[auglab] report failed: {e}", file=sys.stderr)
        want_rrd, want_png = _sweep_pictures(config)
        helper, self.helper = self.helper, None
        try:
            if want_png and helper is not None:
                helper.submit({"sweep": str(sweep_dir)})
            if want_rrd:
                import auglab.viz as viz
                viz.write_sweep_recording(sweep_dir)
            if want_png:
                if helper is not None:
                    helper.wait()
                else:
                    import auglab.viz as viz
                    viz.write_sweep_plots(sweep_dir)
        except Exception as e:  # noqa: BLE001 - pictures must not lose the results
            print(f"[auglab] sweep visualisation failed: {e}", file=sys.stderr)
        finally:
            if helper is not None:
                helper.close()
        bad = df[df["status"] != "ok"]
        print(f"[auglab] sweep: {len(df) - len(bad)} of {len(df)} jobs ok -> {sweep_dir}",
              file=sys.stderr, flush=True)
        if len(bad):
            for _, r in bad.iterrows():
                print(f"[auglab]   {r['job']}: {r['status']} - {r.get('message')}", file=sys.stderr)
            sys.exit(1)
