"""The standard case on one core: time in process, import time, share in the core, and how the time
grows with speeds, headings and frequencies (the frequency-grid path against the exact path).

Standard case (PDStrip's grid): Wigley I, 21 sections, 4 speeds Fn 0-0.4, 13 headings 0..180 by 15,
60 wavelengths lambda/L 3 -> 0.25. Also the benchmark's own grid (omega 1.5-12 rad/s linear).
Every figure is measured in this run on one core (RAYON_NUM_THREADS=1, one BLAS thread) as the
process's CPU time (time.process_time: other jobs on a shared machine do not inflate it), except
the whole-process figures of `import` and `striptheory run`, which are wall times.

    python benches/bench_standard.py              # everything (a few minutes)
    python benches/bench_standard.py --quick      # no exact-path reference, smaller scaling table
"""

from __future__ import annotations

import os

for _var in ("RAYON_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def wigley_case(n_speeds=4, n_headings=13, n_frequencies=60, own_grid=False):
    import striptheory as st
    from striptheory.workflow.case import wave_frequency_from_wavelength

    hull = st.Hull.wigley(1, n_stations=21)
    L, T = hull.length, 0.1875
    hs = hull.hydrostatics(T, rho=1000.0)
    mass = st.MassProperties.from_radii(hs.displacement, (hs.lcb, 0.0, 0.17), 0.12, 0.75, 0.75)
    speeds = np.linspace(0.0, 0.4, n_speeds) * np.sqrt(9.81 * L) if n_speeds > 1 else np.array([0.3 * np.sqrt(9.81 * L)])
    headings = np.linspace(0.0, 180.0, n_headings) if n_headings > 1 else np.array([180.0])
    if own_grid:
        omega = np.linspace(1.5, 12.0, n_frequencies)
    else:
        omega = np.sort(wave_frequency_from_wavelength(np.linspace(3.0, 0.25, n_frequencies) * L, 9.81))
    return st.Case(hull=hull, draught=T, mass=mass, speeds=speeds, wave_directions=headings, omega=omega,
                   rho=1000.0, roll_damping={"method": "linear", "fraction_critical": 0.05})


def s175_case():
    """The S-175 container ship (24 stations, no two alike) on the standard case's grid scaled to
    its length: 4 speeds Fn 0-0.4, 13 headings, 60 wavelengths lambda/L 3 -> 0.25."""
    import dataclasses

    import striptheory as st
    from striptheory.workflow.case import wave_frequency_from_wavelength

    case = st.Case.read(ROOT / "hulls" / "s175" / "case.toml")
    L = case.hull.length
    return dataclasses.replace(
        case, speeds=np.linspace(0.0, 0.4, 4) * np.sqrt(9.81 * L), wave_directions=np.linspace(0.0, 180.0, 13),
        omega=np.sort(wave_frequency_from_wavelength(np.linspace(3.0, 0.25, 60) * L, 9.81)))


def timed_solve(make_case, method, repeat=1):
    """(fastest total s, its time in the core s, dataset) of solving a fresh ``make_case()`` each
    repeat (no hull cut or hydrostatics cached from the last one): the core's share from the core
    calls."""
    import striptheory._core as core
    from striptheory.workflow.solve import solve

    names = ("solve_radiation_grids", "solve_sections", "RadiationGridSolver")
    originals = {n: getattr(core, n) for n in names}
    spent = []

    def wrap(f):
        def inner(*a, **k):
            t0 = time.process_time()
            try:
                return f(*a, **k)
            finally:
                spent.append(time.process_time() - t0)
        return inner

    class KeptSolver:
        """The core's kept solver, its construction and solve calls timed."""

        def __init__(self, *a, **k):
            self.kept = wrap(originals["RadiationGridSolver"])(*a, **k)

        def solve(self, *a, **k):
            return wrap(self.kept.solve)(*a, **k)

    runs = []
    try:
        for n in names[:2]:
            setattr(core, n, wrap(originals[n]))
        core.RadiationGridSolver = KeptSolver
        for _ in range(repeat):
            case = make_case()
            spent.clear()
            t0 = time.process_time()
            ds = solve(case, method=method)
            runs.append((time.process_time() - t0, sum(spent)))
    finally:
        for n in names:
            setattr(core, n, originals[n])
    total, in_core = min(runs)
    return total, in_core, ds


def import_time() -> float:
    code = "import time; t = time.perf_counter(); import striptheory; print(time.perf_counter() - t)"
    times = [float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                                  env=os.environ).stdout) for _ in range(3)]
    return min(times)


def run_time(tmp: Path, hide_dask: bool = False) -> float:
    """Best of three whole `striptheory run` processes. hide_dask: as if dask were not installed
    (the README's run command installs no dask; the test extras do, and xarray then imports it)."""
    run = ("import sys, warnings; warnings.simplefilter('ignore'); "
           + ("sys.modules['dask'] = sys.modules['distributed'] = None; " if hide_dask else "")
           + "from striptheory.cli import main; sys.exit(main(sys.argv[1:]))")
    cmd = [sys.executable, "-c", run, "run", str(ROOT / "hulls" / "wigley1" / "case.toml"),
           "-o", str(tmp / "w1.nc"), "--no-plots", "--quiet"]
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, env=os.environ)
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the exact-path reference and the largest grids")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)

    import tempfile

    from striptheory.geometry.section import identical_sections

    print(f"import striptheory: {import_time():.3f} s")
    with tempfile.TemporaryDirectory() as tmp:
        print(f"striptheory run hulls/wigley1/case.toml --no-plots (whole process): {run_time(Path(tmp)):.3f} s; "
              f"without dask installed: {run_time(Path(tmp), hide_dask=True):.3f} s")

    cases = (("PDStrip grid (lambda/L 3 -> 0.25)", lambda: wigley_case()),
             ("own grid (omega 1.5-12 rad/s)", lambda: wigley_case(own_grid=True)),
             ("the same PDStrip grid on the S-175 (no two stations alike)", s175_case))
    for label, make_case in cases:
        total, core_time, ds = timed_solve(make_case, "grid", args.repeat)
        n_unique = np.unique(np.maximum(np.abs(ds.omega_e.values), ds.attrs["omega_e_floor"])).size
        n_sections = ds.attrs["grid_nodes"].size
        c = make_case()
        same = identical_sections([st.contours for st in c.hull.underwater_sections(c.draught, c.trim)])
        n_wet, n_distinct = int((same >= 0).sum()), int(np.unique(same[same >= 0]).size)
        print(f"\nstandard case, {label}: {ds.sizes['speed']} speeds x {ds.sizes['wave_direction']} headings x "
              f"{ds.sizes['omega']} frequencies ({n_unique} unique encounter frequencies), {n_sections} sections, "
              f"{n_wet} immersed, {n_distinct} distinct (identical sections are solved once)")
        print(f"  grid path:  {total:.3f} s in process, core {core_time:.3f} s ({100 * core_time / total:.0f} %); "
              f"grid nodes per station {int(ds.attrs['grid_nodes'].min())}-{int(ds.attrs['grid_nodes'].max())}, "
              f"panels {sorted(set(int(p) for p in ds.attrs['grid_panels'] if p > 0))}, "
              f"estimated interpolation error <= {np.nanmax(ds.attrs['grid_interpolation_error']):.1e} of the peak")
        if not args.quick:
            t_exact, c_exact, dx = timed_solve(make_case, "exact", 1)
            diff = {dof: float(np.abs(ds.rao.sel(dof=dof) - dx.rao.sel(dof=dof)).max()
                               / max(float(np.abs(dx.rao.sel(dof=dof)).max()), 1e-300)) for dof in ds.dof.values}
            print(f"  exact path: {t_exact:.3f} s (core {c_exact:.3f} s); grid is {t_exact / total:.1f}x faster; "
                  "max |RAO difference| / peak: " + ", ".join(f"{k} {v:.1e}" for k, v in diff.items()))

    print("\nscaling of the grid path (one core, PDStrip grid), time in s:")
    base = None
    sizes = [(1, 13, 60), (4, 13, 60), (16, 13, 60), (4, 1, 60), (4, 37, 60), (4, 13, 20), (4, 13, 200)]
    if args.quick:
        sizes = sizes[:2] + sizes[3:4] + sizes[5:6]
    for n_s, n_h, n_f in sizes:
        total, core_time, _ = timed_solve(lambda: wigley_case(n_s, n_h, n_f), "grid", 1)
        n = n_s * n_h * n_f
        base = base or (total, n)
        print(f"  {n_s:3d} speeds x {n_h:3d} headings x {n_f:3d} frequencies = {n:6d} combinations: {total:7.3f} s "
              f"(core {core_time:.3f} s); x{total / base[0]:.2f} the time for x{n / base[1]:.2f} the combinations")


if __name__ == "__main__":
    main()
