"""Frequency-domain hydrodynamic coefficients of an axisymmetric floater (capytaine BEM).

The floater is meshed by :mod:`moorfat.hydro.mesh` (a rotation-symmetric mesh of its
meridian, with a lid on the waterplane of a surface-piercing body; ``build_mesh`` and the
mesh defaults are re-exported here) and solved by capytaine with the engine of
:mod:`moorfat.hydro.engine` (the rotation and mirror symmetries of the mesh, a reproducible
finite-depth Green function); the results are cached on disk.

:func:`solve_bem` returns an :class:`xarray.Dataset` whose layout is a contract for the
other modules (``radiation``, ``frequency_domain``, ``simulation``):

========================  ==================  =====================================
variable                  dims                units
========================  ==================  =====================================
``added_mass``            (omega, dof)        kg
``radiation_damping``     (omega, dof)        N s/m
``excitation_force``      (omega, dof)        N/m, complex, exp(+i w t)
``froude_krylov_force``   (omega, dof)        N/m, complex, exp(+i w t)
``diffraction_force``     (omega, dof)        N/m, complex, exp(+i w t)
``added_mass_inf_bem``    (dof,)              kg (raw BEM value at omega = inf)
========================  ==================  =====================================

with ``dof = ["surge", "heave"]``.

Phase convention (model.md section 2)
-------------------------------------
moorfat writes harmonic quantities as ``Re[X exp(+i w t)]``; capytaine uses
``exp(-i w t)``. The conversion happens once, here: every complex force is the complex
conjugate of capytaine's. The wave travels towards +x (capytaine heading 0) and the phase
is relative to the incident wave elevation at the body's vertical axis, so a force
``F`` in a regular wave of amplitude ``a`` is ``F(t) = |F| a cos(w t + angle(F))``
while the elevation at the axis is ``a cos(w t)``.

Coefficients read from BEM result files (:mod:`moorfat.hydro.io`) enter the same
contract and are converted at their boundary the same way: capytaine's and Nemoh's
``exp(-i w t)`` amplitudes are conjugated, WAMIT's (already ``exp(+i w t)`` relative to
the elevation at ``X = Y = 0``) are not, and WAMIT's nondimensional values are scaled by
``rho L^3`` (added mass), ``rho L^3 w`` (damping), ``rho g L^2`` (force per metre of
amplitude, heave stiffness) with ``L`` its length scale ULEN.

References
----------
.. [1] Ancellin, M. & Dias, F. (2019) Capytaine: a Python-based linear potential flow
   solver. J. Open Source Software 4(36), 1341.
.. [2] Hulme, A. (1982) The wave forces acting on a floating hemisphere undergoing forced
   periodic oscillations. J. Fluid Mech. 121, 443-463.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import math
import os
import tempfile
import time
import warnings
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import xarray as xr

from .mesh import (  # noqa: F401 - the meshing is part of this module's interface
    MERIDIAN_REFINEMENT,
    PANEL_SIZE_RADIUS_FRACTION,
    PANELS_PER_WAVELENGTH,
    TOP_CLEARANCE_FRACTION,
    BEMMesh,
    check_positive,
    build_mesh,
    default_panel_size,
)
from ..constants import G, RHO
from ..errors import InputError
from ..model.geometry import Floater
from ..output import atomic_write
from ..waves.resource import wavenumber

logger = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_OMEGA",
    "DOFS",
    "BEMMesh",
    "build_mesh",
    "default_panel_size",
    "solve_bem",
    "run_bem",
    "default_cache_dir",
    "cache_key",
    "benchmark_bem",
]

#: Degrees of freedom of the dataset, in order.
DOFS: tuple[str, ...] = ("surge", "heave")
_CPT_DOFS = {"surge": "Surge", "heave": "Heave"}

#: Default frequency grid [rad/s], array of shape (120,): 0.025 to 3.0 rad/s in steps of
#: 0.025 rad/s (covers the surge resonance near 0.13 rad/s, the wave band and the tail of
#: the radiation damping needed for the retardation kernel).
DEFAULT_OMEGA: np.ndarray = np.round(np.arange(1, 121) * 0.025, 6)

#: Version of the dataset layout and of the meshing; part of every cache key.
SCHEMA_VERSION: int = 1

#: The Green function and engine the solve uses (:mod:`moorfat.hydro.engine`); part of every
#: cache key. "seeded-prony" replaced capytaine's randomly drawn range of the finite-depth
#: decomposition, which made two solves of one geometry differ by up to 1e-3.
GREEN_FUNCTION: str = "capytaine-delhommeau/seeded-prony-1"

_COMPLEX_VARS = ("excitation_force", "froude_krylov_force", "diffraction_force")

_VAR_META: dict[str, tuple[str, str]] = {
    "omega": ("rad/s", "wave angular frequency"),
    "dof": ("", "degree of freedom"),
    "added_mass": ("kg", "added mass (diagonal terms A11, A33)"),
    "radiation_damping": ("N s/m", "radiation damping (diagonal terms B11, B33)"),
    "excitation_force": ("N/m", "wave excitation force per unit wave amplitude, exp(+i w t)"),
    "froude_krylov_force": ("N/m", "Froude-Krylov force per unit wave amplitude, exp(+i w t)"),
    "diffraction_force": ("N/m", "diffraction force per unit wave amplitude, exp(+i w t)"),
    "added_mass_inf_bem": (
        "kg",
        "infinite-frequency added mass, raw BEM value (finite depth: a few % off, prefer Ogilvie's relation)",
    ),
}

#: Units and long names of the contract's coordinates and variables (the BEM file readers'
#: datasets carry the same, :mod:`moorfat.hydro.io`).
VARIABLE_META = _VAR_META

PHASE_CONVENTION = (
    "exp(+i w t): F(t) = |F| a cos(w t + angle(F)) for a regular wave of amplitude a "
    "travelling towards +x whose elevation at the body axis is a cos(w t); capytaine's "
    "exp(-i w t) results are complex-conjugated"
)


# ============================================================================== cache
def default_cache_dir() -> Path:
    """Cache directory: ``$MOORFAT_CACHE_DIR`` if set, else ``~/.cache/moorfat/bem``."""
    env = os.environ.get("MOORFAT_CACHE_DIR")
    return Path(env).expanduser() if env else Path.home() / ".cache" / "moorfat" / "bem"


def _capytaine_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("capytaine")
    except PackageNotFoundError:  # pragma: no cover
        return "unknown"


def cache_key(
    floater: Floater,
    *,
    immersion: float,
    water_depth: float,
    omega: np.ndarray,
    panel_size: float,
    rho: float,
    g: float,
    lid: bool,
) -> str:
    """SHA-256 hex digest of everything that changes the BEM result.

    Frequencies enter with 12 significant digits; the meshing constants, the capytaine
    version, :data:`GREEN_FUNCTION` and :data:`SCHEMA_VERSION` are included.
    """
    payload = {
        "schema": SCHEMA_VERSION,
        "capytaine": _capytaine_version(),
        "green_function": GREEN_FUNCTION,
        "floater": floater.key(),
        "immersion": repr(float(immersion)),
        "water_depth": "inf" if math.isinf(water_depth) else repr(float(water_depth)),
        "omega": [f"{w:.12g}" for w in np.asarray(omega, dtype=float)],
        "panel_size": repr(float(panel_size)),
        "meridian_refinement": MERIDIAN_REFINEMENT,
        "top_clearance_fraction": repr(float(TOP_CLEARANCE_FRACTION)),
        "rho": repr(float(rho)),
        "g": repr(float(g)),
        "lid": bool(lid),
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def _to_file(ds: xr.Dataset) -> xr.Dataset:
    out = ds.copy()
    for name in _COMPLEX_VARS:
        v = out[name]
        out[name + "_real"] = v.real.assign_attrs(v.attrs)
        out[name + "_imag"] = v.imag.assign_attrs(v.attrs)
        out = out.drop_vars(name)
    out.attrs = {k: (int(v) if isinstance(v, bool) else v) for k, v in out.attrs.items()}
    out.attrs["lid"] = int(ds.attrs["lid"])
    out = out.assign_coords(dof=np.array(list(DOFS), dtype=object))
    return out


def _from_file(ds: xr.Dataset) -> xr.Dataset:
    out = ds.copy()
    for name in _COMPLEX_VARS:
        re, im = out[name + "_real"], out[name + "_imag"]
        out[name] = (re + 1j * im).assign_attrs(re.attrs)
        out = out.drop_vars([name + "_real", name + "_imag"])
    out.attrs["lid"] = bool(out.attrs["lid"])
    out.attrs["surface_piercing"] = bool(out.attrs["surface_piercing"])
    out = out.assign_coords(dof=[str(d) for d in out["dof"].values])
    out = out[list(_VAR_META)[2:]]
    for name, (units, long_name) in _VAR_META.items():
        out[name].attrs.update(units=units, long_name=long_name)
    return out


def _read(path: Path) -> xr.Dataset | None:
    try:
        with xr.open_dataset(path, engine="h5netcdf") as f:
            return _from_file(f.load())
    except Exception as exc:  # corrupt or foreign file: recompute
        logger.warning("ignoring unreadable BEM cache file %s (%s)", path, exc)
        return None


# ============================================================================ solving
@contextlib.contextmanager
def _quiet_capytaine() -> Iterator[None]:
    """Silence capytaine's INFO/WARNING log records and Python warnings for the duration."""
    cl = logging.getLogger("capytaine")
    old = cl.level
    cl.setLevel(logging.ERROR)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        cl.setLevel(old)


_SOLVER = None


def _solver() -> Any:
    global _SOLVER
    if _SOLVER is None:
        import capytaine as cpt

        from moorfat.hydro.engine import MirroredWedgeEngine

        _SOLVER = cpt.BEMSolver(engine=MirroredWedgeEngine())
    return _SOLVER


def run_bem(
    mesh: BEMMesh, *, omega: np.ndarray, water_depth: float, rho: float, g: float
) -> dict[str, np.ndarray]:
    """Run capytaine on a mesh, uncached; returns moorfat-convention arrays (see :func:`solve_bem`).

    :func:`solve_bem` is this plus the mesh rule, the checks and the disk cache; ``moorfat
    bench`` times it against capytaine's stock engine on the same mesh.

    The problems are solved one by one with ``BEMSolver.solve``, frequency by frequency
    (the surge and heave radiation problems and the diffraction problem of one frequency
    share the influence matrices the engine keeps), and the results are read from the
    result objects rather than assembled into capytaine's dataset (``fill_dataset``
    costs about 0.6 s a geometry in bookkeeping: its memory monitor, the problem table
    and the dataset). A failing problem raises (capytaine's batch API would return NaN).
    """
    import capytaine as cpt
    from capytaine.bem.airy_waves import froude_krylov_force

    body = mesh.floating_body()
    cdofs = [_CPT_DOFS[d] for d in DOFS]
    env = {"water_depth": float(water_depth), "rho": float(rho), "g": float(g)}
    w = np.asarray(omega, dtype=float)
    shape = (w.size, len(cdofs))
    added_mass, damping = np.empty(shape), np.empty(shape)
    diffraction, froude_krylov = np.empty(shape, dtype=complex), np.empty(shape, dtype=complex)
    solver = _solver()
    # capytaine's own mesh-resolution and irregular-frequency warnings are skipped
    # (``_check_wavelength=False``): solve_bem checks the panel size itself and the lid
    # removes the irregular frequencies
    opts = {"keep_details": False, "_check_wavelength": False}
    with _quiet_capytaine():
        for i, om in enumerate(w):
            for j, d in enumerate(cdofs):
                res = solver.solve(cpt.RadiationProblem(body=body, omega=float(om), radiating_dof=d, **env), **opts)
                added_mass[i, j] = res.added_mass[d]
                damping[i, j] = res.radiation_damping[d]
            pb = cpt.DiffractionProblem(body=body, omega=float(om), wave_direction=0.0, **env)
            res = solver.solve(pb, **opts)
            fk = froude_krylov_force(pb)
            for j, d in enumerate(cdofs):
                diffraction[i, j] = res.forces[d]
                froude_krylov[i, j] = fk[d]
        ainf = {
            d: solver.solve(cpt.RadiationProblem(body=body, omega=np.inf, radiating_dof=d, **env), **opts).added_mass[d]
            for d in cdofs
        }
    # capytaine's exp(-i w t) amplitudes -> moorfat's exp(+i w t): complex conjugates
    return {
        "added_mass": added_mass,
        "radiation_damping": damping,
        "excitation_force": np.conj(froude_krylov + diffraction),
        "froude_krylov_force": np.conj(froude_krylov),
        "diffraction_force": np.conj(diffraction),
        "added_mass_inf_bem": np.array([float(ainf[d]) for d in cdofs]),
    }


def _check_omega(omega: Any) -> np.ndarray:
    try:
        w = np.array(omega, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError("must be an array of positive finite frequencies [rad/s]", key="omega", value=omega) from None
    if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise InputError(
            "must be a non-empty array of positive finite frequencies [rad/s]", key="omega", value=omega
        )
    if np.any(np.diff(w) <= 0):
        raise InputError("must be strictly increasing [rad/s]", key="omega", value=omega)
    return w


def solve_bem(
    floater: Floater,
    *,
    immersion: float,
    water_depth: float,
    omega: Any = None,
    panel_size: float | None = None,
    rho: float = RHO,
    g: float = G,
    lid: bool = True,
    cache_dir: str | os.PathLike | None = None,
    use_cache: bool = True,
) -> xr.Dataset:
    """Added mass, radiation damping and excitation force of an axisymmetric floater.

    Parameters
    ----------
    floater : Floater
        Hull shape.
    immersion : float
        Depth of the floater centre below the calm surface [m], positive down.
    water_depth : float
        Water depth [m]; ``numpy.inf`` for deep water.
    omega : array_like, optional
        Angular frequencies [rad/s], array of shape (n_omega,), positive, strictly
        increasing; default :data:`DEFAULT_OMEGA` (0.025-3.0 rad/s, 120 values).
    panel_size : float, optional
        Target panel size [m]; default :func:`default_panel_size` of the floater, the
        highest frequency asked for and ``water_depth``: the smaller of six panels per
        wavelength and 0.152 x the largest radius (1.14 m for the 7.5 m sphere up to 3
        rad/s: 882 hull + 294 lid panels half immersed). A panel size coarser than that
        default is used, with a warning; the default never warns.
    rho : float
        Water density [kg/m^3].
    g : float
        Gravitational acceleration [m/s^2].
    lid : bool
        Irregular-frequency removal lid at ``z = 0`` for surface-piercing bodies.
    cache_dir : str or path-like, optional
        Directory of the disk cache; default :func:`default_cache_dir`.
    use_cache : bool
        Read and write the cache (False always recomputes and writes nothing).

    Returns
    -------
    xarray.Dataset
        Coordinates ``omega`` (n_omega,) [rad/s] and ``dof`` = ["surge", "heave"];
        variables ``added_mass`` (omega, dof) [kg], ``radiation_damping`` (omega, dof)
        [N s/m], ``excitation_force``, ``froude_krylov_force``, ``diffraction_force``
        (omega, dof) complex [N/m] per unit wave amplitude in moorfat's exp(+i w t)
        convention (waves towards +x, phase relative to the incident elevation at the
        body axis), ``added_mass_inf_bem`` (dof,) [kg] (capytaine's omega = inf
        radiation problem, raw). Attributes: ``rho``, ``g``, ``water_depth``,
        ``immersion``, ``floater`` (JSON), ``n_panels``, ``n_lid_panels``, ``lid``,
        ``mesh_clearance`` [m], ``panel_size`` [m], ``n_theta``,
        ``surface_piercing``, ``capytaine_version``, ``phase_convention``,
        ``cache_key``, ``schema_version``, ``bem_seconds``.

    Raises
    ------
    InputError
        For a non-positive depth, density or gravity, bad frequencies or panel size, an
        immersion that puts the floater out of the water or into the seabed.

    Notes
    -----
    For an axisymmetric body the surge-heave coupling terms vanish, so only the diagonal
    terms are returned. The surge dof is a translation (centre of rotation irrelevant).
    """
    if not isinstance(floater, Floater):
        raise InputError("must be a moorfat.model.geometry.Floater", key="floater", value=type(floater).__name__)
    try:
        wd = float(water_depth)
    except (TypeError, ValueError):
        raise InputError("must be a positive depth [m] or numpy.inf", key="water_depth", value=water_depth) from None
    if not (wd > 0) or math.isnan(wd):
        raise InputError("must be a positive depth [m] or numpy.inf", key="water_depth", value=water_depth)
    rho = check_positive("rho", rho, "a positive finite density [kg/m^3]")
    g = check_positive("g", g, "a positive finite acceleration [m/s^2]")
    w = DEFAULT_OMEGA.copy() if omega is None else _check_omega(omega)
    if not isinstance(lid, (bool, np.bool_)):
        raise InputError("must be True or False", key="lid", value=lid)
    lid = bool(lid)

    rule = default_panel_size(floater, omega_max=float(w[-1]), water_depth=wd, g=g)
    mesh = build_mesh(floater, immersion=immersion, panel_size=rule if panel_size is None else panel_size, lid=lid)
    immersion = float(immersion)
    bottom_depth = immersion - floater.z_bottom + mesh.clearance
    if math.isfinite(wd) and bottom_depth >= wd:
        raise InputError(
            f"puts the floater bottom at {bottom_depth:.3f} m depth, at or below the seabed "
            f"(water_depth = {wd} m); allowed immersion < {wd + floater.z_bottom - mesh.clearance:.3f} m",
            key="immersion",
            value=immersion,
        )
    if mesh.panel_size > rule * (1 + 1e-3):
        wave = 2 * math.pi / float(wavenumber(float(w[-1]), depth=wd, g=g)) / PANELS_PER_WAVELENGTH
        logger.warning(
            "panel size %.4g m is coarser than the default %.4g m of this body and band (the smaller of %.4g m, %g "
            "panels per wavelength at omega = %.3f rad/s, and %.4g m, %g x the largest radius); its coefficients "
            "may be less accurate than the default mesh's",
            mesh.panel_size, rule, wave, PANELS_PER_WAVELENGTH, w[-1],
            PANEL_SIZE_RADIUS_FRACTION * float(floater.max_radius), PANEL_SIZE_RADIUS_FRACTION,
        )

    key = cache_key(
        floater, immersion=immersion, water_depth=wd, omega=w, panel_size=mesh.panel_size, rho=rho, g=g, lid=lid
    )
    path = Path(cache_dir).expanduser() if cache_dir is not None else default_cache_dir()
    path = path / f"bem_{key[:32]}.nc"
    if use_cache and path.exists():
        ds = _read(path)
        if ds is not None and ds.attrs.get("cache_key") == key:
            logger.debug("BEM cache hit %s", path)
            return ds

    t0 = time.perf_counter()
    arrays = run_bem(mesh, omega=w, water_depth=wd, rho=rho, g=g)
    elapsed = time.perf_counter() - t0
    logger.info(
        "BEM: %d hull + %d lid panels, %d frequencies in %.2f s", mesh.n_panels, mesh.n_lid_panels, len(w), elapsed
    )
    ds = _assemble(arrays, w)
    ds.attrs.update(
        {
            "title": "moorfat BEM hydrodynamic coefficients",
            "rho": rho,
            "g": g,
            "water_depth": wd,
            "immersion": immersion,
            "floater": json.dumps(floater.key(), sort_keys=True),
            "n_panels": mesh.n_panels,
            "n_lid_panels": mesh.n_lid_panels,
            "n_theta": mesh.n_theta,
            "panel_size": mesh.panel_size,
            "lid": bool(mesh.lid is not None),
            "surface_piercing": bool(mesh.surface_piercing),
            "mesh_clearance": mesh.clearance,
            "capytaine_version": _capytaine_version(),
            "phase_convention": PHASE_CONVENTION,
            "wave_direction": "towards +x (capytaine wave_direction = 0)",
            "schema_version": SCHEMA_VERSION,
            "cache_key": key,
            "bem_seconds": float(elapsed),
        }
    )
    if use_cache:
        try:
            atomic_write(path, lambda tmp: _to_file(ds).to_netcdf(tmp, engine="h5netcdf"))
        except InputError as exc:  # a cache directory that cannot be written: the coefficients are still returned
            logger.warning("could not write BEM cache file %s (%s)", path, exc)
    return ds


def _assemble(arrays: dict[str, np.ndarray], omega: np.ndarray) -> xr.Dataset:
    dims = ("omega", "dof")
    data = {name: (dims, arrays[name]) for name in ("added_mass", "radiation_damping", *_COMPLEX_VARS)}
    data["added_mass_inf_bem"] = (("dof",), arrays["added_mass_inf_bem"])
    ds = xr.Dataset(data, coords={"omega": np.asarray(omega, dtype=float), "dof": list(DOFS)})
    for name, (units, long_name) in _VAR_META.items():
        ds[name].attrs.update(units=units, long_name=long_name)
    return ds


# ========================================================================== benchmark
def benchmark_bem(
    floater: Floater | None = None,
    *,
    immersion: float = 0.0,
    water_depth: float = 60.0,
    omega: Any = None,
    panel_size: float | None = None,
    cache_dir: str | os.PathLike | None = None,
) -> dict[str, float]:
    """Time one uncached BEM solve and one cache hit.

    Parameters
    ----------
    floater : Floater, optional
        Default: the study's 7.5 m sphere.
    immersion, water_depth : float
        [m], as in :func:`solve_bem`.
    omega : array_like, optional
        Frequencies [rad/s], default 20 values from 0.1 to 2.0 rad/s.
    panel_size : float, optional
        [m], default :func:`default_panel_size` (1.14 m for the 7.5 m sphere).
    cache_dir : path-like, optional
        Cache directory for the cache-hit timing (default: a temporary directory that is
        removed afterwards).

    Returns
    -------
    dict
        ``n_omega``, ``n_panels``, ``n_lid_panels``, ``solve_seconds`` [s],
        ``seconds_per_frequency`` [s], ``cache_hit_seconds`` [s].
    """
    fl = floater if floater is not None else Floater("sphere", radius=7.5)
    w = np.linspace(0.1, 2.0, 20) if omega is None else _check_omega(omega)
    with tempfile.TemporaryDirectory() as tmp:
        cdir = cache_dir if cache_dir is not None else tmp
        _solver()  # exclude one-off solver construction
        t0 = time.perf_counter()
        ds = solve_bem(fl, immersion=immersion, water_depth=water_depth, omega=w, panel_size=panel_size,
                       cache_dir=cdir, use_cache=True)
        t1 = time.perf_counter()
        solve_bem(fl, immersion=immersion, water_depth=water_depth, omega=w, panel_size=panel_size,
                  cache_dir=cdir, use_cache=True)
        t2 = time.perf_counter()
    return {
        "n_omega": float(len(w)),
        "n_panels": float(ds.attrs["n_panels"]),
        "n_lid_panels": float(ds.attrs["n_lid_panels"]),
        "solve_seconds": t1 - t0,
        "seconds_per_frequency": (t1 - t0) / len(w),
        "cache_hit_seconds": t2 - t1,
    }
