"""The installed package exposes the compiled core and the documented error family."""

import striptheory as st


def test_core_extension_reports_the_package_version():
    assert st.__version__.count(".") == 2


def test_input_errors_are_value_errors_so_callers_can_catch_either():
    assert issubclass(st.GeometryError, ValueError)
    assert issubclass(st.InputError, st.StripTheoryError)
    assert not issubclass(st.NumericalError, ValueError)


def _modules_loaded_by(code: str, dotted: bool = False) -> set[str]:
    """Top-level module names (every dotted name with ``dotted``) in sys.modules after running
    ``code`` in a fresh interpreter."""
    import json
    import os
    import subprocess
    import sys

    name = "m" if dotted else "m.split('.')[0]"
    script = code + f"\nimport json, sys\nprint(json.dumps(sorted({{{name} for m in sys.modules}})))"
    env = dict(os.environ)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True, env=env,
                         cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


def test_importing_the_package_loads_no_heavy_dependency():
    loaded = _modules_loaded_by("import striptheory")
    assert not loaded & {"xarray", "scipy", "matplotlib", "dask", "netCDF4", "pandas"}


def test_every_public_name_is_reachable_and_listed():
    for name in st.__all__:
        assert getattr(st, name) is not None
    assert set(st.__all__) <= set(dir(st))


def test_run_without_plots_never_imports_matplotlib_nor_the_slow_scipy_modules(tmp_path):
    # as installed by the README's run command: without dask (the test extras install it, and
    # xarray's first Variable imports dask.array, which imports scipy.fft and scipy.special)
    loaded = _modules_loaded_by(
        "import sys\nsys.modules['dask'] = sys.modules['distributed'] = None\n"
        "from striptheory import cli\n"
        f"assert cli.main(['run', 'hulls/wigley1/case.toml', '-o', {str(tmp_path / 'w.nc')!r}, '--no-plots', "
        "'--quiet']) == 0", dotted=True
    )
    assert "xarray" in loaded          # it did run the case
    assert "matplotlib" not in loaded
    # scipy's integrate, interpolate and special take over a second to import together, more than
    # the run: the run path integrates, interpolates offsets and forms spectra with its own code
    assert not loaded & {"scipy.integrate", "scipy.interpolate", "scipy.special", "scipy.optimize"}
