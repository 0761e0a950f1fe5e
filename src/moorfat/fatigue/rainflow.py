"""The compiled rainflow count (ASTM E1049-85 5.4.4) behind :func:`moorfat.fatigue.counting.rainflow_cycles`.

:func:`rainflow_arrays` counts the turning points of a history
(:func:`moorfat.fatigue.counting.turning_points`) with a numba loop that is the ``rainflow``
package's ``extract_cycles`` (version 3.x) statement for statement: its ``reversals`` pass
(first and last points kept, repeated values skipped, a point kept where the slope changes
sign), then the three-point rule over a stack (a range ``Y`` no larger than the next range
``X`` is counted: as a half cycle, dropping the first point, while it holds the starting
point; as a full cycle, dropping its peak and valley, otherwise), the residue left counted
as half cycles from the oldest point. The cycles come out in the package's order with the
package's arithmetic (``range = |x1 - x2|``, ``mean = 0.5 (x1 + x2)``), so ranges, means,
counts and every sum over them (the Miner damage, the DEL) are the package's bit for bit;
the package stays the reference the tests compare against. The loop is plain scalar code
over a few hundred to a few thousand turning points per record: compiled, a 30-minute
record's count takes microseconds instead of the interpreter's milliseconds.
:func:`history_cycles` takes the turning points of the history in the same compiled call
(:func:`moorfat.fatigue.counting.turning_points`'s rule, the same points).
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["rainflow_arrays", "extract_cycles", "history_cycles"]


@numba.njit(cache=True)
def _reversals(x: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled (covered through extract_cycles)
    """Indices of the reversals of ``x`` as ``rainflow.reversals`` yields them, shape (n_rev,)."""
    n = x.size
    out = np.empty(max(n, 2), dtype=np.int64)
    if n < 2:
        return out[:0]
    k = 0
    out[k] = 0
    k += 1
    x_cur = x[1]
    d_last = x[1] - x[0]
    i_last_seen = -1  # index of the last element read after the first two (None in the package)
    for j in range(2, n):
        i_last_seen = j - 1  # the package's enumerate index (start=1) of x[j]
        x_next = x[j]
        if x_next == x_cur:
            continue
        d_next = x_next - x_cur
        if d_last * d_next < 0:
            out[k] = j - 1
            k += 1
        x_cur = x_next
        d_last = d_next
    if i_last_seen < 0:
        out[k] = 1
    else:
        out[k] = n - 1
    k += 1
    return out[:k]


@numba.njit(cache=True)
def _count(x: np.ndarray, rev: np.ndarray):  # pragma: no cover - compiled (covered through extract_cycles)
    """The three-point rule of ``rainflow.extract_cycles`` over the reversals ``rev`` of ``x``.

    Returns ranges, means, counts, start and end indices (into ``x``) of the cycles, in the
    package's order, each shape (n_cycles,).
    """
    m = rev.size
    rng = np.empty(m, dtype=np.float64)
    mean = np.empty(m, dtype=np.float64)
    cnt = np.empty(m, dtype=np.float64)
    i_from = np.empty(m, dtype=np.int64)
    i_to = np.empty(m, dtype=np.int64)
    stack = np.empty(m, dtype=np.int64)  # the deque of points, as indices into x: stack[lo:hi]
    lo = 0
    hi = 0
    k = 0
    for r in range(m):
        stack[hi] = rev[r]
        hi += 1
        while hi - lo >= 3:
            x1 = x[stack[hi - 3]]
            x2 = x[stack[hi - 2]]
            x3 = x[stack[hi - 1]]
            big_x = abs(x3 - x2)
            big_y = abs(x2 - x1)
            if big_x < big_y:
                break
            elif hi - lo == 3:
                a = x[stack[lo]]
                b = x[stack[lo + 1]]
                rng[k] = abs(a - b)
                mean[k] = 0.5 * (a + b)
                cnt[k] = 0.5
                i_from[k] = stack[lo]
                i_to[k] = stack[lo + 1]
                k += 1
                lo += 1
            else:
                rng[k] = abs(x1 - x2)
                mean[k] = 0.5 * (x1 + x2)
                cnt[k] = 1.0
                i_from[k] = stack[hi - 3]
                i_to[k] = stack[hi - 2]
                k += 1
                last = stack[hi - 1]
                hi -= 3
                stack[hi] = last
                hi += 1
    while hi - lo > 1:
        a = x[stack[lo]]
        b = x[stack[lo + 1]]
        rng[k] = abs(a - b)
        mean[k] = 0.5 * (a + b)
        cnt[k] = 0.5
        i_from[k] = stack[lo]
        i_to[k] = stack[lo + 1]
        k += 1
        lo += 1
    return rng[:k], mean[:k], cnt[:k], i_from[:k], i_to[:k]


def extract_cycles(series) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``rainflow.extract_cycles`` of a series, compiled, as arrays.

    Parameters
    ----------
    series : array_like
        The points to count, shape (n,) [any unit, e.g. N] (any series: the reversals are
        taken as the package takes them).

    Returns
    -------
    range, mean, count : numpy.ndarray
        Per cycle, in the package's order, shape (n_cycles,): ``|x1 - x2|`` and
        ``0.5 (x1 + x2)`` [unit of the series], 1.0 for a full cycle and 0.5 for a half.
    start, end : numpy.ndarray of int
        Indices into ``series`` of the cycle's two points, shape (n_cycles,).
    """
    x = np.ascontiguousarray(series, dtype=np.float64).ravel()
    return _count(x, _reversals(x))


def rainflow_arrays(turning: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rainflow cycles of turning points as three arrays (no table).

    Parameters
    ----------
    turning : numpy.ndarray
        Turning points of a history (:func:`moorfat.fatigue.counting.turning_points`), shape
        (n_turning,) [e.g. N].

    Returns
    -------
    range, mean, count : numpy.ndarray
        Shape (n_cycles,) each (see :func:`extract_cycles`).
    """
    rng, mean, cnt, _, _ = extract_cycles(turning)
    return rng, mean, cnt


@numba.njit(cache=True)
def _turning_points(x: np.ndarray):  # pragma: no cover - compiled (covered through history_cycles)
    """:func:`moorfat.fatigue.counting.turning_points` of a finite history, shape (n_turning,)."""
    n = x.size
    if n < 2:
        return x.copy()
    y = np.empty(n)  # plateaus collapsed: a point kept where it differs from the one before
    y[0] = x[0]
    m = 1
    for i in range(1, n):
        if x[i] - x[i - 1] != 0.0:
            y[m] = x[i]
            m += 1
    if m < 3:
        return y[:m].copy()
    out = np.empty(m)
    out[0] = y[0]
    k = 1
    for j in range(1, m - 1):
        if (y[j + 1] - y[j]) * (y[j] - y[j - 1]) < 0.0:
            out[k] = y[j]
            k += 1
    out[k] = y[m - 1]
    return out[: k + 1]


@numba.njit(cache=True)
def _history_cycles(x: np.ndarray):  # pragma: no cover - compiled (covered through history_cycles)
    tp = _turning_points(x)
    rng, mean, cnt, _, _ = _count(tp, _reversals(tp))
    return rng, mean, cnt


def history_cycles(signal: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rainflow cycles of a finite history, its turning points taken in the same compiled call.

    Parameters
    ----------
    signal : numpy.ndarray
        History, shape (n,) [e.g. N], finite (the caller checks).

    Returns
    -------
    range, mean, count : numpy.ndarray
        As :func:`rainflow_arrays` of :func:`moorfat.fatigue.counting.turning_points` of it.
    """
    return _history_cycles(np.ascontiguousarray(signal, dtype=np.float64).ravel())
