"""``study.json``: what a study was made of and what it found, as plain JSON.

:func:`study_meta` gathers the inputs and their hashes (study file, base file, scatter
table, BEM files), the site's selection, the settings, the components, the run's counts
and times, the governing case (the configuration, component, sea state and tide case of
the largest annual damage) and the recommended design (:func:`recommended`: the
configuration or control step of most energy whose fatigue passes).
"""

from __future__ import annotations

import datetime as _dt
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

__all__ = ["study_meta", "recommended", "plain"]


def study_meta(study, run, numbers, ds, configurations: pd.DataFrame, steps: pd.DataFrame | None,
               wall: float) -> dict:
    """The content of ``study.json`` (without the ``uls`` and ``extremes`` parts, set by the caller).

    Parameters
    ----------
    study : moorfat.studies.Study
    run : moorfat.studies.runner.RunOutcome
    numbers : moorfat.studies.postprocess.SiteNumbers
    ds : xarray.Dataset
        The fold.
    configurations, steps : pandas.DataFrame
        The configuration and steps tables.
    wall : float
        Wall time of the run so far [s].
    """
    from .._version import __version__
    from ..sim.record import MODEL_VERSION
    from .cache import file_sha256, git_commit, input_hashes

    spec, table = study.spec, study.table
    base_rs = study.records_by_configuration[0]
    tides = []
    for _, t in numbers.tides[numbers.tides["configuration"] == ds["configuration"].values[0]].iterrows():
        k = int(t["tide"])
        tides.append({"tide": k, "level_m": float(t["tide_level"]), "fraction": float(t["tide_fraction"]),
                      "reference": bool(t["reference"]),
                      "pretension_N": float(ds["pretension_N"].values[0, 0, list(ds["tide"].values).index(k), 0])})
    components = []
    for comp, signal in base_rs.fatigue:
        components.append({"name": comp.name, "curve": comp.curve.name,
                           "curve_source": getattr(comp.curve, "source", "") or "",
                           "signal": signal, "mbs_N": comp.mbs, "diameter_m": comp.diameter,
                           "grade": comp.grade, "kind": comp.kind})
    gov = None
    if len(configurations):
        ci = int(configurations["annual_damage"].astype(float).idxmax())
        c = int(configurations.loc[ci, "configuration"])
        comp = str(configurations.loc[ci, "governing_component"])
        d = numbers.damage["damage_per_year"].sel(configuration=c, component=comp).transpose("sea_state", "tide")
        ss, td = np.unravel_index(int(np.nanargmax(d.values)), d.shape)
        gov = {"configuration": c, "component": comp, "sea_state": int(ss), "tide": int(td)}
    files = input_hashes(spec, table)
    hydro = base_rs.hydro_section
    if "file" in hydro:  # coefficients from a BEM result file: its files' hashes, its grid
        from ..hydro.io import content_hash, file_set

        for _, f in file_set(hydro["file"], hydro.get("format")):
            files[f.name] = file_sha256(f)
        bem = {"file": Path(str(hydro["file"])).name, "format": hydro.get("format"),
               "content_hash": content_hash(hydro["file"], hydro.get("format")),
               **{k: hydro.get(k) for k in ("length_scale", "omega_min", "omega_max", "n_omega") if k in hydro}}
    else:
        bem = {k: hydro.get(k) for k in ("omega_min", "omega_max", "n_omega", "panel_size", "lid")}
    first = numbers.energy.iloc[0]
    return plain({
        "name": spec.name, "description": spec.description,
        "created": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "moorfat_version": __version__, "model_version": MODEL_VERSION, "commit": git_commit(),
        "study_file": _shown_path(spec.source), "input_hashes": files,
        "site": {"name": table.site, "source": table.source,
                 "table": spec.site if "/" not in spec.site else _shown_path(table.path or spec.site),
                 "period_type": table.period_type,
                 "covered_probability": float(sum(c.probability for c in study.cells)),
                 "n_cells_total": int(table.n_non_empty), "n_cells_simulated": len(study.cells),
                 "min_probability_percent": spec.min_probability},
        "tp_method": spec.tp_method, "spectrum": base_rs.waves.spectrum, "gamma": base_rs.waves.gamma,
        "n_clipped_cells": int(first["n_clipped_cells"]), "clipped_probability": float(first["clipped_probability"]),
        "tides": tides, "seeds": list(spec.seeds),
        "settings": {"duration_s": base_rs.settings.duration, "dt_s": base_rs.settings.dt,
                     "output_step_s": base_rs.settings.output_step or base_rs.settings.dt,
                     "ramp_duration_s": base_rs.settings.ramp_duration,
                     "radiation": base_rs.settings.radiation},
        "bem": bem,
        "design_life_years": spec.design_life_years, "dff": float(numbers.annual["dff"].iloc[0]),
        "dff_source": spec.dff if isinstance(spec.dff, str) else "given in the study file",
        "peak_threshold_N": spec.peak_threshold,
        "base_device": base_rs.operating_point.device_dict(),
        "components": components, "swept_keys": list(spec.swept_keys),
        "n_configurations": len(spec.configurations), "n_records": len(run.rows),
        "n_computed": run.n_computed, "n_reused": run.n_reused,
        "n_failed": int(sum(1 for r in run.rows if r.get("error"))),
        "wall_seconds": wall, "bem_seconds": run.hydro_seconds,
        "records_seconds": max(run.wall_seconds - run.hydro_seconds, 0.0),
        "governing": gov, "recommended": recommended(configurations, steps, spec),
        "uls": None,
    })


def recommended(configurations: pd.DataFrame, steps: pd.DataFrame | None, spec) -> dict | None:
    """The design (a configuration or a control step) of most energy whose fatigue passes (or most energy).

    Returns
    -------
    dict or None
        ``configuration`` (int; of a step, the configuration step 0 chose, else ``None``),
        ``step`` (``None`` for a configuration, else ``"step0"``, ``"step1"`` or
        ``"step2"``) and ``group`` (a step's values of the other swept keys, ``{}`` without
        any; ``None`` for a configuration), ``reason``, ``aep_MWh``, ``fatigue_life_years``.
        Ties go to the configuration (listed first).
    """
    if configurations.empty:
        return None
    designs = configurations.assign(step=None)
    if steps is not None and len(steps):
        designs = pd.concat([designs, steps.astype({"configuration": object})], ignore_index=True)
    ok = designs
    reason = "the most effective annual energy"
    if spec.design_life_years is not None and "fatigue_pass" in designs:
        passing = designs[designs["fatigue_pass"] == True]  # noqa: E712 (None = unknown)
        if len(passing):
            ok = passing
            reason = f"the most effective annual energy among the designs whose fatigue life reaches " \
                     f"{spec.design_life_years:g} years"
        else:
            reason = f"no design reaches the {spec.design_life_years:g}-year fatigue life; the most energy shown"
    best = ok.loc[ok["aep_MWh"].astype(float).idxmax()]
    conf, step = best["configuration"], best["step"]
    group = None
    if step is not None:
        from .tradeoffs import DAMPING_KEY

        group = {k: best[k] for k in spec.swept_keys if k != DAMPING_KEY}
    return {"configuration": None if pd.isna(conf) else int(conf), "step": step, "group": group, "reason": reason,
            "aep_MWh": float(best["aep_MWh"]), "fatigue_life_years": float(best["fatigue_life_years"])}


def plain(value: Any) -> Any:
    """``study.json``'s plain JSON: numpy scalars as Python numbers, NaN and infinities as ``null``
    (the ``"null"`` rule of :func:`moorfat.output.plain_json`)."""
    from ..output import plain_json

    return plain_json(value, nonfinite="null")


def _shown_path(path: str) -> str:
    """A bundled example by its name ("demo.toml (bundled)"), any other file as given."""
    from ..datafiles import examples_folder

    p = Path(path)
    try:
        if p.resolve().parent == examples_folder().resolve():
            return f"{p.name} (bundled example)"
    except OSError:
        pass
    return str(path)
