"""The study object: expand, run, fold, post-process, write.

::

    from moorfat.studies import Study

    study = Study.from_toml("case-study-1.toml")
    result = study.run(out="cs1", executor="local")
    result.configurations      # pandas: one row per configuration (AEP, efficiency, damage, life, ...)
    result.cases               # pandas: one row per record
    result.dataset             # xarray over (configuration, sea_state, tide, seed)

:meth:`Study.run` only orchestrates: :func:`moorfat.studies.sweep.site_cases` per
configuration, one :func:`moorfat.studies.runner.run_records` call for all records (the
result store makes it resumable and extendable), :func:`moorfat.studies.postprocess.fold_site`
per configuration (the same fold as ``moorfat site-fatigue``, so a configuration's numbers
equal a site-fatigue run of it; the linear frequency-domain screening is folded for the
first configuration only, the cross-check of the rainflow result the report shows), then
:mod:`moorfat.studies.tradeoffs`.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import logging
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..constants import SECONDS_PER_YEAR
from ..errors import InputError
from .spec import StudySpec, load_study

logger = logging.getLogger(__name__)

__all__ = ["Study", "StudyResult"]

#: Tables of ``write_study`` that a study may not have.
OPTIONAL_TABLES = ("optimal_damping.csv", "extremes.csv", "return_tension.csv", "uls.csv", "scatter.csv")
#: Per-record columns of ``cases.csv`` after the case columns (when present).
RECORD_COLUMNS = (
    "mean_power_W", "mean_effective_power_W", "max_tension_N", "min_tension_N", "mean_tension_N", "std_tension_N",
    "end_stop_hits_upper", "end_stop_hits_lower", "slack_events", "slack_fraction", "end_stop_engaged_fraction",
    "max_snatch_tension_N", "peaks_over_threshold", "n_peaks", "low_tension_fraction", "fatigue_duration_s",
)


@dataclass
class StudyResult:
    """Tables of a finished study (the files of the output directory).

    Attributes
    ----------
    configurations : pandas.DataFrame
        One row per configuration (and the trade-off rows ``step0``/``step1``/``step2``).
    cases : pandas.DataFrame
        One row per record.
    tides, annual, damage_by_sea_state : pandas.DataFrame
        Per configuration x tide case, x component, x sea state x component.
    optimal_damping : pandas.DataFrame or None
        The damping chosen per sea state and tide by steps 1 and 2.
    dataset : xarray.Dataset
        Per-record numbers over (configuration, sea_state, tide, seed).
    meta : dict
        The content of ``study.json`` (of a reused fold: with this call's counts and times).
    sites : list of moorfat.studies.postprocess.SiteFatigue
        Each configuration's fold.
    """

    configurations: pd.DataFrame
    cases: pd.DataFrame
    tides: pd.DataFrame
    annual: pd.DataFrame
    damage_by_sea_state: pd.DataFrame
    optimal_damping: pd.DataFrame | None
    dataset: Any
    meta: dict
    sites: list
    extremes: pd.DataFrame | None = None
    return_tension: pd.DataFrame | None = None
    uls: pd.DataFrame | None = None
    #: True when the run computed nothing and the stored fold of the unchanged study was
    #: returned (:mod:`moorfat.studies.cache`): tables, evidence and report were kept.
    reused: bool = False


class Study:
    """A design study: a validated study file plus its site.

    Parameters
    ----------
    spec : StudySpec
        From :func:`moorfat.studies.spec.load_study`.
    """

    def __init__(self, spec: StudySpec) -> None:
        from ..waves.scatter import load_scatter_table

        self.spec = spec
        self._expanded = None
        self.table = load_scatter_table(spec.site)
        self.cells = self.table.cells(min_percent=spec.min_probability)
        if not self.cells:
            raise InputError("no sea state above the threshold", source=spec.source, key="study.min_probability",
                             value=spec.min_probability)
        from .spec import MAX_RECORDS

        n_tides = 1 if spec.tide == "none" else len(self.table.tide or [0]) if spec.tide == "table" else len(spec.tide)
        n_records = len(spec.configurations) * len(self.cells) * len(spec.seeds) * (n_tides + spec.mean_level_reference)
        if n_records > MAX_RECORDS:
            raise InputError(f"the study has about {n_records:.3g} records, more than {MAX_RECORDS:.3g}; reduce the sweep, "
                             "the seeds or the sea states", source=spec.source, key="study", value=n_records)
        # each configuration was validated once, when the study file was read
        self.records_by_configuration = list(spec.records)

    @classmethod
    def from_toml(cls, path: str | Path, overrides: list[str] | None = None) -> "Study":
        """Study of a TOML file (``--set`` overrides: ``study.*``, ``sweep.SECTION.KEY`` or the base configuration)."""
        return cls(load_study(path, overrides))

    # ------------------------------------------------------------------ pieces
    @property
    def tides(self):
        """The tide cases (``None`` = the table's)."""
        tide = self.spec.tide
        if tide == "none":
            return [(0.0, 1.0)]
        if tide == "table":
            return None
        return list(tide)

    def expand(self):
        """Records and case table of every configuration.

        Returns
        -------
        records : list of RecordSpec
        cases : pandas.DataFrame
            :func:`moorfat.studies.sweep.site_cases` columns plus ``configuration`` and the
            swept keys.
        parts : list of (RecordSpec, list of RecordSpec, pandas.DataFrame)
            Per configuration: its base spec, records and cases.
        """
        if self._expanded is not None:
            records, cases, parts = self._expanded
            return list(records), cases.copy(), list(parts)
        from .sweep import site_cases

        parts = []
        records: list = []
        frames = []
        for c, (conf, rs) in enumerate(zip(self.spec.configurations, self.records_by_configuration)):
            recs, cases = site_cases(rs, self.table, cells=self.cells, tides=self.tides, seeds=self.spec.seeds,
                                     tp_method=self.spec.tp_method,
                                     mean_level_reference=self.spec.mean_level_reference)
            recs = [_relabel(r, f"c{c:03d}-{r.label}") for r in recs]
            cases = cases.copy()
            cases.insert(0, "configuration", c)
            for j, key in enumerate(self.spec.swept_keys):
                cases.insert(1 + j, key, [conf.get(key)] * len(cases))
            cases["label"] = [r.label for r in recs]
            parts.append((rs, recs, cases))
            records.extend(recs)
            frames.append(cases)
        # a study is a pure function of its spec: expanded once (the CLI checks the
        # records before the run, the run uses them)
        self._expanded = (records, pd.concat(frames, ignore_index=True), parts)
        return self.expand()

    # ------------------------------------------------------------------ run
    def run(self, out: str | Path | None = None, *, executor: str | Any = "local", n_workers: int | None = None,
            scheduler: str | None = None, progress: bool = False, report: bool = False,
            evidence: bool | None = None, store: str | Path | None = None) -> StudyResult:
        """Run the study (resumable with ``out``) and fold its tables.

        With ``out`` the directory is locked for the run (:mod:`.lock`), and a rerun that
        computes no record of an unchanged study returns its stored fold (:mod:`.cache`).

        Parameters
        ----------
        out : path, optional
            Output directory: the result store and every table (see the README).
        executor : str or Executor
            ``"local"`` (process pool), ``"dask"`` (``LocalCluster`` of ``n_workers``, or
            ``scheduler``), or an executor object.
        n_workers : int, optional
            Workers (default all cores).
        scheduler : str, optional
            Address of a running dask scheduler.
        progress : bool
            Progress bar on a terminal.
        report : bool
            Also write ``report.html`` and ``report.pdf`` (needs ``out``).
        evidence : bool, optional
            Write the report's evidence (:mod:`moorfat.studies.evidence`: verification,
            the governing records' ranges, the snatch excerpt); default with ``report``.
        store : path, optional
            Directory of the result store when it is not ``out`` (the trials of an
            optimisation share one, :mod:`moorfat.studies.optimise`); only with
            ``out=None`` (nothing else is written then).

        Returns
        -------
        StudyResult
        """
        from .executors import OnDemand, executor_for
        from .runner import run_records

        t0 = time.perf_counter()
        evidence = report if evidence is None else evidence
        if store is not None and out is not None:
            raise ValueError("give out or store, not both")  # a caller's bug: the store of a study is its out
        with contextlib.ExitStack() as stack:
            if out is not None:
                from .cache import reuse_fold
                from .lock import directory_lock

                stack.enter_context(directory_lock(out))
                reused = reuse_fold(self, out, report=report, evidence=evidence)  # an unchanged finished study
                if reused is not None:
                    return reused
            records, cases, parts = self.expand()
            # one executor (one dask cluster) for the records and the contour's, started if a record needs it
            ex = stack.enter_context(OnDemand(executor_for(executor, n_workers=n_workers, scheduler=scheduler))
                                     if isinstance(executor, str) else OnDemand(executor, borrowed=True))
            run = run_records(records, out=out if store is None else store, executor=ex, progress=progress)
            return self._fold(run, cases, parts, records, ex, out=out, progress=progress, report=report,
                              evidence=evidence, t0=t0, store=store)

    def _fold(self, run, cases, parts, records, ex, *, out, progress, report, evidence, t0,
              store=None) -> StudyResult:
        """The tables of a run (and the contour's records on the same executor ``ex``)."""
        from .postprocess import fold_site
        from .tradeoffs import add_tradeoffs, pareto_front

        sites = []
        start = 0
        for c, (rs, recs, cc) in enumerate(parts):
            n = len(recs)
            site = fold_site(rs, self.table, recs, cc.drop(columns=["configuration", *self.spec.swept_keys]),
                             run.rows[start:start + n], run.keys[start:start + n], dff=self.spec.dff,
                             spectral=c == 0, tp_method=self.spec.tp_method)
            sites.append(site)
            start += n
        frame = _cases_table(cases, run, sites, self.spec)
        configurations = self._configuration_table(sites, frame)
        tides = pd.concat([s.tides.assign(configuration=c) for c, s in enumerate(sites)], ignore_index=True)
        tides = tides[["configuration", *[k for k in tides.columns if k != "configuration"]]]
        annual = pd.concat([s.annual.reset_index().assign(configuration=c) for c, s in enumerate(sites)],
                           ignore_index=True)
        annual = annual[["configuration", *[k for k in annual.columns if k != "configuration"]]]
        by_ss = _damage_by_sea_state(sites)
        configurations, optimal = add_tradeoffs(configurations, frame, by_ss, self.spec, sites)
        configurations["pareto"] = pareto_front(configurations["annual_damage"].to_numpy(dtype=float),
                                                configurations["aep_MWh"].to_numpy(dtype=float))
        loads = self._loads(frame, run, configurations, ex, out if store is None else store, progress)
        configurations = loads.pop("configurations")
        # hook (issue 23): the smallest catalogue line that passes, per configuration (studies/sizing.py)
        from .sizing import size_configurations

        configurations = size_configurations(configurations, loads.get("uls"), self.spec, self.records_by_configuration)
        frame = loads.pop("cases")
        dataset = _dataset(frame, self.spec)
        meta = self._meta(run, sites, configurations, time.perf_counter() - t0)
        meta["uls"] = loads.pop("uls_meta")
        complete = not loads.pop("n_failed_contour") and not meta["n_failed"]  # (a rerun retries failed records)
        meta["extremes"] = self.spec.extremes
        result = StudyResult(configurations=configurations, cases=frame, tides=tides, annual=annual,
                             damage_by_sea_state=by_ss, optimal_damping=optimal, dataset=dataset, meta=meta,
                             sites=sites, **loads)
        if out is not None:
            from .cache import fold_key, save_fold
            from .evidence import discard_evidence, write_evidence

            from ..report.build import discard_report, write_report

            tables = write_study(result, out, self.table)
            proofs = write_evidence(self, result, records, out) if evidence else discard_evidence(out)
            if complete:
                save_fold(out, fold_key(self, out), result, tables, proofs)
            if report:
                write_report(out)
            else:  # never a report of other tables
                discard_report(out)
        return result

    # ------------------------------------------------------------------ loads
    def _loads(self, frame, run, configurations, ex, out, progress) -> dict:
        """Extremes per cell, return tension (long term, contour), ULS; columns into ``configurations``."""
        spec = self.spec
        res = {"extremes": None, "return_tension": None, "uls": None, "uls_meta": None,
               "configurations": configurations, "cases": frame, "n_failed_contour": 0}
        if spec.extremes is None:
            return res
        from .loads import cell_extremes, contour_points, contour_records, contour_tensions, return_tensions, \
            uls_table

        opts = spec.extremes
        table, fits = cell_extremes(frame, run.rows, opts)
        returns = return_tensions(table, fits, opts)
        if opts["contour"]:
            from .runner import run_records

            rs0 = self.records_by_configuration[0]
            points, contour = contour_points(self.table, opts, tp_method=spec.tp_method,
                                             spectrum=rs0.waves.spectrum, gamma=rs0.waves.gamma)
            tides = self.tides if self.tides is not None else (self.table.tide or [(0.0, 1.0)])
            configs = list(enumerate(self.records_by_configuration))
            records, ccases = contour_records(configs, points, tides, spec.seeds)
            crun = run_records(records, out=out, executor=ex, progress=progress)
            res["n_failed_contour"] = sum(1 for r in crun.rows if r.get("error"))
            returns = pd.concat([returns, contour_tensions(ccases, crun.rows, opts, contour)], ignore_index=True)
        conf = configurations.copy()
        mpm = table.groupby("configuration")["mpm_N"].max() if len(table) else pd.Series(dtype=float)
        # the governing cell's MPM, and the design return period's tension both ways, named by the period
        conf["mpm_tension_N"] = conf["configuration"].map(lambda c: mpm.get(c, np.nan)
                                                         if isinstance(c, (int, np.integer)) else np.nan)
        rp = float(opts["design_return_period"])
        for method, col in (("long_term", f"return_tension_{rp:g}y_N"), ("contour", f"contour_tension_{rp:g}y_N")):
            if len(returns) and method in set(returns["method"]):
                sel = returns[(returns["method"] == method) & np.isclose(returns["return_period_years"], rp)]
                m = dict(zip(sel["configuration"], sel["tension_N"]))
                conf[col] = conf["configuration"].map(lambda c, m=m: m.get(c, np.nan)
                                                     if isinstance(c, (int, np.integer)) else np.nan)
        if "low_tension_fraction" in frame:
            hours = time_per_year_by_configuration(frame, "low_tension_fraction") / 3600.0
            conf["low_tension_hours_per_year"] = conf["configuration"].map(
                lambda c: hours.get(c, np.nan) if isinstance(c, (int, np.integer)) else np.nan)
        uls = None
        if spec.uls is not None:
            factors = spec.uls_factors
            uls = uls_table(conf, table, returns, factors, self.records_by_configuration[0].fatigue, opts)
            if len(uls):
                worst = uls.groupby("configuration")["utilisation"].max()
                ok = uls.groupby("configuration")["pass"].all()
                conf["uls_utilisation"] = conf["configuration"].map(lambda c: worst.get(c, np.nan)
                                                                    if isinstance(c, (int, np.integer)) else np.nan)
                conf["uls_pass"] = conf["configuration"].map(lambda c: bool(ok[c]) if isinstance(
                    c, (int, np.integer)) and c in ok else None)
            res["uls_meta"] = {"gamma_mean": factors.gamma_mean, "gamma_dyn": factors.gamma_dyn,
                               "consequence_class": factors.consequence_class, "source": factors.source,
                               "factor_set": factors.factor_set, "return_period_years": rp}
        # the cell's MPM on every record of the cell (cases.csv, study.nc)
        cases = frame.copy()
        if len(table):
            mpm = table.set_index(["configuration", "sea_state", "tide"])["mpm_N"]
            idx = pd.MultiIndex.from_frame(cases[["configuration", "sea_state", "tide"]])
            cases["mpm_N"] = mpm.reindex(idx).to_numpy()
        res.update(extremes=table, return_tension=returns, uls=uls, configurations=conf, cases=cases)
        return res

    # ------------------------------------------------------------------ tables
    def _configuration_table(self, sites, frame: pd.DataFrame) -> pd.DataFrame:
        from ..waves.scatter import wave_power_deep

        spec = self.spec
        rows = []
        counted = {col: per_year_by_configuration(frame, col)
                   for col in ("peaks_over_threshold", "end_stop_hits", "slack_events")}
        for c, (conf, site, rs) in enumerate(zip(spec.configurations, sites, self.records_by_configuration)):
            sub = frame[frame["configuration"] == c]
            weighted = sub[sub["tide_fraction"] > 0]
            row: dict[str, Any] = {"configuration": c, **{k: conf.get(k) for k in spec.swept_keys}}
            row["aep_MWh"] = site.effective_energy_MWh_per_year
            row["aep_absorbed_MWh"] = site.energy_MWh_per_year
            # available energy per metre of crest over the covered sea states (deep water,
            # model.md section 8) x the floater diameter: the capture-width basis
            first = sub.drop_duplicates("sea_state")
            te = first["period"] if self.table.period_type == "te" else first["te_achieved"]
            flux = wave_power_deep(hm0=first["hm0"].to_numpy(), te=te.to_numpy(), rho=rs.environment.rho, g=rs.environment.g)
            available = float(np.sum(flux * first["probability"].to_numpy()) * SECONDS_PER_YEAR / 3.6e9)  # MWh/m
            row["available_MWh_per_m"] = available
            row["efficiency"] = row["aep_absorbed_MWh"] / (available * 2.0 * rs.device.floater.max_radius)
            row["tide_loss"] = site.tide_loss
            damage = site.annual["damage_per_year"]
            gov = str(damage.idxmax()) if damage.notna().any() else str(damage.index[0])
            row["annual_damage"] = float(damage.max())
            for name, v in damage.items():
                row[f"annual_damage.{name}"] = float(v)
            row["governing_component"] = gov
            life = float(site.annual.loc[gov, "life_years"])
            row["fatigue_life_years"] = life
            row["fatigue_pass"] = fatigue_pass(life, spec.design_life_years)
            row["max_tension_N"] = float(weighted["max_tension_N"].max())
            for col, name in (("peaks_over_threshold", "peaks_over_threshold_per_year"),
                              ("end_stop_hits", "end_stop_hits_per_year"), ("slack_events", "slack_events_per_year")):
                row[name] = float(counted[col].get(c, np.nan))
            rows.append(row)
        return pd.DataFrame(rows)

    def _meta(self, run, sites, configurations: pd.DataFrame, wall: float) -> dict:
        from .. import __version__
        from ..sim.record import MODEL_VERSION
        from .cache import file_sha256, git_commit, input_hashes

        spec = self.spec
        base_rs = self.records_by_configuration[0]
        first = sites[0]
        tides = []
        for _, t in first.tides.iterrows():
            fp = first.cases[first.cases["tide"] == t["tide"]]["pretension_N"].iloc[0]
            tides.append({"tide": int(t["tide"]), "level_m": float(t["tide_level"]),
                          "fraction": float(t["tide_fraction"]), "reference": bool(t["reference"]),
                          "pretension_N": float(fp)})
        components = []
        for comp, signal in base_rs.fatigue:
            components.append({"name": comp.name, "curve": comp.curve.name,
                               "curve_source": getattr(comp.curve, "source", "") or "",
                               "signal": signal, "mbs_N": comp.mbs, "diameter_m": comp.diameter,
                               "grade": comp.grade, "kind": comp.kind})
        numeric = configurations[configurations["configuration"].map(lambda v: isinstance(v, (int, np.integer)))]
        gov = None
        if len(numeric):
            ci = int(numeric["annual_damage"].astype(float).idxmax())
            c = int(numeric.loc[ci, "configuration"])
            comp = str(numeric.loc[ci, "governing_component"])
            d = sites[c].damage["damage_per_year"].sel(component=comp)
            ss, td = np.unravel_index(int(np.nanargmax(d.values)), d.shape)
            gov = {"configuration": c, "component": comp, "sea_state": int(ss), "tide": int(td)}
        files = input_hashes(spec, self.table)
        hydro = base_rs.hydro_section
        if "file" in hydro:  # coefficients from a BEM result file: its files' hashes, its grid
            from ..hydro.io import content_hash, file_set

            for _, f in file_set(hydro["file"], hydro.get("format")):
                files[f.name] = file_sha256(f)
            bem = {"file": Path(str(hydro["file"])).name, "format": hydro.get("format"),
                   "content_hash": content_hash(hydro["file"], hydro.get("format")),
                   **{k: hydro.get(k) for k in ("length_scale", "omega_min", "omega_max", "n_omega") if k in hydro}}
        else:
            bem = {k: hydro.get(k) for k in ("omega_min", "omega_max", "n_omega", "panel_size", "lid")}
        return _plain({
            "name": spec.name, "description": spec.description,
            "created": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "moorfat_version": __version__, "model_version": MODEL_VERSION, "commit": git_commit(),
            "study_file": _shown_path(spec.source), "input_hashes": files,
            "site": {"name": self.table.site, "source": self.table.source, "table": spec.site if "/" not in spec.site else _shown_path(self.table.path or spec.site),
                     "period_type": self.table.period_type,
                     "covered_probability": float(sum(c.probability for c in self.cells)),
                     "n_cells_total": int(self.table.n_non_empty), "n_cells_simulated": len(self.cells),
                     "min_probability_percent": spec.min_probability},
            "tp_method": spec.tp_method, "spectrum": base_rs.waves.spectrum, "gamma": base_rs.waves.gamma,
            "n_clipped_cells": int(first.damage.attrs.get("n_clipped_cells", 0)),
            "clipped_probability": float(first.damage.attrs.get("clipped_probability", 0.0)),
            "tides": tides, "seeds": list(spec.seeds),
            "settings": {"duration_s": base_rs.settings.duration, "dt_s": base_rs.settings.dt,
                         "output_step_s": base_rs.settings.output_step or base_rs.settings.dt,
                         "ramp_duration_s": base_rs.settings.ramp_duration,
                         "radiation": base_rs.settings.radiation},
            "bem": bem,
            "design_life_years": spec.design_life_years, "dff": float(first.annual["dff"].iloc[0]),
            "dff_source": spec.dff if isinstance(spec.dff, str) else "given in the study file",
            "peak_threshold_N": spec.peak_threshold,
            "base_device": base_rs.operating_point.device_dict(),
            "components": components, "swept_keys": list(spec.swept_keys),
            "n_configurations": len(spec.configurations), "n_records": len(run.rows),
            "n_computed": run.n_computed, "n_reused": run.n_reused,
            "n_failed": int(sum(1 for r in run.rows if r.get("error"))),
            "wall_seconds": wall, "bem_seconds": run.hydro_seconds,
            "records_seconds": max(run.wall_seconds - run.hydro_seconds, 0.0),
            "governing": gov, "recommended": _recommended(configurations, spec),
            "uls": None,
        })


# ====================================================================== helpers
def _relabel(spec, label: str):
    from dataclasses import replace

    return replace(spec, label=label)


def fatigue_pass(life: float, design_life: float | None) -> bool | None:
    """``life >= design_life`` [years]; None without a design life or a life (NaN)."""
    if design_life is None or math.isnan(life):
        return None
    return bool(life >= design_life)


def _grid(cases: pd.DataFrame, values: pd.Series):
    """A per-record column over (configuration, sea_state, tide, seed), and the exposure over
    (sea_state, tide) [s/year], the same for every configuration of a study (one site, one
    set of cells and tides; checked). A table without ``configuration`` is one."""
    import xarray as xr

    cases = cases if "configuration" in cases else cases.assign(configuration=0)
    keys = ["configuration", "sea_state", "tide", "seed"]
    codes, levels = zip(*(pd.factorize(cases[k], sort=True) for k in keys))
    # the grid filled directly (as Series.to_xarray, without its MultiIndex round trip)
    grid = np.full(tuple(len(v) for v in levels), np.nan)
    grid[codes] = values.to_numpy(dtype=float)
    grid = xr.DataArray(grid, coords=dict(zip(keys, (np.asarray(v) for v in levels))), dims=keys, name="v")
    w = cases["probability"].to_numpy(dtype=float) * cases["tide_fraction"].to_numpy(dtype=float) * SECONDS_PER_YEAR
    p = np.full(grid.shape[1:3], np.nan)
    p[codes[1:3]] = w
    if not np.array_equal(p[codes[1:3]], w):
        raise ValueError("the configurations of a study weight their cells differently")  # a bug, not an input
    exposure = xr.DataArray(p, coords={k: grid[k].values for k in keys[1:3]}, dims=keys[1:3])
    return grid, exposure


def _by_configuration(cases: pd.DataFrame, column: str | None, total) -> pd.Series:
    """``total`` (dim configuration) as a Series; with ``column``, NaN where the
    configuration has no value of it."""
    out = pd.Series(np.asarray(total, dtype=float), index=np.asarray(total["configuration"].values))
    cfg = cases["configuration"] if "configuration" in cases else pd.Series(0, index=cases.index)
    if column is not None and column in cases:
        empty = cases[column].isna().groupby(cfg).all()
        out[empty.reindex(out.index, fill_value=True).to_numpy()] = np.nan
    return out


def time_per_year_by_configuration(cases: pd.DataFrame, column: str) -> pd.Series:
    """Seconds per year of a per-record fraction of time per configuration, weighted like the
    damage [s/year] (:func:`moorfat.extremes.long_term.time_per_year`)."""
    from ..extremes.long_term import time_per_year

    fraction, exposure = _grid(cases, cases[column])
    return _by_configuration(cases, None, time_per_year(fraction, exposure=exposure)["total"])


def per_year_by_configuration(cases: pd.DataFrame, column: str) -> pd.Series:
    """Occurrences per year of a per-record count, per configuration, weighted like the damage [1/year].

    ``sum_ss sum_tide mean_seeds(count) / T_record * p_ss * p_tide * SECONDS_PER_YEAR``
    (:func:`moorfat.extremes.long_term.events_per_year`, all configurations in one grid);
    ``column = "end_stop_hits"`` adds the upper and lower hits. NaN where absent.

    Returns
    -------
    pandas.Series
        Index: configuration; values [1/year].
    """
    from ..extremes.long_term import events_per_year

    configs = pd.unique(cases["configuration"]) if "configuration" in cases else np.array([0])
    if column == "end_stop_hits":
        if "end_stop_hits_upper" not in cases:
            return pd.Series(np.nan, index=configs)
        counts = cases["end_stop_hits_upper"].astype(float) + cases["end_stop_hits_lower"].astype(float)
        name = None  # summed over the records that have them, as before
    else:
        if column not in cases or cases[column].isna().all():
            return pd.Series(np.nan, index=configs)
        counts = cases[column].astype(float)
        name = column
    grid, exposure = _grid(cases, counts)
    duration, _ = _grid(cases, cases["fatigue_duration_s"])
    total = events_per_year(grid, duration=duration.mean("seed"), exposure=exposure)["total"]
    return _by_configuration(cases, name, total)


def _cases_table(cases: pd.DataFrame, run, sites, spec: StudySpec) -> pd.DataFrame:
    rows = pd.DataFrame(run.rows)
    keep = [c for c in RECORD_COLUMNS if c in rows]
    fat = [c for c in rows.columns if c.startswith("fatigue.") and c.endswith((".damage_per_record", ".n_cycles",
                                                                                ".del_N"))]
    frame = pd.concat([cases.reset_index(drop=True), rows[keep + fat].reset_index(drop=True)], axis=1)
    frame["key"] = run.keys
    from .. import __version__
    from ..sim.record import MODEL_VERSION

    frame["moorfat_version"] = __version__
    frame["model_version"] = MODEL_VERSION
    frame["error"] = rows["error"] if "error" in rows else None
    return frame


def _damage_by_sea_state(sites) -> pd.DataFrame:
    out = []
    for c, s in enumerate(sites):
        d = s.damage
        per = d["damage_per_year"].sum("tide")  # (sea_state, component)
        w = d["tide_fraction"].values
        power = (d["mean_power"].values * w[None, :]).sum(axis=1)
        for j, comp in enumerate(d["component"].values):
            out.append(pd.DataFrame({
                "configuration": c, "sea_state": d["sea_state"].values, "hm0": d["hm0"].values,
                "period": d["period"].values, "tp": d["tp"].values, "probability": d["probability"].values,
                "component": str(comp), "damage_per_year": per.isel(component=j).values, "mean_power_W": power,
            }))
    return pd.concat(out, ignore_index=True)


def _dataset(frame: pd.DataFrame, spec: StudySpec):
    """Per-record numbers over (configuration, sea_state, tide, seed)."""
    numeric = [c for c in frame.columns if c not in ("configuration", "sea_state", "tide", "seed", "label", "key",
                                                     "error", "model_version", *spec.swept_keys)
               and pd.api.types.is_numeric_dtype(frame[c])]
    ds = frame.set_index(["configuration", "sea_state", "tide", "seed"])[numeric].to_xarray()
    for key in spec.swept_keys:
        per = frame.drop_duplicates("configuration").set_index("configuration")[key]
        values = per.to_numpy()
        if values.dtype == object:
            values = values.astype(str)
        ds = ds.assign_coords({key: ("configuration", values)})
    return ds


def _recommended(configurations: pd.DataFrame, spec: StudySpec) -> dict | None:
    """The configuration (or trade-off row) of most energy whose fatigue passes (or most energy)."""
    if configurations.empty:
        return None
    ok = configurations
    reason = "the most effective annual energy"
    if spec.design_life_years is not None and "fatigue_pass" in configurations:
        passing = configurations[configurations["fatigue_pass"] == True]  # noqa: E712 (None = unknown)
        if len(passing):
            ok = passing
            reason = f"the most effective annual energy among the designs whose fatigue life reaches " \
                     f"{spec.design_life_years:g} years"
        else:
            reason = f"no design reaches the {spec.design_life_years:g}-year fatigue life; the most energy shown"
    best = ok.loc[ok["aep_MWh"].astype(float).idxmax()]
    conf = best["configuration"]
    return {"configuration": conf if isinstance(conf, str) else int(conf), "reason": reason,
            "aep_MWh": float(best["aep_MWh"]), "fatigue_life_years": float(best["fatigue_life_years"])}


def _plain(value: Any) -> Any:
    """``study.json``'s plain JSON: NaN and infinities as ``null`` (:func:`moorfat.output.plain_json`)."""
    from ..output import plain_json

    return plain_json(value, nonfinite="null")


def _shown_path(path: str) -> str:
    """A bundled example by its name ("demo.toml (bundled)"), any other file as given."""
    from ..datafiles import examples_folder

    p = Path(path)
    try:
        if p.resolve().parent == examples_folder().resolve():
            return f"{p.name} (bundled example)"
    except OSError:
        pass
    return str(path)


def write_study(result: StudyResult, out: str | Path, table) -> list[str]:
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
