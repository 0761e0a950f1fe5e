"""Distributions fitted to tension peaks: the Weibull of the peaks (all of them, or the
upper tail above a threshold) and the generalised Pareto tail.

The distribution layer under :mod:`moorfat.extremes.distributions` (the extreme-value
distributions built on these fits: Gumbel, the storm maximum); plain frozen dataclasses
with closed-form quantiles.

* :class:`WeibullFit` ``F(x) = 1 - exp(-((x - a)/b)^k)`` of the peaks, fitted by
  :func:`fit_weibull` with 2 (location fixed) or 3 parameters, by probability-weighted
  moments (qats ``pwm`` / ``pwm2`` [1]_) or maximum likelihood (scipy, default), or above a
  threshold (upper-tail fit, conditional likelihood, 2 parameters).
* :class:`GPDFit`, a generalised Pareto tail above a threshold, and :func:`fit_gpd` (MLE [2]_).

References
----------
.. [1] DNV, ``qats`` (``github.com/dnvgl/qats``, commit ed61fcc), ``qats/stats/weibull.py``
   (``pwm``, ``pwm2``).
.. [2] Grimshaw, S. D. (1993), Computing maximum likelihood estimates for the generalized
   Pareto distribution, Technometrics 35(2), 185-191; Coles, S. (2001), An introduction to
   statistical modeling of extreme values, Springer, section 4.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from ..errors import InputError

__all__ = ["MIN_PEAKS", "MIN_EXCEEDANCES", "FIT_METHODS", "as_finite_series", "WeibullFit", "fit_weibull", "GPDFit",
           "fit_gpd"]

#: Fewest peaks a Weibull fit accepts.
MIN_PEAKS: int = 10
#: Fewest exceedances a GPD fit accepts.
MIN_EXCEEDANCES: int = 20

FIT_METHODS = ("pwm", "mle")


def as_finite_series(values, key: str = "tension") -> np.ndarray:
    """Check a 1-D finite series and return it as a float array (shape (n,)); InputError naming ``key``."""
    x = np.asarray(values, dtype=float)
    if x.ndim != 1:
        raise InputError(f"must be 1-D (n_time,), got shape {x.shape}", key=key)
    if not np.all(np.isfinite(x)):
        raise InputError("holds NaN or infinite values", key=key)
    return x


# ============================================================================ Weibull
@dataclass(frozen=True)
class WeibullFit:
    """A Weibull distribution fitted to peaks, ``F(x) = 1 - exp(-((x - a)/b)^k)``.

    Attributes
    ----------
    shape : float
        ``k`` [-].
    scale : float
        ``b`` [N].
    location : float
        ``a`` [N] (fixed for a 2-parameter fit).
    n_parameters : int
        2 (location fixed) or 3 (fitted).
    method : str
        ``"pwm"`` or ``"mle"``.
    n_samples : int
        Peaks used (above the threshold for a tail fit).
    threshold : float or None
        Tail fit: the Weibull is fitted to the peaks above this value, conditionally [N].
    tail_fraction : float
        Fraction of all peaks above the threshold [-] (1 without one).
    """

    shape: float
    scale: float
    location: float
    n_parameters: int
    method: str
    n_samples: int
    threshold: float | None = None
    tail_fraction: float = 1.0

    def _z(self, x) -> np.ndarray:
        return np.clip((np.asarray(x, dtype=float) - self.location) / self.scale, 0.0, None)

    def sf(self, x) -> np.ndarray:
        """Exceedance probability ``1 - F(x)`` [-] (of the parent distribution)."""
        return np.exp(-self._z(x) ** self.shape)

    def cdf(self, x) -> np.ndarray:
        """``F(x)`` [-]."""
        return -np.expm1(-self._z(x) ** self.shape)

    def ppf(self, q) -> np.ndarray:
        """Quantile ``a + b (-ln(1 - q))^(1/k)`` [N]."""
        q = np.asarray(q, dtype=float)
        return self.location + self.scale * (-np.log1p(-q)) ** (1.0 / self.shape)

    def to_dict(self) -> dict:
        """Plain data."""
        return {"shape": self.shape, "scale_N": self.scale, "location_N": self.location,
                "n_parameters": self.n_parameters, "method": self.method, "n_samples": self.n_samples,
                "threshold_N": self.threshold, "tail_fraction": self.tail_fraction}


def _pwm_moments(x: np.ndarray, orders: int) -> list[float]:
    """Unbiased probability-weighted moments ``M_{1,j,0}``, ``j < orders`` (qats ``mlj``)."""
    from scipy.special import binom

    xs = np.sort(x)
    n = xs.size
    i = np.arange(1, n + 1, dtype=float)
    return [float(np.sum(xs * binom(i - 1.0, j)) / binom(n - 1.0, j) / n) for j in range(orders)]


def _fit_pwm(x: np.ndarray, n_parameters: int) -> tuple[float, float, float]:
    """Probability-weighted-moment estimates (qats ``pwm`` / ``pwm2``) -> (a, b, k)."""
    from scipy.special import gamma

    if n_parameters == 2:
        m0, m1 = _pwm_moments(x, 2)
        k = math.log(2.0) / math.log(m0 / (2.0 * (m0 - m1)))
        return 0.0, m0 / gamma(1.0 + 1.0 / k), k
    m0, m1, m2, m3 = _pwm_moments(x, 4)
    k = math.log(2.0) / math.log((2.0 * m1 - m0) / (2.0 * (5.0 * m1 - m0 - 6.0 * m2 + 2.0 * m3)))
    a = 4.0 * (m0 * (3.0 * m2 - m3 - m1) - m1**2) / (m0 - 8.0 * m1 + 12.0 * m2 - 4.0 * m3)
    return a, (m0 - a) / gamma(1.0 + 1.0 / k), k


def _tail_mle_shape(x: np.ndarray, u: float) -> float | None:
    """Shape ``k`` of the conditional (left-truncated at ``u``) Weibull likelihood, profiled.

    For a given ``k`` the likelihood is maximal at ``b^k = mean(x^k - u^k)``; with it the
    likelihood equation in ``k`` alone is
    ``1/k + mean(ln x) - sum(x^k ln x - u^k ln u) / sum(x^k - u^k) = 0`` (invariant to the
    scale of ``x``, so it is solved on ``x / max(x)``). Root found by bracketing on a
    log grid of ``k`` in [0.02, 500] and Brent's method; ``None`` when the equation has no
    root there (the likelihood has no maximum inside: :func:`_fit_tail_mle` refuses it).
    """
    from scipy.optimize import brentq

    s = float(x.max())
    xs = x / s
    us = u / s
    lx = np.log(xs)
    mlx = float(lx.mean())
    lu = math.log(us) if us > 0 else 0.0

    def g(logk: float) -> float:
        k = math.exp(logk)
        xk = xs**k
        uk = us**k if us > 0 else 0.0
        den = float(np.sum(xk)) - xs.size * uk
        if not den > 0:
            return math.nan
        return 1.0 / k + mlx - (float(np.sum(xk * lx)) - xs.size * uk * lu) / den

    grid = np.linspace(math.log(0.02), math.log(500.0), 41)
    prev_lk, prev_g = None, None
    for lk in grid:
        gv = g(lk)
        if not math.isfinite(gv):
            prev_lk, prev_g = None, None
            continue
        if prev_g is not None and prev_g > 0 >= gv:
            return math.exp(brentq(g, prev_lk, lk, xtol=1e-13, rtol=1e-14, maxiter=200))
        prev_lk, prev_g = lk, gv
    return None


def _fit_tail_mle(x: np.ndarray, u: float) -> tuple[float, float]:
    """2-parameter Weibull (location 0) conditional on ``x > u`` by maximum likelihood -> (b, k).

    ``log L = sum log f(x) - n log S(u)``, ``S(u) = exp(-(u/b)^k)``, maximised through its
    profile in ``k`` (:func:`_tail_mle_shape`; the same optimum as a general search, to
    5e-7 in the MPM over campaign 2's cells, 30 times faster). A free location is not
    identifiable from a tail alone (it trades against scale and shape), so none is fitted.

    Raises
    ------
    InputError
        When the likelihood has no maximum for a shape in [0.02, 500]: it keeps growing
        towards ``k -> 0`` (a tail heavier than any Weibull, such as a mixture of ordinary
        peaks and stop spikes) or ``k -> infinity``.
    """
    k = _tail_mle_shape(x, u)
    s = float(x.max())
    b = math.nan if k is None else s * float(np.mean((x / s) ** k - (u / s) ** k)) ** (1.0 / k)
    if k is None or not (math.isfinite(b) and b > 0):
        raise InputError("the upper-tail likelihood has no maximum for a Weibull shape in [0.02, 500] (the tail "
                         "is heavier than any Weibull, e.g. ordinary peaks mixed with stop spikes)", key="peaks",
                         value=int(x.size))
    return b, k


def _weibull_profile(z: np.ndarray, a: np.ndarray, k0: np.ndarray | None = None):
    """The 3-parameter Weibull log-likelihood profiled over the location, at locations ``a`` (shape (m,)).

    For a location ``a`` the shape ``k`` solves ``sum(y^k ln y) / sum(y^k) - 1/k = mean(ln y)``
    (``y = z - a``; the left side increases with ``k``: one root, found by a safeguarded
    Newton iteration), the scale is ``b = mean(y^k)^(1/k)`` and
    ``ln L = n ln k - n k ln b + (k - 1) sum(ln y) - n``. Returns (ln L, k, b), shape (m,) each.
    Compiled (:func:`_weibull_profile_compiled`, a loop per location); the NumPy form
    :func:`_weibull_profile_numpy` is the tests' reference.
    """
    a = np.ascontiguousarray(a, dtype=float)
    k = np.full(a.size, 2.0) if k0 is None else np.array(k0, dtype=float)
    return _weibull_profile_compiled(np.ascontiguousarray(z, dtype=float), a, k)


@numba.njit(cache=True, error_model="numpy")
def _weibull_profile_compiled(z, a, k0):  # pragma: no cover - compiled; equal to _weibull_profile_numpy (tests)
    n, m = z.size, a.size
    ll, ks, bs, ly = np.empty(m), np.empty(m), np.empty(m), np.empty(n)
    for j in range(m):
        lmax, sly = -np.inf, 0.0
        for i in range(n):
            v = math.log(z[i] - a[j])
            ly[i] = v
            sly += v
            lmax = max(lmax, v)
        mly, k, lo, hi = sly / n, k0[j], 1e-3, 1e3
        for _ in range(60):
            sw = s1 = s2 = 0.0
            for i in range(n):
                w = math.exp(k * (ly[i] - lmax))
                sw += w
                s1 += w * ly[i]
                s2 += w * ly[i] * ly[i]
            m1, m2 = s1 / sw, s2 / sw
            g = m1 - 1.0 / k - mly
            if g > 0:
                hi = min(hi, k)
            else:
                lo = max(lo, k)
            kn = k - g / (m2 - m1 * m1 + 1.0 / k**2)
            if not (kn > lo and kn < hi):
                kn = math.sqrt(lo * hi)
            step, k = abs(kn - k) / k, kn
            if step <= 1e-12:
                break
        sw = 0.0
        for i in range(n):
            sw += math.exp(k * (ly[i] - lmax))
        lnb = lmax + (math.log(sw) - math.log(n)) / k
        ll[j], ks[j], bs[j] = n * math.log(k) - n * k * lnb + (k - 1.0) * sly - n, k, math.exp(lnb)
    return ll, ks, bs


def _weibull_profile_numpy(z: np.ndarray, a: np.ndarray, k0: np.ndarray | None = None):
    """:func:`_weibull_profile` in NumPy, every location's Newton iteration together (the tests' reference)."""
    ly = np.log(z[None, :] - a[:, None])
    n, lmax = z.size, ly.max(axis=1)
    d, mly = ly - lmax[:, None], ly.mean(axis=1)
    k = np.full(a.size, 2.0) if k0 is None else np.array(k0, dtype=float)
    lo, hi = np.full(a.size, 1e-3), np.full(a.size, 1e3)
    for _ in range(60):
        w = np.exp(k[:, None] * d)
        sw, wl = w.sum(axis=1), w * ly
        m1, m2 = wl.sum(axis=1) / sw, (wl * ly).sum(axis=1) / sw
        g = m1 - 1.0 / k - mly
        hi, lo = np.where(g > 0, np.minimum(hi, k), hi), np.where(g <= 0, np.maximum(lo, k), lo)
        kn = k - g / (m2 - m1 * m1 + 1.0 / k**2)
        kn = np.where((kn > lo) & (kn < hi), kn, np.sqrt(lo * hi))
        step, k = float(np.max(np.abs(kn - k) / k)), kn
        if step <= 1e-12:
            break
    lnb = lmax + (np.log(np.exp(k[:, None] * d).sum(axis=1)) - math.log(n)) / k
    return n * np.log(k) - n * k * lnb + (k - 1.0) * ly.sum(axis=1) - n, k, np.exp(lnb)


def _fit_mle3_profile(z: np.ndarray) -> tuple[float, float, float] | None:
    """3-parameter maximum likelihood by the profile over the location -> (a, b, k), None off the grid.

    The location is searched as ``a = min(z) - std(z) exp(t)``, ``t`` on a grid of 31
    points in [-12, 3], refined twice about the best point (9 points) and by a parabola
    through the last three: the same maximum as :func:`scipy.stats.weibull_min.fit`
    (within 1.1e-5 of the storm MPM over 1 103 fits of the bundled case-study-2's cells,
    ordinary and all peaks, 47 sea states and the contour), about twice as fast. None when the best
    point is at the grid's end (the likelihood grows towards ``a = min(z)``, a shape below
    one, or the location lies farther than 20 standard deviations below the peaks).
    """
    zmin, s = float(z.min()), float(z.std())
    ts = np.linspace(-12.0, 3.0, 31)
    ll, k, _ = _weibull_profile(z, zmin - s * np.exp(ts))
    for _ in range(2):
        i = int(np.argmax(ll))
        if i in (0, ts.size - 1) or not np.isfinite(ll[i]):
            return None
        ts = np.linspace(ts[i - 1], ts[i + 1], 9)
        ll, k, _ = _weibull_profile(z, zmin - s * np.exp(ts), np.full(9, k[i]))
    i = int(np.argmax(ll))
    t = float(ts[i])
    if 0 < i < ts.size - 1 and (den := ll[i - 1] - 2.0 * ll[i] + ll[i + 1]) < 0:
        t += 0.5 * (ts[1] - ts[0]) * (ll[i - 1] - ll[i + 1]) / den
    a = zmin - s * math.exp(t)
    _, k1, b1 = _weibull_profile(z, np.array([a]), k[i:i + 1])
    return a, float(b1[0]), float(k1[0])


def fit_weibull(values, *, n_parameters: int = 3, method: str = "mle", location: float = 0.0,
                threshold: float | None = None) -> WeibullFit:
    """Fit a Weibull distribution to a sample of peaks.

    Parameters
    ----------
    values : array_like
        Peaks, shape (n_peaks,) [N].
    n_parameters : {2, 3}
        2: location fixed at ``location``; 3: location fitted.
    method : {"mle", "pwm"}
        Maximum likelihood (3 parameters: the likelihood profiled over the location,
        :func:`scipy.stats.weibull_min.fit` from the PWM estimate when its maximum is not
        inside the profile's grid; 2: :func:`scipy.stats.weibull_min.fit`) or
        probability-weighted moments (qats ``pwm``/``pwm2`` [1]_; closed
        form, fast; biased low by about 3 % on the MPM of broad-band peaks, see
        :mod:`moorfat.extremes`).
    location : float
        Fixed location of a 2-parameter fit [N] (the mean level for peaks); ignored for 3.
    threshold : float, optional
        Upper-tail fit: only peaks above it [N], by a likelihood conditional on exceeding
        it; a 2-parameter maximum-likelihood fit only (``n_parameters=2, method="mle"``):
        a free location is not identifiable from the tail. At least :data:`MIN_PEAKS`
        must exceed it.

    Returns
    -------
    WeibullFit
        With the choices recorded.

    Raises
    ------
    InputError
        Bad choice, too few peaks, a value at or below a fixed location, or a fit that
        does not converge to finite positive parameters.
    """
    from scipy import stats

    x = as_finite_series(values, key="peaks")
    if n_parameters not in (2, 3):
        raise InputError("allowed: 2 (location fixed), 3 (location fitted)", key="n_parameters", value=n_parameters)
    if method not in FIT_METHODS:
        raise InputError(f"allowed: {', '.join(FIT_METHODS)}", key="method", value=method)
    if x.size < MIN_PEAKS:
        raise InputError(f"too few peaks for a Weibull fit (need >= {MIN_PEAKS})", key="peaks", value=int(x.size))
    n_all = x.size
    shift = float(location) if n_parameters == 2 else 0.0
    z = x - shift
    if n_parameters == 2 and z.min() <= 0:
        raise InputError("every peak must lie above the fixed location of a 2-parameter fit", key="location",
                         value=location)
    if np.ptp(z) <= 0:
        raise InputError("all peaks are equal: no distribution to fit", key="peaks")
    u = None
    with np.errstate(all="ignore"):
        if threshold is not None:
            if method != "mle" or n_parameters != 2:
                raise InputError("an upper-tail fit (threshold) is a 2-parameter maximum-likelihood fit: "
                                 "use n_parameters=2, method='mle'", key="threshold", value=threshold)
            u = float(threshold) - shift
            if u < 0:
                raise InputError("the threshold must lie above the fixed location", key="threshold", value=threshold)
            z = z[z > u]
            if z.size < MIN_PEAKS:
                raise InputError(f"too few peaks above the threshold (need >= {MIN_PEAKS})", key="threshold",
                                 value=threshold)
            a = 0.0
            b, k = _fit_tail_mle(z, u)
        elif method == "pwm":
            a, b, k = _fit_pwm(z, n_parameters)
        elif n_parameters == 2:
            k, a, b = stats.weibull_min.fit(z, floc=0.0)
        elif (prof := _fit_mle3_profile(z)) is not None:
            a, b, k = prof
        else:  # the likelihood's maximum is not inside the location grid: scipy's search from the PWM start
            a0, b0, k0 = _fit_pwm(z, 3)
            if not (np.isfinite([a0, b0, k0]).all() and b0 > 0 and k0 > 0):
                a0, b0, k0 = z.min() - z.std(), z.std(), 2.0
            a0 = min(a0, z.min() - 1e-6 * np.ptp(z))
            k, a, b = stats.weibull_min.fit(z, k0, loc=a0, scale=b0)
    a, b, k = float(a) + shift, float(b), float(k)
    if not (math.isfinite(a) and math.isfinite(b) and math.isfinite(k) and b > 0 and k > 0):
        raise InputError(f"the {n_parameters}-parameter Weibull fit ({method}) failed: "
                         f"shape {k!r}, scale {b!r}, location {a!r}", key="peaks")
    return WeibullFit(k, b, a, n_parameters, method, int(z.size),
                      None if threshold is None else float(threshold), z.size / n_all)


# ============================================================================ GPD
@dataclass(frozen=True)
class GPDFit:
    """Generalised Pareto tail above a threshold, ``S(x) = (1 + xi (x - u)/sigma)^(-1/xi)``.

    Attributes: ``shape`` ``xi`` [-] (0 exponential, < 0 bounded at ``u + sigma/|xi|``),
    ``scale`` ``sigma`` [N], ``threshold`` ``u`` [N], ``n_exceedances`` (values fitted).
    """

    shape: float
    scale: float
    threshold: float
    n_exceedances: int

    def sf(self, x) -> np.ndarray:
        """``P(X > x | X > u)`` [-] (1 below the threshold)."""
        y = np.maximum(np.asarray(x, dtype=float) - self.threshold, 0.0) / self.scale
        if abs(self.shape) < 1e-12:
            return np.exp(-y)
        arg = 1.0 + self.shape * y
        return np.where(arg > 0, np.exp(-np.log(np.maximum(arg, 1e-300)) / self.shape), 0.0)

    def isf(self, p) -> np.ndarray:
        """Level exceeded with conditional probability ``p`` in (0, 1] [N]."""
        lp = np.log(np.asarray(p, dtype=float))
        if abs(self.shape) < 1e-12:
            return self.threshold - self.scale * lp
        return self.threshold + self.scale * np.expm1(-self.shape * lp) / self.shape

    def to_dict(self) -> dict:
        """Plain data."""
        return {"shape": self.shape, "scale_N": self.scale, "threshold_N": self.threshold,
                "n_exceedances": self.n_exceedances}


def fit_gpd(values, *, threshold: float) -> GPDFit:
    """Maximum-likelihood GPD of the exceedances of ``values`` (shape (n,) [N]) over ``threshold`` [N].

    The likelihood is profiled to ``tau = xi / sigma`` [2]_: for a given ``tau`` it is
    largest at ``xi = mean(ln(1 + tau y))``, and ``-ln L / n = ln(xi / tau) + 1 + xi`` is
    minimised over ``tau > -1/max(y)`` on a log grid and by a bounded Brent search (the
    optimum of :func:`scipy.stats.genpareto.fit` with ``floc=0``, tested; five times
    faster). Raises InputError for fewer than :data:`MIN_EXCEEDANCES` exceedances, equal
    ones, or ``xi <= -1`` (an unbounded likelihood).
    """
    from scipy.optimize import minimize_scalar

    x = as_finite_series(np.ravel(values), key="peaks")
    y = x[x > threshold] - threshold
    if y.size < MIN_EXCEEDANCES or np.ptp(y) <= 0:
        raise InputError(f"a GPD needs >= {MIN_EXCEEDANCES} exceedances, not all equal", key="threshold",
                         value=float(threshold))
    mean = float(y.mean())
    z = y / mean  # the profile is scale-free: solved in units of the mean exceedance
    t_min = -1.0 / float(z.max())

    def xi_of(t):
        return np.log1p(np.atleast_1d(t)[:, None] * z[None, :]).mean(axis=1)

    def objective(t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        xi = xi_of(t)
        with np.errstate(divide="ignore", invalid="ignore"):
            h = np.where(np.abs(t) < 1e-12, 0.0, np.log(xi / t) + xi)  # tau -> 0: the exponential, ln 1
        return np.where(xi > -1.0, h, np.inf)

    # tau from just above -1/max(y) (xi -> -inf) through 0 (exponential) to a very heavy tail
    grid = np.concatenate([t_min * (1.0 - np.logspace(-9, 0, 60)), np.logspace(-6, 6, 100)])
    grid = np.unique(grid[grid > t_min])
    h = objective(grid)
    i = int(np.argmin(h))
    if not np.isfinite(h[i]) or i in (0, grid.size - 1):
        raise InputError("the GPD likelihood has no interior maximum (shape <= -1 or an unbounded tail)",
                         key="threshold", value=float(threshold))
    res = minimize_scalar(lambda t: float(objective(t)[0]), bounds=(grid[i - 1], grid[i + 1]), method="bounded",
                          options={"xatol": 1e-10 * max(abs(grid[i]), 1e-6)})
    t = float(res.x) if res.fun <= h[i] else float(grid[i])
    xi = float(xi_of(t)[0])
    sigma = mean * (xi / t if abs(t) >= 1e-12 else 1.0)
    if not (math.isfinite(xi) and math.isfinite(sigma) and sigma > 0 and xi > -1.0):
        raise InputError(f"the GPD fit failed: shape {xi!r}, scale {sigma!r}", key="threshold", value=float(threshold))
    return GPDFit(xi, sigma, float(threshold), int(y.size))
