"""Which storm-maximum estimate a cell's verdict uses, or why the cell is not assessable.

The estimates come from :mod:`moorfat.extremes.snatch` (:func:`cell_estimates` makes
them all); :func:`assess_cell` applies the rule:

* **Seed maxima govern** a cell with :data:`~moorfat.extremes.snatch.MIN_SEEDS` (10) or
  more records of storm length (within 1 %): they observe the storm maximum itself, with
  no model of the peaks (independence, populations, tail form) and no extrapolation in
  time; their only error is sampling, which the bootstrap measures and seeds reduce.
* **The competing risks govern otherwise** (fewer seeds, or records shorter than the
  storm): they use every peak and event of every seed, far more data than one maximum per
  seed, and give each population its own law, so neither has to bend a fit to the other.
* **Peaks over threshold never govern**: a tail-only check whose answer moves with the
  threshold; its result is a note.

The cell is **not assessable**, with the reason and what would settle it (seeds of storm
length, longer records, seeds for enough events), when the governing estimate failed, is
not finite, exceeds :data:`MAX_PEAK_RATIO` (2) times the cell's largest simulated peak, or
rests on an event distribution that cannot reach the storm (``capped``: too few events to
fit a tail of their own, none pooled from the cell's neighbours by
:mod:`moorfat.extremes.event_tail`, and a storm longer than the records), or, when the caller states a width,
when the seed maxima's bootstrap interval is wider. The other estimates' failures and
runaways are kept as notes; no number from them enters the verdict.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..output import plain_json
from .event_tail import MIN_EXPONENTIAL_EXCEEDANCES, PooledTail
from .distributions import MIN_EXCEEDANCES, MPM_QUANTILE, Q90_QUANTILE, STORM_DURATION
from .short_term import BootstrapInterval, SeedMaxima
from .snatch import (EVENT_TAIL_QUANTILE, MIN_SEEDS, POT_QUANTILE, CompetingRiskStorm, PopulationSample,
                              PotEstimate, competing_risk_storm, pot_extremes, seed_maxima_interval, seeds_needed)

logger = logging.getLogger(__name__)

__all__ = ["MAX_PEAK_RATIO", "CellEstimates", "CellVerdict", "cell_estimates", "assess_cell"]

#: Largest governing MPM accepted, in multiples of the cell's largest simulated peak [-].
MAX_PEAK_RATIO: float = 2.0


def _num(v: float) -> float | None:
    return plain_json(float(v), nonfinite="missing")


@dataclass(frozen=True, eq=False)
class CellEstimates:
    """The storm-maximum estimates of one cell and the facts the verdict needs.

    Attributes
    ----------
    largest_peak : float
        Largest simulated tension of the cell [N].
    n_seeds : int
        Records pooled.
    record_duration, storm_duration, event_rate : float
        Length of each record [s] (NaN when they differ by more than 1 %); [s]; [1/s].
    seed_maxima, seed_interval, competing_risk, pot
        The estimates; None when not made or failed.
    errors : dict
        Method name -> why it failed or was not made.
    mean_tension : float
        Mean tension of the pooled records [N] (the ULS check's ``T_mean``).
    """

    largest_peak: float
    n_seeds: int
    record_duration: float
    storm_duration: float
    event_rate: float = 0.0
    seed_maxima: SeedMaxima | None = None
    seed_interval: BootstrapInterval | None = None
    competing_risk: CompetingRiskStorm | None = None
    pot: PotEstimate | None = None
    errors: dict = field(default_factory=dict)
    mean_tension: float = math.nan

    def values(self) -> dict[str, tuple[float, float]]:
        """Method -> (MPM, q90) [N] of the estimates made."""
        out = {}
        if (s := self.seed_maxima) is not None:
            out["seed_maxima"] = (s.mpm, float(s.gumbel.shifted(s.storm_duration / s.record_duration).ppf(0.9)))
        if self.competing_risk is not None:
            m, q = self.competing_risk.quantile([MPM_QUANTILE, Q90_QUANTILE])
            out["competing_risk"] = (float(m), float(q))
        if self.pot is not None:
            out["pot"] = (self.pot.mpm, self.pot.q90)
        return out


def cell_estimates(sample: PopulationSample, *, storm_duration: float = STORM_DURATION, n_parameters: int = 3,
                   method: str = "mle", tail_quantile: float | None = None,
                   event_tail_quantile: float = EVENT_TAIL_QUANTILE, pot_quantile: float = POT_QUANTILE,
                   n_resamples: int = 200, confidence: float = 0.90, seed: int = 0,
                   pooled_tail: PooledTail | None = None) -> CellEstimates:
    """Every estimate of a cell: seed maxima (two or more equal records), competing risks, POT.

    A method that fails is recorded in ``errors`` with its reason, not raised. Parameters
    as :func:`~moorfat.extremes.snatch.competing_risk_storm`,
    :func:`~moorfat.extremes.snatch.pot_extremes` (``pot_quantile``) and
    :func:`~moorfat.extremes.snatch.seed_maxima_interval`; ``pooled_tail`` the events'
    tail from the cell's neighbours (:func:`moorfat.extremes.event_tail.pooled_event_tails`).

    Returns
    -------
    CellEstimates
    """
    errors: dict[str, str] = {}
    d = sample.record_durations
    equal = d.size >= 1 and np.ptp(d) <= 0.01 * d.mean()
    seeds = interval = crs = pot = None
    if d.size >= 2 and equal:
        try:
            seeds, interval = seed_maxima_interval(sample.record_maxima, record_duration=float(d.mean()),
                                                   storm_duration=storm_duration, n_resamples=n_resamples,
                                                   confidence=confidence, seed=seed)
        except InputError as exc:
            errors["seed_maxima"] = str(exc)
    else:
        errors["seed_maxima"] = f"not made: {d.size} record(s)" if d.size < 2 else "not made: records of unequal lengths"
    try:
        crs = competing_risk_storm(sample, storm_duration=storm_duration, n_parameters=n_parameters, method=method,
                                   tail_quantile=tail_quantile, event_tail_quantile=event_tail_quantile,
                                   pooled_tail=pooled_tail)
    except (InputError, ArithmeticError) as exc:
        errors["competing_risk"] = str(exc)
    try:
        pot = pot_extremes(sample.peaks, duration=sample.duration, storm_duration=storm_duration,
                           threshold_quantile=pot_quantile)
    except (InputError, ArithmeticError) as exc:
        errors["pot"] = str(exc)
    for name, text in errors.items():
        logger.debug("cell estimate %s: %s", name, text)
    return CellEstimates(sample.largest_peak, d.size, float(d.mean()) if equal else math.nan, float(storm_duration),
                         sample.event_rate, seeds, interval, crs, pot, errors, float(sample.level))


@dataclass(frozen=True)
class CellVerdict:
    """The estimate a verdict uses for a cell, or why there is none.

    Attributes
    ----------
    assessable : bool
    method : str
        The governing method, ``"seed_maxima"`` or ``"competing_risk"``.
    mpm, q90, largest_peak : float
        [N]; ``mpm`` and ``q90`` NaN when not assessable.
    reason, remedy : str or None
        Why not assessable; what would settle it (seeds, record length).
    notes : tuple of str
        The other estimates' failures and runaways.
    """

    assessable: bool
    method: str
    mpm: float
    q90: float
    largest_peak: float
    reason: str | None = None
    remedy: str | None = None
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        """Plain data (NaN as None)."""
        return {"assessable": self.assessable, "method": self.method, "mpm_N": _num(self.mpm),
                "q90_N": _num(self.q90), "largest_peak_N": self.largest_peak, "reason": self.reason,
                "remedy": self.remedy, "notes": list(self.notes)}


def assess_cell(estimates: CellEstimates, *, min_seeds: int = MIN_SEEDS, max_ratio: float = MAX_PEAK_RATIO,
                max_relative_width: float | None = None) -> CellVerdict:
    """The verdict's estimate of a cell by the rule of the module notes, or "not assessable".

    Parameters
    ----------
    estimates : CellEstimates
        From :func:`cell_estimates`; it carries the cell's largest simulated peak.
    min_seeds : int
        Records of storm length (within 1 %) for the seed maxima to govern.
    max_ratio : float
        Largest accepted ``MPM / largest simulated peak`` [-].
    max_relative_width : float, optional
        Seed maxima governing: the largest accepted relative width of the MPM's bootstrap
        interval (:func:`~moorfat.extremes.snatch.seeds_needed`); None: not checked.

    Returns
    -------
    CellVerdict
    """
    est = estimates
    largest, storm, n, d = est.largest_peak, est.storm_duration, est.n_seeds, est.record_duration
    if not (math.isfinite(largest) and largest > 0):
        raise InputError("must be finite and > 0 [N]", key="largest_peak", value=largest)
    governing = "seed_maxima" if n >= min_seeds and math.isfinite(d) and d >= 0.99 * storm else "competing_risk"
    has = f"{n} of {d:g} s" if math.isfinite(d) else f"{n} of unequal lengths"
    seeds_text = f"run {min_seeds} or more seeds of {storm:g} s, so that the seed maxima govern (the cell has {has})"
    values = est.values()
    notes = [f"{name} MPM {m:.4g} N is {m / largest:.3g} x the largest simulated peak" if math.isfinite(m)
             else f"{name} MPM is not finite" for name, (m, _) in values.items()
             if name != governing and not m <= max_ratio * largest]
    notes += [f"{name}: {text}" for name, text in est.errors.items() if name != governing]

    def refuse(reason: str, remedy: str) -> CellVerdict:
        return CellVerdict(False, governing, math.nan, math.nan, largest, reason, remedy, tuple(notes))

    if governing not in values:
        return refuse(f"the {governing} estimate failed: {est.errors.get(governing, 'not made')}", seeds_text)
    mpm, q90 = values[governing]
    if not math.isfinite(mpm):
        return refuse(f"the {governing} MPM is not finite", seeds_text)
    if mpm > max_ratio * largest:
        return refuse(f"the {governing} MPM {mpm:.4g} N is {mpm / largest:.3g} x the largest simulated peak "
                      f"{largest:.4g} N (more than {max_ratio:g} x)", seeds_text)
    crs = est.competing_risk
    if governing == "competing_risk" and crs.capped:
        rec = d if math.isfinite(d) else est.storm_duration
        tail_seeds = math.ceil(MIN_EXCEEDANCES / (1.0 - EVENT_TAIL_QUANTILE) / (est.event_rate * rec))
        return refuse(f"{crs.event_peaks.size} events, too few to fit their tail (fewer than "
                      f"{MIN_EXPONENTIAL_EXCEEDANCES} above their median, none pooled from the cells of its "
                      f"configuration and tide), and the {storm:g} s storm expects {est.event_rate * storm:.3g}: "
                      "the empirical event distribution does not extrapolate",
                      f"simulate at least {storm:g} s in the cell ({math.ceil(storm / rec - 1e-9)} seeds of "
                      f"{rec:g} s), or {tail_seeds} seeds for enough events to fit a tail; or {seeds_text}")
    if governing == "seed_maxima" and max_relative_width is not None:
        ok = seeds_needed(est.seed_interval, mpm=mpm, n_seeds=n, max_relative_width=max_relative_width,
                          min_seeds=min_seeds)
        if not ok.sufficient:
            return refuse(f"the MPM's {100 * est.seed_interval.confidence:g} % bootstrap interval is "
                          f"{100 * ok.relative_width:.3g} % of it wide (target {100 * ok.target_width:.3g} %)",
                          f"run {ok.seeds_needed} seeds of {storm:g} s (the width falls as 1/sqrt(seeds))")
    if governing == "competing_risk":  # what the estimate rests on (an exponential or pooled event tail)
        notes = [*crs.notes, *notes]
    return CellVerdict(True, governing, float(mpm), float(q90), largest, None, None, tuple(notes))
