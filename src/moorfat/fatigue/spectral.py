"""Spectral fatigue of a tension history: moments, narrow-band and Dirlik damage, and the
comparison of both with the rainflow count of the same record (the report's check).

Split from :mod:`moorfat.fatigue` (which re-exports every name); ``curve`` arguments are
any :data:`moorfat.fatigue.miner.CurveLike`, resolved by :func:`moorfat.fatigue.miner.endurance`.

References
----------
.. [1] Dirlik, T. (1985). Application of computers in fatigue analysis. PhD thesis,
   University of Warwick.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ..errors import InputError
from .miner import endurance, record_damage

__all__ = ["spectral_moments", "narrow_band_damage", "dirlik_damage", "spectral_damage", "spectral_comparison",
           "SPECTRAL_METHODS"]


def spectral_moments(frequency, psd, *, orders: Sequence[int] = (0, 1, 2, 4)) -> dict[int, float]:
    """Spectral moments ``m_k = int f**k S(f) df`` of a one-sided spectrum.

    Parameters
    ----------
    frequency : array_like
        Frequencies, increasing, shape (n_freq,) [Hz].
    psd : array_like
        One-sided power spectral density, shape (n_freq,) [unit**2 / Hz].
    orders : sequence of int
        Moment orders.

    Returns
    -------
    dict of int to float
        ``{k: m_k}`` [unit**2 * Hz**k].
    """
    f = np.asarray(frequency, dtype=float)
    s = np.asarray(psd, dtype=float)
    if f.shape != s.shape or f.ndim != 1 or f.size < 2:
        raise InputError("frequency and psd must be 1-D arrays of the same length", key="psd")
    if np.any(np.diff(f) <= 0) or np.any(s < 0):
        raise InputError("frequency must increase and psd be >= 0", key="psd")
    return {k: float(np.trapezoid(f**k * s, f)) for k in orders}


def _range_integral(pdf_z: Callable, *, scale: float, curve: Any, z_max: float) -> float:
    """``int p(S) / N(S) dS`` with ``S = scale * z`` and ``pdf_z`` the density of z."""
    z = np.linspace(0.0, z_max, 40001)[1:]
    nf = endurance(curve)(scale * z, None)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):  # N -> 0: not finite, judged by the callers
        return float(np.trapezoid(pdf_z(z) / nf, z))


def narrow_band_damage(frequency, psd, *, curve: Any, duration: float) -> float:
    """Narrow-band (Rayleigh) spectral fatigue damage.

    Cycles occur at the mean up-crossing rate ``nu0 = sqrt(m2 / m0)``; their *ranges*
    are twice Rayleigh amplitudes of scale ``sqrt(m0)``:
    ``D = nu0 T int p(S) / N(S) dS``; for ``N = a S^-m`` this is
    ``nu0 T (2 sqrt(2 m0))^m Gamma(1 + m/2) / a``.

    Parameters
    ----------
    frequency : array_like
        Frequencies, shape (n_freq,) [Hz].
    psd : array_like
        One-sided tension spectrum, shape (n_freq,) [N^2/Hz for a Component].
    curve : Component, SNCurve, str, pathlib.Path or callable
        Fatigue curve.
    duration : float
        Exposure time [s].

    Returns
    -------
    float
        Damage over ``duration`` [-].
    """
    mo = spectral_moments(frequency, psd, orders=(0, 2))
    nu0 = math.sqrt(mo[2] / mo[0])
    # z = S / (2 sqrt(m0)) is Rayleigh with unit scale: p(z) = z exp(-z^2 / 2)
    integral = _range_integral(lambda z: z * np.exp(-0.5 * z * z), scale=2.0 * math.sqrt(mo[0]), curve=curve,
                               z_max=40.0)
    return nu0 * duration * integral


def dirlik_damage(frequency, psd, *, curve: Any, duration: float) -> float:
    """Dirlik's broad-band spectral fatigue damage [1]_.

    Cycles occur at the peak rate ``nu_p = sqrt(m4 / m2)``; the rainflow *range*
    density is Dirlik's mixture of one exponential and two Rayleigh terms in
    ``Z = S / (2 sqrt(m0))``.

    Parameters
    ----------
    frequency : array_like
        Frequencies, shape (n_freq,) [Hz].
    psd : array_like
        One-sided tension spectrum, shape (n_freq,) [N^2/Hz for a Component].
    curve : Component, SNCurve, str, pathlib.Path or callable
        Fatigue curve.
    duration : float
        Exposure time [s].

    Returns
    -------
    float
        Damage over ``duration`` [-].
    """
    mo = spectral_moments(frequency, psd, orders=(0, 1, 2, 4))
    m0, m1, m2, m4 = mo[0], mo[1], mo[2], mo[4]
    gamma = m2 / math.sqrt(m0 * m4)
    xm = m1 / m0 * math.sqrt(m2 / m4)
    d1 = 2.0 * (xm - gamma**2) / (1.0 + gamma**2)
    r = (gamma - xm - d1**2) / (1.0 - gamma - d1 + d1**2)
    d2 = (1.0 - gamma - d1 + d1**2) / (1.0 - r)
    d3 = 1.0 - d1 - d2
    q = 1.25 * (gamma - d3 - d2 * r) / d1

    def pdf_z(z):
        return (d1 / q * np.exp(-z / q) + d2 * z / r**2 * np.exp(-0.5 * z * z / r**2) + d3 * z * np.exp(-0.5 * z * z))

    nu_p = math.sqrt(m4 / m2)
    integral = _range_integral(pdf_z, scale=2.0 * math.sqrt(m0), curve=curve, z_max=40.0 * max(1.0, q))
    return nu_p * duration * integral


#: Spectral damage methods by name.
SPECTRAL_METHODS: dict[str, Callable] = {"narrow_band": narrow_band_damage, "dirlik": dirlik_damage}


def spectral_damage(frequency, psd, *, curve: Any, duration: float,
                    method: str | Callable = "dirlik") -> float:
    """Spectral fatigue damage by named method (``"dirlik"``, ``"narrow_band"``) or callable.

    See :func:`narrow_band_damage` and :func:`dirlik_damage` for parameters.
    """
    if callable(method):
        return float(method(frequency, psd, curve=curve, duration=duration))
    if method not in SPECTRAL_METHODS:
        raise InputError(f"allowed: {sorted(SPECTRAL_METHODS)} or a callable", key="method", value=method)
    return SPECTRAL_METHODS[method](frequency, psd, curve=curve, duration=duration)


def spectral_comparison(tension, *, sample_rate: float, curve: Any, nperseg: int | None = None,
                        counter: str | Callable = "rainflow") -> dict[str, float]:
    """Rainflow damage of a record next to its narrow-band and Dirlik estimates.

    The one-sided tension spectrum is estimated with Welch's method (Hann window,
    mean removed); the spectral estimates therefore ignore the mean load.

    Parameters
    ----------
    tension : array_like
        Tension history, shape (n_time,) [N for a Component].
    sample_rate : float
        Sampling rate [Hz].
    curve : Component, SNCurve, str, pathlib.Path or callable
        Fatigue curve (must not depend on the mean load).
    nperseg : int, optional
        Welch segment length [samples]; default ``min(n_time, 4096)``.
    counter : str or callable
        Cycle counter for the time-domain damage.

    Returns
    -------
    dict
        ``rainflow``, ``narrow_band``, ``dirlik`` damages over the record [-] and the
        spectral bandwidth parameters ``irregularity`` (``m2 / sqrt(m0 m4)``) [-].
    """
    from scipy.signal import welch

    x = np.asarray(tension, dtype=float)
    duration = x.size / sample_rate
    f, psd = welch(x, fs=sample_rate, nperseg=min(x.size, nperseg or 4096), detrend="constant")
    mo = spectral_moments(f, psd)
    return {
        "rainflow": record_damage(x, curve=curve, counter=counter),
        "narrow_band": narrow_band_damage(f, psd, curve=curve, duration=duration),
        "dirlik": dirlik_damage(f, psd, curve=curve, duration=duration),
        "irregularity": mo[2] / math.sqrt(mo[0] * mo[4]),
    }
