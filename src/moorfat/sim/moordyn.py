"""The tether as a MoorDyn lumped-mass line, coupled to moorfat's floater and power unit.

The line of :mod:`moorfat.lines.moordyn` (MoorDyn [1]_: ``N`` segments, ``EA``, internal
damping, node masses with added mass, weight in water, drag) replaces moorfat's spring
line; its two end points are *coupled* points driven by moorfat:

* the top end is the fairlead of moorfat's floater (surge ``x`` and heave ``z`` of the
  Cummins model with its radiation state space, excitation and hydrostatics, exactly as
  :func:`moorfat.sim.simulation.simulate` assembles them; the floater's line force is the
  force MoorDyn reports at that point, in place of the spring line of
  :func:`moorfat.sim.dynamics.forces`);
* the bottom end is the power unit's translator, now with a mass ``m_t``: it moves along
  the chord from the unit's pivot to the fairlead (the stroke of moorfat's coupled
  geometry) under ``(m_t + m_end) s'' = F_line . e - T_b0 - (K s + f_PTO(s') + f_stop(s, s'))``
  with the spring, PTO damper and end stops of :func:`moorfat.sim.dynamics.line_resistance`;
  ``T_b0`` is the line's static tension at the unit, the preload that makes ``s = 0`` its
  rest position, and ``m_end`` the mass of the line's end node (MoorDyn moves end nodes
  with the coupled points, so their inertia belongs to the driver; likewise at the
  fairlead).

Coupling (explicit force exchange, a partitioned scheme): over each coupling step ``h``
the floater and the translator advance by one RK4 step with the line forces held at their
values at the step start; MoorDyn then advances its nodes over the same ``h`` with its
own internal step, moving both end points linearly from their old to their new positions,
and returns the end forces for the next step. The held force lags by up to one step: the
scheme is first order in ``h`` and needs ``h`` below the period of the stiffest coupled
mode, the translator on the line's end segment (``EA N / L``) and a stop buffer;
:func:`_auto_coupling_step` picks it, and the verification tests show the convergence.

The line's own dynamics matter when its axial wave travel time ``L / sqrt(EA / w)`` (``w``
the mass per length with the axial added mass; :func:`moorfat.lines.moordyn.travel_time`)
is not small against the rise time of a snatch. A stop contact rises in about a quarter
period of the floater on the series stiffness ``k_s`` of line and buffer,
``(pi / 2) sqrt(m_eff / k_s)`` (0.5 s for the realistic device; for the line as the only
spring the ratio of the two is ``sqrt(m_line / m_eff)``); a slack line snapping tight on
the power unit rises in the Maxwell time ``C_pto L / EA`` of the PTO damper on the line, or
a quarter period ``(pi / 2) sqrt(m_t L / EA)`` of the translator on it, hundredths of a
second, the order of a chain's travel time. :func:`moorfat.sim.line_reference.compare_with_spring_line` runs a device
both ways and reports these times with the differences.

References
----------
.. [1] Hall, M. and Goupee, A. (2015). Validation of a lumped-mass mooring line model
   with DeepCwind semisubmersible model test data. Ocean Engineering 104, 590-603.
"""

from __future__ import annotations

import logging
import math

import numba
import numpy as np

from .dynamics import P_C, P_C_CONTACT, P_FP, P_K, P_K_CONTACT, P_MX, P_MZ, P_N, P_Q_BOTTOM, P_STOP_LAW
from .dynamics import P_TETHER, P_KT, derivative, effective_power, line_resistance, pto_force
from ..errors import InputError, SimulationError
from .integrator import (N_EVENT_COLS, N_STATS, S_E_RAD, S_E_STOP, S_EFFECTIVE, S_ENERGY, S_ENGAGED_STEPS,
                         S_FAIL, S_HITS_LO, S_HITS_UP, S_MAX, S_MAX_ENTRY, S_MIN, S_N, S_N_EVENTS, S_SLACK_EVENTS,
                         S_SLACK_STEPS, S_SPAN, S_SUM, S_SUM2, S_W_EXC, _quad, open_event,
                         update_extremes)
from ..lines.moordyn import LineModel, MoorDynLine, line_statics, travel_time

logger = logging.getLogger(__name__)

__all__ = ["simulate_moordyn"]

#: Snatch-peak window after an event ends [s] (as the integrator's ``P_EVENT_AFTER``).
EVENT_AFTER = 2.0


# ------------------------------------------------------------------ the coupled record
# geometry / translator slots of ``geo``
G_L, G_TB0, G_MT, G_L0, G_ZF0, G_ZMAX = range(6)


@numba.njit(cache=True, error_model="numpy")
def _rates(y, fx, fz, f, p, p_free, geo, ss_a, ss_b, ss_c, nsx, vol, dy, extra):
    """Derivative of ``y = (x, z, x', z', s, radiation..., s')`` with the line forces ``f`` held.

    Returns ``(power, stop force, engaged, dissipated power)``: absorbed PTO power [W] (0
    while a stop is engaged), end-stop force [N], engaged stop (+1/-1/0) and the power of
    the unit's damping not counted as PTO power [W].
    """
    n = y.shape[0] - 1
    derivative(y[:n], fx, fz, 0, 0, 0, p_free, ss_a, ss_b, ss_c, nsx, vol, dy[:n], extra)
    dy[2] += f[3] / p_free[P_MX]
    dy[3] += (f[5] + p[P_FP]) / p_free[P_MZ]
    dzl = y[1] + geo[G_L]
    lp = math.sqrt(y[0] * y[0] + dzl * dzl)
    axial = (f[0] * y[0] + f[2] * dzl) / lp
    s = y[4]
    v = y[n]
    f_unit, fstop, engaged = line_resistance(p, s, v, 0, 0)
    a = (axial - geo[G_TB0] - f_unit) / geo[G_MT]
    if s <= p[P_Q_BOTTOM] and v <= 0.0 and a < 0.0:
        a = 0.0  # resting on the fully compressed lower stop
        v = 0.0
    dy[4] = v
    dy[n] = a
    fp = pto_force(p, v)
    power = fp * v if engaged == 0 else 0.0
    return power, fstop, engaged, (fp + fstop) * v - power


@numba.njit(cache=True, error_model="numpy")
def _ends(y, geo, out, k):
    """End-point positions (bottom, then top; ``x, y, z`` each) into ``out[k:k + 6]`` [m]."""
    dzl = y[1] + geo[G_L]
    lp = math.sqrt(y[0] * y[0] + dzl * dzl)
    s = y[4]
    out[k] = s * y[0] / lp
    out[k + 1] = 0.0
    out[k + 2] = geo[G_ZF0] - geo[G_L] + s * dzl / lp
    out[k + 3] = y[0]
    out[k + 4] = 0.0
    out[k + 5] = geo[G_ZF0] + y[1]


@numba.njit(cache=True, error_model="numpy")
def _push3(buf, n, t, a, b):
    if n > 0 and buf[n - 1, 0] == t:
        return buf, n
    if n >= buf.shape[0]:
        grown = np.empty((2 * buf.shape[0] + 64, 3))
        grown[:n] = buf[:n]
        buf = grown
    buf[n, 0] = t
    buf[n, 1] = a
    buf[n, 2] = b
    return buf, n + 1


@numba.njit(cache=True, error_model="numpy")
def _track2(buf, n, state, t, a, b, force):
    """Joint turning points of two histories fed one point at a time (time, a, b).

    A point is stored when the next different value of ``a`` or ``b`` shows it was a local
    maximum or minimum of either (then both values at that time are stored); ``force``
    stores the point whatever it is. ``state`` = (started, dir_a, dir_b, t, a, b) of the
    previous point.
    """
    if state[0] != 0.0:
        da = 0.0 if a == state[4] else (1.0 if a > state[4] else -1.0)
        db = 0.0 if b == state[5] else (1.0 if b > state[5] else -1.0)
        if (da != 0.0 and state[1] != 0.0 and da != state[1]) or (db != 0.0 and state[2] != 0.0 and db != state[2]):
            buf, n = _push3(buf, n, state[3], state[4], state[5])
        if da != 0.0:
            state[1] = da
        if db != 0.0:
            state[2] = db
    state[0] = 1.0
    state[3] = t
    state[4] = a
    state[5] = b
    if force:
        buf, n = _push3(buf, n, t, a, b)
    return buf, n


@numba.njit(cache=True, error_model="numpy")
def _coupled_step(k, k_from, h, y, f, fex, j, u0, u1, p, p_free, geo, ss_a, ss_b, ss_c, nsx, vol, dy, tmp, acc,
                  extra, kin, stats, events, ev_open, tp, n_tp, tp_state, out, k_out, last):
    """Record the history point at the start of coupling step ``k`` and advance ``y`` one RK4 step.

    The line forces ``f`` (shape (6,), bottom then top [N]) are held over the step. ``kin``
    receives the end points at the step start and their mean velocities over it (shape
    (12,)), the motion MoorDyn is to follow. ``out[k_out]`` is filled when ``k_out >= 0``.
    ``ev_open`` = (open stop event, open slack event, previous engaged, previous slack,
    first active event). Returns ``(status, tp, n_tp)``: status 0, 1 if the state went
    non-finite or ran away, 2 if MoorDyn's forces did.
    """
    n = y.shape[0]
    nr = n - 1
    t = k * h
    for i in range(6):
        if not math.isfinite(f[i]):
            return 2, tp, n_tp
    fx0 = _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u0)
    fz0 = _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u0)
    power, fstop, engaged, diss = _rates(y, fx0, fz0, f, p, p_free, geo, ss_a, ss_b, ss_c, nsx, vol, dy, extra)
    t_top = math.sqrt(f[3] * f[3] + f[4] * f[4] + f[5] * f[5])
    t_bot = math.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2])
    dzl = y[1] + geo[G_L]
    chord = math.sqrt(y[0] * y[0] + dzl * dzl) - y[4]
    slack = 1 if chord < geo[G_L0] else 0
    if k_out >= 0:
        out[k_out, 0] = y[0]
        out[k_out, 1] = y[1]
        out[k_out, 2] = y[4]
        out[k_out, 3] = t_top
        out[k_out, 4] = power
        out[k_out, 5] = effective_power(p, power)
        out[k_out, 6] = fstop
        out[k_out, 7] = engaged + 2.0 * slack
        out[k_out, 8] = t_bot
    tp, n_tp = _track2(tp, n_tp, tp_state, t, t_top, t_bot, k == 0 or k == k_from or last)
    inside = k >= k_from
    if inside:
        update_extremes(stats, t, t_top)
    # events: stop engagement and slack episodes (the integrator's table layout)
    if engaged != ev_open[2]:
        if ev_open[0] >= 0 and ev_open[0] < events.shape[0]:
            events[int(ev_open[0]), 2] = t
        ev_open[0] = -1.0
        if engaged != 0 and inside:
            if engaged > 0:
                stats[S_HITS_UP] += 1.0
            else:
                stats[S_HITS_LO] += 1.0
            entry = geo[G_TB0] + p[P_K] * y[4] + pto_force(p, y[nr])
            entry = entry if entry > 0.0 else 0.0
            if engaged > 0 and entry > stats[S_MAX_ENTRY]:
                stats[S_MAX_ENTRY] = entry
            ev_open[0] = open_event(events, stats, float(engaged), t, entry)
        ev_open[2] = engaged
    if slack != ev_open[3]:
        if slack == 1 and inside:
            stats[S_SLACK_EVENTS] += 1.0
            ev_open[1] = open_event(events, stats, 2.0, t, 0.0)
        elif slack == 0:
            if ev_open[1] >= 0 and ev_open[1] < events.shape[0]:
                events[int(ev_open[1]), 2] = t
            ev_open[1] = -1.0
        ev_open[3] = slack
    n_ev = min(int(stats[S_N_EVENTS]), events.shape[0])
    first = int(ev_open[4])
    while first < n_ev and events[first, 2] >= 0.0 and events[first, 2] + EVENT_AFTER < t:
        first += 1
    ev_open[4] = first
    for e in range(first, n_ev):
        if events[e, 2] < 0.0 or t <= events[e, 2] + EVENT_AFTER:
            if t_top > events[e, 3]:
                events[e, 3] = t_top
                events[e, 4] = t
    if last:
        return 0, tp, n_tp
    # RK4 with the line forces held; Simpson's rule on the stages for the step's energies
    um = 0.5 * (u0 + u1)
    fxm = _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], um)
    fzm = _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], um)
    fx1 = _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u1)
    fz1 = _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u1)
    _ends(y, geo, kin, 0)
    for i in range(n):
        acc[i] = dy[i]
    acc[n] = power
    acc[n + 1] = effective_power(p, power)
    acc[n + 2] = extra[6]
    acc[n + 3] = extra[7]
    acc[n + 4] = diss
    for stage in range(3):
        c = 0.5 * h if stage < 2 else h
        w = 2.0 if stage < 2 else 1.0
        for i in range(n):
            tmp[i] = y[i] + c * dy[i]
        if stage < 2:
            power, fstop, engaged, diss = _rates(tmp, fxm, fzm, f, p, p_free, geo, ss_a, ss_b, ss_c, nsx, vol, dy,
                                                 extra)
        else:
            power, fstop, engaged, diss = _rates(tmp, fx1, fz1, f, p, p_free, geo, ss_a, ss_b, ss_c, nsx, vol, dy,
                                                 extra)
        for i in range(n):
            acc[i] += w * dy[i]
        acc[n] += w * power
        acc[n + 1] += w * effective_power(p, power)
        acc[n + 2] += w * extra[6]
        acc[n + 3] += w * extra[7]
        acc[n + 4] += w * diss
    bad = False
    for i in range(n):
        y[i] += h / 6.0 * acc[i]
        if not math.isfinite(y[i]):
            bad = True
    if y[4] < p[P_Q_BOTTOM]:
        # the translator lands on the fully compressed lower stop: its kinetic energy is lost
        if inside:
            stats[S_E_STOP] += 0.5 * geo[G_MT] * y[nr] * y[nr]
        y[4] = p[P_Q_BOTTOM]
        y[nr] = max(y[nr], 0.0)
    if inside:
        stats[S_N] += h
        stats[S_SPAN] += h
        stats[S_SUM] += t_top * h
        stats[S_SUM2] += t_top * t_top * h
        stats[S_ENERGY] += h / 6.0 * acc[n]
        stats[S_EFFECTIVE] += h / 6.0 * acc[n + 1]
        stats[S_W_EXC] += h / 6.0 * acc[n + 2]
        stats[S_E_RAD] += h / 6.0 * acc[n + 3]
        stats[S_E_STOP] += h / 6.0 * acc[n + 4]
        if slack == 1:
            stats[S_SLACK_STEPS] += h
        if int(ev_open[2]) != 0:
            stats[S_ENGAGED_STEPS] += h
    _ends(y, geo, kin, 6)
    for i in range(6):
        kin[6 + i] = (kin[6 + i] - kin[i]) / h
    if bad or abs(y[0]) > geo[G_ZMAX] or abs(y[1]) > geo[G_ZMAX]:
        for i in range(4):
            stats[S_FAIL + i] = y[i]
        return 1, tp, n_tp
    return 0, tp, n_tp


def _auto_coupling_step(p: np.ndarray, line: MoorDynLine, *, length: float, mass: float, dt: float) -> float:
    """Largest coupling step for the translator on the line's end segment and the unit [s].

    ``h <= 0.2 / omega`` with ``omega = sqrt((EA N / L + K + k_stop) / m)`` and
    ``h <= 0.5 / lambda`` with ``lambda = (C_pto + c_stop + BA N / L) / m`` (the damping
    rate), ``m`` the translator with the end node; the verification tests show the
    records converged at this step.
    """
    n = line.n_segments
    k_end = line.ea * n / length
    ba = line.internal_damping
    if ba is None:
        ba = line.damping_ratio * length / n * math.sqrt(line.ea * line.mass_per_length)
    contact = p[P_STOP_LAW] >= 2.0  # buffer or progressive stop (P_K_CONTACT: its stiffest slope)
    k = k_end + p[P_K] + (p[P_K_CONTACT] if contact else 0.0)
    c = (p[P_C] * max(p[P_N], 1.0)) + (p[P_C_CONTACT] if contact else 0.0) + ba * n / length
    return min(0.2 / math.sqrt(k / mass), 0.5 * mass / c if c > 0 else math.inf, dt)


def simulate_moordyn(point, hydro, waves, line: MoorDynLine, *, translator_mass: float, settings=None,
                     coupling_step: float | None = None, internal_step: float | None = None,
                     initial_stroke: float = 0.0):
    """One record of ``device`` with its tether as a MoorDyn line coupled at both ends.

    The record of :func:`moorfat.sim.simulation.simulate` (the same variables, summary and
    event table, read unchanged by the fatigue and extreme-value code), with the line of
    ``device`` (its ``tether_stiffness``, massless translator) replaced by ``line`` and a
    translator of mass ``translator_mass`` (see the module docstring for the equations).
    ``tension_fairlead`` is the line's force at the floater, ``tension_pto`` its force at
    the translator (they now differ by the line's weight in water and its dynamics); the
    turning points of both are kept at every coupling step. The line counts as slack
    (``line_state`` 2, slack events) while the chord between its ends is shorter than its
    unstretched length, as moorfat's elastic tether does.

    Parameters
    ----------
    point : moorfat.model.statics.OperatingPoint
        The device in its water: floater, power unit (spring, PTO damper, end stops
        ``"none"`` or ``"spring_damper"``), pretension ``F_p`` (the line's static tension
        at the fairlead) and ``tether_length`` (the chord from the unit's pivot to the
        fairlead at rest; the unstretched length follows from :func:`line_statics`).
    hydro : moorfat.hydro.radiation.HydroModel
    waves : WaveComponents, WaveRecord or None
        As :func:`moorfat.sim.simulation.simulate` (the same excitation, drift and ramp).
    line : MoorDynLine
        ``water_depth``, ``rho`` and ``g`` default to the point's water and must equal it.
    translator_mass : float
        Moving mass of the power unit's translator [kg] (> 0).
    settings : moorfat.sim.simulation.SimulationSettings, optional
        ``dt`` is the step of the output grid and of the excitation samples; the record is
        integrated at the coupling step.
    coupling_step : float, optional
        Force-exchange step ``h`` [s]; ``dt`` is rounded to a whole number of them.
        Default: the stable step of :func:`_auto_coupling_step`.
    internal_step : float, optional
        MoorDyn's internal step [s] (a whole number of them per coupling step); default
        ``L / (2 N c)`` (``omega_N dtM = 1`` for the line's highest segment mode
        ``omega_N = 2 N c / L``; at ``omega_N dtM = 2`` MoorDyn's RK2 runs away).
    initial_stroke : float
        Translator position at ``t = 0`` [m] (with ``settings.initial_heave`` the same, the
        floater starts pushed down with the line at its static tension: a calm-water
        release).

    Returns
    -------
    xarray.Dataset
        Variables of :data:`moorfat.sim.simulation.OUTPUT_VARIABLES` over ``time``; turning
        points of both tensions; ``attrs["summary"]`` as :func:`moorfat.sim.simulation.summarize`
        reads it, ``attrs["moordyn"]`` the coupling (JSON: line, translator mass, steps,
        travel time).

    Raises
    ------
    InputError
        The device uses a law the coupling does not support, or the inputs are invalid.
    SimulationError
        The state became non-finite or ran away, or MoorDyn failed.
    """
    import json
    from dataclasses import asdict, replace

    from .assembly import SimulationSettings, _parameters, _state_space_arrays, record_forcing
    from .record_output import record_dataset

    settings = SimulationSettings() if settings is None else settings
    _check_supported(point, line, settings, translator_mass)
    device = point.device
    rho, g = point.rho, point.g
    length = point.tether_length
    fp = point.pretension
    statics = line_statics(line, span=length, top_tension=fp, rho=rho, g=g)
    l0 = statics["unstretched_length"]
    dt = settings.dt
    n_steps = settings.n_steps
    fex, eta_half, ramp, summary_from, _ = record_forcing(point, hydro, waves, settings)
    ss_a, ss_b, ss_c, nsx = _state_space_arrays(hydro)
    spring_free = replace(point, device=device.with_(tether_stiffness=None, tether_material=None, tether_diameter=None,
                                                     tether_grade=None, tether_mbs=None, tether_mass=None,
                                                     tether_model="coupled"))
    p, vol = _parameters(spring_free, hydro, settings, summary_from)
    for key, value in (("coupling_step", coupling_step), ("internal_step", internal_step)):
        if value is not None and not (value > 0 and math.isfinite(value)):
            raise InputError("must be a positive time step [s]", key=key, value=value, rule="range")
    m_end = 0.5 * l0 / line.n_segments * line.axial_mass(rho=rho)  # an end node: half a segment
    h_max = coupling_step or _auto_coupling_step(p, line, length=l0, mass=translator_mass + m_end, dt=dt)
    n_sub = max(1, int(math.ceil(dt / h_max - 1e-9)))
    h = dt / n_sub
    dtm_max = internal_step or 0.5 * l0 / line.n_segments / line.wave_speed(rho=rho)
    dtm = h / max(1, int(math.ceil(h / dtm_max - 1e-9)))
    y = np.zeros(5 + len(ss_b) + 1)
    y[0] = settings.initial_surge
    y[1] = settings.initial_heave
    y[4] = float(initial_stroke)
    geo = np.zeros(6)
    geo[G_L] = length
    geo[G_TB0] = statics["bottom_tension"]
    geo[G_L0] = l0
    geo[G_ZF0] = -(point.immersion + device.fairlead_offset)
    geo[G_ZMAX] = point.water_depth
    ends = np.zeros(12)
    _ends(y, geo, ends, 0)
    chord = math.hypot(y[0], y[1] + length) - y[4]
    out_every = int(round((settings.output_step or dt) / dt))
    n_out = n_steps // out_every + 1
    out = np.zeros((n_out, 9))
    stats = np.zeros(N_STATS)
    stats[S_MAX], stats[S_MIN] = -1e300, 1e300
    events = np.zeros((settings.max_events, N_EVENT_COLS))
    ev_open = np.array([-1.0, -1.0, 0.0, 0.0, 0.0])
    tp = np.empty((n_steps * 4 + 64, 3))
    tp_state = np.zeros(6)
    n_tp = 0
    n = len(y)
    dy, tmp, acc, extra, kin = np.zeros(n), np.zeros(n), np.zeros(n + 5), np.zeros(9), np.zeros(12)
    k_from = summary_from * n_sub
    logger.info("MoorDyn tether: %d segments, coupling step %.3g s (%d per dt), internal step %.3g s, travel time "
             "%.4g s", line.n_segments, h, n_sub, dtm, travel_time(line, l0, rho=rho))
    resolved = replace(line, water_depth=point.water_depth, rho=point.rho, g=point.g)
    with LineModel(resolved, bottom=ends[0:3], top=ends[3:6], unstretched_length=l0,
                   internal_step=dtm, static=chord >= l0) as model:
        p_free = p.copy()
        p_free[P_TETHER], p_free[P_K], p_free[P_C], p_free[P_N], p_free[P_STOP_LAW] = 1.0, 0.0, 0.0, 1.0, 0.0
        p_free[P_KT], p_free[P_FP] = 0.0, 0.0
        p_free[P_MX] += model.end_mass[1, 0, 0]
        p_free[P_MZ] += model.end_mass[1, 2, 2]
        geo[G_MT] = translator_mass + model.end_mass[0, 2, 2]
        f = model.forces
        k = 0
        for step in range(n_steps + 1):
            j = 2 * min(step, n_steps - 1)
            for sub in range(n_sub):
                last = step == n_steps
                u0 = 1.0 if last else sub / n_sub
                k_out = step // out_every if (sub == 0 and step % out_every == 0) else -1
                status, tp, n_tp = _coupled_step(k, k_from, h, y, f, fex, j, u0, (sub + 1.0) / n_sub, p, p_free, geo,
                                                 ss_a, ss_b, ss_c, nsx, vol, dy, tmp, acc, extra, kin, stats, events,
                                                 ev_open, tp, n_tp, tp_state, out, k_out, last)
                if status == 2:
                    raise SimulationError(f"MoorDyn's line went unstable before t = {k * h:.4f} s (non-finite end "
                                          f"forces, internal step {dtm:.3g} s); reduce the internal step",
                                          key="internal_step", value=dtm)
                if status:
                    raise SimulationError(
                        f"coupled integration failed at t = {k * h:.4f} s (coupling step {h:.3g} s): surge = "
                        f"{stats[S_FAIL]:.6g} m, heave = {stats[S_FAIL + 1]:.6g} m; reduce the coupling step "
                        f"or MoorDyn's internal step ({dtm:.3g} s)", key="coupling_step", value=h)
                if last:
                    break
                model.step(kin[:6].tolist(), kin[6:].tolist(), h)
                k += 1
    for e in range(min(int(stats[S_N_EVENTS]), settings.max_events)):
        if events[e, 2] < 0.0:
            events[e, 2] = n_steps * dt
    time = np.arange(n_out) * out_every * n_sub * h
    data = {
        "eta": eta_half[:: 2 * out_every][:n_out],
        "surge": out[:, 0], "heave": out[:, 1], "stroke": out[:, 2],
        "tension_fairlead": out[:, 3], "tension_pto": out[:, 8],
        "pto_power": out[:, 4], "effective_power": out[:, 5], "end_stop_force": out[:, 6], "line_state": out[:, 7],
    }
    n_ev = min(int(stats[S_N_EVENTS]), settings.max_events)
    ds = record_dataset(point, settings, time=time, data=data, events=events[:n_ev], turning=tp[:n_tp], stats=stats,
                        ramp=ramp, summary_start=summary_from * dt)
    ds.attrs["tension_note"] = (
        "MoorDyn lumped-mass tether: tension_fairlead is the line's force at the floater, tension_pto its force at "
        "the power unit's translator (below it by the line's weight in water and its dynamics)")
    ds.attrs["moordyn"] = json.dumps({
        "line": asdict(line), "translator_mass_kg": translator_mass, "end_node_mass_kg": float(model.end_mass[0, 2, 2]),
        "unstretched_length_m": l0, "static_bottom_tension_N": statics["bottom_tension"],
        "coupling_step_s": h, "internal_step_s": dtm, "travel_time_s": travel_time(line, l0, rho=rho),
        "moordyn_version": _moordyn_version()})
    return ds


def _moordyn_version() -> str | None:
    from importlib import metadata

    try:
        return metadata.version("moordyn")
    except metadata.PackageNotFoundError:
        return None


def _check_supported(point, line: MoorDynLine, settings, translator_mass: float) -> None:
    device = point.device
    if not (isinstance(translator_mass, (int, float)) and math.isfinite(translator_mass) and translator_mass > 0):
        raise InputError("must be a positive mass [kg]", key="translator_mass", value=translator_mass, rule="range")
    if device.end_stop_law not in ("none", "spring_damper", "progressive"):
        raise InputError("the MoorDyn tether supports end_stop_law none, spring_damper or progressive (the damper "
                         "law acting on "
                         "a translator with mass needs an implicit step)", key="end_stop_law",
                         value=device.end_stop_law, rule="moordyn-stop-law")
    if device.control != "none":
        raise InputError("the MoorDyn tether supports control = none", key="control", value=device.control,
                         rule="moordyn-control")
    if device.tether_model == "decoupled":
        raise InputError("the MoorDyn tether has the coupled geometry; decoupled is the spring line's mode",
                         key="tether_model", value=device.tether_model, rule="moordyn-geometry")
    if settings.radiation != "state_space":
        raise InputError("the MoorDyn tether runs with the state-space radiation model", key="radiation",
                         value=settings.radiation, rule="moordyn-radiation")
    for key in ("water_depth", "rho", "g"):
        value = getattr(line, key)
        mine = point.water_depth if key == "water_depth" else getattr(point, key)
        if value is not None and value != mine:
            raise InputError(f"differs from the device's {key} = {mine!r}; leave it out or give the "
                             "same value", key=f"line.{key}", value=value, rule="line-environment")
