"""The joint model of wave height and period of a site and its IFORM environmental contour.

A joint model of the wave height and period is fitted to the scatter table
(:func:`fit_joint_model`): a 3-parameter Weibull of ``Hm0`` and a log-normal period
conditional on it, ``mu(h) = a + b h^c``, ``sigma(h) = a + b exp(c h)`` (virocon's
``get_DNVGL_Hs_Tz`` model, DNV-RP-C205 section 3.6.3 as virocon cites it; the
Haver-Winterstein form [2]_, grade A in the project's sources), fitted by ``virocon``
[1]_. virocon fits samples, not tables, and a fit to samples spread evenly inside the
bins is biased where the density changes across a bin (measured: the 50-year height 3.5 %
low on a synthetic table of 0.5 m bins). So the height marginal is fitted to the table's
height bins directly by interval-censored likelihood (:func:`fit_height_marginal`, exact
for binned data), and for the conditional period the table is expanded into
``n_samples`` points, ``round(p_cell n_samples)`` per cell (largest-remainder rounding, so
the total is exact), heights placed at that marginal's quantiles inside their bin,
periods on a golden-ratio lattice over theirs: deterministic, no random draw, and the
histogram of the samples reproduces the table. virocon then fits a log-normal period per
height bin (each referred to the mean height of its samples) and the dependence functions
through them; bins with fewer than ``min_points_per_interval`` samples are left out, so
the functions extrapolate beyond the table's populated heights, which is where the
contour lies.

The IFORM contour (Winterstein et al. 1993 [3]_) of return period ``T_R`` for states of
duration ``T_s`` is the circle of radius ``beta = Phi^-1(1 - alpha)``,
``alpha = T_s / (T_R * 365.25 * 24 h)``, in standard normal space, mapped back by the
inverse Rosenblatt transform (virocon ``IFORMContour``): ``h = F_H^-1(Phi(u1))``,
``t = F_T|h^-1(Phi(u2))``. The design sea states are points on it near the largest height
(:func:`contour_design_points`); each is simulated with several seeds, and the contour
tension is the largest short-term MPM among them
(:func:`moorfat.extremes.long_term.contour_return_tension`).
Plain IFORM ignores the short-term variability of the response: using the MPM (37 %)
of the storm maximum is the issue's choice; a higher quantile (e.g. 90 %) is the usual
allowance for it and can be asked for. Tide is not a variable of the contour: simulate
each design sea state at each tide case and keep the largest.

References
----------
.. [1] virocon (``virocon-organization/virocon``, 2.4), ``virocon/contours.py``
   (``IFORMContour``, ``calculate_alpha``), ``virocon/predefined.py`` (``get_DNVGL_Hs_Tz``).
.. [2] Haver, S. and Winterstein, S. R. (2009). Environmental contour lines: a method
   for estimating long term extremes by a short term analysis. Trans. SNAME 116.
.. [3] Winterstein, S. R., Ude, T. C., Cornell, C. A., Bjerager, P. and Haver, S. (1993).
   Environmental parameters for extreme response: inverse FORM with omission factors.
   ICOSSAR 93, Innsbruck.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..constants import SECONDS_PER_YEAR, STORM_DURATION
from ..errors import InputError

__all__ = ["JointHsTModel", "EnvironmentalContour", "fit_height_marginal", "table_samples", "fit_joint_model",
           "iform_alpha", "iform_contour", "contour_design_points"]


# ============================================================================ joint model
@dataclass(frozen=True)
class JointHsTModel:
    """Joint model of wave height and period (plain parameters; picklable).

    ``F_H(h) = 1 - exp(-((h - hs_location)/hs_scale)^hs_shape)``; ``ln T | h`` normal with
    ``mu(h) = mu_a + mu_b h^mu_c`` and ``sigma(h) = sigma_a + sigma_b exp(sigma_c h)``.

    Attributes
    ----------
    hs_scale : float
        [m].
    hs_shape : float
        [-].
    hs_location : float
        [m].
    mu_a, mu_b, mu_c, sigma_a, sigma_b, sigma_c : float
        Dependence-function parameters (``mu`` of ``ln T`` with ``T`` in s, ``h`` in m).
    period_type : str
        The table's period (``"te"``, ``"tp"``, ``"tz"``, ``"t01"``).
    n_samples : int
        Samples the table was expanded into for the fit.
    table : str
        Name of the table fitted.
    """

    hs_scale: float
    hs_shape: float
    hs_location: float
    mu_a: float
    mu_b: float
    mu_c: float
    sigma_a: float
    sigma_b: float
    sigma_c: float
    period_type: str
    n_samples: int = 0
    table: str = ""

    def hs_cdf(self, h) -> np.ndarray:
        """``F_H(h)`` [-]."""
        z = np.clip((np.asarray(h, dtype=float) - self.hs_location) / self.hs_scale, 0.0, None)
        return -np.expm1(-z**self.hs_shape)

    def hs_ppf(self, p) -> np.ndarray:
        """Height quantile [m]."""
        return self.hs_location + self.hs_scale * (-np.log1p(-np.asarray(p, dtype=float))) ** (1.0 / self.hs_shape)

    def period_mu(self, h) -> np.ndarray:
        """Mean of ``ln T`` given ``h`` [ln s]."""
        return self.mu_a + self.mu_b * np.asarray(h, dtype=float) ** self.mu_c

    def period_sigma(self, h) -> np.ndarray:
        """Standard deviation of ``ln T`` given ``h`` [-]."""
        return self.sigma_a + self.sigma_b * np.exp(self.sigma_c * np.asarray(h, dtype=float))

    def period_cdf(self, t, h) -> np.ndarray:
        """``F_T|H(t | h)`` [-]."""
        from scipy.special import ndtr

        return ndtr((np.log(np.asarray(t, dtype=float)) - self.period_mu(h)) / self.period_sigma(h))

    def period_ppf(self, p, h) -> np.ndarray:
        """Period quantile given ``h`` [s]."""
        from scipy.special import ndtri

        return np.exp(self.period_mu(h) + self.period_sigma(h) * ndtri(np.asarray(p, dtype=float)))

    def to_virocon(self):
        """The same model as a virocon ``GlobalHierarchicalModel`` (parameters set, not fitted)."""
        from virocon import GlobalHierarchicalModel, get_DNVGL_Hs_Tz

        descriptions, _, _ = get_DNVGL_Hs_Tz()
        model = GlobalHierarchicalModel(descriptions)
        hs, tp = model.distributions
        hs.alpha, hs.beta, hs.gamma = self.hs_scale, self.hs_shape, self.hs_location
        tp.conditional_parameters["mu"].parameters = {"a": self.mu_a, "b": self.mu_b, "c": self.mu_c}
        tp.conditional_parameters["sigma"].parameters = {"a": self.sigma_a, "b": self.sigma_b, "c": self.sigma_c}
        return model

    def to_dict(self) -> dict:
        """Plain data."""
        return dict(self.__dict__)


def _edges(centres: np.ndarray) -> np.ndarray:
    mid = 0.5 * (centres[1:] + centres[:-1])
    first = centres[0] - (mid[0] - centres[0]) if centres.size > 1 else centres[0] * 0.5
    last = centres[-1] + (centres[-1] - mid[-1]) if centres.size > 1 else centres[0] * 1.5
    return np.concatenate([[max(first, 0.0)], mid, [last]])


def fit_height_marginal(table) -> tuple[float, float, float]:
    """3-parameter Weibull of the table's height marginal by interval-censored likelihood.

    Maximises ``sum_i p_i ln(F(h_i+) - F(h_i-))`` over the height bins ``[h_i-, h_i+)``
    (edges halfway between bin centres, outer edges mirrored, the lowest at least 0): the
    exact likelihood of binned data, which a fit to samples spread inside the bins is not.

    Parameters
    ----------
    table : moorfat.waves.scatter.ScatterTable

    Returns
    -------
    (location, scale, shape) : tuple of float
        [m], [m], [-].
    """
    from scipy.optimize import minimize

    edges = _edges(np.asarray(table.heights, float))
    p = np.asarray(table.probability, float).sum(axis=1)
    nz = np.flatnonzero(p > 0)
    lo_edge, hi_first = float(edges[nz[0]]), float(edges[nz[0] + 1])
    mean = float(np.sum(p * np.asarray(table.heights, float)))

    def nll(x):
        a, b, k = x[0], math.exp(x[1]), math.exp(x[2])
        if a >= hi_first:
            return 1e300
        z = np.clip((edges - a) / b, 0.0, None)
        d = np.diff(-np.expm1(-z**k))
        return -float(np.sum(p[nz] * np.log(np.maximum(d[nz], 1e-300))))

    best = None
    for a0 in (lo_edge, 0.5 * (lo_edge + hi_first), 0.0):
        for k0 in (1.0, 1.5, 2.0):
            x0 = np.array([a0, math.log(max(mean - a0, 1e-3 * mean)), math.log(k0)])
            res = minimize(nll, x0, method="Nelder-Mead",
                           options={"xatol": 1e-9, "fatol": 1e-13, "maxiter": 20000, "maxfev": 40000})
            if best is None or res.fun < best.fun:
                best = res
    a, b, k = float(best.x[0]), math.exp(best.x[1]), math.exp(best.x[2])
    if not (math.isfinite(a) and math.isfinite(b) and math.isfinite(k)):
        raise InputError("the height marginal could not be fitted to the table", key="scatter_table")
    return a, b, k


def table_samples(table, *, n_samples: int = 20000, height_distribution: tuple[float, float, float] | None = None
                  ) -> np.ndarray:
    """Expand a scatter table into deterministic samples of (height, period).

    Parameters
    ----------
    table : moorfat.waves.scatter.ScatterTable
        Occurrence table (bin centres; edges halfway between centres, outer edges
        mirrored, the lowest height edge at least 0).
    n_samples : int
        Total samples, >= 1000.
    height_distribution : (location, scale, shape), optional
        3-parameter Weibull of the heights [m, m, -]: heights inside each bin are then
        placed at its quantiles (so their spread within the bin follows it); default
        evenly over the bin.

    Returns
    -------
    numpy.ndarray
        Shape (n_samples, 2): height [m], period [s] (the table's period type); each cell
        holds ``round(p n_samples)`` (largest remainder) points: heights stratified over
        the bin, periods on a golden-ratio lattice over the period bin.
    """
    if not (isinstance(n_samples, int | np.integer) and n_samples >= 1000):
        raise InputError("need at least 1000 samples", key="n_samples", value=n_samples)
    p = np.asarray(table.probability, dtype=float)
    he, te = _edges(np.asarray(table.heights, float)), _edges(np.asarray(table.periods, float))
    raw = p * n_samples
    counts = np.floor(raw).astype(int)
    short = int(n_samples - counts.sum())
    if short > 0:
        order = np.argsort(-(raw - counts), axis=None, kind="stable")[:short]
        counts.flat[order] += 1
    if height_distribution is not None:
        a, b, k = (float(v) for v in height_distribution)
        cdf = lambda h: -np.expm1(-np.clip((h - a) / b, 0.0, None) ** k)  # noqa: E731
        ppf = lambda q: a + b * (-np.log1p(-q)) ** (1.0 / k)  # noqa: E731
    golden = (math.sqrt(5.0) - 1.0) / 2.0
    parts = []
    for i, j in zip(*np.nonzero(counts)):
        n = counts[i, j]
        frac = (np.arange(n) + 0.5) / n
        h = he[i] + frac * (he[i + 1] - he[i])
        if height_distribution is not None:
            f_lo, f_hi = float(cdf(he[i])), float(cdf(he[i + 1]))
            if f_hi - f_lo > 1e-12:
                h = np.clip(ppf(f_lo + frac * (f_hi - f_lo)), he[i], he[i + 1])
        t = te[j] + np.mod((np.arange(n) + 0.5) * golden, 1.0) * (te[j + 1] - te[j])
        parts.append(np.column_stack([h, t]))
    return np.concatenate(parts)


def fit_joint_model(table, *, n_samples: int = 20000, min_points_per_interval: int = 50) -> JointHsTModel:
    """Fit the joint height-period model to a scatter table (height marginal + virocon).

    1. The height marginal: :func:`fit_height_marginal` (interval-censored likelihood of
       the table's height bins).
    2. The table is expanded into samples (:func:`table_samples`, heights spread inside
       each bin by that marginal) and virocon fits its ``get_DNVGL_Hs_Tz`` model to
       them: a log-normal period in each height bin (intervals = the table's height bins,
       each referred to the mean height of its samples), then ``mu(h) = a + b h^c`` and
       ``sigma(h) = a + b exp(c h)`` through those. virocon's own height fit (moments
       of the samples) is replaced by the censored fit of step 1.

    Parameters
    ----------
    table : moorfat.waves.scatter.ScatterTable
        Occurrence table.
    n_samples : int
        Samples the table is expanded into.
    min_points_per_interval : int
        Height bins with fewer samples are left out of the conditional fit.

    Returns
    -------
    JointHsTModel
    """
    from virocon import GlobalHierarchicalModel, WidthOfIntervalSlicer, get_DNVGL_Hs_Tz

    marginal = fit_height_marginal(table)
    data = table_samples(table, n_samples=n_samples, height_distribution=marginal)
    he = _edges(np.asarray(table.heights, float))
    width = float(np.median(np.diff(he)))
    descriptions, fit_descriptions, _ = get_DNVGL_Hs_Tz()
    descriptions[0]["intervals"] = WidthOfIntervalSlicer(width=width, value_range=(float(he[0]), None),
                                                         reference=np.mean,
                                                         min_n_points=int(min_points_per_interval))
    model = GlobalHierarchicalModel(descriptions)
    try:
        with np.errstate(invalid="ignore"):
            model.fit(data, fit_descriptions)
    except (RuntimeError, ValueError) as exc:
        raise InputError(f"the joint Hs-T model could not be fitted to the table: {exc}",
                         source=getattr(table, "path", None) or None, key="scatter_table") from exc
    _, tp = model.distributions
    mu = tp.conditional_parameters["mu"].parameters
    sigma = tp.conditional_parameters["sigma"].parameters
    a, b, k = marginal
    out = JointHsTModel(b, k, a, float(mu["a"]), float(mu["b"]), float(mu["c"]), float(sigma["a"]),
                        float(sigma["b"]), float(sigma["c"]), str(table.period_type), int(data.shape[0]),
                        str(getattr(table, "name", "")))
    if not all(math.isfinite(v) for v in (out.mu_a, out.mu_b, out.mu_c, out.sigma_a, out.sigma_b, out.sigma_c)):
        raise InputError("the joint Hs-T fit gave non-finite parameters", key="scatter_table", value=out.to_dict())
    return out


# ============================================================================ contour
@dataclass(frozen=True, eq=False)
class EnvironmentalContour:
    """An IFORM environmental contour.

    Attributes
    ----------
    hs : numpy.ndarray
        Heights on the contour, shape (n_points,) [m].
    period : numpy.ndarray
        Periods, shape (n_points,) [s] (the model's ``period_type``).
    angle : numpy.ndarray
        Angle of each point on the circle in standard normal space, shape (n_points,) [rad].
    alpha : float
        Exceedance probability per state [-].
    beta : float
        Radius in standard normal space [-].
    return_period : float
        [year].
    state_duration : float
        [s].
    period_type : str
        ``"te"``, ``"tp"``, ...
    """

    hs: np.ndarray
    period: np.ndarray
    angle: np.ndarray
    alpha: float
    beta: float
    return_period: float
    state_duration: float
    period_type: str


def iform_alpha(*, state_duration: float, return_period: float) -> float:
    """``alpha = T_s / (T_R * 365.25 * 24 h)`` [-] (virocon ``calculate_alpha`` in seconds).

    Parameters
    ----------
    state_duration : float
        [s].
    return_period : float
        [year].
    """
    if not (math.isfinite(state_duration) and state_duration > 0):
        raise InputError("must be > 0 [s]", key="state_duration", value=state_duration)
    if not (math.isfinite(return_period) and return_period > 0):
        raise InputError("must be > 0 [year]", key="return_period", value=return_period)
    alpha = state_duration / (return_period * SECONDS_PER_YEAR)
    if alpha >= 0.5:
        raise InputError("state duration must be much shorter than the return period", key="return_period",
                         value=return_period)
    return alpha


def iform_contour(model: JointHsTModel, *, return_period: float = 50.0, state_duration: float = STORM_DURATION,
                  n_points: int = 180) -> EnvironmentalContour:
    """IFORM contour of a joint model (virocon ``IFORMContour``).

    Parameters
    ----------
    model : JointHsTModel
        Fitted joint model.
    return_period : float
        [year].
    state_duration : float
        Sea-state duration [s] (the storm duration of the short-term extremes).
    n_points : int
        Points on the circle (angles ``2 pi k / n_points``), >= 8.

    Returns
    -------
    EnvironmentalContour
    """
    from virocon import IFORMContour

    if not (isinstance(n_points, int | np.integer) and n_points >= 8):
        raise InputError("need at least 8 points", key="n_points", value=n_points)
    alpha = iform_alpha(state_duration=state_duration, return_period=return_period)
    contour = IFORMContour(model.to_virocon(), alpha, n_points=int(n_points))
    xy = np.asarray(contour.coordinates, dtype=float)
    u = np.asarray(contour.sphere_points, dtype=float)
    angle = np.mod(np.arctan2(u[:, 1], u[:, 0]), 2.0 * math.pi)
    hs, period = xy[:, 0].copy(), xy[:, 1].copy()
    for a in (hs, period, angle):
        a.setflags(write=False)
    return EnvironmentalContour(hs, period, angle, float(alpha), float(contour.beta), float(return_period),
                                float(state_duration), model.period_type)


def contour_design_points(contour: EnvironmentalContour, *, n_points: int = 5,
                          hs_fraction: float = 0.9) -> pd.DataFrame:
    """Design sea states on a contour: the highest-height point and points around it.

    The points are taken along the contour's upper arc where ``hs >= hs_fraction x
    max(hs)`` (the contiguous arc through the maximum), evenly spaced by index and always
    including the maximum.

    Parameters
    ----------
    contour : EnvironmentalContour
    n_points : int
        Design points, >= 1.
    hs_fraction : float
        In (0, 1]: how far down the arc the points go.

    Returns
    -------
    pandas.DataFrame
        ``point`` (index on the contour), ``hs`` [m], ``period`` [s] (``contour.period_type``),
        ``angle`` [rad], ``is_max_hs`` (bool), sorted by period.
    """
    if not (isinstance(n_points, int | np.integer) and n_points >= 1):
        raise InputError("need at least one point", key="n_points", value=n_points)
    if not (0.0 < hs_fraction <= 1.0):
        raise InputError("must lie in (0, 1]", key="hs_fraction", value=hs_fraction)
    hs = contour.hs
    n = hs.size
    i_max = int(np.argmax(hs))
    level = hs_fraction * hs[i_max]
    lo = hi = 0
    while lo + 1 < n and hs[(i_max - lo - 1) % n] >= level:
        lo += 1
    while hi + 1 < n - lo and hs[(i_max + hi + 1) % n] >= level:
        hi += 1
    arc = [(i_max + k) % n for k in range(-lo, hi + 1)]
    pick = {i_max}
    if n_points > 1 and len(arc) > 1:
        for k in np.linspace(0, len(arc) - 1, min(n_points, len(arc))):
            pick.add(arc[int(round(k))])
    pick = sorted(pick, key=lambda i: contour.period[i])
    return pd.DataFrame({"point": pick, "hs": [float(hs[i]) for i in pick],
                         "period": [float(contour.period[i]) for i in pick],
                         "angle": [float(contour.angle[i]) for i in pick],
                         "is_max_hs": [i == i_max for i in pick]})
