"""Tests of moorfat.hydro.bem (capytaine BEM on rotation-symmetric meshes).

Reference and invariant checks:
- Hulme (1982) Tables 1 (heave) and 2 (surge), floating hemisphere, deep water.
- irregular-frequency removal by the lid (half-immersed 7.5 m sphere, 60 m depth).
- mesh convergence (panel count doubled).
- submerged sphere: method of images for omega -> 0 (rigid wall) and omega -> inf
  (phi = 0 on the surface), and the far-field dipole relation B33 = 2 B11.
- phase convention (heave excitation -> rho g S, real positive, at low frequency) and the
  deep-water Haskind relation between excitation and damping.
- disk cache.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from moorfat.hydro import bem as hy
from moorfat.errors import InputError
from moorfat.model.geometry import Floater

RHO, G = 1025.0, 9.81
R = 7.5
SPHERE = Floater("sphere", radius=R)
W_MAX = float(hy.DEFAULT_OMEGA[-1])  # highest frequency of the default grid [rad/s]
DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def cache(tmp_path_factory) -> Path:
    """One cache directory for the module: tests that share an input share the solve."""
    return tmp_path_factory.mktemp("bem_cache")


def _solve(cache_dir, floater=SPHERE, **kw):
    kw.setdefault("water_depth", np.inf)
    kw.setdefault("immersion", 0.0)
    return hy.solve_bem(floater, cache_dir=cache_dir, **kw)


def _hulme():
    rows = [ln.split(",") for ln in (DATA / "hulme1982_hemisphere.csv").read_text().splitlines()
            if ln and not ln.startswith("#")]
    head, body = rows[0], rows[1:]
    assert head == ["mode", "kR", "mu", "lambda"]
    out = {}
    for mode, kr, mu, lam in body:
        out.setdefault(mode, []).append((float(kr), float(mu), float(lam) if lam else math.nan))
    return {m: np.array(v) for m, v in out.items()}


# ----------------------------------------------------------------------------- Hulme
def test_hulme_1982_hemisphere_heave_and_surge(cache):
    """Hulme (1982) Tables 1 and 2: mu = A/(rho 2/3 pi a^3), lambda = B/(rho 2/3 pi a^3 omega).

    Default mesh (882 hull + 294 lid panels), deep water. Tolerance: 5 % plus half a unit
    of the table's last digit (the smallest surge damping is tabulated as 0.001).
    """
    ref = _hulme()
    heave = ref["heave"][(ref["heave"][:, 0] >= 0.1) & (ref["heave"][:, 0] <= 3.0)]
    surge = ref["surge"]
    kr = np.union1d(heave[:, 0], surge[:, 0])
    omega = np.sqrt(kr * G / R)
    ds = _solve(cache, omega=omega)
    norm = RHO * 2.0 / 3.0 * math.pi * R**3
    worst = 0.0
    for dof, table in (("heave", heave), ("surge", surge)):
        idx = np.searchsorted(kr, table[:, 0])
        mu = ds.added_mass.sel(dof=dof).values[idx] / norm
        lam = ds.radiation_damping.sel(dof=dof).values[idx] / (norm * omega[idx])
        for got, want in ((mu, table[:, 1]), (lam, table[:, 2])):
            ok = np.isfinite(want)
            err = np.abs(got[ok] - want[ok])
            assert np.all(err <= 0.05 * np.abs(want[ok]) + 0.0005), (dof, got[ok], want[ok])
            big = np.abs(want[ok]) > 0.02
            worst = max(worst, float(np.max(err[big] / np.abs(want[ok][big]))))
    logging.getLogger(__name__).info("max relative deviation from Hulme (1982): %.4f", worst)
    assert worst < 0.05


# ------------------------------------------------------------------------------- lid
def _roughness(omega: np.ndarray, y: np.ndarray) -> float:
    """Max deviation from a cubic least-squares fit, relative to max |y|."""
    x = (omega - omega.mean()) / np.ptp(omega)
    fit = np.polyval(np.polyfit(x, y, 3), x)
    return float(np.max(np.abs(y - fit)) / np.max(np.abs(y)))


def test_lid_removes_irregular_frequency(cache):
    """Half-immersed 7.5 m sphere at 60 m: spike near 1.8 rad/s without the lid, none with it.

    Criterion: largest deviation of the heave coefficients from a cubic least-squares fit
    over 1.5-2.1 rad/s (25 frequencies), relative to their largest value. (Surge is not
    affected by this irregular frequency, an axisymmetric interior mode.)
    """
    omega = np.linspace(1.5, 2.1, 25)
    kw = dict(immersion=0.0, water_depth=60.0, omega=omega, panel_size=1.6)
    with_lid = _solve(cache, lid=True, **kw)
    without = _solve(cache, lid=False, **kw)
    assert with_lid.attrs["lid"] and with_lid.attrs["n_lid_panels"] > 0
    assert not without.attrs["lid"] and without.attrs["n_lid_panels"] == 0
    for var in ("radiation_damping", "added_mass"):
        rough_lid = _roughness(omega, with_lid[var].sel(dof="heave").values)
        rough_no = _roughness(omega, without[var].sel(dof="heave").values)
        # measured (panel_size 1.6 m): B33 0.005 vs 0.55, A33 0.004 vs 0.09
        assert rough_lid < 0.01, (var, rough_lid)
        assert rough_no > 0.05, (var, rough_no)
        assert rough_no > 10 * rough_lid, var
    # where does the spike sit? (the first irregular frequency of the hemisphere)
    b = without.radiation_damping.sel(dof="heave").values
    spike = omega[np.argmax(np.abs(b - with_lid.radiation_damping.sel(dof="heave").values))]
    assert 1.7 < spike < 1.95


# ----------------------------------------------------------------------- convergence
def test_mesh_convergence_doubled_panel_count(cache):
    """Doubling the default panel count changes A33 and B33 by < 2 % over 0.3-2.0 rad/s."""
    omega = np.linspace(0.3, 2.0, 8)
    coarse = _solve(cache, immersion=0.0, water_depth=60.0, omega=omega)
    fine = _solve(cache, immersion=0.0, water_depth=60.0, omega=omega,
                  panel_size=coarse.attrs["panel_size"] / math.sqrt(2.0))
    ratio = fine.attrs["n_panels"] / coarse.attrs["n_panels"]
    assert 1.8 < ratio < 2.2
    for var in ("added_mass", "radiation_damping"):
        a, b = coarse[var].sel(dof="heave").values, fine[var].sel(dof="heave").values
        change = np.max(np.abs(b - a) / np.abs(b))
        assert change < 0.02, (var, change)


# ---------------------------------------------------------------------- default mesh
def test_default_mesh_of_the_7p5_m_sphere_is_unchanged():
    """The rule gives the half-immersed 7.5 m sphere (3 rad/s) the former constant 1.14 m
    mesh, panel for panel: its BEM cache key and every bundled number stay as they were."""
    m = hy.build_mesh(SPHERE, immersion=0.0, omega_max=W_MAX, water_depth=60.0)
    assert (m.n_panels, m.n_lid_panels, m.n_theta) == (882, 294, 42)
    assert m.panel_size == 1.14  # exactly: the BEM cache key holds repr(panel_size)
    old = hy.build_mesh(SPHERE, immersion=0.0, panel_size=1.14)
    for a, b in ((m.hull, old.hull), (m.lid, old.lid)):
        np.testing.assert_array_equal(a.vertices, b.vertices)
        np.testing.assert_array_equal(a.faces, b.faces)
    # the body term governs: 0.152 x 7.5 m = 1.14 m < six panels per wavelength at 3 rad/s
    # (deep water at 60 m: k h = 55), 2 pi g / (6 w^2) = 1.1414 m
    assert hy.PANEL_SIZE_RADIUS_FRACTION * R == 1.14
    assert 2 * math.pi * G / (6 * W_MAX**2) == pytest.approx(1.1414, abs=1e-4)
    assert hy.default_panel_size(SPHERE, omega_max=W_MAX, water_depth=60.0, g=G) == 1.14
    assert hy.default_panel_size(SPHERE, omega_max=W_MAX, water_depth=np.inf, g=G) == 1.14


def test_default_panel_size_takes_the_wavelength_term_for_short_waves():
    """Six panels per wavelength governs once the band reaches waves shorter than 0.91 radii."""
    # the 7.5 m sphere up to 5 rad/s at 60 m (k h = 153: deep water): 2 pi g / (6 w^2) = 0.411 m
    got = hy.default_panel_size(SPHERE, omega_max=5.0, water_depth=60.0, g=G)
    assert got == pytest.approx(2 * math.pi * G / (6 * 25.0), rel=1e-12)
    assert got < hy.PANEL_SIZE_RADIUS_FRACTION * R
    m = hy.build_mesh(SPHERE, immersion=0.0, omega_max=5.0, water_depth=60.0)
    assert m.panel_size == got and m.n_theta == math.ceil(2 * math.pi * R / got)
    # finite depth: the wavelength of the dispersion relation at the depth (independent
    # implementation: moorfat.waves.scatter.wavenumber, DNV-RP-C205 3.2). A 10 m disk-like hull in
    # 1 m of water up to 2.5 rad/s: deep water would give 1.644 m > 0.152 x 10 m = 1.52 m,
    # the finite-depth wavelength (k = 0.895 /m) gives 1.17 m
    from moorfat.waves.scatter import wavenumber

    disk = Floater("cylinder", radius=10.0, height=0.6)
    k = float(wavenumber(2.5, depth=1.0, g=G))
    assert 2 * math.pi * G / (6 * 2.5**2) > hy.PANEL_SIZE_RADIUS_FRACTION * 10.0
    assert hy.default_panel_size(disk, omega_max=2.5, water_depth=1.0, g=G) == pytest.approx(
        2 * math.pi / k / 6, rel=1e-10)
    assert 2 * math.pi / k / 6 < hy.PANEL_SIZE_RADIUS_FRACTION * 10.0
    with pytest.raises(InputError) as exc:
        hy.build_mesh(SPHERE, immersion=0.0)  # neither a panel size nor the band
    assert exc.value.key == "omega_max"


def test_scale_model_default_mesh_is_converged(cache, caplog):
    """Issue 20: a 1:33 model of the sphere (R = 0.227 m, omega_max = 17 rad/s, tank depth
    60/33 m) with the default mesh: heave added mass and damping within 2 % of the same body
    meshed at half the panel size.

    Compared at kR = 0.5, 1, 2 (4.6-9.3 rad/s, the model's wave band); the grid ends at
    omega_max = 17 rad/s (kR = 6.7), where the added mass is compared too and the heave
    damping, fallen to 0.6 % of its peak (lambda = 0.006, below the 0.02 the Hulme check
    leaves out), is compared against the largest damping of the grid. Measured: A33 within
    0.7 %, B33 within 0.2 %; at 17 rad/s B33 2.41 against 2.09 N s/m (0.8 % of the peak).
    The former constant default, 1.14 m, gives 8 + 8 panels: A33 8-20 % off in the band,
    negative at 17 rad/s.
    """
    rm = 0.227
    model = Floater("sphere", radius=rm)
    kr = np.array([0.5, 1.0, 2.0])
    omega = np.append(np.sqrt(kr * G / rm), 17.0)
    kw = dict(immersion=0.0, water_depth=60.0 / 33.0, omega=omega)
    with caplog.at_level(logging.WARNING, logger="moorfat.hydro.bem"):
        coarse = _solve(cache, model, **kw)
    assert "coarser" not in caplog.text  # a default mesh never warns
    assert coarse.attrs["panel_size"] == pytest.approx(hy.PANEL_SIZE_RADIUS_FRACTION * rm, rel=1e-15)
    assert (coarse.attrs["n_panels"], coarse.attrs["n_lid_panels"]) == (882, 294)
    fine = _solve(cache, model, panel_size=coarse.attrs["panel_size"] / 2, **kw)
    assert (fine.attrs["n_panels"], fine.attrs["n_lid_panels"]) == (3486, 1162)
    for var in ("added_mass", "radiation_damping"):
        a, b = coarse[var].sel(dof="heave").values, fine[var].sel(dof="heave").values
        np.testing.assert_allclose(a[:3], b[:3], rtol=0.02, err_msg=var)
    a, b = coarse.added_mass.sel(dof="heave").values, fine.added_mass.sel(dof="heave").values
    assert a[3] == pytest.approx(b[3], rel=0.02)
    a, b = coarse.radiation_damping.sel(dof="heave").values, fine.radiation_damping.sel(dof="heave").values
    assert abs(a[3] - b[3]) < 0.02 * b.max()
    # the former default set by hand: coarser than the rule, so warned about, and wrong
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="moorfat.hydro.bem"):
        old = _solve(cache, model, panel_size=1.14, **kw)
    assert "coarser than the default" in caplog.text
    assert (old.attrs["n_panels"], old.attrs["n_lid_panels"]) == (8, 8)
    dev = np.abs(old.added_mass.sel(dof="heave").values[:3] / fine.added_mass.sel(dof="heave").values[:3] - 1)
    assert dev.max() > 0.1


def test_finer_panel_size_given_does_not_warn(cache, caplog):
    with caplog.at_level(logging.WARNING, logger="moorfat.hydro.bem"):
        _solve(cache, immersion=0.0, water_depth=60.0, omega=np.array([0.5, 1.0]), panel_size=1.0)
    assert "coarser" not in caplog.text
    with caplog.at_level(logging.WARNING, logger="moorfat.hydro.bem"):
        _solve(cache, immersion=0.0, water_depth=60.0, omega=np.array([0.5, 1.0]), panel_size=2.5)
    assert "panel size 2.5 m is coarser than the default 1.14 m" in caplog.text


# ----------------------------------------------------------------- submerged sphere
def test_submerged_sphere_image_limits_and_dipole_damping(cache):
    """Sphere of radius a, centre at depth d = 2a, deep water.

    Added mass: 0.5 rho V in unbounded fluid; a plane boundary at distance d adds the
    image-dipole interaction, to first order in eps = (a/d)^3 = 8 (a/2d)^3:
      perpendicular (heave): 0.5 rho V [1 +- (3/8) eps],
      parallel (surge):      0.5 rho V [1 +- (3/16) eps],
    '+' for omega -> 0 (dphi/dz = 0: rigid wall, image of the same sign), '-' for
    omega -> inf (phi = 0: image of opposite sign). [Milne-Thomson, Theoretical
    Hydrodynamics, images of a sphere near a wall; Brennen (1982) A review of added mass
    and fluid inertial forces, Naval Civil Eng. Lab. CR 82.010, sphere near a wall.]
    Constant-panel BEM over-predicts the unbounded-fluid value on this mesh (+3 % surge,
    +2 % heave), so the limits are compared with the unbounded-fluid solution on the same
    mesh (capytaine, no free surface), which cancels that bias; the low-minus-high
    difference, heave (3/4) eps and surge (3/8) eps, is checked as well.

    Damping: by the Haskind relation (below) B_jj = k/(8 pi rho g Cg) int |X_j(b)|^2 db;
    to dipole order the exciting force of a submerged sphere is the incident-flow
    acceleration, whose horizontal and vertical components have equal modulus in deep
    water (circular orbits), so |X1(0)| = |X3|, while X1(b) = X1(0) cos b: hence
    B33 = 2 B11 in three dimensions (the 2-D circular cylinder has B22 = B33, Ogilvie
    1963, because there the heading integral is replaced by two directions).
    """
    a, d = R, 2.0 * R
    eps = (a / d) ** 3
    a0 = 0.5 * RHO * 4.0 / 3.0 * math.pi * a**3
    omega = np.array([0.02, 0.5, 0.7, 0.9])
    ds = _solve(cache, immersion=d, omega=omega)
    assert not ds.attrs["surface_piercing"] and ds.attrs["n_lid_panels"] == 0
    import capytaine as cpt

    body = hy.build_mesh(SPHERE, immersion=d, omega_max=W_MAX).floating_body()
    for dof, c in (("heave", 3.0 / 8.0), ("surge", 3.0 / 16.0)):
        cdof = dof.capitalize()
        unbounded = cpt.BEMSolver().solve(
            cpt.RadiationProblem(body=body, omega=1.0, free_surface=np.inf, water_depth=np.inf,
                                 radiating_dof=cdof, rho=RHO),
        ).added_masses[cdof]
        assert unbounded == pytest.approx(a0, rel=0.04)  # mesh bias bound
        low = float(ds.added_mass.sel(dof=dof).isel(omega=0)) / unbounded
        high = float(ds.added_mass_inf_bem.sel(dof=dof)) / unbounded
        assert low == pytest.approx(1 + c * eps, abs=0.005), dof
        assert high == pytest.approx(1 - c * eps, abs=0.005), dof
        assert low - high == pytest.approx(2 * c * eps, rel=0.05), dof
    b = ds.radiation_damping.isel(omega=slice(1, None))
    ratio = (b.sel(dof="heave") / b.sel(dof="surge")).values
    np.testing.assert_allclose(ratio, 2.0, rtol=0.05)
    x = np.abs(ds.excitation_force.isel(omega=slice(1, None)))
    np.testing.assert_allclose((x.sel(dof="surge") / x.sel(dof="heave")).values, 1.0, rtol=0.03)


# ----------------------------------------------------------- phase and Haskind check
def test_phase_convention_low_frequency(cache):
    """exp(+i w t): heave excitation -> rho g S (real, positive: in phase with the crest);
    surge excitation leads the elevation by 90 degrees (fluid acceleration, +i)."""
    ds = _solve(cache, omega=np.array([0.05, 0.1]))
    m = hy.build_mesh(SPHERE, immersion=0.0, omega_max=W_MAX)
    n = m.n_theta  # waterplane of the polygonal mesh: (n/2) sin(2 pi/n) R^2
    s_mesh = 0.5 * n * math.sin(2 * math.pi / n) * R**2
    f3 = complex(ds.excitation_force.sel(dof="heave").isel(omega=0))
    assert abs(np.angle(f3)) < 0.01
    assert f3.real == pytest.approx(RHO * G * s_mesh, rel=0.02)
    f1 = complex(ds.excitation_force.sel(dof="surge").isel(omega=1))
    assert np.angle(f1) == pytest.approx(math.pi / 2, abs=0.02)
    np.testing.assert_allclose(
        ds.excitation_force.values, (ds.froude_krylov_force + ds.diffraction_force).values, rtol=1e-10
    )
    assert ds.excitation_force.attrs["units"] == "N/m"
    assert "exp(+i w t)" in ds.attrs["phase_convention"]


def test_phase_matches_time_domain_elevation_convention(cache):
    """Independent check of the sign: the Froude-Krylov heave force of the hemisphere equals
    -integral p n_z dS with the incident pressure p = rho g a Re[exp(kz) exp(i(w t - k x))],
    i.e. the wave a cos(w t - k x) travelling towards +x."""
    omega = np.array([0.8])
    ds = _solve(cache, omega=omega)
    m = hy.build_mesh(SPHERE, immersion=0.0, omega_max=W_MAX)
    k = omega[0] ** 2 / G
    c, nrm, area = m.hull.faces_centers, m.hull.faces_normals, m.hull.faces_areas
    p = RHO * G * np.exp(k * c[:, 2]) * np.exp(-1j * k * c[:, 0])  # complex amplitude, exp(+i w t)
    fk = -np.sum(p[:, None] * nrm * area[:, None], axis=0)
    for dof, j in (("surge", 0), ("heave", 2)):
        got = complex(ds.froude_krylov_force.sel(dof=dof).isel(omega=0))
        assert abs(got - fk[j]) < 1e-6 * abs(fk[2]), dof


def test_haskind_relation_deep_water(cache):
    """Deep-water Haskind relation (Newman 1977, Marine Hydrodynamics, ch. 6; Falnes 2002,
    Ocean Waves and Oscillating Systems, ch. 5): B_jj = k / (8 pi rho g Cg) int_0^2pi
    |X_j(beta)|^2 d beta, Cg = g / (2 w). For an axisymmetric body |X3| does not depend on
    the heading and X1(beta) = X1(0) cos(beta):
        B33 = k |X3|^2 / (4 rho g Cg),   B11 = k |X1|^2 / (8 rho g Cg).
    """
    omega = np.array([0.3, 0.6, 0.9, 1.2, 1.5])
    ds = _solve(cache, omega=omega)
    k, cg = omega**2 / G, G / (2 * omega)
    x = np.abs(ds.excitation_force)
    b33 = k * x.sel(dof="heave").values ** 2 / (4 * RHO * G * cg)
    b11 = k * x.sel(dof="surge").values ** 2 / (8 * RHO * G * cg)
    np.testing.assert_allclose(b33, ds.radiation_damping.sel(dof="heave").values, rtol=0.03)
    np.testing.assert_allclose(b11, ds.radiation_damping.sel(dof="surge").values, rtol=0.03)


# ------------------------------------------------------------------------------ cache
def test_cache_hit_skips_solver_and_changed_inputs_miss(tmp_path, monkeypatch):
    base = dict(immersion=0.0, water_depth=60.0, omega=np.array([0.5, 1.0]), panel_size=2.5)
    calls = []
    real = hy.run_bem

    def counting(*a, **kw):
        calls.append(1)
        return real(*a, **kw)

    monkeypatch.setattr(hy, "run_bem", counting)
    first = hy.solve_bem(SPHERE, cache_dir=tmp_path, **base)
    assert len(calls) == 1
    files = list(tmp_path.glob("*.nc"))
    assert len(files) == 1 and not list(tmp_path.glob("*.tmp*"))

    def boom(*a, **kw):
        raise AssertionError("BEM solver called on a cache hit")

    monkeypatch.setattr(hy, "run_bem", boom)
    second = hy.solve_bem(SPHERE, cache_dir=tmp_path, **base)
    xr.testing.assert_identical(first, second)
    assert np.iscomplexobj(second.excitation_force.values)
    assert second.attrs["lid"] is True

    monkeypatch.setattr(hy, "run_bem", counting)
    changes = [
        {"water_depth": 70.0},
        {"water_depth": np.inf},
        {"immersion": 1.0},
        {"omega": np.array([0.5, 1.1])},
        {"panel_size": 2.4},
        {"lid": False},
        {"rho": 1000.0},
    ]
    for change in changes:
        n = len(calls)
        hy.solve_bem(SPHERE, cache_dir=tmp_path, **{**base, **change})
        assert len(calls) == n + 1, change
    assert len(list(tmp_path.glob("*.nc"))) == 1 + len(changes)
    # use_cache=False always solves
    n = len(calls)
    hy.solve_bem(SPHERE, cache_dir=tmp_path, use_cache=False, **base)
    assert len(calls) == n + 1


def test_cache_dir_from_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("MOORFAT_CACHE_DIR", str(tmp_path / "env_cache"))
    assert hy.default_cache_dir() == tmp_path / "env_cache"
    hy.solve_bem(SPHERE, immersion=0.0, water_depth=60.0, omega=[0.7], panel_size=3.0)
    assert len(list((tmp_path / "env_cache").glob("*.nc"))) == 1
    monkeypatch.delenv("MOORFAT_CACHE_DIR")
    assert hy.default_cache_dir() == Path.home() / ".cache" / "moorfat" / "bem"


def test_dataset_contract(cache):
    ds = _solve(cache, immersion=0.0, water_depth=60.0, omega=np.array([0.5, 1.0]), panel_size=2.5)
    assert list(ds.dof.values) == ["surge", "heave"]
    for name in ("added_mass", "radiation_damping", "excitation_force", "froude_krylov_force",
                 "diffraction_force"):
        assert ds[name].dims == ("omega", "dof")
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    assert ds.added_mass_inf_bem.dims == ("dof",)
    for key in ("rho", "g", "water_depth", "immersion", "floater", "n_panels", "n_lid_panels", "lid",
                "mesh_clearance", "capytaine_version", "phase_convention"):
        assert key in ds.attrs, key
    assert ds.omega.attrs["units"] == "rad/s"
    assert np.all(ds.radiation_damping.values >= -1e-6 * ds.radiation_damping.values.max())


# ----------------------------------------------------------------------------- meshes
def _mesh_volume(m) -> float:
    """Volume enclosed by the hull and the plane z = 0: int z n_z dS (outward normals)."""
    c, n, a = m.hull.faces_centers, m.hull.faces_normals, m.hull.faces_areas
    return float(np.sum(c[:, 2] * n[:, 2] * a))


@pytest.mark.parametrize(
    "floater, immersion",
    [
        (SPHERE, 0.0),
        (SPHERE, 3.75),
        (SPHERE, -3.0),
        (SPHERE, 15.0),
        (Floater("chamfered_cylinder", radius=7.5, height=12.812, chamfer_length=3.75), 0.0),
        (Floater("chamfered_cylinder", radius=7.5, height=12.812, chamfer_length=3.75), 2.0),
        (Floater("cylinder", radius=5.0, height=10.0), 1.0),
        (Floater("profile", profile=((0, -4), (3, -4), (4, -1), (3, 2), (0, 2))), 0.5),
    ],
)
def test_meshes_of_all_kinds(floater, immersion):
    m = hy.build_mesh(floater, immersion=immersion, panel_size=1.0)
    z = m.hull.faces_centers[:, 2]
    assert np.all(z <= 1e-9)
    # outward normals: at the lowest panels n_z < 0
    assert m.hull.faces_normals[np.argmin(z), 2] < 0
    h = immersion  # water plane height above the centre
    want = floater.submerged_volume(h)
    if m.surface_piercing:
        assert m.lid is not None and np.allclose(m.lid.faces_centers[:, 2], 0.0)
        assert np.all(m.lid.faces_normals[:, 2] < 0)
        # the lid covers the waterplane
        assert m.lid.faces_areas.sum() == pytest.approx(floater.waterplane_area(h), rel=0.02)
        assert _mesh_volume(m) == pytest.approx(want, rel=0.02)
    else:
        assert m.lid is None
        assert _mesh_volume(m) == pytest.approx(floater.volume, rel=0.02)
    # corners of polyline profiles are kept exactly
    if floater.kind in ("chamfered_cylinder", "cylinder"):
        r_pts = m.profile[:, 0]
        assert np.isclose(r_pts.max(), floater.radius)


def test_touching_sphere_gets_clearance(caplog, cache):
    """The campaign's sphere at immersion = r (top at the calm surface) is moved down."""
    with caplog.at_level(logging.WARNING, logger="moorfat.hydro.mesh"):
        m = hy.build_mesh(SPHERE, immersion=R, omega_max=W_MAX)
    assert "degenerate" in caplog.text
    assert m.clearance == pytest.approx(hy.TOP_CLEARANCE_FRACTION * R)
    assert not m.surface_piercing and m.lid is None
    assert m.hull.faces_centers[:, 2].max() < -0.5 * m.clearance
    # top 5 cm above the surface: also degenerate, top moved to the same depth
    m2 = hy.build_mesh(SPHERE, immersion=R - 0.05, omega_max=W_MAX)
    assert m2.clearance == pytest.approx(hy.TOP_CLEARANCE_FRACTION * R + 0.05)
    assert m2.profile[:, 1].max() == pytest.approx(m.profile[:, 1].max())
    # a clearly piercing or clearly submerged sphere is left alone
    assert hy.build_mesh(SPHERE, immersion=R - 1.0, omega_max=W_MAX).clearance == 0.0
    assert hy.build_mesh(SPHERE, immersion=R + 1.0, omega_max=W_MAX).clearance == 0.0
    ds = _solve(cache, immersion=R, water_depth=60.0, omega=np.array([0.5, 1.0]), panel_size=2.0)
    assert ds.attrs["mesh_clearance"] == pytest.approx(hy.TOP_CLEARANCE_FRACTION * R)
    assert np.all(np.isfinite(ds.added_mass.values))


# ------------------------------------------------------------------------ bad inputs
@pytest.mark.parametrize(
    "kw, field",
    [
        ({"water_depth": -5.0}, "water_depth"),
        ({"water_depth": float("nan")}, "water_depth"),
        ({"omega": [0.5, -1.0]}, "omega"),
        ({"omega": [1.0, 0.5]}, "omega"),
        ({"omega": []}, "omega"),
        ({"panel_size": 0.0}, "panel_size"),
        ({"immersion": -8.0}, "immersion"),
        ({"immersion": 55.0}, "immersion"),
        ({"immersion": float("inf")}, "immersion"),
        ({"rho": 0.0}, "rho"),
        ({"g": -9.81}, "g"),
        ({"lid": "yes"}, "lid"),
    ],
)
def test_bad_inputs_raise_input_error(kw, field, tmp_path):
    args = {"immersion": 0.0, "water_depth": 60.0, "omega": [0.5], "panel_size": 3.0, **kw}
    with pytest.raises(InputError) as exc:
        hy.solve_bem(SPHERE, cache_dir=tmp_path, **args)
    assert exc.value.key == field


def test_benchmark_function_runs(tmp_path):
    out = hy.benchmark_bem(omega=[0.5, 1.0], panel_size=3.0, cache_dir=tmp_path)
    assert out["seconds_per_frequency"] > 0 and out["cache_hit_seconds"] < out["solve_seconds"] + 1.0
    assert out["n_panels"] > 0


@pytest.mark.parametrize("immersion", [0.0, 3.75, 7.5, 11.25, 15.0, 18.75])
def test_campaign_immersions_mesh(immersion):
    """Campaign 1 centre depths (model.md section 8) all give valid meshes."""
    m = hy.build_mesh(SPHERE, immersion=immersion, omega_max=W_MAX)
    assert m.surface_piercing == (immersion < R - hy.TOP_CLEARANCE_FRACTION * R)
    want = SPHERE.submerged_volume(immersion)
    assert _mesh_volume(m) == pytest.approx(want, rel=0.01)


def test_import_is_cheap():
    import subprocess
    import sys

    code = "import sys, moorfat.hydro.bem; assert 'capytaine' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


# ----------------------------------------------- the engine against capytaine's own
def _capytaine_reference(mesh, omega, water_depth):
    """capytaine's stock engine and batch API (fill_dataset), in moorfat's exp(+i w t) convention."""
    from moorfat.hydro.engine import reference_solve

    ref = reference_solve(mesh.floating_body(), omega, water_depth=water_depth, rho=RHO, g=G)
    return {
        "added_mass": ref["added_mass"],
        "radiation_damping": ref["radiation_damping"],
        "excitation_force": np.conj(ref["diffraction_force"] + ref["froude_krylov_force"]),
        "diffraction_force": np.conj(ref["diffraction_force"]),
        "froude_krylov_force": np.conj(ref["froude_krylov_force"]),
        "added_mass_inf_bem": ref["added_mass_inf"],
    }


@pytest.mark.parametrize(
    "floater, immersion, water_depth",
    [
        (SPHERE, 0.0, 60.0),  # surface piercing, lid, finite depth, n_theta even
        (SPHERE, 15.0, 60.0),  # submerged
        (Floater("chamfered_cylinder", radius=8.0, height=10.0, chamfer_length=2.0), 1.0, np.inf),  # n_theta odd
    ],
)
def test_mirrored_wedge_engine_equals_capytaine_default(floater, immersion, water_depth):
    """The mirror-symmetric wedge engine and the per-problem loop give capytaine's own results to rounding."""
    from moorfat.hydro.engine import wedge_is_mirror_symmetric

    mesh = hy.build_mesh(floater, immersion=immersion, panel_size=2.0)
    assert wedge_is_mirror_symmetric(mesh.floating_body().mesh_including_lid)
    omega = np.array([0.3, 0.8, 1.6])
    ref = _capytaine_reference(mesh, omega, water_depth)
    new = hy.run_bem(mesh, omega=omega, water_depth=water_depth, rho=RHO, g=G)
    assert set(new) == set(ref)
    for key in ref:
        scale = np.abs(ref[key]).max()
        assert np.abs(new[key] - ref[key]).max() <= 1e-12 * scale, key


def test_wedge_symmetry_check_refuses_a_skewed_wedge():
    """A wedge whose panels are not symmetric about its bisector is left to capytaine's engine."""
    from capytaine.meshes.meshes import Mesh
    from capytaine.meshes.symmetric_meshes import RotationSymmetricMesh

    from moorfat.hydro.engine import wedge_is_mirror_symmetric

    mesh = hy.build_mesh(SPHERE, immersion=15.0, panel_size=2.0)
    assert wedge_is_mirror_symmetric(mesh.hull)
    v = np.array(mesh.hull.wedge.vertices)
    v[3, 2] += 0.1  # move one vertex up: its panel loses the symmetry
    skewed = RotationSymmetricMesh(wedge=Mesh(vertices=v, faces=mesh.hull.wedge.faces), n=mesh.hull.n)
    assert not wedge_is_mirror_symmetric(skewed)


def test_finite_depth_green_function_is_reproducible():
    """Two Green-function objects give the same finite-depth decomposition (capytaine draws its range at random)."""
    from moorfat.hydro.engine import SeededDelhommeau

    a, b = SeededDelhommeau(), SeededDelhommeau()
    for kh in (0.5, 3.0, 30.0, 1e6):
        np.testing.assert_array_equal(a.find_best_exponential_decomposition(kh), b.find_best_exponential_decomposition(kh))
