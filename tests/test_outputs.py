"""Parquet outputs read back in bounded memory (issue #8): the thinned read of a long run."""
import numpy as np
import pandas as pd
import pytest

from auglab.outputs import ParquetStream
from auglab.outputs.parquet import read_thinned


def _stream(path, sizes):
    s = ParquetStream(path, units={"t": "s", "z": "m"})
    start = 0
    for m in sizes:                   # one row group per block, of uneven sizes
        t = np.arange(start, start + m, dtype=float)
        s.write(pd.DataFrame({"t": t, "z": np.sin(t)}))
        start += m
    s.close()
    return start


@pytest.mark.parametrize("max_rows", [2, 7, 50, 999, 1000, 5000])
def test_thinned_read_keeps_every_kth_row_and_the_last(tmp_path, max_rows):
    n = _stream(tmp_path / "ts.parquet", [137, 1, 400, 61, 401])
    full = pd.read_parquet(tmp_path / "ts.parquet")
    got = read_thinned(tmp_path / "ts.parquet", max_rows)
    if n <= max_rows:
        pd.testing.assert_frame_equal(got, full)
        return
    k = int(np.ceil((n - 1) / (max_rows - 1)))          # the recording's thinning rule
    idx = np.unique(np.r_[np.arange(0, n, k), n - 1])
    assert len(got) <= max_rows
    np.testing.assert_array_equal(got["t"].to_numpy(), full["t"].to_numpy()[idx])
    np.testing.assert_array_equal(got["z"].to_numpy(), full["z"].to_numpy()[idx])
    assert got.attrs.get("units", {}).get("z") == full.attrs.get("units", {}).get("z")


def test_thinned_read_without_bound_is_the_table(tmp_path):
    _stream(tmp_path / "ts.parquet", [10, 20])
    pd.testing.assert_frame_equal(read_thinned(tmp_path / "ts.parquet", None),
                                  pd.read_parquet(tmp_path / "ts.parquet"))
