"""Regenerate every number and figure of the seed pages (docs/seeds/000.md, 001.md, 003.md).

    python docs/seeds/regenerate.py            # all pages
    python docs/seeds/regenerate.py 001        # one page
    python docs/seeds/regenerate.py --check    # recompute; exit 1 if a page's numbers differ

Each page holds its generated parts between ``<!-- begin generated: NAME -->`` and
``<!-- end generated: NAME -->`` lines; this script recomputes them from the shipped seed hulls
(hulls/seed*/, made by hulls/make_seed_hulls.py) and writes the figures to docs/seeds/figures/.
Nothing here is fitted to the papers' numbers: the papers' values are printed beside ours.
Run from anywhere; it uses the checkout's python/ folder when striptheory is not installed.
"""

from __future__ import annotations

import argparse
import copy
import re
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
try:
    import striptheory  # noqa: F401
except ImportError:  # run from a checkout without an installed package
    sys.path.insert(0, str(ROOT / "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from striptheory.appendages import fin_tables  # noqa: E402
from striptheory.seakeeping import relative_motion as rm  # noqa: E402
from striptheory.seakeeping.spectra import Neumann  # noqa: E402
from striptheory.workflow import seeds  # noqa: E402
from striptheory.workflow.case import Case  # noqa: E402
from striptheory.workflow.solve import fins_from_case, solve, solve_relative  # noqa: E402

PAGES = ROOT / "docs" / "seeds"
FIGURES = PAGES / "figures"
HULLS = ROOT / "hulls"
HEAVE, PITCH = 2, 4
plt.rcParams.update({"figure.dpi": 90, "savefig.dpi": 90, "font.size": 9})


# ---------------------------------------------------------------------------------------------
# Page blocks
# ---------------------------------------------------------------------------------------------


def md_table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def pct(new, old) -> str:
    return f"{100.0 * (new / old - 1.0):+.1f} %"


def replace_blocks(path: Path, blocks: dict, check: bool) -> bool:
    """Write ``blocks`` into the page's generated sections; True if the page changed."""
    text = path.read_text()
    new = text
    for name, body in blocks.items():
        pattern = re.compile(rf"(<!-- begin generated: {re.escape(name)} -->\n).*?(<!-- end generated: {re.escape(name)} -->)",
                             re.S)
        if not pattern.search(new):
            raise SystemExit(f"{path}: no generated block {name!r}")
        new = pattern.sub(lambda m: m.group(1) + body.rstrip() + "\n" + m.group(2), new)
    changed = new != text
    if changed and not check:
        path.write_text(new)
    return changed


def finish_grid(fig, axes, xlabel: str, title: str, name: str) -> None:
    """Grid lines, a legend in the first panel, x labels on the bottom row, the title; saved."""
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel(xlabel)
    fig.suptitle(title)
    save(fig, name)


def save(fig, name: str) -> None:
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURES / name, metadata={"Software": None})
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# Seed 000: Vugts, Series 60 C_B 0.65 with fixed and controlled bow fins
# ---------------------------------------------------------------------------------------------

S000 = HULLS / "seed000_series60_cb065"
#: the paper's static coefficients (tables.md Tables 2 and 5; kgf units); None: not printed
TABLE2 = {"hull": {"c": 524.5, "C": 143.2, "g": 25.5, "G": 25.5}, "fins": {"c": 524.5, "C": "140.?", "g": 27.8, "G": None}}
TABLE5 = {"hull": {"c": 524.5, "C": 143.2, "g": 25.5, "G": 25.5}, "fins": {"c": 524.5, "C": 141.2, "g": 27.66, "G": 25.5}}
FULL_SCALE_LPP = 121.92       # m: the Series 60 reference length (400 ft), assumed for the Neumann seas
ALPHA_MAX = np.radians(25.0)  # the alpha_max of the paper's motion figures (Figs. 15, 16, 19)
OSCILLATOR_PITCH = 0.04       # rad: r = 2 cm, the forced-pitching amplitude the controlled coefficients are taken at


def hydrostatics_rows(hs, published, lpp):
    rows = []
    for label, ours, paper in published:
        value = ours(hs)
        if paper is None:
            rows.append((label, "-", f"{value:.5g}", ""))
        else:
            rows.append((label, f"{paper:g}", f"{value:.5g}", pct(value, paper)))
    return rows


def page_000():
    blocks = {}
    bare_case = Case.read(S000 / "case.toml")
    fin_a_case = Case.read(S000 / "fin_a.toml")
    fixed_case = Case.read(S000 / "fixed_fins.toml")
    hs = bare_case.hydrostatics()
    L = bare_case.hull.length
    lcg = bare_case.mass.cog[0]
    i_l_g = hs.longitudinal_inertia + hs.waterplane_area * (hs.lcf - lcg) ** 2
    rows = hydrostatics_rows(hs, [
        ("L_pp (m)", lambda h: L, 2.258), ("L_WL (m)", lambda h: h.length_waterline, 2.296),
        ("B (m)", lambda h: h.beam_waterline, 0.311), ("T (m)", lambda h: h.draught, 0.125),
        ("volume (m3)", lambda h: h.volume, 0.0570), ("C_B", lambda h: h.cb, 0.650), ("C_P", lambda h: h.cp, 0.661),
        ("C_M", lambda h: h.cm, 0.982), ("C_W", lambda h: h.cw, None), ("A_WL (m2)", lambda h: h.waterplane_area, 0.525),
        ("LCB aft of L/2 (m)", lambda h: 0.5 * L - h.lcb, 0.0113), ("LCF aft of L/2 (m)", lambda h: 0.5 * L - h.lcf, 0.0598),
        ("I_L about G (m4)", lambda h: i_l_g, 0.1420),
    ], L)
    blocks["000-hull"] = md_table(("particular", "Table 1", "this hull", "difference"), rows)

    bare = solve(bare_case)
    coefficients = seeds.vugts_coefficients(bare)
    fins_a = fins_from_case(fin_a_case)
    fins_c = fins_from_case(fixed_case)
    with_a = seeds.with_fins(bare, fins_a)
    bare20 = bare.isel(speed=[0])
    fixed = seeds.with_fins(bare20, fins_c)
    controlled, controlled_fins, _ = seeds.vugts_controlled_motions(bare20, fins_c, ALPHA_MAX,
                                                                    pitch_amplitude=OSCILLATOR_PITCH)
    fn = bare["froude_number"].values

    # hull coefficients at Vugts' oscillation frequencies
    sample = np.array([4.0, 6.0, 8.0, 10.0, 12.0])
    rows = []
    for name, unit in seeds.VUGTS_UNITS.items():
        cells = [f"{name} ({unit})"]
        for s in range(2):
            we = bare["omega_e"].values[s, 0]
            cells.append(" / ".join(f"{v:.4g}" for v in np.interp(sample, we, coefficients[name][s, 0])))
        rows.append(cells)
    blocks["000-coefficients"] = md_table(
        ("coefficient", f"Fn {fn[0]:.2f}, omega_e = 4 / 6 / 8 / 10 / 12 rad/s", f"Fn {fn[1]:.2f}, same"), rows)

    # static coefficients and fin increments next to Tables 2 and 5
    terms_a = seeds.vugts_fin_increments(seeds._fin_terms_for(bare, fins_a))
    terms_c = seeds.vugts_fin_increments(seeds._fin_terms_for(bare20, fins_c))
    rows = []
    for name in ("c", "C", "g", "G"):
        hull_025 = float(coefficients[name][1, 0, 0])
        hull_020 = float(coefficients[name][0, 0, 0])
        d_a = float(terms_a[name][1, 0, 0])
        d_c = float(terms_c[name][0, 0, 0])

        def cell(paper):
            return "-" if paper is None else str(paper)
        rows.append((name, cell(TABLE2["hull"][name]), f"{hull_025:.2f}", cell(TABLE2["fins"][name]),
                     f"{hull_025 + d_a:.2f}", f"{d_a:+.2f}",
                     cell(TABLE5["hull"][name]), f"{hull_020:.2f}", cell(TABLE5["fins"][name]),
                     f"{hull_020 + d_c:.2f}", f"{d_c:+.2f}"))
    blocks["000-static"] = md_table(
        ("", "Table 2 hull", "ours", "Table 2 + fins A", "ours + fins A", "our fin delta",
         "Table 5 hull", "ours", "Table 5 + fins", "ours + fins", "our fin delta"), rows)
    hull = {n: float(coefficients[n][1, 0, 0]) for n in "cCgG"}
    kb_term = hs.volume * (hs.kb - bare_case.mass.cog[2]) / i_l_g
    blocks["000-static-summary"] = (
        f"c {pct(hull['c'], 524.5)} (rho g A_WL: the waterplane's {pct(hs.waterplane_area, 0.525)}); "
        f"C {pct(hull['C'], 143.2)} (rho g (I_L + V (KB - KG)): I_L {pct(i_l_g, 0.1420)}, the V (KB - KG) term "
        f"{100 * kb_term:+.1f} % of I_L with the assumed KG); g = G {pct(hull['g'], 25.5)} (rho g A_WL (x_G - x_F): "
        f"the LCF {1000 * abs((0.5 * L - hs.lcf) - 0.0598):.1f} mm from Table 1's). Fin increments: fin A "
        f"{float(terms_a['g'][1, 0, 0]):+.2f} kgf on g (Table 2: 27.8 - 25.5 = +2.3) and "
        f"{float(terms_a['C'][1, 0, 0]):+.2f} kgf m on C (Table 2: \"140.?\" - 143.2, -2.2 .. -3.2); the "
        f"controllable installation {float(terms_c['g'][0, 0, 0]):+.2f} and {float(terms_c['C'][0, 0, 0]):+.2f} "
        f"(Table 5: +2.16 and -2.0).")
    rows = []
    for name, unit in seeds.VUGTS_UNITS.items():
        rows.append((f"Delta {name} ({unit})", f"{float(terms_a[name][1, 0, 0]):+.4g}", f"{float(terms_c[name][0, 0, 0]):+.4g}"))
    blocks["000-fin-deltas"] = md_table(("", "fins A, Fn 0.25", "controllable installation fixed, Fn 0.20"), rows)

    # regular head waves
    def peak(ds, dof, per="slope", s=0):
        var = "rao" if per == "slope" else "rao_per_amplitude"
        values = np.abs(ds[var].sel(dof=dof).values[s, 0])
        i = int(np.argmax(values))
        return values[i], float(ds["omega_e"].values[s, 0, i])

    rows = []
    for label, ds, s in (("bare hull, Fn 0.20", bare, 0), ("fins A fixed, Fn 0.20", with_a, 0),
                         ("bare hull, Fn 0.25", bare, 1), ("fins A fixed, Fn 0.25", with_a, 1),
                         ("controllable fins kept fixed, Fn 0.20", fixed, 0),
                         ("controlled fins (alpha_max 25 deg), Fn 0.20", controlled, 0)):
        h, hw = peak(ds, "heave", s=s)
        p, pw = peak(ds, "pitch", s=s)
        pa, paw = peak(ds, "pitch", "amplitude", s=s)
        rows.append((label, f"{h:.3f} at {hw:.2f}", f"{p:.3f} at {pw:.2f}", f"{pa:.3f} at {paw:.2f}"))
    blocks["000-regular"] = md_table(("", "heave peak (m/m) at omega_e (rad/s)", "pitch peak per wave slope",
                                      "pitch peak per wave amplitude (rad/m)"), rows)
    ref_h, ref_p = peak(bare20, "heave")[0], peak(bare20, "pitch", "amplitude")[0]
    rows = []
    for label, ds in (("fixed", fixed), ("controlled", controlled)):
        rows.append((label, f"{100 * (1 - peak(ds, 'heave')[0] / ref_h):.1f} %",
                     f"{100 * (1 - peak(ds, 'pitch', 'amplitude')[0] / ref_p):.1f} %"))
    blocks["000-regular-reduction"] = md_table(("Fn 0.20, Table 3 fins", "heave peak reduction (paper: 11-15 %)",
                                                "pitch peak reduction per amplitude"), rows)
    (hb, hbw), (hf, hfw), (hc, _) = peak(bare20, "heave"), peak(fixed, "heave"), peak(controlled, "heave")
    pf, pc = peak(fixed, "pitch", "amplitude")[0], peak(controlled, "pitch", "amplitude")[0]
    blocks["000-regular-summary"] = (
        f"Ours: the fins move the heave peak from omega_e {hbw:.2f} to {hfw:.2f} rad/s and take "
        f"{100 * (1 - hf / hb):.0f} % off it (paper: 11-15 %); the controlled fins' heave peak differs from the "
        f"fixed fins' by {100 * (hc / hf - 1):+.1f} % (paper: slightly higher). Pitch peak per wave amplitude: "
        f"{100 * (1 - pf / ref_p):.0f} % less with fixed fins, {100 * (1 - pc / ref_p):.0f} % with control: the "
        f"activation adds {100 * (pf - pc) / ref_p:.0f} points.")

    fig, axes = plt.subplots(2, 2, figsize=(10, 7), constrained_layout=True)
    for col, s in enumerate((0, 1)):
        for ds, label in ((bare, "bare hull"), (with_a, "fins A fixed")):
            we = ds["omega_e"].values[s, 0]
            axes[0, col].plot(we, np.abs(ds["rao"].sel(dof="heave").values[s, 0]), label=label)
            axes[1, col].plot(we, np.abs(ds["rao"].sel(dof="pitch").values[s, 0]), label=label)
        if s == 0:
            for ds, label in ((fixed, "Table 3 fins fixed"), (controlled, "Table 3 fins controlled")):
                we = ds["omega_e"].values[0, 0]
                axes[0, 0].plot(we, np.abs(ds["rao"].sel(dof="heave").values[0, 0]), "--", label=label)
                axes[1, 0].plot(we, np.abs(ds["rao"].sel(dof="pitch").values[0, 0]), "--", label=label)
        axes[0, col].set_title(f"heave, Fn {fn[s]:.2f}")
        axes[1, col].set_title(f"pitch, Fn {fn[s]:.2f}")
        axes[0, col].set_ylabel("z_a / zeta_a")
        axes[1, col].set_ylabel("theta_a / (k zeta_a)")
        for ax in axes[:, col]:
            ax.set_xlabel("omega_e (rad/s), model")
            ax.set_xlim(2.5, 13)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle("Seed 000 model in regular head waves (engine; cf. the paper's Figs. 7-10 and 19)")
    save(fig, "000_raos.png")

    fig, axes = plt.subplots(3, 4, figsize=(12, 7.5), constrained_layout=True)
    for ax, (name, unit) in zip(axes.ravel(), seeds.VUGTS_UNITS.items()):
        for s in range(2):
            ax.plot(bare["omega_e"].values[s, 0], coefficients[name][s, 0], label=f"Fn {fn[s]:.2f}")
        ax.set_title(f"{name} ({unit})")
        ax.set_xlim(2.5, 13)
    finish_grid(fig, axes, "omega_e (rad/s)", "Seed 000 hull coefficients of eq. 1 (engine; cf. the paper's "
                "Figs. 5, 17, 18)", "000_coefficients.png")

    # Neumann seas per Beaufort number, full scale
    scale = FULL_SCALE_LPP / L
    rows_motion, rows_relative = [], []
    points = [p.name for p in bare_case.points]
    case20 = copy.copy(bare_case)
    case20.speeds = bare_case.speeds[:1]
    rel = {label: solve_relative(case20, ds) for label, ds in
           (("bare", bare20), ("fixed", fixed), ("controlled", controlled))}
    significant = {}
    with warnings.catch_warnings():
        # the Neumann tails beyond omega_e = 17 rad/s (model) carry about 2 % of B5's variance
        # where every response here is below 1 % of its peak
        warnings.filterwarnings("ignore", message="response_moments")
        for number in (5, 6, 7, 8):
            sea = Neumann.from_beaufort(number)
            values = {}
            for label, ds in (("bare", bare20), ("fixed", fixed), ("controlled", controlled)):
                p = seeds.froude_scaled_significant(ds["rao_per_amplitude"].sel(dof="pitch").isel(speed=0, wave_direction=0),
                                                    sea, scale, rotation=True)
                h = seeds.froude_scaled_significant(ds["rao_per_amplitude"].sel(dof="heave").isel(speed=0, wave_direction=0),
                                                    sea, scale)
                r = {pt: float(seeds.froude_scaled_significant(
                    rel[label][var].sel(point=pt).isel(speed=0, wave_direction=0), sea, scale))
                    for pt in points for var in ("kinematic_relative_motion",)}
                r_new = {pt: float(seeds.froude_scaled_significant(
                    rel[label]["relative_motion"].sel(point=pt).isel(speed=0, wave_direction=0), sea, scale))
                    for pt in points}
                values[label] = (np.degrees(float(p)), float(h), r, r_new)
            significant[number] = values
            b, f, c = values["bare"], values["fixed"], values["controlled"]
            rows_motion.append((f"B{number} (wind {sea.wind_speed / 0.514444:.0f} kn, Hs {sea.hs:.2f} m, Tp {sea.tp:.1f} s)",
                                f"{b[0]:.2f} / {f[0]:.2f} / {c[0]:.2f}",
                                f"{100 * (1 - f[0] / b[0]):.1f} % / {100 * (1 - c[0] / b[0]):.1f} %",
                                f"{b[1]:.2f} / {f[1]:.2f} / {c[1]:.2f}",
                                f"{100 * (f[1] / b[1] - 1):+.1f} % / {100 * (c[1] / b[1] - 1):+.1f} %"))
            for pt in points:
                rows_relative.append((f"B{number}", pt,
                                      f"{b[2][pt]:.2f} / {f[2][pt]:.2f} / {c[2][pt]:.2f}",
                                      f"{100 * (1 - f[2][pt] / b[2][pt]):.1f} % / {100 * (1 - c[2][pt] / b[2][pt]):.1f} %",
                                      f"{b[3][pt]:.2f} / {f[3][pt]:.2f} / {c[3][pt]:.2f}",
                                      f"{100 * (1 - f[3][pt] / b[3][pt]):.1f} % / {100 * (1 - c[3][pt] / b[3][pt]):.1f} %"))
    red = {label: [100 * (1 - significant[n][label][0] / significant[n]["bare"][0]) for n in (5, 6, 7, 8)]
           for label in ("fixed", "controlled")}
    heave = {label: [100 * (significant[n][label][1] / significant[n]["bare"][1] - 1) for n in (5, 6, 7, 8)]
             for label in ("fixed", "controlled")}
    blocks["000-neumann-summary"] = (
        f"Significant pitch: {red['fixed'][0]:.0f} / {red['fixed'][1]:.0f} % less with fixed fins in B5 / B6 "
        f"(paper 30-35 %), {red['controlled'][0]:.0f} / {red['controlled'][1]:.0f} % with control (paper 35-45 %); "
        f"in B7 / B8 {red['fixed'][2]:.0f} / {red['fixed'][3]:.0f} % and {red['controlled'][2]:.0f} / "
        f"{red['controlled'][3]:.0f} % (paper about 20 and 30 %). Significant heave changes by "
        f"{min(heave['fixed'] + heave['controlled']):+.0f} to {max(heave['fixed'] + heave['controlled']):+.0f} % "
        f"(paper -10 to +5 %), the largest reduction in B5.")
    blocks["000-neumann"] = md_table(
        ("Neumann sea", "significant pitch (deg): bare / fixed / controlled",
         "pitch reduction fixed / controlled (paper: 30-35 / 35-45 % in B5-6, about 20 / 30 % in B7-8)",
         "significant heave (m): bare / fixed / controlled", "heave change (paper: -10 to +5 %)"), rows_motion)
    blocks["000-relative"] = md_table(
        ("sea", "point", "significant kinematic s (m): bare / fixed / controlled", "reduction fixed / controlled",
         "with diffracted and radiated waves (m)", "reduction"), rows_relative)

    def rel_red(point, label, n):
        return 100 * (1 - significant[n][label][2][point] / significant[n]["bare"][2][point])
    blocks["000-relative-summary"] = (
        "Kinematic relative motion, fixed fins: FP " + ", ".join(f"B{n} {rel_red('FP', 'fixed', n):.0f} %" for n in (5, 6, 7, 8))
        + "; AP " + ", ".join(f"B{n} {rel_red('AP', 'fixed', n):.0f} %" for n in (5, 6, 7, 8))
        + ". Control adds " + ", ".join(f"{rel_red('FP', 'controlled', n) - rel_red('FP', 'fixed', n):.0f}" for n in (5, 6, 7, 8))
        + " points at the FP and " + ", ".join(f"{rel_red('AP', 'controlled', n) - rel_red('AP', 'fixed', n):.0f}"
                                               for n in (5, 6, 7, 8)) + " at the AP (B5-8).")

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
    for ax, pt in zip(axes, points):
        for label, color in (("bare", "tab:blue"), ("fixed", "tab:orange"), ("controlled", "tab:green")):
            r = rel[label]
            ax.plot(r["omega_e"].values[0, 0], np.abs(r["kinematic_relative_motion"].sel(point=pt).values[0, 0]),
                    "-", color=color, label=f"{label}: z - l theta - zeta")
            ax.plot(r["omega_e"].values[0, 0], np.abs(r["relative_motion"].sel(point=pt).values[0, 0]), "--",
                    color=color, label=f"{label}: with diffracted + radiated")
        ax.set_title(f"relative motion at the {pt}, Fn 0.20")
        ax.set_xlabel("omega_e (rad/s), model")
        ax.set_xlim(2.5, 13)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("s_a / zeta_a")
    axes[0].legend(fontsize=6)
    save(fig, "000_relative.png")

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), constrained_layout=True)
    numbers = list(significant)
    for label, marker in (("bare", "o"), ("fixed", "s"), ("controlled", "^")):
        axes[0].plot(numbers, [significant[n][label][0] for n in numbers], marker=marker, label=label)
        axes[1].plot(numbers, [significant[n][label][1] for n in numbers], marker=marker, label=label)
    axes[0].set_ylabel("significant pitch amplitude (deg)")
    axes[1].set_ylabel("significant heave amplitude (m)")
    for ax in axes:
        ax.set_xlabel("Beaufort number (Neumann spectrum)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"Seed 000 at full scale (Lpp {FULL_SCALE_LPP} m, Fn 0.20; cf. the paper's Fig. 20)")
    save(fig, "000_neumann.png")
    return blocks


# ---------------------------------------------------------------------------------------------
# Seed 001: Takagi, activated anti-pitching fins
# ---------------------------------------------------------------------------------------------

S001 = HULLS / "seed001_passenger_boat"
FIN_ANGLE = np.radians(30.0)   # delta_0 of Figs. 4-5
HALF_WAVE_HEIGHT = 0.020       # h_0 of Figs. 4-5, m
PITCH_PERIOD = 0.9             # s, Table 1's text


def page_001():
    blocks = {}
    case = Case.read(S001 / "case.toml")
    hs = case.hydrostatics()
    hs_full = case.hull.hydrostatics(0.124, rho=case.rho)
    L = case.hull.length
    rows = [
        ("L_pp (m)", "2.400", f"{L:.4g}", ""), ("B (m)", "0.412", f"{hs_full.beam_waterline:.4g}", ""),
        ("d, full load (m)", "0.124", f"{hs_full.draught:.4g}", ""),
        ("C_B at d", "0.581", f"{hs_full.cb:.4f}", pct(hs_full.cb, 0.581)),
        ("A_w at d (m2)", "0.798", f"{hs_full.waterplane_area:.4f}", pct(hs_full.waterplane_area, 0.798)),
        ("displacement at d (kg)", "(71.2 from C_B)", f"{hs_full.displacement:.2f}", ""),
        ("trial displacement (kg)", "74.8", f"{case.mass.mass:.1f}", "input"),
        ("trial d_f / d_a (m)", "0.117 / 0.139", f"{hs.draught_fp:.4f} / {hs.draught_ap:.4f}",
         "trim 0.022 input; mean draught from the mass"),
        ("GM (m)", "0.032", f"{hs.gm_t:.4f}", "KG from it"),
        ("C_M, C_P", "not published", f"{hs_full.cm:.3f}, {hs_full.cp:.3f}", "follow from C_B, C_W (module doc)"),
    ]
    blocks["001-hull"] = md_table(("particular", "Table 1", "this hull", "note"), rows)

    fins = fins_from_case(case)
    case.fins = []
    naked = solve(case)
    case.fins = list(Case.read(S001 / "case.toml").fins)
    fixed = seeds.with_fins(naked, fins)
    omega_0 = 2 * np.pi / PITCH_PERIOD
    at_rest = copy.copy(case)
    at_rest.speeds, at_rest.omega = np.array([0.0]), np.linspace(5.0, 9.0, 9)
    at_rest.fins = []
    natural = float(solve(at_rest)["natural_period"].sel(dof="pitch").values[0])
    xi_fp = L - case.mass.cog[0]
    r0 = FIN_ANGLE / HALF_WAVE_HEIGHT
    targets = {"pitch": np.eye(6)[PITCH], "heave": np.eye(6)[HEAVE], "FP": np.eye(6)[HEAVE] - xi_fp * np.eye(6)[PITCH]}
    sweep = seeds.optimal_control_sweep(naked, fins, r0, targets)
    we = naked["omega_e"].values[0, 0]
    tuning = we / omega_0

    def amp(ds, dof):
        return np.abs(ds["rao_per_amplitude"].sel(dof=dof).values[0, 0])

    pitch_naked, pitch_fixed = amp(naked, "pitch"), amp(fixed, "pitch")
    heave_naked, heave_fixed = amp(naked, "heave"), amp(fixed, "heave")
    pitch_opt = np.abs(sweep["pitch"]["controlled"][0, 0])
    heave_opt = np.abs(sweep["heave"]["controlled"][0, 0])
    i_peak = int(np.argmax(pitch_naked))
    i_fixed = int(np.argmax(pitch_fixed))
    i_opt = int(np.argmax(pitch_opt))
    rows = [
        ("naked ship", f"{pitch_naked[i_peak]:.3f} at {tuning[i_peak]:.2f}", "-", "-"),
        ("fixed fins", f"{pitch_fixed[i_fixed]:.3f} at {tuning[i_fixed]:.2f}",
         f"{100 * (1 - pitch_fixed[i_fixed] / pitch_naked[i_peak]):.1f} %", "-"),
        ("optimal control for least pitch, delta_0 / h_0 = 30 deg / 20 mm",
         f"{pitch_opt[i_opt]:.3f} at {tuning[i_opt]:.2f}",
         f"{100 * (1 - pitch_opt[i_opt] / pitch_naked[i_peak]):.1f} % (paper: about 75 %)",
         f"{100 * (1 - pitch_opt[i_opt] / pitch_fixed[i_fixed]):.1f} %"),
    ]
    blocks["001-reduction"] = md_table(("Fn 0.276, head seas", "largest pitch psi_a / h_0 (rad/m) at omega_e / omega_0",
                                        "reduction of the largest pitch from the naked ship",
                                        "from the fixed fins"), rows)

    # how the reduction moves with the assumptions that are not published
    rows = []
    base_table = dict(case.fins[0])
    for label, change in (("as shipped: station 1, 0.08 m deep, 0.85 x lifting line", {}),
                          ("no unsteady reduction factor (1.0)", {"unsteady": 1.0}),
                          ("at station 0.5 (x = 2.34 m)", {"x": 2.34}),
                          ("at station 1.5 (x = 2.22 m)", {"x": 2.22}),
                          ("0.05 m deep", {"depth": 0.05}),
                          ("0.10 m deep", {"depth": 0.10})):
        trial = fin_tables.fins_from_tables([dict(base_table, **change)], origin_x=float(case.mass.cog[0]), rho=case.rho)
        best = seeds.optimal_control_sweep(naked, trial, r0, {"pitch": targets["pitch"]})["pitch"]
        rows.append((label, f"{100 * (1 - np.abs(best['controlled'][0, 0]).max() / pitch_naked.max()):.1f} %"))
    blocks["001-sensitivity"] = md_table(("fins", "reduction of the largest pitch from the naked ship"), rows)

    sample = np.array([0.6, 0.8, 0.9, 1.0, 1.1, 1.2, 1.4, 1.7, 2.0])
    rows = []
    for t in sample:
        i = int(np.argmin(np.abs(tuning - t)))
        p = sweep["pitch"]
        rows.append((f"{tuning[i]:.2f}", f"{we[i]:.2f}", f"{pitch_naked[i]:.3f}", f"{pitch_fixed[i]:.3f}",
                     f"{np.abs(p['controlled'][0, 0, i]):.3f}" + (" (a smaller angle cancels it)" if p["cancellable"][0, 0, i] else ""),
                     f"{100 * p['reduction'][0, 0, i]:.1f} %",
                     f"{p['K1'][0, 0, i]:+.3f}", f"{p['K2'][0, 0, i]:+.4f}",
                     f"{heave_naked[i]:.3f} / {heave_fixed[i]:.3f} / {heave_opt[i]:.3f}",
                     f"{sweep['FP']['K1'][0, 0, i]:+.3f}, {sweep['FP']['K2'][0, 0, i]:+.4f}"))
    blocks["001-control"] = md_table(
        ("omega_e / omega_0", "omega_e (rad/s)", "pitch naked", "pitch fixed fins", "pitch, least-pitch control",
         "r_0 abs(d / c) (eq. 34)", "K1 (rad/rad)", "K2 (s)", "heave naked / fixed / least-heave control (m/m)",
         "least FP motion: K1, K2"), rows)
    k1, k2 = sweep["pitch"]["K1"][0, 0, i_peak], sweep["pitch"]["K2"][0, 0, i_peak]
    blocks["001-vector"] = (
        f"At the naked ship's pitch peak (omega_e / omega_0 = {tuning[i_peak]:.2f}, omega_e = {we[i_peak]:.2f} rad/s) "
        f"the least-pitch control vector is K = (K1, K2, K3) = ({k1:+.3f} rad/rad, {k2:+.4f} s, 0), lags T1 = T2 = 0: "
        f"the fin angle (nose up +) for a pitch (bow down +) of amplitude 1 rad is {abs(k1 + 1j * we[i_peak] * k2):.2f} rad, "
        f"leading it by {np.degrees(np.angle(k1 + 1j * we[i_peak] * k2)):.1f} deg. The computed pitch natural period "
        f"(uncoupled, with A55(w_n)) is {natural:.3f} s at rest (kyy was chosen for Table 1's {PITCH_PERIOD} s) and "
        f"{float(naked['natural_period'].sel(dof='pitch').values[0]):.3f} s at Fn 0.276; the tuning factor uses "
        f"omega_0 = 2 pi / {PITCH_PERIOD} s = {omega_0:.2f} rad/s.")

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
    axes[0].plot(tuning, pitch_naked, label="naked ship")
    axes[0].plot(tuning, pitch_fixed, label="fixed fins")
    axes[0].plot(tuning, pitch_opt, label="least-pitch control")
    axes[0].set_ylabel("psi_a / h_0 (rad/m)")
    axes[1].plot(tuning, heave_naked, label="naked ship")
    axes[1].plot(tuning, heave_fixed, label="fixed fins")
    axes[1].plot(tuning, heave_opt, label="least-heave control")
    axes[1].plot(tuning, np.abs(_heave_under(naked, fins, sweep["pitch"])), "--", label="heave under least-pitch control")
    axes[1].set_ylabel("z_a / h_0")
    axes[2].plot(tuning, sweep["pitch"]["K1"][0, 0], label="K1 (rad/rad)")
    axes[2].plot(tuning, sweep["pitch"]["K2"][0, 0], label="K2 (s)")
    axes[2].set_ylabel("least-pitch control vector")
    axes[2].set_ylim(-40, 40)
    for ax in axes:
        ax.set_xlabel("omega_e / omega_0 (tuning factor)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Seed 001 model, Fn 0.276, delta_0 = 30 deg, h_0 = 20 mm (cf. the paper's Figs. 4-5)")
    save(fig, "001_control.png")
    return blocks


def _heave_under(motions, fins, best):
    """Heave with the fin angle of a least-pitch control (eqs. 29-30), per unit wave amplitude."""
    from dataclasses import replace

    from striptheory.appendages.control import control_force

    turning = [fin if fin.movable_area > 0 else replace(fin, movable_area=fin.area) for fin in fins]
    terms = seeds._fin_terms_for(motions, turning)
    z_hull, f_hull = seeds.hull_system(motions)
    q = control_force(turning, motions["speed"].values, motions["wave_direction"].values, motions["omega"].values,
                      rho=float(motions.attrs["rho"]), g=float(motions.attrs["g"]))
    eta = np.linalg.solve(z_hull + terms["impedance"], (f_hull + terms["excitation"] + q * best["angle"][..., None])[..., None])
    return eta[0, 0, :, HEAVE, 0]


# ---------------------------------------------------------------------------------------------
# Seed 003: Lee, O'Dea, Meyers, Ship A Table 3
# ---------------------------------------------------------------------------------------------

SHIP_A = HULLS / "seed003_ship_a"
SHIP_B = HULLS / "seed003_ship_b"
TABLE3 = ROOT / "tests" / "data" / "seed003" / "table3_station2_shipA_fn030_mu225.csv"
COLUMNS = (("sway motion", "sway"), ("sway wave", "sway_wave"), ("heave motion", "heave"), ("heave wave", "heave_wave"),
           ("roll motion", "roll"), ("roll wave", "roll_wave"), ("pitch motion", "pitch"), ("pitch wave", "pitch_wave"),
           ("yaw motion", "yaw"), ("yaw wave", "yaw_wave"), ("total radiated wave", "radiated"),
           ("incident wave", "incident"), ("diffraction wave", "diffraction"),
           ("incident plus diffraction", "inc_diff"), ("total modified wave", "modified"),
           ("absolute motion", "absolute"), ("present relative motion", "present"),
           ("previous relative motion", "previous"))


def read_table3():
    """Table 3 as {column: array} (the transcription the tests use)."""
    lines = [line for line in TABLE3.read_text().splitlines() if line.strip() and not line.startswith("#")]
    data = np.genfromtxt(lines, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


def page_003():
    blocks = {}
    rows = []
    for path, name, published in ((SHIP_A, "Ship A", dict(L_WL=274.3, B=32.2, T=10.4, C_B=0.53, C_X=0.94, C_P=0.56, GM=1.28)),
                                  (SHIP_B, "Ship B", dict(L_WL=124.4, B=13.7, T=4.5, C_B=0.46, C_X=0.75, C_P=0.61, GM=1.33))):
        case = Case.read(path / "case.toml")
        hs = case.hydrostatics()
        ours = dict(L_WL=hs.length_waterline, B=hs.beam_waterline, T=hs.draught, C_B=hs.cb, C_X=hs.cm, C_P=hs.cp,
                    GM=hs.gm_t)
        for key, value in published.items():
            rows.append((name, key, f"{value:g}", f"{ours[key]:.4g}", pct(ours[key], value)))
        rows.append((name, "L_pp (m)", "-", f"{case.hull.length:.4g}", ""))
        rows.append((name, "LCB from L/2 (% Lpp, + fwd)", "-", f"{100 * (hs.lcb / case.hull.length - 0.5):+.2f}", ""))
        rows.append((name, "C_W", "-", f"{hs.cw:.3f}", ""))
    blocks["003-hulls"] = md_table(("ship", "particular", "Table 2", "this hull", "difference"), rows)

    case = Case.read(SHIP_A / "case.toml")
    case.wave_directions = np.array([225.0])
    motions = solve(case)
    point = "station 2 weather"
    paper = read_table3()
    ours = {}
    for option in ("explicit", False, "radiation"):
        rel = solve_relative(case, motions, u_dphi_dx=option)
        ours[option] = rm.relative_motion_table(rel, point)
    table = ours["explicit"]
    plain = ours[False]
    lam = paper["lambda_over_L"]

    def difference(tab, label, i, a_paper, p_paper):
        a, ph = float(tab[(label, "amplitude")].iloc[i]), float(tab[(label, "phase")].iloc[i])
        return f"{a:.3f} / {ph:+.1f}", f"{a - a_paper:+.3f} / {(ph - p_paper + 180.0) % 360.0 - 180.0:+.1f}"

    rows = []
    for label, key in COLUMNS:
        for i, ratio in enumerate(lam):
            a_paper, p_paper = paper[f"{key}_amp"][i], paper[f"{key}_ph"][i]
            rows.append((label if i == 0 else "", f"{ratio:.2f}", f"{a_paper:.3f} / {p_paper:+.1f}",
                         *difference(table, label, i, a_paper, p_paper), *difference(plain, label, i, a_paper, p_paper)))
    blocks["003-table3"] = md_table(("column", "lambda/L", "Table 3 amplitude / phase (deg)",
                                     "ours, seed 003's elevation (u_dphi_dx = \"explicit\")", "difference",
                                     "ours, strip-theory elevation (False)", "difference"), rows)
    rows = []
    for label in ("heave wave", "sway wave", "pitch wave", "present relative motion"):
        key = dict(COLUMNS)[label]
        for i, ratio in enumerate(lam):
            if ratio in (1.44, 1.00, 0.76):
                rows.append((label, f"{ratio:.2f}", f"{paper[f'{key}_amp'][i]:.3f} / {paper[f'{key}_ph'][i]:+.1f}",
                             *(f"{ours[o][(label, 'amplitude')].iloc[i]:.3f} / {ours[o][(label, 'phase')].iloc[i]:+.1f}"
                               for o in ("explicit", "radiation"))))
    blocks["003-radiation"] = md_table(("column", "lambda/L", "Table 3", "\"explicit\"",
                                        "\"radiation\" (U d/dx of the sectional potentials too)"), rows)
    we_rows = [(f"{r:.2f}", f"{paper['omega_e'][i]:.2f}", f"{table.index.get_level_values(1)[i]:.3f}")
               for i, r in enumerate(lam)]
    blocks["003-omega-e"] = md_table(("lambda/L", "Table 3 omega_e (rad/s)", f"ours (Lpp {case.hull.length:g} m)"), we_rows)
    periods = motions["natural_period"].values[0]
    blocks["003-periods"] = (f"Natural periods of this Ship A at Fn 0.30 (uncoupled, with A(w_n)): heave {periods[2]:.2f} s, "
                             f"roll {periods[3]:.2f} s, pitch {periods[4]:.2f} s; roll damping: {motions.attrs['roll_damping']}.")

    fig, axes = plt.subplots(3, 6, figsize=(15, 7.5), constrained_layout=True)
    for ax, (label, key) in zip(axes.ravel(), COLUMNS):
        ax.plot(lam, paper[f"{key}_amp"], "o", label="Table 3")
        ax.plot(lam, table[(label, "amplitude")].values, ".-", label="engine, seed 003's elevation")
        ax.plot(lam, plain[(label, "amplitude")].values, ".--", label="engine, strip-theory elevation")
        ax.set_title(label, fontsize=8)
    finish_grid(fig, axes, "lambda / L", "Seed 003 Ship A, station 2 weather side, Fn 0.30, mu 225 deg: "
                "amplitudes (rotations per wave slope)", "003_table3.png")
    return blocks


PAGE_BUILDERS = {"000": page_000, "001": page_001, "003": page_003}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pages", nargs="*", metavar="PAGE", help="000, 001 and/or 003 (default: all)")
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if a page would change")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.pages) - set(PAGE_BUILDERS))
    if unknown:
        parser.error(f"unknown page(s) {unknown}; expected some of {sorted(PAGE_BUILDERS)}")
    started = time.perf_counter()
    stale = []
    for name in args.pages or list(PAGE_BUILDERS):
        t = time.perf_counter()
        if replace_blocks(PAGES / f"{name}.md", PAGE_BUILDERS[name](), args.check):
            stale.append(name)
        print(f"docs/seeds/{name}.md: {time.perf_counter() - t:.1f} s" + (" (changed)" if name in stale else ""))
    print(f"regenerated in {time.perf_counter() - started:.1f} s")
    if args.check and stale:
        print(f"stale pages: {', '.join(stale)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
