"""``moorfat simulate CONFIG.toml --out DIR [--set section.key=value ...] [--plot FILE]``."""

from __future__ import annotations

import argparse
import json


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``simulate`` sub-command to the ``moorfat`` parser."""
    p = sub.add_parser("simulate", help="simulate one record from a configuration file")
    p.add_argument("config", help="TOML configuration (see `moorfat examples`)")
    p.add_argument("--out", required=True, help="output directory for timeseries.nc and summary.json")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="override a configuration value")
    p.add_argument("--plot", metavar="FILE", help="also draw the time series to a PNG file")
    add_memory_option(p)
    p.set_defaults(func=run)


def add_memory_option(p: argparse.ArgumentParser) -> None:
    """``--max-memory SIZE``: refuse runs estimated to need more (see :mod:`moorfat.inputs.budget`)."""
    p.add_argument("--max-memory", default=None, metavar="SIZE",
                   help="refuse a run estimated to need more memory than this (e.g. 2G, 512M; default: what the "
                        "machine has available)")


def add_executor_options(p: argparse.ArgumentParser) -> None:
    """``--executor``, ``--workers`` and ``--scheduler``: where the records of a study run
    (:func:`moorfat.studies.executors.executor_for`); ``moorfat study`` and ``moorfat optimise``."""
    p.add_argument("--executor", choices=("local", "dask"), default="local",
                   help="local process pool (default) or a dask.distributed cluster")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a running dask scheduler (tcp://HOST:PORT); with --executor dask")


def max_memory(args: argparse.Namespace) -> int | None:
    """The ``--max-memory`` option in bytes (``None`` if not given)."""
    from ..inputs.budget import parse_size

    return None if args.max_memory is None else parse_size(args.max_memory, key="--max-memory",
                                                             source="command line")


def check_outputs(out: str | None = None, *files: str | None) -> None:
    """Refuse, before a run, an output directory or file that cannot be written."""
    from ..errors import raise_problems
    from ..inputs.options import check_output_path

    problems = check_output_path(out, key="--out") if out is not None else []
    for f in files:
        if f is not None:
            problems += check_output_path(f, key="--plot", directory=False)
    raise_problems(problems)


def run_and_write(config_path: str, out: str, overrides: list[str], plot: str | None = None, *,
                  memory_limit: int | None = None) -> dict:
    """Load, validate, simulate and write one record; returns the summary written.

    ``memory_limit`` [bytes] refuses a record estimated to need more (``--max-memory``).

    With a ``[fatigue]`` section the record's fatigue per component is written to
    ``OUT/fatigue.json`` and returned under the summary's ``fatigue`` key (not stored
    in ``summary.json``).
    """
    from .. import __version__; from ..inputs import config
    from ..output import write_json, write_run
    from ..sim.simulation import summarize

    check_outputs(out, plot)
    cfg = config.load(config_path, overrides)
    if memory_limit is not None:
        config.check_inputs(cfg.spec, max_memory=memory_limit, schema=False)
    ds = config.run(cfg)
    summary = {**summarize(ds), "moorfat_version": __version__, "config_file": str(config_path), "inputs": cfg.data,
               "device_resolved": cfg.point.device_dict()}
    ds.attrs["inputs"] = json.dumps(cfg.data)
    write_run(out, ds, summary)
    if cfg.fatigue:
        fatigue = record_fatigue(ds, cfg)
        write_json(f"{out}/fatigue.json", fatigue)
        summary = {**summary, "fatigue": fatigue}
    if plot:
        from ..report.plots import plot_record, save_figure
        from .main import use_file_backend

        use_file_backend()
        save_figure(plot_record(ds), plot)
    return summary


def record_fatigue(ds, cfg) -> dict:
    """Fatigue of one record for the components of a configuration's ``[fatigue]``.

    Returns
    -------
    dict
        ``record_start_s``, ``duration_s`` [s] and ``components``: per component name
        ``n_cycles``, ``damage_per_record``, ``damage_per_year`` (if the record persisted
        all year), ``del_N`` [N], ``del_m``, ``del_n_ref``, ``damage_narrow_band``,
        ``damage_dirlik`` (``None`` where not defined), ``curve``, ``signal``,
        ``diameter_m``, ``grade``, ``mbs_N``.
    """
    from ..fatigue.damage import assess_run, result_fields

    opts = cfg.fatigue_options
    df = assess_run(ds, cfg.fatigue, n_ref=opts["n_ref"], m=opts["del_m"])
    comps = {}
    for comp, _ in cfg.fatigue:
        row = df.loc[comp.name]
        comps[comp.name] = {
            **result_fields(row),
            "curve": comp.curve.name,
            "signal": str(row["signal"]),
            "diameter_m": comp.diameter,
            "grade": comp.grade,
            "mbs_N": comp.mbs,
        }
    return {"record_start_s": float(df["record_start_s"].iloc[0]), "duration_s": float(df["duration_s"].iloc[0]),
            "components": comps}


def run(args: argparse.Namespace) -> int:
    """Run ``moorfat simulate``; returns the exit status."""
    summary = run_and_write(args.config, args.out, args.set, args.plot, memory_limit=max_memory(args))
    print(format_summary(summary))
    if "fatigue" in summary:
        print(format_fatigue(summary["fatigue"]))
    files = "timeseries.nc, summary.json" + (" and fatigue.json" if "fatigue" in summary else "")
    print(f"wrote {args.out}/{files}")
    return 0


def format_fatigue(fatigue: dict) -> str:
    """Human-readable table of :func:`record_fatigue`'s result, one line per component."""
    lines = [f"  fatigue, rainflow over {fatigue['duration_s']:.0f} s from t = {fatigue['record_start_s']:.0f} s:",
             f"  {'component':<14} {'curve':<22} {'signal':<17} {'cycles':>8} {'damage/rec':>11} {'damage/yr':>10} "
             f"{'DEL [kN]':>9}"]
    for name, c in fatigue["components"].items():
        lines.append(f"  {name:<14} {c['curve']:<22} {c['signal']:<17} {c['n_cycles']:8.1f} "
                     f"{c['damage_per_record']:11.3e} {c['damage_per_year']:10.3e} {c['del_N'] / 1e3:9.1f}")
    lines.append("  (damage/yr: if this sea state lasted all year; DEL: range at 1 Hz unless fatigue.n_ref is set)")
    return "\n".join(lines)


def format_summary(summary: dict) -> str:
    """Human-readable lines of the main summary values."""
    rows = [
        ("mean PTO power", summary["mean_power_W"] / 1e3, "kW"),
        ("max tension", summary["max_tension_N"] / 1e3, "kN"),
        ("min tension", summary["min_tension_N"] / 1e3, "kN"),
        ("std tension", summary["std_tension_N"] / 1e3, "kN"),
        ("slack fraction", summary["slack_fraction"] * 100, "%"),
    ]
    lines = [f"  {name:<16} {value:12.2f} {unit}" for name, value, unit in rows]
    lines += [f"  warning: {text}" for text in summary.get("warnings", [])]
    return "\n".join(lines)
