"""Floater geometry: axisymmetric profiles, displaced volume, waterplane area.

Every floater is axisymmetric about the vertical axis through its centre and is described
by its meridian profile: points ``(r, z)`` in the body frame (origin at the floater centre,
``z`` up), running from the bottom of the axis (``r = 0``) to the top of the axis. The
profile is the single source of the hull shape for the BEM mesh
(:mod:`moorfat.hydro.bem`) and for the instantaneous hydrostatics of the time-domain
model (:mod:`moorfat.sim.simulation`).

The floater centre sits at depth ``immersion`` below the calm free surface (positive down;
0 = centre at the surface).

A hull of any shape whose hydrodynamic coefficients come from a BEM result file
(:mod:`moorfat.hydro.io`) is a :class:`FileHull`: it has no meridian, only the statics
of its design waterline (displaced volume, waterplane area, draft), so its hydrostatics
are linear.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

FLOATER_KINDS = ("sphere", "chamfered_cylinder", "cylinder", "profile")
#: Every hull kind of a ``[device]`` table: the axisymmetric floaters and the file hull.
HULL_KINDS = (*FLOATER_KINDS, "file")


@dataclass(frozen=True)
class Floater:
    """Axisymmetric floater shape.

    Parameters
    ----------
    kind : str
        One of ``"sphere"``, ``"chamfered_cylinder"``, ``"cylinder"``, ``"profile"``.
    radius : float
        Outer radius [m].
    height : float
        Total height of a cylinder [m] (unused for a sphere).
    chamfer_length : float
        Leg of the 45-degree chamfers at top and bottom of a chamfered cylinder [m].
    profile : tuple of (float, float)
        Meridian points ``(r, z)`` [m] for ``kind == "profile"``, body frame, bottom to top,
        first and last point on the axis (``r = 0``).
    """

    kind: str = "sphere"
    radius: float = 7.5
    height: float = 0.0
    chamfer_length: float = 0.0
    profile: tuple[tuple[float, float], ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        # the shape's own definition; the ranges of radius, height and chamfer are the schema's
        if self.kind not in FLOATER_KINDS:
            raise InputError(f"unknown floater kind; allowed: {', '.join(FLOATER_KINDS)}", key="device.floater",
                             value=self.kind, rule="choice")
        if self.kind in ("cylinder", "chamfered_cylinder") and not self.height > 0:
            raise InputError(f"a {self.kind} needs a positive height [m]", key="device.height", value=self.height,
                             rule="range")
        if self.kind == "chamfered_cylinder":
            c = self.chamfer_length
            if not (0 <= c < self.radius and 2 * c < self.height):
                raise InputError("must be >= 0, < radius and < height/2 [m]", key="device.chamfer_length", value=c,
                                 rule="range")
        if self.kind == "profile":
            pts = np.asarray(self.profile, dtype=float)
            text = None
            if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
                text = "must be a list of at least 3 (r, z) points [m]"
            elif not np.all(np.isfinite(pts)) or np.any(pts[:, 0] < 0):
                text = "points must be finite with r >= 0 [m]"
            elif abs(pts[0, 0]) > 1e-9 or abs(pts[-1, 0]) > 1e-9:
                text = "must start and end on the axis (r = 0)"
            elif np.any(np.diff(pts[:, 1]) < 0):
                text = "z must be non-decreasing from bottom to top"
            if text:
                raise InputError(text, key="device.profile", rule="profile")

    # ------------------------------------------------------------------ shape
    def meridian(self, n_arc: int = 64) -> np.ndarray:
        """Meridian profile of the hull, bottom to top.

        Parameters
        ----------
        n_arc : int
            Number of segments used for a sphere's arc.

        Returns
        -------
        numpy.ndarray
            Array of shape (n_points, 2): columns ``r`` and ``z`` [m], body frame.
        """
        if self.kind == "sphere":
            theta = np.linspace(0.0, math.pi, n_arc + 1)
            return np.column_stack([self.radius * np.sin(theta), -self.radius * np.cos(theta)])
        if self.kind in ("cylinder", "chamfered_cylinder"):
            r, h = self.radius, self.height / 2
            c = self.chamfer_length if self.kind == "chamfered_cylinder" else 0.0
            pts = [(0.0, -h), (r - c, -h), (r, -h + c), (r, h - c), (r - c, h), (0.0, h)]
            out = [pts[0]]
            for p in pts[1:]:
                if abs(p[0] - out[-1][0]) > 1e-12 or abs(p[1] - out[-1][1]) > 1e-12:
                    out.append(p)
            return np.asarray(out, dtype=float)
        return np.asarray(self.profile, dtype=float)

    @property
    def z_bottom(self) -> float:
        """Lowest point of the hull, body frame [m]."""
        return float(self.meridian()[:, 1].min())

    @property
    def z_top(self) -> float:
        """Highest point of the hull, body frame [m]."""
        return float(self.meridian()[:, 1].max())

    @property
    def max_radius(self) -> float:
        """Largest radius of the hull [m]."""
        return float(self.meridian()[:, 0].max())

    @property
    def volume(self) -> float:
        """Total enclosed volume [m^3]."""
        return self.submerged_volume(self.z_top - self.z_bottom + 1.0 + abs(self.z_top))

    # ------------------------------------------------------------ hydrostatics
    def radius_at(self, z: float) -> float:
        """Hull radius at body height ``z`` [m] (0 outside the hull)."""
        if self.kind == "sphere":
            return math.sqrt(max(self.radius**2 - z * z, 0.0))
        m = self.meridian()
        if z < m[0, 1] or z > m[-1, 1]:
            return 0.0
        # the outer radius where several points share z (flat bottom/top): take the largest
        return float(np.interp(z, m[:, 1], m[:, 0])) if np.all(np.diff(m[:, 1]) > 0) else _radius_polyline(m, z)

    def submerged_volume(self, h: float) -> float:
        """Volume below a horizontal plane at body height ``h``.

        Parameters
        ----------
        h : float
            Height of the water plane above the floater centre [m] (``h = immersion`` at
            rest; the floater heaving up by ``zeta`` gives ``h = immersion - zeta``).

        Returns
        -------
        float
            Submerged volume [m^3]. For a sphere, exact: ``V - (pi/3)(r - h)^2 (2r + h)``
            (model.md section 1); for polyline profiles exact for the polyline (frusta).
        """
        if self.kind == "sphere":
            r = self.radius
            if h >= r:
                return 4.0 / 3.0 * math.pi * r**3
            if h <= -r:
                return 0.0
            return 4.0 / 3.0 * math.pi * r**3 - math.pi / 3.0 * (r - h) ** 2 * (2 * r + h)
        m = self.meridian()
        vol = 0.0
        for (r0, z0), (r1, z1) in zip(m[:-1], m[1:]):
            if z1 <= z0:
                continue
            top = min(z1, h)
            if top <= z0:
                continue
            # radius varies linearly on the segment: frustum from z0 to top
            rt = r0 + (r1 - r0) * (top - z0) / (z1 - z0)
            vol += math.pi * (top - z0) * (r0 * r0 + r0 * rt + rt * rt) / 3.0
        return vol

    def waterplane_area(self, h: float) -> float:
        """Waterplane area for the water plane at body height ``h`` [m^2] (0 if submerged)."""
        if h >= self.z_top or h <= self.z_bottom:
            return 0.0
        return math.pi * self.radius_at(h) ** 2

    def waterplane_area_at(self, h: float) -> float:
        """:meth:`waterplane_area` (the name every hull kind shares, :class:`FileHull` too) [m^2]."""
        return self.waterplane_area(h)

    def hydrostatic_table(self, h_min: float, h_max: float, n: int = 2001) -> tuple[np.ndarray, np.ndarray]:
        """Tabulate the submerged volume for the time-domain loop.

        Parameters
        ----------
        h_min, h_max : float
            Range of water-plane heights above the centre [m].
        n : int
            Number of points.

        Returns
        -------
        h : numpy.ndarray
            Array of shape (n,) [m].
        volume : numpy.ndarray
            Array of shape (n,) [m^3].
        """
        h = np.linspace(h_min, h_max, n)
        return h, np.array([self.submerged_volume(float(x)) for x in h])

    def key(self) -> dict:
        """Plain-data description used in cache keys and output attributes."""
        return {
            "kind": self.kind,
            "radius": float(self.radius),
            "height": float(self.height),
            "chamfer_length": float(self.chamfer_length),
            "profile": [list(map(float, p)) for p in self.profile],
        }


def _radius_polyline(m: np.ndarray, z: float) -> float:
    best = 0.0
    for (r0, z0), (r1, z1) in zip(m[:-1], m[1:]):
        if z1 > z0 and z0 <= z <= z1:
            best = max(best, r0 + (r1 - r0) * (z - z0) / (z1 - z0))
    return best


@dataclass(frozen=True)
class FileHull:
    """A hull known by the statics of its design waterline (coefficients from a BEM file).

    The body frame has its origin on the design waterline (``z = 0``, z up), on the
    vertical axis the file's coefficients refer to. The statics are those of a
    wall-sided hull about that waterline, linear in the water-plane height ``h``::

        V(h) = V0 + S h            for -draft <= h <= draft (clipped at 0 below)

    which is exact for linear hydrostatics (``rho g S z``, the only kind a file hull
    allows: the instantaneous submerged volume needs the hull's shape) and gives the
    linear tide response ``delta = K level / (rho g S + K)`` (:mod:`moorfat.model.statics`).

    Parameters
    ----------
    displaced_volume : float
        Submerged volume ``V0`` at the design waterline [m^3].
    waterplane_area : float
        Waterplane area ``S`` [m^2].
    draft : float
        Depth of the keel below the design waterline [m] (seabed clearance).
    """

    displaced_volume: float
    waterplane_area: float
    draft: float

    def __post_init__(self) -> None:
        for key in ("displaced_volume", "waterplane_area", "draft"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
                    and value > 0):
                raise InputError("must be a positive finite number", key=f"device.{key}", value=value, rule="range")

    @property
    def kind(self) -> str:
        """``"file"``."""
        return "file"

    @property
    def z_bottom(self) -> float:
        """Keel, body frame [m]."""
        return -float(self.draft)

    @property
    def z_top(self) -> float:
        """Upper end of the linear statics, body frame [m] (``+draft``)."""
        return float(self.draft)

    @property
    def max_radius(self) -> float:
        """Radius of the circle of the waterplane's area [m] (capture widths, plots)."""
        return math.sqrt(self.waterplane_area / math.pi)

    @property
    def volume(self) -> float:
        """Volume below the upper end of the linear statics [m^3]."""
        return self.submerged_volume(self.z_top)

    def submerged_volume(self, h: float) -> float:
        """Volume below the water plane at body height ``h`` [m^3], ``V0 + S h`` (>= 0)."""
        h = min(max(float(h), self.z_bottom), self.z_top)
        return max(self.displaced_volume + self.waterplane_area * h, 0.0)

    def waterplane_area_at(self, h: float) -> float:
        """Waterplane area [m^2]: ``S`` while the water plane is within the linear statics."""
        return float(self.waterplane_area) if self.z_bottom < h < self.z_top and self.submerged_volume(h) > 0 else 0.0

    def hydrostatic_table(self, h_min: float, h_max: float, n: int = 2001) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`submerged_volume` on ``n`` heights from ``h_min`` to ``h_max`` [m]; arrays of shape (n,)."""
        h = np.linspace(h_min, h_max, n)
        return h, np.array([self.submerged_volume(float(x)) for x in h])

    def key(self) -> dict:
        """Plain-data description used in keys and output attributes."""
        return {"kind": "file", "displaced_volume": float(self.displaced_volume),
                "waterplane_area": float(self.waterplane_area), "draft": float(self.draft)}
