"""Design optimisation (issue 23): ``moorfat optimise`` over a study's ``[optimise]`` table.

* The input layer refuses a bad ``[optimise]`` table with one message naming the key.
* On a discrete space a full grid also covers (``tests/data/optimise/grid.toml``: 2
  immersions x 6 dampings x 3 spring stiffnesses, 4 sea states, 2-minute records), every
  trial is the grid's configuration: its AEP and fatigue life equal the grid's bit for bit,
  its records all come from the grid's store (none recomputed), and the best design is the
  grid's best feasible one among the designs tried, and (issue 23's acceptance) it is the
  grid's best feasible design of all 36, found within 12 trials; the frequency-domain
  screening of the warm start ranks the 36 designs as the time domain does.
* On a continuous two-variable case (``continuous.toml``) 20 trials reach within 2 % of the
  best feasible AEP of a dense 7 x 7 grid.
* The line's material and diameter as variables (``line.toml``): each trial is the sweep's
  configuration bit for bit, its records simulated with the line's EA; the same trials two
  at a time on the dask executor give the same rows.
* An optimisation SIGKILLed and rerun continues from its stored trials (the trials before
  the kill kept, the budget completed, no record computed twice); a rerun of a finished one
  evaluates no trial and computes no record (both as subprocesses, the way a user runs it).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from moorfat.errors import InputError

pytest.importorskip("optuna")

GRID = Path(__file__).parent / "data" / "optimise" / "grid.toml"
CONTINUOUS = Path(__file__).parent / "data" / "optimise" / "continuous.toml"


def _write(tmp_path, optimise: str, name="s.toml") -> Path:
    text = GRID.read_text().split("\n[optimise]\n")[0] + "\n"
    text = text.replace('"../../../src/', f'"{Path(__file__).parents[1]}/src/')
    p = tmp_path / name
    p.write_text(text + optimise)
    return p


@pytest.mark.parametrize("table, key", [
    ('[optimise]\nn_trials = 2\n[optimise.variables]\n"device.nope" = { low = 0, high = 1 }\n',
     "optimise.variables.device.nope"),
    ('[optimise]\nn_trials = 2\n[optimise.variables]\n"device.immersion" = { low = 2.0, high = 1.0 }\n',
     "optimise.variables.device.immersion"),
    ('[optimise]\nn_trials = 2\n[optimise.variables]\n"device.immersion" = { low = 1.0, high = 2.0, log = true, '
     'step = 0.5 }\n', "optimise.variables.device.immersion"),
    ('[optimise]\nn_trials = 2\nobjective = "most"\n[optimise.variables]\n"device.immersion" = { choices = [0.0] }\n',
     "optimise.objective"),
    ('[optimise]\nn_trials = 2\n[optimise.variables]\n"device.immersion" = { choices = [0.0] }\n'
     '[optimise.constraints]\nfatigue_life_years = { at_least = 20 }\n', "optimise.constraints.fatigue_life_years"),
    ('[optimise]\nn_trials = 2\n[optimise.variables]\n"device.immersion" = { choices = [0.0] }\n'
     '[optimise.constraints]\nlife = { min = 20 }\n', "optimise.constraints.life"),
    ('[optimise]\n[optimise.variables]\n"device.immersion" = { choices = [0.0] }\n', "optimise.n_trials"),
])
def test_a_bad_optimise_table_is_one_input_error_naming_the_key(tmp_path, table, key):
    from moorfat.studies.spec import load_study

    with pytest.raises(InputError) as err:
        load_study(_write(tmp_path, table))
    assert err.value.key == key


def test_constraint_values_and_pareto_mask():
    from moorfat.studies.optimise import UNDEFINED_VIOLATION, constraint_values, pareto_mask

    row = {"fatigue_life_years": 15.0, "uls_utilisation": 0.5, "tide_loss": float("nan")}
    cons = {"fatigue_life_years": {"min": 20.0}, "uls_utilisation": {"max": 1.0}, "tide_loss": {"max": 0.1}}
    assert constraint_values(row, cons) == [0.25, -0.5, UNDEFINED_VIOLATION]
    v = np.array([[1.0, 3.0], [2.0, 6.0], [3.0, 4.0], [2.0, 7.0]])  # maximise the first, minimise the second
    assert pareto_mask(v, ["maximize", "minimize"]).tolist() == [True, False, True, False]


@pytest.mark.slow
def test_the_optimiser_on_a_grid_space_is_the_grids_configurations(tmp_path):
    from moorfat.studies import Study
    from moorfat.studies.optimise import optimise

    grid = Study.from_toml(GRID).run(out=tmp_path / "grid", n_workers=2)
    conf = grid.configurations[grid.configurations["configuration"].map(lambda c: isinstance(c, int))]
    keys = ["device.immersion", "device.pto_damping", "device.spring_stiffness"]
    (tmp_path / "opt").mkdir()
    shutil.copyfile(tmp_path / "grid" / "records.jsonl", tmp_path / "opt" / "records.jsonl")
    res = optimise(GRID, tmp_path / "opt", n_workers=2)
    trials = res.trials
    assert len(trials) == 12 == len(conf) // 3  # a third of the grid's 36 designs, all distinct
    assert not trials[keys].duplicated().any()
    assert (trials["n_computed"] == 0).all()  # every record came from the grid's store
    merged = trials.merge(conf, on=keys, suffixes=("", "_grid"))
    assert len(merged) == len(trials)
    assert (merged["objective.aep"] == merged["aep_MWh_grid"]).all()  # bit for bit: a trial is a configuration
    assert (merged["fatigue_life_years"] == merged["fatigue_life_years_grid"]).all()
    assert (trials["feasible"] == (trials["fatigue_life_years"] >= 10.0)).all()
    tried = merged[merged["fatigue_life_years_grid"] >= 10.0]
    best = tried.loc[tried["aep_MWh_grid"].idxmax()]
    assert res.best["params"] == {k: best[k] for k in keys}
    assert res.best["feasible"] is True
    # issue 23's acceptance: the grid's best feasible design (of all 36) is found within a third of them
    feasible = conf[conf["fatigue_life_years"] >= 10.0]
    grid_best = feasible.loc[feasible["aep_MWh"].astype(float).idxmax()]
    assert res.best["params"] == {k: grid_best[k] for k in keys}
    assert res.best["values"]["aep"] == grid_best["aep_MWh"]
    # the warm start: the linear frequency-domain screening of every design ranks them as the time domain does
    screening = pd.read_csv(tmp_path / "opt" / "screening.csv").merge(conf, on=keys, suffixes=("_fd", ""))
    assert len(screening) == 36
    for column in ("aep_MWh", "fatigue_life_years"):
        rho = screening[f"{column}_fd"].rank().corr(screening[column].astype(float).rank())
        assert rho > 0.99, (column, rho)
        ratio = screening[f"{column}_fd"] / screening[column].astype(float)
        assert ratio.between(0.8, 1.25).all(), (column, ratio.describe())
    # the best design's study tables are in the directory, from the store
    assert res.study.meta["n_computed"] == 0
    assert json.loads((tmp_path / "opt" / "best.json").read_text())["trial"] == int(best["trial"])
    # the report's design-answer section: in the optimisation directory only, rendered whole
    from moorfat.report.build import render_html, report_status
    from moorfat.report.context import build_context

    ctx = build_context(tmp_path / "opt")
    assert ctx["design"]["best"]["trial"] == int(best["trial"]) and ctx["design"]["n_feasible"] == \
        int(trials["feasible"].sum())
    html = render_html(ctx)
    assert report_status(html) == []
    assert "7 Design answer" in html and 'id="design-best"' in html and 'id="fig-convergence"' in html
    assert 'id="design-sensitivity"' in html and 'id="fig-pareto"' not in html  # one objective: no front
    assert "Design answer" not in render_html(build_context(tmp_path / "grid"))


@pytest.mark.slow
def test_on_a_continuous_space_the_optimiser_reaches_the_dense_grids_best(tmp_path):
    """Issue 23: on a continuous two-variable case (PTO damping x spring stiffness) the best
    feasible design of 20 trials is within 2 % of the best feasible AEP of a dense 7 x 7 grid
    (or above it: the grid's points straddle the fatigue constraint's boundary)."""
    from moorfat.studies import Study
    from moorfat.studies.optimise import optimise

    grid = Study.from_toml(CONTINUOUS).run(out=tmp_path / "grid", n_workers=2)
    conf = grid.configurations[grid.configurations["configuration"].map(lambda c: isinstance(c, int))]
    assert len(conf) == 49
    feasible = conf[conf["fatigue_life_years"] >= 5.0]
    reference = float(feasible["aep_MWh"].max())
    res = optimise(CONTINUOUS, tmp_path / "opt", n_workers=2)
    assert len(res.trials) == 20 and res.best["feasible"] is True
    best = res.best
    assert best["values"]["aep"] >= 0.98 * reference, (best, reference)
    assert best["design"]["fatigue_life_years"] >= 5.0
    # its numbers are a study's: the best design's configuration row, recomputed from the store
    assert res.study.meta["n_computed"] == 0
    row = res.study.configurations.iloc[0]
    assert row["aep_MWh"] == best["values"]["aep"]
    # the trials after the screening's are the sampler's own (continuous values, not the lattice)
    trials = res.trials
    assert trials[["device.pto_damping", "device.spring_stiffness"]].drop_duplicates().shape[0] == 20


@pytest.mark.slow
def test_the_lines_material_and_diameter_as_variables(tmp_path):
    """Issue 23 item 2: the tether's material and diameter ([device] tether_material,
    tether_diameter: the line description) as optimiser variables. Each trial is the study's
    configuration of that line bit for bit: its records simulated with the line's EA (new
    records per line: the stiffness changes the loads and the energy) and its fatigue
    component (``line = "tether"``) the line's."""
    from moorfat.studies import Study
    from moorfat.studies.optimise import optimise

    path = GRID.parent / "line.toml"
    study = Study.from_toml(path)
    eas = [rs.device.tether_ea for rs in study.records_by_configuration]
    assert len(set(eas)) == 4  # the chains' EA (modulus x area of each material and diameter)
    grid = study.run(out=tmp_path / "grid", n_workers=2)
    conf = grid.configurations[grid.configurations["configuration"].map(lambda c: isinstance(c, int))]
    keys = ["device.tether_material", "device.tether_diameter"]
    res = optimise(path, tmp_path / "opt", n_workers=2)
    trials = res.trials
    assert len(trials) == 4 and (trials["n_computed"] == 4).all()  # every line its own records
    assert len(set(";".join(trials["records"]).split(";"))) == 16
    merged = trials.merge(conf, on=keys, suffixes=("", "_grid"))
    assert len(merged) == 4
    assert (merged["objective.aep"] == merged["aep_MWh_grid"]).all()
    assert (merged["fatigue_life_years"] == merged["fatigue_life_years_grid"]).all()
    assert merged["objective.aep"].nunique() == 4  # the line's stiffness changes the energy
    feasible = conf[conf["fatigue_life_years"] >= 10.0]
    best = feasible.loc[feasible["aep_MWh"].idxmax()]
    assert res.best["params"] == {k: best[k] for k in keys}
    # trials in parallel: two at a time (one study of two configurations), on the dask executor with 2
    # workers, a new store: the same four rows bit for bit, each record computed once
    text = path.read_text().replace('"../../../src/', f'"{Path(__file__).parents[1]}/src/')
    (tmp_path / "par.toml").write_text(text.replace("n_trials = 4\n", "n_trials = 4\nparallel_trials = 2\n"))
    par = optimise(tmp_path / "par.toml", tmp_path / "par", executor="dask", n_workers=2).trials
    assert len(par) == 4 and par["n_computed"].sum() == 16
    both = par.merge(trials, on=keys, suffixes=("", "_seq"))
    assert len(both) == 4 and (both["objective.aep"] == both["objective.aep_seq"]).all()
    assert (both["fatigue_life_years"] == both["fatigue_life_years_seq"]).all()


def test_the_design_space_helpers_by_hand():
    from moorfat.studies.optimise import Variable
    from moorfat.studies.screening import (candidate_designs, corrected, design_key, finite_space, nearest_untried,
                                           screened, variable_values, warm_start)

    imm = Variable(key="device.immersion", kind="choice", choices=(0.0, 7.5))
    damp = Variable(key="device.pto_damping", kind="float", low=1.0e5, high=3.0e5, step=1.0e5)
    ctrl = Variable(key="device.control", kind="choice", choices=("none", "latching"))
    stiff = Variable(key="device.spring_stiffness", kind="float", low=1.0, high=100.0, log=True)
    assert variable_values(damp) == [1.0e5, 2.0e5, 3.0e5] and variable_values(stiff) is None
    assert variable_values(stiff, 3) == pytest.approx([1.0, 10.0, 100.0])
    assert variable_values(Variable(key="x", kind="integer", low=1, high=7, step=3)) == [1, 4, 7]
    assert not screened("device.control") and not screened("simulation.duration") and screened("device.pto_damping")
    space = finite_space([imm, damp, ctrl])
    assert len(space) == 12 and finite_space([imm, stiff]) is None
    designs, finite = candidate_designs([imm, damp, ctrl])
    assert finite and len(designs) == 6 and all("device.control" not in d for d in designs)  # control not screened
    designs, finite = candidate_designs([imm, stiff])
    assert not finite and len(designs) == 2 * 17  # a lattice over the continuous range
    tried = {design_key({"device.immersion": 0.0, "device.pto_damping": 1.0e5, "device.control": "none"})}
    asked = {"device.immersion": 0.0, "device.pto_damping": 1.0e5, "device.control": "none"}
    assert nearest_untried(space, [imm, damp, ctrl], asked, tried) == \
        {"device.immersion": 0.0, "device.pto_damping": 2.0e5, "device.control": "none"}  # 0.5 away, not 1
    assert nearest_untried(space[:1], [imm, damp, ctrl], asked, tried) is None
    # the warm start: most energy among the designs whose screened life passes, then the least violating
    screening = pd.DataFrame({"device.pto_damping": [1.0, 2.0, 3.0, 4.0], "aep_MWh": [10.0, 20.0, 30.0, 40.0],
                              "fatigue_life_years": [40.0, 25.0, 15.0, 18.0], "error": ""})
    cons = {"fatigue_life_years": {"min": 20.0}}
    assert [d["device.pto_damping"] for d in warm_start(screening, ["device.pto_damping"], cons, 3)] == [2.0, 1.0, 4.0]
    # its bias corrected by the time domain: the trials' life is 0.8 of the screening's, the energy 0.5
    runs = [({"device.pto_damping": 1.0}, {"aep_MWh": 5.0, "fatigue_life_years": 32.0}),
            ({"device.pto_damping": 2.0}, {"aep_MWh": 10.0, "fatigue_life_years": 20.0}),
            ({"device.pto_damping": 2.5}, {"aep_MWh": 1.0, "fatigue_life_years": 1.0})]  # not screened: ignored
    scaled = corrected(screening, ["device.pto_damping"], runs)
    assert scaled["fatigue_life_years"].tolist() == pytest.approx([32.0, 20.0, 12.0, 14.4])
    assert scaled["aep_MWh"].tolist() == pytest.approx([5.0, 10.0, 15.0, 20.0])
    assert warm_start(scaled, ["device.pto_damping"], cons, 1) == [{"device.pto_damping": 2.0}]
    assert corrected(screening, ["device.pto_damping"], runs[2:]) is None


def _cli(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "moorfat.cli", *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, start_new_session=True, **kw)


@pytest.mark.slow
def test_a_killed_optimisation_continues_and_a_finished_one_runs_nothing(tmp_path):
    study = _write(tmp_path, '''
[optimise]
objective = "aep"
n_trials = 5
seed = 3
n_startup_trials = 2
[optimise.variables]
"device.immersion" = { choices = [0.0, 7.5] }
"device.pto_damping" = { low = 1.0e5, high = 3.5e5 }
[optimise.constraints]
fatigue_life_years = { min = 10.0 }
''')
    out = tmp_path / "opt"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = _cli("optimise", str(study), "--out", str(out), "--no-report", "--workers", "1", env=env)
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline:  # kill it once two trials are stored
        if (out / "trials.csv").is_file() and len(pd.read_csv(out / "trials.csv")) >= 2:
            break
        if proc.poll() is not None:
            pytest.fail(f"finished before the kill: {proc.stdout.read()}")
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = pd.read_csv(out / "trials.csv")
    assert 2 <= len(before) < 5
    proc = _cli("optimise", str(study), "--out", str(out), "--no-report", "--workers", "1", env=env)
    text = proc.communicate(timeout=900)[0]
    assert proc.returncode == 0, text
    after = pd.read_csv(out / "trials.csv")
    assert len(after) == 5 and (after["state"] == "complete").all()
    cols = ["trial", "device.immersion", "device.pto_damping", "objective.aep"]
    pd.testing.assert_frame_equal(after[cols].head(len(before)), before[cols])  # the stored trials kept
    keys = [json.loads(line)["key"] for line in (out / "records.jsonl").read_text().splitlines() if line.strip()]
    assert len(keys) == len(set(keys))  # no record computed twice
    size = (out / "records.jsonl").stat().st_size
    proc = _cli("optimise", str(study), "--out", str(out), "--no-report", "--workers", "1", env=env)
    text = proc.communicate(timeout=600)[0]
    assert proc.returncode == 0, text
    assert "0 evaluated now" in text and "0 records computed" in text, text
    assert (out / "records.jsonl").stat().st_size == size
    pd.testing.assert_frame_equal(pd.read_csv(out / "trials.csv"), after)


def test_objectives_and_the_best_design_by_hand():
    from moorfat.studies.optimise import Variable, best_design, objective_values

    row = {"aep_MWh": 30.0, "line_mass_kg": 1.5e4}
    assert objective_values(row, ["aep", "aep_per_line_mass", "line_mass"]) == [30.0, 30.0 / 1.5e4, 1.5e4]
    assert np.isnan(objective_values({"aep_MWh": 30.0, "line_mass_kg": float("nan")}, ["aep_per_line_mass"])[0])
    v = [Variable(key="device.pto_damping", kind="float", low=1.0, high=4.0)]
    trials = pd.DataFrame({"trial": [0, 1, 2, 3], "state": "complete", "device.pto_damping": [1.0, 2.0, 3.0, 4.0],
                           "objective.aep": [10.0, 20.0, 30.0, 25.0], "objective.line_mass": [1.0, 3.0, 2.0, 1.5],
                           "fatigue_life_years": [30.0, 25.0, 5.0, 22.0],
                           "constraint.fatigue_life_years": [-0.5, -0.25, 0.75, -0.1],
                           "feasible": [True, True, False, True]})
    cons = {"fatigue_life_years": {"min": 20.0}}
    one = best_design(trials, v, ["aep"], ["maximize"], cons)
    assert one["trial"] == 3 and one["feasible"] and one["params"] == {"device.pto_damping": 4.0}
    two = best_design(trials, v, ["aep", "line_mass"], ["maximize", "minimize"], cons)
    assert two["pareto_trials"] == [0, 3]  # trial 1 is dominated by 3, trial 2 infeasible
    strict = {"fatigue_life_years": {"min": 40.0}}  # no trial meets it: the least-violating one, and by how much
    infeasible = trials.assign(feasible=False, **{"constraint.fatigue_life_years": [0.25, 0.375, 0.875, 0.45]})
    none = best_design(infeasible, v, ["aep"], ["maximize"], strict)
    assert not none["feasible"] and none["trial"] == 0
    assert "fatigue_life_years >= 40: 30" in none["reason"]
