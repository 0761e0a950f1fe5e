"""The study's verdict on extremes: peaks labelled in the worker, per-cell assessment, survival mode.

Independent references: a synthetic record whose contacts are placed by hand (each
cycle's population is known before labelling); a cell whose ordinary peaks are drawn
from a heavy Weibull, so that its storm maximum runs far past anything simulated.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from moorfat.extremes import PeakSample
from moorfat.extremes.snatch import EVENT_WINDOW, PopulationSample
from moorfat.fatigue.counting import tension_history
from moorfat.sim.reducers import label_record_peaks, record_peak_sample

LEVEL, AMP, PERIOD, DT = 1.0e6, 1.0e5, 10.0, 0.05


def synthetic_record(contacts):
    """A 10 s sinusoid about LEVEL, with a snatch spike (duration 0.5 s) at each contact time.

    ``contacts``: (kind, start [s], peak [N]). The event ends 0.5 s after its start; the
    event table's peak is the spike's, the integrator's window (start to 2 s after the end).
    """
    t = np.arange(0.0, 200.0, DT)
    x = LEVEL + AMP * np.sin(2 * np.pi * t / PERIOD)
    for _, t0, peak in contacts:
        x[(t >= t0) & (t <= t0 + 0.5)] = peak
    kinds = np.array([k for k, _, _ in contacts], dtype=str)
    start = np.array([c[1] for c in contacts], float)
    return xr.Dataset({"tension_fairlead": ("time", x), "event_kind": ("event", kinds),
                       "event_start": ("event", start), "event_end": ("event", start + 0.5),
                       "event_peak_tension": ("event", np.array([c[2] for c in contacts], float))},
                      coords={"time": t})


def test_worker_labels_every_peak_of_a_record_with_known_contacts():
    """Contacts at known times: the cycles that hold them are stop or slack, every other
    cycle ordinary, one peak per event kept; the peak sample itself is unchanged (the
    Weibull route reads the same numbers) and a contact in the transient is left out."""
    contacts = [("upper_stop", 2.0, 9e6),  # in the transient (start 20 s): left out
                ("upper_stop", 52.2, 4e6), ("slack", 103.1, 6e6), ("lower_stop", 151.7, 3e6)]
    ds = synthetic_record(contacts)
    start = 20.0
    history = tension_history(ds, "tension_fairlead", start=start)
    sample = record_peak_sample(ds, "tension_fairlead", start=start)
    pop = label_record_peaks(ds, sample, history, start=start)
    assert isinstance(pop, PopulationSample)
    # the up-crossings of LEVEL are at 10 k s: the cycle [10 k, 10 k + 10) holds a contact at t0
    expected = {5: 1, 10: 2, 15: 1}  # cycle start / 10 -> label
    assert sample.n_peaks == 18 == pop.population.size  # cycles 2..19 after 20 s
    for k, lab in zip(range(2, 20), pop.population):
        assert lab == expected.get(k, 0), (k, lab)
    assert pop.counts == {"ordinary": 15, "stop": 2, "slack": 1}
    assert pop.event_counts == {"stop": 2, "slack": 1}
    np.testing.assert_array_equal(np.sort(pop.event_peaks), [3e6, 4e6, 6e6])
    assert pop.window == EVENT_WINDOW and pop.largest_peak == 6e6
    # the peak sample's numbers bit for bit: the old reader sees what it saw
    d = pop.to_dict()
    assert PeakSample.from_dict(d).to_dict() == sample.to_dict()
    assert PopulationSample.from_dict(d).counts == pop.counts


def test_a_record_without_an_event_table_is_all_ordinary():
    ds = synthetic_record([]).drop_vars(["event_kind", "event_start", "event_end", "event_peak_tension"])
    history = tension_history(ds, "tension_fairlead", start=20.0)
    sample = record_peak_sample(ds, "tension_fairlead", start=20.0)
    pop = label_record_peaks(ds, sample, history, start=20.0)
    assert pop.counts == {"ordinary": sample.n_peaks, "stop": 0, "slack": 0} and pop.event_excess.size == 0
