"""The report's HTML (Jinja2 templates, figures embedded) and its PDF (WeasyPrint), from a context.

:func:`render_html` draws the figures of a context (:mod:`moorfat.report.figures`, PNG at
200 dpi sized for an A4 page, embedded as base64 ``data:`` URIs) and fills the templates
of ``moorfat/report/templates/``: one self-contained HTML file (its CSS inline, no
network access, no script). :func:`write_pdf` prints that same HTML with WeasyPrint
(A4, page numbers; a URL fetcher that refuses anything but ``data:`` URIs keeps it
offline). :func:`write_report` does both for a study directory, each file written
atomically, and only when something it depends on changed: ``report.manifest.json``
beside the report holds the SHA-256 of every input file, of the code and the report
libraries' versions, and of the report files (:mod:`moorfat.studies.cache`).

Each section (:data:`SECTIONS`) is drawn and rendered on its own: a section whose
context part (:func:`moorfat.report.context.build_context`), figures or template raise
says so in its place, in one sentence (``<p class="section-failed">``), the others
render, and a warning is logged. The head of the HTML says whether every section
rendered: ``<meta name="moorfat-report-status" content="complete">`` (else
``content="failed: fatigue, ..."``, :func:`report_status`).
"""

from __future__ import annotations

import base64
import io
import logging
import math
from pathlib import Path
from typing import Any

logger = logging.getLogger(__name__)

__all__ = ["SECTIONS", "NO_VALUE", "render_html", "write_pdf", "write_report", "report_current", "discard_report",
           "format_number", "figures_of", "report_status", "MANIFEST"]

#: The report's manifest (its inputs' and its files' hashes), beside the report.
MANIFEST = "report.manifest.json"
#: Libraries whose version can change the report's files.
REPORT_LIBRARIES = ("jinja2", "matplotlib", "weasyprint", "pydyf", "numpy", "pandas", "xarray")

#: The report's sections: id (the template ``sections/ID.html.j2`` and the HTML id) and title.
SECTIONS = (("verdict", "1 Verdict"), ("inputs", "2 Inputs"), ("verification", "3 Verification"),
            ("fatigue", "4 Fatigue"), ("extremes", "5 Extremes"), ("tradeoffs", "6 Trade-offs"),
            ("design", "7 Design answer"))  # design: only where moorfat optimise wrote trials.csv (issue 23)
#: What a dash in a table cell means (its title, and the report's legend).
NO_VALUE = "not simulated / no value"
#: Figure width for an A4 page with 15 mm margins [in] (16 cm).
FIGURE_WIDTH = 6.3
#: Resolution of the embedded PNG figures [dots per inch].
DPI = 200
_RC = {"font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8, "xtick.labelsize": 7, "ytick.labelsize": 7,
       "legend.fontsize": 7, "font.family": "DejaVu Sans", "savefig.dpi": DPI}


# ============================================================================ formatting
def format_number(value: Any, scale: float = 1.0, digits: int = 4) -> str:
    """A number for a table cell: ``digits`` significant digits, ``–`` for a missing one.

    Between 1e-3 and 1e6 in fixed notation (``95.65``, ``12346``, ``1.5``), otherwise
    scientific (``1.264e-02``); trailing zeros dropped; infinity as ``∞``.
    """
    if value is None or isinstance(value, str):
        return "–" if value is None else value
    if isinstance(value, bool):
        return "yes" if value else "no"
    try:
        v = float(value) * scale
    except (TypeError, ValueError):
        return str(value)
    if math.isnan(v):
        return "–"
    if math.isinf(v):
        return "∞" if v > 0 else "−∞"
    if v == 0:
        return "0"
    if isinstance(value, int) and scale == 1.0:
        return str(value)
    a = abs(v)
    if 1e-3 <= a < 1e6:
        decimals = max(0, digits - 1 - int(math.floor(math.log10(a))))
        text = f"{v:.{decimals}f}"
        if "." in text:
            text = text.rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text
    mantissa, exponent = f"{v:.{digits - 1}e}".split("e")
    if "." in mantissa:
        mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exponent):+03d}"


def _date(text: str | None) -> str:
    """ISO 8601 UTC time as ``2026-01-31 12:00:00 UTC``."""
    if not text:
        return "–"
    text = text.replace("T", " ")
    for suffix in ("+00:00", "Z"):
        if text.endswith(suffix):
            return text[: -len(suffix)] + " UTC"
    return text


def _environment():
    from jinja2 import Environment, PackageLoader, StrictUndefined, select_autoescape
    from markupsafe import Markup

    env = Environment(loader=PackageLoader("moorfat.report", "templates"),
                      autoescape=select_autoescape(["html", "j2"]), undefined=StrictUndefined,
                      trim_blocks=True, lstrip_blocks=True)

    def verdict(value, yes="PASS", no="FAIL"):
        if value is None:
            return Markup('<span class="badge none">–</span>')
        return Markup(f'<span class="badge {"pass" if value else "fail"}">{yes if value else no}</span>')

    def raw(value):
        if value is None:
            return ""
        if isinstance(value, float) and not math.isfinite(value):
            return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        return repr(value) if isinstance(value, float) else str(value)

    env.filters["num"] = format_number
    env.filters["verdict"] = verdict
    env.filters["raw"] = raw
    env.filters["date"] = _date
    env.filters["config_name"] = lambda v: v if not isinstance(v, str) else v.split("[")[0]
    env.globals["NO_VALUE"] = NO_VALUE
    return env


# ============================================================================ figures
def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _figure(height: float, draw) -> str:
    """A figure of the report's width, drawn by ``draw(ax)``, as a data URI (no pyplot state)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(FIGURE_WIDTH, height), layout="constrained")
    draw(fig.subplots())
    return _png(fig)


def _share_text(percent: float) -> str:
    return f"{percent:.1f}" if percent >= 0.05 else "<0.1"


def _empty(grid) -> bool:
    """A sea-state grid without a value (nothing to map)."""
    return all(v is None for row in grid for v in row)


def _share_grid(grid, total):
    if not total:
        return grid
    return [[None if v is None else v / total for v in row] for row in grid]


def _labels(ctx: dict[str, Any]) -> tuple[dict[str, str], float]:
    """The scatter table's axis labels and the height of a sea-state map [in]."""
    meta = ctx["meta"]
    return ({"height_label": meta["height_label"], "period_label": meta["period_label"]},
            min(2.0 + 0.28 * len(meta["periods"]), 5.2))


def _figures_inputs(ctx: dict[str, Any]) -> dict[str, Any]:
    from . import figures as F

    sc = ctx["inputs"]["scatter"]
    labels, grid_h = _labels(ctx)
    return {"scatter": _figure(grid_h, lambda ax: F.plot_scatter_occurrence(
        sc["heights"], sc["periods"], sc["percent"], simulated=sc["simulated"], ax=ax, **labels))}


def _figures_fatigue(ctx: dict[str, Any]) -> dict[str, Any]:
    from . import figures as F

    meta = ctx["meta"]
    labels, grid_h = _labels(ctx)
    out: dict[str, Any] = {"damage_maps": [], "ranges": None, "life": None, "seeds": None}
    fat = ctx["fatigue"]
    for m in fat["maps"]:
        title = f"{m['component']}: share of the annual damage {format_number(m['total'])} per year"
        out["damage_maps"].append({"component": m["component"], "uri": None if _empty(m["grid"]) else _figure(
            grid_h, lambda ax, m=m, t=title: F.plot_sea_state_values(
                meta["heights"], meta["periods"], _share_grid(m["grid"], m["total"]),
                label="share of the annual damage [%]", scale=100.0, fmt=_share_text, title=t, ax=ax, **labels))})
    r = fat["ranges"]
    if r is not None:
        comp = r["component"]
        data = r["by_component"][comp]
        g = r.get("governing") or {}
        title = (f"{comp}: configuration {g.get('configuration')}, sea state {g.get('sea_state')}, "
                 f"tide case {g.get('tide')}, {data['n_records']} record(s)")
        out["ranges"] = _figure(2.8, lambda ax: F.plot_range_histogram(
            data["range_N"], data["count"], n_records=data["n_records"], title=title, ax=ax))
    if fat["life"]:
        out["life"] = _figure(0.9 + 0.35 * len(fat["life"]), lambda ax: F.plot_life(
            [x["component"] for x in fat["life"]], [x["life_years"] for x in fat["life"]],
            design_life=fat["design_life_years"], ax=ax))
    s = fat["seeds"]
    if s is not None and s["groups"] and max(len(g["damage"]) for g in s["groups"]) > 0:
        names = [f"{format_number(g['hm0'])} m / {format_number(g['period'])} s / t{g['tide']}" for g in s["groups"]]
        out["seeds"] = _figure(3.0, lambda ax: F.plot_seed_spread(names, [g["damage"] for g in s["groups"]], ax=ax))
    return out


def _figures_extremes(ctx: dict[str, Any]) -> dict[str, Any]:
    from . import figures as F

    ext = ctx["extremes"]
    out: dict[str, Any] = {"mpm": None, "excerpt": None}
    if ext is not None and ext.get("mpm_points") and any(v is not None for v in ext["mpm_points"]["mpm_N"]):
        p = ext["mpm_points"]
        out["mpm"] = _figure(2.8, lambda ax: F.plot_mpm(p["hm0"], p["tp"], p["mpm_N"], low=p["mpm_ci_low_N"],
                                                        high=p["mpm_ci_high_N"], ax=ax))
    if ext is not None and ext.get("excerpt"):
        e = ext["excerpt"]
        a = e["attrs"]
        title = (f"configuration {a.get('configuration')}, sea state {a.get('sea_state')}, tide case "
                 f"{a.get('tide')}, seed {a.get('seed')}")
        out["excerpt"] = _figure(2.8, lambda ax: F.plot_tension_excerpt(
            e["time"], e["tension"], stroke=e["stroke"], line_state=e["line_state"], title=title, ax=ax))
    return out


def _figures_tradeoffs(ctx: dict[str, Any]) -> dict[str, Any]:
    from . import figures as F

    meta = ctx["meta"]
    labels, grid_h = _labels(ctx)
    tr = ctx["tradeoff"]
    out: dict[str, Any] = {"tradeoff": None, "optimal_damping": []}
    if tr is not None and tr.get("points"):
        p = tr["points"]
        out["tradeoff"] = _figure(3.4, lambda ax: F.plot_tradeoff(
            p["aep_MWh"], p["annual_damage"], labels=p["configuration"], pareto=p["pareto"],
            passed=p["fatigue_pass"], recommended=tr["recommended"], steps=p["step"], ax=ax))
    if tr is not None and tr.get("optimal_damping"):
        for m in (m for m in tr["optimal_damping"]["maps"] if not _empty(m["grid"])):
            title = (f"{m['label']}, " if m["label"] else "") + f"{m['step']}, tide case {m['tide']}: optimal PTO damping"
            out["optimal_damping"].append({**{k: m[k] for k in ("label", "step", "tide")}, "uri": _figure(
                grid_h, lambda ax, m=m, t=title: F.plot_sea_state_values(
                    meta["heights"], meta["periods"], m["grid"], label="PTO damping [kN s/m]", scale=1e-3,
                    fmt="{:.0f}", cmap="viridis", title=t, ax=ax, **labels))})
    return out


def _figures_design(ctx: dict[str, Any]) -> dict[str, Any]:
    from .design import design_figures

    return design_figures(ctx, _figure)


#: The figures of each section (a section without figures has none).
_SECTION_FIGURES = {"inputs": _figures_inputs, "fatigue": _figures_fatigue, "extremes": _figures_extremes,
                    "tradeoffs": _figures_tradeoffs, "design": _figures_design}


def _section_figures(section: str, ctx: dict[str, Any]) -> dict[str, Any]:
    import matplotlib

    draw = _SECTION_FIGURES.get(section)
    if draw is None:
        return {}
    with matplotlib.rc_context(_RC):
        return draw(ctx)


def figures_of(ctx: dict[str, Any]) -> dict[str, Any]:
    """Every figure of a context, as PNG data URIs (``None`` where its data are absent).

    Returns
    -------
    dict
        ``scatter``, ``damage_maps`` (list, one per component), ``ranges``, ``life``,
        ``seeds``, ``mpm``, ``excerpt``, ``tradeoff``, ``optimal_damping`` (list).
    """
    out: dict[str, Any] = {}
    for section, _ in SECTIONS:
        out.update(_section_figures(section, ctx))
    return out


def report_status(html: str) -> list[str]:
    """The ids of the sections a rendered report could not render (``[]``: the report is complete)."""
    import re

    m = re.search(r'<meta name="moorfat-report-status" content="([^"]*)">', html)
    if m is None:
        raise ValueError("not a moorfat report (no moorfat-report-status in its head)")
    status = m.group(1)
    return [] if status == "complete" else [s.strip() for s in status.removeprefix("failed:").split(",")]


# ============================================================================ HTML and PDF
def render_html(ctx: dict[str, Any]) -> str:
    """The report of a context as one self-contained HTML document.

    Parameters
    ----------
    ctx : dict
        :func:`moorfat.report.context.build_context` of a study directory.

    Returns
    -------
    str
        HTML5 with inline CSS and the figures as ``data:`` URIs (nothing external). A
        section whose context part (``ctx["failed"]``), figures or template failed holds
        one sentence saying so instead (logged as a warning); the others are complete.
    """
    from markupsafe import Markup

    from .._version import __version__
    from .context import failure

    env = _environment()
    failed = ctx.get("failed") or {}
    sections = []
    for sid, title in SECTIONS:
        if sid == "design" and ctx.get("design") is None and "design" not in failed:
            continue  # not an optimisation directory: no design-answer section
        html, why = None, failed.get(sid)
        if why is None:
            try:
                figures = _section_figures(sid, ctx)
            except Exception as exc:  # a figure that cannot be drawn: this section says so, the rest renders
                why = failure(f"drawing its figures ({title})", exc)
            else:
                try:
                    html = Markup(env.get_template(f"sections/{sid}.html.j2").render(
                        ctx=ctx, fig=figures, report_version=__version__))
                except Exception as exc:  # noqa: BLE001 - as above, for its template part
                    why = failure(f"its template (sections/{sid}.html.j2)", exc)
            if why is not None:
                logger.warning("report of %s: section %s could not be rendered: %s", ctx["meta"]["directory"],
                               sid, why)
        sections.append({"id": sid, "title": title, "html": html, "failed": why})
    return env.get_template("report.html.j2").render(ctx=ctx, sections=sections, report_version=__version__)


def _offline_fetcher():
    """A WeasyPrint URL fetcher that fetches ``data:`` URIs only and fails on anything else."""
    from weasyprint import urls

    if hasattr(urls, "URLFetcher"):  # WeasyPrint >= 68: a fetcher class
        return urls.URLFetcher(allowed_protocols={"data"}, fail_on_errors=True)

    def fetch(url: str, *args, **kwargs):  # pragma: no cover - older WeasyPrint: a function
        if not url.startswith("data:"):
            raise ValueError(f"the report must be self-contained; refusing to fetch {url}")
        return urls.default_url_fetcher(url, *args, **kwargs)

    return fetch


def write_pdf(html: str, path: str | Path) -> Path:
    """Print an HTML report to PDF with WeasyPrint (A4, atomic write); returns the path."""
    from weasyprint import HTML

    from ..output import atomic_write

    path = Path(path)
    document = HTML(string=html, url_fetcher=_offline_fetcher(), base_url=str(path.parent))
    atomic_write(path, lambda tmp: document.write_pdf(tmp))
    return path


def _report_key(d: Path, *, html_name: str, pdf_name: str) -> str:
    """The key of a directory's report: its input files' hashes, the code, the libraries, the names."""
    from ..studies.cache import code_fingerprint, digest, file_sha256, library_versions
    from .context import FILES

    return digest({"inputs": {name: file_sha256(d / name) for name in FILES}, "code": code_fingerprint(),
                   "libraries": library_versions(REPORT_LIBRARIES), "names": [html_name, pdf_name]})


def report_current(directory: str | Path, *, pdf: bool = True, html_name: str = "report.html",
                   pdf_name: str = "report.pdf") -> bool:
    """Whether the report files in ``directory`` are those its present inputs give.

    True when ``report.manifest.json`` names the same input files' hashes, code and
    library versions, and the report files asked for (``report.html``, with ``pdf`` also
    ``report.pdf``) are there with the hashes it recorded (a deleted or edited
    ``report.pdf`` is not current).
    """
    from ..studies.cache import changed_outputs, read_stamp

    d = Path(directory)
    stamp = read_stamp(d / MANIFEST)
    if stamp is None or not isinstance(stamp.get("outputs"), dict):
        return False
    wanted = [html_name, *([pdf_name] if pdf else [])]
    return (stamp["key"] == _report_key(d, html_name=html_name, pdf_name=pdf_name)
            and all(n in stamp["outputs"] for n in wanted) and not changed_outputs(d, stamp["outputs"]))


def discard_report(directory: str | Path, *, html_name: str = "report.html", pdf_name: str = "report.pdf") -> None:
    """Remove a report that its directory's tables no longer give (after a fold without a report)."""
    d = Path(directory)
    if (d / html_name).exists() and not report_current(d, pdf=(d / pdf_name).exists(), html_name=html_name,
                                                       pdf_name=pdf_name):
        logger.info("%s: the report of the earlier tables removed (`moorfat report %s` makes the new one)", d, d)
        for name in (html_name, pdf_name, MANIFEST):
            (d / name).unlink(missing_ok=True)


def write_report(directory: str | Path, *, pdf: bool = True, html_name: str = "report.html",
                 pdf_name: str = "report.pdf", force: bool = False) -> dict[str, Path]:
    """Write the report of a study directory into it: ``report.html`` and ``report.pdf``.

    Nothing is rebuilt when the report is current (:func:`report_current`) unless
    ``force``; the directory is locked meanwhile (:mod:`moorfat.studies.lock`).

    Parameters
    ----------
    directory : str or path
        The study output directory.
    pdf : bool
        Also print the PDF.
    html_name, pdf_name : str
        File names inside ``directory``.
    force : bool
        Rebuild even if the report is current.

    Returns
    -------
    dict
        ``{"html": Path, "pdf": Path}`` (no ``"pdf"`` without ``pdf``).

    Raises
    ------
    moorfat.errors.InputError
        If ``directory`` is not a study output directory.
    moorfat.studies.lock.DirectoryBusy
        If another process is writing the directory.
    """
    import contextlib

    from ..output import atomic_write
    from ..studies.cache import write_stamp
    from ..studies.lock import directory_lock
    from .context import build_context

    d = Path(directory)
    out = {"html": d / html_name, **({"pdf": d / pdf_name} if pdf else {})}
    with directory_lock(d) if d.is_dir() else contextlib.nullcontext():
        if not force and report_current(d, pdf=pdf, html_name=html_name, pdf_name=pdf_name):
            logger.info("report of %s is current (its inputs, the code and the libraries unchanged): kept", d)
            return out
        (d / MANIFEST).unlink(missing_ok=True)
        key = _report_key(d, html_name=html_name, pdf_name=pdf_name)
        ctx = build_context(d)
        html = render_html(ctx)
        atomic_write(out["html"], lambda tmp: Path(tmp).write_text(html, encoding="utf-8"))
        if pdf:
            write_pdf(html, out["pdf"])
        else:  # a PDF of other inputs is not left beside this HTML
            (d / pdf_name).unlink(missing_ok=True)
        write_stamp(d / MANIFEST, key, d, {"outputs": [html_name, *([pdf_name] if pdf else [])]})
    logger.info("report of %s: %s", d, ", ".join(str(p) for p in out.values()))
    return out
