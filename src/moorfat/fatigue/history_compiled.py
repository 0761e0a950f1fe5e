"""Compiled passes over a record's samples behind :mod:`moorfat.fatigue.counting`.

:func:`merge_history` is the merge of :func:`moorfat.fatigue.counting.tension_history`: a
record's samples from a start time merged with its stored turning points, in one pass over
both (they are sorted): the samples at or after ``t0``, those at the time of a stored point
left out (that point is the same evaluation), each stored point at or after ``t0`` placed
after the samples before it and before the samples after it, stored points at one time in
their order. That is what the NumPy form does with two ``searchsorted`` calls and
``insert``; values are copied, never computed, so the two give the same arrays bit for bit.

:func:`window_steps` is the arithmetic of :func:`moorfat.fatigue.counting.record_window`
(the kept samples and the median of their steps) in one pass: a sampled record's steps
take a few float values, counted in place (a selection when there are many); the median of
positive steps is the same order statistic (or the same mean of two) as NumPy's, so the same
float.

Both need strictly increasing finite sample times (and non-decreasing finite point times)
and return ``None`` for anything else: the caller then takes the NumPy form, which decides
(tests/test_turning_points.py compares the two forms).
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["merge_history", "window_steps"]


@numba.njit(cache=True)
def _increasing(t, strict):  # pragma: no cover - compiled
    """Finite and (strictly) increasing: a NaN fails every comparison, so the ends' finiteness is enough."""
    n = t.size
    if n and not (np.isfinite(t[0]) and np.isfinite(t[n - 1])):
        return False
    for i in range(1, n):
        if strict:
            if not t[i] > t[i - 1]:
                return False
        elif not t[i] >= t[i - 1]:
            return False
    return True


@numba.njit(cache=True)
def _merge(t, x, tt, xt, t0):  # pragma: no cover - compiled (covered through merge_history)
    n = t.size
    m = tt.size
    if not (_increasing(t, True) and _increasing(tt, False)):
        return False, t[:0], x[:0]
    a = 0
    while a < n and not t[a] >= t0:
        a += 1
    b = 0
    while b < m and not tt[b] >= t0:
        b += 1
    out_t = np.empty(n - a + m - b)
    out_x = np.empty(n - a + m - b)
    k = 0
    for i in range(a, n):
        s = t[i]
        while b < m and tt[b] < s:
            out_t[k] = tt[b]
            out_x[k] = xt[b]
            k += 1
            b += 1
        if b < m and tt[b] == s:
            continue  # the sample is a stored point: taken once, from the stored series
        out_t[k] = s
        out_x[k] = x[i]
        k += 1
    while b < m:
        out_t[k] = tt[b]
        out_x[k] = xt[b]
        k += 1
        b += 1
    return True, out_t[:k], out_x[:k]


def merge_history(t: np.ndarray, x: np.ndarray, tt: np.ndarray, xt: np.ndarray,
                  t0: float) -> tuple[np.ndarray, np.ndarray] | None:
    """Samples from ``t0`` merged in time order with the stored points from ``t0``.

    Parameters
    ----------
    t, x : numpy.ndarray
        Sample times [s] (strictly increasing) and values, shape (n,).
    tt, xt : numpy.ndarray
        Stored turning points' times [s] (non-decreasing) and values, shape (m,).
    t0 : float
        Start [s]: samples and points before it are left out.

    Returns
    -------
    (time, value) or None
        The merged history, shape (n_points,) each; ``None`` when the times are not
        finite and sorted as above (the caller's NumPy form then decides).
    """
    # strided views (a column of the integrator's output) are read in place, not copied first
    ok, out_t, out_x = _merge(np.asarray(t, dtype=np.float64), np.asarray(x, dtype=np.float64),
                              np.asarray(tt, dtype=np.float64), np.asarray(xt, dtype=np.float64), float(t0))
    return (out_t, out_x) if ok else None


#: Distinct step values counted in place before the window falls back to a selection.
_DISTINCT_STEPS = 16


@numba.njit(cache=True)
def _window(t, t0):  # pragma: no cover - compiled (covered through window_steps)
    n = t.size
    if not _increasing(t, True):
        return False, 0, 0.0
    a = 0
    while a < n and not t[a] >= t0:
        a += 1
    if n - a < 3:
        return True, a, 0.0
    m = n - a - 1  # steps of the kept samples
    # a sampled record's steps take a few float values (k dt rounded): count them in one pass
    values = np.empty(_DISTINCT_STEPS)
    counts = np.zeros(_DISTINCT_STEPS, dtype=np.int64)
    nv = 0
    j = 0
    for i in range(a, n - 1):
        s = t[i + 1] - t[i]
        if nv and values[j] == s:  # most often the step before's value
            counts[j] += 1
            continue
        j = 0
        while j < nv and values[j] != s:
            j += 1
        if j < nv:
            counts[j] += 1
        elif nv < _DISTINCT_STEPS:
            values[nv] = s
            counts[nv] = 1
            nv += 1
        else:  # many distinct steps: the median by selection
            step = np.empty(m)
            for q in range(a, n - 1):
                step[q - a] = t[q + 1] - t[q]
            return True, a, np.median(step)
    order = np.argsort(values[:nv])
    lo = -1.0
    hi = -1.0
    below = 0  # steps smaller than the current value
    k_hi = m // 2  # the median's order statistics (0-based): k_hi, and k_hi - 1 for an even count
    for r in range(nv):
        v = values[order[r]]
        c = counts[order[r]]
        if below <= k_hi - 1 < below + c:
            lo = v
        if below <= k_hi < below + c:
            hi = v
        below += c
    if m % 2 == 1:
        return True, a, hi
    return True, a, (lo + hi) / 2


def window_steps(t: np.ndarray, t0: float) -> tuple[int, float] | None:
    """The first sample at or after ``t0`` and the median step of the samples from it.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s], strictly increasing, shape (n,).
    t0 : float
        Start [s].

    Returns
    -------
    (first, step) or None
        Index of the first sample kept and the median of the kept samples' steps [s]
        (step 0.0 when fewer than 3 are kept: the caller refuses the record);
        ``None`` when ``t`` is not finite and strictly increasing.
    """
    ok, first, step = _window(np.asarray(t, dtype=np.float64), float(t0))
    return (int(first), float(step)) if ok else None
