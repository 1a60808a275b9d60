"""The ``striptheory`` command line.

    striptheory run CASE.toml [-o RESULTS.nc] [--plots DIR | --no-plots] [--method exact [--diffraction haskind]]
    striptheory batch INPUTS... [-o OUTDIR] [--template CASE.toml] [-j N] [--scheduler ADDRESS] [--sea HS,TP]
    striptheory summary RESULTS.nc... --sea HS,TP [--sort COLUMN] [-o summary.csv]
    striptheory plot RESULTS.nc [-o DIR]
    striptheory export RESULTS.nc [--wamit STEM] [--rao-table FILE] [--csv VARIABLE FILE]
    striptheory study CASE.toml -o FOLDER [--length F...] [--beam F...] [--draught F...] [--delta-cp D...]
    striptheory operability CASE.toml [--results RESULTS.nc] [-o TABLE.csv] [--netcdf OUT.nc] [--plots DIR | --no-plots]
    striptheory simulate CASE.toml [--duration 3h] [--seed N] [-o sim.nc] [--plots DIR | --no-plots]
    striptheory hydrostatics CASE.toml|HULL [--draught T | --draughts START STOP NUM] [--trim T] [-o TABLE.csv]

Every command takes --quiet (warnings and results only, no progress bars) and --verbose (debug
messages). Messages go through ``logging`` (logger "striptheory"): information on stdout, warnings
and errors on stderr; progress bars (tqdm, with the time left) on stderr.

Subcommands are registered in ``SUBCOMMANDS`` (name -> function adding its parser); ``batch``
and ``plot`` are added there by their modules.
"""

from __future__ import annotations

import argparse
import atexit
import gc
import logging
import math
import os
import sys
import time
from pathlib import Path

from striptheory.errors import StripTheoryError
from striptheory.progress import LOGGER


def _add_run(subparsers):
    p = subparsers.add_parser(
        "run",
        help="solve one case file: motions for all its speeds, wave directions and frequencies",
        description=(
            "Solve a TOML case file (hull, loading, speeds, wave directions, frequencies; see "
            "docs/case-file.md) with strip theory and write the results dataset (NetCDF: RAOs, "
            "added mass, damping, restoring, exciting forces, natural periods, point motions). "
            "Complex values are stored split along a trailing 're'/'im' dimension; "
            "striptheory.read_results restores them."
        ),
        epilog=(
            "examples:\n"
            "  striptheory run hulls/s175/case.toml -o s175.nc\n"
            "  striptheory run case.toml --no-plots --method exact --diffraction haskind\n"
            "Conventions: time factor exp(+i omega_e t), phases lead the wave crest at the origin (on "
            "the waterplane above G); wave_direction 180 = head seas; rotations per wave slope."
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("case", type=Path, help="the case file (TOML)")
    p.add_argument("-o", "--output", type=Path, default=None,
                   help="results file (.nc); default the case's [output] file (inside the case's folder), "
                        "else CASE.nc beside the case")
    p.add_argument("--plots", type=Path, default=None, metavar="DIR",
                   help="directory for RAO figures (PNG); default beside the results file")
    p.add_argument("--no-plots", action="store_true", help="do not write RAO figures")
    p.add_argument("--method", choices=("auto", "grid", "exact"), default="auto",
                   help="sections on per-station frequency grids with Haskind exciting forces (grid), or solved "
                        "at every exact encounter frequency (exact, the reference); auto (default) takes the grids "
                        "when the case has more distinct encounter frequencies than a grid has nodes")
    p.add_argument("--diffraction", choices=("direct", "haskind"), default=None,
                   help="with --method exact: diffraction force from the direct 2-D solution (default there) or "
                        "Haskind's relation; the grid method always uses Haskind's")
    _add_outside_option(p, "its hull file and its [output] file")
    _add_verbosity(p, "no progress bar and no summary")
    p.set_defaults(func=run)
    return p


def _add_verbosity(p, quiet_help="no progress bar; warnings and results only"):
    """--quiet and --verbose, on every command (the logging level; progress bars off with --quiet)."""
    group = p.add_mutually_exclusive_group()
    group.add_argument("-q", "--quiet", action="store_true", help=quiet_help)
    group.add_argument("-v", "--verbose", action="store_true", help="debug messages too")


def _add_outside_option(p, what):
    p.add_argument("--allow-outside-folder", action="store_true",
                   help=f"let a case file name {what} outside the case file's own folder (absolute paths, "
                        f"'..', links out of it); without it they must be in that folder or below it")


def _add_batch(subparsers):
    p = subparsers.add_parser(
        "batch",
        help="solve many case files (or hull files with one case template) in parallel, resumably",
        description=(
            "Solve every case file in folders/globs (a folder gives its *.toml and its sub-folders' "
            "case.toml), or, with --template, every hull file combined with one template case. Cases run "
            "in parallel worker processes (or on a Dask cluster); each results file OUTDIR/NAME.nc is "
            "written atomically, failures are reported with their message and the batch goes on, and "
            "a second run skips cases whose results are complete and from the same inputs. With --sea, "
            "a summary table (OUTDIR/summary.csv) of natural periods, peak RAOs, significant motions, "
            "point accelerations and deck-wetness/slamming rates is printed and written."
        ),
        epilog=(
            "examples:\n"
            "  striptheory batch study/ -o results/ --sea 3,9 --sea 5,11 --sort sig_pitch_deg\n"
            "  striptheory batch 'hulls/*.csv' --template case.toml -o results/ -j 4\n"
            "  striptheory batch study/ -o results/ --scheduler tcp://10.0.0.5:8786   (trusted network only)\n"
            "  striptheory batch study/ -o results/ --scheduler tls://10.0.0.5:8786 \\\n"
            "      --tls-ca-file ca.pem --tls-cert client.pem --tls-key client.key\n"
            "exit status: 0 all cases done, 3 some failed (see OUTDIR/batch_report.json), "
            "4 stopped because a results file or the report could not be written (full disk), "
            "130 interrupted (run again to resume)."
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("inputs", nargs="+", help="case files, hull files (with --template), folders or globs")
    p.add_argument("-o", "--output", type=Path, default=Path("results"),
                   help="folder for the results files (default: ./results)")
    p.add_argument("--template", type=Path, default=None, help="case file applied to every hull file")
    p.add_argument("-j", "--workers", type=int, default=None, help="parallel processes (default: all cores)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on a Dask cluster: its scheduler address, or 'local' for a local Dask cluster "
                        "(workers read the inputs at the same paths; results come back here)")
    p.add_argument("--tls-ca-file", type=Path, default=None, metavar="PEM",
                   help="with a tls:// scheduler: the authority that signed the cluster's certificates "
                        "(without TLS, tcp:// trusts everyone who can reach the scheduler: README)")
    p.add_argument("--tls-cert", type=Path, default=None, metavar="PEM",
                   help="this client's certificate (may hold its key), for a scheduler that admits only known clients")
    p.add_argument("--tls-key", type=Path, default=None, metavar="PEM", help="the private key of --tls-cert")
    p.add_argument("--no-resume", action="store_true", help="recompute cases whose results exist")
    _add_outside_option(p, "hull files")
    p.add_argument("--relative", action="store_true",
                   help="also compute the relative motion at the cases' points (incident, diffracted, radiated waves)")
    _add_summary_options(p)
    _add_verbosity(p, "no progress bar")
    p.set_defaults(func=batch)
    return p


def _add_summary_options(p, sea_required=False):
    p.add_argument("--sea", action="append", default=[], metavar="HS,TP[,GAMMA]", required=sea_required,
                   help=("required, at least one: " if sea_required else "") +
                        "sea state for the summary (m, s; JONSWAP gamma, default 1 = Bretschneider); repeatable")
    p.add_argument("--points", nargs="*", default=None, help="points of the summary (default: all)")
    p.add_argument("--sort", default=None, metavar="COLUMN", help="sort the summary by this column")
    p.add_argument("--descending", action="store_true", help="sort from the largest value")
    p.add_argument("--fin-baseline", action="append", default=[], metavar="CASE=BASELINE",
                   help="fin benefit of CASE against BASELINE (the same case without fins); repeatable")


def _summary_rows(paths, args):
    from striptheory.workflow import summary as table
    from striptheory.errors import InputError

    seas = [table.parse_sea_state(text) for text in args.sea]
    baselines = {}
    for pair in args.fin_baseline:
        if "=" not in pair:
            raise InputError(f"--fin-baseline {pair!r}: expected CASE=BASELINE")
        case, baseline = pair.split("=", 1)
        baselines[case] = baseline
    return table.summarise(paths, seas, points=args.points, fin_baselines=baselines, sort_by=args.sort,
                           descending=args.descending)


def _print_summary(rows, path):
    from striptheory.workflow import summary as table

    table.write_csv(rows, path)
    print(table.format_table(rows))
    LOGGER.info(f"wrote {path}")


def batch(args) -> int:
    import functools

    from striptheory.workflow import batch as batches

    compute = functools.partial(batches.compute_case, relative=True) if args.relative else batches.compute_case
    tls = (args.tls_ca_file, args.tls_cert, args.tls_key)
    security = batches.tls_security(*tls) if any(t is not None for t in tls) else None
    try:
        report = batches.run_batch(args.inputs, args.output, template=args.template, workers=args.workers,
                                   scheduler=args.scheduler, resume=not args.no_resume,
                                   progress=not args.quiet, compute=compute,
                                   allow_outside_folder=args.allow_outside_folder, security=security)
    except batches.BatchInterrupted as exc:
        print(f"striptheory: {exc}; finished results are kept, run again to resume", file=sys.stderr)
        return 130
    except batches.BatchOutputError as exc:
        print(f"striptheory: error: {exc}\nfinished results are kept; free space (or fix the folder) "
              f"and run again to resume", file=sys.stderr)
        return 4
    print(report.describe())
    done = [args.output / f"{name}.nc" for name in report.finished + report.skipped]
    if args.sea and done:
        _print_summary(_summary_rows(done, args), args.output / "summary.csv")
    return 3 if report.failed else 0


def _add_summary(subparsers):
    p = subparsers.add_parser(
        "summary",
        help="summary table of results files: natural periods, peak RAOs, significant values, rates",
        description=("Print and write (CSV) the designers' summary of results files in the given sea states. "
                     "--sea HS,TP is required (at least one sea state; repeat it for more)."),
        epilog="example:\n  striptheory summary results/*.nc --sea 3,9 --sort sig_roll_deg --descending -o summary.csv",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("results", nargs="+", type=Path, help="results files (.nc)")
    p.add_argument("-o", "--output", type=Path, default=Path("summary.csv"), help="CSV file (default summary.csv)")
    _add_summary_options(p, sea_required=True)
    _add_verbosity(p)
    p.set_defaults(func=summary_command)
    return p


def summary_command(args) -> int:
    from striptheory.errors import InputError

    if not args.sea:
        raise InputError("summary: give at least one --sea HS,TP")
    _print_summary(_summary_rows(args.results, args), args.output)
    return 0


def _add_plot(subparsers):
    p = subparsers.add_parser(
        "plot",
        help="PNG figures from a results file",
        description=(
            "Write PNGs from a results file: RAOs by speed and by wave direction, added mass and "
            "damping, the body plan (when the case file named in the results exists), relative "
            "motion along the hull, deck-wetness and slamming rates against the sea state, polar "
            "plots of significant heave, roll and pitch against the wave direction."
        ),
        epilog="example:\n  striptheory plot results/s175.nc -o figures/ --sea 4,10",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("results", type=Path, help="results file (.nc)")
    p.add_argument("-o", "--output", type=Path, default=None, help="folder for the PNGs (default: beside the results)")
    p.add_argument("--sea", default=None, metavar="HS,TP[,GAMMA]",
                   help="sea state of the polar plots (default Hs = L/50, peak wavelength L)")
    _add_verbosity(p)
    p.set_defaults(func=plot)
    return p


def plot(args) -> int:
    from striptheory.plots.results import write_plots
    from striptheory.workflow.summary import parse_sea_state

    sea = parse_sea_state(args.sea) if args.sea else None
    written = write_plots(args.results, args.output or args.results.parent, polar_sea=sea)
    LOGGER.info("wrote " + ", ".join(str(p) for p in written))
    return 0


def _add_export(subparsers):
    p = subparsers.add_parser(
        "export",
        help="WAMIT .1/.3/.4/.hst files, an OrcaFlex-style RAO table, or a CSV of any variable",
        description=(
            "Export a results file. --wamit STEM writes STEM.1 (added mass, damping), .3 (exciting "
            "forces), .4 (RAOs), .hst (restoring) at zero speed in WAMIT's normalisation with length "
            "scale --ulen, and STEM.conventions.txt. --rao-table FILE writes amplitude and phase lag "
            "per mode (rotations deg/m), its convention in '#' lines. --csv VARIABLE FILE writes one "
            "variable as a long table."
        ),
        epilog=(
            "examples:\n"
            "  striptheory export barge.nc --wamit wamit/barge --ulen 1\n"
            "  striptheory export s175.nc --rao-table s175_rao.csv --csv added_mass s175_A.csv"
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("results", type=Path, help="results file (.nc)")
    p.add_argument("--wamit", type=Path, default=None, metavar="STEM", help="WAMIT files STEM.1, .3, .4, .hst")
    p.add_argument("--ulen", type=float, default=1.0, help="WAMIT length scale ULEN, m (default 1)")
    p.add_argument("--rao-table", type=Path, default=None, metavar="FILE",
                   help="OrcaFlex-style RAO table (CSV, a speed column; the RAO origin in its header)")
    p.add_argument("--per-speed", action="store_true",
                   help="with --rao-table: one table per speed, FILE_speed<i>.csv")
    p.add_argument("--csv", nargs=2, action="append", default=[], metavar=("VARIABLE", "FILE"),
                   help="one variable as CSV; repeatable")
    _add_verbosity(p)
    p.set_defaults(func=export_command)
    return p


def export_command(args) -> int:
    from striptheory.workflow import export
    from striptheory.errors import InputError
    from striptheory.workflow.results import read_results

    if args.wamit is None and args.rao_table is None and not args.csv:
        raise InputError("export: choose at least one of --wamit STEM, --rao-table FILE, --csv VARIABLE FILE")
    ds = read_results(args.results)
    written = []
    if args.wamit is not None:
        written += export.write_wamit(ds, args.wamit, ulen=args.ulen)
    if args.rao_table is not None:
        table = export.write_rao_table(ds, args.rao_table, per_speed=args.per_speed)
        written += table if isinstance(table, list) else [table]
    for name, path in args.csv:
        written.append(export.write_variable_csv(ds, name, path))
    LOGGER.info("wrote " + ", ".join(str(p) for p in written))
    return 0


def _add_study(subparsers):
    p = subparsers.add_parser(
        "study",
        help="generate a design study: case files for variants of one hull (length, beam, draught, Cp)",
        description=(
            "Write one folder per combination of the factors with the varied hull (hull.csv) and its "
            "case file (case.toml: the template with draught, KG, radii and points scaled, and the variant "
            "kept in equilibrium by --equilibrium), ready for 'striptheory batch'. The parent hull is the template's unless --hull is "
            "given. --delta-cp changes the prismatic coefficient at the design draught by a "
            "Lackenby-type station shift of each half body (striptheory.geometry.variation)."
        ),
        epilog=(
            "example:\n"
            "  striptheory study case.toml -o study/ --length 0.9 1 1.1 --beam 0.95 1.05 --delta-cp 0 0.02\n"
            "  striptheory batch study/ -o results/ --sea 3,9"
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("template", type=Path, help="the case file of the parent (its [hull] draught is the design draught)")
    p.add_argument("-o", "--output", type=Path, required=True, help="folder for the study")
    p.add_argument("--hull", type=Path, default=None, help="parent hull file (default: the template's hull)")
    _add_outside_option(p, "its hull file")
    for name, what in (("length", "length"), ("beam", "beam"), ("draught", "draught (whole section height)")):
        p.add_argument(f"--{name}", type=float, nargs="+", default=[1.0], metavar="FACTOR",
                       help=f"factors on the {what} (default 1)")
    p.add_argument("--delta-cp", type=float, nargs="+", default=[0.0], metavar="DCP",
                   help="changes of the prismatic coefficient (default 0)")
    p.add_argument("--equilibrium", choices=("mass", "draught", "none"), default="mass",
                   help="keep each variant floating: its mass follows its displacement (mass, default), its "
                        "draught follows its scaled mass (draught), or neither (none: the cases warn when they "
                        "differ); each case file states which")
    _add_verbosity(p)
    p.set_defaults(func=study)
    return p


def study(args) -> int:
    from striptheory.workflow.case import Case
    from striptheory.workflow.study import make_study, variants

    parent = args.hull if args.hull is not None else Case.read(
        args.template, allow_outside_folder=args.allow_outside_folder).hull
    paths = make_study(parent, args.template, args.output,
                       variants(args.length, args.beam, args.draught, args.delta_cp),
                       equilibrium=args.equilibrium)
    LOGGER.info(f"wrote {len(paths)} case files under {args.output}")
    return 0


def _add_operability(subparsers):
    p = subparsers.add_parser(
        "operability",
        help="per cent of time the seakeeping criteria are met per speed and heading in a wave climate",
        description=(
            "Solve a case (or read its results file), then evaluate its seakeeping criteria (NORDFORSK 1987 "
            "by default: rms accelerations at the FP and bridge, rms roll and pitch, slamming, deck wetness "
            "and propeller emergence probabilities, motion sickness) over a wave scatter diagram (IACS Rec. 34 "
            "North Atlantic by default), long- or short-crested: the per cent of time each criterion and all "
            "together are met per speed and wave direction, and the limiting Hs per period. Settings come from "
            "the case's [operability] table (docs/operability.md)."
        ),
        epilog=(
            "examples:\n"
            "  striptheory operability hulls/s175/operability.toml -o s175_operability.csv\n"
            "  striptheory operability case.toml --results case.nc --scatter my_area.csv --long-crested\n"
            "wave_direction is the direction the waves travel (180 = head seas); speeds in m/s."
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("case", type=Path, help="the case file (TOML) with its [operability] table and [[points]]")
    p.add_argument("--results", type=Path, default=None, help="a results file of the case (skips the solve)")
    p.add_argument("-o", "--output", type=Path, default=None,
                   help="operability table (CSV); default CASE_operability.csv beside the case")
    p.add_argument("--netcdf", type=Path, default=None, help="also write the whole operability dataset (NetCDF)")
    p.add_argument("--scatter", default=None, metavar="FILE|iacs34", help="scatter diagram (overrides the case's)")
    crest = p.add_mutually_exclusive_group()
    crest.add_argument("--spreading", type=float, default=None, metavar="N", help="cos^N spreading (overrides)")
    crest.add_argument("--long-crested", action="store_true", help="long-crested seas (overrides)")
    p.add_argument("--plots", type=Path, default=None, metavar="DIR", help="folder for the polar diagrams (PNG)")
    p.add_argument("--no-plots", action="store_true", help="do not draw the polar diagrams")
    _add_verbosity(p)
    p.set_defaults(func=operability)
    return p


def operability(args) -> int:
    import csv

    from striptheory.workflow.case import Case
    from striptheory.workflow.operability import case_operability, operability_settings, operability_table
    from striptheory.workflow.results import read_results

    case = Case.read(args.case)
    table = None
    if args.scatter is not None or args.spreading is not None or args.long_crested:
        from striptheory.workflow.operability import read_operability_table

        table = dict(read_operability_table(case))
        if args.scatter is not None:
            table["scatter"] = args.scatter if args.scatter == "iacs34" else str(Path(args.scatter).resolve())
        if args.spreading is not None:
            table["spreading"] = args.spreading
        if args.long_crested:
            table["spreading"] = "long-crested"
    settings = operability_settings(case, table)
    motions = read_results(args.results) if args.results is not None else None
    start = time.perf_counter()
    ds = case_operability(case, motions, settings=settings, progress=None if args.quiet else True)
    elapsed = time.perf_counter() - start
    rows = operability_table(ds)
    output = args.output or args.case.with_name(args.case.stem + "_operability.csv")
    Path(output).parent.mkdir(parents=True, exist_ok=True)
    with open(output, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    written = [output]
    if args.netcdf is not None:
        out = ds.copy()
        out["met"] = out["met"].astype("int8")
        out.attrs = {k: str(v) for k, v in out.attrs.items()}
        out.to_netcdf(args.netcdf)
        written.append(args.netcdf)
    if not args.no_plots:
        from striptheory.plots.operability import write_operability_plots

        written += write_operability_plots(ds, args.plots or Path(output).parent, stem=Path(output).stem)
    print(f"{ds.attrs.get('hull', 'hull')}: {ds.attrs['scatter']}, {ds.attrs['spreading']}, "
          f"{ds.attrs['spectrum']} spectrum, {ds.sizes['criterion']} criteria ({elapsed:.2f} s)")
    for c in range(ds.sizes["criterion"]):
        print(f"  {ds['criterion'].values[c]}: {ds['statistic'].values[c]} <= {ds['limit'].values[c]:.4g} "
              f"({ds['source'].values[c]})")
    if ds.attrs.get("skipped_criteria"):
        print(f"  not evaluated: {ds.attrs['skipped_criteria']}")
    header = "  speed m/s  " + " ".join(f"{mu:>6g}" for mu in ds["wave_direction"].values)
    print("all criteria met, % of time; columns: wave direction (deg, 180 = head seas)")
    print(header)
    for s, U in enumerate(ds["speed"].values):
        print(f"  {U:9.3g}  " + " ".join(f"{v:6.1f}" for v in ds["operability_all"].values[s]))
    LOGGER.info("wrote " + ", ".join(str(p) for p in written))
    return 0


def _add_simulate(subparsers):
    p = subparsers.add_parser(
        "simulate",
        help="time-domain simulation of a case's [time_domain] table (nonlinear fins, irregular waves)",
        description=(
            "Simulate a case in the time domain (docs/time-domain.md): the case is solved in the frequency "
            "domain at the [time_domain] speed, the radiation forces fitted as state-space memories, the "
            "waves of [time_domain.waves] built as seeded components and the motions stepped with the fins' "
            "stall, hysteresis, drag and actuator limits. Writes a NetCDF dataset of time series and "
            "statistics, and a time trace and a lift loop per fin pair."
        ),
        epilog=(
            "examples:\n"
            "  striptheory simulate hulls/motor_yacht/case.toml --duration 3h --seed 1 -o sim.nc\n"
            "  striptheory simulate case.toml --duration 20min --no-plots"
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("case", type=Path, help="the case file (TOML) with a [time_domain] table")
    p.add_argument("--duration", default=None, help="simulated time: seconds or with h, min, s (e.g. 3h); "
                   "default the case's")
    p.add_argument("--seed", type=int, default=None, help="random seed of the wave components; default the case's")
    p.add_argument("-o", "--output", type=Path, default=None, help="results file (.nc); default CASE_sim.nc")
    p.add_argument("--plots", type=Path, default=None, metavar="DIR", help="directory for the figures")
    p.add_argument("--no-plots", action="store_true", help="no figures")
    _add_verbosity(p, "no progress bar and no summary")
    p.set_defaults(func=simulate_command)
    return p


def simulate_command(args) -> int:
    from striptheory.workflow.case import Case
    from striptheory.workflow import simulate as sim

    case = Case.read(args.case)
    output = args.output or args.case.with_name(args.case.stem + "_sim.nc")
    Path(output).parent.mkdir(parents=True, exist_ok=True)
    overrides = {}
    if args.duration is not None:
        overrides["duration"] = sim.parse_duration(args.duration)
    if args.seed is not None:
        overrides["seed"] = args.seed
    ds, setup = sim.simulate(case, progress=not args.quiet, **overrides)
    stats = sim.statistics(ds, setup)
    ds.merge(stats.rename({k: f"statistics_{k}" for k in stats.data_vars})).to_netcdf(output)
    written = [Path(output)]
    if not args.no_plots:
        from striptheory.plots.simulation import lift_loop, time_trace

        folder = args.plots or Path(output).parent
        stem = Path(output).stem
        linear = sim.linear_time_series(setup, ds["time"].values)
        written.append(time_trace(ds, linear_roll=linear, path=Path(folder) / f"{stem}_trace.png"))
        for k, name in enumerate(ds["fin"].values):
            if str(name).endswith("/starboard"):
                continue  # one figure per pair (the port fin)
            area = setup.core_fins.dicts[k]["area"]
            safe = str(name).replace("/", "_").replace(" ", "_")
            written.append(lift_loop(ds, fin=k, area=area, density=case.rho, path=Path(folder) / f"{stem}_lift_{safe}.png"))
    if not args.quiet:
        print(sim.summary(ds, stats))
        LOGGER.info("wrote " + ", ".join(str(p) for p in written))
    return 0


def _period_text(period: float) -> str:
    # No undamped natural period exists where the restoring is not positive (e.g. GMt <= 0 in roll).
    return f"{period:.2f}" if math.isfinite(period) else "none (restoring not positive)"


#: |rao| below which a mode counts as not excited (round-off), as in the RAO plots.
NEGLIGIBLE_RAO = 1e-9
#: units of the summary's peak RAOs (the dataset's ``rao``)
RAO_UNITS = {"heave": "m/m", "roll": "rad/rad (per wave slope)", "pitch": "rad/rad (per wave slope)"}


def excitable_dofs(directions_deg) -> tuple[str, ...]:
    """The modes of heave, roll and pitch the wave directions can excite: roll (like sway and yaw)
    needs a wave with a side component, sin(mu) != 0; head and following seas only leave it at rest."""
    import numpy as np

    oblique = np.any(np.abs(np.sin(np.radians(np.asarray(directions_deg, dtype=float)))) > 1e-9)
    return ("heave", "roll", "pitch") if oblique else ("heave", "pitch")


def _table(header, rows) -> list[str]:
    widths = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]
    return ["    " + "  ".join(str(v).rjust(w) for v, w in zip(r, widths)) for r in [header] + rows]


def summary(ds, elapsed: float) -> str:
    """A short human-readable summary of a results dataset: the loading (displacement, GM_T,
    GM_L when the results carry them), the roll-damping model, the natural periods per speed in a
    table, and per speed the largest response of each mode the wave directions can excite (units
    per line; a largest value at the frequency grid's end is marked as no peak)."""
    from striptheory.workflow.summary import largest_response

    lines = [
        f"{ds.attrs.get('hull', 'hull')}: {ds.sizes['speed']} speeds x {ds.sizes['wave_direction']} wave directions "
        f"x {ds.sizes['omega']} frequencies solved in {elapsed:.2f} s"
        + (f" (method {ds.attrs['method']})" if ds.attrs.get("method") else ""),
    ]
    loading = []
    if "displacement" in ds.attrs:
        loading.append(f"displacement {float(ds.attrs['displacement']) / 1e3:.6g} t")
    for key, label in (("draught", "draught"), ("trim", "trim"), ("gm_t", "GM_T"), ("gm_l", "GM_L")):
        if key in ds.attrs and math.isfinite(float(ds.attrs[key])):
            loading.append(f"{label} {float(ds.attrs[key]):.4g} m")
    if loading:
        lines.append("  loading: " + ", ".join(loading))
    lines.append(f"  roll damping: {ds.attrs.get('roll_damping', 'unknown')}")
    dofs = excitable_dofs(ds["wave_direction"].values)
    lines.append("  natural periods (s, undamped):")
    rows = []
    for s, U in enumerate(ds["speed"].values):
        rows.append([f"{U:.3g}", f"{float(ds['froude_number'].values[s]):.3f}"]
                    + [_period_text(float(ds["natural_period"].isel(speed=s).sel(dof=dof)))
                       for dof in ("heave", "roll", "pitch")])
    lines += _table(["U (m/s)", "Fn", "heave", "roll", "pitch"], rows)
    if "roll" not in dofs:
        lines.append("  roll (with sway and yaw) is not excited: every wave direction is head or following seas")
    for s, U in enumerate(ds["speed"].values):
        fn = float(ds["froude_number"].values[s])
        lines.append(f"  U = {U:.3g} m/s (Fn {fn:.3f}): largest responses")
        for dof in dofs:
            rao = ds["rao"].isel(speed=s).sel(dof=dof).transpose("wave_direction", "omega").values
            value, (d, w), at_end = largest_response(rao, ds["omega"].values)
            if value < NEGLIGIBLE_RAO:
                lines.append(f"    |{dof}|: not excited")
                continue
            lam = float(ds["wavelength"].values[w]) / float(ds.attrs.get("length", 1.0))
            where = " (at the grid's end: not a peak, the response may grow beyond it)" if at_end else ""
            lines.append(
                f"    max |{dof}| {value:.3f} {RAO_UNITS[dof]} at {float(ds['wave_direction'].values[d]):g} deg, "
                f"lambda/L {lam:.2f}{where}"
            )
    return "\n".join(lines)


def run(args) -> int:
    from striptheory.workflow.case import Case
    from striptheory.workflow.solve import solve
    from striptheory.workflow.results import write_results

    case = Case.read(args.case, allow_outside_folder=args.allow_outside_folder)
    output = args.output if args.output is not None else case.results_path(args.allow_outside_folder)
    Path(output).parent.mkdir(parents=True, exist_ok=True)
    LOGGER.debug("solving %s: %d speeds x %d wave directions x %d frequencies", args.case, len(case.speeds),
                 len(case.wave_directions), len(case.omega))
    start = time.perf_counter()
    ds = solve(case, method=args.method, diffraction=args.diffraction, progress=None if args.quiet else True)
    elapsed = time.perf_counter() - start
    path = write_results(ds, output)
    written = [path]
    if not args.no_plots and case.output.get("plots", True):
        from striptheory.plots.motions import write_rao_plots

        written += write_rao_plots(ds, args.plots or Path(path).parent, stem=Path(path).stem)
    if not args.quiet:
        print(summary(ds, elapsed))
    LOGGER.info("wrote " + ", ".join(str(p) for p in written))
    return 0


def _add_hydrostatics(subparsers):
    p = subparsers.add_parser(
        "hydrostatics",
        help="hydrostatic table of a hull at a draught and trim, or over a range of draughts (CSV)",
        description=(
            "Hydrostatic particulars of a hull (a case file's, or a hull file: docs/case-file.md, "
            "hulls/README.md) at one draught and trim, or over a range of draughts: volume, displacement, "
            "LCB, KB, waterplane area, LCF, BM_T, BM_L, KM_T, KM_L, Cb, Cp, Cm, Cw, wetted surface, and with "
            "a KG the metacentric heights GM_T and GM_L. Lengths in m from the AP / above the base; trim "
            "by the stern positive. A case file gives the default draught, trim, KG and density."
        ),
        epilog=(
            "examples:\n"
            "  striptheory hydrostatics hulls/s175/case.toml\n"
            "  striptheory hydrostatics hulls/s175/s175_stations.csv --draughts 6 11 11 --kg 9.55 -o s175_hydrostatics.csv"
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("source", type=Path, help="a case file (.toml) or a hull file")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--draught", type=float, default=None, help="mean draught at Lpp/2, m (default the case's)")
    where.add_argument("--draughts", type=float, nargs=3, default=None, metavar=("START", "STOP", "NUM"),
                       help="a range of draughts, m: NUM values from START to STOP")
    p.add_argument("--trim", type=float, default=None, help="trim, m by the stern (default the case's, else 0)")
    p.add_argument("--kg", type=float, default=None, help="VCG above base, m, for GM_T and GM_L (default the case's)")
    p.add_argument("--rho", type=float, default=None, help="water density, kg/m^3 (default the case's, else 1025)")
    p.add_argument("-o", "--output", type=Path, default=None, help="write the table as CSV")
    _add_outside_option(p, "its hull file")
    _add_verbosity(p)
    p.set_defaults(func=hydrostatics_command)
    return p


def hydrostatics_command(args) -> int:
    import numpy as np

    from striptheory.errors import InputError
    from striptheory.workflow.hydrostatics import format_hydrostatics, hydrostatics_rows, write_hydrostatics_csv

    draught = trim = kg = rho = None
    if args.source.suffix.lower() == ".toml":
        from striptheory.workflow.case import Case

        case = Case.read(args.source, allow_outside_folder=args.allow_outside_folder)
        hull, draught, trim, kg, rho = case.hull, case.draught, case.trim, float(case.mass.cog[2]), case.rho
    else:
        from striptheory.geometry.hull import Hull

        hull = Hull.read(args.source)
    trim = args.trim if args.trim is not None else (trim or 0.0)
    kg = args.kg if args.kg is not None else kg
    rho = args.rho if args.rho is not None else (rho or 1025.0)
    if args.draughts is not None:
        start, stop, num = args.draughts
        if num != int(num) or num < 1:
            raise InputError(f"--draughts NUM = {num!r}: expected a whole number >= 1")
        draughts = np.linspace(start, stop, int(num))
    elif args.draught is not None:
        draughts = np.array([args.draught])
    elif draught is not None:
        draughts = np.array([draught])
    else:
        raise InputError(f"{args.source}: a hull file has no draught: give --draught T or --draughts START STOP NUM")
    rows = hydrostatics_rows(hull, draughts, trim=trim, kg=kg, rho=rho)
    print(format_hydrostatics(rows, hull.name))
    if args.output is not None:
        LOGGER.info(f"wrote {write_hydrostatics_csv(rows, args.output)}")
    return 0


SUBCOMMANDS = {"run": _add_run, "batch": _add_batch, "summary": _add_summary, "plot": _add_plot,
               "export": _add_export, "study": _add_study, "operability": _add_operability,
               "simulate": _add_simulate, "hydrostatics": _add_hydrostatics}


def _version() -> str:
    from striptheory._core import __version__

    return __version__


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="striptheory",
        description="Strip-theory seakeeping: sections, motions, fins and statistics of ships in waves.",
        epilog="Every command takes --quiet and --verbose; 'striptheory COMMAND --help' explains its options.",
    )
    parser.add_argument("--version", action="version", version=f"striptheory {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for add in SUBCOMMANDS.values():
        add(sub)
    return parser


class _Below(logging.Filter):
    def __init__(self, level):
        super().__init__()
        self.level = level

    def filter(self, record):
        return record.levelno < self.level


def configure_logging(quiet: bool = False, verbose: bool = False) -> None:
    """The command line's logging: INFO messages (or DEBUG with ``verbose``; none below WARNING
    with ``quiet``) on stdout, warnings and errors on stderr. The library's ``warnings.warn``
    (physics or input caveats) keep Python's own mechanism, so callers can filter or catch them."""
    level = logging.WARNING if quiet else logging.DEBUG if verbose else logging.INFO
    out = logging.StreamHandler(sys.stdout)
    out.addFilter(_Below(logging.WARNING))
    out.setFormatter(logging.Formatter("%(message)s"))
    err = logging.StreamHandler(sys.stderr)
    err.setLevel(logging.WARNING)
    err.setFormatter(logging.Formatter("striptheory: %(levelname)s: %(message)s"))
    for old in [h for h in LOGGER.handlers if getattr(h, "_striptheory_cli", False)]:
        LOGGER.removeHandler(old)
    for handler in (out, err):
        handler._striptheory_cli = True
        LOGGER.addHandler(handler)
    LOGGER.setLevel(level)
    LOGGER.propagate = False


def _no_collection_at_exit() -> None:
    """At exit, before the interpreter's teardown: its garbage collections would walk every object of
    numpy, pandas and xarray (0.15 s of a `run`, 0.25 s with dask imported) that the system frees
    with the process anyway. Files are closed by then (every writer closes its own)."""
    gc.freeze()


def main(argv=None) -> int:
    atexit.unregister(_no_collection_at_exit)     # once per process, however often main runs
    atexit.register(_no_collection_at_exit)
    if "numpy" not in sys.modules:
        # one BLAS thread per process, as hydro.motions solves (small products; the parallelism is the
        # core's threads and the batch's processes), chosen before numpy loads OpenBLAS: starting its
        # thread pool costs 0.1 s of CPU. An explicit setting is kept.
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    configure_logging(getattr(args, "quiet", False), getattr(args, "verbose", False))
    try:
        return args.func(args)
    except StripTheoryError as exc:
        print(f"striptheory: error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:      # unreadable input or unwritable output: say which file, no traceback
        where = f": {exc.filename}" if exc.filename else " (no file name given by the system)"
        print(f"striptheory: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
