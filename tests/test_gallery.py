"""Every gallery script in examples/ runs and writes its pictures."""

import subprocess
import sys
from pathlib import Path

import pytest

GALLERY = sorted((Path(__file__).parent.parent / "examples").glob("*.py"))


@pytest.mark.parametrize("script", GALLERY, ids=[p.stem for p in GALLERY])
def test_gallery_script_runs(script, tmp_path):
    out = subprocess.run([sys.executable, str(script), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    written = [p for p in tmp_path.iterdir() if p.suffix in (".png", ".gif")]
    assert written and all(p.stat().st_size > 1000 for p in written)
    assert "wrote" in out.stdout


def test_gallery_is_not_empty():
    assert len(GALLERY) >= 4
