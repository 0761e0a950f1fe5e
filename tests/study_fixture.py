"""A small but real study output directory for the report tests (TEST FIXTURE).

The study runner writes these files (the contract of the study output directory); until
it is in place this builder writes the same files from really simulated records: a 2 x 2
sweep (PTO damping x stroke between the end stops) of the bundled half-immersed sphere
with end stops, over a toy Te scatter table (four of its six non-empty cells simulated),
two tide cases and a mean-level reference case, two seeds, 200 s records. Each
configuration runs through :func:`moorfat.studies.site_fatigue.run_site_fatigue` (the batch API);
the tables are folded from its results.

What is NOT real here, and marked so in the files: the extremes tables (``extremes.csv``,
``return_tension.csv``, ``uls.csv``) are stand-ins built from the records' maxima, not a
Weibull / Gumbel analysis; the ULS factors are placeholders; the optimal-damping table is
the better of the two swept dampings per sea state; ``efficiency`` is effective over
absorbed energy. Run ``python tests/study_fixture.py OUT`` to write one for a look.
"""

from __future__ import annotations

import hashlib
import json
import math
import shutil
import sys
import warnings
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pandas as pd

from moorfat import __version__
from moorfat.studies.pool import RecordSpec, simulate_batch
from moorfat.constants import SECONDS_PER_YEAR
from moorfat.datafiles import examples_folder
from moorfat.fatigue import components_from_config, count_cycles
from moorfat.output import atomic_write, write_json
from moorfat.studies.site_fatigue import run_site_fatigue, site_cases
from moorfat.waves.scatter import load_scatter_table

TOY_TABLE = """# site: Toy site (test fixture)
# source: made up for the report tests
# period: te
# height: hm0
# units: m, s
# values: percent
# directions: merged
# rows: period
# tide: -0.5 0.5; 0.5 0.5
Te_s,0.75,1.5,2.5
6,22,12,0.4
8,26,30,4.6
10,0,3.5,1.5
"""
KEYS = ("device.pto_damping", "device.stroke_total")
SWEEP = [(c, s) for c in (1.5e5, 3.0e5) for s in (3.0, 4.0)]
OVERRIDES = ["device.end_stop_law=spring_damper", "device.stroke_total=3.0", "device.loss_factor=0.8", "hydrodynamics.n_omega=30",
             "hydrodynamics.omega_max=2.0", "waves.omega_max=2.0"]
COMPONENTS = {"components": [
    {"name": "tether", "curve": "dnv-studless-chain", "diameter": 0.2, "grade": "R4",
     "signal": "tension_fairlead"},
    {"name": "shackle", "curve": "api-connecting-link", "diameter": 0.2, "grade": "R4", "signal": "tension_pto"},
]}
DESIGN_LIFE = 20.0
DFF_KEY = "api-rp-2sk-permanent"
TIDES = [(-0.5, 0.5), (0.5, 0.5)]
REFERENCE_TIDE = (0.0, 1.0)
MIN_PERCENT = 1.0


def _sha256(path: Path) -> str:
    return "sha256:" + hashlib.sha256(path.read_bytes()).hexdigest()


def _csv(path: Path, frame: pd.DataFrame) -> None:
    atomic_write(path, lambda tmp: frame.to_csv(tmp, index=False))


def _json_safe(obj):
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def _per_year(cases: pd.DataFrame, column: str) -> float:
    """Occurrence-weighted rate per year of a per-record count (seed mean)."""
    g = cases.groupby(["sea_state", "tide"]).agg(v=(column, "mean"), p=("probability", "first"),
                                                 f=("tide_fraction", "first"), d=("fatigue_duration_s", "first"))
    return float((g.v * g.p * g.f * SECONDS_PER_YEAR / g.d).sum())


def _energy(cases: pd.DataFrame, column: str) -> float:
    g = cases.groupby(["sea_state", "tide"]).agg(v=(column, "mean"), p=("probability", "first"),
                                                 f=("tide_fraction", "first"))
    return float((g.v * g.p * g.f).sum() * SECONDS_PER_YEAR / 3.6e9)


def _pareto(aep: np.ndarray, damage: np.ndarray) -> np.ndarray:
    """Not dominated: no other design with more energy and less damage (one strictly)."""
    out = np.ones(len(aep), dtype=bool)
    for i in range(len(aep)):
        better = (aep >= aep[i]) & (damage <= damage[i]) & ((aep > aep[i]) | (damage < damage[i]))
        out[i] = not better.any()
    return out


def build_study(out: str | Path, *, duration: float = 200.0, seeds=(1, 2), n_workers: int | None = None,
                verification: bool = True, site: str | None = None, min_percent: float = MIN_PERCENT) -> Path:
    """Write a study output directory (the contract's files) into ``out``; returns it.

    ``site``: a bundled scatter table instead of the toy one (its own tide cases are
    ignored: the fixture's two are used), for a look at a full-size report.
    """
    from moorfat.studies.verification import verify

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table_path = out / "scatter.csv"
    if site is None:
        table_path.write_text(TOY_TABLE)
    else:
        from moorfat.waves.scatter import resolve_table_path

        shutil.copy(resolve_table_path(site), table_path)
    table = load_scatter_table(table_path)
    cells = table.cells(min_percent=min_percent)
    config_file = examples_folder() / "sphere-irregular.toml"
    base = RecordSpec.from_file(config_file, [*OVERRIDES, f"simulation.duration={duration}"])
    base = base.with_fatigue(components_from_config(COMPONENTS))
    names = [c.name for c, _ in base.fatigue]

    case_frames, annual_rows, conf_rows, dss_rows, tide_rows, results = [], [], [], [], [], {}
    for n, (damping, stroke) in enumerate(SWEEP):
        spec = base.with_device(pto_damping=damping, stroke_total=stroke)
        res = run_site_fatigue(spec, table, cells=cells, tides=TIDES, seeds=seeds, dff=DFF_KEY, n_workers=n_workers)
        ref = run_site_fatigue(spec, table, cells=cells, tides=[REFERENCE_TIDE], seeds=seeds, dff=DFF_KEY,
                               n_workers=n_workers, spectral=False)
        results[n] = (spec, res)
        rc = ref.cases.assign(tide=len(TIDES), tide_fraction=0.0)
        cases = pd.concat([res.cases, rc], ignore_index=True)
        cases.insert(0, "configuration", n)
        cases.insert(1, KEYS[0], damping)
        cases.insert(2, KEYS[1], stroke)
        case_frames.append(cases)
        for comp, r in res.annual.iterrows():
            annual_rows.append({"configuration": n, "component": comp, "curve": r["curve"], "signal": r["signal"],
                                "damage_per_year": r["damage_per_year"], "seed_cov": r["seed_cov"], "dff": r["dff"],
                                "life_years": r["life_years"], "del_N": r["del_N"], "del_m": r["del_m"],
                                "damage_per_year_dirlik": r["damage_per_year_dirlik"],
                                "damage_per_year_narrow_band": r["damage_per_year_narrow_band"]})
        d = res.damage
        per_ss = d["damage_per_year"].sum("tide")
        power = (d["mean_power"] * d["tide_fraction"]).sum("tide")
        for i in range(d.sizes["sea_state"]):
            for comp in names:
                dss_rows.append({"configuration": n, "sea_state": i, "hm0": float(d.hm0[i]),
                                 "period": float(d.period[i]), "tp": float(d.tp[i]),
                                 "probability": float(d.probability[i]), "component": comp,
                                 "damage_per_year": float(per_ss.sel(component=comp)[i]),
                                 "mean_power_W": float(power[i])})
        weighted = res.cases
        aep, absorbed = res.effective_energy_MWh_per_year, res.energy_MWh_per_year
        aep_ref = ref.effective_energy_MWh_per_year
        for k, (level, fraction) in enumerate([*TIDES, REFERENCE_TIDE]):
            at = cases[cases["tide"] == k].assign(tide_fraction=1.0)
            tide_rows.append({"configuration": n, "tide": k, "tide_level": level,
                              "tide_fraction": fraction if k < len(TIDES) else 0.0, "reference": k == len(TIDES),
                              "aep_MWh": _energy(at, "mean_effective_power_W"),
                              "aep_absorbed_MWh": _energy(at, "mean_power_W"),
                              "end_stop_hits_per_year": _per_year(at, "end_stop_hits_upper")
                              + _per_year(at, "end_stop_hits_lower")})
        life = res.annual["life_years"]
        gov = str(res.annual["damage_per_year"].idxmax())
        conf_rows.append({
            "configuration": n, KEYS[0]: damping, KEYS[1]: stroke, "aep_MWh": aep, "aep_absorbed_MWh": absorbed,
            "efficiency": aep / absorbed, "tide_loss": 1.0 - aep / aep_ref,
            "annual_damage": float(res.annual["damage_per_year"].max()),
            **{f"annual_damage.{c}": float(res.annual.loc[c, "damage_per_year"]) for c in names},
            "governing_component": gov, "fatigue_life_years": float(life.min()),
            "fatigue_pass": bool(life.min() >= DESIGN_LIFE), "max_tension_N": float(weighted["max_tension_N"].max()),
            "peaks_over_threshold_per_year": np.nan,
            "end_stop_hits_per_year": _per_year(weighted, "end_stop_hits_upper")
            + _per_year(weighted, "end_stop_hits_lower"),
            "slack_events_per_year": _per_year(weighted, "slack_events"),
        })
    with warnings.catch_warnings():  # all-NaN columns (no snatch in some configurations) are fine here
        warnings.simplefilter("ignore", FutureWarning)
        cases = pd.concat(case_frames, ignore_index=True)
    cases["te_achieved"] = np.nan  # not measured by the site run
    cases["peaks_over_threshold"] = np.nan  # no peak threshold in this fixture
    conf = pd.DataFrame(conf_rows)
    conf["pareto"] = _pareto(conf["aep_MWh"].to_numpy(), conf["annual_damage"].to_numpy())
    annual = pd.DataFrame(annual_rows)
    dss = pd.DataFrame(dss_rows)

    # ---- extremes stand-ins (FIXTURE): seed statistics of the record maxima, not a Weibull fit
    weighted_cases = cases[cases["tide"] < len(TIDES)]
    ext = (weighted_cases.groupby(["configuration", "sea_state", "tide"])
           .agg(hm0=("hm0", "first"), tp=("tp", "first"), mx=("max_tension_N", "mean"),
                sd=("max_tension_N", "std"), lo=("max_tension_N", "min"), hi=("max_tension_N", "max"),
                mean=("mean_tension_N", "mean"), std=("std_tension_N", "mean"), dur=("fatigue_duration_s", "first"))
           .reset_index())
    ext = ext.assign(n_peaks=np.nan, weibull_shape=np.nan, weibull_scale=np.nan, weibull_location=np.nan,
                     mpm_N=ext.mx, q90_N=ext.hi, gumbel_seed_mpm_N=ext.mx - 0.45 * ext.sd.fillna(0.0),
                     mpm_ci_low_N=ext.lo, mpm_ci_high_N=ext.hi,
                     rayleigh_mpm_N=ext["mean"] + ext["std"] * np.sqrt(2.0 * np.log(ext.dur / ext.tp)))
    ext = ext[["configuration", "sea_state", "tide", "hm0", "tp", "n_peaks", "weibull_shape", "weibull_scale",
               "weibull_location", "mpm_N", "q90_N", "gumbel_seed_mpm_N", "mpm_ci_low_N", "mpm_ci_high_N",
               "rayleigh_mpm_N"]]
    top = ext.groupby("configuration")["mpm_N"].max()
    ret = pd.DataFrame([{"configuration": n, "return_period_years": rp, "method": method,
                         "tension_N": float(top[n]) * factor * (1.0 if rp == 1 else 1.3)}
                        for n in top.index for rp in (1, 50)
                        for method, factor in (("long_term", 1.05), ("contour", 1.0))])
    uls_rows = []
    for n in top.index:
        t50 = float(ret[(ret.configuration == n) & (ret.return_period_years == 50)
                        & (ret.method == "long_term")]["tension_N"].iloc[0])
        t_mean = float(weighted_cases[weighted_cases.configuration == n]["mean_tension_N"].mean())
        for comp, _ in base.fatigue:
            s_c = 0.95 * comp.mbs
            design = 1.3 * t_mean + 1.75 * (t50 - t_mean)
            uls_rows.append({"configuration": n, "component": comp.name, "T_mean_N": t_mean, "T_dyn_N": t50 - t_mean,
                             "gamma_mean": 1.3, "gamma_dyn": 1.75, "T_design_N": design, "S_C_N": s_c,
                             "utilisation": design / s_c, "pass": design <= s_c,
                             "source": "fixture placeholder factors (not a standard's)"})
    uls = pd.DataFrame(uls_rows)
    u = uls.groupby("configuration")["utilisation"].max()
    conf["mpm_tension_N"] = conf["configuration"].map(top)
    conf["return_tension_50y_N"] = conf["configuration"].map(
        ret[(ret.return_period_years == 50) & (ret.method == "long_term")].set_index("configuration")["tension_N"])
    conf["uls_utilisation"] = conf["configuration"].map(u)
    conf["uls_pass"] = conf["uls_utilisation"] <= 1.0

    # ---- recommendation and the governing case
    ok = conf[conf["fatigue_pass"] & conf["uls_pass"]]
    pick = ok if len(ok) else conf
    rec = int(pick.loc[pick["aep_MWh"].idxmax(), "configuration"])
    reason = ("largest energy yield among the designs that pass fatigue and ULS" if len(ok)
              else "no design passes; largest energy yield shown")
    gov_comp = str(conf.loc[rec, "governing_component"])
    g_rows = dss[(dss.configuration == rec) & (dss.component == gov_comp)]
    gov_ss = int(g_rows.loc[g_rows["damage_per_year"].idxmax(), "sea_state"])
    spec_rec, res_rec = results[rec]
    gov_tide = int(np.argmax(res_rec.damage["damage_per_year"].sel(component=gov_comp).isel(sea_state=gov_ss).values))

    # ---- optimal damping (FIXTURE): the better of the two swept dampings per sea state, stroke 4 m
    wide = cases[cases[KEYS[1]] == 4.0]
    g = (wide.groupby(["sea_state", "tide", KEYS[0]])
         .agg(hm0=("hm0", "first"), period=("period", "first"), p=("mean_effective_power_W", "mean"))
         .reset_index())
    best = g.loc[g.groupby(["sea_state", "tide"])["p"].idxmax()]
    opt = pd.DataFrame({"step": "step1", "sea_state": best.sea_state, "tide": best.tide, "hm0": best.hm0,
                        "period": best.period, "pto_damping": best[KEYS[0]], "mean_effective_power_W": best.p,
                        "peaks_over_threshold": np.nan})

    # ---- the governing records again, with their time series: the counted ranges
    def rerun(n: int, sea_state: int, tide: int) -> tuple[list, list]:
        spec_n = results[n][0]
        recs, rc = site_cases(spec_n, table, cells=cells, tides=TIDES, seeds=seeds)
        idx = [i for i, r in rc.iterrows() if r.sea_state == sea_state and r.tide == tide]
        batch = simulate_batch([recs[i] for i in idx], n_workers=1, keep_timeseries=True)
        return [int(rc.loc[i, "seed"]) for i in idx], batch.timeseries

    range_rows = []
    for seed, ds in zip(*rerun(rec, gov_ss, gov_tide)):
        start = float(json.loads(ds.attrs["summary"])["summary_start_s"])
        win = ds.sel(time=slice(start, None))
        for comp, signal in spec_rec.fatigue:
            cyc = count_cycles(win[signal].values)
            range_rows += [{"component": comp.name, "seed": seed, "range_N": float(r), "count": float(c)}
                           for r, c in zip(cyc["range"], cyc["count"])]
    _csv(out / "ranges_governing.csv", pd.DataFrame(range_rows))
    # the excerpt (FIXTURE): the record of the study with the largest snatch peak (the
    # governing record of this toy study has no stop contact)
    snatch = weighted_cases["max_snatch_tension_N"]
    if snatch.notna().any():
        row = weighted_cases.loc[snatch.idxmax()]
        n, i, k = int(row.configuration), int(row.sea_state), int(row.tide)
        for seed, ds in zip(*rerun(n, i, k)):
            if seed != int(row.seed):
                continue
            j = int(np.argmax(ds["event_peak_tension"].values))
            t_peak = float(ds["event_start"].values[j] + ds["event_rise_time"].values[j])
            ex = ds[["tension_fairlead", "stroke", "line_state"]].sel(time=slice(t_peak - 20.0, t_peak + 20.0))
            ex.attrs = {"configuration": n, "sea_state": i, "tide": k, "seed": seed}
            atomic_write(out / "excerpt.nc", lambda tmp: ex.to_netcdf(tmp, engine="h5netcdf"))

    # ---- the tables
    _csv(out / "cases.csv", cases)
    _csv(out / "configurations.csv", conf)
    _csv(out / "annual.csv", annual)
    _csv(out / "damage_by_sea_state.csv", dss)
    _csv(out / "tides.csv", pd.DataFrame(tide_rows))
    _csv(out / "optimal_damping.csv", opt)
    _csv(out / "extremes.csv", ext)
    _csv(out / "return_tension.csv", ret)
    _csv(out / "uls.csv", uls)
    if verification:  # the step check in the sea state of the largest snatch peak (else the governing one)
        if snatch.notna().any():
            row = weighted_cases.loc[snatch.idxmax()]
            sea_state = (float(row.hm0), float(row.tp))
        else:
            row = res_rec.damage.isel(sea_state=gov_ss)
            sea_state = (float(row.hm0), float(row.tp))
        v = verify(base, annual=annual, configuration=rec, sea_state=sea_state, record_duration=300.0)
        write_json(out / "verification.json", _json_safe(v))

    tide_info = []
    for k, (level, fraction) in enumerate([*TIDES, REFERENCE_TIDE]):
        sel = cases[(cases.configuration == 0) & (cases.tide == k)]
        tide_info.append({"tide": k, "level_m": level, "fraction": fraction if k < len(TIDES) else 0.0,
                          "reference": k == len(TIDES), "pretension_N": float(sel["pretension_N"].iloc[0])})
    settings = base.settings
    study = {
        "name": "report-fixture", "description": "TEST FIXTURE: 2 x 2 sweep of the sphere with end stops over a toy "
                                                 "site (short records; extremes tables are stand-ins)",
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"), "moorfat_version": __version__,
        "model_version": 1, "commit": None, "study_file": None,
        "input_hashes": {config_file.name: _sha256(config_file), "scatter.csv": _sha256(table_path)},
        "site": {"name": table.site, "source": table.source, "table": "scatter.csv", "period_type": table.period_type,
                 "covered_probability": float(sum(c.probability for c in cells)),
                 "n_cells_total": table.n_non_empty, "n_cells_simulated": len(cells),
                 "min_probability_percent": min_percent},
        "tp_method": "moments", "spectrum": base.waves_section.get("spectrum", "jonswap"),
        "gamma": base.waves_section.get("gamma"), "n_clipped_cells": 0, "clipped_probability": 0.0,
        "tides": tide_info, "seeds": [int(s) for s in seeds],
        "settings": {"duration_s": settings.duration, "dt_s": settings.dt, "output_step_s": settings.output_step,
                     "ramp_duration_s": settings.ramp_duration},
        "bem": {k: base.hydro_section.get(k) for k in ("omega_min", "omega_max", "n_omega", "panel_size", "lid")},
        "design_life_years": DESIGN_LIFE, "dff": float(annual["dff"].iloc[0]), "dff_source": DFF_KEY,
        "peak_threshold_N": None,
        "base_device": base.device.to_dict(),
        "components": [{"name": c.name, "curve": c.curve.name, "curve_source": c.curve.source, "signal": s,
                        "mbs_N": c.mbs, "description": f"{c.diameter * 1e3:g} mm {c.grade or ''} {c.kind}".strip()}
                       for c, s in base.fatigue],
        "swept_keys": list(KEYS), "n_configurations": len(SWEEP), "n_records": len(cases),
        "n_computed": len(cases), "n_reused": 0, "n_failed": int(cases["error"].notna().sum()),
        "wall_seconds": float("nan"), "bem_seconds": float("nan"),
        "governing": {"configuration": rec, "component": gov_comp, "sea_state": gov_ss, "tide": gov_tide},
        "recommended": {"configuration": rec, "reason": reason},
        "uls": {"gamma_mean": 1.3, "gamma_dyn": 1.75, "consequence_class": None,
                "source": "fixture placeholder factors (not a standard's)", "return_period_years": 50.0},
    }
    write_json(out / "study.json", _json_safe(study))
    return out


def single_configuration(full: str | Path, out: str | Path) -> Path:
    """A one-configuration study without the optional files, cut from a full fixture."""
    full, out = Path(full), Path(out)
    out.mkdir(parents=True, exist_ok=True)
    shutil.copy(full / "scatter.csv", out / "scatter.csv")
    study = json.loads((full / "study.json").read_text())
    keep = study["governing"]["configuration"]
    for name in ("cases.csv", "annual.csv", "damage_by_sea_state.csv", "tides.csv", "configurations.csv"):
        frame = pd.read_csv(full / name)
        frame = frame[frame["configuration"] == keep].assign(configuration=0)
        frame = frame.drop(columns=[c for c in frame if c in study["swept_keys"]]
                           + [c for c in ("mpm_tension_N", "return_tension_50y_N", "uls_utilisation", "uls_pass")
                              if c in frame])
        _csv(out / name, frame)
    study.update(name="report-fixture-single", swept_keys=[], n_configurations=1, recommended=None, uls=None,
                 governing={**study["governing"], "configuration": 0})
    study["n_records"] = study["n_computed"] = int(len(pd.read_csv(out / "cases.csv")))
    write_json(out / "study.json", study)
    return out


# ============================================================================ hand-made
#: The hand-made study: sea states (hm0 [m], Te [s]) of TOY_TABLE, tide cases (level [m],
#: fraction; the last the mean-level reference), and the 2 x 2 sweep (immersion [m], damping [N s/m]).
HAND_SEA_STATES = [(0.75, 6.0), (1.5, 6.0), (0.75, 8.0), (1.5, 8.0), (2.5, 8.0)]
HAND_TIDES = [(-0.5, 0.5), (0.5, 0.5), (0.0, 0.0)]
HAND_SWEEP = [(i, c) for i in (0.0, 7.5) for c in (1.0e5, 2.0e5)]
HAND_KEYS = ("device.immersion", "device.pto_damping")
def handmade_study(out: str | Path) -> Path:
    """Write a study output directory whose tables are written here, by hand (TEST FIXTURE).

    Not simulated: every number is made up (a formula of the indices), only the layout is
    the runner's (its column names: ``device.pto_damping`` and the other swept keys in
    ``optimal_damping.csv``, whose ``configuration`` is the configuration chosen in the
    cell; ``effective_energy_MWh_per_year`` in ``tides.csv``). The tables have holes a
    runner may leave: in ``optimal_damping.csv`` no step2 in sea state 4 at immersion 0
    (weighted tides), no reference tide case at immersion 7.5, no sea state 3 at
    immersion 7.5; in ``tides.csv`` no tide case 1 for configuration 3; configuration 2
    without extremes (no rows in ``extremes.csv``, ``return_tension.csv``, ``uls.csv``),
    one extremes cell missing, no 1-year contour value. Returns ``out``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "scatter.csv").write_text(TOY_TABLE)
    table = load_scatter_table(out / "scatter.csv")
    prob = {(float(h), float(t)): float(table.probability[j, i])
            for i, t in enumerate(table.periods) for j, h in enumerate(table.heights)}
    comps = ("tether", "shackle")
    cases, conf, annual, dss, tides, ext, uls, ret = [], [], [], [], [], [], [], []
    for n, (imm, damp) in enumerate(HAND_SWEEP):
        for i, (hm0, te) in enumerate(HAND_SEA_STATES):
            for k, (level, fraction) in enumerate(HAND_TIDES):
                for seed in (1, 2):
                    cases.append({"configuration": n, HAND_KEYS[0]: imm, HAND_KEYS[1]: damp, "sea_state": i,
                                  "tide": k, "seed": seed, "hm0": hm0, "period": te, "tp": 1.2 * te,
                                  "probability": prob[(hm0, te)], "tide_level": level, "tide_fraction": fraction,
                                  "mean_power_W": 1e4 * hm0 ** 2 * (1 + n), "mean_effective_power_W": 8e3 * hm0 ** 2 * (1 + n),
                                  "max_tension_N": 1.2e6 + 1e5 * hm0 + 1e4 * seed, "fatigue_duration_s": 600.0,
                                  **{f"fatigue.{c}.damage_per_record": 1e-6 * (1 + i) * (1 + n) * (j + 1) * (1 + 0.1 * seed)
                                     for j, c in enumerate(comps)}})
            for j, c in enumerate(comps):
                dss.append({"configuration": n, "sea_state": i, "hm0": hm0, "period": te, "tp": 1.2 * te,
                            "probability": prob[(hm0, te)], "component": c,
                            "damage_per_year": 1e-4 * (1 + i) * (1 + n) * (j + 1)})
        d = {c: sum(r["damage_per_year"] for r in dss if r["configuration"] == n and r["component"] == c) for c in comps}
        for j, c in enumerate(comps):
            annual.append({"configuration": n, "component": c, "curve": "dnv-studless-chain", "signal": "tension_fairlead",
                           "damage_per_year": d[c], "seed_cov": 0.05, "dff": 1.0, "life_years": 1.0 / d[c],
                           "del_N": 2e5 * (1 + n)})
        for k, (level, fraction) in enumerate(HAND_TIDES):
            if (n, k) == (3, 1):
                continue  # no tide case 1 for configuration 3
            tides.append({"configuration": n, "tide": k, "tide_level": level, "tide_fraction": fraction,
                          "reference": k == 2, "energy_MWh_per_year": 60.0 + 10 * n - k,
                          "effective_energy_MWh_per_year": 50.0 + 10 * n - k, "end_stop_hits_per_year": 100.0 * k})
        gov = max(d, key=d.get)
        conf.append({"configuration": n, HAND_KEYS[0]: imm, HAND_KEYS[1]: damp, "aep_MWh": 50.0 + 10 * n,
                     "aep_absorbed_MWh": 60.0 + 10 * n, "efficiency": 0.05 + 0.01 * n, "tide_loss": 0.02,
                     "annual_damage": d[gov], **{f"annual_damage.{c}": d[c] for c in comps},
                     "governing_component": gov, "fatigue_life_years": 1.0 / d[gov], "fatigue_pass": 1.0 / d[gov] >= 20,
                     "max_tension_N": 1.5e6 + 1e5 * n, "peaks_over_threshold_per_year": 10.0 * n if n else math.nan,
                     "end_stop_hits_per_year": 0.0, "slack_events_per_year": 0.0, "pareto": n in (0, 3),
                     "mpm_tension_N": 1.6e6 + 1e5 * n if n != 2 else math.nan,
                     "return_tension_50y_N": 2e6 + 1e5 * n if n != 2 else math.nan,
                     "uls_utilisation": 0.5 + 0.1 * n if n != 2 else math.nan, "uls_pass": True if n != 2 else math.nan})
        if n == 2:
            continue  # configuration 2: no extremes at all (no rows in extremes, return tension, ULS)
        for i, (hm0, te) in enumerate(HAND_SEA_STATES):
            for k in (0, 1):
                if (i, k) == (4, 1):
                    continue  # one cell without an extreme row
                ext.append({"configuration": n, "sea_state": i, "tide": k, "hm0": hm0, "tp": 1.2 * te,
                            "n_peaks": 80 + i, "mpm_N": 1.3e6 + 1e5 * hm0, "q90_N": 1.4e6 + 1e5 * hm0,
                            "mpm_ci_low_N": 1.25e6 + 1e5 * hm0 if i else math.nan,
                            "mpm_ci_high_N": 1.35e6 + 1e5 * hm0 if i else math.nan})
        for rp in (1, 50):
            for method in ("long_term", "contour"):
                if (rp, method) != (1, "contour"):  # no 1-year contour value
                    ret.append({"configuration": n, "return_period_years": rp, "method": method,
                                "tension_N": 1.8e6 + 1e4 * rp + 1e5 * n})
        for c in comps:
            uls.append({"configuration": n, "component": c, "T_mean_N": 1e6, "T_dyn_N": 1e6 + 1e5 * n,
                        "gamma_mean": 1.1, "gamma_dyn": 1.5, "T_design_N": 2.6e6, "S_C_N": 5e6,
                        "utilisation": 0.5 + 0.1 * n, "pass": True, "source": "hand-made placeholder factors"})
    # the damping steps per immersion group, and the choices (with the holes of HAND_HOLES)
    opt, steps = [], []
    numbers = {k: v for k, v in conf[0].items() if k not in ("configuration", *HAND_KEYS) and not k.startswith(
        ("mpm_", "return_", "uls_"))}
    for imm in (0.0, 7.5):
        group = [n for n, (i, _) in enumerate(HAND_SWEEP) if i == imm]
        best = max(group, key=lambda n: conf[n]["aep_MWh"])
        row = {k: conf[best][k] for k in numbers}
        steps.append({"step": "step0", HAND_KEYS[0]: imm, "configuration": best, HAND_KEYS[1]: HAND_SWEEP[best][1],
                      **row, "pareto": False})
        for step in ("step1", "step2"):
            steps.append({"step": step, HAND_KEYS[0]: imm, "configuration": None, HAND_KEYS[1]: math.nan, **row,
                          "pareto": False, "aep_MWh": conf[best]["aep_MWh"] + (1.0 if step == "step1" else 0.5)})
            for i, (hm0, te) in enumerate(HAND_SEA_STATES):
                for k in range(len(HAND_TIDES)):
                    hole = (imm == 0.0 and step == "step2" and i == 4 and k in (0, 1)) or (imm == 7.5 and k == 2) \
                        or (imm == 7.5 and i == 3)
                    if hole:
                        continue
                    chosen = group[(i + k + (step == "step2")) % 2]
                    opt.append({"step": step, HAND_KEYS[0]: imm, "sea_state": i, "tide": k, "hm0": hm0, "period": te,
                                "configuration": chosen, HAND_KEYS[1]: HAND_SWEEP[chosen][1],
                                "mean_effective_power_W": 8e3 * hm0 ** 2, "peaks_over_threshold": float(k)})
    ranges = [{"component": c, "seed": seed, "range_N": 1e5 * (1 + r), "count": 1.0 if r % 3 else 0.5}
              for c in comps for seed in (1, 2) for r in range(12)]
    steps = pd.DataFrame(steps).astype({"configuration": "Int64"})
    for name, rows in (("cases", cases), ("configurations", conf), ("steps", steps), ("annual", annual),
                       ("damage_by_sea_state", dss), ("tides", tides), ("optimal_damping", opt),
                       ("extremes", ext), ("return_tension", ret), ("uls", uls), ("ranges_governing", ranges)):
        _csv(out / f"{name}.csv", pd.DataFrame(rows))
    write_json(out / "verification.json", {"checks": [
        {"name": "bem_hulme.added_mass", "what": "hand-made check", "reference": "none (test fixture)", "value": 1.0,
         "expected": 1.0, "relative_error": 0.0, "tolerance": 0.01, "pass": True, "units": "-"}],
        "skipped": [{"name": "step", "reason": "hand-made study"}], "wall_seconds": 0.0})
    rec = 3
    study = {
        "name": "hand-made", "description": "TEST FIXTURE: hand-made tables with missing combinations",
        "created": "2026-01-31T12:00:00+00:00", "moorfat_version": __version__, "model_version": 1, "commit": None,
        "study_file": None, "input_hashes": {"scatter.csv": _sha256(out / "scatter.csv")},
        "site": {"name": table.site, "source": table.source, "table": "scatter.csv", "period_type": table.period_type,
                 "covered_probability": float(sum(prob[c] for c in HAND_SEA_STATES)), "n_cells_total": table.n_non_empty,
                 "n_cells_simulated": len(HAND_SEA_STATES), "min_probability_percent": 3.0},
        "tp_method": "moments-clipped", "spectrum": "jonswap", "gamma": 3.3, "n_clipped_cells": 0,
        "clipped_probability": 0.0,
        "tides": [{"tide": k, "level_m": level, "fraction": fraction, "reference": k == 2, "pretension_N": 1e6}
                  for k, (level, fraction) in enumerate(HAND_TIDES)],
        "seeds": [1, 2], "settings": {"duration_s": 600.0, "dt_s": 0.1},
        "bem": {"omega_min": 0.1, "omega_max": 3.0, "n_omega": 59, "panel_size": None, "lid": True},
        "design_life_years": 20.0, "dff": 1.0, "dff_source": "given in the study file", "peak_threshold_N": 1e6,
        "base_device": {"floater": {"kind": "sphere", "radius": 7.5, "height": 0.0, "chamfer_length": 0.0},
                        "immersion": 0.0, "water_depth": 60.0, "pretension": 1e6, "pto_damping": 1e5,
                        "name": "sphere", "description": "hand-made"},
        "components": [{"name": c, "curve": "dnv-studless-chain", "curve_source": "DNV-OS-E301 (test fixture)",
                        "signal": "tension_fairlead", "mbs_N": 5.2e6, "description": "76 mm R4 chain"} for c in comps],
        "swept_keys": list(HAND_KEYS), "n_configurations": len(HAND_SWEEP), "n_records": len(cases),
        "n_computed": len(cases), "n_reused": 0, "n_failed": 0, "wall_seconds": 1.0, "bem_seconds": 0.5,
        "governing": {"configuration": rec, "component": "shackle", "sea_state": 4, "tide": 0},
        "recommended": {"configuration": rec, "reason": "largest energy yield (hand-made)"},
        "uls": {"gamma_mean": 1.1, "gamma_dyn": 1.5, "consequence_class": 1, "source": "hand-made placeholder factors",
                "return_period_years": 50.0},
        "extremes": {"design_return_period": 50},
    }
    write_json(out / "study.json", study)
    return out


if __name__ == "__main__":  # pragma: no cover - writes a fixture for a look
    where = build_study(sys.argv[1] if len(sys.argv) > 1 else "report-fixture",
                        site=sys.argv[2] if len(sys.argv) > 2 else None, seeds=(1, 2) if len(sys.argv) < 3 else (1,),
                        min_percent=MIN_PERCENT if len(sys.argv) < 3 else 0.5)
    print(f"wrote {where}")
