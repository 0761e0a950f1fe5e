"""A study output directory -> the report's context: one dict of plain Python data.

Only the files of the study output directory are read (:data:`FILES`); every number in
the context is a number of those files, in their SI units (N, W, m, s, MWh/year, 1/year,
fractions). Nothing is recomputed: tables are selected, reshaped (pivoted by the swept
keys, sorted) and compared against the given design life; display units (kN, percent)
are the templates' business. Missing optional files give ``None`` in their part of the
context, and the report says so in that section; a value a table has no entry for (a
sea state a damping step did not choose for, a tide case a configuration lacks) is a
``None`` cell, shown as a marked dash. Tables in the context have the layout of
:mod:`moorfat.report.tables`, every row holding every column's key.

Each part of the context is built on its own: a part that raises (an optional file that
breaks the contract, or a bug) is ``None`` and ``context["failed"][section]`` says in one
sentence what failed and why (logged as a warning); the report renders the rest.
"""

from __future__ import annotations

import json
import logging
import re
from pathlib import Path
from typing import Any

from ..errors import InputError
from .assessment import contour_long_term, long_term_refusals, study_warnings
from .crosstabs import optimal_damping_table, tide_table
from .designs import design_of as _design_of, designs as _designs, step_component_rows, steps_table as _steps_table, verdict_design
from .tables import (as_bool, as_number, column, configuration_label, device_rows, key_columns, key_label, plain,
                     scatter_grid, table_of)
from .tables import need_columns as _need

__all__ = ["FILES", "REQUIRED", "RANGES_FILE", "MAX_SEED_GROUPS", "SECTION_PARTS", "build_context", "read_study",
           "failure"]

logger = logging.getLogger(__name__)

#: Files a study output directory holds, in the report's reading order (contract).
FILES = ("study.json", "scatter.csv", "cases.csv", "configurations.csv", "steps.csv", "tides.csv", "annual.csv",
         "damage_by_sea_state.csv", "optimal_damping.csv", "verification.json", "extremes.csv", "uls.csv",
         "return_tension.csv", "excerpt.nc", "ranges_governing.csv", "trials.csv", "best.json")
#: Files without which there is no report.
REQUIRED = ("study.json", "scatter.csv", "cases.csv", "configurations.csv", "annual.csv", "damage_by_sea_state.csv")
#: Counted tension ranges of the governing record(s): columns ``component``, ``seed``,
#: ``range_N`` [N], ``count`` [cycles] (0.5 for a half cycle), one row per counted cycle
#: of the governing (configuration, sea state, tide) of ``study.json``, every seed.
RANGES_FILE = "ranges_governing.csv"

#: At most this many (sea state, tide) groups in the seed-spread figure (those of largest damage share).
MAX_SEED_GROUPS = 24
#: The report's sections (moorfat.report.build.SECTIONS) -> the context parts each is made of.
SECTION_PARTS = {"verdict": ("design_basis", "verdict", "governing", "recommended"), "inputs": ("inputs",),
                 "verification": ("verification",), "fatigue": ("fatigue",), "extremes": ("extremes",),
                 "tradeoffs": ("tradeoff",), "design": ("design",)}


def failure(what: str, exc: BaseException, directory: Path | None = None) -> str:
    """One sentence saying what failed and why (the exception's type and its first 300 characters;
    paths inside ``directory`` named relative to it)."""
    text = " ".join(str(exc).split())
    if directory is not None:
        text = text.replace(f"{directory}/", "")
    text = text if len(text) <= 300 else text[:297] + "..."
    return f"{what} raised {type(exc).__name__}{': ' + text if text else ''}."


def _read_csv(path: Path):
    import pandas as pd

    try:
        frame = pd.read_csv(path, dtype={"configuration": str, "component": str, "step": str},
                            float_precision="round_trip")
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise InputError(f"not a readable CSV table ({exc})", source=str(path)) from None
    return frame


# ============================================================================ reading
def read_study(directory: str | Path) -> dict[str, Any]:
    """The raw content of a study output directory: tables as pandas DataFrames.

    Parameters
    ----------
    directory : str or path
        The study output directory.

    Returns
    -------
    dict
        ``{"dir": Path, "study": dict, "scatter": ScatterTable, "<name>": DataFrame or
        None, "verification": dict or None, "excerpt": xarray.Dataset or None,
        "present": {file: bool}}`` (``<name>`` the CSV file stems).

    Raises
    ------
    moorfat.errors.InputError
        If the directory or a required file is missing, or a file is unreadable.
    """
    from ..waves.scatter import load_scatter_table

    d = Path(directory)
    if not d.is_dir():
        raise InputError("not a directory (give a study output directory)", source=str(d))
    present = {name: (d / name).is_file() for name in FILES}
    missing = [name for name in REQUIRED if not present[name]]
    if missing:
        raise InputError(f"not a study output directory: missing {', '.join(missing)}", source=str(d))
    try:
        study = json.loads((d / "study.json").read_text())
    except ValueError as exc:
        raise InputError(f"not valid JSON ({exc})", source=str(d / "study.json")) from None
    out: dict[str, Any] = {"dir": d, "study": study, "present": present,
                           "scatter": load_scatter_table(d / "scatter.csv")}
    for name in FILES:
        if name.endswith(".csv") and name != "scatter.csv":
            out[name.removesuffix(".csv")] = _read_csv(d / name) if present[name] else None
    out["verification"] = None
    if present["verification.json"]:
        try:
            out["verification"] = json.loads((d / "verification.json").read_text())
        except ValueError as exc:
            raise InputError(f"not valid JSON ({exc})", source=str(d / "verification.json")) from None
    out["excerpt"] = None
    if present["excerpt.nc"]:
        import xarray as xr

        with xr.open_dataset(d / "excerpt.nc", engine="h5netcdf") as ds:
            out["excerpt"] = ds.load()
    _need(out["configurations"], d / "configurations.csv", ("configuration",))
    if not len(out["configurations"]):
        raise InputError("no configurations (an empty table)", source=str(d / "configurations.csv"))
    if out["steps"] is not None:
        _need(out["steps"], d / "steps.csv", ("step", "aep_MWh", "annual_damage"))
    out["designs"] = _designs(out["configurations"], out["steps"], study.get("swept_keys") or [])
    _need(out["annual"], d / "annual.csv", ("configuration", "component", "damage_per_year", "life_years"))
    _need(out["damage_by_sea_state"], d / "damage_by_sea_state.csv",
          ("configuration", "sea_state", "hm0", "period", "component", "damage_per_year"))
    _need(out["cases"], d / "cases.csv", ("configuration", "sea_state", "tide", "seed", "hm0", "period"))
    return out


# ============================================================================ sections
def _inputs(raw: dict) -> dict[str, Any]:
    study, scatter, cases = raw["study"], raw["scatter"], raw["cases"]
    import numpy as np

    simulated = [[False] * len(scatter.heights) for _ in scatter.periods]
    for _, r in cases.drop_duplicates(["hm0", "period"]).iterrows():
        i = np.flatnonzero(np.isclose(scatter.periods, float(r["period"])))
        j = np.flatnonzero(np.isclose(scatter.heights, float(r["hm0"])))
        if i.size and j.size:
            simulated[int(i[0])][int(j[0])] = True
    site = study.get("site") or {}
    comps = [{"name": c.get("name"), "curve": c.get("curve"), "curve_source": c.get("curve_source"),
              "signal": c.get("signal"), "mbs_N": as_number(c.get("mbs_N")), "description": c.get("description")}
             for c in study.get("components", [])]
    settings = []
    for k, v in (study.get("settings") or {}).items():
        base, unit = (k[:-2], "s") if k.endswith("_s") else (k, "")
        settings.append({"label": base.replace("_", " "), "value": plain(v), "unit": unit})
    settings += [
        {"label": "seeds", "value": ", ".join(str(s) for s in study.get("seeds", [])) or None, "unit": ""},
        {"label": "wave spectrum", "value": study.get("spectrum"), "unit": ""},
        {"label": "JONSWAP peak enhancement gamma", "value": plain(study.get("gamma")), "unit": "-"},
        {"label": f"{scatter.period_label} → Tp method", "value": study.get("tp_method"), "unit": ""},
        {"label": "cells whose Tp was clipped", "value": plain(study.get("n_clipped_cells")), "unit": ""},
        {"label": "probability of the clipped cells", "value": as_number(study.get("clipped_probability")),
         "unit": "%", "scale": 100.0},
    ]
    bem_units = {"omega_min": ("lowest frequency", "rad/s"), "omega_max": ("highest frequency", "rad/s"),
                 "n_omega": ("frequencies", ""), "panel_size": ("panel size", "m"),
                 "lid": ("irregular-frequency lid", ""), "file": ("coefficients read from", ""),
                 "format": ("file format", ""), "content_hash": ("file content", ""),
                 "length_scale": ("WAMIT length scale", "m")}
    bem = [{"label": bem_units.get(k, (k, ""))[0], "value": plain(v) if v is not None else "solver default",
            "unit": bem_units.get(k, (k, ""))[1]} for k, v in (study.get("bem") or {}).items()]
    bem.append({"label": "BEM wall time", "value": as_number(study.get("bem_seconds")), "unit": "s"})
    tides = [{"tide": t.get("tide"), "level_m": as_number(t.get("level_m")), "fraction": as_number(t.get("fraction")),
              "reference": as_bool(t.get("reference")), "pretension_N": as_number(t.get("pretension_N"))}
             for t in study.get("tides", [])]
    run = [
        {"label": "configurations", "value": plain(study.get("n_configurations")), "unit": ""},
        {"label": "records", "value": plain(study.get("n_records")), "unit": ""},
        {"label": "computed / reused / failed",
         "value": f"{study.get('n_computed', '–')} / {study.get('n_reused', '–')} / {study.get('n_failed', '–')}",
         "unit": ""},
        {"label": "wall time", "value": as_number(study.get("wall_seconds")), "unit": "s"},
    ]
    return {
        "device": device_rows(study.get("base_device") or {}),
        "components": comps,
        "site": {"name": site.get("name") or scatter.site, "source": site.get("source") or scatter.source,
                 "table": site.get("table"), "period_type": site.get("period_type") or scatter.period_type,
                 "covered_probability": as_number(site.get("covered_probability")),
                 "n_cells_total": plain(site.get("n_cells_total")),
                 "n_cells_simulated": plain(site.get("n_cells_simulated")),
                 "min_probability_percent": as_number(site.get("min_probability_percent"))},
        "scatter": {"heights": [float(h) for h in scatter.heights], "periods": [float(t) for t in scatter.periods],
                    "percent": [[float(scatter.probability[j, i] * 100.0) for j in range(len(scatter.heights))]
                                for i in range(len(scatter.periods))],
                    "simulated": simulated, "height_label": scatter.height_label,
                    "period_label": scatter.period_label},
        "tides": tides,
        "settings": settings,
        "bem": bem,
        "hashes": [{"file": k, "hash": v} for k, v in (study.get("input_hashes") or {}).items()],
        "run": run,
    }


def _verdict(raw: dict, config: str, why: str, keys: list[str]) -> dict[str, Any]:
    study, designs, annual, uls = raw["study"], raw["designs"], raw["annual"], raw["uls"]
    design_life = as_number(study.get("design_life_years"))
    crow = designs[designs["design"] == config].iloc[0]
    comps = []
    arows = step_component_rows(annual, crow, config) if crow["is_step"] else annual[annual["configuration"].astype(str) == config]
    for _, a in arows.iterrows():
        life = as_number(a.get("life_years"))
        item = {"name": str(a["component"]), "curve": plain(a.get("curve")),
                "damage_per_year": as_number(a.get("damage_per_year")), "dff": as_number(a.get("dff")), "life_years": life,
                "design_life_years": design_life,
                "fatigue_pass": None if design_life is None or life is None else bool(life >= design_life),
                "uls_utilisation": None, "uls_pass": None}
        if life is None and as_number(a.get("damage_per_year")) == 0.0:
            item["fatigue_pass"] = True if design_life is not None else None
        if uls is not None:
            u = uls[(uls["configuration"].astype(str) == config) & (uls["component"].astype(str) == item["name"])]
            if len(u):
                item["uls_utilisation"] = as_number(u.iloc[0].get("utilisation"))
                item["uls_pass"] = as_bool(u.iloc[0].get("pass"))
        comps.append(item)
    warnings = study_warnings(study, design_life)
    fatigue_pass = as_bool(crow.get("fatigue_pass")) if "fatigue_pass" in crow.index else None
    if fatigue_pass is None and comps and all(c["fatigue_pass"] is not None for c in comps):
        fatigue_pass = all(c["fatigue_pass"] for c in comps)
    uls_pass = as_bool(crow.get("uls_pass")) if "uls_pass" in crow.index else None
    row = {k: plain(crow.get(k)) for k in keys}
    sized = None  # the sized line of moorfat.studies.sizing (issue 23), when the table has its columns
    if "sizing_note" in crow.index:
        dff = as_number(annual["dff"].iloc[0]) if "dff" in annual and len(annual) else None
        life = as_number(crow.get("sized_fatigue_life_years"))
        sized = {"material": plain(crow.get("sized_material")), "diameter_m": as_number(crow.get("required_diameter_m")),
                 "grade": plain(crow.get("required_grade")), "mbs_N": as_number(crow.get("required_mbs_N")),
                 "mass_kg": as_number(crow.get("line_mass_kg")), "life_years": life,
                 "uls_utilisation": as_number(crow.get("sized_uls_utilisation")),
                 "life_margin": None if life is None or not design_life or not dff else life / (dff * design_life),
                 "note": plain(crow.get("sizing_note"))}
    step = str(crow["step"]) if crow["is_step"] else None
    return {"configuration": config, "step": step, "why": why,
            "label": configuration_label(row, keys) if keys else "", "sized": sized,
            "components": comps, "fatigue_pass": fatigue_pass, "uls_pass": uls_pass,
            "annual_damage": as_number(crow.get("annual_damage")), "governing_component": plain(crow.get("governing_component")),
            "fatigue_life_years": as_number(crow.get("fatigue_life_years")), "aep_MWh": as_number(crow.get("aep_MWh")),
            "warnings": warnings, "contour": contour_long_term(raw), "refused": long_term_refusals(raw)}


def _governing(raw: dict, keys: list[str]) -> dict[str, Any] | None:
    study, dss, conf, annual = raw["study"], raw["damage_by_sea_state"], raw["configurations"], raw["annual"]
    gov = study.get("governing")
    if not gov:
        return None
    config, comp, ss = str(gov.get("configuration")), str(gov.get("component")), gov.get("sea_state")
    out = {"configuration": config, "component": comp, "sea_state": plain(ss), "tide": plain(gov.get("tide")),
           "hm0": None, "period": None, "tp": None, "probability": None, "damage_per_year": None, "share": None,
           "tide_level": None, "label": ""}
    rows = dss[(dss["configuration"].astype(str) == config) & (dss["component"].astype(str) == comp)
               & (dss["sea_state"] == ss)]
    if len(rows):
        r = rows.iloc[0]
        out.update(hm0=as_number(r["hm0"]), period=as_number(r["period"]), tp=as_number(r.get("tp")),
                   probability=as_number(r.get("probability")), damage_per_year=as_number(r["damage_per_year"]))
        a = annual[(annual["configuration"].astype(str) == config) & (annual["component"].astype(str) == comp)]
        total = as_number(a.iloc[0]["damage_per_year"]) if len(a) else None
        if total and out["damage_per_year"] is not None:
            out["share"] = out["damage_per_year"] / total
    for t in study.get("tides", []):
        if t.get("tide") == out["tide"]:
            out["tide_level"] = as_number(t.get("level_m"))
    c = conf[conf["configuration"].astype(str) == config]
    if len(c) and keys:
        out["label"] = configuration_label({k: plain(c.iloc[0].get(k)) for k in keys}, keys)
    return out


def _recommended(raw: dict, keys: list[str]) -> dict[str, Any] | None:
    study, designs = raw["study"], raw["designs"]
    rec = study.get("recommended")
    if not rec:
        return None
    config = _design_of(rec, designs)
    c = designs[designs["design"] == config]
    out = {"configuration": config if config is not None else str(rec.get("step") or rec.get("configuration")),
           "step": rec.get("step"), "reason": rec.get("reason"), "found": bool(len(c))}
    if len(c):
        r = c.iloc[0]
        out.update({
            "label": configuration_label({k: plain(r.get(k)) for k in keys}, keys) if keys else "",
            "aep_MWh": as_number(r.get("aep_MWh")), "efficiency": as_number(r.get("efficiency")),
            "annual_damage": as_number(r.get("annual_damage")), "governing_component": plain(r.get("governing_component")),
            "fatigue_life_years": as_number(r.get("fatigue_life_years")), "fatigue_pass": as_bool(r.get("fatigue_pass")),
            "uls_utilisation": as_number(r.get("uls_utilisation")), "uls_pass": as_bool(r.get("uls_pass")),
            "pareto": as_bool(r.get("pareto")), "n_pareto": int(designs["pareto"].map(as_bool).fillna(False).sum())
            if "pareto" in designs else None,
        })
    return out


def _design_basis(study: dict) -> list[dict[str, Any]]:
    uls = study.get("uls") or {}
    rows = [
        {"label": "design life", "value": as_number(study.get("design_life_years")), "unit": "years",
         "missing": "not given"},
        {"label": "design fatigue factor (DFF)", "value": as_number(study.get("dff")), "unit": "-"},
        {"label": "DFF source", "value": study.get("dff_source"), "unit": "", "missing": "not given"},
    ]
    for c in study.get("components", []):
        rows.append({"label": f"fatigue curve of {c.get('name')}", "value": f"{c.get('curve')}: "
                     f"{c.get('curve_source') or 'source not given'}", "unit": ""})
    if uls:
        rows += [
            {"label": "ULS load factors (mean, dynamic)",
             "value": f"{plain(uls.get('gamma_mean'))}, {plain(uls.get('gamma_dyn'))}", "unit": "-"},
            {"label": "ULS consequence class", "value": plain(uls.get("consequence_class")), "unit": "",
             "missing": "not given"},
            {"label": "ULS factor source", "value": uls.get("source"), "unit": "", "missing": "not given"},
            {"label": "return period", "value": as_number(uls.get("return_period_years")), "unit": "years"},
        ]
    else:
        rows.append({"label": "ULS", "value": None, "unit": "", "missing": "not assessed in this study"})
    rows.append({"label": "peak threshold", "value": as_number(study.get("peak_threshold_N")), "unit": "kN",
                 "scale": 1e-3, "missing": "not given"})
    site = study.get("site") or {}
    rows.append({"label": "site", "value": f"{site.get('name')} ({site.get('source')})", "unit": ""})
    return rows


def _fatigue(raw: dict, config: str, keys: list[str]) -> dict[str, Any]:
    study, annual, dss, cases, scatter = raw["study"], raw["annual"], raw["damage_by_sea_state"], raw["cases"], \
        raw["scatter"]
    design_life = as_number(study.get("design_life_years"))
    a = annual.copy()
    if design_life is not None:
        a["pass"] = [None if as_number(v) is None else bool(as_number(v) >= design_life) for v in a["life_years"]]
    cols = [column("configuration", "config.", kind="text"), column("component", "component", kind="text"),
            column("curve", "curve", kind="text"), column("damage_per_year", "annual damage", "1/year"),
            column("seed_cov", "seed CoV", "-"), column("dff", "DFF", "-"),
            column("life_years", "life with DFF", "years"),
            column("del_N", "DEL of a year", "kN", scale=1e-3)]
    if "damage_per_year_dirlik" in a:
        cols.append(column("damage_per_year_dirlik", "Dirlik (linear FD)", "1/year"))
    if design_life is not None:
        cols.append(column("pass", f"life ≥ {design_life:g} years", kind="pass"))
    maps = []
    d_conf = dss[dss["configuration"].astype(str) == config]
    a_conf = annual[annual["configuration"].astype(str) == config]
    for comp in a_conf["component"].astype(str):
        rows = d_conf[d_conf["component"].astype(str) == comp]
        total = as_number(a_conf[a_conf["component"].astype(str) == comp].iloc[0]["damage_per_year"])
        maps.append({"component": comp, "total": total, "grid": scatter_grid(scatter, rows, "damage_per_year")})
    gov = study.get("governing") or {}
    gov_comp = str(gov.get("component")) if gov.get("component") is not None else \
        (str(a_conf["component"].iloc[0]) if len(a_conf) else None)
    top_rows = d_conf[d_conf["component"].astype(str) == gov_comp].sort_values("damage_per_year", ascending=False)
    top_cols = [column("sea_state", "sea state", kind="int"), column("hm0", scatter.height_label, "m"),
                column("period", scatter.period_label, "s"), column("tp", "Tp", "s"),
                column("probability", "occurrence", "%", scale=100.0),
                column("damage_per_year", "damage", "1/year"), column("share", "share of the annual damage", "%", scale=100.0)]
    total_gov = next((m["total"] for m in maps if m["component"] == gov_comp), None)
    top = top_rows.head(10).copy()
    top["share"] = top["damage_per_year"] / total_gov if total_gov else float("nan")
    # seed spread: record damage per seed for the governing component in every sea state and tide
    seeds = None
    col = f"fatigue.{gov_comp}.damage_per_record"
    c_conf = cases[cases["configuration"].astype(str) == config]
    if col in c_conf and len(c_conf):
        fractions = {t.get("tide"): as_number(t.get("fraction")) for t in study.get("tides", [])}
        groups = []
        for (ss, tide), g in c_conf.groupby(["sea_state", "tide"], sort=True):
            if fractions.get(int(tide), 1.0) == 0.0:
                continue  # a reference tide case: not part of the year
            vals = [as_number(v) for v in g[col]]
            finite = [x for x in vals if x is not None]
            weight = (as_number(g["probability"].iloc[0]) or 0.0) * (as_number(g["tide_fraction"].iloc[0]) or 0.0) \
                if "probability" in g and "tide_fraction" in g else 1.0
            groups.append({"sea_state": int(ss), "tide": int(tide), "hm0": as_number(g["hm0"].iloc[0]),
                           "period": as_number(g["period"].iloc[0]), "seeds": [int(s) for s in g["seed"]], "damage": vals,
                           "order": -weight * (sum(finite) / len(finite) if finite else 0.0)})
        n_groups = len(groups)
        groups = sorted(groups, key=lambda x: x["order"])[:MAX_SEED_GROUPS]
        groups.sort(key=lambda x: (x["sea_state"], x["tide"]))
        for x in groups:
            del x["order"]
        seeds = {"component": gov_comp, "groups": groups,
                 "seed_cov": as_number(a_conf[a_conf["component"].astype(str) == gov_comp].iloc[0].get("seed_cov"))
                 if len(a_conf[a_conf["component"].astype(str) == gov_comp]) else None,
                 "n_seeds": len(study.get("seeds", [])), "n_groups": n_groups}
    ranges = None
    if raw["ranges_governing"] is not None and len(raw["ranges_governing"]):
        r = raw["ranges_governing"]
        _need(r, raw["dir"] / RANGES_FILE, ("component", "range_N", "count"))
        by = {}
        for comp, g in r.groupby(r["component"].astype(str)):
            by[comp] = {"range_N": [float(v) for v in g["range_N"]], "count": [float(v) for v in g["count"]],
                        "n_records": int(g["seed"].nunique()) if "seed" in g else 1}
        ranges = {"component": gov_comp if gov_comp in by else next(iter(by)), "by_component": by,
                  "governing": gov}
    life_rows = [{"component": c["component"], "life_years": as_number(a_conf[a_conf["component"].astype(str)
                                                                            == c["component"]].iloc[0]["life_years"])}
                 for c in maps]
    return {"annual": table_of(cols, a), "maps": maps, "top": table_of(top_cols, top), "top_component": gov_comp,
            "seeds": seeds, "ranges": ranges, "life": life_rows, "design_life_years": design_life,
            "configuration": config}


def _extremes(raw: dict, config: str) -> dict[str, Any] | None:
    ext, uls, ret, excerpt = raw["extremes"], raw["uls"], raw["return_tension"], raw["excerpt"]
    if ext is None and uls is None and ret is None and excerpt is None:
        return None
    out: dict[str, Any] = {"configuration": config, "mpm": None, "mpm_points": None, "return": None, "uls": None,
                           "excerpt": None, "assessment": None}
    if ext is not None and "assessable" in ext:
        from .assessment import cell_assessment

        out["assessment"] = cell_assessment(ext, config)
    if ext is not None and (ext["configuration"].astype(str) == config).any():  # else: no row of it
        e = ext[ext["configuration"].astype(str) == config].sort_values("mpm_N", ascending=False)
        cols = [column("sea_state", "sea state", kind="int"), column("tide", "tide", kind="int"),
                column("hm0", "Hm0", "m"), column("tp", "Tp", "s"), column("n_peaks", "peaks", kind="int"),
                column("mpm_N", "MPM", "kN", scale=1e-3), column("mpm_ci_low_N", "MPM CI low", "kN", scale=1e-3),
                column("mpm_ci_high_N", "MPM CI high", "kN", scale=1e-3), column("q90_N", "90 % quantile", "kN",
                                                                                  scale=1e-3),
                column("gumbel_seed_mpm_N", "Gumbel of seed maxima", "kN", scale=1e-3),
                column("rayleigh_mpm_N", "Rayleigh MPM", "kN", scale=1e-3)]
        # columns the file leaves empty (no confidence interval, one seed) are left out
        out["mpm"] = table_of([c for c in cols if c["key"] in e.columns and (c["key"] in ("sea_state", "tide")
                                                                          or e[c["key"]].notna().any())], e.head(12))
        out["n_mpm_rows"] = int(len(e))
        out["mpm_points"] = {k: [as_number(v) for v in e[k]] if k in e else [None] * len(e)
                             for k in ("hm0", "tp", "mpm_N", "mpm_ci_low_N", "mpm_ci_high_N")}
    if ret is not None and (ret["configuration"].astype(str) == config).any():
        r = ret[ret["configuration"].astype(str) == config]
        periods = sorted({float(p) for p in r["return_period_years"]})
        methods = list(dict.fromkeys(str(m) for m in r["method"]))
        rows = []
        for p in periods:
            row = {"return_period_years": p}
            for m in methods:
                sel = r[(r["return_period_years"].astype(float) == p) & (r["method"].astype(str) == m)]
                row[m] = as_number(sel.iloc[0]["tension_N"]) if len(sel) else None
            rows.append(row)
        names = {"long_term": "long-term distribution", "contour": "environmental contour (IFORM)",
                 "verdict_long_term": "verdict: long-term, assessable cells",
                 "verdict_contour": "verdict: contour, assessable cells"}
        cols = [column("return_period_years", "return period", "years")] + \
               [column(m, names.get(m, m), "kN", scale=1e-3) for m in methods]
        out["return"] = {"columns": cols, "rows": rows}
    if uls is not None and (uls["configuration"].astype(str) == config).any():
        u = uls[uls["configuration"].astype(str) == config]
        cols = [column("component", "component", kind="text"), column("T_mean_N", "T mean", "kN", scale=1e-3),
                column("T_dyn_N", "T dynamic", "kN", scale=1e-3), column("gamma_mean", "γ mean", "-"),
                column("gamma_dyn", "γ dynamic", "-"), column("T_design_N", "design tension", "kN", scale=1e-3),
                column("S_C_N", "characteristic strength", "kN", scale=1e-3),
                column("utilisation", "utilisation", "-"), column("pass", "ULS", kind="pass")]
        if "basis" in u:  # the Weibull route's row and the verdict's
            cols.insert(1, column("basis", "basis", kind="text"))
        out["uls"] = table_of(cols, u)
        out["uls_sources"] = sorted({str(s) for s in u["source"].dropna()}) if "source" in u else []
    if excerpt is not None:
        ds = excerpt
        out["excerpt"] = {
            "time": [float(v) for v in ds["time"].values],
            "tension": [float(v) for v in ds["tension_fairlead"].values],
            "stroke": [float(v) for v in ds["stroke"].values] if "stroke" in ds else None,
            "line_state": [float(v) for v in ds["line_state"].values] if "line_state" in ds else None,
            "attrs": {k: plain(ds.attrs.get(k)) for k in ("configuration", "sea_state", "tide", "seed")},
        }
    return out


def _pivot(conf, row_key: str, col_key: str, metric: str) -> dict[str, Any]:
    rows_v = list(dict.fromkeys(plain(v) for v in conf[row_key]))
    cols_v = list(dict.fromkeys(plain(v) for v in conf[col_key]))
    cells = []
    for rv in rows_v:
        line = []
        for cv in cols_v:
            sel = conf[(conf[row_key].map(plain) == rv) & (conf[col_key].map(plain) == cv)]
            line.append({"value": as_number(sel.iloc[0][metric]) if len(sel) else None,
                         "configuration": str(sel.iloc[0]["configuration"]) if len(sel) else None,
                         "pass": as_bool(sel.iloc[0]["fatigue_pass"]) if len(sel) and "fatigue_pass" in sel else None})
        cells.append(line)
    return {"row_key": row_key, "col_key": col_key, "rows": rows_v, "cols": cols_v, "cells": cells}


def _tradeoff(raw: dict, keys: list[str], verdict_config: str) -> dict[str, Any] | None:
    study, conf, tides, opt = raw["study"], raw["configurations"], raw["tides"], raw["optimal_damping"]
    steps, designs = raw["steps"], raw["designs"]
    if len(conf) < 2 and opt is None:
        return None
    keycols = key_columns(keys, conf)
    first = [column("configuration", "config.", kind="text"), *keycols]
    energy = first + [c for c in (
        column("aep_MWh", "AEP effective", "MWh/year"), column("aep_absorbed_MWh", "AEP absorbed", "MWh/year"),
        column("efficiency", "efficiency", "-"), column("tide_loss", "tide loss", "%", scale=100.0),
        column("max_tension_N", "max tension", "kN", scale=1e-3),
        column("end_stop_hits_per_year", "end-stop hits", "1/year"),
        column("slack_events_per_year", "slack events", "1/year"),
        column("peaks_over_threshold_per_year", "peaks over threshold", "1/year"),
    ) if c["key"] in conf.columns]
    names = [c.removeprefix("annual_damage.") for c in conf.columns if c.startswith("annual_damage.")]
    fatigue = first + [c for c in (
        column("annual_damage", "annual damage (governing)", "1/year"),
        *[column(f"annual_damage.{n}", f"damage {n}", "1/year") for n in names],
        column("governing_component", "governing", kind="text"),
        column("fatigue_life_years", "life with DFF", "years"), column("fatigue_pass", "fatigue", kind="pass"),
        column("mpm_tension_N", "MPM", "kN", scale=1e-3),
        *[column(c, f"{c.removeprefix('return_tension_').removesuffix('y_N')}-year return tension", "kN",
                 scale=1e-3) for c in conf.columns if re.fullmatch(r"return_tension_.+y_N", str(c))],
        column("uls_utilisation", "ULS utilisation", "-"), column("uls_pass", "ULS", kind="pass"),
        column("pareto", "Pareto", kind="bool"),
    ) if c["key"] in conf.columns]
    rec = study.get("recommended")
    out: dict[str, Any] = {"energy": table_of(energy, conf), "fatigue": table_of(fatigue, conf), "pivots": [],
                           "swept_keys": keys, "key_columns": keycols, "points": None, "tides": None,
                           "optimal_damping": None, "recommended": _design_of(rec, designs) if rec else None,
                           "n_configurations": int(study.get("n_configurations") or len(conf)),
                           "n_steps": 0 if steps is None else int(len(steps)), "steps": None}
    if steps is not None and len(steps):
        out["steps"] = _steps_table(steps, keys, names)
    sweep = conf[conf[keys].notna().all(axis=1)] if keys and all(k in conf for k in keys) else conf.iloc[0:0]
    if len(keys) == 2 and len(sweep) > 1:
        labels = {"aep_MWh": ("AEP effective", "MWh/year", 1.0), "efficiency": ("efficiency", "-", 1.0),
                  "annual_damage": ("annual damage (governing component)", "1/year", 1.0),
                  "fatigue_life_years": ("fatigue life with DFF", "years", 1.0)}
        for metric, (label, unit, scale) in labels.items():
            if metric in sweep:
                p = _pivot(sweep, keys[0], keys[1], metric)
                p.update(metric=metric, label=label, unit=unit, scale=scale,
                         row_label=list(key_label(keys[0])), col_label=list(key_label(keys[1])))
                out["pivots"].append(p)
    if len(designs) > 1 and "aep_MWh" in designs and "annual_damage" in designs:
        out["points"] = {"configuration": [str(v) for v in designs["design"]],
                         "aep_MWh": [as_number(v) for v in designs["aep_MWh"]],
                         "annual_damage": [as_number(v) for v in designs["annual_damage"]],
                         "pareto": [bool(as_bool(v)) for v in designs["pareto"]] if "pareto" in designs else None,
                         "fatigue_pass": [as_bool(v) for v in designs["fatigue_pass"]]
                         if "fatigue_pass" in designs else None,
                         "step": [bool(v) for v in designs["is_step"]]}
    if tides is not None and len(tides):
        out["tides"] = tide_table(raw, tides)
    if opt is not None and len(opt):
        out["optimal_damping"] = optimal_damping_table(raw, opt, keys)
    return out


def _verification(raw: dict) -> dict[str, Any] | None:
    v = raw["verification"]
    if v is None:
        return None
    checks = []
    for c in v.get("checks", []):
        checks.append({"name": c.get("name"), "what": c.get("what"), "reference": c.get("reference"),
                       "value": as_number(c.get("value")), "expected": as_number(c.get("expected")),
                       "relative_error": as_number(c.get("relative_error")), "tolerance": as_number(c.get("tolerance")),
                       "pass": as_bool(c.get("pass")), "units": c.get("units") or ""})
    return {"checks": checks, "skipped": list(v.get("skipped", [])),
            "n_pass": sum(1 for c in checks if c["pass"]), "n_checks": len(checks),
            "wall_seconds": as_number(v.get("wall_seconds"))}


def _design(raw: dict) -> dict | None:
    """The design-answer part (moorfat optimise's trials.csv and best.json), or None."""
    from .design import design_answer

    return design_answer(raw["dir"])


# ============================================================================ the context
def build_context(directory: str | Path) -> dict[str, Any]:
    """Read a study output directory into the report's context.

    Parameters
    ----------
    directory : str or path
        The study output directory (``moorfat study ... --out DIR``).

    Returns
    -------
    dict
        Plain data (str, int, float, bool, None, lists, dicts): ``meta``, ``design_basis``,
        ``verdict``, ``governing``, ``recommended``, ``inputs``, ``verification``,
        ``fatigue``, ``extremes``, ``tradeoff`` (``None`` for a part whose files are
        absent, or that failed), ``files`` (which files were found) and ``failed``
        (``{section: one sentence}`` for each section a part of which raised; empty when
        the whole context was built). Numbers in the files' SI units.

    Raises
    ------
    moorfat.errors.InputError
        If the directory is not a study output directory.
    """
    raw = read_study(directory)
    study = raw["study"]
    conf = raw["configurations"]
    scatter = raw["scatter"]
    keys = [k for k in (study.get("swept_keys") or []) if k in conf.columns]
    config, why = verdict_design(study, conf, raw["designs"])
    device = study.get("base_device") or {}
    present = raw["present"]
    meta = {
        "name": study.get("name") or raw["dir"].name, "description": study.get("description") or "",
        "device": device.get("name") or "device", "device_description": device.get("description") or "",
        "created": study.get("created"), "moorfat_version": study.get("moorfat_version"),
        "model_version": plain(study.get("model_version")), "commit": study.get("commit"),
        "study_file": study.get("study_file"), "directory": raw["dir"].name,
        "n_configurations": int(study.get("n_configurations") or len(conf)),
        "n_steps": 0 if raw["steps"] is None else int(len(raw["steps"])),
        "swept_keys": keys, "verdict_configuration": config, "verdict_why": why,
        "height_label": scatter.height_label, "period_label": scatter.period_label,
        "heights": [float(h) for h in scatter.heights], "periods": [float(t) for t in scatter.periods],
        "extremes_assessed": any(present[f] for f in ("extremes.csv", "uls.csv", "return_tension.csv", "excerpt.nc")),
    }
    failed: dict[str, str] = {}
    builders = {
        "design_basis": ("the design basis", lambda: _design_basis(study)),
        "verdict": ("the verdict", lambda: _verdict(raw, config, why, keys)),
        "governing": ("the governing case", lambda: _governing(raw, keys)),
        "recommended": ("the recommended design", lambda: _recommended(raw, keys)),
        "inputs": ("the inputs", lambda: _inputs(raw)),
        "verification": ("the verification checks", lambda: _verification(raw)),
        "fatigue": ("the fatigue tables", lambda: _fatigue(raw, config, keys)),
        "extremes": ("the extremes tables", lambda: _extremes(raw, config)),
        "tradeoff": ("the trade-off tables", lambda: _tradeoff(raw, keys, config)),
        "design": ("the design answer", lambda: _design(raw)),
    }
    out: dict[str, Any] = {"meta": meta}
    for section, parts in SECTION_PARTS.items():
        for part in parts:
            what, build = builders[part]
            try:
                out[part] = build()
            except Exception as exc:  # this section says so; the rest of the report renders
                out[part] = None
                if section not in failed:
                    failed[section] = failure(f"building {what} from the study's files", exc, raw["dir"])
                    logger.warning("report of %s: section %s: %s", raw["dir"], section, failed[section])
    out["files"] = present
    out["failed"] = failed
    return out
