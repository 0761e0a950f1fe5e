"""Benchmark of the bundled campaigns end to end (``moorfat bench``, full mode).

Each campaign runs as ``moorfat study`` in a fresh process with a fresh, empty BEM cache
and output directory, so the figure is what a user meets on a new machine: BEM solves
(each on every core, capytaine's threads), every record with its fatigue reduced in the workers, the
fold into the study's tables. The BEM and simulation shares come from the study's own
``study.json`` (``bem_seconds``).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["CAMPAIGNS", "campaign_lines", "measure_campaign", "measure_campaigns"]

#: Figure name -> bundled study file.
CAMPAIGNS = {"campaign1_seconds": "case-study-1.toml", "campaign2_seconds": "case-study-2.toml"}


def measure_campaign(study: str, *, workers: int | None = None) -> dict:
    """Run one bundled study from a cold cache in a fresh process.

    Returns
    -------
    dict
        ``wall_seconds`` [s] of the whole command, ``bem_seconds`` [s] (hydrodynamic
        models, cold), ``n_records``, ``records_per_second`` [1/s] of the simulation part,
        ``peak_rss_MB`` of the command and its workers (``ru_maxrss`` of children, an
        upper bound per process).
    """
    from .datafiles import examples_folder

    path = examples_folder() / study
    with tempfile.TemporaryDirectory(prefix="moorfat-bench-") as tmp:
        env = {**os.environ, "MOORFAT_CACHE_DIR": str(Path(tmp) / "bem"), "MPLBACKEND": "Agg"}
        cmd = [sys.executable, "-m", "moorfat.cli", "study", str(path), "--out", str(Path(tmp) / "out"),
               "--no-report"]
        if workers:
            cmd += ["--workers", str(workers)]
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
            "peak_rss_MB": rss}


def campaign_lines(details: dict) -> list[str]:
    """The report's lines on the campaigns: wall time split into BEM, records and the rest."""
    out = []
    for name, d in details.items():
        out.append(
            f"- `{name}` (`{d['study']}`): {d['wall_seconds']:.1f} s end to end = BEM {d['bem_seconds']:.1f} s "
            f"({d['bem_seconds'] / d['wall_seconds'] * 100:.0f} %; all workers but one run the solved geometries' "
            f"records beside the solves, which get the cores left) + the remaining records {d['records_seconds']:.1f} s "
            f"({d['records_seconds'] / d['wall_seconds'] * 100:.0f} %; {d['n_records']} records in all, "
            f"{d['records_per_second']:.1f} per second over the BEM and records, fatigue and peaks reduced in the "
            f"workers) + the rest {d['rest_seconds']:.1f} s (start-up, expansion and record keys, the fold into the "
            f"tables, the extreme loads and their contour records, writing); peak memory {d['peak_rss_MB']:.0f} MB "
            "(largest process).")
    return out


def measure_campaigns(*, say=None) -> tuple[dict, dict]:
    """Both campaigns: figures ``campaign1_seconds``, ``campaign2_seconds`` and their details."""
    fig, details = {}, {}
    for name, study in CAMPAIGNS.items():
        if say:
            say(f"{study} end to end from a cold BEM cache")
        d = measure_campaign(study)
        fig[name] = d["wall_seconds"]
        details[name] = d
    return fig, details
