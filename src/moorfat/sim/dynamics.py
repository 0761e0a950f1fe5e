"""The model's right-hand side: tether, power unit, end stops, locks, hydrostatics, radiation.

Compiled (numba) functions on scalars and the parameter vector ``p`` (its slots are the
``P_*`` constants below, filled by :func:`moorfat.sim.simulation._parameters`):

* :func:`forces`: accelerations and line quantities of one state -- the coupled (or
  decoupled) tether geometry, the massless translator of the power unit (spring, PTO
  damper, end stops, latching locks) taut, slack or behind an elastic tether, and the
  hydrostatic force; the one place the physics lives (see :mod:`moorfat.sim.simulation`);
* :func:`derivative`: the state derivative with the radiation state space, and
  :func:`rk4_step`, one classic RK4 step; :func:`etd_step`, the same step with the
  translator stroke of an elastic tether integrated exponentially (ETD-RK4, its stiff
  linear mode exact);
* the power unit's laws (:func:`pto_force`, :func:`stop_force`, :func:`line_resistance`,
  :func:`slack_rate`), the plastic impact of a kinematic lock (:func:`plastic_stop`) and
  the line kinematics the integrator's event location needs (:func:`elongation`,
  :func:`stroke_state`, :func:`force_rate`).

:func:`moorfat.sim.integrator.integrate` steps these; the reference integrator
(:mod:`moorfat.sim.reference_integrator`) calls :func:`forces` uncompiled.
"""

from __future__ import annotations

import math

import numba

# parameter-vector slots
P_MX, P_MZ, P_K, P_C, P_N, P_FP, P_L, P_TETHER, P_HYD, P_RHOG, P_V0, P_SLIN, P_H0 = range(13)
P_HLO, P_DH, P_ZMAX, P_SUM_FROM = 13, 14, 15, 16
P_DX, P_DZ = 17, 18  # direct (passivity) damping of the radiation models [N s/m]
# end stops: law 0 none, 1 damper (the study's), 2 spring-damper contact, 3 progressive spring
P_STOP_LAW, P_Q_UP, P_Q_LO, P_C_STOP, P_K_CONTACT, P_C_CONTACT = 19, 20, 21, 22, 23, 24
P_DT_FINE = 25  # sub-step used near and during contact, slack and damper locks [s]
P_LOCK_MODE, P_C_LOCK = 26, 27  # latching: 0 none, 1 damper lock, 2 kinematic lock
P_LOSS, P_RATED = 28, 29  # effective power = min(loss * P, rated) [-], [W]
P_EVENT_AFTER = 30  # snatch peak window after an event ends [s]
P_Q_BOTTOM = 31  # the lower stop fully compressed: the translator cannot go below [m]
P_KT = 32  # elastic tether: axial stiffness EA / L [N/m]; 0 = inextensible
P_DT_LINE = 33  # elastic tether away from contacts: the sub-step of the line's own stiff mode [s]
# law 3, the progressive stop: its force-compression table (n rows; compressions [m], then
# forces [N]); P_K_CONTACT holds its last slope and P_C_CONTACT its damping
P_STOP_N, P_STOP_TABLE = 34, 35
STOP_TABLE_ROWS = 8
# 1: an elastic tether's translator mode is integrated exactly away from contacts (ETD-RK4,
# :func:`etd_step`; a linear PTO and no damper stop); 0: RK4 sub-steps of P_DT_LINE
P_LINE_EXACT = P_STOP_TABLE + 2 * STOP_TABLE_ROWS
# with P_LINE_EXACT and a spring or progressive stop: the sub-step of the taut line near and
# at a stop, each one ETD-RK4 step with the translator's rate there (:func:`stop_lambda`);
# 0: RK4 sub-steps of P_DT_FINE there
P_DT_STOP = P_LINE_EXACT + 1
N_PARAMS = P_DT_STOP + 1


@numba.njit(cache=True, error_model="numpy")
def pto_force(p, qd):
    """PTO damper force ``C |q'|^n sign(q')`` [N] at stroke rate ``qd`` [m/s]."""
    if p[P_N] == 1.0:
        return p[P_C] * qd
    return p[P_C] * math.copysign(abs(qd) ** p[P_N], qd)


@numba.njit(cache=True, error_model="numpy", inline="always")
def stop_row(p, d):
    """Row ``i`` (1 .. n - 1) of the progressive stop's table whose segment ``[c_{i-1}, c_i]``
    holds the compression ``d`` [m] (the last one beyond the table)."""
    n = int(p[P_STOP_N])
    for i in range(1, n):
        if d <= p[P_STOP_TABLE + i]:
            return i
    return n - 1


@numba.njit(cache=True, error_model="numpy")
def stop_spring(p, d):
    """Spring force of a compressed stop [N] at compression ``d > 0`` [m] (laws 2 and 3).

    Law 2: ``k_c d``. Law 3: the progressive table (piecewise linear, the last slope
    beyond its last row, :func:`stop_row`).
    """
    if p[P_STOP_LAW] != 3.0:
        return p[P_K_CONTACT] * d
    c0 = P_STOP_TABLE
    f0 = P_STOP_TABLE + STOP_TABLE_ROWS
    i = stop_row(p, d)
    w = (d - p[c0 + i - 1]) / (p[c0 + i] - p[c0 + i - 1])
    return p[f0 + i - 1] + w * (p[f0 + i] - p[f0 + i - 1])


@numba.njit(cache=True, error_model="numpy")
def stop_slope(p, d):
    """Stiffness of a compressed stop [N/m] at compression ``d > 0`` [m] (laws 2 and 3: the
    slope of :func:`stop_spring` there, the last one beyond the table)."""
    if p[P_STOP_LAW] != 3.0:
        return p[P_K_CONTACT]
    c0 = P_STOP_TABLE
    f0 = P_STOP_TABLE + STOP_TABLE_ROWS
    i = stop_row(p, d)
    return (p[f0 + i] - p[f0 + i - 1]) / (p[c0 + i] - p[c0 + i - 1])


@numba.njit(cache=True, error_model="numpy")
def stop_lambda(p, q, fstop):
    """Rate [1/s] of an elastic tether's translator mode at stroke ``q`` [m] with the stop force ``fstop`` [N].

    Free: ``(EA/L + K) / C``; pressed on a spring or progressive stop (``fstop`` not 0):
    ``(EA/L + K + k_stop) / (C + c_stop)``, ``k_stop`` the stop's slope at its compression
    (:func:`stop_slope`). The linear part of the stretch's rate there
    (:func:`etd_step`); the stop force is linear in the stroke within a table row.
    """
    kt = p[P_KT] + p[P_K]
    if fstop == 0.0:
        return kt / p[P_C]
    d = q - p[P_Q_UP] if fstop > 0.0 else p[P_Q_LO] - q
    return (kt + stop_slope(p, d)) / (p[P_C] + p[P_C_CONTACT])


@numba.njit(cache=True, error_model="numpy")
def stop_force(p, q, qd, contact):
    """End-stop force on the translator (adds to the line tension) and engaged flag.

    The damper law (``P_STOP_LAW`` 1) switches a force of order 100 MN on and off at the
    stop: its engagement is the integrator's held ``contact`` state (+1 upper, -1 lower,
    0 none), switched only at located stop crossings, so that no RK4 stage straddles the
    switch. The spring-damper contact and the progressive stop are continuous in the
    penetration and decided by the position ``q`` itself (:func:`stop_spring`, with the
    damping ``P_C_CONTACT``; the contact never pulls).
    """
    law = p[P_STOP_LAW]
    if law == 0.0:
        return 0.0, 0
    if law == 1.0:
        if contact != 0:
            return p[P_C_STOP] * qd, contact
        return 0.0, 0
    if q > p[P_Q_UP]:
        f = stop_spring(p, q - p[P_Q_UP]) + p[P_C_CONTACT] * qd
        return (f if f > 0.0 else 0.0), 1
    if q < p[P_Q_LO]:
        f = -stop_spring(p, p[P_Q_LO] - q) + p[P_C_CONTACT] * qd
        return (f if f < 0.0 else 0.0), -1
    return 0.0, 0


@numba.njit(cache=True, error_model="numpy")
def line_resistance(p, q, qd, lock, contact):
    """Force of the power unit on the line beyond the pretension: spring, PTO, stops, lock."""
    fstop, engaged = stop_force(p, q, qd, contact)
    flock = p[P_C_LOCK] * qd if lock == 1 else 0.0
    return p[P_K] * q + pto_force(p, qd) + fstop + flock, fstop, engaged


@numba.njit(cache=True, error_model="numpy")
def slack_rate(p, s, lock, tension, contact):
    """Translator speed: F_p + K s + PTO + stops + lock = T (massless translator).

    ``T = 0`` while the line is slack; with an elastic tether ``T`` is the tether force.
    ``contact`` is the held damper-stop state (see :func:`stop_force`).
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
            pen = stop_spring(p, s - p[P_Q_UP])
            v = (r - pen) / (c + p[P_C_CONTACT])
            return v if pen + p[P_C_CONTACT] * v >= 0.0 else r / c
        pen = stop_spring(p, p[P_Q_LO] - s)
        v = (r + pen) / (c + p[P_C_CONTACT])
        return v if -pen + p[P_C_CONTACT] * v <= 0.0 else r / c
    lo, hi = -100.0, 100.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        f, fs, e = line_resistance(p, s, mid, lock, contact)
        if p[P_FP] + f > tension:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


@numba.njit(cache=True, error_model="numpy")
def forces(x, z, vx, vz, s, mu_x, mu_z, fx, fz, slack, lock, contact, p, vol):
    """Accelerations and line quantities for one state.

    ``slack`` = 1 while the line is slack (the translator then moves on its own, massless,
    at the rate returned); ``lock`` = 1 damper lock, 2 kinematic lock (stroke held: the
    floater moves on the circle about the seabed unit, or with heave held if decoupled);
    ``contact`` the held damper-stop engagement (+1 upper, -1 lower, 0 none; only the
    damper law reads it, see :func:`stop_force`).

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
        sd = slack_rate(p, s, 1 if lock == 1 else (2 if lock == 2 else 0), tension, contact)
        q, qd = s, sd
        f, fstop, engaged = line_resistance(p, q, qd, lock if lock == 1 else 0, contact)
    elif slack == 1:
        sd = slack_rate(p, s, lock, 0.0, contact)
        q, qd = s, sd
        f, fstop, engaged = line_resistance(p, q, qd, lock, contact)
        tension = 0.0
    else:
        q, qd = ell, elld
        sd = elld
        f, fstop, engaged = line_resistance(p, q, qd, lock, contact)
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
        power = pto_force(p, qd) * qd
    return ax, az, sd, q, qd, tension, power, fstop, engaged


@numba.njit(cache=True, error_model="numpy")
def derivative(y, fx, fz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, dy, extra):
    """State derivative ``dy`` of ``y = (x, z, x', z', s, radiation states...)`` (filled in place).

    ``fx``, ``fz``: excitation [N]; ``ss_a``, ``ss_b``, ``ss_c``: the block-diagonal
    radiation state space (first ``nsx`` states surge). ``extra`` receives the stroke [m],
    its rate [m/s], the tension [N], the PTO power [W], the stop force [N], the engaged
    stop, the excitation, radiated and stop/lock-dissipated powers [W].
    """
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
    f_unit = pto_force(p, qd) + fstop + (p[P_C_LOCK] * qd if lock == 1 else 0.0)
    extra[8] = f_unit * qd - power


@numba.njit(cache=True, error_model="numpy")
def effective_power(p, power):
    """Effective (exported) power ``min(loss_factor P, rated)`` [W] of the absorbed PTO power [W]."""
    pe = p[P_LOSS] * power
    return pe if pe < p[P_RATED] else p[P_RATED]


@numba.njit(cache=True, error_model="numpy")
def stage_quadrature(acc, extra, p, w):
    """Add ``w`` times one RK4 stage's powers and tension moments to ``acc``.

    ``acc`` (shape (7,)): PTO power [W], effective power ``min(loss P, rated)`` [W],
    excitation, radiated and stop/lock powers [W], tension [N] and its square [N^2],
    weighted so that after the four stages of a step it holds their integrals over the
    step (RK4's own quadrature, Simpson's rule on the stages).
    """
    pe = effective_power(p, extra[3])
    acc[0] += w * extra[3]
    acc[1] += w * pe
    acc[2] += w * extra[6]
    acc[3] += w * extra[7]
    acc[4] += w * extra[8]
    acc[5] += w * extra[2]
    acc[6] += w * extra[2] * extra[2]


@numba.njit(cache=True, error_model="numpy")
def rk4_step(y, h, fmx, fmz, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4, tmp, extra,
         scratch, acc):
    """One RK4 step of length h; k1 (and extra) must already hold the derivative at y.

    ``acc`` (shape (7,)) is set to the step's integrals of the powers and tension moments
    (:func:`stage_quadrature`): the energies follow the motion to RK4's order, also
    across a damper-stop spike that decays within a few sub-steps.
    """
    n = y.shape[0]
    for i in range(7):
        acc[i] = 0.0
    stage_quadrature(acc, extra, p, h / 6.0)
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k1[i]
    derivative(tmp, fmx, fmz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k2, scratch)
    stage_quadrature(acc, scratch, p, h / 3.0)
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k2[i]
    derivative(tmp, fmx, fmz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k3, scratch)
    stage_quadrature(acc, scratch, p, h / 3.0)
    for i in range(n):
        tmp[i] = y[i] + h * k3[i]
    derivative(tmp, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k4, scratch)
    stage_quadrature(acc, scratch, p, h / 6.0)
    bad = False
    for i in range(n):
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if not math.isfinite(y[i]):
            bad = True
    return bad


@numba.njit(cache=True, error_model="numpy")
def plastic_stop(y, p):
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


@numba.njit(cache=True, error_model="numpy")
def elongation(y, p):
    """Line elongation ``ell`` [m] and its rate [m/s] from the floater state."""
    if p[P_TETHER] == 0.0:
        dzl = y[1] + p[P_L]
        lp = math.sqrt(y[0] * y[0] + dzl * dzl)
        return lp - p[P_L], (y[0] * y[2] + dzl * y[3]) / lp
    return y[1], y[3]


@numba.njit(cache=True, error_model="numpy", inline="always")
def tension_rate(y, p, dy):
    """Rate of a taut elastic tether's tension ``EA/L (ell' - s')`` [N/s] at state ``y`` (derivative ``dy``)."""
    ell, elld = elongation(y, p)
    return p[P_KT] * (elld - dy[4])


@numba.njit(cache=True, error_model="numpy")
def force_rate(p, y, dy, elld, lock, contact):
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


@numba.njit(cache=True, error_model="numpy")
def stroke_state(y, p, slack, lock, contact):
    """PTO stroke and its rate from the state alone (as :func:`forces` defines them)."""
    s = y[4]
    ell, elld = elongation(y, p)
    if p[P_KT] > 0.0:
        tension = p[P_KT] * (ell - s) + p[P_FP]
        if tension < 0.0:
            tension = 0.0
        return s, slack_rate(p, s, 1 if lock == 1 else (2 if lock == 2 else 0), tension, contact)
    if slack == 1:
        return s, slack_rate(p, s, lock, 0.0, contact)
    if lock == 2:
        return ell, 0.0
    return ell, elld


@numba.njit(cache=True, error_model="numpy")
def _phi123(z):
    """``phi_1, phi_2, phi_3`` of ``z`` (``phi_k(z) = sum_j z^j / (j + k)!``): series near 0, closed form else."""
    if abs(z) < 1.0:
        p1 = 0.0
        p2 = 0.0
        p3 = 0.0
        term = 1.0  # z^j / j!
        for j in range(24):
            # z^j / (j + k)! = term * j! / (j + k)!
            p1 += term / (j + 1.0)
            p2 += term / ((j + 1.0) * (j + 2.0))
            p3 += term / ((j + 1.0) * (j + 2.0) * (j + 3.0))
            term *= z / (j + 1.0)
        return p1, p2, p3
    e = math.exp(z)
    return (e - 1.0) / z, (e - 1.0 - z) / (z * z), (e - 1.0 - z - 0.5 * z * z) / (z * z * z)


@numba.njit(cache=True, error_model="numpy")
def etd_coefficients(lam, h, co):
    """ETD-RK4 coefficients (Cox & Matthews 2002) of the linear part ``s' = -lam s`` over a step ``h`` [s].

    ``co`` (shape (6,)) receives ``e^{-lam h}``, ``e^{-lam h / 2}``, ``(h/2) phi_1(-lam h / 2)``
    and the weights of the final combination ``h (phi_1 - 3 phi_2 + 4 phi_3)``,
    ``h (2 phi_2 - 4 phi_3)``, ``h (4 phi_3 - phi_2)`` at ``z = -lam h``; at ``lam = 0`` they
    are RK4's (1, 1, h/2, h/6, h/3, h/6).
    """
    z = -lam * h
    p1, p2, p3 = _phi123(z)
    q1, q2, q3 = _phi123(0.5 * z)
    co[0] = math.exp(z)
    co[1] = math.exp(0.5 * z)
    co[2] = 0.5 * h * q1
    co[3] = h * (p1 - 3.0 * p2 + 4.0 * p3)
    co[4] = h * (2.0 * p2 - 4.0 * p3)
    co[5] = h * (4.0 * p3 - p2)


@numba.njit(cache=True, error_model="numpy")
def etd_step(y, h, fmx, fmz, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k1, k2, k3, k4, tmp,
             extra, scratch, acc, lam, co):
    """One step of length ``h`` [s]: ETD-RK4 on the tether's stretch, classic RK4 on the rest.

    An elastic tether in series with the massless translator makes the stroke a stiff
    mode: ``s' = (EA/L (ell - s) - K s) / C`` between the stops, rate ``lam = (EA/L + K) / C``.
    The step integrates the tether's stretch ``w = ell - s`` (the tension is ``EA/L w +
    F_p``), whose rate is ``w' = -lam w + g`` with ``g = ell' + K ell / C``: its linear part
    is taken exactly (exponential time differencing, Cox & Matthews 2002, J. Comput. Phys.
    176: 430-455, scheme ETDRK4) and ``g`` (the floater's speed along the line, a slow
    quantity) by the scheme's fourth-order stages; every other state takes RK4's stages
    unchanged (ETDRK4 with a zero linear part), and the stroke at each stage is
    ``ell - w`` of that stage's floater position. On the stroke itself the rest of its rate
    would be ``EA/L ell / C``, which the stages hold at their start: a tension error of
    ``EA/L ell' h / 2`` at the half step, where on the stretch it is ``C ell'' h / 2``
    (``lam`` times smaller relative to the floater's frequency). ``co`` holds
    :func:`etd_coefficients` of ``(lam, h)``; ``k1`` (and ``extra``) the derivative at ``y``;
    ``acc`` the step's integrals as in :func:`rk4_step`. Returns True if the new state is
    not finite.
    """
    n = y.shape[0]
    for i in range(7):
        acc[i] = 0.0
    ell, elld = elongation(y, p)
    w0 = ell - y[4]
    gn = elld - k1[4] + lam * w0
    stage_quadrature(acc, extra, p, h / 6.0)
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k1[i]
    wa = co[1] * w0 + co[2] * gn
    ell, elld = elongation(tmp, p)
    tmp[4] = ell - wa
    derivative(tmp, fmx, fmz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k2, scratch)
    ga = elld - k2[4] + lam * wa
    stage_quadrature(acc, scratch, p, h / 3.0)
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k2[i]
    wb = co[1] * w0 + co[2] * ga
    ell, elld = elongation(tmp, p)
    tmp[4] = ell - wb
    derivative(tmp, fmx, fmz, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k3, scratch)
    gb = elld - k3[4] + lam * wb
    stage_quadrature(acc, scratch, p, h / 3.0)
    for i in range(n):
        tmp[i] = y[i] + h * k3[i]
    wc = co[1] * wa + co[2] * (2.0 * gb - gn)
    ell, elld = elongation(tmp, p)
    tmp[4] = ell - wc
    derivative(tmp, f1x, f1z, slack, lock, contact, p, ss_a, ss_b, ss_c, nsx, vol, k4, scratch)
    gc = elld - k4[4] + lam * wc
    stage_quadrature(acc, scratch, p, h / 6.0)
    bad = False
    for i in range(n):
        if i != 4:
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    ell, elld = elongation(y, p)
    y[4] = ell - (co[0] * w0 + co[3] * gn + co[4] * (ga + gb) + co[5] * gc)
    for i in range(n):
        if not math.isfinite(y[i]):
            bad = True
    return bad
