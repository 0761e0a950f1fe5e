"""Storm-maximum estimates that hold for snatch loads: populations, competing risks, seeds, POT.

A record with end-stop contacts and slack re-tensioning holds two populations of peaks:
the wave-frequency peaks of the linear response and the snatch peaks, whose size the
contact law and the closing speed set; one Weibull through both runs away
(:mod:`moorfat.extremes`, "What the fit assumes"). The simulator's event table
(``event_kind``, ``event_start``, ``event_end``, ``event_peak_tension``) says which peaks
are snatch. Plain functions on plain arrays:

Populations (:func:`label_peaks`, :func:`pool_populations`)
    A peak (a maximum between mean up-crossings, timed by
    :func:`moorfat.extremes.upcrossing_peak_indices`) belongs to an event when it lies in
    ``[event_start, event_end + window]``, ``window`` = :data:`EVENT_WINDOW` = 2 s, the
    integrator's own window for ``event_peak_tension`` (``P_EVENT_AFTER``): every
    labelled peak is one its event's peak covers, so taking the labelled peaks out of the
    ordinary population and adding one peak per event loses no maximum. A peak in two
    windows goes to the event that started last. Labels: 0 ordinary, 1 stop contact
    (upper or lower), 2 slack re-tension.
Competing risks (:func:`competing_risk_storm`)
    The storm maximum stays below ``x`` when no ordinary peak and no event exceeds it::

        P(M <= x) = F_ord(x)^(n_ord T / T_rec) exp(-lambda T (1 - G(x)))

    ``F_ord`` a Weibull of the ordinary peaks (:func:`~moorfat.extremes.distributions.fit_weibull`,
    :func:`~moorfat.extremes.distributions.storm_maximum`, exact or Gumbel form), the events a
    Poisson process of rate ``lambda`` [1/s] whose peaks are independent draws of ``G``
    (stop and slack pooled). ``G`` is the empirical distribution of the event peaks with
    a generalised Pareto tail above their :data:`EVENT_TAIL_QUANTILE` quantile when that
    leaves :data:`~moorfat.extremes.distributions.MIN_EXCEEDANCES` events or more: the GPD is the
    limit law of exceedances of any parent with a limiting maximum (Pickands-Balkema-de
    Haan), so it assumes nothing of how closing speed maps to tension, and the body needs
    no model. With fewer, an exponential tail above their median (the shape fixed at 0,
    :mod:`moorfat.extremes.event_tail`); with under two above it, ``G`` is empirical,
    nothing above the largest event (``capped`` when the storm is longer than the records).
Seed maxima (:func:`seed_maxima_interval`, :func:`seeds_needed`)
    The Gumbel of the seeds' record maxima (:func:`moorfat.extremes.gumbel_seed_maxima`)
    and a percentile bootstrap of its MPM over the seeds; the interval narrows as
    ``1/sqrt(n)``, so a relative width ``w`` from ``n`` seeds asks ``n (w / w_target)^2``.
Peaks over threshold (:func:`pot_extremes`)
    A GPD (:func:`~moorfat.extremes.distributions.fit_gpd`) of all peaks above their
    :data:`POT_QUANTILE` quantile, exceedances Poisson: ``P(M <= x) = exp(-lambda_u T
    S(x))``; stability: the MPM refitted over the :data:`POT_STABILITY` quantiles, flagged
    above a :data:`POT_STABLE_SPREAD` spread. A tail-only check; it never governs.

Which of them a verdict uses, and when a cell is not assessable: :mod:`moorfat.extremes.verdict`.

MPM = the 37 % quantile of the storm maximum (``qats``' convention), ``q90`` its 90 %.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..errors import InputError
from ..output import plain_json
from .distributions import (MIN_EXCEEDANCES, MIN_PEAKS, MPM_QUANTILE, Q90_QUANTILE, STORM_DURATION, GPDFit,
                            StormMaximum, as_finite_series, fit_gpd, fit_weibull, narrow_to_crossing,
                            storm_maximum)
from .short_term import BootstrapInterval, PeakSample, SeedMaxima, gumbel_seed_maxima, pool_peaks
from .event_tail import PooledTail, exponential_event_tail

__all__ = ["POPULATIONS", "EVENT_WINDOW", "MIN_SEEDS", "EVENT_TAIL_QUANTILE", "POT_QUANTILE", "POT_STABILITY",
           "POT_STABLE_SPREAD", "PopulationSample", "CompetingRiskStorm", "SeedSufficiency", "PotEstimate",
           "label_peaks", "pool_populations", "competing_risk_storm", "seed_maxima_interval", "seeds_needed",
           "pot_extremes"]

#: Population names by label.
POPULATIONS: tuple[str, ...] = ("ordinary", "stop", "slack")
_KIND = {"upper_stop": 1, "lower_stop": 1, "slack": 2, 1: 1, -1: 1, 2: 2}
#: A peak up to this long after an event's end belongs to it [s] (the integrator's ``P_EVENT_AFTER``).
EVENT_WINDOW: float = 2.0
#: Fewest seeds :func:`seeds_needed` accepts [-] (moorfat's default, the "10-20 seeds" practice).
MIN_SEEDS: int = 10
#: Points per round of :meth:`CompetingRiskStorm.quantile`'s bracket narrowing [-].
_GRID: int = 64
#: Quantile of the event peaks above which their GPD tail is fitted [-].
EVENT_TAIL_QUANTILE: float = 0.8
#: Quantile of all peaks taken as the POT threshold [-], and the stability band about it.
POT_QUANTILE: float = 0.9
POT_STABILITY: tuple[float, ...] = (0.8, 0.85, 0.9, 0.95)
#: Spread of the POT MPM over the band, relative to it, above which it is flagged [-].
POT_STABLE_SPREAD: float = 0.1


def _array(values, key: str) -> np.ndarray:
    a = np.array(values, dtype=float).ravel()
    if not np.all(np.isfinite(a)):
        raise InputError("holds NaN or infinite values", key=key)
    return a


def _positive(value, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.number) or not (
            math.isfinite(value) and value > 0):
        raise InputError("must be a finite number > 0", key=key, value=value)
    return float(value)


def _num(v: float) -> float | None:
    return plain_json(float(v), nonfinite="missing")


# ============================================================================ populations
@dataclass(frozen=True, eq=False)
class PopulationSample:
    """Peaks of one or more records of a cell, labelled by population, and one peak per event.

    Fields as :class:`moorfat.extremes.PeakSample` (``excess`` over the mean ``level``,
    shape (n_peaks,) [N]; ``std`` [N]; ``duration`` [s]; ``record_maxima`` [N] and
    ``record_durations`` [s], shape (n_records,)), plus ``population``, each peak's label
    (0 ordinary, 1 stop, 2 slack; shape (n_peaks,)), ``event_excess``, each event's
    ``event_peak_tension`` minus the level (shape (n_events,) [N]), ``event_population``
    (1 stop, 2 slack; shape (n_events,)) and the labelling ``window`` [s].
    """

    excess: np.ndarray
    population: np.ndarray
    level: float
    std: float
    duration: float
    event_excess: np.ndarray = field(default_factory=lambda: np.zeros(0))
    event_population: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int8))
    record_maxima: np.ndarray = field(default_factory=lambda: np.zeros(0))
    record_durations: np.ndarray = field(default_factory=lambda: np.zeros(0))
    window: float = EVENT_WINDOW

    def __post_init__(self) -> None:
        base = self.all_peaks()  # its checks, in one place
        pop, epop = (np.array(a, dtype=np.int8).ravel() for a in (self.population, self.event_population))
        eex = _array(self.event_excess, "event_excess")
        if pop.shape != base.excess.shape or np.any((pop < 0) | (pop > 2)):
            raise InputError("one label 0, 1 or 2 per peak", key="population")
        if epop.shape != eex.shape or np.any((epop < 1) | (epop > 2)):
            raise InputError("one population 1 (stop) or 2 (slack) per event", key="event_population")
        if not (math.isfinite(self.window) and self.window >= 0):
            raise InputError("must be >= 0 [s]", key="window", value=self.window)
        for a in (pop, epop, eex):
            a.setflags(write=False)
        for name in ("excess", "level", "std", "duration", "record_maxima", "record_durations"):
            object.__setattr__(self, name, getattr(base, name))
        for name, value in (("population", pop), ("event_excess", eex), ("event_population", epop),
                            ("window", float(self.window))):
            object.__setattr__(self, name, value)

    peaks = PeakSample.peaks
    n_records = PeakSample.n_records

    @property
    def event_peaks(self) -> np.ndarray:
        """Event peak tensions, shape (n_events,) [N]."""
        return self.level + self.event_excess

    @property
    def counts(self) -> dict[str, int]:
        """Peaks per population, ``{"ordinary": n0, "stop": n1, "slack": n2}``."""
        return {name: int(np.count_nonzero(self.population == k)) for k, name in enumerate(POPULATIONS)}

    @property
    def event_counts(self) -> dict[str, int]:
        """Events per population, ``{"stop": n1, "slack": n2}``."""
        return {POPULATIONS[k]: int(np.count_nonzero(self.event_population == k)) for k in (1, 2)}

    @property
    def event_rate(self) -> float:
        """Events (stop and slack) per second [1/s]."""
        return self.event_excess.size / self.duration

    @property
    def largest_peak(self) -> float:
        """Largest tension of the peaks, event peaks and record maxima [N] (NaN if none)."""
        return float(max([a.max() for a in (self.peaks, self.event_peaks, self.record_maxima) if a.size]
                         or [math.nan]))

    def all_peaks(self) -> PeakSample:
        """Every peak, unlabelled."""
        return PeakSample(self.excess, self.level, self.std, self.duration, self.record_maxima, self.record_durations)

    def ordinary(self) -> PeakSample:
        """The ordinary peaks, over the whole duration."""
        return PeakSample(self.excess[self.population == 0], self.level, self.std, self.duration,
                          self.record_maxima, self.record_durations)

    def to_dict(self) -> dict:
        """Plain JSON-able data (:meth:`moorfat.extremes.PeakSample.to_dict` and the labels)."""
        return {**self.all_peaks().to_dict(), "population": self.population.tolist(),
                "event_excess_N": self.event_excess.tolist(), "event_population": self.event_population.tolist(),
                "window_s": self.window}

    @classmethod
    def from_dict(cls, data: Mapping) -> PopulationSample:
        """Rebuild from :meth:`to_dict`."""
        b = PeakSample.from_dict(data)
        return cls(b.excess, data["population"], b.level, b.std, b.duration, data["event_excess_N"],
                   data["event_population"], b.record_maxima, b.record_durations, data["window_s"])


def label_peaks(peak_times, peak_values, *, level: float, duration: float, event_kind, event_start, event_end,
                event_peak_tension, std: float = math.nan, start: float | None = None,
                record_maximum: float | None = None, window: float = EVENT_WINDOW) -> PopulationSample:
    """Label one record's peaks ordinary, stop contact or slack re-tension (module notes).

    Parameters
    ----------
    peak_times, peak_values : array_like
        The record's peaks after the transient, shape (n_peaks,) [s], [N]; times
        non-decreasing, values above ``level``.
    level, std : float
        Mean and standard deviation of the record's tension [N].
    duration : float
        Record length after the transient [s].
    event_kind : array_like
        ``"upper_stop"``, ``"lower_stop"``, ``"slack"`` (or the integrator's 1, -1, 2), shape (n_events,).
    event_start, event_end, event_peak_tension : array_like
        The event table's columns, shape (n_events,) [s], [s], [N].
    start : float, optional
        Record start [s]: events that start before it (the transient) are left out.
    record_maximum : float, optional
        Largest tension of the record [N]; default the largest peak or event peak.
    window : float
        A peak belongs to an event when ``event_start <= t <= event_end + window`` [s].

    Returns
    -------
    PopulationSample
        One record: the labels (``population``), ``counts``, ``event_counts``, ``event_rate`` [1/s].
    """
    t, x = _array(peak_times, "peak_times"), _array(peak_values, "peak_values")
    if t.shape != x.shape or np.any(np.diff(t) < 0):
        raise InputError(f"{t.size} non-decreasing peak times for {x.size} peak values", key="peak_times")
    raw = np.asarray(event_kind).ravel()
    kinds = [_KIND.get(k.item() if isinstance(k, np.generic) else k) for k in raw]
    if None in kinds:
        raise InputError("allowed: upper_stop, lower_stop, slack (or 1, -1, 2)", key="event_kind",
                         value=str(raw[kinds.index(None)]))
    kind = np.array(kinds, dtype=np.int8)
    t0, t1, peak = (_array(a, k) for a, k in ((event_start, "event_start"), (event_end, "event_end"),
                                              (event_peak_tension, "event_peak_tension")))
    if not (kind.size == t0.size == t1.size == peak.size) or np.any(t1 < t0):
        raise InputError(f"event columns of one length ({kind.size}, {t0.size}, {t1.size}, {peak.size}), each "
                         "event ending at or after its start [s]", key="event_end")
    if not (math.isfinite(window) and window >= 0):
        raise InputError("must be >= 0 [s]", key="window", value=window)
    keep = np.flatnonzero(np.ones(kind.size, bool) if start is None else t0 >= start)
    labels = np.zeros(t.size, np.int8)
    for e in keep[np.argsort(t0[keep], kind="stable")]:  # a later start overwrites an earlier event
        labels[np.searchsorted(t, t0[e], "left"):np.searchsorted(t, t1[e] + window, "right")] = kind[e]
    top = max([float(a.max()) for a in (x, peak[keep]) if a.size] or [math.nan])
    mx = top if record_maximum is None else float(record_maximum)
    return PopulationSample(x - level, labels, level, std, _positive(duration, "duration"), peak[keep] - level,
                            kind[keep], np.array([mx]), np.array([float(duration)]), window)


def pool_populations(samples: Sequence[PopulationSample]) -> PopulationSample:
    """Pool records (seeds) of one cell as :func:`moorfat.extremes.pool_peaks` does, labels and events kept."""
    samples = list(samples)
    if not samples or len({s.window for s in samples}) > 1:
        raise InputError("needs one or more records, labelled with one window", key="samples")
    base = pool_peaks([s.all_peaks() for s in samples])
    return PopulationSample(base.excess, np.concatenate([s.population for s in samples]), base.level, base.std,
                            base.duration, np.concatenate([s.event_excess for s in samples]),
                            np.concatenate([s.event_population for s in samples]), base.record_maxima,
                            base.record_durations, samples[0].window)


# ============================================================================ competing risks
@dataclass(frozen=True, eq=False)
class CompetingRiskStorm:
    """Storm maximum of ordinary peaks and Poisson snatch events (module notes).

    The interface of :class:`~moorfat.extremes.distributions.StormMaximum` (``logcdf``, ``cdf``,
    ``quantile``, ``over``, ``duration``; ``form`` acts on the ordinary part), so that
    :func:`moorfat.extremes.long_term.long_term_return_tension` takes it as a cell.

    Attributes
    ----------
    ordinary : StormMaximum or None
        The ordinary peaks' storm maximum (None: fewer than 10 ordinary peaks, left out).
    event_peaks : numpy.ndarray
        The events' peak tensions, sorted, shape (n_events,) [N] (empty: no events).
    event_tail : GPDFit or None
        Their GPD tail; None: ``G`` empirical, 1 from the largest event on.
    event_rate, duration : float
        Events per second [1/s]; storm duration [s].
    notes : tuple of str
        What the estimate rests on.
    """

    ordinary: StormMaximum | None
    event_peaks: np.ndarray
    event_tail: GPDFit | None
    event_rate: float
    duration: float
    notes: tuple[str, ...] = ()
    _known: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        v = np.sort(_array(self.event_peaks, "event_peaks"))
        v.setflags(write=False)
        object.__setattr__(self, "event_peaks", v)
        if self.ordinary is None and (v.size == 0 or not self.event_rate > 0):
            raise InputError("neither ordinary peaks nor events to build a storm maximum from", key="peaks")

    @property
    def capped(self) -> bool:
        """The event distribution is empirical and the storm expects more events than were seen."""
        return self.event_tail is None and self.event_rate * self.duration > self.event_peaks.size > 0

    def event_sf(self, x) -> np.ndarray:
        """``1 - G(x)``: the fraction of event peaks above ``x``, above the tail's threshold that
        fraction at the threshold times the GPD's ``S(x)`` [-]."""
        v, x = self.event_peaks, np.asarray(x, dtype=float)
        out = 1.0 - np.searchsorted(v, x, side="right") / max(v.size, 1)
        if self.event_tail is not None:
            u = self.event_tail.threshold
            out = np.where(x > u, np.count_nonzero(v > u) / v.size * self.event_tail.sf(x), out)
        return out

    def _event_isf(self, s: float) -> float:
        """Smallest ``x`` with ``1 - G(x) <= s``, ``s`` in (0, 1) [N]."""
        v = self.event_peaks
        if self.event_tail is not None:
            p_u = np.count_nonzero(v > self.event_tail.threshold) / v.size
            if s < p_u:
                return float(self.event_tail.isf(s / p_u))
        return float(v[min(v.size, max(1, math.ceil(v.size * (1.0 - s) - 1e-9))) - 1])

    def logcdf(self, t, *, form: str = "gumbel") -> np.ndarray:
        """``ln P(M <= t)`` [-]."""
        t = np.asarray(t, dtype=float)
        out = np.zeros_like(t) if self.ordinary is None else self.ordinary.logcdf(t, form=form)
        return out - self.event_rate * self.duration * self.event_sf(t) if self.event_peaks.size else out

    def cdf(self, t, *, form: str = "gumbel") -> np.ndarray:
        """``P(M <= t)`` [-]."""
        return np.exp(self.logcdf(t, form=form))

    def _bound(self, q: float, form: str) -> float:
        ordinary = -math.inf if self.ordinary is None else float(self.ordinary.quantile(q, form=form))
        s = -math.log(q) / (self.event_rate * self.duration)
        return max(ordinary, self._event_isf(s) if s < 1.0 else -math.inf)

    def quantile(self, q, *, form: str = "gumbel") -> np.ndarray:
        """Quantile of the storm maximum [N], by bracketing ``logcdf`` (:meth:`quantile_bounds`).

        ``P = A B`` is at most either part, so the quantile lies above the larger of the
        parts' ``q`` quantiles and below the larger of their ``sqrt(q)`` ones. That bracket
        is narrowed by :data:`_GRID` points at a time (every ``q`` at once, one ``logcdf``
        call per round, :func:`~moorfat.extremes.distributions.narrow_to_crossing`: a
        bisection's answer, the smallest point found with ``P >= q``, in a sixth of its
        calls) to ``1e-12`` of the value. NaN when no part reaches ``q`` (no
        ordinary peaks, under one event expected). Each answer is kept: a cell's MPM and q90
        are asked for by several tables.
        """
        q = np.asarray(q, dtype=float)
        if np.any((q <= 0) | (q >= 1)):
            raise InputError("quantiles lie strictly between 0 and 1", key="quantile", value=q.tolist())
        if not self.event_peaks.size:
            return self.ordinary.quantile(q, form=form)
        flat, known = q.ravel(), self._known
        todo = sorted({float(v) for v in flat if (float(v), form) not in known})
        if todo:
            for qi, x in zip(todo, self._solve(np.asarray(todo), form)):
                known[(qi, form)] = float(x)
        return np.asarray([known[(float(v), form)] for v in flat]).reshape(q.shape)

    def quantile_bounds(self, q: float, *, form: str = "gumbel") -> tuple[float, float]:
        """Bounds ``lo <= quantile(q) <= hi`` [N] from the parts' closed forms (``hi`` infinite
        when no part reaches ``sqrt(q)``), ``q`` in (0, 1); without events the ordinary part's closed form twice."""
        if not self.event_peaks.size:
            v = float(self.ordinary.quantile(q, form=form))
            return v, v
        return self._bound(q, form), self._bound(math.sqrt(q), form)

    def _solve(self, q: np.ndarray, form: str) -> np.ndarray:
        lo, hi = np.array([self.quantile_bounds(float(v), form=form) for v in q]).reshape(-1, 2).T
        logq = np.log(q)
        hi = narrow_to_crossing(lambda x, rows: self.logcdf(x, form=form) >= logq[rows, None], lo, hi,
                                rtol=1e-12, n_grid=_GRID)
        return np.where(np.isfinite(hi), hi, np.nan)

    def over(self, duration: float) -> CompetingRiskStorm:
        """The same populations over another duration [s]."""
        duration = _positive(duration, "duration")
        ordinary = None if self.ordinary is None else self.ordinary.over(duration)
        return CompetingRiskStorm(ordinary, self.event_peaks, self.event_tail, self.event_rate, duration, self.notes)

    def to_dict(self) -> dict:
        """Plain data: MPM, q90 [N] and the parts."""
        mpm, q90 = (_num(v) for v in self.quantile([MPM_QUANTILE, Q90_QUANTILE]))
        o = self.ordinary
        return {"mpm_N": mpm, "q90_N": q90, "duration_s": self.duration, "event_rate_per_s": self.event_rate,
                "n_events": int(self.event_peaks.size), "ordinary_weibull": None if o is None else o.weibull.to_dict(),
                "ordinary_storm_peaks": None if o is None else o.n_peaks, "capped": self.capped,
                "event_tail": None if self.event_tail is None else self.event_tail.to_dict(), "notes": list(self.notes)}


def competing_risk_storm(sample: PopulationSample, *, storm_duration: float = STORM_DURATION, n_parameters: int = 3,
                         method: str = "mle", tail_quantile: float | None = None,
                         event_tail_quantile: float = EVENT_TAIL_QUANTILE,
                         pooled_tail: PooledTail | None = None) -> CompetingRiskStorm:
    """Storm maximum of a cell with ordinary peaks and snatch events competing (module notes).

    Parameters
    ----------
    sample : PopulationSample
        The cell's pooled seeds.
    storm_duration : float
        ``T`` [s].
    n_parameters, method
        The ordinary peaks' Weibull, as :func:`moorfat.extremes.distributions.fit_weibull` (2: location at the level).
    tail_quantile : float, optional
        Fit only the ordinary peaks above this quantile of theirs (2-parameter MLE).
    event_tail_quantile : float
        The event peaks' GPD tail lies above this quantile of theirs.
    pooled_tail : PooledTail, optional
        The events' tail from the cell's neighbours (:func:`moorfat.extremes.event_tail.pooled_event_tails`),
        used when the cell's events are too few for a tail of their own.

    Returns
    -------
    CompetingRiskStorm
        InputError when the ordinary peaks' Weibull fit fails.
    """
    storm_duration = _positive(storm_duration, "storm_duration")
    notes, ordinary, tail = [], None, None
    peaks = sample.ordinary().peaks
    if peaks.size >= MIN_PEAKS:
        u = None if tail_quantile is None else float(np.quantile(peaks, tail_quantile))
        kw = {"n_parameters": 2, "method": "mle"} if u is not None else {"n_parameters": n_parameters, "method": method}
        w = fit_weibull(peaks, location=sample.level, threshold=u, **kw)
        ordinary = storm_maximum(w, peak_rate=peaks.size / sample.duration, storm_duration=storm_duration)
    elif peaks.size:
        notes.append(f"{peaks.size} ordinary peaks (fewer than {MIN_PEAKS}) left out, the largest {peaks.max():.4g} N")
    ev = sample.event_peaks
    if ev.size:
        u = float(np.quantile(ev, event_tail_quantile))
        few = f"{ev.size} events, too few for a GPD tail ({MIN_EXCEEDANCES} above their {event_tail_quantile:g} " \
              "quantile)"
        if np.count_nonzero(ev > u) >= MIN_EXCEEDANCES:
            tail = fit_gpd(ev, threshold=u)
        elif (tail := exponential_event_tail(ev) or (pooled_tail and pooled_tail.tail)) is not None:  # shape 0
            notes.append(f"{few}: exponential above {tail.threshold:.4g} N ({tail.n_exceedances} exceedances"
                         + (f"), {pooled_tail.describe()}" if pooled_tail and tail is pooled_tail.tail else ")"))
        else:
            notes.append(f"{few}: empirical, none above the largest, {ev.max():.4g} N")
    return CompetingRiskStorm(ordinary, ev, tail, sample.event_rate, storm_duration, tuple(notes))


# ============================================================================ seed maxima
def seed_maxima_interval(maxima, *, record_duration: float, storm_duration: float = STORM_DURATION,
                         n_resamples: int = 200, confidence: float = 0.90,
                         seed: int = 0) -> tuple[SeedMaxima, BootstrapInterval]:
    """Gumbel of the seed maxima and a percentile bootstrap of its MPM and q90.

    The seeds are drawn with replacement (``numpy.random.default_rng(seed)``), each
    resample refitted by :func:`moorfat.extremes.gumbel_seed_maxima`; q90 is the 90 %
    quantile of its Gumbel moved to the storm duration.

    Parameters
    ----------
    maxima : array_like
        Largest tension of each seed, shape (n_seeds,) [N], n_seeds >= 2.
    record_duration, storm_duration : float
        [s].
    n_resamples : int
        >= 20.
    confidence : float
        Two-sided level in (0, 1).
    seed : int
        Generator seed.

    Returns
    -------
    (SeedMaxima, BootstrapInterval)
    """
    x = as_finite_series(maxima, key="maxima")
    fit = gumbel_seed_maxima(x, record_duration=record_duration, storm_duration=storm_duration)
    if isinstance(n_resamples, bool) or not (isinstance(n_resamples, int | np.integer) and n_resamples >= 20):
        raise InputError("need at least 20 resamples", key="n_resamples", value=n_resamples)
    if not 0.0 < confidence < 1.0:
        raise InputError("must lie in (0, 1)", key="confidence", value=confidence)
    rng = np.random.default_rng(seed)
    mpm, q90, failed = [], [], 0
    for _ in range(int(n_resamples)):
        try:
            s = gumbel_seed_maxima(x[rng.integers(0, x.size, x.size)], record_duration=record_duration,
                                   storm_duration=storm_duration)
        except InputError:  # a resample of one repeated value
            failed += 1
            continue
        mpm.append(s.mpm)
        q90.append(float(s.gumbel.shifted(storm_duration / record_duration).ppf(Q90_QUANTILE)))
    if len(mpm) < 10:
        return fit, BootstrapInterval(float(confidence), int(n_resamples), failed, int(seed), *[math.nan] * 4)
    p = [50.0 * (1.0 - confidence), 50.0 * (1.0 + confidence)]
    (m0, m1), (q0, q1) = np.percentile(mpm, p), np.percentile(q90, p)
    return fit, BootstrapInterval(float(confidence), int(n_resamples), failed, int(seed), float(m0), float(m1),
                                  float(q0), float(q1))


class SeedSufficiency(NamedTuple):
    """Whether the seeds pin the MPM down: ``n_seeds``; ``seeds_needed`` =
    ``max(min_seeds, ceil(n (width / target)^2))``; ``relative_width`` =
    ``(mpm_high - mpm_low) / mpm`` [-]; ``target_width`` [-]; ``sufficient``."""

    n_seeds: int
    seeds_needed: int
    relative_width: float
    target_width: float
    sufficient: bool


def seeds_needed(interval: BootstrapInterval, *, mpm: float, n_seeds: int, max_relative_width: float,
                 min_seeds: int = MIN_SEEDS) -> SeedSufficiency:
    """Is the MPM's bootstrap interval within ``max_relative_width`` of it; if not, how many seeds would be.

    Parameters
    ----------
    interval : BootstrapInterval
        Of the MPM from ``n_seeds`` seeds (:func:`seed_maxima_interval`).
    mpm : float
        The estimate [N].
    n_seeds, min_seeds : int
        Seeds run; fewest accepted.
    max_relative_width : float
        Largest accepted ``(high - low) / mpm`` [-].

    Returns
    -------
    SeedSufficiency
        The width scales as ``1/sqrt(n)``; with no interval, twice the seeds.
    """
    target = _positive(max_relative_width, "max_relative_width")
    width = (interval.mpm_high - interval.mpm_low) / mpm if mpm else math.nan
    if not math.isfinite(width):
        return SeedSufficiency(int(n_seeds), max(int(min_seeds), 2 * int(n_seeds)), width, target, False)
    need = max(int(min_seeds), math.ceil(n_seeds * (width / target) ** 2 - 1e-9))
    return SeedSufficiency(int(n_seeds), int(need), float(width), target, n_seeds >= min_seeds and width <= target)


# ============================================================================ peaks over threshold
@dataclass(frozen=True)
class PotEstimate:
    """Peaks-over-threshold storm maximum: GPD exceedances at a Poisson rate.

    Attributes
    ----------
    gpd : GPDFit
    exceedance_rate, storm_duration, threshold_quantile : float
        Exceedances per second [1/s]; [s]; the quantile of the peaks the threshold is [-].
    mpm, q90 : float
        37 % and 90 % quantiles of ``exp(-lambda_u T S(x))`` [N].
    return_level : float
        Exceeded once per storm on average, ``lambda_u T S(x) = 1`` [N].
    stability : tuple of (float, float)
        (threshold quantile, MPM [N]) over the stability band; failed fits left out.
    spread : float
        ``(max - min) / mpm`` of those MPMs [-]; ``stable`` when at most :data:`POT_STABLE_SPREAD`.
    """

    gpd: GPDFit
    exceedance_rate: float
    storm_duration: float
    threshold_quantile: float
    mpm: float
    q90: float
    return_level: float
    stability: tuple[tuple[float, float], ...]
    spread: float

    @property
    def stable(self) -> bool:
        """The MPM moves by at most :data:`POT_STABLE_SPREAD` of it over the band."""
        return bool(self.spread <= POT_STABLE_SPREAD)

    def to_dict(self) -> dict:
        """Plain data."""
        return {"gpd": self.gpd.to_dict(), "exceedance_rate_per_s": self.exceedance_rate,
                "storm_duration_s": self.storm_duration, "threshold_quantile": self.threshold_quantile,
                "mpm_N": _num(self.mpm), "q90_N": _num(self.q90), "return_level_N": _num(self.return_level),
                "stability": [[q, _num(m)] for q, m in self.stability], "spread": _num(self.spread),
                "stable": self.stable}


def pot_extremes(peaks, *, duration: float, storm_duration: float = STORM_DURATION,
                 threshold_quantile: float = POT_QUANTILE,
                 stability_quantiles: Sequence[float] = POT_STABILITY) -> PotEstimate:
    """Storm maximum from a GPD of the peaks over a threshold (module notes).

    Parameters
    ----------
    peaks : array_like
        All peaks of the cell, one per up-crossing cycle, shape (n_peaks,) [N].
    duration, storm_duration : float
        Length they come from; the storm [s].
    threshold_quantile : float
        The threshold is this quantile of the peaks [-].
    stability_quantiles : sequence of float
        Thresholds the MPM is refitted at [-].

    Returns
    -------
    PotEstimate
        InputError when the fit at ``threshold_quantile`` fails.
    """
    x = as_finite_series(np.ravel(peaks), key="peaks")
    duration, storm_duration = _positive(duration, "duration"), _positive(storm_duration, "storm_duration")

    def at(quantile: float) -> tuple[GPDFit, float, list[float]]:
        g = fit_gpd(x, threshold=float(np.quantile(x, quantile)))
        n = g.n_exceedances * storm_duration / duration  # exceedances expected in the storm
        levels = [float(g.isf(-math.log(q) / n)) if -math.log(q) < n else math.nan for q in (MPM_QUANTILE,
                                                                                              Q90_QUANTILE)]
        return g, n, levels

    gpd, n, (mpm, q90) = at(threshold_quantile)
    band = []
    for qu in stability_quantiles:
        try:
            band.append((float(qu), at(float(qu))[2][0]))
        except InputError:
            continue
    vals = [v for _, v in band if math.isfinite(v)]
    spread = (max(vals) - min(vals)) / abs(mpm) if vals and math.isfinite(mpm) and mpm else math.nan
    return PotEstimate(gpd, n / storm_duration, storm_duration, float(threshold_quantile), mpm, q90,
                       float(gpd.isf(1.0 / n)) if n > 1 else math.nan, tuple(band), spread)
