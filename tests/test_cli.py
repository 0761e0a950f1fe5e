"""CLI: simulate, examples, --set, and one-line errors with exit status 2 on bad input."""

from __future__ import annotations

import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import xarray as xr

from moorfat.cli import main
from moorfat.datafiles import examples_folder

EXAMPLE = examples_folder() / "sphere-irregular.toml"


def _short(tmp_path: Path, text: str | None = None, **replace) -> Path:
    """A copy of the irregular example with a short record, optionally edited."""
    src = text if text is not None else EXAMPLE.read_text().replace("duration = 1800.0", "duration = 120.0")
    for old, new in replace.items():
        assert old in src, old
        src = src.replace(old, new)
    path = tmp_path / "case.toml"
    path.write_text(src)
    return path


def test_version_and_help():
    out = subprocess.run([sys.executable, "-m", "moorfat.cli", "--version"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.startswith("moorfat ")
    out = subprocess.run([sys.executable, "-m", "moorfat.cli", "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "simulate" in out.stdout


def test_study_and_optimise_take_the_same_executor_options():
    """``moorfat study`` and ``moorfat optimise`` define --executor, --workers and --scheduler in
    one place (cli/simulate.py add_executor_options): same names, defaults, choices and help."""
    from moorfat.cli.main import build_parser

    sub = next(a for a in build_parser()._actions if a.__class__.__name__ == "_SubParsersAction")

    def options(command):
        return {a.dest: (tuple(a.option_strings), a.default, a.choices, a.help, a.metavar, a.type)
                for a in sub.choices[command]._actions if a.dest in ("executor", "workers", "scheduler")}

    study, optimise = options("study"), options("optimise")
    assert set(study) == {"executor", "workers", "scheduler"}
    assert study == optimise
    assert study["executor"][1:3] == ("local", ("local", "dask"))
    args = build_parser().parse_args(["optimise", "s.toml", "--out", "o", "--executor", "dask", "--workers", "3",
                                      "--scheduler", "tcp://h:1"])
    assert (args.executor, args.workers, args.scheduler) == ("dask", 3, "tcp://h:1")


def test_simulate_writes_timeseries_and_summary(tmp_path):
    cfg = _short(tmp_path)
    out = tmp_path / "run"
    assert main(["simulate", str(cfg), "--out", str(out), "--set", "waves.hs=1.5"]) == 0
    ds = xr.open_dataset(out / "timeseries.nc", engine="h5netcdf")
    for name in ("eta", "surge", "heave", "stroke", "tension_fairlead", "tension_pto", "pto_power"):
        assert name in ds and ds[name].dims == ("time",) and ds[name].attrs["units"]
    summary = json.loads((out / "summary.json").read_text())
    for key in ("mean_power_W", "max_tension_N", "min_tension_N", "std_tension_N"):
        assert key in summary
    assert summary["inputs"]["waves"]["hs"] == 1.5  # the override is echoed
    assert summary["max_tension_N"] == pytest.approx(float(ds.tension_fairlead.sel(time=slice(summary["summary_start_s"], None)).max()))
    assert summary["max_tension_N"] > summary["pretension_N"] > summary["min_tension_N"]


def test_examples_list_and_copy(tmp_path, capsys):
    assert main(["examples"]) == 0
    listed = capsys.readouterr().out
    for name in ("sphere-regular.toml", "sphere-irregular.toml", "cylinder-irregular.toml"):
        assert name in listed
    assert main(["examples", "--copy", str(tmp_path / "ex")]) == 0
    copied = sorted(p.name for p in (tmp_path / "ex").glob("*.toml"))
    assert {"sphere-regular.toml", "sphere-irregular.toml", "cylinder-irregular.toml"} <= set(copied)
    for p in (tmp_path / "ex").glob("*.toml"):
        tomllib.loads(p.read_text())


@pytest.mark.parametrize(
    "edit, key",
    [
        ({"pretension = 1.0e6\n": ""}, "device.pretension"),                           # missing field
        ({"radius = 7.5": "radius = -7.5"}, "device.radius"),                         # negative radius
        ({"water_depth = 60.0": "water_depth = -60.0"}, "device.water_depth"),        # negative depth
        ({"tether_length = 60.0": "tether_length = 75.0"}, "device.tether_length"),   # tether too long
        ({"immersion = 0.0": "immersion = 55.0"}, "device.immersion"),                # into the seabed
        ({"pto_damping = 2.5e5": "pto_damping = 2.5e5\ncolour = 3"}, "device.colour"),  # unknown key
        ({'kind = "irregular"': 'kind = "choppy"'}, "waves.kind"),
        ({"dt = 0.1": "dt = -0.1"}, "simulation.dt"),
        ({'signal = "tension_fairlead"': 'signal = "tension_anchor"'}, "fatigue.components[0].signal"),
        ({"diameter = 0.076": "diameter = -0.076"}, "diameter"),
        ({'grade = "R4"': 'grade = "R4"\nmbs = 5.0e6'}, "mbs"),                       # MBS off the grade formula
        ({'curve = "dnv-studless-chain"': 'curve = "dnv-no-such-curve"'}, "dnv-no-such-curve"),
        ({'name = "tether"\n': 'name = "tether"\ncolour = "red"\n'}, "fatigue.components[0]"),
    ],
)
def test_bad_input_one_line_exit_2_nothing_written(tmp_path, edit, key):
    cfg = _short(tmp_path, **edit)
    out = tmp_path / "never"
    proc = subprocess.run(
        [sys.executable, "-m", "moorfat.cli", "simulate", str(cfg), "--out", str(out)], capture_output=True, text=True
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert str(cfg) in lines[0] and key in lines[0]
    assert "Traceback" not in proc.stderr
    assert not out.exists()


def test_unknown_override_key_and_debug_traceback(tmp_path):
    cfg = _short(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "moorfat.cli", "simulate", str(cfg), "--out", str(tmp_path / "o"),
                           "--set", "waves.colour=2"], capture_output=True, text=True)
    assert proc.returncode == 2 and "waves.colour" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    proc = subprocess.run([sys.executable, "-m", "moorfat.cli", "--debug", "simulate", str(cfg), "--out",
                           str(tmp_path / "o"), "--set", "waves.colour=2"], capture_output=True, text=True)
    assert proc.returncode != 0 and "Traceback" in proc.stderr


def test_cylinder_endstops_example_reports_hits_and_plots_a_snatch(tmp_path):
    """The bundled cylinder-endstops.toml: stop hits, max tension above the no-stop case."""
    cfg = examples_folder() / "cylinder-endstops.toml"
    assert main(["simulate", str(cfg), "--out", str(tmp_path / "stops"), "--set", "simulation.duration=600.0",
                 "--plot", str(tmp_path / "stops.png")]) == 0
    assert main(["simulate", str(cfg), "--out", str(tmp_path / "free"), "--set", "simulation.duration=600.0",
                 "--set", 'device.end_stop_law="none"']) == 0
    stops = json.loads((tmp_path / "stops" / "summary.json").read_text())
    free = json.loads((tmp_path / "free" / "summary.json").read_text())
    assert stops["end_stop_hits_upper"] > 0 and stops["end_stop_hits_lower"] > 0
    assert stops["max_tension_N"] > free["max_tension_N"]
    for key in ("end_stop_hits_upper", "end_stop_hits_lower", "slack_events", "max_snatch_tension_N"):
        assert key in stops
    assert (tmp_path / "stops.png").stat().st_size > 10_000
    ds = xr.open_dataset(tmp_path / "stops" / "timeseries.nc", engine="h5netcdf")
    assert ds.sizes["event"] > 0 and "event_peak_tension" in ds


def test_integration_failure_is_one_line_naming_time_and_state(tmp_path):
    """A quadratic PTO of 1e9 N (s/m)^2 passes the linear checks and runs away: one line."""
    cfg = _short(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "moorfat.cli", "simulate", str(cfg), "--out", str(tmp_path / "o"),
                           "--set", "device.pto_exponent=2", "--set", "device.pto_damping=1e9"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    line = proc.stderr.strip()
    assert len(line.splitlines()) == 1 and "t = " in line and "heave = " in line
    assert not (tmp_path / "o").exists()


def test_time_step_too_long_is_refused_before_the_run(tmp_path, capsys):
    """dt = 3 s (the step that used to run away) is refused by the time-step rule, before any BEM."""
    cfg = _short(tmp_path)
    assert main(["simulate", str(cfg), "--out", str(tmp_path / "o"), "--set", "simulation.dt=3.0"]) == 2
    line = capsys.readouterr().err.strip()
    assert len(line.splitlines()) == 1 and "simulation.dt = 3.0" in line and "allowed dt <= 0.2618 s" in line
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_demo_runs_the_default_study_to_its_report(tmp_path):
    """`moorfat demo`: the demo study's tables and report; the governing records' counted
    ranges (ranges_governing.csv) give, by Miner's sum, the damage the workers journaled."""
    import pandas as pd

    from moorfat.fatigue import components_from_config, miner_sum

    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out)]) == 0
    conf = pd.read_csv(out / "configurations.csv")
    numeric = conf
    assert conf["configuration"].tolist() == list(range(12)) and numeric["aep_MWh"].gt(0).all()
    assert len(pd.read_csv(out / "steps.csv")) == 4 * 3  # (immersion, control) groups x steps 0-2
    # extremes columns named as the study contract gives them (the demo's design return period: 50 years)
    ext_cols = ["mpm_tension_N", "return_tension_50y_N", "contour_tension_50y_N", "uls_utilisation"]
    assert numeric[ext_cols].notna().all().all() and not {"mpm_max_tension_N", "return_tension_N"} & set(conf)
    meta = json.loads((out / "study.json").read_text())
    gov = meta["governing"]
    cases = pd.read_csv(out / "cases.csv")
    sel = cases[(cases["configuration"] == gov["configuration"]) & (cases["sea_state"] == gov["sea_state"])
                & (cases["tide"] == gov["tide"])]
    ranges = pd.read_csv(out / "ranges_governing.csv")
    from moorfat.inputs.config import build_device

    demo = tomllib.loads((examples_folder() / "demo.toml").read_text())
    # the demo's component is its described tether (line = "tether")
    (comp, _), = components_from_config(demo["fatigue"], tether=build_device(demo["device"]).tether_line)
    for _, rec in sel.iterrows():
        r = ranges[(ranges["component"] == comp.name) & (ranges["seed"] == rec["seed"])]
        assert miner_sum(r["range_N"], r["count"], curve=comp) == pytest.approx(
            rec[f"fatigue.{comp.name}.damage_per_record"], rel=1e-9)
    for name in ("report.html", "report.pdf", "verification.json", "uls.csv", "extremes.csv"):
        assert (out / name).is_file(), name
    assert (out / "report.pdf").read_bytes()[:4] == b"%PDF"
    from moorfat.report.build import report_status

    assert report_status((out / "report.html").read_text()) == []  # every section rendered


def test_fatigue_section_assesses_several_components_like_the_fatigue_command(tmp_path):
    """A config's [fatigue] section: one fatigue.json entry per component, each equal to
    `moorfat fatigue` on the same record, signal and component."""
    cfg = examples_folder() / "cylinder-irregular.toml"
    out = tmp_path / "run"
    assert main(["simulate", str(cfg), "--out", str(out), "--set", "simulation.duration=300.0",
                 "--set", "fatigue.n_ref=2.0e6"]) == 0
    fat = json.loads((out / "fatigue.json").read_text())
    assert set(fat["components"]) == {"tether", "unit_chain"}
    assert "fatigue" not in json.loads((out / "summary.json").read_text())
    cli_args = {
        "tether": ["--curve", "dnv-studless-chain", "--diameter", "0.076", "--grade", "R4"],
        "unit_chain": ["--curve", "api-studless-chain", "--diameter", "0.084", "--grade", "R4",
                       "--corrosion-allowance", "0.004", "--corroded-fraction", "0.5", "--signal", "tension_pto"],
    }
    for name, extra in cli_args.items():
        comp = fat["components"][name]
        assert comp["del_n_ref"] == 2.0e6
        js = tmp_path / f"{name}.json"
        assert main(["fatigue", str(out), *extra, "--n-ref", "2e6", "--json", str(js)]) == 0
        cli = json.loads(js.read_text())
        assert cli["signal"] == comp["signal"] and cli["curve"] == comp["curve"]
        assert cli["duration_s"] == pytest.approx(fat["duration_s"], rel=1e-12)
        for key in ("n_cycles", "damage_per_record", "damage_per_year", "del_N"):
            assert cli[key] == pytest.approx(comp[key], rel=1e-12), (name, key)
    # different curves and loads give different damages
    assert fat["components"]["tether"]["damage_per_record"] != fat["components"]["unit_chain"]["damage_per_record"]


def test_fatigue_command_over_seeds_reports_mean_and_spread(tmp_path):
    """Several records of one sea state (seeds): the mean and spread of damage equal those
    of the single-record results."""
    cfg = _short(tmp_path)
    singles = []
    for seed in (1, 2, 3):
        out = tmp_path / f"seed{seed}"
        assert main(["simulate", str(cfg), "--out", str(out), "--set", f"waves.seed={seed}"]) == 0
        js = tmp_path / f"s{seed}.json"
        assert main(["fatigue", str(out), "--curve", "dnv-studless-chain", "--diameter", "0.076", "--json",
                     str(js)]) == 0
        singles.append(json.loads(js.read_text()))
    js = tmp_path / "all.json"
    assert main(["fatigue", *(str(tmp_path / f"seed{s}") for s in (1, 2, 3)), "--curve", "dnv-studless-chain",
                 "--diameter", "0.076", "--json", str(js)]) == 0
    res = json.loads(js.read_text())
    d = [s["damage_per_record"] for s in singles]
    assert res["n_records"] == 3 and len(res["records"]) == 3
    assert res["damage_per_record"] == pytest.approx(sum(d) / 3, rel=1e-12)
    st = res["seed_statistics"]["damage_per_record"]
    mean = sum(d) / 3
    std = (sum((x - mean) ** 2 for x in d) / 2) ** 0.5
    assert st["std"] == pytest.approx(std, rel=1e-9) and st["std"] > 0
    assert st["min"] == min(d) and st["max"] == max(d)
    # the DEL of the seeds together is the one of the mean load moment
    m = singles[0]["del_m"]
    assert res["del_N"] == pytest.approx((sum(s["del_N"] ** m for s in singles) / 3) ** (1 / m), rel=1e-12)
