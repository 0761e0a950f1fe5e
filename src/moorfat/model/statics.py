"""Static equilibrium of a device in an environment: the operating point.

:func:`equilibrium` combines the hardware (:class:`moorfat.model.devices.Device`, its stops
fixed in the power unit) with the water (:class:`moorfat.model.environment.Environment`) into
an :class:`OperatingPoint`: mass, immersion, pretension, tether length and the translator's
static position in the power unit. The simulation, the BEM and the validation rules take
the operating point; nothing rewrites a device, so the stops never move with the water.

Design point
------------
A device is described at the mean level of its environment: its ``immersion``,
``pretension`` and ``tether_length`` hold there. Without a ``mass`` the mass follows from
the displaced volume there, ``m = rho V(immersion) - F_p / g``; with one, the immersion is
solved from ``rho g V(h) = m g + F_p`` (Brent's method on the hull's exact submerged
volume; a fully submerged hull keeps its given immersion).

Tide (model.md section 8, "Tide and the end stops")
---------------------------------------------------
The seabed unit and the spring anchor stay put; the water rises by ``level``. The floater
follows by ``u`` and its immersion changes by ``delta = level - u``, so the spring
stretches by ``u``. The vertical force balance on the floater (mass kept), before
``rho g V(d) = m g + F_p`` and after ``rho g V(d + delta) = m g + F_p + K u``, gives::

    rho g [V(d + delta) - V(d)] = K (level - delta)

solved for ``delta`` (Brent's method on the hull's exact submerged volume ``V``). For a
wall-sided waterline of area ``S`` it is linear, ``delta = K level / (rho g S + K)``: the
floater follows the water by ``rho g S / (rho g S + K)`` of the level change (0.91 for
the study's cylinder, ``K = 1.8e5 N/m``, ``rho g S = 1.78e6 N/m``). A fully submerged
floater keeps its buoyancy: ``delta = level``, ``u = 0``. The immersion simulated is then
the root of the buoyancy balance at the new pretension, ``rho g V(h) = m g + F_p + K u``
(the design point's solve, for the kept mass).

The translator is pulled up by ``u``: its static position sits ``u`` above the mean-level
one. A device's stroke limits are given at the design point (``stroke_total`` symmetric,
``stroke_up`` / ``stroke_down``, or the stator height, whose travel
``F_p / K - 2 h_stop - h_stator`` is geometry evaluated at the design pretension), so at
the operating point the free travel to the upper stop is ``up - u`` and to the lower stop
``down + u``. A static position at or past a stop (``up - u <= 0`` or ``down + u <= 0``)
is a valid, bad design: the PTO rests on the stop. It is run, and
:attr:`OperatingPoint.on_stop` says so.
"""

from __future__ import annotations

import functools
import logging
import math
from dataclasses import asdict, dataclass, field

from ..errors import InputError
from .devices import Device
from .environment import Environment

logger = logging.getLogger(__name__)

__all__ = ["OperatingPoint", "equilibrium"]


@dataclass(frozen=True)
class OperatingPoint:
    """Static state of a device in an environment (from :func:`equilibrium`).

    Attributes
    ----------
    device : Device
        The hardware (unchanged).
    environment : Environment
        The water, at the level of this point.
    immersion : float
        Equilibrium depth of the floater centre below the free surface [m]: what the
        simulation, the hydrostatics and the BEM use.
    pretension : float
        Static tether tension [N].
    tether_length : float
        At-rest line length from the power unit to the fairlead [m].
    mass : float
        Floater mass [kg] (given, or derived at the design point; unchanged by the level).
    static_stroke : float
        Rise ``u`` of the translator's static position above its design-point position [m].
    stroke_up, stroke_down : float
        Free travel from the static position to the upper / lower stop [m] (``inf``
        without stops); negative when the static position is past that stop.
    nominal_immersion : float
        The device's ``immersion`` carried to this level, ``immersion + delta`` [m]
        (equal to :attr:`immersion` unless a given mass makes the design immersion
        nominal); the ``immersion`` of :meth:`device_dict`.
    """

    device: Device
    environment: Environment
    immersion: float
    pretension: float
    tether_length: float
    mass: float
    static_stroke: float
    stroke_up: float
    stroke_down: float
    nominal_immersion: float
    _plain: dict = field(default=None, init=False, repr=False, compare=False)

    # ------------------------------------------------------------ water
    @property
    def water_depth(self) -> float:
        """Water depth at this point's level [m]."""
        return self.environment.depth

    @property
    def rho(self) -> float:
        """Water density [kg/m^3]."""
        return self.environment.rho

    @property
    def g(self) -> float:
        """Gravitational acceleration [m/s^2]."""
        return self.environment.g

    @property
    def level(self) -> float:
        """Water level above the mean level [m]."""
        return self.environment.level

    # ------------------------------------------------------------ statics
    @property
    def at_design_point(self) -> bool:
        """Whether this is the device's design point itself (mean level, translator not moved)."""
        return self.static_stroke == 0.0 and self.environment.level == 0.0

    @property
    def displaced_volume(self) -> float:
        """Submerged volume at the equilibrium immersion [m^3]."""
        return self.device.floater.submerged_volume(self.immersion)

    @property
    def hydrostatic_stiffness(self) -> float:
        """Heave hydrostatic stiffness ``rho g S`` at the equilibrium immersion [N/m]."""
        env = self.environment
        return env.rho * env.g * self.device.floater.waterplane_area_at(self.immersion)

    @property
    def surge_stiffness(self) -> float:
        """Pendulum stiffness of the taut tether in surge ``F_p / L`` [N/m]."""
        return self.pretension / self.tether_length

    @property
    def stroke_limits(self) -> tuple[float, float]:
        """PTO stroke from this static position at which the stops engage, ``(lower, upper)`` [m].

        ``(-stroke_down, stroke_up)``; ``(-inf, inf)`` without end stops.
        """
        return (-float(self.stroke_down), float(self.stroke_up))

    @property
    def on_stop(self) -> str | None:
        """``"upper"`` / ``"lower"`` when the static position is at or past that stop, else ``None``."""
        if self.stroke_up <= 0:
            return "upper"
        if self.stroke_down <= 0:
            return "lower"
        return None

    def with_device(self, **changes) -> "OperatingPoint":
        """The operating point of the hardware with fields replaced, in the same water (solved again).

        E.g. ``point.with_device(hydrostatics="linear")``; see :func:`equilibrium` (the
        pretension is the spring's: an explicit tide-case pretension is not carried over).
        """
        return equilibrium(self.device.with_(**changes), self.environment)

    def to_dict(self) -> dict:
        """Plain data (SI): level, depth at the level and the static state."""
        return {"level": self.environment.level, "water_depth": self.environment.depth,
                "immersion": self.immersion, "pretension": self.pretension, "tether_length": self.tether_length,
                "mass": self.mass, "static_stroke": self.static_stroke, "stroke_up": self.stroke_up,
                "stroke_down": self.stroke_down}

    def device_dict(self) -> dict:
        """The device as seen at this point, as plain data: what a record's key and outputs hold.

        Every :class:`Device` field (the floater by its key) plus the water (``water_depth``
        at this level, ``rho``, ``g``), the point's ``rigid_mass`` and
        ``equilibrium_immersion``. Away from the design point the statics are the point's
        (``immersion`` the nominal one carried to the level, ``pretension``,
        ``tether_length``, ``mass``) and, with end stops, the stops are the free travel
        from the new static position (``stroke_up``, ``stroke_down``; ``stroke_total`` and
        ``stator_height`` cleared). Made once per point (a study asks for it per record);
        returns a fresh copy.
        """
        if self._plain is None:
            object.__setattr__(self, "_plain", _device_dict(self))
        return _copy(self._plain)


def _copy(d: dict) -> dict:
    return {k: (_copy(v) if isinstance(v, dict) else list(v) if isinstance(v, list) else v) for k, v in d.items()}


#: Device fields that a record's key and echo hold only when set.
_UNSET_LEFT_OUT = ("end_stop_table", "end_stop_table_damping", "tether_material", "tether_diameter", "tether_grade",
                   "tether_mbs", "tether_mass", "translator_mass")


def _device_dict(op: OperatingPoint) -> dict:
    device, env = op.device, op.environment
    d = asdict(device)
    if device.survival_hm0 is None:  # no survival mode: the keys of devices without one stay what they were
        from .devices import SURVIVAL_FIELDS

        for k in SURVIVAL_FIELDS:
            d.pop(k)
    d["floater"] = device.floater.key()
    for key in _UNSET_LEFT_OUT:
        if d[key] is None:
            del d[key]  # keys added with issue 22: left out unset, so earlier records keep their keys
    if device.tether_model != "moordyn":
        del d["tether_segments"]
    d.update(water_depth=env.depth, rho=env.rho, g=env.g)
    if not op.at_design_point:
        d.update(immersion=op.nominal_immersion, pretension=op.pretension, tether_length=op.tether_length,
                 mass=op.mass)
        if device.end_stop_law != "none":
            d.update(stroke_up=op.stroke_up, stroke_down=op.stroke_down, stroke_total=None, stator_height=None)
    d["rigid_mass"] = op.mass
    d["equilibrium_immersion"] = op.immersion
    return d


def equilibrium(device: Device, environment: Environment, *, pretension: float | None = None) -> OperatingPoint:
    """Operating point of a device in an environment.

    Parameters
    ----------
    device : Device
        The hardware, described at the design point (the environment's mean level).
    environment : Environment
        The water at the level of the case.
    pretension : float, optional
        Explicit pretension at this level [N] (e.g. the study's 0.855e6 / 1.0e6 /
        1.145e6 N) instead of the spring's ``F_p + K u``: the immersion then follows from
        buoyancy ``rho g V(d + delta) = m g + F_p'``, the floater rise is
        ``u = level - delta`` and the stops are placed against that ``u`` the same way.

    Returns
    -------
    OperatingPoint
        Solved once per (device, environment, pretension) in a process (memoised).

    Raises
    ------
    InputError
        No design point (the derived mass not positive, key ``device.pretension``; a
        given mass the hull cannot float, key ``device.mass``), or no static equilibrium
        at the level (floater submerged or lifted out of the water, slack tether,
        non-positive line length; keys ``tide.level`` / ``tide.pretension``).
    """
    fp = None if pretension is None else float(pretension)
    try:
        return _equilibrium(device, environment, fp)
    except TypeError:  # an unhashable field (a list given for a tuple): solve without the memo
        return _solve(device, environment, fp)


@functools.lru_cache(maxsize=512)
def _equilibrium(device: Device, environment: Environment, pretension: float | None) -> OperatingPoint:
    return _solve(device, environment, pretension)


def design_point(device: Device, environment: Environment) -> tuple[float, float]:
    """Mass [kg] and equilibrium immersion [m] of a device at the mean level of an environment.

    Raises
    ------
    InputError
        The derived mass is not positive (key ``device.pretension``) or a given mass has no
        equilibrium on the hull (key ``device.mass``); rule ``statics``.
    """
    fl = device.floater
    rho, g = environment.rho, environment.g
    if device.mass is None:
        m = float(rho * fl.submerged_volume(device.immersion) - device.pretension / g)
        if not m > 0:
            buoyancy = rho * g * fl.submerged_volume(device.immersion)
            raise InputError(
                f"at or above the buoyancy of the floater at this immersion (rho g V = {buoyancy:.6g} N), so its "
                f"mass m = rho V - F_p / g would not be positive; allowed pretension < {buoyancy:.6g} N",
                key="device.pretension", value=device.pretension, rule="statics")
        return m, float(device.immersion)
    return float(device.mass), buoyant_immersion(fl, device.immersion, device.mass, device.pretension, rho, g)


def buoyant_immersion(floater, nominal: float, mass: float, pretension: float, rho: float, g: float, *,
                      key: str = "device.mass") -> float:
    """Immersion [m] at which buoyancy = weight + pretension, ``rho g V(h) = m g + F_p``.

    Parameters
    ----------
    floater : Floater or FileHull
    nominal : float
        The given immersion [m]: kept for a fully submerged hull, whose buoyancy does not
        fix the depth.
    mass : float
        Floater mass [kg].
    pretension : float
        Tether tension [N].
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].
    key : str
        Key named when there is no equilibrium.

    Raises
    ------
    InputError
        The hull cannot displace the volume needed (rule ``statics``).
    """
    target = (mass * g + pretension) / (rho * g)
    fl = floater
    lo, hi = fl.z_bottom + 1e-9, fl.z_top - 1e-9
    if not (fl.submerged_volume(lo) < target < fl.submerged_volume(hi)):
        if target >= fl.volume:
            if abs(target / fl.volume - 1) < 1e-9:
                return float(nominal)
            # fully submerged bodies: equilibrium does not fix the depth
            if nominal >= fl.z_top:
                return float(nominal)
        raise InputError(f"no static equilibrium (needs a displaced volume of {target:.3f} m^3, the floater holds "
                         f"{fl.volume:.3f} m^3)", key=key, value=mass if key == "device.mass" else None,
                         rule="statics")
    if nominal >= fl.z_top:  # fully submerged and mass consistent with volume
        return float(nominal)
    from scipy.optimize import brentq  # imported when an operating point is solved, not with the module

    return float(brentq(lambda h: fl.submerged_volume(h) - target, lo, hi, xtol=1e-10))


def _solve(device: Device, env: Environment, pretension: float | None) -> OperatingPoint:
    m, d = design_point(device, env)
    level = float(env.level)
    fl = device.floater
    rho, g, k = env.rho, env.g, device.spring_stiffness
    v0 = fl.submerged_volume(d)
    lo, hi = fl.z_bottom + 1e-9, fl.z_top - 1e-12  # water plane between hull bottom and top
    fp0 = float(device.pretension)
    if pretension is None:
        if level == 0.0:
            delta = 0.0
        else:
            from scipy.optimize import brentq

            def balance(delta: float) -> float:
                return rho * g * (fl.submerged_volume(d + delta) - v0) - k * (level - delta)

            # above the hull top V is constant and the balance linear: extend the bracket
            a, b = lo - d, max(fl.z_top, d + abs(level)) + 1.0 - d
            if balance(a) * balance(b) > 0:
                raise InputError(
                    "no static equilibrium for this level change (the floater would be submerged "
                    "or lifted clear of the water)", key="tide.level", value=level, rule="statics")
            delta = float(brentq(balance, a, b, xtol=1e-12))
        u = level - delta
        new_fp = fp0 + k * u
    else:
        from scipy.optimize import brentq

        new_fp = float(pretension)
        if not (math.isfinite(new_fp) and new_fp > 0):
            raise InputError("pretension override must be a positive force [N]", key="tide.pretension",
                             value=pretension, rule="range")
        target = (m * g + new_fp) / (rho * g)
        if not (fl.submerged_volume(lo) < target < fl.submerged_volume(hi)):
            raise InputError(
                f"pretension override needs a displaced volume of {target:.3f} m^3 the floater cannot give",
                key="tide.pretension", value=pretension, rule="statics")
        d_new = float(brentq(lambda h: fl.submerged_volume(h) - target, lo, hi, xtol=1e-12))
        delta = d_new - d
        u = level - delta
        spring_fp = fp0 + k * u
        if abs(spring_fp - new_fp) > 1e-3 * max(fp0, 1.0):
            logger.info("tide %+.3f m: pretension override %.4g N differs from the spring's F_p + K u = %.4g N",
                        level, new_fp, spring_fp)
    if new_fp <= 0:
        raise InputError(f"the tether goes slack at this level (pretension {new_fp:.4g} N)", key="tide.level",
                         value=level, rule="statics")
    new_length = float(device.tether_length + u)
    if new_length <= 0:
        raise InputError("the tether length would become non-positive", key="tide.level", value=level,
                         rule="statics")
    if device.end_stop_law == "none":
        up, down = math.inf, math.inf
    else:
        lower, upper = device.stroke_limits  # design-point geometry, fixed in the power unit
        up, down = float(upper - u), float(-lower + u)
    u = float(u)
    if u == 0.0 and level == 0.0:  # the design point itself
        return OperatingPoint(device=device, environment=env, immersion=d, pretension=device.pretension,
                              tether_length=device.tether_length, mass=m, static_stroke=u, stroke_up=up,
                              stroke_down=down, nominal_immersion=device.immersion)
    nominal = float(device.immersion + (float(d + delta) - d))
    immersion = buoyant_immersion(fl, nominal, m, new_fp, rho, g, key="tide.level")
    return OperatingPoint(device=device, environment=env, immersion=immersion, pretension=float(new_fp),
                          tether_length=new_length, mass=m, static_stroke=u, stroke_up=up, stroke_down=down,
                          nominal_immersion=nominal)
