"""Linear frequency-domain model: RAOs, mean PTO power, capture width, natural frequencies.

Equations of model.md section 2 in the exp(+i w t) convention::

    heave  [-w^2 (m + A33) + i w (B33 + C_pto) + rho g S + K] Z = F_ex3
    surge  [-w^2 (m + A11) + i w B11 + F_p / L] X = F_ex1

The PTO is taken linear (``pto_exponent`` is ignored here: the frequency domain is the
linear limit the time-domain solver must reproduce for small waves). An elastic tether
(``tether_stiffness`` or a described line's EA,
:attr:`moorfat.model.devices.Device.tether_ea`) puts ``EA / L`` in series with the power unit's ``K + i w C``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..hydro.radiation import HydroModel
from ..model.statics import OperatingPoint


@dataclass(frozen=True)
class FrequencyResponse:
    """Linear response per unit wave amplitude.

    Attributes
    ----------
    omega : numpy.ndarray
        Shape (n,) [rad/s].
    surge, heave : numpy.ndarray
        Complex RAOs, shape (n,) [m/m], exp(+i w t) convention, phase relative to the
        wave crest at the floater axis.
    power : numpy.ndarray
        Mean PTO power per unit amplitude squared ``0.5 C w^2 |Z|^2``, shape (n,) [W/m^2].
    power_factor : numpy.ndarray
        Capture width ratio ``P / (P_wave 2 r)`` with deep-water ``P_wave = rho g^2 a^2 / (4 w)``,
        shape (n,) [-].
    tension : numpy.ndarray
        Complex dynamic tether tension per unit wave amplitude, shape (n,) [N/m]: the
        line impedance times the heave, ``(K + i w C) Z`` (in series with ``EA / L`` for
        an elastic tether). Linear: the same at the fairlead and after the PTO; the
        second-order surge set-down of the line is left out.
    """

    omega: np.ndarray
    surge: np.ndarray
    heave: np.ndarray
    power: np.ndarray
    power_factor: np.ndarray
    tension: np.ndarray


def response(point: OperatingPoint, hydro: HydroModel, omega: np.ndarray) -> FrequencyResponse:
    """Heave and surge RAOs, mean power and power factor.

    Parameters
    ----------
    point : OperatingPoint
        The device in its water (mass, hydrostatic and surge stiffness, rho, g).
    hydro : HydroModel
        BEM coefficients for the point's geometry and depth.
    omega : numpy.ndarray
        Frequencies, shape (n,) [rad/s], inside the BEM grid.

    Returns
    -------
    FrequencyResponse
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    a, b = hydro.coefficients_at(w)
    f = hydro.excitation_at(w)
    device = point.device
    m = point.mass
    c = device.pto_damping
    k1 = point.surge_stiffness
    unit = device.spring_stiffness + 1j * w * c  # power-unit impedance (spring + damper)
    if device.tether_ea is not None:
        kt = device.tether_ea / point.tether_length
        line = kt * unit / (kt + unit)  # in series with the elastic tether
        stroke_per_heave = kt / (kt + unit)
    else:
        line, stroke_per_heave = unit, np.ones_like(unit)
    z = f[:, 1] / (-(w**2) * (m + a[:, 1]) + 1j * w * b[:, 1] + point.hydrostatic_stiffness + line)
    x = f[:, 0] / (-(w**2) * (m + a[:, 0]) + 1j * w * b[:, 0] + k1)
    power = 0.5 * c * w**2 * np.abs(z * stroke_per_heave) ** 2
    p_wave = point.rho * point.g**2 / (4.0 * w)
    width = 2.0 * device.floater.max_radius
    return FrequencyResponse(omega=w, surge=x, heave=z, power=power, power_factor=power / (p_wave * width),
                             tension=line * z)


def natural_frequencies(point: OperatingPoint, hydro: HydroModel, *, iterations: int = 50) -> dict[str, float]:
    """Undamped natural frequencies ``w = sqrt(k / (m + A(w)))`` of surge and heave.

    ``point``: the device in its water (:func:`moorfat.model.statics.equilibrium`).

    Solved by fixed-point iteration on the frequency-dependent added mass (held constant
    outside the BEM grid).

    Returns
    -------
    dict
        ``{"surge": w1, "heave": w3}`` [rad/s].
    """
    m = point.mass
    stiff = {"surge": point.surge_stiffness, "heave": point.hydrostatic_stiffness + point.device.spring_stiffness}
    out = {}
    for j, dof in enumerate(("surge", "heave")):
        w = np.sqrt(stiff[dof] / (m + hydro.added_mass_inf[j]))
        for _ in range(iterations):
            a = np.interp(w, hydro.omega, hydro.added_mass[:, j])
            w_new = np.sqrt(stiff[dof] / (m + a))
            if abs(w_new - w) < 1e-12:
                break
            w = 0.5 * (w + w_new)
        out[dof] = float(w)
    return out


def optimal_damping(point: OperatingPoint, hydro: HydroModel, omega: float) -> float:
    """PTO damping that maximises the mean power at one frequency [N s/m].

    ``point``: the device in its water; ``omega`` [rad/s].

    ``C_opt = sqrt(B33^2 + (w (m + A33) - (rho g S + K) / w)^2)`` (the resistive optimum;
    equals ``B33`` at resonance, model.md section 2).
    """
    a, b = hydro.coefficients_at([omega])
    m = point.mass
    k3 = point.hydrostatic_stiffness + point.device.spring_stiffness
    return float(np.hypot(b[0, 1], omega * (m + a[0, 1]) - k3 / omega))
