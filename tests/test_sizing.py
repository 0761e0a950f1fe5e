"""Line sizing (issue 23): the smallest catalogue line that passes fatigue and the ULS.

The rigid-line sizing is checked against the closed form of the damage's scaling with the
cross-section (``D ~ A^-m``, ``A ~ d^2``: ``d_req = d_0 (D_0 DFF L)^(1 / 2m)``), and the
scaling itself against Miner's sum of the same tension history on two diameters.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from moorfat.fatigue.curves import make_component
from moorfat.lines.materials import catalogue
from moorfat.studies.sizing import damage_scale, material_of_curve, rigid_required_diameter, size_line


def _miner(component, ranges):
    return float(np.sum(1.0 / component.cycles_to_failure(ranges)))


def test_damage_scaling_equals_miners_sum_on_the_other_diameter():
    rng = np.random.default_rng(3)
    ranges = rng.weibull(1.2, 2000) * 4.0e5  # tension ranges [N]
    small = make_component(curve="dnv-studless-chain", diameter=0.076, grade="R4", name="tether")
    for line in catalogue("studless-chain", grades=["R4"], diameters=[0.05, 0.1, 0.15]):
        big = make_component(curve="dnv-studless-chain", diameter=line.diameter, grade="R4", name="tether")
        assert damage_scale(small, line) == pytest.approx(_miner(big, ranges) / _miner(small, ranges), rel=1e-12)


@pytest.mark.parametrize("damage", [0.05, 0.3, 1.0, 4.5])
@pytest.mark.parametrize("dff", [1.0, 3.0])
def test_rigid_sizing_equals_the_closed_form_within_the_catalogue_step(damage, dff):
    comp = make_component(curve="dnv-studless-chain", diameter=0.076, grade="R4", name="tether")
    lines = catalogue("studless-chain", grades=["R4"])
    step = 0.002
    d_req = rigid_required_diameter(damage, 0.076, m=3.0, dff=dff, design_life=20.0)
    # the closed form by hand: life with DFF equals the design life at d_req
    assert 1.0 / (dff * damage * (d_req / 0.076) ** -6) == pytest.approx(20.0, rel=1e-12)
    sized = size_line([damage], [comp], lines, dff=dff, design_life=20.0, design_tension=None)
    if d_req > lines[-1].diameter:
        assert sized.line is None and "fatigue" in sized.note
        return
    d = sized.line.diameter
    assert d_req - 1e-12 <= d < d_req + step
    assert sized.fatigue_life_years / dff >= 20.0
    smaller = [ln for ln in lines if ln.diameter < d]
    if smaller:  # the next smaller catalogue line fails
        assert 1.0 / (damage * damage_scale(comp, smaller[-1])) / dff < 20.0


def test_uls_sizing_takes_the_smallest_line_whose_strength_carries_the_design_tension():
    comp = make_component(curve="dnv-studless-chain", diameter=0.076, grade="R4", name="tether")
    lines = catalogue("studless-chain")
    t_d = 6.0e6  # N
    sized = size_line([1e-6], [comp], lines, dff=1.0, design_life=20.0, design_tension=[t_d])
    ok = [ln for ln in lines if t_d / (0.95 * ln.mbs) <= 1.0]  # brute force over the catalogue
    assert sized.line == ok[0]
    assert sized.uls_utilisation == pytest.approx(t_d / (0.95 * ok[0].mbs))


def test_no_catalogue_line_says_which_constraint_and_by_how_much():
    comp = make_component(curve="dnv-studless-chain", diameter=0.076, grade="R4", name="tether")
    lines = catalogue("studless-chain")
    sized = size_line([1e3], [comp], lines, dff=1.0, design_life=20.0, design_tension=[1e9])
    assert sized.line is None
    life = 1.0 / (1e3 * damage_scale(comp, lines[-1]))
    assert f"needs {20.0 / life:.4g}x less damage" in sized.note
    assert "ULS: utilisation" in sized.note and "162 mm R5" in sized.note


def test_material_of_a_bundled_chain_curve():
    assert material_of_curve("dnv-studless-chain") == "studless-chain"
    assert material_of_curve("dnv-studlink-chain") == "studlink-chain"
    assert material_of_curve("no-such-curve") is None


def test_configuration_table_sizing_columns_of_the_demo_study():
    import pandas as pd

    from moorfat.datafiles import examples_folder
    from moorfat.studies.sizing import SIZING_COLUMNS, size_configurations
    from moorfat.studies.spec import load_study

    spec = load_study(examples_folder() / "demo.toml", ["study.min_probability=20"])
    conf = pd.DataFrame({"configuration": [0, 1], "annual_damage.tether": [0.3, 40.0]})
    uls = pd.DataFrame({"configuration": [0, 1], "component": "tether", "T_design_N": [2.0e6, 2.0e6]})
    out = size_configurations(conf, uls, spec, spec.records)
    assert list(out.columns[-len(SIZING_COLUMNS):]) == list(SIZING_COLUMNS)
    d_req = rigid_required_diameter(0.3, 0.076, m=3.0, dff=1.0, design_life=20.0)
    row = out.iloc[0]
    assert row["sized_material"] == "studless-chain"
    assert d_req <= row["required_diameter_m"] < d_req + 0.002
    line = [ln for ln in catalogue("studless-chain") if ln.diameter == row["required_diameter_m"]
            and ln.grade == row["required_grade"]][0]
    assert row["line_mass_kg"] == pytest.approx(line.mass * spec.records[0].operating_point.tether_length)
    assert row["sized_uls_utilisation"] == pytest.approx(2.0e6 / (0.95 * line.mbs))
    assert math.isnan(out.iloc[1]["required_diameter_m"]) and "fatigue" in out.iloc[1]["sizing_note"]
    compliant = load_study(examples_folder() / "demo.toml", ["study.min_probability=20", "device.tether_stiffness=5e8"])
    note = size_configurations(conf, uls, compliant, compliant.records).iloc[0]["sizing_note"]
    assert "compliant tether" in note and "rigid-line scaling" in note
