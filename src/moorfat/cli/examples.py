"""``moorfat examples [--copy DIR]``: list or copy the bundled configuration files (and their data files)."""

from __future__ import annotations

import argparse
import shutil
import tomllib
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``examples`` sub-command to the ``moorfat`` parser."""
    p = sub.add_parser("examples", help="list the bundled example configurations, or copy them")
    p.add_argument("--copy", metavar="DIR", help="copy the examples into DIR")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``moorfat examples``; returns the exit status."""
    from ..datafiles import examples_folder

    files = sorted(examples_folder().glob("*.toml"))
    if args.copy:
        dest = Path(args.copy)
        dest.mkdir(parents=True, exist_ok=True)
        data = sorted(examples_folder().glob("*.nc"))  # files the configurations name (box-barge.nc)
        for f in files + data:
            shutil.copy2(f, dest / f.name)
        print(f"copied {len(files)} examples (and {len(data)} data file{'s' if len(data) != 1 else ''}) to {dest}")
        return 0
    for f in files:
        desc = tomllib.loads(f.read_text()).get("device", {}).get("description", "")
        first = f.read_text().splitlines()[0].lstrip("# ").strip()
        print(f"{f.name:<28} {first or desc}")
    return 0
