"""Run configuration files (TOML) into the typed record: overrides, the tables' builders, the run.

A configuration has these tables (all keys SI, see the configuration reference of the documentation)::

    [device]         floater, mooring and PTO       -> moorfat.model.devices.Device
    [environment]    water depth, density, gravity  -> moorfat.model.environment.Environment
    [hydrodynamics]  BEM frequency grid, mesh        -> moorfat.hydro.library.BemSettings
                     or a BEM result file            -> moorfat.hydro.library.BemFile
    [waves]          calm | regular | irregular | record -> moorfat.waves.specs
    [simulation]     duration, dt, ramp, ...         -> moorfat.sim.simulation.SimulationSettings
    [fatigue]        [[fatigue.components]]          -> moorfat.sim.record.Assessment

and becomes one :class:`moorfat.sim.record.RecordSpec` (:attr:`RunConfig.spec`). This
module only turns TOML into those objects: the schema is :mod:`moorfat.inputs.schema`'s,
the rules across keys :mod:`moorfat.inputs.validation`'s, the hydrodynamic model the hydro
library's. ``device.water_depth``, ``device.rho`` and ``device.g`` are the old names of
the ``[environment]`` keys (one release).

Every problem is reported as one :class:`moorfat.errors.InputError` naming the file, the
dotted key (as the file wrote it), the value and what is allowed. Nothing is computed
before the whole file has been validated.
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..errors import InputError, raise_problems, suggest
from .schema import OLD_NAMES, REQUIRED_SECTIONS, check_config_data, run_schema  # noqa: F401

__all__ = ["RunConfig", "load", "validate", "parse_override", "apply_overrides", "set_value", "environment_table",
           "build_environment", "build_device", "build_settings", "build_bem", "build_fatigue", "check_inputs",
           "hydro_for", "file_hydrodynamics", "run", "HYDRO_DEFAULTS", "REQUIRED_SECTIONS"]

_NUMBER = (int, float)
_WATER = ("water_depth", "rho", "g")


def __getattr__(name: str) -> Any:
    # the schema under its old name (one release), made when first asked for
    if name == "SCHEMA":
        return run_schema()
    if name == "HYDRO_DEFAULTS":
        from ..sim.record import HYDRO_DEFAULTS

        return HYDRO_DEFAULTS
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@dataclass(frozen=True)
class RunConfig:
    """A validated run configuration.

    Attributes
    ----------
    source : str
        File it came from.
    data : dict
        The validated configuration (overrides applied), plain TOML data.
    spec : moorfat.sim.record.RecordSpec
        The typed record: device, environment, waves, settings, BEM table, assessment.
    """

    source: str
    data: dict
    spec: Any

    @property
    def device(self):
        """The :class:`moorfat.model.devices.Device`."""
        return self.spec.device

    @property
    def environment(self):
        """The :class:`moorfat.model.environment.Environment`."""
        return self.spec.environment

    @property
    def point(self):
        """The device's :class:`moorfat.model.statics.OperatingPoint` in its water."""
        return self.spec.operating_point

    @property
    def waves(self):
        """The typed waves (:mod:`moorfat.waves.specs`)."""
        return self.spec.waves

    @property
    def settings(self):
        """The :class:`moorfat.sim.simulation.SimulationSettings`."""
        return self.spec.settings

    @property
    def bem(self):
        """The typed ``[hydrodynamics]`` table (:mod:`moorfat.hydro.library`)."""
        return self.spec.bem

    @property
    def hydrodynamics(self) -> dict:
        """The ``[hydrodynamics]`` table as the model is made (defaults in, panel size resolved)."""
        return self.spec.hydro_section

    @property
    def fatigue(self) -> tuple:
        """Components of ``[[fatigue.components]]`` with the signal each is assessed on."""
        return self.spec.assessment.fatigue

    @property
    def fatigue_options(self) -> dict:
        """``n_ref`` and ``del_m`` of ``[fatigue]`` (``None`` when not given)."""
        return self.spec.assessment.options


# ================================================================ overrides and old names
def parse_override(text: str) -> tuple[str, Any]:
    """Parse ``section.key=value`` (value as a TOML literal, else a string)."""
    if "=" not in text:
        raise InputError("an override must look like section.key=value", source="--set", value=text, rule="type")
    key, raw = text.split("=", 1)
    key = key.strip()
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return key, value


def set_value(data: dict, key: str, value: Any) -> None:
    """Set a dotted ``section.key`` of configuration data in place.

    An old name and its new key are one value: it is set where the data already holds it
    (``device.water_depth`` sets ``environment.water_depth`` of a file that gives that).
    """
    twins = {**OLD_NAMES, **{new: old for old, new in OLD_NAMES.items()}}
    twin = twins.get(key)
    if twin is not None and _holds(data, twin) and not _holds(data, key):
        key = twin
    section, name = key.split(".", 1)
    data.setdefault(section, {})[name] = value


def _holds(data: Mapping, key: str) -> bool:
    section, name = key.split(".", 1)
    table = data.get(section)
    return isinstance(table, Mapping) and name in table


def apply_overrides(data: dict, overrides: list[str], *, source: str) -> dict:
    """Return a copy of ``data`` with dotted-key overrides applied (``section.key=value``)."""
    out = copy.deepcopy(data)
    schema = run_schema()
    for text in overrides:
        key, value = parse_override(text)
        parts = key.split(".")
        if len(parts) != 2:
            raise InputError("override keys have the form section.key", source="--set", key=key, value=value,
                             rule="type")
        section, name = parts
        if section not in schema:
            raise InputError(f"unknown section{suggest(section, schema)}; allowed: {', '.join(schema)}",
                             source="--set", key=key, rule="unknown-key")
        if name not in schema[section]:
            raise InputError(f"unknown key{suggest(name, schema[section])}; allowed: {', '.join(schema[section])}",
                             source="--set", key=key, rule="unknown-key")
        set_value(out, key, value)
    return out


def _as_written(exc: InputError, data: Mapping) -> InputError:
    """The error naming a water key as the file wrote it (``device.water_depth``, its old name)."""
    written = {new: old for old, new in OLD_NAMES.items() if _holds(data, old)}
    if exc.key not in written:
        return exc
    err = InputError(exc.reason, source=exc.source, key=written[exc.key], value=exc.value, rule=exc.rule)
    if hasattr(exc, "problems"):
        err.problems = exc.problems
    return err


# ========================================================================= the builders
def environment_table(data: Mapping[str, Any]) -> dict[str, Any]:
    """The water's keys of a configuration: ``[environment]`` and the old names in ``[device]``."""
    device = data.get("device") if isinstance(data.get("device"), Mapping) else {}
    env = data.get("environment") if isinstance(data.get("environment"), Mapping) else {}
    return {**{k: device[k] for k in _WATER if k in device}, **env}


def build_environment(table: Mapping[str, Any]):
    """The :class:`moorfat.model.environment.Environment` of an ``[environment]`` table (at the mean level)."""
    from ..model.environment import Environment

    return Environment(**{k: float(v) for k, v in table.items() if k in _WATER})


def build_device(section: Mapping[str, Any], *, environment: Any = None, source: str = "<config>"):
    """The :class:`moorfat.model.devices.Device` of a ``[device]`` table (the water keys left to the environment).

    Parameters
    ----------
    section : mapping
        The ``[device]`` table, schema- and rule-checked (a file hull's keys:
        :func:`moorfat.inputs.validation.file_hull_problems`).
    environment : moorfat.model.environment.Environment, optional
        The water (``tether_length = "auto"`` spans its column); default the old water
        keys of the table itself.
    source : str
        File, for messages.
    """
    from ..model.devices import Device
    from ..model.geometry import FileHull, Floater
    from .validation import FILE_HULL_KEYS, SHAPE_KEYS

    d = {k: v for k, v in section.items() if k not in _WATER}
    if environment is None:
        environment = build_environment(environment_table({"device": section}))
    if isinstance(d.get("tether_length"), str):
        # the line spans the water column from the power unit to the fairlead (a swept
        # immersion keeps the device consistent)
        d["tether_length"] = float(environment.water_depth - d["immersion"] - d.get("fairlead_offset", 0.0)
                                   - d.get("power_unit_height", 0.0))
    kind = d.pop("floater")
    own = FILE_HULL_KEYS if kind == "file" else SHAPE_KEYS
    floater_kw = {k: d.pop(k) for k in own if k in d}
    if kind == "file":
        # a hull known by its statics (coefficients from a BEM file): linear hydrostatics
        floater_kw = {k: float(v) for k, v in floater_kw.items()}
        d.setdefault("hydrostatics", "linear")
    if "profile" in floater_kw:
        floater_kw["profile"] = tuple(tuple(map(float, p)) for p in floater_kw["profile"])
    try:
        floater = FileHull(**floater_kw) if kind == "file" else Floater(kind=kind, **floater_kw)
        return Device(floater=floater, **{k: (float(v) if isinstance(v, int) and not isinstance(v, bool) else v)
                                          for k, v in d.items()})
    except InputError as exc:
        raise exc.in_source(source) from None


def build_settings(section: Mapping[str, Any], *, source: str = "<config>"):
    """The :class:`moorfat.sim.simulation.SimulationSettings` of a ``[simulation]`` table."""
    from ..sim.simulation import SimulationSettings

    try:
        return SimulationSettings(**{k: float(v) if isinstance(v, int) else v for k, v in section.items()})
    except InputError as exc:
        raise exc.in_source(source) from None


def build_bem(section: Mapping[str, Any], point: Any, *, source: str = "<config>"):
    """The typed ``[hydrodynamics]`` table; a BEM file is read and held against the operating point.

    Returns
    -------
    moorfat.hydro.library.BemSettings or BemFile
        Values as written (an integer stays an integer: the record key is the table's).
    """
    from ..hydro.library import BemFile, BemSettings

    if "file" in section:
        return BemFile(**file_hydrodynamics(section, point, source=source))  # read and checked against the point
    return BemSettings(**section)


def file_path(hydrodynamics: Mapping[str, Any], source: str | None) -> Path:
    """Path of ``hydrodynamics.file``, relative paths resolved against the configuration file."""
    path = Path(str(hydrodynamics["file"]))
    if not path.is_absolute() and source not in (None, "", "<config>", "<batch>"):
        path = Path(source).parent / path
    return path


def file_hydrodynamics(hydrodynamics: Mapping[str, Any], point: Any, *, source: str | None = None) -> dict:
    """The validated ``[hydrodynamics]`` table of a file-based configuration.

    Reads the file (memoised), checks it (:func:`read_bem_file`) and holds it against the
    device at its operating point (:func:`check_device`).

    Returns
    -------
    dict
        ``file`` (absolute path), ``format``, ``length_scale`` (WAMIT) and the file's grid
        ``omega_min``, ``omega_max`` [rad/s], ``n_omega``, so the band rules of
        :func:`moorfat.inputs.validation.check_record` hold the waves against it.

    Raises
    ------
    InputError
        Naming the configuration file and ``hydrodynamics.file`` (or the key at fault).
    """
    from ..errors import raise_problems
    from ..hydro.io import check_device, check_format, read_bem_file

    path = file_path(hydrodynamics, source).resolve()
    shown = hydrodynamics["file"]
    try:
        fmt = check_format(hydrodynamics.get("format"), path)
        scale = float(hydrodynamics.get("length_scale", 1.0))
        ds = read_bem_file(path, format=fmt, rho=point.rho, g=point.g, length_scale=scale)
    except InputError as exc:
        key = exc.key or "hydrodynamics.file"
        value = shown if key == "hydrodynamics.file" else exc.value
        raise InputError(exc.reason, source=source, key=key, value=value, rule=exc.rule) from None
    problems = check_device(ds, point)
    raise_problems([type(p)(p.message, p.key, p.value, p.rule, source) for p in problems])
    out = {"file": str(path), "format": fmt}
    if fmt == "wamit":
        out["length_scale"] = scale
    out.update(omega_min=float(ds.omega[0]), omega_max=float(ds.omega[-1]), n_omega=int(ds.sizes["omega"]))
    return out


def build_fatigue(section: Mapping[str, Any] | None, *, source: str = "<config>",
                  tether: Any = None) -> tuple[tuple, dict]:
    """Components and options of a ``[fatigue]`` table (empty without one).

    ``tether`` is the device's described line (:attr:`moorfat.model.devices.Device.tether_line`),
    the component of a ``line = "tether"`` table.

    Returns
    -------
    components : tuple of (moorfat.fatigue.curves.Component, str)
        Each component with the name of the tension signal that loads it.
    options : dict
        ``n_ref`` [cycles] and ``del_m`` [-], ``None`` where not given.
    """
    if not section:
        return (), {"n_ref": None, "del_m": None}
    from ..fatigue.damage import components_from_config

    components = tuple(components_from_config(section, source=source, tether=tether))
    names = [comp.name for comp, _ in components]
    if len(set(names)) != len(names):
        raise InputError("component names must be unique", source=source, key="fatigue.components.name", value=names,
                         rule="unique")
    options = {key: None if section.get(key) is None else float(section[key]) for key in ("n_ref", "del_m")}
    return components, options


def _assessment(section: Mapping[str, Any] | None, source: str, tether: Any = None):
    from ..sim.record import Assessment

    components, options = build_fatigue(section, source=source, tether=tether)
    return Assessment(fatigue=components, n_ref=options["n_ref"], del_m=options["del_m"])


def validate(data: dict, *, source: str = "<config>") -> RunConfig:
    """Validate configuration data and build the typed record.

    Parameters
    ----------
    data : dict
        Parsed TOML.
    source : str
        Name of the file, for messages.

    Returns
    -------
    RunConfig

    Raises
    ------
    InputError
        The first problem: the schema's (:func:`moorfat.inputs.schema.check_config_data`),
        a constructor's, or a rule's (:func:`moorfat.inputs.validation.check_record`) and
        the memory budget's.
    """
    from ..sim.record import RecordSpec
    from ..waves.specs import waves_from_section
    from .validation import file_hull_problems

    raise_problems(check_config_data(data, source=source))
    try:
        raise_problems(file_hull_problems(data["device"], data.get("hydrodynamics", {}), source=source))
        environment = build_environment(environment_table(data))
        device = build_device(data["device"], environment=environment, source=source)
        settings = build_settings(data["simulation"], source=source)
        waves = waves_from_section(data["waves"], source=source)
        spec = RecordSpec(device=device, environment=environment, waves=waves, settings=settings, source=source)
        bem = build_bem(data.get("hydrodynamics", {}), spec.operating_point, source=source)
        spec = replace(spec, bem=bem, assessment=_assessment(data.get("fatigue"), source, device.tether_line))
        check_inputs(spec, schema=False)  # rules and memory, nothing built
    except InputError as exc:
        raise _as_written(exc.in_source(source), data) from None
    return RunConfig(source=source, data=data, spec=spec)


def check_inputs(spec: Any, *, hydro: Any = None, max_memory: int | None = None, workers: int = 1,
                 schema: bool = True) -> None:
    """Cross-field rules and the memory budget of one record (:mod:`moorfat.inputs.validation`).

    Builds nothing (no wave synthesis, no BEM). Raises the first problem as an
    :class:`~moorfat.errors.InputError`.

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
    hydro : moorfat.hydro.radiation.HydroModel, optional
        The model once known (its poles enter the time-step rule; no BEM budget then).
    max_memory : int, optional
        A user's limit [bytes] (``--max-memory``).
    workers : int
        Records held at once.
    schema : bool
        Hold the record's values against the schema too (see
        :func:`moorfat.inputs.validation.check_record`).
    """
    from .budget import check_budget, estimate_run
    from .validation import check_record

    raise_problems(check_record(spec, hydro=hydro, schema=schema))
    record, bem = estimate_run(spec)
    raise_problems(check_budget(record, None if hydro is not None else bem, max_memory=max_memory, workers=workers,
                                source=spec.source))


def load(path: str | Path, overrides: list[str] | None = None) -> RunConfig:
    """Read, override and validate a configuration file.

    Parameters
    ----------
    path : str or pathlib.Path
        TOML file.
    overrides : list of str, optional
        ``section.key=value`` strings (``--set``).

    Returns
    -------
    RunConfig
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("configuration file not found", source=str(path))
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML ({exc})", source=str(path), rule="syntax") from exc
    except UnicodeDecodeError:
        raise InputError("not a UTF-8 text file", source=str(path), rule="syntax") from None
    except OSError as exc:
        raise InputError(f"cannot be read ({exc.strerror})", source=str(path), rule="file") from None
    data = apply_overrides(data, overrides or [], source=str(path))
    return validate(data, source=str(path))


def hydro_for(point: Any, bem: Any):
    """The hydrodynamic model of an operating point and ``[hydrodynamics]`` table (the hydro library's).

    Parameters
    ----------
    point : moorfat.model.statics.OperatingPoint
    bem : moorfat.hydro.library.BemSettings, BemFile or mapping
        The typed table, or a plain one.

    Returns
    -------
    moorfat.hydro.radiation.HydroModel
        :func:`moorfat.hydro.library.hydro_model` (memoised, BEM disk cache).
    """
    from ..hydro import library

    if isinstance(bem, Mapping):
        bem = library.bem_from_section(bem)
    return library.hydro_model(point, bem)


def run(config: RunConfig, *, hydro=None):
    """Run one configuration: BEM (cached), waves, time-domain simulation.

    Returns
    -------
    xarray.Dataset
        The record of :func:`moorfat.sim.simulation.simulate`.
    """
    from ..sim.simulation import simulate
    from ..waves.specs import wave_components

    spec = config.spec
    hydro = hydro if hydro is not None else hydro_for(spec.operating_point, spec.bem)
    check_inputs(spec, hydro=hydro, schema=False)
    settings = spec.settings
    try:
        waves = wave_components(spec.run_waves, duration=settings.n_steps * settings.dt, source=spec.source)
        return simulate(spec.operating_point, hydro, waves, settings)
    except MemoryError:
        from .budget import format_bytes
        from .budget import estimate_run

        need = estimate_run(spec)[0].bytes
        raise InputError(f"out of memory while simulating the record (estimated {format_bytes(need)}); shorten "
                         "simulation.duration or lengthen simulation.dt", source=config.source,
                         key="simulation.duration", value=settings.duration, rule="out-of-memory") from None
