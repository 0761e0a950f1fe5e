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


# ----------------------------------------------------------------------------- the cell verdict in the study
def _opts(**kw):
    from moorfat.studies.loads import EXTREMES_DEFAULTS

    return {**EXTREMES_DEFAULTS, **kw}


def _record(rng, shape, *, n=300, duration=3000.0, scale=1e5):
    ex = scale * rng.weibull(shape, n)
    return PopulationSample(ex, np.zeros(n, np.int8), LEVEL, scale, duration, record_maxima=[LEVEL + ex.max()],
                            record_durations=[duration])


def _exposure(cells, fraction=0.1):
    from moorfat.constants import SECONDS_PER_YEAR

    return xr.DataArray(np.full((cells, 1), fraction * SECONDS_PER_YEAR), dims=("sea_state", "tide"),
                        coords={"sea_state": np.arange(cells), "tide": [0]})


def _frame(cells):
    import pandas as pd

    return pd.DataFrame([{"configuration": 0, "sea_state": s, "tide": 0, "seed": 1, "hm0": 1.0 + s, "tp": 8.0,
                          "probability": 0.1, "tide_fraction": 1.0} for s in range(cells)])


def test_a_cell_whose_weibull_runs_away_is_not_assessable_with_its_reason():
    """Ordinary peaks of a heavy Weibull (shape 0.4): the storm maximum of their fit is 2.7 x
    the largest simulated peak; the verdict refuses the cell (reason, remedy, no number),
    the Weibull route's columns keep their value, and the verdict's long-term tension, that
    of the other cell alone with the refused cell counted, is refused in turn: it lies below
    the refused cell's largest simulated peak."""
    from moorfat.constants import SECONDS_PER_YEAR
    from moorfat.extremes.long_term import long_term_return_tension
    from moorfat.studies.loads import cell_extremes, verdict_return_tensions

    peaks = [_record(np.random.default_rng(1), 2.0), _record(np.random.default_rng(3), 0.4)]
    opts = _opts()
    table, fits, assessments = cell_extremes(_frame(2), peaks, opts, exposure=_exposure(2))
    ok, bad = table.iloc[0], table.iloc[1]
    assert ok["assessable"] and ok["verdict_method"] == "competing_risk"
    assert ok["verdict_mpm_N"] == pytest.approx(ok["mpm_N"], rel=1e-9)  # no events: the Weibull's own storm
    assert not bad["assessable"] and math.isnan(bad["verdict_mpm_N"]) and math.isnan(bad["verdict_q90_N"])
    ratio = bad["competing_risk_mpm_N"] / bad["largest_peak_N"]
    assert ratio > 2.0 and f"{ratio:.3g} x the largest simulated peak" in bad["not_assessable_reason"]
    assert "seeds of 10800 s" in bad["remedy"]
    assert bad["mpm_N"] > 2.0 * bad["largest_peak_N"]  # the Weibull route's number, kept beside the verdict
    assert assessments[(0, 1, 0)].storm is None and assessments[(0, 0, 0)].storm is not None
    vr = verdict_return_tensions(table, assessments, opts)
    row = vr[np.isclose(vr["return_period_years"], 50.0)].iloc[0]
    assert row["cells_not_assessable"] == 1
    assert row["exposure_not_assessed"] == pytest.approx(0.1)
    alone = long_term_return_tension([fits[(0, 0, 0)].storm], exposure=[0.1 * SECONDS_PER_YEAR],
                                     return_periods=(50.0,))
    # the value over the assessable cell alone lies below the refused cell's largest simulated
    # peak (a cell that occurs every year): the verdict refuses it and says so, with the value
    t_alone = float(alone["tension_N"].iloc[0])
    assert t_alone < bad["largest_peak_N"]
    assert math.isnan(row["tension_N"]) and row["largest_peak_N"] == pytest.approx(bad["largest_peak_N"])
    assert row["not_assessable_reason"].startswith(f"{t_alone / 1e6:.3g} MN is below the largest simulated peak, "
                                                   f"{bad['largest_peak_N'] / 1e6:.3g} MN (sea state 1, tide 0)")


def test_records_without_labels_are_not_assessable():
    from moorfat.extremes.cells import UNLABELLED_REASON, assess_samples

    d = _record(np.random.default_rng(1), 2.0).to_dict()
    old = {k: v for k, v in d.items() if k not in ("population", "event_excess_N", "event_population", "window_s")}
    a = assess_samples([d, old])
    assert not a.assessable and a.verdict.reason == UNLABELLED_REASON and "fresh output directory" in a.verdict.remedy


def test_governing_cell_gets_storm_length_seeds_until_the_interval_holds():
    """``governing_seeds`` = 10 and ``mpm_interval`` = 1 %: the governing cell's records are
    ordinary records of its sea state with new seeds and storm length after the transient;
    seeds are added as :func:`seeds_needed` asks until the MPM's bootstrap interval is within
    1 %, and then the seed maxima govern the cell."""
    from moorfat.datafiles import examples_folder
    from moorfat.sim.record import RecordSpec
    from moorfat.studies.governing import refine_governing_cells
    from moorfat.studies.loads import cell_extremes, verdict_return_tensions

    storm = 600.0
    opts = _opts(storm_duration=storm, governing_seeds=10, mpm_interval=0.01)
    rng = np.random.default_rng(7)
    frame = _frame(1)
    spec = RecordSpec.from_file(examples_folder() / "sphere-irregular.toml")
    peaks = [_record(rng, 2.0, n=40, duration=spec.settings.duration - 50.0)]  # a 50 s transient
    table, _, assessments = cell_extremes(frame, peaks, opts, exposure=_exposure(1))
    assert table.iloc[0]["verdict_method"] == "competing_risk"
    asked = []

    def run(recs):
        asked.extend(recs)
        return [_record(rng, 2.0, n=60, duration=storm) for _ in recs]

    vr = verdict_return_tensions(table, assessments, opts)
    table2, assessments2, failed = refine_governing_cells(table, assessments, vr, frame, [spec], peaks, opts, run)
    row = table2.iloc[0]
    assert failed == 0 and row["assessable"] and row["verdict_method"] == "seed_maxima"
    assert row["verdict_seeds"] == len(asked) > 10  # 1 % needs more than ten seeds
    assert (row["seed_mpm_ci_high_N"] - row["seed_mpm_ci_low_N"]) / row["verdict_mpm_N"] <= 0.01
    assert {r.settings.duration for r in asked} == {storm + 50.0}
    assert sorted(r.seed for r in asked) == list(range(2, 2 + len(asked)))  # seeds the study has not used
    assert assessments2[(0, 0, 0)].storm is not None and table.iloc[0]["verdict_method"] == "competing_risk"


def test_a_long_term_value_below_a_simulated_peak_is_not_assessable():
    """The verdict's N-year tension (N >= 1) is held against the largest peak simulated in a
    weighted cell: below it, the value is refused with the reason (the cell's record peak is
    exceeded within a year), never shown as a result; a value above it is kept as it is."""
    import pandas as pd

    from moorfat.studies.loads import _held_against_peaks

    cells = pd.DataFrame({"sea_state": [0, 1, 2], "tide": [0, 0, 1], "largest_peak_N": [1.0e6, 2.6e6, 1.2e6]})
    rt = pd.DataFrame({"return_period_years": [0.5, 1.0, 50.0, 100.0], "tension_N": [1.1e6, 2.0e6, 2.5e6, 2.7e6],
                       "cells_not_assessable": [2, 2, 2, 2]})
    out = _held_against_peaks(rt, cells)
    assert out["tension_N"].tolist()[0] == 1.1e6  # under a year: not held against a yearly cell's peak
    assert out["tension_N"].isna().tolist() == [False, True, True, False]
    assert out.loc[3, "tension_N"] == 2.7e6 and out.loc[3, "not_assessable_reason"] == ""
    reason = out.loc[2, "not_assessable_reason"]
    assert "2.5 MN is below the largest simulated peak, 2.6 MN (sea state 1, tide 0)" in reason
    assert "2 weighted cells not assessable" in reason and "governing_seeds" in reason
    assert (out["largest_peak_N"] == 2.6e6).all()
