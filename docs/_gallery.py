"""The gallery's hooks (importable by name, so that Sphinx can cache its configuration).

The scripts of examples/ write their pictures into ``--out DIR``; each script gets a
folder of its own, and :func:`pictures` puts the PNG and GIF files it finds there into
the script's page.
"""

import shutil
import tempfile
from pathlib import Path

OUT = Path(tempfile.mkdtemp(prefix="corral-gallery-"))


def out_folder(script) -> Path:
    folder = OUT / Path(script).stem
    folder.mkdir(exist_ok=True)
    return folder


def reset_argv(gallery_conf, script_vars):
    """The script's command line: ``--out`` its own folder."""
    return ["--out", str(out_folder(script_vars["src_file"]))]


def pictures(block, block_vars, gallery_conf):
    """The pictures the script wrote, moved into the gallery's image folder."""
    from sphinx_gallery.scrapers import figure_rst

    names = []
    for picture in sorted(out_folder(block_vars["src_file"]).glob("*")):
        if picture.suffix not in (".png", ".gif"):
            continue
        target = Path(next(block_vars["image_path_iterator"])).with_suffix(picture.suffix)
        shutil.move(str(picture), target)
        names.append(str(target))
    return figure_rst(names, gallery_conf["src_dir"])
