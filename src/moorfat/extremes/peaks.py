"""Peaks of a tension record: the maxima between mean-level up-crossings, their samples
(one record or pooled seeds) and the counts over thresholds.

Plain functions on plain data: the workers reduce each record to a :class:`PeakSample`
(:func:`record_peaks`), the post-processing pools the seeds of one sea state and tide case
(:func:`pool_peaks`) and fits them (:func:`moorfat.extremes.short_term.short_term_extremes`).

Conventions
-----------
Peaks
    The **global maxima between successive mean-level up-crossings** of the tension
    (one per zero-up-crossing cycle of ``T - mean(T)``), plus the last positive
    half-cycle when it ends with a down-crossing; the part before the first up-crossing
    is not a complete cycle and is left out. This is ``qats.signal.find_maxima`` (DNV's
    ``dnvgl/qats``) [1]_. They are stored as *excesses* over their own record's mean
    level; pooled seeds put them over the duration-weighted mean level. The same
    definition works on a turning-point series (peaks and valleys at arbitrary times):
    give its duration and the record's mean level, since the mean of turning points is
    not the time mean.

References
----------
.. [1] DNV, ``qats`` (``github.com/dnvgl/qats``, commit ed61fcc), ``qats/signal.py``
   ``find_maxima``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .peak_fits import as_finite_series

__all__ = ["PeakSample", "upcrossing_peaks", "upcrossing_peak_indices", "record_peaks", "pool_peaks",
           "peaks_over_threshold", "threshold_statistics"]


# ============================================================================ peaks
def upcrossing_peaks(values, *, level: float) -> np.ndarray:
    """Global maxima between successive up-crossings of ``level`` (qats ``find_maxima``).

    A sample counts as above the level when ``x > level``. Each complete cycle between
    two up-crossings gives its largest value; the last positive half-cycle is included
    when it ends with a down-crossing; the part before the first up-crossing is not.

    Parameters
    ----------
    values : array_like
        Tension history or its turning points, shape (n_time,) [N].
    level : float
        Crossing level, normally the record's mean tension [N].

    Returns
    -------
    numpy.ndarray
        Peaks in order of occurrence, shape (n_peaks,) [N]; all ``> level``. Empty when
        the series does not complete a cycle.
    """
    x = as_finite_series(values)
    bounds = _cycle_bounds(x, level)
    if bounds.size < 2:
        return np.zeros(0)
    return np.maximum.reduceat(x[: bounds[-1]], bounds[:-1])


def _cycle_bounds(x: np.ndarray, level: float) -> np.ndarray:
    """Start indices of the cycles between up-crossings of ``level``, and the end of the last.

    Fewer than two entries when the series completes no cycle.
    """
    if not math.isfinite(level):
        raise InputError("must be finite", key="level", value=level)
    above = x > level
    up = np.flatnonzero(~above[:-1] & above[1:]) + 1
    down = np.flatnonzero(above[:-1] & ~above[1:]) + 1
    if up.size and down.size and down[-1] > up[-1]:
        return np.append(up, down[-1])
    return up


def upcrossing_peak_indices(values, *, level: float) -> np.ndarray:
    """Indices of the :func:`upcrossing_peaks` in ``values`` (the first sample of each cycle's maximum).

    For the peaks' times (``time[index]``), e.g. to tell them apart by population
    (:func:`moorfat.extremes.snatch.label_peaks`).

    Parameters
    ----------
    values : array_like
        Tension history or its turning points, shape (n_time,) [N].
    level : float
        Crossing level [N].

    Returns
    -------
    numpy.ndarray
        Integer indices, shape (n_peaks,), increasing; ``values[index]`` equals
        :func:`upcrossing_peaks` exactly.
    """
    x = as_finite_series(values)
    bounds = _cycle_bounds(x, level)
    if bounds.size < 2:
        return np.zeros(0, dtype=np.int64)
    peak = np.maximum.reduceat(x[: bounds[-1]], bounds[:-1])
    at_peak = np.flatnonzero(x[bounds[0]: bounds[-1]] == np.repeat(peak, np.diff(bounds))) + bounds[0]
    # each cycle holds its maximum: the first match at or after the cycle's start is in it
    return at_peak[np.searchsorted(at_peak, bounds[:-1])]


@dataclass(frozen=True, eq=False)
class PeakSample:
    """Peaks of one or more records of the same sea state and tide case.

    Attributes
    ----------
    excess : numpy.ndarray
        Peaks minus their own record's mean level, shape (n_peaks,) [N], all > 0.
    level : float
        Mean level the peaks stand on [N] (duration-weighted over pooled records).
    std : float
        Standard deviation of the tension [N] (pooled; NaN if not known).
    duration : float
        Total length the peaks come from [s].
    record_maxima : numpy.ndarray
        Largest tension of each record, shape (n_records,) [N].
    record_durations : numpy.ndarray
        Length of each record, shape (n_records,) [s].
    """

    excess: np.ndarray
    level: float
    std: float
    duration: float
    record_maxima: np.ndarray = field(default_factory=lambda: np.zeros(0))
    record_durations: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        ex = np.array(self.excess, dtype=float).ravel()
        if ex.size and (not np.all(np.isfinite(ex)) or ex.min() <= 0.0):
            raise InputError("peak excesses over the mean level must be finite and > 0", key="excess")
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise InputError("must be > 0 [s]", key="duration", value=self.duration)
        if not math.isfinite(self.level):
            raise InputError("must be finite [N]", key="level", value=self.level)
        mx = np.array(self.record_maxima, dtype=float).ravel()
        rd = np.array(self.record_durations, dtype=float).ravel()
        if mx.shape != rd.shape:
            raise InputError("record_maxima and record_durations differ in length", key="record_maxima")
        for a in (ex, mx, rd):
            a.setflags(write=False)
        object.__setattr__(self, "excess", ex)
        object.__setattr__(self, "record_maxima", mx)
        object.__setattr__(self, "record_durations", rd)
        object.__setattr__(self, "level", float(self.level))
        object.__setattr__(self, "std", float(self.std))
        object.__setattr__(self, "duration", float(self.duration))

    @property
    def peaks(self) -> np.ndarray:
        """Peak tensions ``level + excess``, shape (n_peaks,) [N]."""
        return self.level + self.excess

    @property
    def n_peaks(self) -> int:
        """Number of peaks."""
        return int(self.excess.size)

    @property
    def n_records(self) -> int:
        """Number of records pooled."""
        return int(self.record_maxima.size)

    @property
    def peak_rate(self) -> float:
        """Peaks per second [1/s] (the mean up-crossing rate)."""
        return self.n_peaks / self.duration

    def to_dict(self) -> dict:
        """Plain JSON-able data (for the result journal); inverse of :meth:`from_dict`."""
        return {"excess_N": self.excess.tolist(), "level_N": self.level,
                "std_N": None if math.isnan(self.std) else self.std, "duration_s": self.duration,
                "record_maxima_N": self.record_maxima.tolist(), "record_durations_s": self.record_durations.tolist()}

    @classmethod
    def from_dict(cls, data: dict) -> PeakSample:
        """Rebuild from :meth:`to_dict`."""
        std = data.get("std_N")
        return cls(np.asarray(data["excess_N"], float), float(data["level_N"]),
                   math.nan if std is None else float(std), float(data["duration_s"]),
                   np.asarray(data.get("record_maxima_N", []), float),
                   np.asarray(data.get("record_durations_s", []), float))


def record_peaks(values, *, dt: float | None = None, time=None, duration: float | None = None,
                 level: float | None = None, std: float | None = None) -> PeakSample:
    """Peaks of one record (maxima between mean up-crossings), as a :class:`PeakSample`.

    Give exactly one of ``dt`` (evenly sampled), ``time`` (sample times) or ``duration``
    (values at arbitrary times, e.g. the record's turning points).

    Parameters
    ----------
    values : array_like
        Tension, shape (n_time,) [N]: samples after the transient, or turning points.
    dt : float, optional
        Sample step [s]; the record stands for ``n_time * dt``.
    time : array_like, optional
        Sample times, shape (n_time,) [s], increasing; the record stands for
        ``n_time x`` the median step (as :func:`moorfat.fatigue.record_window`).
    duration : float, optional
        Length the values stand for [s], for values at arbitrary times; then ``level``
        is required.
    level : float, optional
        Crossing level [N]; default the mean of the samples (not allowed with
        ``duration``: the mean of turning points is not the time mean).
    std : float, optional
        Standard deviation of the tension [N] for the Rayleigh reference; default that
        of the samples (NaN with ``duration``).

    Returns
    -------
    PeakSample
        One record.
    """
    x = as_finite_series(values)
    given = [k for k, v in (("dt", dt), ("time", time), ("duration", duration)) if v is not None]
    if len(given) != 1:
        raise InputError(f"give exactly one of dt, time, duration (got {given or 'none'})", key="dt")
    if x.size < 3:
        raise InputError("too few values for peaks (need >= 3)", key="tension", value=int(x.size))
    if dt is not None:
        if not (math.isfinite(dt) and dt > 0):
            raise InputError("must be > 0 [s]", key="dt", value=dt)
        span = x.size * float(dt)
    elif time is not None:
        t = np.asarray(time, dtype=float).ravel()
        if t.shape != x.shape:
            raise InputError(f"time has {t.size} values, tension {x.size}", key="time")
        step = np.diff(t)
        if np.any(~np.isfinite(step)) or np.any(step <= 0):
            raise InputError("time must increase", key="time")
        span = x.size * float(np.median(step))
    else:
        if not (math.isfinite(duration) and duration > 0):
            raise InputError("must be > 0 [s]", key="duration", value=duration)
        if level is None:
            raise InputError("values at arbitrary times (turning points) need the record's mean level", key="level")
        span = float(duration)
    sampled = duration is None
    lev = float(np.mean(x)) if level is None else float(level)
    sd = (float(np.std(x)) if sampled else math.nan) if std is None else float(std)
    pk = upcrossing_peaks(x, level=lev)
    return PeakSample(pk - lev, lev, sd, span, np.array([x.max()]), np.array([span]))


def pool_peaks(samples: Sequence[PeakSample]) -> PeakSample:
    """Pool the peaks of several records (seeds) of one sea state and tide case.

    Parameters
    ----------
    samples : sequence of PeakSample
        Records to pool.

    Returns
    -------
    PeakSample
        Excesses concatenated; level the duration-weighted mean of the records' levels
        [N]; std pooled about it [N] (NaN if any is unknown); durations summed [s].
    """
    samples = list(samples)
    if not samples:
        raise InputError("no records to pool", key="samples")
    w = np.array([s.duration for s in samples])
    lev = np.array([s.level for s in samples])
    sd = np.array([s.std for s in samples])
    level = float(np.sum(w * lev) / w.sum())
    std = float(np.sqrt(np.sum(w * (sd**2 + (lev - level) ** 2)) / w.sum())) if np.all(np.isfinite(sd)) else math.nan
    # each record's peaks keep their excess over their own level (seeds' means differ by noise)
    return PeakSample(np.concatenate([s.excess for s in samples]), level, std, float(w.sum()),
                      np.concatenate([s.record_maxima for s in samples]),
                      np.concatenate([s.record_durations for s in samples]))


# ============================================================================ thresholds
def peaks_over_threshold(sample: PeakSample, *, pretension: float, threshold: float) -> int:
    """Number of peaks whose ``T - F_p`` exceeds ``threshold`` (the study's criterion).

    Parameters
    ----------
    sample : PeakSample
        Peaks of a record (or pooled records).
    pretension : float
        ``F_p`` [N].
    threshold : float
        On ``T - F_p`` [N] (the study: ``F_p``, i.e. tension above twice the pretension).

    Returns
    -------
    int
    """
    return int(np.count_nonzero(sample.peaks - pretension > threshold))


def threshold_statistics(tension, *, pretension: float, peak_threshold: float, low_threshold: float,
                         dt: float | None = None, time=None) -> dict:
    """Threshold statistics of one sampled record (per record; per year see ``moorfat.extremes.long_term``).

    Parameters
    ----------
    tension : array_like
        Samples after the transient, shape (n_time,) [N].
    pretension : float
        ``F_p`` [N].
    peak_threshold : float
        Threshold on ``T - F_p`` of the peaks (maxima between mean up-crossings) [N].
    low_threshold : float
        Low-tension level (slack risk) [N]; time with ``T < low_threshold`` is counted,
        each sample standing for one step.
    dt : float, optional
        Sample step [s].
    time : array_like, optional
        Sample times [s] (instead of ``dt``).

    Returns
    -------
    dict
        ``peaks_over_threshold`` [-], ``n_peaks`` [-], ``low_tension_fraction`` [-],
        ``low_tension_duration_s`` [s], ``duration_s`` [s].
    """
    if dt is None and time is None:
        raise InputError("the time below a level needs a sampled record: give dt or time", key="dt")
    x = as_finite_series(tension)
    sample = record_peaks(x, dt=dt, time=time)
    frac = float(np.count_nonzero(x < low_threshold) / x.size)
    return {"peaks_over_threshold": peaks_over_threshold(sample, pretension=pretension, threshold=peak_threshold),
            "n_peaks": sample.n_peaks, "low_tension_fraction": frac,
            "low_tension_duration_s": frac * sample.duration, "duration_s": sample.duration}
