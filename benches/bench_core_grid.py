"""The core's share of the standard case on one core: the exact calls the grid path makes to the
core (its kept `_core.RadiationGridSolver` and that solver's `solve` calls, recorded during one
solve of the standard case: Wigley I, 21 sections, PDStrip's grid, see bench_standard.py),
replayed alone and timed as the process's CPU time (fastest of --repeat), with this checkout's
compiled core and, given --baseline, with another build of it (for instance main's) loaded beside
it in the same process, so that both figures come from the same run and the same machine load; a
baseline without the kept solver answers each solve call by `solve_radiation_grids` (panelling the
sections each time, as the grid path did before). With a baseline the results are compared too
(largest difference relative to each array's largest entry).

    python benches/bench_core_grid.py
    python benches/bench_core_grid.py --baseline /path/to/main/python/striptheory/_core.abi3.so
"""

from __future__ import annotations

import os

for _var in ("RAYON_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import importlib.util  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_standard import wigley_case  # noqa: E402


def recorded_calls():
    """[(constructor args, [solve args, ...])] of every kept solver of one grid-path solve."""
    import striptheory._core as core
    from striptheory.workflow.solve import solve

    sessions = []
    original = core.RadiationGridSolver

    class Recording:
        def __init__(self, *a):
            self.kept, self.calls = original(*a), []
            sessions.append((a, self.calls))

        def solve(self, *a):
            self.calls.append(a)
            return self.kept.solve(*a)

    core.RadiationGridSolver = Recording
    try:
        solve(wigley_case(), method="grid")
    finally:
        core.RadiationGridSolver = original
    return sessions


def load_core(path: str):
    """A second build of the compiled core, loaded from its file beside the installed one."""
    spec = importlib.util.spec_from_file_location("striptheory._core", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def replay_once(core, sessions):
    """The results of every recorded solve call, on ``core``'s kept solver or, a build without
    one, by solve_radiation_grids per call."""
    out = []
    for (sections, panels, remove_irregular, richardson, max_panels, parallel), calls in sessions:
        if hasattr(core, "RadiationGridSolver"):
            kept = core.RadiationGridSolver(sections, panels, remove_irregular, richardson, max_panels, parallel)
            out += [kept.solve(*c) for c in calls]
        else:
            out += [core.solve_radiation_grids(sections, omegas, rho, g, panels, remove_irregular, richardson,
                                               max_panels, par) for omegas, rho, g, par in calls]
    return out


def replay(core, sessions, repeat):
    """(fastest CPU time of all calls in s, the last results)."""
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.process_time()
        out = replay_once(core, sessions)
        best = min(best, time.process_time() - t0)
    return best, out


def largest_difference(a, b, path=""):
    """(largest |a - b| / max|b| over every array of two results (nested lists and dicts), where)."""
    if isinstance(a, dict):
        return max((largest_difference(a[k], b[k], f"{path}/{k}") for k in a), default=(0.0, path))
    if isinstance(a, (list, tuple)):
        return max((largest_difference(x, y, f"{path}[{i}]") for i, (x, y) in enumerate(zip(a, b))), default=(0.0, path))
    if a is None:
        return 0.0, path
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind not in "fc" or a.size == 0:
        return (0.0 if np.array_equal(a, b) else np.inf), path
    scale = np.max(np.abs(b))
    return (float(np.max(np.abs(a - b)) / scale) if scale > 0 else float(np.max(np.abs(a)))), path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", help="path of another build of striptheory/_core.abi3.so")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)

    import striptheory._core as core

    calls = recorded_calls()
    nodes = sum(len(np.asarray(o)) for _, solves in calls for c in solves for o in c[0])
    print(f"standard case (Wigley I, PDStrip grid): {len(calls)} kept solver(s), "
          f"{sum(len(solves) for _, solves in calls)} solve call(s), {nodes} grid nodes")
    cores = [("this checkout", core)]
    if args.baseline:
        cores.append(("baseline " + args.baseline, load_core(args.baseline)))
    results = []
    for _ in range(2):  # alternate, so that a change of machine load hits both
        for label, c in cores:
            t, out = replay(c, calls, args.repeat)
            results.append((label, t, out))
    for label, _ in cores:
        t = min(r[1] for r in results if r[0] == label)
        print(f"  core time, {label}: {t:.3f} s ({1e3 * t / max(nodes, 1):.3f} ms a node)")
    if args.baseline:
        t_new = min(r[1] for r in results if r[0] == cores[0][0])
        t_base = min(r[1] for r in results if r[0] == cores[1][0])
        diff, where = largest_difference(results[0][2], results[1][2])
        print(f"  ratio baseline / this checkout: {t_base / t_new:.2f}; largest difference of the results: "
              f"{diff:.1e} of the array's largest entry (call{where})")


if __name__ == "__main__":
    main()
