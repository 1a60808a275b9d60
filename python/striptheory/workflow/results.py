"""Results files: write a solve() dataset to NetCDF and read it back unchanged.

NetCDF has no complex type. Every complex variable (or coordinate) is stored as a real one with a
trailing dimension ``complex`` = ("re", "im") and the attribute ``complex_encoding =
"trailing_re_im"`` (the same layout Capytaine uses for its NetCDF files), and ``read_results``
rebuilds the complex array. Attributes that NetCDF cannot store (bool, None, dict) are written as
int, "" and str; the dataset's conventions travel in its global attributes.

Why not netCDF4's native complex numbers (``auto_complex=True``, a compound type {r, i})? A compound
type is NetCDF-4 enhanced-model only: netCDF-C tools (ncdump prints it, nco and CDO refuse it),
Fortran and MATLAB readers, and Capytaine's own ``merge_complex_values`` expect real arrays, so the
split layout stays the one written. ``read_results`` reads both: files with native complex
variables (written by netCDF4 >= 1.7 with auto_complex, e.g. by another tool) come back complex
too (tests/test_motions_results.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from striptheory.errors import InputError

COMPLEX_DIM = "complex"
COMPLEX_FLAG = "complex_encoding"
COMPLEX_SCHEME = "trailing_re_im"


def _storable(value):
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if value is None:
        return ""
    if isinstance(value, (dict, list, tuple)) and not (
        isinstance(value, (list, tuple)) and all(isinstance(v, (int, float)) for v in value)
    ):
        return str(value)
    return value


def _split(var: xr.Variable) -> xr.Variable:
    stacked = np.stack([var.values.real, var.values.imag], axis=-1)
    return xr.Variable(var.dims + (COMPLEX_DIM,), stacked, attrs={**var.attrs, COMPLEX_FLAG: COMPLEX_SCHEME})


def encode_complex(ds: xr.Dataset) -> xr.Dataset:
    """A copy of ``ds`` with complex variables and coordinates split along a ``complex`` dim."""
    # (the variables themselves, not ds[name]: each DataArray would be built with all its coordinates)
    out = ds.copy()
    for name in list(out.coords):
        if np.iscomplexobj(out.variables[name]):
            out = out.drop_vars(name).assign_coords({name: _split(out.variables[name])})
    # the data variables in one assignment (one by one, each would re-align the dataset)
    split = {name: _split(out.variables[name]) for name in out.data_vars if np.iscomplexobj(out.variables[name])}
    if split:
        out = out.assign(split)
    if any(COMPLEX_DIM in v.dims for v in out.variables.values()):
        out = out.assign_coords({COMPLEX_DIM: ["re", "im"]})
    out.attrs = {k: _storable(v) for k, v in out.attrs.items()}
    for var in out.variables.values():
        var.attrs = {k: _storable(v) for k, v in var.attrs.items()}
    return out


def decode_complex(ds: xr.Dataset) -> xr.Dataset:
    """Inverse of ``encode_complex``."""
    out = ds.copy()
    for name in list(out.variables):
        if out[name].attrs.get(COMPLEX_FLAG) == COMPLEX_SCHEME:
            da = out[name]
            values = da.sel({COMPLEX_DIM: "re"}).values + 1j * da.sel({COMPLEX_DIM: "im"}).values
            attrs = {k: v for k, v in da.attrs.items() if k != COMPLEX_FLAG}
            dims = tuple(d for d in da.dims if d != COMPLEX_DIM)
            new = xr.DataArray(values, dims=dims, attrs=attrs)
            if name in out.coords:
                out = out.drop_vars(name).assign_coords({name: new})
            else:
                out[name] = new
    if COMPLEX_DIM in out.dims and not any(COMPLEX_DIM in out[v].dims for v in out.data_vars):
        out = out.drop_dims(COMPLEX_DIM, errors="ignore")
    if COMPLEX_DIM in out.coords:
        out = out.drop_vars(COMPLEX_DIM)
    return out


def write_results(ds: xr.Dataset, path) -> Path:
    """Write a results dataset ``ds`` to NetCDF-4 at ``path`` (a .nc name; complex split as
    documented above). Returns the path."""
    path = Path(path)
    if path.suffix.lower() not in (".nc", ".nc4", ".netcdf"):
        raise InputError(f"{path}: results are written as NetCDF; expected a .nc file name")
    encode_complex(ds).to_netcdf(path, engine="netcdf4")
    return path


def read_results(path) -> xr.Dataset:
    """Read a results file written by ``write_results`` (complex variables restored), or one with
    native complex variables (module docstring).

    Parameters
    ----------
    path : str or Path
        The NetCDF file.

    Returns
    -------
    xarray.Dataset
        The dataset as it was written, complex variables complex.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such results file")
    with xr.open_dataset(path, engine="netcdf4") as ds:
        loaded = ds.load()
    return decode_complex(_native_complex(loaded))


def _native_complex(ds: xr.Dataset) -> xr.Dataset:
    """Variables stored as netCDF4's native complex compound {r, i} (read as structured arrays)
    as complex arrays."""
    out = ds.copy()
    for name in list(out.variables):
        names = out[name].dtype.names
        if names and set(names) == {"r", "i"}:
            values = out[name].values
            complex_values = out[name].copy(data=values["r"] + 1j * values["i"])
            if name in out.coords:
                out = out.assign_coords({name: complex_values})
            else:
                out[name] = complex_values
    return out
