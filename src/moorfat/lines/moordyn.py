"""The tether as a MoorDyn line: its description, statics and one MoorDyn system of it.

MoorDyn [1]_ (the ``moordyn`` package, optional extra ``moorfat[moordyn]``) models a line
as ``N`` segments between ``N + 1`` lumped-mass nodes: axial stiffness ``EA``, internal
(strain-rate) damping ``BA``, node masses with added mass, weight in water and Morison
drag (model.md 5b). This module holds the line alone:

* :class:`MoorDynLine`, the frozen description of the line MoorDyn is given;
* :func:`line_statics`, the closed-form static state of a vertical line under its top
  tension and its weight in water (the unstretched length that puts the static tension
  at the fairlead at the pretension ``F_p``), and :func:`travel_time`, the axial wave
  travel time ``L / sqrt(EA / w)``;
* :class:`LineModel`, one MoorDyn system (its v2 input file written to a temporary
  folder, ``Create``/``Init``/``Step``/``Close`` of the ``moordyn`` package) with the
  two ends as coupled points that a driver moves.

:mod:`moorfat.sim.moordyn` couples it to moorfat's floater and power unit.

References
----------
.. [1] Hall, M. and Goupee, A. (2015). Validation of a lumped-mass mooring line model
   with DeepCwind semisubmersible model test data. Ocean Engineering 104, 590-603.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import tempfile
from dataclasses import dataclass

import numpy as np

from ..constants import G, RHO
from ..errors import InputError, SimulationError

logger = logging.getLogger(__name__)

__all__ = ["MoorDynLine", "LineModel", "line_statics", "travel_time", "moordyn_available", "moordyn_line"]


def moordyn_available() -> bool:
    """Whether the optional ``moordyn`` package (``pip install moorfat[moordyn]``) imports."""
    try:
        import moordyn  # noqa: F401
    except ImportError:
        return False
    return True


@dataclass(frozen=True)
class MoorDynLine:
    """The tether as MoorDyn sees it: one uniform line type.

    Parameters
    ----------
    ea : float
        Axial stiffness ``EA`` [N].
    mass_per_length : float
        Mass per unit length in air ``w`` [kg/m].
    diameter : float
        Volume-equivalent (hydrodynamic) diameter [m]: buoyancy ``rho pi d^2 / 4`` per
        metre, the drag areas and the added mass use it (MoorDyn's ``Diam``).
    cd_normal, cd_axial : float
        Transverse drag coefficient (frontal area ``d l``) and tangential drag coefficient
        (surface area ``pi d l``) [-] (MoorDyn's ``Cd``, ``CdAx``).
    ca_normal, ca_axial : float
        Transverse and tangential added-mass coefficients [-] (``Ca``, ``CaAx``).
    n_segments : int
        Number of segments ``N`` [-].
    damping_ratio : float or None
        Internal damping as a fraction of the critical damping of one segment's axial
        mode [-] (MoorDyn's negative ``BA``: ``BA = zeta (L / N) sqrt(EA w)``); used when
        ``internal_damping`` is None.
    internal_damping : float or None
        Internal damping coefficient ``BA`` [N s] (strain-rate coefficient).
    water_depth, rho, g : float or None
        Seabed depth [m], water density [kg/m^3], gravity [m/s^2]; ``None`` = the
        device's (a coupled run) or moorfat's constants and 10 m below the line's lower
        end (a line alone, :class:`LineModel`).
    """

    ea: float
    mass_per_length: float
    diameter: float
    cd_normal: float
    ca_normal: float
    cd_axial: float
    ca_axial: float
    n_segments: int = 20
    damping_ratio: float | None = 1.0
    internal_damping: float | None = None
    water_depth: float | None = None
    rho: float | None = None
    g: float | None = None

    def __post_init__(self) -> None:
        for key in ("ea", "mass_per_length", "diameter"):
            _positive(getattr(self, key), f"line.{key}")
        for key in ("cd_normal", "ca_normal", "cd_axial", "ca_axial"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise InputError("must be a finite coefficient >= 0", key=f"line.{key}", value=value, rule="range")
        if not (isinstance(self.n_segments, int) and 2 <= self.n_segments <= 1000):
            raise InputError("must be an integer from 2 to 1000", key="line.n_segments", value=self.n_segments,
                             rule="range")
        if self.internal_damping is None:
            if self.damping_ratio is None or not (math.isfinite(self.damping_ratio) and self.damping_ratio >= 0):
                raise InputError("give damping_ratio >= 0 or internal_damping >= 0 [N s]", key="line.damping_ratio",
                                 value=self.damping_ratio, rule="range")
        elif not (math.isfinite(self.internal_damping) and self.internal_damping >= 0):
            raise InputError("must be >= 0 [N s]", key="line.internal_damping", value=self.internal_damping,
                             rule="range")
        for key in ("water_depth", "rho", "g"):
            if getattr(self, key) is not None:
                _positive(getattr(self, key), f"line.{key}")

    @property
    def area(self) -> float:
        """Displacing cross-section ``pi d^2 / 4`` [m^2]."""
        return math.pi * self.diameter ** 2 / 4.0

    def submerged_weight(self, *, rho: float = RHO, g: float = G) -> float:
        """Weight in water per unit length ``g (w - rho A)`` [N/m] (negative: buoyant)."""
        return g * (self.mass_per_length - rho * self.area)

    def axial_mass(self, *, rho: float = RHO) -> float:
        """Mass per length of axial motion, ``w + rho A Ca_axial`` [kg/m]."""
        return self.mass_per_length + rho * self.area * self.ca_axial

    def wave_speed(self, *, rho: float = RHO) -> float:
        """Axial (longitudinal) wave speed ``sqrt(EA / (w + rho A Ca_axial))`` [m/s]."""
        return math.sqrt(self.ea / self.axial_mass(rho=rho))


def moordyn_line(line, *, ea: float | None = None, n_segments: int = 20) -> MoorDynLine:
    """The MoorDyn line of a described line (:class:`moorfat.lines.materials.LineType`).

    Mass per length, volume-equivalent diameter and the drag and added-mass coefficients
    of the description (the cited line-materials data); ``ea`` the axial stiffness the
    spring line uses (default the line's static EA), so both tether models see one line.

    Parameters
    ----------
    line : moorfat.lines.materials.LineType
    ea : float, optional
        Axial stiffness [N].
    n_segments : int
        Segments [-].

    Returns
    -------
    MoorDynLine

    Raises
    ------
    InputError
        The description has no drag or added-mass coefficient (a ``"user"`` line).
    """
    coefficients = {}
    for mine, theirs in (("cd_normal", "drag_coefficient"), ("cd_axial", "axial_drag_coefficient"),
                         ("ca_normal", "added_mass_coefficient"), ("ca_axial", "axial_added_mass_coefficient")):
        value = getattr(line, theirs)
        if value is None:
            raise InputError(f"the {line.material} line has no {theirs} in the data: the MoorDyn tether needs it",
                             key="device.tether_material", value=line.material, rule="moordyn-line")
        coefficients[mine] = float(value)
    return MoorDynLine(ea=float(line.ea if ea is None else ea), mass_per_length=float(line.mass),
                       diameter=float(line.hydrodynamic_diameter), n_segments=int(n_segments), **coefficients)


def _positive(value, key: str) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise InputError("must be a positive finite number", key=key, value=value, rule="range")


def line_statics(line: MoorDynLine, *, span: float, top_tension: float, rho: float = RHO, g: float = G) -> dict:
    """Static state of a vertical line of chord ``span`` holding ``top_tension`` at its top.

    The tension grows linearly up the line by the weight in water ``w_s`` per unstretched
    metre: ``T(s0) = T_b + w_s s0``, ``T_b = T_top - w_s L0``; the chord is
    ``span = L0 + (T_top L0 - w_s L0^2 / 2) / EA``, solved for the unstretched length
    ``L0`` (MoorDyn's discrete line has the same chord: its segment tensions are the
    continuous tension at the segment midpoints).

    Parameters
    ----------
    line : MoorDynLine
    span : float
        Distance between the ends [m].
    top_tension : float
        Tension at the top end ``T_top`` [N] (the pretension ``F_p`` at the fairlead).
    rho, g : float
        [kg/m^3], [m/s^2].

    Returns
    -------
    dict
        ``unstretched_length`` ``L0`` [m], ``elongation`` ``span - L0`` [m],
        ``bottom_tension`` ``T_b`` [N], ``weight_in_water`` ``w_s L0`` [N].
    """
    ws = line.submerged_weight(rho=rho, g=g)
    ea = line.ea
    a, b = -ws / (2.0 * ea), 1.0 + top_tension / ea
    disc = b * b + 4.0 * a * span
    l0 = 2.0 * span / (b + math.sqrt(disc)) if disc >= 0.0 else -1.0  # root of a L0^2 + b L0 = span
    bottom = top_tension - ws * l0
    if not (l0 > 0 and bottom > 0):
        raise InputError(f"the line cannot hang taut: its weight in water {ws * span:.6g} N over the span is not "
                         "below the top tension", key="line.mass_per_length", value=line.mass_per_length,
                         rule="line-taut")
    return {"unstretched_length": l0, "elongation": span - l0, "bottom_tension": bottom, "weight_in_water": ws * l0}


def travel_time(line: MoorDynLine, length: float, *, rho: float = RHO) -> float:
    """Axial wave travel time along the line ``L / sqrt(EA / (w + rho A Ca_axial))`` [s]."""
    return length / line.wave_speed(rho=rho)


def _input_text(line: MoorDynLine, *, bottom, top, unstretched_length: float, internal_step: float,
                water_depth: float, rho: float, g: float) -> str:
    ba = -line.damping_ratio if line.internal_damping is None else line.internal_damping
    xyz = [" ".join(f"{c:.12g}" for c in end) for end in (bottom, top)]
    return "\n".join([
        "--------------------- MoorDyn Input File ------------------------------------",
        "moorfat tether: one line between two coupled points (power unit, fairlead)",
        "---------------------- LINE TYPES ----------------------------------------------------------------------",
        "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx",
        "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)",
        f"tether {line.diameter:.12g} {line.mass_per_length:.12g} {line.ea:.12g} {ba:.12g} 0 "
        f"{line.cd_normal:.12g} {line.ca_normal:.12g} {line.cd_axial:.12g} {line.ca_axial:.12g}",
        "---------------------- POINTS ---------------------------------------",
        "ID Attachment X Y Z Mass Volume CdA Ca",
        "(#) (word/ID) (m) (m) (m) (kg) (m^3) (m^2) (-)",
        f"1 Coupled {xyz[0]} 0 0 0 0",
        f"2 Coupled {xyz[1]} 0 0 0 0",
        "---------------------- LINES ----------------------------------------",
        "ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs",
        "(#) (name) (ID) (ID) (m) (-) (-)",
        f"1 tether 1 2 {unstretched_length:.15g} {line.n_segments} -",
        "---------------------- OPTIONS -----------------------------------------",
        "0 writeLog",
        f"{internal_step:.12g} dtM",
        "RK2 tScheme",
        f"{g:.12g} g",
        f"{rho:.12g} rho",
        f"{water_depth:.12g} WtrDpth",
        "1 disableOutput",
        "1 disableOutTime",
        "--------------------- need this line ------------------",
        "",
    ])


@contextlib.contextmanager
def _quiet_stdout():
    """Silence the C++ library's console output (file descriptor 1) while it reads its input."""
    import sys

    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


class LineModel:
    """One MoorDyn line between two coupled points, in its static equilibrium (a context manager).

    Parameters
    ----------
    line : MoorDynLine
    bottom, top : sequence of float
        Initial positions of the end points, shape (3,) [m] (``z`` up, 0 at the mean
        water level).
    unstretched_length : float
        ``L0`` [m].
    internal_step : float
        MoorDyn's internal time step ``dtM`` [s].
    static : bool
        Find the static equilibrium of the inner nodes (MoorDyn's initial-condition solver);
        ``False`` leaves them evenly spaced on the chord, at rest.

    Attributes
    ----------
    forces : numpy.ndarray
        Shape (6,) [N]: the line's force on the bottom point, then on the top point
        (``x, y, z`` each), at the current time.
    end_mass : numpy.ndarray
        Shape (2, 3, 3) [kg]: mass matrices of the two end nodes (with added mass), which
        the driver of a coupled point carries.
    """

    def __init__(self, line: MoorDynLine, *, bottom, top, unstretched_length: float, internal_step: float,
                 static: bool = True):
        try:
            import cmoordyn
            import moordyn
        except ImportError:
            raise InputError("the MoorDyn tether needs the optional package moordyn: pip install 'moorfat[moordyn]'",
                             key="tether_model", value="moordyn", rule="optional-dependency") from None
        rho = RHO if line.rho is None else line.rho
        g = G if line.g is None else line.g
        depth = line.water_depth if line.water_depth is not None else -min(bottom[2], top[2]) + 10.0
        self._md, self._step = moordyn, cmoordyn.step
        self.line = line
        self._dir = tempfile.TemporaryDirectory(prefix="moorfat-moordyn-")
        path = os.path.join(self._dir.name, "tether.txt")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(_input_text(line, bottom=bottom, top=top, unstretched_length=unstretched_length,
                                 internal_step=internal_step, water_depth=depth, rho=rho, g=g))
        with _quiet_stdout():
            self._system = moordyn.Create(path)
        self._closed = False
        moordyn.SetVerbosity(self._system, moordyn.LEVEL_ERR)
        moordyn.SetLogLevel(self._system, moordyn.LEVEL_NONE)
        x = [*map(float, bottom), *map(float, top)]
        init = moordyn.Init if static else moordyn.Init_NoIC
        if init(self._system, x, [0.0] * 6) != 0:
            self.close()
            raise SimulationError("MoorDyn could not find the line's initial state", key="line", value=line,
                                  rule="moordyn-init")
        self._line = moordyn.GetLine(self._system, 1)
        # without the static solve MoorDyn has not evaluated the line yet: one negligible step does
        self.forces = np.array(self._step(self._system, x, [0.0] * 6, 0.0, 0.0 if static else 1e-12), dtype=float)
        self.end_mass = np.array([moordyn.GetPointM(moordyn.GetPoint(self._system, i)) for i in (1, 2)], dtype=float)
        self.time = 0.0

    def step(self, x, v, h: float) -> np.ndarray:
        """Advance ``h`` [s], the end points moving from ``x`` (shape (6,) [m]) at velocity ``v`` [m/s].

        Returns the end forces at the end of the step, shape (6,) [N] (also in :attr:`forces`).
        """
        try:
            f = self._step(self._system, x, v, self.time, h)
        except RuntimeError as exc:
            raise SimulationError(f"MoorDyn failed at t = {self.time:.6g} s ({exc}); reduce the coupling or "
                                  "internal step", key="line", value=self.line, rule="integration") from None
        self.time += h
        self.forces[:] = f
        return self.forces

    def node_positions(self) -> np.ndarray:
        """Node positions, shape (N + 1, 3) [m], bottom to top."""
        return np.array([self._md.GetLineNodePos(self._line, i) for i in range(self.line.n_segments + 1)])

    def node_tensions(self) -> np.ndarray:
        """Tension (axial stiffness and internal damping) at the nodes, shape (N + 1,) [N]."""
        return np.array([np.linalg.norm(self._md.GetLineNodeTen(self._line, i))
                         for i in range(self.line.n_segments + 1)])

    def close(self) -> None:
        """Free MoorDyn's memory and remove the input file."""
        if not self._closed:
            self._closed = True
            self._md.Close(self._system)
            self._dir.cleanup()

    def __enter__(self) -> "LineModel":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
