"""One validation layer: the cross-field rules of a record, of a file hull and of a study table.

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

  ``statics``
      the device has a design point and an operating point in its water
      (:func:`moorfat.model.statics.equilibrium`)
  ``seabed-clearance``
      the floater bottom above the seabed unit
  ``out-of-water``
      the floater not entirely out of the water
  ``tether-length``
      the line spans the water column: seabed unit + tether + fairlead offset + immersion
      equals the depth (from above and below)
  ``hydro-band``
      ``0 < hydrodynamics.omega_min < omega_max``
  ``wave-band``
      ``waves.omega_min < omega_max``
  ``dt-waves``
      at least :data:`STEPS_PER_WAVE_PERIOD` steps per period of the highest wave frequency
      that forces the body
  ``dt-stability``
      every linear pole (heave and surge oscillators with the PTO damping, the radiation
      state-space poles when the hydrodynamic model is known) inside the RK4 stability
      region (:mod:`moorfat.inputs.stability`)
  ``contact-sampling``
      at least :data:`SAMPLES_PER_CONTACT_PERIOD` output samples per period of the stiffest
      contact (end-stop buffer, elastic tether; :mod:`moorfat.inputs.stability`)
  ``record-window``
      ramp and summary start inside the record, at least :data:`MIN_WINDOW_SAMPLES` samples
      analysed after them
  ``spectrum-band``
      the synthesised record's Hm0 within :data:`HM0_TOLERANCE` of the asked ``hs``
      (spectrum inside ``waves.omega_min..omega_max``, frequency grid fine enough)
  ``spectrum-bem-band``
      the same inside the BEM range (above it the excitation is zero)
  ``wave-bem-band``
      a regular wave's frequency inside the BEM range
  ``record-length``
      a measured record at least as long as the simulation
  ``record-bem-band``
      a measured record's variance inside the BEM range (with ``hydrodynamics.file``, the
      BEM range is the file's grid and the three ``*-bem-band`` rules name the file)
  ``elastic-tether-damping``, ``convolution-contact``
      model combinations the integrator does not support
      (:func:`moorfat.sim.simulation.model_problems`, the simulator's own rule, reported
      here before a run)
* **File hulls and BEM files** (:func:`file_hull_problems`, rules ``file-hull``,
  ``bem-file-keys``): across ``[device]`` and ``[hydrodynamics]``, on the tables.
* **Study table** (:func:`check_study_table`): the ``[study]`` keys' rules.
* **Budget** (:func:`moorfat.inputs.budget.check_budget`, re-exported here): memory of the
  record(s) and of the BEM against the machine and ``--max-memory``.
* **Command-line options** (:mod:`moorfat.inputs.options`, re-exported here).

A study checker uses the same primitives: :func:`check_record` for every record it
expands, :func:`check_budget` with its number of workers, and
:func:`~moorfat.errors.raise_problems` (or the list itself, to report them all).
"""

from __future__ import annotations

import math
from pathlib import Path
from collections.abc import Mapping
from typing import Any, Callable

from . import budget
from ..errors import InputError, Problem, raise_problems, suggest  # noqa: F401 (re-exported)
from .budget import check_budget, estimate_run  # noqa: F401 (re-exported)
from .options import check_output_path, number_option  # noqa: F401 (re-exported)
from .schema import (Field, check_config_data, check_points, check_table, check_value,  # noqa: F401 (re-exported)
                     component_fields, run_schema)
from .stability import (SAMPLES_PER_CONTACT_PERIOD, contact_sampling_problems,  # noqa: F401 (re-exported)
                        rk4_amplification, stability_problems)

#: Relative tolerance of the synthesised Hm0 against the asked ``hs`` [-].
HM0_TOLERANCE = 0.05
#: Fewest time steps per period of the highest forcing wave frequency.
STEPS_PER_WAVE_PERIOD = 8
#: Fewest output samples after the ramp / summary start.
MIN_WINDOW_SAMPLES = 10
#: Wave components up to which the Hm0 check sums the exact grid (an integral beyond).
EXACT_GRID_LIMIT = 20000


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
    out += stability_problems(point, dt, source, hydro)
    out += contact_sampling_problems(point, sample, sample_key, source, hydro)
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


# ============================================================ file hulls and BEM files
#: ``[hydrodynamics]`` keys of moorfat's own BEM, which do not apply to a file.
BEM_KEYS = ("omega_min", "omega_max", "n_omega", "panel_size", "lid", "cache_dir")
#: ``[device]`` keys of a file hull (its statics) and of a shaped floater (its shape).
FILE_HULL_KEYS = ("displaced_volume", "waterplane_area", "draft")
SHAPE_KEYS = ("radius", "height", "chamfer_length", "profile")


def file_hull_problems(device: Mapping[str, Any], hydrodynamics: Mapping[str, Any], *,
                       source: str | None = None) -> list[Problem]:
    """Rules across ``[device]`` and ``[hydrodynamics]`` of a file-based configuration.

    * ``floater = "file"`` needs ``hydrodynamics.file``; its body frame is its design
      waterline (``immersion = 0``: the file's coefficients hold at that draft); its
      hydrostatics are linear (no shape for the instantaneous volume) and it has no
      slow-drift model (the reflection coefficients are a hemisphere's).
    * A file hull is given by its statics (``displaced_volume``, ``waterplane_area``,
      ``draft``, all required), a shaped floater by its shape (``radius``, ``height``,
      ``chamfer_length``, ``profile``): neither takes the other's keys.
    * With ``hydrodynamics.file`` the BEM keys (:data:`BEM_KEYS`) do not apply;
      ``format`` and ``length_scale`` need a file, ``length_scale`` a WAMIT one.

    Returns
    -------
    list of moorfat.errors.Problem
    """
    out = []
    file_hull = isinstance(device, Mapping) and device.get("floater") == "file"
    has_file = isinstance(hydrodynamics, Mapping) and "file" in hydrodynamics
    if file_hull:
        if not has_file:
            out.append(Problem('a file hull takes its coefficients from a BEM result: give hydrodynamics.file',
                               "hydrodynamics.file", None, "file-hull", source))
        if device.get("immersion", 0.0) != 0:
            out.append(Problem("a file hull's body frame is its design waterline (the draft of the file's "
                               "coefficients): allowed immersion = 0", "device.immersion", device.get("immersion"),
                               "file-hull", source))
        if device.get("hydrostatics", "linear") != "linear":
            out.append(Problem('a file hull has no shape for the instantaneous submerged volume: allowed "linear" '
                               '(for nonlinear hydrostatics give the hull\'s profile, floater = "profile")',
                               "device.hydrostatics", device.get("hydrostatics"), "file-hull", source))
        if device.get("slow_drift"):
            out.append(Problem("the slow-drift force uses a hemisphere's reflection coefficients scaled by the "
                               "radius: not available for a file hull", "device.slow_drift", True, "file-hull",
                               source))
    if isinstance(hydrodynamics, Mapping) and has_file:
        for key in BEM_KEYS:
            if key in hydrodynamics:
                out.append(Problem("the coefficients come from hydrodynamics.file; keys of moorfat's own BEM do not "
                                   "apply", f"hydrodynamics.{key}", hydrodynamics[key], "bem-file-keys", source))
    elif isinstance(hydrodynamics, Mapping):
        for key in ("format", "length_scale"):
            if key in hydrodynamics:
                out.append(Problem("only with hydrodynamics.file", f"hydrodynamics.{key}", hydrodynamics[key],
                                   "bem-file-keys", source))
    if isinstance(device, Mapping) and "floater" in device:
        other = SHAPE_KEYS if file_hull else FILE_HULL_KEYS
        for key in other:
            if key in device:
                what = "a file hull is given by its statics" if file_hull else \
                    'only for floater = "file" (a shaped floater\'s statics come from its shape)'
                out.append(Problem(what, f"device.{key}", device[key], "file-hull", source))
        if file_hull:
            out.extend(Problem('required for floater = "file"', f"device.{key}", None, "missing", source)
                       for key in FILE_HULL_KEYS if key not in device)
    return out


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
    if seeds is not None:
        from ..studies.sweep import seed_problems

        out += seed_problems(seeds, key="study.seeds", source=source)
    from .schema import MAX_SEEDS

    if seeds is not None and len(seeds) > MAX_SEEDS:
        out.append(Problem(f"at most {MAX_SEEDS} seeds", "study.seeds", len(seeds), "range", source))
    tide = study.get("tide")
    if isinstance(tide, list):
        from ..model.tide import check_tide_cases

        try:
            check_tide_cases(tide, source=source, key="study.tide", tables=True)
        except InputError as exc:
            out.append(Problem(exc.reason, exc.key, exc.value, exc.rule or "tide", exc.source or source))
    if "dff" in study:
        from ..fatigue.damage import resolve_dff

        try:
            resolve_dff(study["dff"])
        except InputError as exc:
            out.append(Problem(exc.reason, "study.dff", study["dff"], exc.rule or "dff", source))
    return out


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
