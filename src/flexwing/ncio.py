"""Atomic output files: written to a temporary name in the target's folder, then renamed.

A run killed while writing never leaves a truncated file under the final name (every netCDF
file and table flexwing writes, and the DNS checkpoints, go through here). This module imports
nothing of the project.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["atomic_path", "write_netcdf_atomic", "write_csv_atomic", "save_npz_atomic"]


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it replaces ``path``, on any error
    it is removed (the parent folder is created)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_netcdf_atomic(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """``ds.to_netcdf(path)`` (netCDF4 engine), atomically."""
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4")
    return Path(path)


def write_csv_atomic(table, path: str | os.PathLike) -> Path:
    """A pandas table as CSV without its index, atomically."""
    with atomic_path(path) as tmp:
        table.to_csv(tmp, index=False)
    return Path(path)


def save_npz_atomic(path: str | os.PathLike, **arrays) -> None:
    """``np.savez`` of plain arrays to ``path``, atomically."""
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        np.savez(fh, **arrays)
