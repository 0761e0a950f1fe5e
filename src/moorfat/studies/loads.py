"""Extreme loads of a study: short-term extremes per cell, return tension two ways, the ULS check.

With an ``[extremes]`` table the records keep their tension peaks (the workers reduce each
record to a :class:`moorfat.extremes.PeakSample`) and, per configuration x sea state x tide
case, the seeds' peaks are pooled and fitted (:func:`moorfat.extremes.short_term_extremes`:
Weibull of the peaks, Gumbel of the storm maximum, MPM = its 37 % quantile). From them:

* the **long-term** N-year return tension (:func:`moorfat.extremes.long_term.long_term_return_tension`)
  over the simulated cells weighted by their exposure ``p_ss p_tide year`` (the study's
  exposure table, :mod:`moorfat.studies.exposure`);
* the **environmental-contour** value (``contour = true``): an IFORM contour of the
  design return period on a joint Hs-T model fitted to the scatter table, its design sea
  states simulated for every configuration, tide case and seed, the largest MPM;
* with a ``[uls]`` table the **ULS check** per component:
  ``T_d = gamma_mean T_mean + gamma_dyn (T_c - T_mean) <= S_C``, with ``T_c`` the
  long-term return tension of the design return period and ``T_mean`` the mean tension of
  the cell that governs it (the largest MPM).

``[extremes]`` keys (all optional): ``storm_duration`` [s] (10800), ``n_parameters`` (3),
``method`` (``mle``), ``tail_quantile`` (fit only the peaks above this quantile of each
cell's peaks, for stop and slack snatch mixtures), ``n_bootstrap`` (0),
``return_periods`` [years] ([1, 50, 100]), ``design_return_period`` [years] (50),
``low_tension_threshold_N`` [N], ``contour`` (false), ``contour_points`` (5).
"""

from __future__ import annotations

import logging
import math
import re
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from ..constants import SECONDS_PER_HOUR
from ..errors import InputError

if TYPE_CHECKING:
    from ..extremes.short_term import PeakSample, ShortTermExtremes

logger = logging.getLogger(__name__)

__all__ = ["EXTREMES_DEFAULTS", "fit_cell", "cell_extremes", "return_tensions", "contour_records",
           "contour_tensions", "uls_table", "study_loads"]

#: Defaults of a study's ``[extremes]`` table (the options dict this stage reads; the keys'
#: types and ranges are :func:`moorfat.inputs.schema.extremes_fields`).
EXTREMES_DEFAULTS: dict[str, Any] = {
    "storm_duration": 10800.0, "n_parameters": 3, "method": "mle", "tail_quantile": None, "n_bootstrap": 0,
    "return_periods": [1.0, 50.0, 100.0], "design_return_period": 50.0, "low_tension_threshold_N": None,
    "contour": False, "contour_points": 5,
}


def fit_cell(sample: PeakSample, opts: dict) -> ShortTermExtremes:
    """Short-term extremes of one cell's pooled peaks with the ``[extremes]`` choices.

    Parameters
    ----------
    sample : moorfat.extremes.PeakSample
        The seeds' peaks pooled (:func:`moorfat.extremes.pool_peaks`).
    opts : dict
        The ``[extremes]`` options (:attr:`moorfat.studies.spec.StudySpec.extremes`): ``storm_duration`` [s],
        ``n_parameters``, ``method``, ``tail_quantile`` (an upper-tail fit, 2-parameter
        MLE, above this quantile of the cell's peaks) and ``n_bootstrap``.

    Returns
    -------
    moorfat.extremes.ShortTermExtremes
    """
    from ..extremes.short_term import short_term_extremes

    threshold = None
    if opts["tail_quantile"] is not None and sample.n_peaks:
        threshold = float(np.quantile(sample.peaks, opts["tail_quantile"]))
    kw = {"n_parameters": 2, "method": "mle"} if threshold is not None else {
        "n_parameters": int(opts["n_parameters"]), "method": opts["method"]}
    return short_term_extremes(sample, storm_duration=float(opts["storm_duration"]), threshold=threshold,
                               n_bootstrap=int(opts["n_bootstrap"]), **kw)


def _fit(samples: list, opts: dict):
    from ..extremes.short_term import pool_peaks

    return fit_cell(pool_peaks(samples), opts)


def _fit_job(job):
    import warnings

    samples, opts = job
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # overflow of a runaway fit: judged below
            ext = _fit(samples, opts)
    except (InputError, ValueError, ArithmeticError) as exc:  # a cell whose peaks no Weibull fits
        return None, f"{type(exc).__name__}: {exc}"
    if not (math.isfinite(ext.mpm) and math.isfinite(ext.q90)):
        return None, (f"the fitted Weibull (shape {ext.weibull.shape:.3g}) extrapolates to an unbounded storm "
                      "maximum (a snatch mixture: fit the upper tail, extremes.tail_quantile)")
    return ext, None


def _fit_all(jobs: list) -> list:
    """The cells' fits, on all cores when there are many (each is independent)."""
    from .pool import default_workers

    n = default_workers()
    # an upper-tail fit takes about 0.4 ms (profiled likelihood): a pool only pays for
    # bootstrap resamples or the general 3-parameter search
    opts = jobs[0][1] if jobs else None  # every cell of a study shares the options
    heavy = opts is not None and (opts["n_bootstrap"] > 0 or opts["tail_quantile"] is None)
    if len(jobs) < 200 or n < 2 or not heavy:
        return [_fit_job(j) for j in jobs]
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn")
    with ProcessPoolExecutor(n, mp_context=ctx) as pool:
        return list(pool.map(_fit_job, jobs, chunksize=max(1, len(jobs) // (8 * n))))


def cell_extremes(frame: pd.DataFrame, peaks: list, opts: dict, *, exposure=None,
                  group: tuple = ("configuration", "sea_state", "tide"),
                  unfitted_note: str = "each listed with its reason in the extremes table"
                  ) -> tuple[pd.DataFrame, dict]:
    """Short-term extremes of every cell from the records' peaks.

    Parameters
    ----------
    frame : pandas.DataFrame
        The case table (one row per record, aligned with ``peaks``).
    peaks : list of moorfat.extremes.PeakSample or None
        Each record's peaks (:attr:`moorfat.sim.reducers.RecordResult.peaks`; ``None``: none).
    opts : dict
        the study's ``[extremes]`` options (:attr:`moorfat.studies.spec.StudySpec.extremes`).
    exposure : xarray.DataArray, optional
        The cells' exposure [s/year] over (``sea_state``, ``tide``)
        (:func:`moorfat.studies.exposure.exposure_table` ``seconds``); without it (the
        contour's design points, not cells of the site) ``exposure_s`` is 0.
    unfitted_note : str
        What becomes of the cells no Weibull fits, for the one log line that counts them.

    Returns
    -------
    table : pandas.DataFrame
        One row per cell: the group keys, ``hm0``, ``tp``, ``probability``,
        ``tide_fraction``, ``exposure_s`` [s/year] and the
        :meth:`moorfat.extremes.ShortTermExtremes.summary` columns.
    fits : dict
        Cell key -> :class:`moorfat.extremes.ShortTermExtremes`.
    """
    out, fits = [], {}
    unfitted: dict[str, int] = {}
    idx = frame.groupby(list(group), sort=True).indices
    jobs = [(key, where, [peaks[i] for i in where if peaks[i] is not None]) for key, where in idx.items()]
    jobs = [j for j in jobs if j[2]]
    results = _fit_all([(samples, opts) for _, _, samples in jobs])
    seconds = {} if exposure is None else {
        (int(ss), int(t)): float(v) for ss, row in zip(exposure["sea_state"].values, exposure.transpose(
            "sea_state", "tide").values) for t, v in zip(exposure["tide"].values, row)}
    for (key, where, _), (ext, error) in zip(jobs, results):
        first = frame.iloc[where[0]]
        row = dict(zip(group, key))
        row.update({"hm0": float(first["hm0"]), "tp": float(first["tp"]),
                    "probability": float(first.get("probability", np.nan)),
                    "tide_fraction": float(first.get("tide_fraction", np.nan))})
        if ext is None:  # listed with the reason, never dropped silently
            logger.debug("extremes of cell %s not fitted: %s", key, error)
            reason = re.sub(r" = [^:]*:", ":", str(error), count=1)  # the rule, without the cell's value
            unfitted[reason] = unfitted.get(reason, 0) + 1
            row.update({"mpm_N": np.nan, "warnings": f"not fitted: {error}"})
        row["exposure_s"] = 0.0 if exposure is None else seconds[(int(first["sea_state"]), int(first["tide"]))]
        if ext is not None:
            fits[key] = ext
            row.update(ext.summary())
        out.append(row)
    if unfitted:
        # one line for the log, the cells with their reasons in the table (extremes.csv)
        reasons = "; ".join(f"{n} x {text}" for text, n in sorted(unfitted.items(), key=lambda kv: -kv[1])[:3])
        more = f"; {len(unfitted) - 3} other reason(s)" if len(unfitted) > 3 else ""
        logger.warning("extremes of %d of %d cells not fitted (%s): %s%s", sum(unfitted.values()), len(jobs),
                       unfitted_note, reasons, more)
    return pd.DataFrame(out), fits


def return_tensions(table: pd.DataFrame, fits: dict, opts: dict) -> pd.DataFrame:
    """Long-term return tension per configuration over its weighted cells.

    Returns
    -------
    pandas.DataFrame
        ``configuration``, ``return_period_years``, ``method`` (``long_term``), ``tension_N``,
        ``exposure_covered`` and the governing cell.
    """
    from ..extremes.long_term import long_term_return_tension

    out = []
    for c, g in table.groupby("configuration"):
        g = g[(g["exposure_s"] > 0) & g["mpm_N"].notna()]  # cells that could not be fitted are left out
        if g.empty:
            continue
        storms = [fits[(c, int(r["sea_state"]), int(r["tide"]))].storm for _, r in g.iterrows()]
        rt = long_term_return_tension(storms, exposure=g["exposure_s"].to_numpy(),
                                      return_periods=tuple(opts["return_periods"]))
        rt.insert(0, "configuration", c)
        out.append(rt)
    return pd.concat(out, ignore_index=True) if out else pd.DataFrame()


def contour_points(table, opts: dict, *, tp_method: str, spectrum: str, gamma) -> pd.DataFrame:
    """Design sea states on the IFORM contour of the design return period (one per point).

    Returns
    -------
    pandas.DataFrame
        ``point``, ``hs`` [m], ``period`` [s] (the table's period type), ``tp`` [s].
    """
    from ..extremes.long_term import contour_design_points, fit_joint_model, iform_contour
    from ..waves.spectra import SeaState

    model = fit_joint_model(table)
    contour = iform_contour(model, return_period=float(opts["design_return_period"]),
                            state_duration=float(opts["storm_duration"]))
    pts = contour_design_points(contour, n_points=int(opts["contour_points"]))
    tps = []
    for _, p in pts.iterrows():
        if table.period_type == "te":
            tps.append(SeaState.from_te(hs=p["hs"], te=p["period"], spectrum=spectrum, tp_method=tp_method,
                                        gamma=gamma).tp)
        elif table.period_type == "tp":
            tps.append(float(p["period"]))
        else:
            from ..waves.spectra import peak_period

            name = "t02" if table.period_type == "tz" else "t01"
            tps.append(peak_period(kind=spectrum, hm0=float(p["hs"]), gamma=gamma, **{name: float(p["period"])}))
    pts = pts.copy()
    pts["tp"] = tps
    return pts, contour


def contour_records(configs: list, points: pd.DataFrame, tides: list, seeds) -> tuple[list, pd.DataFrame]:
    """Records of every configuration x design point x weighted tide case x seed.

    Parameters
    ----------
    configs : list of (int, RecordSpec)
        Each configuration's index and base spec (at the mean level).
    points : pandas.DataFrame
        :func:`contour_points`.
    tides : list of TideCase or (level [m], fraction [-])
        The tide cases; the records are each configuration's spec at each weighted case's
        level (:meth:`moorfat.sim.record.RecordSpec.at_level`).
    seeds : sequence of int
    """
    from dataclasses import replace

    from ..model.tide import check_tide_cases

    cases = check_tide_cases(tides)
    records, rows = [], []
    for c, rs in configs:
        for _, p in points.iterrows():
            base = rs.with_waves(hs=float(p["hs"]), tp=float(p["tp"])).with_assessment(extremes=True)
            for k, case in enumerate(cases):
                if case.fraction == 0:
                    continue
                at_level = base.at_level(case.level, pretension=case.pretension)
                for seed in seeds:
                    label = f"c{c:03d}-contour{int(p['point'])}-tide{k}-seed{seed}"
                    records.append(replace(at_level, seed=int(seed), label=label))
                    rows.append({"configuration": c, "point": int(p["point"]), "tide": k, "seed": int(seed),
                                 "hm0": float(p["hs"]), "period": float(p["period"]), "tp": float(p["tp"]),
                                 "probability": 0.0, "tide_fraction": float(case.fraction)})
    return records, pd.DataFrame(rows)


def contour_tensions(cases: pd.DataFrame, peaks: list, opts: dict, contour) -> pd.DataFrame:
    """Contour-route return tension per configuration: the largest MPM over the design points.

    Returns
    -------
    pandas.DataFrame
        ``configuration``, ``return_period_years``, ``method`` (``contour``), ``tension_N``,
        ``point``, ``hs``, ``tp``.
    """
    from ..extremes.long_term import contour_return_tension

    table, fits = cell_extremes(cases, peaks, opts, group=("configuration", "point", "tide"),
                                unfitted_note="cells of the contour's design points; left out of its largest MPM")
    out = []
    for c, g in table.groupby("configuration"):
        per_point = []
        for pnt, gp in g[g["mpm_N"].notna()].groupby("point", sort=True):
            best = gp.loc[gp["mpm_N"].idxmax()]
            per_point.append(fits[(c, int(pnt), int(best["tide"]))])
        if not per_point:
            continue
        res = contour_return_tension(per_point, contour=contour)
        j = int(res["governing_point"])
        row = g[g["mpm_N"].notna()].drop_duplicates("point").sort_values("point").iloc[j]
        out.append({"configuration": c, "return_period_years": float(opts["design_return_period"]),
                    "method": "contour", "tension_N": float(res["tension_N"]),
                    "point": int(row["point"]), "hs": float(row["hm0"]), "tp": float(row["tp"])})
    return pd.DataFrame(out)


def uls_table(configurations: pd.DataFrame, extremes: pd.DataFrame, returns: pd.DataFrame, factors, components,
              opts: dict) -> pd.DataFrame:
    """ULS check per configuration and component (the ``uls.csv`` rows).

    ``T_c`` is the long-term return tension of ``design_return_period``; ``T_mean`` the
    mean tension of the configuration's cell of largest MPM; ``S_C`` from each
    component's MBS (:func:`moorfat.extremes.uls.characteristic_strength`).
    """
    from ..extremes.uls import characteristic_strength, uls_check

    out = []
    rp = float(opts["design_return_period"])
    for c in sorted(extremes["configuration"].unique()):
        cells = extremes[(extremes["configuration"] == c) & (extremes["exposure_s"] > 0) & extremes["mpm_N"].notna()]
        if cells.empty:
            continue
        gov = cells.loc[cells["mpm_N"].idxmax()]
        lt = returns[(returns["configuration"] == c) & (np.isclose(returns["return_period_years"], rp))]
        t_c = float(lt["tension_N"].iloc[0]) if len(lt) else float(gov["mpm_N"])
        if not math.isfinite(t_c):
            logger.warning("configuration %s: no finite %g-year tension; ULS not assessed", c, rp)
            continue
        names, strength = [], []
        for comp, _signal in components:
            if comp.mbs is None:
                continue
            names.append(comp.name)
            strength.append(characteristic_strength(mbs=comp.mbs))
        if not names:
            continue
        df = uls_check(component=names, mean_tension=float(gov["mean_tension_N"]), characteristic_tension=t_c,
                       strength=strength, factors=factors)
        df.insert(0, "configuration", c)
        df["return_period_years"] = rp
        df["governing_sea_state"] = int(gov["sea_state"])
        df["governing_tide"] = int(gov["tide"])
        out.append(df)
    return pd.concat(out, ignore_index=True) if out else pd.DataFrame()


def study_loads(study, frame: pd.DataFrame, peaks: list, configurations: pd.DataFrame, ds, exposure, *, executor,
                out=None, progress: bool = False) -> dict:
    """A study's extreme loads: extremes per cell, return tension (long term, contour), ULS.

    Parameters
    ----------
    study : moorfat.studies.Study
        Its spec (``[extremes]``, ``[uls]``), site, tide cases and base records.
    frame : pandas.DataFrame
        The case table with the records' numbers (``cases.csv`` so far).
    peaks : list of moorfat.extremes.PeakSample or None
        Each record's peaks, aligned with ``frame``.
    configurations : pandas.DataFrame
        The configuration table; the extremes' columns are added to a copy.
    ds, exposure : xarray.Dataset
        The fold and its exposure table.
    executor : Executor
        Where the contour's records run (the study's).
    out : path, optional
        The study directory (its result store keeps the contour's records too).
    progress : bool
        Progress bar on a terminal.

    Returns
    -------
    dict
        ``extremes``, ``return_tension``, ``uls`` (tables or None), ``uls_meta``,
        ``configurations`` (with ``mpm_tension_N``, ``return_tension_{rp}y_N``,
        ``contour_tension_{rp}y_N``, ``low_tension_hours_per_year``, ``uls_utilisation``,
        ``uls_pass``), ``cases`` (with each cell's ``mpm_N``) and ``n_failed_contour``.
    """
    spec = study.spec
    res = {"extremes": None, "return_tension": None, "uls": None, "uls_meta": None,
           "configurations": configurations, "cases": frame, "n_failed_contour": 0}
    if spec.extremes is None:
        return res
    from .tables import time_per_year_by_configuration

    opts = spec.extremes
    table, fits = cell_extremes(frame, peaks, opts, exposure=exposure["seconds"])
    returns = return_tensions(table, fits, opts)
    if opts["contour"]:
        from .runner import run_records

        rs0 = study.records_by_configuration[0]
        points, contour = contour_points(study.table, opts, tp_method=spec.tp_method,
                                         spectrum=rs0.waves.spectrum, gamma=rs0.waves.gamma)
        tides = study.tides if study.tides is not None else (study.table.tide or [(0.0, 1.0)])
        configs = list(enumerate(study.records_by_configuration))
        records, ccases = contour_records(configs, points, tides, spec.seeds)
        crun = run_records(records, out=out, executor=executor, progress=progress)
        res["n_failed_contour"] = sum(1 for r in crun.rows if r.get("error"))
        cpeaks = [None if r is None else r.peaks for r in crun.results()]
        returns = pd.concat([returns, contour_tensions(ccases, cpeaks, opts, contour)], ignore_index=True)
    conf = configurations.copy()
    mpm = table.groupby("configuration")["mpm_N"].max() if len(table) else pd.Series(dtype=float)
    # the governing cell's MPM, and the design return period's tension both ways, named by the period
    conf["mpm_tension_N"] = conf["configuration"].map(lambda c: mpm.get(c, np.nan))
    rp = float(opts["design_return_period"])
    for method, col in (("long_term", f"return_tension_{rp:g}y_N"), ("contour", f"contour_tension_{rp:g}y_N")):
        if len(returns) and method in set(returns["method"]):
            sel = returns[(returns["method"] == method) & np.isclose(returns["return_period_years"], rp)]
            m = dict(zip(sel["configuration"], sel["tension_N"]))
            conf[col] = conf["configuration"].map(lambda c, m=m: m.get(c, np.nan))
    if "low_tension_fraction" in ds:
        hours = time_per_year_by_configuration(ds, exposure, "low_tension_fraction") / SECONDS_PER_HOUR
        conf["low_tension_hours_per_year"] = conf["configuration"].map(lambda c: hours.get(c, np.nan))
    uls = None
    if spec.uls is not None:
        factors = spec.uls_factors
        uls = uls_table(conf, table, returns, factors, study.records_by_configuration[0].fatigue, opts)
        if len(uls):
            worst = uls.groupby("configuration")["utilisation"].max()
            ok = uls.groupby("configuration")["pass"].all()
            conf["uls_utilisation"] = conf["configuration"].map(lambda c: worst.get(c, np.nan))
            conf["uls_pass"] = conf["configuration"].map(lambda c: bool(ok[c]) if c in ok else None)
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
