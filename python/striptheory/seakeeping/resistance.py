"""Mean added resistance in irregular seas and the added power.

A regular-wave added resistance R(omega) per unit wave amplitude squared (N/m^2, from
striptheory.hydro.added_resistance or workflow.added_resistance) gives, linearly superposed over
the components of a sea (each of amplitude^2 = 2 S(omega) d omega),

    R_mean = 2 int_0^inf R(omega) S(omega) d omega                    (long-crested, per direction)
    R_mean = sum_j w_j R_mean(mu_j)                                    (short-crested, cos^n weights)

integrated over the WAVE frequency (trapezoid on the sorted grid; the grid must cover the
spectrum). Short-crested seas use the solved directions and their mirror images (a symmetric ship
has R(-mu) = R(mu); seakeeping.directions). In a scatter diagram R_mean is Hs^2 times its value in
the unit (Hs = 1 m) spectrum of each period. The added power at the propulsive efficiency eta_D
(delivered power, W) is P = R_mean U / eta_D.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from striptheory.errors import InputError
from striptheory.hydro.strip import trapezoid_weights
from striptheory.seakeeping.directions import direction_set, spreading_matrix
from striptheory.seakeeping.scatter import ScatterDiagram, SpectrumFamily


def _prepared(resistance: xr.DataArray, spreading):
    if not isinstance(resistance, xr.DataArray) or set(resistance.dims) != {"speed", "wave_direction", "omega"}:
        raise InputError("mean added resistance: expected a DataArray over (speed, wave_direction, omega) in N/m^2, "
                         "e.g. case_added_resistance(...)['added_resistance']")
    r = resistance.transpose("speed", "wave_direction", "omega").sortby("omega")
    omega = r["omega"].values
    if omega.size < 2:
        raise InputError("mean added resistance: irregular seas need at least two wave frequencies")
    solved = r["wave_direction"].values
    dirs = direction_set(solved, mirror=spreading is not None)
    W = spreading_matrix(solved, dirs, spreading)
    return r, omega, r.values[:, dirs.source], W


def mean_added_resistance(resistance: xr.DataArray, spectrum, *, spreading: float | None = None) -> xr.DataArray:
    """Mean added resistance (N) in the sea of ``spectrum`` (a Spectrum, or callable S(omega) in
    m^2 s/rad), per speed and (mean) wave direction; ``spreading`` the cos^n exponent of a
    short-crested sea (None: long-crested).

    ``resistance``: the regular-wave added resistance (speed, wave_direction, omega), N per m^2 of
    wave amplitude squared (workflow.added_resistance). Returns a DataArray (speed,
    wave_direction) in N."""
    r, omega, values, W = _prepared(resistance, spreading)
    s = np.asarray(spectrum(omega), dtype=float)
    per_direction = 2.0 * np.trapezoid(values * s, omega, axis=-1)
    mean = np.einsum("md,sd->sm", W, per_direction)
    return xr.DataArray(mean, dims=("speed", "wave_direction"),
                        coords={"speed": r["speed"].values, "wave_direction": r["wave_direction"].values},
                        attrs={"units": "N", "long_name": "mean added resistance in irregular seas",
                               "spreading": "long-crested" if spreading is None else f"cos^{spreading:g}"})


def scatter_added_resistance(resistance: xr.DataArray, scatter: ScatterDiagram, *, spectrum: SpectrumFamily | None = None,
                             spreading: float | None = 2.0) -> xr.Dataset:
    """Mean added resistance (N) in every sea state of a scatter diagram, (speed, wave_direction,
    hs, period), and its long-term mean over the diagram (speed, wave_direction)."""
    r, omega, values, W = _prepared(resistance, spreading)
    family = spectrum or SpectrumFamily(scatter.spectrum)
    unit = family.unit_spectra(omega, scatter.peak_periods(family))          # (period, omega)
    weights = trapezoid_weights(omega)
    per_unit = 2.0 * np.einsum("sdw,tw->sdt", values * weights, unit)        # Hs = 1 m
    per_unit = np.einsum("md,sdt->smt", W, per_unit)
    cells = per_unit[:, :, None, :] * scatter.hs[None, None, :, None] ** 2
    coords = {"speed": r["speed"].values, "wave_direction": r["wave_direction"].values, "hs": scatter.hs,
              "period": scatter.period}
    return xr.Dataset(
        {"mean_added_resistance": (("speed", "wave_direction", "hs", "period"), cells, {"units": "N"}),
         "long_term_mean": (("speed", "wave_direction"), np.einsum("sdht,ht->sd", cells, scatter.probability),
                            {"units": "N", "long_name": "mean over the scatter diagram"})},
        coords=coords, attrs={"scatter": scatter.name, "period_kind": scatter.period_kind})


def added_power(mean_resistance, speed, propulsive_efficiency: float):
    """Added delivered power (W) R U / eta_D.

    Parameters: ``mean_resistance`` the mean added resistance R (N; a DataArray over speed keeps
    its own speeds when ``speed`` is None), ``speed`` U (m/s, or None: the DataArray's ``speed``),
    ``propulsive_efficiency`` eta_D (0 < eta_D <= 1). Returns the power in W, shaped as R."""
    eta = float(propulsive_efficiency)
    if not 0.0 < eta <= 1.0:
        raise InputError(f"propulsive efficiency = {propulsive_efficiency!r}: expected 0 < eta_D <= 1")
    if isinstance(mean_resistance, xr.DataArray) and "speed" in mean_resistance.dims and speed is None:
        speed = mean_resistance["speed"]
    power = mean_resistance * speed / eta
    if isinstance(power, xr.DataArray):
        power.attrs = {"units": "W", "long_name": f"added power at propulsive efficiency {eta:g}"}
    return power
