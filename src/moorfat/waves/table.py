"""The scatter table of a site: a validated occurrence table of sea states and its cells.

A :class:`ScatterTable` holds the occurrence probability of wave-height x wave-period
bins (and the site's tide cases); :meth:`ScatterTable.cells` gives its non-empty cells as
:class:`SeaStateCell`. Files of this format are read by
:func:`moorfat.waves.scatter.load_scatter_table`, the resource of a table is
:mod:`moorfat.waves.resource`, the selection of the sea states a study simulates
:mod:`moorfat.waves.scatter`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model.tide import check_tide_cases

__all__ = ["PERIOD_TYPES", "PERIOD_ALIASES", "HEIGHT_TYPES", "PERIOD_LABELS", "HEIGHT_LABELS", "SeaStateCell",
           "ScatterTable"]

#: Period types of a table's period bins.
PERIOD_TYPES = ("te", "tp", "tz", "t01")
#: Other names of the period types (lower case).
PERIOD_ALIASES = {"t02": "tz", "t_02": "tz", "t-1,0": "te", "t_-1,0": "te", "tm-1,0": "te", "t10": "te", "t_10": "te"}
#: Height types of a table's height bins.
HEIGHT_TYPES = ("hm0", "hs")
#: Display label of each period type and height type.
PERIOD_LABELS = {"te": "Te", "tp": "Tp", "tz": "Tz", "t01": "T01"}
HEIGHT_LABELS = {"hm0": "Hm0", "hs": "Hs"}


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
        pt = PERIOD_ALIASES.get(str(self.period_type).lower(), str(self.period_type).lower())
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
        return PERIOD_LABELS[self.period_type]

    @property
    def height_label(self) -> str:
        """``"Hm0"`` or ``"Hs"``."""
        return HEIGHT_LABELS[self.height_type]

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
