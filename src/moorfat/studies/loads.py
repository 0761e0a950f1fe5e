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

Beside these (the Weibull of all peaks, kept as they were), every cell gets the **verdict**
of :mod:`moorfat.extremes.cells` from the records' peaks labelled by population (ordinary,
stop contact, slack re-tension): the competing-risk storm maximum, the Gumbel of per-seed
maxima and a POT/GPD estimate, the governing one by the documented rule
(:func:`moorfat.extremes.verdict.assess_cell`), or "not assessable" with the reason and the
remedy (the ``verdict_*`` and reason columns of ``extremes.csv``). The verdict's long-term
and contour return tensions (``method`` ``verdict_long_term``, ``verdict_contour``) and its
ULS check (``basis`` ``verdict``) use the assessable cells only and count the others.

``[extremes]`` keys (all optional): ``storm_duration`` [s] (10800), ``n_parameters`` (3),
``method`` (``mle``), ``tail_quantile`` (fit only the peaks above this quantile of each
cell's peaks, for stop and slack snatch mixtures), ``n_bootstrap`` (0),
``return_periods`` [years] ([1, 50, 100]), ``design_return_period`` [years] (50),
``low_tension_threshold_N`` [N], ``contour`` (false), ``contour_points`` (5),
``governing_seeds`` (none: run each configuration's governing cell again with this many,
at least 10, seeds of storm length, so that their maxima govern it) and ``mpm_interval``
(none: add seeds to those cells until the MPM's 90 % bootstrap interval is at most this
fraction of it wide; implies ``governing_seeds`` = 10 when that is not given).
"""

from __future__ import annotations

import logging
import math
import re
from typing import Any

import numpy as np
import pandas as pd

from ..constants import SECONDS_PER_HOUR, SECONDS_PER_YEAR
from .cell_fits import fit_cell, fit_cells  # noqa: F401  (fit_cell's home before)
from .contours import contour_points, contour_records  # noqa: F401  (their home before)
from .governing import (MAX_GOVERNING_SEEDS, assess_cell_samples, check_governing_stability, largest_mpm_keys,
                        log_not_assessable, long_term_governing, returns_after_refusals)


logger = logging.getLogger(__name__)

__all__ = ["EXTREMES_DEFAULTS", "MAX_GOVERNING_SEEDS", "fit_cell", "cell_extremes", "assess_cell_samples",
           "return_tensions", "verdict_return_tensions", "contour_records", "contour_tensions", "uls_table",
           "verdict_uls_table", "verdict_columns", "held_against_design_storms", "study_loads"]

#: Defaults of a study's ``[extremes]`` table (the options dict this stage reads; the keys'
#: types and ranges are :func:`moorfat.inputs.schema.extremes_fields`).
EXTREMES_DEFAULTS: dict[str, Any] = {
    "storm_duration": 10800.0, "n_parameters": 3, "method": "mle", "tail_quantile": None, "n_bootstrap": 0,
    "return_periods": [1.0, 50.0, 100.0], "design_return_period": 50.0, "low_tension_threshold_N": None,
    "contour": False, "contour_points": 5, "governing_seeds": None, "mpm_interval": None,
}



def cell_extremes(frame: pd.DataFrame, peaks: list, opts: dict, *, exposure=None,
                  group: tuple = ("configuration", "sea_state", "tide"),
                  unfitted_note: str = "each listed with its reason in the extremes table",
                  inputs: dict | None = None) -> tuple[pd.DataFrame, dict, dict]:
    """Short-term extremes of every cell from the records' peaks, and each cell's verdict.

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
    inputs : dict, optional
        Filled with cell key -> (records' peaks, pooled event tail or None) for the stability check
        (:func:`moorfat.studies.governing.check_governing_stability`); the caller then logs the count.

    Returns
    -------
    table : pandas.DataFrame
        One row per cell: the group keys, ``hm0``, ``tp``, ``probability``,
        ``tide_fraction``, ``exposure_s`` [s/year] and the
        :meth:`moorfat.extremes.ShortTermExtremes.summary` columns, then the verdict's
        (:data:`moorfat.extremes.cells.VERDICT_COLUMNS`).
    fits : dict
        Cell key -> :class:`moorfat.extremes.ShortTermExtremes` (the cells a Weibull fits).
    assessments : dict
        Cell key -> :class:`moorfat.extremes.cells.CellAssessment` (every cell).
    """
    from ..extremes.cells import VERDICT_COLUMNS

    out, fits, assessments, verdicts = [], {}, {}, []
    unfitted: dict[str, int] = {}
    idx = frame.groupby(list(group), sort=True).indices
    jobs = [(key, where, [peaks[i] for i in where if peaks[i] is not None]) for key, where in idx.items()]
    jobs = [j for j in jobs if j[2]]
    results, pooled = fit_cells([(key, samples) for key, _, samples in jobs], opts)
    if inputs is not None:
        inputs.update({key: (samples, pooled.get(key)) for key, _, samples in jobs})
    seconds = {} if exposure is None else {
        (int(ss), int(t)): float(v) for ss, row in zip(exposure["sea_state"].values, exposure.transpose(
            "sea_state", "tide").values) for t, v in zip(exposure["tide"].values, row)}
    for (key, where, _), (ext, error, assessment) in zip(jobs, results):
        first = frame.iloc[where[0]]
        assessments[key] = assessment
        verdicts.append(assessment.columns())
        row = dict(zip(group, key))
        row.update({"hm0": float(first["hm0"]), "tp": float(first["tp"]),
                    "probability": float(first.get("probability", np.nan)),
                    "tide_fraction": float(first.get("tide_fraction", np.nan))})
        if ext is None:  # listed with the reason, never dropped silently
            logger.debug("extremes of cell %s not fitted: %s", key, error)
            reason = re.sub(r" = [^:]*:", ":", str(error), count=1)  # the rule, without the cell's value
            unfitted[reason] = unfitted.get(reason, 0) + 1
            row.update({"mpm_N": np.nan, "warnings": f"not fitted: {error}"})
            # the records' largest tension is a fact of the cell, not of a fit (the checks against it need it)
            row["largest_peak_N"] = float(assessment.verdict.largest_peak)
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
    if inputs is None:
        log_not_assessable(assessments)
    table = pd.DataFrame(out)
    if len(table):  # the old columns as they were, the verdict's after them
        table = pd.concat([table, pd.DataFrame(verdicts, columns=list(VERDICT_COLUMNS))], axis=1)
    return table, fits, assessments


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


def contour_tensions(cases: pd.DataFrame, peaks: list, opts: dict, contour, *, gravity: float = 9.81) -> pd.DataFrame:
    """Contour-route return tension per configuration: the largest MPM over the design points.

    Returns
    -------
    pandas.DataFrame
        ``configuration``, ``return_period_years``, ``method`` (``contour``), ``tension_N``,
        ``point``, ``hs``, ``tp``; then the verdict's rows (``verdict_contour``: the largest
        assessable MPM, ``cells_not_assessable``, ``largest_peak_N`` (the largest tension
        simulated in the design points' records [N]), and the governing storm's IEC TS 62600-2
        survival peak-period band ``survival_tp_low_s``, ``survival_tp_high_s`` for its
        Hs, :func:`moorfat.waves.load_cases.survival_tp_band`, with ``gravity`` [m/s^2]).
    """
    from ..waves.load_cases import survival_tp_band

    from ..extremes.long_term import contour_return_tension

    inputs, group = {}, ("configuration", "point", "tide")
    table, fits, assessments = cell_extremes(cases, peaks, opts, group=group, inputs=inputs,
                                             unfitted_note="cells of the contour's design points; left out of its "
                                                           "largest MPM")
    table, assessments, _ = check_governing_stability(table, assessments, inputs, opts,  # its largest MPM: stable
                                                      lambda t, a, _: largest_mpm_keys(t, group), group=group)
    log_not_assessable(assessments)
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
    # the verdict's: the largest assessable MPM over the design points, the others counted
    for c, g in table.groupby("configuration") if len(table) else ():
        ok = g[g["assessable"]]
        row = {"configuration": c, "return_period_years": float(opts["design_return_period"]),
               "method": "verdict_contour", "tension_N": np.nan, "point": np.nan, "hs": np.nan, "tp": np.nan,
               "cells_not_assessable": int((~g["assessable"]).sum())}
        if "largest_peak_N" in g and g["largest_peak_N"].notna().any():  # what the design storms reached
            row["largest_peak_N"] = float(g["largest_peak_N"].max())
        if len(ok):
            best = ok.loc[ok["verdict_mpm_N"].idxmax()]
            lo, hi, _ = survival_tp_band(float(best["hm0"]), g=gravity)
            row.update(tension_N=float(best["verdict_mpm_N"]), point=int(best["point"]), hs=float(best["hm0"]),
                       tp=float(best["tp"]), survival_tp_low_s=lo, survival_tp_high_s=hi)
        out.append(row)
    return pd.DataFrame(out)


def verdict_return_tensions(table: pd.DataFrame, assessments: dict, opts: dict) -> pd.DataFrame:
    """The verdict's long-term return tension per configuration over its assessable weighted cells.

    Each assessable cell enters with its governing storm distribution
    (:attr:`moorfat.extremes.cells.CellAssessment.storm`); a not-assessable cell is left out
    and counted (``cells_not_assessable``, ``exposure_not_assessed`` [-], the fraction of
    the year those cells stand for).

    Returns
    -------
    pandas.DataFrame
        As :func:`return_tensions`, ``method`` ``verdict_long_term``, plus those two columns.
    """
    from ..extremes.long_term import long_term_return_tension

    out = []
    if not len(table):
        return pd.DataFrame()
    for c, g in table.groupby("configuration"):
        g = g[g["exposure_s"] > 0]
        ok = g[g["assessable"]]
        counts = {"cells_not_assessable": int((~g["assessable"]).sum()),
                  "exposure_not_assessed": float(g.loc[~g["assessable"], "exposure_s"].sum() / SECONDS_PER_YEAR)}
        if ok.empty:
            out.append(pd.DataFrame([{"configuration": c, "return_period_years": float(p), "tension_N": np.nan,
                                      "method": "verdict_long_term", **counts} for p in opts["return_periods"]]))
            continue
        storms = [assessments[(c, int(r["sea_state"]), int(r["tide"]))].storm for _, r in ok.iterrows()]
        rt = long_term_return_tension(storms, exposure=ok["exposure_s"].to_numpy(),
                                      return_periods=tuple(opts["return_periods"]))
        rt["method"] = "verdict_long_term"
        rt.insert(0, "configuration", c)
        for k, v in counts.items():
            rt[k] = v
        out.append(_held_against_peaks(rt, g))
    return pd.concat(out, ignore_index=True) if out else pd.DataFrame()


def _held_against_peaks(rt: pd.DataFrame, cells: pd.DataFrame) -> pd.DataFrame:
    """A return tension of one year or more below the largest peak simulated in a weighted
    cell is not assessable (NaN, with the reason): the cell occurs every year for longer
    than its record, so its record's peak is exceeded within a year; a long-term value
    below it says the distribution misses that cell's loads (typically a not-assessable cell
    left out of it, or an ordinary-peak fit the contacts do not follow)."""
    rt = rt.copy()
    peaks = cells["largest_peak_N"].astype(float) if "largest_peak_N" in cells else pd.Series(dtype=float)
    rt["largest_peak_N"] = float(peaks.max()) if peaks.notna().any() else np.nan
    rt["not_assessable_reason"] = ""
    if peaks.notna().any():
        top = cells.loc[peaks.idxmax()]
        below = (rt["return_period_years"].astype(float) >= 1.0) & (rt["tension_N"].astype(float) < peaks.max())
        for i in rt.index[below]:
            rt.loc[i, "not_assessable_reason"] = (
                f"{rt.loc[i, 'tension_N'] / 1e6:.3g} MN is below the largest simulated peak, "
                f"{peaks.max() / 1e6:.3g} MN (sea state {int(top['sea_state'])}, tide {int(top['tide'])}), of a cell "
                f"that occurs every year: the long-term distribution misses that cell's loads"
                + (f" ({int(rt.loc[i, 'cells_not_assessable'])} weighted cells not assessable are left out of it; "
                   "more seeds or longer records for them, [extremes] governing_seeds, would settle it)"
                   if rt.loc[i, "cells_not_assessable"] else ""))
        rt.loc[below, "tension_N"] = np.nan
    return rt


def held_against_design_storms(rt: pd.DataFrame, contour_rows: pd.DataFrame) -> pd.DataFrame:
    """A verdict long-term return tension more than :data:`~moorfat.extremes.verdict.MAX_PEAK_RATIO`
    times the largest peak simulated in the configuration's design storms is not assessable.

    The design storms are the site's sea states of the design return period (the IFORM
    contour's points, simulated in their records: ``largest_peak_N`` of the
    ``verdict_contour`` rows); a long-term value of that period or less that lies more than
    twice above everything they reached extrapolates farther than the cell rule lets any
    storm maximum go beyond its records (a heavy event tail far out), so it is refused with
    the reason like the cell rule, never kept as a number. Longer periods are left as they are.

    Parameters
    ----------
    rt : pandas.DataFrame
        The verdict's long-term rows (:func:`verdict_return_tensions`).
    contour_rows : pandas.DataFrame
        :func:`contour_tensions` rows.

    Returns
    -------
    pandas.DataFrame
        ``rt`` with the values refused set to NaN and their ``not_assessable_reason``.
    """
    from ..extremes.verdict import MAX_PEAK_RATIO

    if not len(rt) or not len(contour_rows) or "largest_peak_N" not in contour_rows:
        return rt
    rows = contour_rows[contour_rows["method"] == "verdict_contour"].dropna(subset=["largest_peak_N"])
    storms = dict(zip(rows["configuration"], zip(rows["largest_peak_N"].astype(float),
                                                 rows["return_period_years"].astype(float))))
    rt = rt.copy()
    for i in rt.index:
        c = rt.loc[i, "configuration"]
        if c not in storms or not np.isfinite(rt.loc[i, "tension_N"]):
            continue
        peak, period = storms[c]
        t, n = float(rt.loc[i, "tension_N"]), float(rt.loc[i, "return_period_years"])
        if n <= period * (1 + 1e-9) and t > MAX_PEAK_RATIO * peak:
            rt.loc[i, "not_assessable_reason"] = (
                f"{t / 1e6:.3g} MN is {t / peak:.3g} x the largest peak simulated in the {period:g}-year design "
                f"storms, {peak / 1e6:.3g} MN (more than {MAX_PEAK_RATIO:g} x): the long-term distribution "
                "extrapolates beyond what those storms reach (a heavy event tail far out); seeds of storm length "
                "for its governing cells ([extremes] governing_seeds) or longer records would settle it")
            rt.loc[i, "tension_N"] = np.nan
    return rt


def verdict_uls_table(configurations: pd.DataFrame, extremes: pd.DataFrame, returns: pd.DataFrame, factors,
                      components, opts: dict, mean_tension: dict | None = None) -> pd.DataFrame:
    """The ULS check of :func:`uls_table` on the verdict's numbers (``basis`` ``verdict``).

    ``T_c`` the ``verdict_long_term`` tension of the design return period, ``T_mean`` the
    mean tension of the assessable cell of largest verdict MPM (``mean_tension``: cell key
    -> its pooled records' mean [N], the Weibull route may not have fitted it); a configuration with no
    assessable cell gets no row, one with some weighted cells not assessable a utilisation
    over the others (``complete`` false, a lower bound): ``pass`` False when it exceeds 1,
    else None (not assessed).
    """
    cells = extremes[extremes["assessable"]].assign(mpm_N=lambda d: d["verdict_mpm_N"])
    if mean_tension is not None:  # the pooled records' mean: the Weibull route may not have fitted the cell
        keys = zip(cells["configuration"], cells["sea_state"], cells["tide"])
        cells = cells.assign(mean_tension_N=[mean_tension.get(tuple(int(v) for v in k), math.nan) for k in keys])
    lt = returns[returns["method"] == "verdict_long_term"] if len(returns) else returns
    uls = uls_table(configurations, cells, lt, factors, components, opts)
    if len(uls):
        uls["basis"] = "verdict"
        # a configuration with weighted cells the verdict cannot assess has a utilisation over
        # the others only, a lower bound: it fails when that exceeds 1, else it has no pass
        out = extremes[(extremes["exposure_s"] > 0) & ~extremes["assessable"].astype(bool)]["configuration"]
        incomplete = uls["configuration"].isin(set(out))
        uls["pass"] = uls["pass"].astype(object).where(~incomplete | ~uls["pass"].astype(bool), None)
        # no design tension (a long-term value not assessable): no utilisation, no pass
        unknown = uls["utilisation"].astype(float).isna()
        uls["pass"] = uls["pass"].astype(object).where(~unknown, None)
        uls["complete"] = ~incomplete & ~unknown
    return uls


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
                out=None, progress: bool = False, records=()) -> dict:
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
    records : sequence of RecordSpec
        The study's records, aligned with ``frame`` (the governing cells' extra seeds copy them).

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
    from .runner import run_records

    inputs: dict = {}
    table, fits, assessments = cell_extremes(frame, peaks, opts, exposure=exposure["seconds"], inputs=inputs)
    returns = return_tensions(table, fits, opts)
    verdict_returns = verdict_return_tensions(table, assessments, opts)
    # the cells that govern a verdict number must be stable (extremes/stability.py): refused until they are
    table, assessments, refused = check_governing_stability(
        table, assessments, inputs, opts, long_term_governing(verdict_returns, opts, verdict_return_tensions))
    log_not_assessable(assessments)
    verdict_returns = returns_after_refusals(verdict_returns, table, assessments, refused, opts,
                                             verdict_return_tensions)
    if (opts["governing_seeds"] or opts["mpm_interval"]) and len(table):
        from .governing import refine_governing_cells

        def run_more(recs):
            return [None if r is None else r.peaks for r in
                    run_records(recs, out=out, executor=executor, progress=progress).results()]

        table, assessments, n_failed = refine_governing_cells(table, assessments, verdict_returns, frame,
                                                              list(records), peaks, opts, run_more)
        res["n_failed_contour"] += n_failed
        verdict_returns = verdict_return_tensions(table, assessments, opts)
    if opts["contour"]:
        rs0 = study.records_by_configuration[0]
        points, contour = contour_points(study.table, opts, tp_method=spec.tp_method,
                                         spectrum=rs0.waves.spectrum, gamma=rs0.waves.gamma)
        tides = study.tides if study.tides is not None else (study.table.tide or [(0.0, 1.0)])
        configs = list(enumerate(study.records_by_configuration))
        records, ccases = contour_records(configs, points, tides, spec.seeds)
        crun = run_records(records, out=out, executor=executor, progress=progress)
        res["n_failed_contour"] += sum(1 for r in crun.rows if r.get("error"))
        cpeaks = [None if r is None else r.peaks for r in crun.results()]
        crows = contour_tensions(ccases, cpeaks, opts, contour, gravity=rs0.environment.g)
        returns = pd.concat([returns, crows], ignore_index=True)
        verdict_returns = held_against_design_storms(verdict_returns, crows)
    conf = configurations.copy()
    mpm = table.groupby("configuration")["mpm_N"].max() if len(table) else pd.Series(dtype=float)
    # the governing cell's MPM, and the design return period's tension both ways, named by the period
    conf["mpm_tension_N"] = conf["configuration"].map(lambda c: mpm.get(c, np.nan))
    rp = float(opts["design_return_period"])
    weibull = returns[returns["method"].isin(["long_term", "contour"])] if len(returns) else returns
    for method, col in (("long_term", f"return_tension_{rp:g}y_N"), ("contour", f"contour_tension_{rp:g}y_N")):
        if len(returns) and method in set(returns["method"]):
            sel = returns[(returns["method"] == method) & np.isclose(returns["return_period_years"], rp)]
            m = dict(zip(sel["configuration"], sel["tension_N"]))
            conf[col] = conf["configuration"].map(lambda c, m=m: m.get(c, np.nan))
    if "low_tension_fraction" in ds:
        hours = time_per_year_by_configuration(ds, exposure, "low_tension_fraction") / SECONDS_PER_HOUR
        conf["low_tension_hours_per_year"] = conf["configuration"].map(lambda c: hours.get(c, np.nan))
    uls = vuls = None
    if spec.uls is not None:
        factors = spec.uls_factors
        uls = uls_table(conf, table, weibull, factors, study.records_by_configuration[0].fatigue, opts)
        if len(uls):
            worst = uls.groupby("configuration")["utilisation"].max()
            ok = uls.groupby("configuration")["pass"].all()
            conf["uls_utilisation"] = conf["configuration"].map(lambda c: worst.get(c, np.nan))
            conf["uls_pass"] = conf["configuration"].map(lambda c: bool(ok[c]) if c in ok else None)
        res["uls_meta"] = {"gamma_mean": factors.gamma_mean, "gamma_dyn": factors.gamma_dyn,
                           "consequence_class": factors.consequence_class, "source": factors.source,
                           "factor_set": factors.factor_set, "return_period_years": rp}
        if len(table):  # the verdict's check (basis "verdict"), after the Weibull route's rows
            means = {k: a.estimates.mean_tension for k, a in assessments.items() if a.estimates is not None}
            vuls = verdict_uls_table(conf, table, verdict_returns, factors, study.records_by_configuration[0].fatigue,
                                     opts, means)
            uls = pd.concat([uls.assign(basis="weibull") if len(uls) else uls, vuls], ignore_index=True)
    # the verdict's rows and columns after the Weibull route's (not-assessable cells counted, never in a number)
    returns = pd.concat([weibull, verdict_returns, returns[~returns.index.isin(weibull.index)]],
                        ignore_index=True) if len(returns) else verdict_returns
    conf = verdict_columns(conf, returns, verdict_returns, vuls, opts)
    # the cell's MPM on every record of the cell (cases.csv, study.nc)
    cases = frame.copy()
    if len(table):
        mpm = table.set_index(["configuration", "sea_state", "tide"])["mpm_N"]
        idx = pd.MultiIndex.from_frame(cases[["configuration", "sea_state", "tide"]])
        cases["mpm_N"] = mpm.reindex(idx).to_numpy()
        verdict = table.set_index(["configuration", "sea_state", "tide"])[["verdict_mpm_N", "assessable"]]
        cases["verdict_mpm_N"] = verdict["verdict_mpm_N"].reindex(idx).to_numpy()
        cases["assessable"] = verdict["assessable"].reindex(idx).to_numpy()
    res.update(extremes=table, return_tension=returns, uls=uls, configurations=conf, cases=cases)
    return res


def verdict_columns(conf: pd.DataFrame, returns: pd.DataFrame, verdict_returns: pd.DataFrame, verdict_uls,
                    opts: dict) -> pd.DataFrame:
    """The verdict's columns of the configuration table, after the Weibull route's.

    ``verdict_return_tension_{N}y_N`` and ``verdict_contour_tension_{N}y_N`` (``N`` the
    design return period), ``cells_not_assessable`` (weighted cells left out of them) and,
    with a ULS check, ``verdict_uls_utilisation`` and ``verdict_uls_pass`` (None: not
    assessed, :func:`verdict_uls_table`).

    Returns
    -------
    pandas.DataFrame
        A copy of ``conf`` with those columns.
    """
    conf = conf.copy()
    rp = float(opts["design_return_period"])

    def of(c, values: dict):
        return values.get(c, np.nan) if isinstance(c, (int, np.integer)) else np.nan

    for method, col in (("verdict_long_term", f"verdict_return_tension_{rp:g}y_N"),
                        ("verdict_contour", f"verdict_contour_tension_{rp:g}y_N")):
        if len(returns) and method in set(returns["method"]):
            sel = returns[(returns["method"] == method) & np.isclose(returns["return_period_years"], rp)]
            m = dict(zip(sel["configuration"], sel["tension_N"]))
            conf[col] = conf["configuration"].map(lambda c, m=m: of(c, m))
    if len(verdict_returns):
        n_out = dict(verdict_returns.drop_duplicates("configuration")[["configuration", "cells_not_assessable"]]
                     .itertuples(index=False, name=None))
        conf["cells_not_assessable"] = conf["configuration"].map(lambda c: of(c, {k: int(v) for k, v in n_out.items()}))
    if verdict_uls is not None and len(verdict_uls):
        worst = verdict_uls.groupby("configuration")["utilisation"].max().to_dict()
        ok = verdict_uls.groupby("configuration")["pass"].agg(
            lambda v: None if v.isna().any() else bool(v.astype(bool).all())).to_dict()
        conf["verdict_uls_utilisation"] = conf["configuration"].map(lambda c: of(c, worst))
        conf["verdict_uls_pass"] = conf["configuration"].map(
            lambda c: ok.get(c) if isinstance(c, (int, np.integer)) else None)
    return conf
