"""Generated study files (hypothesis): malformed and extreme values of the [study], [sweep],
[extremes] and [uls] keys, unknown and misspelt keys, broken sweeps and tide lists, through
the study-file reader, the expansion into records and the pre-run checks (nothing is
simulated). Allowed: a valid study or one InputError naming a key; nothing else."""

from __future__ import annotations

import copy
import tomllib

from generated import profile, scale_factors, time_limit, toml_values, typo
from hypothesis import event, given
from hypothesis import strategies as st

from moorfat.datafiles import examples_folder
from moorfat.errors import InputError
from moorfat.studies import Study
from moorfat.studies.checks import check_study
from moorfat.studies.spec import parse_study

BASE = tomllib.loads((examples_folder() / "demo.toml").read_text())
KEYS = [("study", k) for k in BASE["study"]] + [("extremes", k) for k in BASE["extremes"]] + \
    [("uls", k) for k in BASE["uls"]] + [("study", k) for k in ("seeds", "n_seeds", "base", "dff")]
SWEEP_KEYS = list(BASE["sweep"]) + ["device.radius", "device.end_stop_law", "simulation.dt", "waves.spectrum",
                                    "device.nope", "nosection.key", "device"]


@st.composite
def mutated_study(draw):
    data = copy.deepcopy(BASE)
    ops = []
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["set", "set", "scale", "delete", "typo", "sweep", "sweep_scaled", "tide",
                                   "unknown_section", "configurations"]))
        if op in ("set", "scale", "delete", "typo"):
            section, key = draw(st.sampled_from(KEYS))
            table = data.setdefault(section, {})
            if op == "set":
                table[key] = draw(toml_values)
            elif op == "scale" and isinstance(table.get(key), (int, float)) and not isinstance(table.get(key), bool):
                table[key] = table[key] * draw(scale_factors)
            elif op == "delete":
                table.pop(key, None)
            elif op == "typo" and key in table:
                table[typo(key, draw)] = table.pop(key)
        elif op == "sweep":
            data.setdefault("sweep", {})[draw(st.sampled_from(SWEEP_KEYS))] = draw(
                st.one_of(toml_values, st.lists(st.one_of(st.floats(-1e3, 1e7), st.sampled_from(["none", "x"])),
                                                max_size=3)))
        elif op == "sweep_scaled":
            data.setdefault("sweep", {})["device.pto_damping"] = {
                "base": draw(toml_values), "multipliers": draw(st.one_of(toml_values, st.lists(toml_values,
                                                                                             max_size=3)))}
        elif op == "tide":
            data["study"]["tide"] = draw(st.one_of(
                toml_values,
                st.lists(st.fixed_dictionaries({"level": st.floats(-5, 5), "fraction": st.floats(-0.5, 1.5)},
                                               optional={"pretension": st.floats(-1e6, 3e6)}), max_size=3)))
        elif op == "unknown_section":
            data[draw(st.sampled_from(["studdy", "sweeps", "uls2", "Device"]))] = {"a": 1}
        elif op == "configurations":
            data.pop("sweep", None)
            data["configurations"] = draw(st.one_of(
                toml_values, st.lists(st.dictionaries(st.sampled_from(["device.pto_damping", "device.immersion",
                                                                       "device.control", "waves.hs"]),
                                                      st.one_of(st.floats(-10, 1e6), st.sampled_from(["none"]))),
                                      max_size=3)))
        ops.append(op)
    return data, ops


@profile(max_examples=400)
@given(mutated_study())
def test_generated_study_files_are_valid_or_one_input_error(case):
    data, ops = case
    with time_limit():
        try:
            spec = parse_study(data, source=str(examples_folder() / "generated-study.toml"))
            study = Study(spec)
            records = study.expand()[0]
            problems = check_study(study, records, workers=2)
        except InputError as exc:
            text = str(exc)
            assert "\n" not in text and text, text
            event(f"refused: {exc.key}".split("[")[0])
            return
    n_tides = len({r.label.split("tide", 1)[1].split("-")[0] for r in records})
    assert records and len(records) == len(spec.configurations) * len(study.cells) * len(spec.seeds) * n_tides
    assert len({r.label for r in records}) == len(records)
    for p in problems:
        assert p.message and "\n" not in p.message
    event("valid" if not problems else "valid, with pre-run problems")
