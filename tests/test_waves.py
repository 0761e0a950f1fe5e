"""Wave records: synthesis statistics, measured-record import, the two excitation routes."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import welch

from moorfat.errors import InputError
from moorfat.sim.simulation import SimulationSettings, simulate
from moorfat.waves.spectra import spectral_density, spectrum_periods
from moorfat.waves import WaveRecord, irregular_wave, read_wave_record, synthesize


def _density(w):
    return spectral_density(w, kind="jonswap", hm0=2.0, tp=8.0)


def test_long_synthetic_record_reproduces_hm0_and_te():
    """A 3-hour record: Hm0 and Te from its Welch spectrum within 2 % of the target."""
    duration, dt = 3 * 3600.0, 0.25
    waves = irregular_wave(_density, duration=duration, seed=7, omega_max=4.0)
    eta = synthesize(waves, np.ones(len(waves.omega)), dt=dt, n_samples=int(duration / dt))
    f, s = welch(eta, fs=1 / dt, nperseg=4096)
    w, s_w = 2 * np.pi * f[1:], s[1:] / (2 * np.pi)
    m0, m_1 = np.trapezoid(s_w, w), np.trapezoid(s_w / w, w)
    target = spectrum_periods(kind="jonswap", hm0=2.0, tp=8.0)
    assert 4 * np.sqrt(m0) == pytest.approx(2.0, rel=0.02)
    assert 2 * np.pi * m_1 / m0 == pytest.approx(target["te"], rel=0.02)


def test_same_seed_same_record_and_no_repetition():
    a = irregular_wave(_density, duration=1800.0, seed=3)
    b = irregular_wave(_density, duration=1800.0, seed=3)
    c = irregular_wave(_density, duration=1800.0, seed=4)
    assert np.array_equal(a.phase, b.phase) and not np.array_equal(a.phase, c.phase)
    eta = synthesize(a, np.ones(len(a.omega)), dt=0.5, n_samples=3600)
    # the record repeats only after T_repeat = duration: first and second halves differ
    assert np.corrcoef(eta[:1800], eta[1800:])[0, 1] < 0.2


def _one_transform(components, h, *, dt, n_samples):
    """The synthesis as it was before the parts: all columns in one inverse FFT (or one direct sum)."""
    coef = h * (components.amplitude * np.exp(1j * components.phase))[:, None]
    if components.on_grid:
        n_fft = int(round(2 * np.pi / (components.d_omega * dt)))
        index = np.rint(components.omega / components.d_omega).astype(int)
        if abs(n_fft - 2 * np.pi / (components.d_omega * dt)) < 1e-6 * n_fft and index.max() < n_fft // 2:
            spec = np.zeros((n_fft // 2 + 1, h.shape[1]), dtype=complex)
            spec[index] = coef
            base = np.fft.irfft(spec, n=n_fft, axis=0)
            base *= n_fft / 2.0
            return np.concatenate([base] * (n_samples // n_fft + 1))[:n_samples]
    t = np.arange(n_samples) * dt
    out = np.zeros((n_samples, h.shape[1]))
    for i0 in range(0, n_samples, 4096):
        out[i0 : i0 + 4096] = (np.exp(1j * np.outer(t[i0 : i0 + 4096], components.omega)) @ coef).real
    return out


@pytest.mark.parametrize("n_samples", [1000, 3600, 3601, 7900])
@pytest.mark.parametrize("grid", [True, False])
def test_synthesis_in_parts_is_the_one_transform_bit_for_bit(n_samples, grid):
    """The forcing's parts (force and free surface in their own C-contiguous arrays, each column
    its own inverse FFT written in place) are the columns of one transform of them side by side:
    records shorter than, equal to, one sample longer than and twice the repeat period, and
    off-grid components (the direct sum)."""
    from moorfat.waves.synthesis import WaveComponents, synthesize_parts

    waves = irregular_wave(_density, duration=1800.0, seed=5)
    if not grid:
        waves = WaveComponents(omega=waves.omega[::7] * 1.0001, amplitude=waves.amplitude[::7],
                               phase=waves.phase[::7])
    rng = np.random.default_rng(2)
    force = rng.normal(size=(len(waves.omega), 2)) + 1j * rng.normal(size=(len(waves.omega), 2))
    whole = _one_transform(waves, np.column_stack([force, np.ones(len(waves.omega))]), dt=0.5, n_samples=n_samples)
    f, e = synthesize_parts(waves, [force, np.ones((len(waves.omega), 1))], dt=0.5, n_samples=n_samples)
    assert f.flags.c_contiguous and f.shape == (n_samples, 2) and e.shape == (n_samples, 1)
    assert f.tobytes() == np.ascontiguousarray(whole[:, :2]).tobytes()
    assert e[:, 0].tobytes() == np.ascontiguousarray(whole[:, 2]).tobytes()
    one = synthesize(waves, np.ones(len(waves.omega)), dt=0.5, n_samples=n_samples)
    alone = _one_transform(waves, np.ones((len(waves.omega), 1), dtype=complex), dt=0.5, n_samples=n_samples)
    assert one.tobytes() == np.ascontiguousarray(alone[:, 0]).tobytes()


def test_direct_and_impulse_response_excitation_agree(sphere_point, sphere_hydro):
    """Same free surface through both excitation routes: heave within 2 % RMS."""
    duration, dt = 900.0, 0.1
    waves = irregular_wave(_density, duration=duration, seed=11)
    eta = synthesize(waves, np.ones(len(waves.omega)), dt=0.05, n_samples=int(duration / 0.05) + 1)
    record = WaveRecord(dt=0.05, eta=eta)
    settings = SimulationSettings(duration=duration, dt=dt, ramp_duration=40.0)
    a = simulate(sphere_point, sphere_hydro, waves, settings)
    b = simulate(sphere_point, sphere_hydro, record, settings)
    sel = (a.time.values > 100) & (a.time.values < duration - 100)
    za, zb = a.heave.values[sel], b.heave.values[sel]
    assert np.sqrt(np.mean((za - zb) ** 2)) / np.std(za) < 0.02


def test_read_wave_record_csv_and_errors(tmp_path):
    t = np.arange(0, 100, 0.2)
    eta = 0.5 * np.sin(0.7 * t)
    good = tmp_path / "eta.csv"
    good.write_text("# measured\ntime,eta\n" + "\n".join(f"{a},{b}" for a, b in zip(t, eta)))
    rec = read_wave_record(good)
    assert rec.dt == pytest.approx(0.2) and np.allclose(rec.eta, eta)
    t_bad = t.copy()
    t_bad[10] += 0.05
    bad = tmp_path / "bad.csv"
    bad.write_text("time,eta\n" + "\n".join(f"{a},{b}" for a, b in zip(t_bad, eta)))
    with pytest.raises(InputError, match="uniform"):
        read_wave_record(bad)


def test_record_config_runs_through_cli(tmp_path):
    """kind = "record" in a configuration drives `moorfat simulate` from a CSV file."""
    from moorfat.cli import main
    from moorfat.datafiles import examples_folder

    t = np.arange(0, 200.05, 0.1)
    (tmp_path / "eta.csv").write_text("time,eta\n" + "\n".join(f"{a:.2f},{0.5 * np.sin(0.8 * a):.6f}" for a in t))
    text = (examples_folder() / "sphere-irregular.toml").read_text()
    text = text.replace('kind = "irregular"', 'kind = "record"\nfile = "eta.csv"').replace("duration = 1800.0", "duration = 200.0")
    for line in ('spectrum = "jonswap"\n', "hs = 2.0                  # m, spectral significant wave height Hm0\n",
                 "tp = 8.0                  # s, peak period\n", "seed = 1\n"):
        text = text.replace(line, "")
    cfg = tmp_path / "rec.toml"
    cfg.write_text(text)
    assert main(["simulate", str(cfg), "--out", str(tmp_path / "out")]) == 0
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "out" / "timeseries.nc", engine="h5netcdf")
    assert float(ds.heave.sel(time=slice(100, 190)).std()) > 0.1
