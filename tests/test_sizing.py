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


# ---------------------------------------------------------------- compliant line: the iteration
def _demo_spec(*overrides):
    from moorfat.datafiles import examples_folder
    from moorfat.studies.spec import load_study

    return load_study(examples_folder() / "demo.toml", ["study.min_probability=20", *overrides])


def _fake_study(spec, damage_of):
    """A ``resimulate`` whose loads give the damage ``damage_of(line)`` [1/year] (no ULS), and the
    lines it was asked for, in order."""
    import pandas as pd

    from moorfat.studies.spec import with_lines

    asked = []

    def resimulate(lines):
        asked.append({c: (ln.diameter, ln.grade) for c, ln in lines.items()})
        sub = with_lines(spec, lines)
        conf = pd.DataFrame({"configuration": list(lines),
                             "annual_damage.tether": [damage_of(ln) for ln in lines.values()]})
        return conf, None, {c: sub.records[j] for j, c in enumerate(lines)}

    return resimulate, asked


def test_with_lines_rebuilds_the_tether_and_its_fatigue_component_from_the_line():
    from moorfat.studies.spec import with_lines

    spec = _demo_spec()
    line = [ln for ln in catalogue("studless-chain") if ln.diameter == 0.12 and ln.grade == "R3"][0]
    sub = with_lines(spec, {1: line})
    device = sub.records[0].device
    assert (device.tether_diameter, device.tether_grade) == (0.12, "R3")
    assert device.tether_ea == pytest.approx(line.ea) and device.tether_ea > spec.records[1].device.tether_ea
    comp = sub.records[0].fatigue[0][0]
    assert (comp.diameter, comp.mbs) == (0.12, pytest.approx(line.mbs))
    assert sub.configurations[0]["device.pto_damping"] == spec.configurations[1]["device.pto_damping"]
    assert sub.sizing["resimulate"] is False


def test_an_oscillating_size_keeps_the_smallest_of_the_cycle_that_passes_with_its_own_loads():
    import pandas as pd

    from moorfat.studies.sizing import size_configurations

    spec = _demo_spec()
    # below 0.1 m the loads need a ~0.104 m line; above they are tiny: the size flips between the two
    resimulate, asked = _fake_study(spec, lambda ln: 0.3 * (0.076 / ln.diameter) ** 6 if ln.diameter < 0.1
                                    else 1.0e-6)
    conf = pd.DataFrame({"configuration": [0], "annual_damage.tether": [0.3]})
    trace: dict = {}
    row = size_configurations(conf, None, spec, spec.records, resimulate=resimulate, trace=trace).iloc[0]
    d_big = rigid_required_diameter(0.3, 0.076, m=3.0, dff=1.0, design_life=20.0)
    assert asked[0][0][0] == pytest.approx(math.ceil(d_big * 500 - 1e-9) / 500)  # the rigid size first
    assert "oscillates" in row["sizing_note"] and "kept" in row["sizing_note"]
    assert row["required_diameter_m"] == asked[0][0][0] and row["required_diameter_m"] >= 0.1
    assert row["sized_fatigue_life_years"] == pytest.approx(1.0e6)  # its own loads: damage 1e-6, scale 1
    assert row["sizing_iterations"] == len(trace[0]) == 1 + len(asked)
    assert len(asked) == 2  # the size that came back was not simulated again


def test_the_iteration_stops_at_its_cap_and_says_so():
    import pandas as pd

    from moorfat.studies.sizing import size_configurations

    spec = _demo_spec()
    resimulate, asked = _fake_study(spec, lambda ln: 0.3 * (ln.diameter / 0.076) ** 8)  # loads outgrow the line
    conf = pd.DataFrame({"configuration": [0], "annual_damage.tether": [0.3]})
    row = size_configurations(conf, None, spec, spec.records, resimulate=resimulate, max_iterations=2).iloc[0]
    assert len(asked) == 1 and row["sizing_iterations"] == 2
    assert "not converged after the cap of 2 sizings" in row["sizing_note"]
    # without the cap it ends at the largest catalogue line, checked with its own loads (which fail)
    resimulate, asked = _fake_study(spec, lambda ln: 0.3 * (ln.diameter / 0.076) ** 8)
    row = size_configurations(conf, None, spec, spec.records, resimulate=resimulate).iloc[0]
    assert asked[-1][0] == (0.162, "R5") and math.isnan(row["required_diameter_m"])
    assert "largest catalogue line checked with its own simulated loads" in row["sizing_note"]


def test_without_resimulation_a_compliant_line_is_sized_by_the_scaling_and_the_note_says_so():
    import pandas as pd

    from moorfat.studies.sizing import size_configurations

    spec = _demo_spec()
    conf = pd.DataFrame({"configuration": [0], "annual_damage.tether": [0.3]})
    row = size_configurations(conf, None, spec, spec.records).iloc[0]
    assert "rigid-line scaling from the loads of the line run (76 mm R4; [sizing] resimulate = false)" \
        in row["sizing_note"]
    assert row["sizing_iterations"] == 1


@pytest.mark.parametrize("table, key", [("max_iterations = 0", "sizing.max_iterations"),
                                        ('resimulate = "yes"', "sizing.resimulate"),
                                        ("iterations = 3", "sizing.iterations")])
def test_a_bad_sizing_table_is_one_input_error_naming_the_key(tmp_path, table, key):
    from moorfat.datafiles import examples_folder
    from moorfat.errors import InputError
    from moorfat.studies.spec import load_study

    text = (examples_folder() / "demo.toml").read_text().replace("[sweep]", f"[sizing]\n{table}\n\n[sweep]")
    path = tmp_path / "study.toml"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        load_study(path)
    assert err.value.key == key and str(path) in str(err.value)
    assert load_study(examples_folder() / "demo.toml").sizing == {"resimulate": True, "max_iterations": 5}
    # --set sizing.KEY=VALUE, checked as the file's table is
    assert load_study(examples_folder() / "demo.toml", ["sizing.resimulate=false"]).sizing == \
        {"resimulate": False, "max_iterations": 5}
    with pytest.raises(InputError) as err:
        load_study(examples_folder() / "demo.toml", ["sizing.max_iterations=99"])
    assert err.value.key == "sizing.max_iterations"


_SITE = """# site: two energetic cells (test)
# source: made up for the sizing test
# period: te
# height: hm0
# units: m, s
# values: percent
# directions: merged
# rows: period
Te_s,2.5,3.5
8,40,10
10,30,20
"""


def _compliant_study(tmp_path):
    """Campaign 2's device (the 100 mm R4 chain in series with the progressive stops) at two low
    dampings (so control steps 0-2) over two energetic sea states (stop contacts and slack snatches in every record),
    300 s records, no tide, fatigue only, against a design life of one year (so that the size
    lands inside the catalogue)."""
    import re

    from moorfat.datafiles import examples_folder

    text = (examples_folder() / "case-study-2.toml").read_text().split("# Extreme loads")[0]
    text = re.sub(r'(?ms)^tide = \[.*?\]\n', 'tide = "none"\n', text)
    text = text.replace("mean_level_reference = true", "mean_level_reference = false")
    text = re.sub(r'(?m)^"device.pto_damping" = .*$', '"device.pto_damping" = [2.0e5, 4.0e5]', text)
    text = text.replace("duration = 900.0", "duration = 300.0").replace('site = "douro"', 'site = "site.csv"')
    text = text.replace("design_life_years = 20.0", "design_life_years = 1.0")
    (tmp_path / "site.csv").write_text(_SITE)
    path = tmp_path / "compliant.toml"
    path.write_text(text)
    return path


@pytest.mark.slow
def test_a_compliant_line_converges_and_the_final_size_passes_with_its_own_loads(tmp_path):
    import shutil

    import pandas as pd

    from moorfat.studies import Study
    from moorfat.studies.sizing import SIZING_COLUMNS

    path = _compliant_study(tmp_path)
    result = Study.from_toml(path).run(out=tmp_path / "a", n_workers=2)
    row = result.configurations.iloc[0]
    runs = result.meta["sizing"]["iterations"]["0"]
    life = 1.0  # the study's design life [years] (dff 1)
    # the study's line (100 mm R4) fails; the iteration re-simulated with the sized lines until the
    # size held: the last line simulated is the size, and it passes with its own loads
    assert runs[0]["diameter_m"] == 0.1 and result.configurations.iloc[0]["fatigue_life_years"] < life
    assert row["sizing_iterations"] == len(runs) >= 3, runs
    assert (runs[-1]["diameter_m"], runs[-1]["grade"]) == (row["required_diameter_m"], row["required_grade"])
    assert "sized with its own simulated loads" in row["sizing_note"]
    assert row["sized_fatigue_life_years"] >= life
    # physics: a stiffer (bigger) line raises the snatch peaks, T - F_p ~ v sqrt(k m) with k the
    # line's EA / L in series with the stop: up with EA, by less than sqrt(EA) (the stop's compliance)
    ea = np.array([r["ea_N"] for r in runs])
    peak = np.array([r["max_tension_N"] for r in runs]) - 1.0e6
    assert np.all(np.diff(ea) > 0) and np.all(np.diff(peak) > 0), runs
    assert np.all(peak[1:] / peak[0] < np.sqrt(ea[1:] / ea[0]))
    # the rigid-line scaling about the 100 mm loads undersizes the line: the iteration's size is larger
    assert runs[1]["diameter_m"] < row["required_diameter_m"]
    # the final size's study is the iteration's last records, every one served from the store, and
    # sizes itself to the same line in one pass with the same life (its own fatigue, not a scaling)
    for name in ("b", "c"):  # the journal alone: a study run on it, not its stored fold
        (tmp_path / name).mkdir()
        shutil.copy(tmp_path / "a" / "records.jsonl", tmp_path / name / "records.jsonl")
    final = Study.from_toml(path, [f"device.tether_diameter={row['required_diameter_m']}",  # configuration 0 alone
                                   f"device.tether_grade=\"{row['required_grade']}\"",
                                   "sweep.device.pto_damping=[2.0e5]"]).run(out=tmp_path / "b")
    own = final.configurations.iloc[0]
    assert final.meta["n_computed"] == 0 and final.meta["sizing"]["n_computed"] == 0
    assert own["fatigue_life_years"] == pytest.approx(row["sized_fatigue_life_years"], rel=1e-12)
    assert own["fatigue_life_years"] >= life and own["sizing_iterations"] == 1
    assert (own["required_diameter_m"], own["required_grade"]) == (row["required_diameter_m"], row["required_grade"])
    # the control steps 1 and 2 are iterated too (the group re-run with the step's size, the step
    # chosen again); the final size's study gives each step the same life from its own records
    for i in np.flatnonzero((result.steps["step"] != "step0").to_numpy()):
        step = result.steps.iloc[i]
        assert step["sizing_iterations"] >= 2 and "sized with its own simulated loads" in step["sizing_note"]
        (tmp_path / f"step{i}").mkdir()
        shutil.copy(tmp_path / "a" / "records.jsonl", tmp_path / f"step{i}" / "records.jsonl")
        mine = Study.from_toml(path, [f"device.tether_diameter={step['required_diameter_m']}",
                                      f"device.tether_grade=\"{step['required_grade']}\""]).run(out=tmp_path / f"step{i}")
        assert mine.meta["n_computed"] == 0 and mine.steps.iloc[i]["step"] == step["step"]
        assert mine.steps.iloc[i]["fatigue_life_years"] == pytest.approx(step["sized_fatigue_life_years"], rel=1e-12)
        assert mine.steps.iloc[i]["fatigue_life_years"] >= life
    step0 = result.steps[result.steps["step"] == "step0"].iloc[0]
    chosen = result.configurations.iloc[int(step0["configuration"])]
    assert all(step0[k] == chosen[k] or (pd.isna(step0[k]) and pd.isna(chosen[k])) for k in SIZING_COLUMNS)
    # the study again on the same journal: the records of every iteration are served, none computed
    again = Study.from_toml(path).run(out=tmp_path / "c")
    assert not again.reused and again.meta["n_computed"] == 0 and again.meta["sizing"]["n_computed"] == 0
    first = result.meta["sizing"]
    assert again.meta["sizing"]["n_reused"] == first["n_computed"] + first["n_reused"]
    assert first["n_reused"] > 0  # the steps' re-runs took the configurations' iterations' records
    assert again.meta["sizing"]["iterations"] == result.meta["sizing"]["iterations"]
    assert again.configurations.iloc[0]["required_diameter_m"] == row["required_diameter_m"]
    # and the unchanged finished study rerun in its directory keeps its fold: nothing computed at all
    kept = Study.from_toml(path).run(out=tmp_path / "a")
    assert kept.reused and kept.meta["sizing"]["n_computed"] == 0


def test_design_tension_comes_from_the_verdict_rows_with_a_fallback_note():
    """The sizing's T_d is the verdict's ULS row (the one the pass/fail uses); where the
    verdict has no number the Weibull route's stands in, and the note says so; a verdict
    over part of the cells is a lower bound, and the note says that too."""
    from types import SimpleNamespace

    import pandas as pd

    from moorfat.studies.sizing import _design_tensions

    comp = [SimpleNamespace(name="tether")]
    uls = pd.DataFrame({"configuration": [0, 0, 1, 1, 2, 2], "component": "tether",
                        "T_design_N": [9.0e6, 2.0e6, 7.0e6, np.nan, 5.0e6, 3.0e6],
                        "basis": ["weibull", "verdict"] * 3, "complete": [None, True, None, None, None, False]})
    assert _design_tensions(uls, 0, comp) == ([2.0e6], "")
    td, note = _design_tensions(uls, 1, comp)
    assert td == [7.0e6] and "no ULS design tension of tether (not assessable)" in note
    td, note = _design_tensions(uls, 2, comp)
    assert td == [3.0e6] and "lower bound" in note
    assert _design_tensions(uls.drop(columns=["basis", "complete"]).iloc[:1], 0, comp) == ([9.0e6], "")
