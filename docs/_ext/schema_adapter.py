"""The one place the documentation reads the configuration schema from.

:func:`schema_keys` returns every key of a run configuration (``moorfat simulate``, a
study's base) and of a study file, each with its type, unit, range, default and meaning.
The configuration reference (``docs/generated/configuration-keys.md``) is generated from
it and ``docs/check_site.py`` checks the built page against it.

Today the schema is spread over the code, and this function gathers it:

* types, required keys, the allowed text (units in brackets) and ranges:
  :func:`moorfat.inputs.validation.run_schema` (from :data:`moorfat.inputs.config.SCHEMA`
  and :data:`moorfat.inputs.validation.RANGES`) and
  :func:`moorfat.inputs.validation.component_fields`;
* defaults: the dataclasses that are the only defaults (``Device``, ``Floater``,
  ``SimulationSettings``, the wave types, ``Component``, ``HYDRO_DEFAULTS``); a study's
  defaults from a minimal study parsed by :func:`moorfat.studies.spec.parse_study`;
  ``[extremes]`` from :data:`moorfat.studies.loads.EXTREMES_DEFAULTS`;
* meaning: the numpydoc ``Parameters`` of those dataclasses, else the allowed text;
* the ``[study]`` keys: :data:`moorfat.studies.spec.STUDY_KEYS`; the ``[extremes]`` and
  ``[uls]`` checks live in code (:func:`moorfat.studies.loads.check_extremes`,
  :func:`moorfat.extremes.uls.uls_factors_from_config`): their allowed text is the
  message each check gives for a wrong value, their meaning the text of
  :data:`_MEANING` below (the only words written here, checked to cover every key).

When the schema is one module (``moorfat.inputs.schema``), this function becomes a loop
over it; nothing else in the docs changes.
"""

from __future__ import annotations

import math
import re
from dataclasses import MISSING, dataclass, fields
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class Key:
    """One key of a configuration or study file, as the reference shows it."""

    file: str  #: ``"run"`` (a run configuration, also a study's base) or ``"study"``
    section: str  #: ``"device"``, ``"fatigue.components"``, ``"study"``, ``"extremes"``, ...
    key: str
    kind: str  #: ``number``, ``integer``, ``string``, ``bool``, ``list``, ``table``
    required: bool
    unit: str  #: SI unit, ``-`` for a dimensionless number, empty for text, choices, lists
    range: str  #: allowed values (bounds, choices or the allowed text)
    default: str  #: empty where there is none (required, or derived: see the meaning)
    meaning: str


#: Meaning of the keys whose checks are code only (see the module docstring).
_MEANING = {
    ("extremes", "storm_duration"): "duration of the short-term storm whose maximum is estimated",
    ("extremes", "n_parameters"): "Weibull fit of the peaks: 3 parameters, or 2 with the location at the mean level",
    ("extremes", "method"): "Weibull estimator: maximum likelihood (mle) or probability-weighted moments (pwm)",
    ("extremes", "tail_quantile"): "fit only the peaks above this quantile of each cell's peaks (2-parameter MLE "
                                   "of the upper tail: stop and slack snatch mixtures)",
    ("extremes", "n_bootstrap"): "bootstrap resamples of the peaks for the MPM's interval (0: none)",
    ("extremes", "return_periods"): "return periods of the long-term tension (the design one is added)",
    ("extremes", "design_return_period"): "return period of the design tension (ULS, configurations.csv "
                                          "return_tension_{N}y_N)",
    ("extremes", "low_tension_threshold_N"): "count the time per year the tension spends below it",
    ("extremes", "contour"): "also simulate the IFORM environmental contour's design sea states",
    ("extremes", "contour_points"): "design points taken on the contour",
    ("uls", "factor_set"): "a bundled, cited set of partial factors (sn_curves/uls_factors.toml); "
                           "or give gamma_mean, gamma_dyn, consequence_class and source",
    ("uls", "gamma_mean"): "partial factor of the mean tension",
    ("uls", "gamma_dyn"): "partial factor of the dynamic tension",
    ("uls", "consequence_class"): "consequence class the factors are for",
    ("uls", "source"): "where the factors come from (required with user factors: moorfat has no default)",
    ("uls", "return_period_years"): "read by the study's extremes, not by the factors",
    ("sweep", "SECTION.KEY"): "full factorial sweep: every combination of the values of every entry is a "
                              "configuration (a dotted key of the base configuration)",
    ("configurations", "SECTION.KEY"): "an explicit list of configurations instead of a [sweep]: each table "
                                       "overrides keys of the base configuration",
}

_UNIT = re.compile(r"\[([^\[\]]+)\]")


def _unit(text: str, kind: str) -> str:
    """The unit in brackets of an allowed text (``[m]``; not ``[r, z]`` nor ``[#key]``)."""
    units = [u for u in _UNIT.findall(text) if not any(c in u for c in ",#.")]
    if units:
        return units[-1]
    return "-" if kind in ("number", "integer") else ""


def _allowed(text: str) -> str:
    """A check's message as the allowed values (``allowed: a, b`` -> ``one of a, b``)."""
    if "allowed: " in text:
        return "one of " + text.split("allowed: ", 1)[1]
    return text[len("must be "):] if text.startswith("must be ") else text


def _show(value: Any) -> str:
    """A default as TOML would write it; empty for none."""
    if value is None or value is MISSING:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "inf" if math.isinf(value) else f"{value:g}"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_show(v) for v in value) + "]" if value else ""
    return str(value)


def _dataclass_defaults(*classes) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for cls in classes:
        if not isinstance(cls, type):  # a function: its meanings only
            continue
        for f in fields(cls):
            if f.name in out:
                continue
            if f.default is not MISSING:
                out[f.name] = f.default
            elif f.default_factory is not MISSING:  # type: ignore[misc]
                out[f.name] = f.default_factory()  # type: ignore[misc]
    return out


def _parameters(*classes) -> dict[str, str]:
    """``name -> description`` of the numpydoc Parameters of classes (first wins)."""
    import inspect

    from numpydoc.docscrape import NumpyDocString

    out: dict[str, str] = {}
    for cls in classes:
        doc = NumpyDocString(inspect.getdoc(cls) or "")
        for p in [*doc["Parameters"], *doc["Attributes"]]:
            text = " ".join(" ".join(p.desc).split())
            for name in p.name.replace(" ", "").split(","):
                out.setdefault(name, text)
    return out


def _run_keys() -> list[Key]:
    from moorfat.fatigue.curves import Component
    from moorfat.inputs.validation import component_fields, run_schema
    from moorfat.model.devices import Device
    from moorfat.model.geometry import FileHull, Floater
    from moorfat.sim.record import HYDRO_DEFAULTS, IrregularSea, MeasuredRecord, RegularWave
    from moorfat.sim.simulation import SimulationSettings

    from moorfat.hydro.bem import solve_bem
    from moorfat.hydro.io import read_bem_file

    classes = {
        "device": (Device, Floater, FileHull),
        "hydrodynamics": (solve_bem, read_bem_file),
        "waves": (IrregularSea, RegularWave, MeasuredRecord),
        "simulation": (SimulationSettings,),
        "fatigue": (),
        "fatigue.components": (Component,),
    }
    extra_defaults = {"hydrodynamics": dict(HYDRO_DEFAULTS), "waves": {}, "fatigue.components":
                      {"signal": "tension_fairlead"}}
    schema = dict(run_schema())
    schema["fatigue.components"] = component_fields()
    out = []
    for section, table in schema.items():
        defaults = {**_dataclass_defaults(*classes.get(section, ())), **extra_defaults.get(section, {})}
        meanings = _parameters(*classes.get(section, ()))
        for key, field in table.items():
            allowed = field.allowed or field.kind
            parts = []
            if field.low is not None or field.high is not None:
                parts.append(field.range_text())
            if field.choices:
                words = ", ".join(f"``{c}``" for c in field.choices)
                parts.append(f"or {words}" if parts else f"one of {words}")
            rng = "; ".join(parts) or allowed
            default = "" if field.required else _show(defaults.get(key))
            meaning = meanings.get(key) or allowed
            out.append(Key("run", section, key, field.kind, field.required, _unit(allowed, field.kind), rng,
                           default, meaning))
    return out


def _minimal_study():
    """A study file of the bundled examples with nothing but what it must give."""
    from moorfat.datafiles import examples_folder
    from moorfat.studies.spec import parse_study

    source = str(examples_folder() / "docs-minimal-study.toml")  # never written: names the base's folder
    return parse_study({"study": {"base": "cylinder-irregular.toml", "site": "douro"}}, source=source)


def _probe(check, section: str, key: str, value: Any = "?") -> str:
    """The allowed text a check gives for a wrong value of one key."""
    from moorfat.errors import InputError

    try:
        check({key: value})
    except InputError as exc:
        if exc.key in (f"{section}.{key}", key):
            return _allowed(exc.reason)
        return ""
    return ""


def _study_keys() -> list[Key]:
    from moorfat.extremes.uls import ULS_KEYS, uls_factors_from_config
    from moorfat.studies.loads import EXTREMES_DEFAULTS, check_extremes
    from moorfat.studies.spec import STUDY_KEYS, StudySpec

    spec: StudySpec = _minimal_study()
    attribute = {"name": None, "description": "", "seeds": None, "n_seeds": len(spec.seeds),
                 "peak_threshold_N": spec.peak_threshold, "base": None, "site": None}
    meanings = _parameters(StudySpec)
    out = []
    for key, (types, allowed) in STUDY_KEYS.items():
        kinds = types if isinstance(types, tuple) else (types,)
        kind = ("number" if float in kinds else "integer" if int in kinds else "bool" if bool in kinds else
                "list" if list in kinds and str not in kinds else "string")
        value = attribute[key] if key in attribute else getattr(spec, key, None)
        meaning = meanings.get(key) or allowed
        if key == "name":
            meaning, value = "the study's name (default: the study file's name)", None
        out.append(Key("study", "study", key, kind, key == "site", _unit(allowed, kind), allowed, _show(value),
                       meaning))
    for section in ("sweep", "configurations"):
        out.append(Key("study", section, "SECTION.KEY", "list" if section == "sweep" else "table", False, "",
                       "a list of values, or { base = X, multipliers = [...] }" if section == "sweep" else
                       "tables of dotted keys ([[configurations]])", "", _MEANING[(section, "SECTION.KEY")]))

    def extremes(table):
        return check_extremes(table, source="")

    for key, default in EXTREMES_DEFAULTS.items():
        allowed = _probe(extremes, "extremes", key)
        kind = ("bool" if isinstance(default, bool) else "integer" if isinstance(default, int) else
                "list" if isinstance(default, list) else "string" if isinstance(default, str) else "number")
        out.append(Key("study", "extremes", key, kind, False, _unit(allowed, kind) if kind != "list" else "years",
                       allowed, _show(default), _MEANING[("extremes", key)]))

    def uls(table):
        full = {"gamma_mean": 1.0, "gamma_dyn": 1.0, "consequence_class": "1", "source": "x", **table}
        if "factor_set" in table:
            full = dict(table)
        return uls_factors_from_config(full, source="")

    for key in (*ULS_KEYS, "return_period_years"):
        allowed = _probe(uls, "uls", key) if key not in ("consequence_class", "source", "return_period_years") \
            else "a text"
        if key == "return_period_years":
            allowed = "ignored by the factors"
        kind = "number" if key.startswith("gamma") else "string"
        out.append(Key("study", "uls", key, kind, False, "-" if kind == "number" else "", allowed, "",
                       _MEANING[("uls", key)]))
    return out


def schema_keys() -> list[Key]:
    """Every key of the run configuration and of the study file.

    Returns
    -------
    list of Key
        In the order of the files: run configuration sections, then the study's tables.
    """
    keys = [*_run_keys(), *_study_keys()]
    missing = [(k.section, k.key) for k in keys if not k.meaning or not k.range]
    if missing:  # pragma: no cover - a new key without its text
        raise RuntimeError(f"schema keys without a meaning or range: {missing}")
    return keys


def schema_sections() -> dict[tuple[str, str], list[Key]]:
    """The keys grouped by ``(file, section)``, in order."""
    out: dict[tuple[str, str], list[Key]] = {}
    for k in schema_keys():
        out.setdefault((k.file, k.section), []).append(k)
    return out


if __name__ == "__main__":  # pragma: no cover - a look at the rows
    for k in schema_keys():
        print(f"{k.file:5} {k.section:18} {k.key:24} {k.kind:7} {k.unit:8} {k.range[:40]:40} {k.default:12} "
              f"{k.meaning[:50]}")
    print(Path(__file__).name, len(schema_keys()), "keys")
