"""The output of a record: the xarray dataset (the one layout every record has, the
spring line's and the MoorDyn line's), its turning points, extremes and JSON summary.

:func:`record_output` assembles a record as plain arrays (:class:`RecordArrays`: the
dataset's variables by name, its attributes, and the tension histories made from them,
each made once); :meth:`RecordArrays.to_dataset` is the xarray dataset of the same arrays
(:func:`record_dataset`, what ``moorfat simulate`` writes). A study's worker reduces the
arrays (:mod:`moorfat.sim.reducers`) and builds no dataset.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Iterator, Mapping
from dataclasses import asdict
from typing import Any

import numpy as np

from ..model.statics import OperatingPoint
from .assembly import OUTPUT_VARIABLES, SimulationSettings
from .record_warnings import contact_warnings

logger = logging.getLogger(__name__)


class RecordArrays(Mapping):
    """A record's output as plain arrays: its dataset's variables without the dataset.

    A read-only mapping of variable name -> values (``time``, the :data:`OUTPUT_VARIABLES`,
    the event table over ``event``, the turning points over ``turning_point``), with the
    dataset's :attr:`attrs` (``summary``, ``settings``, ...), the dimension and attributes
    of every variable, and the record's tension histories
    (:func:`moorfat.fatigue.counting.tension_history`) made once and kept (:meth:`history`).

    Parameters
    ----------
    variables : dict
        Name -> ``(dimension, values, attributes)``, as the dataset's constructor takes them.
    attrs : dict
        The dataset's attributes.
    """

    def __init__(self, variables: dict[str, tuple[str, np.ndarray, dict]], attrs: dict[str, Any]):
        self._variables = variables
        self.attrs = attrs
        self._histories: dict[tuple[str, float], Any] = {}

    def __getitem__(self, name: str) -> np.ndarray:
        return self._variables[name][1]

    def __iter__(self) -> Iterator[str]:
        return iter(self._variables)

    def __len__(self) -> int:
        return len(self._variables)

    def history(self, signal: str = "tension_fairlead", start: float = 0.0) -> Any:
        """:func:`moorfat.fatigue.counting.tension_history` of ``signal`` from ``time[0] + start`` [s]
        (made on the first call, the same arrays after; callers must not alter them)."""
        key = (signal, float(start))
        if key not in self._histories:
            from ..fatigue.counting import tension_history

            self._histories[key] = tension_history(self, signal, start=start)
        return self._histories[key]

    def to_dataset(self) -> Any:
        """The record as :func:`moorfat.sim.simulation.simulate` returns it (xarray.Dataset of
        these arrays, :attr:`attrs` copied)."""
        import xarray as xr

        # one constructor call (``time``, named after its dimension, becomes the index
        # coordinate in this position): merging the event variables in afterwards re-aligns
        # the whole dataset (1-3 ms per record, a tenth to a fifth of a 600 s record)
        ds = xr.Dataset(self._variables)
        ds.attrs.update(self.attrs)
        return ds


def record_output(point: OperatingPoint, settings: SimulationSettings, *, time: np.ndarray, data: dict,
                  events: np.ndarray, turning: np.ndarray, stats: np.ndarray, ramp: float,
                  summary_start: float) -> RecordArrays:
    """Assemble a record's arrays and summary (the one layout every record has).

    Parameters
    ----------
    point : OperatingPoint
        The operating point simulated (its pretension and the device's laws go into the summary).
    settings : SimulationSettings
    time : numpy.ndarray
        Output times, shape (n_out,) [s].
    data : dict
        The :data:`OUTPUT_VARIABLES` by name, each shape (n_out,).
    events : numpy.ndarray
        Event table, shape (n_events, ``integrator.N_EVENT_COLS``).
    turning : numpy.ndarray
        Turning points, shape (n_tp, 2) (time [s], tension [N], one series for both
        tensions) or (n_tp, 3) (time, fairlead tension, tension after the PTO [N]).
    stats : numpy.ndarray
        Running statistics in the integrator's layout, shape (``integrator.N_STATS``,).
    ramp, summary_start : float
        Ramp duration and start of the summary window [s].

    Returns
    -------
    RecordArrays
        The variables and attributes of the record's dataset (``attrs["summary"]``, the
        JSON summary, and ``attrs["settings"]``); its fairlead tension history from
        ``summary_start`` made (the summary's extremes come from it).
    """
    ev = events
    ev_vars = {
        "event_kind": ("event", np.array([{1: "upper_stop", -1: "lower_stop", 2: "slack"}[int(k)] for k in ev[:, 0]], dtype=str),
                       {"long_name": "snatch event: upper_stop, lower_stop or slack"}),
        "event_start": ("event", ev[:, 1], {"units": "s", "long_name": "time the stop engaged or the line went slack"}),
        "event_end": ("event", ev[:, 2], {"units": "s", "long_name": "time it disengaged or re-tightened"}),
        "event_peak_tension": ("event", ev[:, 3], {"units": "N", "long_name": "peak tension from the start to 2 s after the end"}),
        "event_rise_time": ("event", ev[:, 4] - ev[:, 1], {"units": "s", "long_name": "time from the event start to its peak tension"}),
    }
    variables = {
        **{k: ("time", v, {"units": OUTPUT_VARIABLES[k][0], "long_name": OUTPUT_VARIABLES[k][1]}) for k, v in data.items()},
        "time": ("time", time, {"units": "s", "long_name": "time"}),
        **ev_vars,
        **_turning_point_variables(turning),
    }
    record = RecordArrays(variables, {})
    summary = _summary_from_stats(stats, point=point, events=ev)
    summary.update(_extremes(record, start=summary_start))
    summary["ramp_duration_s"] = ramp
    summary["summary_start_s"] = summary_start
    record.attrs["summary"] = json.dumps(summary)
    record.attrs["settings"] = json.dumps(asdict(settings))
    record.attrs["phase_convention"] = "exp(+i omega t)"
    return record


def record_dataset(point: OperatingPoint, settings: SimulationSettings, *, time: np.ndarray, data: dict,
                   events: np.ndarray, turning: np.ndarray, stats: np.ndarray, ramp: float, summary_start: float):
    """Assemble a record's dataset and summary: :func:`record_output` as an xarray.Dataset.

    Parameters are those of :func:`record_output`.

    Returns
    -------
    xarray.Dataset
        As :func:`simulate` returns it (``attrs["summary"]``, ``attrs["settings"]``).
    """
    return record_output(point, settings, time=time, data=data, events=events, turning=turning, stats=stats,
                         ramp=ramp, summary_start=summary_start).to_dataset()


def _turning_point_variables(tp: np.ndarray) -> dict:
    """The integrator's turning points as dataset variables over ``turning_point``.

    ``tp`` has shape (n_tp, 2): time [s] and fairlead tension [N] (the tension after the
    PTO equals the fairlead tension in this model, massless power unit: both signals get
    the same series), or (n_tp, 3): time and the two tensions [N] at the points where
    either turns (a line with its own dynamics, :mod:`moorfat.sim.moordyn`).
    """
    from ..fatigue.counting import TURNING_POINT_DIM, TURNING_POINT_TIME, turning_point_variable

    dim = TURNING_POINT_DIM
    note = ("turning points (local maxima and minima) of the tension evaluated at every integration step and "
            "sub-step, whatever the output step, plus the first and last points and the point at the summary "
            "start; merged with the sampled series they give the history counts and extremes see "
            "(moorfat.fatigue.counting.tension_history)")
    out = {TURNING_POINT_TIME: (dim, tp[:, 0].copy(), {"units": "s", "long_name": "time of the turning point"})}
    for col, name in enumerate(("tension_fairlead", "tension_pto"), start=1):
        out[turning_point_variable(name)] = (dim, tp[:, min(col, tp.shape[1] - 1)].copy(), {
            "units": "N", "long_name": f"{OUTPUT_VARIABLES[name][1]}: {note}", "sampled_series": name})
    return out


def _extremes(record, *, start: float) -> dict:
    """Maximum and minimum fairlead tension after ``start`` [s] and the time of the maximum,
    from the record's :func:`moorfat.fatigue.counting.tension_history` (the one origin of a record's
    extremes; ``record``: the record's arrays by variable name, a :class:`RecordArrays`
    keeps the history for the reducers)."""
    if isinstance(record, RecordArrays):
        h = record.history("tension_fairlead", start)
    else:
        from ..fatigue.counting import tension_history

        h = tension_history(record, "tension_fairlead", start=start)
    i_max = int(np.argmax(h.value))
    i_min = int(np.argmin(h.value))
    return {"max_tension_N": float(h.value[i_max]), "min_tension_N": float(h.value[i_min]),
            "time_of_max_tension_s": float(h.time[i_max])}


def _summary_from_stats(stats, *, point, events) -> dict:
    from . import integrator as S
    span = stats[S.S_SPAN]
    weight = stats[S.S_N] if stats[S.S_N] > 0 else 1.0
    mean = stats[S.S_SUM] / weight
    var = max(stats[S.S_SUM2] / weight - mean * mean, 0.0)
    snatch = float(events[:, 3].max()) if len(events) else None
    return {
        "mean_power_W": float(stats[S.S_ENERGY] / span) if span > 0 else 0.0,
        "mean_effective_power_W": float(stats[S.S_EFFECTIVE] / span) if span > 0 else 0.0,
        "max_tension_N": float(stats[S.S_MAX]),
        "min_tension_N": float(stats[S.S_MIN]),
        "mean_tension_N": float(mean),
        "std_tension_N": float(math.sqrt(var)),
        "time_of_max_tension_s": float(stats[S.S_T_MAX]),
        "slack_fraction": float(stats[S.S_SLACK_STEPS] / span) if span > 0 else 0.0,
        "end_stop_hits_upper": int(stats[S.S_HITS_UP]),
        "end_stop_hits_lower": int(stats[S.S_HITS_LO]),
        "slack_events": int(stats[S.S_SLACK_EVENTS]),
        "max_snatch_tension_N": snatch,
        "max_stop_entry_tension_N": float(stats[S.S_MAX_ENTRY]) if stats[S.S_HITS_UP] else None,
        "end_stop_engaged_fraction": float(stats[S.S_ENGAGED_STEPS] / span) if span > 0 else 0.0,
        "excitation_work_J": float(stats[S.S_W_EXC]),
        "pto_energy_J": float(stats[S.S_ENERGY]),
        "radiated_energy_J": float(stats[S.S_E_RAD]),
        "stop_and_lock_dissipation_J": float(stats[S.S_E_STOP]),
        "pretension_N": float(point.pretension),
        "end_stop_law": point.device.end_stop_law,
        "control": point.device.control,
        "warnings": contact_warnings(point, stats[S.S_HITS_UP] + stats[S.S_HITS_LO], stats[S.S_SLACK_EVENTS]),
    }


def summarize(ds) -> dict:
    """Summary statistics of a record from :func:`simulate` (after the ramp).

    Returns
    -------
    dict
        ``mean_power_W`` [W], ``max_tension_N``, ``min_tension_N``, ``mean_tension_N``,
        ``std_tension_N`` [N], ``time_of_max_tension_s`` [s], ``slack_fraction`` [-],
        ``pretension_N`` [N], ``ramp_duration_s``, ``summary_start_s`` [s].
    """
    return json.loads(ds.attrs["summary"])
