"""Batch throughput: cases per second for a 200-variant study on the machine's cores against the
single-process rate (parallel efficiency), and the per-case time spent outside the core.

    python benches/bench_batch.py [--variants 200] [--workers N]
    python benches/bench_batch.py --variants 1000 --no-single    # the 1,000-hull design study

The study: 200 variants of Wigley III (5 lengths x 5 beams x 4 draughts x 2 prismatic changes, more of them for larger --variants;
striptheory.variation.make_study), each one speed, head seas, 6 wavelengths, 21 stations: small
cases, so that the batch machinery's own cost is visible. Printed:

* in-process: per case, the time reading the case, inside the core (sections.solve_sections),
  in the rest of motions.solve, and encoding the NetCDF file;
* batch with 1 worker process and with N: wall time, cases per second, and the parallel
  efficiency rate(N) / (N rate(1));
* batch overhead per case: wall time of the 1-worker batch minus the time its worker spent in the
  cases (read, solve, encode), per case: pool start-up, transfer, atomic write, report;
* the machine's load average, since other jobs change the parallel figures.
"""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

TEMPLATE = """
[hull]
builtin = "wigley3"
draught = 0.1875

[mass]
mass = "from_displacement"
kg = 0.15
radii_of_gyration = [0.12, 0.75, 0.75]

[environment]
rho = 1000.0

[conditions]
froude_numbers = [0.2]
wave_directions = [180.0]
wavelength_over_length = [0.6, 0.9, 1.2, 1.6, 2.2, 3.0]

[roll_damping]
method = "linear"
fraction_critical = 0.05
"""


def make_cases(folder: Path, n: int) -> list[Path]:
    from striptheory.geometry.hull import Hull
    from striptheory.workflow.study import make_study, variants

    (folder / "template.toml").write_text(TEMPLATE)
    # 5 lengths x 5 beams x 4 draughts x as many prismatic changes as n needs (2 for 200, 10 for 1,000)
    n_cp = max(2, int(np.ceil(n / 100)))
    study = variants(length=np.linspace(0.9, 1.1, 5), beam=np.linspace(0.85, 1.15, 5),
                     draught=np.linspace(0.9, 1.1, 4), delta_cp=np.linspace(0.0, 0.03, n_cp))[:n]
    return make_study(Hull.wigley(3, n_stations=21, n_waterlines=41), folder / "template.toml",
                      folder / "study", study)


def in_process(paths: list[Path], sample: int) -> dict:
    """Mean seconds per case of each stage, solving ``sample`` cases in this process."""
    from striptheory.workflow import batch
    from striptheory.hydro import stations as sections

    core = {"seconds": 0.0}
    original = sections.solve_sections

    def timed(*args, **kwargs):
        start = time.perf_counter()
        try:
            return original(*args, **kwargs)
        finally:
            core["seconds"] += time.perf_counter() - start

    sections.solve_sections = timed
    try:
        totals = np.zeros(3)
        for path in paths[:sample]:
            item = batch.BatchItem(path.parent.name, path, path.with_suffix(".nc"))
            out = batch.compute_case(item)
            totals += (out.read_seconds, out.solve_seconds, out.encode_seconds)
    finally:
        sections.solve_sections = original
    read, solve, encode = totals / sample
    core_per_case = core["seconds"] / sample
    return {"read": read, "core": core_per_case, "solve_rest": solve - core_per_case, "encode": encode,
            "total": read + solve + encode}


def timed_batch(study: Path, out: Path, workers: int):
    from striptheory.workflow.batch import run_batch

    if out.exists():
        shutil.rmtree(out)
    start = time.perf_counter()
    report = run_batch([study], out, workers=workers, progress=False, resume=False)
    wall = time.perf_counter() - start
    if report.failed:
        raise SystemExit(f"bench: {len(report.failed)} cases failed: {next(iter(report.failed.values()))}")
    return wall, len(report.finished), report


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", type=int, default=200)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--sample", type=int, default=20, help="cases timed in-process")
    parser.add_argument("--no-single", action="store_true",
                        help="skip the 1-worker batch (a 1,000-variant study: only the timed run on all workers)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench-batch-") as folder:
        folder = Path(folder)
        paths = make_cases(folder, args.variants)
        os.environ.setdefault("RAYON_NUM_THREADS", "1")  # like a batch worker: one core thread
        stages = in_process(paths, min(args.sample, len(paths)))
        load_before = os.getloadavg()[0]
        wall_1, n_1, report_1 = (None, 0, None) if args.no_single else timed_batch(folder / "study", folder / "out1", 1)
        wall_n, n_n, _ = timed_batch(folder / "study", folder / "outN", args.workers)
        load_after = os.getloadavg()[0]
    print(f"study: {len(paths)} variants of Wigley III, 1 speed x 1 direction x 6 wavelengths, 21 stations")
    if args.no_single:
        print(f"in-process per case: read {1e3 * stages['read']:.1f} ms, solve {1e3 * stages['core'] + 1e3 * stages['solve_rest']:.1f} ms, "
              f"NetCDF encode {1e3 * stages['encode']:.1f} ms")
        print(f"batch, {args.workers} workers: {wall_n:7.2f} s for {n_n} cases, {n_n / wall_n:6.2f} cases/s")
        print(f"machine load average {load_before:.2f} before, {load_after:.2f} after, on {os.cpu_count()} cores")
        return
    rate_1, rate_n = n_1 / wall_1, n_n / wall_n
    print(f"in-process per case: read {1e3 * stages['read']:.1f} ms, core {1e3 * stages['core']:.1f} ms, "
          f"rest of solve {1e3 * stages['solve_rest']:.1f} ms, NetCDF encode {1e3 * stages['encode']:.1f} ms "
          f"(total {1e3 * stages['total']:.1f} ms; outside the core {1e3 * (stages['total'] - stages['core']):.1f} ms "
          f"= {100 * (1 - stages['core'] / stages['total']):.0f} %)")
    print(f"batch, 1 worker:  {wall_1:7.2f} s, {rate_1:6.2f} cases/s")
    print(f"batch, {args.workers} workers: {wall_n:7.2f} s, {rate_n:6.2f} cases/s, "
          f"parallel efficiency {rate_n / (args.workers * rate_1):.2f} (speed-up {rate_n / rate_1:.2f} on {args.workers} workers)")
    print(f"batch overhead per case outside the workers' case time (1 worker: pool start, transfer, "
          f"atomic write, report): {1e3 * (wall_1 - report_1.case_seconds) / n_1:.1f} ms")
    print(f"machine load average {load_before:.2f} before, {load_after:.2f} after, on {os.cpu_count()} cores "
          "(other jobs on the machine lower the parallel efficiency)")


if __name__ == "__main__":
    main()
