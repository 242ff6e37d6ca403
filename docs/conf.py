"""Sphinx configuration of vmwbc's documentation site.

    .venv/bin/sphinx-build -W --keep-going -b html docs results/docs

The pages are Markdown (MyST); the lessons (``notebooks/``) and the course's exercises and
solutions (``course/``) are shown with the outputs stored in them, never executed here; the API
reference is read from the package's docstrings. The built pages ask nothing of the network:
MathJax is the copy installed with the ``sphinx-mathjax-offline`` package (its SVG output needs no
font files), the theme (Furo) uses the system's fonts, and widget outputs show their stored
picture instead of loading the widget libraries. ``tests/test_docs.py`` builds the site, fails
on any warning, and opens pages in a browser that may not reach the network.
"""

from __future__ import annotations

import sys
from importlib import metadata
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))
# MyST-NB reads notebooks with nbformat, whose jsonschema imports rfc3987_syntax when it is
# installed (Jupyter's extras install it): that module builds a grammar on import, a tenth of
# the build's time, for a format check that notebook files never use. The build goes without.
sys.modules.setdefault("rfc3987_syntax", None)  # type: ignore[arg-type]

project = "vmwbc"
author = "the vmwbc authors"
copyright = "the vmwbc authors; the method: Lober, Padois and Sigaud (2015)"
release = metadata.version("vmwbc")

extensions = [
    "myst_nb",  # Markdown pages and notebooks (it brings myst_parser)
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",  # the docstrings' Args:/Returns: sections
    "sphinx.ext.mathjax",
    "package_reference",  # docs/_ext: the API reference, walked from the package
    "repository_links",  # docs/_ext: links written with the repository's paths
]

# docs/notebooks and docs/course are links to the repository's lessons and course (whose README
# is the course's page); the results/ folders that runs write there, and the course's Jupytext
# sources, are not pages.
exclude_patterns = ["_build", "**/.ipynb_checkpoints", "**/results", "course/src"]

# ---- MyST and the notebooks --------------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 4  # `page.md#a-heading` links, as GitHub makes them
nb_execution_mode = "off"  # the stored outputs, as recorded by notebooks/record.py
nb_render_markdown_format = "myst"  # a cell's Markdown output may hold math
# A widget's stored view needs the widget libraries from a CDN: show the output's picture.
nb_mime_priority_overrides = [("html", "application/vnd.jupyter.widget-view+json", None)]
nb_ipywidgets_js: dict[str, dict[str, str]] = {}

# ---- the API reference -------------------------------------------------------------------------
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_format = "short"
autodoc_use_type_comments = False  # annotations only: no source parsed for "# type:" comments
napoleon_use_ivar = True  # dataclass fields: one description each, not a second object
add_module_names = False
toc_object_entries = False  # the tables of contents list the modules, not every function

# ---- math, offline -----------------------------------------------------------------------------
MATHJAX = next(Path(str(file.locate())) for file in metadata.files("sphinx-mathjax-offline")
               if file.name == "tex-svg-full.js")
html_static_path = [str(MATHJAX)]  # copied to _static/tex-svg-full.js
mathjax_path = MATHJAX.name
mathjax3_config = {"svg": {"fontCache": "global"}}

# ---- the pages ---------------------------------------------------------------------------------
html_theme = "furo"
html_title = "vmwbc"
html_permalinks_icon = "#"
html_show_sourcelink = False
html_copy_source = False
