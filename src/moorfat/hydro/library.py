"""The hydro library: the one place a record's hydrodynamic model comes from.

A record's :class:`moorfat.hydro.radiation.HydroModel` depends on its operating point (hull,
equilibrium immersion, depth at its level, density, gravity) and on its ``[hydrodynamics]``
table, typed here: :class:`BemSettings` (moorfat's own BEM: frequency grid, mesh) or
:class:`BemFile` (coefficients read from a BEM result file). :func:`hydro_model` makes it
once per process and key (:func:`model_key`): from memory if it was made here before, else
from the BEM disk cache of :func:`moorfat.hydro.bem.solve_bem` (or the file, read by
:func:`moorfat.hydro.io.read_bem_file`), else by a solve; then the radiation state-space fit
(:func:`moorfat.hydro.radiation.hydro_model`).

``moorfat simulate``, the batch API, the study executors (local pool and dask) and the
commands that rerun records all get their models here, so a model is the same object
whatever the path, and a record's result does not depend on who made its model.
"""

from __future__ import annotations

import json
import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..errors import InputError
from .radiation import HydroModel

logger = logging.getLogger(__name__)

__all__ = ["BemSettings", "BemFile", "Bem", "bem_from_section", "resolved_section", "model_key", "hydro_model",
           "solve", "memoised", "clear", "MEMO_SIZE"]

#: Models kept in memory per process (first in, first out).
MEMO_SIZE = 32


@dataclass(frozen=True)
class BemSettings:
    """moorfat's own BEM: the ``[hydrodynamics]`` table without a ``file``.

    The dataclass defaults are the table's defaults (read nowhere else).

    Parameters
    ----------
    omega_min, omega_max : float
        Frequency range of the BEM grid [rad/s].
    n_omega : int
        Number of frequencies.
    panel_size : float or None
        Panel size of the mesh [m]; ``None`` = the default mesh of the hull and band
        (:func:`moorfat.hydro.mesh.default_panel_size`, resolved by :func:`resolved_section`).
    lid : bool
        Irregular-frequency lid.
    cache_dir : str or None
        Where the BEM disk cache lives (``None``: ``$MOORFAT_CACHE_DIR`` or the user
        cache); not part of any key.

    Notes
    -----
    Values are kept as given (an integer ``omega_max = 3`` stays an integer), so a
    record's key is that of the table as written.
    """

    omega_min: float = 0.1
    omega_max: float = 3.0
    n_omega: int = 59
    panel_size: float | None = None
    lid: bool = True
    cache_dir: str | None = None

    def to_section(self) -> dict[str, Any]:
        """The ``[hydrodynamics]`` table: the grid and lid always, ``panel_size`` and ``cache_dir`` when given."""
        out: dict[str, Any] = {"omega_min": self.omega_min, "omega_max": self.omega_max, "n_omega": self.n_omega,
                               "lid": self.lid}
        if self.panel_size is not None:
            out["panel_size"] = self.panel_size
        if self.cache_dir is not None:
            out["cache_dir"] = self.cache_dir
        return out


@dataclass(frozen=True)
class BemFile:
    """Coefficients from a BEM result file: the ``[hydrodynamics]`` table with a ``file``.

    Parameters
    ----------
    file : str
        The file (absolute once validated, :func:`moorfat.inputs.config.file_hydrodynamics`).
    format : str or None
        ``capytaine``, ``wamit`` or ``nemoh`` (``None``: from the extension).
    length_scale : float or None
        WAMIT's ULEN [m] (``None`` for the other formats).
    omega_min, omega_max : float or None
        The file's frequency range [rad/s] (read when validated; the band rules hold the
        waves against it).
    n_omega : int or None
        The file's number of frequencies.
    """

    file: str
    format: str | None = None
    length_scale: float | None = None
    omega_min: float | None = None
    omega_max: float | None = None
    n_omega: int | None = None

    def to_section(self) -> dict[str, Any]:
        """The ``[hydrodynamics]`` table (``length_scale`` and the grid only when known)."""
        out: dict[str, Any] = {"file": self.file, "format": self.format}
        if self.length_scale is not None:
            out["length_scale"] = self.length_scale
        for key in ("omega_min", "omega_max", "n_omega"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        return out


Bem = BemSettings | BemFile


def bem_from_section(section: Mapping[str, Any] | None) -> Bem:
    """The typed ``[hydrodynamics]`` table (keys already checked by the schema)."""
    section = dict(section or {})
    if "file" in section:
        allowed = {f.name for f in fields(BemFile)}
        return BemFile(**{k: v for k, v in section.items() if k in allowed})
    allowed = {f.name for f in fields(BemSettings)}
    return BemSettings(**{k: v for k, v in section.items() if k in allowed})


def resolved_section(point: Any, bem: Bem) -> dict[str, Any]:
    """The ``[hydrodynamics]`` table as the model is made: defaults in, the default panel size resolved.

    A ``panel_size`` not given is the default mesh's for this hull, band and depth
    (:func:`moorfat.hydro.mesh.default_panel_size`, the rule the BEM uses; 1.14 m for the
    bundled 7.5 m devices), so keys carry the panel size the mesh is built with. Left
    ``None`` only when ``omega_max`` is not a valid frequency (the validation reports it).
    A BEM file's table has no defaults and no mesh.

    Parameters
    ----------
    point : moorfat.model.statics.OperatingPoint
    bem : BemSettings or BemFile
    """
    section = bem.to_section()
    if isinstance(bem, BemSettings) and bem.panel_size is None:
        from .mesh import default_panel_size

        try:
            section["panel_size"] = default_panel_size(point.device.floater, omega_max=bem.omega_max,
                                                       water_depth=point.water_depth, g=point.g)
        except InputError:
            section["panel_size"] = None
    return section


def model_key(point: Any, bem: Bem) -> str:
    """Key of the hydrodynamic model: everything :func:`solve` depends on.

    Records with equal keys share one model. For moorfat's BEM: the hull, the equilibrium
    immersion, the depth at the point's level, rho, g and the resolved table
    (``cache_dir`` left out); for a BEM file: its content hash (not its path), format,
    length scale, rho and g.

    Returns
    -------
    str
        Canonical JSON.
    """
    if isinstance(bem, BemFile):
        from .io import model_key as file_key

        return json.dumps(file_key(bem.to_section(), rho=point.rho, g=point.g), sort_keys=True)
    hydro = {k: v for k, v in resolved_section(point, bem).items() if k != "cache_dir"}
    payload = {
        "floater": point.device.floater.key(),
        "immersion": repr(float(point.immersion)),
        "water_depth": repr(float(point.water_depth)),
        "rho": repr(float(point.rho)),
        "g": repr(float(point.g)),
        "hydrodynamics": {k: repr(v) for k, v in sorted(hydro.items())},
    }
    return json.dumps(payload, sort_keys=True)


def solve(point: Any, bem: Bem) -> HydroModel:
    """Make the model (BEM disk cache or solve, or the file read), not memoised.

    Parameters
    ----------
    point : moorfat.model.statics.OperatingPoint
        Hull, equilibrium immersion, depth at the level, rho, g.
    bem : BemSettings or BemFile

    Returns
    -------
    HydroModel
    """
    from .radiation import hydro_model as fit

    if isinstance(bem, BemFile):
        from .io import read_bem_file

        scale = 1.0 if bem.length_scale is None else float(bem.length_scale)
        return fit(read_bem_file(bem.file, format=bem.format, rho=point.rho, g=point.g, length_scale=scale))
    from .bem import solve_bem

    section = resolved_section(point, bem)
    omega = np.linspace(section["omega_min"], section["omega_max"], int(section["n_omega"]))
    kw: dict[str, Any] = {}
    if section.get("panel_size") is not None:
        kw["panel_size"] = float(section["panel_size"])
    if section.get("cache_dir"):
        kw["cache_dir"] = section["cache_dir"]
    ds = solve_bem(point.device.floater, immersion=point.immersion, water_depth=point.water_depth, omega=omega,
                   rho=point.rho, g=point.g, lid=bool(section.get("lid", True)), **kw)
    return fit(ds)


_MEMO: dict[str, HydroModel] = {}


def hydro_model(point: Any, bem: Bem, *, key: str | None = None) -> HydroModel:
    """The model of an operating point and BEM table, memoised in this process by :func:`model_key`.

    Parameters
    ----------
    point : moorfat.model.statics.OperatingPoint
    bem : BemSettings or BemFile
    key : str, optional
        :func:`model_key` when the caller has it.

    Returns
    -------
    HydroModel
    """
    key = model_key(point, bem) if key is None else key
    model = _MEMO.get(key)
    if model is None:
        t0 = time.perf_counter()
        model = solve(point, bem)
        logger.info("hydrodynamic model for %s in %.2f s", point.device.floater.kind, time.perf_counter() - t0)
        remember(key, model)
    return model


def memoised(key: str) -> HydroModel | None:
    """The model made here under ``key``, or ``None``."""
    return _MEMO.get(key)


def remember(key: str, model: HydroModel) -> None:
    """Keep ``model`` under ``key`` (the oldest of :data:`MEMO_SIZE` models is dropped)."""
    if key not in _MEMO and len(_MEMO) >= MEMO_SIZE:
        _MEMO.pop(next(iter(_MEMO)))
    _MEMO[key] = model


def clear() -> None:
    """Forget the models made in this process (the disk cache stays)."""
    _MEMO.clear()
