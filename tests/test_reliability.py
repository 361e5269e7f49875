"""What happens when the machine fails a run: a full disk (a small tmpfs mounted by the test,
where it runs as root and may mount; skipped with the reason elsewhere)."""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from flexwing.ncio import OutputWriteError, save_npz_atomic, write_csv_atomic, write_netcdf_atomic


@pytest.fixture
def small_disk(tmp_path):
    """A 256 KiB tmpfs at tmp_path/disk."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if os.geteuid() != 0:
        pytest.skip("a full disk is made by mounting a tmpfs, which needs root")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(disk)],
                       capture_output=True, text=True)  # fmt: skip
    if r.returncode:
        pytest.skip(f"mounting a tmpfs was refused here: {r.stderr.strip()}")
    yield disk
    subprocess.run(["umount", str(disk)], check=False)


def test_a_full_disk_fails_clearly_and_keeps_the_previous_output(small_disk):
    """Each atomic writer (netCDF, CSV, checkpoint) given 800 kB for a 256 KiB disk that holds
    an earlier output: an OutputWriteError naming the path and the free space, the earlier file
    unchanged, no temporary file left behind."""
    big = np.random.default_rng(0).random(100_000)
    old = xr.Dataset({"x": ("n", np.arange(10.0))})
    nc, csv, npz = small_disk / "out.nc", small_disk / "t.csv", small_disk / "c.npz"
    write_netcdf_atomic(old, nc)
    before = nc.read_bytes()
    writers = [
        (lambda: write_netcdf_atomic(xr.Dataset({"x": ("n", big)}), nc), nc),
        (lambda: write_csv_atomic(pd.DataFrame({"a": big}), csv), csv),
        (lambda: save_npz_atomic(npz, digest=True, q=big), npz),
    ]
    for write, path in writers:
        with pytest.raises(OutputWriteError, match="MiB free") as err:
            write()
        assert str(path) in str(err.value)
    assert nc.read_bytes() == before
    assert sorted(p.name for p in small_disk.iterdir()) == ["out.nc"]
