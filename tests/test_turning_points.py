"""The tension history counts and extremes see (issue 11): turning points of every
(sub-)step merged with the sampled record, in the run and from the stored files alike;
and the damper end stop with located crossings (issue 12, speed)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from moorfat import cli
from moorfat.inputs import config as config
from moorfat.fatigue import counting as counting
from moorfat.sim import simulation as simulation
from moorfat.sim import assembly as assembly
from moorfat.sim import tracking as tracking
from moorfat.cli.simulate import record_fatigue
from moorfat.datafiles import examples_folder
from moorfat.fatigue import assess_run, rainflow_cycles
from moorfat.output import write_run

ENDSTOPS = examples_folder() / "cylinder-endstops.toml"
SPHERE = examples_folder() / "sphere-irregular.toml"


def _run(path, *overrides):
    cfg = config.load(path, list(overrides))
    return cfg, config.run(cfg)


def _extrema(x: np.ndarray) -> np.ndarray:
    """Indices of the local maxima and minima of x (plateaus at their first point), with
    the first and last points: an independent reference for the integrator's tracker."""
    keep = np.flatnonzero(np.concatenate(([True], np.diff(x) != 0.0)))
    v = x[keep]
    d = np.diff(v)
    turn = np.concatenate(([True], d[1:] * d[:-1] < 0.0, [True]))
    return keep[turn]


# ----------------------------------------------------------------------------- the merge
def test_merged_history_has_the_fine_history_count_and_extremes():
    """A fine history sampled every 8th point loses its spikes; the samples merged with the
    fine history's turning points count and peak exactly as the fine history does."""
    rng = np.random.default_rng(3)
    t = np.arange(4001) * 0.01
    x = 1e6 + 2e5 * np.sin(0.7 * t) + 5e4 * np.sin(3.1 * t + 1.0)
    for k in 8 * rng.choice(np.arange(2, 498), size=25, replace=False) + 3:
        x[k : k + 3] += rng.uniform(1e6, 1e7) * np.array([0.6, 1.0, 0.3])  # snatch spikes between samples
    tp = _extrema(x)
    record = {"time": t[::8], "tension_fairlead": x[::8], "turning_point_time": t[tp],
              "tension_fairlead_turning_points": x[tp]}
    h = counting.tension_history(record, "tension_fairlead")
    assert np.all(np.diff(h.time) >= 0)
    assert h.value.max() == x.max() and h.value.min() == x.min()
    assert record["tension_fairlead"].max() < 0.9 * x.max()  # the samples cut the spikes
    fine, merged = rainflow_cycles(x), rainflow_cycles(h.value)
    assert np.array_equal(fine.to_numpy(), merged.to_numpy())
    assert not np.array_equal(rainflow_cycles(record["tension_fairlead"]).to_numpy(), fine.to_numpy())
    # a window from a later start: the fine history from the first point kept (a sample)
    start = 13.37
    h2 = counting.tension_history(record, "tension_fairlead", start=start)
    first = np.flatnonzero(t[::8] >= start)[0] * 8
    assert h2.time[0] >= start
    assert np.array_equal(rainflow_cycles(h2.value).to_numpy(), rainflow_cycles(x[first:]).to_numpy())


def test_history_without_turning_points_is_the_sampled_series_and_ties_keep_their_order():
    t = np.arange(10.0)
    x = np.sin(t)
    h = counting.tension_history({"time": t, "tension_pto": x}, "tension_pto", start=2.0)
    assert np.array_equal(h.time, t[2:]) and np.array_equal(h.value, x[2:])
    # a located switch: two stored points at t = 4 (before and after); the sample at 4 is dropped
    rec = {"time": t, "tension_pto": x, "turning_point_time": np.array([0.0, 4.0, 4.0, 6.5, 9.0]),
           "tension_pto_turning_points": np.array([x[0], -5.0, x[4], 7.0, x[9]])}
    h = counting.tension_history(rec, "tension_pto")
    assert list(h.time) == [0, 1, 2, 3, 4, 4, 5, 6, 6.5, 7, 8, 9]
    assert list(h.value[4:6]) == [-5.0, x[4]]
    with pytest.raises(counting.InputError, match="must not decrease"):
        counting.tension_history({**rec, "turning_point_time": rec["turning_point_time"][::-1]}, "tension_pto")


def _bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("seed", range(40))
def test_compiled_merge_is_the_numpy_merge_bit_for_bit(seed):
    """The compiled one-pass merge (fatigue/history_compiled.py) and the NumPy searchsorted/insert
    form give the same history: stored points on samples, ties of stored points, starts
    before, between and after the samples, no stored point after the start, none at all."""
    from moorfat.fatigue.history_compiled import merge_history

    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 60))
    t = np.cumsum(rng.choice([0.1, 0.25, 1.0], size=n)) - 0.1
    x = rng.normal(size=n)
    m = int(rng.integers(0, 30))
    tt = np.sort(np.concatenate([rng.choice(t, size=m // 2), rng.uniform(t[0] - 1.0, t[-1] + 1.0, size=m - m // 2)]))
    if m > 2:
        tt[m // 3] = tt[m // 3 + 1]  # two stored points at one time (a located switch)
    xt = rng.normal(size=tt.size)
    for t0 in (t[0] - 2.0, t[0], float(rng.uniform(t[0], t[-1])), float(t[n // 2]), t[-1], t[-1] + 5.0):
        got = merge_history(t, x, tt, xt, t0)
        ref = counting._merge_history_numpy(t, x, tt, xt, t0)
        assert got is not None
        assert _bits(got[0], ref[0]) and _bits(got[1], ref[1])
    # times it does not take (not increasing, non-finite): None, and tension_history takes the NumPy form
    if n > 1:
        assert merge_history(t[::-1].copy(), x, tt, xt, t[0]) is None
    bad = t.copy()
    bad[0] = np.nan
    assert merge_history(bad, x, tt, xt, t[0]) is None


@pytest.mark.parametrize("seed", range(20))
def test_compiled_record_window_is_the_numpy_window(seed):
    """record_window's compiled pass (fatigue/history_compiled.py) gives the NumPy form's kept
    samples and length bit for bit: uniform grids (whose float steps differ in the last bits),
    uneven steps from a few values and all distinct, an even and an odd number of steps,
    starts before, on and between samples."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 400))
    dt = float(rng.choice([0.1, 0.05, 0.3, 0.7]))
    t = [np.arange(n) * dt, np.cumsum(rng.choice([dt, 2 * dt, 0.5 * dt], size=n)) + 3.0,
         np.cumsum(rng.uniform(0.5, 1.5, size=n)) * dt,  # every step its own value: the selection
         np.arange(n) * dt + 1e4][seed % 4]
    for start in (0.0, float(t[n // 3] - t[0]), float(rng.uniform(0.0, t[-4] - t[0]))):
        keep, duration = counting.record_window(t, start=start)
        keep_ref, duration_ref = counting._record_window_numpy(t, start)
        assert np.array_equal(keep, keep_ref) and _bits(np.float64(duration), np.float64(duration_ref))
    # what the compiled pass does not take is refused by the NumPy form, as before
    with pytest.raises(counting.InputError, match="too short"):
        counting.record_window(t, start=float(t[-1] - t[0]))
    with pytest.raises(counting.InputError, match="must increase"):
        counting.record_window(np.concatenate([t, t[-1:]]), start=0.0)


def test_record_history_is_the_numpy_merge(sphere_point, sphere_hydro):
    """A simulated record's history (the compiled merge) is the NumPy merge of its arrays."""
    from moorfat.waves.synthesis import regular_wave

    st = simulation.SimulationSettings(duration=60.0, dt=0.1, output_step=0.3)
    rec = simulation.simulate(sphere_point, sphere_hydro, regular_wave(amplitude=1.0, period=8.0), st, dataset=False)
    start = 20.0
    h = counting.tension_history(rec, "tension_fairlead", start=start)
    ref = counting._merge_history_numpy(rec["time"], rec["tension_fairlead"], rec["turning_point_time"],
                                        rec["tension_fairlead_turning_points"], rec["time"][0] + start)
    assert h.time.size > rec["time"][rec["time"] >= start].size  # turning points between the samples
    assert _bits(h.time, ref[0]) and _bits(h.value, ref[1])


def test_integrator_tracker_stores_the_turning_points_of_the_evaluated_sequence():
    """`tracking.track_turning_point` fed point by point equals the turning points of the sequence
    (`counting.turning_points`), forced points added; the buffer grows when full."""
    rng = np.random.default_rng(1)
    x = np.round(rng.normal(size=500).cumsum(), 1)  # plateaus included
    buf, n, state = np.empty((4, 2)), 0, np.zeros(4)
    track = tracking.track_turning_point.py_func
    for i, v in enumerate(x):
        buf, n = track(buf, n, state, float(i), float(v), i == len(x) - 1)
    assert buf.shape[0] >= n > 4
    assert np.array_equal(buf[:n, 1], counting.turning_points(x))
    # times: plateaus at their first point; the forced last point at its own time
    assert np.array_equal(buf[: n - 1, 0], _extrema(x)[:-1].astype(float)) and buf[n - 1, 0] == len(x) - 1


def _cubic_root(coeffs, level, lo, hi):
    r = np.roots(np.asarray(coeffs, float) - np.array([0, 0, 0, level]))
    r = r[np.isreal(r)].real
    return float(r[(r > lo) & (r < hi)][0])


@pytest.mark.parametrize("q0, qd0, q1, qd1, level, sign, expected", [
    (0.0, 2.0, 2.0, 2.0, 1.0, 1.0, 0.5),                                  # q = 2u up through 1
    (0.0, -1.0, -1.0, -1.0, -0.5, -1.0, 0.5),                             # q = -u down through -0.5
    (0.0, 2.0, 0.0, -2.0, 0.2, 1.0, 0.5 - 0.5 * np.sqrt(0.6)),            # q = 2u(1-u): in ...
    (0.0, 2.0, 0.0, -2.0, 0.2, -1.0, 0.5 + 0.5 * np.sqrt(0.6)),           # ... and out within the step
    (0.0, 2.0, 0.0, -2.0, 0.6, 1.0, -1.0),                                # its top (0.5) stays below 0.6
    (0.0, -1.0, 0.0, 2.0, -0.2, 1.0, _cubic_root([1, 0, -1, 0], -0.2, 0.6, 1.0)),  # q = u^3 - u (exact)
    (0.0, 2.0, 2.0, 2.0, 0.0, 1.0, -1.0),                                 # starts on the level: no new crossing
])
def test_crossing_of_the_hermite_cubic(q0, qd0, q1, qd1, level, sign, expected):
    """`tracking.first_crossing`: first crossing of the cubic Hermite interpolant of the stroke
    (exact for polynomials up to degree 3; a graze within the step is found)."""
    u = tracking.first_crossing.py_func(q0, qd0, q1, qd1, 1.0, level, sign)
    if expected < 0:
        assert u == -1.0
    else:
        assert u == pytest.approx(expected, abs=1e-12)


# ----------------------------------------------------------------------------- no contacts
def test_records_without_contacts_count_the_sampled_series_unchanged():
    """Sphere (no stops, no sub-steps, output step = dt): every turning point is a sample,
    so the history is the sampled series itself and the damage and extremes are those of
    the sampled series, bit for bit."""
    cfg, ds = _run(SPHERE, "simulation.duration=600.0")
    s = json.loads(ds.attrs["summary"])
    start = s["summary_start_s"]
    sampled = ds.tension_fairlead.values[ds.time.values >= start]
    h = counting.tension_history(ds, "tension_fairlead", start=start)
    assert np.array_equal(h.value, sampled) and np.array_equal(h.time, ds.time.values[ds.time.values >= start])
    assert ds.sizes["turning_point"] > 50
    assert s["max_tension_N"] == sampled.max() and s["min_tension_N"] == sampled.min()
    comp = cfg.fatigue[0][0]
    cyc = rainflow_cycles(sampled)
    by_hand = float(np.sum(cyc["count"] / comp.cycles_to_failure(cyc["range"].to_numpy())))
    assert record_fatigue(ds, cfg)["components"][comp.name]["damage_per_record"] == by_hand


def test_convolution_reference_records_turning_points_too(sphere_point, sphere_hydro):
    from moorfat.waves import regular_wave

    st = simulation.SimulationSettings(duration=60.0, dt=0.05, output_step=0.2, radiation="convolution")
    ds = simulation.simulate(sphere_point, sphere_hydro, regular_wave(amplitude=1.0, period=8.0), st)
    s = json.loads(ds.attrs["summary"])
    h = counting.tension_history(ds, "tension_fairlead", start=s["summary_start_s"])
    assert s["max_tension_N"] == h.value.max() >= ds.tension_fairlead.values.max()


# ----------------------------------------------------------------------------- end stops
@pytest.fixture(scope="module")
def endstop_runs():
    """cylinder-endstops.toml, 900 s: dt 0.025 s at output steps 0.025 and 0.1 s, and dt 0.1 s."""
    common = ["simulation.duration=900.0"]
    return {key: _run(ENDSTOPS, *common, f"simulation.dt={dt}", f"simulation.output_step={out}")
            for key, (dt, out) in {"fine": (0.025, 0.025), "fine_out_0.1": (0.025, 0.1), "coarse": (0.1, 0.1)}.items()}


def test_endstop_damage_does_not_depend_on_the_output_step_or_much_on_dt(endstop_runs):
    dmg = {k: record_fatigue(ds, cfg)["components"]["tether"]["damage_per_record"]
           for k, (cfg, ds) in endstop_runs.items()}
    s = json.loads(endstop_runs["fine"][1].attrs["summary"])
    assert s["end_stop_hits_upper"] > 10 and s["slack_events"] > 10
    # the same integration stored at two output steps: the same turning points, the same count
    assert dmg["fine_out_0.1"] == pytest.approx(dmg["fine"], rel=1e-12)
    assert abs(dmg["fine_out_0.1"] / dmg["fine"] - 1) < 0.01
    assert abs(dmg["coarse"] / dmg["fine"] - 1) < 0.02
    # the sampled series alone misses the snatch peaks at the 0.1 s output step
    cfg, ds = endstop_runs["fine_out_0.1"]
    t = ds.time.values
    cyc = rainflow_cycles(ds.tension_fairlead.values[t >= s["summary_start_s"]])
    comp = cfg.fatigue[0][0]
    sampled = float(np.sum(cyc["count"] / comp.cycles_to_failure(cyc["range"].to_numpy())))
    assert sampled < 0.97 * dmg["fine"]


def test_stored_record_gives_the_summary_max_and_the_in_run_fatigue(tmp_path):
    """`moorfat simulate` then `moorfat fatigue` on the stored record: the in-run
    fatigue.json to 1e-12; the stored history's maximum is the summary's max_tension_N."""
    import xarray as xr

    out = tmp_path / "run"
    assert cli.main(["simulate", str(ENDSTOPS), "--out", str(out), "--set", "simulation.duration=900.0"]) == 0
    in_run = json.loads((out / "fatigue.json").read_text())["components"]["tether"]
    summary = json.loads((out / "summary.json").read_text())
    assert cli.main(["fatigue", str(out), "--curve", "dnv-studless-chain", "--diameter", "0.076", "--grade", "R4",
                     "--json", str(tmp_path / "f.json")]) == 0
    stored = json.loads((tmp_path / "f.json").read_text())
    for key in ("n_cycles", "damage_per_record", "damage_per_year", "del_N", "damage_narrow_band", "damage_dirlik"):
        assert stored[key] == pytest.approx(in_run[key], rel=1e-12, abs=0.0), key
    with xr.open_dataset(out / "timeseries.nc", engine="h5netcdf") as ds:
        h = counting.tension_history(ds, "tension_fairlead", start=summary["summary_start_s"])
        assert h.value.max() == summary["max_tension_N"]
        assert float(ds.tension_fairlead.max()) < summary["max_tension_N"]  # the samples alone fall short
        assert float(ds.tension_fairlead_turning_points.max()) == summary["max_tension_N"]


def test_batch_fatigue_columns_count_the_turning_points(endstop_runs):
    from moorfat.studies.pool import RecordSpec, fatigue_columns, hydro_for_spec, run_record

    spec = RecordSpec.from_file(ENDSTOPS, ["simulation.duration=900.0", "simulation.dt=0.025",
                                           "simulation.output_step=0.1"])
    ds = run_record(spec, hydro_for_spec(spec))
    cfg, ref = endstop_runs["fine_out_0.1"]
    assert fatigue_columns(ds, spec)["fatigue.tether.damage_per_record"] == (
        assess_run(ref, cfg.fatigue, spectral=False).loc["tether", "damage_per_record"])


def test_bench_step_convergence_check():
    from moorfat.bench import benchmark as benchmark

    conv = benchmark.step_convergence(600.0)
    assert conv["dt"] == [0.1, 0.05, 0.025] and conv["component"] == "tether"
    assert max(conv["damage_change"]) < 0.02 and max(conv["peak_change"]) < 0.01


# ----------------------------------------------------------------------------- damper stops
def _damper(dt, *, duration=900.0):
    cfg, ds = _run(ENDSTOPS, 'device.end_stop_law="damper"', f"simulation.duration={duration}", f"simulation.dt={dt}")
    s = json.loads(ds.attrs["summary"])
    s["damage"] = assess_run(ds, cfg.fatigue, spectral=False).loc["tether", "damage_per_record"]
    s["balance"] = (s["pto_energy_J"] + s["stop_and_lock_dissipation_J"] + s["radiated_energy_J"]) / s[
        "excitation_work_J"]
    return s


def test_damper_stops_with_located_crossings_match_a_fine_reference(monkeypatch):
    """The damper law at dt 0.1 s (crossings located, engaged motion sub-stepped at
    lambda h = 1/2) against dt 0.025 s with a 16x finer engaged sub-step: the same events,
    power, peak tension and damage (measured: the same event counts; power 2e-5, peak
    1e-6, entry tension 2e-6, damage 1e-5, energy balance 1.00653 against 1.00634)."""
    run = _damper(0.1)
    monkeypatch.setattr(assembly, "DAMPER_STOP_RATE", 32.0)
    ref = _damper(0.025)
    assert run["end_stop_hits_upper"] > 20 and run["slack_events"] > 20
    for key in ("end_stop_hits_upper", "end_stop_hits_lower", "slack_events"):
        assert abs(run[key] - ref[key]) <= 1, key
    assert run["mean_power_W"] == pytest.approx(ref["mean_power_W"], rel=1e-3)
    assert run["max_tension_N"] == pytest.approx(ref["max_tension_N"], rel=1e-3)
    assert run["max_stop_entry_tension_N"] == pytest.approx(ref["max_stop_entry_tension_N"], rel=5e-3)
    assert run["damage"] == pytest.approx(ref["damage"], rel=1e-2)
    assert run["end_stop_engaged_fraction"] == pytest.approx(ref["end_stop_engaged_fraction"], rel=1e-2)
    # energy: excitation work = PTO + stops + radiated (+ the change of the stored energy
    # between the window's ends, about 1 % of this 900 s record); the energies are RK4's
    # stage quadrature, so the coarser engaged sub-step changes the balance by 2e-4
    assert abs(run["balance"] - 1) < 0.02 and abs(run["balance"] - ref["balance"]) < 1e-3
    assert run["mean_tension_N"] == pytest.approx(ref["mean_tension_N"], rel=1e-4)


def test_record_peaks_for_extremes_see_the_snatch_peaks():
    """The extremes reducer (`batch.threshold_columns`) takes its peaks from the same
    history: the record maximum is the summary's; a record without contacts keeps the
    peaks of its sampled series exactly."""
    from dataclasses import replace

    from moorfat.studies.pool import RecordSpec, hydro_for_spec, run_record, threshold_columns
    from moorfat.extremes import record_peaks

    for path, contacts in ((ENDSTOPS, True), (SPHERE, False)):
        spec = RecordSpec.from_file(path, ["simulation.duration=600.0"]).with_assessment(peak_threshold=1.0e6, extremes=True)
        ds = run_record(spec, hydro_for_spec(spec))
        peaks = threshold_columns(ds, spec)["peaks"]
        s = json.loads(ds.attrs["summary"])
        keep = ds.time.values >= s["summary_start_s"]
        sampled = record_peaks(ds.tension_fairlead.values[keep], time=ds.time.values[keep]).to_dict()
        assert peaks["record_maxima_N"] == [s["max_tension_N"]]
        if contacts:
            assert sampled["record_maxima_N"][0] < s["max_tension_N"]
            assert max(peaks["excess_N"]) > max(sampled["excess_N"])
        else:  # the PeakSample keys as sampled; the labels beside them (no contact: all ordinary)
            assert {k: peaks[k] for k in sampled} == sampled
            assert set(peaks["population"]) == {0} and peaks["event_excess_N"] == []
