"""Sphinx configuration of corral's documentation (theory, API, CLI, formats, gallery).

Build: ``sphinx-build -W -b html docs docs/_build/html``; add ``-D plot_gallery=0`` to
build the gallery pages without running the scripts.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))

import corral  # noqa: E402

project = "corral"
author = "the corral authors"
copyright = "the corral authors"  # noqa: A001
release = version = corral.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_click",
    "sphinx_gallery.gen_gallery",
]

root_doc = "index"
exclude_patterns = ["_build"]
templates_path = ["_templates"]
html_theme = "pydata_sphinx_theme"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}
html_static_path = []
html_title = f"corral {release}"

autosummary_generate = True
autodoc_default_options = {"members": True, "inherited-members": False}
autodoc_typehints = "none"  # the numpydoc sections say the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks = set()
suppress_warnings = ["autosummary.import_cycle"]

# ----------------------------------------------------------------------------- gallery
# the scripts' pictures: see _gallery.py

sys.path.insert(0, str(HERE))

sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r".*\.py",
    "reset_argv": "_gallery.reset_argv",
    "image_scrapers": ("_gallery.pictures",),
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "within_subsection_order": "FileNameSortKey",
}
