"""capytaine's NetCDF datasets: ``assemble_dataset`` saved by ``save_dataset_as_netcdf``.

The layout (``capytaine.io.xarray``): ``added_mass`` and ``radiation_damping`` over
(frequency, ``influenced_dof``, ``radiating_dof``), ``excitation_force`` (or
``diffraction_force`` + ``Froude_Krylov_force``) over (frequency, ``wave_direction``,
``influenced_dof``), complex values split over a ``complex = [re, im]`` dimension
(``separate_complex_values``), the frequency dimension ``omega`` (or ``period``, ...,
with an ``omega`` coordinate), ``rho``, ``g``, ``water_depth``, ``forward_speed`` as
coordinates, ``hydrostatic_stiffness`` over the two dof dimensions when the
hydrostatics were computed. Dimensional SI, harmonic convention ``exp(-i w t)`` with the
phase relative to the incident elevation at the origin: moorfat's amplitude is the
complex conjugate (as in :mod:`moorfat.hydro.bem`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .io_common import bad_file

__all__ = ["read_capytaine"]


def read_capytaine(path: Path) -> dict[str, Any]:
    """Surge and heave coefficients of a capytaine NetCDF dataset, in moorfat's convention.

    Returns
    -------
    dict
        ``omega`` (n,) [rad/s] (finite, positive rows, the file's order),
        ``added_mass``, ``radiation_damping`` (n, 2) [kg, N s/m], ``excitation_force``,
        ``froude_krylov_force``, ``diffraction_force`` (n, 2) complex [N/m]
        (``exp(+i w t)``, heading 0; the last two None if absent),
        ``added_mass_inf_bem`` (2,) [kg] or None, ``hydrostatic_stiffness`` (2,) [N/m]
        or None, ``rho``, ``g``, ``water_depth``.
    """
    with xr.open_dataset(path) as f:
        ds = f.load()
    if "complex" in ds.dims:  # capytaine.io.xarray.separate_complex_values
        for name in list(ds.data_vars):
            if "complex" in ds[name].dims:
                da = ds[name]
                ds[name] = da.sel(complex="re", drop=True) + 1j * da.sel(complex="im", drop=True)
        ds = ds.drop_vars("complex")
    for name in ("added_mass", "radiation_damping"):
        if name not in ds:
            raise bad_file(path, f"no variable {name!r}: not a capytaine dataset with radiation results")
    if "excitation_force" not in ds:
        if "diffraction_force" in ds and "Froude_Krylov_force" in ds:
            ds["excitation_force"] = ds["diffraction_force"] + ds["Froude_Krylov_force"]
        else:
            raise bad_file(path, "no variable 'excitation_force' (nor diffraction_force + Froude_Krylov_force): "
                           "not a capytaine dataset with diffraction results")
    for name in ("rho", "g", "water_depth", "forward_speed"):
        if name in ds.coords and ds[name].size > 1:
            raise bad_file(path, f"holds {ds[name].size} values of {name}; select one (ds.sel({name}=...)) before "
                           "saving")
    if "forward_speed" in ds.coords and float(ds["forward_speed"]) != 0.0:
        raise bad_file(path, "computed with a forward speed; moorfat needs zero speed")
    freq_dims = [d for d in ds["added_mass"].dims if d not in ("influenced_dof", "radiating_dof", "wave_direction")]
    if len(freq_dims) != 1:
        raise bad_file(path, f"added_mass must vary over one frequency dimension, found {freq_dims}")
    fdim = freq_dims[0]
    omega = np.asarray((ds["omega"] if "omega" in ds.coords else 2 * np.pi / ds["period"]).values, dtype=float)
    if omega.shape != (ds.sizes[fdim],):
        raise bad_file(path, f"no omega coordinate along {fdim!r}")
    dofs = _capytaine_dofs(ds, path)
    heading = _heading_zero(ds, path)
    finite = np.isfinite(omega) & (omega > 0)

    def diag(name: str, rows: np.ndarray) -> np.ndarray:
        da = ds[name]
        if "wave_direction" in da.dims:  # radiation results kept over the headings
            da = da.sel(wave_direction=heading)
        return np.column_stack([da.isel({fdim: rows}).sel(radiating_dof=d, influenced_dof=d).values.reshape(-1)
                                for d in dofs]).astype(float)

    def force(name: str) -> np.ndarray | None:
        if name not in ds:
            return None
        da = ds[name].isel({fdim: np.nonzero(finite)[0]})
        if "wave_direction" in da.dims:
            da = da.sel(wave_direction=heading)
        # capytaine's exp(-i w t) -> moorfat's exp(+i w t)
        return np.conj(np.column_stack([da.sel(influenced_dof=d).values.reshape(-1) for d in dofs]))

    rows = np.nonzero(finite)[0]
    inf_rows = np.nonzero(np.isinf(omega))[0]
    out = {
        "omega": omega[rows],
        "added_mass": diag("added_mass", rows),
        "radiation_damping": diag("radiation_damping", rows),
        "excitation_force": force("excitation_force"),
        "froude_krylov_force": force("Froude_Krylov_force"),
        "diffraction_force": force("diffraction_force"),
        "added_mass_inf_bem": diag("added_mass", inf_rows[:1])[0] if inf_rows.size else None,
        "rho": float(ds["rho"]) if "rho" in ds.coords else None,
        "g": float(ds["g"]) if "g" in ds.coords else None,
        "water_depth": float(ds["water_depth"]) if "water_depth" in ds.coords else None,
    }
    if "hydrostatic_stiffness" in ds:
        k = ds["hydrostatic_stiffness"]
        try:
            out["hydrostatic_stiffness"] = np.array([float(k.sel(radiating_dof=d, influenced_dof=d)) for d in dofs])
        except (KeyError, ValueError):
            pass  # hydrostatics of other dofs only: not used
    return out


def _capytaine_dofs(ds: xr.Dataset, path: Path) -> list[str]:
    found = [str(d) for d in ds["radiating_dof"].values]
    dofs = []
    for want in ("surge", "heave"):
        match = [d for d in found if d.lower() == want]
        if not match:
            raise bad_file(path, f"no {want.capitalize()} degree of freedom (found {', '.join(found)}); moorfat "
                           "reads the translations named Surge and Heave")
        dofs.append(match[0])
    infl = [str(d) for d in ds["influenced_dof"].values]
    for d in dofs:
        if d not in infl:
            raise bad_file(path, f"no influenced dof {d!r} (found {', '.join(infl)})")
    return dofs


def _heading_zero(ds: xr.Dataset, path: Path) -> float:
    beta = np.atleast_1d(np.asarray(ds["wave_direction"].values, dtype=float)) if "wave_direction" in ds.coords \
        else np.array([])
    zero = [b for b in beta if abs(math.remainder(b, 2 * math.pi)) < 1e-9]
    if not zero:
        shown = ", ".join(f"{b:g}" for b in beta) or "none"
        raise bad_file(path, f"no wave heading 0 (waves towards +x) among wave_direction = {shown} rad",
                       rule="bem-heading")
    return float(zero[0])

