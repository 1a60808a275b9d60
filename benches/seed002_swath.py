"""Seed 002's SWATH (hulls/seed002_swath): the figures of docs/swath.md.

    PYTHONPATH=python python benches/seed002_swath.py [--quick]

Prints (1) the natural periods of the shipped hull at zero speed beside seed 002 Table 1 (heave
10.2 s, pitch 16.9 s, roll 16.6 s): the diagonal ones of the solve, and roll with sway free (the
sway-roll coupling eliminated), (2) their sensitivity to the dimensions chosen in
hulls/make_multihull_hulls.py (tail and nose lengths, re-solved to Table 1's particulars), (3) the
static heave-pitch stiffness at 30 kn without and with the fins (Munk moment -U^2 A33^0), (4) the
heave and pitch responses in head seas at 12.5 kn without and with the fins. --quick skips (2).
"""

import dataclasses
import sys
from pathlib import Path

import numpy as np

import striptheory as st
from striptheory.geometry.multihull import swath_hull
from striptheory.workflow.stability import heave_pitch_stiffness

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "hulls"))
import make_multihull_hulls as mk  # noqa: E402

TABLE1 = {"heave": 10.2, "pitch": 16.9, "roll": 16.6}
H, P, R, S = 2, 4, 3, 1          # dof indices: heave, pitch, roll, sway


def zero_speed_case():
    return st.Case.read(ROOT / "hulls/seed002_swath/case.toml")


def coupled_roll_period(res):
    """Roll with sway free (no sway restoring): effective roll inertia M44 + A44 - (M42 + A42)^2 /
    (M22 + A22), root of w^2 I_eff(w) = C44 over the computed frequencies."""
    w = res.omega.values
    A = res.added_mass.isel(speed=0, wave_direction=0).values.real if np.iscomplexobj(res.added_mass) else res.added_mass.isel(speed=0, wave_direction=0).values
    M = res.inertia_matrix.values
    C = res.restoring.values
    i_eff = (M[R, R] + A[:, R, R]) - (M[R, S] + A[:, R, S]) * (M[S, R] + A[:, S, R]) / (M[S, S] + A[:, S, S])
    f = w**2 * i_eff - C[R, R]
    k = np.flatnonzero((f[:-1] < 0) & (f[1:] >= 0))
    if not k.size:
        return np.nan
    k = k[0]
    wn = w[k] - f[k] * (w[k + 1] - w[k]) / (f[k + 1] - f[k])
    return 2 * np.pi / wn


def periods(case):
    res = st.solve(case)
    T = res.natural_period.isel(speed=0).values
    return {"heave": T[H], "pitch": T[P], "roll": T[R], "roll, sway free": coupled_roll_period(res)}, res


def print_periods(label, T):
    cells = "  ".join(f"{k} {v:6.2f} s" for k, v in T.items())
    print(f"{label:34s} {cells}")


def main(quick=False):
    T, res0 = periods(zero_speed_case())
    print("Natural periods, zero speed (seed 002 Table 1: heave 10.2 s, pitch 16.9 s, roll 16.6 s)")
    print_periods("shipped SWATH", T)
    for k, ref in TABLE1.items():
        print(f"  {k}: {T[k]:.2f} s vs {ref} s ({100 * (T[k] / ref - 1):+.1f} %)")
    print(f"  roll with sway free: {T['roll, sway free']:.2f} s vs 16.6 s ({100 * (T['roll, sway free'] / 16.6 - 1):+.1f} %)")
    if not quick:
        print("Sensitivity: a fixed choice changed, the four solved dimensions re-solved to Table 1")
        for label, nose, tail in [("tail 2 D (3 D shipped)", 1.5, 2.0), ("tail 4 D", 1.5, 4.0), ("nose 1.0 D (1.5 D shipped)", 1.0, 3.0)]:
            dims = solve_variant(nose, tail)
            hull = swath_hull(name=label, **dims)
            Tv, _ = periods(case_with(hull))
            print_periods(f"{label}: D {dims['pod_diameter']:.3f} t {dims['strut_thickness']:.3f}", Tv)
        for label, scale in [("pod diameter +5 % (others kept)", 1.05), ("pod diameter -5 % (others kept)", 0.95)]:
            dims = mk.solve_swath()
            dims["pod_diameter"] *= scale
            hull = swath_hull(name=label, **dims)
            hs = hull.hydrostatics(mk.DRAUGHT, kg=mk.KG)
            Tv, _ = periods(case_with(hull))      # mass from its own displacement
            print_periods(f"{label}: {hs.displacement / 1e3:.0f} t GM_T {hs.gm_t:.2f} GM_L {hs.gm_l:.2f}", Tv)
    stability()


def solve_variant(nose, tail):
    from scipy.optimize import fsolve

    def dims(v):
        D, t, p, xa = v
        d = mk.swath_dimensions(D, t, p, xa)
        d.update(nose_length=nose * D, tail_length=tail * D)
        return d

    def residual(v):
        hs = swath_hull(**dims(v)).hydrostatics(mk.DRAUGHT, kg=mk.KG)
        return [hs.volume * mk.RHO / mk.MASS - 1, hs.gm_t / mk.GM_T - 1, hs.gm_l / mk.GM_L - 1, (hs.lcb - (mk.LPP - mk.LCG_FROM_FP)) / mk.LPP]

    return dims(fsolve(residual, [4.8, 3.0, 2.4, 19.0]))


def case_with(hull):
    """The shipped case file on another hull (written beside a copy of it)."""
    import tempfile
    folder = Path(tempfile.mkdtemp())
    hull.write(folder / "hull.csv")
    text = (ROOT / "hulls/seed002_swath/case.toml").read_text()
    (folder / "case.toml").write_text(text)
    return st.Case.read(folder / "case.toml")


def stability():
    case = st.Case.read(ROOT / "hulls/seed002_swath/fins.toml")
    res = st.solve(case)
    for with_fins in (False, True):
        k = heave_pitch_stiffness(case, with_fins=with_fins)
        if not with_fins:
            print(f"Munk moment: A33^0 = {k['A33_0']:.4g} kg (at {k['omega_low']:.2f} rad/s), C55 = {k['C55'][0]:.4g} N m")
        label = "with fins" if with_fins else "without fins"
        for i, u in enumerate(k["speed"]):
            print(f"  {u / 0.514444:4.1f} kn {label:13s}: K55 = C55 - U^2 A33^0 + fins = {k['K55'][i]:+.4g} N m "
                  f"(Munk {k['munk'][i]:+.4g}, fins {k['fins55'][i]:+.4g}); det K = {k['det'][i]:+.4g}: "
                  f"{'stable' if k['stable'][i] else 'UNSTABLE (static divergence)'}")
    # responses at 12.5 kn, head seas: without and with fins, without and with the cross-flow drag
    u = case.speeds[:1]
    for label, c in (("bare, no drag", dataclasses.replace(case, speeds=u, fins=[], crossflow_drag={})),
                     ("bare, drag", dataclasses.replace(case, speeds=u, fins=[])),
                     ("fins, no drag", dataclasses.replace(case, speeds=u, crossflow_drag={})),
                     ("fins, drag", dataclasses.replace(case, speeds=u))):
        r = st.solve(c)
        rao = np.abs(r.rao.isel(speed=0, wave_direction=0).values)
        w = r.omega.values
        print(f"  12.5 kn head seas {label:14s}: heave RAO max {rao[:, H].max():.3f} m/m at omega {w[rao[:, H].argmax()]:.3f} rad/s, "
              f"pitch RAO max {rao[:, P].max():.3f} (per wave slope) at omega {w[rao[:, P].argmax()]:.3f} rad/s")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
