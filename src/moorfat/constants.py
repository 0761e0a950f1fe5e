"""Physical constants and unit conventions used everywhere in moorfat.

One place for them: the field's libraries disagree on ``g`` (9.81 vs 9.80665) and on the
length of a year, so every function that needs one takes it as a keyword argument whose
default comes from here.
"""

from __future__ import annotations

#: Sea-water density [kg/m^3] (the reference study's value).
RHO: float = 1025.0
#: Gravitational acceleration [m/s^2] (the reference study's value).
G: float = 9.81
#: Seconds in a (Julian) year [s], 365.25 days.
SECONDS_PER_YEAR: float = 365.25 * 86400.0
#: Seconds in an hour [s].
SECONDS_PER_HOUR: float = 3600.0
#: Joules in a megawatt-hour [J/MWh]: energies per year in MWh are ``power [W] x seconds / JOULES_PER_MWH``.
JOULES_PER_MWH: float = 3.6e9
#: Default duration of a short-term stationary sea state (a "storm") [s]: 3 hours, the
#: storm of the short-term extremes and the state duration of an environmental contour.
STORM_DURATION: float = 10800.0
