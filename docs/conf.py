"""Sphinx configuration of moorfat's documentation.

Build (from the repository root, with ``pip install -e ".[docs]"``)::

    sphinx-build -W --keep-going -b html docs docs/_build/html

Generated at build time, never edited by hand (``docs/_ext/moorfat_docs.py``): the API
reference, the configuration and study-file reference (from the schema), the command
line reference (from the argument parser), the error rules, the verification page (from
the verification checks the tutorials' studies ran) and the ``MODEL_VERSION`` history.
The gallery (``docs/examples``) runs the bundled examples and studies in
``docs/_build/gallery-work`` (``MOORFAT_DOCS_OUT``), kept between builds: sphinx-gallery
reruns only the examples whose script changed, and a rerun study computes only records
it does not hold.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))
os.environ.setdefault("MPLBACKEND", "Agg")
# the gallery's working directory: its records, studies and reports, kept between builds
os.environ.setdefault("MOORFAT_DOCS_OUT", str(HERE / "_build" / "gallery-work"))

import moorfat  # noqa: E402

project = "moorfat"
author = "moorfat developers"
copyright = "moorfat developers, MIT licence"  # noqa: A001 - Sphinx's name
release = moorfat.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.doctest",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax copied into the site: the pages fetch nothing from elsewhere
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "sphinxarg.ext",
    "moorfat_docs",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "generated/README.md", "examples/**", "auto_examples/*.ipynb",
                    "auto_examples/*.py", "auto_examples/*.zip", "auto_examples/*.md5",
                    "auto_examples/**/*.ipynb", "auto_examples/**/*.py", "auto_examples/**/*.zip",
                    "auto_examples/**/*.md5"]

# ---------------------------------------------------------------- warnings are errors
# Every cross-reference must resolve. The types of the standard library and of numpy,
# pandas, xarray, matplotlib (no intersphinx: the build reaches no network) are left as
# text; a broken reference to moorfat's own objects fails the build.
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(np|numpy|pd|pandas|xr|xarray|matplotlib|plt|scipy|numba|capytaine|cpt|dask|distributed|"
               r"virocon|jinja2|weasyprint|tqdm|h5py|pathlib|os|io|typing|collections|collections\.abc|"
               r"argparse|concurrent|concurrent\.futures|multiprocessing|logging|threading|datetime|subprocess|"
               r"json|tomllib|hashlib|dataclasses|enum|abc|numpy\.typing|npt|contextlib|types|functools)"
               r"(\..*)?"),
    (r"py:.*", r"(Path|PathLike|Any|Callable|Iterable|Iterator|Mapping|Sequence|MutableMapping|Generator|"
               r"Literal|Optional|Union|TextIO|BinaryIO|NDArray|ArrayLike|Self|TypeAlias|Hashable|Collection|"
               r"ndarray|DataFrame|Series|Dataset|DataArray|Figure|Axes|Executor|Future|Namespace|"
               r"ArgumentParser|_SubParsersAction|Popen|Logger|Lock|Event|Queue)"),
    (r"py:.*", r"(int|float|str|bool|bytes|dict|list|tuple|set|frozenset|object|complex|type|None|"
               r"callable|iterable|optional|array|array-like|array_like|sequence|mapping|path|path-like|"
               r"file|file-like|scalar|number)"),
]

# ---------------------------------------------------------------- autodoc and numpydoc
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the types are in the numpydoc sections
autodoc_preserve_defaults = False  # True: Sphinx 9.0 fails to format some keyword-only signatures
autodoc_inherit_docstrings = True
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# a public name without a docstring fails the build (numpydoc's GL08, a warning under -W)
numpydoc_validation_checks = {"GL08"}
numpydoc_validation_exclude = {r"\.__init__$", r"\.__post_init__$", r"\.__repr__$", r"\.__call__$",
                               r"\.__getattr__$"}
# numpydoc's validation cannot read a module whose source holds no def or class (a package
# that only re-exports: numpydoc 1.11 raises StopIteration); those modules' docstrings are
# checked by docs/check_site.py instead
import moorfat_api  # noqa: E402

numpydoc_validation_exclude |= {rf"^{m.replace('.', chr(92) + '.')}$" for m in moorfat_api.modules_without_definitions()}

# ---------------------------------------------------------------- MyST pages
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# ---------------------------------------------------------------- the gallery
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"\.py$",  # run every example
    "ignore_pattern": r"__init__\.py",
    "within_subsection_order": "FileNameSortKey",
    "capture_repr": ("_repr_html_", "__repr__"),
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "show_signature": False,
    "min_reported_time": 1,
    "only_warn_on_example_error": False,  # a failing example fails the build
    "abort_on_example_error": False,
}

# ---------------------------------------------------------------- doctest
doctest_global_setup = "import numpy as np"

# ---------------------------------------------------------------- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"moorfat {release}"
html_static_path = ["_static"]
html_css_files = ["moorfat.css"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "navbar_align": "left",
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
    "secondary_sidebar_items": ["page-toc"],
}
html_show_sourcelink = False
# keys, values and messages are shown as typed: no curly quotes, no ellipsis character
smartquotes = False
html_sidebars = {"index": [], "installation": [], "changelog": []}

# A module's References list its sources even where the module text cites none of them
# (its functions do); that is not a broken reference.
suppress_warnings = ["ref.citation"]
