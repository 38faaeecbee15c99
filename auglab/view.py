"""``python -m auglab.view runs/<sweep>``: write the sweep's recording and open the viewer.

Also accepts a single run directory (one holding ``timeseries.parquet``): then its
``trajectory.rrd`` is (re)written. With a display (``DISPLAY``/``WAYLAND_DISPLAY``
on Linux, always on macOS and Windows) the rerun viewer is started on the file;
otherwise the command prints where the ``.rrd`` is and how to open it.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path


def has_display() -> bool:
    """True when a graphical viewer can be opened here."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def open_viewer(path: Path) -> subprocess.Popen:
    """Start the rerun viewer (shipped with rerun-sdk) on ``path``, detached."""
    return subprocess.Popen([sys.executable, "-m", "rerun", str(path)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def build(target: Path, *, plots: bool = False) -> tuple[Path, list[Path]]:
    """Write the recording (and optionally the PNGs) of a sweep or run directory."""
    from auglab.errors import ConfigError

    if (target / "timeseries.parquet").exists():
        import pandas as pd

        from auglab.viz import write_recording, write_run_plots
        from auglab.viz.sweep import job_meta
        ts = pd.read_parquet(target / "timeseries.parquet")
        ev_p = target / "events.parquet"
        ev = pd.read_parquet(ev_p) if ev_p.exists() else None
        meta = job_meta(target)
        rrd = write_recording(target, ts, ev, meta)
        pngs = write_run_plots(target / "plots", ts, ev, "all", meta) if plots else []
        return rrd, pngs
    if target.is_dir():
        from auglab.viz import write_sweep_plots, write_sweep_recording
        rrd = write_sweep_recording(target)
        pngs = write_sweep_plots(target) if plots else []
        return rrd, pngs
    raise ConfigError("path", str(target), "a sweep directory (runs/<sweep>) or a run directory")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m auglab.view", description=__doc__.splitlines()[0])
    ap.add_argument("path", type=Path, help="sweep directory runs/<sweep> (or one run directory)")
    ap.add_argument("--plots", action="store_true", help="also write the comparison PNGs")
    ap.add_argument("--no-viewer", action="store_true", help="do not start the viewer")
    args = ap.parse_args(argv)
    from auglab.errors import ConfigError
    try:
        rrd, pngs = build(args.path, plots=args.plots)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"recording: {rrd}")
    for p in pngs:
        print(f"figure: {p}")
    if not args.no_viewer and has_display():
        open_viewer(rrd)
        print("viewer started")
    else:
        print(f"no display here; open it with:  rerun {rrd}   (or: python -m rerun {rrd})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
