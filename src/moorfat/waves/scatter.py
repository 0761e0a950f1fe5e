"""Sites: scatter tables, sea-state selection and the wave power resource.

A site is a joint occurrence table of sea states (a *scatter table*: occurrence of
wave-height x wave-period bins) plus the tide levels the device sees. This module loads
and validates scatter tables, selects the sea states a study simulates and computes the
wave power resource. Tide cases and what they do to the device are in
:mod:`moorfat.model.tide` and :mod:`moorfat.model.statics`.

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

References
----------
.. [1] IEC TS 62600-101:2015, Marine energy - Wave, tidal and other water current
   converters - Part 101: Wave energy resource assessment and characterization
   (omnidirectional wave power ``J = rho g sum S_i c_g,i df_i`` from the variance
   density spectrum and the linear group velocity at the site depth; in deep water
   ``J = rho g^2 Hm0^2 Te / (64 pi)``).
.. [2] DNV (2010). DNV-RP-C205 Environmental conditions and environmental loads,
   section 3.2 (linear wave theory: dispersion relation ``omega^2 = g k tanh(k h)``,
   group velocity).
"""

from __future__ import annotations

import csv
import logging
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..constants import G, RHO, SECONDS_PER_YEAR
from ..datafiles import data_folder
from ..errors import InputError
from ..model.tide import TideCase, check_tide_cases, parse_tide_cases, tide_devices, tide_equilibrium  # noqa: F401 (re-exported)
from .spectra import (
    TE_OVER_TP_RATIO,
    SeaState,
    moments_on_grid,
    normalise_kind,
    peak_period,
    spectral_density,
    spectrum_periods,
    tp_from_te,
)

logger = logging.getLogger(__name__)

PERIOD_TYPES = ("te", "tp", "tz", "t01")
_PERIOD_ALIASES = {"t02": "tz", "t_02": "tz", "t-1,0": "te", "t_-1,0": "te", "tm-1,0": "te", "t10": "te", "t_10": "te"}
HEIGHT_TYPES = ("hm0", "hs")
VALUE_KINDS = ("percent", "probability", "counts")
_REQUIRED_KEYS = ("site", "source", "period", "height", "units", "values", "directions")
_KNOWN_KEYS = _REQUIRED_KEYS + ("rows", "tide", "total", "tolerance")
_PERIOD_LABEL = {"te": "Te", "tp": "Tp", "tz": "Tz", "t01": "T01"}
_HEIGHT_LABEL = {"hm0": "Hm0", "hs": "Hs"}


# ------------------------------------------------------------- scatter table
@dataclass(frozen=True, eq=False)
class SeaStateCell:
    """One non-empty cell of a scatter table.

    Attributes
    ----------
    hm0 : float
        Height bin centre [m].
    period : float
        Period bin centre [s] (of the table's ``period_type``).
    probability : float
        Occurrence probability [-] (fraction of time).
    i_height, i_period : int
        Indices into the table's ``heights`` and ``periods``.
    """

    hm0: float
    period: float
    probability: float
    i_height: int
    i_period: int


@dataclass(frozen=True, eq=False)
class ScatterTable:
    """A validated sea-state occurrence table.

    Parameters
    ----------
    site : str
        Site name.
    source : str
        Citation.
    period_type : str
        ``"te"``, ``"tp"``, ``"tz"`` or ``"t01"``.
    height_type : str
        ``"hm0"`` or ``"hs"``.
    heights : numpy.ndarray
        Height bin centres [m], shape (n_height,), strictly increasing.
    periods : numpy.ndarray
        Period bin centres [s], shape (n_period,), strictly increasing.
    probability : numpy.ndarray
        Occurrence probability [-], shape (n_height, n_period), totalling 1.
    values_kind : str
        How the file gave the values: ``"percent"``, ``"probability"`` or ``"counts"``.
    raw_total : float
        Sum of the values as given in the file (100, 1, or the count total).
    directions : str
        ``"merged"`` or a sector description.
    tide : tuple of TideCase
        Tide cases of the site (may be empty).
    path : str
        File the table came from ("" if built in memory).
    notes : str
        Free comment lines of the header.
    """

    site: str
    source: str
    period_type: str
    height_type: str
    heights: np.ndarray
    periods: np.ndarray
    probability: np.ndarray
    values_kind: str = "probability"
    raw_total: float = 1.0
    directions: str = "merged"
    tide: tuple = field(default_factory=tuple)
    path: str = ""
    notes: str = ""

    def __post_init__(self) -> None:
        pt = _PERIOD_ALIASES.get(str(self.period_type).lower(), str(self.period_type).lower())
        ht = str(self.height_type).lower()
        if pt not in PERIOD_TYPES:
            raise InputError(f"allowed: {', '.join(PERIOD_TYPES)}", source=self.path or None, key="period",
                             value=self.period_type)
        if ht not in HEIGHT_TYPES:
            raise InputError(f"allowed: {', '.join(HEIGHT_TYPES)}", source=self.path or None, key="height",
                             value=self.height_type)
        object.__setattr__(self, "period_type", pt)
        object.__setattr__(self, "height_type", ht)
        h = np.array(self.heights, dtype=float)
        t = np.array(self.periods, dtype=float)
        p = np.array(self.probability, dtype=float)
        src = self.path or None
        if p.shape != (len(h), len(t)):
            raise InputError(f"probability must have shape (n_height, n_period) = ({len(h)}, {len(t)}), got {p.shape}",
                             source=src, key="probability")
        _check_bins(h, "height", src)
        _check_bins(t, "period", src)
        bad = np.argwhere(~np.isfinite(p) | (p < 0))
        if len(bad):
            i, j = bad[0]
            raise InputError("probability must be finite and >= 0", source=src,
                             key=self.cell_name(h[i], t[j]), value=float(p[i, j]))
        if abs(p.sum() - 1.0) > 1e-9:
            raise InputError(f"probabilities must total 1, they total {p.sum():.9g}", source=src, key="total",
                             value=float(p.sum()))
        for a in (h, t, p):
            a.setflags(write=False)
        object.__setattr__(self, "heights", h)
        object.__setattr__(self, "periods", t)
        object.__setattr__(self, "probability", p)
        object.__setattr__(self, "tide", check_tide_cases(self.tide, source=src) if self.tide else tuple())

    # ------------------------------------------------------------ names
    @property
    def name(self) -> str:
        """Short name (file stem, or the site name)."""
        return Path(self.path).stem if self.path else self.site

    @property
    def period_label(self) -> str:
        """``"Te"``, ``"Tp"``, ``"Tz"`` or ``"T01"``."""
        return _PERIOD_LABEL[self.period_type]

    @property
    def height_label(self) -> str:
        """``"Hm0"`` or ``"Hs"``."""
        return _HEIGHT_LABEL[self.height_type]

    def cell_name(self, height: float, period: float) -> str:
        """Human name of a cell, e.g. ``"cell Te = 16 s, Hm0 = 0.75 m"``."""
        return f"cell {self.period_label} = {period:g} s, {self.height_label} = {height:g} m"

    # ------------------------------------------------------------ content
    @property
    def percent(self) -> np.ndarray:
        """Occurrence [%], shape (n_height, n_period)."""
        return self.probability * 100.0

    @property
    def n_non_empty(self) -> int:
        """Number of cells with non-zero probability."""
        return int(np.count_nonzero(self.probability))

    def cells(self, *, min_percent: float | None = None) -> list[SeaStateCell]:
        """Non-empty cells, optionally only those with occurrence strictly above a threshold.

        Parameters
        ----------
        min_percent : float, optional
            Keep cells with occurrence ``> min_percent`` [%] (the study's "> 0.5 %"
            selection). ``None`` keeps every non-empty cell.

        Returns
        -------
        list of SeaStateCell
            Ordered by period, then height.
        """
        thr = 0.0 if min_percent is None else float(min_percent) / 100.0
        if min_percent is not None and not (math.isfinite(thr) and thr >= 0):
            raise InputError("threshold must be a non-negative percentage", key="min_percent", value=min_percent)
        out = []
        for j, t in enumerate(self.periods):
            for i, h in enumerate(self.heights):
                p = float(self.probability[i, j])
                if p > thr:
                    out.append(SeaStateCell(float(h), float(t), p, i, j))
        return out

    def to_dataframe(self, *, percent: bool = True):
        """The table as a pandas DataFrame: rows period bins, columns height bins."""
        import pandas as pd

        values = (self.percent if percent else self.probability).T
        return pd.DataFrame(
            values,
            index=pd.Index(self.periods, name=f"{self.period_label} [s]"),
            columns=pd.Index(self.heights, name=f"{self.height_label} [m]"),
        )

    def to_xarray(self):
        """The table as an xarray DataArray of probability, dims (height, period)."""
        import xarray as xr

        return xr.DataArray(
            np.array(self.probability),
            dims=("height", "period"),
            coords={
                "height": ("height", np.array(self.heights), {"units": "m", "long_name": self.height_label}),
                "period": ("period", np.array(self.periods), {"units": "s", "long_name": self.period_label}),
            },
            name="probability",
            attrs={"units": "1", "long_name": "occurrence probability", "site": self.site, "source": self.source},
        )

    def metadata(self) -> dict:
        """Plain-data description for result attributes."""
        return {
            "site": self.site,
            "source": self.source,
            "period_type": self.period_type,
            "height_type": self.height_type,
            "values_kind": self.values_kind,
            "raw_total": float(self.raw_total),
            "directions": self.directions,
            "path": self.path,
            "tide": [(c.level, c.fraction) for c in self.tide],
        }


def _check_bins(values: np.ndarray, what: str, source: str | None) -> None:
    if values.ndim != 1 or len(values) == 0:
        raise InputError(f"{what} bins must be a non-empty 1-D array", source=source, key=f"{what} bins")
    for v in values:
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{what} bins must be positive finite numbers", source=source, key=f"{what} bin",
                             value=float(v))
    d = np.diff(values)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0))
        kind = "duplicate" if d[i] == 0 else "decreasing"
        raise InputError(f"{what} bins must be strictly increasing ({kind} bin after {values[i]:g})",
                         source=source, key=f"{what} bin {i + 2}", value=float(values[i + 1]))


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
    period_type = _PERIOD_ALIASES.get(header["period"].lower(), header["period"].lower())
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
    pl, hl = _PERIOD_LABEL[period_type], _HEIGHT_LABEL[height_type]
    if rows == "period":
        return f"cell {pl} = {row_bin:g} s, {hl} = {col_bin:g} m"
    return f"cell {hl} = {row_bin:g} m, {pl} = {col_bin:g} s"


# --------------------------------------------------------------- resource
def wavenumber(omega, *, depth: float | None = None, g: float = G) -> np.ndarray:
    """Wave number from the linear dispersion relation ``omega^2 = g k tanh(k h)``.

    Linear wave theory, DNV-RP-C205 (2010) section 3.2. Solved by Newton iterations from
    the deep- or shallow-water value; ``depth=None`` gives deep water ``omega^2/g``.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape, > 0.
    depth : float, optional
        Water depth ``h`` [m].
    g : float
        Gravity [m/s^2].

    Returns
    -------
    numpy.ndarray
        ``k`` [rad/m], same shape as ``omega``.
    """
    w = np.asarray(omega, dtype=float)
    k0 = w**2 / g
    if depth is None or np.isinf(depth):
        return k0
    h = float(depth)
    if not h > 0:
        raise InputError("depth must be positive [m]", key="depth", value=depth)
    k = np.where(k0 * h < 1.0, w / np.sqrt(g * h), k0)  # shallow / deep first guess
    k = np.maximum(k, k0)
    for _ in range(50):
        th = np.tanh(k * h)
        f = g * k * th - w**2
        df = g * th + g * k * h * (1.0 - th**2)
        step = f / df
        k = k - step
        if np.all(np.abs(step) <= 1e-13 * np.maximum(k, 1e-12)):
            break
    return k


def group_velocity(omega, *, depth: float | None = None, g: float = G) -> np.ndarray:
    """Linear group velocity ``c_g = (omega / k) / 2 (1 + 2 k h / sinh(2 k h))`` [m/s].

    Linear wave theory, DNV-RP-C205 (2010) section 3.2; deep water ``g / (2 omega)``.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], > 0, any shape.
    depth : float, optional
        Water depth [m]; ``None`` = deep water.
    g : float
        Gravity [m/s^2].

    Returns
    -------
    numpy.ndarray
        Same shape as ``omega`` [m/s].
    """
    w = np.asarray(omega, dtype=float)
    if depth is None or np.isinf(depth):
        return g / (2.0 * w)
    k = wavenumber(w, depth=depth, g=g)
    kh2 = 2.0 * k * float(depth)
    n = 0.5 * (1.0 + np.where(kh2 < 700, kh2 / np.sinh(np.minimum(kh2, 700)), 0.0))
    return n * w / k


def wave_power_deep(*, hm0, te, rho: float = RHO, g: float = G):
    """Deep-water wave power per metre of crest ``P = rho g^2 Hm0^2 Te / (64 pi)``.

    IEC TS 62600-101:2015 (and model.md section 8); exact for any spectrum in
    deep water since ``rho g int S c_g d omega = rho g^2 m_-1 / 2``.

    Parameters
    ----------
    hm0 : float or array_like
        Significant wave height [m].
    te : float or array_like
        Energy period ``T_-1,0`` [s] (broadcast with ``hm0``).
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].

    Returns
    -------
    float or numpy.ndarray
        ``P`` [W/m].
    """
    return rho * g**2 * np.asarray(hm0, dtype=float) ** 2 * np.asarray(te, dtype=float) / (64.0 * math.pi)


def wave_power_spectrum(omega, s, *, depth: float | None = None, rho: float = RHO, g: float = G) -> float:
    """Wave power per metre of crest from a spectrum, ``P = rho g int S(omega) c_g(omega) d omega``.

    IEC TS 62600-101:2015 (omnidirectional power from the variance density and
    the linear group velocity of finite depth, :func:`group_velocity`).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], shape (n,), increasing, > 0.
    s : array_like
        Spectral density [m^2 s/rad], shape (n,).
    depth : float, optional
        Water depth [m]; ``None`` = deep water.
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].

    Returns
    -------
    float
        ``P`` [W/m].
    """
    w = np.asarray(omega, dtype=float)
    s = np.asarray(s, dtype=float)
    if np.any(w <= 0):
        keep = w > 0
        w, s = w[keep], s[keep]
    return float(rho * g * np.trapezoid(s * group_velocity(w, depth=depth, g=g), w))


#: Grid used for the finite-depth power of a sea state [rad/s], shape (4000,).
_POWER_OMEGA = np.geomspace(0.02, 12.0, 4000)


def wave_power(
    *,
    hm0: float,
    te: float,
    depth: float | None = None,
    kind: str = "torsethaugen",
    tp: float | None = None,
    gamma: float | None = None,
    rho: float = RHO,
    g: float = G,
) -> float:
    """Wave power of a sea state per metre of crest, deep or finite depth.

    Deep water (``depth=None``): :func:`wave_power_deep`, independent of the spectrum
    shape. Finite depth: :func:`wave_power_spectrum` of the shape ``kind`` with Hm0 and Tp
    (Tp given, or converted exactly from Te by the shape's moments, falling back to
    ``Tp = Te / 0.9`` where the moments have no solution), scaled so that its deep-water
    limit is exactly :func:`wave_power_deep`.

    Parameters
    ----------
    hm0 : float
        Significant wave height [m].
    te : float
        Energy period [s].
    depth : float, optional
        Water depth [m].
    kind : str
        Spectrum shape for the finite-depth integral.
    tp : float, optional
        Peak period [s] of the shape (skips the conversion).
    gamma : float, optional
        JONSWAP peak enhancement [-].
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].

    Returns
    -------
    float
        ``P`` [W/m].
    """
    if depth is None:
        return float(wave_power_deep(hm0=hm0, te=te, rho=rho, g=g))
    if tp is None:
        try:
            tp = tp_from_te(te=te, hm0=hm0, kind=kind, method="moments", gamma=gamma)
        except InputError:
            tp = tp_from_te(te=te, hm0=hm0, kind=kind, method="ratio")
    w = _POWER_OMEGA
    s = spectral_density(w, kind=kind, hm0=hm0, tp=tp, gamma=gamma)
    m = moments_on_grid(w, s, orders=(-1, 0))
    # Scale the sampled spectrum to exactly hm0 (removes the grid's truncation error) and
    # the result by te / Te_shape, so that the deep-water limit is exactly
    # rho g^2 Hm0^2 Te / (64 pi) even where the fixed-ratio fallback gives the shape a
    # slightly different Te (with the moment conversion Te_shape = te to 1e-6).
    s = s * (hm0**2 / 16.0) / m[0]
    te_shape = 2 * math.pi * m[-1] / m[0]
    p = wave_power_spectrum(w, s, depth=depth, rho=rho, g=g)
    return float(p * te / te_shape)


def sea_state_power(table: ScatterTable, *, depth: float | None = None, kind: str = "jonswap",
                    rho: float = RHO, g: float = G) -> np.ndarray:
    """Wave power of every cell of a table [W/m], shape (n_height, n_period).

    For tables whose period is not Te, Te is computed from the shape ``kind`` with the
    cell's period (moments, :func:`moorfat.waves.spectra.peak_period`). Empty cells get 0.

    Returns
    -------
    numpy.ndarray
        Shape (n_height, n_period) [W/m].
    """
    out = np.zeros(table.probability.shape)
    for c in table.cells():
        te = energy_period(table, c, kind=kind)
        out[c.i_height, c.i_period] = wave_power(hm0=c.hm0, te=te, depth=depth, kind=kind, rho=rho, g=g)
    return out


def energy_period(table: ScatterTable, cell: SeaStateCell, *, kind: str = "jonswap") -> float:
    """Energy period of a cell [s]: the bin value for Te tables, else from the shape's moments."""
    if table.period_type == "te":
        return float(cell.period)
    kind = normalise_kind(kind)
    name = {"tp": "tp", "tz": "t02", "t01": "t01"}[table.period_type]
    try:
        tp = cell.period if name == "tp" else peak_period(kind=kind, hm0=cell.hm0, **{name: cell.period})
    except InputError as exc:
        raise InputError(exc.reason, source=table.path or None,
                         key=table.cell_name(cell.hm0, cell.period)) from None
    return float(spectrum_periods(kind=kind, hm0=cell.hm0, tp=tp)["te"])


def annual_energy(table: ScatterTable, *, depth: float | None = None, kind: str = "jonswap",
                  rho: float = RHO, g: float = G, seconds_per_year: float = SECONDS_PER_YEAR) -> float:
    """Annual available wave energy per metre of crest [MWh/m/year].

    ``E = sum_i p_i P_i T_year / 3.6e9`` with ``P_i`` from :func:`sea_state_power` and
    ``T_year`` from :data:`moorfat.constants.SECONDS_PER_YEAR` (365.25 days).

    Parameters
    ----------
    table : ScatterTable
        Site table.
    depth : float, optional
        Water depth [m] (``None``: deep water).
    kind : str
        Spectrum shape for Te conversions and the finite-depth integral.
    rho, g : float
        Water density [kg/m^3], gravity [m/s^2].
    seconds_per_year : float
        Length of the year [s].

    Returns
    -------
    float
        [MWh/m/year].
    """
    power = sea_state_power(table, depth=depth, kind=kind, rho=rho, g=g)
    return float(np.sum(table.probability * power) * seconds_per_year / 3.6e9)


def energy_per_cell(table: ScatterTable, *, depth: float | None = None, kind: str = "jonswap",
                    rho: float = RHO, g: float = G, seconds_per_year: float = SECONDS_PER_YEAR) -> np.ndarray:
    """Annual available energy of each cell [MWh/m/year], shape (n_height, n_period)."""
    power = sea_state_power(table, depth=depth, kind=kind, rho=rho, g=g)
    return table.probability * power * seconds_per_year / 3.6e9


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
                ss = SeaState(hm0=c.hm0, tp=c.period, kind=kind, gamma=gamma)
            elif table.period_type == "te":
                ss = SeaState.from_te(hm0=c.hm0, te=c.period, kind=kind, tp_method=tp_method, ratio=ratio,
                                      gamma=gamma, tp_bounds=tp_bounds)
            else:
                name = "t02" if table.period_type == "tz" else "t01"
                tp = peak_period(kind=kind, hm0=c.hm0, gamma=gamma, tp_bounds=tp_bounds, **{name: c.period})
                ss = SeaState(hm0=c.hm0, tp=tp, kind=kind, gamma=gamma, tp_method="moments")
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

    hm0 = np.array([s.hm0 for s, _ in pairs], dtype=float)
    tp = np.array([s.tp for s, _ in pairs], dtype=float)
    te = np.array([np.nan if s.te is None else s.te for s, _ in pairs], dtype=float)
    period = np.array([c.period for _, c in pairs], dtype=float)
    prob = np.array([c.probability for _, c in pairs], dtype=float)
    kinds = sorted({s.kind for s, _ in pairs})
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


def plot_scatter(table: ScatterTable, *, ax=None, percent: bool = True):
    """Draw a scatter table as a labelled heat map.

    Parameters
    ----------
    table : ScatterTable
        Table to draw.
    ax : matplotlib.axes.Axes, optional
        Axes (a new figure's if None).
    percent : bool
        Show percent (else probability).

    Returns
    -------
    matplotlib.axes.Axes
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    values = table.percent if percent else table.probability
    im = ax.pcolormesh(table.heights, table.periods, np.ma.masked_equal(values.T, 0), shading="nearest")
    ax.figure.colorbar(im, ax=ax, label="occurrence [%]" if percent else "probability [-]")
    ax.set_xlabel(f"{table.height_label} [m]")
    ax.set_ylabel(f"{table.period_label} [s]")
    ax.set_title(table.site)
    return ax
