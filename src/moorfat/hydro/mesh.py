"""Rotation-symmetric BEM meshes of axisymmetric floaters (the input of :mod:`moorfat.hydro.bem`).

The hull's meridian is clipped at the calm free surface, resampled to a target panel size
(corners kept) and revolved into a capytaine ``RotationSymmetricMesh`` whose wedge is one
column of panels, each symmetric about the wedge's bisector (the symmetries
:mod:`moorfat.hydro.engine` uses); surface-piercing hulls get a lid on the waterplane for
the removal of irregular frequencies.

Mesh defaults
-------------
``panel_size=None`` uses :func:`default_panel_size`, the one rule of the default mesh
(the BEM, its memory estimate in :mod:`moorfat.inputs.budget` and the record keys of
:mod:`moorfat.sim.record` all call it): the smaller of

* :data:`PANELS_PER_WAVELENGTH` = 6 panels per wavelength at the highest frequency
  ``omega_max`` of the grid, the wavelength from the finite-depth dispersion relation
  ``omega^2 = g k tanh(k h)`` at the water depth (the same wavelength the BEM solves
  with; deep water ``2 pi g / omega^2`` when ``h`` is large), and
* :data:`PANEL_SIZE_RADIUS_FRACTION` = 0.152 x the body's largest radius.

The fraction is the resolution of the validated mesh of the half-immersed 7.5 m sphere
(0.152 x 7.5 m = 1.14 m, the former constant default; the wavelength term is 1.1414 m
at 3 rad/s in deep water), so any body is meshed at least that finely relative to its
size, and the wavelength term takes over when the band reaches waves shorter than
0.91 body radii. The bundled 7.5 m sphere and chamfered cylinder (``omega_max`` = 3
rad/s) get exactly 1.14 m; a 1:33 model of the sphere (radius 0.227 m, ``omega_max`` =
17 rad/s) gets 0.0345 m (the wavelength term is 0.0355 m).

``panel_size`` is the panel width around the widest circumference and the lid's
radial step; the meridian is panelled :data:`MERIDIAN_REFINEMENT` = 2 times finer
(0.57 m at 1.14 m). For the study's half-immersed 7.5 m sphere this gives 21 x 42 = 882
hull panels and 7 x 42 = 294 lid panels (about 0.025 s per frequency on the 2-core
development machine; a cache hit takes about 0.05 s). Against Hulme (1982) this mesh is
within 2 % in heave and 4 % in surge (constant-panel BEM converges to first order in the
panel size and over-predicts slightly). A panel size given coarser than the rule is used
as given; :func:`moorfat.hydro.bem.solve_bem` logs a warning for it.

A floater whose top touches (or nearly touches) the calm surface, e.g. the study's sphere
at ``immersion = radius``, is a degenerate BEM problem (the coefficients jump between
neighbouring frequencies). Its mesh is moved down so that the top sits
:data:`TOP_CLEARANCE_FRACTION` x its largest radius (0.5625 m for the 7.5 m sphere)
below the surface; a warning is logged and the shift is recorded in the attribute
``mesh_clearance`` [m].
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..constants import G
from ..errors import InputError
from ..model.geometry import Floater
from ..waves.resource import wavenumber

logger = logging.getLogger(__name__)

__all__ = ["BEMMesh", "build_mesh", "default_panel_size", "MERIDIAN_REFINEMENT", "PANELS_PER_WAVELENGTH",
           "PANEL_SIZE_RADIUS_FRACTION", "TOP_CLEARANCE_FRACTION"]

#: Panels per wavelength at the highest frequency of the BEM grid (default mesh; a given
#: panel size coarser than this is warned about).
PANELS_PER_WAVELENGTH: float = 6.0

#: Largest default panel size as a fraction of the body's largest radius [-]: the
#: resolution of the validated default mesh of the 7.5 m sphere, 1.14 m / 7.5 m (0.152 x
#: 7.5 is exactly 1.14 in floating point, so the bundled 7.5 m devices keep that mesh).
PANEL_SIZE_RADIUS_FRACTION: float = 0.152

#: The meridian is panelled this many times finer than the circumference: heave and
#: surge only excite the smooth azimuthal modes cos(0 theta) and cos(theta), and a
#: convergence study on the hemisphere (Hulme 1982) showed that the error comes from the
#: meridian resolution (doubling the azimuthal count changed A33 by < 0.1 %, doubling the
#: meridian count halved the error).
MERIDIAN_REFINEMENT: int = 2

#: Clearance of a floater whose top touches the calm surface, as a fraction of its
#: largest radius (0.5625 m for the 7.5 m sphere). A top within this distance of the
#: surface (above or below) is moved down to exactly this depth. The coefficients of a
#: sphere just below the surface depend strongly on the gap (the peak heave damping of
#: the 7.5 m sphere at 60 m depth is 2.3e6, 1.9e6 and 1.3e6 N s/m for gaps of 0.29,
#: 0.57 and 1.14 m), so the value is a fixed, geometry-based modelling choice, not a
#: mesh parameter; at this gap the default mesh is converged to 0.4 %.
TOP_CLEARANCE_FRACTION: float = 0.075

@dataclass(frozen=True)
class BEMMesh:
    """Rotation-symmetric BEM mesh of an axisymmetric floater (world frame, z up, z = 0 calm surface).

    Attributes
    ----------
    hull : capytaine.meshes.symmetric_meshes.RotationSymmetricMesh
        Wetted hull.
    lid : RotationSymmetricMesh or None
        Lid at ``z = 0`` inside the waterline (surface-piercing bodies with ``lid=True``).
    profile : numpy.ndarray
        Resampled immersed meridian, array of shape (n_points, 2): ``r``, ``z`` [m], world
        frame, ordered from the bottom to the top (waterline or top of a submerged body).
    n_theta : int
        Number of panels around the axis.
    clearance : float
        Downward shift applied to a body whose top touches the surface [m] (0 otherwise).
    panel_size : float
        Target panel size used [m].
    surface_piercing : bool
        True when the hull crosses the calm surface.
    """

    hull: Any
    lid: Any
    profile: np.ndarray
    n_theta: int
    clearance: float
    panel_size: float
    surface_piercing: bool

    @property
    def n_panels(self) -> int:
        """Number of hull panels."""
        return int(self.hull.nb_faces)

    @property
    def n_lid_panels(self) -> int:
        """Number of lid panels (0 without a lid)."""
        return 0 if self.lid is None else int(self.lid.nb_faces)

    def floating_body(self) -> Any:
        """capytaine ``FloatingBody`` with the surge and heave dofs (centre of mass at the origin)."""
        import capytaine as cpt

        return cpt.FloatingBody(
            mesh=self.hull,
            lid_mesh=self.lid,
            dofs=cpt.rigid_body_dofs(only=["Surge", "Heave"]),
            center_of_mass=(0.0, 0.0, 0.0),
            name="moorfat_floater",
        )


def check_positive(name: str, value: Any, allowed: str) -> float:
    """``value`` as a positive finite float; else an InputError naming ``name`` and what is ``allowed``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"must be {allowed}", key=name, value=value) from None
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"must be {allowed}", key=name, value=value)
    return v


def _split_at_corners(pts: np.ndarray, angle_deg: float = 15.0) -> list[np.ndarray]:
    """Split a polyline into smooth pieces at vertices where it turns by more than ``angle_deg``."""
    seg = np.diff(pts, axis=0)
    keep = np.linalg.norm(seg, axis=1) > 1e-12
    pts = np.vstack([pts[:1], pts[1:][keep]])
    if len(pts) < 3:
        return [pts]
    seg = np.diff(pts, axis=0)
    ang = np.arctan2(seg[:, 1], seg[:, 0])
    turn = np.abs((np.diff(ang) + np.pi) % (2 * np.pi) - np.pi)
    cut = [0] + [i + 1 for i in np.nonzero(turn > math.radians(angle_deg))[0]] + [len(pts) - 1]
    return [pts[a : b + 1] for a, b in zip(cut[:-1], cut[1:]) if b > a]


def _resample(piece: np.ndarray, ds: float) -> np.ndarray:
    """Resample a smooth polyline at (nearly) uniform arc length, at least one segment."""
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(piece, axis=0), axis=1))])
    n = max(1, int(math.ceil(s[-1] / ds - 1e-9)))
    t = np.linspace(0.0, s[-1], n + 1)
    return np.column_stack([np.interp(t, s, piece[:, 0]), np.interp(t, s, piece[:, 1])])


def _clip_below(pts: np.ndarray, z_cut: float) -> np.ndarray:
    """Part of a bottom-to-top profile with ``z <= z_cut`` (interpolating the crossing)."""
    out = [pts[0]] if pts[0, 1] <= z_cut else []
    for p0, p1 in zip(pts[:-1], pts[1:]):
        if p1[1] <= z_cut:
            if p0[1] > z_cut:  # re-entering (not expected for z non-decreasing profiles)
                t = (z_cut - p0[1]) / (p1[1] - p0[1])
                out.append(p0 + t * (p1 - p0))
            out.append(p1)
        elif p0[1] < z_cut:
            t = (z_cut - p0[1]) / (p1[1] - p0[1])
            out.append(p0 + t * (p1 - p0))
            break
        else:
            break
    return np.asarray(out, dtype=float)


def _wedge_mesh(points: np.ndarray, n_theta: int) -> Any:
    """Rotation-symmetric mesh whose wedge is one column of panels: the polyline ``points``
    (shape (n, 3), in the plane y = 0) and its copy rotated by ``2 pi / n_theta`` about z.

    Faces ``(i, i+n, i+n+1, i+1)``; each panel is symmetric about the wedge's bisector
    (the symmetry :mod:`moorfat.hydro.engine` uses).
    """
    from capytaine.meshes.meshes import Mesh
    from capytaine.meshes.symmetric_meshes import RotationSymmetricMesh

    c, s = math.cos(2 * math.pi / n_theta), math.sin(2 * math.pi / n_theta)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    verts = np.concatenate([points, points @ rot.T])
    n = len(points)
    faces = np.array([(i, i + n, i + n + 1, i + 1) for i in range(n - 1)])
    return RotationSymmetricMesh(wedge=Mesh(vertices=verts, faces=faces), n=n_theta)


def _revolve(profile: np.ndarray, n_theta: int) -> Any:
    """Revolve a bottom-to-top meridian ``(r, z)`` into a rotation-symmetric mesh.

    The wedge is built here rather than with ``RotationSymmetricMesh.from_profile_points``,
    which sorts the points by z and so scrambles profiles with flat (constant-z) parts.
    On a bottom-to-top profile the faces of :func:`_wedge_mesh` have outward normals.
    """
    return _wedge_mesh(np.column_stack([profile[:, 0], np.zeros(len(profile)), profile[:, 1]]), n_theta)


def _disk_lid(radius: float, ds: float, n_theta: int) -> Any:
    """Rotation-symmetric disk at z = 0, normals pointing down (into the body)."""
    nr = max(1, int(math.ceil(radius / ds - 1e-9)))
    rl = np.linspace(0.0, radius, nr + 1)
    # a ray from the axis outwards: the faces of _wedge_mesh are counter-clockwise seen
    # from below, so the normals point along -z
    return _wedge_mesh(np.column_stack([rl, np.zeros_like(rl), np.zeros_like(rl)]), n_theta)


def default_panel_size(floater: Floater, *, omega_max: float, water_depth: float = math.inf, g: float = G) -> float:
    """Default target panel size of a body's BEM mesh [m]: the one rule of the default mesh.

    The smaller of :data:`PANELS_PER_WAVELENGTH` (6) panels per wavelength at
    ``omega_max`` (finite-depth dispersion relation at ``water_depth``) and
    :data:`PANEL_SIZE_RADIUS_FRACTION` (0.152) x the floater's largest radius.

    Parameters
    ----------
    floater : Floater
        Hull shape (its :attr:`~moorfat.model.geometry.Floater.max_radius` [m] is used).
    omega_max : float
        Highest frequency of the BEM grid [rad/s].
    water_depth : float
        Water depth [m]; ``numpy.inf`` for deep water.
    g : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    float
        Panel size [m] (1.14 m for the 7.5 m sphere at 3 rad/s; 0.034504 m for a 0.227 m
        sphere at 17 rad/s).

    Raises
    ------
    InputError
        If ``omega_max``, ``water_depth`` or ``g`` is not a positive number.
    """
    if not isinstance(floater, Floater):
        raise InputError("must be a moorfat.model.geometry.Floater", key="floater", value=type(floater).__name__)
    w = check_positive("omega_max", omega_max, "a positive finite frequency [rad/s]")
    g = check_positive("g", g, "a positive finite acceleration [m/s^2]")
    try:
        h = float(water_depth)
    except (TypeError, ValueError):
        raise InputError("must be a positive depth [m] or numpy.inf", key="water_depth", value=water_depth) from None
    if not h > 0:  # NaN too
        raise InputError("must be a positive depth [m] or numpy.inf", key="water_depth", value=water_depth)
    wave = 2 * math.pi / float(wavenumber(w, depth=h, g=g)) / PANELS_PER_WAVELENGTH
    return min(wave, PANEL_SIZE_RADIUS_FRACTION * float(floater.max_radius))


def build_mesh(
    floater: Floater,
    *,
    immersion: float,
    panel_size: float | None = None,
    lid: bool = True,
    omega_max: float | None = None,
    water_depth: float = math.inf,
    g: float = G,
) -> BEMMesh:
    """Rotation-symmetric BEM mesh of the immersed part of a floater.

    Parameters
    ----------
    floater : Floater
        Hull shape (any kind; its :meth:`~moorfat.model.geometry.Floater.meridian` is used).
    immersion : float
        Depth of the floater centre below the calm surface [m], positive down
        (``z_world = z_body - immersion``).
    panel_size : float, optional
        Target panel width [m] around the widest circumference and radial step of the
        lid; the meridian is panelled :data:`MERIDIAN_REFINEMENT` (2) times finer. ``None`` uses
        :func:`default_panel_size` for ``omega_max`` and ``water_depth`` (1.14 m at 3
        rad/s; 882 hull + 294 lid panels for the half-immersed 7.5 m sphere).
    lid : bool
        Add a lid at ``z = 0`` for surface-piercing bodies (irregular-frequency removal).
    omega_max : float, optional
        Highest frequency of the BEM grid [rad/s]; required when ``panel_size`` is None.
    water_depth : float
        Water depth [m] (``numpy.inf``: deep water), for the default panel size.
    g : float
        Gravitational acceleration [m/s^2], for the default panel size.

    Returns
    -------
    BEMMesh
        Hull (and lid) meshes with their metadata.

    Raises
    ------
    InputError
        If ``immersion`` or ``panel_size`` is not a finite number in range, the body is
        out of the water, or neither ``panel_size`` nor ``omega_max`` is given.
    """
    if not isinstance(floater, Floater):
        raise InputError("must be a moorfat.model.geometry.Floater", key="floater", value=type(floater).__name__)
    try:
        immersion = float(immersion)
    except (TypeError, ValueError):
        raise InputError("must be a finite depth of the floater centre [m]", key="immersion", value=immersion) from None
    if not math.isfinite(immersion):
        raise InputError("must be a finite depth of the floater centre [m]", key="immersion", value=immersion)
    if panel_size is None:
        if omega_max is None:
            raise InputError("give omega_max [rad/s] (the highest BEM frequency) for the default panel size, "
                             "or a panel_size [m]", key="omega_max", value=None)
        ds = default_panel_size(floater, omega_max=omega_max, water_depth=water_depth, g=g)
    else:
        ds = check_positive("panel_size", panel_size, "a positive finite panel size [m] (or None for the default)")

    n_arc = 720 if floater.kind == "sphere" else 64
    merid = np.asarray(floater.meridian(n_arc=n_arc), dtype=float).copy()  # bottom -> top, body frame
    merid[:, 1] -= immersion
    z_top, z_bot = float(merid[:, 1].max()), float(merid[:, 1].min())
    if z_bot >= 0.0:
        raise InputError(
            f"puts the whole floater above the calm surface (bottom at z = {z_bot:.3f} m); "
            f"allowed immersion > {immersion - z_bot:.3f} m",
            key="immersion",
            value=immersion,
        )
    clearance = 0.0
    clear_target = TOP_CLEARANCE_FRACTION * float(np.abs(merid[:, 0]).max())
    if abs(z_top) < clear_target:
        clearance = z_top + clear_target  # shift down so that the top is at -clear_target
        merid[:, 1] -= clearance
        logger.warning(
            "floater top at z = %.4f m is within %.3f m of the calm surface (degenerate BEM "
            "problem); mesh moved down by %.4f m so its top is %.3f m below the surface",
            z_top, clear_target, clearance, clear_target,
        )
        z_top = float(merid[:, 1].max())
    piercing = z_top > 0.0
    wet = _clip_below(merid, 0.0) if piercing else merid
    # the immersed profile, resampled piece by piece (corners kept)
    pieces = [_resample(p, ds / MERIDIAN_REFINEMENT) for p in _split_at_corners(wet)]
    prof = np.vstack([pieces[0]] + [p[1:] for p in pieces[1:]])
    prof[np.abs(prof[:, 0]) < 1e-9, 0] = 0.0
    if piercing:
        prof[-1, 1] = 0.0
    r_max = float(prof[:, 0].max())
    n_theta = max(8, int(math.ceil(2 * math.pi * r_max / ds - 1e-9)))
    hull = _revolve(prof, n_theta)
    lid_mesh = None
    if piercing and lid and prof[-1, 0] > 1e-6:
        lid_mesh = _disk_lid(float(prof[-1, 0]), ds, n_theta)
    return BEMMesh(
        hull=hull,
        lid=lid_mesh,
        profile=prof,
        n_theta=n_theta,
        clearance=float(clearance),
        panel_size=float(ds),
        surface_piercing=bool(piercing),
    )
