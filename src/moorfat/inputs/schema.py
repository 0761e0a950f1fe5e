"""The one schema of moorfat's input files: every key's type, unit, range, text and choices.

Run configurations (``[device]``, ``[environment]``, ``[hydrodynamics]``, ``[waves]``,
``[simulation]``, ``[fatigue]``) and study files (``[study]``, ``[sweep]``,
``[configurations]``, ``[extremes]``, ``[uls]`` over a base configuration) are checked
against the tables here, and nowhere else: :func:`check_table` gives every schema
problem of one table (unknown keys with a "did you mean", types, finiteness, ranges with
units, choices, required keys), :func:`check_config_data` those of a whole run
configuration. The rules across keys are :mod:`moorfat.inputs.validation`'s.

Defaults live with the typed objects the tables become (the dataclasses of
:class:`moorfat.model.devices.Device`, :class:`moorfat.model.environment.Environment`,
:class:`moorfat.hydro.library.BemSettings`, :mod:`moorfat.waves.specs`,
:class:`moorfat.sim.simulation.SimulationSettings`); a table that becomes no dataclass has
its defaults in its :class:`Field` (the study's) or with the stage that reads it
(:data:`moorfat.studies.loads.EXTREMES_DEFAULTS`).

Old names
---------
``device.water_depth``, ``device.rho`` and ``device.g`` describe the water, not the device:
they are ``environment.water_depth``, ``environment.rho`` and ``environment.g``. The old
names are accepted for one release (:data:`OLD_NAMES`); a file gives each value once.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import Problem, suggest

__all__ = ["Field", "check_value", "check_table", "run_schema", "OLD_NAMES", "REQUIRED_SECTIONS", "canonical_key",
           "component_fields", "check_points", "check_config_data", "study_fields", "extremes_fields", "uls_fields",
           "optimise_fields", "optimise_variable_fields", "OPTIMISE_OBJECTIVES", "OPTIMISE_CONSTRAINTS",
           "with_defaults", "TP_METHODS", "MAX_SEEDS", "check_dotted_key"]


# ================================================================================== fields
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
        Allowed strings (for a number: keywords it also takes, ``"auto"``).
    also : tuple of str
        Other kinds accepted as they are (``dff``: a number or a data-file key).
    default : object
        The default of a key whose table becomes no dataclass (``None``: none).
    items : Field, optional
        Schema of each element of a list.
    min_items : int
        Fewest elements of a list.
    """

    kind: str
    required: bool = False
    allowed: str = ""
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] | None = None
    also: tuple[str, ...] = ()
    default: Any = None
    items: "Field | None" = None
    min_items: int = 0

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
_TYPES = {"string": str, "bool": bool, "list": list, "table": dict}


def _is_kind(value: Any, kind: str) -> bool:
    if kind == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if kind == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, _TYPES[kind])


def check_value(value: Any, field: Field, *, key: str, source: str | None = None) -> Problem | None:
    """The problem with one value of a key, or ``None`` if it is allowed."""
    allowed = field.allowed or _KIND_TEXT[field.kind]
    if any(_is_kind(value, k) for k in field.also) and not _is_kind(value, field.kind):
        return None
    bad_type = Problem(f"must be {allowed} (got {type(value).__name__})", key, value, "type", source)
    if field.kind in ("number", "integer"):
        if isinstance(value, str) and field.choices is not None:  # a number or a keyword ("auto")
            if value in field.choices:
                return None
            return Problem(f"must be {allowed}{suggest(value, field.choices)}", key, value, "choice", source)
        if not _is_kind(value, field.kind):
            return bad_type
        if isinstance(value, float) and not math.isfinite(value):
            return Problem(f"must be finite: {allowed}", key, value, "finite", source)
        lo, hi = field.low, field.high
        if (lo is not None and (value < lo or (field.low_open and value == lo))) or \
                (hi is not None and (value > hi or (field.high_open and value == hi))):
            return Problem(f"out of range: must be {allowed}, {field.range_text()}", key, value, "range", source)
        return None
    if not _is_kind(value, field.kind):
        return bad_type
    if field.kind == "list" and (len(value) < field.min_items or (
            field.items is not None and any(check_value(v, field.items, key=key) is not None for v in value))):
        return Problem(f"must be {allowed}", key, value, "type", source)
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


def with_defaults(table: Mapping[str, Any], fields: Mapping[str, Field]) -> dict[str, Any]:
    """``table`` with the schema defaults of the keys it does not give."""
    return {**{k: f.default for k, f in fields.items()}, **dict(table)}


# ============================================================================ run schema
#: Sections a run configuration must have.
REQUIRED_SECTIONS = ("device", "waves", "simulation")
#: Old dotted names -> their keys (accepted for one release).
OLD_NAMES = {"device.water_depth": "environment.water_depth", "device.rho": "environment.rho",
             "device.g": "environment.g"}


def canonical_key(key: str) -> str:
    """The key a dotted name stands for (an old name's new key, else the name itself)."""
    return OLD_NAMES.get(key, key)


@functools.lru_cache(maxsize=1)
def run_schema() -> dict[str, dict[str, Field]]:
    """Schema of the run configuration: ``section -> key -> Field`` (units in the text).

    The upper bounds are far beyond any wave energy converter; they keep a typo
    (``1e30``) from reaching the solvers.
    """
    from ..hydro.io import FORMATS
    from ..hydro.io_common import MIN_FREQUENCIES
    from ..model.devices import (CONTROLS, END_STOP_LAWS, HYDROSTATICS_MODELS, LOCK_MODELS, SURVIVAL_SETTINGS,
                                 TETHER_MODELS)
    from ..lines.materials import MATERIALS as LINE_MATERIALS
    from ..model.geometry import HULL_KINDS
    from ..sim.simulation import RADIATION_METHODS
    from ..waves.specs import WAVE_KINDS

    f = Field
    water = {
        "water_depth": f("number", allowed="a positive water depth at the mean level [m]", low=0.0, high=1.1e4,
                         low_open=True),
        "rho": f("number", allowed="a positive density [kg/m^3]", low=0.0, high=1e4, low_open=True),
        "g": f("number", allowed="a positive gravity [m/s^2]", low=0.0, high=1e2, low_open=True),
    }
    return {
        "device": {
            "name": f("string", allowed="a label"),
            "description": f("string", allowed="free text"),
            "floater": f("string", True, allowed=f"one of {', '.join(HULL_KINDS)}", choices=HULL_KINDS),
            "radius": f("number", allowed="a positive radius [m]", low=0.0, high=1e3, low_open=True),
            "height": f("number", allowed="a positive cylinder height [m]", low=0.0, high=1e3, low_open=True),
            "chamfer_length": f("number", allowed="a chamfer leg >= 0 [m]", low=0.0, high=1e3),
            "profile": f("list", allowed="a list of [r, z] points [m], bottom to top"),
            "displaced_volume": f("number", allowed='a positive displaced volume at the design waterline [m^3] '
                                                    '(floater = "file")', low=0.0, high=1e9, low_open=True),
            "waterplane_area": f("number", allowed='a positive waterplane area [m^2] (floater = "file")', low=0.0,
                                 high=1e7, low_open=True),
            "draft": f("number", allowed='a positive draft, keel below the design waterline [m] (floater = "file")',
                       low=0.0, high=1e3, low_open=True),
            "immersion": f("number", True, allowed="a depth >= 0 of the floater centre below the calm surface [m], "
                                                   "positive down", low=0.0, high=1.1e4),
            "tether_length": f("number", True, allowed='a positive tether length [m] or "auto" (the water column from '
                                                       'the power unit to the fairlead)', low=0.0, high=1.1e4,
                               low_open=True, choices=("auto",)),
            "power_unit_height": f("number", allowed="a height >= 0 [m]", low=0.0, high=1.1e4),
            "fairlead_offset": f("number", allowed="a distance >= 0 below the floater centre [m]", low=0.0, high=1e3),
            "mass": f("number", allowed="a positive mass [kg]", low=0.0, high=1e10, low_open=True),
            "pretension": f("number", True, allowed="a tension >= 0 [N]", low=0.0, high=1e10),
            "spring_stiffness": f("number", True, allowed="a stiffness >= 0 [N/m]", low=0.0, high=1e12),
            "pto_damping": f("number", True, allowed="a damping >= 0 [N s/m]", low=0.0, high=1e12),
            "pto_exponent": f("number", allowed="an exponent > 0 (1 = linear PTO)", low=0.0, high=10.0, low_open=True),
            "tether_model": f("string", allowed="coupled, decoupled or moordyn", choices=TETHER_MODELS),
            "hydrostatics": f("string", allowed="nonlinear or linear", choices=HYDROSTATICS_MODELS),
            "end_stop_law": f("string", allowed="none, spring_damper, damper or progressive", choices=END_STOP_LAWS),
            "stroke_up": f("number", allowed="a positive free travel above the static position [m]", low=0.0,
                           high=1e3, low_open=True),
            "stroke_down": f("number", allowed="a positive free travel below the static position [m]", low=0.0,
                             high=1e3, low_open=True),
            "stroke_total": f("number", allowed="a positive travel between the stops [m]", low=0.0, high=1e3,
                              low_open=True),
            "end_stop_height": f("number", allowed="a stop height >= 0 [m]", low=0.0, high=1e2),
            "stator_height": f("number", allowed="a stator height >= 0 [m]", low=0.0, high=1e3),
            "end_stop_damping": f("number", allowed="a damping >= 0 [N s/m]", low=0.0, high=1e12),
            "contact_stiffness": f("number", allowed="a stiffness >= 0 [N/m]", low=0.0, high=1e13),
            "contact_damping_ratio": f("number", allowed="a fraction of critical damping >= 0", low=0.0, high=1e2),
            "tether_stiffness": f("number", allowed="an axial stiffness EA > 0 [N]", low=0.0, high=1e13, low_open=True),
            # issue 22: the tether as a line (moorfat.lines.materials) and the progressive stop's table
            "tether_material": f("string", allowed=f"one of {', '.join(LINE_MATERIALS)}", choices=LINE_MATERIALS),
            "tether_diameter": f("number", allowed="a positive nominal line diameter [m]", low=0.0, high=10.0,
                                 low_open=True),
            "tether_grade": f("string", allowed="a chain grade (R3, R3S, R4, R4S, R5)"),
            "tether_mbs": f("number", allowed="a positive breaking strength [N]", low=0.0, high=1e10, low_open=True),
            "tether_mass": f("number", allowed="a positive mass per length in air [kg/m]", low=0.0, high=1e5,
                             low_open=True),
            "translator_mass": f("number", allowed="a positive translator mass [kg] (the MoorDyn tether)", low=0.0,
                                 high=1e8, low_open=True),
            "tether_segments": f("integer", allowed="an integer from 2 to 1000 (the MoorDyn line's segments)", low=2,
                                 high=1000),
            "end_stop_table": f("string", allowed="a key of sn_curves/end_stops.toml (uu-wec-moody) or path#key"),
            "end_stop_table_damping": f("number", allowed="a damping >= 0 of the progressive stop [N s/m]", low=0.0,
                                        high=1e12),
            "loss_factor": f("number", allowed="a factor in (0, 1]", low=0.0, high=1.0, low_open=True),
            "rated_power": f("number", allowed="a positive power [W]", low=0.0, high=1e10, low_open=True),
            "control": f("string", allowed="none or latching", choices=CONTROLS),
            "latch_threshold": f("number", allowed="an amplitude >= 0 [m]", low=0.0, high=1e2),
            "lock_model": f("string", allowed="kinematic or damper", choices=LOCK_MODELS),
            "lock_damping": f("number", allowed="a damping >= 0 [N s/m]", low=0.0, high=1e12),
            "slow_drift": f("bool", allowed="true or false"),
            "drift_coefficients": f("string", allowed="hemisphere or a CSV path (omega_rad_s, c_refl)"),
            "survival_hm0": f("number", allowed="the operating limit Hm0 [m] above which the device is in survival "
                                                "mode; yours to set (no public standard sets one)", low=0.0, high=50.0,
                              low_open=True),
            "survival_setting": f("string", allowed="damping or locked", choices=SURVIVAL_SETTINGS),
            "survival_damping": f("number", allowed="the survival PTO damping >= 0 [N s/m]", low=0.0, high=1e12),
            **water,  # the old names of environment.* (one release)
        },
        "environment": water,
        "hydrodynamics": {
            "omega_min": f("number", allowed="a positive frequency [rad/s]", low=0.0, high=1e2, low_open=True),
            "omega_max": f("number", allowed="a frequency > omega_min [rad/s]", low=0.0, high=1e2, low_open=True),
            "n_omega": f("integer", allowed=f"an integer >= {MIN_FREQUENCIES}", low=MIN_FREQUENCIES, high=10000),
            "panel_size": f("number", allowed="a positive panel size [m]", low=0.0, high=1e3, low_open=True),
            "lid": f("bool", allowed="true or false"),
            "cache_dir": f("string", allowed="a directory path"),
            "file": f("string", allowed="a BEM result file (capytaine .nc, WAMIT .1/.3/.hst, Nemoh .tec), relative "
                                        "to the configuration file"),
            "format": f("string", allowed="capytaine, wamit or nemoh (default: from the file's extension)",
                        choices=FORMATS),
            "length_scale": f("number", allowed="WAMIT's length scale ULEN [m] (default 1)", low=0.0, high=1e4,
                              low_open=True),
        },
        "waves": {
            "kind": f("string", True, allowed="calm, regular, irregular or record", choices=WAVE_KINDS),
            "file": f("string", allowed="a free-surface record (CSV time,eta or NetCDF eta), relative to the config "
                                        "file"),
            "amplitude": f("number", allowed="a wave amplitude >= 0 [m]", low=0.0, high=50.0),
            "period": f("number", allowed="a positive wave period [s]", low=0.0, high=1e3, low_open=True),
            "phase": f("number", allowed="a phase [rad]", low=-1e6, high=1e6),
            "spectrum": f("string", allowed="jonswap, pierson-moskowitz or torsethaugen"),
            "hs": f("number", allowed="a positive significant wave height Hm0 [m]", low=0.0, high=50.0, low_open=True),
            "tp": f("number", allowed="a positive peak period [s]", low=0.0, high=1e3, low_open=True),
            "te": f("number", allowed="a positive energy period T_-1,0 [s]", low=0.0, high=1e3, low_open=True),
            "t02": f("number", allowed="a positive mean zero-crossing period [s]", low=0.0, high=1e3, low_open=True),
            "t01": f("number", allowed="a positive mean period [s]", low=0.0, high=1e3, low_open=True),
            "gamma": f("number", allowed="a JONSWAP peak enhancement >= 1", low=1.0, high=20.0),
            "seed": f("integer", allowed="an integer random seed", low=0, high=2**63 - 1),
            "random_amplitudes": f("bool", allowed="true or false"),
            "omega_min": f("number", allowed="a positive frequency [rad/s]", low=0.0, high=1e2, low_open=True),
            "omega_max": f("number", allowed="a frequency > omega_min [rad/s]", low=0.0, high=1e2, low_open=True),
        },
        "simulation": {
            "duration": f("number", True, allowed="a positive duration [s]", low=0.0, low_open=True),
            "dt": f("number", allowed="a positive time step [s]", low=0.0, high=3600.0, low_open=True),
            "ramp_duration": f("number", allowed="a ramp duration >= 0 [s]", low=0.0),
            "output_step": f("number", allowed="a positive multiple of dt [s]", low=0.0, low_open=True),
            "summary_start": f("number", allowed="a time >= 0 [s]", low=0.0),
            "initial_surge": f("number", allowed="an initial offset [m]", low=-1e4, high=1e4),
            "initial_heave": f("number", allowed="an initial offset [m]", low=-1e4, high=1e4),
            "radiation": f("string", allowed="state_space or convolution", choices=RADIATION_METHODS),
        },
        "fatigue": {
            "components": f("list", allowed="a list of [[fatigue.components]] tables (see moorfat.fatigue)"),
            "n_ref": f("number", allowed="a positive DEL reference number of cycles (default: record length x 1 Hz)",
                       low=0.0, high=1e15, low_open=True),
            "del_m": f("number", allowed="a positive DEL slope (default: each curve's first slope)", low=0.0,
                       high=100.0, low_open=True),
        },
    }


@functools.lru_cache(maxsize=1)
def component_fields() -> dict[str, Field]:
    """Schema of one ``[[fatigue.components]]`` table."""
    from ..fatigue.damage import SIGNALS

    return {
        "name": Field("string", allowed="a label"),
        "curve": Field("string", allowed="a curve short name or a .toml/.csv file[#key] (required unless line = "
                                         "\"tether\" and the line's material has a bundled curve)"),
        "diameter": Field("number", allowed="a positive nominal diameter [m] (required unless line = \"tether\")",
                          low=0.0, high=10.0, low_open=True),
        "line": Field("string", allowed="tether: the component is the device's described tether (diameter, grade, "
                                        "MBS and default curve from device.tether_*)", choices=("tether",)),
        "grade": Field("string", allowed="a chain grade (R3, R3S, R4, R4S, R5)"),
        "mbs": Field("number", allowed="a positive breaking strength [N]", low=0.0, high=1e10, low_open=True),
        "signal": Field("string", allowed="the tension signal that loads it", choices=tuple(SIGNALS)),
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
    and keys; ``[[fatigue.components]]`` items must be tables (their keys are checked
    here too); an old name and its new key must not both be given
    (rule ``duplicate-key``); ``environment.water_depth`` (or its old name) is required.
    """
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
    fatigue = data.get("fatigue")
    comps = fatigue.get("components", []) if isinstance(fatigue, Mapping) else []
    for i, item in enumerate(comps if isinstance(comps, list) else []):
        if not isinstance(item, Mapping):
            out.append(Problem("must be a table ([[fatigue.components]])", f"fatigue.components[{i}]", item, "type",
                               source))
        else:
            out.extend(check_table(item, component_fields(), prefix=f"fatigue.components[{i}]", source=source))
    device = data.get("device")
    if isinstance(device, Mapping) and "profile" in device:
        out.extend(check_points(device["profile"], key="device.profile", source=source))
    for old, new in OLD_NAMES.items():
        if _given(data, old) and _given(data, new):
            out.append(Problem(f"given twice: {old} is the old name of {new}; give it once (as {new})", old,
                               _get(data, old), "duplicate-key", source))
    for section in REQUIRED_SECTIONS:
        if section not in data:
            out.append(Problem("missing section", f"[{section}]", None, "missing", source))
    for section, fields in schema.items():
        table = data.get(section)
        if isinstance(table, Mapping):
            out.extend(p for p in check_table(table, fields, prefix=section, source=source) if p.rule == "missing")
    if isinstance(device, Mapping) and not (_given(data, "environment.water_depth") or
                                            _given(data, "device.water_depth")):
        out.append(Problem(f"missing required key ({schema['environment']['water_depth'].allowed}; the old name "
                           "device.water_depth is accepted)", "environment.water_depth", None, "missing", source))
    return out


def _given(data: Mapping, key: str) -> bool:
    section, name = key.split(".", 1)
    table = data.get(section)
    return isinstance(table, Mapping) and name in table


def _get(data: Mapping, key: str) -> Any:
    section, name = key.split(".", 1)
    return data[section][name]


def check_dotted_key(key: str, *, source: str | None, where: str) -> Problem | None:
    """A swept or configured key: ``section.key`` of the run schema (``where``: its table, ``"sweep."``)."""
    schema = run_schema()
    parts = key.split(".")
    if len(parts) != 2 or parts[0] not in schema:
        return Problem(f"a swept key is section.key with section one of {', '.join(schema)}", f"{where}{key}", None,
                       "unknown-key", source)
    if parts[1] not in schema[parts[0]]:
        fields = schema[parts[0]]
        return Problem(f"unknown key{suggest(parts[1], fields)}; allowed: {', '.join(fields)}",
                       f"{where}{parts[0]}.{parts[1]}", None, "unknown-key", source)
    return None


# ========================================================================== study schema
#: Te -> Tp conversions of a study's Te table.
TP_METHODS = ("moments-clipped", "moments", "ratio")
#: Bound on a study's seeds (a study file cannot ask for more records than a machine holds).
MAX_SEEDS = 1000


@functools.lru_cache(maxsize=1)
def study_fields() -> dict[str, Field]:
    """Schema of a study file's ``[study]`` table (defaults of the keys a run reads without a dataclass)."""
    f = Field
    return {
        "name": f("string", allowed="a name"),
        "description": f("string", allowed="free text"),
        "base": f("string", allowed="a run configuration file, relative to the study file"),
        "site": f("string", True, allowed="a bundled scatter table (douro, humboldt_bay, pacwave_south) or a CSV path"),
        "min_probability": f("number", allowed="a cell occurrence threshold >= 0 [%]", low=0.0),
        "tp_method": f("string", allowed="moments-clipped, moments or ratio", choices=TP_METHODS,
                       default="moments-clipped"),
        "seeds": f("list", allowed=f"a non-empty list of distinct integer seeds (at most {MAX_SEEDS})", min_items=1,
                   items=f("integer")),
        "n_seeds": f("integer", allowed=f"a number of seeds between 1 and {MAX_SEEDS} (seeds 1..n)", low=1,
                     high=MAX_SEEDS, default=1),
        "tide": f("string", allowed='"table", "none" or a list of {level, fraction, pretension?}',
                  choices=("table", "none"), also=("list",), default="table"),
        "mean_level_reference": f("bool", allowed="true or false", default=False),
        "design_life_years": f("number", allowed="a positive design life [years]", low=0.0, low_open=True),
        "dff": f("number", allowed="a design fatigue factor >= 1 or a key of the DFF data file", low=1.0,
                 also=("string",), default=1.0),
        "peak_threshold_N": f("number", allowed="a threshold of T - F_p >= 0 [N]", low=0.0),
    }


@functools.lru_cache(maxsize=1)
def extremes_fields() -> dict[str, Field]:
    """Schema of a study's ``[extremes]`` table (all keys optional; its defaults are the options of
    :data:`moorfat.studies.loads.EXTREMES_DEFAULTS`, which the study's extreme-load stage reads)."""
    from ..studies.loads import EXTREMES_DEFAULTS as d
    from ..studies.loads import MAX_GOVERNING_SEEDS

    f = Field
    return {
        "storm_duration": f("number", allowed="a positive storm duration [s]", low=0.0, low_open=True,
                            default=d["storm_duration"]),
        "n_parameters": f("integer", allowed="2 or 3 (Weibull parameters)", low=2, high=3, default=d["n_parameters"]),
        "method": f("string", allowed="mle or pwm", choices=("mle", "pwm"), default=d["method"]),
        "tail_quantile": f("number", allowed="a quantile in (0, 1) of each cell's peaks (an upper-tail fit)",
                           low=0.0, high=1.0, low_open=True, high_open=True),
        "n_bootstrap": f("integer", allowed="an integer >= 0", low=0, high=100000, default=d["n_bootstrap"]),
        "return_periods": f("list", allowed="a non-empty list of positive return periods [years]", min_items=1,
                            items=f("number", low=0.0, low_open=True), default=d["return_periods"]),
        "design_return_period": f("number", allowed="a positive return period [years]", low=0.0, low_open=True,
                                  default=d["design_return_period"]),
        "low_tension_threshold_N": f("number", allowed="a tension >= 0 [N]", low=0.0),
        "contour": f("bool", allowed="true or false", default=d["contour"]),
        "contour_points": f("integer", allowed="an integer >= 1", low=1, high=10000, default=d["contour_points"]),
        "governing_seeds": f("integer", allowed=f"a number of seeds of storm length for each configuration's "
                             f"governing cell, 10 to {MAX_GOVERNING_SEEDS} (the seed maxima govern from 10)", low=10,
                             high=MAX_GOVERNING_SEEDS),
        "mpm_interval": f("number", allowed="the widest accepted 90 % bootstrap interval of a governing cell's MPM, "
                          "relative to it, in (0, 1]", low=0.0, high=1.0, low_open=True),
    }


@functools.lru_cache(maxsize=1)
def uls_fields() -> dict[str, Field]:
    """Schema of a study's ``[uls]`` table (which keys go together is
    :func:`moorfat.extremes.uls.uls_factors_from_config`'s rule)."""
    f = Field
    return {
        "factor_set": f("string", allowed="a key of the bundled ULS factor sets (sn_curves/uls_factors.toml)"),
        "gamma_mean": f("number", allowed="a partial factor on the mean tension"),
        "gamma_dyn": f("number", allowed="a partial factor on the dynamic tension"),
        "consequence_class": f("string", allowed="the consequence class the factors are for", also=("integer",)),
        "source": f("string", allowed="where the factors come from (a standard's clause, a design basis)"),
        "return_period_years": f("number", allowed="a positive return period [years]", low=0.0, low_open=True),
    }


#: The most sizings of one compliant line (``[sizing] max_iterations``) [-].
MAX_SIZING_ITERATIONS = 20


@functools.lru_cache(maxsize=1)
def sizing_fields() -> dict[str, Field]:
    """Schema of a study's ``[sizing]`` table (the line sizing of :mod:`moorfat.studies.sizing`)."""
    f = Field
    return {
        "resimulate": f("bool", allowed="true: a compliant line (a described tether whose EA, MBS and mass come from "
                        "the line data) is re-simulated with each size until the size no longer changes; false: "
                        "sized by the rigid-line scaling of the study's loads", default=True),
        "max_iterations": f("integer", allowed=f"the most sizings of one line from simulated loads, the study's "
                            f"the first (1 to {MAX_SIZING_ITERATIONS})", low=1, high=MAX_SIZING_ITERATIONS,
                            default=5),
    }


# ================================================================ optimisation (issue 23)
#: Objectives of ``[optimise]``: name -> (configuration column or ratio, direction).
OPTIMISE_OBJECTIVES = {
    "aep": ("aep_MWh", "maximize"),
    "aep_per_line_mass": ("aep_MWh / line_mass_kg", "maximize"),
    "line_mass": ("line_mass_kg", "minimize"),
}
#: Configuration columns an ``[optimise.constraints]`` entry may bound, with their units.
OPTIMISE_CONSTRAINTS = {
    "fatigue_life_years": "years", "uls_utilisation": "-", "peaks_over_threshold_per_year": "1/year",
    "tide_loss": "-", "end_stop_hits_per_year": "1/year", "slack_events_per_year": "1/year",
    "required_diameter_m": "m", "line_mass_kg": "kg", "sized_fatigue_life_years": "years",
    "low_tension_hours_per_year": "h/year",
}


@functools.lru_cache(maxsize=1)
def optimise_fields() -> dict[str, Field]:
    """Schema of a study's ``[optimise]`` table (its ``variables`` and ``constraints`` entries are
    :func:`optimise_variable_fields` and ``{min, max}`` tables, checked by
    :func:`moorfat.inputs.validation.check_optimise_table`)."""
    f = Field
    return {
        "objective": f("string", allowed=f"one of {', '.join(OPTIMISE_OBJECTIVES)} or a list of them (a Pareto front)",
                       choices=tuple(OPTIMISE_OBJECTIVES), also=("list",), default="aep"),
        "n_trials": f("integer", True, allowed="a trial budget between 1 and 100000", low=1, high=100000),
        "seed": f("integer", allowed="the sampler's seed (an integer >= 0)", low=0, default=1),
        "n_startup_trials": f("integer", allowed="random trials before the model-based sampling (>= 1)", low=1,
                              high=100000),
        "warm_start": f("integer", allowed="first trials from the frequency-domain screening's best designs (>= 0; "
                        "0: none)", low=0, high=1000),
        "parallel_trials": f("integer", allowed="trials asked and run together, their records in parallel (>= 1)",
                             low=1, high=1000, default=1),
        "variables": f("table", True, allowed="a table of dotted keys to {low, high, step?, log?, type?} or {choices}"),
        "constraints": f("table", allowed="a table of configuration columns to {min} or {max}", default={}),
    }


@functools.lru_cache(maxsize=1)
def optimise_variable_fields() -> dict[str, Field]:
    """Schema of one ``[optimise.variables]`` entry."""
    f = Field
    return {
        "low": f("number", allowed="the lower bound (in the key's unit)"),
        "high": f("number", allowed="the upper bound (in the key's unit)"),
        "step": f("number", allowed="a grid step > 0 (discrete values low, low + step, ...)", low=0.0, low_open=True),
        "log": f("bool", allowed="true: sample on a log scale (low > 0)"),
        "type": f("string", allowed="float or integer", choices=("float", "integer"), default="float"),
        "choices": f("list", allowed="a non-empty list of distinct values", min_items=1),
    }
