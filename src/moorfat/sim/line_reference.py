"""moorfat's spring line against the MoorDyn line: one record run both ways.

The check of :mod:`moorfat.studies.verification` (``moordyn``) and the bench's MoorDyn
figures run a device with its tether as moorfat's massless spring line
(:func:`moorfat.sim.simulation.simulate`) and as a MoorDyn lumped-mass line
(:func:`moorfat.sim.moordyn.simulate_moordyn`) and compare their largest tensions, snatch
peaks, energy and damage, with the line's axial travel time against the snatch rise times.
"""

from __future__ import annotations

import math

from ..lines.moordyn import MoorDynLine, travel_time
from .moordyn import simulate_moordyn
from .record_output import summarize
from .simulation import simulate

__all__ = ["compare_with_spring_line"]


def compare_with_spring_line(point, hydro, waves, line: MoorDynLine, *, translator_mass: float, settings,
                             components=(), coupling_step: float | None = None) -> dict:
    """Run one record both ways, moorfat's spring line and the MoorDyn line, and compare them.

    The spring line is the point's device with ``tether_stiffness = line.ea`` (massless translator,
    no line mass, weight or drag); the MoorDyn record is :func:`simulate_moordyn`.

    Parameters
    ----------
    point, hydro, waves, line, translator_mass, settings, coupling_step
        As :func:`simulate_moordyn`.
    components : sequence of moorfat.fatigue.curves.Component
        Each assessed on both tensions (rainflow damage of the record, its tension history).

    Returns
    -------
    dict
        ``spring`` and ``moordyn``: ``wall_seconds`` [s], ``max_tension_N`` and
        ``max_tension_pto_N`` [N], ``max_stop_peak_N`` / ``max_slack_peak_N`` (largest
        event peaks by kind [N]), ``mean_power_W``, ``damage`` (component -> signal ->
        damage per record [-]); ``ratios`` (MoorDyn / spring of those), ``slowdown``
        (wall-time ratio) and ``times`` [s]: the line's ``travel_time``, the stop contact's
        ``stop_rise_time``, the slack snatch's ``slack_maxwell_time`` and
        ``slack_translator_time`` (see the module docstring).
    """
    import time

    from ..fatigue.counting import tension_history
    from ..fatigue.damage import assess_run

    from dataclasses import replace

    device = point.device
    spring_device = replace(point, device=device.with_(tether_stiffness=line.ea, tether_model="coupled"))
    simulate(spring_device, hydro, waves, settings)  # compiled before it is timed
    records = {}
    for name, run in (("spring", lambda: simulate(spring_device, hydro, waves, settings)),
                      ("moordyn", lambda: simulate_moordyn(point, hydro, waves, line, translator_mass=translator_mass,
                                                           settings=settings, coupling_step=coupling_step))):
        t0 = time.perf_counter()
        ds = run()
        wall = time.perf_counter() - t0
        s = summarize(ds)
        start = s["summary_start_s"]
        peaks = {kind: ds.event_peak_tension.values[(ds.event_kind.values == kind) & (ds.event_start.values >= start)]
                 for kind in ("upper_stop", "slack")}
        records[name] = {
            "wall_seconds": wall, "max_tension_N": s["max_tension_N"],
            "max_tension_pto_N": float(tension_history(ds, "tension_pto", start=start).value.max()),
            "max_stop_peak_N": float(peaks["upper_stop"].max()) if peaks["upper_stop"].size else None,
            "max_slack_peak_N": float(peaks["slack"].max()) if peaks["slack"].size else None,
            "mean_power_W": s["mean_power_W"], "end_stop_hits_upper": s["end_stop_hits_upper"],
            "slack_events": s["slack_events"],
            "damage": {c.name: {sig: float(assess_run(ds, [(c, sig)], spectral=False)["damage_per_record"].iloc[0])
                                for sig in ("tension_fairlead", "tension_pto")} for c in components},
        }
    a, b = records["moordyn"], records["spring"]
    ratios = {k: (a[k] / b[k] if a[k] is not None and b[k] else None)
              for k in ("max_tension_N", "max_tension_pto_N", "max_stop_peak_N", "max_slack_peak_N", "mean_power_W")}
    ratios["damage"] = {c: {sig: a["damage"][c][sig] / b["damage"][c]["tension_fairlead"] for sig in a["damage"][c]}
                        for c in a["damage"]}
    k_line = line.ea / point.tether_length
    m_eff = point.mass + hydro.added_mass_inf[1]
    k_stop = device.stop_table.final_stiffness if device.end_stop_law == "progressive" else device.contact_stiffness
    k_s = k_line if device.end_stop_law == "none" else 1.0 / (1.0 / k_line + 1.0 / k_stop)
    times = {"travel_time": travel_time(line, point.tether_length, rho=point.rho),
             "stop_rise_time": 0.5 * math.pi * math.sqrt(m_eff / k_s),
             "slack_maxwell_time": device.pto_damping / k_line,
             "slack_translator_time": 0.5 * math.pi * math.sqrt(translator_mass / k_line)}
    return {**records, "ratios": ratios, "slowdown": a["wall_seconds"] / b["wall_seconds"], "times": times,
            "translator_mass_kg": translator_mass, "record_seconds": settings.duration}

