"""Per-year threshold statistics and the long-term return tension, two ways.

Plain functions on plain data. Inputs per sea-state cell come from
:mod:`moorfat.extremes` (a :class:`~moorfat.extremes.StormMaximum` per sea state and tide
case) and from one exposure table: the seconds per year spent in each cell,
``E_i = p_sea_state * p_tide * SECONDS_PER_YEAR`` [s/year], the same weights as the
annual fatigue damage.

Per-year counts
---------------
A count per record ``c`` (peaks over a threshold, end-stop hits, slack events) over a
record of length ``d`` becomes ``c E_i / d`` per year in cell ``i``; a fraction of time
``f`` (time below a low-tension level) becomes ``f E_i`` seconds per year. Seeds are
averaged first, cells summed (:func:`events_per_year`, :func:`time_per_year`).

Long-term distribution of the short-term maxima
-----------------------------------------------
A year is a sequence of short-term stationary states ("storms") of duration ``D_i``:
``m_i = E_i / D_i`` of them in cell ``i`` per year. If the largest tension of one storm
in cell ``i`` has the distribution ``F_i(t)`` and the storms' maxima are independent, the
largest tension of ``N`` years is below ``t`` when every storm's is::

    P(T_max,N <= t) = prod_i F_i(t)^(N m_i) = exp( N sum_i (E_i / D_i) ln F_i(t) ).

With the exact form ``F_i = W_i^(n_i)`` (``n_i = nu_i D_i`` independent Weibull peaks at rate
``nu_i``) the storm length cancels: ``(E_i / D_i) ln F_i = E_i nu_i ln W_i(t)``, every
peak of the year counted once ("all-peaks" long-term distribution). With the Gumbel
form the result depends on ``D_i`` through the asymptote, slightly.

The **N-year return tension** ``t_N`` is defined by ``P(T_max,N <= t_N) = exp(-1)``,
i.e. ``N sum_i m_i (-ln F_i(t_N)) = 1``: the tension exceeded on average once in ``N``
years (Poisson exceedances; ``-ln F ~ 1 - F`` for ``F`` near 1). It is the
``1/e = 36.8 %`` quantile of the ``N``-year maximum, the same definition as the
short-term MPM (the 37 % quantile of the storm maximum). The other usual definition,
annual exceedance probability ``1/N`` (``P(T_max,1 <= t) = 1 - 1/N``), gives
``N ln(1 - 1/N)`` instead of ``-1`` on the left: ``-1.0101`` for ``N = 50``, ``-1.005``
for 100, the same ``t_N`` within a fraction of a Gumbel scale; it has no value for
``N = 1`` while this one does.

Check (tested): with one cell occupied all year, ``t_N`` equals the short-term
quantile ``exp(-1)`` of the storm maximum over ``N`` years of exposure.

The long-term value covers only the cells given: sea states left out of a study (the
rare, high cells below a probability cut) are missing from it, and they govern the tail.
:func:`long_term_return_tension` reports the exposure it covers.

Environmental contour (IFORM)
-----------------------------
The joint Hs-T model of a scatter table and its IFORM contour are
:mod:`moorfat.waves.contours` (re-exported here); the contour tension is the largest
short-term MPM over the contour's design sea states (:func:`contour_return_tension`).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence

import numpy as np
import pandas as pd
import xarray as xr

from ..constants import SECONDS_PER_YEAR
from ..errors import InputError
from ..waves.contours import (  # noqa: F401 (re-exported: the joint model and the contour live in moorfat.waves.contours)
    EnvironmentalContour,
    JointHsTModel,
    contour_design_points,
    fit_height_marginal,
    fit_joint_model,
    iform_alpha,
    iform_contour,
    table_samples,
)
from .distributions import narrow_to_crossing
from .short_term import MPM_QUANTILE, STORM_DURATION, ShortTermExtremes, StormMaximum  # noqa: F401 (STORM_DURATION re-exported)

logger = logging.getLogger(__name__)

__all__ = [
    "RETURN_QUANTILE",
    "events_per_year",
    "time_per_year",
    "long_term_log_cdf",
    "long_term_return_tension",
    "JointHsTModel",
    "EnvironmentalContour",
    "fit_height_marginal",
    "table_samples",
    "fit_joint_model",
    "iform_alpha",
    "iform_contour",
    "contour_design_points",
    "contour_return_tension",
    "compare_return_tension",
]

#: Probability that the N-year maximum stays below the N-year value [-]: exp(-1).
RETURN_QUANTILE: float = math.exp(-1.0)


# ============================================================================ per year
def _check_exposure(exposure: xr.DataArray) -> None:
    if "sea_state" not in exposure.dims:
        raise InputError("the exposure table needs a 'sea_state' dimension", key="exposure", value=exposure.dims)
    v = exposure.values
    if np.any(~np.isfinite(v)) or np.any(v < 0):
        raise InputError("exposure must be finite and >= 0 [s/year]", key="exposure")
    if float(exposure.sum()) > SECONDS_PER_YEAR * (1.0 + 1e-6):
        raise InputError("exposure sums to more than a year", key="exposure", value=float(exposure.sum()))


def _cells(per_cell: xr.DataArray, name: str, units: str) -> xr.Dataset:
    dims = [d for d in ("sea_state", "tide") if d in per_cell.dims]
    per_cell = per_cell.assign_attrs(long_name=f"{name} per year in the cell", units=units)
    total = per_cell.sum(dims).assign_attrs(long_name=f"{name} per year", units=units)
    return xr.Dataset({"per_cell": per_cell, "total": total})


def events_per_year(counts: xr.DataArray, *, duration, exposure: xr.DataArray) -> xr.Dataset:
    """Events per year from counts per record, weighted like the fatigue damage.

    Parameters
    ----------
    counts : xarray.DataArray
        Events per record [-] (peaks over a threshold, end-stop hits, slack events), dim
        ``sea_state`` and optionally ``tide`` and ``seed`` (other dims pass through).
    duration : float or xarray.DataArray
        Record length counted [s].
    exposure : xarray.DataArray
        Seconds per year in each cell [s/year], dims ``sea_state`` (and ``tide``).

    Returns
    -------
    xarray.Dataset
        ``per_cell`` (seed mean x exposure / duration) [1/year] and ``total`` summed over
        sea states and tides [1/year].
    """
    _check_exposure(exposure)
    d = duration if isinstance(duration, xr.DataArray) else float(duration)
    if np.any(np.asarray(d) <= 0):
        raise InputError("must be > 0 [s]", key="duration", value=duration)
    mean = counts.mean("seed") if "seed" in counts.dims else counts
    return _cells(mean * exposure / d, "events", "1/year")


def time_per_year(fraction: xr.DataArray, *, exposure: xr.DataArray) -> xr.Dataset:
    """Time per year from the fraction of each record spent in a state (e.g. low tension).

    Parameters
    ----------
    fraction : xarray.DataArray
        Fraction of the record [-], dim ``sea_state`` (optionally ``tide``, ``seed``).
    exposure : xarray.DataArray
        [s/year], dims ``sea_state`` (and ``tide``).

    Returns
    -------
    xarray.Dataset
        ``per_cell`` and ``total`` [s/year] (divide by 3600 for hours per year).
    """
    _check_exposure(exposure)
    if np.any((fraction.values < 0) | (fraction.values > 1)):
        raise InputError("fractions lie within 0..1", key="fraction")
    mean = fraction.mean("seed") if "seed" in fraction.dims else fraction
    return _cells(mean * exposure, "time", "s/year")


# ============================================================================ long term
def _check_cells(storms: Sequence[StormMaximum], exposure) -> tuple[list[StormMaximum], np.ndarray]:
    storms = list(storms)
    e = np.asarray(exposure, dtype=float).ravel()
    if len(storms) != e.size:
        raise InputError(f"{len(storms)} storm distributions for {e.size} exposures", key="exposure")
    if e.size == 0:
        raise InputError("no cells", key="storms")
    if np.any(~np.isfinite(e)) or np.any(e < 0) or e.sum() <= 0:
        raise InputError("exposure must be finite, >= 0 and not all zero [s/year]", key="exposure")
    if e.sum() > SECONDS_PER_YEAR * (1.0 + 1e-6):
        raise InputError("exposure sums to more than a year [s/year]", key="exposure", value=float(e.sum()))
    keep = e > 0
    return [s for s, k in zip(storms, keep) if k], e[keep]


def long_term_log_cdf(tension, *, storms: Sequence[StormMaximum], exposure, years: float = 1.0,
                      form: str = "exact") -> np.ndarray:
    """``ln P(largest tension in `years` <= t)`` over the cells (module notes).

    Parameters
    ----------
    tension : array_like
        Tensions ``t`` [N], any shape.
    storms : sequence of StormMaximum
        Storm-maximum distribution of each cell, shape (n_cells,).
    exposure : array_like
        Seconds per year in each cell [s/year], shape (n_cells,).
    years : float
        Exposure period [year].
    form : {"exact", "gumbel"}
        Storm-maximum form (see :meth:`moorfat.extremes.StormMaximum.logcdf`).

    Returns
    -------
    numpy.ndarray
        ``years sum_i (E_i / D_i) ln F_i(t)`` [-], shape of ``tension``.
    """
    storms, e = _check_cells(storms, exposure)
    t = np.asarray(tension, dtype=float)
    out = np.zeros_like(t)
    for s, ei in zip(storms, e):
        out = out + (ei / s.duration) * s.logcdf(t, form=form)
    return years * out


def _largest_quantile(cells: Sequence, q: np.ndarray, form: str) -> float:
    """``max_i cells[i].quantile(q[i])`` [N] (NaN quantiles left out), solving only the cells whose
    upper bound (``quantile_bounds``) reaches the largest lower bound: the same maximum."""
    bounds = [s.quantile_bounds(float(qi), form=form) for s, qi in zip(cells, q)]
    floor = max((lo for lo, _ in bounds if not math.isnan(lo)), default=-math.inf)
    values = [float(s.quantile(float(qi), form=form)) for (_, hi), s, qi in zip(bounds, cells, q)
              if not hi < floor]
    values = [v for v in values if not math.isnan(v)]
    return max(values) if values else math.nan


#: Points per round of :func:`_long_term_roots`' bracket narrowing [-].
_ROOT_GRID: int = 64


def _long_term_roots(cells: Sequence, m: np.ndarray, lo: np.ndarray, hi: np.ndarray, form: str) -> np.ndarray:
    """``t_N`` of each return period: the smallest ``t`` found with ``g(t) = sum_i m_i ln F_i(t) + 1 >= 0``.

    ``m`` (n_periods, n_cells) storms per cell in N years; ``lo``, ``hi`` (n_periods,) [N] the
    brackets. Every round evaluates each cell's ``logcdf`` once on :data:`_ROOT_GRID` points of
    every open bracket (a cell's distribution is one call however many points, where a scalar
    root search calls every cell per point) and keeps the grid interval where ``g`` turns
    non-negative (:func:`~moorfat.extremes.distributions.narrow_to_crossing`), until it is
    narrower than ``1e-9`` of the value (the tolerance of the Brent search this replaces).
    ``lo`` is returned where ``g(lo) > 0`` (rounding at a one-cell table, where
    ``lo == hi == t_N``), ``hi`` where ``g(hi) < 0``.
    """
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise ValueError("the long-term bracket is not finite (a cell without a quantile)")

    def g(t: np.ndarray, rows: np.ndarray) -> np.ndarray:  # t (len(rows), k) -> (len(rows), k)
        logs = np.stack([np.broadcast_to(np.asarray(s.logcdf(t, form=form), dtype=float), t.shape) for s in cells])
        return np.einsum("pc,cpk->pk", m[rows], logs) + 1.0

    ends = g(np.stack([lo, hi], axis=1), np.arange(m.shape[0]))
    out = np.where(ends[:, 0] > 0, lo, np.where(ends[:, 1] < 0, hi, np.nan))
    hi = narrow_to_crossing(lambda x, rows: g(x, rows) >= 0.0, np.where(np.isnan(out), lo, hi), hi, rtol=1e-9,
                            n_grid=_ROOT_GRID)
    return np.where(np.isnan(out), hi, out)


def long_term_return_tension(storms: Sequence[StormMaximum], *, exposure, return_periods=(1.0, 50.0, 100.0),
                             form: str = "exact") -> pd.DataFrame:
    """N-year return tension from the long-term distribution of the storm maxima.

    Solves ``N sum_i (E_i / D_i) ln F_i(t_N) = -1`` (module notes) by bracketing between
    per-cell quantiles, narrowed for every return period at once (:func:`_long_term_roots`).

    Parameters
    ----------
    storms : sequence of StormMaximum
        One per cell (sea state x tide case), shape (n_cells,).
    exposure : array_like
        [s/year] per cell, shape (n_cells,).
    return_periods : sequence of float
        ``N`` [year], each > 0.
    form : {"exact", "gumbel"}
        Storm-maximum form.

    Returns
    -------
    pandas.DataFrame
        One row per return period: ``return_period_years``, ``tension_N``, ``method``
        (``"long_term"``), ``form``, ``exposure_covered`` (fraction of the year the cells
        cover [-]), ``governing_cell`` (index of the cell with the largest share of the
        exceedance at ``t_N``).
    """
    storms_all = list(storms)
    cells, e = _check_cells(storms_all, exposure)
    index = np.flatnonzero(np.asarray(exposure, dtype=float).ravel() > 0)
    periods = np.asarray(return_periods, dtype=float).ravel()
    if periods.size == 0 or np.any(~np.isfinite(periods)) or np.any(periods <= 0):
        raise InputError("return periods must be > 0 [year]", key="return_periods", value=list(return_periods))
    if form not in ("exact", "gumbel"):
        raise InputError("allowed: exact, gumbel", key="form", value=form)
    m = periods[:, None] * e[None, :] / np.array([s.duration for s in cells])[None, :]  # storms in N years
    # F_N <= F_i^(m_i): t_N >= each cell's exp(-1/m_i) quantile; F_N >= prod of the
    # exp(-1/(n m_i)) quantiles' probabilities = exp(-1): t_N <= the largest of those
    lo = np.array([_largest_quantile(cells, np.exp(-1.0 / mp), form) for mp in m])
    hi = np.array([_largest_quantile(cells, np.exp(-1.0 / (len(cells) * mp)), form) for mp in m])
    rows = []
    for n_years, mp, t_n in zip(periods, m, _long_term_roots(cells, m, lo, hi, form)):
        share = [-mi * float(s.logcdf(t_n, form=form)) for mi, s in zip(mp, cells)]
        rows.append({"return_period_years": float(n_years), "tension_N": float(t_n), "method": "long_term",
                     "form": form, "exposure_covered": float(e.sum() / SECONDS_PER_YEAR),
                     "governing_cell": int(index[int(np.argmax(share))])})
    return pd.DataFrame(rows)



def contour_return_tension(extremes: Sequence[ShortTermExtremes], *, contour: EnvironmentalContour,
                           quantile: float = MPM_QUANTILE) -> dict:
    """Contour-route return tension: the largest short-term quantile over the design points.

    Parameters
    ----------
    extremes : sequence of ShortTermExtremes
        One per design point (already the largest over the tide cases), storm duration
        equal to the contour's state duration.
    contour : EnvironmentalContour
        The contour the points came from.
    quantile : float
        Quantile of the storm maximum taken [-]; default the MPM's 37 %.

    Returns
    -------
    dict
        ``tension_N`` [N], ``governing_point`` (index into ``extremes``), ``quantile``,
        ``return_period_years``, ``method`` (``"contour"``), ``per_point_N`` (list).
    """
    extremes = list(extremes)
    if not extremes:
        raise InputError("no design points", key="extremes")
    for i, ex in enumerate(extremes):
        if abs(ex.storm_duration - contour.state_duration) > 1e-6 * contour.state_duration:
            raise InputError(f"design point {i}: storm duration {ex.storm_duration:g} s differs from the contour's "
                             f"state duration {contour.state_duration:g} s", key="storm_duration",
                             value=ex.storm_duration)
    values = [float(ex.storm.quantile(quantile)) for ex in extremes]
    k = int(np.argmax(values))
    return {"tension_N": values[k], "governing_point": k, "quantile": float(quantile),
            "return_period_years": contour.return_period, "method": "contour", "per_point_N": values}


def compare_return_tension(*, long_term: float, contour: float) -> dict:
    """How the two routes differ.

    Parameters
    ----------
    long_term : float
        Long-term N-year tension [N].
    contour : float
        Contour tension for the same N [N].

    Returns
    -------
    dict
        ``long_term_N``, ``contour_N``, ``difference_N`` (contour - long term) [N],
        ``ratio`` (contour / long term) [-].
    """
    for name, v in (("long_term", long_term), ("contour", contour)):
        if not math.isfinite(v):
            raise InputError("must be finite [N]", key=name, value=v)
    return {"long_term_N": float(long_term), "contour_N": float(contour),
            "difference_N": float(contour - long_term),
            "ratio": float(contour / long_term) if long_term else math.nan}
