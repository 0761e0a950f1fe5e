"""Fatigue of mooring tension histories: annual weighting, life, and the assessment of
records and components (counting, Miner damage, DEL and the spectral cross-checks together).

The counting layer (turning points, rainflow, histograms, and the tension history of a
simulated record that every count and extreme is taken from) lives in
:mod:`moorfat.fatigue.counting`, the Miner damage and damage-equivalent loads of counted
cycles in :mod:`moorfat.fatigue.miner`, the spectral estimates (narrow band, Dirlik) in
:mod:`moorfat.fatigue.spectral` and the reference study's load bands in
:mod:`moorfat.fatigue.load_bands`; all are re-exported here.

Plain functions on plain data (numpy arrays, pandas, xarray), each usable alone. A
``curve`` argument can be:

* a :class:`moorfat.fatigue.curves.Component` -- ranges are tension ranges [N];
* a :class:`moorfat.fatigue.curves.SNCurve` or a curve name / file (``"dnv-c203-cp-d"``) --
  ranges are in the curve's own variable (stress range [MPa] or tension range / MBS);
* any callable ``f(ranges) -> cycles to failure`` -- ranges in whatever unit it expects.

A ``counter`` can be ``"rainflow"`` or a callable ``f(signal) -> DataFrame`` with columns
``range``, ``mean``, ``count``.

Conventions
-----------
* Everything is a **range** (peak to trough), never an amplitude: cycle ranges, S-N
  curve abscissae, damage-equivalent loads.
* Rainflow counting follows ASTM E1049-85 section 5.4.4 (the ``rainflow`` package):
  it runs on the turning points (peaks and valleys) of the record and the residue is
  counted as half cycles, each with ``count == 0.5``.
* Range histograms: the value that represents a bin is its **midpoint** by default
  (``representative="upper"`` gives the conservative upper edge, the ``rainflow``
  package's own binning convention); cycles on an edge go to the upper bin, except
  the last edge, which is included in the last bin.
* Annual damage of one sea state and tide case:
  ``D_year = D_record * p_ss * p_tide * SECONDS_PER_YEAR / T_record``.

References
----------
.. [1] ASTM E1049-85 (reapproved 2011), Standard practices for cycle counting in fatigue
   analysis, section 5.4.4 (rainflow counting).
.. [2] Dirlik, T. (1985). Application of computers in fatigue analysis. PhD thesis,
   University of Warwick.
.. [3] DNV-OS-E301, Position mooring (fatigue limit state, T-N curves).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from ..constants import SECONDS_PER_YEAR
from .counting import (  # noqa: F401  (re-exported: the counting layer lives in moorfat.fatigue.counting)
    COUNTERS,
    History,
    count_cycles,
    range_histogram,
    range_mean_matrix,
    rainflow_arrays,
    rainflow_cycles,
    record_window,
    tension_history,
    turning_points,
)
from .curves import Component, make_component
from ..errors import InputError
from ..output import plain_json
from .miner import (  # noqa: F401 (re-exported: the Miner layer lives in moorfat.fatigue.miner)
    CurveLike,
    curve_slope,
    damage_equivalent_load,
    endurance,
    load_moment,
    miner_sum,
    record_damage,
    weighted_damage_equivalent_load,
)

logger = logging.getLogger(__name__)

__all__ = [
    "turning_points",
    "rainflow_cycles",
    "count_cycles",
    "range_histogram",
    "range_mean_matrix",
    "miner_sum",
    "record_damage",
    "annual_damage",
    "site_annual_damage",
    "seed_statistics",
    "fatigue_life",
    "resolve_dff",
    "load_moment",
    "damage_equivalent_load",
    "weighted_damage_equivalent_load",
    "spectral_comparison",
    "spectral_moments",
    "narrow_band_damage",
    "dirlik_damage",
    "spectral_damage",
    "load_band_thresholds",
    "count_load_bands",
    "assess_record",
    "assess_components",
    "assess_run",
    "run_fatigue_rows",
    "record_window",
    "tension_history",
    "result_fields",
    "components_from_config",
    "SIGNALS",
    "COUNTERS",
    "SPECTRAL_METHODS",
]

#: Tension signals of a simulated record that components can be assessed on.
SIGNALS = ("tension_fairlead", "tension_pto")

# the spectral estimates and the study's load bands live in their own modules, re-exported
from .load_bands import BAND_LABELS, count_load_bands, load_band_thresholds  # noqa: E402,F401
from .spectral import (  # noqa: E402,F401
    SPECTRAL_METHODS,
    dirlik_damage,
    narrow_band_damage,
    spectral_comparison,
    spectral_damage,
    spectral_moments,
)


def annual_damage(damage_record, *, duration: float, p_sea_state, p_tide=1.0,
                  seconds_per_year: float = SECONDS_PER_YEAR):
    """Annual damage of one sea state (and tide case) from one record's damage.

    ``D_year = D_record * p_ss * p_tide * seconds_per_year / duration``.

    Parameters
    ----------
    damage_record : float or array_like
        Damage of the record [-].
    duration : float
        Record length counted for fatigue [s].
    p_sea_state : float or array_like
        Probability of occurrence of the sea state, a fraction (not %) [-].
    p_tide : float or array_like
        Fraction of time in this tide case [-].
    seconds_per_year : float
        Year length [s] (default :data:`moorfat.constants.SECONDS_PER_YEAR`).

    Returns
    -------
    float or numpy.ndarray
        Damage per year [1/year], broadcast shape of the inputs.
    """
    if duration <= 0:
        raise InputError("must be > 0", key="duration", value=duration)
    p = np.asarray(p_sea_state, dtype=float)
    if np.any((p < 0) | (p > 1)):
        raise InputError("probabilities are fractions within 0..1 (convert % at the boundary)", key="p_sea_state")
    out = np.asarray(damage_record, dtype=float) * p * np.asarray(p_tide, dtype=float) * seconds_per_year / duration
    return float(out) if out.ndim == 0 else out


def site_annual_damage(damage: xr.DataArray, *, p_sea_state: xr.DataArray, duration,
                       p_tide: xr.DataArray | None = None,
                       seconds_per_year: float = SECONDS_PER_YEAR) -> xr.Dataset:
    """Annual damage of a configuration over a site's sea states and tide cases.

    Parameters
    ----------
    damage : xarray.DataArray
        Record damages [-] with dim ``sea_state`` and optionally ``tide`` and ``seed``
        (other dims, e.g. ``component``, pass through).
    p_sea_state : xarray.DataArray
        Occurrence probability per sea state, dim ``sea_state``, fractions [-].
    duration : float or xarray.DataArray
        Record length [s] (scalar or per sea state).
    p_tide : xarray.DataArray, optional
        Fraction of time per tide case, dim ``tide``, should sum to 1 [-]; required if
        ``damage`` has a ``tide`` dim.
    seconds_per_year : float
        Year length [s].

    Returns
    -------
    xarray.Dataset
        ``damage_mean`` and ``damage_std`` (over seeds, ddof=1, NaN for one seed) [-],
        ``n_seeds``, ``damage_per_year`` per sea state and tide [1/year] and
        ``total_damage_per_year`` summed over sea states and tides [1/year].
    """
    if "sea_state" not in damage.dims:
        raise InputError("damage needs a 'sea_state' dimension", key="damage", value=damage.dims)
    if "seed" in damage.dims:
        n_seeds = damage.sizes["seed"]
        mean = damage.mean("seed")
        std = damage.std("seed", ddof=1) if n_seeds > 1 else xr.full_like(mean, np.nan)
    else:
        n_seeds, mean, std = 1, damage, xr.full_like(damage, np.nan, dtype=float)
    weight = p_sea_state
    if np.any(p_sea_state.values < 0) or np.any(p_sea_state.values > 1):
        raise InputError("probabilities are fractions within 0..1", key="p_sea_state")
    if float(p_sea_state.sum()) > 1.0 + 1e-6:
        raise InputError("sea-state probabilities sum above 1", key="p_sea_state", value=float(p_sea_state.sum()))
    if "tide" in damage.dims:
        if p_tide is None:
            raise InputError("damage has a 'tide' dimension: give p_tide", key="p_tide")
        if abs(float(p_tide.sum()) - 1.0) > 1e-6:
            logger.warning("tide fractions sum to %g, not 1", float(p_tide.sum()))
        weight = weight * p_tide
    per_year = mean * weight * seconds_per_year / duration
    per_year.attrs = {"long_name": "annual fatigue damage", "units": "1/year"}
    sum_dims = [d for d in ("sea_state", "tide") if d in per_year.dims]
    total = per_year.sum(sum_dims)
    total.attrs = {"long_name": "annual fatigue damage summed over sea states and tides", "units": "1/year"}
    return xr.Dataset({
        "damage_mean": mean.assign_attrs(long_name="record damage, mean over seeds", units="1"),
        "damage_std": std.assign_attrs(long_name="record damage, standard deviation over seeds", units="1"),
        "n_seeds": n_seeds,
        "damage_per_year": per_year,
        "total_damage_per_year": total,
    })


def seed_statistics(damages) -> dict[str, float]:
    """Mean and spread of the damage of one sea state over several seeds.

    Parameters
    ----------
    damages : array_like
        Damage per seed, shape (n_seeds,) [-].

    Returns
    -------
    dict
        ``n``, ``mean``, ``std`` (ddof=1; NaN for one seed), ``cov`` (std / mean),
        ``min``, ``max``.
    """
    d = np.asarray(damages, dtype=float).ravel()
    if d.size == 0:
        raise InputError("no damages given", key="damages")
    std = float(d.std(ddof=1)) if d.size > 1 else float("nan")
    mean = float(d.mean())
    return {"n": int(d.size), "mean": mean, "std": std, "cov": std / mean if mean else float("nan"),
            "min": float(d.min()), "max": float(d.max())}


def resolve_dff(dff: float | str, *, dff_file: str | Path | None = None) -> float:
    """A design fatigue factor given as a number or as its key in a cited DFF data file.

    Parameters
    ----------
    dff : float or str
        Factor [-], or its key (see :func:`moorfat.fatigue.curves.design_fatigue_factor`).
    dff_file : str or pathlib.Path, optional
        DFF file for a key (default the bundled one).

    Returns
    -------
    float
        The factor [-], finite and > 0.
    """
    if isinstance(dff, str):
        from .factors import design_fatigue_factor

        dff = design_fatigue_factor(dff, path=dff_file)
    value = float(dff)
    if not (math.isfinite(value) and value > 0):
        raise InputError("must be > 0", key="dff", value=dff)
    return value


def fatigue_life(damage_per_year, *, dff: float | str, dff_file: str | Path | None = None) -> float:
    """Fatigue life ``1 / (DFF * D_year)`` [years].

    Parameters
    ----------
    damage_per_year : float
        Annual damage [1/year].
    dff : float or str
        Design fatigue factor [-], or its key in a cited DFF data file (see
        :func:`moorfat.fatigue.curves.design_fatigue_factor`).
    dff_file : str or pathlib.Path, optional
        DFF file for a key (default the bundled one, which is empty: no value sourced).

    Returns
    -------
    float
        Life [years]; ``inf`` for zero damage.
    """
    dff = resolve_dff(dff, dff_file=dff_file)
    d = float(damage_per_year)
    if d < 0:
        raise InputError("must be >= 0", key="damage_per_year", value=d)
    return math.inf if d == 0 else 1.0 / (dff * d)


# ----------------------------------------------------------------------------- assessment
def assess_record(tension, *, duration: float, curve: CurveLike, counter: str | Callable = "rainflow",
                  m: float | None = None, n_ref: float | None = None) -> dict[str, Any]:
    """Cycles, damage per record and per year (if the record persisted), and DEL.

    Parameters
    ----------
    tension : array_like
        Tension history, shape (n_time,) [N for a Component].
    duration : float
        Record length [s].
    curve : Component, SNCurve, str, pathlib.Path or callable
        Fatigue curve.
    counter : str or callable
        Cycle counter.
    m : float, optional
        DEL slope [-]; default the curve's first slope.
    n_ref : float, optional
        DEL reference cycles; default ``duration`` x 1 Hz (1-Hz equivalent load).

    Returns
    -------
    dict
        ``n_cycles`` (full + half/2 counts) [cycles], ``damage_per_record`` [-],
        ``damage_per_year`` [1/year] (record repeated all year), ``del`` [unit of the
        tension range], ``del_m``, ``del_n_ref``.
    """
    if duration <= 0:
        raise InputError("must be > 0", key="duration", value=duration)
    if isinstance(counter, str) and counter == "rainflow":  # count_cycles' columns, without the table
        ranges, means, counts = rainflow_arrays(tension)
        n_cycles = float(np.sum(counts))
    else:
        cyc = count_cycles(tension, counter=counter)
        ranges, means, counts = cyc["range"], cyc["mean"], cyc["count"]
        n_cycles = float(counts.sum())
    d = miner_sum(ranges, counts, curve=curve, means=means)
    m = curve_slope(curve) if m is None else m
    n_ref = duration * 1.0 if n_ref is None else n_ref
    return {
        "n_cycles": n_cycles,
        "damage_per_record": d,
        "damage_per_year": annual_damage(d, duration=duration, p_sea_state=1.0),
        "del": damage_equivalent_load(ranges, counts, m=m, n_ref=n_ref),
        "del_m": float(m),
        "del_n_ref": float(n_ref),
    }


def assess_components(signals: Mapping[str, Any] | xr.Dataset, components: Sequence[tuple[Component, str]], *,
                      duration: float, counter: str | Callable = "rainflow", n_ref: float | None = None,
                      m: float | None = None, spectral: bool = False,
                      histories: Mapping[str, Any] | None = None) -> pd.DataFrame:
    """Assess several components at once (e.g. the tether and a chain near the anchor).

    Parameters
    ----------
    signals : mapping or xarray.Dataset
        Tension histories by name (``"tension_fairlead"``, ``"tension_pto"``), each
        shape (n_time,) [N], uniformly sampled over ``duration``.
    histories : mapping, optional
        The histories to *count* by signal name, shape (n_points,) [N], e.g. the
        :func:`moorfat.fatigue.counting.tension_history` of a simulated record (its samples merged
        with the turning points between them); default: count ``signals`` themselves.
        The spectral estimates always use the uniformly sampled ``signals``.
    components : sequence of (Component, str)
        Each component with the name of the signal that loads it.
    duration : float
        Record length [s].
    counter : str or callable
        Cycle counter.
    n_ref : float, optional
        DEL reference cycles (default 1 Hz x duration).
    m : float, optional
        DEL slope [-] (default: each curve's first slope).
    spectral : bool
        Also give the narrow-band and Dirlik estimates of the record's damage (columns
        ``damage_narrow_band``, ``damage_dirlik``; NaN for mean-load dependent curves).

    Returns
    -------
    pandas.DataFrame
        One row per component (index: component name) with the columns of
        :func:`assess_record` plus ``signal`` and ``curve``.
    """
    return pd.DataFrame(_component_rows(signals, components, duration=duration, counter=counter, n_ref=n_ref, m=m,
                                        spectral=spectral, histories=histories)).set_index("component")


def _component_rows(signals, components, *, duration, counter, n_ref, m, spectral, histories) -> list[dict]:
    """:func:`assess_components` as plain rows (the batch workers' form: no table per record)."""
    rows = []
    for comp, signal in components:
        if signal not in signals:
            raise InputError(f"no signal {signal!r}; available: {sorted(map(str, signals.keys()))}",
                             key=f"{comp.name}.signal", value=signal)
        x = None if signals[signal] is None else np.asarray(signals[signal], dtype=float)
        counted = x if histories is None or signal not in histories else np.asarray(histories[signal], dtype=float)
        res = assess_record(counted, duration=duration, curve=comp, counter=counter, n_ref=n_ref, m=m)
        row = {"component": comp.name, "signal": signal, "curve": comp.curve.name, **res}
        if spectral:
            nb = dk = float("nan")
            if not comp.curve.mean_load_slope and x.size >= 64:
                spec = spectral_comparison(x, sample_rate=x.size / duration, curve=comp, counter=counter)
                nb, dk = spec["narrow_band"], spec["dirlik"]
            row.update(damage_narrow_band=nb, damage_dirlik=dk)
        rows.append(row)
    return rows


def result_fields(row: Mapping[str, Any]) -> dict[str, float | None]:
    """One row of :func:`assess_components` as plain JSON fields (NaN -> ``None``).

    Returns
    -------
    dict
        ``n_cycles``, ``damage_per_record``, ``damage_per_year``, ``del_N`` [N],
        ``del_m``, ``del_n_ref``, and ``damage_narrow_band``, ``damage_dirlik`` where the
        row has them.
    """
    def num(v) -> float | None:
        return plain_json(float(v), nonfinite="null")

    out = {"n_cycles": num(row["n_cycles"]), "damage_per_record": num(row["damage_per_record"]),
           "damage_per_year": num(row["damage_per_year"]), "del_N": num(row["del"]), "del_m": num(row["del_m"]),
           "del_n_ref": num(row["del_n_ref"])}
    for key in ("damage_narrow_band", "damage_dirlik"):
        if key in row:
            out[key] = num(row[key])
    return out


def assess_run(ds: xr.Dataset, components: Sequence[tuple[Component, str]], *, start: float | None = None,
               n_ref: float | None = None, m: float | None = None, spectral: bool = True,
               histories: Mapping[str, Any] | None = None) -> pd.DataFrame:
    """Fatigue of a simulated record for several components.

    The cycles are counted on :func:`moorfat.fatigue.counting.tension_history` (the samples from
    ``start`` merged with the turning points the integrator found between them, so the
    snatch peaks count at their height whatever the output step); the record's length
    is that of its samples (:func:`moorfat.fatigue.counting.record_window`). The same function
    gives the same numbers on a record read back from ``timeseries.nc``.

    Parameters
    ----------
    ds : xarray.Dataset
        A record of :func:`moorfat.sim.simulation.simulate` (``tension_fairlead``,
        ``tension_pto`` [N] over ``time`` [s], and their turning-point series), or any
        dataset with a ``time`` coordinate and these signals.
    components : sequence of (Component, str)
        Components and the signal each is assessed on (see
        :func:`components_from_config`).
    start : float, optional
        Transient discarded [s]; default the record's ``summary_start_s`` (end of the
        wave ramp).
    n_ref, m : float, optional
        DEL reference cycles and slope (see :func:`assess_record`).
    spectral : bool
        Add the narrow-band and Dirlik cross-checks.
    histories : mapping, optional
        Signal name -> its :func:`moorfat.fatigue.counting.tension_history` values from ``start``
        (shape (n_points,)), when the caller has them already (a batch worker counts and
        takes the peaks of one history); the others are made here.

    Returns
    -------
    pandas.DataFrame
        As :func:`assess_components`, plus ``record_start_s`` and ``duration_s``.
    """
    rows = run_fatigue_rows(ds, components, start=start, n_ref=n_ref, m=m, spectral=spectral, histories=histories)
    return pd.DataFrame(rows).set_index("component")


def run_fatigue_rows(ds: xr.Dataset, components: Sequence[tuple[Component, str]], *, start: float | None = None,
                     n_ref: float | None = None, m: float | None = None, spectral: bool = True,
                     histories: Mapping[str, Any] | None = None) -> list[dict]:
    """:func:`assess_run` as a list of plain rows, one per component (same keys as its columns,
    plus ``component``): what a batch worker reduces each record to, without a table (``ds``
    may be any mapping of the record's arrays with ``attrs``, e.g. the worker's
    :class:`moorfat.sim.record_output.RecordArrays`)."""
    import json

    if start is None:
        try:
            start = float(json.loads(ds.attrs.get("summary", "{}")).get("summary_start_s", 0.0))
        except (TypeError, ValueError):
            start = 0.0
    time = np.asarray(ds["time"]).astype(float, copy=False)
    keep, duration = record_window(time, start=start)
    names = dict.fromkeys([*SIGNALS, *(signal for _, signal in components)])
    given = dict(histories or {})
    histories = {signal: given[signal] if signal in given else tension_history(ds, signal, start=start).value
                 for _, signal in components if signal in ds}
    # the sampled signals are read only by the spectral estimates (the counts use the histories)
    signals = {name: np.asarray(ds[name])[keep] if spectral else None for name in names if name in ds}
    rows = _component_rows(signals, components, duration=duration, counter="rainflow", n_ref=n_ref, m=m,
                           spectral=spectral, histories=histories)
    first = float(time[int(np.argmax(keep))])  # the first sample kept
    for row in rows:
        row["record_start_s"] = first
        row["duration_s"] = duration
    return rows


def _tether_component(item: Mapping[str, Any], key: str, tether: Any, source: str | None, i: int) -> Component:
    """The ``line = "tether"`` component: the device's described line (its diameter, grade, MBS, curve)."""
    from ..lines.materials import fatigue_component

    if item["line"] != "tether":
        raise InputError('allowed: "tether" (the device\'s described tether)', source=source, key=f"{key}.line",
                         value=item["line"])
    if tether is None:
        raise InputError('line = "tether" needs the device\'s tether described (device.tether_material, '
                         'tether_diameter, tether_grade)', source=source, key=f"{key}.line", value=item["line"],
                         rule="missing")
    clash = sorted({"diameter", "grade", "mbs", "kind", "area"} & set(item))
    if clash:
        raise InputError(f"{clash} come from the tether's description with line = \"tether\": leave them out",
                         source=source, key=f"{key}.{clash[0]}", value=item[clash[0]], rule="line-component")
    try:
        return fatigue_component(tether, curve=item.get("curve"), name=item.get("name", f"component{i}"),
                                 corrosion_allowance=item.get("corrosion_allowance", 0.0),
                                 corroded_fraction=item.get("corroded_fraction", 0.0), source=source)
    except InputError as exc:
        field = "curve" if exc.key in (None, "curve", "line") else exc.key.rsplit(".", 1)[-1]
        raise InputError(exc.reason, source=source, key=f"{key}.{field}", value=exc.value) from None


def components_from_config(section: Mapping[str, Any], *, source: str | None = None,
                           tether: Any = None) -> list[tuple[Component, str]]:
    """Components of a study config's ``fatigue`` section.

    Expected layout (TOML)::

        [[fatigue.components]]
        name = "tether"
        curve = "dnv-studless-chain"    # or a .toml/.csv path (path#key)
        diameter = 0.076                # [m]
        grade = "R4"                    # optional; fills / checks mbs
        mbs = 6.0e6                     # optional [N]
        signal = "tension_fairlead"     # or "tension_pto"
        corrosion_allowance = 0.0       # optional [m]
        corroded_fraction = 0.0         # optional [-]

    or, for the device's described tether (``device.tether_material``: diameter, grade,
    MBS and the material's bundled curve from the same description as its stiffness,
    :func:`moorfat.lines.materials.fatigue_component`)::

        [[fatigue.components]]
        name = "tether"
        line = "tether"                 # curve optional (wire rope: name one)

    Parameters
    ----------
    section : mapping
        The ``fatigue`` table.
    source : str, optional
        Config file name for error messages.
    tether : moorfat.lines.materials.LineType, optional
        The device's described tether (``line = "tether"`` needs it).

    Returns
    -------
    list of (Component, str)
        Components and the signal each is assessed on.
    """
    items = section.get("components")
    if not isinstance(items, list) or not items:
        raise InputError("needs a non-empty [[fatigue.components]] list", source=source, key="fatigue.components")
    allowed = {"name", "curve", "diameter", "grade", "mbs", "signal", "corrosion_allowance", "corroded_fraction",
               "kind", "area", "line"}
    out = []
    for i, item in enumerate(items):
        key = f"fatigue.components[{i}]"
        unknown = set(item) - allowed
        if unknown:
            raise InputError(f"unknown keys {sorted(unknown)}; allowed: {sorted(allowed)}", source=source, key=key)
        if "line" in item:
            out.append((_tether_component(item, key, tether, source, i), item.get("signal", "tension_fairlead")))
            continue
        for req in ("curve", "diameter"):
            if req not in item:
                raise InputError("missing", source=source, key=f"{key}.{req}")
        kwargs = {k: item[k] for k in ("grade", "mbs", "kind", "area", "corrosion_allowance", "corroded_fraction")
                  if k in item}
        try:
            comp = make_component(curve=item["curve"], diameter=item["diameter"],
                                  name=item.get("name", f"component{i}"), source=source, **kwargs)
        except InputError as exc:
            if exc.source == source and exc.key and exc.key.startswith(key):
                raise
            field = "curve" if exc.key is None else exc.key.rsplit(".", 1)[-1]
            detail = f" ({exc.source})" if exc.source and exc.source != source else ""
            raise InputError(exc.reason + detail, source=source, key=f"{key}.{field}",
                             value=exc.value if exc.value is not None else item.get(field)) from None
        out.append((comp, item.get("signal", "tension_fairlead")))
    return out
