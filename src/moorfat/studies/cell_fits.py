"""The cells' short-term fits on all cores: the Weibull route and the verdict of each cell.

:func:`fit_cell` fits one cell's pooled peaks with the study's ``[extremes]`` choices (the
Weibull route); :func:`fit_cells` runs every cell's fits (that and the verdict's estimates,
:func:`moorfat.studies.governing.assess_cell_samples`) in a process pool, one job per group
of cells that share configuration and tide case, whose events' tails are pooled among them
(:func:`moorfat.extremes.cells.pooled_cell_tails`). Used by :mod:`moorfat.studies.loads`.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..extremes.peaks import PeakSample
from ..extremes.short_term import ShortTermExtremes
from .governing import assess_cell_samples

__all__ = ["fit_cell", "fit_cells"]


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
    """(Weibull extremes or None, why not, the cell's verdict) of one cell."""
    import warnings

    samples, opts, pooled_tail = job
    assessment = assess_cell_samples(samples, opts, pooled_tail=pooled_tail)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # overflow of a runaway fit: judged below
            ext = _fit(samples, opts)
    except (InputError, ValueError, ArithmeticError) as exc:  # a cell whose peaks no Weibull fits
        return None, f"{type(exc).__name__}: {exc}", assessment
    if not (math.isfinite(ext.mpm) and math.isfinite(ext.q90)):
        return None, (f"the fitted Weibull (shape {ext.weibull.shape:.3g}) extrapolates to an unbounded storm "
                      "maximum (a snatch mixture: fit the upper tail, extremes.tail_quantile)"), assessment
    return ext, None, assessment


def _fit_group(job) -> tuple[list, dict]:
    """The fits of one group's cells (one configuration and tide case: :func:`_fit_job` each), their
    events' tails pooled among them first (:func:`moorfat.extremes.cells.pooled_cell_tails`), and
    those tails."""
    from ..extremes.cells import pooled_cell_tails  # cells with too few events: a tail from their neighbours

    cells, opts = job
    pooled = pooled_cell_tails({key: samples for key, samples in cells})
    return [_fit_job((samples, opts, pooled.get(key))) for key, samples in cells], pooled


def fit_cells(cells: list, opts: dict) -> tuple[list, dict]:
    """The cells' fits, ``cells`` a list of (key, samples), in their order, and the cells' pooled
    event tails (key -> :class:`~moorfat.extremes.event_tail.PooledTail`); a group of cells
    sharing configuration and tide case (``key[0]``, ``key[-1]``: their events' tails are pooled
    among them) is one job, on all cores when there are many cells (each group is independent)."""
    from .pool import default_workers

    groups: dict = {}
    for key, samples in cells:
        groups.setdefault((key[0], key[-1]), []).append((key, samples))
    jobs = [(members, opts) for members in groups.values()]
    n = default_workers()
    if len(cells) < 50 or n < 2 or len(jobs) < 2:
        done = [_fit_group(j) for j in jobs]
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn")
        with ProcessPoolExecutor(n, mp_context=ctx) as pool:
            done = list(pool.map(_fit_group, jobs, chunksize=max(1, len(jobs) // (8 * n))))
    by_key = {key: r for (members, _), (rows, _) in zip(jobs, done) for (key, _), r in zip(members, rows)}
    return [by_key[key] for key, _ in cells], {k: v for _, pooled in done for k, v in pooled.items()}
