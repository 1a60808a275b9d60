"""Summary table of the figures designers compare, from results datasets (one per case).

One row per case, speed, wave direction and sea state, with the columns

    case, speed_m_s, froude_number, wave_direction_deg, sea_state, hs_m, tp_s,
    spectrum_outside_fraction                fraction of the sea's variance outside the computed
                                             wave frequencies (left out of every moment)
    T_heave_s, T_roll_s, T_pitch_s            undamped natural periods (results' natural_period)
    peak_heave_m_m, peak_roll_rad_rad, peak_pitch_rad_rad, and lambda/L at each peak
                                             (largest |rao| over the computed frequencies), and
    peak_<dof>_at_grid_end                   1 when that largest value is at the lowest or
                                             highest computed frequency: the grid's edge, not a peak
    sig_heave_m, sig_roll_deg, sig_pitch_deg significant amplitudes 2 sqrt(m0) in the sea state
    sig_acc_<point>_m_s2, sig_disp_<point>_m significant vertical acceleration / displacement
    wetness_<point>_per_h                    deck wettings per hour (points above the waterline)
    slamming_<point>_per_h                   bottom slams per hour, Ochi (points below it)
    roll_reduction                           fin benefit: 1 - sig_roll / sig_roll of the same case
                                             without fins (given by ``fin_baselines``)

Sea states are long-crested, heading = the row's wave direction, with a JONSWAP spectrum
(gamma = 1 is Bretschneider / ITTC). Moments are integrated over the results' own wave
frequencies (statistics.response_moments, trapezoid): the frequency grid of the cases must cover
the spectrum, or the values are low; a warning names the case, the sea state and the fraction of
the spectrum's variance outside the grid when it exceeds statistics.SPECTRUM_OUTSIDE_WARNING.

Relative motion for the rates: the results' ``relative_motion`` and ``relative_velocity`` when the
dataset holds them (batch with relative motion), otherwise the kinematic relative motion, the
point's vertical displacement minus the incident wave at the point (no swell-up). The column
``relative_motion`` says which. A point's freeboard (or draught) is its height above (depth below)
the calm waterline in the motion frame, the results' point_position z.

Units: SI, periods s, rotations rad per rad of wave slope for peak RAOs and degrees for significant
roll and pitch, rates per hour.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np
import xarray as xr

from striptheory.seakeeping import statistics
from striptheory.errors import InputError
from striptheory.geometry.formats import read_text
from striptheory.seakeeping.spectra import Jonswap


@dataclasses.dataclass(frozen=True)
class SeaState:
    """A long-crested sea: significant wave height ``hs`` (m), peak period ``tp`` (s), JONSWAP
    peak enhancement ``gamma`` (1 = Bretschneider)."""

    hs: float
    tp: float
    gamma: float = 1.0

    @property
    def label(self) -> str:
        return f"Hs{self.hs:g}_Tp{self.tp:g}" + ("" if self.gamma == 1.0 else f"_g{self.gamma:g}")

    def spectrum(self):
        return Jonswap(self.hs, self.tp, gamma=self.gamma)


def parse_sea_state(text: str) -> SeaState:
    """``"HS,TP"`` or ``"HS,TP,GAMMA"`` (m, s) as written on the command line."""
    parts = [p for p in str(text).replace(":", ",").split(",") if p.strip()]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) not in (2, 3) or not all(math.isfinite(v) and v > 0 for v in values):
        raise InputError(f"sea state {text!r}: expected HS,TP or HS,TP,GAMMA (m, s, -), all > 0")
    return SeaState(*values)


def largest_response(rao: np.ndarray, omega: np.ndarray) -> tuple[float, tuple, bool]:
    """``(amplitude, index, at_grid_end)`` of the largest |rao| (omega on the last axis, any other
    axes before it): at_grid_end when it lies at the lowest or highest computed frequency, where
    it is the edge of the grid (the response may still grow beyond it), not a resonance peak."""
    amplitude = np.abs(rao)
    index = np.unravel_index(int(np.argmax(amplitude)), amplitude.shape)
    at_end = float(omega[index[-1]]) in (float(np.min(omega)), float(np.max(omega)))
    return float(amplitude[index]), index, at_end


def _peak(rao: np.ndarray, omega: np.ndarray, wavelength_ratio: np.ndarray) -> tuple[float, float, bool]:
    value, (i,), at_end = largest_response(rao, omega)
    return value, float(wavelength_ratio[i]), at_end


def _moments(response: np.ndarray, spectrum, omega, omega_e):
    return statistics.response_moments(response, spectrum, omega, omega_e=omega_e)


def summarise_case(name: str, ds: xr.Dataset, sea_states: Sequence[SeaState],
                   points: Sequence[str] | None = None) -> list[dict]:
    """Rows of the summary for one results dataset (module docstring). ``points``: names of the
    results' points to report (default all)."""
    for needed in ("rao", "natural_period", "omega_e", "wavelength"):
        if needed not in ds.variables:
            raise InputError(f"{name}: results lack {needed!r}; expected a striptheory.solve dataset")
    if not sea_states:
        raise InputError("summary: give at least one sea state (HS,TP)")
    length = float(ds.attrs.get("length", np.nan))
    g = float(ds.attrs.get("g", 9.81))
    omega = ds["omega"].values
    if omega.size < 2:
        raise InputError(f"{name}: results have {omega.size} wave frequency; sea-state statistics need several")
    order = np.argsort(omega)
    omega = omega[order]
    ratio = ds["wavelength"].values[order] / length
    has_points = "point" in ds.dims
    all_points = list(ds["point"].values) if has_points else []
    chosen = list(points) if points is not None else all_points
    unknown = [p for p in chosen if p not in all_points]
    if unknown:
        raise InputError(f"{name}: no point(s) {unknown} in the results; they have {all_points}")
    relative_kind = "computed" if "relative_motion" in ds.variables else "kinematic"
    outside_by_sea = {sea: statistics.warn_spectrum_outside(sea.spectrum(), omega, f"{name}, sea state "
                                                            f"{sea.label}: ", stacklevel=2)
                      for sea in dict.fromkeys(sea_states)}
    rows = []
    for s, speed in enumerate(ds["speed"].values):
        for d, direction in enumerate(ds["wave_direction"].values):
            at = ds.isel(speed=s, wave_direction=d, omega=order)
            we = at["omega_e"].values
            rao = at["rao"]
            base = {"case": name, "roll_damping": str(ds.attrs.get("roll_damping", "unknown")), "speed_m_s": float(speed),
                    "froude_number": float(ds["froude_number"].values[s]) if "froude_number" in ds else float("nan"),
                    "wave_direction_deg": float(direction)}
            periods = {f"T_{dof}_s": float(ds["natural_period"].isel(speed=s).sel(dof=dof))
                       for dof in ("heave", "roll", "pitch")}
            peaks = {}
            for dof, unit in (("heave", "m_m"), ("roll", "rad_rad"), ("pitch", "rad_rad")):
                value, at_ratio, at_end = _peak(rao.sel(dof=dof).values, omega, ratio)
                peaks[f"peak_{dof}_{unit}"] = value
                peaks[f"peak_{dof}_lambda_L"] = at_ratio
                peaks[f"peak_{dof}_at_grid_end"] = int(at_end)  # 0/1: survives the CSV
            eta = at["rao_per_amplitude"] if "rao_per_amplitude" in at else None
            for sea in sea_states:
                outside = outside_by_sea[sea]
                spectrum = sea.spectrum()(omega)  # sampled: its coverage was checked (and warned) above
                row = {**base, "sea_state": sea.label, "hs_m": sea.hs, "tp_s": sea.tp,
                       "spectrum_outside_fraction": outside, **periods, **peaks}
                if eta is not None:
                    for dof, scale, key in (("heave", 1.0, "sig_heave_m"), ("roll", 180 / np.pi, "sig_roll_deg"),
                                            ("pitch", 180 / np.pi, "sig_pitch_deg")):
                        m = _moments(eta.sel(dof=dof).values * scale, spectrum, omega, we)
                        row[key] = float(m.significant_amplitude)
                for point in chosen:
                    row.update(_point_columns(at, point, spectrum, omega, we, length, g))
                if chosen:
                    row["relative_motion"] = relative_kind
                rows.append(row)
    return rows


def _point_columns(at: xr.Dataset, point: str, spectrum, omega, we, length, g) -> dict:
    out = {}
    p = at.sel(point=point)
    if "point_displacement" in at:
        disp = p["point_displacement"].sel(axis="z").values
        m = _moments(disp, spectrum, omega, we)
        out[f"sig_disp_{point}_m"] = float(m.significant_amplitude)
        # acceleration = -omega_e^2 x displacement: its variance is m4 of the displacement
        out[f"sig_acc_{point}_m_s2"] = float(2.0 * np.sqrt(m.m4))
    position = at["point_position"].sel(point=point).values if "point_position" in at else None
    if position is None:
        return out
    x, y, z = (float(v) for v in position)
    if "relative_motion" in at:
        relative = p["relative_motion"].values
    elif "point_displacement" in at:
        k = at["wave_number"].values
        mu = np.radians(float(at["wave_direction"].values))
        relative = p["point_displacement"].sel(axis="z").values - np.exp(-1j * k * (x * np.cos(mu) + y * np.sin(mu)))
    else:
        return out
    m = _moments(relative, spectrum, omega, we)
    if z >= 0.0:
        out[f"wetness_{point}_per_h"] = float(statistics.deck_wetness_rate(z, m.m0, m.m2))
    else:
        out[f"slamming_{point}_per_h"] = float(statistics.bottom_slamming_rate(-z, m.m0, m.m2, length, g))
    return out


def add_fin_benefit(rows: list[dict], fin_baselines: Mapping[str, str]) -> list[dict]:
    """Fill ``roll_reduction`` = 1 - sig_roll(case) / sig_roll(baseline) for each case with fins
    named in ``fin_baselines`` {case: the same case without fins}, matching speed, wave direction
    and sea state."""
    index = {(r["case"], r["speed_m_s"], r["wave_direction_deg"], r["sea_state"]): r for r in rows}
    for case, baseline in fin_baselines.items():
        found = False
        for key, row in index.items():
            if key[0] != case:
                continue
            other = index.get((baseline,) + key[1:])
            if other is None:
                raise InputError(f"fin benefit: baseline {baseline!r} has no row for {case!r} at "
                                 f"speed {key[1]:g} m/s, direction {key[2]:g} deg, {key[3]}")
            found = True
            reference = other.get("sig_roll_deg", float("nan"))
            row["roll_reduction"] = 1.0 - row.get("sig_roll_deg", float("nan")) / reference if reference > 0 else float("nan")
        if not found:
            raise InputError(f"fin benefit: no case {case!r} in the summary")
    return rows


def summarise(results: Mapping[str, xr.Dataset] | Iterable[str | Path], sea_states: Sequence[SeaState],
              points: Sequence[str] | None = None, fin_baselines: Mapping[str, str] | None = None,
              sort_by: str | None = None, descending: bool = False) -> list[dict]:
    """Rows for many cases: ``results`` maps names to datasets, or lists results files (named
    after their stem). Missing points are skipped per case only when ``points`` is None."""
    if not isinstance(results, Mapping):
        from striptheory.workflow.results import read_results

        results = {Path(p).stem: read_results(p) for p in results}
    rows = []
    for name, ds in results.items():
        rows += summarise_case(name, ds, sea_states, points)
    if fin_baselines:
        add_fin_benefit(rows, fin_baselines)
    if sort_by is not None:
        rows = sort_rows(rows, sort_by, descending)
    return rows


def columns_of(rows: Sequence[dict]) -> list[str]:
    """All column names in first-seen order."""
    return list(dict.fromkeys(key for row in rows for key in row))


def sort_rows(rows: Sequence[dict], column: str, descending: bool = False) -> list[dict]:
    """Rows sorted by ``column`` (numbers numerically, text alphabetically; rows without the value
    or with NaN last)."""
    names = columns_of(rows)
    if column not in names:
        raise InputError(f"summary: no column {column!r}; expected one of {names}")

    def key(row):
        value = row.get(column)
        missing = value is None or (isinstance(value, float) and math.isnan(value))
        if missing:
            return (1, 0, "")
        if isinstance(value, (int, float)):
            return (0, -value if descending else value, "")
        return (0, 0, value)

    ordered = sorted(rows, key=key)
    if descending and any(isinstance(r.get(column), str) for r in rows):
        present = [r for r in ordered if key(r)[0] == 0][::-1]
        ordered = present + [r for r in ordered if key(r)[0] == 1]
    return ordered


def write_csv(rows: Sequence[dict], path: str | Path) -> Path:
    """The summary as CSV (one header line, empty cells where a case has no such column)."""
    path = Path(path)
    names = columns_of(rows)
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=names, restval="")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    return path


def read_csv(path: str | Path) -> list[dict]:
    """A summary CSV back as rows (numbers as float, empty cells left out)."""
    rows = []
    for raw in csv.DictReader(io.StringIO(read_text(path, "summary table"), newline="")):
        row = {}
        for k, v in raw.items():
            if v == "":
                continue
            try:
                row[k] = float(v)
            except ValueError:
                row[k] = v
        rows.append(row)
    return rows


#: Event rates (per hour) below this are printed as "< 1e-06": a Rayleigh exceedance far out in the
#: tail (3.752e-221 per hour) has no meaning beyond "practically never".
RATE_FLOOR = 1e-6
#: Other magnitudes below this (round-off, e.g. roll in head seas) are printed as 0.
NEGLIGIBLE = 1e-9


def format_cell(column: str, value, digits: int = 4) -> str:
    """One printed value: rates (``*_per_h``) below RATE_FLOOR as "< 1e-06", other numbers below
    NEGLIGIBLE in magnitude as 0, the rest to ``digits`` significant digits."""
    if value is None:
        return ""
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if column.endswith("_per_h") and abs(value) < RATE_FLOOR:
            return f"< {RATE_FLOOR:g}"
        if abs(value) < NEGLIGIBLE:
            return "0"
        return f"{value:.{digits}g}"
    return str(value)


def format_table(rows: Sequence[dict], columns: Sequence[str] | None = None, digits: int = 4) -> str:
    """A plain-text table with aligned columns (numbers to ``digits`` significant digits; rates
    below RATE_FLOOR per hour and magnitudes below NEGLIGIBLE as in ``format_cell``). The CSV
    (``write_csv``) keeps every value at full precision."""
    names = list(columns) if columns is not None else columns_of(rows)
    table = [names] + [[format_cell(n, row.get(n), digits) for n in names] for row in rows]
    widths = [max(len(r[i]) for r in table) for i in range(len(names))]
    lines = ["  ".join(v.rjust(w) for v, w in zip(r, widths)) for r in table]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)
