"""The tether as a MoorDyn lumped-mass line (moorfat.sim.moordyn), verified.

Against closed forms (static stretch under the pretension and the line's weight in water;
axial wave travel time ``L / sqrt(EA / w)`` and impedance ``sqrt(EA w)``) and against
moorfat's own spring line (``tether_stiffness = EA``, massless translator) in the limits
where the two models must agree: a calm-water release onto the upper stop with a light
line and translator, and small regular waves. The heavy-line release shows the dynamics
the spring line lacks, as the travel time predicts them.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import harmonic_amplitude

pytest.importorskip("moordyn", reason="optional extra moorfat[moordyn] (pip install 'moorfat[moordyn]') not installed")

from moorfat import fatigue  # noqa: E402
from moorfat.sim import integrator as integrator
from moorfat.fatigue.counting import tension_history  # noqa: E402
from moorfat.fatigue.curves import make_component  # noqa: E402
from moorfat.errors import InputError  # noqa: E402
from moorfat.sim.line_reference import compare_with_spring_line  # noqa: E402
from moorfat.sim.moordyn import simulate_moordyn  # noqa: E402
from moorfat.lines.moordyn import LineModel, MoorDynLine, line_statics, travel_time  # noqa: E402
from moorfat.sim.simulation import (OUTPUT_VARIABLES, SimulationSettings, _parameters, _state_space_arrays,  # noqa: E402
                                record_forcing, simulate, summarize)
from moorfat.waves.spectra import spectral_density  # noqa: E402
from moorfat.waves import irregular_wave, regular_wave  # noqa: E402

EA = 7.0e8  # N, about a 76 mm studless chain (issue 22)
#: 76 mm R4 studless chain as MoorPy's line library gives it (NREL MoorPy,
#: moorpy/library/MoorProps_default.yaml: mass 20.0e3 d^2 kg/m, volume-equivalent diameter
#: 1.80 d, Cd 1.333 and Cd_ax 0.639 "based on DNV-OS-E301 adjusted for use with volumetric
#: diameter", Ca 1.0 and Ca_ax 0.5 "based on Bureau Veritas 493-NR"); EA as the issue's
#: spring line
CHAIN = dict(ea=EA, mass_per_length=20.0e3 * 0.076**2, diameter=1.80 * 0.076, cd_normal=1.333, ca_normal=1.0,
             cd_axial=0.639, ca_axial=0.5)


def _neutral_line(w: float, **kw) -> MoorDynLine:
    """A neutrally buoyant line of mass w [kg/m] without drag or added mass (pure axial dynamics)."""
    return MoorDynLine(ea=EA, mass_per_length=w, diameter=math.sqrt(4 * w / (math.pi * 1025.0)), cd_normal=0.0,
                       ca_normal=0.0, cd_axial=0.0, ca_axial=0.0, **kw)


# ----------------------------------------------------------------------------- the line alone
@pytest.mark.parametrize("params", [CHAIN, "neutral"], ids=["chain", "weightless"])
def test_static_line_tension_and_elongation(params):
    """MoorDyn's static line: top tension F_p, bottom F_p - w_s L0, chord L0 + (F_p L0 - w_s L0^2 / 2) / EA.

    Weightless line: the elongation is F_p L0 / EA exactly. The node heights follow the
    closed form z(s0) = z_b + s0 + (T_b s0 + w_s s0^2 / 2) / EA (tension linear in s0)."""
    line = _neutral_line(115.0, water_depth=80.0) if params == "neutral" else MoorDynLine(**CHAIN, water_depth=80.0)
    span, fp = 53.594, 1.0e6
    st = line_statics(line, span=span, top_tension=fp)
    l0, ws = st["unstretched_length"], line.submerged_weight()
    with LineModel(line, bottom=[0.0, 0.0, -60.0], top=[0.0, 0.0, -60.0 + span], unstretched_length=l0,
                   internal_step=1e-3) as model:
        f = model.forces.copy()
        z = model.node_positions()[:, 2]
    assert -f[5] == pytest.approx(fp, rel=2e-5)  # the line pulls the fairlead down with F_p
    assert f[2] == pytest.approx(fp - ws * l0, rel=2e-5)
    assert abs(f[0]) + abs(f[1]) + abs(f[3]) + abs(f[4]) < 1e-6 * fp
    if params == "neutral":
        assert abs(ws) < 1e-6
        assert st["elongation"] == pytest.approx(fp * l0 / EA, rel=1e-12)
    else:
        assert st["weight_in_water"] == pytest.approx(ws * l0) and ws * l0 > 4e4  # ~ 52 kN of chain
        assert st["elongation"] == pytest.approx((fp * l0 - 0.5 * ws * l0**2) / EA, rel=1e-12)
    s0 = np.arange(line.n_segments + 1) * l0 / line.n_segments
    expected = -60.0 + s0 + (st["bottom_tension"] * s0 + 0.5 * ws * s0**2) / EA
    assert np.max(np.abs(z - expected)) < 2e-3 * st["elongation"]


def _sin2_integral(x: float, tau: float) -> float:
    """int_0^x sin^2(pi t / tau) dt."""
    return 0.5 * x - tau / (4 * math.pi) * math.sin(2 * math.pi * x / tau)


@pytest.mark.parametrize("ca_axial", [0.0, 0.5])
def test_axial_wave_travel_time_and_impedance(ca_axial):
    """A velocity pulse at the top reaches the fixed bottom after L0 / sqrt(EA / (w + rho A Ca_ax)) (2 %);
    the top force answers with the impedance sqrt(EA (w + rho A Ca_ax)) x velocity (10 %)."""
    n = 50
    line = MoorDynLine(**{**CHAIN, "cd_normal": 0.0, "cd_axial": 0.0, "ca_axial": ca_axial}, n_segments=n,
                       damping_ratio=0.1, water_depth=80.0)
    span, fp = 53.594, 1.0e6
    l0 = line_statics(line, span=span, top_tension=fp)["unstretched_length"]
    t_travel = travel_time(line, l0)
    assert t_travel == pytest.approx(l0 / math.sqrt(EA / (line.mass_per_length + 1025.0 * line.area * ca_axial)))
    h = 0.5 * l0 / n / line.wave_speed()
    tau, v0 = 0.1 * t_travel, 0.01
    top = -60.0 + span
    times, bottom_force, top_force = [], [], []
    with LineModel(line, bottom=[0.0, 0.0, -60.0], top=[0.0, 0.0, top], unstretched_length=l0,
                   internal_step=h) as model:
        f0 = model.forces.copy()
        t = 0.0
        while t < 1.5 * t_travel:
            v = v0 * (_sin2_integral(min(t + h, tau), tau) - _sin2_integral(min(t, tau), tau)) / h  # mean over the step
            f = model.step([0.0, 0.0, -60.0, 0.0, 0.0, top], [0.0, 0.0, 0.0, 0.0, 0.0, v], h)
            top += v * h
            t += h
            times.append(t)
            bottom_force.append(f[2] - f0[2])
            top_force.append(-(f[5] - f0[5]))
    times, bottom_force, top_force = map(np.asarray, (times, bottom_force, top_force))
    i_top = int(np.argmax(top_force))
    i_bottom = int(np.argmax(bottom_force))
    assert times[i_top] < 0.2 * t_travel
    assert abs((times[i_bottom] - times[i_top]) / t_travel - 1) < 0.02
    impedance = math.sqrt(EA * line.axial_mass())
    assert top_force[i_top] == pytest.approx(impedance * v0, rel=0.10)
    assert np.all(np.abs(bottom_force[times < 0.8 * t_travel]) < 0.02 * impedance * v0)  # nothing before the wave


# ----------------------------------------------------------------------------- coupled to moorfat
STOPS = dict(end_stop_law="spring_damper", stroke_up=0.5, stroke_down=3.5, end_stop_height=0.15)


def _spring_line_release(device, hydro, settings, stroke0):
    """moorfat's spring line (elastic tether, massless translator) released from heave and stroke ``stroke0``.

    The fine history of the integrator's every (sub-)step: turning points, shape (n, 2)."""
    fex, _, _, k0, lock = record_forcing(device, hydro, None, settings)
    ss_a, ss_b, ss_c, nsx = _state_space_arrays(hydro)
    p, vol = _parameters(device, hydro, settings, k0)
    y0 = np.zeros(5 + len(ss_b))
    y0[1], y0[4] = settings.initial_heave, stroke0
    n = settings.n_steps
    out = np.zeros((n + 1, integrator.N_OUT))
    stats = np.zeros(integrator.N_STATS)
    events = np.zeros((100, integrator.N_EVENT_COLS))
    status, tp, n_tp = integrator.integrate(n, settings.dt, fex, y0, p, ss_a, ss_b, ss_c, nsx, vol, out, 1, stats,
                                            lock, events, np.empty((n + 64, 2)))
    assert status < 0
    return tp[:n_tp]


@pytest.fixture(scope="module")
def release(cylinder_point, cylinder_hydro):
    """Calm-water release: floater and translator pushed 3 m down (line at F_p), the translator
    meets the upper stop (0.5 m above rest) at speed; spring-line reference and its peak."""
    device = cylinder_point.with_device(**STOPS)
    settings = SimulationSettings(duration=3.0, dt=0.01, initial_heave=-3.0, ramp_duration=0.0, summary_start=0.0)
    tp = _spring_line_release(device.with_device(tether_stiffness=EA), cylinder_hydro, settings, -3.0)
    return device, settings, tp


def _coupled_release(device, hydro, settings, line, translator_mass):
    ds = simulate_moordyn(device, hydro, None, line, translator_mass=translator_mass, settings=settings,
                          initial_stroke=-3.0)
    hit = float(ds.event_start.values[list(ds.event_kind.values).index("upper_stop")])
    return ds, hit


def test_release_onto_the_stop_matches_the_spring_line(release, cylinder_hydro):
    """Stiff line, heavy floater (m + A33 = 1.33e6 kg): the contact peak equals the spring line's
    (moorfat, EA / L in series with the buffer, massless translator) when the line and the
    translator are light (1 kg/m, 1 t: 0.3 %); the 76 mm chain with a 10 t translator without
    drag still does (0.6 %: travel time 0.022 s against a rise time of ~0.5 s); the chain's
    axial drag (Cd_ax on pi d L, the line rising at ~2.5 m/s) takes 1-3 % off the peak."""
    device, settings, tp = release
    peak_ref = tp[:, 1].max()
    assert peak_ref > 5e6  # a real snatch: several times the pretension
    rise = 0.5 * math.pi * math.sqrt((device.mass + cylinder_hydro.added_mass_inf[1])
                                     / (1 / (1 / (EA / device.tether_length) + 1 / device.device.contact_stiffness)))
    peaks = {}
    for case, line, mass in (("light", _neutral_line(1.0), 1000.0),
                             ("chain without drag", MoorDynLine(**{**CHAIN, "cd_normal": 0.0, "cd_axial": 0.0}), 1e4),
                             ("chain", MoorDynLine(**CHAIN), 1e4)):
        ds, hit = _coupled_release(device, cylinder_hydro, settings, line, mass)
        h = tension_history(ds, "tension_fairlead")
        peaks[case] = h.value.max()
        assert h.time[np.argmax(h.value)] == pytest.approx(tp[np.argmax(tp[:, 1]), 0], abs=0.03), case
        assert travel_time(line, device.tether_length) < 0.05 * rise
    assert peaks["light"] == pytest.approx(peak_ref, rel=0.003)
    assert peaks["chain without drag"] == pytest.approx(peak_ref, rel=0.006)
    assert 0.97 < peaks["chain"] / peaks["chain without drag"] < 0.99


def test_heavy_line_release_shows_the_wave_travel(release, cylinder_hydro):
    """A line of 6 t/m (m_line / m_eff = 0.24, travel time 0.16 s ~ a third of the rise time):
    the stop's contact loads the translator end first, by about the impedance sqrt(EA w) times
    the contact speed, and the fairlead feels it one travel time later; the peaks differ from the
    spring line's by more than a light line's do."""
    device, settings, tp = release
    line = _neutral_line(6000.0)
    ds, hit = _coupled_release(device, cylinder_hydro, settings, line, 100.0)
    l0 = line_statics(line, span=device.tether_length, top_tension=device.pretension)["unstretched_length"]
    t_travel = travel_time(line, l0)
    bottom = tension_history(ds, "tension_pto")
    top = tension_history(ds, "tension_fairlead")
    before_b = np.interp(hit, bottom.time, bottom.value)
    before_t = np.interp(hit, top.time, top.value)
    speed = np.interp(hit - 0.02, ds.time.values, np.gradient(ds.stroke.values, ds.time.values))
    jump = math.sqrt(EA * line.mass_per_length) * speed  # impedance x contact speed
    assert jump > 2e6
    level = 0.5 * jump
    t_bottom = bottom.time[np.argmax((bottom.time > hit) & (bottom.value > before_b + level))]
    t_top = top.time[np.argmax((top.time > hit) & (top.value > before_t + level))]
    assert t_bottom - hit < 0.15 * t_travel
    assert (t_top - t_bottom) / t_travel == pytest.approx(1.0, abs=0.2)
    window = bottom.time < t_bottom + 0.9 * t_travel
    assert bottom.value[window].max() - before_b == pytest.approx(jump, rel=0.25)
    assert abs(top.value.max() / tp[:, 1].max() - 1) > 0.02


def test_small_regular_waves_match_the_spring_line(cylinder_point, cylinder_hydro):
    """Linear case (no stops, 0.3 m waves of 9 s): fairlead and unit tension amplitudes, heave and
    power within 1 % of the spring line's (measured: 0.16, 0.10, 0.27, 0.57 %); the unit's mean
    tension lies below the fairlead's by the chain's weight in water (0.5 %)."""
    period, a = 9.0, 0.3
    omega = 2 * math.pi / period
    waves = regular_wave(amplitude=a, period=period)
    settings = SimulationSettings(duration=20 * period, dt=0.05, ramp_duration=4 * period)
    ref = simulate(cylinder_point.with_device(tether_stiffness=EA), cylinder_hydro, waves, settings)
    line = MoorDynLine(**CHAIN, n_segments=10)
    ds = simulate_moordyn(cylinder_point, cylinder_hydro, waves, line, translator_mass=2000.0, settings=settings)
    t = ds.time.values
    t_from = 10 * period
    for name in ("tension_fairlead", "tension_pto", "heave"):
        amp = abs(harmonic_amplitude(t, ds[name].values, omega, t_from))
        amp_ref = abs(harmonic_amplitude(ref.time.values, ref[name].values, omega, t_from))
        assert amp == pytest.approx(amp_ref, rel=0.01), name
    sel = t >= t_from
    assert ds.pto_power.values[sel].mean() == pytest.approx(ref.pto_power.values[sel].mean(), rel=0.01)
    ws_l0 = line_statics(line, span=cylinder_point.tether_length, top_tension=1e6)["weight_in_water"]
    gap = ds.tension_fairlead.values[sel].mean() - ds.tension_pto.values[sel].mean()
    assert gap == pytest.approx(ws_l0, rel=0.005)


@pytest.mark.parametrize("case", ["drag-free", "chain"])
def test_energy_balance_with_stop_contacts(cylinder_point, cylinder_hydro, case):
    """Regular 2.5 m waves of 9 s hitting the stops every cycle: excitation work = PTO + stop
    dissipation + radiated within 0.5 % for a drag-free line with light internal damping (the
    explicit force exchange neither injects nor loses energy); with the chain's drag the line
    dissipates 1-10 % of it."""
    device = cylinder_point.with_device(end_stop_law="spring_damper", stroke_total=2.5, end_stop_height=0.15)
    period = 9.0
    settings = SimulationSettings(duration=60 + 20 * period, dt=0.05, ramp_duration=40.0, summary_start=60.0)
    extra = dict(cd_normal=0.0, cd_axial=0.0, damping_ratio=0.1) if case == "drag-free" else {}
    line = MoorDynLine(**{**CHAIN, **extra}, n_segments=10)
    s = summarize(simulate_moordyn(device, cylinder_hydro, regular_wave(amplitude=2.5, period=period), line,
                                   translator_mass=1.0e4, settings=settings))
    assert s["end_stop_hits_upper"] >= 15 and s["stop_and_lock_dissipation_J"] > 0.002 * s["excitation_work_J"]
    balance = (s["pto_energy_J"] + s["stop_and_lock_dissipation_J"] + s["radiated_energy_J"]) / s["excitation_work_J"]
    if case == "drag-free":
        assert abs(balance - 1) < 0.005
    else:
        assert 0.90 < balance < 0.99


@pytest.fixture(scope="module")
def sea_records(cylinder_point, cylinder_hydro):
    """The realistic device with its stops in Hm0 4.25 m (120 s): spring line and MoorDyn line at the
    automatic coupling step and at half of it."""
    device = cylinder_point.with_device(end_stop_law="spring_damper", stroke_total=2.5, end_stop_height=0.15)
    waves = irregular_wave(lambda w: spectral_density(w, kind="torsethaugen", hm0=4.25, te=12.0), duration=300.0,
                           seed=2)
    settings = SimulationSettings(duration=120.0, dt=0.1)
    line = MoorDynLine(**CHAIN, n_segments=10)
    ref = simulate(device.with_device(tether_stiffness=EA), cylinder_hydro, waves, settings)
    auto = simulate_moordyn(device, cylinder_hydro, waves, line, translator_mass=1.0e4, settings=settings)
    h = json.loads(auto.attrs["moordyn"])["coupling_step_s"]
    half = simulate_moordyn(device, cylinder_hydro, waves, line, translator_mass=1.0e4, settings=settings,
                            coupling_step=0.5 * h)
    return ref, auto, half


def _damage(ds, signal):
    comp = make_component(curve="dnv-studless-chain", diameter=0.076, grade="R4", name="tether")
    return float(fatigue.assess_run(ds, [(comp, signal)], spectral=False)["damage_per_record"].iloc[0])


def test_coupling_step_converges(sea_records):
    """Halving the coupling step changes peak tension, rainflow damage and power by < 0.5 %."""
    _, auto, half = sea_records
    a, b = summarize(auto), summarize(half)
    assert a["end_stop_hits_upper"] > 0 and a["slack_events"] > 0
    assert a["max_tension_N"] == pytest.approx(b["max_tension_N"], rel=0.005)
    assert a["mean_power_W"] == pytest.approx(b["mean_power_W"], rel=0.005)
    for signal in ("tension_fairlead", "tension_pto"):
        assert _damage(auto, signal) == pytest.approx(_damage(half, signal), rel=0.005)


def test_record_reads_like_a_spring_line_record(sea_records):
    """Same variables and summary keys as moorfat.sim.simulation.simulate; the fatigue code reads it;
    turning points of both tensions kept between the samples; largest tension and damage close
    to the spring line's for this device (line dynamics negligible, see the module docstring)."""
    ref, auto, _ = sea_records
    assert set(OUTPUT_VARIABLES) <= set(auto.data_vars)
    assert set(summarize(ref)) == set(summarize(auto))
    assert auto.sizes["time"] == ref.sizes["time"]
    assert np.array_equal(auto.eta.values, ref.eta.values)
    for signal in ("tension_fairlead", "tension_pto"):
        hist = tension_history(auto, signal)
        assert hist.value.size > auto.sizes["time"]  # peaks between the samples
        assert hist.value.max() >= auto[signal].values.max()
    assert not np.array_equal(auto.tension_pto.values, auto.tension_fairlead.values)
    s, r = summarize(auto), summarize(ref)
    assert s["max_tension_N"] == pytest.approx(r["max_tension_N"], rel=0.05)
    assert _damage(auto, "tension_fairlead") == pytest.approx(_damage(ref, "tension_fairlead"), rel=0.05)
    meta = json.loads(auto.attrs["moordyn"])
    assert meta["translator_mass_kg"] == 1.0e4 and meta["travel_time_s"] == pytest.approx(0.0224, rel=0.02)


def test_comparison_with_the_spring_line(cylinder_point, cylinder_hydro):
    """compare_with_spring_line (the check that runs a device both ways): the two records' figures,
    their ratios and the times that say whether the line's dynamics matter."""
    device = cylinder_point.with_device(end_stop_law="spring_damper", stroke_total=2.5, end_stop_height=0.15)
    waves = irregular_wave(lambda w: spectral_density(w, kind="torsethaugen", hm0=4.25, te=12.0), duration=300.0,
                           seed=2)
    comp = make_component(curve="dnv-studless-chain", diameter=0.076, grade="R4", name="tether")
    line = MoorDynLine(**CHAIN, n_segments=10)
    out = compare_with_spring_line(device, cylinder_hydro, waves, line, translator_mass=1.0e4,
                                   settings=SimulationSettings(duration=120.0, dt=0.1), components=[comp])
    a, b = out["moordyn"], out["spring"]
    assert b["max_tension_N"] == b["max_tension_pto_N"]  # the spring line: one tension
    assert out["ratios"]["max_tension_N"] == pytest.approx(a["max_tension_N"] / b["max_tension_N"])
    assert out["ratios"]["damage"]["tether"]["tension_pto"] == pytest.approx(
        a["damage"]["tether"]["tension_pto"] / b["damage"]["tether"]["tension_fairlead"])
    assert 0.9 < out["ratios"]["max_tension_N"] < 1.1 and a["end_stop_hits_upper"] == b["end_stop_hits_upper"]
    assert out["slowdown"] > 1 and a["wall_seconds"] > 0
    t = out["times"]
    k_line = EA / device.tether_length
    k_s = 1 / (1 / k_line + 1 / device.device.contact_stiffness)
    assert t["stop_rise_time"] == pytest.approx(0.5 * math.pi * math.sqrt(
        (device.mass + cylinder_hydro.added_mass_inf[1]) / k_s))
    assert t["slack_maxwell_time"] == pytest.approx(device.device.pto_damping / k_line)
    assert t["travel_time"] == pytest.approx(0.0225, rel=0.01)
    assert t["travel_time"] < 0.05 * t["stop_rise_time"] and t["travel_time"] > 0.5 * t["slack_maxwell_time"]
    json.dumps(out)  # plain data (for verification.json)


def test_unsupported_inputs_are_input_errors(cylinder_point, cylinder_hydro):
    line = MoorDynLine(**CHAIN)
    settings = SimulationSettings(duration=10.0, dt=0.1)
    with pytest.raises(InputError, match="translator_mass"):
        simulate_moordyn(cylinder_point, cylinder_hydro, None, line, translator_mass=0.0, settings=settings)
    with pytest.raises(InputError, match="end_stop_law"):
        simulate_moordyn(cylinder_point.with_device(end_stop_law="damper", stroke_total=2.5), cylinder_hydro, None, line,
                         translator_mass=1e4, settings=settings)
    with pytest.raises(InputError, match="line.rho"):
        simulate_moordyn(cylinder_point, cylinder_hydro, None, MoorDynLine(**CHAIN, rho=1000.0),
                         translator_mass=1e4, settings=settings)
    with pytest.raises(InputError, match="line.n_segments"):
        MoorDynLine(**CHAIN, n_segments=1)
    with pytest.raises(InputError, match="cannot hang taut") as err:
        line_statics(MoorDynLine(**{**CHAIN, "mass_per_length": 5e4}), span=53.6, top_tension=1e6)
    assert err.value.rule == "line-taut"
