"""A study's tables, made from its fold, and their files.

Each table is a function of the fold (:func:`moorfat.studies.fold.fold_records`), its
exposure table (:mod:`.exposure`) and the post-processors' numbers
(:func:`moorfat.studies.postprocess.site_numbers`), under the column names of the study
contract (README, "Tables"): :func:`cases_table` (``cases.csv``, one row per record),
:func:`configuration_table` (``configurations.csv``), :func:`damage_by_sea_state`;
:func:`write_study` writes them all (each file atomically).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from ..constants import JOULES_PER_MWH, SECONDS_PER_YEAR

logger = logging.getLogger(__name__)

__all__ = ["OPTIONAL_TABLES", "RECORD_COLUMNS", "cases_table", "configuration_table", "damage_by_sea_state",
           "per_year_by_configuration", "time_per_year_by_configuration", "write_study"]

#: Tables of ``write_study`` that a study may not have.
OPTIONAL_TABLES = ("steps.csv", "optimal_damping.csv", "extremes.csv", "return_tension.csv", "uls.csv", "scatter.csv")
#: Per-record columns of ``cases.csv`` after the case columns (when present).
RECORD_COLUMNS = (
    "mean_power_W", "mean_effective_power_W", "max_tension_N", "min_tension_N", "mean_tension_N", "std_tension_N",
    "end_stop_hits_upper", "end_stop_hits_lower", "slack_events", "slack_fraction", "end_stop_engaged_fraction",
    "max_snatch_tension_N", "peaks_over_threshold", "n_peaks", "low_tension_fraction", "fatigue_duration_s",
)
#: The fatigue columns of ``cases.csv`` per component ``fatigue.NAME.<key>``.
CASE_FATIGUE_COLUMNS = ("n_cycles", "damage_per_record", "del_N")


def cases_table(cases: pd.DataFrame, ds: xr.Dataset, run) -> pd.DataFrame:
    """``cases.csv``: the case columns, the records' numbers from the fold, key, versions, error.

    Parameters
    ----------
    cases : pandas.DataFrame
        The expansion's case table (one row per record).
    ds : xarray.Dataset
        The fold of the records.
    run : moorfat.studies.runner.RunOutcome
        The records' keys and errors.
    """
    from .._version import __version__
    from ..sim.record import MODEL_VERSION
    from .fold import record_index

    frame = cases.reset_index(drop=True).copy()
    codes, _ = record_index(frame)
    for name in RECORD_COLUMNS:
        if name in ds:
            frame[name] = ds[name].values[codes]
    if "component" in ds:
        for j, comp in enumerate(ds["component"].values):
            for key in CASE_FATIGUE_COLUMNS:
                frame[f"fatigue.{comp}.{key}"] = ds[key].values[codes][:, j]
    frame["key"] = run.keys
    frame["moorfat_version"] = __version__
    frame["model_version"] = MODEL_VERSION
    frame["error"] = [row.get("error") for row in run.rows]
    return frame


def _by_configuration(ds: xr.Dataset, column: str | None, total: xr.DataArray) -> pd.Series:
    """``total`` (dim configuration) as a Series; with ``column``, NaN where the configuration
    has no value of it."""
    out = pd.Series(np.asarray(total, dtype=float), index=np.asarray(total["configuration"].values))
    if column is not None and column in ds:
        empty = ds[column].isnull().all([d for d in ds[column].dims if d != "configuration"])
        out[empty.values] = np.nan
    return out


def time_per_year_by_configuration(ds: xr.Dataset, exposure: xr.Dataset, column: str) -> pd.Series:
    """Seconds per year of a per-record fraction of time per configuration, weighted like the
    damage [s/year] (:func:`moorfat.extremes.long_term.time_per_year`)."""
    from ..extremes.long_term import time_per_year

    fraction = ds[column].astype(float)
    return _by_configuration(ds, None, time_per_year(fraction, exposure=exposure["seconds"])["total"])


def per_year_by_configuration(ds: xr.Dataset, exposure: xr.Dataset, column: str) -> pd.Series:
    """Occurrences per year of a per-record count, per configuration, weighted like the damage [1/year].

    ``sum_ss sum_tide mean_seeds(count) / T_record * exposure`` (:func:`moorfat.extremes.long_term.events_per_year`,
    all configurations in one grid); ``column = "end_stop_hits"`` adds the upper and lower hits.
    NaN where absent.

    Returns
    -------
    pandas.Series
        Index: configuration; values [1/year].
    """
    from ..extremes.long_term import events_per_year

    configs = ds["configuration"].values
    if column == "end_stop_hits":
        if "end_stop_hits_upper" not in ds:
            return pd.Series(np.nan, index=configs)
        counts = ds["end_stop_hits_upper"].astype(float) + ds["end_stop_hits_lower"].astype(float)
        name = None  # summed over the records that have them, as before
    else:
        if column not in ds or bool(ds[column].isnull().all()):
            return pd.Series(np.nan, index=configs)
        counts = ds[column].astype(float)
        name = column
    total = events_per_year(counts, duration=ds["fatigue_duration_s"].mean("seed"),
                            exposure=exposure["seconds"])["total"]
    return _by_configuration(ds, name, total)


def configuration_table(ds: xr.Dataset, exposure: xr.Dataset, numbers, specs, spec, period_type: str
                        ) -> pd.DataFrame:
    """``configurations.csv`` (before the extremes' columns): one row per configuration.

    Parameters
    ----------
    ds, exposure
        The fold and its exposure table.
    numbers : moorfat.studies.postprocess.SiteNumbers
    specs : sequence of RecordSpec
        Each configuration's base record.
    spec : moorfat.studies.spec.StudySpec
    period_type : str
        The scatter table's period (``"te"``: its bins are the energy periods).
    """
    from ..waves.scatter import wave_power_deep
    from .postprocess import fatigue_pass

    counted = {col: per_year_by_configuration(ds, exposure, col)
               for col in ("peaks_over_threshold", "end_stop_hits", "slack_events")}
    annual = numbers.annual.set_index(["configuration", "component"])
    weighted = ds["tide_fraction"].values > 0
    rows = []
    for i, (conf, rs) in enumerate(zip(spec.configurations, specs)):
        c = int(ds["configuration"].values[i])
        energy = numbers.energy.loc[c]
        row: dict[str, Any] = {"configuration": c, **{k: conf.get(k) for k in spec.swept_keys}}
        row["aep_MWh"] = float(energy["effective_energy_MWh_per_year"])
        row["aep_absorbed_MWh"] = float(energy["energy_MWh_per_year"])
        # available energy per metre of crest over the covered sea states (deep water,
        # model.md section 8) x the floater diameter: the capture-width basis
        te = ds["period"] if period_type == "te" else ds["te_achieved"]
        flux = wave_power_deep(hm0=ds["hm0"].values[i, :, 0, 0], te=te.values[i, :, 0, 0], rho=rs.environment.rho,
                               g=rs.environment.g)
        available = float(np.sum(flux * exposure["p_sea_state"].values) * SECONDS_PER_YEAR / JOULES_PER_MWH)  # MWh/m
        row["available_MWh_per_m"] = available
        row["efficiency"] = row["aep_absorbed_MWh"] / (available * 2.0 * rs.device.floater.max_radius)
        row["tide_loss"] = float(energy["tide_loss"])
        damage = annual.loc[c, "damage_per_year"]
        gov = str(damage.idxmax()) if damage.notna().any() else str(damage.index[0])
        row["annual_damage"] = float(damage.max())
        for name, v in damage.items():
            row[f"annual_damage.{name}"] = float(v)
        row["governing_component"] = gov
        life = float(annual.loc[(c, gov), "life_years"])
        row["fatigue_life_years"] = life
        row["fatigue_pass"] = fatigue_pass(life, spec.design_life_years)
        tension = ds["max_tension_N"].values[i][weighted[i]]
        row["max_tension_N"] = float(pd.Series(tension.ravel(), dtype=float).max())
        for col, name in (("peaks_over_threshold", "peaks_over_threshold_per_year"),
                          ("end_stop_hits", "end_stop_hits_per_year"), ("slack_events", "slack_events_per_year")):
            row[name] = float(counted[col].get(c, np.nan))
        rows.append(row)
    return pd.DataFrame(rows)


def damage_by_sea_state(numbers, ds: xr.Dataset) -> pd.DataFrame:
    """``damage_by_sea_state.csv``: per configuration, sea state and component the damage per year
    [1/year] (over the tide cases) and the tide-weighted mean power [W]."""
    out = []
    d = numbers.damage
    w = ds["tide_fraction"].values[0, 0, :, 0]
    for i, c in enumerate(ds["configuration"].values):
        per = d["damage_per_year"].isel(configuration=i).transpose("sea_state", "tide", "component").sum("tide")
        power = (d["mean_power"].values[i] * w[None, :]).sum(axis=1)
        for j, comp in enumerate(d["component"].values):
            out.append(pd.DataFrame({
                "configuration": int(c), "sea_state": ds["sea_state"].values, "hm0": ds["hm0"].values[i, :, 0, 0],
                "period": ds["period"].values[i, :, 0, 0], "tp": ds["tp"].values[i, :, 0, 0],
                "probability": ds["probability"].values[i, :, 0, 0], "component": str(comp),
                "damage_per_year": per.isel(component=j).values, "mean_power_W": power,
            }))
    return pd.concat(out, ignore_index=True)


def write_study(result, out: str | Path, table) -> list[str]:
    """Write the study's files into ``out`` (each atomically; the journal is already there).

    An optional table this study has none of (:data:`OPTIONAL_TABLES`) is removed if an
    earlier run left one, so the directory never mixes two studies. Returns the names written.
    """
    import shutil

    from ..output import atomic_write, write_json

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written: list[str] = []

    def csv(name: str, frame: pd.DataFrame) -> None:
        atomic_write(out / name, lambda tmp: frame.to_csv(tmp, index=False))
        written.append(name)

    csv("cases.csv", result.cases)
    csv("configurations.csv", result.configurations)
    csv("tides.csv", result.tides)
    csv("annual.csv", result.annual)
    csv("damage_by_sea_state.csv", result.damage_by_sea_state)
    if result.steps is not None:
        csv("steps.csv", result.steps)
    if result.optimal_damping is not None:
        csv("optimal_damping.csv", result.optimal_damping)
    for name, frame in (("extremes.csv", result.extremes), ("return_tension.csv", result.return_tension),
                        ("uls.csv", result.uls)):
        if frame is not None and len(frame):
            csv(name, frame)
    atomic_write(out / "study.nc", lambda tmp: result.dataset.to_netcdf(tmp, engine="h5netcdf"))
    if table.path:
        atomic_write(out / "scatter.csv", lambda tmp: shutil.copyfile(table.path, tmp))
        written.append("scatter.csv")
    write_json(out / "study.json", result.meta)
    written += ["study.nc", "study.json"]
    for name in OPTIONAL_TABLES:
        if name not in written:
            (out / name).unlink(missing_ok=True)
    return written
