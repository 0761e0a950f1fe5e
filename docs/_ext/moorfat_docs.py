"""Sphinx extension of moorfat's docs: the pages generated from the code at build time.

* ``generated/api/``: the API reference (:mod:`moorfat_api`);
* ``generated/*.rst``: the configuration reference, the error rules, the verification
  page and the ``MODEL_VERSION`` history (:mod:`moorfat_pages`), after the gallery has
  run (the verification page shows the checks its studies ran);
* ``reports/STUDY/report.html`` in the built site: the reports the tutorials wrote;
* the references a docstring makes to its module's numbered citations (``[1]_`` in a
  function, ``.. [1]`` in the module's References) are given to the function's
  docstring too, so each page's citations resolve (numpydoc renames the labels of each
  docstring on its own).
"""

from __future__ import annotations

import importlib
import inspect
import os
import re
import shutil
from pathlib import Path

import moorfat_api
import moorfat_pages

_REF = re.compile(r"\[([A-Za-z0-9_-]+)\]_")
_DEF = re.compile(r"^\s*\.\. \[([A-Za-z0-9_-]+)\]")


def _citations(doc: str) -> dict[str, list[str]]:
    """``label -> lines`` of the ``.. [label]`` definitions of a docstring."""
    out: dict[str, list[str]] = {}
    current = None
    for line in doc.splitlines():
        m = _DEF.match(line)
        if m:
            current = m.group(1)
            out[current] = [line.strip()]
        elif current is not None and line.startswith((" ", "\t")) and line.strip():
            out[current].append("   " + line.strip())
        else:
            current = None
    return out


def _module_citations(app, what, name, obj, options, lines) -> None:
    """autodoc-process-docstring (before numpydoc): add the module's cited references."""
    if what == "module" or not lines:
        return
    text = "\n".join(lines)
    defined = {m.group(1) for m in map(_DEF.match, lines) if m}
    wanted = [label for label in dict.fromkeys(_REF.findall(text)) if label not in defined]
    if not wanted:
        return
    module = inspect.getmodule(obj)
    if module is None:
        try:
            module = importlib.import_module(name.rsplit(".", 1)[0])
        except ImportError:
            return
    defs = _citations(inspect.getdoc(module) or "")
    add = [line for label in wanted if label in defs for line in defs[label]]
    if not add:
        return
    if not any(line.strip() == "References" for line in lines):
        lines += ["", "References", "----------"]
    lines += add


def _generate(app) -> None:
    srcdir = Path(app.srcdir)
    moorfat_api.write_api_pages(srcdir / "generated" / "api")
    moorfat_pages.generate(srcdir)


def _copy_reports(app, exc) -> None:
    """build-finished: the tutorials' study reports into the site (``reports/STUDY/``)."""
    if exc is not None or app.builder.format != "html":
        return
    work = Path(os.environ.get("MOORFAT_DOCS_OUT", Path(app.srcdir) / "_build" / "gallery-work"))
    for name, _ in moorfat_pages.STUDIES:
        report = work / name / "report.html"
        if report.is_file():
            dest = Path(app.outdir) / "reports" / name
            dest.mkdir(parents=True, exist_ok=True)
            shutil.copy2(report, dest / "report.html")


def setup(app):
    app.connect("builder-inited", _generate, priority=600)  # after the gallery (500) has run
    app.connect("missing-reference", moorfat_api.resolve_alias)
    app.connect("autodoc-process-docstring", _module_citations, priority=400)  # numpydoc's is 500
    app.connect("build-finished", _copy_reports)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
