"""Slow-drift surge force, wave by wave, from reflection coefficients (model.md section 6).

``F_drift = 0.5 rho g a^2 C_refl(T)^2 * 2 r`` over each half wave of ``eta`` (split at zero
crossings, amplitude = crest or ``|trough|``, period = twice the time between crossings),
with ``C_refl`` interpolated linearly in ``omega = 2 pi / T`` from a table. The bundled
table is the one the reference study tuned to regular-wave tank tests of the 7.5 m
hemisphere (``data/drift_reflection_hemisphere.csv``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..datafiles import package_data
from .control import half_waves



def reflection_coefficients(name: str = "hemisphere") -> tuple[np.ndarray, np.ndarray]:
    """Table of reflection coefficients: ``omega`` [rad/s] and ``c_refl`` [-], shape (n,) each."""
    path = package_data("drift_reflection_hemisphere.csv") if name == "hemisphere" else Path(name)
    if not path.is_file():
        from ..errors import InputError

        raise InputError("reflection-coefficient table not found", source=str(path), key="device.drift_coefficients")
    import pandas as pd

    table = pd.read_csv(path, comment="#")
    for column in ("omega_rad_s", "c_refl"):
        if column not in table:
            from ..errors import InputError

            raise InputError(f"missing column {column!r} (columns omega_rad_s, c_refl)", source=str(path))
    return table["omega_rad_s"].to_numpy(float), table["c_refl"].to_numpy(float)


def slow_drift_force(eta: np.ndarray, dt: float, *, radius: float, rho: float, g: float,
                     coefficients: str = "hemisphere") -> np.ndarray:
    """Wave-by-wave slow-drift surge force.

    Parameters
    ----------
    eta : numpy.ndarray
        Free surface at the floater, shape (n,) [m].
    dt : float
        Sample step [s].
    radius : float
        Floater radius [m] (the force acts on the width ``2 r``).
    rho, g : float
        [kg/m^3], [m/s^2].
    coefficients : str
        ``"hemisphere"`` or a CSV path.

    Returns
    -------
    numpy.ndarray
        Force in +x (down-wave), shape (n,) [N].
    """
    omega_tab, c_tab = reflection_coefficients(coefficients)
    force = np.zeros(len(eta))
    for a, b, _, amp, period in half_waves(np.asarray(eta, dtype=float), dt):
        c = np.interp(2 * np.pi / period, omega_tab, c_tab)
        force[a:b] = 0.5 * rho * g * amp**2 * c**2 * 2 * radius
    return force
