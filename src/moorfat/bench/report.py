"""``reports/benchmarks.md``: the text of a :func:`moorfat.bench.benchmark.run_benchmark` result.

The figures table, the misses with what limits each (from the measured details), the
details of every figure and the raw JSON; :func:`write_report` writes it.
"""

from __future__ import annotations

import json
import os
import statistics
from pathlib import Path
from typing import Any

from ..output import atomic_write
from .benchmark import ENDSTOP_EXAMPLE, FIGURES, TARGETS

__all__ = ["format_table", "render_report", "write_report"]


def _fmt(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, float):
        if value == 0 or 1e-3 <= abs(value) < 1e6:
            return f"{value:,.4g}" if abs(value) < 1000 else f"{value:,.0f}"
        return f"{value:.3g}"
    return str(value)


def _target_text(key: str) -> str:
    if key not in TARGETS:
        return "-"
    op, target = TARGETS[key]
    if op == "in":
        return f"{target[0]} - {target[1]}"
    return f"{op} {_fmt(float(target))}"


def _margin(key: str, value: Any) -> str:
    if key not in TARGETS or value is None:
        return ""
    op, target = TARGETS[key]
    if op == ">=":
        return f"{value / target:.2f} x target"
    if op == "<=":
        return f"{value / target * 100:.0f} % of limit"
    return ""


def format_table(result: dict) -> str:
    """Markdown table of the figures (best of the repeats), their medians, targets and pass/miss."""
    rows = ["| figure | value | median | units | target | status | margin |", "|---|---:|---:|---|---|---|---|"]
    checks = result.get("checks", {})
    medians = result.get("medians", {})
    for key, (units, _) in FIGURES.items():
        value = result.get(key)
        med = _fmt(medians[key]) if key in medians else ""
        rows.append(f"| `{key}` | {_fmt(value)} | {med} | {units} | {_target_text(key)} | {checks.get(key, '-')} | "
                    f"{_margin(key, value)} |")
    return "\n".join(rows)


def _miss_reason(key: str, result: dict) -> str:
    """One sentence on what limits a missed figure, from the measured details."""
    d, m = result["details"], result["machine"]
    op, target = TARGETS[key]
    value = result.get(key)
    by = (f"{(1 - value / target) * 100:.0f} % below the target" if op == ">=" else
          f"{(value / target - 1) * 100:.0f} % above the limit" if op == "<=" else
          f"outside {target[0]}-{target[1]}")
    share = m.get("other_cpu_share")
    busy = f"; other processes used {share * 100:.0f} % of the machine during the run" if share else ""
    if key == "endstop_damage_step_change":
        conv = d.get("step_convergence", {})
        why = ("damage " + " / ".join(f"{x:.4g}" for x in conv.get("damage", [])) + " at dt "
               + " / ".join(f"{x:g}" for x in conv.get("dt", [])) + " s: the count misses snatch peaks")
    elif key in ("sim_realtime_factor", "sim_realtime_factor_endstops", "sim_realtime_factor_damper", "reference_ratio"):
        why = (f"the compiled RK4 loop is {d['integrate_share'] * 100:.0f} % of a record"
               if d.get("integrate_share") else "see the profile in the details")
    elif key == "record_kernel_fraction" and d.get("kernel_fraction"):
        k = d["kernel_fraction"]
        why = (f"the worker's record took {k['worker_record_seconds'] * 1e3:.1f} ms, the kernel "
               f"{k['kernel_seconds'] * 1e3:.1f} ms of it; the rest, {k['worker_rest_seconds'] * 1e3:.1f} ms, is the "
               "wave synthesis and forcing, the record's arrays and summary, the reducers and the row")
    elif key == "batch_records_per_second":
        why = (f"records ran {d['batch_worker_slowdown']:.2f} x slower in the workers than alone, parallel "
               f"efficiency {d['batch_parallel_efficiency']:.2f}")
    elif key == "exponent_record_length":
        why = (f"a fixed cost of {d['record_fixed_seconds'] * 1e3:.2f} ms per record (wave synthesis set-up, "
               f"parameters, output dataset) beside {d['record_seconds_per_simulated_second'] * 1e6:.1f} us per "
               "simulated second; the loop itself scales linearly")
    elif key == "exponent_n_records":
        why = (f"linear fit {d['batch_fixed_seconds']:.2f} s per call + {d['batch_seconds_per_record'] * 1e3:.1f} ms "
               "per record")
    elif key == "study_rerun_seconds" and d.get("study_rerun"):
        r = d["study_rerun"]
        why = (f"a fresh process importing what the rerun imports takes {r['imports_seconds']:.2f} s of it; the "
               f"first run took {r['first_seconds']:.1f} s" + ("" if r["reused"] else "; the rerun rewrote its "
                                                               "tables or report (not reused)"))
    elif key == "optimise_40_trials_seconds" and d.get("optimise"):
        o = d["optimise"]
        why = (f"{o['n_trials']} trials, {o['n_records']} records computed, {o['n_reused']} reused, "
               f"{o['workers']} workers")
    elif key in d.get("campaigns", {}):
        c = d["campaigns"][key]
        why = (f"BEM {c['bem_seconds']:.1f} s (records running beside it), the remaining records "
               f"{c['records_seconds']:.1f} s ({c['records_per_second']:.1f} records per second over both), the rest "
               f"{c['rest_seconds']:.1f} s")
    else:
        why = "see the details"
    return f"{_fmt(value)}, {by}: {why}{busy}."


def _campaign_lines(d: dict) -> list[str]:
    if not d.get("campaigns"):
        return ["- campaigns: not run (quick mode)."]
    from .campaigns import campaign_lines

    return campaign_lines(d["campaigns"])


def _moordyn_lines(d: dict) -> list[str]:
    from .moordyn import moordyn_lines

    return moordyn_lines(d)


def _rerun_lines(d: dict) -> list[str]:
    from .campaigns import optimise_lines, rerun_lines

    return [*rerun_lines(d.get("study_rerun")), *optimise_lines(d.get("optimise"))]


def render_report(result: dict) -> str:
    """The text of ``reports/benchmarks.md`` for a benchmark result."""
    m, d = result["machine"], result["details"]
    quick = result["mode"] == "quick"
    sim = d["sim_seconds"]
    lines = [
        "# moorfat benchmarks",
        "",
        "Generated by `moorfat bench --write-report` (issue 6); regenerate, do not edit by hand.",
        "",
        f"- mode: **{result['mode']}**" + (" (smoke run: sizes too small to judge the targets)" if quick else ""),
        f"- date: {m['date_utc']}",
        f"- commit: `{m.get('git_commit')}`",
        f"- machine: {m['cpu_model']}, {m['cores']} cores ({m['cores_available']} available), {m['platform']}",
        f"- software: Python {m['python']}, numpy {m['numpy']}, numba {m['numba']}, moorfat {m['moorfat']}",
        f"- load average (1, 5, 15 min) at start / end: {m.get('load_average_start')} / {m.get('load_average_end')}; "
        "the machine is shared, so other jobs can slow any figure down",
        "- CPU used by other processes during the run: "
        + (f"{m['other_cpu_share'] * 100:.0f} % of the machine" if m.get("other_cpu_share") is not None else "unknown"),
        f"- benchmark wall time: {result['elapsed_seconds']:.0f} s",
        "",
        "## Figures",
        "",
        "`value` is the best of the repeated timings (the `timeit` convention: the run least disturbed "
        "by other jobs), `median` the median of the same runs; both are measured side by side in one run.",
        "",
        format_table(result),
        "",
    ]
    lines += [f"- `{k}`: {text}" for k, (_, text) in FIGURES.items()]
    misses = [k for k, v in result.get("checks", {}).items() if v == "miss"]
    if misses:
        lines += ["", "## Misses", ""] + [f"- `{k}`: {_miss_reason(k, result)}" for k in misses]
    lines += [
        "",
        "## Details",
        "",
        "- benchmark record: bundled `sphere-irregular.toml` (half-immersed 7.5 m sphere, 60 m depth, "
        "JONSWAP Hs 2 m Tp 8 s, seed 1, dt 0.1 s, state-space radiation of order "
        f"{d.get('state_space_order', '?')}), {result.get('details', {}).get('sim_record_s', 1800):.0f} s; "
        "one record = wave synthesis + compiled RK4 + output dataset + summary (`moorfat.studies.pool.run_record`) "
        f"in one single-threaded process, after a JIT warm-up: best {min(sim) * 1e3:.1f} ms, median "
        f"{statistics.median(sim) * 1e3:.1f} ms of {len(sim)} runs"
        + (f"; the compiled RK4 loop (`integrator.integrate`) takes {d['integrate_seconds'] * 1e3:.1f} ms of it "
           f"({d['integrate_share'] * 100:.0f} %), wave synthesis, set-up, output dataset and summary the rest."
           if d.get("integrate_share") else "."),
        (f"- kernel fraction: the compiled RK4 call of the benchmark record takes "
         f"{d['kernel_fraction']['kernel_seconds'] * 1e3:.1f} ms of the study's worker record, "
         f"{d['kernel_fraction']['worker_record_seconds'] * 1e3:.1f} ms (`moorfat.bench.kernel.study_worker`: "
         "`evaluate_record` without the xarray dataset, the example's rainflow fatigue reducer and the store "
         "row; best of the calls, timed in the same calls); in the thread's CPU time (the wall time less the "
         f"waits for a core) {d['kernel_fraction']['kernel_cpu_seconds'] * 1e3:.1f} of "
         f"{d['kernel_fraction']['worker_record_cpu_seconds'] * 1e3:.1f} ms, fraction "
         f"{d['kernel_fraction']['record_kernel_fraction_cpu']:.3f} (median of the calls "
         f"{d['kernel_fraction']['record_kernel_fraction_cpu_median']:.3f}); without the fatigue reducer "
         f"{d['kernel_fraction_no_fatigue']['kernel_seconds'] * 1e3:.1f} of "
         f"{d['kernel_fraction_no_fatigue']['worker_record_seconds'] * 1e3:.1f} ms (CPU fraction "
         f"{d['kernel_fraction_no_fatigue']['record_kernel_fraction_cpu']:.3f})."
         if d.get("kernel_fraction", {}).get("kernel_seconds") and
         d.get("kernel_fraction_no_fatigue", {}).get("kernel_seconds") else "- kernel fraction: not measured."),
        (f"- end-stop record: bundled `{ENDSTOP_EXAMPLE}` ({d['endstop_summary']['end_stop_law']} stops), "
         f"{d['endstop_summary']['end_stop_hits_upper']} upper and {d['endstop_summary']['end_stop_hits_lower']} lower "
         f"stop contacts, {d['endstop_summary']['slack_events']} slack events, stops engaged "
         f"{d['endstop_summary']['end_stop_engaged_fraction'] * 100:.1f} % of the time; best "
         f"{min(d['endstop_seconds']) * 1e3:.1f} ms, median {statistics.median(d['endstop_seconds']) * 1e3:.1f} ms."
         if "endstop_summary" in d else f"- end-stop record: {d.get('sim_realtime_factor_endstops_note')}."),
        (f"- damper end-stop record: the same with `end_stop_law = \"damper\"` (stop crossings, slack onsets and "
         f"re-tightenings located in the step, contact state held between them), "
         f"{d['damper_summary']['end_stop_hits_upper']} upper and {d['damper_summary']['end_stop_hits_lower']} lower "
         f"stop contacts, {d['damper_summary']['slack_events']} slack events, peak tension "
         f"{d['damper_summary']['max_tension_N'] / 1e6:.2f} MN, energy balance {d['damper_energy_balance']:.4f}; best "
         f"{min(d['damper_seconds']) * 1e3:.1f} ms, median {statistics.median(d['damper_seconds']) * 1e3:.1f} ms."
         if "damper_summary" in d else "- damper end-stop record: not measured."),
        (f"- step convergence of the end-stop record ({d['step_convergence']['component']} damage per record and "
         f"peak tension, counted on the samples merged with every sub-step's turning points) at dt "
         + " / ".join(f"{x:g}" for x in d["step_convergence"]["dt"]) + " s: damage "
         + " / ".join(f"{x:.4g}" for x in d["step_convergence"]["damage"]) + ", peak "
         + " / ".join(f"{x / 1e6:.3f}" for x in d["step_convergence"]["max_tension_N"]) + " MN (changes against the "
         f"finest: damage {d['step_convergence']['damage_change'][0] * 100:.2f} %, peak "
         f"{d['step_convergence']['peak_change'][0] * 100:.2f} % at dt {d['step_convergence']['dt'][0]:g} s)."
         if "step_convergence" in d else "- step convergence: not measured."),
        *_moordyn_lines(d),
        "- `reference_ratio`: the reference integrator is the compiled RK4 loop's own source run by the "
        "interpreter (same state-space model, plain loops on NumPy arrays, "
        f"`moorfat.bench.benchmark.uncompiled_integrator`), {d['reference_record_s']:.0f} s record, "
        f"{d['reference_seconds']:.2f} s wall; its outputs are "
        + ("bit-identical to the compiled loop's." if d.get("reference_bit_identical") else
           f"within {d['reference_max_rel_diff']:.1e} (relative) of the compiled loop's."),
        "- the package's direct-convolution reference (`moorfat.sim.reference_integrator.integrate_convolution`, "
        f"NumPy dot products over the kernel history) on a {d['convolution_record_s']:.0f} s record: "
        f"{d['convolution_seconds']:.2f} s wall, {_fmt(d['convolution_ratio'])} x the compiled loop; its "
        f"summary is within {d['convolution_max_rel_diff']:.1e} of the state-space model's.",
        f"- batch: {d['n_workers']} worker processes (fork start), hydrodynamic model built once and memoised; "
        f"calls of {', '.join(f'{t:.2f}' for t in d['batch_seconds'])} s. Median record inside a worker "
        f"{d['batch_record_seconds_median'] * 1e3:.1f} ms, {d['batch_worker_slowdown']:.2f} x the one-core "
        f"figure (1 = no contention); parallel efficiency {d['batch_parallel_efficiency']:.2f}. A cold call "
        f"that also reads the BEM cache and fits the radiation state space (about {d['hydro_model_seconds']:.1f} s "
        f"once per geometry) gives {_fmt(d['batch_records_per_second_cold'])} records/s.",
        (f"- the same batch with each record's rainflow fatigue (the example's tether component, counted in the "
         f"workers as `moorfat site-fatigue` does): {_fmt(d['batch_fatigue_records_per_second'])} records/s, "
         f"{d['fatigue_overhead']:.2f} x the plain batch's wall time."
         if "fatigue_overhead" in d else "- batch with fatigue: not measured."),
        "- record length: "
        + ", ".join(f"{x:.0f} s: {y * 1e3:.1f} ms" for x, y in zip(d["record_length_s"], d["record_length_wall_s"]))
        + f"; linear fit: {d['record_fixed_seconds'] * 1e3:.2f} ms fixed per record (waves, output dataset, "
        f"set-up) + {d['record_seconds_per_simulated_second'] * 1e6:.2f} us per simulated second. The fixed part "
        "is what pulls the exponent below 1.",
        "- number of records (all cores): "
        + ", ".join(f"{x}: {y:.2f} s" for x, y in zip(d["n_records"], d["n_records_wall_s"]))
        + f"; linear fit: {d['batch_fixed_seconds']:.2f} s fixed per call (pool start, warm-up) + "
        f"{d['batch_seconds_per_record'] * 1e3:.1f} ms per record.",
        f"- memory of a {d['rss_records']}-record batch in a fresh process: caller {d['rss']['parent_rss_MB']:.0f} MB, "
        f"largest worker {d['rss']['worker_rss_MB']:.0f} MB, {d['rss']['n_workers']} workers; "
        "`peak_rss_MB` = caller + sum of the workers' peaks (pages shared after fork counted in each: an upper "
        "bound). Records are reduced to summary rows as they finish and at most 2 tasks per worker are in "
        f"flight, so it does not grow with the batch: {d['rss_small']['n_records']} records take "
        f"{d['rss_small']['peak_rss_MB']:.0f} MB by the same measure.",
        f"- BEM: {d.get('bem_n_omega')} frequencies, {d.get('bem_n_panels')} hull + {d.get('bem_n_lid_panels')} "
        f"lid panels, {d.get('bem_solve_seconds', float('nan')):.2f} s uncached (temporary cache directory); "
        f"the solve alone {d.get('bem_engine_seconds', float('nan')):.2f} s with moorfat's engine (mirrored "
        f"wedges) against {d.get('bem_stock_seconds', float('nan')):.2f} s with capytaine's stock engine and "
        "batch API on the same mesh, side by side (`bem_engine_speedup`).",
        *_campaign_lines(d),
        *_rerun_lines(d),
        "",
        "## Raw result",
        "",
        "```json",
        json.dumps({k: v for k, v in result.items() if k != "details"}, indent=1, default=str),
        "```",
        "",
    ]
    return "\n".join(lines)


def write_report(result: dict, path: str | os.PathLike = "reports/benchmarks.md") -> Path:
    """Write :func:`render_report` to ``path`` (atomically); returns the path."""
    path = Path(path)
    text = render_report(result)
    atomic_write(path, lambda tmp: Path(tmp).write_text(text))
    return path
