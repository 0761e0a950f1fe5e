"""One record, run and reduced in place: the worker function of every executor.

:func:`evaluate_record` runs a :class:`moorfat.sim.record.RecordSpec` exactly as ``moorfat
simulate`` does (:func:`run_record`) and reduces it where it ran (in a pool worker, a dask
worker or the calling process) to a :class:`RecordResult` (:func:`reduce_record`): the
summary, the rainflow fatigue of each component (:func:`fatigue_columns`) and the peaks
and threshold statistics (:func:`threshold_columns`, with :func:`record_peak_sample`, which
``moorfat extremes`` also takes on stored records), so only a small result travels back.
:meth:`RecordResult.to_dict` is the record's row in the result store (nested JSON);
:meth:`RecordResult.from_dict` reads it back, and reads the flat rows earlier versions
journaled too; :meth:`RecordResult.to_row` is the flat view (the columns of
``simulate_batch``'s summaries and of a study's ``cases.csv``). :mod:`moorfat.studies.pool`
re-exports these functions.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..hydro.radiation import HydroModel
from .record import RecordSpec

if TYPE_CHECKING:
    from ..extremes.short_term import PeakSample
    from ..extremes.snatch import PopulationSample

__all__ = ["RecordResult", "ComponentFatigue", "Thresholds", "run_record", "evaluate_record", "reduce_record",
           "survival_columns", "label_record_peaks", "fatigue_columns", "threshold_columns", "record_peak_sample",
           "ROW_META", "flat_row"]

#: Keys of a result row that are about the run, not the record's result.
ROW_META = ("index", "label", "seed", "error", "wall_seconds", "worker_pid")


def run_record(spec: RecordSpec, hydro: HydroModel, *, dataset: bool = True) -> Any:
    """Run one record exactly as ``moorfat simulate`` does.

    Parameters
    ----------
    spec : RecordSpec
    hydro : moorfat.hydro.radiation.HydroModel
        The model of ``spec``'s operating point and BEM table
        (:func:`moorfat.hydro.library.hydro_model`).
    dataset : bool
        ``False``: the record's arrays (:class:`moorfat.sim.record_output.RecordArrays`), no
        xarray dataset (see :func:`moorfat.sim.simulation.simulate`).

    Returns
    -------
    xarray.Dataset or RecordArrays
        The record of :func:`moorfat.sim.simulation.simulate` (summary in ``attrs["summary"]``).
    """
    from ..waves.specs import wave_components
    from .simulation import simulate

    settings = spec.settings
    waves = wave_components(spec.run_waves, duration=settings.n_steps * settings.dt, source=spec.source)
    return simulate(spec.operating_point, hydro, waves, settings, dataset=dataset)


def evaluate_record(spec: RecordSpec, hydro: HydroModel, *, dataset: bool = True) -> tuple[RecordResult, Any]:
    """Run one record and reduce it in place: the worker function of every executor.

    The reducers run on the record's arrays (:func:`run_record` with ``dataset=False``: the
    tension history made once for the summary, the count and the peaks); the xarray
    dataset of the same arrays is built only when asked (a study that keeps its time
    series), so the result is the same either way.

    Parameters
    ----------
    spec : RecordSpec
    hydro : moorfat.hydro.radiation.HydroModel
    dataset : bool
        Also return the record as an xarray.Dataset (``False``: ``None``, the study's path).

    Returns
    -------
    result : RecordResult
        The reducers' output (:func:`reduce_record`).
    dataset : xarray.Dataset or None
        The record (``None`` with ``dataset=False``).
    """
    from .record_output import RecordArrays

    record = run_record(spec, hydro, dataset=False)
    result = reduce_record(record, spec)
    if not dataset:
        return result, None
    return result, record.to_dataset() if isinstance(record, RecordArrays) else record


def reduce_record(ds: Any, spec: RecordSpec) -> RecordResult:
    """The reducers of one record: what a study keeps of it.

    The summary (:func:`moorfat.sim.simulation.summarize`, as the record carries it), the
    rainflow fatigue of each component of ``spec.fatigue`` (:func:`fatigue_columns`) and,
    with a peak threshold, extremes or a low-tension threshold, :func:`threshold_columns`.

    Parameters
    ----------
    ds : xarray.Dataset or RecordArrays
        The record (:func:`run_record`).
    spec : RecordSpec

    Returns
    -------
    RecordResult
    """
    summary = dict(json.loads(ds.attrs["summary"]))
    if spec.device.survival_hm0 is not None:
        summary.update(survival_columns(summary, spec.in_survival))
    thresholds = spec.peak_threshold is not None or spec.extremes or spec.low_tension_threshold is not None
    history = None
    time = _values(ds, "time")
    if (spec.fatigue or thresholds) and time.size:
        # the fairlead history after the transient, made once for the summary, the count and the peaks
        start = float(summary.get("summary_start_s", 0.0)) - float(time[0])
        history = _history(ds, "tension_fairlead", max(start, 0.0))
    duration, fatigue = _fatigue(ds, spec, history, summary) if spec.fatigue else (None, {})
    counts, peaks = _thresholds(ds, spec, history) if thresholds else (None, None)
    return RecordResult(summary=summary, fatigue_duration=duration, fatigue=fatigue, thresholds=counts, peaks=peaks)


def _values(record: Any, name: str) -> Any:
    """A record's variable as a NumPy array (an xarray.Dataset's or a RecordArrays', no copy)."""
    import numpy as np

    return np.asarray(record[name])


def _history(record: Any, signal: str, start: float) -> Any:
    """:func:`moorfat.fatigue.counting.tension_history` of a record; a RecordArrays gives the one it
    made for its summary (the same arrays: one history per record)."""
    from .record_output import RecordArrays

    if isinstance(record, RecordArrays):
        return record.history(signal, start)
    from ..fatigue.counting import tension_history

    return tension_history(record, signal, start=start)


def survival_columns(summary: dict[str, Any], in_survival: bool) -> dict[str, Any]:
    """A record's energy with survival mode: none is counted above the operating limit.

    Parameters
    ----------
    summary : dict
        The record's summary (``mean_power_W``, ``mean_effective_power_W`` [W]).
    in_survival : bool
        The record ran in survival mode.

    Returns
    -------
    dict
        ``survival`` (bool); in survival mode ``mean_power_W`` and ``mean_effective_power_W``
        0 (the device is not producing) and ``survival_dissipated_power_W``, the power its
        survival damper took [W].
    """
    if not in_survival:
        return {"survival": False}
    return {"survival": True, "survival_dissipated_power_W": float(summary.get("mean_power_W", 0.0)),
            "mean_power_W": 0.0, "mean_effective_power_W": 0.0}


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
    duration, fatigue = _fatigue(ds, spec, history)
    return RecordResult(fatigue_duration=duration, fatigue=fatigue).to_row()


def _fatigue(ds: Any, spec: RecordSpec, history: Any,
             summary: dict | None = None) -> tuple[float, dict[str, ComponentFatigue]]:
    """The record length after the transient [s] and each component's fatigue (:func:`fatigue_columns`;
    ``summary``: the record's summary when the caller has read it, for its ``summary_start_s``)."""
    from ..fatigue.damage import run_fatigue_rows

    a = spec.assessment
    given = None if history is None else {"tension_fairlead": history.value}
    start = None if summary is None else float(summary.get("summary_start_s", 0.0))  # as run_fatigue_rows reads it
    rows = run_fatigue_rows(ds, a.fatigue, start=start, n_ref=a.n_ref, m=a.del_m, spectral=False, histories=given)
    out = {}
    for r in rows:
        # sum n S^m of the record (S the tension range [N], m the DEL slope): lets
        # records be combined into a DEL over any exposure
        out[r["component"]] = ComponentFatigue(
            n_cycles=float(r["n_cycles"]), damage=float(r["damage_per_record"]), equivalent_load=float(r["del"]),
            load_moment=float(r["del"]) ** float(r["del_m"]) * float(r["del_n_ref"]), slope=float(r["del_m"]))
    return float(rows[0]["duration_s"]), out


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
    counts, peaks = _thresholds(ds, spec, history)
    return RecordResult(thresholds=counts, peaks=peaks).to_row() if counts is not None else {}


def _thresholds(ds: Any, spec: RecordSpec, history: Any) -> tuple[Thresholds | None, PeakSample | None]:
    """The threshold statistics and (with ``spec.extremes``) the peaks (:func:`threshold_columns`);
    ``(None, None)`` for a record of fewer than 3 samples after the transient."""
    import numpy as np

    from ..extremes.short_term import peaks_over_threshold

    summary = json.loads(ds.attrs["summary"])
    t = _values(ds, "time")
    start = float(summary.get("summary_start_s", 0.0))
    keep = t >= start
    tension = np.asarray(_values(ds, "tension_fairlead")[keep], dtype=float)
    if len(tension) < 3:
        return None, None
    sample = record_peak_sample(ds, "tension_fairlead", start=start - float(t[0]), history=history)
    over = n_peaks = low = None
    if spec.peak_threshold is not None:
        over = peaks_over_threshold(sample, pretension=summary["pretension_N"], threshold=float(spec.peak_threshold))
        n_peaks = int(sample.n_peaks)
    if spec.low_tension_threshold is not None:
        low = float(np.count_nonzero(tension < spec.low_tension_threshold) / tension.size)
    if not spec.extremes:
        return Thresholds(over, n_peaks, low), None
    if history is None:
        history = _history(ds, "tension_fairlead", start - float(t[0]))
    return Thresholds(over, n_peaks, low), label_record_peaks(ds, sample, history, start=start)


def label_record_peaks(ds: Any, sample: PeakSample, history: Any, *, start: float) -> PopulationSample:
    """One record's peaks labelled ordinary, stop contact or slack re-tension from its event table.

    The peaks of ``sample`` (:func:`record_peak_sample`, maxima between mean up-crossings of
    ``history``) are timed by :func:`moorfat.extremes.upcrossing_peak_indices` on the same
    history and labelled by :func:`moorfat.extremes.snatch.label_peaks` (a peak within
    ``[event_start, event_end + 2 s]`` belongs to its event; events that start in the
    transient are left out). The sample's own numbers (excesses, level, spread, duration,
    record maximum) are kept exactly; the labels and one peak per event are added.

    Parameters
    ----------
    ds : xarray.Dataset or mapping
        The record, with the event table ``event_kind``, ``event_start`` [s], ``event_end``
        [s], ``event_peak_tension`` [N] (a record without one has no events).
    sample : moorfat.extremes.PeakSample
        Its peaks after the transient, one record.
    history : moorfat.fatigue.counting.History
        The tension history the peaks were taken on (times absolute, as ``ds["time"]``).
    start : float
        Start of the kept record (``summary_start_s``) [s], absolute.

    Returns
    -------
    moorfat.extremes.snatch.PopulationSample
    """
    import numpy as np

    from ..extremes.peaks import upcrossing_peak_indices
    from ..extremes.snatch import PopulationSample, label_peaks

    idx = upcrossing_peak_indices(history.value, level=sample.level)
    if idx.size != sample.n_peaks:  # one history, one level: the same cycles
        raise RuntimeError(f"{idx.size} timed peaks for {sample.n_peaks} peaks of the record")
    names = ("event_kind", "event_start", "event_end", "event_peak_tension")
    ev = {k: (np.asarray(ds[k]) if k in ds else np.zeros(0)) for k in names}
    lab = label_peaks(np.asarray(history.time)[idx], sample.peaks, level=sample.level, duration=sample.duration,
                      start=start, record_maximum=float(sample.record_maxima[0]), std=sample.std, **ev)
    return PopulationSample(sample.excess, lab.population, sample.level, sample.std, sample.duration,
                            lab.event_excess, lab.event_population, sample.record_maxima, sample.record_durations,
                            lab.window)


def _peaks_from_dict(data: Mapping[str, Any]) -> PeakSample:
    """A row's ``peaks``: a :class:`moorfat.extremes.snatch.PopulationSample` when labelled
    (:func:`label_record_peaks`), else (journaled by an older version) a PeakSample."""
    from ..extremes.short_term import PeakSample
    from ..extremes.snatch import PopulationSample

    return PopulationSample.from_dict(data) if "population" in data else PeakSample.from_dict(data)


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


# ============================================================================ the typed result
#: ComponentFatigue field -> its key in the store row and in the columns ``fatigue.NAME.<key>``.
_FATIGUE_KEYS = {"n_cycles": "n_cycles", "damage": "damage_per_record", "equivalent_load": "del_N",
                 "load_moment": "load_moment", "slope": "del_m"}
_THRESHOLD_KEYS = ("peaks_over_threshold", "n_peaks", "low_tension_fraction")


def _plain(value: Any) -> Any:
    """A JSON value: numpy scalars as Python numbers, NaN and infinities as None (nested; the
    ``"null"`` rule of :func:`moorfat.output.plain_json`, as the journal's rows)."""
    from ..output import plain_json

    return plain_json(value, nonfinite="null")


def _number(value: Any) -> float:
    return math.nan if value is None else float(value)


@dataclass(frozen=True)
class ComponentFatigue:
    """Rainflow fatigue of one component in one record (after the transient).

    Attributes
    ----------
    n_cycles : float
        Counted cycles (half cycles as 0.5) [-].
    damage : float
        Miner damage of the record [-].
    equivalent_load : float
        Damage-equivalent tension range of the record (DEL) [N].
    load_moment : float
        ``sum n S^m`` of the record (``S`` the tension range, ``m`` :attr:`slope`)
        [N^m]: lets records be combined into a DEL over any exposure.
    slope : float
        The DEL's S-N slope ``m`` [-].
    """

    n_cycles: float
    damage: float
    equivalent_load: float
    load_moment: float
    slope: float

    def to_dict(self) -> dict[str, float | None]:
        """``n_cycles``, ``damage_per_record``, ``del_N``, ``load_moment``, ``del_m`` (the row keys)."""
        return {key: _plain(float(getattr(self, name))) for name, key in _FATIGUE_KEYS.items()}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ComponentFatigue:
        """Inverse of :meth:`to_dict` (a key missing is NaN)."""
        return cls(**{name: _number(data.get(key)) for name, key in _FATIGUE_KEYS.items()})


@dataclass(frozen=True)
class Thresholds:
    """Threshold statistics of one record's fairlead tension after the transient (None: not asked).

    Attributes
    ----------
    peaks_over_threshold : int or None
        Peaks of ``T - F_p`` above the study's ``peak_threshold_N`` [-].
    n_peaks : int or None
        Peaks of the record (maxima between mean up-crossings) [-].
    low_tension_fraction : float or None
        Fraction of the samples below the low-tension threshold [-].
    """

    peaks_over_threshold: int | None = None
    n_peaks: int | None = None
    low_tension_fraction: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """The statistics that were computed, by name."""
        return {k: _plain(getattr(self, k)) for k in _THRESHOLD_KEYS if getattr(self, k) is not None}


@dataclass(frozen=True)
class RecordResult:
    """What a study keeps of one record: the reducers' output (:func:`reduce_record`).

    Attributes
    ----------
    summary : dict
        The simulator's summary (:func:`moorfat.sim.simulation.summarize`) by its JSON keys,
        units in the names: ``mean_power_W`` [W], ``max_tension_N`` [N], ``slack_events``
        [-], ``end_stop_law`` (text), ... (``None`` where a value does not exist, e.g. no
        snatch event). Read-only by convention.
    fatigue_duration : float or None
        Record length after the transient that the fatigue and the counts refer to [s]
        (``None`` without fatigue components).
    fatigue : dict of str to ComponentFatigue
        Per fatigue component, in the spec's order.
    thresholds : Thresholds or None
        Peak and low-tension statistics (``None`` when none was asked).
    peaks : moorfat.extremes.PeakSample or None
        The record's peaks (with ``extremes``), for the cells' short-term fits.
    """

    summary: dict = field(default_factory=dict)
    fatigue_duration: float | None = None
    fatigue: dict = field(default_factory=dict)
    thresholds: Thresholds | None = None
    peaks: PeakSample | None = None

    def to_dict(self) -> dict[str, Any]:
        """The record's row in the result store: plain nested JSON (NaN as None).

        ``{"summary": {...}, "fatigue_duration_s": ..., "fatigue": {NAME: {"n_cycles",
        "damage_per_record", "del_N", "load_moment", "del_m"}}, "thresholds": {...},
        "peaks": PeakSample.to_dict()}``; the parts a record has not are left out.
        """
        out: dict[str, Any] = {"summary": _plain(self.summary)}
        if self.fatigue_duration is not None:
            out["fatigue_duration_s"] = _plain(float(self.fatigue_duration))
        if self.fatigue:
            out["fatigue"] = {name: c.to_dict() for name, c in self.fatigue.items()}
        if self.thresholds is not None:
            out["thresholds"] = self.thresholds.to_dict()
        if self.peaks is not None:
            out["peaks"] = _plain(self.peaks.to_dict())
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> RecordResult:
        """A result from its store row (:meth:`to_dict`), or from a flat row.

        The flat form (``fatigue_duration_s``, ``fatigue.NAME.n_cycles``, ...,
        ``peaks_over_threshold``, ``peaks`` and the summary's keys side by side, as
        :meth:`to_row` gives and as versions before the nested row journaled them) is read
        too, so a result store written by an earlier version is reused as it is. Keys of
        the run (:data:`ROW_META`) are ignored.
        """
        from ..extremes.short_term import PeakSample

        if "summary" in data:
            thr = data.get("thresholds")
            peaks = data.get("peaks")
            duration = data.get("fatigue_duration_s")
            return cls(summary=dict(data["summary"]), fatigue_duration=None if duration is None else float(duration),
                       fatigue={str(k): ComponentFatigue.from_dict(v) for k, v in (data.get("fatigue") or {}).items()},
                       thresholds=None if thr is None else Thresholds(**{k: thr.get(k) for k in _THRESHOLD_KEYS}),
                       peaks=None if peaks is None else _peaks_from_dict(peaks))
        summary: dict[str, Any] = {}
        parts: dict[str, dict[str, Any]] = {}
        thresholds: dict[str, Any] = {}
        for key, value in data.items():
            if key in ROW_META or key in ("fatigue_duration_s", "peaks"):
                continue
            if key in _THRESHOLD_KEYS:
                thresholds[key] = value
            elif key.startswith("fatigue.") and key.count(".") >= 2:
                name, item = key[len("fatigue."):].rsplit(".", 1)
                parts.setdefault(name, {})[item] = value
            else:
                summary[key] = value
        duration = data.get("fatigue_duration_s")
        peaks = data.get("peaks")
        return cls(summary=summary, fatigue_duration=None if duration is None else float(duration),
                   fatigue={name: ComponentFatigue.from_dict(v) for name, v in parts.items()},
                   thresholds=Thresholds(**thresholds) if thresholds else None,
                   peaks=None if peaks is None else _peaks_from_dict(peaks))

    def to_row(self) -> dict[str, Any]:
        """The flat view: the summary's keys, ``fatigue_duration_s``, ``fatigue.NAME.<key>`` per
        component, the threshold statistics and ``peaks`` (plain data), in that order."""
        out = dict(self.summary)
        if self.fatigue_duration is not None:
            out["fatigue_duration_s"] = float(self.fatigue_duration)
        for name, c in self.fatigue.items():
            for fname, key in _FATIGUE_KEYS.items():
                out[f"fatigue.{name}.{key}"] = float(getattr(c, fname))
        if self.thresholds is not None:
            out.update(self.thresholds.to_dict())
        if self.peaks is not None:
            out["peaks"] = self.peaks.to_dict()
        return out


def flat_row(row: Mapping[str, Any]) -> dict[str, Any]:
    """A result row with the record's result flat: ``index``, ``label``, ``seed``, ``error``, the
    :meth:`RecordResult.to_row` columns, ``wall_seconds``, ``worker_pid`` (the layout of the rows
    versions before the nested row journaled; a flat or a failed row is kept as it is)."""
    head = {k: row[k] for k in ROW_META[:4] if k in row}
    tail = {k: row[k] for k in ROW_META[4:] if k in row}
    if "summary" in row:
        body = RecordResult.from_dict(row).to_row()
    else:
        body = {k: v for k, v in row.items() if k not in ROW_META}
    return {**head, **body, **tail}
