"""Design load cases of wave energy converters from public summaries of the standards.

:func:`survival_tp_band`: the peak-period range of an extreme (survival) sea state of
significant wave height ``H_m(n)``, ``a sqrt(H / g) <= T_p <= b sqrt(H / g)``, with the
coefficients of ``sn_curves/design_load_cases.toml`` (IEC TS 62600-2 Formula (3) as a public
summary gives it; the file's header cites it). The operating limit above which a device is
in survival mode is not in any of these sources: it is the user's
(``device.survival_hm0``, :meth:`moorfat.model.devices.Device.in_survival`).
"""

from __future__ import annotations

import functools
import math
import tomllib
from pathlib import Path

from ..datafiles import data_folder
from ..errors import InputError

__all__ = ["LOAD_CASES_FILE", "survival_tp_band"]

#: File of the cited design-load-case values, in ``sn_curves/``.
LOAD_CASES_FILE = "design_load_cases.toml"


@functools.lru_cache(maxsize=4)
def _band(path: str) -> tuple[float, float, str]:
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text())["survival_tp_band"]
        lo, hi = float(data["low_coefficient"]), float(data["high_coefficient"])
    except (OSError, KeyError, ValueError, TypeError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"no readable [survival_tp_band] low_coefficient, high_coefficient ({exc})",
                         source=str(p), key="survival_tp_band") from None
    if not (0 < lo < hi and math.isfinite(hi)):
        raise InputError("needs 0 < low_coefficient < high_coefficient", source=str(p), key="survival_tp_band",
                         value=[lo, hi])
    return lo, hi, str(data.get("source", ""))


def survival_tp_band(hs: float, *, g: float = 9.81, path: str | Path | None = None) -> tuple[float, float, str]:
    """Peak-period range of a survival sea state of significant wave height ``hs``.

    Parameters
    ----------
    hs : float
        Significant wave height ``H_m(n)`` [m], > 0.
    g : float
        Gravitational acceleration [m/s^2].
    path : path, optional
        The values file (default the bundled ``sn_curves/design_load_cases.toml``).

    Returns
    -------
    (low, high, source)
        ``T_p`` bounds [s] and the source of the coefficients.
    """
    if not (math.isfinite(hs) and hs > 0):
        raise InputError("must be a significant wave height > 0 [m]", key="hs", value=hs)
    lo, hi, source = _band(str(path if path is not None else data_folder("sn_curves") / LOAD_CASES_FILE))
    root = math.sqrt(hs / g)
    return lo * root, hi * root, source
