"""The snatch events' peak tail when they are too few for a generalised Pareto fit.

The competing-risk storm maximum (:func:`moorfat.extremes.snatch.competing_risk_storm`)
needs the event peaks' distribution ``G`` above the largest event seen: a record of 900 s
holds a few dozen stop contacts, a 3-hour storm twelve times as many. With
:data:`~moorfat.extremes.distributions.MIN_EXCEEDANCES` exceedances or more above their
80 % quantile the events get a GPD tail, its shape fitted. With fewer the shape cannot be
estimated, and this module fixes it:

**An exponential tail (GPD shape 0) above the events' median** (:data:`EXPONENTIAL_QUANTILE`;
above their :data:`UPPER_QUANTILE` quantile when :data:`MIN_UPPER_EXCEEDANCES` or more
exceed it), its scale the mean exceedance (the maximum-likelihood estimate), from
:data:`MIN_EXPONENTIAL_EXCEEDANCES` exceedances or more.

Why shape 0, and why it errs high:

* The peak of a contact is set by the entry speed ``v``: a spring stop (linear or
  piecewise linear, a progressive stop) in series with the line gives
  ``T <= T_before + v sqrt(k_s m_eff)``, affine in ``v`` once the stiff stage carries the
  load; a slack re-tension the same with the line's stiffness. The entry speed is the
  speed at which a wave-frequency response crosses a level (the stop, the slack limit);
  for a Gaussian response the speed at the up-crossings of any level is Rayleigh
  distributed (Rice 1944), a tail ``exp(-v^2 / 2 sigma_v^2)``.
* An affine map of a Rayleigh variable has an increasing hazard rate: its tail falls
  faster than any exponential's. Its mean residual life ``E[X - u | X > u]`` decreases in
  ``u``, so an exponential with the mean exceedance over a threshold lies above the true
  tail far beyond it, and a lower threshold (the median) gives the larger mean
  exceedance. The exponential is the heaviest tail of the Gumbel domain the physics
  allows without a fitted shape; a heavy tail (shape > 0) would need a force law that
  grows faster than linearly with speed, which no spring stop or line has.

What is left is sampling error: the scale from ``k`` exceedances has a relative standard
error ``1/sqrt(k)`` (``2 k beta_hat / beta`` is chi-square with ``2 k`` degrees of
freedom; :func:`tail_sensitivity`), too wide below :data:`MIN_EXPONENTIAL_EXCEEDANCES`.

**A scale pooled from the neighbours** (:func:`pooled_event_tails`) for a cell with one
to :data:`MIN_EXPONENTIAL_EXCEEDANCES` - 1 exceedances above its events' median: the
cells of the same configuration and tide case (the same stop, line, controller and
water level; only the sea state differs) whose own exponential tails have enough
exceedances are its donors. The scale is normalised by each cell's tension standard
deviation ``sigma`` (the entry speed, and with it the contact's peak, scales with the
response's amplitude), ``beta_z = sum(y_i / sigma_i) / sum(k_i)`` over the donors'
exceedances ``y``, and the cell's scale is ``beta_z sigma``, above its own median with its
own event rate. Pooled only when the data say the normalised tails are one:

* the donors' normalised scales are homogeneous: the likelihood-ratio test of equal
  exponential means, ``2 sum k_i ln(beta_z / beta_i)`` with Bartlett's correction against
  chi-square with ``m - 1`` degrees of freedom, p at least :data:`POOL_ALPHA`;
* the cell's own exceedances are consistent with ``beta_z``: ``2 sum(y / sigma) / beta_z``
  against chi-square with ``2 k`` degrees of freedom, two-sided p at least :data:`POOL_ALPHA`;
* at least :data:`MIN_DONORS` donors, each with a tension standard deviation within a
  factor :data:`NEIGHBOUR_STD_RATIO` of the cell's (a neighbour in response amplitude).

A cell with one event (no exceedance of its median) is never pooled: nothing of its own
to test.

The test with a known answer (``tests/test_event_tail.py``): events whose peaks are
affine in Rayleigh entry speeds and ordinary Rayleigh peaks; the estimate from one record
against the exact storm-maximum distribution.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Mapping
from dataclasses import dataclass

import numpy as np

from .peak_fits import GPDFit

__all__ = ["EXPONENTIAL_QUANTILE", "MIN_EXPONENTIAL_EXCEEDANCES", "UPPER_QUANTILE", "MIN_UPPER_EXCEEDANCES",
           "MIN_DONORS", "NEIGHBOUR_STD_RATIO", "POOL_ALPHA", "PooledTail",
           "exponential_event_tail", "tail_sensitivity", "pooled_event_tails"]

#: Quantile of the event peaks above which the exponential tail is fitted [-].
EXPONENTIAL_QUANTILE: float = 0.5
#: Fewest exceedances of that quantile for the exponential tail [-].
MIN_EXPONENTIAL_EXCEEDANCES: int = 4
#: Fewest donor cells for a pooled scale [-].
MIN_DONORS: int = 2
#: A donor's tension standard deviation lies within this factor of the receiving cell's [-].
NEIGHBOUR_STD_RATIO: float = 2.0
#: With this many exceedances of the events' :data:`UPPER_QUANTILE` quantile the exponential lies above it [-].
MIN_UPPER_EXCEEDANCES: int = 10
#: The higher threshold of the exponential tail, when enough events exceed it [-].
UPPER_QUANTILE: float = 0.8
#: Significance level of the pooling tests [-] (pooled when neither rejects at it).
POOL_ALPHA: float = 0.05


def exponential_event_tail(event_peaks, *, quantile: float = EXPONENTIAL_QUANTILE,
                           min_exceedances: int = MIN_EXPONENTIAL_EXCEEDANCES) -> GPDFit | None:
    """Exponential tail (a GPD of shape 0) of the event peaks above their ``quantile`` (module notes).

    Parameters
    ----------
    event_peaks : array_like
        Peak tension of each event, shape (n_events,) [N].
    quantile : float
        The threshold is this quantile of the event peaks [-].
    min_exceedances : int
        Fewest peaks strictly above the threshold.

    Returns
    -------
    GPDFit or None
        Shape 0, scale the mean exceedance [N]; None when too few exceed the threshold or
        they are all equal to it.
    """
    v = np.asarray(event_peaks, dtype=float).ravel()
    if not v.size:
        return None
    hi = float(np.quantile(v, UPPER_QUANTILE))
    u = hi if np.count_nonzero(v > hi) >= MIN_UPPER_EXCEEDANCES else float(np.quantile(v, quantile))
    y = v[v > u] - u
    if y.size < max(int(min_exceedances), 1) or not float(y.mean()) > 0:
        return None
    return GPDFit(0.0, float(y.mean()), u, int(y.size))


def tail_sensitivity(tail: GPDFit, *, confidence: float = 0.9) -> float:
    """Upper one-sided confidence bound of an exponential tail's scale, relative to the estimate [-].

    ``2 k beta_hat / beta`` is chi-square with ``2 k`` degrees of freedom (``k`` the
    exceedances), so ``beta <= 2 k beta_hat / chi2_(1 - confidence)(2 k)``.

    Parameters
    ----------
    tail : GPDFit
        Of shape 0, from :func:`exponential_event_tail`.
    confidence : float
        One-sided level in (0, 1).

    Returns
    -------
    float
        ``beta_upper / beta_hat`` [-] (>= 1).
    """
    from scipy.stats import chi2

    k = int(tail.n_exceedances)
    return float(2 * k / chi2.ppf(1.0 - confidence, 2 * k)) if k > 0 else math.inf


@dataclass(frozen=True)
class PooledTail:
    """An exponential event tail whose scale is pooled from the cell's neighbours (module notes).

    Attributes
    ----------
    tail : GPDFit
        Shape 0, the threshold the cell's events' median [N], the scale ``beta_z sigma`` [N],
        ``n_exceedances`` the cell's own.
    normalised_scale : float
        ``beta_z`` [-], in units of the tension's standard deviation.
    n_donors, donor_exceedances : int
        Donor cells; their exceedances.
    homogeneity_p, consistency_p : float
        p-values of the two tests [-].
    """

    tail: GPDFit
    normalised_scale: float
    n_donors: int
    donor_exceedances: int
    homogeneity_p: float
    consistency_p: float

    def describe(self) -> str:
        """One line for the verdict's notes."""
        return (f"scale {self.normalised_scale:.3g} std pooled from {self.n_donors} cells of its configuration and "
                f"tide ({self.donor_exceedances} exceedances; homogeneity p {self.homogeneity_p:.2g}, "
                f"this cell's {self.tail.n_exceedances} p {self.consistency_p:.2g})")


def _normalised_exceedances(sample) -> np.ndarray:
    v = np.asarray(sample.event_peaks, dtype=float)
    if not v.size or not (math.isfinite(sample.std) and sample.std > 0):
        return np.zeros(0)
    u = float(np.quantile(v, EXPONENTIAL_QUANTILE))
    return (v[v > u] - u) / float(sample.std)


def pooled_event_tails(samples: Mapping[Hashable, object], *, group: Callable[[Hashable], Hashable],
                       min_exceedances: int = MIN_EXPONENTIAL_EXCEEDANCES, min_donors: int = MIN_DONORS,
                       alpha: float = POOL_ALPHA) -> dict:
    """Pooled exponential event tails for the cells whose events are too few for their own (module notes).

    Parameters
    ----------
    samples : mapping
        Cell key -> its pooled seeds (:class:`moorfat.extremes.snatch.PopulationSample`:
        ``event_peaks`` [N], ``std`` [N]).
    group : callable
        Cell key -> its group (the cells that share configuration and tide case).
    min_exceedances : int
        A donor has at least this many exceedances of its events' median; a receiving
        cell between one and this many minus one.
    min_donors : int
        Fewest donors.
    alpha : float
        Significance level of the homogeneity and consistency tests.

    Returns
    -------
    dict
        Cell key -> :class:`PooledTail`, for the receiving cells that pass the tests.
    """
    from scipy.stats import chi2

    z = {key: _normalised_exceedances(s) for key, s in samples.items()}
    groups: dict = {}
    for key in samples:
        groups.setdefault(group(key), []).append(key)
    out = {}
    for keys in groups.values():
        for k in (k for k in keys if 1 <= z[k].size < min_exceedances):
            std = float(samples[k].std)
            donors = [d for d in keys if z[d].size >= min_exceedances
                      and 1.0 / NEIGHBOUR_STD_RATIO <= float(samples[d].std) / std <= NEIGHBOUR_STD_RATIO]
            if len(donors) < max(int(min_donors), 2):
                continue
            ks = np.array([z[d].size for d in donors], dtype=float)
            sums = np.array([z[d].sum() for d in donors])
            beta = float(sums.sum() / ks.sum())
            m = len(donors)
            lr = 2.0 * float(np.sum(ks * np.log(beta * ks / sums)))
            bartlett = 1.0 + (np.sum(1.0 / ks) - 1.0 / ks.sum()) / (6.0 * (m - 1))
            p_h = float(chi2.sf(max(lr, 0.0) / bartlett, m - 1))
            if p_h < alpha:
                continue
            y = z[k]
            stat = 2.0 * float(y.sum()) / beta
            p_c = float(min(1.0, 2.0 * min(chi2.cdf(stat, 2 * y.size), chi2.sf(stat, 2 * y.size))))
            if p_c < alpha:
                continue
            u = float(np.quantile(np.asarray(samples[k].event_peaks, dtype=float), EXPONENTIAL_QUANTILE))
            out[k] = PooledTail(GPDFit(0.0, beta * std, u, int(y.size)), beta, m, int(ks.sum()), p_h, p_c)
    return out
