"""The time step against the model's dynamics: RK4's stability region, the contacts' sampling.

Rules ``dt-stability`` (every linear pole, heave and surge oscillators with the PTO
damping and the radiation state-space poles once the hydrodynamic model is known, inside
the RK4 stability region) and ``contact-sampling`` (at least
:data:`SAMPLES_PER_CONTACT_PERIOD` output samples per period of the stiffest contact,
end-stop buffer or elastic tether), part of
:func:`moorfat.inputs.validation.check_record`.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

from ..errors import Problem

__all__ = ["SAMPLES_PER_CONTACT_PERIOD", "rk4_amplification", "stability_problems", "contact_sampling_problems"]

#: Fewest output samples per period of the stiffest contact (two within each contact).
SAMPLES_PER_CONTACT_PERIOD = 4


def rk4_amplification(z: complex) -> float:
    """``|R(z)|`` of classic RK4, ``R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24``, ``z = lambda dt``.

    A linear mode ``y' = lambda y`` stays bounded under RK4 iff ``|R(lambda dt)| <= 1``
    (the stability region; on the negative real axis down to ``z = -2.785``, on the
    imaginary axis up to ``|z| = 2 sqrt 2``; Hairer & Wanner, Solving ODEs II, IV.2).
    """
    if abs(z) > 10.0:  # far outside the region (which lies within |z| < 3): avoid overflow
        return math.inf
    return abs(1 + z + z * z / 2 + z**3 / 6 + z**4 / 24)


def _oscillator_poles(mass: float, damping: float, stiffness: float) -> list[complex]:
    """Roots of ``m s^2 + c s + k = 0`` [1/s]."""
    if mass <= 0:
        return []
    disc = complex(damping * damping - 4 * mass * stiffness)
    root = disc**0.5
    return [(-damping + root) / (2 * mass), (-damping - root) / (2 * mass)]


def _largest_stable_dt(poles: Sequence[complex], dt: float) -> float:
    """Largest step <= dt (by bisection on a log scale) keeping every pole RK4-stable."""
    lo, hi = 0.0, dt
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if all(rk4_amplification(p * mid) <= 1 + 1e-12 for p in poles):
            lo = mid
        else:
            hi = mid
    return lo


def _heave_mass(point: Any, hydro: Any) -> float:
    return float(point.mass) + (float(hydro.added_mass_inf[1]) if hydro is not None else 0.0)


def stability_problems(point: Any, dt: float, source: str | None, hydro: Any) -> list[Problem]:
    """Linear poles of heave and surge (and of the radiation fit) inside RK4's stability region."""
    import numpy as np

    device = point.device
    m_z = _heave_mass(point, hydro)
    m_x = float(point.mass) + (float(hydro.added_mass_inf[0]) if hydro is not None else 0.0)
    c = float(device.pto_damping) if device.pto_exponent == 1 else 0.0
    k_z = float(point.hydrostatic_stiffness) + float(device.spring_stiffness)
    poles = {"heave": _oscillator_poles(m_z, c, k_z),
             "surge": _oscillator_poles(m_x, 0.0, float(point.pretension) / float(point.tether_length))}
    if hydro is not None:
        for name, ss in zip(("surge radiation", "heave radiation"), hydro.state_space):
            poles[name] = [complex(p) for p in np.linalg.eigvals(np.asarray(ss.a, dtype=float))] if ss.order else []
    out = []
    for name, ps in poles.items():
        bad = [p for p in ps if rk4_amplification(p * dt) > 1 + 1e-12]
        if bad:
            worst = max(bad, key=abs)
            limit = _largest_stable_dt(ps, dt)
            cause = {"heave": "device.pto_damping, device.spring_stiffness", "surge": "device.pretension"}.get(
                name, "the radiation fit of the hull")
            out.append(Problem(
                f"too long for the fastest {name} mode (pole {worst.real:.4g}{worst.imag:+.4g}j 1/s, from {cause}): "
                f"RK4 is unstable; allowed dt <= {limit:.4g} s", "simulation.dt", dt, "dt-stability", source))
    return out


def contact_sampling_problems(point: Any, sample: float, key: str, source: str | None, hydro: Any) -> list[Problem]:
    """The output samples resolve the stiffest contact (buffer stop, elastic tether)."""
    device = point.device
    springs = []
    if device.end_stop_law == "spring_damper" and device.contact_stiffness > 0:
        springs.append(("end-stop buffer (device.contact_stiffness)", float(device.contact_stiffness)))
    if device.tether_stiffness is not None:
        springs.append(("elastic tether (device.tether_stiffness / tether_length)",
                        float(device.tether_stiffness) / float(point.tether_length)))
    if not springs:
        return []
    name, k = max(springs, key=lambda s: s[1])
    period = 2 * math.pi * math.sqrt(_heave_mass(point, hydro) / k)
    if sample > period / SAMPLES_PER_CONTACT_PERIOD:
        return [Problem(
            f"samples the {name} contact, period {period:.4g} s, fewer than {SAMPLES_PER_CONTACT_PERIOD} times: its "
            f"tension peaks would be missed; allowed {key.split('.')[-1]} <= "
            f"{period / SAMPLES_PER_CONTACT_PERIOD:.4g} s", key, sample, "contact-sampling", source)]
    return []
