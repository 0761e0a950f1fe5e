"""Design studies: one runner for a sweep, equal to site-fatigue per configuration; keys;
executors; resuming after SIGKILL; extending a sweep; Pareto front and damping steps."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from moorfat.studies.pool import RecordSpec
from moorfat.datafiles import examples_folder
from moorfat.errors import InputError
from moorfat.sim.record import MODEL_VERSION, record_key
from moorfat.studies.site_fatigue import run_site_fatigue
from moorfat.waves.scatter import load_scatter_table
from moorfat.studies import Study, load_study
from moorfat.studies.tradeoffs import pareto_front, select_per_cell

TOY = """# site: toy site
# source: made up for a test
# period: tp
# height: hm0
# units: m, s
# values: percent
# directions: merged
# rows: height
Hm0/Tp,7.0,9.0
1.5,60,0
2.5,0,40
"""

STUDY = """[study]
name = "toy-2x2"
base = "{base}"
site = "toy.csv"
tide = "none"
n_seeds = 2
design_life_years = 0.1
peak_threshold_N = 2.0e5

[simulation]
duration = {duration}

[sweep]
"device.pto_damping" = {dampings}
"device.control" = ["none", "latching"]
"""


def write_study(tmp: Path, *, duration: float = 150.0, dampings: str = "[1.25e5, 2.5e5]", name="study.toml") -> Path:
    (tmp / "toy.csv").write_text(TOY)
    base = examples_folder() / "sphere-irregular.toml"
    p = tmp / name
    p.write_text(STUDY.format(base=str(base), duration=duration, dampings=dampings))
    return p


@pytest.fixture(scope="module")
def toy_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("study")
    path = write_study(tmp)
    result = Study.from_toml(path).run(out=tmp / "out", n_workers=2)
    return tmp, path, result


def test_study_configurations_equal_site_fatigue_runs(toy_run):
    tmp, path, result = toy_run
    table = load_scatter_table(tmp / "toy.csv")
    conf = result.configurations
    assert conf["configuration"].tolist() == [0, 1, 2, 3]  # the control steps are in their own table
    base = RecordSpec.from_file(examples_folder() / "sphere-irregular.toml", ["simulation.duration=150.0"])
    for c in range(4):
        row = conf[conf["configuration"] == c].iloc[0]
        spec = base.with_device(pto_damping=float(row["device.pto_damping"]), control=str(row["device.control"]))
        spec = spec.with_assessment(peak_threshold=2.0e5)
        site = run_site_fatigue(spec, table, tides=[(0.0, 1.0)], seeds=(1, 2), n_workers=1)
        assert row["aep_MWh"] == pytest.approx(site.effective_energy_MWh_per_year, rel=1e-12)
        assert row["aep_absorbed_MWh"] == pytest.approx(site.energy_MWh_per_year, rel=1e-12)
        assert row["annual_damage"] == pytest.approx(site.annual.loc["tether", "damage_per_year"], rel=1e-12)
        assert row["fatigue_life_years"] == pytest.approx(site.annual.loc["tether", "life_years"], rel=1e-12)
    # the written table is the returned one
    written = pd.read_csv(tmp / "out" / "configurations.csv")
    assert np.allclose(written["aep_MWh"], conf["aep_MWh"].astype(float), rtol=1e-12)
    meta = json.loads((tmp / "out" / "study.json").read_text())
    assert meta["n_records"] == 4 * 2 * 2 and meta["model_version"] == MODEL_VERSION
    assert set(pd.read_csv(tmp / "out" / "cases.csv")["configuration"]) == {0, 1, 2, 3}


def test_efficiency_is_absorbed_over_available_times_diameter(toy_run):
    _, _, result = toy_run
    row = result.configurations.iloc[0]
    # deep-water flux rho g^2 Hm0^2 Te / (64 pi) with Te of the shape at each cell's Tp
    cases = result.cases[result.cases["configuration"] == 0].drop_duplicates("sea_state")
    flux = 1025 * 9.81**2 * cases["hm0"] ** 2 * cases["te_achieved"] / (64 * np.pi)
    available = float((flux * cases["probability"]).sum()) * 365.25 * 86400 / 3.6e9
    assert row["efficiency"] == pytest.approx(row["aep_absorbed_MWh"] / (available * 15.0), rel=1e-9)


def test_rerun_runs_nothing_and_one_more_value_runs_only_its_records(toy_run, tmp_path):
    tmp, path, first = toy_run
    again = Study.from_toml(path).run(out=tmp / "out", n_workers=2)
    assert again.meta["n_computed"] == 0 and again.meta["n_reused"] == 16
    pd.testing.assert_frame_equal(again.cases, first.cases)
    import shutil

    more = write_study(tmp, dampings="[1.25e5, 2.5e5, 3.75e5]", name="more.toml")
    shutil.copytree(tmp / "out", tmp_path / "ext")  # the module's own output stays as it is
    extended = Study.from_toml(more).run(out=tmp_path / "ext", n_workers=2)
    assert extended.meta["n_computed"] == 2 * 2 * 2 and extended.meta["n_reused"] == 16
    # a changed input is recomputed, never mixed: another record length is all new
    changed = Study.from_toml(path, ["simulation.duration=120"]).run(out=tmp_path / "o2", n_workers=1)
    assert changed.meta["n_computed"] == 16


def test_steps_and_pareto_rows(toy_run):
    tmp, _, result = toy_run
    conf, steps = result.configurations, result.steps
    # one row per group of the other swept key (the control) x step
    assert steps[["step", "device.control"]].values.tolist() == [
        [s, c] for c in ("none", "latching") for s in ("step0", "step1", "step2")]
    for _, row in steps.iterrows():
        group = conf[conf["device.control"] == row["device.control"]]
        if row["step"] == "step0":  # the configuration of most energy, its numbers
            best = group.loc[group["aep_MWh"].idxmax()]
            assert row["configuration"] == best["configuration"] and row["aep_MWh"] == best["aep_MWh"]
            assert row["device.pto_damping"] == best["device.pto_damping"]
        else:  # a damping per cell: no one configuration
            assert pd.isna(row["configuration"]) and pd.isna(row["device.pto_damping"])
        if row["step"] == "step1":  # per-cell tuning can only gain
            assert row["aep_MWh"] >= group["aep_MWh"].max() - 1e-9
    # the Pareto front judges configurations and steps together; the written table is the returned one
    both = pd.concat([conf, steps])
    assert (both["pareto"].to_numpy() == pareto_front(both["annual_damage"].to_numpy(),
                                                      both["aep_MWh"].to_numpy())).all()
    written = pd.read_csv(tmp / "out" / "steps.csv", float_precision="round_trip")
    assert written.columns[:4].tolist() == ["step", "device.control", "configuration", "device.pto_damping"]
    assert np.array_equal(written["aep_MWh"].to_numpy(), steps["aep_MWh"].to_numpy(dtype=float))
    opt = result.optimal_damping
    assert set(opt["step"]) == {"step1", "step2"}
    assert set(opt["device.pto_damping"]) <= {1.25e5, 2.5e5}


def test_pareto_front_on_a_hand_made_table():
    damage = np.array([1.0, 2.0, 0.5, 3.0, 2.0, np.nan])
    energy = np.array([10.0, 20.0, 5.0, 15.0, 20.0, 30.0])
    # 3 is beaten by 1 (less damage, more energy); 4 ties 1 exactly (neither dominates)
    assert pareto_front(damage, energy).tolist() == [True, True, True, False, True, False]


def test_step_selections_on_a_hand_made_table():
    cells = pd.DataFrame({
        "configuration": [0, 1, 2, 0, 1, 2],
        "sea_state": [0, 0, 0, 1, 1, 1], "tide": 0,
        "power": [10.0, 30.0, 20.0, 5.0, 8.0, 7.0],
        "peaks": [0.0, 2.0, 0.0, 1.0, 3.0, 1.0],
    })
    step1 = select_per_cell(cells)
    assert step1["configuration"].tolist() == [1, 1]
    step2 = select_per_cell(cells, limit="peaks")
    # cell 0: the best without peaks is 2; cell 1: every damping has peaks, fewest (1) then most power
    assert step2["configuration"].tolist() == [2, 2]


# ------------------------------------------------------------------- record key
def test_record_key_ignores_version_order_and_labels(monkeypatch, tmp_path):
    import moorfat

    spec = RecordSpec.from_file(examples_folder() / "sphere-irregular.toml")
    key = record_key(spec)
    assert len(key) == 64
    monkeypatch.setattr(moorfat, "__version__", "99.0")
    assert record_key(spec) == key
    assert record_key(replace(spec, label="x", source="elsewhere.toml")) == key
    assert record_key(spec.with_device(name="renamed")) == key
    # the same configuration written with its tables and keys in another order
    text = (examples_folder() / "sphere-irregular.toml").read_text()
    import tomllib

    data = tomllib.loads(text)
    shuffled = {k: dict(reversed(list(v.items()))) if isinstance(v, dict) else v for k, v in reversed(data.items())}
    assert record_key(RecordSpec.from_data(shuffled)) == key


def test_record_key_changes_with_every_physical_input():
    spec = RecordSpec.from_file(examples_folder() / "cylinder-endstops.toml")
    key = record_key(spec)
    d = spec.device
    seen = set()
    skip = {"name", "description", "floater"}
    for f in fields(d):
        if f.name in skip:
            continue
        v = getattr(d, f.name)
        if isinstance(v, bool):
            new = not v
        elif isinstance(v, str):
            new = {"tether_model": "decoupled", "hydrostatics": "linear", "end_stop_law": "damper",
                   "control": "latching", "lock_model": "damper", "drift_coefficients": "other.csv"}[f.name]
        elif v is None:
            new = 1.0e9 if f.name in ("tether_stiffness",) else None
            if new is None:
                continue
        else:
            scale = 0.99 if f.name == "tether_length" else 1.01  # a longer line would reach below the seabed
            new = float(v) * scale + 1e-3 if np.isfinite(v) else 1.0e6
        try:
            changed = spec.with_device(**{f.name: new})
        except (ValueError, InputError):
            continue
        k = record_key(changed)
        assert k != key, f.name
        seen.add(f.name)
    assert {"pretension", "spring_stiffness", "pto_damping", "immersion", "tether_length",
            "loss_factor", "rated_power", "stroke_total", "contact_stiffness", "control"} <= seen
    env = spec.environment
    others = [spec.with_device(floater=replace(d.floater, radius=d.floater.radius * 1.01)),
              spec.with_environment(water_depth=env.water_depth * 1.01), spec.with_environment(rho=1030.0),
              spec.with_environment(g=9.8), spec.at_level(0.5), spec.at_level(0.5, pretension=1.1e6),
              spec.with_waves(hs=spec.waves.hs * 1.01), spec.with_waves(te=spec.waves.te * 1.01),
              spec.with_waves(gamma=2.0), spec.with_waves(spectrum="jonswap"), spec.with_seed(7),
              spec.with_settings(dt=0.05), spec.with_settings(duration=900.0), spec.with_settings(output_step=0.2),
              replace(spec, bem=replace(spec.bem, n_omega=spec.bem.n_omega + 1)),
              spec.with_assessment(peak_threshold=1.0e5), spec.with_fatigue(()),
              spec.with_fatigue(spec.fatigue, n_ref=1.0e7)]
    keys = {record_key(s) for s in others}
    assert key not in keys and len(keys) == len(others)


def test_record_key_carries_the_default_mesh(monkeypatch):
    """A default ``panel_size`` enters the key as the panel size the mesh is built with, so a
    record keyed under one default rule is never reused under another (issue 20)."""
    from moorfat.hydro import mesh as bem_mesh
    from moorfat.inputs.budget import estimate_bem
    from moorfat.inputs.validation import estimate_run

    for name in ("sphere-irregular.toml", "cylinder-irregular.toml"):
        spec = RecordSpec.from_file(examples_folder() / name)
        assert spec.bem.panel_size is None
        assert spec.hydro_section["panel_size"] == 1.14  # the bundled 7.5 m devices' mesh
        assert spec.to_dict()["hydrodynamics"]["panel_size"] == 1.14
    key, hkey = record_key(spec), spec.hydro_key()
    explicit = replace(spec, bem=replace(spec.bem, panel_size=1.14))
    assert record_key(explicit) == key and explicit.hydro_key() == hkey  # the same mesh, the same key
    # the memory estimate meshes the default with the same rule
    d, h = spec.device, spec.hydro_section
    bem = estimate_run(spec)[1]
    assert bem == estimate_bem(d.floater, panel_size=1.14, n_omega=h["n_omega"], immersion=spec.operating_point.immersion)
    # another rule (a smaller mesh) changes the record key, the geometry key and the estimate
    monkeypatch.setattr(bem_mesh, "default_panel_size", lambda *a, **k: 0.57)
    assert spec.hydro_section["panel_size"] == 0.57
    assert record_key(spec) != key and spec.hydro_key() != hkey
    assert record_key(explicit) == key
    fine = estimate_run(spec)[1]
    assert fine.n_panels > 3 * bem.n_panels


def test_small_body_default_mesh_in_the_record_and_the_estimate():
    """The 1:33 sphere (R = 0.227 m) up to 17 rad/s: 0.152 R = 0.0345 m in the record's
    section, its key and the memory estimate (the former constant 1.14 m, a few panels, no more)."""
    from moorfat.hydro.mesh import build_mesh
    from moorfat.inputs.validation import estimate_run

    s = 33.0  # Froude scale of sphere-irregular.toml
    small = RecordSpec.from_file(examples_folder() / "sphere-irregular.toml", [
        "device.radius=0.227", f"device.water_depth={60 / s}", f"device.tether_length={60 / s}",
        f"device.pretension={1.0e6 / s**3}", f"device.spring_stiffness={1.5e5 / s**2}",
        f"device.pto_damping={2.5e5 / s**2.5}", "hydrodynamics.omega_max=17.0"])
    d = small.device
    ps = small.hydro_section["panel_size"]
    assert small.environment.water_depth == 60 / s  # the old key name device.water_depth sets the water
    assert ps == pytest.approx(0.152 * 0.227, rel=1e-15)
    assert small.to_dict()["hydrodynamics"]["panel_size"] == ps
    old = replace(small, bem=replace(small.bem, panel_size=1.14))
    assert record_key(old) != record_key(small)
    mesh = build_mesh(d.floater, immersion=small.operating_point.immersion, panel_size=ps)
    bem = estimate_run(small)[1]
    assert mesh.n_panels + mesh.n_lid_panels <= bem.n_panels < 2 * (mesh.n_panels + mesh.n_lid_panels)
    assert mesh.n_panels + mesh.n_lid_panels > 1000


# ------------------------------------------------------------------- study files
def test_study_file_errors_name_file_key_value_rule(tmp_path):
    p = write_study(tmp_path)
    text = p.read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("n_seeds = 2", "n_seed = 2"))
    with pytest.raises(InputError, match=r"bad\.toml: study\.n_seed.*did you mean 'n_seeds'"):
        load_study(bad)
    bad.write_text(text.replace('"device.control"', '"device.contrl"'))
    with pytest.raises(InputError, match=r"sweep\.device\.contrl.*did you mean 'control'"):
        load_study(bad)
    bad.write_text(text.replace('["none", "latching"]', '["none", "lateching"]'))
    with pytest.raises(InputError, match=r"configuration 1 .*device.control"):
        load_study(bad)
    bad.write_text(text.replace('tide = "none"', 'tide = [{level = 0.5, fraction = 0.7}]'))
    with pytest.raises(InputError, match="total 1"):
        load_study(bad)
    bad.write_text(text.replace('tide = "none"', 'tide = "sometimes"'))
    with pytest.raises(InputError, match=r"study\.tide"):
        load_study(bad)


def test_set_overrides_the_values_of_a_swept_key(tmp_path, capsys):
    """``--set sweep.SECTION.KEY=VALUES`` replaces one [sweep] entry (a list or {base, multipliers}),
    checked like the file's values; a key the study does not sweep is refused with a did-you-mean."""
    from moorfat.cli import main

    p = write_study(tmp_path, dampings="[1.25e5, 2.5e5, 3.75e5]")
    spec = load_study(p, ["sweep.device.pto_damping=[2.5e5]", "sweep.device.control=['latching']"])
    assert spec.configurations == ({"device.pto_damping": 2.5e5, "device.control": "latching"},)
    assert spec.swept_keys == ("device.pto_damping", "device.control")
    spec = load_study(p, ["sweep.device.pto_damping={ base = 1e5, multipliers = [1, 3] }"])
    assert [c["device.pto_damping"] for c in spec.configurations] == [1e5, 1e5, 3e5, 3e5]
    assert len(load_study(p).configurations) == 6  # the file's sweep without the override
    with pytest.raises(InputError, match=r"--set: sweep\.device\.pto_dampin = \[1\.0\]: not a swept key of the "
                                         r"study \(did you mean 'sweep\.device\.pto_damping'\?\); allowed: "
                                         r"sweep\.device\.pto_damping, sweep\.device\.control"):
        load_study(p, ["sweep.device.pto_dampin=[1.0]"])
    with pytest.raises(InputError, match=r"--set: sweep\.device\.immersion.*not a swept key"):
        load_study(p, ["sweep.device.immersion=[0.0, 7.5]"])  # a schema key, but not swept by this study
    with pytest.raises(InputError, match=r"--set: sweep\.device\.pto_damping = \[\]: must be a non-empty list"):
        load_study(p, ["sweep.device.pto_damping=[]"])
    with pytest.raises(InputError, match=r"configuration 0 .*device\.pto_damping"):
        load_study(p, ["sweep.device.pto_damping=[-1.0]"])  # each configuration still checked as a run config
    listed = tmp_path / "listed.toml"
    listed.write_text(p.read_text().split("[sweep]")[0] + '[[configurations]]\n"device.pto_damping" = 1e5\n')
    with pytest.raises(InputError, match=r"--set: sweep\.device\.pto_damping.*no \[sweep\] table"):
        load_study(listed, ["sweep.device.pto_damping=[1e5]"])
    # the command line: one line, exit 2, nothing run
    assert main(["study", str(p), "--out", str(tmp_path / "o"), "--set", "sweep.device.contol=['none']"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "did you mean 'sweep.device.control'" in err[0]
    assert not (tmp_path / "o").exists()


def test_study_cli_one_line_error(tmp_path, capsys):
    from moorfat.cli import main

    p = write_study(tmp_path)
    p.write_text(p.read_text().replace("n_seeds = 2", "n_seeds = 0"))
    assert main(["study", str(p), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "study.n_seeds" in err[0]


# ------------------------------------------------------------------- executors
@pytest.mark.slow
def test_local_and_dask_give_identical_cases(toy_run, tmp_path):
    tmp, path, local = toy_run
    dask = Study.from_toml(path).run(out=tmp_path / "dask", executor="dask", n_workers=2)
    assert dask.meta["n_computed"] == 16
    a = pd.read_csv(tmp / "out" / "cases.csv")
    b = pd.read_csv(tmp_path / "dask" / "cases.csv")
    pd.testing.assert_frame_equal(a, b)
    pd.testing.assert_frame_equal(pd.read_csv(tmp / "out" / "configurations.csv"),
                                  pd.read_csv(tmp_path / "dask" / "configurations.csv"))


@pytest.mark.slow
def test_sigkill_and_rerun_gives_the_uninterrupted_cases(tmp_path):
    path = write_study(tmp_path, duration=1800.0)
    path.write_text(path.read_text().replace("n_seeds = 2", "n_seeds = 8"))  # 64 records of 30 minutes
    out = tmp_path / "killed"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen([sys.executable, "-m", "moorfat.cli", "study", str(path), "--out", str(out),
                             "--workers", "2", "--no-report"], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    journal = out / "records.jsonl"
    deadline = time.time() + 300
    while time.time() < deadline:
        if journal.is_file() and journal.read_text().count("\n") >= 5:
            break
        time.sleep(0.005)
    os.killpg(proc.pid, signal.SIGKILL)  # the runner and its workers, at once
    proc.wait()
    n_before = journal.read_text().count("\n")
    assert 5 <= n_before < 64
    again = Study.from_toml(path).run(out=out, n_workers=2)
    assert again.meta["n_reused"] >= 5 and again.meta["n_computed"] == 64 - again.meta["n_reused"]
    uninterrupted = Study.from_toml(path).run(out=tmp_path / "whole", n_workers=2)
    pd.testing.assert_frame_equal(pd.read_csv(out / "cases.csv"), pd.read_csv(tmp_path / "whole" / "cases.csv"))
    assert uninterrupted.meta["n_computed"] == 64


# ------------------------------------------------------------------- extremes and ULS
def test_study_extremes_and_uls_by_hand(tmp_path):
    p = write_study(tmp_path, dampings="[2.5e5]")
    p.write_text(p.read_text().replace('"device.control" = ["none", "latching"]', '"device.control" = ["none"]')
                 + """
[extremes]
return_periods = [1, 50]
design_return_period = 50

[uls]
gamma_mean = 1.1
gamma_dyn = 1.5
consequence_class = 1
source = "test design basis"
""")
    res = Study.from_toml(p).run(out=tmp_path / "o", n_workers=1)
    ext, rt, uls = res.extremes, res.return_tension, res.uls
    assert len(ext) == 2 and (ext["mpm_N"] > ext["mean_tension_N"]).all()
    lt = rt[rt["method"] == "long_term"].set_index("return_period_years")["tension_N"]
    assert lt[50.0] > lt[1.0] > ext["mpm_N"].min()
    row = uls.iloc[0]
    gov = ext.loc[ext["mpm_N"].idxmax()]
    t_mean, t_c = float(gov["mean_tension_N"]), float(lt[50.0])
    assert row["T_design_N"] == pytest.approx(1.1 * t_mean + 1.5 * (t_c - t_mean), rel=1e-12)
    mbs = 0.0274 * 76**2 * (44 - 0.08 * 76) * 1e3  # R4 chain, 76 mm (sn_curves/chain_grades.toml) [N]
    assert row["S_C_N"] == pytest.approx(0.95 * mbs, rel=1e-6)
    assert row["utilisation"] == pytest.approx(row["T_design_N"] / row["S_C_N"], rel=1e-12)
    assert row["source"] == "test design basis"
    conf = res.configurations.iloc[0]
    assert conf["uls_utilisation"] == pytest.approx(row["utilisation"]) and conf["return_tension_50y_N"] == lt[50.0]
    # configurations.csv: the governing cell's MPM and the return tension named by the design period
    assert conf["mpm_tension_N"] == ext["mpm_N"].max()
    header = set(pd.read_csv(tmp_path / "o" / "configurations.csv").columns)
    assert {"mpm_tension_N", "return_tension_50y_N"} <= header
    assert not {"mpm_max_tension_N", "return_tension_N", "contour_tension_50y_N"} & header  # no contour asked
    for name in ("extremes.csv", "return_tension.csv", "uls.csv"):
        assert (tmp_path / "o" / name).is_file()
    assert json.loads((tmp_path / "o" / "study.json").read_text())["uls"]["source"] == "test design basis"


def test_uls_needs_its_factors_source(tmp_path):
    p = write_study(tmp_path)
    p.write_text(p.read_text() + "\n[extremes]\n\n[uls]\ngamma_mean = 1.1\ngamma_dyn = 1.5\nconsequence_class = 1\n")
    with pytest.raises(InputError, match="source"):
        load_study(p)


def test_unfitted_extreme_cells_are_summarised_in_one_log_line(caplog):
    """Cells no Weibull fits are rows of the table with their reason, and one warning line counts them."""
    import logging

    from moorfat.extremes import PeakSample
    from moorfat.studies.loads import EXTREMES_DEFAULTS, cell_extremes

    rng = np.random.default_rng(3)
    frame = pd.DataFrame({"configuration": [0, 0, 0], "sea_state": [0, 1, 2], "tide": [0, 0, 0],
                          "hm0": [1.0, 2.0, 3.0], "tp": [8.0, 9.0, 10.0], "probability": [0.3, 0.2, 0.1],
                          "tide_fraction": [1.0, 1.0, 1.0]})

    def sample(n):
        return PeakSample(rng.rayleigh(1e5, n) + 1.0, 1e6, 7e4, 1800.0)

    peaks = [sample(400), sample(2), sample(3)]
    opts = dict(EXTREMES_DEFAULTS, return_periods=[1.0, 50.0])
    with caplog.at_level(logging.WARNING, logger="moorfat.studies.loads"):
        table, fits = cell_extremes(frame, peaks, opts)
    assert list(fits) == [(0, 0, 0)]
    reasons = table.set_index("sea_state")["warnings"]
    assert reasons[1].startswith("not fitted") and reasons[2].startswith("not fitted")
    lines = [r.getMessage() for r in caplog.records if "not fitted" in r.getMessage()]
    assert len(lines) == 1 and "2 of 3 cells not fitted" in lines[0], lines
