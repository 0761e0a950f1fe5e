"""``moorfat site-fatigue CONFIG.toml --site SCATTER --out DIR``: one configuration over a
site's sea states, tide cases and seeds, to the annual fatigue damage of each component of
its ``[fatigue]`` section, the fatigue life and the energy yield. Resumable: run it again
with the same ``--out`` after an interruption and only the missing records are computed.
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np


def run(args: argparse.Namespace) -> int:
    """Execute ``moorfat site-fatigue``; returns the exit status."""
    from ..errors import InputError
    from ..inputs import config
    from ..studies.site_fatigue import run_site_fatigue
    from ..waves.scatter import load_scatter_table

    from ..studies.pool import default_workers
    from ..errors import raise_problems
    from ..inputs.budget import check_budget, estimate_run
    from .simulate import check_outputs, max_memory

    check_outputs(args.out, args.plot)
    spec = config.load(args.config, args.set).spec
    workers = args.workers if args.workers is not None else default_workers()
    record, bem = estimate_run(spec)
    raise_problems(check_budget(record, bem, max_memory=max_memory(args), workers=workers, source=args.config))
    if not spec.fatigue:
        raise InputError("needs fatigue components: add [[fatigue.components]] to the configuration",
                         source=args.config, key="fatigue")
    table = load_scatter_table(args.site)
    cells = table.cells(min_percent=args.min_probability)
    if not cells:
        raise InputError("no sea state above the threshold", source=table.path, key="--min-probability",
                         value=args.min_probability)
    if args.dff is not None:  # a number or a key of the DFF data file: checked before the run
        from ..fatigue.damage import resolve_dff

        args.dff = resolve_dff(args.dff)
    tides = [(0.0, 1.0)] if args.no_tide else None
    seeds = args.seeds if args.seeds else list(range(1, args.n_seeds + 1))
    n_tides = 1 if args.no_tide or not table.tide else len(table.tide)
    if args.mean_level_reference and not args.no_tide and not any(c.level == 0.0 for c in table.tide):
        n_tides += 1
    n_records = len(cells) * n_tides * len(seeds)
    from ..studies.lock import directory_lock

    with directory_lock(args.out):  # before anything is computed or written (run_site_fatigue takes it again)
        print(f"site-fatigue: {args.config} over {table.site} ({table.name}): {len(cells)} sea states, "
              f"{n_tides} tide case(s), {len(seeds)} seed(s) = {n_records} records -> {args.out}")
        res = run_site_fatigue(spec, table, cells=cells, tides=tides, seeds=seeds, tp_method=args.tp_method,
                               mean_level_reference=args.mean_level_reference, dff=args.dff, out=args.out,
                               n_workers=args.workers)
    print(f"  records     {res.n_computed} computed, {res.n_reused} reused from {args.out}/records.jsonl, "
          f"{res.n_failed} failed ({res.wall_seconds:.1f} s)")
    print(f"  coverage    {res.covered_probability * 100:.2f} % of the time (cells not selected count as "
          "no damage)")
    n_clip = int(res.damage.attrs.get("n_clipped_cells", 0))
    if args.tp_method == "moments-clipped":
        print(f"  Te -> Tp    {args.tp_method}: {n_clip} cell(s) clipped to the closest reachable Te "
              f"({res.damage.attrs.get('clipped_probability', 0.0) * 100:.2f} % of the time; te_achieved in "
              "cases.csv)")
    if res.tides is not None and len(res.tides) > 1:
        print(f"  {'tide [m]':>9} {'fraction':>9} {'stroke rise [m]':>16} {'absorbed [MWh/yr]':>18} "
              f"{'effective [MWh/yr]':>19} {'stop hits/yr':>13}")
        for _, t in res.tides.iterrows():
            frac = "ref" if t["reference"] else f"{t['tide_fraction']:.3g}"
            print(f"  {t['tide_level']:+9.2f} {frac:>9} {t['static_stroke_m']:+16.3f} "
                  f"{t['energy_MWh_per_year']:18.1f} {t['effective_energy_MWh_per_year']:19.1f} "
                  f"{t['end_stop_hits_per_year']:13.4g}")
        if math.isfinite(res.tide_loss):
            print(f"  tide loss   {res.tide_loss * 100:.2f} % of the mean level's effective energy "
                  "(1 - E_weighted / E_mean_level)")
    print(f"  energy      {res.energy_MWh_per_year:.1f} MWh/year absorbed by the PTO, "
          f"{res.effective_energy_MWh_per_year:.1f} MWh/year effective (losses, rated power), over the covered "
          "sea states")
    print(f"  {'component':<14} {'curve':<22} {'damage/year':>12} {'seed CoV':>9} {'DFF':>5} {'life [years]':>13} "
          f"{'DEL/yr [kN]':>12}")
    for name, r in res.annual.iterrows():
        cov = "-" if not math.isfinite(r["seed_cov"]) else f"{r['seed_cov']:.3f}"
        life = r["life_years"]
        life_text = "inf" if life == math.inf else ("-" if not math.isfinite(life) else f"{life:.4g}")
        print(f"  {name:<14} {r['curve']:<22} {r['damage_per_year']:12.4e} {cov:>9} {r['dff']:5g} {life_text:>13} "
              f"{r['del_N'] / 1e3:12.1f}")
    print(f"  (DEL/yr: tension range of one year of operation, m = curve slope, n_ref = "
          f"{res.annual['del_n_ref'].iloc[0]:.4g} cycles)")
    if "damage_per_year_dirlik" in res.annual:
        print("  linear frequency-domain screening of the same site (no time domain; valid while the response "
              "is linear: no stop contact, no slack):")
        for name, r in res.annual.iterrows():
            dk, nb, td = r["damage_per_year_dirlik"], r["damage_per_year_narrow_band"], r["damage_per_year"]
            if not math.isfinite(dk):
                print(f"  {name:<14} - (curve depends on the mean load)")
                continue
            ratio = f" = {dk / td:.3f} x rainflow" if math.isfinite(td) and td > 0 else ""
            print(f"  {name:<14} Dirlik {dk:.4e}/year{ratio}; narrow-band {nb:.4e}/year")
    per_year = res.damage["damage_per_year"].sum("tide")
    for j, name in enumerate(res.annual.index):
        share = per_year.isel(component=j)
        total = float(share.sum())
        if not total > 0:
            continue
        top = np.argsort(-share.values)[:3]
        print(f"  {name}: largest shares " + ", ".join(
            f"Hm0 {float(res.damage.hm0[i]):g} m / {table.period_label} {float(res.damage.period[i]):g} s "
            f"{float(share[i]) / total * 100:.0f} %" for i in top))
    print(f"wrote {args.out}/site_fatigue.json, damage.nc, cases.csv, tides.csv (journal: records.jsonl)")
    if args.plot and res.n_failed == 0:
        from ..report.plots import save_figure, site_damage_figure
        from .main import use_file_backend

        use_file_backend()
        save_figure(site_damage_figure(res.damage), args.plot)
        print(f"plot        {args.plot}")
    if res.n_failed:
        first = res.cases[res.cases["error"].notna()].iloc[0]
        text = (f"{res.n_failed} record(s) failed, annual damage not given (first: {first['label']}: "
                f"{first['error']}); rerun with the same --out to retry only those")
        print(f"moorfat site-fatigue: error: {text}", file=sys.stderr)
        return 1
    return 0


def register(subparsers) -> None:
    """Add the ``site-fatigue`` sub-command to the CLI."""
    from ..inputs.options import number_option

    p = subparsers.add_parser(
        "site-fatigue",
        help="one configuration over a site: annual fatigue damage per component, life, energy yield",
        description="Simulate a configuration in every selected sea state of a scatter table, at each tide case "
                    "and seed, count the tension cycles of each [fatigue] component and sum the damage per year "
                    "weighted by occurrence. Finished records are journaled in OUT/records.jsonl; running "
                    "again with the same --out computes only what is missing.",
    )
    p.add_argument("config", help="TOML configuration with irregular waves and a [fatigue] section")
    p.add_argument("--site", required=True, metavar="SCATTER", help="bundled table (douro, humboldt_bay, ...) or CSV")
    p.add_argument("--out", required=True, help="output directory (journal and results)")
    p.add_argument("--min-probability", type=number_option(low=0.0, high=100.0, what="a percentage in 0..100"), default=None, metavar="PERCENT",
                   help="only sea states above this occurrence [%%] (default: every non-empty cell)")
    p.add_argument("--n-seeds", type=number_option(low=1, high=10**6, integer=True, what="a number of seeds"), default=1, help="seeds 1..N per sea state (default 1)")
    p.add_argument("--seeds", type=number_option(low=0, high=2**63 - 1, integer=True, what="a seed >= 0"), nargs="+", default=None, help="explicit seeds (instead of --n-seeds)")
    p.add_argument("--no-tide", action="store_true", help="ignore the table's tide cases (mean level only)")
    p.add_argument("--tp-method", choices=("moments-clipped", "moments", "ratio"), default="moments-clipped",
                   help="Te -> Tp conversion (default moments-clipped: the shape's moments, the closest reachable "
                        "Te where the exact one is out of the shape's range, recorded as te_achieved)")
    p.add_argument("--mean-level-reference", action="store_true",
                   help="also simulate the mean level as a reference tide case (not weighted) and report the tide "
                        "loss 1 - E_weighted / E_mean_level")
    p.add_argument("--dff", default=None, help="design fatigue factor (number, or a key of the DFF data file)")
    p.add_argument("--workers", type=number_option(low=1, high=4096, integer=True, what="a number of worker processes"), default=None, help="worker processes (default: all cores)")
    p.add_argument("--plot", default=None, metavar="PNG",
                   help="draw each component's share of the annual damage over the sea-state bins")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a configuration value (e.g. simulation.duration=600)")
    from .simulate import add_memory_option

    add_memory_option(p)
    p.set_defaults(func=_run_parsed)


def _run_parsed(args: argparse.Namespace) -> int:
    if args.dff is not None:
        try:
            args.dff = float(args.dff)
        except ValueError:
            pass  # a key of the DFF data file
    if args.n_seeds < 1:
        from ..errors import InputError

        raise InputError("must be >= 1", key="--n-seeds", value=args.n_seeds)
    return run(args)
