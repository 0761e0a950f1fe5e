"""Short-term extreme tension of a sea state: peaks, Weibull fit, storm maximum, MPM.

Plain functions on plain data (numpy arrays and small frozen dataclasses), usable alone
or from the study runner: the workers reduce each record to a :class:`PeakSample`
(:func:`record_peaks`), the post-processing pools the seeds of one sea state and tide case
(:func:`pool_peaks`) and fits them (:func:`short_term_extremes`). The peaks, their
samples and the threshold counts are :mod:`moorfat.extremes.peaks`, the distributions
:mod:`moorfat.extremes.distributions`; both are re-exported here.

Conventions
-----------
Weibull fit
    ``F(x) = 1 - exp(-((x - a) / b)^k)`` of the peaks, shape ``k`` [-], scale ``b`` [N],
    location ``a`` [N]. **3-parameter** (``a`` fitted; default) or **2-parameter**
    (``a`` fixed at the mean level, i.e. a Weibull of the excesses; a Rayleigh when
    ``k = 2``). Fitted by maximum likelihood (``"mle"``, default,
    :func:`scipy.stats.weibull_min.fit`, or a truncated likelihood above a threshold for
    an upper-tail fit) or by probability-weighted moments (``"pwm"``, the estimator of
    ``qats.ts.TimeSeries.stats`` [1]_, closed form and fast). The result records which.
    Measured on linear Gaussian records (6 x 3 h, ten seeds, MPM over the Rayleigh
    reference): band-limited JONSWAP (0.3-3 omega_p) 3-parameter MLE 1.003 +- 0.009,
    3-parameter PWM 0.967 +- 0.010, 2-parameter 1.04-1.08 (the small maxima of a
    broad-band process make the excesses non-Rayleigh: conservative); narrow band (15 %
    relative width) all four within 1-2 %. Hence the default 3-parameter MLE.
Storm maximum
    With ``n`` peaks expected in a storm of duration ``D`` (default 3 h; ``n`` = peak rate
    of the sample x ``D``, not rounded), the largest peak has the exact distribution
    ``F_max(t) = F(t)^n`` (independent peaks) and its asymptotic **Gumbel** form
    ``G(t) = exp(-exp(-(t - mu) / beta))`` with ``mu = a + b (ln n)^(1/k)``,
    ``beta = (b / k) (ln n)^(1/k - 1)`` (Bury 1975, ``qats.stats.weibull.weibull2gumbel``
    [1]_).
MPM
    The **most probable maximum is the 37 % quantile** of that Gumbel distribution, and
    ``q90`` its 90 % quantile: the convention of ``qats.ts.TimeSeries.stats``
    (``quantiles=(0.37, 0.57, 0.9)``) and of the qats GUI ("Most probable largest
    maximum (MPM). 37 percentile in the extreme maxima/minima distribution") [1]_. The
    37 % quantile is within 0.6 % of a Gumbel scale of its mode (``exp(-1) = 0.3679``).
Seed maxima
    With several seeds, the largest value of each record is also fitted by a Gumbel
    (method of moments) and its MPM is ``mean - 0.45 std`` of the record maxima (the
    Gumbel mode, ``0.45 ~ gamma_E sqrt(6) / pi``), as ``MyMooring.jl`` computes the
    characteristic tension [2]_; for records shorter than the storm the mode is moved to
    the storm duration by ``beta ln(D / d)`` (the maximum of ``D / d`` independent
    record maxima). Both estimates are reported.
Rayleigh reference
    For a linear Gaussian (narrow-band) tension the peaks are Rayleigh and the MPM is
    ``mean + sigma sqrt(2 ln N)``, ``N`` the number of mean up-crossings in the storm; it
    is reported beside the fit as a check of the linear part.

What the fit assumes, and where it breaks
-----------------------------------------
The Weibull-Gumbel route assumes the peaks are **independent and identically
distributed, from one population**: one stationary sea state, one tide case, seeds
pooled, no transient (the wave ramp cut off before :func:`record_peaks`).

*Snatch loads make a mixture.* A tension signal with end-stop contacts and slack
re-tightening holds two populations: the wave-frequency peaks of the linear response
(near-Rayleigh) and much larger snatch peaks whose size is set by the contact law and
the closing speed, not by the wave elevation. One Weibull through both fails either way:

* a **few** snatch peaks (a few % of the cycles) barely move a fit governed by the
  ordinary peaks, and the MPM falls *below* the snatch loads the mixture really has
  (tested: 2 % snatch-like peaks, the all-peak MPM 4-8 % low);
* **many** (the bundled ``cylinder-endstops`` example at Hm0 4.25 m, Te 12 s: about 150
  stop contacts in each 1717 s record, snatch peaks up to 18 MN over a 1 MN pretension)
  turn the fit into a Weibull of shape below 1 whose extrapolation runs away: 3-parameter
  MLE MPM 70 MN against a largest simulated peak of 17.8 MN in 6 x 1717 s (PWM 39 MN).

The **upper-tail fit** is the remedy: ``threshold=`` with ``n_parameters=2,
method="mle"``, a Weibull conditional on exceeding the threshold, so the extrapolation
follows the largest peaks. In the example above, above the 90 % quantile of the peaks:
MPM 17.3 MN, seed-maxima MPM 17.1 MN, largest 17.8 MN. The threshold is a choice
(typically the 80-95 % quantile of the peaks, or a physical level such as the
stop-entry tension) and the answer moves with it: report it. The other remedy is the
seed maxima themselves (:func:`gumbel_seed_maxima`; each seed gives one value, so it
needs many seeds). :func:`fit_diagnostics` (run by :func:`short_term_extremes`, in its
``warnings``) flags a shape below 1, a largest simulated peak outside the 1-99 % band of
the fitted largest peak over the simulated duration, and a seed-maxima MPM more than
20 % (of the dynamic part) from the fit's.

*Independence.* Even a linear response breaks it when it is very narrow-banded: its
peaks come in wave groups, fewer independent chances than peaks, and the iid storm
maximum is then too high (measured over 300 simulated 3-h storms: 3.77 sigma predicted
against 3.54 sigma simulated for a 5 % relative bandwidth; within 1 % at 15 %). Peaks
of one snatch event (impact, rebound) are correlated; the between-up-crossings
definition keeps one per cycle, but a contact ringing across several cycles still
breaks the independence. The bootstrap intervals (:func:`bootstrap_extremes`) resample
peaks as if independent, so they are too narrow when the peaks are not.

References
----------
.. [1] DNV, ``qats`` (``github.com/dnvgl/qats``, commit ed61fcc), ``qats/ts.py``
   ``TimeSeries.stats(statsdur=10800., quantiles=(0.37, 0.57, 0.9))``,
   ``qats/signal.py`` ``find_maxima``, ``qats/stats/weibull.py`` (``pwm``, ``pwm2``,
   ``weibull2gumbel``, after Bury, K. V. (1975), Statistical models in applied science),
   ``qats/app/gui.py`` (the MPM definition).
.. [2] ``G-R-Martins/MyMooring.jl`` (commit b2154ef), ``src/Analysis.jl`` lines 269-279
   (``mean(max_tensions) - 0.45 std(max_tensions)``).
.. [3] Rice, S. O. (1945) / Longuet-Higgins, M. S. (1952): the maxima of a narrow-band
   Gaussian process are Rayleigh distributed; most probable largest of ``N`` is
   ``sigma sqrt(2 ln N)``.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .distributions import (
    MPM_QUANTILE,
    Q90_QUANTILE,
    STORM_DURATION,
    Gumbel,
    StormMaximum,
    WeibullFit,
    as_finite_series,
    fit_gumbel,
    fit_weibull,
    rayleigh_mpm,
    storm_maximum,
)
from .peaks import (  # noqa: F401 (re-exported: the peaks and their samples live in moorfat.extremes.peaks)
    PeakSample,
    peaks_over_threshold,
    pool_peaks,
    record_peaks,
    threshold_statistics,
    upcrossing_peak_indices,
    upcrossing_peaks,
)

logger = logging.getLogger(__name__)

__all__ = [
    "MPM_QUANTILE",
    "Q90_QUANTILE",
    "STORM_DURATION",
    "PeakSample",
    "WeibullFit",
    "Gumbel",
    "StormMaximum",
    "SeedMaxima",
    "BootstrapInterval",
    "ShortTermExtremes",
    "upcrossing_peaks",
    "upcrossing_peak_indices",
    "record_peaks",
    "pool_peaks",
    "fit_weibull",
    "fit_gumbel",
    "storm_maximum",
    "gumbel_seed_maxima",
    "bootstrap_extremes",
    "short_term_extremes",
    "rayleigh_mpm",
    "fit_diagnostics",
    "peaks_over_threshold",
    "threshold_statistics",
]


# ============================================================================ seed maxima
@dataclass(frozen=True)
class SeedMaxima:
    """Gumbel of the largest value of each seed and its MPM (``mean - 0.45 std``).

    Attributes
    ----------
    maxima : numpy.ndarray
        Record maxima, shape (n_seeds,) [N].
    record_duration : float
        Length of each record [s].
    storm_duration : float
        Storm the MPM is quoted for [s].
    gumbel : Gumbel
        Method-of-moments Gumbel of the record maxima (record duration).
    mpm_record : float
        ``mean(maxima) - 0.45 std(maxima)`` (ddof = 1) [N], MyMooring.jl's value [2]_, for
        the record duration.
    mpm : float
        The same mode moved to the storm duration, ``mpm_record + scale ln(D / d)`` [N].
    """

    maxima: np.ndarray
    record_duration: float
    storm_duration: float
    gumbel: Gumbel
    mpm_record: float
    mpm: float

    @property
    def n_seeds(self) -> int:
        """Number of maxima."""
        return int(self.maxima.size)

    def to_dict(self) -> dict:
        """Plain data."""
        return {"n_seeds": self.n_seeds, "record_duration_s": self.record_duration,
                "storm_duration_s": self.storm_duration, "gumbel_location_N": self.gumbel.location,
                "gumbel_scale_N": self.gumbel.scale, "mpm_record_N": self.mpm_record, "mpm_N": self.mpm,
                "maxima_N": self.maxima.tolist()}


def gumbel_seed_maxima(maxima, *, record_duration: float, storm_duration: float = STORM_DURATION) -> SeedMaxima:
    """MPM of the seeds' record maxima: Gumbel fit and ``mean - 0.45 std`` (MyMooring.jl).

    Parameters
    ----------
    maxima : array_like
        Largest tension of each seed's record, shape (n_seeds,) [N], n_seeds >= 2.
    record_duration : float
        Length of each record [s] (all equal).
    storm_duration : float
        [s], default 3 h.

    Returns
    -------
    SeedMaxima
    """
    x = as_finite_series(maxima, key="maxima")
    if not (math.isfinite(record_duration) and record_duration > 0):
        raise InputError("must be > 0 [s]", key="record_duration", value=record_duration)
    if not (math.isfinite(storm_duration) and storm_duration > 0):
        raise InputError("must be > 0 [s]", key="storm_duration", value=storm_duration)
    g = fit_gumbel(x, method="moments")
    mpm_record = float(np.mean(x) - 0.45 * np.std(x, ddof=1))
    mpm = mpm_record + g.scale * math.log(storm_duration / record_duration)
    x = x.copy()
    x.setflags(write=False)
    return SeedMaxima(x, float(record_duration), float(storm_duration), g, mpm_record, float(mpm))


# ============================================================================ bootstrap
@dataclass(frozen=True)
class BootstrapInterval:
    """Bootstrap confidence intervals of the MPM and q90.

    Attributes
    ----------
    confidence : float
        Two-sided level [-], e.g. 0.9 for the 5 %-95 % percentiles.
    n_resamples : int
        Resamples drawn.
    n_failed : int
        Resamples whose fit failed (left out).
    seed : int
        Seed of the generator.
    mpm_low, mpm_high, q90_low, q90_high : float
        Interval bounds [N].
    """

    confidence: float
    n_resamples: int
    n_failed: int
    seed: int
    mpm_low: float
    mpm_high: float
    q90_low: float
    q90_high: float

    def to_dict(self) -> dict:
        """Plain data."""
        return {"confidence": self.confidence, "n_resamples": self.n_resamples, "n_failed": self.n_failed,
                "seed": self.seed, "mpm_low_N": self.mpm_low, "mpm_high_N": self.mpm_high,
                "q90_low_N": self.q90_low, "q90_high_N": self.q90_high}


def _fit_sample(sample: PeakSample, *, n_parameters: int, method: str, threshold: float | None) -> WeibullFit:
    return fit_weibull(sample.peaks, n_parameters=n_parameters, method=method, location=sample.level,
                       threshold=threshold)


def bootstrap_extremes(sample: PeakSample, *, storm_duration: float = STORM_DURATION, n_parameters: int = 3,
                       method: str = "mle", threshold: float | None = None, n_resamples: int = 200,
                       confidence: float = 0.90, seed: int = 0) -> BootstrapInterval:
    """Non-parametric bootstrap of the MPM and q90: resample the peaks, refit, requantile.

    The peaks are drawn with replacement (as many as the sample holds) from a
    ``numpy.random.default_rng(seed)`` generator, refitted with the same choices, and the
    storm maximum rebuilt with the same peak rate; the interval is the percentiles
    ``(1 -+ confidence) / 2`` of the resampled values. It treats the peaks as
    independent (see the module notes), so it is too narrow for clustered snatch peaks.

    Parameters
    ----------
    sample : PeakSample
        Pooled peaks.
    storm_duration : float
        [s].
    n_parameters, method, threshold
        As :func:`fit_weibull`.
    n_resamples : int
        Resamples, >= 20.
    confidence : float
        Two-sided level in (0, 1).
    seed : int
        Generator seed.

    Returns
    -------
    BootstrapInterval
    """
    if not (isinstance(n_resamples, int | np.integer) and n_resamples >= 20):
        raise InputError("need at least 20 resamples", key="n_resamples", value=n_resamples)
    if not (0.0 < confidence < 1.0):
        raise InputError("must lie in (0, 1)", key="confidence", value=confidence)
    rng = np.random.default_rng(seed)
    mpm, q90, failed = [], [], 0
    rate = sample.peak_rate
    for _ in range(int(n_resamples)):
        ex = sample.excess[rng.integers(0, sample.n_peaks, sample.n_peaks)]
        resample = PeakSample(ex, sample.level, sample.std, sample.duration)
        try:
            storm = storm_maximum(_fit_sample(resample, n_parameters=n_parameters, method=method,
                                              threshold=threshold), peak_rate=rate, storm_duration=storm_duration)
            m, q = storm.quantile([MPM_QUANTILE, Q90_QUANTILE])
        except InputError:
            failed += 1
            continue
        if np.isfinite(m) and np.isfinite(q):
            mpm.append(m)
            q90.append(q)
        else:
            failed += 1
    if failed > 0.1 * n_resamples:
        logger.warning("%d of %d bootstrap fits failed", failed, n_resamples)
    lo, hi = 50.0 * (1.0 - confidence), 50.0 * (1.0 + confidence)
    if len(mpm) < 10:
        nan = math.nan
        return BootstrapInterval(float(confidence), int(n_resamples), failed, int(seed), nan, nan, nan, nan)
    m_lo, m_hi = np.percentile(mpm, [lo, hi])
    q_lo, q_hi = np.percentile(q90, [lo, hi])
    return BootstrapInterval(float(confidence), int(n_resamples), failed, int(seed),
                             float(m_lo), float(m_hi), float(q_lo), float(q_hi))


# ============================================================================ short term
@dataclass(frozen=True)
class ShortTermExtremes:
    """Short-term extreme tension of one sea state and tide case.

    Attributes
    ----------
    storm : StormMaximum
        Storm-maximum distribution (its ``weibull`` holds the fit and its choices).
    mpm : float
        37 % quantile of the storm maximum's Gumbel [N] (qats convention).
    q90 : float
        90 % quantile [N].
    mpm_exact : float
        37 % quantile of the exact ``F^n`` distribution [N] (check of the asymptote).
    rayleigh_mpm : float
        ``level + std sqrt(2 ln N)``, ``N`` up-crossings in the storm [N]; NaN without std.
    level : float
        Mean tension [N].
    n_peaks : int
        Peaks in the sample (all, not only above a threshold).
    duration : float
        Simulated length the peaks come from [s].
    largest_peak : float
        Largest observed peak [N].
    seed_maxima : SeedMaxima or None
        With two or more records of equal length.
    bootstrap : BootstrapInterval or None
    warnings : tuple of str
        Signs that the fit's assumptions fail (:func:`fit_diagnostics`).
    """

    storm: StormMaximum
    mpm: float
    q90: float
    mpm_exact: float
    rayleigh_mpm: float
    level: float
    n_peaks: int
    duration: float
    largest_peak: float
    seed_maxima: SeedMaxima | None = None
    bootstrap: BootstrapInterval | None = None
    warnings: tuple[str, ...] = ()

    @property
    def weibull(self) -> WeibullFit:
        """The peak fit."""
        return self.storm.weibull

    @property
    def storm_duration(self) -> float:
        """[s]."""
        return self.storm.duration

    def to_dict(self) -> dict:
        """Nested plain data (the ``moorfat extremes --json`` layout)."""
        g = self.storm.gumbel
        return {
            "mpm_N": self.mpm, "q90_N": self.q90, "mpm_exact_N": self.mpm_exact,
            "rayleigh_mpm_N": None if math.isnan(self.rayleigh_mpm) else self.rayleigh_mpm,
            "duration_s": self.storm_duration, "simulated_duration_s": self.duration, "n_peaks": self.n_peaks,
            "mean_tension_N": self.level, "largest_peak_N": self.largest_peak,
            "weibull": self.weibull.to_dict(),
            "gumbel": {"location_N": g.location, "scale_N": g.scale, "n_storm_peaks": self.storm.n_peaks},
            "gumbel_seed_maxima": None if self.seed_maxima is None else self.seed_maxima.to_dict(),
            "bootstrap": None if self.bootstrap is None else self.bootstrap.to_dict(),
            "warnings": list(self.warnings),
        }

    def summary(self) -> dict:
        """Flat row with the ``extremes.csv`` columns of the study contract (and a few more)."""
        w, b, s = self.weibull, self.bootstrap, self.seed_maxima
        nan = math.nan
        return {
            "n_peaks": self.n_peaks, "weibull_shape": w.shape, "weibull_scale": w.scale,
            "weibull_location": w.location, "weibull_parameters": w.n_parameters, "weibull_method": w.method,
            "weibull_threshold_N": nan if w.threshold is None else w.threshold,
            "storm_duration_s": self.storm_duration, "mean_tension_N": self.level,
            "mpm_N": self.mpm, "q90_N": self.q90, "mpm_exact_N": self.mpm_exact,
            "gumbel_seed_mpm_N": nan if s is None else s.mpm,
            "gumbel_seed_mpm_record_N": nan if s is None else s.mpm_record,
            "mpm_ci_low_N": nan if b is None else b.mpm_low, "mpm_ci_high_N": nan if b is None else b.mpm_high,
            "rayleigh_mpm_N": self.rayleigh_mpm, "largest_peak_N": self.largest_peak,
            "warnings": "; ".join(self.warnings),
        }


def short_term_extremes(sample: PeakSample, *, storm_duration: float = STORM_DURATION, n_parameters: int = 3,
                        method: str = "mle", threshold: float | None = None, n_bootstrap: int = 0,
                        confidence: float = 0.90, seed: int = 0) -> ShortTermExtremes:
    """Short-term extremes of one sea state and tide case from its pooled peaks.

    Parameters
    ----------
    sample : PeakSample
        Peaks of the seeds (:func:`pool_peaks` of :func:`record_peaks`), transient cut off.
    storm_duration : float
        [s], default 3 h.
    n_parameters : {2, 3}
        Weibull parameters (2: location at the mean level).
    method : {"mle", "pwm"}
        Fit method (see :func:`fit_weibull`).
    threshold : float, optional
        Upper-tail fit above this tension [N] (``n_parameters=2, method="mle"``).
    n_bootstrap : int
        Bootstrap resamples for the confidence interval (0: none).
    confidence : float
        Two-sided level of the interval.
    seed : int
        Bootstrap generator seed.

    Returns
    -------
    ShortTermExtremes
        MPM (37 %), q90, the exact-form MPM, the Rayleigh reference, and with two or more
        equal-length records the seed-maxima Gumbel.
    """
    w = _fit_sample(sample, n_parameters=n_parameters, method=method, threshold=threshold)
    storm = storm_maximum(w, peak_rate=sample.peak_rate, storm_duration=storm_duration)
    mpm, q90 = (float(v) for v in storm.quantile([MPM_QUANTILE, Q90_QUANTILE]))
    mpm_exact = float(storm.quantile(MPM_QUANTILE, form="exact"))
    ray = rayleigh_mpm(level=sample.level, std=sample.std, n_cycles=sample.peak_rate * storm_duration)
    seeds = None
    d = sample.record_durations
    if sample.n_records >= 2 and np.ptp(sample.record_maxima) > 0:
        if np.ptp(d) <= 0.01 * d.mean():
            seeds = gumbel_seed_maxima(sample.record_maxima, record_duration=float(d.mean()),
                                       storm_duration=storm_duration)
        else:
            logger.warning("records of different lengths (%g-%g s): no seed-maxima Gumbel", d.min(), d.max())
    boot = None
    if n_bootstrap:
        boot = bootstrap_extremes(sample, storm_duration=storm_duration, n_parameters=n_parameters, method=method,
                                  threshold=threshold, n_resamples=n_bootstrap, confidence=confidence, seed=seed)
    largest = float(sample.peaks.max()) if sample.n_peaks else math.nan
    warnings = fit_diagnostics(storm, sample, mpm=mpm, seed_maxima=seeds)
    for w_text in warnings:
        logger.info("short-term extremes: %s", w_text)  # returned in .warnings (extremes.csv), not logged loudly per cell
    return ShortTermExtremes(storm, mpm, q90, mpm_exact, ray, sample.level, sample.n_peaks, sample.duration,
                             largest, seeds, boot, warnings)


def fit_diagnostics(storm: StormMaximum, sample: PeakSample, *, mpm: float,
                    seed_maxima: SeedMaxima | None = None) -> tuple[str, ...]:
    """Signs that the Weibull-Gumbel assumptions fail for this sample (module notes).

    Checks: a Weibull shape below 1 (a mixture of populations, e.g. stop or slack
    snatch loads among the wave peaks); the largest simulated peak outside the 1-99 %
    band of the fitted distribution of the largest peak over the simulated duration (the
    fit extrapolates beyond the data, or the data's tail is heavier than the fit); the
    seed-maxima MPM more than 20 % (of the dynamic part) away from the fit's.

    Parameters
    ----------
    storm : StormMaximum
    sample : PeakSample
    mpm : float
        The fit's MPM [N].
    seed_maxima : SeedMaxima, optional

    Returns
    -------
    tuple of str
        Empty when nothing is suspicious.
    """
    out = []
    w = storm.weibull
    if w.shape < 1.0:
        out.append(f"Weibull shape {w.shape:.2f} < 1: the peaks look like a mixture of populations "
                   "(stop or slack snatch loads among the wave peaks); fit the upper tail (threshold=) "
                   "or use the seed maxima")
    if sample.n_peaks:
        largest = float(sample.peaks.max())
        p = float(storm.over(sample.duration).cdf(largest, form="exact"))
        if p < 0.01:
            out.append(f"the largest simulated peak ({largest:.4g} N) lies below the 1 % quantile of the fitted "
                       f"largest peak over the simulated {sample.duration:g} s: the fit extrapolates beyond the data")
        elif p > 0.99:
            out.append(f"the largest simulated peak ({largest:.4g} N) lies above the 99 % quantile of the fitted "
                       f"largest peak over the simulated {sample.duration:g} s: the tail is heavier than the fit")
    if seed_maxima is not None and mpm > sample.level:
        rel = (seed_maxima.mpm - mpm) / (mpm - sample.level)
        if abs(rel) > 0.2:
            out.append(f"the seed-maxima MPM ({seed_maxima.mpm:.4g} N) differs from the fit's ({mpm:.4g} N) by "
                       f"{100 * rel:+.0f} % of the dynamic part")
    return tuple(out)
