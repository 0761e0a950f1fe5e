"""Post-processors of a study's fold: annual damage, seed spread, DEL, energy, tides, screening.

Each is a function of the fold (:func:`moorfat.studies.fold.fold_records`, one Dataset of
every record over configuration, sea state, tide and seed) and of its exposure table
(:func:`moorfat.studies.exposure.exposure_table`), for every configuration at once:
:func:`site_numbers` gives the annual damage of every cell, per component and
configuration the damage per year with the seed spread, DEL and life (``annual.csv``),
the energy yield and the tide table with the tide loss; :func:`spectral_site_damage` the
linear frequency-domain screening of a site. :func:`fold_site` is one configuration's
(``moorfat site-fatigue``: :class:`SiteFatigue`). Annual damage::

    D_year = sum_ss sum_tide mean_seeds(D_record) * p_ss * p_tide * SECONDS_PER_YEAR / T_record

with ``T_record`` the record length after the start-up transient. Cells left out of a
selection contribute nothing; reference tide cases (fraction 0) are reported, not weighted.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from ..constants import JOULES_PER_MWH, SECONDS_PER_YEAR
from ..sim.record import RecordSpec
from ..waves.scatter import ScatterTable, SeaStateCell
from ..model.tide import TideCase
from ..output import plain_json

logger = logging.getLogger(__name__)

__all__ = ["SiteFatigue", "SiteNumbers", "fold_site", "site_numbers", "spectral_site_damage", "tide_table",
           "tide_loss", "fatigue_pass"]


def spectral_site_damage(spec: RecordSpec, table: ScatterTable, *, cells: Sequence[SeaStateCell] | None = None,
                         tides: Sequence[TideCase | tuple[float, float]] | None = None,
                         pretensions: Sequence[float] | None = None, tp_method: str = "moments-clipped",
                         n_omega: int = 800) -> xr.Dataset:
    """Frequency-domain screening of the same site: linear tension spectra, spectral damage.

    For every sea state and tide case the dynamic tension spectrum is
    ``S_T(w) = |T(w)|^2 S_eta(w)`` with ``T`` the linear tension RAO of
    :func:`moorfat.sim.frequency_domain.response` (line impedance x heave), and its damage
    per year comes from Dirlik's and the narrow-band range distributions
    (:func:`moorfat.fatigue.dirlik_damage`, :func:`moorfat.fatigue.narrow_band_damage`),
    weighted by occurrence like the time-domain damage. No time domain is run: it takes
    a fraction of a second per geometry, and it is an independent cross-check of the
    rainflow result as long as the response stays linear (no end-stop contact, no slack,
    small surge set-down). Curves with a mean-load dependence give NaN.

    Parameters
    ----------
    spec, table, cells, tides, pretensions, tp_method
        As :func:`site_cases` (the seeds do not enter).
    n_omega : int
        Frequencies of the spectra on the ``[waves]`` band (``omega_min``..``omega_max``,
        default 0.1..3 rad/s) inside the BEM grid.

    Returns
    -------
    xarray.Dataset
        ``dirlik`` and ``narrow_band``: damage per year per sea state and tide case
        [1/year] over (``sea_state``, ``tide``, ``component``), and their sums
        ``total_dirlik``, ``total_narrow_band`` over ``component`` [1/year]; the mean
        linear PTO power ``mean_power`` per sea state and tide case [W] and the absorbed
        energy of a year over the weighted cells ``energy_J_per_year`` [J/year] (the
        screening of :mod:`moorfat.studies.screening`).
    """
    from .sweep import site_cases

    records, cases = site_cases(spec, table, cells=cells, tides=tides, seeds=(1,), pretensions=pretensions,
                                tp_method=tp_method)
    return _spectral_damage(spec, records, cases, n_omega=n_omega)


def _spectral_damage(spec: RecordSpec, records: Sequence[RecordSpec], cases: pd.DataFrame, *,
                     exposure: xr.Dataset | None = None, n_omega: int = 800) -> xr.Dataset:
    """:func:`spectral_site_damage` on the records of :func:`site_cases` (any seeds: one
    record per sea state and tide case is used), weighted by the exposure table
    (:func:`moorfat.studies.exposure.exposure_table`; default that of ``cases``)."""
    from .exposure import case_exposure
    from .pool import hydro_for_spec
    from ..fatigue.damage import dirlik_damage, narrow_band_damage
    from ..sim.frequency_domain import response
    from ..waves.spectra import spectral_density

    fraction = (case_exposure(cases) if exposure is None else exposure)["fraction"]
    first_seed = cases["seed"] == cases["seed"].iloc[0]
    records = [r for r, keep in zip(records, first_seed) if keep]
    cases = cases[first_seed]
    waves = spec.waves  # a SeaState (site_cases checked it)
    kind, gamma = waves.spectrum, waves.gamma
    names = [comp.name for comp, _ in spec.fatigue]
    n_ss, n_tide = int(cases["sea_state"].max()) + 1, int(cases["tide"].max()) + 1
    dk = np.full((n_ss, n_tide, len(names)), np.nan)
    nb = np.full_like(dk, np.nan)
    power = np.full((n_ss, n_tide), np.nan)
    exposed = np.zeros((n_ss, n_tide))
    response_by_tide: dict[int, Any] = {}
    for rec, (_, case) in zip(records, cases.iterrows()):
        i, k = int(case["sea_state"]), int(case["tide"])
        if k not in response_by_tide:
            hydro = hydro_for_spec(rec)
            lo = max(float(waves.omega_min), float(hydro.omega[0]))
            hi = min(float(waves.omega_max), float(hydro.omega[-1]))
            w = np.linspace(lo, hi, int(n_omega))
            fr = response(rec.operating_point, hydro, w)
            response_by_tide[k] = (w, fr.tension, fr.power)
        w, rao, unit_power = response_by_tide[k]
        kw = {} if gamma is None else {"gamma": float(gamma)}
        s_eta = spectral_density(w, kind=kind, hm0=float(case["hm0"]), tp=float(case["tp"]), **kw)
        f, psd = w / (2.0 * np.pi), np.abs(rao) ** 2 * s_eta * 2.0 * np.pi  # [Hz], [N^2/Hz]
        weight = float(fraction.sel(sea_state=i, tide=k))
        power[i, k] = float(np.trapezoid(unit_power * 2.0 * s_eta, w))  # a^2 = 2 S dw [W]
        exposed[i, k] = weight
        for j, (comp, _) in enumerate(spec.fatigue):
            if comp.curve.mean_load_slope:
                continue
            dk[i, k, j] = dirlik_damage(f, psd, curve=comp, duration=SECONDS_PER_YEAR) * weight
            nb[i, k, j] = narrow_band_damage(f, psd, curve=comp, duration=SECONDS_PER_YEAR) * weight
    dims = ("sea_state", "tide", "component")
    coords = {"sea_state": np.arange(n_ss), "tide": np.arange(n_tide), "component": names}
    out = xr.Dataset({
        "dirlik": (dims, dk, {"long_name": "Dirlik damage per year (linear frequency domain)", "units": "1/year"}),
        "narrow_band": (dims, nb, {"long_name": "narrow-band damage per year (linear frequency domain)",
                                   "units": "1/year"}),
    }, coords=coords)
    out["mean_power"] = (dims[:2], power, {"long_name": "mean PTO power (linear frequency domain)", "units": "W"})
    out["energy_J_per_year"] = ((), float(np.nansum(power * exposed)) * SECONDS_PER_YEAR,
                                {"long_name": "absorbed PTO energy per year (linear frequency domain)",
                                 "units": "J/year"})
    out["total_dirlik"] = out["dirlik"].sum(("sea_state", "tide"), skipna=False)
    out["total_narrow_band"] = out["narrow_band"].sum(("sea_state", "tide"), skipna=False)
    return out


@dataclass(frozen=True)
class SiteFatigue:
    """Result of :func:`run_site_fatigue`.

    Attributes
    ----------
    cases : pandas.DataFrame
        One row per record: the columns of :func:`site_cases`, the record's summary
        (``mean_power_W`` [W], ``max_tension_N`` [N], ...), ``fatigue_duration_s`` [s],
        ``fatigue.NAME.damage_per_record`` [-], ``fatigue.NAME.n_cycles``,
        ``fatigue.NAME.del_N`` [N] per component, ``error`` and ``key``.
    damage : xarray.Dataset
        Over ``sea_state`` (with ``hm0``, ``tp``, ``period``, ``probability``), ``tide``
        (``tide_level``, ``tide_fraction``) and ``component``: ``damage_mean`` and
        ``damage_std`` over seeds [-], ``damage_per_year`` [1/year],
        ``total_damage_per_year`` [1/year], ``record_damage`` (also over ``seed``) [-],
        ``duration`` [s] per sea state.
    annual : pandas.DataFrame
        Per component (index): ``damage_per_year`` [1/year] (NaN if a record failed),
        ``seed_cov`` (root-sum-square
        of the seeds' standard errors over the weighted cells, relative to the total;
        NaN for one seed) [-], ``dff`` [-], ``life_years`` (``1 / (DFF D_year)``; with
        DFF = 1 when none is given) [years], ``curve``, ``signal``, and the DEL of one
        year of operation ``del_N`` [N] (tension range; ``(sum_cases w M / n_ref)^(1/m)``
        over the records' load moments ``M = sum n S^m``) with its ``del_m`` and
        ``del_n_ref`` (``fatigue.n_ref``, default 1 Hz x one year); with ``spectral``,
        ``damage_per_year_dirlik`` and ``damage_per_year_narrow_band`` [1/year], the
        linear frequency-domain screening (:func:`spectral_site_damage`).
    energy_MWh_per_year : float
        Mean absorbed PTO energy per year over the covered sea states and tides
        [MWh/year] (``mean_power_W`` weighted like the damage).
    effective_energy_MWh_per_year : float
        The same for the effective power (after the loss factor and the rated-power
        cap, ``mean_effective_power_W``) [MWh/year].
    covered_probability : float
        Sum of the selected cells' occurrence [-].
    tides : pandas.DataFrame
        One row per tide case (:func:`tide_table`): ``tide``, ``tide_level`` [m],
        ``tide_fraction`` [-], ``reference``, ``static_stroke_m`` [m],
        ``energy_MWh_per_year`` and ``effective_energy_MWh_per_year`` [MWh/year] (as if
        the device spent the whole year at that level), ``end_stop_hits_per_year``.
    tide_loss : float
        ``1 - E_weighted / E_mean_level`` of the effective energy [-] when a reference
        case at the mean level is present, else NaN.
    n_computed, n_reused, n_failed : int
        Records run now, taken from the journal, failed.
    wall_seconds : float
        Wall time of the call [s].
    """

    cases: pd.DataFrame
    damage: xr.Dataset
    annual: pd.DataFrame
    energy_MWh_per_year: float
    effective_energy_MWh_per_year: float
    covered_probability: float
    n_computed: int
    n_reused: int
    n_failed: int
    wall_seconds: float
    tides: pd.DataFrame | None = None
    tide_loss: float = float("nan")

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON summary (the content of ``site_fatigue.json``)."""
        def num(v):
            return plain_json(float(v), nonfinite="null")

        comps = {}
        for name, r in self.annual.iterrows():
            comps[str(name)] = {
                "damage_per_year": num(r["damage_per_year"]),
                "seed_cov": num(r["seed_cov"]),
                "dff": num(r["dff"]),
                "life_years": num(r["life_years"]),
                "curve": str(r["curve"]),
                "signal": str(r["signal"]),
                "damage_per_year_dirlik": num(r.get("damage_per_year_dirlik", float("nan"))),
                "damage_per_year_narrow_band": num(r.get("damage_per_year_narrow_band", float("nan"))),
                "del_N": num(r["del_N"]),
                "del_m": num(r["del_m"]),
                "del_n_ref": num(r["del_n_ref"]),
            }
        return {
            "components": comps,
            "energy_MWh_per_year": num(self.energy_MWh_per_year),
            "effective_energy_MWh_per_year": num(self.effective_energy_MWh_per_year),
            "covered_probability": num(self.covered_probability),
            "n_records": int(len(self.cases)),
            "n_computed": self.n_computed,
            "n_reused": self.n_reused,
            "n_failed": self.n_failed,
            "complete": self.n_failed == 0,
            "n_sea_states": int(self.damage.sizes["sea_state"]),
            "n_tides": int(self.damage.sizes["tide"]),
            "seeds": [int(s) for s in self.damage["seed"].values],
            "wall_seconds": self.wall_seconds,
            "tide_loss": num(self.tide_loss),
            "tides": [] if self.tides is None else [
                {k: (bool(v) if k == "reference" else num(v)) for k, v in r.items()}
                for r in self.tides.to_dict("records")],
            **{k: v for k, v in self.damage.attrs.items()},
        }


def tide_table(frame: pd.DataFrame, p_ss: np.ndarray, tide_first: pd.DataFrame, power: np.ndarray,
               effective: np.ndarray, hits_up: np.ndarray, hits_lo: np.ndarray, duration: np.ndarray) -> pd.DataFrame:
    """Energy and stop hits per tide case, as if the device spent the year at each level.

    Parameters
    ----------
    frame : pandas.DataFrame
        The records (unused columns ignored).
    p_ss : numpy.ndarray
        Occurrence of each sea state, shape (n_sea_state,) [-].
    tide_first : pandas.DataFrame
        One row per tide case (``tide_level``, ``tide_fraction``, ``static_stroke_m``).
    power, effective : numpy.ndarray
        Seed-mean absorbed and effective power, shape (n_sea_state, n_tide) [W].
    hits_up, hits_lo : numpy.ndarray
        Stop hits per record, shape (n_sea_state, n_tide, n_seed) [-].
    duration : numpy.ndarray
        Record length after the transient per sea state, shape (n_sea_state,) [s].

    Returns
    -------
    pandas.DataFrame
    """
    year = SECONDS_PER_YEAR / JOULES_PER_MWH
    hits = (np.nanmean(hits_up + hits_lo, axis=2) / duration[:, None]) * SECONDS_PER_YEAR
    rows = []
    for k, (_, t) in enumerate(tide_first.iterrows()):
        rows.append({
            "tide": k, "tide_level": float(t["tide_level"]), "tide_fraction": float(t["tide_fraction"]),
            "reference": bool(float(t["tide_fraction"]) == 0.0),
            "static_stroke_m": float(t.get("static_stroke_m", 0.0)),
            "energy_MWh_per_year": float(np.sum(power[:, k] * p_ss) * year),
            "effective_energy_MWh_per_year": float(np.sum(effective[:, k] * p_ss) * year),
            "end_stop_hits_per_year": float(np.sum(hits[:, k] * p_ss)),
        })
    return pd.DataFrame(rows)


def tide_loss(tides: pd.DataFrame, column: str = "effective_energy_MWh_per_year") -> float:
    """Tide loss ``1 - E_weighted / E_mean_level`` [-] from a :func:`tide_table`.

    ``E_weighted`` weights the cases by their fractions; ``E_mean_level`` is the case at
    level 0. NaN without a mean-level case or when it has no energy.
    """
    mean = tides[tides["tide_level"] == 0.0]
    if mean.empty or not float(mean[column].iloc[0]) > 0:
        return float("nan")
    weighted = float((tides[column] * tides["tide_fraction"]).sum())
    return 1.0 - weighted / float(mean[column].iloc[0])


def fatigue_pass(life: float, design_life: float | None) -> bool | None:
    """``life >= design_life`` [years]; None without a design life or a life (NaN)."""
    if design_life is None or math.isnan(life):
        return None
    return bool(life >= design_life)


@dataclass(frozen=True)
class SiteNumbers:
    """The annual numbers of every configuration of a fold (:func:`site_numbers`).

    Attributes
    ----------
    damage : xarray.Dataset
        Over ``configuration``, ``sea_state``, ``tide``, ``component`` (and ``seed``):
        ``damage_mean``, ``damage_std`` [-], ``damage_per_year`` [1/year],
        ``total_damage_per_year`` [1/year], ``record_damage`` [-], ``duration`` (per
        configuration and sea state) [s], ``mean_power`` (seed mean, per cell) [W].
    annual : pandas.DataFrame
        Per configuration and component: the columns of ``annual.csv``
        (:class:`SiteFatigue` ``annual``).
    energy : pandas.DataFrame
        Per configuration (index): ``energy_MWh_per_year``, ``effective_energy_MWh_per_year``
        [MWh/year], ``tide_loss``, ``covered_probability``, ``n_clipped_cells``,
        ``clipped_probability``, ``n_failed``.
    tides : pandas.DataFrame
        Per configuration and tide case: :func:`tide_table` with ``configuration``.
    """

    damage: xr.Dataset
    annual: pd.DataFrame
    energy: pd.DataFrame
    tides: pd.DataFrame


def _durations(ds: xr.Dataset) -> np.ndarray:
    """Record length after the transient per configuration and sea state [s], shape (n_conf, n_ss).

    It depends on the sea state only (the ramp follows Tp)."""
    n_c, n_ss = ds.sizes["configuration"], ds.sizes["sea_state"]
    if "fatigue_duration_s" not in ds:
        return np.full((n_c, n_ss), np.nan)
    out = np.full((n_c, n_ss), np.nan)
    for c in range(n_c):
        dur = ds["fatigue_duration_s"].values[c].astype(float).reshape(n_ss, -1)
        if np.isfinite(dur).any():
            out[c] = np.nanmax(dur, axis=1)
            if np.any(out[c] - np.nanmin(dur, axis=1) > 1e-9):  # pragma: no cover - a bug
                raise RuntimeError("records of one sea state have different lengths; cannot weight them")
    return out


def site_numbers(ds: xr.Dataset, exposure: xr.Dataset, specs: Sequence[RecordSpec], *, dff: float = 1.0
                 ) -> SiteNumbers:
    """Annual damage, seed spread, DEL, life, energy and tides of every configuration of a fold.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`moorfat.studies.fold.fold_records` (its ``component`` the components of ``specs``).
    exposure : xarray.Dataset
        :func:`moorfat.studies.exposure.exposure_table` of ``ds``.
    specs : sequence of RecordSpec
        Each configuration's base record: its fatigue components and options.
    dff : float
        Design fatigue factor [-].

    Returns
    -------
    SiteNumbers
    """
    from ..fatigue.damage import fatigue_life, site_annual_damage
    from .exposure import per_year

    configs = [int(c) for c in ds["configuration"].values]
    n_ss = ds.sizes["sea_state"]
    p_ss, p_tide = exposure["p_sea_state"], exposure["p_tide"]
    weight = exposure["fraction"].values  # (sea_state, tide)
    duration = xr.DataArray(_durations(ds), dims=("configuration", "sea_state"),
                            coords={"configuration": ds["configuration"].values, "sea_state": ds["sea_state"].values})
    record = ds["damage_per_record"].transpose("configuration", "sea_state", "tide", "seed", "component")
    out = site_annual_damage(record, p_sea_state=p_ss, p_tide=p_tide, duration=duration)
    out["record_damage"] = record.assign_attrs(long_name="record damage", units="1")
    out["duration"] = duration.assign_attrs(long_name="record length after the transient", units="s")
    power = np.mean(ds["mean_power_W"].values.astype(float), axis=3)  # (configuration, sea_state, tide)
    effective = np.mean(ds["mean_effective_power_W"].values.astype(float), axis=3)
    out["mean_power"] = xr.DataArray(power, dims=("configuration", "sea_state", "tide")).assign_attrs(units="W")
    # spread over seeds: standard error of each weighted cell, summed in quadrature
    n_seeds = ds.sizes["seed"]
    if n_seeds > 1:
        se = per_year(out["damage_std"] / math.sqrt(n_seeds), exposure, duration)
        se_total = np.sqrt((se ** 2).sum(("sea_state", "tide")))
    else:
        se_total = xr.full_like(out["total_damage_per_year"], np.nan)
    # DEL of one year of operation: the year's load moment sum mean_seeds(M) p_ss p_tide
    # year / T over n_ref cycles (fatigue.n_ref, default 1 Hz x one year)
    moment = ds["load_moment"].transpose(*record.dims)
    moment_year = per_year(moment.mean("seed"), exposure, duration).sum(("sea_state", "tide"))
    failed = ds["failed"].values.reshape(len(configs), -1).any(axis=1)
    total = out["total_damage_per_year"].transpose("configuration", "component").values
    se_total = se_total.transpose("configuration", "component").values
    moment_year = moment_year.transpose("configuration", "component").values
    slopes = ds["del_m"].values.reshape(len(configs), -1, ds.sizes["component"])  # records in their order
    annual, energy, tides = [], [], []
    for i, (c, spec) in enumerate(zip(configs, specs)):
        n_ref_year = dict(spec.fatigue_options).get("n_ref") or SECONDS_PER_YEAR * 1.0
        for j, (comp, signal) in enumerate(spec.fatigue):
            m = slopes[i, :, j]
            slope = float(m[~np.isnan(m)][0]) if (~np.isnan(m)).any() else float("nan")
            # no number rather than a wrong one: a failed record leaves its sea state out
            d_year = float(total[i, j]) if not failed[i] else float("nan")
            annual.append({
                "configuration": c, "component": comp.name, "damage_per_year": d_year,
                "seed_cov": float(se_total[i, j]) / d_year if d_year > 0 else float("nan"),
                "dff": dff, "life_years": fatigue_life(d_year, dff=dff) if math.isfinite(d_year) else np.nan,
                "curve": comp.curve.name, "signal": signal,
                "del_N": (float(moment_year[i, j]) / n_ref_year) ** (1.0 / slope) if not failed[i] else float("nan"),
                "del_m": slope, "del_n_ref": float(n_ref_year),
            })
        tides_c = tide_table(None, p_ss.to_numpy(), _tide_first(ds, i), power[i], effective[i],
                             ds["end_stop_hits_upper"].values[i].astype(float),
                             ds["end_stop_hits_lower"].values[i].astype(float), duration.values[i])
        tides.append(tides_c.assign(configuration=c))
        clipped = ds["clipped"].values[i, :, 0, 0].astype(bool) if "clipped" in ds else np.zeros(n_ss, bool)
        probability = ds["probability"].values[i, :, 0, 0]
        energy.append({
            "configuration": c,
            "energy_MWh_per_year": float(np.sum(power[i] * weight) * SECONDS_PER_YEAR / JOULES_PER_MWH),
            "effective_energy_MWh_per_year": float(np.sum(effective[i] * weight) * SECONDS_PER_YEAR
                                                   / JOULES_PER_MWH),
            "tide_loss": tide_loss(tides_c), "covered_probability": float(p_ss.sum()),
            "n_clipped_cells": int(clipped.sum()), "clipped_probability": float(probability[clipped].sum()),
            "n_failed": int(ds["failed"].values[i].sum()),
        })
    tides = pd.concat(tides, ignore_index=True)
    tides = tides[["configuration", *[k for k in tides.columns if k != "configuration"]]]
    return SiteNumbers(damage=out, annual=pd.DataFrame(annual), energy=pd.DataFrame(energy).set_index("configuration"),
                       tides=tides)


def _tide_first(ds: xr.Dataset, i: int) -> pd.DataFrame:
    """The ``i``-th configuration's tide cases: ``tide_level``, ``tide_fraction``, ``static_stroke_m``."""
    cols = {k: ds[k].values[i, 0, :, 0] for k in ("tide_level", "tide_fraction", "static_stroke_m") if k in ds}
    return pd.DataFrame(cols, index=pd.Index(ds["tide"].values, name="tide"))


def fold_site(spec: RecordSpec, table: ScatterTable, records: Sequence[RecordSpec], cases: pd.DataFrame,
              rows: Sequence[dict], keys: Sequence[str], *, dff: float | str | None = None, spectral: bool = True,
              tp_method: str = "moments-clipped", n_computed: int = 0, n_reused: int = 0,
              wall_seconds: float = float("nan")) -> SiteFatigue:
    """Fold one configuration's records over a site into its annual numbers.

    Parameters
    ----------
    spec : RecordSpec
        The configuration (its fatigue components and options).
    table : ScatterTable
        The site.
    records, cases
        Output of :func:`moorfat.studies.sweep.site_cases`.
    rows : sequence of dict
        The records' result rows, in the records' order (:func:`moorfat.studies.runner.run_records`).
    keys : sequence of str
        The records' keys.
    dff : float or str, optional
        Design fatigue factor [-] or its key in the DFF data file (default 1).
    spectral : bool
        Add the linear frequency-domain screening (:func:`spectral_site_damage`).
    tp_method : str
        The Te -> Tp conversion used (recorded).
    n_computed, n_reused : int
        Records run now / taken from the store (recorded).
    wall_seconds : float
        Wall time of the run [s] (recorded).

    Returns
    -------
    SiteFatigue
    """
    from .. import _version
    from ..fatigue.damage import resolve_dff
    from ..sim.reducers import RecordResult, flat_row
    from .exposure import exposure_table
    from .fold import fold_records

    dff_value = 1.0 if dff is None else resolve_dff(dff)
    results = [None if r.get("error") else RecordResult.from_dict(r) for r in rows]
    ds = fold_records(cases, results, components=[comp.name for comp, _ in spec.fatigue])
    exposure = exposure_table(ds)
    numbers = site_numbers(ds, exposure, [spec], dff=dff_value)
    frame = pd.DataFrame([flat_row(r) for r in rows])
    frame = pd.concat([cases, frame.drop(columns=[c for c in frame if c in cases or c == "index"])], axis=1)
    frame["key"] = keys
    if "error" not in frame:
        frame["error"] = None
    first = cases.drop_duplicates("sea_state").set_index("sea_state").sort_index()
    tide_first = cases.drop_duplicates("tide").set_index("tide").sort_index()
    damage = numbers.damage.isel(configuration=0, drop=True).assign_coords({
        "hm0": ("sea_state", first["hm0"].to_numpy(), {"units": "m"}),
        "period": ("sea_state", first["period"].to_numpy(), {"units": "s", "long_name": f"{table.period_label} bin"}),
        "tp": ("sea_state", first["tp"].to_numpy(), {"units": "s"}),
        "probability": ("sea_state", first["probability"].to_numpy(), {"units": "1"}),
        "tide_level": ("tide", tide_first["tide_level"].to_numpy(), {"units": "m"}),
        "tide_fraction": ("tide", tide_first["tide_fraction"].to_numpy(), {"units": "1"}),
    })
    energy = numbers.energy.loc[0]
    damage.attrs.update({
        "site": table.site, "table": table.path or table.name, "table_source": table.source,
        "spectrum": cases.attrs.get("spectrum", ""), "tp_method": tp_method, "config_file": spec.source,
        "moorfat_version": _version.__version__, "seconds_per_year": SECONDS_PER_YEAR,
        "n_clipped_cells": int(energy["n_clipped_cells"]), "clipped_probability": float(energy["clipped_probability"]),
    })
    annual = numbers.annual.drop(columns="configuration").set_index("component")
    if spectral:
        fd = _spectral_damage(spec, records, cases, exposure=exposure)
        annual["damage_per_year_dirlik"] = fd["total_dirlik"].values
        annual["damage_per_year_narrow_band"] = fd["total_narrow_band"].values
        damage["damage_per_year_dirlik"] = fd["dirlik"].assign_coords(damage["damage_per_year"].coords)
        damage["damage_per_year_narrow_band"] = fd["narrow_band"].assign_coords(damage["damage_per_year"].coords)
    tides = numbers.tides.drop(columns="configuration")
    return SiteFatigue(cases=frame, damage=damage, annual=annual, energy_MWh_per_year=float(energy["energy_MWh_per_year"]),
                       effective_energy_MWh_per_year=float(energy["effective_energy_MWh_per_year"]),
                       covered_probability=float(energy["covered_probability"]), n_computed=n_computed,
                       n_reused=n_reused, n_failed=int(frame["error"].notna().sum()), wall_seconds=wall_seconds,
                       tides=tides, tide_loss=float(energy["tide_loss"]))
