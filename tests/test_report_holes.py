"""The report of any study the runner can produce: missing combinations are marked cells,
and a section that cannot be rendered says so while the rest of the report renders.

The study directory is written by hand (tests/study_fixture.py ``handmade_study``: no
simulation, the runner's layout, holes where a runner may leave them).
"""

from __future__ import annotations

import json
import logging
from html import unescape
from pathlib import Path

import pandas as pd
import pytest
from study_fixture import handmade_study
from test_report import SECTIONS, _parse

from moorfat.cli import main
from moorfat.report import build_context, build_report, render_html
from moorfat.report.build import NO_VALUE, format_number, report_status


@pytest.fixture()
def hand(tmp_path) -> Path:
    return handmade_study(tmp_path / "hand")


def _cells(page, table: str) -> list[dict]:
    return [c for c in page.cells if c["table"] == table]


def _dash(cell: dict) -> bool:
    """A marked empty cell: a dash, no value, a title saying why."""
    return cell["text"] == "–" and cell["data-value"] == "" and cell.get("title") == NO_VALUE \
        and "no-value" in cell.get("class", "")


def test_hand_made_study_with_missing_combinations_renders_every_section(hand):
    ctx = build_context(hand)
    assert ctx["failed"] == {}
    html = render_html(ctx)
    assert report_status(html) == []
    page = _parse(html)
    for sid in SECTIONS:
        assert f'<section id="{sid}" data-report-section="ok">' in html, sid
    assert "section-failed" not in html.split("</style>")[1]
    # optimal damping: one row per (immersion, sea state), one column per (step, tide case);
    # every combination the file holds is its value, every other a marked dash
    opt = pd.read_csv(hand / "optimal_damping.csv")
    given = {(r["device.immersion"], r["sea_state"], r["step"], r["tide"]): r["device.pto_damping"]
             for _, r in opt.iterrows()}
    groups, sea_states = sorted(opt["device.immersion"].unique()), sorted(opt["sea_state"].unique())
    steps, tides = sorted(opt["step"].unique()), sorted(opt["tide"].unique())
    cells = _cells(page, "optimal-damping")
    per_row = 4 + len(steps) * len(tides)
    assert len(cells) == len(groups) * len(sea_states) * per_row
    n_values = n_dashes = 0
    for i, (imm, ss) in enumerate((g, s) for g in groups for s in sea_states):
        row = {c["data-key"]: c for c in cells[i * per_row:(i + 1) * per_row]}
        assert float(row["device.immersion"]["data-value"]) == imm and int(row["sea_state"]["data-value"]) == ss
        for step in steps:
            for tide in tides:
                c = row[f"{step}|{tide}"]
                want = given.get((imm, ss, step, tide))
                if want is None:
                    assert _dash(c), (imm, ss, step, tide, c)
                    n_dashes += 1
                else:
                    assert float(c["data-value"]) == want and c["text"] == format_number(want, 1e-3)
                    n_values += 1
    assert n_values == len(opt) and n_dashes == len(groups) * len(sea_states) * len(steps) * len(tides) - len(opt)
    assert n_dashes == 16 and ctx["tradeoff"]["optimal_damping"]["n_missing"] == 16
    assert "16 cells: the study has no choice of that step for that sea state and tide case" in html
    # the row of a sea state a group lacks altogether is there, all dashes
    gone = [c for i in range(len(groups) * len(sea_states)) for c in cells[i * per_row:(i + 1) * per_row]
            if (groups[i // len(sea_states)], sea_states[i % len(sea_states)]) == (7.5, 3)]
    assert all(_dash(c) for c in gone[4:])
    # tides: configuration 3 has no tide case 1
    tides_file = pd.read_csv(hand / "tides.csv")
    rows = _cells(page, "tides")
    n_col = 1 + 2 * len(tides)
    for i in range(len(rows) // n_col):
        row = {c["data-key"]: c for c in rows[i * n_col:(i + 1) * n_col]}
        conf = row["configuration"]["data-value"]
        for t in tides:
            sel = tides_file[(tides_file["configuration"].astype(str) == conf) & (tides_file["tide"] == t)]
            if len(sel):
                assert float(row[f"aep.{t}"]["data-value"]) == sel["effective_energy_MWh_per_year"].iloc[0]
            else:
                assert (conf, t) == ("3", 1) and _dash(row[f"aep.{t}"]) and _dash(row[f"hits.{t}"])
    # a NaN of configurations.csv is a marked dash too
    energy = _cells(page, "configurations-energy")
    assert _dash(next(c for c in energy if c["data-key"] == "peaks_over_threshold_per_year"))


def test_the_damping_steps_table_is_steps_csv_and_a_step_can_be_the_recommended_design(hand):
    """steps.csv in its own table (every number the file's, step 0's configuration named, the
    others a marked dash); study.json may recommend a step by its name and group."""
    steps = pd.read_csv(hand / "steps.csv", dtype={"configuration": str}, float_precision="round_trip")
    study = json.loads((hand / "study.json").read_text())
    study["recommended"] = {"configuration": None, "step": "step1", "group": {"device.immersion": 7.5},
                            "reason": "a test", "aep_MWh": 0.0, "fatigue_life_years": 0.0}
    (hand / "study.json").write_text(json.dumps(study))
    ctx = build_context(hand)
    assert ctx["failed"] == {}
    tr = ctx["tradeoff"]
    assert [r["configuration"] for r in tr["energy"]["rows"]] == ["0", "1", "2", "3"]  # no step row in it
    rows = tr["steps"]["rows"]
    assert [(r["step"], r["device.immersion"]) for r in rows] == list(zip(steps["step"], steps["device.immersion"]))
    for r, (_, f) in zip(rows, steps.iterrows()):
        assert r["aep_MWh"] == f["aep_MWh"] and r["annual_damage"] == f["annual_damage"]
        assert r["configuration"] == (None if pd.isna(f["configuration"]) else f["configuration"])
    # the figure has every configuration and step; the recommended step is found in steps.csv
    assert tr["points"]["step"] == [False] * 4 + [True] * len(steps)
    assert tr["recommended"] == "step1[device.immersion=7.5]" in tr["points"]["configuration"]
    want = steps[(steps["step"] == "step1") & (steps["device.immersion"] == 7.5)].iloc[0]
    assert ctx["verdict"]["step"] == "step1" and ctx["verdict"]["aep_MWh"] == want["aep_MWh"]
    assert ctx["recommended"]["found"] and ctx["recommended"]["aep_MWh"] == want["aep_MWh"]
    html = render_html(ctx)
    assert report_status(html) == []
    page = _parse(html)
    cells = _cells(page, "steps")
    assert sum(1 for c in cells if c["data-key"] == "configuration" and _dash(c)) == 4  # steps 1 and 2
    assert "Recommended design.</strong> PTO damping step1" in html


def test_the_verdict_of_a_recommended_step_gives_its_sized_line(hand):
    """steps.csv carries the sizing columns (moorfat.studies.sizing, issue 23): when the
    recommended design is a control step, the verdict's sized line is that step's."""
    steps = pd.read_csv(hand / "steps.csv", dtype={"configuration": str}, float_precision="round_trip")
    pick = (steps["step"] == "step1") & (steps["device.immersion"] == 7.5)
    sized = {"sized_material": "studless-chain", "required_diameter_m": 0.0, "required_grade": "",
             "required_mbs_N": float("nan"), "line_mass_kg": float("nan"), "sized_fatigue_life_years": float("nan"),
             "sized_uls_utilisation": float("nan"), "sizing_note": "", "sizing_iterations": 0}
    for k, v in sized.items():
        steps[k] = [v] * len(steps)
    steps.loc[pick, ["required_diameter_m", "required_grade", "required_mbs_N", "line_mass_kg",
                     "sized_fatigue_life_years", "sizing_note", "sizing_iterations"]] = \
        [0.12, "R3", 9.94e6, 16500.0, 24.5, "a step: sized by the rigid-line scaling of its loads", 1]
    steps.to_csv(hand / "steps.csv", index=False)
    study = json.loads((hand / "study.json").read_text())
    study["recommended"] = {"configuration": None, "step": "step1", "group": {"device.immersion": 7.5},
                            "reason": "a test", "aep_MWh": 0.0, "fatigue_life_years": 0.0}
    (hand / "study.json").write_text(json.dumps(study))
    ctx = build_context(hand)
    v = ctx["verdict"]
    assert v["step"] == "step1" and v["sized"]["diameter_m"] == 0.12 and v["sized"]["grade"] == "R3"
    assert v["sized"]["mbs_N"] == 9.94e6 and v["sized"]["life_years"] == 24.5
    html = render_html(ctx)
    assert report_status(html) == []
    sizing = unescape(html.split('id="verdict-sizing"', 1)[1].split("</p>", 1)[0])
    assert "that passes: 120 mm R3, MBS " in sizing and "24.5 years without the DFF" in sizing, sizing
    assert "a step: sized by the rigid-line scaling of its loads" in sizing


def test_verdict_configuration_without_extremes_or_damage_rows_says_so(hand):
    """The recommended configuration has no row in extremes.csv, return_tension.csv, uls.csv and,
    for one component, damage_by_sea_state.csv: each part says so instead of an empty table."""
    study = json.loads((hand / "study.json").read_text())
    study["recommended"]["configuration"] = study["governing"]["configuration"] = 2
    (hand / "study.json").write_text(json.dumps(study))
    dss = pd.read_csv(hand / "damage_by_sea_state.csv")
    dss[~((dss["configuration"] == 2) & (dss["component"] == "shackle"))].to_csv(hand / "damage_by_sea_state.csv",
                                                                                 index=False)
    html = render_html(build_context(hand))
    assert report_status(html) == []
    for text in ("No row of configuration 2 in extremes.csv.", "No row of configuration 2 in return_tension.csv.",
                 "No row of configuration 2 in uls.csv.",
                 "No damage per sea state of shackle for configuration 2 in damage_by_sea_state.csv: no map.",
                 "No sea state of shackle, configuration 2, in damage_by_sea_state.csv"):
        assert text in html, text
    page = _parse(html)
    assert not {"mpm", "uls", "return-tension", "top-sea-states"} & page.ids
    assert sum("damage-map" in c for c in html.split("<figure")[1:]) == 1  # the tether's map only


def _failed(html: str, sid: str) -> str:
    """The one sentence of a failed section (and the section is marked failed)."""
    assert f'<section id="{sid}" data-report-section="failed">' in html
    start = html.index(f'data-section-failed="{sid}">') + len(f'data-section-failed="{sid}">')
    text = unescape(html[start:html.index("</p>", start)])
    assert text.startswith("This section could not be rendered: ")
    return text.removeprefix("This section could not be rendered: ")


def _others_ok(html: str, failed: str) -> None:
    for sid in SECTIONS:
        if sid != failed:
            assert f'<section id="{sid}" data-report-section="ok">' in html, sid


def test_a_section_whose_context_fails_says_so_and_the_report_still_renders(hand, caplog, capsys):
    opt = pd.read_csv(hand / "optimal_damping.csv")
    opt.drop(columns=["tide"]).to_csv(hand / "optimal_damping.csv", index=False)  # breaks the contract
    with caplog.at_level(logging.WARNING, logger="moorfat.report"):
        ctx = build_context(hand)
    assert list(ctx["failed"]) == ["tradeoffs"] and ctx["tradeoff"] is None
    html = render_html(ctx)
    assert report_status(html) == ["tradeoffs"]
    assert '<meta name="moorfat-report-status" content="failed: tradeoffs">' in html
    why = _failed(html, "tradeoffs")
    assert why.startswith("building the trade-off tables from the study's files raised InputError: ")
    assert why.endswith("optimal_damping.csv: columns: missing columns ['tide'] (study output contract).")
    _others_ok(html, "tradeoffs")
    assert any("section tradeoffs" in r.getMessage() and r.levelno == logging.WARNING for r in caplog.records)
    # the command writes both files, says which section failed and exits 0
    assert main(["report", str(hand)]) == 0
    assert "report: 1 section(s) could not be rendered: tradeoffs (see the warnings)" in capsys.readouterr().out
    assert (hand / "report.pdf").read_bytes()[:4] == b"%PDF"
    assert report_status((hand / "report.html").read_text()) == ["tradeoffs"]


def test_a_section_whose_figure_or_template_fails_says_so(hand, monkeypatch, caplog):
    from moorfat.report import figures

    def broken(*args, **kwargs):
        raise RuntimeError("no axes today")

    monkeypatch.setattr(figures, "plot_mpm", broken)
    ctx = build_context(hand)
    ctx["verification"] = {"checks": []}  # a context part the template cannot fill
    with caplog.at_level(logging.WARNING, logger="moorfat.report"):
        html = render_html(ctx)
    assert report_status(html) == ["verification", "extremes"]
    assert _failed(html, "extremes") == "drawing its figures (5 Extremes) raised RuntimeError: no axes today."
    assert _failed(html, "verification").startswith(
        "its template (sections/verification.html.j2) raised UndefinedError: ")
    for sid in ("verdict", "inputs", "fatigue", "tradeoffs"):
        assert f'<section id="{sid}" data-report-section="ok">' in html, sid
    assert sum(r.levelno == logging.WARNING for r in caplog.records) == 2
    paths = build_report(hand, pdf=False)  # the files are written all the same
    assert report_status(paths["html"].read_text()) == ["extremes"]  # the context rebuilt from the files


def test_a_control_steps_verdict_has_its_components():
    """A control step has no annual.csv rows: the verdict's component table takes its damage
    from the steps table and its curve and DFF from the component (life = 1 / (DFF D))."""
    import math

    import pandas as pd

    from moorfat.report.designs import step_component_rows

    annual = pd.DataFrame({"configuration": [0, 1, 0], "component": ["tether", "tether", "shackle"],
                           "damage_per_year": [0.5, 3.0, 0.1], "dff": [3.0, 3.0, 2.0], "life_years": [0.667, 0.111, 5.0],
                           "curve": ["chain", "chain", "shackle-curve"]})
    step = pd.Series({"annual_damage.tether": 0.25, "annual_damage.shackle": 0.0})
    rows = step_component_rows(annual, step, "step1").set_index("component")
    assert list(rows.index) == ["tether", "shackle"] and set(rows["configuration"]) == {"step1"}
    assert rows.loc["tether", "damage_per_year"] == 0.25 and rows.loc["tether", "curve"] == "chain"
    assert rows.loc["tether", "life_years"] == pytest.approx(1.0 / (3.0 * 0.25), rel=1e-12)
    assert math.isinf(rows.loc["shackle", "life_years"])
    missing = step_component_rows(annual, pd.Series({"annual_damage.tether": 0.25}), "step2").set_index("component")
    assert math.isnan(missing.loc["shackle", "life_years"])
