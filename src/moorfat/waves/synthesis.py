"""Wave records: regular and random-phase irregular waves, O(n log n) synthesis.

A wave record is a set of harmonic components ``(omega_n, a_n, eps_n)`` with the free
surface at the floater axis ``eta(t) = sum a_n cos(omega_n t + eps_n)`` (model.md
section 3a). Irregular records put the components on the regular grid
``omega_n = n d_omega`` with ``d_omega = 2 pi / T_repeat`` and ``T_repeat`` at least the
record length, so the record does not repeat within itself and any linear response (the
free surface, the excitation force) is synthesised by one inverse real FFT instead of a
sum of cosines per time step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WaveComponents:
    """Harmonic components of a wave record.

    Attributes
    ----------
    omega : numpy.ndarray
        Angular frequencies, shape (n,) [rad/s].
    amplitude : numpy.ndarray
        Amplitudes, shape (n,) [m].
    phase : numpy.ndarray
        Phases ``eps_n``, shape (n,) [rad].
    d_omega : float
        Grid step [rad/s] when the components lie on ``omega_n = n d_omega`` (FFT
        synthesis), 0 for arbitrary frequencies (direct sum).
    """

    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    d_omega: float = 0.0

    @property
    def on_grid(self) -> bool:
        """True if the components lie on an integer multiple grid of ``d_omega``."""
        return self.d_omega > 0

    def hm0(self) -> float:
        """Spectral significant wave height ``4 sqrt(m0)`` of the components [m]."""
        return 4.0 * math.sqrt(0.5 * float(np.sum(self.amplitude**2)))


def regular_wave(*, amplitude: float, period: float, phase: float = 0.0) -> WaveComponents:
    """One regular wave component.

    Parameters
    ----------
    amplitude : float
        Wave amplitude (half the height) [m].
    period : float
        Wave period [s].
    phase : float
        Phase [rad]; 0 puts a crest at the axis at ``t = 0``.
    """
    if not (period > 0 and math.isfinite(period)):
        raise ValueError(f"wave period = {period!r}: must be a positive number [s]")
    if not (amplitude >= 0 and math.isfinite(amplitude)):
        raise ValueError(f"wave amplitude = {amplitude!r}: must be >= 0 [m]")
    return WaveComponents(
        omega=np.array([2 * math.pi / period]), amplitude=np.array([float(amplitude)]), phase=np.array([float(phase)])
    )


def irregular_wave(
    spectrum,
    *,
    duration: float,
    seed: int,
    omega_min: float = 0.1,
    omega_max: float = 3.0,
    random_amplitudes: bool = False,
) -> WaveComponents:
    """Random-phase components of a spectrum on the FFT grid of the record.

    Parameters
    ----------
    spectrum : callable
        ``S(omega)`` one-sided spectral density [m^2 s/rad] as a function of angular
        frequency [rad/s] (e.g. a closure over :func:`moorfat.waves.spectra.spectral_density`).
    duration : float
        Repeat period of the record ``T_repeat`` [s] (at least the simulated length);
        sets ``d_omega = 2 pi / duration``.
    seed : int
        Seed of the random phases (and amplitudes): the same seed gives the same record.
    omega_min, omega_max : float
        Band kept [rad/s].
    random_amplitudes : bool
        Draw Rayleigh amplitudes (``a_n = sqrt(2 S dw) * R`` with ``E[R^2] = 1``) instead
        of the deterministic ``a_n = sqrt(2 S(omega_n) d_omega)``.

    Returns
    -------
    WaveComponents
        On the grid ``omega_n = n d_omega`` (``d_omega`` set).
    """
    fn = spectrum
    if not (duration > 0):
        raise ValueError(f"duration = {duration!r}: must be positive [s]")
    d_omega = 2 * math.pi / duration
    n0 = max(1, int(math.ceil(omega_min / d_omega)))
    n1 = int(math.floor(omega_max / d_omega))
    omega = np.arange(n0, n1 + 1) * d_omega
    s = np.asarray(fn(omega), dtype=float)
    if s.shape != omega.shape or np.any(~np.isfinite(s)) or np.any(s < 0):
        raise ValueError("spectral density must be finite and non-negative on the frequency grid")
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2 * math.pi, len(omega))
    amp = np.sqrt(2.0 * s * d_omega)
    if random_amplitudes:
        amp = amp * np.sqrt(-np.log(rng.uniform(size=len(omega))))  # Rayleigh, E[R^2]=1
    return WaveComponents(omega=omega, amplitude=amp, phase=phase, d_omega=d_omega)


def synthesize(components: WaveComponents, transfer: np.ndarray, *, dt: float, n_samples: int) -> np.ndarray:
    """Linear response ``sum Re[H_n a_n exp(i (omega_n t + eps_n))]`` on a uniform grid.

    Parameters
    ----------
    components : WaveComponents
        The record.
    transfer : numpy.ndarray
        Complex transfer function ``H(omega_n)`` per unit amplitude, shape (n,) or
        (n, n_out) (exp(+i w t) convention; 1 gives the free surface).
    dt : float
        Sample step [s].
    n_samples : int
        Samples ``t_j = j dt``, ``j = 0 .. n_samples - 1``.

    Returns
    -------
    numpy.ndarray
        Shape (n_samples,) or (n_samples, n_out), in the units of ``transfer`` x m.

    Notes
    -----
    On-grid components use one inverse real FFT of length ``T_repeat / dt`` (O(n log n));
    the FFT needs ``T_repeat / dt`` to be an integer, otherwise (and for off-grid
    components) the cosines are summed directly, in blocks.
    """
    h = np.asarray(transfer, dtype=complex)
    squeeze = h.ndim == 1
    out = synthesize_parts(components, [h[:, None] if squeeze else h], dt=dt, n_samples=n_samples)[0]
    return out[:, 0] if squeeze else out


def synthesize_parts(components: WaveComponents, transfers, *, dt: float, n_samples: int) -> list[np.ndarray]:
    """:func:`synthesize` of several transfer functions, each response in its own array.

    The same numbers as :func:`synthesize` of the transfer functions side by side, column
    for column (each column is its own inverse FFT, or the columns of one direct sum); each
    part is written C-contiguous in place (no copy to take a part out of the whole), the
    form the integrator's forcing takes.

    Parameters
    ----------
    components : WaveComponents
    transfers : sequence of numpy.ndarray
        Complex transfer functions, each shape (n, n_out_k).
    dt : float
        Sample step [s].
    n_samples : int
        Samples from ``t = 0``.

    Returns
    -------
    list of numpy.ndarray
        Per transfer function, shape (n_samples, n_out_k), C-contiguous.
    """
    hs = [np.asarray(h, dtype=complex) for h in transfers]
    weight = (components.amplitude * np.exp(1j * components.phase))[:, None]
    if components.on_grid:
        n_fft_f = 2 * math.pi / (components.d_omega * dt)
        n_fft = int(round(n_fft_f))
        index = np.rint(components.omega / components.d_omega).astype(int)
        if abs(n_fft - n_fft_f) < 1e-6 * n_fft_f and index.max() < n_fft // 2:
            parts = []
            for h in hs:
                spec = np.zeros((n_fft // 2 + 1, h.shape[1]), dtype=complex)
                spec[index] = h * weight
                out = np.empty((max(n_samples, n_fft), h.shape[1]))
                base = out[:n_fft]
                np.fft.irfft(spec, n=n_fft, axis=0, out=base)
                base *= n_fft / 2.0
                for i0 in range(n_fft, n_samples, n_fft):  # the record repeats every n_fft samples
                    out[i0 : i0 + n_fft] = base[: n_samples - i0]
                parts.append(out[:n_samples])
            return parts
    coef = np.concatenate(hs, axis=1) * weight
    t = np.arange(n_samples) * dt
    whole = np.zeros((n_samples, coef.shape[1]))
    for i0 in range(0, n_samples, 4096):
        e = np.exp(1j * np.outer(t[i0 : i0 + 4096], components.omega))
        whole[i0 : i0 + 4096] = (e @ coef).real
    edges = np.cumsum([0] + [h.shape[1] for h in hs])
    return [np.ascontiguousarray(whole[:, a:b]) for a, b in zip(edges[:-1], edges[1:])]


def half_cosine_ramp(t: np.ndarray, ramp_duration: float) -> np.ndarray:
    """Half-cosine ramp ``0.5 (1 - cos(pi t / T_r))`` up to ``T_r``, 1 after [-]."""
    t = np.asarray(t, dtype=float)
    if ramp_duration <= 0:
        return np.ones_like(t)
    return np.where(t < ramp_duration, 0.5 * (1.0 - np.cos(np.pi * np.clip(t, 0, None) / ramp_duration)), 1.0)


@dataclass(frozen=True)
class WaveRecord:
    """A free-surface record at the floater axis, sampled uniformly from ``t = 0``.

    Drives the model through the excitation impulse response (model.md section 3b).

    Attributes
    ----------
    dt : float
        Sample step [s].
    eta : numpy.ndarray
        Elevation, shape (n,) [m].
    source : str
        Where it came from.
    """

    dt: float
    eta: np.ndarray
    source: str = ""

    @property
    def duration(self) -> float:
        """Record length [s]."""
        return (len(self.eta) - 1) * self.dt

    def sample(self, dt: float, n_samples: int) -> np.ndarray:
        """Elevation linearly interpolated on ``t_j = j dt`` (zero past the end), shape (n_samples,) [m]."""
        t = np.arange(n_samples) * dt
        return np.interp(t, np.arange(len(self.eta)) * self.dt, self.eta, right=0.0)


#: Largest free-surface elevation a measured record may hold [m] (far above any measured crest).
MAX_ELEVATION = 100.0


def read_wave_record(path, *, units: str = "m") -> WaveRecord:
    """Read a measured free-surface record (CSV or NetCDF).

    CSV: two columns ``time`` [s] and ``eta`` (header row; ``#`` comments allowed).
    NetCDF: a variable ``eta`` over coordinate ``time``; its ``units`` attribute, if
    present, must be ``m`` (or ``mm``/``cm``, converted). The time step must be uniform
    (within 1e-6 relative) and start anywhere (shifted to 0).

    Raises
    ------
    moorfat.errors.InputError
        Naming the file and what is wrong.
    """
    from pathlib import Path

    from ..errors import InputError

    path = Path(path)
    scale = {"m": 1.0, "cm": 0.01, "mm": 0.001}
    if not path.is_file():
        raise InputError("wave record not found", source=str(path))
    if path.suffix.lower() in (".nc", ".nc4", ".netcdf"):
        import xarray as xr

        try:
            ds = xr.open_dataset(path)
        except (OSError, ValueError) as exc:
            raise InputError(f"not a readable NetCDF file ({type(exc).__name__})", source=str(path),
                             rule="syntax") from None
        with ds:
            if "eta" not in ds or ds["eta"].ndim != 1:
                raise InputError("NetCDF wave record needs a 1-D variable 'eta' over time", source=str(path),
                                 key="eta", rule="missing")
            unit = ds["eta"].attrs.get("units", units)
            try:
                t = np.asarray(ds["eta"][ds["eta"].dims[0]].values, dtype=float)
                eta = np.asarray(ds["eta"].values, dtype=float)
            except (TypeError, ValueError):
                raise InputError("time and eta must be numbers", source=str(path), key="eta", rule="type") from None
    else:
        import pandas as pd

        try:
            df = pd.read_csv(path, comment="#")
        except (ValueError, UnicodeDecodeError, pd.errors.ParserError) as exc:
            raise InputError(f"not a readable CSV file ({' '.join(str(exc).split())[:80]})", source=str(path),
                             rule="syntax") from None
        if df.shape[1] < 2:
            raise InputError("CSV wave record needs two columns: time [s], eta [m]", source=str(path), rule="missing")
        cols = [pd.to_numeric(df.iloc[:, j], errors="coerce") for j in (0, 1)]
        for j, (col, name) in enumerate(zip(cols, ("time", "eta"))):
            bad = np.nonzero(col.isna().to_numpy() & df.iloc[:, j].notna().to_numpy())[0]
            if len(bad):
                raise InputError(f"{name} must be a number", source=str(path), key=f"row {int(bad[0]) + 2}",
                                 value=str(df.iloc[int(bad[0]), j]), rule="type")
        t, eta = cols[0].to_numpy(float), cols[1].to_numpy(float)
        unit = units
    if unit not in scale:
        raise InputError(f"eta units must be one of {', '.join(scale)}", source=str(path), key="eta.units", value=unit)
    if len(t) < 3 or not (np.all(np.isfinite(t)) and np.all(np.isfinite(eta))):
        raise InputError("record must have >= 3 finite samples", source=str(path))
    eta = eta * scale[unit]
    if np.max(np.abs(eta)) > MAX_ELEVATION:
        i = int(np.argmax(np.abs(eta)))
        raise InputError(f"elevation beyond +-{MAX_ELEVATION:g} m (wrong units?)", source=str(path),
                         key=f"eta[{i}]", value=float(eta[i]), rule="range")
    steps = np.diff(t)
    dt = float(np.mean(steps))
    if dt <= 0 or np.max(np.abs(steps - dt)) > 1e-6 * dt:
        i = int(np.argmax(np.abs(steps - dt)))
        raise InputError(f"time step must be uniform and positive (mean {dt:.6g} s)", source=str(path),
                         key=f"time[{i + 1}]", value=float(t[i + 1]))
    return WaveRecord(dt=dt, eta=eta, source=str(path))


def excitation_impulse_response(omega: np.ndarray, force: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Non-causal excitation impulse response (model.md section 3b).

    ``f(tau) = (1/pi) int_0^inf [Re F(w) cos(w tau) - Im F(w) sin(w tau)] dw`` so that
    ``F_ex(t) = int f(tau) eta(t - tau) dtau`` (exp(+i w t) convention).

    Parameters
    ----------
    omega : numpy.ndarray
        Shape (n_omega,) [rad/s].
    force : numpy.ndarray
        Complex excitation per unit amplitude, shape (n_omega,) [N/m].
    tau : numpy.ndarray
        Lags, shape (n_tau,) [s].

    Returns
    -------
    numpy.ndarray
        Shape (n_tau,) [N/(m s)].
    """
    w = np.concatenate([[0.0], omega]) if omega[0] > 0 else omega
    f = np.concatenate([[force[0].real], force]) if omega[0] > 0 else force
    wt = np.outer(tau, w)
    return np.trapezoid(f.real * np.cos(wt) - f.imag * np.sin(wt), w, axis=1) / np.pi
