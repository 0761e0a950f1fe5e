"""Tests of moorfat.waves.scatter: scatter-table loading and validation, selections, resource, tide."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from moorfat.constants import G, RHO
from moorfat.model.devices import Device
from moorfat.errors import InputError
from moorfat.model.environment import Environment
from moorfat.model.geometry import Floater
from moorfat.model.statics import equilibrium
from moorfat.waves.scatter import (
    ScatterTable,
    annual_energy,
    available_tables,
    cells_covering_energy,
    group_velocity,
    load_scatter_table,
    parse_tide_cases,
    sea_states,
    tide_operating_points,
    wave_power,
    wave_power_deep,
    wave_power_spectrum,
    wavenumber,
)
from moorfat.waves.spectra import spectral_density

HEADER = """# site: test site
# source: made up for a test
# period: te
# height: hm0
# units: m, s
# values: percent
# directions: merged
"""
GOOD = HEADER + """Te_s,1.0,2.0
6,50,20
8,20,10
"""


def write(tmp_path, text, name="t.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


# ------------------------------------------------------------------ Douro
def test_douro_loads_by_name_with_47_sea_states_totalling_100_percent():
    t = load_scatter_table("douro")
    assert "douro" in available_tables()
    assert t.n_non_empty == 47
    assert t.percent.sum() == pytest.approx(100.0, abs=1e-9)
    assert t.period_type == "te" and t.height_type == "hm0" and t.values_kind == "percent"
    assert "Henriques" in t.source
    assert t.probability.shape == (10, 6)  # (n_height, n_period)
    assert [(c.level, c.fraction) for c in t.tide] == [(-0.8, 0.5), (0.8, 0.5)]


def test_douro_selection_above_half_percent_has_24_sea_states():
    t = load_scatter_table("douro")
    assert len(t.cells(min_percent=0.5)) == 24
    assert len(t.cells()) == 47
    assert all(c.probability > 0.005 for c in t.cells(min_percent=0.5))


def test_load_by_path_equals_load_by_name():
    t1 = load_scatter_table("douro")
    t2 = load_scatter_table(t1.path)
    np.testing.assert_array_equal(t1.probability, t2.probability)


def test_table_arrays_are_read_only():
    t = load_scatter_table("douro")
    with pytest.raises(ValueError):
        t.probability[0, 0] = 1.0


def test_unknown_table_name_lists_the_bundled_ones():
    with pytest.raises(InputError, match="douro"):
        load_scatter_table("atlantis")


# ------------------------------------------------------ malformed tables
@pytest.mark.parametrize(
    "body, cell",
    [
        ("Te_s,1.0,2.0\n6,50,-20\n8,20,10\n", "Te = 6 s, Hm0 = 2 m"),  # negative
        ("Te_s,1.0,2.0\n6,50,20\n8,nan,10\n", "Te = 8 s, Hm0 = 1 m"),  # NaN
        ("Te_s,1.0,2.0\n6,50,20\n8,inf,10\n", "Te = 8 s, Hm0 = 1 m"),  # inf
        ("Te_s,1.0,2.0\n6,50,x\n8,20,10\n", "Te = 6 s, Hm0 = 2 m"),  # non-numeric value
        ("Te_s,1.0,2.0\n6,50,\n8,20,10\n", "Te = 6 s, Hm0 = 2 m"),  # empty cell
        ("Te_s,1.0,1.0\n6,50,20\n8,20,10\n", "height bin 2"),  # duplicate column bin
        ("Te_s,1.0,2.0\n6,50,20\n6,20,10\n", "period bin 2"),  # duplicate row bin
        ("Te_s,2.0,1.0\n6,50,20\n8,20,10\n", "height bin 2"),  # decreasing bins
        ("Te_s,1.0,abc\n6,50,20\n8,20,10\n", "column 3"),  # non-numeric header
        ("Te_s,1.0,2.0\n6,50,20\n8,20,11\n", "total"),  # wrong total (101 %)
        ("Te_s,1.0,2.0\n6,50,20\n8,20\n", "line"),  # ragged row
    ],
)
def test_malformed_table_is_refused_naming_file_and_cell(tmp_path, body, cell):
    p = write(tmp_path, HEADER + body)
    with pytest.raises(InputError) as exc:
        load_scatter_table(p)
    msg = str(exc.value)
    assert str(p) in msg
    assert cell in msg


def test_wrong_total_reports_the_sum(tmp_path):
    p = write(tmp_path, HEADER + "Te_s,1.0,2.0\n6,50,20\n8,20,11\n")
    with pytest.raises(InputError, match="total 100"):
        load_scatter_table(p)


@pytest.mark.parametrize("drop", ["site", "source", "period", "height", "units", "values", "directions"])
def test_missing_header_key_is_refused(tmp_path, drop):
    text = "".join(line + "\n" for line in GOOD.splitlines() if not line.startswith(f"# {drop}:"))
    with pytest.raises(InputError, match=drop):
        load_scatter_table(write(tmp_path, text))


@pytest.mark.parametrize(
    "old, new, key",
    [("# period: te", "# period: tq", "period"), ("# values: percent", "# values: parts", "values"),
     ("# units: m, s", "# units: ft, s", "units"), ("# height: hm0", "# height: h13", "height")],
)
def test_bad_header_value_is_refused(tmp_path, old, new, key):
    with pytest.raises(InputError, match=key):
        load_scatter_table(write(tmp_path, GOOD.replace(old, new)))


def test_probability_and_counts_tables(tmp_path):
    prob = GOOD.replace("percent", "probability").replace("50,20", "0.5,0.2").replace("20,10", "0.2,0.1")
    t = load_scatter_table(write(tmp_path, prob, "p.csv"))
    assert t.probability.sum() == pytest.approx(1.0)
    counts = GOOD.replace("# values: percent", "# values: counts\n# total: 100000")
    counts = counts.replace("50,20", "50000,20000").replace("20,10", "20000,10000")
    t = load_scatter_table(write(tmp_path, counts, "c.csv"))
    assert t.raw_total == 100000 and t.probability[0, 0] == pytest.approx(0.5)
    with pytest.raises(InputError, match="total"):
        load_scatter_table(write(tmp_path, counts.replace("10000\n", "19000\n"), "c2.csv"))
    # counts without a declared total are normalised by their own sum
    free = counts.replace("# total: 100000\n", "")
    assert load_scatter_table(write(tmp_path, free, "c3.csv")).probability.sum() == pytest.approx(1.0)


def test_rows_height_orientation(tmp_path):
    text = GOOD.replace("# directions: merged", "# directions: merged\n# rows: height")
    text = text.replace("Te_s,1.0,2.0\n6,50,20\n8,20,10\n", "Hs_m,6,8\n1.0,50,20\n2.0,20,10\n")
    t = load_scatter_table(write(tmp_path, text))
    assert t.heights.tolist() == [1.0, 2.0] and t.periods.tolist() == [6.0, 8.0]
    assert t.percent[1, 0] == pytest.approx(20.0)  # Hs = 2, Te = 6


# ------------------------------------------------------------ resource
def test_deep_water_power_formula_equals_spectral_integral():
    # P = rho g^2 Hm0^2 Te / (64 pi) (IEC TS 62600-101) = rho g int S c_g dw with c_g = g / (2 w)
    w = np.geomspace(0.02, 40.0, 20000)
    s = spectral_density(w, kind="jonswap", hm0=2.0, tp=10.0)
    te = 2 * math.pi * np.trapezoid(s / w, w) / np.trapezoid(s, w)
    assert wave_power_spectrum(w, s) == pytest.approx(float(wave_power_deep(hm0=2.0, te=te)), rel=1e-3)
    assert float(wave_power_deep(hm0=1.0, te=10.0)) == pytest.approx(RHO * G**2 * 10.0 / (64 * math.pi))


def test_dispersion_and_group_velocity_limits():
    w = np.array([0.3, 1.0, 2.0])
    k = wavenumber(w, depth=50.0)
    np.testing.assert_allclose(w**2, G * k * np.tanh(k * 50.0), rtol=1e-12)
    np.testing.assert_allclose(group_velocity(w, depth=5000.0), G / (2 * w), rtol=1e-9)
    shallow = group_velocity(np.array([0.01]), depth=10.0)[0]
    assert shallow == pytest.approx(math.sqrt(G * 10.0), rel=1e-3)


def test_one_dispersion_solver_for_the_resource_and_the_bem_mesh():
    # each frequency is solved on its own: an element of an array is the scalar solution
    # to the bit, and the BEM panel rule (6 panels per wavelength) is 2 pi / k of it
    from moorfat.hydro.mesh import PANELS_PER_WAVELENGTH, default_panel_size

    w = np.geomspace(0.05, 20.0, 301)
    for depth in (0.5, 7.0, 60.0, 4000.0):
        k = wavenumber(w, depth=depth)
        assert [float(wavenumber(float(x), depth=depth)) for x in w] == k.tolist()
        np.testing.assert_allclose(G * k * np.tanh(k * depth), w**2, rtol=1e-13)
    np.testing.assert_array_equal(wavenumber(w), w**2 / G)  # deep water
    assert float(wavenumber(0.0, depth=10.0)) == 0.0
    assert math.isnan(float(wavenumber(-1.0, depth=10.0)))
    big = Floater(kind="sphere", radius=50.0)  # the wavelength rule governs: 0.152 x 50 m > 6 panels per wave
    panel = default_panel_size(big, omega_max=3.0, water_depth=12.0, g=G)
    assert panel == 2 * math.pi / float(wavenumber(3.0, depth=12.0)) / PANELS_PER_WAVELENGTH


def test_finite_depth_power_tends_to_deep_water():
    deep = wave_power(hm0=2.0, te=10.0)
    assert wave_power(hm0=2.0, te=10.0, depth=2000.0, kind="jonswap") == pytest.approx(deep, rel=2e-3)
    assert wave_power(hm0=2.0, te=10.0, depth=8.0, kind="jonswap") < deep  # shallow water carries less


def test_douro_annual_resource_and_energy_selection():
    t = load_scatter_table("douro")
    e = annual_energy(t)
    # sum_i p_i rho g^2 Hm0_i^2 Te_i / (64 pi) x 8766 h, by hand
    by_hand = sum(c.probability * RHO * G**2 * c.hm0**2 * c.period / (64 * math.pi) for c in t.cells())
    assert e == pytest.approx(by_hand * 365.25 * 24 / 1e6, rel=1e-12)
    assert 130.0 < e < 145.0  # 137.8 MWh/m/year
    cov = cells_covering_energy(t, 0.9)
    assert 0 < len(cov) < 47
    assert cells_covering_energy(t, 1.0).__len__() == 47


# ------------------------------------------------------- public WEC test-site tables
@pytest.mark.parametrize("name, n_cells, raw_total, cell, value, quoted_kw", [
    ("humboldt_bay", 114, 99.89, (1.25, 7.5), 5.56, 32.2),
    ("pacwave_south", 122, 99.82, (1.75, 8.5), 6.60, 40.7),
])
def test_public_test_site_tables_load_and_match_their_quoted_power_flux(tmp_path, name, n_cells, raw_total, cell,
                                                                         value, quoted_kw):
    """The NREL SAM test-site tables (Hm0 x Te, percent): cell count, rounding total,
    orientation (rows are heights), and the mean wave power of the table against the
    average power flux the source file quotes. The quoted flux is the mean of the buoy's
    hourly values in its own water depth (not given in the file); at 60 m with bin centres
    and a JONSWAP shape the table reproduces it within 10 %."""
    t = load_scatter_table(name)
    assert name in available_tables()
    assert t.period_type == "te" and t.height_type == "hm0"
    assert len(t.cells()) == n_cells
    assert t.raw_total == pytest.approx(raw_total, abs=1e-9)
    assert float(np.sum(t.probability)) == pytest.approx(1.0, abs=1e-12)
    i = int(np.argmin(abs(t.heights - cell[0])))
    j = int(np.argmin(abs(t.periods - cell[1])))
    assert t.probability[i, j] == pytest.approx(value / raw_total, rel=1e-12)
    mean_kw = annual_energy(t, depth=60.0) / (365.25 * 24) * 1e3
    assert mean_kw == pytest.approx(quoted_kw, rel=0.10)
    deep_kw = annual_energy(t) / (365.25 * 24) * 1e3
    assert deep_kw < mean_kw  # shoaling raises the group velocity at these periods
    # the rounding tolerance is what lets the table load: without it the total is refused
    text = Path(t.path).read_text().replace("# tolerance: 0.2\n", "")
    with pytest.raises(InputError, match="total"):
        load_scatter_table(write(tmp_path, text))


def test_one_cell_table_resource_equals_single_sea_state():
    t = ScatterTable(site="one", source="test", period_type="te", height_type="hm0", heights=[2.0],
                     periods=[9.0], probability=[[1.0]])
    assert annual_energy(t) == pytest.approx(float(wave_power_deep(hm0=2.0, te=9.0)) * 365.25 * 24 / 1e6)


def test_sea_states_record_the_te_to_tp_method_and_name_failing_cell():
    t = load_scatter_table("douro")
    sel = t.cells(min_percent=0.5)
    states = sea_states(t, cells=sel[:3], tp_method="ratio")
    assert all(s.tp_method == "ratio" and s.tp == pytest.approx(c.period / 0.9) for s, c in states)
    with pytest.raises(InputError) as exc:
        sea_states(t, tp_method="moments")
    assert "douro.csv" in str(exc.value) and "cell Te = " in str(exc.value)


# ---------------------------------------------------------------- tide
def cylinder() -> tuple[Device, Environment]:
    # reference_devices.toml [chamfered_cylinder]
    return Device(
        floater=Floater(kind="chamfered_cylinder", radius=7.5, height=12.812, chamfer_length=3.75),
        immersion=0.0, tether_length=53.594, pretension=1.0e6, spring_stiffness=1.8e5,
        pto_damping=1.0e6, mass=8.0359e5, power_unit_height=12.0, fairlead_offset=6.406,
    ), Environment(water_depth=72.0)


def sphere() -> tuple[Device, Environment]:
    # reference_devices.toml [sphere]
    return Device(floater=Floater(kind="sphere", radius=7.5), immersion=0.0, tether_length=60.0, pretension=1.0e6,
                  spring_stiffness=1.5e5, pto_damping=2.5e5, mass=8.0362e5), Environment(water_depth=60.0)


@pytest.mark.parametrize("make", [cylinder, sphere])
@pytest.mark.parametrize("level", [-0.8, 0.8])
def test_tide_equilibrium_satisfies_force_balance(make, level):
    dev, water = make()
    base = equilibrium(dev, water)
    new = equilibrium(dev, water.at_level(level))
    m = base.mass
    d0, d1 = base.immersion, new.immersion
    buoyancy = RHO * G * dev.floater.submerged_volume(d1)
    assert buoyancy == pytest.approx(m * G + new.pretension, rel=1e-10)  # after: rho g V = m g + F_p'
    u = new.tether_length - dev.tether_length
    assert u == pytest.approx(new.static_stroke, rel=1e-12)
    assert u + (d1 - d0) == pytest.approx(level, abs=1e-9)  # floater rise + immersion change = level
    assert new.pretension - dev.pretension == pytest.approx(dev.spring_stiffness * u, rel=1e-9)
    assert new.water_depth == pytest.approx(water.water_depth + level)
    assert new.mass == pytest.approx(m) and new.device is dev  # the hardware unchanged


def test_cylinder_immersion_changes_by_about_a_tenth_of_the_level():
    dev, water = cylinder()
    s = math.pi * 7.5**2  # waterplane of the straight wall
    k = dev.spring_stiffness
    expected = k / (RHO * G * s + k)  # 0.092 (derivation in moorfat.model.statics)
    base = equilibrium(dev, water)
    for level in (-0.8, 0.8):
        new = equilibrium(dev, water.at_level(level))
        ratio = (new.immersion - base.immersion) / level
        assert ratio == pytest.approx(expected, rel=1e-6)  # wall-sided: the linear form is exact
        assert 0.09 < ratio < 0.1


def test_tide_pretension_override_and_tide_operating_points():
    dev, water = cylinder()
    base = equilibrium(dev, water)
    cases = parse_tide_cases("-0.8 0.5; 0.8 0.5")
    pairs = tide_operating_points(dev, water, cases, pretensions=[0.855e6, 1.145e6])
    assert [op.pretension for _, op in pairs] == [0.855e6, 1.145e6]
    for c, op in pairs:
        assert RHO * G * dev.floater.submerged_volume(op.immersion) == pytest.approx(
            base.mass * G + op.pretension, rel=1e-10)
        assert (op.tether_length - dev.tether_length) + (op.immersion - base.immersion) == \
            pytest.approx(c.level, abs=1e-9)
    with pytest.raises(InputError, match="one pretension per tide case"):
        tide_operating_points(dev, water, cases, pretensions=[1e6])


def test_submerged_floater_keeps_its_pretension():
    dev = Device(floater=Floater(kind="sphere", radius=7.5), immersion=18.75, tether_length=41.25, pretension=1.0e6,
                 spring_stiffness=1.5e5, pto_damping=2.5e5)
    new = equilibrium(dev, Environment(water_depth=60.0, level=0.8))
    assert new.pretension == pytest.approx(1.0e6) and new.nominal_immersion == pytest.approx(19.55)
    assert new.immersion == pytest.approx(19.55) and new.static_stroke == pytest.approx(0.0, abs=1e-12)


def test_bad_tide_cases_are_refused():
    with pytest.raises(InputError, match="total 1"):
        parse_tide_cases("-0.8 0.5; 0.8 0.4")
    with pytest.raises(InputError, match="number"):
        parse_tide_cases("low 0.5; 0.8 0.5")


# ----------------------------------------------------------------- CLI
def test_cli_site_prints_table_selection_and_resource(capsys, tmp_path):
    from moorfat.cli import main

    out_json = tmp_path / "site.json"
    assert main(["site", "douro", "--min-probability", "0.5", "--json", str(out_json)]) == 0
    text = capsys.readouterr().out
    assert "47 non-empty sea states" in text and "24 sea states" in text and "MWh/m/year" in text
    import json

    data = json.loads(out_json.read_text())
    assert data["n_selected"] == 24 and data["annual_energy_MWh_per_m"] == pytest.approx(137.8, abs=0.1)


def test_cli_site_bad_table_exits_2_naming_the_cell(capsys, tmp_path):
    from moorfat.cli import main

    p = write(tmp_path, HEADER + "Te_s,1.0,2.0\n6,50,-20\n8,20,10\n")
    assert main(["site", str(p)]) == 2
    err = capsys.readouterr().err
    assert "Te = 6 s, Hm0 = 2 m" in err


def test_sea_state_dataset_records_the_method():
    from moorfat.waves.scatter import sea_state_dataset

    t = load_scatter_table("douro")
    ds = sea_state_dataset(sea_states(t, cells=t.cells(min_percent=0.5), tp_method="ratio"), table=t)
    assert ds.sizes["sea_state"] == 24 and ds.attrs["tp_method"] == "ratio"
    assert ds["hm0"].attrs["units"] == "m" and float(ds["probability"].sum()) == pytest.approx(0.9501)
