"""Sweep-level results: one summary row per job, concatenated."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from auglab.outputs.parquet import arrow_safe


def job_dirs(sweep_dir) -> list[Path]:
    """Job directories of a sweep (those holding a summary.parquet), sorted by name."""
    return sorted(p.parent for p in Path(sweep_dir).glob("*/summary.parquet"))


def collect_sweep(sweep_dir, *, write: bool = True) -> pd.DataFrame:
    """Concatenate every job's summary row; write ``<sweep>/summary.parquet`` (atomically)."""
    from auglab.outputs import write_table
    rows = []
    for d in job_dirs(sweep_dir):
        try:
            s = pd.read_parquet(d / "summary.parquet")
        except Exception as e:  # noqa: BLE001
            s = pd.DataFrame([{"job": d.name, "status": "failed",
                               "message": f"unreadable summary: {e}"}])
        s["job_dir"] = d.name
        rows.append(s)
    df = pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()
    df = arrow_safe(df)
    if write and len(df):
        write_table(Path(sweep_dir) / "summary.parquet", df)
    return df
