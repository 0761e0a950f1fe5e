"""The fold: a study's records into one xarray Dataset over (configuration, sea_state, tide, seed).

:func:`fold_records` takes the case table of the expansion (one row per record) and the
records' :class:`moorfat.sim.reducers.RecordResult` (the result store's rows), and lays
every number of them on one grid, once for all configurations::

    ds = fold_records(cases, run.results(), components=["tether"])
    ds["mean_power_W"]              # (configuration, sea_state, tide, seed) [W]
    ds["damage_per_record"]         # (configuration, sea_state, tide, seed, component) [-]

The case columns (``hm0``, ``probability``, ``tide_fraction``, ``pretension_N``, ...), the
summary's numbers, the fatigue of each component and the threshold counts are data
variables with ``units`` and ``long_name`` attributes (:data:`UNITS`); the swept keys are
coordinates over ``configuration``. A failed record is NaN in every result variable
(``failed`` marks it). The post-processors (:mod:`.postprocess`, :mod:`.tradeoffs`,
:mod:`.loads`) are functions of this Dataset and of its exposure table
(:mod:`.exposure`); the tables are written from it under their column names
(:func:`at_records` gathers a variable back into the records' order).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

logger = logging.getLogger(__name__)

__all__ = ["DIMS", "UNITS", "FATIGUE_VARIABLES", "fold_records", "at_records", "record_index"]

#: The grid of a study's records.
DIMS = ("configuration", "sea_state", "tide", "seed")
#: The fatigue variables (over ``component`` as well), named as the store row's keys.
FATIGUE_VARIABLES = ("n_cycles", "damage_per_record", "del_N", "load_moment", "del_m")
#: Variable -> (units, long_name): the one table of the fold's units.
UNITS: dict[str, tuple[str, str]] = {
    "hm0": ("m", "significant wave height of the cell"), "period": ("s", "period of the cell (the table's)"),
    "tp": ("s", "peak period"), "te_achieved": ("s", "energy period of the spectrum at tp"),
    "clipped": ("1", "Te not reachable at the cell's Tp"), "probability": ("1", "occurrence of the sea state"),
    "tide_level": ("m", "water level of the tide case"), "tide_fraction": ("1", "fraction of time at the tide case"),
    "pretension_N": ("N", "static tension at the tide case"), "immersion_m": ("m", "equilibrium immersion"),
    "static_stroke_m": ("m", "translator rise against the fixed stops"),
    "mean_power_W": ("W", "mean absorbed PTO power"), "mean_effective_power_W": ("W", "mean effective power"),
    "max_tension_N": ("N", "largest fairlead tension"), "min_tension_N": ("N", "smallest fairlead tension"),
    "mean_tension_N": ("N", "mean fairlead tension"), "std_tension_N": ("N", "standard deviation of the tension"),
    "end_stop_hits_upper": ("1", "upper end-stop hits"), "end_stop_hits_lower": ("1", "lower end-stop hits"),
    "slack_events": ("1", "slack events"), "slack_fraction": ("1", "fraction of time slack"),
    "end_stop_engaged_fraction": ("1", "fraction of time on a stop"),
    "max_snatch_tension_N": ("N", "largest snatch tension"), "peaks_over_threshold": ("1", "peaks above the threshold"),
    "n_peaks": ("1", "peaks of the record"), "low_tension_fraction": ("1", "fraction of time below the low tension"),
    "fatigue_duration_s": ("s", "record length after the transient"),
    "n_cycles": ("1", "counted cycles"), "damage_per_record": ("1", "Miner damage of the record"),
    "del_N": ("N", "damage-equivalent tension range of the record"),
    "load_moment": ("N^m", "sum of n S^m over the record's cycles (m = del_m)"), "del_m": ("1", "DEL S-N slope"),
}
_SUFFIX_UNITS = (("_W", "W"), ("_N", "N"), ("_J", "J"), ("_s", "s"), ("_m", "m"), ("_fraction", "1"))
#: Case columns that are not variables (the grid's indices and the record's name).
_NOT_VARIABLES = ("label",)


def _units(name: str) -> dict[str, str]:
    if name in UNITS:
        unit, long_name = UNITS[name]
        return {"units": unit, "long_name": long_name}
    for suffix, unit in _SUFFIX_UNITS:
        if name.endswith(suffix):
            return {"units": unit}
    return {}


def record_index(cases: pd.DataFrame) -> tuple[tuple[np.ndarray, ...], dict[str, np.ndarray]]:
    """Each record's position on the grid, and the grid's coordinates.

    Returns
    -------
    codes : tuple of numpy.ndarray
        Per dim of :data:`DIMS`, the index of every record (shape (n_records,)).
    levels : dict
        Per dim, its sorted values.
    """
    cases = cases if "configuration" in cases else cases.assign(configuration=0)
    codes, levels = zip(*(pd.factorize(cases[k], sort=True) for k in DIMS))
    return tuple(np.asarray(c) for c in codes), {k: np.asarray(v) for k, v in zip(DIMS, levels)}


def _array(values: Sequence[Any], codes, shape) -> np.ndarray | None:
    """A per-record list on the grid: bool or int where every record has one, else float with NaN.

    ``None`` for text (not a number of the grid)."""
    present = [v for v in values if v is not None]
    if any(isinstance(v, str) for v in present):
        return None
    complete = len(present) == len(values)
    if complete and present and all(isinstance(v, (bool, np.bool_)) for v in present):
        out = np.zeros(shape, dtype=bool)
    elif complete and present and all(isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_))
                                      for v in present):
        out = np.zeros(shape, dtype=np.int64)
    else:
        out = np.full(shape, np.nan)
        values = [np.nan if v is None else v for v in values]
    out[codes] = values
    return out


def fold_records(cases: pd.DataFrame, results: Sequence[Any], *, components: Sequence[str] = (),
                 swept_keys: Sequence[str] = ()) -> xr.Dataset:
    """One Dataset of every record over (configuration, sea_state, tide, seed).

    Parameters
    ----------
    cases : pandas.DataFrame
        One row per record (:meth:`moorfat.studies.Study.expand`, or
        :func:`moorfat.studies.sweep.site_cases` for one configuration): ``configuration``
        (optional: 0), ``sea_state``, ``tide``, ``seed`` and the case columns.
    results : sequence of RecordResult or None
        The records' results in the rows' order (``None``: the record failed).
    components : sequence of str
        The fatigue components, in the study's order (the ``component`` coordinate).
    swept_keys : sequence of str
        Case columns that are the configurations' swept keys: coordinates over ``configuration``.

    Returns
    -------
    xarray.Dataset
        Dims ``configuration``, ``sea_state``, ``tide``, ``seed`` (and ``component``): every
        case column and every number of the results (the summary's numbers under their
        keys, ``fatigue_duration_s``, ``n_cycles``, ``damage_per_record``, ``del_N``,
        ``load_moment``, ``del_m`` over ``component``, ``peaks_over_threshold``,
        ``n_peaks``, ``low_tension_fraction``), ``failed`` (bool); a grid point without a
        record or without the value is NaN (integer and bool variables stay so when
        every record has them). Units in the attributes (:data:`UNITS`).
    """
    if len(results) != len(cases):
        raise ValueError(f"{len(results)} results for {len(cases)} records")  # a bug, not an input
    cases = cases.reset_index(drop=True)
    cases = cases if "configuration" in cases else cases.assign(configuration=0)
    codes, levels = record_index(cases)
    shape = tuple(len(levels[k]) for k in DIMS)
    if np.prod(shape) != len(cases) or len({tuple(c) for c in zip(*codes)}) != len(cases):
        raise ValueError("the records do not fill the (configuration, sea_state, tide, seed) grid once each")
    data: dict[str, Any] = {}
    for name in cases.columns:
        if name in DIMS or name in _NOT_VARIABLES or name in swept_keys:
            continue
        grid = _array(cases[name].tolist(), codes, shape)
        if grid is not None:
            data[name] = (DIMS, grid, _units(name))
    failed = np.array([r is None for r in results])
    data["failed"] = (DIMS, _array(failed.tolist(), codes, shape), {"long_name": "the record failed"})
    ok = [r for r in results if r is not None]
    # the summary's numbers, the fatigue length and the counts, under the store row's keys
    keys = list(dict.fromkeys(k for r in ok for k in r.summary))
    for name in keys:
        if name in data:  # a case column of the same name (pretension_N) is the case's
            continue
        grid = _array([None if r is None else r.summary.get(name) for r in results], codes, shape)
        if grid is not None:
            data[name] = (DIMS, grid, _units(name))
    if any(r.fatigue_duration is not None for r in ok):
        data["fatigue_duration_s"] = (DIMS, _array([None if r is None else r.fatigue_duration for r in results],
                                                    codes, shape), _units("fatigue_duration_s"))
    for name in ("peaks_over_threshold", "n_peaks", "low_tension_fraction"):
        values = [None if r is None or r.thresholds is None else getattr(r.thresholds, name) for r in results]
        if any(v is not None for v in values):
            data[name] = (DIMS, _array(values, codes, shape), _units(name))
    names = list(components) or list(dict.fromkeys(n for r in ok for n in r.fatigue))
    if names:
        fields = {"n_cycles": "n_cycles", "damage_per_record": "damage", "del_N": "equivalent_load",
                  "load_moment": "load_moment", "del_m": "slope"}
        for var, attr in fields.items():
            grid = np.full((*shape, len(names)), np.nan)
            for j, comp in enumerate(names):
                grid[(*codes, np.full(len(cases), j))] = [
                    np.nan if r is None or comp not in r.fatigue else getattr(r.fatigue[comp], attr) for r in results]
            data[var] = ((*DIMS, "component"), grid, _units(var))
    coords: dict[str, Any] = {k: levels[k] for k in DIMS}
    if names:
        coords["component"] = names
    first = cases.drop_duplicates("configuration").set_index("configuration").reindex(levels["configuration"])
    for key in swept_keys:
        values = first[key].to_numpy()
        if values.dtype == object:
            values = values.astype(str)
        coords[key] = ("configuration", values)
    return xr.Dataset(data, coords=coords)


def at_records(ds: xr.Dataset, name: str, cases: pd.DataFrame) -> np.ndarray:
    """A variable of :func:`fold_records` in the records' order (the rows of ``cases``), shape (n_records,)
    (or (n_records, n_component) for the fatigue variables)."""
    codes, _ = record_index(cases.reset_index(drop=True))
    return ds[name].values[codes]
