"""Resource budget of a run, estimated from its inputs without building anything.

Before a record is simulated its time steps, wave components, output samples and peak
memory follow from the settings alone (:func:`estimate_record`), and the BEM mesh size
and solver memory from the hull and the panel size (:func:`estimate_bem`; the default panel
size by :func:`moorfat.hydro.mesh.default_panel_size`, the rule the BEM itself uses). A run whose
estimate exceeds the memory this machine has available, or a user's limit
(``--max-memory``), is refused with one line naming the key to change
(:func:`check_budget`), instead of swapping, being killed by the OS, or running for days.

The per-step figures were measured with ``tracemalloc`` on the bundled examples
(simulation, summary, fatigue and NetCDF writing, 1e4 to 8e5 steps): about 200 bytes
per time step and 100 per output sample; the constants below round them up, so the
estimate is an upper bound (about 1.5 x the measured peak for long records).
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..constants import G
from ..errors import Problem

#: Bytes per RK4 time step: half-step excitation (2 x 2 x 8), synthesis spectrum and
#: inverse FFT (3 columns, complex then real, about 150), ramp and free surface.
BYTES_PER_STEP = 220
#: Bytes per stored output sample: 8 output columns, the dataset, the rainflow count.
BYTES_PER_OUTPUT = 120
#: Bytes per harmonic wave component (frequency, amplitude, phase, complex transfer).
BYTES_PER_COMPONENT = 256
#: Fixed bytes of one record (hydrostatic table, event table, small arrays).
BYTES_FIXED = 8 * 2**20
#: Frequency step of the excitation impulse response of a measured record [rad/s]
#: (:func:`moorfat.sim.simulation.record_excitation`) and its lag horizon [s].
RECORD_IRF_STEP = 0.002
RECORD_IRF_HORIZON = 60.0
#: Wall time of one RK4 step of the compiled loop [s] (``moorfat bench``: 60 000 x real
#: time at dt = 0.1 s); only used to tell the user how long a run would take.
SECONDS_PER_STEP = 2.0e-6
#: Fraction of the available memory a run may plan to use.
MEMORY_HEADROOM = 0.8
#: Bytes per BEM panel pair: capytaine's dense influence matrices (S and K, complex) and
#: the LU factors: 3 x 16 bytes, rounded up.
BEM_BYTES_PER_PANEL_PAIR = 64

_UNITS = {"": 1, "B": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


@dataclass(frozen=True)
class RecordEstimate:
    """Size of one time-domain record, from its settings.

    Attributes
    ----------
    n_steps : int
        RK4 time steps.
    n_output : int
        Stored samples of each output variable.
    n_wave_components : int
        Harmonic components synthesised (irregular waves; 1 regular, 0 otherwise).
    duration, dt : float
        The record's duration and time step [s].
    bytes : int
        Upper bound of the memory the record holds at once [bytes].
    seconds : float
        Rough wall time of the time loop on one core [s].
    """

    n_steps: int
    n_output: int
    n_wave_components: int
    bytes: int
    seconds: float
    duration: float = 0.0
    dt: float = 0.0


@dataclass(frozen=True)
class BemEstimate:
    """Size of the BEM problem of a hull.

    Attributes
    ----------
    n_panels : int
        Upper bound of the panels of the hull and lid mesh.
    n_omega : int
        Frequencies solved.
    bytes : int
        Memory of the dense solver matrices [bytes].
    """

    n_panels: int
    n_omega: int
    bytes: int


def format_bytes(n: float) -> str:
    """``n`` bytes as a short human string (``"1.5 GB"``; powers of 1024)."""
    if not math.isfinite(n):
        return "an unbounded amount"
    for unit, scale in (("TB", 2**40), ("GB", 2**30), ("MB", 2**20), ("kB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{int(n)} B"


def parse_size(text: Any, *, key: str = "--max-memory", source: str | None = None) -> int:
    """A memory size such as ``"2G"``, ``"512M"``, ``"1.5e9"`` (bytes) as bytes.

    Suffixes ``K``, ``M``, ``G``, ``T`` (optionally followed by ``B`` or ``iB``) are
    powers of 1024.

    Raises
    ------
    moorfat.errors.InputError
        For anything but a positive finite size.
    """
    from ..errors import InputError

    m = re.fullmatch(r"\s*([0-9.eE+-]+)\s*([KMGT]?)(i?B)?\s*", str(text), flags=re.IGNORECASE)
    value = math.nan
    if m:
        try:
            value = float(m.group(1)) * _UNITS[m.group(2).upper()]
        except ValueError:
            value = math.nan
    if not (math.isfinite(value) and value >= 1):
        raise InputError("must be a memory size such as 2G, 512M or a number of bytes", source=source, key=key,
                         value=text, rule="type")
    return int(value)


def available_memory() -> int | None:
    """Memory this process can still take [bytes], or ``None`` where unknown.

    ``MemAvailable`` of ``/proc/meminfo``, lowered to the room left under a cgroup
    (container) limit where one is set.
    """
    avail = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                avail = int(line.split()[1]) * 1024
                break
    except (OSError, ValueError, IndexError):
        avail = None
    if avail is None:
        try:
            avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        except (ValueError, OSError, AttributeError):
            avail = None
    try:
        limit = Path("/sys/fs/cgroup/memory.max").read_text().strip()
        if limit != "max":
            used = int(Path("/sys/fs/cgroup/memory.current").read_text().strip())
            room = int(limit) - used
            avail = room if avail is None else min(avail, room)
    except (OSError, ValueError):
        pass
    return avail


#: Counts above this are treated as this (a run that large is refused anyway).
_MAX_COUNT = 10**18


def _count(ratio: float, rounding=round) -> int:
    """``rounding(ratio)`` as an int, capped at :data:`_MAX_COUNT` (inf and overflow too)."""
    return int(rounding(ratio)) if ratio < _MAX_COUNT else _MAX_COUNT


def estimate_record(settings: Any, waves: Any, *, hydro_omega_max: float = 3.0,
                    record_samples: int = 0) -> RecordEstimate:
    """Steps, samples, wave components and peak memory of one record, building nothing.

    Parameters
    ----------
    settings : moorfat.sim.simulation.SimulationSettings
        Duration [s], time step [s], output step [s].
    waves : moorfat.waves.specs.WaveSpec
        The record's waves (``kind``; the synthesis band ``omega_min``, ``omega_max``
        [rad/s] of an irregular sea).
    hydro_omega_max : float
        Highest BEM frequency [rad/s] (sets the impulse response of a measured record).
    record_samples : int
        Samples of a measured record (``kind = "record"``), 0 otherwise.

    Returns
    -------
    RecordEstimate
    """
    duration, dt = float(settings.duration), float(settings.dt)
    n_steps = _count(duration / dt)
    out_every = max(1, _count((settings.output_step or dt) / dt))
    n_output = n_steps // out_every + 1
    kind = waves.kind
    n_comp = 0
    if kind == "regular":
        n_comp = 1
    elif kind == "irregular":
        d_omega = 2 * math.pi / (n_steps * dt)
        w_min, w_max = float(waves.omega_min), float(waves.omega_max)
        n_comp = max(0, _count(w_max / d_omega, rounding=math.floor) - max(1, _count(w_min / d_omega, rounding=math.ceil)) + 1)
    total = BYTES_PER_STEP * n_steps + BYTES_PER_OUTPUT * n_output + BYTES_PER_COMPONENT * n_comp + BYTES_FIXED
    if kind == "record":
        # excitation impulse response: lags x fine frequencies, a few temporaries of each
        n_tau = 2 * int(round(RECORD_IRF_HORIZON / (0.5 * dt))) + 1
        n_w = int(hydro_omega_max / RECORD_IRF_STEP) + 1
        total += 5 * 8 * n_tau * n_w + 200 * n_steps + 64 * int(record_samples)
    return RecordEstimate(n_steps=n_steps, n_output=n_output, n_wave_components=n_comp, bytes=int(total),
                          seconds=SECONDS_PER_STEP * n_steps, duration=duration, dt=dt)


def estimate_bem(floater: Any, *, panel_size: float | None, n_omega: int, lid: bool = True,
                 immersion: float | None = None, omega_max: float | None = None, water_depth: float = math.inf,
                 g: float = G) -> BemEstimate:
    """Upper bound of the panels and solver memory of a hull's BEM problem.

    The mesh of :func:`moorfat.hydro.bem.build_mesh` revolves the meridian, panelled
    twice finer than ``panel_size``, in ``2 pi r_max / panel_size`` sectors, and adds a
    lid; the meridian points below the water line (``immersion`` [m] of the floater
    centre; all of it if ``None``) are counted whole, so this is an upper bound (the
    half-immersed 7.5 m sphere: 1 680 estimated, 1 176 meshed; the cylinder of
    ``cylinder-endstops.toml``: 1 386 estimated, 1 218 meshed).

    Parameters
    ----------
    floater : moorfat.model.geometry.Floater
        Hull shape.
    panel_size : float or None
        Target panel size [m]; ``None``: the default mesh's,
        :func:`moorfat.hydro.mesh.default_panel_size` of ``omega_max``, ``water_depth``
        and ``g`` (the same function the BEM calls).
    n_omega : int
        Frequencies solved.
    lid : bool
        Count the waterplane lid.
    immersion : float, optional
        Depth of the floater centre [m].
    omega_max : float, optional
        Highest BEM frequency [rad/s]; required when ``panel_size`` is None.
    water_depth : float
        Water depth [m] (``math.inf``: deep water).
    g : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    BemEstimate
    """
    from ..hydro.mesh import MERIDIAN_REFINEMENT, default_panel_size

    if panel_size is None:
        ds = default_panel_size(floater, omega_max=omega_max, water_depth=water_depth, g=g)
    else:
        ds = float(panel_size)
    r_max = float(floater.max_radius)
    pts = [tuple(p) for p in floater.meridian(n_arc=64)]
    if immersion is not None:  # the wetted part of the meridian (body frame: z < immersion)
        pts = [p for p in pts if p[1] <= immersion + 1e-9] or pts[:2]
    length = float(sum(math.dist(a, b) for a, b in zip(pts[:-1], pts[1:])))
    n_theta = max(8.0, math.ceil(2 * math.pi * r_max / ds))
    n_merid = math.ceil(1.5 * length * MERIDIAN_REFINEMENT / ds) + 1  # + 50 %: each corner starts a new piece
    n_lid = math.ceil(r_max / ds) + 1 if lid else 0
    n_panels = n_theta * (n_merid + n_lid)
    return BemEstimate(n_panels=int(n_panels), n_omega=int(n_omega),
                       bytes=int(BEM_BYTES_PER_PANEL_PAIR * n_panels**2))


def memory_limit(max_memory: int | None = None) -> tuple[int | None, str]:
    """The memory a run may plan for [bytes] and a phrase saying where it comes from."""
    avail = available_memory()
    machine = None if avail is None else int(MEMORY_HEADROOM * avail)
    if max_memory is not None and (machine is None or max_memory <= machine):
        return int(max_memory), f"the --max-memory limit of {format_bytes(max_memory)}"
    if machine is None:
        return None, "no known limit"
    return machine, f"the {format_bytes(machine)} this machine can give ({MEMORY_HEADROOM:.0%} of the available)"


def estimate_run(spec: Any, *, record: Any = None) -> tuple[RecordEstimate, BemEstimate]:
    """Estimates of one record and of its BEM problem (see :mod:`moorfat.inputs.budget`).

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
    record : moorfat.waves.WaveRecord, optional
        A measured record already read (its samples enter the estimate).
    """
    from ..hydro.library import BemFile

    bem = spec.bem
    rec = estimate_record(spec.settings, spec.run_waves, hydro_omega_max=float(bem.omega_max),
                                 record_samples=0 if record is None else len(record.eta))
    if isinstance(bem, BemFile):  # coefficients read from a BEM result, no solve: the memory of its files
        from ..hydro.io import file_set

        size = sum(f.stat().st_size for _, f in file_set(bem.file, bem.format))
        return rec, BemEstimate(n_panels=0, n_omega=int(bem.n_omega or 0), bytes=int(size))
    point = spec.operating_point
    est = estimate_bem(point.device.floater, panel_size=bem.panel_size, n_omega=int(bem.n_omega),
                              lid=bool(bem.lid), immersion=float(point.immersion), omega_max=float(bem.omega_max),
                              water_depth=float(point.water_depth), g=float(point.g))
    return rec, est


def check_budget(record: RecordEstimate | None, bem: BemEstimate | None = None, *,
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
    limit, where = memory_limit(max_memory)
    out = []
    if limit is None:
        return out
    if record is not None:
        need = record.bytes * max(1, int(workers))
        if need > limit:
            per = f" ({workers} workers at once)" if workers > 1 else ""
            steps = f"{record.n_steps:.3g}" if record.n_steps < _MAX_COUNT else "over 1e18"
            # name the one of the two furthest from its usual value (1800 s, 0.1 s)
            long = math.log(max(record.duration, 1e-300) / 1800.0) >= math.log(0.1 / max(record.dt, 1e-300))
            key, value = ("simulation.duration", record.duration) if long else ("simulation.dt", record.dt)
            out.append(Problem(
                f"the record needs about {format_bytes(need)}{per} ({steps} steps of {record.dt:g} s"
                f"{f', {record.n_wave_components:.3g} wave components' if record.n_wave_components > 1 else ''}"
                f", about {_duration_text(record.seconds)} of computing), more than {where}; shorten "
                f"simulation.duration or lengthen simulation.dt", key, value, "memory-budget", source))
    if bem is not None and bem.bytes > limit:
        out.append(Problem(
            f"the BEM mesh would have up to {bem.n_panels:.3g} panels needing about {format_bytes(bem.bytes)}, "
            f"more than {where}; raise hydrodynamics.panel_size (the default has six panels per wavelength at "
            f"hydrodynamics.omega_max), lower hydrodynamics.omega_max or check device.radius", "hydrodynamics.panel_size",
            None, "memory-budget", source))
    return out


def _duration_text(seconds: float) -> str:
    for unit, scale in (("years", 3.15576e7), ("days", 86400.0), ("hours", 3600.0), ("minutes", 60.0)):
        if seconds >= 2 * scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.3g} s"
