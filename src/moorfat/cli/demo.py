"""``moorfat demo [--out DIR]``: the default study, ``demo.toml`` (a reduced campaign 1), and its report.

The study's 7.5 m sphere at two centre depths x three PTO dampings x no control /
latching over the six most frequent Douro sea states (10-minute records, Torsethaugen),
through the same runner as ``moorfat study``: it prints the configuration table (energy,
efficiency, fatigue damage and life, Pareto front, damping steps) and writes the study's
tables and, where the report package is installed, ``report.html`` and ``report.pdf``.
"""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``demo`` sub-command to the ``moorfat`` parser."""
    p = sub.add_parser("demo", help="run the default study (demo.toml, a reduced campaign 1) and write its report")
    p.add_argument("--out", default="moorfat-out/demo", help="output directory (default: moorfat-out/demo)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    p.add_argument("--no-report", action="store_true", help="do not write report.html / report.pdf")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``moorfat demo``; returns the exit status."""
    from ..datafiles import examples_folder
    from . import study as study_cmd

    path = examples_folder() / "demo.toml"
    ns = argparse.Namespace(study=str(path), out=args.out, set=[], executor="local", workers=args.workers,
                            scheduler=None, no_report=args.no_report, max_memory=None)
    print(f"moorfat demo: {path.name} (the study's 7.5 m sphere, 2 immersions x 3 dampings x 2 controls over the "
          "6 most frequent Douro sea states, 10-minute records)")
    return study_cmd.run(ns)
