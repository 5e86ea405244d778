"""The package's one way of writing a netCDF file: whole, or not at all.

Every netCDF file that wec-gym writes (hydrodynamic datasets, sea-state sweeps, the
tables of the table-driven controllers) is netCDF3 with 64-bit offsets, written with
scipy, first beside its destination and then moved into place, so that a reader never
sees a half-written file and a killed writer leaves the old file as it was.
"""

from __future__ import annotations

import os
from pathlib import Path

import xarray as xr

__all__ = ["write_netcdf_atomically"]


def write_netcdf_atomically(ds: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Write ``ds`` beside ``path`` and move it into place: never a half-written file.

    The partial file ``.<name>.<process id>.partial`` in the same folder is renamed onto
    ``path`` once complete (an atomic replacement on one file system), and removed if
    writing fails.

    Parameters
    ----------
    ds : xarray.Dataset
        The data; netCDF3 has no complex type, so complex variables must be split first.
    path : str or Path
        The netCDF file to write; its folder must exist.

    Returns
    -------
    Path
        The written file.
    """
    path = Path(path)
    partial = path.with_name(f".{path.name}.{os.getpid()}.partial")
    try:
        ds.to_netcdf(partial, engine="scipy", format="NETCDF3_64BIT")
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)
    return path
