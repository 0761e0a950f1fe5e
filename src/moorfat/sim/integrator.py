"""Compiled RK4 integrator of the Cummins equation (the hot loop) and its plain reference.

:func:`integrate` is a numba-compiled scalar loop over the floater state
``(x, z, x', z')`` and the radiation states of the fitted state-space models; it keeps
running summary statistics so batch runs need not store time series. The physics lives in
one function, :func:`forces`, used compiled by :func:`integrate` and as plain Python (its
``py_func``) by :func:`moorfat.sim.reference_integrator.integrate_convolution`, the
straightforward reference integrator with the radiation memory evaluated by direct
convolution of the kernel. Both integrate the same equations (see :mod:`moorfat.sim.simulation`).

Two things the loop does beside the RK4 steps: it feeds every tension it evaluates (each
step and sub-step) to a turning-point tracker (:mod:`moorfat.sim.tracking`), so the record's
peaks and troughs reach the counts whatever the output step; and it *locates* the
switches of the study's damper end stop (stop crossings, slack onset, re-tightening)
within a step instead of sub-stepping blindly near the stops.

The step (:func:`integrate`): away from events each step is one RK4 step of ``dt``. A
step that starts with a stop engaged or about to engage, the line slack or nearly so, or
a damper lock, is split into sub-steps of at most ``p[P_DT_FINE]`` (local sub-stepping,
so a stiff contact neither blows up nor needs a globally tiny step); excitation inside the
step is the quadratic through its three half-step samples. Switches of the line state
(taut / slack) and of the spring-damper contact are taken at (sub-)step boundaries.

The damper end stop (the study's law: a 5e7 N s/m damper engaged beyond the stop)
switches a force of order 100 MN on and off, so its switch is *located* instead: each
(sub-)step is integrated with the contact state held; if the stroke crossed a stop during
it (cubic Hermite interpolation of the stroke and its rate at both ends,
:func:`moorfat.sim.tracking.first_crossing`), the step is redone up to the crossing, the
contact switched there and the rest of the step integrated in the new state (sub-stepped
while engaged). No RK4 stage then straddles the switch, and the steps away from the stops
stay ``dt``; the slack onsets and re-tightenings are located the same way, so with this
law a slack or nearly slack line is not sub-stepped (against sub-steps 8 times finer
everywhere, 40 campaign-2 records change by at most 1.1e-3 in rainflow damage and 4e-4 in
peak tension).

An elastic tether makes the massless translator's stroke a stiff mode (rate ``lam =
(EA/L + K) / C``, up to 76 1/s for a 100 mm chain at C = 2e5 N s/m). Away from contacts
(and with a linear PTO and no damper stop, ``P_LINE_EXACT``) that mode is integrated
exactly: each sub-step is one ETD-RK4 step on the tether's stretch
(:func:`moorfat.sim.dynamics.etd_step`, Cox & Matthews 2002), RK4 for every other state,
so the sub-steps (``P_DT_LINE``) are set by accuracy (``lam h <= 3`` and 16 intervals per
period of the floater on the tether's spring), not by RK4's stability; at and near a
spring or progressive stop the taut line takes ETD-RK4 sub-steps too (``P_DT_STOP``, the
mode's rate there from the stop's slope, :func:`moorfat.sim.dynamics.stop_lambda`); near
slack (the tension able to fall below a quarter of the pretension within the step), at
damper stops and locks the sub-steps of ``P_DT_FINE`` stay RK4. Rigid lines never take
this path (their records are unchanged). An elastic tether's tension is smooth while taut, so its
history has a dense output (:func:`moorfat.sim.history.dense_point`): where the tension
rate changes sign between two points, the extremum of their cubic Hermite interpolant
(values and rates) is a point too, and a peak between the steps is found to the step's
own order, not to the sampling.

Every evaluated tension (each step and sub-step start, and the value just before a
located switch) is one point of the record's history (:func:`record_point`, the one
place the extremes, turning points and event peaks are kept); its turning points (local
maxima and minima, with their times), the first and the last point and the point at the
summary start go into ``tp`` whatever the output step, so that the counts and extremes of
the record see the contact and slack peaks. The loop's parts are compiled helpers of this
module (the sub-step plan :func:`_n_substeps` / :func:`_next_fraction`, the stop events
:func:`stop_event`, the switch search :func:`_locate_switch`, the line-state switch
:func:`_line_switch`, the interval's sums :func:`accumulate`).

The parameter vector ``p`` is assembled by :func:`moorfat.sim.simulation._parameters`; its
slots are the ``P_*`` constants below.
"""

from __future__ import annotations

import math

import numba
import numpy as np

# the model (parameter slots and compiled force laws) and the event helpers; every compiled
# function the loop calls, directly or not, is a name of this module, so the plain-Python
# twin of the loop (moorfat.bench.benchmark.uncompiled_integrator) finds them all
from .dynamics import (  # noqa: F401  (re-exported: P_* slots and forces are used by simulation)
    N_PARAMS, P_C, P_C_CONTACT, P_C_LOCK, P_C_STOP, P_DH, P_DT_FINE, P_DX, P_DZ, P_EVENT_AFTER, P_FP, P_H0, P_HLO,
    P_HYD, P_K, P_K_CONTACT, P_KT, P_L, P_LOCK_MODE, P_LOSS, P_MX, P_MZ, P_N, P_Q_BOTTOM, P_Q_LO, P_Q_UP, P_RATED,
    P_DT_LINE, P_LINE_EXACT, P_RHOG, P_SLIN, P_STOP_LAW, P_STOP_N, P_STOP_TABLE, P_SUM_FROM, P_TETHER, P_V0, P_ZMAX,
    STOP_TABLE_ROWS,
    _phi123, derivative, effective_power, elongation, etd_coefficients, etd_step, force_rate, forces, line_resistance,
    stop_lambda, stop_row, stop_slope, P_DT_STOP,
    plastic_stop, pto_force, rk4_step,
    slack_rate, stage_quadrature, stop_force, stop_spring, stroke_state, tension_rate,
)
from .tracking import first_crossing, hermite, push_point, track_turning_point  # noqa: F401
from .history import (  # noqa: F401  (re-exported: the S_* slots are read by simulation, moordyn and reducers)
    N_DENSE, N_EVENT_COLS, N_STATS, S_E_RAD, S_E_STOP, S_EFFECTIVE, S_ENERGY, S_ENGAGED_STEPS, S_FAIL, S_HITS_LO,
    S_HITS_UP, S_INTERVALS, S_MAX, S_MAX_ENTRY, S_MIN, S_N, S_N_EVENTS, S_SLACK_EVENTS, S_SLACK_STEPS, S_SPAN, S_SUM,
    S_SUM2, S_T_MAX, S_T_MIN, S_W_EXC,
    accumulate, close_event, close_open_events, dense_point, interior_extremum, open_event, open_slack, record_point,
    reset_stats, stop_event, update_extremes, update_peaks,
)

#: output columns: surge, heave, stroke, tension, power, effective power, stop force, state
N_OUT = 8


@numba.njit(cache=True, error_model="numpy")
def _quad(f0, f1, f2, u):
    """Quadratic through (0, f0), (1/2, f1), (1, f2) at u."""
    return f0 + u * (-3.0 * f0 + 4.0 * f1 - f2) + u * u * (2.0 * f0 - 4.0 * f1 + 2.0 * f2)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _excitation(fex, j, u):
    """Excitation ``(F_x, F_z)`` [N] at fraction ``u`` of the step whose half-step samples start at row ``j``."""
    return (_quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u), _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u))


@numba.njit(cache=True, error_model="numpy", inline="always")
def _write_output(out, k, y, extra, p, slack):
    """Row ``k`` of the output (the ``N_OUT`` columns) from the state and its derivative's ``extra``."""
    out[k, 0] = y[0]
    out[k, 1] = y[1]
    out[k, 2] = extra[0]
    out[k, 3] = extra[2]
    out[k, 4] = extra[3]
    out[k, 5] = effective_power(p, extra[3])
    out[k, 6] = extra[4]
    out[k, 7] = extra[5] + 2.0 * slack


@numba.njit(cache=True, error_model="numpy", inline="always")
def _n_substeps(extra, p, dt, dt_fine, lock, lock_switch, slack, locate, exact_line, low):
    """Regular sub-steps of a step from its start (``extra`` of the step's first derivative).

    Damper locks, the lock schedule switching (``lock_switch``) and, unless the damper law
    locates its slack switches (``locate``), a slack line or one whose tension may fall below
    a quarter of the pretension within the step (``low`` [N], for an elastic tether the
    start's tension less twice its fall over the step at the start's rate) are sub-stepped
    to ``dt_fine`` [s] with RK4, as are engaged stops and a spring or progressive stop
    within reach. An elastic tether is stiff in its translator mode (rate ``lam =
    (EA/L + K) / C``): with ``exact_line`` (a linear PTO, free translator) a taut line's
    step is ETD-RK4 sub-steps (:func:`moorfat.sim.dynamics.etd_step`, that mode exact) of
    ``P_DT_LINE`` away from the stops and of ``P_DT_STOP`` at and near a spring or
    progressive stop (with the mode's rate there, :func:`moorfat.sim.dynamics.stop_lambda`),
    set by accuracy, not by the stiff rates.

    Returns
    -------
    n_sub : int
    mode : int
        0: RK4 sub-steps; 1: ETD-RK4 sub-steps with the free line's coefficients; 2: ETD-RK4
        sub-steps at a stop, their coefficients from the rate at each sub-step's start.
    """
    if dt_fine >= dt:
        return 1, 0
    q = extra[0]
    qd = extra[1]
    stiff = lock == 1 or lock_switch or (not locate and (slack == 1 or low < 0.25 * p[P_FP]))
    at_stop = extra[5] != 0.0
    reach = 2.0 * abs(qd) * dt + 0.02
    if p[P_STOP_LAW] >= 2.0 and (q + reach > p[P_Q_UP] or q - reach < p[P_Q_LO]):
        at_stop = True
    etd = exact_line and lock == 0 and slack == 0
    if stiff or (at_stop and not (etd and p[P_DT_STOP] > 0.0 and q - reach > p[P_Q_BOTTOM])):
        return int(math.ceil(dt / dt_fine)), 0
    if at_stop:
        return int(math.ceil(dt / p[P_DT_STOP])) if p[P_DT_STOP] < dt else 1, 2
    if p[P_KT] > 0.0:
        n_line = int(math.ceil(dt / p[P_DT_LINE])) if p[P_DT_LINE] < dt else 1
        return n_line, 1 if etd else 0
    return 1, 0


@numba.njit(cache=True, error_model="numpy")
def _next_fraction(extra, p, u, dt, dt_fine, contact, lock, lock_switch, slack, locate):
    """End fraction of the next interval of a step re-planned from fraction ``u`` after a located switch."""
    need = (contact != 0 or lock == 1 or p[P_KT] > 0.0
            or (not locate and (slack == 1 or extra[2] < 0.25 * p[P_FP]))
            or lock_switch)
    n_rem = 1
    if need and dt_fine < dt:
        n_rem = max(1, int(math.ceil((1.0 - u) * dt / dt_fine - 1e-9)))
    return 1.0 if n_rem == 1 else u + (1.0 - u) / n_rem


@numba.njit(cache=True, error_model="numpy")
def _locate_switch(y, ysave, k1, k2, pre, q0, qd0, hh, f1x, f1z, slack, lock, contact, n_switch, p, ss_a, ss_b, ss_c,
                   nsx, vol):
    """First switch of the damper law within an interval ``ysave -> y`` of length ``hh`` [s].

    Stop crossings (stroke from ``(q0, qd0)`` to its end value, cubic Hermite,
    :func:`moorfat.sim.tracking.first_crossing`), slack onset (the unit's force ``F_p + f``
    crossing zero downwards) and re-tightening (``ell - s`` crossing zero upwards). ``k1``
    holds the derivative at ``ysave``; ``k2`` and ``pre`` are scratch (the derivative at
    ``y``, end excitation ``f1x, f1z`` [N]). Past 16 switches in a step the stop switch is
    taken at the interval end.

    Returns
    -------
    theta : float
        Fraction of the interval at the switch (-1: none).
    new_contact : int
        The held stop state after the switch.
    tighten, loosen : bool
        The switch is the line re-tightening / going slack.
    """
    fp = p[P_FP]
    q1, qd1 = stroke_state(y, p, slack, lock, contact)
    new_contact = contact
    theta = -1.0
    tighten = False
    loosen = False
    if n_switch >= 16:
        new_contact = 1 if q1 > p[P_Q_UP] else (-1 if q1 < p[P_Q_LO] else 0)
        if new_contact != contact:
            theta = 1.0
        return theta, new_contact, tighten, loosen
    if contact == 0:
        th_up = first_crossing(q0, qd0, q1, qd1, hh, p[P_Q_UP], 1.0)
        th_lo = first_crossing(q0, qd0, q1, qd1, hh, p[P_Q_LO], -1.0)
        if th_up > 0.0 and (th_lo < 0.0 or th_up <= th_lo):
            theta = th_up
            new_contact = 1
        elif th_lo > 0.0:
            theta = th_lo
            new_contact = -1
    elif contact == 1:
        theta = first_crossing(q0, qd0, q1, qd1, hh, p[P_Q_UP], -1.0)
        new_contact = 0
    else:
        theta = first_crossing(q0, qd0, q1, qd1, hh, p[P_Q_LO], 1.0)
        new_contact = 0
    if slack == 0 and lock != 2 and p[P_KT] == 0.0:
        e1, ed1 = elongation(y, p)
        f1, fs1, en1 = line_resistance(p, e1, ed1, lock, contact)
        if fp + f1 < 0.0:
            f0, fs0, en0 = line_resistance(p, q0, qd0, lock, contact)
            derivative(y, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k2, pre)
            r0 = force_rate(p, ysave, k1, qd0, lock, contact)
            r1 = force_rate(p, y, k2, ed1, lock, contact)
            th_s = first_crossing(-(fp + f0), -r0, -(fp + f1), -r1, hh, 0.0, 1.0)
            if th_s > 0.0 and (theta < 0.0 or th_s < theta):
                theta = th_s
                new_contact = contact
                loosen = True
    if slack == 1 and p[P_KT] == 0.0:
        e0, ed0 = elongation(ysave, p)
        e1, ed1 = elongation(y, p)
        th_t = first_crossing(e0 - q0, ed0 - qd0, e1 - q1, ed1 - qd1, hh, 0.0, 1.0)
        if th_t > 0.0 and (theta < 0.0 or th_t < theta):
            theta = th_t
            new_contact = contact
            tighten = True
            loosen = False
    return theta, new_contact, tighten, loosen


@numba.njit(cache=True, error_model="numpy")
def _line_switch(y, p, slack, lock, contact, loosen, tighten, t_end, t_from, stats, events, ev_slack):
    """The line state (taut / slack) at the end of a (sub-)step at ``t_end`` [s], applied to ``y``.

    An elastic tether is slack while shorter than its unstretched length. An inextensible
    line goes slack where the unit's force ``F_p + f`` is negative (or the located switch
    says so, ``loosen``) or, under a kinematic lock, as the floater moves in (else the held
    state is projected back onto its constraint); a slack line re-tightens when the
    elongation reaches the translator (``tighten``), with a plastic impact on a locked
    translator. Returns ``(slack, ev_slack)`` (the open slack event's row, -1: none).
    """
    fp = p[P_FP]
    if p[P_TETHER] == 0.0:
        dzl = y[1] + p[P_L]
        lp = math.sqrt(y[0] * y[0] + dzl * dzl)
        ell = lp - p[P_L]
        elld = (y[0] * y[2] + dzl * y[3]) / lp
    else:
        lp = p[P_L]
        ell = y[1]
        elld = y[3]
    if p[P_KT] > 0.0:
        now_slack = 1 if p[P_KT] * (ell - y[4]) + fp <= 0.0 else 0
        if now_slack == 1 and slack == 0:
            ev_slack = open_slack(events, stats, t_end, t_from)
        elif now_slack == 0 and slack == 1:
            ev_slack = close_event(events, ev_slack, t_end)
        return now_slack, ev_slack
    if slack == 0:
        if lock == 2:
            if ell < y[4] - 1e-6:  # the locked line goes slack as the floater moves in
                return 1, open_slack(events, stats, t_end, t_from)
            if p[P_TETHER] == 0.0:
                # held on the circle: remove the integration drift off the constraint
                dzl = y[1] + p[P_L]
                scale = (p[P_L] + y[4]) / lp
                y[0] *= scale
                y[1] = dzl * scale - p[P_L]
                vr = (y[0] * y[2] + (y[1] + p[P_L]) * y[3]) / (p[P_L] + y[4])
                if vr > 0.0:
                    y[2] -= vr * y[0] / (p[P_L] + y[4])
                    y[3] -= vr * (y[1] + p[P_L]) / (p[P_L] + y[4])
            else:
                y[1] = y[4]
                y[3] = 0.0
            return slack, ev_slack
        f, fs, e = line_resistance(p, ell, elld, lock, contact)
        if fp + f < 0.0 or loosen:
            slack = 1
            ev_slack = open_slack(events, stats, t_end, t_from)
        y[4] = ell
        return slack, ev_slack
    if ell >= y[4] or tighten:
        y[4] = ell
        if lock == 2:
            # re-tightening on a locked translator: a rigid (plastic) impact
            lost = plastic_stop(y, p)
            if t_end >= t_from:
                stats[S_E_STOP] += lost
        return 0, close_event(events, ev_slack, t_end)
    return slack, ev_slack


@numba.njit(cache=True, error_model="numpy")
def _redo_to(y, ysave, fex, j, u0, u_end, dt, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4,
             tmp, extra, scratch, acc):
    """Redo the interval from ``ysave`` (fraction ``u0`` of the step) up to ``u_end``, a located switch.

    ``k1`` still holds the derivative at ``ysave``. Returns :func:`rk4_step`'s failure flag.
    """
    y[:] = ysave
    fmx, fmz = _excitation(fex, j, 0.5 * (u0 + u_end))
    f1x, f1z = _excitation(fex, j, u_end)
    return rk4_step(y, (u_end - u0) * dt, fmx, fmz, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol,
                    k1, k2, k3, k4, tmp, extra, scratch, acc)


@numba.njit(cache=True, error_model="numpy")
def _line_mode(p, dt, locate, co):
    """Rate ``lam = (EA/L + K) / C`` [1/s] of an elastic tether's translator mode taken exactly
    (``P_LINE_EXACT``, a linear PTO, no damper stop; else 0) and its ETD-RK4 coefficients for
    the sub-step ``P_DT_LINE`` in ``co`` (:func:`moorfat.sim.dynamics.etd_coefficients`)."""
    lam = (p[P_KT] + p[P_K]) / p[P_C] if (p[P_LINE_EXACT] == 1.0 and p[P_KT] > 0.0 and p[P_N] == 1.0
                                          and p[P_C] > 0.0 and not locate) else 0.0
    n_line = int(math.ceil(dt / p[P_DT_LINE])) if p[P_DT_LINE] < dt else 1
    etd_coefficients(lam, dt / n_line, co)
    return lam


@numba.njit(cache=True, error_model="numpy", inline="always")
def _step(y, h, fmx, fmz, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4, tmp, extra,
          scratch, acc, lam, co):
    """One interval: :func:`moorfat.sim.dynamics.etd_step` if ``lam > 0`` (the translator mode exact), else RK4."""
    if lam > 0.0:
        return etd_step(y, h, fmx, fmz, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4,
                        tmp, extra, scratch, acc, lam, co)
    return rk4_step(y, h, fmx, fmz, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4, tmp,
                    extra, scratch, acc)


@numba.njit(cache=True, error_model="numpy")
def integrate(n_steps, dt, fex, y0, p, ss_a, ss_b, ss_c, nsx, vol, out, out_every, stats, lock_schedule, events, tp):
    """Classic RK4 with the state-space radiation model, end stops, slack line and locks.

    Steps of ``dt`` [s], sub-stepped where stiff (:func:`_n_substeps`); with the damper law
    each interval's first switch is located (:func:`_locate_switch`), the interval redone up
    to it and the rest re-planned (:func:`_next_fraction`); every evaluated tension is a
    history point (:func:`record_point`); the line state switches at interval ends
    (:func:`_line_switch`). See the module's description.

    Parameters
    ----------
    n_steps : int
    dt : float
        [s]
    fex : numpy.ndarray
        Excitation on the half-step grid, shape (2 n_steps + 1, 2) [N].
    y0 : numpy.ndarray
        Initial state ``(x, z, x', z', s, radiation states...)``, shape (5 + n_s,).
    p : numpy.ndarray
        Parameters, shape (N_PARAMS,).
    ss_a, ss_b, ss_c, nsx : numpy.ndarray, int
        Block-diagonal radiation state space, shapes (n_s, n_s), (n_s,), (n_s,); the first
        ``nsx`` states belong to surge.
    vol : numpy.ndarray
        Submerged-volume table, shape (n_table,) [m^3].
    out, out_every : numpy.ndarray, int
        Output, shape (n_steps // out_every + 1, N_OUT), every ``out_every`` steps.
    stats : numpy.ndarray
        Running statistics, shape (N_STATS,), filled in place (``S_*`` slots).
    lock_schedule : numpy.ndarray
        PTO lock per step (0 free, 1 locked), shape (n_steps + 1,) (int8).
    events : numpy.ndarray
        Event table, shape (max_events, N_EVENT_COLS), filled in place.
    tp : numpy.ndarray
        Turning-point buffer, shape (n_tp_capacity, 2) (time [s], tension [N]).

    Returns
    -------
    status : int
        -1 on success, else the step at which the state became non-finite or ran away
        (the failed state in ``stats[S_FAIL:S_FAIL + 4]``).
    tp, n_tp : numpy.ndarray, int
        The turning-point buffer (``tp`` or its grown copy) and its rows used ``[:n_tp]``,
        in evaluation order (a located switch gives two points at one time).
    """
    n = y0.shape[0]
    y = y0.copy()
    k1, k2, k3, k4, tmp, ysave = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    extra, scratch, pre = np.zeros(9), np.zeros(9), np.zeros(9)
    acc = np.zeros(7)  # the (sub-)step's integrals of the powers and tension moments (rk4_step)
    tp_state = np.zeros(4)
    n_tp = 0
    start = int(p[P_SUM_FROM])
    t_from = start * dt
    reset_stats(stats)
    dt_fine = p[P_DT_FINE]
    after = p[P_EVENT_AFTER]
    lock_mode = int(p[P_LOCK_MODE])
    locate = p[P_STOP_LAW] == 1.0  # damper stops: switches located, contact state held
    slack, contact, prev_engaged, prev_lock = 0, 0, 0, 0
    ev_stop, ev_slack, first_active = -1, -1, 0
    q0, qd0 = 0.0, 0.0
    etd_co = np.zeros(6)
    lam = _line_mode(p, dt, locate, etd_co)
    stop_co = np.zeros(6)  # ETD coefficients at a stop, for the rate stop_lam and the sub-step stop_h
    stop_lam, stop_h = -1.0, -1.0
    elastic = p[P_KT] > 0.0
    dense = np.zeros(N_DENSE)  # the last history point, for the dense output of an elastic tether
    if not (lock_mode == 1 or p[P_STOP_LAW] != 0.0 or p[P_KT] > 0.0):
        dt_fine = dt
    for step in range(n_steps + 1):
        j = 2 * step
        lock = lock_mode * int(lock_schedule[step]) if lock_mode > 0 else 0
        if lock == 2 and prev_lock == 0 and slack == 0 and p[P_KT] == 0.0:
            # kinematic lock: the stroke stops at once; the kinetic energy along the line is lost
            lost = plastic_stop(y, p)
            if step >= start:
                stats[S_E_STOP] += lost
        prev_lock = lock
        derivative(y, fex[j, 0], fex[j, 1], slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, extra)
        if step % out_every == 0:
            _write_output(out, step // out_every, y, extra, p, slack)
        if step == n_steps:
            if elastic:
                tp, n_tp, first_active = dense_point(stats, tp, n_tp, tp_state, events, first_active, dense, step * dt,
                                                     extra[2], tension_rate(y, p, k1), slack == 0 and extra[2] > 0.0,
                                                     step >= start, extra[5], lock, after)
            tp, n_tp, first_active = record_point(stats, tp, n_tp, tp_state, events, first_active, step * dt,
                                                   extra[2], step >= start, True, False, after)
            break
        lock_switch = lock_mode == 1 and lock_schedule[step + 1] != lock_schedule[step]
        # the lowest tension the step can reach: an elastic tether's falls at its rate
        low = extra[2] - 2.0 * abs(tension_rate(y, p, k1)) * dt if elastic else extra[2]
        n_sub, mode = _n_substeps(extra, p, dt, dt_fine, lock, lock_switch, slack, locate, lam > 0.0, low)
        h = dt / n_sub
        # the step as a sequence of intervals [u0, u1] (fractions of the step): the regular
        # grid of n_sub sub-steps, or, after a located switch, the rest of the step re-planned
        sub, regular, u, n_switch = 0, True, 0.0, 0
        evaluated = True  # k1 and extra hold the derivative at the interval start
        while True:
            u0 = sub / n_sub if regular else u
            t = step * dt + (sub * h if regular else u * dt)
            if not evaluated:
                fx, fz = _excitation(fex, j, u0)
                derivative(y, fx, fz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, extra)
            evaluated = False
            if regular:
                um, u1, hh = (sub + 0.5) / n_sub, (sub + 1.0) / n_sub, h
            else:
                u1 = _next_fraction(extra, p, u, dt, dt_fine, contact, lock, lock_switch, slack, locate)
                um, hh = 0.5 * (u0 + u1), (u1 - u0) * dt
            engaged = int(extra[5])
            slack0 = slack
            if engaged != prev_engaged:
                ev_stop = stop_event(events, stats, p, extra, engaged, ev_stop, t, t_from)
                prev_engaged = engaged
            if elastic:
                tp, n_tp, first_active = dense_point(stats, tp, n_tp, tp_state, events, first_active, dense, t,
                                                     extra[2], tension_rate(y, p, k1), slack == 0 and extra[2] > 0.0,
                                                     step >= start, extra[5], lock, after)
            tp, n_tp, first_active = record_point(stats, tp, n_tp, tp_state, events, first_active, t, extra[2],
                                                   step >= start, step == start and u0 == 0.0, True, after)
            if locate:
                ysave[:] = y
                q0, qd0 = extra[0], extra[1]
            fmx, fmz = _excitation(fex, j, um)
            f1x, f1z = _excitation(fex, j, u1)
            lam_i, co_i = (lam, etd_co) if mode == 1 else (0.0, etd_co)
            if mode == 2:
                lam_i = stop_lambda(p, extra[0], extra[4])
                if lam_i != stop_lam or hh != stop_h:
                    etd_coefficients(lam_i, hh, stop_co)
                    stop_lam, stop_h = lam_i, hh
                co_i = stop_co
            bad = _step(y, hh, fmx, fmz, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol,
                        k1, k2, k3, k4, tmp, extra, scratch, acc, lam_i, co_i)
            u_end, tighten, loosen = u1, False, False
            if locate and not bad:
                theta, new_contact, tighten, loosen = _locate_switch(
                    y, ysave, k1, k2, pre, q0, qd0, hh, f1x, f1z, slack, lock, contact, n_switch, p, ss_a, ss_b,
                    ss_c, nsx, vol)
                if theta > 0.0:
                    if theta < 1.0:
                        # redo the step up to the crossing (k1 still holds the derivative at its start)
                        u_end = u0 + theta * (u1 - u0)
                        bad = _redo_to(y, ysave, fex, j, u0, u_end, dt, slack, lock, contact, p, ss_a, ss_b, ss_c,
                                       nsx, vol, k1, k2, k3, k4, tmp, extra, scratch, acc)
                    if not bad:
                        # the history point just before the switch: it may be a turning point (leaving a stop)
                        t_sw = step * dt + u_end * dt
                        fx, fz = _excitation(fex, j, u_end)
                        derivative(y, fx, fz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k2, pre)
                        tp, n_tp, first_active = record_point(stats, tp, n_tp, tp_state, events, first_active,
                                                               t_sw, pre[2], step >= start, False, True, after)
                        dense[3] = 0.0  # the contact switches here: no interpolant across it
                        contact = new_contact
                        n_switch += 1
                        regular = False
            stats[S_INTERVALS] += 1.0
            if step >= start:
                # the interval actually taken (a located switch shortens it: acc then holds the redone step's)
                accumulate(stats, acc, hh if u_end == u1 else (u_end - u0) * dt, slack0, engaged)
            if bad or abs(y[0]) > p[P_ZMAX] or abs(y[1]) > p[P_ZMAX]:
                stats[S_FAIL:S_FAIL + 4] = y[:4]
                return step + 1, tp, n_tp
            t_end = step * dt + u_end * dt if not regular else t + h
            slack, ev_slack = _line_switch(y, p, slack, lock, contact, loosen, tighten, t_end, t_from, stats,
                                           events, ev_slack)
            if regular:
                sub += 1
                if sub >= n_sub:
                    break
            else:
                u = u_end
                if u >= 1.0:
                    break
    close_open_events(events, stats, n_steps * dt)
    return -1, tp, n_tp
