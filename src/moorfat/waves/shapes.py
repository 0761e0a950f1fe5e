"""The analytic wave spectrum shapes, their normalisation and spectral moments.

All spectra are one-sided, in angular frequency: ``S(omega)`` [m^2 s/rad] on
``omega`` [rad/s], normalised so that ``m0 = int S d omega = Hm0^2 / 16``. The shapes are given by Hm0 and
the peak period Tp here; the conversions from Te, T01 or T02 to Tp are
:mod:`moorfat.waves.periods`, the density on a grid for any of these periods and the sea
state :mod:`moorfat.waves.spectra`.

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

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..constants import G
from ..errors import InputError

__all__ = ["SPECTRUM_KINDS", "PERIOD_NAMES", "DEFAULT_OMEGA", "NORMALISATIONS", "normalise_kind", "jonswap_gamma",
           "TorsethaugenPeak", "torsethaugen_parameters", "a_gamma", "check_positive", "check_shape", "shape_density",
           "tabulated_density", "spectral_moments", "moments_on_grid", "periods_from_moments"]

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


def check_positive(name: str, value) -> float:
    """``value`` as a positive finite float; else an InputError naming ``name``."""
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


def tabulated_density(omega: np.ndarray, table, hm0: float | None) -> np.ndarray:
    """A user spectrum ``table = (omega_tab, S_tab)`` interpolated on ``omega`` [rad/s] (0 outside),
    rescaled to ``hm0`` [m] when given; InputError naming the row at fault."""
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


def shape_density(omega: np.ndarray, kind: str, hm0: float, tp: float, gamma: float | None,
                  normalisation: str) -> np.ndarray:
    """``S(omega)`` [m^2 s/rad] of an analytic shape on ``omega`` [rad/s] (arguments checked by :func:`check_shape`)."""
    if kind == "pierson-moskowitz":
        return hm0 * hm0 * _pm_shape(omega, 2 * math.pi / tp)
    if kind == "jonswap":
        g = jonswap_gamma(hs=hm0, tp=tp) if gamma is None else gamma
        return _jonswap(omega, hm0, tp, g, normalisation)
    return _torsethaugen(omega, hm0, tp, normalisation)


#: Normalisations of the peak-enhanced shapes (see :func:`a_gamma`).
NORMALISATIONS = ("exact", "dnv")


def check_shape(kind: str, hm0, gamma, normalisation: str) -> tuple[str, float, float | None]:
    """Check the arguments of an analytic shape: ``(kind, hm0, gamma)`` normalised, or an InputError naming the key."""
    kind = normalise_kind(kind)
    if kind == "tabulated":
        raise InputError("this function needs an analytic shape, not a tabulated spectrum", key="kind", value=kind)
    if normalisation not in NORMALISATIONS:
        raise InputError(f"allowed: {', '.join(NORMALISATIONS)}", key="normalisation", value=normalisation)
    hm0 = check_positive("hm0", hm0)
    if gamma is not None:
        if kind != "jonswap":
            raise InputError("gamma is only a parameter of the jonswap spectrum", key="gamma", value=gamma)
        gamma = check_positive("gamma", gamma)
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
    kind, hm0, gamma = check_shape(kind, hm0, gamma, normalisation)
    tp = check_positive("tp", tp)
    omega = _MOMENT_GRID * (2 * math.pi / tp)
    s = shape_density(omega, kind, hm0, tp, gamma, normalisation)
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
