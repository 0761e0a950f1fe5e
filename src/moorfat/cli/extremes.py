"""``moorfat extremes``: short-term extreme tension of stored records of one sea state.

Each record (a ``moorfat simulate`` output directory with ``timeseries.nc``, a NetCDF or
a CSV file; :func:`moorfat.sim.timeseries.read_record`) loses its start-up transient (the
simulator's ``summary_start_s``, as ``moorfat fatigue``) and is reduced to its peaks as
a study's worker reduces a record (:func:`moorfat.sim.reducers.record_peak_sample`: maxima
between mean up-crossings of the history with the integrator's turning points). Several
records are seeds of one sea state: their peaks are pooled
(:func:`moorfat.extremes.pool_peaks`) and fitted as one study cell
(:func:`moorfat.studies.cell_fits.fit_cell`): a Weibull of the peaks, the Gumbel of the
storm maximum, the MPM (its 37 % quantile) and q90, and with two or more records the
Gumbel of the seed maxima. The conventions and what the fit assumes are in
:mod:`moorfat.extremes`.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
from pathlib import Path

from ..errors import InputError

logger = logging.getLogger(__name__)


def _record_file(path: str) -> Path:
    """The file a path names (a run directory names its ``timeseries.nc``), resolved."""
    p = Path(path)
    return (p / "timeseries.nc" if p.is_dir() else p).resolve()


def _flat(data, prefix: str = "") -> dict:
    if isinstance(data, dict):
        out = {}
        for k, v in data.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: data}


def _inputs(ds) -> dict | None:
    """The simulator's inputs echoed in a record, flattened to dotted keys (None if absent)."""
    try:
        return _flat(json.loads(ds.attrs["inputs"])) if "inputs" in ds.attrs else None
    except (ValueError, TypeError):
        return None


def _read(path: str, args: argparse.Namespace):
    """One record: its peak sample, the JSON fields describing it, and its echoed inputs."""
    import numpy as np

    from ..sim.reducers import record_peak_sample
    from ..sim.timeseries import read_record, transient_start

    ds = read_record(path, signal=args.signal)
    start = transient_start(ds, args.skip)
    try:
        sample = record_peak_sample(ds, args.signal, start=start)
    except InputError as exc:  # a record too short after its transient, time not increasing
        if exc.source is not None:
            raise
        raise InputError(exc.reason, source=str(path), key=exc.key, value=exc.value) from None
    t = np.asarray(ds["time"], dtype=float)
    inputs = _inputs(ds)
    info = {"path": str(path), "record_start_s": float(t[0] + start), "duration_s": sample.duration,
            "n_peaks": sample.n_peaks, "mean_tension_N": sample.level, "std_tension_N": sample.std,
            "max_tension_N": float(sample.record_maxima[0]),
            "seed": None if inputs is None else inputs.get("waves.seed")}
    return sample, info, inputs


def _check_pooling(paths: list[str], inputs: list) -> list[str]:
    """Refuse one record given twice; warn when records differ in more than the seed."""
    files = [_record_file(p) for p in paths]
    for i, f in enumerate(files):
        if f in files[:i]:
            raise InputError("the same record is given twice; allowed: distinct records (seeds of one sea state)",
                             source="command line", key="DIR_OR_TIMESERIES", value=paths[i])
    known = [(p, d) for p, d in zip(paths, inputs) if d is not None]
    warnings = []
    if len(known) >= 2:
        ref_path, ref = known[0]
        for p, d in known[1:]:
            if d == ref:
                raise InputError(f"has the same inputs and seed as {ref_path}: the same record twice; allowed: "
                                 "distinct records (seeds of one sea state)", source=p, key="waves.seed",
                                 value=d.get("waves.seed"))
            differ = sorted(k for k in set(ref) | set(d) if k != "waves.seed" and ref.get(k) != d.get(k))
            if differ:
                warnings.append(f"{p} differs from {ref_path} in {', '.join(differ[:4])}"
                                + (" ..." if len(differ) > 4 else "")
                                + ": the records are pooled as seeds of one sea state all the same")
    return warnings


def _no_seed_maxima_reason(sample) -> str:
    d = sample.record_durations
    if sample.n_records < 2:
        return "one record: the seed-maxima Gumbel needs two or more seeds"
    if d.max() - d.min() > 0.01 * d.mean():
        return f"records of different lengths ({d.min():g}-{d.max():g} s): no seed-maxima Gumbel"
    return "the records' maxima are all equal: no seed-maxima Gumbel"


def _fit(sample, args: argparse.Namespace, source: str):
    """The study cell's fit of the pooled peaks; a failed or unbounded fit is an InputError."""
    import warnings

    from ..studies.cell_fits import fit_cell

    opts = {"storm_duration": float(args.duration), "n_parameters": args.n_parameters, "method": args.method,
            "tail_quantile": args.tail_quantile, "n_bootstrap": int(args.bootstrap)}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # overflow of a runaway fit: judged below
            ext = fit_cell(sample, opts)
    except InputError as exc:  # too few peaks, all peaks equal, a fit that does not converge
        if exc.key == "threshold":  # the tail threshold is the --tail-quantile of the peaks
            at = f" (threshold {exc.value:.6g} N)" if isinstance(exc.value, (int, float)) else ""
            raise InputError(f"{exc.reason}{at}", source=source, key="--tail-quantile", value=args.tail_quantile,
                             rule=exc.rule) from None
        raise InputError(exc.reason, source=source, key=exc.key, value=exc.value, rule=exc.rule) from None
    except (ValueError, ArithmeticError) as exc:  # as the study: a sample no Weibull fits
        raise InputError(f"no Weibull fits these peaks ({type(exc).__name__}: {exc})", source=source,
                         key="peaks") from None
    if not (math.isfinite(ext.mpm) and math.isfinite(ext.q90)):
        raise InputError(f"the fitted Weibull (shape {ext.weibull.shape:.3g}) extrapolates to an unbounded storm "
                         "maximum (a mixture of wave and snatch peaks); allowed: an upper-tail fit, e.g. "
                         "--tail-quantile 0.9", source=source, key="peaks", value=sample.n_peaks)
    return ext


def _print(ext, records: list[dict], args: argparse.Namespace, warnings: list[str]) -> None:
    kn = 1e-3
    w = ext.weibull
    n = len(records)
    first = records[0]
    what = first["path"] if n == 1 else f"{n} records (seeds pooled)"
    print(f"records     {what} [{args.signal}], {ext.duration:.1f} s after the transient"
          + (f" (from t = {first['record_start_s']:.1f} s)" if n == 1 else ""))
    print(f"peaks       {ext.n_peaks} (maxima between mean up-crossings) on a mean of {ext.level * kn:.2f} kN")
    fit = f"{w.n_parameters}-parameter {w.method.upper()}"
    if w.threshold is not None:
        fit += f" of the {w.n_samples} peaks above {w.threshold * kn:.2f} kN (quantile {args.tail_quantile:g})"
    print(f"Weibull     {fit}: shape {w.shape:.4g}, scale {w.scale * kn:.2f} kN, location {w.location * kn:.2f} kN")
    print(f"storm       {ext.storm_duration:g} s, {ext.storm.n_peaks:.0f} peaks"
          + (" above the threshold" if w.threshold is not None else "") + " expected")
    print(f"MPM         {ext.mpm * kn:.2f} kN (37 % quantile of the storm maximum)")
    print(f"q90         {ext.q90 * kn:.2f} kN")
    if math.isfinite(ext.rayleigh_mpm):
        print(f"Rayleigh    {ext.rayleigh_mpm * kn:.2f} kN (mean + sigma sqrt(2 ln N), linear reference)")
    print(f"largest     {ext.largest_peak * kn:.2f} kN simulated in {ext.duration:.1f} s")
    s = ext.seed_maxima
    if s is not None:
        print(f"seed maxima Gumbel MPM {s.mpm * kn:.2f} kN over the storm ({s.mpm_record * kn:.2f} kN over "
              f"{s.record_duration:.0f} s; mean - 0.45 std of {s.n_seeds} maxima)")
    b = ext.bootstrap
    if b is not None:
        print(f"bootstrap   MPM {b.mpm_low * kn:.2f}-{b.mpm_high * kn:.2f} kN ({100 * b.confidence:g} %, "
              f"{b.n_resamples} resamples)")
    if n > 1:
        print(f"{'record':<40} {'seed':>6} {'peaks':>6} {'mean [kN]':>10} {'max [kN]':>10}")
        for r in records:
            seed = "-" if r["seed"] is None else str(r["seed"])
            print(f"{r['path'][-40:]:<40} {seed:>6} {r['n_peaks']:6d} {r['mean_tension_N'] * kn:10.2f} "
                  f"{r['max_tension_N'] * kn:10.2f}")
    for text in warnings:
        print(f"warning     {text}")


def run(args: argparse.Namespace) -> int:
    """Execute ``moorfat extremes``; returns the exit status."""
    from .. import __version__
    from ..extremes.short_term import pool_peaks
    from ..errors import raise_problems
    from ..inputs.options import check_output_path

    if args.tail_quantile is not None and not args.tail_quantile < 1.0:
        raise InputError("must be a quantile in (0, 1)", source="command line", key="--tail-quantile",
                         value=args.tail_quantile)
    if 0 < args.bootstrap < 20:
        raise InputError("must be 0 (no interval) or at least 20 resamples", source="command line",
                         key="--bootstrap", value=args.bootstrap)
    if args.json:
        raise_problems(check_output_path(args.json, key="--json", directory=False))
    read = [_read(path, args) for path in args.path]
    warnings = _check_pooling(args.path, [inputs for _, _, inputs in read])
    records = [info for _, info, _ in read]
    sample = pool_peaks([s for s, _, _ in read])
    source = args.path[0] if len(args.path) == 1 else f"{args.path[0]} (+{len(args.path) - 1} more records)"
    ext = _fit(sample, args, source)
    warnings += list(ext.warnings)
    _print(ext, records, args, warnings)
    if args.json:
        from ..output import write_json

        out = ext.to_dict()
        out["warnings"] = warnings
        out["gumbel_seed_maxima_reason"] = None if ext.seed_maxima is not None else _no_seed_maxima_reason(sample)
        out.update({
            "signal": args.signal, "n_records": len(records), "tail_quantile": args.tail_quantile,
            "records": records, "moorfat_version": __version__,
        })
        write_json(args.json, out)
        logger.info("wrote %s", args.json)
    return 0


def register(subparsers) -> None:
    """Add the ``extremes`` sub-command to the CLI."""
    from ..inputs.options import number_option

    p = subparsers.add_parser(
        "extremes",
        help="short-term extreme tension (MPM of the storm maximum) of the records of one sea state",
        description="Peaks of stored tension records (maxima between mean up-crossings, the integrator's turning "
                    "points included, the transient discarded), seeds pooled, a Weibull fit, the Gumbel of the "
                    "storm maximum: MPM (37 % quantile) and q90, and with several seeds the Gumbel of the seed "
                    "maxima. The same reduction and fit as a study's [extremes] cells.",
    )
    p.add_argument("path", metavar="DIR_OR_TIMESERIES", nargs="+",
                   help="run directory with timeseries.nc, or a .nc/.csv file; several are seeds of one sea state, "
                        "pooled")
    p.add_argument("--signal", choices=("tension_fairlead", "tension_pto"), default="tension_fairlead",
                   help="tension at the floater's fairlead (default) or after the PTO at the seabed unit")
    p.add_argument("--duration", type=number_option(low=0.0, high=None, low_open=True,
                                                    what="a positive storm duration [s]"),
                   default=10800.0, help="storm duration the maximum is quoted for [s] (default 10800, 3 h)")
    p.add_argument("--skip", type=number_option(low=0.0, high=None, what="a time >= 0 [s]"), default=None,
                   help="seconds discarded at the start (default: the simulator's ramp, summary_start_s, else 0)")
    p.add_argument("--n-parameters", type=int, choices=(2, 3), default=3,
                   help="Weibull parameters: 3 (location fitted, default) or 2 (location at the mean)")
    p.add_argument("--method", choices=("mle", "pwm"), default="mle",
                   help="Weibull fit: maximum likelihood (default) or probability-weighted moments")
    p.add_argument("--tail-quantile", type=number_option(low=0.0, high=1.0, low_open=True,
                                                         what="a quantile in (0, 1)"), default=None,
                   help="fit only the peaks above this quantile of the peaks (2-parameter MLE upper tail; for stop "
                        "and slack snatch mixtures, e.g. 0.9)")
    p.add_argument("--bootstrap", type=number_option(low=0, high=100000, integer=True,
                                                     what="a number of resamples, 0 or >= 20"), default=0,
                   help="bootstrap resamples for a 90 %% interval of the MPM (default 0: none)")
    p.add_argument("--json", default=None, metavar="FILE", help="write the results as JSON")
    p.set_defaults(func=run)
