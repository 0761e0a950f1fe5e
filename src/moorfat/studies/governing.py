"""More seeds for the cells that govern: storm-length records until the seed maxima settle them.

The ``[extremes]`` keys ``governing_seeds`` and ``mpm_interval``
(:mod:`moorfat.studies.loads`): each configuration's governing cell (:func:`governing_cells`)
is run again with seeds of storm length (:func:`governing_records`: ordinary records of
the cell's sea state and tide case with seeds the study has not used) through the study's
runner, and more are added until the MPM's bootstrap interval is within the stated width
(:func:`refine_governing_cells`); the cell's verdict is then that of those seeds alone.

The cells that govern a verdict number are also the ones whose competing-risk MPM is
checked for stability (:func:`check_governing_stability`,
:mod:`moorfat.extremes.stability`): an unstable one is not assessable, with the remedy
these seeds of storm length are.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

#: Most seeds the ``mpm_interval`` search runs per governing cell.
MAX_GOVERNING_SEEDS: int = 200

logger = logging.getLogger(__name__)

__all__ = ["MAX_GOVERNING_SEEDS", "GOVERNING_COVERAGE", "MAX_STABILITY_ROUNDS", "assess_cell_samples",
           "governing_cells", "governing_records", "refine_governing_cells", "verdict_governing_keys",
           "largest_mpm_keys", "long_term_governing", "check_governing_stability",
           "returns_after_refusals", "log_not_assessable"]


def assess_cell_samples(samples: list, opts: dict, *, max_relative_width: float | None = None, pooled_tail=None):
    """The verdict of one cell (:func:`moorfat.extremes.cells.assess_samples`) with the ``[extremes]`` choices.

    The ordinary peaks get the Weibull of ``n_parameters`` and ``method`` over all of them:
    ``tail_quantile``, the Weibull route's remedy for a sample that mixes wave peaks with
    snatch spikes, is not applied, since the verdict takes the spikes out by their labels
    (an upper-tail fit of the ordinary peaks alone would throw away nine tenths of them).
    ``pooled_tail``: the events' tail pooled from the cell's neighbours
    (:func:`moorfat.extremes.cells.pooled_cell_tails`).
    """
    from ..extremes.cells import assess_samples

    return assess_samples(samples, storm_duration=float(opts["storm_duration"]), n_parameters=int(opts["n_parameters"]),
                          method=opts["method"], tail_quantile=None, max_relative_width=max_relative_width,
                          pooled_tail=pooled_tail)


def governing_cells(table: pd.DataFrame, returns: pd.DataFrame, opts: dict) -> dict:
    """Each configuration's governing cell: the cell that governs its verdict's design-period
    long-term tension, else (none assessable) its weighted cell of the largest simulated peak.

    Returns
    -------
    dict
        configuration -> (sea_state, tide).
    """
    rp = float(opts["design_return_period"])
    out = {}
    for c, g in table[table["exposure_s"] > 0].groupby("configuration"):
        ok = g[g["assessable"]]
        sel = returns[(returns["configuration"] == c) & (returns["method"] == "verdict_long_term")
                      & np.isclose(returns["return_period_years"], rp)] if len(returns) else returns
        if len(ok) and len(sel) and "governing_cell" in sel and pd.notna(sel["governing_cell"].iloc[0]):
            r = ok.iloc[int(sel["governing_cell"].iloc[0])]
        else:
            r = g.loc[g["largest_peak_N"].fillna(-np.inf).idxmax()] if "largest_peak_N" in g else g.iloc[0]
        out[c] = (int(r["sea_state"]), int(r["tide"]))
    return out


def governing_records(frame: pd.DataFrame, records: list, peaks: list, cell: tuple, *, n_seeds: int,
                      storm_duration: float, first_seed: int) -> list:
    """Records of one cell with ``n_seeds`` new seeds, each of storm length after its transient.

    Parameters
    ----------
    frame : pandas.DataFrame
        The case table, aligned with ``records`` and ``peaks``.
    records : list of RecordSpec
        The study's records.
    peaks : list of PeakSample or None
        Their peaks (the kept record length gives the transient: duration minus it [s]).
    cell : tuple
        (configuration, sea_state, tide).
    n_seeds, first_seed : int
        Seeds ``first_seed .. first_seed + n_seeds - 1``.
    storm_duration : float
        Length each record keeps after its transient [s].

    Returns
    -------
    list of RecordSpec
        Ordinary records of the cell's sea state and tide case; only seed, duration and label differ.
    """
    from dataclasses import replace

    c, ss, tide = cell
    where = np.flatnonzero((frame["configuration"] == c) & (frame["sea_state"] == ss) & (frame["tide"] == tide))
    i = int(where[0])
    base = records[i]
    kept = [float(peaks[j].record_durations[0]) for j in where if peaks[j] is not None]
    transient = max(float(base.settings.duration) - kept[0], 0.0) if kept else 0.0
    base = base.with_settings(duration=float(storm_duration) + transient)
    return [replace(base, seed=int(s), label=f"c{c:03d}-ss{ss:04d}-tide{tide}-storm-seed{s}")
            for s in range(first_seed, first_seed + n_seeds)]


def refine_governing_cells(table: pd.DataFrame, assessments: dict, returns: pd.DataFrame, frame: pd.DataFrame,
                           records: list, peaks: list, opts: dict, run) -> tuple[pd.DataFrame, dict, int]:
    """Run each configuration's governing cell with seeds of storm length until its maxima govern.

    ``governing_seeds`` (at least 10) records of ``storm_duration`` after the transient are
    run for each configuration's :func:`governing_cells` cell through ``run`` (the study's
    runner: ordinary records with other seeds, stored and resumed like the rest); with
    ``mpm_interval`` more are added, as :func:`moorfat.extremes.snatch.seeds_needed` asks,
    until the MPM's bootstrap interval is within it or :data:`MAX_GOVERNING_SEEDS` are run.
    The cell's verdict is then that of the storm-length seeds alone (the seed maxima's
    rule needs records of one length); the table's verdict columns are replaced.

    Parameters
    ----------
    run : callable
        ``run(list of RecordSpec) -> list of their peaks`` (None where a record failed), in order.

    Returns
    -------
    (table, assessments, n_failed)
        Copies with the governing cells' new verdicts; the records that failed.
    """
    from ..extremes.cells import VERDICT_COLUMNS
    from ..extremes.snatch import MIN_SEEDS, seeds_needed

    n0 = int(opts["governing_seeds"] or MIN_SEEDS)
    width = opts["mpm_interval"]
    storm = float(opts["storm_duration"])
    table, assessments, failed = table.copy(), dict(assessments), 0
    first = int(frame["seed"].max()) + 1 if "seed" in frame and len(frame) else 1  # seeds the study has not used
    for c, (ss, tide) in governing_cells(table, returns, opts).items():
        samples: list = []
        want, assessment, used = n0, None, 0
        while True:
            recs = governing_records(frame, records, peaks, (c, ss, tide), n_seeds=want - len(samples),
                                     storm_duration=storm, first_seed=first + used)
            used += len(recs)
            new = run(recs)
            bad = sum(1 for r in new if r is None)
            failed += bad
            samples += [r for r in new if r is not None]
            if bad == len(new):  # nothing ran: more of the same would not either
                assessment = assess_cell_samples(samples, opts, max_relative_width=width) if samples else assessment
                break
            assessment = assess_cell_samples(samples, opts, max_relative_width=width)
            est = assessment.estimates
            if width is None or est is None or est.seed_interval is None or len(samples) >= MAX_GOVERNING_SEEDS:
                break
            ok = seeds_needed(est.seed_interval, mpm=est.values().get("seed_maxima", (np.nan,))[0],
                              n_seeds=len(samples), max_relative_width=float(width), min_seeds=n0)
            if ok.sufficient:
                break
            want = min(MAX_GOVERNING_SEEDS, max(ok.seeds_needed, len(samples) + 1))
        if assessment is None:
            logger.warning("configuration %s: no storm-length record of the governing cell ran", c)
            continue
        logger.info("configuration %s: governing cell (sea state %d, tide %d) from %d seeds of %g s: %s", c, ss,
                    tide, len(samples), storm, f"{assessment.verdict.method} MPM {assessment.verdict.mpm:.4g} N"
                    if assessment.assessable else f"not assessable: {assessment.verdict.reason}")
        assessments[(c, ss, tide)] = assessment
        at = table.index[(table["configuration"] == c) & (table["sea_state"] == ss) & (table["tide"] == tide)]
        for k, v in assessment.columns().items():
            table.loc[at, k] = v
    return table, assessments, failed


def log_not_assessable(assessments: dict) -> None:
    """The one log line that counts the cells not assessable, with the two most frequent reasons."""
    n_out = sum(1 for a in assessments.values() if not a.assessable)
    if n_out:
        from ..extremes.cells import reason_counts

        top = "; ".join(f"{n} x {text}" for text, n in reason_counts(
            [a.verdict.reason for a in assessments.values() if not a.assessable])[:2])
        logger.warning("%d of %d cells not assessable (reasons and remedies in the extremes table): %s", n_out,
                       len(assessments), top)


#: Share of a verdict long-term value's exceedance rate whose cells are checked for stability [-].
GOVERNING_COVERAGE: float = 0.9
#: Most rounds of :func:`check_governing_stability` (each refusal can hand the value to other cells).
MAX_STABILITY_ROUNDS: int = 8


def verdict_governing_keys(table: pd.DataFrame, assessments: dict, returns: pd.DataFrame, *,
                           coverage: float = GOVERNING_COVERAGE) -> set:
    """The cells that govern the verdict's numbers of each configuration.

    For each finite ``verdict_long_term`` tension ``t`` the assessable weighted cells whose
    share ``(E_i / D_i) (-ln F_i(t))`` of its exceedance rate
    (:mod:`moorfat.extremes.long_term`), largest first, make up ``coverage`` of it; and the
    assessable weighted cell of the largest verdict MPM (the ULS's ``T_mean``).

    Returns
    -------
    set of (configuration, sea_state, tide)
    """
    keys: set = set()
    if not len(table):
        return keys
    weighted = table[(table["exposure_s"] > 0) & table["assessable"].astype(bool)]
    lt = returns[returns["method"] == "verdict_long_term"] if len(returns) else returns
    for c, g in weighted.groupby("configuration"):
        cells = [(int(c), int(r["sea_state"]), int(r["tide"])) for _, r in g.iterrows()]
        keys.add(cells[int(np.argmax(g["verdict_mpm_N"].to_numpy()))])
        storms = [assessments[k].storm for k in cells]
        exposure = g["exposure_s"].to_numpy(dtype=float)
        for t in (lt[lt["configuration"] == c]["tension_N"].astype(float) if len(lt) else ()):
            if not np.isfinite(t):
                continue
            share = np.array([e / s.duration * -float(s.logcdf(t)) for e, s in zip(exposure, storms)])
            share = np.where(np.isfinite(share), share, np.inf)
            order = np.argsort(-share, kind="stable")
            total = share.sum()
            cum = np.cumsum(share[order])
            n = int(np.searchsorted(cum, coverage * total)) + 1 if np.isfinite(total) and total > 0 else 1
            keys.update(cells[i] for i in order[:n])
    return keys


def largest_mpm_keys(table: pd.DataFrame, group: tuple = ("configuration", "point", "tide")) -> set:
    """Each configuration's assessable cell of the largest verdict MPM (the contour's value).

    Returns
    -------
    set of cell keys (the ``group`` columns' values)
    """
    ok = table[table["assessable"].astype(bool)] if len(table) else table
    if not len(ok):
        return set()
    best = ok.loc[ok.groupby("configuration")["verdict_mpm_N"].idxmax()]
    return {tuple(int(v) for v in r) for r in best[list(group)].itertuples(index=False, name=None)}


def long_term_governing(returns: pd.DataFrame, opts: dict, returns_of):
    """The ``governing`` of :func:`check_governing_stability` for the verdict's long-term values.

    The first round of a configuration takes its cells from ``returns`` (every return
    period, as computed); a later round, after a refusal, recomputes the configuration's
    value of the design return period alone (``returns_of(rows, assessments, opts)``,
    :func:`moorfat.studies.loads.verdict_return_tensions`): the number the verdict signs,
    at a third of the cost.
    """
    design = {**opts, "return_periods": [float(opts["design_return_period"])]}

    def governing(rows: pd.DataFrame, assessments: dict, first: bool) -> set:
        if first:
            ret = returns[returns["configuration"].isin(set(rows["configuration"]))] if len(returns) else returns
        else:
            ret = returns_of(rows, assessments, design)
        return verdict_governing_keys(rows, assessments, ret)

    return governing


def check_governing_stability(table: pd.DataFrame, assessments: dict, inputs: dict, opts: dict, governing,
                              *, group: tuple = ("configuration", "sea_state", "tide"),
                              checked: set | None = None) -> tuple[pd.DataFrame, dict, list]:
    """Refuse the governing cells whose competing-risk MPM is not stable, until those that govern are.

    Per configuration, each round finds the cells governing its verdict numbers
    (``governing``: :func:`verdict_governing_keys` of the long-term values, or
    :func:`largest_mpm_keys` of the contour's), checks those not checked before
    (:func:`moorfat.extremes.stability.stability_check`, competing risks governing only) and
    makes the unstable ones not assessable (:func:`~moorfat.extremes.stability.refuse_unstable`); the verdict's values are then
    recomputed without them, and other cells may govern.

    Parameters
    ----------
    inputs : dict
        Cell key -> (its records' labelled peaks, its pooled event tail or None).
    governing : callable
        ``(rows, assessments, first) -> set of cell keys`` that govern a verdict number of
        the configuration whose ``rows`` these are (``first``: its first round, nothing refused yet).
    group : tuple of str
        The table's key columns.
    checked : set, optional
        Cell keys already checked (updated).

    Returns
    -------
    (table, assessments, refused)
        Copies with the refused cells not assessable; the refused cells' keys (a list).
    """
    from ..extremes.stability import refuse_unstable, stability_check

    import time

    t0 = time.perf_counter()
    table, assessments = table.copy(), dict(assessments)
    checked = set() if checked is None else checked
    storm = float(opts["storm_duration"])
    refused: list = []
    for rows in (table.groupby("configuration").groups.values() if len(table) else ()):  # one at a time: cheap rounds
        for round_ in range(MAX_STABILITY_ROUNDS):
            todo = sorted(k for k in governing(table.loc[rows], assessments, round_ == 0) if k not in checked)
            hit = False
            for key in todo:
                checked.add(key)
                a = assessments[key]
                if (a.verdict.method != "competing_risk" or key not in inputs or a.estimates is None
                        or a.estimates.competing_risk is None or a.estimates.competing_risk.ordinary is None):
                    continue
                samples, pooled_tail = inputs[key]
                crs = a.estimates.competing_risk
                total = float(crs.logcdf(a.verdict.mpm))
                share = float(crs.ordinary.logcdf(a.verdict.mpm)) / total if total < 0 else 1.0
                check = stability_check(samples, mpm=a.verdict.mpm, level=a.estimates.mean_tension,
                                        storm_duration=storm, n_parameters=int(opts["n_parameters"]),
                                        method=opts["method"], pooled_tail=pooled_tail, ordinary_share=share)
                if check.stable:
                    continue
                logger.info("cell %s not assessable: %s", key, check.reason())
                assessments[key] = refuse_unstable(a, check, storm_duration=storm)
                at = table.index[np.logical_and.reduce([table[g] == v for g, v in zip(group, key)])]
                for k, v in assessments[key].columns().items():
                    table.loc[at, k] = v
                refused.append(key)
                hit = True
            if not hit:
                break
    logger.info("stability of the governing cells: %d checked, %d refused (%.2f s)", len(checked), len(refused),
                time.perf_counter() - t0)
    return table, assessments, refused


def returns_after_refusals(returns: pd.DataFrame, table: pd.DataFrame, assessments: dict, refused: list,
                           opts: dict, returns_of) -> pd.DataFrame:
    """``returns`` with the configurations of the ``refused`` cells computed again by
    ``returns_of(rows, assessments, opts)`` (:func:`moorfat.studies.loads.verdict_return_tensions`),
    the others kept."""
    if not refused or not len(returns):
        return returns
    again = {k[0] for k in refused}
    new = returns_of(table[table["configuration"].isin(again)], assessments, opts)
    out = pd.concat([returns[~returns["configuration"].isin(again)], new], ignore_index=True)
    return out.sort_values("configuration", kind="stable").reset_index(drop=True)
