"""One-sided wave spectra S(omega) and the period conversions of each shape.

All spectra are one-sided, in angular frequency: ``S(omega)`` [m^2 s/rad] on
``omega`` [rad/s], normalised so that ``m0 = int S d omega = Hm0^2 / 16``.

Spectral moments and characteristic periods (definitions as in DNV-RP-C205 (2010)
section 3.5):

* ``m_n = int omega^n S(omega) d omega``
* ``Hm0 = 4 sqrt(m0)``
* energy period ``Te = T_-1,0 = 2 pi m_-1 / m0`` (the study's "T_10")
* mean period ``T01 = T1 = 2 pi m0 / m1``
* zero-up-crossing period ``T02 = Tz = 2 pi sqrt(m0 / m2)``

Shapes
------
``"pierson-moskowitz"`` (= Bretschneider, = ISSC)
    DNV-RP-C205 (2010) section 3.5.5:
    ``S_PM = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega/omega_p)^-4)``.
``"jonswap"``
    DNV-RP-C205 (2010) section 3.5.5:
    ``S_J = A_gamma S_PM gamma^exp(-0.5 ((omega - omega_p)/(sigma omega_p))^2)``,
    ``A_gamma = 1 - 0.287 ln(gamma)``, ``sigma = 0.07`` for ``omega <= omega_p``,
    ``0.09`` above. Default peak enhancement (DNV-RP-C205 (2010) 3.5.5.5):
    ``gamma = 5`` for ``Tp/sqrt(Hs) <= 3.6``, ``exp(5.75 - 1.15 Tp/sqrt(Hs))`` for
    ``3.6 < Tp/sqrt(Hs) < 5``, ``1`` for ``Tp/sqrt(Hs) >= 5`` (Tp in s, Hs in m).
``"torsethaugen"``
    Two-peak (wind sea + swell) spectrum of DNV-RP-C205 (2010) section 3.5.7, the
    simplified form of Torsethaugen & Haver (2004) [2]_: the sum of two
    generalised-JONSWAP peaks ``S = sum_j E_j S_jn(omega T_pj / 2 pi)`` with
    ``E_j = H_j^2 T_pj / (16 * 2 pi)`` (the ``1/2 pi`` makes ``S`` a density per rad/s),
    ``S_jn = G0 A_gamma_j omega_n^-4 exp(-omega_n^-4) gamma_j^exp(-(omega_n - 1)^2 /
    (2 sigma^2))``, ``G0 = 3.26``, ``A_gamma = (1 + 1.1 (ln gamma)^1.19) / gamma``; the
    split between the peaks follows from ``Tf = 6.6 Hs^(1/3)`` (see
    :func:`torsethaugen_parameters`).
``"tabulated"``
    A user spectrum given as points ``(omega, S)``, interpolated linearly and zero
    outside its range, optionally rescaled to a given Hm0.

Normalisation
-------------
The standard's ``A_gamma`` (and Torsethaugen's rounded ``G0 = 3.26``) are closed-form
approximations: on the Douro range they miss ``m0 = Hm0^2/16`` by up to 0.3 % (JONSWAP)
and 3 % (Torsethaugen). By default (``normalisation="exact"``) moorfat computes
``A_gamma`` by integration and uses ``G0 = 4 / Gamma(3/4) = 3.2642``, so every wave
system holds exactly its ``H_j^2/16`` (as WAFO's ``torsethaugen`` does by default);
``normalisation="dnv"`` reproduces the printed closed forms.

References
----------
.. [1] DNV (2010). DNV-RP-C205 Environmental conditions and environmental loads,
   sections 3.5.1, 3.5.5 and 3.5.7.
.. [2] Torsethaugen, K. and Haver, S. (2004). Simplified double peak spectral model for
   ocean waves. Proc. 14th ISOPE Conference, Toulon, paper 2004-JSC-193.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, fields
from functools import lru_cache
from typing import Any

import numpy as np

from ..constants import G
from ..errors import InputError

logger = logging.getLogger(__name__)

SPECTRUM_KINDS = ("jonswap", "pierson-moskowitz", "torsethaugen", "tabulated")
_ALIASES = {
    "pm": "pierson-moskowitz",
    "bretschneider": "pierson-moskowitz",
    "issc": "pierson-moskowitz",
    "pierson_moskowitz": "pierson-moskowitz",
    "piersonmoskowitz": "pierson-moskowitz",
}
PERIOD_NAMES = ("tp", "te", "t01", "t02")

#: Default angular-frequency grid [rad/s], array of shape (5000,): 0.01 to 10 rad/s, holds
#: m0 within 0.5 % for Tp from 5 s to 30 s (tested).
DEFAULT_OMEGA = np.linspace(0.01, 10.0, 5000)

# Torsethaugen constants, DNV-RP-C205 (2010) 3.5.7 / Torsethaugen & Haver (2004)
_AF = 6.6  # s m^-1/3, Tf = af Hs^(1/3)
_AE = 2.0  # s m^-1/2, Tl = ae Hs^(1/2)
_TU = 25.0  # s, upper limit of Tp for swell
_KG = 35.0
_G0_TORSETHAUGEN = 3.26  # as printed in DNV-RP-C205 (2010) 3.5.7
_G0_EXACT = 4.0 / math.gamma(0.75)  # = 3.2642: int G0 x^-4 exp(-x^-4) dx = 1 exactly

# Log grid for the moments, in units of the peak frequency (see spectral_moments).
_MOMENT_GRID = np.geomspace(1e-5, 2e2, 2401)


def normalise_kind(kind: str) -> str:
    """Return the canonical spectrum kind name for ``kind`` (case and aliases)."""
    k = str(kind).strip().lower()
    k = _ALIASES.get(k, k)
    if k not in SPECTRUM_KINDS:
        raise InputError(
            f"unknown spectrum kind; allowed: {', '.join(SPECTRUM_KINDS)} (or pm, bretschneider)",
            key="kind",
            value=kind,
        )
    return k


def jonswap_gamma(*, hs: float, tp: float) -> float:
    """Recommended JONSWAP peak-enhancement factor of DNV-RP-C205 (2010) 3.5.5.5.

    Parameters
    ----------
    hs : float
        Significant wave height [m].
    tp : float
        Peak period [s].

    Returns
    -------
    float
        ``gamma`` [-]: 5 for ``Tp/sqrt(Hs) <= 3.6``, ``exp(5.75 - 1.15 Tp/sqrt(Hs))``
        between 3.6 and 5, 1 for ``Tp/sqrt(Hs) >= 5``.
    """
    x = tp / math.sqrt(hs)
    if x <= 3.6:
        return 5.0
    if x >= 5.0:
        return 1.0
    return float(math.exp(5.75 - 1.15 * x))


def _check_positive(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError("must be a positive finite number", key=name, value=value) from None
    if not (math.isfinite(v) and v > 0):
        raise InputError("must be a positive finite number", key=name, value=value)
    return v


def _pm_shape(omega: np.ndarray, omega_p: float) -> np.ndarray:
    """PM spectrum for Hs = 1 m [m^2 s/rad] (DNV-RP-C205 (2010) section 3.5.5)."""
    out = np.zeros_like(omega)
    pos = omega > 0
    w = omega[pos]
    x = (w / omega_p) ** -4
    out[pos] = 5.0 / 16.0 * omega_p**4 * w**-5 * np.exp(-1.25 * x)
    return out


def _jonswap(omega: np.ndarray, hs: float, tp: float, gamma: float, normalisation: str) -> np.ndarray:
    omega_p = 2 * math.pi / tp
    base = hs * hs * _pm_shape(omega, omega_p)
    if gamma == 1.0:
        return base
    amp = a_gamma(kind="jonswap", gamma=gamma, normalisation=normalisation)
    return amp * base * _peak_factor(omega / omega_p, gamma)


@dataclass(frozen=True)
class TorsethaugenPeak:
    """One peak (wave system) of the Torsethaugen spectrum.

    Attributes
    ----------
    hs : float
        Significant wave height of the wave system [m].
    tp : float
        Peak period of the wave system [s].
    gamma : float
        Peak enhancement factor [-] (1 for the secondary system).
    """

    hs: float
    tp: float
    gamma: float


def torsethaugen_parameters(*, hs: float, tp: float, g: float = G) -> tuple[TorsethaugenPeak, TorsethaugenPeak]:
    """Partition of a sea state into the two Torsethaugen wave systems.

    DNV-RP-C205 (2010) section 3.5.7, with the constants of Torsethaugen & Haver (2004)
    Table 1 (``af = 6.6 s m^-1/3``, ``ae = 2.0 s m^-1/2``, ``au = 25 s``, ``a10 = 0.7``,
    ``a1 = 0.5``, ``kg = 35``, ``b1 = 2.0 s``, ``a20 = 0.6``, ``a2 = 0.3``, ``a3 = 6``):

    ``Tf = af Hs^(1/3)`` (peak period of a fully developed wind sea), ``Tl = ae Hs^(1/2)``,
    ``Tu = au``.

    * Wind dominated (``Tp <= Tf``): ``eps_l = min(1, (Tf - Tp)/(Tf - Tl))``,
      ``r_pw = a10 + (1 - a10) exp(-(eps_l / a1)^2)``; primary ``H1 = r_pw Hs``,
      ``T1 = Tp``, ``gamma1 = kg (2 pi H1 / (g Tp^2))^(6/7)``; secondary (swell)
      ``H2 = sqrt(1 - r_pw^2) Hs``, ``T2 = Tf + b1``.
    * Swell dominated (``Tp > Tf``): ``eps_u = min(1, (Tp - Tf)/(Tu - Tf))``,
      ``r_ps = a20 + (1 - a20) exp(-(eps_u / a2)^2)``; primary ``H1 = r_ps Hs``,
      ``T1 = Tp``, ``gamma1 = kg (2 pi Hs / (g Tf^2))^(6/7) (1 + a3 eps_u)``; secondary
      (wind sea) ``H2 = sqrt(1 - r_ps^2) Hs``, ``T2 = af H2^(1/3)``.

    The secondary system has ``gamma2 = 1``. moorfat keeps ``gamma1 >= 1``: the fitted
    expression falls below 1 for low wind seas near ``Tf`` (e.g. Hs = 0.75 m, Tp = 6 s
    gives 0.86), where ``(ln gamma)^1.19`` of the normalisation is undefined.

    Parameters
    ----------
    hs : float
        Significant wave height [m].
    tp : float
        Peak period of the spectrum (of the primary system) [s].
    g : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    (TorsethaugenPeak, TorsethaugenPeak)
        Primary system (peak at ``tp``) and secondary system.
    """
    tf = _AF * hs ** (1.0 / 3.0)
    tl = _AE * math.sqrt(hs)
    if tp <= tf:
        eps_l = min(1.0, (tf - tp) / (tf - tl)) if tf > tl else 1.0
        r = 0.7 + 0.3 * math.exp(-((eps_l / 0.5) ** 2))
        h1 = r * hs
        g1 = _KG * (2 * math.pi / g * h1 / tp**2) ** (6.0 / 7.0)
        h2 = math.sqrt(max(1.0 - r * r, 0.0)) * hs
        t2 = tf + 2.0
    else:
        eps_u = min(1.0, (tp - tf) / (_TU - tf)) if _TU > tf else 1.0
        r = 0.6 + 0.4 * math.exp(-((eps_u / 0.3) ** 2))
        h1 = r * hs
        gamma_f = _KG * (2 * math.pi / g * hs / tf**2) ** (6.0 / 7.0)
        g1 = gamma_f * (1.0 + 6.0 * eps_u)
        h2 = math.sqrt(max(1.0 - r * r, 0.0)) * hs
        t2 = _AF * h2 ** (1.0 / 3.0) if h2 > 0 else tf
    return TorsethaugenPeak(h1, tp, max(g1, 1.0)), TorsethaugenPeak(h2, t2, 1.0)


# ----------------------------------------------------------------- normalisation
# Dimensionless grid x = omega / omega_p for the exact normalisation integrals.
_X = np.concatenate([np.geomspace(0.05, 0.6, 400, endpoint=False), np.linspace(0.6, 2.0, 4001),
                     np.geomspace(2.0, 2000.0, 3000)[1:]])


def _peak_factor(x: np.ndarray, gamma: float) -> np.ndarray:
    sigma = np.where(x <= 1.0, 0.07, 0.09)
    return gamma ** np.exp(-((x - 1.0) ** 2) / (2 * sigma**2))


@lru_cache(maxsize=4096)
def _a_gamma_exact(family: str, gamma: float) -> float:
    """Exact normalising factor A_gamma: ``int S dw = Hs^2/16`` with the peak factor."""
    if gamma == 1.0:
        return 1.0
    x = _X
    if family == "jonswap":
        base = 5.0 / 16.0 * x**-5 * np.exp(-1.25 * x**-4)
        tail = 0.0  # x^-5 beyond x = 2000 is negligible
    else:
        base = _G0_EXACT * x**-4 * np.exp(-(x**-4))
        tail = _G0_EXACT / (3.0 * x[-1] ** 3)  # int of G0 x^-4 beyond the grid
    plain = np.trapezoid(base, x) + tail
    peaked = np.trapezoid(base * _peak_factor(x, gamma), x) + tail
    return float(plain / peaked)


def a_gamma(*, kind: str, gamma: float, normalisation: str = "exact") -> float:
    """Normalising factor A_gamma of a peak-enhanced spectrum.

    Parameters
    ----------
    kind : str
        ``"jonswap"`` or ``"torsethaugen"``.
    gamma : float
        Peak enhancement factor [-].
    normalisation : str
        ``"exact"`` (default): computed by integration so that each wave system holds
        exactly ``H^2/16``; ``"dnv"``: the closed-form approximations of DNV-RP-C205
        (2010), ``1 - 0.287 ln(gamma)`` (JONSWAP, section 3.5.5) and
        ``(1 + 1.1 (ln gamma)^1.19) / gamma`` (Torsethaugen, 3.5.7). The closed forms
        miss m0 by up to about 0.5 % (JONSWAP) and 3 % (Torsethaugen) on the Douro range.

    Returns
    -------
    float
        ``A_gamma`` [-].
    """
    kind = normalise_kind(kind)
    if normalisation == "exact":
        return _a_gamma_exact("jonswap" if kind in ("jonswap", "pierson-moskowitz") else "torsethaugen", float(gamma))
    if normalisation != "dnv":
        raise InputError("allowed: exact, dnv", key="normalisation", value=normalisation)
    if kind == "torsethaugen":
        return (1.0 + 1.1 * math.log(gamma) ** 1.19) / gamma
    return 1.0 - 0.287 * math.log(gamma)


def _torsethaugen_peak(omega: np.ndarray, peak: TorsethaugenPeak, normalisation: str) -> np.ndarray:
    if peak.hs <= 0:
        return np.zeros_like(omega)
    wn = omega * peak.tp / (2 * math.pi)
    out = np.zeros_like(omega)
    pos = wn > 0
    x = wn[pos]
    shape = x**-4 * np.exp(-(x**-4))
    energy = peak.hs**2 * peak.tp / (16.0 * 2 * math.pi)
    g0 = _G0_EXACT if normalisation == "exact" else _G0_TORSETHAUGEN
    amp = energy * g0 * a_gamma(kind="torsethaugen", gamma=peak.gamma, normalisation=normalisation)
    out[pos] = amp * shape * (_peak_factor(x, peak.gamma) if peak.gamma != 1.0 else 1.0)
    return out


def _torsethaugen(omega: np.ndarray, hs: float, tp: float, normalisation: str) -> np.ndarray:
    p1, p2 = torsethaugen_parameters(hs=hs, tp=tp)
    return _torsethaugen_peak(omega, p1, normalisation) + _torsethaugen_peak(omega, p2, normalisation)


def _tabulated(omega: np.ndarray, table, hm0: float | None) -> np.ndarray:
    if table is None:
        raise InputError("kind 'tabulated' needs table=(omega, S) arrays", key="table")
    try:
        w_tab, s_tab = (np.array(a, dtype=float) for a in table)
    except (TypeError, ValueError):
        raise InputError("table must be a pair of numeric arrays (omega, S)", key="table") from None
    if w_tab.ndim != 1 or w_tab.shape != s_tab.shape or len(w_tab) < 2:
        raise InputError("table must be two 1-D arrays (omega, S) of the same length >= 2", key="table")
    bad = np.nonzero(~(np.isfinite(w_tab) & np.isfinite(s_tab)))[0]
    if len(bad):
        i = int(bad[0])
        raise InputError("table values must be finite", key=f"table row {i}", value=(float(w_tab[i]), float(s_tab[i])))
    steps = np.nonzero(np.diff(w_tab) <= 0)[0]
    if len(steps) or w_tab[0] < 0:
        i = int(steps[0]) + 1 if len(steps) else 0
        raise InputError("table omega must be >= 0 and strictly increasing", key=f"table omega[{i}]", value=float(w_tab[i]))
    neg = np.nonzero(s_tab < 0)[0]
    if len(neg):
        i = int(neg[0])
        raise InputError("table S must be >= 0", key=f"table S[{i}] (omega = {w_tab[i]:g} rad/s)", value=float(s_tab[i]))
    out = np.interp(omega, w_tab, s_tab, left=0.0, right=0.0)
    if hm0 is not None:
        m0 = float(np.trapezoid(s_tab, w_tab))
        if not m0 > 0:
            raise InputError("tabulated spectrum has zero energy; cannot rescale to hm0", key="table")
        out = out * (hm0**2 / 16.0) / m0
    return out


def _shape(omega: np.ndarray, kind: str, hm0: float, tp: float, gamma: float | None, normalisation: str) -> np.ndarray:
    if kind == "pierson-moskowitz":
        return hm0 * hm0 * _pm_shape(omega, 2 * math.pi / tp)
    if kind == "jonswap":
        g = jonswap_gamma(hs=hm0, tp=tp) if gamma is None else gamma
        return _jonswap(omega, hm0, tp, g, normalisation)
    return _torsethaugen(omega, hm0, tp, normalisation)


_NORMALISATIONS = ("exact", "dnv")


def _check_common(kind: str, hm0, gamma, normalisation: str) -> tuple[str, float, float | None]:
    kind = normalise_kind(kind)
    if kind == "tabulated":
        raise InputError("this function needs an analytic shape, not a tabulated spectrum", key="kind", value=kind)
    if normalisation not in _NORMALISATIONS:
        raise InputError(f"allowed: {', '.join(_NORMALISATIONS)}", key="normalisation", value=normalisation)
    hm0 = _check_positive("hm0", hm0)
    if gamma is not None:
        if kind != "jonswap":
            raise InputError("gamma is only a parameter of the jonswap spectrum", key="gamma", value=gamma)
        gamma = _check_positive("gamma", gamma)
        if gamma < 1:
            raise InputError("JONSWAP gamma must be >= 1", key="gamma", value=gamma)
    return kind, hm0, gamma


def spectral_moments(
    *,
    kind: str,
    hm0: float,
    tp: float,
    gamma: float | None = None,
    normalisation: str = "exact",
    orders: tuple[int, ...] = (-1, 0, 1, 2),
) -> dict[int, float]:
    """Spectral moments of an analytic shape, integrated to convergence.

    The integral runs on a logarithmic grid from ``1e-5`` to ``200`` times the peak
    frequency (2401 points; the secondary Torsethaugen peak may lie below the primary
    one), plus the analytic integral of the power-law tail ``S ~ omega^-p`` beyond it
    (``p = 5`` for PM and JONSWAP, 4 for Torsethaugen, whose ``m2`` would otherwise lose
    about 1 %).

    Parameters
    ----------
    kind : str
        ``"jonswap"``, ``"pierson-moskowitz"`` or ``"torsethaugen"``.
    hm0 : float
        Significant wave height [m].
    tp : float
        Peak period [s].
    gamma : float, optional
        JONSWAP peak enhancement [-] (default DNV-RP-C205 (2010) 3.5.5.5).
    normalisation : str
        ``"exact"`` or ``"dnv"``, see :func:`a_gamma`.
    orders : tuple of int
        Moment orders ``n``.

    Returns
    -------
    dict
        ``{n: m_n}`` [m^2 (rad/s)^n].
    """
    kind, hm0, gamma = _check_common(kind, hm0, gamma, normalisation)
    tp = _check_positive("tp", tp)
    omega = _MOMENT_GRID * (2 * math.pi / tp)
    s = _shape(omega, kind, hm0, tp, gamma, normalisation)
    # power-law tail beyond the grid, S ~ omega^-p (p = 5 for PM/JONSWAP, 4 for
    # Torsethaugen): int_we^inf omega^n S = we^(n+1) S(we) / (p - n - 1)
    p = -math.log(s[-1] / s[-2]) / math.log(omega[-1] / omega[-2]) if s[-1] > 0 and s[-2] > 0 else np.inf
    out = {}
    for n in orders:
        m = float(np.trapezoid(omega ** float(n) * s, omega))
        if np.isfinite(p) and p > n + 1:
            m += float(omega[-1] ** (n + 1) * s[-1] / (p - n - 1))
        out[int(n)] = m
    return out


def moments_on_grid(omega, s, orders: tuple[int, ...] = (-1, 0, 1, 2)) -> dict[int, float]:
    """Spectral moments of a sampled spectrum by the trapezoidal rule.

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], array of shape (n,), increasing.
    s : array_like
        Spectral density [m^2 s/rad], array of shape (n,); points with ``S = 0`` (and
        ``omega = 0``) contribute nothing, so negative orders stay finite.
    orders : tuple of int
        Moment orders.

    Returns
    -------
    dict
        ``{n: m_n}`` [m^2 (rad/s)^n].
    """
    w = np.asarray(omega, dtype=float)
    s = np.asarray(s, dtype=float)
    out = {}
    for n in orders:
        with np.errstate(divide="ignore", invalid="ignore"):
            integrand = np.where(s > 0, w ** float(n) * s, 0.0)
        out[int(n)] = float(np.trapezoid(integrand, w))
    return out


def periods_from_moments(moments: dict[int, float]) -> dict[str, float]:
    """Hm0 and characteristic periods from spectral moments (DNV-RP-C205 (2010) 3.5).

    Parameters
    ----------
    moments : dict
        ``{n: m_n}`` with at least orders -1, 0, 1 and 2.

    Returns
    -------
    dict
        ``hm0 = 4 sqrt(m0)`` [m], ``te = 2 pi m_-1/m0``, ``t01 = 2 pi m0/m1``,
        ``t02 = 2 pi sqrt(m0/m2)`` [s].
    """
    m0 = moments[0]
    if not m0 > 0:
        raise InputError("spectrum has no energy (m0 <= 0)", key="m0", value=m0)
    return {
        "hm0": 4.0 * math.sqrt(m0),
        "te": 2 * math.pi * moments[-1] / m0,
        "t01": 2 * math.pi * m0 / moments[1],
        "t02": 2 * math.pi * math.sqrt(m0 / moments[2]),
    }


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
    value = _check_positive(name, value)
    kind, hm0, gamma = _check_common(kind, hm0, gamma, normalisation)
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
    miss = np.array([abs(te_of(t) - te) for t in grid])
    i = int(np.argmin(miss))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    best_tp, best_miss = float(grid[i]), float(miss[i])
    if hi > lo:
        res = minimize_scalar(lambda t: abs(te_of(t) - te), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-6})
        if res.fun < best_miss:
            best_tp, best_miss = float(res.x), float(res.fun)
    return best_tp, float(te_of(best_tp))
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
    te = _check_positive("te", te)
    if method == "ratio":
        ratio = _check_positive("ratio", ratio)
        return te / ratio
    if method == "moments-clipped":
        return closest_tp(te=te, hm0=hm0, kind=kind, gamma=gamma, normalisation=normalisation,
                          tp_bounds=tp_bounds)[0]
    return peak_period(
        kind=kind, hm0=hm0, te=te, gamma=gamma, normalisation=normalisation, tp_bounds=tp_bounds
    )


def spectral_density(
    omega,
    *,
    kind: str,
    hm0: float | None,
    tp: float | None = None,
    te: float | None = None,
    t02: float | None = None,
    t01: float | None = None,
    gamma: float | None = None,
    table=None,
    normalisation: str = "exact",
) -> np.ndarray:
    """One-sided wave spectrum S(omega) on a given angular-frequency grid.

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], any shape (not modified).
    kind : str
        ``"jonswap"``, ``"pierson-moskowitz"`` (aliases ``"pm"``, ``"bretschneider"``),
        ``"torsethaugen"`` or ``"tabulated"`` (formulas and sources in the module
        docstring: DNV-RP-C205 (2010) 3.5.5 and 3.5.7).
    hm0 : float or None
        Spectral significant wave height ``4 sqrt(m0)`` [m]. For ``"tabulated"``, ``None``
        keeps the table's own level.
    tp, te, t02, t01 : float, optional
        Exactly one period [s] for the analytic shapes: peak period, energy period
        ``T_-1,0``, zero-crossing period ``T_02`` or mean period ``T_01``. Te, T01 and T02
        are converted to Tp exactly from the shape's own moments (:func:`peak_period`);
        for the fixed-ratio Te conversion call :func:`tp_from_te` first and pass ``tp``.
    gamma : float, optional
        JONSWAP peak enhancement factor [-]; default from Tp/sqrt(Hs), DNV-RP-C205
        (2010) 3.5.5.5. Not allowed for the other shapes (Pierson-Moskowitz is gamma = 1;
        Torsethaugen computes its own).
    table : (array_like, array_like), optional
        For ``kind="tabulated"``: ``(omega_tab [rad/s], S_tab [m^2 s/rad])``, each of
        shape (n_tab,), omega strictly increasing; interpolated linearly, 0 outside.
    normalisation : str
        ``"exact"`` (default; m0 = Hm0^2/16 exactly) or ``"dnv"`` (the standard's
        closed-form A_gamma), see :func:`a_gamma`.

    Returns
    -------
    numpy.ndarray
        ``S(omega)`` [m^2 s/rad], same shape as ``omega``; 0 where ``omega <= 0``.

    Raises
    ------
    InputError
        For an unknown kind, a missing or duplicated period, non-positive values.
    """
    k = normalise_kind(kind)
    w = np.array(omega, dtype=float, copy=True)
    if k == "tabulated":
        if any(p is not None for p in (tp, te, t01, t02, gamma)):
            raise InputError("a tabulated spectrum takes no period or gamma", key="kind", value=kind)
        if hm0 is not None:
            hm0 = _check_positive("hm0", hm0)
        return _tabulated(w, table, hm0)
    if table is not None:
        raise InputError("table is only used with kind='tabulated'", key="table")
    k, hm0, gamma = _check_common(k, hm0, gamma, normalisation)
    periods = {n: v for n, v in (("tp", tp), ("te", te), ("t01", t01), ("t02", t02)) if v is not None}
    if len(periods) != 1:
        raise InputError("give exactly one of tp, te, t01, t02", key="period", value=sorted(periods) or None)
    if tp is None:
        tp = peak_period(kind=k, hm0=hm0, te=te, t01=t01, t02=t02, gamma=gamma, normalisation=normalisation)
    tp = _check_positive("tp", tp)
    return _shape(w, k, hm0, tp, gamma, normalisation)


# ------------------------------------------------------------------- sea state
_PERIOD_FIELDS = ("tp", "te", "t02", "t01")


@dataclass(frozen=True)
class SeaState:
    """One irregular sea state: the waves of a record, or a cell of a site.

    The one sea-state type of moorfat: the ``[waves]`` table of an irregular sea
    (``kind = "irregular"``) and the sea states of a scatter table
    (:func:`moorfat.waves.scatter.sea_states`) are both this. The dataclass defaults are
    the defaults of that table (``spectrum = "jonswap"``, ``seed = 1``, the 0.1-3.0 rad/s
    synthesis band), read nowhere else. The significant wave height is ``hs`` here as in
    the configuration files (``waves.hs``); the case and scatter tables keep their
    ``hm0`` columns.

    Parameters
    ----------
    hs : float
        Spectral significant wave height Hm0 = 4 sqrt(m0) [m].
    tp, te, t02, t01 : float or None
        Exactly one: peak, energy (T_-1,0), zero-crossing or mean period [s].
    spectrum : str
        Shape: ``jonswap`` (default), ``pierson-moskowitz`` or ``torsethaugen`` (see
        :func:`spectral_density`).
    gamma : float or None
        JONSWAP peak enhancement [-] (None: DNV-RP-C205 default from Tp/sqrt(Hs)).
    seed : int
        Random seed of the phases of a record.
    random_amplitudes : bool
        Rayleigh-distributed amplitudes instead of deterministic ones.
    omega_min, omega_max : float
        Synthesis band of a record [rad/s].
    normalisation : str
        ``"exact"`` (default) or ``"dnv"`` (see the module docstring).
    tp_method : str
        How ``tp`` was obtained: ``"given"``, ``"moments"``, ``"moments-clipped"`` or
        ``"ratio"`` (a scatter cell's Te -> Tp choice, recorded in every result; not an
        input of a record).
    te_target : float or None
        The energy period ``tp`` was converted from [s] (a Te table's bin value; not an
        input of a record).
    """

    hs: float
    tp: float | None = None
    te: float | None = None
    t02: float | None = None
    t01: float | None = None
    spectrum: str = "jonswap"
    gamma: float | None = None
    seed: int = 1
    random_amplitudes: bool = False
    omega_min: float = 0.1
    omega_max: float = 3.0
    normalisation: str = "exact"
    tp_method: str = field(default="given", compare=False)
    te_target: float | None = field(default=None, compare=False)
    kind: str = field(default="irregular", init=False)

    @classmethod
    def from_te(cls, *, hs: float, te: float, spectrum: str = "jonswap", tp_method: str = "moments",
                ratio: float = TE_OVER_TP_RATIO, gamma: float | None = None, normalisation: str = "exact",
                tp_bounds: tuple[float, float] = (1.0, 30.0)) -> "SeaState":
        """Sea state of Hm0 ``hs`` [m] and energy period ``te`` [s], Tp by :func:`tp_from_te` (method recorded).

        ``te`` is kept as :attr:`te_target` (the asked value); :meth:`periods` gives the
        one the shape reaches at that Tp.
        """
        tp = tp_from_te(te=te, hm0=hs, kind=spectrum, method=tp_method, ratio=ratio, gamma=gamma,
                        normalisation=normalisation, tp_bounds=tp_bounds)
        return cls(hs=float(hs), tp=float(tp), spectrum=spectrum, gamma=gamma, normalisation=normalisation,
                   tp_method=tp_method, te_target=float(te))

    @property
    def period_name(self) -> str | None:
        """Which period defines the state (``tp``, ``te``, ``t02`` or ``t01``); ``None`` unless exactly one."""
        given = [p for p in _PERIOD_FIELDS if getattr(self, p) is not None]
        return given[0] if len(given) == 1 else None

    def _period(self) -> dict[str, float]:
        name = self.period_name
        if name is None:
            raise InputError("give exactly one of tp, te, t02, t01", key="waves",
                             value=[p for p in _PERIOD_FIELDS if getattr(self, p) is not None] or None,
                             rule="exclusive")
        return {name: float(getattr(self, name))}

    def density(self, omega) -> np.ndarray:
        """``S(omega)`` [m^2 s/rad] on ``omega`` [rad/s] (same shape).

        Raises
        ------
        InputError
            A value the shape does not take, named by its ``[waves]`` key (``waves.hs``,
            ``waves.tp``, ``waves.gamma``, ``waves.spectrum``).
        """
        try:
            return spectral_density(omega, kind=self.spectrum, hm0=float(self.hs), gamma=self.gamma,
                                    normalisation=self.normalisation, **self._period())
        except InputError as exc:
            key = {"hm0": "hs", "gamma": "gamma", "normalisation": "normalisation",
                   **{p: p for p in _PERIOD_FIELDS}}.get(exc.key or "", "spectrum")
            raise InputError(exc.reason, key=f"waves.{key}", value=getattr(self, key, exc.value),
                             rule=exc.rule or "spectrum") from None

    @property
    def peak_period(self) -> float:
        """Tp [s]: ``tp`` when given, else from the defining period by the shape's moments."""
        if self.tp is not None:
            return float(self.tp)
        return peak_period(kind=self.spectrum, hm0=float(self.hs), gamma=self.gamma, normalisation=self.normalisation,
                           **self._period())

    def periods(self) -> dict[str, float]:
        """The shape's own ``te``, ``t01``, ``t02`` (and ``tp``) [s]."""
        return spectrum_periods(kind=self.spectrum, hm0=float(self.hs), tp=self.peak_period, gamma=self.gamma,
                                normalisation=self.normalisation)

    def to_section(self) -> dict[str, Any]:
        """The ``[waves]`` table of a record: ``kind``, every input written out, ``None`` fields left out.

        ``tp_method`` and ``te_target`` describe where the state came from, not the
        record, and ``normalisation`` is written only when it is not the default.
        """
        out: dict[str, Any] = {"kind": "irregular"}
        for f in fields(self):
            if f.name in ("kind", "tp_method", "te_target", "normalisation"):
                continue
            v = getattr(self, f.name)
            if v is not None:
                out[f.name] = v
        if self.normalisation != "exact":
            out["normalisation"] = self.normalisation
        return out

    def to_dict(self) -> dict[str, Any]:
        """Plain data: the ``[waves]`` table and where the state came from (``tp_method``, ``te_target``)."""
        return {**self.to_section(), "tp_method": self.tp_method, "te_target": self.te_target}


def plot_spectrum(omega, s, *, ax=None, label: str | None = None, **kwargs):
    """Plot a spectrum S(omega).

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], shape (n,).
    s : array_like
        Spectral density [m^2 s/rad], shape (n,).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure's if None).
    label : str, optional
        Legend label.
    **kwargs
        Passed to ``ax.plot``.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    ax.plot(np.asarray(omega), np.asarray(s), label=label, **kwargs)
    ax.set_xlabel("angular frequency omega [rad/s]")
    ax.set_ylabel("S(omega) [m^2 s/rad]")
    if label:
        ax.legend()
    return ax
