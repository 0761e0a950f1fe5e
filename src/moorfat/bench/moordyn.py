"""Benchmark of the MoorDyn-coupled tether (``moorfat bench``; needs ``moorfat[moordyn]``).

The bundled ``cylinder-endstops.toml`` record (the realistic chamfered cylinder, buffer
stops, Torsethaugen Hm0 4.25 m) run both ways side by side
(:func:`moorfat.sim.line_reference.compare_with_spring_line`): moorfat's spring line with
``tether_stiffness = EA`` and the MoorDyn line of a 76 mm R4 studless chain with the same
``EA`` and a 10 t translator. The figures are the coupled record's speed (simulated
seconds per wall second, one core) and its wall-time ratio to the spring-line record; the
details hold the comparison (largest tension, rainflow damage of the example's tether
component at both ends, the travel and rise times).
"""

from __future__ import annotations

from typing import Any

__all__ = ["BENCH_EA", "BENCH_TRANSLATOR_MASS", "bench_line", "measure_moordyn", "moordyn_lines"]

#: Axial stiffness of the benchmark line [N] (about a 76 mm studless chain; issue 22's spring line).
BENCH_EA = 7.0e8
#: Translator mass of the benchmark record [kg] (illustrative: the study gives none).
BENCH_TRANSLATOR_MASS = 1.0e4


def bench_line(*, n_segments: int = 20):
    """The benchmark's 76 mm R4 studless chain as a :class:`moorfat.lines.moordyn.MoorDynLine`.

    Mass ``20.0e3 d^2`` kg/m, volume-equivalent diameter ``1.80 d``, ``Cd = 1.333``,
    ``Cd_ax = 0.639`` (DNV-OS-E301 adjusted for the volumetric diameter), ``Ca = 1.0``,
    ``Ca_ax = 0.5`` (Bureau Veritas NR 493), as NREL MoorPy's line library gives them
    (``moorpy/library/MoorProps_default.yaml``, chain); ``EA`` = :data:`BENCH_EA`.
    """
    from ..lines.moordyn import MoorDynLine

    d = 0.076
    return MoorDynLine(ea=BENCH_EA, mass_per_length=20.0e3 * d * d, diameter=1.80 * d, cd_normal=1.333,
                       ca_normal=1.0, cd_axial=0.639, ca_axial=0.5, n_segments=n_segments)


def measure_moordyn(spec, hydro, *, duration: float) -> tuple[dict[str, Any], dict[str, Any]]:
    """Figures ``moordyn_realtime_factor`` and ``moordyn_slowdown`` and their details.

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
        The end-stop benchmark record (its device, waves and settings; ``duration`` [s]
        replaces its length).
    hydro : moorfat.hydro.radiation.HydroModel

    Returns
    -------
    figures : dict
        ``None`` values (and a note in the details) without the optional package.
    details : dict
        The comparison of :func:`moorfat.sim.line_reference.compare_with_spring_line`.
    """
    from dataclasses import replace

    from ..lines.moordyn import moordyn_available
    from ..waves.specs import wave_components

    if not moordyn_available():
        return ({"moordyn_realtime_factor": None, "moordyn_slowdown": None},
                {"note": "moordyn not installed (pip install 'moorfat[moordyn]')"})
    from ..fatigue.curves import make_component
    from ..sim.line_reference import compare_with_spring_line

    settings = replace(spec.settings, duration=float(duration))
    waves = wave_components(spec.run_waves, duration=settings.n_steps * settings.dt, source=spec.source)
    components = [c for c, _ in spec.fatigue] or [make_component(curve="dnv-studless-chain", diameter=0.076,
                                                                 grade="R4", name="tether")]
    out = compare_with_spring_line(spec.operating_point, hydro, waves, bench_line(), translator_mass=BENCH_TRANSLATOR_MASS,
                                   settings=settings, components=components)
    figures = {"moordyn_realtime_factor": settings.duration / out["moordyn"]["wall_seconds"],
               "moordyn_slowdown": out["slowdown"]}
    return figures, out


def moordyn_lines(details: dict) -> list[str]:
    """The benchmark report's line on the MoorDyn-coupled record (from :func:`measure_moordyn`'s details)."""
    d = details.get("moordyn")
    if not d or "moordyn" not in d:
        return [f"- MoorDyn-coupled record: not measured ({(d or {}).get('note', 'no end-stop record')})."]
    a, b, r, t = d["moordyn"], d["spring"], d["ratios"], d["times"]
    damage = "; ".join(f"{c} damage at the fairlead x {v['tension_fairlead']:.3f}, at the unit x {v['tension_pto']:.3f}"
                       for c, v in r["damage"].items())
    return [f"- MoorDyn-coupled record (`moorfat.sim.moordyn`, 76 mm studless chain with EA {BENCH_EA:.1e} N, "
            f"20 segments, {d['translator_mass_kg'] / 1e3:.0f} t translator; {d['record_seconds']:.0f} s): "
            f"{a['wall_seconds']:.1f} s wall against {b['wall_seconds']:.2f} s for the spring line "
            f"({d['slowdown']:.0f} x). Against the spring line: largest tension x {r['max_tension_N']:.3f} "
            f"({a['max_tension_N'] / 1e6:.2f} MN), {damage}; line travel time {t['travel_time']:.3f} s against "
            f"a stop rise time of {t['stop_rise_time']:.2f} s and a slack re-tension time of "
            f"{t['slack_maxwell_time']:.3f} s (PTO) / {t['slack_translator_time']:.3f} s (translator)."]
