"""``moorfat bench [--quick] [--json FILE] [--write-report [--report FILE]]``: speed figures (issue 6)."""

from __future__ import annotations

import argparse
import json
import sys


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``bench`` sub-command to the ``moorfat`` parser."""
    p = sub.add_parser("bench", help="measure simulator, batch and BEM speed on this machine")
    p.add_argument("--quick", action="store_true", help="smoke run with small sizes (< 1 min, for CI)")
    p.add_argument("--json", metavar="FILE", help="write the figures as JSON")
    p.add_argument("--write-report", action="store_true", help="regenerate the Markdown report (--report)")
    p.add_argument("--report", default="reports/benchmarks.md", metavar="FILE",
                   help="report written by --write-report (default: reports/benchmarks.md)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``moorfat bench``; returns the exit status."""
    from ..bench.benchmark import run_benchmark
    from ..bench.report import format_table, write_report

    def progress(text: str) -> None:
        print(f"moorfat bench: {text} ...", file=sys.stderr, flush=True)

    result = run_benchmark(quick=args.quick, progress=progress)
    print(format_table(result))
    m = result["machine"]
    print(f"\n{m['cpu_model']}, {m['cores']} cores, commit {m.get('git_commit')}, {m['date_utc']}, "
          f"{result['mode']} run in {result['elapsed_seconds']:.0f} s")
    if args.json:
        from ..output import write_json

        write_json(args.json, result, default=str)
        print(f"wrote {args.json}")
    if args.write_report:
        path = write_report(result, args.report)
        print(f"wrote {path}")
    return 0
