"""Snatch loads: end stops, slack line, contact integration, latching, drift, realistic power."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import harmonic_amplitude

from moorfat import fatigue
from moorfat.fatigue.counting import tension_history
from moorfat.sim.simulation import SimulationSettings, simulate, summarize
from moorfat.waves.scatter import load_scatter_table
from moorfat.waves.spectra import spectral_density
from moorfat.waves import irregular_wave, regular_wave

STOPS = dict(end_stop_law="spring_damper", stroke_total=2.5, end_stop_height=0.15)


def _sea(hs=4.25, te=12.0, duration=1800.0, seed=2, kind="torsethaugen", tp=None):
    period = {"tp": tp} if tp is not None else {"te": te}
    return irregular_wave(lambda w: spectral_density(w, kind=kind, hm0=hs, **period), duration=duration, seed=seed)


def _damage_m3(tension):
    """Rainflow damage for any T-N curve of slope m = 3, up to its constant: sum n S^3."""
    cycles = fatigue.rainflow_cycles(tension)
    return float(np.sum(cycles["count"] * cycles["range"] ** 3))


@pytest.mark.parametrize("law", ["spring_damper", "damper"])
def test_halving_step_converges_with_frequent_stop_contact(cylinder_point, cylinder_hydro, law):
    """Cylinder, Hm0 4.25 m: dt 0.1 -> 0.05 s changes max tension < 2 %, damage (m = 3) < 5 %.

    The damage is counted on the record's tension history (the 0.1 s samples merged with
    the turning points of every sub-step), so the damper law's ~100 MN spikes, a few ms
    long, count at their height too (measured: 0.15 % spring-damper, 7e-6 damper)."""
    dev = cylinder_point.with_device(**{**STOPS, "end_stop_law": law})
    waves = _sea()
    runs = [simulate(dev, cylinder_hydro, waves, SimulationSettings(duration=1800.0, dt=dt, output_step=0.1))
            for dt in (0.1, 0.05)]
    s = [summarize(r) for r in runs]
    assert s[0]["end_stop_hits_upper"] > 20 and s[0]["end_stop_hits_lower"] > 20
    assert abs(s[0]["max_tension_N"] / s[1]["max_tension_N"] - 1) < 0.02
    d = [_damage_m3(tension_history(r, start=s[0]["summary_start_s"]).value) for r in runs]
    assert abs(d[0] / d[1] - 1) < 0.05
    assert abs(s[0]["mean_power_W"] / s[1]["mean_power_W"] - 1) < 0.01


def test_damper_stop_peak_is_a_property_of_the_contact_model(cylinder_point, cylinder_hydro):
    """The study's damper stop: entry tension ~ C_stop x entry rate (order 100 MN), far above
    the buffer contact; reported at the event itself."""
    waves = _sea(duration=900.0)
    st = SimulationSettings(duration=900.0, dt=0.1)
    damper = summarize(simulate(cylinder_point.with_device(**{**STOPS, "end_stop_law": "damper"}), cylinder_hydro, waves, st))
    buffer = summarize(simulate(cylinder_point.with_device(**STOPS), cylinder_hydro, waves, st))
    assert damper["max_stop_entry_tension_N"] > 2e7
    assert damper["max_snatch_tension_N"] > 3 * buffer["max_snatch_tension_N"]


def test_stops_raise_max_tension_and_count_events(cylinder_point, cylinder_hydro):
    waves = _sea(duration=900.0)
    st = SimulationSettings(duration=900.0, dt=0.1)
    free = summarize(simulate(cylinder_point, cylinder_hydro, waves, st))
    ds = simulate(cylinder_point.with_device(**STOPS), cylinder_hydro, waves, st)
    s = summarize(ds)
    assert free["end_stop_hits_upper"] == 0 and free["slack_events"] == 0
    assert s["end_stop_hits_upper"] > 0 and s["end_stop_hits_lower"] > 0 and s["slack_events"] > 0
    assert s["max_tension_N"] > free["max_tension_N"]
    assert s["max_snatch_tension_N"] == pytest.approx(s["max_tension_N"], rel=1e-9)
    # event table consistent with the counts; rise times non-negative and short
    kinds = list(ds.event_kind.values)
    assert kinds.count("upper_stop") == s["end_stop_hits_upper"]
    assert kinds.count("slack") == s["slack_events"]
    rise = ds.event_rise_time.values
    assert np.all(rise >= 0) and np.all(rise < 30)
    # no power while a stop is engaged; tension never negative
    engaged = np.isin(ds.line_state.values, (1.0, -1.0, 3.0, 1.0 + 2, -1.0 + 2))
    assert np.all(ds.pto_power.values[engaged] == 0.0)
    assert ds.tension_fairlead.values.min() >= 0.0


def test_no_nan_or_runaway_over_the_douro_table(cylinder_point, cylinder_hydro):
    """Every non-empty Douro sea state (47) with end stops: finite, bounded results."""
    table = load_scatter_table("douro")
    dev = cylinder_point.with_device(**STOPS)
    cells = table.cells()
    assert len(cells) == 47
    for i, cell in enumerate(cells):
        waves = _sea(hs=cell.hm0, tp=cell.period / 0.9, duration=300.0, seed=i)  # Tp = Te / 0.9
        ds = simulate(dev, cylinder_hydro, waves, SimulationSettings(duration=300.0, dt=0.1))
        s = summarize(ds)
        for name in ("heave", "surge", "tension_fairlead"):
            assert np.all(np.isfinite(ds[name].values)), (cell, name)
        assert s["max_tension_N"] < 1e8, cell
        assert np.max(np.abs(ds.heave.values)) < 10.0, cell


@pytest.mark.parametrize("law, tolerance", [("spring_damper", 0.02), ("damper", 0.02), ("none", 0.001)])
def test_energy_balance_regular_waves_with_stops(cylinder_point, cylinder_hydro, law, tolerance):
    """Excitation work = PTO + stop dissipation + radiated (+ stored, periodic) within 2 %."""
    dev = cylinder_point.with_device(**{**STOPS, "end_stop_law": law})
    period = 9.0
    ds = simulate(dev, cylinder_hydro, regular_wave(amplitude=2.5, period=period),
                  SimulationSettings(duration=60 + 60 * period, dt=0.05, ramp_duration=40.0, summary_start=60.0))
    s = summarize(ds)
    if law != "none":
        assert s["end_stop_hits_upper"] >= 50 and s["stop_and_lock_dissipation_J"] > 0.01 * s["excitation_work_J"]
    out = s["pto_energy_J"] + s["stop_and_lock_dissipation_J"] + s["radiated_energy_J"]
    assert abs(out / s["excitation_work_J"] - 1) < tolerance


def test_tether_elasticity_softens_the_snatch(cylinder_point, cylinder_hydro):
    """EA in series with the stop (76 mm chain, EA ~ 7e8 N): lower snatch peaks."""
    waves = _sea(duration=900.0)
    st = SimulationSettings(duration=900.0, dt=0.1)
    rigid = summarize(simulate(cylinder_point.with_device(**STOPS), cylinder_hydro, waves, st))
    elastic = summarize(simulate(cylinder_point.with_device(**STOPS, tether_stiffness=7.0e8), cylinder_hydro, waves, st))
    assert elastic["max_snatch_tension_N"] < 0.8 * rigid["max_snatch_tension_N"]


@pytest.mark.parametrize("lock_model", ["kinematic", "damper"])
def test_latching_brings_velocity_in_phase_and_raises_power(sphere_point, sphere_hydro, lock_model):
    """Regular 10 s waves (well above the heave resonance period): latching brings the heave
    velocity towards phase with the excitation force and raises the mean power (the lock
    lasts the study's quarter period from each extremum, not the optimum)."""
    period, omega = 10.0, 2 * np.pi / 10.0
    waves = regular_wave(amplitude=1.0, period=period)
    st = SimulationSettings(duration=600.0, dt=0.05, ramp_duration=40.0, summary_start=100.0)
    phases, power = {}, {}
    for control in ("none", "latching"):
        dev = sphere_point.with_device(control=control, latch_threshold=0.0, lock_model=lock_model)
        ds = simulate(dev, sphere_hydro, waves, st)
        t = ds.time.values
        vz = np.gradient(ds.heave.values, t)
        f3 = sphere_hydro.excitation_at([omega])[0, 1]
        v1 = harmonic_amplitude(t, vz, omega, 100.0)
        phases[control] = abs(np.angle(v1 / f3, deg=True))
        power[control] = summarize(ds)["mean_power_W"]
    # measured: 79 deg unlatched, 49 (kinematic) / 52 (damper) deg latched; power x7 / x4.6
    assert phases["none"] > 70.0
    assert phases["latching"] < phases["none"] - 20.0
    assert power["latching"] > 2.0 * power["none"]


def test_slow_drift_offsets_the_floater_down_wave(sphere_point, sphere_hydro):
    """Wave-by-wave drift (bundled hemisphere coefficients): mean surge ~ F_drift / (F_p / L)."""
    from moorfat.sim.drift import reflection_coefficients

    period, a = 8.0, 1.0
    st = SimulationSettings(duration=900.0, dt=0.1, ramp_duration=40.0, summary_start=300.0)
    waves = regular_wave(amplitude=a, period=period)
    ds0 = simulate(sphere_point, sphere_hydro, waves, st)
    ds1 = simulate(sphere_point.with_device(slow_drift=True), sphere_hydro, waves, st)
    w_tab, c_tab = reflection_coefficients()
    c = np.interp(2 * np.pi / period, w_tab, c_tab)
    force = 0.5 * 1025 * 9.81 * a**2 * c**2 * 2 * 7.5
    expected = force / sphere_point.surge_stiffness
    sel = ds1.time.values > 300
    offset = ds1.surge.values[sel].mean() - ds0.surge.values[sel].mean()
    assert offset == pytest.approx(expected, rel=0.15)


def test_realistic_power_loss_and_rating(cylinder_point, cylinder_hydro):
    waves = _sea(hs=2.25, te=10.0, duration=900.0)
    st = SimulationSettings(duration=900.0, dt=0.1)
    s = summarize(simulate(cylinder_point.with_device(**STOPS, loss_factor=0.5, rated_power=4.0e5), cylinder_hydro, waves, st))
    assert s["mean_effective_power_W"] <= 0.5 * s["mean_power_W"] + 1e-6
    capped = simulate(cylinder_point.with_device(**STOPS, loss_factor=0.5, rated_power=2.0e4), cylinder_hydro, waves, st)
    assert capped.effective_power.values.max() <= 2.0e4 + 1e-9
    sc = summarize(capped)
    assert sc["mean_effective_power_W"] < s["mean_effective_power_W"]


@pytest.mark.parametrize("omega", [0.6, 1.0, 1.4])
def test_elastic_tether_matches_frequency_domain(sphere_point, sphere_hydro, omega):
    """EA in series with the power unit: TD heave and power = FD with K + i w C in series
    with EA / L (1 %)."""
    dev = sphere_point.with_device(tether_stiffness=5.0e7)
    period, a = 2 * np.pi / omega, 0.05
    ds = simulate(dev, sphere_hydro, regular_wave(amplitude=a, period=period),
                  SimulationSettings(duration=600.0, dt=0.05, ramp_duration=5 * period))
    from moorfat.sim import frequency_domain as fd

    ref = fd.response(dev, sphere_hydro, [omega])
    rigid = fd.response(sphere_point, sphere_hydro, [omega])
    t = ds.time.values
    z = harmonic_amplitude(t, ds.heave.values, omega, 300.0) / a
    assert abs(abs(z) / abs(ref.heave[0]) - 1) < 0.01
    assert abs(ds.pto_power.values[t > 300].mean() / a**2 / ref.power[0] - 1) < 0.01
    assert abs(ref.power[0] / rigid.power[0] - 1) > 1e-4  # the elasticity changes the answer


def test_energy_balance_with_elastic_tether_and_stops(cylinder_point, cylinder_hydro):
    dev = cylinder_point.with_device(**STOPS, tether_stiffness=2.0e8)
    period = 9.0
    s = summarize(simulate(dev, cylinder_hydro, regular_wave(amplitude=2.5, period=period),
                           SimulationSettings(duration=60 + 60 * period, dt=0.05, ramp_duration=40.0, summary_start=60.0)))
    assert s["end_stop_hits_upper"] > 20
    out = s["pto_energy_J"] + s["stop_and_lock_dissipation_J"] + s["radiated_energy_J"]
    assert abs(out / s["excitation_work_J"] - 1) < 0.02


def test_kinematic_lock_holds_the_stroke_and_closes_the_energy_balance(cylinder_point, cylinder_hydro):
    """Latching, regular 9 s waves, stops engaging: the stroke stays fixed while locked
    (the floater moves on the circle about the unit), at most one slack episode per lock,
    and the energy balance (plastic lock impacts included) closes within 2 %."""
    period = 9.0
    dev = cylinder_point.with_device(**STOPS, control="latching", latch_threshold=0.0)
    ds = simulate(dev, cylinder_hydro, regular_wave(amplitude=1.5, period=period),
                  SimulationSettings(duration=60 + 60 * period, dt=0.05, ramp_duration=40.0, summary_start=60.0))
    s = summarize(ds)
    n_locks = 2 * 60
    assert s["slack_events"] <= n_locks
    out = s["pto_energy_J"] + s["stop_and_lock_dissipation_J"] + s["radiated_energy_J"]
    assert abs(out / s["excitation_work_J"] - 1) < 0.02
    # while locked and taut the stroke rate is zero: long flat stretches of the stroke
    stroke = ds.stroke.values[ds.time.values > 60]
    flat = np.abs(np.diff(stroke)) < 1e-9
    assert flat.mean() > 0.3
