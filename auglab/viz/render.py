"""A run's pictures (the rerun recording and the PNGs), in-process or in a helper process.

``render_run(request)`` does the work: it reads the run's ``timeseries.parquet`` back
(thinned to ``max_rows``, so memory stays bounded however long the run) and its
``events.parquet``, and writes ``trajectory.rrd`` and ``plots/*.png``.  A request is a
plain JSON-able dict::

    {"out": job directory, "rerun": bool, "plot": "all" | "none" | [names],
     "max_rows": int | None, "meta": {glider, length, radius, mission, waypoints, ...}}

``render`` also takes ``{"sweep": directory}`` (a sweep's comparison PNGs).
``RenderProcess`` runs ``render`` in a helper process (``python -m auglab.viz.render``)
with one *role*: ``"plots"`` (it imports matplotlib and draws the overview once on made-up
samples, so the fonts and mathtext caches are warm), ``"recording"`` (it imports rerun) or
``"all"``.  A single run starts one with the process: its imports overlap the whole run; at
the end the helper draws its part and the run's process whatever is left (:func:`split`).
Sweep jobs render in-process: there every core already runs a job, and the worker's
imports serve all its jobs; a sweep starts one helper for its comparison PNGs, drawn while
the launching process writes ``sweep.rrd``.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path


def wants_png(plot) -> bool:
    """Does the ``plot`` setting ask for any PNG?"""
    return plot not in (None, "none", [], ["none"])


def wants_pictures(request: dict | None) -> bool:
    """Does ``request`` ask for a recording or a PNG?"""
    return bool(request) and (bool(request.get("rerun")) or wants_png(request.get("plot")))


ROLES = ("all", "plots", "recording")


def helper_role(request: dict) -> str:
    """The helper's role for ``request``: what it asks for (``all``: PNGs and recording)."""
    png, rrd = wants_png(request.get("plot")), bool(request.get("rerun"))
    return "all" if png and rrd else "plots" if png else "recording"


def split(request: dict, role: str) -> tuple[dict, dict]:
    """(the helper's part, the caller's part) of ``request`` for a helper of ``role``."""
    plots = {**request, "rerun": False}
    recording = {**request, "plot": "none"}
    if role == "all":
        return request, {**request, "rerun": False, "plot": "none"}
    if role == "plots":
        return plots, recording
    if role == "recording":
        return recording, plots
    raise ValueError(f"role = {role!r}: allowed: {ROLES}")


def render(request: dict) -> list[Path]:
    """A run's pictures (:func:`render_run`), or a sweep's comparison PNGs for a request
    ``{"sweep": sweep directory}`` (``auglab.viz.sweep.write_sweep_plots``)."""
    if "sweep" in request:
        from auglab.viz.sweep import write_sweep_plots
        return list(write_sweep_plots(request["sweep"]))
    return render_run(request)


def render_run(request: dict) -> list[Path]:
    """Write the recording and the PNGs asked for by ``request``; returns the paths written."""
    import pandas as pd

    from auglab.outputs.parquet import read_thinned

    out = Path(request["out"])
    if not wants_pictures(request) or not (out / "timeseries.parquet").is_file():
        return []
    ts = read_thinned(out / "timeseries.parquet", request.get("max_rows"))
    ev = pd.read_parquet(out / "events.parquet") if (out / "events.parquet").is_file() else None
    meta = dict(request.get("meta") or {})
    written = []
    if request.get("rerun"):
        from auglab.viz.rerun_log import write_recording
        written.append(write_recording(out / "trajectory.rrd", ts, ev, meta,
                                       max_rows=request.get("max_rows")))
    if wants_png(request.get("plot")):
        from auglab.viz.plots import write_run_plots
        written.extend(write_run_plots(out / "plots", ts, ev, which=request["plot"], meta=meta))
    return written


def _preload(role: str) -> None:
    """Import what ``render`` will need in ``role`` (and warm matplotlib up for plots)."""
    import pandas  # noqa: F401
    import pyarrow.parquet  # noqa: F401
    if role in ("all", "recording"):
        import auglab.viz.rerun_log  # noqa: F401
        import rerun  # noqa: F401
    if role in ("all", "plots"):
        import auglab.viz.plots  # noqa: F401
        _warm_up_matplotlib()


def _warm_up_matplotlib() -> None:
    """Draw the default figure (``overview``) once on a few made-up samples: the first draw
    of a process finds the fonts and parses the mathtext labels (caches the real figure
    then hits)."""
    import io

    import numpy as np
    import pandas as pd

    from auglab.viz.plots import DPI, _overview_figure
    t = np.linspace(0.0, 10.0, 11)
    df = pd.DataFrame({"t": t, "x": t, "y": np.sin(t), "z": t, "theta": 0.1 * t, "phi": 0 * t,
                       "psi": 0.5 * t, "rp1": 0 * t, "rp2": 0 * t, "mb": 1 + 0 * t})
    _overview_figure(df, None, {"glider": "warm-up"}).savefig(io.BytesIO(), format="png", dpi=DPI)


class RenderProcess:
    """``render`` in a helper process of ``role`` started now; ``render(request)`` hands it
    the job (``submit`` and ``wait`` in two steps).

    The helper imports the plotting stack while the caller simulates.  ``render`` waits
    for it and raises RuntimeError with the helper's message if it failed; ``close``
    (also on ``with`` exit) ends a helper that was given nothing to do.
    """

    def __init__(self, role: str = "all"):
        if role not in ROLES:
            raise ValueError(f"role = {role!r}: allowed: {ROLES}")
        import auglab
        root = str(Path(auglab.__file__).resolve().parents[1])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([root] + [p for p in env.get("PYTHONPATH", "").split(
            os.pathsep) if p])
        env.setdefault("MPLBACKEND", "Agg")
        args = [sys.executable, "-m", "auglab.viz.render", role]
        self.role = role
        self.done = False
        import tempfile
        self._stderr = tempfile.TemporaryFile(mode="w+")     # a pipe nobody reads could fill
        self.proc = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=self._stderr, text=True, env=env)

    def render(self, request: dict, timeout: float = 3600.0) -> list[Path]:
        """Hand ``request`` to the helper; return once it has written the files (its reply),
        without waiting for its interpreter to shut down."""
        self.submit(request)
        return self.wait(timeout)

    def submit(self, request: dict) -> None:
        """Hand ``request`` (see :func:`render`) to the helper and return at once."""
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.close()

    def wait(self, timeout: float = 3600.0) -> list[Path]:
        """The files written for the submitted request (RuntimeError if the helper failed)."""
        import threading
        p = self.proc
        box: list[dict] = []

        def read_reply() -> None:            # the first JSON object line (a library may print)
            for line in p.stdout:
                try:
                    obj = json.loads(line)
                except json.JSONDecodeError:
                    continue
                if isinstance(obj, dict):
                    box.append(obj)
                    return

        reader = threading.Thread(target=read_reply, daemon=True)
        reader.start()
        reader.join(timeout)
        self.done = True
        reply = box[0] if box else None
        if reply is None or "error" in reply:
            msg = reply.get("error") if reply is not None else None
            if msg is None:                       # no reply: it died or hung
                if p.poll() is None:
                    p.kill()
                p.wait()
                self._stderr.seek(0)
                msg = (f"the rendering process gave no reply (exit code {p.returncode}): "
                       f"{self._stderr.read().strip()[-2000:]}")
            raise RuntimeError(msg)
        return [Path(x) for x in reply.get("written", [])]

    def close(self) -> None:
        """End a helper given nothing to do: its stdin is closed, it exits when it sees that
        (not waited for); a helper that replied exits by itself."""
        if self.done:
            return
        self.done = True
        try:
            self.proc.stdin.close()
        except OSError:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def main(argv=None) -> int:
    """The helper process: preload, read one JSON request from stdin, render, reply on stdout."""
    argv = sys.argv[1:] if argv is None else argv
    _preload(argv[0] if argv else "all")
    line = sys.stdin.readline()
    if not line.strip():
        return 0                                    # closed without a job
    try:
        written = render(json.loads(line))
    except Exception as e:  # noqa: BLE001 - reported to the parent, which records it
        print(json.dumps({"error": f"{type(e).__name__}: {e}"}), flush=True)
        return 0
    print(json.dumps({"written": [str(p) for p in written]}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
