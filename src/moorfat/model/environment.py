"""The water a device stands in: depth, level, density, gravity.

A :class:`moorfat.model.devices.Device` is hardware: hull, tether, seabed power unit and its
end stops. The water is an :class:`Environment`, given by the site (its depth at the mean
level, its density) and by the water level of the case run. A tide case is an environment
(the mean level raised or lowered, :meth:`Environment.at_level`), not a device variant:
:func:`moorfat.model.statics.equilibrium` combines the two into the operating point the
simulation runs at.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..constants import G, RHO
from ..errors import InputError

__all__ = ["Environment"]


@dataclass(frozen=True)
class Environment:
    """Water at the device.

    Parameters
    ----------
    water_depth : float
        Depth at the mean level, seabed to mean free surface [m].
    level : float
        Water-level offset from the mean level (tide) [m], positive up.
    rho : float
        Water density [kg/m^3].
    g : float
        Gravitational acceleration [m/s^2].

    Raises
    ------
    InputError
        A level that leaves no water (key ``environment.level``). The values themselves
        are the schema's to check (:mod:`moorfat.inputs.schema`).
    """

    water_depth: float
    level: float = 0.0
    rho: float = RHO
    g: float = G

    def __post_init__(self) -> None:
        if not (math.isfinite(self.depth) and self.depth > 0):
            raise InputError(f"the level leaves no water (depth {self.depth:.6g} m at the mean level "
                             f"{self.water_depth!r} m)", key="environment.level", value=self.level, rule="range")

    @property
    def depth(self) -> float:
        """Water depth at this level [m] (``water_depth + level``)."""
        return float(self.water_depth + self.level)

    @property
    def mean_level(self) -> "Environment":
        """The same water at its mean level (``level = 0``): where a device's design point is."""
        return self if self.level == 0.0 else replace(self, level=0.0)

    def at_level(self, level: float) -> "Environment":
        """The same water at another level [m] (a tide case)."""
        return replace(self, level=float(level))

    def to_dict(self) -> dict:
        """Plain data [m, kg/m^3, m/s^2]."""
        return {"water_depth": self.water_depth, "level": self.level, "rho": self.rho, "g": self.g}
