"""Time-domain solver against the frequency domain, free decay, rest, step convergence."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import harmonic_amplitude

from moorfat.sim import frequency_domain as fd
from moorfat.sim.simulation import SimulationError, SimulationSettings, simulate, summarize
from moorfat.waves.spectra import spectral_density
from moorfat.waves import irregular_wave, regular_wave


def _irregular(duration, seed=1, hs=2.0, tp=8.0):
    return irregular_wave(
        lambda w: spectral_density(w, kind="jonswap", hm0=hs, tp=tp), duration=duration, seed=seed
    )


@pytest.mark.parametrize("omega", [0.4, 0.7, 1.0, 1.3, 1.6])
def test_small_regular_waves_match_frequency_domain(sphere_point, sphere_hydro, omega):
    """Linear limit: steady-state heave, surge amplitude and mean power within 3 % of FD."""
    period = 2 * np.pi / omega
    a = 0.05
    settings = SimulationSettings(duration=1200.0, dt=0.05, ramp_duration=5 * period)
    ds = simulate(sphere_point, sphere_hydro, regular_wave(amplitude=a, period=period), settings)
    t = ds.time.values
    ref = fd.response(sphere_point, sphere_hydro, [omega])
    heave = harmonic_amplitude(t, ds.heave.values, omega, 400.0) / a
    surge = harmonic_amplitude(t, ds.surge.values, omega, 400.0) / a
    power = ds.pto_power.values[t >= 400.0].mean() / a**2
    tension = harmonic_amplitude(t, ds.tension_fairlead.values, omega, 400.0) / a
    assert abs(abs(heave) / abs(ref.heave[0]) - 1) < 0.03
    assert abs(abs(tension) / abs(ref.tension[0]) - 1) < 0.03  # the FD tension RAO (spectral fatigue)
    assert abs(abs(surge) / abs(ref.surge[0]) - 1) < 0.03
    assert abs(power / ref.power[0] - 1) < 0.03
    # and the phase of heave (exp(+i w t) convention) agrees within 3 degrees
    assert abs(np.angle(heave / ref.heave[0], deg=True)) < 3.0


def test_heave_in_phase_with_wave_far_below_resonance(sphere_point, sphere_hydro):
    """Phase convention: at low frequency heave follows the crest, RAO -> rho g S / (rho g S + K)."""
    ref = fd.response(sphere_point, sphere_hydro, [0.15])
    c = sphere_point.hydrostatic_stiffness
    assert abs(ref.heave[0].real / (c / (c + sphere_point.device.spring_stiffness)) - 1) < 0.02
    assert abs(np.angle(ref.heave[0], deg=True)) < 3.0


def test_calm_water_stays_at_rest(sphere_point, sphere_hydro, cylinder_point, cylinder_hydro):
    """Calm water: tension equals the pretension to 1e-6 relative (both devices)."""
    for dev, hydro in ((sphere_point, sphere_hydro), (cylinder_point, cylinder_hydro)):
        ds = simulate(dev, hydro, None, SimulationSettings(duration=300.0, dt=0.1))
        tension = ds.tension_fairlead.values
        assert np.max(np.abs(tension / dev.pretension - 1)) < 1e-6
        assert np.max(np.abs(ds.heave.values)) < 1e-6


def _peaks(t, y):
    i = np.nonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]))[0] + 1
    return t[i], y[i]


def test_free_decay_heave_frequency_and_energy(sphere_point, sphere_hydro):
    """Heave decay: damped frequency matches FD, energy = PTO + radiated work (2 %)."""
    dev = sphere_point.with_device(hydrostatics="linear")
    z0 = 0.5
    ds = simulate(dev, sphere_hydro, None, SimulationSettings(duration=120.0, dt=0.02, initial_heave=z0, summary_start=0.0))
    t, z = ds.time.values, ds.heave.values
    wn = fd.natural_frequencies(dev, sphere_hydro)["heave"]
    # zero up-crossings of the damped oscillation give w_d; undamped w_n = w_d / sqrt(1 - zeta^2)
    zc = t[1:][(z[:-1] < 0) & (z[1:] >= 0)]
    wd = 2 * np.pi / np.mean(np.diff(zc[:3]))
    a, b = sphere_hydro.coefficients_at([wn])
    zeta = (b[0, 1] + dev.device.pto_damping) / (2 * (dev.mass + a[0, 1]) * wn)
    assert abs(wd / np.sqrt(1 - zeta**2) / wn - 1) < 0.03
    # energy: initial potential energy is dissipated by the PTO and radiated
    k = dev.hydrostatic_stiffness + dev.device.spring_stiffness
    e0 = 0.5 * k * z0**2
    e_pto = np.trapezoid(ds.pto_power.values, t)
    v = np.gradient(z, t)
    kern = np.interp(np.arange(0, 60, 0.02), sphere_hydro.kernel_time, sphere_hydro.kernel[:, 1])
    mu = np.convolve(v, kern)[: len(v)] * 0.02
    e_rad = np.trapezoid(mu * v, t)
    assert abs((e_pto + e_rad) / e0 - 1) < 0.02
    assert e_pto > 0.3 * e0 and e_rad > 0.1 * e0


def test_free_decay_surge_frequency_and_damping(sphere_point, sphere_hydro):
    """Surge pendulum decay: frequency within 3 % of FD, decrement consistent with B11."""
    ds = simulate(
        sphere_point, sphere_hydro, None,
        SimulationSettings(duration=600.0, dt=0.1, initial_surge=0.5, summary_start=0.0),
    )
    t, x = ds.time.values, ds.surge.values
    wn = fd.natural_frequencies(sphere_point, sphere_hydro)["surge"]
    tp, xp = _peaks(t, x)
    wd = 2 * np.pi / np.mean(np.diff(tp[:6]))
    assert abs(wd / wn - 1) < 0.03
    a, b = sphere_hydro.coefficients_at([wn])
    zeta_pred = b[0, 0] / (2 * (sphere_point.mass + a[0, 0]) * wn)
    zeta_meas = np.log(xp[0] / xp[5]) / (2 * np.pi * 5)
    # radiation damping at the surge resonance is ~5e-5 of critical: the decay must be
    # positive (a passive radiation model; an unconstrained fit made it grow) and of the
    # order of B11(w_n), not more (nothing else damps surge in this model)
    assert 0 < zeta_meas < 2 * zeta_pred


def test_halving_time_step_irregular(sphere_point, sphere_hydro):
    """The irregular example: dt 0.1 -> 0.05 s changes max tension and mean power < 1 %."""
    waves = _irregular(1800.0)
    s1 = summarize(simulate(sphere_point, sphere_hydro, waves, SimulationSettings(duration=1800.0, dt=0.1)))
    s2 = summarize(simulate(sphere_point, sphere_hydro, waves, SimulationSettings(duration=1800.0, dt=0.05)))
    assert abs(s1["max_tension_N"] / s2["max_tension_N"] - 1) < 0.01
    assert abs(s1["mean_power_W"] / s2["mean_power_W"] - 1) < 0.01


def test_state_space_matches_direct_convolution(sphere_point, sphere_hydro):
    """Fitted radiation model vs direct convolution of the kernel, same irregular record."""
    waves = _irregular(300.0, seed=3)
    kw = dict(duration=300.0, dt=0.1)
    a = simulate(sphere_point, sphere_hydro, waves, SimulationSettings(**kw))
    b = simulate(sphere_point, sphere_hydro, waves, SimulationSettings(radiation="convolution", **kw))
    for name in ("heave", "surge", "tension_fairlead"):
        x, y = a[name].values, b[name].values
        ref = np.std(y - y.mean()) if name == "tension_fairlead" else np.std(y)
        assert np.sqrt(np.mean((x - y) ** 2)) / ref < 0.02, name


def test_irregular_mean_power_matches_spectral_frequency_domain(sphere_point, sphere_hydro):
    """Small irregular sea: TD mean power = sum of FD power over the components (3 %)."""
    waves = _irregular(1800.0, hs=0.2)
    ds = simulate(sphere_point, sphere_hydro, waves, SimulationSettings(duration=1800.0, dt=0.1, ramp_duration=40.0,
                                                                            summary_start=40.0))
    ref = fd.response(sphere_point, sphere_hydro, waves.omega)
    p_fd = np.sum(ref.power * waves.amplitude**2)
    assert abs(summarize(ds)["mean_power_W"] / p_fd - 1) < 0.03


def test_decoupled_mode_is_the_linear_model(sphere_point, sphere_hydro):
    """Decoupled + linear hydrostatics reproduces FD exactly in the steady state (1 %)."""
    dev = sphere_point.with_device(tether_model="decoupled", hydrostatics="linear")
    omega, a = 0.9, 1.0
    ds = simulate(dev, sphere_hydro, regular_wave(amplitude=a, period=2 * np.pi / omega),
                  SimulationSettings(duration=900.0, dt=0.05, ramp_duration=35.0))
    ref = fd.response(dev, sphere_hydro, [omega])
    z = harmonic_amplitude(ds.time.values, ds.heave.values, omega, 300.0)
    assert abs(abs(z) / abs(ref.heave[0]) - 1) < 0.01


def test_ramp_removes_surge_transient(sphere_point, sphere_hydro):
    """Without the ramp the 55 s surge mode is left ringing; with it the motion is steady."""
    omega, a = 0.8, 0.5
    waves = regular_wave(amplitude=a, period=2 * np.pi / omega)
    amps = {}
    for ramp in (0.0, 40.0):
        ds = simulate(sphere_point, sphere_hydro, waves, SimulationSettings(duration=800.0, dt=0.1, ramp_duration=ramp))
        t, x = ds.time.values, ds.surge.values
        wn = fd.natural_frequencies(sphere_point, sphere_hydro)["surge"]
        amps[ramp] = abs(harmonic_amplitude(t, x, wn, 300.0))
    assert amps[40.0] < 0.3 * amps[0.0]


def test_runaway_state_raises_with_time_and_state(sphere_point, sphere_hydro):
    """A step far too large stops with an error naming the time and the state."""
    with pytest.raises(SimulationError, match=r"t = .* s .*heave = "):
        simulate(sphere_point, sphere_hydro, regular_wave(amplitude=1.0, period=10.0),
                 SimulationSettings(duration=600.0, dt=2.5))


def test_quadratic_pto_runs_and_absorbs(sphere_point, sphere_hydro):
    """Power-law PTO (n = 2): power is positive and scales with the stroke rate cubed."""
    dev = sphere_point.with_device(pto_exponent=2.0, pto_damping=2.5e5)
    ds = simulate(dev, sphere_hydro, regular_wave(amplitude=0.5, period=8.0), SimulationSettings(duration=300.0, dt=0.05))
    stroke_rate = np.gradient(ds.stroke.values, ds.time.values)
    sel = ds.time.values > 100
    expected = dev.device.pto_damping * np.abs(stroke_rate[sel]) ** 3
    assert np.all(ds.pto_power.values[sel] >= 0)
    assert abs(ds.pto_power.values[sel].mean() / expected.mean() - 1) < 0.02
