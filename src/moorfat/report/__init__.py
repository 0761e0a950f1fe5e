"""The report of a study: one self-contained HTML file and the PDF printed from it.

Two steps, each a plain function::

    from moorfat.report import build_context, build_report

    ctx = build_context("moorfat-out/my-study")   # the study directory -> one plain dict
    paths = build_report("moorfat-out/my-study")  # -> report.html and report.pdf in it

:func:`build_context` (:mod:`moorfat.report.context`) reads only the files of the study
output directory (``study.json``, ``configurations.csv``, ``annual.csv``, ...; see
:data:`moorfat.report.context.FILES`) and returns a dict of plain Python data whose every
number is a number of those files, in their SI units. :func:`render_html` and
:func:`build_report` (:func:`moorfat.report.build.write_report`) draw the figures
(:mod:`moorfat.report.figures`, embedded as base64 PNG), fill the Jinja2 templates kept
in ``moorfat/report/templates/`` and print the PDF from the same HTML with WeasyPrint.
Unit conversions for display (N to kN, fractions to percent) happen in the templates only.
"""

from __future__ import annotations

__all__ = ["build_context", "render_html", "build_report"]


def build_context(directory):
    """Read a study output directory into the report's context (see :func:`moorfat.report.context.build_context`)."""
    from .context import build_context as _build

    return _build(directory)


def render_html(context):
    """The report's HTML for a context (see :func:`moorfat.report.build.render_html`)."""
    from .build import render_html as _render

    return _render(context)


def build_report(directory, **kwargs):
    """Write ``report.html`` and ``report.pdf`` into a study directory; returns their paths.

    See :func:`moorfat.report.build.write_report` (``pdf=False``: the HTML only).
    """
    from .build import write_report as _write

    return _write(directory, **kwargs)
