"""Typing and packaging facts: the compiled core's stub agrees with the built module (mypy's
stubtest), the package is marked typed, and the wheel's Python tag agrees with the README."""

import importlib.util
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "python" / "striptheory"


def test_the_package_is_marked_typed_and_ships_a_stub_of_the_core():
    assert (PACKAGE / "py.typed").is_file()
    assert (PACKAGE / "_core.pyi").is_file()


@pytest.mark.skipif(importlib.util.find_spec("mypy") is None, reason="mypy (test extras) is not installed")
@pytest.mark.skipif(importlib.util.find_spec("striptheory._core") is None, reason="needs the built core")
def test_stubtest_finds_the_core_stub_consistent_with_the_built_module(tmp_path):
    import striptheory._core as core

    # stubtest reads the stub beside the module it imports: put the built module's folder first on
    # the path, and keep mypy's cache out of it
    where = Path(core.__file__).parent.parent
    (tmp_path / "none.ini").write_text("[mypy]\n")
    out = subprocess.run([sys.executable, "-m", "mypy.stubtest", "striptheory._core",
                          "--mypy-config-file", str(tmp_path / "none.ini")],
                         capture_output=True, text=True, cwd=tmp_path, timeout=300,
                         env={"PYTHONPATH": str(where), "PATH": "/usr/bin:/bin", "MYPY_CACHE_DIR": str(tmp_path / "cache")})
    assert out.returncode == 0, out.stdout + out.stderr


def test_the_wheels_python_tag_agrees_with_the_readme_and_pyproject():
    readme = (ROOT / "README.md").read_text()
    needed = re.search(r"Needs Python >= (\d+)\.(\d+)", readme)
    assert needed, "README states no Python requirement"
    major, minor = needed.groups()
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert pyproject["project"]["requires-python"] == f">={major}.{minor}"
    binding = tomllib.loads((ROOT / "crates" / "strip-py" / "Cargo.toml").read_text())
    features = binding["dependencies"]["pyo3"]["features"]
    abi3 = [f for f in features if f.startswith("abi3-py")]
    assert abi3 == [f"abi3-py{major}{minor}"], f"pyo3 builds {abi3}; the README needs Python >= {major}.{minor}"
