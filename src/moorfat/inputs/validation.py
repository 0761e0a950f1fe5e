"""One validation layer: the cross-field rules of a record and the resource budget.

Every check here reads inputs and returns :class:`moorfat.errors.Problem` objects; nothing
is built that a run would build (no wave synthesis, no BEM, no array of the record's
size), so a record is judged in milliseconds whatever its duration.
:func:`moorfat.errors.raise_problems` turns the first problem into the one documented
exception, :class:`moorfat.errors.InputError` (``source``, ``key``, ``value``, ``rule``).

Layers
------
* **Schema** (:mod:`moorfat.inputs.schema`): every key's type, range with units,
  choices, required keys, unknown keys with a "did you mean" (re-exported here).
* **Rules** across the fields of one record (:func:`check_record`, on the typed
  :class:`moorfat.sim.record.RecordSpec`), each written once, named by ``rule``:

  ``statics``            the device has a design point and an operating point in its
                         water (:func:`moorfat.model.statics.equilibrium`)
  ``seabed-clearance``   the floater bottom above the seabed unit
  ``out-of-water``       the floater not entirely out of the water
  ``tether-length``      the line spans the water column: seabed unit + tether + fairlead
                         offset + immersion equals the depth (from above and below)
  ``hydro-band``         ``0 < hydrodynamics.omega_min < omega_max``
  ``wave-band``          ``waves.omega_min < omega_max``
  ``dt-waves``           at least :data:`STEPS_PER_WAVE_PERIOD` steps per period of the
                         highest wave frequency that forces the body
  ``dt-stability``       every linear pole (heave and surge oscillators with the PTO
                         damping, the radiation state-space poles when the hydrodynamic
                         model is known) inside the RK4 stability region
  ``contact-sampling``   at least :data:`SAMPLES_PER_CONTACT_PERIOD` output samples per
                         period of the stiffest contact (end-stop buffer, elastic tether)
  ``record-window``      ramp and summary start inside the record, at least
                         :data:`MIN_WINDOW_SAMPLES` samples analysed after them
  ``spectrum-band``      the synthesised record's Hm0 within :data:`HM0_TOLERANCE` of
                         the asked ``hs`` (spectrum inside ``waves.omega_min..omega_max``,
                         frequency grid fine enough)
  ``spectrum-bem-band``  the same inside the BEM range (above it the excitation is zero)
  ``wave-bem-band``      a regular wave's frequency inside the BEM range
  ``record-length``      a measured record at least as long as the simulation
  ``record-bem-band``    a measured record's variance inside the BEM range (with
                         ``hydrodynamics.file``, the BEM range is the file's grid and the
                         three ``*-bem-band`` rules name the file)
  ``elastic-tether-damping``, ``convolution-contact``  model combinations the
                         integrator does not support (:func:`moorfat.sim.simulation.model_problems`,
                         the simulator's own rule, reported here before a run)
* **Budget** (:func:`check_budget`, :mod:`moorfat.inputs.budget`): memory of the record(s) and
  of the BEM against the machine and ``--max-memory``.

A study checker uses the same primitives: :func:`check_record` for every record it
expands, :func:`check_budget` with its number of workers, and
:func:`~moorfat.errors.raise_problems` (or the list itself, to report them all).
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any, Callable, Sequence

from . import budget
from ..errors import InputError, Problem, raise_problems, suggest  # noqa: F401 (re-exported)
from .schema import (Field, check_config_data, check_points, check_table, check_value,  # noqa: F401 (re-exported)
                     component_fields, run_schema)

#: Relative tolerance of the synthesised Hm0 against the asked ``hs`` [-].
HM0_TOLERANCE = 0.05
#: Fewest time steps per period of the highest forcing wave frequency.
STEPS_PER_WAVE_PERIOD = 8
#: Fewest output samples per period of the stiffest contact (two within each contact).
SAMPLES_PER_CONTACT_PERIOD = 4
#: Fewest output samples after the ramp / summary start.
MIN_WINDOW_SAMPLES = 10
#: Wave components up to which the Hm0 check sums the exact grid (an integral beyond).
EXACT_GRID_LIMIT = 20000


# ============================================================================ RK4 poles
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


# ============================================================================ the rules
def check_geometry(point: Any, *, source: str | None = None) -> list[Problem]:
    """The floater and its line in the water column, at the design point.

    Rules ``seabed-clearance`` (the hull bottom above the seabed unit), ``out-of-water``
    and ``tether-length``: the line spans the water column from the seabed unit to the
    fairlead, ``power_unit_height + tether_length + fairlead_offset + immersion =
    water_depth`` (to 0.1 %), from above (the unit would sit below the seabed) and from
    below (the line would end above the unit).

    Parameters
    ----------
    point : moorfat.model.statics.OperatingPoint
        Any operating point of the device (the rules hold at its environment's mean level).
    """
    d, fl = point.device, point.device.floater
    depth = float(point.environment.water_depth)
    out = []
    bottom = d.immersion - fl.z_bottom  # depth of the hull bottom [m]
    seabed_clear = depth - d.power_unit_height
    if bottom >= seabed_clear:
        out.append(Problem(
            f"puts the floater bottom at {bottom:.3f} m depth, at or below the seabed unit at {seabed_clear:.3f} m; "
            f"allowed immersion < {seabed_clear + fl.z_bottom:.3f} m", "device.immersion", d.immersion,
            "seabed-clearance", source))
    if d.immersion + fl.z_top < 0 and d.immersion - fl.z_bottom < 0:
        out.append(Problem("the floater is entirely out of the water", "device.immersion", d.immersion,
                           "out-of-water", source))
    if out:
        return out
    gap = depth - d.power_unit_height - d.fairlead_offset - d.immersion
    reach = d.immersion + d.fairlead_offset + d.tether_length + d.power_unit_height
    if reach > depth * (1 + 1e-3) + 1e-6:
        out.append(Problem(
            f"longer than the water depth allows (immersion + fairlead_offset + tether_length + power_unit_height = "
            f"{reach:.3f} m > water_depth = {depth} m); allowed tether_length <= {gap:.3f} m",
            "device.tether_length", d.tether_length, "tether-length", source))
    elif d.tether_length < gap * (1 - 1e-3) - 1e-6:
        out.append(Problem(
            f"shorter than the water column it spans: water_depth - power_unit_height - fairlead_offset - "
            f"immersion = {gap:.6g} m; the line would end {gap - d.tether_length:.4g} m above the seabed unit. "
            f"Allowed tether_length = {gap:.6g} m (or raise device.power_unit_height by "
            f"{gap - d.tether_length:.4g} m)", "device.tether_length", d.tether_length, "tether-length", source))
    return out


def _hydro_band(bem: Any, source: str | None) -> list[Problem]:
    w_lo, w_hi = bem.omega_min, bem.omega_max
    if w_lo is not None and w_hi is not None and not (0 < w_lo < w_hi):
        return [Problem(f"need 0 < omega_min < omega_max = {w_hi!r} [rad/s]", "hydrodynamics.omega_min", w_lo,
                        "hydro-band", source)]
    return []


def check_waves(waves: Any, *, source: str | None = None) -> list[Problem]:
    """The synthesis band and the spectrum of an irregular sea (its shape takes the values); builds nothing."""
    import numpy as np

    from ..waves.spectra import SeaState

    if not isinstance(waves, SeaState):
        return []
    if not (waves.omega_min < waves.omega_max):
        return [Problem(f"need omega_min < omega_max = {waves.omega_max!r} [rad/s]", "waves.omega_min",
                        waves.omega_min, "wave-band", source)]
    try:
        waves.density(np.array([0.5, 1.0]))
    except InputError as exc:
        return [Problem(exc.reason, exc.key, exc.value, exc.rule or "spectrum", source)]
    return []


def _forcing_omega(waves: Any, bem: Any) -> float | None:
    """Highest frequency of the wave forcing the body [rad/s] (None: calm)."""
    h_max = float(bem.omega_max)
    if waves.kind == "regular":
        return 2 * math.pi / float(waves.period)
    if waves.kind == "irregular":
        return min(float(waves.omega_max), h_max)
    if waves.kind == "record":
        return h_max
    return None


def _spectrum_band(sea: Any, settings: Any, bem: Any, source: str | None) -> list[Problem]:
    """Hm0 of the synthesised components (and of their part in the BEM range) vs ``hs``."""
    import numpy as np

    pkey = sea.period_name
    hs = float(sea.hs)
    period = getattr(sea, pkey)
    kind = sea.spectrum
    density = sea.density
    w_lo, w_hi = float(sea.omega_min), float(sea.omega_max)
    b_lo, b_hi = float(bem.omega_min), float(bem.omega_max)
    est = budget.estimate_record(settings, sea)
    d_omega = 2 * math.pi / (est.n_steps * float(settings.dt))

    def hm0_between(lo: float, hi: float, exact: bool) -> float:
        if hi <= lo:
            return 0.0
        n0, n1 = max(1, math.ceil(lo / d_omega)), math.floor(hi / d_omega)
        if exact and n1 - n0 + 1 <= EXACT_GRID_LIMIT:
            if n1 < n0:
                return 0.0
            w = np.arange(n0, n1 + 1) * d_omega
            m0 = float(np.sum(density(w))) * d_omega
        else:
            w = np.linspace(lo, hi, 20001)
            m0 = float(np.trapezoid(density(w), w))
        return 4.0 * math.sqrt(max(m0, 0.0))

    syn = hm0_between(w_lo, w_hi, True)
    where = _energy_band_text(density, hs)
    if not math.isfinite(syn):
        return [Problem("the spectrum is not finite on the frequency grid", f"waves.{pkey}", period,
                        "spectrum-band", source)]
    out = []
    if abs(syn / hs - 1) > HM0_TOLERANCE:
        smooth = hm0_between(w_lo, w_hi, False)
        if abs(smooth / hs - 1) <= HM0_TOLERANCE:
            out.append(Problem(
                f"the record would have Hm0 = {syn:.3g} m instead of hs = {hs:g} m: its {est.n_wave_components} "
                f"components (frequency step 2 pi / duration = {d_omega:.3g} rad/s) are too coarse for this "
                f"spectrum; lengthen simulation.duration", "simulation.duration", settings.duration, "spectrum-band",
                source))
        else:
            out.append(Problem(
                f"the {kind} spectrum (hs = {hs:g} m, {pkey} = {period:g} s) holds {where}, but the record is "
                f"synthesised over waves.omega_min..omega_max = {w_lo:g}..{w_hi:g} rad/s: its Hm0 would be "
                f"{syn:.3g} m instead of {hs:g} m; change waves.{pkey} or the band (and hydrodynamics.omega_min/"
                f"omega_max with it)", f"waves.{pkey}", period, "spectrum-band", source))
        return out
    bem_hm0 = hm0_between(max(w_lo, b_lo), min(w_hi, b_hi), True)
    if bem_hm0 / hs < 1 - HM0_TOLERANCE:
        text, key, value = _bem_range(bem, f"waves.{pkey}", period)
        out.append(Problem(
            f"the {kind} spectrum (hs = {hs:g} m, {pkey} = {period:g} s) holds {where}, but {text} forces only "
            f"a part with Hm0 = {bem_hm0:.3g} m (outside it the excitation is zero); widen the BEM range", key, value,
            "spectrum-bem-band", source))
    return out


def _bem_range(bem: Any, key: str, value: Any) -> tuple[str, str, Any]:
    """How a message names the BEM frequency range, the key and value it points at.

    moorfat's own BEM: ``hydrodynamics.omega_min..omega_max`` and the given key; a BEM
    result file (``hydrodynamics.file``): the file, whose grid is the range.
    """
    from ..hydro.library import BemFile

    b_lo, b_hi = float(bem.omega_min), float(bem.omega_max)
    if isinstance(bem, BemFile):
        name = Path(str(bem.file)).name
        return f"the frequency grid of the BEM file {name}, {b_lo:g}..{b_hi:g} rad/s,", "hydrodynamics.file", name
    return f"the BEM range hydrodynamics.omega_min..omega_max = {b_lo:g}..{b_hi:g} rad/s", key, value


def _energy_band_text(density: Callable, hs: float) -> str:
    """``"99 % of its energy between a and b rad/s"`` from a wide grid."""
    import numpy as np

    w = np.geomspace(1e-3, 1e2, 8001)
    s = density(w)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(w))])
    if not (np.all(np.isfinite(cum)) and cum[-1] > 0):
        return "no finite energy"
    lo = float(w[np.searchsorted(cum, 0.005 * cum[-1])])
    hi = float(w[min(np.searchsorted(cum, 0.995 * cum[-1]), len(w) - 1)])
    return f"99 % of its energy between {lo:.3g} and {hi:.3g} rad/s"


def _record_rules(waves: Any, settings: Any, bem: Any, source: str | None, record: Any) -> list[Problem]:
    import numpy as np

    out = []
    path = record.source or str(waves.file)
    if record.duration < float(settings.duration) - 1e-9 * max(1.0, record.duration):
        out.append(Problem(
            f"the measured record {path} covers {record.duration:.6g} s: the sea would be calm after it; allowed "
            f"simulation.duration <= {record.duration:.6g} s", "simulation.duration", settings.duration,
            "record-length", source))
    eta = np.asarray(record.eta, dtype=float)
    eta = eta - eta.mean()
    peak = float(np.max(np.abs(eta))) if len(eta) else 0.0
    eta = eta / peak if peak > 0 else eta  # scaled: the ratio below cannot overflow
    spec = np.abs(np.fft.rfft(eta)) ** 2
    spec[0] = 0.0
    if len(spec) > 1 and spec.sum() > 0:
        omega = 2 * math.pi * np.fft.rfftfreq(len(eta), record.dt)
        b_hi = float(bem.omega_max)
        inside = float(spec[omega <= b_hi].sum() / spec.sum())
        if math.sqrt(inside) < 1 - HM0_TOLERANCE:
            text, key, value = _bem_range(bem, "hydrodynamics.omega_max", b_hi)
            out.append(Problem(
                f"only {inside:.1%} of the variance of the measured record {path} lies below the upper end of "
                f"{text} (above it the excitation is zero); raise it", key, value, "record-bem-band", source))
    return out


def _given(obj: Any) -> dict[str, Any]:
    """A dataclass's fields that differ from their defaults (the defaults are valid by definition)."""
    from dataclasses import MISSING, fields

    out = {}
    for f in fields(obj):
        v = getattr(obj, f.name)
        default = f.default if f.default is not MISSING else MISSING
        if v is not None and (default is MISSING or v != default):
            out[f.name] = v
    return out


def _spec_tables(spec: Any) -> dict[str, dict[str, Any]]:
    """The typed record's values as the tables they came from (defaults left out), for the schema."""
    floater = spec.device.floater
    device = {k: v for k, v in _given(spec.device).items() if k != "floater"}
    device.update({k: v for k, v in _given(floater).items() if k not in ("kind", "profile")})
    env = spec.environment
    tables = {"device": device, "environment": {"water_depth": env.water_depth, "rho": env.rho, "g": env.g},
              "waves": spec.waves_section, "hydrodynamics": _given(spec.bem), "simulation": _given(spec.settings)}
    schema = run_schema()
    return {section: {k: v for k, v in table.items() if k in schema[section]} for section, table in tables.items()}


def check_record(spec: Any, *, hydro: Any = None, record: Any = None, schema: bool = True) -> list[Problem]:
    """Every problem of one record's inputs (the rules of the module docstring), building nothing.

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
        The record (its ``seed`` applied).
    hydro : moorfat.hydro.radiation.HydroModel, optional
        The hydrodynamic model once known: adds its added mass to the mechanical poles
        and checks its radiation state-space poles.
    record : moorfat.waves.WaveRecord, optional
        A measured record already read (waves of kind ``record``); read here otherwise.
    schema : bool
        Also hold the record's values against the schema (a spec varied in Python,
        :meth:`~moorfat.sim.record.RecordSpec.with_device`); a configuration file's are
        checked by :func:`moorfat.inputs.schema.check_config_data` when it is read.

    Returns
    -------
    list of Problem
        Empty when the record can be run as asked.
    """
    from ..sim.simulation import model_problems

    source = spec.source
    settings, waves, bem = spec.settings, spec.run_waves, spec.bem
    if schema:
        tables = _spec_tables(spec)
        fields = run_schema()
        out = [p for section, table in tables.items()
               for p in check_table(table, fields[section], prefix=section, source=source, required=False)]
        if out:
            return out
    try:
        point = spec.operating_point
    except InputError as exc:
        return [Problem(exc.reason, exc.key, exc.value, exc.rule or "statics", source)]
    out = check_geometry(point, source=source)
    if out:
        return out
    out = _hydro_band(bem, source) + check_waves(waves, source=source)
    if out:
        return out
    dt = float(settings.dt)
    sample = float(settings.output_step or dt)
    sample_key = "simulation.output_step" if settings.output_step else "simulation.dt"
    kind = waves.kind
    if kind == "record" and record is None:
        from ..waves.specs import record_path
        from ..waves.synthesis import read_wave_record

        try:
            record = read_wave_record(record_path(waves.file, source))
        except InputError as exc:
            return [Problem(exc.reason, f"waves.file{': ' + exc.key if exc.key else ''}",
                            exc.value if exc.value is not None else waves.file, exc.rule or "record-file",
                            exc.source or source)]
    out += model_problems(point, settings, source=source)
    # the record window
    duration = float(settings.duration)
    if settings.ramp_duration is not None and settings.ramp_duration >= duration:
        out.append(Problem(f"the ramp must end before the record does (duration = {duration:g} s)",
                           "simulation.ramp_duration", settings.ramp_duration, "record-window", source))
    start = settings.summary_start if settings.summary_start is not None else settings.ramp_duration
    if start is not None and (duration - start) < MIN_WINDOW_SAMPLES * sample:
        key = "simulation.summary_start" if settings.summary_start is not None else "simulation.ramp_duration"
        out.append(Problem(
            f"leaves {max(duration - start, 0):.4g} s of the {duration:g} s record to analyse, fewer than "
            f"{MIN_WINDOW_SAMPLES} samples of {sample:g} s; allowed <= {duration - MIN_WINDOW_SAMPLES * sample:.6g} s "
            "(or lengthen simulation.duration)", key, start, "record-window", source))
    elif start is None and duration < 2 * MIN_WINDOW_SAMPLES * sample:
        out.append(Problem(
            f"holds fewer than {2 * MIN_WINDOW_SAMPLES} samples of {sample:g} s (half of it is the default ramp); "
            f"allowed duration >= {2 * MIN_WINDOW_SAMPLES * sample:g} s", "simulation.duration", duration,
            "record-window", source))
    # time step against the waves
    w_force = _forcing_omega(waves, bem)
    if w_force is not None and w_force * dt > 2 * math.pi / STEPS_PER_WAVE_PERIOD:
        limit = 2 * math.pi / STEPS_PER_WAVE_PERIOD / w_force
        what = {"regular": "the wave period", "irregular": "the highest wave component (min of waves.omega_max "
                "and hydrodynamics.omega_max)", "record": "the highest BEM frequency"}[kind]
        out.append(Problem(
            f"too long for {what}, {w_force:.4g} rad/s: fewer than {STEPS_PER_WAVE_PERIOD} steps per period; "
            f"allowed dt <= {limit:.4g} s", "simulation.dt", dt, "dt-waves", source))
    out += _stability(point, dt, source, hydro)
    out += _contact_sampling(point, sample, sample_key, source, hydro)
    if out:
        return out
    # the sea state asked for is the sea state simulated
    b_lo, b_hi = float(bem.omega_min), float(bem.omega_max)
    if kind == "irregular":
        out += _spectrum_band(waves, settings, bem, source)
    elif kind == "regular":
        w = 2 * math.pi / float(waves.period)
        if not (b_lo <= w <= b_hi):
            text, key, value = _bem_range(bem, "waves.period", waves.period)
            out.append(Problem(
                f"its frequency {w:.4g} rad/s lies outside {text} (the excitation there is extrapolated or zero); "
                f"allowed period {2 * math.pi / b_hi:.4g}..{2 * math.pi / b_lo:.4g} s", key, value,
                "wave-bem-band", source))
    elif kind == "record":
        out += _record_rules(waves, settings, bem, source, record)
    return out


def _heave_mass(point: Any, hydro: Any) -> float:
    return float(point.mass) + (float(hydro.added_mass_inf[1]) if hydro is not None else 0.0)


def _stability(point: Any, dt: float, source: str | None, hydro: Any) -> list[Problem]:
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


def _contact_sampling(point: Any, sample: float, key: str, source: str | None, hydro: Any) -> list[Problem]:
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


# ============================================================================ study rules
def check_study_table(study: Any, *, source: str | None = None) -> list[Problem]:
    """Every problem of a study file's ``[study]`` table: the schema, then the rules across its keys.

    ``seeds`` or ``n_seeds``, not both (rule ``exclusive``); seeds distinct (``unique``);
    each tide case a table whose fractions total 1 at distinct levels
    (:func:`moorfat.model.tide.check_tide_cases`, rule ``tide``); ``dff`` a number >= 1 or
    a key of the DFF data file (:func:`moorfat.fatigue.damage.resolve_dff`, rule ``dff``).
    """
    from .schema import study_fields

    out = check_table(study, study_fields(), prefix="study", source=source)
    if out:
        return out
    if "seeds" in study and "n_seeds" in study:
        out.append(Problem("give seeds or n_seeds, not both", "study.seeds", study["seeds"], "exclusive", source))
    seeds = study.get("seeds")
    if seeds is not None and len(set(seeds)) != len(seeds):
        out.append(Problem("must be a non-empty list of distinct integers", "study.seeds", seeds, "unique", source))
    from .schema import MAX_SEEDS

    if seeds is not None and len(seeds) > MAX_SEEDS:
        out.append(Problem(f"at most {MAX_SEEDS} seeds", "study.seeds", len(seeds), "range", source))
    tide = study.get("tide")
    if isinstance(tide, list):
        bad = [i for i, c in enumerate(tide) if not isinstance(c, dict)]
        if bad:
            out.append(Problem("each tide case is a table {level, fraction, pretension?}", f"study.tide[{bad[0]}]",
                               tide[bad[0]], "tide", source))
        else:
            from ..model.tide import check_tide_cases

            try:
                check_tide_cases(tide, source=source)
            except InputError as exc:
                out.append(Problem(exc.reason, exc.key, exc.value, exc.rule or "tide", exc.source or source))
    if "dff" in study:
        from ..fatigue.damage import resolve_dff

        try:
            resolve_dff(study["dff"])
        except InputError as exc:
            out.append(Problem(exc.reason, "study.dff", study["dff"], exc.rule or "dff", source))
    return out


# ================================================================================ budget
def estimate_run(spec: Any, *, record: Any = None) -> tuple[budget.RecordEstimate, budget.BemEstimate]:
    """Estimates of one record and of its BEM problem (see :mod:`moorfat.inputs.budget`).

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
    record : moorfat.waves.WaveRecord, optional
        A measured record already read (its samples enter the estimate).
    """
    from ..hydro.library import BemFile

    bem = spec.bem
    rec = budget.estimate_record(spec.settings, spec.run_waves, hydro_omega_max=float(bem.omega_max),
                                 record_samples=0 if record is None else len(record.eta))
    if isinstance(bem, BemFile):  # coefficients read from a BEM result, no solve: the memory of its files
        from ..hydro.io import file_set

        size = sum(f.stat().st_size for _, f in file_set(bem.file, bem.format))
        return rec, budget.BemEstimate(n_panels=0, n_omega=int(bem.n_omega or 0), bytes=int(size))
    point = spec.operating_point
    est = budget.estimate_bem(point.device.floater, panel_size=bem.panel_size, n_omega=int(bem.n_omega),
                              lid=bool(bem.lid), immersion=float(point.immersion), omega_max=float(bem.omega_max),
                              water_depth=float(point.water_depth), g=float(point.g))
    return rec, est


def check_budget(record: budget.RecordEstimate | None, bem: budget.BemEstimate | None = None, *,
                 max_memory: int | None = None, workers: int = 1, source: str | None = None,
                 n_records: int = 1) -> list[Problem]:
    """Memory of ``workers`` records at once (and of the BEM) against the limit.

    Parameters
    ----------
    record : RecordEstimate or None
        The largest record.
    bem : BemEstimate, optional
        The largest BEM problem (solved one at a time).
    max_memory : int, optional
        A user's limit [bytes] (``--max-memory``); the machine's available memory bounds
        it in any case.
    workers : int
        Records held at once (worker processes).
    n_records : int
        Records of the run (for the message).
    """
    limit, where = budget.memory_limit(max_memory)
    out = []
    if limit is None:
        return out
    if record is not None:
        need = record.bytes * max(1, int(workers))
        if need > limit:
            per = f" ({workers} workers at once)" if workers > 1 else ""
            steps = f"{record.n_steps:.3g}" if record.n_steps < budget._MAX_COUNT else "over 1e18"
            # name the one of the two furthest from its usual value (1800 s, 0.1 s)
            long = math.log(max(record.duration, 1e-300) / 1800.0) >= math.log(0.1 / max(record.dt, 1e-300))
            key, value = ("simulation.duration", record.duration) if long else ("simulation.dt", record.dt)
            out.append(Problem(
                f"the record needs about {budget.format_bytes(need)}{per} ({steps} steps of {record.dt:g} s"
                f"{f', {record.n_wave_components:.3g} wave components' if record.n_wave_components > 1 else ''}"
                f", about {_duration_text(record.seconds)} of computing), more than {where}; shorten "
                f"simulation.duration or lengthen simulation.dt", key, value, "memory-budget", source))
    if bem is not None and bem.bytes > limit:
        out.append(Problem(
            f"the BEM mesh would have up to {bem.n_panels:.3g} panels needing about {budget.format_bytes(bem.bytes)}, "
            f"more than {where}; raise hydrodynamics.panel_size (the default has six panels per wavelength at "
            f"hydrodynamics.omega_max), lower hydrodynamics.omega_max or check device.radius", "hydrodynamics.panel_size",
            None, "memory-budget", source))
    return out


def _duration_text(seconds: float) -> str:
    for unit, scale in (("years", 3.15576e7), ("days", 86400.0), ("hours", 3600.0), ("minutes", 60.0)):
        if seconds >= 2 * scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.3g} s"


# ============================================================================ CLI options
def number_option(*, low: float | None = None, high: float | None = None, low_open: bool = False,
                  integer: bool = False, what: str = "a number") -> Callable[[str], float]:
    """An argparse ``type=`` that accepts a finite number in range, else one clear line.

    Parameters
    ----------
    low, high : float, optional
        Bounds.
    low_open : bool
        Exclude ``low``.
    integer : bool
        Accept integers only.
    what : str
        What is allowed, with the unit (``"a positive diameter [m]"``).
    """
    field = Field("integer" if integer else "number", allowed=what, low=low, high=high, low_open=low_open)

    def parse(text: str) -> float:
        try:
            value: Any = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
        problem = check_value(value, field, key="")
        if problem is not None:
            raise argparse.ArgumentTypeError(f"must be {what} ({field.range_text()}), got {text!r}")
        return value

    parse.__name__ = what
    return parse


def check_output_path(path: str | os.PathLike, *, key: str = "--out", directory: bool = True) -> list[Problem]:
    """Whether an output directory (or file) can be created and written, before a run starts."""
    p = Path(path)
    target = p if directory else p.parent
    probe = target
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if directory and p.exists() and not p.is_dir():
        return [Problem("exists and is not a directory", key, str(path), "output-path")]
    if not directory and p.is_dir():
        return [Problem("is a directory, not a file", key, str(path), "output-path")]
    if not probe.is_dir():
        return [Problem(f"cannot be created: {str(probe)!r} is not a directory", key, str(path), "output-path")]
    if not os.access(probe, os.W_OK | os.X_OK):
        return [Problem(f"cannot be created: no write permission in {str(probe)!r}", key, str(path), "output-path")]
    return []


def check_optimise_table(table: Any, *, source: str | None = None) -> list[Problem]:
    """Every problem of a study's ``[optimise]`` table (issue 23).

    The schema (:func:`moorfat.inputs.schema.optimise_fields`), then: each variable a
    ``section.key`` of the run schema with ``{low < high}`` (``step`` and ``log`` not
    together, ``log`` needs ``low > 0``, an ``integer`` variable integer bounds) or
    ``{choices}`` alone (rule ``variable``); each objective a known name, listed once;
    each constraint a known configuration column with one finite ``min`` or ``max``
    (rule ``constraint``).
    """
    from .schema import (OPTIMISE_CONSTRAINTS, OPTIMISE_OBJECTIVES, check_dotted_key, check_table,
                         optimise_fields, optimise_variable_fields)

    out = check_table(table, optimise_fields(), prefix="optimise", source=source)
    if out:
        return out
    objective = table.get("objective", "aep")
    names = [objective] if isinstance(objective, str) else objective
    if not names or len(set(map(str, names))) != len(names) or any(n not in OPTIMISE_OBJECTIVES for n in names):
        out.append(Problem(f"objectives are distinct names of {', '.join(OPTIMISE_OBJECTIVES)}", "optimise.objective",
                           objective, "choice", source))
    variables = table["variables"]
    if not variables:
        out.append(Problem("give at least one variable", "optimise.variables", variables, "missing", source))
    for key, spec in variables.items():
        where = f"optimise.variables.{key}"
        problem = check_dotted_key(key, source=source, where="optimise.variables.")
        if problem is not None:
            out.append(problem)
            continue
        sub = check_table(spec, optimise_variable_fields(), prefix=where, source=source)
        if sub:
            out.extend(sub)
            continue
        if "choices" in spec:
            if set(spec) != {"choices"}:
                out.append(Problem("a choice variable is { choices = [...] } alone", where, spec, "variable", source))
            elif len({repr(v) for v in spec["choices"]}) != len(spec["choices"]):
                out.append(Problem("choices must be distinct", where, spec["choices"], "variable", source))
            continue
        if "low" not in spec or "high" not in spec or not spec["low"] < spec["high"]:
            out.append(Problem("a range variable needs low < high (or give { choices = [...] })", where, spec,
                               "variable", source))
        elif spec.get("log") and spec.get("step") is not None:
            out.append(Problem("give step or log, not both", where, spec, "variable", source))
        elif spec.get("log") and spec["low"] <= 0:
            out.append(Problem("a log-scale variable needs low > 0", where, spec, "variable", source))
        elif spec.get("type") == "integer" and not all(isinstance(spec.get(k, 1), int) for k in ("low", "high", "step")):
            out.append(Problem("an integer variable has integer low, high and step", where, spec, "variable",
                               source))
    for key, bound in (table.get("constraints") or {}).items():
        where = f"optimise.constraints.{key}"
        if key not in OPTIMISE_CONSTRAINTS:
            out.append(Problem(f"not a constrainable column; allowed: {', '.join(OPTIMISE_CONSTRAINTS)}", where, bound,
                               "constraint", source))
        elif not isinstance(bound, dict) or len(bound) != 1 or next(iter(bound)) not in ("min", "max") \
                or isinstance(next(iter(bound.values())), bool) \
                or not isinstance(next(iter(bound.values())), (int, float)) \
                or not math.isfinite(next(iter(bound.values()))):
            out.append(Problem(f"a constraint is {{ min = X }} or {{ max = X }} with X a finite number "
                               f"[{OPTIMISE_CONSTRAINTS[key]}]", where, bound, "constraint", source))
    return out
