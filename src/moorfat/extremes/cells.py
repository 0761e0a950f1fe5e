"""A study cell's verdict on its storm maximum: from the records' labelled peaks to table columns.

The study's workers keep each record's peaks labelled by population
(:func:`moorfat.sim.reducers.label_record_peaks`, a
:class:`~moorfat.extremes.snatch.PopulationSample` as plain data in the row's ``peaks``).
Per cell (configuration x sea state x tide case) :func:`assess_samples` pools the seeds
(:func:`~moorfat.extremes.snatch.pool_populations`), makes every estimate
(:func:`~moorfat.extremes.verdict.cell_estimates`: competing-risk storm maximum, Gumbel of
the per-seed maxima, POT/GPD) and applies the documented rule
(:func:`~moorfat.extremes.verdict.assess_cell`): seed maxima govern a cell of ten or more
seeds of storm length, the competing risks otherwise, POT never; a governing estimate that
failed, is not finite, exceeds twice the cell's largest simulated peak, rests on too few
events, or (with a stated width) whose seeds' bootstrap interval is too wide makes the
cell **not assessable**, with the reason and what would settle it.

:class:`CellAssessment` carries the verdict, the storm-maximum distribution the long-term
return tension uses (:class:`~moorfat.extremes.snatch.CompetingRiskStorm`, or
:class:`GumbelStorm` of the seed maxima) and the table columns (:data:`VERDICT_COLUMNS`).
A not-assessable cell has no storm and NaN values: it never enters a verdict's number.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from .distributions import STORM_DURATION, Gumbel
from .snatch import MIN_SEEDS, CompetingRiskStorm, PopulationSample, pool_populations
from .verdict import CellEstimates, CellVerdict, assess_cell, cell_estimates

__all__ = ["VERDICT_COLUMNS", "UNLABELLED_REASON", "GumbelStorm", "CellAssessment", "population_of_rows",
           "assess_samples", "pooled_cell_tails", "reason_counts"]

#: Columns :meth:`CellAssessment.columns` adds to a cell's row (``extremes.csv``), in this order.
VERDICT_COLUMNS: tuple[str, ...] = (
    "assessable", "verdict_method", "verdict_mpm_N", "verdict_q90_N", "verdict_seeds", "verdict_record_s",
    "competing_risk_mpm_N", "seed_maxima_mpm_N", "seed_mpm_ci_low_N", "seed_mpm_ci_high_N", "pot_mpm_N",
    "pot_stable", "n_ordinary_peaks", "n_stop_peaks", "n_slack_peaks", "n_stop_events", "n_slack_events",
    "not_assessable_reason", "remedy", "verdict_notes")

#: Reason given for a cell whose stored records carry no population labels.
UNLABELLED_REASON = "its records carry no peak populations (results stored by an older moorfat)"


@dataclass(frozen=True)
class GumbelStorm:
    """Storm maximum as the Gumbel of the seed maxima moved to the storm duration.

    The interface of :class:`~moorfat.extremes.distributions.StormMaximum` that
    :func:`moorfat.extremes.long_term.long_term_return_tension` uses (``logcdf``,
    ``quantile``, ``duration``; ``form`` accepted and ignored: the Gumbel is the form).

    Attributes
    ----------
    gumbel : Gumbel
        Of the storm maximum [N].
    duration : float
        Storm duration [s].
    """

    gumbel: Gumbel
    duration: float

    def logcdf(self, t, *, form: str = "gumbel") -> np.ndarray:
        """``ln P(M <= t)`` [-]."""
        return self.gumbel.logcdf(t)

    def cdf(self, t, *, form: str = "gumbel") -> np.ndarray:
        """``P(M <= t)`` [-]."""
        return self.gumbel.cdf(t)

    def quantile(self, q, *, form: str = "gumbel") -> np.ndarray:
        """Quantile of the storm maximum [N]."""
        return self.gumbel.ppf(q)

    def quantile_bounds(self, q: float, *, form: str = "gumbel") -> tuple[float, float]:
        """``(quantile(q), quantile(q))`` [N] (closed form; the interface of
        :meth:`moorfat.extremes.snatch.CompetingRiskStorm.quantile_bounds`)."""
        v = float(self.quantile(q))
        return v, v

    def over(self, duration: float) -> GumbelStorm:
        """The same seeds' Gumbel over another duration [s] (location moves by ``scale ln(D'/D)``)."""
        return GumbelStorm(self.gumbel.shifted(float(duration) / self.duration), float(duration))


@dataclass(frozen=True)
class CellAssessment:
    """One cell's verdict, the estimates behind it and the storm distribution it hands on.

    Attributes
    ----------
    verdict : CellVerdict
    estimates : CellEstimates or None
        None when the records could not be pooled (no labels).
    storm : CompetingRiskStorm, GumbelStorm or None
        The governing storm maximum; None when not assessable.
    counts, event_counts : dict
        Peaks per population; events per population (pooled seeds).
    """

    verdict: CellVerdict
    estimates: CellEstimates | None = None
    storm: CompetingRiskStorm | GumbelStorm | None = None
    counts: Mapping[str, int] | None = None
    event_counts: Mapping[str, int] | None = None

    @property
    def assessable(self) -> bool:
        """The verdict has a number for this cell."""
        return self.verdict.assessable

    def columns(self) -> dict[str, Any]:
        """The :data:`VERDICT_COLUMNS` of the cell's row (N, s; NaN where none)."""
        v, e, nan = self.verdict, self.estimates, math.nan
        values = {} if e is None else e.values()
        si = None if e is None else e.seed_interval
        counts, events = self.counts or {}, self.event_counts or {}
        pot = None if e is None else e.pot
        return {
            "assessable": bool(v.assessable), "verdict_method": v.method, "verdict_mpm_N": v.mpm,
            "verdict_q90_N": v.q90, "verdict_seeds": 0 if e is None else e.n_seeds,
            "verdict_record_s": nan if e is None else e.record_duration,
            "competing_risk_mpm_N": values.get("competing_risk", (nan, nan))[0],
            "seed_maxima_mpm_N": values.get("seed_maxima", (nan, nan))[0],
            "seed_mpm_ci_low_N": nan if si is None else si.mpm_low,
            "seed_mpm_ci_high_N": nan if si is None else si.mpm_high,
            "pot_mpm_N": values.get("pot", (nan, nan))[0], "pot_stable": None if pot is None else pot.stable,
            "n_ordinary_peaks": counts.get("ordinary", 0), "n_stop_peaks": counts.get("stop", 0),
            "n_slack_peaks": counts.get("slack", 0), "n_stop_events": events.get("stop", 0),
            "n_slack_events": events.get("slack", 0), "not_assessable_reason": v.reason or "",
            "remedy": v.remedy or "", "verdict_notes": "; ".join(v.notes),
        }


def population_of_rows(samples: Sequence[Mapping]) -> PopulationSample | None:
    """The seeds of a cell pooled with their labels; None when a record has none.

    Parameters
    ----------
    samples : sequence of PopulationSample or mapping
        The records' ``peaks`` (or their :meth:`moorfat.extremes.snatch.PopulationSample.to_dict`).
    """
    out = []
    for s in samples:
        if isinstance(s, PopulationSample):
            out.append(s)
        elif isinstance(s, Mapping) and "population" in s:
            out.append(PopulationSample.from_dict(s))
        else:  # a PeakSample, or its plain data, without labels
            return None
    return pool_populations(out) if out else None


def _storm(est: CellEstimates, verdict: CellVerdict) -> CompetingRiskStorm | GumbelStorm | None:
    if not verdict.assessable:
        return None
    if verdict.method == "seed_maxima":
        s = est.seed_maxima
        return GumbelStorm(s.gumbel.shifted(s.storm_duration / s.record_duration), s.storm_duration)
    return est.competing_risk


def assess_samples(samples: Sequence[Mapping], *, storm_duration: float = STORM_DURATION, n_parameters: int = 3,
                   method: str = "mle", tail_quantile: float | None = None, min_seeds: int = MIN_SEEDS,
                   max_relative_width: float | None = None, n_resamples: int = 200,
                   pooled_tail=None) -> CellAssessment:
    """The verdict of one cell from its records' labelled peaks (module notes).

    Parameters
    ----------
    samples : sequence of mapping
        The records' ``peaks``, one per seed.
    storm_duration : float
        [s].
    n_parameters, method, tail_quantile
        The ordinary peaks' Weibull (the study's ``[extremes]`` choices, as
        :func:`~moorfat.extremes.snatch.competing_risk_storm`).
    min_seeds : int
        Seeds of storm length for the seed maxima to govern.
    max_relative_width : float, optional
        Seed maxima governing: the widest accepted bootstrap interval of the MPM, relative to it [-].
    n_resamples : int
        Bootstrap resamples of the seed maxima.
    pooled_tail : moorfat.extremes.event_tail.PooledTail, optional
        The events' tail pooled from the cell's neighbours (:func:`pooled_cell_tails`).

    Returns
    -------
    CellAssessment
    """
    pooled = population_of_rows(samples)
    if pooled is None:
        top = max((max([*(s.get("record_maxima_N", []) if isinstance(s, Mapping) else s.record_maxima)] or [math.nan])
                   for s in samples), default=math.nan)
        return CellAssessment(CellVerdict(False, "none", math.nan, math.nan, float(top), UNLABELLED_REASON,
                                          "run the study into a fresh output directory so that the workers "
                                          "label every peak"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # overflow of a runaway fit: judged by the rule
        est = cell_estimates(pooled, storm_duration=float(storm_duration), n_parameters=int(n_parameters),
                             method=method, tail_quantile=tail_quantile, n_resamples=int(n_resamples),
                             pooled_tail=pooled_tail)
    try:
        verdict = assess_cell(est, min_seeds=min_seeds, max_relative_width=max_relative_width)
    except InputError as exc:  # no positive largest peak: nothing to judge against
        verdict = CellVerdict(False, "none", math.nan, math.nan, est.largest_peak, str(exc),
                              "check the records' tension (no positive peak)")
    return CellAssessment(verdict, est, _storm(est, verdict), pooled.counts, pooled.event_counts)


def pooled_cell_tails(cells: Mapping[tuple, Sequence[Mapping]]) -> dict:
    """Event tails pooled over the cells of one configuration and tide case.

    :func:`~moorfat.extremes.event_tail.pooled_event_tails` over the cells' pooled seeds.

    Parameters
    ----------
    cells : mapping
        Cell key ``(configuration, sea state or design point, tide)`` -> its records' ``peaks``.

    Returns
    -------
    dict
        Cell key -> :class:`~moorfat.extremes.event_tail.PooledTail` for the cells it gives one.
    """
    from .event_tail import pooled_event_tails

    pooled = {}
    for key, rows in cells.items():
        s = population_of_rows(rows) if rows else None
        if s is not None:
            pooled[key] = s
    return pooled_event_tails(pooled, group=lambda key: (key[0], key[-1]))


def reason_counts(reasons: Sequence[str]) -> list[tuple[str, int]]:
    """Not-assessable reasons grouped by their wording with the numbers left out, most frequent first.

    Parameters
    ----------
    reasons : sequence of str
        One per not-assessable cell.

    Returns
    -------
    list of (str, int)
        (reason with each number as ``#``, cells).
    """
    out: dict[str, int] = {}
    for r in reasons:
        if r:
            key = re.sub(r"(?<![A-Za-z_])[-+]?\d[\d.]*(?:e[-+]?\d+)?", "#", str(r))
            out[key] = out.get(key, 0) + 1
    return sorted(out.items(), key=lambda kv: (-kv[1], kv[0]))

