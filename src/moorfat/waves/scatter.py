"""Sites: the scatter-table file format, its loader and the selection of the sea states a
study simulates.

A site is a joint occurrence table of sea states (a *scatter table*: occurrence of
wave-height x wave-period bins) plus the tide levels the device sees. This module reads
and validates scatter-table files and selects the sea states a study simulates (by their
share of the energy, as spectra with the Te -> Tp choice recorded, as a Dataset). The
table and its cells are :mod:`moorfat.waves.table`, the wave power resource (dispersion
relation, group velocity, wave power, annual energy) :mod:`moorfat.waves.resource`; both
are re-exported here. Tide cases and what they do to the device are in
:mod:`moorfat.model.tide` and :mod:`moorfat.model.statics`; the plot of a table is
:func:`moorfat.report.plots.plot_scatter`.

Scatter-table files
-------------------
CSV with a commented header of ``# key: value`` lines, then free ``#`` comment lines,
then the table: the first row holds the column bins (a corner label, then numbers), each
following row a row bin and its values. Header keys (all required unless marked):

``site``
    Name of the site.
``source``
    Citation of the data (publication, edition, table).
``period``
    Period of the period bins: ``te`` (energy period ``T_-1,0``), ``tp``, ``tz`` (= ``t02``)
    or ``t01``.
``height``
    ``hm0`` (spectral, 4 sqrt(m0)) or ``hs`` (taken as Hm0).
``units``
    ``m, s`` (heights in m, periods in s; the only units accepted).
``values``
    ``percent`` (must total 100), ``probability`` (must total 1) or ``counts`` (any
    total, normalised explicitly by their sum; an optional ``total`` key is checked).
``directions``
    ``merged`` (omnidirectional) or a description of the sector.
``rows`` (optional)
    ``period`` (rows are period bins, columns height bins; default) or ``height``.
``tide`` (optional)
    Tide cases ``level fraction; level fraction ...`` [m, -], fractions totalling 1.
``total`` (optional, counts only), ``tolerance`` (optional)
    Declared total and the accepted absolute deviation of the sum (defaults: 0.05 for
    percent, 5e-4 for probability, 0.1 % of the total for counts).

Every error raises :class:`moorfat.errors.InputError` naming the file and the cell
(row and column bin values) or header key at fault.
"""

from __future__ import annotations

import csv
import logging
import math
import os
from pathlib import Path

import numpy as np

from ..datafiles import data_folder
from ..errors import InputError
from ..model.tide import TideCase, check_tide_cases, parse_tide_cases, tide_operating_points  # noqa: F401 (re-exported)
from .resource import (  # noqa: F401 (re-exported: the resource of a site lives in moorfat.waves.resource)
    annual_energy,
    energy_per_cell,
    energy_period,
    group_velocity,
    sea_state_power,
    wave_power,
    wave_power_deep,
    wave_power_spectrum,
    wavenumber,
)
from .spectra import TE_OVER_TP_RATIO, SeaState, peak_period
from .table import (  # noqa: F401 (re-exported: the table itself lives in moorfat.waves.table)
    HEIGHT_LABELS,
    HEIGHT_TYPES,
    PERIOD_ALIASES,
    PERIOD_LABELS,
    PERIOD_TYPES,
    ScatterTable,
    SeaStateCell,
)

logger = logging.getLogger(__name__)


VALUE_KINDS = ("percent", "probability", "counts")
_REQUIRED_KEYS = ("site", "source", "period", "height", "units", "values", "directions")
_KNOWN_KEYS = _REQUIRED_KEYS + ("rows", "tide", "total", "tolerance")


# ------------------------------------------------------------------ loading
def available_tables() -> list[str]:
    """Short names of the bundled scatter tables (``scatter_tables/*.csv``)."""
    try:
        folder = data_folder("scatter_tables")
    except FileNotFoundError:
        return []
    return sorted(p.stem for p in folder.glob("*.csv"))


def resolve_table_path(name_or_path) -> Path:
    """Path of a scatter table given by short name (``"douro"``) or by path."""
    text = os.fspath(name_or_path)
    p = Path(text).expanduser()
    if p.is_file():
        return p
    looks_like_path = p.suffix.lower() == ".csv" or os.sep in text or "/" in text
    if not looks_like_path:
        try:
            candidate = data_folder("scatter_tables") / f"{text}.csv"
        except FileNotFoundError:
            candidate = None
        if candidate is not None and candidate.is_file():
            return candidate
    raise InputError(
        f"no such scatter table file or bundled name; bundled: {', '.join(available_tables()) or 'none'}",
        key="scatter table", value=text)


def load_scatter_table(name_or_path) -> ScatterTable:
    """Load and validate a scatter table by short name (``"douro"``) or path.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        Bundled name (see :func:`available_tables`) or path to a CSV file (format in the
        module docstring).

    Returns
    -------
    ScatterTable

    Raises
    ------
    InputError
        Naming the file and the header key or cell (row and column bins) at fault: missing
        or unknown header key, non-numeric bin or value, empty cell, NaN or infinite
        value, negative value, bins not strictly increasing (duplicates), wrong total.
    """
    path = resolve_table_path(name_or_path)
    src = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")  # tolerate a spreadsheet BOM
    except UnicodeDecodeError:
        raise InputError("not a UTF-8 text file", source=src) from None
    header: dict[str, str] = {}
    notes: list[str] = []
    data_lines: list[tuple[int, str]] = []
    in_keys = True  # the '# key: value' block comes first; later comments are free notes
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            body = stripped.lstrip("#").strip()
            key, sep, value = body.partition(":")
            k = key.strip().lower()
            if in_keys and sep and k in _KNOWN_KEYS and not data_lines:
                if k in header:
                    raise InputError("header key given twice", source=src, key=f"line {lineno}: {k}",
                                     value=value.strip())
                header[k] = value.strip()
            elif body:
                in_keys = False
                notes.append(body)
            continue
        in_keys = False
        data_lines.append((lineno, line))
    missing = [k for k in _REQUIRED_KEYS if not header.get(k)]
    if missing:
        raise InputError(
            f"missing header key(s) {', '.join(missing)}; the header needs '# key: value' lines for "
            f"{', '.join(_REQUIRED_KEYS)}", source=src, key="header")
    period_type = PERIOD_ALIASES.get(header["period"].lower(), header["period"].lower())
    if period_type not in PERIOD_TYPES:
        raise InputError(f"allowed: {', '.join(PERIOD_TYPES)}", source=src, key="period", value=header["period"])
    height_type = header["height"].lower()
    if height_type not in HEIGHT_TYPES:
        raise InputError(f"allowed: {', '.join(HEIGHT_TYPES)}", source=src, key="height", value=header["height"])
    units = [u.strip().lower() for u in header["units"].replace(";", ",").split(",") if u.strip()]
    if sorted(units) != ["m", "s"]:
        raise InputError("only 'm, s' (heights in m, periods in s) is accepted", source=src, key="units",
                         value=header["units"])
    values_kind = header["values"].lower()
    if values_kind not in VALUE_KINDS:
        raise InputError(f"allowed: {', '.join(VALUE_KINDS)}", source=src, key="values", value=header["values"])
    rows = header.get("rows", "period").lower()
    if rows not in ("period", "height"):
        raise InputError("allowed: period, height", source=src, key="rows", value=header.get("rows"))

    if len(data_lines) < 2:
        raise InputError("the table needs a header row of column bins and at least one data row", source=src)
    parsed = [(lineno, next(csv.reader([line]))) for lineno, line in data_lines]
    (head_line, head_cells) = parsed[0]
    col_what, row_what = ("height", "period") if rows == "period" else ("period", "height")
    col_unit = "m" if col_what == "height" else "s"
    row_unit = "s" if row_what == "period" else "m"
    col_bins = []
    for j, cell in enumerate(head_cells[1:], start=2):
        try:
            col_bins.append(float(cell))
        except ValueError:
            raise InputError(
                f"column header must be a number ({col_what} bin [{col_unit}])", source=src,
                key=f"line {head_line}, column {j}", value=cell.strip()) from None
    if not col_bins:
        raise InputError("no column bins in the header row", source=src, key=f"line {head_line}")
    col_bins = np.array(col_bins)
    _check_bins_named(col_bins, col_what, src, f"line {head_line}")
    row_bins = []
    values = []
    for lineno, cells in parsed[1:]:
        if not cells or not cells[0].strip():
            raise InputError(f"row bin missing ({row_what} [{row_unit}])", source=src, key=f"line {lineno}")
        try:
            rb = float(cells[0])
        except ValueError:
            raise InputError(f"row bin must be a number ({row_what} [{row_unit}])", source=src,
                             key=f"line {lineno}, column 1", value=cells[0].strip()) from None
        if len(cells) - 1 != len(col_bins):
            raise InputError(f"row has {len(cells) - 1} values, the header has {len(col_bins)} bins", source=src,
                             key=f"line {lineno} ({row_what} = {rb:g} {row_unit})")
        row = []
        for j, cell in enumerate(cells[1:]):
            where = _cell_where(rows, rb, col_bins[j], period_type, height_type)
            txt = cell.strip()
            if not txt:
                raise InputError("empty cell (write 0 for no occurrence)", source=src, key=where)
            try:
                v = float(txt)
            except ValueError:
                raise InputError("value must be a number", source=src, key=where, value=txt) from None
            if not math.isfinite(v):
                raise InputError("value must be finite (no NaN or inf)", source=src, key=where, value=txt)
            if v < 0:
                raise InputError("value must be >= 0", source=src, key=where, value=v)
            row.append(v)
        row_bins.append(rb)
        values.append(row)
    row_bins = np.array(row_bins)
    _check_bins_named(row_bins, row_what, src, "row bins")
    raw = np.array(values)  # shape (n_row, n_col)
    total = float(raw.sum())
    tol_text = header.get("tolerance")
    if values_kind == "percent":
        expected, tol = 100.0, 0.05
    elif values_kind == "probability":
        expected, tol = 1.0, 5e-4
    else:
        expected = None
        if header.get("total"):
            try:
                expected = float(header["total"])
            except ValueError:
                raise InputError("total must be a number", source=src, key="total", value=header["total"]) from None
        tol = 1e-3 * (expected if expected else total)
    if tol_text:
        try:
            tol = float(tol_text)
        except ValueError:
            raise InputError("tolerance must be a number", source=src, key="tolerance", value=tol_text) from None
    if total <= 0:
        raise InputError("the table is empty (all values are 0)", source=src, key="total", value=total)
    if expected is not None and abs(total - expected) > tol:
        unit = {"percent": " %", "probability": "", "counts": " counts"}[values_kind]
        raise InputError(
            f"values must total {expected:g}{unit} (within {tol:g}), they total {total:.6g}{unit}; "
            f"row totals: {', '.join(f'{b:g}: {s:.6g}' for b, s in zip(row_bins, raw.sum(axis=1)))}",
            source=src, key="total", value=round(total, 9))
    if values_kind == "counts":
        logger.debug("%s: counts normalised by their total %g", src, total)
    probability = raw / total  # explicit normalisation (exact for percent/probability within tolerance)
    if rows == "period":
        heights, periods, probability = col_bins, row_bins, probability.T
    else:
        heights, periods = row_bins, col_bins
    tide = parse_tide_cases(header["tide"], source=src) if header.get("tide") else tuple()
    return ScatterTable(
        site=header["site"],
        source=header["source"],
        period_type=period_type,
        height_type=height_type,
        heights=heights,
        periods=periods,
        probability=probability,
        values_kind=values_kind,
        raw_total=total,
        directions=header["directions"],
        tide=tide,
        path=src,
        notes="\n".join(notes),
    )


#: Largest bin values a scatter table may hold: no sea state on Earth comes near them
#: (a sanity bound that keeps the resource and the spectra finite, not a design value).
MAX_BIN = {"height": 50.0, "period": 100.0}


def _check_bins_named(values: np.ndarray, what: str, source: str, where: str) -> None:
    top = MAX_BIN.get(what, math.inf)
    unit = "m" if what == "height" else "s"
    for v in values:
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{what} bins must be positive finite numbers", source=source,
                             key=f"{where}: {what} bin", value=float(v))
        if v > top:
            raise InputError(f"{what} bins must be at most {top:g} {unit} (a sea state)", source=source,
                             key=f"{where}: {what} bin", value=float(v))
    d = np.diff(values)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0))
        kind = "duplicate" if d[i] == 0 else "decreasing"
        raise InputError(f"{what} bins must be strictly increasing ({kind} {what} bin {values[i + 1]:g} "
                         f"after {values[i]:g})", source=source, key=f"{where}: {what} bin {i + 2}",
                         value=float(values[i + 1]))


def _cell_where(rows: str, row_bin: float, col_bin: float, period_type: str, height_type: str) -> str:
    pl, hl = PERIOD_LABELS[period_type], HEIGHT_LABELS[height_type]
    if rows == "period":
        return f"cell {pl} = {row_bin:g} s, {hl} = {col_bin:g} m"
    return f"cell {hl} = {row_bin:g} m, {pl} = {col_bin:g} s"


# ---------------------------------------------------------------- selection
def cells_covering_energy(table: ScatterTable, fraction: float, *, depth: float | None = None,
                          kind: str = "jonswap") -> list[SeaStateCell]:
    """Fewest cells holding at least ``fraction`` of the annual available energy.

    Cells are taken in decreasing order of their annual energy (probability x power)
    until the cumulative share reaches ``fraction``.

    Parameters
    ----------
    table : ScatterTable
        Site table.
    fraction : float
        Share of the annual energy to cover, in (0, 1].
    depth : float, optional
        Water depth [m] for the power (``None``: deep water).
    kind : str
        Spectrum shape (Te conversions, finite depth).

    Returns
    -------
    list of SeaStateCell
        In decreasing order of energy.
    """
    fraction = float(fraction)
    if not (0.0 < fraction <= 1.0):
        raise InputError("energy fraction must be in (0, 1]", key="fraction", value=fraction)
    e = energy_per_cell(table, depth=depth, kind=kind)
    cells = sorted(table.cells(), key=lambda c: -e[c.i_height, c.i_period])
    total = float(e.sum())
    out, acc = [], 0.0
    for c in cells:
        out.append(c)
        acc += e[c.i_height, c.i_period]
        if acc >= fraction * total * (1 - 1e-12):
            break
    return out


# ----------------------------------------------------------- sea states
def sea_states(
    table: ScatterTable,
    *,
    cells: list[SeaStateCell] | None = None,
    kind: str = "torsethaugen",
    tp_method: str = "moments",
    ratio: float = TE_OVER_TP_RATIO,
    gamma: float | None = None,
    tp_bounds: tuple[float, float] = (1.0, 30.0),
) -> list[tuple[SeaState, SeaStateCell]]:
    """Spectra of the selected cells, with the Te -> Tp choice recorded in each SeaState.

    Parameters
    ----------
    table : ScatterTable
        Site table.
    cells : list of SeaStateCell, optional
        Selection (default: every non-empty cell).
    kind : str
        Spectrum shape (the study: ``"torsethaugen"``).
    tp_method : str
        For Te tables: ``"moments"`` (exact, InputError naming the cell where no Tp
        exists) or ``"ratio"`` (``Tp = Te / ratio``). Tz and T01 tables use the moments.
    ratio : float
        ``Te / Tp`` of the fixed-ratio method [-].
    gamma : float, optional
        JONSWAP peak enhancement [-].
    tp_bounds : (float, float)
        Search interval of the moment conversion [s].

    Returns
    -------
    list of (SeaState, SeaStateCell)
    """
    cells = table.cells() if cells is None else cells
    out = []
    for c in cells:
        try:
            if table.period_type == "tp":
                ss = SeaState(hs=c.hm0, tp=c.period, spectrum=kind, gamma=gamma)
            elif table.period_type == "te":
                ss = SeaState.from_te(hs=c.hm0, te=c.period, spectrum=kind, tp_method=tp_method, ratio=ratio,
                                      gamma=gamma, tp_bounds=tp_bounds)
            else:
                name = "t02" if table.period_type == "tz" else "t01"
                tp = peak_period(kind=kind, hm0=c.hm0, gamma=gamma, tp_bounds=tp_bounds, **{name: c.period})
                ss = SeaState(hs=c.hm0, tp=tp, spectrum=kind, gamma=gamma, tp_method="moments")
        except InputError as exc:
            raise InputError(exc.reason, source=table.path or None,
                             key=table.cell_name(c.hm0, c.period)) from None
        out.append((ss, c))
    return out


def sea_state_dataset(pairs, *, table: ScatterTable | None = None):
    """The selected sea states as an xarray Dataset over a ``sea_state`` dimension.

    Parameters
    ----------
    pairs : list of (SeaState, SeaStateCell)
        Output of :func:`sea_states`.
    table : ScatterTable, optional
        Source table (its metadata go into the attributes).

    Returns
    -------
    xarray.Dataset
        Variables ``hm0`` [m], ``tp`` [s], ``te`` [s] (bin value, NaN if not a Te table),
        ``period`` [s] (bin value), ``probability`` [-], ``power_deep`` [W/m]; attributes
        ``spectrum``, ``tp_method`` (the Te -> Tp choice, recorded) and the table's
        metadata.
    """
    import xarray as xr

    hm0 = np.array([s.hs for s, _ in pairs], dtype=float)
    tp = np.array([s.tp for s, _ in pairs], dtype=float)
    te = np.array([np.nan if s.te_target is None else s.te_target for s, _ in pairs], dtype=float)
    period = np.array([c.period for _, c in pairs], dtype=float)
    prob = np.array([c.probability for _, c in pairs], dtype=float)
    kinds = sorted({s.spectrum for s, _ in pairs})
    methods = sorted({s.tp_method for s, _ in pairs})
    power = np.where(np.isfinite(te), wave_power_deep(hm0=hm0, te=np.nan_to_num(te)), np.nan)
    ds = xr.Dataset(
        {
            "hm0": ("sea_state", hm0, {"units": "m", "long_name": "spectral significant wave height Hm0"}),
            "tp": ("sea_state", tp, {"units": "s", "long_name": "spectral peak period Tp"}),
            "te": ("sea_state", te, {"units": "s", "long_name": "energy period T_-1,0"}),
            "period": ("sea_state", period, {"units": "s", "long_name": "period bin of the table"}),
            "probability": ("sea_state", prob, {"units": "1", "long_name": "occurrence probability"}),
            "power_deep": ("sea_state", power, {"units": "W/m", "long_name": "deep-water wave power"}),
        },
        coords={"sea_state": np.arange(len(pairs))},
        attrs={"spectrum": ",".join(kinds), "tp_method": ",".join(methods)},
    )
    if table is not None:
        for k, v in table.metadata().items():
            ds.attrs[f"table_{k}"] = str(v)
    return ds
