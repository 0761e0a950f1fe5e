"""One configuration over a site: annual damage, seeds, tides, resuming, the CLI."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from moorfat.inputs import config as config
from moorfat.studies.pool import RecordSpec
from moorfat.cli import main
from moorfat.constants import SECONDS_PER_YEAR
from moorfat.datafiles import examples_folder
from moorfat.errors import InputError
from moorfat.fatigue import assess_run, count_cycles
from moorfat.studies.site_fatigue import JOURNAL, run_site_fatigue, site_cases
from moorfat.waves.scatter import load_scatter_table

EXAMPLE = examples_folder() / "sphere-irregular.toml"
TOY = """# site: toy site
# source: made up for a test
# period: tp
# height: hm0
# units: m, s
# values: percent
# directions: merged
# rows: height
# tide: -0.5 0.25; 0.5 0.75
Hm0/Tp,7.0,9.0
1.5,60,0
2.5,0,40
"""


@pytest.fixture()
def toy(tmp_path):
    p = tmp_path / "toy.csv"
    p.write_text(TOY)
    return load_scatter_table(p)


def short_spec(duration: float = 300.0) -> RecordSpec:
    return RecordSpec.from_file(EXAMPLE, [f"simulation.duration={duration}"])


def test_site_annual_damage_equals_the_hand_sum_of_single_runs(toy):
    """Each (sea state, tide) record run alone through `moorfat simulate`'s path, its damage
    weighted by hand: D_year = sum D p_ss p_tide year / T."""
    spec = short_spec()
    res = run_site_fatigue(spec, toy, n_workers=1)
    assert res.n_failed == 0 and res.covered_probability == pytest.approx(1.0)
    assert res.damage.sizes == {"sea_state": 2, "tide": 2, "seed": 1, "component": 1}
    base = config.load(EXAMPLE, ["simulation.duration=300.0"])
    hand_damage = hand_energy = hand_effective = hand_moment = 0.0
    for hm0, tp, p_ss in ((1.5, 7.0, 0.6), (2.5, 9.0, 0.4)):
        for level, p_tide in ((-0.5, 0.25), (0.5, 0.75)):
            spec = base.spec.at_level(level).with_waves(hs=hm0, tp=tp)  # the water at the level, the same device
            cfg = config.RunConfig(source=base.source, data=base.data, spec=spec)
            ds = config.run(cfg)
            row = assess_run(ds, base.fatigue, spectral=False).iloc[0]
            hand_damage += row["damage_per_record"] * p_ss * p_tide * SECONDS_PER_YEAR / row["duration_s"]
            cyc = count_cycles(ds["tension_fairlead"].sel(time=slice(row["record_start_s"], None)).values)
            hand_moment += (float((cyc["count"] * cyc["range"] ** 3).sum()) * p_ss * p_tide * SECONDS_PER_YEAR
                            / row["duration_s"])
            summary = json.loads(ds.attrs["summary"])
            hand_energy += summary["mean_power_W"] * p_ss * p_tide * SECONDS_PER_YEAR / 3.6e9
            hand_effective += summary["mean_effective_power_W"] * p_ss * p_tide * SECONDS_PER_YEAR / 3.6e9
    assert res.annual.loc["tether", "damage_per_year"] == pytest.approx(hand_damage, rel=1e-12)
    assert res.energy_MWh_per_year == pytest.approx(hand_energy, rel=1e-12)
    assert res.effective_energy_MWh_per_year == pytest.approx(hand_effective, rel=1e-12)
    # the DEL of one year (m = 3, 1 Hz x one year) from the counted cycles by hand
    assert res.annual.loc["tether", "del_N"] == pytest.approx((hand_moment / SECONDS_PER_YEAR) ** (1 / 3), rel=1e-9)
    # the tide moves the device: the higher level stretches the spring, so more pretension
    cases = res.cases.drop_duplicates("tide")
    assert cases["pretension_N"].iloc[1] > cases["pretension_N"].iloc[0]
    assert res.annual.loc["tether", "life_years"] == pytest.approx(1.0 / hand_damage, rel=1e-12)  # DFF 1


def test_seeds_give_the_spread_and_dff_scales_the_life(toy):
    spec = short_spec(200.0)
    res = run_site_fatigue(spec, toy, tides=[(0.0, 1.0)], seeds=(1, 2, 3), dff=3.0, n_workers=1)
    d = res.damage["record_damage"].isel(component=0, tide=0)
    assert d.sizes["seed"] == 3 and bool((d.std("seed") > 0).all())
    assert np.allclose(res.damage["damage_mean"].isel(component=0, tide=0), d.mean("seed"), rtol=1e-12)
    r = res.annual.loc["tether"]
    assert 0 < r["seed_cov"] < 1
    assert r["life_years"] == pytest.approx(1.0 / (3.0 * r["damage_per_year"]), rel=1e-12)


def test_an_interrupted_run_resumes_with_only_the_missing_records(toy, tmp_path):
    spec = short_spec(200.0)
    out = tmp_path / "run"
    first = run_site_fatigue(spec, toy, seeds=(1, 2), out=out, n_workers=1)
    assert (first.n_computed, first.n_reused) == (8, 0)
    # simulate a crash after three records: keep three journal lines and half a fourth
    lines = (out / JOURNAL).read_text().splitlines()
    (out / JOURNAL).write_text("\n".join(lines[:3]) + "\n" + lines[3][: len(lines[3]) // 2])
    for name in ("site_fatigue.json", "damage.nc", "cases.csv"):
        (out / name).unlink()
    again = run_site_fatigue(spec, toy, seeds=(1, 2), out=out, n_workers=1)
    assert (again.n_computed, again.n_reused) == (5, 3)
    assert again.annual.loc["tether", "damage_per_year"] == first.annual.loc["tether", "damage_per_year"]
    assert json.loads((out / "site_fatigue.json").read_text())["complete"] is True
    # all done: nothing is recomputed
    done = run_site_fatigue(spec, toy, seeds=(1, 2), out=out, n_workers=1)
    assert (done.n_computed, done.n_reused) == (0, 8)
    # another input (PTO damping) is another record: recomputed, never mixed up
    other = run_site_fatigue(spec.with_device(pto_damping=1.25e5), toy, seeds=(1, 2), out=out, n_workers=1)
    assert (other.n_computed, other.n_reused) == (8, 0)
    assert other.annual.loc["tether", "damage_per_year"] != first.annual.loc["tether", "damage_per_year"]


def test_site_cases_need_irregular_waves_and_name_a_cell_without_tp(toy):
    spec = short_spec()
    with pytest.raises(InputError, match="waves.kind"):
        site_cases(spec.with_waves(kind="regular", amplitude=1.0, period=8.0), toy)
    douro = load_scatter_table("douro")
    with pytest.raises(InputError, match=r"douro\.csv.*cell Te = "):
        site_cases(spec.with_waves(spectrum="torsethaugen"), douro, tp_method="moments")
    # the default (moments-clipped) runs every cell and records the Te reached
    _, clipped = site_cases(spec.with_waves(spectrum="torsethaugen"), douro, tides=[(0.0, 1.0)])
    assert clipped["sea_state"].nunique() == 47 and clipped["clipped"].any()
    exact = ~clipped["clipped"]
    assert np.allclose(clipped.loc[exact, "te_achieved"], clipped.loc[exact, "period"], atol=1e-6)
    records, cases = site_cases(spec, douro, tp_method="ratio")
    assert len(records) == 47 * 2 and len(set(cases["label"])) == len(records)
    with pytest.raises(InputError, match="fatigue"):
        run_site_fatigue(spec.with_fatigue(()), douro)


def test_cli_site_fatigue_writes_results_and_refuses_a_config_without_components(toy, tmp_path):
    out = tmp_path / "cli"
    assert main(["site-fatigue", str(EXAMPLE), "--site", toy.path, "--out", str(out), "--n-seeds", "2",
                 "--set", "simulation.duration=200", "--workers", "1", "--dff", "3",
                 "--plot", str(out / "damage.png")]) == 0
    assert (out / "damage.png").stat().st_size > 10_000
    summary = json.loads((out / "site_fatigue.json").read_text())
    assert summary["n_records"] == 8 and summary["complete"] and summary["components"]["tether"]["dff"] == 3.0
    assert (out / "damage.nc").is_file() and (out / "cases.csv").is_file()
    bare = tmp_path / "bare.toml"
    bare.write_text(EXAMPLE.read_text().split("[[fatigue.components]]")[0])
    proc = subprocess.run([sys.executable, "-m", "moorfat.cli", "site-fatigue", str(bare), "--site", toy.path,
                           "--out", str(tmp_path / "never")], capture_output=True, text=True)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert str(bare) in proc.stderr and "fatigue" in proc.stderr
    assert not (tmp_path / "never").exists()


def test_rainflow_site_damage_agrees_with_the_frequency_domain_dirlik_estimate(toy):
    """Independent check: the time-domain rainflow damage of the site against the linear
    frequency-domain tension spectra with Dirlik's range distribution (no time domain).
    Measured: Dirlik / rainflow = 0.966 for the sphere (one 30-minute seed per case) and
    0.974 for the cylinder; narrow-band is conservative (1.005, 1.015)."""
    spec = RecordSpec.from_file(EXAMPLE)
    res = run_site_fatigue(spec, toy, seeds=(1,))
    r = res.annual.loc["tether"]
    assert r["damage_per_year_dirlik"] == pytest.approx(r["damage_per_year"], rel=0.08)
    assert r["damage_per_year_narrow_band"] > r["damage_per_year_dirlik"]
    per_cell = res.damage["damage_per_year_dirlik"] / res.damage["damage_per_year"]
    assert float(abs(per_cell - 1).max()) < 0.15


@pytest.mark.slow
def test_cli_interrupted_by_ctrl_c_keeps_every_finished_record(toy, tmp_path):
    """Ctrl-C (SIGINT) during a long site run: exit status 130, every journal line a whole
    record, and the rerun computes only the records that were missing."""
    import signal
    import time

    out = tmp_path / "long"
    cmd = [sys.executable, "-m", "moorfat.cli", "site-fatigue", str(EXAMPLE), "--site", toy.path, "--out", str(out),
           "--n-seeds", "600"]  # 2 400 thirty-minute records (about 20 ms each, 2 workers): far longer than the wait
    def as_a_terminal_starts_it():
        # Ctrl-C as a user's shell delivers it: SIGINT at its default and not blocked in the
        # child, whatever the test process inherited (a child started with SIGINT ignored or
        # blocked never raises KeyboardInterrupt: in a full CI suite the run then finished
        # and exited 0)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})

    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=as_a_terminal_starts_it)
    journal = out / JOURNAL
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.is_file() and journal.read_text().count("\n") >= 20:
            break
        time.sleep(0.1)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "interrupted" in err, (
        proc.returncode, err[-300:], signal.getsignal(signal.SIGINT), signal.pthread_sigmask(signal.SIG_BLOCK, []))
    lines = journal.read_text().splitlines()
    assert 20 <= len(lines) < 2400
    rows = [json.loads(line) for line in lines]  # every line is a complete record
    assert len({r["key"] for r in rows}) == len(rows)
    assert not (out / "site_fatigue.json").exists()
    again = subprocess.run(cmd, capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    summary = json.loads((out / "site_fatigue.json").read_text())
    assert summary["n_reused"] == len(rows) and summary["n_computed"] == 2400 - len(rows)


def test_mean_level_reference_is_reported_not_weighted(toy, tmp_path):
    """A fraction-0 mean level: same weighted damage and energy as without it; tide loss from it."""
    spec = short_spec(200.0)
    plain = run_site_fatigue(spec, toy, n_workers=1)
    ref = run_site_fatigue(spec, toy, n_workers=1, mean_level_reference=True, out=tmp_path / "ref")
    assert ref.damage.sizes["tide"] == 3
    assert ref.annual.loc["tether", "damage_per_year"] == pytest.approx(
        plain.annual.loc["tether", "damage_per_year"], rel=1e-12)
    assert ref.effective_energy_MWh_per_year == pytest.approx(plain.effective_energy_MWh_per_year, rel=1e-12)
    t = ref.tides.set_index("tide_level")
    assert bool(t.loc[0.0, "reference"]) and not bool(t.loc[0.5, "reference"])
    weighted = float((t["effective_energy_MWh_per_year"] * t["tide_fraction"]).sum())
    assert weighted == pytest.approx(ref.effective_energy_MWh_per_year, rel=1e-12)
    assert ref.tide_loss == pytest.approx(1 - weighted / t.loc[0.0, "effective_energy_MWh_per_year"], rel=1e-12)
    written = json.loads((tmp_path / "ref" / "site_fatigue.json").read_text())
    assert written["tide_loss"] == pytest.approx(ref.tide_loss) and len(written["tides"]) == 3
    assert (tmp_path / "ref" / "tides.csv").is_file()
