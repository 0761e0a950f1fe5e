"""The wave resource: the linear dispersion relation, group velocity, wave power and the
annual available energy of a site.

Plain functions on arrays and on the :class:`~moorfat.waves.table.ScatterTable` of a
site. The dispersion relation here is the one solver
of the package: :mod:`moorfat.hydro.mesh` sizes the BEM panels with it.

References
----------
.. [1] IEC TS 62600-101:2015, Marine energy - Wave, tidal and other water current
   converters - Part 101: Wave energy resource assessment and characterization
   (omnidirectional wave power ``J = rho g sum S_i c_g,i df_i`` from the variance
   density spectrum and the linear group velocity at the site depth; in deep water
   ``J = rho g^2 Hm0^2 Te / (64 pi)``).
.. [2] DNV (2010). DNV-RP-C205 Environmental conditions and environmental loads,
   section 3.2 (linear wave theory: dispersion relation ``omega^2 = g k tanh(k h)``,
   group velocity).
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import G, RHO, SECONDS_PER_YEAR
from ..errors import InputError
from .spectra import moments_on_grid, normalise_kind, peak_period, spectral_density, spectrum_periods, tp_from_te
from .table import ScatterTable, SeaStateCell

__all__ = ["wavenumber", "group_velocity", "wave_power_deep", "wave_power_spectrum", "wave_power",
           "sea_state_power", "energy_period", "annual_energy", "energy_per_cell"]


def wavenumber(omega, *, depth: float | None = None, g: float = G) -> np.ndarray:
    """Wave number from the linear dispersion relation ``omega^2 = g k tanh(k h)``.

    Linear wave theory, DNV-RP-C205 (2010) section 3.2. Each frequency is solved on its
    own by Newton iterations (:func:`_dispersion_root`) from the larger of the deep-water
    ``omega^2 / g`` and the shallow-water ``omega / sqrt(g h)``, which lies at or above the
    root, so the iterates fall to it monotonically; ``depth=None`` (or ``inf``) gives deep
    water ``omega^2 / g``. The result of one frequency does not depend on the others in
    the array (the BEM's panel size is computed from one of them).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], any shape, >= 0 (``k = 0`` at 0; NaN for a negative
        or non-finite frequency).
    depth : float, optional
        Water depth ``h`` [m], > 0.
    g : float
        Gravity [m/s^2].

    Returns
    -------
    numpy.ndarray
        ``k`` [rad/m], same shape as ``omega``.
    """
    w = np.asarray(omega, dtype=float)
    if depth is None or np.isinf(depth):
        return w**2 / g
    h = float(depth)
    if not h > 0:
        raise InputError("depth must be positive [m]", key="depth", value=depth)
    g = float(g)
    return np.array([_dispersion_root(x, h, g) for x in w.ravel().tolist()], dtype=float).reshape(w.shape)


def _dispersion_root(omega: float, depth: float, g: float) -> float:
    """``k`` [rad/m] of ``omega^2 = g k tanh(k h)`` for one frequency [rad/s] and a finite depth [m]."""
    if not (math.isfinite(omega) and omega >= 0.0):
        return math.nan
    if omega == 0.0:
        return 0.0
    k = max(omega * omega / g, omega / math.sqrt(g * depth))
    for _ in range(100):
        th = math.tanh(k * depth)
        f = g * k * th - omega * omega
        df = g * th + g * k * depth * (1 - th * th)
        dk = f / df
        k -= dk
        if abs(dk) < 1e-14 * k:
            break
    return k


def group_velocity(omega, *, depth: float | None = None, g: float = G) -> np.ndarray:
    """Linear group velocity ``c_g = (omega / k) / 2 (1 + 2 k h / sinh(2 k h))`` [m/s].

    Linear wave theory, DNV-RP-C205 (2010) section 3.2; deep water ``g / (2 omega)``.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], > 0, any shape.
    depth : float, optional
        Water depth [m]; ``None`` = deep water.
    g : float
        Gravity [m/s^2].

    Returns
    -------
    numpy.ndarray
        Same shape as ``omega`` [m/s].
    """
    w = np.asarray(omega, dtype=float)
    if depth is None or np.isinf(depth):
        return g / (2.0 * w)
    k = wavenumber(w, depth=depth, g=g)
    kh2 = 2.0 * k * float(depth)
    n = 0.5 * (1.0 + np.where(kh2 < 700, kh2 / np.sinh(np.minimum(kh2, 700)), 0.0))
    return n * w / k


def wave_power_deep(*, hm0, te, rho: float = RHO, g: float = G):
    """Deep-water wave power per metre of crest ``P = rho g^2 Hm0^2 Te / (64 pi)``.

    IEC TS 62600-101:2015 (and model.md section 8); exact for any spectrum in
    deep water since ``rho g int S c_g d omega = rho g^2 m_-1 / 2``.

    Parameters
    ----------
    hm0 : float or array_like
        Significant wave height [m].
    te : float or array_like
        Energy period ``T_-1,0`` [s] (broadcast with ``hm0``).
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].

    Returns
    -------
    float or numpy.ndarray
        ``P`` [W/m].
    """
    return rho * g**2 * np.asarray(hm0, dtype=float) ** 2 * np.asarray(te, dtype=float) / (64.0 * math.pi)


def wave_power_spectrum(omega, s, *, depth: float | None = None, rho: float = RHO, g: float = G) -> float:
    """Wave power per metre of crest from a spectrum, ``P = rho g int S(omega) c_g(omega) d omega``.

    IEC TS 62600-101:2015 (omnidirectional power from the variance density and
    the linear group velocity of finite depth, :func:`group_velocity`).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], shape (n,), increasing, > 0.
    s : array_like
        Spectral density [m^2 s/rad], shape (n,).
    depth : float, optional
        Water depth [m]; ``None`` = deep water.
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].

    Returns
    -------
    float
        ``P`` [W/m].
    """
    w = np.asarray(omega, dtype=float)
    s = np.asarray(s, dtype=float)
    if np.any(w <= 0):
        keep = w > 0
        w, s = w[keep], s[keep]
    return float(rho * g * np.trapezoid(s * group_velocity(w, depth=depth, g=g), w))


#: Grid used for the finite-depth power of a sea state [rad/s], shape (4000,).
_POWER_OMEGA = np.geomspace(0.02, 12.0, 4000)


def wave_power(
    *,
    hm0: float,
    te: float,
    depth: float | None = None,
    kind: str = "torsethaugen",
    tp: float | None = None,
    gamma: float | None = None,
    rho: float = RHO,
    g: float = G,
) -> float:
    """Wave power of a sea state per metre of crest, deep or finite depth.

    Deep water (``depth=None``): :func:`wave_power_deep`, independent of the spectrum
    shape. Finite depth: :func:`wave_power_spectrum` of the shape ``kind`` with Hm0 and Tp
    (Tp given, or converted exactly from Te by the shape's moments, falling back to
    ``Tp = Te / 0.9`` where the moments have no solution), scaled so that its deep-water
    limit is exactly :func:`wave_power_deep`.

    Parameters
    ----------
    hm0 : float
        Significant wave height [m].
    te : float
        Energy period [s].
    depth : float, optional
        Water depth [m].
    kind : str
        Spectrum shape for the finite-depth integral.
    tp : float, optional
        Peak period [s] of the shape (skips the conversion).
    gamma : float, optional
        JONSWAP peak enhancement [-].
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].

    Returns
    -------
    float
        ``P`` [W/m].
    """
    if depth is None:
        return float(wave_power_deep(hm0=hm0, te=te, rho=rho, g=g))
    if tp is None:
        try:
            tp = tp_from_te(te=te, hm0=hm0, kind=kind, method="moments", gamma=gamma)
        except InputError:
            tp = tp_from_te(te=te, hm0=hm0, kind=kind, method="ratio")
    w = _POWER_OMEGA
    s = spectral_density(w, kind=kind, hm0=hm0, tp=tp, gamma=gamma)
    m = moments_on_grid(w, s, orders=(-1, 0))
    # Scale the sampled spectrum to exactly hm0 (removes the grid's truncation error) and
    # the result by te / Te_shape, so that the deep-water limit is exactly
    # rho g^2 Hm0^2 Te / (64 pi) even where the fixed-ratio fallback gives the shape a
    # slightly different Te (with the moment conversion Te_shape = te to 1e-6).
    s = s * (hm0**2 / 16.0) / m[0]
    te_shape = 2 * math.pi * m[-1] / m[0]
    p = wave_power_spectrum(w, s, depth=depth, rho=rho, g=g)
    return float(p * te / te_shape)


def sea_state_power(table: ScatterTable, *, depth: float | None = None, kind: str = "jonswap",
                    rho: float = RHO, g: float = G) -> np.ndarray:
    """Wave power of every cell of a table [W/m], shape (n_height, n_period).

    For tables whose period is not Te, Te is computed from the shape ``kind`` with the
    cell's period (moments, :func:`moorfat.waves.spectra.peak_period`). Empty cells get 0.

    Returns
    -------
    numpy.ndarray
        Shape (n_height, n_period) [W/m].
    """
    out = np.zeros(table.probability.shape)
    for c in table.cells():
        te = energy_period(table, c, kind=kind)
        out[c.i_height, c.i_period] = wave_power(hm0=c.hm0, te=te, depth=depth, kind=kind, rho=rho, g=g)
    return out


def energy_period(table: ScatterTable, cell: SeaStateCell, *, kind: str = "jonswap") -> float:
    """Energy period of a cell [s]: the bin value for Te tables, else from the shape's moments."""
    if table.period_type == "te":
        return float(cell.period)
    kind = normalise_kind(kind)
    name = {"tp": "tp", "tz": "t02", "t01": "t01"}[table.period_type]
    try:
        tp = cell.period if name == "tp" else peak_period(kind=kind, hm0=cell.hm0, **{name: cell.period})
    except InputError as exc:
        raise InputError(exc.reason, source=table.path or None,
                         key=table.cell_name(cell.hm0, cell.period)) from None
    return float(spectrum_periods(kind=kind, hm0=cell.hm0, tp=tp)["te"])


def annual_energy(table: ScatterTable, *, depth: float | None = None, kind: str = "jonswap",
                  rho: float = RHO, g: float = G, seconds_per_year: float = SECONDS_PER_YEAR) -> float:
    """Annual available wave energy per metre of crest [MWh/m/year].

    ``E = sum_i p_i P_i T_year / 3.6e9`` with ``P_i`` from :func:`sea_state_power` and
    ``T_year`` from :data:`moorfat.constants.SECONDS_PER_YEAR` (365.25 days).

    Parameters
    ----------
    table : ScatterTable
        Site table.
    depth : float, optional
        Water depth [m] (``None``: deep water).
    kind : str
        Spectrum shape for Te conversions and the finite-depth integral.
    rho, g : float
        Water density [kg/m^3], gravity [m/s^2].
    seconds_per_year : float
        Length of the year [s].

    Returns
    -------
    float
        [MWh/m/year].
    """
    power = sea_state_power(table, depth=depth, kind=kind, rho=rho, g=g)
    return float(np.sum(table.probability * power) * seconds_per_year / 3.6e9)


def energy_per_cell(table: ScatterTable, *, depth: float | None = None, kind: str = "jonswap",
                    rho: float = RHO, g: float = G, seconds_per_year: float = SECONDS_PER_YEAR) -> np.ndarray:
    """Annual available energy of each cell [MWh/m/year], shape (n_height, n_period)."""
    power = sea_state_power(table, depth=depth, kind=kind, rho=rho, g=g)
    return table.probability * power * seconds_per_year / 3.6e9

