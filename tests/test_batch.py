"""Batch API (moorfat.studies.pool) and the benchmark command (issue 6).

Short records (60-120 s), a coarse BEM mesh (panel size 2 m, 30 frequencies) in a
temporary cache shared with ``moorfat bench --quick``. Speed is never asserted here: the
targets are judged from the benchmark's JSON.
"""

from __future__ import annotations

import dataclasses
import json
import pickle

import numpy as np
import pytest

from moorfat import cli
from moorfat.studies import pool as batch
from moorfat.bench import benchmark as benchmark
from moorfat.hydro import library
from moorfat.inputs import config as config
from moorfat.studies.pool import RecordSpec, simulate_batch
from moorfat.cli.simulate import run_and_write
from moorfat.datafiles import examples_folder

EXAMPLE = examples_folder() / "sphere-irregular.toml"
COARSE = [f"hydrodynamics.{k}={v}" for k, v in benchmark.QUICK_HYDRODYNAMICS.items()]
SHORT = [*COARSE, "simulation.duration=120.0"]
RESULT_COLUMNS = ["label", "seed", "error", "mean_power_W", "max_tension_N", "min_tension_N", "mean_tension_N",
                  "std_tension_N", "time_of_max_tension_s", "slack_fraction", "pretension_N"]


@pytest.fixture(scope="module", autouse=True)
def bem_cache(tmp_path_factory):
    """A private BEM cache for this module (also seen by subprocesses)."""
    mp = pytest.MonkeyPatch()
    path = tmp_path_factory.mktemp("bem-cache")
    mp.setenv("MOORFAT_CACHE_DIR", str(path))
    library.clear()
    yield path
    library.clear()
    mp.undo()


@pytest.fixture(scope="module")
def base() -> RecordSpec:
    return RecordSpec.from_file(EXAMPLE, SHORT, label="base")


def _records(base: RecordSpec) -> list[RecordSpec]:
    out = []
    for k, (hs, tp) in enumerate([(1.0, 7.0), (2.0, 8.0), (3.0, 10.0)]):
        for c in (1.25e5, 2.5e5):
            out.append(base.with_waves(hs=hs, tp=tp).with_device(pto_damping=c).with_seed(10 + k))
    return out


def test_spec_is_frozen_picklable_and_hashable(base):
    spec = base.with_seed(3).with_waves(hs=1.5)
    assert pickle.loads(pickle.dumps(spec)) == spec
    assert hash(spec) == hash(pickle.loads(pickle.dumps(spec)))
    assert spec.waves_section["seed"] == 3 and spec.waves_section["hs"] == 1.5
    assert spec.effective_seed == 3
    # a new period key replaces the old one
    assert "tp" not in base.with_waves(te=7.0).waves_section
    # damping does not change the geometry key, immersion does
    assert base.with_device(pto_damping=1e5).hydro_key() == base.hydro_key()
    assert base.with_device(immersion=1.0, tether_length=59.0).hydro_key() != base.hydro_key()


def test_batch_equals_simulate_bit_for_bit(base, tmp_path):
    seed = 7
    spec = RecordSpec.from_file(EXAMPLE, SHORT, seed=seed)
    other = spec.with_device(pto_damping=1.25e5)
    library.clear()
    res = simulate_batch([other, spec, other], n_workers=2, keep_timeseries=True)
    assert res.n_failed == 0
    # the command line path: summary written by `moorfat simulate`
    written = run_and_write(str(EXAMPLE), str(tmp_path / "run"), [*SHORT, f"waves.seed={seed}"])
    row = res.summaries.loc[1]
    for key in RESULT_COLUMNS[3:] + ["ramp_duration_s", "summary_start_s"]:
        assert row[key] == written[key], key  # exact
    on_disk = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert row["max_tension_N"] == on_disk["max_tension_N"]
    # the time series, variable by variable, bit for bit
    ds_cli = config.run(config.load(EXAMPLE, [*SHORT, f"waves.seed={seed}"]))
    ds_batch = res.timeseries[1]
    assert set(ds_batch.data_vars) == set(ds_cli.data_vars)
    for name in ds_cli.data_vars:
        assert np.array_equal(ds_batch[name].values, ds_cli[name].values), name
    assert ds_batch.attrs["summary"] == ds_cli.attrs["summary"]
    # the same record twice in one batch gives the same bits
    for name in ds_cli.data_vars:
        assert np.array_equal(res.timeseries[0][name].values, res.timeseries[2][name].values)


def test_order_and_worker_independence(base):
    records = _records(base)
    serial = simulate_batch(records, n_workers=1).summaries[RESULT_COLUMNS]
    reverse = simulate_batch(records[::-1], n_workers=2, chunk_size=2).summaries[RESULT_COLUMNS]
    reverse = reverse.iloc[::-1].reset_index(drop=True)
    mixed = simulate_batch(records, n_workers=2, max_in_flight=1).summaries[RESULT_COLUMNS]
    assert serial["error"].isna().all()
    assert serial.reset_index(drop=True).equals(reverse)
    assert serial.equals(mixed)
    assert serial["seed"].tolist() == [10, 10, 11, 11, 12, 12]
    assert serial["mean_power_W"].nunique() == 6


def test_hydro_model_built_once_per_geometry(base, monkeypatch):
    calls = []
    real = library.solve

    def counting(point, bem):
        calls.append(point.device.name)
        return real(point, bem)

    monkeypatch.setattr(library, "solve", counting)
    library.clear()
    res = simulate_batch(_records(base)[:4], n_workers=2)
    assert res.n_failed == 0 and len(calls) == 1


def test_failing_record_is_reported_in_its_row(base):
    from moorfat.errors import InputError

    with pytest.raises(InputError, match="waves.kind"):  # typed waves: refused when the spec is made
        base.with_waves(kind="bogus")
    records = [
        base,
        base.with_waves(hs=-2.0),
        base.with_waves(hs=-1.0),
        base.with_settings(duration=60.0),
    ]
    seen = []
    res = simulate_batch(records, n_workers=2, on_result=lambda row, ds: seen.append(row["index"]))
    rows = res.summaries
    assert res.n_failed == 2
    assert rows.loc[0, "error"] is None and rows.loc[3, "error"] is None
    assert "InputError" in rows.loc[1, "error"] and "waves.hs" in rows.loc[1, "error"]
    assert "waves.hs" in rows.loc[2, "error"]
    assert np.isnan(rows.loc[1, "mean_power_W"])
    assert sorted(seen) == [0, 1, 2, 3]


def test_reference_integrator_is_the_same_loop(base):
    spec = base.with_settings(duration=30.0)
    hydro = batch.hydro_for_spec(spec)
    ds_ref = benchmark.reference_record(spec, hydro)
    ds = batch.run_record(spec, hydro)
    for name in ds.data_vars:
        assert np.array_equal(ds_ref[name].values, ds[name].values), name
    # the compiled loop is restored
    from numba.core.registry import CPUDispatcher

    from moorfat.sim import integrator as integrator

    assert isinstance(integrator.integrate, CPUDispatcher)


def test_bench_quick_writes_json(tmp_path, capsys):
    out = tmp_path / "bench.json"
    report = tmp_path / "bench.md"
    assert cli.main(["bench", "--quick", "--json", str(out), "--write-report", "--report", str(report)]) == 0
    result = json.loads(out.read_text())
    for key in benchmark.FIGURES:
        assert key in result
    if benchmark.endstop_spec() is None:  # until the bundled end-stop example exists
        assert result["sim_realtime_factor_endstops"] is None
    else:
        assert result["sim_realtime_factor_endstops"] > 0
    for key in ("sim_realtime_factor", "reference_ratio", "batch_records_per_second", "bem_seconds_per_frequency",
                "bem_cache_hit_seconds", "bem_engine_speedup", "peak_rss_MB", "exponent_record_length",
                "exponent_n_records"):
        assert isinstance(result[key], float) and np.isfinite(result[key]), key
    assert result["mode"] == "quick" and result["details"]["batch_failed"] == 0
    assert set(result["checks"]) == set(benchmark.TARGETS)
    from moorfat.lines.moordyn import moordyn_available

    if moordyn_available():  # the MoorDyn-coupled record is a bench figure
        assert result["moordyn_realtime_factor"] > 0 and result["moordyn_slowdown"] > 1
        assert "MoorDyn-coupled record" in report.read_text()
    assert result["machine"]["cores"] >= 1
    text = report.read_text()
    assert "sim_realtime_factor" in text and "quick" in text
    assert "sim_realtime_factor" in capsys.readouterr().out


def test_killed_worker_is_reported_and_the_batch_goes_on(base, monkeypatch):
    import os

    from moorfat.sim import reducers as reducers

    real = reducers.run_record

    def maybe_die(spec, hydro, **kwargs):
        if spec.label == "crash":
            os._exit(3)  # a worker killed by the OS (fork start: workers inherit this patch)
        return real(spec, hydro, **kwargs)

    monkeypatch.setattr(reducers, "run_record", maybe_die)
    records = [base.with_settings(duration=60.0), dataclasses.replace(base, label="crash"),
               base.with_settings(duration=60.0), base.with_settings(duration=60.0)]
    res = simulate_batch(records, n_workers=2, max_in_flight=1, mp_context="fork")
    rows = res.summaries
    assert "BrokenProcessPool" in rows.loc[1, "error"]
    assert rows.loc[[0, 2, 3], "error"].isna().all()
    assert rows.loc[0, "max_tension_N"] == rows.loc[2, "max_tension_N"]


def test_spawn_workers_give_the_same_bits(base):
    records = _records(base)[:2]
    fork = simulate_batch(records, n_workers=2, mp_context="fork").summaries[RESULT_COLUMNS]
    spawn = simulate_batch(records, n_workers=2, mp_context="spawn").summaries[RESULT_COLUMNS]
    assert fork.equals(spawn)


@pytest.mark.slow
def test_endstop_device_batch_equals_simulate(tmp_path):
    """The snatch features (end stops, slack, events) go through the batch unchanged."""
    example = examples_folder() / "cylinder-endstops.toml"
    if not example.is_file():
        pytest.skip("no bundled end-stop example")
    overrides = [*COARSE, "simulation.duration=300.0"]
    spec = RecordSpec.from_file(example, overrides, seed=5)
    res = simulate_batch([spec, spec.with_seed(6)], n_workers=2, keep_timeseries=True)
    assert res.n_failed == 0
    written = run_and_write(str(example), str(tmp_path / "run"), [*overrides, "waves.seed=5"])
    ds_cli = config.run(config.load(example, [*overrides, "waves.seed=5"]))
    assert res.timeseries[0].attrs["summary"] == ds_cli.attrs["summary"]
    for name in ds_cli.variables:
        assert np.array_equal(res.timeseries[0][name].values, ds_cli[name].values), name
    for key, value in json.loads(ds_cli.attrs["summary"]).items():
        assert res.summaries.loc[0, key] == value == written[key], key


def test_campaign_lines_split_the_wall_time():
    """The benchmark report's campaign lines: BEM + records + the rest = the wall time."""
    from moorfat.bench.campaigns import campaign_lines

    d = {"study": "case-study-1.toml", "wall_seconds": 70.0, "bem_seconds": 35.0, "records_seconds": 28.0,
         "rest_seconds": 7.0, "n_records": 1440, "records_per_second": 1440 / 63.0, "peak_rss_MB": 340.0}
    (line,) = campaign_lines({"campaign1_seconds": d})
    assert "70.0 s end to end = BEM 35.0 s (50 %;" in line and "remaining records 28.0 s (40 %" in line
    assert "22.9 per second" in line and "the rest 7.0 s" in line
    d2 = {**d, "study": "case-study-2.toml", "overrides": ("sizing.resimulate=false",),
          "phase_seconds": {"expand": 0.9, "records": 91.0, "fold": 4.3, "extremes": 18.2, "sizing": 0.5}}
    (line,) = campaign_lines({"campaign2_seconds": d2})
    assert "(`case-study-2.toml --set sizing.resimulate=false`)" in line
    assert "of it expand 0.9 s, fold 4.3 s, extremes 18.2 s, sizing 0.5 s)" in line


def test_deferred_geometries_are_solved_while_the_records_run(base, monkeypatch):
    """The local study executor defers the BEM of each geometry to the pool's loop: the
    rows equal those of models made beforehand, a geometry whose model fails gives error
    rows (sent to the workers with its chunks), and the solve time is reported."""
    from moorfat.studies.executors import LocalExecutor

    geoms = [base.with_device(immersion=z, tether_length=60.0 - z - 1.0) for z in (0.0, 1.0, 2.0)]
    records = [g.with_waves(hs=hs).with_seed(3) for g in geoms for hs in (1.0, 2.0)]
    keys, models, errors = batch.prepare_hydro(records)
    plain = {r["index"]: r for r, _ in batch.iter_batch(records, n_workers=1, keys=keys, models=models,
                                                          errors=errors)}
    library.clear()
    bad = records[2].hydro_key()
    real = batch.hydro_for_spec

    def failing(spec):
        if spec.hydro_key() == bad:
            raise RuntimeError("no mesh for this one")
        return real(spec)

    monkeypatch.setattr(batch, "hydro_for_spec", failing)
    with LocalExecutor(2) as ex:
        keys, models, errors = ex.prepare_hydro(records)
        assert all(isinstance(m, batch.Deferred) for m in models.values()) and len(models) == 3
        rows = {r["index"]: r for r in ex.map(records, keys=keys, models=models, errors=errors)}
        assert ex.hydro_seconds > 0
    assert sorted(rows) == list(range(6))
    for i in (2, 3):
        assert "no mesh for this one" in rows[i]["error"]
    for i in (0, 1, 4, 5):
        assert rows[i]["error"] is None
        assert rows[i]["summary"]["mean_power_W"] == plain[i]["summary"]["mean_power_W"]
        assert rows[i]["summary"]["max_tension_N"] == plain[i]["summary"]["max_tension_N"]
