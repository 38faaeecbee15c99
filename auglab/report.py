"""``python -m auglab.report runs/<sweep>``: the sweep table as text, CSV and Markdown.

Usable from a notebook: ``sweep_table(path)`` returns the DataFrame.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import pandas as pd

#: columns never shown in the compact table
_HIDDEN_PREFIXES = ("mission.", "controller.", "traceback", "job_dir", "viz.", "glider_file")


def sweep_table(sweep_dir) -> pd.DataFrame:
    """The sweep summary (collected from the job directories when missing or stale)."""
    from auglab.runner.sweep import collect_sweep, job_dirs
    sweep_dir = Path(sweep_dir)
    path = sweep_dir / "summary.parquet"
    if path.is_file() and len(pd.read_parquet(path)) == len(job_dirs(sweep_dir)):
        return pd.read_parquet(path)
    return collect_sweep(sweep_dir)


def compact(df: pd.DataFrame) -> pd.DataFrame:
    """The columns worth reading: job, swept keys, status, metrics (no flattened config)."""
    cols = [c for c in df.columns if not c.startswith(_HIDDEN_PREFIXES)]
    const = [c for c in cols if c not in ("job", "status") and df[c].nunique(dropna=False) <= 1
             and len(df) > 1 and not _is_metric(c)]
    return df[[c for c in cols if c not in const]]


def _is_metric(c: str) -> bool:
    return c not in ("task", "dt_out", "rudder", "glide_angle_deg", "speed", "rp2", "cycles",
                     "glider", "message", "wall_time_s", "sim_time_s")


def to_markdown(df: pd.DataFrame) -> str:
    def fmt(v):
        if isinstance(v, float):
            return "" if math.isnan(v) else f"{v:.6g}"
        return str(v).replace("|", "\\|")
    head = "| " + " | ".join(map(str, df.columns)) + " |"
    sep = "|" + "|".join("---" for _ in df.columns) + "|"
    body = ["| " + " | ".join(fmt(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join([head, sep, *body]) + "\n"


def write_report(sweep_dir, df: pd.DataFrame | None = None, *, echo: bool = False) -> pd.DataFrame:
    """Write ``report.csv`` and ``report.md`` next to the sweep summary; return the compact table."""
    from auglab.outputs import atomic_path
    sweep_dir = Path(sweep_dir)
    df = sweep_table(sweep_dir) if df is None else df
    table = compact(df)
    with atomic_path(sweep_dir / "report.csv") as tmp:
        table.to_csv(tmp, index=False)
    with atomic_path(sweep_dir / "report.md") as tmp:
        tmp.write_text(f"# Sweep {sweep_dir}\n\n" + to_markdown(table))
    if echo:
        with pd.option_context("display.max_columns", 30, "display.width", 200):
            print(table.to_string(index=False))
    return table


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m auglab.report", description=__doc__)
    ap.add_argument("sweep_dir", type=Path)
    args = ap.parse_args(argv)
    if not args.sweep_dir.is_dir():
        ap.error(f"sweep_dir = {str(args.sweep_dir)!r}: not a directory")
    table = write_report(args.sweep_dir, echo=True)
    print(f"\nwrote {args.sweep_dir / 'report.csv'} and {args.sweep_dir / 'report.md'}")
    return 0 if (table.get("status", pd.Series(["ok"])) == "ok").all() else 1


if __name__ == "__main__":
    raise SystemExit(main())
