"""Benchmark of the bundled campaigns end to end (``moorfat bench``, full mode).

Each campaign runs as ``moorfat study`` in a fresh process with a fresh, empty BEM cache
and output directory, so the figure is what a user meets on a new machine: BEM solves
(each on every core, capytaine's threads), every record with its fatigue reduced in the workers, the
fold into the study's tables. The BEM and simulation shares come from the study's own
``study.json`` (``bem_seconds``).

:func:`measure_rerun` (also in ``--quick`` mode, on a reduced demo) runs the demo with its
report twice in fresh processes on one output directory: the first run, then the rerun
of the finished study with nothing changed (``study_rerun_seconds``), side by side.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["CAMPAIGNS", "CAMPAIGN_OVERRIDES", "QUICK_DEMO", "OPTIMISE_STUDY", "campaign_lines", "measure_campaign", "measure_campaigns",
           "measure_rerun", "rerun_lines", "measure_optimise", "optimise_lines"]

#: Figure name -> bundled study file.
CAMPAIGNS = {"campaign1_seconds": "case-study-1.toml", "campaign2_seconds": "case-study-2.toml"}
#: ``--set`` overrides of a campaign's run: campaign 2 is its records, fatigue, extremes and verdict,
#: the line sized by the scaling of those loads; its compliant line's sizing iteration (every
#: configuration re-simulated with its sized line, :func:`moorfat.studies.sizing.iterate_compliant`,
#: the study's default) is a design answer after the campaign and is not in the figure.
CAMPAIGN_OVERRIDES = {"campaign2_seconds": ("sizing.resimulate=false",)}
#: ``--set`` overrides of the demo in the ``--quick`` run, beside the quick run's coarse BEM mesh
#: and frequencies (``moorfat.bench.benchmark.QUICK_HYDRODYNAMICS``): 2-minute records.
QUICK_DEMO = ("simulation.duration=120",)
#: The bundled optimisation of ``optimise_40_trials_seconds`` (the demo's variables, 40 trials).
OPTIMISE_STUDY = "demo-optimise.toml"
#: What the rerun of a finished study imports (its start-up floor).
RERUN_IMPORTS = "import moorfat.cli, moorfat.studies.study, moorfat.studies.cache, moorfat.report.build, moorfat.inputs.config"


def measure_campaign(study: str, *, workers: int | None = None, overrides: tuple[str, ...] = ()) -> dict:
    """Run one bundled study from a cold cache in a fresh process (``overrides``: its ``--set`` items).

    Returns
    -------
    dict
        ``wall_seconds`` [s] of the whole command, ``bem_seconds`` [s] (hydrodynamic
        models, cold), ``n_records``, ``records_per_second`` [1/s] of the simulation part,
        ``peak_rss_MB`` of the command and its workers (``ru_maxrss`` of children, an
        upper bound per process), ``phase_seconds`` (the study's stages [s], ``study.json``),
        ``overrides``.
    """
    from ..datafiles import examples_folder

    path = examples_folder() / study
    with tempfile.TemporaryDirectory(prefix="moorfat-bench-") as tmp:
        env = {**os.environ, "MOORFAT_CACHE_DIR": str(Path(tmp) / "bem"), "MPLBACKEND": "Agg"}
        cmd = [sys.executable, "-m", "moorfat.cli", "study", str(path), "--out", str(Path(tmp) / "out"),
               "--no-report"]
        if workers:
            cmd += ["--workers", str(workers)]
        for item in overrides:
            cmd += ["--set", item]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            raise RuntimeError(f"{study}: moorfat study failed ({proc.returncode}): {proc.stderr.strip()[-400:]}")
        meta = json.loads((Path(tmp) / "out" / "study.json").read_text())
    import resource

    rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    sim = max(meta["records_seconds"], 1e-9)
    phase = meta["bem_seconds"] + sim  # the BEM solves and the records, which overlap (one worker beside the BEM)
    return {"study": study, "wall_seconds": wall, "bem_seconds": meta["bem_seconds"],
            "study_seconds": meta["wall_seconds"], "records_seconds": sim, "n_records": meta["n_records"],
            "records_per_second": meta["n_records"] / phase, "rest_seconds": max(wall - phase, 0.0),
            "peak_rss_MB": rss, "phase_seconds": meta.get("phase_seconds", {}), "overrides": tuple(overrides)}


def campaign_lines(details: dict) -> list[str]:
    """The report's lines on the campaigns: wall time split into BEM, records and the rest."""
    out = []
    for name, d in details.items():
        ph = d.get("phase_seconds") or {}
        split = ", ".join(f"{k} {ph[k]:.1f} s" for k in ("expand", "fold", "extremes", "sizing") if k in ph)
        sets = "".join(f" --set {o}" for o in d.get("overrides", ()))
        out.append(
            f"- `{name}` (`{d['study']}{sets}`): {d['wall_seconds']:.1f} s end to end = BEM {d['bem_seconds']:.1f} s "
            f"({d['bem_seconds'] / d['wall_seconds'] * 100:.0f} %; all workers but one run the solved geometries' "
            f"records beside the solves, which get the cores left) + the remaining records {d['records_seconds']:.1f} s "
            f"({d['records_seconds'] / d['wall_seconds'] * 100:.0f} %; {d['n_records']} records in all, "
            f"{d['records_per_second']:.1f} per second over the BEM and records, fatigue and peaks reduced in the "
            f"workers) + the rest {d['rest_seconds']:.1f} s (start-up, expansion and record keys, the fold into the "
            f"tables, the extreme loads and their contour records, writing{'; of it ' + split if split else ''}); "
            f"peak memory {d['peak_rss_MB']:.0f} MB (largest process).")
    return out


def measure_campaigns(*, say=None) -> tuple[dict, dict]:
    """Both campaigns: figures ``campaign1_seconds``, ``campaign2_seconds`` and their details."""
    fig, details = {}, {}
    for name, study in CAMPAIGNS.items():
        if say:
            say(f"{study} end to end from a cold BEM cache")
        d = measure_campaign(study, overrides=CAMPAIGN_OVERRIDES.get(name, ()))
        fig[name] = d["wall_seconds"]
        details[name] = d
    return fig, details


def _timed(cmd: list[str], env: dict) -> tuple[float, subprocess.CompletedProcess]:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd[2:5])}: failed ({proc.returncode}): {proc.stderr.strip()[-400:]}")
    return wall, proc


def measure_rerun(*, quick: bool = False) -> dict:
    """The demo with its report, then its rerun with nothing changed, in fresh processes.

    Full mode runs ``moorfat demo --out D`` twice (a fresh, empty BEM cache, as a new
    user's first demo); ``quick`` runs ``moorfat study demo.toml`` with the quick run's
    ``[hydrodynamics]`` and :data:`QUICK_DEMO`.

    Returns
    -------
    dict
        ``first_seconds`` [s] (wall, the whole first command), ``first_bem_seconds`` [s]
        (its hydrodynamic models, cold), ``rerun_seconds`` [s] (wall, the whole second
        command), ``imports_seconds`` [s] (a fresh process importing what the rerun
        imports: its floor), ``n_records``, ``reused`` (the rerun kept tables and
        report: their files untouched), ``command``.
    """
    from .records import QUICK_HYDRODYNAMICS
    from ..datafiles import examples_folder

    with tempfile.TemporaryDirectory(prefix="moorfat-bench-") as tmp:
        env = {**os.environ, "MOORFAT_CACHE_DIR": str(Path(tmp) / "bem"), "MPLBACKEND": "Agg"}
        out = Path(tmp) / "demo"
        cmd = [sys.executable, "-m", "moorfat.cli"]
        if quick:
            cmd += ["study", str(examples_folder() / "demo.toml"), "--out", str(out)]
            for item in (*(f"hydrodynamics.{k}={v}" for k, v in QUICK_HYDRODYNAMICS.items()), *QUICK_DEMO):
                cmd += ["--set", item]
        else:
            cmd += ["demo", "--out", str(out)]
        first, _ = _timed(cmd, env)
        meta = json.loads((out / "study.json").read_text())
        files = ("study.json", "configurations.csv", "report.html", "report.pdf")
        before = {n: (out / n).stat().st_mtime_ns for n in files}
        rerun, proc = _timed(cmd, env)
        reused = before == {n: (out / n).stat().st_mtime_ns for n in files} and "nothing changed" in proc.stdout
        imports, _ = _timed([sys.executable, "-c", RERUN_IMPORTS], env)
    return {"first_seconds": first, "first_bem_seconds": meta["bem_seconds"], "rerun_seconds": rerun,
            "imports_seconds": imports, "n_records": meta["n_records"], "reused": reused,
            "command": "moorfat " + " ".join(cmd[3:]).replace(str(out), "D").replace(str(examples_folder()) + os.sep, "")}


def rerun_lines(d: dict | None) -> list[str]:
    """The report's line on ``study_rerun_seconds``."""
    if not d:
        return ["- study rerun: not measured."]
    return [f"- `study_rerun_seconds` (`{d['command']}`, twice, fresh processes, one output directory): first run "
            f"{d['first_seconds']:.1f} s ({d['n_records']} records and the report; BEM {d['first_bem_seconds']:.1f} s "
            f"from an empty cache), rerun {d['rerun_seconds']:.2f} s with every record stored and nothing changed "
            f"({'tables and report kept' if d['reused'] else 'NOT reused: tables or report rewritten'}); a fresh "
            f"process importing what the rerun imports takes {d['imports_seconds']:.2f} s of it."]


def _warm_bem(path: Path) -> None:
    """Solve (or find in the cache) every geometry an optimisation's screened designs use."""
    import tomllib

    from ..studies.optimise import trial_data, variables_of
    from ..studies.pool import hydro_for_spec
    from ..studies.screening import candidate_designs
    from ..studies.spec import parse_study

    data = tomllib.loads(path.read_text())
    spec = parse_study(data, source=str(path))
    seen = set()
    for design in candidate_designs(variables_of(spec.optimise))[0]:
        rs = parse_study(trial_data(data, design), source=str(path)).records[0]
        if rs.hydro_key() not in seen:
            seen.add(rs.hydro_key())
            hydro_for_spec(rs)


def measure_optimise(*, workers: int = 2) -> dict:
    """The bundled 40-trial optimisation of the demo's variables (:data:`OPTIMISE_STUDY`) in a
    fresh process on ``workers`` workers with a warm BEM cache (the user's cache, its geometries
    solved first, untimed), no report.

    Returns
    -------
    dict
        ``wall_seconds`` [s] of the whole command, ``n_trials``, ``n_records`` (computed, all
        trials), ``n_reused``, ``n_feasible``, ``best_aep_MWh`` [MWh/year], ``workers``,
        ``command``.
    """
    import pandas as pd

    from ..datafiles import examples_folder

    path = examples_folder() / OPTIMISE_STUDY
    _warm_bem(path)
    with tempfile.TemporaryDirectory(prefix="moorfat-bench-") as tmp:
        out = Path(tmp) / "opt"
        cmd = [sys.executable, "-m", "moorfat.cli", "optimise", str(path), "--out", str(out), "--no-report",
               "--workers", str(int(workers))]
        wall, _ = _timed(cmd, {**os.environ, "MPLBACKEND": "Agg"})
        trials = pd.read_csv(out / "trials.csv")
        best = json.loads((out / "best.json").read_text())
    return {"wall_seconds": wall, "n_trials": int(len(trials)), "n_records": int(trials["n_computed"].sum()),
            "n_reused": int(trials["n_reused"].sum()), "n_feasible": int(trials["feasible"].sum()),
            "best_aep_MWh": (best.get("values") or {}).get("aep"), "workers": int(workers),
            "command": f"moorfat optimise {OPTIMISE_STUDY} --out D --no-report --workers {int(workers)}"}


def optimise_lines(d: dict | None) -> list[str]:
    """The report's line on ``optimise_40_trials_seconds``."""
    if not d:
        return ["- optimisation: not run (quick mode)."]
    return [f"- `optimise_40_trials_seconds` (`{d['command']}`, fresh process, warm BEM cache): {d['wall_seconds']:.1f} s "
            f"for {d['n_trials']} trials ({d['n_feasible']} feasible, best AEP {d['best_aep_MWh']:.2f} MWh/year), "
            f"{d['n_records']} records computed and {d['n_reused']} taken from the store (records two trials share), "
            f"the frequency-domain screening of the warm start and each trial's fold, sizing and extreme loads "
            "included."]
