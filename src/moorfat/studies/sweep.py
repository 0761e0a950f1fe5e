"""Expanding configurations over a site into records and their case table.

:func:`site_cases` lays one configuration over a site's sea states x tide cases x seeds;
a study calls it for each configuration of its sweep (:func:`expand_sweep`).
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import pandas as pd

from ..errors import InputError, Problem, raise_problems
from ..model.tide import TideCase, check_tide_cases, tide_operating_points, with_mean_level_reference
from ..sim.record import RecordSpec
from ..waves.scatter import ScatterTable, SeaStateCell, sea_states

logger = logging.getLogger(__name__)

__all__ = ["site_cases", "expand_sweep", "seed_problems"]


def seed_problems(seeds: Sequence[int], *, key: str = "seeds", source: str | None = None) -> list[Problem]:
    """The seeds of a site's records: a non-empty list of distinct integers (rule ``unique``).

    The one rule of a study file's ``study.seeds`` (:func:`moorfat.inputs.validation.check_study_table`)
    and of :func:`site_cases`'s ``seeds``.
    """
    seeds = list(seeds)
    if not seeds or len(set(seeds)) != len(seeds):
        return [Problem("must be a non-empty list of distinct integers", key, seeds, "unique", source)]
    return []


def site_cases(spec: RecordSpec, table: ScatterTable, *, cells: Sequence[SeaStateCell] | None = None,
               tides: Sequence[TideCase | tuple[float, float]] | None = None, seeds: Sequence[int] = (1,),
               pretensions: Sequence[float] | None = None, tp_method: str = "moments-clipped",
               mean_level_reference: bool = False) -> tuple[list[RecordSpec], pd.DataFrame]:
    """The records of one configuration over a site.

    Parameters
    ----------
    spec : moorfat.sim.record.RecordSpec
        The configuration; its ``[waves]`` must be irregular (its ``spectrum`` and
        ``gamma`` are used), its environment the site's water (each tide case sets the
        level: the records are the spec at that level, the device never rewritten).
    table : moorfat.waves.scatter.ScatterTable
        The site's sea states.
    cells : sequence of SeaStateCell, optional
        Selection (default: every non-empty cell).
    tides : sequence of TideCase or (level [m], fraction [-]), optional
        Tide cases; default the table's (``# tide:`` header), else one case at the mean
        level.
    seeds : sequence of int
        Wave seeds, the same for every sea state and tide case.
    pretensions : sequence of float, optional
        Explicit pretension per tide case [N] (overrides the computed equilibrium).
    tp_method : str
        Te -> Tp conversion for Te tables: ``"moments-clipped"`` (default: exact where it
        exists, else the closest reachable Te, recorded as ``te_achieved``), ``"moments"``
        or ``"ratio"``.
    mean_level_reference : bool
        Add the mean level as a reference tide case (fraction 0: simulated and reported,
        not weighted), unless a case at level 0 is there.

    Returns
    -------
    records : list of RecordSpec
        One per (sea state, tide, seed), in that nesting order.
    cases : pandas.DataFrame
        One row per record: ``sea_state``, ``tide``, ``seed`` (indices and value),
        ``hm0`` [m], ``period`` [s] (the table's), ``tp`` [s], ``te_achieved`` [s] (the
        shape's own Te at that Tp), ``clipped`` (Te not reachable exactly), ``probability``
        [-], ``tide_level`` [m], ``tide_fraction`` [-], ``pretension_N`` [N],
        ``immersion_m`` [m], ``static_stroke_m`` [m] (translator rise against the fixed
        stops), ``label``.
    """
    from ..waves.spectra import SeaState

    if not isinstance(spec.waves, SeaState):
        raise InputError("a site run needs irregular waves (its spectrum shape and gamma are used)",
                         source=spec.source, key="waves.kind", value=spec.waves.kind)
    kind, gamma = spec.waves.spectrum, spec.waves.gamma
    seeds = [int(s) for s in seeds]
    raise_problems(seed_problems(seeds))
    if tides is None:
        tides = table.tide or (TideCase(0.0, 1.0),)
    tides = check_tide_cases(tides, source=table.path or None)
    if mean_level_reference:
        tides = with_mean_level_reference(tides)
    states = sea_states(table, cells=list(cells) if cells is not None else None, kind=kind, tp_method=tp_method,
                        gamma=gamma)
    if not states:
        raise InputError("no sea state selected", source=table.path or None, key="cells")
    points = tide_operating_points(spec.device, spec.environment, tides, pretensions=pretensions)
    levels = [(case, op, spec.at_level(case.level, pretension=_pretension(case, k, pretensions)))
              for k, (case, op) in enumerate(points)]
    _warn_file_coefficients_at_tide(spec, points)
    records, rows = [], []
    for i, (ss, cell) in enumerate(states):
        te_achieved = float(ss.periods()["te"])
        clipped = ss.tp_method == "moments-clipped" and abs(te_achieved - float(ss.te_target)) > 1e-6
        for k, (case, op, at_level) in enumerate(levels):
            base = at_level.with_waves(hs=float(ss.hs), tp=float(ss.tp))
            for seed in seeds:
                label = f"ss{i:03d}-tide{k}-seed{seed}"
                records.append(replace(base, seed=seed, label=label))
                rows.append({
                    "sea_state": i, "tide": k, "seed": seed, "hm0": float(cell.hm0), "period": float(cell.period),
                    "tp": float(ss.tp), "te_achieved": te_achieved, "clipped": bool(clipped),
                    "probability": float(cell.probability), "tide_level": float(case.level),
                    "tide_fraction": float(case.fraction), "pretension_N": float(op.pretension),
                    "immersion_m": float(op.immersion), "static_stroke_m": float(op.static_stroke),
                    "label": label,
                })
    cases = pd.DataFrame(rows)
    cases.attrs.update(spectrum=kind, tp_method=tp_method, period_type=table.period_type)
    return records, cases




def _pretension(case: TideCase, k: int, pretensions: Sequence[float] | None) -> float | None:
    """A tide case's explicit pretension [N] (the call's list first, else the case's own)."""
    return pretensions[k] if pretensions is not None else case.pretension


def _warn_file_coefficients_at_tide(spec: RecordSpec, points: Sequence[tuple]) -> None:
    """The rule of a BEM file at tide: its coefficients are used unchanged, said once.

    moorfat's own BEM is solved again at every tide case's immersion and depth (the hydro
    key holds them); a file's coefficients hold at the draft and depth they were computed
    for and there is no geometry to solve again, so every tide case uses the same model
    (:meth:`RecordSpec.hydro_key` is the file's content hash) while the statics follow the
    level. One warning names the largest change of the waterline and of the depth.
    """
    from ..hydro.library import BemFile

    if not isinstance(spec.bem, BemFile):
        return
    base = spec.operating_point
    moved = max((abs(op.immersion - base.immersion) for _, op in points), default=0.0)
    depth = max((abs(op.water_depth - base.water_depth) for _, op in points), default=0.0)
    if moved > 0 or depth > 0:
        from pathlib import Path

        logger.warning("tide cases with the BEM file %s: its coefficients are used unchanged at every level (no "
                       "geometry to solve again); the waterline moves by up to %.3g m on the hull and the depth by "
                       "up to %.3g m", Path(str(spec.bem.file)).name, moved, depth)


def expand_sweep(sweep: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """Full-factorial configurations of a sweep, in the order of the keys (last varies fastest).

    Parameters
    ----------
    sweep : mapping
        Dotted key -> list of values (e.g. ``{"device.immersion": [0, 3.75], "device.control": ["none"]}``).

    Returns
    -------
    list of dict
        One ``{dotted key: value}`` per configuration; ``[{}]`` for an empty sweep.
    """
    keys = list(sweep)
    return [dict(zip(keys, values)) for values in itertools.product(*(sweep[k] for k in keys))]
