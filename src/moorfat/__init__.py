"""moorfat: mooring fatigue and extreme loads of taut-moored wave energy converters.

The folders follow the pipeline, each stage a set of plain functions on plain data::

    model -> hydro -> waves -> sim -> fatigue, extremes -> studies -> report
    (lines: the tether's description; inputs: TOML files into the typed objects; bench, cli)

The old flat module names (``moorfat.batch``, ``moorfat.config``, ...) still import, as
the modules they moved to (:mod:`moorfat._moved`), for one release.

``import moorfat`` stays cheap: capytaine, numba and matplotlib are imported inside the
functions that need them.
"""

from __future__ import annotations

from ._moved import install as _install_moved
from ._version import __version__

_install_moved()

__all__ = ["__version__", "Study"]


def __getattr__(name: str):
    # ``moorfat.Study`` without importing the study machinery on ``import moorfat``
    if name == "Study":
        from .studies import Study

        return Study
    raise AttributeError(f"module 'moorfat' has no attribute {name!r}")
