"""Performance benchmark of the simulator core, the batch API and the BEM (issue 6).

:func:`run_benchmark` measures, in one process and one run, the figures the project's
speed targets are stated in (:data:`TARGETS`); ``moorfat bench`` prints them, writes them
as JSON and regenerates ``reports/benchmarks.md`` (:func:`moorfat.bench.report.write_report`).

Speeds are ratios measured side by side on this machine: simulated seconds per wall
second, and the wall-time ratio of the plain-Python reference integrator kept here
(:func:`uncompiled_integrator`: the compiled loop's own source run by the interpreter) to
the compiled one on the same record.

The benchmark record is the bundled ``sphere-irregular.toml`` example (half-immersed 7.5 m
sphere, 60 m depth, JONSWAP Hs 2 m Tp 8 s, 30 minutes, ``dt = 0.1`` s, no end stops): one
record is :func:`moorfat.studies.pool.run_record` (wave synthesis, RK4 loop, output assembly and
summary), timed after a JIT warm-up, in this single-threaded process (one core). The
end-stop figures time the bundled ``cylinder-endstops.toml`` record the same way, with its
buffer stops and with the study's damper law (:func:`damper_spec`); the step-convergence
check (:func:`step_convergence`) runs that record at dt 0.1, 0.05 and 0.025 s and reports
its tether damage and peak tension, so a change that lets the snatch peaks depend on the
step shows as a miss.
"""

from __future__ import annotations

import json
import logging
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..studies.pool import default_workers, hydro_for_spec, run_record, simulate_batch
from .kernel import (  # noqa: F401 (re-exported)
    integrator_share,
    kernel_fraction,
    reference_record,
    timed_calls as _timed,
    uncompiled_integrator,
)
from .machine import cpu_counters, machine_info, other_cpu_share  # noqa: F401 (re-exported)
from .records import (  # noqa: F401 (re-exported: the timed records live in moorfat.bench.records)
    BATCH_DAMPINGS,
    CONVERGENCE_STEPS,
    ENDSTOP_EXAMPLE,
    QUICK_HYDRODYNAMICS,
    batch_records,
    benchmark_spec,
    damper_spec,
    endstop_spec,
    many_records,
    sea_states,
    step_convergence,
)

logger = logging.getLogger(__name__)

#: Target per figure: (comparison, value) with comparison ">=", "<=" or "in" (a range).
TARGETS: dict[str, tuple[str, Any]] = {
    "sim_realtime_factor": (">=", 20000.0),
    "sim_realtime_factor_endstops": (">=", 10000.0),
    "sim_realtime_factor_damper": (">=", 10000.0),
    "endstop_damage_step_change": ("<=", 0.02),
    "reference_ratio": (">=", 10.0),
    "record_kernel_fraction": (">=", 0.85),
    "batch_records_per_second": (">=", 15.0),
    "peak_rss_MB": ("<=", 2048.0),
    "exponent_record_length": ("in", (0.9, 1.15)),
    "exponent_n_records": ("in", (0.9, 1.15)),
    "campaign1_seconds": ("<=", 60.0),
    "campaign2_seconds": ("<=", 120.0),
    "study_rerun_seconds": ("<=", 3.0),
    "optimise_40_trials_seconds": ("<=", 300.0),
}

#: Figures with their units and a one-line meaning (order of the report).
FIGURES: dict[str, tuple[str, str]] = {
    "sim_realtime_factor": ("-", "simulated s per wall s, sphere, 30 min, Hs 2 m, no end stops, one core"),
    "sim_realtime_factor_endstops": ("-", "the same for the chamfered cylinder with end stops engaged"),
    "sim_realtime_factor_damper": ("-", "the same cylinder record with the study's damper end stops (located crossings)"),
    "endstop_damage_step_change": ("-", "relative change of the end-stop record's tether damage, dt 0.1 s against 0.025 s"),
    "moordyn_realtime_factor": ("-", "simulated s per wall s of the end-stop record with a MoorDyn chain tether "
                                     "(15 min, 20 segments, 10 t translator), one core; needs moorfat[moordyn]"),
    "moordyn_slowdown": ("-", "wall time of that MoorDyn-coupled record / the same record with moorfat's spring line"),
    "reference_ratio": ("-", "wall time of the plain-Python reference integrator / compiled, same record"),
    "record_kernel_fraction": ("-", "the compiled RK4 call (integrator.integrate) / the study's worker record "
                                    "(evaluate_record without the dataset, the example's rainflow fatigue included, "
                                    "the store row: moorfat.bench.kernel.study_worker), benchmark record, timed in the "
                                    "same calls"),
    "record_kernel_fraction_no_fatigue": ("-", "the same without the fatigue reducer (the record, its summary and row)"),
    "batch_records_per_second": ("1/s", "48 records of 30 min (24 sea states x 2 dampings), all cores"),
    "bem_seconds_per_frequency": ("s", "capytaine solve of the default sphere mesh, per frequency"),
    "bem_cache_hit_seconds": ("s", "the same call again, served from the disk cache"),
    "bem_engine_speedup": ("-", "capytaine's stock engine and batch API / moorfat's engine, same mesh and grid, side by side"),
    "peak_rss_MB": ("MB", "200-record batch: caller + all workers (upper bound)"),
    "exponent_record_length": ("-", "d log(wall) / d log(record length), 600-1800-3600 s"),
    "exponent_n_records": ("-", "d log(wall) / d log(number of records) of a batch"),
    "campaign1_seconds": ("s", "case-study-1.toml end to end, cold BEM cache (6 geometries, 1440 x 30 min), all cores"),
    "campaign2_seconds": ("s", "case-study-2.toml end to end, cold BEM cache (47 x 30 x 3 tides of 15 min, 100 mm "
                               "chain line, progressive stops, steps 0-2, extremes, verdict), all cores; the line "
                               "sized by the scaling of its loads (--set sizing.resimulate=false: the sizing "
                               "iteration's re-simulations are not in the campaign)"),
    "study_rerun_seconds": ("s", "moorfat demo again on its finished output (every record stored, nothing changed), "
                                 "fresh process, report included"),
    "optimise_40_trials_seconds": ("s", "moorfat optimise demo-optimise.toml: 40 trials of the demo's variables "
                                        "(6 sea states, 10-minute records), 2 workers, warm BEM cache, no report"),
}

#: Sizes of the full run and of the ``--quick`` smoke run.
SIZES: dict[str, dict[str, Any]] = {
    "full": {
        "duration": 1800.0, "repeats": 7, "reference_duration": 1800.0, "convolution_duration": 1800.0,
        "batch_sea_states": 24, "batch_duration": 1800.0, "rss_records": 200, "rss_duration": 1800.0,
        "lengths": (600.0, 1800.0, 3600.0), "length_repeats": 5, "counts": (50, 100, 200),
        "count_duration": 1800.0, "bem_n_omega": None, "bem_panel_size": None, "moordyn_duration": 900.0,
    },
    "quick": {
        "duration": 1800.0, "repeats": 3, "reference_duration": 120.0, "convolution_duration": 60.0,
        "batch_sea_states": 4, "batch_duration": 120.0, "rss_records": 16, "rss_duration": 120.0,
        "lengths": (150.0, 300.0, 600.0), "length_repeats": 3, "counts": (8, 16, 32),
        "count_duration": 60.0, "bem_n_omega": 4, "bem_panel_size": 2.0, "moordyn_duration": 60.0,
    },
}

def _example_fatigue() -> tuple:
    """The fatigue components of the bundled ``sphere-irregular.toml`` (a study's reducers)."""
    from ..datafiles import examples_folder
    from ..inputs.config import load as _load_config

    return _load_config(examples_folder() / "sphere-irregular.toml").fatigue


# ===================================================================== timing helpers
def loglog_slope(x: list[float], y: list[float]) -> float:
    """Least-squares slope of ``log y`` against ``log x`` [-]."""
    return float(np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)[0])


def _rel_diff(a: dict, b: dict, keys: tuple[str, ...] = ("mean_power_W", "max_tension_N", "std_tension_N")) -> float:
    return max(abs(a[k] - b[k]) / max(abs(b[k]), 1e-30) for k in keys)


# ===================================================================== pieces
def measure_bem(*, n_omega: int | None = None, panel_size: float | None = None) -> dict:
    """Time an uncached BEM solve of the sphere and a cache hit, in a temporary cache.

    Parameters
    ----------
    n_omega : int, optional
        Frequencies (default: the benchmark record's grid, 59 from 0.1 to 3.0 rad/s).
    panel_size : float, optional
        Panel size [m] (default: the default mesh, :func:`moorfat.hydro.mesh.default_panel_size`).

    Returns
    -------
    dict
        ``bem_seconds_per_frequency``, ``bem_cache_hit_seconds`` [s], ``bem_solve_seconds``
        [s], ``bem_n_omega``, ``bem_n_panels``, ``bem_n_lid_panels``, ``bem_engine_speedup``
        [-] (capytaine's stock engine and ``fill_dataset`` against
        :mod:`moorfat.hydro.engine` on the same mesh and frequencies, best of two each,
        alternated), ``bem_stock_seconds``, ``bem_engine_seconds`` [s].
    """
    from ..hydro.engine import reference_solve
    from ..hydro.bem import build_mesh, run_bem, solve_bem

    spec = benchmark_spec()
    h = spec.hydro_section
    w = np.linspace(h["omega_min"], h["omega_max"], int(n_omega or h["n_omega"]))
    point = spec.operating_point
    dev = point.device
    kw = {"immersion": point.immersion, "water_depth": point.water_depth, "rho": point.rho, "g": point.g,
          "lid": bool(h.get("lid", True)), "panel_size": panel_size}
    with tempfile.TemporaryDirectory(prefix="moorfat-bench-bem-") as tmp:
        solve_bem(dev.floater, omega=w[:1], cache_dir=tmp, use_cache=False, **kw)  # solver set-up, imports
        t_solve, ds = _timed(lambda: solve_bem(dev.floater, omega=w, cache_dir=tmp, **kw))
        t_hit, _ = _timed(lambda: solve_bem(dev.floater, omega=w, cache_dir=tmp, **kw), repeats=3)
    mesh = build_mesh(dev.floater, immersion=kw["immersion"], panel_size=panel_size, lid=kw["lid"],
                      omega_max=float(w[-1]), water_depth=point.water_depth, g=point.g)
    env = {"water_depth": kw["water_depth"], "rho": kw["rho"], "g": kw["g"]}
    t_stock, t_engine = [], []
    for _ in range(2):
        t_engine += _timed(lambda: run_bem(mesh, omega=w, **env))[0]
        t_stock += _timed(lambda: reference_solve(mesh.floating_body(), w, **env))[0]
    return {
        "bem_engine_speedup": min(t_stock) / min(t_engine),
        "bem_stock_seconds": min(t_stock),
        "bem_engine_seconds": min(t_engine),
        "bem_seconds_per_frequency": t_solve[0] / len(w),
        "bem_cache_hit_seconds": statistics.median(t_hit),
        "bem_solve_seconds": t_solve[0],
        "bem_n_omega": len(w),
        "bem_n_panels": int(ds.attrs.get("n_panels", 0)),
        "bem_n_lid_panels": int(ds.attrs.get("n_lid_panels", 0)),
    }


def _rss_probe(n_records: int, duration: float, hydrodynamics: dict | None) -> dict:
    """Run one batch in this (fresh) process and report its memory figures [MB]."""
    import resource

    base = benchmark_spec(duration, hydrodynamics=hydrodynamics)
    hydro_for_spec(base)
    res = simulate_batch(many_records(base, n_records, duration))
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    return {
        "peak_rss_MB": res.peak_rss_MB,
        "parent_rss_MB": res.parent_rss_MB,
        "worker_rss_MB": res.worker_rss_MB,
        "children_maxrss_MB": children,
        "n_workers": res.n_workers,
        "n_failed": res.n_failed,
        "wall_seconds": res.wall_seconds,
    }


def measure_rss(n_records: int, duration: float, hydrodynamics: dict | None = None) -> dict:
    """Peak memory of an ``n_records`` batch run in a fresh Python process.

    Returns
    -------
    dict
        ``peak_rss_MB`` (caller + sum of workers, an upper bound), ``parent_rss_MB``,
        ``worker_rss_MB`` (largest worker), ``children_maxrss_MB`` (``RUSAGE_CHILDREN``).
    """
    code = (
        "import json, sys; from moorfat.bench.benchmark import _rss_probe; "
        f"print('RSS-JSON ' + json.dumps(_rss_probe({int(n_records)}, {float(duration)!r}, "
        f"json.loads({json.dumps(json.dumps(hydrodynamics))}))))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=1800)
    for line in proc.stdout.splitlines():
        if line.startswith("RSS-JSON "):
            return json.loads(line[len("RSS-JSON "):])
    raise RuntimeError(f"memory probe failed (exit {proc.returncode}): {proc.stderr.strip()[-2000:]}")


# ===================================================================== the benchmark
def run_benchmark(*, quick: bool = False, progress: Callable[[str], None] | None = None) -> dict:
    """Measure every figure of :data:`FIGURES` in this process.

    Parameters
    ----------
    quick : bool
        Smoke run with small sizes (:data:`SIZES` ``["quick"]``, under a minute; the BEM
        uses a coarse mesh and four frequencies); figures are then not comparable with
        the targets.
    progress : callable, optional
        Called with a short text before each stage.

    Returns
    -------
    dict
        The figures at the top level (``None`` where not measurable), plus ``targets``,
        ``checks`` (figure -> ``"pass"``, ``"miss"`` or ``"n/a"``), ``details`` (sample
        times and side figures), ``machine`` (:func:`machine_info`), ``mode`` and
        ``elapsed_seconds``.
    """
    say = progress or (lambda text: logger.info("%s", text))
    size = SIZES["quick" if quick else "full"]
    t_begin = time.perf_counter()
    counters = cpu_counters()
    machine = machine_info()
    hydro_kw = QUICK_HYDRODYNAMICS if quick else None
    details: dict[str, Any] = {}
    fig: dict[str, Any] = {}
    medians: dict[str, Any] = {}

    say("hydrodynamic model of the sphere (BEM disk cache)")
    spec = benchmark_spec(size["duration"], hydrodynamics=hydro_kw)
    t_h, hydro = _timed(lambda: hydro_for_spec(spec))
    details["hydro_model_seconds"] = t_h[0]

    say("JIT warm-up and one-core record timing")
    run_record(spec.with_settings(duration=10.0), hydro)
    times, ds = _timed(lambda: run_record(spec, hydro), repeats=size["repeats"])
    compiled_summary = json.loads(ds.attrs["summary"])
    fig["sim_realtime_factor"] = spec.settings.duration / min(times)
    medians["sim_realtime_factor"] = spec.settings.duration / statistics.median(times)
    details["sim_seconds"] = times
    details["sim_record_s"] = spec.settings.duration
    share = integrator_share(spec, hydro, repeats=size["repeats"])
    details.update({k: share[k] for k in ("record_seconds", "integrate_seconds", "integrate_share")})
    say("the bare kernel against the study's worker record (fatigue included) and without the fatigue reducer")
    for key, s in (("record_kernel_fraction", spec.with_fatigue(_example_fatigue())),
                   ("record_kernel_fraction_no_fatigue", spec)):
        fraction = kernel_fraction(s, hydro, repeats=size["repeats"])
        fig[key] = fraction.pop("record_kernel_fraction")
        medians[key] = fraction.pop("record_kernel_fraction_median", None)
        details["kernel_fraction" if key == "record_kernel_fraction" else "kernel_fraction_no_fatigue"] = fraction
    details["state_space_order"] = [ss.order for ss in hydro.state_space]
    end_spec = endstop_spec(size["duration"], hydrodynamics=hydro_kw)
    if end_spec is None:
        fig["sim_realtime_factor_endstops"] = None
        details["sim_realtime_factor_endstops_note"] = (
            f"end stops not implemented yet (snatch issue): no bundled example {ENDSTOP_EXAMPLE}")
    else:
        say("end-stop record (chamfered cylinder)")
        end_hydro = hydro_for_spec(end_spec)
        run_record(end_spec.with_settings(duration=10.0), end_hydro)
        t_end, ds_end = _timed(lambda: run_record(end_spec, end_hydro), repeats=size["repeats"])
        end_summary = json.loads(ds_end.attrs["summary"])
        details["endstop_summary"] = {k: end_summary.get(k) for k in (
            "end_stop_law", "end_stop_hits_upper", "end_stop_hits_lower", "slack_events", "end_stop_engaged_fraction",
            "max_tension_N")}
        fig["sim_realtime_factor_endstops"] = end_spec.settings.duration / min(t_end)
        medians["sim_realtime_factor_endstops"] = end_spec.settings.duration / statistics.median(t_end)
        details["endstop_seconds"] = t_end
        details["sim_realtime_factor_endstops_note"] = f"bundled example {ENDSTOP_EXAMPLE}"

        say("damper end-stop record (chamfered cylinder, the study's damper law)")
        damp_spec = damper_spec(size["duration"], hydrodynamics=hydro_kw)
        run_record(damp_spec.with_settings(duration=10.0), end_hydro)
        t_damp, ds_damp = _timed(lambda: run_record(damp_spec, end_hydro), repeats=size["repeats"])
        damp_summary = json.loads(ds_damp.attrs["summary"])
        details["damper_summary"] = {k: damp_summary.get(k) for k in (
            "end_stop_hits_upper", "end_stop_hits_lower", "slack_events", "end_stop_engaged_fraction",
            "max_tension_N", "mean_power_W")}
        w_exc = damp_summary["excitation_work_J"]
        details["damper_energy_balance"] = ((damp_summary["pto_energy_J"] + damp_summary["stop_and_lock_dissipation_J"]
                                             + damp_summary["radiated_energy_J"]) / w_exc) if w_exc else None
        fig["sim_realtime_factor_damper"] = damp_spec.settings.duration / min(t_damp)
        medians["sim_realtime_factor_damper"] = damp_spec.settings.duration / statistics.median(t_damp)
        details["damper_seconds"] = t_damp

        say("step convergence of the end-stop record (dt 0.1, 0.05, 0.025 s)")
        conv = step_convergence(size["duration"], hydrodynamics=hydro_kw)
        if conv is not None:
            details["step_convergence"] = conv
            fig["endstop_damage_step_change"] = conv["damage_change"][0]

        say("the end-stop record with a MoorDyn chain tether against the spring line")
        from .moordyn import measure_moordyn

        md_figures, details["moordyn"] = measure_moordyn(end_spec, end_hydro, duration=size["moordyn_duration"])
        fig.update(md_figures)

    say("plain-Python reference integrator on the same record")
    ref_spec = spec.with_settings(duration=size["reference_duration"])
    t_ref, ds_ref = _timed(lambda: reference_record(ref_spec, hydro))
    t_cmp, ds_cmp = _timed(lambda: run_record(ref_spec, hydro), repeats=size["repeats"])
    fig["reference_ratio"] = t_ref[0] / min(t_cmp)
    medians["reference_ratio"] = t_ref[0] / statistics.median(t_cmp)
    details["reference_record_s"] = ref_spec.settings.duration
    details["reference_seconds"] = t_ref[0]
    details["reference_compiled_seconds"] = t_cmp
    details["reference_max_rel_diff"] = _rel_diff(json.loads(ds_ref.attrs["summary"]), json.loads(ds_cmp.attrs["summary"]))
    details["reference_bit_identical"] = bool(all(np.array_equal(ds_ref[k].values, ds_cmp[k].values)
                                                  for k in ds_cmp.data_vars))
    conv_spec = spec.with_settings(duration=size["convolution_duration"])
    t_conv, ds_conv = _timed(lambda: reference_record(conv_spec, hydro, method="convolution"))
    t_cc, ds_cc = _timed(lambda: run_record(conv_spec, hydro), repeats=size["repeats"])
    details["convolution_record_s"] = conv_spec.settings.duration
    details["convolution_seconds"] = t_conv[0]
    details["convolution_ratio"] = t_conv[0] / min(t_cc)
    details["convolution_max_rel_diff"] = _rel_diff(json.loads(ds_conv.attrs["summary"]),
                                                    json.loads(ds_cc.attrs["summary"]))

    n_workers = default_workers()
    details["n_workers"] = n_workers
    say(f"batch of {2 * size['batch_sea_states']} records on {n_workers} workers")
    recs = batch_records(spec, size["batch_sea_states"], size["batch_duration"])
    simulate_batch(recs[: 2 * n_workers], n_workers=n_workers)  # page in the pool machinery
    t_b, res = _timed(lambda: simulate_batch(recs, n_workers=n_workers), repeats=3)
    fig["batch_records_per_second"] = len(recs) / min(t_b)
    medians["batch_records_per_second"] = len(recs) / statistics.median(t_b)
    details["batch_seconds"] = t_b
    details["batch_failed"] = res.n_failed
    per_record = res.summaries["wall_seconds"]
    details["batch_record_seconds_median"] = float(per_record.median())
    one_core = min(times) * size["batch_duration"] / spec.settings.duration
    details["batch_worker_slowdown"] = float(per_record.median()) / one_core
    details["batch_parallel_efficiency"] = len(recs) * one_core / (n_workers * min(t_b))
    say("the same batch with rainflow fatigue reduced in the workers")
    recs_f = [r.with_fatigue(_example_fatigue()) for r in recs]
    t_f, res_f = _timed(lambda: simulate_batch(recs_f, n_workers=n_workers), repeats=3)
    details["batch_fatigue_seconds"] = t_f
    details["batch_fatigue_failed"] = res_f.n_failed
    details["batch_fatigue_records_per_second"] = len(recs_f) / min(t_f)
    details["fatigue_overhead"] = min(t_f) / min(t_b)
    from ..hydro import library

    library.clear()
    t_cold, _ = _timed(lambda: simulate_batch(recs, n_workers=n_workers))
    details["batch_records_per_second_cold"] = len(recs) / t_cold[0]
    hydro = hydro_for_spec(spec)

    say("BEM timing (temporary cache)")
    bem = measure_bem(n_omega=size["bem_n_omega"], panel_size=size["bem_panel_size"])
    fig["bem_seconds_per_frequency"] = bem.pop("bem_seconds_per_frequency")
    fig["bem_cache_hit_seconds"] = bem.pop("bem_cache_hit_seconds")
    fig["bem_engine_speedup"] = bem.pop("bem_engine_speedup")
    details.update(bem)

    say("scaling with record length (one core)")
    walls, meds = [], []
    for length in size["lengths"]:
        s = spec.with_settings(duration=length)
        t_l, _ = _timed(lambda: run_record(s, hydro), repeats=size["length_repeats"])
        walls.append(min(t_l))
        meds.append(statistics.median(t_l))
    fig["exponent_record_length"] = loglog_slope(list(size["lengths"]), walls)
    medians["exponent_record_length"] = loglog_slope(list(size["lengths"]), meds)
    details["record_length_s"] = list(size["lengths"])
    details["record_length_wall_s"] = walls
    slope, icpt = np.polyfit(size["lengths"], walls, 1)
    details["record_fixed_seconds"] = float(icpt)
    details["record_seconds_per_simulated_second"] = float(slope)

    say("scaling with number of records (batch, all cores)")
    walls, meds = [], []
    for count in size["counts"]:
        r = many_records(spec, count, size["count_duration"])
        t_n, _ = _timed(lambda: simulate_batch(r, n_workers=n_workers), repeats=3)
        walls.append(min(t_n))
        meds.append(statistics.median(t_n))
    fig["exponent_n_records"] = loglog_slope(list(size["counts"]), walls)
    medians["exponent_n_records"] = loglog_slope(list(size["counts"]), meds)
    details["n_records"] = list(size["counts"])
    details["n_records_wall_s"] = walls
    slope, icpt = np.polyfit(size["counts"], walls, 1)
    details["batch_fixed_seconds"] = float(icpt)
    details["batch_seconds_per_record"] = float(slope)

    say(f"peak memory of a {size['rss_records']}-record batch (fresh process)")
    rss = measure_rss(size["rss_records"], size["rss_duration"], hydro_kw)
    fig["peak_rss_MB"] = rss["peak_rss_MB"]
    details["rss"] = rss
    small = max(2, size["rss_records"] // 8)
    details["rss_small"] = {"n_records": small, **measure_rss(small, size["rss_duration"], hydro_kw)}
    details["rss_records"] = size["rss_records"]
    details["compiled_summary"] = compiled_summary

    if not quick:  # the bundled campaigns end to end (minutes; --quick skips them)
        from .campaigns import measure_campaigns

        campaigns, campaign_details = measure_campaigns(say=say)
        fig.update(campaigns)
        medians.update(campaigns)
        details["campaigns"] = campaign_details
        import importlib.util

        if importlib.util.find_spec("optuna") is not None:  # moorfat[optimise]; without it the figure is n/a
            from .campaigns import measure_optimise

            say("the 40-trial demo optimisation (demo-optimise.toml, 2 workers, warm BEM cache)")
            opt = measure_optimise(workers=2)
            fig["optimise_40_trials_seconds"] = medians["optimise_40_trials_seconds"] = opt["wall_seconds"]
            details["optimise"] = opt

    from .campaigns import measure_rerun

    say("the demo and its rerun on the finished output (fresh processes)" + (" (reduced)" if quick else ""))
    rerun = measure_rerun(quick=quick)
    fig["study_rerun_seconds"] = medians["study_rerun_seconds"] = rerun["rerun_seconds"]
    details["study_rerun"] = rerun

    machine["other_cpu_share"] = other_cpu_share(counters)
    try:
        machine["load_average_end"] = [round(v, 2) for v in os.getloadavg()]
    except OSError:  # pragma: no cover
        pass
    ordered = {k: fig.get(k) for k in FIGURES}
    return {
        **ordered,
        "mode": "quick" if quick else "full",
        "targets": {k: list(v) if isinstance(v, tuple) else v for k, v in TARGETS.items()},
        "checks": check_targets(ordered),
        "medians": medians,
        "details": details,
        "machine": machine,
        "elapsed_seconds": time.perf_counter() - t_begin,
    }


def check_targets(figures: dict) -> dict[str, str]:
    """``"pass"``, ``"miss"`` or ``"n/a"`` (not measured) per target of :data:`TARGETS`."""
    out = {}
    for key, (op, target) in TARGETS.items():
        value = figures.get(key)
        if value is None or (isinstance(value, float) and not math.isfinite(value)):
            out[key] = "n/a"
        elif op == ">=":
            out[key] = "pass" if value >= target else "miss"
        elif op == "<=":
            out[key] = "pass" if value <= target else "miss"
        else:
            out[key] = "pass" if target[0] <= value <= target[1] else "miss"
    return out
