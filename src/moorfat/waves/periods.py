"""Period conversions of the analytic spectrum shapes: Te, T01, T02 of a shape and the
peak period Tp that gives a shape a requested Te, T01 or T02 (the Te -> Tp inversion).

Every period of a shape comes from its own spectral moments
(:func:`moorfat.waves.shapes.spectral_moments`): ``Te = T_-1,0 = 2 pi m_-1 / m0``,
``T01 = 2 pi m0 / m1``, ``T02 = 2 pi sqrt(m0 / m2)`` (DNV-RP-C205 (2010) section 3.5).
The inversion is exact by the moments (:func:`peak_period`), or the closest reachable Te
within the shape's range of validity (:func:`closest_tp`), or the fixed ratio
``Tp = Te / 0.9`` (:func:`tp_from_te`); the choice is recorded in every
:class:`moorfat.waves.spectra.SeaState`. The conversions are memoised (their inputs are
hashable floats; errors are not cached).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..errors import InputError
from .shapes import check_positive, check_shape, normalise_kind, periods_from_moments, spectral_moments

__all__ = ["TP_FROM_TE_METHODS", "TP_VALIDITY", "TE_OVER_TP_RATIO", "spectrum_periods", "peak_period", "closest_tp",
           "tp_from_te"]


def spectrum_periods(
    *, kind: str, hm0: float, tp: float, gamma: float | None = None, normalisation: str = "exact"
) -> dict[str, float]:
    """Te, T01 and T02 of a shape with given Hm0 and Tp, from its own spectral moments.

    Parameters
    ----------
    kind : str
        Analytic spectrum shape.
    hm0 : float
        Significant wave height [m].
    tp : float
        Peak period [s].
    gamma : float, optional
        JONSWAP peak enhancement [-].
    normalisation : str
        See :func:`a_gamma`.

    Returns
    -------
    dict
        ``tp``, ``te``, ``t01``, ``t02`` [s] and ``hm0`` [m] (as integrated).

    Examples
    --------
    The Pierson-Moskowitz shape's period ratios, ``Te / Tp = 0.857``,
    ``T01 / Tp = 0.772`` and ``T02 / Tp = 0.710``, the closed forms of its spectral
    moments (``m_n`` proportional to ``Gamma(1 - n/4)``, so ``T02 / Tp = (5 pi / 4)**(-1/4)``):

    >>> p = spectrum_periods(kind="pierson-moskowitz", hm0=2.0, tp=10.0)
    >>> {k: round(v, 3) for k, v in sorted(p.items())}
    {'hm0': 2.0, 't01': 7.718, 't02': 7.104, 'te': 8.572, 'tp': 10.0}
    """
    return dict(_spectrum_periods_cached(kind, float(hm0), float(tp), None if gamma is None else float(gamma),
                                         normalisation))


@lru_cache(maxsize=8192)
def _spectrum_periods_cached(kind: str, hm0: float, tp: float, gamma: float | None, normalisation: str) -> dict:
    """:func:`spectrum_periods` memoised: a study asks for each cell's periods once per
    configuration (0.4 ms each for a Torsethaugen shape); callers get a copy."""
    out = periods_from_moments(
        spectral_moments(kind=kind, hm0=hm0, tp=tp, gamma=gamma, normalisation=normalisation)
    )
    out["tp"] = float(tp)
    return out


def peak_period(**kwargs) -> float:
    """Peak period Tp from Te, T01 or T02 (see :func:`_peak_period`), memoised.

    The root search costs about 25 ms for a Torsethaugen shape and every record of a
    campaign asks it again for the same cell; the result is a float of hashable inputs,
    so it is cached (errors are not).
    """
    if isinstance(kwargs.get("tp_bounds"), list):
        kwargs["tp_bounds"] = tuple(kwargs["tp_bounds"])
    return _peak_period_cached(**kwargs)


@lru_cache(maxsize=4096)
def _peak_period_cached(**kwargs) -> float:
    return _peak_period(**kwargs)


def _peak_period(
    *,
    kind: str,
    hm0: float,
    te: float | None = None,
    t01: float | None = None,
    t02: float | None = None,
    gamma: float | None = None,
    normalisation: str = "exact",
    tp_bounds: tuple[float, float] = (1.0, 30.0),
) -> float:
    """Peak period Tp that gives a shape the requested Te, T01 or T02 (exact, by moments).

    Solves ``T_x(kind, hm0, Tp) = value`` for Tp (Brent's method after a bracketing
    scan), ``T_x`` computed from the shape's own spectral moments
    (:func:`spectrum_periods`). For Pierson-Moskowitz and a fixed-gamma JONSWAP the ratio
    ``T_x / Tp`` is a constant (PM: ``Te/Tp = 0.857``) and is used directly; with the
    default gamma (a function of ``Tp/sqrt(Hs)``) and for Torsethaugen (whose shape
    depends on Hs and Tp) it is not, hence the root search. Where several Tp match (the
    Torsethaugen ``T_x(Tp)`` is not monotonic) the smallest is returned.

    Parameters
    ----------
    kind : str
        Analytic spectrum shape.
    hm0 : float
        Significant wave height [m].
    te, t01, t02 : float, optional
        Exactly one of energy period ``T_-1,0``, mean period ``T_01``, zero-crossing
        period ``T_02`` [s].
    gamma : float, optional
        JONSWAP peak enhancement (default DNV-RP-C205 (2010) 3.5.5.5 from Tp).
    normalisation : str
        See :func:`a_gamma`.
    tp_bounds : (float, float)
        Search interval for Tp [s].

    Returns
    -------
    float
        Tp [s].

    Raises
    ------
    InputError
        If no Tp inside ``tp_bounds`` reproduces the period (the Torsethaugen spectrum
        always keeps a wind-sea system, so low, long-period seas can be out of reach);
        the message gives the reachable range.
    """
    given = {k: v for k, v in (("te", te), ("t01", t01), ("t02", t02)) if v is not None}
    if len(given) != 1:
        raise InputError("give exactly one of te, t01, t02", key="period", value=sorted(given) or None)
    name, value = next(iter(given.items()))
    value = check_positive(name, value)
    kind, hm0, gamma = check_shape(kind, hm0, gamma, normalisation)
    lo, hi = (float(b) for b in tp_bounds)

    if kind == "pierson-moskowitz" or (kind == "jonswap" and gamma is not None):
        ratio = spectrum_periods(kind=kind, hm0=hm0, tp=1.0, gamma=gamma, normalisation=normalisation)[name]
        tp = value / ratio
        if not lo <= tp <= hi:
            raise InputError(
                f"gives Tp = {tp:.3f} s outside the search interval [{lo:g}, {hi:g}] s",
                key=name,
                value=value,
            )
        return float(tp)

    def f(tp: float) -> float:
        return spectrum_periods(kind=kind, hm0=hm0, tp=tp, gamma=gamma, normalisation=normalisation)[name] - value

    grid = np.linspace(lo, hi, int(max(8, math.ceil(hi - lo))) + 1)
    vals = np.array([f(t) for t in grid])
    hit = np.nonzero(vals == 0)[0]
    if len(hit):
        return float(grid[hit[0]])
    sign_change = np.nonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))[0]
    if len(sign_change) == 0:
        reach = vals + value
        raise InputError(
            f"no peak period in [{lo:g}, {hi:g}] s gives a {kind} spectrum with Hm0 = {hm0:g} m "
            f"{name} = {value:g} s (reachable: {reach.min():.3f} to {reach.max():.3f} s); "
            f"use tp_method = moments-clipped (closest reachable {name}, recorded) or the fixed ratio",
            key=name,
            value=value,
        )
    i = int(sign_change[0])
    from scipy.optimize import brentq

    return float(brentq(f, grid[i], grid[i + 1], xtol=1e-8, rtol=1e-10))


#: Methods of :func:`tp_from_te`.
TP_FROM_TE_METHODS = ("moments", "moments-clipped", "ratio")
#: The Tp range [s] inside which each shape is used (its range of validity in moorfat, the
#: search interval of the moment conversions): the analytic shapes are defined for any
#: Tp > 0, but a peak beyond 30 s (0.21 rad/s) approaches the lower end of the default
#: synthesis and BEM band (0.1 rad/s), and below 1 s no sea state of a WEC site lies.
TP_VALIDITY = {"jonswap": (1.0, 30.0), "pierson-moskowitz": (1.0, 30.0), "torsethaugen": (1.0, 30.0)}


def closest_tp(**kwargs) -> tuple[float, float]:
    """Tp whose shape gives the Te closest to ``te`` (see :func:`_closest_tp`), memoised.

    A study asks it again for every configuration of the same cell; the result is a pair
    of floats of hashable inputs, so it is cached (errors are not).
    """
    if isinstance(kwargs.get("tp_bounds"), list):
        kwargs["tp_bounds"] = tuple(kwargs["tp_bounds"])
    return _closest_tp_cached(**kwargs)


@lru_cache(maxsize=4096)
def _closest_tp_cached(**kwargs) -> tuple[float, float]:
    return _closest_tp(**kwargs)


def _closest_tp(
    *,
    te: float,
    hm0: float,
    kind: str = "torsethaugen",
    gamma: float | None = None,
    normalisation: str = "exact",
    tp_bounds: tuple[float, float] | None = None,
) -> tuple[float, float]:
    """Tp whose shape gives the Te closest to ``te`` inside the shape's range of validity.

    The exact moment inversion (:func:`peak_period`) where it exists; otherwise the Tp in
    ``tp_bounds`` (default :data:`TP_VALIDITY` of the shape) that minimises
    ``|Te(Tp) - te|``: a scan of the shape's own Te over 0.05 s steps refined by a
    bounded scalar minimisation around the best grid point (or the bound itself).

    Parameters
    ----------
    te : float
        Energy period ``T_-1,0`` asked for [s].
    hm0 : float
        Significant wave height [m].
    kind : str
        Analytic shape.
    gamma : float, optional
        JONSWAP peak enhancement [-].
    normalisation : str
        See :func:`a_gamma`.
    tp_bounds : (float, float), optional
        Range of Tp [s].

    Returns
    -------
    tp : float
        Peak period [s].
    te_achieved : float
        The shape's own Te at that Tp [s] (equal to ``te`` to 1e-6 where the inversion
        exists).
    """
    from scipy.optimize import minimize_scalar

    k = normalise_kind(kind)
    bounds = tuple(float(b) for b in (tp_bounds or TP_VALIDITY.get(k, (1.0, 30.0))))

    def te_of(tp: float) -> float:
        return spectrum_periods(kind=k, hm0=hm0, tp=tp, gamma=gamma, normalisation=normalisation)["te"]

    try:
        tp = peak_period(kind=k, hm0=hm0, te=te, gamma=gamma, normalisation=normalisation, tp_bounds=bounds)
        return float(tp), float(te_of(tp))
    except InputError:
        pass
    grid = np.linspace(bounds[0], bounds[1], int(round((bounds[1] - bounds[0]) / 0.05)) + 1)
    # the scan's best grid point, found on every 10th point and then on the points about the
    # best of those (Te(Tp) of a shape is smooth on 0.5 s): the 0.05 s scan's answer at a
    # sixth of its spectra (each a numerical moment integral, 0.5 ms for a Torsethaugen shape)
    coarse = np.unique(np.r_[np.arange(0, grid.size, _SCAN_STRIDE), grid.size - 1])
    j = int(coarse[np.argmin([abs(te_of(grid[c]) - te) for c in coarse])])
    near = np.arange(max(j - _SCAN_STRIDE, 0), min(j + _SCAN_STRIDE, grid.size - 1) + 1)
    miss = np.array([abs(te_of(grid[c]) - te) for c in near])
    i = int(near[np.argmin(miss)])
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    best_tp, best_miss = float(grid[i]), float(miss.min())
    if hi > lo:
        res = minimize_scalar(lambda t: abs(te_of(t) - te), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-6})
        if res.fun < best_miss:
            best_tp, best_miss = float(res.x), float(res.fun)
    return best_tp, float(te_of(best_tp))


#: Stride of :func:`_closest_tp`'s coarse scan over its 0.05 s grid [-].
_SCAN_STRIDE: int = 10

#: The usual fixed ratio Te / Tp for JONSWAP-like seas (model.md section 8: Tp = Te / 0.9).
TE_OVER_TP_RATIO = 0.9


def tp_from_te(
    *,
    te: float,
    hm0: float,
    kind: str = "torsethaugen",
    method: str = "moments",
    ratio: float = TE_OVER_TP_RATIO,
    gamma: float | None = None,
    normalisation: str = "exact",
    tp_bounds: tuple[float, float] = (1.0, 30.0),
) -> float:
    """Peak period from the energy period, by the shape's moments or by a fixed ratio.

    Parameters
    ----------
    te : float
        Energy period ``T_-1,0`` [s].
    hm0 : float
        Significant wave height [m].
    kind : str
        Spectrum shape (used by ``"moments"``).
    method : str
        ``"moments"``: exact, Tp such that the shape's own ``2 pi m_-1/m0`` equals ``te``
        (:func:`peak_period`; may have no solution, then InputError); ``"moments-clipped"``:
        the exact Tp where it exists, else the Tp within the shape's range of validity
        whose Te comes closest (:func:`closest_tp`); ``"ratio"``:
        ``Tp = te / ratio`` (``ratio = 0.9`` is the usual assumption for JONSWAP-like
        seas; the exact PM value is 0.857).
    ratio : float
        ``Te / Tp`` for ``method="ratio"`` [-].
    gamma : float, optional
        JONSWAP peak enhancement [-].
    normalisation : str
        See :func:`a_gamma`.
    tp_bounds : (float, float)
        Search interval of the moment method [s].

    Returns
    -------
    float
        Tp [s].
    """
    if method not in TP_FROM_TE_METHODS:
        raise InputError(f"allowed: {', '.join(TP_FROM_TE_METHODS)}", key="tp_method", value=method)
    te = check_positive("te", te)
    if method == "ratio":
        ratio = check_positive("ratio", ratio)
        return te / ratio
    if method == "moments-clipped":
        return closest_tp(te=te, hm0=hm0, kind=kind, gamma=gamma, normalisation=normalisation,
                          tp_bounds=tp_bounds)[0]
    return peak_period(
        kind=kind, hm0=hm0, te=te, gamma=gamma, normalisation=normalisation, tp_bounds=tp_bounds
    )
