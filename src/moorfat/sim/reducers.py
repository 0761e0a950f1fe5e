"""One record, run and reduced in place: the worker function of every executor.

:func:`evaluate_record` runs a :class:`moorfat.sim.record.RecordSpec` exactly as ``moorfat
simulate`` does (:func:`run_record`) and reduces it to plain row values where it ran (in
a pool worker, a dask worker or the calling process): the summary, the rainflow fatigue of
each component (:func:`fatigue_columns`) and the peaks and threshold statistics
(:func:`threshold_columns`, with :func:`record_peak_sample`, which ``moorfat extremes``
also takes on stored records), so only small rows travel back. :mod:`moorfat.studies.pool`
re-exports these functions.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

from ..hydro.radiation import HydroModel
from .record import RecordSpec

if TYPE_CHECKING:
    from ..extremes.short_term import PeakSample

__all__ = ["run_record", "evaluate_record", "fatigue_columns", "threshold_columns", "record_peak_sample"]


def run_record(spec: RecordSpec, hydro: HydroModel) -> Any:
    """Run one record exactly as ``moorfat simulate`` does.

    Parameters
    ----------
    spec : RecordSpec
    hydro : moorfat.hydro.radiation.HydroModel
        The model of ``spec``'s operating point and BEM table
        (:func:`moorfat.hydro.library.hydro_model`).

    Returns
    -------
    xarray.Dataset
        The record of :func:`moorfat.sim.simulation.simulate` (summary in ``attrs["summary"]``).
    """
    from ..waves.specs import wave_components
    from .simulation import simulate

    settings = spec.settings
    waves = wave_components(spec.run_waves, duration=settings.n_steps * settings.dt, source=spec.source)
    return simulate(spec.operating_point, hydro, waves, settings)


def evaluate_record(spec: RecordSpec, hydro: HydroModel) -> tuple[dict[str, Any], Any]:
    """Run one record and reduce it in place: the worker function of every executor.

    The reducers: the summary (:func:`moorfat.sim.simulation.summarize`), the rainflow
    fatigue of each component (:func:`fatigue_columns`) and, with a peak threshold,
    :func:`threshold_columns`.

    Returns
    -------
    values : dict
        The reduced row values (plain numbers).
    dataset : xarray.Dataset
        The record.
    """
    from ..fatigue.counting import tension_history

    ds = run_record(spec, hydro)
    values = dict(json.loads(ds.attrs["summary"]))
    thresholds = spec.peak_threshold is not None or spec.extremes or spec.low_tension_threshold is not None
    history = None
    if (spec.fatigue or thresholds) and ds["time"].size:
        # the fairlead history after the transient, made once for the count and the peaks
        start = float(values.get("summary_start_s", 0.0)) - float(ds["time"].values[0])
        history = tension_history(ds, "tension_fairlead", start=max(start, 0.0))
    if spec.fatigue:
        values.update(fatigue_columns(ds, spec, history=history))
    if thresholds:
        values.update(threshold_columns(ds, spec, history=history))
    return values, ds


def fatigue_columns(ds: Any, spec: RecordSpec, *, history: Any = None) -> dict[str, float]:
    """Fatigue of one record for the spec's components, as flat row columns.

    Same numbers as ``moorfat simulate`` writes to ``fatigue.json`` and as
    ``moorfat fatigue`` prints (rainflow after the transient, see
    :func:`moorfat.fatigue.assess_run`); the spectral cross-checks are left out.
    ``history``: the record's fairlead :func:`moorfat.fatigue.counting.tension_history` after the
    transient, when the caller has it (made here otherwise).

    Returns
    -------
    dict
        ``fatigue_duration_s`` [s] and, per component ``NAME``,
        ``fatigue.NAME.n_cycles`` [cycles], ``fatigue.NAME.damage_per_record`` [-],
        ``fatigue.NAME.del_N`` [N], ``fatigue.NAME.load_moment`` (``sum n S^m``
        [N^m cycles]) and ``fatigue.NAME.del_m`` (its slope ``m``).
    """
    from ..fatigue.damage import run_fatigue_rows

    a = spec.assessment
    given = None if history is None else {"tension_fairlead": history.value}
    rows = run_fatigue_rows(ds, a.fatigue, n_ref=a.n_ref, m=a.del_m, spectral=False, histories=given)
    out: dict[str, float] = {"fatigue_duration_s": float(rows[0]["duration_s"])}
    for r in rows:
        name = r["component"]
        out[f"fatigue.{name}.n_cycles"] = float(r["n_cycles"])
        out[f"fatigue.{name}.damage_per_record"] = float(r["damage_per_record"])
        out[f"fatigue.{name}.del_N"] = float(r["del"])
        # sum n S^m of the record (S the tension range [N], m the DEL slope): lets
        # records be combined into a DEL over any exposure
        out[f"fatigue.{name}.load_moment"] = float(r["del"]) ** float(r["del_m"]) * float(r["del_n_ref"])
        out[f"fatigue.{name}.del_m"] = float(r["del_m"])
    return out


def threshold_columns(ds: Any, spec: RecordSpec, *, history: Any = None) -> dict[str, Any]:
    """Peaks and threshold statistics of one record's fairlead tension after the transient.

    Peaks are the maxima between successive up-crossings of the mean
    (:func:`moorfat.extremes.record_peaks`), taken on the record's tension history
    (:func:`moorfat.fatigue.counting.tension_history`: the samples merged with the turning points
    of every sub-step, so snatch peaks between samples count at their height); the mean
    level, the spread, the record length and the low-tension fraction are the samples'.
    ``history``: that history, when the caller has it (made here otherwise).

    Returns
    -------
    dict
        With ``spec.peak_threshold``: ``peaks_over_threshold`` (peaks of ``T - F_p`` above
        it) and ``n_peaks`` [-]; with ``spec.low_tension_threshold``: ``low_tension_fraction``
        [-]; with ``spec.extremes``: ``peaks`` (the :class:`moorfat.extremes.PeakSample`
        as plain data).
    """
    import numpy as np

    from ..extremes.short_term import peaks_over_threshold

    summary = json.loads(ds.attrs["summary"])
    t = ds["time"].values
    start = float(summary.get("summary_start_s", 0.0))
    keep = t >= start
    tension = np.asarray(ds["tension_fairlead"].values[keep], dtype=float)
    out: dict[str, Any] = {}
    if len(tension) < 3:
        return out
    sample = record_peak_sample(ds, "tension_fairlead", start=start - float(t[0]), history=history)
    if spec.peak_threshold is not None:
        out["peaks_over_threshold"] = peaks_over_threshold(sample, pretension=summary["pretension_N"],
                                                           threshold=float(spec.peak_threshold))
        out["n_peaks"] = int(sample.n_peaks)
    if spec.low_tension_threshold is not None:
        out["low_tension_fraction"] = float(np.count_nonzero(tension < spec.low_tension_threshold) / tension.size)
    if spec.extremes:
        out["peaks"] = sample.to_dict()
    return out


def record_peak_sample(ds: Any, signal: str = "tension_fairlead", *, start: float = 0.0,
                       history: Any = None) -> PeakSample:
    """Peaks of one record's tension after the transient, as the study's workers take them.

    Peaks are the maxima between successive up-crossings of the mean
    (:func:`moorfat.extremes.record_peaks`) on the record's tension history
    (:func:`moorfat.fatigue.counting.tension_history`: the samples merged with the turning points
    of every sub-step); the mean level, the spread and the record length (kept samples x
    the median step, :func:`moorfat.fatigue.counting.record_window`) are the samples'.

    Parameters
    ----------
    ds : xarray.Dataset or mapping
        A record (:func:`run_record`, or a stored one read by
        :func:`moorfat.sim.timeseries.read_record`): ``time`` [s], ``signal`` [N] and
        optionally its turning-point series.
    signal : str
        Tension variable (``"tension_fairlead"``, ``"tension_pto"``).
    start : float
        Transient discarded from the first sample [s].
    history : moorfat.fatigue.counting.History, optional
        The signal's history after ``start``, when the caller has it (made here otherwise).

    Returns
    -------
    moorfat.extremes.PeakSample
        One record: excesses of the peaks over the record's mean [N], mean [N], standard
        deviation [N], duration [s], the record's largest value [N].

    Raises
    ------
    InputError
        Fewer than 3 samples after the transient, or a time that does not increase.
    """
    import numpy as np

    from ..fatigue.counting import record_window, tension_history
    from ..extremes.short_term import record_peaks

    keep, duration = record_window(np.asarray(ds["time"], dtype=float), start=start)
    tension = np.asarray(ds[signal], dtype=float)[keep]
    if history is None:
        history = tension_history(ds, signal, start=start)
    return record_peaks(history.value, duration=duration, level=float(np.mean(tension)), std=float(np.std(tension)))
