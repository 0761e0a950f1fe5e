"""Compiled passes over a record's samples behind :mod:`moorfat.fatigue.counting`.

:func:`merge_history` is the merge of :func:`moorfat.fatigue.counting.tension_history`: a
record's samples from a start time merged with its stored turning points, in one pass over
both (they are sorted): the samples at or after ``t0``, those at the time of a stored point
left out (that point is the same evaluation), each stored point at or after ``t0`` placed
after the samples before it and before the samples after it, stored points at one time in
their order. That is what the NumPy form does with two ``searchsorted`` calls and
``insert``; values are copied, never computed, so the two give the same arrays bit for bit.

:func:`window_steps` is the arithmetic of :func:`moorfat.fatigue.counting.record_window`
(the kept samples and the median of their steps) in one pass and a selection: the median
of positive steps is the same order statistic (or the same mean of two) as NumPy's, so the
same float.

Both need strictly increasing finite sample times (and non-decreasing finite point times)
and return ``None`` for anything else: the caller then takes the NumPy form, which decides
(tests/test_turning_points.py compares the two forms).
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["merge_history", "window_steps"]


@numba.njit(cache=True)
def _merge(t, x, tt, xt, t0):  # pragma: no cover - compiled (covered through merge_history)
    n = t.size
    m = tt.size
    for i in range(n):
        if not np.isfinite(t[i]) or (i > 0 and not t[i] > t[i - 1]):
            return False, t[:0], x[:0]
    for j in range(m):
        if not np.isfinite(tt[j]) or (j > 0 and tt[j] < tt[j - 1]):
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
    ok, out_t, out_x = _merge(np.ascontiguousarray(t, dtype=np.float64), np.ascontiguousarray(x, dtype=np.float64),
                              np.ascontiguousarray(tt, dtype=np.float64), np.ascontiguousarray(xt, dtype=np.float64),
                              float(t0))
    return (out_t, out_x) if ok else None


@numba.njit(cache=True)
def _window(t, t0):  # pragma: no cover - compiled (covered through window_steps)
    n = t.size
    for i in range(n):
        if not np.isfinite(t[i]) or (i > 0 and not t[i] > t[i - 1]):
            return False, 0, 0.0
    a = 0
    while a < n and not t[a] >= t0:
        a += 1
    if n - a < 3:
        return True, a, 0.0
    step = np.empty(n - a - 1)
    for i in range(a, n - 1):
        step[i - a] = t[i + 1] - t[i]
    return True, a, np.median(step)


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
    ok, first, step = _window(np.ascontiguousarray(t, dtype=np.float64), float(t0))
    return (int(first), float(step)) if ok else None
