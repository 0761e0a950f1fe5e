"""The assembly of a record: its numerical settings and the model checks, the parameter
vector of the compiled integrator (device, operating point, contact laws, line compliance),
and its forcing (the excitation synthesis, the ramp, slow drift, the latching schedule).

:func:`moorfat.sim.simulation.simulate` (the spring line) and
:func:`moorfat.sim.moordyn.simulate_moordyn` (the MoorDyn line) both build their records
from these; :mod:`moorfat.sim.record_output` turns the integrator's arrays into the
record's dataset and summary.
"""

from __future__ import annotations

import functools
import logging
import math
from dataclasses import dataclass

import numpy as np

from ..hydro.radiation import HydroModel
from ..model.statics import OperatingPoint
from ..waves.synthesis import WaveComponents, WaveRecord, excitation_impulse_response, half_cosine_ramp, synthesize_parts

logger = logging.getLogger(__name__)

RADIATION_METHODS = ("state_space", "convolution")

#: Sub-step of the damper end stop while engaged, as ``lambda h`` with ``lambda = (C_stop +
#: C_pto) / m_eff`` its decay rate: ``lambda h = 1 / DAMPER_STOP_RATE = 0.5`` (RK4's
#: amplification factor 0.6068 against exp(-0.5) = 0.6065, 5e-4 per sub-step; the crossing
#: itself is located, so the spike's peak does not depend on it). Against sub-steps four
#: times finer, 18 contact-heavy campaign-2 records (5-78 % of the time at a stop, peaks
#: up to 193 MN) change by at most 3e-4 in peak tension, 7e-4 in rainflow damage and 1e-5
#: in energy; at ``lambda h = 1`` the damage changes by up to 13 %.
DAMPER_STOP_RATE = 2.0
#: Sub-step of an elastic tether's translator mode away from contacts, as ``lambda h`` with
#: ``lambda = (EA/L + K) / C``: the mode itself is integrated exactly (ETD-RK4 on the tether's
#: stretch, :func:`moorfat.sim.dynamics.etd_step`), the bound is for the accuracy of its
#: coupling to the floater's RK4 stages. Against RK4 with sub-steps 8 times finer (lambda h
#: <= 0.094), case-study-2 records (C 2e5-1e6 N s/m, Hm0 2.75 m, 300 s): mean PTO power
#: within 6e-4 at lambda h = 3, 2e-3 at 3.9 and 1e-2 at 7.7 (C = 2e5, one step of 0.1 s);
#: the largest tension within 4e-4 and the rainflow damage (m = 3) within 1.4e-3 in all.
ETD_LAMBDA_H = 3.0
#: Intervals per period of the floater on an elastic tether's spring (``sqrt(EA/L / m_eff)``) away
#: from contacts, for RK4's accuracy on that mode; the tension peaks between the intervals come
#: from the dense output (:func:`moorfat.sim.history.dense_point`), not from the sampling.
LINE_SAMPLES = 16.0

#: Output variables of a record: name -> (units, long name).
OUTPUT_VARIABLES = {
    "eta": ("m", "free-surface elevation at the floater axis (unramped)"),
    "surge": ("m", "surge displacement of the floater from rest"),
    "heave": ("m", "heave displacement of the floater from rest"),
    "stroke": ("m", "PTO stroke (translator position) from rest; equals the line elongation while taut"),
    "tension_fairlead": ("N", "tether tension at the floater"),
    "tension_pto": ("N", "line tension after the PTO, at the seabed unit (load-cell point)"),
    "pto_power": ("W", "instantaneous absorbed (hydrodynamic) PTO power; 0 while a stop is engaged or the PTO locked"),
    "effective_power": ("W", "delivered power min(loss_factor * pto_power, rated_power)"),
    "end_stop_force": ("N", "end-stop force on the translator (adds to the tension)"),
    "line_state": ("1", "0 taut, +1/-1 upper/lower stop engaged, 2 slack (+ stop flag)"),
}


from ..errors import InputError, Problem  # noqa: E402


@dataclass(frozen=True)
class SimulationSettings:
    """Numerical settings of one time-domain record.

    Parameters
    ----------
    duration : float
        Simulated time [s].
    dt : float
        RK4 time step [s].
    ramp_duration : float or None
        Half-cosine ramp of the wave forcing [s]; ``None`` = four peak periods.
    output_step : float or None
        Step of the stored time series [s] (a multiple of ``dt``); ``None`` = ``dt``.
    summary_start : float or None
        Time from which summary statistics are taken [s]; ``None`` = end of the ramp.
    initial_surge, initial_heave : float
        Initial displacements from rest for free-decay runs [m].
    radiation : str
        ``"state_space"`` (default) or ``"convolution"``.
    max_events : int
        Capacity of the snatch-event table (events beyond it are counted, not stored).
    """

    duration: float = 1800.0
    dt: float = 0.1
    ramp_duration: float | None = None
    output_step: float | None = None
    summary_start: float | None = None
    initial_surge: float = 0.0
    initial_heave: float = 0.0
    radiation: str = "state_space"
    max_events: int = 20000

    def __post_init__(self) -> None:
        # what the record's time grid needs to exist; the ranges are the schema's
        if not (self.duration > 0 and math.isfinite(self.duration)):
            raise InputError("must be a positive finite time [s]", key="simulation.duration", value=self.duration,
                             rule="range")
        if not (self.dt > 0 and self.dt <= self.duration):
            raise InputError("must be a positive time step [s] no longer than the duration", key="simulation.dt",
                             value=self.dt, rule="range")
        if self.radiation not in RADIATION_METHODS:
            raise InputError(f"allowed: {', '.join(RADIATION_METHODS)}", key="simulation.radiation",
                             value=self.radiation, rule="choice")
        if self.output_step is not None:
            ratio = self.output_step / self.dt
            if self.output_step <= 0 or abs(ratio - round(ratio)) > 1e-9 * max(ratio, 1):
                raise InputError(f"must be a positive multiple of dt = {self.dt}", key="simulation.output_step",
                                 value=self.output_step, rule="range")

    @property
    def n_steps(self) -> int:
        """Number of time steps."""
        return int(round(self.duration / self.dt))


def model_problems(point: OperatingPoint, settings: SimulationSettings, *, source: str | None = None
                   ) -> list[Problem]:
    """Model combinations the integrators do not support (the rules, written once).

    ``elastic-tether-damping``: an elastic tether needs ``pto_damping > 0`` (the
    translator is massless); ``convolution-contact``: the convolution reference has
    neither end stops nor latching. :func:`simulate` refuses them;
    :func:`moorfat.inputs.validation.check_record` reports them before a run.
    """
    device = point.device
    out = []
    if device.tether_ea is not None and device.pto_damping <= 0:
        out.append(Problem("an elastic tether needs pto_damping > 0 (the translator is massless)",
                           "device.pto_damping", device.pto_damping, "elastic-tether-damping", source))
    if settings.radiation == "convolution" and (device.end_stop_law != "none" or device.control != "none"):
        out.append(Problem("the convolution reference supports neither end stops nor latching: use state_space",
                           "simulation.radiation", settings.radiation, "convolution-contact", source))
    return out


# ----------------------------------------------------------------------- assembly
def _state_space_arrays(hydro: HydroModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    sx, sz = hydro.state_space
    nsx, nsz = sx.order, sz.order
    a = np.zeros((nsx + nsz, nsx + nsz))
    a[:nsx, :nsx] = sx.a
    a[nsx:, nsx:] = sz.a
    return a, np.concatenate([sx.b, sz.b]), np.concatenate([sx.c, sz.c]), nsx


@functools.lru_cache(maxsize=64)
def _cached_hydrostatic_table(floater, h_lo: float, h_hi: float) -> tuple[np.ndarray, np.ndarray]:
    return floater.hydrostatic_table(h_lo, h_hi, 4001)


def _hydrostatic_table(floater, h_lo: float, h_hi: float) -> tuple[np.ndarray, np.ndarray]:
    """``floater.hydrostatic_table(h_lo, h_hi, 4001)``, memoised per floater and range.

    Tabulating costs 4001 Python calls (about 8 ms, a third of a 30-minute sphere record);
    batch runs repeat it for every record of the same geometry. Returns fresh copies, so
    the values are identical to an uncached call and callers may not alter the cache.
    """
    h, vol = _cached_hydrostatic_table(floater, float(h_lo), float(h_hi))
    return h.copy(), vol.copy()


def _parameters(point: OperatingPoint, hydro: HydroModel, settings: SimulationSettings, summary_from: int):
    """The integrator's parameter vector of an operating point and the hull's hydrostatic table.

    Parameters
    ----------
    point : OperatingPoint
        The device in its water: mass, equilibrium immersion ``h0``, pretension, tether
        length, depth, ``rho g`` and the stops placed against the static position.
    hydro : HydroModel
    settings : SimulationSettings
    summary_from : int
        First step of the summary window.

    Returns
    -------
    p : numpy.ndarray
        Shape (``integrator.N_PARAMS``,).
    vol : numpy.ndarray
        Submerged volume on the table's uniform immersion grid [m^3], shape (4001,).
    """
    from . import integrator  # numba: imported when a record is simulated, not with the settings
    device = point.device
    fl = device.floater
    h0 = point.immersion
    span = max(fl.z_top - fl.z_bottom, 1.0)
    h_lo, h_hi = fl.z_bottom - 0.05 * span, fl.z_top + 0.05 * span
    h, vol = _hydrostatic_table(fl, h_lo, h_hi)
    p = np.zeros(integrator.N_PARAMS)
    m = point.mass
    p[integrator.P_MX] = m + hydro.added_mass_inf[0]
    p[integrator.P_MZ] = m + hydro.added_mass_inf[1]
    p[integrator.P_K] = device.spring_stiffness
    p[integrator.P_C] = device.pto_damping
    p[integrator.P_N] = device.pto_exponent
    p[integrator.P_FP] = point.pretension
    p[integrator.P_L] = point.tether_length
    p[integrator.P_TETHER] = 1.0 if device.tether_model == "decoupled" else 0.0
    p[integrator.P_HYD] = 0.0 if device.hydrostatics == "nonlinear" else 1.0
    p[integrator.P_RHOG] = point.rho * point.g
    p[integrator.P_V0] = fl.submerged_volume(h0)
    p[integrator.P_SLIN] = point.hydrostatic_stiffness
    p[integrator.P_H0] = h0
    p[integrator.P_HLO] = h[0]
    p[integrator.P_DH] = h[1] - h[0]
    p[integrator.P_ZMAX] = point.water_depth
    p[integrator.P_SUM_FROM] = summary_from
    p[integrator.P_DX] = hydro.state_space[0].d
    p[integrator.P_DZ] = hydro.state_space[1].d
    _contact_parameters(p, point, settings)
    return p, vol


def _contact_parameters(p: np.ndarray, point: OperatingPoint, settings: SimulationSettings) -> None:
    """End stops (placed against the point's static position), locks, losses and the sub-step that resolves them."""
    from . import integrator
    device = point.device
    law = {"none": 0.0, "damper": 1.0, "spring_damper": 2.0, "progressive": 3.0}[device.end_stop_law]
    lo, up = point.stroke_limits
    m_eff = p[integrator.P_MZ]
    k_c = device.contact_stiffness
    c_c = 2.0 * device.contact_damping_ratio * math.sqrt(k_c * m_eff)
    if law == 3.0:
        # the progressive stop: its table in the parameter vector; k_c its stiffest (last) slope
        table = device.stop_table
        n = len(table.compression)
        p[integrator.P_STOP_N] = n
        p[integrator.P_STOP_TABLE:integrator.P_STOP_TABLE + n] = table.compression
        p[integrator.P_STOP_TABLE + integrator.STOP_TABLE_ROWS:integrator.P_STOP_TABLE + integrator.STOP_TABLE_ROWS
          + n] = table.force
        k_c = table.final_stiffness
        c_c = table.damping if device.end_stop_table_damping is None else float(device.end_stop_table_damping)
    ea = device.tether_ea
    k_t = ea / point.tether_length if ea is not None else 0.0
    p[integrator.P_STOP_LAW] = law
    p[integrator.P_Q_UP] = up if math.isfinite(up) else 1e300
    p[integrator.P_Q_LO] = lo if math.isfinite(lo) else -1e300
    p[integrator.P_C_STOP] = device.end_stop_damping
    p[integrator.P_K_CONTACT] = k_c
    p[integrator.P_C_CONTACT] = c_c
    # sub-step: RK4 with lambda h <= 0.25 for the stiffest damping and >= 40 steps per contact period
    rates = [settings.dt ** -1]
    if law == 1.0:
        # the damper law switches a 100 MN-scale force on and off at the stop position; the
        # integrator locates each crossing and holds the contact state between them, so the
        # sub-step only has to follow the engaged motion (time constant m / (C_stop + C_pto))
        rates.append(DAMPER_STOP_RATE * (device.end_stop_damping + device.pto_damping) / m_eff)
    if law >= 2.0:
        rates.append(40.0 * math.sqrt(k_c / m_eff) / (2 * math.pi))
        rates.append(4.0 * (c_c + device.pto_damping) / m_eff)
    p[integrator.P_DT_LINE] = settings.dt
    if k_t > 0.0:
        # elastic tether: the massless translator relaxes with rate lam = (EA/L + K [+ k_c]) / C
        # (C > 0: model_problems); near contacts RK4 sub-steps follow it (lam h <= 1/4)
        lam = (k_t + device.spring_stiffness) / device.pto_damping
        rates.append(4.0 * lam)
        line_rate = rates[-1]
        if device.pto_exponent == 1.0 and law != 1.0:
            # away from contacts the integrator takes that mode exactly (ETD-RK4 on the stroke,
            # moorfat.sim.dynamics.etd_step): sub-steps only for accuracy, lam h <= ETD_LAMBDA_H,
            # and LINE_SAMPLES intervals per period of the floater on the tether's spring
            line_rate = max(lam / ETD_LAMBDA_H, LINE_SAMPLES * math.sqrt(k_t / m_eff) / (2 * math.pi))
            p[integrator.P_LINE_EXACT] = 1.0
            if law >= 2.0:
                # at a spring or progressive stop too (taut): ETD-RK4 sub-steps with the mode's rate
                # there, (EA/L + K + k_stop) / (C + c_stop), lam h <= ETD_LAMBDA_H at the stiffest
                # slope, 40 per period of the contact and the contact damping's rate as RK4's
                stop_rates = [line_rate, 40.0 * math.sqrt(k_c / m_eff) / (2 * math.pi),
                              4.0 * (c_c + device.pto_damping) / m_eff,
                              (k_t + device.spring_stiffness + k_c) / (device.pto_damping + c_c) / ETD_LAMBDA_H]
                p[integrator.P_DT_STOP] = 1.0 / max(settings.dt ** -1, *stop_rates)
        p[integrator.P_DT_LINE] = 1.0 / max(settings.dt ** -1, line_rate)
        if law >= 2.0:
            rates.append(4.0 * (k_t + device.spring_stiffness + k_c) / (device.pto_damping + c_c))
    lock_mode = 0.0
    if device.control == "latching":
        lock_mode = 1.0 if device.lock_model == "damper" else 2.0
        if lock_mode == 1.0:
            rates.append(4.0 * (device.lock_damping + device.pto_damping) / m_eff)
    p[integrator.P_DT_FINE] = 1.0 / max(rates)
    p[integrator.P_LOCK_MODE] = lock_mode
    p[integrator.P_C_LOCK] = device.lock_damping if lock_mode == 1.0 else 0.0
    p[integrator.P_LOSS] = device.loss_factor
    p[integrator.P_RATED] = device.rated_power if math.isfinite(device.rated_power) else 1e300
    p[integrator.P_EVENT_AFTER] = 2.0
    bottom = lo - device.end_stop_height if math.isfinite(lo) and device.end_stop_height > 0 else -1e300
    p[integrator.P_Q_BOTTOM] = bottom
    p[integrator.P_KT] = k_t


def _ramp_duration(waves, settings: SimulationSettings) -> float:
    if settings.ramp_duration is not None:
        return float(settings.ramp_duration)
    if isinstance(waves, WaveRecord):
        return float(min(40.0, 0.5 * settings.duration))
    if waves is None or len(waves.omega) == 0:
        return 0.0
    peak = waves.omega[np.argmax(waves.amplitude)]
    return float(min(4.0 * 2 * math.pi / peak, 0.5 * settings.duration))


def record_excitation(
    hydro: HydroModel, record: WaveRecord, *, dt: float, n_samples: int, ramp_duration: float, horizon: float = 60.0
) -> tuple[np.ndarray, np.ndarray]:
    """Excitation of a measured record by the non-causal impulse response (model.md 3b).

    ``F_ex(t) = int_{-H}^{H} f(tau) eta(t - tau) dtau`` by FFT convolution, with the record
    resampled to ``dt``; the elevation is taken as zero outside the record. The impulse
    response is integrated on a 0.002 rad/s grid (the BEM excitation interpolated) so that
    it does not alias within the +-60 s horizon (integrated on the 0.05 rad/s BEM grid it
    repeats every 126 s, which left 10 % RMS error in the heave force of the sphere;
    on the fine grid the error against the "direct" synthesis is 0.03 %).

    Returns
    -------
    force : numpy.ndarray
        Shape (n_samples, 2) [N], ramped.
    eta : numpy.ndarray
        Shape (n_samples,) [m].
    """
    from scipy.signal import fftconvolve

    eta = record.sample(dt, n_samples)
    tau = np.arange(-int(round(horizon / dt)), int(round(horizon / dt)) + 1) * dt
    force = np.empty((n_samples, 2))
    omega = np.arange(0.002, hydro.omega[-1] + 1e-9, 0.002)
    fine = hydro.excitation_at(omega)
    for j in range(2):
        f = excitation_impulse_response(omega, fine[:, j], tau)
        force[:, j] = fftconvolve(eta, f, mode="same") * dt
    ramp = half_cosine_ramp(np.arange(n_samples) * dt, ramp_duration)
    return force * ramp[:, None], eta


def excitation_series(
    hydro: HydroModel, waves: WaveComponents | None, *, dt: float, n_samples: int, ramp_duration: float
) -> tuple[np.ndarray, np.ndarray]:
    """Ramped excitation force and the free surface on a uniform grid.

    Parameters
    ----------
    hydro : HydroModel
    waves : WaveComponents or None
        ``None`` = calm water.
    dt : float
        Sample step [s] (half the RK4 step for the integrator).
    n_samples : int
        Number of samples from ``t = 0``.
    ramp_duration : float
        Half-cosine ramp [s].

    Returns
    -------
    force : numpy.ndarray
        Shape (n_samples, 2) [N]: surge, heave ("direct" excitation, model.md 3a).
    eta : numpy.ndarray
        Shape (n_samples,) [m], not ramped.
    """
    if isinstance(waves, WaveRecord):
        return record_excitation(hydro, waves, dt=dt, n_samples=n_samples, ramp_duration=ramp_duration)
    if waves is None or len(waves.omega) == 0:
        return np.zeros((n_samples, 2)), np.zeros(n_samples)
    # the force (C-contiguous, as the integrator reads it) and the free surface, each in its own array
    force, eta = synthesize_parts(waves, [hydro.excitation_at(waves.omega), np.ones((len(waves.omega), 1))], dt=dt,
                                  n_samples=n_samples)
    # the ramp is 1 after ramp_duration: only the samples inside it are multiplied (x 1.0
    # is exact, so the force is the one of multiplying them all)
    t = np.arange(n_samples) * dt
    n_ramp = int(np.searchsorted(t, ramp_duration, side="left")) if ramp_duration > 0 else 0
    force[:n_ramp] *= half_cosine_ramp(t[:n_ramp], ramp_duration)[:, None]
    return force, eta[:, 0]


def record_forcing(point: OperatingPoint, hydro: HydroModel, waves, settings: SimulationSettings):
    """The forcing of one record on the RK4 half-step grid, as :func:`simulate` uses it.

    Parameters
    ----------
    point, hydro, waves, settings : as :func:`simulate`

    Returns
    -------
    fex : numpy.ndarray
        Ramped excitation (plus the slow-drift surge force if the device has it), shape
        (2 n_steps + 1, 2) [N], sampled every ``dt / 2`` from ``t = 0``.
    eta_half : numpy.ndarray
        Free surface at the floater axis on the same grid, shape (2 n_steps + 1,) [m].
    ramp : float
        Ramp duration [s].
    summary_from : int
        First step of the summary window.
    lock : numpy.ndarray
        Latching lock per step (0 free, 1 locked), shape (n_steps + 1,) (int8).
    """
    n_steps = settings.n_steps
    dt = settings.dt
    ramp = _ramp_duration(waves, settings)
    start_time = ramp if settings.summary_start is None else float(settings.summary_start)
    summary_from = min(int(round(start_time / dt)), n_steps)
    fex, eta_half = excitation_series(hydro, waves, dt=0.5 * dt, n_samples=2 * n_steps + 1, ramp_duration=ramp)
    device = point.device
    if device.slow_drift:
        from .drift import slow_drift_force

        drift = slow_drift_force(eta_half, 0.5 * dt, radius=device.floater.max_radius, rho=point.rho, g=point.g,
                                 coefficients=device.drift_coefficients)
        fex = fex.copy()
        fex[:, 0] += drift * half_cosine_ramp(np.arange(len(drift)) * 0.5 * dt, ramp)
    lock = np.zeros(n_steps + 1, dtype=np.int8)
    if device.control == "latching":
        from .control import latching_schedule

        lock = latching_schedule(eta_half[::2][: n_steps + 1], dt, threshold=device.latch_threshold)
        lock[: int(round(ramp / dt))] = 0
    return fex, eta_half, ramp, summary_from, lock
