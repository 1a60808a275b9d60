"""Wave scatter diagrams: the long-term probability of sea states (Hs, period) and the spectrum
family that turns each cell into a wave spectrum.

A ``ScatterDiagram`` holds bin centres ``hs`` (m) and ``period`` (s, of kind "tz", "tp" or "t1")
and the probability of each cell (hs, period), summing to 1. Shipped: IACS Recommendation No. 34
(North Atlantic, ``iacs_north_atlantic``); user tables from CSV (``read_scatter_csv``):

    # comment lines start with '#'
    hs_m/tz_s, 1.5, 2.5, 3.5, ...      <- first cell names the period kind: tz, tp or t1
    0.5, 0, 0, 1.3, ...                <- Hs bin centre (m), then counts or probabilities
    1.5, ...

Counts are normalised to probabilities. Every error names the file, the row and column, the value
and what was expected.

A cell's spectrum: ``SpectrumFamily`` (Bretschneider / ITTC two-parameter, the IACS Rec. 34
choice, or JONSWAP with peak enhancement gamma), scaled so that Hs = 1 m: every response variance
in a sea of height Hs is Hs^2 times that in the unit sea, which is what makes a whole diagram
cost one matrix product (striptheory.seakeeping.operability).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from striptheory.errors import InputError
from striptheory.seakeeping.spectra import TZ_OVER_TP, T1_OVER_TP, Bretschneider, Jonswap

PERIOD_KINDS = ("tz", "tp", "t1")

# IACS Recommendation No. 34, "Standard wave data" (Rev. 1, June 2000, Corr. Nov. 2001), Table 1:
# North Atlantic (Global Wave Statistics areas 8, 9, 15 and 16), occurrences per 100 000
# observations, Hs bins of 1 m (centres 0.5 .. 16.5 m) by zero up-crossing period Tz bins of 1 s
# (centres 1.5 .. 18.5 s). The Recommendation prescribes the Pierson-Moskowitz (Bretschneider in
# Tz) spectrum with cos^2 spreading. Entered by hand from the published table (no copy of it was
# reachable while writing this); checks (tests/test_scatter.py): every row and column sum rounds
# to the totals printed in the Recommendation (3050, 22575, ... and 0, 0, 1, 165, 2091, ...), and
# the whole table sums to 100 000.0.
IACS34_TZ = tuple(np.arange(1.5, 18.6, 1.0))
IACS34_HS = tuple(np.arange(0.5, 16.6, 1.0))
IACS34_OCCURRENCES = (
    (0.0, 0.0, 1.3, 133.7, 865.6, 1186.0, 634.2, 186.3, 36.9, 5.6, 0.7, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (0.0, 0.0, 0.0, 29.3, 986.0, 4976.0, 7738.0, 5569.7, 2375.7, 703.5, 160.7, 30.5, 5.1, 0.8, 0.1, 0.0, 0.0, 0.0),
    (0.0, 0.0, 0.0, 2.2, 197.5, 2158.8, 6230.0, 7449.5, 4860.4, 2066.0, 644.5, 160.2, 33.7, 6.3, 1.1, 0.2, 0.0, 0.0),
    (0.0, 0.0, 0.0, 0.2, 34.9, 695.5, 3226.5, 5675.0, 5099.1, 2838.0, 1114.1, 337.7, 84.3, 18.2, 3.5, 0.6, 0.1, 0.0),
    (0.0, 0.0, 0.0, 0.0, 6.0, 196.1, 1354.3, 3288.5, 3857.5, 2685.5, 1275.2, 455.1, 130.9, 31.9, 6.9, 1.3, 0.2, 0.0),
    (0.0, 0.0, 0.0, 0.0, 1.0, 51.0, 498.4, 1602.9, 2372.7, 2008.3, 1126.0, 463.6, 150.9, 41.0, 9.7, 2.1, 0.4, 0.1),
    (0.0, 0.0, 0.0, 0.0, 0.2, 12.6, 167.0, 690.3, 1257.9, 1268.6, 825.9, 386.8, 140.8, 42.2, 10.9, 2.5, 0.5, 0.1),
    (0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 52.1, 270.1, 594.4, 703.2, 524.9, 276.7, 111.7, 36.7, 10.2, 2.5, 0.6, 0.1),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.7, 15.4, 97.9, 255.9, 350.6, 296.9, 174.6, 77.6, 27.7, 8.4, 2.2, 0.5, 0.1),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.2, 4.3, 33.2, 101.9, 159.9, 152.2, 99.2, 48.3, 18.7, 6.1, 1.7, 0.4, 0.1),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.2, 10.7, 37.9, 67.5, 71.7, 51.5, 27.3, 11.4, 4.0, 1.2, 0.3, 0.1),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 3.3, 13.3, 26.6, 31.4, 24.7, 14.2, 6.4, 2.4, 0.7, 0.2, 0.1),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 1.0, 4.4, 9.9, 12.8, 11.0, 6.8, 3.3, 1.3, 0.4, 0.1, 0.0),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 1.4, 3.5, 5.0, 4.6, 3.1, 1.6, 0.7, 0.2, 0.1, 0.0),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.4, 1.2, 1.8, 1.8, 1.3, 0.7, 0.3, 0.1, 0.0, 0.0),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.4, 0.6, 0.7, 0.5, 0.3, 0.1, 0.1, 0.0, 0.0),
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.2, 0.2, 0.2, 0.1, 0.1, 0.0, 0.0, 0.0),
)
#: the row (Hs) and column (Tz) totals printed in the Recommendation
IACS34_HS_TOTALS = (3050, 22575, 23810, 19128, 13289, 8328, 4806, 2586, 1309, 626, 285, 124, 51, 21, 8, 3, 1)
IACS34_TZ_TOTALS = (0, 0, 1, 165, 2091, 9280, 19922, 24879, 20870, 12898, 6245, 2479, 837, 247, 66, 16, 3, 1)


@dataclass(frozen=True)
class ScatterDiagram:
    """Probability of sea states: ``probability[i, j]`` for Hs bin centre ``hs[i]`` (m) and period
    bin centre ``period[j]`` (s) of kind ``period_kind`` ("tz", "tp" or "t1"); sums to 1."""

    hs: np.ndarray
    period: np.ndarray
    probability: np.ndarray
    period_kind: str = "tz"
    name: str = "scatter diagram"
    source: str = ""
    spectrum: str = field(default="bretschneider")   # the source's recommended spectrum family

    def __post_init__(self):
        hs = np.asarray(self.hs, dtype=float)
        period = np.asarray(self.period, dtype=float)
        p = np.asarray(self.probability, dtype=float)
        where = f"{self.name}: "
        if self.period_kind not in PERIOD_KINDS:
            raise InputError(f"{where}period kind {self.period_kind!r}: expected one of {PERIOD_KINDS}")
        for label, v in (("hs", hs), ("period", period)):
            if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)) or np.any(v <= 0) or np.any(np.diff(v) <= 0):
                raise InputError(f"{where}{label} bins {v.tolist()}: expected increasing positive bin centres")
        if p.shape != (hs.size, period.size):
            raise InputError(f"{where}probability shape {p.shape}: expected (hs, period) = {(hs.size, period.size)}")
        if not np.all(np.isfinite(p)) or np.any(p < 0):
            i, j = np.argwhere(~(np.isfinite(p) & (p >= 0)))[0]
            raise InputError(f"{where}cell (hs {hs[i]} m, {self.period_kind} {period[j]} s) = {p[i, j]!r}: "
                             "expected a count or probability >= 0")
        if abs(p.sum() - 1.0) > 1e-9:
            raise InputError(f"{where}probabilities sum to {p.sum():.12g}: expected 1 (use ScatterDiagram.from_counts)")
        object.__setattr__(self, "hs", hs)
        object.__setattr__(self, "period", period)
        object.__setattr__(self, "probability", p)

    @classmethod
    def from_counts(cls, hs, period, counts, **kwargs) -> "ScatterDiagram":
        """A diagram from occurrence counts (any positive total), normalised to probabilities."""
        counts = np.asarray(counts, dtype=float)
        total = counts.sum() if np.all(np.isfinite(counts)) else np.nan
        name = kwargs.get("name", "scatter diagram")
        if not total > 0:
            raise InputError(f"{name}: the counts sum to {total!r}: expected a positive total")
        return cls(hs, period, counts / total, **kwargs)

    def peak_periods(self, family: "SpectrumFamily") -> np.ndarray:
        """Peak period Tp (s) of each period bin in the spectrum family."""
        return family.peak_period(self.period, self.period_kind)


def iacs_north_atlantic() -> ScatterDiagram:
    """IACS Recommendation No. 34 North Atlantic scatter diagram (Tz), provenance in the module.
    Returns a ScatterDiagram (probabilities per Hs and Tz cell)."""
    return ScatterDiagram.from_counts(
        IACS34_HS, IACS34_TZ, IACS34_OCCURRENCES, period_kind="tz", name="IACS Rec. 34 North Atlantic",
        source="IACS Recommendation No. 34 (Rev.1 2000, Corr. 2001) Table 1: GWS areas 8, 9, 15, 16; "
               "100 000 observations", spectrum="bretschneider")


def read_scatter_csv(path) -> ScatterDiagram:
    """A scatter diagram from the CSV file ``path`` (format in the module docstring). Returns a
    ScatterDiagram."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such scatter-diagram file")
    rows = []
    with path.open(newline="") as f:
        for number, row in enumerate(csv.reader(f), start=1):
            cells = [c.strip() for c in row]
            if not cells or not any(cells) or cells[0].startswith("#"):
                continue
            rows.append((number, cells))
    if len(rows) < 2:
        raise InputError(f"{path}: expected a header row (period kind and period bins) and at least one Hs row")
    number, header = rows[0]
    kind = header[0].lower().replace(" ", "")
    kind = next((k for k in PERIOD_KINDS if kind.endswith(k) or kind.endswith(k + "_s")), None)
    if kind is None:
        raise InputError(f"{path}: row {number} column 1 = {header[0]!r}: expected the period kind, e.g. 'hs_m/tz_s' "
                         f"(ending in one of {PERIOD_KINDS})")

    def number_at(row_number, column, text, what):
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise InputError(f"{path}: row {row_number} column {column} = {text!r}: expected {what}")
        return value

    period = [number_at(number, c + 2, t, "a period bin centre in s") for c, t in enumerate(header[1:])]
    hs, counts = [], []
    for row_number, cells in rows[1:]:
        if len(cells) != len(header):
            raise InputError(f"{path}: row {row_number} has {len(cells)} columns: expected {len(header)} "
                             "(Hs, then one value per period bin)")
        hs.append(number_at(row_number, 1, cells[0], "an Hs bin centre in m"))
        values = [number_at(row_number, c + 2, t, "a count or probability >= 0") for c, t in enumerate(cells[1:])]
        for c, v in enumerate(values):
            if v < 0:
                raise InputError(f"{path}: row {row_number} column {c + 2} = {cells[c + 1]!r}: expected a count or "
                                 "probability >= 0")
        counts.append(values)
    try:
        return ScatterDiagram.from_counts(hs, period, counts, period_kind=kind, name=str(path), source=str(path))
    except InputError as exc:
        raise InputError(str(exc) if str(path) in str(exc) else f"{path}: {exc}") from None


@dataclass(frozen=True)
class SpectrumFamily:
    """The spectrum of a scatter cell: "bretschneider" (ITTC / Pierson-Moskowitz shape) or
    "jonswap" with peak enhancement ``gamma``; callable as unit(omega, tp) for Hs = 1 m."""

    kind: str = "bretschneider"
    gamma: float = 3.3

    def __post_init__(self):
        if self.kind not in ("bretschneider", "jonswap"):
            raise InputError(f"spectrum = {self.kind!r}: expected 'bretschneider' or 'jonswap'")
        if not (math.isfinite(self.gamma) and self.gamma >= 1.0):
            raise InputError(f"spectrum gamma = {self.gamma!r}: expected a peak enhancement >= 1")

    def _unit(self, tp):
        if self.kind == "bretschneider" or self.gamma == 1.0:
            return Bretschneider(1.0, tp)
        return Jonswap(1.0, tp, gamma=self.gamma)

    def peak_period(self, period, kind: str) -> np.ndarray:
        """Tp (s) of spectra with the given periods of ``kind`` ("tz", "tp", "t1")."""
        period = np.asarray(period, dtype=float)
        if kind == "tp":
            return period
        if self.kind == "bretschneider" or self.gamma == 1.0:
            return period / (TZ_OVER_TP if kind == "tz" else T1_OVER_TP)
        # JONSWAP: the period ratios depend on gamma only; from one numerically integrated spectrum
        unit = self._unit(1.0)
        ratio = unit.tz if kind == "tz" else unit.t1
        return period / ratio

    def unit_spectra(self, omega, tp) -> np.ndarray:
        """S(omega) (m^2 s/rad) of the Hs = 1 m spectra with peak periods ``tp``: (n_tp, n_omega)."""
        omega = np.asarray(omega, dtype=float)
        return np.array([self._unit(t)(omega) for t in np.atleast_1d(tp)])
