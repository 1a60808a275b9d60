"""The case-level operability: a case file's ``[operability]`` table (criteria, scatter diagram,
spectrum, spreading, points) validated, and the operability table of its motions
(striptheory.seakeeping.operability) with the case's own freeboards.

    [operability]
    scatter = "iacs34"              # shipped IACS Rec. 34 North Atlantic, or a CSV file (relative to the case)
    spectrum = "bretschneider"      # or "jonswap" (with gamma = 3.3); default: the scatter diagram's own
    spreading = 2                   # cos^n exponent, or "long-crested"
    default_criteria = "nordforsk1987"   # the default set, or "none" (only the [[operability.criteria]])
    relative_motion = "kinematic"   # or "full" (incident, diffracted and radiated waves; solves the waterline)
    freeboard = "static"            # or "michell": the steady wave of the ship lowers the freeboard at speed
    [operability.points]            # the default set's points, by role -> [[points]] names
    bow = "FP deck"
    bridge = "bridge"
    [[operability.criteria]]        # more criteria (seakeeping.criteria.criterion_from_table)
    name = "crane vertical acceleration"
    quantity = "vertical_acceleration"
    point = "crane"
    limit = 0.1
    unit = "g"

docs/operability.md describes the methods, defaults and provenance.
"""

from __future__ import annotations

import tomllib
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from striptheory.errors import InputError
from striptheory.seakeeping.criteria import ROLES, criterion_from_table, nordforsk_1987
from striptheory.seakeeping.events import effective_freeboard
from striptheory.seakeeping.operability import RELATIVE_QUANTITIES, operability
from striptheory.seakeeping.scatter import ScatterDiagram, SpectrumFamily, iacs_north_atlantic, read_scatter_csv
from striptheory.workflow.solve import solve, solve_relative

KEYS = {"scatter", "spectrum", "gamma", "spreading", "default_criteria", "criteria", "relative_motion", "freeboard",
        "points"}
#: share of the diagram's probability allowed in periods whose spectra the frequency grid holds
#: less than 90 % of, before a warning
COVERAGE_WARNING = 0.01


@dataclass
class OperabilitySettings:
    """What ``case_operability`` computes (defaults: IACS Rec. 34, its Bretschneider spectrum,
    cos^2 spreading, NORDFORSK 1987 criteria for the given points, kinematic relative motion,
    static freeboard)."""

    criteria: list = field(default_factory=list)
    scatter: ScatterDiagram = field(default_factory=iacs_north_atlantic)
    spectrum: SpectrumFamily | None = None
    spreading: float | None = 2.0
    relative_motion: str = "kinematic"
    freeboard: str = "static"
    skipped: list = field(default_factory=list)


def read_operability_table(case) -> dict:
    """The case file's raw ``[operability]`` table ({} without one or without a file)."""
    if case.path is None:
        return {}
    data = tomllib.loads(Path(case.path).read_text())
    return data.get("operability", {})


def operability_settings(case, table: dict | None = None) -> OperabilitySettings:
    """Settings from ``table`` (the ``[operability]`` table as a dict), by default the case file's."""
    where = f"{case.path}: " if case.path else ""
    table = read_operability_table(case) if table is None else dict(table)
    if not isinstance(table, dict):
        raise InputError(f"{where}[operability]: expected a table")
    unknown = sorted(set(table) - KEYS)
    if unknown:
        raise InputError(f"{where}[operability] has unknown key(s) {unknown}; expected some of {sorted(KEYS)}")
    settings = OperabilitySettings()
    scatter = table.get("scatter", "iacs34")
    if scatter == "iacs34":
        settings.scatter = iacs_north_atlantic()
    elif isinstance(scatter, str) and scatter:
        base = Path(case.path).parent if case.path else Path(".")
        settings.scatter = read_scatter_csv(base / scatter)
    else:
        raise InputError(f"{where}[operability] scatter = {scatter!r}: expected 'iacs34' or a CSV file name")
    if "spectrum" in table or "gamma" in table:
        kind = table.get("spectrum", "jonswap" if "gamma" in table else settings.scatter.spectrum)
        gamma = table.get("gamma", 3.3)
        if isinstance(gamma, bool) or not isinstance(gamma, (int, float)):
            raise InputError(f"{where}[operability] gamma = {gamma!r}: expected a number >= 1")
        try:
            settings.spectrum = SpectrumFamily(kind, float(gamma))
        except InputError as exc:
            raise InputError(f"{where}[operability] {exc}") from None
    spreading = table.get("spreading", 2.0)
    if spreading == "long-crested":
        settings.spreading = None
    elif isinstance(spreading, (int, float)) and not isinstance(spreading, bool) and spreading > 0:
        settings.spreading = float(spreading)
    else:
        raise InputError(f"{where}[operability] spreading = {spreading!r}: expected a cos^n exponent > 0 or 'long-crested'")
    for key, allowed in (("relative_motion", ("kinematic", "full")), ("freeboard", ("static", "michell"))):
        value = table.get(key, allowed[0])
        if value not in allowed:
            raise InputError(f"{where}[operability] {key} = {value!r}: expected one of {allowed}")
        setattr(settings, key, value)
    roles = table.get("points", {})
    if not isinstance(roles, dict) or not all(isinstance(v, str) for v in roles.values()):
        raise InputError(f"{where}[operability.points]: expected a table of role = \"point name\" ({', '.join(ROLES)})")
    names = {p.name for p in case.points}
    missing = sorted(v for v in roles.values() if v not in names)
    if missing:
        raise InputError(f"{where}[operability.points] name(s) {missing} are not among the case's [[points]] {sorted(names)}")
    criteria = table.get("default_criteria", "nordforsk1987")
    extra = table.get("criteria", [])
    if not isinstance(extra, list):
        raise InputError(f"{where}[operability] criteria = {extra!r}: expected [[operability.criteria]] tables")
    if criteria == "nordforsk1987":
        try:
            settings.criteria, settings.skipped = nordforsk_1987(case.hull.length, roles, g=case.g)
        except InputError as exc:
            raise InputError(f"{where}{exc}") from None
    elif criteria != "none":
        raise InputError(f"{where}[operability] default_criteria = {criteria!r}: expected 'nordforsk1987' or 'none'")
    settings.criteria += [criterion_from_table(t, where) for t in extra]
    for c in settings.criteria:
        if c.point and c.point not in names:
            raise InputError(f"{where}criterion {c.name!r}: point {c.point!r} is not among the case's [[points]] "
                             f"{sorted(names)}")
    if not settings.criteria:
        raise InputError(f"{where}[operability]: no criteria (give [operability.points] for the default set, or "
                         "[[operability.criteria]])")
    return settings


def case_levels(case, criteria, speeds, *, freeboard: str = "static") -> dict:
    """{point: (speed,) m} of the relative-motion criteria's points: height above the local calm
    waterline (hull frame; trim included), less the steady wave with ``freeboard = "michell"``."""
    wanted = {c.point for c in criteria if c.quantity in RELATIVE_QUANTITIES}
    points = [p for p in case.points if p.name in wanted]
    if not points:
        return {}
    ds = effective_freeboard(case.hull, case.draught, points, speeds, trim=case.trim,
                             steady_wave="michell" if freeboard == "michell" else None, g=case.g)
    return {str(n): ds["effective_freeboard"].sel(point=n).values for n in ds["point"].values}


def case_operability(case, motions: xr.Dataset | None = None, *, settings: OperabilitySettings | None = None,
                     relative: xr.Dataset | None = None, progress=None) -> xr.Dataset:
    """The operability table of a Case ``case`` (seakeeping.operability.operability): its motions (solved
    when None, with ``progress`` as in ``solve``), the settings of its ``[operability]`` table (or
    ``settings``), the freeboards of its points, and the full relative motion when the settings ask
    for it (``relative``: a solve_relative result, computed when None).

    Returns the operability dataset over (speed, wave_direction, criterion, hs, period)."""
    settings = settings or operability_settings(case)
    if motions is None:
        motions = solve(case, progress=progress)
    full = None
    if settings.relative_motion == "full":
        relative = relative if relative is not None else solve_relative(case, motions)
        full = relative["relative_motion"]
    levels = case_levels(case, settings.criteria, motions["speed"].values, freeboard=settings.freeboard)
    ds = operability(motions, settings.criteria, settings.scatter, spectrum=settings.spectrum,
                     spreading=settings.spreading, levels=levels, relative=full, length=case.hull.length, g=case.g)
    short = (ds["spectrum_coverage"] < 0.9).values
    lost = float(ds["probability"].values[:, short].sum())
    if lost > COVERAGE_WARNING:
        periods = ds["period"].values[short]
        warnings.warn(f"{case.path or 'case'}: the wave frequencies {motions['omega'].values.min():.3g}-"
                      f"{motions['omega'].values.max():.3g} rad/s hold less than 90 % of the spectra of periods "
                      f"{np.round(periods, 2).tolist()} s ({100 * lost:.1f} % of the diagram): their responses are low",
                      stacklevel=2)
    ds.attrs.update(case=str(case.path) if case.path else "", hull=getattr(case.hull, "name", "hull"),
                    skipped_criteria="; ".join(settings.skipped), freeboard=settings.freeboard)
    return ds


def operability_table(ds: xr.Dataset) -> list[dict]:
    """Rows (speed, Froude number, wave direction, per-criterion and all-criteria operability in per
    cent) for printing and CSV."""
    rows = []
    for s, U in enumerate(ds["speed"].values):
        for d, mu in enumerate(ds["wave_direction"].values):
            row = {"speed_m_s": float(U), "wave_direction_deg": float(mu)}
            if "froude_number" in ds.coords:
                row["froude_number"] = float(ds["froude_number"].values[s])
            for c, name in enumerate(ds["criterion"].values):
                row[str(name)] = float(ds["operability"].values[s, d, c])
            row["all criteria"] = float(ds["operability_all"].values[s, d])
            rows.append(row)
    return rows

