"""Palmgren-Miner damage and damage-equivalent loads of counted cycles.

The layer under :mod:`moorfat.fatigue.damage` (annual weighting, life, the assessment of
records) and :mod:`moorfat.fatigue.spectral` (whose estimates resolve their curves here).
A ``curve`` argument can be:

* a :class:`moorfat.fatigue.curves.Component` -- ranges are tension ranges [N];
* a :class:`moorfat.fatigue.curves.SNCurve` or a curve name / file (``"dnv-c203-cp-d"``) --
  ranges are in the curve's own variable (stress range [MPa] or tension range / MBS);
* any callable ``f(ranges) -> cycles to failure`` -- ranges in whatever unit it expects.

Everything is a **range** (peak to trough), never an amplitude: cycle ranges, S-N curve
abscissae, damage-equivalent loads.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError
from .counting import count_cycles
from .curves import Component, SNCurve, load_curve

__all__ = ["CurveLike", "endurance", "curve_slope", "miner_sum", "record_damage", "load_moment",
           "damage_equivalent_load", "weighted_damage_equivalent_load"]

#: What a ``curve`` argument may be.
CurveLike = Component | SNCurve | str | Path | Callable


# ----------------------------------------------------------------------------- damage
def endurance(curve: CurveLike) -> Callable:
    """The curve-like as ``f(ranges, means=None) -> cycles to failure`` (shapes as ``ranges``).

    Parameters
    ----------
    curve : Component, SNCurve, str, pathlib.Path or callable
        Fatigue curve (see the module docstring); a Component's mean-load dependence is
        used only when its curve has one.

    Returns
    -------
    callable
        ``f(ranges, means=None)`` -> cycles to failure [cycles], ranges in the curve's unit.
    """
    if isinstance(curve, Component):
        return lambda r, mu=None: curve.cycles_to_failure(r, mean_tension=mu if curve.curve.mean_load_slope else None)
    if isinstance(curve, (str, Path)):
        curve = load_curve(curve)
    if isinstance(curve, SNCurve):
        return lambda r, mu=None: curve.cycles_to_failure(r)
    if callable(curve):
        return lambda r, mu=None: np.asarray(curve(np.asarray(r, dtype=float)), dtype=float)
    raise InputError("curve must be a Component, an SNCurve, a curve name/file or a callable", key="curve",
                     value=type(curve).__name__)


def curve_slope(curve: CurveLike) -> float:
    """The first inverse slope ``m`` [-] of a curve (the DEL's default); InputError for a callable."""
    if isinstance(curve, Component):
        return curve.curve.m
    if isinstance(curve, (str, Path)):
        curve = load_curve(curve)
    if isinstance(curve, SNCurve):
        return curve.m
    raise InputError("give the slope m explicitly for a callable curve", key="m")


def miner_sum(ranges, counts, *, curve: CurveLike, means=None) -> float:
    """Palmgren-Miner damage ``sum(n_i / N(S_i))``.

    Parameters
    ----------
    ranges : array_like
        Cycle *ranges*, shape (n,) [N for a Component, else the curve's unit].
    counts : array_like
        Number of cycles per range, shape (n,) [cycles].
    curve : Component, SNCurve, str, pathlib.Path or callable
        Fatigue curve (see the module docstring).
    means : array_like, optional
        Cycle means, shape (n,) [N], for curves depending on the mean load.

    Returns
    -------
    float
        Damage [-].
    """
    r = np.asarray(ranges, dtype=float)
    n = np.asarray(counts, dtype=float)
    if r.shape != n.shape:
        raise InputError(f"ranges {r.shape} and counts {n.shape} differ in shape", key="counts")
    if r.size == 0:
        return 0.0
    nf = endurance(curve)(r, means)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):  # N -> 0 (stress overflow): inf, judged by the callers
        return float(np.sum(n / nf))


def record_damage(signal, *, curve: CurveLike, counter: str | Callable = "rainflow") -> float:
    """Miner damage of one record (count then sum).

    Parameters
    ----------
    signal : array_like
        Tension history, shape (n_time,) [N for a Component].
    curve : Component, SNCurve, str, pathlib.Path or callable
        Fatigue curve.
    counter : str or callable
        Cycle counter (default rainflow).

    Returns
    -------
    float
        Damage of the record [-].
    """
    cyc = count_cycles(signal, counter=counter)
    return miner_sum(cyc["range"], cyc["count"], curve=curve, means=cyc["mean"])


# ----------------------------------------------------------------------------- DEL
def load_moment(ranges, counts, *, m: float) -> float:
    """Damage moment ``sum(n_i * S_i**m)`` [unit**m * cycles] (``inf`` beyond the float range)."""
    r = np.asarray(ranges, dtype=float)
    with np.errstate(over="ignore"):  # inf: the DEL refuses it (_equivalent_range)
        return float(np.sum(np.asarray(counts, dtype=float) * r**m))


def damage_equivalent_load(ranges, counts, *, m: float, n_ref: float) -> float:
    """Damage-equivalent load range ``(sum(n_i S_i^m) / n_ref)**(1/m)``.

    The constant range that, applied ``n_ref`` times, does the damage of the counted
    cycles on a single-slope curve of inverse slope ``m``. For a lifetime DEL pass the
    cycles of every sea state weighted by its hours (or sum :func:`load_moment` values
    weighted by occurrence and use ``n_ref`` for the lifetime).

    Parameters
    ----------
    ranges : array_like
        Cycle *ranges*, shape (n,) [e.g. N].
    counts : array_like
        Cycles per range, shape (n,) [cycles].
    m : float
        Inverse slope [-].
    n_ref : float
        Reference number of cycles [cycles], e.g. record length x 1 Hz.

    Returns
    -------
    float
        Equivalent *range* [unit of ranges].

    Examples
    --------
    One cycle of 2 and one of 4 equal two cycles of ``(36)**(1/3)`` for ``m = 3``
    (``(2**3 + 4**3) / 2 = 36``); applied once, the range of their ``m``-norm:

    >>> round(damage_equivalent_load([2.0, 4.0], [1, 1], m=3, n_ref=2), 4)
    3.3019
    >>> round(damage_equivalent_load([2.0, 4.0], [1, 1], m=3, n_ref=1), 4)
    4.1602
    """
    if m <= 0 or n_ref <= 0:
        raise InputError("m and n_ref must be > 0", key="m/n_ref", value=(m, n_ref))
    return _equivalent_range(load_moment(ranges, counts, m=m), m=m, n_ref=n_ref)


def _equivalent_range(moment: float, *, m: float, n_ref: float) -> float:
    """``(moment / n_ref) ** (1 / m)``; an InputError naming ``m`` when it leaves the float range
    (overflow to inf, or underflow to 0 of a positive moment)."""
    try:
        with np.errstate(over="ignore"):  # sum n S^m beyond the float range: inf, refused below
            out = float(moment / n_ref) ** (1.0 / m)
    except OverflowError:
        out = math.inf
    if not math.isfinite(out) or (out == 0.0 and moment > 0):
        raise InputError(f"gives a damage-equivalent range beyond the float range ((sum n S^m / n_ref)^(1/m), "
                         f"1/m = {1.0 / m:.3g}); allowed: a slope m whose DEL is a float > 0", key="m", value=m)
    return out


def weighted_damage_equivalent_load(cycles: Sequence[pd.DataFrame], *, weights, m: float, n_ref: float) -> float:
    """DEL over several records (sea states), each weighted by its exposure.

    ``DEL = (sum_k w_k sum_i n_ik S_ik^m / n_ref)**(1/m)``. For a lifetime DEL use
    ``w_k = p_k * design_life / T_k`` (occurrence x life seconds / record seconds) and
    ``n_ref`` the lifetime reference cycles (e.g. 1 Hz x design life).

    Parameters
    ----------
    cycles : sequence of pandas.DataFrame
        Counted cycles of each record (columns ``range``, ``count``).
    weights : array_like
        Exposure weight of each record, shape (n_records,) [-].
    m : float
        Inverse slope [-].
    n_ref : float
        Reference number of cycles [cycles].

    Returns
    -------
    float
        Equivalent *range* [unit of the ranges].
    """
    w = np.asarray(weights, dtype=float)
    if w.shape != (len(cycles),) or np.any(w < 0):
        raise InputError("one non-negative weight per record", key="weights", value=w.tolist())
    if m <= 0 or n_ref <= 0:
        raise InputError("m and n_ref must be > 0", key="m/n_ref", value=(m, n_ref))
    moment = sum(wk * load_moment(c["range"], c["count"], m=m) for wk, c in zip(w, cycles))
    return _equivalent_range(moment, m=m, n_ref=n_ref)
