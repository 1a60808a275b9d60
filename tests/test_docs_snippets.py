"""Every ```python block of README.md and docs/*.md runs as written (from a fresh folder with the
shipped hulls beside it, as a reader who copied it would run it)."""

import re
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[1]
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)
FILES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
SNIPPETS = [(path, n, code) for path in FILES for n, code in enumerate(BLOCK.findall(path.read_text()))]


def test_the_docs_have_snippets_to_run():
    assert len(SNIPPETS) >= 8 and any(path.name == "README.md" for path, _, _ in SNIPPETS)


@pytest.mark.parametrize("path, number, code", SNIPPETS,
                         ids=[f"{p.relative_to(ROOT)}#{n}" for p, n, _ in SNIPPETS])
def test_snippet_runs_as_written(path, number, code, tmp_path, monkeypatch):
    (tmp_path / "hulls").symlink_to(ROOT / "hulls")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, f"{path.relative_to(ROOT)} (python block {number})", "exec"), {"__name__": "__snippet__"})
