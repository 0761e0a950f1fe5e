"""Extreme-value distributions of tension peaks: Weibull fits, Gumbel, the storm maximum, GPD tails.

The distribution layer under :mod:`moorfat.extremes` (which extracts the peaks and
assembles the short-term result); plain frozen dataclasses with closed-form quantiles.
The fits of the peaks' own distribution (Weibull, GPD) are
:mod:`moorfat.extremes.peak_fits`, re-exported here.

* :class:`WeibullFit` ``F(x) = 1 - exp(-((x - a)/b)^k)`` of the peaks, fitted by
  :func:`fit_weibull` with 2 (location fixed) or 3 parameters, by probability-weighted
  moments (qats ``pwm`` / ``pwm2`` [1]_) or maximum likelihood (scipy, default), or above a
  threshold (upper-tail fit, conditional likelihood, 2 parameters).
* :class:`Gumbel` ``G(t) = exp(-exp(-(t - mu)/beta))`` and :func:`fit_gumbel`
  (moments or maximum likelihood).
* :class:`StormMaximum`: the largest of ``n`` peaks in a storm, exact ``F^n`` (for a
  tail fit ``(1 - S(t)/S(u))^n_u``) and its asymptotic Gumbel
  ``mu = a + b (ln n)^(1/k)``, ``beta = (b/k) (ln n)^(1/k - 1)`` (Bury 1975, qats
  ``weibull2gumbel`` [1]_); for a tail fit ``n`` is replaced by ``n_u / S(u)``.
* :func:`rayleigh_mpm`: ``mean + sigma sqrt(2 ln N)``, the narrow-band Gaussian reference.
* :class:`GPDFit`, a generalised Pareto tail above a threshold, and :func:`fit_gpd` (MLE [2]_).

The MPM is the 37 % quantile of the storm maximum's Gumbel (:data:`MPM_QUANTILE`), the
convention of ``qats.ts.TimeSeries.stats`` [1]_.

References
----------
.. [1] DNV, ``qats`` (``github.com/dnvgl/qats``, commit ed61fcc), ``qats/ts.py``
   (``TimeSeries.stats``), ``qats/stats/weibull.py`` (``pwm``, ``pwm2``,
   ``weibull2gumbel``, after Bury, K. V. (1975), Statistical models in applied science).
.. [2] Grimshaw, S. D. (1993), Computing maximum likelihood estimates for the generalized
   Pareto distribution, Technometrics 35(2), 185-191; Coles, S. (2001), An introduction to
   statistical modeling of extreme values, Springer, section 4.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import STORM_DURATION  # noqa: F401 (re-exported: the default storm of 3 hours)
from ..errors import InputError
from .peak_fits import (  # noqa: F401 (re-exported: the fits of the peaks live in moorfat.extremes.peak_fits)
    FIT_METHODS,
    MIN_EXCEEDANCES,
    MIN_PEAKS,
    GPDFit,
    WeibullFit,
    as_finite_series,
    fit_gpd,
    fit_weibull,
)

__all__ = [
    "narrow_to_crossing",
    "MPM_QUANTILE",
    "Q90_QUANTILE",
    "STORM_DURATION",
    "EULER_GAMMA",
    "MIN_PEAKS",
    "FIT_METHODS",
    "as_finite_series",
    "WeibullFit",
    "Gumbel",
    "StormMaximum",
    "fit_weibull",
    "fit_gumbel",
    "storm_maximum",
    "rayleigh_mpm",
    "MIN_EXCEEDANCES",
    "GPDFit",
    "fit_gpd",
]

#: Quantile of the storm-maximum distribution reported as the MPM [-] (qats convention).
MPM_QUANTILE: float = 0.37
#: Upper quantile reported beside it [-] (qats convention).
Q90_QUANTILE: float = 0.90
#: Euler-Mascheroni constant (Gumbel mean = location + gamma_E scale).
EULER_GAMMA: float = 0.5772156649015329


# ============================================================================ Gumbel
@dataclass(frozen=True)
class Gumbel:
    """Gumbel (type I largest) distribution ``G(t) = exp(-exp(-(t - location)/scale))``.

    Attributes
    ----------
    location : float
        Mode [N].
    scale : float
        [N], > 0.
    """

    location: float
    scale: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.location) and math.isfinite(self.scale) and self.scale > 0):
            raise InputError("Gumbel needs a finite location and a scale > 0", key="gumbel",
                             value=(self.location, self.scale))

    def logcdf(self, t) -> np.ndarray:
        """``ln G(t)`` [-]."""
        return -np.exp(-(np.asarray(t, dtype=float) - self.location) / self.scale)

    def cdf(self, t) -> np.ndarray:
        """``G(t)`` [-]."""
        return np.exp(self.logcdf(t))

    def ppf(self, q) -> np.ndarray:
        """Quantile ``location - scale ln(-ln q)`` [N]."""
        return self.location - self.scale * np.log(-np.log(np.asarray(q, dtype=float)))

    @property
    def mean(self) -> float:
        """``location + gamma_E scale`` [N]."""
        return self.location + EULER_GAMMA * self.scale

    @property
    def std(self) -> float:
        """``pi scale / sqrt(6)`` [N]."""
        return math.pi * self.scale / math.sqrt(6.0)

    def shifted(self, factor: float) -> Gumbel:
        """Distribution of the largest of ``factor`` independent copies (``location + scale ln factor``)."""
        return Gumbel(self.location + self.scale * math.log(factor), self.scale)


def fit_gumbel(values, *, method: str = "moments") -> Gumbel:
    """Fit a Gumbel distribution to a sample of maxima.

    Parameters
    ----------
    values : array_like
        Maxima, shape (n,) [N], n >= 2.
    method : {"moments", "mle"}
        Method of moments (``scale = sqrt(6) std / pi`` with the sample standard
        deviation, ddof = 1; ``location = mean - gamma_E scale``) or maximum likelihood
        (:func:`scipy.stats.gumbel_r.fit`).

    Returns
    -------
    Gumbel
    """
    x = as_finite_series(values, key="maxima")
    if x.size < 2:
        raise InputError("a Gumbel fit needs at least 2 maxima (seeds)", key="maxima", value=int(x.size))
    if np.ptp(x) <= 0:
        raise InputError("all maxima are equal: no spread to fit", key="maxima")
    if method == "moments":
        scale = math.sqrt(6.0) * float(np.std(x, ddof=1)) / math.pi
        return Gumbel(float(np.mean(x)) - EULER_GAMMA * scale, scale)
    if method == "mle":
        from scipy import stats

        loc, scale = stats.gumbel_r.fit(x)
        return Gumbel(float(loc), float(scale))
    raise InputError("allowed: moments, mle", key="method", value=method)


# ============================================================================ storm maximum
@dataclass(frozen=True)
class StormMaximum:
    """Distribution of the largest peak in a storm, from a Weibull of the peaks.

    Attributes
    ----------
    weibull : WeibullFit
        The peak distribution.
    n_peaks : float
        Expected number of fitted peaks in the storm [-]: all peaks, or those above the
        tail-fit threshold.
    duration : float
        Storm duration [s].
    """

    weibull: WeibullFit
    n_peaks: float
    duration: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.n_peaks) and self.n_peaks > 1.0):
            raise InputError("the storm must hold more than one peak (longer storm or more peaks)", key="n_peaks",
                             value=self.n_peaks)

    @property
    def _tail_log_sf(self) -> float:
        """``ln S(u)`` of the tail-fit threshold (0 without one)."""
        w = self.weibull
        return 0.0 if w.threshold is None else float(-(max(w.threshold - w.location, 0.0) / w.scale) ** w.shape)

    @property
    def effective_peaks(self) -> float:
        """Number of parent-Weibull peaks equivalent to the storm's fitted peaks, ``n / S(u)``."""
        return self.n_peaks * math.exp(-self._tail_log_sf)

    @property
    def gumbel(self) -> Gumbel:
        """Asymptotic Gumbel of the storm maximum (Bury 1975; qats ``weibull2gumbel``)."""
        w = self.weibull
        ln_n = math.log(self.effective_peaks)
        return Gumbel(w.location + w.scale * ln_n ** (1.0 / w.shape),
                      w.scale / w.shape * ln_n ** (1.0 / w.shape - 1.0))

    def logcdf(self, t, *, form: str = "gumbel") -> np.ndarray:
        """``ln P(max <= t)`` [-]; ``form`` ``"gumbel"`` (asymptotic) or ``"exact"`` (``F(t|u)^n``)."""
        if form == "gumbel":
            return self.gumbel.logcdf(t)
        if form == "exact":
            w = self.weibull
            with np.errstate(divide="ignore"):
                ratio = np.exp(np.log(w.sf(t)) - self._tail_log_sf)
                return self.n_peaks * np.log1p(-np.minimum(ratio, 1.0))
        raise InputError("allowed: gumbel, exact", key="form", value=form)

    def cdf(self, t, *, form: str = "gumbel") -> np.ndarray:
        """``P(max <= t)`` [-]."""
        return np.exp(self.logcdf(t, form=form))

    def quantile(self, q, *, form: str = "gumbel") -> np.ndarray:
        """Quantile of the storm maximum [N] (closed form for both forms)."""
        q = np.asarray(q, dtype=float)
        if np.any((q <= 0) | (q >= 1)):
            raise InputError("quantiles lie strictly between 0 and 1", key="quantile", value=q.tolist())
        if form == "gumbel":
            return self.gumbel.ppf(q)
        if form == "exact":
            w = self.weibull
            # S(t) = S(u) (1 - q^(1/n))  ->  z^k = z_u^k - ln(1 - q^(1/n))
            zk = -self._tail_log_sf - np.log(-np.expm1(np.log(q) / self.n_peaks))
            return w.location + w.scale * zk ** (1.0 / w.shape)
        raise InputError("allowed: gumbel, exact", key="form", value=form)

    def quantile_bounds(self, q: float, *, form: str = "gumbel") -> tuple[float, float]:
        """``(quantile(q), quantile(q))`` [N]: the closed form bounds itself (the interface of
        :meth:`moorfat.extremes.snatch.CompetingRiskStorm.quantile_bounds`)."""
        v = float(self.quantile(q, form=form))
        return v, v

    def over(self, duration: float) -> StormMaximum:
        """The same peak distribution over another duration [s] (peaks scale with it)."""
        if not (math.isfinite(duration) and duration > 0):
            raise InputError("must be > 0 [s]", key="duration", value=duration)
        return StormMaximum(self.weibull, self.n_peaks * duration / self.duration, float(duration))


def storm_maximum(weibull: WeibullFit, *, peak_rate: float, storm_duration: float = STORM_DURATION) -> StormMaximum:
    """Distribution of the largest peak in a storm.

    Parameters
    ----------
    weibull : WeibullFit
        Peak distribution (for a tail fit, conditional on the threshold).
    peak_rate : float
        Rate of *all* peaks of the sample [1/s]; a tail fit keeps its ``tail_fraction``.
    storm_duration : float
        [s], default 3 h.

    Returns
    -------
    StormMaximum
        ``n_peaks = peak_rate x tail_fraction x storm_duration`` (not rounded; qats rounds).
    """
    if not (math.isfinite(storm_duration) and storm_duration > 0):
        raise InputError("must be > 0 [s]", key="storm_duration", value=storm_duration)
    if not (math.isfinite(peak_rate) and peak_rate > 0):
        raise InputError("must be > 0 [1/s]", key="peak_rate", value=peak_rate)
    return StormMaximum(weibull, peak_rate * weibull.tail_fraction * storm_duration, float(storm_duration))


def narrow_to_crossing(reached, lo: np.ndarray, hi: np.ndarray, *, rtol: float, n_grid: int = 64) -> np.ndarray:
    """Smallest points found where a non-decreasing test turns true, for several brackets at once.

    Each round puts ``n_grid`` points on every open bracket ``(lo, hi]`` (the last one ``hi``
    itself), asks ``reached(x, rows)`` once for all of them (``x`` shape (n_open, n_grid), ``rows``
    the open brackets' indices; returns a bool array of that shape, true where the crossing is
    at or below the point) and keeps the grid interval where it turns true: a bisection's
    answer to the same width in ``1 / log2(n_grid)`` of its calls, each call vectorised.
    ``hi`` is taken as reached; a bracket closes when narrower than ``rtol max(|hi|, 1)``.

    Parameters
    ----------
    reached : callable
        ``reached(x, rows) -> bool array`` of ``x``'s shape.
    lo, hi : numpy.ndarray
        Brackets, shape (n,), in the test's unit (a tension [N]); a bracket with a non-finite
        end is not narrowed (its ``hi`` returned as it is).
    rtol : float
        Relative width at which a bracket closes [-].
    n_grid : int
        Points per bracket and round.

    Returns
    -------
    numpy.ndarray
        The upper ends of the closed brackets, shape (n,).
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    live = np.isfinite(hi) & np.isfinite(lo)
    frac = np.arange(1, n_grid + 1) / n_grid
    while True:
        live &= hi - lo > rtol * np.maximum(np.abs(hi), 1.0)
        if not live.any():
            return hi
        i = np.flatnonzero(live)
        x = lo[i, None] + (hi[i] - lo[i])[:, None] * frac[None, :]
        x[:, -1] = hi[i]
        ok = np.asarray(reached(x, i), dtype=bool)
        ok[:, -1] = True
        first = np.argmax(ok, axis=1)
        rows = np.arange(i.size)
        lo[i] = np.where(first > 0, x[rows, np.maximum(first - 1, 0)], lo[i])
        hi[i] = x[rows, first]


def rayleigh_mpm(*, level: float, std: float, n_cycles: float) -> float:
    """Most probable largest of ``n_cycles`` Rayleigh peaks: ``level + std sqrt(2 ln n)`` [N].

    Parameters
    ----------
    level : float
        Mean tension [N].
    std : float
        Standard deviation of the tension [N].
    n_cycles : float
        Mean up-crossings in the storm [-].
    """
    if not (n_cycles > 1 and math.isfinite(std)):
        return math.nan
    return float(level + std * math.sqrt(2.0 * math.log(n_cycles)))
