"""capytaine matrix engine for the rotation-symmetric meshes of :mod:`moorfat.hydro.bem`.

capytaine's default engine already uses the rotation symmetry of a
``RotationSymmetricMesh``: the influence matrices are block circulant, and only their
first column of blocks (every panel against the panels of one wedge) is evaluated. The
meshes moorfat builds have one more symmetry capytaine does not use: each wedge is one
column of panels, and each of these panels is symmetric about the wedge's bisecting
plane. The reflection about that plane maps wedge ``i`` onto wedge ``n - i`` and every
panel of the reference wedge onto itself, and it preserves the free surface and the
seabed, so block ``i`` of the first column equals block ``n - i`` exactly. This engine
evaluates blocks ``0 .. n // 2`` only (about half the Green-function work, which is most
of a BEM solve) and mirrors the rest.

The block-circulant algebra is vectorised too: capytaine multiplies and solves block by
block in Python loops (``n^2`` small products per matrix-vector product); here the blocks
are Fourier transformed once per matrix, the linear system is solved through the inverses
of the ``n`` transformed blocks (computed once per frequency, reused for the radiation and
diffraction problems) and the products are block-wise in the transformed space.

The Green function is capytaine's Delhommeau function with one change, :class:`SeededDelhommeau`:
capytaine fits the finite-depth part of the Green function by a sum of exponentials (a
Prony decomposition, tolerance 1e-4) on a range whose end it draws from an unseeded
global random generator, so two solves of the same geometry in two processes differ (by
1e-6 to 1e-3 of the coefficients, measured). Here the draw is seeded by the dimensionless
wavenumber ``kh``, so a solve is a pure function of its inputs.

Everything else is capytaine's: the Green function, the boundary conditions, the pressure
integration, the problems and their results. The results equal those of capytaine's own
engine to rounding (``tests/test_hydrodynamics.py`` compares the two on surface-piercing,
submerged and chamfered hulls, the infinite-frequency problems included).
"""

from __future__ import annotations

import hashlib
import math
import struct
import threading
from functools import lru_cache
from typing import Any

import numpy as np
from capytaine.bem.engines import DefaultMatrixEngine, check_if_nan_in_matrix
from capytaine.green_functions.delhommeau import Delhommeau
from capytaine.meshes.meshes import Mesh
from capytaine.meshes.symmetric_meshes import RotationSymmetricMesh
from capytaine.tools.block_circulant_matrices import BlockCirculantMatrix

__all__ = ["MirroredWedgeEngine", "FourierBlockCirculantMatrix", "SeededDelhommeau", "reference_solve", "wedge_is_mirror_symmetric"]

#: Relative tolerance of the wedge-symmetry check (vertex coordinates / mesh size).
SYMMETRY_TOLERANCE = 1e-9


_PRONY_LOCK = threading.Lock()


def _kh_seed(kh: float) -> int:
    """Seed of the Prony range draw: the first 8 bytes of SHA-256 of ``kh`` as a float64."""
    return int.from_bytes(hashlib.sha256(struct.pack("<d", float(kh))).digest()[:8], "little")


class SeededDelhommeau(Delhommeau):
    """capytaine's Delhommeau Green function with a reproducible finite-depth decomposition.

    Parameters
    ----------
    **kwargs
        Passed to :class:`capytaine.green_functions.delhommeau.Delhommeau`.

    Notes
    -----
    capytaine's Python Prony decomposition draws the end of its fitting range from the
    module-level generator ``capytaine.tools.prony_decomposition.RNG``. For the duration of
    one decomposition (under a lock) that generator is replaced by one seeded with
    :func:`_kh_seed` of ``kh``; the fit itself is capytaine's.
    """

    @lru_cache(maxsize=256)
    def find_best_exponential_decomposition(self, dimensionless_wavenumber: float, *, method: str | None = None) -> np.ndarray:
        """capytaine's decomposition at ``kh = dimensionless_wavenumber`` [-], its range drawn from a seeded generator."""
        from capytaine.tools import prony_decomposition

        with _PRONY_LOCK:
            saved = prony_decomposition.RNG
            prony_decomposition.RNG = np.random.default_rng(_kh_seed(dimensionless_wavenumber))
            try:
                return Delhommeau.find_best_exponential_decomposition.__wrapped__(
                    self, dimensionless_wavenumber, method=method
                )
            finally:
                prony_decomposition.RNG = saved


class FourierBlockCirculantMatrix(BlockCirculantMatrix):
    """Block-circulant matrix whose products and solves run on its Fourier-transformed blocks.

    Parameters
    ----------
    blocks : numpy.ndarray
        First column of blocks, array of shape (n_blocks, m, m): block ``i`` couples the
        panels of wedge ``i`` (rows) with those of wedge 0 (columns).
    """

    def __init__(self, blocks: np.ndarray) -> None:
        blocks = np.asarray(blocks)
        super().__init__(blocks)
        self._hat: np.ndarray | None = None
        self._inv_hat: np.ndarray | None = None

    @property
    def blocks_hat(self) -> np.ndarray:
        """Discrete Fourier transform of the blocks over the block index, shape (n_blocks, m, m)."""
        if self._hat is None:
            self._hat = np.fft.fft(self.blocks, axis=0)
        return self._hat

    def __matmul__(self, other: Any) -> Any:
        if not (isinstance(other, np.ndarray) and other.ndim == 1 and other.shape[0] == self.shape[1]):
            return NotImplemented
        n = self.nb_blocks
        x_hat = np.fft.fft(other.reshape(n, -1), axis=0)
        y = np.fft.ifft(np.einsum("kij,kj->ki", self.blocks_hat, x_hat), axis=0).reshape(-1)
        if np.isrealobj(self.blocks) and np.isrealobj(other):
            y = y.real.copy()
        return y

    def solve(self, b: np.ndarray) -> np.ndarray:
        """Solve ``A x = b`` for a right-hand side ``b`` of shape (n_blocks * m,)."""
        if self._inv_hat is None:
            self._inv_hat = np.linalg.inv(self.blocks_hat)
        n = self.nb_blocks
        b_hat = np.fft.fft(np.asarray(b).reshape(n, -1), axis=0)
        return np.fft.ifft(np.einsum("kij,kj->ki", self._inv_hat, b_hat), axis=0).reshape(-1)


def wedge_is_mirror_symmetric(mesh: RotationSymmetricMesh) -> bool:
    """Whether every panel of the reference wedge is symmetric about the wedge's bisector.

    Parameters
    ----------
    mesh : capytaine RotationSymmetricMesh
        Mesh whose ``wedge`` (a plain ``Mesh``) spans the angles ``[0, 2 pi / n]`` about
        the z axis.

    Returns
    -------
    bool
        True when the reflection about the plane at angle ``pi / n`` maps the vertices of
        each face of the wedge onto the vertices of the same face.
    """
    wedge = mesh.wedge
    if not isinstance(wedge, Mesh) or wedge.nb_faces == 0:
        return False
    half = math.pi / mesh.n
    c, s = math.cos(2 * half), math.sin(2 * half)
    reflect = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, 1.0]])  # about the plane at angle pi/n
    verts = np.asarray(wedge.vertices, dtype=float)
    faces = np.asarray(wedge.faces)
    scale = max(1.0, float(np.abs(verts).max()))
    v = verts[faces]  # (n_faces, 4, 3)
    w = v @ reflect.T
    # each reflected vertex must coincide with some vertex of the same face
    d = np.linalg.norm(w[:, :, None, :] - v[:, None, :, :], axis=-1).min(axis=2)
    return bool(np.all(d <= SYMMETRY_TOLERANCE * scale))


class _Receivers:
    """Collocation points and normals of the first ``n // 2 + 1`` wedges (what the Green function reads of ``mesh1``).

    The wedges are the reference wedge rotated by ``2 pi i / n``, in the order of
    capytaine's ``RotationSymmetricMesh.merged`` (axis ``z+``), so that the mesh of all
    wedges need not be assembled.
    """

    def __init__(self, faces_centers: np.ndarray, faces_normals: np.ndarray) -> None:
        self.faces_centers = faces_centers
        self.faces_normals = faces_normals
        self.nb_faces = int(faces_centers.shape[0])

    @classmethod
    def of(cls, mesh: RotationSymmetricMesh) -> "_Receivers":
        sign = 1.0 if mesh.axis == "z+" else -1.0
        centers, normals = [], []
        for i in range(mesh.n // 2 + 1):
            a = sign * 2 * math.pi * i / mesh.n
            c, s = math.cos(a), math.sin(a)
            rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            centers.append(np.asarray(mesh.wedge.faces_centers) @ rot.T)
            normals.append(np.asarray(mesh.wedge.faces_normals) @ rot.T)
        return cls(np.ascontiguousarray(np.vstack(centers)), np.ascontiguousarray(np.vstack(normals)))


class MirroredWedgeEngine(DefaultMatrixEngine):
    """capytaine's default engine, also using the mirror symmetry of each rotation wedge.

    Parameters
    ----------
    green_function : capytaine Green function, optional
        Passed to :class:`capytaine.bem.engines.DefaultMatrixEngine`
        (:class:`SeededDelhommeau` by default).

    Notes
    -----
    Meshes other than a ``RotationSymmetricMesh`` with a mirror-symmetric one-column wedge
    (see :func:`wedge_is_mirror_symmetric`) go through capytaine's own engine unchanged.
    """

    def __init__(self, *, green_function: Any = None) -> None:
        super().__init__(
            green_function=SeededDelhommeau() if green_function is None else green_function,
            linear_solver="lu_decomposition",
        )
        self._receivers: tuple[Any, _Receivers | None] | None = None  # the last mesh and its receivers
        self.exportable_settings = {**self.exportable_settings, "engine": "MirroredWedgeEngine"}

    def __str__(self) -> str:
        return f"MirroredWedgeEngine(green_function={self.green_function})"

    def _mirror_receivers(self, mesh: RotationSymmetricMesh) -> "_Receivers | None":
        """Collocation points of wedges ``0 .. n // 2`` of ``mesh``, or None without the symmetry."""
        if self._receivers is not None and self._receivers[0] is mesh:
            return self._receivers[1]
        receivers = _Receivers.of(mesh) if mesh.n >= 3 and wedge_is_mirror_symmetric(mesh) else None
        self._receivers = (mesh, receivers)
        return receivers

    def _build_matrices_with_symmetries(self, mesh1: Any, mesh2: Any, *, diagonal_term_in_double_layer: bool = True, **gf_params: Any) -> Any:
        if not (mesh1 is mesh2 and isinstance(mesh1, RotationSymmetricMesh)):
            return super()._build_matrices_with_symmetries(
                mesh1, mesh2, diagonal_term_in_double_layer=diagonal_term_in_double_layer, **gf_params
            )
        receivers = self._mirror_receivers(mesh1)
        if receivers is None:
            return super()._build_matrices_with_symmetries(
                mesh1, mesh2, diagonal_term_in_double_layer=diagonal_term_in_double_layer, **gf_params
            )
        gf_params.setdefault("early_dot_product", True)
        n, m = mesh1.n, mesh1.wedge.nb_faces
        S_half, K_half = self.green_function.evaluate(
            receivers, mesh1.wedge, diagonal_term_in_double_layer=diagonal_term_in_double_layer, **gf_params
        )
        check_if_nan_in_matrix([S_half, K_half])
        mirror = np.array([min(i, n - i) for i in range(n)])  # block i = block n - i
        S_blocks = np.asarray(S_half).reshape(n // 2 + 1, m, m)[mirror]
        K_blocks = np.asarray(K_half).reshape(n // 2 + 1, m, m)[mirror]
        return FourierBlockCirculantMatrix(S_blocks), FourierBlockCirculantMatrix(K_blocks)

    def linear_solver(self, A: Any, b: np.ndarray) -> np.ndarray:
        """Solve ``A x = b``; Fourier block-circulant matrices through their cached block inverses."""
        if isinstance(A, FourierBlockCirculantMatrix):
            return A.solve(b)
        return super().linear_solver(A, b)


def reference_solve(body: Any, omega: np.ndarray, *, water_depth: float, rho: float, g: float) -> dict[str, np.ndarray]:
    """The same BEM solve through capytaine's stock engine and batch API (the reference of tests and bench).

    Parameters
    ----------
    body : capytaine FloatingBody
        Body with the ``Surge`` and ``Heave`` dofs (``BEMMesh.floating_body()``).
    omega : numpy.ndarray
        Angular frequencies [rad/s], shape (n_omega,).
    water_depth, rho, g : float
        Depth [m] (``numpy.inf`` for deep water), density [kg/m^3], gravity [m/s^2].

    Returns
    -------
    dict of numpy.ndarray
        capytaine's ``exp(-i w t)`` results: ``added_mass``, ``radiation_damping`` (n_omega, 2)
        [kg, N s/m], ``diffraction_force``, ``froude_krylov_force`` (n_omega, 2) complex [N per m
        of amplitude], ``added_mass_inf`` (2,) [kg]; dofs ordered surge, heave.
    """
    import capytaine as cpt
    import xarray as xr

    solver = cpt.BEMSolver(engine=DefaultMatrixEngine(green_function=SeededDelhommeau()))
    dofs = ["Surge", "Heave"]
    test = xr.Dataset(coords={"omega": np.asarray(omega, dtype=float), "radiating_dof": dofs,
                              "wave_direction": [0.0], "water_depth": [float(water_depth)],
                              "rho": [float(rho)], "g": [float(g)]})
    res = solver.fill_dataset(test, body, hydrostatics=False, progress_bar=False, _check_wavelength=False)
    out = {k: np.stack([res[k].sel(radiating_dof=d, influenced_dof=d).values.reshape(-1) for d in dofs], axis=-1)
           for k in ("added_mass", "radiation_damping")}
    for key, name in (("diffraction_force", "diffraction_force"), ("froude_krylov_force", "Froude_Krylov_force")):
        da = res[name].sel(wave_direction=0.0)
        out[key] = np.stack([da.sel(influenced_dof=d).values.reshape(-1) for d in dofs], axis=-1)
    inf = solver.solve_all([cpt.RadiationProblem(body=body, omega=np.inf, water_depth=float(water_depth), radiating_dof=d,
                                                 rho=float(rho), g=float(g)) for d in dofs], progress_bar=False)
    out["added_mass_inf"] = np.array([r.added_masses[r.radiating_dof] for r in inf])
    return out
