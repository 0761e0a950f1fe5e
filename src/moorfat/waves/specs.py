"""The typed waves of a record, and their wave components.

A record's waves are one of :class:`CalmWater`, :class:`RegularWave`,
:class:`moorfat.waves.spectra.SeaState` (an irregular sea) or :class:`MeasuredRecord`; their
dataclass defaults are the defaults of a configuration's ``[waves]`` table, read nowhere
else. :func:`wave_components` turns them into what the simulator is forced with (wave
components on the record's FFT grid, or the measured free surface): the one synthesis
of a record's waves, for ``moorfat simulate``, the batch API and the study workers alike.
:func:`waves_from_section` makes them from a plain ``[waves]`` table.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path
from typing import Any

from ..errors import InputError
from .spectra import SeaState
from .synthesis import WaveComponents, WaveRecord

__all__ = ["CalmWater", "RegularWave", "SeaState", "MeasuredRecord", "WaveSpec", "WAVE_KINDS", "PERIOD_KEYS",
           "waves_from_section", "wave_components", "record_path"]

#: The periods of which an irregular sea gives exactly one [s].
PERIOD_KEYS = ("tp", "te", "t02", "t01")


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


WaveSpec = CalmWater | RegularWave | SeaState | MeasuredRecord
_WAVE_TYPES = {"calm": CalmWater, "regular": RegularWave, "irregular": SeaState, "record": MeasuredRecord}
#: ``waves.kind`` values.
WAVE_KINDS = tuple(_WAVE_TYPES)
#: Keys of a ``[waves]`` table per kind (a sea state's provenance fields are not table keys).
_TABLE_KEYS = {kind: tuple(f.name for f in fields(cls) if f.init and f.name not in ("tp_method", "te_target",
                                                                                     "normalisation"))
               for kind, cls in _WAVE_TYPES.items()}
_FLOATS = {"amplitude", "period", "phase", "hs", "tp", "te", "t02", "t01", "gamma", "omega_min", "omega_max"}


def waves_from_section(section: Mapping[str, Any], *, source: str | None = None) -> WaveSpec:
    """Typed waves of a ``[waves]`` table (value types already checked by the schema).

    Numbers become floats and the seed an integer, so a table and its typed waves give
    the same record key.

    Raises
    ------
    InputError
        Unknown kind, a key that does not belong to the kind, a missing required key, or
        not exactly one period of an irregular sea.
    """
    from ..errors import suggest

    section = dict(section)
    kind = section.pop("kind", None)
    cls = _WAVE_TYPES.get(kind)
    if cls is None:
        raise InputError(f"allowed: {', '.join(_WAVE_TYPES)}{suggest(kind, _WAVE_TYPES)}", source=source,
                         key="waves.kind", value=kind, rule="choice")
    allowed = _TABLE_KEYS[kind]
    for key in section:
        if key not in allowed:
            raise InputError(f"not a key of {kind} waves; allowed: {', '.join(sorted(allowed)) or 'none'}",
                             source=source, key=f"waves.{key}", value=section[key], rule="unknown-key")
    for f in fields(cls):
        if f.init and f.name not in section and f.default is MISSING:
            raise InputError(f"required for {kind} waves", source=source, key=f"waves.{f.name}", rule="missing")
    if kind == "irregular":
        given = [p for p in PERIOD_KEYS if section.get(p) is not None]
        if len(given) != 1:
            raise InputError("give exactly one of tp, te, t02, t01 for irregular waves", source=source, key="waves",
                             value=given or None, rule="missing" if not given else "exclusive")
        if "seed" in section:
            section["seed"] = int(section["seed"])
    section = {k: (float(v) if k in _FLOATS and v is not None else v) for k, v in section.items()}
    return cls(**section)


def record_path(file: str, source: str | None) -> Path:
    """Path of a measured record's ``file``, a relative one resolved against the configuration file."""
    path = Path(str(file))
    if not path.is_absolute() and source not in (None, "", "<config>", "<batch>"):
        path = Path(source).parent / path
    return path


def wave_components(waves: WaveSpec, *, duration: float, source: str | None = None
                    ) -> WaveComponents | WaveRecord | None:
    """What a record is forced with: wave components, a measured record, or ``None`` (calm).

    Parameters
    ----------
    waves : CalmWater, RegularWave, SeaState or MeasuredRecord
        The record's waves as run (a sea state with the record's seed).
    duration : float
        Repeat period of an irregular record [s] (``n_steps * dt``: the FFT grid
        ``d_omega = 2 pi / duration``).
    source : str, optional
        The configuration file a measured record's relative path is resolved against.

    Returns
    -------
    WaveComponents, WaveRecord or None
    """
    from .synthesis import irregular_wave, read_wave_record, regular_wave

    if isinstance(waves, CalmWater):
        return None
    if isinstance(waves, RegularWave):
        return regular_wave(amplitude=waves.amplitude, period=waves.period, phase=waves.phase)
    if isinstance(waves, SeaState):
        return irregular_wave(waves.density, duration=duration, seed=int(waves.seed),
                              omega_min=float(waves.omega_min), omega_max=float(waves.omega_max),
                              random_amplitudes=bool(waves.random_amplitudes))
    if isinstance(waves, MeasuredRecord):
        return read_wave_record(record_path(waves.file, source))
    raise TypeError(f"not a wave spec: {type(waves).__name__}")
