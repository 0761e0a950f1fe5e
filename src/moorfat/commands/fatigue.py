"""``moorfat fatigue``: rainflow fatigue of simulated or measured tension records.

Reads ``DIR/timeseries.nc`` (the simulator's xarray NetCDF: variables
``tension_fairlead`` and ``tension_pto`` [N] over ``time`` [s]) or a CSV / NetCDF time
series given directly, and prints the cycle count, the damage of the record, the damage
per year if the record persisted all year, and the damage-equivalent load. Several
records (seeds of one sea state) give the mean and the spread of the damage.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

import numpy as np

from ..errors import InputError

logger = logging.getLogger(__name__)

_UNIT_FACTORS = {"N": 1.0, "kN": 1.0e3, "MN": 1.0e6}


def read_tension_record(path: str | Path, *, signal: str, skip: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Read one tension history from a run directory, a NetCDF or a CSV file.

    Parameters
    ----------
    path : str or pathlib.Path
        Run directory holding ``timeseries.nc``, a ``.nc`` file, or a ``.csv`` file with
        a ``time`` column [s] and one column per signal [N].
    signal : str
        Variable / column name (``"tension_fairlead"``, ``"tension_pto"``).
    skip : float, optional
        Start-up transient discarded from the start of the record [s]. Default: the
        simulator's ``summary_start_s`` (end of the wave ramp) stored in the NetCDF
        ``summary`` attribute, else 0.

    Returns
    -------
    time : numpy.ndarray
        Shape (n_time,) [s], from the first kept sample.
    tension : numpy.ndarray
        Shape (n_time,) [N] (converted from a ``units`` attribute of kN or MN).
    """
    time, tension, hint = _read(path, signal=signal)
    start = hint if skip is None else float(skip)
    if start < 0:
        raise InputError("must be >= 0", key="skip", value=start)
    keep = time >= time[0] + start if time.size else np.zeros(0, bool)
    if start:
        logger.info("discarding the first %.1f s of the record (transient)", start)
    return time[keep], tension[keep]


def _read(path: str | Path, *, signal: str) -> tuple[np.ndarray, np.ndarray, float]:
    p = Path(path)
    if p.is_dir():
        p = p / "timeseries.nc"
    if not p.exists():
        raise InputError("not found (expected a run directory with timeseries.nc, or a .nc/.csv file)", source=str(p),
                         rule="file")
    if p.suffix.lower() == ".csv":
        import pandas as pd

        df = pd.read_csv(p, comment="#")
        if "time" not in df or signal not in df:
            raise InputError(f"CSV needs columns 'time' and {signal!r}; found {list(df.columns)}", source=str(p),
                             key=signal)
        return df["time"].to_numpy(float), df[signal].to_numpy(float), 0.0
    import xarray as xr

    with xr.open_dataset(p, engine="h5netcdf") as ds:
        if signal not in ds:
            raise InputError(f"no variable {signal!r}; available: {sorted(map(str, ds.data_vars))}", source=str(p),
                             key="signal", value=signal)
        da = ds[signal]
        if "time" not in da.dims:
            raise InputError("the signal must be over a 'time' dimension", source=str(p), key=signal, value=da.dims)
        units = da.attrs.get("units", "N")
        if units not in _UNIT_FACTORS:
            raise InputError(f"unknown tension unit; allowed: {sorted(_UNIT_FACTORS)}", source=str(p),
                             key=f"{signal}.units", value=units)
        extra = [d for d in da.dims if d != "time"]
        if extra:
            raise InputError(f"signal has extra dimensions {extra}: select one record first", source=str(p), key=signal)
        hint = 0.0
        try:
            hint = float(json.loads(ds.attrs.get("summary", "{}")).get("summary_start_s", 0.0))
        except (ValueError, TypeError, AttributeError):
            logger.warning("could not read summary_start_s from the summary attribute; no transient skipped")
        return da["time"].to_numpy().astype(float), da.to_numpy().astype(float) * _UNIT_FACTORS[units], hint


def _record_result(path, args, comp) -> dict:
    """Assessment of one record (one path) as the JSON fields of the command."""
    from ..fatigue import assess_components, record_window, result_fields

    time, tension = read_tension_record(path, signal=args.signal, skip=args.skip)
    try:
        _, duration = record_window(time)
    except InputError as exc:
        raise InputError(exc.reason, source=str(path), key="time", value=exc.value) from None
    row = assess_components({args.signal: tension}, [(comp, args.signal)], duration=duration, m=args.m,
                            n_ref=args.n_ref, spectral=True).iloc[0]
    return {"path": str(path), **result_fields(row), "duration_s": duration, "record_start_s": float(time[0])}


def run(args: argparse.Namespace) -> int:
    """Execute ``moorfat fatigue``; returns the exit status."""
    from ..curves import make_component
    from ..fatigue import seed_statistics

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
    from ..validation import number_option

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
