"""The records ``moorfat bench`` times: the benchmark sphere, the end-stop cylinder (buffer
stops and the study's damper law), the step-convergence runs and the batches.

Each is a :class:`moorfat.studies.pool.RecordSpec` made from a bundled example (its
``[fatigue]`` dropped where only the simulator is timed). Split from
:mod:`moorfat.bench.benchmark`, which re-exports every name.
"""

from __future__ import annotations

import json
from dataclasses import replace
from typing import Any

from ..studies.pool import RecordSpec, hydro_for_spec, run_record

__all__ = ["QUICK_HYDRODYNAMICS", "BATCH_DAMPINGS", "ENDSTOP_EXAMPLE", "CONVERGENCE_STEPS", "benchmark_spec",
           "endstop_spec", "damper_spec", "step_convergence", "sea_states", "batch_records", "many_records"]

#: ``[hydrodynamics]`` overrides of the ``--quick`` run: coarse mesh [m], 30 frequencies.
QUICK_HYDRODYNAMICS: dict[str, Any] = {"panel_size": 2.0, "n_omega": 30}

#: Damping values of the batch figure [N s/m].
BATCH_DAMPINGS: tuple[float, float] = (1.25e5, 2.5e5)


# ===================================================================== records
def benchmark_spec(duration: float = 1800.0, *, hydrodynamics: dict | None = None) -> RecordSpec:
    """The benchmark record: bundled ``sphere-irregular.toml`` with its duration set.

    Parameters
    ----------
    duration : float
        Record length [s].
    hydrodynamics : dict, optional
        ``[hydrodynamics]`` keys to override (e.g. ``{"panel_size": 2.0}`` [m]).
    """
    from ..datafiles import examples_folder

    overrides = [f"simulation.duration={float(duration)!r}"]
    for key, value in (hydrodynamics or {}).items():
        overrides.append(f"hydrodynamics.{key}={json.dumps(value)}")
    # the simulator alone: the example's [fatigue] component is dropped (rainflow of a
    # 30-minute record adds about 4 ms, measured separately by the site-fatigue runs)
    spec = RecordSpec.from_file(examples_folder() / "sphere-irregular.toml", overrides, label="sphere Hs 2 m")
    return spec.with_fatigue(())


#: Bundled example of the end-stop figure (the chamfered cylinder in a sea state where its
#: end stops engage); provided with the snatch-load issue, the figure is ``null`` until then.
ENDSTOP_EXAMPLE = "cylinder-endstops.toml"


def endstop_spec(duration: float = 1800.0, *, hydrodynamics: dict | None = None) -> RecordSpec | None:
    """The end-stop benchmark record, or ``None`` while :data:`ENDSTOP_EXAMPLE` does not exist."""
    from ..datafiles import examples_folder

    path = examples_folder() / ENDSTOP_EXAMPLE
    if not path.is_file():
        return None
    overrides = [f"simulation.duration={float(duration)!r}"]
    overrides += [f"hydrodynamics.{k}={json.dumps(v)}" for k, v in (hydrodynamics or {}).items()]
    return RecordSpec.from_file(path, overrides, label="cylinder with end stops").with_fatigue(())


def damper_spec(duration: float = 1800.0, *, hydrodynamics: dict | None = None) -> RecordSpec | None:
    """The end-stop record with the study's damper end-stop law (``end_stop_law = "damper"``)."""
    spec = endstop_spec(duration, hydrodynamics=hydrodynamics)
    return None if spec is None else replace(spec.with_device(end_stop_law="damper"), label="cylinder, damper stops")


#: Time steps of the step-convergence check [s].
CONVERGENCE_STEPS: tuple[float, ...] = (0.1, 0.05, 0.025)


def step_convergence(duration: float = 1800.0, *, hydrodynamics: dict | None = None,
                     steps: tuple[float, ...] = CONVERGENCE_STEPS) -> dict | None:
    """Damage and peak tension of the end-stop record at several time steps.

    The bundled :data:`ENDSTOP_EXAMPLE` with its ``[fatigue]`` tether, run at each ``dt``
    (output step = ``dt``): rainflow damage of the record as the run's ``fatigue.json``
    counts it (:func:`moorfat.studies.pool.fatigue_columns`: samples merged with the turning
    points of every sub-step) and the summary's ``max_tension_N``. A regression that lets
    the snatch peaks depend on the step shows here.

    Returns
    -------
    dict or None
        ``dt`` [s], ``damage`` [-] (the first component's, per record), ``max_tension_N``
        [N] (lists over ``steps``), ``component`` and the relative changes of damage and
        peak of each step against the finest; ``None`` without the example.
    """
    from ..studies.pool import fatigue_columns
    from ..datafiles import examples_folder

    path = examples_folder() / ENDSTOP_EXAMPLE
    if not path.is_file():
        return None
    overrides = [f"simulation.duration={float(duration)!r}"]
    overrides += [f"hydrodynamics.{k}={json.dumps(v)}" for k, v in (hydrodynamics or {}).items()]
    base = RecordSpec.from_file(path, overrides, label="step convergence")
    if not base.fatigue:
        return None
    name = base.fatigue[0][0].name
    hydro = hydro_for_spec(base)
    damage, peak = [], []
    for dt in steps:
        spec = base.with_settings(dt=float(dt), output_step=None)
        ds = run_record(spec, hydro)
        damage.append(fatigue_columns(ds, spec)[f"fatigue.{name}.damage_per_record"])
        peak.append(json.loads(ds.attrs["summary"])["max_tension_N"])
    return {
        "dt": list(steps), "damage": damage, "max_tension_N": peak, "component": name,
        "damage_change": [abs(d / damage[-1] - 1.0) for d in damage],
        "peak_change": [abs(x / peak[-1] - 1.0) for x in peak],
    }


def sea_states(n: int) -> list[tuple[float, float]]:
    """``n`` JONSWAP sea states (Hs [m], Tp [s]) on a grid of 6 heights x 4 periods.

    The full grid (n = 24) is Hs 0.5-3.0 m in 0.5 m steps x Tp 6, 8, 10, 12 s (the same
    number of states as the study's campaign 1; the cost of a record does not depend on
    the sea state).
    """
    grid = [(hs, tp) for hs in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0) for tp in (6.0, 8.0, 10.0, 12.0)]
    return [grid[i % len(grid)] for i in range(n)]


def batch_records(base: RecordSpec, n_sea_states: int, duration: float,
                  dampings: tuple[float, ...] = BATCH_DAMPINGS) -> list[RecordSpec]:
    """Records of ``n_sea_states`` sea states x ``dampings`` [N s/m], seeds 1, 2, ..."""
    out = []
    base = base.with_settings(duration=float(duration))
    for k, (hs, tp) in enumerate(sea_states(n_sea_states)):
        for c in dampings:
            spec = base.with_waves(hs=hs, tp=tp).with_device(pto_damping=c)
            out.append(replace(spec, seed=k + 1, label=f"Hs {hs} Tp {tp} C {c:.3g}"))
    return out


def many_records(base: RecordSpec, n: int, duration: float) -> list[RecordSpec]:
    """``n`` records of the base sea state with seeds 1..n and alternating damping."""
    base = base.with_settings(duration=float(duration))
    return [base.with_device(pto_damping=BATCH_DAMPINGS[i % 2]).with_seed(i + 1) for i in range(n)]
