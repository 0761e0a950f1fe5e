"""More seeds for the cells that govern: storm-length records until the seed maxima settle them.

The ``[extremes]`` keys ``governing_seeds`` and ``mpm_interval``
(:mod:`moorfat.studies.loads`): each configuration's governing cell (:func:`governing_cells`)
is run again with seeds of storm length (:func:`governing_records`: ordinary records of
the cell's sea state and tide case with seeds the study has not used) through the study's
runner, and more are added until the MPM's bootstrap interval is within the stated width
(:func:`refine_governing_cells`); the cell's verdict is then that of those seeds alone.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

#: Most seeds the ``mpm_interval`` search runs per governing cell.
MAX_GOVERNING_SEEDS: int = 200

logger = logging.getLogger(__name__)

__all__ = ["MAX_GOVERNING_SEEDS", "assess_cell_samples", "governing_cells", "governing_records",
           "refine_governing_cells"]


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
