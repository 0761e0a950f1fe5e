"""Generated run configurations (hypothesis): malformed and extreme values of every key,
unknown and misspelt keys, missing keys and sections, through the validation layer, a
tiny real run and the ``simulate`` command. Allowed: a correct run (finite outputs, no
partly written file) or one InputError (exit 2, one line)."""

from __future__ import annotations

import copy
import io
import math
import tempfile
import tomllib
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest
from generated import (assert_allowed_exit, assert_dataset_finite, assert_json_finite, assert_no_partial_files,
                       profile, scale_factors, time_limit, to_toml, toml_values, typo)
from hypothesis import event, given
from hypothesis import strategies as st

from moorfat.inputs import config as config
from moorfat.inputs import validation as validation
from moorfat.studies.pool import RecordSpec
from moorfat.cli import main
from moorfat.datafiles import examples_folder
from moorfat.errors import InputError
from moorfat.waves.specs import wave_components
from dataclasses import replace

EXAMPLES = {p.stem: data for p in sorted(examples_folder().glob("*.toml"))
            if "device" in (data := tomllib.loads(p.read_text())) and "study" not in data}  # run configurations
for _data in EXAMPLES.values():  # a BEM file named relative to its example: absolute, so copies still find it
    if "file" in _data.get("hydrodynamics", {}):
        _data["hydrodynamics"]["file"] = str(examples_folder() / _data["hydrodynamics"]["file"])
KEYS = [(s, k) for s in config.SCHEMA for k in config.SCHEMA[s]]
#: Keys that leave the hull, its immersion, the depth and the BEM grid alone (the cached
#: hydrodynamic model of the example still applies).
RUN_KEYS = [("device", k) for k in ("pretension", "spring_stiffness", "pto_damping", "pto_exponent", "end_stop_law",
                                    "stroke_total", "stroke_up", "stroke_down", "contact_stiffness",
                                    "contact_damping_ratio", "tether_stiffness", "loss_factor", "rated_power",
                                    "control", "latch_threshold", "lock_model", "tether_model", "hydrostatics",
                                    "end_stop_damping", "lock_damping")] + \
    [("waves", k) for k in config.SCHEMA["waves"] if k != "file"] + \
    [("simulation", k) for k in config.SCHEMA["simulation"]] + [("fatigue", "n_ref"), ("fatigue", "del_m")]
COMPONENT_KEYS = ["name", "curve", "diameter", "grade", "mbs", "signal", "corrosion_allowance", "corroded_fraction",
                  "kind", "area"]
CHOICE_TEXT = ["sphere", "Sphere", "sphree", "cylinder", "profile", "jonswap", "JONSWAP", "pm", "torsethaugen",
               "irregular", "regular", "calm", "record", "spring_damper", "damper", "none", "latching",
               "convolution", "state_space", "linear", "decoupled", "R4", "R9", "dnv-studless-chain", "nope", ""]


@st.composite
def mutated_config(draw, keys=KEYS, max_ops: int = 3, structural: bool = True):
    """An example configuration with 1..max_ops mutations; returns (data, ops)."""
    name = draw(st.sampled_from(sorted(EXAMPLES)))
    data = copy.deepcopy(EXAMPLES[name])
    ops = []
    for _ in range(draw(st.integers(1, max_ops))):
        kinds = ["set", "set", "scale", "scale", "choice", "delete", "component"]
        if structural:
            kinds += ["unknown", "drop_section", "not_table"]
        else:  # mostly plausible values: the runs are what is tested
            kinds = ["scale"] * 5 + ["choice", "set", "delete"]
        op = draw(st.sampled_from(kinds))
        section, key = draw(st.sampled_from(keys))
        table = data.setdefault(section, {}) if isinstance(data.get(section, {}), dict) else None
        if table is None:
            continue
        if op == "set":
            table[key] = draw(toml_values)
        elif op == "scale":
            num = [k for s, k in keys if s == section and isinstance(table.get(k), (int, float))
                   and not isinstance(table.get(k), bool)]
            if num:
                k = draw(st.sampled_from(num))
                value = table[k] * draw(scale_factors)
                table[k] = int(value) if isinstance(table[k], int) and abs(value) < 2**63 else value
        elif op == "choice":
            table[key] = draw(st.sampled_from(CHOICE_TEXT))
        elif op == "delete":
            table.pop(key, None)
        elif op == "component":
            fat = data.setdefault("fatigue", {})
            comps = fat.setdefault("components", [{}]) if isinstance(fat, dict) else None
            if isinstance(comps, list) and comps and isinstance(comps[0], dict):
                comps[0][draw(st.sampled_from(COMPONENT_KEYS + ["colour"]))] = draw(
                    st.one_of(toml_values, st.sampled_from(CHOICE_TEXT)))
        elif op == "unknown":
            table[typo(key, draw) if draw(st.booleans()) else draw(st.text("abcxyz_", min_size=1, max_size=8))] = 1.0
        elif op == "drop_section":
            data.pop(section, None)
        elif op == "not_table":
            data[section] = draw(st.one_of(st.integers(), st.text(max_size=5), st.lists(st.integers(), max_size=2)))
        ops.append((op, section, key))
    return data, ops


def _validate(data):
    """config.validate: a RunConfig or InputError; anything else fails the test."""
    try:
        return config.validate(data, source="generated.toml")
    except InputError as exc:
        event(f"rule {exc.rule}")
        line = str(exc)
        assert "\n" not in line and line, repr(line)
        assert exc.rule is not None or exc.key is not None or exc.source, line
        return None


@profile(max_examples=900)
@given(mutated_config())
def test_generated_configurations_validate_or_raise_input_error(case):
    """Validation only (no BEM, no synthesis): milliseconds per case whatever the values."""
    data, ops = case
    with time_limit(10.0):
        cfg = _validate(data)
        event("accepted" if cfg is not None else "refused")
        if cfg is None:
            return
        # an accepted configuration is honest: its budget is finite and its record's Hm0
        # is the asked hs (the spectrum-band rule against the real synthesis)
        rec, bem = validation.estimate_run(cfg.spec)
        assert rec.bytes > 0 and bem.bytes > 0
        if cfg.waves.kind == "irregular" and rec.n_wave_components <= 50_000:
            duration = cfg.settings.n_steps * cfg.settings.dt
            # the rule is about the discretised spectrum: its components' Hm0 (amplitudes
            # from the spectrum) is the asked hs
            spectral = wave_components(replace(cfg.spec.run_waves, random_amplitudes=False), duration=duration,
                                       source=cfg.source)
            assert spectral.hm0() == pytest.approx(float(cfg.waves.hs), rel=validation.HM0_TOLERANCE + 1e-9), ops
            if cfg.waves.random_amplitudes:
                # Rayleigh amplitudes: each component's variance is the spectral one times an
                # Exp(1) draw, so the record's m0 scatters about the spectrum's with the
                # standard deviation sqrt(sum var_i^2); within 6 of them
                comps = wave_components(cfg.spec.run_waves, duration=duration, source=cfg.source)
                var = 0.5 * spectral.amplitude**2
                m0 = 0.5 * float(np.sum(comps.amplitude**2))
                assert abs(m0 - var.sum()) <= 6.0 * math.sqrt(float(np.sum(var**2))), ops


@pytest.fixture(scope="module")
def hydro_models(sphere_hydro, cylinder_hydro):
    """Cached hydrodynamic models by RecordSpec.hydro_key of the bundled examples."""
    models = {}
    for name, data in EXAMPLES.items():
        spec = RecordSpec.from_data(data, source=str(examples_folder() / f"{name}.toml"))
        if data["device"]["floater"] == "file":  # the model of its BEM file (read, not solved)
            models[spec.hydro_key()] = config.hydro_for(spec.operating_point, spec.bem)
        else:
            models[spec.hydro_key()] = sphere_hydro if data["device"]["floater"] == "sphere" else cylinder_hydro
    return models


def _short(data: dict, duration: float) -> dict:
    sim = data.get("simulation")
    if isinstance(sim, dict) and isinstance(sim.get("duration"), (int, float)) and not isinstance(sim["duration"], bool):
        sim["duration"] = float(min(max(sim["duration"], 0.0), duration)) or sim["duration"]
    return data


def test_generated_runs_are_finite_and_written_whole(hydro_models, tmp_path_factory):
    """Non-geometry keys mutated, a record of at most 150 s run with the cached BEM."""
    from moorfat.cli.simulate import record_fatigue
    from moorfat.output import write_run
    from moorfat.sim.simulation import summarize

    stats = {"ran": 0, "refused": 0}
    out_root = tmp_path_factory.mktemp("runs")

    @profile(max_examples=70)
    @given(mutated_config(keys=RUN_KEYS, max_ops=2, structural=False))
    def case(c):
        data, ops = c
        data = _short(data, 150.0)
        with time_limit():
            cfg = _validate(data)
            if cfg is None:
                stats["refused"] += 1
                return
            hydro = _model_for(hydro_models, cfg.point, cfg.bem)
            try:
                ds = config.run(cfg, hydro=hydro)
            except InputError as exc:  # e.g. SimulationError: the record runs away
                assert "\n" not in str(exc)
                stats["refused"] += 1
                return
            assert_dataset_finite(ds)
            summary = summarize(ds)
            assert all(math.isfinite(v) for v in summary.values() if isinstance(v, float)), summary
            out = Path(tempfile.mkdtemp(dir=out_root))
            write_run(out, ds, summary)
            if cfg.fatigue:
                fat = record_fatigue(ds, cfg)
                for comp in fat["components"].values():
                    for k, v in comp.items():
                        assert not (isinstance(v, float) and math.isnan(v)), (k, comp)
            assert (out / "timeseries.nc").is_file() and (out / "summary.json").is_file()
            assert_no_partial_files(out)
            stats["ran"] += 1

    case()
    assert stats["ran"] >= 10, stats  # the generator reaches real runs, not only refusals


def test_generated_simulate_command_files(hydro_models, tmp_path_factory, monkeypatch):
    """``moorfat simulate`` on generated TOML files, in-process: exit 0 with whole, finite
    outputs, or exit 2 with one line and no output directory."""
    monkeypatch.setattr(config, "hydro_for", _cached_hydro_for(hydro_models))
    root = tmp_path_factory.mktemp("cli")
    codes = []

    @profile(max_examples=180)
    @given(mutated_config(max_ops=2), st.booleans())
    def case(c, garble):
        data, ops = c
        data = _short(data, 150.0)
        folder = Path(tempfile.mkdtemp(dir=root))
        text = to_toml(data)
        if garble:  # a broken TOML line as well
            text = text.replace("=", "", 1) if "=" in text else text + "=\n"
        cfg_path = folder / "case.toml"
        cfg_path.write_text(text)
        out = folder / "out"
        err, std = io.StringIO(), io.StringIO()
        with time_limit(), redirect_stderr(err), redirect_stdout(std):
            code = main(["simulate", str(cfg_path), "--out", str(out), "--max-memory", "1G"])
        assert_allowed_exit(code, err.getvalue(), str(ops))
        codes.append(code)
        if code == 0:
            assert_json_finite(out / "summary.json")
            if (out / "fatigue.json").exists():
                assert_json_finite(out / "fatigue.json")
        else:
            assert not out.exists() or not any(out.iterdir()), "a refused run wrote outputs"
        assert_no_partial_files(folder)

    case()
    assert codes.count(0) >= 5 and codes.count(2) >= 50, (codes.count(0), codes.count(2))


def _model_for(models, point, bem):
    """The cached model of this geometry, else that of the same hull kind (a pretension
    change moves a hull whose mass is given: the run is then approximate, which does not
    matter to these tests, whose point is that nothing crashes)."""
    from moorfat.hydro.library import model_key

    key = model_key(point, bem)
    if key in models:
        return models[key]
    return next(m for k, m in models.items() if f'"kind": "{point.device.floater.kind}"' in k)


def _cached_hydro_for(models):
    def hydro_for(point, bem):
        return _model_for(models, point, bem)

    return hydro_for


# ------------------------------------------------------------------ the issue's cases
@pytest.mark.parametrize("override, key, rule", [
    ("simulation.duration=1.0e9", "simulation.duration", "memory-budget"),
    ("simulation.dt=1e-6", "simulation.dt", "memory-budget"),
    ("waves.tp=0.5", "waves.tp", "spectrum-band"),
])
def test_issue_cases_are_one_line_exit_2_in_milliseconds(override, key, rule, capsys, tmp_path):
    import time

    cfg = examples_folder() / "sphere-irregular.toml"
    t0 = time.process_time()  # CPU time: the same on a busy machine as on an idle one
    with time_limit(10.0):
        code = main(["simulate", str(cfg), "--out", str(tmp_path / "o"), "--set", override])
    assert code == 2 and time.process_time() - t0 < 5.0
    line = capsys.readouterr().err.strip()
    assert len(line.splitlines()) == 1 and key in line, line
    with pytest.raises(InputError) as info:
        config.load(cfg, [override])
    assert info.value.rule == rule and info.value.key == key
    assert not (tmp_path / "o").exists()


def test_output_under_a_file_is_one_line_before_the_run(capsys):
    cfg = examples_folder() / "sphere-irregular.toml"
    assert main(["simulate", str(cfg), "--out", "/dev/null/x"]) == 2
    line = capsys.readouterr().err.strip()
    assert len(line.splitlines()) == 1 and "--out" in line and "/dev/null" in line


def test_max_memory_limit_names_the_key(capsys, tmp_path):
    cfg = examples_folder() / "sphere-irregular.toml"
    assert main(["simulate", str(cfg), "--out", str(tmp_path / "o"), "--max-memory", "1M"]) == 2
    line = capsys.readouterr().err.strip()
    assert "--max-memory limit of 1 MB" in line and "simulation.duration" in line
    assert main(["simulate", str(cfg), "--out", str(tmp_path / "o"), "--max-memory", "lots"]) == 2
    assert "--max-memory" in capsys.readouterr().err


def test_spectrum_outside_the_bem_range_is_refused():
    """Synthesis band wide enough, BEM range not: refused (the excitation there is zero)."""
    data = copy.deepcopy(EXAMPLES["sphere-irregular"])
    data["waves"].update(tp=2.0, omega_max=8.0)
    with pytest.raises(InputError) as info:
        config.validate(data)
    assert info.value.rule == "spectrum-bem-band" and "hydrodynamics.omega_min..omega_max" in str(info.value)
    data["hydrodynamics"]["omega_max"] = 8.0
    with pytest.raises(InputError) as info:  # dt 0.1 s no longer resolves 8 rad/s
        config.validate(data)
    assert info.value.rule == "dt-waves"
    data["simulation"]["dt"] = 0.05
    # the default mesh up to 8 rad/s, six panels per 0.96 m wavelength (0.16 m panels on
    # the 7.5 m sphere, 79 000 panels), is refused by the memory budget, naming the key
    with pytest.raises(InputError) as info:
        config.validate(data)
    assert info.value.rule == "memory-budget" and info.value.key == "hydrodynamics.panel_size"
    assert "omega_max" in str(info.value)
    data["hydrodynamics"]["panel_size"] = 1.14  # a coarse mesh given: runs (with a warning)
    assert config.validate(data).waves.tp == 2.0


def test_did_you_mean_for_misspelt_keys_and_choices():
    data = copy.deepcopy(EXAMPLES["sphere-irregular"])
    data["device"]["pto_dampng"] = 1.0
    with pytest.raises(InputError, match=r"did you mean 'pto_damping'"):
        config.validate(data)
    data = copy.deepcopy(EXAMPLES["sphere-irregular"])
    data["device"]["floater"] = "sphre"
    with pytest.raises(InputError, match=r"did you mean 'sphere'"):
        config.validate(data)
    with pytest.raises(InputError, match=r"did you mean 'simulation'"):
        config.validate({**EXAMPLES["sphere-irregular"], "simulaton": {}})


def test_radiation_pole_rule_matches_the_runaway(cylinder_hydro):
    """The cylinder's fastest radiation pole (-15.9 1/s) makes RK4 unstable above
    dt = 2.785 / 15.9 = 0.175 s: the rule refuses 0.18 s, which runs away, and passes 0.15 s."""
    data = copy.deepcopy(EXAMPLES["cylinder-endstops"])
    data["device"]["end_stop_law"] = "none"
    data["simulation"]["duration"] = 300.0
    data["waves"]["omega_max"] = data["hydrodynamics"]["omega_max"] = 2.5  # dt-waves allows 0.31 s
    for dt, ok in ((0.15, True), (0.18, False)):
        data["simulation"]["dt"] = dt
        cfg = config.validate(data)  # without the model the rule cannot know the pole
        if ok:
            ds = config.run(cfg, hydro=cylinder_hydro)
            assert np.all(np.isfinite(ds.surge.values))
        else:
            with pytest.raises(InputError) as info:
                config.run(cfg, hydro=cylinder_hydro)
            assert info.value.rule == "dt-stability" and "surge radiation" in str(info.value)
