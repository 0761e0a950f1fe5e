"""Cycle counting and the tension history a record's counts and extremes see.

Plain functions on plain data; nothing here depends on the simulator or the fatigue
curves (:mod:`moorfat.fatigue` builds damage and assessments on them and re-exports
them).

* :func:`turning_points`, :func:`rainflow_cycles` and :func:`rainflow_arrays` (ASTM E1049-85
  5.4.4, the ``rainflow`` package's count compiled, :mod:`moorfat.fatigue.rainflow`: residue
  counted as half cycles), :func:`count_cycles` (a named or user
  counter), :func:`range_histogram` and :func:`range_mean_matrix`.
* :func:`tension_history`: the history every count and extreme of a simulated record is
  taken from, in the run and from the stored ``timeseries.nc`` alike -- the sampled series
  merged in time order with the turning points the integrator recorded at every
  (sub-)step (:mod:`moorfat.sim.integrator`), so that end-stop and slack snatch peaks that
  fall between output samples are counted at their true height whatever the output
  step. :func:`record_window` gives the length the sampled record stands for.

Why the merge is exact: the integrator evaluates the tension at every step and
sub-step; call that sequence the *fine history*. The stored turning points are all its
local maxima and minima (plus its first and last points and the point at the summary
start); the output samples are points of it too. A subsequence of a history that keeps
every turning point has the same turning points, so the merged series has exactly the
fine history's turning points: its rainflow count is the fine history's, and its
maximum and minimum are the fine history's (those of the summary). Where the output
step equals the time step and no step was sub-stepped, every turning point is a sample
and the merged series *is* the sampled series: counts are unchanged bit for bit.
Rainflow needs only the reversals, but the window of a record (from the end of the ramp)
starts at a point that is no reversal, so the merge rather than the turning points
alone is what reproduces the count of the window.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping
from typing import Any, NamedTuple

import numpy as np
import pandas as pd

from ..errors import InputError

logger = logging.getLogger(__name__)

__all__ = [
    "turning_points",
    "rainflow_cycles",
    "rainflow_arrays",
    "count_cycles",
    "range_histogram",
    "range_mean_matrix",
    "record_window",
    "History",
    "tension_history",
    "turning_point_variable",
    "TURNING_POINT_DIM",
    "TURNING_POINT_TIME",
    "COUNTERS",
]

#: Dimension of a record's turning-point series.
TURNING_POINT_DIM = "turning_point"
#: Variable holding the turning points' times [s] (over :data:`TURNING_POINT_DIM`).
TURNING_POINT_TIME = "turning_point_time"


def turning_points(signal) -> np.ndarray:
    """Peaks and valleys of a history (first and last samples included).

    Repeated values (plateaus) are collapsed; the input is not modified.

    Parameters
    ----------
    signal : array_like
        History, shape (n_time,) [any unit, e.g. N].

    Returns
    -------
    numpy.ndarray
        Turning-point values, shape (n_turning,), alternating peak / valley.

    Examples
    --------
    The plateaus ``1, 1`` and ``0, 0`` collapse and the rising ``0, 1, 2`` keeps its ends:

    >>> turning_points([0.0, 1.0, 1.0, 2.0, 1.0, 0.0, 0.0, 3.0])
    array([0., 2., 0., 3.])
    """
    x = np.asarray(signal, dtype=float).ravel()
    if x.size < 2:
        return x.copy()
    if not np.all(np.isfinite(x)):
        raise InputError("the signal holds NaN or infinite values", key="signal")
    keep = np.concatenate(([True], np.diff(x) != 0.0))
    x = x[keep]
    if x.size < 3:
        return x.copy()
    d = np.diff(x)
    turn = np.concatenate(([True], d[1:] * d[:-1] < 0.0, [True]))
    return x[turn]


def rainflow_cycles(signal) -> pd.DataFrame:
    """Rainflow cycles of a history (ASTM E1049-85 5.4.4, the ``rainflow`` package's count) [1]_.

    Counted by the compiled twin of ``rainflow.extract_cycles`` (:mod:`moorfat.fatigue.rainflow`:
    the package's cycles, in its order, bit for bit).

    Parameters
    ----------
    signal : array_like
        History, shape (n_time,) [e.g. N]; counted on its turning points.

    Returns
    -------
    pandas.DataFrame
        One row per counted (half) cycle, columns ``range`` (peak-to-trough *range*, unit
        of the signal), ``mean`` (cycle mean, unit of the signal) and ``count`` (1.0 for a
        full cycle, 0.5 for a half cycle).

    References
    ----------
    .. [1] ASTM E1049-85 (reapproved 2011), Standard practices for cycle counting in fatigue
       analysis, section 5.4.4 (rainflow counting).

    Examples
    --------
    The standard's own example history (its figure 6) and the counts of its table 4:
    ranges 3, 4, 6, 8, 9 with 0.5, 1.5, 0.5, 1.0, 0.5 cycles.

    >>> cycles = rainflow_cycles([-2, 1, -3, 5, -1, 3, -4, 4, -2])
    >>> cycles.groupby("range")["count"].sum().to_dict()
    {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}
    """
    rng, mean, cnt = rainflow_arrays(turning_points(signal))
    return pd.DataFrame({"range": rng, "mean": mean, "count": cnt})


def rainflow_arrays(signal) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`rainflow_cycles` as three arrays (no table): what the study's workers sum.

    Parameters
    ----------
    signal : array_like
        History, shape (n_time,) [e.g. N]; counted on its turning points.

    Returns
    -------
    range, mean, count : numpy.ndarray
        Per counted (half) cycle, in the counting order, shape (n_cycles,): the columns of
        :func:`rainflow_cycles` (the compiled count of :mod:`moorfat.fatigue.rainflow`,
        the ``rainflow`` package's cycles bit for bit).
    """
    from .rainflow import history_cycles

    x = np.asarray(signal, dtype=float).ravel()
    if x.size >= 2 and not np.all(np.isfinite(x)):  # turning_points' check
        raise InputError("the signal holds NaN or infinite values", key="signal")
    return history_cycles(x)


#: Cycle counters by name.
COUNTERS: dict[str, Callable] = {"rainflow": rainflow_cycles}


def count_cycles(signal, *, counter: str | Callable = "rainflow") -> pd.DataFrame:
    """Count cycles with a named or user counter.

    Parameters
    ----------
    signal : array_like
        History, shape (n_time,).
    counter : str or callable
        ``"rainflow"`` or ``f(signal) -> DataFrame(range, mean, count)``.

    Returns
    -------
    pandas.DataFrame
        Columns ``range``, ``mean``, ``count`` (see :func:`rainflow_cycles`).
    """
    if callable(counter):
        out = counter(np.array(signal, dtype=float, copy=True))
    elif counter in COUNTERS:
        out = COUNTERS[counter](signal)
    else:
        raise InputError(f"unknown counter; allowed: {sorted(COUNTERS)} or a callable", key="counter", value=counter)
    out = pd.DataFrame(out)
    missing = {"range", "count"} - set(out.columns)
    if missing:
        raise InputError(f"counter output lacks columns {sorted(missing)}", key="counter")
    if "mean" not in out:
        out = out.assign(mean=np.nan)
    return out[["range", "mean", "count"]]


def _edges(values: np.ndarray, *, bin_width=None, n_bins=None, edges=None) -> np.ndarray:
    given = sum(v is not None for v in (bin_width, n_bins, edges))
    if given != 1:
        raise InputError("give exactly one of bin_width, n_bins, edges", key="bins")
    if edges is not None:
        e = np.asarray(edges, dtype=float)
        if e.ndim != 1 or e.size < 2 or np.any(np.diff(e) <= 0):
            raise InputError("edges must increase strictly", key="edges", value=e.tolist())
        return e
    top = float(values.max()) if values.size else 1.0
    if n_bins is not None:
        if int(n_bins) < 1:
            raise InputError("must be >= 1", key="n_bins", value=n_bins)
        return np.linspace(0.0, top if top > 0 else 1.0, int(n_bins) + 1)
    if bin_width <= 0:
        raise InputError("must be > 0", key="bin_width", value=bin_width)
    n = max(1, int(math.ceil(top / bin_width)))
    if n * bin_width <= top:
        n += 1
    return np.arange(n + 1) * float(bin_width)


def range_histogram(cycles: pd.DataFrame, *, bin_width: float | None = None, n_bins: int | None = None,
                    edges=None, representative: str = "midpoint") -> pd.DataFrame:
    """Histogram of cycle ranges.

    Parameters
    ----------
    cycles : pandas.DataFrame
        Columns ``range`` and ``count`` (from :func:`count_cycles`).
    bin_width, n_bins, edges
        Exactly one: bin width [unit of range], number of bins from 0 to the largest
        range, or explicit increasing edges, shape (n_bins + 1,).
    representative : {"midpoint", "upper"}
        Value standing for each bin in later damage sums: midpoint (default) or upper
        edge (conservative). Cycles on an edge fall in the upper bin; the last edge is
        included in the last bin.

    Returns
    -------
    pandas.DataFrame
        One row per bin: ``lower``, ``upper``, ``representative`` [unit of range],
        ``count`` [cycles, half cycles as 0.5].
    """
    r = cycles["range"].to_numpy(dtype=float)
    c = cycles["count"].to_numpy(dtype=float)
    e = _edges(r, bin_width=bin_width, n_bins=n_bins, edges=edges)
    counts, _ = np.histogram(r, bins=e, weights=c)
    if representative == "midpoint":
        rep = 0.5 * (e[:-1] + e[1:])
    elif representative == "upper":
        rep = e[1:].copy()
    else:
        raise InputError("allowed: 'midpoint', 'upper'", key="representative", value=representative)
    outside = c[(r < e[0]) | (r > e[-1])].sum()
    if outside:
        logger.warning("%g cycles fall outside the histogram edges and are dropped", outside)
    return pd.DataFrame({"lower": e[:-1], "upper": e[1:], "representative": rep, "count": counts})


def range_mean_matrix(cycles: pd.DataFrame, *, range_edges, mean_edges) -> "xarray.DataArray":
    """Range-mean ("Markov") matrix of counted cycles.

    Parameters
    ----------
    cycles : pandas.DataFrame
        Columns ``range``, ``mean``, ``count``.
    range_edges : array_like
        Increasing range-bin edges, shape (n_range + 1,) [unit of the signal].
    mean_edges : array_like
        Increasing mean-bin edges, shape (n_mean + 1,) [unit of the signal].

    Returns
    -------
    xarray.DataArray
        Cycle counts, dims (``range``, ``mean``), coordinates the bin midpoints, with
        ``range_lower`` / ``range_upper`` / ``mean_lower`` / ``mean_upper`` coordinates.
    """
    import xarray as xr

    re_ = _edges(np.empty(0), edges=range_edges)
    me = _edges(np.empty(0), edges=mean_edges)
    h, _, _ = np.histogram2d(cycles["range"].to_numpy(float), cycles["mean"].to_numpy(float), bins=[re_, me],
                             weights=cycles["count"].to_numpy(float))
    return xr.DataArray(
        h, dims=("range", "mean"),
        coords={"range": 0.5 * (re_[:-1] + re_[1:]), "mean": 0.5 * (me[:-1] + me[1:]),
                "range_lower": ("range", re_[:-1]), "range_upper": ("range", re_[1:]),
                "mean_lower": ("mean", me[:-1]), "mean_upper": ("mean", me[1:])},
        attrs={"long_name": "cycle count", "units": "cycles", "bin_value": "midpoint"},
        name="cycles",
    )


def record_window(time, *, start: float = 0.0) -> tuple[np.ndarray, float]:
    """Samples of a record kept for fatigue and the length they represent.

    Parameters
    ----------
    time : array_like
        Sample times, shape (n_time,) [s], strictly increasing.
    start : float
        Transient discarded from the first sample [s].

    Returns
    -------
    keep : numpy.ndarray of bool
        Shape (n_time,): samples at ``time >= time[0] + start``.
    duration : float
        Length the kept samples stand for, ``n_kept x`` the median step [s] (each
        sample stands for one step, so records join without gaps or overlaps).
    """
    t = np.asarray(time, dtype=float)
    if start < 0:
        raise InputError("must be >= 0", key="skip", value=start)
    if t.size:
        from .history_compiled import window_steps

        fast = window_steps(t, t[0] + start)  # one compiled pass; None: times not finite and increasing
        if fast is not None and t.size - fast[0] >= 3:
            keep = np.zeros(t.size, bool)
            keep[fast[0]:] = True
            return keep, float((t.size - fast[0]) * fast[1])
    return _record_window_numpy(t, start)


def _record_window_numpy(t: np.ndarray, start: float) -> tuple[np.ndarray, float]:
    """:func:`record_window` in NumPy (the reference of the compiled pass, and the form that
    refuses a record: too short, or times that do not increase)."""
    keep = t >= t[0] + start if t.size else np.zeros(0, bool)
    if keep.sum() < 3:
        raise InputError("record too short after the transient", key="time", value=int(keep.sum()))
    step = np.diff(t[keep])
    if np.any(step <= 0):
        raise InputError("time must increase", key="time")
    return keep, float(keep.sum() * np.median(step))


def turning_point_variable(signal: str) -> str:
    """Name of the turning-point series stored beside a sampled signal (``SIGNAL_turning_points``)."""
    return f"{signal}_turning_points"


class History(NamedTuple):
    """A tension history for counting and extremes (see :func:`tension_history`).

    Attributes
    ----------
    time : numpy.ndarray
        Shape (n_points,) [s], non-decreasing (a located stop switch gives two points at
        one time: the values just before and just after it, in that order).
    value : numpy.ndarray
        Shape (n_points,) [unit of the signal, e.g. N].
    """

    time: np.ndarray
    value: np.ndarray


def tension_history(record: Mapping[str, Any], signal: str = "tension_fairlead", *, start: float = 0.0) -> History:
    """The history of ``signal`` that a record's counts and extremes see.

    The sampled series from ``time[0] + start`` on, merged in time order with the
    signal's turning-point series ``SIGNAL_turning_points`` over ``turning_point``
    (times in ``turning_point_time``), where the record has one (records of
    :func:`moorfat.sim.simulation.simulate` and their stored ``timeseries.nc``); a sample at
    the time of a stored point is that same evaluation and is taken once. Without a
    turning-point series (a measured record, a CSV) it is the sampled series itself.
    See the module docstring for why the merge gives exactly the count and the extremes
    of the integrator's every-step history.

    Parameters
    ----------
    record : xarray.Dataset or mapping
        ``time`` [s] (shape (n_time,), increasing), ``signal`` (shape (n_time,)) and
        optionally its turning-point series.
    signal : str
        Variable name (``"tension_fairlead"``, ``"tension_pto"``).
    start : float
        Transient discarded from the first sample [s] (as :func:`record_window`).

    Returns
    -------
    History
        ``time`` [s] and ``value`` [unit of the signal], shape (n_points,).
    """
    if start < 0:
        raise InputError("must be >= 0", key="skip", value=start)
    t = np.asarray(record["time"], dtype=float)
    x = np.asarray(record[signal], dtype=float)
    if t.shape != x.shape or t.ndim != 1:
        raise InputError(f"time {t.shape} and {signal} {x.shape} must be 1-D of one length", key=signal)
    t0 = t[0] + start if t.size else 0.0
    name = turning_point_variable(signal)
    if name not in record:
        keep = t >= t0
        return History(t[keep], x[keep])
    tt = np.asarray(record[TURNING_POINT_TIME], dtype=float)
    xt = np.asarray(record[name], dtype=float)
    if tt.shape != xt.shape or tt.ndim != 1:
        raise InputError(f"{TURNING_POINT_TIME} {tt.shape} and {name} {xt.shape} must be 1-D of one length", key=name)
    if np.any(np.diff(tt) < 0):
        raise InputError("turning-point times must not decrease", key=TURNING_POINT_TIME)
    from .history_compiled import merge_history

    merged = merge_history(t, x, tt, xt, t0)  # one compiled pass; None: unsorted or non-finite times
    return History(*(merged if merged is not None else _merge_history_numpy(t, x, tt, xt, t0)))


def _merge_history_numpy(t: np.ndarray, x: np.ndarray, tt: np.ndarray, xt: np.ndarray,
                         t0: float) -> tuple[np.ndarray, np.ndarray]:
    """The merge of :func:`tension_history` in NumPy (the reference of
    :func:`moorfat.fatigue.history_compiled.merge_history`, and the form for times it does not take)."""
    keep = t >= t0
    ts, xs = t[keep], x[keep]
    sel = tt >= t0
    tt, xt = tt[sel], xt[sel]
    if tt.size == 0:
        return ts, xs
    i = np.minimum(np.searchsorted(tt, ts), tt.size - 1)
    own = tt[i] != ts  # samples not already among the stored points
    ts, xs = ts[own], xs[own]
    # each stored point goes after the samples before it (no sample shares its time);
    # stored points at one time keep their order
    at = np.searchsorted(ts, tt)
    return np.insert(ts, at, tt), np.insert(xs, at, xt)
