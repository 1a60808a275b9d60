"""Hydrostatic tables of a hull over draughts (the ``striptheory hydrostatics`` command).

One row per draught: the particulars of geometry.hydrostatics.Hydrostatics at that draught and
trim, in the units of ``COLUMNS`` (m from the AP / above the base, t, m^2, m^3); with a KG the
metacentric heights GM_T = KM_T - KG and GM_L = KM_L - KG.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Sequence

import numpy as np

from striptheory.errors import InputError

#: column name -> (Hydrostatics attribute, scale to the column's unit)
COLUMNS = {
    "draught_m": ("draught", 1.0), "trim_m": ("trim", 1.0), "draught_ap_m": ("draught_ap", 1.0),
    "draught_fp_m": ("draught_fp", 1.0), "volume_m3": ("volume", 1.0), "displacement_t": ("displacement", 1e-3),
    "lcb_m": ("lcb", 1.0), "kb_m": ("kb", 1.0), "waterplane_area_m2": ("waterplane_area", 1.0),
    "lcf_m": ("lcf", 1.0), "bm_t_m": ("bm_t", 1.0), "bm_l_m": ("bm_l", 1.0), "km_t_m": ("kmt", 1.0),
    "km_l_m": ("kml", 1.0), "cb": ("cb", 1.0), "cp": ("cp", 1.0), "cm": ("cm", 1.0), "cw": ("cw", 1.0),
    "beam_waterline_m": ("beam_waterline", 1.0), "length_waterline_m": ("length_waterline", 1.0),
    "wetted_surface_m2": ("wetted_surface", 1.0), "kg_m": ("kg", 1.0), "gm_t_m": ("gm_t", 1.0),
    "gm_l_m": ("gm_l", 1.0),
}


def hydrostatics_rows(hull, draughts: Sequence[float], *, trim: float = 0.0, kg: float | None = None,
                      rho: float = 1025.0, g: float = 9.81) -> list[dict]:
    """Rows {column: value} (``COLUMNS``) of ``hull`` at each of ``draughts`` (m) and ``trim`` (m
    by the stern); the KG columns only with ``kg`` (m above base)."""
    draughts = np.atleast_1d(np.asarray(draughts, dtype=float))
    if draughts.size == 0 or not np.all(np.isfinite(draughts)) or np.any(draughts <= 0):
        raise InputError(f"hydrostatics: draughts {draughts.tolist()}: expected draughts > 0 m")
    rows = []
    for t in draughts:
        try:
            hs = hull.hydrostatics(float(t), float(trim), rho=rho, g=g, kg=kg)
        except InputError as exc:
            raise InputError(f"hydrostatics of {hull.name} at draught {t:g} m, trim {trim:g} m: {exc}") from None
        row = {}
        for column, (name, scale) in COLUMNS.items():
            value = getattr(hs, name)
            if value is not None:
                row[column] = float(value) * scale
        rows.append(row)
    return rows


def format_hydrostatics(rows: Sequence[dict], name: str = "hull") -> str:
    """One draught: a column of name, value lines; several: a table with one row per draught."""
    if len(rows) == 1:
        width = max(len(k) for k in rows[0])
        return "\n".join([f"{name}: hydrostatics"] + [f"  {k.ljust(width)}  {v:.6g}" for k, v in rows[0].items()])
    names = list(rows[0])
    cells = [names] + [[f"{row[n]:.5g}" for n in names] for row in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(names))]
    return "\n".join([f"{name}: hydrostatics"] + ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells])


def write_hydrostatics_csv(rows: Sequence[dict], path) -> Path:
    """The rows as CSV (one header line; full precision)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows([{k: repr(v) for k, v in row.items()} for row in rows])
    return path
