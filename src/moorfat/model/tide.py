"""Tide cases: water levels, the time the device spends at each, and its operating point there.

A tide case is a water level and a fraction of time. It is an
:class:`moorfat.model.environment.Environment` (the mean level raised or lowered,
:meth:`TideCase.environment`), whose operating point with the device
:func:`moorfat.model.statics.equilibrium` computes: new pretension, immersion and tether
length, the translator's static position moved against the stops that stay fixed in the
power unit. The device itself is never rewritten.

A case with fraction 0 is a *reference case*: simulated and reported, not weighted
(the study's mean level next to its low and high tide). The fractions of all cases
total 1.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

from .environment import Environment
from ..errors import InputError
from .statics import OperatingPoint, equilibrium

logger = logging.getLogger(__name__)

__all__ = ["TideCase", "parse_tide_cases", "check_tide_cases", "with_mean_level_reference", "tide_operating_points"]


@dataclass(frozen=True)
class TideCase:
    """One tide level and the fraction of time the device spends at it.

    Parameters
    ----------
    level : float
        Water-level offset from the mean level [m], positive up.
    fraction : float
        Fraction of time [-], in [0, 1]; 0 = a reference case (simulated, not weighted).
    pretension : float or None
        Explicit pretension at this level [N] (overrides the spring's ``F_p + K u``).
    """

    level: float
    fraction: float
    pretension: float | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.level, (int, float)) and math.isfinite(self.level)):
            raise InputError("tide level must be finite [m]", key="tide.level", value=self.level)
        if not (isinstance(self.fraction, (int, float)) and math.isfinite(self.fraction)
                and 0.0 <= self.fraction <= 1.0):
            raise InputError("tide fraction must be in [0, 1]", key="tide.fraction", value=self.fraction)
        if self.pretension is not None and not (isinstance(self.pretension, (int, float))
                                                and math.isfinite(self.pretension) and self.pretension > 0):
            raise InputError("tide pretension must be a positive force [N]", key="tide.pretension",
                             value=self.pretension)

    @property
    def reference(self) -> bool:
        """Whether the case is a reference (fraction 0: reported, not weighted)."""
        return self.fraction == 0.0

    def environment(self, environment: Environment) -> Environment:
        """The water of this case: ``environment`` (the site's, at any level) at this case's level."""
        return environment.at_level(self.level)


def parse_tide_cases(text: str, *, source: str | None = None) -> tuple[TideCase, ...]:
    """Parse ``"level fraction; level fraction ..."`` into tide cases.

    Parameters
    ----------
    text : str
        E.g. ``"-0.8 0.5; 0.8 0.5"`` [m, -].
    source : str, optional
        File named in errors.

    Returns
    -------
    tuple of TideCase
    """
    cases = []
    for part in str(text).split(";"):
        part = part.strip()
        if not part:
            continue
        fields = part.split()
        if len(fields) != 2:
            raise InputError("each tide case is 'level fraction' [m, -], cases separated by ';'",
                             source=source, key="tide", value=part)
        try:
            cases.append((float(fields[0]), float(fields[1])))
        except ValueError:
            raise InputError("tide level and fraction must be numbers [m, -]", source=source, key="tide",
                             value=part) from None
    return check_tide_cases(cases, source=source)


def check_tide_cases(cases, *, source: str | None = None, key: str = "tide",
                     tables: bool = False) -> tuple[TideCase, ...]:
    """Validate a sequence of tide cases (``TideCase``, ``(level, fraction[, pretension])`` or mappings).

    Parameters
    ----------
    cases : sequence
        The cases.
    source : str, optional
        File named in errors.
    key : str
        The key the cases were given as, named in errors (``"study.tide"``).
    tables : bool
        Accept mappings ``{level, fraction, pretension?}`` only (a study file's cases).

    Returns
    -------
    tuple of TideCase

    Raises
    ------
    InputError
        Empty, fractions not totalling 1, repeated levels, or no weighted case.
    """
    out = []
    for i, c in enumerate(cases):
        if isinstance(c, TideCase):
            out.append(c)
        elif isinstance(c, dict) or tables:
            unknown = set(c) - {"level", "fraction", "pretension"} if isinstance(c, dict) else None
            if unknown or not isinstance(c, dict) or "level" not in c or "fraction" not in c:
                raise InputError("each tide case is a table {level, fraction, pretension?}", source=source,
                                 key=f"{key}[{i}]", value=c, rule="tide")
            out.append(TideCase(float(c["level"]), float(c["fraction"]),
                                None if c.get("pretension") is None else float(c["pretension"])))
        else:
            c = tuple(c)
            out.append(TideCase(float(c[0]), float(c[1]), float(c[2]) if len(c) > 2 and c[2] is not None else None))
    out = tuple(out)
    if not out:
        raise InputError("at least one tide case is needed", source=source, key=key, rule="tide")
    total = sum(c.fraction for c in out)
    if abs(total - 1.0) > 1e-6:
        raise InputError(f"tide fractions must total 1, they total {total:.6g}", source=source, key=key,
                         value=total, rule="tide")
    levels = [c.level for c in out]
    if len(set(levels)) != len(levels):
        raise InputError("tide levels must be distinct", source=source, key=key, value=levels, rule="tide")
    return out


def with_mean_level_reference(cases: Sequence[TideCase]) -> tuple[TideCase, ...]:
    """The cases plus the mean level as a reference case (fraction 0), unless level 0 is there.

    Returns
    -------
    tuple of TideCase
        Sorted by level.
    """
    cases = check_tide_cases(cases)
    if any(c.level == 0.0 for c in cases):
        return cases
    return tuple(sorted((*cases, TideCase(0.0, 0.0)), key=lambda c: c.level))


def tide_operating_points(device, environment: Environment, cases, *, pretensions: Sequence[float] | None = None
                          ) -> list[tuple[TideCase, OperatingPoint]]:
    """Operating point of a device at every tide case.

    Parameters
    ----------
    device : moorfat.model.devices.Device
        The hardware (described at the mean level).
    environment : moorfat.model.environment.Environment
        The site's water (its mean depth, density, gravity); each case sets the level.
    cases : sequence of TideCase or (level, fraction)
        Tide cases.
    pretensions : sequence of float, optional
        Explicit pretension per case [N] (overrides, see :func:`moorfat.model.statics.equilibrium`);
        a case's own ``pretension`` is used otherwise.

    Returns
    -------
    list of (TideCase, OperatingPoint)

    Notes
    -----
    A static position at or past a stop is logged once per case as a warning (the PTO
    rests on the stop: a valid, bad design, which the run then shows).
    """
    cases = check_tide_cases(cases)
    if pretensions is not None and len(pretensions) != len(cases):
        raise InputError(f"give one pretension per tide case ({len(cases)})", key="pretensions",
                         value=list(pretensions))
    out = []
    for i, c in enumerate(cases):
        fp = pretensions[i] if pretensions is not None else c.pretension
        op = equilibrium(device, c.environment(environment), pretension=fp)
        if op.on_stop is not None:
            logger.warning("tide %+g m: the translator's static position is %s the %s stop (free travel up %.3f m, "
                           "down %.3f m): the PTO rests on it", c.level,
                           "at" if min(op.stroke_up, op.stroke_down) == 0 else "past", op.on_stop,
                           op.stroke_up, op.stroke_down)
        out.append((c, op))
    return out
