"""The documentation site builds without a warning (``sphinx-build -W``), so it cannot rot.

The default test builds every page but does not run the gallery's scripts
(``plot_gallery=0``; test_gallery runs them); the slow one runs them too and checks
that their pictures reach the pages.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

for module in ("sphinx", "numpydoc", "sphinx_gallery", "sphinx_click", "pydata_sphinx_theme"):
    pytest.importorskip(module, reason="the docs need pip install 'corral[docs]'")


def build(tmp_path: Path, *extra: str) -> Path:
    """Build a copy of docs/ (and examples/) in ``tmp_path``; return the HTML folder."""
    for folder in ("docs", "examples"):
        shutil.copytree(ROOT / folder, tmp_path / folder,
                        ignore=shutil.ignore_patterns("_build", "generated", "auto_examples",
                                                      "sg_execution_times.rst", "__pycache__"))
    html = tmp_path / "html"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]), "MPLBACKEND": "Agg"}
    out = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                          "html", *extra, str(tmp_path / "docs"), str(html)],
                         capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stderr[-4000:]
    return html


def test_the_site_builds_without_warnings(tmp_path):
    html = build(tmp_path, "-D", "plot_gallery=0")
    theory = (html / "theory.html").read_text()
    assert all(f"Lemma {k}" in theory for k in (1, 2, 3))
    assert "not-surrounding" in theory
    cli = (html / "cli.html").read_text()
    for command in ("width", "check", "formation", "verify", "transport", "serve"):
        assert f"corral-{command}" in cli  # sphinx-click's section id of each command
    for module in ("capture", "formation", "verify", "serve", "plot"):
        assert (html / "generated" / f"corral.{module}.html").exists()
    assert "check_capture" in (html / "generated" / "corral.capture.html").read_text()
    assert ">--obstacles<" in (html / "formats.html").read_text()
    assert len(list((html / "auto_examples").glob("*.html"))) >= 5  # index + 4 scripts
    assert (html / "_images" / "demo.png").exists()


@pytest.mark.slow
def test_the_gallery_runs_and_shows_its_pictures(tmp_path):
    html = build(tmp_path)
    page = (html / "auto_examples" / "escape.html").read_text()
    assert "sphx_glr_escape_001.gif" in page
    pictures = list((html / "_images").glob("sphx_glr_*"))
    assert len(pictures) >= 4 and all(p.stat().st_size > 1000 for p in pictures)
