"""One record: its typed inputs, their defaults (here, once), and its canonical key.

A record is everything one time-domain run needs: the device as simulated (at its
operating point, :mod:`moorfat.model.statics`), the waves, the numerical settings, the BEM
grid, the seed and the assessment done on it in the worker (fatigue components, the
peak threshold). :class:`RecordSpec` is frozen and picklable; :meth:`RecordSpec.to_dict`
is its canonical plain-JSON form and :func:`record_key` the SHA-256 of that JSON plus
:data:`MODEL_VERSION`, so a key changes with every physical input and with nothing else
(not the package version, not the field order, not the label or the file it came from).

Waves are typed (:class:`CalmWater`, :class:`RegularWave`, :class:`IrregularSea`,
:class:`MeasuredRecord`); their dataclass defaults are the defaults of a configuration's
``[waves]`` table (``spectrum = "jonswap"``, ``seed = 1``, the 0.1-3.0 rad/s synthesis
band, ...), read nowhere else.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import MISSING, asdict, dataclass, field, fields, replace
from typing import Any

from ..model.devices import Device
from ..errors import InputError
from .simulation import SimulationSettings

__all__ = ["MODEL_VERSION", "CalmWater", "RegularWave", "IrregularSea", "MeasuredRecord", "waves_from_section",
           "RecordSpec", "record_key", "HYDRO_DEFAULTS"]

#: Version of the physical and numerical model a record's result depends on. Bump it
#: when a change of the simulator, the counting or the reducers changes any number of
#: an existing record, so stored results are recomputed instead of mixed with new ones.
#: 2: snatch turning points in the counted series, stops fixed in the power unit at tide.
#: 3: damper end stops with located crossings (no fixed 32x sub-step).
#: 4: energies and tension moments by RK4's stage quadrature; damper sub-step lambda h = 1/2.
#: 5: BEM coefficients with a reproducible finite-depth Green function (seeded Prony range).
MODEL_VERSION = 5

#: Defaults of a ``[hydrodynamics]`` table (the BEM frequency grid and mesh; the default
#: ``panel_size`` depends on the device and the band, see :attr:`RecordSpec.hydro_section`).
HYDRO_DEFAULTS = {"omega_min": 0.1, "omega_max": 3.0, "n_omega": 59, "lid": True}

_PERIODS = ("tp", "te", "t02", "t01")


# ===================================================================== waves
@dataclass(frozen=True)
class CalmWater:
    """No waves (free decay from the settings' initial offsets, or rest)."""

    kind: str = field(default="calm", init=False)

    def to_section(self) -> dict[str, Any]:
        """The ``[waves]`` table."""
        return {"kind": "calm"}


@dataclass(frozen=True)
class RegularWave:
    """A regular wave at the floater axis.

    Parameters
    ----------
    amplitude : float
        Wave amplitude [m].
    period : float
        Wave period [s].
    phase : float
        Phase [rad].
    """

    amplitude: float
    period: float
    phase: float = 0.0
    kind: str = field(default="regular", init=False)

    def to_section(self) -> dict[str, Any]:
        """The ``[waves]`` table."""
        return {"kind": "regular", "amplitude": self.amplitude, "period": self.period, "phase": self.phase}


@dataclass(frozen=True)
class IrregularSea:
    """A random-phase irregular sea state.

    Parameters
    ----------
    hs : float
        Spectral significant wave height Hm0 [m].
    tp, te, t02, t01 : float or None
        Exactly one: peak, energy (``T_-1,0``), zero-crossing or mean period [s].
    spectrum : str
        ``jonswap`` (default), ``pierson-moskowitz`` or ``torsethaugen``.
    gamma : float or None
        JONSWAP peak enhancement [-] (None: DNV-RP-C205 default from Tp/sqrt(Hs)).
    seed : int
        Random seed of the phases.
    random_amplitudes : bool
        Rayleigh-distributed amplitudes instead of deterministic ones.
    omega_min, omega_max : float
        Synthesis band [rad/s].
    """

    hs: float
    tp: float | None = None
    te: float | None = None
    t02: float | None = None
    t01: float | None = None
    spectrum: str = "jonswap"
    gamma: float | None = None
    seed: int = 1
    random_amplitudes: bool = False
    omega_min: float = 0.1
    omega_max: float = 3.0
    kind: str = field(default="irregular", init=False)

    @property
    def period_name(self) -> str | None:
        """Which period is given (``tp``, ``te``, ``t02`` or ``t01``)."""
        given = [p for p in _PERIODS if getattr(self, p) is not None]
        return given[0] if len(given) == 1 else None

    def to_section(self) -> dict[str, Any]:
        """The ``[waves]`` table (every default written out, None fields left out)."""
        out: dict[str, Any] = {"kind": "irregular"}
        for f in fields(self):
            if f.name == "kind":
                continue
            v = getattr(self, f.name)
            if v is not None:
                out[f.name] = v
        return out


@dataclass(frozen=True)
class MeasuredRecord:
    """A measured free-surface record at the floater axis (CSV ``time,eta`` or NetCDF ``eta``).

    Parameters
    ----------
    file : str
        Path (absolute, or relative to the configuration file it came from).
    """

    file: str
    kind: str = field(default="record", init=False)

    def to_section(self) -> dict[str, Any]:
        """The ``[waves]`` table."""
        return {"kind": "record", "file": self.file}


WaveSpec = CalmWater | RegularWave | IrregularSea | MeasuredRecord
_WAVE_TYPES = {"calm": CalmWater, "regular": RegularWave, "irregular": IrregularSea, "record": MeasuredRecord}


def waves_from_section(section: Mapping[str, Any], *, source: str = "<config>") -> WaveSpec:
    """Typed waves of a ``[waves]`` table (keys already type-checked by the config schema).

    Raises
    ------
    InputError
        Unknown kind, a key that does not belong to the kind, a missing required key.
    """
    section = dict(section)
    kind = section.pop("kind", None)
    cls = _WAVE_TYPES.get(kind)
    if cls is None:
        raise InputError(f"allowed: {', '.join(_WAVE_TYPES)}", source=source, key="waves.kind", value=kind)
    allowed = {f.name for f in fields(cls) if f.name != "kind"}
    for key in section:
        if key not in allowed:
            raise InputError(f"not a key of {kind} waves; allowed: {', '.join(sorted(allowed)) or 'none'}",
                             source=source, key=f"waves.{key}", value=section[key])
    for f in fields(cls):
        if f.init and f.name not in section and f.default is MISSING:
            raise InputError(f"required for {kind} waves", source=source, key=f"waves.{f.name}")
    if kind == "irregular":
        given = [p for p in _PERIODS if section.get(p) is not None]
        if len(given) != 1:
            raise InputError("give exactly one of tp, te, t02, t01 for irregular waves", source=source, key="waves",
                             value=given or None)
        if "seed" in section:
            section["seed"] = int(section["seed"])
    floats = {"amplitude", "period", "phase", "hs", "tp", "te", "t02", "t01", "gamma", "omega_min", "omega_max"}
    section = {k: (float(v) if k in floats and v is not None else v) for k, v in section.items()}
    return cls(**section)


# ===================================================================== record spec
def _freeze(section: Mapping[str, Any] | None) -> tuple[tuple[str, Any], ...]:
    """A table as a sorted tuple of ``(key, value)`` (lists become tuples)."""

    def frozen(v: Any) -> Any:
        if isinstance(v, (list, tuple)):
            return tuple(frozen(x) for x in v)
        if isinstance(v, Mapping):
            return _freeze(v)
        return v

    return tuple(sorted((str(k), frozen(v)) for k, v in (section or {}).items()))


def _thaw(items: tuple[tuple[str, Any], ...]) -> dict[str, Any]:
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in items}


@dataclass(frozen=True)
class RecordSpec:
    """Everything one record needs; frozen, hashable and picklable.

    Parameters
    ----------
    device : moorfat.model.devices.Device
        The device as simulated (at its operating point).
    waves : CalmWater, RegularWave, IrregularSea or MeasuredRecord
        The waves (vary them with :meth:`with_waves`).
    settings : moorfat.sim.simulation.SimulationSettings
        Duration [s], time step [s], ramp, output step ...
    hydrodynamics : tuple of (str, value)
        The ``[hydrodynamics]`` table with its defaults (:data:`HYDRO_DEFAULTS`) filled
        in (``omega_min``, ``omega_max`` [rad/s], ``n_omega``, ``panel_size`` [m],
        ``lid``, ``cache_dir``), frozen; a ``panel_size`` not given is resolved by
        :attr:`hydro_section` (the default mesh of the device and band).
    seed : int or None
        Random seed of the wave phases; ``None`` keeps ``waves.seed``.
    label : str
        Free text carried into the summary row (not part of the key).
    source : str
        The configuration file it came from: named in input-error messages; relative wave
        record files resolve against it (not part of the key).
    fatigue : tuple of (moorfat.fatigue.curves.Component, str)
        Components assessed on each record, each with the tension signal that loads it
        (row columns ``fatigue.NAME.*``, see :func:`moorfat.studies.pool.fatigue_columns`).
    fatigue_options : tuple of (str, value)
        ``n_ref`` and ``del_m`` of the ``[fatigue]`` section.
    peak_threshold : float or None
        Threshold of ``T - F_p`` [N]: the row counts the tension peaks above it
        (``peaks_over_threshold``).
    extremes : bool
        Keep the record's tension peaks in its row (``peaks``: a
        :class:`moorfat.extremes.PeakSample` as plain data) for the extreme-value fits.
    low_tension_threshold : float or None
        Low-tension level [N]: the row gives the fraction of time below it
        (``low_tension_fraction``, slack risk).
    """

    device: Device
    waves: Any
    settings: SimulationSettings
    hydrodynamics: tuple[tuple[str, Any], ...] = ()
    seed: int | None = None
    label: str = ""
    source: str = "<batch>"
    fatigue: tuple = ()
    fatigue_options: tuple[tuple[str, Any], ...] = ()
    peak_threshold: float | None = None
    extremes: bool = False
    low_tension_threshold: float | None = None

    def __post_init__(self) -> None:
        if isinstance(self.waves, (tuple, list, dict)):  # a frozen or plain [waves] table
            section = _thaw(tuple(self.waves)) if not isinstance(self.waves, dict) else self.waves
            object.__setattr__(self, "waves", waves_from_section(section, source=self.source))

    # ------------------------------------------------------------ constructors
    @classmethod
    def from_config(cls, cfg: Any, *, seed: int | None = None, label: str = "") -> "RecordSpec":
        """Spec of a validated :class:`moorfat.inputs.config.RunConfig` (``seed`` overrides ``waves.seed``)."""
        return cls(
            device=cfg.device,
            waves=waves_from_section(cfg.waves, source=str(cfg.source)),
            settings=cfg.settings,
            hydrodynamics=_freeze(_hydro_defaults(cfg.hydrodynamics)),
            seed=seed,
            label=label,
            source=str(cfg.source),
            fatigue=tuple(cfg.fatigue),
            fatigue_options=_freeze(cfg.fatigue_options or {}),
        )

    @classmethod
    def from_file(cls, path: str | os.PathLike, overrides: list[str] | None = None, *, seed: int | None = None,
                  label: str = "") -> "RecordSpec":
        """Spec of a TOML configuration file with ``--set``-style overrides (validated now)."""
        from ..inputs import config

        return cls.from_config(config.load(path, overrides), seed=seed, label=label)

    @classmethod
    def from_data(cls, data: dict, *, seed: int | None = None, label: str = "", source: str = "<batch>") -> "RecordSpec":
        """Spec of configuration data (the parsed TOML as a dict), validated now."""
        from ..inputs import config

        return cls.from_config(config.validate(data, source=source), seed=seed, label=label)

    # ------------------------------------------------------------ variations
    def with_device(self, **changes: Any) -> "RecordSpec":
        """Copy with device fields replaced (e.g. ``pto_damping=1.25e5`` [N s/m])."""
        return replace(self, device=self.device.with_(**changes))

    def with_waves(self, **changes: Any) -> "RecordSpec":
        """Copy with wave fields replaced (e.g. ``hs=3.0`` [m], ``tp=9.0`` [s]).

        Giving one of ``tp``, ``te``, ``t02``, ``t01`` clears the other periods; giving
        ``kind`` starts from that kind's defaults.
        """
        if "kind" in changes:
            section = dict(changes)
        else:
            section = self.waves.to_section()
            if set(_PERIODS) & set(changes):
                for key in _PERIODS:
                    section.pop(key, None)
            section.update(changes)
        return replace(self, waves=waves_from_section(section, source=self.source))

    def with_settings(self, **changes: Any) -> "RecordSpec":
        """Copy with simulation settings replaced (e.g. ``duration=600.0`` [s])."""
        return replace(self, settings=replace(self.settings, **changes))

    def with_seed(self, seed: int | None) -> "RecordSpec":
        """Copy with the wave seed set."""
        return replace(self, seed=seed)

    def with_fatigue(self, components: Sequence[tuple[Any, str]] = (), **options: Any) -> "RecordSpec":
        """Copy with the fatigue components (and ``n_ref``, ``del_m``) replaced; ``()``: none."""
        return replace(self, fatigue=tuple(components), fatigue_options=_freeze(options))

    # ------------------------------------------------------------ views
    @property
    def run_waves(self) -> Any:
        """The waves as run (``seed`` applied to irregular seas)."""
        if self.seed is not None and isinstance(self.waves, IrregularSea):
            return replace(self.waves, seed=int(self.seed))
        return self.waves

    @property
    def waves_section(self) -> dict[str, Any]:
        """The ``[waves]`` table as run (defaults written out, ``seed`` applied)."""
        return self.run_waves.to_section()

    @property
    def hydro_section(self) -> dict[str, Any]:
        """The ``[hydrodynamics]`` table (defaults filled in).

        A ``panel_size`` not given is the default mesh's, resolved for this device and
        band by :func:`moorfat.hydro.mesh.default_panel_size` (the rule the BEM uses), so
        :meth:`to_dict` and :meth:`hydro_key` carry the panel size the mesh is built with
        (1.14 m for the bundled 7.5 m devices). Left None only when the table's
        ``omega_max`` is not a valid frequency (:mod:`moorfat.inputs.validation` reports it). A
        BEM file's table (``file``) has no defaults and no mesh.
        """
        section = _hydro_defaults(_thaw(self.hydrodynamics))
        if "file" not in section and section.get("panel_size") is None:
            from ..hydro.mesh import default_panel_size

            d = self.device
            try:
                section["panel_size"] = default_panel_size(d.floater, omega_max=section.get("omega_max"),
                                                           water_depth=d.water_depth, g=d.g)
            except InputError:
                section["panel_size"] = None
        return section

    @property
    def effective_seed(self) -> int | None:
        """Seed the wave record is drawn with (``None`` for calm, regular and measured waves)."""
        w = self.run_waves
        return int(w.seed) if isinstance(w, IrregularSea) else None

    def hydro_key(self) -> str:
        """Key of the hydrodynamic model: everything :func:`moorfat.inputs.config.hydro_for` depends on.

        Records with equal keys share one :class:`moorfat.hydro.radiation.HydroModel`
        (``cache_dir`` only says where the BEM cache lives and is left out).
        """
        d = self.device
        hydro = {k: v for k, v in self.hydro_section.items() if k != "cache_dir"}
        if "file" in hydro:  # coefficients from a BEM file: its content hash, not its path (moorfat.hydro.io)
            from ..hydro.io import model_key

            return json.dumps(model_key(hydro, rho=d.rho, g=d.g), sort_keys=True)
        payload = {
            "floater": d.floater.key(),
            "immersion": repr(float(d.equilibrium_immersion)),
            "water_depth": repr(float(d.water_depth)),
            "rho": repr(float(d.rho)),
            "g": repr(float(d.g)),
            "hydrodynamics": {k: repr(v) for k, v in sorted(hydro.items())},
        }
        return json.dumps(payload, sort_keys=True)

    def to_dict(self) -> dict[str, Any]:
        """Canonical plain-JSON form of every input the result depends on.

        Leaves out what does not change a number: ``label``, ``source``, the device's
        ``name`` and ``description``, and the BEM ``cache_dir``. A measured record's file
        and a BEM result file enter by the SHA-256 of their content, not their path.
        """
        device = {k: v for k, v in self.device.to_dict().items() if k not in ("name", "description")}
        waves = self.run_waves.to_section()
        if isinstance(self.waves, MeasuredRecord):
            waves["file"] = _file_hash(self.waves.file, self.source)
        fatigue = [{"component": _plain(asdict(comp)), "signal": signal} for comp, signal in self.fatigue]
        return _plain({
            "device": device,
            "waves": waves,
            "settings": asdict(self.settings),
            "hydrodynamics": _keyed_hydro({k: v for k, v in self.hydro_section.items() if k != "cache_dir"}),
            "fatigue": fatigue,
            "fatigue_options": {k: v for k, v in _thaw(self.fatigue_options).items() if v is not None},
            "peak_threshold": self.peak_threshold,
            "extremes": self.extremes,
            "low_tension_threshold": self.low_tension_threshold,
        })


def _hydro_defaults(section: Mapping[str, Any]) -> dict[str, Any]:
    """A ``[hydrodynamics]`` table with :data:`HYDRO_DEFAULTS` (a BEM file's table has none)."""
    return dict(section) if "file" in section else {**HYDRO_DEFAULTS, **section}


def _keyed_hydro(section: dict[str, Any]) -> dict[str, Any]:
    if "file" not in section:
        return section
    from ..hydro.io import keyed_section

    return keyed_section(section)


def _file_hash(path: str, source: str) -> str:
    from pathlib import Path

    p = Path(path)
    if not p.is_absolute() and source not in ("<config>", "<batch>", ""):
        p = Path(source).parent / p
    try:
        return "sha256:" + hashlib.sha256(p.read_bytes()).hexdigest()
    except OSError:
        return f"missing:{path}"


def _plain(value: Any) -> Any:
    """JSON-able copy: tuples -> lists, numpy scalars -> Python, keys sorted on dump."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        return value.item()
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return value


def record_key(spec: RecordSpec) -> str:
    """Key of a record: SHA-256 of its canonical JSON (:meth:`RecordSpec.to_dict`) and :data:`MODEL_VERSION`.

    Returns
    -------
    str
        64 hexadecimal characters.
    """
    text = json.dumps({"model_version": MODEL_VERSION, "record": spec.to_dict()}, sort_keys=True,
                      separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()
