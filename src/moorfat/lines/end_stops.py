"""Built end stops: force-compression tables of published WEC end stops.

A progressive stop (a coil or elastomer buffer that stiffens when fully compressed) is a
piecewise-linear force-compression law ``F(d)`` from first contact (``d = 0``, ``F = 0``),
continued beyond the last row with the last slope, and an optional damping ``c d'`` while
compressed (the contact force never pulls). The tables are in ``sn_curves/end_stops.toml``
(each with its source in the file header); the bundled example is the Uppsala University
WEC's linear-generator stop as modelled in the public tutorial of the Moody mooring solver
(776 kN/m over 0.6 m, then 7.76 MN/m).

Where contact begins
--------------------
The tutorial gives ``strokeLength = 1.2`` ("single amplitude of motion") and
``endStopLength = 0.6``, both about ``midPoint``. moorfat reads the stroke length as the
translator's free travel (the single amplitude of its motion is the travel *before* a stop
acts, and a stop of length 0.6 m is a body beyond that travel, compressed from its own
face): contact begins 1.2 m from the midpoint, the soft stage spans 1.2 to 1.8 m and
beyond 1.8 m the stop is fully compressed. The other reading (contact at 1.2 - 0.6 m)
would make the free travel 0.6 m, which the tutorial's comment does not say. In moorfat
the stop's position is the device's stroke limit (``stroke_up`` / ``stroke_down`` /
``stroke_total``); the table is the compression from first contact, so this choice only
matters when the Uppsala device itself is rebuilt (``stroke_up = stroke_down = 1.2``).

:func:`load_stop_table` reads one table (cached); :meth:`StopTable.force` evaluates it.
"""

from __future__ import annotations

import functools
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..datafiles import data_folder
from ..errors import InputError

__all__ = ["MAX_ROWS", "StopTable", "load_stop_table"]

#: Rows a table may have (the compiled simulator holds them in its parameter vector).
MAX_ROWS = 8


@dataclass(frozen=True)
class StopTable:
    """A progressive end stop's force-compression law.

    Attributes
    ----------
    key : str
        The table's key (``"uu-wec-moody"``) or ``path#key``.
    compression : tuple of float
        Compression from first contact, increasing, first 0 [m], shape (n,), 2 <= n <= 8.
    force : tuple of float
        Stop force at each compression, first 0, non-decreasing [N], shape (n,).
    damping : float
        Damping while compressed [N s/m].
    source : str
        Where the law comes from.
    """

    key: str
    compression: tuple[float, ...]
    force: tuple[float, ...]
    damping: float
    source: str

    def force_at(self, compression) -> np.ndarray:
        """Spring force of the stop [N] at compressions ``d`` [m] (0 for ``d <= 0``; last slope beyond the table).

        Parameters
        ----------
        compression : array_like
            Compression from first contact [m], any shape.

        Returns
        -------
        numpy.ndarray
            Force [N], shape of ``compression``.
        """
        d = np.asarray(compression, dtype=float)
        c, f = np.asarray(self.compression), np.asarray(self.force)
        slope = (f[-1] - f[-2]) / (c[-1] - c[-2])
        out = np.interp(d, c, f)
        out = np.where(d > c[-1], f[-1] + slope * (d - c[-1]), out)
        return np.where(d > 0.0, out, 0.0)

    @property
    def final_stiffness(self) -> float:
        """Slope of the last segment (the fully compressed stop) [N/m]."""
        return (self.force[-1] - self.force[-2]) / (self.compression[-1] - self.compression[-2])

    def stiffness_at(self, compression: float) -> float:
        """Tangent stiffness at one compression [N/m] (the segment's slope)."""
        c = self.compression
        for i in range(1, len(c)):
            if compression < c[i]:
                return (self.force[i] - self.force[i - 1]) / (c[i] - c[i - 1])
        return self.final_stiffness


def _bad(reason: str, spec: str, key: str, value=None) -> InputError:
    return InputError(f"end-stop table {spec}: {reason}", key=key, value=value, rule="end-stop-table")


@functools.lru_cache(maxsize=16)
def load_stop_table(spec: str, *, key: str = "end_stop_table") -> StopTable:
    """Read one force-compression table.

    Parameters
    ----------
    spec : str
        A key of the bundled ``sn_curves/end_stops.toml`` or ``path#key`` of a TOML file of
        the same layout (``[stops.<key>]`` with ``compression`` [m], ``force`` [N],
        optional ``damping`` [N s/m], ``source``).
    key : str
        The input key, for messages.

    Returns
    -------
    StopTable

    Raises
    ------
    InputError
        Unknown key, unreadable file, or a table that is not a valid law (rows, order, signs).
    """
    if not isinstance(spec, str) or not spec:
        raise _bad("must be a table key or path#key", repr(spec), key, spec)
    if "#" in spec:
        path, name = spec.rsplit("#", 1)
        path = Path(path)
    else:
        path, name = data_folder("sn_curves") / "end_stops.toml", spec
    try:
        data = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise _bad(f"cannot read {path.name}: {exc}", spec, key, spec) from None
    stops = data.get("stops", {})
    if name not in stops:
        raise _bad(f"no such stop; available: {sorted(stops)}", spec, key, spec)
    t = stops[name]
    try:
        c = tuple(float(v) for v in t["compression"])
        f = tuple(float(v) for v in t["force"])
        damping = float(t.get("damping", 0.0))
    except (KeyError, TypeError, ValueError):
        raise _bad("needs numeric lists compression [m] and force [N]", spec, key, spec) from None
    if not 2 <= len(c) <= MAX_ROWS or len(f) != len(c):
        raise _bad(f"needs 2 to {MAX_ROWS} rows of equal length in compression and force", spec, key, spec)
    if c[0] != 0.0 or f[0] != 0.0 or any(b <= a for a, b in zip(c, c[1:])) or any(b < a for a, b in zip(f, f[1:])):
        raise _bad("compression must start at 0 and increase; force start at 0 and not decrease", spec, key, spec)
    if not (all(map(math.isfinite, c + f)) and f[-1] > f[-2] and math.isfinite(damping) and damping >= 0.0):
        raise _bad("needs finite values, a rising last segment and damping >= 0", spec, key, spec)
    return StopTable(key=spec, compression=c, force=f, damping=damping, source=str(t.get("source", path.name)))
