"""Writes before_gap_answers.csv: the radiation coefficients that the core answered at commit
161ae98 (before twin-hull frequencies stopped being refused), one frequency per call, for the
stations of the shipped twin hulls that refused some frequencies then (README.md). Run from the
repository root with that commit's compiled core: PYTHONPATH=python python tests/data/twin_hulls/generate.py"""

import csv
from pathlib import Path

import numpy as np

import striptheory as st
from striptheory.hydro.stations import section_of, solve_sections

STATIONS = {"seed002_swath": [7, 20], "catamaran": [13, 14, 19]}
OMEGA = np.linspace(0.3, 4.0, 75)
ENTRIES = [("sway", "sway"), ("heave", "heave"), ("roll", "roll"), ("sway", "roll"), ("roll", "sway")]

with open(Path(__file__).with_name("before_gap_answers.csv"), "w", newline="") as f:
    out = csv.writer(f)
    out.writerow(["hull", "station", "omega_index", "omega", "answered", "body_panels"]
                 + [f"a_{i}_{j}" for i, j in ENTRIES] + [f"b_{i}_{j}" for i, j in ENTRIES])
    for hull, stations in STATIONS.items():
        case = st.Case.read(f"hulls/{hull}/case.toml")
        secs = [section_of(s) for s in case.hull.underwater_sections(case.draught)]
        for i in stations:
            for k, w in enumerate(OMEGA):
                try:
                    ds = solve_sections([secs[i]], [w], parallel=False)
                except st.NumericalError:
                    out.writerow([hull, i, k, repr(float(w)), 0, 0] + [""] * 2 * len(ENTRIES))
                    continue
                pick = lambda name: [repr(float(ds[name].isel(station=0, omega_e=0).sel(  # noqa: E731
                    radiating_dof=a, influenced_dof=b))) for a, b in ENTRIES]
                out.writerow([hull, i, k, repr(float(w)), 1, int(ds.body_panels.values[0, 0])]
                             + pick("added_mass") + pick("radiation_damping"))
