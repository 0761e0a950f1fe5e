"""One-sided wave spectra S(omega) on a grid and the sea state.

:func:`spectral_density` evaluates a shape on any grid for any of its periods (Tp, Te,
T01 or T02, converted exactly by the shape's moments) or a tabulated spectrum;
:class:`SeaState` is one irregular sea state (a shape, Hm0, Tp and how Tp was found). The
shapes, their normalisation and spectral moments are :mod:`moorfat.waves.shapes`
(formulas and sources there: DNV-RP-C205 (2010) 3.5.5 and 3.5.7, Torsethaugen & Haver
2004), the period conversions and the Te -> Tp inversion :mod:`moorfat.waves.periods`;
both are re-exported here.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .periods import (  # noqa: F401 (re-exported: the period conversions live in moorfat.waves.periods)
    TE_OVER_TP_RATIO,
    TP_FROM_TE_METHODS,
    TP_VALIDITY,
    closest_tp,
    peak_period,
    spectrum_periods,
    tp_from_te,
)
from .shapes import (  # noqa: F401 (re-exported: the shapes live in moorfat.waves.shapes)
    DEFAULT_OMEGA,
    NORMALISATIONS,
    PERIOD_NAMES,
    SPECTRUM_KINDS,
    TorsethaugenPeak,
    a_gamma,
    jonswap_gamma,
    moments_on_grid,
    normalise_kind,
    periods_from_moments,
    shape_density,
    spectral_moments,
    tabulated_density,
    torsethaugen_parameters,
)
from .shapes import check_positive as _check_positive, check_shape as _check_common

logger = logging.getLogger(__name__)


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
        return tabulated_density(w, table, hm0)
    if table is not None:
        raise InputError("table is only used with kind='tabulated'", key="table")
    k, hm0, gamma = _check_common(k, hm0, gamma, normalisation)
    periods = {n: v for n, v in (("tp", tp), ("te", te), ("t01", t01), ("t02", t02)) if v is not None}
    if len(periods) != 1:
        raise InputError("give exactly one of tp, te, t01, t02", key="period", value=sorted(periods) or None)
    if tp is None:
        tp = peak_period(kind=k, hm0=hm0, te=te, t01=t01, t02=t02, gamma=gamma, normalisation=normalisation)
    tp = _check_positive("tp", tp)
    return shape_density(w, k, hm0, tp, gamma, normalisation)


# ------------------------------------------------------------------- sea state
@dataclass(frozen=True)
class SeaState:
    """One irregular sea state: a spectrum shape and its parameters.

    Parameters
    ----------
    hm0 : float
        Spectral significant wave height [m].
    tp : float
        Peak period of the spectrum [s].
    kind : str
        Spectrum shape (see :func:`spectral_density`).
    gamma : float or None
        JONSWAP peak enhancement [-] (None: DNV-RP-C205 default).
    te : float or None
        The energy period the sea state was defined by [s], when converted from Te
        (the scatter-table value, kept for the resource and for the record).
    tp_method : str
        How ``tp`` was obtained: ``"given"``, ``"moments"``, ``"moments-clipped"`` or
        ``"ratio"``; recorded in every result.
    normalisation : str
        ``"exact"`` or ``"dnv"``.
    """

    hm0: float
    tp: float
    kind: str = "torsethaugen"
    gamma: float | None = None
    te: float | None = None
    tp_method: str = "given"
    normalisation: str = "exact"

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", normalise_kind(self.kind))
        if self.kind == "tabulated":
            raise InputError("a SeaState needs an analytic shape", key="kind", value=self.kind)
        _check_common(self.kind, self.hm0, self.gamma, self.normalisation)
        _check_positive("tp", self.tp)
        if self.te is not None:
            _check_positive("te", self.te)
        if self.tp_method not in ("given",) + TP_FROM_TE_METHODS:
            raise InputError(f"allowed: given, {', '.join(TP_FROM_TE_METHODS)}", key="tp_method",
                             value=self.tp_method)

    @classmethod
    def from_te(
        cls,
        *,
        hm0: float,
        te: float,
        kind: str = "torsethaugen",
        tp_method: str = "moments",
        ratio: float = TE_OVER_TP_RATIO,
        gamma: float | None = None,
        normalisation: str = "exact",
        tp_bounds: tuple[float, float] = (1.0, 30.0),
    ) -> "SeaState":
        """Sea state from Hm0 [m] and Te [s], Tp by :func:`tp_from_te` (method recorded)."""
        tp = tp_from_te(te=te, hm0=hm0, kind=kind, method=tp_method, ratio=ratio, gamma=gamma,
                        normalisation=normalisation, tp_bounds=tp_bounds)
        # ``te`` stays the asked value (the table's); :meth:`periods` gives the one reached
        return cls(hm0=float(hm0), tp=float(tp), kind=kind, gamma=gamma, te=float(te), tp_method=tp_method,
                   normalisation=normalisation)

    def density(self, omega) -> np.ndarray:
        """``S(omega)`` [m^2 s/rad] on ``omega`` [rad/s] (same shape)."""
        return spectral_density(omega, kind=self.kind, hm0=self.hm0, tp=self.tp, gamma=self.gamma,
                                normalisation=self.normalisation)

    def periods(self) -> dict[str, float]:
        """The shape's own ``te``, ``t01``, ``t02`` (and ``tp``) [s]."""
        return spectrum_periods(kind=self.kind, hm0=self.hm0, tp=self.tp, gamma=self.gamma,
                                normalisation=self.normalisation)

    def to_dict(self) -> dict:
        """Plain-data description (for result attributes)."""
        return {
            "hm0": float(self.hm0),
            "tp": float(self.tp),
            "kind": self.kind,
            "gamma": self.gamma,
            "te": self.te,
            "tp_method": self.tp_method,
            "normalisation": self.normalisation,
        }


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
