"""``moorfat fatigue``: rainflow fatigue of simulated or measured tension records.

Reads ``DIR/timeseries.nc`` (the simulator's xarray NetCDF: variables
``tension_fairlead`` and ``tension_pto`` [N] over ``time`` [s], with the turning points
the integrator found between the samples) or a CSV / NetCDF time series given directly
(:func:`moorfat.sim.timeseries.read_record`), and prints the cycle count, the damage of the record, the damage per year if the record
persisted all year, and the damage-equivalent load. Several records (seeds of one sea
state) give the mean and the spread of the damage. The count is
:func:`moorfat.fatigue.assess_run`'s, the function the run's own ``fatigue.json`` comes
from, so a stored record gives the in-run numbers.
"""

from __future__ import annotations

import argparse
import logging

import numpy as np

from ..errors import InputError
from ..sim.timeseries import read_record, transient_start

logger = logging.getLogger(__name__)


def _record_result(path, args, comp) -> dict:
    """Assessment of one record (one path) as the JSON fields of the command.

    The same function as the run's own ``fatigue.json`` (:func:`moorfat.fatigue.assess_run`:
    the samples merged with the stored turning points), so a stored record gives the
    in-run numbers.
    """
    from ..fatigue.damage import assess_run, result_fields

    ds = read_record(path, signal=args.signal)
    try:
        df = assess_run(ds, [(comp, args.signal)], start=transient_start(ds, args.skip), m=args.m, n_ref=args.n_ref,
                        spectral=True)
    except InputError as exc:
        if exc.source is not None:
            raise
        raise InputError(exc.reason, source=str(path), key=exc.key, value=exc.value) from None
    row = df.iloc[0]
    fields = result_fields(row)
    if fields["damage_per_record"] is None:
        # e.g. a diameter so small that the stress ranges overflow the curve: no damage to report
        raise InputError(f"gives a damage that is not finite (the stress ranges of {path} overflow the curve "
                         f"{comp.curve.name}); allowed: a component whose stress ranges stay finite",
                         source="command line", key="diameter", value=comp.diameter)
    return {"path": str(path), **fields, "duration_s": float(row["duration_s"]),
            "record_start_s": float(row["record_start_s"])}


def run(args: argparse.Namespace) -> int:
    """Execute ``moorfat fatigue``; returns the exit status."""
    from ..fatigue.curves import make_component
    from ..fatigue.damage import seed_statistics

    comp = make_component(curve=args.curve, diameter=args.diameter, grade=args.grade, mbs=args.mbs,
                          corrosion_allowance=args.corrosion_allowance, corroded_fraction=args.corroded_fraction,
                          source="command line")
    records = [_record_result(path, args, comp) for path in args.path]
    print(f"component   {comp.curve.name}, d = {comp.diameter * 1e3:.1f} mm"
          + (f", grade {comp.grade}" if comp.grade else "") + (f", MBS = {comp.mbs / 1e3:.0f} kN" if comp.mbs else ""))
    meta = {"curve": comp.curve.name, "curve_source": comp.curve.source, "signal": args.signal,
            "diameter_m": comp.diameter, "grade": comp.grade, "mbs_N": comp.mbs}
    if len(records) == 1:
        res = records[0]
        print(f"record      {res['path']} [{args.signal}], {res['duration_s']:.1f} s from t = "
              f"{res['record_start_s']:.1f} s")
        print(f"cycles      {res['n_cycles']:.1f} (rainflow, half cycles as 0.5)")
        print(f"damage      {res['damage_per_record']:.4e} per record")
        print(f"            {res['damage_per_year']:.4e} per year if the record persisted all year")
        print(f"DEL         {res['del_N'] / 1e3:.3f} kN (range; m = {res['del_m']:g}, N_ref = {res['del_n_ref']:.4g})")
        if res["damage_dirlik"] is not None:
            print(f"spectral    narrow-band {res['damage_narrow_band']:.4e}, Dirlik {res['damage_dirlik']:.4e} per "
                  "record (Welch spectrum; cross-check only)")
        out = {**{k: v for k, v in res.items() if k != "path"}, **meta}
    else:
        print(f"{'record':<40} {'cycles':>9} {'damage/record':>14} {'damage/year':>12} {'DEL [kN]':>10}")
        for res in records:
            print(f"{res['path'][-40:]:<40} {res['n_cycles']:9.1f} {res['damage_per_record']:14.4e} "
                  f"{res['damage_per_year']:12.4e} {res['del_N'] / 1e3:10.2f}")
        stats = {key: seed_statistics([r[key] for r in records])
                 for key in ("damage_per_record", "damage_per_year", "n_cycles", "del_N")}
        m = records[0]["del_m"]
        if len({(r["del_m"], r["del_n_ref"]) for r in records}) == 1:
            # DEL of the records together: the mean load moment, same n_ref
            del_all = float(np.mean([r["del_N"] ** m for r in records]) ** (1.0 / m))
        else:
            del_all = None
        d = stats["damage_per_record"]
        print(f"{'seeds':<40} {len(records):9d} {d['mean']:14.4e} {stats['damage_per_year']['mean']:12.4e} "
              + (f"{del_all / 1e3:10.2f}" if del_all is not None else f"{'-':>10}"))
        print(f"spread      damage per record: std {d['std']:.3e}, CoV {d['cov']:.3f}, min {d['min']:.4e}, "
              f"max {d['max']:.4e} over {d['n']} records")
        out = {
            "n_records": len(records),
            "n_cycles": stats["n_cycles"]["mean"],
            "damage_per_record": d["mean"],
            "damage_per_year": stats["damage_per_year"]["mean"],
            "del_N": del_all,
            "del_m": m,
            "seed_statistics": stats,
            "records": records,
            **meta,
        }
    if args.json:
        from ..output import write_json

        write_json(args.json, out)
        logger.info("wrote %s", args.json)
    return 0


def register(subparsers) -> None:
    """Add the ``fatigue`` sub-command to the CLI."""
    from ..inputs.options import number_option

    p = subparsers.add_parser(
        "fatigue",
        help="rainflow fatigue damage and DEL of one tension record",
        description="Rainflow-count a tension record (ASTM E1049) and report cycles, Miner damage per record "
                    "and per year, and the damage-equivalent load.",
    )
    p.add_argument("path", metavar="DIR_OR_TIMESERIES", nargs="+",
                   help="run directory with timeseries.nc, or a .nc/.csv file; several (e.g. one per seed of a sea "
                        "state) give the mean and spread of the damage")
    p.add_argument("--curve", required=True, help="curve short name (e.g. dnv-studless-chain) or .toml/.csv file[#key]")
    p.add_argument("--diameter", type=number_option(low=0.0, high=10.0, low_open=True, what="a positive diameter [m]"), required=True, help="nominal diameter [m]")
    p.add_argument("--grade", default=None, help="chain grade (R3, R3S, R4, R4S, R5): MBS from the grade formula")
    p.add_argument("--mbs", type=number_option(low=0.0, high=1e10, low_open=True, what="a positive breaking strength [N]"), default=None, help="minimum breaking strength [N] (checked against --grade)")
    p.add_argument("--signal", default="tension_fairlead", help="variable to assess (default tension_fairlead)")
    p.add_argument("--skip", type=number_option(low=0.0, high=None, what="a time >= 0 [s]"), default=None,
                   help="seconds discarded at the start (default: the simulator's ramp, summary_start_s, else 0)")
    p.add_argument("--corrosion-allowance", type=number_option(low=0.0, high=10.0, what="an allowance >= 0 [m]"), default=0.0, help="diameter corrosion allowance [m]")
    p.add_argument("--corroded-fraction", type=number_option(low=0.0, high=1.0, what="a fraction in 0..1"), default=0.0, help="share of the allowance removed, 0..1")
    p.add_argument("--m", type=number_option(low=0.0, high=100.0, low_open=True, what="a positive slope"), default=None, help="DEL slope (default: the curve's first slope)")
    p.add_argument("--n-ref", type=number_option(low=0.0, high=1e15, low_open=True, what="a positive number of cycles"), default=None, help="DEL reference cycles (default: duration x 1 Hz)")
    p.add_argument("--json", default=None, metavar="FILE", help="write the results as JSON")
    p.set_defaults(func=run)
