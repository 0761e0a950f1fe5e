"""The typed record result, its store row, the fold of a study's records and the exposure table."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from moorfat.constants import SECONDS_PER_YEAR
from moorfat.extremes import PeakSample
from moorfat.sim.reducers import ComponentFatigue, RecordResult, Thresholds, flat_row
from moorfat.studies.exposure import exposure_table
from moorfat.studies.fold import at_records, fold_records


def _result(scale: float = 1.0, *, peaks: bool = True) -> RecordResult:
    rng = np.random.default_rng(int(scale * 10))
    return RecordResult(
        summary={"mean_power_W": 1.5e5 * scale, "max_tension_N": 2.1e6 * scale, "slack_events": 3,
                 "end_stop_hits_upper": 1, "end_stop_hits_lower": 0, "max_snatch_tension_N": None,
                 "end_stop_law": "spring"},
        fatigue_duration=1500.0,
        fatigue={"tether": ComponentFatigue(n_cycles=210.5, damage=1.25e-7 * scale, equivalent_load=4.2e5,
                                            load_moment=4.2e5 ** 3 * 210.5, slope=3.0),
                 "shackle": ComponentFatigue(n_cycles=210.5, damage=math.nan, equivalent_load=4.2e5,
                                             load_moment=1.0, slope=5.0)},
        thresholds=Thresholds(peaks_over_threshold=4, n_peaks=180, low_tension_fraction=None),
        peaks=PeakSample(rng.rayleigh(1e5, 20) + 1.0, 1e6, 7e4, 1500.0) if peaks else None)


def test_the_store_row_is_plain_json_and_reads_back_to_the_same_result():
    r = _result()
    row = r.to_dict()
    text = json.dumps(row, allow_nan=False)  # plain JSON: NaN became null
    back = RecordResult.from_dict(json.loads(text))
    assert back.summary == r.summary
    assert back.fatigue_duration == r.fatigue_duration
    assert back.fatigue["tether"] == r.fatigue["tether"]
    assert math.isnan(back.fatigue["shackle"].damage) and back.fatigue["shackle"].slope == 5.0
    assert list(back.fatigue) == ["tether", "shackle"]  # the spec's order
    assert back.thresholds == r.thresholds
    assert np.array_equal(back.peaks.peaks, r.peaks.peaks) and back.peaks.duration == r.peaks.duration
    assert set(row) == {"summary", "fatigue_duration_s", "fatigue", "thresholds", "peaks"}
    assert row["fatigue"]["tether"] == {"n_cycles": 210.5, "damage_per_record": 1.25e-7, "del_N": 4.2e5,
                                        "load_moment": 4.2e5 ** 3 * 210.5, "del_m": 3.0}


def test_a_flat_row_of_an_earlier_version_reads_as_the_same_result():
    """Journals written before the nested row (flat ``fatigue.NAME.key`` columns) are reused as they are."""
    r = _result(peaks=False)
    flat = {"index": 3, "label": "x", "seed": 7, "error": None, **r.to_row(), "wall_seconds": 0.1, "worker_pid": 1}
    assert flat["fatigue.tether.damage_per_record"] == 1.25e-7 and flat["peaks_over_threshold"] == 4
    back = RecordResult.from_dict(flat)
    assert back.summary == r.summary and back.fatigue["tether"] == r.fatigue["tether"]
    assert back.thresholds == r.thresholds and back.fatigue_duration == 1500.0
    # a store row flattened gives the flat row, the run's keys first and last
    nested = {"index": 3, "label": "x", "seed": 7, "error": None, **r.to_dict(), "wall_seconds": 0.1,
              "worker_pid": 1}
    assert list(flat_row(nested)) == list(flat)
    assert flat_row(flat) == flat  # a flat (or failed) row is kept


def _cases(n_conf=2, n_ss=3, n_tide=2, seeds=(1, 2)):
    p_ss = np.array([0.5, 0.3, 0.2])[:n_ss]
    p_tide = np.array([0.4, 0.6])[:n_tide]
    rows = []
    for c in range(n_conf):
        for i in range(n_ss):
            for k in range(n_tide):
                for s in seeds:
                    rows.append({"configuration": c, "sea_state": i, "tide": k, "seed": s, "hm0": 1.0 + i,
                                 "probability": p_ss[i], "tide_fraction": p_tide[k], "label": f"c{c}-{i}-{k}-{s}",
                                 "pto_damping": 1e5 * (c + 1)})
    # the records in another order than the grid's: the fold places them by their indices
    return pd.DataFrame(rows).sample(frac=1.0, random_state=1).reset_index(drop=True), p_ss, p_tide


def test_the_fold_puts_every_record_on_the_grid_once_and_the_exposure_is_one_table():
    cases, p_ss, p_tide = _cases()
    results = [_result(1.0 + 0.1 * i, peaks=False) for i in range(len(cases))]
    results[5] = None  # a failed record
    ds = fold_records(cases, results, components=["tether", "shackle"], swept_keys=["pto_damping"])
    assert dict(ds.sizes) == {"configuration": 2, "sea_state": 3, "tide": 2, "seed": 2, "component": 2}
    assert list(ds["pto_damping"].values) == [1e5, 2e5]  # a swept key: a coordinate over configuration
    for j, row in cases.iterrows():
        at = dict(configuration=row["configuration"], sea_state=row["sea_state"], tide=row["tide"], seed=row["seed"])
        if results[j] is None:
            assert bool(ds["failed"].sel(**at)) and np.isnan(float(ds["mean_power_W"].sel(**at)))
            continue
        assert float(ds["mean_power_W"].sel(**at)) == results[j].summary["mean_power_W"]
        assert float(ds["damage_per_record"].sel(component="tether", **at)) == results[j].fatigue["tether"].damage
        assert float(ds["peaks_over_threshold"].sel(**at)) == 4
    assert ds["mean_power_W"].attrs["units"] == "W" and ds["del_N"].attrs["units"] == "N"
    assert "end_stop_law" not in ds  # text is not a number of the grid
    back = at_records(ds, "mean_power_W", cases)
    assert np.array_equal(back, [np.nan if r is None else r.summary["mean_power_W"] for r in results],
                          equal_nan=True)

    e = exposure_table(ds)
    assert np.array_equal(e["p_sea_state"].values, p_ss) and np.array_equal(e["p_tide"].values, p_tide)
    assert np.array_equal(e["seconds"].values, (p_ss[:, None] * p_tide[None, :]) * SECONDS_PER_YEAR)
    # the cells cover the year once
    assert float(e["seconds"].sum()) == pytest.approx(SECONDS_PER_YEAR * p_ss.sum() * p_tide.sum(), rel=1e-14)


def test_the_exposure_table_refuses_configurations_weighted_differently():
    cases, _, _ = _cases()
    cases.loc[cases["configuration"] == 1, "probability"] *= 0.5
    ds = fold_records(cases, [_result(peaks=False)] * len(cases), components=["tether", "shackle"])
    with pytest.raises(ValueError, match="weight their cells differently"):
        exposure_table(ds)


def test_the_fold_refuses_records_that_do_not_fill_the_grid():
    cases, _, _ = _cases()
    cases = cases.iloc[1:]
    with pytest.raises(ValueError, match="grid"):
        fold_records(cases, [None] * len(cases))
