"""Is a cell's storm-maximum estimate stable: a split-sample check of the competing risks.

A competing-risk MPM (:func:`~moorfat.extremes.snatch.competing_risk_storm`) extrapolates
the ordinary peaks' Weibull from the record to the storm (36 x for a 300 s record and a
3-hour storm). When the ordinary peaks still hold a second population (snatch-like peaks
the event table did not label), the Weibull bends to them, its shape falls to 0.4-0.5 and
its storm quantile rests on the few largest peaks: records moved by 1e-4 moved such MPMs
by up to 89 % (issue 22). No number that moves like that can be signed.

The check (:func:`stability_check`)
    The cell's data are cut into two halves (:func:`split_halves`): two or more seeds,
    the first and the second half of the seeds; one seed, the first and second half of
    its peaks (in time order) with the events in the same proportion as the labelled
    peaks, each half half the duration. Each half is refitted as the whole was (same
    options, same pooled event tail) and its storm MPM's excess over the cell's mean
    tension compared with the whole cell's: both must lie within a factor
    :data:`STABILITY_FACTOR` of it. A half with fewer than :data:`MIN_HALF_PEAKS` ordinary
    peaks is not fitted and does not fail the cell by itself (too few to say anything:
    see the constant); a cell neither of whose halves can be fitted is "not checked",
    not failed by the halves. Such a cell (under ``2 MIN_HALF_PEAKS`` ordinary peaks) is
    refitted once without its largest ordinary peak instead, the peak a runaway tail rests
    on, and the MPM excess must stay within the same factor. With fewer than
    :data:`MIN_DROP_PEAKS` ordinary peaks no check can show their fit stable: a cell whose
    MPM they set (at least :data:`ORDINARY_SHARE` of ``-ln P(M <= MPM)`` from the
    ordinary part) is refused; one whose events set it is refitted without the largest
    ordinary peak as above when a fit remains, the events damping what that moves. Seed maxima are not split: their own bootstrap interval
    (``[extremes] mpm_interval``) says how well their seeds pin the MPM.
Why excess over the mean
    The Weibull is fitted to the peaks' excess over the mean tension; the mean (the
    pretension) is known, not extrapolated, and would hide any swing of the tail in a
    ratio of tensions.
Where it is applied
    Refitting two halves costs two competing-risk fits, about as much again as the cell's
    own: the study applies it only to the cells that govern a verdict number
    (:func:`moorfat.studies.governing.check_governing_stability`), again after each
    refusal until those that govern are stable.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from .distributions import MIN_PEAKS, MPM_QUANTILE, STORM_DURATION
from .snatch import MIN_SEEDS, PopulationSample, competing_risk_storm, pool_populations

__all__ = ["STABILITY_FACTOR", "MIN_HALF_PEAKS", "MIN_DROP_PEAKS", "ORDINARY_SHARE", "STABILITY_REASON_WORDS", "is_stability_reason",
           "StabilityCheck", "split_halves", "stability_check", "refuse_unstable"]

#: Largest accepted ratio (either way) of a half's storm-MPM excess over the mean tension to
#: the whole cell's [-]. Measured (200 synthetic cells per size, ordinary peaks the Rayleigh
#: peaks of a Gaussian response, a 3-hour storm from records of 8 s per peak, the
#: 3-parameter MLE the study uses): the larger of the two halves' ratios is below 1.27 /
#: 1.39 / 1.49 in 95 / 98 / 99 % of cells of 100 peaks (halves of 50), below 1.10 / 1.13 /
#: 1.15 of 400. 1.5 passes a stable cell of 100 or more peaks in 99 % of cases, so a failure
#: is evidence, while a mixture of 200 peaks, a fifth of them from a heavy second law
#: (fitted shape about 0.5), fails in about three quarters of cells (tests/test_stability.py
#: draws both).
STABILITY_FACTOR: float = 1.5
#: Fewest ordinary peaks a half needs to be refitted [-]: with halves of 20 peaks a stable
#: Rayleigh cell's halves scatter by 4.3 x at the 95 % quantile (same measurement), so a
#: half that small would fail stable cells, not unstable ones; from 50 on,
#: :data:`STABILITY_FACTOR` holds.
MIN_HALF_PEAKS: int = 50
#: Fewest ordinary peaks for the check of a cell too small to split, which refits it without
#: its largest ordinary peak [-]. Measured as :data:`STABILITY_FACTOR` (200 stable Rayleigh
#: cells each): the MPM excess with over without that peak is below 1.58 / 1.70 at the 95 /
#: 98 % quantile for 20 peaks (1.5 passes 92.5 %), 1.23 / 1.28 for 40 (all pass) and 1.10 /
#: 1.11 for 99; 30 lies between the measured 20 and 40 (not measured itself). A mixture
#: with a fitted shape of 0.6-0.8 moves by more than 1.5 in 63-78 % of cells of 20-40 peaks. Fewer than this:
#: no check can show the MPM stable, and a cell that governs a verdict number is refused.
MIN_DROP_PEAKS: int = 30
#: Share of ``-ln P(M <= MPM)`` from the ordinary peaks above which they set a cell's MPM [-]:
#: at half or more the MPM moves with their fit as much as with the events'.
ORDINARY_SHARE: float = 0.5

#: Words every reason of this check holds, and no other not-assessable reason does.
STABILITY_REASON_WORDS: tuple[str, ...] = ("is not stable:", "too few to show the competing_risk MPM")


def is_stability_reason(reason) -> bool:
    """Whether a not-assessable reason (``extremes.csv``) is this check's."""
    text = str(reason or "")
    return any(w in text for w in STABILITY_REASON_WORDS)


@dataclass(frozen=True)
class StabilityCheck:
    """The split-sample check of one cell's governing MPM.

    Attributes
    ----------
    checked : bool
        At least one half was refitted.
    stable : bool
        Every refitted half within the factor (True when not checked).
    ratios : tuple of float
        Each half's MPM excess over the whole cell's (NaN: too few peaks, or its fit failed) [-].
    factor : float
        The accepted factor [-].
    mpm : float
        The whole cell's MPM [N].
    half_mpm : tuple of float
        The halves' MPMs [N].
    notes : tuple of str
        Halves not fitted and why.
    method : str
        ``"split"`` (two halves), ``"drop_largest"`` (refitted without the largest ordinary
        peak, ``half_mpm`` and ``ratios`` of that one fit) or ``"too_few"`` (unstable: no check can run).
    n_ordinary : int
        Ordinary peaks of the cell.
    """

    checked: bool
    stable: bool
    ratios: tuple[float, ...]
    factor: float
    mpm: float
    half_mpm: tuple[float, ...]
    notes: tuple[str, ...] = ()
    method: str = "split"
    n_ordinary: int = 0

    def reason(self) -> str:
        """The not-assessable reason of an unstable check."""
        if self.method == "too_few":
            return (f"{self.n_ordinary} ordinary peaks, too few to show the competing_risk MPM {self.mpm:.4g} N "
                    f"stable (its check needs {MIN_DROP_PEAKS}, each half of a split {MIN_HALF_PEAKS})")
        if self.method == "drop_largest":
            return (f"the competing_risk MPM {self.mpm:.4g} N is not stable: without the largest of its "
                    f"{self.n_ordinary} ordinary peaks it is {self.half_mpm[0]:.4g} N, excess over the mean "
                    f"tension {self.ratios[0]:.3g} x the whole cell's (accepted within {self.factor:g} x)")
        halves = ", ".join(f"{m:.4g} N" for m in self.half_mpm)
        return (f"the competing_risk MPM {self.mpm:.4g} N is not stable: refitted on each half of the cell's "
                f"records it is {halves}, excess over the mean tension {' and '.join(f'{r:.3g}' for r in self.ratios)} "
                f"x the whole cell's (accepted within {self.factor:g} x)")


def _as_population(row) -> PopulationSample:
    if isinstance(row, PopulationSample):
        return row
    if isinstance(row, Mapping) and "population" in row:
        return PopulationSample.from_dict(row)
    raise InputError("records without peak populations cannot be split", key="samples")


def split_halves(samples: Sequence) -> tuple[PopulationSample, PopulationSample]:
    """The cell's data in two halves (module notes).

    Parameters
    ----------
    samples : sequence of PopulationSample or mapping
        The cell's records' labelled peaks, one per seed.

    Returns
    -------
    (PopulationSample, PopulationSample)
    """
    recs = [_as_population(s) for s in samples]
    if not recs:
        raise InputError("needs one or more records", key="samples")
    if len(recs) >= 2:
        h = len(recs) // 2
        return pool_populations(recs[:h]), pool_populations(recs[h:])
    s = recs[0]
    n, ne = s.excess.size, s.event_excess.size
    h = n // 2
    labelled = s.population != 0
    n_lab = int(np.count_nonzero(labelled))
    k = round(ne * np.count_nonzero(labelled[:h]) / n_lab) if n_lab else ne // 2
    out = []
    for pk, ev in ((slice(0, h), slice(0, k)), (slice(h, n), slice(k, ne))):
        x, e = s.excess[pk], s.event_excess[ev]
        top = s.level + max([a.max() for a in (x, e) if a.size] or [0.0])
        out.append(PopulationSample(x, s.population[pk], s.level, s.std, 0.5 * s.duration, e,
                                    s.event_population[ev], np.array([top]), np.array([0.5 * s.duration]),
                                    s.window))
    return out[0], out[1]


def stability_check(samples: Sequence, *, mpm: float, level: float, storm_duration: float = STORM_DURATION,
                    n_parameters: int = 3, method: str = "mle", pooled_tail=None,
                    factor: float = STABILITY_FACTOR, min_half_peaks: int = MIN_HALF_PEAKS,
                    ordinary_share: float = 1.0) -> StabilityCheck:
    """Refit the competing risks on each half of a cell and compare the MPMs (module notes).

    Parameters
    ----------
    samples : sequence of PopulationSample or mapping
        The cell's records, one per seed.
    mpm : float
        The whole cell's competing-risk MPM [N].
    level : float
        The cell's mean tension [N].
    storm_duration, n_parameters, method, pooled_tail
        As the whole cell was fitted (:func:`~moorfat.extremes.snatch.competing_risk_storm`).
    factor : float
        Accepted ratio either way [-].
    min_half_peaks : int
        Fewest ordinary peaks a half needs to be refitted.
    ordinary_share : float
        The ordinary part's share of ``-ln P(M <= mpm)`` in the whole cell's fit [-].

    Returns
    -------
    StabilityCheck
    """
    whole = float(mpm) - float(level)
    ratios, halves, notes = [], [], []
    kw = {"storm_duration": storm_duration, "n_parameters": n_parameters, "method": method,
          "pooled_tail": pooled_tail}
    pooled = pool_populations([_as_population(s) for s in samples])
    n_all = int(np.count_nonzero(pooled.population == 0))
    if n_all < 2 * min_half_peaks:  # too few to split: without its largest peak
        if n_all < MIN_DROP_PEAKS and (ordinary_share >= ORDINARY_SHARE or n_all <= MIN_PEAKS):
            if ordinary_share < ORDINARY_SHARE:  # the events set the MPM and no refit remains: not checked
                return StabilityCheck(False, True, (), float(factor), float(mpm), (), (), "drop_largest", n_all)
            return StabilityCheck(True, False, (), float(factor), float(mpm), (), (), "too_few", n_all)
        drop = int(np.flatnonzero(pooled.population == 0)[np.argmax(pooled.excess[pooled.population == 0])])
        keep = np.arange(pooled.excess.size) != drop
        less = PopulationSample(pooled.excess[keep], pooled.population[keep], pooled.level, pooled.std,
                                pooled.duration, pooled.event_excess, pooled.event_population,
                                pooled.record_maxima, pooled.record_durations, pooled.window)
        m = _mpm(less, kw)
        r = whole / (m - float(level)) if math.isfinite(m) and m > level else math.inf
        ok = math.isfinite(r) and 1.0 / factor <= r <= factor
        return StabilityCheck(True, bool(ok), (float(r),), float(factor), float(mpm), (float(m),), (),
                              "drop_largest", n_all)
    for i, half in enumerate(split_halves(samples), 1):
        n_ord = int(np.count_nonzero(half.population == 0))
        if n_ord < min_half_peaks:
            notes.append(f"half {i}: {n_ord} ordinary peaks, fewer than {min_half_peaks}: not refitted")
            ratios.append(math.nan)
            halves.append(math.nan)
            continue
        m = _mpm(half, kw)
        if not math.isfinite(m):
            notes.append(f"half {i}: no finite MPM (fit failed)")
            ratios.append(math.nan)
            halves.append(math.nan)
            continue
        halves.append(m)
        ratios.append((m - float(level)) / whole if whole > 0 else math.nan)
    fitted = [r for r, m in zip(ratios, halves) if math.isfinite(m)]
    stable = all(math.isfinite(r) and 1.0 / factor <= r <= factor for r in fitted)
    return StabilityCheck(bool(fitted), bool(stable), tuple(ratios), float(factor), float(mpm), tuple(halves),
                          tuple(notes), "split", n_all)


def _mpm(sample: PopulationSample, kw: dict) -> float:
    """The competing-risk MPM of a sample [N]; NaN when the fit fails."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            return float(competing_risk_storm(sample, **kw).quantile(MPM_QUANTILE))
    except (InputError, ArithmeticError, ValueError):
        return math.nan


def refuse_unstable(assessment, check: StabilityCheck, *, storm_duration: float, min_seeds: int = MIN_SEEDS):
    """The cell's :class:`~moorfat.extremes.cells.CellAssessment` made not assessable by an unstable check.

    Returns
    -------
    CellAssessment
        No storm, NaN values, the check's reason and the remedy (seeds of storm length).
    """
    v = assessment.verdict
    est = assessment.estimates
    has = f"{est.n_seeds} of {est.record_duration:g} s" if est is not None and math.isfinite(
        est.record_duration) else "records of unequal lengths"
    remedy = (f"run {min_seeds} or more seeds of {storm_duration:g} s ([extremes] governing_seeds), so that the "
              f"seed maxima govern (the cell has {has})")
    verdict = replace(v, assessable=False, mpm=math.nan, q90=math.nan, reason=check.reason(), remedy=remedy)
    return replace(assessment, verdict=verdict, storm=None)
