"""Sphinx configuration of the fdlab documentation site.

Build (from the repository root)::

    python -m sphinx -W --keep-going -b html docs docs/_build/html

Generated at build time (never edited, ignored by git): ``api/`` (the reference, from
``fdlab.__all__``), ``course/`` (the notebooks, copied from ``notebooks/``) and
``auto_examples/`` (the gallery, from ``examples/``). See ``_ext/fdlab_sphinx.py``.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import fdlab  # noqa: E402

# A static page cannot run sliders: the course's explorers draw their default figure
# (the notebooks' kernels inherit this environment).
os.environ.setdefault("FDLAB_WIDGETS", "0")
os.environ.setdefault("MPLBACKEND", "Agg")

project = "fdlab"
author = "the fdlab authors"
copyright = "the fdlab authors, MIT licence"
release = fdlab.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
    "sphinx_gallery.gen_gallery",
    "sphinx-mathjax-offline",  # MathJax shipped with the site: it renders offline
    "fdlab_sphinx",
    "fdlab_xref",
]

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = [
    "_build",
    "CONVENTIONS.md",  # contributors' notes, read on the repository
    "check_site.py",
    "**.ipynb_checkpoints",
    "auto_examples/*.ipynb",  # sphinx-gallery's downloadable notebooks, not pages
    "examples/README.rst",
    "jupyter_execute",
]
templates_path = ["_templates"]
html_static_path = ["_static"]

# --- cross-references: every fdlab reference must resolve ---------------------------------
nitpicky = True
# third-party packages whose names fdlab's docstrings and signatures mention (the build runs
# offline, without intersphinx); fdlab's own names are never ignored.
THIRD_PARTY = (
    "numpy",
    "scipy",
    "control",
    "filterpy",
    "matplotlib",
    "dask",
    "concurrent",
    "collections",
)
nitpick_ignore_regex = [(r"py:.*", rf"{pkg}(\..*)?") for pkg in THIRD_PARTY]
# private modules (``fdlab._cycles``, ``fdlab.estimation._kernels``) are implementation, not
# API: a base class or a "see" that names one is not a broken link
nitpick_ignore_regex += [(r"py:.*", r"fdlab(\.[a-z]+)*\._[a-z_]+(\..*)?")]

# --- API reference ------------------------------------------------------------------------
autosummary_generate = True
autosummary_ignore_module_all = False  # a module's page lists exactly its __all__
autosummary_imported_members = True
autodoc_typehints = "none"  # the numpydoc sections carry types and units
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# --- notebooks (the course) ---------------------------------------------------------------
nb_execution_mode = "cache"  # jupyter-cache: a notebook re-runs only when its code changes
nb_execution_cache_path = str(HERE / "_build" / ".jupyter_cache")
nb_execution_timeout = 300
# A failing cell is a warning naming the notebook, with its traceback: under -W the build
# fails, and --keep-going still executes every other notebook (the test suite reports each).
nb_execution_raise_on_error = False
nb_execution_show_tb = True
nb_merge_streams = True
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist", "substitution"]
myst_heading_anchors = 3

# --- gallery ------------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",  # every example runs
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "capture_repr": (),
    "write_computation_times": False,
}

# --- theme --------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"fdlab {release}"
html_theme_options = {
    "navbar_align": "left",
    "show_toc_level": 2,
    "navigation_with_keys": False,
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_context = {"default_mode": "auto"}  # an empty mode makes the theme log a console error
html_favicon = "_static/favicon.svg"
html_last_updated_fmt = None
html_show_sourcelink = False

# --- what the API reference walks -----------------------------------------------------------
# ``fdlab.__all__`` and every fdlab module or subpackage it names, recursively.
fdlab_api_roots = ["fdlab"]
