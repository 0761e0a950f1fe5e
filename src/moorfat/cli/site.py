"""``moorfat site``: print a scatter table, its totals, the selection and the annual resource.

``moorfat site douro`` (bundled short name) or ``moorfat site TABLE.csv``.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

import numpy as np

logger = logging.getLogger(__name__)


def run(args: argparse.Namespace) -> int:
    """Execute ``moorfat site``; returns the exit status."""
    from ..waves.scatter import annual_energy, cells_covering_energy, energy_per_cell, load_scatter_table

    table = load_scatter_table(args.table)
    df = table.to_dataframe(percent=True)
    print(f"site        {table.site}")
    print(f"source      {table.source}")
    print(f"file        {table.path}")
    print(f"bins        {table.height_label} [m] x {table.period_label} [s]; directions {table.directions}; "
          f"values given as {table.values_kind} (total {table.raw_total:g})")
    print()
    print("occurrence [%] (rows: period, columns: height)")
    print(df.to_string(float_format=lambda v: f"{v:.2f}" if v else "-"))
    print()
    print(f"{table.period_label} totals [%]: "
          + ", ".join(f"{t:g}: {s:.2f}" for t, s in zip(table.periods, table.percent.sum(axis=0))))
    print(f"{table.height_label} totals [%]: "
          + ", ".join(f"{h:g}: {s:.2f}" for h, s in zip(table.heights, table.percent.sum(axis=1))))
    print(f"total       {table.percent.sum():.4f} %, {table.n_non_empty} non-empty sea states")
    selected = table.cells(min_percent=args.min_probability)
    share = sum(c.probability for c in selected)
    print(f"selection   {len(selected)} sea states with occurrence > {args.min_probability:g} % "
          f"({share * 100:.2f} % of the time)")
    depth = args.depth
    energy = energy_per_cell(table, depth=depth, kind=args.kind)
    total = float(energy.sum())
    sel_energy = float(sum(energy[c.i_height, c.i_period] for c in selected))
    where = "deep water" if depth is None else f"water depth {depth:g} m ({args.kind} spectrum)"
    print(f"resource    {total:.2f} MWh/m/year available per metre of crest ({where}); "
          f"mean power {total * 1e3 / 8766.0:.2f} kW/m")
    print(f"            the selection holds {sel_energy:.2f} MWh/m/year ({sel_energy / total * 100:.1f} %)")
    if args.list:
        from ..errors import InputError
        from ..waves.spectra import tp_from_te

        print()
        print(f"  {table.height_label} [m]  {table.period_label} [s]  occurrence [%]  P [kW/m]  E [MWh/m/yr]  "
              f"Tp [s] ({args.spectrum}, {args.tp_method})")
        for c in selected:
            e = energy[c.i_height, c.i_period]
            p_kw = e * 1e3 / 8766.0 / c.probability
            tp_text = "-"
            if table.period_type == "te":
                try:
                    tp_text = f"{tp_from_te(te=c.period, hm0=c.hm0, kind=args.spectrum, method=args.tp_method):.2f}"
                except InputError:
                    tp_text = "no solution <= 30 s"
            elif table.period_type == "tp":
                tp_text = f"{c.period:.2f}"
            print(f"  {c.hm0:7.2f}  {c.period:6.2f}  {c.probability * 100:14.2f}  {p_kw:8.2f}  {e:12.3f}  {tp_text}")
    if args.plot:
        from .main import use_file_backend

        use_file_backend()
        import matplotlib.pyplot as plt

        from ..report.plots import plot_scatter, save_figure

        fig, ax = plt.subplots(figsize=(7, 4.5))
        plot_scatter(table, ax=ax)
        fig.tight_layout()
        save_figure(fig, args.plot)
        print(f"plot        {args.plot}")
    if args.energy_fraction is not None:
        cov = cells_covering_energy(table, args.energy_fraction, depth=depth, kind=args.kind)
        print(f"            {len(cov)} sea states cover {args.energy_fraction * 100:g} % of the energy")
    if table.tide:
        print("tide        " + ", ".join(f"{c.level:+g} m for {c.fraction * 100:g} % of the time" for c in table.tide))
    if args.json:
        out = {
            "site": table.site,
            "source": table.source,
            "n_non_empty": table.n_non_empty,
            "total_percent": float(table.percent.sum()),
            "min_probability_percent": args.min_probability,
            "n_selected": len(selected),
            "annual_energy_MWh_per_m": total,
            "selected_energy_MWh_per_m": sel_energy,
            "depth_m": depth,
            "selected": [{"hm0": c.hm0, "period": c.period, "percent": c.probability * 100} for c in selected],
        }
        from ..output import write_json

        write_json(args.json, out)
        logger.info("wrote %s", args.json)
    return 0


def register(subparsers) -> None:
    """Add the ``site`` sub-command to the CLI."""
    from ..inputs.options import number_option

    p = subparsers.add_parser(
        "site",
        help="show a scatter table, its totals, the sea-state selection and the wave resource",
        description="Load and validate a scatter table (bundled short name or CSV path) and print it with its "
                    "totals, the sea states above an occurrence threshold and the annual available wave energy "
                    "per metre of crest.",
    )
    p.add_argument("table", metavar="SCATTER", help="bundled table name (e.g. douro) or a scatter-table .csv")
    p.add_argument("--min-probability", type=number_option(low=0.0, high=100.0, what="a percentage in 0..100"), default=0.5, metavar="PERCENT",
                   help="select sea states with occurrence above this [%%] (default 0.5)")
    p.add_argument("--energy-fraction", type=number_option(low=0.0, high=1.0, low_open=True, what="a fraction in (0, 1]"), default=None, metavar="FRACTION",
                   help="also report how many sea states cover this fraction (0-1] of the energy")
    p.add_argument("--depth", type=number_option(low=0.0, high=1.1e4, low_open=True, what="a water depth [m]"), default=None, help="water depth [m] for the finite-depth resource "
                                                             "(default: deep water)")
    p.add_argument("--kind", default="jonswap", help="spectrum shape for period conversions and finite depth "
                                                     "(default jonswap)")
    p.add_argument("--list", action="store_true", help="list the selected sea states with power, energy and Tp")
    p.add_argument("--spectrum", default="torsethaugen", help="spectrum shape for the listed Tp (default torsethaugen)")
    p.add_argument("--tp-method", choices=("moments-clipped", "moments", "ratio"), default="moments-clipped",
                   help="Te -> Tp conversion of the listed Tp: the shape's moments (moments-clipped: the closest reachable Te where no exact Tp exists) or Tp = Te / 0.9")
    p.add_argument("--plot", default=None, metavar="PNG", help="draw the table as a heat map to this image")
    p.add_argument("--json", default=None, metavar="FILE", help="write the summary as JSON")
    p.set_defaults(func=run)
