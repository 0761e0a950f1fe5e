"""Hydrodynamic coefficients of any hull from BEM result files: capytaine, WAMIT, Nemoh.

:func:`read_bem_file` reads a BEM result and returns the dataset contract of
:func:`moorfat.hydro.bem.solve_bem`, so :func:`moorfat.hydro.radiation.hydro_model` builds
the time-domain model from it unchanged:

=========================  ==================  =====================================
variable                   dims                units
=========================  ==================  =====================================
``added_mass``             (omega, dof)        kg
``radiation_damping``      (omega, dof)        N s/m
``excitation_force``       (omega, dof)        N/m, complex, exp(+i w t)
``added_mass_inf_bem``     (dof,)              kg, where the file gives omega = inf
``hydrostatic_stiffness``  (dof,)              N/m (C11, C33), where the file gives it
``froude_krylov_force``,   (omega, dof)        N/m, complex, where the file gives them
``diffraction_force``
=========================  ==================  =====================================

with ``dof = ["surge", "heave"]`` (the diagonal terms) and the heading 0 (waves towards
+x). Attributes: ``source_files`` (JSON: role, name and SHA-256 of every file read),
``content_hash`` (:func:`content_hash`), ``format``, ``rho``, ``g``, ``water_depth``
(``nan`` where the file does not say), ``length_scale`` (WAMIT), ``phase_convention``,
``conversion``.

Formats and conversions (moorfat: SI, ``Re[X exp(+i w t)]``, phase relative to the
incident elevation at the body's vertical axis ``x = y = 0``)
---------------------------------------------------------------------------------

``capytaine``
    A NetCDF file of :func:`capytaine.assemble_dataset` as written by
    ``capytaine.io.xarray.save_dataset_as_netcdf`` / ``export_dataset`` (complex
    values split over a ``complex = [re, im]`` dimension by ``separate_complex_values``).
    Dimensional SI; capytaine's ``exp(-i w t)`` amplitudes are complex-conjugated (the
    same boundary as :mod:`moorfat.hydro.bem`). ``omega = inf`` rows give
    ``added_mass_inf_bem``, ``omega = 0`` rows are left out. Degrees of freedom
    ``Surge`` and ``Heave``; ``rho``, ``g`` and ``water_depth`` are read from the file;
    see :mod:`moorfat.hydro.io_capytaine`.
``wamit``
    ``NAME.1`` (added mass, damping), ``NAME.3`` (diffraction exciting force; ``NAME.2``,
    Haskind, if there is no ``.3``) and, if present, ``NAME.hst`` (hydrostatics), see
    :mod:`moorfat.hydro.io_wamit`. Nondimensional (WAMIT User Manual v7.4, ch. 3 and 5):
    ``A = rho L^3 Abar``, ``B = rho L^3 w Bbar``, ``X = rho g L^2 Xbar`` per metre of
    wave amplitude, ``C33 = rho g L^2 Cbar33`` with ``L`` = ULEN
    (``hydrodynamics.length_scale``) and ``rho``, ``g`` of the device. WAMIT's phasors are
    already ``exp(+i w t)`` relative to the incident elevation at ``X = Y = 0`` (manual
    eq. 3.1-3.2): no conjugation. The first column is the wave period (WAMIT's default
    output); ``PER = 0`` rows give ``added_mass_inf_bem``, ``PER < 0`` (infinite period)
    rows are left out.
``nemoh``
    ``results/RadiationCoefficients.tec`` and ``results/ExcitationForce.tec`` of Nemoh's
    post-processor and, if present, ``mesh/KH.dat`` and ``Nemoh.cal`` of the project, see
    :mod:`moorfat.hydro.io_nemoh`. Dimensional SI, phase in radians (the source writes
    ``ATAN2``), Nemoh's ``exp(-i w t)`` amplitudes are conjugated.

Every reader checks the frequency grid (finite, positive, strictly monotonic, at least
:data:`MIN_FREQUENCIES` values) and the heading 0 and refuses a file with one
:class:`moorfat.errors.InputError` naming it and what is wrong; :func:`check_device`
holds the file against the device (density, gravity, depth, and the heave hydrostatic
stiffness against ``rho g S`` of the device's waterplane: a wrong WAMIT length scale
shows there). :func:`moorfat.inputs.config.file_hydrodynamics` is the configuration's side (``[hydrodynamics] file``; the
rules across ``[device]`` and ``[hydrodynamics]`` of a file hull are
:func:`moorfat.inputs.validation.file_hull_problems`'s); :func:`model_key`
and :func:`keyed_section` put the content hash, not the path, into the keys.

The readers and this module share :mod:`moorfat.hydro.io_common` (:func:`bad_file`, the
frequency grid's rules and :func:`~moorfat.hydro.io_common.assemble`, the checked dataset);
the readers never import this module, which dispatches to them.
"""

from __future__ import annotations

import functools
import hashlib
import json
import logging
import math
import os
from pathlib import Path
from typing import Any, Mapping

import xarray as xr

from ..constants import G, RHO
from ..errors import InputError
from .io_common import MIN_FREQUENCIES, assemble, bad_file

logger = logging.getLogger(__name__)

__all__ = ["FORMATS", "MIN_FREQUENCIES", "STIFFNESS_TOLERANCE", "PHASE_CONVENTION", "infer_format",
           "file_set", "content_hash", "read_bem_file", "check_device",
           "check_format", "model_key", "keyed_section", "bad_file"]

#: The formats read, by ``[hydrodynamics] format``.
FORMATS: tuple[str, ...] = ("capytaine", "wamit", "nemoh")
_EXTENSIONS = {".nc": "capytaine", ".nc4": "capytaine", ".h5": "capytaine", ".1": "wamit", ".2": "wamit",
               ".3": "wamit", ".hst": "wamit", ".tec": "nemoh"}
#: Allowed relative difference of the file's heave hydrostatic stiffness from ``rho g S``
#: of the device. A panel mesh's waterline is a polygon (a 24-sided one holds 1.1 % less
#: area than its circle; the 2.5 m sphere mesh's C33 is 1.8 % low), while a WAMIT length
#: scale off by a factor f scales C33 by f^2 (+21 % for 10 %).
STIFFNESS_TOLERANCE = 0.10
#: Without a hydrostatic stiffness in the file, the heave excitation at the lowest
#: frequency is held against its long-wave limit ``rho g S`` when ``k d`` <= this, with
#: ``d`` the larger of the waterplane's radius ``sqrt(S / pi)`` and the hull's mean depth
#: ``V / S`` (the Froude-Krylov heave force is ``rho g`` times the waterplane integral of
#: ``exp(i k x)`` less the pressure's decay over the draft, each within ``k d`` of 1) ...
LONG_WAVE_KD = 0.2
#: ... within this relative tolerance (the 7.5 m hemisphere's is 3 % low at k d = 0.03).
LONG_WAVE_TOLERANCE = 0.25
#: Allowed relative difference of the file's density, gravity and finite depth from the device's.
ENVIRONMENT_TOLERANCE = 1e-6

PHASE_CONVENTION = (
    "exp(+i w t): F(t) = |F| a cos(w t + angle(F)) for a regular wave of amplitude a travelling towards +x "
    "whose elevation at the body axis is a cos(w t)"
)
_CONVERSION = {
    "capytaine": "dimensional SI; capytaine's exp(-i w t) amplitudes complex-conjugated",
    "wamit": "A = rho L^3 Abar, B = rho L^3 w Bbar, X = rho g L^2 Xbar, C33 = rho g L^2 Cbar33 (L = ULEN); "
             "WAMIT phasors are exp(+i w t): not conjugated",
    "nemoh": "dimensional SI, phase in radians; Nemoh's exp(-i w t) amplitudes complex-conjugated",
}


# ============================================================================ files
def infer_format(path: str | os.PathLike) -> str:
    """Format of a BEM file from its extension (``.nc`` capytaine, ``.1 .2 .3 .hst`` WAMIT, ``.tec`` Nemoh).

    Raises
    ------
    InputError
        For an extension of none of them (give ``[hydrodynamics] format``).
    """
    ext = Path(path).suffix.lower()
    if ext not in _EXTENSIONS:
        raise InputError(f"cannot tell the format of {Path(path).name!r} from its extension; give "
                         f"hydrodynamics.format ({', '.join(FORMATS)})", key="hydrodynamics.format", value=None,
                         rule="bem-format")
    return _EXTENSIONS[ext]


def check_format(fmt: str | None, path: Path) -> str:
    """The format of a BEM file: ``fmt`` checked against :data:`FORMATS`, or inferred from ``path``."""
    fmt = infer_format(path) if fmt is None else fmt
    if fmt not in FORMATS:
        raise InputError(f"allowed: {', '.join(FORMATS)}", key="hydrodynamics.format", value=fmt, rule="choice")
    return fmt


def file_set(path: str | os.PathLike, format: str | None = None) -> list[tuple[str, Path]]:
    """The files of one BEM result that are read, as ``(role, path)``, required ones first.

    ``path`` is any file of the set (``NAME.1`` or ``NAME.3`` of WAMIT, either ``.tec`` of
    Nemoh). Optional files that do not exist are left out.

    Raises
    ------
    InputError
        If a required file does not exist.
    """
    p = Path(path)
    fmt = check_format(format, p)
    if fmt == "capytaine":
        files = [("dataset", p)]
    elif fmt == "wamit":
        from .io_wamit import wamit_files

        files = wamit_files(p)
    else:
        from .io_nemoh import nemoh_files

        files = nemoh_files(p)
    for role, f in files:
        if not f.is_file():
            raise bad_file(f, f"BEM file not found (the {fmt} {role})", rule="file")
    return files


def _stat(files: list[tuple[str, Path]]) -> tuple:
    out = []
    for role, f in files:
        st = f.stat()
        out.append((role, str(f.resolve()), st.st_size, st.st_mtime_ns))
    return tuple(out)


@functools.lru_cache(maxsize=32)
def _hash_of(stat: tuple) -> str:
    digests = [(role, Path(name).name, hashlib.sha256(Path(name).read_bytes()).hexdigest())
               for role, name, _, _ in stat]
    if len(digests) == 1:
        return "sha256:" + digests[0][2]
    return "sha256:" + hashlib.sha256(json.dumps([(r, d) for r, _, d in digests]).encode()).hexdigest()


def content_hash(path: str | os.PathLike, format: str | None = None) -> str:
    """``"sha256:..."`` of the content of a BEM result (the model key of a file-based model).

    One file: the SHA-256 of its bytes. A set (WAMIT, Nemoh): the SHA-256 of the JSON list
    of ``[role, SHA-256 of the file]`` of :func:`file_set`. Names and paths do not enter.
    Memoised on the files' size and modification time.
    """
    return _hash_of(_stat(file_set(path, format)))


def _source_files(files: list[tuple[str, Path]]) -> str:
    return json.dumps([{"role": r, "name": f.name, "sha256": hashlib.sha256(f.read_bytes()).hexdigest()}
                       for r, f in files])


# ============================================================================ reading
def read_bem_file(path: str | os.PathLike, *, format: str | None = None, rho: float = RHO, g: float = G,
                  length_scale: float = 1.0) -> xr.Dataset:
    """Surge and heave coefficients of a BEM result file, in the contract of ``solve_bem``.

    Parameters
    ----------
    path : str or path-like
        The file (any file of a WAMIT or Nemoh set).
    format : str, optional
        ``"capytaine"``, ``"wamit"`` or ``"nemoh"``; default from the extension
        (:func:`infer_format`).
    rho, g : float
        Density [kg/m^3] and gravity [m/s^2] that dimensionalise WAMIT's coefficients
        (capytaine and Nemoh files carry their own).
    length_scale : float
        WAMIT's ULEN [m] (only for ``"wamit"``).

    Returns
    -------
    xarray.Dataset
        See the module docstring; frequencies sorted increasing.

    Raises
    ------
    InputError
        A missing or unreadable file, a missing surge or heave term, no heading 0, or a
        frequency grid that is not finite, positive and strictly monotonic or has fewer
        than :data:`MIN_FREQUENCIES` values.
    """
    files = file_set(path, format)
    fmt = check_format(format, Path(path))
    if fmt != "wamit" and length_scale != 1.0:
        raise InputError("only WAMIT files are nondimensional; length_scale applies to format = \"wamit\"",
                         key="hydrodynamics.length_scale", value=length_scale, rule="bem-file")
    stat = _stat(files)
    ds = _read_cached(stat, fmt, float(rho), float(g), float(length_scale))
    return ds.copy(deep=True)


@functools.lru_cache(maxsize=8)
def _read_cached(stat: tuple, fmt: str, rho: float, g: float, length_scale: float) -> xr.Dataset:
    files = [(role, Path(name)) for role, name, _, _ in stat]
    main = files[0][1]
    try:
        if fmt == "capytaine":
            from .io_capytaine import read_capytaine

            data = read_capytaine(main)
        elif fmt == "wamit":
            from .io_wamit import read_wamit

            if not (math.isfinite(length_scale) and length_scale > 0):
                raise InputError("must be a positive length [m] (WAMIT's ULEN)", key="hydrodynamics.length_scale",
                                 value=length_scale, rule="range")
            data = read_wamit(dict(files), rho=rho, g=g, length_scale=length_scale)
        else:
            from .io_nemoh import read_nemoh

            data = read_nemoh(dict(files))
    except InputError:
        raise
    except (OSError, ValueError, KeyError, IndexError, TypeError) as exc:
        raise bad_file(main, f"cannot be read as a {fmt} BEM result ({type(exc).__name__}: {exc})") from None
    ds = assemble(data, main)
    ds.attrs.update({
        "format": fmt, "source_files": _source_files(files), "content_hash": _hash_of(stat),
        "phase_convention": PHASE_CONVENTION, "conversion": _CONVERSION[fmt],
        "wave_direction": "towards +x (heading 0)",
    })
    if fmt == "wamit":
        ds.attrs["length_scale"] = length_scale
    logger.debug("BEM file %s (%s): %d frequencies %.4g..%.4g rad/s", main, fmt, ds.sizes["omega"],
                 float(ds.omega[0]), float(ds.omega[-1]))
    return ds


# ============================================================================ device and keys
def check_device(ds: xr.Dataset, point: Any) -> list:
    """Problems of a file's coefficients against the operating point they are used at.

    Density and gravity must equal the water's (capytaine, Nemoh: the file's own; to
    :data:`ENVIRONMENT_TOLERANCE`), a finite water depth of the file the point's; the
    file's heave hydrostatic stiffness must be ``rho g S`` of the device's waterplane at
    its equilibrium immersion within :data:`STIFFNESS_TOLERANCE` (without one, the heave
    excitation at the lowest frequency its long-wave limit ``rho g S`` within
    :data:`LONG_WAVE_TOLERANCE`, when that frequency is long-wave): a WAMIT length scale
    or a hull that is not the device's fails here.

    Parameters
    ----------
    ds : xarray.Dataset
        The file's coefficients (:func:`read_bem_file`).
    point : moorfat.model.statics.OperatingPoint
        The device in its water.

    Returns
    -------
    list of moorfat.errors.Problem
        Keys ``environment.rho``, ``environment.g``, ``environment.water_depth`` (the
        water) or the hull's and the length scale's.
    """
    from ..waves.resource import wavenumber
    from ..errors import Problem

    name = json.loads(ds.attrs["source_files"])[0]["name"]
    fmt = ds.attrs["format"]
    device = point.device
    out = []
    if fmt != "wamit":
        for key in ("rho", "g"):
            mine, theirs = float(getattr(point, key)), float(ds.attrs[key])
            if math.isfinite(theirs) and abs(theirs / mine - 1) > ENVIRONMENT_TOLERANCE:
                out.append(Problem(f"{name} was computed with {key} = {theirs:g}; the water has {mine:g} (set "
                                   f"environment.{key} = {theirs:g} or recompute the coefficients)",
                                   f"environment.{key}", mine, "bem-environment"))
    depth = float(ds.attrs["water_depth"])
    if math.isfinite(depth) and abs(depth / point.water_depth - 1) > ENVIRONMENT_TOLERANCE:
        out.append(Problem(f"{name} was computed for a water depth of {depth:g} m; the device stands in "
                           f"{point.water_depth:g} m (finite-depth coefficients hold at their depth)",
                           "environment.water_depth", point.water_depth, "bem-environment"))
    if math.isinf(depth) and depth > 0:
        logger.info("%s holds deep-water coefficients; used at the device's depth of %g m", name, point.water_depth)
    if device.floater.kind == "file" and abs(point.immersion) > 1e-6 * device.floater.draft:
        logger.warning("%s: the mass and pretension float the file hull %.3g m %s its design waterline; the "
                       "coefficients (computed at that waterline) are used unchanged", name,
                       abs(point.immersion), "below" if point.immersion > 0 else "above")
    s = float(device.floater.waterplane_area_at(point.immersion))
    rho_g_s = float(point.rho * point.g * s)
    length_key = "hydrodynamics.length_scale" if fmt == "wamit" else None
    hull_key = "device.waterplane_area" if device.floater.kind == "file" else "device.floater"
    scale = float(ds.attrs.get("length_scale", 1.0))
    if s <= 0:
        return out
    if "hydrostatic_stiffness" in ds:
        c33 = float(ds["hydrostatic_stiffness"].sel(dof="heave"))
        ratio = c33 / rho_g_s
        if not abs(ratio - 1) <= STIFFNESS_TOLERANCE:
            what = f"heave hydrostatic stiffness C33 = {c33:.6g} N/m"
            out.append(_statics_problem(name, what, ratio, STIFFNESS_TOLERANCE, rho_g_s, s, scale, length_key,
                                        hull_key, device))
        return out
    size = max(math.sqrt(s / math.pi), float(point.displaced_volume) / s)
    w0 = float(ds.omega[0])
    k0 = float(wavenumber(w0, depth=point.water_depth, g=point.g))
    if k0 * size <= LONG_WAVE_KD:
        f3 = abs(complex(ds["excitation_force"].sel(dof="heave").isel(omega=0)))
        ratio = f3 / rho_g_s
        if not abs(ratio - 1) <= LONG_WAVE_TOLERANCE:
            what = f"heave excitation at its lowest frequency, {w0:.4g} rad/s (long waves, k d = {k0 * size:.3g}), " \
                   f"{f3:.6g} N/m"
            out.append(_statics_problem(name, what, ratio, LONG_WAVE_TOLERANCE, rho_g_s, s, scale, length_key,
                                        hull_key, device))
    else:
        logger.warning("%s gives no hydrostatic stiffness and its lowest frequency %.4g rad/s is not a long wave: "
                       "its scale against the device's waterplane (%.6g m^2) is not checked", name, w0, s)
    return out


def _statics_problem(name: str, what: str, ratio: float, tolerance: float, rho_g_s: float, s: float, scale: float,
                     length_key: str | None, hull_key: str, device: Any):
    from ..errors import Problem

    text = f"{name}: the {what} is {ratio:.4g} x rho g S = {rho_g_s:.6g} N/m of the device's waterplane " \
           f"(S = {s:.6g} m^2; allowed within {tolerance:.0%})"
    if length_key is not None and ratio > 0:
        fit = scale / math.sqrt(ratio)
        return Problem(f"{text}: the WAMIT length scale is wrong (the value that matches is {fit:.4g} m) or the "
                       "files are not this hull's", length_key, scale, "bem-length-scale")
    return Problem(f"{text}: the file is not this hull's", hull_key,
                   getattr(device.floater, "waterplane_area", device.floater.kind), "bem-statics")


def model_key(hydrodynamics: Mapping[str, Any], *, rho: float, g: float) -> dict[str, Any]:
    """What a file-based model depends on: the content hash, the format, WAMIT's scale, rho, g."""
    fmt = hydrodynamics.get("format")
    return {"bem_file": content_hash(hydrodynamics["file"], fmt), "format": fmt,
            "length_scale": repr(float(hydrodynamics.get("length_scale", 1.0))),
            "rho": repr(float(rho)), "g": repr(float(g))}


def keyed_section(hydrodynamics: Mapping[str, Any]) -> dict[str, Any]:
    """A ``[hydrodynamics]`` table with its file's path replaced by its content hash (record keys)."""
    out = dict(hydrodynamics)
    if "file" in out:
        try:
            out["file"] = content_hash(out["file"], out.get("format"))
        except InputError:
            out["file"] = f"missing:{out['file']}"
    return out


# ============================================================================ configuration
