"""Compiled RK4 integrator of the Cummins equation (the hot loop) and its plain reference.

:func:`integrate` is a numba-compiled scalar loop over the floater state
``(x, z, x', z')`` and the radiation states of the fitted state-space models; it keeps
running summary statistics so batch runs need not store time series. The physics lives in
one function, :func:`forces`, used compiled by :func:`integrate` and as plain Python (its
``py_func``) by :func:`integrate_convolution`, the straightforward reference integrator
with the radiation memory evaluated by direct convolution of the kernel. Both integrate
the same equations (see :mod:`moorfat.simulation`).

The parameter vector ``p`` is assembled by :func:`moorfat.simulation._parameters`; its
slots are the ``P_*`` constants below.
"""

from __future__ import annotations

import math

import numba
import numpy as np

# parameter-vector slots
P_MX, P_MZ, P_K, P_C, P_N, P_FP, P_L, P_TETHER, P_HYD, P_RHOG, P_V0, P_SLIN, P_H0 = range(13)
P_HLO, P_DH, P_ZMAX, P_SUM_FROM = 13, 14, 15, 16
P_DX, P_DZ = 17, 18  # direct (passivity) damping of the radiation models [N s/m]
# end stops: law 0 none, 1 damper (the study's), 2 spring-damper contact
P_STOP_LAW, P_Q_UP, P_Q_LO, P_C_STOP, P_K_CONTACT, P_C_CONTACT = 19, 20, 21, 22, 23, 24
P_DT_FINE = 25  # sub-step used near and during contact, slack and damper locks [s]
P_LOCK_MODE, P_C_LOCK = 26, 27  # latching: 0 none, 1 damper lock, 2 kinematic lock
P_LOSS, P_RATED = 28, 29  # effective power = min(loss * P, rated) [-], [W]
P_EVENT_AFTER = 30  # snatch peak window after an event ends [s]
P_Q_BOTTOM = 31  # the lower stop fully compressed: the translator cannot go below [m]
P_KT = 32  # elastic tether: axial stiffness EA / L [N/m]; 0 = inextensible
N_PARAMS = 33

# stats vector slots
S_N, S_SUM, S_SUM2, S_MAX, S_MIN, S_ENERGY, S_SLACK_STEPS, S_T_MAX, S_T_MIN = range(9)
S_FAIL = 9  # 4 slots: failed state
S_EFFECTIVE, S_W_EXC, S_E_RAD, S_E_STOP = 13, 14, 15, 16
S_HITS_UP, S_HITS_LO, S_SLACK_EVENTS, S_N_EVENTS, S_MAX_ENTRY, S_ENGAGED_STEPS, S_SPAN = 17, 18, 19, 20, 21, 22, 23
N_STATS = 24
#: event table columns: kind (1 upper stop, -1 lower stop, 2 slack), t_start, t_end, peak T, t_peak, entry T
N_EVENT_COLS = 6
#: output columns: surge, heave, stroke, tension, power, effective power, stop force, state
N_OUT = 8


@numba.njit(cache=True)
def _pto_force(p, qd):
    if p[P_N] == 1.0:
        return p[P_C] * qd
    return p[P_C] * math.copysign(abs(qd) ** p[P_N], qd)


@numba.njit(cache=True)
def _stop_force(p, q, qd, contact):
    """End-stop force on the translator (adds to the line tension) and engaged flag.

    The damper law (``P_STOP_LAW`` 1) switches a force of order 100 MN on and off at the
    stop: its engagement is the integrator's held ``contact`` state (+1 upper, -1 lower,
    0 none), switched only at located stop crossings, so that no RK4 stage straddles the
    switch. The spring-damper contact is continuous in the penetration and is decided by
    the position ``q`` itself.
    """
    law = p[P_STOP_LAW]
    if law == 0.0:
        return 0.0, 0
    if law == 1.0:
        if contact != 0:
            return p[P_C_STOP] * qd, contact
        return 0.0, 0
    if q > p[P_Q_UP]:
        f = p[P_K_CONTACT] * (q - p[P_Q_UP]) + p[P_C_CONTACT] * qd
        return (f if f > 0.0 else 0.0), 1
    if q < p[P_Q_LO]:
        f = -p[P_K_CONTACT] * (p[P_Q_LO] - q) + p[P_C_CONTACT] * qd
        return (f if f < 0.0 else 0.0), -1
    return 0.0, 0


@numba.njit(cache=True)
def _line_resistance(p, q, qd, lock, contact):
    """Force of the power unit on the line beyond the pretension: spring, PTO, stops, lock."""
    fstop, engaged = _stop_force(p, q, qd, contact)
    flock = p[P_C_LOCK] * qd if lock == 1 else 0.0
    return p[P_K] * q + _pto_force(p, qd) + fstop + flock, fstop, engaged


@numba.njit(cache=True)
def _slack_rate(p, s, lock, tension, contact):
    """Translator speed: F_p + K s + PTO + stops + lock = T (massless translator).

    ``T = 0`` while the line is slack; with an elastic tether ``T`` is the tether force.
    ``contact`` is the held damper-stop state (see :func:`_stop_force`).
    """
    if lock == 2:
        return 0.0
    if s <= p[P_Q_BOTTOM] and p[P_FP] + p[P_K] * s - tension > 0.0:
        return 0.0  # resting on the fully compressed lower stop
    if p[P_N] == 1.0 and p[P_C] > 0.0:
        # linear PTO: the balance is piecewise linear in the rate, solved in closed form
        r = tension - p[P_FP] - p[P_K] * s
        c = p[P_C] + (p[P_C_LOCK] if lock == 1 else 0.0)
        law = p[P_STOP_LAW]
        if law == 1.0:
            return r / (c + p[P_C_STOP]) if contact != 0 else r / c
        if law == 0.0 or (p[P_Q_LO] <= s <= p[P_Q_UP]):
            return r / c
        if s > p[P_Q_UP]:
            pen = p[P_K_CONTACT] * (s - p[P_Q_UP])
            v = (r - pen) / (c + p[P_C_CONTACT])
            return v if pen + p[P_C_CONTACT] * v >= 0.0 else r / c
        pen = p[P_K_CONTACT] * (p[P_Q_LO] - s)
        v = (r + pen) / (c + p[P_C_CONTACT])
        return v if -pen + p[P_C_CONTACT] * v <= 0.0 else r / c
    lo, hi = -100.0, 100.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        f, fs, e = _line_resistance(p, s, mid, lock, contact)
        if p[P_FP] + f > tension:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


@numba.njit(cache=True)
def forces(x, z, vx, vz, s, mu_x, mu_z, fx, fz, slack, lock, contact, p, vol):
    """Accelerations and line quantities for one state.

    ``slack`` = 1 while the line is slack (the translator then moves on its own, massless,
    at the rate returned); ``lock`` = 1 damper lock, 2 kinematic lock (stroke held: the
    floater moves on the circle about the seabed unit, or with heave held if decoupled);
    ``contact`` the held damper-stop engagement (+1 upper, -1 lower, 0 none; only the
    damper law reads it, see :func:`_stop_force`).

    Returns ``(a_x, a_z, s', q, q', T, P, f_stop, engaged)``: accelerations [m/s^2],
    translator rate [m/s], PTO stroke [m] and rate [m/s], tension [N], absorbed PTO power
    [W] (0 while a stop is engaged or the PTO is locked), end-stop force [N], engaged
    stop (+1 upper, -1 lower, 0 none).
    """
    fp = p[P_FP]
    length = p[P_L]
    coupled = p[P_TETHER] == 0.0
    if coupled:
        dzl = z + length
        lp = math.sqrt(x * x + dzl * dzl)
        ell = lp - length
        elld = (x * vx + dzl * vz) / lp
    else:
        lp = length
        dzl = length
        ell = z
        elld = vz
    if p[P_HYD] == 0.0:
        u = (p[P_H0] - z - p[P_HLO]) / p[P_DH]
        nv = vol.shape[0]
        if u <= 0.0:
            v = vol[0]
        elif u >= nv - 1:
            v = vol[nv - 1]
        else:
            i0 = int(u)
            w = u - i0
            v = vol[i0] * (1.0 - w) + vol[i0 + 1] * w
        fhs = p[P_RHOG] * (p[P_V0] - v)
    else:
        fhs = p[P_SLIN] * z
    if p[P_KT] > 0.0:
        # elastic tether in series with the power unit: T = EA/L (ell - s) + F_p, never < 0;
        # the massless translator moves so that the unit's force balances T
        tension = p[P_KT] * (ell - s) + fp
        if tension < 0.0:
            tension = 0.0
        sd = _slack_rate(p, s, 1 if lock == 1 else (2 if lock == 2 else 0), tension, contact)
        q, qd = s, sd
        f, fstop, engaged = _line_resistance(p, q, qd, lock if lock == 1 else 0, contact)
    elif slack == 1:
        sd = _slack_rate(p, s, lock, 0.0, contact)
        q, qd = s, sd
        f, fstop, engaged = _line_resistance(p, q, qd, lock, contact)
        tension = 0.0
    else:
        q, qd = ell, elld
        sd = elld
        f, fstop, engaged = _line_resistance(p, q, qd, lock, contact)
        tension = fp + f
        if tension < 0.0:
            tension = 0.0
    kinematic = False
    if lock == 2 and slack == 0 and p[P_KT] == 0.0:
        # kinematic lock: the stroke is held, so the floater moves on the circle of radius
        # L + s about the seabed unit (coupled) or has its heave held (decoupled); the line
        # tension is the constraint force. A line cannot push: if holding the floater needs
        # T < 0 it moves free (the line goes slack).
        qd = 0.0
        sd = 0.0
        if coupled:
            gx = fx - mu_x
            gz = fz - mu_z - fhs + fp
            nx = x / lp
            nz = dzl / lp
            vv = vx * vx + vz * vz
            tension = (nx * gx / p[P_MX] + nz * gz / p[P_MZ] + vv / lp) / (nx * nx / p[P_MX] + nz * nz / p[P_MZ])
        else:
            tension = fp + fz - mu_z - fhs
        kinematic = tension >= 0.0
        if not kinematic:
            tension = 0.0
    if kinematic and not coupled:
        phiz = fz - mu_z - fhs
    elif coupled:
        phiz = tension * dzl / lp - fp
    else:
        phiz = tension - fp
    phix = tension * x / lp if coupled else fp * x / length
    ax = (fx - mu_x - phix) / p[P_MX]
    az = 0.0 if (kinematic and not coupled) else (fz - mu_z - fhs - phiz) / p[P_MZ]
    power = 0.0
    if engaged == 0 and lock == 0:
        power = _pto_force(p, qd) * qd
    return ax, az, sd, q, qd, tension, power, fstop, engaged


@numba.njit(cache=True)
def _deriv(y, fx, fz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, dy, extra):
    ns = y.shape[0] - 5
    mu_x = 0.0
    mu_z = 0.0
    for i in range(nsx):
        mu_x += ss_c[i] * y[5 + i]
    for i in range(nsx, ns):
        mu_z += ss_c[i] * y[5 + i]
    mu_x += p[P_DX] * y[2]
    mu_z += p[P_DZ] * y[3]
    ax, az, sd, q, qd, tension, power, fstop, engaged = forces(
        y[0], y[1], y[2], y[3], y[4], mu_x, mu_z, fx, fz, slack, lock, contact, p, vol
    )
    dy[0] = y[2]
    dy[1] = y[3]
    dy[2] = ax
    dy[3] = az
    dy[4] = sd
    for i in range(ns):
        acc = 0.0
        for j in range(ns):
            acc += ss_a[i, j] * y[5 + j]
        acc += ss_b[i] * (y[2] if i < nsx else y[3])
        dy[5 + i] = acc
    extra[0] = q
    extra[1] = qd
    extra[2] = tension
    extra[3] = power
    extra[4] = fstop
    extra[5] = engaged
    extra[6] = fx * y[2] + fz * y[3]  # excitation power
    extra[7] = mu_x * y[2] + mu_z * y[3]  # radiated power
    # dissipated in stops and locks: all the power unit's damping power not counted as PTO power
    f_unit = _pto_force(p, qd) + fstop + (p[P_C_LOCK] * qd if lock == 1 else 0.0)
    extra[8] = f_unit * qd - power


@numba.njit(cache=True)
def _rk4(y, h, fmx, fmz, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4, tmp, extra,
         scratch):
    """One RK4 step of length h; k1 (and extra) must already hold the derivative at y."""
    n = y.shape[0]
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k1[i]
    _deriv(tmp, fmx, fmz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k2, scratch)
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k2[i]
    _deriv(tmp, fmx, fmz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k3, scratch)
    for i in range(n):
        tmp[i] = y[i] + h * k3[i]
    _deriv(tmp, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k4, scratch)
    bad = False
    for i in range(n):
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if not math.isfinite(y[i]):
            bad = True
    return bad


@numba.njit(cache=True)
def _plastic_stop(y, p):
    """Stop the stroke rate at once (a kinematic lock engaging, or the line snapping tight
    on a locked translator): remove the velocity along the line with the impulse of a
    plastic impact. Returns the kinetic energy lost [J]."""
    if p[P_TETHER] == 0.0:
        dzl = y[1] + p[P_L]
        lp = math.sqrt(y[0] * y[0] + dzl * dzl)
        nx = y[0] / lp
        nz = dzl / lp
    else:
        nx = 0.0
        nz = 1.0
    vn = nx * y[2] + nz * y[3]
    inv = nx * nx / p[P_MX] + nz * nz / p[P_MZ]
    impulse = vn / inv
    y[2] -= impulse * nx / p[P_MX]
    y[3] -= impulse * nz / p[P_MZ]
    return 0.5 * vn * impulse


@numba.njit(cache=True)
def _energy(stats, prev, extra, t, p):
    """Trapezoidal energies on the actual (non-uniform, sub-stepped) time grid."""
    pe = p[P_LOSS] * extra[3]
    if pe > p[P_RATED]:
        pe = p[P_RATED]
    now0, now1, now2, now3, now4 = extra[3], pe, extra[6], extra[7], extra[8]
    if prev[0] == prev[0]:  # not NaN: a previous sample exists
        w = 0.5 * (t - prev[0])
        stats[S_ENERGY] += w * (prev[1] + now0)
        stats[S_EFFECTIVE] += w * (prev[2] + now1)
        stats[S_W_EXC] += w * (prev[3] + now2)
        stats[S_E_RAD] += w * (prev[4] + now3)
        stats[S_E_STOP] += w * (prev[5] + now4)
    prev[0] = t
    prev[1] = now0
    prev[2] = now1
    prev[3] = now2
    prev[4] = now3
    prev[5] = now4


@numba.njit(cache=True)
def _quad(f0, f1, f2, u):
    """Quadratic through (0, f0), (1/2, f1), (1, f2) at u."""
    return f0 + u * (-3.0 * f0 + 4.0 * f1 - f2) + u * u * (2.0 * f0 - 4.0 * f1 + 2.0 * f2)


@numba.njit(cache=True)
def _open_event(events, stats, kind, t, entry):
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


@numba.njit(cache=True)
def _tp_push(buf, n, t, v):
    """Append ``(t, v)`` to the turning-point buffer (grown by doubling); returns ``(buf, n)``."""
    if n > 0 and buf[n - 1, 0] == t and buf[n - 1, 1] == v:
        return buf, n  # the same point (a forced point that is also a turning point)
    if n >= buf.shape[0]:
        grown = np.empty((2 * buf.shape[0] + 64, 2))
        grown[:n] = buf[:n]
        buf = grown
    buf[n, 0] = t
    buf[n, 1] = v
    return buf, n + 1


@numba.njit(cache=True)
def _tp_track(buf, n, state, t, v, force):
    """Feed one point of the evaluated tension history to the turning-point buffer.

    The history is the sequence of every point the integrator evaluates (each step and
    sub-step, and both sides of a located stop switch). A point is stored once the next
    different value shows it was a local maximum or minimum (a plateau is stored at its
    first point). ``force`` stores the point whatever it is (the record's first and last
    points, the summary start). ``state`` = (started, direction, t_last, v_last).
    """
    if state[0] == 0.0:
        state[0] = 1.0
        state[1] = 0.0
        state[2] = t
        state[3] = v
        return _tp_push(buf, n, t, v)
    if v != state[3]:
        d = 1.0 if v > state[3] else -1.0
        if state[1] != 0.0 and d != state[1]:
            buf, n = _tp_push(buf, n, state[2], state[3])
        state[1] = d
        state[2] = t
        state[3] = v
    elif force:
        state[2] = t  # inside a plateau: it restarts at the forced point (same value)
    if force:
        buf, n = _tp_push(buf, n, t, v)
    return buf, n


@numba.njit(cache=True)
def _elongation(y, p):
    """Line elongation ``ell`` [m] and its rate [m/s] from the floater state."""
    if p[P_TETHER] == 0.0:
        dzl = y[1] + p[P_L]
        lp = math.sqrt(y[0] * y[0] + dzl * dzl)
        return lp - p[P_L], (y[0] * y[2] + dzl * y[3]) / lp
    return y[1], y[3]


@numba.njit(cache=True)
def _force_rate(p, y, dy, elld, lock, contact):
    """Time derivative of the unit's force ``K ell + f(ell')`` on a taut line [N/s].

    ``dy`` is the state derivative at ``y`` (accelerations in ``dy[2:4]``).
    """
    if p[P_TETHER] == 0.0:
        dzl = y[1] + p[P_L]
        lp = math.sqrt(y[0] * y[0] + dzl * dzl)
        elldd = (y[2] * y[2] + y[3] * y[3] + y[0] * dy[2] + dzl * dy[3] - elld * elld) / lp
    else:
        elldd = dy[3]
    if p[P_N] == 1.0:
        slope = p[P_C]
    else:
        slope = p[P_N] * p[P_C] * abs(elld) ** (p[P_N] - 1.0) if elld != 0.0 else 0.0
    if contact != 0 and p[P_STOP_LAW] == 1.0:
        slope += p[P_C_STOP]
    if lock == 1:
        slope += p[P_C_LOCK]
    return p[P_K] * elld + slope * elldd


@numba.njit(cache=True)
def _stroke_state(y, p, slack, lock, contact):
    """PTO stroke and its rate from the state alone (as :func:`forces` defines them)."""
    s = y[4]
    ell, elld = _elongation(y, p)
    if p[P_KT] > 0.0:
        tension = p[P_KT] * (ell - s) + p[P_FP]
        if tension < 0.0:
            tension = 0.0
        return s, _slack_rate(p, s, 1 if lock == 1 else (2 if lock == 2 else 0), tension, contact)
    if slack == 1:
        return s, _slack_rate(p, s, lock, 0.0, contact)
    if lock == 2:
        return ell, 0.0
    return ell, elld


@numba.njit(cache=True)
def _hermite(a, b, c, d, u):
    return a + u * (b + u * (c + u * d))


@numba.njit(cache=True)
def _crossing(q0, qd0, q1, qd1, h, level, sign):
    """First fraction ``u`` in (0, 1] of a step at which the stroke crosses ``level``.

    The stroke over the step is the cubic Hermite interpolant of its values and rates at
    both ends (error O(h^4), the order of the RK4 step itself). ``sign`` = +1 looks for
    an upward crossing (``q - level`` from <= 0 to > 0), -1 for a downward one. Each
    monotone piece of the cubic is checked in turn, so a graze (in and out within the
    step) is found too. Returns -1 if there is none.
    """
    a = sign * (q0 - level)
    b = sign * h * qd0
    c = sign * (3.0 * (q1 - q0) - 2.0 * h * qd0 - h * qd1)
    d = sign * (2.0 * (q0 - q1) + h * qd0 + h * qd1)
    # interior extrema of the cubic: roots of b + 2 c u + 3 d u^2
    r1 = 2.0
    r2 = 2.0
    if d != 0.0:
        disc = c * c - 3.0 * d * b
        if disc >= 0.0:
            sq = math.sqrt(disc)
            qq = -(c + math.copysign(sq, c))
            x1 = qq / (3.0 * d)
            x2 = b / qq if qq != 0.0 else 2.0
            r1 = min(x1, x2)
            r2 = max(x1, x2)
    elif c != 0.0:
        r1 = -b / (2.0 * c)
    lo = 0.0
    glo = a
    for k in range(3):
        hi = r1 if k == 0 else (r2 if k == 1 else 1.0)
        if hi <= lo or hi > 1.0:
            if k < 2:
                continue
            hi = 1.0
        ghi = _hermite(a, b, c, d, hi)
        if glo <= 0.0 < ghi:
            x0 = lo
            x1b = hi
            for _ in range(60):
                mid = 0.5 * (x0 + x1b)
                if _hermite(a, b, c, d, mid) > 0.0:
                    x1b = mid
                else:
                    x0 = mid
                if x1b - x0 < 1e-13:
                    break
            if x1b > 1e-9:
                return x1b
            # a crossing at the very start is the switch that made this point (the state
            # sits on the level): not a new one
        lo = hi
        glo = ghi
        if lo >= 1.0:
            break
    return -1.0


@numba.njit(cache=True)
def integrate(n_steps, dt, fex, y0, p, ss_a, ss_b, ss_c, nsx, vol, out, out_every, stats, lock_schedule, events, tp):
    """Classic RK4 with the state-space radiation model, end stops, slack line and locks.

    Away from events each step is one RK4 step of ``dt``. A step that starts with a stop
    engaged or about to engage, the line slack or nearly so, or a damper lock, is split into
    sub-steps of at most ``p[P_DT_FINE]`` (local sub-stepping, so a stiff contact neither
    blows up nor needs a globally tiny step); excitation inside the step is the quadratic
    through its three half-step samples. Switches of the line state (taut / slack) and of
    the spring-damper contact are taken at (sub-)step boundaries.

    The damper end stop (the study's law: a 5e7 N s/m damper engaged beyond the stop)
    switches a force of order 100 MN on and off, so its switch is *located* instead:
    each (sub-)step is integrated with the contact state held; if the stroke crossed a
    stop during it (cubic Hermite interpolation of the stroke and its rate at both ends,
    :func:`_crossing`), the step is redone up to the crossing, the contact switched there
    and the rest of the step integrated in the new state (sub-stepped while engaged). No
    RK4 stage then straddles the switch, and the steps away from the stops stay ``dt``.

    Every evaluated tension (each step and sub-step start, and the value just before a
    located switch) is one point of the record's history; its turning points (local
    maxima and minima, with their times), the first and the last point and the point at
    the summary start go into ``tp`` whatever the output step, so that the counts and
    extremes of the record see the contact and slack peaks.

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
    ss_a, ss_b, ss_c : numpy.ndarray
        Block-diagonal radiation state space, shapes (n_s, n_s), (n_s,), (n_s,); the first
        ``nsx`` states belong to surge.
    vol : numpy.ndarray
        Submerged-volume table, shape (n_table,) [m^3].
    out : numpy.ndarray
        Output, shape (n_steps // out_every + 1, N_OUT).
    stats : numpy.ndarray
        Running statistics, shape (N_STATS,), filled in place (``S_*`` slots).
    lock_schedule : numpy.ndarray
        PTO lock per step (0 free, 1 locked), shape (n_steps + 1,) (int8).
    events : numpy.ndarray
        Event table, shape (max_events, N_EVENT_COLS), filled in place.
    tp : numpy.ndarray
        Turning-point buffer, shape (n_tp_capacity, 2) (time [s], tension [N]); grown
        (a new array returned) when full.

    Returns
    -------
    status : int
        -1 on success, else the step at which the state became non-finite or ran away
        (the failed state is in ``stats[S_FAIL:S_FAIL + 4]``).
    tp : numpy.ndarray
        The turning-point buffer (``tp`` or its grown copy); rows ``[:n_tp]`` hold the
        points in evaluation order (time non-decreasing; a located switch gives two
        points at one time).
    n_tp : int
        Number of points stored.
    """
    n = y0.shape[0]
    y = y0.copy()
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    ysave = np.empty(n)
    extra = np.zeros(9)
    scratch = np.zeros(9)
    pre = np.zeros(9)
    prev = np.full(6, np.nan)  # time and powers of the previous (sub-)step, for trapezoidal energies
    tp_state = np.zeros(4)
    n_tp = 0
    zmax = p[P_ZMAX]
    start = int(p[P_SUM_FROM])
    t_from = start * dt
    stats[:] = 0.0
    stats[S_MAX] = -1e300
    stats[S_MIN] = 1e300
    fp = p[P_FP]
    dt_fine = p[P_DT_FINE]
    after = p[P_EVENT_AFTER]
    lock_mode = int(p[P_LOCK_MODE])
    locate = p[P_STOP_LAW] == 1.0  # damper stops: switches located, contact state held
    slack = 0
    contact = 0
    prev_engaged = 0
    prev_lock = 0
    ev_stop = -1
    ev_slack = -1
    first_active = 0
    if not (lock_mode == 1 or p[P_STOP_LAW] != 0.0 or p[P_KT] > 0.0):
        dt_fine = dt
    for step in range(n_steps + 1):
        j = 2 * step
        lock = lock_mode * int(lock_schedule[step]) if lock_mode > 0 else 0
        if lock == 2 and prev_lock == 0 and slack == 0 and p[P_KT] == 0.0:
            # kinematic lock: the stroke stops at once; the kinetic energy along the line is lost
            lost = _plastic_stop(y, p)
            if step >= start:
                stats[S_E_STOP] += lost
        prev_lock = lock
        _deriv(y, fex[j, 0], fex[j, 1], slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, extra)
        if step % out_every == 0:
            k = step // out_every
            out[k, 0] = y[0]
            out[k, 1] = y[1]
            out[k, 2] = extra[0]
            out[k, 3] = extra[2]
            out[k, 4] = extra[3]
            pe = p[P_LOSS] * extra[3]
            out[k, 5] = pe if pe < p[P_RATED] else p[P_RATED]
            out[k, 6] = extra[4]
            out[k, 7] = extra[5] + 2.0 * slack
        if step == n_steps:
            tension = extra[2]
            if step >= start:
                if tension > stats[S_MAX]:
                    stats[S_MAX] = tension
                    stats[S_T_MAX] = step * dt
                if tension < stats[S_MIN]:
                    stats[S_MIN] = tension
                    stats[S_T_MIN] = step * dt
                _energy(stats, prev, extra, step * dt, p)
            tp, n_tp = _tp_track(tp, n_tp, tp_state, step * dt, tension, True)
            break
        # sub-stepping decision
        q = extra[0]
        qd = extra[1]
        n_sub = 1
        if dt_fine < dt:
            near = slack == 1 or extra[5] != 0.0 or lock == 1 or extra[2] < 0.25 * fp or p[P_KT] > 0.0
            if p[P_STOP_LAW] == 2.0:
                reach = 2.0 * abs(qd) * dt + 0.02
                if q + reach > p[P_Q_UP] or q - reach < p[P_Q_LO]:
                    near = True
            if lock_mode == 1 and lock_schedule[step + 1] != lock_schedule[step]:
                near = True
            if near:
                n_sub = int(math.ceil(dt / dt_fine))
        h = dt / n_sub
        # the step as a sequence of intervals [u0, u1] (fractions of the step): the regular
        # grid of n_sub sub-steps, or, after a located switch, the rest of the step re-planned
        sub = 0
        regular = True
        u = 0.0
        n_switch = 0
        evaluated = True  # k1 and extra hold the derivative at the interval start
        while True:
            if regular:
                t = step * dt + sub * h
                u0 = sub / n_sub
                um = (sub + 0.5) / n_sub
                u1 = (sub + 1.0) / n_sub
                hh = h
            else:
                t = step * dt + u * dt
                u0 = u
                if not evaluated:
                    _deriv(y, _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u0),
                           _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u0),
                           slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, extra)
                    evaluated = True
                need = (slack == 1 or contact != 0 or lock == 1 or extra[2] < 0.25 * fp or p[P_KT] > 0.0
                        or (lock_mode == 1 and lock_schedule[step + 1] != lock_schedule[step]))
                n_rem = 1
                if need and dt_fine < dt:
                    n_rem = max(1, int(math.ceil((1.0 - u) * dt / dt_fine - 1e-9)))
                u1 = 1.0 if n_rem == 1 else u + (1.0 - u) / n_rem
                um = 0.5 * (u0 + u1)
                hh = (u1 - u0) * dt
            if not evaluated:
                _deriv(y, _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u0), _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u0),
                       slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, extra)
            evaluated = False
            tension = extra[2]
            engaged = int(extra[5])
            slack0 = slack
            tension0 = tension
            # extremes and trapezoidal energies on every (sub-)step point
            if step >= start:
                if tension > stats[S_MAX]:
                    stats[S_MAX] = tension
                    stats[S_T_MAX] = t
                if tension < stats[S_MIN]:
                    stats[S_MIN] = tension
                    stats[S_T_MIN] = t
                _energy(stats, prev, extra, t, p)
            tp, n_tp = _tp_track(tp, n_tp, tp_state, t, tension, step == start and u0 == 0.0)
            # events: stop engagement
            if engaged != prev_engaged:
                if ev_stop >= 0 and ev_stop < events.shape[0]:
                    events[ev_stop, 2] = t
                ev_stop = -1
                if engaged != 0:
                    if t >= t_from:
                        if engaged > 0:
                            stats[S_HITS_UP] += 1.0
                        else:
                            stats[S_HITS_LO] += 1.0
                        # the tension jump of a damper stop entered at rate q' (model property)
                        entry = fp + p[P_K] * extra[0] + _pto_force(p, extra[1]) + (
                            p[P_C_STOP] * extra[1] if p[P_STOP_LAW] == 1.0 else 0.0)
                        if entry < 0.0:
                            entry = 0.0
                        if entry > stats[S_MAX_ENTRY] and engaged > 0:
                            stats[S_MAX_ENTRY] = entry
                        ev_stop = _open_event(events, stats, float(engaged), t, entry)
                prev_engaged = engaged
            # peaks of open events and of those closed less than `after` ago
            last = min(int(stats[S_N_EVENTS]), events.shape[0])
            while first_active < last and events[first_active, 2] >= 0.0 and events[first_active, 2] + after < t:
                first_active += 1
            for e in range(first_active, last):
                if events[e, 2] < 0.0 or t <= events[e, 2] + after:
                    if tension > events[e, 3]:
                        events[e, 3] = tension
                        events[e, 4] = t
            if locate:
                for i in range(n):
                    ysave[i] = y[i]
                q0 = extra[0]
                qd0 = extra[1]
            bad = _rk4(y, hh,
                       _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], um), _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], um),
                       _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u1), _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u1),
                       slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4, tmp, extra, scratch)
            u_end = u1
            tighten = False
            loosen = False
            if locate and not bad:
                q1, qd1 = _stroke_state(y, p, slack, lock, contact)
                new_contact = contact
                theta = -1.0
                if n_switch < 16:
                    if contact == 0:
                        th_up = _crossing(q0, qd0, q1, qd1, hh, p[P_Q_UP], 1.0)
                        th_lo = _crossing(q0, qd0, q1, qd1, hh, p[P_Q_LO], -1.0)
                        if th_up > 0.0 and (th_lo < 0.0 or th_up <= th_lo):
                            theta = th_up
                            new_contact = 1
                        elif th_lo > 0.0:
                            theta = th_lo
                            new_contact = -1
                    elif contact == 1:
                        theta = _crossing(q0, qd0, q1, qd1, hh, p[P_Q_UP], -1.0)
                        new_contact = 0
                    else:
                        theta = _crossing(q0, qd0, q1, qd1, hh, p[P_Q_LO], 1.0)
                        new_contact = 0
                    if slack == 0 and lock != 2 and p[P_KT] == 0.0:
                        # the taut line goes slack where the unit's force F_p + f crosses zero downwards
                        e1, ed1 = _elongation(y, p)
                        f1, fs1, en1 = _line_resistance(p, e1, ed1, lock, contact)
                        if fp + f1 < 0.0:
                            f0, fs0, en0 = _line_resistance(p, q0, qd0, lock, contact)
                            _deriv(y, _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u1),
                                   _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u1),
                                   slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k2, pre)
                            r0 = _force_rate(p, ysave, k1, qd0, lock, contact)
                            r1 = _force_rate(p, y, k2, ed1, lock, contact)
                            th_s = _crossing(-(fp + f0), -r0, -(fp + f1), -r1, hh, 0.0, 1.0)
                            if th_s > 0.0 and (theta < 0.0 or th_s < theta):
                                theta = th_s
                                new_contact = contact
                                loosen = True
                    if slack == 1 and p[P_KT] == 0.0:
                        # the slack line re-tightens where ell - s crosses zero upwards
                        e0, ed0 = _elongation(ysave, p)
                        e1, ed1 = _elongation(y, p)
                        th_t = _crossing(e0 - q0, ed0 - qd0, e1 - q1, ed1 - qd1, hh, 0.0, 1.0)
                        if th_t > 0.0 and (theta < 0.0 or th_t < theta):
                            theta = th_t
                            new_contact = contact
                            tighten = True
                            loosen = False
                else:
                    # switch cap reached in this step: take the switch at the (sub-)step end
                    new_contact = 1 if q1 > p[P_Q_UP] else (-1 if q1 < p[P_Q_LO] else 0)
                    if new_contact != contact:
                        theta = 1.0
                if theta > 0.0:
                    if theta < 1.0:
                        # redo the step up to the crossing (k1 still holds the derivative at its start)
                        u_end = u0 + theta * (u1 - u0)
                        for i in range(n):
                            y[i] = ysave[i]
                        bad = _rk4(y, (u_end - u0) * dt,
                                   _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], 0.5 * (u0 + u_end)),
                                   _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], 0.5 * (u0 + u_end)),
                                   _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u_end),
                                   _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u_end),
                                   slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4, tmp, extra,
                                   scratch)
                    if not bad:
                        # the history point just before the switch: closes the energy trapezoid
                        # and may be a turning point (leaving a stop)
                        t_sw = step * dt + u_end * dt
                        _deriv(y, _quad(fex[j, 0], fex[j + 1, 0], fex[j + 2, 0], u_end),
                               _quad(fex[j, 1], fex[j + 1, 1], fex[j + 2, 1], u_end),
                               slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k2, pre)
                        tension = pre[2]
                        if step >= start:
                            if tension > stats[S_MAX]:
                                stats[S_MAX] = tension
                                stats[S_T_MAX] = t_sw
                            if tension < stats[S_MIN]:
                                stats[S_MIN] = tension
                                stats[S_T_MIN] = t_sw
                            _energy(stats, prev, pre, t_sw, p)
                        tp, n_tp = _tp_track(tp, n_tp, tp_state, t_sw, tension, False)
                        for e in range(first_active, last):
                            if events[e, 2] < 0.0 or t_sw <= events[e, 2] + after:
                                if tension > events[e, 3]:
                                    events[e, 3] = tension
                                    events[e, 4] = t_sw
                        contact = new_contact
                        n_switch += 1
                        regular = False
            # the rectangle rule over the interval actually taken (a located switch shortens it)
            if step >= start:
                w = hh if u_end == u1 else (u_end - u0) * dt
                stats[S_N] += w
                stats[S_SUM] += tension0 * w
                stats[S_SUM2] += tension0 * tension0 * w
                if slack0 == 1:
                    stats[S_SLACK_STEPS] += w
                if engaged != 0:
                    stats[S_ENGAGED_STEPS] += w
                stats[S_SPAN] += w
            if bad or abs(y[0]) > zmax or abs(y[1]) > zmax:
                for i in range(4):
                    stats[S_FAIL + i] = y[i]
                return step + 1, tp, n_tp
            # line state switches at the end of the (sub-)step
            if p[P_TETHER] == 0.0:
                dzl = y[1] + p[P_L]
                lp = math.sqrt(y[0] * y[0] + dzl * dzl)
                ell = lp - p[P_L]
                elld = (y[0] * y[2] + dzl * y[3]) / lp
            else:
                ell = y[1]
                elld = y[3]
            t_end = step * dt + u_end * dt if not regular else t + h
            if p[P_KT] > 0.0:
                # elastic tether: slack while the tether is shorter than its unstretched length
                now_slack = 1 if p[P_KT] * (ell - y[4]) + fp <= 0.0 else 0
                if now_slack == 1 and slack == 0:
                    if t_end >= t_from:
                        stats[S_SLACK_EVENTS] += 1.0
                        ev_slack = _open_event(events, stats, 2.0, t_end, 0.0)
                elif now_slack == 0 and slack == 1:
                    if ev_slack >= 0 and ev_slack < events.shape[0]:
                        events[ev_slack, 2] = t_end
                    ev_slack = -1
                slack = now_slack
            elif slack == 0:
                if lock == 2:
                    if ell < y[4] - 1e-6:  # the locked line goes slack as the floater moves in
                        slack = 1
                        if t_end >= t_from:
                            stats[S_SLACK_EVENTS] += 1.0
                            ev_slack = _open_event(events, stats, 2.0, t_end, 0.0)
                    elif p[P_TETHER] == 0.0:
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
                else:
                    f, fs, e = _line_resistance(p, ell, elld, lock, contact)
                    if fp + f < 0.0 or loosen:
                        slack = 1
                        if t_end >= t_from:
                            stats[S_SLACK_EVENTS] += 1.0
                            ev_slack = _open_event(events, stats, 2.0, t_end, 0.0)
                    y[4] = ell
            elif ell >= y[4] or tighten:
                slack = 0
                y[4] = ell
                if lock == 2:
                    # re-tightening on a locked translator: a rigid (plastic) impact
                    lost = _plastic_stop(y, p)
                    if t_end >= t_from:
                        stats[S_E_STOP] += lost
                if ev_slack >= 0 and ev_slack < events.shape[0]:
                    events[ev_slack, 2] = t_end
                ev_slack = -1
            if regular:
                sub += 1
                if sub >= n_sub:
                    break
            else:
                u = u_end
                if u >= 1.0:
                    break
    for e in range(min(int(stats[S_N_EVENTS]), events.shape[0])):
        if events[e, 2] < 0.0:
            events[e, 2] = n_steps * dt
    return -1, tp, n_tp


def kernel_on_grid(hydro, step: float, n_steps: int) -> np.ndarray:
    """Retardation kernels sampled at ``step`` for direct convolution.

    Returns
    -------
    numpy.ndarray
        Shape (n_k, 2) [N/m], ``n_k`` covering the hydro model's kernel duration (or the
        record, if shorter); columns surge, heave.
    """
    from .radiation import retardation_kernel

    horizon = min(hydro.kernel_time[-1], 2 * n_steps * step)
    t = np.arange(0.0, horizon + 0.5 * step, step)
    return np.column_stack([retardation_kernel(hydro.omega, hydro.radiation_damping[:, j], t) for j in range(2)])


def integrate_convolution(n_steps, dt, fex, y0, p, kernel, vol, out, out_every, stats, tp):
    """Reference RK4 with the radiation memory by direct convolution (plain Python).

    Same physics as :func:`integrate` (it calls the same :func:`forces`, uncompiled). The
    memory at a stage time ``tau = t_n + h`` is the trapezoidal sum over the stored
    full-step velocities plus the partial interval ``[t_n, tau]`` with the stage velocity:
    ``mu(tau) = dt sum'' k(tau - t_k) v_k + (h / 2) (k(h) v_n + k(0) v_stage)``.
    ``kernel`` is sampled at ``dt / 2`` (shape (n_k, 2)). Arguments and return values as
    :func:`integrate` (``y0`` holds only ``(x, z, x', z')``). Taut line without end stops
    or locks: the reference of the radiation model, not of the contact logic.
    """
    track = _tp_track.py_func
    tp_state = np.zeros(4)
    n_tp = 0
    f = forces.py_func
    nk = kernel.shape[0]
    n_hist = (nk - 1) // 2 + 1  # full steps the kernel spans
    kx_full = kernel[0::2, 0]
    kz_full = kernel[0::2, 1]
    kx_half = kernel[1::2, 0]
    kz_half = kernel[1::2, 1]
    vx_hist = np.zeros(n_steps + 1)
    vz_hist = np.zeros(n_steps + 1)
    y = np.array(y0, dtype=float)
    zmax = p[P_ZMAX]
    start = int(p[P_SUM_FROM])
    stats[:] = 0.0
    stats[S_MAX] = -1e300
    stats[S_MIN] = 1e300

    def memory(n, h_index, vx_s, vz_s):
        # h_index: 0 (tau = t_n), 1 (t_n + dt/2), 2 (t_n + dt)
        lo = max(0, n - n_hist + 1)
        vxh = vx_hist[lo : n + 1][::-1]
        vzh = vz_hist[lo : n + 1][::-1]
        m = len(vxh)
        if h_index == 1:
            kx, kz = kx_half[:m], kz_half[:m]
        else:
            off = h_index // 2
            kx, kz = kx_full[off : off + m], kz_full[off : off + m]
            m = min(m, len(kx))
            vxh, vzh = vxh[:m], vzh[:m]
        if n == 0:
            mux = muz = 0.0
        else:
            w = np.full(len(kx), dt)
            w[0] = 0.5 * dt
            if lo == 0 and len(kx) == n + 1:
                w[-1] = 0.5 * dt
            mux = float(np.dot(w * kx, vxh[: len(kx)]))
            muz = float(np.dot(w * kz, vzh[: len(kz)]))
        if h_index:
            hh = 0.5 * dt * h_index
            kxh = kernel[h_index, 0]
            kzh = kernel[h_index, 1]
            mux += 0.5 * hh * (kxh * vx_hist[n] + kernel[0, 0] * vx_s)
            muz += 0.5 * hh * (kzh * vz_hist[n] + kernel[0, 1] * vz_s)
        return mux, muz

    def deriv(state, n, h_index, fx, fz):
        mux, muz = memory(n, h_index, state[2], state[3])
        ax, az, sd, ell, elld, tension, power, fstop, engaged = f(
            state[0], state[1], state[2], state[3], 0.0, mux, muz, fx, fz, 0, 0, 0, p, vol
        )
        return np.array([state[2], state[3], ax, az]), ell, tension, power

    for step in range(n_steps + 1):
        j = 2 * step
        vx_hist[step] = y[2]
        vz_hist[step] = y[3]
        k1, ell, tension, power = deriv(y, step, 0, fex[j, 0], fex[j, 1])
        if step % out_every == 0:
            out[step // out_every, :6] = (y[0], y[1], ell, tension, power, power)
        tp, n_tp = track(tp, n_tp, tp_state, step * dt, tension, step == start or step == n_steps)
        if step >= start:
            w = dt if step < n_steps else 0.0
            stats[S_N] += w
            stats[S_SUM] += tension * w
            stats[S_SUM2] += tension * tension * w
            stats[S_SPAN] += w
            stats[S_ENERGY] += power * w
            stats[S_EFFECTIVE] += power * w
            if tension > stats[S_MAX]:
                stats[S_MAX], stats[S_T_MAX] = tension, step * dt
            if tension < stats[S_MIN]:
                stats[S_MIN], stats[S_T_MIN] = tension, step * dt
        if step == n_steps:
            break
        k2, *_ = deriv(y + 0.5 * dt * k1, step, 1, fex[j + 1, 0], fex[j + 1, 1])
        k3, *_ = deriv(y + 0.5 * dt * k2, step, 1, fex[j + 1, 0], fex[j + 1, 1])
        k4, *_ = deriv(y + dt * k3, step, 2, fex[j + 2, 0], fex[j + 2, 1])
        y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(y)) or abs(y[0]) > zmax or abs(y[1]) > zmax:
            stats[S_FAIL : S_FAIL + 4] = y[:4]
            return step + 1, tp, n_tp
    return -1, tp, n_tp
