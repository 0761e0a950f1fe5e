"""What the BEM file readers share: a file's error, the frequency grid's rules, the dataset.

The readers (:mod:`moorfat.hydro.io_capytaine`, :mod:`~moorfat.hydro.io_wamit`,
:mod:`~moorfat.hydro.io_nemoh`) turn one format into plain arrays in moorfat's convention
and raise :func:`bad_file`; :mod:`moorfat.hydro.io` picks the reader of a file and turns
its arrays into the checked dataset of :func:`assemble`. The readers never import the
dispatching module (no circle), both import this one.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

import numpy as np
import xarray as xr

from ..errors import InputError

__all__ = ["MIN_FREQUENCIES", "bad_file", "assemble"]

#: Fewest frequencies of a file: the radiation kernel's tail is fitted to the top quarter
#: of the grid (at least four points, :func:`moorfat.hydro.radiation.damping_tail_exponent`).
MIN_FREQUENCIES = 8


def bad_file(path: Path | str, message: str, *, key: str = "hydrodynamics.file", rule: str = "bem-file",
             value: Any = None) -> InputError:
    """The one-line error of a BEM file: ``"NAME: message"`` (``source`` = the file)."""
    return InputError(f"{Path(path).name}: {message}", source=str(path), key=key, rule=rule, value=value)


def assemble(data: Mapping[str, Any], path: Path) -> xr.Dataset:
    """The checked dataset of a reader's arrays (frequency order as in the file)."""
    from .bem import DOFS, VARIABLE_META

    w = np.asarray(data["omega"], dtype=float)
    if w.ndim != 1 or w.size < MIN_FREQUENCIES:
        raise bad_file(path, f"has {w.size} frequencies; at least {MIN_FREQUENCIES} are needed (the radiation "
                       "kernel's high-frequency tail is fitted to the top quarter of the grid)", rule="bem-grid")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise bad_file(path, "frequencies must be finite and positive", rule="bem-grid")
    step = np.diff(w)
    if not (np.all(step > 0) or np.all(step < 0)):
        where = int(np.nonzero(step <= 0)[0][0] if np.any(step > 0) else np.nonzero(step >= 0)[0][0])
        raise bad_file(path, f"the frequency grid is not strictly monotonic (omega = {w[where]:.6g} then "
                       f"{w[where + 1]:.6g} rad/s)", rule="bem-grid")
    order = np.argsort(w)
    dims = ("omega", "dof")
    arrays = {}
    for name in ("added_mass", "radiation_damping", "excitation_force", "froude_krylov_force", "diffraction_force"):
        if data.get(name) is None:
            continue
        v = np.asarray(data[name])[order]
        if v.shape != (w.size, 2):
            raise bad_file(path, f"{name} has shape {v.shape}, expected ({w.size}, 2)")
        if not np.all(np.isfinite(v)):
            bad = float(w[order][np.nonzero(~np.all(np.isfinite(v), axis=1))[0][0]])
            raise bad_file(path, f"{name} is not finite at omega = {bad:.6g} rad/s")
        arrays[name] = (dims, v)
    for name in ("added_mass_inf_bem", "hydrostatic_stiffness"):
        if data.get(name) is not None:
            arrays[name] = (("dof",), np.asarray(data[name], dtype=float))
    ds = xr.Dataset(arrays, coords={"omega": w[order], "dof": list(DOFS)})
    meta = {**VARIABLE_META, "hydrostatic_stiffness": ("N/m", "hydrostatic stiffness (diagonal terms C11, C33)")}
    for name in (*ds.data_vars, "omega", "dof"):
        units, long_name = meta[name]
        ds[name].attrs.update(units=units, long_name=long_name)
    depth = data.get("water_depth")
    ds.attrs.update({"title": "moorfat hydrodynamic coefficients read from a BEM file",
                     **{k: float("nan") if data.get(k) is None else float(data[k]) for k in ("rho", "g")},
                     "water_depth": float("nan") if depth is None else float(depth)})
    return ds
