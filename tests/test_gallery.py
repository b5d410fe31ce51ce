"""Every gallery script in examples/ runs, writes its pictures and uses only public names."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import corral
import corral.plot

GALLERY = sorted((Path(__file__).parent.parent / "examples").glob("*.py"))


@pytest.mark.parametrize("script", GALLERY, ids=[p.stem for p in GALLERY])
def test_gallery_script_runs(script, tmp_path):
    out = subprocess.run([sys.executable, str(script), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    written = [p for p in tmp_path.iterdir() if p.suffix in (".png", ".gif")]
    assert written and all(p.stat().st_size > 1000 for p in written)
    assert all(f"wrote {p}" in out.stdout for p in written)


def _corral_names(tree):
    """``(module, name)`` of every corral import and every ``corral.x.y`` attribute used."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(a.name, "") for a in node.names if a.name.split(".")[0] == "corral"]
        elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "corral":
            found += [(node.module, a.name) for a in node.names]
        elif isinstance(node, ast.Attribute):
            chain, value = [node.attr], node.value
            while isinstance(value, ast.Attribute):
                chain.append(value.attr)
                value = value.value
            if isinstance(value, ast.Name) and value.id == "corral":
                chain.reverse()
                found.append((".".join(["corral", *chain[:-1]]), chain[-1]))
    return found


@pytest.mark.parametrize("script", GALLERY, ids=[p.stem for p in GALLERY])
def test_gallery_script_uses_only_public_names(script):
    used = _corral_names(ast.parse(script.read_text()))
    assert used, "the script uses no corral name"
    for module, name in used:
        parts = module.split(".") + ([name] if name else [])
        assert not any(p.startswith("_") for p in parts), f"{script.name}: {module}.{name}"
        if module in ("corral", "corral.plot") and name:
            space = corral if module == "corral" else corral.plot
            assert name in space.__all__ or name == "plot", f"{script.name}: {module}.{name}"


def test_gallery_is_not_empty():
    assert len(GALLERY) >= 4
