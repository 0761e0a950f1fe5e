"""One validation layer: typed schema, cross-field rules and the resource budget.

Every check here reads inputs and returns :class:`Problem` objects; nothing is built that
a run would build (no wave synthesis, no BEM, no array of the record's size), so a
configuration is judged in milliseconds whatever its duration. :func:`raise_problems`
turns the first problem into the one documented exception, :class:`moorfat.errors.InputError`
(``source``, ``key``, ``value``, ``rule``).

Layers
------
* **Schema** (:class:`Field`, :func:`check_table`, :func:`check_config_data`): type,
  finiteness, range with units, choices, required keys, unknown keys with a "did you
  mean" suggestion (:func:`suggest`). The run configuration's schema is
  :func:`run_schema` (types from :data:`moorfat.inputs.config.SCHEMA`, ranges from
  :data:`RANGES`).
* **Rules** across fields of a run (:func:`check_run`, :func:`check_record`), named by
  ``rule``:

  ``hydro-band``
      ``0 < hydrodynamics.omega_min < omega_max``
  ``tether-length``
      the line spans the water column: seabed unit + tether + fairlead offset + immersion
      equals the depth (from above and below)
  ``dt-waves``
      at least :data:`STEPS_PER_WAVE_PERIOD` steps per period of the highest wave frequency
      that forces the body
  ``dt-stability``
      every linear pole (heave and surge oscillators with the PTO damping, the radiation
      state-space poles when the hydrodynamic model is known) inside the RK4 stability
      region
  ``contact-sampling``
      at least :data:`SAMPLES_PER_CONTACT_PERIOD` output samples per period of the stiffest
      contact (end-stop buffer, elastic tether)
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
* **Budget** (:func:`check_budget`, :mod:`moorfat.inputs.budget`): memory of the record(s) and
  of the BEM against the machine and ``--max-memory``.

A study checker uses the same primitives: :func:`check_table` for its own tables,
:func:`check_record` for every record it expands, :func:`check_budget` with its number
of workers, and :func:`raise_problems` (or the list itself, to report them all).
"""

from __future__ import annotations

import argparse
import difflib
import functools
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

from . import budget
from ..errors import InputError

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

_WAVE_KINDS = ("calm", "regular", "irregular", "record")
_PERIOD_KEYS = ("tp", "te", "t02", "t01")


# ============================================================================ problems
@dataclass(frozen=True)
class Problem:
    """One thing wrong with an input.

    Attributes
    ----------
    message : str
        What is wrong and what is allowed.
    key : str or None
        Dotted key (``"simulation.dt"``) or option (``"--out"``).
    value : object
        The offending value (``None`` when there is none, e.g. a missing key).
    rule : str
        Name of the rule (``"type"``, ``"range"``, ``"choice"``, ``"unknown-key"``,
        ``"missing"``, a cross-field rule of the module docstring, ``"memory-budget"``).
    source : str or None
        File or origin of the value.
    """

    message: str
    key: str | None = None
    value: Any = None
    rule: str = "schema"
    source: str | None = None

    def to_error(self) -> InputError:
        """This problem as the :class:`moorfat.errors.InputError` to raise."""
        return InputError(self.message, source=self.source, key=self.key, value=self.value, rule=self.rule)


def raise_problems(problems: Iterable[Problem]) -> None:
    """Raise the first problem as an :class:`~moorfat.errors.InputError`; nothing if none.

    The error's ``problems`` attribute holds the whole list; its message says how many
    more there are.
    """
    problems = list(problems)
    if not problems:
        return
    first = problems[0]
    if len(problems) > 1:
        n = len(problems) - 1
        first = Problem(f"{first.message} ({n} more problem{'s' if n > 1 else ''} after this one)", first.key,
                        first.value, first.rule, first.source)
    err = first.to_error()
    err.problems = problems
    raise err


def suggest(name: str, candidates: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the closest candidate (difflib), else ``""``."""
    match = difflib.get_close_matches(str(name), [str(c) for c in candidates], n=1, cutoff=0.6)
    return f" (did you mean {match[0]!r}?)" if match else ""


# ============================================================================== schema
@dataclass(frozen=True)
class Field:
    """Type, range and choices of one key.

    Parameters
    ----------
    kind : str
        ``"number"`` (int or float, finite), ``"integer"``, ``"string"``, ``"bool"``,
        ``"list"`` or ``"table"``.
    required : bool
        The key must be present.
    allowed : str
        What is allowed, with the unit, as shown to the user.
    low, high : float, optional
        Range bounds (in the key's unit).
    low_open, high_open : bool
        Exclude the bound itself.
    choices : tuple of str, optional
        Allowed strings.
    """

    kind: str
    required: bool = False
    allowed: str = ""
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] | None = None

    def range_text(self) -> str:
        """The range as ``"0 < x <= 1000"``."""
        parts = []
        if self.low is not None:
            parts.append(f"{self.low:g} {'<' if self.low_open else '<='} ")
        parts.append("x")
        if self.high is not None:
            parts.append(f" {'<' if self.high_open else '<='} {self.high:g}")
        return "".join(parts)


_KIND_TEXT = {"number": "a number", "integer": "an integer", "string": "a string", "bool": "true or false",
              "list": "a list", "table": "a table"}


def check_value(value: Any, field: Field, *, key: str, source: str | None = None) -> Problem | None:
    """The problem with one value of a key, or ``None`` if it is allowed."""
    allowed = field.allowed or _KIND_TEXT[field.kind]
    bad_type = Problem(f"must be {allowed} (got {type(value).__name__})", key, value, "type", source)
    if field.kind in ("number", "integer"):
        if isinstance(value, str) and field.choices is not None:  # a number or a keyword ("auto")
            if value in field.choices:
                return None
            return Problem(f"must be {allowed}{suggest(value, field.choices)}", key, value, "choice", source)
        if isinstance(value, bool) or not isinstance(value, (int, float) if field.kind == "number" else int):
            return bad_type
        if isinstance(value, float) and not math.isfinite(value):
            return Problem(f"must be finite: {allowed}", key, value, "finite", source)
        lo, hi = field.low, field.high
        if (lo is not None and (value < lo or (field.low_open and value == lo))) or \
                (hi is not None and (value > hi or (field.high_open and value == hi))):
            return Problem(f"out of range: must be {allowed}, {field.range_text()}", key, value, "range", source)
        return None
    types = {"string": str, "bool": bool, "list": list, "table": dict}[field.kind]
    if not isinstance(value, types):
        return bad_type
    if field.choices is not None and value not in field.choices:
        return Problem(f"allowed: {', '.join(field.choices)}{suggest(value, field.choices)}", key, value, "choice",
                       source)
    return None


def check_table(table: Any, fields: Mapping[str, Field], *, prefix: str = "", source: str | None = None,
                required: bool = True) -> list[Problem]:
    """Every schema problem of one table: unknown keys, types, ranges, missing keys.

    Parameters
    ----------
    table : mapping
        The values (e.g. one TOML table).
    fields : mapping of str to Field
        The schema.
    prefix : str
        Dotted prefix of the keys in messages (``"device"``).
    source : str, optional
        File, for messages.
    required : bool
        Check that required keys are present.
    """
    dot = f"{prefix}." if prefix else ""
    if not isinstance(table, Mapping):
        return [Problem("must be a table", prefix or None, table, "type", source)]
    out: list[Problem] = []
    for name, value in table.items():
        field = fields.get(name)
        if field is None:
            out.append(Problem(f"unknown key{suggest(name, fields)}; allowed: {', '.join(fields)}", f"{dot}{name}",
                               value, "unknown-key", source))
            continue
        problem = check_value(value, field, key=f"{dot}{name}", source=source)
        if problem is not None:
            out.append(problem)
    if required:
        for name, field in fields.items():
            if field.required and name not in table:
                out.append(Problem(f"missing required key ({field.allowed or _KIND_TEXT[field.kind]})", f"{dot}{name}",
                                   None, "missing", source))
    return out


#: Ranges of the run configuration's numbers: ``"section.key" -> (low, high, low_open)``
#: (units as in :data:`moorfat.inputs.config.SCHEMA`). The upper bounds are far beyond any
#: wave energy converter; they keep a typo (``1e30``) from reaching the solvers.
RANGES: dict[str, tuple[float | None, float | None, bool]] = {
    "device.radius": (0.0, 1e3, True),
    "device.height": (0.0, 1e3, True),
    "device.chamfer_length": (0.0, 1e3, False),
    "device.immersion": (-1e4, 1.1e4, False),
    "device.water_depth": (0.0, 1.1e4, True),
    "device.tether_length": (0.0, 1.1e4, True),
    "device.power_unit_height": (0.0, 1.1e4, False),
    "device.fairlead_offset": (0.0, 1e3, False),
    "device.mass": (0.0, 1e10, True),
    "device.pretension": (0.0, 1e10, False),
    "device.spring_stiffness": (0.0, 1e12, False),
    "device.pto_damping": (0.0, 1e12, False),
    "device.pto_exponent": (0.0, 10.0, True),
    "device.stroke_up": (0.0, 1e3, True),
    "device.stroke_down": (0.0, 1e3, True),
    "device.stroke_total": (0.0, 1e3, True),
    "device.end_stop_height": (0.0, 1e2, False),
    "device.stator_height": (0.0, 1e3, False),
    "device.end_stop_damping": (0.0, 1e12, False),
    "device.contact_stiffness": (0.0, 1e13, False),
    "device.contact_damping_ratio": (0.0, 1e2, False),
    "device.tether_stiffness": (0.0, 1e13, True),
    "device.loss_factor": (0.0, 1.0, True),
    "device.rated_power": (0.0, 1e10, True),
    "device.latch_threshold": (0.0, 1e2, False),
    "device.lock_damping": (0.0, 1e12, False),
    "device.displaced_volume": (0.0, 1e9, True),
    "device.waterplane_area": (0.0, 1e7, True),
    "device.draft": (0.0, 1e3, True),
    "device.rho": (0.0, 1e4, True),
    "device.g": (0.0, 1e2, True),
    "hydrodynamics.omega_min": (0.0, 1e2, True),
    "hydrodynamics.omega_max": (0.0, 1e2, True),
    "hydrodynamics.n_omega": (8, 10000, False),
    "hydrodynamics.panel_size": (0.0, 1e3, True),
    "hydrodynamics.length_scale": (0.0, 1e4, True),
    "waves.amplitude": (0.0, 50.0, False),
    "waves.period": (0.0, 1e3, True),
    "waves.phase": (-1e6, 1e6, False),
    "waves.hs": (0.0, 50.0, True),
    "waves.tp": (0.0, 1e3, True),
    "waves.te": (0.0, 1e3, True),
    "waves.t02": (0.0, 1e3, True),
    "waves.t01": (0.0, 1e3, True),
    "waves.gamma": (1.0, 20.0, False),
    "waves.seed": (0, 2**63 - 1, False),
    "waves.omega_min": (0.0, 1e2, True),
    "waves.omega_max": (0.0, 1e2, True),
    "simulation.duration": (0.0, None, True),
    "simulation.dt": (0.0, 3600.0, True),
    "simulation.ramp_duration": (0.0, None, False),
    "simulation.output_step": (0.0, None, True),
    "simulation.summary_start": (0.0, None, False),
    "simulation.initial_surge": (-1e4, 1e4, False),
    "simulation.initial_heave": (-1e4, 1e4, False),
    "fatigue.n_ref": (0.0, 1e15, True),
    "fatigue.del_m": (0.0, 100.0, True),
}


#: Keywords a number key also accepts (``tether_length = "auto"``).
KEYWORDS: dict[str, tuple[str, ...]] = {"device.tether_length": ("auto",)}


@functools.lru_cache(maxsize=1)
def _choices() -> dict[str, tuple[str, ...]]:
    from ..model.devices import CONTROLS, END_STOP_LAWS, HYDROSTATICS_MODELS, LOCK_MODELS, TETHER_MODELS
    from ..hydro.io import FORMATS
    from ..model.geometry import HULL_KINDS

    return {
        "device.floater": HULL_KINDS,
        "hydrodynamics.format": FORMATS,
        "device.tether_model": TETHER_MODELS,
        "device.hydrostatics": HYDROSTATICS_MODELS,
        "device.end_stop_law": END_STOP_LAWS,
        "device.control": CONTROLS,
        "device.lock_model": LOCK_MODELS,
        "waves.kind": _WAVE_KINDS,
        "simulation.radiation": ("state_space", "convolution"),
    }


def run_schema() -> dict[str, dict[str, Field]]:
    """Schema of the run configuration: ``section -> key -> Field``.

    Types, required keys and the allowed text come from :data:`moorfat.inputs.config.SCHEMA`,
    ranges from :data:`RANGES`, choices from the model modules' constants.
    """
    from .config import SCHEMA

    choices = _choices()
    out: dict[str, dict[str, Field]] = {}
    for section, keys in SCHEMA.items():
        out[section] = {}
        for key, (types, required, allowed) in keys.items():
            kinds = types if isinstance(types, tuple) else (types,)
            kind = ("number" if float in kinds else "integer" if int in kinds else "string" if str in kinds else
                    "bool" if bool in kinds else "list" if list in kinds else "table")
            lo, hi, lo_open = RANGES.get(f"{section}.{key}", (None, None, False))
            words = choices.get(f"{section}.{key}")
            if kind == "number" and str in kinds:  # a number or a keyword
                words = KEYWORDS.get(f"{section}.{key}", ("auto",))
            out[section][key] = Field(kind, bool(required), allowed, lo, hi, lo_open, False, words)
    return out


@functools.lru_cache(maxsize=1)
def _signals() -> tuple[str, ...]:
    from ..fatigue.damage import SIGNALS

    return tuple(SIGNALS)


def component_fields() -> dict[str, Field]:
    """Schema of one ``[[fatigue.components]]`` table."""
    return {
        "name": Field("string", allowed="a label"),
        "curve": Field("string", True, "a curve short name or a .toml/.csv file[#key]"),
        "diameter": Field("number", True, "a positive nominal diameter [m]", 0.0, 10.0, True),
        "grade": Field("string", allowed="a chain grade (R3, R3S, R4, R4S, R5)"),
        "mbs": Field("number", allowed="a positive breaking strength [N]", low=0.0, high=1e10, low_open=True),
        "signal": Field("string", allowed="the tension signal that loads it", choices=_signals()),
        "corrosion_allowance": Field("number", allowed="a diameter allowance >= 0 [m]", low=0.0, high=10.0),
        "corroded_fraction": Field("number", allowed="a fraction of the allowance", low=0.0, high=1.0),
        "kind": Field("string", allowed="chain, rope or structural"),
        "area": Field("number", allowed="a positive nominal area [m^2]", low=0.0, high=100.0, low_open=True),
    }


def check_points(points: Any, *, key: str, source: str | None = None, min_points: int = 3) -> list[Problem]:
    """A list of at least ``min_points`` ``[r, z]`` pairs of finite numbers [m]."""
    ok = isinstance(points, list) and len(points) >= min_points and all(
        isinstance(p, list) and len(p) == 2 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and abs(v) <= 1e3 for v in p)
        for p in points)
    if ok:
        return []
    return [Problem(f"must be a list of at least {min_points} [r, z] points of finite numbers within 1000 m",
                    key, points, "type", source)]


def check_config_data(data: Any, *, source: str | None = None) -> list[Problem]:
    """Schema problems of a parsed run configuration (sections, keys, types, ranges).

    Unknown sections and keys come first, then types and ranges, then missing sections
    and keys; ``[[fatigue.components]]`` items must be tables (their keys are checked by
    :func:`moorfat.fatigue.components_from_config`).
    """
    from .config import REQUIRED_SECTIONS

    schema = run_schema()
    if not isinstance(data, Mapping):
        return [Problem("a configuration must be a table of sections", None, None, "type", source)]
    out: list[Problem] = []
    for section, table in data.items():
        if section not in schema:
            out.append(Problem(f"unknown section{suggest(section, schema)}; allowed: {', '.join(schema)}", section,
                               None, "unknown-key", source))
            continue
        out.extend(check_table(table, schema[section], prefix=section, source=source, required=False))
    comps = data.get("fatigue", {}).get("components", []) if isinstance(data.get("fatigue"), Mapping) else []
    for i, item in enumerate(comps if isinstance(comps, list) else []):
        if not isinstance(item, Mapping):
            out.append(Problem("must be a table ([[fatigue.components]])", f"fatigue.components[{i}]", item, "type",
                               source))
        else:
            out.extend(check_table(item, component_fields(), prefix=f"fatigue.components[{i}]", source=source))
    device = data.get("device")
    if isinstance(device, Mapping) and "profile" in device:
        out.extend(check_points(device["profile"], key="device.profile", source=source))
    for section in REQUIRED_SECTIONS:
        if section not in data:
            out.append(Problem("missing section", f"[{section}]", None, "missing", source))
    for section, fields in schema.items():
        table = data.get(section)
        if isinstance(table, Mapping):
            out.extend(p for p in check_table(table, fields, prefix=section, source=source) if p.rule == "missing")
        elif section in REQUIRED_SECTIONS and section in data:
            pass  # "must be a table" reported above
    return out


# ====================================================================== cross-field rules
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


def _hydro_band(hydrodynamics: Mapping, source: str | None) -> list[Problem]:
    w_lo, w_hi = hydrodynamics.get("omega_min", 0.1), hydrodynamics.get("omega_max", 3.0)
    if not (0 < w_lo < w_hi):
        return [Problem(f"need 0 < omega_min < omega_max = {w_hi!r} [rad/s]", "hydrodynamics.omega_min", w_lo,
                        "hydro-band", source)]
    return []


def _tether(device: Any, source: str | None) -> list[Problem]:
    """From below (the existing check in Device is from above): the line must reach."""
    gap = device.water_depth - device.power_unit_height - device.fairlead_offset - device.immersion
    if device.tether_length < gap * (1 - 1e-3) - 1e-6:
        return [Problem(
            f"shorter than the water column it spans: water_depth - power_unit_height - fairlead_offset - "
            f"immersion = {gap:.6g} m; the line would end {gap - device.tether_length:.4g} m above the seabed unit. "
            f"Allowed tether_length = {gap:.6g} m (or raise device.power_unit_height by "
            f"{gap - device.tether_length:.4g} m)", "device.tether_length", device.tether_length, "tether-length",
            source)]
    return []


def _period_key(waves: Mapping) -> str | None:
    given = [k for k in _PERIOD_KEYS if k in waves]
    return given[0] if len(given) == 1 else None


def _forcing_omega(waves: Mapping, hydrodynamics: Mapping) -> float | None:
    """Highest frequency of the wave forcing the body [rad/s] (None: calm)."""
    kind = waves.get("kind")
    h_max = float(hydrodynamics.get("omega_max", 3.0))
    if kind == "regular":
        return 2 * math.pi / float(waves["period"])
    if kind == "irregular":
        return min(float(waves.get("omega_max", 3.0)), h_max)
    if kind == "record":
        return h_max
    return None


def check_waves(waves: Any, *, source: str | None = None) -> list[Problem]:
    """Structure of a ``[waves]`` table per kind (keys present, spectrum known); builds nothing."""
    if not isinstance(waves, Mapping):
        return [Problem("must be a table", "waves", waves, "type", source)]
    kind = waves.get("kind")
    out: list[Problem] = []
    if kind not in _WAVE_KINDS:
        return [Problem(f"allowed: {', '.join(_WAVE_KINDS)}{suggest(kind, _WAVE_KINDS)}", "waves.kind", kind,
                        "choice", source)]
    from ..sim.record import waves_from_section

    try:  # the typed waves: keys of the kind, required keys (the record chain's own check)
        waves_from_section(waves, source=source or "<config>")
    except InputError as exc:
        return [Problem(exc.reason, exc.key, exc.value, exc.rule or "waves", source)]
    if kind == "regular":
        for key in ("amplitude", "period"):
            if key not in waves:
                out.append(Problem("required for regular waves", f"waves.{key}", None, "missing", source))
    elif kind == "irregular":
        if "hs" not in waves:
            out.append(Problem("required for irregular waves", "waves.hs", None, "missing", source))
        periods = [k for k in _PERIOD_KEYS if k in waves]
        if len(periods) != 1:
            out.append(Problem("give exactly one of tp, te, t02, t01 for irregular waves", "waves",
                               periods or None, "missing" if not periods else "exclusive", source))
        w_lo, w_hi = waves.get("omega_min", 0.1), waves.get("omega_max", 3.0)
        if not (w_lo < w_hi):
            out.append(Problem(f"need omega_min < omega_max = {w_hi!r} [rad/s]", "waves.omega_min", w_lo,
                               "wave-band", source))
        if not out:
            from ..waves.spectra import spectral_density

            kw = {periods[0]: float(waves[periods[0]])}
            if "gamma" in waves:
                kw["gamma"] = float(waves["gamma"])
            try:
                spectral_density([0.5, 1.0], kind=waves.get("spectrum", "jonswap"), hm0=float(waves["hs"]), **kw)
            except InputError as exc:
                key = {"hm0": "hs"}.get(exc.key, exc.key) if exc.key in ("hm0", "gamma", *_PERIOD_KEYS) else "spectrum"
                out.append(Problem(exc.reason, f"waves.{key}", waves.get(key, exc.value), exc.rule or "spectrum",
                                   source))
    elif kind == "record" and "file" not in waves:
        out.append(Problem("required for a measured record", "waves.file", None, "missing", source))
    return out


def record_path(waves: Mapping, source: str | None) -> Path:
    """Path of ``waves.file``, relative paths resolved against the configuration file."""
    path = Path(str(waves["file"]))
    if not path.is_absolute() and source not in (None, "", "<config>", "<batch>"):
        path = Path(source).parent / path
    return path


def _spectrum_band(waves: Mapping, settings: Any, hydrodynamics: Mapping, source: str | None) -> list[Problem]:
    """Hm0 of the synthesised components (and of their part in the BEM range) vs ``hs``."""
    import numpy as np

    from ..waves.spectra import spectral_density

    pkey = _period_key(waves)
    hs = float(waves["hs"])
    kw = {pkey: float(waves[pkey])}
    if "gamma" in waves:
        kw["gamma"] = float(waves["gamma"])
    kind = waves.get("spectrum", "jonswap")

    def density(w):
        return spectral_density(w, kind=kind, hm0=hs, **kw)

    w_lo, w_hi = float(waves.get("omega_min", 0.1)), float(waves.get("omega_max", 3.0))
    b_lo, b_hi = float(hydrodynamics.get("omega_min", 0.1)), float(hydrodynamics.get("omega_max", 3.0))
    est = budget.estimate_record(settings, waves)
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
    shown = {pkey: waves[pkey], "hs": hs}
    if not math.isfinite(syn):
        return [Problem("the spectrum is not finite on the frequency grid", f"waves.{pkey}", waves[pkey],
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
                f"the {kind} spectrum (hs = {hs:g} m, {pkey} = {waves[pkey]:g} s) holds {where}, but the record is "
                f"synthesised over waves.omega_min..omega_max = {w_lo:g}..{w_hi:g} rad/s: its Hm0 would be "
                f"{syn:.3g} m instead of {hs:g} m; change waves.{pkey} or the band (and hydrodynamics.omega_min/"
                f"omega_max with it)", f"waves.{pkey}", shown[pkey], "spectrum-band", source))
        return out
    bem = hm0_between(max(w_lo, b_lo), min(w_hi, b_hi), True)
    if bem / hs < 1 - HM0_TOLERANCE:
        text, key, value = _bem_range(hydrodynamics, f"waves.{pkey}", shown[pkey])
        out.append(Problem(
            f"the {kind} spectrum (hs = {hs:g} m, {pkey} = {waves[pkey]:g} s) holds {where}, but {text} forces only "
            f"a part with Hm0 = {bem:.3g} m (outside it the excitation is zero); widen the BEM range", key, value,
            "spectrum-bem-band", source))
    return out


def _bem_range(hydrodynamics: Mapping, key: str, value: Any) -> tuple[str, str, Any]:
    """How a message names the BEM frequency range, the key and value it points at.

    moorfat's own BEM: ``hydrodynamics.omega_min..omega_max`` and the given key; a BEM
    result file (``hydrodynamics.file``): the file, whose grid is the range.
    """
    b_lo, b_hi = float(hydrodynamics.get("omega_min", 0.1)), float(hydrodynamics.get("omega_max", 3.0))
    if "file" in hydrodynamics:
        name = Path(str(hydrodynamics["file"])).name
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


def _record_rules(waves: Mapping, settings: Any, hydrodynamics: Mapping, source: str | None,
                  record: Any) -> list[Problem]:
    import numpy as np

    out = []
    path = record.source or str(waves.get("file"))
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
        b_hi = float(hydrodynamics.get("omega_max", 3.0))
        inside = float(spec[omega <= b_hi].sum() / spec.sum())
        if math.sqrt(inside) < 1 - HM0_TOLERANCE:
            text, key, value = _bem_range(hydrodynamics, "hydrodynamics.omega_max", b_hi)
            out.append(Problem(
                f"only {inside:.1%} of the variance of the measured record {path} lies below the upper end of "
                f"{text} (above it the excitation is zero); raise it", key, value, "record-bem-band", source))
    return out


def check_run(device: Any, settings: Any, waves: Mapping, hydrodynamics: Mapping, *, source: str | None = None,
              hydro: Any = None, record: Any = None) -> list[Problem]:
    """Cross-field problems of one record's inputs (see the rules in the module docstring).

    Parameters
    ----------
    device : moorfat.model.devices.Device
    settings : moorfat.sim.simulation.SimulationSettings
    waves : mapping
        The ``[waves]`` table.
    hydrodynamics : mapping
        The ``[hydrodynamics]`` table with its defaults.
    source : str, optional
        File, for messages.
    hydro : moorfat.hydro.radiation.HydroModel, optional
        The hydrodynamic model once known: adds its added mass to the mechanical poles
        and checks its radiation state-space poles.
    record : moorfat.waves.WaveRecord, optional
        A measured record already read (``kind = "record"``); read here otherwise.

    Returns
    -------
    list of Problem
        Empty when the record can be run as asked.
    """
    schema = run_schema()
    out = check_table(waves, schema["waves"], prefix="waves", source=source, required=False)
    out += check_table(hydrodynamics, schema["hydrodynamics"], prefix="hydrodynamics", source=source, required=False)
    if out:  # tables varied after loading (RecordSpec.with_waves) are checked here
        return out
    out = _hydro_band(hydrodynamics, source) + check_waves(waves, source=source)
    out += _tether(device, source)
    if out:
        return out
    dt = float(settings.dt)
    sample = float(settings.output_step or dt)
    sample_key = "simulation.output_step" if settings.output_step else "simulation.dt"
    kind = waves["kind"]
    if kind == "record" and record is None:
        from ..waves.synthesis import read_wave_record

        try:
            record = read_wave_record(record_path(waves, source))
        except InputError as exc:
            return [Problem(exc.reason, f"waves.file{': ' + exc.key if exc.key else ''}",
                            exc.value if exc.value is not None else waves.get("file"), exc.rule or "record-file",
                            exc.source or source)]
    # model combinations
    if device.tether_stiffness is not None and device.pto_damping <= 0:
        out.append(Problem("an elastic tether needs pto_damping > 0 (the translator is massless)",
                           "device.pto_damping", device.pto_damping, "elastic-tether-damping", source))
    if settings.radiation == "convolution" and (device.end_stop_law != "none" or device.control != "none"):
        out.append(Problem("the convolution reference supports neither end stops nor latching: use state_space",
                           "simulation.radiation", settings.radiation, "convolution-contact", source))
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
    w_force = _forcing_omega(waves, hydrodynamics)
    if w_force is not None and w_force * dt > 2 * math.pi / STEPS_PER_WAVE_PERIOD:
        limit = 2 * math.pi / STEPS_PER_WAVE_PERIOD / w_force
        what = {"regular": "the wave period", "irregular": "the highest wave component (min of waves.omega_max "
                "and hydrodynamics.omega_max)", "record": "the highest BEM frequency"}[kind]
        out.append(Problem(
            f"too long for {what}, {w_force:.4g} rad/s: fewer than {STEPS_PER_WAVE_PERIOD} steps per period; "
            f"allowed dt <= {limit:.4g} s", "simulation.dt", dt, "dt-waves", source))
    out += _stability(device, dt, source, hydro)
    out += _contact_sampling(device, sample, sample_key, source, hydro)
    if out:
        return out
    # the sea state asked for is the sea state simulated
    b_lo, b_hi = float(hydrodynamics.get("omega_min", 0.1)), float(hydrodynamics.get("omega_max", 3.0))
    if kind == "irregular":
        out += _spectrum_band(waves, settings, hydrodynamics, source)
    elif kind == "regular":
        w = 2 * math.pi / float(waves["period"])
        if not (b_lo <= w <= b_hi):
            text, key, value = _bem_range(hydrodynamics, "waves.period", waves["period"])
            out.append(Problem(
                f"its frequency {w:.4g} rad/s lies outside {text} (the excitation there is extrapolated or zero); "
                f"allowed period {2 * math.pi / b_hi:.4g}..{2 * math.pi / b_lo:.4g} s", key, value,
                "wave-bem-band", source))
    elif kind == "record":
        out += _record_rules(waves, settings, hydrodynamics, source, record)
    return out


def _heave_mass(device: Any, hydro: Any) -> float:
    return float(device.rigid_mass) + (float(hydro.added_mass_inf[1]) if hydro is not None else 0.0)


def _stability(device: Any, dt: float, source: str | None, hydro: Any) -> list[Problem]:
    """Linear poles of heave and surge (and of the radiation fit) inside RK4's stability region."""
    import numpy as np

    m_z = _heave_mass(device, hydro)
    m_x = float(device.rigid_mass) + (float(hydro.added_mass_inf[0]) if hydro is not None else 0.0)
    c = float(device.pto_damping) if device.pto_exponent == 1 else 0.0
    k_z = float(device.hydrostatic_stiffness) + float(device.spring_stiffness)
    poles = {"heave": _oscillator_poles(m_z, c, k_z),
             "surge": _oscillator_poles(m_x, 0.0, float(device.pretension) / float(device.tether_length))}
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


def _contact_sampling(device: Any, sample: float, key: str, source: str | None, hydro: Any) -> list[Problem]:
    """The output samples resolve the stiffest contact (buffer stop, elastic tether)."""
    springs = []
    if device.end_stop_law == "spring_damper" and device.contact_stiffness > 0:
        springs.append(("end-stop buffer (device.contact_stiffness)", float(device.contact_stiffness)))
    if device.tether_stiffness is not None:
        springs.append(("elastic tether (device.tether_stiffness / tether_length)",
                        float(device.tether_stiffness) / float(device.tether_length)))
    if not springs:
        return []
    name, k = max(springs, key=lambda s: s[1])
    period = 2 * math.pi * math.sqrt(_heave_mass(device, hydro) / k)
    if sample > period / SAMPLES_PER_CONTACT_PERIOD:
        return [Problem(
            f"samples the {name} contact, period {period:.4g} s, fewer than {SAMPLES_PER_CONTACT_PERIOD} times: its "
            f"tension peaks would be missed; allowed {key.split('.')[-1]} <= "
            f"{period / SAMPLES_PER_CONTACT_PERIOD:.4g} s", key, sample, "contact-sampling", source)]
    return []


def check_record(spec: Any, *, hydro: Any = None) -> list[Problem]:
    """:func:`check_run` of a :class:`moorfat.studies.pool.RecordSpec` (``seed`` applied)."""
    return check_run(spec.device, spec.settings, spec.waves_section, spec.hydro_section, source=spec.source,
                     hydro=hydro)


# ================================================================================ budget
def estimate_run(device: Any, settings: Any, waves: Mapping, hydrodynamics: Mapping, *,
                 record: Any = None) -> tuple[budget.RecordEstimate, budget.BemEstimate]:
    """Estimates of one record and of its BEM problem (see :mod:`moorfat.inputs.budget`)."""
    rec = budget.estimate_record(settings, waves, hydro_omega_max=float(hydrodynamics.get("omega_max", 3.0)),
                                 record_samples=0 if record is None else len(record.eta))
    if "file" in hydrodynamics:  # coefficients read from a BEM result, no solve: the memory of its files
        from ..hydro.io import file_set

        size = sum(f.stat().st_size for _, f in file_set(hydrodynamics["file"], hydrodynamics.get("format")))
        return rec, budget.BemEstimate(n_panels=0, n_omega=int(hydrodynamics.get("n_omega", 0)), bytes=int(size))
    bem = budget.estimate_bem(device.floater, panel_size=hydrodynamics.get("panel_size"),
                              n_omega=int(hydrodynamics.get("n_omega", 59)), lid=bool(hydrodynamics.get("lid", True)),
                              immersion=float(device.equilibrium_immersion),
                              omega_max=float(hydrodynamics.get("omega_max", 3.0)),
                              water_depth=float(device.water_depth), g=float(device.g))
    return rec, bem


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
