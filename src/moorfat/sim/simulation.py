"""Time-domain simulation (Cummins equation) of the taut-moored point absorber.

Surge ``x`` and heave ``z`` of the floater (model.md sections 3-4)::

    (m + A11(inf)) x'' + mu_1(t) + phi_x = F_ex1(t)
    (m + A33(inf)) z'' + mu_3(t) + F_hs(z) + phi_z = F_ex3(t)

* radiation memory ``mu_j = int_0^t k_jj(t - tau) v_j(tau) dtau`` from the fitted state-space
  model of :mod:`moorfat.hydro.radiation` (default) or by direct convolution of the tabulated
  kernel (``radiation = "convolution"``, the reference the fit is checked against);
* excitation ``F_ex`` synthesised once per record by inverse FFT on the half-step grid the
  RK4 stages need (:func:`moorfat.waves.synthesize`), ramped up by a half cosine;
* hydrostatics ``F_hs = rho g (V0 - V_sub(h0 - z))`` from the floater's exact submerged
  volume (``hydrostatics = "nonlinear"``, tabulated) or ``rho g S z`` (``"linear"``);
* the tether: coupled geometry ``ell = sqrt(x^2 + (z + L)^2) - L``, line force
  ``f = K ell + C_pto |ell'|^n sign(ell')``, tension ``T = max(F_p + f, 0)``,
  ``phi_x = T x / (ell + L)``, ``phi_z = T (z + L) / (ell + L) - F_p``; or the study's
  decoupled linear form (``phi_z = K z + C_pto z'``, ``phi_x = F_p x / L``);
* the power unit's massless translator (PTO stroke ``s``): equal to ``ell`` while an
  inextensible line is taut, free (pulled back by the spring through the damper) while it
  is slack, or balanced against an elastic tether ``T = F_p + (EA / L)(ell - s)``; end
  stops (buffer contact or the study's damper) and latching locks act on it.

Classic fixed-step RK4, compiled with numba (the loop is scalar code over a handful of
states; see the documentation's performance page). The simulator takes the device at its operating point
(:class:`moorfat.model.statics.OperatingPoint`: mass, equilibrium immersion, pretension,
tether length and the stops placed against the translator's static position, in the
water of its level). Every run is a pure function of its inputs: the same operating
point, hydrodynamics, waves, settings and seed give bit-identical results.
"""

from __future__ import annotations

import logging

import numpy as np

from ..hydro.radiation import HydroModel
from ..model.statics import OperatingPoint
from ..waves.synthesis import WaveComponents

from ..errors import InputError, Problem, SimulationError, raise_problems  # noqa: F401  (SimulationError re-exported)
from .assembly import (  # noqa: F401  (re-exported: the assembly of a record lives in moorfat.sim.assembly)
    DAMPER_STOP_RATE, OUTPUT_VARIABLES, RADIATION_METHODS, SimulationSettings, _contact_parameters,
    _hydrostatic_table, _parameters, _ramp_duration, _state_space_arrays, excitation_series, model_problems,
    record_excitation, record_forcing,
)
from .record_output import (  # noqa: F401
    _extremes, _summary_from_stats, _turning_point_variables, record_dataset, record_output, summarize,
)
from .record_warnings import RIGID_CONTACT_WARNING, contact_warnings  # noqa: F401  (re-exported)

logger = logging.getLogger(__name__)


def simulate(
    point: OperatingPoint,
    hydro: HydroModel,
    waves: WaveComponents | None,
    settings: SimulationSettings = SimulationSettings(),
    *,
    dataset: bool = True,
):
    """Simulate one record.

    Parameters
    ----------
    point : OperatingPoint
        The device in its water (:func:`moorfat.model.statics.equilibrium`): the stops are
        placed against its static position.
    hydro : HydroModel
        Time-domain hydrodynamics for the point's geometry, immersion and depth.
    waves : WaveComponents, WaveRecord or None
        Wave components at the floater axis ("direct" excitation), a measured free-surface
        record (excitation impulse response), or ``None`` = calm water (or free decay with
        the initial offsets of ``settings``).
    settings : SimulationSettings
    dataset : bool
        ``False``: return the record's arrays (:class:`moorfat.sim.record_output.RecordArrays`,
        the same variables and attributes without the xarray dataset: what a study's worker
        reduces). The MoorDyn tether returns its dataset either way.

    Returns
    -------
    xarray.Dataset
        Variables of :data:`OUTPUT_VARIABLES` over ``time`` (n_out,) [s], SI units in
        attributes; ``attrs["summary"]`` holds the JSON summary of :func:`summarize`.

    Raises
    ------
    InputError
        A model combination the integrators do not support (:func:`model_problems`).
    SimulationError
        If the state becomes non-finite or runs away (names time and state).
    """
    from . import integrator  # numba: imported when a record is simulated

    if not isinstance(point, OperatingPoint):
        raise TypeError(f"simulate takes an OperatingPoint (moorfat.model.statics.equilibrium(device, environment)), "
                        f"not {type(point).__name__}")
    if point.device.tether_model == "moordyn":
        return _simulate_moordyn(point, hydro, waves, settings)
    raise_problems(model_problems(point, settings))
    n_steps = settings.n_steps
    dt = settings.dt
    out_every = int(round((settings.output_step or dt) / dt))
    fex, eta_half, ramp, summary_from, lock = record_forcing(point, hydro, waves, settings)
    ss_a, ss_b, ss_c, nsx = _state_space_arrays(hydro)
    p, vol = _parameters(point, hydro, settings, summary_from)
    y0 = np.zeros(5 + len(ss_b))
    y0[0] = settings.initial_surge
    y0[1] = settings.initial_heave
    if p[integrator.P_KT] > 0.0:
        # elastic tether: an initial offset starts with the line at its static tension (the
        # translator follows the offset; a calm-water release), as the MoorDyn tether does
        y0[4] = integrator.elongation(y0, p)[0]
    n_out = n_steps // out_every + 1
    out = np.zeros((n_out, integrator.N_OUT))
    stats = np.zeros(integrator.N_STATS)
    events = np.zeros((settings.max_events, integrator.N_EVENT_COLS))
    tp = np.empty((n_steps // 4 + 64, 2))  # grown by the integrator if a record needs more
    if settings.radiation == "state_space":
        status, tp, n_tp = integrator.integrate(n_steps, dt, fex, y0, p, ss_a, ss_b, ss_c, nsx, vol, out, out_every,
                                                stats, lock, events, tp)
    else:
        from .reference_integrator import integrate_convolution, kernel_on_grid

        kernel = kernel_on_grid(hydro, 0.5 * dt, n_steps)
        status, tp, n_tp = integrate_convolution(n_steps, dt, fex, y0[:4], p, kernel, vol, out, out_every,
                                                            stats, tp)
    if status >= 0:
        t_fail = status * dt
        raise SimulationError(
            f"integration failed at t = {t_fail:.3f} s (step {status}, dt = {dt} s): state surge = "
            f"{stats[integrator.S_FAIL]:.6g} m, heave = {stats[integrator.S_FAIL + 1]:.6g} m, surge velocity = "
            f"{stats[integrator.S_FAIL + 2]:.6g} m/s, heave velocity = {stats[integrator.S_FAIL + 3]:.6g} m/s; "
            "reduce dt or check the device"
        )
    time = np.arange(n_out) * out_every * dt
    data = {
        "eta": eta_half[:: 2 * out_every][:n_out],
        "surge": out[:, 0],
        "heave": out[:, 1],
        "stroke": out[:, 2],
        "tension_fairlead": out[:, 3],
        "tension_pto": out[:, 3].copy(),
        "pto_power": out[:, 4],
        "effective_power": out[:, 5],
        "end_stop_force": out[:, 6],
        "line_state": out[:, 7],
    }
    n_ev = min(int(stats[integrator.S_N_EVENTS]), settings.max_events)
    record = record_output(point, settings, time=time, data=data, events=events[:n_ev], turning=tp[:n_tp],
                           stats=stats, ramp=ramp, summary_start=summary_from * dt)
    record.attrs["tension_note"] = (
        "massless power unit and inextensible tether: tension after the PTO equals the fairlead tension"
    )
    return record.to_dataset() if dataset else record


def _simulate_moordyn(point: OperatingPoint, hydro: HydroModel, waves, settings: SimulationSettings):
    """``tether_model = "moordyn"``: the described tether as a MoorDyn line.

    :func:`moorfat.sim.moordyn.simulate_moordyn` with :func:`moorfat.lines.moordyn.moordyn_line`
    of the device's line and its ``translator_mass``.
    """
    from ..lines.moordyn import moordyn_available, moordyn_line

    device = point.device
    if not moordyn_available():
        raise InputError('tether_model = "moordyn" needs the optional MoorDyn package: pip install "moorfat[moordyn]"',
                         key="device.tether_model", value="moordyn", rule="optional-dependency")
    from .moordyn import simulate_moordyn

    line = moordyn_line(device.tether_line, ea=device.tether_ea, n_segments=device.tether_segments)
    ds = simulate_moordyn(point, hydro, waves, line, translator_mass=float(device.translator_mass), settings=settings)
    return ds
