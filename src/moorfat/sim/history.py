"""The record's evaluated tension history, its running statistics and its event table.

Compiled helpers of :func:`moorfat.sim.integrator.integrate`, kept apart from the loop:

* the slots of the running statistics (``S_*``, ``N_STATS``) and the event table's columns
  (``N_EVENT_COLS``);
* :func:`record_point`, the one place a point ``(t, T)`` of the evaluated tension history
  updates the extremes, the turning points (:func:`moorfat.sim.tracking.track_turning_point`)
  and the peaks of the active events (:func:`update_peaks`);
* :func:`dense_point`, the dense output of an elastic tether's history: where the tension
  rate changes sign between two points, the extremum of the cubic Hermite interpolant of
  their values and rates (:func:`interior_extremum`) is a point of the history too, so a
  peak between step points is found to the step's own order, not to the step;
* the events (:func:`open_event`, :func:`close_event`, :func:`stop_event`,
  :func:`open_slack`, :func:`close_open_events`) and the interval's sums
  (:func:`accumulate`).

Plain numba functions on scalars and arrays; the plain-Python twin of the loop
(:func:`moorfat.bench.kernel.uncompiled_integrator`) finds them as names of
:mod:`moorfat.sim.integrator`, which imports them all.
"""

from __future__ import annotations

import math

import numba

from .dynamics import P_C_STOP, P_FP, P_K, P_STOP_LAW, pto_force
from .tracking import hermite, track_turning_point

__all__ = [
    "N_STATS", "N_EVENT_COLS", "N_DENSE", "open_event", "close_event", "update_peaks", "record_point",
    "update_extremes", "interior_extremum", "dense_point", "stop_event", "accumulate", "open_slack", "reset_stats",
    "close_open_events",
]

# stats vector slots
S_N, S_SUM, S_SUM2, S_MAX, S_MIN, S_ENERGY, S_SLACK_STEPS, S_T_MAX, S_T_MIN = range(9)
S_FAIL = 9  # 4 slots: failed state
S_EFFECTIVE, S_W_EXC, S_E_RAD, S_E_STOP = 13, 14, 15, 16
S_HITS_UP, S_HITS_LO, S_SLACK_EVENTS, S_N_EVENTS, S_MAX_ENTRY, S_ENGAGED_STEPS, S_SPAN = 17, 18, 19, 20, 21, 22, 23
S_INTERVALS = 24  # integration intervals taken (RK4 steps, sub-steps and located pieces): the kernel's work
N_STATS = 25
#: event table columns: kind (1 upper stop, -1 lower stop, 2 slack), t_start, t_end, peak T, t_peak, entry T
N_EVENT_COLS = 6
#: the dense-output state of the last history point: t [s], T [N], dT/dt [N/s], usable (1/0),
#: counted (1/0), engaged stop, lock
N_DENSE = 7


@numba.njit(cache=True, error_model="numpy")
def open_event(events, stats, kind, t, entry):
    """Open an event of ``kind`` at ``t`` [s] with entry tension ``entry`` [N]; returns its row."""
    k = int(stats[S_N_EVENTS])
    stats[S_N_EVENTS] += 1.0
    if k < events.shape[0]:
        events[k, 0] = kind
        events[k, 1] = t
        events[k, 2] = -1.0
        events[k, 3] = 0.0
        events[k, 4] = t
        events[k, 5] = entry
    return k


@numba.njit(cache=True, error_model="numpy")
def close_event(events, k, t):
    """Close the open event in row ``k`` (-1: none) at ``t`` [s]; returns -1 (no event open)."""
    if k >= 0 and k < events.shape[0]:
        events[k, 2] = t
    return -1


@numba.njit(cache=True, error_model="numpy", inline="always")
def update_peaks(events, stats, first_active, t, tension, after):
    """Raise the peaks of the open events and of those closed less than ``after`` [s] before ``t``.

    Returns the first row still active (the rows before it closed more than ``after`` ago).
    """
    last = min(int(stats[S_N_EVENTS]), events.shape[0])
    while first_active < last and events[first_active, 2] >= 0.0 and events[first_active, 2] + after < t:
        first_active += 1
    for e in range(first_active, last):
        if events[e, 2] < 0.0 or t <= events[e, 2] + after:
            if tension > events[e, 3]:
                events[e, 3] = tension
                events[e, 4] = t
    return first_active


@numba.njit(cache=True, error_model="numpy", inline="always")
def update_extremes(stats, t, tension):
    """The record's largest and smallest tension [N] and their times [s] (``S_MAX``/``S_T_MAX``,
    ``S_MIN``/``S_T_MIN``) with the point ``(t, tension)``."""
    if tension > stats[S_MAX]:
        stats[S_MAX] = tension
        stats[S_T_MAX] = t
    if tension < stats[S_MIN]:
        stats[S_MIN] = tension
        stats[S_T_MIN] = t


@numba.njit(cache=True, error_model="numpy", inline="always")
def record_point(stats, tp, n_tp, tp_state, events, first_active, t, tension, counted, force, peaks, after):
    """One point ``(t, tension)`` of the evaluated tension history (the statistics, written once).

    The extremes with their times (if ``counted``, i.e. past the summary start), the
    turning-point tracker (``force`` stores the point whatever it is) and, if ``peaks``,
    the peaks of the active events (:func:`update_peaks`). Returns ``(tp, n_tp,
    first_active)``.
    """
    if counted:
        update_extremes(stats, t, tension)
    tp, n_tp = track_turning_point(tp, n_tp, tp_state, t, tension, force)
    if peaks:
        first_active = update_peaks(events, stats, first_active, t, tension, after)
    return tp, n_tp, first_active


@numba.njit(cache=True, error_model="numpy")
def interior_extremum(t0, v0, r0, t1, v1, r1):
    """The extremum between two points ``(t, v)`` of a smooth history, given their rates ``r``.

    The history between them is the cubic Hermite interpolant of their values and rates
    (error O(h^4), the order of the RK4 step). Where the rate changes sign (``r0 r1 < 0``)
    its derivative has exactly one root in the interval: the interior maximum or minimum.

    Parameters
    ----------
    t0, t1 : float
        Times of the two points [s], ``t0 < t1``.
    v0, v1 : float
        Values at them (here tensions [N]).
    r0, r1 : float
        Rates at them [N/s].

    Returns
    -------
    t, v : float
        Time [s] and value of the extremum; ``t = -1`` if the rate does not change sign.
    """
    h = t1 - t0
    if not (h > 0.0) or not (r0 * r1 < 0.0):
        return -1.0, 0.0
    b = h * r0
    c = 3.0 * (v1 - v0) - 2.0 * h * r0 - h * r1
    d = 2.0 * (v0 - v1) + h * r0 + h * r1
    # b + 2 c u + 3 d u^2 is b at u = 0 and h r1 at u = 1: one root in (0, 1)
    u = -1.0
    if d != 0.0:
        disc = c * c - 3.0 * d * b
        if disc < 0.0:
            disc = 0.0
        q = -(c + math.copysign(math.sqrt(disc), c))
        x1 = q / (3.0 * d)
        x2 = b / q if q != 0.0 else -1.0
        u = x1 if 0.0 <= x1 <= 1.0 else x2
    elif c != 0.0:
        u = -b / (2.0 * c)
    if not (0.0 <= u <= 1.0):
        # rounding at a root near an end: bisect the sign change instead
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if (b + mid * (2.0 * c + 3.0 * d * mid)) * b > 0.0:
                lo = mid
            else:
                hi = mid
        u = 0.5 * (lo + hi)
    return t0 + u * h, hermite(v0, b, c, d, u)


@numba.njit(cache=True, error_model="numpy", inline="always")
def dense_point(stats, tp, n_tp, tp_state, events, first_active, dense, t, tension, rate, usable, counted, engaged,
                lock, after):
    """Dense output before the history point ``(t, tension)``: the extremum since the last point.

    ``dense`` (shape (N_DENSE,)) holds the last point; if both are ``usable`` (a taut
    elastic tether: its tension smooth, with rate ``rate`` [N/s]) with the same engaged
    stop and lock, and the rate changed sign, the interpolant's extremum
    (:func:`interior_extremum`) is recorded (:func:`record_point`, counted as the last
    point was). ``dense`` then holds this point. The caller records the point itself.
    Returns ``(tp, n_tp, first_active)``.
    """
    if usable and dense[3] == 1.0 and dense[5] == engaged and dense[6] == lock:
        te, ve = interior_extremum(dense[0], dense[1], dense[2], t, tension, rate)
        if dense[0] < te < t:
            tp, n_tp, first_active = record_point(stats, tp, n_tp, tp_state, events, first_active, te, ve,
                                                  dense[4] == 1.0, False, True, after)
    dense[0] = t
    dense[1] = tension
    dense[2] = rate
    dense[3] = 1.0 if usable else 0.0
    dense[4] = 1.0 if counted else 0.0
    dense[5] = engaged
    dense[6] = lock
    return tp, n_tp, first_active


@numba.njit(cache=True, error_model="numpy")
def stop_event(events, stats, p, extra, engaged, ev_stop, t, t_from):
    """The engaged stop changed to ``engaged`` at ``t`` [s]: close the open stop event, open a new one.

    A new contact past the summary start ``t_from`` [s] counts as a hit and records its
    entry tension (the tension jump of a damper stop entered at rate q', a model property).
    Returns the open stop event's row (-1: none).
    """
    ev_stop = close_event(events, ev_stop, t)
    if engaged != 0 and t >= t_from:
        if engaged > 0:
            stats[S_HITS_UP] += 1.0
        else:
            stats[S_HITS_LO] += 1.0
        entry = p[P_FP] + p[P_K] * extra[0] + pto_force(p, extra[1]) + (
            p[P_C_STOP] * extra[1] if p[P_STOP_LAW] == 1.0 else 0.0)
        if entry < 0.0:
            entry = 0.0
        if entry > stats[S_MAX_ENTRY] and engaged > 0:
            stats[S_MAX_ENTRY] = entry
        ev_stop = open_event(events, stats, float(engaged), t, entry)
    return ev_stop


@numba.njit(cache=True, error_model="numpy", inline="always")
def accumulate(stats, acc, w, slack0, engaged):
    """Add an interval of ``w`` [s] to the summary: its energies and tension moments (``acc``,
    RK4's quadrature), the time slack and engaged (rectangle rule on the interval start)."""
    stats[S_N] += w
    stats[S_ENERGY] += acc[0]
    stats[S_EFFECTIVE] += acc[1]
    stats[S_W_EXC] += acc[2]
    stats[S_E_RAD] += acc[3]
    stats[S_E_STOP] += acc[4]
    stats[S_SUM] += acc[5]
    stats[S_SUM2] += acc[6]
    if slack0 == 1:
        stats[S_SLACK_STEPS] += w
    if engaged != 0:
        stats[S_ENGAGED_STEPS] += w
    stats[S_SPAN] += w


@numba.njit(cache=True, error_model="numpy")
def open_slack(events, stats, t, t_from):
    """The line goes slack at ``t`` [s]: count and open a slack event past ``t_from``; returns its row (-1: none)."""
    if t >= t_from:
        stats[S_SLACK_EVENTS] += 1.0
        return open_event(events, stats, 2.0, t, 0.0)
    return -1


@numba.njit(cache=True, error_model="numpy")
def reset_stats(stats):
    """Zero the running statistics (extremes at -/+1e300, so the first point sets them)."""
    stats[:] = 0.0
    stats[S_MAX] = -1e300
    stats[S_MIN] = 1e300


@numba.njit(cache=True, error_model="numpy")
def close_open_events(events, stats, t):
    """Close the events still open at the record's end ``t`` [s]."""
    for e in range(min(int(stats[S_N_EVENTS]), events.shape[0])):
        if events[e, 2] < 0.0:
            events[e, 2] = t
