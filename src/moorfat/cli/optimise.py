"""``moorfat optimise STUDY.toml --out DIR``: the design that best meets the study's ``[optimise]`` table.

Each trial is one configuration of the study run by the study runner against the result
store in DIR; the sampler's trials are kept in DIR/optuna.db, so an interrupted optimisation
continues where it stopped and a finished one runs nothing (see README "Design
optimisation").
"""

from __future__ import annotations

import argparse
import math


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def run(args: argparse.Namespace) -> int:
    """Execute ``moorfat optimise``; returns the exit status."""
    from ..studies.optimise import optimise
    from .simulate import check_outputs
    from .study import _report_available

    check_outputs(args.out)
    report = not args.no_report and _report_available()

    def on_trial(row: dict) -> None:
        params = ", ".join(f"{k.split('.', 1)[1]}={_fmt(v)}" for k, v in row.items()
                           if isinstance(k, str) and k.count(".") == 1 and k.split(".")[0] in
                           ("device", "environment", "hydrodynamics", "waves", "simulation", "fatigue"))
        objs = ", ".join(f"{k.split('.', 1)[1]}={_fmt(v)}" for k, v in row.items() if str(k).startswith("objective."))
        counts = [_fmt(int(row[k])) if isinstance(row.get(k), (int, float)) and not math.isnan(row[k]) else "-"
                  for k in ("n_computed", "n_reused")]
        print(f"  trial {row.get('trial')}: {params} -> {objs}, feasible {row.get('feasible')} "
              f"({counts[0]} records computed, {counts[1]} reused)", flush=True)

    result = optimise(args.study, args.out, overrides=args.set, executor=args.executor, n_workers=args.workers,
                      scheduler=args.scheduler, report=report, on_trial=on_trial)
    best = result.best
    n = len(result.trials)
    print(f"optimisation: {n} trial(s) stored, {result.n_evaluated} evaluated now, {best['n_feasible']} feasible")
    if best.get("params") is not None:
        params = ", ".join(f"{k} = {_fmt(v)}" for k, v in best["params"].items())
        values = ", ".join(f"{k} = {_fmt(v)}" for k, v in best["values"].items())
        print(f"  best design (trial {best['trial']}): {params}: {values}")
        d = best.get("design", {})
        if d.get("required_diameter_m") is not None:
            print(f"  sized line  {d['required_diameter_m'] * 1000:g} mm {d.get('required_grade') or ''}, "
                  f"{_fmt(d.get('line_mass_kg'))} kg")
    print(f"  {best.get('reason', '')}")
    if result.study is not None:
        meta = result.study.meta
        print(f"  best design's study: {meta['n_computed']} records computed, {meta['n_reused']} reused")
    print(f"wrote {args.out}/trials.csv, best.json, optuna.db and the best design's study tables"
          + (", report.html, report.pdf" if report else ""))
    return 0


def register(subparsers) -> None:
    """Add the ``optimise`` sub-command to the CLI."""
    p = subparsers.add_parser(
        "optimise",
        help="constrained design optimisation of a study's [optimise] variables (optuna; resumable)",
        description="Search the variables of the study file's [optimise] table for the most effective AEP (or AEP "
                    "per line mass, or a Pareto front of several objectives) under its constraints. Every trial is "
                    "a study configuration run against the result store in OUT; trials are kept in OUT/optuna.db, "
                    "so a rerun continues an interrupted optimisation and recomputes nothing of a finished one.",
    )
    from .simulate import add_executor_options

    p.add_argument("study", help="study file (TOML) with an [optimise] table")
    p.add_argument("--out", required=True, help="output directory (result store, optuna.db, trials.csv, best.json)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override study.KEY=VALUE or a base configuration key (section.key=value), every trial")
    add_executor_options(p)
    p.add_argument("--no-report", action="store_true", help="do not write the best design's report")
    p.set_defaults(func=run)
