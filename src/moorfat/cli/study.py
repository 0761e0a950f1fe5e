"""``moorfat study STUDY.toml --out DIR``: a design study over a site, resumable, local or on dask.

Prints the configuration table (energy, efficiency, damage, life, pass) and writes the
study's tables into DIR (see the user guide, "Design studies"); rerunning with the same DIR runs
only what is missing, and a rerun of an unchanged finished study keeps its tables and
report. One process at a time writes DIR: a second one exits with status 2 at once.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import pandas as pd


def format_configurations(conf: pd.DataFrame, swept: list[str], *, max_rows: int = 80,
                          first: tuple[str, ...] = ("configuration",), file: str = "configurations.csv") -> str:
    """The configuration table (or, with ``first=("step", ...)``, the steps table) as aligned text
    (units in the headers); ``first`` the leading columns, ``file`` the table's file."""
    cols = [*first, *[k for k in swept if k not in first], "aep_MWh", "efficiency", "tide_loss", "annual_damage", "fatigue_life_years",
            "fatigue_pass", "max_tension_N", "peaks_over_threshold_per_year", "pareto"]
    cols = [c for c in cols if c in conf]
    heads = {"aep_MWh": "AEP [MWh/yr]", "efficiency": "efficiency [-]", "tide_loss": "tide loss [-]",
             "annual_damage": "damage [1/yr]", "fatigue_life_years": "life [yr]", "fatigue_pass": "pass",
             "max_tension_N": "T max [kN]", "peaks_over_threshold_per_year": "peaks>thr [1/yr]", "pareto": "pareto"}

    def cell(col: str, v) -> str:
        if v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v)):
            return "-"
        if col == "max_tension_N":
            return f"{v / 1e3:.0f}"
        if col in ("aep_MWh",):
            return f"{v:.1f}"
        if col in ("efficiency", "tide_loss"):
            return f"{v:.3f}"
        if col in ("annual_damage", "fatigue_life_years", "peaks_over_threshold_per_year"):
            return f"{v:.4g}"
        if isinstance(v, float):
            return f"{v:g}"
        return str(v)

    rows = [[heads.get(c, c) for c in cols]]
    for _, r in conf.head(max_rows).iterrows():
        rows.append([cell(c, r[c]) for c in cols])
    width = [max(len(row[j]) for row in rows) for j in range(len(cols))]
    lines = ["  " + "  ".join(v.rjust(w) for v, w in zip(row, width)) for row in rows]
    if len(conf) > max_rows:
        lines.append(f"  ... {len(conf) - max_rows} more rows in {file}")
    return "\n".join(lines)


def design_name(rec: dict) -> str:
    """``"configuration 5"`` or ``"step1 (device.immersion=0.0)"`` of ``study.json``'s ``recommended``."""
    if rec.get("step") is None:
        return f"configuration {rec['configuration']}"
    group = ", ".join(f"{k}={v}" for k, v in (rec.get("group") or {}).items())
    return rec["step"] + (f" ({group})" if group else "")


def print_study(result, out) -> None:
    """Print what a finished study found."""
    meta = result.meta
    if result.reused:
        print(f"  records     0 computed, {meta['n_reused']} reused ({meta['wall_seconds']:.1f} s); the journal, "
              f"the study's inputs and the code are those of the tables made {meta['created']}: tables, evidence "
              "and report kept")
    else:
        print(f"  records     {meta['n_computed']} computed, {meta['n_reused']} reused, {meta['n_failed']} failed "
              f"({meta['wall_seconds']:.1f} s, of which hydrodynamics {meta['bem_seconds']:.1f} s)")
    if meta["tp_method"] == "moments-clipped":
        print(f"  Te -> Tp    moments-clipped: {meta['n_clipped_cells']} cell(s) clipped "
              f"({meta['clipped_probability'] * 100:.2f} % of the time)")
    print(format_configurations(result.configurations, meta["swept_keys"]))
    if result.steps is not None and len(result.steps):
        from ..studies.tradeoffs import DAMPING_KEY

        others = [k for k in meta["swept_keys"] if k != DAMPING_KEY]
        print("  control steps (step0: the best single damping; step1: the best damping per sea state and tide; "
              "step2: step 1 under the peak limit)")
        print(format_configurations(result.steps, meta["swept_keys"], first=("step", *others, "configuration"),
                                    file="steps.csv"))
    sizing = meta.get("sizing") or {}
    if sizing.get("n_resimulations"):
        print(f"  sizing      compliant line re-simulated with its sizes: {sizing['n_resimulations']} run(s), "
              f"{sizing['n_computed']} records computed, {sizing['n_reused']} reused")
    rec = meta.get("recommended")
    if rec:
        print(f"  recommended {design_name(rec)}: {rec['reason']} "
              f"({rec['aep_MWh']:.1f} MWh/year, fatigue life {rec['fatigue_life_years']:.3g} years)")
    if result.return_tension is not None and len(result.return_tension):
        rt = result.return_tension
        rp = meta["extremes"]["design_return_period"]
        for method in ("long_term", "contour"):
            sel = rt[(rt["method"] == method) & (abs(rt["return_period_years"] - rp) < 1e-9)]
            if len(sel):
                print(f"  {rp:g}-year tension ({method.replace('_', '-')}): {sel['tension_N'].min() / 1e3:.0f} to "
                      f"{sel['tension_N'].max() / 1e3:.0f} kN over the configurations")
    if result.uls is not None and len(result.uls):
        u = result.uls
        print(f"  ULS         utilisation {u['utilisation'].min():.3f} to {u['utilisation'].max():.3f} "
              f"({int(u['pass'].sum())} of {len(u)} pass; factors: {meta['uls']['source']})")
    extra = [n for n, f in (("steps.csv", result.steps), ("optimal_damping.csv", result.optimal_damping), ("extremes.csv", result.extremes),
                            ("return_tension.csv", result.return_tension), ("uls.csv", result.uls))
             if f is not None and len(f)]
    print(f"{'kept' if result.reused else 'wrote'} {out}/configurations.csv, cases.csv, tides.csv, annual.csv, "
          "damage_by_sea_state.csv, study.nc, study.json" + "".join(f", {n}" for n in extra))


def run(args: argparse.Namespace) -> int:
    """Execute ``moorfat study``; returns the exit status."""
    from ..studies.pool import default_workers
    from ..studies import Study
    from ..studies.checks import check_study, estimate_study
    from ..studies.lock import directory_lock
    from ..errors import raise_problems
    from .simulate import check_outputs, max_memory

    check_outputs(args.out)
    study = Study.from_toml(args.study, args.set)
    n = len(study.spec.configurations)
    report = not args.no_report and _report_available()
    with directory_lock(args.out):  # before anything is computed or written (Study.run takes it again)
        result = study.stored(args.out, report=report, evidence=report)  # finished and unchanged: kept
        if result is not None:
            print(f"study {study.spec.name}: {n} configuration(s) x {len(study.cells)} sea states over "
                  f"{study.table.site} -> {args.out}: finished before, nothing changed")
        else:
            records = study.expand()[0]
            workers = args.workers if args.workers is not None else default_workers()
            raise_problems(check_study(study, records, max_memory=max_memory(args), workers=workers))
            est = estimate_study(records)
            print(f"study {study.spec.name}: {n} configuration(s) x {len(study.cells)} sea states over "
                  f"{study.table.site} = {len(records)} records ({est.n_steps:.3g} steps, about "
                  f"{est.seconds / max(workers, 1):.0f} s on {workers} worker(s) before reuse) -> {args.out} "
                  f"({args.executor})")
            result = study.run(out=args.out, executor=args.executor, n_workers=args.workers,
                               scheduler=args.scheduler, progress=True, report=report)
    print_study(result, args.out)
    if report:
        from ..report.build import report_status

        print(f"report      {args.out}/report.html, {args.out}/report.pdf")
        failed = report_status((Path(args.out) / "report.html").read_text(encoding="utf-8"))
        if failed:  # the study's tables and the rest of the report are written; each says why in its place
            print(f"report      {len(failed)} section(s) could not be rendered: {', '.join(failed)} (see the warnings)")
    return 1 if result.meta["n_failed"] else 0


def _report_available() -> bool:
    try:
        from .. import report  # noqa: F401
    except ImportError:
        return False
    return True


def register(subparsers) -> None:
    """Add the ``study`` sub-command to the CLI."""
    p = subparsers.add_parser(
        "study",
        help="a design study: sweep configurations over a site to energy, fatigue and trade-offs",
        description="Run every configuration of a study file over its site's sea states, tide cases and seeds; "
                    "fold the records into per-configuration energy, efficiency, fatigue damage and life, the "
                    "Pareto front and (damping sweeps) the control steps 0-2. Resumable and extendable: finished "
                    "records are journaled in OUT/records.jsonl under the hash of their inputs.",
    )
    from .simulate import add_executor_options

    p.add_argument("study", help="study file (TOML; see the user guide, 'Design studies')")
    p.add_argument("--out", required=True, help="output directory (result store and tables)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override study.KEY=VALUE, sizing.KEY=VALUE, a base configuration key (section.key=value) or the values of a "
                        "swept key (sweep.section.key=[v1, v2, ...] or {base = X, multipliers = [...]}; the swept "
                        "key must be one of the study's [sweep]), values as TOML; repeatable")
    add_executor_options(p)
    p.add_argument("--no-report", action="store_true", help="do not write report.html / report.pdf")
    p.add_argument("--max-memory", default=None, metavar="SIZE",
                   help="refuse a study whose workers would need more memory than this (e.g. 2G)")
    p.set_defaults(func=run)
