"""One record: its typed inputs, their defaults (here and in the types they hold, once), its key.

A record is everything one time-domain run needs: the device (hardware) and the water it
stands in (:class:`moorfat.model.environment.Environment`, at the record's tide level), the
waves, the numerical settings, the BEM table, the seed and the assessment done on it in
the worker (fatigue components, peak thresholds). :class:`RecordSpec` is frozen and
picklable; its operating point (:func:`moorfat.model.statics.equilibrium`) is solved once.
:meth:`RecordSpec.to_dict` is its canonical plain-JSON form and :func:`record_key` the
SHA-256 of that JSON plus :data:`MODEL_VERSION`, so a key changes with every physical
input and with nothing else (not the package version, not the field order, not the label
or the file it came from).

Waves are typed (:class:`CalmWater`, :class:`RegularWave`, :class:`SeaState`,
:class:`MeasuredRecord`, from :mod:`moorfat.waves.specs`), the BEM table too
(:class:`moorfat.hydro.library.BemSettings` or :class:`~moorfat.hydro.library.BemFile`), and
the assessment (:class:`Assessment`); their dataclass defaults are the defaults of a
configuration's tables. Records are made from TOML by :mod:`moorfat.inputs.config`
(``config.load(path).spec``); this module reads no file but a measured record's.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, replace
from functools import cached_property
from typing import Any

from ..hydro.library import BemFile, BemSettings, model_key, resolved_section
from ..model.devices import Device
from ..errors import InputError
from ..output import plain_json
from ..model.environment import Environment
from ..model.statics import OperatingPoint, equilibrium
from ..waves.specs import PERIOD_KEYS, CalmWater, MeasuredRecord, RegularWave, SeaState, WaveSpec, waves_from_section
from .simulation import SimulationSettings

__all__ = ["MODEL_VERSION", "LINE_INTEGRATOR", "CalmWater", "RegularWave", "SeaState", "IrregularSea", "MeasuredRecord",
           "waves_from_section", "Assessment", "RecordSpec", "record_key", "HYDRO_DEFAULTS", "BemSettings", "BemFile"]

#: Version of the physical and numerical model a record's result depends on. Bump it
#: when a change of the simulator, the counting or the reducers changes any number of
#: an existing record, so stored results are recomputed instead of mixed with new ones.
#: 2: snatch turning points in the counted series, stops fixed in the power unit at tide.
#: 3: damper end stops with located crossings (no fixed 32x sub-step).
#: 4: energies and tension moments by RK4's stage quadrature; damper sub-step lambda h = 1/2.
#: 5: BEM coefficients with a reproducible finite-depth Green function (seeded Prony range).
MODEL_VERSION = 5

#: Version of the integration of an elastic tether's translator mode, in the key of the
#: records it concerns only (an elastic spring-line tether, see :func:`record_key`), so that
#: rigid-line and MoorDyn records keep their keys when it changes.
#: 1: ETD-RK4 on the stroke away from contacts, lambda h <= 0.75 (before: RK4, lambda h <= 1/4).
#: 2: ETD-RK4 on the tether's stretch, lambda h <= 3, 16 intervals per line period, at spring
#: and progressive stops too (their rate there); RK4 where the tension may fall below a
#: quarter of the pretension within a step; the dense output of the tension's extrema.
LINE_INTEGRATOR = 2

#: Defaults of a ``[hydrodynamics]`` table (the dataclass defaults of
#: :class:`moorfat.hydro.library.BemSettings`, shown as a table; the default ``panel_size``
#: depends on the device and the band, see :func:`moorfat.hydro.library.resolved_section`).
HYDRO_DEFAULTS = BemSettings().to_section()

#: The irregular sea's old name (one release): :class:`moorfat.waves.spectra.SeaState`.
IrregularSea = SeaState


@dataclass(frozen=True)
class Assessment:
    """What the worker reduces a record to, besides its summary.

    Parameters
    ----------
    fatigue : tuple of (moorfat.fatigue.curves.Component, str)
        Components assessed on each record, each with the tension signal that loads it
        (row columns ``fatigue.NAME.*``, see :func:`moorfat.sim.reducers.fatigue_columns`).
    n_ref : float or None
        DEL reference number of cycles [cycles] (``[fatigue] n_ref``; ``None``: record
        length x 1 Hz).
    del_m : float or None
        DEL slope [-] (``[fatigue] del_m``; ``None``: each curve's first slope).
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

    fatigue: tuple = ()
    n_ref: float | None = None
    del_m: float | None = None
    peak_threshold: float | None = None
    extremes: bool = False
    low_tension_threshold: float | None = None

    @property
    def options(self) -> dict[str, Any]:
        """``n_ref`` and ``del_m`` as the ``[fatigue]`` table gives them."""
        return {"n_ref": self.n_ref, "del_m": self.del_m}


@dataclass(frozen=True)
class RecordSpec:
    """Everything one record needs; frozen, hashable and picklable.

    Parameters
    ----------
    device : moorfat.model.devices.Device
        The hardware, described at its design point (the environment's mean level).
    environment : moorfat.model.environment.Environment
        The water, at the record's level (a tide case: :meth:`at_level`).
    waves : CalmWater, RegularWave, SeaState or MeasuredRecord
        The waves (vary them with :meth:`with_waves`).
    settings : moorfat.sim.simulation.SimulationSettings
        Duration [s], time step [s], ramp, output step ...
    bem : moorfat.hydro.library.BemSettings or BemFile
        The ``[hydrodynamics]`` table (default: moorfat's BEM with the default grid).
    seed : int or None
        Random seed of the wave phases; ``None`` keeps ``waves.seed``.
    assessment : Assessment
        Fatigue components and thresholds the worker reduces the record to.
    tide_pretension : float or None
        Explicit pretension at the record's level [N] (a tide case's, instead of the
        spring's ``F_p + K u``; :func:`moorfat.model.statics.equilibrium`).
    label : str
        Free text carried into the summary row (not part of the key).
    source : str
        The configuration file it came from: named in input-error messages; relative wave
        record files resolve against it (not part of the key).
    """

    device: Device
    environment: Environment
    waves: WaveSpec
    settings: SimulationSettings
    bem: BemSettings | BemFile = BemSettings()
    seed: int | None = None
    assessment: Assessment = Assessment()
    tide_pretension: float | None = None
    label: str = ""
    source: str = "<batch>"

    # ------------------------------------------------------------ constructors
    @classmethod
    def from_config(cls, cfg: Any, *, seed: int | None = None, label: str = "") -> "RecordSpec":
        """Spec of a validated :class:`moorfat.inputs.config.RunConfig` (``seed`` overrides ``waves.seed``)."""
        return replace(cfg.spec, seed=seed, label=label)

    @classmethod
    def from_file(cls, path: str | os.PathLike, overrides: list[str] | None = None, *, seed: int | None = None,
                  label: str = "") -> "RecordSpec":
        """Spec of a TOML configuration file with ``--set``-style overrides (validated now).

        Shorthand of ``moorfat.inputs.config.load(path, overrides).spec`` kept for one
        release; the record chain itself never reads files (the configuration layer is
        imported here, by name, only when this is called).
        """
        config = importlib.import_module("moorfat.inputs.config")
        return cls.from_config(config.load(path, overrides), seed=seed, label=label)

    @classmethod
    def from_data(cls, data: dict, *, seed: int | None = None, label: str = "", source: str = "<batch>"
                  ) -> "RecordSpec":
        """Spec of configuration data (the parsed TOML as a dict), validated now (see :meth:`from_file`)."""
        config = importlib.import_module("moorfat.inputs.config")
        return cls.from_config(config.validate(data, source=source), seed=seed, label=label)

    # ------------------------------------------------------------ variations
    def with_device(self, **changes: Any) -> "RecordSpec":
        """Copy with device fields replaced (e.g. ``pto_damping=1.25e5`` [N s/m])."""
        return replace(self, device=self.device.with_(**changes))

    def with_environment(self, **changes: Any) -> "RecordSpec":
        """Copy with environment fields replaced (e.g. ``water_depth=70.0`` [m])."""
        return replace(self, environment=replace(self.environment, **changes))

    def at_level(self, level: float, *, pretension: float | None = None) -> "RecordSpec":
        """The same record at another water level [m] (a tide case), with its explicit pretension [N] if any."""
        return replace(self, environment=self.environment.at_level(level),
                       tide_pretension=None if pretension is None else float(pretension))

    def with_waves(self, **changes: Any) -> "RecordSpec":
        """Copy with wave fields replaced (e.g. ``hs=3.0`` [m], ``tp=9.0`` [s]).

        Giving one of ``tp``, ``te``, ``t02``, ``t01`` clears the other periods; giving
        ``kind`` starts from that kind's defaults.
        """
        if "kind" in changes:
            section = dict(changes)
        else:
            section = self.waves.to_section()
            if set(PERIOD_KEYS) & set(changes):
                for key in PERIOD_KEYS:
                    section.pop(key, None)
            section.update(changes)
        return replace(self, waves=waves_from_section(section, source=self.source))

    def with_settings(self, **changes: Any) -> "RecordSpec":
        """Copy with simulation settings replaced (e.g. ``duration=600.0`` [s])."""
        return replace(self, settings=replace(self.settings, **changes))

    def with_seed(self, seed: int | None) -> "RecordSpec":
        """Copy with the wave seed set."""
        return replace(self, seed=seed)

    def with_assessment(self, **changes: Any) -> "RecordSpec":
        """Copy with assessment fields replaced (e.g. ``peak_threshold=1e6`` [N], ``extremes=True``)."""
        return replace(self, assessment=replace(self.assessment, **changes))

    def with_fatigue(self, components: Sequence[tuple[Any, str]] = (), **options: Any) -> "RecordSpec":
        """Copy with the fatigue components and ``n_ref`` [cycles], ``del_m`` replaced; ``()``: none."""
        return self.with_assessment(fatigue=tuple(components), n_ref=options.get("n_ref"),
                                    del_m=options.get("del_m"))

    # ------------------------------------------------------------ views
    @cached_property
    def operating_point(self) -> OperatingPoint:
        """The device's static state in the record's water (solved once per spec).

        In survival mode (:attr:`in_survival`) the device is its survival setting
        (:meth:`moorfat.model.devices.Device.in_survival`): the record runs it, and its key
        holds it.
        """
        device = self.device.in_survival() if self.in_survival else self.device
        return equilibrium(device, self.environment, pretension=self.tide_pretension)

    @property
    def in_survival(self) -> bool:
        """An irregular sea above the device's operating limit ``survival_hm0`` [m]: survival mode
        (regular waves, calm water and measured records never switch)."""
        return isinstance(self.waves, SeaState) and self.device.survives(self.waves.hs)

    @property
    def run_waves(self) -> WaveSpec:
        """The waves as run (``seed`` applied to an irregular sea)."""
        if self.seed is not None and isinstance(self.waves, SeaState):
            return replace(self.waves, seed=int(self.seed))
        return self.waves

    @property
    def waves_section(self) -> dict[str, Any]:
        """The ``[waves]`` table as run (defaults written out, ``seed`` applied)."""
        return self.run_waves.to_section()

    @property
    def hydro_section(self) -> dict[str, Any]:
        """The ``[hydrodynamics]`` table as the model is made (:func:`moorfat.hydro.library.resolved_section`)."""
        return resolved_section(self.operating_point, self.bem)

    @property
    def effective_seed(self) -> int | None:
        """Seed the wave record is drawn with (``None`` for calm, regular and measured waves)."""
        w = self.run_waves
        return int(w.seed) if isinstance(w, SeaState) else None

    # the assessment under its fields' names (one release)
    @property
    def fatigue(self) -> tuple:
        """``assessment.fatigue``."""
        return self.assessment.fatigue

    @property
    def fatigue_options(self) -> dict[str, Any]:
        """``n_ref`` and ``del_m`` of the assessment."""
        return self.assessment.options

    @property
    def peak_threshold(self) -> float | None:
        """``assessment.peak_threshold`` [N]."""
        return self.assessment.peak_threshold

    @property
    def extremes(self) -> bool:
        """``assessment.extremes``."""
        return self.assessment.extremes

    @property
    def low_tension_threshold(self) -> float | None:
        """``assessment.low_tension_threshold`` [N]."""
        return self.assessment.low_tension_threshold

    def hydro_key(self) -> str:
        """Key of the hydrodynamic model (:func:`moorfat.hydro.library.model_key`).

        Records with equal keys share one :class:`moorfat.hydro.radiation.HydroModel`.
        """
        return model_key(self.operating_point, self.bem)

    def to_dict(self) -> dict[str, Any]:
        """Canonical plain-JSON form of every input the result depends on.

        The device enters as seen at its operating point
        (:meth:`moorfat.model.statics.OperatingPoint.device_dict`: the water depth at the
        level, rho, g, the point's mass, immersion and pretension), so the water and the
        statics are in the key without a separate table. Leaves out what does not change a
        number: ``label``, ``source``, the device's ``name`` and ``description``, and the
        BEM ``cache_dir``. A measured record's file and a BEM result file enter by the
        SHA-256 of their content, not their path.
        """
        device = {k: v for k, v in self.operating_point.device_dict().items() if k not in ("name", "description")}
        waves = self.run_waves.to_section()
        if isinstance(self.waves, MeasuredRecord):
            waves["file"] = _file_hash(self.waves.file, self.source)
        a = self.assessment
        fatigue = [{"component": _plain(asdict(comp)), "signal": signal} for comp, signal in a.fatigue]
        return _plain({
            "device": device,
            "waves": waves,
            "settings": asdict(self.settings),
            "hydrodynamics": _keyed_hydro({k: v for k, v in self.hydro_section.items() if k != "cache_dir"}),
            "fatigue": fatigue,
            "fatigue_options": {k: v for k, v in a.options.items() if v is not None},
            "peak_threshold": a.peak_threshold,
            "extremes": a.extremes,
            "low_tension_threshold": a.low_tension_threshold,
        })


def _keyed_hydro(section: dict[str, Any]) -> dict[str, Any]:
    if "file" not in section:
        return section
    from ..hydro.io import keyed_section

    return keyed_section(section)


def _file_hash(path: str, source: str) -> str:
    from ..waves.specs import record_path

    try:
        return "sha256:" + hashlib.sha256(record_path(path, source).read_bytes()).hexdigest()
    except OSError:
        return f"missing:{path}"


def _plain(value: Any) -> Any:
    """JSON-able copy for the key: tuples -> lists, numpy scalars -> Python, NaN -> ``"nan"``
    (the ``"text"`` rule of :func:`moorfat.output.plain_json`; keys sorted on dump)."""
    return plain_json(value, nonfinite="text")


def record_key(spec: RecordSpec) -> str:
    """Key of a record: SHA-256 of its canonical JSON (:meth:`RecordSpec.to_dict`) and :data:`MODEL_VERSION`
    (and :data:`LINE_INTEGRATOR` for a record with an elastic spring-line tether).

    Returns
    -------
    str
        64 hexadecimal characters.
    """
    doc: dict[str, Any] = {"model_version": MODEL_VERSION, "record": spec.to_dict()}
    if spec.device.tether_ea is not None and spec.device.tether_model != "moordyn":
        doc["line_integrator"] = LINE_INTEGRATOR  # an elastic spring line: its integrator's version
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


# the section helpers under their old names (one release)
def _thaw(items: Any) -> dict[str, Any]:
    """A frozen ``((key, value), ...)`` table (or a dict) as a dict."""
    if isinstance(items, Mapping):
        return dict(items)
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in items}

