"""The configuration reference's rows, read from the one schema (:mod:`moorfat.inputs.schema`).

:func:`schema_keys` returns every key of a run configuration (``moorfat simulate``, a
study's base) and of a study file, each with its type, unit, range, default and meaning,
by a loop over the schema's tables: :func:`moorfat.inputs.schema.run_schema`,
:func:`~moorfat.inputs.schema.component_fields`, :func:`~moorfat.inputs.schema.study_fields`,
:func:`~moorfat.inputs.schema.extremes_fields`, :func:`~moorfat.inputs.schema.uls_fields` and
:func:`~moorfat.inputs.schema.sizing_fields`.

* type, required, unit (in brackets in the allowed text), range (the bounds), choices:
  the key's :class:`moorfat.inputs.schema.Field`;
* default: the field's own default where it has one, else the dataclass its table becomes
  (``Device``, ``Floater``, ``Environment``, ``BemSettings``, the wave types,
  ``SimulationSettings``, ``Component``), the schema module's rule;
* meaning: the numpydoc ``Parameters`` of those dataclasses, else the field's allowed text.

The configuration reference (``docs/generated/configuration-keys.rst``) is generated from
it and ``docs/check_site.py`` checks the built page against it. The only words written
here are the meaning of the two tables whose keys are the base configuration's own
(``[sweep]``, ``[configurations]``).
"""

from __future__ import annotations

import math
import re
from dataclasses import MISSING, dataclass, fields, replace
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


#: Meaning of the tables whose keys are the base configuration's dotted keys.
_MEANING = {
    "sweep": "full factorial sweep: every combination of the values of every entry is a configuration "
             "(a dotted key of the base configuration, checked against its schema)",
    "configurations": "an explicit list of configurations instead of a [sweep]: each table overrides dotted "
                      "keys of the base configuration",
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


def _row(file: str, section: str, key: str, field, defaults: dict, meanings: dict) -> Key:
    """One key's row from its schema field."""
    allowed = field.allowed or field.kind
    parts = []
    if field.low is not None or field.high is not None:
        parts.append(field.range_text())
    if field.choices:
        words = ", ".join(f"``{c}``" for c in field.choices)
        parts.append(f"or {words}" if parts else f"one of {words}")
    if field.kind == "list" and field.items is not None and (field.items.low is not None or
                                                           field.items.high is not None):
        parts.append(f"each item {field.items.range_text()}")
    rng = "; ".join(parts) or allowed
    value = field.default if field.default is not None else defaults.get(key)
    default = "" if field.required else _show(value)
    unit = _unit(allowed, field.kind if field.kind != "list" else
                 (field.items.kind if field.items is not None else "list"))
    return Key(file, section, key, field.kind, field.required, unit, rng, default, meanings.get(key) or allowed)


def _run_keys() -> list[Key]:
    from moorfat.fatigue.curves import Component
    from moorfat.hydro.library import BemSettings
    from moorfat.inputs.schema import OLD_NAMES, component_fields, run_schema
    from moorfat.model.devices import Device
    from moorfat.model.environment import Environment
    from moorfat.model.geometry import FileHull, Floater
    from moorfat.sim.simulation import SimulationSettings
    from moorfat.waves.specs import CalmWater, MeasuredRecord, RegularWave
    from moorfat.waves.spectra import SeaState

    classes = {
        "device": (Device, Floater, FileHull),
        "environment": (Environment,),
        "hydrodynamics": (BemSettings,),
        "waves": (SeaState, RegularWave, MeasuredRecord, CalmWater),
        "simulation": (SimulationSettings,),
        "fatigue": (),
        "fatigue.components": (Component,),
    }
    schema = dict(run_schema())
    schema["fatigue.components"] = component_fields()
    out = []
    for section, table in schema.items():
        defaults = _dataclass_defaults(*classes.get(section, ()))
        meanings = _parameters(*classes.get(section, ()))
        for key, field in table.items():
            row = _row("run", section, key, field, defaults, meanings)
            new = OLD_NAMES.get(f"{section}.{key}")
            if new is not None:  # an old name: its meaning is the new key's
                row = replace(row, default="", meaning=f"old name of ``{new}``, accepted for one release; "
                                                       "a file gives the value once")
            out.append(row)
    return out


def _study_keys() -> list[Key]:
    from moorfat.inputs.schema import extremes_fields, sizing_fields, study_fields, uls_fields
    from moorfat.studies.spec import StudySpec

    out = []
    meanings = _parameters(StudySpec)
    for key, field in study_fields().items():
        out.append(_row("study", "study", key, field, {}, meanings))
    for section in ("sweep", "configurations"):
        out.append(Key("study", section, "SECTION.KEY", "list" if section == "sweep" else "table", False, "",
                       "a list of values, or { base = X, multipliers = [...] }" if section == "sweep" else
                       "tables of dotted keys ([[configurations]])", "", _MEANING[section]))
    for section, table in (("extremes", extremes_fields()), ("uls", uls_fields()), ("sizing", sizing_fields())):
        for key, field in table.items():
            out.append(_row("study", section, key, field, {}, {}))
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
