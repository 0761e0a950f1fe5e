"""moorfat: mooring fatigue and extreme loads of taut-moored wave energy converters.

Pipeline (one module per stage, each a set of plain functions on plain data)::

    geometry -> hydrodynamics -> radiation -> waves / sites -> frequency_domain
             -> simulation -> batch -> fatigue -> (studies, reports)

``import moorfat`` stays cheap: capytaine, numba and matplotlib are imported inside the
functions that need them.
"""

from __future__ import annotations

from ._version import __version__

__all__ = ["__version__", "Study"]


def __getattr__(name: str):
    # ``moorfat.Study`` without importing the study machinery on ``import moorfat``
    if name == "Study":
        from .studies import Study

        return Study
    raise AttributeError(f"module 'moorfat' has no attribute {name!r}")
