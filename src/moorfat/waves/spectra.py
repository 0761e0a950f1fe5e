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
from dataclasses import dataclass, field, fields
from typing import Any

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
        Exactly one: peak, energy (``T_-1,0``), zero-crossing or mean period [s].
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
